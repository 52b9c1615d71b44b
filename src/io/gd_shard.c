/* gd_shard.c — the work items of a case file (gd_shard.h), a shard of them
 * (gd_shard_run, geardyn/shard.h) and the study-level files assembled from
 * the items' fragments (gd_shard_assemble; gd_shard_merge.c joins shard
 * folders with it).
 *
 * An item is solved with the very calls gd_study_run makes (gd_study_parts.h:
 * gd_pipeline_run_case_ex with derived.json, the twin's copy, the streamed
 * audit, gd_sensitivity_run_case), so its folders are the same bytes. The
 * study-level files list cases in case order: the fragments keep each
 * case's index, and gd_shard_assemble puts every entry back in its place.
 * audit.json and sensitivity.json are rebuilt from the writers' own trees of
 * one case (gd_audit_json, gd_sensitivity_json) carried through JSON text:
 * every number is printed as the shortest text that reads back bitwise
 * (gd_json.h), so a parsed and reprinted entry is the same text.
 *
 * Not here: the merge's checks of the shard folders (gd_shard_merge.c),
 * the command line, MPI.
 */
#define _XOPEN_SOURCE 700 /* realpath */

#include "geardyn/shard.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_audit.h"
#include "gd_clock.h"
#include "gd_json.h"
#include "gd_parallel.h"
#include "gd_pipeline.h"
#include "gd_sensitivity.h"
#include "gd_shard.h"
#include "gd_study_derived.h"
#include "gd_study_parts.h"
#include "geardyn/montecarlo.h"
#include "geardyn/sweep.h"
#include "geardyn/version.h"

/* ---- the plan ----------------------------------------------------------- */

size_t gd_shard_mc_block(size_t samples)
{
    size_t b = (samples + 255) / 256;
    return b < 1 ? 1 : b > 1024 ? 1024 : b;
}

gd_status gd_shard_plan_make(const char *casefile, const gd_study_options *opt,
                             gd_shard_plan *p, gd_error *err)
{
    memset(p, 0, sizeof *p);
    if (opt != NULL)
        p->opt = *opt;
    else
        gd_study_options_default(&p->opt);
    const int lanes = p->opt.batch_lanes;   /* the Monte Carlo blocks' */
    if (lanes != 0 && lanes != 1 && lanes != 2 && lanes != 4 && lanes != 8)
        return gd_error_set(err, GD_ERR_INPUT, "batch lanes %d (GD_BATCH_LANES or "
                            "gd_study_options.batch_lanes: 0, 1, 2, 4 or 8)", lanes);
    if ((size_t)snprintf(p->casefile, sizeof p->casefile, "%s", casefile) >= sizeof p->casefile)
        return gd_error_set(err, GD_ERR_INPUT, "%s: path too long", casefile);
    gd_report_settings_default(&p->settings);
    gd_status st = gd_study_load_models(casefile, &p->opt, &p->models, &p->n, &p->settings, err);
    if (st != GD_OK)
        return st;
    st = gd_casefile_load(casefile, &p->list, err);
    if (st == GD_OK)
        st = gd_sha256_file_hex(casefile, p->sha256, err);
    const size_t n = p->n;
    p->dup_of = calloc(n ? n : 1, sizeof *p->dup_of);
    p->middle = calloc(n ? n : 1, sizeof *p->middle);
    size_t n_blocks = 0;
    for (size_t m = 0; st == GD_OK && m < p->list.n_montecarlo; m++) {
        const size_t N = p->list.montecarlo[m].samples, b = gd_shard_mc_block(N);
        n_blocks += (N + b - 1) / b;
    }
    p->items = calloc(n + p->list.n_sweeps + n_blocks + 1, sizeof *p->items);
    p->mc = calloc(p->list.n_montecarlo + 1, sizeof *p->mc);
    for (size_t m = 0; st == GD_OK && p->mc != NULL && m < p->list.n_montecarlo; m++)
        st = gd_mc_plan_make(&p->list, m, &p->mc[m], err);
    if (st == GD_OK && (p->dup_of == NULL || p->middle == NULL || p->items == NULL ||
                        p->mc == NULL))
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", casefile);
    if (st != GD_OK) {
        gd_shard_plan_fini(p);
        return st;
    }
    gd_study_find_duplicates(p->models, n, p->dup_of);
    for (size_t i = 0; i < n; i++) {
        /* the study's middle case, as gd_study.c picks it */
        const char *study = p->models[i].spec.study;
        size_t count = 0, pos = 0;
        for (size_t j = 0; j < n; j++) {
            if (strcmp(p->models[j].spec.study, study) != 0)
                continue;
            pos += j < i;
            count++;
        }
        p->middle[i] = pos == count / 2;
        if (p->dup_of[i] < 0)
            p->items[p->n_items++] = (gd_shard_item){GD_SHARD_CASES, i, 0, 0};
    }
    for (size_t s = 0; s < p->list.n_sweeps; s++)
        p->items[p->n_items++] = (gd_shard_item){GD_SHARD_SWEEP, s, 0, 0};
    for (size_t m = 0; m < p->list.n_montecarlo; m++) {
        const size_t N = p->list.montecarlo[m].samples, b = gd_shard_mc_block(N);
        for (size_t first = 0; first < N; first += b)
            p->items[p->n_items++] =
                (gd_shard_item){GD_SHARD_MC, m, first, first + b <= N ? b : N - first};
    }
    return GD_OK;
}

