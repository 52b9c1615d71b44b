/* gdr_results.c — reads a results folder back (gdr_results.h): the case
 * file is loaded and every case resolved again (gd_casefile_load,
 * gd_model_resolve, gd_modes_compute: no solve), then each case folder's
 * response.csv, summary.json, spectrum.csv and modes.json are parsed. The
 * CSV files are parsed with strtod, which reads back the %.17g numbers the
 * writers print exactly, so a statistic recomputed here equals the one on
 * disk bit for bit. params.json must exist but is not parsed: the model
 * resolved from case.ini is the one the solver used.
 *
 * A case that provenance.json marks "written": false is loaded as failed
 * (model only, and the message): the study went on without it.
 *
 * Not here: any check that the folder was written from this case.ini
 * beyond the case ids and the row counts (provenance.json carries the
 * input's hash for that).
 */
#include "gdr_results.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#define RESPONSE_HEADER \
    "t_s,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,theta_g_rad,delta_m,k_N_per_m,F_n_N,F_y_N,F_z_N"
#define SPECTRUM_HEADER                                                                     \
    "frequency_Hz,order,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,theta_g_rad,delta_m,k_N_per_m," \
    "F_n_N,F_y_N,F_z_N"
#define CSV_COLUMNS (1 + GD_SIGNAL_COUNT) /* response: t + signals */
#define SPECTRUM_COLUMNS (2 + GD_SIGNAL_COUNT)

/* Whole file into a NUL-terminated buffer (caller frees). missing_ok: a
 * missing file gives *text = NULL and GD_OK. */
static gd_status read_text(const char *path, bool missing_ok, char **text, size_t *len,
                           gd_error *err)
{
    *text = NULL;
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        if (missing_ok && errno == ENOENT)
            return GD_OK;
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    }
    gd_status st = GD_OK;
    char *buf = NULL;
    long n = -1;
    if (fseek(fp, 0, SEEK_END) == 0)
        n = ftell(fp);
    if (n < 0 || fseek(fp, 0, SEEK_SET) != 0) {
        st = gd_error_set(err, GD_ERR_IO, "%s: cannot determine its size", path);
        goto done;
    }
    buf = malloc((size_t)n + 1u);
    if (buf == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for %ld bytes", path, n);
        goto done;
    }
    if (fread(buf, 1, (size_t)n, fp) != (size_t)n) {
        st = gd_error_set(err, GD_ERR_IO, "%s: read failed", path);
        free(buf);
        buf = NULL;
        goto done;
    }
    buf[n] = '\0';
    *text = buf;
    if (len)
        *len = (size_t)n;
done:
    fclose(fp);
    return st;
}

static gd_status read_json(const char *path, bool missing_ok, cJSON **out, gd_error *err)
{
    *out = NULL;
    char *text = NULL;
    gd_status st = read_text(path, missing_ok, &text, NULL, err);
    if (st != GD_OK || text == NULL)
        return st;
    *out = cJSON_Parse(text);
    if (*out == NULL) {
        const char *at = cJSON_GetErrorPtr();
        long off = (at != NULL && at >= text) ? (long)(at - text) : -1;
        st = gd_error_set(err, GD_ERR_INPUT, "%s: not valid JSON (near byte %ld)", path, off);
    }
    free(text);
    return st;
}

static size_t count_lines(const char *s)
{
    size_t n = 0;
    for (; *s; ++s)
        if (*s == '\n')
            n++;
    return n;
}

/* Checks the header line, returns the start of the data and the number of
 * data lines (a last line without '\n' counts). */
static gd_status csv_header(const char *path, const char *text, const char *header,
                            const char **data, size_t *lines, gd_error *err)
{
    size_t hl = strlen(header);
    if (strncmp(text, header, hl) != 0 || (text[hl] != '\n' && text[hl] != '\r'))
        return gd_error_set(err, GD_ERR_INPUT, "%s:1: the header is not \"%s\"", path, header);
    const char *p = text + hl;
    if (*p == '\r')
        p++;
    p++;
    size_t n = count_lines(p);
    size_t len = strlen(p);
    if (len > 0 && p[len - 1] != '\n')
        n++;
    *data = p;
    *lines = n;
    return GD_OK;
}

