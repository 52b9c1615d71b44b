/* gdr_fig_rating.c — the safety factors of a sweep against its swept
 * value, from the sweep folder's rating.csv (gdr_rating_results.h): two
 * single-panel figures (the sweep figures' frame, gdr_fig_sweep.h),
 *   sweep_<NAME>_safety_contact   S_H of pinion and gear (ISO 6336-2)
 *   sweep_<NAME>_safety_bending   S_F of pinion and gear (ISO 6336-3)
 * each under the simulated K_v,sim of each point (solid, markers: circles
 * on the up sweep, triangles on the down sweep, where the two branches can
 * differ) and under ISO 6336-1 method B's K_v (dashed, no markers: it
 * depends on the speed alone, so it is drawn once, from the first branch
 * of the file), pinion blue and gear vermillion, with the minimum safety
 * factor as a dotted black line (report_settings.json's [review], else
 * the commonly required defaults of gdr_rating_results.h). The y range
 * always shows that line.
 *
 * Each rating.csv row is drawn at the x of the sweep.csv point it names
 * (direction and index); a row naming no point, or one at another speed,
 * is an error naming the line, so that a safety factor is never drawn at
 * another point's speed.
 *
 * Not here: any rating arithmetic (every number drawn is one of
 * rating.csv's), and the report's text.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdr_fig_sweep.h"
#include "gdr_rating_results.h"

static const int wheel_color[2] = {GDR_OI_BLUE, GDR_OI_VERMILLION};
static const char *const wheel_name[2] = {"pinion", "gear"};
static const gdr_marker dir_marker[2] = {GDR_MARKER_CIRCLE, GDR_MARKER_TRIANGLE};

/* The x of each rating row (the sweep point it names), into x[r->n]. */
static gd_status rows_x(const gdr_sweep *s, const gdr_rating_sweep *r, const char *path,
                        double *x, gd_error *err)
{
    gd_status st = gdr_rating_sweep_match(r, s, path, err);
    for (size_t i = 0; i < r->n && st == GD_OK; i++)
        x[i] = gdr_fig_sweep_x(s, &s->branch[r->pt[i].direction].pt[r->pt[i].index]);
    return st;
}

/* One series: column col of the rows of direction d (d < 0: of the first
 * direction in the file). */
static gd_status add(gdr_axes *a, const gdr_rating_sweep *r, const double *x, int d, int col,
                     const gdr_series_style *st, double *xs, double *ys, gd_error *err)
{
    if (d < 0)
        d = (int)r->pt[0].direction;
    size_t n = 0;
    for (size_t i = 0; i < r->n; i++)
        if ((int)r->pt[i].direction == d) {
            xs[n] = x[i];
            ys[n++] = r->pt[i].S[col];
        }
    return n > 0 ? gdr_axes_add_series(a, xs, ys, n, st, err) : GD_OK;
}

typedef struct {
    const char *what;        /* "safety_contact" */
    const char *title;       /* "contact safety factor (pitting)" */
    const char *name;        /* "contact safety factor" */
    const char *symbol;      /* "<i>S</i><sub>H</sub>" */
    const char *plain;       /* "S_H" */
    const char *standard;    /* "ISO 6336-2" */
    int col_B, col_sim;      /* pinion's columns; the gear's follow */
} figure_kind;

static const figure_kind kinds[2] = {
    {"safety_contact", "contact safety factor (pitting)", "contact safety factor", "<i>S</i><sub>H</sub>", "S_H", "ISO 6336-2",
     GDR_RS_H_PINION_B, GDR_RS_H_PINION_SIM},
    {"safety_bending", "bending safety factor (tooth breakage)", "bending safety factor", "<i>S</i><sub>F</sub>", "S_F", "ISO 6336-3",
     GDR_RS_F_PINION_B, GDR_RS_F_PINION_SIM},
};

