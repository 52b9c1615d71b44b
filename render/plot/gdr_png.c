/* gdr_png.c — RGBA8 (or cairo's ARGB32) -> PNG, with tEXt chunks, written
 * atomically: the image goes to "<path>.tmp.<pid>" in the
 * same folder, is flushed and closed, and only then renamed over <path>,
 * so a reader never sees a half-written figure and a failed write leaves
 * any old file intact.
 *
 * An image whose every pixel is opaque (every figure: drawn on white;
 * every 3D frame) is written as 8-bit RGB by the hand-written encoder of
 * gdr_png_fast.c (0.35-0.6 of libpng's and zlib's CPU on these images,
 * 6-9 % smaller files); any other as RGBA through libpng. Lossless either way: a
 * reader that asks for RGBA gets the same pixels back.
 *
 * Deterministic: no tIME chunk, fixed zlib level and filter (Up) on the
 * libpng path, a deterministic encoder on the other, so the same pixels
 * and texts give byte-identical files (the plot tests rely on it).
 *
 * ASCII values go into tEXt chunks; values with other (UTF-8) bytes into
 * uncompressed iTXt, since tEXt is Latin-1 only.
 *
 * Does not: convert from premultiplied ARGB other than opaque (the caller
 * does, see gdr_plot.c), compress text, or interlace.
 */
#define _POSIX_C_SOURCE 200809L /* getpid */
#include "gdr_png.h"
#include "gdr_png_fast.h"

#include <assert.h>
#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* libpng reports errors through a longjmp; the message goes into the
 * context so that the gd_error names what libpng said. */
typedef struct {
    jmp_buf jmp;
    char message[200];
} png_ctx;

