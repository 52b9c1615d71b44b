/* test_rating.c — the ISO 6336-2/-3 rating (geardyn/rating.h) against
 * ISO/TR 6336-30:2017 Example 1, factor by factor, then the ranges of
 * method B's K_v, the K_Hbeta estimate, the ISO 6336-5 material lines and
 * the refusals of a pair outside the formulas' range.
 *
 * Example 1 (single helical case-carburized pair): m_n 8 mm, alpha_n 20 deg,
 * z 17/103, b 100 mm, x 0.145/0, beta 15.8 deg, a_w 500 mm, basic rack
 * h_fP 1.4 m_n, rho_fP 0.39 m_n (ISO 53 profile D), T_1 9000 N m, n_1 360
 * rpm, K_A 1, K_Hbeta 1.16, nu_40 320 mm2/s, sigma_H,lim 1500 MPa, R_z 6 um
 * (R_a 1 um), L_h 50000 h (N_L1 = 1.08e9), S_H,min 1, C_a 70 um, grade 5.
 *
 * The printed values used here are the pitting side of the example as the
 * open MATLAB class gfsReboucas/Drivetrain (MATISO_6336.m, example_01)
 * lists them from the TR's Annex A; the values were compared, no code was
 * taken. That source lists no bending values: the bending factors below
 * are checked against an independent Python evaluation of ISO 6336-3's
 * method B formulas (the derivation is in the comment of
 * test_example_1_bending), never against invented "printed" digits.
 *
 * The geometry: the example states a = 500 mm and tip diameters 159.66 and
 * 872.35 mm. Our geometry from x = 0.145 gives a_w = 499.9983 mm (x is
 * printed to 3 decimals: test_geometry), eps_alpha = 1.54954. The test
 * takes the example's a, d_a and the eps_alpha = 1.54909 they imply (as
 * test_stiffness does for c_gamma_alpha), so that Z_H, Z_eps and sigma_H0
 * are compared on the example's own data.
 */
#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "geardyn/case.h"
#include "geardyn/geometry.h"
#include "geardyn/rating.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* A value printed with `decimals` decimals: within half a unit of the last. */
#define assert_printed(actual, printed, decimals) \
    gd_assert_abs((actual), (printed), 0.5 * pow(10.0, -(decimals)) + 1e-12)

static gd_pair_geometry example_geometry(void)
{
    gd_pair_teeth t = {0};
    t.normal_module_m = 8e-3;
    t.normal_pressure_angle_rad = 20.0 * DEG;
    t.helix_angle_rad = 15.8 * DEG;
    t.pinion = (gd_gear_teeth){.teeth = 17, .face_width_m = 0.1, .profile_shift = 0.145,
                               .addendum_coeff = 1.0, .dedendum_coeff = 1.4};
    t.gear = (gd_gear_teeth){.teeth = 103, .face_width_m = 0.1, .addendum_coeff = 1.0,
                             .dedendum_coeff = 1.4};
    gd_pair_geometry g;
    gd_error e = {0};
    assert_int_equal(gd_geometry_resolve(&t, &g, &e), GD_OK);
    /* The example's a = 500 mm and d_a = 159.66 / 872.35 mm. */
    const double r1 = g.pinion.pitch_radius_m, r2 = g.gear.pitch_radius_m;
    g.centre_distance_m = 0.5;
    g.working_pressure_angle_rad = acos((r1 + r2) * cos(g.transverse_pressure_angle_rad) / 0.5);
    g.pinion.tip_radius_m = 0.07983;
    g.gear.tip_radius_m = 0.436175;
    const double rb1 = g.pinion.base_radius_m, rb2 = g.gear.base_radius_m;
    g.transverse_contact_ratio = (sqrt(0.07983 * 0.07983 - rb1 * rb1) +
                                  sqrt(0.436175 * 0.436175 - rb2 * rb2) -
                                  0.5 * sin(g.working_pressure_angle_rad)) /
                                 g.transverse_base_pitch_m;
    return g;
}

/* m_red of two solid steel discs (rho 7830 kg/m3) of diameter d_m =
 * (d_a + d_f) / 2, per mm of face width: ISO 6336-1 §6.5.9,
 * m_red = pi rho u^2 d_m1^4 / (8 (u^2 + 1) d_b1^2). */
