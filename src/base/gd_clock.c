/* gd_clock.c — CLOCK_MONOTONIC in seconds (POSIX: not in C17's <time.h>). */
#define _POSIX_C_SOURCE 200809L

#include "gd_clock.h"

#include <time.h>

double gd_clock_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
