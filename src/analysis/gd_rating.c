/* gd_rating.c — assembles the ISO 6336-2 (pitting) and ISO 6336-3 (tooth
 * bending, method B) rating of a helical pair with both dynamic factors,
 * ISO 6336-1 method B's K_v and the simulated K_v,sim.
 *
 * Operating point: F_t = 2000 T_1 / d_1 [N], v = pi d_1 n_1 / 60000 [m/s],
 * u = z_2 / z_1.
 * Pitting (ISO 6336-2 §5):
 *   sigma_H0 = Z_H Z_E Z_eps Z_beta sqrt(F_t / (d_1 b) (u + 1) / u)
 *   sigma_H  = Z_B (pinion) or Z_D (gear) sigma_H0 sqrt(K_A K_v K_Hbeta K_Halpha)
 *   sigma_HP = sigma_H,lim Z_NT Z_L Z_v Z_R Z_W Z_X / S_H,min
 *   S_H      = sigma_H,lim Z_NT Z_L Z_v Z_R Z_W Z_X / sigma_H
 *   Z_H = sqrt(2 cos(beta_b) cos(alpha_wt) / (cos^2(alpha_t) sin(alpha_wt)))
 *   Z_E = sqrt(1 / (pi 2 (1 - nu^2) / E)), steel E = 206000 MPa, nu = 0.3
 *   Z_eps = sqrt((4 - eps_a) / 3 (1 - eps_b) + eps_b / eps_a), eps_b < 1;
 *           sqrt(1 / eps_a), eps_b >= 1
 *   Z_beta = 1 / sqrt(cos(beta))
 *   Z_B, Z_D from M_1, M_2 (§6.2): spur max(1, M), helical with eps_b >= 1
 *   1, between M - eps_b (M - 1) (at least 1)
 *   rho_red = rho_1 rho_2 / (rho_1 + rho_2), rho_i = d_bi tan(alpha_wt) / 2 (for Z_R)
 * Bending (ISO 6336-3 §5):
 *   sigma_F0 = F_t / (b m_n) Y_F Y_S Y_beta Y_B Y_DT
 *   sigma_F  = sigma_F0 K_A K_v K_Fbeta K_Falpha
 *   sigma_FP = sigma_F,lim Y_ST Y_NT Y_delta_rel_T Y_R_rel_T Y_X / S_F,min, Y_ST = 2
 *   S_F      = sigma_F,lim Y_ST Y_NT Y_delta_rel_T Y_R_rel_T Y_X / sigma_F
 *   Y_beta = 1 - eps_b beta / 120 deg (eps_b > 1 taken as 1, beta <= 30 deg),
 *            the 2006 text (the 2019 edition adds a factor for beta > 0
 *            that ISO/TR 6336-30 Example 1's stored values do not show)
 *   Y_B = 1 for s_R / h_t >= 1.2, 1.6 ln(2.242 h_t / s_R) down to 0.5
 *   Y_DT = 1, or for accuracy grade <= 4: -0.666 eps_an + 2.366 for
 *          2.05 < eps_an <= 2.5 and 0.7 beyond
 * Load factors (ISO 6336-1, gd_rating_kv.c):
 *   m* = J / (r_b^2 b) per gear, m_red = m1* m2* / (m1* + m2*) [kg/mm]
 *   n_E1 = 30000 / (pi z_1) sqrt(c_gamma_alpha / m_red), N = n_1 / n_E1
 *   c', c_gamma_alpha: ISO 6336-1 §9 (gd_iso6336.c), at F_t K_A / b
 *   deviations from ISO 1328-1:1995 at grade Q (each the larger of the two
 *   gears, at their exact d, m_n, b, not the tables' rounded range values):
 *     f_pt = (0.3 (m_n + 0.4 sqrt(d)) + 4) 2^((Q - 5) / 2), used as f_pb
 *     f_falpha = (2.5 sqrt(m_n) + 0.17 sqrt(d) + 0.5) 2^((Q - 5) / 2)
 *     f_Hbeta = (0.07 sqrt(d) + 0.45 sqrt(b) + 3) 2^((Q - 5) / 2)
 *   running-in (case-hardened and nitrided steel, §8.3.2 and §7.5):
 *     y_alpha = 0.075 f_pb <= 3 um, y_f = 0.075 f_falpha <= 3 um,
 *     y_beta = 0.15 F_beta_x <= 6 um
 *   C_a: the given tip relief, else C_ay = (sigma_H,lim / 97 - 18.45)^2 / 18 + 1.5
 *   K_Hbeta `estimate`: F_beta_x = f_Hbeta (no shaft bending or
 *   manufacturing misalignment added), F_beta_y = F_beta_x - y_beta, at
 *   F_m / b = F_t K_A / b (without K_v, so that both K_v share K_Hbeta)
 *   F_tH = F_t K_A K_v K_Hbeta: K_Halpha and K_Falpha differ between the two K_v.
 *
 * Refused (GD_ERR_INPUT naming the key): beta > 30 deg (Y_beta's range),
 * eps_alpha < 1 or >= 2.5 (Z_eps, and C_v of K_v), x1 + x2 outside
 * [-0.5, 2] (c' of ISO 6336-1 Table 9), q_s outside [1, 8) (Y_S), a rim
 * s_R / h_t <= 0.5 (Y_B), T_1 <= 0, n_1 <= 0, a non-finite or
 * non-positive K_v,sim.
 */
