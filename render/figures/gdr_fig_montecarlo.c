/* gdr_fig_montecarlo.c — a tolerance study's figures (gdr_fig_montecarlo.h)
 * from its folder as read by gdr_mc_results: the histograms, empirical
 * CDFs and the scatter draw samples.csv's rows; the quantile lines are
 * statistics.json's values, not recomputed (the CDF passes through them
 * when the library's quantiles are order statistics of the same rows).
 *
 * The histogram bins are fixed by a stated rule, so that the same rows
 * always give the same figure: Freedman & Diaconis (1981, "On the
 * histogram as a density estimator: L2 theory", Z. Wahrscheinlichkeits-
 * theorie verw. Gebiete 57) — bin width 2 IQR n^(-1/3), the IQR between
 * the 25 and 75 % points of the rows (linear interpolation between order
 * statistics) — as equal bins from the smallest to the largest sample;
 * when the IQR is 0 (most samples equal, e.g. no contact loss in most)
 * ceil(sqrt(n)) bins instead. The histogram is drawn as its outline (a
 * step line), the CDF as the step function i/n at the sorted values.
 *
 * Marks: the 1, 50 and 99 % quantiles as grey dotted vertical lines
 * labelled above the frame; the [review] limit as a vermillion dashed
 * line: dynamic_factor_max on the dynamic factor (and as a horizontal line
 * on the scatter), and with contact_loss_allowed = false the share 0 on
 * the contact-loss share (every sample right of it fails). Samples that
 * did not solve (NaN outputs) are left out and counted in the caption.
 *
 * Not here: any statistic the library wrote (mean, quantiles, intervals,
 * correlations are read, not computed) and the chapter's text
 * (render/report/gdr_report_montecarlo.c).
 */
#include "gdr_fig_montecarlo.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"

#define MC_FIG_H 560
#define MC_SCATTER_H 640

