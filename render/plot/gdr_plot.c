/* gdr_plot.c — the figure and axes objects, and the files they become:
 * PNG (cairo image surface -> gdr_png with tEXt provenance: an opaque
 * figure's bytes as they are, stored as RGB, else unpremultiplied RGBA), SVG and PDF (cairo vector surfaces, scaled so that one
 * drawing routine in PNG-pixel units serves all three) and the CSV of the
 * data behind the figure. Every file is written under a temporary name and
 * renamed into place.
 *
 * Layout and drawing live in gdr_plot_draw.c.
 *
 * Why a plot layer of our own: Debian 12's one C plotting library that
 * draws through cairo and pango is PLplot 5.15 (libplplot-dev with
 * plplot-driver-cairo: pngcairo, svgcairo, pdfcairo, extcairo). Its layout
 * is its own; ours (labels measured before the margins are fixed, shared
 * panel margins, the least-crossed legend slot, the CSV of the plotted data,
 * byte-identical PNGs with provenance) and every figure test would have to
 * be rebuilt on it. A possible later change, not a missing library.
 */
#define _POSIX_C_SOURCE 200809L /* getpid */
#include "gdr_plot_impl.h"

#include <assert.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <errno.h>
#include <math.h>
#include <pango/pangocairo.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gd_atomic_file.h"
#include "gd_format.h"
#include "geardyn/version.h"
#include "gdr_png.h"

/* ---- strings ---------------------------------------------------------- */

gd_status gdr_plot_dup_markup(const char *markup, char **out, gd_error *err)
{
    *out = NULL;
    if (markup == NULL)
        return GD_OK;
    GError *gerr = NULL;
    if (!pango_parse_markup(markup, -1, 0, NULL, NULL, NULL, &gerr)) {
        gd_status st = gd_error_set(err, GD_ERR_INPUT, "plot label \"%s\": invalid markup: %s",
                                    markup, gerr ? gerr->message : "?");
        if (gerr)
            g_error_free(gerr);
        return st;
    }
    size_t n = strlen(markup) + 1;
    *out = malloc(n);
    if (*out == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "out of memory for a %zu-byte label", n);
    memcpy(*out, markup, n);
    return GD_OK;
}

char *gdr_plot_plain_text(const char *markup)
{
    char *text = NULL;
    const char *src = markup ? markup : "";
    if (!pango_parse_markup(src, -1, 0, NULL, &text, NULL, NULL))
        text = NULL;
    const char *t = text ? text : src;
    size_t n = strlen(t) + 1;
    char *out = malloc(n);
    if (out)
        memcpy(out, t, n);
    g_free(text);
    return out;
}

gd_status gdr_plot_escape(const char *plain, char *out, size_t out_size, gd_error *err)
{
    assert(plain != NULL && out != NULL && out_size > 0);
    char *esc = g_markup_escape_text(plain, -1);
    size_t n = strlen(esc);
    gd_status st = GD_OK;
    if (n >= out_size) {
        st = gd_error_set(err, GD_ERR_INPUT, "plot text \"%s\": %zu bytes escaped, room for %zu",
                          plain, n, out_size - 1);
        out[0] = '\0';
    } else {
        memcpy(out, esc, n + 1);
    }
    g_free(esc);
    return st;
}

static gd_status replace_markup(char **slot, const char *markup, gd_error *err)
{
    char *copy;
    gd_status st = gdr_plot_dup_markup(markup, &copy, err);
    if (st != GD_OK)
        return st;
    free(*slot);
    *slot = copy;
    return GD_OK;
}

/* Grows a vector to hold one more element of size `size`. */
static gd_status grow(void **items, size_t *cap, size_t n, size_t size, gd_error *err)
{
    if (n < *cap)
        return GD_OK;
    size_t nc = *cap ? 2 * *cap : 8;
    if (nc > SIZE_MAX / size)
        return gd_error_set(err, GD_ERR_NOMEM, "plot: too many items (%zu)", n);
    void *p = realloc(*items, nc * size);
    if (p == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "plot: out of memory for %zu items", nc);
    *items = p;
    *cap = nc;
    return GD_OK;
}

/* ---- figure ----------------------------------------------------------- */

