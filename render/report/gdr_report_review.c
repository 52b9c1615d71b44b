/* gdr_report_review.c — the report's chapters that any case file gets:
 * the design-review summary at the top (gdr_review.h: the numbers and
 * their badges; when some case has a rating.json, a column and a finding
 * of its smallest safety factors, gdr_report_rating.c having the rest), one chapter per study that is not one of the paper's
 * (its cases against the keys it varies, and every figure of the study),
 * and one chapter per case outside any study.
 *
 * A study's figures are those drawn over its cases whose file name starts
 * with the study's name and "_" (gdr_figures names them so: "<study>_trend",
 * "<study>_histories", "<study>_spectra"), and the per-case figures of its
 * cases. Not here: the paper's chapters (gdr_report_tables.c,
 * gdr_report_claims.c), the sweep chapter, any figure drawing.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gdr_report_impl.h"

#define DEG (180.0 / GDR_PI)

/* ------------------------------------------------------------- badges */

static void badge(gdr_buf *b, gdr_badge g)
{
    if (g != GDR_BADGE_NONE)
        gdr_buf_printf(b, " <span class=\"badge %s\">%s</span>", gdr_badge_name(g),
                       gdr_badge_name(g));
}

/* A review number: shown times scale to sig digits, with its review.json
 * key and full value (the browser test compares them with review.json). */
static void review_cell(gdr_buf *b, const char *key, double value, double scale, int sig,
                        gdr_badge g)
{
    gdr_buf_printf(b, "<td class=\"num\" data-review=\"%s\" data-scale=\"%.17g\"", key, scale);
    if (isfinite(value))
        gdr_buf_printf(b, " data-value=\"%.17g\">", value);
    else
        gdr_buf_append(b, ">");
    if (isfinite(value))
        gdr_buf_number(b, value * scale, sig);
    else
        gdr_buf_append(b, "—");
    badge(b, g);
    gdr_buf_append(b, "</td>");
}

static double smaller(double a, double b)
{
    return isnan(b) ? a : isnan(a) ? b : fmin(a, b);
}

/* The smallest S_H and S_F of a rated case under either K_v, with the
 * rating's badge and a link to its chapter; "—" for a case without one. */
static void safety_cell(gdr_buf *b, const gdr_review_row *r)
{
    gdr_buf_append(b, "<td class=\"num\">");
    if (r->rating == 0) {
        gdr_buf_append(b, "—</td>");
        return;
    }
    gdr_buf_append(b, "<a href=\"#rating-");
    gdr_buf_escape(b, r->case_id);
    gdr_buf_append(b, "\">");
    if (r->rating < 0) {
        gdr_buf_append(b, "unreadable");
    } else {
        gdr_buf_number(b, smaller(r->S_H_min_B, r->S_H_min_sim), 3);
        gdr_buf_append(b, ", ");
        gdr_buf_number(b, smaller(r->S_F_min_B, r->S_F_min_sim), 3);
    }
    gdr_buf_append(b, "</a>");
    badge(b, r->safety_badge);
    gdr_buf_append(b, "</td>");
}

/* "Load capacity: smallest S_H ... (case), smallest S_F ... (case)". */
static void safety_finding(const gdr_report_ctx *ctx, gdr_buf *b)
{
    const gdr_review_row *h = NULL, *f = NULL;
    double sh = NAN, sf = NAN;
    size_t unreadable = 0;
    for (size_t i = 0; i < ctx->res->count; i++) {
        const gdr_review_row *r = &ctx->rows[i];
        unreadable += r->rating < 0;
        if (r->rating <= 0)
            continue;
        double vh = smaller(r->S_H_min_B, r->S_H_min_sim), vf = smaller(r->S_F_min_B, r->S_F_min_sim);
        if (!isnan(vh) && (h == NULL || vh < sh)) {
            h = r;
            sh = vh;
        }
        if (!isnan(vf) && (f == NULL || vf < sf)) {
            f = r;
            sf = vf;
        }
    }
    gdr_buf_append(b, "<li>Load capacity (<a href=\"#rating\">ISO 6336</a>, either dynamic factor):");
    if (h != NULL) {
        gdr_buf_append(b, " smallest <var>S</var><sub>H</sub> <strong>");
        gdr_buf_number(b, sh, 3);
        gdr_buf_append(b, "</strong> (<span class=\"caseid\">");
        gdr_buf_escape(b, h->case_id);
        gdr_buf_append(b, "</span>)");
    }
    if (f != NULL) {
        gdr_buf_append(b, h != NULL ? "," : "");
        gdr_buf_append(b, " smallest <var>S</var><sub>F</sub> <strong>");
        gdr_buf_number(b, sf, 3);
        gdr_buf_append(b, "</strong> (<span class=\"caseid\">");
        gdr_buf_escape(b, f->case_id);
        gdr_buf_append(b, "</span>)");
    }
    if (unreadable > 0)
        gdr_buf_printf(b, "%s %zu rating%s could not be read", h != NULL || f != NULL ? ";" : "",
                       unreadable, unreadable == 1 ? "" : "s");
    gdr_buf_append(b, ".</li>\n");
}

