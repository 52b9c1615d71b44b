/* gdr_sweep_results.c — reads a sweep folder (gdr_sweep_results.h):
 * sweep.csv, orders.csv and poincare.csv line by line (getline, fields split
 * at commas: no field of these files holds one), jumps.json and
 * summary.json with cJSON. Numbers are read with strtod, which gives back
 * the writer's %.17g values bit for bit.
 *
 * Every line must end in a line end (the writer's): a file cut short
 * mid-line is refused, not read with a number missing its last digits.
 *
 * The row order is checked, not assumed: up rows (index 0..n-1, ascending
 * swept value) before down rows (index 0..n-1, descending), orders.csv row
 * for row the same points, poincare.csv's periods 0..P-1 per point in the
 * points' order. A file that breaks it is rejected at the line that does,
 * so a figure never joins points in an order the solver did not mean.
 *
 * Not here: params.json and the saved response.csv files (nothing of the
 * sweep's figures or chapter needs them), and any quantity the solver did
 * not write.
 */
#define _POSIX_C_SOURCE 200809L /* getline */

#include "gdr_sweep_results.h"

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

#define SWEEP_HEADER                                                                        \
    "direction,index,pinion_speed_rpm,mesh_frequency_Hz,delta_rms_m,delta_p2p_m,"           \
    "delta_min_m,F_n_max_N,F_n_min_N,dynamic_factor,contact_loss_time_fraction,"            \
    "backside_time_fraction,periodicity,delta_order_0.5_m,delta_order_1_m,"                 \
    "delta_order_2_m,delta_order_3_m,settled,swept_value"
#define SWEEP_COLUMNS 19
#define ORDERS_HEADER                                                                       \
    "direction,index,pinion_speed_rpm,order_0.5_m,order_1_m,order_1.5_m,order_2_m,"         \
    "order_2.5_m,order_3_m,order_3.5_m,order_4_m,order_4.5_m,order_5_m,order_5.5_m,"        \
    "order_6_m,order_6.5_m,order_7_m,order_7.5_m,order_8_m"
#define ORDERS_COLUMNS (3 + GDR_SWEEP_ORDERS)
#define POINCARE_HEADER "direction,index,pinion_speed_rpm,period,delta_m,delta_dot_m_per_s"
#define POINCARE_COLUMNS 6
#define MAX_FIELDS 24

const char *gdr_sweep_dir_name(gdr_sweep_dir d)
{
    return d == GDR_SWEEP_UP ? "up" : "down";
}

bool gdr_sweep_is_speed(const gdr_sweep *s)
{
    return strcmp(s->key, "operation.pinion_speed_rpm") == 0;
}

/* ---- CSV lines -------------------------------------------------------- */

typedef struct {
    FILE *fp;
    const char *path;
    char *line;
    size_t cap;
    size_t lineno;
    char *field[MAX_FIELDS];
    size_t n_fields;
} csv_reader;

static gd_status csv_open(csv_reader *r, const char *path, const char *header, gd_error *err)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    r->fp = fopen(path, "rb");
    if (r->fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    ssize_t n = getline(&r->line, &r->cap, r->fp);
    r->lineno = 1;
    if (n > 0 && r->line[n - 1] == '\n')
        r->line[--n] = '\0';
    if (n > 0 && r->line[n - 1] == '\r')
        r->line[--n] = '\0';
    if (n < 0 || strcmp(r->line, header) != 0)
        return gd_error_set(err, GD_ERR_INPUT, "%s:1: the header is not \"%s\"", path, header);
    return GD_OK;
}

static void csv_close(csv_reader *r)
{
    if (r->fp)
        fclose(r->fp);
    free(r->line);
    memset(r, 0, sizeof *r);
}

