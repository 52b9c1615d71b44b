/* test_format.c — gd_format_double17 against glibc's snprintf("%.17g"),
 * byte for byte, and against things that do not depend on glibc's float
 * printer at all:
 *   - hand-checked texts for the layout rules (0, -0, 0.1, 1/3, 1e+22,
 *     1.0000000000000001e-05, 0.0001, the extremes, ties to even);
 *   - every integer-valued double below 1e17 prints as its integer (PRIu64);
 *   - every text reads back (strtod) to the same bits and is at most
 *     GD_FORMAT_DOUBLE17_MAX characters, the returned length its strlen;
 *   - exact 17-digit ties, built as n 2^-j with n 5^j of 18 digits, round
 *     to even and are decided by the fast path itself (the proof in
 *     gd_format.c says all ties fall where the table is exact);
 *   - the fallback (the fast path's "cannot decide") is taken less often
 *     than 1 in 10^6 on random values (no value of these sweeps takes it),
 *     and gives snprintf's text (checked directly);
 *   - every layout with 1..17 significant digits at every exponent;
 *   - rows of 1..13 numbers (gd_format_doubles17_room) as snprintf's texts
 *     joined by commas, nothing written past the room, on each digits
 *     path (SSE2 and AVX2, forced with gd_format_set_path; AVX2 where the
 *     CPU has it, and then it must be the default);
 *   - per path, random_count / 2 numbers in rows of 1..40 (every remainder of
 *     the four-at-once pass, rows over several chunks): random bits,
 *     subnormals, powers of ten, integers, zeros of both signs, ties, the
 *     solver's ranges, each against snprintf.
 * Sweeps: powers of ten 1e-320..1e308 and powers of two 2^-1074..2^1023
 * with both neighbours and both signs, subnormals, and random doubles:
 * raw bit patterns over all exponents and log-uniform values in the
 * ranges the solver prints (1e-9..1e-3 m, 1e-8..1e-4 rad, 1e2..1e9 N/m).
 *
 *     test_format [random_count]   (default 1000000; CTest also runs 10^7)
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <float.h>
#include <stdbool.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_format.h"

static long random_count = 1000000;

/* Counts over one test. */
typedef struct {
    unsigned long checked, fallbacks;
} tally;

static uint64_t rng_state = UINT64_C(0x9E3779B97F4A7C15);

static uint64_t rng_next(void)
{
    return gd_test_rng_next(&rng_state);
}

static double rng_unit(void)
{
    return gd_test_rng_unit(&rng_state);
}

