/* gdr_report_sweep.c — the report's sweep chapter: for every sweep folder
 * of the results folder (gdr_sweeps_find: the subfolders holding a
 * sweep.csv, in name order) one part with
 *   - what was swept (key, range, points, directions) and its settling
 *     (settle and record periods, the points not settled, named);
 *   - its extremes from summary.json (largest dynamic factor, first
 *     contact loss per direction);
 *   - its figures (gdr_fig_sweep.h: five, and two of the safety factors
 *     when the sweep folder has a rating.csv);
 *   - the jumps table of jumps.json (interval, jump-up and jump-down
 *     speeds, largest relative difference of the branches);
 *   - the resonance table of jumps.json (mode, natural frequency, kind,
 *     the mesh frequency it stands for, speed);
 *   - "speeds to avoid": each jump interval, each run of points that lose
 *     contact (either branch) and each local peak of the dynamic factor
 *     (a point above both its neighbours on its branch), with the nearest
 *     resonance speed and the margin to it in % of that speed.
 * Without sweep folders the chapter is empty and not in the page.
 *
 * The numbers are the files' as read (gdr_sweep_results.h); cells carry
 * data-sweep / data-sweep-file / data-key (a dotted path into the JSON,
 * or "direction.index.column" into sweep.csv) so that a test or a reader
 * can find each in its file. The margins, local peaks and runs are read
 * off those numbers; nothing of the solver's is recomputed.
 *
 * Not here: the figures (gdr_fig_sweep.c), the chapter list and layout
 * (gdr_report.c).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gdr_report_impl.h"
#include "gdr_sweep_results.h"

#define MAX_AVOID 64

static void td_src(gdr_buf *b, const gdr_sweep *s, const char *file, const char *key, double v,
                   bool value, int sig)
{
    gdr_buf_append(b, "<td class=\"num\" data-sweep=\"");
    gdr_buf_escape(b, s->name);
    gdr_buf_printf(b, "\" data-sweep-file=\"%s\" data-key=\"%s\">", file, key);
    if (!isfinite(v))
        gdr_buf_append(b, "—");
    else if (value)
        gdr_buf_value(b, v);
    else
        gdr_buf_number(b, v, sig);
    gdr_buf_append(b, "</td>");
}

/* The swept unit as HTML ("rpm"). */
static void unit_html(gdr_buf *b, const gdr_sweep *s)
{
    gdr_buf_escape(b, gdr_sweep_is_speed(s) ? "rpm" : s->unit);
}

static double px(const gdr_sweep *s, const gdr_sweep_point *p)
{
    return gdr_sweep_is_speed(s) ? p->pinion_speed_rpm : p->swept_value;
}

/* "f<sub>3</sub>/2", "2f<sub>3</sub>" */
static void res_expr(gdr_buf *b, const gdr_sweep_resonance *r)
{
    const char *two = r->kind == GDR_RES_PARAMETRIC ? "2" : "";
    gdr_buf_printf(b, "%s<var>f</var><sub>%d</sub>", two, r->mode);
    if (r->order != 1)
        gdr_buf_printf(b, "/%d", r->order);
}

/* Distance from speed f to the range [lo, hi]: 0 inside. */
static double range_dist(double f, double lo, double hi)
{
    return f < lo ? lo - f : (f > hi ? f - hi : 0.0);
}

/* The resonance nearest to the range [lo, hi] (rpm; the first of equals),
 * or NULL when there is none. */
static const gdr_sweep_resonance *nearest(const gdr_sweep *s, double lo, double hi)
{
    const gdr_sweep_resonance *best = NULL;
    for (size_t i = 0; i < s->n_resonances; ++i)
        if (best == NULL || range_dist(s->resonances[i].pinion_speed_rpm, lo, hi) <
                                range_dist(best->pinion_speed_rpm, lo, hi))
            best = &s->resonances[i];
    return best;
}

typedef struct {
    char what[96];
    double lo, hi;  /* the speed or range (swept unit) */
    double df;      /* the dynamic factor there (NaN for ranges) */
    char key[96];   /* data-key of df */
} avoid_row;