/* The next data line split into exactly ncol fields; *eof at the end. */
static gd_status csv_next(csv_reader *r, size_t ncol, bool *eof, gd_error *err)
{
    *eof = false;
    errno = 0;
    ssize_t n = getline(&r->line, &r->cap, r->fp);
    if (n < 0) {
        if (ferror(r->fp))
            return gd_error_set(err, GD_ERR_IO, "%s:%zu: read failed: %s", r->path,
                                r->lineno + 1, strerror(errno));
        *eof = true;
        return GD_OK;
    }
    r->lineno++;
    /* The writer ends every line: one without its end is a file cut short,
     * whose last number may have lost digits and still parse. */
    if (n == 0 || r->line[n - 1] != '\n')
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: the line has no end (the file is cut "
                                               "short)",
                            r->path, r->lineno);
    r->line[--n] = '\0';
    if (n > 0 && r->line[n - 1] == '\r')
        r->line[--n] = '\0';
    r->n_fields = 0;
    char *p = r->line;
    for (;;) {
        if (r->n_fields == MAX_FIELDS)
            break;
        r->field[r->n_fields++] = p;
        char *c = strchr(p, ',');
        if (c == NULL)
            break;
        *c = '\0';
        p = c + 1;
    }
    if (r->n_fields != ncol || strchr(p, ',') != NULL)
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: expected %zu columns", r->path,
                            r->lineno, ncol);
    return GD_OK;
}

static gd_status field_number(const csv_reader *r, size_t col, const char *name, double *v,
                              gd_error *err)
{
    const char *s = r->field[col];
    char *end = NULL;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(*v))
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: %s (column %zu) is not a finite number: "
                                               "\"%s\"",
                            r->path, r->lineno, name, col + 1, s);
    return GD_OK;
}

static gd_status field_index(const csv_reader *r, size_t col, const char *name, long *v,
                             gd_error *err)
{
    const char *s = r->field[col];
    char *end = NULL;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0 || x < 0)
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: %s (column %zu) is not a whole number "
                                               ">= 0: \"%s\"",
                            r->path, r->lineno, name, col + 1, s);
    *v = x;
    return GD_OK;
}

static gd_status field_dir(const csv_reader *r, gdr_sweep_dir *d, gd_error *err)
{
    const char *s = r->field[0];
    if (strcmp(s, "up") == 0)
        *d = GDR_SWEEP_UP;
    else if (strcmp(s, "down") == 0)
        *d = GDR_SWEEP_DOWN;
    else
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: direction is \"%s\", not up or down",
                            r->path, r->lineno, s);
    return GD_OK;
}

/* ---- sweep.csv -------------------------------------------------------- */

static gd_status push_point(gdr_sweep_branch *b, size_t *cap, const gdr_sweep_point *p,
                            gd_error *err)
{
    if (b->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 64;
        gdr_sweep_point *q = realloc(b->pt, nc * sizeof *q);
        if (q == NULL)
            return gd_error_set(err, GD_ERR_NOMEM, "sweep: out of memory for %zu points", nc);
        b->pt = q;
        *cap = nc;
    }
    b->pt[b->n++] = *p;
    return GD_OK;
}