static double example_reduced_mass(const gd_pair_geometry *g)
{
    const double u = 103.0 / 17.0, rho = 7.83e-6;   /* kg/mm3 */
    const double dm1 = (g->pinion.tip_radius_m + g->pinion.root_radius_m) * 1e3;
    const double db1 = 2e3 * g->pinion.base_radius_m;
    return PI * rho * u * u * pow(dm1, 4) / (8.0 * (u * u + 1.0) * db1 * db1);
}

static gd_rating_input example_input(const gd_pair_geometry *g)
{
    gd_case_spec cs;
    gd_case_spec_defaults(&cs);
    gd_rating_input in = {.torque_N_m = 9000.0,
                          .pinion_speed_rpm = 360.0,
                          .spec = cs.rating,
                          .reduced_mass_kg_per_mm = example_reduced_mass(g),
                          .f_pb_um = -1.0,
                          .f_falpha_um = -1.0,
                          .f_Hbeta_um = -1.0,
                          .tip_relief_um = 70.0,
                          .c_m = 0.8};
    in.spec.sigma_H_lim_MPa = 1500.0;
    /* sigma_F,lim: this test's choice (the stored source lists none). */
    in.spec.sigma_F_lim_MPa = 500.0;
    in.spec.nu_40_mm2_per_s = 320.0;
    in.spec.Rz_flank_um = 6.0;
    in.spec.Rz_root_um = 10.0;
    in.spec.required_life_cycles = 1.08e9;
    in.spec.K_Hbeta = 1.16;
    in.spec.accuracy_grade = 5;
    in.spec.rack_fillet_radius_coeff = 0.39;
    return in;
}

/* sigma_H = 1301.35343 with sigma_H0 = 1206.58207 and K_Hbeta = 1.16 implies
 * the example's unrounded K_v: (1301.35343 / 1206.58207)^2 / 1.16. */
static double example_unrounded_kv(void)
{
    const double r = 1301.35343 / 1206.58207;
    return r * r / 1.16;
}

