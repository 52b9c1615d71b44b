/* test_plot.c — figures by what they show (render/gdr_plot*.c, gdr_png.c):
 * the PNG decodes with libpng at the stated size, is not blank, carries the
 * provenance tEXt chunks and is the same bytes when drawn twice; the SVG is
 * well-formed XML with an <svg> root of the stated size in points; the PDF
 * is a PDF; the CSV holds every point; the legend avoids data or moves out;
 * tick counts follow the pixel length; errors name the path. The PNG
 * writer: transparent RGBA round-trips as RGBA, opaque as RGB with the
 * same pixels, and cairo's opaque ARGB32 words give the same file.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "gd_test.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "geardyn/version.h"
#include "gdr_plot.h"
#include "gdr_png.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/gd_test_plot_XXXXXX");
    return mkdtemp(dir) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    static const char *const names[] = {"a.png", "b.png", "a.svg", "a.pdf", "a.csv", "t.png",
                                        "t2.png"};
    char p[128];
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        remove(p);
    }
    gdr_plot_release_caches(); /* fontconfig's caches, for LeakSanitizer */
    return rmdir(dir);
}

static void path_of(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", dir, name);
}

/* ---- a PNG reader (libpng, the classic API for the tEXt chunks) ---------- */

typedef struct {
    int w, h;
    unsigned char *rgba; /* w * h * 4 */
    char keys[8][80];
    char values[8][256];
    int n_text;
    int color_type;
} png_read;

static int read_png(const char *path, png_read *out)
{
    memset(out, 0, sizeof *out);
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return -1;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(fp);
        return -1;
    }
    png_init_io(png, fp);
    png_read_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
    out->w = (int)png_get_image_width(png, info);
    out->h = (int)png_get_image_height(png, info);
    /* opaque images are stored as RGB, others as RGBA (gdr_png.c) */
    out->color_type = png_get_color_type(png, info);
    assert_true(out->color_type == PNG_COLOR_TYPE_RGB ||
                out->color_type == PNG_COLOR_TYPE_RGB_ALPHA);
    assert_int_equal(png_get_bit_depth(png, info), 8);
    png_bytepp rows = png_get_rows(png, info);
    out->rgba = malloc((size_t)out->w * (size_t)out->h * 4u);
    size_t ch = out->color_type == PNG_COLOR_TYPE_RGB ? 3 : 4;
    for (int y = 0; y < out->h; ++y)
        for (int x = 0; x < out->w; ++x) {
            unsigned char *px = out->rgba + ((size_t)y * (size_t)out->w + (size_t)x) * 4u;
            memcpy(px, rows[y] + ch * (size_t)x, ch);
            if (ch == 3)
                px[3] = 255;
        }
    png_textp text;
    int n = 0;
    png_get_text(png, info, &text, &n);
    for (int i = 0; i < n && i < 8; ++i) {
        snprintf(out->keys[i], sizeof out->keys[i], "%s", text[i].key);
        snprintf(out->values[i], sizeof out->values[i], "%s", text[i].text);
    }
    out->n_text = n < 8 ? n : 8;
    png_destroy_read_struct(&png, &info, NULL);
    fclose(fp);
    return 0;
}

static const char *text_value(const png_read *p, const char *key)
{
    for (int i = 0; i < p->n_text; ++i)
        if (strcmp(p->keys[i], key) == 0)
            return p->values[i];
    return NULL;
}

/* ---- the figure under test ------------------------------------------ */

#define NT 400
#define NF 300

