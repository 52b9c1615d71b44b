/* gd_pipeline.c — solve, summarise, analyse and write one case (see
 * gd_pipeline.h), in memory that does not grow with t_end.
 *
 * The solve hands each row to one sink (gd_solve_stream) that
 *   - writes it to response.csv (gd_output_csv: a 512 KiB buffer),
 *   - adds a steady row to the running summary (gd_summary_acc: the bits
 *     of gd_summary_compute),
 *   - keeps it when the analysis will read it: the rows from the analysis
 *     plan's keep_begin on (gd_analysis_output.h: the last
 *     analysis.spectrum_periods mesh periods of the steady window and the
 *     Poincare samples in them), known before the solve from the layout.
 * After the solve the analysis runs on the kept rows, which give the same
 * bits as the whole response would (the same rows, the same operations).
 *
 * Every file goes into a temporary case folder committed whole at the end
 * (gd_casedir.h); on any failure it is removed and OUT/<id> is untouched.
 *
 * The steps before and after the solve are separate calls (begin, the
 * row sink, finish), so that a caller can solve several cases at once in
 * the lanes of gd_solve_batch, each into its own sink; run_case_ex is the
 * three with gd_solve_stream between them. A group's case may carry a tap
 * (gd_pipeline_tap: another sink of every step's row, the study's audit),
 * for which it is solved with a row at every step and its sink takes
 * every stride-th.
 *
 * An observer (gd_study_observer, geardyn/study.h) is told each row after
 * it is formatted for response.csv (one indirect call per row; without an
 * observer none), spectrum.csv's columns once it is written, and whether
 * the folder was committed.
 */
#include "gd_pipeline.h"
#include "gd_pe_output.h"

#include <assert.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_analysis_output.h"
#include "gd_bigbuf.h"
#include "gd_casedir.h"
#include "gd_clock.h"
#include "gd_output.h"
#include "gd_rating_output.h"
#include "geardyn/solve.h"
#include "geardyn/study.h"
#include "geardyn/summary.h"

/* Grows the shared spectrum workspace to hold n samples. */
static gd_status ensure_workspace(gd_spectrum **ws, size_t n, gd_error *err)
{
    if (*ws != NULL && gd_spectrum_max_n(*ws) >= n)
        return GD_OK;
    gd_spectrum_free(*ws);
    *ws = gd_spectrum_alloc(n < 2 ? 2 : n, err);
    return *ws != NULL ? GD_OK : err->status;
}

typedef struct {
    gd_output_csv *csv;          /* NULL: no response.csv */
    void (*obs_row)(void *ctx, const gd_row *row);   /* NULL: no observer of the rows */
    void *obs_ctx;
    size_t steady_begin;
    gd_summary_acc acc;
    size_t keep_begin, keep_rows;
    double *kept;                /* column-major: t_s, then the signals; keep_rows each */
} case_sink;

static gd_status sink_row(const gd_row *row, void *ctx, gd_error *err)
{
    case_sink *k = ctx;
    if (k->csv != NULL) {
        gd_status st =
            gd_output_csv_row_te(k->csv, row->index, row->t_s, row->signal, row->te_m, err);
        if (st != GD_OK)
            return st;
        if (k->obs_row != NULL)
            k->obs_row(k->obs_ctx, row);
    }
    if (row->index >= k->steady_begin)
        gd_summary_acc_add_te(&k->acc, row->signal, row->te_m);
    if (row->index >= k->keep_begin) {
        const size_t i = row->index - k->keep_begin, n = k->keep_rows;
        assert(i < n);
        k->kept[i] = row->t_s;
        for (int c = 0; c < GD_SIGNAL_COUNT; c++)
            k->kept[(size_t)(c + 1) * n + i] = row->signal[c];
    }
    return GD_OK;
}