/* Parses ncol numbers of one row into cols[c][row]; advances *pp past the
 * row's end of line. */
static gd_status csv_row(const char *path, size_t line, const char **pp, size_t ncol,
                         double *const *cols, size_t row, gd_error *err)
{
    const char *p = *pp;
    for (size_t c = 0; c < ncol; ++c) {
        char *end = NULL;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v))
            return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: column %zu is not a finite number",
                                path, line, c + 1);
        p = end;
        char want = c + 1 < ncol ? ',' : '\n';
        if (*p == '\r' && want == '\n')
            p++;
        if (*p != want && !(want == '\n' && *p == '\0'))
            return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: expected %zu columns", path, line,
                                ncol);
        if (*p)
            p++;
        cols[c][row] = v;
    }
    *pp = p;
    return GD_OK;
}

static gd_status load_response(const char *path, const gd_model *m, gd_response *r,
                               gd_error *err)
{
    char *text = NULL;
    gd_status st = read_text(path, false, &text, NULL, err);
    if (st != GD_OK)
        return st;
    const char *p = NULL;
    size_t rows = 0;
    st = csv_header(path, text, RESPONSE_HEADER, &p, &rows, err);
    if (st == GD_OK && rows < 2)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: %zu data rows: need at least 2", path, rows);
    if (st == GD_OK)
        st = gd_response_init(r, rows, err);
    if (st != GD_OK) {
        free(text);
        return st;
    }
    double *cols[CSV_COLUMNS];
    cols[0] = r->t_s;
    for (int s = 0; s < GD_SIGNAL_COUNT; ++s)
        cols[s + 1] = r->signal[s];
    for (size_t i = 0; i < rows && st == GD_OK; ++i)
        st = csv_row(path, i + 2, &p, CSV_COLUMNS, cols, i, err);
    free(text);
    if (st != GD_OK) {
        gd_response_fini(r);
        return st;
    }
    /* The row spacing is a whole number of solver steps (a --stride may
     * thin the rows); rounding the ratio recovers it exactly, as gd_solve
     * computes it. */
    double ratio = (r->t_s[1] - r->t_s[0]) / m->dt_s;
    double stride = floor(ratio + 0.5);
    if (!(stride >= 1.0) || fabs(ratio - stride) > 1e-6 * stride) {
        st = gd_error_set(err, GD_ERR_INPUT,
                          "%s: rows are %.6g s apart, not a whole number of steps of dt = "
                          "%.6g s: the folder does not belong to this case file",
                          path, r->t_s[1] - r->t_s[0], m->dt_s);
        gd_response_fini(r);
        return st;
    }
    r->dt_row_s = stride * m->dt_s;
    /* As gd_solve: a millionth of a row of slack on t_steady. */
    const double t_begin = m->t_steady_s - 1e-6 * r->dt_row_s;
    size_t b = 0;
    while (b < r->rows && r->t_s[b] < t_begin)
        b++;
    r->steady_begin = b;
    return GD_OK;
}

static gd_status load_spectrum(const char *path, gdr_case_results *c, gd_error *err)
{
    char *text = NULL;
    gd_status st = read_text(path, false, &text, NULL, err);
    if (st != GD_OK)
        return st;
    const char *p = NULL;
    size_t bins = 0;
    st = csv_header(path, text, SPECTRUM_HEADER, &p, &bins, err);
    if (st == GD_OK && bins == 0)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: no data rows", path);
    double *block = NULL;
    if (st == GD_OK) {
        block = calloc(bins * SPECTRUM_COLUMNS, sizeof *block);
        if (block == NULL)
            st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for %zu rows", path, bins);
    }
    if (st == GD_OK) {
        double *cols[SPECTRUM_COLUMNS];
        for (size_t k = 0; k < SPECTRUM_COLUMNS; ++k)
            cols[k] = block + k * bins;
        for (size_t i = 0; i < bins && st == GD_OK; ++i)
            st = csv_row(path, i + 2, &p, SPECTRUM_COLUMNS, cols, i, err);
    }
    free(text);
    if (st != GD_OK) {
        free(block);
        return st;
    }
    c->spectrum_bins = bins;
    c->spectrum_frequency_Hz = block; /* owns the block */
    c->spectrum_order = block + bins;
    for (int s = 0; s < GD_SIGNAL_COUNT; ++s)
        c->spectrum[s] = block + (size_t)(2 + s) * bins;
    return GD_OK;
}

