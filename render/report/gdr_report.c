/* gdr_report.c — the report: its sections in order, the summary that
 * draws on the claims check, the template fill, and the two files
 * (index.html, report.css) written atomically beside the figures.
 *
 * Which chapters: the design review, the load capacity, the studies and
 * the cases always (each only with content); the paper's chapters only when the case file
 * has [reproduces] (report_settings.json). The navigation lists exactly
 * the chapters written (gdr_rep_section_open).
 *
 * The page is one template (templates/report.html, compiled in) with slots
 * for the title, the navigation and the body; the sections are built here
 * and in gdr_report_*.c. Deterministic: nothing but the provenance's date
 * and timings (between GDR_REPORT_VOLATILE_BEGIN/_END) depends on the run.
 */
#include "gdr_report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "geardyn/version.h"
#include "gdr_report_impl.h"

void gdr_report_options_default(gdr_report_options *opt)
{
    opt->draw_s = -1.0;
    opt->animation_rel_dir = NULL;
    opt->animation_s = -1.0;
}

const char *gdr_report_css(size_t *len)
{
    if (len)
        *len = gdr_template_report_css_len;
    return (const char *)gdr_template_report_css;
}

static const gdr_claim_result *claim(const gdr_report_ctx *ctx, const char *id)
{
    for (size_t i = 0; i < GDR_PAPER_CLAIMS; i++)
        if (strcmp(gdr_paper_claims[i].id, id) == 0)
            return ctx->claims[i].verdict == GDR_VERDICT_NOT_COMPUTED ? NULL : &ctx->claims[i];
    return NULL;
}

static const gdr_paper_claim *paper_claim(const char *id)
{
    for (size_t i = 0; i < GDR_PAPER_CLAIMS; i++)
        if (strcmp(gdr_paper_claims[i].id, id) == 0)
            return &gdr_paper_claims[i];
    return NULL;
}

/* A claim that a failed case kept from being evaluated, or NULL. */
static const gdr_case_results *claim_failed_case(const gdr_report_ctx *ctx, const char *id)
{
    for (size_t i = 0; i < GDR_PAPER_CLAIMS; i++)
        if (strcmp(gdr_paper_claims[i].id, id) == 0)
            return ctx->claims[i].failed_case;
    return NULL;
}

/* "<li>what: not evaluated (case X failed).</li>" when a failed case kept
 * claim id from being evaluated; whether it wrote that. */
static bool failed_finding(gdr_report_ctx *ctx, gdr_buf *b, const char *id, const char *what_html)
{
    const gdr_case_results *f = claim_failed_case(ctx, id);
    if (f == NULL)
        return false;
    gdr_buf_printf(b, "<li>%s: <strong>not evaluated (case <span class=\"caseid\">", what_html);
    gdr_buf_escape(b, f->info.id);
    gdr_buf_printf(b, "</span> failed)</strong> (<a href=\"#claim-%s\">claim</a>).</li>\n", id);
    return true;
}

static void ratio_finding(gdr_report_ctx *ctx, gdr_buf *b, const char *id, const char *what_html)
{
    if (failed_finding(ctx, b, id, what_html))
        return;
    const gdr_claim_result *r = claim(ctx, id);
    const gdr_paper_claim *p = paper_claim(id);
    if (r == NULL || p == NULL)
        return;
    gdr_buf_printf(b, "<li>%s: the paper gives ", what_html);
    gdr_buf_value_max(b, p->paper[0] * p->unit_scale, 3);
    gdr_buf_printf(b, " %s, the model ", p->unit_html);
    gdr_buf_number(b, r->model[0] * p->unit_scale, 3);
    gdr_buf_printf(b, " %s — the paper's is <strong>", p->unit_html);
    gdr_buf_number(b, p->paper[0] / r->model[0], 2);
    gdr_buf_printf(b, "×</strong> the model's (<a href=\"#claim-%s\">claim</a>).</li>\n", id);
}

/* The largest dynamic factor and contact loss over the solved cases. */
static const gdr_case_results *most_dynamic(const gdr_results *res, size_t *lost)
{
    const gdr_case_results *top = NULL;
    *lost = 0;
    for (size_t i = 0; i < res->count; i++) {
        const gdr_case_results *c = &res->cases[i];
        if (c->failed)
            continue;
        if (top == NULL || c->summary.dynamic_factor > top->summary.dynamic_factor)
            top = c;
        *lost += c->summary.loss_fraction > 0.0 || c->summary.backside_fraction > 0.0;
    }
    return top;
}