#include "gd_rating_impl.h"

#include <assert.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "geardyn/stiffness.h"

#define PI GD_RATING_PI
#define DEG (PI / 180.0)

static gd_status refuse(gd_error *err, const char *key, const char *what)
{
    gd_error_set(err, GD_ERR_INPUT, "rating: %s", what);
    gd_error_set_key(err, "%s", key);
    return GD_ERR_INPUT;
}

gd_status gd_rating_check(const gd_pair_geometry *g, const gd_rating_input *in, gd_error *err)
{
    char why[256];
    const double beta_deg = g->helix_angle_rad / DEG;
    if (beta_deg > 30.0 + 1e-12) {
        snprintf(why, sizeof why,
                 "helix angle %.6g deg > 30 deg: ISO 6336-3's Y_beta holds up to 30 deg",
                 beta_deg);
        return refuse(err, "pair.helix_angle_deg", why);
    }
    const double xs = g->pinion.profile_shift + g->gear.profile_shift;
    if (!(xs >= -0.5 && xs <= 2.0)) {
        snprintf(why, sizeof why,
                 "x1 + x2 = %.6g outside [-0.5, 2]: ISO 6336-1 Table 9's c' (for K_v) "
                 "is fitted there",
                 xs);
        return refuse(err, "pinion.profile_shift,gear.profile_shift", why);
    }
    const double ea = g->transverse_contact_ratio;
    if (!(ea >= 1.0 && ea < 2.5)) {
        snprintf(why, sizeof why,
                 "transverse contact ratio eps_alpha = %.6g outside [1, 2.5): ISO 6336-2's "
                 "Z_eps and ISO 6336-1's C_v (method B K_v) cover neither",
                 ea);
        return refuse(err, "pinion.addendum_coeff,gear.addendum_coeff", why);
    }
    if (!(in->torque_N_m > 0.0) || !isfinite(in->torque_N_m)) {
        snprintf(why, sizeof why,
                 "pinion torque %.6g N m: a rating needs a positive driving torque",
                 in->torque_N_m);
        return refuse(err, "operation.pinion_torque_N_m", why);
    }
    if (!(in->pinion_speed_rpm > 0.0) || !isfinite(in->pinion_speed_rpm))
        return refuse(err, "operation.pinion_speed_rpm", "the speed must be positive");
    if (!(in->reduced_mass_kg_per_mm > 0.0) || !isfinite(in->reduced_mass_kg_per_mm))
        return refuse(err, "pinion.inertia_kg_m2,gear.inertia_kg_m2",
                      "the reduced mass of method B's K_v must be positive");
    return GD_OK;
}

/* ISO 1328-1:1995 deviations [um] of one gear at grade q. */
static void deviations(double m_n, double d, double b, int q, double *f_pt, double *f_fa,
                       double *f_Hb)
{
    const double s = pow(2.0, (q - 5) / 2.0);
    *f_pt = (0.3 * (m_n + 0.4 * sqrt(d)) + 4.0) * s;
    *f_fa = (2.5 * sqrt(m_n) + 0.17 * sqrt(d) + 0.5) * s;
    *f_Hb = (0.07 * sqrt(d) + 0.45 * sqrt(b) + 3.0) * s;
}

