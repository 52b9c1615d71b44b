/* gd_bench_idle.h — was the machine free while a timed command ran? By
 * measurement, not by the load average: the machine's CPU time from
 * /proc/stat (every column, steal apart) over the run, less the run's own
 * process tree's CPU time (wait4's rusage of the child, and the
 * benchmark's own), is what the rest of the machine took meanwhile.
 *
 * A wall-time speed-up of --jobs 2 over --jobs 1 says something about the
 * program only when its two workers had the two cores: another process
 * that takes a tenth of a core, or a hypervisor that steals a few per
 * cent, moves the ratio by more than the target's margin.
 *
 * The load average is no such test: it is a 1-minute decaying mean of the
 * runnable tasks, so a benchmark's own children of the minute before
 * (0.6-0.9 on an idle machine) read as "busy", and a burst of another's
 * work within the last seconds hardly shows.
 *
 * Not here: the runs themselves, their timing, any verdict on the figure
 * measured (gd_bench.c).
 */
#ifndef GD_BENCH_IDLE_H
#define GD_BENCH_IDLE_H

/* The first line of /proc/stat summed into three counts, in clock ticks
 * (USER_HZ) over all CPUs: busy = user + nice + system + irq + softirq
 * (guest time is inside user and nice already), steal, and all = busy +
 * idle + iowait + steal. */
typedef struct {
    unsigned long long busy, steal, all;
} gd_bench_ticks;

/* Parses a "cpu  user nice system idle iowait irq softirq steal ..." line
 * (at least the first four numbers; missing later columns count 0).
 * Returns 1, or 0 (and *t zero) when the line is not one. */
int gd_bench_ticks_parse(const char *line, gd_bench_ticks *t);

/* Reads /proc/stat; 0 when it cannot (then nothing is measurable). */
int gd_bench_ticks_read(gd_bench_ticks *t);

/* Seconds per tick (1 / sysconf(_SC_CLK_TCK)). */
double gd_bench_tick_seconds(void);

/* What several timed runs have seen, summed: their wall time, the CPU time
 * of the benchmark's own process tree over them, the machine's busy and
 * stolen CPU time and all its CPU time (cores x wall, as ticks count it). */
typedef struct {
    double wall_s, own_cpu_s, busy_s, steal_s, all_s;
    int runs, unreadable;
} gd_bench_idle;

/* Adds one run: /proc/stat before and after it (ok_* 0: not read), its
 * wall time and the CPU time of the benchmark's tree over it. */
void gd_bench_idle_add(gd_bench_idle *acc, int ok_before, const gd_bench_ticks *before,
                       int ok_after, const gd_bench_ticks *after, double tick_s, double wall_s,
                       double own_cpu_s);

/* The rest of the machine's CPU time over the runs, in cores (CPU seconds
 * per wall second; 0.1 = a tenth of a core); never below 0 (ticks are
 * sampled, so a quiet machine can read a little less than the tree took). */
double gd_bench_idle_others_cores(const gd_bench_idle *acc);

/* Steal over the runs as a share of all the CPU time (0.03 = 3 %). */
double gd_bench_idle_steal_share(const gd_bench_idle *acc);

/* 1 when the runs had the machine: /proc/stat read for every run, others
 * at most max_others_cores and steal at most max_steal_share; else 0. */
int gd_bench_idle_quiet(const gd_bench_idle *acc, double max_others_cores,
                        double max_steal_share);

#endif
