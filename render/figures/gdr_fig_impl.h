/* gdr_fig_impl.h — what the figure families (gdr_fig_*.c) share with
 * gdr_figures.c: the drawing context (the list being filled, the output
 * folder, the provenance hash, the time split), the one routine that
 * writes a figure's four files and records it, and the signals' labels.
 * Not a public header.
 */
#ifndef GDR_FIG_IMPL_H
#define GDR_FIG_IMPL_H

#include <stdbool.h>
#include <stddef.h>

#include "gdr_figures.h"
#include "gdr_plot.h"

/* Figure sizes: a full-width figure of an HTML page at 150 dpi. */
#define GDR_FIG_W 1200
#define GDR_FIG_H 700
#define GDR_FIG_DPI 150.0

/* A figure built and waiting to be written (gdr_fig_flush). */
typedef struct {
    gdr_figure *fig;           /* owned until written */
    char name[GDR_FIGURE_NAME_MAX];
    gd_error err;              /* the writing's own: threads write side by side */
    size_t info;               /* its entry in the list (for the CPU split) */
} gdr_fig_job;

typedef struct {
    const gdr_results *res;
    const char *figdir;
    const char *input_hash;    /* provenance.json's input_sha256, or "" */
    gdr_figure_list *list;
    size_t cap;
    gdr_figure_options opt;    /* resolved: margin > 0 */
    double t_mark;             /* wall clock when the current figure started */
    /* Deferred writing (gdr_figures_draw_all sets it): gdr_fig_emit
     * records the figure in the list at once, in order, and queues its
     * files here; gdr_fig_flush writes the queue on opt.threads threads.
     * false (a context of zeros): each figure is written in gdr_fig_emit. */
    bool defer;
    gdr_fig_job *jobs;
    size_t n_jobs, jobs_cap;
} gdr_fig_ctx;

/* A figure of rows x cols panels of GDR_FIG_W x height_px, with the title
 * and the provenance ("all" when case_id is ""), started on the clock. */
gdr_figure *gdr_fig_begin(gdr_fig_ctx *ctx, int rows, int cols, int height_px,
                          const char *title, const char *case_id, gd_error *err);

/* Writes fig's PNG, SVG, PDF and CSV as figdir/<name>.*, appends its entry
 * (title and caption as plain text) to the list, adds the time since
 * gdr_fig_begin to draw_seconds and the writing to write_seconds, and frees
 * fig (also on failure). With ctx->defer the entry is appended and the
 * writing queued for gdr_fig_flush instead (fig freed there). */
gd_status gdr_fig_emit(gdr_fig_ctx *ctx, gdr_figure *fig, const char *name,
                       const char *title, const char *caption, const char *case_id,
                       gdr_section section, gd_error *err);

/* With ctx->defer: writes every queued figure's four files, on
 * ctx->opt.threads threads (< 1: one), frees them and empties the queue
 * (also on failure). The files are the same bytes whatever the number of
 * threads (each figure's are written by one thread, from its own data;
 * the SVG's root id is fixed, see gdr_plot.h). On failure err holds the
 * first failed figure's error in list order. Adds the call's wall time to
 * write_seconds. */
gd_status gdr_fig_flush(gdr_fig_ctx *ctx, gd_error *err);

/* Pango markup of a signal's symbol ("<i>F</i><sub>z</sub>") and its SI
 * unit ("N"); static strings. */
const char *gdr_fig_signal_symbol(gd_signal s);
const char *gdr_fig_signal_unit(gd_signal s);
/* Plain text of the symbol ("F_z"). */
const char *gdr_fig_signal_plain(gd_signal s);

/* The report's amplitude: half the steady peak-to-peak. */
double gdr_fig_amplitude(const gdr_case_results *c, gd_signal s);

/* The solved cases of a study (failed ones left out), in case-file order,
 * into idx (room for res->count); returns how many. */
size_t gdr_fig_study_cases(const gdr_results *res, const char *study, size_t *idx);

/* First row of the last `periods` mesh periods of c's response, not
 * before the steady window. */
size_t gdr_fig_tail_first(const gdr_case_results *c, double periods);

/* "Helix-angle study", "Driving-torque study", else the study's name. */
const char *gdr_fig_study_title(const char *study);
/* A case's place in its study, as legend markup ("<i>β</i> = 18°",
 * "<i>T</i><sub>p</sub> = 200 N·m", else the id) and as plain text. */
void gdr_fig_case_label(const gdr_case_results *c, const char *study, char *buf, size_t n);
void gdr_fig_case_plain_label(const gdr_case_results *c, const char *study, char *buf,
                              size_t n);
/* "-0.408 µm", "21.3 mrad", "552 N" (4 significant digits, an SI prefix
 * for m, rad, N, s, Hz; other units in e-notation). */
void gdr_fig_format_si(double v, const char *unit, char *buf, size_t n);
/* The same with the prefix chosen for ref's magnitude ("0.0054 nm"). */
void gdr_fig_format_si_as(double v, double ref, const char *unit, char *buf, size_t n);
/* summary.json harmonics: the amplitude of order h (1-based) of s, NAN if absent. */
double gdr_fig_harmonic(const gdr_case_results *c, gd_signal s, int h);

/* Appends "; <case>: v0, v1, v2." for every case of idx to the caption
 * (w characters written so far), the values from value(). */
