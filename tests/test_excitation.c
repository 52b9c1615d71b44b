/* test_excitation.c — the transmission-error excitation, the load states
 * and the contact figures from the integration steps:
 *
 *   - the SDOF reduction (README, The model, Transmission-error excitation;
 *     the closed forms of the linear oscillator with a displacement
 *     excitation): spur, constant k, backlash closed, bodies too heavy to
 *     move on their supports at the mesh frequency; |x - x_s|, |delta -
 *     delta_s| and the dynamic mesh force against the closed forms at
 *     r = 0.5, 0.9, 1.0, 1.1 and 2.0 to 1e-6 relative, omega_n from the
 *     modes of the same case;
 *   - the static start exact at k(0) and e(0): F_n(0) = F_static to 1e-12;
 *   - time shares: a prescribed x = A sin(w t) through gd_contact_time_step
 *     against (2/pi) asin(D/A) and 1/2 - asin(D/A)/pi; the same solved case
 *     at strides 1 and 8 gives the same shares (1e-12);
 *   - impacts: one case per class (no impact, single-sided, double-sided),
 *     and a coasting pair (T_p < 0) on its back flanks;
 *   - the TE table's interpolation (Catmull-Rom): the rows at their phases,
 *     e' the derivative of e.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "paper_case.h"

#include "gd_audit.h"
#include "geardyn/casefile.h"
#include "geardyn/modes.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"
#include "geardyn/transmission_error.h"

#define PI 3.14159265358979323846

static void resolve(const gd_case_spec *s, gd_model *m)
{
    gd_error err = {0};
    gd_status st = gd_model_resolve(s, m, &err);
    if (st != GD_OK)
        print_error("gd_model_resolve: %s\n", err.message);
    assert_int_equal(st, GD_OK);
}

static void solve(const gd_model *m, gd_response *r)
{
    gd_error err = {0};
    gd_status st = gd_solve(m, r, &err);
    if (st != GD_OK)
        print_error("gd_solve: %s\n", err.message);
    assert_int_equal(st, GD_OK);
}

/* ---- the SDOF reduction ---- */

/* Spur, constant stiffness, backlash closed by 1000 N m, bodies of 1e10 kg
 * on 1e10 N/m supports (their own mode near 1 rad/s, and at the mesh
 * frequency their dynamic stiffness m w^2 ~ 1e17 N/m against k = 5e8:
 * the supports then take part at 1e-9 of the motion), no support damping. */
static void sdof_case(gd_case_spec *s, double a_m)
{
    paper_case(s, 0.0);
    s->stiffness.mean_N_per_m = 5e8;
    s->stiffness.amplitude_N_per_m = 0.0;
    s->pinion_torque_N_m = 1000.0;
    s->pinion.mass_kg = s->gear.mass_kg = 1e10;
    s->pinion.support_k_y_N_per_m = s->pinion.support_k_z_N_per_m = 1e10;
    s->gear.support_k_y_N_per_m = s->gear.support_k_z_N_per_m = 1e10;
    s->support_damping_ratio = 0.0;
    s->te_source = GD_TE_HARMONIC;
    s->te_orders = 1;
    s->te_amplitude_m[0] = a_m;
    s->steps_per_mesh_period = 1024;
    s->output_stride = 8;   /* 128 rows a mesh period */
}

/* The mode of the relative torsion: the one nearest sqrt(k / m_e). */
static double torsion_omega(const gd_model *m)
{
    const double guess = sqrt(m->stiffness.mean_N_per_m / m->equivalent_mass_kg);
    double best = 0.0;
    for (int i = 0; i < GD_DOF; i++) {
        const double w = 2.0 * PI * m->natural_frequencies_Hz[i];
        if (fabs(w - guess) < fabs(best - guess))
            best = w;
    }
    return best;
}

/* Amplitude of the first mesh order of x[i] over n rows of whole periods
 * (the DFT bin of the mesh frequency: exact for a sinusoid). */
static double order1_amplitude(const double *x, size_t n, size_t rows_per_period)
{
    double re = 0.0, im = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double ph = 2.0 * PI * (double)(i % rows_per_period) / (double)rows_per_period;
        re += x[i] * cos(ph);
        im += x[i] * sin(ph);
    }
    return 2.0 * hypot(re, im) / (double)n;
}

