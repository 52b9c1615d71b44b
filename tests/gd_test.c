/* gd_test.c — the float and duration assertions, the clock and the file
 * helpers of gd_test.h. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void gd_assert_rel_at(double actual, double expected, double rtol, const char *expr,
                      const char *file, int line)
{
    int ok;
    if (isnan(actual) || isnan(expected))
        ok = 0;
    else if (isinf(actual) || isinf(expected))
        ok = actual == expected;
    else
        ok = fabs(actual - expected) <= rtol * fabs(expected);
    if (!ok) {
        print_error("%s = %.17g, expected %.17g within relative %.3g (error %.3g)\n", expr,
                    actual, expected, rtol,
                    expected != 0.0 ? fabs(actual - expected) / fabs(expected) : fabs(actual));
        _fail(file, line);
    }
}

void gd_assert_abs_at(double actual, double expected, double atol, const char *expr,
                      const char *file, int line)
{
    if (!(fabs(actual - expected) <= atol)) {
        print_error("%s = %.17g, expected %.17g within absolute %.3g\n", expr, actual,
                    expected, atol);
        _fail(file, line);
    }
}

void gd_assert_seconds_at(double seconds, double outer_s, const char *expr, const char *file,
                          int line)
{
    /* 1 us of slack: two readings of the same clock rounded to double. */
    if (!(isfinite(seconds) && seconds >= 0.0 && seconds <= outer_s + 1e-6)) {
        print_error("%s = %.9g s, expected finite, >= 0 and <= %.9g s\n", expr, seconds,
                    outer_s);
        _fail(file, line);
    }
}

double gd_test_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

char *gd_test_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    long n = ftell(f);
    assert_true(n >= 0);
    assert_int_equal(fseek(f, 0, SEEK_SET), 0);
    char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    if (len != NULL)
        *len = (size_t)n;
    return buf;
}

int gd_test_remove_dir(const char *dir)
{
    char cmd[4200];
    int w = snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (w < 0 || (size_t)w >= sizeof cmd || system(cmd) != 0) {
        fprintf(stderr, "could not remove %s\n", dir);
        return -1;
    }
    return 0;
}

bool gd_test_same_file(const char *a, const char *b)
{
    size_t na = 0, nb = 0;
    char *x = gd_test_read_file(a, &na), *y = gd_test_read_file(b, &nb);
    bool same = x != NULL && y != NULL && na == nb && memcmp(x, y, na) == 0;
    free(x);
    free(y);
    return same;
}

void gd_test_assert_same_file(const char *a, const char *b)
{
    size_t na, nb;
    char *x = gd_test_read_file(a, &na), *y = gd_test_read_file(b, &nb);
    assert_non_null(x);
    assert_non_null(y);
    assert_int_equal(na, nb);
    assert_memory_equal(x, y, na);
    free(x);
    free(y);
}

void gd_test_assert_same_case_files(const char *dir_a, const char *dir_b, const char *id)
{
    static const char *const files[] = {"params.json", "response.csv", "summary.json",
                                        "spectrum.csv", "modes.json"};
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        char a[4200], b[4200];
        snprintf(a, sizeof a, "%s/%s/%s", dir_a, id, files[f]);
        snprintf(b, sizeof b, "%s/%s/%s", dir_b, id, files[f]);
        gd_test_assert_same_file(a, b);
    }
}

int gd_test_write_short_case(FILE *out, const char *src, const char *t_end_s,
                             const char *t_steady_s)
{
    FILE *in = fopen(src, "r");
    if (in == NULL)
        return -1;
    char line[512];
    while (fgets(line, sizeof line, in) != NULL) {
        if (strncmp(line, "[study", 6) == 0)
            break;
        if (strncmp(line, "t_end_s", 7) == 0)
            fprintf(out, "t_end_s = %s\n", t_end_s);
        else if (strncmp(line, "t_steady_s", 10) == 0)
            fprintf(out, "t_steady_s = %s\n", t_steady_s);
        else
            fputs(line, out);
    }
    int bad = ferror(in);
    fclose(in);
    return bad ? -1 : 0;
}

void gd_test_write_edited_case(const char *base, const char *dir, const char *name,
                               const char *edit_old, const char *edit_new, const char *extra,
                               char *path, size_t cap)
{
    char *text = gd_test_read_file(base, NULL);
    assert_non_null(text);
    snprintf(path, cap, "%s/%s.ini", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    const char *at = edit_old != NULL ? strstr(text, edit_old) : NULL;
    if (edit_old != NULL)
        assert_non_null(at);
    if (at != NULL) {
        fwrite(text, 1, (size_t)(at - text), f);
        fputs(edit_new, f);
        fputs(at + strlen(edit_old), f);
    } else {
        fputs(text, f);
    }
    fputs(extra, f);
    fclose(f);
    free(text);
}

void gd_test_replace(char **text, const char *from, const char *to)
{
    char *p = strstr(*text, from);
    assert_non_null(p);
    size_t a = (size_t)(p - *text), lf = strlen(from), lt = strlen(to), n = strlen(*text);
    char *r = malloc(n - lf + lt + 1);
    assert_non_null(r);
    memcpy(r, *text, a);
    memcpy(r + a, to, lt);
    memcpy(r + a + lt, p + lf, n - a - lf + 1);
    free(*text);
    *text = r;
}

uint64_t gd_test_rng_next(uint64_t *state)
{
    uint64_t x = *state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *state = x;
    return x * UINT64_C(0x2545F4914F6CDD1D);
}

double gd_test_rng_unit(uint64_t *state)
{
    return (double)(gd_test_rng_next(state) >> 11) * 0x1p-53;
}
