/* gd_bench.c — figures for the lead, not a test: RK4 steps per second of
 * the hot path (gd_rk4.c) on the paper's case (18 deg) on one core, the
 * generic path's (gd_ode.c + gd_model_rhs) and the adaptive method's for
 * comparison, the hot path with a TE excitation and a fluctuating torque
 * against the same case without, and the cost of writing response.csv
 * rows with %.17g, by glibc's fprintf and by gd_format_double17 (the same
 * bytes; gd_format.c), with the formatter's one-time table cost and its
 * fallback count.
 * Best of several runs, each long enough (>= 0.1 s) for a stable figure.
 *
 * Then the command line end to end (each in a child process): `run` of a
 * 20-case study with --jobs 1 and 2, the peak RSS of `run` and of
 * `--version`, the report's and the animation's wall time; and the
 * writing / solve ratio of the paper's case.
 *
 * At the end, every figure with a target beside it, met or not, and the
 * load average at the start and the end. The --jobs speed-up is judged
 * only when the machine was free during its runs, by /proc/stat
 * (gd_bench_idle.h), not by the load average.
 *
 *     gd_bench [seconds_of_simulated_time [casefile]]     (default 20)
 *     gd_bench --kernel [T] | --writing | --format | --commands [casefile] | --pair
 *                                       (one group of rows alone)
 */
#define _DEFAULT_SOURCE /* wait4, mkdtemp */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <math.h>
#include <fcntl.h>
#include <pthread.h>
#include <spawn.h>
#include <stdarg.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "gd_clock.h"
#include "gd_bench_idle.h"
#include "gd_bench_batch.h"
#include "gd_ref_kernel.h"
#include "../tests/paper_case.h"

#include "geardyn/casefile.h"
#include "gd_format.h"
#include "geardyn/model.h"
#include "gd_pipeline.h"
#include "geardyn/solve.h"

extern char **environ;   /* POSIX: the program declares it (unistd.h need not) */

int main(int argc, char **argv);

static double cpu_seconds(void);

/* Best thread CPU time of `runs` solves; returns 0 on failure. */
static double best_solve(const gd_model *m, int generic, int runs, gd_response *keep)
{
    double best = 0.0;
    for (int i = 0; i < runs; i++) {
        gd_response r;
        gd_error err = {0};
        const double c0 = cpu_seconds();
        gd_status st = generic ? gd_solve_generic(m, &r, &err) : gd_solve(m, &r, &err);
        r.solve_seconds = cpu_seconds() - c0;
        if (st != GD_OK) {
            fprintf(stderr, "gd_bench: %s\n", err.message);
            return 0.0;
        }
        if (best == 0.0 || r.solve_seconds < best)
            best = r.solve_seconds;
        if (keep != NULL && i == runs - 1)
            *keep = r;
        else
            gd_response_fini(&r);
    }
    return best;
}

static int resolve(double t_end, int stride, gd_method method, gd_model *m)
{
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.t_end_s = t_end;
    s.t_steady_s = 0.0;
    s.output_stride = stride;
    s.method = method;
    gd_error err = {0};
    if (gd_model_resolve(&s, m, &err) != GD_OK) {
        fprintf(stderr, "gd_bench: %s\n", err.message);
        return 0;
    }
    return 1;
}

/* CPU seconds of this thread: on a machine that other jobs load, the
 * comparisons of one loop against another use it rather than wall time
 * (a preempted run then costs nothing extra). */
static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Every figure that has a target, for the closing table: its value as
 * printed, the target, and whether it was met (1), not met (0), has no
 * target (-1), or could not be measured at this load (-2). */
typedef struct {
    char name[64], value[96], target[32];
    int met;
} verdict;
static verdict verdicts[24];
static int n_verdicts;

