/* gdr_report.h — the HTML report of a results folder: DIR/index.html and
 * DIR/report.css, the figures (already drawn into DIR/figures by
 * gdr_figures) linked relatively. No network, no external script or font:
 * the folder is the report, and it prints.
 *
 * Sections: the design review (gdr_review.h; also DIR/review.csv and
 * review.json, written by gdr_report_build), a chapter per study and per
 * case outside a study, model, stiffness, spectra, modes, tooth contact,
 * numerics audit, provenance; with the case file's [reproduces] also the
 * paper's chapters (reproduction, assumptions, parameters = Table 2,
 * Table 1 in the stiffness, helix and torque studies, claims check). The
 * navigation lists exactly the sections present. Every text from a case
 * file is HTML-escaped.
 *
 * Numbers in the tables that come from a case's files carry their source,
 * so that a test (or a reader's script) can check them against the files:
 *   <td data-case="helix-10" data-file="summary" data-key="steady.y_p_m.amp"
 *       data-scale="1e6">0.00560</td>
 * data-file is "summary" (summary.json), "modes" (modes.json) or "params"
 * (params.json); data-key a dotted path (numbers index arrays) whose last
 * part may be one of the derived "amp" (p2p / 2) or "absmax"
 * (max(|min|, |max|)) of a statistics object; the cell shows the value
 * times data-scale, to the significant digits printed.
 *
 * Reproducibility: two reports of the same folder are the same bytes
 * except between the markers GDR_REPORT_VOLATILE_BEGIN and _END (the
 * provenance's date and the timings).
 *
 * The template and the style sheet are compiled in (render/report.cmake
 * turns templates/report.html and templates/report.css into C arrays), so an
 * installed geardyn needs no template folder.
 */
#ifndef GDR_REPORT_H
#define GDR_REPORT_H

#include <stdbool.h>

#include "geardyn/status.h"
#include "gdr_figures.h"
#include "gdr_html.h"
#include "gdr_results.h"

#define GDR_REPORT_VOLATILE_BEGIN "<!-- geardyn:volatile-begin -->"
#define GDR_REPORT_VOLATILE_END "<!-- geardyn:volatile-end -->"

typedef struct {
    /* Time this run spent drawing the figures (shown in the volatile
     * block; < 0: not shown). */
    double draw_s;
    /* A folder under DIR (relative; `geardyn report` uses "animation")
     * holding gdr_animate_case's frames.json and frames, or NULL: the
     * "Tooth contact" section says there is no animation. */
    const char *animation_rel_dir;
    /* Time the animation took (< 0: not shown). */
    double animation_s;
} gdr_report_options;

void gdr_report_options_default(gdr_report_options *opt);

/* The whole index.html into out (appended). */
gd_status gdr_report_render(const gdr_results *res, const gdr_figure_list *figs,
                            const gdr_report_options *opt, gdr_buf *out, gd_error *err);

/* The style sheet compiled into the program, and its length. */
const char *gdr_report_css(size_t *len);

/* Writes res->dir/index.html and res->dir/report.css (atomically). opt may
 * be NULL (defaults). */
gd_status gdr_report_write(const gdr_results *res, const gdr_figure_list *figs,
                           const gdr_report_options *opt, gd_error *err);

/* The stages of gdr_report_build, for a progress line. */
typedef enum {
    GDR_BUILD_READING, GDR_BUILD_DRAWING, GDR_BUILD_WAITING, GDR_BUILD_WRITING
} gdr_build_stage;

typedef struct {
    /* A folder under DIR (relative) that may hold an animation. */
    const char *animation_rel_dir;
    /* Called once the figures are drawn and before the page is written,
     * or NULL. Work running beside the report finishes there (the CLI
     * waits for its animation process); it returns whether the animation
     * folder holds a fresh animation and sets *animation_s to the time it
     * took (< 0: not shown). Without it the animation is shown when
     * DIR/<animation_rel_dir>/frames.json exists (no time shown). */
    bool (*before_page)(void *user, double *animation_s);
    /* Told each stage as it starts, or NULL. */
    void (*stage)(gdr_build_stage stage, const char *dir, void *user);
    void *user;
    /* The figures' choices (the spectra's scale; zeroed: the defaults). */
    gdr_figure_options figures;
    /* What the study that wrote dir in this process handed its observer
     * (gdr_results.h), or NULL: each written case's response.csv and
     * spectrum.csv are taken from it instead of parsed (the same bytes
     * out); everything else is read from dir. Consumed by the build. */
    gdr_results_memory *memory;
} gdr_build_options;

/* What gdr_report_build did (wall seconds; the *_cpu_s: CPU seconds of
 * the whole process, every thread, over the same stages). */
typedef struct {
    double load_s, draw_s, wait_s, report_s;
    double load_cpu_s, draw_cpu_s, report_cpu_s;
    size_t failed_cases;   /* cases the folder records as failed (0 if not read) */
    size_t review_failed;  /* cases whose design-review verdict is fail */
} gdr_build_outcome;

/* Reads the results folder dir (gdr_results_load_memory with opt->memory,
 * else gdr_results_load), writes dir/review.csv
 * and dir/review.json (gdr_review_write), draws every figure
 * into dir/figures (gdr_figures_draw_all) and writes dir/index.html and
 * dir/report.css (gdr_report_write): from the folder's files alone (but
 * the cases' rows and spectra, from opt->memory when it is given). opt
 * NULL: no animation. *out (may be NULL) is filled on every return. On
 * failure err says what was not written. The caller owns opt, out, err. */
gd_status gdr_report_build(const char *dir, const gdr_build_options *opt,
                           gdr_build_outcome *out, gd_error *err);

#endif
