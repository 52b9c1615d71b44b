/* gdr_fig_sweep.c — a sweep's figures (gdr_fig_sweep.h) from the sweep
 * folder's files as read by gdr_sweep_results: every number drawn is one
 * the solver wrote. The up branch is blue with circles and solid lines,
 * the down branch vermillion with triangles and dashed lines, in every
 * figure; legends sit above the data.
 *
 * Marks on the dynamic-factor figure:
 *   - resonance speeds from jumps.json as vertical lines, primary
 *     (f_m = f_i / h) dashed green, parametric (f_m = 2 f_i / n) dotted
 *     purple, each labelled with the mesh frequency it stands for
 *     ("f3/2": half the natural frequency of mode 3); lines at the same
 *     speed share one label; labels stack in up to three rows above the
 *     frame, so that none overlaps another;
 *   - the contact-loss region shaded orange: the points of either branch
 *     with contact_loss_time_fraction > 0, each widened halfway to its
 *     neighbours (the sweep's resolution);
 *   - the jump intervals of jumps.json shaded grey, the jump speeds as
 *     black squares on their branch's curve (its value at the jump speed
 *     read off the drawn polyline, where the eye looks for it).
 * The order map's colour range is shared by its panels (up and down) and
 * spans at most four decades below the largest amplitude.
 *
 * Not here: any quantity the solver did not write (no jump detection, no
 * resonance computation), and the report's text (gdr_report_sweep.c).
 */
#include "gdr_fig_sweep.h"

#include <math.h>
#include <stddef.h> /* offsetof */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_atomic_file.h"

#define SWEEP_FIG_H 700
#define MAX_RES_GROUPS 64

static const int branch_color[2] = {GDR_OI_BLUE, GDR_OI_VERMILLION};
static const gdr_marker branch_marker[2] = {GDR_MARKER_CIRCLE, GDR_MARKER_TRIANGLE};
static const gdr_dash branch_dash[2] = {GDR_DASH_SOLID, GDR_DASH_DASHED};
static const char *const branch_label[2] = {"up sweep", "down sweep"};

double gdr_fig_sweep_x(const gdr_sweep *s, const gdr_sweep_point *p)
{
    return gdr_sweep_is_speed(s) ? p->pinion_speed_rpm : p->swept_value;
}

/* x axis: pinion speed in rpm, or the swept key in its unit. */
static void set_x_axis(const gdr_sweep *s, gdr_axes *a, gd_error *err)
{
    if (gdr_sweep_is_speed(s)) {
        gdr_axes_set_label(a, GDR_AXIS_X, "pinion speed <i>n</i><sub>p</sub>", "rpm", err);
    } else {
        char q[2 * GDR_SWEEP_TEXT_MAX], u[2 * GDR_SWEEP_TEXT_MAX];
        gdr_plot_escape(s->key, q, sizeof q, err);
        gdr_plot_escape(s->unit, u, sizeof u, err);
        gdr_axes_set_label(a, GDR_AXIS_X, q, u, err);
    }
    gdr_axes_set_unit_mode(a, GDR_AXIS_X, GDR_UNIT_NONE);
}

/* The swept range, for the x limits of every panel. */
static void x_range(const gdr_sweep *s, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int d = 0; d < 2; ++d)
        for (size_t i = 0; i < s->branch[d].n; ++i) {
            double x = gdr_fig_sweep_x(s, &s->branch[d].pt[i]);
            *lo = fmin(*lo, x);
            *hi = fmax(*hi, x);
        }
}

/* The same x range on each panel, padded so that end markers are whole. */
static void set_x_limits(const gdr_sweep *s, gdr_axes *a)
{
    double lo, hi;
    x_range(s, &lo, &hi);
    double pad = hi > lo ? 0.02 * (hi - lo) : 0.5;
    gdr_axes_set_limits(a, GDR_AXIS_X, lo - pad, hi + pad);
}

/* A value of each point of branch d (field at byte offset off, times
 * scale) against x, as the branch's series. */