void gd_shard_plan_fini(gd_shard_plan *p)
{
    for (size_t i = 0; p->models != NULL && i < p->n; i++)
        gd_model_fini(&p->models[i]);
    free(p->models);
    free(p->dup_of);
    free(p->middle);
    free(p->items);
    for (size_t m = 0; p->mc != NULL && m < p->list.n_montecarlo; m++)
        gd_mc_plan_free(p->mc[m]);
    free(p->mc);
    gd_case_list_fini(&p->list);
    memset(p, 0, sizeof *p);
}

gd_status gd_shard_write_common(const gd_shard_plan *p, const char *dir, gd_error *err)
{
    char path[GD_ATOMIC_PATH_MAX];
    gd_status st = gd_atomic_file_mkdirs(dir, err);
    if (st == GD_OK && (size_t)snprintf(path, sizeof path, "%s/case.ini", dir) >= sizeof path)
        st = gd_error_set(err, GD_ERR_IO, "'%s': path too long", dir);
    if (st == GD_OK)
        st = gd_study_copy_file(p->casefile, path, err);
    if (st == GD_OK)
        st = gd_study_write_cases(dir, p->models, p->n, err);
    if (st == GD_OK)
        st = gd_study_write_report_settings(dir, &p->settings, err);
    return st;
}

cJSON *gd_shard_provenance_head(const gd_shard_plan *p)
{
    gd_study_outcome o;
    memset(&o, 0, sizeof o);
    return gd_study_provenance_json(p->casefile, p->models, 0, NULL, NULL, NULL, NULL, NULL, &o);
}

/* ---- one item ----------------------------------------------------------- */

/* The first element of tree's array key, detached (NULL when absent). */
static cJSON *take_first(cJSON *tree, const char *key)
{
    cJSON *a = cJSON_GetObjectItemCaseSensitive(tree, key);
    return cJSON_IsArray(a) && cJSON_GetArraySize(a) > 0 ? cJSON_DetachItemFromArray(a, 0) : NULL;
}

/* Case i's entry of provenance.json: for a twin (first >= 0), with "same_as"
 * naming the case it was copied from, as the study writes it. */
static cJSON *provenance_entry(const gd_shard_plan *p, size_t i, long first,
                               const gd_pipeline_timing *t, const bool *ok, const gd_error *e,
                               const double *audit_s)
{
    gd_study_outcome o;
    memset(&o, 0, sizeof o);
    gd_model *w = malloc(2 * sizeof *w);
    if (w == NULL)
        return NULL;
    long dup[2] = {-1, 0};
    size_t n = 1;
    if (first >= 0) {
        w[0] = p->models[first];
        w[1] = p->models[i];
        n = 2;
    } else {
        w[0] = p->models[i];
    }
    cJSON *tree = gd_study_provenance_json(p->casefile, w, n, dup, t, ok, e, audit_s, &o);
    free(w);
    cJSON *cases = cJSON_GetObjectItemCaseSensitive(tree, "cases");
    cJSON *c = cJSON_IsArray(cases) ? cJSON_DetachItemFromArray(cases, (int)n - 1) : NULL;
    cJSON_Delete(tree);
    return c;
}

