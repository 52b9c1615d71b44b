/* gdr_mc_results.c — reads a Monte Carlo folder (gdr_mc_results.h):
 * statistics.json with cJSON first (it names the drawn inputs), then
 * samples.csv line by line (getline, fields split at commas: no field of
 * the file holds one), its header checked against those inputs. Numbers
 * are read with strtod, which gives back the writer's %.17g values bit for
 * bit.
 *
 * samples.csv must hold one row per sample (statistics.json's "samples",
 * the failed ones included) and end every line: a file cut short is
 * refused at the line or by its count.
 *
 * Not here: params.json (the chapter names the base case by the folder),
 * the per-sample response files, and any statistic: the figures draw the
 * rows, the chapter prints statistics.json.
 */
#define _POSIX_C_SOURCE 200809L /* getline */

#include "gdr_mc_results.h"

#include <assert.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "gd_json.h"
#include "gdr_folder_find.h"
#include "gdr_json_read.h"

const int gdr_mc_quantile_percent[GDR_MC_QUANTILES] = {1, 5, 50, 95, 99};

static const struct {
    const char *key, *unit, *name;
} outputs[GDR_MC_OUTPUTS] = {
    {"dynamic_factor", "", "dynamic factor"},
    {"F_n_max_N", "N", "largest mesh force"},
    {"delta_rms_m", "m", "rms of the mesh deflection"},
    {"delta_p2p_m", "m", "peak-to-peak of the mesh deflection"},
    {"contact_loss_time_fraction", "", "contact-loss time share"},
    {"backside_time_fraction", "", "back-side contact time share"},
};

const char *gdr_mc_output_key(gdr_mc_output o)
{
    return (unsigned)o < GDR_MC_OUTPUTS ? outputs[o].key : "";
}

const char *gdr_mc_output_unit(gdr_mc_output o)
{
    return (unsigned)o < GDR_MC_OUTPUTS ? outputs[o].unit : "";
}

const char *gdr_mc_output_name(gdr_mc_output o)
{
    return (unsigned)o < GDR_MC_OUTPUTS ? outputs[o].name : "";
}

const char *gdr_mc_key_unit(const char *key, size_t *stem)
{
    /* longest suffixes first where one ends another ("_N_s_per_m", "_N") */
    static const struct {
        const char *suffix, *unit;
    } u[] = {{"_deg", "°"},         {"_rpm", "rpm"},      {"_N_s_per_m", "N·s/m"},
             {"_N_per_m", "N/m"},   {"_N_m", "N·m"},      {"_kg_per_m3", "kg/m³"},
             {"_kg_m2", "kg·m²"},   {"_kg", "kg"},        {"_mm", "mm"},
             {"_um", "µm"},         {"_Hz", "Hz"},        {"_percent", "%"},
             {"_N", "N"},           {"_m", "m"},          {"_s", "s"}};
    size_t kl = strlen(key);
    for (size_t i = 0; i < sizeof u / sizeof u[0]; ++i) {
        size_t sl = strlen(u[i].suffix);
        if (kl > sl && strcmp(key + kl - sl, u[i].suffix) == 0) {
            if (stem)
                *stem = kl - sl;
            return u[i].unit;
        }
    }
    if (stem)
        *stem = kl;
    return "";
}

/* ---- statistics.json ------------------------------------------------- */

static gd_status json_str(const char *path, const cJSON *o, const char *key, const char *where,
                          char *out, size_t n, gd_error *err)
{
    const char *v = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, key));
    if (v == NULL)
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s%s\": missing or not a string", path,
                            where, key);
    if (strlen(v) >= n || v[0] == '\0')
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s%s\": empty or longer than %zu bytes",
                            path, where, key, n - 1);
    snprintf(out, n, "%s", v);
    return GD_OK;
}

/* "ci": [lo, hi], each a number or null (an interval the sample is too
 * small for); lo <= hi when both are numbers. */
static gd_status json_ci(const char *path, const cJSON *o, const char *where, double *lo,
                         double *hi, gd_error *err)
{
    const cJSON *ci = cJSON_GetObjectItemCaseSensitive(o, "ci");
    double v[2] = {NAN, NAN};
    bool ok = cJSON_IsArray(ci) && cJSON_GetArraySize(ci) == 2;
    for (int k = 0; k < 2 && ok; ++k) {
        const cJSON *e = cJSON_GetArrayItem(ci, k);
        if (cJSON_IsNumber(e) && isfinite(e->valuedouble))
            v[k] = e->valuedouble;
        else if (!cJSON_IsNull(e))
            ok = false;
    }
    if (ok && isfinite(v[0]) && isfinite(v[1]) && v[0] > v[1])
        ok = false;
    if (!ok)
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"%sci\": not [lo, hi] with lo <= hi",
                            path, where);
    *lo = v[0];
    *hi = v[1];
    return GD_OK;
}

