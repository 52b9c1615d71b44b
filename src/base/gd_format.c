/* gd_format.c — a double as %.17g, byte for byte what glibc writes, without
 * glibc's multi-precision printf on the common path.
 *
 * Why by hand: writing response.csv with snprintf("%.17g") cost 250-400 ns a
 * number, four to five times the solve. No library we depend on formats a
 * double faster with printf's exact %.17g layout (cJSON uses %.15g/%.17g
 * through sprintf itself; GSL has no formatter), and the contract fixes the
 * layout, so a shortest-round-trip printer would change the files. Debian
 * 12's float-to-text libraries besides glibc (libdouble-conversion-dev,
 * libdragonbox-dev, libfmt-dev) are C++, and geardyn is C17 throughout.
 * The README's Speed section gives the measured gain (about seven times).
 *
 * What glibc writes. Its printf is exact: it rounds the exact binary value
 * of x to 17 significant digits, to nearest, ties to even (under the default
 * rounding mode, which geardyn never changes). So the text is fixed by the
 * pair (E, R): R the 17-digit integer in [1e16, 1e17), E the decimal
 * exponent, |x| ~ R 10^(E-16), where E is taken after rounding (a carry
 * from 99999999999999999.5 to 1e17 raises E by one: C17 7.21.6.1 says %g
 * takes the exponent "X" of the %e conversion). Then %g with precision 17
 * (no '#' flag): fixed notation with 16 - E decimals when -4 <= E < 17,
 * else d.ddde±XX; trailing zeros of the fraction are removed and the point
 * with them when nothing follows; the exponent has at least two digits.
 *
 * Fast path. x = M 2^b with M in [2^63, 2^64) (the 53-bit significand shifted
 * up; subnormals normalised the same way). Guess E from b and M's leading
 * bits (log10_estimate), take k = 16 - E
 * and the table entry 10^k = (P + theta) 2^q with P a 128-bit integer in
 * [2^127, 2^128) and theta in [0, 1) (P is the truncated value, exact for
 * 0 <= k <= 55). Then, exactly in integers,
 *     D := |x| 10^k = (M P + M theta) 2^(b+q),
 * and with the 192-bit product M P = H 2^64 + L (H 128-bit, L 64-bit) and
 * t := -(b + q) - 64,
 *     D 2^t = H + (L + M theta) / 2^64,   0 <= (L + M theta)/2^64 < 2,
 * because L < 2^64 and M theta < 2^64. So D 2^t lies in [H, H + 2): the
 * integer part of D is N = H >> t or N + 1, and with F = H mod 2^t,
 *   - F <= 2^(t-1) - 2  gives D < N + 1/2 (R = N);
 *   - F >= 2^(t-1) + 1  gives N + 1/2 < D < N + 1 + 2^-t (R = N + 1);
 *   - F in {2^(t-1) - 1, 2^(t-1)}: D may be a tie or on either side of one:
 *     we do not decide, snprintf does (and the result is then exact by
 *     construction, being glibc's own).
 * The exponent: N >= 1e17 proves D >= 1e17 (E one too small: retry with
 * E + 1); N <= 1e16 - 2, or N = 1e16 - 1 with F <= 2^t - 2, proves D < 1e16
 * (E one too big: retry with E - 1); N = 1e16 - 1 with F = 2^t - 1 is within
 * the bound of 1e16 and goes to snprintf. N = 1e17 - 1 rounding up to 1e17
 * needs no care: it becomes R = 1e16 with E + 1, which is also what D just
 * above 1e17 gives at E + 1 (D/10 < 1e16 + 2^-t rounds down to 1e16).
 * For 0 <= k <= 55, 5^k < 2^128 and the entry is exact (theta = 0): then
 * D 2^t = H + L/2^64 exactly and every case is decided, exact ties too (to
 * even: a tie is F = 2^(t-1) with L = 0). That is where all ties live: a
 * tie is a value with exactly 18 significant digits, the last a 5, so
 * x = n 2^-j with n odd and j >= 1, whose digits are those of n 5^j; 18 of
 * them need 5^j < 1e18, j <= 25, so x >= 2^-25 (E >= -8, k <= 24), and
 * x is not an integer, so x < 2^52 (k >= 1). (An integer-valued double
 * has no fraction to tie on: below 2^53 it has at most 16 digits, above
 * it it is even.) Examples: 2^-25 =
 * 2.98023223876953125e-08, 2^49 + 1/8 = 562949953421312.125.
 * For D in [1e15, 1e18] t lies in [66, 79], so H >> t fits 64 bits and
 * 2^t is representable in 128 bits. The undecided band of the inexact
 * entries is 2 in 2^t of the fraction, about 1e-20 a number for random
 * values (none in 10^7 in test_format). The exact doubles 1e17..1e22, whose
 * 10^k entries are inexact, sit at its edge; 1e17 falls in it.
 *
 * The table. 10^k for k in [K_MIN, K_MAX] (every E a double can have, with
 * room for the retries), computed once, at first use, with a small
 * schoolbook bignum: 5^k exactly, its top 128 bits for k >= 0, and
 * floor(2^(127+L) / 5^n) by binary long division for k = -n < 0 (L the bit
 * length of 5^n). About 1 ms once a process (gd_bench prints the figure);
 * generating the table at build time would need a generator program and a
 * custom command in CMake for a cost nobody sees.
 *
 * Not done here: NaN and Inf (assertions: the callers refuse them first),
 * other precisions, locales (the point is always '.', as the contract says).
 */
