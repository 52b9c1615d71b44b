/* gdr_fig_history.c — the studies' time histories and spectra: three
 * signals (helix study: z_p, theta_p, F_z; torque study: y_p, theta_p, F_y)
 * of every case of the study, one panel per signal, the cases overlaid.
 *
 * Time histories show the last few mesh periods of the steady window, every
 * stored row, as the deviation from the steady mean (the means differ by
 * far more than the vibration between cases; each mean is in the legend).
 * Spectra are spectrum.csv's single-sided amplitudes against mesh order on
 * a log axis, up to order MAX_ORDER, with the orders marked.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gdr_fig_impl.h"

#define HISTORY_PERIODS 3.0
#define MAX_ORDER 10

/* Appends "; <case>: v0, v1, v2." for every case of the figure to the
 * caption (w characters written so far), the values from value(). */
static void caption_values(const gdr_fig_ctx *ctx, const size_t *idx, size_t n,
                           const char *study, const gd_signal sig[3],
                           double (*value)(const gdr_case_results *, gd_signal), char *caption,
                           size_t size, int w)
{
    for (size_t i = 0; i < n && w > 0 && (size_t)w < size; ++i) {
        const gdr_case_results *c = &ctx->res->cases[idx[i]];
        char cl[96], v[3][64];
        gdr_fig_case_plain_label(c, study, cl, sizeof cl);
        for (int p = 0; p < 3; ++p)
            gdr_fig_format_si(value(c, sig[p]), gdr_fig_signal_unit(sig[p]), v[p], sizeof v[p]);
        w += snprintf(caption + w, size - (size_t)w, "%s %s: %s, %s, %s", i ? ";" : "", cl,
                      v[0], v[1], v[2]);
    }
    if (w > 0 && (size_t)w < size)
        snprintf(caption + w, size - (size_t)w, ".");
}

static double order1(const gdr_case_results *c, gd_signal s)
{
    return gdr_fig_harmonic(c, s, 1);
}

/* The window spectrum.csv was computed with (summary.json harmonics.window):
 * `run --window` chooses it, so the caption must not assume one. */
static const char *spectrum_window(const gdr_case_results *c)
{
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(c->summary_json, "harmonics");
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(h, "window");
    return cJSON_IsString(w) ? w->valuestring : "rectangular";
}

gd_status gdr_fig_histories(gdr_fig_ctx *ctx, const char *study, const size_t *idx, size_t n,
                            const gd_signal sig[3], gdr_section section, gd_error *err)
{
    char title[256], name[GDR_FIGURE_NAME_MAX], caption[GDR_FIGURE_TEXT_MAX];
    snprintf(title, sizeof title, "%s: time histories over the last %.0f mesh periods",
             gdr_fig_study_title(study), HISTORY_PERIODS);
    gdr_figure *f = gdr_fig_begin(ctx, 3, 1, 1000, title, "", err);
    if (f == NULL)
        return err->status;
    const gdr_case_results *c0 = &ctx->res->cases[idx[0]];
    size_t maxrows = (size_t)ceil(HISTORY_PERIODS * c0->info.mesh_period_s /
                                  c0->response.dt_row_s) + 2;
    for (size_t i = 1; i < n; ++i) {
        const gdr_case_results *c = &ctx->res->cases[idx[i]];
        size_t r = (size_t)ceil(HISTORY_PERIODS * c->info.mesh_period_s / c->response.dt_row_s)
                   + 2;
        if (r > maxrows)
            maxrows = r;
    }
    double *x = malloc(2 * maxrows * sizeof *x);
    if (x == NULL) {
        gdr_figure_free(f);
        return gd_error_set(err, GD_ERR_NOMEM, "%s histories: out of memory", study);
    }
    double *y = x + maxrows;
    for (int p = 0; p < 3; ++p) {
        gdr_axes *a = gdr_figure_axes(f, p, 0);
        char q[128];
        snprintf(q, sizeof q, "%s − mean", gdr_fig_signal_symbol(sig[p]));
        gdr_axes_set_label(a, GDR_AXIS_X, "<i>t</i>/<i>T</i><sub>m</sub>", "", err);
        gdr_axes_set_label(a, GDR_AXIS_Y, q, gdr_fig_signal_unit(sig[p]), err);
        gdr_axes_set_legend(a, GDR_LEGEND_OUTSIDE);
        for (size_t i = 0; i < n; ++i) {
            const gdr_case_results *c = &ctx->res->cases[idx[i]];
            const gd_response *r = &c->response;
            size_t first = gdr_fig_tail_first(c, HISTORY_PERIODS), m = r->rows - first;
            if (m > maxrows)
                m = maxrows;
            first = r->rows - m;
            double mean = c->summary.steady[sig[p]].mean;
            for (size_t j = 0; j < m; ++j) {
                x[j] = r->t_s[first + j] / c->info.mesh_period_s;
                y[j] = r->signal[sig[p]][first + j] - mean;
            }
            char lab[256], cl[96], mv[64];
            gdr_fig_case_label(c, study, cl, sizeof cl);
            gdr_fig_format_si(mean, gdr_fig_signal_unit(sig[p]), mv, sizeof mv);
            /* Legends are markup: a real minus sign. */
            const char *sign = mv[0] == '-' ? "−" : "";
            snprintf(lab, sizeof lab, "%s, mean %s%s", cl, sign, mv[0] == '-' ? mv + 1 : mv);
            gdr_series_style s = {.label = lab, .color = (int)i};
            gdr_axes_add_series(a, x, y, m, &s, err);
        }
    }
    free(x);
    int w = snprintf(caption, sizeof caption,
                     "%s, %s and %s of every case of the %s study over the last %.0f mesh "
                     "periods of the steady window (every stored row), drawn as the deviation "
                     "from each case's steady mean so that the vibrations can be compared; "
                     "the means are in the legends. Amplitudes (half the steady "
                     "peak-to-peak):",
                     gdr_fig_signal_plain(sig[0]), gdr_fig_signal_plain(sig[1]),
                     gdr_fig_signal_plain(sig[2]), study, HISTORY_PERIODS);
    caption_values(ctx, idx, n, study, sig, gdr_fig_amplitude, caption, sizeof caption, w);
    snprintf(name, sizeof name, "%s_histories", study);
    return gdr_fig_emit(ctx, f, name, title, caption, "", section, err);
}