/* Worst relative error of the three amplitudes at r; returns it. */
static double sdof_at(double r_target)
{
    const double a = 1e-6;
    gd_case_spec s;
    sdof_case(&s, a);
    gd_model probe;
    resolve(&s, &probe);   /* the modes do not depend on the speed */
    const double wn = torsion_omega(&probe);
    gd_model_fini(&probe);
    /* Mesh frequency r w_n: n_p = 60 f_m / z_p. */
    s.pinion_speed_rpm = 60.0 * r_target * wn / (2.0 * PI) / 28.0;
    /* The transient decays as exp(-zeta w_n t): 35 e-foldings, then 20
     * whole mesh periods. */
    const double tm = 60.0 / (s.pinion_speed_rpm * 28.0);
    const double settle = 35.0 / (0.05 * wn);
    s.t_steady_s = tm * ceil(settle / tm);
    s.t_end_s = s.t_steady_s + 20.0 * tm;
    gd_model m;
    resolve(&s, &m);
    assert_int_equal(m.rows_per_mesh_period, 128);
    gd_response res;
    solve(&m, &res);
    const size_t b = res.steady_begin, n = 20 * 128;
    assert_true(b + n <= res.rows);
    double *x = malloc(n * sizeof *x), *d = malloc(n * sizeof *d), *f = malloc(n * sizeof *f);
    assert_non_null(x);
    assert_non_null(d);
    assert_non_null(f);
    for (size_t i = 0; i < n; i++) {
        double e, ed;
        gd_model_excitation(&m, res.t_s[b + i] / m.mesh_period_s, &e, &ed);
        d[i] = res.signal[GD_SIG_DELTA][b + i];
        x[i] = d[i] - e;
        f[i] = res.signal[GD_SIG_F_N][b + i];
    }
    /* The closed forms (README, The model): r from the mode, zeta of c_m. */
    const double r = (2.0 * PI / m.mesh_period_s) / wn;
    const double k = m.stiffness.mean_N_per_m;
    const double zeta = m.c_m_N_s_per_m / (2.0 * sqrt(k * m.equivalent_mass_kg));
    const double den = sqrt((1 - r * r) * (1 - r * r) + (2 * zeta * r) * (2 * zeta * r));
    const double x_cf = a * r * r / den;
    const double d_cf = a * sqrt(1 + (2 * zeta * r) * (2 * zeta * r)) / den;
    const double f_cf = k * x_cf * sqrt(1 + (2 * zeta * r) * (2 * zeta * r));
    const double x_num = order1_amplitude(x, n, 128), d_num = order1_amplitude(d, n, 128);
    const double f_num = order1_amplitude(f, n, 128);
    const double ex = fabs(x_num / x_cf - 1), ed = fabs(d_num / d_cf - 1),
                 ef = fabs(f_num / f_cf - 1);
    print_message("r = %.3f (zeta %.4f): |x - x_s| %.9e vs %.9e (%.2e), |delta - delta_s| "
                  "%.9e vs %.9e (%.2e), F_dyn %.9e vs %.9e N (%.2e)\n",
                  r, zeta, x_num, x_cf, ex, d_num, d_cf, ed, f_num, f_cf, ef);
    /* The backlash stayed closed: the test's premise. */
    for (size_t i = 0; i < n; i++)
        assert_true(x[i] > m.backlash_half_m);
    free(x);
    free(d);
    free(f);
    gd_response_fini(&res);
    gd_model_fini(&m);
    return fmax(ex, fmax(ed, ef));
}

static void test_sdof_closed_form(void **state)
{
    (void)state;
    static const double r[] = {0.5, 0.9, 1.0, 1.1, 2.0};
    double worst = 0.0;
    for (size_t i = 0; i < sizeof r / sizeof r[0]; i++) {
        const double e = sdof_at(r[i]);
        assert_true(e <= 1e-6);
        worst = fmax(worst, e);
    }
    print_message("SDOF closed form: worst relative error %.3e\n", worst);
}

/* ---- the static start ---- */

static void test_static_start_exact(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 10.0);   /* k(0) = mean + amplitude = 7.0e8 vs mean 5.2e8 */
    s.t_end_s = 0.02;
    s.t_steady_s = 0.01;
    gd_model m;
    resolve(&s, &m);
    gd_response r;
    solve(&m, &r);
    const double k0 = 5.2e8 + 1.8e8;
    print_message("F_n(0) / F_static = %.17g (with k_mean it was k(0)/k_mean = %.6f)\n",
                  r.signal[GD_SIG_F_N][0] / m.static_force_N, k0 / 5.2e8);
    gd_assert_rel(r.signal[GD_SIG_F_N][0], m.static_force_N, 1e-12);
    gd_response_fini(&r);
    gd_model_fini(&m);

    /* With an excitation: x(0) = delta - e(0) = D + F / k(0). */
    s.te_source = GD_TE_HARMONIC;
    s.te_orders = 2;
    s.te_amplitude_m[0] = 3e-6;
    s.te_amplitude_m[1] = 1e-6;
    s.te_phases = 2;
    s.te_phase_rad[0] = 0.0;
    s.te_phase_rad[1] = PI / 2;   /* e'(0) = 0 needs sin(phase) = 0 in every order: */
    s.te_phase_rad[1] = PI;       /* both at 0 or pi */
    resolve(&s, &m);
    double e0, ed0;
    gd_model_excitation(&m, 0.0, &e0, &ed0);
    gd_assert_abs(e0, 2e-6, 1e-18);
    gd_assert_abs(ed0, 0.0, 1e-9);
    solve(&m, &r);
    gd_assert_rel(r.signal[GD_SIG_F_N][0], m.static_force_N, 1e-9);
    gd_assert_rel(r.signal[GD_SIG_DELTA][0] - e0,
                  m.backlash_half_m + m.static_force_N / k0, 1e-12);
    gd_response_fini(&r);
    gd_model_fini(&m);

    /* Unloaded: the middle of the gap, no force. */
    s.pinion_torque_N_m = 0.0;
    resolve(&s, &m);
    gd_assert_abs(gd_model_delta(&m, m.initial_state), e0, 1e-18);
    gd_model_fini(&m);
}


