/* test_stiffness.c — the mesh stiffness models against independent numbers:
 * ISO/TR 6336-30 Example 1, the closed forms of the contact-line length (mean,
 * min, max) against the dense exact sum, the direct sum against its Fourier
 * series, constancy for integer ratios, the cosine models and their refusals
 * at the analytic phase, tables (nodes, interpolation, resampling, errors).
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkfifo */

#include "gd_test.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "geardyn/geometry.h"
#include "geardyn/stiffness.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define DATA GD_SOURCE_DIR "/tests/data/stiffness/"

static gd_pair_geometry paper_geometry(double beta_deg)
{
    gd_pair_teeth t = {0};
    t.normal_module_m = 4e-3;
    t.normal_pressure_angle_rad = 20.0 * DEG;
    t.helix_angle_rad = beta_deg * DEG;
    t.pinion = (gd_gear_teeth){.teeth = 28, .face_width_m = 70e-3};
    t.gear = (gd_gear_teeth){.teeth = 70, .face_width_m = 65e-3};
    gd_pair_geometry g;
    gd_error e = {0};
    assert_int_equal(gd_geometry_resolve(&t, &g, &e), GD_OK);
    return g;
}

static gd_pair_geometry iso_example_geometry(void)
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
    return g;
}

/* ---- ISO 6336-1 -------------------------------------------------------- */

static gd_iso6336_input iso_input(const gd_pair_geometry *g, double eps_alpha)
{
    return (gd_iso6336_input){.virtual_teeth_1 = g->pinion.virtual_teeth,
                              .virtual_teeth_2 = g->gear.virtual_teeth,
                              .profile_shift_1 = 0.145,
                              .profile_shift_2 = 0.0,
                              .dedendum_coeff = 1.4,
                              .pressure_angle_rad = 20.0 * DEG,
                              .helix_angle_rad = 15.8 * DEG,
                              .transverse_contact_ratio = eps_alpha,
                              .face_width_m = 0.1,
                              .c_m = 0.8,
                              .c_r = 1.0};
}

/* ISO/TR 6336-30 Example 1 prints z_n1 = 18.905, z_n2 = 114.543,
 * c'_th = 17.856, c' = 12.370, c_gamma_alpha = 17.465 N/(mm um).
 *
 * c_gamma_alpha = c' (0.75 eps_alpha + 0.25) needs the example's eps_alpha.
 * Our geometry (r_a = r + m_n (1 + x), a_w from x = 0.145: 499.9983 mm)
 * gives eps_alpha = 1.54954 and c_gamma_alpha = 17.4690, 0.023 % above the
 * print. The print is reproduced by the example's own rounded data: centre
 * distance a = 500 mm and tip diameters d_a1 = 159.66, d_a2 = 872.35 mm give
 * eps_alpha = 1.54909 and c_gamma_alpha = 17.4649. Both are asserted. */
static void test_iso_example_1(void **state)
{
    (void)state;
    const gd_pair_geometry g = iso_example_geometry();
    gd_iso6336_result r;

    /* eps_alpha from a = 500 mm and the tip diameters as the example states them. */
    const double rb1 = g.pinion.base_radius_m * 1e3, rb2 = g.gear.base_radius_m * 1e3;
    const double r1 = g.pinion.pitch_radius_m * 1e3, r2 = g.gear.pitch_radius_m * 1e3;
    const double awt = acos((r1 + r2) * cos(g.transverse_pressure_angle_rad) / 500.0);
    const double ga = sqrt(79.83 * 79.83 - rb1 * rb1) + sqrt(436.175 * 436.175 - rb2 * rb2) -
                      500.0 * sin(awt);
    const double eps_example = ga / (g.transverse_base_pitch_m * 1e3);
    gd_assert_abs(eps_example, 1.54909, 5e-6);

    gd_iso6336_input in = iso_input(&g, eps_example);
    gd_iso6336_compute(&in, &r);
    gd_assert_abs(r.c_th_N_per_mm_um, 17.856, 0.0005);
    gd_assert_rel(r.c_B, 0.9, 1e-15);   /* [1 + 0.5 (1.2 - 1.4)] [1 - 0] */
    gd_assert_abs(r.c_prime_N_per_mm_um, 12.370, 0.0005);
    gd_assert_rel(r.c_gamma_alpha_N_per_mm_um, 17.465, 2e-4);
    gd_assert_rel(r.c_gamma_beta_N_per_mm_um, 0.85 * r.c_gamma_alpha_N_per_mm_um, 1e-15);
    gd_assert_rel(r.mesh_stiffness_N_per_m, r.c_gamma_alpha_N_per_mm_um * 100.0 * 1e6, 1e-15);
    gd_assert_rel(r.mesh_stiffness_N_per_m, 1.7465e9, 2e-4);

    /* The full chain: our eps_alpha and gd_stiffness_resolve's wiring. */
    gd_assert_abs(g.transverse_contact_ratio, 1.54954, 5e-6);
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_ISO6336};   /* C_M, C_R: defaults */
    gd_stiffness s;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_OK);
    gd_assert_abs(s.iso.c_prime_N_per_mm_um, 12.370, 0.0005);
    gd_assert_rel(s.iso.c_gamma_alpha_N_per_mm_um,
                  s.iso.c_prime_N_per_mm_um * (0.75 * 1.549541 + 0.25), 1e-6);
    gd_assert_abs(s.iso.c_gamma_alpha_N_per_mm_um, 17.4690, 5e-5);
    gd_assert_rel(s.mean_N_per_m, s.iso.mesh_stiffness_N_per_m, 0.0);
    gd_assert_rel(gd_stiffness_eval(&s, 0.37), s.mean_N_per_m, 0.0);
    gd_assert_rel(s.min_N_per_m, s.max_N_per_m, 0.0);
    gd_stiffness_fini(&s);
}

