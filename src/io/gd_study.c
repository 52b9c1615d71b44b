/* gd_study.c — gd_study_run (geardyn/study.h): a case file's whole study
 * into a results folder. Every case is resolved first (bad input: an error,
 * nothing written); the case file is copied byte for byte to DIR/case.ini
 * and the case list written (DIR/cases.json); each case is solved, analysed
 * and written (gd_pipeline_run_case) and its derived.json written; a failed
 * case is reported, its message kept for provenance.json, and the others go
 * on. Each written case is audited (gd_audit_case_stream: solved once more
 * with velocities streamed into the energy balance, no row held) and each
 * study's middle case gets the one-at-a-time sensitivity of the file's
 * [sensitivity] sections, its base case's figures taken from the case's
 * own solve where that is the spec it varies (run_sensitivity); audit.json,
 * sensitivity.json (only with a [sensitivity] section) and provenance.json
 * are written last.
 *
 * Identical operating points are solved once: a case whose resolved model
 * solves as another's (params.json without "case" and the solver settings
 * it leaves out, compared as text) gets its own params.json, modes.json and
 * derived.json from its model, the first one's response.csv and
 * spectrum.csv byte for byte and its summary.json with its own "case", and
 * the first one's audit under its own id: the same bytes two solves would
 * give (every JSON number is printed as the shortest text that reads back
 * bitwise, so a parsed and reprinted file is the same text), in the time
 * of one. The paper's helix-10 and
 * torque-100 are such a pair.
 *
 * With opt->jobs > 1 the cases, the audits and the sensitivity cases run
 * on that many threads (gd_parallel.h); everything that is told, summed
 * or written from them is in case order, so every file is the same bytes
 * as with one thread.
 *
 * On each thread the cases go in groups of consecutive cases (each
 * thread's share, up to GD_PIPELINE_GROUP_MAX: gd_pipeline_group_size),
 * solved together in the opt->batch_lanes (4) lanes of gd_solve_batch, each
 * into its own pipeline sink (gd_pipeline_case_begin / _row / _finish):
 * the rows are the scalar path's bits, so the files are the same bytes
 * with batching on or off (jobs threads x 4 lanes). A batched case's
 * solve is also its audit's energy solve: it is solved with a row at every
 * step (gd_pipeline_run_group_tapped), every row into the audit's set-up
 * (gd_audit_early_begin) and every stride-th to its files, which are the
 * bytes of its solve at its stride (RK4 counts time in steps). The audits
 * go in the same groups (gd_audit_cases_stream_early: the half-step solves
 * of the group in the lanes, and the energy solves of the cases whose
 * solve did not carry it), and a sensitivity case's variations go in the
 * lanes eight at a time (gd_sensitivity_run_case_solved).
 *
 * An observer (opt->observer, geardyn/study.h) is told each solved case's
 * rows and spectrum by the pipeline as they are written, and each twin
 * after its copy.
 *
 * Not here: printing (the progress callback says what happens), figures,
 * the report and the animation (render/, driven by the CLI).
 */
#define _XOPEN_SOURCE 700 /* realpath, gmtime_r */

#include "geardyn/study.h"

#include <limits.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_audit.h"
#include "gd_casedir.h"
#include "gd_casedir_reaper.h"
#include "gd_clock.h"
#include "gd_json.h"
#include "gd_output.h"
#include "gd_analysis_output.h"
#include "gd_parallel.h"
#include "gd_pipeline.h"
#include "geardyn/solve.h"
#include "gd_sensitivity.h"
#include "gd_sha256.h"
#include "gd_rating_output.h"
#include "gd_study_derived.h"
#include "gd_study_parts.h"
#include "geardyn/casefile.h"
#include "geardyn/solve.h"
#include "geardyn/version.h"

typedef struct {
    gd_study_progress_fn fn;
    void *user;
} reporter;

static void tell(const reporter *r, gd_study_event_kind kind, size_t index, size_t count,
                 const char *case_id, const char *message)
{
    if (r->fn == NULL)
        return;
    gd_study_event ev = {kind, index, count, case_id, message};
    r->fn(&ev, r->user);
}

void gd_study_options_default(gd_study_options *opt)
{
    opt->stride = 0;
    opt->window = GD_WINDOW_RECT;
    opt->jobs = 1;
    opt->observer = NULL;
    /* GD_BATCH_LANES: anything but a lane width is refused by
     * gd_study_run, naming the variable. */
    const char *lanes = getenv("GD_BATCH_LANES");
    opt->batch_lanes = 0;
    if (lanes != NULL && *lanes != '\0') {
        char *end;
        const long v = strtol(lanes, &end, 10);
        opt->batch_lanes = *end == '\0' && v >= 0 && v <= 8 ? (int)v : -1;
    }
}

/* Every case of the file resolved (with the stride override). */
static gd_status load_models(const char *casefile, const gd_study_options *opt,
                             gd_model **models, size_t *count, gd_report_settings *settings,
                             gd_error *err)
{
    gd_case_list list = {0};
    *models = NULL;
    *count = 0;
    gd_status st = gd_casefile_load(casefile, &list, err);
    if (st != GD_OK)
        return st;
    gd_model *m = calloc(list.count ? list.count : 1, sizeof *m);
    if (m == NULL) {
        gd_case_list_fini(&list);
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", casefile);
    }
    for (size_t i = 0; i < list.count; i++) {
        gd_case_spec spec = list.cases[i];
        if (opt->stride > 0)
            spec.output_stride = opt->stride;
        st = gd_model_resolve(&spec, &m[i], err);
        if (st != GD_OK) {
            char msg[GD_ERROR_MESSAGE_MAX];
            snprintf(msg, sizeof msg, "%s", err->message);
            gd_error_set(err, st, "%s: case '%s': %s", casefile, spec.id, msg);
            for (size_t j = 0; j < i; j++)
                gd_model_fini(&m[j]);
            free(m);
            gd_case_list_fini(&list);
            return st;
        }
    }
    *models = m;
    *count = list.count;
    *settings = list.report;
    gd_case_list_fini(&list);
    return GD_OK;
}