static gd_status add_branch(const gdr_sweep *s, gdr_axes *a, int d, size_t off, double scale,
                            const char *label, gd_error *err)
{
    const gdr_sweep_branch *b = &s->branch[d];
    if (!b->present)
        return GD_OK;
    double *x = malloc(b->n * sizeof *x), *y = malloc(b->n * sizeof *y);
    if (x == NULL || y == NULL) {
        free(x);
        free(y);
        return gd_error_set(err, GD_ERR_NOMEM, "sweep figure: out of memory");
    }
    for (size_t i = 0; i < b->n; ++i) {
        x[i] = gdr_fig_sweep_x(s, &b->pt[i]);
        y[i] = scale * *(const double *)(const void *)((const char *)&b->pt[i] + off);
    }
    gdr_series_style st = {.label = label ? label : branch_label[d],
                           .style = GDR_STYLE_LINE_MARKERS,
                           .color = branch_color[d],
                           .dash = branch_dash[d],
                           .line_width_pt = 1.3,
                           .marker = branch_marker[d],
                           .marker_size_pt = d == 0 ? 4.5 : 5.0};
    gd_status r = gdr_axes_add_series(a, x, y, b->n, &st, err);
    free(x);
    free(y);
    return r;
}

#define FIELD(name) offsetof(gdr_sweep_point, name)

/* ---- resonance labels --------------------------------------------------- */

/* "<i>f</i><sub>3</sub>/2" (primary, h = 2), "2<i>f</i><sub>3</sub>"
 * (parametric, n = 1): the mesh frequency at the line. */
static void res_label(const gdr_sweep_resonance *r, bool markup, char *buf, size_t n)
{
    const int order = r->order % 1000; /* bounded for the buffer; orders are 1..4 */
    char f[48];
    snprintf(f, sizeof f, markup ? "<i>f</i><sub>%d</sub>" : "f%d", r->mode % 100000);
    if (r->kind == GDR_RES_PRIMARY) {
        if (r->order == 1)
            snprintf(buf, n, "%s", f);
        else
            snprintf(buf, n, "%s/%d", f, order);
    } else {
        if (r->order == 1)
            snprintf(buf, n, "2%s", f);
        else
            snprintf(buf, n, "2%s/%d", f, order);
    }
}

/* The resonances at one speed (within 1e-9 relative), one label. */
typedef struct {
    double speed_rpm;
    char label[256];
} res_group;

static size_t group_resonances(const gdr_sweep *s, res_group *g, size_t max)
{
    size_t n = 0;
    for (size_t i = 0; i < s->n_resonances; ++i) {
        const gdr_sweep_resonance *r = &s->resonances[i];
        size_t k = 0;
        while (k < n && fabs(g[k].speed_rpm - r->pinion_speed_rpm) >
                            1e-9 * fmax(1.0, fabs(r->pinion_speed_rpm)))
            k++;
        char one[96];
        res_label(r, true, one, sizeof one);
        if (k == n) {
            if (n == max)
                continue;
            g[n].speed_rpm = r->pinion_speed_rpm;
            snprintf(g[n].label, sizeof g[n].label, "%s", one);
            n++;
        } else if (strlen(g[k].label) + strlen(one) + 3 < sizeof g[k].label) {
            strcat(g[k].label, ", ");
            strcat(g[k].label, one);
        }
    }
    return n;
}

/* ---- the figures -------------------------------------------------------- */

/* The value of branch d's drawn polyline of dynamic factor at x (NaN
 * outside its range). */
static double branch_at(const gdr_sweep *s, int d, double x)
{
    const gdr_sweep_branch *b = &s->branch[d];
    for (size_t i = 0; i + 1 < b->n; ++i) {
        double x0 = gdr_fig_sweep_x(s, &b->pt[i]), x1 = gdr_fig_sweep_x(s, &b->pt[i + 1]);
        double lo = fmin(x0, x1), hi = fmax(x0, x1);
        if (x >= lo && x <= hi && hi > lo) {
            double u = (x - x0) / (x1 - x0);
            return b->pt[i].dynamic_factor + u * (b->pt[i + 1].dynamic_factor -
                                                  b->pt[i].dynamic_factor);
        }
    }
    return NAN;
}

/* Bands of the points with contact loss on either branch, each widened
 * halfway to its neighbours; adjacent ones merge. Returns how many. */