static double from_bits(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* Asserts gd_format_double17(x) == snprintf("%.17g", x), the length, the
 * strtod round trip; counts whether the fast path decided. */
static void check(double x, tally *t)
{
    if (!isfinite(x))
        return;
    char mine[GD_FORMAT_DOUBLE17_MAX + 1 + 8];
    char ref[64];
    memset(mine, 'X', sizeof mine);
    const size_t fast = gd_format_double17_fast(x, mine);
    if (fast == 0)
        t->fallbacks++;
    else if (fast != strlen(mine))
        fail_msg("%a: fast path returned %zu for \"%s\"", x, fast, mine);
    memset(mine, 'X', sizeof mine);
    const size_t len = gd_format_double17(x, mine);
    snprintf(ref, sizeof ref, "%.17g", x);
    if (strcmp(mine, ref) != 0)
        fail_msg("%a: wrote \"%s\", snprintf writes \"%s\"", x, mine, ref);
    if (len != strlen(ref) || len > GD_FORMAT_DOUBLE17_MAX)
        fail_msg("%a: returned length %zu for \"%s\"", x, len, mine);
    if (mine[GD_FORMAT_DOUBLE17_MAX + 1] != 'X')
        fail_msg("%a: wrote past GD_FORMAT_DOUBLE17_MAX + 1 bytes", x);
    char room[GD_FORMAT_DOUBLE17_ROOM + 8];
    memset(room, 'X', sizeof room);
    if (gd_format_double17_room(x, room) != len || strcmp(room, ref) != 0)
        fail_msg("%a: gd_format_double17_room wrote \"%s\", snprintf writes \"%s\"", x, room,
                 ref);
    if (room[GD_FORMAT_DOUBLE17_ROOM] != 'X')
        fail_msg("%a: gd_format_double17_room wrote past GD_FORMAT_DOUBLE17_ROOM bytes", x);
    double back = strtod(mine, NULL);
    if (memcmp(&back, &x, sizeof x) != 0)
        fail_msg("%a: \"%s\" reads back as %a", x, mine, back);
    t->checked++;
}

static void check_around(double x, tally *t)
{
    const double near[3] = {x, nextafter(x, 0.0), nextafter(x, INFINITY)};
    for (int i = 0; i < 3; i++) {
        check(near[i], t);
        check(-near[i], t);
    }
}

/* --------------------------------------------------------------- tests */

/* The layout rules, against texts checked by hand from the exact values. */
static void test_known_texts(void **state)
{
    (void)state;
    static const struct {
        double x;
        const char *text;
    } cases[] = {
        {0.0, "0"},
        {-0.0, "-0"},
        {1.0, "1"},
        {-2.5, "-2.5"},
        {0.1, "0.10000000000000001"},
        {1.0 / 3.0, "0.33333333333333331"},
        {0.0001, "0.0001"},                          /* E = -4: still fixed */
        {1e-5, "1.0000000000000001e-05"},            /* E = -5: exponent form */
        {1e22, "1e+22"},
        {1e23, "9.9999999999999992e+22"},
        {1e16, "10000000000000000"},                 /* E = 16: fixed */
        {1e17, "1e+17"},                             /* E = 17: exponent form */
        {123456789012345680.0, "1.2345678901234568e+17"},
        {9007199254740993.0, "9007199254740992"},    /* 2^53 + 1 is not a double */
        {DBL_MIN, "2.2250738585072014e-308"},
        {DBL_TRUE_MIN, "4.9406564584124654e-324"},
        {DBL_MAX, "1.7976931348623157e+308"},
        {-DBL_MAX, "-1.7976931348623157e+308"},
        {1e100, "1e+100"},                           /* 1.00000000000000001590e+100 */
        {-1e-100, "-1e-100"},                        /* 1.00000000000000001999e-100 */
        {0.3, "0.29999999999999999"},
        {1.5e-7, "1.4999999999999999e-07"},
        /* Exact ties at the 17th digit, to even: */
        {0x1p-25, "2.9802322387695312e-08"},         /* 2.98023223876953125e-08 */
        {0x1p49 + 0.125, "562949953421312.12"},      /* ...312.125 */
        {0x1p51 - 0.25, "2251799813685247.8"},       /* ...247.75: 7 is odd */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *want = cases[i].text;
        char buf[GD_FORMAT_DOUBLE17_MAX + 1];
        size_t len = gd_format_double17(cases[i].x, buf);
        if (strcmp(buf, want) != 0 || len != strlen(want))
            fail_msg("%a: wrote \"%s\" (%zu), want \"%s\"", cases[i].x, buf, len, want);
        char ref[64];
        snprintf(ref, sizeof ref, "%.17g", cases[i].x);
        assert_string_equal(ref, want);              /* the hand check itself */
    }
}

/* Integer-valued doubles below 1e17 print as the integer: checked against
 * the integer printer, which shares no code with the float one. */
static void test_integers(void **state)
{
    (void)state;
    tally t = {0};
    char buf[GD_FORMAT_DOUBLE17_MAX + 1], want[32];
    for (uint64_t n = 0; n <= 100000; n++) {
        gd_format_double17((double)n, buf);
        snprintf(want, sizeof want, "%" PRIu64, n);
        assert_string_equal(buf, want);
    }
    for (int i = 0; i < 200000; i++) {
        /* Random integers up to 1e17 that are doubles: below 2^53 every one,
         * above it the multiples of 2^(e-52). */
        uint64_t n = rng_next() % UINT64_C(100000000000000000);
        double x = (double)n;
        uint64_t exact = (uint64_t)x;
        if (x >= 1e17)
            continue;
        gd_format_double17(x, buf);
        snprintf(want, sizeof want, "%" PRIu64, exact);
        assert_string_equal(buf, want);
        check(x, &t);
    }
    for (uint64_t n = (UINT64_C(1) << 53) - 1000; n <= (UINT64_C(1) << 53) + 1000; n++)
        check((double)n, &t);
    for (int e = 53; e < 64; e++)
        check_around(ldexp(1.0, e), &t);
    assert_int_equal(t.fallbacks, 0);
}

static void test_powers_of_ten(void **state)
{
    (void)state;
    tally t = {0};
    for (int e = -320; e <= 308; e++) {
        char text[16];
        snprintf(text, sizeof text, "1e%d", e);
        check_around(strtod(text, NULL), &t);
    }
    /* Every power of ten's neighbourhood is a near-miss of the exponent
     * (the binade's threshold, gd_format.c); the exact E leaves none of
     * them to snprintf, 1e17..1e22 (exact doubles, inexact 10^k entries)
     * included. */
    print_message("powers of ten: %lu values, %lu left to snprintf\n", t.checked, t.fallbacks);
    assert_int_equal(t.fallbacks, 0);
    char buf[GD_FORMAT_DOUBLE17_MAX + 1];
    assert_int_equal(gd_format_double17_fast(1e17, buf), 5);
    assert_string_equal(buf, "1e+17");
}

/* The fallback alone (snprintf, the point made '.') writes snprintf's
 * text: no double is known to reach it through gd_format_double17, so it
 * is checked directly. */
static void test_fallback(void **state)
{
    (void)state;
    static const double xs[] = {0.0, -0.0, 1e17, 1e22, 0x1p-25, -0.1, 1e-5, DBL_TRUE_MIN,
                                -DBL_MAX, 562949953421312.125, 609855454.74462068};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        char ref[64], buf[GD_FORMAT_DOUBLE17_MAX + 1];
        snprintf(ref, sizeof ref, "%.17g", xs[i]);
        assert_int_equal(gd_format_double17_fallback(xs[i], buf), strlen(ref));
        assert_string_equal(buf, ref);
    }
}