void gdr_fig_caption_values(const gdr_fig_ctx *ctx, const size_t *idx, size_t n,
                            const char *study, const gd_signal sig[3],
                            double (*value)(const gdr_case_results *, gd_signal),
                            char *caption, size_t size, int w);

/* One case's spectra as the spectra figure draws them (arrays borrowed). */
typedef struct {
    const char *label;            /* legend markup: the case's place in its study */
    size_t bins;                  /* from 0 Hz (bin 0, the removed mean, is not drawn) */
    const double *frequency_Hz;   /* [bins] */
    const double *amplitude[3];   /* [bins] each: the three signals */
    double mesh_frequency_Hz;
} gdr_fig_spectrum_in;

/* The spectra figure from data alone (the reference-image test draws it
 * from closed forms): one row per signal, one column per case (small
 * multiples, so that no case's stems hide another's), frequency in Hz
 * with the mesh orders 1x..GDR_FIG_MAX_ORDER x marked on top, each row on
 * one amplitude scale. width x height pixels at dpi. */
#define GDR_FIG_MAX_ORDER 10
#define GDR_FIG_SPECTRUM_DB_RANGE 80.0  /* dB shown below the reference */
#define GDR_FIG_SPECTRUM_DECADES 4.0    /* decades shown on the log scale */
gdr_figure *gdr_fig_spectra_figure(const char *title, const gdr_fig_spectrum_in *in, size_t n,
                                   const gd_signal sig[3], gdr_spectrum_scale scale,
                                   int width_px, int height_px, double dpi, gd_error *err);

/* A study's trend from data alone (the reference-image test draws it from
 * closed forms): the amplitudes y[k] of sig[k] (four panels) against x,
 * the varied key's values as the case file writes them, labelled
 * x_quantity / x_unit (markup; NULL quantity: "case number in the
 * study"); x padded so that no end marker is cut. */
gdr_figure *gdr_fig_trend_figure(const char *title, const char *x_quantity,
                                 const char *x_unit, const double *x, size_t n,
                                 const double *const y[4], const gd_signal sig[4],
                                 int width_px, int height_px, double dpi, gd_error *err);

/* The values of key ("pinion.tip_relief_um") in DIR/case.ini's [study
 * NAME] (the case file's lists: README, Case-file reference, studies),
 * one per case of the study, into value[cap]: true when there are `cases`
 * numbers and they are not all equal. */
bool gdr_fig_study_key_values(const char *dir, const char *study, const char *key, size_t cases,
                              double *value, size_t cap);
/* Where res->cases[k] stands in its study, and the study's size (failed
 * cases counted: the case file's order). */
size_t gdr_fig_study_position(const gdr_results *res, size_t k);
size_t gdr_fig_study_size(const gdr_results *res, const char *study);

/* Figure families. `idx` lists n case indices of one study. */
gd_status gdr_fig_stiffness(gdr_fig_ctx *ctx, const size_t *idx, size_t n, gd_error *err);
/* Time histories and spectra of three signals over a study's cases. */
gd_status gdr_fig_histories(gdr_fig_ctx *ctx, const char *study, const size_t *idx, size_t n,
                            const gd_signal sig[3], gdr_section section, gd_error *err);
gd_status gdr_fig_spectra(gdr_fig_ctx *ctx, const char *study, const size_t *idx, size_t n,
                          const gd_signal sig[3], gd_error *err);
gd_status gdr_fig_helix_trend(gdr_fig_ctx *ctx, const size_t *idx, size_t n, gd_error *err);
gd_status gdr_fig_torque_trend(gdr_fig_ctx *ctx, const size_t *idx, size_t n, gd_error *err);
gd_status gdr_fig_generic_trend(gdr_fig_ctx *ctx, const char *study, const size_t *idx,
                                size_t n, gd_error *err);
/* Per case: delta with the backlash band, phase portrait, Campbell diagram. */
gd_status gdr_fig_delta(gdr_fig_ctx *ctx, const gdr_case_results *c, gd_error *err);
gd_status gdr_fig_phase(gdr_fig_ctx *ctx, const gdr_case_results *c, gd_error *err);
/* also: "" or the ids of later cases with the same diagram ("a, b"), which
 * the caption names; they get no diagram of their own. */
gd_status gdr_fig_campbell(gdr_fig_ctx *ctx, const gdr_case_results *c, const char *also,
                           gd_error *err);
/* The mode shapes of modes.json as bar charts (one panel per elastic
 * mode; also as for the Campbell diagram). */
gd_status gdr_fig_modes(gdr_fig_ctx *ctx, const gdr_case_results *c, const char *also,
                        gd_error *err);
/* The potential-energy figures (gdr_fig_te.c): a study's TE design curve
 * (the loaded static TE p2p against the tooth modification key it
 * varies; nothing when it varies none), and per potential_energy case its
 * transmission_error.csv and mesh_stiffness.csv (nothing for another
 * model: the files are absent). */
gd_status gdr_fig_te_design(gdr_fig_ctx *ctx, const char *study, const size_t *idx, size_t n,
                            gd_error *err);
gd_status gdr_fig_te_case(gdr_fig_ctx *ctx, const gdr_case_results *c, gd_error *err);
gd_status gdr_fig_mesh_stiffness_case(gdr_fig_ctx *ctx, const gdr_case_results *c,
                                      gd_error *err);
/* The sensitivity study (sensitivity.json) as a tornado chart; nothing
 * when the folder has none. */
gd_status gdr_fig_sensitivity_tornado(gdr_fig_ctx *ctx, gd_error *err);

#endif