static void add_verdict(const char *name, const char *target, int met, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void add_verdict(const char *name, const char *target, int met, const char *fmt, ...)
{
    if (n_verdicts >= (int)(sizeof verdicts / sizeof verdicts[0]))
        return;
    verdict *v = &verdicts[n_verdicts++];
    snprintf(v->name, sizeof v->name, "%s", name);
    snprintf(v->target, sizeof v->target, "%s", target);
    v->met = met;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(v->value, sizeof v->value, fmt, ap);
    va_end(ap);
}

/* The 1-minute load average, or -1 when it cannot be read. */
static double load1(void)
{
    double l[3];
    return getloadavg(l, 3) >= 1 ? l[0] : -1.0;
}

static void print_verdicts(double load_start)
{
    double l[3] = {-1.0, -1.0, -1.0};
    (void)getloadavg(l, 3);
    printf("\ntargets (load average %.2f at the start; now %.2f %.2f %.2f over 1, 5, 15 min; "
           "%ld cores online)\n", load_start, l[0], l[1], l[2], sysconf(_SC_NPROCESSORS_ONLN));
    for (int i = 0; i < n_verdicts; i++) {
        const verdict *v = &verdicts[i];
        printf("  %-48s %-40s %-10s %s\n", v->name, v->value, v->target,
               v->met == 1 ? "met" : v->met == 0 ? "NOT MET" : v->met == -2 ? "not measurable"
                                                                          : "-");
    }
}

/* The hot loop against the hand-written kernel (gd_ref_kernel.c) at -O2
 * and at -O3 on the same steps, interleaved run by run (one sitting: a
 * change of the machine's load hits all three alike); best of `runs`,
 * in thread CPU time.
 * Checks that the kernel ends where the solver does (1e-9 of the largest
 * displacement), so that the two integrate the same model. */
static int kernel_rows(const gd_model *m, int runs)
{
    gd_ref_params p;
    double v[GD_DOF];
    gd_model_mesh_direction(m, v);
    p = (gd_ref_params){v[0], v[1], v[2], v[3], v[4], v[5],
                        m->backlash_half_m,
                        m->damping_in_backlash ? m->c_m_N_s_per_m : 0.0, m->c_m_N_s_per_m,
                        m->pinion.k_y_N_per_m, m->pinion.k_z_N_per_m,
                        m->gear.k_y_N_per_m, m->gear.k_z_N_per_m,
                        m->pinion.c_y_N_s_per_m, m->pinion.c_z_N_s_per_m,
                        m->gear.c_y_N_s_per_m, m->gear.c_z_N_s_per_m,
                        1.0 / m->pinion.mass_kg, 1.0 / m->gear.mass_kg,
                        1.0 / m->pinion.inertia_kg_m2, 1.0 / m->gear.inertia_kg_m2,
                        m->pinion.torque_N_m, m->gear.torque_N_m, m->dt_s};
    const size_t n = (size_t)m->steps_per_mesh_period;
    double *kt = malloc((2 * n + 1) * sizeof *kt);
    if (kt == NULL)
        return 0;
    for (size_t j = 0; j < 2 * n; j++)
        kt[j] = gd_stiffness_eval(&m->stiffness, (double)j / (double)(2 * n));
    kt[2 * n] = kt[0];
    double best[3] = {0.0, 0.0, 0.0}, y2[GD_STATE_DIM], y3[GD_STATE_DIM];
    gd_response r = {0};
    for (int i = 0; i < runs; i++) {
        gd_response ri;
        gd_error err = {0};
        const double c0 = cpu_seconds();
        if (gd_solve(m, &ri, &err) != GD_OK) {
            fprintf(stderr, "gd_bench: %s\n", err.message);
            free(kt);
            return 0;
        }
        const double hot_s = cpu_seconds() - c0;
        if (best[0] == 0.0 || hot_s < best[0])
            best[0] = hot_s;
        gd_response_fini(&r);
        r = ri;
        for (int lv = 0; lv < 2; lv++) {
            double *y = lv == 0 ? y2 : y3;
            memcpy(y, m->initial_state, sizeof y2);
            const double t0 = cpu_seconds();
            (lv == 0 ? gd_ref_kernel_o2 : gd_ref_kernel_o3)(&p, kt, n, m->n_steps, y);
            const double s = cpu_seconds() - t0;
            if (best[1 + lv] == 0.0 || s < best[1 + lv])
                best[1 + lv] = s;
        }
    }
    double scale = 0.0, diff = 0.0;
    for (int i = 0; i < GD_DOF; i++) {
        const double q = r.signal[GD_SIG_Y_P + i][r.rows - 1];
        const double w = i == GD_Q_THP ? m->pinion.mesh_radius_m
                         : i == GD_Q_THG ? m->gear.mesh_radius_m : 1.0;
        scale = fmax(scale, fabs(w * q));
        diff = fmax(diff, fmax(fabs(w * (y2[i] - q)), fabs(w * (y3[i] - q))));
    }
    gd_response_fini(&r);
    free(kt);
    const double steps = (double)m->n_steps;
    printf("reference kernel -O2           : %10.3e steps/s\n", steps / best[1]);
    printf("reference kernel -O3           : %10.3e steps/s\n", steps / best[2]);
    printf("  hot / kernel -O2             : %.3f\n", best[1] / best[0]);
    printf("  hot / kernel -O3             : %.3f   (hot %10.3e steps/s, same sitting; "
           "end states agree to %.1e)\n", best[2] / best[0], steps / best[0],
           scale > 0.0 ? diff / scale : diff);
    add_verdict("scalar hot loop / kernel at -O3", ">= 1.0", best[2] / best[0] >= 1.0 ? 1 : 0,
                "%.3f (at -O2 %.3f)", best[2] / best[0], best[1] / best[0]);
    return diff <= 1e-9 * scale;
}

/* The hot loop with a transmission-error excitation (harmonic, 2 and
 * 0.5 um at mesh orders 1 and 2) and a fluctuating pinion torque (20 N m
 * at order 28, once a mesh period, so its table serves) against the same
 * case without either, interleaved run by run; best of `runs` in thread
 * CPU time, a row per mesh period, over 3 s: started at rest, A sin(W t)
 * leaves the pair a mean speed A / (I W) on top of the nominal one, and
 * the rotation that drifts with it passes the divergence bound
 * (gd_rk4_divergence_bound) near 4 s. The excited case runs gd_rk4.c's
 * general table loop (e, e', T_p read per stage), the other its plain one. */
static int excited_rows(double t_end, int runs)
{
    gd_model m[2];
    for (int i = 0; i < 2; i++) {
        gd_case_spec s;
        paper_case(&s, 18.0);
        s.t_end_s = t_end;
        s.t_steady_s = 0.0;
        if (i == 1) {
            s.te_source = GD_TE_HARMONIC;
            s.te_orders = 2;
            s.te_amplitude_m[0] = 2e-6;
            s.te_amplitude_m[1] = 0.5e-6;
            s.torque_fluctuation_N_m = 20.0;
            s.torque_order = 28.0;
        }
        gd_error err = {0};
        if (gd_model_resolve(&s, &m[i], &err) != GD_OK) {
            fprintf(stderr, "gd_bench: %s\n", err.message);
            return 0;
        }
        m[i].output_stride = m[i].steps_per_mesh_period;
    }
    double best[2] = {0.0, 0.0};
    for (int run = 0; run < runs; run++)
        for (int i = 0; i < 2; i++) {
            gd_response r;
            gd_error err = {0};
            const double c0 = cpu_seconds();
            if (gd_solve(&m[i], &r, &err) != GD_OK) {
                fprintf(stderr, "gd_bench: %s\n", err.message);
                return 0;
            }
            const double c = cpu_seconds() - c0;
            gd_response_fini(&r);
            if (best[i] == 0.0 || c < best[i])
                best[i] = c;
        }
    printf("hot RK4, TE + torque fluctuation: %10.3e steps/s, %.3f of the same case without "
           "(%10.3e steps/s, same sitting)\n", (double)m[1].n_steps / best[1],
           best[0] / best[1] * (double)m[1].n_steps / (double)m[0].n_steps,
           (double)m[0].n_steps / best[0]);
    for (int i = 0; i < 2; i++)
        gd_model_fini(&m[i]);
    return 1;
}

static gd_status drop_row(const gd_row *row, void *ctx, gd_error *err)
{
    (void)row, (void)err;
    ++*(size_t *)ctx;
    return GD_OK;
}

/* Writes every row of r as response.csv does (12 numbers, %.17g) to f;
 * returns the thread CPU seconds taken (the write system calls included). */
static double write_rows(const gd_response *r, FILE *f)
{
    const double t0 = cpu_seconds();
    for (size_t i = 0; i < r->rows; i++) {
        fprintf(f, "%.17g", r->t_s[i]);
        for (int c = 0; c < GD_SIGNAL_COUNT; c++)
            fprintf(f, ",%.17g", r->signal[c][i]);
        fputc('\n', f);
    }
    fflush(f);
    return cpu_seconds() - t0;
}

/* The same rows with gd_format_doubles17_room, a row at a time into a
 * buffer and fwrite, as gd_output.c does; counts the numbers left to snprintf. */
static double write_rows_fast(const gd_response *r, FILE *f, size_t *fallbacks)
{
    char line[GD_FORMAT_DOUBLES17_ROOM(GD_SIGNAL_COUNT + 1) + 1];
    double cells[GD_SIGNAL_COUNT + 1];
    char probe[GD_FORMAT_DOUBLE17_MAX + 1];
    *fallbacks = 0;
    for (size_t i = 0; i < r->rows; i++) {
        if (gd_format_double17_fast(r->t_s[i], probe) == 0)
            ++*fallbacks;
        for (int c = 0; c < GD_SIGNAL_COUNT; c++)
            if (gd_format_double17_fast(r->signal[c][i], probe) == 0)
                ++*fallbacks;
    }
    const double t0 = cpu_seconds();
    for (size_t i = 0; i < r->rows; i++) {
        cells[0] = r->t_s[i];
        for (int c = 0; c < GD_SIGNAL_COUNT; c++)
            cells[c + 1] = r->signal[c][i];
        size_t len = gd_format_doubles17_room(cells, GD_SIGNAL_COUNT + 1, line);
        line[len++] = '\n';
        fwrite(line, 1, len, f);
    }
    fflush(f);
    return cpu_seconds() - t0;
}

/* gd_bench --format: the formatter alone on the paper case's response.csv
 * values (1 s, the automatic stride), a row per call into a 1 MiB buffer
 * as gd_output.c does, no write: each digits path in turn (SSE2, AVX2;
 * gd_format_set_path), FORMAT_RUNS sittings, thread CPU time. The median
 * of the sittings' own AVX2 / SSE2 ratios, as the host's speed moves
 * between sittings (README, Speed). */
#define FORMAT_RUNS 31

static int cmp_double(const void *a, const void *b);

static int format_rows(void)
{
    gd_model m;
    gd_response r;
    if (!resolve(1.0, 0, GD_METHOD_RK4, &m) || best_solve(&m, 0, 1, &r) == 0.0)
        return 0;
    enum { BUF = 1 << 20, ROW = GD_FORMAT_DOUBLES17_ROOM(GD_SIGNAL_COUNT + 1) + 1 };
    char *buf = malloc(BUF);
    if (buf == NULL)
        return 0;
    const gd_format_path paths[2] = {GD_FORMAT_PATH_BASE, GD_FORMAT_PATH_AVX2};
    int np = gd_format_set_path(GD_FORMAT_PATH_AVX2) == GD_FORMAT_PATH_AVX2 ? 2 : 1;
    double t[2][FORMAT_RUNS], ratio[FORMAT_RUNS];
    size_t bytes = 0;
    for (int run = 0; run < FORMAT_RUNS; run++)
        for (int k = 0; k < np; k++) {
            const int p = (run + k) % np;               /* alternating order */
            gd_format_set_path(paths[p]);
            double cells[GD_SIGNAL_COUNT + 1];
            size_t used = 0;
            bytes = 0;
            const double c0 = cpu_seconds();
            for (size_t i = 0; i < r.rows; i++) {
                if (BUF - used < ROW) {
                    bytes += used;
                    used = 0;
                }
                cells[0] = r.t_s[i];
                for (int c = 0; c < GD_SIGNAL_COUNT; c++)
                    cells[c + 1] = r.signal[c][i];
                used += gd_format_doubles17_room(cells, GD_SIGNAL_COUNT + 1, buf + used);
                buf[used++] = '\n';
            }
            t[p][run] = cpu_seconds() - c0;
            bytes += used;
        }
    gd_format_set_path(GD_FORMAT_PATH_AUTO);
    const double numbers = (double)r.rows * (1 + GD_SIGNAL_COUNT);
    for (int run = 0; run < FORMAT_RUNS; run++)
        ratio[run] = np == 2 ? t[1][run] / t[0][run] : 1.0;
    for (int p = 0; p < np; p++)
        qsort(t[p], FORMAT_RUNS, sizeof t[p][0], cmp_double);
    qsort(ratio, FORMAT_RUNS, sizeof ratio[0], cmp_double);
    printf("formatting response.csv's rows  : %zu rows, %.1f MB, no write; ns a number, median "
           "of %d sittings (quartiles):\n", r.rows, (double)bytes / 1e6, FORMAT_RUNS);
    for (int p = 0; p < np; p++)
        printf("  %-4s digits                  : %.2f (%.2f .. %.2f)\n",
               p ? "AVX2" : "SSE2", 1e9 * t[p][FORMAT_RUNS / 2] / numbers,
               1e9 * t[p][FORMAT_RUNS / 4] / numbers, 1e9 * t[p][3 * FORMAT_RUNS / 4] / numbers);
    if (np == 2)
        printf("  AVX2 / SSE2                  : %.3f (%.3f .. %.3f), sitting by sitting\n",
               ratio[FORMAT_RUNS / 2], ratio[FORMAT_RUNS / 4], ratio[3 * FORMAT_RUNS / 4]);
    else
        printf("  (no AVX2 on this CPU)\n");
    free(buf);
    gd_response_fini(&r);
    gd_model_fini(&m);
    return 1;
}

/* The whole examples/paper.ini run through the same pipeline as
 * `geardyn run`: every case solved, analysed and written into a scratch
 * folder; prints the wall time and its split. */
static int whole_paper_run(const char *casefile)
{
    gd_error err;
    gd_error_init(&err);
    gd_case_list list = {0};
    const double t0 = gd_clock_seconds();
    if (gd_casefile_load(casefile, &list, &err) != GD_OK) {
        fprintf(stderr, "gd_bench: %s\n", err.message);
        return 0;
    }
    char dir[] = "/tmp/gd_bench.XXXXXX";
    if (mkdtemp(dir) == NULL) {
        gd_case_list_fini(&list);
        return 0;
    }
    double resolve_s = 0.0, solve_s = 0.0, analysis_s = 0.0, write_s = 0.0;
    gd_spectrum *ws = NULL;
    int ok = 1;
    for (size_t i = 0; i < list.count && ok; i++) {
        gd_model m;
        const double tr = gd_clock_seconds();
        if (gd_model_resolve(&list.cases[i], &m, &err) != GD_OK) {
            fprintf(stderr, "gd_bench: %s\n", err.message);
            ok = 0;
            break;
        }
        resolve_s += gd_clock_seconds() - tr;
        gd_pipeline_timing t;
        if (gd_pipeline_run_case(&m, dir, GD_WINDOW_RECT, &ws, &t, &err) != GD_OK) {
            fprintf(stderr, "gd_bench: %s\n", err.message);
            ok = 0;
        }
        solve_s += t.solve_s;
        analysis_s += t.analysis_s;
        write_s += t.write_s;
        gd_model_fini(&m);
    }
    const double wall = gd_clock_seconds() - t0;
    gd_spectrum_free(ws);
    if (ok)
        printf("whole %s run (%zu cases)  : %.3f s wall: resolve %.4f s, solve %.3f s, "
               "analysis %.3f s, write %.3f s (into %s)\n",
               casefile, list.count, wall, resolve_s, solve_s, analysis_s, write_s, dir);
    gd_case_list_fini(&list);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "gd_bench: could not remove %s\n", dir);
    return ok;
}

