/* gd_geometry.c — helical gear pair geometry (ISO 21771:2007, cylindrical
 * involute gears; the virtual number of teeth after ISO 6336-1:2006 §9).
 *
 * The formulas are written out below.
 * Inputs: normal module m_n, normal pressure angle alpha_n,
 * reference helix angle beta, teeth z, face widths b, profile shifts x,
 * addendum h_a m_n and dedendum h_f m_n (defaults 1.0 and 1.25).
 *
 *   m_t     = m_n / cos(beta)                          transverse module
 *   alpha_t = atan(tan(alpha_n) / cos(beta))           transverse pressure angle
 *   r       = z m_t / 2                                reference (pitch) radius
 *   r_b     = r cos(alpha_t)                           base radius
 *   beta_b  = asin(sin(beta) cos(alpha_n))             base helix angle
 *   r_a     = r + m_n (h_a + x)                        tip radius (no tip shortening)
 *   r_f     = r - m_n (h_f - x)                        root radius
 *   inv(alpha_wt) = inv(alpha_t) + 2 tan(alpha_n) (x_p + x_g) / (z_p + z_g)
 *   a_w     = (r_p + r_g) cos(alpha_t) / cos(alpha_wt) working centre distance
 *   p_bt    = pi m_t cos(alpha_t)                      transverse base pitch
 *   g_alpha = sqrt(r_ap^2 - r_bp^2) + sqrt(r_ag^2 - r_bg^2) - a_w sin(alpha_wt)
 *   eps_alpha = g_alpha / p_bt                         transverse contact ratio
 *   eps_beta  = b sin(beta) / (pi m_n),  b = min(b_p, b_g)   overlap ratio
 *   z_n     = z / (cos^2(beta_b) cos(beta))            virtual number of teeth
 *
 * inv(a) = tan(a) - a; its inverse is found by Newton's method from a start
 * that lies right of the root (see involute_start), where the convexity of
 * inv on [0, pi/2) makes the iteration decrease monotonically onto it.
 *
 * Refused as impossible, since the formulas above then describe no real
 * pair: a pointed tooth, s_at = 2 r_a ((pi/2 + 2 x tan alpha_n)/z
 * + inv(alpha_t) - inv(alpha_at)) <= 0 with cos(alpha_at) = r_b/r_a
 * (ISO 21771 §4.3, the transverse tip thickness); and involute
 * interference, a tip whose path sqrt(r_a^2 - r_b^2) along the line of
 * action passes the other gear's tangent point (a_w sin(alpha_wt)), where
 * g_alpha would count contact below that gear's base circle.
 *
 * Not done here: tip shortening for a centre distance that differs from the
 * one the profile shifts give, tolerances, undercut checks. Pure functions,
 * no allocation.
 */
#include "geardyn/geometry.h"

#include <assert.h>
#include <float.h>
#include <math.h>

/* math.h gives no PI in strict C17. */
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

double gd_geometry_involute(double a_rad)
{
    return tan(a_rad) - a_rad;
}

/* A start right of the root of inv(a) = v on (0, pi/2). Since
 * inv(a) > a^3/3, a = (3v)^(1/3) has inv(a) > v. Near pi/2, with
 * e = pi/2 - a, inv(a) = cot(e) - pi/2 + e = 1/e - pi/2 + 2e/3 - O(e^3), so
 * e = 1/(v + pi/2) gives inv(a) > v as well. The smaller of the two is
 * still right of the root, and inv is increasing and convex there, so
 * Newton's iterates decrease monotonically onto the root. */
static double involute_start(double v)
{
    double a_small = cbrt(3.0 * v);
    double a_large = PI / 2.0 - 1.0 / (v + PI / 2.0);
    double a = a_small < a_large ? a_small : a_large;
    if (a >= PI / 2.0)
        a = nextafter(PI / 2.0, 0.0);
    return a;
}

