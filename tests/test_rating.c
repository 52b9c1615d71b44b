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
 * The [rating] section (load, defaults, refusals word for word), rating.json
 * against the library on the solved case (K_v,sim = summary.json's
 * dynamic_factor, bit for bit; the exact top-level layout; also for a twin
 * solved once), no rating.json without [rating], and a sweep's rating.csv.
 *
 * The geometry: the example states a = 500 mm and tip diameters 159.66 and
 * 872.35 mm. Our geometry from x = 0.145 gives a_w = 499.9983 mm (x is
 * printed to 3 decimals: test_geometry), eps_alpha = 1.54954. The test
 * takes the example's a, d_a and the eps_alpha = 1.54909 they imply (as
 * test_stiffness does for c_gamma_alpha), so that Z_H, Z_eps and sigma_H0
 * are compared on the example's own data.
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "gd_rating_output.h"
#include "geardyn/case.h"
#include "geardyn/casefile.h"
#include "geardyn/geometry.h"
#include "geardyn/model.h"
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

/* ---- the case file and the files ------------------------------------ */

static char work[256];

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_rating_XXXXXX");
    return mkdtemp(work) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

/* work/name.ini = tests/data/bad_inputs/base.ini (40 lines: extra starts
 * at line 41) with extra appended. */
static void write_case(const char *name, const char *extra, char *path, size_t cap)
{
    char *base = gd_test_read_file(GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini", NULL);
    assert_non_null(base);
    snprintf(path, cap, "%s/%s.ini", work, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(base, f);
    fputs(extra, f);
    fclose(f);
    free(base);
}

static void expect_load_error(const char *extra, const char *message)
{
    char path[512];
    write_case("bad", extra, path, sizeof path);
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_ERR_INPUT);
    char want[1024];
    snprintf(want, sizeof want, "%s/bad.ini:%s", work, message);
    assert_string_equal(err.message, want);
}

static void format_is(const gd_case_spec *c, const char *key, const char *want)
{
    char buf[64];
    gd_error e = {0};
    assert_int_equal(gd_casefile_format_value(c, key, buf, sizeof buf, &e), GD_OK);
    assert_string_equal(buf, want);
}

static void test_section(void **state)
{
    (void)state;
    char path[512];
    gd_case_list list;
    gd_error e = {0};
    write_case("plain", "", path, sizeof path);
    assert_int_equal(gd_casefile_load(path, &list, &e), GD_OK);
    assert_false(list.cases[0].rating.enabled);
    gd_case_list_fini(&list);

    write_case("defaults", "[rating]\n", path, sizeof path);
    assert_int_equal(gd_casefile_load(path, &list, &e), GD_OK);
    const gd_rating_spec *d = &list.cases[0].rating;
    assert_true(d->enabled);
    gd_assert_abs(d->application_factor, 1.0, 0.0);
    assert_int_equal(d->material, GD_RATING_CASE_HARDENED);
    assert_int_equal(d->quality, GD_RATING_MQ);
    gd_assert_abs(d->hardness_HV, 700.0, 0.0);
    gd_assert_abs(d->sigma_H_lim_MPa, 0.0, 0.0);
    gd_assert_abs(d->nu_40_mm2_per_s, 220.0, 0.0);
    gd_assert_abs(d->Rz_flank_um, 3.0, 0.0);
    gd_assert_abs(d->Rz_root_um, 10.0, 0.0);
    gd_assert_abs(d->required_life_cycles, 1e9, 0.0);
    gd_assert_abs(d->K_Hbeta, 0.0, 0.0);
    gd_assert_abs(d->S_H_min, 1.0, 0.0);
    assert_int_equal(d->accuracy_grade, 6);
    gd_assert_abs(d->rack_fillet_radius_coeff, 0.38, 0.0);
    format_is(&list.cases[0], "rating.K_Hbeta", "estimate");
    format_is(&list.cases[0], "rating.sigma_F_lim_MPa", "material");
    format_is(&list.cases[0], "rating.material", "case_hardened");
    gd_case_list_fini(&list);

    /* Every case of the file, a study's too. */
    write_case("set",
               "[rating]\napplication_factor = 1.25\nmaterial = nitrided\nquality = ME\n"
               "hardness_HV = 800\nsigma_F_lim_MPa = 400\nK_Hbeta = 1.3\nS_F_min = 1.4\n"
               "accuracy_grade = 7\nrack_fillet_radius_coeff = 0.25\n"
               "[study t]\noperation.pinion_torque_N_m = 50, 150\n",
               path, sizeof path);
    assert_int_equal(gd_casefile_load(path, &list, &e), GD_OK);
    assert_int_equal(list.count, 2);
    for (size_t i = 0; i < list.count; i++) {
        const gd_rating_spec *r = &list.cases[i].rating;
        assert_true(r->enabled);
        gd_assert_abs(r->application_factor, 1.25, 0.0);
        assert_int_equal(r->material, GD_RATING_NITRIDED);
        assert_int_equal(r->quality, GD_RATING_ME);
        gd_assert_abs(r->sigma_F_lim_MPa, 400.0, 0.0);
        gd_assert_abs(r->K_Hbeta, 1.3, 0.0);
        gd_assert_abs(r->S_F_min, 1.4, 0.0);
        assert_int_equal(r->accuracy_grade, 7);
        gd_assert_abs(r->rack_fillet_radius_coeff, 0.25, 0.0);
    }
    format_is(&list.cases[1], "rating.quality", "ME");
    format_is(&list.cases[1], "rating.K_Hbeta", "1.3");
    gd_case_list_fini(&list);
}

static void test_section_errors(void **state)
{
    (void)state;
    expect_load_error("[rating]\napplication_factor = 0.5\n",
                      "42: application_factor = 0.5: must be in [1, 4]");
    expect_load_error("[rating]\nmaterial = carburised\n",
                      "42: material = carburised: must be one of case_hardened, nitrided");
    expect_load_error("[rating]\nK_Hbeta = 0.9\n",
                      "42: K_Hbeta = 0.9: must be 'estimate' or a number in [1, 5]");
    expect_load_error("[rating]\nsigma_H_lim_MPa = high\n",
                      "42: sigma_H_lim_MPa = high: must be 'material' or a number in [200, 2500]");
    expect_load_error("[rating]\naccuracy_grade = 13\n",
                      "42: accuracy_grade = 13: must be an integer in [1, 12]");
    expect_load_error("[rating]\nRz_root_um = 50\n", "42: Rz_root_um = 50: must be in [1, 40]");
    expect_load_error("[rating]\nS_H_min = 1\nS_H_min = 1.2\n",
                      "43: S_H_min is set twice in [rating] (first at line 42)");
    expect_load_error("[rating]\nhardness_HV = 550\n",
                      "42: hardness_HV = 550: [rating]: the ISO 6336-5 case-hardened lines cover "
                      "HV 600 to 800; give sigma_H_lim_MPa and sigma_F_lim_MPa for another "
                      "hardness");
    /* Given limits: the hardness is not read. */
    char path[512];
    write_case("given", "[rating]\nhardness_HV = 550\nsigma_H_lim_MPa = 1200\n"
               "sigma_F_lim_MPa = 350\n", path, sizeof path);
    gd_case_list list;
    gd_error e = {0};
    assert_int_equal(gd_casefile_load(path, &list, &e), GD_OK);
    gd_case_list_fini(&list);
    expect_load_error("[rating]\nmaterial = nitrided\nhardness_HV = 620\n",
                      "43: hardness_HV = 620: [rating]: the ISO 6336-5 nitrided lines cover HV "
                      "650 to 900; give sigma_H_lim_MPa and sigma_F_lim_MPa for another hardness");
    expect_load_error("[rating]\nmaterial = nitrided\n[study h]\nrating.hardness_HV = 700\n",
                      "44: study 'h': rating.hardness_HV cannot be varied: [rating] applies to "
                      "every case of the file");
    expect_load_error("[rating]\n[study s]\npair.helix_angle_deg = 10, 35\n",
                      "43: study 's': pair.helix_angle_deg = 35: [rating]: the rating needs a "
                      "helix angle <= 30 deg (ISO 6336-3's Y_beta holds up to 30 deg)");
    expect_load_error("[rating]\n[study s]\noperation.pinion_torque_N_m = 100, 0\n",
                      "43: study 's': operation.pinion_torque_N_m = 0: [rating]: the rating "
                      "needs a positive driving torque");
    expect_load_error("[gear]\nprofile_shift = -0.6\n[rating]\n",
                      "42: profile_shift = -0.6: [rating]: x1 + x2 = -0.6 outside [-0.5, 2], "
                      "where ISO 6336-1 Table 9's c' (for method B K_v) holds");

    expect_load_error("[gear]\nprofile_shift = 0.6\n[pinion]\nprofile_shift = 1.5\n[rating]\n",
                      "44: profile_shift = 1.5: [rating]: x1 + x2 = 2.1 outside [-0.5, 2], where "
                      "ISO 6336-1 Table 9's c' (for method B K_v) holds");
    /* eps_alpha by hand: z 28/70, m_n 4, beta 18 deg, h_a 0.3 m_n, a = r1 + r2:
     * g_alpha / (pi m_t cos(alpha_t)) = 0.52062. */
    expect_load_error("[pinion]\naddendum_coeff = 0.3\n[gear]\naddendum_coeff = 0.3\n"
                      "[rating]\n",
                      "42: addendum_coeff = 0.3: [rating]: case 'base': eps_alpha = 0.52062 "
                      "outside [1, 2.5), where ISO 6336-2's Z_eps and ISO 6336-1's method B K_v "
                      "hold");
}

static cJSON *read_json(const char *path)
{
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_non_null(j);
    return j;
}

static double num_at(const cJSON *o, const char *a, const char *b, const char *c)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, a);
    if (b != NULL)
        x = cJSON_GetObjectItemCaseSensitive(x, b);
    if (c != NULL)
        x = cJSON_GetObjectItemCaseSensitive(x, c);
    assert_true(cJSON_IsNumber(x));
    return x->valuedouble;
}