static void limits_text(const gdr_review_limits *l, bool rated, gdr_buf *b)
{
    if (!l->set) {
        gdr_buf_append(b, "<p class=\"limits\">The case file has no <code>[review]</code> section: the "
                          "numbers are shown without verdicts (README, “Design review”, says how to "
                          "set limits)");
        if (rated)
            gdr_buf_append(b, ", but for the safety factors of the rated cases, judged against "
                              "the minimums commonly required (<a href=\"#rating\">load "
                              "capacity</a>)");
        gdr_buf_append(b, ".</p>\n");
        return;
    }
    gdr_buf_append(b, "<p class=\"limits\">Limits of the case file's <code>[review]</code>: ");
    bool any = false;
    if (!isnan(l->dynamic_factor_max)) {
        gdr_buf_append(b, "dynamic factor at most ");
        gdr_buf_value(b, l->dynamic_factor_max);
        any = true;
    }
    if (!isnan(l->resonance_margin_min_percent)) {
        gdr_buf_printf(b, "%sthe nearest first-harmonic mesh resonance at least ", any ? "; " : "");
        gdr_buf_value(b, l->resonance_margin_min_percent);
        gdr_buf_append(b, "&#8239;% of the operating speed away");
        any = true;
    }
    if (l->contact_loss_allowed >= 0) {
        gdr_buf_printf(b, "%scontact loss %s", any ? "; " : "",
                       l->contact_loss_allowed ? "allowed" : "not allowed");
        any = true;
    }
    if (!any)
        gdr_buf_append(b, "none set");
    gdr_buf_printf(b, ". A badge says <span class=\"badge warn\">warn</span> within %.0f&#8239;%% of "
                      "a limit: a dynamic factor of at least %.0f&#8239;%% of its limit, a resonance "
                      "margin below %.0f&#8239;%% of its limit, a contact margin below %.0f&#8239;%% "
                      "of the mean deflection; beyond the limit it fails. A case's verdict is its "
                      "worst badge.</p>\n",
                   100.0 * GDR_REVIEW_WARN_BAND, 100.0 * (1.0 - GDR_REVIEW_WARN_BAND),
                   100.0 * (1.0 + GDR_REVIEW_WARN_BAND), 100.0 * GDR_REVIEW_WARN_BAND);
}

static size_t audit_pass(const cJSON *audit, size_t *total)
{
    size_t pass = 0;
    *total = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(audit, "cases"))
    {
        static const char *k[] = {"half_step", "adaptive", "energy", "periodicity"};
        for (int i = 0; i < 4; i++) {
            (*total)++;
            if (cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(
                    cJSON_GetObjectItemCaseSensitive(c, k[i]), "pass")))
                pass++;
        }
    }
    return pass;
}

