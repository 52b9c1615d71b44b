/* gd_sweep_impl.h — NOT a public header: the sweep directions as work that
 * threads share, between gd_sweep.c (a direction point by point, alone on
 * the scalar RK4 or several in the lanes of the batched RK4) and
 * gd_sweep_output.c (the threads and the files). The interface is
 * geardyn/sweep.h.
 */
#ifndef GD_SWEEP_IMPL_H
#define GD_SWEEP_IMPL_H

#include <pthread.h>
#include <stddef.h>

#include "geardyn/sweep.h"

/* The widest lane width of the batched RK4 (geardyn/solve.h). */
#define GD_SWEEP_MAX_LANES 8

/* One direction to solve (in) and how it went (out), as the arguments and
 * the result of gd_sweep_solve_branch. */
typedef struct {
    const gd_sweep_spec *s;
    gd_sweep_direction dir;
    gd_sweep_point *points;
    double *poincare;                       /* may be NULL */
    const char *save_dir;                   /* may be NULL */
    void (*progress)(size_t k, void *user); /* may be NULL */
    void *user;
    gd_status status;                       /* out */
    gd_error err;                           /* out */
} gd_sweep_branch_job;

/* The directions of a run, taken in index order by the threads. */
typedef struct {
    gd_sweep_branch_job *jobs;
    size_t count, next;                     /* next: the first not yet taken */
    pthread_mutex_t lock;                   /* guards next */
} gd_sweep_pool;

/* Solves directions of *pool on the calling thread until none is left:
 * up to `hold` of them at once in the `lanes` (1, 2, 4 or 8; hold <=
 * lanes) of the batched RK4 (gd_solve_batch_fed), a point of each
 * stepping beside the others' and the next point of a direction handed
 * over as soon as its last one is done; a direction that ends makes room
 * for the next of the pool. hold <= 1 (GD_BATCH_LANES=1, or one direction
 * for this thread), a direction left alone (the others done and none to
 * take) and a point the lanes do not take (gd_rk4_batch_supports) go on
 * the scalar gd_solve_stream: one busy lane is slower than the scalar
 * loop (README, Speed). Every point and file is the same bits either way.
 * Each job's status and err are set. */
void gd_sweep_solve_pool(gd_sweep_pool *pool, int hold, int lanes);

#endif