static void test_iso_basic_rack_and_low_load(void **state)
{
    (void)state;
    const gd_pair_geometry g = iso_example_geometry();
    gd_iso6336_input in = iso_input(&g, 1.5);
    gd_iso6336_result r0, r;
    in.dedendum_coeff = 1.25;
    gd_iso6336_compute(&in, &r0);
    gd_assert_rel(r0.c_B, 0.975, 1e-15);   /* [1 + 0.5 (-0.05)] */
    in.pressure_angle_rad = 17.5 * DEG;
    gd_iso6336_compute(&in, &r);
    gd_assert_rel(r.c_B, 0.975 * 0.95, 1e-14);   /* [1 - 0.02 (20 - 17.5)] */

    in.pressure_angle_rad = 20.0 * DEG;
    in.load_per_width_N_per_m = 5e4;   /* 50 N/mm: c' * (50/100)^0.25 */
    gd_iso6336_compute(&in, &r);
    gd_assert_rel(r.c_prime_N_per_mm_um, r0.c_prime_N_per_mm_um * pow(0.5, 0.25), 1e-15);
    gd_assert_rel(r.mesh_stiffness_N_per_m, r0.mesh_stiffness_N_per_m * pow(0.5, 0.25), 1e-15);
    in.load_per_width_N_per_m = 1e5;   /* 100 N/mm: no correction */
    gd_iso6336_compute(&in, &r);
    gd_assert_rel(r.c_prime_N_per_mm_um, r0.c_prime_N_per_mm_um, 0.0);
}

/* ---- Contact-line length ------------------------------------------------ */

typedef struct {
    double ea, eb;
} ratio_pair;

/* The closed forms' cases: the paper's three helix angles (a + c > 1 at 10
 * and 18 deg, a + c <= 1 at 25 deg), a + c <= 1, a + c > 1, eps_alpha < 1,
 * eps_beta > 3. */
static const ratio_pair closed_form_cases[] = {
    {1.68538, 0.89820}, {1.60282, 1.59840}, {1.49487, 2.18601}, {1.3, 0.4},
    {1.8, 0.7},         {1.25, 0.5},        {0.9, 0.6},         {1.45, 3.3},
};

/* Sorted exact breakpoints 0, a, c, a + c (mod 1) and dense samples: L is
 * piecewise linear, so its extrema lie on the breakpoints. */
static void sampled_extrema(double ea, double eb, double b, double bb, double *mean,
                            double *lo, double *hi)
{
    const int n = 20000;
    double s = 0.0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        double L = gd_contact_length(ea, eb, b, bb, (double)i / n);
        s += L;
        *lo = fmin(*lo, L);
        *hi = fmax(*hi, L);
    }
    const double bp[4] = {0.0, ea - floor(ea), eb - floor(eb), ea + eb - floor(ea + eb)};
    for (int i = 0; i < 4; i++) {
        double L = gd_contact_length(ea, eb, b, bb, bp[i]);
        *lo = fmin(*lo, L);
        *hi = fmax(*hi, L);
    }
    *mean = s / n;
}

