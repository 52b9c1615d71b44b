/* test_format_shortest.c — gd_format_double_shortest against the JSON
 * writer's definition, done the slow way: the first of snprintf's %.15g,
 * %.16g, %.17g whose strtod gives back x's bits (the 17 always), byte for
 * byte, on
 *   - hand-checked texts where the precision changes the layout (1e+15
 *     at 15 digits, 1234567890123456 fixed at 16, -0, 0.1, 1/3), past
 *     Clinger's range, and a subnormal both of whose 15-digit candidates
 *     read back;
 *   - decimals of 1..17 significant digits at exponents -30..40 (what a
 *     case file holds and what the solver computes), read with strtod;
 *   - 16-digit decimals whose 17-digit text ends in 5 and whose 15-digit
 *     candidates end in 50 (the cases the fast path hands on, or tries
 *     twice);
 *   - powers of ten and of two with both neighbours, the extremes,
 *     subnormals, zeros of both signs;
 *   - random bit patterns and log-uniform values in the solver's ranges.
 * The fast path must decide most of the solver's values (at least 80 %
 * of the log-uniform ones): it is why the function exists.
 *
 *     test_format_shortest [random_count]   (default 1000000)
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_format.h"

static long random_count = 1000000;

typedef struct {
    unsigned long checked, fast;
} tally;

static uint64_t rng_state = UINT64_C(0x2545F4914F6CDD1D);

static uint64_t rng_next(void)
{
    return gd_test_rng_next(&rng_state);
}

static double rng_unit(void)
{
    return gd_test_rng_unit(&rng_state);
}

/* The definition: the first precision of 15, 16, 17 that reads back. */
static void reference(double x, char *out, size_t n)
{
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(out, n, "%.*g", digits, x);
        const double back = strtod(out, NULL);
        if (digits == 17 || memcmp(&back, &x, sizeof x) == 0)
            return;
    }
}

static void check(double x, tally *t)
{
    if (!isfinite(x))
        return;
    char mine[GD_FORMAT_DOUBLE17_MAX + 1 + 8], fast[GD_FORMAT_DOUBLE17_MAX + 1 + 8], ref[64];
    memset(mine, 'X', sizeof mine);
    const size_t len = gd_format_double_shortest(x, mine);
    reference(x, ref, sizeof ref);
    if (strcmp(mine, ref) != 0)
        fail_msg("%a: wrote \"%s\", the definition gives \"%s\"", x, mine, ref);
    if (len != strlen(ref) || mine[GD_FORMAT_DOUBLE17_MAX + 1] != 'X')
        fail_msg("%a: length %zu for \"%s\", or written past the room", x, len, mine);
    const size_t f = gd_format_double_shortest_fast(x, fast);
    if (f > 0) {
        if (f != len || strcmp(fast, ref) != 0)
            fail_msg("%a: fast path wrote \"%s\", the definition gives \"%s\"", x, fast, ref);
        t->fast++;
    }
    t->checked++;
}

static void check_signs(double x, tally *t)
{
    check(x, t);
    check(-x, t);
}

static void test_known_texts(void **state)
{
    (void)state;
    static const struct {
        double x;
        const char *text;
    } known[] = {
        {0.0, "0"},
        {-0.0, "-0"},
        {0.1, "0.1"},
        {1.0 / 3.0, "0.3333333333333333"},
        {2.0 / 3.0, "0.6666666666666666"},
        {1e15, "1e+15"},                        /* E = 15: exponent form at 15 digits */
        {123456789012345.0, "123456789012345"},
        {1234567890123456.0, "1234567890123456"}, /* 16 digits, fixed up to E = 15 */
        {1e-5, "1e-05"},
        {0.0001, "0.0001"},
        {5e-7, "5e-07"},
        {0.1 + 0.2, "0.30000000000000004"},
        {513374699.87055534, "513374699.87055534"},
        {DBL_MAX, "1.7976931348623157e+308"},
        {DBL_MIN, "2.2250738585072014e-308"},
        {DBL_TRUE_MIN, "4.94065645841247e-324"},
        /* Past Clinger's range (|j| > 22), read back by strtod. */
        {1.234e-20, "1.234e-20"},
        {6.02214076e+40, "6.02214076e+40"},
        /* A subnormal whose 15-digit candidates ...35 and ...36 both read
         * back: %.15g's is ...36, so the first that reads back is not it
         * (why the strtod path leaves subnormals to snprintf). */
        {-0x0.00626168c7956p-1022, "-3.34020828241136e-311"},
    };
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) {
        char buf[GD_FORMAT_DOUBLE17_MAX + 1], ref[64];
        gd_format_double_shortest(known[i].x, buf);
        reference(known[i].x, ref, sizeof ref);
        if (strcmp(ref, known[i].text) != 0)   /* the table itself, against glibc */
            fail_msg("%a: the definition gives \"%s\", the table \"%s\"", known[i].x, ref,
                     known[i].text);
        assert_string_equal(buf, known[i].text);
    }
}