/* The audit entry of one case: {"case": its audit.json case, "checks": its
 * model checks (the part-2 slices and ISO checks of a case with tooth
 * modifications)}. */
static cJSON *audit_entry(const gd_audit_result *r)
{
    cJSON *a = gd_audit_json(r, 1);
    if (a == NULL)
        return NULL;
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add(o, "case", take_first(a, "cases"));
    cJSON *checks = cJSON_GetObjectItemCaseSensitive(a, "model_checks");
    cJSON *mine = cJSON_CreateArray();
    ok = ok && gd_json_add(o, "checks", mine);
    /* the first model check is the single-degree-of-freedom one, the same
     * on every run: gd_shard_assemble writes it once */
    for (int k = 1; ok && cJSON_IsArray(checks) && k < cJSON_GetArraySize(checks); k++)
        ok = gd_json_append(mine, cJSON_Duplicate(cJSON_GetArrayItem(checks, k), 1));
    cJSON_Delete(a);
    return gd_json_finish(o, ok);
}

static cJSON *cases_item(const gd_shard_plan *p, size_t k, const char *dir, gd_spectrum **ws,
                         bool *all_ok, gd_error *err)
{
    const size_t f = p->items[k].index;
    const gd_model *models = p->models;
    cJSON *frag = cJSON_CreateObject();
    cJSON *list = cJSON_CreateArray();
    bool good = gd_json_add_number(frag, "item", (double)k) &&
                gd_json_add(frag, "kind", cJSON_CreateString("cases")) &&
                gd_json_add(frag, "name", cJSON_CreateString(models[f].spec.id)) &&
                gd_json_add(frag, "cases", list);
    /* the first case solved and audited once for the whole group */
    gd_pipeline_timing tf;
    memset(&tf, 0, sizeof tf);
    gd_error ef;
    gd_error_init(&ef);
    const bool okf = gd_pipeline_run_case_ex(&models[f], dir, p->opt.window, ws,
                                             gd_study_extra_derived, NULL, &tf, &ef) == GD_OK;
    gd_audit_result ar;
    memset(&ar, 0, sizeof ar);
    gd_error aerr;
    gd_error_init(&aerr);
    gd_status ast = GD_ERR_INPUT;
    double audit_f = 0.0;
    if (okf) {
        const double t0 = gd_clock_seconds();
        ast = gd_audit_case_stream(&models[f], &ar, &aerr);
        audit_f = gd_clock_seconds() - t0;
    }
    for (size_t i = f; good && i < p->n; i++) {
        if (i != f && p->dup_of[i] != (long)f)
            continue;
        gd_pipeline_timing t[2] = {tf, tf};
        bool ok[2] = {okf, okf};
        gd_error e[2] = {ef, ef};
        double audit_s[2] = {audit_f, 0.0};
        const size_t me = i == f ? 0 : 1;
        if (i != f) {
            const double t0 = gd_clock_seconds();
            gd_error_init(&e[1]);
            if (okf) {
                ok[1] = gd_study_copy_case(dir, models[f].spec.id, &models[i], &e[1]) == GD_OK;
            } else {
                ok[1] = false;
                gd_error_set(&e[1], ef.status,
                             "the same operating point as case '%s', which failed: %s",
                             models[f].spec.id, ef.message);
            }
            t[1].solve_s = t[1].analysis_s = 0.0;
            t[1].write_s = gd_clock_seconds() - t0;
        }
        if (!ok[me]) {
            /* as the study: a failed case gets a folder of derived.json
             * alone, and its own error stays the one provenance.json names */
            gd_error derr;
            gd_error_init(&derr);
            *all_ok = false;
            (void)gd_study_write_failed_case(dir, &models[i], &derr);
        }
        cJSON *c = cJSON_CreateObject();
        good = gd_json_append(list, c) && gd_json_add_number(c, "index", (double)i) &&
               gd_json_add(c, "id", cJSON_CreateString(models[i].spec.id)) &&
               gd_json_add(c, "written", cJSON_CreateBool(ok[me]));
        /* provenance: the twin's entry needs its first case beside it */
        good = good && gd_json_add(c, "provenance",
                                   i == f ? provenance_entry(p, i, -1, t, ok, e, audit_s)
                                          : provenance_entry(p, i, (long)f, t, ok, e, audit_s));
        good = good && gd_json_add_number(c, "audit_s", audit_s[me]);
        if (ok[me] && ast == GD_OK) {
            gd_audit_result r = ar;
            snprintf(r.id, sizeof r.id, "%s", models[i].spec.id);
            good = good && gd_json_add(c, "audit", audit_entry(&r));
        } else if (ok[me]) {
            *all_ok = false;
            good = good && gd_json_add(c, "audit_failed", cJSON_CreateString(aerr.message));
        }
        if (good && ok[me] && p->middle[i] && p->list.n_sensitivity > 0) {
            gd_sensitivity_result sr;
            gd_error serr;
            gd_error_init(&serr);
            const double t0 = gd_clock_seconds();
            gd_status sst = gd_sensitivity_run_case(&p->list, models[i].spec.id, &sr, &serr);
            good = gd_json_add_number(c, "sensitivity_s", gd_clock_seconds() - t0);
            if (sst == GD_OK) {
                cJSON *s = gd_sensitivity_json(&sr, 1);
                good = good && gd_json_add(c, "sensitivity", take_first(s, "cases"));
                cJSON_Delete(s);
                gd_sensitivity_result_fini(&sr);
            } else {
                *all_ok = false;
                good = good &&
                       gd_json_add(c, "sensitivity_failed", cJSON_CreateString(serr.message));
            }
        }
    }
    if (!good)
        gd_error_set(err, GD_ERR_NOMEM, "%s: case '%s': out of memory", dir, models[f].spec.id);
    return gd_json_finish(frag, good);
}

