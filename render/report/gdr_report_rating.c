/* gdr_report_rating.c — the report's load-capacity chapter: per case that
 * has a rating.json (gdr_rating_results.h; the study writes one for a case
 * file with [rating]) the verdict on flanks and roots,
 *   - the operating point the rating is for (torque, speed, nominal
 *     tangential load F_t, pitch-line velocity v, gear ratio u);
 *   - the factors table: the factors common to the pair once, then per
 *     wheel (pinion, gear) the factors and the limit and permissible
 *     stresses, every key of the file's "factors", "pinion" and "gear" in
 *     file order, with its ISO symbol (Z_H, K_Hβ, Y_δ rel T, σ_HP, ...);
 *   - the dynamic table, side by side under ISO 6336-1 method B's K_v and
 *     under the simulated K_v,sim (its definition as the file words it):
 *     K_v, K_Hα, K_Fα, the nominal and actual contact and root stresses
 *     σ_H0, σ_H, σ_F0, σ_F, the permissible σ_HP, σ_FP, and the safety
 *     factors S_H, S_F of pinion and gear with their badges against
 *     [review] safety_contact_min and safety_bending_min (the defaults of
 *     gdr_rating_results.h, "as commonly required", when the file gives
 *     none), and a verdict per K_v, the worst of its four badges.
 * The chapter is left out when no case folder has a rating.json. A sweep
 * with a rating.csv gets its safety-factor figures in the sweep chapter
 * (gdr_fig_rating.c); this chapter links to them.
 *
 * Every number is the file's as read; cells carry data-rating (the case)
 * and data-key (the dotted path into rating.json) so that a test or a
 * reader can find each in its file. Not here: any ISO 6336 arithmetic,
 * the badges' rule (gdr_review.c), the figures.
 */
#include <math.h>
#include <stddef.h> /* offsetof */
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gdr_rating_results.h"
#include "gdr_report_impl.h"
#include "gdr_sweep_results.h"

/* What each key of rating.json stands for (ISO 6336-1, -2, -3 names). A
 * key the file has and this list lacks is shown with its symbol alone. */
static const struct {
    const char *key, *meaning;
} meanings[] = {
    {"Z_H", "zone factor"},
    {"Z_E_sqrt_MPa", "elasticity factor"},
    {"Z_eps", "contact ratio factor (contact)"},
    {"Z_beta", "helix angle factor (contact)"},
    {"K_A", "application factor"},
    {"K_Hbeta", "face load factor (contact)"},
    {"K_Fbeta", "face load factor (root)"},
    {"Z_L", "lubricant factor"},
    {"Z_v", "velocity factor"},
    {"Z_R", "roughness factor (contact)"},
    {"Z_W", "work hardening factor"},
    {"Y_beta", "helix angle factor (root)"},
    {"Y_eps", "contact ratio factor (root)"},
    {"Z_B", "single pair tooth contact factor"},
    {"Z_D", "single pair tooth contact factor"},
    {"Z_NT", "life factor (contact)"},
    {"Z_X", "size factor (contact)"},
    {"Y_F", "tooth form factor"},
    {"Y_S", "stress correction factor"},
    {"Y_B", "rim thickness factor"},
    {"Y_DT", "deep tooth factor"},
    {"Y_ST", "stress correction factor of the reference test gear"},
    {"Y_NT", "life factor (root)"},
    {"Y_delta_rel_T", "relative notch sensitivity factor"},
    {"Y_R_rel_T", "relative surface factor"},
    {"Y_X", "size factor (root)"},
    {"sigma_H_lim_MPa", "allowable stress number (contact)"},
    {"sigma_F_lim_MPa", "nominal stress number (bending)"},
    {"sigma_HP_MPa", "permissible contact stress"},
    {"sigma_FP_MPa", "permissible tooth-root stress"},
};

static const char *meaning(const char *key)
{
    for (size_t i = 0; i < sizeof meanings / sizeof meanings[0]; i++)
        if (strcmp(meanings[i].key, key) == 0)
            return meanings[i].meaning;
    return "";
}

