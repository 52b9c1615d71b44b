/* gd_bench_sweep.c — figures for the lead, not a test: sweep points per
 * second of examples/speed_sweep.ini's sweep (the paper's pair at 18 deg
 * and 100 N m, 200..12000 rpm), one direction on one core through
 * gd_sweep_solve_branch (resolve, settle, record, reduce; no files), and
 * the whole gd_sweep_run_all of both directions with jobs 1 and 2 (the
 * files written to a temporary folder). Best of `runs`. Also both
 * directions on one thread without files, scalar (one after the other on
 * gd_solve_stream) against batched (the two in two lanes of the batched
 * RK4, gd_sweep_solve_pool), and the same for four directions (the sweep
 * and a copy 1 % higher, in four lanes), in thread CPU time so that other
 * work on the machine counts less, scalar and batched interleaved run by
 * run.
 *
 *     gd_bench_sweep [points] [runs]     (default 30 points, 2 runs)
 */
#define _GNU_SOURCE /* mkdtemp */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gd_clock.h"
#include "gd_sweep_impl.h"
#include "geardyn/casefile.h"
#include "geardyn/sweep.h"

static double thread_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Both directions of s (and, with four, of s2 too) on this thread,
 * holding `hold` at once (1: the scalar path); thread CPU seconds, or a
 * negative value on failure. */
static double directions(const gd_sweep_spec *s, const gd_sweep_spec *s2, int count,
                         gd_sweep_point *const *pts, int hold)
{
    gd_sweep_branch_job jobs[4] = {
        {s, GD_SWEEP_UP, pts[0], NULL, NULL, NULL, NULL, GD_OK, {0}},
        {s, GD_SWEEP_DOWN, pts[1], NULL, NULL, NULL, NULL, GD_OK, {0}},
        {s2, GD_SWEEP_UP, pts[2], NULL, NULL, NULL, NULL, GD_OK, {0}},
        {s2, GD_SWEEP_DOWN, pts[3], NULL, NULL, NULL, NULL, GD_OK, {0}},
    };
    gd_sweep_pool pool = {jobs, (size_t)count, 0, PTHREAD_MUTEX_INITIALIZER};
    const double t0 = thread_cpu_s();
    gd_sweep_solve_pool(&pool, hold, hold);
    const double dt = thread_cpu_s() - t0;
    pthread_mutex_destroy(&pool.lock);
    for (int d = 0; d < count; d++)
        if (jobs[d].status != GD_OK) {
            fprintf(stderr, "gd_bench_sweep: %s\n", jobs[d].err.message);
            return -1.0;
        }
    return dt;
}

int main(int argc, char **argv)
{
    const int points = argc > 1 ? atoi(argv[1]) : 30;
    const int runs = argc > 2 ? atoi(argv[2]) : 2;
    if (points < 2 || runs < 1) {
        fprintf(stderr, "usage: gd_bench_sweep [points >= 2] [runs >= 1]\n");
        return 2;
    }
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(GD_SOURCE_DIR "/examples/speed_sweep.ini", &list, &err) != GD_OK ||
        list.n_sweeps == 0) {
        fprintf(stderr, "gd_bench_sweep: %s\n", err.message);
        return 1;
    }
    gd_sweep_spec *s = &list.sweeps[0];
    s->points = points;
    s->n_save = 0;
    gd_sweep_point *pts = calloc((size_t)points, sizeof *pts);
    if (pts == NULL)
        return 1;
    double best = 0.0;
    long settle = 0;
    for (int r = 0; r < runs; r++) {
        const double t0 = gd_clock_seconds();
        if (gd_sweep_solve_branch(s, GD_SWEEP_UP, pts, NULL, NULL, NULL, NULL, &err) != GD_OK) {
            fprintf(stderr, "gd_bench_sweep: %s\n", err.message);
            return 1;
        }
        const double dt = gd_clock_seconds() - t0;
        if (best == 0.0 || dt < best)
            best = dt;
    }
    for (int k = 0; k < points; k++)
        settle += pts[k].settle_periods + s->record_periods;
    printf("sweep %s, %d points up %g..%g rpm, %d recorded periods each (%ld mesh periods in "
           "all, settling included):\n",
           s->name, points, s->from, s->to, s->record_periods, settle);
    printf("  one direction, one core: %.3f s, %.1f points/s, %.0f mesh periods/s\n", best,
           points / best, (double)settle / best);
    /* A second sweep for four directions: the same range from 1 % higher. */
    gd_sweep_spec s2 = *s;
    s2.from *= 1.01;
    s2.to *= 1.01;
    gd_sweep_point *pp[4] = {pts, NULL, NULL, NULL};
    for (int d = 1; d < 4; d++)
        if ((pp[d] = calloc((size_t)points, sizeof *pp[d])) == NULL)
            return 1;
    for (int count = 2; count <= 4; count += 2) {
        double cpu[2] = {0.0, 0.0};     /* best scalar, batched */
        for (int r = 0; r < runs; r++)
            for (int v = 0; v < 2; v++) {
                const double t = directions(s, &s2, count, pp, v == 0 ? 1 : count);
                if (t < 0.0)
                    return 1;
                if (cpu[v] == 0.0 || t < cpu[v])
                    cpu[v] = t;
            }
        printf("  %s, one thread, no files (CPU time): scalar %.3f s, %.1f points/s; "
               "batched in %d lanes %.3f s, %.1f points/s (%.2f x)\n",
               count == 2 ? "both directions" : "two sweeps both ways", cpu[0],
               count * points / cpu[0], count, cpu[1], count * points / cpu[1],
               cpu[0] / cpu[1]);
    }
    for (int d = 1; d < 4; d++)
        free(pp[d]);
    char dir[] = "/tmp/gd_bench_sweep_XXXXXX";
    if (mkdtemp(dir) == NULL)
        return 1;
    for (int jobs = 1; jobs <= 2; jobs++) {
        double b = 0.0;
        gd_sweep_outcome o;
        for (int r = 0; r < runs; r++) {
            if (gd_sweep_run_all(&list, jobs, dir, NULL, NULL, &o, &err) != GD_OK) {
                fprintf(stderr, "gd_bench_sweep: %s\n", err.message);
                return 1;
            }
            if (b == 0.0 || o.wall_s < b)
                b = o.wall_s;
        }
        printf("  both directions with files, jobs %d: %.3f s, %.1f points/s\n", jobs, b,
               (double)o.points / b);
    }
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "gd_bench_sweep: could not remove %s\n", dir);
    free(pts);
    gd_case_list_fini(&list);
    return 0;
}