/* Decimals of 1..17 significant digits at exponents -30..40, as strtod
 * reads them: a case file's values and short computed ones. */
static void test_decimals(void **state)
{
    (void)state;
    tally t = {0};
    for (int digits = 1; digits <= 17; digits++)
        for (int e = -30; e <= 40; e++)
            for (int k = 0; k < 60; k++) {
                uint64_t m = rng_next() % UINT64_C(100000000000000000);
                /* d.ddd...e: a first digit 1..9, then digits - 1 of m's */
                char text[64], md[32];
                snprintf(md, sizeof md, "%017llu", (unsigned long long)m);
                md[0] = (char)('1' + m % 9);
                snprintf(text, sizeof text, "%c.%.*se%d", md[0], digits - 1, md + 1, e);
                check_signs(strtod(text, NULL), &t);
            }
    print_message("decimals: %lu checked, %lu by the fast path\n", t.checked, t.fast);
    assert_true(t.checked > 0);
}

/* The cases the fast path must not guess: %.17g's digits ending in 5
 * (where %.16g depends on which side of them x lies) and in 50 (two
 * 15-digit candidates). Built as 17-digit decimals that end so, and the
 * doubles on either side of them. */
static void test_boundaries(void **state)
{
    (void)state;
    tally t = {0};
    for (int k = 0; k < 20000; k++) {
        const uint64_t head = UINT64_C(1000000000000000) + rng_next() % UINT64_C(9000000000000000);
        const int e = (int)(rng_next() % 40) - 15;
        char text[64];
        snprintf(text, sizeof text, "%llu%se%d", (unsigned long long)head,
                 k % 2 ? "5" : "50", e - (k % 2 ? 16 : 17) + 1);
        const double x = strtod(text, NULL);
        check_signs(x, &t);
        check_signs(nextafter(x, 0.0), &t);
        check_signs(nextafter(x, INFINITY), &t);
    }
    print_message("boundaries: %lu checked, %lu by the fast path\n", t.checked, t.fast);
}

static void test_powers_and_extremes(void **state)
{
    (void)state;
    tally t = {0};
    for (int e = -323; e <= 308; e++) {
        char text[32];
        snprintf(text, sizeof text, "1e%d", e);
        const double x = strtod(text, NULL);
        check_signs(x, &t);
        check_signs(nextafter(x, 0.0), &t);
        check_signs(nextafter(x, INFINITY), &t);
    }
    for (int e = -1074; e <= 1023; e++) {
        const double x = ldexp(1.0, e);
        check_signs(x, &t);
        check_signs(nextafter(x, 0.0), &t);
        check_signs(nextafter(x, INFINITY), &t);
    }
    check_signs(DBL_MAX, &t);
    check_signs(0.0, &t);
    for (uint64_t m = 1; m < (UINT64_C(1) << 52); m = m * 3 + 1) {
        double x;
        memcpy(&x, &m, sizeof x);
        check_signs(x, &t);
    }
    print_message("powers and extremes: %lu checked\n", t.checked);
}

static void test_random(void **state)
{
    (void)state;
    tally bits = {0}, ranges = {0};
    for (long i = 0; i < random_count / 2; i++) {
        const uint64_t u = rng_next();
        double x;
        memcpy(&x, &u, sizeof x);
        check(x, &bits);
    }
    static const double range[][2] = {{1e-9, 1e-3}, {1e-8, 1e-4}, {1e2, 1e9}, {1e-3, 1e4}};
    for (long i = 0; i < random_count - random_count / 2; i++) {
        const double *r = range[i % 4];
        const double x = r[0] * pow(r[1] / r[0], rng_unit());
        check(i % 8 < 4 ? x : -x, &ranges);
    }
    const double share = (double)ranges.fast / (double)ranges.checked;
    print_message("random: %lu bit patterns (%lu by the fast path), %lu in the solver's ranges"
                  " (%.1f %% by the fast path)\n",
                  bits.checked, bits.fast, ranges.checked, 100.0 * share);
    assert_true(share >= 0.8);
}

int main(int argc, char **argv)
{
    if (argc > 1)
        random_count = atol(argv[1]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_texts),
        cmocka_unit_test(test_decimals),
        cmocka_unit_test(test_boundaries),
        cmocka_unit_test(test_powers_and_extremes),
        cmocka_unit_test(test_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
