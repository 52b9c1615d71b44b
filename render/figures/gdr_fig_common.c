/* gdr_fig_common.c — what every figure family (gdr_fig_*.c) uses: a
 * figure begun at the report's size, its four files written and recorded
 * in the list, the signals' symbols and units, case labels, SI formatting
 * and the results' lookups. It calls no family, and gdr_figures.c (which
 * calls the families) calls it, so the figure files depend one way.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */

#include <assert.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_clock.h"
#include "gd_parallel.h"
#include "gdr_fig_impl.h"

static const double pi = 3.14159265358979323846;

gdr_figure *gdr_fig_begin(gdr_fig_ctx *ctx, int rows, int cols, int height_px,
                          const char *title, const char *case_id, gd_error *err)
{
    ctx->t_mark = gd_clock_seconds();
    gdr_figure *f = gdr_figure_alloc(rows, cols, GDR_FIG_W, height_px, GDR_FIG_DPI, err);
    if (f == NULL)
        return NULL;
    gdr_figure_set_title(f, title, err);
    gdr_figure_set_provenance(f, case_id[0] ? case_id : "all", ctx->input_hash, err);
    if (err != NULL && err->status != GD_OK) {
        gdr_figure_free(f);
        return NULL;
    }
    return f;
}

static gd_status append_info(gdr_fig_ctx *ctx, const gdr_figure_info *info, gd_error *err)
{
    gdr_figure_list *l = ctx->list;
    if (l->count == ctx->cap) {
        size_t cap = ctx->cap ? 2 * ctx->cap : 32;
        gdr_figure_info *p = realloc(l->items, cap * sizeof *p);
        if (p == NULL)
            return gd_error_set(err, GD_ERR_NOMEM, "figure list: out of memory for %zu", cap);
        l->items = p;
        ctx->cap = cap;
    }
    l->items[l->count++] = *info;
    return GD_OK;
}

/* This thread's CPU seconds: the files of one figure are written on one
 * thread, so the difference is that figure's cost whatever else runs. */
