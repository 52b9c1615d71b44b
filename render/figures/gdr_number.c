/* gdr_number.c — gdr_strtod (gdr_number.h): a decimal number read as
 * strtod reads it, faster for the %.17g strings the study writes.
 *
 * The digits go into a uint64 (at most 19 significant digits: 10^19 - 1
 * < 2^64) with a power-of-ten exponent e. Then, in order:
 *   1. mantissa <= 2^53 and |e| <= 22: the mantissa and 10^|e| are both
 *      exact doubles, so one IEEE multiplication or division rounds the
 *      exact value once, which is the correctly rounded result (Clinger,
 *      "How to read floating point numbers accurately", PLDI 1990, the
 *      fast path). Shorter numbers ("0.5", "1000") take it.
 *   2. %.17g gives 17 digits, a mantissa above 2^53, so the first path
 *      misses most of the files' numbers. Where long double is the x87
 *      80-bit format (64-bit significand) and |e| <= 27 (5^27 < 2^64:
 *      10^e is exact), one extended multiplication or division gives x
 *      within half an extended ulp of the exact value v. Rounding x to
 *      double gives v's correctly rounded double unless a double midpoint
 *      lies within half an extended ulp of x; a midpoint is a long double
 *      whose 11 low significand bits are 0x400, and the next long double
 *      to either side of one is a whole extended ulp away, so the only
 *      uncertain case is x itself a midpoint (low bits 0x400). That case
 *      (about one input in 2048) goes to strtod.
 *   3. 27 < |e| <= 54 (the spectra's small amplitudes): two extended
 *      operations, by 10^27 and by 10^(|e| - 27), leave x within 2.01
 *      extended ulps of v; the rounding is right unless a midpoint is
 *      within 3 ulps of x (low bits 0x3FD..0x403), which goes to strtod
 *      (7 in 2048 of arbitrary digit strings; a text printed from a double
 *      lies next to that double, far from a midpoint). An exact midpoint
 *      needs 5^|e| to divide the digits, impossible for 19 digits and
 *      |e| >= 28, so no tie reaches this path undetected either.
 *   4. Anything else goes to strtod.
 * Results of paths 1 to 3 are at least 1e-54 in magnitude and below
 * 2^64 * 10^54, far from overflow and subnormals, so strtod would not
 * set errno on them either.
 *
 * Not here: any locale's decimal point but '.', and hexadecimal floats,
 * inf and nan, which strtod reads (step 3).
 */
#include "gdr_number.h"

#include <float.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const double pow10_d[23] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
};

/* Path 2 needs the 64-bit significand and operations carried out in the
 * type's own precision (x87 precision control "extended", the Linux
 * default). */
#if LDBL_MANT_DIG == 64 && (defined(__x86_64__) || defined(__i386__))
#define GDR_NUMBER_EXTENDED 1
static const long double pow10_ld[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L,
};
#else
#define GDR_NUMBER_EXTENDED 0
#endif

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

double gdr_strtod_path(const char *s, char **end, int *path)
{
    *path = 0;
    const char *p = s;
    bool neg = false;
    if (*p == '-' || *p == '+')
        neg = *p++ == '-';
    /* strtod's other forms (blanks, inf, nan, 0x...) are strtod's. */
    if (!is_digit(*p) && !(*p == '.' && is_digit(p[1])))
        return strtod(s, end);
    if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X'))
        return strtod(s, end);
    uint64_t m = 0;
    int sig = 0;   /* significant digits in m */
    long e10 = 0;
    while (*p == '0')
        p++;
    for (; is_digit(*p); p++) {
        if (sig == 19)
            return strtod(s, end);
        m = m * 10 + (uint64_t)(*p - '0');
        sig++;
    }
    if (*p == '.') {
        p++;
        if (m == 0)
            for (; *p == '0'; p++)
                e10--;
        for (; is_digit(*p); p++) {
            if (sig == 19)
                return strtod(s, end);
            m = m * 10 + (uint64_t)(*p - '0');
            sig++;
            e10--;
        }
    }
    if (*p == 'e' || *p == 'E') {
        /* An exponent only when a digit follows: "1e" and "1e+" end
         * before the 'e', as strtod's do. */
        const char *q = p + 1;
        bool eneg = false;
        if (*q == '-' || *q == '+')
            eneg = *q++ == '-';
        if (is_digit(*q)) {
            long x = 0;
            for (; is_digit(*q); q++)
                if (x < 100000)
                    x = x * 10 + (*q - '0');
            e10 += eneg ? -x : x;
            p = q;
        }
    }
    if (m == 0) {
        if (end != NULL)
            *end = (char *)(uintptr_t)p;
        *path = 1;
        return neg ? -0.0 : 0.0;
    }
    double r;
    if (m <= (UINT64_C(1) << 53) && e10 >= -22 && e10 <= 22 && FLT_EVAL_METHOD == 0) {
        r = (double)m;
        r = e10 < 0 ? r / pow10_d[-e10] : r * pow10_d[e10];
        *path = 1;
    }
#if GDR_NUMBER_EXTENDED
    else if (e10 >= -27 && e10 <= 27) {
        long double x = (long double)m;
        x = e10 < 0 ? x / pow10_ld[-e10] : x * pow10_ld[e10];
        uint64_t significand;
        memcpy(&significand, &x, sizeof significand); /* the low 8 bytes */
        if ((significand & 0x7FF) == 0x400)
            return strtod(s, end);
        r = (double)x;
        *path = 2;
    } else if (e10 >= -54 && e10 <= 54) {
        /* Two extended operations (10^27, then the rest, both exact):
         * each rounds by at most half an extended ulp, so x is within
         * 2.01 extended ulps of the exact value, and its rounding to
         * double is right unless a double midpoint (low bits 0x400) is
         * within 3 extended ulps of x. */
        long double x = (long double)m;
        x = e10 < 0 ? x / pow10_ld[27] / pow10_ld[-e10 - 27]
                    : x * pow10_ld[27] * pow10_ld[e10 - 27];
        uint64_t significand;
        memcpy(&significand, &x, sizeof significand);
        const uint64_t low = significand & 0x7FF;
        if (low >= 0x400 - 3 && low <= 0x400 + 3)
            return strtod(s, end);
        r = (double)x;
        *path = 3;
    }
#endif
    else
        return strtod(s, end);
    if (end != NULL)
        *end = (char *)(uintptr_t)p;
    return neg ? -r : r;
}

double gdr_strtod(const char *s, char **end)
{
    int path;
    return gdr_strtod_path(s, end, &path);
}