double gd_geometry_involute_inverse(double inv_value)
{
    if (!(inv_value >= 0.0) || !isfinite(inv_value))
        return NAN;
    if (inv_value == 0.0)
        return 0.0;
    double a = involute_start(inv_value);
    /* Newton on f(a) = tan a - a - v, f'(a) = tan^2 a. Quadratic
     * convergence; 60 iterations cover even a poor start near pi/2. */
    for (int i = 0; i < 60; i++) {
        double t = tan(a);
        double step = (t - a - inv_value) / (t * t);
        a -= step;
        if (fabs(step) <= 4.0 * DBL_EPSILON * a)
            break;
    }
    return a;
}

/* Checks one gear's tooth data; the message names the gear. */
static gd_status check_gear(const char *which, const gd_gear_teeth *t, gd_error *err)
{
    gd_status st = GD_OK;
    const char *key = NULL;
    if (t->teeth < 5) {
        st = gd_error_set(err, GD_ERR_INPUT, "%s: %d teeth: a gear needs at least 5", which,
                          t->teeth);
        key = "teeth";
    } else if (!(t->face_width_m > 0.0) || !isfinite(t->face_width_m)) {
        st = gd_error_set(err, GD_ERR_INPUT, "%s: face width %g m: must be > 0", which,
                          t->face_width_m);
        key = "face_width_mm";
    } else if (!isfinite(t->profile_shift)) {
        st = gd_error_set(err, GD_ERR_INPUT, "%s: profile shift %g is not a number", which,
                          t->profile_shift);
        key = "profile_shift";
    } else if (!(t->addendum_coeff >= 0.0) || !isfinite(t->addendum_coeff)) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "%s: addendum coefficient %g: must be > 0 (0: default 1.0)", which,
                          t->addendum_coeff);
        key = "addendum_coeff";
    } else if (!(t->dedendum_coeff >= 0.0) || !isfinite(t->dedendum_coeff)) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "%s: dedendum coefficient %g: must be > 0 (0: default 1.25)", which,
                          t->dedendum_coeff);
        key = "dedendum_coeff";
    }
    if (key != NULL)
        gd_error_set_key(err, "%s.%s", which, key);   /* which is the section's name */
    return st;
}

/* r, r_b, r_a, r_f, z_n of one gear. */
static void resolve_gear(const gd_gear_teeth *t, double m_n, double m_t, double alpha_t,
                         double beta, double beta_b, gd_gear_geometry *g)
{
    g->profile_shift = t->profile_shift;
    g->addendum_coeff = t->addendum_coeff > 0.0 ? t->addendum_coeff : 1.0;
    g->dedendum_coeff = t->dedendum_coeff > 0.0 ? t->dedendum_coeff : 1.25;
    g->face_width_m = t->face_width_m;
    g->pitch_radius_m = t->teeth * m_t / 2.0;
    g->base_radius_m = g->pitch_radius_m * cos(alpha_t);
    g->tip_radius_m = g->pitch_radius_m + m_n * (g->addendum_coeff + t->profile_shift);
    g->root_radius_m = g->pitch_radius_m - m_n * (g->dedendum_coeff - t->profile_shift);
    double cb = cos(beta_b);
    g->virtual_teeth = t->teeth / (cb * cb * cos(beta));
}

