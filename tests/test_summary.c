/* test_summary.c — gd_summary_compute on signals with closed forms:
 * a sine over whole periods, a constant, a sum that an uncompensated loop
 * gets wrong, contact fractions of a hand-made delta sequence, the dynamic
 * factor and the mesh frequency; the steady window's start; no steady rows.
 */
#include "gd_test.h"

#include <math.h>
#include <string.h>

#include "geardyn/summary.h"

#define EPS 2.220446049250313e-16
#define PI 3.14159265358979323846

/* A model with only what the summary reads. */
static void model_init(gd_model *m)
{
    memset(m, 0, sizeof *m);
    m->mesh_period_s = 0.0078125; /* 2^-7: 1/T is 128 exactly */
    m->backlash_half_m = 1e-5;
    m->pinion.torque_N_m = 100.0;
    m->pinion.mesh_radius_m = 0.05;
    m->helix_angle_rad = 0.0;
}

static void response_make(gd_response *r, size_t rows, size_t steady_begin)
{
    gd_error e = {0};
    assert_int_equal(gd_response_init(r, rows, &e), GD_OK);
    r->steady_begin = steady_begin;
    for (size_t i = 0; i < rows; i++)
        r->t_s[i] = (double)i * 1e-4;
}

/* Rows before steady_begin hold values that would change every figure, so
 * that using them would fail the test. */
static void fill_transient(gd_response *r, double v)
{
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        for (size_t i = 0; i < r->steady_begin; i++)
            r->signal[s][i] = v;
}

static void test_sine_whole_periods(void **state)
{
    (void)state;
    const size_t P = 64, K = 10, begin = 37; /* P divisible by 4: peaks sampled */
    const double A = 2.5e-6;
    gd_model m;
    model_init(&m);
    gd_response r;
    response_make(&r, begin + P * K, begin);
    fill_transient(&r, 1e3);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        for (size_t i = 0; i < P * K; i++)
            /* i mod P keeps the argument below 2 pi: its rounding is one ulp of
             * 2 pi, not K times that, so each sample is within ~4 ulp of A. */
            r.signal[s][begin + i] = A * sin(2.0 * PI * (double)(i % P) / (double)P);

    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);
    assert_int_equal(sum.steady_rows, P * K);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        const gd_stats *st = &sum.steady[s];
        /* sum over whole periods of sin = 0, of sin^2 = P/2 (P > 2): the only
         * errors are the samples' own (<= 4 ulp of A each, averaged), so
         * 8 eps A and 8 eps relative bound them with margin. */
        gd_assert_abs(st->mean, 0.0, 8 * EPS * A);
        gd_assert_rel(st->rms, A / sqrt(2.0), 8 * EPS);
        gd_assert_rel(st->max, A, 2 * EPS);
        gd_assert_rel(st->min, -A, 2 * EPS);
        gd_assert_rel(st->p2p, 2 * A, 2 * EPS);
    }
    gd_response_fini(&r);
}

static void test_constant(void **state)
{
    (void)state;
    const double c = -3.7e8;
    gd_model m;
    model_init(&m);
    gd_response r;
    response_make(&r, 1000, 400);
    fill_transient(&r, 0.0);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        for (size_t i = 400; i < 1000; i++)
            r.signal[s][i] = c;
    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        const gd_stats *st = &sum.steady[s];
        /* 600 c summed with compensation is 600 c to one rounding; / 600 gives c. */
        gd_assert_rel(st->mean, c, EPS);
        /* x / 2^e is -0.689... exactly, its square summed 600 times: rms = |c|. */
        gd_assert_rel(st->rms, fabs(c), 2 * EPS);
        assert_true(st->min == c && st->max == c && st->p2p == 0.0);
    }
    gd_response_fini(&r);
}

static void test_compensated_mean(void **state)
{
    (void)state;
    /* 1e16 + 1 rounds to 1e16 in a plain loop, which then yields mean 0.25;
     * the exact mean of {1e16, 1, -1e16, 1} is 0.5. rms: sqrt(2e32 / 4). */
    gd_model m;
    model_init(&m);
    gd_response r;
    response_make(&r, 4, 0);
    const double x[4] = {1e16, 1.0, -1e16, 1.0};
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        memcpy(r.signal[s], x, sizeof x);
    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);
    assert_true(sum.steady[GD_SIG_Y_P].mean == 0.5);
    gd_assert_rel(sum.steady[GD_SIG_Y_P].rms, 1e16 / sqrt(2.0), 2 * EPS);
    assert_true(sum.steady[GD_SIG_Y_P].p2p == 2e16);
    gd_response_fini(&r);
}

static void test_contact_fractions(void **state)
{
    (void)state;
    gd_model m;
    model_init(&m); /* D = 1e-5 */
    gd_response r;
    response_make(&r, 13, 3);
    fill_transient(&r, 0.0); /* three rows "in backlash" that must not count */
    /* |delta| <= D (the boundary included): 1e-5, 0, -1e-5, 5e-6 -> 4 of 10;
     * delta < -D: -1.0000001e-5, -3e-5, -2e-5 -> 3 of 10. */
    const double delta[10] = {2e-5,  1e-5, 0.0,  -1e-5, -1.0000001e-5,
                              -3e-5, 5e-6, 2e-5, 3e-5,  -2e-5};
    memcpy(r.signal[GD_SIG_DELTA] + 3, delta, sizeof delta);
    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);
    assert_int_equal(sum.steady_rows, 10);
    assert_true(sum.loss_fraction == 0.4);
    assert_true(sum.backside_fraction == 0.3);
    gd_response_fini(&r);
}

static void test_dynamic_factor_and_mesh_frequency(void **state)
{
    (void)state;
    gd_model m;
    model_init(&m);
    m.helix_angle_rad = PI / 3.0; /* F_static = 100 / (0.05 * 0.5) = 4000 N */
    gd_response r;
    response_make(&r, 6, 2);
    fill_transient(&r, 1e6); /* a transient peak far above the steady one */
    const double fn[4] = {1000.0, 3000.0, 2000.0, -500.0};
    memcpy(r.signal[GD_SIG_F_N] + 2, fn, sizeof fn);
    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);
    /* cos(pi/3) is 0.5 to about 1 ulp: 3000 / 4000 to a few eps. */
    gd_assert_rel(sum.dynamic_factor, 0.75, 4 * EPS);
    assert_true(sum.mesh_frequency_Hz == 128.0);
    gd_response_fini(&r);
}

static void test_no_steady_rows(void **state)
{
    (void)state;
    gd_model m;
    model_init(&m);
    gd_response r;
    response_make(&r, 5, 5);
    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);
    assert_int_equal(sum.steady_rows, 0);
    assert_true(isnan(sum.steady[GD_SIG_F_N].mean) && isnan(sum.loss_fraction) &&
                isnan(sum.dynamic_factor));
    assert_true(sum.mesh_frequency_Hz == 128.0);
    gd_response_fini(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine_whole_periods),
        cmocka_unit_test(test_constant),
        cmocka_unit_test(test_compensated_mean),
        cmocka_unit_test(test_contact_fractions),
        cmocka_unit_test(test_dynamic_factor_and_mesh_frequency),
        cmocka_unit_test(test_no_steady_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
