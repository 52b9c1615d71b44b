/* test_periodicity.c — Poincaré classification on synthetic responses of
 * known period: period-1, period-2, period-3, a decaying transient (not
 * settled), one that has decayed (period-1), a quasi-periodic beat (not
 * periodic), a window too short to judge, and a period that is not a whole
 * number of rows (interpolated samples).
 *
 * Spreads: a signal sampled at exactly the same phase repeats to round-off,
 * so period-n spreads are asserted < 1e-12 (values of order 1 normalised by
 * p2p ~ 1). With 47.3 rows per period the cubic interpolation error bound
 * (2 pi h / R)^4 * 0.5625 / 24 of a harmonic of amplitude A is 7.7e-6 A for
 * h = 1 and 1.2e-4 A for h = 2 at R = 47.3; asserted spread < 2e-4.
 */
#include "gd_test.h"

#include <math.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_analysis_output.h"
#include "gd_periodicity.h"
#include "geardyn/response.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef double (*signal_fn)(double t, double T, int sig);

static double mesh_only(double t, double T, int sig)
{
    return 1.0 + 0.5 * sig + cos(2.0 * M_PI * t / T + sig) + 0.3 * cos(4.0 * M_PI * t / T);
}

/* Subharmonic of order 1/2 on y_p only: the others stay period-1. */
static double period2(double t, double T, int sig)
{
    double v = mesh_only(t, T, sig);
    if (sig == GD_SIG_Y_P)
        v += 0.2 * cos(M_PI * t / T + 0.3);
    return v;
}

static double period3(double t, double T, int sig)
{
    double v = mesh_only(t, T, sig);
    if (sig == GD_SIG_DELTA)
        v += 0.1 * cos(2.0 * M_PI * t / (3.0 * T) + 0.5);
    return v;
}

/* A free oscillation at 1.37 f_mesh decaying with rate 40 /s: over the
 * steady window [0.2, 0.4] s it falls by e^-8 (a ratio 3e-4 between the
 * samples' first and last thirds) yet is still 0.4 % of p2p (about 2.6) at t = 0.2 s. */
static double transient(double t, double T, int sig)
{
    return mesh_only(t, T, sig) + 30.0 * exp(-40.0 * t) * cos(2.0 * M_PI * 1.37 * t / T);
}

/* The same transient with rate 400 /s: e^-80 by t = 0.2 s. */
static double settled(double t, double T, int sig)
{
    return mesh_only(t, T, sig) + 10.0 * exp(-400.0 * t) * cos(2.0 * M_PI * 1.37 * t / T);
}

/* An incommensurate tone of constant amplitude: quasi-periodic. */
static double quasi(double t, double T, int sig)
{
    return mesh_only(t, T, sig) + 0.2 * cos(2.0 * M_PI * (sqrt(2.0) / 3.0) * t / T);
}

/* A rest state (a constant mesh stiffness from the static start): each
 * signal sits at its level, 1e-5 .. 6e-5 like the paper's deflections,
 * and moves only by round-off, here +-1e-20 from a fixed pseudo-random
 * sequence (about 16 bits of the 53 lost, as RK4's rounding does).
 * Divided by its own p2p that noise is O(1); against the floor
 * 1e-6 level it is <= 2e-20 / 1e-11 = 2e-9. */
static double at_rest(double t, double T, int sig)
{
    (void)T;
    unsigned long long x = (unsigned long long)llround(t * 1e4) * 2654435761ULL + (unsigned)sig;
    x ^= x >> 13;
    x *= 0x9E3779B97F4A7C15ULL;
    x ^= x >> 29;
    const double u = (double)(x % 2001ULL) / 1000.0 - 1.0;  /* in [-1, 1] */
    return 1e-5 * (1.0 + 0.5 * sig) + 1e-20 * u;
}

static void build(gd_response *r, size_t rows, double dt, size_t steady, double T, signal_fn fn)
{
    gd_error err = {0};
    assert_int_equal(gd_response_init(r, rows, &err), GD_OK);
    r->dt_row_s = dt;
    r->steady_begin = steady;
    for (size_t i = 0; i < rows; i++) {
        r->t_s[i] = (double)i * dt;
        for (int s = 0; s < GD_SIGNAL_COUNT; s++)
            r->signal[s][i] = fn(r->t_s[i], T, s);
    }
}

static gd_periodicity classify(signal_fn fn, double rows_per_period)
{
    const double dt = 1e-4, T = rows_per_period * dt;
    gd_response r;
    build(&r, 4001, dt, 2000, T, fn); /* t in [0, 0.4] s, steady from 0.2 s */
    double scratch[GD_PERIODICITY_SIGNALS * 64];
    assert_true(gd_periodicity_scratch_size(&r, T) <= sizeof scratch / sizeof scratch[0]);
    gd_periodicity p;
    gd_error err = {0};
    assert_int_equal(gd_periodicity_classify(&r, T, scratch, &p, &err), GD_OK);
    gd_response_fini(&r);
    return p;
}

static void test_period_1(void **state)
{
    (void)state;
    gd_periodicity p = classify(mesh_only, 50.0);
    assert_int_equal(p.cls, GD_PERIODIC);
    assert_int_equal(p.n, 1);
    assert_string_equal(p.class_name, "period-1");
    assert_int_equal(p.samples, 41); /* 2000 rows / 50 + 1 */
    gd_assert_abs(p.spread, 0.0, 1e-12);
}

