/* gdr_results.c — reads a results folder back (gdr_results.h): the case
 * list from cases.json, each case's info from derived.json and params.json,
 * then each case folder's response.csv (row by row, keeping only what the
 * figures draw: gdr_results.h), summary.json, spectrum.csv and
 * modes.json. The CSV files are parsed with gdr_strtod (gdr_number.h: the
 * bits and end strtod gives, faster), which reads back the %.17g numbers
 * the writers print exactly (and the JSON numbers are printed
 * to read back to the same bits, gd_json.h), so a number shown here equals
 * the one the study computed bit for bit.
 *
 * A case that provenance.json marks "written": false is loaded as failed
 * (its info and the message): the study went on without it.
 *
 * gdr_results_load_memory takes a written case's response.csv rows and
 * spectrum.csv columns from what the study in this process handed its
 * observer (gdr_results_memory.c) when they are whole and the case's,
 * instead of parsing the two files: the rows go through the same
 * accumulator (gdr_response_acc.c) either way, so the result is the same
 * bits. Every other file is read from the folder in both cases.
 *
 * The cases are read on two threads (each case's files and slot are its
 * own): what is read is the same as one case after the other, and a
 * folder with a bad case gets the error of its first bad case in file
 * order.
 *
 * Not here: any check that the folder was written from one case file
 * beyond the case ids and the row counts (provenance.json carries the
 * input's hash for that), and any computation of the solver's (the study
 * wrote what the report needs).
 */
#define _POSIX_C_SOURCE 200809L /* getline */

#include "gdr_results.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_parallel.h"
#include "gdr_number.h"
#include "gdr_response_acc.h"
#include "gdr_results_memory.h"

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
        double v = gdr_strtod(p, &end);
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

/* ---- response.csv, read row by row into the accumulator that keeps what
 * the figures draw (gdr_response_acc.h: the same code as the study's
 * observer feeds, gdr_results_memory.c). */

static gd_status load_response(const char *path, gdr_case_results *c, gd_error *err)
{
    const gdr_case_info *m = &c->info;
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    char *line = NULL;
    size_t line_cap = 0;
    gd_status st = GD_OK;
    ssize_t len = getline(&line, &line_cap, fp);
    const size_t hl = strlen(RESPONSE_HEADER);
    /* A case with a transmission-error excitation has one more column,
     * te_m, after the contract's (README, Output files); it is read past. */
    const bool te = len >= (ssize_t)hl + 5 && strncmp(line + hl, ",te_m", 5) == 0;
    const size_t after = te ? hl + 5 : hl;
    if (len < (ssize_t)hl || strncmp(line, RESPONSE_HEADER, hl) != 0 ||
        (line[after] != '\n' && line[after] != '\r'))
        st = gd_error_set(err, GD_ERR_INPUT, "%s:1: the header is not \"%s\" (then ,te_m "
                          "with an excitation)", path, RESPONSE_HEADER);
    gdr_response_acc acc;
    gdr_response_acc_init(&acc, path, m->dt_s, m->t_steady_s, m->mesh_period_s);
    double row[CSV_COLUMNS + 1];   /* + te_m, not kept */
    double *cols[CSV_COLUMNS + 1];
    for (int k = 0; k < CSV_COLUMNS + 1; k++)
        cols[k] = &row[k];
    while (st == GD_OK && (len = getline(&line, &line_cap, fp)) > 0) {
        const char *p = line;
        st = csv_row(path, acc.rows + 2, &p, CSV_COLUMNS + (te ? 1 : 0), cols, 0, err);
        if (st == GD_OK)
            st = gdr_response_acc_row(&acc, row[0], row + 1, err);
    }
    if (st == GD_OK && ferror(fp))
        st = gd_error_set(err, GD_ERR_IO, "%s: read failed", path);
    free(line);
    fclose(fp);
    if (st == GD_OK)
        st = gdr_response_acc_finish(&acc, c, err);
    gdr_response_acc_fini(&acc);
    return st;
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
                               size_t steady_rows, gd_summary *s, gd_error *err)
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
    /* null for an unloaded pair (T_p = 0: no static force; README, Output files). */
    if (st == GD_OK && cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(j, "dynamic_factor")))
        s->dynamic_factor = NAN;
    else if (st == GD_OK)
        st = json_number(path, j, "dynamic_factor", &s->dynamic_factor, "", err);
    (void)r;
    s->steady_rows = steady_rows;
    return st;
}