/* A key's ISO symbol as HTML: "K_Hbeta" -> K<sub>Hβ</sub>, "sigma_HP_MPa"
 * -> σ<sub>HP</sub> (MPa), "Y_delta_rel_T" -> Y<sub>δ rel T</sub>: the
 * letter before the first "_" in <var>, the rest subscript with Greek
 * names as letters and "_" as spaces; a unit suffix (_MPa, _sqrt_MPa)
 * goes in brackets after it. Keys are ASCII names of rating.json. */
static void symbol(gdr_buf *b, const char *key)
{
    static const struct {
        const char *name, *letter;
    } greek[] = {{"sigma", "σ"}, {"alpha", "α"}, {"beta", "β"}, {"gamma", "γ"},
                 {"delta", "δ"}, {"eps", "ε"}};
    char k[96];
    snprintf(k, sizeof k, "%s", key);
    const char *unit = NULL;
    size_t n = strlen(k);
    if (n > 9 && strcmp(k + n - 9, "_sqrt_MPa") == 0) {
        k[n - 9] = '\0';
        unit = "√MPa";
    } else if (n > 4 && strcmp(k + n - 4, "_MPa") == 0) {
        k[n - 4] = '\0';
        unit = "MPa";
    }
    char *us = strchr(k, '_');
    if (us != NULL)
        *us = '\0';
    gdr_buf_append(b, "<var>");
    bool letter = false;
    for (size_t g = 0; g < sizeof greek / sizeof greek[0] && !letter; g++)
        if (strcmp(k, greek[g].name) == 0) {
            gdr_buf_append(b, greek[g].letter);
            letter = true;
        }
    if (!letter)
        gdr_buf_escape(b, k);
    gdr_buf_append(b, "</var>");
    if (us != NULL && us[1] != '\0') {
        gdr_buf_append(b, "<sub>");
        for (const char *p = us + 1; *p;) {
            size_t g = 0;
            while (g < sizeof greek / sizeof greek[0] &&
                   strncmp(p, greek[g].name, strlen(greek[g].name)) != 0)
                g++;
            if (g < sizeof greek / sizeof greek[0]) {
                gdr_buf_append(b, greek[g].letter);
                p += strlen(greek[g].name);
            } else {
                char c[2] = {*p == '_' ? ' ' : *p, '\0'};
                gdr_buf_escape(b, c);
                p++;
            }
        }
        gdr_buf_append(b, "</sub>");
    }
    if (unit != NULL)
        gdr_buf_printf(b, " (%s)", unit);
}

/* A number of rating.json at key (dotted path), with its source. */
static void td(gdr_buf *b, const char *case_id, const char *key, double v, int sig, int span,
               gdr_badge g)
{
    gdr_buf_append(b, "<td class=\"num\"");
    if (span > 1)
        gdr_buf_printf(b, " colspan=\"%d\"", span);
    gdr_buf_append(b, " data-rating=\"");
    gdr_buf_escape(b, case_id);
    gdr_buf_append(b, "\" data-key=\"");
    gdr_buf_escape(b, key);
    gdr_buf_append(b, "\">");
    if (isfinite(v))
        gdr_buf_number(b, v, sig);
    else
        gdr_buf_append(b, "—");
    if (g != GDR_BADGE_NONE)
        gdr_buf_printf(b, " <span class=\"badge %s\">%s</span>", gdr_badge_name(g),
                       gdr_badge_name(g));
    gdr_buf_append(b, "</td>");
}