static gd_status copy_file(const char *from, const char *to, gd_error *err)
{
    FILE *f = fopen(from, "rb");
    if (f == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open", from);
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    bool ok = buf != NULL, nomem = buf == NULL;
    while (ok) {
        if (n == cap) {
            char *p = realloc(buf, cap * 2);
            if (p == NULL) {
                ok = false;
                nomem = true;
                break;
            }
            buf = p;
            cap *= 2;
        }
        size_t k = fread(buf + n, 1, cap - n, f);
        n += k;
        if (k == 0)
            break;
    }
    ok = ok && !ferror(f);
    fclose(f);
    gd_status st = ok      ? gd_atomic_file_write_all(to, buf, n, err)
                   : nomem ? gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory reading it", from)
                           : gd_error_set(err, GD_ERR_IO, "%s: read failed", from);
    free(buf);
    return st;
}

/* report_settings.json (README.md, "Output files"): the case file's
 * [review], [reproduces] and [report], for the report to read without the
 * case file. A section the file lacks is null, and so is a key it lacks. */
static gd_status write_report_settings(const char *dir, const gd_report_settings *s,
                                       gd_error *err)
{
    char path[GD_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/report_settings.json", dir);
    cJSON *root = cJSON_CreateObject();
    bool ok = root != NULL;
    if (s->review) {
        cJSON *r = cJSON_CreateObject();
        ok = ok && gd_json_add(root, "review", r);
        ok = ok && gd_json_add_number(r, "dynamic_factor_max", s->dynamic_factor_max);
        ok = ok && gd_json_add_number(r, "resonance_margin_min_percent",
                                      s->resonance_margin_min_percent);
        ok = ok && gd_json_add(r, "contact_loss_allowed",
                               s->contact_loss_allowed < 0 ? cJSON_CreateNull()
                                                           : cJSON_CreateBool(s->contact_loss_allowed));
        ok = ok && gd_json_add_number(r, "safety_contact_min", s->safety_contact_min);
        ok = ok && gd_json_add_number(r, "safety_bending_min", s->safety_bending_min);
    } else {
        ok = ok && gd_json_add(root, "review", cJSON_CreateNull());
    }
    if (s->reproduces) {
        cJSON *r = cJSON_CreateObject();
        ok = ok && gd_json_add(root, "reproduces", r);
        ok = ok && gd_json_add(r, "reference", cJSON_CreateString(s->reference));
        ok = ok && gd_json_add(r, "doi", cJSON_CreateString(s->doi));
        ok = ok && gd_json_add(r, "claims", cJSON_CreateString(s->claims));
    } else {
        ok = ok && gd_json_add(root, "reproduces", cJSON_CreateNull());
    }
    ok = ok && gd_json_add(root, "animate", s->animate[0] ? cJSON_CreateString(s->animate)
                                                          : cJSON_CreateNull());
    cJSON *tree = gd_json_finish(root, ok);
    gd_status st = gd_json_write_file(path, tree, err);
    cJSON_Delete(tree);
    return st;
}

/* ---- identical operating points ---------------------------------------- */

/* What makes a case's solve and its analysis, as text (NULL when out of
 * memory): the resolved params.json without "case" (bodies, mesh,
 * stiffness with its own keys, solver, initial state) and the model's
 * settings params.json leaves out (steps, tolerances, output stride,
 * response written or not, spectrum periods, helix angle used by the
 * equations). Two cases with the same text give the same rows. */
static char *case_identity(const gd_model *m)
{
    gd_error e;
    gd_error_init(&e);
    cJSON *o = gd_output_params_json(m, &e);
    if (o == NULL)
        return NULL;
    cJSON_DeleteItemFromObjectCaseSensitive(o, "case");
    char extra[512];
    snprintf(extra, sizeof extra, "%d %d %.17g %.17g %.17g %.17g %zu %d %d %d %d %.17g %.17g",
             (int)m->method, m->steps_per_mesh_period, m->dt_s, m->t_end_s, m->t_steady_s,
             m->rtol, m->n_steps, m->output_stride, (int)m->spec.omit_response,
             m->spec.spectrum_periods, (int)m->start, m->atol, m->helix_angle_rad);
    bool ok = gd_json_add(o, "settings", cJSON_CreateString(extra));
    /* The tooth modifications are not in params.json (they leave k as it
     * is) but change the static transmission error (transmission_error.csv,
     * summary.json) and with te_source = static_te the excitation: cases
     * that differ only in them are not twins. */
    const gd_pe_body *pb[2] = {&m->stiffness.pe.pinion, &m->stiffness.pe.gear};
    for (int b = 0; b < 2; b++) {
        snprintf(extra, sizeof extra, "%.17g %.17g %.17g %d %.17g", pb[b]->tip_relief_m,
                 pb[b]->tip_relief_length_m, pb[b]->tip_relief_start_diameter_m,
                 (int)pb[b]->tip_relief_shape, pb[b]->lead_crowning_m);
        ok = ok && gd_json_add(o, b == 0 ? "pinion_modifications" : "gear_modifications",
                               cJSON_CreateString(extra));
    }
    /* Nor are the transmission-error excitation and the torque fluctuation
     * (the contract's params.json has no key for them). */
    const gd_case_spec *sp = &m->spec;
    int used = snprintf(extra, sizeof extra, "%d %d %d %.17g %.17g", (int)sp->te_source,
                        sp->te_orders, sp->te_phases, sp->torque_fluctuation_N_m,
                        sp->torque_order);
    for (int h = 0; h < GD_TE_ORDERS_MAX && used > 0 && (size_t)used < sizeof extra; h++)
        used += snprintf(extra + used, sizeof extra - (size_t)used, " %.17g %.17g",
                         sp->te_amplitude_m[h], sp->te_phase_rad[h]);
    ok = ok && used > 0 && (size_t)used < sizeof extra &&
         gd_json_add(o, "excitation", cJSON_CreateString(extra)) &&
         gd_json_add(o, "te_table", cJSON_CreateString(sp->te_table_path));
    char *text = ok ? cJSON_PrintUnformatted(o) : NULL;
    cJSON_Delete(o);
    return text;
}

/* dup_of[i]: the first case with the same identity, or -1 (also when an
 * identity could not be made: then the case is solved). */
static void find_duplicates(const gd_model *models, size_t n, long *dup_of)
{
    char **id = calloc(n ? n : 1, sizeof *id);
    for (size_t i = 0; i < n; i++) {
        dup_of[i] = -1;
        if (id == NULL)
            continue;
        id[i] = case_identity(&models[i]);
        for (size_t j = 0; j < i && id[i] != NULL; j++)
            if (dup_of[j] < 0 && id[j] != NULL && strcmp(id[i], id[j]) == 0) {
                dup_of[i] = (long)j;
                break;
            }
    }
    for (size_t i = 0; id != NULL && i < n; i++)
        cJSON_free(id[i]);
    free(id);
}

/* The files of case m in its temporary folder tmp, its twin OUT/<from>
 * solved: what comes of the model alone written afresh for m (params.json,
 * modes.json, derived.json), the rows and the spectrum copied byte for
 * byte, and summary.json with its "case" set to m's id. */
static gd_status copy_case_files(const char *dir, const char *from, const char *tmp,
                                 const gd_model *m, gd_error *err)
{
    char src[GD_PATH_MAX + 160], dst[GD_ATOMIC_PATH_MAX + 32];
    snprintf(dst, sizeof dst, "%s/params.json", tmp);
    gd_status st = gd_output_write_params(dst, m, err);
    if (st == GD_OK)
        st = gd_analysis_write_modes_case(tmp, m, err);
    if (st == GD_OK)
        st = gd_study_write_derived_into(tmp, m, true, err);
    static const char *const csv[] = {"response.csv", "spectrum.csv"};
    for (int f = 0; f < 2 && st == GD_OK; f++) {
        snprintf(src, sizeof src, "%s/%s/%s", dir, from, csv[f]);
        snprintf(dst, sizeof dst, "%s/%s", tmp, csv[f]);
        FILE *probe = fopen(src, "rb");
        if (probe == NULL)
            continue; /* not written for its twin either (write_response = false) */
        fclose(probe);
        st = copy_file(src, dst, err);
    }
    if (st != GD_OK)
        return st;
    snprintf(src, sizeof src, "%s/%s/summary.json", dir, from);
    snprintf(dst, sizeof dst, "%s/summary.json", tmp);
    /* The writer prints every number as the shortest text that reads back
     * bitwise: parsed and printed again, each number is the same text. */
    cJSON *root = NULL;
    st = gd_json_read_file(src, &root, err);
    if (st != GD_OK && st != GD_ERR_INPUT)
        return st;
    if (root == NULL || !cJSON_IsString(cJSON_GetObjectItemCaseSensitive(root, "case"))) {
        cJSON_Delete(root);
        return gd_error_set(err, GD_ERR_IO, "%s: not the summary it wrote", src);
    }
    cJSON *id = cJSON_CreateString(m->spec.id);
    if (id == NULL || !cJSON_ReplaceItemInObjectCaseSensitive(root, "case", id)) {
        cJSON_Delete(id);
        cJSON_Delete(root);
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", dst);
    }
    st = gd_json_write_file(dst, root, err);
    cJSON_Delete(root);
    return st;
}

/* Case m's folder as a copy of OUT/<from>'s, committed like a solved one. */
static gd_status copy_case(const char *dir, const char *from, const gd_model *m, gd_error *err)
{
    gd_casedir cd;
    gd_status st = gd_casedir_begin(&cd, dir, m->spec.id, err);
    if (st != GD_OK)
        return st;
    st = copy_case_files(dir, from, cd.tmp_path, m, err);
    if (st == GD_OK)   /* [rating]: rating.json under m's own id */
        st = gd_rating_output_write_from_summary(cd.tmp_path, m, err);
    if (st == GD_OK)
        return gd_casedir_commit(&cd, err);
    gd_casedir_abort(&cd);
    return st;
}

/* provenance.json (README.md, "Output files"). */
static cJSON *provenance_json(const char *input, const gd_model *models, size_t n,
                              const long *dup_of, const gd_pipeline_timing *t, const bool *ok,
                              const gd_error *case_err, const double *audit_s,
                              const gd_study_outcome *o)
{
    char real[PATH_MAX];
    const char *path = realpath(input, real) ? real : input;
    char hex[GD_SHA256_HEX_SIZE] = "";
    gd_error err;
    gd_error_init(&err);
    char date[32];
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    /* Every add checked (gd_json_add frees what it cannot attach): out of
     * memory anywhere gives NULL, never a provenance.json with keys missing. */
    cJSON *root = cJSON_CreateObject();
    bool good = gd_json_add(root, "geardyn_version", cJSON_CreateString(GD_VERSION));
    good = good && gd_json_add(root, "input_path", cJSON_CreateString(path));
    good = good && gd_json_add(root, "input_sha256",
                               gd_sha256_file_hex(input, hex, &err) == GD_OK
                                   ? cJSON_CreateString(hex)
                                   : cJSON_CreateNull());
    good = good && gd_json_add(root, "date_utc", cJSON_CreateString(date));
    cJSON *cases = good ? cJSON_CreateArray() : NULL;
    good = good && gd_json_add(root, "cases", cases);
    for (size_t i = 0; good && i < n; i++) {
        cJSON *c = cJSON_CreateObject();
        const gd_model *m = &models[i];
        good = gd_json_append(cases, c);
        good = good && gd_json_add(c, "id", cJSON_CreateString(m->spec.id));
        good = good && gd_json_add(c, "written", cJSON_CreateBool(ok[i]));
        if (!ok[i]) /* why: the report names it */
            good = good && gd_json_add(c, "error", cJSON_CreateString(case_err[i].message));
        if (dup_of[i] >= 0) /* solved once, for the case named here */
            good = good && gd_json_add(c, "same_as",
                                       cJSON_CreateString(models[dup_of[i]].spec.id));
        cJSON *s = good ? cJSON_CreateObject() : NULL;
        good = good && gd_json_add(c, "solver", s);
        good = good && gd_json_add(s, "method",
                                   cJSON_CreateString(gd_solve_method_name(m->method)));
        good = good && gd_json_add(s, "steps_per_mesh_period",
                                   cJSON_CreateNumber(m->steps_per_mesh_period));
        good = good && gd_json_add(s, "dt_s", cJSON_CreateNumber(m->dt_s));
        good = good && gd_json_add(s, "t_end_s", cJSON_CreateNumber(m->t_end_s));
        good = good && gd_json_add(s, "t_steady_s", cJSON_CreateNumber(m->t_steady_s));
        good = good && gd_json_add(s, "output_stride", cJSON_CreateNumber(m->output_stride));
        if (m->method == GD_METHOD_ADAPTIVE) {
            good = good && gd_json_add(s, "rtol", cJSON_CreateNumber(m->rtol));
            good = good && gd_json_add(s, "atol", cJSON_CreateNumber(m->atol));
        }
        good = good && gd_json_add(c, "steps", cJSON_CreateNumber((double)t[i].steps));
        good = good && gd_json_add(c, "rows", cJSON_CreateNumber((double)t[i].rows));
        good = good && gd_json_add(c, "solve_s", cJSON_CreateNumber(t[i].solve_s));
        good = good && gd_json_add(c, "analysis_s", cJSON_CreateNumber(t[i].analysis_s));
        good = good && gd_json_add(c, "write_s", cJSON_CreateNumber(t[i].write_s));
        good = good && gd_json_add(c, "audit_s", cJSON_CreateNumber(audit_s[i]));
    }
    cJSON *tm_ = good ? cJSON_CreateObject() : NULL;
    good = good && gd_json_add(root, "timings", tm_);
    good = good && gd_json_add(tm_, "solve_s", cJSON_CreateNumber(o->solve_s));
    good = good && gd_json_add(tm_, "analysis_s", cJSON_CreateNumber(o->analysis_s));
    good = good && gd_json_add(tm_, "write_s", cJSON_CreateNumber(o->write_s));
    good = good && gd_json_add(tm_, "audit_s", cJSON_CreateNumber(o->audit_s));
    good = good && gd_json_add(tm_, "sensitivity_s", cJSON_CreateNumber(o->sensitivity_s));
    return gd_json_finish(root, good);
}

#define GD_STUDY_LANES_MAX GD_PIPELINE_GROUP_MAX
/* What the audits whose energy solve was fused into their case solves may
 * hold between the two phases (their periodicity rows); the cases beyond
 * it are audited with an energy solve of their own. */
#define GD_STUDY_EARLY_BYTES ((size_t)64 << 20)

/* The audit loop's items and results (gd_parallel.h: audited on the
 * workers, told and gathered in case order). */
typedef struct {
    const reporter *rep;
    const gd_model *models;
    size_t n;
    const bool *ok;
    const long *dup_of;     /* a twin takes its first case's result */
    double *audit_s;
    gd_audit_result *res;   /* n, by case */
    gd_status *st;
    gd_error *err;
    int lanes;              /* of the batched RK4 (1: the scalar path) */
    size_t group;           /* cases per item of the loop */
    gd_audit_early *const *early;   /* n, by case: its energy solve done in its case solve, or NULL */
} audit_loop;

static void audit_start(size_t i, void *ctx)
{
    audit_loop *a = ctx;
    if (a->ok[i])
        tell(a->rep, GD_STUDY_AUDIT, i, a->n, a->models[i].spec.id, NULL);
}

static void audit_work(size_t i, int worker, void *ctx)
{
    (void)worker;
    audit_loop *a = ctx;
    a->audit_s[i] = 0.0;
    if (!a->ok[i] || a->dup_of[i] >= 0)
        return;
    double t0 = gd_clock_seconds();
    gd_error_init(&a->err[i]);
    /* Streamed: memory that does not grow with t_end (gd_audit.h). */
    a->st[i] = gd_audit_case_stream(&a->models[i], &a->res[i], &a->err[i]);
    a->audit_s[i] = gd_clock_seconds() - t0;
}

static void audit_done(size_t i, void *ctx)
{
    audit_loop *a = ctx;
    if (a->ok[i] && a->st[i] != GD_OK)
        tell(a->rep, GD_STUDY_AUDIT_FAILED, i, a->n, a->models[i].spec.id, a->err[i].message);
}

/* The audit loop's item g: cases g group .. (g + 1) group - 1, those to
 * audit audited together (gd_audit_cases_stream: their RK4 solves in the
 * batched lanes); start and done for each, in case order. Each case's
 * audit_s is the group's time shared equally. */
static void audit_group_start(size_t g, void *ctx)
{
    audit_loop *a = ctx;
    for (size_t i = g * a->group; i < (g + 1) * a->group && i < a->n; i++)
        audit_start(i, ctx);
}

static void audit_group_work(size_t g, int worker, void *ctx)
{
    (void)worker;
    audit_loop *a = ctx;
    const gd_model *m[GD_STUDY_LANES_MAX] = {NULL};
    gd_audit_early *early[GD_STUDY_LANES_MAX] = {NULL};
    gd_audit_result res[GD_STUDY_LANES_MAX];
    gd_status st[GD_STUDY_LANES_MAX];
    gd_error err[GD_STUDY_LANES_MAX];
    size_t idx[GD_STUDY_LANES_MAX], k = 0;
    for (size_t i = g * a->group; i < (g + 1) * a->group && i < a->n; i++) {
        a->audit_s[i] = 0.0;
        if (!a->ok[i] || a->dup_of[i] >= 0)
            continue;
        gd_error_init(&err[k]);
        m[k] = &a->models[i];
        early[k] = a->early != NULL ? a->early[i] : NULL;
        idx[k++] = i;
    }
    const double t0 = gd_clock_seconds();
    (void)gd_audit_cases_stream_early(m, early, k, a->lanes, res, st, err);
    const double each = k > 0 ? (gd_clock_seconds() - t0) / (double)k : 0.0;
    for (size_t j = 0; j < k; j++) {
        const size_t i = idx[j];
        a->res[i] = res[j], a->st[i] = st[j], a->err[i] = err[j];
        a->audit_s[i] = each;
    }
}

static void audit_group_done(size_t g, void *ctx)
{
    audit_loop *a = ctx;
    for (size_t i = g * a->group; i < (g + 1) * a->group && i < a->n; i++)
        audit_done(i, ctx);
}

/* Audits every written case into DIR/audit.json, jobs at once. */
static bool run_audit(const reporter *rep, const char *dir, const gd_model *models, size_t n,
                      const bool *ok, const long *dup_of, double *audit_s, int jobs, int lanes,
                      size_t group, gd_audit_early *const *early)
{
    audit_loop a = {rep, models, n, ok, dup_of, audit_s, calloc(n ? n : 1, sizeof *a.res),
                    calloc(n ? n : 1, sizeof *a.st), calloc(n ? n : 1, sizeof *a.err),
                    lanes, group, early};
    gd_error err;
    gd_error_init(&err);
    const gd_parallel_loop loop = lanes == 1
        ? (gd_parallel_loop){audit_start, audit_work, audit_done, &a}
        : (gd_parallel_loop){audit_group_start, audit_group_work, audit_group_done, &a};
    bool all = a.res != NULL && a.st != NULL && a.err != NULL &&
               gd_parallel_run(lanes == 1 ? n : (n + group - 1) / group, jobs, &loop,
                               &err) == GD_OK;
    for (size_t i = 0; all && i < n; i++) {
        /* a twin: its first case's audit under its own id */
        if (!ok[i] || dup_of[i] < 0)
            continue;
        const size_t j = (size_t)dup_of[i];
        a.st[i] = ok[j] ? a.st[j] : GD_ERR_INPUT;
        a.err[i] = a.err[j];
        a.res[i] = a.res[j];
        snprintf(a.res[i].id, sizeof a.res[i].id, "%s", models[i].spec.id);
    }
    if (all) {
        /* The audited cases in case order, as audit.json lists them. */
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            if (!ok[i])
                continue;
            if (a.st[i] != GD_OK)
                all = false;
            else
                a.res[k++] = a.res[i];
        }
        gd_error_init(&err);
        if (gd_audit_write_json(dir, a.res, k, &err) != GD_OK) {
            tell(rep, GD_STUDY_FILE_FAILED, 0, n, NULL, err.message);
            all = false;
        }
    }
    free(a.res);
    free(a.st);
    free(a.err);
    return all;
}

/* The sensitivity loop's items: the middle cases, by position in pick[]. */
typedef struct {
    const reporter *rep;
    const gd_case_list *list;
    const gd_model *models;
    const size_t *pick;      /* case index of each item */
    const gd_summary **solved;   /* by item: the case's summary from its solve, or NULL */
    gd_sensitivity_result *res;
    gd_status *st;
    gd_error *err;
    int lanes;               /* the variations' batched RK4 (1: the scalar path) */
} sensitivity_loop;

static void sensitivity_start(size_t j, void *ctx)
{
    sensitivity_loop *l = ctx;
    const size_t i = l->pick[j];
    tell(l->rep, GD_STUDY_SENSITIVITY, i, l->list->n_sensitivity, l->models[i].spec.id, NULL);
}

static void sensitivity_work(size_t j, int worker, void *ctx)
{
    (void)worker;
    sensitivity_loop *l = ctx;
    gd_error_init(&l->err[j]);
    l->st[j] = gd_sensitivity_run_case_solved(l->list, l->models[l->pick[j]].spec.id, l->lanes,
                                              l->solved[j], &l->res[j], &l->err[j]);
}

static void sensitivity_done(size_t j, void *ctx)
{
    sensitivity_loop *l = ctx;
    const size_t i = l->pick[j];
    if (l->st[j] != GD_OK)
        tell(l->rep, GD_STUDY_SENSITIVITY_FAILED, i, l->list->n_sensitivity,
             l->models[i].spec.id, l->err[j].message);
}

/* Sensitivity of each study's middle case (the base case when the file
 * has no study), jobs cases at once. Nothing is written when the file has
 * no [sensitivity]. The base case's figures are those of the case's own
 * solve (t[i].summary) when that solve is of the spec the sensitivity
 * varies: the case solved (not a twin's copy) from the case file's spec as
 * it stands, which load_models changes only by a stride override; else
 * the sensitivity solves its base itself. The same figures either way
 * (gd_sensitivity_run_case_solved). */
static bool run_sensitivity(const reporter *rep, const char *dir, const char *casefile,
                            const gd_model *models, size_t n, const bool *ok,
                            const long *dup_of, const gd_pipeline_timing *t, int stride,
                            int jobs, int lanes)
{
    gd_case_list list = {0};
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(casefile, &list, &err) != GD_OK) {
        tell(rep, GD_STUDY_FILE_FAILED, 0, n, NULL, err.message);
        return false;
    }
    if (list.n_sensitivity == 0) {
        gd_case_list_fini(&list);
        return true;
    }
    size_t *pick = calloc(n ? n : 1, sizeof *pick);
    const gd_summary **solved = calloc(n ? n : 1, sizeof *solved);
    sensitivity_loop l = {rep, &list, models, pick, solved, calloc(n ? n : 1, sizeof *l.res),
                          calloc(n ? n : 1, sizeof *l.st), calloc(n ? n : 1, sizeof *l.err),
                          lanes};
    bool all = pick != NULL && solved != NULL && l.res != NULL && l.st != NULL && l.err != NULL;
    size_t picked = 0;
    for (size_t i = 0; i < n && all; i++) {
        /* only the middle case of each study (the base case has study "") */
        const char *study = models[i].spec.study;
        size_t count = 0, pos = 0;
        for (size_t j = 0; j < n; j++) {
            if (strcmp(models[j].spec.study, study) != 0)
                continue;
            pos += j < i;
            count++;
        }
        if (pos == count / 2 && ok[i]) {
            const long c = gd_case_list_find(&list, models[i].spec.id);
            const bool same_spec = c >= 0 && (stride <= 0 || stride == list.cases[c].output_stride);
            solved[picked] = same_spec && dup_of[i] < 0 && t[i].has_summary ? &t[i].summary
                                                                             : NULL;
            pick[picked++] = i;
        }
    }
    const gd_parallel_loop loop = {sensitivity_start, sensitivity_work, sensitivity_done, &l};
    gd_error_init(&err);
    all = all && gd_parallel_run(picked, jobs, &loop, &err) == GD_OK;
    size_t k = 0;
    for (size_t j = 0; all && j < picked; j++) {
        if (l.st[j] == GD_OK)
            l.res[k++] = l.res[j];
    }
    for (size_t j = 0; all && j < picked; j++)
        all = l.st[j] == GD_OK;
    gd_error_init(&err);
    if (l.res && gd_sensitivity_write_json(dir, l.res, k, &err) != GD_OK) {
        tell(rep, GD_STUDY_FILE_FAILED, 0, n, NULL, err.message);
        all = false;
    }
    for (size_t j = 0; j < k; j++)
        gd_sensitivity_result_fini(&l.res[j]);
    free(l.res);
    free(l.st);
    free(l.err);
    free(pick);
    free(solved);
    gd_case_list_fini(&list);
    return all;
}

