/* gdr_png_fast.c — an opaque image as an 8-bit RGB PNG, encoded by hand:
 * the Up filter on every row (None on the first), then a deflate stream
 * (RFC 1951) whose matches are found two ways only: runs, a byte repeated
 * (distance 1), a pixel (3) or a filtered row (one row back), compared 8
 * bytes a step; and, where no run is long, the one earlier position
 * whose 4 bytes hashed alike (a table of 2^14 positions, no chains: the
 * repeated glyphs of a figure's labels). Each block of 128 KiB has its
 * own dynamic Huffman code built from its token counts, length-limited
 * to 15 bits; a block that would come out bigger than its bytes is stored
 * instead. The rows are filtered a block at a time into a buffer that
 * keeps deflate's 32 KiB window before the block (the whole image
 * filtered first was a fresh 1-1.4 MB for every image: the report's
 * 640x480 frames 3.6 -> 2.1 ms an image with the window). zlib's adler32
 * (and adler32_combine for the runs of zeros) and crc32 make the
 * checksums; the chunks are IHDR, one tEXt or iTXt per text, one IDAT,
 * IEND.
 *
 * Why by hand: zlib's fastest level (1, deflate_fast) hashes every
 * position and follows hash chains, and libpng filters and copies row by
 * row; on these images (figures on white, 3D frames on a flat
 * background: Up filtered, long runs of zero bytes) a run scan finds most
 * of what the chains find. Re-encoding the same pixels (CPU time, best of
 * 7, interleaved, load average 3 on the 2 cores), against libpng at zlib
 * level 1 with the Up filter: an animation's 96 images of 800x600,
 * 5.5-6.1 -> 2.4-3.3 ms an image and 7.19 -> 6.67 MB; the report's 26
 * figures, 10.1-10.7 -> 3.7-4.0 ms and 2.64 -> 2.40 MB; the report's
 * animation's 48 (640x480), 4.2-5.0 -> 1.7-2.5 ms and 2.78 -> 2.61 MB.
 * zlib's own knobs did not help (Z_RLE: the same CPU, 1.33-1.39x the
 * bytes; Z_HUFFMAN_ONLY: 3.7x the CPU; memLevel 9, a 1 MiB buffer,
 * deflate called directly: within 10 %). README "Speed", "The report's
 * figures".
 *
 * Deterministic: the same pixels and texts give the same bytes (no clock,
 * no tIME, ties in the Huffman construction broken by symbol number).
 *
 * Does not: interlace, write alpha (gdr_png.c keeps libpng for any image
 * with a transparent pixel, and for a text key libpng would rewrite),
 * compress the texts, choose filters row by row, or search hash chains.
 */
#include "gdr_png_fast.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* Deflate's length and distance codes (RFC 1951, 3.2.5). */
static const uint16_t len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,
                                      15, 17, 19, 23, 27, 31, 35, 43, 51,  59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
static const uint8_t len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint16_t dist_base[30] = {1,    2,    3,    4,    5,    7,     9,     13,
                                       17,   25,   33,   49,   65,   97,    129,   193,
                                       257,  385,  513,  769,  1025, 1537,  2049,  3073,
                                       4097, 6145, 8193, 12289, 16385, 24577};
static const uint8_t dist_extra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                       6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
/* the order the code-length code's lengths are sent in (3.2.7) */
static const uint8_t cl_order[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                     11, 4,  12, 3, 13, 2, 14, 1, 15};

enum {
    N_LIT = 286,
    N_DIST = 30,
    MAX_BITS = 15,
    /* A run shorter than this stays literals: in these images a literal
     * zero costs 1-2 bits, a length and a distance 4-8. */
    MIN_RUN = 4,
    /* The filtered bytes one Huffman code covers: small enough for the
     * code to follow the image (background, then drawing), large enough
     * for the block header (some 60-90 bytes) not to matter. */
    BLOCK_BYTES = 1 << 17,
    /* deflate's window: how far back a match may reach */
    WINDOW = 32768,
    /* The hash table of earlier 4-byte strings: 2^14 entries (64 KiB). */
    HASH_BITS = 14,
    /* A run this long is taken as it is, without looking in the table. */
    HASH_BELOW = 8
};

