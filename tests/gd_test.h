/* gd_test.h — what every geardyn test shares: cmocka, a relative float
 * assertion (cmocka 1.1.5 has only absolute-epsilon ones), and the file
 * helpers of the tests that write files. */
#ifndef GD_TEST_H
#define GD_TEST_H

#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

/* Fails unless |actual - expected| <= rtol |expected| (NaN and Inf never
 * pass unless both are the same infinity); prints both with %.17g. */
void gd_assert_rel_at(double actual, double expected, double rtol, const char *expr,
                      const char *file, int line);
/* Fails unless |actual - expected| <= atol. */
void gd_assert_abs_at(double actual, double expected, double atol, const char *expr,
                      const char *file, int line);

#define gd_assert_rel(actual, expected, rtol) \
    gd_assert_rel_at((actual), (expected), (rtol), #actual, __FILE__, __LINE__)
#define gd_assert_abs(actual, expected, atol) \
    gd_assert_abs_at((actual), (expected), (atol), #actual, __FILE__, __LINE__)

/* Fails unless a recorded duration is finite, non-negative and at most
 * outer_s: the wall time the test measured around the call that recorded
 * it, or the recorded total the duration is a part of. (A duration in the
 * wrong unit, uninitialised, or counted twice fails; "> 0" could not.) */
void gd_assert_seconds_at(double seconds, double outer_s, const char *expr, const char *file,
                          int line);
#define gd_assert_seconds(seconds, outer_s) \
    gd_assert_seconds_at((seconds), (outer_s), #seconds, __FILE__, __LINE__)

/* CLOCK_MONOTONIC in seconds, for the wall times the tests measure. */
double gd_test_now_s(void);

/* The whole file at path, NUL-terminated (caller frees); NULL if it cannot
 * be opened. Fails the test when the file cannot be read in full. *len
 * (when len is not NULL) gets its size in bytes, the NUL not counted. */
char *gd_test_read_file(const char *path, size_t *len);

/* Removes the folder dir and everything in it (rm -rf); 0 on success,
 * -1 (with a line on stderr) otherwise. For the temporary folders tests
 * make with mkdtemp. */
int gd_test_remove_dir(const char *dir);

/* Whether the files a and b both exist and hold the same bytes. */
bool gd_test_same_file(const char *a, const char *b);

/* Fails unless the files a and b both exist and hold the same bytes
 * (cmocka's memory comparison, which prints the first difference). */
void gd_test_assert_same_file(const char *a, const char *b);

/* gd_test_assert_same_file on each of the five files a case folder of
 * the pipeline holds (params.json, response.csv, summary.json,
 * spectrum.csv, modes.json): dir_a/id/ against dir_b/id/. */
void gd_test_assert_same_case_files(const char *dir_a, const char *dir_b, const char *id);

/* Copies the case file src (examples/paper.ini) to out up to its first
 * [study ...] section, with the values of its t_end_s and t_steady_s lines
 * replaced by t_end_s and t_steady_s: the paper's one case, run shorter.
 * 0 on success, -1 when src cannot be read. Does not close out. */
int gd_test_write_short_case(FILE *out, const char *src, const char *t_end_s,
                             const char *t_steady_s);

/* dir/name.ini = the case file base with the first `edit_old` replaced by
 * `edit_new` (edit_old NULL: no edit; when given it must occur) and
 * `extra` appended; its path into path[cap]. Fails the test (cmocka) when
 * a file cannot be read or written. */
void gd_test_write_edited_case(const char *base, const char *dir, const char *name,
                               const char *edit_old, const char *edit_new, const char *extra,
                               char *path, size_t cap);

/* Replaces the first `from` in the malloc'd string *text by `to`
 * (reallocates *text); fails the test (cmocka) when `from` is not there. */
void gd_test_replace(char **text, const char *from, const char *to);

/* xorshift64* (Vigna): enough for test inputs, and the same on every run
 * from the same *state (not 0). The next 64 bits, and a double in [0, 1)
 * from their top 53. */
uint64_t gd_test_rng_next(uint64_t *state);
double gd_test_rng_unit(uint64_t *state);

#endif