static gd_status read_sweep_csv(gdr_sweep *s, gd_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/sweep.csv", s->dir);
    csv_reader r;
    gd_status st = csv_open(&r, path, SWEEP_HEADER, err);
    size_t cap[2] = {0, 0};
    static const char *const names[SWEEP_COLUMNS] = {
        "direction", "index", "pinion_speed_rpm", "mesh_frequency_Hz", "delta_rms_m",
        "delta_p2p_m", "delta_min_m", "F_n_max_N", "F_n_min_N", "dynamic_factor",
        "contact_loss_time_fraction", "backside_time_fraction", "periodicity",
        "delta_order_0.5_m", "delta_order_1_m", "delta_order_2_m", "delta_order_3_m",
        "settled", "swept_value"};
    while (st == GD_OK) {
        bool eof;
        st = csv_next(&r, SWEEP_COLUMNS, &eof, err);
        if (st != GD_OK || eof)
            break;
        gdr_sweep_point p;
        memset(&p, 0, sizeof p);
        gdr_sweep_dir d;
        long index = 0;
        st = field_dir(&r, &d, err);
        if (st == GD_OK)
            st = field_index(&r, 1, names[1], &index, err);
        double *num[] = {&p.pinion_speed_rpm, &p.mesh_frequency_Hz, &p.delta_rms_m,
                         &p.delta_p2p_m, &p.delta_min_m, &p.F_n_max_N, &p.F_n_min_N,
                         &p.dynamic_factor, &p.contact_loss_time_fraction,
                         &p.backside_time_fraction};
        for (size_t c = 0; c < 10 && st == GD_OK; ++c)
            st = field_number(&r, 2 + c, names[2 + c], num[c], err);
        for (size_t c = 0; c < GDR_SWEEP_DELTA_ORDERS && st == GD_OK; ++c)
            st = field_number(&r, 13 + c, names[13 + c], &p.delta_order_m[c], err);
        if (st == GD_OK)
            st = field_number(&r, 18, names[18], &p.swept_value, err);
        if (st != GD_OK)
            break;
        const char *per = r.field[12];
        if (per[0] == '\0' || strlen(per) >= sizeof p.periodicity) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: periodicity \"%s\" is empty or too long",
                              path, r.lineno, per);
            break;
        }
        snprintf(p.periodicity, sizeof p.periodicity, "%s", per);
        if (strcmp(r.field[17], "1") != 0 && strcmp(r.field[17], "0") != 0) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: settled is \"%s\", not 1 or 0", path,
                              r.lineno, r.field[17]);
            break;
        }
        p.settled = r.field[17][0] == '1';
        gdr_sweep_branch *b = &s->branch[d];
        if (d == GDR_SWEEP_UP && s->branch[GDR_SWEEP_DOWN].present) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: an up row after the down rows", path,
                              r.lineno);
            break;
        }
        if ((size_t)index != b->n) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: index %ld, expected %zu (rows in order)",
                              path, r.lineno, index, b->n);
            break;
        }
        if (b->n > 0) {
            double prev = b->pt[b->n - 1].swept_value;
            bool ok = d == GDR_SWEEP_UP ? p.swept_value > prev : p.swept_value < prev;
            if (!ok) {
                st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: swept_value %.17g is not %s than "
                                                     "the row before (%.17g)",
                                  path, r.lineno, p.swept_value,
                                  d == GDR_SWEEP_UP ? "larger" : "smaller", prev);
                break;
            }
        }
        b->present = true;
        st = push_point(b, &cap[d], &p, err);
    }
    if (st == GD_OK && !s->branch[0].present && !s->branch[1].present)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: no data rows", path);
    csv_close(&r);
    return st;
}

/* The next point in file order after (d, i): *d, *i updated; false at the end. */
static bool next_point(const gdr_sweep *s, gdr_sweep_dir *d, size_t *i)
{
    for (;;) {
        if (*i < s->branch[*d].n)
            return true;
        if (*d == GDR_SWEEP_DOWN)
            return false;
        *d = GDR_SWEEP_DOWN;
        *i = 0;
    }
}

/* The row names point (d, i) with its speed, as sweep.csv has it. */
static gd_status check_point(const csv_reader *r, const gdr_sweep *s, gdr_sweep_dir d,
                             size_t i, gd_error *err)
{
    gdr_sweep_dir rd;
    long index = 0;
    double speed = 0.0;
    gd_status st = field_dir(r, &rd, err);
    if (st == GD_OK)
        st = field_index(r, 1, "index", &index, err);
    if (st == GD_OK)
        st = field_number(r, 2, "pinion_speed_rpm", &speed, err);
    if (st != GD_OK)
        return st;
    if (rd != d || (size_t)index != i || speed != s->branch[d].pt[i].pinion_speed_rpm)
        return gd_error_set(err, GD_ERR_INPUT, "%s:%zu: row %s %ld at %.17g rpm, expected "
                                               "sweep.csv's %s %zu at %.17g rpm",
                            r->path, r->lineno, gdr_sweep_dir_name(rd), index, speed,
                            gdr_sweep_dir_name(d), i, s->branch[d].pt[i].pinion_speed_rpm);
    return GD_OK;
}

