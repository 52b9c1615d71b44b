/* gdr_report_montecarlo.c — the report's tolerance-study chapter: for every
 * Monte Carlo folder of the results folder (gdr_mc_find: the subfolders
 * holding a statistics.json, in name order, as the sweep chapter finds
 * its folders) one part with
 *   - what was drawn: samples, design, seed, confidence, and the inputs
 *     table (key, unit, distribution, its parameters as the case file
 *     gives them);
 *   - how likely each problem is: one box per [review] limit and one for
 *     contact loss, each the share of samples that has it, and in the
 *     findings as "p = 1.2 % (0.9–1.6 %, 95 %)" with statistics.json's
 *     Wilson interval; the dynamic factor exceeded in 1 % of the builds
 *     (the 99 % quantile with its interval);
 *   - the outputs table: mean, SD, the 1, 5, 50, 95 and 99 % quantiles,
 *     each with its distribution-free confidence interval;
 *   - the inputs ranked by influence: |Spearman rho| with the dynamic
 *     factor, largest first, with the sign and the rho with the other
 *     outputs beside it;
 *   - its figures (gdr_fig_montecarlo.h).
 * Without such folders the chapter is empty and not in the page.
 *
 * The boxes state probabilities, not verdicts: no rule says what share of
 * builds may exceed a limit, so a box is green when no sample exceeds it
 * and amber when some do, and says how many.
 *
 * The numbers are statistics.json's as read (gdr_mc_results.h); cells
 * carry data-mc / data-mc-file / data-key (a dotted path into the JSON)
 * and data-scale, so that a test or a reader can find each in its file.
 * Nothing is recomputed here; the ranking only sorts the file's rho.
 *
 * Not here: the figures (gdr_fig_montecarlo.c), the chapter list
 * (gdr_report.c), sampling and statistics (the library's Monte Carlo).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdr_mc_results.h"
#include "gdr_report_impl.h"

/* How an output is shown in the tables: its unit and the scale to it. */
static const struct {
    const char *html, *unit;
    double scale;
} shown[GDR_MC_OUTPUTS] = {
    {"dynamic factor", "", 1.0},
    {"largest mesh force <var>F</var><sub>n,max</sub>", "N", 1.0},
    {"rms of <var>δ</var>", "µm", 1e6},
    {"peak-to-peak of <var>δ</var>", "µm", 1e6},
    {"contact-loss time share", "%", 100.0},
    {"back-side contact time share", "%", 100.0},
};

static void td_src(gdr_buf *b, const gdr_mc *m, const char *key, double v, double scale,
                   int sig)
{
    gdr_buf_append(b, "<td class=\"num\" data-mc=\"");
    gdr_buf_escape(b, m->name);
    gdr_buf_append(b, "\" data-mc-file=\"statistics.json\" data-key=\"");
    gdr_buf_escape(b, key);
    gdr_buf_printf(b, "\" data-scale=\"%g\">", scale);
    if (!isfinite(v))
        gdr_buf_append(b, "—");
    else
        gdr_buf_number(b, v * scale, sig);
    gdr_buf_append(b, "</td>");
}

/* An interval "lo–hi"; a bound the samples cannot give (null in the
 * file: the interval reaches past the smallest or largest sample) as
 * "≥ lo" or "≤ hi". */
static void ci_text(gdr_buf *b, double lo, double hi, double scale)
{
    if (isfinite(lo) && isfinite(hi)) {
        gdr_buf_number(b, lo * scale, 4);
        gdr_buf_append(b, "–");
        gdr_buf_number(b, hi * scale, 4);
    } else if (isfinite(lo)) {
        gdr_buf_append(b, "≥ ");
        gdr_buf_number(b, lo * scale, 4);
    } else if (isfinite(hi)) {
        gdr_buf_append(b, "≤ ");
        gdr_buf_number(b, hi * scale, 4);
    } else {
        gdr_buf_append(b, "—");
    }
}

/* A share in percent with as many decimals as p needs for two
 * significant digits (at least one, at most four), the same for its
 * interval: "1.2", "0.087". */
static int pct_decimals(double p, double hi)
{
    double x = 100.0 * (p > 0.0 ? p : hi);
    int d = 1;
    while (d < 4 && x > 0.0 && x < pow(10.0, 1 - d))
        d++;
    return d;
}