static void test_example_1_pitting(void **state)
{
    (void)state;
    const gd_pair_geometry g = example_geometry();
    const gd_rating_input in = example_input(&g);
    gd_rating_result r;
    gd_error e = {0};
    assert_int_equal(gd_rating_compute(&g, &in, example_unrounded_kv(), &r, &e), GD_OK);

    assert_printed(r.F_t_N, 127352.0, 0);
    assert_printed(r.v_m_per_s, 2.664, 3);
    assert_printed(r.c_prime_N_per_mm_um, 12.37047, 5);
    assert_printed(r.c_gamma_alpha_N_per_mm_um, 17.46485, 5);
    assert_printed(r.Z_H, 2.39533, 5);
    assert_printed(r.Z_E_sqrt_MPa, 189.81170, 5);
    assert_printed(r.Z_eps, 0.803, 3);
    assert_printed(r.Z_beta, 1.01944, 5);
    assert_printed(r.pinion.Z_BD, 1.0, 5);   /* Z_B: eps_beta = 1.0834 >= 1 */
    assert_printed(r.gear.Z_BD, 1.0, 5);     /* Z_D */
    assert_printed(r.method_B.K_v, 1.003, 3);
    assert_printed(r.method_B.K_Halpha, 1.0, 5);
    assert_printed(r.method_B.K_Falpha, 1.0, 5);
    assert_printed(r.K_Hbeta, 1.16, 5);      /* given, as in the example */
    /* K_Fbeta: the example prints 1.12803; K_Hbeta^N_F with b/h = 100 / 19.2
     * (h = h_aP + h_fP = 2.4 m_n, ISO 6336-1 §7) gives 1.16^0.81376 =
     * 1.128375. The print corresponds to h = 19.44 mm; the text's h is the
     * tooth depth, which we follow (0.03 % apart). */
    const double bh = 100.0 / ((g.pinion.tip_radius_m - g.pinion.root_radius_m) * 1e3);
    gd_assert_abs(bh, 100.0 / 19.2, 2e-5);   /* the example's d_a1: h = 19.19994 mm */
    gd_assert_abs(r.K_Fbeta, pow(1.16, bh * bh / (1.0 + bh + bh * bh)), 1e-15);
    gd_assert_rel(r.K_Fbeta, 1.12803, 4e-4);
    assert_printed(r.pinion.Z_NT, 0.91, 2);
    assert_printed(r.gear.Z_NT, 0.962, 3);
    assert_printed(r.pinion.Z_X, 1.0, 5);
    assert_printed(r.Z_W, 1.0, 5);
    assert_printed(r.Z_R, 0.96599, 5);
    assert_printed(r.Z_v, 0.96911, 5);
    assert_printed(r.Z_L, 1.04739, 5);
    assert_printed(r.pinion.sigma_HP_MPa, 1338.48050, 4);
    assert_printed(r.gear.sigma_HP_MPa, 1414.52551, 4);
    assert_printed(r.method_B.pinion.sigma_H0_MPa, 1206.58207, 4);
    /* sigma_H and S_H with the example's unrounded K_v (through the
     * "simulated" slot, which takes any K_v): the printed digits. */
    assert_printed(r.simulated.pinion.sigma_H_MPa, 1301.35343, 4);
    assert_printed(r.simulated.gear.sigma_H_MPa, 1301.35343, 4);
    assert_printed(r.simulated.pinion.S_H, 1.02853, 5);
    assert_printed(r.simulated.gear.S_H, 1.08696, 5);
    /* With our method B K_v (1.003354: ISO 1328-1 deviations at the exact
     * d, the example's table values are not stored) sigma_H is 0.027 %
     * higher: 1301.7059, S_H 1.02825 and 1.08667. */
    gd_assert_rel(r.method_B.pinion.sigma_H_MPa, 1301.35343, 3e-4);
    gd_assert_rel(r.method_B.pinion.S_H, 1.02853, 3e-4);
    gd_assert_rel(r.method_B.gear.S_H, 1.08696, 3e-4);
    gd_assert_rel(r.method_B.pinion.sigma_H_MPa,
                  r.method_B.pinion.sigma_H0_MPa * sqrt(r.method_B.K_v * 1.16), 1e-14);
}

/* The bending side against an independent Python evaluation of the ISO
 * 6336-3 method B formulas (float64, the 30-degree tangent by 200 fixed-point
 * steps) on the example's data, E = pi/4 m_n - h_fP tan(alpha_n) - (1 -
 * sin(alpha_n)) rho_fP / cos(alpha_n) = -3.0345 mm, G = 0.39 - 1.4 + x:
 *   pinion: z_n 18.90512, theta 0.4780, s_Fn 16.18225 mm, rho_F 4.64929 mm,
 *           h_Fe 8.43222 mm, q_s 1.74029: Y_F 1.556822, Y_S 1.824397
 *   gear:   z_n 114.54280, s_Fn 18.81778 mm, rho_F 3.94495 mm, h_Fe 9.86661
 *           mm, q_s 2.38504: Y_F 1.336751, Y_S 2.074924
 *   Y_beta = 1 - 1 * 15.8 / 120 = 0.868333 (eps_beta = 1.0834 taken as 1)
 *   Y_NT: N_L 1.08e9 / 1.7825e8 on the case-hardened line 3e6 -> 1.0,
 *         1e10 -> 0.85: 0.888760, 0.921424
 *   Y_delta_rel_T: rho' = 0.003 mm: 0.992311, 0.998905
 *   Y_R_rel_T (R_z 10 um) = 1.674 - 0.529 * 11^0.1 = 1.001651; Y_X = 1.05 - 0.08
 *   sigma_F0 = F_t / (b m_n) Y_F Y_S Y_beta = 159.19048 * ... = 392.610 (pinion),
 *   383.404 (gear) MPa; sigma_FP = 500 * 2 * Y_NT Y_delta Y_R Y_X = 856.880,
 *   894.276 MPa. */
