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
 * The README's Speed section gives the measured gain (some twenty times
 * in response.csv's rows).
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
 * up; subnormals normalised the same way), l2 = b + 63 = floor(log2 |x|).
 * E, before rounding, is exact from a table by l2: the binade [2^l2,
 * 2^(l2+1)) holds at most one power of ten, 10^(E0+1) with E0 =
 * floor(l2 log10 2), and E = E0 + (M >= ten_above), ten_above the least M
 * at or above it (binade_table). So D := |x| 10^k lies in [1e16, 1e17) for
 * k = 16 - E, and no retry is needed. With the table entry 10^k = (P +
 * theta) 2^q, P a 128-bit integer in [2^127, 2^128) and theta in [0, 1) (P
 * is the truncated value, exact for 0 <= k <= 55), exactly in integers,
 *     D = (M P + M theta) 2^(b+q),
 * and with the 192-bit product M P = H 2^64 + L (H 128-bit, L 64-bit) and
 * t := -(b + q) - 64,
 *     D 2^t = H + (L + M theta) / 2^64,   0 <= (L + M theta)/2^64 < 2,
 * because L < 2^64 and M theta < 2^64. So D 2^t lies in [H, H + 2). As D
 * is in [2^53.15, 2^56.48) and M P in [2^190, 2^192), t lies in [70, 74];
 * M has at most 53 significant bits, so M >> (t - 70) is exact, and the
 * product is made with it: then t = 70 for every x (the same bounds hold
 * for that M), and the rounding below takes constant shifts.
 * Rounding: R = (H + 2^(t-1)) >> t, the nearest integer to H / 2^t, is
 * the nearest to D unless D may sit on the other side of N + 1/2 (N =
 * H >> t): with F = H mod 2^t, D 2^t in [H, H + 2) crosses (N + 1/2) 2^t
 * only for F in {2^(t-1) - 1, 2^(t-1)}, i.e. the low t bits of
 * H + 2^(t-1) are 2^t - 1 or 0. There we do not decide, snprintf does (and
 * the result is then exact by construction, being glibc's own). R = 1e17
 * (99999999999999999.5 and up) is written 1e16 at E + 1.
 * For 0 <= k <= 55, 5^k < 2^128 and the entry is exact (theta = 0): then
 * D 2^t = H + L/2^64 exactly and every case is decided: an exact tie is
 * F = 2^(t-1) with L = 0, where R = N + 1 goes to even. That is where all
 * ties live: a
 * tie is a value with exactly 18 significant digits, the last a 5, so
 * x = n 2^-j with n odd and j >= 1, whose digits are those of n 5^j; 18 of
 * them need 5^j < 1e18, j <= 25, so x >= 2^-25 (E >= -8, k <= 24), and
 * x is not an integer, so x < 2^52 (k >= 1). (An integer-valued double
 * has no fraction to tie on: below 2^53 it has at most 16 digits, above
 * it it is even.) Examples: 2^-25 =
 * 2.98023223876953125e-08, 2^49 + 1/8 = 562949953421312.125.
 * The undecided band of the inexact entries is 2 in 2^t of the fraction,
 * about 1e-21 a number for random values; no double is known to fall in
 * it (none of 10^7 random values, the powers of ten and their neighbours
 * in test_format). The exact doubles 1e17..1e22, whose 10^k entries are
 * inexact, give F = 2^t - 1 or 2^t - 2 (D an integer approached from
 * below), far from the band. (An earlier version guessed E from l2 and
 * M's leading bits and retried when N left [1e16, 1e17); the exact E
 * removed the retry and its branch, and 1e17, which sat on the retry
 * test's edge, from the fallback.)
 *
 * The digits. R splits by 10^8 into its first digit and two 8-digit
 * halves, whose 16 digits SSE2 multiply-highs make in one 128-bit pass
 * (make_digits16). In rows (gd_format_doubles17_room) a CPU with AVX2 makes
 * four numbers' digits in one 256-bit pass instead (digits_avx2), chosen
 * at the tables' build; gd_format_set_path forces either, and test_format
 * checks both against snprintf. Either way the bytes are the same. Most
 * numbers skip the product's low half: the high half alone leaves the
 * 70-bit fraction less than 2^64 short, which decides R unless the
 * fraction's top six bits are 0, 62 or 63 (decide).
 *
 * The tables. 10^k for k in [K_MIN, K_MAX] (every k = 16 - E, and the
 * powers of ten of every binade), computed once, at first use, with a small
 * schoolbook bignum: 5^k exactly, its top 128 bits for k >= 0, and
 * floor(2^(127+L) / 5^n) for k = -n < 0 (L the bit length of 5^n) as bits
 * of floor(2^880 / 5^n), itself divided by 5 from one n to the next;
 * ten_above of each binade from the entry of 10^(E0+1); the point's masks
 * and the exponents' texts for the layout. About 0.2 ms once a process
 * (gd_bench prints the figure); generating the table at build time would
 * need a generator program and a custom command in CMake for that.
 *
 * Not done here: NaN and Inf (assertions: the callers refuse them first),
 * other precisions, locales (the point is always '.', as the contract says).
 */
#define _POSIX_C_SOURCE 200809L   /* nl_langinfo */

#include "gd_format.h"

#include <assert.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#if defined(__SSE2__) && !defined(GD_FORMAT_SCALAR)
#include <emmintrin.h>
/* The AVX2 digits pass of gd_format_doubles17_room: compiled for AVX2 by
 * a target attribute (the rest of the file stays baseline x86-64, no
 * -march), chosen at the table's build when the CPU and the OS have it. */
#if defined(__x86_64__) && defined(__GNUC__)
#define GD_FORMAT_AVX2 1
#include <immintrin.h>
#endif
#endif

__extension__ typedef unsigned __int128 u128;

#define K_MIN (-324)           /* 10^-324: E0 of DBL_TRUE_MIN's binade (binade_table) */
#define K_MAX 350              /* 10^350: smallest E is -324 (DBL_TRUE_MIN) */
#define TEN16 UINT64_C(10000000000000000)
#define TEN17 UINT64_C(100000000000000000)
#define EXACT_K_MAX 55         /* 5^55 < 2^128 < 5^56: 10^k exact in the table */

/* 10^k = (hi 2^64 + lo + theta) 2^q, theta in [0, 1), hi >= 2^63. */
typedef struct {
    uint64_t hi, lo;
    int32_t q;
    int32_t exact;             /* theta = 0 (0 <= k <= EXACT_K_MAX) */
} pow10_entry;

static pow10_entry pow10_table[K_MAX - K_MIN + 1];

/* For each binade [2^l2, 2^(l2+1)) of the doubles (subnormals included):
 * E0 = floor(l2 log10 2), and ten_above = ceil(10^(E0+1) 2^(63-l2)), the
 * least M in [2^63, 2^64) with M 2^(l2-63) >= 10^(E0+1) (UINT64_MAX when
 * 10^(E0+1) is beyond the binade). So E = E0 + (M >= ten_above). */
#define L2_MIN (-1074)
#define L2_MAX 1023
/* What decide needs for one E: 10^k's P for k = 16 - E, E, the shift of M
 * that makes t = 70 (-l2 - q - 71, in [0, 4]) and whether 10^k is exact.
 * Both choices of a binade sit in its entry, so decide makes one table
 * load, selected by M >= ten_above, instead of a load for E0, the
 * arithmetic of k and of the shift, and a load of 10^k after it (fewer
 * instructions a number, and one dependent load less). */
typedef struct {
    uint64_t hi, lo;
    int32_t e;
    uint8_t shift, exact;
} binade_choice;

/* 64-byte aligned: an entry is one cache line, and its index a shift. */
typedef struct {
    _Alignas(64) uint64_t ten_above;
    binade_choice c[2];        /* E = E0, E0 + 1 */
} binade_entry;

static binade_entry binade_table[L2_MAX - L2_MIN + 1];
/* pthread_once rather than C11's call_once: the same guarantee, and the
 * one ThreadSanitizer sees (glibc's call_once calls its pthread_once
 * internally, past TSan's interceptor, so every first use of the table
 * from a second --jobs thread read as a race). */
static pthread_once_t pow10_once = PTHREAD_ONCE_INIT;
/* Set (release) at the end of pow10_init: a number formatted after the
 * table exists costs an acquire load, not a call of pthread_once (a call
 * through the PLT each number, with the registers it clobbers). */
static atomic_bool pow10_ready;
/* Which digits pass gd_format_doubles17_room takes (gd_format_set_path):
 * chosen in pow10_init, before pow10_ready is released. */
static atomic_int digits_path = GD_FORMAT_PATH_BASE;

/* ------------------------------------------------------------ the table */

/* A non-negative integer of up to 32 * BIG_LIMBS bits, little-endian limbs.
 * 5^350 has 813 bits, 2^QUOT_W 881. */
#define BIG_LIMBS 28
/* 2^QUOT_W / 5^n keeps the 128 bits below 2^(QUOT_W - len + 1) that the
 * entry of 10^-n needs for every n <= -K_MIN: QUOT_W >= 127 + len with len
 * = 753 bits of 5^324, and 2^QUOT_W fits in the limbs. */
#define QUOT_W 880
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

/* The 32 bits of a starting at bit `at` (bits below 0 and above the top
 * read as zero), from the one or two limbs they lie in. */
static uint32_t big_bits32(const big *a, int at)
{
    if (at <= -32 || at >= 32 * BIG_LIMBS)
        return 0;
    if (at < 0)
        return a->w[0] << -at;
    const int i = at / 32, sh = at % 32;
    const uint32_t low = a->w[i] >> sh;
    if (sh == 0 || i + 1 >= BIG_LIMBS)
        return low;
    return low | a->w[i + 1] << (32 - sh);
}

/* a = floor(a / 5), limb by limb from the top. */
static void big_div5(big *a)
{
    uint64_t rem = 0;
    for (int i = BIG_LIMBS - 1; i >= 0; i--) {
        const uint64_t cur = rem << 32 | a->w[i];
        a->w[i] = (uint32_t)(cur / 5u);
        rem = cur % 5u;
    }
}

static void layout_init(void);
static bool avx2_usable(void);
static void ensure_tables(void);

static void pow10_init(void)
{
    big five = {{1}};                       /* 5^n, n = 0, 1, ... */
    big quot = {{0}};                       /* floor(2^QUOT_W / 5^n) */
    quot.w[QUOT_W / 32] = 1u << (QUOT_W % 32);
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
            /* 10^-n = 2^-n / 5^n = floor(2^(127+len) / 5^n) 2^(-127-len-n),
             * the floor being the bits of quot = floor(2^QUOT_W / 5^n) from
             * QUOT_W - 127 - len up: floors compose exactly (floor(floor(a
             * / b) / c) = floor(a / (b c)) for positive integers), so quot
             * is its predecessor divided by 5, and the entry a shift of it.
             * (A long division of 2^(127+len) by 5^n for each n, bit by
             * bit, made the table cost about 10^7 instructions.) */
            big_div5(&quot);
            const int at = QUOT_W - 127 - len;
            pow10_entry *e = &pow10_table[-n - K_MIN];
            e->hi = (uint64_t)big_bits32(&quot, at + 96) << 32 | big_bits32(&quot, at + 64);
            e->lo = (uint64_t)big_bits32(&quot, at + 32) << 32 | big_bits32(&quot, at);
            assert(e->hi >> 63 == 1);
            e->q = -127 - len - n;
        }
    }
    for (int k = K_MIN; k <= K_MAX; k++)
        pow10_table[k - K_MIN].exact = k >= 0 && k <= EXACT_K_MAX;
    for (int l2 = L2_MIN; l2 <= L2_MAX; l2++) {
        /* l2 log10 2 is at least 1/2136 from an integer for 0 < |l2| <
         * 2136 (the convergent 643/2136 of log10 2), far beyond the
         * double product's error. */
        const int e0 = (int)floor((double)l2 * 0.30102999566398119521);
        const pow10_entry *at = &pow10_table[e0 - K_MIN], *up = &pow10_table[e0 + 1 - K_MIN];
        assert(at->q + 127 <= l2 && up->q + 127 >= l2);   /* 10^E0 <= 2^l2 < 10^(E0+1) */
        uint64_t ten_above = UINT64_MAX;
        if (up->q + 127 == l2) {
            /* 10^(E0+1) 2^(63-l2) = (P + theta) / 2^64: rounded up. */
            const bool whole = up->exact && up->lo == 0;
            ten_above = up->hi + (whole ? 0u : 1u);
            if (ten_above == 0)
                ten_above = UINT64_MAX;
        }
        binade_entry *be = &binade_table[l2 - L2_MIN];
        be->ten_above = ten_above;
        for (int j = 0; j < 2; j++) {
            const pow10_entry *pe = &pow10_table[16 - (e0 + j) - K_MIN];
            int shift = -l2 - pe->q - 71;
            /* t in [70, 74] for the choices some M of the binade takes:
             * E0 unless 10^(E0+1) is its lowest value, E0 + 1 if inside. */
            const bool taken = j == 0 ? ten_above > UINT64_C(1) << 63 : ten_above != UINT64_MAX;
            if (!taken)
                shift = 0;
            assert(shift >= 0 && shift <= 4);
            be->c[j] = (binade_choice){pe->hi, pe->lo, e0 + j, (uint8_t)shift,
                                       (uint8_t)pe->exact};
        }
    }
    layout_init();
    atomic_store_explicit(&digits_path, avx2_usable() ? GD_FORMAT_PATH_AVX2 : GD_FORMAT_PATH_BASE,
                          memory_order_relaxed);
    atomic_store_explicit(&pow10_ready, true, memory_order_release);
}