static double min_d(double a, double b)
{
    return a < b ? a : b;
}

static double max_d(double a, double b)
{
    return a > b ? a : b;
}

/* What gd_rating_kv_method_b and gd_rating_compute share. */
typedef struct {
    double d1, b, m_n, z1, z2, u, F_t, v, line_load;
    double sH, sF;
    double c_prime, c_ga;
    double f_pb, f_fa, f_Hb, y_alpha, y_f, C_a;
    double n_E1, N;
    double K_v_B;
} prep;

static gd_status prepare(const gd_pair_geometry *g, const gd_rating_input *in, prep *p,
                         gd_error *err)
{
    gd_status st = gd_rating_check(g, in, err);
    if (st != GD_OK)
        return st;
    const gd_rating_spec *s = &in->spec;
    p->m_n = g->normal_module_m * 1e3;
    p->d1 = 2e3 * g->pinion.pitch_radius_m;
    const double d2 = 2e3 * g->gear.pitch_radius_m;
    p->b = g->common_face_width_m * 1e3;
    p->z1 = round(2.0 * g->pinion.pitch_radius_m / g->transverse_module_m);
    p->z2 = round(2.0 * g->gear.pitch_radius_m / g->transverse_module_m);
    p->u = p->z2 / p->z1;
    p->F_t = 2000.0 * in->torque_N_m / p->d1;
    p->v = PI * p->d1 * in->pinion_speed_rpm / 60000.0;
    p->line_load = p->F_t * s->application_factor / p->b;

    p->sH = s->sigma_H_lim_MPa, p->sF = s->sigma_F_lim_MPa;
    if (p->sH <= 0.0 || p->sF <= 0.0) {
        double h, f;
        st = gd_rating_material_limits(s->material, s->quality, s->hardness_HV, &h, &f, err);
        if (st != GD_OK)
            return st;
        if (p->sH <= 0.0)
            p->sH = h;
        if (p->sF <= 0.0)
            p->sF = f;
    }

    gd_iso6336_input ii = {.virtual_teeth_1 = g->pinion.virtual_teeth,
                           .virtual_teeth_2 = g->gear.virtual_teeth,
                           .profile_shift_1 = g->pinion.profile_shift,
                           .profile_shift_2 = g->gear.profile_shift,
                           .dedendum_coeff = g->pinion.dedendum_coeff,
                           .pressure_angle_rad = g->normal_pressure_angle_rad,
                           .helix_angle_rad = g->helix_angle_rad,
                           .transverse_contact_ratio = g->transverse_contact_ratio,
                           .face_width_m = g->common_face_width_m,
                           .c_m = in->c_m > 0.0 ? in->c_m : 0.8,
                           .c_r = 1.0,
                           .load_per_width_N_per_m = p->line_load * 1e3};
    gd_iso6336_result ir;
    gd_iso6336_compute(&ii, &ir);
    p->c_prime = ir.c_prime_N_per_mm_um;
    p->c_ga = ir.c_gamma_alpha_N_per_mm_um;

    double pt1, fa1, hb1, pt2, fa2, hb2;
    deviations(p->m_n, p->d1, p->b, s->accuracy_grade, &pt1, &fa1, &hb1);
    deviations(p->m_n, d2, p->b, s->accuracy_grade, &pt2, &fa2, &hb2);
    p->f_pb = in->f_pb_um >= 0.0 ? in->f_pb_um : max_d(pt1, pt2);
    p->f_fa = in->f_falpha_um >= 0.0 ? in->f_falpha_um : max_d(fa1, fa2);
    p->f_Hb = in->f_Hbeta_um >= 0.0 ? in->f_Hbeta_um : max_d(hb1, hb2);
    p->y_alpha = min_d(0.075 * p->f_pb, 3.0);
    p->y_f = min_d(0.075 * p->f_fa, 3.0);
    if (in->tip_relief_um > 0.0) {
        p->C_a = in->tip_relief_um;
    } else {
        const double t = p->sH / 97.0 - 18.45;
        p->C_a = t * t / 18.0 + 1.5;
    }

    p->n_E1 = 30000.0 / (PI * p->z1) * sqrt(p->c_ga / in->reduced_mass_kg_per_mm);
    p->N = in->pinion_speed_rpm / p->n_E1;
    gd_rating_kv_in k = {.line_load_N_per_mm = p->line_load,
                         .c_prime = p->c_prime,
                         .c_gamma_alpha = p->c_ga,
                         .f_pb_eff_um = p->f_pb - p->y_alpha,
                         .f_falpha_eff_um = p->f_fa - p->y_f,
                         .C_a_um = p->C_a,
                         .eps_alpha = g->transverse_contact_ratio,
                         .eps_gamma = g->transverse_contact_ratio + g->overlap_ratio,
                         .resonance_ratio = p->N};
    p->K_v_B = gd_rating_kv_from_range(&k);
    return GD_OK;
}

