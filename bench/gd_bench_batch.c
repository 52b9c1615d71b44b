/* gd_bench_batch.c — the batched RK4's figures for gd_bench, not a test:
 * - batched case-steps per second per core of gd_solve_batch at 1, 2, 4
 *   and 8 lanes against the scalar hot path (gd_solve_stream, one case
 *   after another) on three sets of 8 cases of the paper's pair at 18 deg
 *   (torques 40 .. 180 N m, a row per mesh period, so the rows cost
 *   little): no excitation; a two-order TE and a torque fluctuation of
 *   order 28 (the torque table); the same with order 27.3 (its period is
 *   no whole number of steps, so T_p is evaluated at every stage; a low
 *   order such as 1.3 swings the pair's free rotation by radians within
 *   seconds — the load torque is constant — and the divergence guard
 *   stops it). Thread CPU time, so the figures hold on a loaded
 *   machine; the scalar run and the four widths interleaved, best of 3;
 * - the wall time (and process CPU time) of a 20-case study (the case
 *   file's base case, a torque study of 20 values) through gd_study_run,
 *   the library call of `geardyn run`, with batching on (batch_lanes 4)
 *   and off (1), at jobs 1 and 2, interleaved, best of 2.
 * Deliberately not here: correctness (tests/test_batch.c and
 * tests/test_study_batch.c check the bits).
 *
 *     gd_bench_batch [seconds_of_simulated_time [casefile]]   (default 5)
 */
#define _DEFAULT_SOURCE /* mkdtemp */

#include "gd_bench_batch.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gd_clock.h"
#include "../tests/paper_case.h"

#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "geardyn/study.h"

#define NC 8

static double thread_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double process_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static gd_status count_row(const gd_row *row, void *ctx, gd_error *err)
{
    (void)row, (void)err;
    ++*(size_t *)ctx;
    return GD_OK;
}

/* The 8 cases of set `set` (0 plain, 1 TE + torque table, 2 TE + torque
 * per stage). */
static int make_set(int set, double t_end, gd_model *m, unsigned long *steps)
{
    *steps = 0;
    for (int i = 0; i < NC; i++) {
        gd_case_spec s;
        paper_case(&s, 18.0);
        s.t_end_s = t_end;
        s.t_steady_s = 0.5 * t_end;
        s.pinion_torque_N_m = 40.0 + 20.0 * i;
        if (set > 0) {
            s.te_source = GD_TE_HARMONIC;
            s.te_orders = 2;
            s.te_amplitude_m[0] = 2e-6;
            s.te_amplitude_m[1] = 0.5e-6;
            s.torque_fluctuation_N_m = 20.0;
            s.torque_order = set == 1 ? 28.0 : 27.3;
        }
        gd_error err = {0};
        if (gd_model_resolve(&s, &m[i], &err) != GD_OK) {
            fprintf(stderr, "gd_bench_batch: %s\n", err.message);
            for (int j = 0; j < i; j++)
                gd_model_fini(&m[j]);
            return 0;
        }
        m[i].output_stride = m[i].steps_per_mesh_period;   /* n_steps: whole periods */
        *steps += (unsigned long)m[i].n_steps;
    }
    return 1;
}

/* Seconds of thread CPU of the 8 cases one after another on the scalar
 * path (lanes 0) or batched with `lanes` lanes; 0 on a failure. */
static double run_set(gd_model *m, int lanes)
{
    size_t rows = 0;
    gd_error err = {0};
    const double c0 = thread_cpu_seconds();
    if (lanes == 0) {
        for (int i = 0; i < NC; i++) {
            gd_solve_stats st;
            if (gd_solve_stream(&m[i], NULL, count_row, &rows, &st, &err) != GD_OK) {
                fprintf(stderr, "gd_bench_batch: %s\n", err.message);
                return 0.0;
            }
        }
        return thread_cpu_seconds() - c0;
    }
    gd_batch_case bc[NC];
    for (int i = 0; i < NC; i++)
        bc[i] = (gd_batch_case){.model = &m[i], .sink = count_row, .ctx = &rows};
    if (gd_solve_batch(bc, NC, lanes, &err) != GD_OK) {
        fprintf(stderr, "gd_bench_batch: %s\n", err.message);
        return 0.0;
    }
    const double c = thread_cpu_seconds() - c0;
    for (int i = 0; i < NC; i++)
        if (bc[i].status != GD_OK) {
            fprintf(stderr, "gd_bench_batch: %s\n", bc[i].err.message);
            return 0.0;
        }
    return c;
}