static size_t contact_loss_bands(const gdr_sweep *s, gdr_axes *a, gd_error *err)
{
    /* the union of both branches' x, ascending, with a loss flag */
    size_t n = s->branch[0].n + s->branch[1].n;
    double *x = malloc((n ? n : 1) * sizeof *x);
    bool *loss = calloc(n ? n : 1, sizeof *loss);
    size_t m = 0, bands = 0;
    if (x == NULL || loss == NULL) {
        gd_error_set(err, GD_ERR_NOMEM, "sweep figure: out of memory");
        goto done;
    }
    for (int d = 0; d < 2; ++d)
        for (size_t i = 0; i < s->branch[d].n; ++i) {
            const gdr_sweep_point *p = &s->branch[d].pt[i];
            double v = gdr_fig_sweep_x(s, p);
            size_t k = 0;
            while (k < m && x[k] != v)
                k++;
            if (k == m)
                x[m++] = v;
            loss[k] = loss[k] || p->contact_loss_time_fraction > 0.0;
        }
    /* sort x (and flags) ascending: insertion sort, few points */
    for (size_t i = 1; i < m; ++i)
        for (size_t j = i; j > 0 && x[j - 1] > x[j]; --j) {
            double t = x[j];
            x[j] = x[j - 1];
            x[j - 1] = t;
            bool f = loss[j];
            loss[j] = loss[j - 1];
            loss[j - 1] = f;
        }
    for (size_t i = 0; i < m;) {
        if (!loss[i]) {
            i++;
            continue;
        }
        size_t j = i;
        while (j + 1 < m && loss[j + 1])
            j++;
        double lo = i > 0 ? 0.5 * (x[i - 1] + x[i]) : x[i];
        double hi = j + 1 < m ? 0.5 * (x[j] + x[j + 1]) : x[j];
        gdr_axes_add_band(a, GDR_AXIS_X, lo, hi, bands == 0 ? "contact loss" : NULL,
                          GDR_OI_ORANGE, err);
        bands++;
        i = j + 1;
    }
done:
    free(x);
    free(loss);
    return bands;
}

gdr_figure *gdr_fig_sweep_single_panel(gdr_fig_ctx *ctx, const gdr_sweep *s, const char *title,
                                       const char *y_markup, const char *y_unit,
                                       gdr_axes **axes, gd_error *err)
{
    char tm[2 * GDR_FIGURE_TEXT_MAX];
    gdr_plot_escape(title, tm, sizeof tm, err);
    gdr_figure *f = gdr_fig_begin(ctx, 1, 1, SWEEP_FIG_H, tm, s->name, err);
    if (f == NULL)
        return NULL;
    gdr_axes *a = gdr_figure_axes(f, 0, 0);
    set_x_axis(s, a, err);
    gdr_axes_set_label(a, GDR_AXIS_Y, y_markup, y_unit, err);
    set_x_limits(s, a);
    gdr_axes_set_legend(a, GDR_LEGEND_OUTSIDE);
    *axes = a;
    return f;
}

