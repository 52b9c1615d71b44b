/* gdr_rating_results.c — reads rating.json and rating.csv
 * (gdr_rating_results.h): the JSON with cJSON after reading the whole
 * file, the CSV line by line (getline, fields split at commas: no field
 * holds one). Numbers are read with strtod, which gives back the writer's
 * shortest round-trip text bit for bit.
 *
 * Checked, not assumed: rating.json's groups are objects and the numbers
 * the report judges (K_v, K_Halpha, K_Falpha and every stress and safety
 * factor under each K_v) are numbers or null; rating.csv's rows come up
 * before down, each direction's index counting from 0. The factors and
 * the per-wheel permissible stresses stay in the cJSON tree: the chapter
 * shows whatever keys are there (rating.json may hold more keys than the
 * chapter names).
 *
 * A line without its line end (a file cut short) is refused at that line.
 * gdr_rating_sweep_match checks rating.csv's rows against the sweep's
 * sweep.csv (the figure needs it for its x, `report --from` before
 * anything is drawn). Not here: any rating arithmetic.
 */
#define _POSIX_C_SOURCE 200809L /* getline */

#include "gdr_rating_results.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#define RATING_HEADER                                                                       \
    "direction,index,pinion_speed_rpm,K_v_method_B,K_v_sim,S_H_pinion_B,S_H_gear_B,"        \
    "S_F_pinion_B,S_F_gear_B,S_H_pinion_sim,S_H_gear_sim,S_F_pinion_sim,S_F_gear_sim"
#define RATING_COLUMNS 13
/* rating.json is a few kB; anything far larger is not one */
#define RATING_JSON_MAX ((long)1 << 20)

static double settings_num(const cJSON *r, const char *key, double dflt, bool *given)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(r, key);
    *given = cJSON_IsNumber(v);
    return *given ? v->valuedouble : dflt;
}

void gdr_rating_limits_from_settings(const cJSON *settings, double *contact_min,
                                     double *bending_min, bool given[2])
{
    const cJSON *r = cJSON_GetObjectItemCaseSensitive(settings, "review");
    bool g[2];
    *contact_min = settings_num(r, "safety_contact_min", GDR_RATING_SAFETY_CONTACT_DEFAULT, &g[0]);
    *bending_min = settings_num(r, "safety_bending_min", GDR_RATING_SAFETY_BENDING_DEFAULT, &g[1]);
    if (given) {
        given[0] = g[0];
        given[1] = g[1];
    }
}

bool gdr_rating_file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* ---- rating.json ------------------------------------------------------ */

static gd_status read_text(const char *path, char **out, gd_error *err)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    long len = -1;
    if (fseek(fp, 0, SEEK_END) == 0)
        len = ftell(fp);
    gd_status st = GD_OK;
    if (len < 0 || len > RATING_JSON_MAX || fseek(fp, 0, SEEK_SET) != 0) {
        st = gd_error_set(err, GD_ERR_INPUT, "%s: not a rating file of at most %ld bytes", path,
                          RATING_JSON_MAX);
    } else {
        char *buf = malloc((size_t)len + 1);
        if (buf == NULL)
            st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
        else if (fread(buf, 1, (size_t)len, fp) != (size_t)len) {
            st = gd_error_set(err, GD_ERR_IO, "%s: read failed", path);
            free(buf);
        } else {
            buf[len] = '\0';
            *out = buf;
        }
    }
    fclose(fp);
    return st;
}

static gd_status object(const char *path, const cJSON *o, const char *key, const char *where,
                        const cJSON **out, gd_error *err)
{
    *out = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsObject(*out))
        return gd_error_set(err, GD_ERR_INPUT, "%s: %s%s%s: missing or not an object", path, where,
                            where[0] ? "." : "", key);
    return GD_OK;
}

