/* gd_bench_idle.c — the machine's other CPU time over a benchmark's timed
 * runs, from /proc/stat (gd_bench_idle.h). Linux only; elsewhere the file
 * cannot be read and every run counts as unmeasured.
 *
 * Not here: per-process accounting of the others (a short-lived compiler
 * that starts and ends within a run would be missed by a walk of /proc;
 * the machine-wide counters see it).
 */
#define _POSIX_C_SOURCE 200809L /* sysconf */

#include "gd_bench_idle.h"

#include <stdio.h>
#include <unistd.h>

int gd_bench_ticks_parse(const char *line, gd_bench_ticks *t)
{
    unsigned long long v[8] = {0};
    *t = (gd_bench_ticks){0};
    /* "cpu " and not "cpu0": the sum over every CPU. */
    const int n = sscanf(line, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1],
                         &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]);
    if (n < 4 || line[3] != ' ')
        return 0;
    t->busy = v[0] + v[1] + v[2] + v[5] + v[6];
    t->steal = v[7];
    t->all = t->busy + v[3] + v[4] + v[7];
    return 1;
}

int gd_bench_ticks_read(gd_bench_ticks *t)
{
    char line[512];
    FILE *f = fopen("/proc/stat", "r");
    *t = (gd_bench_ticks){0};
    if (f == NULL)
        return 0;
    const int ok = fgets(line, sizeof line, f) != NULL && gd_bench_ticks_parse(line, t);
    fclose(f);
    return ok;
}

double gd_bench_tick_seconds(void)
{
    const long hz = sysconf(_SC_CLK_TCK);
    return hz > 0 ? 1.0 / (double)hz : 0.01;
}

void gd_bench_idle_add(gd_bench_idle *acc, int ok_before, const gd_bench_ticks *before,
                       int ok_after, const gd_bench_ticks *after, double tick_s, double wall_s,
                       double own_cpu_s)
{
    acc->runs++;
    /* A counter that went backwards is no reading either. */
    if (!ok_before || !ok_after || after->all < before->all || after->busy < before->busy
        || after->steal < before->steal) {
        acc->unreadable++;
        return;
    }
    acc->wall_s += wall_s;
    acc->own_cpu_s += own_cpu_s;
    acc->busy_s += tick_s * (double)(after->busy - before->busy);
    acc->steal_s += tick_s * (double)(after->steal - before->steal);
    acc->all_s += tick_s * (double)(after->all - before->all);
}

double gd_bench_idle_others_cores(const gd_bench_idle *acc)
{
    if (acc->wall_s <= 0.0)
        return 0.0;
    const double others = (acc->busy_s - acc->own_cpu_s) / acc->wall_s;
    return others > 0.0 ? others : 0.0;
}

double gd_bench_idle_steal_share(const gd_bench_idle *acc)
{
    return acc->all_s > 0.0 ? acc->steal_s / acc->all_s : 0.0;
}

int gd_bench_idle_quiet(const gd_bench_idle *acc, double max_others_cores,
                        double max_steal_share)
{
    return acc->runs > 0 && acc->unreadable == 0 && acc->wall_s > 0.0
           && gd_bench_idle_others_cores(acc) <= max_others_cores
           && gd_bench_idle_steal_share(acc) <= max_steal_share;
}
