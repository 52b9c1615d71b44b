/* gdr_fig_sweep.h — the figures of a sweep folder (gdr_sweep_results.h),
 * five per sweep, each as PNG, SVG, PDF and CSV in figdir, named
 * sweep_<NAME>_<figure> and listed with section GDR_SECTION_SWEEPS and the
 * sweep's name in case_id (the report's chapter picks them by it):
 *   _dynamic_factor  both branches, resonance speeds, contact-loss region,
 *                    jump intervals and jump speeds
 *   _delta           delta rms and peak-to-peak
 *   _bifurcation     the Poincaré samples of delta (bifurcation diagram)
 *   _orders          delta's amplitude over speed and mesh order (colour map)
 *   _contact_loss    contact-loss (and back-side) time share
 * A sweep over another key than the speed is drawn against its swept value
 * in the case file's unit; it has no resonance lines (jumps.json has none).
 * A sweep folder with a rating.csv gets two more (gdr_fig_rating.c):
 *   _safety_contact  S_H of pinion and gear under K_v,sim and method B's K_v
 *   _safety_bending  S_F likewise, each with its minimum as a line
 */
#ifndef GDR_FIG_SWEEP_H
#define GDR_FIG_SWEEP_H

#include "gdr_fig_impl.h"
#include "gdr_sweep_results.h"

/* The five figures of one sweep, appended to out (which may hold figures
 * already); input_hash goes into the files' provenance ("" for none). */
gd_status gdr_figures_draw_sweep(const gdr_sweep *s, const char *figdir, const char *input_hash,
                                 gdr_figure_list *out, gd_error *err);

/* A figure of one panel against the swept value, SWEEP_FIG_H high, its
 * legend outside the data: the frame the single-panel sweep figures share
 * (title, x axis and limits, y label). NULL (err set) when the figure
 * cannot be made. */
gdr_figure *gdr_fig_sweep_single_panel(gdr_fig_ctx *ctx, const gdr_sweep *s, const char *title,
                                       const char *y_markup, const char *y_unit,
                                       gdr_axes **axes, gd_error *err);

/* The x of a sweep point as the sweep figures draw it: the pinion speed of
 * a speed sweep, else the swept value. */
double gdr_fig_sweep_x(const gdr_sweep *s, const gdr_sweep_point *p);

/* The two safety-factor figures of s from s->dir/rating.csv (gdr_fig_rating.c);
 * nothing, GD_OK, when the folder has none. The limits are those of
 * ctx->res's report_settings.json (the defaults without one). */
gd_status gdr_fig_sweep_rating(gdr_fig_ctx *ctx, const gdr_sweep *s, gd_error *err);

/* Every sweep of ctx's results folder (gdr_sweeps_find), in name order;
 * none: nothing drawn, GD_OK. */
gd_status gdr_fig_sweeps(gdr_fig_ctx *ctx, gd_error *err);

#endif