static void test_rest_is_period_1(void **state)
{
    (void)state;
    gd_periodicity p = classify(at_rest, 50.0);
    assert_int_equal(p.cls, GD_PERIODIC);
    assert_int_equal(p.n, 1);
    assert_true(p.spread < 2e-9);
}

static void test_period_2_and_3(void **state)
{
    (void)state;
    gd_periodicity p = classify(period2, 50.0);
    assert_int_equal(p.cls, GD_PERIODIC);
    assert_int_equal(p.n, 2);
    assert_string_equal(p.class_name, "period-2");
    gd_assert_abs(p.spread, 0.0, 1e-12);
    /* The period-1 spread is the subharmonic's swing at the sampling phase:
     * at t_j = (40 + j) T the y_p samples are c + (-1)^j a, a = 0.2 cos 0.3;
     * 21 of +a and 20 of -a have their mean at a/41, so the largest
     * distance is a (1 + 1/41), over y_p's p2p (measured on the rows). */
    gd_response r;
    build(&r, 4001, 1e-4, 2000, 50e-4, period2);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 2000; i < r.rows; i++) {
        lo = fmin(lo, r.signal[GD_SIG_Y_P][i]);
        hi = fmax(hi, r.signal[GD_SIG_Y_P][i]);
    }
    gd_response_fini(&r);
    gd_assert_rel(p.spread_n[1], 0.2 * cos(0.3) * (1.0 + 1.0 / 41.0) / (hi - lo), 1e-9);
    assert_true(p.spread_n[1] > 50 * GD_PERIODICITY_TOL);

    p = classify(period3, 50.0);
    assert_int_equal(p.n, 3);
    assert_true(p.spread_n[1] > 10 * GD_PERIODICITY_TOL);
    assert_true(p.spread_n[2] > 10 * GD_PERIODICITY_TOL);
    gd_assert_abs(p.spread_n[6], 0.0, 1e-12); /* a multiple of 3 fits too */
}

static void test_transient_not_settled(void **state)
{
    (void)state;
    gd_periodicity p = classify(transient, 50.0);
    assert_int_equal(p.cls, GD_NOT_SETTLED);
    assert_int_equal(p.n, 0);
    assert_string_equal(p.class_name, "not settled");
    assert_true(p.spread > GD_PERIODICITY_TOL);
    /* e^-40*(0.2*2/3) ~ 5e-3 between the thirds (up to the cosine's sampling). */
    assert_true(p.decay_ratio < 0.05);
    char msg[512];
    gd_periodicity_describe(&p, msg, sizeof msg);
    assert_non_null(strstr(msg, "has not died out by t_steady = 0.2 s"));
    assert_non_null(strstr(msg, "lengthen"));

    /* summary.json's object says so, with the suggestion. */
    cJSON *o = gd_analysis_periodicity_json(&p);
    assert_non_null(o);
    assert_string_equal(cJSON_GetObjectItem(o, "class")->valuestring, "not settled");
    assert_int_equal(cJSON_GetObjectItem(o, "n")->valueint, 0);
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(o, "settled")));
    assert_non_null(strstr(cJSON_GetObjectItem(o, "suggestion")->valuestring, "t_end"));
    gd_assert_rel(cJSON_GetObjectItem(o, "spread")->valuedouble, p.spread, 1e-15);
    cJSON_Delete(o);

    p = classify(settled, 50.0);
    assert_int_equal(p.cls, GD_PERIODIC);
    assert_int_equal(p.n, 1);
}

static void test_quasi_periodic(void **state)
{
    (void)state;
    gd_periodicity p = classify(quasi, 50.0);
    assert_int_equal(p.cls, GD_NOT_PERIODIC);
    assert_int_equal(p.n, 0);
    assert_true(p.spread > 10 * GD_PERIODICITY_TOL);
    assert_true(p.decay_ratio >= GD_PERIODICITY_DECAY);
}

static void test_non_whole_period(void **state)
{
    (void)state;
    gd_periodicity p = classify(period2, 47.3);
    assert_int_equal(p.n, 2);
    assert_true(p.spread < 2e-4);
    assert_int_equal(p.samples, 43); /* floor(2000 / 47.3) + 1 */
}

static void test_too_short_and_errors(void **state)
{
    (void)state;
    gd_response r;
    build(&r, 100, 1e-4, 60, 50e-4, mesh_only); /* 40 steady rows < one period */
    gd_periodicity p;
    gd_error err = {0};
    assert_int_equal(gd_periodicity_classify(&r, 50e-4, NULL, &p, &err), GD_OK);
    assert_int_equal(p.cls, GD_TOO_SHORT);
    assert_int_equal(p.samples, 1);
    assert_int_equal(gd_periodicity_classify(&r, 0.0, NULL, &p, &err), GD_ERR_INPUT);
    gd_response_fini(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_period_1),
        cmocka_unit_test(test_rest_is_period_1),
        cmocka_unit_test(test_period_2_and_3),
        cmocka_unit_test(test_transient_not_settled),
        cmocka_unit_test(test_quasi_periodic),
        cmocka_unit_test(test_non_whole_period),
        cmocka_unit_test(test_too_short_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
