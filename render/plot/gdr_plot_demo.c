/* gdr_plot_demo.c — draws figures of made-up but gear-like signals for a
 * person to look at:
 *   /tmp/plotdemo.{png,svg,pdf,csv}: a time history of the mesh deflection
 *     delta with the backlash band shaded and a legend, and a log-scale
 *     spectrum with the mesh orders marked;
 *   /tmp/plotdemo2.{...}: the other features (x10^8 N/m, step and marker
 *     series, a legend pushed outside, log-log, a constant signal).
 * Not a test; the tests are tests/test_plot.c and tests/test_ticks.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "gdr_plot.h"

#define N_T 2000
#define N_F 1200

static const double pi = 3.14159265358979323846;

static gd_status write_all(gdr_figure *fig, const char *base, gd_error *err)
{
    char path[512];
    const char *ext[4] = {"png", "svg", "pdf", "csv"};
    for (int i = 0; i < 4 && err->status == GD_OK; ++i) {
        snprintf(path, sizeof path, "%s.%s", base, ext[i]);
        if (i == 0)
            gdr_figure_write_png(fig, path, err);
        else if (i == 1)
            gdr_figure_write_svg(fig, path, err);
        else if (i == 2)
            gdr_figure_write_pdf(fig, path, err);
        else
            gdr_figure_write_csv(fig, path, err);
        if (err->status == GD_OK)
            printf("wrote %s\n", path);
    }
    return err->status;
}

static gd_status demo1(const char *base, gd_error *err)
{
    static double t[N_T], delta[N_T], delta_s[N_T], f[N_F], amp[N_F];
    const double fm = 1150.0; /* mesh frequency, Hz */
    const double b = 40e-6;   /* backlash, m */
    for (int i = 0; i < N_T; ++i) {
        t[i] = 0.01 * i / (N_T - 1);
        double ph = 2.0 * pi * fm * t[i];
        delta_s[i] = 8e-6 + 2e-6 * cos(ph);
        delta[i] = delta_s[i] + 9e-6 * sin(ph + 0.4) + 2.5e-6 * sin(2.0 * ph + 1.0) +
                   1.0e-6 * sin(3.0 * ph);
    }
    for (int i = 0; i < N_F; ++i) {
        f[i] = 6000.0 * i / (N_F - 1);
        double a = 3e-9 * (1.0 + 0.3 * sin(f[i] / 90.0));
        for (int k = 1; k <= 5; ++k) {
            double h = 8e-6 / pow(k, 1.6), w = 12.0;
            a += h / (1.0 + pow((f[i] - k * fm) / w, 2.0));
        }
        amp[i] = a;
    }

    gdr_figure *fig = gdr_figure_alloc(2, 1, 1500, 1150, 150.0, err);
    if (fig == NULL)
        return err->status;
    gdr_figure_set_title(fig, "Case demo-01: mesh deflection, time and frequency", err);
    gdr_figure_set_provenance(fig, "demo-01", "sha256:0123456789abcdef", err);

    gdr_axes *a = gdr_figure_axes(fig, 0, 0);
    gdr_axes_set_title(a, "Time history", err);
    gdr_axes_set_label(a, GDR_AXIS_X, "<i>t</i>", "s", err);
    gdr_axes_set_label(a, GDR_AXIS_Y, "<i>δ</i>", "m", err);
    gdr_axes_add_band(a, GDR_AXIS_Y, -b, 0.0, "backlash band (no contact)", -1, err);
    gdr_series_style s1 = {.label = "<i>δ</i> dynamic", .color = -1};
    gdr_series_style s2 = {.label = "<i>δ</i><sub>s</sub> static", .color = -1,
                           .dash = GDR_DASH_DASHED, .line_width_pt = 1.2};
    gdr_axes_add_series(a, t, delta, N_T, &s1, err);
    gdr_axes_add_series(a, t, delta_s, N_T, &s2, err);
    gdr_axes_add_refline(a, GDR_AXIS_Y, 0.0, NULL, err);

    gdr_axes *s = gdr_figure_axes(fig, 1, 0);
    gdr_axes_set_title(s, "Amplitude spectrum of <i>δ</i>", err);
    gdr_axes_set_label(s, GDR_AXIS_X, "<i>f</i>", "Hz", err);
    gdr_axes_set_label(s, GDR_AXIS_Y, "|<i>Δ</i>|", "m", err);
    gdr_axes_set_log(s, GDR_AXIS_Y, true);
    gdr_series_style s3 = {.label = "|<i>Δ</i>(<i>f</i>)|", .color = -1,
                           .line_width_pt = 1.2};
    gdr_axes_add_series(s, f, amp, N_F, &s3, err);
    for (int k = 1; k <= 5; ++k) {
        char lab[16];
        snprintf(lab, sizeof lab, "%d×", k);
        gdr_axes_add_refline(s, GDR_AXIS_X, k * fm, lab, err);
        double peak = 3e-9 + 8e-6 / pow(k, 1.6);
        gdr_axes_add_text(s, k * fm, peak, k == 1 ? "<i>f</i><sub>m</sub>" : "",
                          GDR_ANCHOR_LEFT, true, err);
    }
    gdr_axes_add_refline(s, GDR_AXIS_X, 3800.0, "<i>f</i><sub>n</sub>", err);
    gdr_axes_add_text(s, 3800.0, 3e-7, "mode 2: 3.80 kHz", GDR_ANCHOR_LEFT, false, err);
    if (err->status == GD_OK)
        write_all(fig, base, err);
    gdr_figure_free(fig);
    return err->status;
}