static void test_contact_length_closed_forms(void **state)
{
    (void)state;
    const double b = 65e-3, bb = 16.880766669 * DEG;
    for (size_t i = 0; i < sizeof closed_form_cases / sizeof closed_form_cases[0]; i++) {
        const double ea = closed_form_cases[i].ea, eb = closed_form_cases[i].eb;
        double mean, lo, hi, smean, slo, shi;
        gd_contact_length_extrema(ea, eb, b, bb, &mean, &lo, &hi);
        sampled_extrema(ea, eb, b, bb, &smean, &slo, &shi);
        gd_assert_rel(mean, ea * b / cos(bb), 1e-15);
        /* The equally spaced mean of a periodic piecewise-linear function has
         * an error of order (slope jumps) h^2 with h = 1/20000; the slopes are
         * L_mean / (eps_alpha eps_beta) ~ L_mean: far below 1e-7. */
        gd_assert_rel(smean, mean, 1e-7);
        gd_assert_rel(slo, lo, 1e-12);
        gd_assert_rel(shi, hi, 1e-12);
    }
    /* Hand values at 18 deg: a = 0.60282, c = 0.59840, a + c > 1:
     * L_min/L_mean = 1 - 0.39718 * 0.40160 / (1.60282 * 1.59840) = 0.937740. */
    double mean, lo, hi;
    gd_contact_length_extrema(1.60282, 1.59840, b, bb, &mean, &lo, &hi);
    gd_assert_abs(lo / mean, 1.0 - 0.39718 * 0.40160 / (1.60282 * 1.59840), 1e-12);
    gd_assert_abs(hi / mean, 1.0 + 0.59840 * 0.39718 / (1.60282 * 1.59840), 1e-12);
}

static void test_contact_length_spur(void **state)
{
    (void)state;
    /* eps_beta = 0: b per line while its position is in [0, eps_alpha). */
    const double b = 0.02;
    gd_assert_rel(gd_contact_length(1.6, 0.0, b, 0.0, 0.3), 2.0 * b, 1e-15);
    gd_assert_rel(gd_contact_length(1.6, 0.0, b, 0.0, 0.7), 1.0 * b, 1e-15);
    gd_assert_rel(gd_contact_length(1.6, 0.0, b, 0.0, 0.0), 2.0 * b, 1e-15);
    gd_assert_rel(gd_contact_length(1.6, 0.0, b, 0.0, 5.3), 2.0 * b, 1e-15);
    double mean, lo, hi, smean, slo, shi;
    gd_contact_length_extrema(1.6, 0.0, b, 0.0, &mean, &lo, &hi);
    sampled_extrema(1.6, 0.0, b, 0.0, &smean, &slo, &shi);
    gd_assert_rel(mean, 1.6 * b, 1e-15);
    gd_assert_rel(lo, b, 1e-15);
    gd_assert_rel(hi, 2.0 * b, 1e-15);
    gd_assert_rel(slo, lo, 1e-15);
    gd_assert_rel(shi, hi, 1e-15);
    gd_assert_rel(smean, mean, 1e-12);   /* 0.6 of 20000 samples is exact */
    /* The helical sum tends to the spur form as eps_beta -> 0 (away from the
     * breakpoints, where the ramps of width eps_beta live). */
    gd_assert_rel(gd_contact_length(1.6, 1e-6, b, 0.0, 0.3), 2.0 * b, 1e-9);
    gd_assert_rel(gd_contact_length(1.6, 1e-6, b, 0.0, 0.7), 1.0 * b, 1e-9);
}

static void test_contact_length_constant_for_integer_ratios(void **state)
{
    (void)state;
    const ratio_pair cases[] = {{1.6, 2.0}, {2.0, 0.7}, {1.0, 1.37}, {2.0, 0.0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double mean, lo, hi, smean, slo, shi;
        gd_contact_length_extrema(cases[i].ea, cases[i].eb, 0.05, 0.2, &mean, &lo, &hi);
        sampled_extrema(cases[i].ea, cases[i].eb, 0.05, 0.2, &smean, &slo, &shi);
        gd_assert_rel(lo, mean, 1e-15);
        gd_assert_rel(hi, mean, 1e-15);
        /* The direct sum: a few ulp of summation noise only. */
        gd_assert_rel(slo, mean, 1e-13);
        gd_assert_rel(shi, mean, 1e-13);
    }
}

/* |sinc(k ea) sinc(k eb)| <= 1 / (pi^2 k^2 ea eb), and sum_{k>n} 1/k^2 < 1/n,
 * so n terms leave an error below 2 L_mean / (pi^2 ea eb n). */
static void test_contact_length_fourier(void **state)
{
    (void)state;
    const double b = 65e-3, bb = 0.29;
    for (size_t i = 0; i < sizeof closed_form_cases / sizeof closed_form_cases[0]; i++) {
        const double ea = closed_form_cases[i].ea, eb = closed_form_cases[i].eb;
        const double lm = ea * b / cos(bb);
        const int n = 2000;
        const double tol = 2.0 * lm / (PI * PI * ea * eb * n);
        double worst = 0.0, worst10 = 0.0;
        for (int j = 0; j < 97; j++) {
            double tau = j / 97.0;
            double d = gd_contact_length(ea, eb, b, bb, tau);
            worst = fmax(worst, fabs(gd_contact_length_fourier(ea, eb, b, bb, tau, n) - d));
            worst10 = fmax(worst10, fabs(gd_contact_length_fourier(ea, eb, b, bb, tau, 10) - d));
        }
        assert_true(worst <= tol);
        assert_true(worst10 <= 2.0 * lm / (PI * PI * ea * eb * 10));
        /* and the series does converge: 2000 terms beat 10 */
        assert_true(worst < worst10);
    }
}

/* ---- Resolved models ---------------------------------------------------- */

static void test_harmonic(void **state)
{
    (void)state;
    const gd_pair_geometry g = paper_geometry(18.0);
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_HARMONIC,
                              .mean_N_per_m = 4.9e8,
                              .amplitude_N_per_m = 1.2e8,
                              .phase_rad = 0.3};
    gd_stiffness s;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_OK);
    for (int i = 0; i <= 10; i++) {
        double tau = 0.137 * i - 0.4;
        gd_assert_rel(gd_stiffness_eval(&s, tau), 4.9e8 + 1.2e8 * cos(2.0 * PI * tau + 0.3),
                      1e-13);
    }
    /* Periodic, and accurate at t/T_m ~ 1e9 (reduced before the cosine; the
     * unreduced argument would lose ~1e-6). */
    gd_assert_rel(gd_stiffness_eval(&s, 1e9 + 0.25), gd_stiffness_eval(&s, 0.25), 1e-12);
    gd_assert_rel(s.mean_N_per_m, 4.9e8, 0.0);
    gd_assert_rel(s.min_N_per_m, 3.7e8, 1e-15);
    gd_assert_rel(s.max_N_per_m, 6.1e8, 1e-15);
    gd_assert_rel(s.amplitude_N_per_m, 1.2e8, 0.0);
    assert_true(s.iso.mesh_stiffness_N_per_m > 1e9);   /* always filled */
    double k[256];
    gd_stiffness_sample(&s, 256, k);
    double sum = 0.0;
    for (int i = 0; i < 256; i++)
        sum += k[i];
    gd_assert_rel(sum / 256.0, 4.9e8, 1e-14);   /* equally spaced mean of a cosine */
    gd_assert_rel(k[64], 4.9e8 + 1.2e8 * cos(0.5 * PI + 0.3), 1e-14);
    gd_stiffness_fini(&s);
}

