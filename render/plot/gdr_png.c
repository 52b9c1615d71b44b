/* gdr_png.c — RGBA8 -> PNG through libpng, with tEXt chunks, written
 * atomically: the image goes to "<path>.tmp.<pid>" in the same folder, is
 * flushed and closed, and only then renamed over <path>, so a reader never
 * sees a half-written figure and a failed write leaves any old file intact.
 *
 * Deterministic: no tIME chunk, fixed zlib level and filter (Sub), so the
 * same pixels and texts give byte-identical files (the plot tests rely on it).
 *
 * ASCII values go into tEXt chunks; values with other (UTF-8) bytes into
 * uncompressed iTXt, since tEXt is Latin-1 only.
 *
 * Does not: convert from premultiplied ARGB (the caller does, see gdr_plot.c),
 * compress text, or interlace.
 */
#define _POSIX_C_SOURCE 200809L /* getpid */
#include "gdr_png.h"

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

/* The libpng part, with everything it touches after setjmp volatile or
 * set up before, as setjmp requires. Returns 0 on success. */
static int write_png_stream(FILE *fp, int width, int height, size_t stride,
                            const uint8_t *rgba, const gdr_png_text *texts, size_t n_texts,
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
                 PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    /* Speed over the last bytes: one filter (Sub) instead of libpng's
     * adaptive choice among all five for each row, and zlib level 3. On the
     * 96 PNGs of a 48-frame 800x600 animation (bench/gdr_bench_frames) the
     * writing went from 2.0 s to 0.6 s and the files grew by 12-18 %
     * (3D frames 4.42 -> 5.21 MB, plane-of-action frames 3.11 -> 3.48 MB);
     * level 1 or no filter save little more time and cost more bytes. */
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, 3);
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
    png_write_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}

gd_status gdr_png_write_rgba(const char *path, int width, int height, size_t stride,
                             const uint8_t *rgba, const gdr_png_text *texts,
                             size_t n_texts, gd_error *err)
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
    png_ctx ctx;
    ctx.message[0] = '\0';
    if (write_png_stream(fp, width, height, stride, rgba, texts, n_texts, &ctx, rows,
                         ptext) != 0) {
        st = gd_error_set(err, GD_ERR_IO, "%s: libpng: %s", path, ctx.message);
        fclose(fp);
        fp = NULL;
        remove(tmp);
        goto done;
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