/* ----------------------------------------------------------- the digits */

/* The fixed layout with E in [0, 16] writes digits 2..17 after the first
 * as one 16-byte word, A (digit j + 2 at byte j) where the integer part
 * goes and A one byte up (B) after the point: keep selects A's bytes
 * 0 .. E - 1, dot is '.' at byte E, the rest is B's. */
typedef struct {
    uint64_t keep[2], rest[2], dot[2];
} point_masks;
static point_masks point_table[17];

#if defined(__SSE2__) && !defined(GD_FORMAT_SCALAR)
/* Digits 2..17 of R as 16 ASCII bytes, the first in the lowest byte, and
 * the number nd of them up to the last that is not '0'. */
typedef struct {
    __m128i text;
    int nd;
} digits16;

/* SSE2 (every x86-64 has it, so no -march): both 8-digit halves at once,
 * in the 16-bit lanes, by the multiply-high sequence of the u64toa_sse2
 * printer (Wojciech Mula's method, as in RapidJSON's itoa benchmarks):
 * abcdefgh splits into abcd and efgh (x / 10^4 = x 0xd1b71759 >> 45 for
 * x < 10^8), each is copied into four lanes times 4, and one multiply-high
 * by 8389, 5243, 13108, 32768 then one by 2^7, 2^11, 2^13, 2^15 leaves a,
 * ab, abc, abcd in them (x / 10^3, 10^2, 10 and 1 for x < 10^4); the lane
 * less ten times its left neighbour is the digit. Checked once for every
 * one of the 10^8 values of each half, digits and nd (a throwaway program,
 * not in the suite); test_format compares the texts with snprintf's. */