static gd_status fig_dynamic_factor(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err)
{
    char title[GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX];
    snprintf(title, sizeof title, "Sweep %s: dynamic factor", s->name);
    snprintf(name, sizeof name, "sweep_%s_dynamic_factor", s->name);
    gdr_axes *a = NULL;
    gdr_figure *f = gdr_fig_sweep_single_panel(ctx, s, title, "dynamic factor", "", &a, err);
    if (f == NULL)
        return err->status;
    for (int d = 0; d < 2; ++d)
        add_branch(s, a, d, FIELD(dynamic_factor), 1.0, NULL, err);
    size_t loss_bands = contact_loss_bands(s, a, err);
    for (size_t k = 0; k < s->n_jumps; ++k)
        gdr_axes_add_band(a, GDR_AXIS_X, s->jumps[k].from, s->jumps[k].to,
                          k == 0 ? "branches differ" : NULL, -1, err);
    /* jump speeds: black squares on the curve of the branch that jumps there */
    double jx[2 * 16], jy[2 * 16];
    size_t nj = 0;
    for (size_t k = 0; k < s->n_jumps && nj + 2 <= sizeof jx / sizeof jx[0]; ++k) {
        const double js[2] = {s->jumps[k].jump_up, s->jumps[k].jump_down};
        for (int d = 0; d < 2; ++d) {
            double y = isfinite(js[d]) ? branch_at(s, d, js[d]) : NAN;
            if (isfinite(y)) {
                jx[nj] = js[d];
                jy[nj++] = y;
            }
        }
    }
    if (nj > 0) {
        gdr_series_style js = {.label = "jump speeds", .style = GDR_STYLE_MARKERS,
                               .color = GDR_OI_BLACK, .marker = GDR_MARKER_SQUARE,
                               .marker_size_pt = 5.0};
        gdr_axes_add_series(a, jx, jy, nj, &js, err);
    }
    res_group g[MAX_RES_GROUPS];
    size_t ng = gdr_sweep_is_speed(s) ? group_resonances(s, g, MAX_RES_GROUPS) : 0;
    bool legend_kind[2] = {false, false};
    for (size_t i = 0; gdr_sweep_is_speed(s) && i < s->n_resonances; ++i) {
        const gdr_sweep_resonance *r = &s->resonances[i];
        const char *label = NULL;
        for (size_t k = 0; k < ng; ++k)
            if (g[k].speed_rpm == r->pinion_speed_rpm && g[k].label[0]) {
                label = g[k].label;
                break;
            }
        bool par = r->kind == GDR_RES_PARAMETRIC;
        const char *legend = NULL;
        if (!legend_kind[par]) {
            legend = par ? "parametric: <i>f</i><sub>m</sub> = 2<i>f</i><sub>i</sub>/<i>n</i>"
                         : "primary: <i>f</i><sub>m</sub> = <i>f</i><sub>i</sub>/<i>h</i>";
            legend_kind[par] = true;
        }
        gdr_axes_add_refline_style(a, GDR_AXIS_X, r->pinion_speed_rpm, label, legend,
                                   par ? GDR_OI_PURPLE : GDR_OI_GREEN,
                                   par ? GDR_DASH_DOTTED : GDR_DASH_DASHED, err);
        /* the group's label once */
        for (size_t k = 0; k < ng; ++k)
            if (g[k].speed_rpm == r->pinion_speed_rpm)
                g[k].label[0] = '\0';
    }
    gdr_axes_set_refline_rows(a, 2);

    char caption[GDR_FIGURE_TEXT_MAX];
    int n = snprintf(caption, sizeof caption,
                     "The dynamic factor of sweep %s against %s on both branches (up: blue "
                     "circles, down: vermillion triangles, dashed). Largest: %.4g at %.6g %s "
                     "(%s sweep). ",
                     s->name, gdr_sweep_is_speed(s) ? "the pinion speed" : s->key, s->df_max,
                     s->df_max_swept_value, s->unit, gdr_sweep_dir_name(s->df_max_direction));
    if (n > 0 && (size_t)n < sizeof caption && gdr_sweep_is_speed(s))
        n += snprintf(caption + n, sizeof caption - (size_t)n,
                      "Vertical lines: resonance speeds of the mesh-coupled modes, labelled "
                      "with the mesh frequency they stand for (f3/2: half the natural "
                      "frequency of mode 3, a primary resonance of the second mesh harmonic; "
                      "2f3: a parametric one); %zu in the range. ",
                      s->n_resonances);
    if (n > 0 && (size_t)n < sizeof caption)
        n += snprintf(caption + n, sizeof caption - (size_t)n,
                      "%s%s",
                      loss_bands > 0 ? "Orange: speeds where the teeth lose contact on either "
                                       "branch. "
                                     : "The teeth stay in contact at every point. ",
                      s->n_jumps > 0 ? "Grey: where the branches differ by more than the "
                                       "jump threshold; black squares: the jump speeds."
                                     : "The branches nowhere differ beyond the jump threshold.");
    return gdr_fig_emit(ctx, f, name, title, caption, s->name, GDR_SECTION_SWEEPS, err);
}

