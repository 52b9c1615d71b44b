/* test_analysis_output.c — the analysis on solved runs of the model, and
 * the files it writes (slow: each test integrates 1 s of the paper's pair).
 *
 * - The paper's case (beta = 18 deg, 300 rpm, 100 Nm, harmonic stiffness):
 *   the k_N_per_m row of the harmonics table reads the stiffness amplitude
 *   1.2e8 N/m at order 1 with phase 0 (the response samples k(t) exactly, on
 *   bins: round-off only, asserted 1e-9 relative, 1e-9 rad); Parseval: the
 *   six orders carry the steady variance, sum_h A_h^2 / 2 = var within 1 %
 *   for every signal that moves (the motion is period-1 and mesh-driven, the
 *   rest of the spectrum is round-off and transient residue); the Fourier
 *   series of the six orders reproduces the time-domain p2p within 1 % (the
 *   orders above 6 are what is missing). The response is period-1.
 * - Spectra of the 11 signals cost less than the solve (timed and printed).
 * - Free decay (backlash 0, constant stiffness, no damping, every DOF
 *   displaced from equilibrium): each elastic mode of gd_modes shows a peak
 *   within one bin of its frequency. RK4's frequency error,
 *   ~(w dt)^4 / 120 relative, is < 1e-6 at 3 kHz here, far below a bin.
 * - spectrum.csv, modes.json and the summary additions read back.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, mkdtemp */
#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_analysis_output.h"
#include "geardyn/case.h"
#include "geardyn/model.h"
#include "geardyn/modes.h"
#include "gd_output.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"
#include "paper_case.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The paper's case at 18 deg (paper_case.h), named as the summary tests expect. */
static void paper_spec(gd_case_spec *s)
{
    paper_case(s, 18.0);
    snprintf(s->id, sizeof s->id, "beta18_T100");
}

static void resolve_and_solve(const gd_case_spec *spec, gd_model *m, gd_response *r)
{
    gd_error err = {0};
    gd_status st = gd_model_resolve(spec, m, &err);
    if (st != GD_OK)
        fail_msg("gd_model_resolve: %s", err.message);
    st = gd_solve(m, r, &err);
    if (st != GD_OK)
        fail_msg("gd_solve: %s", err.message);
}

static void stats(const double *x, size_t n, double *var, double *p2p)
{
    double mean = 0.0, lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        mean += x[i];
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
    }
    mean /= (double)n;
    double v = 0.0;
    for (size_t i = 0; i < n; i++)
        v += (x[i] - mean) * (x[i] - mean);
    *var = v / (double)n;
    *p2p = hi - lo;
}

