/* test_number.c — gdr_strtod (render/figures/gdr_number.c) against glibc's
 * strtod, which is correctly rounded: the same bits and the same end
 * pointer for
 *   - hand-picked texts: zeros of both signs, forms strtod reads past
 *     ("1e", "1.5e+", "5.", ".5", "0x10", " 1", "inf", "nan"), 19 and 20
 *     significant digits, exponents past the short paths, the extremes;
 *   - exact double midpoints (2^54 + 2, 2^53 + 1 and neighbours) and
 *     17-digit texts around them; 19-digit texts next to midpoints of
 *     doubles of 1e-45..1e-30 and 1e30..1e45;
 *   - random doubles printed %.17g (and %.16g, %.15g, %.6g): raw bit
 *     patterns over all exponents and log-uniform values in the ranges the
 *     solver writes (1e-9..1e-3 m, 1e-8..1e-4 rad, 1e2..1e9 N/m,
 *     1e-3..1e4, and the spectra's amplitudes 1e-25..1e-11), both signs;
 *   - random digit strings not printed from a double (1 to 19 digits, a
 *     point anywhere, exponents -70..70), which land near midpoints as
 *     often as anywhere and so try the short paths' doubt windows.
 * It also asserts that at least 99 % of the solver-range %.17g texts take
 * a short path (not strtod), and that the two-operation path (powers of
 * ten past 10^27) reads some: without them the reader would be correct
 * but no faster.
 *
 *     test_number [random_count]   (default 1000000; CTest also runs 10^7)
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdr_number.h"

static long random_count = 1000000;

static uint64_t rng_state = UINT64_C(0x9E3779B97F4A7C15);

static uint64_t rng_next(void)
{
    return gd_test_rng_next(&rng_state);
}

static double rng_unit(void)
{
    return gd_test_rng_unit(&rng_state);
}

static uint64_t bits_of(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* Asserts gdr_strtod(s) == strtod(s) in bits and end; returns the path. */
static int check(const char *s)
{
    char *e_ref = NULL, *e_got = NULL;
    double ref = strtod(s, &e_ref);
    int path = -1;
    double got = gdr_strtod_path(s, &e_got, &path);
    if (bits_of(ref) != bits_of(got) || e_ref != e_got) {
        print_error("\"%s\": strtod %.17g (end +%td), gdr_strtod %.17g (end +%td, path %d)\n", s,
                    ref, e_ref - s, got, e_got - s, path);
        fail();
    }
    return path;
}

static void test_known_texts(void **state)
{
    (void)state;
    static const char *const texts[] = {
        "0", "-0", "+0", "0.0", "-0.000", "0e5", "-0e-400", "00012", "1", "-1", "0.5", "-0.25",
        "1000", "1e", "1e+", "1.5e-", "1.5e+", "5.", "-5.", ".5", "-.5", ".", "-", "+", "", "e5",
        "0x10", "0X1p3", " 1", "\t2", "inf", "-inf", "nan", "infinity", "1,2", "3\n", "3\r\n",
        "1234567890123456789", "12345678901234567890", "1234567890123456789e-5",
        "0.00000000000000000000000000012345678901234567", "9007199254740992",
        "9007199254740993", "9007199254740993.0", "18014398509481985", "18014398509481986",
        "18014398509481987", "18014398509481990", "1e22", "1e23", "1e-22", "1e-23", "1e27",
        "1e28", "1.2345678901234567e-27", "1.2345678901234567e-28", "1e308", "1.7976931348623157e+308",
        "1.7976931348623159e+308", "1e309", "1e-400", "2.2250738585072014e-308",
        "4.9406564584124654e-324", "1e999999999999", "1e-999999999999", "0.1", "0.2", "0.3",
        "-1.0000000000000001e-05", "2.9999999999999996", "123.456e2", "1E3", "1e+03",
        "0.000123", "7.0000000000000007e-06",
    };
    int short_paths = 0;
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++)
        short_paths += check(texts[i]) != 0;
    /* "0.5", "1000", "1e22", 17-digit texts...: the short paths do read some. */
    assert_true(short_paths >= 30);
    /* NULL end is allowed. */
    assert_true(gdr_strtod("2.5", NULL) == 2.5);
}

/* Exact midpoints between neighbouring doubles, written with 17-19 digits,
 * and the texts one unit in the last digit away. */