static gd_status read_orders_csv(gdr_sweep *s, gd_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/orders.csv", s->dir);
    csv_reader r;
    gd_status st = csv_open(&r, path, ORDERS_HEADER, err);
    gdr_sweep_dir d = s->branch[GDR_SWEEP_UP].present ? GDR_SWEEP_UP : GDR_SWEEP_DOWN;
    size_t i = 0;
    while (st == GD_OK) {
        bool eof;
        st = csv_next(&r, ORDERS_COLUMNS, &eof, err);
        if (st != GD_OK)
            break;
        bool more = next_point(s, &d, &i);
        if (eof) {
            if (more)
                st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: ends before sweep.csv's %s %zu",
                                  path, r.lineno + 1, gdr_sweep_dir_name(d), i);
            break;
        }
        if (!more) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: more rows than sweep.csv", path,
                              r.lineno);
            break;
        }
        st = check_point(&r, s, d, i, err);
        gdr_sweep_point *p = &s->branch[d].pt[i];
        for (size_t c = 0; c < GDR_SWEEP_ORDERS && st == GD_OK; ++c) {
            char name[32];
            snprintf(name, sizeof name, "order_%g_m", GDR_SWEEP_ORDER_STEP * (double)(c + 1));
            st = field_number(&r, 3 + c, name, &p->order_m[c], err);
        }
        i++;
    }
    csv_close(&r);
    return st;
}

static gd_status push_poincare(gdr_sweep_branch *b, size_t *cap, double speed, double swept,
                               double delta, double ddot, gd_error *err)
{
    if (b->n_poincare == *cap) {
        size_t nc = *cap ? 2 * *cap : 256;
        double **arr[4] = {&b->pc_speed_rpm, &b->pc_swept_value, &b->pc_delta_m,
                           &b->pc_delta_dot_m_per_s};
        for (int k = 0; k < 4; ++k) {
            double *q = realloc(*arr[k], nc * sizeof *q);
            if (q == NULL)
                return gd_error_set(err, GD_ERR_NOMEM, "poincare: out of memory for %zu rows",
                                    nc);
            *arr[k] = q;
        }
        *cap = nc;
    }
    size_t k = b->n_poincare++;
    b->pc_speed_rpm[k] = speed;
    b->pc_swept_value[k] = swept;
    b->pc_delta_m[k] = delta;
    b->pc_delta_dot_m_per_s[k] = ddot;
    return GD_OK;
}

static gd_status read_poincare_csv(gdr_sweep *s, gd_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/poincare.csv", s->dir);
    csv_reader r;
    gd_status st = csv_open(&r, path, POINCARE_HEADER, err);
    size_t cap[2] = {0, 0};
    gdr_sweep_dir d = s->branch[GDR_SWEEP_UP].present ? GDR_SWEEP_UP : GDR_SWEEP_DOWN;
    size_t i = 0;
    bool started = false; /* point (d, i) has had its period 0 */
    while (st == GD_OK) {
        bool eof;
        st = csv_next(&r, POINCARE_COLUMNS, &eof, err);
        if (st != GD_OK || eof)
            break;
        long period = 0;
        double delta = 0.0, ddot = 0.0;
        st = field_index(&r, 3, "period", &period, err);
        if (st == GD_OK)
            st = field_number(&r, 4, "delta_m", &delta, err);
        if (st == GD_OK)
            st = field_number(&r, 5, "delta_dot_m_per_s", &ddot, err);
        if (st != GD_OK)
            break;
        if (period == 0 && started) { /* the next point begins */
            i++;
            started = false;
        }
        if (!next_point(s, &d, &i)) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: more points than sweep.csv", path,
                              r.lineno);
            break;
        }
        st = check_point(&r, s, d, i, err);
        if (st != GD_OK)
            break;
        gdr_sweep_point *p = &s->branch[d].pt[i];
        if ((size_t)period != p->poincare_count) {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%zu: period %ld, expected %zu", path,
                              r.lineno, period, p->poincare_count);
            break;
        }
        gdr_sweep_branch *b = &s->branch[d];
        if (period == 0)
            p->poincare_first = b->n_poincare;
        p->poincare_count++;
        started = true;
        st = push_poincare(b, &cap[d], p->pinion_speed_rpm, p->swept_value, delta, ddot, err);
    }
    csv_close(&r);
    return st;
}