static cJSON *sweep_item(const gd_shard_plan *p, size_t k, const char *dir, int jobs,
                         bool *all_ok, gd_error *err)
{
    const gd_sweep_spec *s = &p->list.sweeps[p->items[k].index];
    gd_case_list one = p->list; /* read only: the one sweep */
    one.sweeps = (gd_sweep_spec *)s;
    one.n_sweeps = 1;
    gd_sweep_outcome out;
    gd_error e;
    gd_error_init(&e);
    const bool ok = gd_sweep_run_all(&one, jobs, dir, NULL, NULL, &out, &e) == GD_OK;
    *all_ok = *all_ok && ok;
    cJSON *frag = cJSON_CreateObject();
    bool good = gd_json_add_number(frag, "item", (double)k) &&
                gd_json_add(frag, "kind", cJSON_CreateString("sweep")) &&
                gd_json_add(frag, "name", cJSON_CreateString(s->name)) &&
                gd_json_add(frag, "written", cJSON_CreateBool(ok)) &&
                gd_json_add_number(frag, "wall_s", out.wall_s);
    if (!ok)
        good = good && gd_json_add(frag, "error", cJSON_CreateString(e.message));
    if (!good)
        gd_error_set(err, GD_ERR_NOMEM, "%s: sweep '%s': out of memory", dir, s->name);
    return gd_json_finish(frag, good);
}

/* A block of samples: their rows, every number exact (gd_json.h), a
 * failed sample's outputs null; with save_responses their response.csv
 * staged in dir/.mc-<NAME>/ (gd_shard_assemble_montecarlo moves them). */