#include "gd_format.h"

#include <assert.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>

__extension__ typedef unsigned __int128 u128;

#define K_MIN (-300)           /* 10^-300: largest E is 308, k = 16 - E - retries */
#define K_MAX 350              /* 10^350: smallest E is -324 (DBL_TRUE_MIN) */
#define TEN16 UINT64_C(10000000000000000)
#define TEN17 UINT64_C(100000000000000000)
#define EXACT_K_MAX 55         /* 5^55 < 2^128 < 5^56: 10^k exact in the table */

/* 10^k = (hi 2^64 + lo + theta) 2^q, theta in [0, 1), hi >= 2^63. */
typedef struct {
    uint64_t hi, lo;
    int32_t q;
} pow10_entry;

static pow10_entry pow10_table[K_MAX - K_MIN + 1];
/* pthread_once rather than C11's call_once: the same guarantee, and the
 * one ThreadSanitizer sees (glibc's call_once calls its pthread_once
 * internally, past TSan's interceptor, so every first use of the table
 * from a second --jobs thread read as a race). */
static pthread_once_t pow10_once = PTHREAD_ONCE_INIT;
/* Set (release) at the end of pow10_init: a number formatted after the
 * table exists costs an acquire load, not a call of pthread_once (a call
 * through the PLT each number, with the registers it clobbers). */
static atomic_bool pow10_ready;

/* ------------------------------------------------------------ the table */

/* A non-negative integer of up to 32 * BIG_LIMBS bits, little-endian limbs.
 * 5^350 has 813 bits and the long division's remainder at most 698. */
#define BIG_LIMBS 28
typedef struct {
    uint32_t w[BIG_LIMBS];
} big;

static void big_mul5(big *a)
{
    uint64_t carry = 0;
    for (int i = 0; i < BIG_LIMBS; i++) {
        uint64_t v = (uint64_t)a->w[i] * 5u + carry;
        a->w[i] = (uint32_t)v;
        carry = v >> 32;
    }
    assert(carry == 0);
}

static int big_bitlen(const big *a)
{
    for (int i = BIG_LIMBS - 1; i >= 0; i--)
        if (a->w[i] != 0)
            return 32 * i + 32 - __builtin_clz(a->w[i]);
    return 0;
}

/* The 32 bits of a starting at bit `at` (bits below 0 read as zero). */
static uint32_t big_bits32(const big *a, int at)
{
    uint32_t v = 0;
    for (int j = 0; j < 32; j++) {
        int bit = at + j;
        if (bit >= 0 && bit < 32 * BIG_LIMBS && ((a->w[bit / 32] >> (bit % 32)) & 1u))
            v |= 1u << j;
    }
    return v;
}

/* The long division's helpers work on the low `n` limbs, all that the
 * remainder and 5^n occupy (it halves the table's one-time cost). */