static void axes_init(gdr_axes *a)
{
    memset(a, 0, sizeof *a);
    a->grid = true;
    a->legend_mode = GDR_LEGEND_AUTO;
}

static void axes_fini(gdr_axes *a)
{
    free(a->title);
    for (int i = 0; i < 2; ++i) {
        free(a->ax[i].quantity);
        free(a->ax[i].unit);
    }
    for (size_t i = 0; i < a->n_series; ++i) {
        free(a->series[i].x);
        free(a->series[i].y);
        free(a->series[i].label);
    }
    free(a->series);
    for (size_t i = 0; i < a->n_bands; ++i)
        free(a->bands[i].label);
    free(a->bands);
    for (size_t i = 0; i < a->n_lines; ++i) {
        free(a->lines[i].label);
        free(a->lines[i].legend);
    }
    gdr_plot_map_free(a->map);
    free(a->lines);
    for (size_t i = 0; i < a->n_notes; ++i)
        free(a->notes[i].markup);
    free(a->notes);
}

gdr_figure *gdr_figure_alloc(int rows, int cols, int width_px, int height_px, double dpi,
                             gd_error *err)
{
    if (rows < 1 || cols < 1 || rows > 16 || cols > 16) {
        gd_error_set(err, GD_ERR_INPUT, "figure: %d x %d panels: must be 1..16 each", rows,
                     cols);
        return NULL;
    }
    if (width_px < 64 || height_px < 64 || width_px > 20000 || height_px > 20000) {
        gd_error_set(err, GD_ERR_INPUT, "figure: %d x %d pixels: must be 64..20000 each",
                     width_px, height_px);
        return NULL;
    }
    if (!(dpi >= 36.0 && dpi <= 1200.0)) {
        gd_error_set(err, GD_ERR_INPUT, "figure: dpi = %g: must be in [36, 1200]", dpi);
        return NULL;
    }
    gdr_figure *f = calloc(1, sizeof *f);
    if (f == NULL)
        goto fail;
    f->rows = rows;
    f->cols = cols;
    f->width_px = width_px;
    f->height_px = height_px;
    f->dpi = dpi;
    f->font_pt = gdr_plot_font_for_width(width_px, dpi);
    f->axes = calloc((size_t)rows * (size_t)cols, sizeof *f->axes);
    if (f->axes == NULL)
        goto fail;
    for (int i = 0; i < rows * cols; ++i)
        axes_init(&f->axes[i]);
    return f;
fail:
    gdr_figure_free(f);
    gd_error_set(err, GD_ERR_NOMEM, "figure: out of memory");
    return NULL;
}

void gdr_figure_free(gdr_figure *f)
{
    if (f == NULL)
        return;
    if (f->axes)
        for (int i = 0; i < f->rows * f->cols; ++i)
            axes_fini(&f->axes[i]);
    free(f->axes);
    free(f->title);
    free(f->case_id);
    free(f->input_hash);
    free(f);
}

gd_status gdr_figure_set_title(gdr_figure *f, const char *markup, gd_error *err)
{
    assert(f != NULL);
    return replace_markup(&f->title, markup, err);
}

static gd_status dup_plain(char **slot, const char *s, gd_error *err)
{
    free(*slot);
    *slot = NULL;
    if (s == NULL)
        return GD_OK;
    size_t n = strlen(s) + 1;
    *slot = malloc(n);
    if (*slot == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "figure: out of memory");
    memcpy(*slot, s, n);
    return GD_OK;
}

gd_status gdr_figure_set_provenance(gdr_figure *f, const char *case_id,
                                    const char *input_hash, gd_error *err)
{
    assert(f != NULL);
    gd_status st = dup_plain(&f->case_id, case_id, err);
    if (st == GD_OK)
        st = dup_plain(&f->input_hash, input_hash, err);
    return st;
}

gdr_axes *gdr_figure_axes(gdr_figure *f, int row, int col)
{
    assert(f != NULL && row >= 0 && row < f->rows && col >= 0 && col < f->cols);
    return &f->axes[row * f->cols + col];
}