/* A token: a literal byte (0..255), or a match: bit 31 set, the distance
 * (1..32768) in bits 8-23, length - 3 in bits 0-7. */
#define TOK_RUN 0x80000000u

static inline uint64_t load64(const uint8_t *p)
{
    uint64_t v;
    memcpy(&v, p, sizeof v);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    v = __builtin_bswap64(v);
#endif
    return v;
}

/* How many bytes from p equal those from q, at most lim; both may be read
 * 8 bytes past lim (the buffer is padded). */
static inline size_t run_length(const uint8_t *p, const uint8_t *q, size_t lim)
{
    size_t n = 0;
    while (n < lim) {
        uint64_t x = load64(p + n) ^ load64(q + n);
        if (x != 0) {
            n += (size_t)__builtin_ctzll(x) >> 3;
            return n < lim ? n : lim;
        }
        n += 8;
    }
    return lim;
}

/* ---- the bit writer: LSB first, 32 bits at a time ---- */

typedef struct {
    uint8_t *out;
    uint64_t buf;
    unsigned n;
} bits_w;

static inline void put_bits(bits_w *w, uint64_t v, unsigned n)
{
    w->buf |= v << w->n;
    w->n += n;
    if (w->n >= 32) {
        uint32_t lo = (uint32_t)w->buf;
        w->out[0] = (uint8_t)lo;
        w->out[1] = (uint8_t)(lo >> 8);
        w->out[2] = (uint8_t)(lo >> 16);
        w->out[3] = (uint8_t)(lo >> 24);
        w->out += 4;
        w->buf >>= 32;
        w->n -= 32;
    }
}

/* to the next byte boundary, the last bits padded with zeros */
static void flush_bits(bits_w *w)
{
    while (w->n > 0) {
        *w->out++ = (uint8_t)w->buf;
        w->buf >>= 8;
        w->n = w->n > 8 ? w->n - 8 : 0;
    }
    w->buf = 0;
}

/* ---- Huffman code lengths ---- */

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Code lengths of minimum redundancy for a[0..m-1], frequencies sorted
 * ascending, computed in place (a[i] becomes the length of the i-th):
 * Moffat and Katajainen, "In-place calculation of minimum-redundancy
 * codes", WADS 1995, LNCS 955, pp. 393-402. m >= 2. */
static void min_redundancy(uint32_t *a, int m)
{
    /* first pass, left to right: pair the two smallest of the leaves and
     * the internal nodes made so far; each node's slot keeps its weight,
     * then its parent's index */
    a[0] += a[1];
    int root = 0, leaf = 2;
    for (int next = 1; next < m - 1; ++next) {
        if (leaf >= m || a[root] < a[leaf]) {
            a[next] = a[root];
            a[root++] = (uint32_t)next;
        } else {
            a[next] = a[leaf++];
        }
        if (leaf >= m || (root < next && a[root] < a[leaf])) {
            a[next] += a[root];
            a[root++] = (uint32_t)next;
        } else {
            a[next] += a[leaf++];
        }
    }
    /* second pass, right to left: the internal nodes' depths */
    a[m - 2] = 0;
    for (int next = m - 3; next >= 0; --next)
        a[next] = a[a[next]] + 1;
    /* third pass: the leaves' depths, the deepest first */
    int avail = 1, used = 0, depth = 0, next = m - 1;
    root = m - 2;
    while (avail > 0) {
        while (root >= 0 && (int)a[root] == depth) {
            ++used;
            --root;
        }
        while (avail > used) {
            a[next--] = (uint32_t)depth;
            --avail;
        }
        avail = 2 * used;
        ++depth;
        used = 0;
    }
}

/* Lengths (<= max_bits) of a complete prefix code for the n symbols'
 * frequencies; a symbol of frequency 0 gets 0, and when fewer than two
 * have any, one or two get length 1 so that the code stays complete (what
 * strict inflaters want). */
