/* test_png_fast.c — the hand-written RGB encoder of opaque PNGs
 * (render/plot/gdr_png_fast.c, through gdr_png.c): libpng decodes what it
 * writes to exactly the pixels given, for noise (every block stored),
 * white, stripes, gradients, runs longer than deflate's 258, widths 1, 2,
 * 3, 5, 4096 and 50000 at heights 1..N, and a cairo-drawn figure; zlib's
 * uncompress (which checks the adler32) takes the IDAT and every chunk's
 * CRC is right; the bytes are the same on two writes and from each of the
 * three pixel layouts; the sizes stay below set bounds (a white frame in
 * under 3 KB, noise within 0.1 % of its raw bytes, the figure no bigger
 * than libpng's level 1); bad arguments give the errors they gave before.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "gd_test.h"

#include <cairo.h>
#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "gdr_plot.h"
#include "gdr_png.h"
#include "gdr_png_fast.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/gd_test_png_fast_XXXXXX");
    return mkdtemp(dir) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    gdr_plot_release_caches(); /* cairo's and fontconfig's, for LeakSanitizer */
    return gd_test_remove_dir(dir);
}

static uint32_t rng_state = 12345u;
static uint32_t rnd(void) /* xorshift32: the same noise on every run */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* The file's chunks checked (signature, CRCs, IHDR first, IEND last), its
 * IDAT inflated by zlib to (1 + 3w) h bytes; returns the number of IDAT
 * chunks. */
static int check_structure(const uint8_t *f, size_t n, int w, int h)
{
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    assert_true(n > 8 + 25 + 12);
    assert_memory_equal(f, sig, 8);
    size_t at = 8;
    int n_idat = 0;
    const uint8_t *idat = NULL;
    size_t idat_n = 0;
    bool first = true, end = false;
    while (at < n) {
        assert_false(end);
        assert_true(at + 12 <= n);
        uint32_t len = be32(f + at);
        assert_true(at + 12 + len <= n);
        uint32_t crc = (uint32_t)crc32(0L, f + at + 4, 4 + len);
        assert_int_equal(crc, be32(f + at + 8 + len));
        if (first) {
            assert_memory_equal(f + at + 4, "IHDR", 4);
            assert_int_equal(len, 13);
            assert_int_equal(be32(f + at + 8), (uint32_t)w);
            assert_int_equal(be32(f + at + 12), (uint32_t)h);
            assert_int_equal(f[at + 16], 8); /* 8 bits */
            assert_int_equal(f[at + 17], 2); /* RGB */
        }
        if (memcmp(f + at + 4, "IDAT", 4) == 0) {
            ++n_idat;
            idat = f + at + 8;
            idat_n = len;
        }
        end = memcmp(f + at + 4, "IEND", 4) == 0;
        first = false;
        at += 12 + len;
    }
    assert_true(end);
    assert_int_equal(n_idat, 1);
    uLongf raw_n = (uLongf)((1 + 3 * (size_t)w) * (size_t)h);
    uint8_t *raw = malloc(raw_n + 1);
    uLongf got = raw_n + 1;
    assert_int_equal(uncompress(raw, &got, idat, (uLong)idat_n), Z_OK);
    assert_int_equal(got, raw_n);
    free(raw);
    return n_idat;
}

/* libpng's decoding of the file at path as RGBA, which must equal the R,
 * G, B of the w x h RGBA pixels and be opaque. */