/* A number or null (NaN) at key of o. */
static gd_status number(const char *path, const cJSON *o, const char *key, const char *where,
                        double *v, gd_error *err)
{
    const cJSON *j = cJSON_GetObjectItemCaseSensitive(o, key);
    if (cJSON_IsNumber(j)) {
        *v = j->valuedouble;
        return GD_OK;
    }
    if (cJSON_IsNull(j)) {
        *v = NAN;
        return GD_OK;
    }
    return gd_error_set(err, GD_ERR_INPUT, "%s: %s.%s: %s", path, where, key,
                        j == NULL ? "missing" : "not a number or null");
}

static gd_status read_stress(const char *path, const cJSON *kv, const char *wheel,
                             const char *where, gdr_rating_stress *s, gd_error *err)
{
    char w[96];
    snprintf(w, sizeof w, "%s.%s", where, wheel);
    const cJSON *o = NULL;
    gd_status st = object(path, kv, wheel, where, &o, err);
    if (st == GD_OK)
        st = number(path, o, "sigma_H0_MPa", w, &s->sigma_H0_MPa, err);
    if (st == GD_OK)
        st = number(path, o, "sigma_H_MPa", w, &s->sigma_H_MPa, err);
    if (st == GD_OK)
        st = number(path, o, "S_H", w, &s->S_H, err);
    if (st == GD_OK)
        st = number(path, o, "sigma_F0_MPa", w, &s->sigma_F0_MPa, err);
    if (st == GD_OK)
        st = number(path, o, "sigma_F_MPa", w, &s->sigma_F_MPa, err);
    if (st == GD_OK)
        st = number(path, o, "S_F", w, &s->S_F, err);
    return st;
}

static gd_status read_kv(const char *path, const cJSON *dyn, const char *key, bool optional,
                         gdr_rating_kv *kv, gd_error *err)
{
    char where[64];
    snprintf(where, sizeof where, "dynamic.%s", key);
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(dyn, key);
    kv->present = false;
    if (optional && (o == NULL || cJSON_IsNull(o)))
        return GD_OK;
    gd_status st = object(path, dyn, key, "dynamic", &o, err);
    if (st == GD_OK)
        st = number(path, o, "K_v", where, &kv->K_v, err);
    if (st == GD_OK)
        st = number(path, o, "K_Halpha", where, &kv->K_Halpha, err);
    if (st == GD_OK)
        st = number(path, o, "K_Falpha", where, &kv->K_Falpha, err);
    if (st == GD_OK)
        st = read_stress(path, o, "pinion", where, &kv->wheel[0], err);
    if (st == GD_OK)
        st = read_stress(path, o, "gear", where, &kv->wheel[1], err);
    const char *def = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, "definition"));
    snprintf(kv->definition, sizeof kv->definition, "%s", def ? def : "");
    kv->present = st == GD_OK;
    return st;
}

static void copy_string(const cJSON *o, const char *key, char *out, size_t n)
{
    const char *s = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, key));
    snprintf(out, n, "%s", s ? s : "");
}