void gdr_report_sec_summary(gdr_report_ctx *ctx, gdr_buf *b)
{
    const gdr_results *res = ctx->res;
    const gdr_review_limits *lim = &ctx->limits;
    gdr_rep_section_open(ctx, b, "summary", "Design review");
    /* speed and torque only when they differ between cases (one screen) */
    bool speeds = false, torques = false;
    for (size_t i = 1; i < res->count; i++) {
        speeds = speeds || res->cases[i].info.pinion_speed_rpm != res->cases[0].info.pinion_speed_rpm;
        torques = torques || res->cases[i].info.pinion_torque_N_m != res->cases[0].info.pinion_torque_N_m;
    }
    const char *in = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(res->provenance, "input_path"));
    const char *base = in ? strrchr(in, '/') : NULL;
    gdr_buf_printf(b, "<p class=\"lead\">%zu case%s", res->count, res->count == 1 ? "" : "s");
    if (in != NULL) {
        gdr_buf_append(b, " of <code>");
        gdr_buf_escape(b, base ? base + 1 : in);
        gdr_buf_append(b, "</code>");
    }
    if (res->count > 0 && (!speeds || !torques)) {
        gdr_buf_append(b, " at ");
        if (!speeds) {
            gdr_buf_value(b, res->cases[0].info.pinion_speed_rpm);
            gdr_buf_append(b, " rpm");
        }
        if (!torques) {
            gdr_buf_append(b, !speeds ? " and " : "");
            gdr_buf_value(b, res->cases[0].info.pinion_torque_N_m);
            gdr_buf_append(b, " N&#8239;m");
        }
    }
    gdr_buf_append(b, ", each solved as a 6-DOF bending–torsion–axial model of one helical pair with "
                      "time-varying mesh stiffness and backlash; per case the numbers a design review "
                      "checks first, read from the case's files.");
    if (ctx->paper)
        gdr_buf_append(b, " The case file reproduces a published study: the "
                          "<a href=\"#paper\">paper chapter</a> compares.");
    gdr_buf_append(b, "</p>\n");
    if (res->failed_count > 0) {
        /* The study went on without them; say so before anything else. */
        if (res->failed_count == res->count)
            gdr_buf_printf(b, "<div class=\"failures\"><p><strong>Every case (%zu) failed</strong>: "
                              "nothing below comes from a solved case; the tables, figures and "
                              "claims that need one say so.</p>\n",
                           res->count);
        else
            gdr_buf_printf(b, "<div class=\"failures\"><p><strong>%zu of %zu cases failed</strong>; "
                              "everything below is drawn from the other %zu, and every figure, table "
                              "and claim that needs a failed case says so.</p>\n",
                           res->failed_count, res->count, res->count - res->failed_count);
        gdr_rep_failed_notes(res, b, NULL, "this report");
        gdr_buf_append(b, "</div>\n");
    }
    /* the load capacity's column and finding only when some case is rated
     * (gdr_report_rating.c) */
    bool rated = false;
    for (size_t i = 0; i < res->count && ctx->rows; i++)
        rated = rated || ctx->rows[i].rating != 0;
    limits_text(lim, rated, b);
    /* cases solved once for another of the same operating point (provenance.json "same_as") */
    const cJSON *pc;
    bool twin = false;
    cJSON_ArrayForEach(pc, cJSON_GetObjectItemCaseSensitive(res->provenance, "cases"))
    {
        const char *as = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(pc, "same_as"));
        const char *id = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(pc, "id"));
        if (as == NULL || id == NULL)
            continue;
        gdr_buf_append(b, twin ? "; " : "<p class=\"twins\">Solved once for two cases: ");
        twin = true;
        gdr_buf_append(b, "<span class=\"caseid\">");
        gdr_buf_escape(b, id);
        gdr_buf_append(b, "</span> is the operating point of <span class=\"caseid\">");
        gdr_buf_escape(b, as);
        gdr_buf_append(b, "</span>");
    }
    if (twin)
        gdr_buf_append(b, ". Its folder holds the same results under its own id (README, "
                          "“Output files”).</p>\n");

    /* Headline: the largest dynamic factor and the verdict counts. */
    size_t count[4] = {0};
    const gdr_review_row *top = NULL;
    size_t loss = 0;
    for (size_t i = 0; i < res->count && ctx->rows; i++) {
        const gdr_review_row *r = &ctx->rows[i];
        if (!r->solved)
            continue;
        count[r->verdict]++;
        if (top == NULL || r->dynamic_factor > top->dynamic_factor)
            top = r;
        loss += r->loss_fraction > 0.0 || r->backside_fraction > 0.0;
    }
    gdr_buf_append(b, "<ul class=\"findings\">\n");
    if (top != NULL) {
        gdr_buf_append(b, "<li>Largest dynamic factor: <strong>");
        gdr_buf_number(b, top->dynamic_factor, 3);
        gdr_buf_append(b, "</strong> (case <span class=\"caseid\">");
        gdr_buf_escape(b, top->case_id);
        gdr_buf_append(b, "</span>, ");
        gdr_buf_value(b, top->speed_rpm);
        gdr_buf_append(b, " rpm, ");
        gdr_buf_value(b, top->torque_N_m);
        gdr_buf_append(b, " N&#8239;m).</li>\n");
        gdr_buf_printf(b, "<li>%s</li>\n",
                       loss == 0 ? "The teeth stay in contact in every solved case."
                                 : "The teeth lose contact (or touch on the back side) in some cases: "
                                   "see the contact columns.");
        if (lim->set)
            gdr_buf_printf(b, "<li>Verdicts: <span class=\"badge pass\">%zu pass</span> "
                              "<span class=\"badge warn\">%zu warn</span> "
                              "<span class=\"badge fail\">%zu fail</span>.</li>\n",
                           count[GDR_BADGE_PASS], count[GDR_BADGE_WARN], count[GDR_BADGE_FAIL]);
    }
    if (rated)
        safety_finding(ctx, b);
    size_t at = 0, ap = audit_pass(res->audit, &at);
    if (at > 0)
        gdr_buf_printf(b, "<li>Numerics: %zu of %zu <a href=\"#audit\">audit</a> checks pass.</li>\n", ap, at);
    gdr_buf_append(b, "</ul>\n");

    gdr_rep_table_open_class(ctx, b, "review",
                             "Design review per case (also <a href=\"review.csv\">review.csv</a> and "
                             "<a href=\"review.json\">review.json</a>). Contact margin = min δ − "
                             "<var>D</var> over the steady window, and as a share of the mean tooth "
                             "deflection mean δ − <var>D</var>; contact-loss and back-side time shares = "
                             "shares of the steady time (from the integration steps, crossings "
                             "interpolated) with |δ − <var>e</var>| ≤ <var>D</var> and δ − <var>e</var> "
                             "&lt; −<var>D</var> (<var>e</var> the transmission-error excitation, 0 "
                             "without one); nearest "
                             "resonance = the first mesh harmonic of a mode with at least 1&#8239;% of its "
                             "strain energy in the mesh (<a href=\"#modes\">modes</a>), margin = "
                             "|<var>n</var><sub>res</sub> − <var>n</var>| / <var>n</var>.");
    gdr_buf_append(b, "<thead><tr><th>case</th>");
    if (speeds)
        gdr_buf_append(b, "<th class=\"num\">speed (rpm)</th>");
    if (torques)
        gdr_buf_append(b, "<th class=\"num\"><var>T<sub>p</sub></var> (N&#8239;m)</th>");
    gdr_buf_append(b, "<th class=\"num\">dynamic factor</th>"
                      "<th class=\"num\">max <var>F<sub>n</sub></var> (N)</th>"
                      "<th class=\"num\">min <var>F<sub>n</sub></var> (N)</th>"
                      "<th class=\"num\">contact margin (μm)</th><th class=\"num\">of mean δ (%)</th>"
                      "<th class=\"num\">contact-loss time share (%)</th><th class=\"num\">back-side time share (%)</th>"
                      "<th>periodicity</th><th class=\"num\">nearest resonance (rpm)</th>"
                      "<th class=\"num\">margin (%)</th>");
    if (rated)
        gdr_buf_append(b, "<th class=\"num\">smallest <var>S</var><sub>H</sub>, "
                          "<var>S</var><sub>F</sub></th>");
    gdr_buf_append(b, "<th>verdict</th></tr></thead><tbody>\n");
    const int failed_span = rated ? 12 : 11;
    for (size_t i = 0; i < res->count && ctx->rows; i++) {
        const gdr_case_results *c = &res->cases[i];
        const gdr_review_row *r = &ctx->rows[i];
        gdr_buf_append(b, "<tr data-review-case=\"");
        gdr_buf_escape(b, c->info.id);
        gdr_buf_append(b, "\"><th scope=\"row\"><span class=\"caseid\">");
        gdr_buf_escape(b, c->info.id);
        gdr_buf_append(b, "</span></th>");
        if (speeds)
            gdr_rep_td_value(b, c->info.pinion_speed_rpm);
        if (torques)
            gdr_rep_td_value(b, c->info.pinion_torque_N_m);
        if (!r->solved) {
            gdr_buf_printf(b, "<td colspan=\"%d\" class=\"failed\"><strong>failed</strong>: ", failed_span);
            gdr_buf_escape(b, c->failure);
            gdr_buf_append(b, "</td></tr>\n");
            continue;
        }
        review_cell(b, "dynamic_factor", r->dynamic_factor, 1.0, 3, r->dynamic_factor_badge);
        review_cell(b, "F_n_max_N", r->F_n_max_N, 1.0, 4, GDR_BADGE_NONE);
        review_cell(b, "F_n_min_N", r->F_n_min_N, 1.0, 4, GDR_BADGE_NONE);
        review_cell(b, "contact_margin_m", r->contact_margin_m, 1e6, 3, GDR_BADGE_NONE);
        review_cell(b, "contact_margin_share", r->contact_margin_share, 100.0, 3, GDR_BADGE_NONE);
        review_cell(b, "loss_fraction", r->loss_fraction, 100.0, 3, GDR_BADGE_NONE);
        review_cell(b, "backside_fraction", r->backside_fraction, 100.0, 3, r->contact_badge);
        gdr_rep_td_text(b, r->periodicity);
        review_cell(b, "resonance_speed_rpm", r->resonance_speed_rpm, 1.0, 4, GDR_BADGE_NONE);
        review_cell(b, "resonance_margin_percent", r->resonance_margin_percent, 1.0, 3,
                    r->resonance_badge);
        if (rated)
            safety_cell(b, r);
        gdr_buf_append(b, "<td>");
        if (r->verdict == GDR_BADGE_NONE)
            gdr_buf_append(b, "—");
        badge(b, r->verdict);
        gdr_buf_append(b, "</td></tr>\n");
    }
    gdr_buf_append(b, "</tbody></table></div>\n");
    gdr_rep_section_close(b);
}