static void test_powers_of_two_and_subnormals(void **state)
{
    (void)state;
    tally t = {0};
    for (int e = -1074; e <= 1023; e++)
        check_around(ldexp(1.0, e), &t);
    check_around(DBL_MIN, &t);
    check_around(DBL_TRUE_MIN, &t);
    check_around(DBL_MAX, &t);
    for (int i = 0; i < 200000; i++)
        check(from_bits(rng_next() & ((UINT64_C(1) << 52) - 1)), &t); /* subnormals */
    for (uint64_t u = 1; u < 5000; u++)
        check(from_bits(u), &t);                                    /* the smallest */
    assert_int_equal(t.fallbacks, 0);
}

/* n 2^-j with n odd and n 5^j of exactly 18 digits ends in ...5 at the 18th
 * digit: an exact tie at 17 digits. Only j <= 25 gives such values. */
static void test_ties(void **state)
{
    (void)state;
    tally t = {0};
    unsigned long ties = 0;
    for (int j = 1; j <= 25; j++) {
        double p5 = pow(5.0, j);
        double lo = ceil(1e17 / p5), hi = floor(1e18 / p5);
        if (hi > 0x1p53)
            hi = 0x1p53;
        if (lo > hi)
            continue;
        for (int i = 0; i < 400; i++) {
            uint64_t n = (uint64_t)(lo + floor(rng_unit() * (hi - lo)));
            n |= 1u;
            double x = ldexp((double)n, -j);
            /* Independent of %.17g: the exact expansion has 18 digits ending in 5. */
            char exact[64];
            snprintf(exact, sizeof exact, "%.24e", x);
            if (exact[18] != '5' || strspn(exact + 19, "0") != 7)
                continue;                          /* n 5^j had 17 or 19 digits */
            ties++;
            size_t before = t.fallbacks;
            check(x, &t);
            check(-x, &t);
            assert_int_equal(t.fallbacks, before);  /* decided by the fast path */
            /* To even: the 17th digit of the text is even. */
            char buf[GD_FORMAT_DOUBLE17_MAX + 1];
            gd_format_double17(x, buf);
            char *e = strchr(buf, 'e');
            size_t ndig = e != NULL ? (size_t)(e - buf) : strlen(buf);
            char last = buf[ndig - 1];
            int digit17 = exact[17] - '0';
            bool rounded_up = (digit17 % 2) == 1;
            int want = rounded_up ? (digit17 + 1) % 10 : digit17;
            if (want != 0 && last - '0' != want)
                fail_msg("%a (%s): \"%s\" does not round the tie to even", x, exact, buf);
        }
    }
    print_message("ties: %lu exact 17-digit ties checked\n", ties);
    assert_true(ties >= 1000);
}