static void assert_decodes_to(const char *path, int w, int h, const uint8_t *rgba,
                              size_t stride)
{
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    assert_true(png_image_begin_read_from_file(&im, path));
    assert_int_equal(im.width, (png_uint_32)w);
    assert_int_equal(im.height, (png_uint_32)h);
    assert_int_equal(im.format & PNG_FORMAT_FLAG_ALPHA, 0); /* stored as RGB */
    im.format = PNG_FORMAT_RGBA;
    uint8_t *out = malloc(PNG_IMAGE_SIZE(im));
    assert_true(png_image_finish_read(&im, NULL, out, 0, NULL));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const uint8_t *a = rgba + (size_t)y * stride + 4 * (size_t)x;
            const uint8_t *b = out + ((size_t)y * (size_t)w + (size_t)x) * 4;
            if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2] || b[3] != 255)
                fail_msg("pixel (%d, %d): wrote %d %d %d, read %d %d %d %d", x, y, a[0],
                         a[1], a[2], b[0], b[1], b[2], b[3]);
        }
    free(out);
}

/* Writes the image through gdr_png_write_rgba, checks the decoding and
 * the structure, and returns the file's size. */
static size_t write_check(const char *name, int w, int h, const uint8_t *rgba, size_t stride)
{
    char p[160];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    gdr_png_text tx[2] = {{"geardyn:case", "fast"}, {"Title", "δ = 0.5"}};
    gd_error err = {0};
    assert_int_equal(gdr_png_write_rgba(p, w, h, stride, rgba, tx, 2, &err), GD_OK);
    assert_decodes_to(p, w, h, rgba, stride);
    size_t n;
    uint8_t *f = (uint8_t *)gd_test_read_file(p, &n);
    check_structure(f, n, w, h);
    free(f);
    return n;
}

typedef enum { NOISE, WHITE, STRIPES_V, STRIPES_H, GRADIENT, LONG_RUNS, CHECKER } pattern;

static uint8_t *make(pattern k, int w, int h)
{
    uint8_t *px = malloc((size_t)w * (size_t)h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t *q = px + ((size_t)y * (size_t)w + (size_t)x) * 4;
            uint32_t r = rnd();
            switch (k) {
            case NOISE: q[0] = (uint8_t)r; q[1] = (uint8_t)(r >> 8); q[2] = (uint8_t)(r >> 16); break;
            case WHITE: q[0] = q[1] = q[2] = 255; break;
            case STRIPES_V: q[0] = q[1] = q[2] = (x / 3) % 2 ? 0 : 255; q[1] = (uint8_t)(x % 7 * 30); break;
            case STRIPES_H: q[0] = (uint8_t)(y % 5 * 50); q[1] = 128; q[2] = (y / 2) % 2 ? 10 : 240; break;
            case GRADIENT: q[0] = (uint8_t)x; q[1] = (uint8_t)y; q[2] = (uint8_t)(x + 2 * y); break;
            case LONG_RUNS: /* runs of 100-700 equal pixels, 300-2100 bytes */
                q[0] = (uint8_t)((x / (100 + 60 * (y % 11))) * 37);
                q[1] = (uint8_t)(y / 3);
                q[2] = 7;
                break;
            case CHECKER: q[0] = q[1] = q[2] = ((x / 8 + y / 8) % 2) ? 30 : 220; break;
            }
            q[3] = 255;
        }
    return px;
}

static void test_patterns_round_trip(void **state)
{
    (void)state;
    static const pattern all[] = {NOISE, WHITE, STRIPES_V, STRIPES_H, GRADIENT, LONG_RUNS,
                                  CHECKER};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; ++k) {
        const int w = 800, h = 600;
        uint8_t *px = make(all[k], w, h);
        size_t n = write_check("p.png", w, h, px, (size_t)w * 4);
        size_t raw = (1 + 3 * (size_t)w) * (size_t)h;
        if (all[k] == NOISE) /* stored blocks: 5 bytes in 65535 and the chunks */
            assert_true(n <= raw + raw / 65535 * 5 + 400 && n >= raw);
        else if (all[k] == WHITE) /* runs of 258 zeros, a few bits each */
            assert_true(n < 3000);
        else /* no pattern but noise near its raw size */
            assert_true(n < raw / 4);
        free(px);
    }
}