void gdr_mc_limits_from_settings(const cJSON *settings, gdr_mc_limits *out)
{
    out->dynamic_factor_max = NAN;
    out->contact_loss_allowed = -1;
    const cJSON *r = cJSON_GetObjectItemCaseSensitive(settings, "review");
    if (!cJSON_IsObject(r))
        return;
    const cJSON *d = cJSON_GetObjectItemCaseSensitive(r, "dynamic_factor_max");
    if (cJSON_IsNumber(d) && isfinite(d->valuedouble))
        out->dynamic_factor_max = d->valuedouble;
    const cJSON *c = cJSON_GetObjectItemCaseSensitive(r, "contact_loss_allowed");
    if (cJSON_IsBool(c))
        out->contact_loss_allowed = cJSON_IsTrue(c) ? 1 : 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The p-point (0..1) of sorted s[n], interpolated between order statistics. */
static double sorted_point(const double *s, size_t n, double p)
{
    double h = p * (double)(n - 1);
    size_t i = (size_t)floor(h);
    if (i + 1 >= n)
        return s[n - 1];
    return s[i] + (h - (double)i) * (s[i + 1] - s[i]);
}

static size_t bins_sorted(const double *s, size_t n)
{
    if (n < 2 || !(s[n - 1] > s[0]))
        return 1;
    double iqr = sorted_point(s, n, 0.75) - sorted_point(s, n, 0.25);
    double k;
    if (iqr > 0.0)
        k = ceil((s[n - 1] - s[0]) / (2.0 * iqr * pow((double)n, -1.0 / 3.0)));
    else
        k = ceil(sqrt((double)n));
    if (!(k >= 1.0))
        k = 1.0;
    return k > GDR_MC_BINS_MAX ? GDR_MC_BINS_MAX : (size_t)k;
}

size_t gdr_mc_histogram_bins(const double *v, size_t n)
{
    if (n < 2)
        return 1;
    double *s = malloc(n * sizeof *s);
    if (s == NULL)
        return 1;
    memcpy(s, v, n * sizeof *s);
    qsort(s, n, sizeof *s, cmp_double);
    size_t k = bins_sorted(s, n);
    free(s);
    return k;
}

/* The solved values of output o, sorted, into a new array; *n how many. */
static double *solved_sorted(const gdr_mc *m, gdr_mc_output o, size_t *n)
{
    double *s = malloc((m->rows ? m->rows : 1) * sizeof *s);
    *n = 0;
    if (s == NULL)
        return NULL;
    for (size_t r = 0; r < m->rows; ++r) {
        double v = m->output_value[r * GDR_MC_OUTPUTS + (size_t)o];
        if (isfinite(v))
            s[(*n)++] = v;
    }
    qsort(s, *n, sizeof *s, cmp_double);
    return s;
}

/* The markup of an output's quantity on an axis. */
static const char *output_markup(gdr_mc_output o)
{
    switch (o) {
    case GDR_MC_DYNAMIC_FACTOR: return "dynamic factor";
    case GDR_MC_F_N_MAX: return "largest mesh force <i>F</i><sub>n,max</sub>";
    case GDR_MC_DELTA_RMS: return "rms of <i>δ</i>";
    case GDR_MC_DELTA_P2P: return "peak-to-peak of <i>δ</i>";
    case GDR_MC_CONTACT_LOSS: return "contact-loss time share";
    default: return "back-side contact time share";
    }
}

static const char *fig_suffix(gdr_mc_output o)
{
    switch (o) {
    case GDR_MC_DYNAMIC_FACTOR: return "df";
    case GDR_MC_F_N_MAX: return "fn";
    case GDR_MC_DELTA_RMS: return "rms";
    case GDR_MC_DELTA_P2P: return "p2p";
    case GDR_MC_CONTACT_LOSS: return "loss";
    default: return "back";
    }
}

/* The limit a [review] setting puts on output o, or NaN. */
static double review_limit(const gdr_mc_limits *lim, gdr_mc_output o)
{
    if (lim == NULL)
        return NAN;
    if (o == GDR_MC_DYNAMIC_FACTOR)
        return lim->dynamic_factor_max;
    if (o == GDR_MC_CONTACT_LOSS && lim->contact_loss_allowed == 0)
        return 0.0;
    return NAN;
}

/* The x range both panels share: the samples, the quantile lines and the
 * limit, padded; a single value gets a width of its own. */
static void x_limits(const double *s, size_t n, const gdr_mc_stats *st, double limit,
                     double *lo, double *hi)
{
    *lo = s[0];
    *hi = s[n - 1];
    if (st->present)
        for (int k = 0; k < GDR_MC_QUANTILES; ++k)
            if (isfinite(st->q[k].value)) {
                *lo = fmin(*lo, st->q[k].value);
                *hi = fmax(*hi, st->q[k].value);
            }
    if (isfinite(limit)) {
        *lo = fmin(*lo, limit);
        *hi = fmax(*hi, limit);
    }
    double w = *hi - *lo;
    if (!(w > 0.0))
        w = *lo != 0.0 ? 0.1 * fabs(*lo) : 0.01;
    *lo -= 0.04 * w;
    *hi += 0.04 * w;
    if (*hi - *lo < w) { /* one value: centre it */
        *lo -= 0.46 * w;
        *hi += 0.46 * w;
    }
}

static void marks(gdr_axes *a, const gdr_mc_stats *st, double limit, bool legend, gd_error *err)
{
    static const int shown[3] = {0, 2, 4}; /* 1, 50, 99 % */
    bool first = true;
    for (int k = 0; k < 3 && st->present; ++k) {
        double v = st->q[shown[k]].value;
        if (!isfinite(v) || (k > 0 && v == st->q[shown[k - 1]].value))
            continue; /* none, or drawn with the one before, which names both */
        char label[32];
        int w = snprintf(label, sizeof label, "%d", gdr_mc_quantile_percent[shown[k]]);
        for (int j = k + 1; j < 3 && st->q[shown[j]].value == v && w > 0; ++j)
            w += snprintf(label + w, sizeof label - (size_t)w, ", %d",
                          gdr_mc_quantile_percent[shown[j]]);
        snprintf(label + (w > 0 ? (size_t)w : 0), sizeof label - (w > 0 ? (size_t)w : 0), " %%");
        gdr_axes_add_refline_style(a, GDR_AXIS_X, v, label,
                                   legend && first ? "quantiles (statistics.json)" : NULL, -1,
                                   GDR_DASH_DOTTED, err);
        first = false;
    }
    if (isfinite(limit))
        gdr_axes_add_refline_style(a, GDR_AXIS_X, limit, "limit", legend ? "[review] limit" : NULL,
                                   GDR_OI_VERMILLION, GDR_DASH_DASHED, err);
    gdr_axes_set_refline_rows(a, 3);
}

static gd_status fig_distribution(gdr_fig_ctx *ctx, const gdr_mc *m, gdr_mc_output o,
                                  const gdr_mc_limits *lim, gd_error *err)
{
    size_t n = 0;
    double *s = solved_sorted(m, o, &n);
    if (s == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "Monte Carlo figure: out of memory");
    if (n == 0) {
        free(s);
        return GD_OK;
    }
    const gdr_mc_stats *st = &m->out[o];
    double limit = review_limit(lim, o);
    size_t k = bins_sorted(s, n);
    double lo = s[0], hi = s[n - 1];
    double xlo, xhi;
    x_limits(s, n, st, limit, &xlo, &xhi);
    if (o == GDR_MC_CONTACT_LOSS || o == GDR_MC_BACKSIDE) {
        /* a share: from 0, and at least to 0.05 so that none reads as none
         * (as the sweep's contact-loss figure) */
        double top = fmax(0.05, xhi);
        xlo = -0.02 * top;
        xhi = 1.04 * top;
    }
    if (!(hi > lo)) { /* one narrow bin around the single value */
        double w = 0.025 * (xhi - xlo);
        lo = fmax(lo - w, xlo); /* inside the frame (a share's starts near 0) */
        hi += w;
    }
    double width = (hi - lo) / (double)k;
    size_t *count = calloc(k, sizeof *count);
    double *hx = malloc((k + 2) * sizeof *hx), *hy = malloc((k + 2) * sizeof *hy);
    double *cx = malloc((n + 1) * sizeof *cx), *cy = malloc((n + 1) * sizeof *cy);
    gd_status rc = GD_OK;
    gdr_figure *f = NULL;
    if (count == NULL || hx == NULL || hy == NULL || cx == NULL || cy == NULL) {
        rc = gd_error_set(err, GD_ERR_NOMEM, "Monte Carlo figure: out of memory");
        goto done;
    }
    for (size_t i = 0; i < n; ++i) {
        size_t b = (size_t)floor((s[i] - lo) / width);
        count[b < k ? b : k - 1]++; /* the largest sample closes the last bin */
    }
    /* outline: up at the first edge, across each bin, down at the last */
    size_t top = 0;
    hx[0] = lo;
    hy[0] = 0.0;
    for (size_t b = 0; b < k; ++b) {
        hx[b + 1] = lo + (double)b * width;
        hy[b + 1] = (double)count[b];
        top = count[b] > top ? count[b] : top;
    }
    hx[k + 1] = hi;
    hy[k + 1] = 0.0;
    /* the empirical CDF: 0 left of the smallest, i/n from the i-th */
    cx[0] = s[0];
    cy[0] = 0.0;
    for (size_t i = 0; i < n; ++i) {
        cx[i + 1] = s[i];
        cy[i + 1] = (double)(i + 1) / (double)n;
    }

    char title[GDR_FIGURE_TEXT_MAX], tm[2 * GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX];
    snprintf(title, sizeof title, "Tolerance study %s: %s", m->name, gdr_mc_output_name(o));
    snprintf(name, sizeof name, "mc_%s_%s", m->name, fig_suffix(o));
    gdr_plot_escape(title, tm, sizeof tm, err);
    f = gdr_fig_begin(ctx, 1, 2, MC_FIG_H, tm, m->name, err);
    if (f == NULL) {
        rc = err->status;
        goto done;
    }
    const char *unit = gdr_mc_output_unit(o);
    gdr_axes *h = gdr_figure_axes(f, 0, 0), *c = gdr_figure_axes(f, 0, 1);
    char hist_label[96];
    snprintf(hist_label, sizeof hist_label, "%zu samples, %zu bin%s", n, k, k == 1 ? "" : "s");
    gdr_series_style hs = {.label = hist_label, .style = GDR_STYLE_STEP, .color = GDR_OI_BLUE,
                           .line_width_pt = 1.4};
    gdr_series_style cs = {.label = "empirical CDF", .style = GDR_STYLE_STEP,
                           .color = GDR_OI_BLUE, .line_width_pt = 1.4};
    gdr_axes_set_label(h, GDR_AXIS_X, output_markup(o), unit, err);
    gdr_axes_set_label(h, GDR_AXIS_Y, "samples per bin", "", err);
    gdr_axes_set_label(c, GDR_AXIS_X, output_markup(o), unit, err);
    gdr_axes_set_label(c, GDR_AXIS_Y, "share of samples ≤ <i>x</i>", "", err);
    gdr_axes_add_series(h, hx, hy, k + 2, &hs, err);
    gdr_axes_add_series(c, cx, cy, n + 1, &cs, err);
    gdr_axes_set_limits(h, GDR_AXIS_X, xlo, xhi);
    gdr_axes_set_limits(c, GDR_AXIS_X, xlo, xhi);
    gdr_axes_set_limits(h, GDR_AXIS_Y, 0.0, 1.08 * (double)(top > 0 ? top : 1));
    gdr_axes_set_limits(c, GDR_AXIS_Y, 0.0, 1.04);
    marks(h, st, limit, true, err);
    marks(c, st, limit, false, err);
    gdr_axes_set_legend(h, GDR_LEGEND_OUTSIDE);
    gdr_axes_set_legend(c, GDR_LEGEND_OUTSIDE);

    char caption[GDR_FIGURE_TEXT_MAX];
    bool fd = k > 1 && sorted_point(s, n, 0.75) > sorted_point(s, n, 0.25);
    int w = snprintf(caption, sizeof caption,
                     "The %s of the %zu solved samples of tolerance study %s: histogram "
                     "(%zu equal bins from the smallest to the largest sample, %s) and "
                     "empirical cumulative distribution. ",
                     gdr_mc_output_name(o), n, m->name, k,
                     k == 1 ? "all samples equal"
                            : (fd ? "Freedman–Diaconis rule: width 2 IQR/n^(1/3)"
                                  : "sqrt(n) rule: the interquartile range is 0"));
    if (w > 0 && (size_t)w < sizeof caption && st->present)
        w += snprintf(caption + w, sizeof caption - (size_t)w,
                      "Dotted: the 1, 50 and 99 %% quantiles of statistics.json. ");
    if (w > 0 && (size_t)w < sizeof caption && isfinite(limit))
        w += snprintf(caption + w, sizeof caption - (size_t)w,
                      o == GDR_MC_CONTACT_LOSS
                          ? "Dashed: the [review] limit (no contact loss allowed: any share "
                            "above 0 fails). "
                          : "Dashed: the [review] limit %.6g. ",
                      limit);
    if (w > 0 && (size_t)w < sizeof caption && n < m->rows)
        snprintf(caption + w, sizeof caption - (size_t)w,
                 "%zu of %zu samples did not solve and are left out.", m->rows - n, m->rows);
    size_t len = strlen(caption);
    while (len > 0 && caption[len - 1] == ' ')
        caption[--len] = '\0';
    rc = gdr_fig_emit(ctx, f, name, title, caption, m->name, GDR_SECTION_MONTECARLO, err);
done:
    free(s);
    free(count);
    free(hx);
    free(hy);
    free(cx);
    free(cy);
    return rc;
}

static gd_status fig_scatter(gdr_fig_ctx *ctx, const gdr_mc *m, const gdr_mc_limits *lim,
                             gd_error *err)
{
    int in = gdr_mc_most_influential(m, GDR_MC_DYNAMIC_FACTOR);
    if (in < 0)
        return GD_OK;
    const gdr_mc_input *inp = &m->inputs[in];
    double *x = malloc((m->rows ? m->rows : 1) * sizeof *x);
    double *y = malloc((m->rows ? m->rows : 1) * sizeof *y);
    gd_status rc = GD_OK;
    if (x == NULL || y == NULL) {
        rc = gd_error_set(err, GD_ERR_NOMEM, "Monte Carlo figure: out of memory");
        goto done;
    }
    size_t n = 0;
    for (size_t r = 0; r < m->rows; ++r) {
        double v = m->output_value[r * GDR_MC_OUTPUTS + GDR_MC_DYNAMIC_FACTOR];
        if (!isfinite(v))
            continue;
        x[n] = m->input_value[r * m->n_inputs + (size_t)in];
        y[n++] = v;
    }
    if (n == 0)
        goto done;
    char title[GDR_FIGURE_TEXT_MAX], tm[2 * GDR_FIGURE_TEXT_MAX], name[GDR_FIGURE_NAME_MAX];
    /* the key is on the x axis: the title stays short enough for the width */
    snprintf(title, sizeof title, "Tolerance study %s: dynamic factor against its most "
             "influential input", m->name);
    snprintf(name, sizeof name, "mc_%s_scatter", m->name);
    gdr_plot_escape(title, tm, sizeof tm, err);
    gdr_figure *f = gdr_fig_begin(ctx, 1, 1, MC_SCATTER_H, tm, m->name, err);
    if (f == NULL) {
        rc = err->status;
        goto done;
    }
    gdr_axes *a = gdr_figure_axes(f, 0, 0);
    size_t stem = 0;
    const char *unit = gdr_mc_key_unit(inp->key, &stem);
    char plain[GDR_MC_KEY_MAX], q[2 * GDR_MC_KEY_MAX];
    snprintf(plain, sizeof plain, "%.*s", (int)stem, inp->key);
    gdr_plot_escape(plain, q, sizeof q, err);
    gdr_axes_set_label(a, GDR_AXIS_X, q, unit, err);
    /* the case file's unit as written ("µm"): no SI prefix added to it,
     * a power of ten for large values ("10^8 N/m") */
    gdr_axes_set_unit_mode(a, GDR_AXIS_X, GDR_UNIT_POWER);
    double xlo = INFINITY, xhi = -INFINITY;
    for (size_t i = 0; i < n; ++i) {
        xlo = fmin(xlo, x[i]);
        xhi = fmax(xhi, x[i]);
    }
    if (xhi > xlo) /* whole markers at the ends */
        gdr_axes_set_limits(a, GDR_AXIS_X, xlo - 0.02 * (xhi - xlo), xhi + 0.02 * (xhi - xlo));
    gdr_axes_set_label(a, GDR_AXIS_Y, "dynamic factor", "", err);
    char label[96];
    snprintf(label, sizeof label, "samples (Spearman ρ = %.3f)",
             m->rho[in][GDR_MC_DYNAMIC_FACTOR]);
    gdr_series_style ss = {.label = label, .style = GDR_STYLE_MARKERS, .color = GDR_OI_BLUE,
                           .marker = GDR_MARKER_CIRCLE, .marker_size_pt = 3.0};
    gdr_axes_add_series(a, x, y, n, &ss, err);
    double limit = lim ? lim->dynamic_factor_max : NAN;
    if (isfinite(limit))
        gdr_axes_add_refline_style(a, GDR_AXIS_Y, limit, "limit", "[review] limit",
                                   GDR_OI_VERMILLION, GDR_DASH_DASHED, err);
    gdr_axes_set_legend(a, GDR_LEGEND_OUTSIDE);
    char caption[GDR_FIGURE_TEXT_MAX];
    snprintf(caption, sizeof caption,
             "The dynamic factor of each of the %zu solved samples of tolerance study %s "
             "against %s (%s), the input with the largest |Spearman rank correlation| with "
             "it (rho = %.3f, statistics.json)%s.",
             n, m->name, inp->key, unit[0] ? unit : "dimensionless",
             m->rho[in][GDR_MC_DYNAMIC_FACTOR],
             isfinite(limit) ? "; dashed: the [review] limit of the dynamic factor" : "");
    rc = gdr_fig_emit(ctx, f, name, title, caption, m->name, GDR_SECTION_MONTECARLO, err);
done:
    free(x);
    free(y);
    return rc;
}

static gd_status draw_one(gdr_fig_ctx *ctx, const gdr_mc *m, const gdr_mc_limits *lim,
                          gd_error *err)
{
    static const gdr_mc_output shown[] = {GDR_MC_DYNAMIC_FACTOR, GDR_MC_F_N_MAX,
                                          GDR_MC_DELTA_P2P, GDR_MC_CONTACT_LOSS};
    gd_status st = GD_OK;
    for (size_t i = 0; i < sizeof shown / sizeof shown[0] && st == GD_OK; ++i)
        st = fig_distribution(ctx, m, shown[i], lim, err);
    if (st == GD_OK)
        st = fig_scatter(ctx, m, lim, err);
    return st;
}

gd_status gdr_figures_draw_montecarlo(const gdr_mc *m, const gdr_mc_limits *lim,
                                      const char *figdir, const char *input_hash,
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
    return draw_one(&ctx, m, lim, err);
}

gd_status gdr_fig_montecarlos(gdr_fig_ctx *ctx, gd_error *err)
{
    gdr_mc_names names;
    gd_status st = gdr_mc_find(ctx->res->dir, &names, err);
    gdr_mc_limits lim;
    gdr_mc_limits_from_settings(ctx->res->settings, &lim);
    for (size_t i = 0; i < names.count && st == GD_OK; ++i) {
        char dir[sizeof ctx->res->dir + GDR_MC_NAME_MAX + 2];
        snprintf(dir, sizeof dir, "%s/%s", ctx->res->dir, names.names[i]);
        gdr_mc *m = malloc(sizeof *m); /* large: not on the stack */
        if (m == NULL) {
            st = gd_error_set(err, GD_ERR_NOMEM, "Monte Carlo figures: out of memory");
            break;
        }
        st = gdr_mc_load(dir, m, err);
        if (st == GD_OK)
            st = draw_one(ctx, m, &lim, err);
        gdr_mc_fini(m);
        free(m);
    }
    gdr_mc_names_fini(&names);
    return st;
}