static cJSON *mc_item(const gd_shard_plan *p, size_t k, const char *dir, bool *all_ok,
                      gd_error *err)
{
    const gd_shard_item *it = &p->items[k];
    const gd_mc_spec *s = &p->list.montecarlo[it->index];
    const gd_mc_plan *plan = p->mc[it->index];
    const size_t n_in = gd_mc_plan_inputs(plan);
    char stage[GD_ATOMIC_PATH_MAX];
    gd_status st = GD_OK;
    gd_error e;
    gd_error_init(&e);
    if ((size_t)snprintf(stage, sizeof stage, "%s/.mc-%s", dir, s->name) >= sizeof stage)
        st = gd_error_set(&e, GD_ERR_IO, "'%s': path too long", dir);
    if (st == GD_OK && s->save_responses)
        st = gd_atomic_file_mkdirs(stage, &e);
    cJSON *frag = cJSON_CreateObject();
    cJSON *rows = cJSON_CreateArray();
    bool good = gd_json_add_number(frag, "item", (double)k) &&
                gd_json_add(frag, "kind", cJSON_CreateString("montecarlo")) &&
                gd_json_add(frag, "name", cJSON_CreateString(s->name)) &&
                gd_json_add_number(frag, "section", (double)it->index) &&
                gd_json_add_number(frag, "first", (double)it->first) &&
                gd_json_add_number(frag, "count", (double)it->count) &&
                gd_json_add(frag, "rows", rows);
    size_t failed = 0;
    /* The block's samples GD_MC_BLOCK_MAX at a time in the lanes of the
     * batched RK4 (gd_mc_solve_block, as gd_montecarlo_run solves them). */
    gd_mc_row rowv[GD_MC_BLOCK_MAX];
    gd_status stv[GD_MC_BLOCK_MAX];
    gd_error ev[GD_MC_BLOCK_MAX];
    size_t have = 0, at = 0;
    for (size_t i = it->first; good && st == GD_OK && i < it->first + it->count; i++) {
        if (at == have) {
            const size_t left = it->first + it->count - i;
            have = left < GD_MC_BLOCK_MAX ? left : GD_MC_BLOCK_MAX;
            at = 0;
            (void)gd_mc_solve_block(plan, i, have, s->save_responses ? stage : NULL,
                                    p->opt.batch_lanes, rowv, stv, ev);
        }
        const gd_mc_row row = rowv[at];
        st = stv[at];
        e = ev[at++];
        if (st != GD_OK)
            break;
        failed += !row.ok;
        cJSON *r = cJSON_CreateArray();
        good = gd_json_append(rows, r) && gd_json_append(r, cJSON_CreateNumber((double)i)) &&
               gd_json_append(r, cJSON_CreateBool(row.ok)) &&
               gd_json_append(r, cJSON_CreateString(row.periodicity)) &&
               gd_json_append(r, gd_json_number_array(row.input, n_in));
        cJSON *out = good ? cJSON_CreateArray() : NULL;
        good = good && gd_json_append(r, out);
        for (int q = 0; good && q < GD_MC_OUTPUTS; q++)
            good = gd_json_append(out, gd_json_number_or_null(row.output[q]));
    }
    good = good && gd_json_add_number(frag, "failed_samples", (double)failed) &&
           gd_json_add(frag, "written", cJSON_CreateBool(st == GD_OK));
    if (st != GD_OK) {
        *all_ok = false;
        good = good && gd_json_add(frag, "error", cJSON_CreateString(e.message));
    }
    if (!good)
        gd_error_set(err, GD_ERR_NOMEM, "%s: montecarlo '%s': out of memory", dir, s->name);
    return gd_json_finish(frag, good);
}

cJSON *gd_shard_item_run(const gd_shard_plan *p, size_t k, const char *dir, int jobs,
                         gd_spectrum **ws, bool *ok, gd_error *err)
{
    *ok = true;
    cJSON *frag = NULL;
    switch (p->items[k].kind) {
    case GD_SHARD_CASES: frag = cases_item(p, k, dir, ws, ok, err); break;
    case GD_SHARD_SWEEP: frag = sweep_item(p, k, dir, jobs, ok, err); break;
    case GD_SHARD_MC: frag = mc_item(p, k, dir, ok, err); break;
    }
    if (frag == NULL)
        *ok = false;
    return frag;
}

/* Every number of node as a raw node of its shortest exact text. */
static bool exact_numbers(cJSON *node)
{
    for (cJSON *c = node; c != NULL; c = c->next) {
        if (cJSON_IsNumber(c)) {
            char text[GD_JSON_NUMBER_MAX];
            gd_json_format_number(text, c->valuedouble);
            char *copy = malloc(strlen(text) + 1);
            if (copy == NULL)
                return false;
            strcpy(copy, text);
            c->type = cJSON_Raw;
            c->valuestring = copy;
        }
        if (c->child != NULL && !exact_numbers(c->child))
            return false;
    }
    return true;
}

char *gd_shard_fragment_text(const cJSON *frag)
{
    cJSON *copy = cJSON_Duplicate(frag, 1);
    char *text = copy != NULL && exact_numbers(copy) ? cJSON_PrintUnformatted(copy) : NULL;
    cJSON_Delete(copy);
    return text;
}

/* ---- the study-level files ---------------------------------------------- */