/* ---- JSON ------------------------------------------------------------- */

static gd_status json_int(const char *path, const cJSON *o, const char *key, const char *where,
                          long lo, long *v, gd_error *err)
{
    double d = 0.0;
    gd_status st = gdr_json_number(path, o, key, where, false, &d, err);
    if (st != GD_OK)
        return st;
    if (d != floor(d) || d < (double)lo || d > 1e9)
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s%s\": %.17g is not a whole number "
                                               ">= %ld",
                            path, where, key, d, lo);
    *v = (long)d;
    return GD_OK;
}

static gd_status json_str(const char *path, const cJSON *o, const char *key, char *out,
                          size_t n, gd_error *err)
{
    const char *v = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, key));
    if (v == NULL)
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s\": missing or not a string", path,
                            key);
    if (strlen(v) >= n)
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s\": longer than %zu bytes", path,
                            key, n - 1);
    snprintf(out, n, "%s", v);
    return GD_OK;
}

static gd_status read_summary(gdr_sweep *s, gd_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", s->dir);
    cJSON *j = NULL;
    gd_status st = gd_json_read_file(path, &j, err);
    long v = 0;
    if (st == GD_OK && !cJSON_IsObject(j))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: not a JSON object", path);
    if (st == GD_OK)
        st = json_str(path, j, "key", s->key, sizeof s->key, err);
    if (st == GD_OK)
        st = json_str(path, j, "unit", s->unit, sizeof s->unit, err);
    if (st == GD_OK && (st = json_int(path, j, "points", "", 2, &v, err)) == GD_OK)
        s->points = (size_t)v;
    if (st == GD_OK && (st = json_int(path, j, "settle_periods", "", 0, &v, err)) == GD_OK)
        s->settle_periods = (int)v;
    if (st == GD_OK && (st = json_int(path, j, "record_periods", "", 1, &v, err)) == GD_OK)
        s->record_periods = (int)v;
    if (st == GD_OK && (st = json_int(path, j, "not_settled_points", "", 0, &v, err)) == GD_OK)
        s->not_settled_points = (size_t)v;
    const cJSON *dm = cJSON_GetObjectItemCaseSensitive(j, "dynamic_factor_max");
    if (st == GD_OK && !cJSON_IsObject(dm))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"dynamic_factor_max\": missing or not an "
                                             "object",
                          path);
    const char *w = "dynamic_factor_max.";
    if (st == GD_OK)
        st = gdr_json_number(path, dm, "value", w, false, &s->df_max, err);
    if (st == GD_OK)
        st = gdr_json_number(path, dm, "pinion_speed_rpm", w, false, &s->df_max_speed_rpm, err);
    if (st == GD_OK)
        st = gdr_json_number(path, dm, "swept_value", w, false, &s->df_max_swept_value, err);
    if (st == GD_OK) {
        const char *d = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(dm, "direction"));
        if (d != NULL && strcmp(d, "up") == 0)
            s->df_max_direction = GDR_SWEEP_UP;
        else if (d != NULL && strcmp(d, "down") == 0)
            s->df_max_direction = GDR_SWEEP_DOWN;
        else
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"dynamic_factor_max.direction\": not "
                                                 "\"up\" or \"down\"",
                              path);
    }
    const cJSON *fc = cJSON_GetObjectItemCaseSensitive(j, "first_contact_loss");
    if (st == GD_OK && !cJSON_IsObject(fc))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"first_contact_loss\": missing or not an "
                                             "object",
                          path);
    for (int d = 0; d < 2 && st == GD_OK; ++d) {
        s->first_contact_loss[d] = NAN;
        /* a one-direction sweep may leave the other direction out */
        const char *dn = gdr_sweep_dir_name((gdr_sweep_dir)d);
        if (cJSON_GetObjectItemCaseSensitive(fc, dn) != NULL || s->branch[d].present)
            st = gdr_json_number(path, fc, dn, "first_contact_loss.", true, &s->first_contact_loss[d],
                          err);
    }
    const cJSON *dirs = cJSON_GetObjectItemCaseSensitive(j, "directions");
    if (st == GD_OK) {
        bool want[2] = {false, false};
        const cJSON *e;
        bool ok = cJSON_IsArray(dirs);
        cJSON_ArrayForEach(e, dirs)
        {
            const char *d = cJSON_GetStringValue(e);
            if (d != NULL && strcmp(d, "up") == 0)
                want[0] = true;
            else if (d != NULL && strcmp(d, "down") == 0)
                want[1] = true;
            else
                ok = false;
        }
        if (!ok)
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"directions\": not a list of \"up\" "
                                                 "and \"down\"",
                              path);
        for (int d = 0; d < 2 && st == GD_OK; ++d)
            if (want[d] != s->branch[d].present)
                st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"directions\": %s %s, sweep.csv "
                                                     "%s",
                                  path, gdr_sweep_dir_name((gdr_sweep_dir)d),
                                  want[d] ? "listed" : "not listed",
                                  s->branch[d].present ? "has its rows" : "has no rows of it");
    }
    for (int d = 0; d < 2 && st == GD_OK; ++d)
        if (s->branch[d].present && s->branch[d].n != s->points)
            st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"points\": %zu, sweep.csv has %zu %s "
                                                 "rows",
                              path, s->points, s->branch[d].n,
                              gdr_sweep_dir_name((gdr_sweep_dir)d));
    cJSON_Delete(j);
    return st;
}