static gd_status check_radii(const char *which, const gd_gear_geometry *g, int teeth,
                             double alpha_n, double alpha_t, gd_error *err)
{
    /* r_a^2 below must not overflow (a module of 1e300 mm would make g_alpha NaN). */
    gd_status st = GD_OK;
    if (!(g->tip_radius_m < 1e150)) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "%s: tip radius %.6g mm: too large to compute with (check the "
                          "normal module)", which, g->tip_radius_m * 1e3);
        gd_error_set_key(err, "pair.normal_module_mm");
        return st;
    }
    if (!(g->tip_radius_m > g->base_radius_m)) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "%s: tip radius %.6g mm is not outside the base radius %.6g mm "
                          "(profile shift %g too negative?)",
                          which, g->tip_radius_m * 1e3, g->base_radius_m * 1e3,
                          g->profile_shift);
        gd_error_set_key(err, "%s.profile_shift,%s.addendum_coeff,%s.teeth", which, which,
                         which);
        return st;
    }
    if (!(g->root_radius_m > 0.0)) {
        st = gd_error_set(err, GD_ERR_INPUT, "%s: root radius %.6g mm: must be > 0", which,
                          g->root_radius_m * 1e3);
        gd_error_set_key(err, "%s.dedendum_coeff,%s.profile_shift,%s.teeth", which, which,
                         which);
        return st;
    }
    /* Transverse tip thickness (see the top of the file). */
    const double alpha_at = acos(g->base_radius_m / g->tip_radius_m);
    const double s_at =
        2.0 * g->tip_radius_m *
        ((PI / 2.0 + 2.0 * g->profile_shift * tan(alpha_n)) / teeth +
         gd_geometry_involute(alpha_t) - gd_geometry_involute(alpha_at));
    if (!(s_at > 0.0)) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "%s: pointed teeth: the tip thickness at r_a = %.6g mm is "
                          "%.4g mm <= 0 (profile shift %g, addendum coefficient %g: "
                          "lower them)", which, g->tip_radius_m * 1e3, s_at * 1e3,
                          g->profile_shift, g->addendum_coeff);
        /* The message's own advice, in its order. */
        gd_error_set_key(err, "%s.profile_shift,%s.addendum_coeff", which, which);
    }
    return st;
}