static void pct(gdr_buf *b, double share, int d)
{
    if (!isfinite(share))
        gdr_buf_append(b, "—");
    else if (share == 0.0)
        gdr_buf_append(b, "0");
    else if (share == 1.0)
        gdr_buf_append(b, "100");
    else
        gdr_buf_printf(b, "%.*f", d, 100.0 * share);
}

/* "p = 1.2&#8239;% (0.9–1.6&#8239;%, 95&#8239;%)" */
static void probability_text(gdr_buf *b, const gdr_mc *m, const gdr_mc_probability *p)
{
    int d = pct_decimals(p->p, p->ci_hi);
    gdr_buf_append(b, "<span class=\"nw\">p = ");
    pct(b, p->p, d);
    gdr_buf_append(b, "&#8239;% (");
    pct(b, p->ci_lo, d);
    gdr_buf_append(b, "–");
    pct(b, p->ci_hi, d);
    gdr_buf_printf(b, "&#8239;%%, %g&#8239;%%)</span>", 100.0 * m->confidence);
}

/* What a probability stands for, as HTML; its limit is the file's
 * ("limit"), else the case file's [review] as the report read it. */
static void probability_what(gdr_report_ctx *ctx, gdr_buf *b, const gdr_mc_probability *p)
{
    const char *key = p->key;
    if (strcmp(key, "contact_loss") == 0) {
        gdr_buf_append(b, "contact loss (the teeth separate)");
    } else if (strcmp(key, "review.dynamic_factor_max") == 0) {
        gdr_buf_append(b, "dynamic factor above the [review] limit");
        double lim = isfinite(p->limit) ? p->limit : ctx->limits.dynamic_factor_max;
        if (isfinite(lim)) {
            gdr_buf_append(b, " ");
            gdr_buf_value(b, lim);
        }
    } else if (strcmp(key, "review.contact_loss_allowed") == 0) {
        gdr_buf_append(b, "contact loss or back-side contact, which [review] does not allow");
    } else if (strcmp(key, "review.resonance_margin_min_percent") == 0) {
        gdr_buf_append(b, "resonance margin below the [review] minimum");
        double lim = isfinite(p->limit) ? p->limit : ctx->limits.resonance_margin_min_percent;
        if (isfinite(lim)) {
            gdr_buf_append(b, " ");
            gdr_buf_value(b, lim);
            gdr_buf_append(b, "&#8239;%");
        }
    } else {
        gdr_buf_append(b, "<code>");
        gdr_buf_escape(b, key);
        gdr_buf_append(b, "</code>");
    }
}

/* The samples a probability counts among: the file's "samples" (those
 * that solved), else all of statistics.json's. */
static double denominator(const gdr_mc *m, const gdr_mc_probability *p)
{
    return isfinite(p->samples) ? p->samples : (double)m->samples;
}

/* A distribution's parameters in words ("mean 100, SD 10"). */
static void parameters_text(gdr_buf *b, const gdr_mc_input *in)
{
    const double *p = in->parameters;
    if (strcmp(in->distribution, "normal") == 0 && in->n_parameters == 2) {
        gdr_buf_append(b, "mean ");
        gdr_buf_value(b, p[0]);
        gdr_buf_append(b, ", SD ");
        gdr_buf_value(b, p[1]);
    } else if (strcmp(in->distribution, "uniform") == 0 && in->n_parameters == 2) {
        gdr_buf_append(b, "from ");
        gdr_buf_value(b, p[0]);
        gdr_buf_append(b, " to ");
        gdr_buf_value(b, p[1]);
    } else if (strcmp(in->distribution, "truncnormal") == 0 && in->n_parameters == 4) {
        gdr_buf_append(b, "mean ");
        gdr_buf_value(b, p[0]);
        gdr_buf_append(b, ", SD ");
        gdr_buf_value(b, p[1]);
        gdr_buf_append(b, ", cut to ");
        gdr_buf_value(b, p[2]);
        gdr_buf_append(b, "–");
        gdr_buf_value(b, p[3]);
    } else {
        for (size_t k = 0; k < in->n_parameters; ++k) {
            if (k)
                gdr_buf_append(b, ", ");
            gdr_buf_value(b, p[k]);
        }
    }
}

