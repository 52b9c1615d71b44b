/* gd_bench_batch.h — the batched RK4's rows of gd_bench (gd_bench_batch.c). */
#ifndef GD_BENCH_BATCH_H
#define GD_BENCH_BATCH_H

/* Prints the rows; casefile is the study's base (its studies replaced by a
 * 20-case torque study). Returns 1 on success, 0 (a message on stderr) on
 * failure. ratio4 (may be NULL): the scalar / 4-lane CPU time ratio of the
 * cases without excitation. */
int gd_bench_batch_rows(double t_end, const char *casefile, double *ratio4);

/* casefile without its studies, plus a torque study of 20 values (50 to
 * 240 N m), into the file ini: the 20-case study of gd_bench's rows.
 * Returns 1 on success, 0 (a message on stderr) on failure. */
int gd_bench_write_study20(const char *casefile, const char *ini);

/* The same with the count values of that study from the first-th on
 * (0-based): a part of it, run by a process of its own. */
int gd_bench_write_study_part(const char *casefile, const char *ini, int first, int count);

#endif