/* ------------------------------------------------------------ JSON fields */

/* The node at a dotted key path ("mesh.stiffness.mean_N_per_m"), or NULL. */
static const cJSON *jpath(const cJSON *obj, const char *key)
{
    char part[96];
    const char *p = key;
    while (obj != NULL && *p) {
        size_t n = strcspn(p, ".");
        snprintf(part, sizeof part, "%.*s", (int)n, p);
        obj = cJSON_GetObjectItemCaseSensitive(obj, part);
        p += n + (p[n] == '.');
    }
    return obj;
}

/* A JSON file being read: its path for messages and the first error. */
typedef struct {
    const char *path;
    const cJSON *root;
    gd_error *err;
    gd_status st;
} jreader;

/* A number; null_ok: JSON null gives NaN (a quantity the study could not
 * compute). */
static double jnum(jreader *r, const char *key, bool null_ok)
{
    const cJSON *v = jpath(r->root, key);
    if (cJSON_IsNumber(v))
        return v->valuedouble;
    if (null_ok && cJSON_IsNull(v))
        return NAN;
    if (r->st == GD_OK)
        r->st = gd_error_set(r->err, GD_ERR_INPUT, "%s: \"%s\" is missing or not a number",
                             r->path, key);
    return NAN;
}

static const char *jtext(jreader *r, const char *key)
{
    const char *s = cJSON_GetStringValue(jpath(r->root, key));
    if (s == NULL && r->st == GD_OK)
        r->st = gd_error_set(r->err, GD_ERR_INPUT, "%s: \"%s\" is missing or not a string",
                             r->path, key);
    return s != NULL ? s : "";
}

static bool jbool(jreader *r, const char *key)
{
    const cJSON *v = jpath(r->root, key);
    if (!cJSON_IsBool(v) && r->st == GD_OK)
        r->st = gd_error_set(r->err, GD_ERR_INPUT, "%s: \"%s\" is missing or not true/false",
                             r->path, key);
    return cJSON_IsTrue(v);
}

/* An array of exactly n numbers into a new buffer (caller frees); NULL
 * without error when the node is null and null_ok. */
static double *jarray(jreader *r, const char *key, size_t n, bool null_ok)
{
    const cJSON *v = jpath(r->root, key);
    if (null_ok && (v == NULL || cJSON_IsNull(v)))
        return NULL;
    if (!cJSON_IsArray(v) || (size_t)cJSON_GetArraySize(v) != n) {
        if (r->st == GD_OK)
            r->st = gd_error_set(r->err, GD_ERR_INPUT, "%s: \"%s\" is not an array of %zu numbers",
                                 r->path, key, n);
        return NULL;
    }
    double *x = calloc(n ? n : 1, sizeof *x);
    if (x == NULL) {
        if (r->st == GD_OK)
            r->st = gd_error_set(r->err, GD_ERR_NOMEM, "%s: out of memory", r->path);
        return NULL;
    }
    size_t i = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, v)
    {
        if (!cJSON_IsNumber(e) && r->st == GD_OK)
            r->st = gd_error_set(r->err, GD_ERR_INPUT, "%s: \"%s[%zu]\" is not a number", r->path,
                                 key, i);
        x[i++] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
    }
    return x;
}

static void read_body(jreader *r, const char *name, gdr_body *b)
{
    char key[64];
#define BODY_NUM(field) (snprintf(key, sizeof key, "%s." #field, name), jnum(r, key, false))
    b->teeth = (int)BODY_NUM(teeth);
    b->mass_kg = BODY_NUM(mass_kg);
    b->inertia_kg_m2 = BODY_NUM(inertia_kg_m2);
    b->mesh_radius_m = BODY_NUM(mesh_radius_m);
    b->k_y_N_per_m = BODY_NUM(k_y_N_per_m);
    b->k_z_N_per_m = BODY_NUM(k_z_N_per_m);
    b->c_y_N_s_per_m = BODY_NUM(c_y_N_s_per_m);
    b->c_z_N_s_per_m = BODY_NUM(c_z_N_s_per_m);
    b->torque_N_m = BODY_NUM(torque_N_m);
#undef BODY_NUM
}