/* A correlation as "+0.83" / "−0.12" (a real minus), "—" when null. */
static void td_rho(gdr_buf *b, const gdr_mc *m, size_t in, gdr_mc_output o)
{
    double r = m->rho[in][o];
    gdr_buf_append(b, "<td class=\"num\" data-mc=\"");
    gdr_buf_escape(b, m->name);
    gdr_buf_append(b, "\" data-mc-file=\"statistics.json\" data-key=\"rank_correlations.");
    gdr_buf_escape(b, m->inputs[in].key);
    gdr_buf_printf(b, ".%s\">", gdr_mc_output_key(o));
    if (!isfinite(r))
        gdr_buf_append(b, "—");
    else
        gdr_buf_printf(b, "%s%.3f", r < 0.0 ? "−" : (r > 0.0 ? "+" : ""), fabs(r));
    gdr_buf_append(b, "</td>");
}

static void inputs_table(gdr_report_ctx *ctx, gdr_buf *b, const gdr_mc *m)
{
    gdr_buf cb = {0};
    gdr_buf_append(&cb, "The inputs drawn in tolerance study <span class=\"caseid\">");
    gdr_buf_escape(&cb, m->name);
    gdr_buf_append(&cb, "</span>, in the case file's units (statistics.json); every other input "
                        "is the base case's (params.json in the study's folder).");
    gdr_rep_table_open_class(ctx, b, "mc-inputs", gdr_buf_str(&cb));
    gdr_buf_fini(&cb);
    gdr_buf_append(b, "<thead><tr><th>key</th><th>unit</th><th>distribution</th>"
                      "<th>parameters</th></tr></thead><tbody>\n");
    for (size_t i = 0; i < m->n_inputs; ++i) {
        const gdr_mc_input *in = &m->inputs[i];
        const char *unit = gdr_mc_key_unit(in->key, NULL);
        gdr_buf_append(b, "<tr><td><code>");
        gdr_buf_escape(b, in->key);
        gdr_buf_append(b, "</code></td>");
        gdr_rep_td_text(b, unit[0] ? unit : "—");
        gdr_rep_td_text(b, in->distribution);
        gdr_buf_append(b, "<td>");
        parameters_text(b, in);
        gdr_buf_append(b, "</td></tr>\n");
    }
    gdr_buf_append(b, "</tbody></table></div>\n");
}

static void outputs_table(gdr_report_ctx *ctx, gdr_buf *b, const gdr_mc *m)
{
    gdr_buf cb = {0};
    gdr_buf_append(&cb, "The outputs of tolerance study <span class=\"caseid\">");
    gdr_buf_escape(&cb, m->name);
    gdr_buf_printf(&cb, "</span> over its samples (statistics.json): mean, standard deviation "
                        "and quantiles, each quantile with its %g&#8239;%% confidence interval "
                        "below it (distribution-free, from order statistics).",
                   100.0 * m->confidence);
    gdr_rep_table_open_class(ctx, b, "mc-outputs", gdr_buf_str(&cb));
    gdr_buf_fini(&cb);
    gdr_buf_append(b, "<thead><tr><th>output</th><th>unit</th><th class=\"num\">mean</th>"
                      "<th class=\"num\">SD</th>");
    for (int k = 0; k < GDR_MC_QUANTILES; ++k)
        gdr_buf_printf(b, "<th class=\"num\">%d&#8239;%%</th>", gdr_mc_quantile_percent[k]);
    gdr_buf_append(b, "</tr></thead><tbody>\n");
    for (int o = 0; o < GDR_MC_OUTPUTS; ++o) {
        const gdr_mc_stats *s = &m->out[o];
        if (!s->present)
            continue;
        const char *ok = gdr_mc_output_key((gdr_mc_output)o);
        double sc = shown[o].scale;
        char key[160];
        gdr_buf_printf(b, "<tr><td>%s</td>", shown[o].html);
        gdr_rep_td_text(b, shown[o].unit[0] ? shown[o].unit : "—");
        snprintf(key, sizeof key, "outputs.%s.mean", ok);
        td_src(b, m, key, s->mean, sc, 4);
        snprintf(key, sizeof key, "outputs.%s.sd", ok);
        td_src(b, m, key, s->sd, sc, 3);
        for (int k = 0; k < GDR_MC_QUANTILES; ++k) {
            gdr_buf_append(b, "<td class=\"num\" data-mc=\"");
            gdr_buf_escape(b, m->name);
            gdr_buf_printf(b, "\" data-mc-file=\"statistics.json\" data-key=\"outputs.%s."
                              "quantiles.%d.value\" data-scale=\"%g\">",
                           ok, gdr_mc_quantile_percent[k], sc);
            if (!isfinite(s->q[k].value)) {
                gdr_buf_append(b, "—</td>");
                continue;
            }
            gdr_buf_number(b, s->q[k].value * sc, 4);
            gdr_buf_append(b, "<br><small class=\"ci\">");
            ci_text(b, s->q[k].ci_lo, s->q[k].ci_hi, sc);
            gdr_buf_append(b, "</small></td>");
        }
        gdr_buf_append(b, "</tr>\n");
    }
    gdr_buf_append(b, "</tbody></table></div>\n");
}