/* Every layout with every count of significant digits: texts of n = 1..17
 * random digits (the last not 0) at exponents -330..310, read by strtod,
 * so the point falls at every place of the fixed layouts (E = -4..16) and
 * the trailing zeros of the 17 digits run from 0 to 16 in each. */
static void test_digit_counts(void **state)
{
    (void)state;
    tally t = {0};
    for (int e = -330; e <= 310; e++)
        for (int n = 1; n <= 17; n++)
            for (int rep = 0; rep < (e >= -6 && e <= 18 ? 40 : 2); rep++) {
                char text[48];
                int len = 0;
                text[len++] = (char)('1' + rng_next() % 9);
                text[len++] = '.';
                for (int i = 1; i < n; i++)
                    text[len++] = (char)('0' + (i == n - 1 ? 1 + rng_next() % 9 : rng_next() % 10));
                snprintf(text + len, sizeof text - (size_t)len, "e%d", e);
                check(strtod(text, NULL), &t);
                check(-strtod(text, NULL), &t);
            }
    print_message("digit counts: %lu values, %lu left to snprintf\n", t.checked, t.fallbacks);
    assert_true(t.checked >= 50000);
    assert_int_equal(t.fallbacks, 0);
}

/* gd_format_doubles17_room, the row writer's call: n = 1..13 numbers of
 * every kind (random bits, the solver's ranges, zeros, powers of ten,
 * ties) joined by commas, against snprintf's texts joined the same way,
 * and nothing written past GD_FORMAT_DOUBLES17_ROOM(n). */
static void rows_on_path(gd_format_path path)
{
    assert_int_equal(gd_format_set_path(path), path);
    enum { MAX_N = 13 };
    for (int rep = 0; rep < 20000; rep++) {
        const size_t n = 1 + (size_t)(rep % MAX_N);
        double x[MAX_N];
        char want[MAX_N * 32] = "";
        size_t want_len = 0;
        for (size_t i = 0; i < n; i++) {
            const uint64_t kind = rng_next() % 6;
            double v = kind == 0   ? from_bits(rng_next())
                       : kind == 1 ? 1e-9 * pow(1e12, rng_unit())
                       : kind == 2 ? 0.0
                       : kind == 3 ? pow(10.0, (double)(int)(rng_next() % 40) - 20.0)
                       : kind == 4 ? ldexp((double)(rng_next() >> 40 | 1u), -25)
                                   : (double)(rng_next() % 1000000);
            if (!isfinite(v))
                v = 1.5;
            x[i] = rng_next() % 2 ? -v : v;
            want_len += (size_t)snprintf(want + want_len, sizeof want - want_len, "%s%.17g",
                                         i > 0 ? "," : "", x[i]);
        }
        char buf[GD_FORMAT_DOUBLES17_ROOM(MAX_N) + 8];
        memset(buf, 'X', sizeof buf);
        const size_t len = gd_format_doubles17_room(x, n, buf);
        if (len != want_len || strcmp(buf, want) != 0)
            fail_msg("row of %zu: wrote \"%s\" (%zu), snprintf writes \"%s\"", n, buf, len, want);
        for (size_t i = GD_FORMAT_DOUBLES17_ROOM(n); i < sizeof buf; i++)
            if (buf[i] != 'X')
                fail_msg("row of %zu: wrote past GD_FORMAT_DOUBLES17_ROOM(n) bytes", n);
    }
    gd_format_set_path(GD_FORMAT_PATH_AUTO);
}