static size_t speeds_to_avoid(const gdr_sweep *s, avoid_row *rows, size_t max)
{
    size_t n = 0;
    for (size_t k = 0; k < s->n_jumps && n < max; ++k) {
        avoid_row *r = &rows[n++];
        snprintf(r->what, sizeof r->what, "jump interval");
        r->lo = s->jumps[k].from;
        r->hi = s->jumps[k].to;
        r->df = NAN;
        r->key[0] = '\0';
    }
    for (int d = 0; d < 2; ++d) {
        const gdr_sweep_branch *b = &s->branch[d];
        for (size_t i = 0; i < b->n && n < max;) {
            if (!(b->pt[i].contact_loss_time_fraction > 0.0)) {
                i++;
                continue;
            }
            size_t j = i;
            while (j + 1 < b->n && b->pt[j + 1].contact_loss_time_fraction > 0.0)
                j++;
            avoid_row *r = &rows[n++];
            snprintf(r->what, sizeof r->what, "contact loss (%s sweep)",
                     gdr_sweep_dir_name((gdr_sweep_dir)d));
            double a = px(s, &b->pt[i]), c = px(s, &b->pt[j]);
            r->lo = fmin(a, c);
            r->hi = fmax(a, c);
            r->df = NAN;
            r->key[0] = '\0';
            i = j + 1;
        }
    }
    for (int d = 0; d < 2; ++d) {
        const gdr_sweep_branch *b = &s->branch[d];
        for (size_t i = 1; i + 1 < b->n && n < max; ++i) {
            double v = b->pt[i].dynamic_factor;
            if (!(v > b->pt[i - 1].dynamic_factor && v > b->pt[i + 1].dynamic_factor))
                continue;
            avoid_row *r = &rows[n++];
            snprintf(r->what, sizeof r->what, "peak of the dynamic factor (%s sweep)",
                     gdr_sweep_dir_name((gdr_sweep_dir)d));
            r->lo = r->hi = px(s, &b->pt[i]);
            r->df = v;
            snprintf(r->key, sizeof r->key, "%s.%zu.dynamic_factor",
                     gdr_sweep_dir_name((gdr_sweep_dir)d), i);
        }
    }
    return n;
}

static void not_settled_list(gdr_buf *b, const gdr_sweep *s)
{
    size_t listed = 0;
    for (int d = 0; d < 2; ++d)
        for (size_t i = 0; i < s->branch[d].n; ++i) {
            const gdr_sweep_point *p = &s->branch[d].pt[i];
            if (p->settled)
                continue;
            gdr_buf_append(b, listed ? ", " : " (");
            gdr_buf_printf(b, "%s sweep at ", gdr_sweep_dir_name((gdr_sweep_dir)d));
            gdr_buf_value(b, px(s, p));
            gdr_buf_append(b, " ");
            unit_html(b, s);
            listed++;
        }
    if (listed)
        gdr_buf_append(b, ")");
}