static gd_status read_inputs(const char *path, const cJSON *j, gdr_mc *m, gd_error *err)
{
    const cJSON *in = cJSON_GetObjectItemCaseSensitive(j, "inputs");
    if (!cJSON_IsArray(in))
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"inputs\": missing or not a list", path);
    int n = cJSON_GetArraySize(in);
    if (n < 1 || n > GDR_MC_INPUTS_MAX)
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"inputs\": %d inputs, not 1 to %d", path,
                            n, GDR_MC_INPUTS_MAX);
    gd_status st = GD_OK;
    for (int i = 0; i < n && st == GD_OK; ++i) {
        const cJSON *e = cJSON_GetArrayItem(in, i);
        gdr_mc_input *q = &m->inputs[i];
        char where[48];
        snprintf(where, sizeof where, "inputs.%d.", i);
        st = json_str(path, e, "key", where, q->key, sizeof q->key, err);
        if (st == GD_OK)
            st = json_str(path, e, "distribution", where, q->distribution,
                          sizeof q->distribution, err);
        const cJSON *par = cJSON_GetObjectItemCaseSensitive(e, "parameters");
        if (st == GD_OK && (!cJSON_IsArray(par) || cJSON_GetArraySize(par) > GDR_MC_PARAMS_MAX))
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%sparameters\": not a list of at most "
                                                 "%d numbers",
                              path, where, GDR_MC_PARAMS_MAX);
        for (int k = 0; st == GD_OK && k < cJSON_GetArraySize(par); ++k) {
            const cJSON *p = cJSON_GetArrayItem(par, k);
            if (!cJSON_IsNumber(p) || !isfinite(p->valuedouble))
                st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%sparameters.%d\": not a number",
                                  path, where, k);
            else
                q->parameters[q->n_parameters++] = p->valuedouble;
        }
        for (int k = 0; st == GD_OK && k < i; ++k)
            if (strcmp(m->inputs[k].key, q->key) == 0)
                st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%skey\": \"%s\" listed twice", path,
                                  where, q->key);
        if (st == GD_OK)
            m->n_inputs++;
    }
    return st;
}

static gd_status read_outputs(const char *path, const cJSON *j, gdr_mc *m, gd_error *err)
{
    const cJSON *out = cJSON_GetObjectItemCaseSensitive(j, "outputs");
    if (!cJSON_IsObject(out))
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"outputs\": missing or not an object",
                            path);
    gd_status st = GD_OK;
    for (int o = 0; o < GDR_MC_OUTPUTS && st == GD_OK; ++o) {
        const cJSON *e = cJSON_GetObjectItemCaseSensitive(out, outputs[o].key);
        if (e == NULL)
            continue; /* an output the library did not summarise: no row */
        gdr_mc_stats *s = &m->out[o];
        char where[160];
        snprintf(where, sizeof where, "outputs.%s.", outputs[o].key);
        s->count = NAN;
        if (cJSON_GetObjectItemCaseSensitive(e, "count") != NULL)
            st = gdr_json_number(path, e, "count", where, false, &s->count, err);
        /* null: no sample gave a value (every one failed) */
        if (st == GD_OK)
            st = gdr_json_number(path, e, "mean", where, true, &s->mean, err);
        if (st == GD_OK)
            st = gdr_json_number(path, e, "sd", where, true, &s->sd, err);
        if (st == GD_OK)
            st = gdr_json_number(path, e, "min", where, true, &s->min, err);
        if (st == GD_OK)
            st = gdr_json_number(path, e, "max", where, true, &s->max, err);
        const cJSON *qs = cJSON_GetObjectItemCaseSensitive(e, "quantiles");
        if (st == GD_OK && !cJSON_IsObject(qs))
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%squantiles\": missing or not an "
                                                 "object",
                              path, where);
        for (int k = 0; k < GDR_MC_QUANTILES && st == GD_OK; ++k) {
            char pk[8], qw[200];
            snprintf(pk, sizeof pk, "%d", gdr_mc_quantile_percent[k]);
            snprintf(qw, sizeof qw, "%squantiles.%s.", where, pk);
            const cJSON *q = cJSON_GetObjectItemCaseSensitive(qs, pk);
            if (!cJSON_IsObject(q)) {
                st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%squantiles.%s\": missing or not "
                                                     "an object",
                                  path, where, pk);
                break;
            }
            st = gdr_json_number(path, q, "value", qw, true, &s->q[k].value, err);
            if (st == GD_OK)
                st = json_ci(path, q, qw, &s->q[k].ci_lo, &s->q[k].ci_hi, err);
        }
        s->present = st == GD_OK;
    }
    return st;
}