/* Whether this CPU and OS run AVX2, asked apart from gd_format.c. */
static bool cpu_has_avx2(void)
{
#if defined(__x86_64__) && defined(__GNUC__)
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
#else
    return false;
#endif
}

/* The paths that this machine can run: both on the x86-64 CPUs geardyn is
 * measured on (README, Speed). */
static int paths(gd_format_path out[2])
{
    int n = 0;
    out[n++] = GD_FORMAT_PATH_BASE;
    if (cpu_has_avx2())
        out[n++] = GD_FORMAT_PATH_AVX2;
    return n;
}

static void test_paths(void **state)
{
    (void)state;
    const gd_format_path want = cpu_has_avx2() ? GD_FORMAT_PATH_AVX2 : GD_FORMAT_PATH_BASE;
    assert_int_equal(gd_format_path_in_use(), want);             /* the first use's choice */
    assert_int_equal(gd_format_set_path(GD_FORMAT_PATH_BASE), GD_FORMAT_PATH_BASE);
    assert_int_equal(gd_format_path_in_use(), GD_FORMAT_PATH_BASE);
    /* AVX2 is refused where it cannot run, and the path stays. */
    assert_int_equal(gd_format_set_path(GD_FORMAT_PATH_AVX2), want);
    assert_int_equal(gd_format_set_path(GD_FORMAT_PATH_AUTO), want);
    print_message("digits path: %s\n", want == GD_FORMAT_PATH_AVX2 ? "AVX2" : "SSE2 only");
}

static void test_rows(void **state)
{
    (void)state;
    gd_format_path p[2];
    const int np = paths(p);
    for (int k = 0; k < np; k++)
        rows_on_path(p[k]);
}

/* One number of a mixed row: every kind the formatter treats apart. */
static double row_value(void)
{
    const uint64_t kind = rng_next() % 10;
    double v;
    switch (kind) {
    case 0: v = from_bits(rng_next()); break;                           /* any bits */
    case 1: v = from_bits(rng_next() & ((UINT64_C(1) << 52) - 1)); break;  /* subnormal */
    case 2: v = pow(10.0, (double)(int)(rng_next() % 640) - 323.0); break; /* 1e-323..1e316 */
    case 3: v = (double)(rng_next() >> (rng_next() % 64)); break;          /* integers */
    case 4: v = 0.0; break;                                              /* 0 and -0 */
    case 5: v = ldexp((double)(rng_next() >> 40 | 1u), -25); break;      /* ties, ... */
    case 6: v = 1e-9 * pow(1e6, rng_unit()); break;                      /* m */
    case 7: v = 1e2 * pow(1e7, rng_unit()); break;                       /* N/m, N */
    case 8: v = 1e-8 * pow(1e4, rng_unit()); break;                      /* rad */
    default: v = (double)(rng_next() % 100000) * 5.5803571428571427e-05; break; /* t_s */
    }
    if (!isfinite(v))
        v = DBL_MAX;
    return rng_next() % 2 ? -v : v;
}

/* random_count / 2 numbers a path (10^6 over both paths by default, 10^7
 * in test_format_10M), in rows of 1..40 (every remainder of the
 * four-at-once digits, and rows over the 16-number chunks), each row
 * against snprintf's texts joined by commas; the paths' bytes are the
 * same rows (the generator restarts for each path). */