static gd_status one_figure(gdr_fig_ctx *ctx, const gdr_sweep *s, const gdr_rating_sweep *r,
                            const double *x, const figure_kind *k, double limit, bool given,
                            gd_error *err)
{
    char title[GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX];
    snprintf(title, sizeof title, "Sweep %s: %s", s->name, k->title);
    snprintf(name, sizeof name, "sweep_%s_%s", s->name, k->what);
    gdr_axes *a = NULL;
    gdr_figure *f = gdr_fig_sweep_single_panel(ctx, s, title, k->symbol, "", &a, err);
    if (f == NULL)
        return err->status;
    double *xs = malloc(r->n * sizeof *xs), *ys = malloc(r->n * sizeof *ys);
    if (xs == NULL || ys == NULL) {
        free(xs);
        free(ys);
        gdr_figure_free(f);
        return gd_error_set(err, GD_ERR_NOMEM, "rating figure: out of memory");
    }
    bool both = false;
    for (size_t i = 1; i < r->n; i++)
        both = both || r->pt[i].direction != r->pt[0].direction;
    /* the smallest value drawn, for the caption, and the y range */
    double lo = limit, hi = limit, min_v = INFINITY;
    size_t min_i = 0;
    int min_col = 0;
    for (int w = 0; w < 2; w++) {
        char lb[160];
        snprintf(lb, sizeof lb, "%s, <i>K</i><sub>v</sub> method B", wheel_name[w]);
        gdr_series_style sb = {.label = lb, .style = GDR_STYLE_LINE, .color = wheel_color[w],
                               .dash = GDR_DASH_DASHED, .line_width_pt = 1.3};
        add(a, r, x, -1, k->col_B + w, &sb, xs, ys, err);
        for (int d = 0; d < 2; d++) {
            char ls[160];
            snprintf(ls, sizeof ls, "%s, <i>K</i><sub>v,sim</sub>%s%s", wheel_name[w],
                     both ? ", " : "", both ? gdr_sweep_dir_name((gdr_sweep_dir)d) : "");
            gdr_series_style ss = {.label = ls, .style = GDR_STYLE_LINE_MARKERS,
                                   .color = wheel_color[w], .dash = GDR_DASH_SOLID,
                                   .line_width_pt = 1.3, .marker = dir_marker[d],
                                   .marker_size_pt = d == 0 ? 4.5 : 5.0};
            add(a, r, x, d, k->col_sim + w, &ss, xs, ys, err);
        }
        for (size_t i = 0; i < r->n; i++) {
            const int cols[2] = {k->col_B + w, k->col_sim + w};
            for (int c = 0; c < 2; c++) {
                double v = r->pt[i].S[cols[c]];
                if (!isfinite(v))
                    continue;
                lo = fmin(lo, v);
                hi = fmax(hi, v);
                if (v < min_v) {
                    min_v = v;
                    min_i = i;
                    min_col = cols[c];
                }
            }
        }
    }
    free(xs);
    free(ys);
    char legend[160];
    snprintf(legend, sizeof legend, "minimum %s = %.4g", k->symbol, limit);
    gdr_axes_add_refline_style(a, GDR_AXIS_Y, limit, NULL, legend, GDR_OI_BLACK, GDR_DASH_DOTTED,
                               err);
    double pad = hi > lo ? 0.06 * (hi - lo) : 0.1 * fmax(fabs(hi), 1.0);
    gdr_axes_set_limits(a, GDR_AXIS_Y, lo - pad, hi + pad);

    char caption[GDR_FIGURE_TEXT_MAX];
    int n = snprintf(caption, sizeof caption,
                     "The %s %s (%s) of pinion (blue) and gear (vermillion) over sweep %s: "
                     "solid with markers under the simulated dynamic factor K_v,sim of each "
                     "point%s, dashed under ISO 6336-1 method B's K_v (rating.csv). Dotted: "
                     "the minimum %s = %.4g (%s). ",
                     k->name, k->plain, k->standard, s->name,
                     both ? " (circles: up sweep, triangles: down sweep)" : "", k->plain, limit,
                     given ? "the case file's [review]"
                           : "commonly required; the case file's [review] sets none");
    if (n > 0 && (size_t)n < sizeof caption && isfinite(min_v)) {
        const gdr_rating_point *p = &r->pt[min_i];
        bool sim = min_col == k->col_sim || min_col == k->col_sim + 1;
        int w = sim ? min_col - k->col_sim : min_col - k->col_B;
        snprintf(caption + n, sizeof caption - (size_t)n,
                 "Smallest: %.3g (%s, %s, %s sweep at %.6g rpm)%s.", min_v, wheel_name[w],
                 sim ? "K_v,sim" : "method B", gdr_sweep_dir_name(p->direction),
                 p->pinion_speed_rpm, min_v < limit ? ", below the minimum" : "");
    }
    return gdr_fig_emit(ctx, f, name, title, caption, s->name, GDR_SECTION_SWEEPS, err);
}

gd_status gdr_fig_sweep_rating(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err)
{
    char path[sizeof s->dir + 16];
    snprintf(path, sizeof path, "%s/rating.csv", s->dir);
    if (!gdr_rating_file_exists(path))
        return GD_OK;
    gdr_rating_sweep r;
    gd_status st = gdr_rating_sweep_load(path, &r, err);
    if (st != GD_OK)
        return st;
    double *x = malloc(r.n * sizeof *x);
    if (x == NULL)
        st = gd_error_set(err, GD_ERR_NOMEM, "rating figure: out of memory");
    if (st == GD_OK)
        st = rows_x(s, &r, path, x, err);
    double limit[2];
    bool given[2];
    gdr_rating_limits_from_settings(ctx->res ? ctx->res->settings : NULL, &limit[0], &limit[1],
                                    given);
    for (int k = 0; k < 2 && st == GD_OK; k++)
        st = one_figure(ctx, s, &r, x, &kinds[k], limit[k], given[k], err);
    free(x);
    gdr_rating_sweep_fini(&r);
    return st;
}