static gd_status fig_delta(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err)
{
    char title[GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX], tm[2 * GDR_FIGURE_TEXT_MAX];
    snprintf(title, sizeof title, "Sweep %s: mesh deflection, rms and peak-to-peak", s->name);
    snprintf(name, sizeof name, "sweep_%s_delta", s->name);
    gdr_plot_escape(title, tm, sizeof tm, err);
    gdr_figure *f = gdr_fig_begin(ctx, 2, 1, 900, tm, s->name, err);
    if (f == NULL)
        return err->status;
    static const char *const q[2] = {"rms of <i>δ</i>", "peak-to-peak of <i>δ</i>"};
    const size_t off[2] = {FIELD(delta_rms_m), FIELD(delta_p2p_m)};
    for (int p = 0; p < 2; ++p) {
        gdr_axes *a = gdr_figure_axes(f, p, 0);
        set_x_axis(s, a, err);
        gdr_axes_set_label(a, GDR_AXIS_Y, q[p], "m", err);
        set_x_limits(s, a);
        gdr_axes_set_legend(a, p == 0 ? GDR_LEGEND_OUTSIDE : GDR_LEGEND_NONE);
        for (int d = 0; d < 2; ++d)
            add_branch(s, a, d, off[p], 1.0, NULL, err);
    }
    char caption[GDR_FIGURE_TEXT_MAX];
    snprintf(caption, sizeof caption,
             "The dynamic mesh deflection delta of sweep %s on both branches: its rms "
             "(sqrt(mean(delta^2)) over the recorded periods, static deflection included) "
             "above, its peak-to-peak below, in micrometres.",
             s->name);
    return gdr_fig_emit(ctx, f, name, title, caption, s->name, GDR_SECTION_SWEEPS, err);
}

static gd_status fig_bifurcation(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err)
{
    char title[GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX];
    snprintf(title, sizeof title, "Sweep %s: bifurcation diagram (Poincaré samples of δ)",
             s->name);
    snprintf(name, sizeof name, "sweep_%s_bifurcation", s->name);
    gdr_axes *a = NULL;
    gdr_figure *f = gdr_fig_sweep_single_panel(ctx, s, title, "<i>δ</i> once per mesh period", "m", &a, err);
    if (f == NULL)
        return err->status;
    for (int d = 0; d < 2; ++d) {
        const gdr_sweep_branch *b = &s->branch[d];
        if (!b->present)
            continue;
        gdr_series_style st = {.label = branch_label[d], .style = GDR_STYLE_MARKERS,
                               .color = branch_color[d], .marker = branch_marker[d],
                               .marker_size_pt = d == 0 ? 3.2 : 2.6};
        gdr_axes_add_series(a, gdr_sweep_is_speed(s) ? b->pc_speed_rpm : b->pc_swept_value,
                            b->pc_delta_m, b->n_poincare, &st, err);
    }
    char caption[GDR_FIGURE_TEXT_MAX];
    snprintf(caption, sizeof caption,
             "The mesh deflection delta of sweep %s sampled once per recorded mesh period at "
             "the same mesh phase (%d periods per point), on both branches. One dot per point: "
             "a period-1 response; two: period 2; a smear: not periodic or not settled.",
             s->name, s->record_periods);
    return gdr_fig_emit(ctx, f, name, title, caption, s->name, GDR_SECTION_SWEEPS, err);
}