gd_status gdr_fig_spectra(gdr_fig_ctx *ctx, const char *study, const size_t *idx, size_t n,
                          const gd_signal sig[3], gd_error *err)
{
    char title[256], name[GDR_FIGURE_NAME_MAX], caption[GDR_FIGURE_TEXT_MAX];
    snprintf(title, sizeof title, "%s: amplitude spectra against mesh order",
             gdr_fig_study_title(study));
    gdr_figure *f = gdr_fig_begin(ctx, 3, 1, 1000, title, "", err);
    if (f == NULL)
        return err->status;
    for (int p = 0; p < 3; ++p) {
        gdr_axes *a = gdr_figure_axes(f, p, 0);
        char q[128];
        snprintf(q, sizeof q, "|%s|", gdr_fig_signal_symbol(sig[p]));
        gdr_axes_set_label(a, GDR_AXIS_X, "mesh order <i>f</i> <i>T</i><sub>m</sub>", "",
                           err);
        gdr_axes_set_label(a, GDR_AXIS_Y, q, gdr_fig_signal_unit(sig[p]), err);
        gdr_axes_set_log(a, GDR_AXIS_Y, true);
        gdr_axes_set_limits(a, GDR_AXIS_X, 0.0, MAX_ORDER + 0.5);
        gdr_axes_set_legend(a, GDR_LEGEND_OUTSIDE);
        for (int h = 1; h <= MAX_ORDER; ++h) {
            char lab[16];
            snprintf(lab, sizeof lab, "%d×", h);
            gdr_axes_add_refline(a, GDR_AXIS_X, (double)h, p == 0 ? lab : NULL, err);
        }
        for (size_t i = 0; i < n; ++i) {
            const gdr_case_results *c = &ctx->res->cases[idx[i]];
            size_t m = 0;
            while (m < c->spectrum_bins && c->spectrum_order[m] <= MAX_ORDER + 0.5)
                m++;
            /* Bin 0 is the removed mean (round-off only): not shown. */
            char cl[96];
            gdr_fig_case_label(c, study, cl, sizeof cl);
            /* The spectrum as a line (out of the legend), and a marker on the
             * bin of each whole order so that overlaid cases stay apart. */
            gdr_series_style s = {.label = NULL, .color = (int)i, .line_width_pt = 1.0};
            if (m > 1)
                gdr_axes_add_series(a, c->spectrum_order + 1, c->spectrum[sig[p]] + 1, m - 1,
                                    &s, err);
            double px[MAX_ORDER], py[MAX_ORDER];
            size_t np = 0;
            for (size_t k = 1; k < m; ++k) {
                double o = c->spectrum_order[k], h = floor(o + 0.5);
                if (h >= 1.0 && fabs(o - h) < 1e-9 * h && np < MAX_ORDER) {
                    px[np] = o;
                    py[np++] = c->spectrum[sig[p]][k];
                }
            }
            static const gdr_marker mk[3] = {GDR_MARKER_CIRCLE, GDR_MARKER_SQUARE,
                                             GDR_MARKER_TRIANGLE};
            gdr_series_style sm = {.label = cl, .color = (int)i, .style = GDR_STYLE_MARKERS,
                                   .marker = mk[i % 3], .marker_size_pt = 5.0};
            if (np > 0)
                gdr_axes_add_series(a, px, py, np, &sm, err);
        }
    }
    int w = snprintf(caption, sizeof caption,
                     "Single-sided amplitude spectra (spectrum.csv: the steady window trimmed "
                     "to whole mesh periods, %s window, a sinusoid of amplitude A "
                     "reads A) of %s, %s and %s for every case of the %s study, against mesh "
                     "order on a log axis (8 decades below the largest peak); the markers sit "
                     "on the bins of the whole orders, dashed lines mark the orders 1x to "
                     "%dx. Order-1 amplitudes (summary.json harmonics):",
                     spectrum_window(&ctx->res->cases[idx[0]]), gdr_fig_signal_plain(sig[0]),
                     gdr_fig_signal_plain(sig[1]), gdr_fig_signal_plain(sig[2]), study, MAX_ORDER);
    caption_values(ctx, idx, n, study, sig, order1, caption, sizeof caption, w);
    snprintf(name, sizeof name, "%s_spectra", study);
    return gdr_fig_emit(ctx, f, name, title, caption, "", GDR_SECTION_SPECTRA, err);
}