gd_status gd_geometry_resolve(const gd_pair_teeth *in, gd_pair_geometry *out, gd_error *err)
{
    assert(in != NULL && out != NULL);
    const double m_n = in->normal_module_m;
    const double alpha_n = in->normal_pressure_angle_rad;
    const double beta = in->helix_angle_rad;
    gd_status st = GD_OK;
    if (!(m_n > 0.0) || !isfinite(m_n)) {
        st = gd_error_set(err, GD_ERR_INPUT, "normal module %g mm: must be > 0", m_n * 1e3);
        gd_error_set_key_restated(err, "pair.normal_module_mm");
        return st;
    }
    if (!(beta >= 0.0 && beta < 45.0 * DEG)) {
        st = gd_error_set(err, GD_ERR_INPUT, "helix angle %g deg: must be in [0, 45)",
                          beta / DEG);
        gd_error_set_key_restated(err, "pair.helix_angle_deg");
        return st;
    }
    if (!(alpha_n > 0.0 && alpha_n < 45.0 * DEG)) {
        st = gd_error_set(err, GD_ERR_INPUT, "normal pressure angle %g deg: must be in (0, 45)",
                          alpha_n / DEG);
        gd_error_set_key_restated(err, "pair.normal_pressure_angle_deg");
        return st;
    }
    st = check_gear("pinion", &in->pinion, err);
    if (st == GD_OK)
        st = check_gear("gear", &in->gear, err);
    if (st != GD_OK)
        return st;

    gd_pair_geometry g = {0};
    g.normal_module_m = m_n;
    g.normal_pressure_angle_rad = alpha_n;
    g.helix_angle_rad = beta;
    g.transverse_module_m = m_n / cos(beta);
    g.transverse_pressure_angle_rad = atan(tan(alpha_n) / cos(beta));
    g.base_helix_angle_rad = asin(sin(beta) * cos(alpha_n));
    const double m_t = g.transverse_module_m, alpha_t = g.transverse_pressure_angle_rad;
    resolve_gear(&in->pinion, m_n, m_t, alpha_t, beta, g.base_helix_angle_rad, &g.pinion);
    resolve_gear(&in->gear, m_n, m_t, alpha_t, beta, g.base_helix_angle_rad, &g.gear);
    st = check_radii("pinion", &g.pinion, in->pinion.teeth, alpha_n, alpha_t, err);
    if (st == GD_OK)
        st = check_radii("gear", &g.gear, in->gear.teeth, alpha_n, alpha_t, err);
    if (st != GD_OK)
        return st;

    /* Working pressure angle from the no-backlash condition (ISO 21771 §5.3). */
    const double x_sum = in->pinion.profile_shift + in->gear.profile_shift;
    const int z_sum = in->pinion.teeth + in->gear.teeth;
    const double inv_wt = gd_geometry_involute(alpha_t) + 2.0 * tan(alpha_n) * x_sum / z_sum;
    if (!(inv_wt > 0.0)) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "profile shifts x_p + x_g = %g give inv(alpha_wt) = %g <= 0: "
                          "no working pressure angle (x_p + x_g must exceed %g)",
                          x_sum, inv_wt,
                          -gd_geometry_involute(alpha_t) * z_sum / (2.0 * tan(alpha_n)));
        /* The more negative shift first. */
        if (in->gear.profile_shift < in->pinion.profile_shift)
            gd_error_set_key(err, "gear.profile_shift,pinion.profile_shift");
        else
            gd_error_set_key(err, "pinion.profile_shift,gear.profile_shift");
        return st;
    }
    g.working_pressure_angle_rad = gd_geometry_involute_inverse(inv_wt);
    const double alpha_wt = g.working_pressure_angle_rad;
    g.centre_distance_m =
        (g.pinion.pitch_radius_m + g.gear.pitch_radius_m) * cos(alpha_t) / cos(alpha_wt);
    g.transverse_base_pitch_m = PI * m_t * cos(alpha_t);

    const double rap = g.pinion.tip_radius_m, rbp = g.pinion.base_radius_m;
    const double rag = g.gear.tip_radius_m, rbg = g.gear.base_radius_m;
    g.length_of_action_m = sqrt(rap * rap - rbp * rbp) + sqrt(rag * rag - rbg * rbg) -
                           g.centre_distance_m * sin(alpha_wt);
    if (!(g.length_of_action_m > 0.0))
        return gd_error_set(err, GD_ERR_INPUT,
                            "length of action g_alpha = %.6g mm <= 0: the tips (r_a = %.6g, "
                            "%.6g mm) do not reach the line of action at a_w = %.6g mm",
                            g.length_of_action_m * 1e3, rap * 1e3, rag * 1e3,
                            g.centre_distance_m * 1e3);
    /* Involute interference (see the top of the file). */
    const double t1t2 = g.centre_distance_m * sin(alpha_wt);
    const double path_p = sqrt(rap * rap - rbp * rbp), path_g = sqrt(rag * rag - rbg * rbg);
    if (!(path_p <= t1t2) || !(path_g <= t1t2)) {
        const int gear_tip = !(path_g <= t1t2);
        st = gd_error_set(err, GD_ERR_INPUT,
                          "involute interference: the %s tip (r_a = %.6g mm) runs %.6g mm "
                          "along the line of action, past the %s's base circle at "
                          "a_w sin(alpha_wt) = %.6g mm (teeth %d/%d, profile shifts "
                          "%g/%g: more %s teeth or a larger %s profile shift)",
                          gear_tip ? "gear" : "pinion", (gear_tip ? rag : rap) * 1e3,
                          (gear_tip ? path_g : path_p) * 1e3,
                          gear_tip ? "pinion" : "gear", t1t2 * 1e3, in->pinion.teeth,
                          in->gear.teeth, in->pinion.profile_shift, in->gear.profile_shift,
                          gear_tip ? "pinion" : "gear", gear_tip ? "pinion" : "gear");
        /* The message's own advice: the other gear's teeth, then its shift. */
        const char *other = gear_tip ? "pinion" : "gear";
        gd_error_set_key(err, "%s.teeth,%s.profile_shift", other, other);
        return st;
    }
    g.transverse_contact_ratio = g.length_of_action_m / g.transverse_base_pitch_m;
    g.common_face_width_m = fmin(in->pinion.face_width_m, in->gear.face_width_m);
    g.overlap_ratio = g.common_face_width_m * sin(beta) / (PI * m_n);
    *out = g;
    return GD_OK;
}