static void code_lengths(const uint32_t *freq, int n, int max_bits, uint8_t *len)
{
    uint64_t key[N_LIT];
    uint32_t a[N_LIT];
    int m = 0;
    memset(len, 0, (size_t)n);
    for (int s = 0; s < n; ++s)
        if (freq[s] > 0)
            key[m++] = (uint64_t)freq[s] << 16 | (uint64_t)s;
    if (m < 2) {
        int s0 = m == 1 ? (int)(key[0] & 0xffff) : 0;
        len[s0] = 1;
        len[s0 == 0 ? 1 : 0] = 1;
        return;
    }
    qsort(key, (size_t)m, sizeof key[0], cmp_u64);
    for (int i = 0; i < m; ++i)
        a[i] = (uint32_t)(key[i] >> 16);
    min_redundancy(a, m);
    if ((int)a[0] <= max_bits) { /* a[0], the rarest, is the longest */
        for (int i = 0; i < m; ++i)
            len[key[i] & 0xffff] = (uint8_t)a[i];
        return;
    }
    /* Too long: fold every length above max_bits into max_bits, then,
     * while the code is over-full (Kraft sum > 1), take one code of
     * max_bits away and split one shorter code into two a bit longer,
     * which lowers the sum by 2^-max_bits each time (the heuristic of
     * zlib's gen_bitlen, trees.c). The lengths then go out again to the
     * symbols in order of frequency, the longest to the rarest. */
    int count[N_LIT + 1] = {0};
    for (int i = 0; i < m; ++i)
        ++count[a[i] > (uint32_t)max_bits ? max_bits : (int)a[i]];
    uint64_t kraft = 0;
    for (int b = 1; b <= max_bits; ++b)
        kraft += (uint64_t)count[b] << (max_bits - b);
    while (kraft > (1ull << max_bits)) {
        --count[max_bits];
        for (int b = max_bits - 1; b > 0; --b) {
            if (count[b] > 0) {
                --count[b];
                count[b + 1] += 2;
                break;
            }
        }
        --kraft;
    }
    int i = 0;
    for (int b = max_bits; b >= 1; --b)
        for (int c = 0; c < count[b]; ++c)
            len[key[i++] & 0xffff] = (uint8_t)b;
}

/* Canonical codes for the lengths (3.2.2), bit-reversed for the LSB-first
 * writer. */
static void canonical_codes(const uint8_t *len, int n, uint16_t *code)
{
    int bl_count[MAX_BITS + 1] = {0};
    for (int s = 0; s < n; ++s)
        ++bl_count[len[s]];
    bl_count[0] = 0;
    unsigned next[MAX_BITS + 1];
    unsigned c = 0;
    for (int b = 1; b <= MAX_BITS; ++b) {
        c = (c + (unsigned)bl_count[b - 1]) << 1;
        next[b] = c;
    }
    for (int s = 0; s < n; ++s) {
        code[s] = 0;
        if (len[s] == 0)
            continue;
        unsigned v = next[len[s]]++, r = 0;
        for (int b = 0; b < len[s]; ++b)
            r |= ((v >> b) & 1u) << (len[s] - 1 - b);
        code[s] = (uint16_t)r;
    }
}

/* ---- one block ---- */

typedef struct {
    /* The filtered bytes: the last WINDOW bytes of the blocks before (all
     * that deflate's matches may reach), then the block, then 8 bytes of
     * padding; buf[0] is byte `base` of the image's filtered bytes. */
    const uint8_t *buf;
    size_t base;
    size_t row_bytes;   /* 1 + 3 * width */
    bool row_runs;      /* whether one row is within deflate's 32 KiB window */
    uint32_t *tok;      /* a token for every byte of the largest block */
    /* 1 << HASH_BITS: the last position (in the image, mod 2^32) whose 4
     * bytes had the hash, or 0 */
    uint32_t *head;
    uint8_t len_sym[256]; /* length - 3 -> length code - 257 */
    /* The adler32 of buf[0, adler_to), then adler_zeros zero bytes known
     * and not yet added: a run of zeros (most of a frame's background,
     * Up filtered) goes in through adler32_combine, in a few operations
     * instead of one a byte. */
    uLong adler;
    size_t adler_to, adler_zeros;
} enc;