void gdr_report_sec_paper(gdr_report_ctx *ctx, gdr_buf *b)
{
    const gdr_results *res = ctx->res;
    gdr_rep_section_open(ctx, b, "paper", "Reproduction of the paper");
    const cJSON *rep = cJSON_GetObjectItemCaseSensitive(res->settings, "reproduces");
    const char *ref = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(rep, "reference"));
    const char *doi = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(rep, "doi"));
    gdr_buf_append(b, "<p class=\"lead\">The case file reproduces the case study of ");
    if (ref != NULL && ref[0] != '\0')
        gdr_buf_escape(b, ref);
    else
        gdr_buf_append(b, "the source paper");
    if (doi != NULL && doi[0] != '\0') {
        gdr_buf_append(b, " (doi: <code>");
        gdr_buf_escape(b, doi);
        gdr_buf_append(b, "</code>)");
    }
    gdr_buf_append(b, " with the paper's inputs (Tables 1 and 2), its stated rotational equations "
                      "corrected, and every missing input stated as an assumption. The paper is the "
                      "anchor, not the truth: its numbers and the model's are shown side by side.</p>\n");
    gdr_buf_printf(b, "<div class=\"verdicts\">"
                      "<div class=\"box v-ok\"><span class=\"n\">%zu</span> reproduced</div>"
                      "<div class=\"box v-trend\"><span class=\"n\">%zu</span> trend only</div>"
                      "<div class=\"box v-not\"><span class=\"n\">%zu</span> not reproduced</div>",
                   ctx->verdict_count[GDR_VERDICT_REPRODUCED], ctx->verdict_count[GDR_VERDICT_TREND],
                   ctx->verdict_count[GDR_VERDICT_NOT]);
    if (ctx->verdict_count[GDR_VERDICT_NOT_COMPUTED] > 0)
        gdr_buf_printf(b, "<div class=\"box v-none\"><span class=\"n\">%zu</span> not evaluated</div>",
                       ctx->verdict_count[GDR_VERDICT_NOT_COMPUTED]);
    gdr_buf_printf(b, "</div>\n<p>Of the paper's %d quantitative statements (<a href=\"#claims\">claims "
                      "check</a>, rule: within %.0f&#8239;%%):</p>\n<ul class=\"findings\">\n",
                   GDR_PAPER_CLAIMS, 100.0 * GDR_CLAIM_TOLERANCE);
    ratio_finding(ctx, b, "yp-amp-torque", "Tangential amplitude <var>y<sub>p</sub></var> at 100 N&#8239;m (Table 3)");
    ratio_finding(ctx, b, "theta-amp-helix", "Torsional amplitude θ<sub>p</sub> at β = 10°");
    ratio_finding(ctx, b, "z-peak-helix", "Peak axial displacement at β = 10°");
    size_t lost = 0;
    const gdr_case_results *top = most_dynamic(res, &lost);
    if (top != NULL) {
        /* what the data say, not what the paper's 300 rpm would suggest */
        gdr_buf_append(b, "<li>The largest dynamic factor of these cases is ");
        gdr_buf_number(b, top->summary.dynamic_factor, 3);
        gdr_buf_append(b, " (<span class=\"caseid\">");
        gdr_buf_escape(b, top->info.id);
        gdr_buf_append(b, "</span>, ");
        gdr_buf_value(b, top->info.pinion_speed_rpm);
        gdr_buf_append(b, " rpm)");
        if (top->summary.dynamic_factor < 1.1 && lost == 0)
            gdr_buf_append(b, " and the teeth never separate: the response is quasi-static "
                              "(<a href=\"#modes\">modes</a>), which is why vibration amplitudes come "
                              "out far below the paper's while its trends (larger β: more axial, less "
                              "torsional motion; amplitudes proportional to torque) do come out.</li>\n");
        else
            gdr_buf_printf(b, "; %s (<a href=\"#modes\">modes</a>).</li>\n",
                           lost > 0 ? "the teeth separate in some cases" : "the response is dynamic");
    }
    const gdr_claim_result *fz = claim(ctx, "fz-mean-helix");
    failed_finding(ctx, b, "fz-mean-helix", "Mean axial force <var>F<sub>z</sub></var> at 18° and 25°");
    if (fz) {
        gdr_buf_append(b, "<li>Mean forces agree: <var>F<sub>z</sub></var> = ");
        gdr_buf_number(b, fz->model[0], 3);
        gdr_buf_append(b, " N at 18° and ");
        gdr_buf_number(b, fz->model[1], 3);
        gdr_buf_append(b, " N at 25° against the text's 500 and 800 N — the static balance "
                          "<var>T<sub>p</sub></var> tan β / <var>R<sub>p</sub></var>, with the helix study's "
                          "torque assumed to be 100 N&#8239;m because it fits.</li>\n");
    }
    const gdr_claim_result *tm = claim(ctx, "tm-table1");
    failed_finding(ctx, b, "tm-table1", "Table 1's meshing periods");
    if (tm) {
        gdr_buf_append(b, "<li>Table 1's meshing periods cannot be right: <var>T<sub>m</sub></var> = ");
        gdr_buf_number(b, tm->model[0] * 1e3, 4);
        gdr_buf_append(b, " ms at 300 rpm for every β (<a href=\"#note-3\">Note 3</a>).</li>\n");
    }
    if (res->count > 0) {
        /* derived.json: the printed-sign eigenvalue the study computed */
        double lam = res->cases[0].info.derived.printed_sign_min_eigenvalue_per_s2;
        if (isfinite(lam)) {
            gdr_buf_append(b, "<li>The paper's printed rotational equations are unstable: their linearised "
                              "system has the eigenvalue λ = ");
            gdr_buf_number(b, lam, 3);
            gdr_buf_append(b, " s<sup>−2</sup> (first case); geardyn solves the energy-consistent form "
                              "(<a href=\"#model\">model</a>).</li>\n");
        }
    }
    gdr_buf_append(b, "</ul>\n");
    gdr_rep_section_close(b);
}