static void keys_are(const cJSON *o, const char *const *names, size_t n)
{
    size_t i = 0;
    for (const cJSON *c = o->child; c != NULL; c = c->next, i++) {
        assert_true(i < n);
        assert_string_equal(c->string, names[i]);
    }
    assert_int_equal(i, n);
}

/* geardyn run; returns its stderr (the caller frees). */
static char *run_ok(const char *ini, const char *out)
{
    char cmd[2048], log[600];
    snprintf(log, sizeof log, "%s.log", out);
    snprintf(cmd, sizeof cmd, "'%s' run '%s' --out '%s' --no-response 2>'%s'", GD_GEARDYN_EXE,
             ini, out, log);
    assert_int_equal(system(cmd), 0);
    char *text = gd_test_read_file(log, NULL);
    assert_non_null(text);
    return text;
}

static bool exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* rating.json of the base case and of a twin (a study over case.title:
 * both cases are one solve) against the library on the model. */
static void test_rating_json(void **state)
{
    (void)state;
    char ini[512], out[600], path[800];
    write_case("plain", "", ini, sizeof ini);
    snprintf(out, sizeof out, "%s/plain-out", work);
    char *said = run_ok(ini, out);
    assert_null(strstr(said, "rating.json"));
    free(said);
    snprintf(path, sizeof path, "%s/base/summary.json", out);
    assert_true(exists(path));
    snprintf(path, sizeof path, "%s/base/rating.json", out);
    assert_false(exists(path));

    write_case("rated", "[rating]\n[study twin]\ncase.title = one, two\nids = one, two\n", ini,
               sizeof ini);
    snprintf(out, sizeof out, "%s/rated-out", work);
    said = run_ok(ini, out);
    assert_non_null(strstr(said, "geardyn: one: wrote "));
    assert_non_null(strstr(said, "summary.json, spectrum.csv, modes.json, rating.json; "));
    free(said);
    gd_case_list list;
    gd_error e = {0};
    assert_int_equal(gd_casefile_load(ini, &list, &e), GD_OK);
    assert_int_equal(list.count, 2);
    for (size_t i = 0; i < list.count; i++) {
        const char *id = list.cases[i].id;
        snprintf(path, sizeof path, "%s/%s/summary.json", out, id);
        cJSON *sum = read_json(path);
        const double kv_sim = num_at(sum, "dynamic_factor", NULL, NULL);
        cJSON_Delete(sum);
        snprintf(path, sizeof path, "%s/%s/rating.json", out, id);
        cJSON *j = read_json(path);
        static const char *const top[] = {"case", "standard", "operating", "factors",
                                          "pinion", "gear", "dynamic"};
        keys_are(j, top, 7);
        assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "case")->valuestring, id);
        assert_string_equal(cJSON_GetObjectItemCaseSensitive(j, "standard")->valuestring,
                            "ISO 6336-1:2019, ISO 6336-2:2019, ISO 6336-3:2019 (method B)");
        static const char *const op[] = {"torque_N_m", "pinion_speed_rpm", "F_t_N", "v_m_per_s",
                                         "u"};
        keys_are(cJSON_GetObjectItemCaseSensitive(j, "operating"), op, 5);
        const cJSON *dyn = cJSON_GetObjectItemCaseSensitive(j, "dynamic");
        static const char *const dk[] = {"method_B", "simulated"};
        keys_are(dyn, dk, 2);
        static const char *const sk[] = {"K_v", "definition", "K_Halpha", "K_Falpha", "pinion",
                                         "gear"};
        const cJSON *sim = cJSON_GetObjectItemCaseSensitive(dyn, "simulated");
        keys_are(sim, sk, 6);
        assert_string_equal(cJSON_GetObjectItemCaseSensitive(sim, "definition")->valuestring,
                            "max F_n / F_static over the steady window");
        static const char *const gk[] = {"sigma_H0_MPa", "sigma_H_MPa", "S_H",
                                         "sigma_F0_MPa", "sigma_F_MPa", "S_F"};
        keys_are(cJSON_GetObjectItemCaseSensitive(sim, "gear"), gk, 6);
        assert_non_null(cJSON_GetObjectItemCaseSensitive(
            cJSON_GetObjectItemCaseSensitive(j, "gear"), "Z_D"));
        assert_non_null(cJSON_GetObjectItemCaseSensitive(
            cJSON_GetObjectItemCaseSensitive(j, "pinion"), "Z_B"));

        /* The library on the resolved case, with the summary's K_v,sim. */
        gd_model m;
        assert_int_equal(gd_model_resolve(&list.cases[i], &m, &e), GD_OK);
        gd_rating_input in;
        gd_rating_output_input(&m, &in);
        gd_rating_result r;
        assert_int_equal(gd_rating_compute(&m.geometry, &in, kv_sim, &r, &e), GD_OK);
        gd_model_fini(&m);
        gd_assert_abs(num_at(j, "dynamic", "simulated", "K_v"), kv_sim, 0.0);
        gd_assert_abs(num_at(j, "dynamic", "method_B", "K_v"), r.method_B.K_v, 0.0);
        gd_assert_abs(num_at(j, "factors", "Z_H", NULL), r.Z_H, 0.0);
        gd_assert_abs(num_at(j, "factors", "K_Hbeta", NULL), r.K_Hbeta, 0.0);
        gd_assert_abs(num_at(j, "pinion", "Y_F", NULL), r.pinion.Y_F, 0.0);
        gd_assert_abs(num_at(j, "gear", "sigma_HP_MPa", NULL), r.gear.sigma_HP_MPa, 0.0);
        gd_assert_abs(num_at(j, "operating", "F_t_N", NULL), r.F_t_N, 0.0);
        const cJSON *mb = cJSON_GetObjectItemCaseSensitive(dyn, "method_B");
        gd_assert_abs(num_at(mb, "pinion", "S_H", NULL), r.method_B.pinion.S_H, 0.0);
        gd_assert_abs(num_at(mb, "gear", "S_F", NULL), r.method_B.gear.S_F, 0.0);
        gd_assert_abs(num_at(sim, "pinion", "S_F", NULL), r.simulated.pinion.S_F, 0.0);
        gd_assert_abs(num_at(sim, "K_Halpha", NULL, NULL), r.simulated.K_Halpha, 0.0);
        /* The paper's pair at 18 deg, 100 N m, 300 rpm: a subcritical
         * method B K_v a little above 1, and the simulated one near 1. */
        gd_assert_abs(r.method_B.K_v, 1.0964, 5e-5);
        assert_true(kv_sim > 0.99 && kv_sim < 1.1);
        cJSON_Delete(j);
    }
    gd_case_list_fini(&list);
}