/* A fluctuating torque A sin(W t) against the constant load swings the
 * pair's free rotation; the static start gives it the periodic velocity
 * -A / (I_rb W) at the pinion (R_p th_p' = R_g th_g', so delta' = 0), so
 * over whole torque periods the pinion's mean angular velocity is 0 and
 * the swing stays within A / (I_rb W^2) about its start. From rest the
 * mean would be A / (I_rb W): order 28 at the paper's speed drifted by
 * more than a radian in 4 s and tripped the divergence guard. */
static void test_torque_fluctuation_no_drift(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.torque_fluctuation_N_m = 20.0;
    s.torque_order = 28.0;
    gd_model m;
    resolve(&s, &m);
    const double w = 2.0 * PI / m.torque_period_s;
    const double ratio = m.pinion.mesh_radius_m / m.gear.mesh_radius_m;
    const double i_rb = m.pinion.inertia_kg_m2 + m.gear.inertia_kg_m2 * ratio * ratio;
    const double w0 = -s.torque_fluctuation_N_m / (i_rb * w);
    gd_assert_rel(m.initial_state[GD_DOF + GD_Q_THP], w0, 1e-15);
    gd_assert_rel(m.initial_state[GD_DOF + GD_Q_THG], w0 * ratio, 1e-15);
    gd_assert_abs(gd_model_delta(&m, m.initial_state + GD_DOF), 0.0, 1e-15 * fabs(w0));
    /* 40 torque periods, a row per step: the mean of th_p over whole
     * periods is its start value plus at most a few percent of the swing
     * (the mesh's own vibration rides on it); from rest it would have
     * moved by A / (I_rb W) * t_end, some 40 * 2 pi swings. */
    const double swing = s.torque_fluctuation_N_m / (i_rb * w * w);
    gd_model_fini(&m);
    s.t_end_s = 40.0 * 60.0 / (s.torque_order * s.pinion_speed_rpm);
    s.t_steady_s = 0.0;
    s.output_stride = 1;
    resolve(&s, &m);
    gd_response r;
    solve(&m, &r);
    double lo = INFINITY, hi = -INFINITY, mean = 0.0;
    for (size_t i = 0; i < r.rows; i++) {
        const double th = r.signal[GD_SIG_TH_P][i];
        lo = fmin(lo, th);
        hi = fmax(hi, th);
        mean += th;
    }
    mean /= (double)r.rows;
    const double th0 = m.initial_state[GD_Q_THP];
    print_message("free rotation: swing A/(I_rb W^2) = %.4e rad, range %.4e rad, mean - start "
                  "%.4e rad\n", swing, hi - lo, mean - th0);
    assert_true(hi - lo < 2.2 * swing);
    assert_true(hi - lo > 1.8 * swing);
    assert_true(fabs(mean - th0) < 0.1 * swing);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

/* ---- time shares ---- */

static void test_time_share_analytic(void **state)
{
    (void)state;
    const double A = 2.0, D = 1.2, w = 2.0 * PI;   /* period 1 s */
    const size_t n = 100000;
    const double h = 3.0 / (double)n;              /* three periods */
    gd_contact_time c = {0};
    double x0 = 0.0;
    for (size_t i = 1; i <= n; i++) {
        const double x1 = A * sin(w * (double)i * h);
        gd_contact_time_step(&c, D, x0, x1, h);
        x0 = x1;
    }
    const double gap = 2.0 / PI * asin(D / A), back = 0.5 - asin(D / A) / PI;
    print_message("x = A sin(w t): gap share %.12f (exact %.12f), back %.12f (%.12f)\n",
                  c.gap_s / c.window_s, gap, c.back_s / c.window_s, back);
    gd_assert_rel(c.window_s, 3.0, 1e-10);   /* 1e5 steps summed */
    /* Linear between steps: a crossing moves by at most |x''/x'| h^2 / 8
     * = w tan(asin(D/A)) h^2 / 8 = 5.3e-10 s here, four a period. */
    gd_assert_abs(c.gap_s / c.window_s, gap, 4e-9);
    gd_assert_abs(c.back_s / c.window_s, back, 4e-9);
    assert_int_equal(c.drive_impacts, 3);   /* rising through +D once a period */
    assert_int_equal(c.back_impacts, 3);

    /* One step across both boundaries: exact for a line. */
    gd_contact_time one = {0};
    gd_contact_time_step(&one, 1.0, 3.0, -1.0, 1.0);   /* x = 3 - 4 s */
    gd_assert_rel(one.gap_s, 0.5, 1e-15);              /* s in [0.5, 1] */
    assert_true(one.back_s == 0.0);
    gd_contact_time_step(&one, 1.0, -1.0, -3.0, 1.0);
    gd_assert_rel(one.back_s, 1.0, 1e-15);
    assert_int_equal(one.back_impacts, 1);
    assert_int_equal(one.drive_impacts, 0);
}

/* A contact-loss case: the paper's pair at 4000 rpm, 20 N m, a 20 um TE. */
static void loss_case(gd_case_spec *s)
{
    paper_case(s, 10.0);
    s->damping_in_backlash = false;
    s->pinion_speed_rpm = 4000.0;
    s->pinion_torque_N_m = 20.0;
    s->te_source = GD_TE_HARMONIC;
    s->te_orders = 1;
    s->te_amplitude_m[0] = 20e-6;
    s->t_end_s = 0.15;
    s->t_steady_s = 0.1;
}

/* The share of rows, as summary.json had it before the shares of time. */
static double row_share(const gd_model *m, const gd_response *r)
{
    size_t k = 0, n = 0;
    for (size_t i = r->steady_begin; i < r->rows; i++, n++) {
        double e, ed;
        gd_model_excitation(m, r->t_s[i] / m->mesh_period_s, &e, &ed);
        k += fabs(r->signal[GD_SIG_DELTA][i] - e) <= m->backlash_half_m;
    }
    return (double)k / (double)n;
}

static void test_shares_independent_of_stride(void **state)
{
    (void)state;
    gd_case_spec s;
    loss_case(&s);
    gd_model m1;
    resolve(&s, &m1);
    s.steps_per_mesh_period = m1.steps_per_mesh_period;
    s.output_stride = 1;
    gd_model_fini(&m1);
    double loss[2], back[2], rows[2];
    static const int stride[2] = {1, 8};
    for (int k = 0; k < 2; k++) {
        s.output_stride = stride[k];
        gd_model m;
        resolve(&s, &m);
        gd_response r;
        solve(&m, &r);
        gd_summary sum;
        gd_summary_compute(&m, &r, &sum);
        assert_true(sum.contact_from_steps);
        loss[k] = sum.loss_fraction;
        back[k] = sum.backside_fraction;
        rows[k] = row_share(&m, &r);
        gd_response_fini(&r);
        gd_model_fini(&m);
    }
    print_message("loss fraction, strides 1 and 8: rows %.12f, %.12f; time %.15f, %.15f\n",
                  rows[0], rows[1], loss[0], loss[1]);
    assert_true(loss[0] > 0.1 && loss[0] < 0.99);   /* a real contact-loss case */
    gd_assert_abs(loss[1], loss[0], 1e-12);
    gd_assert_abs(back[1], back[0], 1e-12);
}

/* ---- impacts ---- */

static void summary_of(const gd_case_spec *s, gd_summary *sum)
{
    gd_model m;
    resolve(s, &m);
    gd_response r;
    solve(&m, &r);
    gd_summary_compute(&m, &r, sum);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

static void test_impact_classes(void **state)
{
    (void)state;
    gd_case_spec s;
    gd_summary sum;

    /* 300 rpm, 100 N m, a 1 um TE: the teeth never part. */
    paper_case(&s, 10.0);
    s.damping_in_backlash = false;
    s.te_source = GD_TE_HARMONIC;
    s.te_orders = 1;
    s.te_amplitude_m[0] = 1e-6;
    s.t_end_s = 0.3;
    s.t_steady_s = 0.2;
    summary_of(&s, &sum);
    assert_int_equal(sum.impacts, GD_IMPACT_NONE);
    assert_string_equal(gd_impact_class_name(sum.impacts), "no impact");
    assert_true(sum.loss_fraction == 0.0 && sum.backside_fraction == 0.0);
    assert_true(sum.drive_impacts_per_mesh_period == 0.0);
    assert_true(sum.back_impacts_per_mesh_period == 0.0);

    /* Near resonance (4600 rpm), 100 N m and an 8 um TE: the teeth part and
     * strike again on the drive flank only. The motion is irregular, so the
     * counts move with the last bits of the integration; the class does not
     * anywhere within 4575-4650 rpm and 7.4-8.6 um (measured; at 10 um the
     * back flank is struck now and then). */
    paper_case(&s, 10.0);
    s.damping_in_backlash = false;
    s.pinion_speed_rpm = 4600.0;
    s.te_source = GD_TE_HARMONIC;
    s.te_orders = 1;
    s.te_amplitude_m[0] = 8e-6;
    s.t_end_s = 0.15;
    s.t_steady_s = 0.1;
    summary_of(&s, &sum);
    print_message("single-sided: %.4f drive impacts a mesh period, loss %.4f\n",
                  sum.drive_impacts_per_mesh_period, sum.loss_fraction);
    assert_int_equal(sum.impacts, GD_IMPACT_SINGLE_SIDED);
    assert_string_equal(gd_impact_class_name(sum.impacts), "single-sided");
    assert_true(sum.drive_impacts_per_mesh_period > 0.01);
    assert_true(sum.back_impacts_per_mesh_period == 0.0 && sum.backside_fraction == 0.0);

    /* Unloaded, driven by a fluctuating torque of 50 N m once a mesh period
     * (order 28 a pinion revolution): rattle on both flanks. */
    paper_case(&s, 10.0);
    s.pinion_torque_N_m = 0.0;
    s.torque_fluctuation_N_m = 50.0;
    s.torque_order = 28.0;
    s.t_end_s = 0.3;
    s.t_steady_s = 0.2;
    summary_of(&s, &sum);
    print_message("double-sided: %.4f drive and %.4f back impacts a mesh period, loss %.4f, "
                  "back %.4f\n", sum.drive_impacts_per_mesh_period,
                  sum.back_impacts_per_mesh_period, sum.loss_fraction, sum.backside_fraction);
    assert_int_equal(sum.impacts, GD_IMPACT_DOUBLE_SIDED);
    assert_string_equal(gd_impact_class_name(sum.impacts), "double-sided");
    assert_true(sum.drive_impacts_per_mesh_period > 0.1);
    assert_true(sum.back_impacts_per_mesh_period > 0.1);
    assert_true(isnan(sum.dynamic_factor));   /* no static force */
}

/* Coast: T_p < 0 presses the back flanks; with a small TE they stay there. */
static void test_coast_back_flank(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 10.0);
    s.pinion_torque_N_m = -100.0;
    s.te_source = GD_TE_HARMONIC;
    s.te_orders = 1;
    s.te_amplitude_m[0] = 1e-6;
    s.t_end_s = 0.3;
    s.t_steady_s = 0.2;
    gd_model m;
    resolve(&s, &m);
    /* The static state on the back flank: x = -D + F / k(0), F < 0. */
    double e0, ed0;
    gd_model_excitation(&m, 0.0, &e0, &ed0);
    gd_assert_rel(gd_model_delta(&m, m.initial_state) - e0,
                  -m.backlash_half_m + m.static_force_N / 7.0e8, 1e-12);
    gd_response r;
    solve(&m, &r);
    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);
    assert_true(sum.backside_fraction == 1.0);
    assert_true(sum.loss_fraction == 0.0);
    assert_int_equal(sum.impacts, GD_IMPACT_NONE);
    /* The mirrored dynamic factor, min F_n / F_static, near 1. */
    assert_true(sum.dynamic_factor > 1.0 && sum.dynamic_factor < 1.2);
    assert_true(sum.steady[GD_SIG_F_N].max < 0.0);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

/* ---- the TE table ---- */

static void test_te_table(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_te_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256];
    snprintf(path, sizeof path, "%s/te.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    /* e_um = 2 sin(2 pi j / 16): a header, then 16 rows. */
    fprintf(f, "e_um\n");
    for (int j = 0; j < 16; j++)
        fprintf(f, "%.17g\n", 2.0 * sin(2.0 * PI * j / 16.0));
    fclose(f);
    gd_case_spec s;
    paper_case(&s, 10.0);
    s.te_source = GD_TE_TABLE;
    snprintf(s.te_table_path, sizeof s.te_table_path, "%s", path);
    s.t_end_s = 0.02;
    s.t_steady_s = 0.01;
    gd_model m;
    resolve(&s, &m);
    assert_true(gd_model_has_excitation(&m));
    assert_int_equal(m.excitation.table_count, 16);
    for (int j = 0; j < 16; j++) {
        double e, ed;
        gd_model_excitation(&m, j / 16.0 + 3.0, &e, &ed);   /* periodic */
        gd_assert_abs(e, 2e-6 * sin(2.0 * PI * j / 16.0), 1e-20);
    }
    /* e' is the derivative of e (central difference in phase). */
    for (double tau = 0.013; tau < 1.0; tau += 0.0917) {
        double e1, e2, ed, dummy;
        const double d = 1e-7;
        gd_model_excitation(&m, tau - d, &e1, &dummy);
        gd_model_excitation(&m, tau + d, &e2, &dummy);
        gd_model_excitation(&m, tau, &dummy, &ed);
        gd_assert_rel(ed, (e2 - e1) / (2 * d * m.mesh_period_s), 1e-6);
    }
    /* Close to the sinusoid it samples (cubic: error ~ (pi/8)^4 / 24 of it). */
    double e, ed;
    gd_model_excitation(&m, 1.0 / 32.0, &e, &ed);
    gd_assert_rel(e, 2e-6 * sin(2.0 * PI / 32.0), 2e-2);
    gd_response r;
    solve(&m, &r);
    gd_response_fini(&r);
    gd_model_fini(&m);

    /* Too short a table: the file named. */
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "1\n2\n3\n");
    fclose(f);
    gd_error err = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &err), GD_ERR_INPUT);
    assert_non_null(strstr(err.message, "3 rows: a TE table needs at least 4"));
    assert_string_equal(err.key, "excitation.te_table");
    remove(path);
    rmdir(dir);

    /* static_te: refused naming the key. */
    s.te_source = GD_TE_STATIC;
    memset(&err, 0, sizeof err);
    assert_int_equal(gd_model_resolve(&s, &m, &err), GD_ERR_INPUT);
    assert_string_equal(err.key, "excitation.te_source");
    assert_non_null(strstr(err.message, "needs stiffness.model = potential_energy"));
}

