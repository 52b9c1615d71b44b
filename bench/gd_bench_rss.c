/* gd_bench_rss.c — figures for the lead, not a test: the peak resident
 * memory of `geardyn run` on the paper's base case (examples/paper.ini
 * without its studies) for t_end_s = 1, 10, 100 and 1000 s, each run in a
 * child process (fork + exec of the geardyn binary) whose ru_maxrss
 * wait4 reports. The stride grows with t_end so that response.csv stays a
 * few tens of MB (1152 RK4 steps per mesh period: 128, 16, 8 and 1 rows per
 * period); one more line runs 100 s at the default stride (128 rows per
 * period, 1.8 million rows), where holding the rows would cost 172 MB.
 *
 * --report: the same for `geardyn report` of that one-case file (study,
 * numerics audit, figures, the animation in its child process: ru_maxrss
 * of the largest of them) at t_end_s = 1, 10 and 100 s, at the default
 * stride (1.8 million rows and a 459 MB response.csv at 100 s, which the
 * report reads back for its figures) and at 100 s with stride 144.
 *
 *     gd_bench_rss [--report] [scratch_folder]   (default /tmp; removed afterwards)
 *
 * The binary is the build's geardyn, or $GD_BENCH_GEARDYN when set (to
 * measure another build the same way). Prints a table: t_end, stride,
 * rows, response.csv size, wall time, peak RSS in MiB.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* wait4 */
#define _XOPEN_SOURCE 700 /* nftw */

#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifndef GD_SOURCE_DIR
#define GD_SOURCE_DIR "."
#endif
#ifndef GD_GEARDYN_EXE
#define GD_GEARDYN_EXE "geardyn"
#endif

/* examples/paper.ini up to its first [study ...] section, with t_end_s
 * replaced; false on an I/O error. */
static int write_case(const char *path, double t_end)
{
    FILE *in = fopen(GD_SOURCE_DIR "/examples/paper.ini", "r");
    FILE *out = fopen(path, "w");
    if (in == NULL || out == NULL) {
        if (in)
            fclose(in);
        if (out)
            fclose(out);
        return 0;
    }
    char line[512];
    while (fgets(line, sizeof line, in) != NULL) {
        if (strncmp(line, "[study", 6) == 0 || strncmp(line, "[sensitivity", 12) == 0)
            break;
        if (strncmp(line, "t_end_s", 7) == 0)
            fprintf(out, "t_end_s = %g\n", t_end);
        else
            fputs(line, out);
    }
    fclose(in);
    return fclose(out) == 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* nftw callback: removes one entry of the scratch folder (depth first). */
static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb, (void)flag, (void)ftw;
    return remove(path);
}

int main(int argc, char **argv)
{
    int report = argc > 1 && strcmp(argv[1], "--report") == 0;
    const char *scratch = argc > 1 + report ? argv[1 + report] : "/tmp";
    const char *exe = getenv("GD_BENCH_GEARDYN");
    if (exe == NULL || exe[0] == '\0')
        exe = GD_GEARDYN_EXE;
    const char *cmd = report ? "report" : "run";
    char dir[512], ini[600], out[600], csv[700];
    snprintf(dir, sizeof dir, "%s/gd_bench_rss.%ld", scratch, (long)getpid());
    if (mkdir(dir, 0777) != 0) {
        perror(dir);
        return 1;
    }
    snprintf(ini, sizeof ini, "%s/case.ini", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(csv, sizeof csv, "%s/paper/response.csv", out);

    static const struct {
        double t_end;
        int stride;   /* 0: the case's default */
    } run_runs[] = {{1, 9}, {10, 72}, {100, 144}, {1000, 1152}, {100, 0}},
      report_runs[] = {{1, 0}, {10, 0}, {100, 0}, {100, 144}};
    const size_t n_runs = report ? sizeof report_runs / sizeof report_runs[0]
                                 : sizeof run_runs / sizeof run_runs[0];
    printf("peak resident memory of `geardyn %s` (paper base case, one process per line)\n",
           cmd);
    printf("%10s %8s %10s %12s %9s %10s\n", "t_end_s", "stride", "rows", "csv_MB", "wall_s",
           "peak_MiB");
    int rc = 0;
    for (size_t i = 0; i < n_runs; i++) {
        const double t_end = report ? report_runs[i].t_end : run_runs[i].t_end;
        const int stride_n = report ? report_runs[i].stride : run_runs[i].stride;
        if (!write_case(ini, t_end)) {
            fprintf(stderr, "gd_bench_rss: cannot write %s\n", ini);
            rc = 1;
            break;
        }
        char stride[32];
        snprintf(stride, sizeof stride, "%d", stride_n);
        double t0 = now_s();
        pid_t pid = fork();
        if (pid == 0) {
            if (stride_n > 0)
                execl(exe, "geardyn", cmd, ini, "--out", out, "--quiet", "--stride", stride,
                      (char *)NULL);
            else
                execl(exe, "geardyn", cmd, ini, "--out", out, "--quiet", (char *)NULL);
            _exit(127);
        }
        int status = 0;
        struct rusage ru;
        if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status)
            || WEXITSTATUS(status) != 0) {
            fprintf(stderr, "gd_bench_rss: geardyn %s failed for t_end = %g s (status %d)\n",
                    cmd, t_end, status);
            rc = 1;
            break;
        }
        double wall = now_s() - t0;
        struct stat sb;
        double mb = stat(csv, &sb) == 0 ? (double)sb.st_size / 1e6 : -1.0;
        /* rows = lines - header, from the size would be a guess: count. */
        long rows = -1;
        FILE *f = fopen(csv, "r");
        if (f != NULL) {
            int c;
            rows = 0;
            while ((c = getc(f)) != EOF)
                rows += c == '\n';
            rows -= 1;
            fclose(f);
        }
        printf("%10g %8s %10ld %12.1f %9.2f %10.1f\n", t_end,
               stride_n > 0 ? stride : "default", rows, mb, wall,
               (double)ru.ru_maxrss / 1024.0);
        fflush(stdout);
    }
    /* Only what this program made: everything under its own folder. */
    if (nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS) != 0)
        fprintf(stderr, "gd_bench_rss: could not remove all of %s\n", dir);
    return rc;
}