static void one_sweep(gdr_report_ctx *ctx, gdr_buf *b, const gdr_sweep *s)
{
    gdr_buf_append(b, "<section class=\"sweep\" id=\"sweep-");
    gdr_buf_escape(b, s->name);
    gdr_buf_append(b, "\">\n<h3>Sweep <span class=\"caseid\">");
    gdr_buf_escape(b, s->name);
    gdr_buf_append(b, "</span></h3>\n<p>");
    double lo = INFINITY, hi = -INFINITY;
    for (int d = 0; d < 2; ++d)
        for (size_t i = 0; i < s->branch[d].n; ++i) {
            lo = fmin(lo, px(s, &s->branch[d].pt[i]));
            hi = fmax(hi, px(s, &s->branch[d].pt[i]));
        }
    gdr_buf_append(b, "<code>");
    gdr_buf_escape(b, s->key);
    gdr_buf_append(b, "</code> from ");
    gdr_buf_value(b, lo);
    gdr_buf_append(b, " to ");
    gdr_buf_value(b, hi);
    gdr_buf_append(b, " ");
    unit_html(b, s);
    gdr_buf_printf(b, " in %zu points, ", s->points);
    bool both = s->branch[0].present && s->branch[1].present;
    gdr_buf_append(b, both ? "up and then down" : (s->branch[0].present ? "up" : "down"));
    gdr_buf_append(b, "; each point continues from the state the one before ended in, so the "
                      "two directions may settle on different branches. ");
    gdr_buf_printf(b, "Each point discards %d mesh periods and records %d. ", s->settle_periods,
                   s->record_periods);
    size_t total = s->branch[0].n + s->branch[1].n;
    if (s->not_settled_points == 0)
        gdr_buf_printf(b, "All %zu points settled (the first and second half of their recorded "
                          "periods agree).</p>\n",
                       total);
    else {
        gdr_buf_printf(b, "<strong>%zu of %zu points did not settle</strong>", s->not_settled_points,
                       total);
        not_settled_list(b, s);
        gdr_buf_append(b, ": the numbers of a point that did not settle are those of a response "
                          "still changing.</p>\n");
    }

    /* extremes (summary.json) */
    gdr_buf_append(b, "<ul class=\"findings\">\n<li>Largest dynamic factor: <strong>");
    gdr_buf_number(b, s->df_max, 3);
    gdr_buf_append(b, "</strong> at ");
    gdr_buf_value(b, s->df_max_swept_value);
    gdr_buf_append(b, " ");
    unit_html(b, s);
    gdr_buf_printf(b, " (%s sweep).</li>\n", gdr_sweep_dir_name(s->df_max_direction));
    gdr_buf_append(b, "<li>First contact loss: ");
    for (int d = 0; d < 2; ++d) {
        if (!s->branch[d].present)
            continue;
        if (d == 1 && s->branch[0].present)
            gdr_buf_append(b, "; ");
        gdr_buf_printf(b, "%s sweep ", gdr_sweep_dir_name((gdr_sweep_dir)d));
        if (isfinite(s->first_contact_loss[d])) {
            gdr_buf_append(b, "at ");
            gdr_buf_value(b, s->first_contact_loss[d]);
            gdr_buf_append(b, " ");
            unit_html(b, s);
        } else {
            gdr_buf_append(b, "never");
        }
    }
    gdr_buf_append(b, ".</li>\n</ul>\n");

    gdr_rep_figures(ctx, b, GDR_SECTION_SWEEPS, s->name);

    /* jumps */
    gdr_buf cb = {0};
    gdr_buf_append(&cb, "Jumps of sweep <span class=\"caseid\">");
    gdr_buf_escape(&cb, s->name);
    gdr_buf_printf(&cb, "</span>: where the up and down branches differ in the rms of "
                        "<var>δ</var> by more than ");
    gdr_buf_number(&cb, 100.0 * s->threshold_relative, 3);
    gdr_buf_append(&cb, "&#8239;% (jumps.json); the jump speeds are interpolated, — where a "
                        "branch has no jump inside the interval.");
    if (s->n_jumps == 0) {
        gdr_buf_append(b, "<p>The two branches nowhere differ by more than the jump threshold (");
        gdr_buf_number(b, 100.0 * s->threshold_relative, 3);
        gdr_buf_append(b, "&#8239;% of the rms of <var>δ</var>): no jumps.</p>\n");
    } else {
        gdr_rep_table_open_class(ctx, b, "sweep-jumps", gdr_buf_str(&cb));
        gdr_buf_append(b, "<thead><tr><th class=\"num\">from</th><th class=\"num\">to</th>"
                          "<th class=\"num\">jump, up sweep</th><th class=\"num\">jump, down sweep</th>"
                          "<th class=\"num\">max. difference (%)</th></tr></thead><tbody>\n");
        for (size_t k = 0; k < s->n_jumps; ++k) {
            const gdr_sweep_jump *j = &s->jumps[k];
            char key[64];
            gdr_buf_append(b, "<tr>");
            snprintf(key, sizeof key, "jumps.%zu.from", k);
            td_src(b, s, "jumps.json", key, j->from, true, 0);
            snprintf(key, sizeof key, "jumps.%zu.to", k);
            td_src(b, s, "jumps.json", key, j->to, true, 0);
            snprintf(key, sizeof key, "jumps.%zu.jump_up", k);
            td_src(b, s, "jumps.json", key, j->jump_up, true, 0);
            snprintf(key, sizeof key, "jumps.%zu.jump_down", k);
            td_src(b, s, "jumps.json", key, j->jump_down, true, 0);
            snprintf(key, sizeof key, "jumps.%zu.max_relative_difference", k);
            td_src(b, s, "jumps.json", key, 100.0 * j->max_relative_difference, false, 3);
            gdr_buf_append(b, "</tr>\n");
        }
        gdr_buf_append(b, "</tbody></table></div>\n");
        gdr_buf_append(b, "<p class=\"note\">Speeds in ");
        unit_html(b, s);
        gdr_buf_append(b, ".</p>\n");
    }
    gdr_buf_fini(&cb);

    /* resonances */
    if (!gdr_sweep_is_speed(s)) {
        gdr_buf_append(b, "<p>A sweep of <code>");
        gdr_buf_escape(b, s->key);
        gdr_buf_append(b, "</code>, not of the speed: no resonance speeds are given.</p>\n");
    } else if (s->n_resonances == 0) {
        gdr_buf_append(b, "<p>No resonance of a mesh-coupled mode lies in the swept speed "
                          "range.</p>\n");
    } else {
        gdr_buf rb = {0};
        gdr_buf_append(&rb, "Resonance speeds in the range of sweep <span class=\"caseid\">");
        gdr_buf_escape(&rb, s->name);
        gdr_buf_append(&rb, "</span> (jumps.json): primary where the mesh frequency "
                            "<var>f</var><sub>m</sub> = <var>f</var><sub>i</sub>/<var>h</var>, "
                            "parametric where <var>f</var><sub>m</sub> = 2<var>f</var><sub>i</sub>/<var>n</var>, "
                            "for the mesh-coupled modes <var>i</var>.");
        gdr_rep_table_open_class(ctx, b, "sweep-resonances", gdr_buf_str(&rb));
        gdr_buf_fini(&rb);
        gdr_buf_append(b, "<thead><tr><th>mode</th><th class=\"num\"><var>f</var><sub>i</sub> (Hz)</th>"
                          "<th>kind</th><th><var>f</var><sub>m</sub> =</th>"
                          "<th class=\"num\">speed (rpm)</th></tr></thead><tbody>\n");
        for (size_t k = 0; k < s->n_resonances; ++k) {
            const gdr_sweep_resonance *r = &s->resonances[k];
            char key[64];
            gdr_buf_printf(b, "<tr><td>%d</td>", r->mode);
            snprintf(key, sizeof key, "resonances.%zu.natural_frequency_Hz", k);
            td_src(b, s, "jumps.json", key, r->natural_frequency_Hz, false, 4);
            gdr_buf_printf(b, "<td>%s, %s = %d</td><td>",
                           r->kind == GDR_RES_PRIMARY ? "primary" : "parametric",
                           r->kind == GDR_RES_PRIMARY ? "<var>h</var>" : "<var>n</var>", r->order);
            res_expr(b, r);
            gdr_buf_append(b, "</td>");
            snprintf(key, sizeof key, "resonances.%zu.pinion_speed_rpm", k);
            td_src(b, s, "jumps.json", key, r->pinion_speed_rpm, true, 0);
            gdr_buf_append(b, "</tr>\n");
        }
        gdr_buf_append(b, "</tbody></table></div>\n");
    }

    /* speeds to avoid */
    avoid_row rows[MAX_AVOID];
    size_t n = speeds_to_avoid(s, rows, MAX_AVOID);
    bool margins = gdr_sweep_is_speed(s) && s->n_resonances > 0;
    if (n == 0) {
        gdr_buf_append(b, "<p>Speeds to avoid: none — no jump, no contact loss and no peak of "
                          "the dynamic factor inside the range.</p>\n");
    } else {
        gdr_buf ab = {0};
        gdr_buf_append(&ab, "Speeds to avoid in sweep <span class=\"caseid\">");
        gdr_buf_escape(&ab, s->name);
        gdr_buf_append(&ab, "</span>: the jump intervals, the points that lose contact and the "
                            "peaks of the dynamic factor");
        if (margins)
            gdr_buf_append(&ab, ", each with the nearest resonance speed and its margin to it "
                                "(distance from the nearest end of the speed range, in % of "
                                "the resonance speed; 0 when the resonance lies inside)");
        gdr_buf_append(&ab, ".");
        gdr_rep_table_open_class(ctx, b, "sweep-avoid", gdr_buf_str(&ab));
        gdr_buf_fini(&ab);
        gdr_buf_append(b, "<thead><tr><th>what</th><th class=\"num\">speed (");
        unit_html(b, s);
        gdr_buf_append(b, ")</th><th class=\"num\">dynamic factor</th>");
        if (margins)
            gdr_buf_append(b, "<th>nearest resonance</th><th class=\"num\">at (rpm)</th>"
                              "<th class=\"num\">margin (%)</th>");
        gdr_buf_append(b, "</tr></thead><tbody>\n");
        for (size_t k = 0; k < n; ++k) {
            const avoid_row *r = &rows[k];
            gdr_buf_append(b, "<tr>");
            gdr_rep_td_text(b, r->what);
            gdr_buf_append(b, "<td class=\"num\">");
            gdr_buf_value(b, r->lo);
            if (r->hi > r->lo) {
                gdr_buf_append(b, "–");
                gdr_buf_value(b, r->hi);
            }
            gdr_buf_append(b, "</td>");
            if (isfinite(r->df))
                td_src(b, s, "sweep.csv", r->key, r->df, false, 3);
            else
                gdr_buf_append(b, "<td class=\"num\">—</td>");
            if (margins) {
                const gdr_sweep_resonance *q = nearest(s, r->lo, r->hi);
                double f = q->pinion_speed_rpm;
                double dist = range_dist(f, r->lo, r->hi);
                gdr_buf_append(b, "<td>");
                res_expr(b, q);
                gdr_buf_printf(b, " (mode %d)</td>", q->mode);
                gdr_rep_td_value(b, f);
                gdr_rep_td_num(b, 100.0 * dist / f, 3);
            }
            gdr_buf_append(b, "</tr>\n");
        }
        gdr_buf_append(b, "</tbody></table></div>\n");
    }
    gdr_buf_append(b, "</section>\n");
}