static gd_status demo2(const char *base, gd_error *err)
{
    enum { N = 600, M = 25 };
    static double t[N], k[N], fz1[N], fz2[N], c[N], sp[M], am[M], tm[M], km[M];
    for (int i = 0; i < N; ++i) {
        t[i] = 0.004 * i / (N - 1);
        double ph = fmod(t[i] * 1150.0, 1.0);
        k[i] = ph < 0.62 ? 3.1e8 : 4.3e8; /* single / double contact */
        fz1[i] = 1800.0 + 600.0 * sin(2 * pi * 1150.0 * t[i]) +
                 150.0 * sin(2 * pi * 4700.0 * t[i]);
        fz2[i] = 1800.0 + 450.0 * sin(2 * pi * 1150.0 * t[i] - 0.7);
        c[i] = 0.35;
    }
    for (int i = 0; i < M; ++i) {
        sp[i] = 100.0 * pow(1.25, i);
        am[i] = 1e-7 * pow(sp[i] / 100.0, 1.5) / (1.0 + pow((sp[i] - 2000.0) / 400.0, 2.0)) +
                1e-8;
        tm[i] = i * 0.004 / (M - 1);
        km[i] = fmod(tm[i] * 1150.0, 1.0) < 0.62 ? 3.1e8 : 4.3e8;
    }
    gdr_figure *fig = gdr_figure_alloc(2, 2, 1600, 1100, 150.0, err);
    if (fig == NULL)
        return err->status;
    gdr_figure_set_title(fig, "Feature check: scales, legends, log-log, constant", err);
    gdr_axes *a = gdr_figure_axes(fig, 0, 0);
    gdr_axes_set_title(a, "Mesh stiffness", err);
    gdr_axes_set_label(a, GDR_AXIS_X, "<i>t</i>", "s", err);
    gdr_axes_set_label(a, GDR_AXIS_Y, "<i>k</i><sub>m</sub>", "N/m", err);
    gdr_series_style st = {.label = "<i>k</i><sub>m</sub>(<i>t</i>)", .color = -1,
                           .style = GDR_STYLE_STEP};
    gdr_axes_add_series(a, t, k, N, &st, err);
    gdr_series_style sm = {.label = "sampled", .color = -1, .style = GDR_STYLE_MARKERS,
                           .marker = GDR_MARKER_SQUARE};
    gdr_axes_add_series(a, tm, km, M, &sm, err);
    gdr_axes *b = gdr_figure_axes(fig, 0, 1);
    gdr_axes_set_title(b, "Mesh force", err);
    gdr_axes_set_label(b, GDR_AXIS_X, "<i>t</i>", "s", err);
    gdr_axes_set_label(b, GDR_AXIS_Y, "<i>F</i><sub>z</sub>", "N", err);
    gdr_series_style s1 = {.label = "<i>F</i><sub>z</sub> pinion side", .color = -1};
    gdr_series_style s2 = {.label = "<i>F</i><sub>z</sub> wheel side", .color = -1,
                           .dash = GDR_DASH_DOTTED};
    gdr_axes_add_series(b, t, fz1, N, &s1, err);
    gdr_axes_add_series(b, t, fz2, N, &s2, err);
    gdr_axes *d = gdr_figure_axes(fig, 1, 0);
    gdr_axes_set_title(d, "Response against speed", err);
    gdr_axes_set_log(d, GDR_AXIS_X, true);
    gdr_axes_set_log(d, GDR_AXIS_Y, true);
    gdr_axes_set_label(d, GDR_AXIS_X, "<i>n</i><sub>1</sub>", "rpm", err);
    gdr_axes_set_label(d, GDR_AXIS_Y, "RMS <i>δ</i>", "m", err);
    gdr_series_style s3 = {.label = "RMS", .color = -1, .style = GDR_STYLE_LINE_MARKERS,
                           .marker = GDR_MARKER_TRIANGLE};
    gdr_axes_add_series(d, sp, am, M, &s3, err);
    gdr_axes_add_text(d, 2000.0, 1e-6, "resonance", GDR_ANCHOR_BOTTOM, false, err);
    gdr_axes *e = gdr_figure_axes(fig, 1, 1);
    gdr_axes_set_title(e, "A constant signal", err);
    gdr_axes_set_label(e, GDR_AXIS_X, "<i>t</i>", "s", err);
    gdr_axes_set_label(e, GDR_AXIS_Y, "<i>ε</i><sub>α</sub>", "", err);
    gdr_series_style s4 = {.label = "contact ratio", .color = -1};
    gdr_axes_add_series(e, t, c, N, &s4, err);
    if (err->status == GD_OK)
        write_all(fig, base, err);
    gdr_figure_free(fig);
    return err->status;
}

int main(int argc, char **argv)
{
    const char *base = argc > 1 ? argv[1] : "/tmp/plotdemo";
    gd_error err;
    gd_error_init(&err);
    char base2[512];
    snprintf(base2, sizeof base2, "%s2", base);
    if (demo1(base, &err) != GD_OK || demo2(base2, &err) != GD_OK) {
        fprintf(stderr, "gdr_plot_demo: %s\n", err.message);
        gdr_plot_release_caches();
        return 1;
    }
    gdr_plot_release_caches();
    return 0;
}