static void test_example_1_bending(void **state)
{
    (void)state;
    const gd_pair_geometry g = example_geometry();
    const gd_rating_input in = example_input(&g);
    gd_rating_result r;
    gd_error e = {0};
    assert_int_equal(gd_rating_compute(&g, &in, 1.2, &r, &e), GD_OK);
    gd_assert_abs(r.pinion.s_Fn_mm, 16.18225, 5e-6);
    gd_assert_abs(r.pinion.rho_F_mm, 4.64929, 5e-6);
    gd_assert_abs(r.pinion.h_Fe_mm, 8.43222, 5e-6);
    gd_assert_abs(r.gear.s_Fn_mm, 18.81778, 5e-6);
    gd_assert_abs(r.gear.h_Fe_mm, 9.86661, 5e-6);
    gd_assert_abs(r.pinion.Y_F, 1.556822, 5e-7);
    gd_assert_abs(r.pinion.Y_S, 1.824397, 5e-7);
    gd_assert_abs(r.gear.Y_F, 1.336751, 5e-7);
    gd_assert_abs(r.gear.Y_S, 2.074924, 5e-7);
    gd_assert_abs(r.Y_beta, 0.868333, 5e-7);
    gd_assert_abs(r.pinion.Y_B, 1.0, 0.0);
    gd_assert_abs(r.pinion.Y_DT, 1.0, 0.0);
    gd_assert_abs(r.pinion.Y_ST, 2.0, 0.0);
    gd_assert_abs(r.pinion.Y_NT, 0.888760, 5e-7);
    gd_assert_abs(r.gear.Y_NT, 0.921424, 5e-7);
    gd_assert_abs(r.pinion.Y_delta_rel_T, 0.992311, 5e-7);
    gd_assert_abs(r.gear.Y_delta_rel_T, 0.998905, 5e-7);
    gd_assert_abs(r.pinion.Y_R_rel_T, 1.001651, 5e-7);
    gd_assert_abs(r.pinion.Y_X, 0.97, 1e-15);
    gd_assert_abs(r.method_B.pinion.sigma_F0_MPa, 392.610, 5e-4);
    gd_assert_abs(r.method_B.gear.sigma_F0_MPa, 383.404, 5e-4);
    gd_assert_abs(r.pinion.sigma_FP_MPa, 856.880, 5e-4);
    gd_assert_abs(r.gear.sigma_FP_MPa, 894.276, 5e-4);
    /* sigma_F = sigma_F0 K_A K_v K_Fbeta K_Falpha, S_F = sigma_FP S_F,min / sigma_F,
     * with each K_v. */
    const gd_rating_dynamic *d[2] = {&r.method_B, &r.simulated};
    for (int i = 0; i < 2; i++) {
        gd_assert_rel(d[i]->pinion.sigma_F_MPa,
                      d[i]->pinion.sigma_F0_MPa * d[i]->K_v * r.K_Fbeta * d[i]->K_Falpha, 1e-14);
        gd_assert_rel(d[i]->gear.S_F, r.gear.sigma_FP_MPa / d[i]->gear.sigma_F_MPa, 1e-14);
    }
    gd_assert_rel(r.simulated.K_v, 1.2, 0.0);
    gd_assert_abs(r.method_B.pinion.S_F, 856.880 / (392.610 * 1.003354 * 1.128375), 1e-4);
}

/* Method B's ranges: the speed moves N = n_1 / n_E1 through the
 * subcritical, main, intermediate and supercritical ranges; each K_v is the
 * formula of ISO 6336-1 §6.5 evaluated here from the result's c' and
 * deviations (eps_gamma = 2.63 > 2: the C_v of Table 8's second column). */