static gd_status read_probabilities(const char *path, const cJSON *j, gdr_mc *m, gd_error *err)
{
    const cJSON *pr = cJSON_GetObjectItemCaseSensitive(j, "probabilities");
    if (!cJSON_IsObject(pr))
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"probabilities\": missing or not an "
                                               "object",
                            path);
    gd_status st = GD_OK;
    const cJSON *e;
    cJSON_ArrayForEach(e, pr)
    {
        if (m->n_probabilities == GDR_MC_PROBS_MAX) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"probabilities\": more than %d", path,
                              GDR_MC_PROBS_MAX);
            break;
        }
        gdr_mc_probability *p = &m->probabilities[m->n_probabilities];
        if (e->string == NULL || strlen(e->string) >= sizeof p->key || e->string[0] == '\0') {
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"probabilities\": a name empty or "
                                                 "longer than %zu bytes",
                              path, sizeof p->key - 1);
            break;
        }
        snprintf(p->key, sizeof p->key, "%s", e->string);
        char where[GDR_MC_KEY_MAX + 32];
        snprintf(where, sizeof where, "probabilities.%s.", p->key);
        st = gdr_json_number(path, e, "count", where, false, &p->count, err);
        if (st == GD_OK)
            st = gdr_json_number(path, e, "p", where, true, &p->p, err);
        p->samples = p->limit = NAN;
        if (st == GD_OK && cJSON_GetObjectItemCaseSensitive(e, "samples") != NULL)
            st = gdr_json_number(path, e, "samples", where, false, &p->samples, err);
        if (st == GD_OK && cJSON_GetObjectItemCaseSensitive(e, "limit") != NULL &&
            !cJSON_IsBool(cJSON_GetObjectItemCaseSensitive(e, "limit")))
            st = gdr_json_number(path, e, "limit", where, true, &p->limit, err);
        if (st == GD_OK && !isnan(p->p) && !(p->p >= 0.0 && p->p <= 1.0))
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%sp\": %.17g is not in [0, 1]", path,
                              where, p->p);
        if (st == GD_OK)
            st = json_ci(path, e, where, &p->ci_lo, &p->ci_hi, err);
        if (st != GD_OK)
            break;
        m->n_probabilities++;
    }
    return st;
}

static gd_status read_correlations(const char *path, const cJSON *j, gdr_mc *m, gd_error *err)
{
    for (size_t i = 0; i < GDR_MC_INPUTS_MAX; ++i)
        for (int o = 0; o < GDR_MC_OUTPUTS; ++o)
            m->rho[i][o] = NAN;
    const cJSON *rc = cJSON_GetObjectItemCaseSensitive(j, "rank_correlations");
    if (!cJSON_IsObject(rc))
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"rank_correlations\": missing or not an "
                                               "object",
                            path);
    gd_status st = GD_OK;
    for (size_t i = 0; i < m->n_inputs && st == GD_OK; ++i) {
        const cJSON *e = cJSON_GetObjectItemCaseSensitive(rc, m->inputs[i].key);
        if (e == NULL)
            continue;
        char where[GDR_MC_KEY_MAX + 32];
        snprintf(where, sizeof where, "rank_correlations.%s.", m->inputs[i].key);
        if (!cJSON_IsObject(e)) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"rank_correlations.%s\": not an object",
                              path, m->inputs[i].key);
            break;
        }
        for (int o = 0; o < GDR_MC_OUTPUTS && st == GD_OK; ++o) {
            if (cJSON_GetObjectItemCaseSensitive(e, outputs[o].key) == NULL)
                continue;
            st = gdr_json_number(path, e, outputs[o].key, where, true, &m->rho[i][o], err);
            if (st == GD_OK && fabs(m->rho[i][o]) > 1.0)
                st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s%s\": %.17g is not in [-1, 1]",
                                  path, where, outputs[o].key, m->rho[i][o]);
        }
    }
    return st;
}