/* params.json's tree (or derived.json's "params"). */
static void read_params(jreader *r, gdr_case_info *m)
{
    read_body(r, "pinion", &m->pinion);
    read_body(r, "gear", &m->gear);
    m->backlash_half_m = jnum(r, "mesh.backlash_half_m", false);
    m->c_m_N_s_per_m = jnum(r, "mesh.c_m_N_s_per_m", false);
    m->damping_in_backlash = jbool(r, "mesh.damping_in_backlash");
    m->mesh_period_s = jnum(r, "mesh.period_s", false);
    const char *model = jtext(r, "mesh.stiffness.model");
    if (r->st == GD_OK && !gd_stiffness_model_parse(model, &m->stiffness.model))
        r->st = gd_error_set(r->err, GD_ERR_INPUT, "%s: mesh.stiffness.model '%s' is unknown",
                             r->path, model);
    m->stiffness.mean_N_per_m = jnum(r, "mesh.stiffness.mean_N_per_m", false);
    m->stiffness.amplitude_N_per_m = jnum(r, "mesh.stiffness.amplitude_N_per_m", false);
    m->stiffness.phase_rad = jnum(r, "mesh.stiffness.phase_rad", false);
    const char *method = jtext(r, "solver.method");
    m->method = strcmp(method, "rk4") == 0 ? GD_METHOD_RK4 : GD_METHOD_ADAPTIVE;
    m->dt_s = jnum(r, "solver.dt_s", false);
    m->t_end_s = jnum(r, "solver.t_end_s", false);
    m->t_steady_s = jnum(r, "solver.t_steady_s", false);
}

static void read_gear_geometry(jreader *r, const char *name, gdr_gear_geometry *g)
{
    char key[96];
#define GEO_NUM(field) (snprintf(key, sizeof key, "geometry.%s." #field, name), jnum(r, key, false))
    g->pitch_radius_m = GEO_NUM(pitch_radius_m);
    g->base_radius_m = GEO_NUM(base_radius_m);
    g->face_width_m = GEO_NUM(face_width_m);
    g->profile_shift = GEO_NUM(profile_shift);
    g->addendum_coeff = GEO_NUM(addendum_coeff);
    g->dedendum_coeff = GEO_NUM(dedendum_coeff);
#undef GEO_NUM
}

