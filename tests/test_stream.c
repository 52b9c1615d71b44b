/* test_stream.c — the streamed solve and the pipeline's bounded memory:
 * gd_solve_stream hands over the very rows gd_solve stores (both paths and
 * the adaptive method); the running summary (gd_summary_acc) equals
 * gd_summary_compute bit for bit in every field; the rows the pipeline
 * keeps for the analysis are the same number at t_end = 2 s and 20 s; the
 * trailing spectrum window gives the paper case's spectrum.csv byte for
 * byte as the whole steady window did, and on a longer case the pipeline's
 * files equal the in-memory analysis of the same trailing window.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../tests/paper_case.h"
#include "gd_analysis_output.h"
#include "gd_pipeline.h"
#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"

static bool same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* The paper case at 18 deg, t_end and t_steady given, resolved. */
static void resolve(gd_model *m, double t_end, double t_steady, int stride, gd_method method)
{
    gd_case_spec spec;
    paper_case(&spec, 18.0);
    spec.t_end_s = t_end;
    spec.t_steady_s = t_steady;
    spec.output_stride = stride;
    spec.method = method;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_model_resolve(&spec, m, &err), GD_OK);
}

typedef struct {
    const gd_response *ref;
    size_t rows_seen, mismatches;
    gd_summary_acc acc;
    size_t steady_begin;
} compare_ctx;

static gd_status compare_row(const gd_row *row, void *vctx, gd_error *err)
{
    (void)err;
    compare_ctx *c = vctx;
    const gd_response *r = c->ref;
    const size_t i = row->index;
    if (i != c->rows_seen || i >= r->rows)
        return GD_ERR_INPUT;
    c->rows_seen++;
    c->mismatches += !same_bits(row->t_s, r->t_s[i]);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        c->mismatches += !same_bits(row->signal[s], r->signal[s][i]);
    if (r->velocity[0] != NULL)
        for (int v = 0; v < GD_RESPONSE_VELOCITIES; v++)
            c->mismatches += !same_bits(row->velocity[v], r->velocity[v][i]);
    if (i >= c->steady_begin)
        gd_summary_acc_add_te(&c->acc, row->signal, row->te_m);
    return GD_OK;
}

static void assert_same_summary(const gd_summary *a, const gd_summary *b)
{
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        assert_true(same_bits(a->steady[s].mean, b->steady[s].mean));
        assert_true(same_bits(a->steady[s].rms, b->steady[s].rms));
        assert_true(same_bits(a->steady[s].p2p, b->steady[s].p2p));
        assert_true(same_bits(a->steady[s].min, b->steady[s].min));
        assert_true(same_bits(a->steady[s].max, b->steady[s].max));
    }
    assert_true(same_bits(a->mesh_frequency_Hz, b->mesh_frequency_Hz));
    assert_true(same_bits(a->loss_fraction, b->loss_fraction));
    assert_true(same_bits(a->backside_fraction, b->backside_fraction));
    assert_true(same_bits(a->dynamic_factor, b->dynamic_factor));
    assert_int_equal(a->steady_rows, b->steady_rows);
    assert_true(a->has_te == b->has_te && a->contact_from_steps == b->contact_from_steps);
    assert_true(same_bits(a->te.mean, b->te.mean) && same_bits(a->te.rms, b->te.rms));
    assert_true(same_bits(a->te.min, b->te.min) && same_bits(a->te.max, b->te.max));
    assert_true(same_bits(a->drive_impacts_per_mesh_period, b->drive_impacts_per_mesh_period));
    assert_true(same_bits(a->back_impacts_per_mesh_period, b->back_impacts_per_mesh_period));
    assert_int_equal(a->impacts, b->impacts);
}

/* Streams m and compares every row and the summary with gd_solve_ex's. */
static void check_stream(const gd_model *m, bool generic)
{
    gd_error err;
    gd_error_init(&err);
    gd_solve_options opt;
    gd_solve_options_default(&opt);
    opt.generic = generic;
    opt.store_velocity = true;
    gd_response r;
    assert_int_equal(gd_solve_ex(m, &opt, &r, &err), GD_OK);

    gd_solve_layout layout;
    assert_int_equal(gd_solve_layout_of(m, &layout, &err), GD_OK);
    assert_int_equal(layout.rows, r.rows);
    assert_int_equal(layout.steady_begin, r.steady_begin);
    assert_true(same_bits(layout.dt_row_s, r.dt_row_s));

    compare_ctx c = {.ref = &r, .steady_begin = layout.steady_begin};
    gd_summary_acc_init(&c.acc, m);
    gd_solve_stats stats;
    assert_int_equal(gd_solve_stream(m, &opt, compare_row, &c, &stats, &err), GD_OK);
    assert_int_equal(c.rows_seen, r.rows);
    assert_int_equal(c.mismatches, 0);
    assert_int_equal(stats.steps, r.steps);
    assert_int_equal(stats.rhs_calls, r.rhs_calls);

    gd_summary mem, streamed;
    gd_summary_compute(m, &r, &mem);
    gd_summary_acc_set_contact(&c.acc, &stats.contact);
    gd_summary_acc_finish(&c.acc, m, &streamed);
    assert_true(streamed.contact_from_steps);
    assert_true(mem.steady_rows > 400);
    assert_int_equal(streamed.steady_rows, r.rows - r.steady_begin);
    assert_same_summary(&mem, &streamed);
    gd_response_fini(&r);
}