typedef void (*section_fn)(gdr_report_ctx *, gdr_buf *);

static bool always(const gdr_report_ctx *ctx)
{
    (void)ctx;
    return true;
}

static bool paper_only(const gdr_report_ctx *ctx)
{
    return ctx->paper;
}

/* The chapters in page order. Each writes nothing when it has no content
 * (a study chapter for a file without studies); `when` leaves out the
 * paper's chapters of a file without [reproduces]. A chapter that
 * another file adds (the sweep chapter, gdr_report_sweep.c) is one more
 * line here, with its own `when`. */
static const struct {
    bool (*when)(const gdr_report_ctx *);
    section_fn fn;
} sections[] = {
    {always, gdr_report_sec_summary},
    {always, gdr_report_sec_rating},
    {paper_only, gdr_report_sec_paper},
    {always, gdr_report_sec_studies},
    {always, gdr_report_sec_cases},
    {paper_only, gdr_report_sec_model},
    {paper_only, gdr_report_sec_assumptions},
    {paper_only, gdr_report_sec_parameters},
    {always, gdr_report_sec_stiffness},
    {paper_only, gdr_report_sec_helix},
    {paper_only, gdr_report_sec_torque},
    {always, gdr_report_sec_spectra},
    {always, gdr_report_sec_modes},
    {always, gdr_report_sec_sweeps},
    {always, gdr_report_sec_montecarlo},
    {paper_only, gdr_report_sec_claims},
    {always, gdr_report_sec_animation},
    {always, gdr_report_sec_audit},
    {always, gdr_report_sec_provenance},
};

gd_status gdr_report_render(const gdr_results *res, const gdr_figure_list *figs,
                            const gdr_report_options *opt, gdr_buf *out, gd_error *err)
{
    gdr_report_options defaults;
    gdr_report_options_default(&defaults);
    gdr_report_ctx ctx = {.res = res, .figs = figs, .opt = opt ? opt : &defaults, .err = err};
    ctx.paper = cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(res->settings, "reproduces"));
    gdr_review_limits_from_json(res->settings, &ctx.limits);
    ctx.rows = gdr_review_rows(res, &ctx.limits);
    gdr_report_claims_evaluate(&ctx);

    gdr_buf body = {0}, title = {0}, sub = {0};
    gdr_buf *nav = &ctx.nav;
    for (size_t i = 0; i < sizeof sections / sizeof sections[0]; i++)
        if (sections[i].when(&ctx))
            sections[i].fn(&ctx, &body);
    const char *in = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(res->provenance, "input_path"));
    gdr_buf_append(&title, "geardyn report");
    if (in != NULL) {
        const char *base = strrchr(in, '/');
        gdr_buf_append(&title, ": ");
        gdr_buf_escape(&title, base ? base + 1 : in);
    }
    gdr_buf_printf(&sub, "Helical gear pair dynamics — %zu case%s", res->count,
                   res->count == 1 ? "" : "s");
    if (res->failed_count > 0)
        gdr_buf_printf(&sub, " (%zu failed)", res->failed_count);
    gdr_buf_printf(&sub, "; geardyn %s", GD_VERSION);
    gdr_html_slot slots[] = {
        {"title", gdr_buf_str(&title)},
        {"subtitle", gdr_buf_str(&sub)},
        {"nav", gdr_buf_str(nav)},
        {"body", gdr_buf_str(&body)},
        {"version", GD_VERSION},
    };
    gd_status st = GD_OK;
    if (body.failed || nav->failed || title.failed || sub.failed || (ctx.rows == NULL && res->count > 0))
        st = gd_error_set(err, GD_ERR_NOMEM, "report: out of memory while building the page");
    else
        st = gdr_html_fill((const char *)gdr_template_report_html, gdr_template_report_html_len,
                           slots, sizeof slots / sizeof slots[0], out, err);
    gdr_buf_fini(&body);
    gdr_buf_fini(nav);
    free(ctx.rows);
    gdr_buf_fini(&title);
    gdr_buf_fini(&sub);
    return st;
}

gd_status gdr_report_write(const gdr_results *res, const gdr_figure_list *figs,
                           const gdr_report_options *opt, gd_error *err)
{
    gdr_buf html = {0};
    gd_status st = gdr_report_render(res, figs, opt, &html, err);
    char path[GD_PATH_MAX + 32];
    if (st == GD_OK) {
        snprintf(path, sizeof path, "%s/index.html", res->dir);
        st = gd_atomic_file_write_all(path, html.data, html.len, err);
    }
    if (st == GD_OK) {
        snprintf(path, sizeof path, "%s/report.css", res->dir);
        st = gd_atomic_file_write_all(path, gdr_template_report_css, gdr_template_report_css_len, err);
    }
    gdr_buf_fini(&html);
    return st;
}