static void test_widths_and_heights(void **state)
{
    (void)state;
    static const int widths[] = {1, 2, 3, 5, 4096};
    for (size_t i = 0; i < sizeof widths / sizeof widths[0]; ++i)
        for (int h = 1; h <= 9; ++h)
            for (int k = 0; k < 3; ++k) {
                const pattern pat = k == 0 ? NOISE : k == 1 ? WHITE : GRADIENT;
                int w = widths[i];
                /* a stride wider than the row: the padding must not leak */
                size_t stride = (size_t)w * 4 + 12;
                uint8_t *px = malloc(stride * (size_t)h);
                uint8_t *tight = make(pat, w, h);
                for (int y = 0; y < h; ++y) {
                    memcpy(px + (size_t)y * stride, tight + (size_t)y * (size_t)w * 4,
                           (size_t)w * 4);
                    memset(px + (size_t)y * stride + (size_t)w * 4, 0x5a, 12);
                }
                write_check("w.png", w, h, px, stride);
                free(px);
                free(tight);
            }
    /* 4096 wide and tall enough for several 128 KiB blocks, matches one
     * row (12 289 bytes) back and hashed ones */
    const int w = 4096, h = 64;
    uint8_t *px = make(LONG_RUNS, w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; x += 97)
            px[((size_t)y * (size_t)w + (size_t)x) * 4] = (uint8_t)rnd();
    write_check("big.png", w, h, px, (size_t)w * 4);
    free(px);
    /* a row longer than a block (150 001 bytes) and than deflate's window:
     * one row a block, no row matches */
    const int ww = 50000, hh = 3;
    px = make(LONG_RUNS, ww, hh);
    for (int x = 0; x < ww; x += 5)
        px[(size_t)x * 4 + 1] = (uint8_t)rnd();
    write_check("wide.png", ww, hh, px, (size_t)ww * 4);
    free(px);
}

/* Noise over 200 byte values, and 14 values more that occur 1, 1, 2, 4,
 * ... 4096 times among the 120 000 bytes: the rarest are 17 bits deep in
 * the block's Huffman code, so its lengths must be limited to 15 (and stay
 * a complete code, which zlib's inflate checks); noise leaves no matches,
 * yet the code beats storing the bytes. */
static void test_deep_huffman_code(void **state)
{
    (void)state;
    const int w = 40000, h = 1; /* one row, filter None: the bytes as given */
    const size_t n = (size_t)w * 3;
    uint8_t *px = malloc((size_t)w * 4);
    uint8_t *seq = malloc(n);
    size_t k = 0;
    for (int sym = 0; sym < 14; ++sym)
        for (uint32_t c = 0; c < (sym == 0 ? 1u : 1u << (sym - 1)); ++c)
            seq[k++] = (uint8_t)(200 + sym);
    while (k < n)
        seq[k++] = (uint8_t)(rnd() % 200);
    for (size_t i = n - 1; i > 0; --i) { /* Fisher-Yates */
        size_t j = rnd() % (i + 1);
        uint8_t t = seq[i];
        seq[i] = seq[j];
        seq[j] = t;
    }
    for (int x = 0; x < w; ++x) {
        memcpy(px + 4 * (size_t)x, seq + 3 * (size_t)x, 3);
        px[4 * (size_t)x + 3] = 255;
    }
    size_t bytes = write_check("deep.png", w, h, px, (size_t)w * 4);
    assert_true(bytes < n - 1000); /* Huffman coded, not stored */
    free(seq);
    free(px);
}