static gd_status fig_orders(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err)
{
    char title[GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX], tm[2 * GDR_FIGURE_TEXT_MAX];
    snprintf(title, sizeof title, "Sweep %s: order map of δ", s->name);
    snprintf(name, sizeof name, "sweep_%s_orders", s->name);
    gdr_plot_escape(title, tm, sizeof tm, err);
    int rows = (s->branch[0].present ? 1 : 0) + (s->branch[1].present ? 1 : 0);
    gdr_figure *f = gdr_fig_begin(ctx, rows, 1, rows == 2 ? 1000 : SWEEP_FIG_H, tm, s->name, err);
    if (f == NULL)
        return err->status;
    /* one colour range for both panels */
    double hi = 0.0, lo = INFINITY;
    for (int d = 0; d < 2; ++d)
        for (size_t i = 0; i < s->branch[d].n; ++i)
            for (int k = 0; k < GDR_SWEEP_ORDERS; ++k) {
                double v = s->branch[d].pt[i].order_m[k];
                if (v > 0.0) {
                    hi = fmax(hi, v);
                    lo = fmin(lo, v);
                }
            }
    gdr_map_style ms = {.quantity = "amplitude of <i>δ</i>", .unit = "m", .log = true};
    if (hi > 0.0) {
        ms.lo = fmax(lo, hi * 1e-4);
        ms.hi = hi;
        if (!(ms.lo < ms.hi))
            ms.lo = hi / 10.0;
    }
    double orders[GDR_SWEEP_ORDERS];
    for (int k = 0; k < GDR_SWEEP_ORDERS; ++k)
        orders[k] = GDR_SWEEP_ORDER_STEP * (k + 1);
    int panel = 0;
    for (int d = 0; d < 2; ++d) {
        const gdr_sweep_branch *b = &s->branch[d];
        if (!b->present)
            continue;
        gdr_axes *a = gdr_figure_axes(f, panel++, 0);
        char pt[64];
        snprintf(pt, sizeof pt, "%s", branch_label[d]);
        gdr_axes_set_title(a, pt, err);
        set_x_axis(s, a, err);
        gdr_axes_set_label(a, GDR_AXIS_Y, "mesh order", "", err);
        gdr_axes_set_grid(a, false);
        gdr_axes_set_legend(a, GDR_LEGEND_NONE);
        double *x = malloc(b->n * sizeof *x);
        double *z = malloc(b->n * GDR_SWEEP_ORDERS * sizeof *z);
        if (x == NULL || z == NULL) {
            free(x);
            free(z);
            gdr_figure_free(f);
            return gd_error_set(err, GD_ERR_NOMEM, "sweep figure: out of memory");
        }
        /* ascending x: the down branch's rows reversed */
        for (size_t i = 0; i < b->n; ++i) {
            size_t r = d == GDR_SWEEP_UP ? i : b->n - 1 - i;
            x[i] = gdr_fig_sweep_x(s, &b->pt[r]);
            for (int k = 0; k < GDR_SWEEP_ORDERS; ++k)
                z[(size_t)k * b->n + i] = b->pt[r].order_m[k];
        }
        gdr_axes_add_map(a, x, b->n, orders, GDR_SWEEP_ORDERS, z, &ms, err);
        free(x);
        free(z);
    }
    char caption[GDR_FIGURE_TEXT_MAX];
    snprintf(caption, sizeof caption,
             "The single-sided amplitude of the mesh deflection delta of sweep %s at mesh "
             "orders 0.5 to 8 (order 1: the mesh frequency) over the recorded periods of each "
             "point, %s, on a logarithmic colour scale shared by the panels (at most four "
             "decades below the largest amplitude; lower ones take the darkest colour).",
             s->name, rows == 2 ? "up sweep above, down sweep below" : "one branch");
    return gdr_fig_emit(ctx, f, name, title, caption, s->name, GDR_SECTION_SWEEPS, err);
}