static void probabilities_table(gdr_report_ctx *ctx, gdr_buf *b, const gdr_mc *m)
{
    if (m->n_probabilities == 0)
        return;
    gdr_buf cb = {0};
    gdr_buf_append(&cb, "How likely each problem is in tolerance study <span class=\"caseid\">");
    gdr_buf_escape(&cb, m->name);
    gdr_buf_printf(&cb, "</span>: the share of samples that has it, with its %g&#8239;%% Wilson "
                        "score interval (statistics.json).",
                   100.0 * m->confidence);
    gdr_rep_table_open_class(ctx, b, "mc-probabilities", gdr_buf_str(&cb));
    gdr_buf_fini(&cb);
    gdr_buf_append(b, "<thead><tr><th>event</th><th class=\"num\">samples</th>"
                      "<th>probability</th></tr></thead><tbody>\n");
    for (size_t i = 0; i < m->n_probabilities; ++i) {
        const gdr_mc_probability *p = &m->probabilities[i];
        char key[GDR_MC_KEY_MAX + 32];
        gdr_buf_append(b, "<tr><td>");
        probability_what(ctx, b, p);
        gdr_buf_append(b, "</td>");
        snprintf(key, sizeof key, "probabilities.%s.count", p->key);
        gdr_buf_append(b, "<td class=\"num\" data-mc=\"");
        gdr_buf_escape(b, m->name);
        gdr_buf_append(b, "\" data-mc-file=\"statistics.json\" data-key=\"");
        gdr_buf_escape(b, key);
        gdr_buf_printf(b, "\">%.0f of %.0f</td><td>", p->count, denominator(m, p));
        probability_text(b, m, p);
        gdr_buf_append(b, "</td></tr>\n");
    }
    gdr_buf_append(b, "</tbody></table></div>\n");
}

/* The inputs' order by |rho| with the dynamic factor, largest first
 * (stable; null ones last). */
static void ranking(const gdr_mc *m, size_t *order)
{
    for (size_t i = 0; i < m->n_inputs; ++i)
        order[i] = i;
    for (size_t i = 1; i < m->n_inputs; ++i)
        for (size_t j = i; j > 0; --j) {
            double a = m->rho[order[j - 1]][GDR_MC_DYNAMIC_FACTOR];
            double c = m->rho[order[j]][GDR_MC_DYNAMIC_FACTOR];
            double fa = isfinite(a) ? fabs(a) : -1.0, fc = isfinite(c) ? fabs(c) : -1.0;
            if (fc <= fa)
                break;
            size_t t = order[j - 1];
            order[j - 1] = order[j];
            order[j] = t;
        }
}