/* Expects GD_ERR_STIFFNESS with "tau = <expected %.4f>" in the message. */
static void expect_refused_at(const gd_stiffness_spec *spec, const gd_pair_geometry *g,
                              double tau_expected, const char *also)
{
    gd_stiffness s;
    gd_error e = {0};
    gd_status st = gd_stiffness_resolve(spec, g, 0.0, &s, &e);
    char want[64];
    snprintf(want, sizeof want, "tau = %.4f ", tau_expected);
    if (st != GD_ERR_STIFFNESS || strstr(e.message, want) == NULL ||
        (also && strstr(e.message, also) == NULL))
        print_error("status %d, message \"%s\", expected \"%s\" and \"%s\"\n", (int)st,
                    e.message, want, also ? also : "");
    assert_int_equal(st, GD_ERR_STIFFNESS);
    assert_non_null(strstr(e.message, want));
    if (also)
        assert_non_null(strstr(e.message, also));
    assert_null(s.table_N_per_m);   /* nothing to free on failure */
}

/* The first sampled phase with k <= 0 lies within one sample after the
 * analytic one (the boundary itself has k = 0 up to rounding). */
static void check_first_phase_by_sampling(double mean, double amp, double phi, double tau)
{
    const int n = 100000;
    int first = -1;
    for (int i = 0; i < n && first < 0; i++)
        if (mean + amp * cos(2.0 * PI * i / n + phi) <= 0.0)
            first = i;
    assert_true(first >= 0);
    gd_assert_abs((double)first / n, tau, 1.0 / n + 1e-12);
}

static void test_harmonic_refused(void **state)
{
    (void)state;
    const gd_pair_geometry g = paper_geometry(18.0);
    /* amplitude = mean: k = 0 only at 2 pi tau + phi = pi, tau = (pi - 0.3)/(2 pi). */
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_HARMONIC,
                              .mean_N_per_m = 4.9e8,
                              .amplitude_N_per_m = 4.9e8,
                              .phase_rad = 0.3};
    expect_refused_at(&spec, &g, (PI - 0.3) / (2.0 * PI), "smaller than the mean");
    /* amplitude > mean: the interval [pi - h, pi + h], h = acos(4.9/6). */
    spec.amplitude_N_per_m = 6e8;
    double h = acos(4.9 / 6.0), tau = (PI - h - 0.3) / (2.0 * PI);
    expect_refused_at(&spec, &g, tau, NULL);
    check_first_phase_by_sampling(4.9e8, 6e8, 0.3, tau);
    /* An interval that wraps through tau = 0 starts there. */
    spec.phase_rad = PI;
    expect_refused_at(&spec, &g, 0.0, NULL);
    /* A negative amplitude is the same cosine shifted by half a period. */
    spec.phase_rad = 0.0;
    spec.amplitude_N_per_m = -6e8;
    check_first_phase_by_sampling(4.9e8, -6e8, 0.0, 0.0);   /* k(0) = -1.1e8 */
    expect_refused_at(&spec, &g, 0.0, NULL);
    /* Non-positive and non-finite means. */
    gd_stiffness s;
    gd_error e = {0};
    spec = (gd_stiffness_spec){.model = GD_STIFFNESS_HARMONIC, .mean_N_per_m = -1.0};
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_ERR_STIFFNESS);
    assert_non_null(strstr(e.message, "mean k = -1 N/m"));
    gd_error_init(&e);
    spec.mean_N_per_m = NAN;
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_ERR_STIFFNESS);
    assert_non_null(strstr(e.message, "finite"));
}