double gdr_plot_font_for_width(int width_px, double dpi)
{
    /* The figure's width in its own points, and the scale at which it
     * prints GDR_PRINT_WIDTH_MM wide; the smallest text is the base size
     * less 0.5 pt (gdr_plot_draw.c). Rounded up to a quarter point. */
    double fig_pt = width_px / dpi * 72.0;
    double print_pt = GDR_PRINT_WIDTH_MM / 25.4 * 72.0;
    double need = GDR_PRINT_MIN_PT * fig_pt / print_pt + 0.5;
    double pt = ceil(4.0 * need - 1e-9) / 4.0;
    return pt > 9.0 ? pt : 9.0;
}

double gdr_figure_font_size(const gdr_figure *f)
{
    return f->font_pt;
}

void gdr_figure_set_font_size(gdr_figure *f, double pt)
{
    assert(f != NULL && pt > 2.0 && pt < 72.0);
    f->font_pt = pt;
}

void gdr_figure_size(const gdr_figure *f, int *width_px, int *height_px)
{
    *width_px = f->width_px;
    *height_px = f->height_px;
}

/* Only in a build with AddressSanitizer (GCC's __SANITIZE_ADDRESS__,
 * clang's __has_feature): the default font map of this thread let go, so
 * that its fonts are freed before the leak checker looks. Not
 * cairo_debug_reset_static_data() nor FcFini(): each asserts (aborting the
 * program at its very end) when a font is still referenced, which pango
 * 1.50's font-matching worker threads can still do on a busy machine
 * (seen once in the sanitizer build's test_plot). What fontconfig keeps
 * of its configuration is left to the process's exit, and the sanitizer
 * build's leak checker is told so (tests/lsan.supp). */
#if defined(__SANITIZE_ADDRESS__)
#define GDR_RELEASE_FONT_CACHES 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GDR_RELEASE_FONT_CACHES 1
#endif
#endif

void gdr_plot_release_caches(void)
{
#ifdef GDR_RELEASE_FONT_CACHES
    pango_cairo_font_map_set_default(NULL);
#endif
}

/* ---- axes ------------------------------------------------------------- */

gd_status gdr_axes_set_title(gdr_axes *a, const char *markup, gd_error *err)
{
    assert(a != NULL);
    return replace_markup(&a->title, markup, err);
}

gd_status gdr_axes_set_label(gdr_axes *a, gdr_axis axis, const char *quantity,
                             const char *unit, gd_error *err)
{
    assert(a != NULL && (axis == GDR_AXIS_X || axis == GDR_AXIS_Y));
    gd_status st = replace_markup(&a->ax[axis].quantity, quantity, err);
    if (st == GD_OK)
        st = replace_markup(&a->ax[axis].unit, unit, err);
    return st;
}

void gdr_axes_set_log(gdr_axes *a, gdr_axis axis, bool log)
{
    a->ax[axis].log = log;
}

void gdr_axes_set_limits(gdr_axes *a, gdr_axis axis, double lo, double hi)
{
    assert(isfinite(lo) && isfinite(hi) && lo < hi);
    a->ax[axis].fixed = true;
    a->ax[axis].lo = lo;
    a->ax[axis].hi = hi;
}

gd_status gdr_axes_set_ticks(gdr_axes *a, gdr_axis axis, const double *values,
                             const char *const *labels, int n, gd_error *err)
{
    assert(a != NULL && n >= 0);
    gdr_ticks *t = &a->ax[axis].custom;
    if (n > GDR_TICKS_MAX)
        return gd_error_set(err, GD_ERR_INPUT, "axes: %d ticks: at most %d", n, GDR_TICKS_MAX);
    memset(t, 0, sizeof *t);
    for (int i = 0; i < n; ++i) {
        char *m = NULL;
        gd_status st = gdr_plot_dup_markup(labels[i], &m, err);
        if (st != GD_OK)
            return st;
        size_t len = m != NULL ? strlen(m) : 0;
        if (len >= GDR_TICK_LABEL_MAX) {
            free(m);
            memset(t, 0, sizeof *t);
            return gd_error_set(err, GD_ERR_INPUT, "axes: tick label of %zu bytes: at most %d",
                                len, GDR_TICK_LABEL_MAX - 1);
        }
        t->value[i] = values[i];
        snprintf(t->label[i], sizeof t->label[i], "%s", m != NULL ? m : "");
        free(m);
    }
    t->n = n;
    return GD_OK;
}