static void big_shl1(big *a, int n)
{
    uint32_t carry = 0;
    for (int i = 0; i < n; i++) {
        uint32_t next = a->w[i] >> 31;
        a->w[i] = (a->w[i] << 1) | carry;
        carry = next;
    }
    assert(carry == 0);
}

static int big_cmp(const big *a, const big *b, int n)
{
    for (int i = n - 1; i >= 0; i--)
        if (a->w[i] != b->w[i])
            return a->w[i] < b->w[i] ? -1 : 1;
    return 0;
}

static void big_sub(big *a, const big *b, int n)
{
    uint64_t borrow = 0;
    for (int i = 0; i < n; i++) {
        uint64_t v = (uint64_t)a->w[i] - b->w[i] - borrow;
        a->w[i] = (uint32_t)v;
        borrow = (v >> 32) & 1u;
    }
    assert(borrow == 0);
}

static void pow10_init(void)
{
    big five = {{1}};                       /* 5^n, n = 0, 1, ... */
    for (int n = 0; n <= (K_MAX > -K_MIN ? K_MAX : -K_MIN); n++) {
        if (n > 0)
            big_mul5(&five);
        const int len = big_bitlen(&five);
        if (n <= K_MAX) {
            /* 10^n = 5^n 2^n: the top 128 bits of 5^n, truncated. */
            pow10_entry *e = &pow10_table[n - K_MIN];
            e->hi = (uint64_t)big_bits32(&five, len - 32) << 32 | big_bits32(&five, len - 64);
            e->lo = (uint64_t)big_bits32(&five, len - 96) << 32 | big_bits32(&five, len - 128);
            e->q = n + len - 128;
        }
        if (n >= 1 && n <= -K_MIN) {
            /* 10^-n = 2^-n / 5^n = floor(2^(127+len) / 5^n) 2^(-127-len-n):
             * the quotient's bits above 2^127 are zero (2^(len-1) < 5^n),
             * so the remainder starts at 2^(len-1) and 128 steps remain. */
            big r = {{0}};
            r.w[(len - 1) / 32] = 1u << ((len - 1) % 32);
            const int limbs = len / 32 + 1;        /* room for 2r < 2^(len+1) */
            uint64_t hi = 0, lo = 0;
            for (int i = 127; i >= 0; i--) {
                big_shl1(&r, limbs);
                if (big_cmp(&r, &five, limbs) >= 0) {
                    big_sub(&r, &five, limbs);
                    if (i >= 64)
                        hi |= UINT64_C(1) << (i - 64);
                    else
                        lo |= UINT64_C(1) << i;
                }
            }
            assert(hi >> 63 == 1);
            pow10_entry *e = &pow10_table[-n - K_MIN];
            e->hi = hi;
            e->lo = lo;
            e->q = -127 - len - n;
        }
    }
    atomic_store_explicit(&pow10_ready, true, memory_order_release);
}

/* ----------------------------------------------------------- the digits */

static const char digit_pairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/* floor(log10(M 2^b)) or one off either way, for M in [2^63, 2^64): log2 of
 * it taken as b + 63 + (M / 2^63 - 1) (linear in the significand, low by at
 * most 0.086), in 20-bit fixed point, times 315653 / 2^20 = log10 2 - 8e-7.
 * The estimate is off only within about 0.03 of a power of ten; the retry
 * loop corrects it there (with b + 63 alone it was off for 30 % of values). */
static int log10_estimate(uint64_t m, int b)
{
    const int64_t l2 = (int64_t)(b + 63) * (INT64_C(1) << 20) + (int64_t)((m << 1) >> 44);
    const int64_t v = l2 * 315653;
    const int64_t one = INT64_C(1) << 40;
    return (int)(v >= 0 ? v / one : -((-v + one - 1) / one));
}

/* The 8 decimal digits of v < 10^8 as 8 ASCII bytes in a word, the first
 * digit in the lowest byte (the order memcpy stores them on x86-64), built
 * in registers: v splits into two 4-digit halves in 32-bit lanes, each
 * into two 2-digit quarters in 16-bit lanes, each into two digits in bytes;
 * the divisions are products, exact for the lanes' ranges (x / 100 =
 * (x 10486) >> 20 for x < 10^4, x / 10 = (x 103) >> 10 for x < 100), and no
 * lane's product reaches the next lane's bits. */
