/* gdr_review.c — the design review's numbers, badges and files
 * (gdr_review.h says what each number is read from and how a badge is
 * decided). The numbers are picked from the case's summary.json,
 * params.json and modes.json as the study wrote them; the only arithmetic
 * here is the margins (a difference and a ratio of two of them) and the
 * smallest of a rating's safety factors.
 *
 * review.csv and review.json print every number as the shortest text that
 * reads back the same double (gd_json_format_number), so that the two files
 * and the page agree and two runs give the same bytes.
 */
#include "gdr_review.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_json.h"
#include "gdr_rating_results.h"

const char *gdr_badge_name(gdr_badge b)
{
    switch (b) {
    case GDR_BADGE_PASS: return "pass";
    case GDR_BADGE_WARN: return "warn";
    case GDR_BADGE_FAIL: return "fail";
    case GDR_BADGE_NONE: break;
    }
    return "";
}

static double jnum(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

void gdr_review_limits_from_json(const cJSON *settings, gdr_review_limits *out)
{
    out->set = false;
    out->dynamic_factor_max = NAN;
    out->resonance_margin_min_percent = NAN;
    out->contact_loss_allowed = -1;
    out->safety_contact_min = NAN;
    out->safety_bending_min = NAN;
    const cJSON *r = cJSON_GetObjectItemCaseSensitive(settings, "review");
    if (!cJSON_IsObject(r))
        return;
    out->set = true;
    out->dynamic_factor_max = jnum(r, "dynamic_factor_max");
    out->resonance_margin_min_percent = jnum(r, "resonance_margin_min_percent");
    out->safety_contact_min = jnum(r, "safety_contact_min");
    out->safety_bending_min = jnum(r, "safety_bending_min");
    const cJSON *c = cJSON_GetObjectItemCaseSensitive(r, "contact_loss_allowed");
    if (cJSON_IsBool(c))
        out->contact_loss_allowed = cJSON_IsTrue(c) ? 1 : 0;
}

gdr_badge gdr_review_badge_max(double value, double limit)
{
    if (isnan(limit))
        return GDR_BADGE_NONE;
    if (isnan(value) || value > limit)
        return GDR_BADGE_FAIL;
    return value >= (1.0 - GDR_REVIEW_WARN_BAND) * limit ? GDR_BADGE_WARN : GDR_BADGE_PASS;
}

gdr_badge gdr_review_badge_min(double value, double limit)
{
    if (isnan(limit))
        return GDR_BADGE_NONE;
    if (isnan(value) || value < limit)
        return GDR_BADGE_FAIL;
    return value < (1.0 + GDR_REVIEW_WARN_BAND) * limit ? GDR_BADGE_WARN : GDR_BADGE_PASS;
}

gdr_badge gdr_review_badge_contact(int allowed, double loss_fraction, double backside_fraction,
                                   double margin_share)
{
    if (allowed < 0)
        return GDR_BADGE_NONE;
    if (allowed > 0)
        return GDR_BADGE_PASS;
    if (!(loss_fraction == 0.0 && backside_fraction == 0.0))
        return GDR_BADGE_FAIL; /* NaN included: not shown to stay in contact */
    return margin_share < GDR_REVIEW_WARN_BAND ? GDR_BADGE_WARN : GDR_BADGE_PASS;
}

static gdr_badge worst(gdr_badge a, gdr_badge b)
{
    return a > b ? a : b;
}

void gdr_review_row_compute(const gdr_case_results *c, const gdr_review_limits *lim,
                            gdr_review_row *row)
{
    memset(row, 0, sizeof *row);
    snprintf(row->case_id, sizeof row->case_id, "%s", c->info.id);
    row->speed_rpm = c->info.pinion_speed_rpm;
    row->torque_N_m = c->info.pinion_torque_N_m;
    row->dynamic_factor = row->F_n_max_N = row->F_n_min_N = NAN;
    row->contact_margin_m = row->contact_margin_share = NAN;
    row->loss_fraction = row->backside_fraction = NAN;
    row->resonance_speed_rpm = row->resonance_margin_percent = NAN;
    row->resonance_mode = -1;
    row->S_H_min_B = row->S_F_min_B = row->S_H_min_sim = row->S_F_min_sim = NAN;
    row->S_H_limit = row->S_F_limit = NAN;
    row->solved = !c->failed;
    if (c->failed)
        return;
    const gd_summary *s = &c->summary;
    row->dynamic_factor = s->dynamic_factor;
    row->F_n_max_N = s->steady[GD_SIG_F_N].max;
    row->F_n_min_N = s->steady[GD_SIG_F_N].min;
    const double D = c->info.backlash_half_m;
    row->contact_margin_m = s->steady[GD_SIG_DELTA].min - D;
    row->contact_margin_share = row->contact_margin_m / (s->steady[GD_SIG_DELTA].mean - D);
    row->loss_fraction = s->loss_fraction;
    row->backside_fraction = s->backside_fraction;
    const cJSON *p = cJSON_GetObjectItemCaseSensitive(c->summary_json, "periodicity");
    const cJSON *k = cJSON_GetObjectItemCaseSensitive(p, "class");
    snprintf(row->periodicity, sizeof row->periodicity, "%s",
             cJSON_IsString(k) ? k->valuestring : "not computed");

    const double op = jnum(c->modes_json, "operating_speed_rpm");
    const cJSON *r;
    cJSON_ArrayForEach(r, cJSON_GetObjectItemCaseSensitive(c->modes_json, "resonances"))
    {
        if (jnum(r, "harmonic") != 1.0 || !(jnum(r, "mesh_strain_share") >= GDR_REVIEW_MESH_SHARE_MIN))
            continue;
        double n = jnum(r, "speed_rpm");
        if (isnan(row->resonance_speed_rpm) ||
            fabs(n - op) < fabs(row->resonance_speed_rpm - op)) {
            row->resonance_speed_rpm = n;
            row->resonance_mode = (int)jnum(r, "mode");
        }
    }
    if (!isnan(row->resonance_speed_rpm))
        row->resonance_margin_percent = 100.0 * fabs(row->resonance_speed_rpm - op) / op;

    row->dynamic_factor_badge = gdr_review_badge_max(row->dynamic_factor, lim->dynamic_factor_max);
    /* no mesh-coupled resonance at all: nothing to keep away from */
    row->resonance_badge =
        isnan(row->resonance_speed_rpm) && !isnan(lim->resonance_margin_min_percent)
            ? GDR_BADGE_PASS
            : gdr_review_badge_min(row->resonance_margin_percent, lim->resonance_margin_min_percent);
    row->contact_badge = gdr_review_badge_contact(lim->contact_loss_allowed, row->loss_fraction,
                                                  row->backside_fraction, row->contact_margin_share);
    row->verdict = worst(worst(row->dynamic_factor_badge, row->resonance_badge), row->contact_badge);
}

double gdr_review_safety_contact_limit(const gdr_review_limits *lim)
{
    return isnan(lim->safety_contact_min) ? GDR_RATING_SAFETY_CONTACT_DEFAULT
                                          : lim->safety_contact_min;
}

double gdr_review_safety_bending_limit(const gdr_review_limits *lim)
{
    return isnan(lim->safety_bending_min) ? GDR_RATING_SAFETY_BENDING_DEFAULT
                                          : lim->safety_bending_min;
}

/* The smaller of two safety factors; NaN when either is (not computed). */
static double smaller(double a, double b)
{
    return isnan(a) || isnan(b) ? NAN : fmin(a, b);
}

void gdr_review_row_rating(const char *rating_path, const gdr_review_limits *lim,
                           gdr_review_row *row)
{
    if (!row->solved || !gdr_rating_file_exists(rating_path))
        return;
    row->S_H_limit = gdr_review_safety_contact_limit(lim);
    row->S_F_limit = gdr_review_safety_bending_limit(lim);
    gdr_rating r;
    gd_error e;
    gd_error_init(&e);
    if (gdr_rating_load(rating_path, &r, &e) != GD_OK) {
        row->rating = -1; /* the chapter says why */
        row->safety_badge = GDR_BADGE_FAIL;
        row->verdict = GDR_BADGE_FAIL;
        return;
    }
    row->rating = 1;
    const gdr_rating_stress *b = r.method_B.wheel;
    row->S_H_min_B = smaller(b[0].S_H, b[1].S_H);
    row->S_F_min_B = smaller(b[0].S_F, b[1].S_F);
    gdr_badge g = worst(gdr_review_badge_min(row->S_H_min_B, row->S_H_limit),
                        gdr_review_badge_min(row->S_F_min_B, row->S_F_limit));
    if (r.simulated.present) {
        const gdr_rating_stress *m = r.simulated.wheel;
        row->S_H_min_sim = smaller(m[0].S_H, m[1].S_H);
        row->S_F_min_sim = smaller(m[0].S_F, m[1].S_F);
        g = worst(g, worst(gdr_review_badge_min(row->S_H_min_sim, row->S_H_limit),
                           gdr_review_badge_min(row->S_F_min_sim, row->S_F_limit)));
    }
    row->safety_badge = g;
    row->verdict = worst(row->verdict, g);
    gdr_rating_fini(&r);
}

gdr_review_row *gdr_review_rows(const gdr_results *res, const gdr_review_limits *lim)
{
    if (res->count == 0)
        return NULL;
    gdr_review_row *rows = calloc(res->count, sizeof *rows);
    if (rows == NULL)
        return NULL;
    for (size_t i = 0; i < res->count; i++) {
        gdr_review_row_compute(&res->cases[i], lim, &rows[i]);
        char path[GD_PATH_MAX + GD_CASE_ID_MAX + 16];
        snprintf(path, sizeof path, "%s/%s/rating.json", res->dir, res->cases[i].info.id);
        gdr_review_row_rating(path, lim, &rows[i]);
    }
    return rows;
}

/* ---- files ------------------------------------------------------------- */

static void csv_num(gdr_buf *b, double v)
{
    gdr_buf_append(b, ",");
    if (!isfinite(v))
        return; /* an empty cell: not computed */
    char t[GD_JSON_NUMBER_MAX];
    gd_json_format_number(t, v);
    gdr_buf_append(b, t);
}

void gdr_review_csv(const gdr_review_row *rows, size_t n, gdr_buf *out)
{
    gdr_buf_append(out, "case,solved,dynamic_factor,F_n_max_N,F_n_min_N,contact_margin_m,"
                        "contact_margin_share,loss_fraction,backside_fraction,periodicity,"
                        "resonance_speed_rpm,resonance_margin_percent,dynamic_factor_verdict,"
                        "resonance_verdict,contact_verdict,verdict,S_H_min_method_B,"
                        "S_F_min_method_B,S_H_min_sim,S_F_min_sim,S_H_limit,S_F_limit,"
                        "safety_verdict\n");
    for (size_t i = 0; i < n; i++) {
        const gdr_review_row *r = &rows[i];
        /* ids are [A-Za-z0-9._-] and the classes plain words: no quoting */
        gdr_buf_printf(out, "%s,%s", r->case_id, r->solved ? "true" : "false");
        csv_num(out, r->dynamic_factor);
        csv_num(out, r->F_n_max_N);
        csv_num(out, r->F_n_min_N);
        csv_num(out, r->contact_margin_m);
        csv_num(out, r->contact_margin_share);
        csv_num(out, r->loss_fraction);
        csv_num(out, r->backside_fraction);
        gdr_buf_printf(out, ",%s", r->solved ? r->periodicity : "");
        csv_num(out, r->resonance_speed_rpm);
        csv_num(out, r->resonance_margin_percent);
        gdr_buf_printf(out, ",%s,%s,%s,%s", gdr_badge_name(r->dynamic_factor_badge),
                       gdr_badge_name(r->resonance_badge), gdr_badge_name(r->contact_badge),
                       gdr_badge_name(r->verdict));
        csv_num(out, r->S_H_min_B);
        csv_num(out, r->S_F_min_B);
        csv_num(out, r->S_H_min_sim);
        csv_num(out, r->S_F_min_sim);
        csv_num(out, r->S_H_limit);
        csv_num(out, r->S_F_limit);
        gdr_buf_printf(out, ",%s\n", gdr_badge_name(r->safety_badge));
    }
}

static cJSON *badge_or_null(gdr_badge b)
{
    return b == GDR_BADGE_NONE ? cJSON_CreateNull() : cJSON_CreateString(gdr_badge_name(b));
}

cJSON *gdr_review_json(const gdr_review_row *rows, size_t n, const gdr_review_limits *lim)
{
    cJSON *root = cJSON_CreateObject();
    bool ok = root != NULL;
    if (lim->set) {
        cJSON *l = cJSON_CreateObject();
        ok = ok && gd_json_add(root, "limits", l);
        ok = ok && gd_json_add_number(l, "dynamic_factor_max", lim->dynamic_factor_max);
        ok = ok && gd_json_add_number(l, "resonance_margin_min_percent",
                                      lim->resonance_margin_min_percent);
        ok = ok && gd_json_add(l, "contact_loss_allowed",
                               lim->contact_loss_allowed < 0
                                   ? cJSON_CreateNull()
                                   : cJSON_CreateBool(lim->contact_loss_allowed));
        ok = ok && gd_json_add_number(l, "safety_contact_min", lim->safety_contact_min);
        ok = ok && gd_json_add_number(l, "safety_bending_min", lim->safety_bending_min);
    } else {
        ok = ok && gd_json_add(root, "limits", cJSON_CreateNull());
    }
    ok = ok && gd_json_add_number(root, "warn_band", GDR_REVIEW_WARN_BAND);
    cJSON *arr = ok ? cJSON_CreateArray() : NULL;
    ok = ok && gd_json_add(root, "cases", arr);
    for (size_t i = 0; ok && i < n; i++) {
        const gdr_review_row *r = &rows[i];
        cJSON *c = cJSON_CreateObject();
        ok = gd_json_append(arr, c);
        ok = ok && gd_json_add(c, "case", cJSON_CreateString(r->case_id));
        ok = ok && gd_json_add(c, "solved", cJSON_CreateBool(r->solved));
        ok = ok && gd_json_add_number(c, "dynamic_factor", r->dynamic_factor);
        ok = ok && gd_json_add_number(c, "F_n_max_N", r->F_n_max_N);
        ok = ok && gd_json_add_number(c, "F_n_min_N", r->F_n_min_N);
        ok = ok && gd_json_add_number(c, "contact_margin_m", r->contact_margin_m);
        ok = ok && gd_json_add_number(c, "contact_margin_share", r->contact_margin_share);
        ok = ok && gd_json_add_number(c, "loss_fraction", r->loss_fraction);
        ok = ok && gd_json_add_number(c, "backside_fraction", r->backside_fraction);
        ok = ok && gd_json_add(c, "periodicity", r->solved ? cJSON_CreateString(r->periodicity)
                                                          : cJSON_CreateNull());
        ok = ok && gd_json_add_number(c, "resonance_speed_rpm", r->resonance_speed_rpm);
        ok = ok && gd_json_add_number(c, "resonance_margin_percent", r->resonance_margin_percent);
        ok = ok && gd_json_add(c, "resonance_mode", r->resonance_mode < 0
                                                        ? cJSON_CreateNull()
                                                        : cJSON_CreateNumber(r->resonance_mode));
        ok = ok && gd_json_add(c, "dynamic_factor_verdict", badge_or_null(r->dynamic_factor_badge));
        ok = ok && gd_json_add(c, "resonance_verdict", badge_or_null(r->resonance_badge));
        ok = ok && gd_json_add(c, "contact_verdict", badge_or_null(r->contact_badge));
        ok = ok && gd_json_add(c, "verdict", badge_or_null(r->verdict));
        ok = ok && gd_json_add_number(c, "S_H_min_method_B", r->S_H_min_B);
        ok = ok && gd_json_add_number(c, "S_F_min_method_B", r->S_F_min_B);
        ok = ok && gd_json_add_number(c, "S_H_min_sim", r->S_H_min_sim);
        ok = ok && gd_json_add_number(c, "S_F_min_sim", r->S_F_min_sim);
        ok = ok && gd_json_add_number(c, "S_H_limit", r->S_H_limit);
        ok = ok && gd_json_add_number(c, "S_F_limit", r->S_F_limit);
        ok = ok && gd_json_add(c, "safety_verdict", badge_or_null(r->safety_badge));
    }
    return gd_json_finish(root, ok);
}

gd_status gdr_review_write(const gdr_results *res, size_t *failed, gd_error *err)
{
    if (failed != NULL)
        *failed = 0;
    gdr_review_limits lim;
    gdr_review_limits_from_json(res->settings, &lim);
    gdr_review_row *rows = gdr_review_rows(res, &lim);
    if (rows == NULL && res->count > 0)
        return gd_error_set(err, GD_ERR_NOMEM, "%s/review.csv: out of memory", res->dir);
    gdr_buf csv = {0};
    gdr_review_csv(rows, res->count, &csv);
    cJSON *json = gdr_review_json(rows, res->count, &lim);
    char path[GD_PATH_MAX + 32];
    gd_status st = GD_OK;
    if (csv.failed || json == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s/review.csv: out of memory", res->dir);
    } else {
        snprintf(path, sizeof path, "%s/review.csv", res->dir);
        st = gd_atomic_file_write_all(path, csv.data, csv.len, err);
    }
    if (st == GD_OK) {
        snprintf(path, sizeof path, "%s/review.json", res->dir);
        st = gd_json_write_file(path, json, err);
    }
    for (size_t i = 0; failed != NULL && i < res->count; i++)
        *failed += rows[i].verdict == GDR_BADGE_FAIL;
    cJSON_Delete(json);
    gdr_buf_fini(&csv);
    free(rows);
    return st;
}
