/* gd_pipeline.h — one case from resolved model to files on disk: solve
 * (streamed), steady-state summary, frequency-domain analysis, and the five files of
 * DIR/<id>/ (params.json, response.csv, summary.json by the contract;
 * spectrum.csv and modes.json). The CLI's run and report, and the
 * benchmark, all go through here, so they write the same thing.
 */
#ifndef GD_PIPELINE_H
#define GD_PIPELINE_H

#include <stddef.h>

#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "geardyn/spectrum.h"
#include "geardyn/status.h"
#include "geardyn/study.h"
#include "geardyn/summary.h"

/* What solving and writing one case cost (wall seconds; solve_s includes
 * formatting the rows of response.csv, which are written as they are
 * solved), and the memory it held. */
typedef struct {
    double solve_s, analysis_s, write_s;
    size_t rows;
    unsigned long steps;
    size_t kept_rows;      /* rows held for the analysis (not the whole response) */
    size_t held_bytes;     /* those rows, the CSV buffer, the spectrum workspace and spectra */
    /* The case's summary (summary.json's figures), when it was written
     * (has_summary): what the study's sensitivity takes as its base
     * case's figures instead of solving the case again. */
    bool has_summary;
    gd_summary summary;
    /* Not empty when the commit replaced an old folder that something not
     * geardyn's entered meanwhile: where that old folder was kept. */
    char kept_path[4096];
} gd_pipeline_timing;

/* Writes more files of the case into `dir` (the temporary case folder)
 * before it is committed; a status other than GD_OK fails the case. */
typedef gd_status (*gd_pipeline_extra_fn)(const char *dir, const gd_model *m, void *ctx,
                                          gd_error *err);

/* Solves m and writes out_dir/<id>/ whole (gd_casedir.h): the folder is
 * the new case, or on failure untouched. *ws is a spectrum workspace reused
 * across cases: grown as needed, NULL at first, freed by the caller with
 * gd_spectrum_free. err names what failed (divergence: the time and the
 * state; an entry of the old folder that geardyn did not write). Memory:
 * the rows of the analysis window, not the response (timing->held_bytes). */
gd_status gd_pipeline_run_case(const gd_model *m, const char *out_dir, gd_window window,
                               gd_spectrum **ws, gd_pipeline_timing *timing, gd_error *err);

/* The same, with extra(dir, m, extra_ctx, err) writing more files into the
 * case folder before it is committed (extra may be NULL). */
gd_status gd_pipeline_run_case_ex(const gd_model *m, const char *out_dir, gd_window window,
                                  gd_spectrum **ws, gd_pipeline_extra_fn extra,
                                  void *extra_ctx, gd_pipeline_timing *timing, gd_error *err);

/* The same, telling obs (may be NULL) what case `index` writes
 * (gd_study_observer, geardyn/study.h: begin once response.csv is open,
 * each row, spectrum.csv's columns, end with whether the folder was
 * committed). The files are the same bytes. */
gd_status gd_pipeline_run_case_observed(const gd_model *m, const char *out_dir,
                                        gd_window window, gd_spectrum **ws,
                                        gd_pipeline_extra_fn extra, void *extra_ctx,
                                        const gd_study_observer *obs, size_t index,
                                        gd_pipeline_timing *timing, gd_error *err);

/* ---- The same in three steps, for a caller that solves the case itself
 * (several at once in the lanes of gd_solve_batch): begin, then every row
 * to gd_pipeline_case_row(row, pc, err), then finish. The files are the
 * bytes gd_pipeline_run_case_ex writes, since it is these three. ---- */
typedef struct gd_pipeline_case gd_pipeline_case;

/* Begins the case folder, writes params.json and opens response.csv; on
 * success *out is the case in flight (owned until finish), on failure NULL
 * with the folder removed (timing filled as run_case_ex fills it). */
gd_status gd_pipeline_case_begin(const gd_model *m, const char *out_dir, gd_window window,
                                 gd_pipeline_extra_fn extra, void *extra_ctx,
                                 gd_pipeline_timing *timing, gd_pipeline_case **out,
                                 gd_error *err);
/* The same with an observer (run_case_observed). */
gd_status gd_pipeline_case_begin_observed(const gd_model *m, const char *out_dir,
                                          gd_window window, gd_pipeline_extra_fn extra,
                                          void *extra_ctx, const gd_study_observer *obs,
                                          size_t index, gd_pipeline_timing *timing,
                                          gd_pipeline_case **out, gd_error *err);

/* The case's row sink (gd_row_sink_fn; ctx is the gd_pipeline_case). */
gd_status gd_pipeline_case_row(const gd_row *row, void *ctx, gd_error *err);

