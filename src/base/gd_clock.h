/* gd_clock.h — the wall clock every timing in geardyn reads (solve times,
 * the benchmarks, the report's provenance): monotonic, in seconds. */
#ifndef GD_CLOCK_H
#define GD_CLOCK_H

double gd_clock_seconds(void);

#endif
