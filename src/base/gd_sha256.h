/* gd_sha256.h — SHA-256 (FIPS 180-4 §6.2) of a buffer or a file: the input
 * file's hash in the report's provenance.
 *
 * The hash itself is nettle's (Debian nettle-dev, pkg-config nettle); this
 * module adds only the hex form and the reading of a file with an error
 * that names it. Checked against the FIPS 180-4 example vectors in
 * tests/test_sha256.c.
 */
#ifndef GD_SHA256_H
#define GD_SHA256_H

#include <stddef.h>
#include <stdint.h>

#include <nettle/sha2.h>

#include "geardyn/status.h"

#define GD_SHA256_BYTES 32
#define GD_SHA256_HEX_SIZE 65   /* 64 hex digits and the '\0' */

/* Streaming state: caller storage, no heap memory. */
typedef struct {
    struct sha256_ctx ctx;     /* nettle's */
} gd_sha256;

void gd_sha256_init(gd_sha256 *s);
void gd_sha256_update(gd_sha256 *s, const void *data, size_t n);
/* Writes the digest; s must be re-initialised before another use. */
void gd_sha256_final(gd_sha256 *s, unsigned char digest[GD_SHA256_BYTES]);

/* One call for a buffer. */
void gd_sha256_buffer(const void *data, size_t n, unsigned char digest[GD_SHA256_BYTES]);
/* Lower-case hex of a digest into hex[GD_SHA256_HEX_SIZE]. */
void gd_sha256_hex(const unsigned char digest[GD_SHA256_BYTES], char hex[GD_SHA256_HEX_SIZE]);

/* The digest of a file's bytes as lower-case hex; GD_ERR_IO naming the path
 * and strerror when it cannot be opened or read. */
gd_status gd_sha256_file_hex(const char *path, char hex[GD_SHA256_HEX_SIZE], gd_error *err);

#endif