void gdr_axes_set_log_decades(gdr_axes *a, gdr_axis axis, double decades)
{
    assert(a != NULL && decades > 0.0 && decades <= 30.0);
    a->ax[axis].max_decades = decades;
}

void gdr_axes_set_unit_mode(gdr_axes *a, gdr_axis axis, gdr_unit_mode mode)
{
    a->ax[axis].mode = mode;
}

void gdr_axes_set_legend(gdr_axes *a, gdr_legend_mode mode)
{
    a->legend_mode = mode;
}

void gdr_axes_set_grid(gdr_axes *a, bool on)
{
    a->grid = on;
}

gd_status gdr_axes_add_series(gdr_axes *a, const double *x, const double *y, size_t n,
                              const gdr_series_style *style, gd_error *err)
{
    assert(a != NULL && (n == 0 || (x != NULL && y != NULL)));
    gdr_series_style st0 = {0};
    st0.color = -1;
    const gdr_series_style *st = style ? style : &st0;
    gd_status s = grow((void **)&a->series, &a->cap_series, a->n_series, sizeof *a->series,
                       err);
    if (s != GD_OK)
        return s;
    if (n > SIZE_MAX / sizeof(double))
        return gd_error_set(err, GD_ERR_NOMEM, "plot: series of %zu points too large", n);
    gdr_series_ ser = {0};
    ser.st = *st;
    ser.n = n;
    size_t bytes = (n ? n : 1) * sizeof(double);
    ser.x = malloc(bytes);
    ser.y = malloc(bytes);
    if (ser.x == NULL || ser.y == NULL) {
        s = gd_error_set(err, GD_ERR_NOMEM, "plot: out of memory for %zu points", n);
        goto fail;
    }
    if (n) {
        memcpy(ser.x, x, n * sizeof(double));
        memcpy(ser.y, y, n * sizeof(double));
    }
    s = gdr_plot_dup_markup(st->label && st->label[0] ? st->label : NULL, &ser.label, err);
    if (s != GD_OK)
        goto fail;
    ser.st.label = NULL; /* the copy is ser.label */
    ser.color = st->color >= 0 ? st->color : a->next_color++;
    a->series[a->n_series++] = ser;
    return GD_OK;
fail:
    free(ser.x);
    free(ser.y);
    return s;
}

gd_status gdr_axes_add_band(gdr_axes *a, gdr_axis axis, double lo, double hi,
                            const char *label, int color, gd_error *err)
{
    assert(a != NULL);
    if (!(isfinite(lo) && isfinite(hi)))
        return gd_error_set(err, GD_ERR_INPUT, "plot band [%g, %g]: bounds must be finite",
                            lo, hi);
    gd_status s = grow((void **)&a->bands, &a->cap_bands, a->n_bands, sizeof *a->bands, err);
    if (s != GD_OK)
        return s;
    gdr_band_ b = {axis, fmin(lo, hi), fmax(lo, hi), NULL, color};
    s = gdr_plot_dup_markup(label && label[0] ? label : NULL, &b.label, err);
    if (s != GD_OK)
        return s;
    a->bands[a->n_bands++] = b;
    return GD_OK;
}

gd_status gdr_axes_add_refline(gdr_axes *a, gdr_axis axis, double value,
                               const char *label, gd_error *err)
{
    return gdr_axes_add_refline_style(a, axis, value, label, NULL, -1, GDR_DASH_DASHED, err);
}

void gdr_axes_set_refline_rows(gdr_axes *a, int rows)
{
    assert(a != NULL && rows >= 1 && rows <= 4);
    a->refline_rows = rows;
}

gd_status gdr_axes_add_refline_style(gdr_axes *a, gdr_axis axis, double value,
                                     const char *label, const char *legend, int color,
                                     gdr_dash dash, gd_error *err)
{
    assert(a != NULL);
    if (!isfinite(value))
        return gd_error_set(err, GD_ERR_INPUT, "plot reference line at %g: must be finite",
                            value);
    gd_status s = grow((void **)&a->lines, &a->cap_lines, a->n_lines, sizeof *a->lines, err);
    if (s != GD_OK)
        return s;
    gdr_refline_ l = {axis, value, NULL, color, dash, NULL};
    s = gdr_plot_dup_markup(label && label[0] ? label : NULL, &l.label, err);
    if (s == GD_OK)
        s = gdr_plot_dup_markup(legend && legend[0] ? legend : NULL, &l.legend, err);
    if (s != GD_OK) {
        free(l.label);
        return s;
    }
    a->lines[a->n_lines++] = l;
    return GD_OK;
}

