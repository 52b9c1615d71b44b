/* gdr_fig_montecarlo.h — the figures of a Monte Carlo folder
 * (gdr_mc_results.h), each as PNG, SVG, PDF and CSV in figdir, named
 * mc_<NAME>_<figure> and listed with section GDR_SECTION_MONTECARLO and
 * the study's name in case_id (the report's chapter picks them by it):
 *   _df, _fn, _p2p, _loss  per output (dynamic factor, largest mesh force,
 *                          peak-to-peak of delta, contact-loss time share):
 *                          the histogram of the samples (left) and their
 *                          empirical CDF (right), the 1, 50 and 99 %
 *                          quantiles of statistics.json and the [review]
 *                          limit marked as vertical lines
 *   _scatter               the dynamic factor of each sample against the
 *                          input with the largest |Spearman rho| with it
 *                          (statistics.json), in the input's unit
 * An output without any solved sample has no figure; a study whose inputs
 * have no correlation with the dynamic factor has no scatter.
 */
#ifndef GDR_FIG_MONTECARLO_H
#define GDR_FIG_MONTECARLO_H

#include "gdr_fig_impl.h"
#include "gdr_mc_results.h"

/* The [review] limits the figures mark (report_settings.json's "review"). */
typedef struct {
    double dynamic_factor_max;   /* NaN: no limit */
    int contact_loss_allowed;    /* -1: no limit, 0 false, 1 true */
} gdr_mc_limits;

/* The limits of a results folder's settings (NULL: none). */
void gdr_mc_limits_from_settings(const struct cJSON *settings, gdr_mc_limits *out);

/* The bins the histogram of n values uses (Freedman–Diaconis: width
 * 2 IQR / n^(1/3) over [min, max], at most GDR_MC_BINS_MAX; an IQR of 0:
 * ceil(sqrt(n)) bins; all values equal: 1). v need not be sorted. */
#define GDR_MC_BINS_MAX 100
size_t gdr_mc_histogram_bins(const double *v, size_t n);

/* The figures of one study, appended to out (which may hold figures
 * already); input_hash goes into the files' provenance ("" for none). */
gd_status gdr_figures_draw_montecarlo(const gdr_mc *m, const gdr_mc_limits *lim,
                                      const char *figdir, const char *input_hash,
                                      gdr_figure_list *out, gd_error *err);

/* Every study of ctx's results folder (gdr_mc_find), in name order; none:
 * nothing drawn, GD_OK. */
gd_status gdr_fig_montecarlos(gdr_fig_ctx *ctx, gd_error *err);

#endif