static double jnum(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The significant digits of a key: stresses 4, safety factors 3, else 4. */
static int digits(const char *key)
{
    return key[0] == 'S' && key[1] == '_' ? 3 : 4;
}

static void row_head(gdr_buf *b, const char *key, const char *key2, const char *what)
{
    gdr_buf_append(b, "<tr><th scope=\"row\">");
    symbol(b, key);
    if (key2 != NULL) {
        gdr_buf_append(b, " / ");
        symbol(b, key2);
    }
    gdr_buf_append(b, "</th><td>");
    gdr_buf_escape(b, what);
    gdr_buf_append(b, "</td>");
}

static void factors_table(gdr_report_ctx *ctx, gdr_buf *b, const gdr_rating *r, const char *id)
{
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(r->json, "factors");
    const cJSON *wp = cJSON_GetObjectItemCaseSensitive(r->json, "pinion");
    const cJSON *wg = cJSON_GetObjectItemCaseSensitive(r->json, "gear");
    gdr_buf cap = {0};
    gdr_buf_append(&cap, "Rating factors of case <span class=\"caseid\">");
    gdr_buf_escape(&cap, id);
    gdr_buf_append(&cap, "</span> (rating.json): the factors of the pair, then per wheel the "
                         "factors, the limit stress numbers and the permissible stresses.");
    gdr_rep_table_open_class(ctx, b, "rating", gdr_buf_str(&cap));
    gdr_buf_fini(&cap);
    gdr_buf_append(b, "<thead><tr><th>symbol</th><th>factor</th><th class=\"num\">pinion</th>"
                      "<th class=\"num\">gear</th></tr></thead><tbody>\n");
    char key[160];
    const cJSON *it;
    cJSON_ArrayForEach(it, f)
    {
        if (!cJSON_IsNumber(it) && !cJSON_IsNull(it))
            continue; /* a note or a list: not a factor */
        row_head(b, it->string, NULL, meaning(it->string));
        snprintf(key, sizeof key, "factors.%s", it->string);
        td(b, id, key, jnum(f, it->string), digits(it->string), 2, GDR_BADGE_NONE);
        gdr_buf_append(b, "</tr>\n");
    }
    /* the pinion's keys in its order; the gear's Z_D beside the pinion's Z_B */
    cJSON_ArrayForEach(it, wp)
    {
        if (!cJSON_IsNumber(it) && !cJSON_IsNull(it))
            continue;
        const char *gk = strcmp(it->string, "Z_B") == 0 &&
                                 cJSON_GetObjectItemCaseSensitive(wg, "Z_B") == NULL
                             ? "Z_D"
                             : it->string;
        row_head(b, it->string, gk == it->string ? NULL : gk, meaning(it->string));
        snprintf(key, sizeof key, "pinion.%s", it->string);
        td(b, id, key, jnum(wp, it->string), digits(it->string), 1, GDR_BADGE_NONE);
        snprintf(key, sizeof key, "gear.%s", gk);
        td(b, id, key, jnum(wg, gk), digits(gk), 1, GDR_BADGE_NONE);
        gdr_buf_append(b, "</tr>\n");
    }
    /* a gear key the pinion lacks (Z_D aside) */
    cJSON_ArrayForEach(it, wg)
    {
        if ((!cJSON_IsNumber(it) && !cJSON_IsNull(it)) ||
            cJSON_GetObjectItemCaseSensitive(wp, it->string) != NULL ||
            (strcmp(it->string, "Z_D") == 0 && cJSON_GetObjectItemCaseSensitive(wp, "Z_B")))
            continue;
        row_head(b, it->string, NULL, meaning(it->string));
        gdr_buf_append(b, "<td class=\"num\">—</td>");
        snprintf(key, sizeof key, "gear.%s", it->string);
        td(b, id, key, jnum(wg, it->string), digits(it->string), 1, GDR_BADGE_NONE);
        gdr_buf_append(b, "</tr>\n");
    }
    gdr_buf_append(b, "</tbody></table></div>\n");
}

/* The rows of the dynamic table: a quantity of each K_v (per pair or per
 * wheel) or a permissible stress of rating.json's "pinion"/"gear". */
typedef enum { Q_PAIR, Q_WHEEL, Q_PERMISSIBLE } q_kind;

static const struct {
    q_kind kind;
    const char *key, *what;
    size_t off; /* of a Q_WHEEL in gdr_rating_stress */
} dyn_rows[] = {
    {Q_PAIR, "K_v", "dynamic factor", 0},
    {Q_PAIR, "K_Halpha", "transverse load factor (contact)", 0},
    {Q_PAIR, "K_Falpha", "transverse load factor (root)", 0},
    {Q_WHEEL, "sigma_H0_MPa", "nominal contact stress", offsetof(gdr_rating_stress, sigma_H0_MPa)},
    {Q_WHEEL, "sigma_H_MPa", "contact stress", offsetof(gdr_rating_stress, sigma_H_MPa)},
    {Q_PERMISSIBLE, "sigma_HP_MPa", "permissible contact stress", 0},
    {Q_WHEEL, "S_H", "safety factor against pitting", offsetof(gdr_rating_stress, S_H)},
    {Q_WHEEL, "sigma_F0_MPa", "nominal tooth-root stress", offsetof(gdr_rating_stress, sigma_F0_MPa)},
    {Q_WHEEL, "sigma_F_MPa", "tooth-root stress", offsetof(gdr_rating_stress, sigma_F_MPa)},
    {Q_PERMISSIBLE, "sigma_FP_MPa", "permissible tooth-root stress", 0},
    {Q_WHEEL, "S_F", "safety factor against tooth breakage", offsetof(gdr_rating_stress, S_F)},
};

static double pair_value(const gdr_rating_kv *kv, const char *key)
{
    return strcmp(key, "K_v") == 0        ? kv->K_v
           : strcmp(key, "K_Halpha") == 0 ? kv->K_Halpha
                                          : kv->K_Falpha;
}

static double wheel_value(const gdr_rating_kv *kv, int w, size_t off)
{
    return *(const double *)(const void *)((const char *)&kv->wheel[w] + off);
}

static gdr_badge worst(gdr_badge a, gdr_badge b)
{
    return a > b ? a : b;
}

static void dynamic_table(gdr_report_ctx *ctx, gdr_buf *b, const gdr_rating *r, const char *id)
{
    const double lim_H = gdr_review_safety_contact_limit(&ctx->limits);
    const double lim_F = gdr_review_safety_bending_limit(&ctx->limits);
    const gdr_rating_kv *kv[2] = {&r->method_B, &r->simulated};
    static const char *const kv_key[2] = {"dynamic.method_B", "dynamic.simulated"};
    static const char *const wheel[2] = {"pinion", "gear"};
    gdr_buf cap = {0};
    gdr_buf_append(&cap, "Stresses and safety factors of case <span class=\"caseid\">");
    gdr_buf_escape(&cap, id);
    gdr_buf_append(&cap, "</span> under two dynamic factors, side by side: ISO 6336-1 method "
                         "B's <var>K</var><sub>v</sub> and the simulated "
                         "<var>K</var><sub>v,sim</sub>");
    if (r->simulated.present && r->simulated.definition[0] != '\0') {
        gdr_buf_append(&cap, " (");
        gdr_buf_escape(&cap, r->simulated.definition);
        gdr_buf_append(&cap, ")");
    }
    gdr_buf_append(&cap, ". Badges: <var>S</var><sub>H</sub> against ");
    gdr_buf_value(&cap, lim_H);
    gdr_buf_append(&cap, ", <var>S</var><sub>F</sub> against ");
    gdr_buf_value(&cap, lim_F);
    gdr_buf_append(&cap, "; a verdict per dynamic factor, the worst of its four badges.");
    gdr_rep_table_open_class(ctx, b, "rating", gdr_buf_str(&cap));
    gdr_buf_fini(&cap);
    gdr_buf_append(b, "<thead><tr><th rowspan=\"2\">symbol</th><th rowspan=\"2\">quantity</th>"
                      "<th colspan=\"2\">method B <var>K</var><sub>v</sub></th>"
                      "<th colspan=\"2\">simulated <var>K</var><sub>v,sim</sub></th></tr>\n"
                      "<tr><th class=\"num\">pinion</th><th class=\"num\">gear</th>"
                      "<th class=\"num\">pinion</th><th class=\"num\">gear</th></tr></thead>"
                      "<tbody>\n");
    gdr_badge verdict[2] = {GDR_BADGE_NONE, GDR_BADGE_NONE};
    char key[160];
    for (size_t i = 0; i < sizeof dyn_rows / sizeof dyn_rows[0]; i++) {
        row_head(b, dyn_rows[i].key, NULL, dyn_rows[i].what);
        for (int m = 0; m < 2; m++) {
            if (!kv[m]->present) {
                if (i == 0) /* one cell down the method's columns */
                    gdr_buf_printf(b, "<td colspan=\"2\" rowspan=\"%zu\">not in rating.json</td>",
                                   sizeof dyn_rows / sizeof dyn_rows[0]);
                continue;
            }
            if (dyn_rows[i].kind == Q_PAIR) {
                snprintf(key, sizeof key, "%s.%s", kv_key[m], dyn_rows[i].key);
                td(b, id, key, pair_value(kv[m], dyn_rows[i].key), 4, 2, GDR_BADGE_NONE);
                continue;
            }
            for (int w = 0; w < 2; w++) {
                if (dyn_rows[i].kind == Q_PERMISSIBLE) {
                    snprintf(key, sizeof key, "%s.%s", wheel[w], dyn_rows[i].key);
                    const cJSON *o = cJSON_GetObjectItemCaseSensitive(r->json, wheel[w]);
                    td(b, id, key, jnum(o, dyn_rows[i].key), 4, 1, GDR_BADGE_NONE);
                    continue;
                }
                double v = wheel_value(kv[m], w, dyn_rows[i].off);
                gdr_badge g = GDR_BADGE_NONE;
                if (strcmp(dyn_rows[i].key, "S_H") == 0)
                    g = gdr_review_badge_min(v, lim_H);
                else if (strcmp(dyn_rows[i].key, "S_F") == 0)
                    g = gdr_review_badge_min(v, lim_F);
                verdict[m] = worst(verdict[m], g);
                snprintf(key, sizeof key, "%s.%s.%s", kv_key[m], wheel[w], dyn_rows[i].key);
                td(b, id, key, v, digits(dyn_rows[i].key), 1, g);
            }
        }
        gdr_buf_append(b, "</tr>\n");
    }
    gdr_buf_append(b, "<tr class=\"rating-verdict\"><th scope=\"row\" colspan=\"2\">verdict</th>");
    for (int m = 0; m < 2; m++) {
        if (!kv[m]->present) {
            gdr_buf_append(b, "<td colspan=\"2\">—</td>");
            continue;
        }
        gdr_buf_printf(b, "<td colspan=\"2\" data-rating-verdict=\"%s\"><span class=\"badge %s\">%s"
                          "</span></td>",
                       m == 0 ? "method_B" : "simulated", gdr_badge_name(verdict[m]),
                       gdr_badge_name(verdict[m]));
    }
    gdr_buf_append(b, "</tr>\n</tbody></table></div>\n");
}

static void one_case(gdr_report_ctx *ctx, gdr_buf *b, const gdr_case_results *c,
                     const char *path)
{
    gdr_buf_append(b, "<section class=\"rating\" id=\"rating-");
    gdr_buf_escape(b, c->info.id);
    gdr_buf_append(b, "\">\n<h3>Case <span class=\"caseid\">");
    gdr_buf_escape(b, c->info.id);
    gdr_buf_append(b, "</span></h3>\n");
    gdr_rating r;
    gd_error e;
    gd_error_init(&e);
    if (gdr_rating_load(path, &r, &e) != GD_OK) {
        gdr_buf_append(b, "<p class=\"failed\"><strong>The rating of case <span class=\"caseid\">");
        gdr_buf_escape(b, c->info.id);
        gdr_buf_append(b, "</span> could not be read</strong> (its verdict fails): ");
        gdr_buf_escape(b, e.message);
        gdr_buf_append(b, "</p>\n</section>\n");
        return;
    }
    gdr_buf_append(b, "<p>");
    if (r.standard[0] != '\0') {
        gdr_buf_escape(b, r.standard);
        gdr_buf_append(b, ", at ");
    } else {
        gdr_buf_append(b, "At ");
    }
    gdr_buf_append(b, "<var>T</var><sub>p</sub> = ");
    gdr_buf_value(b, r.torque_N_m);
    gdr_buf_append(b, " N&#8239;m and <var>n</var><sub>p</sub> = ");
    gdr_buf_value(b, r.pinion_speed_rpm);
    gdr_buf_append(b, " rpm: nominal tangential load <var>F</var><sub>t</sub> = ");
    gdr_buf_number(b, r.F_t_N, 4);
    gdr_buf_append(b, " N, pitch-line velocity <var>v</var> = ");
    gdr_buf_number(b, r.v_m_per_s, 4);
    gdr_buf_append(b, " m/s, gear ratio <var>u</var> = ");
    gdr_buf_number(b, r.u, 4);
    gdr_buf_append(b, ".</p>\n");
    factors_table(ctx, b, &r, c->info.id);
    dynamic_table(ctx, b, &r, c->info.id);
    gdr_rating_fini(&r);
    gdr_buf_append(b, "</section>\n");
}

static void rating_path(const gdr_results *res, const gdr_case_results *c, char *out, size_t n)
{
    snprintf(out, n, "%s/%s/rating.json", res->dir, c->info.id);
}

void gdr_report_sec_rating(gdr_report_ctx *ctx, gdr_buf *b)
{
    const gdr_results *res = ctx->res;
    char path[GD_PATH_MAX + GD_CASE_ID_MAX + 16];
    size_t rated = 0;
    for (size_t i = 0; i < res->count; i++) {
        rating_path(res, &res->cases[i], path, sizeof path);
        rated += gdr_rating_file_exists(path);
    }
    if (rated == 0)
        return;
    gdr_rep_section_open(ctx, b, "rating", "Load capacity (ISO 6336)");
    gdr_buf_printf(b, "<p class=\"lead\">The load capacity of the flanks (pitting, ISO 6336-2) "
                      "and of the tooth roots (tooth breakage, ISO 6336-3) of %zu rated case%s, "
                      "as the study's rating.json gives it. Each is rated under two dynamic "
                      "factors: ISO 6336-1 method B's <var>K</var><sub>v</sub> and "
                      "<var>K</var><sub>v,sim</sub> from the simulated response; nothing here "
                      "is computed again.</p>\n",
                   rated, rated == 1 ? "" : "s");
    const double lim_H = gdr_review_safety_contact_limit(&ctx->limits);
    const double lim_F = gdr_review_safety_bending_limit(&ctx->limits);
    const bool given_H = !isnan(ctx->limits.safety_contact_min);
    const bool given_F = !isnan(ctx->limits.safety_bending_min);
    gdr_buf_append(b, "<p class=\"limits\">Minimum safety factors: <var>S</var><sub>H</sub> ≥ ");
    gdr_buf_value(b, lim_H);
    gdr_buf_append(b, given_H ? " (the case file's <code>[review]</code> "
                                "<code>safety_contact_min</code>)"
                              : " (as commonly required: the case file's <code>[review]</code> "
                                "sets no <code>safety_contact_min</code>)");
    gdr_buf_append(b, " and <var>S</var><sub>F</sub> ≥ ");
    gdr_buf_value(b, lim_F);
    gdr_buf_append(b, given_F ? " (the case file's <code>[review]</code> "
                                "<code>safety_bending_min</code>)"
                              : " (as commonly required: the case file's <code>[review]</code> "
                                "sets no <code>safety_bending_min</code>)");
    gdr_buf_printf(b, ". A safety factor below its minimum fails, one less than %.0f&#8239;%% "
                      "above it warns (README, “Design review”); a case's design-review "
                      "verdict takes the worst of them.</p>\n",
                   100.0 * GDR_REVIEW_WARN_BAND);
    for (size_t i = 0; i < res->count; i++) {
        rating_path(res, &res->cases[i], path, sizeof path);
        if (gdr_rating_file_exists(path))
            one_case(ctx, b, &res->cases[i], path);
    }
    /* the sweeps' safety factors over speed are figures of the sweep chapter */
    gdr_sweep_names names;
    gd_error local;
    gd_error_init(&local);
    if (gdr_sweeps_find(res->dir, &names, &local) == GD_OK) {
        bool any = false;
        for (size_t i = 0; i < names.count; i++) {
            char csv[GD_PATH_MAX + GDR_SWEEP_NAME_MAX + 16];
            snprintf(csv, sizeof csv, "%s/%s/rating.csv", res->dir, names.names[i]);
            if (!gdr_rating_file_exists(csv))
                continue;
            gdr_buf_append(b, any ? ", " : "<p>The safety factors over the swept speed: sweep ");
            any = true;
            gdr_buf_append(b, "<a href=\"#sweep-");
            gdr_buf_escape(b, names.names[i]);
            gdr_buf_append(b, "\"><span class=\"caseid\">");
            gdr_buf_escape(b, names.names[i]);
            gdr_buf_append(b, "</span></a>");
        }
        if (any)
            gdr_buf_append(b, " (the sweep chapter's figures, from rating.csv).</p>\n");
    }
    gdr_sweep_names_fini(&names);
    gdr_rep_section_close(b);
}