static gd_status json_number(const char *path, const cJSON *obj, const char *key, double *out,
                             const char *where, gd_error *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!cJSON_IsNumber(v))
        return gd_error_set(err, GD_ERR_INPUT, "%s: %s\"%s\" is missing or not a number", path,
                            where, key);
    *out = v->valuedouble;
    return GD_OK;
}

static gd_status parse_summary(const char *path, const cJSON *j, const gd_response *r,
                               gd_summary *s, gd_error *err)
{
    const cJSON *steady = cJSON_GetObjectItemCaseSensitive(j, "steady");
    const cJSON *contact = cJSON_GetObjectItemCaseSensitive(j, "contact");
    if (!cJSON_IsObject(steady) || !cJSON_IsObject(contact))
        return gd_error_set(err, GD_ERR_INPUT, "%s: \"steady\" or \"contact\" is missing",
                            path);
    gd_status st = GD_OK;
    for (int k = 0; k < GD_SIGNAL_COUNT && st == GD_OK; ++k) {
        const char *name = gd_signal_name((gd_signal)k);
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(steady, name);
        char where[96];
        snprintf(where, sizeof where, "steady.%s.", name);
        gd_stats *x = &s->steady[k];
        if (!cJSON_IsObject(o))
            return gd_error_set(err, GD_ERR_INPUT, "%s: \"steady.%s\" is missing", path, name);
        st = json_number(path, o, "mean", &x->mean, where, err);
        if (st == GD_OK)
            st = json_number(path, o, "rms", &x->rms, where, err);
        if (st == GD_OK)
            st = json_number(path, o, "p2p", &x->p2p, where, err);
        if (st == GD_OK)
            st = json_number(path, o, "min", &x->min, where, err);
        if (st == GD_OK)
            st = json_number(path, o, "max", &x->max, where, err);
    }
    if (st == GD_OK)
        st = json_number(path, j, "mesh_frequency_Hz", &s->mesh_frequency_Hz, "", err);
    if (st == GD_OK)
        st = json_number(path, contact, "loss_fraction", &s->loss_fraction, "contact.", err);
    if (st == GD_OK)
        st = json_number(path, contact, "backside_fraction", &s->backside_fraction,
                         "contact.", err);
    if (st == GD_OK)
        st = json_number(path, j, "dynamic_factor", &s->dynamic_factor, "", err);
    s->steady_rows = r->rows - r->steady_begin;
    return st;
}

/* provenance.json's entry for case id when it says "written": false, else
 * NULL (no provenance, no entry, or written). */
static const cJSON *not_written_entry(const cJSON *prov, const char *id)
{
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(prov, "cases"))
    {
        const char *cid = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(c, "id"));
        if (cid == NULL || strcmp(cid, id) != 0)
            continue;
        return cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(c, "written")) ? c : NULL;
    }
    return NULL;
}

