/* gd_sensitivity.c — one-at-a-time sensitivity runs and sensitivity.json
 * (definitions and format at the top of gd_sensitivity.h). Each variation
 * is applied to a copy of the base spec through the case-file key rules
 * (gd_casefile_apply_override), resolved and solved with the hot RK4,
 * streamed (gd_solve_stream) into the running summary (gd_summary_acc: the
 * bits of gd_summary_compute), so the figures are the summary.json ones and
 * no row is held.
 *
 * Deliberately not here: choosing the variations (the case file does),
 * the report's table, any file but sensitivity.json.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_clock.h"
#include "gd_sensitivity.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_atomic_file.h"
#include "gd_json.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"

static const char *const headline_names[] = {
#define GD_HL_NAME(name, key) key,
    GD_HEADLINE_LIST(GD_HL_NAME)
#undef GD_HL_NAME
};

const char *gd_headline_name(gd_headline h)
{
    if ((unsigned)h >= (unsigned)GD_HEADLINE_COUNT)
        return "unknown";
    return headline_names[h];
}

static double level_of(const gd_summary *s, gd_signal g)
{
    return fmax(fabs(s->steady[g].min), fabs(s->steady[g].max));
}

/* Below these a base figure is round-off (header): 1e-6 of the level of
 * the signal an amplitude or p2p is taken from; 0 for the others. */
static void headline_floor(const gd_summary *s, double lim[GD_HEADLINE_COUNT])
{
    for (int h = 0; h < GD_HEADLINE_COUNT; h++)
        lim[h] = 0.0;
    lim[GD_HL_AMP_Y_P] = GD_SENSITIVITY_LEVEL_FLOOR * level_of(s, GD_SIG_Y_P);
    lim[GD_HL_AMP_Z_P] = GD_SENSITIVITY_LEVEL_FLOOR * level_of(s, GD_SIG_Z_P);
    lim[GD_HL_AMP_TH_P] = GD_SENSITIVITY_LEVEL_FLOOR * level_of(s, GD_SIG_TH_P);
    lim[GD_HL_AMP_DELTA] = GD_SENSITIVITY_LEVEL_FLOOR * level_of(s, GD_SIG_DELTA);
    lim[GD_HL_P2P_F_N] = GD_SENSITIVITY_LEVEL_FLOOR * level_of(s, GD_SIG_F_N);
}

static void headline_of(const gd_summary *s, double out[GD_HEADLINE_COUNT])
{
    out[GD_HL_AMP_Y_P] = 0.5 * s->steady[GD_SIG_Y_P].p2p;
    out[GD_HL_AMP_Z_P] = 0.5 * s->steady[GD_SIG_Z_P].p2p;
    out[GD_HL_AMP_TH_P] = 0.5 * s->steady[GD_SIG_TH_P].p2p;
    out[GD_HL_AMP_DELTA] = 0.5 * s->steady[GD_SIG_DELTA].p2p;
    out[GD_HL_P2P_F_N] = s->steady[GD_SIG_F_N].p2p;
    out[GD_HL_MEAN_F_Z] = s->steady[GD_SIG_F_Z].mean;
    out[GD_HL_DYNAMIC_FACTOR] = s->dynamic_factor;
    out[GD_HL_LOSS_FRACTION] = s->loss_fraction;
}

void gd_sensitivity_headline(const gd_model *m, const gd_response *r,
                             double out[GD_HEADLINE_COUNT])
{
    gd_summary s;
    gd_summary_compute(m, r, &s);
    headline_of(&s, out);
}

/* gd_solve_stream's sink: the steady rows into the running summary. */
typedef struct {
    size_t steady_begin;
    gd_summary_acc acc;
} summary_sink;

static gd_status sink_row(const gd_row *row, void *ctx, gd_error *err)
{
    (void)err;
    summary_sink *k = ctx;
    if (row->index >= k->steady_begin)
        gd_summary_acc_add_te(&k->acc, row->signal, row->te_m);
    return GD_OK;
}