/* the adler32 of n zero bytes: a stays 1, b grows by 1 a byte */
static void adler_add_zeros(enc *e)
{
    if (e->adler_zeros == 0)
        return;
    uLong z = (uLong)(e->adler_zeros % 65521u) << 16 | 1u;
    e->adler = adler32_combine(e->adler, z, (z_off_t)e->adler_zeros);
    e->adler_to += e->adler_zeros;
    e->adler_zeros = 0;
}

/* buf[at, at + n) is all zeros */
static void adler_zero_run(enc *e, size_t at, size_t n)
{
    if (at != e->adler_to + e->adler_zeros) {
        adler_add_zeros(e);
        e->adler = adler32_z(e->adler, e->buf + e->adler_to, at - e->adler_to);
        e->adler_to = at;
    }
    e->adler_zeros += n;
}

/* the adler32 up to buf[n] */
static void adler_upto(enc *e, size_t n)
{
    adler_add_zeros(e);
    e->adler = adler32_z(e->adler, e->buf + e->adler_to, n - e->adler_to);
    e->adler_to = n;
}

/* deflate's distance code for a distance 1..32768 */
static inline unsigned dist_sym(unsigned d)
{
    if (d <= 4)
        return d - 1;
    unsigned k = 31u - (unsigned)__builtin_clz(d - 1); /* 2..14 */
    return 2 * k + (((d - 1) >> (k - 1)) & 1u);
}

static inline uint32_t hash4(const uint8_t *p)
{
    uint32_t v;
    memcpy(&v, p, 4);
    return (v * 2654435761u) >> (32 - HASH_BITS);
}

/* The tokens of buf[from, to) into e->tok; their counts into lit and dist.
 * At each byte the longest of the three runs; when none is long, the
 * last earlier position whose 4 bytes hashed alike (one entry a hash, no
 * chain; positions entered only where a token starts). */
static size_t tokenise(enc *e, size_t from, size_t to, uint32_t *lit, uint32_t *dist)
{
    const uint8_t *b = e->buf;
    uint32_t *tok = e->tok, *head = e->head;
    size_t nt = 0, i = from;
    const size_t row = e->row_runs ? e->row_bytes : 0;
    if (i == 0) {
        tok[nt++] = b[0];
        ++lit[b[0]];
        i = 1;
    }
    while (i < to) {
        size_t lim = to - i < 258 ? to - i : 258;
        size_t best = 0, d = 1;
        if (lim >= MIN_RUN) {
            best = run_length(b + i, b + i - 1, lim);
            if (best < lim && i >= 3) {
                size_t l3 = run_length(b + i, b + i - 3, lim);
                if (l3 > best) {
                    best = l3;
                    d = 3;
                }
            }
            if (best < lim && row && i >= row) {
                size_t lr = run_length(b + i, b + i - row, lim);
                if (lr > best) {
                    best = lr;
                    d = row;
                }
            }
            if (best < HASH_BELOW) {
                uint32_t h = hash4(b + i);
                uint32_t here = (uint32_t)(e->base + i), c = head[h];
                head[h] = here;
                /* an entry from more than 2^32 bytes back may look near:
                 * the bytes compared below decide */
                size_t dh = (uint32_t)(here - c);
                if (c > 0 && dh >= 1 && dh <= 32768 && dh <= i) {
                    size_t lh = run_length(b + i, b + i - dh, lim);
                    if (lh > best + 1) {
                        best = lh;
                        d = dh;
                    }
                }
            }
        }
        if (best >= MIN_RUN) {
            tok[nt++] = TOK_RUN | (uint32_t)d << 8 | (uint32_t)(best - 3);
            ++lit[257 + e->len_sym[best - 3]];
            ++dist[dist_sym((unsigned)d)];
            if (d == 1 && b[i - 1] == 0 && best >= 32)
                adler_zero_run(e, i, best);
            i += best;
        } else {
            tok[nt++] = b[i];
            ++lit[b[i]];
            ++i;
        }
    }
    return nt;
}