/* A figure as the plots draw one: white, axes, an antialiased curve, text. */
static cairo_surface_t *figure_like(int w, int h)
{
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cairo_t *cr = cairo_create(s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, 60.5, 20.5, w - 80, h - 70);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.835, 0.369, 0.0);
    cairo_set_line_width(cr, 1.6);
    for (int x = 0; x < w - 80; ++x) {
        double y = 20 + (h - 70) * (0.5 + 0.4 * sin(x * 0.05) * exp(-x * 0.002));
        if (x == 0)
            cairo_move_to(cr, 60 + x, y);
        else
            cairo_line_to(cr, 60 + x, y);
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 13);
    for (int k = 0; k < 8; ++k) {
        char t[32];
        snprintf(t, sizeof t, "%.2f", 0.25 * k);
        cairo_move_to(cr, 70 + k * (w - 100) / 8.0, h - 30);
        cairo_show_text(cr, t);
    }
    cairo_move_to(cr, w / 2.0 - 80, h - 8);
    cairo_show_text(cr, "mesh frequency f / f_z");
    cairo_destroy(cr);
    cairo_surface_flush(s);
    return s;
}

/* libpng at level 1 with the Up filter (what gdr_png.c did for every
 * opaque image before), the size only */
static void count_bytes(png_structp png, png_bytep d, png_size_t n)
{
    (void)d;
    *(size_t *)png_get_io_ptr(png) += n;
}
static void no_flush(png_structp png) { (void)png; }

static size_t libpng_level1_size(int w, int h, const uint8_t *rgba)
{
    size_t n = 0;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png)))
        fail_msg("libpng failed");
    png_set_write_fn(png, &n, count_bytes, no_flush);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_compression_level(png, 1);
    png_bytep *rows = malloc((size_t)h * sizeof *rows);
    for (int y = 0; y < h; ++y)
        rows[y] = (png_bytep)(uintptr_t)(rgba + (size_t)y * (size_t)w * 4);
    png_set_rows(png, info, rows);
    png_write_png(png, info, PNG_TRANSFORM_STRIP_FILLER_AFTER, NULL);
    png_destroy_write_struct(&png, &info);
    free(rows);
    return n;
}

static void test_figure_like(void **state)
{
    (void)state;
    const int w = 1200, h = 700;
    cairo_surface_t *s = figure_like(w, h);
    const uint8_t *argb = cairo_image_surface_get_data(s);
    size_t stride = (size_t)cairo_image_surface_get_stride(s);
    assert_true(gdr_png_argb32_opaque(w, h, stride, argb));
    /* the same pixels as straight RGBA */
    uint8_t *rgba = malloc((size_t)w * (size_t)h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint32_t v;
            memcpy(&v, argb + (size_t)y * stride + 4 * (size_t)x, 4);
            uint8_t *q = rgba + ((size_t)y * (size_t)w + (size_t)x) * 4;
            q[0] = (uint8_t)(v >> 16);
            q[1] = (uint8_t)(v >> 8);
            q[2] = (uint8_t)v;
            q[3] = 255;
        }
    char a[160], b[160];
    snprintf(a, sizeof a, "%s/fa.png", dir);
    snprintf(b, sizeof b, "%s/fb.png", dir);
    gdr_png_text tx[1] = {{"geardyn:version", "0.1.0"}};
    gd_error err = {0};
    assert_int_equal(gdr_png_write_argb32_opaque(a, w, h, stride, argb, tx, 1, &err), GD_OK);
    assert_decodes_to(a, w, h, rgba, (size_t)w * 4);
    /* cairo's words and straight RGBA give the same bytes */
    assert_int_equal(gdr_png_write_rgba(b, w, h, (size_t)w * 4, rgba, tx, 1, &err), GD_OK);
    gd_test_assert_same_file(a, b);
    size_t n;
    uint8_t *f = (uint8_t *)gd_test_read_file(a, &n);
    check_structure(f, n, w, h);
    free(f);
    /* no bigger than libpng's level 1 (the text chunk is 28 bytes) */
    size_t ref = libpng_level1_size(w, h, rgba);
    if (n > ref + 28)
        fail_msg("figure: %zu bytes, libpng level 1 %zu", n, ref);
    free(rgba);
    cairo_surface_destroy(s);
}