/* A solve of solve_figures in its phases: resolved with its sink set up
 * (begin), solved (by gd_solve_stream, or in the batched lanes with other
 * variations), its figures taken (end). */
typedef struct {
    gd_model m;
    bool resolved;
    summary_sink k;
} figures_job;

static gd_status figures_begin(const gd_case_spec *spec, figures_job *j, gd_error *err)
{
    j->resolved = false;
    gd_status st = gd_model_resolve(spec, &j->m, err);
    if (st != GD_OK)
        return st;
    j->resolved = true;
    gd_solve_layout layout;
    st = gd_solve_layout_of(&j->m, &layout, err);
    j->k.steady_begin = layout.steady_begin;
    gd_summary_acc_init(&j->k.acc, &j->m);
    return st;
}

static gd_status figures_end(figures_job *j, gd_status st, const gd_solve_stats *stats,
                             double figures[GD_HEADLINE_COUNT], double lim[GD_HEADLINE_COUNT])
{
    if (st == GD_OK) {
        gd_summary s;
        gd_summary_acc_set_contact(&j->k.acc, &stats->contact);
        gd_summary_acc_finish(&j->k.acc, &j->m, &s);
        headline_of(&s, figures);
        if (lim != NULL)
            headline_floor(&s, lim);
    }
    if (j->resolved)
        gd_model_fini(&j->m);
    j->resolved = false;
    return st;
}

/* Resolves and solves spec into figures[] (and lim[], the round-off floors,
 * unless NULL). Streamed: the summary accumulator gives the bits of
 * gd_summary_compute without holding a row. */
static gd_status solve_figures(const gd_case_spec *spec, double figures[GD_HEADLINE_COUNT],
                               double lim[GD_HEADLINE_COUNT], gd_error *err)
{
    figures_job j;
    gd_status st = figures_begin(spec, &j, err);
    gd_solve_stats stats = {0};
    if (st == GD_OK)
        st = gd_solve_stream(&j.m, NULL, sink_row, &j.k, &stats, err);
    return figures_end(&j, st, &stats, figures, lim);
}

/* Row of variation v: the base values and the overrides into *spec;
 * GD_OK when it is to be solved. */
static gd_status row_begin(const gd_case_spec *base, const gd_sensitivity_variation *v,
                           gd_sensitivity_row *row, gd_case_spec *spec, gd_error *e)
{
    memset(row, 0, sizeof *row);
    row->variation = *v;
    *spec = *base;
    gd_status st = GD_OK;
    for (size_t k = 0; k < v->n_keys; k++) {
        /* The base's value first, for the register; a key that does not
         * format is reported by the override below. */
        (void)gd_casefile_format_value(base, v->key[k], row->base_value[k],
                                       sizeof row->base_value[k], NULL);
        if (st == GD_OK)
            st = gd_casefile_apply_override(spec, v->key[k], v->value[k], e);
    }
    return st;
}

/* The row's figures (solved with status st, e its message, in `seconds`)
 * against the base's. */
static void row_end(const double base_fig[GD_HEADLINE_COUNT],
                    const double base_floor[GD_HEADLINE_COUNT], gd_status st,
                    const gd_error *e, gd_sensitivity_row *row, double seconds)
{
    row->status = st;
    row->max_abs_rel_change = NAN;
    if (st != GD_OK) {
        snprintf(row->message, sizeof row->message, "%s", e->message);
        for (int h = 0; h < GD_HEADLINE_COUNT; h++)
            row->figures[h] = row->change[h] = row->rel_change[h] = NAN;
    } else {
        for (int h = 0; h < GD_HEADLINE_COUNT; h++) {
            row->change[h] = row->figures[h] - base_fig[h];
            row->rel_change[h] = fabs(base_fig[h]) > base_floor[h] && base_fig[h] != 0.0
                                     ? row->change[h] / fabs(base_fig[h])
                                     : NAN;
            const double a = fabs(row->rel_change[h]);
            if (isfinite(a))
                row->max_abs_rel_change =
                    isnan(row->max_abs_rel_change) ? a : fmax(row->max_abs_rel_change, a);
        }
    }
    row->seconds = seconds;
}