static inline digits16 make_digits16(uint32_t a, uint32_t b)
{
    /* Two moves and an unpack: _mm_set_epi64x went through the stack. */
    const __m128i v = _mm_unpacklo_epi64(_mm_cvtsi64_si128((long long)a),
                                         _mm_cvtsi64_si128((long long)b));
    const __m128i q = _mm_srli_epi64(_mm_mul_epu32(v, _mm_set1_epi32((int)0xd1b71759u)), 45);
    const __m128i r = _mm_sub_epi32(v, _mm_mul_epu32(q, _mm_set1_epi32(10000)));
    const __m128i x = _mm_slli_epi64(_mm_or_si128(q, _mm_slli_epi64(r, 16)), 2);
    const __m128i div = _mm_set_epi16(-32768, 13108, 5243, 8389, -32768, 13108, 5243, 8389);
    const __m128i sh = _mm_set_epi16(-32768, 1 << 13, 1 << 11, 1 << 7,
                                     -32768, 1 << 13, 1 << 11, 1 << 7);
    const __m128i ten = _mm_set1_epi16(10);
    __m128i h = _mm_unpacklo_epi16(x, x);
    __m128i l = _mm_unpackhi_epi16(x, x);
    h = _mm_mulhi_epu16(_mm_mulhi_epu16(_mm_unpacklo_epi32(h, h), div), sh);
    l = _mm_mulhi_epu16(_mm_mulhi_epu16(_mm_unpacklo_epi32(l, l), div), sh);
    h = _mm_sub_epi16(h, _mm_slli_epi64(_mm_mullo_epi16(h, ten), 16));
    l = _mm_sub_epi16(l, _mm_slli_epi64(_mm_mullo_epi16(l, ten), 16));
    const __m128i d = _mm_packus_epi16(h, l);
    /* zero: bit j for a digit j that is 0. nd is the highest bit of
     * (~zero << 1 | 1) over 17 bits, 0 when every digit is 0; 31 ^ clz is
     * one bsr. */
    const unsigned zero = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(d, _mm_setzero_si128()));
    digits16 g;
    g.text = _mm_add_epi8(d, _mm_set1_epi8('0'));
    g.nd = 31 ^ __builtin_clz((zero << 1) ^ 0x1ffffu);
    return g;
}

static inline void store16(char *p, const digits16 *g)
{
    _mm_storeu_si128((__m128i *)(void *)p, g->text);
}

/* The 16 digits at p + 1 with the point after the first E: 17 bytes. */
static inline void store16_point(char *p, const digits16 *g, int e)
{
    const point_masks *pm = &point_table[e];
    const __m128i a = g->text;
    const __m128i keep = _mm_loadu_si128((const __m128i *)(const void *)pm->keep);
    const __m128i rest = _mm_loadu_si128((const __m128i *)(const void *)pm->rest);
    const __m128i dot = _mm_loadu_si128((const __m128i *)(const void *)pm->dot);
    const __m128i text = _mm_or_si128(_mm_or_si128(_mm_and_si128(a, keep),
                                                   _mm_and_si128(_mm_slli_si128(a, 1), rest)),
                                      dot);
    _mm_storeu_si128((__m128i *)(void *)(p + 1), text);
    p[17] = (char)(_mm_extract_epi16(a, 7) >> 8);
}
#else
/* Without SSE2 (or built with -DGD_FORMAT_SCALAR, which is how this path
 * was checked: test_format passes on it too).
 * Digits 2..17 of R, the first in the lowest byte of w1 (memcpy's order on
 * x86-64), and the number nd of them up to the last that is not '0'. */
typedef struct {
    uint64_t w1, w2;
    int nd;
} digits16;

/* The 8 decimal digits of v < 10^8 as 8 ASCII bytes in a word, the first
 * digit in the lowest byte, built in registers: v splits into two 4-digit
 * halves in 32-bit lanes, each into two 2-digit quarters in 16-bit lanes,
 * each into two digits in bytes; the divisions are products, exact for the
 * lanes' ranges (x / 100 = (x 10486) >> 20 for x < 10^4, x / 10 =
 * (x 103) >> 10 for x < 100), and no lane's product reaches the next
 * lane's bits. */