static void test_paper_case(void **state)
{
    (void)state;
    gd_case_spec spec;
    gd_model m;
    gd_response r;
    gd_error err = {0};
    paper_spec(&spec);
    double t0 = now_s();
    resolve_and_solve(&spec, &m, &r);
    double solve_wall = now_s() - t0;

    size_t n = gd_analysis_window_rows(&m, &r);
    assert_true(n > 0);
    gd_spectrum *ws = gd_spectrum_alloc(n, &err);
    assert_non_null(ws);
    assert_int_equal(gd_spectrum_prepare(ws, n, &err), GD_OK);

    /* Timing: the 11 spectra (plans ready, as in a run), best of 5. */
    double *amp = malloc(gd_spectrum_bins(n) * sizeof *amp);
    double best = INFINITY;
    for (int rep = 0; rep < 5; rep++) {
        double a = now_s();
        for (int s = 0; s < GD_SIGNAL_COUNT; s++)
            assert_int_equal(gd_spectrum_amplitude(ws, r.signal[s] + r.steady_begin, n,
                                                   GD_WINDOW_HANN, amp, NULL, &err),
                             GD_OK);
        best = fmin(best, now_s() - a);
    }
    /* Planning cost, for the report: a fresh workspace. */
    double p0 = now_s();
    gd_spectrum *ws2 = gd_spectrum_alloc(n, &err);
    assert_int_equal(gd_spectrum_prepare(ws2, n, &err), GD_OK);
    double plan = now_s() - p0;
    gd_spectrum_free(ws2);
    print_message("paper case: %zu rows (%d per mesh period), window N = %zu; solve %.4f s "
                  "(solver's own %.4f s); 11 spectra %.6f s; plan + windows %.6f s\n",
                  r.rows, m.rows_per_mesh_period, n, solve_wall, r.solve_seconds, best, plan);
    assert_true(best < r.solve_seconds);
    free(amp);

    gd_analysis an;
    assert_int_equal(gd_analysis_compute(&m, &r, GD_WINDOW_RECT, ws, &an, &err), GD_OK);
    const gd_harmonics *h = &an.harmonics;
    gd_assert_rel(h->mesh_frequency_Hz, 140.0, 1e-12);
    gd_assert_rel(h->amplitude[GD_SIG_K][0], 1.2e8, 1e-9);
    gd_assert_abs(h->phase_rad[GD_SIG_K][0], 0.0, 1e-9);
    for (int o = 1; o < GD_HARMONIC_ORDERS; o++)
        gd_assert_abs(h->amplitude[GD_SIG_K][o], 0.0, 1e-9 * 1.2e8);

    const gd_spectrum_window *w = &h->window;
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        double var, p2p;
        stats(r.signal[s] + w->begin, w->rows, &var, &p2p);
        double sum = 0.0;
        for (int o = 0; o < GD_HARMONIC_ORDERS; o++)
            sum += 0.5 * h->amplitude[s][o] * h->amplitude[s][o];
        /* The Fourier series of the six orders over one period. */
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < 1000; i++) {
            double t = (double)i / 1000.0 * m.mesh_period_s;
            double x = 0.0;
            for (int o = 0; o < GD_HARMONIC_ORDERS; o++)
                x += h->amplitude[s][o] *
                     cos(2.0 * M_PI * (o + 1) * t / m.mesh_period_s + h->phase_rad[s][o]);
            lo = fmin(lo, x);
            hi = fmax(hi, x);
        }
        print_message("%-12s p2p %.6g  sum A^2/2 / var = %.6f  Fourier p2p / p2p = %.6f  "
                      "A1 %.4g A2 %.4g A3 %.4g\n",
                      gd_signal_name((gd_signal)s), p2p, var > 0 ? sum / var : 0.0,
                      p2p > 0 ? (hi - lo) / p2p : 0.0, h->amplitude[s][0], h->amplitude[s][1],
                      h->amplitude[s][2]);
        if (var > 0.0) {
            gd_assert_rel(sum, var, 0.01);
            gd_assert_rel(hi - lo, p2p, 0.01);
        }
    }

    const gd_periodicity *p = &an.periodicity;
    print_message("periodicity: %s, spread %.3g, samples %zu\n", p->class_name, p->spread,
                  p->samples);
    assert_int_equal(p->cls, GD_PERIODIC);
    assert_int_equal(p->n, 1);

    /* Files. */
    char dir[] = "/tmp/gd_analysis_XXXXXX";
    assert_non_null(mkdtemp(dir));
    double w0 = now_s();
    assert_int_equal(gd_analysis_write_case(dir, &m, &r, GD_WINDOW_RECT, ws, &err), GD_OK);
    print_message("spectrum.csv + modes.json written in %.4f s\n", now_s() - w0);
    char path[512];
    snprintf(path, sizeof path, "%s/spectrum.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "frequency_Hz,order,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,"
                              "theta_g_rad,delta_m,k_N_per_m,F_n_N,F_y_N,F_z_N\n");
    size_t rows = 0;
    bool checked = false;
    while (fgets(line, sizeof line, f) != NULL) {
        assert_null(strstr(line, "nan"));
        assert_null(strstr(line, "inf"));
        double v[13];
        char *c = line;
        for (int i = 0; i < 13; i++) {
            v[i] = strtod(c, &c);
            c++;
        }
        if (rows == w->periods) { /* order 1: the table's value, bit for bit */
            assert_true(v[1] == 1.0);
            assert_true(v[2 + GD_SIG_K] == h->amplitude[GD_SIG_K][0]);
            assert_true(v[2 + GD_SIG_F_N] == h->amplitude[GD_SIG_F_N][0]);
            gd_assert_rel(v[0], 140.0, 1e-12);
            checked = true;
        }
        rows++;
    }
    fclose(f);
    assert_true(checked);
    assert_int_equal(rows, gd_spectrum_bins(n));

    /* The pipeline's way: the spectra kept from the analysis and written
     * without a second transform give the same harmonics and the same
     * file, byte for byte. */
    gd_analysis_plan aplan;
    assert_int_equal(gd_analysis_plan_make(&m, r.rows, r.steady_begin, r.dt_row_s, &aplan, &err),
                     GD_OK);
    aplan.spectrum.t_begin_s = r.t_s[aplan.spectrum.begin];
    gd_analysis_rows ar = {0, r.t_s, {NULL}};
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        ar.signal[s] = r.signal[s];
    const size_t bins = gd_spectrum_bins(aplan.spectrum.rows);
    double *all = malloc(GD_ANALYSIS_SPECTRUM_COLUMNS * bins * sizeof *all);
    assert_non_null(all);
    gd_analysis kept;
    assert_int_equal(gd_analysis_compute_rows_keep(&m, &aplan, &ar, GD_WINDOW_RECT, ws, all, &kept,
                                                   &err),
                     GD_OK);
    assert_memory_equal(&kept.harmonics, &an.harmonics, sizeof kept.harmonics);
    char kept_path[512];
    snprintf(kept_path, sizeof kept_path, "%s/spectrum_kept.csv", dir);
    assert_int_equal(gd_analysis_write_spectrum_amps(kept_path, &aplan, all, NULL, NULL, &err),
                     GD_OK);
    gd_test_assert_same_file(path, kept_path);
    /* A bin that is not finite (a transform that overflowed) is printed as
     * %.17g prints it, its line's other numbers as before. */
    all[(size_t)GD_SIG_K * bins + 1] = INFINITY;
    assert_int_equal(gd_analysis_write_spectrum_amps(kept_path, &aplan, all, NULL, NULL, &err),
                     GD_OK);
    char *a = gd_test_read_file(path, NULL), *b = gd_test_read_file(kept_path, NULL);
    assert_non_null(a);
    assert_non_null(b);
    const char *l1a = strchr(strchr(a, '\n') + 1, '\n') + 1;  /* bin 1 */
    const char *l1b = strchr(strchr(b, '\n') + 1, '\n') + 1;
    char want[1024], got[1024];
    snprintf(want, sizeof want, "%.*s", (int)(strchr(l1a, '\n') - l1a), l1a);
    snprintf(got, sizeof got, "%.*s", (int)(strchr(l1b, '\n') - l1b), l1b);
    char *cell = want;
    for (int c = 0; c < 2 + GD_SIG_K; c++)
        cell = strchr(cell, ',') + 1;
    char expect[1024];
    snprintf(expect, sizeof expect, "%.*sinf%s", (int)(cell - want), want, strchr(cell, ','));
    assert_string_equal(got, expect);
    free(a);
    free(b);
    free(all);
    unlink(kept_path);
    unlink(path);

    snprintf(path, sizeof path, "%s/modes.json", dir);
    f = fopen(path, "r");
    assert_non_null(f);
    static char text[1 << 16];
    size_t len = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[len] = '\0';
    unlink(path);
    cJSON *o = cJSON_Parse(text);
    assert_non_null(o);
    assert_string_equal(cJSON_GetObjectItem(o, "case")->valuestring, "beta18_T100");
    cJSON *modes = cJSON_GetObjectItem(o, "modes");
    assert_int_equal(cJSON_GetArraySize(modes), 6);
    for (int i = 0; i < 6; i++) {
        cJSON *md = cJSON_GetArrayItem(modes, i);
        print_message("mode %d: %10.3f Hz  %-24s mesh strain %.3f\n", i,
                      cJSON_GetObjectItem(md, "frequency_Hz")->valuedouble,
                      cJSON_GetObjectItem(md, "label")->valuestring,
                      cJSON_GetObjectItem(cJSON_GetObjectItem(md, "strain"), "mesh")->valuedouble);
        gd_assert_rel(cJSON_GetObjectItem(md, "frequency_Hz")->valuedouble,
                      m.natural_frequencies_Hz[i], 1e-9);
        assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(md, "shape")), 6);
    }
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "resonances")), 20);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "parametric")), 5);
    assert_non_null(cJSON_GetObjectItem(cJSON_GetObjectItem(o, "campbell"), "orders"));
    cJSON_Delete(o);

    /* Summary additions, and refusal to overwrite. */
    cJSON *sum = cJSON_CreateObject();
    cJSON_AddStringToObject(sum, "case", "beta18_T100");
    assert_int_equal(gd_analysis_summary_extend(sum, &an, &err), GD_OK);
    cJSON *per = cJSON_GetObjectItem(sum, "periodicity");
    assert_string_equal(cJSON_GetObjectItem(per, "class")->valuestring, "period-1");
    assert_int_equal(cJSON_GetObjectItem(per, "n")->valueint, 1);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(per, "settled")));
    cJSON *hk = cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(sum, "harmonics"),
                                                        "signals"), "k_N_per_m");
    gd_assert_rel(cJSON_GetArrayItem(cJSON_GetObjectItem(hk, "amplitude"), 0)->valuedouble,
                  1.2e8, 1e-9);
    assert_int_equal(gd_analysis_summary_extend(sum, &an, &err), GD_ERR_INPUT);
    cJSON_Delete(sum);

    /* Through the contract writer's hook: the contract's keys stay, ours join. */
    gd_error_init(&err);
    gd_summary smry;
    gd_summary_compute(&m, &r, &smry);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    assert_int_equal(gd_output_write_summary(path, &m, &smry, gd_analysis_summary_extend, &an,
                                             &err), GD_OK);
    f = fopen(path, "r");
    assert_non_null(f);
    len = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[len] = '\0';
    unlink(path);
    o = cJSON_Parse(text);
    assert_non_null(o);
    assert_non_null(cJSON_GetObjectItem(o, "steady"));
    assert_non_null(cJSON_GetObjectItem(o, "dynamic_factor"));
    assert_non_null(cJSON_GetObjectItem(o, "harmonics"));
    assert_string_equal(
        cJSON_GetObjectItem(cJSON_GetObjectItem(o, "periodicity"), "class")->valuestring,
        "period-1");
    cJSON_Delete(o);
    rmdir(dir);

    gd_spectrum_free(ws);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