static double number_of(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : 0.0;
}

gd_status gd_shard_assemble(const char *dir, cJSON *const *fragments, size_t n_items,
                            size_t n_cases, bool has_sensitivity, const cJSON *prov_head,
                            gd_error *err)
{
    const cJSON **entry = calloc(n_cases ? n_cases : 1, sizeof *entry);
    if (entry == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", dir);
    for (size_t k = 0; k < n_items; k++) {
        const cJSON *cases = cJSON_GetObjectItemCaseSensitive(fragments[k], "cases");
        const cJSON *c;
        cJSON_ArrayForEach(c, cases) {
            const double i = number_of(c, "index");
            if (i >= 0.0 && i < (double)n_cases)
                entry[(size_t)i] = c;
        }
    }
    for (size_t i = 0; i < n_cases; i++)
        if (entry[i] == NULL) {
            free(entry);
            return gd_error_set(err, GD_ERR_INPUT, "%s: case %zu of %zu is in no item", dir,
                                i + 1, n_cases);
        }
    /* audit.json: the writer's own tree of no case, then every audited case */
    cJSON *audit = gd_audit_json(NULL, 0);
    cJSON *acases = cJSON_GetObjectItemCaseSensitive(audit, "cases");
    cJSON *checks = cJSON_GetObjectItemCaseSensitive(audit, "model_checks");
    bool good = acases != NULL && checks != NULL;
    for (size_t i = 0; good && i < n_cases; i++) {
        const cJSON *a = cJSON_GetObjectItemCaseSensitive(entry[i], "audit");
        if (a == NULL)
            continue;
        good = gd_json_append(acases,
                              cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(a, "case"), 1));
    }
    for (size_t i = 0; good && i < n_cases; i++) {
        const cJSON *a = cJSON_GetObjectItemCaseSensitive(entry[i], "audit");
        const cJSON *x;
        cJSON_ArrayForEach(x, cJSON_GetObjectItemCaseSensitive(a, "checks")) {
            if (good)
                good = gd_json_append(checks, cJSON_Duplicate(x, 1));
        }
    }
    gd_status st = gd_json_write_file_in(dir, "audit.json", gd_json_finish(audit, good), err);
    if (st == GD_OK && has_sensitivity) {
        cJSON *sens = gd_sensitivity_json(NULL, 0);
        cJSON *scases = cJSON_GetObjectItemCaseSensitive(sens, "cases");
        good = scases != NULL;
        for (size_t i = 0; good && i < n_cases; i++) {
            const cJSON *s = cJSON_GetObjectItemCaseSensitive(entry[i], "sensitivity");
            if (s != NULL)
                good = gd_json_append(scases, cJSON_Duplicate(s, 1));
        }
        st = gd_json_write_file_in(dir, "sensitivity.json", gd_json_finish(sens, good), err);
    }
    if (st == GD_OK) {
        /* provenance.json: the head's input, this date, the cases in case
         * order, and as timings the sums over the items (CPU seconds of
         * whichever processes ran them, not a wall time) */
        cJSON *prov = cJSON_Duplicate(prov_head, 1);
        char date[32];
        time_t now = time(NULL);
        struct tm tm;
        gmtime_r(&now, &tm);
        strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
        good = prov != NULL && cJSON_ReplaceItemInObjectCaseSensitive(
                                   prov, "date_utc", cJSON_CreateString(date));
        cJSON *pc = cJSON_CreateArray();
        double sum[5] = {0};
        for (size_t i = 0; good && i < n_cases; i++) {
            const cJSON *e = cJSON_GetObjectItemCaseSensitive(entry[i], "provenance");
            good = gd_json_append(pc, cJSON_Duplicate(e, 1));
            sum[0] += number_of(e, "solve_s");
            sum[1] += number_of(e, "analysis_s");
            sum[2] += number_of(e, "write_s");
            sum[3] += number_of(entry[i], "audit_s");
            sum[4] += number_of(entry[i], "sensitivity_s");
        }
        good = good && cJSON_ReplaceItemInObjectCaseSensitive(prov, "cases", pc);
        if (!good && pc != NULL && prov != NULL && cJSON_GetObjectItemCaseSensitive(prov, "cases") != pc)
            cJSON_Delete(pc);
        cJSON *tm_ = cJSON_CreateObject();
        static const char *const names[5] = {"solve_s", "analysis_s", "write_s", "audit_s",
                                             "sensitivity_s"};
        for (int q = 0; q < 5; q++)
            good = good && gd_json_add_number(tm_, names[q], sum[q]);
        good = good && cJSON_ReplaceItemInObjectCaseSensitive(prov, "timings", tm_);
        st = gd_json_write_file_in(dir, "provenance.json", gd_json_finish(prov, good), err);
    }
    free(entry);
    return st;
}

