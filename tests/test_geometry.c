/* test_geometry.c — gd_geometry against a table of the paper's pair
 * computed from the ISO 21771 formulas (every column, to the digits
 * printed), a profile-shifted pair checked by hand (ISO/TR 6336-30
 * Example 1), the involute and its inverse, and the input errors.
 *
 * Tolerances: a printed value is matched to half a unit of its last digit
 * (the table's own rounding), plus 1e-12 for the arithmetic.
 */
#include "gd_test.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "geardyn/geometry.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The paper's pair: z = 28/70, m_n = 4 mm, alpha_n = 20 deg, b = 70/65 mm. */
static gd_pair_teeth paper_pair(double beta_deg)
{
    gd_pair_teeth t = {0};
    t.normal_module_m = 4e-3;
    t.normal_pressure_angle_rad = 20.0 * DEG;
    t.helix_angle_rad = beta_deg * DEG;
    t.pinion = (gd_gear_teeth){.teeth = 28, .face_width_m = 70e-3, .addendum_coeff = 1.0,
                               .dedendum_coeff = 1.25};
    t.gear = (gd_gear_teeth){.teeth = 70, .face_width_m = 65e-3, .addendum_coeff = 1.0,
                             .dedendum_coeff = 1.25};
    return t;
}

/* |actual - printed| <= half a unit of the printed value's last digit. */
#define assert_printed(actual, printed, decimals) \
    gd_assert_abs((actual), (printed), 0.5 * pow(10.0, -(decimals)) + 1e-12)

typedef struct {
    double beta, m_t, alpha_t, r_p, r_g, r_bp, r_bg, beta_b, r_ap, eps_a, eps_b;
} table_row;

static void test_paper_table(void **state)
{
    (void)state;
    /* ISO 21771 values of the paper's pair (mm and degrees). */
    static const table_row rows[] = {
        {10, 4.06171, 20.2836, 56.8639, 142.1597, 53.3377, 133.3442, 9.3913, 60.8639, 1.68538,
         0.89820},
        {18, 4.20585, 20.9419, 58.8819, 147.2047, 54.9923, 137.4809, 16.8808, 62.8819, 1.60282,
         1.59840},
        {25, 4.41351, 21.8802, 61.7892, 154.4729, 57.3382, 143.3454, 23.3990, 65.7892, 1.49487,
         2.18601},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        const table_row *r = &rows[i];
        gd_pair_teeth t = paper_pair(r->beta);
        gd_pair_geometry g;
        gd_error e = {0};
        assert_int_equal(gd_geometry_resolve(&t, &g, &e), GD_OK);
        assert_printed(g.transverse_module_m * 1e3, r->m_t, 5);
        assert_printed(g.transverse_pressure_angle_rad / DEG, r->alpha_t, 4);
        assert_printed(g.pinion.pitch_radius_m * 1e3, r->r_p, 4);
        assert_printed(g.gear.pitch_radius_m * 1e3, r->r_g, 4);
        assert_printed(g.pinion.base_radius_m * 1e3, r->r_bp, 4);
        assert_printed(g.gear.base_radius_m * 1e3, r->r_bg, 4);
        assert_printed(g.base_helix_angle_rad / DEG, r->beta_b, 4);
        assert_printed(g.pinion.tip_radius_m * 1e3, r->r_ap, 4);
        assert_printed(g.transverse_contact_ratio, r->eps_a, 5);
        assert_printed(g.overlap_ratio, r->eps_b, 5);
        /* Without profile shift the working circle is the reference circle. */
        gd_assert_rel(g.working_pressure_angle_rad, g.transverse_pressure_angle_rad, 1e-13);
        gd_assert_rel(g.centre_distance_m, g.pinion.pitch_radius_m + g.gear.pitch_radius_m,
                      1e-13);
        /* Definitions that tie the columns together. */
        gd_assert_rel(g.transverse_base_pitch_m,
                      PI * g.transverse_module_m * cos(g.transverse_pressure_angle_rad), 1e-15);
        gd_assert_rel(g.length_of_action_m / g.transverse_base_pitch_m,
                      g.transverse_contact_ratio, 1e-15);
        double cb = cos(g.base_helix_angle_rad);
        gd_assert_rel(g.pinion.virtual_teeth, 28.0 / (cb * cb * cos(r->beta * DEG)), 1e-15);
        gd_assert_rel(g.gear.root_radius_m, g.gear.pitch_radius_m - 1.25 * 4e-3, 1e-15);
        gd_assert_rel(g.common_face_width_m, 65e-3, 0.0);
        gd_assert_rel(g.normal_module_m, 4e-3, 0.0);
    }
}