/* Ends response.csv after the case's last row: its last block written
 * and the file complete in the case folder (or removed when `solved` is
 * not GD_OK), its write buffer given back, so that a case waiting for its
 * finish holds only its analysis rows. Returns the status to finish the
 * case with (a write error named in err). Finish does this itself when it
 * was not done; once done, it is not done again. */
gd_status gd_pipeline_case_end_rows(gd_pipeline_case *pc, gd_status solved, gd_error *err);
/* What the case holds after gd_pipeline_case_end_rows until its finish:
 * its analysis rows (held_bytes less the write buffer). */
size_t gd_pipeline_case_rows_bytes(const gd_pipeline_case *pc);

/* Ends the case after its solve: `solved` is the solve's status (err
 * holding its message when it failed) and *stats its statistics. Writes
 * the remaining files and commits the folder, or removes it; frees pc.
 * Returns the case's status, as run_case_ex. */
gd_status gd_pipeline_case_finish(gd_pipeline_case *pc, gd_status solved,
                                  const gd_solve_stats *stats, gd_spectrum **ws, gd_error *err);

/* The samples of m's spectra (the analysis window gd_pipeline_case_finish
 * transforms), for a spectrum workspace made ahead (gd_spectrum_prepare);
 * 0 when the case cannot be laid out (its begin would fail). */
size_t gd_pipeline_window_rows(const gd_model *m);

/* Up to GD_PIPELINE_GROUP_MAX cases solved and written on this thread,
 * the batched RK4 (gd_solve_batch, `lanes` lanes: 0 the default, 1 none)
 * taking those it supports together, each into its own sink; the others
 * (and a case that would be alone on the lanes) by run_case_ex. Case i's
 * status, timing and error in st[i], *timing[i], *err[i]; every file the
 * bytes run_case_ex writes for it. */
#define GD_PIPELINE_GROUP_MAX 16

/* Cases per group for n cases on `jobs` threads with `lanes` lanes (1: the
 * scalar path, a case at a time): each thread's even share in one group
 * when it fits GD_PIPELINE_GROUP_MAX, since a group of more cases than
 * lanes refills a lane as its case finishes and costs about its cases
 * over the lanes. Groups of at most `lanes` cases would not split evenly:
 * 20 cases in groups of 4 are 5 groups, 3 on one thread against 2 on the
 * other (a wall-time speed-up of 1.67 at best on 2 threads, where even
 * shares give 2). The cap bounds the cases in flight on a thread (each
 * holds its open response.csv and its sink's rows). */
size_t gd_pipeline_group_size(size_t n, int jobs, int lanes);
void gd_pipeline_run_group(const gd_model *const *models, size_t count, int lanes,
                           const char *out_dir, gd_window window, gd_spectrum **ws,
                           gd_pipeline_extra_fn extra, void *extra_ctx,
                           gd_pipeline_timing *const *timing, gd_status *st,
                           gd_error *const *err);
/* A second sink of a case's solve (gd_pipeline_run_group_tapped): the
 * case is solved as `model`, the case with a row at every step (the case's
 * own solve at its stride: fixed-step RK4, which counts time in steps),
 * every row going to sink(row, ctx) and every stride-th one, renumbered,
 * to the case's files, which are the bytes the untapped solve writes.
 * fed (out) says the solve went wholly through both. It is false when the
 * case was solved without the tap: alone on the lanes, or the tapped solve
 * failed, after which the case is solved again untapped, so that its
 * files, or its error, are those of the untapped solve (a divergence
 * found at a step names the step, the untapped solve names its row). */
typedef struct {
    const gd_model *model;   /* NULL: no tap */
    gd_row_sink_fn sink;
    void *ctx;
    bool fed;
} gd_pipeline_tap;

/* The same, telling obs what case i writes as case index[i] of the study
 * (obs NULL: run_group; index NULL: all 0). */
void gd_pipeline_run_group_observed(const gd_model *const *models, size_t count, int lanes,
                                    const char *out_dir, gd_window window, gd_spectrum **ws,
                                    gd_pipeline_extra_fn extra, void *extra_ctx,
                                    const gd_study_observer *obs, const size_t *index,
                                    gd_pipeline_timing *const *timing, gd_status *st,
                                    gd_error *const *err);
/* The same with tap[i] (tap NULL, or tap[i].model NULL: none) the tap of
 * case i's solve. */
void gd_pipeline_run_group_tapped(const gd_model *const *models, size_t count, int lanes,
                                  const char *out_dir, gd_window window, gd_spectrum **ws,
                                  gd_pipeline_extra_fn extra, void *extra_ctx,
                                  const gd_study_observer *obs, const size_t *index,
                                  gd_pipeline_tap *tap, gd_pipeline_timing *const *timing,
                                  gd_status *st, gd_error *const *err);

#endif