/* ---- a shard ------------------------------------------------------------ */

typedef struct {
    const gd_shard_plan *p;
    const char *dir;
    const size_t *owned;      /* item numbers */
    size_t n_owned;
    cJSON **frag;             /* [n_owned] */
    bool *ok;
    gd_error *err;
    gd_spectrum **ws;         /* one per worker */
    gd_shard_progress_fn progress;
    void *user;
    size_t done;
    double t0;
    gd_shard_outcome *out;
    size_t base;              /* the loop's item j is owned[base + j] */
} shard_loop;

static void shard_work(size_t jj, int worker, void *ctx)
{
    shard_loop *l = ctx;
    const size_t j = l->base + jj;
    gd_error_init(&l->err[j]);
    l->frag[j] = gd_shard_item_run(l->p, l->owned[j], l->dir, 1, &l->ws[worker], &l->ok[j],
                                   &l->err[j]);
}

/* The first failure an item's fragment names, for the progress line. */
static const char *fragment_failure(const cJSON *frag)
{
    static const char *const keys[] = {"audit_failed", "sensitivity_failed"};
    const cJSON *err = cJSON_GetObjectItemCaseSensitive(frag, "error");
    if (cJSON_IsString(err))
        return err->valuestring;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(frag, "cases")) {
        if (!cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(c, "written"))) {
            const cJSON *pe = cJSON_GetObjectItemCaseSensitive(
                cJSON_GetObjectItemCaseSensitive(c, "provenance"), "error");
            return cJSON_IsString(pe) ? pe->valuestring : "not written";
        }
        for (size_t q = 0; q < 2; q++) {
            const cJSON *m = cJSON_GetObjectItemCaseSensitive(c, keys[q]);
            if (cJSON_IsString(m))
                return m->valuestring;
        }
    }
    return NULL;
}

static void shard_done(size_t jj, void *ctx)
{
    shard_loop *l = ctx;
    const size_t j = l->base + jj;
    l->done++;
    if (!l->ok[j])
        l->out->failed++;
    if (l->progress == NULL)
        return;
    const gd_shard_item *it = &l->p->items[l->owned[j]];
    const char *kind = it->kind == GD_SHARD_SWEEP ? "sweep"
                       : it->kind == GD_SHARD_MC  ? "montecarlo"
                                                  : "case";
    const char *name = it->kind == GD_SHARD_SWEEP ? l->p->list.sweeps[it->index].name
                       : it->kind == GD_SHARD_MC  ? l->p->list.montecarlo[it->index].name
                                                  : l->p->models[it->index].spec.id;
    const char *why = l->ok[j] ? NULL : l->frag[j] == NULL ? l->err[j].message
                                                         : fragment_failure(l->frag[j]);
    gd_shard_event ev = {l->owned[j], l->done, l->n_owned, name, kind, l->ok[j],
                         why, gd_clock_seconds() - l->t0};
    l->progress(&ev, l->user);
}