/* The child's CPU seconds (user + system) of the last run_geardyn; and
 * the wall and CPU seconds of the whole spawn (gd_bench_spawn with the
 * command: what the machine's accounting of gd_bench_idle.h sees). */
static double child_cpu_s, spawn_wall_s, spawn_cpu_s;

/* User + system seconds of a getrusage or wait4 record. */
static double rusage_cpu_s(const struct rusage *ru)
{
    return (double)ru->ru_utime.tv_sec + 1e-6 * (double)ru->ru_utime.tv_usec
           + (double)ru->ru_stime.tv_sec + 1e-6 * (double)ru->ru_stime.tv_usec;
}

/* This process's CPU seconds (user + system, every thread). */
static double self_cpu_seconds(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? rusage_cpu_s(&ru) : 0.0;
}

/* argv[n], argv[n + 1], ... = args (NULL-terminated), then NULL, in an
 * argv of 20 entries. */
static void append_args(const char **argv, int n, const char *const *args)
{
    for (int k = 0; args[k] != NULL && n < 19; k++)
        argv[n++] = args[k];
    argv[n] = NULL;
}

/* Runs the geardyn program with args (NULL-terminated, after argv[0])
 * through gd_bench_spawn (bench/gd_bench_spawn.c: a small process between
 * this one and the command, so that the command's peak RSS is its own,
 * not this process's), its output to /dev/null; the command's wall
 * seconds and peak RSS (MiB) out, its CPU in child_cpu_s. 0 when it could
 * not be run or failed. */