static gdr_figure *make_figure(int w, int h, gd_error *err)
{
    static double t[NT], d[NT], f[NF], a[NF];
    for (int i = 0; i < NT; ++i) {
        t[i] = 0.01 * i / (NT - 1);
        d[i] = 1e-7 + 2e-7 * (0.5 + 0.5 * sin(2 * 3.141592653589793 * 1000 * t[i]));
    }
    for (int i = 0; i < NF; ++i) {
        f[i] = 10.0 * (i + 1);
        a[i] = 1e-9 + 1e-6 / (1.0 + pow((f[i] - 1000.0) / 30.0, 2));
    }
    gdr_figure *fig = gdr_figure_alloc(2, 1, w, h, 100.0, err);
    if (fig == NULL)
        return NULL;
    gdr_figure_set_title(fig, "Case t-1 &amp; friends", err);
    gdr_figure_set_provenance(fig, "t-1", "sha256:feedbeef", err);
    gdr_axes *p = gdr_figure_axes(fig, 0, 0);
    gdr_axes_set_label(p, GDR_AXIS_X, "<i>t</i>", "s", err);
    gdr_axes_set_label(p, GDR_AXIS_Y, "<i>δ</i>", "m", err);
    gdr_axes_add_band(p, GDR_AXIS_Y, 0.0, 0.5e-7, "backlash", -1, err);
    gdr_series_style st = {.label = "<i>δ</i>", .color = -1};
    gdr_axes_add_series(p, t, d, NT, &st, err);
    gdr_axes *q = gdr_figure_axes(fig, 1, 0);
    gdr_axes_set_log(q, GDR_AXIS_Y, true);
    gdr_axes_set_label(q, GDR_AXIS_X, "<i>f</i>", "Hz", err);
    gdr_axes_set_label(q, GDR_AXIS_Y, "|<i>Δ</i>|", "m", err);
    gdr_series_style sq = {.label = "spectrum", .color = -1, .style = GDR_STYLE_LINE_MARKERS};
    gdr_axes_add_series(q, f, a, NF, &sq, err);
    gdr_axes_add_refline(q, GDR_AXIS_X, 1000.0, "1×", err);
    gdr_axes_add_refline(q, GDR_AXIS_X, 2000.0, "2×", err);
    gdr_axes_add_text(q, 1000.0, 1e-6, "peak", GDR_ANCHOR_BOTTOM, true, err);
    return fig;
}

static void test_png_decodes_with_provenance(void **state)
{
    (void)state;
    gd_error err = {0};
    gdr_figure *fig = make_figure(640, 480, &err);
    assert_non_null(fig);
    char pa[128], pb[128];
    path_of(pa, sizeof pa, "a.png");
    path_of(pb, sizeof pb, "b.png");
    assert_int_equal(gdr_figure_write_png(fig, pa, &err), GD_OK);
    assert_int_equal(gdr_figure_write_png(fig, pb, &err), GD_OK);
    png_read img;
    assert_int_equal(read_png(pa, &img), 0);
    assert_int_equal(img.w, 640);
    assert_int_equal(img.h, 480);
    assert_int_equal(img.color_type, PNG_COLOR_TYPE_RGB); /* drawn on white: opaque */
    /* not blank: many colours (anti-aliased text and lines), and a share
     * of non-white pixels that a real plot has (frame, text, curves: a few
     * per cent; an all-black or all-white image fails) */
    size_t n = (size_t)img.w * (size_t)img.h, nonwhite = 0, distinct = 0;
    static unsigned char seen[1 << 15];
    memset(seen, 0, sizeof seen);
    for (size_t i = 0; i < n; ++i) {
        const unsigned char *px = img.rgba + 4 * i;
        assert_int_equal(px[3], 255); /* opaque background */
        if (px[0] < 250 || px[1] < 250 || px[2] < 250)
            ++nonwhite;
        unsigned key = (unsigned)(px[0] >> 3) << 10 | (unsigned)(px[1] >> 3) << 5 | px[2] >> 3;
        if (!seen[key]) {
            seen[key] = 1;
            ++distinct;
        }
    }
    double frac = (double)nonwhite / (double)n;
    assert_true(distinct > 50);
    assert_true(frac > 0.02 && frac < 0.5);
    /* the series colour (Okabe–Ito blue 0,114,178) is drawn */
    size_t blue = 0;
    for (size_t i = 0; i < n; ++i) {
        const unsigned char *px = img.rgba + 4 * i;
        blue += px[0] == 0 && px[1] == 114 && px[2] == 178;
    }
    assert_true(blue > 200);
    assert_non_null(text_value(&img, "geardyn:case"));
    assert_string_equal(text_value(&img, "geardyn:case"), "t-1");
    assert_string_equal(text_value(&img, "geardyn:version"), GD_VERSION);
    assert_string_equal(text_value(&img, "geardyn:input-hash"), "sha256:feedbeef");
    assert_string_equal(text_value(&img, "Title"), "Case t-1 & friends");
    free(img.rgba);
    /* determinism: the same figure drawn twice is the same bytes */
    size_t na, nb;
    char *ba = gd_test_read_file(pa, &na), *bb = gd_test_read_file(pb, &nb);
    assert_true(na == nb && na > 1000);
    assert_memory_equal(ba, bb, na);
    /* as real tEXt chunks: type, key, NUL, value */
    static const char chunk[] = "tEXtgeardyn:case\0t-1";
    bool found = false;
    for (size_t i = 0; i + sizeof chunk - 1 <= na && !found; ++i)
        found = memcmp(ba + i, chunk, sizeof chunk - 1) == 0;
    assert_true(found);
    free(ba);
    free(bb);
    gdr_figure_free(fig);
}

