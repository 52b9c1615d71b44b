/* gdr_fig_stiffness.c — the paper's stiffness figure: k(t) over two mesh
 * periods at each helix angle of the helix study, the model as solved
 * (Table 1's harmonic form) beside the two models of the geometry, the
 * exact contact-line length times c' and the ISO 6336-1 mean c_gamma_alpha b
 * (README, The model). The study resolved the two on the case's own geometry,
 * with the ISO low-load correction at the load per width (T_p / r_p) / b as
 * gd_model.c does, and wrote the three curves to derived.json: drawn here
 * as read.
 *
 * One panel per helix angle, all on one y axis: inside a panel the three
 * models of one geometry meet (how far Table 1 is from the geometry), and
 * the shared axis lets the angles be compared across panels.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdr_fig_impl.h"

#define MAX_PANELS 6

static const double pi = 3.14159265358979323846;

gd_status gdr_fig_stiffness(gdr_fig_ctx *ctx, const size_t *idx, size_t n, gd_error *err)
{
    if (n > MAX_PANELS)
        n = MAX_PANELS;
    gd_status st = GD_OK;
    double lo = INFINITY, hi = -INFINITY;
    /* every panel's curves, sampled alike (derived.json "stiffness") */
    const gdr_derived *d0 = n > 0 ? &ctx->res->cases[idx[0]].info.derived : NULL;
    const size_t ns = d0 != NULL ? d0->samples : 0;
    double *tau = calloc(ns ? ns : 1, sizeof *tau);
    if (tau == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "stiffness figure: out of memory");
    for (size_t i = 0; i < ns; ++i)
        tau[i] = (double)i / (double)d0->samples_per_period;
    for (size_t p = 0; p < n && st == GD_OK; ++p) {
        const gdr_case_info *m = &ctx->res->cases[idx[p]].info;
        const gdr_derived *d = &m->derived;
        const double *k[3] = {d->k_as_solved_N_per_m, d->k_contact_line_N_per_m,
                              d->k_iso6336_N_per_m};
        if (d->samples != ns || d->samples_per_period != d0->samples_per_period ||
            k[0] == NULL || k[1] == NULL || k[2] == NULL) {
            st = gd_error_set(err, GD_ERR_INPUT,
                              "%s/%s/derived.json: the stiffness curves are missing or sampled "
                              "unlike the other cases'",
                              ctx->res->dir, m->id);
            break;
        }
        for (int j = 0; j < 3; ++j)
            for (size_t i = 0; i < ns; ++i) {
                lo = fmin(lo, k[j][i]);
                hi = fmax(hi, k[j][i]);
            }
    }
    if (st != GD_OK)
        goto done;

    int cols = (int)(n < 3 ? n : 3), rows = (int)((n + 2) / 3);
    const char *title = "Mesh stiffness over two mesh periods: Table 1 against the geometry";
    gdr_figure *f = gdr_fig_begin(ctx, rows, cols, rows > 1 ? 2 * GDR_FIG_H - 200 : GDR_FIG_H,
                                  title, "", err);
    if (f == NULL) {
        st = err->status;
        goto done;
    }
    double pad = 0.06 * (hi - lo);
    char caption[GDR_FIGURE_TEXT_MAX];
    int w = snprintf(caption, sizeof caption,
                     "Mesh stiffness k against the mesh phase t/T_m over two mesh periods, one "
                     "panel per helix angle on a common axis, so that within a panel the model "
                     "as solved (solid) meets the two models of the same geometry: the exact "
                     "contact-line length times c' (dashed; c' chosen so that its mean is the "
                     "ISO value) and the ISO 6336-1 mean stiffness c_gamma_alpha b (dotted, "
                     "with the low-load correction at the case's torque). Each model keeps "
                     "its own phase origin. Means:");
    for (size_t p = 0; p < n; ++p) {
        const gdr_case_info *m = &ctx->res->cases[idx[p]].info;
        double beta = m->helix_angle_rad * 180.0 / pi;
        gdr_axes *a = gdr_figure_axes(f, (int)p / 3, (int)p % 3);
        char t[128];
        snprintf(t, sizeof t, "<i>β</i> = %.4g°  (%s)", beta, m->id);
        gdr_axes_set_title(a, t, err);
        gdr_axes_set_label(a, GDR_AXIS_X, "<i>t</i>/<i>T</i><sub>m</sub>", "", err);
        gdr_axes_set_label(a, GDR_AXIS_Y, "<i>k</i>", "N/m", err);
        gdr_axes_set_limits(a, GDR_AXIS_X, 0.0, 2.0);
        gdr_axes_set_limits(a, GDR_AXIS_Y, lo - pad, hi + pad);
        char l0[96];
        snprintf(l0, sizeof l0, "%s (as solved)",
                 m->stiffness.model == GD_STIFFNESS_HARMONIC
                     ? "Table 1 harmonic"
                     : gd_stiffness_model_name(m->stiffness.model));
        gdr_series_style s0 = {.label = l0, .color = GDR_OI_BLUE, .line_width_pt = 1.8};
        gdr_series_style s1 = {.label = "contact line <i>c</i>′<i>L</i>(<i>t</i>)",
                               .color = GDR_OI_VERMILLION, .dash = GDR_DASH_DASHED};
        gdr_series_style s2 = {.label = "ISO 6336 <i>c</i><sub>γα</sub><i>b</i>",
                               .color = GDR_OI_GREEN, .dash = GDR_DASH_DOTTED,
                               .line_width_pt = 1.8};
        const gdr_derived *d = &m->derived;
        gdr_axes_add_series(a, tau, d->k_as_solved_N_per_m, ns, &s0, err);
        gdr_axes_add_series(a, tau, d->k_contact_line_N_per_m, ns, &s1, err);
        gdr_axes_add_series(a, tau, d->k_iso6336_N_per_m, ns, &s2, err);
        /* One legend, in the first panel: the series are the same in all. */
        gdr_axes_set_legend(a, p == 0 ? GDR_LEGEND_OUTSIDE : GDR_LEGEND_NONE);
        if (w > 0 && (size_t)w < sizeof caption)
            w += snprintf(caption + w, sizeof caption - (size_t)w,
                          "%s at %.4g deg: %.3g (as solved, amplitude %.3g; %.0f %% of the "
                          "ISO mean), %.3g (contact line, %.3g to %.3g) and %.3g N/m (ISO)",
                          p ? ";" : "", beta, m->stiffness.mean_N_per_m,
                          m->stiffness.amplitude_N_per_m,
                          100.0 * m->stiffness.mean_N_per_m / d->iso6336_mean_N_per_m,
                          d->contact_line_mean_N_per_m,
                          d->contact_line_min_N_per_m, d->contact_line_max_N_per_m,
                          d->iso6336_mean_N_per_m);
    }
    if (w > 0 && (size_t)w < sizeof caption)
        snprintf(caption + w, sizeof caption - (size_t)w, ".");
    st = gdr_fig_emit(ctx, f, "stiffness", title, caption, "", GDR_SECTION_STIFFNESS, err);
done:
    free(tau);
    return st;
}
