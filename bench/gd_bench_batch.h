/* gd_bench_batch.h — the batched RK4's rows of gd_bench (gd_bench_batch.c). */
#ifndef GD_BENCH_BATCH_H
#define GD_BENCH_BATCH_H

/* Prints the rows; casefile is the study's base (its studies replaced by a
 * 20-case torque study). Returns 1 on success, 0 (a message on stderr) on
 * failure. ratio4 (may be NULL): the scalar / 4-lane CPU time ratio of the
 * cases without excitation. */
int gd_bench_batch_rows(double t_end, const char *casefile, double *ratio4);

#endif