/* ISO/TR 6336-30 Example 1: z = 17/103, m_n = 8 mm, alpha_n = 20 deg,
 * beta = 15.8 deg, x = 0.145/0, b = 100 mm, h_fP = 1.4 m_n; the example
 * prints z_n1 = 18.905, z_n2 = 114.543 and a = 500 mm. */
static void test_profile_shifted_iso_example(void **state)
{
    (void)state;
    gd_pair_teeth t = {0};
    t.normal_module_m = 8e-3;
    t.normal_pressure_angle_rad = 20.0 * DEG;
    t.helix_angle_rad = 15.8 * DEG;
    t.pinion = (gd_gear_teeth){.teeth = 17, .face_width_m = 0.1, .profile_shift = 0.145,
                               .addendum_coeff = 1.0, .dedendum_coeff = 1.4};
    t.gear = (gd_gear_teeth){.teeth = 103, .face_width_m = 0.1, .profile_shift = 0.0,
                             .addendum_coeff = 1.0, .dedendum_coeff = 1.4};
    gd_pair_geometry g;
    gd_error e = {0};
    assert_int_equal(gd_geometry_resolve(&t, &g, &e), GD_OK);
    assert_printed(g.pinion.virtual_teeth, 18.905, 3);
    assert_printed(g.gear.virtual_teeth, 114.543, 3);

    /* The involute equation itself, and the centre distance it implies. */
    const double at = g.transverse_pressure_angle_rad, awt = g.working_pressure_angle_rad;
    gd_assert_rel(gd_geometry_involute(awt) - gd_geometry_involute(at),
                  2.0 * tan(20.0 * DEG) * 0.145 / 120.0, 1e-10);
    gd_assert_rel(g.centre_distance_m * cos(awt),
                  (g.pinion.pitch_radius_m + g.gear.pitch_radius_m) * cos(at), 1e-14);
    /* a_w vs the example's 500 mm: x1 = 0.145 is printed to 3 decimals, and
     * differentiating the involute equation gives da_w/dx = a cos(alpha_t)
     * sin(alpha_wt) / cos^2(alpha_wt) * 2 tan(alpha_n) / ((z1 + z2)
     * tan^2(alpha_wt)) = 7.9 mm, so the rounding of x alone moves a_w by up
     * to 0.0005 * 7.9 mm = 0.004 mm. We get 499.9983 mm. */
    gd_assert_abs(g.centre_distance_m * 1e3, 500.0, 0.004);
    assert_true(g.working_pressure_angle_rad > g.transverse_pressure_angle_rad);
    /* Hand values: m_t = 8 / cos 15.8 deg = 8.314124 mm, r_1 = 70.670057 mm,
     * r_a1 = r_1 + 8 (1 + 0.145) = 79.830057 mm, r_f1 = r_1 - 8 (1.4 - 0.145). */
    assert_printed(g.transverse_module_m * 1e3, 8.314124, 6);
    assert_printed(g.pinion.tip_radius_m * 1e3, 79.830057, 6);
    assert_printed(g.pinion.root_radius_m * 1e3, 70.670057 - 8.0 * 1.255, 6);
    assert_printed(g.gear.tip_radius_m * 1e3, 428.177401 + 8.0, 6);
    gd_assert_rel(g.pinion.profile_shift, 0.145, 0.0);
    gd_assert_rel(g.pinion.dedendum_coeff, 1.4, 0.0);
}