static void test_kv_ranges(void **state)
{
    (void)state;
    const gd_pair_geometry g = example_geometry();
    gd_rating_input in = example_input(&g);
    gd_rating_result r;
    gd_error e = {0};
    assert_int_equal(gd_rating_compute(&g, &in, 1.0, &r, &e), GD_OK);
    const double eg = r.eps_gamma, w = r.F_t_N / 100.0, cp = r.c_prime_N_per_mm_um;
    gd_assert_rel(eg, 1.549090 + 1.083369, 1e-6);
    const double yf = fmin(0.075 * r.f_falpha_um, 3.0);
    const double Bp = cp * (r.f_pb_um - r.y_alpha_um) / w, Bf = cp * (r.f_falpha_um - yf) / w;
    const double Bk = fabs(1.0 - cp * 70.0 / w);
    const double cv2 = 0.57 / (eg - 0.3), cv3 = 0.096 / (eg - 1.56);
    const double cv4 = (0.57 - 0.05 * eg) / (eg - 1.44), cv6 = 0.12 / (eg - 1.74);
    const double cv7 = 1.0;   /* eps_gamma > 2.5 */
    const double main = 0.32 * Bp + cv2 * Bf + cv4 * Bk + 1.0;
    const double super = 0.47 * Bp + cv6 * Bf + cv7;
    /* The example's own speed: subcritical, N = 0.0396. */
    gd_assert_abs(r.resonance_ratio_N, 0.0396, 5e-5);
    gd_assert_rel(r.method_B.K_v, r.resonance_ratio_N * (0.32 * Bp + cv2 * Bf + cv3 * Bk) + 1.0,
                  1e-13);
    const double nE = r.resonance_speed_rpm;
    const double N[4] = {1.0, 1.3, 2.0, 0.85};
    const double want[4] = {main, super + (main - super) * (1.5 - 1.3) / 0.35, super, main};
    for (int i = 0; i < 3; i++) {
        in.pinion_speed_rpm = N[i] * nE;
        double kv;
        assert_int_equal(gd_rating_kv_method_b(&g, &in, &kv, &e), GD_OK);
        gd_assert_rel(kv, want[i], 1e-12);
    }
    /* At N_S = 0.85 (a line load above 100 N/mm) the subcritical formula
     * still applies; just above it, the main resonance value. */
    in.pinion_speed_rpm = 0.85 * nE * (1.0 - 1e-9);
    double kv;
    assert_int_equal(gd_rating_kv_method_b(&g, &in, &kv, &e), GD_OK);
    gd_assert_rel(kv, 0.85 * (0.32 * Bp + cv2 * Bf + cv3 * Bk) + 1.0, 1e-8);
    in.pinion_speed_rpm = 0.85 * nE * (1.0 + 1e-9);
    assert_int_equal(gd_rating_kv_method_b(&g, &in, &kv, &e), GD_OK);
    gd_assert_rel(kv, want[3], 1e-12);
}

/* K_Hbeta `estimate`: F_beta_x = f_Hbeta (grade 5, ISO 1328-1 at the
 * gear's d = 856.35 mm, b = 100 mm: (0.07 sqrt(d) + 0.45 sqrt(b) + 3) =
 * 9.5484 um), y_beta = 0.15 F_beta_x, c_gamma_beta = 0.85 c_gamma_alpha,
 * F_m / b = F_t / b = 1273.52 N/mm: 1 + c_gamma_beta F_beta_y / (2 F_m / b). */
static void test_face_factor_estimate(void **state)
{
    (void)state;
    const gd_pair_geometry g = example_geometry();
    gd_rating_input in = example_input(&g);
    in.spec.K_Hbeta = 0.0;
    gd_rating_result r;
    gd_error e = {0};
    assert_int_equal(gd_rating_compute(&g, &in, 1.0, &r, &e), GD_OK);
    const double d2 = 103.0 * 8.0 / cos(15.8 * DEG);
    const double fHb = 0.07 * sqrt(d2) + 0.45 * 10.0 + 3.0;
    gd_assert_abs(r.f_Hbeta_um, fHb, 1e-12);
    gd_assert_abs(fHb, 9.5484, 5e-5);
    const double want = 1.0 + 0.85 * r.c_gamma_alpha_N_per_mm_um * 0.85 * fHb /
                                  (2.0 * r.F_t_N / 100.0);
    gd_assert_rel(r.K_Hbeta, want, 1e-14);
    gd_assert_abs(r.K_Hbeta, 1.0473, 5e-5);
}