gd_status gdr_axes_add_text(gdr_axes *a, double x, double y, const char *markup,
                            gdr_anchor anchor, bool marker, gd_error *err)
{
    assert(a != NULL && markup != NULL);
    if (!(isfinite(x) && isfinite(y)))
        return gd_error_set(err, GD_ERR_INPUT, "plot text at (%g, %g): must be finite", x, y);
    gd_status s = grow((void **)&a->notes, &a->cap_notes, a->n_notes, sizeof *a->notes, err);
    if (s != GD_OK)
        return s;
    gdr_note_ t = {x, y, NULL, anchor, marker};
    s = gdr_plot_dup_markup(markup, &t.markup, err);
    if (s != GD_OK)
        return s;
    a->notes[a->n_notes++] = t;
    return GD_OK;
}

const gdr_ticks *gdr_axes_ticks(const gdr_axes *a, gdr_axis axis)
{
    return &a->ax[axis].ticks;
}

bool gdr_axes_legend_rect(const gdr_axes *a, double rect[4], bool *inside)
{
    if (!a->has_legend)
        return false;
    memcpy(rect, a->legend, sizeof a->legend);
    if (inside)
        *inside = a->legend_inside;
    return true;
}

void gdr_axes_plot_rect(const gdr_axes *a, double rect[4])
{
    memcpy(rect, a->plot, sizeof a->plot);
}

/* ---- files ------------------------------------------------------------ */

static char *temp_name(const char *path)
{
    size_t n = strlen(path) + 32;
    char *tmp = malloc(n);
    if (tmp)
        snprintf(tmp, n, "%s.tmp.%ld", path, (long)getpid());
    return tmp;
}

static gd_status finish_rename(const char *tmp, const char *path, gd_error *err)
{
    if (rename(tmp, path) != 0) {
        gd_status st = gd_error_set(err, GD_ERR_IO, "%s: cannot rename from %s: %s", path,
                                    tmp, strerror(errno));
        remove(tmp);
        return st;
    }
    return GD_OK;
}

/* Cairo premultiplied native-endian ARGB32 -> straight RGBA8. */
static void argb_to_rgba(const unsigned char *src, int stride, int w, int h,
                         unsigned char *dst)
{
    for (int y = 0; y < h; ++y) {
        const uint32_t *row = (const uint32_t *)(const void *)(src + (size_t)y * (size_t)stride);
        unsigned char *out = dst + (size_t)y * (size_t)w * 4u;
        for (int x = 0; x < w; ++x) {
            uint32_t p = row[x];
            unsigned a = p >> 24, r = (p >> 16) & 255u, g = (p >> 8) & 255u, b = p & 255u;
            if (a != 0 && a != 255) {
                r = (r * 255u + a / 2u) / a;
                g = (g * 255u + a / 2u) / a;
                b = (b * 255u + a / 2u) / a;
            }
            out[4 * x + 0] = (unsigned char)r;
            out[4 * x + 1] = (unsigned char)g;
            out[4 * x + 2] = (unsigned char)b;
            out[4 * x + 3] = (unsigned char)a;
        }
    }
}

/* f drawn on a new image surface (*out; the caller destroys it). */
static gd_status render_surface(gdr_figure *f, cairo_surface_t **out, gd_error *err)
{
    cairo_surface_t *s =
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, f->width_px, f->height_px);
    *out = NULL;
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
        gd_status st = gd_error_set(err, GD_ERR_NOMEM, "figure %d x %d: cairo: %s",
                                    f->width_px, f->height_px,
                                    cairo_status_to_string(cairo_surface_status(s)));
        cairo_surface_destroy(s);
        return st;
    }
    cairo_t *cr = cairo_create(s);
    gdr_plot_draw(f, cr);
    cairo_status_t cs = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    if (cs != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(s);
        return gd_error_set(err, GD_ERR_IO, "figure: cairo: %s", cairo_status_to_string(cs));
    }
    *out = s;
    return GD_OK;
}