static void test_midpoints(void **state)
{
    (void)state;
    char s[64];
    int fallbacks = 0;
    for (int k = 0; k < 2000; k++) {
        /* 2^54 + 2 + 4k: doubles near 2^54 are 4 apart, so these are ties. */
        uint64_t tie = (UINT64_C(1) << 54) + 2 + 4 * (uint64_t)k;
        for (int d = -1; d <= 1; d++) {
            snprintf(s, sizeof s, "%llu", (unsigned long long)(tie + (uint64_t)(int64_t)d));
            fallbacks += check(s) == 0;
            snprintf(s, sizeof s, "%llu.5e-3", (unsigned long long)(tie + (uint64_t)(int64_t)d) / 10);
            check(s);
        }
        /* n/10^k halfway cases scaled down: m * 10^-e with m a tie above. */
        snprintf(s, sizeof s, "0.%llu", (unsigned long long)tie);
        check(s);
    }
    /* Every exact tie 2^54 + 2 + 4k is a long double midpoint: strtod reads it. */
    assert_true(fallbacks >= 2000);
    /* Texts of 19 digits next to a midpoint, at powers of ten past 10^27
     * (the two-operation path): the midpoint of x and its upper neighbour,
     * exact in long double, printed to 19 digits, lies within an extended
     * ulp or so of it, inside the path's doubt window or next to it. */
    int near = 0;
    for (int k = 0; k < 4000; k++) {
        double x = (k % 2 ? 1e-45 : 1e30) * pow(1e15, rng_unit());
        long double mid = 0.5L * ((long double)x + (long double)nextafter(x, INFINITY));
        snprintf(s, sizeof s, "%.18Le", mid);
        near += check(s) == 0;
    }
    assert_true(near >= 1000);
}

typedef struct {
    unsigned long checked, short_path;
} tally;

static void check_value(double x, const char *fmt, tally *t)
{
    char s[64];
    snprintf(s, sizeof s, fmt, x);
    t->short_path += check(s) != 0;
    t->checked++;
}

static void test_random(void **state)
{
    (void)state;
    tally bits = {0}, ranges = {0}, shorter = {0};
    const long n_bits = random_count / 4;
    for (long i = 0; i < n_bits; i++) {
        double x;
        uint64_t u = rng_next();
        memcpy(&x, &u, sizeof x);
        if (isfinite(x))
            check_value(x, "%.17g", &bits);
    }
    static const double range[][2] = {{1e-9, 1e-3}, {1e-8, 1e-4}, {1e2, 1e9}, {1e-3, 1e4},
                                      {1e-25, 1e-11}};
    static const char *const fmts[] = {"%.16g", "%.15g", "%.6g"};
    const long n_ranges = random_count - n_bits;
    for (long i = 0; i < n_ranges; i++) {
        const double *r = range[(i / 8) % 5];
        double x = r[0] * pow(r[1] / r[0], rng_unit());
        if (i % 8 >= 4)
            x = -x;
        if (i % 4 == 3)
            check_value(x, fmts[(i / 4) % 3], &shorter);
        else
            check_value(x, "%.17g", &ranges);
    }
    const double share = (double)ranges.short_path / (double)ranges.checked;
    print_message("random: %lu bit patterns (%lu short), %lu %%.17g in the solver's ranges (%.5f "
                  "short), %lu shorter texts (%lu short)\n",
                  bits.checked, bits.short_path, ranges.checked, share, shorter.checked,
                  shorter.short_path);
    assert_true(bits.checked + ranges.checked + shorter.checked >=
                (unsigned long)random_count * 9 / 10);
    assert_true(share >= 0.99);
}

static void test_digit_strings(void **state)
{
    (void)state;
    unsigned long path_count[4] = {0, 0, 0, 0};
    char s[80];
    for (long i = 0; i < random_count / 4; i++) {
        int digits = 1 + (int)(rng_next() % 19);
        char d[24];
        for (int k = 0; k < digits; k++)
            d[k] = (char)('0' + rng_next() % 10);
        if (d[0] == '0')
            d[0] = '1';
        d[digits] = '\0';
        int point = (int)(rng_next() % (uint64_t)(digits + 1)); /* digits before '.' */
        int e = (int)(rng_next() % 141) - 70;
        snprintf(s, sizeof s, "%s%.*s.%se%d", rng_next() % 2 ? "-" : "", point, d, d + point, e);
        int path = check(s);
        path_count[path]++;
    }
    print_message("digit strings: strtod %lu, paths 1-3 %lu %lu %lu\n", path_count[0],
                  path_count[1], path_count[2], path_count[3]);
    assert_true(path_count[3] >= (unsigned long)random_count / 40);
    assert_true(path_count[2] >= (unsigned long)random_count / 40);
}

int main(int argc, char **argv)
{
    if (argc > 1)
        random_count = atol(argv[1]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_texts),
        cmocka_unit_test(test_midpoints),
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_digit_strings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