static int run_geardyn(const char *const *args, double *wall_s, double *rss_mib)
{
    int fd[2];
    if (pipe(fd) != 0)
        return 0;
    char fdarg[16];
    snprintf(fdarg, sizeof fdarg, "%d", fd[1]);
    const char *argv[20] = {GD_BENCH_SPAWN_EXE, fdarg, GD_GEARDYN_EXE};
    append_args(argv, 3, args);
    fflush(NULL);
    const double t0 = gd_clock_seconds();
    const pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return 0;
    }
    if (pid == 0) {
        close(fd[0]);
        execv(GD_BENCH_SPAWN_EXE, (char *const *)argv);
        _exit(127);
    }
    close(fd[1]);
    char line[128] = {0};
    size_t got = 0;
    for (ssize_t r; got + 1 < sizeof line; got += (size_t)r)
        if ((r = read(fd[0], line + got, sizeof line - 1 - got)) <= 0)
            break;
    close(fd[0]);
    int status = 0;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid)
        return 0;
    spawn_wall_s = gd_clock_seconds() - t0;
    spawn_cpu_s = rusage_cpu_s(&ru);
    long maxrss_kib = 0;
    if (sscanf(line, "%lf %lf %ld", wall_s, &child_cpu_s, &maxrss_kib) != 3)
        return 0;
    *rss_mib = (double)maxrss_kib / 1024.0;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

/* Two geardyn runs at once, each started with posix_spawn (glibc's
 * clone with CLONE_VM | CLONE_VFORK: no copy of this process's page
 * tables, which a fork of the benchmark after its solves would take, and
 * which the runs through gd_bench_spawn do not time either) with its
 * output on /dev/null: the wall seconds until both have exited, and their
 * CPU seconds together (wait4). 0 when either could not be run or failed.
 * Their peak RSS is not wanted here, so no gd_bench_spawn between. */
static int run_geardyn_two(const char *const *a, const char *const *b, double *wall_s,
                           double *cpu_s)
{
    const char *const *args[2] = {a, b};
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa) != 0)
        return 0;
    int ok = posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0) == 0
             && posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0) == 0;
    pid_t pid[2];
    int started = 0;
    fflush(NULL);
    const double t0 = gd_clock_seconds();
    for (int k = 0; ok && k < 2; k++) {
        const char *argv[20] = {GD_GEARDYN_EXE};
        append_args(argv, 1, args[k]);
        ok = posix_spawn(&pid[k], GD_GEARDYN_EXE, &fa, NULL, (char *const *)argv, environ) == 0;
        started += ok;
    }
    *cpu_s = 0.0;
    for (int k = 0; k < started; k++) {
        int status = 0;
        struct rusage ru;
        if (wait4(pid[k], &status, 0, &ru) != pid[k]) {
            ok = 0;
            continue;
        }
        *cpu_s += rusage_cpu_s(&ru);
        ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    }
    *wall_s = gd_clock_seconds() - t0;
    posix_spawn_file_actions_destroy(&fa);
    return ok;
}

/* The report, --from and animate rows: the best wall time of
 * COMMAND_RUNS runs in a row, with that run's CPU time and peak RSS (one
 * run alone is at the mercy of whatever else the host does in its
 * second or two). */
enum { COMMAND_RUNS = 3 };

static int run_geardyn_best(const char *const *args, double *wall_s, double *cpu_s,
                            double *rss_mib)
{
    *wall_s = 0.0;
    for (int r = 0; r < COMMAND_RUNS; r++) {
        double w, rss;
        if (!run_geardyn(args, &w, &rss))
            return 0;
        if (r == 0 || w < *wall_s)
            *wall_s = w, *cpu_s = child_cpu_s, *rss_mib = rss;
    }
    return 1;
}

/* The paper's case solved on a thread of its own, its thread CPU time out
 * (0 on failure): the unit of pair_slowdown. */