/* gd_pipeline_extra_fn: derived.json of a written case. */
static gd_status write_derived(const char *folder, const gd_model *m, void *ctx, gd_error *err)
{
    (void)ctx;
    return gd_study_write_derived_into(folder, m, true, err);
}

/* The case loop: solved and written on the workers (each its own spectrum
 * workspace), counted, told and summed in case order. */
typedef struct {
    const reporter *rep;
    const gd_study_options *opt;
    const char *dir;
    const gd_model *models;
    size_t n;
    gd_spectrum **ws;          /* one per worker */
    gd_pipeline_timing *t;
    bool *ok;
    gd_error *case_err;
    gd_study_outcome *o;
    const long *dup_of;        /* solved once: see the file's comment */
    int lanes;                 /* of the batched RK4 (1: the scalar path) */
    size_t group;              /* cases per item of the loop (<= lanes) */
    gd_audit_early **early;    /* n, by case: its audit's energy solve fused into its solve */
    _Atomic size_t early_bytes;   /* what they hold, against GD_STUDY_EARLY_BYTES */
} case_loop;

static void case_work(size_t i, int worker, void *ctx)
{
    case_loop *c = ctx;
    gd_error_init(&c->case_err[i]);
    if (c->dup_of[i] >= 0)
        return; /* copied from its twin after the loop */
    /* derived.json goes into the case folder before it is committed;
     * a failed case gets a folder of derived.json alone. */
    c->ok[i] = gd_pipeline_run_case_observed(&c->models[i], c->dir, c->opt->window,
                                             &c->ws[worker], write_derived, NULL,
                                             c->opt->observer, i, &c->t[i],
                                             &c->case_err[i]) == GD_OK;
}