/* Well-formedness, as far as a figure needs: tags balance (names match),
 * attribute values quoted, one root element named svg. Returns the root's
 * start tag (malloc'd) or NULL. */
static char *xml_check(const char *s)
{
    char stack[64][32];
    int depth = 0, roots = 0;
    char *root = NULL;
    const char *p = s;
    while ((p = strchr(p, '<')) != NULL) {
        if (strncmp(p, "<?", 2) == 0) {
            p = strstr(p, "?>");
            if (!p)
                return NULL;
            continue;
        }
        if (strncmp(p, "<!--", 4) == 0) {
            p = strstr(p, "-->");
            if (!p)
                return NULL;
            continue;
        }
        const char *q = p + 1;
        bool closing = *q == '/';
        if (closing)
            ++q;
        size_t len = strcspn(q, " \t\r\n/>");
        if (len == 0 || len >= 32)
            return NULL;
        /* find the end of the tag, skipping quoted attribute values */
        const char *e = q + len;
        char quote = 0;
        for (; *e && (quote || *e != '>'); ++e)
            if (quote && *e == quote)
                quote = 0;
            else if (!quote && (*e == '"' || *e == '\''))
                quote = *e;
        if (*e != '>')
            return NULL;
        bool self = e[-1] == '/';
        if (closing) {
            if (depth == 0 || strncmp(stack[depth - 1], q, len) != 0 ||
                stack[depth - 1][len] != '\0')
                return NULL;
            --depth;
        } else {
            if (depth == 0) {
                ++roots;
                free(root);
                root = strndup(p, (size_t)(e - p + 1));
            }
            if (!self) {
                if (depth == 64)
                    return NULL;
                memcpy(stack[depth], q, len);
                stack[depth][len] = '\0';
                ++depth;
            }
        }
        p = e + 1;
    }
    if (depth != 0 || roots != 1) {
        free(root);
        return NULL;
    }
    return root;
}