static void test_material_lines(void **state)
{
    (void)state;
    double h, f;
    gd_error e = {0};
    const struct {
        gd_rating_material m;
        gd_rating_quality q;
        double hv, H, F;
    } rows[] = {
        {GD_RATING_CASE_HARDENED, GD_RATING_ML, 600.0, 1300.0, 312.0},
        {GD_RATING_CASE_HARDENED, GD_RATING_MQ, 700.0, 1500.0, 425.0},
        {GD_RATING_CASE_HARDENED, GD_RATING_ME, 800.0, 1650.0, 525.0},
        {GD_RATING_NITRIDED, GD_RATING_ML, 650.0, 1125.0, 270.0},
        {GD_RATING_NITRIDED, GD_RATING_MQ, 800.0, 1250.0, 420.0},
        {GD_RATING_NITRIDED, GD_RATING_ME, 900.0, 1450.0, 468.0},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        assert_int_equal(gd_rating_material_limits(rows[i].m, rows[i].q, rows[i].hv, &h, &f, &e),
                         GD_OK);
        gd_assert_abs(h, rows[i].H, 0.0);
        gd_assert_abs(f, rows[i].F, 0.0);
    }
    assert_int_equal(gd_rating_material_limits(GD_RATING_CASE_HARDENED, GD_RATING_MQ, 599.0, &h,
                                               &f, &e),
                     GD_ERR_INPUT);
    assert_string_equal(e.key, "rating.hardness_HV");
    assert_non_null(strstr(e.message, "HV 600 to 800"));
}

static void expect_refused(const gd_pair_geometry *g, const gd_rating_input *in,
                           const char *key, const char *words)
{
    gd_rating_result r;
    gd_error e;
    gd_error_init(&e);
    if (gd_rating_compute(g, in, 1.0, &r, &e) != GD_ERR_INPUT)
        fail_msg("not refused: expected %s (%s)", key, words);
    assert_string_equal(e.key, key);
    if (strstr(e.message, words) == NULL)
        fail_msg("message '%s' lacks '%s'", e.message, words);
}

static void test_refusals(void **state)
{
    (void)state;
    const gd_pair_geometry g0 = example_geometry();
    const gd_rating_input in0 = example_input(&g0);
    gd_pair_geometry g = g0;
    gd_rating_input in = in0;
    g.helix_angle_rad = 31.0 * DEG;
    expect_refused(&g, &in, "pair.helix_angle_deg", "31 deg > 30 deg");
    g = g0;
    g.transverse_contact_ratio = 0.98;
    expect_refused(&g, &in, "pinion.addendum_coeff,gear.addendum_coeff", "0.98 outside [1, 2.5)");
    g = g0;
    g.pinion.profile_shift = 1.5;
    g.gear.profile_shift = 0.6;
    expect_refused(&g, &in, "pinion.profile_shift,gear.profile_shift", "2.1 outside [-0.5, 2]");
    g = g0;
    in.torque_N_m = 0.0;
    expect_refused(&g, &in, "operation.pinion_torque_N_m", "positive driving torque");
    in.torque_N_m = -10.0;
    expect_refused(&g, &in, "operation.pinion_torque_N_m", "-10 N m");
    in = in0;
    const double ht = g.pinion.tip_radius_m - g.pinion.root_radius_m;
    in.pinion_bore_radius_m = g.pinion.root_radius_m - 0.4 * ht;   /* s_R / h_t = 0.4 */
    expect_refused(&g, &in, "pinion.bore_diameter_mm", "rim thickness");
    in = in0;
    gd_rating_result r;
    gd_error e = {0};
    assert_int_equal(gd_rating_compute(&g, &in, NAN, &r, &e), GD_ERR_INPUT);
    /* A rim of s_R / h_t = 0.8: Y_B = 1.6 ln(2.242 / 0.8). */
    in.pinion_bore_radius_m = g.pinion.root_radius_m - 0.8 * ht;
    gd_error_init(&e);
    assert_int_equal(gd_rating_compute(&g, &in, 1.0, &r, &e), GD_OK);
    gd_assert_rel(r.pinion.Y_B, 1.6 * log(2.242 / 0.8), 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example_1_pitting),
        cmocka_unit_test(test_example_1_bending),
        cmocka_unit_test(test_kv_ranges),
        cmocka_unit_test(test_face_factor_estimate),
        cmocka_unit_test(test_material_lines),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