static gd_status fig_contact_loss(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err)
{
    char title[GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX];
    snprintf(title, sizeof title, "Sweep %s: time share of contact loss", s->name);
    snprintf(name, sizeof name, "sweep_%s_contact_loss", s->name);
    gdr_axes *a = NULL;
    gdr_figure *f = gdr_fig_sweep_single_panel(ctx, s, title, "time share", "", &a, err);
    if (f == NULL)
        return err->status;
    bool backside = false;
    for (int d = 0; d < 2; ++d)
        for (size_t i = 0; i < s->branch[d].n; ++i)
            backside = backside || s->branch[d].pt[i].backside_time_fraction > 0.0;
    static const char *const loss_label[2] = {"contact loss, up", "contact loss, down"};
    static const char *const back_label[2] = {"back side, up", "back side, down"};
    for (int d = 0; d < 2; ++d)
        add_branch(s, a, d, FIELD(contact_loss_time_fraction), 1.0, loss_label[d], err);
    if (backside)
        for (int d = 0; d < 2; ++d) {
            const gdr_sweep_branch *b = &s->branch[d];
            if (!b->present)
                continue;
            double *x = malloc(b->n * sizeof *x), *y = malloc(b->n * sizeof *y);
            if (x != NULL && y != NULL) {
                for (size_t i = 0; i < b->n; ++i) {
                    x[i] = gdr_fig_sweep_x(s, &b->pt[i]);
                    y[i] = b->pt[i].backside_time_fraction;
                }
                gdr_series_style st = {.label = back_label[d], .style = GDR_STYLE_LINE_MARKERS,
                                       .color = d == 0 ? GDR_OI_SKY : GDR_OI_ORANGE,
                                       .dash = GDR_DASH_DOTTED, .line_width_pt = 1.5,
                                       .marker = GDR_MARKER_SQUARE, .marker_size_pt = 3.5};
                gdr_axes_add_series(a, x, y, b->n, &st, err);
            }
            free(x);
            free(y);
        }
    /* a share: 0 at the bottom, at least up to 0.05 so that no loss reads as none */
    double top = 0.05;
    for (int d = 0; d < 2; ++d)
        for (size_t i = 0; i < s->branch[d].n; ++i)
            top = fmax(top, fmax(s->branch[d].pt[i].contact_loss_time_fraction,
                                 s->branch[d].pt[i].backside_time_fraction));
    gdr_axes_set_limits(a, GDR_AXIS_Y, -0.02 * top, 1.05 * top);
    char caption[GDR_FIGURE_TEXT_MAX], v[2][GDR_SWEEP_TEXT_MAX + 32];
    for (int d = 0; d < 2; ++d) {
        if (isfinite(s->first_contact_loss[d]))
            snprintf(v[d], sizeof v[d], "%.6g %s", s->first_contact_loss[d],
                     gdr_sweep_is_speed(s) ? "rpm" : s->unit);
        else
            snprintf(v[d], sizeof v[d], "never");
    }
    snprintf(caption, sizeof caption,
             "The share of the recorded time in which the teeth of sweep %s are out of "
             "contact%s, on both branches. First contact loss: up sweep %s, down sweep %s.",
             s->name, backside ? " (and in which they touch on the back side, dotted)" : "",
             s->branch[0].present ? v[0] : "not swept", s->branch[1].present ? v[1] : "not swept");
    return gdr_fig_emit(ctx, f, name, title, caption, s->name, GDR_SECTION_SWEEPS, err);
}

static gd_status draw_one(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err)
{
    gd_status st = fig_dynamic_factor(ctx, s, err);
    if (st == GD_OK)
        st = fig_delta(ctx, s, err);
    if (st == GD_OK)
        st = fig_bifurcation(ctx, s, err);
    if (st == GD_OK)
        st = fig_orders(ctx, s, err);
    if (st == GD_OK)
        st = fig_contact_loss(ctx, s, err);
    if (st == GD_OK) /* the safety factors of rating.csv, when the sweep has one */
        st = gdr_fig_sweep_rating(ctx, s, err);
    return st;
}

gd_status gdr_figures_draw_sweep(const gdr_sweep *s, const char *figdir, const char *input_hash,
                                 gdr_figure_list *out, gd_error *err)
{
    gd_error local;
    if (err == NULL) { /* the figures read err->status: give them storage */
        gd_error_init(&local);
        err = &local;
    }
    gd_status st = gd_atomic_file_mkdirs(figdir, err);
    if (st != GD_OK)
        return st;
    gdr_fig_ctx ctx = {.figdir = figdir, .input_hash = input_hash ? input_hash : "",
                       .list = out, .cap = out->count};
    return draw_one(&ctx, s, err);
}

gd_status gdr_fig_sweeps(gdr_fig_ctx *ctx, gd_error *err)
{
    gdr_sweep_names names;
    gd_status st = gdr_sweeps_find(ctx->res->dir, &names, err);
    for (size_t i = 0; i < names.count && st == GD_OK; ++i) {
        char dir[sizeof ctx->res->dir + GDR_SWEEP_NAME_MAX + 2];
        snprintf(dir, sizeof dir, "%s/%s", ctx->res->dir, names.names[i]);
        gdr_sweep s;
        st = gdr_sweep_load(dir, &s, err);
        if (st == GD_OK)
            st = draw_one(ctx, &s, err);
        gdr_sweep_fini(&s);
    }
    gdr_sweep_names_fini(&names);
    return st;
}