static void test_paper_literal_refused(void **state)
{
    (void)state;
    const gd_pair_geometry g = paper_geometry(18.0);
    const double ea = g.transverse_contact_ratio;   /* 1.60282 */
    gd_assert_abs(ea, 1.60282, 5e-6);
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_PAPER_LITERAL};
    /* 1 + ea cos(2 pi tau) = 0 first at tau = 1/2 - acos(1/ea)/(2 pi) = 0.3572;
     * negative over 1 - acos(-1/ea)/pi = 0.2855 of the period. */
    const double tau = 0.5 - acos(1.0 / ea) / (2.0 * PI);
    gd_assert_abs(tau, 0.3572263, 1e-7);
    expect_refused_at(&spec, &g, tau, "over 1 - acos(-1/eps_alpha)/pi = 0.2855 of each period");
    check_first_phase_by_sampling(1.0, ea, 0.0, tau);
    /* With eps_alpha < 1 the form is accepted: k0 b (1 + eps_alpha cos 2 pi tau). */
    gd_pair_geometry g2 = g;
    g2.transverse_contact_ratio = 0.8;
    spec.per_length_N_per_m2 = 7e9;
    gd_stiffness s;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_resolve(&spec, &g2, 0.0, &s, &e), GD_OK);
    gd_assert_rel(gd_stiffness_eval(&s, 0.1), 7e9 * 65e-3 * (1.0 + 0.8 * cos(0.2 * PI)), 1e-14);
    gd_assert_rel(s.min_N_per_m, 7e9 * 65e-3 * 0.2, 1e-14);
    gd_stiffness_fini(&s);
}

static void test_contact_line_model(void **state)
{
    (void)state;
    const gd_pair_geometry g = paper_geometry(18.0);
    const double ea = g.transverse_contact_ratio, eb = g.overlap_ratio;
    const double b = 65e-3, bb = g.base_helix_angle_rad;
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_CONTACT_LINE};   /* c' from ISO */
    gd_stiffness s;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_OK);
    gd_assert_rel(s.mean_N_per_m, s.iso.mesh_stiffness_N_per_m, 1e-14);
    double lm, lo, hi;
    gd_contact_length_extrema(ea, eb, b, bb, &lm, &lo, &hi);
    gd_assert_rel(s.per_length_N_per_m2, s.iso.mesh_stiffness_N_per_m / lm, 1e-15);
    gd_assert_rel(s.min_N_per_m / s.mean_N_per_m, lo / lm, 1e-14);
    gd_assert_rel(s.max_N_per_m / s.mean_N_per_m, hi / lm, 1e-14);
    gd_assert_rel(gd_stiffness_eval(&s, 0.42),
                  s.per_length_N_per_m2 * gd_contact_length(ea, eb, b, bb, 0.42), 1e-15);
    /* Its sampled mean is the ISO mean. */
    double k[4096], sum = 0.0;
    gd_stiffness_sample(&s, 4096, k);
    for (int i = 0; i < 4096; i++)
        sum += k[i];
    gd_assert_rel(sum / 4096.0, s.iso.mesh_stiffness_N_per_m, 1e-6);
    gd_stiffness_fini(&s);

    /* Given c'. */
    spec.per_length_N_per_m2 = 7.5e9;
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_OK);
    gd_assert_rel(s.mean_N_per_m, 7.5e9 * lm, 1e-15);
    gd_stiffness_fini(&s);
}

static void test_contact_line_refused(void **state)
{
    (void)state;
    /* eps_alpha + eps_beta = 0.9 <= 1: no line between tau = 0.9 and 1 (and
     * at tau = 0, where the next one just enters): the first phase is 0. */
    gd_pair_geometry g = paper_geometry(18.0);
    g.transverse_contact_ratio = 0.8;
    g.overlap_ratio = 0.1;
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_CONTACT_LINE, .per_length_N_per_m2 = 7e9};
    expect_refused_at(&spec, &g, 0.0, "0.8 + 0.1 <= 1");
    /* Spur, eps_alpha = 0.8: one line on [0, 0.8), none on [0.8, 1). */
    g.overlap_ratio = 0.0;
    expect_refused_at(&spec, &g, 0.8, NULL);
    /* eps_alpha + eps_beta = 1.05 > 1: accepted, L_min = L_mean (1 - 0.8*0.25/0.2) ... > 0. */
    g.overlap_ratio = 0.25;
    gd_stiffness s;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_OK);
    gd_assert_rel(s.min_N_per_m / s.mean_N_per_m, 1.0 - 0.2 * 0.75 / 0.2, 1e-13);
    gd_stiffness_fini(&s);
}