static inline uint64_t digits8_word(uint32_t v)
{
    uint64_t x = (uint64_t)(v / 10000u) | (uint64_t)(v % 10000u) << 32;
    uint64_t hi = ((x * 10486u) >> 20) & UINT64_C(0x0000007F0000007F);
    x = hi | (x - hi * 100u) << 16;
    hi = ((x * 103u) >> 10) & UINT64_C(0x000F000F000F000F);
    x = hi | (x - hi * 10u) << 8;
    return x | UINT64_C(0x3030303030303030);
}

/* Writes sign, R's 17 digits at exponent E in the %.17g layout into buf,
 * which has GD_FORMAT_DOUBLE17_ROOM bytes of room; returns the length.
 * Why this way: the digits are made in registers and stored with fixed-size
 * stores that may run past the text (at most 36 bytes from buf are
 * written), and nothing just stored is loaded back. The earlier version
 * composed the text in a local array and copied it out, and that copy's
 * 16-byte load of bytes just written by narrower stores cannot be served
 * from the store buffer: perf put a sixth of the formatter's time on that
 * one load. */
static inline size_t layout(char *buf, int negative, uint64_t r, int e)
{
    const uint64_t rest = r % TEN16;                  /* digits 2..17 */
    const char d0 = (char)('0' + r / TEN16);
    const uint64_t w1 = digits8_word((uint32_t)(rest / 100000000u));
    const uint64_t w2 = digits8_word((uint32_t)(rest % 100000000u));
    /* Trailing zeros: the zero digits are the bytes 0x30; the last digits
     * are the highest bytes. */
    const uint64_t z1 = w1 ^ UINT64_C(0x3030303030303030);
    const uint64_t z2 = w2 ^ UINT64_C(0x3030303030303030);
    const int nd = z2 != 0 ? 17 - __builtin_clzll(z2) / 8
                   : z1 != 0 ? 9 - __builtin_clzll(z1) / 8 : 1;
    const u128 d16 = (u128)w2 << 64 | w1;           /* digits 2..17 as bytes */

    char *p = buf;
    *p = '-';
    p += negative;
    if (e < -4 || e >= 17) {
        p[0] = d0;
        p[1] = '.';
        memcpy(p + 2, &w1, 8);
        memcpy(p + 10, &w2, 8);
        p += nd > 1 ? nd + 1 : 1;                 /* no point when nothing follows */
        unsigned ae = (unsigned)(e < 0 ? -e : e);
        p[0] = 'e';
        p[1] = e < 0 ? '-' : '+';
        p += 2;
        if (ae >= 100) {
            *p++ = (char)('0' + ae / 100u);
            ae %= 100u;
        }
        memcpy(p, digit_pairs + 2 * ae, 2);
        p += 2;
    } else if (e >= 0) {
        p[0] = d0;
        memcpy(p + 1, &w1, 8);
        memcpy(p + 9, &w2, 8);
        if (nd > e + 1) {                         /* then e <= 15 */
            /* The fraction, digits e + 2 .. 17, after the point. */
            const u128 frac = d16 >> (8 * e);
            const uint64_t f1 = (uint64_t)frac, f2 = (uint64_t)(frac >> 64);
            p[e + 1] = '.';
            memcpy(p + e + 2, &f1, 8);
            memcpy(p + e + 10, &f2, 8);
            p += nd + 1;
        } else {
            p += e + 1;
        }
    } else {
        memcpy(p, "0.000000", 8);                 /* "0." and -e - 1 zeros */
        p[1 - e] = d0;
        memcpy(p + 2 - e, &w1, 8);
        memcpy(p + 10 - e, &w2, 8);
        p += 1 - e + nd;
    }
    *p = '\0';
    return (size_t)(p - buf);
}

/* ------------------------------------------------------------ public API */

