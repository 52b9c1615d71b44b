/* gdr_figures.h — every figure of the report, drawn from a results folder
 * (gdr_results) into DIR/figures/ as PNG, SVG, PDF and the CSV of the
 * plotted data. The report (gdr_report) places them by section.
 */
#ifndef GDR_FIGURES_H
#define GDR_FIGURES_H

#include <stddef.h>

#include "geardyn/status.h"
#include "gdr_results.h"

#define GDR_FIGURE_NAME_MAX 96 /* a case id (GD_CASE_ID_MAX) and a suffix */
#define GDR_FIGURE_TEXT_MAX 1024

typedef enum {
    GDR_SECTION_STIFFNESS,
    GDR_SECTION_HELIX,
    GDR_SECTION_TORQUE,
    GDR_SECTION_SPECTRA,
    GDR_SECTION_MODES,
    GDR_SECTION_CASES,      /* per-case figures: delta with the backlash band, phase portrait */
    GDR_SECTION_SWEEPS,     /* per-sweep figures (gdr_fig_sweep.h): case_id is the sweep's name */
    GDR_SECTION_SENSITIVITY, /* the tornado chart of sensitivity.json */
    GDR_SECTION_MONTECARLO, /* per tolerance study (gdr_fig_montecarlo.h): case_id is its name */
    GDR_SECTION_COUNT
} gdr_section;

typedef struct {
    char name[GDR_FIGURE_NAME_MAX];      /* file stem: figures/<name>.png|.svg|.pdf|.csv */
    char title[GDR_FIGURE_TEXT_MAX];     /* plain text */
    char caption[GDR_FIGURE_TEXT_MAX];   /* plain text: what it shows, what to read off it */
    char case_id[64];                    /* "" for figures over several cases */
    gdr_section section;
    int width_px, height_px;
    /* CPU seconds of the thread that wrote the PNG, SVG, PDF and CSV (the
     * benchmark's per-figure split; 0 for a file not written). */
    double cpu_s[4];
} gdr_figure_info;

typedef struct {
    size_t count;
    gdr_figure_info *items;              /* owned */
    double draw_seconds, write_seconds;  /* time split for the benchmark */
} gdr_figure_list;

/* How the spectra draw their amplitudes: linear (the default, what
 * spectrum.csv holds), in dB re the largest peak of each signal over the
 * study's cases (80 dB shown), or on a log axis (4 decades shown). */
typedef enum {
    GDR_SPECTRUM_LINEAR = 0,
    GDR_SPECTRUM_DB,
    GDR_SPECTRUM_LOG
} gdr_spectrum_scale;

/* Choices of the figures; zeroed: the defaults. */
typedef struct {
    gdr_spectrum_scale spectrum_scale;
    /* The Campbell diagrams' band around the operating speed, in percent
     * of it (the report passes [review] resonance_margin_min_percent);
     * 0: 10 %. */
    double resonance_margin_percent;
    /* Threads writing the figures' files (PNG, SVG, PDF, CSV; the data
     * are chosen on the calling thread, in order). 0: the online cores,
     * at most GDR_FIGURE_THREADS_MAX; 1: the calling thread alone. The
     * files are the same bytes for every count. */
    int threads;
} gdr_figure_options;

#define GDR_FIGURE_THREADS_MAX 8

/* The tornado chart of res's sensitivity.json (figdir/sensitivity_tornado.*,
 * appended to out, which gdr_figures_draw_all fills; it draws this one too).
 * Nothing when res has no sensitivity.json. */
gd_status gdr_fig_tornado(const gdr_results *res, const char *figdir, gdr_figure_list *out,
                          gd_error *err);

/* "linear", "db", "log" -> *out; GD_ERR_INPUT naming the text otherwise. */
gd_status gdr_spectrum_scale_parse(const char *text, gdr_spectrum_scale *out, gd_error *err);

/* Draws all figures of res into figdir (created if needed). Studies are
 * recognised by the cases' spec.study ("helix", "torque"; a case file with
 * other studies gets the per-case figures and a generic trend figure per
 * study). Identical Campbell diagrams and mode shapes (the same modes,
 * speeds and operating speed) are drawn once, for the first such case,
 * whose caption names the others. Failed cases (gdr_case_results.failed)
 * are left out everywhere:
 * a study figure draws the study's solved cases, a study with none gets no
 * study figures, a trend's fitted line needs two points. On success *out
 * owns memory: gdr_figure_list_fini. */
gd_status gdr_figures_draw_all(const gdr_results *res, const char *figdir,
                               gdr_figure_list *out, gd_error *err);
/* The same with options (NULL: the defaults). */
gd_status gdr_figures_draw_all_opts(const gdr_results *res, const char *figdir,
                                    const gdr_figure_options *opt, gdr_figure_list *out,
                                    gd_error *err);
void gdr_figure_list_fini(gdr_figure_list *list);

#endif