static gd_stiffness resolve_table(const char *file)
{
    const gd_pair_geometry g = paper_geometry(18.0);
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_TABLE};
    snprintf(spec.table_path, sizeof spec.table_path, "%s%s", DATA, file);
    gd_stiffness s;
    gd_error e = {0};
    gd_status st = gd_stiffness_resolve(&spec, &g, 0.0, &s, &e);
    if (st != GD_OK)
        print_error("%s\n", e.message);
    assert_int_equal(st, GD_OK);
    return s;
}

static void test_table_interpolation(void **state)
{
    (void)state;
    /* values.csv: header, then 5.0 5.5 6.0 5.5 5.0 4.5 4.0 4.5 (e8 N/m) at tau = i/8. */
    static const double v[8] = {5.0e8, 5.5e8, 6.0e8, 5.5e8, 5.0e8, 4.5e8, 4.0e8, 4.5e8};
    gd_stiffness s = resolve_table("values.csv");
    assert_int_equal(s.table_count, 8);
    for (int i = 0; i < 8; i++) {
        gd_assert_rel(gd_stiffness_eval(&s, i / 8.0), v[i], 1e-15);
        gd_assert_rel(gd_stiffness_eval(&s, i / 8.0 + 3.0), v[i], 1e-15);   /* periodic */
        /* linear between nodes, wrapping from the last node to the first */
        const double w = 0.3;
        gd_assert_rel(gd_stiffness_eval(&s, (i + w) / 8.0), (1 - w) * v[i] + w * v[(i + 1) % 8],
                      1e-14);
    }
    gd_assert_rel(gd_stiffness_eval(&s, -0.5 / 8.0), 0.5 * (v[7] + v[0]), 1e-14);
    gd_assert_rel(s.mean_N_per_m, 5.0e8, 1e-15);
    gd_assert_rel(s.min_N_per_m, 4.0e8, 0.0);
    gd_assert_rel(s.max_N_per_m, 6.0e8, 0.0);
    gd_assert_rel(s.amplitude_N_per_m, 1.0e8, 1e-15);

    /* Deep copy, then fini twice and on a zeroed struct. */
    gd_stiffness c;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_copy(&c, &s, &e), GD_OK);
    assert_ptr_not_equal(c.table_N_per_m, s.table_N_per_m);
    s.table_N_per_m[2] = 1.0;
    gd_assert_rel(gd_stiffness_eval(&c, 2.0 / 8.0), 6.0e8, 0.0);
    gd_stiffness_fini(&s);
    gd_stiffness_fini(&s);
    assert_null(s.table_N_per_m);
    gd_stiffness_fini(&c);
    gd_stiffness z = {0};
    gd_stiffness_fini(&z);
}

/* Independent periodic linear interpolation of phase_k.csv's rows. */
static double phase_k_reference(double tau)
{
    static const double p[6] = {0.0, 0.1, 0.35, 0.5, 0.8, 1.0};
    static const double k[6] = {4.0e8, 6.0e8, 5.0e8, 5.0e8, 3.0e8, 4.0e8};
    for (int i = 0; i < 5; i++)
        if (tau >= p[i] && tau < p[i + 1])
            return k[i] + (tau - p[i]) / (p[i + 1] - p[i]) * (k[i + 1] - k[i]);
    return NAN;
}

static void test_table_phase_k_resampled(void **state)
{
    (void)state;
    gd_stiffness s = resolve_table("phase_k.csv");
    assert_int_equal(s.table_count, 1024);   /* max(1024, 16 * 5) */
    for (size_t i = 0; i < s.table_count; i++) {
        double tau = (double)i / 1024.0;
        gd_assert_rel(s.table_N_per_m[i], phase_k_reference(tau), 1e-13);
    }
    /* Between grid points the second interpolation differs from the rows'
     * interpolation only in the grid cells that hold a row's kink. */
    double worst = 0.0;
    for (int i = 0; i < 10007; i++) {
        double tau = i / 10007.0;
        worst = fmax(worst, fabs(gd_stiffness_eval(&s, tau) - phase_k_reference(tau)));
    }
    /* Largest slope jump: at 0.1, from +2e9 to -4e8 per unit tau: 2.4e9;
     * the chord error within a cell of h = 1/1024 is at most jump * h / 4. */
    assert_true(worst <= 2.4e9 / 1024.0 / 4.0 * (1.0 + 1e-9));
    gd_stiffness_fini(&s);

    /* Phases already i/n: kept as they are. */
    s = resolve_table("phase_k_uniform.csv");
    assert_int_equal(s.table_count, 4);
    gd_assert_rel(s.table_N_per_m[2], 6e8, 0.0);
    gd_assert_rel(gd_stiffness_eval(&s, 0.125), 4.5e8, 1e-15);
    gd_stiffness_fini(&s);
}