static void ranking_table(gdr_report_ctx *ctx, gdr_buf *b, const gdr_mc *m)
{
    size_t order[GDR_MC_INPUTS_MAX];
    ranking(m, order);
    static const gdr_mc_output cols[] = {GDR_MC_DYNAMIC_FACTOR, GDR_MC_F_N_MAX,
                                         GDR_MC_DELTA_P2P, GDR_MC_CONTACT_LOSS};
    gdr_buf cb = {0};
    gdr_buf_append(&cb, "The inputs of tolerance study <span class=\"caseid\">");
    gdr_buf_escape(&cb, m->name);
    gdr_buf_append(&cb, "</span> ranked by their influence on the dynamic factor: the Spearman "
                        "rank correlation ρ of each input with each output (statistics.json), "
                        "sorted by |ρ| with the dynamic factor (<var>F</var><sub>n,max</sub>: the "
                        "largest mesh force; <var>δ</var> p2p: its peak-to-peak; contact loss: its "
                        "time share); + : the output grows with the input, − : it falls; — : not "
                        "defined (an output that does not vary).");
    gdr_rep_table_open_class(ctx, b, "mc-ranking", gdr_buf_str(&cb));
    gdr_buf_fini(&cb);
    gdr_buf_append(b, "<thead><tr><th class=\"num\">rank</th><th>input</th>");
    /* short heads: the table must fit the column beside long keys */
    static const char *const head[] = {"dynamic factor", "<var>F</var><sub>n,max</sub>",
                                       "<var>δ</var> p2p", "contact loss"};
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; ++c)
        gdr_buf_printf(b, "<th class=\"num\">ρ, %s</th>", head[c]);
    gdr_buf_append(b, "</tr></thead><tbody>\n");
    for (size_t r = 0; r < m->n_inputs; ++r) {
        gdr_buf_printf(b, "<tr><td class=\"num\">%zu</td><td><code>", r + 1);
        gdr_buf_escape(b, m->inputs[order[r]].key);
        gdr_buf_append(b, "</code></td>");
        for (size_t c = 0; c < sizeof cols / sizeof cols[0]; ++c)
            td_rho(b, m, order[r], cols[c]);
        gdr_buf_append(b, "</tr>\n");
    }
    gdr_buf_append(b, "</tbody></table></div>\n");
}

/* One box per probability of a [review] limit, then contact loss. */
static void boxes(gdr_report_ctx *ctx, gdr_buf *b, const gdr_mc *m)
{
    bool any = false;
    for (int pass = 0; pass < 2; ++pass)
        for (size_t i = 0; i < m->n_probabilities; ++i) {
            const gdr_mc_probability *p = &m->probabilities[i];
            bool review = strncmp(p->key, "review.", 7) == 0;
            if (pass == 0 ? !review : strcmp(p->key, "contact_loss") != 0)
                continue;
            if (!any)
                gdr_buf_append(b, "<div class=\"verdicts\">");
            any = true;
            int d = pct_decimals(p->p, p->ci_hi);
            gdr_buf_printf(b, "<div class=\"box %s\"><span class=\"n\">", p->count > 0 ? "v-trend"
                                                                                      : "v-ok");
            pct(b, p->p, d);
            gdr_buf_append(b, "&#8239;%</span>");
            probability_what(ctx, b, p);
            gdr_buf_printf(b, ": %.0f of %.0f samples</div>", p->count, denominator(m, p));
        }
    if (any)
        gdr_buf_append(b, "</div>\n");
}