/* derived.json (README.md, "Output files"). */
static void read_derived(jreader *r, gdr_case_info *m)
{
    m->pinion_torque_N_m = jnum(r, "inputs.pinion_torque_N_m", false);
    m->pinion_speed_rpm = jnum(r, "inputs.pinion_speed_rpm", false);
    m->helix_angle_rad = jnum(r, "inputs.helix_angle_rad", false);
    m->normal_module_m = jnum(r, "inputs.normal_module_m", false);
    m->normal_pressure_angle_rad = jnum(r, "inputs.normal_pressure_angle_rad", false);
    m->pinion_face_width_m = jnum(r, "inputs.pinion_face_width_m", false);
    m->gear_face_width_m = jnum(r, "inputs.gear_face_width_m", false);
    m->pinion_density_kg_per_m3 = jnum(r, "inputs.pinion_density_kg_per_m3", false);
    m->gear_density_kg_per_m3 = jnum(r, "inputs.gear_density_kg_per_m3", false);
    m->backlash_m = jnum(r, "inputs.backlash_m", false);
    m->mesh_damping_ratio = jnum(r, "inputs.mesh_damping_ratio", false);
    m->support_damping_ratio = jnum(r, "inputs.support_damping_ratio", false);
    m->projection = strcmp(jtext(r, "inputs.projection"), "pitch") == 0
                        ? GD_PROJECTION_PITCH : GD_PROJECTION_LINE_OF_ACTION;
    m->start = strcmp(jtext(r, "inputs.start"), "static") == 0 ? GD_START_STATIC : GD_START_ZERO;
    m->steps_per_mesh_period = (int)jnum(r, "inputs.steps_per_mesh_period", false);

    gdr_geometry *G = &m->geometry;
    G->normal_module_m = jnum(r, "geometry.normal_module_m", false);
    G->normal_pressure_angle_rad = jnum(r, "geometry.normal_pressure_angle_rad", false);
    G->transverse_pressure_angle_rad = jnum(r, "geometry.transverse_pressure_angle_rad", false);
    G->base_helix_angle_rad = jnum(r, "geometry.base_helix_angle_rad", false);
    G->transverse_contact_ratio = jnum(r, "geometry.transverse_contact_ratio", false);
    G->overlap_ratio = jnum(r, "geometry.overlap_ratio", false);
    G->common_face_width_m = jnum(r, "geometry.common_face_width_m", false);
    read_gear_geometry(r, "pinion", &G->pinion);
    read_gear_geometry(r, "gear", &G->gear);

    gdr_derived *d = &m->derived;
    d->solid_disc_ok = cJSON_IsObject(jpath(r->root, "solid_disc"));
    d->solid_pinion_mass_kg = d->solid_pinion_inertia_kg_m2 = NAN;
    d->solid_gear_mass_kg = d->solid_gear_inertia_kg_m2 = NAN;
    if (d->solid_disc_ok) {
        d->solid_pinion_mass_kg = jnum(r, "solid_disc.pinion.mass_kg", false);
        d->solid_pinion_inertia_kg_m2 = jnum(r, "solid_disc.pinion.inertia_kg_m2", false);
        d->solid_gear_mass_kg = jnum(r, "solid_disc.gear.mass_kg", false);
        d->solid_gear_inertia_kg_m2 = jnum(r, "solid_disc.gear.inertia_kg_m2", false);
    }
    double per = jnum(r, "stiffness.samples_per_mesh_period", false);
    double periods = jnum(r, "stiffness.mesh_periods", false);
    if (r->st == GD_OK && !(per >= 1 && per <= 1e5 && periods >= 1 && periods <= 100))
        r->st = gd_error_set(r->err, GD_ERR_INPUT, "%s: \"stiffness\" sampling is out of range",
                             r->path);
    if (r->st != GD_OK)
        return;
    d->samples_per_period = (size_t)per;
    d->samples = (size_t)per * (size_t)periods + 1;
    d->k_as_solved_N_per_m = jarray(r, "stiffness.as_solved_N_per_m", d->samples, false);
    d->contact_line_mean_N_per_m = d->contact_line_min_N_per_m = NAN;
    d->contact_line_max_N_per_m = d->contact_line_iso_mesh_N_per_m = NAN;
    d->iso6336_mean_N_per_m = NAN;
    if (cJSON_IsObject(jpath(r->root, "stiffness.contact_line"))) {
        d->contact_line_mean_N_per_m = jnum(r, "stiffness.contact_line.mean_N_per_m", false);
        d->contact_line_min_N_per_m = jnum(r, "stiffness.contact_line.min_N_per_m", false);
        d->contact_line_max_N_per_m = jnum(r, "stiffness.contact_line.max_N_per_m", false);
        d->contact_line_iso_mesh_N_per_m =
            jnum(r, "stiffness.contact_line.iso_mesh_stiffness_N_per_m", false);
        d->k_contact_line_N_per_m =
            jarray(r, "stiffness.contact_line.samples_N_per_m", d->samples, false);
    }
    if (cJSON_IsObject(jpath(r->root, "stiffness.iso6336"))) {
        d->iso6336_mean_N_per_m = jnum(r, "stiffness.iso6336.mean_N_per_m", false);
        d->k_iso6336_N_per_m = jarray(r, "stiffness.iso6336.samples_N_per_m", d->samples, false);
    }
    d->contact_line_unloaded_rel_fluct =
        jnum(r, "stiffness.contact_line_unloaded_relative_fluctuation", true);
    double *w2 = jarray(r, "modes.omega2_per_s2", 6, true);
    d->modes_ok = w2 != NULL;
    for (int i = 0; i < 6; i++)
        d->omega2_per_s2[i] = w2 != NULL ? w2[i] : NAN;
    free(w2);
    d->printed_sign_min_eigenvalue_per_s2 = jnum(r, "printed_sign_min_eigenvalue_per_s2", true);
}

/* ------------------------------------------------------------- one case */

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