static void test_deterministic_and_layouts(void **state)
{
    (void)state;
    const int w = 333, h = 77;
    const size_t n_px = 333 * 77;
    uint8_t *px = make(GRADIENT, w, h);
    for (int i = 0; i < 500; ++i) /* some noise for the hash */
        px[(rnd() % n_px) * 4 + rnd() % 3] = (uint8_t)rnd();
    /* the same pixels as B G R x and x R G B */
    uint8_t *bgrx = malloc(n_px * 4), *xrgb = malloc(n_px * 4);
    for (size_t i = 0; i < n_px; ++i) {
        bgrx[4 * i] = px[4 * i + 2];
        bgrx[4 * i + 1] = px[4 * i + 1];
        bgrx[4 * i + 2] = px[4 * i];
        bgrx[4 * i + 3] = 0; /* ignored */
        xrgb[4 * i] = 17;
        memcpy(xrgb + 4 * i + 1, px + 4 * i, 3);
    }
    gdr_png_text tx[2] = {{"geardyn:case", "one"}, {"geardyn:t_s", "0.1"}};
    size_t n1, n2, n3, n4;
    uint8_t *f1 = gdr_png_fast_encode(w, h, (size_t)w * 4, px, GDR_PNG_SRC_RGBX, tx, 2, &n1);
    uint8_t *f2 = gdr_png_fast_encode(w, h, (size_t)w * 4, px, GDR_PNG_SRC_RGBX, tx, 2, &n2);
    uint8_t *f3 = gdr_png_fast_encode(w, h, (size_t)w * 4, bgrx, GDR_PNG_SRC_BGRX, tx, 2, &n3);
    uint8_t *f4 = gdr_png_fast_encode(w, h, (size_t)w * 4, xrgb, GDR_PNG_SRC_XRGB, tx, 2, &n4);
    assert_non_null(f1);
    assert_int_equal(n1, n2);
    assert_memory_equal(f1, f2, n1);
    assert_int_equal(n1, n3);
    assert_memory_equal(f1, f3, n1);
    assert_int_equal(n1, n4);
    assert_memory_equal(f1, f4, n1);
    check_structure(f1, n1, w, h);
    /* the texts, in order, before IDAT: tEXt key NUL value */
    static const char t1[] = "\0\0\0\020tEXtgeardyn:case\0one";
    bool found = false;
    for (size_t i = 33; i + sizeof t1 - 1 <= n1 && !found; ++i)
        found = memcmp(f1 + i, t1, sizeof t1 - 1) == 0;
    assert_true(found);
    /* two files from gdr_png.c: the same bytes as the encoder's */
    char a[160], b[160];
    snprintf(a, sizeof a, "%s/d1.png", dir);
    snprintf(b, sizeof b, "%s/d2.png", dir);
    gd_error err = {0};
    assert_int_equal(gdr_png_write_rgba(a, w, h, (size_t)w * 4, px, tx, 2, &err), GD_OK);
    assert_int_equal(gdr_png_write_rgba(b, w, h, (size_t)w * 4, px, tx, 2, &err), GD_OK);
    gd_test_assert_same_file(a, b);
    size_t nf;
    char *fa = gd_test_read_file(a, &nf);
    assert_int_equal(nf, n1);
    assert_memory_equal(fa, f1, n1);
    free(fa);
    free(f1);
    free(f2);
    free(f3);
    free(f4);
    free(bgrx);
    free(xrgb);
    free(px);
}

/* The texts read back by libpng; a key libpng would rewrite takes the
 * libpng path (and comes back as libpng writes it). */