/* The numerics audit's model check: the same closed form at r = 0.9, in
 * audit.json's "model_checks". */
static void test_audit_sdof_entry(void **state)
{
    (void)state;
    gd_audit_sdof c;
    gd_error err = {0};
    const double t0 = gd_test_now_s();
    assert_int_equal(gd_audit_sdof_check(&c, &err), GD_OK);
    const double dt = gd_test_now_s() - t0;
    print_message("audit SDOF check: r = %.12f, worst relative error %.3e, %lu steps, %.3f s\n",
                  c.r, c.max_rel_error, c.steps, dt);
    gd_assert_rel(c.r, 0.9, 1e-12);
    assert_true(c.pass && c.max_rel_error <= 1e-6);
    for (int j = 0; j < 3; j++)
        assert_true(c.rel_error[j] <= c.max_rel_error && c.computed[j] > 0.0);
    gd_assert_rel(c.closed_form[0], 1e-6 * 0.81 / sqrt(0.19 * 0.19 + 0.09 * 0.09), 1e-9);
    assert_true(c.steps < 200000);   /* cheap: well under 0.2 s at -O2 */
    cJSON *o = gd_audit_json(NULL, 0);
    assert_non_null(o);
    const cJSON *checks = cJSON_GetObjectItemCaseSensitive(o, "model_checks");
    assert_int_equal(cJSON_GetArraySize(checks), 1);
    const cJSON *e = cJSON_GetArrayItem(checks, 0);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(e, "name")->valuestring,
                        "sdof_te_closed_form");
    assert_true(cJSON_GetObjectItemCaseSensitive(e, "max_rel_error")->valuedouble ==
                c.max_rel_error);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "pass")));
    cJSON_Delete(o);
}