static gd_status read_statistics(gdr_mc *m, gd_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/statistics.json", m->dir);
    cJSON *j = NULL;
    gd_status st = gd_json_read_file(path, &j, err);
    if (st == GD_OK && !cJSON_IsObject(j))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: not a JSON object", path);
    double v = 0.0;
    if (st == GD_OK)
        st = gdr_json_number(path, j, "samples", "", false, &v, err);
    if (st == GD_OK && !(v >= 1.0 && v == floor(v) && v <= 1e15))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"samples\": %.17g is not a whole number "
                                             ">= 1",
                          path, v);
    m->samples = (size_t)v;
    if (st == GD_OK)
        st = gdr_json_number(path, j, "seed", "", false, &m->seed, err);
    if (st == GD_OK && !(m->seed >= 0.0 && m->seed == floor(m->seed)))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"seed\": %.17g is not a whole number >= 0",
                          path, m->seed);
    m->failed = NAN;
    if (st == GD_OK && cJSON_GetObjectItemCaseSensitive(j, "failed") != NULL)
        st = gdr_json_number(path, j, "failed", "", false, &m->failed, err);
    if (st == GD_OK)
        st = json_str(path, j, "design", "", m->design, sizeof m->design, err);
    if (st == GD_OK)
        st = gdr_json_number(path, j, "confidence", "", false, &m->confidence, err);
    if (st == GD_OK && !(m->confidence > 0.0 && m->confidence < 1.0))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"confidence\": %.17g is not in (0, 1)", path,
                          m->confidence);
    if (st == GD_OK)
        st = read_inputs(path, j, m, err);
    if (st == GD_OK)
        st = read_outputs(path, j, m, err);
    if (st == GD_OK)
        st = read_probabilities(path, j, m, err);
    if (st == GD_OK)
        st = read_correlations(path, j, m, err);
    cJSON_Delete(j);
    return st;
}

/* ---- samples.csv ------------------------------------------------------- */

static gd_status grow(gdr_mc *m, size_t *cap, gd_error *err)
{
    size_t nc = *cap ? 2 * *cap : 256;
    double *a = realloc(m->input_value, nc * m->n_inputs * sizeof *a);
    if (a != NULL)
        m->input_value = a;
    double *b = a ? realloc(m->output_value, nc * GDR_MC_OUTPUTS * sizeof *b) : NULL;
    if (b != NULL)
        m->output_value = b;
    if (a == NULL || b == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "samples.csv: out of memory for %zu rows", nc);
    *cap = nc;
    return GD_OK;
}

/* A field of line `line` as a finite number; with nan_ok an empty field
 * or "nan" (an output of a sample that did not solve) gives NaN. */
static gd_status parse_number(const char *path, size_t line, const char *field, const char *name,
                              bool nan_ok, double *v, gd_error *err)
{
    if (nan_ok && (field[0] == '\0' || strcmp(field, "nan") == 0 || strcmp(field, "NaN") == 0)) {
        *v = NAN;
        return GD_OK;
    }
    char *end = NULL;
    errno = 0;
    *v = strtod(field, &end);
    if (end == field || *end != '\0' || !isfinite(*v))
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: %s is not a finite number: \"%s\"", path,
                            line, name, field);
    return GD_OK;
}

