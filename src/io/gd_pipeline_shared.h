/* gd_pipeline_shared.h — the cases of a run on `jobs` threads, the lanes
 * of every thread fed from one list of cases, and the rule by which a
 * thread whose own share is done takes a case from another's, or one
 * with less left to solve finishes another's cases.
 *
 * Why a shared list rather than a fixed share a thread (gd_pipeline_group
 * of gd_pipeline.h): the two vCPUs of a virtual machine do not run at the
 * same speed at the same time (another guest on one of them), and with
 * fixed shares the run waits for the slower. Each thread starts on its own
 * share of the cases (gd_pipeline_share_bounds), so that on equal cores
 * the shares end together as before; one that runs out takes the last
 * untaken case of a thread that is behind.
 *
 * Not here: the audit's tap and the observer of a study (gd_study.c keeps
 * its groups), what a case writes (gd_pipeline.c).
 */
#ifndef GD_PIPELINE_SHARED_H
#define GD_PIPELINE_SHARED_H

#include <stdbool.h>
#include <stddef.h>

#include "gd_pipeline.h"

/* The most lanes a thread holds (gd_solve_batch's widest). */
#define GD_PIPELINE_SHARED_LANES 8

/* What the stealing rule reads of one thread's share, under the list's
 * lock: its untaken cases are next .. end-1 (it takes from next, a thief
 * from end), which lanes hold a case and when they took it, and of its
 * last finished case how long it was solved (take to last row) and
 * finished (analysis, files, commit: on the same thread, one case after
 * another, before the lanes take new cases). */
typedef struct {
    size_t next, end;
    double began_s[GD_PIPELINE_SHARED_LANES];
    bool busy[GD_PIPELINE_SHARED_LANES];
    double solve_s, finish_s;   /* 0 until a case of this thread is done */
} gd_pipeline_share;

/* A thief steals only from a thread that will take its next case at
 * least this fraction of its round (a solve and the finishes of its cases
 * in flight) after now: on equal cores the shares reach their last cases
 * within a small fraction of a round of each other, and a case moved then
 * makes the ends uneven, not even. */
#define GD_PIPELINE_STEAL_AHEAD 0.3

/* The share `thief` may take a case from at time now_s (its own share is
 * empty): of the threads with untaken cases and cases in flight, the one
 * that will take its next case furthest ahead, when that is at least
 * GD_PIPELINE_STEAL_AHEAD of its round away. That time is its earliest
 * lane's take, plus a solve, plus a finish for each case in flight (its
 * last case's times, or the thief's while it has none). When the thief
 * holds no lane, also a thread with untaken cases that never took one
 * (not yet running). -1: none. A pure function of the shares, so that
 * tests can ask it. */
int gd_pipeline_steal_from(const gd_pipeline_share *shares, int count, int thief, double now_s);

/* Where share w (0 .. jobs-1) of n cases on `jobs` threads of `lanes`
 * lanes each begins and ends: cases *lo .. *hi-1, in case order. When
 * every thread holds at most one round of its lanes (n <= jobs x lanes),
 * even shares. Beyond that, whole rounds: the ceil(n / lanes) rounds of
 * the run dealt out as evenly as they go, the threads with one more
 * first, and the last thread's share short by what the last round lacks.
 * Why: a round costs about what a full one does however few of its lanes
 * are busy (the lanes step together), so 20 cases in even shares of 10
 * make three rounds a thread, six in all, where whole rounds make five,
 * 12 + 8; the thread with fewer rounds then takes finishes off the other
 * (gd_pipeline_defer_finish), which evens the ends. */
void gd_pipeline_share_bounds(size_t n, int jobs, int lanes, int w, size_t *lo, size_t *hi);

/* Whether thread `own`, at the end of one of its cases' solve, hands the
 * case's finish (analysis, files, commit) to the list instead of doing it
 * before its lanes take new cases: when it still has untaken cases of its
 * own, and another thread has fewer rounds of `lanes` left to solve (its
 * cases untaken and in flight, a round begun counted whole), so that it
 * will run out of solving first and take the finishes handed over (a
 * thread whose batch is over does them, in the order they came). A pure
 * function of the shares, as gd_pipeline_steal_from. */
bool gd_pipeline_defer_finish(const gd_pipeline_share *shares, int count, int own, int lanes);

/* The most bytes the finishes handed over may hold while they wait (their
 * cases' analysis rows, gd_pipeline_case_rows_bytes of gd_pipeline.h): a
 * case of the paper's pair for 1 s holds 0.9 MB, so that a round of two
 * threads' lanes fits many times over, and cases with analysis windows of
 * hundreds of MB are finished by the thread that solved them, as before. */
#define GD_PIPELINE_DEFER_BYTES ((size_t)64 << 20)

/* Cases in order, done(i, ctx) called for 0, 1, ... in that order (under
 * the list's lock, by whichever thread finished the last of them) once
 * case i's st[i], *timing[i], *err[i] are final. */
typedef void (*gd_pipeline_done_fn)(size_t i, void *ctx);

/* Solves and writes models[0..n-1] on `jobs` threads (the calling thread
 * one of them), `lanes` lanes each (2, 4 or 8), ws[w] the spectrum
 * workspace of worker w (jobs of them; NULL at first, freed by the
 * caller). Each case's files are the bytes gd_pipeline_run_case_ex writes
 * for it; a case the lanes do not take (gd_rk4_batch_supports) is run by
 * it on the thread that takes it. Returns GD_OK once every case ran (see
 * st), GD_ERR_NOMEM when the list could not be made (no case ran). */
gd_status gd_pipeline_run_shared(const gd_model *const *models, size_t n, int jobs, int lanes,
                                 const char *out_dir, gd_window window, gd_spectrum **ws,
                                 gd_pipeline_timing *const *timing, gd_status *st,
                                 gd_error *const *err, gd_pipeline_done_fn done, void *ctx,
                                 gd_error *e);

#endif