static inline uint64_t digits8_word(uint32_t v)
{
    uint64_t x = (uint64_t)(v / 10000u) | (uint64_t)(v % 10000u) << 32;
    uint64_t hi = ((x * 10486u) >> 20) & UINT64_C(0x0000007F0000007F);
    x = hi | (x - hi * 100u) << 16;
    hi = ((x * 103u) >> 10) & UINT64_C(0x000F000F000F000F);
    x = hi | (x - hi * 10u) << 8;
    return x | UINT64_C(0x3030303030303030);
}

static inline digits16 make_digits16(uint32_t a, uint32_t b)
{
    digits16 g;
    g.w1 = digits8_word(a);
    g.w2 = digits8_word(b);
    const uint64_t z1 = g.w1 ^ UINT64_C(0x3030303030303030);
    const uint64_t z2 = g.w2 ^ UINT64_C(0x3030303030303030);
    g.nd = z2 != 0 ? 16 - __builtin_clzll(z2) / 8 : z1 != 0 ? 8 - __builtin_clzll(z1) / 8 : 0;
    return g;
}

static inline void store16(char *p, const digits16 *g)
{
    memcpy(p, &g->w1, 8);
    memcpy(p + 8, &g->w2, 8);
}

static inline void store16_point(char *p, const digits16 *g, int e)
{
    const point_masks *pm = &point_table[e];
    const u128 keep = (u128)pm->keep[1] << 64 | pm->keep[0];
    const u128 rest = (u128)pm->rest[1] << 64 | pm->rest[0];
    const u128 dot = (u128)pm->dot[1] << 64 | pm->dot[0];
    const u128 a = (u128)g->w2 << 64 | g->w1;
    const u128 text = (a & keep) | ((a << 8) & rest) | dot;
    const uint64_t t1 = (uint64_t)text, t2 = (uint64_t)(text >> 64);
    memcpy(p + 1, &t1, 8);
    memcpy(p + 9, &t2, 8);
    p[17] = (char)(g->w2 >> 56);
}
#endif

/* "e+XX", "e-XX" or "e-XXX" for E in [-324, 308] in the low bytes, the
 * length in the top byte. */
#define EXP_MIN (-324)
#define EXP_MAX 308
static uint64_t exp_table[EXP_MAX - EXP_MIN + 1];

static void layout_init(void)
{
    for (int e = 0; e <= 16; e++) {
        const u128 ones = ~(u128)0;
        const u128 keep = e == 0 ? 0 : ones >> (128 - 8 * e);
        const u128 dot_byte = e < 16 ? (u128)0xff << (8 * e) : 0;
        const u128 rest = ~(keep | dot_byte), dot = e < 16 ? (u128)'.' << (8 * e) : 0;
        point_table[e] = (point_masks){{(uint64_t)keep, (uint64_t)(keep >> 64)},
                                       {(uint64_t)rest, (uint64_t)(rest >> 64)},
                                       {(uint64_t)dot, (uint64_t)(dot >> 64)}};
    }
    for (int e = EXP_MIN; e <= EXP_MAX; e++) {
        char text[8] = {0};
        const int n = snprintf(text, sizeof text, "e%c%02d", e < 0 ? '-' : '+', e < 0 ? -e : e);
        assert(n == 4 || n == 5);
        uint64_t w = (uint64_t)n << 56;
        for (int i = 0; i < n; i++)
            w |= (uint64_t)(unsigned char)text[i] << (8 * i);
        exp_table[e - EXP_MIN] = w;
    }
}

/* Writes sign, R's 17 digits at exponent E in the %.<precision>g layout
 * (precision 15..17; for 15 and 16 the digits past the precision's are
 * zeros, and fixed notation ends at E = precision - 1) into buf, which has
 * GD_FORMAT_DOUBLE17_ROOM bytes of room; returns the length.
 * Why this way: every byte is stored by a fixed-size store from registers,
 * some past the text (at most 27 bytes from buf are written), whatever the
 * point's place and the trailing zeros; the length is arithmetic. The only
 * branches are the three layouts, which follow a column of response.csv
 * (a branch on data, the point's place or the trailing zeros, mispredicts
 * on every row). An earlier version composed the text in a local array
 * and copied it out, and that copy's 16-byte load of bytes just written by
 * narrower stores could not be served from the store buffer (perf put a
 * sixth of the time on that load): nothing stored here is loaded back. */
static inline size_t place_p(char *buf, int negative, char c0, const digits16 *gp, int e,
                             int precision)
{
    const digits16 g = *gp;
    char *p = buf;
    *p = '-';
    p += negative;
    if ((unsigned)e < (unsigned)precision) {
        p[0] = c0;
        store16_point(p, &g, e);
        p += g.nd > e ? g.nd + 2 : e + 1;         /* no point in an integer */
    } else if (e >= -4 && e < 0) {
        memcpy(p, "0.000000", 8);                 /* "0." and -e - 1 zeros */
        p[1 - e] = c0;
        store16(p + 2 - e, &g);
        p += 2 - e + g.nd;
    } else {
        p[0] = c0;
        p[1] = '.';
        store16(p + 2, &g);
        p += g.nd + 1 + (g.nd != 0);              /* no point when nothing follows */
        const uint64_t w = exp_table[e - EXP_MIN];
        memcpy(p, &w, 8);
        p += w >> 56;
    }
    *p = '\0';
    return (size_t)(p - buf);
}

/* R's first digit as a character, and its other 16 digits. */
static inline char split_digits(uint64_t r, digits16 *g)
{
    /* r / 10^8 first, then the 9-digit quotient in 32 bits: a shorter
     * chain than r / 10^16 and then the rest / 10^8. */
    const uint64_t q = r / 100000000u;            /* < 10^9 + 1 */
    const uint32_t b = (uint32_t)(r - q * 100000000u);
    const uint32_t d0 = (uint32_t)q / 100000000u;
    *g = make_digits16((uint32_t)q - d0 * 100000000u, b);
    return (char)('0' + d0);
}

/* The %.17g layout. */
static inline size_t place(char *buf, int negative, char c0, const digits16 *gp, int e)
{
    return place_p(buf, negative, c0, gp, e, 17);
}

/* R's text in the %.<precision>g layout (place_p). */
static inline size_t layout_p(char *buf, int negative, uint64_t r, int e, int precision)
{
    digits16 g;
    const char c0 = split_digits(r, &g);
    return place_p(buf, negative, c0, &g, e, precision);
}