/* ------------------------------------------------------------- studies */

/* The inputs a study may vary, with their units, as derived.json holds them. */
typedef struct {
    const char *key, *name_html;
    double scale;
    double (*get)(const gdr_case_info *);
} varied_key;

static double v_speed(const gdr_case_info *m) { return m->pinion_speed_rpm; }
static double v_torque(const gdr_case_info *m) { return m->pinion_torque_N_m; }
static double v_helix(const gdr_case_info *m) { return m->helix_angle_rad; }
static double v_backlash(const gdr_case_info *m) { return m->backlash_m; }
static double v_module(const gdr_case_info *m) { return m->normal_module_m; }
static double v_kmean(const gdr_case_info *m) { return m->stiffness.mean_N_per_m; }
static double v_kamp(const gdr_case_info *m) { return m->stiffness.amplitude_N_per_m; }
static double v_zeta_m(const gdr_case_info *m) { return m->mesh_damping_ratio; }
static double v_zeta_s(const gdr_case_info *m) { return m->support_damping_ratio; }
static double v_bp(const gdr_case_info *m) { return m->pinion_face_width_m; }

static const varied_key varied_keys[] = {
    {"operation.pinion_speed_rpm", "speed (rpm)", 1.0, v_speed},
    {"operation.pinion_torque_N_m", "<var>T<sub>p</sub></var> (N&#8239;m)", 1.0, v_torque},
    {"pair.helix_angle_deg", "β (°)", DEG, v_helix},
    {"pair.backlash_um", "2<var>D</var> (μm)", 1e6, v_backlash},
    {"pair.normal_module_mm", "<var>m<sub>n</sub></var> (mm)", 1e3, v_module},
    {"pinion.face_width_mm", "<var>b<sub>p</sub></var> (mm)", 1e3, v_bp},
    {"stiffness.mean_N_per_m", "<var>k</var><sub>mean</sub> (N/m)", 1.0, v_kmean},
    {"stiffness.amplitude_N_per_m", "<var>k</var><sub>amp</sub> (N/m)", 1.0, v_kamp},
    {"damping.mesh_ratio", "ζ<sub>m</sub>", 1.0, v_zeta_m},
    {"damping.support_ratio", "ζ<sub>b</sub>", 1.0, v_zeta_s},
};
#define N_VARIED (sizeof varied_keys / sizeof varied_keys[0])

