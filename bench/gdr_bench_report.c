/* gdr_bench_report.c — wall time of the whole paper report: `geardyn
 * report examples/paper.ini` (six cases, audit, sensitivity, every figure,
 * index.html, its animation in a child process) run R times (argv[1],
 * default 3) into a temporary folder, then `geardyn report --from` R
 * times. Prints each run's wall and CPU time (user + system of the
 * program and its children, from getrusage: on a loaded machine the CPU
 * time says what the wall time cannot) and the split as geardyn's final
 * line gives it (solve, analysis, audit, sensitivity, reading, drawing,
 * writing), then the best wall times against the targets: the report
 * under 2.0 s, `--from` under 0.8 s. Then, in this process on the folder
 * the report wrote, the CPU split of what `--from` does
 * (gdr_report_build: reading, drawing, writing the page; CPU of every
 * thread) R times, and the figures that cost most CPU, each with its PNG,
 * SVG, PDF and CSV (gdr_figure_info.cpu_s), with the totals per format.
 * Then R times, interleaved: the study of examples/paper.ini (gd_study_run,
 * one thread) with the report's in-memory store attached and without, and
 * the reading stage of the report from the store (`geardyn report
 * CASEFILE`: each case's rows and spectrum handed over by the study) and
 * from the files (`--from`: parsed), CPU of this process; the best of each.
 *
 * It times the program itself rather than calling the libraries, so the
 * figure is what a user waits for (process start and all file I/O included).
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, clock_gettime, popen */

#include <sys/resource.h>

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gd_clock.h"
#include "geardyn/status.h"
#include "gdr_figures.h"
#include "gdr_report.h"
#include "gdr_results.h"
#include "geardyn/study.h"

/* The CPU time (user + system) of the children waited for so far. */
static double children_cpu(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_CHILDREN, &ru) != 0)
        return 0.0;
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/* Runs cmd, returns its wall time and its CPU time (*cpu); the last stderr
 * line into last[size]. */
static double run(const char *cmd, char *last, size_t size, int *status, double *cpu)
{
    double c0 = children_cpu();
    double t0 = gd_clock_seconds();
    FILE *p = popen(cmd, "r");
    last[0] = '\0';
    if (p == NULL) {
        *status = -1;
        return 0.0;
    }
    char line[2048];
    while (fgets(line, sizeof line, p) != NULL)
        if (strncmp(line, "geardyn report: wrote", 21) == 0)
            snprintf(last, size, "%s", line);
    *status = pclose(p);
    double t = gd_clock_seconds() - t0;
    *cpu = children_cpu() - c0;
    return t;
}