static gd_status read_jumps(gdr_sweep *s, gd_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/jumps.json", s->dir);
    cJSON *j = NULL;
    gd_status st = gd_json_read_file(path, &j, err);
    if (st == GD_OK && !cJSON_IsObject(j))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: not a JSON object", path);
    if (st == GD_OK)
        st = gdr_json_number(path, j, "threshold_relative", "", false, &s->threshold_relative, err);
    const cJSON *jumps = cJSON_GetObjectItemCaseSensitive(j, "jumps");
    const cJSON *res = cJSON_GetObjectItemCaseSensitive(j, "resonances");
    if (st == GD_OK && (!cJSON_IsArray(jumps) || !cJSON_IsArray(res)))
        st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s\": missing or not a list", path,
                          cJSON_IsArray(jumps) ? "resonances" : "jumps");
    if (st == GD_OK) {
        size_t nj = (size_t)cJSON_GetArraySize(jumps), nr = (size_t)cJSON_GetArraySize(res);
        s->jumps = calloc(nj ? nj : 1, sizeof *s->jumps);
        s->resonances = calloc(nr ? nr : 1, sizeof *s->resonances);
        if (s->jumps == NULL || s->resonances == NULL)
            st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
        char where[64];
        for (size_t i = 0; i < nj && st == GD_OK; ++i) {
            const cJSON *e = cJSON_GetArrayItem(jumps, (int)i);
            gdr_sweep_jump *q = &s->jumps[i];
            snprintf(where, sizeof where, "jumps[%zu].", i);
            st = gdr_json_number(path, e, "from", where, false, &q->from, err);
            if (st == GD_OK)
                st = gdr_json_number(path, e, "to", where, false, &q->to, err);
            if (st == GD_OK)
                st = gdr_json_number(path, e, "jump_up", where, true, &q->jump_up, err);
            if (st == GD_OK)
                st = gdr_json_number(path, e, "jump_down", where, true, &q->jump_down, err);
            if (st == GD_OK)
                st = gdr_json_number(path, e, "max_relative_difference", where, false,
                              &q->max_relative_difference, err);
            if (st == GD_OK && !(q->from < q->to))
                st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%sfrom\": %.17g is not below "
                                                     "\"to\" %.17g",
                                  path, where, q->from, q->to);
            if (st == GD_OK)
                s->n_jumps++;
        }
        for (size_t i = 0; i < nr && st == GD_OK; ++i) {
            const cJSON *e = cJSON_GetArrayItem(res, (int)i);
            gdr_sweep_resonance *q = &s->resonances[i];
            snprintf(where, sizeof where, "resonances[%zu].", i);
            long v = 0;
            st = json_int(path, e, "mode", where, 1, &v, err);
            q->mode = (int)v;
            if (st == GD_OK)
                st = gdr_json_number(path, e, "natural_frequency_Hz", where, false,
                              &q->natural_frequency_Hz, err);
            if (st == GD_OK)
                st = gdr_json_number(path, e, "pinion_speed_rpm", where, false, &q->pinion_speed_rpm,
                              err);
            const char *kind = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(e, "kind"));
            if (st == GD_OK) {
                if (kind != NULL && strcmp(kind, "primary") == 0) {
                    q->kind = GDR_RES_PRIMARY;
                    st = json_int(path, e, "harmonic", where, 1, &v, err);
                } else if (kind != NULL && strcmp(kind, "parametric") == 0) {
                    q->kind = GDR_RES_PARAMETRIC;
                    st = json_int(path, e, "n", where, 1, &v, err);
                } else {
                    st = gd_error_set(err, GD_ERR_INPUT, "%s: key \"%skind\": not \"primary\" or "
                                                         "\"parametric\"",
                                      path, where);
                }
                q->order = (int)v;
            }
            if (st == GD_OK)
                s->n_resonances++;
        }
    }
    cJSON_Delete(j);
    return st;
}