static inline size_t layout(char *buf, int negative, uint64_t r, int e)
{
    digits16 g;
    const char c0 = split_digits(r, &g);
    return place(buf, negative, c0, &g, e);
}

/* ------------------------------------------------- the digits, 4 at once */

#if GD_FORMAT_AVX2
/* Digits 2..9 of r (in [10^16, 10^17)) in the low 32 bits, 10..17 in the
 * high 32; its first digit as a character into *c0. */
static inline uint64_t halves(uint64_t r, char *c0)
{
    const uint64_t q = r / 100000000u;
    const uint32_t d0 = (uint32_t)q / 100000000u;
    *c0 = (char)('0' + d0);
    return ((uint32_t)q - d0 * 100000000u) | (uint64_t)(uint32_t)(r - q * 100000000u) << 32;
}

/* Four copies of each 4-digit value (times 4) in 16-bit lanes into its
 * four digits: make_digits16's last step on 256 bits. */
__attribute__((target("avx2"))) static inline __m256i quarter_digits(__m256i x, __m256i div,
                                                                      __m256i sh)
{
    const __m256i t = _mm256_mulhi_epu16(_mm256_mulhi_epu16(x, div), sh);
    return _mm256_sub_epi16(t, _mm256_slli_epi64(_mm256_mullo_epi16(t, _mm256_set1_epi16(10)),
                                                 16));
}

/* split_digits of r[0..m-1], the 16 digits of four numbers in one
 * 256-bit pass: make_digits16's arithmetic (each 8-digit half into two
 * 4-digit quarters, each quarter into four digits by two multiply-highs)
 * on eight halves at once. The halves sit in 32-bit lanes in the order
 * a0 b0 a2 b2 | a1 b1 a3 b3 (a: digits 2..9 of a number, b: 10..17), so
 * that the in-lane unpacks leave numbers 0 and 1 in the two 128-bit lanes
 * of one result and 2 and 3 in the other. x / 10^4 = (x 0xd1b71759) >> 45
 * in 64 bits: one multiply for the even lanes, one after a shift by 32 for
 * the odd (whose quotient lands in its lane by >> 13 and a blend); x -
 * 10^4 q by a 16-bit multiply-add (q < 2^14). The division of R by 10^8
 * stays scalar (AVX2 has no 64-bit multiply-high), and so do the decide
 * and place passes: compiling the whole row for AVX2 and BMI2 with this
 * pass inlined was slower (0.96 of the SSE2 path's time, against 0.92 for
 * this; interleaved runs on response.csv's values, README Speed). m need
 * not be a multiple of four: the rest take make_digits16. */
__attribute__((target("avx2"), noinline)) static void digits_avx2(const uint64_t *r, size_t m,
                                                                  digits16 *g, char *c0)
{
    const __m256i inv = _mm256_set1_epi32((int)0xd1b71759u);
    const __m256i tenk = _mm256_set1_epi32(10000);
    const __m256i div = _mm256_set_epi16(-32768, 13108, 5243, 8389, -32768, 13108, 5243, 8389,
                                         -32768, 13108, 5243, 8389, -32768, 13108, 5243, 8389);
    const __m256i sh = _mm256_set_epi16(-32768, 1 << 13, 1 << 11, 1 << 7, -32768, 1 << 13,
                                        1 << 11, 1 << 7, -32768, 1 << 13, 1 << 11, 1 << 7,
                                        -32768, 1 << 13, 1 << 11, 1 << 7);
    const __m256i zero = _mm256_setzero_si256(), ascii = _mm256_set1_epi8('0');
    size_t i = 0;
    for (; i + 4 <= m; i += 4) {
        /* The halves from registers: eight 32-bit stores read back as one
         * 256-bit load cannot be forwarded from the store buffer (perf put
         * a quarter of the pass on that load, and the pass was slower than
         * SSE2's). Splitting R in the vector unit too (q = R / 10^8 from
         * doubles, corrected by the sign of R - 10^8 q) was no faster. */
        const long long w0 = (long long)halves(r[i], &c0[i]);
        const long long w1 = (long long)halves(r[i + 1], &c0[i + 1]);
        const long long w2 = (long long)halves(r[i + 2], &c0[i + 2]);
        const long long w3 = (long long)halves(r[i + 3], &c0[i + 3]);
        const __m128i lo = _mm_insert_epi64(_mm_cvtsi64_si128(w0), w2, 1);
        const __m128i hi = _mm_insert_epi64(_mm_cvtsi64_si128(w1), w3, 1);
        const __m256i x8 = _mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1);
        const __m256i qe = _mm256_srli_epi64(_mm256_mul_epu32(x8, inv), 45);
        const __m256i qo =
            _mm256_srli_epi64(_mm256_mul_epu32(_mm256_srli_epi64(x8, 32), inv), 13);
        const __m256i q = _mm256_blend_epi32(qe, qo, 0xaa);
        const __m256i rem = _mm256_sub_epi32(x8, _mm256_madd_epi16(q, tenk));
        const __m256i x = _mm256_slli_epi32(_mm256_or_si256(q, _mm256_slli_epi32(rem, 16)), 2);
        const __m256i h = _mm256_unpacklo_epi16(x, x), l = _mm256_unpackhi_epi16(x, x);
        /* n01: numbers 0 | 1, n23: 2 | 3, the digits as bytes 0..9 (no
         * array of the four quarters: GCC kept one on the stack). */
        const __m256i n01 =
            _mm256_packus_epi16(quarter_digits(_mm256_unpacklo_epi32(h, h), div, sh),
                                quarter_digits(_mm256_unpackhi_epi32(h, h), div, sh));
        const __m256i n23 =
            _mm256_packus_epi16(quarter_digits(_mm256_unpacklo_epi32(l, l), div, sh),
                                quarter_digits(_mm256_unpackhi_epi32(l, l), div, sh));
        const unsigned z01 = (unsigned)_mm256_movemask_epi8(_mm256_cmpeq_epi8(n01, zero));
        const unsigned z23 = (unsigned)_mm256_movemask_epi8(_mm256_cmpeq_epi8(n23, zero));
        const __m256i t01 = _mm256_add_epi8(n01, ascii), t23 = _mm256_add_epi8(n23, ascii);
        g[i].text = _mm256_castsi256_si128(t01);
        g[i + 1].text = _mm256_extracti128_si256(t01, 1);
        g[i + 2].text = _mm256_castsi256_si128(t23);
        g[i + 3].text = _mm256_extracti128_si256(t23, 1);
        /* As make_digits16: the highest non-zero digit over 16 bits each. */
        g[i].nd = 31 ^ __builtin_clz(((z01 & 0xffffu) << 1) ^ 0x1ffffu);
        g[i + 1].nd = 31 ^ __builtin_clz(((z01 >> 16) << 1) ^ 0x1ffffu);
        g[i + 2].nd = 31 ^ __builtin_clz(((z23 & 0xffffu) << 1) ^ 0x1ffffu);
        g[i + 3].nd = 31 ^ __builtin_clz(((z23 >> 16) << 1) ^ 0x1ffffu);
    }
    for (; i < m; i++)
        c0[i] = split_digits(r[i], &g[i]);
}