/* The code-length code's symbols for the lengths (3.2.7): 0-15 as they
 * are, 16 (repeat the last 3-6 times), 17 (3-10 zeros), 18 (11-138
 * zeros), each with its extra bits' value in bits 8 and up. */
static int rle_lengths(const uint8_t *lens, int n, uint16_t *out)
{
    int k = 0, i = 0;
    while (i < n) {
        uint8_t l = lens[i];
        int run = 1;
        while (i + run < n && lens[i + run] == l)
            ++run;
        i += run;
        if (l == 0) {
            while (run >= 11) {
                int r = run < 138 ? run : 138;
                out[k++] = (uint16_t)(18 | (r - 11) << 8);
                run -= r;
            }
            if (run >= 3) {
                out[k++] = (uint16_t)(17 | (run - 3) << 8);
                run = 0;
            }
        } else {
            out[k++] = l;
            --run;
            while (run >= 3) {
                int r = run < 6 ? run : 6;
                out[k++] = (uint16_t)(16 | (r - 3) << 8);
                run -= r;
            }
        }
        while (run-- > 0)
            out[k++] = l;
    }
    return k;
}

static void put_stored(bits_w *w, const uint8_t *p, size_t n, bool last)
{
    do {
        size_t m = n < 65535 ? n : 65535;
        n -= m;
        put_bits(w, (last && n == 0) ? 1u : 0u, 3);
        flush_bits(w);
        w->out[0] = (uint8_t)m;
        w->out[1] = (uint8_t)(m >> 8);
        w->out[2] = (uint8_t)~m;
        w->out[3] = (uint8_t)(~m >> 8);
        memcpy(w->out + 4, p, m);
        w->out += 4 + m;
        p += m;
    } while (n > 0);
}