/* A sweep's rating.csv: the header word for word, a row per point and
 * direction, K_v_sim = sweep.csv's dynamic_factor (the same text), and each
 * row the library's rating of the point. */
static void test_rating_csv(void **state)
{
    (void)state;
    char ini[512], out[600], path[800];
    write_case("sweep",
               "[rating]\n[sweep tiny]\nkey = operation.pinion_speed_rpm\nfrom = 3000\nto = "
               "3200\npoints = 3\ndirection = both\nsettle_periods = 2\nrecord_periods = 4\n",
               ini, sizeof ini);
    snprintf(out, sizeof out, "%s/sweep-out", work);
    free(run_ok(ini, out));
    snprintf(path, sizeof path, "%s/tiny/rating.csv", out);
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    snprintf(path, sizeof path, "%s/tiny/sweep.csv", out);
    char *sweep = gd_test_read_file(path, NULL);
    assert_non_null(sweep);
    const char *head = "direction,index,pinion_speed_rpm,K_v_method_B,K_v_sim,S_H_pinion_B,"
                       "S_H_gear_B,S_F_pinion_B,S_F_gear_B,S_H_pinion_sim,S_H_gear_sim,"
                       "S_F_pinion_sim,S_F_gear_sim\n";
    assert_int_equal(strncmp(text, head, strlen(head)), 0);
    gd_case_list list;
    gd_error e = {0};
    assert_int_equal(gd_casefile_load(ini, &list, &e), GD_OK);
    assert_int_equal(list.n_sweeps, 1);
    char *line = strchr(text, '\n') + 1, *sline = strchr(sweep, '\n') + 1;
    int rows = 0;
    static const char *const dirs[] = {"up", "up", "up", "down", "down", "down"};
    static const double speeds[] = {3000, 3100, 3200, 3200, 3100, 3000};
    for (; *line != '\0'; rows++) {
        char *end = strchr(line, '\n'), *send = strchr(sline, '\n');
        assert_non_null(end);
        assert_non_null(send);
        *end = '\0';
        *send = '\0';
        char *f[13], *g[19];
        int nf = 0, ng = 0;
        for (char *t = strtok(line, ","); t != NULL && nf < 13; t = strtok(NULL, ","))
            f[nf++] = t;
        for (char *t = strtok(sline, ","); t != NULL && ng < 19; t = strtok(NULL, ","))
            g[ng++] = t;
        assert_int_equal(nf, 13);
        assert_int_equal(ng, 19);
        assert_true(rows < 6);
        assert_string_equal(f[0], dirs[rows]);
        assert_int_equal(atoi(f[1]), rows % 3);
        gd_assert_abs(strtod(f[2], NULL), speeds[rows], 0.0);
        assert_string_equal(f[4], g[9]);   /* K_v_sim = dynamic_factor */
        gd_rating_result r;
        assert_int_equal(gd_rating_output_sweep_point(&list.sweeps[0], speeds[rows],
                                                      strtod(g[9], NULL), &r, &e),
                         GD_OK);
        gd_assert_abs(strtod(f[3], NULL), r.method_B.K_v, 0.0);
        gd_assert_abs(strtod(f[5], NULL), r.method_B.pinion.S_H, 0.0);
        gd_assert_abs(strtod(f[8], NULL), r.method_B.gear.S_F, 0.0);
        gd_assert_abs(strtod(f[10], NULL), r.simulated.gear.S_H, 0.0);
        gd_assert_abs(strtod(f[12], NULL), r.simulated.gear.S_F, 0.0);
        line = end + 1;
        sline = send + 1;
    }
    assert_int_equal(rows, 6);
    free(text);
    free(sweep);
    gd_case_list_fini(&list);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_section, setup, teardown),
        cmocka_unit_test_setup_teardown(test_section_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rating_json, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rating_csv, setup, teardown),
        cmocka_unit_test(test_example_1_pitting),
        cmocka_unit_test(test_example_1_bending),
        cmocka_unit_test(test_kv_ranges),
        cmocka_unit_test(test_face_factor_estimate),
        cmocka_unit_test(test_material_lines),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
