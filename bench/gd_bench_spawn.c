/* gd_bench_spawn.c — runs one command for gd_bench and reports what it
 * cost: gd_bench_spawn FD EXE ARG... forks, runs EXE ARG... with stdout
 * and stderr on /dev/null, and writes to file descriptor FD one line
 * "WALL_S CPU_S MAXRSS_KIB": the wall time from fork to its exit, its user
 * + system CPU time and its peak resident set (wait4). Exits 0 when the
 * command exited 0, else 1.
 *
 * Why a program of its own between gd_bench and the command: Linux keeps
 * a process's peak RSS across exec, and a forked child starts with its
 * parent's resident pages, so a command forked straight from gd_bench
 * reports at least gd_bench's own peak (tens of MiB once it has run its
 * solves) as its own. This process is small when it forks (libc alone),
 * so the figure is the command's.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* wait4 */

#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: gd_bench_spawn FD EXE [ARG...]\n");
        return 2;
    }
    FILE *out = fdopen(atoi(argv[1]), "w");
    if (out == NULL)
        return 1;
    const double t0 = now_s();
    const pid_t pid = fork();
    if (pid < 0)
        return 1;
    if (pid == 0) {
        fclose(out);
        if (freopen("/dev/null", "w", stdout) == NULL || freopen("/dev/null", "w", stderr) == NULL)
            _exit(127);
        execv(argv[2], argv + 2);
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid)
        return 1;
    const double wall = now_s() - t0;
    const double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec
                       + (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    fprintf(out, "%.6f %.6f %ld\n", wall, cpu, ru.ru_maxrss);
    if (fclose(out) != 0)
        return 1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}