static double thread_cpu_seconds(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The four files of fig as figdir/<name>.*, each one's CPU seconds in
 * cpu_s[4]; touches nothing shared, so that gdr_fig_flush can call it
 * from several threads. */
static gd_status write_files(const char *figdir, gdr_figure *fig, const char *name,
                             double cpu_s[4], gd_error *err)
{
    gd_status st = GD_OK;
    char path[GD_PATH_MAX + GDR_FIGURE_NAME_MAX + 16];
    static const char *const ext[4] = {"png", "svg", "pdf", "csv"};
    for (int i = 0; i < 4 && st == GD_OK; ++i) {
        double c0 = thread_cpu_seconds();
        snprintf(path, sizeof path, "%s/%s.%s", figdir, name, ext[i]);
        switch (i) {
        case 0: st = gdr_figure_write_png(fig, path, err); break;
        case 1: st = gdr_figure_write_svg(fig, path, err); break;
        case 2: st = gdr_figure_write_pdf(fig, path, err); break;
        default: st = gdr_figure_write_csv(fig, path, err); break;
        }
        cpu_s[i] = thread_cpu_seconds() - c0;
    }
    return st;
}

static gd_status queue_job(gdr_fig_ctx *ctx, gdr_figure *fig, const char *name, gd_error *err)
{
    if (ctx->n_jobs == ctx->jobs_cap) {
        size_t cap = ctx->jobs_cap ? 2 * ctx->jobs_cap : 32;
        gdr_fig_job *p = realloc(ctx->jobs, cap * sizeof *p);
        if (p == NULL) {
            gdr_figure_free(fig);
            return gd_error_set(err, GD_ERR_NOMEM, "figure queue: out of memory for %zu", cap);
        }
        ctx->jobs = p;
        ctx->jobs_cap = cap;
    }
    gdr_fig_job *j = &ctx->jobs[ctx->n_jobs++];
    j->fig = fig;
    j->info = ctx->list->count; /* appended next, by gdr_fig_emit */
    snprintf(j->name, sizeof j->name, "%s", name);
    gd_error_init(&j->err);
    return GD_OK;
}

gd_status gdr_fig_emit(gdr_fig_ctx *ctx, gdr_figure *fig, const char *name,
                       const char *title, const char *caption, const char *case_id,
                       gdr_section section, gd_error *err)
{
    double t_write = gd_clock_seconds();
    ctx->list->draw_seconds += t_write - ctx->t_mark;
    gd_status st = err != NULL ? err->status : GD_OK; /* an add_* failure earlier */
    gdr_figure_info info;
    memset(&info, 0, sizeof info);
    if (st == GD_OK && !ctx->defer)
        st = write_files(ctx->figdir, fig, name, info.cpu_s, err);
    snprintf(info.name, sizeof info.name, "%s", name);
    snprintf(info.title, sizeof info.title, "%s", title);
    snprintf(info.caption, sizeof info.caption, "%s", caption);
    snprintf(info.case_id, sizeof info.case_id, "%s", case_id);
    info.section = section;
    gdr_figure_size(fig, &info.width_px, &info.height_px);
    if (st == GD_OK && ctx->defer)
        st = queue_job(ctx, fig, name, err); /* fig is the queue's now */
    else
        gdr_figure_free(fig);
    if (st == GD_OK)
        st = append_info(ctx, &info, err);
    ctx->list->write_seconds += gd_clock_seconds() - t_write;
    return st;
}

static void flush_work(size_t i, int worker, void *user)
{
    (void)worker;
    gdr_fig_ctx *ctx = user;
    gdr_fig_job *j = &ctx->jobs[i];
    double cpu_s[4] = {0.0, 0.0, 0.0, 0.0};
    write_files(ctx->figdir, j->fig, j->name, cpu_s, &j->err);
    /* Each job its own entry: no two threads write the same one. */
    if (j->info < ctx->list->count)
        memcpy(ctx->list->items[j->info].cpu_s, cpu_s, sizeof cpu_s);
    gdr_figure_free(j->fig);
    j->fig = NULL;
}

gd_status gdr_fig_flush(gdr_fig_ctx *ctx, gd_error *err)
{
    double t0 = gd_clock_seconds();
    gd_parallel_loop loop = {.work = flush_work, .ctx = ctx};
    int threads = ctx->opt.threads < 1 ? 1 : ctx->opt.threads;
    gd_status st = ctx->n_jobs > 0 ? gd_parallel_run(ctx->n_jobs, threads, &loop, err) : GD_OK;
    for (size_t i = 0; i < ctx->n_jobs; ++i) {
        if (st == GD_OK && ctx->jobs[i].err.status != GD_OK) {
            if (err != NULL)
                *err = ctx->jobs[i].err;
            st = ctx->jobs[i].err.status;
        }
        gdr_figure_free(ctx->jobs[i].fig); /* NULL once written; the loop's failure: not */
    }
    free(ctx->jobs);
    ctx->jobs = NULL;
    ctx->n_jobs = ctx->jobs_cap = 0;
    ctx->list->write_seconds += gd_clock_seconds() - t0;
    return st;
}

static const char *const symbols[GD_SIGNAL_COUNT] = {
    "<i>y</i><sub>p</sub>", "<i>z</i><sub>p</sub>", "<i>θ</i><sub>p</sub>",
    "<i>y</i><sub>g</sub>", "<i>z</i><sub>g</sub>", "<i>θ</i><sub>g</sub>",
    "<i>δ</i>", "<i>k</i>", "<i>F</i><sub>n</sub>", "<i>F</i><sub>y</sub>",
    "<i>F</i><sub>z</sub>"};
static const char *const plains[GD_SIGNAL_COUNT] = {
    "y_p", "z_p", "theta_p", "y_g", "z_g", "theta_g", "delta", "k", "F_n", "F_y", "F_z"};
static const char *const units[GD_SIGNAL_COUNT] = {
    "m", "m", "rad", "m", "m", "rad", "m", "N/m", "N", "N", "N"};

const char *gdr_fig_signal_symbol(gd_signal s)
{
    assert(s >= 0 && s < GD_SIGNAL_COUNT);
    return symbols[s];
}

const char *gdr_fig_signal_unit(gd_signal s)
{
    assert(s >= 0 && s < GD_SIGNAL_COUNT);
    return units[s];
}

const char *gdr_fig_signal_plain(gd_signal s)
{
    assert(s >= 0 && s < GD_SIGNAL_COUNT);
    return plains[s];
}

double gdr_fig_amplitude(const gdr_case_results *c, gd_signal s)
{
    return 0.5 * c->summary.steady[s].p2p;
}

size_t gdr_fig_tail_first(const gdr_case_results *c, double periods)
{
    const gd_response *r = &c->response;
    double rows = periods * c->info.mesh_period_s / r->dt_row_s;
    size_t n = (size_t)ceil(rows - 1e-9) + 1;
    size_t first = n < r->rows ? r->rows - n : 0;
    return first < r->steady_begin ? r->steady_begin : first;
}

const char *gdr_fig_study_title(const char *study)
{
    if (strcmp(study, "helix") == 0)
        return "Helix-angle study";
    if (strcmp(study, "torque") == 0)
        return "Driving-torque study";
    return study;
}

static void case_label(const gdr_case_results *c, const char *study, bool markup, char *buf,
                       size_t n)
{
    const gdr_case_info *s = &c->info;
    if (strcmp(study, "helix") == 0)
        snprintf(buf, n, markup ? "<i>β</i> = %.4g°" : "beta = %.4g deg",
                 s->helix_angle_rad * 180.0 / pi);
    else if (strcmp(study, "torque") == 0)
        snprintf(buf, n, markup ? "<i>T</i><sub>p</sub> = %.4g N·m" : "T_p = %.4g N m",
                 s->pinion_torque_N_m);
    else
        snprintf(buf, n, "%s", s->id);
}

void gdr_fig_case_label(const gdr_case_results *c, const char *study, char *buf, size_t n)
{
    case_label(c, study, true, buf, n);
}

void gdr_fig_case_plain_label(const gdr_case_results *c, const char *study, char *buf,
                              size_t n)
{
    case_label(c, study, false, buf, n);
}

void gdr_fig_format_si_as(double v, double ref, const char *unit, char *buf, size_t n)
{
    static const char *const prefix[] = {"p", "n", "µ", "m", "", "k", "M", "G"};
    bool si = strcmp(unit, "m") == 0 || strcmp(unit, "rad") == 0 || strcmp(unit, "N") == 0 ||
              strcmp(unit, "s") == 0 || strcmp(unit, "Hz") == 0;
    if (!isfinite(v) || !isfinite(ref) || ref == 0.0 || !si) {
        snprintf(buf, n, "%.4g %s", v, unit);
        return;
    }
    int e3 = (int)floor(log10(fabs(ref)) / 3.0);
    if (e3 < -4)
        e3 = -4;
    if (e3 > 3)
        e3 = 3;
    snprintf(buf, n, "%.4g %s%s", v / pow(10.0, 3.0 * e3), prefix[e3 + 4], unit);
}

void gdr_fig_format_si(double v, const char *unit, char *buf, size_t n)
{
    gdr_fig_format_si_as(v, v, unit, buf, n);
}

double gdr_fig_harmonic(const gdr_case_results *c, gd_signal s, int h)
{
    const cJSON *hj = cJSON_GetObjectItemCaseSensitive(c->summary_json, "harmonics");
    const cJSON *sig = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(hj, "signals"), gd_signal_name(s));
    const cJSON *amp = cJSON_GetObjectItemCaseSensitive(sig, "amplitude");
    const cJSON *v = cJSON_GetArrayItem(amp, h - 1);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

size_t gdr_fig_study_cases(const gdr_results *res, const char *study, size_t *idx)
{
    size_t n = 0;
    for (size_t i = 0; i < res->count; ++i)
        if (!res->cases[i].failed && strcmp(res->cases[i].info.study, study) == 0)
            idx[n++] = i;
    return n;
}

/* The studies in order of first appearance, excluding the base case (""). */