void gdr_report_sec_sweeps(gdr_report_ctx *ctx, gdr_buf *b)
{
    gdr_sweep_names names;
    gd_error local;
    gd_error_init(&local);
    if (gdr_sweeps_find(ctx->res->dir, &names, &local) != GD_OK || names.count == 0) {
        gdr_sweep_names_fini(&names);
        return;
    }
    gdr_rep_section_open(ctx, b, "sweeps", names.count == 1 ? "Sweep" : "Sweeps");
    for (size_t i = 0; i < names.count; ++i) {
        char dir[GD_PATH_MAX + GDR_SWEEP_NAME_MAX + 2];
        snprintf(dir, sizeof dir, "%s/%s", ctx->res->dir, names.names[i]);
        gdr_sweep s;
        gd_error e;
        gd_error_init(&e);
        if (gdr_sweep_load(dir, &s, &e) != GD_OK) {
            /* the figures failed on it already; say so here too */
            gdr_buf_append(b, "<p class=\"failed\"><strong>Sweep ");
            gdr_buf_escape(b, names.names[i]);
            gdr_buf_append(b, " could not be read</strong>: ");
            gdr_buf_escape(b, e.message);
            gdr_buf_append(b, "</p>\n");
            continue;
        }
        one_sweep(ctx, b, &s);
        gdr_sweep_fini(&s);
    }
    gdr_rep_section_close(b);
    gdr_sweep_names_fini(&names);
}