static void put_block(enc *e, bits_w *w, size_t from, size_t to, bool last)
{
    uint32_t lit[N_LIT] = {0}, dist[N_DIST] = {0};
    size_t nt = tokenise(e, from, to, lit, dist);
    lit[256] = 1; /* end of block */

    uint8_t lit_len[N_LIT], dist_len[N_DIST], lens[N_LIT + N_DIST], cl_len[19];
    code_lengths(lit, N_LIT, MAX_BITS, lit_len);
    code_lengths(dist, N_DIST, MAX_BITS, dist_len);
    int hlit = N_LIT, hdist = N_DIST;
    while (hlit > 257 && lit_len[hlit - 1] == 0)
        --hlit;
    while (hdist > 1 && dist_len[hdist - 1] == 0)
        --hdist;
    memcpy(lens, lit_len, (size_t)hlit);
    memcpy(lens + hlit, dist_len, (size_t)hdist);
    uint16_t cl_sym[N_LIT + N_DIST];
    int n_cl = rle_lengths(lens, hlit + hdist, cl_sym);
    uint32_t cl_freq[19] = {0};
    for (int k = 0; k < n_cl; ++k)
        ++cl_freq[cl_sym[k] & 0xff];
    code_lengths(cl_freq, 19, 7, cl_len);
    int hclen = 19;
    while (hclen > 4 && cl_len[cl_order[hclen - 1]] == 0)
        --hclen;

    /* the block's size both ways, in bits */
    uint64_t dyn = 3 + 14 + 3 * (uint64_t)hclen;
    for (int s = 0; s < 19; ++s)
        dyn += (uint64_t)cl_freq[s] * cl_len[s];
    dyn += 2 * (uint64_t)cl_freq[16] + 3 * (uint64_t)cl_freq[17] + 7 * (uint64_t)cl_freq[18];
    for (int s = 0; s < N_LIT; ++s)
        dyn += (uint64_t)lit[s] * (uint64_t)(lit_len[s] + (s >= 257 ? len_extra[s - 257] : 0));
    for (int s = 0; s < N_DIST; ++s)
        dyn += (uint64_t)dist[s] * (uint64_t)(dist_len[s] + dist_extra[s]);
    uint64_t stored = 8 * (uint64_t)(to - from) + (3 + 7 + 32) * ((to - from) / 65535 + 1);
    if (stored <= dyn) {
        put_stored(w, e->buf + from, to - from, last);
        return;
    }

    uint16_t lit_code[N_LIT], dist_code[N_DIST], cl_code[19];
    canonical_codes(lit_len, N_LIT, lit_code);
    canonical_codes(dist_len, N_DIST, dist_code);
    canonical_codes(cl_len, 19, cl_code);
    put_bits(w, last ? 1u : 0u, 1);
    put_bits(w, 2, 2);
    put_bits(w, (unsigned)(hlit - 257), 5);
    put_bits(w, (unsigned)(hdist - 1), 5);
    put_bits(w, (unsigned)(hclen - 4), 4);
    for (int k = 0; k < hclen; ++k)
        put_bits(w, cl_len[cl_order[k]], 3);
    static const uint8_t cl_extra[3] = {2, 3, 7};
    for (int k = 0; k < n_cl; ++k) {
        unsigned s = cl_sym[k] & 0xff;
        put_bits(w, cl_code[s], cl_len[s]);
        if (s >= 16)
            put_bits(w, cl_sym[k] >> 8, cl_extra[s - 16]);
    }

    /* a run's length code and extra bits in one value, as its distance's */
    uint32_t run_v[256];
    uint8_t run_n[256];
    for (int l = 0; l < 256; ++l) {
        int c = e->len_sym[l];
        run_v[l] = lit_code[257 + c] |
                   (uint32_t)(l + 3 - len_base[c]) << lit_len[257 + c];
        run_n[l] = (uint8_t)(lit_len[257 + c] + len_extra[c]);
    }
    uint8_t dn[N_DIST];
    for (int c = 0; c < N_DIST; ++c)
        dn[c] = (uint8_t)(dist_len[c] + dist_extra[c]);
    /* the tokens, with the writer's state in locals (through w the
     * compiler would store it back at every token) */
    uint32_t lit_v[256];
    for (int c = 0; c < 256; ++c)
        lit_v[c] = lit_code[c];
    bits_w lw = *w;
    const uint32_t *tok = e->tok;
    for (size_t k = 0; k < nt; ++k) {
        uint32_t t = tok[k];
        if (t & TOK_RUN) {
            unsigned l = t & 0xff, d = (t >> 8) & 0xffff, c = dist_sym(d);
            put_bits(&lw, run_v[l], run_n[l]);
            put_bits(&lw, dist_code[c] | (uint32_t)(d - dist_base[c]) << dist_len[c], dn[c]);
        } else {
            put_bits(&lw, lit_v[t], lit_len[t]);
        }
    }
    put_bits(&lw, lit_code[256], lit_len[256]);
    *w = lw;
}

/* ---- the image ---- */

/* Row y of the 4-byte pixels as filtered RGB: its filter byte (None for
 * the first row, Up for the others), then each byte less the one above.
 * The alpha (or filler) byte is at `skip`; R, G, B are at r, g, b. */
static void filter_row_bytes(const uint8_t *cur, const uint8_t *up, int width, int r, int g,
                             int b, uint8_t *o)
{
    for (int x = 0; x < width; ++x, o += 3, cur += 4) {
        o[0] = (uint8_t)(cur[r] - (up ? up[4 * x + r] : 0));
        o[1] = (uint8_t)(cur[g] - (up ? up[4 * x + g] : 0));
        o[2] = (uint8_t)(cur[b] - (up ? up[4 * x + b] : 0));
    }
}

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
/* The same, two pixels a 64-bit word on a little-endian machine: the
 * bytewise difference without borrows between bytes, then the two pixels'
 * three bytes packed together (8 bytes stored, 6 kept: the 2 past them
 * are written over by the next pixels, or fall in the buffer's padding).
 * bgr: B G R x pixels, else R G B x. */