gd_status gd_rating_kv_method_b(const gd_pair_geometry *g, const gd_rating_input *in,
                                double *K_v, gd_error *err)
{
    assert(g != NULL && in != NULL && K_v != NULL);
    prep p;
    gd_status st = prepare(g, in, &p, err);
    if (st == GD_OK)
        *K_v = p.K_v_B;
    return st;
}

/* Z_B (first = pinion) or Z_D from M_1 or M_2 (ISO 6336-2 §6.2). */
static double single_pair_factor(const gd_pair_geometry *g, bool pinion, double z1, double z2)
{
    const gd_gear_geometry *a = pinion ? &g->pinion : &g->gear;
    const gd_gear_geometry *o = pinion ? &g->gear : &g->pinion;
    const double za = pinion ? z1 : z2, zo = pinion ? z2 : z1;
    const double ea = g->transverse_contact_ratio, eb = g->overlap_ratio;
    const double ra = a->tip_radius_m / a->base_radius_m, ro = o->tip_radius_m / o->base_radius_m;
    const double M = tan(g->working_pressure_angle_rad) /
                     sqrt((sqrt(ra * ra - 1.0) - 2.0 * PI / za) *
                          (sqrt(ro * ro - 1.0) - (ea - 1.0) * 2.0 * PI / zo));
    if (eb >= 1.0 || M <= 1.0)
        return 1.0;
    return eb <= 0.0 ? M : M - eb * (M - 1.0);
}

/* Y_B of the rim (ISO 6336-3 §7.4); 0 for a rim too thin for the formula. */
static double rim_factor(const gd_gear_geometry *a, double bore_radius_m)
{
    if (bore_radius_m <= 0.0)
        return 1.0;
    const double sR = a->root_radius_m - bore_radius_m, ht = a->tip_radius_m - a->root_radius_m;
    const double r = sR / ht;
    if (r >= 1.2)
        return 1.0;
    return r > 0.5 ? 1.6 * log(2.242 / r) : 0.0;
}

static void stresses(const gd_rating_result *r, const prep *p, const gd_rating_spec *s,
                     double K_v, gd_rating_dynamic *d)
{
    d->K_v = K_v;
    const double F_tH_b = p->F_t * r->K_A * K_v * r->K_Hbeta / p->b;
    gd_rating_transverse_factors(r->eps_alpha, r->eps_gamma, r->Z_eps, p->c_ga,
                                 p->f_pb - p->y_alpha, F_tH_b, &d->K_Halpha, &d->K_Falpha);
    const double s0 = r->Z_H * r->Z_E_sqrt_MPa * r->Z_eps * r->Z_beta *
                      sqrt(p->F_t / (p->d1 * p->b) * (p->u + 1.0) / p->u);
    const double kH = sqrt(r->K_A * K_v * r->K_Hbeta * d->K_Halpha);
    const double kF = r->K_A * K_v * r->K_Fbeta * d->K_Falpha;
    const gd_rating_gear *gs[2] = {&r->pinion, &r->gear};
    gd_rating_gear_stress *out[2] = {&d->pinion, &d->gear};
    for (int i = 0; i < 2; i++) {
        const gd_rating_gear *g = gs[i];
        gd_rating_gear_stress *o = out[i];
        o->sigma_H0_MPa = s0;
        o->sigma_H_MPa = g->Z_BD * s0 * kH;
        o->S_H = g->sigma_HP_MPa * s->S_H_min / o->sigma_H_MPa;
        o->sigma_F0_MPa = p->F_t / (p->b * p->m_n) * g->Y_F * g->Y_S * r->Y_beta * g->Y_B * g->Y_DT;
        o->sigma_F_MPa = o->sigma_F0_MPa * kF;
        o->S_F = g->sigma_FP_MPa * s->S_F_min / o->sigma_F_MPa;
    }
}