static void test_defaults_for_zero_coefficients(void **state)
{
    (void)state;
    gd_pair_teeth t = paper_pair(18.0);
    t.pinion.addendum_coeff = t.pinion.dedendum_coeff = 0.0;
    gd_pair_geometry g;
    gd_error e = {0};
    assert_int_equal(gd_geometry_resolve(&t, &g, &e), GD_OK);
    gd_assert_rel(g.pinion.addendum_coeff, 1.0, 0.0);
    gd_assert_rel(g.pinion.dedendum_coeff, 1.25, 0.0);
    assert_printed(g.pinion.tip_radius_m * 1e3, 62.8819, 4);
}

static void test_involute(void **state)
{
    (void)state;
    /* inv(20 deg) = tan(20 deg) - 20 deg = 0.36397023426620234 - 0.3490658503988659. */
    gd_assert_rel(gd_geometry_involute(20.0 * DEG), 0.014904383867336446, 1e-14);
    gd_assert_rel(gd_geometry_involute_inverse(0.014904383867336446), 20.0 * DEG, 1e-14);
    /* Round trips. tan a - a ~ a^3/3 cancels: the relative rounding error of
     * inv(a) is about eps a / (a^3/3) = 3 eps / a^2, and inverting (a ~
     * inv^(1/3)) divides it by 3, so a comes back to ~eps / a^2; allow 4x. */
    for (double a = 1e-2; a < 1.55; a *= 1.1)
        gd_assert_rel(gd_geometry_involute_inverse(gd_geometry_involute(a)), a,
                      4.0 * DBL_EPSILON / (a * a) + 4.0 * DBL_EPSILON);
    gd_assert_rel(gd_geometry_involute_inverse(0.0), 0.0, 0.0);
    assert_true(isnan(gd_geometry_involute_inverse(-1e-3)));
    assert_true(isnan(gd_geometry_involute_inverse(INFINITY)));
    /* Large values: a close to pi/2. */
    double a = gd_geometry_involute_inverse(1e6);
    gd_assert_rel(gd_geometry_involute(a), 1e6, 1e-9);
}

/* Resolves t and expects GD_ERR_INPUT with each of the strings in the message. */
static void expect_input_error(const gd_pair_teeth *t, const char *s1, const char *s2)
{
    gd_pair_geometry g;
    gd_error e = {0};
    gd_status st = gd_geometry_resolve(t, &g, &e);
    if (st != GD_ERR_INPUT || strstr(e.message, s1) == NULL ||
        (s2 && strstr(e.message, s2) == NULL))
        print_error("status %d, message \"%s\", expected \"%s\" and \"%s\"\n", (int)st,
                    e.message, s1, s2 ? s2 : "");
    assert_int_equal(st, GD_ERR_INPUT);
    assert_non_null(strstr(e.message, s1));
    if (s2)
        assert_non_null(strstr(e.message, s2));
}