static void stream_equals_memory_rk4(void **state)
{
    (void)state;
    gd_model m;
    resolve(&m, 0.2, 0.1, 0, GD_METHOD_RK4);
    check_stream(&m, false);
    check_stream(&m, true);
    gd_model_fini(&m);
}

/* With a two-order TE and a fluctuating torque, light enough load that the
 * teeth part: the rows' te_m, the time shares and the impacts alike. */
static void stream_equals_memory_excited(void **state)
{
    (void)state;
    gd_case_spec spec;
    paper_case(&spec, 10.0);
    spec.pinion_speed_rpm = 4500.0;
    spec.t_end_s = 0.06;
    spec.t_steady_s = 0.03;
    spec.te_source = GD_TE_HARMONIC;
    spec.te_orders = 2;
    spec.te_amplitude_m[0] = 10e-6;
    spec.te_amplitude_m[1] = 3e-6;
    spec.torque_fluctuation_N_m = 20.0;
    spec.torque_order = 2.0;
    gd_model m;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
    check_stream(&m, false);
    check_stream(&m, true);
    gd_model_fini(&m);
}

static void stream_equals_memory_adaptive(void **state)
{
    (void)state;
    gd_model m;
    resolve(&m, 0.05, 0.025, 0, GD_METHOD_ADAPTIVE);
    check_stream(&m, false);
    gd_model_fini(&m);
}

/* The accumulator on hand-made rows whose magnitudes grow from 2^-150 to
 * 2^670 (squares beyond DBL_MAX unless the running scale follows them:
 * the exponent of the sum of squares rescales three times) with zeros
 * first: the same bits as gd_summary_compute on the same rows. */
static void accumulator_rescales_exactly(void **state)
{
    (void)state;
    gd_model m;
    resolve(&m, 0.05, 0.025, 0, GD_METHOD_RK4);
    enum { N = 4000 };
    gd_response r;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_response_init(&r, N, &err), GD_OK);
    r.dt_row_s = 1e-4;
    gd_summary_acc acc;
    gd_summary_acc_init(&acc, &m);
    double row[GD_SIGNAL_COUNT];
    for (size_t i = 0; i < N; i++) {
        r.t_s[i] = (double)i * 1e-4;
        for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
            double x = i < 10 ? 0.0 : sin(0.37 * (double)i + s) + 0.1 * s;
            x = ldexp(x, (int)(i / 1000) * 250 - 150 + 7 * s);
            r.signal[s][i] = row[s] = x;
        }
        gd_summary_acc_add(&acc, row);
    }
    r.steady_begin = 0;
    gd_summary mem, streamed;
    gd_summary_compute(&m, &r, &mem);
    gd_summary_acc_finish(&acc, &m, &streamed);
    assert_same_summary(&mem, &streamed);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

static char *make_dir(void)
{
    char *dir = strdup("/tmp/gd_stream_XXXXXX");
    assert_non_null(mkdtemp(dir));
    return dir;
}

/* The rows kept for the analysis do not depend on t_end: the last 100 mesh
 * periods of 8 rows and the Poincare sample after them, 802 rows (with the
 * row before the first sample, read by the interpolation). */