static void filter_row_words(const uint8_t *cur, const uint8_t *up, int width, bool bgr,
                             uint8_t *o)
{
    const uint64_t hi = 0x8080808080808080ull;
    int x = 0;
    for (; x + 2 <= width; x += 2, o += 6) {
        uint64_t a, d;
        memcpy(&a, cur + 4 * x, 8);
        if (up) {
            uint64_t c;
            memcpy(&c, up + 4 * x, 8);
            d = ((a | hi) - (c & ~hi)) ^ ((a ^ ~c) & hi);
        } else {
            d = a;
        }
        if (bgr)
            d = (d & 0x0000ff000000ff00ull) | (d & 0x000000ff000000ffull) << 16 |
                (d >> 16 & 0x000000ff000000ffull);
        uint64_t packed = (d & 0xffffffull) | (d >> 8 & 0xffffff000000ull);
        memcpy(o, &packed, 8);
    }
    if (x < width)
        filter_row_bytes(cur + 4 * x, up ? up + 4 * x : NULL, 1, bgr ? 2 : 0, 1,
                         bgr ? 0 : 2, o);
}
#endif

/* rows y0 .. y1 - 1, filtered, into buf */
static void filter_rows(int width, int y0, int y1, size_t stride, const uint8_t *px,
                        gdr_png_src src, uint8_t *buf)
{
    const size_t row_bytes = 1 + 3 * (size_t)width;
    for (int y = y0; y < y1; ++y) {
        const uint8_t *cur = px + (size_t)y * stride;
        const uint8_t *up = y > 0 ? cur - stride : NULL;
        uint8_t *o = buf + (size_t)(y - y0) * row_bytes;
        *o++ = y > 0 ? 2 : 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
        if (src != GDR_PNG_SRC_XRGB) {
            filter_row_words(cur, up, width, src == GDR_PNG_SRC_BGRX, o);
            continue;
        }
#endif
        if (src == GDR_PNG_SRC_RGBX)
            filter_row_bytes(cur, up, width, 0, 1, 2, o);
        else if (src == GDR_PNG_SRC_BGRX)
            filter_row_bytes(cur, up, width, 2, 1, 0, o);
        else
            filter_row_bytes(cur, up, width, 1, 2, 3, o);
    }
}