static void test_texts_and_keys(void **state)
{
    (void)state;
    assert_true(gdr_png_fast_key_ok("geardyn:case"));
    assert_true(gdr_png_fast_key_ok("a b"));
    assert_false(gdr_png_fast_key_ok(" a"));
    assert_false(gdr_png_fast_key_ok("a "));
    assert_false(gdr_png_fast_key_ok("a  b"));
    assert_false(gdr_png_fast_key_ok("a\tb"));
    const int w = 4, h = 3;
    uint8_t *px = make(NOISE, w, h);
    char p[160];
    snprintf(p, sizeof p, "%s/t.png", dir);
    for (int pass = 0; pass < 2; ++pass) {
        gdr_png_text tx[3] = {{"geardyn:case", "rt"},
                              {pass ? "two  spaces" : "Comment", "ü and δ"},
                              {"Empty", ""}};
        gd_error err = {0};
        assert_int_equal(gdr_png_write_rgba(p, w, h, (size_t)w * 4, px, tx, 3, &err), GD_OK);
        assert_decodes_to(p, w, h, px, (size_t)w * 4);
        FILE *fp = fopen(p, "rb");
        assert_non_null(fp);
        png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
        png_infop info = png_create_info_struct(png);
        if (setjmp(png_jmpbuf(png)))
            fail_msg("libpng could not read %s", p);
        png_init_io(png, fp);
        png_read_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
        png_textp text;
        int n = 0;
        png_get_text(png, info, &text, &n);
        assert_int_equal(n, 3);
        assert_string_equal(text[0].key, "geardyn:case");
        assert_string_equal(text[0].text, "rt");
        assert_int_equal(text[0].compression, PNG_TEXT_COMPRESSION_NONE);
        assert_string_equal(text[1].key, pass ? "two spaces" : "Comment");
        assert_string_equal(text[1].text, "ü and δ");
        assert_int_equal(text[1].compression, PNG_ITXT_COMPRESSION_NONE);
        assert_string_equal(text[2].key, "Empty");
        assert_string_equal(text[2].text, "");
        png_destroy_read_struct(&png, &info, NULL);
        fclose(fp);
    }
    free(px);
}

/* The argument errors are the ones gdr_png.c gave before the encoder. */
static void test_bad_arguments(void **state)
{
    (void)state;
    uint8_t px[4 * 6] = {0};
    for (int i = 3; i < 24; i += 4)
        px[i] = 255;
    char p[160];
    snprintf(p, sizeof p, "%s/bad.png", dir);
    gd_error err = {0};
    assert_int_equal(gdr_png_write_rgba(p, 0, 2, 12, px, NULL, 0, &err), GD_ERR_INPUT);
    char want[300];
    snprintf(want, sizeof want, "%s: image size 0 x 2: must be 1..100000", p);
    assert_string_equal(err.message, want);
    gd_error_init(&err);
    assert_int_equal(gdr_png_write_argb32_opaque(p, 3, 2, 8, px, NULL, 0, &err), GD_ERR_INPUT);
    snprintf(want, sizeof want, "%s: stride 8 < 4 * width 3", p);
    assert_string_equal(err.message, want);
    gd_error_init(&err);
    gdr_png_text bad = {"", "x"};
    assert_int_equal(gdr_png_write_rgba(p, 3, 2, 12, px, &bad, 1, &err), GD_ERR_INPUT);
    snprintf(want, sizeof want,
             "%s: tEXt chunk 0: key must be 1..79 characters and value non-NULL", p);
    assert_string_equal(err.message, want);
    assert_int_equal(access(p, F_OK), -1); /* nothing written */
    gd_error_init(&err);
    assert_int_equal(gdr_png_write_rgba("/nonexistent-dir/x.png", 3, 2, 12, px, NULL, 0, &err),
                     GD_ERR_IO);
    char tmp[80];
    snprintf(tmp, sizeof tmp, "/nonexistent-dir/x.png.tmp.%ld: cannot create: ", (long)getpid());
    assert_memory_equal(err.message, tmp, strlen(tmp));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_patterns_round_trip),
        cmocka_unit_test(test_widths_and_heights),
        cmocka_unit_test(test_deep_huffman_code),
        cmocka_unit_test(test_figure_like),
        cmocka_unit_test(test_deterministic_and_layouts),
        cmocka_unit_test(test_texts_and_keys),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