/* Reads path as JSON and fills m from it with fill; the tree is freed. */
static gd_status read_info(const char *path, gdr_case_info *m, const char *sub,
                           void (*fill)(jreader *, gdr_case_info *), gd_error *err)
{
    cJSON *j = NULL;
    gd_status st = read_json(path, false, &j, err);
    if (st != GD_OK)
        return st;
    jreader r = {path, j, err, GD_OK};
    if (sub != NULL) {
        r.root = cJSON_GetObjectItemCaseSensitive(j, sub);
        if (!cJSON_IsObject(r.root))
            r.st = gd_error_set(err, GD_ERR_INPUT, "%s: \"%s\" is missing", path, sub);
    }
    if (r.st == GD_OK)
        fill(&r, m);
    cJSON_Delete(j);
    return r.st;
}

static gd_status load_case(const char *dir, const cJSON *entry, const cJSON *prov,
                           gdr_results_memory *mem, size_t index, gdr_case_results *c,
                           gd_error *err)
{
    char path[GD_PATH_MAX + 96];
    gdr_case_info *m = &c->info;
    const char *id = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(entry, "id"));
    const char *title = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(entry, "title"));
    const char *study = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(entry, "study"));
    if (id == NULL || title == NULL || study == NULL || id[0] == '\0' || strchr(id, '/') ||
        strlen(id) >= sizeof m->id)
        return gd_error_set(err, GD_ERR_INPUT,
                            "%s/cases.json: a case lacks a valid \"id\", \"title\" or \"study\"",
                            dir);
    snprintf(m->id, sizeof m->id, "%s", id);
    snprintf(m->title, sizeof m->title, "%s", title);
    snprintf(m->study, sizeof m->study, "%s", study);
    snprintf(path, sizeof path, "%s/%s/derived.json", dir, id);
    gd_status st = read_info(path, m, NULL, read_derived, err);
    if (st != GD_OK)
        return st;
    const cJSON *nw = not_written_entry(prov, id);
    if (nw != NULL) {
        /* The study went on without this case; the report says why
         * instead of refusing the whole folder. */
        const char *msg = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(nw, "error"));
        c->failed = true;
        snprintf(c->failure, sizeof c->failure, "%s",
                 msg != NULL && msg[0] ? msg : "not written (no message recorded)");
        return read_info(path, m, "params", read_params, err);
    }
    snprintf(path, sizeof path, "%s/%s/params.json", dir, id);
    st = read_info(path, m, NULL, read_params, err);
    if (st != GD_OK)
        return st;

    /* What the study handed over in this process, where it is whole and
     * is this case's (gdr_results_memory.h); else the files. */
    gdr_results_memory_take(mem, index, c);
    snprintf(path, sizeof path, "%s/%s/response.csv", dir, id);
    st = c->response_from_memory ? GD_OK : load_response(path, c, err);
    if (st != GD_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s/summary.json", dir, id);
    st = read_json(path, false, &c->summary_json, err);
    if (st == GD_OK)
        st = parse_summary(path, c->summary_json, &c->response,
                           c->response_rows - c->response_steady_begin, &c->summary, err);
    if (st != GD_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s/spectrum.csv", dir, id);
    st = c->spectrum_from_memory ? GD_OK : load_spectrum(path, c, err);
    if (st != GD_OK)
        return st;
    snprintf(path, sizeof path, "%s/%s/modes.json", dir, id);
    st = read_json(path, false, &c->modes_json, err);
    if (st == GD_OK && !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(c->modes_json,
                                                                         "campbell")))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: \"campbell\" is missing", path);
    return st;
}

/* The cases of cases.json side by side: each case's files are its own
 * (parsing response.csv is most of the reading), so they are read on up
 * to CASE_THREADS threads into their own slots and errors. */
#define CASE_THREADS 2

typedef struct {
    const char *dir;
    const cJSON **entries;
    const cJSON *prov;
    gdr_results_memory *mem;
    gdr_case_results *cases;
    gd_error *errs;
} case_loop;

static void load_case_work(size_t i, int worker, void *user)
{
    (void)worker;
    case_loop *l = user;
    load_case(l->dir, l->entries[i], l->prov, l->mem, i, &l->cases[i], &l->errs[i]);
}

