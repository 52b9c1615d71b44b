/* geardyn/study.h — a whole study from one case file to a results folder:
 * every case loaded and resolved (all before anything is written), solved,
 * analysed and written (gd_pipeline), audited, the [sensitivity] variations
 * of each study's middle case run, and the study's own files written:
 *
 *   DIR/case.ini            a byte copy of the case file
 *   DIR/cases.json          the case list (ids, titles, studies, in file order)
 *   DIR/<id>/derived.json   what the report shows beside the solved response
 *                           (README.md, "Output files", lists its keys)
 *   DIR/audit.json, DIR/sensitivity.json, DIR/provenance.json
 *
 * so that the report (render/report) reads the folder alone, without the
 * case file, its table file or the solver. Not here: figures, the HTML
 * report, the animation (render/), and printing: the library reports what
 * it does through the progress callback only.
 */
#ifndef GEARDYN_STUDY_H
#define GEARDYN_STUDY_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/export.h"
#include "geardyn/spectrum.h"
#include "geardyn/status.h"

/* What the caller may change. */
typedef struct {
    int stride;         /* output_stride of every case; 0 = from the case file */
    gd_window window;   /* the spectra's window (default rectangular) */
    int jobs;           /* threads solving at once (cases, audits, sensitivity
                         * cases); <= 1: all on the calling thread. Every file
                         * is the same bytes whatever it is (timings apart) */
    int batch_lanes;    /* cases each thread solves at once in the lanes of the
                         * batched RK4 (gd_solve_batch): 2, 4 or 8; 0 the
                         * default (GD_BATCH_LANES_DEFAULT, 4); 1 every case
                         * alone on the scalar path. The same bytes whatever
                         * it is (timings apart) */
} gd_study_options;

/* Fills opt with the defaults (no stride override, rectangular window,
 * jobs 1: a library user opts in to threads; batch_lanes 0, or the value
 * of the environment variable GD_BATCH_LANES when it is set and not empty:
 * GD_BATCH_LANES=1 forces the scalar path without a new option). */
GD_API void gd_study_options_default(gd_study_options *opt);

/* What a progress callback is told. */
typedef enum {
    GD_STUDY_CASE_FAILED,        /* case_id failed to solve or write: message says why */
    GD_STUDY_AUDIT,              /* auditing case index of count */
    GD_STUDY_AUDIT_FAILED,       /* case_id's audit failed: message */
    GD_STUDY_SENSITIVITY,        /* the variations (count) of case_id */
    GD_STUDY_SENSITIVITY_FAILED, /* case_id's sensitivity failed: message */
    GD_STUDY_FILE_FAILED         /* a study-level file was not written: message */
} gd_study_event_kind;

/* One event. The strings belong to the library and live for the call only. */
typedef struct {
    gd_study_event_kind kind;
    size_t index;           /* the case's position in the file (0-based) */
    size_t count;           /* cases (AUDIT) or variations (SENSITIVITY) */
    const char *case_id;    /* NULL for a study-level file */
    const char *message;    /* the failures' message, else NULL */
} gd_study_event;

/* The callback is never called by two threads at once, and each kind of
 * event comes in case order. With jobs > 1 it may be called from any of
 * the study's threads (not only the caller's), and the start events
 * (AUDIT, SENSITIVITY) of later cases may come before the failures of
 * earlier ones (a failure is told when the case and all before it are
 * done; a start when a thread takes the case). */
typedef void (*gd_study_progress_fn)(const gd_study_event *ev, void *user);

/* How the study went, and what it cost (wall seconds). */
typedef struct {
    size_t cases;           /* cases in the file */
    size_t failed;          /* cases not written (they are named in provenance.json) */
    bool side_ok;           /* the audit, the sensitivity and provenance.json all written */
    double solve_s, analysis_s, write_s;   /* summed over the cases */
    double audit_s, sensitivity_s;
} gd_study_outcome;

/* Runs the study of casefile into results_dir (created if needed).
 * Bad input (the case file, a case that does not resolve): GD_ERR_INPUT,
 * err names file, line or case, and nothing is written. A case that fails
 * does not stop the study: it is reported through progress (CASE_FAILED),
 * counted in out->failed and named in provenance.json; so are a failed
 * audit, sensitivity or study file (out->side_ok false). The return is
 * another error only when the folder itself cannot be made or case.ini
 * cannot be copied (then no case is solved). opt NULL: the defaults;
 * progress may be NULL. *out is filled on every return (zeroed first).
 * The caller owns opt, out and err; the library keeps nothing after the
 * call. */
GD_API gd_status gd_study_run(const char *casefile, const gd_study_options *opt,
                              const char *results_dir, gd_study_progress_fn progress,
                              void *user, gd_study_outcome *out, gd_error *err);

#endif