/* The audit's energy balance with an excitation and a fluctuating torque
 * (smooth: the teeth stay in contact): the TE's work -F_n e' and the
 * fluctuation's close it; leaving them out (the balance of delta alone)
 * would not. */
static void test_energy_balance_excited(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 10.0);
    s.t_end_s = 0.3;
    s.t_steady_s = 0.2;
    s.te_source = GD_TE_HARMONIC;
    s.te_orders = 2;
    s.te_amplitude_m[0] = 5e-6;
    s.te_amplitude_m[1] = 2e-6;
    s.torque_fluctuation_N_m = 20.0;
    s.torque_order = 28.0;
    gd_model m;
    resolve(&s, &m);
    gd_solve_options opt;
    gd_solve_options_default(&opt);
    opt.store_velocity = true;
    gd_response r;
    gd_error err = {0};
    assert_int_equal(gd_solve_ex(&m, &opt, &r, &err), GD_OK);
    gd_audit_energy e;
    assert_int_equal(gd_audit_energy_balance(&m, &r, true, &e, &err), GD_OK);
    print_message("energy balance with TE and torque fluctuation: W_in %.6e J, W_param %.6e J, "
                  "D %.6e J, rel_residual %.3e\n", e.w_in_J, e.w_param_J, e.dissipated_J,
                  e.rel_residual);
    assert_true(e.rel_residual < 1e-5);
    assert_true(e.pass);
    assert_true(e.dissipated_J > 1e-4);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