static void one_study(gdr_report_ctx *ctx, gdr_buf *b, const gdr_mc *m)
{
    gdr_buf_append(b, "<section class=\"montecarlo\" id=\"mc-");
    gdr_buf_escape(b, m->name);
    gdr_buf_append(b, "\">\n<h3>Tolerance study <span class=\"caseid\">");
    gdr_buf_escape(b, m->name);
    gdr_buf_printf(b, "</span></h3>\n<p>%zu samples of the base case, ", m->samples);
    if (strcmp(m->design, "latin_hypercube") == 0)
        gdr_buf_append(b, "drawn by Latin hypercube (each input's range cut into as many equally "
                          "likely strata as samples, each stratum drawn once)");
    else if (strcmp(m->design, "random") == 0)
        gdr_buf_append(b, "drawn at random");
    else {
        gdr_buf_append(b, "design ");
        gdr_buf_escape(b, m->design);
    }
    gdr_buf_printf(b, ", seed %.0f: the same seed draws the same samples. Each sample is solved "
                      "as its own case; every interval below is a %g&#8239;%% confidence "
                      "interval, and it is wide when few samples have the event.",
                   m->seed, 100.0 * m->confidence);
    size_t unsolved = 0;
    for (size_t r = 0; r < m->rows; ++r)
        if (!isfinite(m->output_value[r * GDR_MC_OUTPUTS + GDR_MC_DYNAMIC_FACTOR]))
            unsolved++;
    if (m->rows != m->samples)
        gdr_buf_printf(b, " <strong>samples.csv holds %zu rows</strong>, statistics.json counts "
                          "%zu samples.",
                       m->rows, m->samples);
    if (unsolved > 0)
        gdr_buf_printf(b, " <strong>%zu of %zu samples did not solve</strong> (no numbers in "
                          "samples.csv).",
                       unsolved, m->rows);
    gdr_buf_append(b, "</p>\n");

    boxes(ctx, b, m);
    gdr_buf_append(b, "<p class=\"note\">Each box is the share of samples with the event, not a "
                      "verdict: green when no sample has it, amber when some do (no rule says "
                      "what share a design may have).</p>\n");

    gdr_buf_append(b, "<ul class=\"findings\">\n");
    for (size_t i = 0; i < m->n_probabilities; ++i) {
        const gdr_mc_probability *p = &m->probabilities[i];
        gdr_buf_append(b, "<li>");
        gdr_buf_append(b, "Probability of ");
        probability_what(ctx, b, p);
        gdr_buf_printf(b, ": %.0f of %.0f samples, ", p->count, denominator(m, p));
        probability_text(b, m, p);
        gdr_buf_append(b, ".</li>\n");
    }
    const gdr_mc_stats *df = &m->out[GDR_MC_DYNAMIC_FACTOR];
    if (df->present && isfinite(df->q[4].value) && isfinite(df->q[2].value)) {
        gdr_buf_append(b, "<li>The dynamic factor exceeded by 1&#8239;% of the builds (its "
                          "99&#8239;% quantile): <strong>");
        gdr_buf_number(b, df->q[4].value, 4);
        gdr_buf_append(b, "</strong> (");
        ci_text(b, df->q[4].ci_lo, df->q[4].ci_hi, 1.0);
        gdr_buf_printf(b, ", %g&#8239;%%); the median build: ", 100.0 * m->confidence);
        gdr_buf_number(b, df->q[2].value, 4);
        gdr_buf_append(b, ".</li>\n");
    }
    int top = gdr_mc_most_influential(m, GDR_MC_DYNAMIC_FACTOR);
    if (top >= 0) {
        gdr_buf_append(b, "<li>The input that moves the dynamic factor most: <code>");
        gdr_buf_escape(b, m->inputs[top].key);
        gdr_buf_printf(b, "</code> (ρ = %s%.3f).</li>\n",
                       m->rho[top][GDR_MC_DYNAMIC_FACTOR] < 0.0 ? "−" : "+",
                       fabs(m->rho[top][GDR_MC_DYNAMIC_FACTOR]));
    }
    gdr_buf_append(b, "</ul>\n");

    inputs_table(ctx, b, m);
    probabilities_table(ctx, b, m);
    outputs_table(ctx, b, m);
    ranking_table(ctx, b, m);
    gdr_rep_figures(ctx, b, GDR_SECTION_MONTECARLO, m->name);
    gdr_buf_append(b, "</section>\n");
}

void gdr_report_sec_montecarlo(gdr_report_ctx *ctx, gdr_buf *b)
{
    gdr_mc_names names;
    gd_error local;
    gd_error_init(&local);
    if (gdr_mc_find(ctx->res->dir, &names, &local) != GD_OK || names.count == 0) {
        gdr_mc_names_fini(&names);
        return;
    }
    gdr_rep_section_open(ctx, b, "montecarlo",
                         names.count == 1 ? "Tolerance study" : "Tolerance studies");
    gdr_buf_append(b, "<p class=\"lead\">A tolerance study draws the inputs a build varies in "
                      "(backlash, stiffness, damping, supports) from their distributions and "
                      "solves the pair once per draw: it says how likely a problem is, not "
                      "whether one case has it.</p>\n");
    gdr_mc *m = malloc(sizeof *m); /* large: not on the stack */
    for (size_t i = 0; i < names.count && m != NULL; ++i) {
        char dir[GD_PATH_MAX + GDR_MC_NAME_MAX + 2];
        snprintf(dir, sizeof dir, "%s/%s", ctx->res->dir, names.names[i]);
        gd_error e;
        gd_error_init(&e);
        if (gdr_mc_load(dir, m, &e) != GD_OK) {
            /* the figures failed on it already; say so here too */
            gdr_buf_append(b, "<p class=\"failed\"><strong>Tolerance study ");
            gdr_buf_escape(b, names.names[i]);
            gdr_buf_append(b, " could not be read</strong>: ");
            gdr_buf_escape(b, e.message);
            gdr_buf_append(b, "</p>\n");
            continue;
        }
        one_study(ctx, b, m);
        gdr_mc_fini(m);
    }
    if (m == NULL)
        b->failed = true;
    free(m);
    gdr_rep_section_close(b);
    gdr_mc_names_fini(&names);
}