/* The fast path into buf of GD_FORMAT_DOUBLE17_ROOM bytes; 0 when undecided. */
static size_t fast_room(double x, char *buf)
{
    assert(isfinite(x) && buf != NULL);
    if (!atomic_load_explicit(&pow10_ready, memory_order_acquire))
        pthread_once(&pow10_once, pow10_init);

    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    const int negative = (int)(bits >> 63);
    const uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);
    const int biased = (int)((bits >> 52) & 0x7ff);
    if (biased == 0 && frac == 0) {
        char *p = buf;
        if (negative)
            *p++ = '-';
        *p++ = '0';
        *p = '\0';
        return (size_t)(p - buf);
    }
    const uint64_t m = biased == 0 ? frac : frac | (UINT64_C(1) << 52);
    const int e2 = biased == 0 ? -1074 : biased - 1075;
    const int lz = __builtin_clzll(m);
    const uint64_t mn = m << lz;                  /* M in [2^63, 2^64) */
    const int b = e2 - lz;                        /* |x| = M 2^b */

    int e = log10_estimate(mn, b);
    for (int tries = 0; tries < 4; tries++) {
        const int k = 16 - e;
        if (k < K_MIN || k > K_MAX)
            return 0;                             /* cannot happen for a double */
        const pow10_entry *pe = &pow10_table[k - K_MIN];
        const u128 lo = (u128)mn * pe->lo;
        const u128 h = (u128)mn * pe->hi + (lo >> 64); /* < 2^128: see the top */
        const int t = -(b + pe->q) - 64;
        if (t < 66 || t > 79)
            return 0;                             /* outside the proven range */
        const u128 one = (u128)1 << t;
        const uint64_t n = (uint64_t)(h >> t);
        const u128 f = h & (one - 1);
        if (n >= TEN17) {
            e++;                                  /* D >= N >= 1e17 */
            continue;
        }
        const u128 half = one >> 1;
        uint64_t r;
        if (k >= 0 && k <= EXACT_K_MAX) {
            /* theta = 0: D 2^t = H + L/2^64 exactly, so decide everything. */
            if (n < TEN16) {
                e--;
                continue;
            }
            if (f < half)
                r = n;
            else if (f > half || (uint64_t)lo != 0)
                r = n + 1;
            else
                r = n + (n & 1u);                 /* an exact tie: to even */
            if (r == TEN17) {
                r = TEN16;
                e++;
            }
            return layout(buf, negative, r, e);
        }
        if (n < TEN16 - 1 || (n == TEN16 - 1 && f + 2 <= one)) {
            e--;                                  /* D < H/2^t + 2^(1-t) <= 1e16 */
            continue;
        }
        if (n == TEN16 - 1)
            return 0;                             /* within the bound of 1e16 */
        if (f + 2 <= half)
            r = n;
        else if (f > half)
            r = n + 1;
        else
            return 0;                             /* a tie, or too close to one */
        if (r == TEN17) {
            r = TEN16;
            e++;
        }
        return layout(buf, negative, r, e);
    }
    return 0;
}

/* snprintf decides; it writes the locale's decimal point, the contract '.'.
 * buf has GD_FORMAT_DOUBLE17_MAX + 1 bytes of room at least. */
static size_t by_snprintf(double x, char *buf)
{
    char tmp[64];
    int n = snprintf(tmp, sizeof tmp, "%.17g", x);
    assert(n > 0 && (size_t)n < sizeof tmp);
    const struct lconv *lc = localeconv();
    const char *point = lc != NULL && lc->decimal_point != NULL ? lc->decimal_point : ".";
    char *at = strcmp(point, ".") != 0 && point[0] != '\0' ? strstr(tmp, point) : NULL;
    if (at != NULL) {
        size_t plen = strlen(point);
        *at = '.';
        memmove(at + 1, at + plen, strlen(at + plen) + 1);
    }
    const size_t len = strlen(tmp);
    assert(len <= GD_FORMAT_DOUBLE17_MAX);
    memcpy(buf, tmp, len + 1);             /* the fallback writes only len + 1 bytes */
    return len;
}

size_t gd_format_double17_fast(double x, char *buf)
{
    char out[GD_FORMAT_DOUBLE17_ROOM];
    const size_t len = fast_room(x, out);
    if (len > 0)
        memcpy(buf, out, GD_FORMAT_DOUBLE17_MAX + 1);
    return len;
}

size_t gd_format_double17(double x, char *buf)
{
    size_t len = gd_format_double17_fast(x, buf);
    return len > 0 ? len : by_snprintf(x, buf);
}

size_t gd_format_double17_room(double x, char *buf)
{
    size_t len = fast_room(x, buf);
    return len > 0 ? len : by_snprintf(x, buf);
}
