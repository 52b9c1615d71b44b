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
#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "geardyn/spectrum.h"
#include "geardyn/status.h"

/* An observer of what the study writes (optional): for each case it
 * solves, the rows of response.csv and the arrays of spectrum.csv as the
 * doubles the files hold (every number there is printed %.17g, which reads
 * back to the same bits, -0 included), so that a caller in the same
 * process (the report of `geardyn report CASEFILE`) need not parse the
 * files back. Nothing of a whole response is kept by the study for it: the
 * rows come one by one, as they are written.
 *
 * Calls, per case:
 *   ctx = begin(user, index, m, rows)   once the case's response.csv is
 *                                       open: m the case as resolved (it
 *                                       lives until end), rows the rows it
 *                                       will hold. NULL: nothing more of
 *                                       this case is told.
 *   row(ctx, row)                       each row, in row order, after it is
 *                                       in the file's buffer (--stride
 *                                       already applied: row->index counts
 *                                       the file's rows); the te_m column is
 *                                       row->te_m, written only with an
 *                                       excitation
 *   spectrum(ctx, bins, f, order, amp)  once spectrum.csv is written: its
 *                                       columns, amp[s] the signal s's
 *   end(ctx, written)                   always, last: written is whether the
 *                                       case folder was committed (false:
 *                                       the case failed, what was told is
 *                                       not on disk)
 * and twin(user, index, m, of) for a case (m as resolved) written as a
 * byte copy of case of's response.csv and spectrum.csv (an identical
 * operating point, solved once: gd_study_run), after its copy, only when
 * case of was written.
 *
 * A case with solver.write_response = false gets no call. The cases are
 * solved on several threads with jobs > 1: begin, row, spectrum and end of
 * different cases may come at once from different threads (those of one
 * case from one thread, in that order); twin comes from the caller's
 * thread after every case's end. The callbacks must not fail the study:
 * an observer that cannot keep up (out of memory) notes it and reads the
 * files instead. */
typedef struct {
    void *user;
    void *(*begin)(void *user, size_t index, const gd_model *m, size_t rows);
    void (*row)(void *ctx, const gd_row *row);
    void (*spectrum)(void *ctx, size_t bins, const double *frequency_Hz, const double *order,
                     const double *const *amplitude);
    void (*end)(void *ctx, bool written);
    void (*twin)(void *user, size_t index, const gd_model *m, size_t of);
} gd_study_observer;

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
    const gd_study_observer *observer;  /* NULL: none (gd_study_observer);
                                         * the files are the same bytes */
} gd_study_options;

/* Fills opt with the defaults (no stride override, rectangular window,
 * no observer, jobs 1: a library user opts in to threads; batch_lanes 0,
 * or the value of the environment variable GD_BATCH_LANES when it is set
 * and not empty:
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
