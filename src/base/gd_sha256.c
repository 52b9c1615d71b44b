/* gd_sha256.c — SHA-256 as FIPS 180-4 specifies it: §4.1.2 functions,
 * §4.2.2 constants, §5.1.1 padding, §6.2.2 the compression. Written from
 * the standard (gd_sha256.h says why by hand). Big-endian word loads and
 * stores are spelled out with shifts, so the code does not depend on the
 * host's byte order.
 */
#include "gd_sha256.h"

#include <assert.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>

/* §4.2.2: the first 32 bits of the fractional parts of the cube roots of
 * the first 64 primes. */
static const uint32_t K[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
    0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
    0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
    0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
    0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
    0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
    0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
    0xc67178f2,
};

static uint32_t rotr(uint32_t x, unsigned n) { return (x >> n) | (x << (32u - n)); }

/* §6.2.2 on one 64-byte block. */
static void compress(uint32_t h[8], const unsigned char *p)
{
    uint32_t w[64];
    for (int t = 0; t < 16; t++)
        w[t] = (uint32_t)p[4 * t] << 24 | (uint32_t)p[4 * t + 1] << 16 |
               (uint32_t)p[4 * t + 2] << 8 | (uint32_t)p[4 * t + 3];
    for (int t = 16; t < 64; t++) {
        const uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
        const uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
        w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
    for (int t = 0; t < 64; t++) {
        const uint32_t S1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
        const uint32_t ch = (e & f) ^ (~e & g);
        const uint32_t t1 = k + S1 + ch + K[t] + w[t];
        const uint32_t S0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
        const uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
        const uint32_t t2 = S0 + maj;
        k = g;
        g = f;
        f = e;
        e = d + t1;
        d = c;
        c = b;
        b = a;
        a = t1 + t2;
    }
    h[0] += a;
    h[1] += b;
    h[2] += c;
    h[3] += d;
    h[4] += e;
    h[5] += f;
    h[6] += g;
    h[7] += k;
}

void gd_sha256_init(gd_sha256 *s)
{
    assert(s != NULL);
    /* §5.3.3: the first 32 bits of the fractional parts of the square
     * roots of the first 8 primes. */
    static const uint32_t h0[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                   0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    memcpy(s->h, h0, sizeof h0);
    s->length_bytes = 0;
    s->used = 0;
}

void gd_sha256_update(gd_sha256 *s, const void *data, size_t n)
{
    assert(s != NULL && (data != NULL || n == 0));
    const unsigned char *p = data;
    s->length_bytes += n;
    if (s->used > 0) {
        const size_t take = n < 64 - s->used ? n : 64 - s->used;
        memcpy(s->block + s->used, p, take);
        s->used += take;
        p += take;
        n -= take;
        if (s->used < 64)
            return;
        compress(s->h, s->block);
        s->used = 0;
    }
    for (; n >= 64; p += 64, n -= 64)
        compress(s->h, p);
    memcpy(s->block, p, n);
    s->used = n;
}

void gd_sha256_final(gd_sha256 *s, unsigned char digest[GD_SHA256_BYTES])
{
    /* §5.1.1: a 1 bit, zeros to 56 mod 64 bytes, the length in bits as a
     * 64-bit big-endian number. */
    const uint64_t bits = s->length_bytes * 8u;
    s->block[s->used++] = 0x80;
    if (s->used > 56) {
        memset(s->block + s->used, 0, 64 - s->used);
        compress(s->h, s->block);
        s->used = 0;
    }
    memset(s->block + s->used, 0, 56 - s->used);
    for (int i = 0; i < 8; i++)
        s->block[56 + i] = (unsigned char)(bits >> (56 - 8 * i));
    compress(s->h, s->block);
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 4; j++)
            digest[4 * i + j] = (unsigned char)(s->h[i] >> (24 - 8 * j));
}

void gd_sha256_buffer(const void *data, size_t n, unsigned char digest[GD_SHA256_BYTES])
{
    gd_sha256 s;
    gd_sha256_init(&s);
    gd_sha256_update(&s, data, n);
    gd_sha256_final(&s, digest);
}

void gd_sha256_hex(const unsigned char digest[GD_SHA256_BYTES], char hex[GD_SHA256_HEX_SIZE])
{
    static const char digits[] = "0123456789abcdef";
    for (int i = 0; i < GD_SHA256_BYTES; i++) {
        hex[2 * i] = digits[digest[i] >> 4];
        hex[2 * i + 1] = digits[digest[i] & 15];
    }
    hex[2 * GD_SHA256_BYTES] = '\0';
}

gd_status gd_sha256_file_hex(const char *path, char hex[GD_SHA256_HEX_SIZE], gd_error *err)
{
    assert(path != NULL && hex != NULL);
    hex[0] = '\0';
    errno = 0;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    gd_sha256 s;
    gd_sha256_init(&s);
    unsigned char buf[1 << 14];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        gd_sha256_update(&s, buf, n);
    const int bad = ferror(f);
    const int e = errno;
    fclose(f);
    if (bad)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot read: %s", path, strerror(e));
    unsigned char d[GD_SHA256_BYTES];
    gd_sha256_final(&s, d);
    gd_sha256_hex(d, hex);
    return GD_OK;
}