static void on_png_error(png_structp png, png_const_charp msg)
{
    png_ctx *ctx = (png_ctx *)png_get_error_ptr(png);
    snprintf(ctx->message, sizeof ctx->message, "%s", msg);
    longjmp(ctx->jmp, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg; /* the library never prints */
}

static int text_ok(const gdr_png_text *t)
{
    size_t n = t->key ? strlen(t->key) : 0;
    return n >= 1 && n <= 79 && t->value != NULL;
}

/* The pixel layouts handed to libpng. */
typedef enum {
    LAYOUT_RGBA,        /* R G B A bytes, straight alpha */
    LAYOUT_RGB_FILLER,  /* R G B x: opaque RGBA, the alpha byte stripped */
    LAYOUT_ARGB32       /* cairo's native-endian 32-bit 0xAARRGGBB, opaque */
} pixel_layout;

/* The libpng part, with everything it touches after setjmp volatile or
 * set up before, as setjmp requires. Returns 0 on success. */
static int write_png_stream(FILE *fp, int width, int height, size_t stride,
                            const uint8_t *rgba, pixel_layout layout,
                            const gdr_png_text *texts, size_t n_texts,
                            png_ctx *ctx, png_bytep *rows, png_textp ptext)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, on_png_error,
                                              on_png_warning);
    if (png == NULL) {
        snprintf(ctx->message, sizeof ctx->message, "png_create_write_struct failed");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    if (info == NULL) {
        png_destroy_write_struct(&png, NULL);
        snprintf(ctx->message, sizeof ctx->message, "png_create_info_struct failed");
        return -1;
    }
    if (setjmp(ctx->jmp)) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 layout == LAYOUT_RGBA ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* Speed over the last bytes: one filter for every row instead of
     * libpng's adaptive choice among all five, and zlib level 1. On the
     * report's 26 figures (1200 px wide) and 48 frames of its animation,
     * re-encoded from the same pixels (CPU time, the machine loaded):
     * Sub at level 3 as RGBA, the earlier choice, 0.34 s and 3.28 MB
     * (figures), 0.24 s and 3.11 MB (frames); Up at level 1 as RGB
     * 0.23 s and 2.64 MB, 0.16 s and 2.78 MB. Sub at level 1 or Z_RLE cost
     * more bytes for no less time. */
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_compression_level(png, 1);
    for (size_t i = 0; i < n_texts; ++i) {
        /* tEXt is Latin-1: a UTF-8 value ("δ" in a title) goes into an
         * uncompressed iTXt chunk instead, which readers return alike */
        bool ascii = true;
        for (const char *c = texts[i].value; *c && ascii; ++c)
            ascii = (unsigned char)*c < 0x80;
        ptext[i].compression = ascii ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
        ptext[i].key = (png_charp)(uintptr_t)texts[i].key;
        ptext[i].text = (png_charp)(uintptr_t)texts[i].value;
        if (ascii)
            ptext[i].text_length = strlen(texts[i].value);
        else
            ptext[i].itxt_length = strlen(texts[i].value);
    }
    if (n_texts > 0)
        png_set_text(png, info, ptext, (int)n_texts);
    for (int y = 0; y < height; ++y)
        rows[y] = (png_bytep)(uintptr_t)(rgba + (size_t)y * stride);
    png_set_rows(png, info, rows);
    int transforms = PNG_TRANSFORM_IDENTITY;
    if (layout == LAYOUT_RGB_FILLER) {
        transforms = PNG_TRANSFORM_STRIP_FILLER_AFTER;
    } else if (layout == LAYOUT_ARGB32) {
        /* 0xAARRGGBB in memory: B G R A on a little-endian machine,
         * A R G B on a big-endian one */
        const uint32_t one = 1;
        const bool little = *(const uint8_t *)&one == 1;
        transforms = little ? PNG_TRANSFORM_STRIP_FILLER_AFTER | PNG_TRANSFORM_BGR
                            : PNG_TRANSFORM_STRIP_FILLER_BEFORE;
    }
    png_write_png(png, info, transforms, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}

/* Whether every pixel's alpha byte (at offset `alpha` of 4) is 255. */
static bool opaque(int width, int height, size_t stride, const uint8_t *px, int alpha)
{
    for (int y = 0; y < height; ++y) {
        const uint8_t *row = px + (size_t)y * stride + alpha;
        for (int x = 0; x < width; ++x)
            if (row[4 * x] != 255)
                return false;
    }
    return true;
}

/* Whether every key is one gdr_png_fast.c writes as libpng would. */
static bool fast_keys(const gdr_png_text *texts, size_t n_texts)
{
    for (size_t i = 0; i < n_texts; ++i)
        if (!gdr_png_fast_key_ok(texts[i].key))
            return false;
    return true;
}

static gd_status write_any(const char *path, int width, int height, size_t stride,
                           const uint8_t *rgba, pixel_layout layout,
                           const gdr_png_text *texts, size_t n_texts, gd_error *err)
{
    assert(path != NULL && rgba != NULL);
    assert(n_texts == 0 || texts != NULL);
    if (width <= 0 || height <= 0 || width > 100000 || height > 100000)
        return gd_error_set(err, GD_ERR_INPUT, "%s: image size %d x %d: must be 1..100000",
                            path, width, height);
    if (stride < (size_t)width * 4u)
        return gd_error_set(err, GD_ERR_INPUT, "%s: stride %zu < 4 * width %d", path,
                            stride, width);
    for (size_t i = 0; i < n_texts; ++i)
        if (!text_ok(&texts[i]))
            return gd_error_set(err, GD_ERR_INPUT,
                                "%s: tEXt chunk %zu: key must be 1..79 characters and "
                                "value non-NULL",
                                path, i);

    gd_status st = GD_OK;
    png_bytep *rows = malloc((size_t)height * sizeof *rows);
    png_textp ptext = n_texts ? calloc(n_texts, sizeof *ptext) : NULL;
    size_t tmp_len = strlen(path) + 32;
    char *tmp = malloc(tmp_len);
    FILE *fp = NULL;
    if (rows == NULL || (n_texts && ptext == NULL) || tmp == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for %d PNG rows", path,
                          height);
        goto done;
    }
    snprintf(tmp, tmp_len, "%s.tmp.%ld", path, (long)getpid());
    fp = fopen(tmp, "wb");
    if (fp == NULL) {
        st = gd_error_set(err, GD_ERR_IO, "%s: cannot create: %s", tmp, strerror(errno));
        goto done;
    }
    if (layout != LAYOUT_RGBA && fast_keys(texts, n_texts)) {
        const uint32_t one = 1;
        const bool little = *(const uint8_t *)&one == 1;
        gdr_png_src src = layout == LAYOUT_RGB_FILLER ? GDR_PNG_SRC_RGBX
                          : little                    ? GDR_PNG_SRC_BGRX
                                                      : GDR_PNG_SRC_XRGB;
        size_t n_file = 0;
        uint8_t *file = gdr_png_fast_encode(width, height, stride, rgba, src, texts, n_texts,
                                            &n_file);
        if (file == NULL) {
            st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for a %d x %d PNG",
                              path, width, height);
            fclose(fp);
            fp = NULL;
            remove(tmp);
            goto done;
        }
        size_t put = fwrite(file, 1, n_file, fp);
        int put_errno = errno;
        free(file);
        if (put != n_file) {
            st = gd_error_set(err, GD_ERR_IO, "%s: write failed: %s", tmp,
                              strerror(put_errno));
            fclose(fp);
            fp = NULL;
            remove(tmp);
            goto done;
        }
    } else {
        png_ctx ctx;
        ctx.message[0] = '\0';
        if (write_png_stream(fp, width, height, stride, rgba, layout, texts, n_texts, &ctx, rows,
                             ptext) != 0) {
            st = gd_error_set(err, GD_ERR_IO, "%s: libpng: %s", path, ctx.message);
            fclose(fp);
            fp = NULL;
            remove(tmp);
            goto done;
        }
    }
    int bad = fflush(fp) != 0 || ferror(fp);
    bad |= fclose(fp) != 0;
    fp = NULL;
    if (bad) {
        st = gd_error_set(err, GD_ERR_IO, "%s: write failed: %s", tmp, strerror(errno));
        remove(tmp);
        goto done;
    }
    if (rename(tmp, path) != 0) {
        st = gd_error_set(err, GD_ERR_IO, "%s: cannot rename from %s: %s", path, tmp,
                          strerror(errno));
        remove(tmp);
        goto done;
    }