static bool avx2_usable(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
}
#else
static bool avx2_usable(void)
{
    return false;
}
#endif

gd_format_path gd_format_set_path(gd_format_path path)
{
    ensure_tables();
    if (path == GD_FORMAT_PATH_AUTO)
        path = avx2_usable() ? GD_FORMAT_PATH_AVX2 : GD_FORMAT_PATH_BASE;
    if (path == GD_FORMAT_PATH_AVX2 && !avx2_usable())
        return (gd_format_path)atomic_load_explicit(&digits_path, memory_order_relaxed);
    atomic_store_explicit(&digits_path, path, memory_order_relaxed);
    return path;
}

gd_format_path gd_format_path_in_use(void)
{
    ensure_tables();
    return (gd_format_path)atomic_load_explicit(&digits_path, memory_order_relaxed);
}

/* ------------------------------------------------------------ public API */

static void ensure_tables(void)
{
    if (!atomic_load_explicit(&pow10_ready, memory_order_acquire))
        pthread_once(&pow10_once, pow10_init);
}

/* What the fast path decides for x: DECIDED with R in [1e16, 1e17) and E
 * (after rounding) in *r, *e; ZERO for 0 and -0; UNDECIDED for snprintf.
 * The tables must exist (ensure_tables). */
enum { DECIDED, ZERO, UNDECIDED };

/* As decide, with *side the sign of D - R (D = |x| 10^(16-E), R the
 * rounded 17 digits): 1 above, -1 below, 0 where this does not know
 * (D within 1/32 of R, D = R included). decide is this with *side unused,
 * which the compiler drops. */
static inline __attribute__((always_inline)) int decide_side(uint64_t bits, uint64_t *r_out,
                                                             int *e_out, int *side)
{
    *side = 0;
    const uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);
    const int biased = (int)((bits >> 52) & 0x7ff);
    uint64_t mn;                                  /* M in [2^63, 2^64) */
    int l2;                                       /* floor(log2 |x|) */
    if (biased != 0) {
        mn = (frac | (UINT64_C(1) << 52)) << 11;
        l2 = biased - 1023;
    } else {
        if (frac == 0) {
            *r_out = TEN16;                       /* harmless digits */
            *e_out = 0;
            return ZERO;
        }
        const int lz = __builtin_clzll(frac);
        mn = frac << lz;
        l2 = -1074 + 63 - lz;
    }
    /* E exactly: E0, or E0 + 1 from the power of ten inside the binade. */
    const binade_entry *be = &binade_table[l2 - L2_MIN];
    const binade_choice *pe = &be->c[mn >= be->ten_above];
    /* t = -(b + q) - 64 is in [70, 74] (see the top); M's low 11 bits are
     * zero, so M >> (t - 70) is exact and gives t = 70 whatever x:
     * D 2^70 = H + (L + M theta)/2^64 for that M. */
    const uint64_t m70 = mn >> pe->shift;
    const u128 h1 = (u128)m70 * pe->hi;
    /* R = (H + 2^69) >> 70 (N < 2^57, so hh + 2^5 does not overflow); fs:hl
     * are the low 70 bits of H + 2^69. H = h1 + floor(m70 lo / 2^64) lies
     * in [h1, h1 + 2^64): when bits 64..69 of h1 + 2^69 are 1..61, those
     * of H + 2^69 are 1..62, so R is h1's and neither a tie (fs = 0) nor
     * undecided (fs 0 or 63): the second product is skipped (61 of 64
     * numbers; a branch the predictor misses about 1 time in 20, cheaper
     * than the product, its carries and the tests after it). */
    const uint64_t fs1 = ((uint64_t)(h1 >> 64) + 32u) & 63u;
    if (fs1 - 1u < 61u) {
        /* D 2^6 lies in [h1 / 2^64, h1 / 2^64 + 1 + 2^-63) and h1 / 2^64 in
         * [T, T + 1) (T = h1 >> 64 = 64 R + fs1 - 32), so D 2^6 - R 2^6 in
         * [fs1 - 32, fs1 - 30 + 2^-63). */
        *side = fs1 >= 33u ? 1 : fs1 <= 29u ? -1 : 0;
        const uint64_t r = ((uint64_t)(h1 >> 64) + 32u) >> 6;
        const int carry = r == TEN17;
        *r_out = carry ? TEN16 : r;
        *e_out = pe->e + carry;
        return DECIDED;
    }
    const u128 lo = (u128)m70 * pe->lo;
    const u128 h = h1 + (uint64_t)(lo >> 64);
    const uint64_t hh = (uint64_t)(h >> 64), hl = (uint64_t)h;
    uint64_t r = (hh + 32u) >> 6;
    const uint64_t fs = (hh + 32u) & 63u;
    /* D 2^70 - R 2^70 = fs 2^64 + hl - 2^69 + (what the products left out,
     * in [0, 2)): this branch runs for fs near 0 or 63, far from 32. */
    *side = fs >= 33u ? 1 : fs <= 30u ? -1 : 0;
    if (pe->exact) {
        /* theta = 0: D 2^70 = H + L/2^64 exactly; F = 2^69, L = 0 is an
         * exact tie, and R = N + 1 then goes to even. */
        const uint64_t tie_down = (fs | hl | (uint64_t)lo) == 0 ? r & 1u : 0u;
        r -= tie_down;
        if (tie_down)
            *side = 1;                            /* D = R + 1/2, R the even one below */
    } else if ((fs | hl) == 0 || ((fs ^ 63u) | ~hl) == 0) {
        *r_out = TEN16;
        *e_out = 0;
        return UNDECIDED;                         /* F in {2^69 - 1, 2^69} */
    }
    const int carry = r == TEN17;                 /* 99999999999999999.5 and up */
    *r_out = carry ? TEN16 : r;
    *e_out = pe->e + carry;
    return DECIDED;
}

