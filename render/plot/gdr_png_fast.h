/* gdr_png_fast.h — the hand-written encoder of gdr_png.c's opaque path: a
 * whole 8-bit RGB PNG (signature, IHDR, tEXt/iTXt, one IDAT, IEND) in one
 * buffer, from 4-byte pixels whose alpha (or filler) byte is dropped.
 * Internal to render/plot; gdr_png.c validates the arguments first.
 */
#ifndef GDR_PNG_FAST_H
#define GDR_PNG_FAST_H

#include <stddef.h>
#include <stdint.h>

#include "gdr_png.h"

/* Where R, G and B sit in each 4-byte pixel. */
typedef enum {
    GDR_PNG_SRC_RGBX, /* R G B x (RGBA bytes) */
    GDR_PNG_SRC_BGRX, /* B G R x (cairo's ARGB32 on a little-endian machine) */
    GDR_PNG_SRC_XRGB  /* x R G B (cairo's ARGB32 on a big-endian machine) */
} gdr_png_src;

/* Whether the key can be written as it is: printable Latin-1 without
 * leading, trailing or doubled spaces (what libpng would otherwise
 * rewrite, with a warning); gdr_png.c gives any other to libpng. */
int gdr_png_fast_key_ok(const char *key);

/* The whole file in a malloc'd buffer (*n_out bytes), or NULL when out of
 * memory. width, height 1..100000, stride >= 4 * width, texts valid. */
uint8_t *gdr_png_fast_encode(int width, int height, size_t stride, const uint8_t *px,
                             gdr_png_src src, const gdr_png_text *texts, size_t n_texts,
                             size_t *n_out);

#endif