/* The loop's item g: cases g group .. (g + 1) group - 1 but the twins,
 * solved together in the batched RK4's lanes (gd_pipeline_run_group); the
 * files are case_work's bytes. */
static void case_group_work(size_t g, int worker, void *ctx)
{
    case_loop *c = ctx;
    const size_t lo = g * c->group, hi = lo + c->group < c->n ? lo + c->group : c->n;
    const gd_model *m[GD_STUDY_LANES_MAX] = {NULL};
    gd_pipeline_timing *t[GD_STUDY_LANES_MAX] = {NULL};
    gd_status st[GD_STUDY_LANES_MAX];
    gd_error *e[GD_STUDY_LANES_MAX] = {NULL};
    size_t idx[GD_STUDY_LANES_MAX] = {0}, k = 0;
    gd_pipeline_tap tap[GD_STUDY_LANES_MAX];
    for (size_t i = lo; i < hi; i++) {
        gd_error_init(&c->case_err[i]);
        if (c->dup_of[i] >= 0)
            continue; /* copied from its twin after the loop */
        m[k] = &c->models[i], t[k] = &c->t[i], e[k] = &c->case_err[i];
        tap[k] = (gd_pipeline_tap){0};
        gd_audit_early *a = c->early != NULL ? gd_audit_early_begin(&c->models[i]) : NULL;
        const size_t held = gd_audit_early_held_bytes(a);
        if (a != NULL && atomic_fetch_add(&c->early_bytes, held) + held > GD_STUDY_EARLY_BYTES) {
            atomic_fetch_sub(&c->early_bytes, held);
            gd_audit_early_free(a);
            a = NULL;
        }
        if (a != NULL)
            tap[k] = (gd_pipeline_tap){gd_audit_early_model(a), gd_audit_early_row, a, false};
        idx[k++] = i;
    }
    gd_pipeline_run_group_tapped(m, k, c->lanes, c->dir, c->opt->window, &c->ws[worker],
                                 write_derived, NULL, c->opt->observer, idx, tap, t, st, e);
    for (size_t j = 0; j < k; j++) {
        c->ok[idx[j]] = st[j] == GD_OK;
        gd_audit_early *a = tap[j].ctx;
        if (a == NULL)
            continue;
        if (tap[j].fed) {
            c->early[idx[j]] = a;
        } else {
            atomic_fetch_sub(&c->early_bytes, gd_audit_early_held_bytes(a));
            gd_audit_early_free(a);
        }
    }
}