/* Which of varied_keys differ between the cases idx[0..n) (failed ones too). */
static size_t find_varied(const gdr_results *res, const char *study, size_t *which)
{
    size_t nv = 0;
    for (size_t k = 0; k < N_VARIED; k++) {
        bool first = true, differs = false;
        double v0 = 0.0;
        for (size_t i = 0; i < res->count; i++) {
            if (strcmp(res->cases[i].info.study, study) != 0)
                continue;
            double v = varied_keys[k].get(&res->cases[i].info);
            if (first)
                v0 = v;
            differs = differs || (!first && v != v0);
            first = false;
        }
        if (differs)
            which[nv++] = k;
    }
    return nv;
}

/* Whether figure f is one of study's own (see the header). */
static bool study_figure(const gdr_figure_info *f, const char *study)
{
    size_t n = strlen(study);
    return f->case_id[0] == '\0' && strncmp(f->name, study, n) == 0 && f->name[n] == '_' &&
           f->section != GDR_SECTION_STIFFNESS && f->section != GDR_SECTION_MODES;
}

static void one_study(gdr_report_ctx *ctx, gdr_buf *b, const char *study)
{
    const gdr_results *res = ctx->res;
    size_t idx[GDR_REPORT_CASES_MAX];
    size_t n = gdr_rep_study_cases(res, study, idx, GDR_REPORT_CASES_MAX);
    char id[GD_CASE_ID_MAX + 8];
    snprintf(id, sizeof id, "study-%s", study);
    gdr_buf title = {0};
    gdr_buf_append(&title, "Study <code>");
    gdr_buf_escape(&title, study);
    gdr_buf_append(&title, "</code>");
    gdr_rep_section_open(ctx, b, id, gdr_buf_str(&title));
    gdr_buf_fini(&title);
    gdr_rep_failed_notes(res, b, study, "this study's table and figures");
    size_t which[N_VARIED];
    size_t nv = find_varied(res, study, which);
    gdr_buf_printf(b, "<p>%zu solved case%s", n, n == 1 ? "" : "s");
    if (nv > 0) {
        gdr_buf_append(b, " varying ");
        for (size_t k = 0; k < nv; k++)
            gdr_buf_printf(b, "%s<code>%s</code>", k == 0 ? "" : k + 1 == nv ? " and " : ", ",
                           varied_keys[which[k]].key);
    }
    gdr_buf_append(b, ".");
    /* The trend of the dynamic factor over every point, not only the ends. */
    const gdr_case_results *hi = NULL, *lo = NULL;
    for (size_t k = 0; k < n; k++) {
        const gdr_case_results *c = &res->cases[idx[k]];
        if (hi == NULL || c->summary.dynamic_factor > hi->summary.dynamic_factor)
            hi = c;
        if (lo == NULL || c->summary.dynamic_factor < lo->summary.dynamic_factor)
            lo = c;
    }
    if (hi != NULL && n > 1) {
        gdr_buf_append(b, " Over the study the dynamic factor runs from ");
        gdr_buf_number(b, lo->summary.dynamic_factor, 3);
        gdr_buf_append(b, " (<span class=\"caseid\">");
        gdr_buf_escape(b, lo->info.id);
        gdr_buf_append(b, "</span>) to ");
        gdr_buf_number(b, hi->summary.dynamic_factor, 3);
        gdr_buf_append(b, " (<span class=\"caseid\">");
        gdr_buf_escape(b, hi->info.id);
        gdr_buf_append(b, "</span>).");
    }
    gdr_buf_append(b, "</p>\n");
    gdr_rep_damping_note(res, b, idx, n);
    if (n > 0) {
        gdr_rep_table_open(ctx, b, "The study's cases: steady-state amplitudes (half "
                                   "peak-to-peak), the dynamic factor, the contact-loss and "
                                   "back-side time shares (of the steady time, from the "
                                   "integration steps with interpolated crossings), the impacts "
                                   "per mesh period (drive side, back side) and their class.");
        gdr_buf_append(b, "<thead><tr><th>case</th>");
        for (size_t k = 0; k < nv; k++)
            gdr_buf_printf(b, "<th class=\"num\">%s</th>", varied_keys[which[k]].name_html);
        gdr_buf_append(b, "<th class=\"num\">dynamic factor</th>"
                          "<th class=\"num\"><var>F<sub>n</sub></var> amplitude (N)</th>"
                          "<th class=\"num\">δ amplitude (μm)</th>"
                          "<th class=\"num\"><var>y<sub>p</sub></var> amplitude (μm)</th>"
                          "<th class=\"num\">θ<sub>p</sub> amplitude (rad)</th>"
                          "<th class=\"num\">contact-loss time share</th>"
                          "<th class=\"num\">back-side time share</th>"
                          "<th class=\"num\">impacts per <var>T<sub>m</sub></var>: drive, back</th>"
                          "<th>impacts</th>"
                          "<th>periodicity</th></tr></thead><tbody>\n");
        for (size_t k = 0; k < n; k++) {
            const gdr_case_results *c = &res->cases[idx[k]];
            gdr_buf_append(b, "<tr><th scope=\"row\"><span class=\"caseid\">");
            gdr_buf_escape(b, c->info.id);
            gdr_buf_append(b, "</span></th>");
            for (size_t j = 0; j < nv; j++)
                gdr_rep_td_value(b, varied_keys[which[j]].get(&c->info) * varied_keys[which[j]].scale);
            gdr_rep_td_src(b, c, "summary", "dynamic_factor", c->summary.dynamic_factor, 1.0, 3);
            gdr_rep_td_stat(b, c, GD_SIG_F_N, GDR_STAT_AMP, 1.0, 3);
            gdr_rep_td_stat(b, c, GD_SIG_DELTA, GDR_STAT_AMP, 1e6, 3);
            gdr_rep_td_stat(b, c, GD_SIG_Y_P, GDR_STAT_AMP, 1e6, 3);
            gdr_rep_td_stat(b, c, GD_SIG_TH_P, GDR_STAT_AMP, 1.0, 3);
            gdr_rep_td_src(b, c, "summary", "contact.loss_fraction", c->summary.loss_fraction, 1.0, 3);
            gdr_rep_td_src(b, c, "summary", "contact.backside_fraction",
                           c->summary.backside_fraction, 1.0, 3);
            gdr_rep_td_impacts(b, c, GDR_IMPACT_COUNTS | GDR_IMPACT_CLASS);
            const cJSON *p = cJSON_GetObjectItemCaseSensitive(c->summary_json, "periodicity");
            const cJSON *cl = cJSON_GetObjectItemCaseSensitive(p, "class");
            gdr_rep_td_text(b, cJSON_IsString(cl) ? cl->valuestring : "not computed");
            gdr_buf_append(b, "</tr>\n");
        }
        gdr_buf_append(b, "</tbody></table></div>\n");
    }
    /* every figure of the study, then its cases' own */
    bool any = false;
    for (size_t i = 0; ctx->figs && i < ctx->figs->count; i++) {
        const gdr_figure_info *f = &ctx->figs->items[i];
        if (!study_figure(f, study))
            continue;
        if (!any)
            gdr_buf_append(b, "<div class=\"figs\">\n");
        any = true;
        gdr_rep_one_figure(ctx, b, f);
    }
    if (any)
        gdr_buf_append(b, "</div>\n");
    gdr_rep_case_figures(ctx, b, idx, n);
    gdr_rep_section_close(b);
}