static double attr_pt(const char *tag, const char *name)
{
    char key[32];
    snprintf(key, sizeof key, " %s=\"", name);
    const char *p = strstr(tag, key);
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

static void test_svg_pdf_csv(void **state)
{
    (void)state;
    gd_error err = {0};
    gdr_figure *fig = make_figure(800, 600, &err);
    assert_non_null(fig);
    char ps[128], pp[128], pc[128];
    path_of(ps, sizeof ps, "a.svg");
    path_of(pp, sizeof pp, "a.pdf");
    path_of(pc, sizeof pc, "a.csv");
    assert_int_equal(gdr_figure_write_svg(fig, ps, &err), GD_OK);
    assert_int_equal(gdr_figure_write_pdf(fig, pp, &err), GD_OK);
    assert_int_equal(gdr_figure_write_csv(fig, pc, &err), GD_OK);
    size_t n;
    char *svg = gd_test_read_file(ps, &n);
    assert_non_null(svg);
    char *root = xml_check(svg);
    if (root == NULL)
        fail_msg("%s is not well-formed", ps);
    assert_true(strncmp(root, "<svg", 4) == 0);
    /* 800 x 600 px at 100 dpi = 576 x 432 pt */
    gd_assert_rel(attr_pt(root, "width"), 576.0, 1e-6);
    gd_assert_rel(attr_pt(root, "height"), 432.0, 1e-6);
    free(root);
    free(svg);
    char *pdf = gd_test_read_file(pp, &n);
    assert_true(n > 1000 && strncmp(pdf, "%PDF-", 5) == 0);
    assert_non_null(strstr(pdf + n - 32, "%%EOF"));
    free(pdf);
    char *csv = gd_test_read_file(pc, &n);
    assert_true(strncmp(csv, "panel,series,x_label,y_label,x,y\n", 33) == 0);
    int lines = 0;
    for (size_t i = 0; i < n; ++i)
        lines += csv[i] == '\n';
    assert_int_equal(lines, 1 + NT + NF);
    /* the first point: t = 0, delta = 1e-7 + 1e-7 (sin 0 = 0) */
    const char *row1 = strchr(csv, '\n') + 1;
    assert_true(strncmp(row1, "1,\"δ\",\"t / s\",\"δ / m\",0,", 26) == 0);
    char *r1 = strndup(row1, strcspn(row1, "\n"));
    gd_assert_rel(strtod(strrchr(r1, ',') + 1, NULL), 2e-7, 1e-15);
    free(r1);
    free(csv);
    /* the axes' ticks: nm on the deflection, decades on the spectrum */
    const gdr_ticks *ty = gdr_axes_ticks(gdr_figure_axes(fig, 0, 0), GDR_AXIS_Y);
    assert_true(ty->use_prefix);
    assert_int_equal(ty->scale_exp, -9);
    const gdr_ticks *tl = gdr_axes_ticks(gdr_figure_axes(fig, 1, 0), GDR_AXIS_Y);
    assert_true(tl->log);
    gd_assert_rel(tl->value[0], 1e-9, 1e-12);
    gd_assert_rel(tl->value[tl->n - 1], 1e-6, 1e-12);
    gdr_figure_free(fig);
}

static gdr_figure *one_series(int w, const double *x, const double *y, size_t n)
{
    gd_error err = {0};
    gdr_figure *fig = gdr_figure_alloc(1, 1, w, 400, 100.0, &err);
    /* One font for every width: the tests below compare layouts at the
     * same text size (the default grows with the width). */
    gdr_figure_set_font_size(fig, 9.0);
    gdr_axes *a = gdr_figure_axes(fig, 0, 0);
    gdr_axes_set_label(a, GDR_AXIS_X, "<i>x</i>", "m", &err);
    gdr_axes_set_label(a, GDR_AXIS_Y, "<i>y</i>", "N", &err);
    gdr_series_style st = {.label = "a rather long legend entry", .color = -1};
    gdr_axes_add_series(a, x, y, n, &st, &err);
    assert_int_equal(err.status, GD_OK);
    return fig;
}

static void test_legend_placement(void **state)
{
    (void)state;
    double x[200], y[200];
    for (int i = 0; i < 200; ++i) {
        x[i] = i / 199.0;
        y[i] = x[i]; /* the diagonal: top-left and bottom-right are free */
    }
    unsigned char *buf = malloc(800 * 400 * 4);
    gd_error err = {0};
    gdr_figure *fig = one_series(800, x, y, 200);
    assert_int_equal(gdr_figure_render_rgba(fig, buf, &err), GD_OK);
    double lr[4], pr[4];
    bool inside;
    const gdr_axes *a = gdr_figure_axes(fig, 0, 0);
    assert_true(gdr_axes_legend_rect(a, lr, &inside));
    gdr_axes_plot_rect(a, pr);
    assert_true(inside);
    /* in a free corner: entirely above the diagonal or below it */
    double cx = lr[0] + 0.5 * lr[2], cy = lr[1] + 0.5 * lr[3];
    double u = (cx - pr[0]) / pr[2], v = 1.0 - (cy - pr[1]) / pr[3];
    assert_true(fabs(u - v) > 0.3);
    assert_true(lr[0] >= pr[0] && lr[0] + lr[2] <= pr[0] + pr[2]);
    gdr_figure_free(fig);
    /* a signal that fills the plot: the legend goes above it */
    for (int i = 0; i < 200; ++i)
        y[i] = sin(i * 0.9);
    fig = one_series(800, x, y, 200);
    assert_int_equal(gdr_figure_render_rgba(fig, buf, &err), GD_OK);
    a = gdr_figure_axes(fig, 0, 0);
    assert_true(gdr_axes_legend_rect(a, lr, &inside));
    gdr_axes_plot_rect(a, pr);
    assert_false(inside);
    assert_true(lr[1] + lr[3] <= pr[1] + 1e-9);
    assert_true(lr[1] >= 0.0);
    gdr_figure_free(fig);
    free(buf);
}

static void test_tick_count_follows_width(void **state)
{
    (void)state;
    double x[2] = {0.0, 1234.5}, y[2] = {-0.3, 11.0};
    unsigned char *buf = malloc(1600 * 400 * 4);
    gd_error err = {0};
    gdr_figure *narrow = one_series(300, x, y, 2), *wide = one_series(1600, x, y, 2);
    assert_int_equal(gdr_figure_render_rgba(narrow, buf, &err), GD_OK);
    assert_int_equal(gdr_figure_render_rgba(wide, buf, &err), GD_OK);
    const gdr_ticks *tn = gdr_axes_ticks(gdr_figure_axes(narrow, 0, 0), GDR_AXIS_X);
    const gdr_ticks *tw = gdr_axes_ticks(gdr_figure_axes(wide, 0, 0), GDR_AXIS_X);
    assert_true(tn->n >= 2 && tn->n < tw->n);
    /* at least 4 em (9 pt at 100 dpi = 12.5 px) between ticks */
    double pr[4];
    gdr_axes_plot_rect(gdr_figure_axes(narrow, 0, 0), pr);
    double sp = tn->step / 1234.5 * pr[2];
    assert_true(sp >= 4.0 * 12.5);
    /* the y range -0.3..11 (padded 4 %) gets the round ticks 0, 2, ... 10 */
    const gdr_ticks *ty = gdr_axes_ticks(gdr_figure_axes(wide, 0, 0), GDR_AXIS_Y);
    assert_true(ty->step == 2.0);
    assert_int_equal(ty->n, 6);
    for (int i = 0; i < ty->n; ++i)
        assert_true(ty->value[i] == 2.0 * i);
    gdr_figure_free(narrow);
    gdr_figure_free(wide);
    free(buf);
}

/* The polyline thinning (runs of points in one quarter-pixel column become
 * first, min, max, last) must keep single-sample extremes: a spike of one
 * sample among 200000 still reaches its pixel row. */
static void test_dense_series_keeps_spikes(void **state)
{
    (void)state;
    enum { N = 200000, W = 600, H = 300 };
    double *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y);
    for (int i = 0; i < N; ++i) {
        x[i] = (double)i / (N - 1);
        y[i] = 0.0;
    }
    y[N / 4] = 1.0;
    y[3 * N / 4] = -1.0;
    gd_error err = {0};
    gdr_figure *fig = gdr_figure_alloc(1, 1, W, H, 100.0, &err);
    gdr_axes *a = gdr_figure_axes(fig, 0, 0);
    gdr_axes_set_limits(a, GDR_AXIS_X, 0.0, 1.0);
    gdr_axes_set_limits(a, GDR_AXIS_Y, -1.25, 1.25);
    gdr_axes_set_grid(a, false);
    gdr_series_style st = {.color = GDR_OI_VERMILLION, .line_width_pt = 1.0};
    assert_int_equal(gdr_axes_add_series(a, x, y, N, &st, &err), GD_OK);
    unsigned char *buf = malloc((size_t)W * H * 4);
    assert_int_equal(gdr_figure_render_rgba(fig, buf, &err), GD_OK);
    double pr[4];
    gdr_axes_plot_rect(a, pr);
    for (int k = 0; k < 2; ++k) {
        double xv = k == 0 ? 0.25 : 0.75, yv = k == 0 ? 1.0 : -1.0;
        int px = (int)lround(pr[0] + xv * pr[2]);
        int py = (int)lround(pr[1] + (1.25 - yv) / 2.5 * pr[3]);
        /* vermillion (213, 94, 0) within 2 px of the spike's tip */
        bool found = false;
        for (int yy = py - 2; yy <= py + 2 && !found; ++yy)
            for (int xx = px - 3; xx <= px + 3 && !found; ++xx) {
                const unsigned char *p = buf + 4 * ((size_t)yy * W + (size_t)xx);
                found = p[0] > 150 && p[1] < 150 && p[2] < 80;
            }
        if (!found)
            fail_msg("spike %d at pixel (%d, %d) not drawn", k, px, py);
    }
    free(buf);
    free(x);
    free(y);
    gdr_figure_free(fig);
}