static void case_done(size_t i, void *ctx)
{
    case_loop *c = ctx;
    gd_study_outcome *o = c->o;
    if (c->dup_of[i] >= 0)
        return; /* told after the loop */
    if (!c->ok[i]) {
        o->failed++;
        tell(c->rep, GD_STUDY_CASE_FAILED, i, c->n, c->models[i].spec.id,
             c->case_err[i].message);
    }
    o->solve_s += c->t[i].solve_s;
    o->analysis_s += c->t[i].analysis_s;
    o->write_s += c->t[i].write_s;
    gd_error derr;
    gd_error_init(&derr);
    if (!c->ok[i] && gd_study_write_failed_case(c->dir, &c->models[i], &derr) != GD_OK) {
        tell(c->rep, GD_STUDY_FILE_FAILED, i, c->n, c->models[i].spec.id, derr.message);
        o->side_ok = false;
    }
}

/* case_done for each case of item g. */
static void case_group_done(size_t g, void *ctx)
{
    case_loop *c = ctx;
    for (size_t i = g * c->group; i < (g + 1) * c->group && i < c->n; i++)
        case_done(i, ctx);
}

/* case_done for a twin, after its copy. */
static void dup_of_done(case_loop *c, size_t i)
{
    gd_study_outcome *o = c->o;
    if (!c->ok[i]) {
        o->failed++;
        tell(c->rep, GD_STUDY_CASE_FAILED, i, c->n, c->models[i].spec.id, c->case_err[i].message);
    }
    o->write_s += c->t[i].write_s;
    gd_error derr;
    gd_error_init(&derr);
    if (!c->ok[i] && gd_study_write_failed_case(c->dir, &c->models[i], &derr) != GD_OK) {
        tell(c->rep, GD_STUDY_FILE_FAILED, i, c->n, c->models[i].spec.id, derr.message);
        o->side_ok = false;
    }
}