/* Variations per batch: each holds its resolved model until the batch
 * ends. */
#define BATCH_MAX 8

/* Rows first .. first + count - 1 (count <= BATCH_MAX): those the batched
 * RK4 takes solved together in `lanes` lanes, the others (and a variation
 * alone on the lanes) by solve_figures; the rows are the same bits. */
static void run_variations(const gd_case_spec *base, const double *base_fig,
                           const double *base_floor, const gd_sensitivity_variation *v,
                           size_t count, int lanes, gd_sensitivity_row *rows)
{
    figures_job job[BATCH_MAX];
    gd_error e[BATCH_MAX];
    gd_status st[BATCH_MAX];
    gd_batch_case bc[BATCH_MAX];
    size_t who[BATCH_MAX], nb = 0;
    /* A row's time: its own when solved alone, the batch's shared out
     * among the rows solved in it. */
    double sec[BATCH_MAX];
    for (size_t i = 0; i < count; i++) {
        const double t0 = gd_clock_seconds();
        gd_error_init(&e[i]);
        job[i].resolved = false;
        gd_case_spec spec;
        st[i] = row_begin(base, &v[i], &rows[i], &spec, &e[i]);
        sec[i] = gd_clock_seconds() - t0;
        if (st[i] != GD_OK)
            continue;
        if (lanes != 1)
            st[i] = figures_begin(&spec, &job[i], &e[i]);
        if (lanes == 1 || (st[i] == GD_OK && !gd_rk4_batch_supports(&job[i].m))) {
            /* as solve_figures: resolved again, solved alone */
            (void)figures_end(&job[i], GD_ERR_INPUT, NULL, NULL, NULL);
            st[i] = solve_figures(&spec, rows[i].figures, NULL, &e[i]);
            sec[i] = gd_clock_seconds() - t0;
            continue;
        }
        sec[i] = gd_clock_seconds() - t0;
        if (st[i] != GD_OK) {
            (void)figures_end(&job[i], st[i], NULL, NULL, NULL);
            continue;
        }
        bc[nb] = (gd_batch_case){.model = &job[i].m, .sink = sink_row, .ctx = &job[i].k};
        who[nb++] = i;
    }
    gd_error berr;
    gd_error_init(&berr);
    const int fit = nb <= 1 ? 1 : nb <= 2 ? 2 : nb <= 4 ? 4 : 8;
    const int w = lanes == 0 ? GD_BATCH_LANES_DEFAULT : lanes;
    const double tb = gd_clock_seconds();
    const gd_status bst = nb > 0 ? gd_solve_batch(bc, nb, fit < w ? fit : w, &berr) : GD_OK;
    for (size_t b = 0; b < nb; b++) {
        const size_t i = who[b];
        const gd_status s1 = bst != GD_OK ? bst : bc[b].status;
        if (s1 != GD_OK)
            e[i] = bst != GD_OK ? berr : bc[b].err;
        st[i] = figures_end(&job[i], s1, &bc[b].stats, rows[i].figures, NULL);
    }
    const double each = nb > 0 ? (gd_clock_seconds() - tb) / (double)nb : 0.0;
    for (size_t b = 0; b < nb; b++)
        sec[who[b]] += each;
    for (size_t i = 0; i < count; i++)
        row_end(base_fig, base_floor, st[i], &e[i], &rows[i], sec[i]);
}

gd_status gd_sensitivity_run(const gd_case_spec *base, const gd_sensitivity_variation *v,
                             size_t n, gd_sensitivity_result *out, gd_error *err)
{
    return gd_sensitivity_run_lanes(base, v, n, 1, out, err);
}