/* ---- the folder --------------------------------------------------------- */

static void branch_fini(gdr_sweep_branch *b)
{
    free(b->pt);
    free(b->pc_speed_rpm);
    free(b->pc_swept_value);
    free(b->pc_delta_m);
    free(b->pc_delta_dot_m_per_s);
    memset(b, 0, sizeof *b);
}

void gdr_sweep_fini(gdr_sweep *s)
{
    if (s == NULL)
        return;
    branch_fini(&s->branch[0]);
    branch_fini(&s->branch[1]);
    free(s->jumps);
    free(s->resonances);
    memset(s, 0, sizeof *s);
}

gd_status gdr_sweep_load(const char *dir, gdr_sweep *out, gd_error *err)
{
    assert(dir != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    gd_status st = gdr_folder_path_and_name(dir, out->dir, sizeof out->dir, out->name,
                                            sizeof out->name, "sweep", err);
    if (st != GD_OK)
        return st;
    st = read_sweep_csv(out, err);
    if (st == GD_OK)
        st = read_orders_csv(out, err);
    if (st == GD_OK)
        st = read_poincare_csv(out, err);
    for (int d = 0; d < 2 && st == GD_OK; ++d)
        for (size_t i = 0; i < out->branch[d].n && st == GD_OK; ++i)
            if (out->branch[d].pt[i].poincare_count == 0)
                st = gd_error_set(err, GD_ERR_INPUT, "%s/poincare.csv: no rows of point %s %zu",
                                  out->dir, gdr_sweep_dir_name((gdr_sweep_dir)d), i);
    if (st == GD_OK)
        st = read_summary(out, err);
    if (st == GD_OK)
        st = read_jumps(out, err);
    if (st != GD_OK)
        gdr_sweep_fini(out);
    return st;
}

/* ---- finding the sweeps ------------------------------------------------- */

_Static_assert(GDR_SWEEP_NAME_MAX == GDR_FOLDER_NAME_MAX, "the names are gdr_folders_with_file's");

gd_status gdr_sweeps_find(const char *results_dir, gdr_sweep_names *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    return gdr_folders_with_file(results_dir, "sweep.csv", &out->names, &out->count, err);
}

void gdr_sweep_names_fini(gdr_sweep_names *n)
{
    if (n == NULL)
        return;
    free(n->names);
    memset(n, 0, sizeof *n);
}