gd_status gdr_figure_render_rgba(gdr_figure *f, unsigned char *rgba, gd_error *err)
{
    assert(f != NULL && rgba != NULL);
    cairo_surface_t *s;
    gd_status st = render_surface(f, &s, err);
    if (st != GD_OK)
        return st;
    argb_to_rgba(cairo_image_surface_get_data(s), cairo_image_surface_get_stride(s),
                 f->width_px, f->height_px, rgba);
    cairo_surface_destroy(s);
    return GD_OK;
}

gd_status gdr_figure_write_png(gdr_figure *f, const char *path, gd_error *err)
{
    assert(f != NULL && path != NULL);
    cairo_surface_t *s;
    gd_status st = render_surface(f, &s, err);
    if (st != GD_OK)
        return st;
    const unsigned char *argb = cairo_image_surface_get_data(s);
    size_t argb_stride = (size_t)cairo_image_surface_get_stride(s);
    bool opaque = gdr_png_argb32_opaque(f->width_px, f->height_px, argb_stride, argb);
    /* A figure is drawn on white, so opaque: cairo's bytes go to the PNG
     * writer as they are. Otherwise they are unpremultiplied into RGBA
     * first. */
    size_t stride = (size_t)f->width_px * 4u;
    unsigned char *rgba = opaque ? NULL : malloc(stride * (size_t)f->height_px);
    if (!opaque && rgba == NULL) {
        cairo_surface_destroy(s);
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory for %d x %d pixels", path,
                            f->width_px, f->height_px);
    }
    if (!opaque)
        argb_to_rgba(argb, (int)argb_stride, f->width_px, f->height_px, rgba);
    char *title = gdr_plot_plain_text(f->title);
    gdr_png_text texts[5];
    size_t n = 0;
    texts[n++] = (gdr_png_text){"Software", "geardyn " GD_VERSION};
    texts[n++] = (gdr_png_text){"geardyn:version", GD_VERSION};
    if (f->case_id)
        texts[n++] = (gdr_png_text){"geardyn:case", f->case_id};
    if (f->input_hash)
        texts[n++] = (gdr_png_text){"geardyn:input-hash", f->input_hash};
    if (title && title[0])
        texts[n++] = (gdr_png_text){"Title", title};
    if (opaque)
        st = gdr_png_write_argb32_opaque(path, f->width_px, f->height_px, argb_stride, argb,
                                         texts, n, err);
    else
        st = gdr_png_write_rgba(path, f->width_px, f->height_px, stride, rgba, texts, n, err);
    free(title);
    free(rgba);
    cairo_surface_destroy(s);
    return st;
}

typedef enum { VEC_SVG, VEC_PDF } vec_kind;

/* The SVG as cairo writes it, in memory. */
typedef struct {
    char *data;
    size_t len, cap;
    bool failed;
} svg_buf;

static cairo_status_t svg_append(void *user, const unsigned char *data, unsigned int n)
{
    svg_buf *b = user;
    if (b->len + n > b->cap) {
        size_t cap = b->cap ? b->cap : 64 * 1024;
        while (cap < b->len + n)
            cap *= 2;
        char *p = realloc(b->data, cap);
        if (p == NULL) {
            b->failed = true;
            return CAIRO_STATUS_NO_MEMORY;
        }
        b->data = p;
        b->cap = cap;
    }
    memcpy(b->data + b->len, data, n);
    b->len += n;
    return CAIRO_STATUS_SUCCESS;
}

/* Where needle (n bytes) first occurs in b at or after from, or b->len. */
static size_t svg_find(const svg_buf *b, size_t from, const char *needle, size_t n)
{
    for (size_t i = from; i + n <= b->len; ++i)
        if (b->data[i] == needle[0] && memcmp(b->data + i, needle, n) == 0)
            return i;
    return b->len;
}

/* cairo names the SVG's root group after the surface's serial number,
 * which it takes from one process-wide counter ("surface1032"): the
 * number says how many surfaces the process made before, so it changes
 * with anything drawn earlier and, with figures written on several
 * threads, from run to run. Our figures refer to it nowhere: every
 * figure's root group becomes "surface1". An SVG with more than one such
 * group or a reference to one ("#surface", as cairo writes for a pattern
 * drawn from another surface) is left as cairo wrote it. */
