/* gdr_png.h — writes an RGBA8 image as PNG, with tEXt chunks (case id,
 * geardyn version, input hash ...), atomically (temporary name, then
 * rename). Shared by the plots and the 3D frames. An opaque image (every
 * alpha 255) is stored as RGB by gdr_png_fast.c's encoder, any other as
 * RGBA through libpng: the same pixels.
 */
#ifndef GDR_PNG_H
#define GDR_PNG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "geardyn/status.h"

typedef struct {
    const char *key;    /* Latin-1, 1..79 characters, e.g. "geardyn:case" */
    const char *value;
} gdr_png_text;

/* rgba: height rows of `stride` bytes, 4 bytes a pixel, R G B A, not
 * premultiplied. */
gd_status gdr_png_write_rgba(const char *path, int width, int height, size_t stride,
                             const uint8_t *rgba, const gdr_png_text *texts,
                             size_t n_texts, gd_error *err);

/* Whether every pixel of a cairo ARGB32 image (native-endian 0xAARRGGBB,
 * premultiplied) is opaque; then its bytes are straight RGB and
 * gdr_png_write_argb32_opaque writes them as they are, without the
 * conversion to RGBA. */
bool gdr_png_argb32_opaque(int width, int height, size_t stride, const uint8_t *argb);
gd_status gdr_png_write_argb32_opaque(const char *path, int width, int height, size_t stride,
                                      const uint8_t *argb, const gdr_png_text *texts,
                                      size_t n_texts, gd_error *err);

#endif