/* This process's CPU seconds (every thread). */
static double cpu_seconds(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The study of the paper into dir with the in-memory store (with) or
 * without, then the report's build from the store or the files; the best
 * CPU of the study and of the reading stage into study[with], load[with]. */
static bool memory_against_files(const char *dir, int runs, double study[2], double load[2])
{
    study[0] = study[1] = load[0] = load[1] = 1e300;
    for (int i = 0; i < runs; i++)
        for (int with = 0; with < 2; with++) {
            gdr_results_memory *mem = with ? gdr_results_memory_new() : NULL;
            gd_study_observer obs;
            gd_study_options so;
            gd_study_options_default(&so);
            if (mem != NULL) {
                gdr_results_memory_observer(mem, &obs);
                so.observer = &obs;
            }
            gd_study_outcome o;
            gd_error err;
            gd_error_init(&err);
            double c0 = cpu_seconds();
            gd_status st = gd_study_run(GD_SOURCE_DIR "/examples/paper.ini", &so, dir, NULL, NULL,
                                        &o, &err);
            double cs = cpu_seconds() - c0;
            gdr_build_options bo = {0};
            bo.memory = mem;
            gdr_build_outcome out;
            if (st == GD_OK)
                st = gdr_report_build(dir, &bo, &out, &err);
            gdr_results_memory_free(mem);
            if (st != GD_OK) {
                fprintf(stderr, "study and report (memory %s): %s\n", with ? "on" : "off",
                        err.message);
                return false;
            }
            if (cs < study[with])
                study[with] = cs;
            if (out.load_cpu_s < load[with])
                load[with] = out.load_cpu_s;
        }
    return true;
}

/* The report under 2.0 s wall, --from under 0.8 s (README, Speed). */
#define TARGET_REPORT_S 2.0
#define TARGET_FROM_S 0.8

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 3;
    if (runs < 1)
        runs = 1;
    char dir[] = "/tmp/gdr_bench_report.XXXXXX";
    if (mkdtemp(dir) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    char cmd[4096], last[2048];
    double best = 1e300, best_from = 1e300, cpu = 0.0;
    int status = 0;
    printf("geardyn report %s/examples/paper.ini, %d run(s), output in %s\n", GD_SOURCE_DIR, runs, dir);
    for (int i = 0; i < runs; i++) {
        snprintf(cmd, sizeof cmd, "'%s' report '%s/examples/paper.ini' --out '%s/out' 2>&1",
                 GD_GEARDYN_EXE, GD_SOURCE_DIR, dir);
        double t = run(cmd, last, sizeof last, &status, &cpu);
        if (status != 0) {
            fprintf(stderr, "run %d failed (status %d)\n", i + 1, status);
            return 1;
        }
        if (t < best)
            best = t;
        printf("run %d: wall %.3f s, CPU %.3f s (with the animation) | %s", i + 1, t, cpu, last);
    }
    for (int i = 0; i < runs; i++) {
        snprintf(cmd, sizeof cmd, "'%s' report --from '%s/out' 2>&1", GD_GEARDYN_EXE, dir);
        double t = run(cmd, last, sizeof last, &status, &cpu);
        if (status != 0) {
            fprintf(stderr, "--from run %d failed (status %d)\n", i + 1, status);
            return 1;
        }
        if (t < best_from)
            best_from = t;
        printf("--from %d: wall %.3f s, CPU %.3f s | %s", i + 1, t, cpu, last);
    }
    /* The CPU split of --from's stages, in this process. */
    char out[4200];
    snprintf(out, sizeof out, "%s/out", dir);
    for (int i = 0; i < runs; i++) {
        gdr_build_outcome o;
        gd_error err;
        gd_error_init(&err);
        if (gdr_report_build(out, NULL, &o, &err) != GD_OK) {
            fprintf(stderr, "gdr_report_build: %s\n", err.message);
            return 1;
        }
        printf("in process %d: CPU reading %.3f s, drawing %.3f s, page %.3f s = %.3f s "
               "(wall %.3f s; --from target %.1f s)\n", i + 1, o.load_cpu_s, o.draw_cpu_s,
               o.report_cpu_s, o.load_cpu_s + o.draw_cpu_s + o.report_cpu_s,
               o.load_s + o.draw_s + o.report_s, TARGET_FROM_S);
    }
    /* The figures by CPU. */
    {
        gdr_results res = {0};
        gdr_figure_list figs = {0};
        gd_error err;
        gd_error_init(&err);
        char figdir[4300];
        snprintf(figdir, sizeof figdir, "%s/figures", out);
        gdr_figure_options fo = {0};
        if (gdr_results_load(out, &res, &err) != GD_OK ||
            gdr_figures_draw_all_opts(&res, figdir, &fo, &figs, &err) != GD_OK) {
            fprintf(stderr, "figures: %s\n", err.message);
            return 1;
        }
        double fmt[4] = {0.0, 0.0, 0.0, 0.0};
        for (size_t i = 0; i < figs.count; i++)
            for (int k = 0; k < 4; k++)
                fmt[k] += figs.items[i].cpu_s[k];
        printf("%zu figures' files: CPU PNG %.3f s, SVG %.3f s, PDF %.3f s, CSV %.3f s "
               "(choosing the data: wall %.3f s)\n", figs.count, fmt[0], fmt[1], fmt[2], fmt[3],
               figs.draw_seconds);
        /* the ten dearest, dearest first (selection: the list is short) */
        for (int rank = 0; rank < 10 && (size_t)rank < figs.count; rank++) {
            size_t best_i = 0;
            double best_c = -1.0;
            for (size_t i = 0; i < figs.count; i++) {
                const double *c = figs.items[i].cpu_s;
                double sum = c[0] + c[1] + c[2] + c[3];
                if (sum > best_c) {
                    best_c = sum;
                    best_i = i;
                }
            }
            gdr_figure_info *f = &figs.items[best_i];
            printf("  %-28s CPU %.3f s (PNG %.3f, SVG %.3f, PDF %.3f, CSV %.3f)\n", f->name,
                   best_c, f->cpu_s[0], f->cpu_s[1], f->cpu_s[2], f->cpu_s[3]);
            for (int k = 0; k < 4; k++)
                f->cpu_s[k] = -1.0; /* ranked */
        }
        gdr_figure_list_fini(&figs);
        gdr_results_fini(&res);
    }
    {
        char mdir[4300];
        snprintf(mdir, sizeof mdir, "%s/memory", dir);
        double study[2], load[2];
        if (!memory_against_files(mdir, runs, study, load))
            return 1;
        printf("reading stage, CPU (best of %d): from the study's memory %.4f s, from the "
               "files %.4f s; the study itself: %.3f s with the store, %.3f s without\n",
               runs, load[1], load[0], study[1], study[0]);
    }
    bool met = best < TARGET_REPORT_S && best_from < TARGET_FROM_S;
    printf("best wall time of the whole report: %.3f s (target < %.1f s: %s)\n", best,
           TARGET_REPORT_S, best < TARGET_REPORT_S ? "met" : "MISSED");
    printf("best wall time of report --from: %.3f s (target < %.1f s: %s)\n", best_from,
           TARGET_FROM_S, best_from < TARGET_FROM_S ? "met" : "MISSED");
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        return 1;
    return met ? 0 : 2;
}