static void expect_load_error(const char *file, gd_status status, const char *s1,
                              const char *s2)
{
    char path[1024];
    snprintf(path, sizeof path, "%s%s", DATA, file);
    static double dummy;
    double *v = &dummy;   /* must be reset to NULL */
    size_t n = 99;
    gd_error e = {0};
    gd_status st = gd_stiffness_table_load(path, &v, &n, &e);
    if (st != status || strstr(e.message, s1) == NULL || (s2 && strstr(e.message, s2) == NULL))
        print_error("status %d, message \"%s\", expected \"%s\" and \"%s\"\n", (int)st,
                    e.message, s1, s2 ? s2 : "");
    assert_int_equal(st, status);
    assert_non_null(strstr(e.message, s1));
    if (s2)
        assert_non_null(strstr(e.message, s2));
    assert_null(v);
    assert_int_equal(n, 0);
}

static void test_table_errors(void **state)
{
    (void)state;
    expect_load_error("no_such_file.csv", GD_ERR_IO, "cannot open stiffness table",
                      "no_such_file.csv");
    expect_load_error("bad_number.csv", GD_ERR_INPUT, "bad_number.csv:5: \"4.9e8x\"",
                      "is not a number");
    expect_load_error("too_few.csv", GD_ERR_INPUT, "too_few.csv: 3 sample(s)",
                      "at least 4 rows");
    expect_load_error("nonpositive.csv", GD_ERR_INPUT, "nonpositive.csv:4: k = -1e+07 N/m",
                      "must be > 0");
    expect_load_error("phase_not_increasing.csv", GD_ERR_INPUT,
                      "phase_not_increasing.csv:4: phase 0.4 does not increase", NULL);

    /* Through gd_stiffness_resolve: the load error passes through. */
    const gd_pair_geometry g = paper_geometry(18.0);
    gd_stiffness_spec spec = {.model = GD_STIFFNESS_TABLE};
    gd_stiffness s;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_resolve(&spec, &g, 0.0, &s, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "no table file"));
}

static void test_model_names(void **state)
{
    (void)state;
    const char *names[] = {"harmonic", "contact_line", "iso6336", "table", "paper_literal"};
    for (int i = 0; i < 5; i++) {
        gd_stiffness_model m;
        assert_true(gd_stiffness_model_parse(names[i], &m));
        assert_int_equal(m, i);
        assert_string_equal(gd_stiffness_model_name(m), names[i]);
    }
    gd_stiffness_model m;
    assert_false(gd_stiffness_model_parse("Harmonic", &m));
}

/* A table file is read by the case-file rules: a regular file of at most
 * 1 MiB, UTF-8 without NUL bytes, errors naming the line. */
static char table_dir[64];

static const char *table_file(const char *name, const char *bytes, size_t n)
{
    static char path[128];
    snprintf(path, sizeof path, "%s/%s", table_dir, name);
    if (bytes != NULL) {
        FILE *f = fopen(path, "wb");
        assert_non_null(f);
        assert_int_equal(fwrite(bytes, 1, n, f), n);
        fclose(f);
    }
    return path;
}

static void expect_table_message(const char *path, gd_status status, const char *message)
{
    double *v = NULL;
    size_t n = 0;
    gd_error e = {0};
    const gd_status st = gd_stiffness_table_load(path, &v, &n, &e);
    if (st != status || strcmp(e.message, message) != 0)
        print_error("status %d, message \"%s\", expected \"%s\"\n", (int)st, e.message, message);
    assert_int_equal(st, status);
    assert_string_equal(e.message, message);
    assert_null(v);
}