gd_status gdr_rating_load(const char *path, gdr_rating *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    char *text = NULL;
    gd_status st = read_text(path, &text, err);
    if (st != GD_OK)
        return st;
    cJSON *j = cJSON_Parse(text);
    if (j == NULL) {
        const char *at = cJSON_GetErrorPtr();
        long line = 1;
        for (const char *c = text; at != NULL && c < at && *c; ++c)
            line += *c == '\n';
        st = gd_error_set(err, GD_ERR_INPUT, "%s:%ld: not valid JSON", path, line);
    }
    free(text);
    if (st != GD_OK)
        return st;
    gdr_rating r = {.json = j};
    const cJSON *op = NULL, *g = NULL, *dyn = NULL;
    if (!cJSON_IsObject(j))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: not a JSON object", path);
    copy_string(j, "case", r.case_id, sizeof r.case_id);
    copy_string(j, "standard", r.standard, sizeof r.standard);
    if (st == GD_OK)
        st = object(path, j, "operating", "", &op, err);
    if (st == GD_OK)
        st = number(path, op, "torque_N_m", "operating", &r.torque_N_m, err);
    if (st == GD_OK)
        st = number(path, op, "pinion_speed_rpm", "operating", &r.pinion_speed_rpm, err);
    if (st == GD_OK)
        st = number(path, op, "F_t_N", "operating", &r.F_t_N, err);
    if (st == GD_OK)
        st = number(path, op, "v_m_per_s", "operating", &r.v_m_per_s, err);
    if (st == GD_OK)
        st = number(path, op, "u", "operating", &r.u, err);
    if (st == GD_OK)
        st = object(path, j, "factors", "", &g, err);
    if (st == GD_OK)
        st = object(path, j, "pinion", "", &g, err);
    if (st == GD_OK)
        st = object(path, j, "gear", "", &g, err);
    if (st == GD_OK)
        st = object(path, j, "dynamic", "", &dyn, err);
    if (st == GD_OK)
        st = read_kv(path, dyn, "method_B", false, &r.method_B, err);
    if (st == GD_OK)
        st = read_kv(path, dyn, "simulated", true, &r.simulated, err);
    if (st != GD_OK) {
        cJSON_Delete(j);
        return st;
    }
    *out = r;
    return GD_OK;
}

void gdr_rating_fini(gdr_rating *r)
{
    cJSON_Delete(r->json);
    memset(r, 0, sizeof *r);
}

/* ---- rating.csv ------------------------------------------------------- */

/* Splits line at commas into exactly n fields; false when it has another count. */
static bool split(char *line, char **field, size_t n)
{
    size_t k = 0;
    for (char *p = line;; ) {
        if (k == n)
            return false;
        field[k++] = p;
        char *c = strchr(p, ',');
        if (c == NULL)
            break;
        *c = '\0';
        p = c + 1;
    }
    return k == n;
}

static void chomp(char *line, ssize_t *n)
{
    if (*n > 0 && line[*n - 1] == '\n')
        line[--*n] = '\0';
    if (*n > 0 && line[*n - 1] == '\r')
        line[--*n] = '\0';
}

/* A finite number, or "" for not computed (NaN) where empty_ok. */
static gd_status cell(const char *path, size_t line, const char *s, const char *name,
                      bool empty_ok, double *v, gd_error *err)
{
    if (empty_ok && s[0] == '\0') {
        *v = NAN;
        return GD_OK;
    }
    char *end = NULL;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(*v))
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: %s is not a finite number: \"%s\"", path,
                            line, name, s);
    return GD_OK;
}

static gd_status parse_row(const char *path, size_t line, char **f, size_t count[2],
                           gdr_rating_point *p, gd_error *err)
{
    static const char *const names[] = {"pinion_speed_rpm", "K_v_method_B", "K_v_sim",
                                        "S_H_pinion_B", "S_H_gear_B", "S_F_pinion_B",
                                        "S_F_gear_B", "S_H_pinion_sim", "S_H_gear_sim",
                                        "S_F_pinion_sim", "S_F_gear_sim"};
    if (strcmp(f[0], "up") == 0)
        p->direction = GDR_SWEEP_UP;
    else if (strcmp(f[0], "down") == 0)
        p->direction = GDR_SWEEP_DOWN;
    else
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: direction is \"%s\", not up or down",
                            path, line, f[0]);
    if (p->direction == GDR_SWEEP_UP && count[GDR_SWEEP_DOWN] > 0)
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: an up row after the down rows", path,
                            line);
    char *end = NULL;
    errno = 0;
    long idx = strtol(f[1], &end, 10);
    if (end == f[1] || *end != '\0' || errno != 0 || idx < 0 ||
        (size_t)idx != count[p->direction])
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: index is \"%s\", expected %zu (the %s "
                                               "rows count from 0)",
                            path, line, f[1], count[p->direction],
                            gdr_sweep_dir_name(p->direction));
    p->index = (size_t)idx;
    double *dst[RATING_COLUMNS - 2] = {&p->pinion_speed_rpm, &p->K_v_B, &p->K_v_sim};
    for (int k = 0; k < GDR_RS_COUNT; k++)
        dst[3 + k] = &p->S[k];
    for (size_t k = 0; k < RATING_COLUMNS - 2; k++) {
        /* the speed is never missing; a K_v or S not computed is an empty cell */
        gd_status st = cell(path, line, f[2 + k], names[k], k > 0, dst[k], err);
        if (st != GD_OK)
            return st;
    }
    count[p->direction]++;
    return GD_OK;
}