/* Solves and writes every case, then the audit, the sensitivity and
 * provenance.json. */
static gd_status run_cases(const reporter *rep, const char *casefile,
                           const gd_study_options *opt, const char *dir,
                           const gd_model *models, size_t n, gd_study_outcome *o,
                           gd_error *err)
{
    gd_pipeline_timing *t = calloc(n ? n : 1, sizeof *t);
    bool *ok = calloc(n ? n : 1, sizeof *ok);
    double *audit_s = calloc(n ? n : 1, sizeof *audit_s);
    gd_error *case_err = calloc(n ? n : 1, sizeof *case_err);
    gd_status st = GD_OK;
    if (t == NULL || ok == NULL || audit_s == NULL || case_err == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", dir);
        goto done;
    }
    const int jobs = opt->jobs > 1 ? opt->jobs : 1;
    gd_spectrum **ws = calloc((size_t)jobs, sizeof *ws);
    long *dup_of = calloc(n ? n : 1, sizeof *dup_of);
    if (dup_of == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", dir);
        free(ws);
        goto done;
    }
    find_duplicates(models, n, dup_of);
    const int lanes = opt->batch_lanes == 0 ? GD_BATCH_LANES_DEFAULT : opt->batch_lanes;
    const size_t group = gd_pipeline_group_size(n, jobs, lanes);
    /* The audit's energy solve fused into the case solve (batched groups
     * only: gd_pipeline_tap), each case's set-up held until it is audited. */
    gd_audit_early **early = lanes != 1 ? calloc(n ? n : 1, sizeof *early) : NULL;
    case_loop c = {rep, opt, dir, models, n, ws, t, ok, case_err, o, dup_of, lanes, group,
                   early, 0};
    const gd_parallel_loop loop = {NULL, lanes == 1 ? case_work : case_group_work,
                                   lanes == 1 ? case_done : case_group_done, &c};
    if (ws == NULL || gd_parallel_run((n + group - 1) / group, jobs, &loop, err) != GD_OK) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", dir);
        free(ws);
        free(dup_of);
        for (size_t i = 0; early != NULL && i < n; i++)
            gd_audit_early_free(early[i]);
        free(early);
        goto done;
    }
    for (int w = 0; w < jobs; w++)
        gd_spectrum_free(ws[w]);
    free(ws);
    /* The twins, in case order, from their first case's folder. */
    for (size_t i = 0; i < n; i++) {
        if (dup_of[i] < 0)
            continue;
        const size_t j = (size_t)dup_of[i];
        double t0 = gd_clock_seconds();
        if (ok[j]) {
            ok[i] = copy_case(dir, models[j].spec.id, &models[i], &case_err[i]) == GD_OK;
            const gd_study_observer *obs = opt->observer;
            if (ok[i] && obs != NULL && obs->twin != NULL)
                obs->twin(obs->user, i, &models[i], j);
        } else {
            ok[i] = false;
            gd_error_set(&case_err[i], case_err[j].status,
                         "the same operating point as case '%s', which failed: %s",
                         models[j].spec.id, case_err[j].message);
        }
        t[i] = t[j];
        t[i].solve_s = t[i].analysis_s = 0.0;
        t[i].write_s = gd_clock_seconds() - t0;
        dup_of_done(&c, i);
    }

    double ta = gd_clock_seconds();
    bool side = run_audit(rep, dir, models, n, ok, dup_of, audit_s, jobs, lanes, group, early);
    for (size_t i = 0; early != NULL && i < n; i++)
        gd_audit_early_free(early[i]);
    free(early);
    double tb = gd_clock_seconds();
    side = run_sensitivity(rep, dir, casefile, models, n, ok, dup_of, t, opt->stride, jobs,
                           lanes) && side;
    double tc = gd_clock_seconds();
    o->audit_s = tb - ta;
    o->sensitivity_s = tc - tb;

    cJSON *prov = provenance_json(casefile, models, n, dup_of, t, ok, case_err, audit_s, o);
    free(dup_of);
    char path[GD_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/provenance.json", dir);
    gd_error perr;
    gd_error_init(&perr);
    if (prov == NULL)
        gd_error_set(&perr, GD_ERR_NOMEM, "%s: out of memory", path);
    if (prov == NULL || gd_json_write_file(path, prov, &perr) != GD_OK) {
        tell(rep, GD_STUDY_FILE_FAILED, 0, n, NULL, perr.message);
        side = false;
    }
    cJSON_Delete(prov);
    o->side_ok = o->side_ok && side;
done:
    free(t);
    free(ok);
    free(audit_s);
    free(case_err);
    return st;
}