/* Every case into out->cases[0..count) (out->count = count, so that fini
 * frees them all). On failure err holds the first failed case's error in
 * file order, the one a case-by-case reading would have stopped at. */
static gd_status load_cases(const char *dir, const cJSON *cases, size_t count,
                            gdr_results_memory *mem, gdr_results *out, gd_error *err)
{
    const cJSON **entries = malloc((count ? count : 1) * sizeof *entries);
    gd_error *errs = malloc((count ? count : 1) * sizeof *errs);
    if (entries == NULL || errs == NULL) {
        free(entries);
        free(errs);
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for %zu cases", dir, count);
    }
    size_t i = 0;
    const cJSON *entry;
    cJSON_ArrayForEach(entry, cases)
    {
        entries[i] = entry;
        gd_error_init(&errs[i]);
        i++;
    }
    out->count = count;
    case_loop l = {dir, entries, out->provenance, mem, out->cases, errs};
    gd_parallel_loop loop = {.work = load_case_work, .ctx = &l};
    gd_status st = gd_parallel_run(count, CASE_THREADS, &loop, err);
    for (i = 0; i < count && st == GD_OK; ++i) {
        if (errs[i].status != GD_OK) {
            if (err != NULL)
                *err = errs[i];
            st = errs[i].status;
        }
        out->failed_count += out->cases[i].failed;
    }
    free(entries);
    free(errs);
    return st;
}

static void case_fini(gdr_case_results *c)
{
    free(c->info.derived.k_as_solved_N_per_m);
    free(c->info.derived.k_contact_line_N_per_m);
    free(c->info.derived.k_iso6336_N_per_m);
    gd_response_fini(&c->response);
    gd_response_fini(&c->response_head);
    free(c->delta_envelope);
    cJSON_Delete(c->summary_json);
    cJSON_Delete(c->modes_json);
    free(c->spectrum_frequency_Hz);
    memset(c, 0, sizeof *c);
}

gd_status gdr_results_load(const char *dir, gdr_results *out, gd_error *err)
{
    return gdr_results_load_memory(dir, NULL, out, err);
}

gd_status gdr_results_load_memory(const char *dir, gdr_results_memory *mem, gdr_results *out,
                                  gd_error *err)
{
    assert(dir != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    cJSON *list = NULL;
    gd_status st = GD_OK;
    if (strlen(dir) >= sizeof out->dir - 16)
        return gd_error_set(err, GD_ERR_INPUT, "%s: results folder path too long", dir);
    snprintf(out->dir, sizeof out->dir, "%s", dir);

    char path[GD_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/cases.json", dir);
    st = read_json(path, false, &list, err);
    if (st != GD_OK)
        goto fail;
    const cJSON *cases = cJSON_GetObjectItemCaseSensitive(list, "cases");
    if (!cJSON_IsArray(cases)) {
        st = gd_error_set(err, GD_ERR_INPUT, "%s: \"cases\" is missing or not an array", path);
        goto fail;
    }
    size_t count = (size_t)cJSON_GetArraySize(cases);
    out->cases = calloc(count ? count : 1, sizeof *out->cases);
    if (out->cases == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for %zu cases", dir, count);
        goto fail;
    }
    /* provenance.json first: it says which cases were not written */
    snprintf(path, sizeof path, "%s/provenance.json", dir);
    st = read_json(path, true, &out->provenance, err);
    if (st != GD_OK)
        goto fail;
    st = load_cases(dir, cases, count, mem, out, err);
    if (st != GD_OK)
        goto fail;
    snprintf(path, sizeof path, "%s/audit.json", dir);
    st = read_json(path, true, &out->audit, err);
    if (st != GD_OK)
        goto fail;
    snprintf(path, sizeof path, "%s/sensitivity.json", dir);
    st = read_json(path, true, &out->sensitivity, err);
    if (st != GD_OK)
        goto fail;
    snprintf(path, sizeof path, "%s/report_settings.json", dir);
    st = read_json(path, true, &out->settings, err);
    if (st != GD_OK)
        goto fail;
    cJSON_Delete(list);
    return GD_OK;
fail:
    cJSON_Delete(list);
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
    cJSON_Delete(res->settings);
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
        if (strcmp(res->cases[i].info.id, id) == 0)
            return &res->cases[i];
    return NULL;
}