typedef struct {
    const gd_model *m;
    double cpu_s;
} solve_job;

static void *solve_thread(void *p)
{
    solve_job *j = p;
    j->cpu_s = best_solve(j->m, 0, 1, NULL);
    return NULL;
}

/* How much slower each of two vCPUs runs when both are busy: the same
 * solve (the paper's case, 10 s, a row per mesh period: the scalar hot
 * loop, about 0.1 s of CPU) on one thread alone, then on two at once, in
 * thread CPU time, best of 3 each. A busy
 * sibling that shares the physical core (SMT on the host; the guest sees
 * two plain cores) or its caches takes a share of each thread's speed,
 * which no steal counter shows: --jobs 2 then costs more CPU than
 * --jobs 1 however even its split. Returns CPU(two at once) / CPU(alone),
 * or 0 when it could not be measured. Only a quiet machine gives the
 * host's figure (another job on the other vCPU slows "alone" too). */
static double pair_slowdown(void)
{
    gd_model m;
    if (!resolve(10.0, 0, GD_METHOD_RK4, &m))
        return 0.0;
    const int np = m.steps_per_mesh_period;   /* a row per mesh period */
    gd_model_fini(&m);
    if (!resolve(10.0, np, GD_METHOD_RK4, &m))
        return 0.0;
    double alone = 0.0, pair = 0.0;
    for (int rep = 0; rep < 3; rep++) {
        solve_job a = {&m, 0.0}, b = {&m, 0.0};
        solve_thread(&a);
        if (a.cpu_s > 0.0 && (alone == 0.0 || a.cpu_s < alone))
            alone = a.cpu_s;
        pthread_t t;
        if (pthread_create(&t, NULL, solve_thread, &b) != 0)
            break;
        solve_thread(&a);
        pthread_join(t, NULL);
        const double both = 0.5 * (a.cpu_s + b.cpu_s);
        if (a.cpu_s > 0.0 && b.cpu_s > 0.0 && (pair == 0.0 || both < pair))
            pair = both;
    }
    gd_model_fini(&m);
    return alone > 0.0 && pair > 0.0 ? pair / alone : 0.0;
}

/* The writing of the paper's case (18 deg, 1 s, the automatic stride: what
 * `geardyn run` writes) against its solve, in thread CPU time (the wall
 * time of a loaded machine says nothing): the solve alone (rows dropped),
 * the whole pipeline (gd_pipeline_run_case: params.json, response.csv
 * formatted row by row as solved, summary, spectrum, modes) and the same
 * without response.csv. response.csv costs the difference of the last
 * two; all the files, the pipeline less the solve and the analysis (the
 * pipeline without response.csv less the solve is the analysis and the
 * small files, counted as writing here).
 *
 * WRITING_RUNS sittings of the three, back to back, after one untimed,
 * the two pipelines in alternating order, each into a folder of its own
 * (an overwrite would charge one run for freeing the other's pages:
 * README, Speed, Writing), removed after the sitting (remove_sitting).
 * The ratio is the median of the sittings' own ratios: this host's speed
 * moves by a fifth from one second to the next, so the difference of two
 * best-of times taken seconds apart came out anywhere from -0.3 to 1.3;
 * within one sitting (about 60 ms) the three share the host's state. */
#define WRITING_RUNS 21

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Removes sitting run's two folders, outside the timed parts. Why: on
 * this host a page the page cache takes from memory freed a few seconds
 * ago or longer faults in the host on its first write (the guest reports
 * its free memory to the host), which made response.csv / solve 1.03-1.10
 * after 3 s of idle against 0.52-0.60 right after another run, the same
 * build (README, Speed, Writing, the block size). Each sitting then
 * writes to the pages the one before it freed, as a run over its own
 * results folder does, and the first sitting, which writes to the memory
 * as found, is printed apart and left out of the figures. */
static int remove_sitting(const char *dir, int run)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s/%d'b '%s/%d'f", dir, run, dir, run);
    return system(cmd) == 0;
}

static int writing_row(void)
{
    gd_model m;
    if (!resolve(1.0, 0, GD_METHOD_RK4, &m))
        return 0;
    size_t rows = 0;
    double solve = 0.0, full = 0.0, bare = 0.0, ratio[WRITING_RUNS], all[WRITING_RUNS];
    char dir[] = "/tmp/gd_bench_write.XXXXXX";
    if (mkdtemp(dir) == NULL)
        return 0;
    gd_spectrum *ws = NULL;
    double found = 0.0;
    for (int run = -1; run < WRITING_RUNS; run++) {
        gd_solve_stats st;
        gd_error err = {0};
        double c0 = cpu_seconds();
        if (gd_solve_stream(&m, NULL, drop_row, &rows, &st, &err) != GD_OK)
            return 0;
        const double s = cpu_seconds() - c0;
        if (run >= 0 && (solve == 0.0 || s < solve))
            solve = s;
        double c[2];
        for (int k = 0; k < 2; k++) {
            const int with = (run + 2 + k) % 2;   /* run + k, and 0 or 1 at run -1 */
            char sub[sizeof dir + 16];
            snprintf(sub, sizeof sub, "%s/%d%c", dir, run, with ? 'f' : 'b');
            gd_pipeline_timing t;
            m.spec.omit_response = with == 0;
            c0 = cpu_seconds();
            if (gd_pipeline_run_case(&m, sub, GD_WINDOW_RECT, &ws, &t, &err) != GD_OK) {
                fprintf(stderr, "gd_bench: %s\n", err.message);
                return 0;
            }
            c[with] = cpu_seconds() - c0;
            double *best = with ? &full : &bare;
            if (run >= 0 && (*best == 0.0 || c[with] < *best))
                *best = c[with];
        }
        if (!remove_sitting(dir, run))
            return 0;
        if (run < 0) {
            found = (c[1] - c[0]) / s;
            continue;
        }
        ratio[run] = (c[1] - c[0]) / s;
        all[run] = (c[1] - s) / s;
    }
    gd_spectrum_free(ws);
    qsort(ratio, WRITING_RUNS, sizeof ratio[0], cmp_double);
    qsort(all, WRITING_RUNS, sizeof all[0], cmp_double);
    const double med = ratio[WRITING_RUNS / 2];
    printf("paper case 1 s, stride %d      : solve %.4f s; response.csv %.4f s; every file and "
           "the analysis %.4f s (CPU time, best of %d)\n", m.output_stride, solve, full - bare,
           full - solve, WRITING_RUNS);
    printf("  response.csv / solve         : median %.2f of %d sittings (quartiles %.2f .. %.2f); "
           "every file and the analysis / solve: median %.2f\n", med, WRITING_RUNS,
           ratio[WRITING_RUNS / 4], ratio[3 * WRITING_RUNS / 4], all[WRITING_RUNS / 2]);
    printf("  the untimed first sitting    : response.csv / solve %.2f, on the memory as found "
           "(the sittings after it most likely write to the pages the one before freed)\n", found);
    add_verdict("response.csv / solve, paper case 1 s (CPU)", "<= 0.5", med <= 0.5 ? 1 : 0,
                "%.2f (median; quartiles %.2f .. %.2f)", med, ratio[WRITING_RUNS / 4],
                ratio[3 * WRITING_RUNS / 4]);
    gd_model_fini(&m);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0;
}