void gdr_report_sec_studies(gdr_report_ctx *ctx, gdr_buf *b)
{
    const gdr_results *res = ctx->res;
    for (size_t i = 0; i < res->count; i++) {
        const char *s = res->cases[i].info.study;
        if (s[0] == '\0' || (ctx->paper && (strcmp(s, "helix") == 0 || strcmp(s, "torque") == 0)))
            continue; /* the paper's two studies have their own chapters */
        bool seen = false;
        for (size_t j = 0; j < i && !seen; j++)
            seen = strcmp(res->cases[j].info.study, s) == 0;
        if (!seen)
            one_study(ctx, b, s);
    }
}

/* --------------------------------------------------------------- cases */

void gdr_report_sec_cases(gdr_report_ctx *ctx, gdr_buf *b)
{
    const gdr_results *res = ctx->res;
    for (size_t i = 0; i < res->count; i++) {
        const gdr_case_results *c = &res->cases[i];
        if (c->info.study[0] != '\0')
            continue;
        char id[GD_CASE_ID_MAX + 8];
        snprintf(id, sizeof id, "case-%s", c->info.id);
        gdr_buf title = {0};
        gdr_buf_append(&title, "Case <code>");
        gdr_buf_escape(&title, c->info.id);
        gdr_buf_append(&title, "</code>");
        gdr_rep_section_open(ctx, b, id, gdr_buf_str(&title));
        gdr_buf_fini(&title);
        if (c->info.title[0] != '\0') {
            gdr_buf_append(b, "<p>");
            gdr_buf_escape(b, c->info.title);
            gdr_buf_append(b, "</p>\n");
        }
        if (c->failed) {
            gdr_rep_failed_notes(res, b, "", "this report");
            gdr_rep_section_close(b);
            continue;
        }
        gdr_rep_table_open_class(ctx, b, "kv", "The case's operating point and steady state.");
        gdr_buf_append(b, "<tbody>\n<tr><th scope=\"row\">speed (rpm)</th>");
        gdr_rep_td_value(b, c->info.pinion_speed_rpm);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\"><var>T<sub>p</sub></var> (N&#8239;m)</th>");
        gdr_rep_td_src(b, c, "params", "pinion.torque_N_m", c->info.pinion.torque_N_m, 1.0, 0);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">β (°)</th>");
        gdr_rep_td_value(b, gdr_rep_helix_deg(c));
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">mesh frequency (Hz)</th>");
        gdr_rep_td_src(b, c, "summary", "mesh_frequency_Hz", c->summary.mesh_frequency_Hz, 1.0, 4);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">mean δ (μm)</th>");
        gdr_rep_td_stat(b, c, GD_SIG_DELTA, GDR_STAT_MEAN, 1e6, 4);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">δ amplitude (μm)</th>");
        gdr_rep_td_stat(b, c, GD_SIG_DELTA, GDR_STAT_AMP, 1e6, 3);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">mean <var>F<sub>n</sub></var> (N)</th>");
        gdr_rep_td_stat(b, c, GD_SIG_F_N, GDR_STAT_MEAN, 1.0, 4);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\"><var>F<sub>n</sub></var> amplitude (N)</th>");
        gdr_rep_td_stat(b, c, GD_SIG_F_N, GDR_STAT_AMP, 1.0, 3);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">dynamic factor</th>");
        gdr_rep_td_src(b, c, "summary", "dynamic_factor", c->summary.dynamic_factor, 1.0, 4);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">contact-loss time share (%)</th>");
        gdr_rep_td_src(b, c, "summary", "contact.loss_fraction", c->summary.loss_fraction, 100.0, 3);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">back-side time share (%)</th>");
        gdr_rep_td_src(b, c, "summary", "contact.backside_fraction", c->summary.backside_fraction,
                       100.0, 3);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">impacts per mesh period: drive side, "
                          "back side</th>");
        gdr_rep_td_impacts(b, c, GDR_IMPACT_COUNTS);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">impacts</th>");
        gdr_rep_td_impacts(b, c, GDR_IMPACT_CLASS);
        gdr_buf_append(b, "</tr>\n<tr><th scope=\"row\">mesh damping</th>");
        gdr_rep_td_text(b, gdr_rep_damping_form(&c->info));
        gdr_buf_append(b, "</tr>\n</tbody></table></div>\n");
        gdr_buf_append(b, "<p class=\"note\">Time shares are of the steady time, from the "
                          "integration steps with the contact crossings interpolated (not of "
                          "the stored rows).</p>\n");
        size_t one = i;
        gdr_rep_case_figures(ctx, b, &one, 1);
        gdr_rep_section_close(b);
    }
}