/* examples/rattle.ini through `geardyn run`: double-sided, its counts;
 * the same case with a harmonic TE added: response.csv gains te_m after
 * F_z_N and summary.json a steady.te_m; without one the header is the
 * contract's line exactly. */
static char *run_case(const char *dir, const char *ini, const char *file)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' run '%s' --out out >/dev/null 2>err.txt", dir,
             GD_GEARDYN_EXE, ini);
    assert_int_equal(system(cmd), 0);
    char path[1024];
    snprintf(path, sizeof path, "%s/out/rattle/%s", dir, file);
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    return text;
}

static void test_rattle_example(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_rattle_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char *json = run_case(dir, GD_SOURCE_DIR "/examples/rattle.ini", "summary.json");
    cJSON *o = cJSON_Parse(json);
    assert_non_null(o);
    const cJSON *imp = cJSON_GetObjectItemCaseSensitive(o, "impacts");
    const char *cls = cJSON_GetObjectItemCaseSensitive(imp, "classification")->valuestring;
    const double drive =
        cJSON_GetObjectItemCaseSensitive(imp, "drive_side_per_mesh_period")->valuedouble;
    const double back =
        cJSON_GetObjectItemCaseSensitive(imp, "back_side_per_mesh_period")->valuedouble;
    print_message("examples/rattle.ini: %s, %.6f drive-side and %.6f back-side impacts a "
                  "mesh period\n", cls, drive, back);
    assert_string_equal(cls, "double-sided");
    assert_true(drive > 1.0 && back > 1.0);
    assert_null(cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(o, "steady"), "te_m"));
    cJSON_Delete(o);
    free(json);
    char *csv = run_case(dir, GD_SOURCE_DIR "/examples/rattle.ini", "response.csv");
    const char *contract = "t_s,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,theta_g_rad,delta_m,"
                           "k_N_per_m,F_n_N,F_y_N,F_z_N\n";
    assert_true(strncmp(csv, contract, strlen(contract)) == 0);
    free(csv);

    /* With a TE: the rattle case and 5 um of mesh order 1. */
    char ini[1024];
    snprintf(ini, sizeof ini, "%s/te.ini", dir);
    char *src = gd_test_read_file(GD_SOURCE_DIR "/examples/rattle.ini", NULL);
    assert_non_null(src);
    FILE *f = fopen(ini, "w");
    assert_non_null(f);
    fprintf(f, "%s\n[excitation]\nte_source = harmonic\nte_amplitude_um = 5\n", src);
    fclose(f);
    free(src);
    csv = run_case(dir, "te.ini", "response.csv");
    const char *want = "t_s,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,theta_g_rad,delta_m,"
                       "k_N_per_m,F_n_N,F_y_N,F_z_N,te_m\n";
    assert_true(strncmp(csv, want, strlen(want)) == 0);
    /* Row 0 at t = 0: te_m = e(0) = 5e-6 m, the 13th number. */
    const char *row = strchr(csv, '\n') + 1;
    for (int c = 0; c < 12; c++)
        row = strchr(row, ',') + 1;
    gd_assert_rel(strtod(row, NULL), 5e-6, 1e-15);
    free(csv);
    json = run_case(dir, "te.ini", "summary.json");
    o = cJSON_Parse(json);
    const cJSON *te = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(o, "steady"), "te_m");
    assert_non_null(te);
    gd_assert_rel(cJSON_GetObjectItemCaseSensitive(te, "max")->valuedouble, 5e-6, 1e-6);
    gd_assert_rel(cJSON_GetObjectItemCaseSensitive(te, "p2p")->valuedouble, 1e-5, 1e-6);
    cJSON_Delete(o);
    free(json);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