/* The run, the base's figures from *solved (a summary of a solve of base)
 * or, when NULL, from a solve of base here. */
static gd_status run_from(const gd_case_spec *base, const gd_summary *solved,
                          const gd_sensitivity_variation *v, size_t n, int lanes,
                          gd_sensitivity_result *out, gd_error *err)
{
    assert(base != NULL && out != NULL && (v != NULL || n == 0));
    const double t0 = gd_clock_seconds();
    memset(out, 0, sizeof *out);
    snprintf(out->case_id, sizeof out->case_id, "%s", base->id);
    if (solved != NULL) {
        headline_of(solved, out->base);
        headline_floor(solved, out->base_floor);
    } else {
        gd_status st = solve_figures(base, out->base, out->base_floor, err);
        if (st != GD_OK)
            return st;
    }
    if (n > 0) {
        out->rows = calloc(n, sizeof *out->rows);
        if (out->rows == NULL)
            return gd_error_set(err, GD_ERR_NOMEM,
                                "sensitivity: out of memory for %zu variations", n);
    }
    out->n_rows = n;
    for (size_t i = 0; i < n; i += BATCH_MAX)
        run_variations(base, out->base, out->base_floor, v + i,
                       n - i < BATCH_MAX ? n - i : BATCH_MAX, lanes, out->rows + i);
    out->seconds = gd_clock_seconds() - t0;
    return GD_OK;
}

gd_status gd_sensitivity_run_lanes(const gd_case_spec *base, const gd_sensitivity_variation *v,
                                   size_t n, int lanes, gd_sensitivity_result *out,
                                   gd_error *err)
{
    return run_from(base, NULL, v, n, lanes, out, err);
}

gd_status gd_sensitivity_run_case(const gd_case_list *list, const char *case_id,
                                  gd_sensitivity_result *out, gd_error *err)
{
    return gd_sensitivity_run_case_lanes(list, case_id, 1, out, err);
}

gd_status gd_sensitivity_run_case_lanes(const gd_case_list *list, const char *case_id,
                                        int lanes, gd_sensitivity_result *out, gd_error *err)
{
    return gd_sensitivity_run_case_solved(list, case_id, lanes, NULL, out, err);
}

gd_status gd_sensitivity_run_case_solved(const gd_case_list *list, const char *case_id,
                                         int lanes, const gd_summary *solved,
                                         gd_sensitivity_result *out, gd_error *err)
{
    assert(list != NULL && case_id != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    const long c = gd_case_list_find(list, case_id);
    if (c < 0)
        return gd_error_set(err, GD_ERR_INPUT, "sensitivity: no case '%s' in the case file",
                            case_id);
    const gd_case_spec *spec = &list->cases[c];
    size_t n = 0;
    gd_sensitivity_variation *v = NULL;
    if (list->n_sensitivity > 0) {
        v = malloc(list->n_sensitivity * sizeof *v);
        if (v == NULL)
            return gd_error_set(err, GD_ERR_NOMEM, "sensitivity: out of memory");
        for (size_t i = 0; i < list->n_sensitivity; i++)
            if (gd_sensitivity_variation_applies(&list->sensitivity[i], spec))
                v[n++] = list->sensitivity[i];
    }
    gd_status st = run_from(spec, solved, v, n, lanes, out, err);
    free(v);
    return st;
}

void gd_sensitivity_result_fini(gd_sensitivity_result *r)
{
    if (r == NULL)
        return;
    free(r->rows);
    memset(r, 0, sizeof *r);
}

/* ---- sensitivity.json -------------------------------------------------- */

static cJSON *figures_json(const double *x)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = o != NULL;
    for (int h = 0; ok && h < GD_HEADLINE_COUNT; h++)
        ok = gd_json_add_number(o, headline_names[h], x[h]);
    return gd_json_finish(o, ok);
}