static inline __attribute__((always_inline)) int decide(uint64_t bits, uint64_t *r_out,
                                                        int *e_out)
{
    int side;
    return decide_side(bits, r_out, e_out, &side);
}

/* The fast path into buf of GD_FORMAT_DOUBLE17_ROOM bytes; 0 when undecided. */
static inline size_t fast_room(double x, char *buf)
{
    uint64_t bits, r;
    int e;
    memcpy(&bits, &x, sizeof bits);
    const int negative = (int)(bits >> 63);
    const int st = decide(bits, &r, &e);
    if (st == DECIDED)
        return layout(buf, negative, r, e);
    if (st == UNDECIDED)
        return 0;
    char *p = buf;
    *p = '-';
    p += negative;
    memcpy(p, "0", 2);
    return (size_t)(p + 1 - buf);
}



/* snprintf's text tmp (NUL-terminated) with the locale's decimal point
 * made '.', into out of GD_FORMAT_DOUBLE17_MAX + 1 bytes at least; its
 * length. */
static size_t point_to_dot(char *tmp, char *out)
{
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
    memcpy(out, tmp, len + 1);             /* the fallback writes only len + 1 bytes */
    return len;
}

/* snprintf decides; it writes the locale's decimal point, the contract '.'.
 * buf has GD_FORMAT_DOUBLE17_MAX + 1 bytes of room at least. */
static size_t by_snprintf(double x, char *buf)
{
    char tmp[64];
    int n = snprintf(tmp, sizeof tmp, "%.17g", x);
    assert(n > 0 && (size_t)n < sizeof tmp);
    return point_to_dot(tmp, buf);
}

size_t gd_format_double17_fallback(double x, char *buf)
{
    return by_snprintf(x, buf);
}

size_t gd_format_double17_fast(double x, char *buf)
{
    assert(isfinite(x) && buf != NULL);
    ensure_tables();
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
    assert(isfinite(x) && buf != NULL);
    ensure_tables();
    size_t len = fast_room(x, buf);
    return len > 0 ? len : by_snprintf(x, buf);
}

/* In three passes over up to ROW_CHUNK numbers: decide every R and E,
 * make every number's digits, then place them. Each number's chain (the
 * table loads, the products, the divisions, the SIMD digits, the length)
 * is some 60 cycles of latency and 130 instructions, so one number after
 * another in a single loop kept hardly two in the out-of-order window;
 * the passes' iterations are independent, and the core overlaps them
 * (17.9 -> 15.7 ns a number on response.csv's values, thread CPU time). */
#define ROW_CHUNK 16

size_t gd_format_doubles17_room(const double *x, size_t n, char *buf)
{
    assert(x != NULL && n > 0);
    ensure_tables();
    /* The digits pass is the only difference between the paths (see
     * digits_avx2 for why the rest stays baseline). */
    const bool wide = atomic_load_explicit(&digits_path, memory_order_relaxed) ==
                      GD_FORMAT_PATH_AVX2;
    (void)wide;                                   /* without GD_FORMAT_AVX2 */
    char *p = buf;
    for (size_t at = 0; at < n; at += ROW_CHUNK) {
        const size_t m = n - at < ROW_CHUNK ? n - at : ROW_CHUNK;
        uint64_t r[ROW_CHUNK];
        int e[ROW_CHUNK], st[ROW_CHUNK];
        for (size_t i = 0; i < m; i++) {
            uint64_t bits;                        /* no array of these: GCC copied */
            memcpy(&bits, &x[at + i], sizeof bits);   /* it with rep movsq */
            st[i] = decide(bits, &r[i], &e[i]);
        }
        digits16 g[ROW_CHUNK];
        char c0[ROW_CHUNK];
#if GD_FORMAT_AVX2
        if (wide)
            digits_avx2(r, m, g, c0);
        else
#endif
            for (size_t i = 0; i < m; i++)
                c0[i] = split_digits(r[i], &g[i]);
        for (size_t i = 0; i < m; i++) {
            uint64_t bits;
            memcpy(&bits, &x[at + i], sizeof bits);
            const int negative = (int)(bits >> 63);
            size_t len;
            if (st[i] == DECIDED) {
                len = place(p, negative, c0[i], &g[i], e[i]);
            } else if (st[i] == ZERO) {
                p[0] = '-';
                p[negative] = '0';
                len = 1 + (size_t)negative;
            } else {
                len = by_snprintf(x[at + i], p);
            }
            p += len;
            *p++ = ',';                           /* the last one is taken back */
        }
    }
    *--p = '\0';
    return (size_t)(p - buf);
}

/* ------------------------------------- the shortest of %.15g .. %.17g */

/* 10^0 .. 10^22: every one an exact double (5^22 < 2^53). */
static const double exact_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* Whether q 10^j (q < 2^53, |j| <= 22) reads back as the positive double
 * with bits `want`. Clinger's fast path (W. D. Clinger, "How to read
 * floating point numbers accurately", PLDI 1990): q and 10^|j| are exact
 * doubles, so the one correctly rounded product or quotient is the double
 * nearest q 10^j, which is what strtod returns. */
static inline bool reads_back(uint64_t q, int j, uint64_t want)
{
    const double v = j >= 0 ? (double)q * exact_pow10[j] : (double)q / exact_pow10[-j];
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return bits == want;
}

/* The same for an even q below 2^54 (q / 2 is exact), as (q / 2)(2 10^j)
 * or (q / 2) / (10^|j| / 2): 2 10^j = 5^j 2^(j+1) and 10^|j| / 2 are
 * exact doubles for |j| <= 22 (5^22 < 2^53). */
static inline bool reads_back_even(uint64_t q, int j, uint64_t want)
{
    const double h = (double)(q / 2u);
    const double v = j >= 0 ? h * (2.0 * exact_pow10[j]) : h / (0.5 * exact_pow10[-j]);
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return bits == want;
}

#define TWO53 (UINT64_C(1) << 53)

/* Whether strtod reads text back as the positive double with bits want
 * (the sign of the text aside). */
static inline bool text_reads_back(const char *text, uint64_t want)
{
    const double v = strtod(text, NULL);
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return (bits & ~(UINT64_C(1) << 63)) == want;
}

/* Whether the p-digit decimal c 10^(e - p + 1) reads back as the positive
 * double with bits want: 1 (its text in buf, the length in *len), 0, or
 * -1 where Clinger's path cannot tell and by_strtod is false. */