static gd_status path_in(char *dst, size_t cap, const char *dir, const char *name,
                         gd_error *err)
{
    if ((size_t)snprintf(dst, cap, "%s/%s", dir, name) >= cap)
        return gd_error_set(err, GD_ERR_IO, "'%s/%s': path too long", dir, name);
    return GD_OK;
}

/* A case in flight (gd_pipeline.h): its folder, its sink, the open
 * response.csv and what the steps after the solve need. */
struct gd_pipeline_case {
    const gd_model *m;
    gd_window window;
    gd_pipeline_extra_fn extra;
    void *extra_ctx;
    gd_pipeline_timing *timing;
    const gd_study_observer *obs;
    void *obs_ctx;             /* begin's: NULL, nothing is told */
    gd_casedir cd;
    gd_analysis_plan plan;
    case_sink k;
    gd_output_csv csv;
    bool response;
    double t_write;
};

/* The kept rows' bytes: the time and each signal, keep_rows each. */
static size_t kept_bytes_of(size_t keep_rows)
{
    return (size_t)(1 + GD_SIGNAL_COUNT) * sizeof(double) * keep_rows;
}

/* Ends a case that failed (or was written: st GD_OK) after its folder was
 * begun: the folder committed or removed, the timing's write share. */
static gd_status end_case(gd_pipeline_case *pc, gd_status st, gd_error *err)
{
    gd_pipeline_timing *timing = pc->timing;
    gd_bigbuf_free(pc->k.kept, kept_bytes_of(pc->k.keep_rows));
    double t0 = gd_clock_seconds();
    if (st == GD_OK)
        st = gd_casedir_commit(&pc->cd, err);
    else
        gd_casedir_abort(&pc->cd);
    timing->write_s += gd_clock_seconds() - t0;
    snprintf(timing->kept_path, sizeof timing->kept_path, "%s", pc->cd.kept_path);
    if (pc->obs_ctx != NULL && pc->obs->end != NULL)
        pc->obs->end(pc->obs_ctx, st == GD_OK);
    free(pc);
    return st;
}

gd_status gd_pipeline_case_begin(const gd_model *m, const char *out_dir, gd_window window,
                                 gd_pipeline_extra_fn extra, void *extra_ctx,
                                 gd_pipeline_timing *timing, gd_pipeline_case **out,
                                 gd_error *err)
{
    return gd_pipeline_case_begin_observed(m, out_dir, window, extra, extra_ctx, NULL, 0, timing,
                                           out, err);
}