done:
    free(tmp);
    free(ptext);
    free(rows);
    return st;
}

gd_status gdr_png_write_rgba(const char *path, int width, int height, size_t stride,
                             const uint8_t *rgba, const gdr_png_text *texts,
                             size_t n_texts, gd_error *err)
{
    assert(path != NULL && rgba != NULL);
    pixel_layout layout = LAYOUT_RGBA;
    if (width > 0 && height > 0 && stride >= (size_t)width * 4u &&
        opaque(width, height, stride, rgba, 3))
        layout = LAYOUT_RGB_FILLER;
    return write_any(path, width, height, stride, rgba, layout, texts, n_texts, err);
}

bool gdr_png_argb32_opaque(int width, int height, size_t stride, const uint8_t *argb)
{
    const uint32_t one = 1;
    const bool little = *(const uint8_t *)&one == 1;
    return width > 0 && height > 0 && stride >= (size_t)width * 4u &&
           opaque(width, height, stride, argb, little ? 3 : 0);
}

gd_status gdr_png_write_argb32_opaque(const char *path, int width, int height, size_t stride,
                                      const uint8_t *argb, const gdr_png_text *texts,
                                      size_t n_texts, gd_error *err)
{
    assert(path != NULL && argb != NULL);
    return write_any(path, width, height, stride, argb, LAYOUT_ARGB32, texts, n_texts, err);
}