static inline int candidate_reads_back(char *buf, int negative, uint64_t c, int e, int p,
                                       uint64_t want, bool by_strtod, size_t *len)
{
    const uint64_t to17 = p == 15 ? 100u : 10u;
    const int j = e - (p - 1);
    if (j >= -22 && j <= 22 && !(c >= TWO53 && (c & 1u))) {
        if (!(c < TWO53 ? reads_back(c, j, want) : reads_back_even(c, j, want)))
            return 0;
        *len = layout_p(buf, negative, c * to17, e, p);
        return 1;
    }
    if (!by_strtod)
        return -1;
    *len = layout_p(buf, negative, c * to17, e, p);
    return text_reads_back(buf, want) ? 1 : 0;
}

/* The fast path of gd_format_double_shortest: its text and length, or 0
 * where it cannot decide (then the caller asks snprintf and strtod).
 * R (17 digits) and E are %.17g's, exact (decide). Then:
 * - %.15g reads back iff one of the 15-digit decimals next to R / 100
 *   does: their spacing, 10^(E-14), is more than four times the width of
 *   the interval of reals that round to x (ulp(x) < 2.3e-16 x), so at most
 *   one decimal of 15 digits lies in it, and the nearest to x, %.15g's,
 *   does when any does. Which are next: round(D / 100) (D = |x| 10^(16-E),
 *   within 1/2 of R) is round(R / 100) unless R ends in 50, and then it is
 *   R / 100 or the one above; both are tried (one at most reads back).
 * - %.16g: the spacing 10^(E-15) may be narrower than the interval, so
 *   two decimals may read back and %.16g's must be found: round(D / 10) is
 *   round(R / 10) unless R ends in 5, where D's side of R (decide_side)
 *   decides. An odd decimal of 2^53 or more is not a double, so not one
 *   for Clinger's path either: snprintf's.
 * - %.17g: always reads back (17 digits separate the doubles).
 * Clinger's path needs |j| <= 22 (and an even decimal above 2^53); past
 * it the candidate's text is read back by strtod when by_strtod (which
 * the caller sets only where the locale's point is '.', the one the
 * layout writes) and x is normal, otherwise 0. Not subnormals: there the
 * rounding interval is wider than above, and both 15-digit candidates of
 * an R ending in 50 can read back (-0x0.00626168c7956p-1022 read back
 * from ...35e-311 and ...36e-311; %.15g is ...36), so the first that does
 * is not %.15g's. Why strtod: a case's numbers below 1e-8 or above 1e36
 * (mode shapes, small displacements) went through three snprintf and
 * strtod rounds, about a third of the time of writing the JSON files of
 * a short case (README, Speed, JSON numbers past Clinger's range); the
 * candidates are the same, and strtod is correctly rounded. */
static size_t shortest_fast(double x, char *buf, int *tried16, bool by_strtod)
{
    uint64_t bits, r;
    int e, side;
    memcpy(&bits, &x, sizeof bits);
    const int negative = (int)(bits >> 63);
    const uint64_t want = bits & ~(UINT64_C(1) << 63);
    *tried16 = 0;
    by_strtod = by_strtod && (want >> 52) != 0;    /* normal */
    const int st = decide_side(bits, &r, &e, &side);
    if (st == ZERO) {
        char *p = buf;
        *p = '-';
        p += negative;
        memcpy(p, "0", 2);
        return (size_t)(p + 1 - buf);
    }
    if (st != DECIDED)
        return 0;
    /* 15 digits: the candidates next to R / 100, q 10^(E15 - 14) each. */
    const uint64_t q15 = r / 100u, rem15 = r - q15 * 100u;
    const uint64_t cand[2] = {rem15 == 50u ? q15 : q15 + (rem15 > 50u), q15 + 1u};
    for (int i = 0; i < (rem15 == 50u ? 2 : 1); i++) {
        uint64_t c = cand[i];
        int e15 = e;
        if (c == UINT64_C(1000000000000000)) {   /* R of 99999999999999950 and up */
            c /= 10u;
            e15++;
        }
        size_t len;
        const int k = candidate_reads_back(buf, negative, c, e15, 15, want, by_strtod, &len);
        if (k != 0)
            return k > 0 ? len : 0;
    }
    /* 16 digits: round(D / 10), which is round(R / 10) unless R ends in 5;
     * then D's side of R decides (a tie, D = R, or a side decide_side does
     * not know, is snprintf's). */
    *tried16 = 1;
    const uint64_t q16 = r / 10u, rem16 = r - q16 * 10u;
    if (rem16 == 5u && side == 0)
        return 0;
    uint64_t c16 = q16 + (rem16 == 5u ? side > 0 : rem16 > 5u);
    int e16 = e;
    if (c16 == TEN16) {                            /* R of 99999999999999995 and up */
        c16 /= 10u;
        e16++;
    }
    size_t len;
    const int k = candidate_reads_back(buf, negative, c16, e16, 16, want, by_strtod, &len);
    if (k != 0)
        return k > 0 ? len : 0;
    return layout(buf, negative, r, e);            /* %.17g, which always reads back */
}

size_t gd_format_double_shortest_fast(double x, char *buf)
{
    assert(isfinite(x) && buf != NULL);
    ensure_tables();
    char out[GD_FORMAT_DOUBLE17_ROOM];
    int tried16;
    const size_t len = shortest_fast(x, out, &tried16, false);
    if (len > 0)
        memcpy(buf, out, len + 1);
    return len;
}

size_t gd_format_double_shortest(double x, char *buf)
{
    assert(isfinite(x) && buf != NULL);
    ensure_tables();
    char out[GD_FORMAT_DOUBLE17_ROOM];
    int tried16;
    /* nl_langinfo, not localeconv: localeconv fills a whole struct lconv
     * on each call, 1.8 % of a short study's instructions. */
    const char *point = nl_langinfo(RADIXCHAR);
    const bool dot = point == NULL || strcmp(point, ".") == 0;
    size_t len = shortest_fast(x, out, &tried16, dot);
    /* Otherwise snprintf and strtod decide (in the locale's notation, which
     * reads back its own), from the first precision not yet ruled out. */
    for (int digits = tried16 ? 16 : 15; len == 0 && digits <= 17; digits++) {
        char tmp[64];
        const int n = snprintf(tmp, sizeof tmp, "%.*g", digits, x);
        assert(n > 0 && (size_t)n < sizeof tmp);
        const double back = strtod(tmp, NULL);
        if (digits == 17 || memcmp(&back, &x, sizeof x) == 0)
            len = point_to_dot(tmp, out);
    }
    memcpy(buf, out, len + 1);
    return len;
}