static void kept_rows_independent_of_t_end(void **state)
{
    (void)state;
    char *dir = make_dir();
    size_t kept[2], held[2], rows[2];
    const double t_end[2] = {2.0, 20.0};
    gd_spectrum *ws = NULL;
    for (int k = 0; k < 2; k++) {
        gd_case_spec spec;
        paper_case(&spec, 18.0);
        spec.t_end_s = t_end[k];
        spec.output_stride = 144;   /* 1152 steps per period: 8 rows */
        spec.spectrum_periods = 100;
        gd_model m;
        gd_error err;
        gd_error_init(&err);
        assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
        assert_int_equal(m.steps_per_mesh_period, 1152);
        gd_pipeline_timing t;
        assert_int_equal(gd_pipeline_run_case(&m, dir, GD_WINDOW_RECT, &ws, &t, &err), GD_OK);
        kept[k] = t.kept_rows;
        held[k] = t.held_bytes;
        rows[k] = t.rows;
        gd_model_fini(&m);
    }
    gd_spectrum_free(ws);
    assert_int_equal(rows[0], 2 * 140 * 8 + 1);
    assert_int_equal(rows[1], 20 * 140 * 8 + 1);
    assert_int_equal(kept[0], 802);
    assert_int_equal(kept[1], 802);
    assert_int_equal(held[0], held[1]);
    /* 12 columns of 802 rows, the CSV buffer (a 512 KiB block and a line),
     * the 800-sample workspace's three arrays, and the 401 bins of the
     * frequency, the order and the 11 signals' amplitudes. */
    assert_int_equal(held[0], 12 * 802 * 8 + (512u << 10) + 4096 + 800 * 3 * 8 + 13 * 401 * 8);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* spectrum.csv of the streamed pipeline against the in-memory writer. */
static void check_spectrum(double t_end, int pipeline_periods, int memory_periods,
                           size_t expect_periods)
{
    char *dir = make_dir();
    gd_case_spec spec;
    paper_case(&spec, 18.0);
    spec.t_end_s = t_end;
    spec.spectrum_periods = pipeline_periods;
    gd_model m;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
    gd_spectrum *ws = NULL;
    gd_pipeline_timing t;
    assert_int_equal(gd_pipeline_run_case(&m, dir, GD_WINDOW_RECT, &ws, &t, &err), GD_OK);

    gd_response r;
    assert_int_equal(gd_solve(&m, &r, &err), GD_OK);
    m.spec.spectrum_periods = memory_periods;
    gd_analysis an;
    assert_int_equal(gd_analysis_compute(&m, &r, GD_WINDOW_RECT, ws, &an, &err), GD_OK);
    assert_int_equal(an.harmonics.window.periods, expect_periods);
    char mem_path[256], pipe_path[256];
    snprintf(mem_path, sizeof mem_path, "%s/memory_spectrum.csv", dir);
    snprintf(pipe_path, sizeof pipe_path, "%s/paper/spectrum.csv", dir);
    assert_int_equal(gd_analysis_write_spectrum(mem_path, &m, &r, GD_WINDOW_RECT, ws, &err),
                     GD_OK);
    gd_test_assert_same_file(mem_path, pipe_path);

    /* The harmonics and the periodicity as summary.json has them. */
    cJSON *h = gd_analysis_harmonics_json(&an.harmonics);
    cJSON *p = gd_analysis_periodicity_json(&an.periodicity);
    char *hs = cJSON_PrintUnformatted(h), *ps = cJSON_PrintUnformatted(p);
    snprintf(pipe_path, sizeof pipe_path, "%s/paper/summary.json", dir);
    char *file = gd_test_read_file(pipe_path, NULL);
    cJSON *root = cJSON_Parse(file);
    assert_non_null(root);
    char *fh = cJSON_PrintUnformatted(cJSON_GetObjectItemCaseSensitive(root, "harmonics"));
    char *fp = cJSON_PrintUnformatted(cJSON_GetObjectItemCaseSensitive(root, "periodicity"));
    /* Both printed by cJSON from numbers that read back exactly. */
    assert_string_equal(fh, hs);
    assert_string_equal(fp, ps);
    cJSON_free(fh);
    cJSON_free(fp);
    cJSON_free(hs);
    cJSON_free(ps);
    cJSON_Delete(root);
    cJSON_Delete(h);
    cJSON_Delete(p);
    free(file);

    gd_response_fini(&r);
    gd_spectrum_free(ws);
    gd_model_fini(&m);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* The paper's steady window holds 70 periods: the default of 100 leaves it
 * whole, so spectrum.csv is the whole window's, byte for byte. */
static void paper_spectrum_unchanged(void **state)
{
    (void)state;
    check_spectrum(1.0, 100, 0, 70);
}

/* 3 s: 175 periods in the steady window, the last 40 analysed; the
 * in-memory analysis of the same trailing window gives the same bytes. */
static void trailing_window_matches_memory(void **state)
{
    (void)state;
    check_spectrum(3.0, 40, 40, 40);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stream_equals_memory_rk4),
        cmocka_unit_test(stream_equals_memory_excited),
        cmocka_unit_test(stream_equals_memory_adaptive),
        cmocka_unit_test(accumulator_rescales_exactly),
        cmocka_unit_test(kept_rows_independent_of_t_end),
        cmocka_unit_test(paper_spectrum_unchanged),
        cmocka_unit_test(trailing_window_matches_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