static cJSON *row_json(const gd_sensitivity_row *row)
{
    const gd_sensitivity_variation *v = &row->variation;
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add(o, "text", cJSON_CreateString(v->text));
    ok = ok && gd_json_add(o, "line", cJSON_CreateNumber(v->line));
    ok = ok && gd_json_add(o, "study", cJSON_CreateString(v->study));
    cJSON *keys = ok ? cJSON_CreateArray() : NULL;
    ok = ok && gd_json_add(o, "keys", keys);
    for (size_t k = 0; ok && k < v->n_keys; k++) {
        cJSON *e = cJSON_CreateObject();
        ok = gd_json_append(keys, e);
        ok = ok && gd_json_add(e, "key", cJSON_CreateString(v->key[k]));
        ok = ok && gd_json_add(e, "base", cJSON_CreateString(row->base_value[k]));
        ok = ok && gd_json_add(e, "value", cJSON_CreateString(v->value[k]));
    }
    ok = ok && gd_json_add(o, "figures", figures_json(row->figures));
    ok = ok && gd_json_add(o, "change", figures_json(row->change));
    ok = ok && gd_json_add(o, "rel_change", figures_json(row->rel_change));
    ok = ok && gd_json_add_number(o, "max_abs_rel_change", row->max_abs_rel_change);
    ok = ok && gd_json_add(o, "status", cJSON_CreateString(row->status == GD_OK ? "ok" : "error"));
    if (row->status != GD_OK)
        ok = ok && gd_json_add(o, "message", cJSON_CreateString(row->message));
    return gd_json_finish(o, ok);
}

cJSON *gd_sensitivity_json(const gd_sensitivity_result *results, size_t n)
{
    assert(results != NULL || n == 0);
    cJSON *o = cJSON_CreateObject();
    cJSON *cases = cJSON_CreateArray();
    bool ok = gd_json_add(o, "cases", cases);
    for (size_t i = 0; ok && i < n; i++) {
        const gd_sensitivity_result *r = &results[i];
        cJSON *c = cJSON_CreateObject();
        ok = gd_json_append(cases, c);
        ok = ok && gd_json_add(c, "id", cJSON_CreateString(r->case_id));
        ok = ok && gd_json_add(c, "base", figures_json(r->base));
        cJSON *vars = ok ? cJSON_CreateArray() : NULL;
        ok = ok && gd_json_add(c, "variations", vars);
        for (size_t j = 0; ok && j < r->n_rows; j++) {
            cJSON *v = row_json(&r->rows[j]);
            ok = gd_json_append(vars, v);
        }
    }
    cJSON *names = ok ? cJSON_CreateArray() : NULL;
    ok = ok && gd_json_add(o, "figures", names);
    for (int h = 0; ok && h < GD_HEADLINE_COUNT; h++) {
        ok = gd_json_append(names, cJSON_CreateString(headline_names[h]));
    }
    ok = ok && gd_json_add(o, "definition",
                           cJSON_CreateString("one at a time: each variation changes its keys "
                                              "on a copy of the case; change = varied - base, "
                                              "rel_change = change / |base| (null where base "
                                              "= 0, or an amplitude or p2p at most 1e-6 of "
                                              "its signal's level: round-off); amplitudes "
                                              "are half the steady p2p"));
    return gd_json_finish(o, ok);
}

gd_status gd_sensitivity_write_json(const char *dir, const gd_sensitivity_result *results,
                                    size_t n, gd_error *err)
{
    assert(dir != NULL);
    char path[GD_ATOMIC_PATH_MAX];
    int len = snprintf(path, sizeof path, "%s/sensitivity.json", dir);
    if (len < 0 || (size_t)len >= sizeof path)
        return gd_error_set(err, GD_ERR_IO, "%s/sensitivity.json: path too long", dir);
    cJSON *o = gd_sensitivity_json(results, n);
    gd_status st = gd_json_write_file(path, o, err);
    cJSON_Delete(o);
    return st;
}