gd_status gd_pipeline_case_begin_observed(const gd_model *m, const char *out_dir,
                                          gd_window window, gd_pipeline_extra_fn extra,
                                          void *extra_ctx, const gd_study_observer *obs,
                                          size_t index, gd_pipeline_timing *timing,
                                          gd_pipeline_case **out, gd_error *err)
{
    assert(m != NULL && out_dir != NULL && timing != NULL && out != NULL);
    *out = NULL;
    *timing = (gd_pipeline_timing){0};
    gd_pipeline_case *pc = calloc(1, sizeof *pc);
    if (pc == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory", m->spec.id);
    pc->m = m;
    pc->window = window;
    pc->extra = extra;
    pc->extra_ctx = extra_ctx;
    pc->timing = timing;
    gd_status st = gd_casedir_begin(&pc->cd, out_dir, m->spec.id, err);
    if (st != GD_OK) {
        free(pc);
        return st;
    }
    /* The temporary case folder's files, from here on. */
    const char *dir = pc->cd.tmp_path;
    char path[GD_ATOMIC_PATH_MAX];
    gd_solve_layout layout;
    /* [rating]: a pair the ISO 6336 formulas do not cover is refused
     * before it is solved. */
    st = gd_rating_output_check(m, err);
    if (st == GD_OK)
        st = gd_solve_layout_of(m, &layout, err);
    if (st == GD_OK)
        st = gd_analysis_plan_make(m, layout.rows, layout.steady_begin, layout.dt_row_s,
                                   &pc->plan, err);
    if (st != GD_OK)
        return end_case(pc, st, err);

    case_sink *k = &pc->k;
    k->steady_begin = layout.steady_begin;
    gd_summary_acc_init(&k->acc, m);
    k->keep_begin = pc->plan.keep_begin < layout.rows ? pc->plan.keep_begin : layout.rows;
    k->keep_rows = layout.rows - k->keep_begin;
    /* A library caller is not bounded by the command line's size checks:
     * the product is checked before it is allocated. */
    const size_t row_bytes = kept_bytes_of(1);
    if (k->keep_rows > SIZE_MAX / row_bytes)
        return end_case(pc, gd_error_set(err, GD_ERR_NOMEM,
                                         "analysis: %zu rows do not fit in memory",
                                         k->keep_rows), err);
    const size_t kept_bytes = kept_bytes_of(k->keep_rows);
    k->kept = gd_bigbuf_alloc(kept_bytes);
    if (k->kept == NULL)
        return end_case(pc, gd_error_set(err, GD_ERR_NOMEM,
                                         "analysis: out of memory for %zu rows", k->keep_rows),
                        err);
    timing->kept_rows = k->keep_rows;
    timing->held_bytes = kept_bytes + GD_ATOMIC_BLOCK + GD_ATOMIC_LINE_MAX; /* + the CSV buffer */

    /* solver.write_response = false: no response.csv (README, Output
     * files); the folder is new, so no earlier one survives beside it. */
    pc->response = !m->spec.omit_response;
    double t0 = gd_clock_seconds();
    st = path_in(path, sizeof path, dir, "params.json", err);
    if (st == GD_OK)
        st = gd_output_write_params(path, m, err);
    if (st == GD_OK && pc->response)
        st = path_in(path, sizeof path, dir, "response.csv", err);
    if (st == GD_OK && pc->response)
        st = gd_output_csv_open_te(&pc->csv, path, gd_model_has_excitation(m), err);
    pc->t_write += gd_clock_seconds() - t0;
    timing->write_s = pc->t_write;
    if (st != GD_OK)
        return end_case(pc, st, err);
    k->csv = pc->response ? &pc->csv : NULL;
    if (obs != NULL && obs->begin != NULL && pc->response) {
        pc->obs = obs;
        pc->obs_ctx = obs->begin(obs->user, index, m, layout.rows);
        if (pc->obs_ctx != NULL) {
            k->obs_row = obs->row;
            k->obs_ctx = pc->obs_ctx;
        }
    }
    *out = pc;
    return GD_OK;
}

gd_status gd_pipeline_case_row(const gd_row *row, void *ctx, gd_error *err)
{
    gd_pipeline_case *pc = ctx;
    return sink_row(row, &pc->k, err);
}

gd_status gd_pipeline_case_end_rows(gd_pipeline_case *pc, gd_status solved, gd_error *err)
{
    assert(pc != NULL);
    gd_status st = solved;
    const double t0 = gd_clock_seconds();
    if (pc->response) {
        st = gd_output_csv_end(&pc->csv, st, err);
        pc->response = false;   /* done: finish does not do it again */
        pc->k.csv = NULL;
    }
    pc->t_write += gd_clock_seconds() - t0;
    return st;
}

size_t gd_pipeline_case_rows_bytes(const gd_pipeline_case *pc)
{
    return kept_bytes_of(pc->k.keep_rows);
}

gd_status gd_pipeline_case_finish(gd_pipeline_case *pc, gd_status solved,
                                  const gd_solve_stats *stats, gd_spectrum **ws, gd_error *err)
{
    assert(pc != NULL && stats != NULL && ws != NULL);
    const gd_model *m = pc->m;
    gd_pipeline_timing *timing = pc->timing;
    case_sink *k = &pc->k;
    const char *dir = pc->cd.tmp_path;
    char path[GD_ATOMIC_PATH_MAX];
    gd_status st = solved;
    timing->solve_s = stats->solve_seconds;
    if (st == GD_OK)
        gd_summary_acc_set_contact(&k->acc, &stats->contact);   /* the time shares */
    timing->steps = stats->steps;
    if (st == GD_OK)
        timing->rows = stats->layout.rows;
    st = gd_pipeline_case_end_rows(pc, st, err);

    gd_analysis_plan plan = pc->plan;
    gd_analysis analysis;
    double t0 = gd_clock_seconds();
    gd_summary s;
    gd_summary_acc_finish(&k->acc, m, &s);
    const size_t n = k->keep_rows;
    gd_analysis_rows rows = {k->keep_begin, k->kept, {NULL}};
    for (int c = 0; c < GD_SIGNAL_COUNT; c++)
        rows.signal[c] = k->kept + (size_t)(c + 1) * n;
    /* The window's start time as the integrator gave it (the plan has
     * begin dt_row, which may differ in the last bit). */
    if (st == GD_OK)
        plan.spectrum.t_begin_s = k->kept[plan.spectrum.begin - k->keep_begin];
    if (st == GD_OK)
        st = ensure_workspace(ws, plan.spectrum.rows, err);
    /* The amplitudes the harmonics are read from are spectrum.csv's: kept
     * from the analysis, so that the writer transforms nothing again. */
    const size_t amp_bytes =
        GD_ANALYSIS_SPECTRUM_COLUMNS * gd_spectrum_bins(plan.spectrum.rows) * sizeof(double);
    double *amp_all = st == GD_OK ? gd_bigbuf_alloc(amp_bytes) : NULL;
    if (st == GD_OK && amp_all == NULL)
        st = gd_error_set(err, GD_ERR_NOMEM, "analysis: out of memory for the spectra");
    if (st == GD_OK)
        st = gd_analysis_compute_rows_keep(m, &plan, &rows, pc->window, *ws, amp_all, &analysis,
                                           err);
    double t1 = gd_clock_seconds();
    timing->analysis_s = t1 - t0;
    if (st == GD_OK)
        timing->held_bytes += gd_spectrum_max_n(*ws) * 3 * sizeof(double) + amp_bytes;

    if (st == GD_OK)
        st = path_in(path, sizeof path, dir, "summary.json", err);
    if (st == GD_OK)
        st = gd_output_write_summary(path, m, &s, gd_analysis_summary_extend, &analysis, err);
    if (st == GD_OK)   /* [rating] only: rating.json with K_v,sim = dynamic_factor */
        st = gd_rating_output_write(dir, m, s.dynamic_factor, err);
    if (st == GD_OK)
        st = path_in(path, sizeof path, dir, "spectrum.csv", err);
    if (st == GD_OK)
        st = gd_analysis_write_spectrum_amps(path, &plan, amp_all,
                                             pc->obs_ctx != NULL ? pc->obs->spectrum : NULL,
                                             pc->obs_ctx, err);
    gd_bigbuf_free(amp_all, amp_bytes);
    if (st == GD_OK)
        st = gd_analysis_write_modes_case(dir, m, err);
    if (st == GD_OK)   /* potential_energy only: mesh_stiffness.csv, transmission_error.csv */
        st = gd_pe_output_write(dir, m, err);
    if (st == GD_OK && pc->extra != NULL)
        st = pc->extra(dir, m, pc->extra_ctx, err);
    timing->write_s = pc->t_write + (gd_clock_seconds() - t1);
    timing->has_summary = st == GD_OK;
    if (st == GD_OK)
        timing->summary = s;
    return end_case(pc, st, err);
}

gd_status gd_pipeline_run_case_ex(const gd_model *m, const char *out_dir, gd_window window,
                                  gd_spectrum **ws, gd_pipeline_extra_fn extra,
                                  void *extra_ctx, gd_pipeline_timing *timing, gd_error *err)
{
    return gd_pipeline_run_case_observed(m, out_dir, window, ws, extra, extra_ctx, NULL, 0,
                                         timing, err);
}

gd_status gd_pipeline_run_case_observed(const gd_model *m, const char *out_dir,
                                        gd_window window, gd_spectrum **ws,
                                        gd_pipeline_extra_fn extra, void *extra_ctx,
                                        const gd_study_observer *obs, size_t index,
                                        gd_pipeline_timing *timing, gd_error *err)
{
    assert(m != NULL && out_dir != NULL && ws != NULL && timing != NULL);
    gd_pipeline_case *pc;
    gd_status st = gd_pipeline_case_begin_observed(m, out_dir, window, extra, extra_ctx, obs,
                                                   index, timing, &pc, err);
    if (st != GD_OK)
        return st;
    gd_solve_stats stats;
    st = gd_solve_stream(m, NULL, gd_pipeline_case_row, pc, &stats, err);
    return gd_pipeline_case_finish(pc, st, &stats, ws, err);
}

size_t gd_pipeline_window_rows(const gd_model *m)
{
    gd_solve_layout layout;
    gd_analysis_plan plan;
    if (gd_solve_layout_of(m, &layout, NULL) != GD_OK ||
        gd_analysis_plan_make(m, layout.rows, layout.steady_begin, layout.dt_row_s, &plan,
                              NULL) != GD_OK)
        return 0;
    return plan.spectrum.rows;
}

size_t gd_pipeline_group_size(size_t n, int jobs, int lanes)
{
    if (lanes == 1 || n == 0)
        return 1;
    const size_t j = jobs > 1 ? (size_t)jobs : 1;
    const size_t share = (n + j - 1) / j;
    return share < GD_PIPELINE_GROUP_MAX ? share : GD_PIPELINE_GROUP_MAX;
}

void gd_pipeline_run_group(const gd_model *const *models, size_t count, int lanes,
                           const char *out_dir, gd_window window, gd_spectrum **ws,
                           gd_pipeline_extra_fn extra, void *extra_ctx,
                           gd_pipeline_timing *const *timing, gd_status *st,
                           gd_error *const *err)
{
    gd_pipeline_run_group_observed(models, count, lanes, out_dir, window, ws, extra, extra_ctx,
                                   NULL, NULL, timing, st, err);
}

void gd_pipeline_run_group_observed(const gd_model *const *models, size_t count, int lanes,
                                    const char *out_dir, gd_window window, gd_spectrum **ws,
                                    gd_pipeline_extra_fn extra, void *extra_ctx,
                                    const gd_study_observer *obs, const size_t *index,
                                    gd_pipeline_timing *const *timing, gd_status *st,
                                    gd_error *const *err)
{
    gd_pipeline_run_group_tapped(models, count, lanes, out_dir, window, ws, extra, extra_ctx,
                                 obs, index, NULL, timing, st, err);
}

/* A tapped case's sink: every row to the tap, every stride-th to the
 * case's pipeline sink as row index / stride. */
typedef struct {
    gd_pipeline_tap *tap;
    gd_pipeline_case *pc;
    size_t stride;
} tapped_sink;

static gd_status tapped_row(const gd_row *row, void *ctx, gd_error *err)
{
    tapped_sink *t = ctx;
    gd_status st = t->tap->sink(row, t->tap->ctx, err);
    if (st != GD_OK || row->index % t->stride != 0)
        return st;
    gd_row r = *row;
    r.index = row->index / t->stride;
    return gd_pipeline_case_row(&r, t->pc, err);
}

void gd_pipeline_run_group_tapped(const gd_model *const *models, size_t count, int lanes,
                                  const char *out_dir, gd_window window, gd_spectrum **ws,
                                  gd_pipeline_extra_fn extra, void *extra_ctx,
                                  const gd_study_observer *obs, const size_t *index,
                                  gd_pipeline_tap *tap, gd_pipeline_timing *const *timing,
                                  gd_status *st, gd_error *const *err)
{
    assert(count <= GD_PIPELINE_GROUP_MAX);
    gd_pipeline_case *pc[GD_PIPELINE_GROUP_MAX];
    gd_batch_case bc[GD_PIPELINE_GROUP_MAX];
    tapped_sink ts[GD_PIPELINE_GROUP_MAX];
    size_t idx[GD_PIPELINE_GROUP_MAX], nb = 0, batched = 0;
    const int w = lanes == 0 ? GD_BATCH_LANES_DEFAULT : lanes;
    for (size_t i = 0; i < count; i++) {
        batched += gd_rk4_batch_supports(models[i]);
        if (tap != NULL)
            tap[i].fed = false;
    }
    for (size_t i = 0; i < count; i++) {
        /* Alone on the lanes, a case runs faster on the scalar path. */
        if (w <= 1 || batched < 2 || !gd_rk4_batch_supports(models[i])) {
            st[i] = gd_pipeline_run_case_observed(models[i], out_dir, window, ws, extra,
                                                  extra_ctx, obs, index ? index[i] : 0,
                                                  timing[i], err[i]);
            continue;
        }
        st[i] = gd_pipeline_case_begin_observed(models[i], out_dir, window, extra, extra_ctx, obs,
                                                index ? index[i] : 0, timing[i], &pc[nb], err[i]);
        if (st[i] != GD_OK)
            continue;
        bc[nb] = (gd_batch_case){.model = models[i], .sink = gd_pipeline_case_row,
                                 .ctx = pc[nb]};
        gd_pipeline_tap *tp = tap != NULL && tap[i].model != NULL ? &tap[i] : NULL;
        ts[nb] = (tapped_sink){tp, pc[nb], (size_t)models[i]->output_stride};
        if (tp != NULL && gd_rk4_batch_supports(tp->model))
            bc[nb] = (gd_batch_case){.model = tp->model, .sink = tapped_row, .ctx = &ts[nb]};
        else
            ts[nb].tap = NULL;
        idx[nb++] = i;
    }
    if (nb == 0)
        return;
    /* The narrowest width that holds the cases, so that no lane runs empty
     * (more cases than lanes: a lane that finishes takes the next). */
    const int fit = nb <= 1 ? 1 : nb <= 2 ? 2 : nb <= 4 ? 4 : 8;
    gd_error berr;
    gd_error_init(&berr);
    const gd_status bst = gd_solve_batch(bc, nb, fit < w ? fit : w, &berr);
    for (size_t j = 0; j < nb; j++) {
        const size_t i = idx[j];
        const gd_solve_stats zero = {0};
        const gd_status solved = bst == GD_OK ? bc[j].status : bst;
        if (ts[j].tap != NULL) {
            if (solved == GD_OK) {
                /* The case's statistics: its own row layout; the steps,
                 * calls and contact are those of its steps, the same. */
                (void)gd_solve_layout_of(models[i], &bc[j].stats.layout, NULL);
                ts[j].tap->fed = true;
            } else {
                /* Dropped, and solved again untapped (gd_pipeline_tap). */
                gd_error ignored;
                gd_error_init(&ignored);
                (void)gd_pipeline_case_finish(pc[j], solved, &zero, ws, &ignored);
                st[i] = gd_pipeline_run_case_observed(models[i], out_dir, window, ws, extra,
                                                      extra_ctx, obs, index ? index[i] : 0,
                                                      timing[i], err[i]);
                continue;
            }
        }
        if (bst != GD_OK)
            *err[i] = berr;
        else if (bc[j].status != GD_OK)
            *err[i] = bc[j].err;
        st[i] = gd_pipeline_case_finish(pc[j], solved, bst == GD_OK ? &bc[j].stats : &zero, ws,
                                        err[i]);
    }
}

gd_status gd_pipeline_run_case(const gd_model *m, const char *out_dir, gd_window window,
                               gd_spectrum **ws, gd_pipeline_timing *timing, gd_error *err)
{
    return gd_pipeline_run_case_ex(m, out_dir, window, ws, NULL, NULL, timing, err);
}