static void put32be(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

/* A chunk of n data bytes already at p + 8: its length, type and CRC;
 * returns the byte after it. */
static uint8_t *close_chunk(uint8_t *p, const char *type, size_t n)
{
    put32be(p, (uint32_t)n);
    memcpy(p + 4, type, 4);
    uLong crc = crc32_z(0L, p + 4, 4 + n);
    put32be(p + 8 + n, (uint32_t)crc);
    return p + 12 + n;
}

int gdr_png_fast_key_ok(const char *key)
{
    size_t n = strlen(key);
    if (n == 0 || n > 79 || key[0] == ' ' || key[n - 1] == ' ')
        return 0;
    for (size_t i = 0; i < n; ++i) {
        unsigned char c = (unsigned char)key[i];
        if (c < 32 || (c > 126 && c < 161) || (c == ' ' && key[i + 1] == ' '))
            return 0;
    }
    return 1;
}

static bool ascii(const char *s)
{
    for (; *s; ++s)
        if ((unsigned char)*s >= 0x80)
            return false;
    return true;
}

uint8_t *gdr_png_fast_encode(int width, int height, size_t stride, const uint8_t *px,
                             gdr_png_src src, const gdr_png_text *texts, size_t n_texts,
                             size_t *n_out)
{
    const size_t row_bytes = 1 + 3 * (size_t)width;
    const size_t n = row_bytes * (size_t)height;
    size_t head = 8 + 25;
    for (size_t i = 0; i < n_texts; ++i)
        head += 12 + strlen(texts[i].key) + (ascii(texts[i].value) ? 1 : 5) +
                strlen(texts[i].value);
    head += 8; /* IDAT's length and type */
    /* whole rows a block, about BLOCK_BYTES, at least one row */
    const int rows_per_block =
        row_bytes >= BLOCK_BYTES ? 1 : (int)(BLOCK_BYTES / row_bytes);
    const size_t block_max = (size_t)rows_per_block * row_bytes;
    size_t n_blocks = (size_t)(height / rows_per_block) + 1;
    size_t z_cap = 2 + n + 6 * (n / 65535 + 2 * n_blocks) + 4 + 16;
    size_t cap = head + z_cap + 4 + 12;

    /* a window and a block, not the whole image: it stays in the cache,
     * and the pages are not taken fresh from the system for every image */
    uint8_t *buf = malloc(WINDOW + block_max + 8);
    uint32_t *tok = malloc(block_max * sizeof *tok);
    uint32_t *hash = calloc((size_t)1 << HASH_BITS, sizeof *hash);
    uint8_t *file = malloc(cap);
    if (buf == NULL || tok == NULL || hash == NULL || file == NULL) {
        free(buf);
        free(tok);
        free(hash);
        free(file);
        return NULL;
    }
    enc e = {.buf = buf,
             .row_bytes = row_bytes,
             .row_runs = row_bytes <= 32768,
             .tok = tok,
             .head = hash,
             .adler = adler32(0L, Z_NULL, 0)};
    for (int l = 0; l < 256; ++l) {
        int c = 0;
        while (c < 28 && len_base[c + 1] <= l + 3)
            ++c;
        e.len_sym[l] = (uint8_t)c;
    }
    /* signature, IHDR */
    uint8_t *p = file;
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    memcpy(p, sig, 8);
    p += 8;
    put32be(p + 8, (uint32_t)width);
    put32be(p + 12, (uint32_t)height);
    p[16] = 8; /* bit depth */
    p[17] = 2; /* colour type: RGB */
    p[18] = p[19] = p[20] = 0; /* deflate, adaptive filters, no interlace */
    p = close_chunk(p, "IHDR", 13);
    /* the texts, as libpng writes them uncompressed: tEXt for ASCII,
     * else iTXt with no language tag nor translated keyword */
    for (size_t i = 0; i < n_texts; ++i) {
        size_t kl = strlen(texts[i].key), vl = strlen(texts[i].value);
        uint8_t *d = p + 8;
        memcpy(d, texts[i].key, kl + 1);
        d += kl + 1;
        bool a = ascii(texts[i].value);
        if (!a) {
            memset(d, 0, 4); /* flag, method, language "", keyword "" */
            d += 4;
        }
        memcpy(d, texts[i].value, vl);
        d += vl;
        p = close_chunk(p, a ? "tEXt" : "iTXt", (size_t)(d - (p + 8)));
    }

    /* IDAT: the zlib stream (RFC 1950): header, deflate blocks, adler32 */
    uint8_t *z = p + 8;
    z[0] = 0x78; /* deflate, 32 KiB window */
    z[1] = 0x01; /* fastest; (0x78 * 256 + 1) % 31 == 0 */
    bits_w w = {.out = z + 2, .buf = 0, .n = 0};
    size_t kept = 0; /* bytes of the blocks before, at buf[0] */
    for (int y0 = 0; y0 < height; y0 += rows_per_block) {
        int y1 = height - y0 > rows_per_block ? y0 + rows_per_block : height;
        size_t to = kept + (size_t)(y1 - y0) * row_bytes;
        filter_rows(width, y0, y1, stride, px, src, buf + kept);
        memset(buf + to, 0, 8); /* over the last row's spill */
        put_block(&e, &w, kept, to, y1 == height);
        adler_upto(&e, to);
        /* the window slides: the last WINDOW bytes go to the front */
        size_t keep = to < WINDOW ? to : WINDOW;
        memmove(buf, buf + (to - keep), keep);
        e.base += to - keep;
        e.adler_to = keep;
        kept = keep;
    }
    flush_bits(&w);
    uLong adler = e.adler;
    put32be(w.out, (uint32_t)adler);
    w.out += 4;
    p = close_chunk(p, "IDAT", (size_t)(w.out - z));
    p = close_chunk(p, "IEND", 0);
    *n_out = (size_t)(p - file);
    free(hash);
    free(tok);
    free(buf);
    return file;
}