static void svg_fix_root_id(svg_buf *b)
{
    static const char key[] = "<g id=\"surface";
    const size_t kn = sizeof key - 1;
    size_t i = svg_find(b, 0, key, kn);
    if (i == b->len || svg_find(b, i + kn, key, kn) != b->len ||
        svg_find(b, 0, "#surface", 8) != b->len)
        return;
    size_t d = i + kn, e = d;
    while (e < b->len && b->data[e] >= '0' && b->data[e] <= '9')
        e++;
    if (e == d || e >= b->len || b->data[e] != '"')
        return;
    b->data[d] = '1';
    memmove(b->data + d + 1, b->data + e, b->len - e);
    b->len -= e - d - 1;
}

static gd_status write_vector(gdr_figure *f, const char *path, vec_kind kind, gd_error *err)
{
    assert(f != NULL && path != NULL);
    char *tmp = temp_name(path);
    if (tmp == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
    double k = 72.0 / f->dpi; /* points per PNG pixel */
    double wpt = f->width_px * k, hpt = f->height_px * k;
    cairo_surface_t *s;
    svg_buf svg = {0};
    if (kind == VEC_SVG) {
        s = cairo_svg_surface_create_for_stream(svg_append, &svg, wpt, hpt);
        cairo_svg_surface_set_document_unit(s, CAIRO_SVG_UNIT_PT);
    } else {
        s = cairo_pdf_surface_create(tmp, wpt, hpt);
        char *title = gdr_plot_plain_text(f->title);
        char kw[512];
        snprintf(kw, sizeof kw, "case=%s; input-hash=%s; geardyn=%s",
                 f->case_id ? f->case_id : "", f->input_hash ? f->input_hash : "",
                 GD_VERSION);
        if (title && title[0])
            cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, title);
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "geardyn " GD_VERSION);
        /* cairo 1.16 stamps the wall clock into every PDF; a fixed date keeps
         * a figure's PDF byte-identical across runs (as reproducible builds
         * do with SOURCE_DATE_EPOCH). The report's provenance has the date. */
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, "1970-01-01T00:00:00Z");
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_MOD_DATE, "1970-01-01T00:00:00Z");
        cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_KEYWORDS, kw);
        free(title);
    }
    gd_status st = GD_OK;
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
        st = gd_error_set(err, GD_ERR_IO, "%s: cairo: %s", tmp,
                          cairo_status_to_string(cairo_surface_status(s)));
        cairo_surface_destroy(s);
        remove(tmp);
        free(tmp);
        free(svg.data);
        return st;
    }
    cairo_t *cr = cairo_create(s);
    cairo_scale(cr, k, k);
    gdr_plot_draw(f, cr);
    cairo_status_t cs = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    if (cs == CAIRO_STATUS_SUCCESS)
        cs = cairo_surface_status(s);
    cairo_surface_destroy(s);
    if (cs == CAIRO_STATUS_SUCCESS && kind == VEC_SVG) {
        svg_fix_root_id(&svg);
        st = gd_atomic_file_write_all(path, svg.data, svg.len, err);
    } else if (cs != CAIRO_STATUS_SUCCESS) {
        st = gd_error_set(err, GD_ERR_IO, "%s: cairo: %s", kind == VEC_SVG ? path : tmp,
                          cairo_status_to_string(cs));
        if (kind == VEC_PDF)
            remove(tmp);
    } else {
        st = finish_rename(tmp, path, err);
    }
    free(svg.data);
    free(tmp);
    return st;
}

gd_status gdr_figure_write_svg(gdr_figure *f, const char *path, gd_error *err)
{
    return write_vector(f, path, VEC_SVG, err);
}

gd_status gdr_figure_write_pdf(gdr_figure *f, const char *path, gd_error *err)
{
    return write_vector(f, path, VEC_PDF, err);
}