gd_status gdr_rating_sweep_load(const char *path, gdr_rating_sweep *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    char *line = NULL;
    size_t cap = 0, lineno = 1, n = 0, room = 0, count[2] = {0, 0};
    gdr_rating_point *pt = NULL;
    gd_status st = GD_OK;
    ssize_t len = getline(&line, &cap, fp);
    if (len >= 0)
        chomp(line, &len);
    if (len < 0 || strcmp(line, RATING_HEADER) != 0)
        st = gd_error_set(err, GD_ERR_INPUT, "%s:1: the header is not \"%s\"", path, RATING_HEADER);
    while (st == GD_OK && (len = getline(&line, &cap, fp)) >= 0) {
        lineno++;
        /* the writer ends every line: one without its end was cut short */
        if (len == 0 || line[len - 1] != '\n') {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: the line has no end (the file is cut "
                                                 "short)",
                              path, lineno);
            break;
        }
        chomp(line, &len);
        char *f[RATING_COLUMNS];
        if (!split(line, f, RATING_COLUMNS)) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: expected %d columns", path, lineno,
                              RATING_COLUMNS);
            break;
        }
        if (n == room) {
            size_t nr = room ? 2 * room : 32;
            gdr_rating_point *q = realloc(pt, nr * sizeof *q);
            if (q == NULL) {
                st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            pt = q;
            room = nr;
        }
        st = parse_row(path, lineno, f, count, &pt[n], err);
        n += st == GD_OK;
    }
    if (st == GD_OK && ferror(fp))
        st = gd_error_set(err, GD_ERR_IO, "%s:%zu: read failed", path, lineno + 1);
    if (st == GD_OK && n == 0)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: no rows", path);
    free(line);
    fclose(fp);
    if (st != GD_OK) {
        free(pt);
        return st;
    }
    out->n = n;
    out->pt = pt;
    return GD_OK;
}

gd_status gdr_rating_sweep_match(const gdr_rating_sweep *r, const gdr_sweep *s,
                                 const char *path, gd_error *err)
{
    for (size_t i = 0; i < r->n; i++) {
        const gdr_rating_point *p = &r->pt[i];
        const gdr_sweep_branch *b = &s->branch[p->direction];
        /* the header is line 1 and the rows follow in order */
        if (!b->present || p->index >= b->n)
            return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: no %s point %zu in sweep.csv", path,
                                i + 2, gdr_sweep_dir_name(p->direction), p->index);
        const gdr_sweep_point *q = &b->pt[p->index];
        if (fabs(q->pinion_speed_rpm - p->pinion_speed_rpm) >
            1e-9 * fmax(1.0, fabs(q->pinion_speed_rpm)))
            return gd_error_set(err, GD_ERR_INPUT,
                                "%s:%zu: pinion_speed_rpm %.17g is not sweep.csv's %.17g of "
                                "that point",
                                path, i + 2, p->pinion_speed_rpm, q->pinion_speed_rpm);
    }
    return GD_OK;
}

void gdr_rating_sweep_fini(gdr_rating_sweep *s)
{
    free(s->pt);
    memset(s, 0, sizeof *s);
}