static void test_png_writer_round_trip(void **state)
{
    (void)state;
    /* straight (not premultiplied) RGBA, including half transparency */
    const uint8_t px[2 * 3 * 4] = {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0,
                                   10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
    char p[128];
    path_of(p, sizeof p, "t.png");
    gdr_png_text tx[2] = {{"geardyn:case", "rt"}, {"Comment", "ü"}};
    gd_error err = {0};
    assert_int_equal(gdr_png_write_rgba(p, 3, 2, 12, px, tx, 2, &err), GD_OK);
    png_read img;
    assert_int_equal(read_png(p, &img), 0);
    assert_int_equal(img.w, 3);
    assert_int_equal(img.h, 2);
    assert_memory_equal(img.rgba, px, sizeof px);
    assert_int_equal(img.color_type, PNG_COLOR_TYPE_RGB_ALPHA); /* transparent pixels */
    assert_string_equal(text_value(&img, "geardyn:case"), "rt");
    assert_string_equal(text_value(&img, "Comment"), "ü"); /* via iTXt, UTF-8 intact */
    free(img.rgba);
    /* the ASCII one is a tEXt chunk, the UTF-8 one an iTXt chunk */
    size_t nf;
    char *raw = gd_test_read_file(p, &nf);
    bool text_chunk = false, itxt_chunk = false;
    for (size_t i = 0; i + 16 < nf; ++i) {
        text_chunk |= memcmp(raw + i, "tEXtgeardyn:case", 16) == 0;
        itxt_chunk |= memcmp(raw + i, "iTXtComment", 11) == 0;
    }
    assert_true(text_chunk && itxt_chunk);
    free(raw);
    /* no stray temporary beside it */
    char tmp[160];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", p, (long)getpid());
    assert_int_equal(access(tmp, F_OK), -1);
    /* every pixel opaque: stored as RGB, the same pixels read back */
    uint8_t op[sizeof px];
    memcpy(op, px, sizeof op);
    for (size_t i = 3; i < sizeof op; i += 4)
        op[i] = 255;
    assert_int_equal(gdr_png_write_rgba(p, 3, 2, 12, op, tx, 2, &err), GD_OK);
    assert_int_equal(read_png(p, &img), 0);
    assert_int_equal(img.color_type, PNG_COLOR_TYPE_RGB);
    assert_memory_equal(img.rgba, op, sizeof op);
    free(img.rgba);
    /* cairo's opaque ARGB32 words written as they are: the same file */
    uint32_t argb[6];
    for (int i = 0; i < 6; ++i)
        argb[i] = 0xff000000u | (uint32_t)op[4 * i] << 16 | (uint32_t)op[4 * i + 1] << 8 |
                  op[4 * i + 2];
    assert_true(gdr_png_argb32_opaque(3, 2, 12, (const uint8_t *)argb));
    char q[128];
    path_of(q, sizeof q, "t2.png");
    assert_int_equal(gdr_png_write_argb32_opaque(q, 3, 2, 12, (const uint8_t *)argb, tx, 2,
                                                 &err), GD_OK);
    gd_test_assert_same_file(p, q);
    argb[4] &= 0x7fffffffu; /* one pixel not opaque */
    assert_false(gdr_png_argb32_opaque(3, 2, 12, (const uint8_t *)argb));
    /* errors name the path; a bad key is refused */
    gdr_png_text bad = {"", "x"};
    assert_int_equal(gdr_png_write_rgba(p, 3, 2, 12, px, &bad, 1, &err), GD_ERR_INPUT);
    assert_non_null(strstr(err.message, "t.png"));
    gd_error_init(&err);
    assert_int_equal(gdr_png_write_rgba("/nonexistent-dir/x.png", 3, 2, 12, px, NULL, 0, &err),
                     GD_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent-dir/x.png"));
}

/* The default font prints at least 7 pt at 170 mm wide: 9 pt for the
 * report's 1200 px at 150 dpi (576 pt wide, printed at 0.837: notes at
 * 8.5 pt print at 7.1 pt), larger for a wider figure. */
static void test_font_for_print_width(void **state)
{
    (void)state;
    assert_true(gdr_plot_font_for_width(1200, 150.0) == 9.0);
    assert_true(gdr_plot_font_for_width(600, 100.0) == 9.0);
    /* 2400 px at 150 dpi: 1152 pt, printed at 0.418: 7 / 0.418 + 0.5 = 17.23 */
    assert_true(gdr_plot_font_for_width(2400, 150.0) == 17.25);
    gd_error err = {0};
    gdr_figure *f = gdr_figure_alloc(1, 1, 2400, 800, 150.0, &err);
    assert_non_null(f);
    double pt = gdr_figure_font_size(f);
    assert_true(pt == 17.25);
    double printed = (pt - 0.5) * (GDR_PRINT_WIDTH_MM / 25.4 * 72.0) / (2400 / 150.0 * 72.0);
    assert_true(printed >= GDR_PRINT_MIN_PT && printed < GDR_PRINT_MIN_PT + 0.15);
    gdr_figure_free(f);
}

static void test_errors(void **state)
{
    (void)state;
    gd_error err = {0};
    assert_null(gdr_figure_alloc(0, 1, 100, 100, 100.0, &err));
    assert_int_equal(err.status, GD_ERR_INPUT);
    gd_error_init(&err);
    gdr_figure *fig = gdr_figure_alloc(1, 1, 200, 200, 100.0, &err);
    gdr_axes *a = gdr_figure_axes(fig, 0, 0);
    /* bad markup is refused with the label in the message, never printed */
    assert_int_equal(gdr_axes_set_title(a, "<b>open", &err), GD_ERR_INPUT);
    assert_non_null(strstr(err.message, "<b>open"));
    gd_error_init(&err);
    assert_int_equal(gdr_figure_write_svg(fig, "/nonexistent-dir/x.svg", &err), GD_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent-dir/x.svg"));
    /* plain text made safe for markup */
    char esc[32];
    gd_error_init(&err);
    assert_int_equal(gdr_plot_escape("a<b & c", esc, sizeof esc, &err), GD_OK);
    assert_string_equal(esc, "a&lt;b &amp; c");
    assert_int_equal(gdr_plot_escape("a<b & c", esc, 8, &err), GD_ERR_INPUT);
    /* an empty axes, a log axis with non-positive data: still a figure */
    double x[3] = {1, 2, 3}, y[3] = {-1, 0, NAN};
    gdr_axes_set_log(a, GDR_AXIS_Y, true);
    gd_error_init(&err);
    assert_int_equal(gdr_axes_add_series(a, x, y, 3, NULL, &err), GD_OK);
    unsigned char *buf = malloc(200 * 200 * 4);
    assert_int_equal(gdr_figure_render_rgba(fig, buf, &err), GD_OK);
    const gdr_ticks *t = gdr_axes_ticks(a, GDR_AXIS_Y);
    assert_true(t->log && t->n >= 1);
    free(buf);
    gdr_figure_free(fig);
    gdr_figure_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_png_decodes_with_provenance),
        cmocka_unit_test(test_svg_pdf_csv),
        cmocka_unit_test(test_legend_placement),
        cmocka_unit_test(test_tick_count_follows_width),
        cmocka_unit_test(test_dense_series_keeps_spikes),
        cmocka_unit_test(test_png_writer_round_trip),
        cmocka_unit_test(test_font_for_print_width),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