static void test_table_not_text(void **state)
{
    (void)state;
    snprintf(table_dir, sizeof table_dir, "/tmp/gd_test_table.XXXXXX");
    assert_non_null(mkdtemp(table_dir));
    char want[512];

    /* A directory, a FIFO, a device. */
    snprintf(want, sizeof want, "%s: is a directory, not a regular file", table_dir);
    expect_table_message(table_dir, GD_ERR_INPUT, want);
    const char *fifo = table_file("k.fifo", NULL, 0);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    snprintf(want, sizeof want, "%s: is a FIFO, not a regular file", fifo);
    expect_table_message(fifo, GD_ERR_INPUT, want);
    expect_table_message("/dev/zero", GD_ERR_INPUT,
                         "/dev/zero: is a character device, not a regular file");

    /* 2 MiB of valid rows: refused by size. */
    static char big[2u << 20];
    for (size_t i = 0; i < sizeof big; i += 8)
        memcpy(big + i, "4.9e+08\n", 8);
    const char *p = table_file("big.csv", big, sizeof big);
    snprintf(want, sizeof want, "%s: is 2097152 bytes; at most 1048576 (1 MiB) are read", p);
    expect_table_message(p, GD_ERR_INPUT, want);

    /* A NUL byte at line 3; invalid UTF-8 at line 2 (in the header). */
    static const char nul[] = "k_N_per_m\n4.9e8\n5.0e8\0\n5.1e8\n5.2e8\n";
    p = table_file("nul.csv", nul, sizeof nul - 1);
    snprintf(want, sizeof want, "%s:3: a NUL byte at column 6: not a text file", p);
    expect_table_message(p, GD_ERR_INPUT, want);
    static const char utf[] = "# stiffness\nk (N/m) \xC3\x28\n4.9e8\n5.0e8\n5.1e8\n5.2e8\n";
    p = table_file("utf.csv", utf, sizeof utf - 1);
    snprintf(want, sizeof want,
             "%s:2: invalid UTF-8 at column 9 (bytes 0xC3 0x28): the file must be UTF-8 text", p);
    expect_table_message(p, GD_ERR_INPUT, want);
    /* An overlong '/' (0xC0 0xAF) is refused too; "\xC3\xA4" is fine. */
    static const char overlong[] = "k\xC0\xAF\n4.9e8\n5.0e8\n5.1e8\n5.2e8\n";
    p = table_file("over.csv", overlong, sizeof overlong - 1);
    snprintf(want, sizeof want,
             "%s:1: invalid UTF-8 at column 2 (bytes 0xC0 0xAF): the file must be UTF-8 text", p);
    expect_table_message(p, GD_ERR_INPUT, want);
    static const char good[] = "St\xC3\xA4rke k\r\n4.9e8\r\n5.0e8\r\n5.1e8\r\n5.2e8";
    p = table_file("good.csv", good, sizeof good - 1);
    double *v = NULL;
    size_t n = 0;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_table_load(p, &v, &n, &e), GD_OK);
    assert_int_equal(n, 4);
    assert_true(v[0] == 4.9e8 && v[3] == 5.2e8);
    free(v);

    /* A line past 4094 characters: named, not read on. */
    static char longline[6000];
    memset(longline, '1', sizeof longline);
    p = table_file("long.csv", longline, sizeof longline);
    snprintf(want, sizeof want, "%s:1: line is longer than the 4094 characters allowed", p);
    expect_table_message(p, GD_ERR_INPUT, want);

    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", table_dir);
    assert_int_equal(system(cmd), 0);
}

/* ---- resampling across a huge ratio of neighbouring k ---------------- */

/* Resampling a "phase,k" table interpolates between rows; between
 * k = 5e80 and k = 84 the form k0 + w (k1 - k0) cancels to 0 when w rounds
 * to 1 (tau = 0 here, 1e-29 before the first row), a k the reader itself
 * refuses. Each resampled k lies between its two rows' k, so every one is
 * > 0: tau = 0 gives the first row's 84 exactly. */
static void test_table_resampled_extreme_ratio(void **state)
{
    (void)state;
    const char *path = "extreme_ratio.csv";
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("1e-29,84\n0.1,6e8\n0.35,5\n0.4,3e4\n0.5,8\n0.75,5e80\n", f);
    fclose(f);
    double *v = NULL;
    size_t n = 0;
    gd_error e = {0};
    assert_int_equal(gd_stiffness_table_load(path, &v, &n, &e), GD_OK);
    assert_int_equal(n, 1024);   /* max(1024, 16 * 6): the phases are not i / 6 */
    assert_true(v[0] == 84.0);
    for (size_t i = 0; i < n; i++) {
        if (!(v[i] >= 5.0 && v[i] <= 5e80))
            print_error("k[%zu] = %g\n", i, v[i]);
        assert_true(v[i] >= 5.0 && v[i] <= 5e80);
    }
    free(v);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_iso_example_1),
        cmocka_unit_test(test_iso_basic_rack_and_low_load),
        cmocka_unit_test(test_contact_length_closed_forms),
        cmocka_unit_test(test_contact_length_spur),
        cmocka_unit_test(test_contact_length_constant_for_integer_ratios),
        cmocka_unit_test(test_contact_length_fourier),
        cmocka_unit_test(test_harmonic),
        cmocka_unit_test(test_harmonic_refused),
        cmocka_unit_test(test_paper_literal_refused),
        cmocka_unit_test(test_contact_line_model),
        cmocka_unit_test(test_contact_line_refused),
        cmocka_unit_test(test_table_interpolation),
        cmocka_unit_test(test_table_phase_k_resampled),
        cmocka_unit_test(test_table_errors),
        cmocka_unit_test(test_model_names),
        cmocka_unit_test(test_table_not_text),
        cmocka_unit_test(test_table_resampled_extreme_ratio),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
