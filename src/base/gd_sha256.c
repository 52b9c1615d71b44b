/* gd_sha256.c — SHA-256 through nettle (sha256_init, sha256_update,
 * sha256_digest): the buffer and file forms and the hex digits around it.
 * Not here: the compression function, written and tested by nettle.
 */
#include "gd_sha256.h"

#include <assert.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>

_Static_assert(GD_SHA256_BYTES == SHA256_DIGEST_SIZE, "SHA-256 digest size");

void gd_sha256_init(gd_sha256 *s)
{
    assert(s != NULL);
    sha256_init(&s->ctx);
}

void gd_sha256_update(gd_sha256 *s, const void *data, size_t n)
{
    assert(s != NULL && (data != NULL || n == 0));
    if (n > 0)
        sha256_update(&s->ctx, n, data);
}

void gd_sha256_final(gd_sha256 *s, unsigned char digest[GD_SHA256_BYTES])
{
    assert(s != NULL && digest != NULL);
    /* nettle also resets the context here; the header keeps the stricter
     * rule (initialise again) so that it does not promise nettle's habit. */
    sha256_digest(&s->ctx, GD_SHA256_BYTES, digest);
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