gd_status gd_study_run(const char *casefile, const gd_study_options *opt,
                       const char *results_dir, gd_study_progress_fn progress, void *user,
                       gd_study_outcome *out, gd_error *err)
{
    gd_study_options defaults;
    gd_study_options_default(&defaults);
    if (opt == NULL)
        opt = &defaults;
    memset(out, 0, sizeof *out);
    out->side_ok = true;
    reporter rep = {progress, user};
    gd_model *models = NULL;
    size_t n = 0;
    gd_report_settings settings;
    gd_report_settings_default(&settings);
    const int lanes = opt->batch_lanes;
    if (lanes != 0 && lanes != 1 && lanes != 2 && lanes != 4 && lanes != 8)
        return gd_error_set(err, GD_ERR_INPUT, "batch lanes %d (GD_BATCH_LANES or "
                            "gd_study_options.batch_lanes: 0, 1, 2, 4 or 8)", lanes);
    gd_status st = load_models(casefile, opt, &models, &n, &settings, err);
    if (st != GD_OK)
        return st;
    out->cases = n;
    char path[GD_PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/case.ini", results_dir);
    st = gd_atomic_file_mkdirs(results_dir, err);
    if (st == GD_OK)
        st = copy_file(casefile, path, err);
    gd_casedir_reaper_begin();
    if (st == GD_OK) {
        gd_error cerr;
        gd_error_init(&cerr);
        if (gd_study_write_cases(results_dir, models, n, &cerr) != GD_OK) {
            tell(&rep, GD_STUDY_FILE_FAILED, 0, n, NULL, cerr.message);
            out->side_ok = false;
        }
        gd_error_init(&cerr);
        if (write_report_settings(results_dir, &settings, &cerr) != GD_OK) {
            tell(&rep, GD_STUDY_FILE_FAILED, 0, n, NULL, cerr.message);
            out->side_ok = false;
        }
        st = run_cases(&rep, casefile, opt, results_dir, models, n, out, err);
    }
    gd_casedir_reaper_end();
    for (size_t i = 0; i < n; i++)
        gd_model_fini(&models[i]);
    free(models);
    return st;
}

/* ---- the parts a partial run calls (gd_study_parts.h) ------------------ */

gd_status gd_study_load_models(const char *casefile, const gd_study_options *opt,
                               gd_model **models, size_t *count, gd_report_settings *settings,
                               gd_error *err)
{
    return load_models(casefile, opt, models, count, settings, err);
}

gd_status gd_study_copy_file(const char *from, const char *to, gd_error *err)
{
    return copy_file(from, to, err);
}

gd_status gd_study_write_report_settings(const char *dir, const gd_report_settings *s,
                                         gd_error *err)
{
    return write_report_settings(dir, s, err);
}

void gd_study_find_duplicates(const gd_model *models, size_t n, long *dup_of)
{
    find_duplicates(models, n, dup_of);
}

gd_status gd_study_copy_case(const char *dir, const char *from, const gd_model *m,
                             gd_error *err)
{
    return copy_case(dir, from, m, err);
}

gd_status gd_study_extra_derived(const char *folder, const gd_model *m, void *ctx,
                                 gd_error *err)
{
    return write_derived(folder, m, ctx, err);
}

cJSON *gd_study_provenance_json(const char *input, const gd_model *models, size_t n,
                                const long *dup_of, const gd_pipeline_timing *t, const bool *ok,
                                const gd_error *case_err, const double *audit_s,
                                const gd_study_outcome *o)
{
    return provenance_json(input, models, n, dup_of, t, ok, case_err, audit_s, o);
}