/* CSV field: quoted, with quotes doubled (RFC 4180). */
static void put_field(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; ++s) {
        if (*s == '"')
            fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

/* "quantity / unit" as plain text, with the data's own (unscaled) unit. */
static char *axis_plain(const gdr_axis_ *ax)
{
    char *q = gdr_plot_plain_text(ax->quantity);
    char *u = gdr_plot_plain_text(ax->unit);
    char *out = NULL;
    if (q && u) {
        size_t n = strlen(q) + strlen(u) + 8;
        out = malloc(n);
        if (out) {
            if (u[0])
                snprintf(out, n, "%s / %s", q, u);
            else
                snprintf(out, n, "%s", q);
        }
    }
    free(q);
    free(u);
    return out;
}

/* ",<value>" with %.17g (gd_format_double17: the same text as printf,
 * several times faster; the figures' CSVs hold some 10^5 numbers), or ","
 * alone for a value that is not finite. */
static void put_number(FILE *fp, double v)
{
    char buf[GD_FORMAT_DOUBLE17_MAX + 2];
    buf[0] = ',';
    size_t n = 1;
    if (isfinite(v))
        n += gd_format_double17(v, buf + 1);
    fwrite(buf, 1, n, fp);
}

gd_status gdr_figure_write_csv(const gdr_figure *f, const char *path, gd_error *err)
{
    assert(f != NULL && path != NULL);
    char *tmp = temp_name(path);
    if (tmp == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
    FILE *fp = fopen(tmp, "w");
    if (fp == NULL) {
        gd_status st =
            gd_error_set(err, GD_ERR_IO, "%s: cannot create: %s", tmp, strerror(errno));
        free(tmp);
        return st;
    }
    gd_status st = GD_OK;
    bool has_map = false; /* a colour map adds the column z */
    for (int p = 0; p < f->rows * f->cols; ++p)
        has_map |= f->axes[p].map != NULL;
    fputs(has_map ? "panel,series,x_label,y_label,x,y,z\n" : "panel,series,x_label,y_label,x,y\n",
          fp);
    for (int p = 0; p < f->rows * f->cols && st == GD_OK; ++p) {
        const gdr_axes *a = &f->axes[p];
        char *xl = axis_plain(&a->ax[GDR_AXIS_X]);
        char *yl = axis_plain(&a->ax[GDR_AXIS_Y]);
        if (xl == NULL || yl == NULL)
            st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
        for (size_t i = 0; i < a->n_series && st == GD_OK; ++i) {
            const gdr_series_ *s = &a->series[i];
            char *label = gdr_plot_plain_text(s->label);
            if (label == NULL) {
                st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            for (size_t j = 0; j < s->n; ++j) {
                fprintf(fp, "%d,", p + 1);
                put_field(fp, label);
                fputc(',', fp);
                put_field(fp, xl);
                fputc(',', fp);
                put_field(fp, yl);
                /* A NaN in a series breaks the line (gdr_axes_add_series); in
                 * the CSV it is an empty field, never the text "nan". */
                put_number(fp, s->x[j]);
                put_number(fp, s->y[j]);
                fputs(has_map ? ",\n" : "\n", fp);
            }
            free(label);
        }
        const gdr_map_ *m = a->map;
        if (m != NULL && st == GD_OK) {
            char *ml = axis_plain(&m->cbar);
            if (ml == NULL)
                st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
            for (size_t j = 0; ml != NULL && j < m->ny; ++j)
                for (size_t i = 0; i < m->nx; ++i) {
                    fprintf(fp, "%d,", p + 1);
                    put_field(fp, ml);
                    fputc(',', fp);
                    put_field(fp, xl ? xl : "");
                    fputc(',', fp);
                    put_field(fp, yl ? yl : "");
                    put_number(fp, m->x[i]);
                    put_number(fp, m->y[j]);
                    put_number(fp, m->z[j * m->nx + i]);
                    fputc('\n', fp);
                }
            free(ml);
        }
        free(xl);
        free(yl);
    }
    int bad = fflush(fp) != 0 || ferror(fp);
    bad |= fclose(fp) != 0;
    if (st == GD_OK && bad)
        st = gd_error_set(err, GD_ERR_IO, "%s: write failed: %s", tmp, strerror(errno));
    if (st == GD_OK)
        st = finish_rename(tmp, path, err);
    else
        remove(tmp);
    free(tmp);
    return st;
}