/* [excitation] through the case-file reader: lists with commas or blanks,
 * the units, and a study whose cases give their orders separated by blanks. */
static void test_excitation_keys(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_tekeys_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char ini[512];
    snprintf(ini, sizeof ini, "%s/case.ini", dir);
    FILE *f = fopen(ini, "w");
    assert_non_null(f);
    char *src = gd_test_read_file(GD_SOURCE_DIR "/examples/rattle.ini", NULL);
    assert_non_null(src);
    fprintf(f, "%s\n[excitation]\nte_source = harmonic\nte_amplitude_um = 1, 0.5 0.25\n"
               "te_phase_deg = 90\n[study te]\nexcitation.te_amplitude_um = 2 1, 3\n"
               "ids = a, b\n", src);
    free(src);
    fclose(f);
    gd_case_list list;
    gd_error err = {0};
    if (gd_casefile_load(ini, &list, &err) != GD_OK)
        fail_msg("%s", err.message);
    assert_int_equal(list.count, 2);
    const gd_case_spec *a = &list.cases[0], *b = &list.cases[1];
    assert_int_equal(a->te_source, GD_TE_HARMONIC);
    assert_int_equal(a->te_orders, 2);
    gd_assert_rel(a->te_amplitude_m[0], 2e-6, 1e-15);
    gd_assert_rel(a->te_amplitude_m[1], 1e-6, 1e-15);
    assert_int_equal(b->te_orders, 1);
    gd_assert_rel(b->te_amplitude_m[0], 3e-6, 1e-15);
    assert_true(b->te_amplitude_m[1] == 0.0);
    assert_int_equal(b->te_phases, 1);
    gd_assert_rel(b->te_phase_rad[0], PI / 2, 1e-15);
    gd_assert_rel(a->torque_fluctuation_N_m, 20.0, 1e-15);
    gd_assert_rel(a->torque_order, 28.0, 1e-15);
    gd_assert_rel(a->pinion_torque_N_m, 2.0, 1e-15);
    assert_false(a->damping_in_backlash);
    char text[128];
    assert_int_equal(gd_casefile_format_value(a, "excitation.te_amplitude_um", text,
                                              sizeof text, &err), GD_OK);
    assert_string_equal(text, "2, 1");
    assert_int_equal(gd_casefile_format_value(a, "excitation.te_source", text, sizeof text,
                                              &err), GD_OK);
    assert_string_equal(text, "harmonic");
    gd_case_list_fini(&list);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

/* te_source = static_te on the modified teeth of examples/modified_teeth.ini:
 * e = TE_loaded - F / k (gd_excitation.c), so (a) unmodified teeth give
 * e = 0 exactly, and (b) run slowly (mesh frequency far below the first
 * mesh-coupled mode) the dynamic delta follows D + TE_loaded, the loaded
 * static TE of the modified teeth, within the small dynamic part. */
static void test_static_te_excitation(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_stte_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char ini[512];
    snprintf(ini, sizeof ini, "%s/case.ini", dir);
    FILE *f = fopen(ini, "w");
    assert_non_null(f);
    char *src = gd_test_read_file(GD_SOURCE_DIR "/examples/modified_teeth.ini", NULL);
    assert_non_null(src);
    fprintf(f, "%s\n[excitation]\nte_source = static_te\n", src);
    free(src);
    fclose(f);
    gd_case_list list;
    gd_error err = {0};
    if (gd_casefile_load(ini, &list, &err) != GD_OK)
        fail_msg("%s", err.message);
    gd_case_spec spec = list.cases[0];
    gd_case_list_fini(&list);

    /* (a) no modification: e = 0 at every phase. */
    gd_case_spec plain = spec;
    plain.stiffness.pe.pinion.tip_relief_m = plain.stiffness.pe.gear.tip_relief_m = 0.0;
    gd_model m;
    if (gd_model_resolve(&plain, &m, &err) != GD_OK)
        fail_msg("%s", err.message);
    assert_true(m.excitation.table_count >= 256);
    for (size_t i = 0; i < m.excitation.table_count; i++)
        assert_true(m.excitation.table_m[i] == 0.0);
    gd_model_fini(&m);

    /* (b) 200 rpm: 93 Hz of mesh frequency against modes above 700 Hz.
     * Not slower: the slices entering and leaving make e rich in high mesh
     * orders, and at 60 rpm order 26 meets the first mode (|delta - want|
     * reaches a fifth of the TE there, a true resonance, not an error). */
    spec.pinion_speed_rpm = 200.0;
    spec.t_end_s = 1.0;
    spec.t_steady_s = 0.5;
    if (gd_model_resolve(&spec, &m, &err) != GD_OK)
        fail_msg("%s", err.message);
    const size_t n = m.stiffness.table_count;
    double *te = malloc(n * sizeof *te);
    assert_non_null(te);
    assert_int_equal(gd_static_te_loaded(&m.stiffness, m.static_force_N, n, te, &err), GD_OK);
    double te_min = te[0], te_max = te[0];
    for (size_t i = 1; i < n; i++) {
        te_min = fmin(te_min, te[i]);
        te_max = fmax(te_max, te[i]);
    }
    gd_response r;
    if (gd_solve(&m, &r, &err) != GD_OK)
        fail_msg("%s", err.message);
    /* On the table's phases e + F / k is TE_loaded bit for bit apart from
     * one rounding; between them both are interpolated (k linearly, e by
     * the cubic), so the quasi-static delta is D + e(t) + F / k(t). */
    double worst = 0.0, on_table = 0.0;
    for (size_t j = 0; j < n; j++) {
        double e, e_dot;
        gd_model_excitation(&m, (double)j / (double)n, &e, &e_dot);
        on_table = fmax(on_table, fabs(e + m.static_force_N / m.stiffness.table_N_per_m[j] -
                                       te[j]));
    }
    for (size_t i = r.steady_begin; i < r.rows; i++) {
        const double tau = r.t_s[i] / m.mesh_period_s;
        double e, e_dot;
        gd_model_excitation(&m, tau, &e, &e_dot);
        const double want =
            m.backlash_half_m + e + m.static_force_N / gd_stiffness_eval(&m.stiffness, tau);
        worst = fmax(worst, fabs(r.signal[GD_SIG_DELTA][i] - want));
    }
    assert_true(on_table <= 1e-3 * (te_max - te_min));
    print_message("static_te at 200 rpm: |delta - (D + e + F/k)| <= %.3g m, on the table "
                  "|e + F/k - TE_loaded| <= %.3g m, TE_loaded p2p %.3g m\n", worst, on_table,
                  te_max - te_min);
    assert_true(worst < 0.1 * (te_max - te_min));
    free(te);
    gd_response_fini(&r);
    gd_model_fini(&m);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sdof_closed_form),
        cmocka_unit_test(test_static_te_excitation),
        cmocka_unit_test(test_static_start_exact),
        cmocka_unit_test(test_torque_fluctuation_no_drift),
        cmocka_unit_test(test_time_share_analytic),
        cmocka_unit_test(test_shares_independent_of_stride),
        cmocka_unit_test(test_impact_classes),
        cmocka_unit_test(test_coast_back_flank),
        cmocka_unit_test(test_te_table),
        cmocka_unit_test(test_audit_sdof_entry),
        cmocka_unit_test(test_energy_balance_excited),
        cmocka_unit_test(test_rattle_example),
        cmocka_unit_test(test_excitation_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