static gd_status load_case(const char *dir, const gd_case_spec *spec, const cJSON *prov,
                           gdr_case_results *c, gd_error *err)
{
    char path[GD_PATH_MAX + 96];
    gd_status st = gd_model_resolve(spec, &c->model, err);
    if (st != GD_OK)
        return st;
    const cJSON *nw = not_written_entry(prov, spec->id);
    if (nw != NULL) {
        /* The study went on without this case; the report says
         * why instead of refusing the whole folder. */
        const char *msg = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(nw, "error"));
        c->failed = true;
        snprintf(c->failure, sizeof c->failure, "%s",
                 msg != NULL && msg[0] ? msg : "not written (no message recorded)");
        return GD_OK;
    }
    st = gd_modes_compute(&c->model, &c->modes, err);
    if (st != GD_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s/params.json", dir, spec->id);
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    fclose(fp);

    snprintf(path, sizeof path, "%s/%s/response.csv", dir, spec->id);
    st = load_response(path, &c->model, &c->response, err);
    if (st != GD_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s/summary.json", dir, spec->id);
    st = read_json(path, false, &c->summary_json, err);
    if (st == GD_OK)
        st = parse_summary(path, c->summary_json, &c->response, &c->summary, err);
    if (st != GD_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s/spectrum.csv", dir, spec->id);
    st = load_spectrum(path, c, err);
    if (st != GD_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s/modes.json", dir, spec->id);
    st = read_json(path, false, &c->modes_json, err);
    if (st == GD_OK && !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(c->modes_json,
                                                                         "campbell")))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: \"campbell\" is missing", path);
    return st;
}

static void case_fini(gdr_case_results *c)
{
    gd_model_fini(&c->model);
    gd_response_fini(&c->response);
    cJSON_Delete(c->summary_json);
    cJSON_Delete(c->modes_json);
    free(c->spectrum_frequency_Hz);
    memset(c, 0, sizeof *c);
}

gd_status gdr_results_load(const char *dir, gdr_results *out, gd_error *err)
{
    assert(dir != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    gd_case_list list = {0};
    gd_status st = GD_OK;
    if (strlen(dir) >= sizeof out->dir - 16)
        return gd_error_set(err, GD_ERR_INPUT, "%s: results folder path too long", dir);
    snprintf(out->dir, sizeof out->dir, "%s", dir);
    snprintf(out->casefile_path, sizeof out->casefile_path, "%s/case.ini", dir);

    FILE *fp = fopen(out->casefile_path, "rb");
    if (fp == NULL) {
        st = gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", out->casefile_path,
                          strerror(errno));
        goto fail;
    }
    fclose(fp);
    st = gd_casefile_load(out->casefile_path, &list, err);
    if (st != GD_OK)
        goto fail;
    out->cases = calloc(list.count ? list.count : 1, sizeof *out->cases);
    if (out->cases == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for %zu cases", dir,
                          list.count);
        goto fail;
    }
    /* provenance.json first: it says which cases were not written */
    char path[GD_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/provenance.json", dir);
    st = read_json(path, true, &out->provenance, err);
    if (st != GD_OK)
        goto fail;
    for (size_t i = 0; i < list.count; ++i) {
        out->count = i + 1; /* so that fini frees a partly loaded case */
        st = load_case(dir, &list.cases[i], out->provenance, &out->cases[i], err);
        if (st != GD_OK)
            goto fail;
        out->failed_count += out->cases[i].failed;
    }
    snprintf(path, sizeof path, "%s/audit.json", dir);
    st = read_json(path, true, &out->audit, err);
    if (st != GD_OK)
        goto fail;
    snprintf(path, sizeof path, "%s/sensitivity.json", dir);
    st = read_json(path, true, &out->sensitivity, err);
    if (st != GD_OK)
        goto fail;
    gd_case_list_fini(&list);
    return GD_OK;
fail:
    gd_case_list_fini(&list);
    gdr_results_fini(out);
    return st;
}

void gdr_results_fini(gdr_results *res)
{
    if (res == NULL)
        return;
    for (size_t i = 0; i < res->count; ++i)
        case_fini(&res->cases[i]);
    free(res->cases);
    cJSON_Delete(res->provenance);
    cJSON_Delete(res->audit);
    cJSON_Delete(res->sensitivity);
    memset(res, 0, sizeof *res);
}

const gdr_case_results *gdr_results_first_solved(const gdr_results *res)
{
    for (size_t i = 0; i < res->count; ++i)
        if (!res->cases[i].failed)
            return &res->cases[i];
    return NULL;
}

const gdr_case_results *gdr_results_find(const gdr_results *res, const char *id)
{
    for (size_t i = 0; i < res->count; ++i)
        if (strcmp(res->cases[i].model.spec.id, id) == 0)
            return &res->cases[i];
    return NULL;
}