/* The command line end to end, each in a child process (wall time, and
 * the child's CPU time from wait4): run of a 20-case torque study (the
 * paper's pair, 1 s each) with --jobs 1 and --jobs 2, the peak RSS of
 * `geardyn run examples/paper.ini` and of --version, the paper report, the
 * report redrawn from its folder (--from), and the animation. */
static int command_rows(const char *casefile)
{
    char dir[] = "/tmp/gd_bench_cli.XXXXXX";
    if (mkdtemp(dir) == NULL)
        return 0;
    char ini[128], out[128];
    snprintf(ini, sizeof ini, "%s/study20.ini", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    if (!gd_bench_write_study20(casefile, ini))
        return 0;
    /* The same 20 cases split by hand: the first 10 and the last 10, each
     * `run --jobs 1` in a process of its own, the two at once (the issue's
     * "two processes by hand"). They share no memory, allocator, files or
     * lock, so their speed-up over --jobs 1 is what this machine's two
     * vCPUs give this study by themselves; --jobs 2 against them is what
     * the threads of one process add or lose. */
    char half_ini[2][128], half_out[2][128];
    for (int h = 0; h < 2; h++) {
        snprintf(half_ini[h], sizeof half_ini[h], "%s/half%d.ini", dir, h);
        snprintf(half_out[h], sizeof half_out[h], "%s/half%d", dir, h);
        if (!gd_bench_write_study_part(casefile, half_ini[h], 10 * h, 10))
            return 0;
    }
    const char *half0[] = {"run", half_ini[0], "--out", half_out[0], "--jobs", "1", NULL};
    const char *half1[] = {"run", half_ini[1], "--out", half_out[1], "--jobs", "1", NULL};
    double hand[5], hand_cpu[5];
    /* --jobs 1 and 2 interleaved, five of each (each pair followed by the
     * study split by hand), best wall time, with the CPU time of the same
     * run. On a machine that other jobs load, the wall-time speed-up says
     * how many free cores there were, not what --jobs 2 can do: the target
     * is judged only when the runs had the machine, by measurement
     * (gd_bench_idle.h): /proc/stat before and after each run, less the
     * CPU time of the child and of this process, is what the rest of the
     * machine took; more than a tenth of a core, or steal above 3 %, and
     * the row is "not measurable". Besides, 2 CPU(jobs 1) / CPU(jobs 2) is
     * the speed-up if each worker had a core of its own and the work split
     * evenly (an upper bound: it ignores the serial start and end). */
    double best[2] = {0.0, 0.0}, cpu[2] = {0.0, 0.0}, wall, rss, load_max = 0.0;
    double walls[5][2], cpus[5][2];
    gd_bench_idle idle = {0};
    const double tick_s = gd_bench_tick_seconds();
    for (int rep = 0; rep < 5; rep++)
        for (int j = 0; j < 2; j++) {
            const char *args[] = {"run", ini, "--out", out, "--jobs", j ? "2" : "1", NULL};
            load_max = fmax(load_max, load1());
            gd_bench_ticks t0, t1;
            const double self0 = self_cpu_seconds();
            const int ok0 = gd_bench_ticks_read(&t0);
            if (!run_geardyn(args, &wall, &rss))
                return 0;
            const int ok1 = gd_bench_ticks_read(&t1);
            gd_bench_idle_add(&idle, ok0, &t0, ok1, &t1, tick_s, spawn_wall_s,
                              spawn_cpu_s + self_cpu_seconds() - self0);
            walls[rep][j] = wall;
            cpus[rep][j] = child_cpu_s;
            if (best[j] == 0.0 || wall < best[j])
                best[j] = wall;
            if (cpu[j] == 0.0 || child_cpu_s < cpu[j])
                cpu[j] = child_cpu_s;
            if (j == 1 && !run_geardyn_two(half0, half1, &hand[rep], &hand_cpu[rep]))
                return 0;
        }
    const double speedup = best[0] / best[1], ideal = 2.0 * cpu[0] / cpu[1];
    /* The median of the five pairs' own ratios, and the spread of one
     * thread's CPU time: on this host a lone thread's speed moves by up to
     * a third from run to run with nothing else in the guest, and a best
     * of five favours --jobs 1 (one lucky vCPU) over --jobs 2 (two at
     * once), so the best-of ratio alone can say NOT MET for the host. */
    double pair_ratio[5], hand_ratio[5], over_hand[5], cpu1_min = cpus[0][0],
        cpu1_max = cpus[0][0], hand_best = hand[0], hand_best_cpu = hand_cpu[0];
    for (int rep = 0; rep < 5; rep++) {
        pair_ratio[rep] = walls[rep][0] / walls[rep][1];
        hand_ratio[rep] = walls[rep][0] / hand[rep];
        over_hand[rep] = hand[rep] / walls[rep][1];
        if (hand[rep] < hand_best)
            hand_best = hand[rep], hand_best_cpu = hand_cpu[rep];
        cpu1_min = fmin(cpu1_min, cpus[rep][0]);
        cpu1_max = fmax(cpu1_max, cpus[rep][0]);
    }
    qsort(pair_ratio, 5, sizeof pair_ratio[0], cmp_double);
    qsort(hand_ratio, 5, sizeof hand_ratio[0], cmp_double);
    qsort(over_hand, 5, sizeof over_hand[0], cmp_double);
    const double slowdown = pair_slowdown();
    const double others = gd_bench_idle_others_cores(&idle);
    const double steal = gd_bench_idle_steal_share(&idle);
    const int quiet = gd_bench_idle_quiet(&idle, 0.10, 0.03);
    printf("run, 20-case study, --jobs 1   : %.3f s wall, %.3f s CPU\n", best[0], cpu[0]);
    printf("run, 20-case study, --jobs 2   : %.3f s wall, %.3f s CPU, speed-up %.2f x wall; "
           "%.2f x with a core per worker (2 CPU1 / CPU2)\n", best[1], cpu[1], speedup, ideal);
    printf("  over the %d runs (%.2f s wall): the runs %.2f s CPU, the rest of the machine "
           "%.3f s = %.1f %% of a core, steal %.1f %% (/proc/stat%s); load average up to "
           "%.2f\n", idle.runs, idle.wall_s, idle.own_cpu_s, others * idle.wall_s,
           100.0 * others, 100.0 * steal,
           idle.unreadable ? ", NOT READ for some runs" : "", load_max);
    printf("  pair by pair                 : median %.2f x wall (%.2f .. %.2f); --jobs 1 "
           "took %.3f .. %.3f s of CPU over its five runs\n", pair_ratio[2], pair_ratio[0],
           pair_ratio[4], cpu1_min, cpu1_max);
    printf("  two processes by hand        : the first and the last 10 cases, each run "
           "--jobs 1, at once: %.3f s wall, %.3f s CPU (best of 5); %.2f x faster than "
           "--jobs 1, and --jobs 2 %.2f x faster than they (median pairs)\n", hand_best,
           hand_best_cpu, hand_ratio[2], over_hand[2]);
    printf("  two busy vCPUs               : the paper's case solved on two threads at once "
           "takes %.2f x the CPU time of one alone (1.00: the cores share nothing; more: "
           "--jobs 2 pays it on every case)\n", slowdown);
    if (quiet)
        add_verdict("run, 20-case study, --jobs 2 / --jobs 1", ">= 1.8 x", speedup >= 1.8,
                    "%.2f x wall (median pair %.2f), %.2f x CPU-bound, by hand %.2f x",
                    speedup, pair_ratio[2], ideal, hand_ratio[2]);
    else
        add_verdict("run, 20-case study, --jobs 2 / --jobs 1", ">= 1.8 x", -2,
                    "%.2f x (others %.0f %% of a core, steal %.0f %%)", speedup,
                    100.0 * others, 100.0 * steal);
    const char *run[] = {"run", casefile, "--out", out, "--jobs", "1", NULL};
    if (!run_geardyn(run, &wall, &rss))
        return 0;
    printf("run %s: %.3f s wall, peak RSS %.1f MiB\n", casefile, wall, rss);
    add_verdict("run examples/paper.ini, peak RSS", "< 40 MiB", rss < 40.0 ? 1 : 0,
                "%.1f MiB", rss);
    const char *ver[] = {"--version", NULL};
    if (!run_geardyn(ver, &wall, &rss))
        return 0;
    printf("geardyn --version              : %.3f s wall, peak RSS %.1f MiB\n", wall, rss);
    add_verdict("geardyn --version, peak RSS / wall", "", -1, "%.1f MiB / %.3f s", rss, wall);
    char rep_out[160];
    snprintf(rep_out, sizeof rep_out, "%s/report", dir);
    const char *rep[] = {"report", casefile, "--out", rep_out, NULL};
    double cmd_cpu;
    if (!run_geardyn_best(rep, &wall, &cmd_cpu, &rss))
        return 0;
    printf("report %s: %.2f s wall, %.2f s CPU, peak RSS %.1f MiB (best of %d)\n", casefile,
           wall, cmd_cpu, rss, COMMAND_RUNS);
    add_verdict("report examples/paper.ini, wall / CPU / RSS", "< 2.0 s", wall < 2.0 ? 1 : 0,
                "%.2f s / %.2f s / %.0f MiB", wall, cmd_cpu, rss);
    const char *from[] = {"report", "--from", rep_out, NULL};
    if (!run_geardyn_best(from, &wall, &cmd_cpu, &rss))
        return 0;
    printf("report --from (same folder)    : %.2f s wall, %.2f s CPU, peak RSS %.1f MiB (best of "
           "%d)\n", wall, cmd_cpu, rss, COMMAND_RUNS);
    add_verdict("report --from, wall / CPU / RSS", "< 0.8 s", wall < 0.8 ? 1 : 0,
                "%.2f s / %.2f s / %.0f MiB", wall, cmd_cpu, rss);
    const char *anim[] = {"animate", casefile, "--out", out, NULL};
    if (!run_geardyn_best(anim, &wall, &cmd_cpu, &rss))
        return 0;
    printf("animate (48 frames 800x600)    : %.2f s wall, %.2f s CPU, peak RSS %.1f MiB (best of "
           "%d)\n", wall, cmd_cpu, rss, COMMAND_RUNS);
    add_verdict("animate (48 frames 800x600), wall / CPU / RSS", "< 2.5 s", wall < 2.5 ? 1 : 0,
                "%.2f s / %.2f s / %.0f MiB", wall, cmd_cpu, rss);
    char cmd[160];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0;
}

int main(int argc, char **argv)
{
    gd_model m;
    const double load_start = load1();
    /* gd_bench --kernel [T]: the hot loop against the kernel only (for
     * looking at one loop under perf without the rest of the sitting). */
    if (argc > 1 && strcmp(argv[1], "--kernel") == 0) {
        const double t = argc > 2 ? atof(argv[2]) : 20.0;
        if (!resolve(t, 0, GD_METHOD_RK4, &m))
            return 1;
        const int np = m.steps_per_mesh_period;
        gd_model_fini(&m);
        if (!resolve(t, np, GD_METHOD_RK4, &m))
            return 1;
        const int ok = kernel_rows(&m, 9);
        gd_model_fini(&m);
        return ok ? 0 : 1;
    }
    /* gd_bench --pair: the two-busy-vCPUs figure only (command_rows). */
    if (argc > 1 && strcmp(argv[1], "--pair") == 0) {
        const double r = pair_slowdown();
        printf("two busy vCPUs: %.2f x the CPU time of one alone\n", r);
        return r > 0.0 ? 0 : 1;
    }
    /* gd_bench --format: the formatter's ns a number on each digits path. */
    if (argc > 1 && strcmp(argv[1], "--format") == 0)
        return format_rows() ? 0 : 1;
    /* gd_bench --writing: the writing / solve row only. */
    if (argc > 1 && strcmp(argv[1], "--writing") == 0)
        return writing_row() ? 0 : 1;
    /* gd_bench --commands [CASEFILE]: the command-line rows only. */
    if (argc > 1 && strcmp(argv[1], "--commands") == 0) {
        const int ok = command_rows(argc > 2 ? argv[2] : GD_SOURCE_DIR "/examples/paper.ini");
        print_verdicts(load_start);
        return ok ? 0 : 1;
    }
    const double t_long = argc > 1 ? atof(argv[1]) : 20.0;

    /* The formatter's first call builds its table of powers of ten. */
    char first[GD_FORMAT_DOUBLE17_MAX + 1];
    const double t_init = cpu_seconds();
    gd_format_double17(1.0, first);
    const double init_s = cpu_seconds() - t_init;

    /* Hot path, one row per mesh period: the integration alone. */
    if (!resolve(t_long, 0, GD_METHOD_RK4, &m))
        return 1;
    const int n = m.steps_per_mesh_period;
    gd_model_fini(&m);
    if (!resolve(t_long, n, GD_METHOD_RK4, &m))
        return 1;
    double s = best_solve(&m, 0, 5, NULL);
    if (s == 0.0)
        return 1;
    printf("paper case 18 deg: dt = %.4g s (%d steps per mesh period), f_max = %.1f Hz\n",
           m.dt_s, n, m.natural_frequencies_Hz[GD_DOF - 1]);
    printf("hot RK4, a row per mesh period : %10.3e steps/s (%zu steps in %.3f s CPU, best of 5)\n",
           (double)m.n_steps / s, m.n_steps, s);
    if (!kernel_rows(&m, 9)) {
        fprintf(stderr, "gd_bench: the reference kernel does not agree with the solver\n");
        return 1;
    }
    gd_model_fini(&m);
    if (!excited_rows(3.0, 7))
        return 1;

#ifndef GD_BENCH_BASELINE
    /* GD_BENCH_BASELINE: built against a tree that predates the batched
     * RK4 (the "before" rows of README "Speed"), without its rows. */
    double ratio4 = 0.0;
    if (!gd_bench_batch_rows(t_long / 4.0,
                             argc > 2 ? argv[2] : GD_SOURCE_DIR "/examples/paper.ini", &ratio4))
        return 1;
    add_verdict("batched RK4, 4 lanes / scalar (case-steps/s per core)", ">= 2.5 x",
                ratio4 >= 2.5 ? 1 : 0, "%.2f x", ratio4);
#endif

    /* Hot path with the automatic stride (what `geardyn run` does). */
    if (!resolve(t_long, 0, GD_METHOD_RK4, &m))
        return 1;
    s = best_solve(&m, 0, 5, NULL);
    printf("hot RK4, automatic stride %3d  : %10.3e steps/s (%zu rows)\n", m.output_stride,
           (double)m.n_steps / s, m.n_steps / (size_t)m.output_stride + 1);
    gd_model_fini(&m);

    /* Generic RK4 and the adaptive method over 1 s. */
    if (!resolve(1.0, 0, GD_METHOD_RK4, &m))
        return 1;
    gd_response r;
    s = best_solve(&m, 1, 3, NULL);
    printf("generic RK4 (gd_ode)           : %10.3e steps/s\n", (double)m.n_steps / s);
    const double s_hot = best_solve(&m, 0, 3, &r);
    printf("  hot / generic                : %.1f x\n", s / s_hot);
    gd_model_fini(&m);
    if (!resolve(1.0, 0, GD_METHOD_ADAPTIVE, &m))
        return 1;
    gd_response ra;
    s = best_solve(&m, 0, 1, &ra);
    printf("adaptive rk8pd, 1 s            : %.3f s, %lu steps + %lu rejected, %lu rhs calls\n",
           s, ra.steps, ra.rejected_steps, ra.rhs_calls);
    gd_response_fini(&ra);
    gd_model_fini(&m);

    /* response.csv rows: 12 numbers each with %.17g, to a real file. */
    FILE *f = tmpfile();
    if (f == NULL) {
        perror("gd_bench: tmpfile");
        return 1;
    }
    double best_w = 0.0;
    for (int i = 0; i < 3; i++) {
        rewind(f);
        const double w = write_rows(&r, f);
        if (best_w == 0.0 || w < best_w)
            best_w = w;
    }
    const long bytes = ftell(f);
    fclose(f);
    const double numbers = (double)r.rows * (1 + GD_SIGNAL_COUNT);
    printf("response.csv %%.17g             : %.0f ns per number, %.3e rows/s (%zu rows, "
           "%.1f MB, %.3f s)\n", 1e9 * best_w / numbers, (double)r.rows / best_w, r.rows,
           (double)bytes / 1e6, best_w);
    printf("  writing vs hot solve of 1 s  : %.1f x the integration time\n", best_w / s_hot);

    f = tmpfile();
    if (f == NULL) {
        perror("gd_bench: tmpfile");
        return 1;
    }
    double best_fast = 0.0;
    size_t fallbacks = 0;
    for (int i = 0; i < 3; i++) {
        rewind(f);
        const double w = write_rows_fast(&r, f, &fallbacks);
        if (best_fast == 0.0 || w < best_fast)
            best_fast = w;
    }
    const long bytes_fast = ftell(f);
    fclose(f);
    printf("response.csv gd_format_double17: %.0f ns per number, %.3e rows/s (%.1f MB, %.3f s;"
           " %zu of %.0f numbers left to snprintf; table built once in %.2f ms)\n",
           1e9 * best_fast / numbers, (double)r.rows / best_fast, (double)bytes_fast / 1e6,
           best_fast, fallbacks, numbers, 1e3 * init_s);
    printf("  writing vs hot solve of 1 s  : %.1f x the integration time%s\n",
           best_fast / s_hot, bytes_fast == bytes ? "" : " (SIZE DIFFERS FROM %.17g!)");
    gd_response_fini(&r);
    if (!format_rows())
        return 1;
    const char *casefile = argc > 2 ? argv[2] : GD_SOURCE_DIR "/examples/paper.ini";
    if (!whole_paper_run(casefile))
        return 1;
    if (!writing_row())
        return 1;
    const int ok = command_rows(casefile);
    print_verdicts(load_start);
    return ok ? 0 : 1;
}