static void test_input_errors(void **state)
{
    (void)state;
    gd_pair_teeth t;

    t = paper_pair(18.0);
    t.normal_module_m = 0.0;
    expect_input_error(&t, "normal module 0 mm", "> 0");

    t = paper_pair(18.0);
    t.pinion.teeth = 4;
    expect_input_error(&t, "pinion: 4 teeth", "at least 5");

    t = paper_pair(45.0);
    expect_input_error(&t, "helix angle 45 deg", "[0, 45)");
    t = paper_pair(-1.0);
    expect_input_error(&t, "helix angle -1 deg", NULL);

    t = paper_pair(18.0);
    t.normal_pressure_angle_rad = 0.0;
    expect_input_error(&t, "normal pressure angle 0 deg", "(0, 45)");
    t.normal_pressure_angle_rad = 45.0 * DEG;
    expect_input_error(&t, "normal pressure angle 45 deg", NULL);

    t = paper_pair(18.0);
    t.gear.face_width_m = 0.0;
    expect_input_error(&t, "gear: face width 0 m", "> 0");

    /* x_p = -2.5: r_a = 58.8819 + 4 (1 - 2.5) = 52.8819 mm < r_b = 54.9923 mm. */
    t = paper_pair(18.0);
    t.pinion.profile_shift = -2.5;
    expect_input_error(&t, "pinion: tip radius 52.8819 mm", "base radius 54.9923 mm");

    /* x_p + x_g = -3: inv(alpha_wt) = 0.017275 + 2 tan 20 deg (-3)/98 < 0. */
    t = paper_pair(18.0);
    t.pinion.profile_shift = -1.5;
    t.gear.profile_shift = -1.5;
    expect_input_error(&t, "x_p + x_g = -3", "no working pressure angle");

    /* x = +0.8/-0.8 with h_a = 0.05: the gear's tip lies 3 mm inside its
     * pitch circle and the path of contact has negative length (-0.901 mm). */
    t = paper_pair(18.0);
    t.pinion.profile_shift = 0.8;
    t.gear.profile_shift = -0.8;
    t.pinion.addendum_coeff = t.gear.addendum_coeff = 0.05;
    expect_input_error(&t, "g_alpha = -0.9012", "<= 0");

    t = paper_pair(18.0);
    t.gear.addendum_coeff = -1.0;
    expect_input_error(&t, "gear: addendum coefficient -1", NULL);

    /* x_p = x_g = 2 at 18 deg: r_ap = 58.8819 + 4 (1 + 2) = 70.8819 mm,
     * alpha_at = acos(54.9923/70.8819) = 39.1247 deg, and the transverse
     * tip thickness 2 r_a ((pi/2 + 4 tan 20 deg)/28 + inv(20.9419 deg)
     * - inv(39.1247 deg)) = -0.736 mm (hand-computed): a pointed tooth. */
    t = paper_pair(18.0);
    t.pinion.profile_shift = t.gear.profile_shift = 2.0;
    expect_input_error(&t, "pinion: pointed teeth", "r_a = 70.8819 mm is -0.73");

    /* x = -1/-1: a_w = 196.021 mm, alpha_wt = 10.91 deg, so the tangent
     * points lie a_w sin(alpha_wt) = 37.12 mm apart; the gear's tip
     * (r_a = r = 147.2047 mm, r_b = 137.4809 mm) runs sqrt(r_a^2 - r_b^2)
     * = 52.61 mm along the line of action, past the pinion's base circle
     * (hand-computed). The formula for g_alpha would give eps_alpha = 2.96. */
    t = paper_pair(18.0);
    t.pinion.profile_shift = t.gear.profile_shift = -1.0;
    expect_input_error(&t, "involute interference: the gear tip", "52.61");
    expect_input_error(&t, "a_w sin(alpha_wt) = 37.12", NULL);

    /* A module of 1e300 mm: r_a^2 overflows; refused before g_alpha = NaN. */
    t = paper_pair(18.0);
    t.normal_module_m = 1e297;
    expect_input_error(&t, "pinion: tip radius", "too large to compute with");

    /* 5 pinion teeth (the smallest the case file allows) against 70: the
     * gear tip runs 62.94 mm, past the pinion's tangent point at 56.37 mm. */
    t = paper_pair(18.0);
    t.pinion.teeth = 5;
    expect_input_error(&t, "involute interference: the gear tip", "56.37");
    /* 14/70 at 18 deg just escapes it (62.94 <= 63.14 mm). */
    t.pinion.teeth = 14;
    gd_pair_geometry g;
    gd_error e = {0};
    assert_int_equal(gd_geometry_resolve(&t, &g, &e), GD_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_table),
        cmocka_unit_test(test_profile_shifted_iso_example),
        cmocka_unit_test(test_defaults_for_zero_coefficients),
        cmocka_unit_test(test_involute),
        cmocka_unit_test(test_input_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