static gd_status read_samples(gdr_mc *m, gd_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/samples.csv", m->dir);
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    /* the header statistics.json implies */
    size_t hlen = sizeof "sample" + sizeof ",periodicity";
    for (size_t i = 0; i < m->n_inputs; ++i)
        hlen += strlen(m->inputs[i].key) + 1;
    for (int o = 0; o < GDR_MC_OUTPUTS; ++o)
        hlen += strlen(outputs[o].key) + 1;
    char *header = malloc(hlen);
    char *line = NULL;
    size_t cap = 0, rows_cap = 0, lineno = 1;
    const size_t ncol = 1 + m->n_inputs + GDR_MC_OUTPUTS + 1;
    char **field = malloc(ncol * sizeof *field);
    gd_status st = GD_OK;
    if (header == NULL || field == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    strcpy(header, "sample");
    for (size_t i = 0; i < m->n_inputs; ++i) {
        strcat(header, ",");
        strcat(header, m->inputs[i].key);
    }
    for (int o = 0; o < GDR_MC_OUTPUTS; ++o) {
        strcat(header, ",");
        strcat(header, outputs[o].key);
    }
    strcat(header, ",periodicity");
    ssize_t n = getline(&line, &cap, fp);
    if (n > 0 && line[n - 1] == '\n')
        line[--n] = '\0';
    if (n > 0 && line[n - 1] == '\r')
        line[--n] = '\0';
    if (n < 0 || strcmp(line, header) != 0) {
        st = gd_error_set(err, GD_ERR_INPUT, "%s:1: the header is not \"%s\" (statistics.json's "
                                             "inputs in order)",
                          path, header);
        goto done;
    }
    double prev = -1.0;
    while ((n = getline(&line, &cap, fp)) >= 0) {
        lineno++;
        /* a line without its end: the file was cut short (its last field
         * may have lost characters and still parse) */
        if (n == 0 || line[n - 1] != '\n') {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: the line has no end (the file is cut "
                                                 "short)",
                              path, lineno);
            break;
        }
        line[--n] = '\0';
        if (n > 0 && line[n - 1] == '\r')
            line[--n] = '\0';
        size_t nf = 0;
        char *p = line;
        for (;;) {
            if (nf == ncol) {
                nf++; /* one too many */
                break;
            }
            field[nf++] = p;
            char *c = strchr(p, ',');
            if (c == NULL)
                break;
            *c = '\0';
            p = c + 1;
        }
        if (nf != ncol) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: expected %zu columns", path, lineno,
                              ncol);
            break;
        }
        double sample = 0.0;
        st = parse_number(path, lineno, field[0], "sample", false, &sample, err);
        if (st == GD_OK && !(sample >= 0.0 && sample == floor(sample) && sample > prev))
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: sample %s is not a whole number above "
                                                 "the row before's",
                              path, lineno, field[0]);
        if (st == GD_OK && m->rows == rows_cap)
            st = grow(m, &rows_cap, err);
        for (size_t i = 0; i < m->n_inputs && st == GD_OK; ++i)
            st = parse_number(path, lineno, field[1 + i], m->inputs[i].key, false,
                              &m->input_value[m->rows * m->n_inputs + i], err);
        for (int o = 0; o < GDR_MC_OUTPUTS && st == GD_OK; ++o)
            st = parse_number(path, lineno, field[1 + m->n_inputs + (size_t)o], outputs[o].key,
                              true, &m->output_value[m->rows * GDR_MC_OUTPUTS + (size_t)o], err);
        if (st != GD_OK)
            break;
        prev = sample;
        m->rows++;
    }
    if (st == GD_OK && ferror(fp))
        st = gd_error_set(err, GD_ERR_IO, "%s:%zu: read failed", path, lineno + 1);
    if (st == GD_OK && m->rows == 0)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: no data rows", path);
    /* one row per sample, the failed ones too (gd_montecarlo_output.c) */
    if (st == GD_OK && m->rows != m->samples)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: %zu data rows, expected statistics.json's "
                                             "\"samples\" %zu (one row per sample)",
                          path, m->rows, m->samples);
done:
    fclose(fp);
    free(line);
    free(header);
    free(field);
    return st;
}

/* ---- the folder --------------------------------------------------------- */

void gdr_mc_fini(gdr_mc *m)
{
    if (m == NULL)
        return;
    free(m->input_value);
    free(m->output_value);
    memset(m, 0, sizeof *m);
}

gd_status gdr_mc_load(const char *dir, gdr_mc *out, gd_error *err)
{
    assert(dir != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    gd_status st = gdr_folder_path_and_name(dir, out->dir, sizeof out->dir, out->name,
                                            sizeof out->name, "study", err);
    if (st != GD_OK)
        return st;
    st = read_statistics(out, err);
    if (st == GD_OK)
        st = read_samples(out, err);
    if (st != GD_OK)
        gdr_mc_fini(out);
    return st;
}

const gdr_mc_probability *gdr_mc_probability_find(const gdr_mc *m, const char *key)
{
    for (size_t i = 0; i < m->n_probabilities; ++i)
        if (strcmp(m->probabilities[i].key, key) == 0)
            return &m->probabilities[i];
    return NULL;
}

int gdr_mc_most_influential(const gdr_mc *m, gdr_mc_output o)
{
    int best = -1;
    for (size_t i = 0; i < m->n_inputs; ++i)
        if (isfinite(m->rho[i][o]) && (best < 0 || fabs(m->rho[i][o]) > fabs(m->rho[best][o])))
            best = (int)i;
    return best;
}

/* ---- finding the studies ------------------------------------------------ */

_Static_assert(GDR_MC_NAME_MAX == GDR_FOLDER_NAME_MAX, "the names are gdr_folders_with_file's");

gd_status gdr_mc_find(const char *results_dir, gdr_mc_names *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    return gdr_folders_with_file(results_dir, "statistics.json", &out->names, &out->count, err);
}

void gdr_mc_names_fini(gdr_mc_names *n)
{
    if (n == NULL)
        return;
    free(n->names);
    memset(n, 0, sizeof *n);
}