gd_status gd_rating_compute(const gd_pair_geometry *g, const gd_rating_input *in,
                            double K_v_sim, gd_rating_result *out, gd_error *err)
{
    assert(g != NULL && in != NULL && out != NULL);
    prep p;
    gd_status st = prepare(g, in, &p, err);
    if (st != GD_OK)
        return st;
    if (!(K_v_sim > 0.0) || !isfinite(K_v_sim)) {
        gd_error_set(err, GD_ERR_INPUT,
                     "rating: the simulated dynamic factor is %g (a loaded, solved case has "
                     "max F_n / F_static > 0)",
                     K_v_sim);
        return GD_ERR_INPUT;
    }
    const gd_rating_spec *s = &in->spec;
    gd_rating_result r = {0};
    r.F_t_N = p.F_t;
    r.v_m_per_s = p.v;
    r.u = p.u;
    r.eps_alpha = g->transverse_contact_ratio;
    r.eps_beta = g->overlap_ratio;
    r.eps_gamma = r.eps_alpha + r.eps_beta;
    r.c_prime_N_per_mm_um = p.c_prime;
    r.c_gamma_alpha_N_per_mm_um = p.c_ga;
    r.f_pb_um = p.f_pb;
    r.f_falpha_um = p.f_fa;
    r.f_Hbeta_um = p.f_Hb;
    r.C_a_um = p.C_a;
    r.y_alpha_um = p.y_alpha;
    r.resonance_speed_rpm = p.n_E1;
    r.resonance_ratio_N = p.N;

    const double at = g->transverse_pressure_angle_rad, awt = g->working_pressure_angle_rad;
    const double bb = g->base_helix_angle_rad, beta = g->helix_angle_rad;
    const double ea = r.eps_alpha, eb = r.eps_beta;
    r.Z_H = sqrt(2.0 * cos(bb) * cos(awt) / (cos(at) * cos(at) * sin(awt)));
    const double E = 206000.0, nu = 0.3;
    r.Z_E_sqrt_MPa = sqrt(1.0 / (PI * 2.0 * (1.0 - nu * nu) / E));
    r.Z_eps = eb >= 1.0 ? sqrt(1.0 / ea)
                        : sqrt((4.0 - ea) / 3.0 * (1.0 - eb) + eb / ea);
    r.Z_beta = 1.0 / sqrt(cos(beta));
    r.K_A = s->application_factor;
    if (s->K_Hbeta > 0.0) {
        r.K_Hbeta = s->K_Hbeta;
    } else {
        const double yb = min_d(0.15 * p.f_Hb, 6.0);
        r.K_Hbeta = gd_rating_face_factor(p.f_Hb - yb, 0.85 * p.c_ga, p.line_load);
    }
    const double h1 = (g->pinion.tip_radius_m - g->pinion.root_radius_m) * 1e3;
    const double h2 = (g->gear.tip_radius_m - g->gear.root_radius_m) * 1e3;
    r.K_Fbeta = gd_rating_face_factor_root(r.K_Hbeta, min_d(p.b / h1, p.b / h2));
    gd_rating_lubrication(p.sH, s->nu_40_mm2_per_s, p.v, &r.Z_L, &r.Z_v);
    const double rho1 = g->pinion.base_radius_m * 1e3 * tan(awt);
    const double rho2 = g->gear.base_radius_m * 1e3 * tan(awt);
    r.Z_R = gd_rating_Z_R(p.sH, s->Rz_flank_um, rho1 * rho2 / (rho1 + rho2));
    r.Z_W = 1.0;
    const double eb1 = eb > 1.0 ? 1.0 : eb;
    const double bdeg = beta / DEG > 30.0 ? 30.0 : beta / DEG;
    r.Y_beta = 1.0 - eb1 * bdeg / 120.0;

    const double ean = ea / (cos(bb) * cos(bb));
    double Y_DT = 1.0;
    if (s->accuracy_grade <= 4 && ean > 2.05)
        Y_DT = ean <= 2.5 ? -0.666 * ean + 2.366 : 0.7;

    const gd_gear_geometry *gg[2] = {&g->pinion, &g->gear};
    gd_rating_gear *rg[2] = {&r.pinion, &r.gear};
    const double z[2] = {p.z1, p.z2};
    const double bore[2] = {in->pinion_bore_radius_m, in->gear_bore_radius_m};
    static const char *const bore_key[2] = {"pinion.bore_diameter_mm", "gear.bore_diameter_mm"};
    static const char *const name[2] = {"pinion", "gear"};
    for (int i = 0; i < 2; i++) {
        const gd_gear_geometry *a = gg[i];
        gd_rating_gear *o = rg[i];
        o->life_cycles = i == 0 ? s->required_life_cycles : s->required_life_cycles / p.u;
        o->Z_BD = single_pair_factor(g, i == 0, p.z1, p.z2);
        o->Z_NT = gd_rating_Z_NT(s->material, o->life_cycles);
        o->Z_X = gd_rating_Z_X(s->material, p.m_n);
        o->sigma_H_lim_MPa = p.sH;
        o->sigma_F_lim_MPa = p.sF;
        o->sigma_HP_MPa =
            p.sH * o->Z_NT * r.Z_L * r.Z_v * r.Z_R * r.Z_W * o->Z_X / s->S_H_min;

        gd_rating_tooth t = {.z = z[i],
                             .z_n = a->virtual_teeth,
                             .m_n = p.m_n,
                             .alpha_n = g->normal_pressure_angle_rad,
                             .beta = beta,
                             .beta_b = bb,
                             .d = 2e3 * a->pitch_radius_m,
                             .d_a = 2e3 * a->tip_radius_m,
                             .x = a->profile_shift,
                             .h_fP = a->dedendum_coeff * p.m_n,
                             .rho_fP = s->rack_fillet_radius_coeff * p.m_n,
                             .eps_alpha = ea};
        gd_rating_root root;
        gd_rating_root_factors(&t, &root);
        if (!(root.q_s >= 1.0 && root.q_s < 8.0) || !isfinite(root.Y_F)) {
            char why[200];
            snprintf(why, sizeof why,
                     "%s: notch parameter q_s = %.6g outside [1, 8), where ISO 6336-3's Y_S "
                     "holds",
                     name[i], root.q_s);
            return refuse(err, "rating.rack_fillet_radius_coeff", why);
        }
        o->Y_F = root.Y_F;
        o->Y_S = root.Y_S;
        o->s_Fn_mm = root.s_Fn;
        o->h_Fe_mm = root.h_Fe;
        o->rho_F_mm = root.rho_F;
        o->q_s = root.q_s;
        o->Y_B = rim_factor(a, bore[i]);
        if (o->Y_B <= 0.0) {
            char why[160];
            snprintf(why, sizeof why,
                     "%s: rim thickness under the root below half the tooth depth, "
                     "outside ISO 6336-3's Y_B",
                     name[i]);
            return refuse(err, bore_key[i], why);
        }
        o->Y_DT = Y_DT;
        o->Y_ST = 2.0;
        o->Y_NT = gd_rating_Y_NT(s->material, o->life_cycles);
        o->Y_delta_rel_T = gd_rating_Y_delta_rel_T(s->material, root.q_s);
        o->Y_R_rel_T = gd_rating_Y_R_rel_T(s->material, s->Rz_root_um);
        o->Y_X = gd_rating_Y_X(s->material, p.m_n);
        o->sigma_FP_MPa = p.sF * o->Y_ST * o->Y_NT * o->Y_delta_rel_T * o->Y_R_rel_T * o->Y_X /
                          s->S_F_min;
    }
    stresses(&r, &p, s, p.K_v_B, &r.method_B);
    stresses(&r, &p, s, K_v_sim, &r.simulated);
    *out = r;
    return GD_OK;
}