static int lane_rows(double t_end, double *ratio4)
{
    static const char *const names[3] = {"no excitation", "TE + torque table",
                                         "TE + torque per stage"};
    static const int widths[5] = {0, 1, 2, 4, 8};
    for (int set = 0; set < 3; set++) {
        gd_model m[NC];
        unsigned long steps;
        if (!make_set(set, t_end, m, &steps))
            return 0;
        double best[5] = {0.0};
        for (int run = 0; run < 3; run++)
            for (int w = 0; w < 5; w++) {
                const double c = run_set(m, widths[w]);
                if (c == 0.0) {
                    for (int i = 0; i < NC; i++)
                        gd_model_fini(&m[i]);
                    return 0;
                }
                if (best[w] == 0.0 || c < best[w])
                    best[w] = c;
            }
        printf("batched RK4, %s (%d cases, %d steps per mesh period):\n", names[set], NC,
               m[0].steps_per_mesh_period);
        printf("  scalar hot RK4               : %10.3e case-steps/s per core\n",
               (double)steps / best[0]);
        for (int w = 1; w < 5; w++)
            printf("  %d lane%s                      : %10.3e case-steps/s per core, "
                   "%.2f x scalar\n", widths[w], widths[w] > 1 ? "s" : " ",
                   (double)steps / best[w], best[0] / best[w]);
        if (set == 0 && ratio4 != NULL)   /* the figure: 4 lanes, the plain case */
            *ratio4 = best[0] / best[3];
        for (int i = 0; i < NC; i++)
            gd_model_fini(&m[i]);
    }
    return 1;
}

int gd_bench_write_study20(const char *casefile, const char *ini)
{
    return gd_bench_write_study_part(casefile, ini, 0, 20);
}

int gd_bench_write_study_part(const char *casefile, const char *ini, int first, int count)
{
    FILE *in = fopen(casefile, "r"), *f = fopen(ini, "w");
    if (in == NULL || f == NULL) {
        fprintf(stderr, "gd_bench: cannot read %s or write %s\n", casefile, ini);
        if (in != NULL)
            fclose(in);
        if (f != NULL)
            fclose(f);
        return 0;
    }
    char line[1024];
    while (fgets(line, sizeof line, in) != NULL && strncmp(line, "[study", 6) != 0)
        fputs(line, f);
    fputs("\n[study torque]\noperation.pinion_torque_N_m = ", f);
    for (int i = first; i < first + count; i++)
        fprintf(f, "%s%d", i > first ? ", " : "", 50 + 10 * i);
    fputs("\n", f);
    fclose(in);
    return fclose(f) == 0;
}

static int study_rows(const char *casefile)
{
    char dir[] = "/tmp/gd_bench_batch.XXXXXX";
    if (mkdtemp(dir) == NULL)
        return 0;
    char ini[128], out[128];
    snprintf(ini, sizeof ini, "%s/study20.ini", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    if (!gd_bench_write_study20(casefile, ini))
        return 0;
    /* [jobs 1, 2] x [lanes 1, 4] */
    double wall[2][2] = {{0.0}}, cpu[2][2] = {{0.0}}, solve[2][2] = {{0.0}};
    for (int rep = 0; rep < 2; rep++)
        for (int j = 0; j < 2; j++)
            for (int b = 0; b < 2; b++) {
                gd_study_options opt;
                gd_study_options_default(&opt);
                opt.jobs = j + 1;
                opt.batch_lanes = b ? 4 : 1;
                gd_study_outcome o;
                gd_error err = {0};
                const double t0 = gd_clock_seconds(), c0 = process_cpu_seconds();
                if (gd_study_run(ini, &opt, out, NULL, NULL, &o, &err) != GD_OK
                    || o.failed != 0) {
                    fprintf(stderr, "gd_bench_batch: study: %s\n", err.message);
                    return 0;
                }
                const double w = gd_clock_seconds() - t0, c = process_cpu_seconds() - c0;
                if (wall[j][b] == 0.0 || w < wall[j][b])
                    wall[j][b] = w, cpu[j][b] = c, solve[j][b] = o.solve_s;
            }
    for (int j = 0; j < 2; j++)
        for (int b = 0; b < 2; b++)
            printf("study of 20 cases, jobs %d, %s : %.3f s wall, %.3f s CPU (cases' "
                   "solve %.3f s)\n", j + 1, b ? "lanes 4" : "lanes 1", wall[j][b],
                   cpu[j][b], solve[j][b]);
    for (int j = 0; j < 2; j++)
        printf("  jobs %d: batched / scalar    : %.2f of the wall time, %.2f of the CPU "
               "time\n", j + 1, wall[j][1] / wall[j][0], cpu[j][1] / cpu[j][0]);
    char cmd[160];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0;
}

int gd_bench_batch_rows(double t_end, const char *casefile, double *ratio4)
{
    return lane_rows(t_end, ratio4) && study_rows(casefile);
}

#ifdef GD_BENCH_BATCH_MAIN
int main(int argc, char **argv);

int main(int argc, char **argv)
{
    const double t_end = argc > 1 ? atof(argv[1]) : 5.0;
    const char *casefile = argc > 2 ? argv[2] : GD_SOURCE_DIR "/examples/paper.ini";
    return gd_bench_batch_rows(t_end, casefile, NULL) ? 0 : 1;
}
#endif