static void test_rows_random(void **state)
{
    (void)state;
    enum { MAX_N = 40 };
    gd_format_path p[2];
    const int np = paths(p);
    for (int k = 0; k < np; k++) {
        assert_int_equal(gd_format_set_path(p[k]), p[k]);
        rng_state = UINT64_C(0x243F6A8885A308D3);
        unsigned long numbers = 0, rows = 0;
        while (numbers < (unsigned long)random_count / 2) {
            const size_t n = 1 + (size_t)(rng_next() % MAX_N);
            double x[MAX_N];
            char want[MAX_N * 32];
            size_t want_len = 0;
            for (size_t i = 0; i < n; i++) {
                x[i] = row_value();
                want_len += (size_t)snprintf(want + want_len, sizeof want - want_len,
                                             "%s%.17g", i > 0 ? "," : "", x[i]);
            }
            char buf[GD_FORMAT_DOUBLES17_ROOM(MAX_N) + 8];
            memset(buf, 'X', sizeof buf);
            const size_t len = gd_format_doubles17_room(x, n, buf);
            if (len != want_len || memcmp(buf, want, want_len + 1) != 0)
                fail_msg("%s, row of %zu: wrote \"%s\" (%zu), snprintf writes \"%s\"",
                         p[k] == GD_FORMAT_PATH_AVX2 ? "AVX2" : "SSE2", n, buf, len, want);
            if (buf[GD_FORMAT_DOUBLES17_ROOM(n)] != 'X')
                fail_msg("row of %zu: wrote past GD_FORMAT_DOUBLES17_ROOM(n) bytes", n);
            numbers += n;
            rows++;
        }
        print_message("%s: %lu numbers in %lu rows as snprintf writes them\n",
                      p[k] == GD_FORMAT_PATH_AVX2 ? "AVX2" : "SSE2", numbers, rows);
        assert_true(numbers >= (unsigned long)random_count / 2);
    }
    gd_format_set_path(GD_FORMAT_PATH_AUTO);
}

static void test_random(void **state)
{
    (void)state;
    tally bits = {0}, ranges = {0};
    const long n_bits = random_count / 2;
    for (long i = 0; i < n_bits; i++)
        check(from_bits(rng_next()), &bits);
    /* Log-uniform over the solver's ranges, both signs. */
    static const double range[][2] = {{1e-9, 1e-3}, {1e-8, 1e-4}, {1e2, 1e9}, {1e-3, 1e4}};
    const long n_ranges = random_count - n_bits;
    for (long i = 0; i < n_ranges; i++) {
        const double *r = range[i % 4];
        double x = r[0] * pow(r[1] / r[0], rng_unit());
        check(i % 8 < 4 ? x : -x, &ranges);
    }
    const double rate = (double)(bits.fallbacks + ranges.fallbacks) /
                        (double)(bits.checked + ranges.checked);
    print_message("random: %lu bit patterns (%lu left to snprintf), %lu in the solver's ranges"
                  " (%lu left to snprintf): fallback rate %.3g\n",
                  bits.checked, bits.fallbacks, ranges.checked, ranges.fallbacks, rate);
    assert_true(bits.checked + ranges.checked >= (unsigned long)random_count * 9 / 10);
    assert_true(rate < 1e-6);
}

int main(int argc, char **argv)
{
    if (argc > 1)
        random_count = atol(argv[1]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_texts),
        cmocka_unit_test(test_integers),
        cmocka_unit_test(test_powers_of_ten),
        cmocka_unit_test(test_fallback),
        cmocka_unit_test(test_powers_of_two_and_subnormals),
        cmocka_unit_test(test_ties),
        cmocka_unit_test(test_digit_counts),
        cmocka_unit_test(test_paths),
        cmocka_unit_test(test_rows),
        cmocka_unit_test(test_rows_random),
        cmocka_unit_test(test_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