gd_status gd_shard_run(const char *casefile, const gd_study_options *opt, int shard,
                       int shards, const char *dir, gd_shard_progress_fn progress, void *user,
                       gd_shard_outcome *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    const double t0 = gd_clock_seconds();
    if (shards < 1 || shards > GD_SHARD_MAX || shard < 0 || shard >= shards)
        return gd_error_set(err, GD_ERR_INPUT, "shard %d of %d: must be 0 <= K < N <= %d",
                            shard, shards, GD_SHARD_MAX);
    gd_shard_plan p;
    gd_status st = gd_shard_plan_make(casefile, opt, &p, err);
    if (st != GD_OK)
        return st;
    out->items = p.n_items;
    char path[GD_ATOMIC_PATH_MAX];
    if ((size_t)snprintf(path, sizeof path, "%s/shard.json", dir) >= sizeof path)
        st = gd_error_set(err, GD_ERR_IO, "'%s': path too long", dir);
    /* an older shard.json would make an unfinished rerun look complete */
    if (st == GD_OK && unlink(path) != 0 && errno != ENOENT)
        st = gd_error_set(err, GD_ERR_IO, "%s: cannot remove: %s", path, strerror(errno));
    if (st == GD_OK)
        st = gd_shard_write_common(&p, dir, err);
    if (st != GD_OK) {
        gd_shard_plan_fini(&p);
        return st;
    }
    const int jobs = p.opt.jobs > 1 ? p.opt.jobs : 1;
    size_t *owned = calloc(p.n_items + 1, sizeof *owned);
    size_t n_owned = 0, n_case_items = 0, n_sweep_items = 0;
    for (size_t k = 0; owned != NULL && k < p.n_items; k++)
        if (k % (size_t)shards == (size_t)shard) {
            owned[n_owned++] = k;
            n_case_items += p.items[k].kind == GD_SHARD_CASES;
            n_sweep_items += p.items[k].kind == GD_SHARD_SWEEP;
        }
    out->owned = n_owned;
    shard_loop l = {&p, dir, owned, n_owned, calloc(n_owned + 1, sizeof(cJSON *)),
                    calloc(n_owned + 1, sizeof(bool)), calloc(n_owned + 1, sizeof(gd_error)),
                    calloc((size_t)jobs, sizeof(gd_spectrum *)), progress, user, 0, t0, out,
                    0};
    if (owned == NULL || l.frag == NULL || l.ok == NULL || l.err == NULL || l.ws == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory: nothing solved", dir);
    } else {
        /* the case items (they come first) on the threads; then each
         * sweep with its directions on the threads; then the Monte Carlo
         * blocks on the threads */
        const gd_parallel_loop loop = {NULL, shard_work, shard_done, &l};
        st = gd_parallel_run(n_case_items, jobs, &loop, err);
        const size_t sweeps_end = n_case_items + n_sweep_items;
        for (size_t j = n_case_items; st == GD_OK && j < sweeps_end; j++) {
            gd_error_init(&l.err[j]);
            l.frag[j] = gd_shard_item_run(&p, owned[j], dir, jobs, &l.ws[0], &l.ok[j], &l.err[j]);
            shard_done(j, &l);
        }
        l.base = sweeps_end;
        if (st == GD_OK)
            st = gd_parallel_run(n_owned - sweeps_end, jobs, &loop, err);
    }
    for (int w = 0; l.ws != NULL && w < jobs; w++)
        gd_spectrum_free(l.ws[w]);
    if (st == GD_OK) {
        cJSON *root = cJSON_CreateObject();
        cJSON *items = cJSON_CreateArray();
        bool good = gd_json_add(root, "geardyn_version", cJSON_CreateString(GD_VERSION)) &&
                    gd_json_add(root, "case_file_sha256", cJSON_CreateString(p.sha256)) &&
                    gd_json_add_number(root, "shard", shard) &&
                    gd_json_add_number(root, "shards", shards) &&
                    gd_json_add_number(root, "items", (double)p.n_items) &&
                    gd_json_add_number(root, "cases", (double)p.n) &&
                    gd_json_add_number(root, "montecarlo", (double)p.list.n_montecarlo) &&
                    gd_json_add(root, "has_sensitivity",
                                cJSON_CreateBool(p.list.n_sensitivity > 0)) &&
                    gd_json_add(root, "provenance_head", gd_shard_provenance_head(&p)) &&
                    gd_json_add(root, "owned", items);
        for (size_t j = 0; good && j < n_owned; j++) {
            good = l.frag[j] != NULL && gd_json_append(items, l.frag[j]);
            l.frag[j] = NULL;
        }
        st = gd_json_write_file_in(dir, "shard.json", gd_json_finish(root, good), err);
    }
    for (size_t j = 0; l.frag != NULL && j < n_owned; j++)
        cJSON_Delete(l.frag[j]);
    free(l.frag);
    free(l.ok);
    free(l.err);
    free(l.ws);
    free(owned);
    gd_shard_plan_fini(&p);
    out->wall_s = gd_clock_seconds() - t0;
    return st;
}