static void test_free_decay_peaks_at_modes(void **state)
{
    (void)state;
    gd_case_spec spec;
    gd_model m;
    gd_response r;
    gd_error err = {0};
    paper_spec(&spec);
    snprintf(spec.id, sizeof spec.id, "free_decay");
    spec.backlash_m = 0.0;                 /* closed: the linear system */
    spec.stiffness.amplitude_N_per_m = 0.0; /* constant stiffness */
    spec.mesh_damping_ratio = 0.0;          /* free vibration persists */
    spec.support_damping_ratio = 0.0;
    spec.t_steady_s = 0.0;
    assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
    /* Displace every DOF from the static equilibrium so that every elastic
     * mode is excited (the torque load alone leaves the modes orthogonal to
     * the mesh direction at rest). */
    const double kick[GD_DOF] = {2e-6, 1e-6, 3e-5, -1e-6, 2e-6, -1e-5};
    for (int i = 0; i < GD_DOF; i++)
        m.initial_state[i] += kick[i];
    assert_int_equal(gd_solve(&m, &r, &err), GD_OK);
    gd_modes modes;
    assert_int_equal(gd_modes_compute(&m, &modes, &err), GD_OK);

    size_t n = gd_analysis_window_rows(&m, &r);
    gd_spectrum_window w;
    assert_int_equal(gd_spectrum_steady_window(&r, m.mesh_period_s, m.rows_per_mesh_period,
                                               &w, &err), GD_OK);
    double df = 1.0 / ((double)n * r.dt_row_s);
    size_t bins = gd_spectrum_bins(n);
    gd_spectrum *ws = gd_spectrum_alloc(n, &err);
    double *amp = malloc(GD_SIGNAL_COUNT * bins * sizeof *amp);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        assert_int_equal(gd_spectrum_amplitude(ws, r.signal[s] + w.begin, n, GD_WINDOW_HANN,
                                               amp + (size_t)s * bins, NULL, &err),
                         GD_OK);
    const gd_signal sig[] = {GD_SIG_Y_P, GD_SIG_Z_P, GD_SIG_Y_G, GD_SIG_Z_G, GD_SIG_DELTA};
    for (int i = 0; i < GD_DOF; i++) {
        double f = modes.frequency_Hz[i];
        if (!(modes.omega2[i] > 1e-9 * modes.omega2[GD_DOF - 1]))
            continue; /* the rigid-body mode */
        double kf = f / df;
        size_t k0 = (size_t)floor(kf);
        /* The signal that shows this mode most, relative to its own
         * spectrum's median level. */
        double best_ratio = 0.0;
        size_t best_k = 0;
        for (size_t q = 0; q < sizeof sig / sizeof sig[0]; q++) {
            const double *a = amp + (size_t)sig[q] * bins;
            size_t kp;
            double d, A;
            gd_spectrum_peak(a, bins, GD_WINDOW_HANN, k0 - 3, k0 + 4, &kp, &d, &A);
            /* median-ish floor: the mean amplitude over the whole spectrum */
            double floor_level = 0.0;
            for (size_t b = 1; b < bins; b++)
                floor_level += a[b];
            floor_level /= (double)(bins - 1);
            double ratio = a[kp] / floor_level;
            if (ratio > best_ratio) {
                best_ratio = ratio;
                best_k = kp;
            }
        }
        print_message("mode %d: %.3f Hz, peak at bin %zu (%.3f Hz), %.3g x the mean level\n",
                      i, f, best_k, (double)best_k * df, best_ratio);
        assert_true(fabs((double)best_k - kf) <= 1.0);
        assert_true(best_ratio > 100.0);
    }
    free(amp);
    gd_spectrum_free(ws);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

/* The start-up transient of a zero start has not died out 50 ms in: the
 * slowest-decaying mode (761.7 Hz, mostly support damping, zeta = 0.02)
 * decays at about 2 pi 761.7 * 0.02 = 96 /s, so its micrometre-scale
 * start-up swing (the static deflection F / k ~ 1785 N / 5e8 N/m) is still
 * ~ e^-4.8 * 3.6 um = 30 nm at t = 50 ms, five times the steady p2p of y_p
 * (6.2 nm): "not settled" (measured: spread 0.31 of p2p, the successive
 * changes fall by 4.7e-4 between the first and last thirds). The same case
 * analysed from 0.5 s on (a decay of e^-48) is period-1. */
static void test_zero_start_transient(void **state)
{
    (void)state;
    gd_case_spec spec;
    gd_model m;
    gd_response r;
    gd_error err = {0};
    paper_spec(&spec);
    spec.start = GD_START_ZERO;
    spec.t_end_s = 0.15;
    spec.t_steady_s = 0.05;
    resolve_and_solve(&spec, &m, &r);
    size_t n = gd_analysis_window_rows(&m, &r);
    gd_spectrum *ws = gd_spectrum_alloc(n, &err);
    gd_analysis an;
    assert_int_equal(gd_analysis_compute(&m, &r, GD_WINDOW_HANN, ws, &an, &err), GD_OK);
    char msg[512];
    print_message("zero start, steady from 0.05 s: %s (decay ratio %.3g)\n",
                  gd_periodicity_describe(&an.periodicity, msg, sizeof msg),
                  an.periodicity.decay_ratio);
    assert_int_equal(an.periodicity.cls, GD_NOT_SETTLED);
    gd_spectrum_free(ws);
    gd_response_fini(&r);
    gd_model_fini(&m);

    spec.t_end_s = 1.0;
    spec.t_steady_s = 0.5;
    resolve_and_solve(&spec, &m, &r);
    n = gd_analysis_window_rows(&m, &r);
    ws = gd_spectrum_alloc(n, &err);
    assert_int_equal(gd_analysis_compute(&m, &r, GD_WINDOW_HANN, ws, &an, &err), GD_OK);
    print_message("zero start, steady from 0.5 s: %s\n",
                  gd_periodicity_describe(&an.periodicity, msg, sizeof msg));
    assert_int_equal(an.periodicity.cls, GD_PERIODIC);
    assert_int_equal(an.periodicity.n, 1);
    gd_spectrum_free(ws);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_case),
        cmocka_unit_test(test_free_decay_peaks_at_modes),
        cmocka_unit_test(test_zero_start_transient),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
