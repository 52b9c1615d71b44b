/* gd_parallel.h — a parallel loop over items 0..n-1 with results handed
 * over in item order: what `geardyn run --jobs N` and the study
 * (gd_study_options.jobs) use to solve cases on several cores while
 * printing, reporting and writing exactly as one core would.
 *
 * Items are taken from a shared counter in index order by `jobs` worker
 * threads; each runs work(i, worker) outside any lock; done(i) is called,
 * under the loop's mutex, for 0, 1, 2, ... in that order, each as soon as
 * it and every earlier item have finished (by whichever worker finished
 * the last of them). start(i), when given, is called under the same mutex
 * as item i is taken, so starts come in index order too. The callbacks are
 * therefore serialised: they may print, count, sum, call a user's
 * callback; they should be short (the other workers wait for the mutex).
 *
 * jobs <= 1 (or n <= 1): no thread is made; the items run on the calling
 * thread, start(i), work(i, 0), done(i) one after the other.
 *
 * Not here: cancellation (every item runs), nesting, a pool that outlives
 * the call. Workers are numbered 0..jobs-1 so that the caller can give
 * each its own scratch (a spectrum workspace, say).
 */
#ifndef GD_PARALLEL_H
#define GD_PARALLEL_H

#include <stddef.h>

#include "geardyn/status.h"

/* The most threads a loop makes (the CLI's --jobs limit). */
#define GD_PARALLEL_MAX_JOBS 256

typedef struct {
    void (*start)(size_t i, void *ctx);            /* may be NULL */
    void (*work)(size_t i, int worker, void *ctx); /* required */
    void (*done)(size_t i, void *ctx);             /* may be NULL */
    void *ctx;
} gd_parallel_loop;

/* Runs the loop with min(jobs, n, GD_PARALLEL_MAX_JOBS) workers. Returns
 * GD_OK when every item ran; GD_ERR_NOMEM when the bookkeeping could not
 * be allocated, before any item ran. A thread that cannot be created is no
 * error: the loop goes on with the workers it has (at least the caller's
 * own thread, which is always worker 0). */
gd_status gd_parallel_run(size_t n, int jobs, const gd_parallel_loop *loop, gd_error *err);

/* The number of online cores (sysconf), at least 1, at most
 * GD_PARALLEL_MAX_JOBS. */
int gd_parallel_cores(void);

#endif
