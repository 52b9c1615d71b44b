/* gdr_plot_draw.c — lays out and draws a figure on a cairo context whose
 * user units are PNG pixels.
 *
 * Layout is measured, not guessed: every tick label, axis label and title
 * is measured with pango before the margins are fixed, the tick count is
 * the largest that leaves a clear gap between neighbouring labels at the
 * axis' pixel length, and panels in one column share their left/right
 * margins (one row its top/bottom) so that the plot areas line up.
 * The legend goes to the inside slot that the fewest data segments cross;
 * when every slot is crossed it goes above the plot area, where it covers
 * nothing.
 *
 * Fonts: DejaVu Sans at f->font_pt (ticks, legend), +1 pt (axis labels,
 * panel titles, bold) and +3 pt (figure title, bold), at the figure's dpi;
 * hinting off so PNG, SVG and PDF measure alike.
 */
#include <assert.h>
#include <math.h>
#include <pango/pangocairo.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "gdr_plot_impl.h"

/* M_PI is POSIX, not C17. */
static const double k_pi = 3.14159265358979323846;

enum { F_TICK = 0, F_LABEL, F_TITLE, F_FIG_TITLE, F_NOTE, F_COUNT };

/* Text extents measured so far, by font and markup: the layout pass
 * measures the same tick labels many times over (every candidate tick
 * count of every axis, then the margins), and a pango layout of a label
 * costs far more than a lookup. An entry is valid while the layout's
 * context is unchanged (pango_context_get_serial: drawing rotated text
 * changes its matrix), so a hit gives the very numbers pango would. */
#define MEASURE_SLOTS 512 /* a power of two */
#define MEASURE_KEY_MAX 96
typedef struct {
    bool used;
    int font;
    double w, h;
    char markup[MEASURE_KEY_MAX];
} measure_slot;

typedef struct {
    cairo_t *cr;
    PangoLayout *lay;
    measure_slot *cache; /* MEASURE_SLOTS, or NULL: no cache */
    guint cache_serial;  /* the context's serial the entries belong to */
    PangoFontDescription *fd[F_COUNT];
    double k;  /* pixels per point */
    double em; /* pixels of the base font size */
    gdr_figure *f;
} dc;

/* Pixel map of one axes' plot area. */
typedef struct {
    double x0, y0, w, h;
    double lo[2], hi[2];
    bool log[2];
} xform;

static const double text_gray = 0.10;

/* ---- text -------------------------------------------------------------- */

static void set_text(dc *d, int font, const char *markup)
{
    pango_layout_set_font_description(d->lay, d->fd[font]);
    pango_layout_set_markup(d->lay, markup, -1);
}

/* The cache slot of (font, markup): its entry, or where to put it; NULL
 * when the markup is too long to keep. Clears the cache when the
 * context changed since the entries were measured. */
static measure_slot *measure_slot_of(dc *d, int font, const char *markup, size_t len)
{
    if (d->cache == NULL || len >= MEASURE_KEY_MAX)
        return NULL;
    guint serial = pango_context_get_serial(pango_layout_get_context(d->lay));
    if (serial != d->cache_serial) {
        memset(d->cache, 0, MEASURE_SLOTS * sizeof *d->cache);
        d->cache_serial = serial;
    }
    uint32_t hash = 2166136261u ^ (uint32_t)font; /* FNV-1a */
    for (size_t i = 0; i < len; ++i)
        hash = (hash ^ (unsigned char)markup[i]) * 16777619u;
    measure_slot *home = &d->cache[hash & (MEASURE_SLOTS - 1)];
    for (uint32_t probe = 0; probe < 8; ++probe) {
        measure_slot *s = &d->cache[(hash + probe) & (MEASURE_SLOTS - 1)];
        if (!s->used || (s->font == font && strcmp(s->markup, markup) == 0))
            return s;
    }
    home->used = false; /* full around here: reuse the home slot */
    return home;
}

static void measure(dc *d, int font, const char *markup, double *w, double *h)
{
    measure_slot *s = measure_slot_of(d, font, markup, strlen(markup));
    if (s != NULL && s->used) {
        *w = s->w;
        *h = s->h;
        return;
    }
    set_text(d, font, markup);
    PangoRectangle ink, log;
    pango_layout_get_extents(d->lay, &ink, &log);
    *w = (double)log.width / PANGO_SCALE;
    *h = (double)log.height / PANGO_SCALE;
    if (s != NULL) {
        s->used = true;
        s->font = font;
        s->w = *w;
        s->h = *h;
        memcpy(s->markup, markup, strlen(markup) + 1);
    }
}

/* Draws markup with its logical box's point (ax, ay) (fractions: 0 left /
 * top, 1 right / bottom) at (x, y). */
static void draw_text(dc *d, int font, const char *markup, double x, double y, double ax,
                      double ay)
{
    set_text(d, font, markup);
    PangoRectangle ink, log;
    pango_layout_get_extents(d->lay, &ink, &log);
    double w = (double)log.width / PANGO_SCALE, h = (double)log.height / PANGO_SCALE;
    cairo_move_to(d->cr, x - ax * w - (double)log.x / PANGO_SCALE,
                  y - ay * h - (double)log.y / PANGO_SCALE);
    pango_cairo_update_layout(d->cr, d->lay);
    pango_cairo_show_layout(d->cr, d->lay);
}

/* ---- mapping ------------------------------------------------------------ */

static double clampc(double v)
{
    /* cairo's 24.8 fixed point: keep far-off points finite and in range */
    return v < -1e6 ? -1e6 : (v > 1e6 ? 1e6 : v);
}

static double map1(const xform *t, int axis, double v)
{
    double lo = t->lo[axis], hi = t->hi[axis], u;
    if (t->log[axis])
        u = (log10(v) - log10(lo)) / (log10(hi) - log10(lo));
    else
        u = (v - lo) / (hi - lo);
    return axis == GDR_AXIS_X ? clampc(t->x0 + u * t->w) : clampc(t->y0 + (1.0 - u) * t->h);
}

static bool usable(const xform *t, int axis, double v)
{
    return isfinite(v) && (!t->log[axis] || v > 0.0);
}

/* ---- ranges ------------------------------------------------------------- */

static void widen(double v, bool log, double *lo, double *hi)
{
    if (!isfinite(v) || (log && v <= 0.0))
        return;
    if (v < *lo)
        *lo = v;
    if (v > *hi)
        *hi = v;
}

static void axis_range(gdr_axes *a, int which)
{
    gdr_axis_ *ax = &a->ax[which];
    if (ax->fixed)
        return;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < a->n_series; ++i) {
        const double *v = which == GDR_AXIS_X ? a->series[i].x : a->series[i].y;
        for (size_t j = 0; j < a->series[i].n; ++j)
            widen(v[j], ax->log, &lo, &hi);
    }
    for (size_t i = 0; i < a->n_bands; ++i)
        if ((int)a->bands[i].axis == which) {
            widen(a->bands[i].lo, ax->log, &lo, &hi);
            widen(a->bands[i].hi, ax->log, &lo, &hi);
        }
    for (size_t i = 0; i < a->n_notes; ++i)
        widen(which == GDR_AXIS_X ? a->notes[i].x : a->notes[i].y, ax->log, &lo, &hi);
    if (a->map != NULL) {
        const gdr_map_ *mp = a->map;
        widen(which == GDR_AXIS_X ? mp->xe[0] : mp->ye[0], ax->log, &lo, &hi);
        widen(which == GDR_AXIS_X ? mp->xe[mp->nx] : mp->ye[mp->ny], ax->log, &lo, &hi);
    }
    /* a log axis shows at most 8 decades (or its own cap) below the peak */
    double decades = ax->max_decades > 0.0 ? ax->max_decades : 8.0;
    if (ax->log && isfinite(hi) && lo < hi * pow(10.0, -decades))
        lo = hi * pow(10.0, -decades);
    if (!(lo <= hi)) {
        lo = NAN;
        hi = NAN;
    }
    /* a map fills its panel: no padding around its cells */
    gdr_ticks_range(&lo, &hi, which == GDR_AXIS_Y && a->map == NULL ? 0.04 : 0.0, ax->log);
    ax->lo = lo;
    ax->hi = hi;
}

/* ---- ticks ------------------------------------------------------------- */

static void tick_positions(const gdr_axis_ *ax, int which, double len, double *pos)
{
    xform t = {0, 0, len, len, {0, 0}, {1, 1}, {false, false}};
    t.lo[which] = ax->lo;
    t.hi[which] = ax->hi;
    t.log[which] = ax->log;
    for (int i = 0; i < ax->ticks.n; ++i)
        pos[i] = map1(&t, which, ax->ticks.value[i]);
}

/* The densest round ticks whose labels keep a clear gap at length len. */
static void choose_ticks(dc *d, gdr_axis_ *ax, int which, double len)
{
    if (ax->custom.n > 0) { /* categories: every label, as given */
        ax->ticks = ax->custom;
        (void)d;
        (void)len;
        return;
    }
    int cap = which == GDR_AXIS_X ? 11 : 9;
    for (int maxn = cap; maxn >= 2; --maxn) {
        if (ax->log)
            gdr_ticks_log_unit(ax->lo, ax->hi, maxn, ax->unit, ax->mode, &ax->ticks);
        else
            gdr_ticks_linear(ax->lo, ax->hi, maxn, ax->unit, ax->mode, &ax->ticks);
        double pos[GDR_TICKS_MAX], w[GDR_TICKS_MAX], h[GDR_TICKS_MAX];
        tick_positions(ax, which, len, pos);
        for (int i = 0; i < ax->ticks.n; ++i)
            measure(d, F_TICK, ax->ticks.label[i], &w[i], &h[i]);
        bool fits = true;
        for (int i = 0; i + 1 < ax->ticks.n && fits; ++i) {
            double dist = fabs(pos[i + 1] - pos[i]);
            if (which == GDR_AXIS_X)
                fits = dist >= 0.5 * (w[i] + w[i + 1]) + 1.5 * d->em && dist >= 4.0 * d->em;
            else
                fits = dist >= 0.5 * (h[i] + h[i + 1]) + 1.2 * d->em && dist >= 3.0 * d->em;
        }
        if (fits)
            return;
    }
    /* Even two ticks do not fit: keep the last (fewest) ones. */
}

static double max_tick_w(dc *d, const gdr_ticks *t, double *hmax)
{
    double wm = 0.0, hm = 0.0, w, h;
    for (int i = 0; i < t->n; ++i) {
        measure(d, F_TICK, t->label[i], &w, &h);
        wm = fmax(wm, w);
        hm = fmax(hm, h);
    }
    if (hmax)
        *hmax = hm;
    return wm;
}

/* "quantity / unit" with the ticks' scale in the unit; without a quantity
 * just the unit or scale ("nm", "×10<sup>−5</sup>"), possibly "". */
static void axis_label(const gdr_axis_ *ax, char *out, size_t size)
{
    char unit[GDR_UNIT_LABEL_MAX];
    gdr_ticks_unit_label(&ax->ticks, ax->unit, unit, sizeof unit);
    if (ax->quantity == NULL || ax->quantity[0] == '\0') {
        /* no quantity: the scale must still be read somewhere */
        bool power = ax->ticks.scale_exp != 0 && !ax->ticks.use_prefix;
        snprintf(out, size, "%s%s", power ? "×" : "", unit);
        return;
    }
    if (unit[0] == '\0')
        snprintf(out, size, "%s", ax->quantity);
    else if (strchr(unit, ' ') || strchr(unit, '/'))
        snprintf(out, size, "%s / (%s)", ax->quantity, unit); /* ISO 80000-1 */
    else
        snprintf(out, size, "%s / %s", ax->quantity, unit);
}

/* Whether the axis may carry a label line: a quantity, a unit, or (linear
 * axes) a power-of-ten scale that the ticks may choose. */
static bool axis_has_label(const gdr_axis_ *ax)
{
    return ax->quantity != NULL || (ax->unit != NULL && ax->unit[0]) || !ax->log;
}

/* ---- legend ------------------------------------------------------------ */

typedef struct {
    const char *label;
    const gdr_series_ *s; /* or */
    const gdr_band_ *b;   /* or */
    const gdr_refline_ *l;
    double w, h;
} entry;

#define MAX_ENTRIES 64

static int legend_entries(dc *d, const gdr_axes *a, entry *e)
{
    int n = 0;
    for (size_t i = 0; i < a->n_series && n < MAX_ENTRIES; ++i)
        if (a->series[i].label) {
            e[n] = (entry){a->series[i].label, &a->series[i], NULL, NULL, 0, 0};
            measure(d, F_TICK, e[n].label, &e[n].w, &e[n].h);
            ++n;
        }
    for (size_t i = 0; i < a->n_bands && n < MAX_ENTRIES; ++i)
        if (a->bands[i].label) {
            e[n] = (entry){a->bands[i].label, NULL, &a->bands[i], NULL, 0, 0};
            measure(d, F_TICK, e[n].label, &e[n].w, &e[n].h);
            ++n;
        }
    for (size_t i = 0; i < a->n_lines && n < MAX_ENTRIES; ++i)
        if (a->lines[i].legend) {
            e[n] = (entry){a->lines[i].legend, NULL, NULL, &a->lines[i], 0, 0};
            measure(d, F_TICK, e[n].label, &e[n].w, &e[n].h);
            ++n;
        }
    return n;
}

static double swatch_w(const dc *d)
{
    return 2.2 * d->em;
}

/* Size of the inside (one column) legend. */
static void legend_box_inside(const dc *d, const entry *e, int n, double *w, double *h)
{
    double pad = 0.5 * d->em, wm = 0.0, hs = 0.0;
    for (int i = 0; i < n; ++i) {
        wm = fmax(wm, e[i].w);
        hs += e[i].h;
    }
    *w = 2 * pad + swatch_w(d) + 0.5 * d->em + wm;
    *h = 2 * pad + hs + (n - 1) * 0.15 * d->em;
}

/* Height of the outside legend: entries flow left to right, wrapping at
 * width. */
static double legend_outside_h(const dc *d, const entry *e, int n, double width)
{
    double x = 0.0, rows = 1.0, hmax = 0.0;
    for (int i = 0; i < n; ++i) {
        double ew = swatch_w(d) + 0.5 * d->em + e[i].w + 1.5 * d->em;
        if (x > 0.0 && x + ew > width) {
            rows += 1.0;
            x = 0.0;
        }
        x += ew;
        hmax = fmax(hmax, e[i].h);
    }
    return rows * (hmax + 0.2 * d->em);
}

/* Does the segment p-q touch the rectangle r (x, y, w, h)? Liang–Barsky. */
static bool seg_hits(double px, double py, double qx, double qy, const double r[4])
{
    double t0 = 0.0, t1 = 1.0, dx = qx - px, dy = qy - py;
    double p[4] = {-dx, dx, -dy, dy};
    double q[4] = {px - r[0], r[0] + r[2] - px, py - r[1], r[1] + r[3] - py};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0)
                return false;
        } else {
            double u = q[i] / p[i];
            if (p[i] < 0.0) {
                if (u > t1)
                    return false;
                if (u > t0)
                    t0 = u;
            } else {
                if (u < t0)
                    return false;
                if (u < t1)
                    t1 = u;
            }
        }
    }
    return true;
}

/* How much data the rectangle r hides: segments and markers crossing it,
 * annotations and labelled reference lines inside it. */
static long coverage(const gdr_axes *a, const xform *t, const double r[4])
{
    long hits = 0;
    for (size_t i = 0; i < a->n_series; ++i) {
        const gdr_series_ *s = &a->series[i];
        bool have = false;
        double px = 0.0, py = 0.0;
        for (size_t j = 0; j < s->n; ++j) {
            if (!usable(t, 0, s->x[j]) || !usable(t, 1, s->y[j])) {
                have = false;
                continue;
            }
            double qx = map1(t, 0, s->x[j]), qy = map1(t, 1, s->y[j]);
            bool lines = s->st.style != GDR_STYLE_MARKERS;
            if (have && lines)
                hits += seg_hits(px, py, qx, qy, r);
            else
                hits += seg_hits(qx, qy, qx, qy, r);
            px = qx;
            py = qy;
            have = true;
        }
    }
    for (size_t i = 0; i < a->n_notes; ++i) {
        double x = map1(t, 0, a->notes[i].x), y = map1(t, 1, a->notes[i].y);
        hits += 10 * seg_hits(x, y - 1.5 * r[3] / 4, x, y, r);
    }
    for (size_t i = 0; i < a->n_lines; ++i) {
        const gdr_refline_ *l = &a->lines[i];
        if (l->axis == GDR_AXIS_X) {
            double x = map1(t, 0, l->value);
            hits += seg_hits(x, t->y0, x, t->y0 + t->h, r);
        } else {
            double y = map1(t, 1, l->value);
            hits += seg_hits(t->x0, y, t->x0 + t->w, y, r);
        }
    }
    return hits;
}

#define N_SLOTS 8

static void slot_rect(const dc *d, const xform *t, int slot, double w, double h, double r[4])
{
    double m = 0.6 * d->em;
    double xl = t->x0 + m, xr = t->x0 + t->w - m - w, xc = t->x0 + 0.5 * (t->w - w);
    double yt = t->y0 + m, yb = t->y0 + t->h - m - h, yc = t->y0 + 0.5 * (t->h - h);
    static const int sx[N_SLOTS] = {2, 0, 2, 0, 1, 1, 2, 0}; /* 0 left 1 centre 2 right */
    static const int sy[N_SLOTS] = {0, 0, 2, 2, 0, 2, 1, 1};
    r[0] = sx[slot] == 0 ? xl : (sx[slot] == 1 ? xc : xr);
    r[1] = sy[slot] == 0 ? yt : (sy[slot] == 1 ? yc : yb);
    r[2] = w;
    r[3] = h;
}

/* The best inside slot and its coverage; -1 when the box does not fit. */
static int best_slot(const dc *d, const gdr_axes *a, const xform *t, double w, double h,
                     long *cov)
{
    if (w > 0.8 * t->w || h > 0.8 * t->h) {
        *cov = -1;
        return -1;
    }
    int best = -1;
    long bc = 0;
    for (int s = 0; s < N_SLOTS; ++s) {
        double r[4];
        slot_rect(d, t, s, w, h, r);
        long c = coverage(a, t, r);
        if (best < 0 || c < bc) {
            best = s;
            bc = c;
        }
    }
    *cov = bc;
    return best;
}

/* ---- colour bar ---------------------------------------------------------- */

/* The colour bar right of a map's plot area: a gap, the bar, its ticks
 * and labels, and its rotated label, in ems of the base font. */
#define CB_GAP_EM 1.2
#define CB_W_EM 1.1

/* The bar's ticks for a bar of length len. A log bar of a unit that takes
 * an SI prefix prints plain numbers in the prefixed unit of its top value
 * ("0.1", "1", "10" µm) instead of powers of ten of the SI unit. */
static void colorbar_ticks(dc *d, gdr_map_ *m, double len)
{
    gdr_axis_ *ax = &m->cbar;
    choose_ticks(d, ax, GDR_AXIS_Y, len);
    if (!ax->log || ax->ticks.n == 0 || !gdr_ticks_unit_takes_prefix(ax->unit, GDR_UNIT_AUTO))
        return;
    int e3 = 3 * (int)floor(log10(ax->hi) / 3.0 + 1e-9);
    e3 = e3 < -12 ? -12 : (e3 > 12 ? 12 : e3);
    ax->ticks.scale_exp = e3;
    ax->ticks.use_prefix = e3 != 0;
    for (int i = 0; i < ax->ticks.n; ++i)
        snprintf(ax->ticks.label[i], sizeof ax->ticks.label[i], "%g",
                 ax->ticks.value[i] / pow(10.0, e3));
}

static double colorbar_width(dc *d, gdr_map_ *m, double len)
{
    double gap = 3.0 * d->k, tick = 3.5 * d->k, w, h;
    colorbar_ticks(d, m, len);
    double tw = max_tick_w(d, &m->cbar.ticks, NULL);
    measure(d, F_LABEL, "Ag / (10<sup>8</sup> N/m)", &w, &h);
    return (CB_GAP_EM + CB_W_EM) * d->em + tick + gap + tw + gap + h;
}

/* ---- layout ------------------------------------------------------------ */

typedef struct {
    double title_h, xtick_h, xlabel_h, ylabel_h, strip_h, legend_h;
    entry e[MAX_ENTRIES];
    int n_entries;
    double lw, lh; /* inside legend box */
} axes_meas;

static bool has_x_labels(const gdr_axes *a)
{
    for (size_t i = 0; i < a->n_lines; ++i)
        if (a->lines[i].axis == GDR_AXIS_X && a->lines[i].label)
            return true;
    return false;
}

static void make_xform(const gdr_axes *a, xform *t)
{
    t->x0 = a->plot[0];
    t->y0 = a->plot[1];
    t->w = a->plot[2];
    t->h = a->plot[3];
    for (int i = 0; i < 2; ++i) {
        t->lo[i] = a->ax[i].lo;
        t->hi[i] = a->ax[i].hi;
        t->log[i] = a->ax[i].log;
    }
}

/* Margins of one axes in its cell, and its ticks for those margins. */
static void layout_margins(dc *d, gdr_axes *a, const axes_meas *m, bool legend_out)
{
    double pad = 6.0 * d->k, gap = 3.0 * d->k, tick = 3.5 * d->k;
    double top = pad;
    if (a->title)
        top += m->title_h + gap;
    if (legend_out)
        top += m->legend_h + gap;
    if (m->strip_h > 0.0)
        top += m->strip_h + gap;
    double bottom = tick + gap + m->xtick_h + pad;
    if (axis_has_label(&a->ax[GDR_AXIS_X]))
        bottom += m->xlabel_h + gap;
    top = fmax(top, pad + 0.6 * m->xtick_h); /* room for the top y label */

    double ph = fmax(a->cell[3] - top - bottom, 10.0);
    choose_ticks(d, &a->ax[GDR_AXIS_Y], GDR_AXIS_Y, ph);
    double left = pad + max_tick_w(d, &a->ax[GDR_AXIS_Y].ticks, NULL) + gap + tick;
    if (axis_has_label(&a->ax[GDR_AXIS_Y]))
        left += m->ylabel_h + gap;
    double right = 2.0 * pad;
    if (a->map != NULL)
        right = fmax(right, colorbar_width(d, a->map, ph) + pad);
    for (int iter = 0; iter < 2; ++iter) {
        double pw = fmax(a->cell[2] - left - right, 10.0);
        gdr_axis_ *ax = &a->ax[GDR_AXIS_X];
        choose_ticks(d, ax, GDR_AXIS_X, pw);
        if (ax->ticks.n == 0)
            break;
        double pos[GDR_TICKS_MAX], w, h;
        tick_positions(ax, GDR_AXIS_X, pw, pos);
        measure(d, F_TICK, ax->ticks.label[ax->ticks.n - 1], &w, &h);
        double over = pos[ax->ticks.n - 1] + 0.5 * w - pw; /* past the frame */
        double need = fmax(right, pad + fmax(over, 0.0));
        if (need <= right)
            break;
        right = need;
    }
    a->margin[0] = left;
    a->margin[1] = right;
    a->margin[2] = top;
    a->margin[3] = bottom;
}

static void place_plot(gdr_axes *a)
{
    a->plot[0] = a->cell[0] + a->margin[0];
    a->plot[1] = a->cell[1] + a->margin[2];
    a->plot[2] = fmax(a->cell[2] - a->margin[0] - a->margin[1], 10.0);
    a->plot[3] = fmax(a->cell[3] - a->margin[2] - a->margin[3], 10.0);
}

static void measure_axes(dc *d, gdr_axes *a, axes_meas *m)
{
    double w;
    memset(m, 0, sizeof *m);
    if (a->title)
        measure(d, F_TITLE, a->title, &w, &m->title_h);
    measure(d, F_TICK, a->ax[GDR_AXIS_X].log ? "10<sup>8</sup>" : "0123456789", &w,
            &m->xtick_h);
    if (a->ax[GDR_AXIS_X].quantity)
        measure(d, F_LABEL, a->ax[GDR_AXIS_X].quantity, &w, &m->xlabel_h);
    if (a->ax[GDR_AXIS_Y].quantity)
        measure(d, F_LABEL, a->ax[GDR_AXIS_Y].quantity, &w, &m->ylabel_h);
    /* unit parts may be taller (superscripts): measure a typical one */
    double uh;
    measure(d, F_LABEL, "Ag / (10<sup>8</sup> N/m)", &w, &uh);
    m->xlabel_h = axis_has_label(&a->ax[GDR_AXIS_X]) ? fmax(m->xlabel_h, uh) : 0.0;
    m->ylabel_h = axis_has_label(&a->ax[GDR_AXIS_Y]) ? fmax(m->ylabel_h, uh) : 0.0;
    if (has_x_labels(a)) {
        measure(d, F_NOTE, "1×", &w, &m->strip_h);
        int rows = a->refline_rows > 1 ? a->refline_rows : 1;
        m->strip_h = rows * m->strip_h + (rows - 1) * 1.0 * d->k;
    }
    m->n_entries = a->legend_mode == GDR_LEGEND_NONE ? 0 : legend_entries(d, a, m->e);
    if (m->n_entries > 0)
        legend_box_inside(d, m->e, m->n_entries, &m->lw, &m->lh);
}

static void layout_axes(dc *d, gdr_axes *a, axes_meas *m)
{
    axis_range(a, GDR_AXIS_X);
    axis_range(a, GDR_AXIS_Y);
    measure_axes(d, a, m);
    a->has_legend = m->n_entries > 0;
    a->legend_inside = false;
    layout_margins(d, a, m, false);
    place_plot(a);
    if (!a->has_legend)
        return;
    if (a->legend_mode == GDR_LEGEND_AUTO) {
        xform t;
        make_xform(a, &t);
        long cov;
        int slot = best_slot(d, a, &t, m->lw, m->lh, &cov);
        if (slot >= 0 && cov == 0) {
            a->legend_inside = true;
            a->legend_slot = slot;
            return;
        }
    }
    m->legend_h = legend_outside_h(d, m->e, m->n_entries, a->plot[2]);
    layout_margins(d, a, m, true);
    place_plot(a);
}

static void layout_figure(dc *d, axes_meas *meas)
{
    gdr_figure *f = d->f;
    double pad = 6.0 * d->k, top = 0.0, w, h;
    if (f->title) {
        measure(d, F_FIG_TITLE, f->title, &w, &h);
        top = pad + h;
    }
    double cw = (double)f->width_px / f->cols;
    double ch = ((double)f->height_px - top) / f->rows;
    for (int r = 0; r < f->rows; ++r)
        for (int c = 0; c < f->cols; ++c) {
            gdr_axes *a = &f->axes[r * f->cols + c];
            a->cell[0] = c * cw;
            a->cell[1] = top + r * ch;
            a->cell[2] = cw;
            a->cell[3] = ch;
            layout_axes(d, a, &meas[r * f->cols + c]);
        }
    /* Line the panels up: a column shares left and right margins, a row
     * its top and bottom ones. */
    for (int c = 0; c < f->cols; ++c) {
        double l = 0.0, rt = 0.0;
        for (int r = 0; r < f->rows; ++r) {
            l = fmax(l, f->axes[r * f->cols + c].margin[0]);
            rt = fmax(rt, f->axes[r * f->cols + c].margin[1]);
        }
        for (int r = 0; r < f->rows; ++r) {
            f->axes[r * f->cols + c].margin[0] = l;
            f->axes[r * f->cols + c].margin[1] = rt;
        }
    }
    for (int r = 0; r < f->rows; ++r) {
        double t = 0.0, b = 0.0;
        for (int c = 0; c < f->cols; ++c) {
            t = fmax(t, f->axes[r * f->cols + c].margin[2]);
            b = fmax(b, f->axes[r * f->cols + c].margin[3]);
        }
        for (int c = 0; c < f->cols; ++c) {
            gdr_axes *a = &f->axes[r * f->cols + c];
            a->margin[2] = t;
            a->margin[3] = b;
            place_plot(a);
            choose_ticks(d, &a->ax[GDR_AXIS_Y], GDR_AXIS_Y, a->plot[3]);
            choose_ticks(d, &a->ax[GDR_AXIS_X], GDR_AXIS_X, a->plot[2]);
            axes_meas *m = &meas[r * f->cols + c];
            if (a->legend_inside) {
                xform tf;
                make_xform(a, &tf);
                long cov;
                int slot = best_slot(d, a, &tf, m->lw, m->lh, &cov);
                a->legend_slot = slot >= 0 ? slot : a->legend_slot;
                slot_rect(d, &tf, a->legend_slot, m->lw, m->lh, a->legend);
            } else if (a->has_legend) {
                a->legend[0] = a->plot[0];
                a->legend[2] = a->plot[2];
                a->legend[3] = m->legend_h;
                a->legend[1] = a->plot[1] - 3.0 * d->k - m->legend_h -
                               (m->strip_h > 0.0 ? m->strip_h + 3.0 * d->k : 0.0);
            }
        }
    }
}

/* ---- drawing ------------------------------------------------------------ */

static void set_rgb(cairo_t *cr, gdr_rgb c, double alpha)
{
    cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

static void set_dash(dc *d, gdr_dash dash, double lw)
{
    double on_off[2];
    switch (dash) {
    case GDR_DASH_DASHED:
        on_off[0] = 4.0 * d->k;
        on_off[1] = 2.5 * d->k;
        cairo_set_dash(d->cr, on_off, 2, 0.0);
        cairo_set_line_cap(d->cr, CAIRO_LINE_CAP_BUTT);
        break;
    case GDR_DASH_DOTTED:
        on_off[0] = 0.0;
        on_off[1] = 2.0 * lw;
        cairo_set_dash(d->cr, on_off, 2, 0.0);
        cairo_set_line_cap(d->cr, CAIRO_LINE_CAP_ROUND);
        break;
    case GDR_DASH_SOLID:
        cairo_set_dash(d->cr, NULL, 0, 0.0);
        cairo_set_line_cap(d->cr, CAIRO_LINE_CAP_BUTT);
        break;
    }
}

static double series_lw(const dc *d, const gdr_series_ *s)
{
    return (s->st.line_width_pt > 0.0 ? s->st.line_width_pt : 1.5) * d->k;
}

static void marker_path(dc *d, const gdr_series_ *s, double x, double y)
{
    double r = 0.5 * (s->st.marker_size_pt > 0.0 ? s->st.marker_size_pt : 5.0) * d->k;
    cairo_new_sub_path(d->cr);
    switch (s->st.marker) {
    case GDR_MARKER_SQUARE:
        cairo_rectangle(d->cr, x - r, y - r, 2 * r, 2 * r);
        break;
    case GDR_MARKER_TRIANGLE:
        cairo_move_to(d->cr, x, y - 1.15 * r);
        cairo_line_to(d->cr, x + r, y + 0.6 * r);
        cairo_line_to(d->cr, x - r, y + 0.6 * r);
        cairo_close_path(d->cr);
        break;
    case GDR_MARKER_CIRCLE:
        cairo_arc(d->cr, x, y, r, 0.0, 2.0 * k_pi);
        break;
    }
}

/* Polyline through a series, thinned where many points fall into one
 * column of a quarter pixel: each such run becomes its first, lowest,
 * highest and last point (in their order), which draws the same envelope
 * to within the column width; a million-point response then costs as much
 * as a few thousand. Works on any x order (runs are just shorter). */
typedef struct {
    cairo_t *cr;
    bool open;      /* a run is pending */
    double col;     /* its column */
    double fx, fy, lx, ly, mnx, mny, mxx, mxy;
    size_t imn, imx;
    bool have_path; /* the polyline has a current point */
} thinner;

static void thin_emit(thinner *th, double x, double y)
{
    if (th->have_path)
        cairo_line_to(th->cr, x, y);
    else
        cairo_move_to(th->cr, x, y);
    th->have_path = true;
}

static void thin_flush(thinner *th)
{
    if (!th->open)
        return;
    thin_emit(th, th->fx, th->fy);
    bool mn_first = th->imn <= th->imx;
    double ax = mn_first ? th->mnx : th->mxx, ay = mn_first ? th->mny : th->mxy;
    double bx = mn_first ? th->mxx : th->mnx, by = mn_first ? th->mxy : th->mny;
    thin_emit(th, ax, ay);
    thin_emit(th, bx, by);
    thin_emit(th, th->lx, th->ly);
    th->open = false;
}

static void thin_point(thinner *th, double x, double y, size_t i)
{
    double col = floor(4.0 * x);
    if (th->open && col != th->col)
        thin_flush(th);
    if (!th->open) {
        th->open = true;
        th->col = col;
        th->fx = th->lx = th->mnx = th->mxx = x;
        th->fy = th->ly = th->mny = th->mxy = y;
        th->imn = th->imx = i;
        return;
    }
    th->lx = x;
    th->ly = y;
    if (y < th->mny) {
        th->mnx = x;
        th->mny = y;
        th->imn = i;
    }
    if (y > th->mxy) {
        th->mxx = x;
        th->mxy = y;
        th->imx = i;
    }
}

static void thin_break(thinner *th)
{
    thin_flush(th);
    th->have_path = false;
}

static void draw_series(dc *d, const xform *t, const gdr_series_ *s)
{
    cairo_t *cr = d->cr;
    set_rgb(cr, gdr_palette_color(s->color), 1.0);
    double lw = series_lw(d, s);
    if (s->st.style != GDR_STYLE_MARKERS) {
        cairo_set_line_width(cr, lw);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        set_dash(d, s->st.dash, lw);
        cairo_new_path(cr);
        bool have = false;
        double prev_y = 0.0;
        thinner th = {0};
        th.cr = cr;
        for (size_t j = 0; j < s->n; ++j) {
            if (!usable(t, 0, s->x[j]) || !usable(t, 1, s->y[j])) {
                have = false;
                thin_break(&th);
                continue;
            }
            double x = map1(t, 0, s->x[j]), y = map1(t, 1, s->y[j]);
            if (s->st.style != GDR_STYLE_STEP)
                thin_point(&th, x, y, j);
            else if (!have)
                cairo_move_to(cr, x, y);
            else {
                cairo_line_to(cr, x, prev_y);
                cairo_line_to(cr, x, y);
            }
            prev_y = y;
            have = true;
        }
        thin_flush(&th);
        cairo_stroke(cr);
    }
    if (s->st.style == GDR_STYLE_MARKERS || s->st.style == GDR_STYLE_LINE_MARKERS) {
        cairo_new_path(cr);
        for (size_t j = 0; j < s->n; ++j)
            if (usable(t, 0, s->x[j]) && usable(t, 1, s->y[j]))
                marker_path(d, s, map1(t, 0, s->x[j]), map1(t, 1, s->y[j]));
        cairo_fill(cr);
    }
    set_dash(d, GDR_DASH_SOLID, lw);
}

static void band_color(cairo_t *cr, const gdr_band_ *b)
{
    if (b->color >= 0)
        set_rgb(cr, gdr_palette_color(b->color), 0.20);
    else
        cairo_set_source_rgba(cr, 0.45, 0.45, 0.45, 0.20);
}

static void draw_bands(dc *d, const xform *t, const gdr_axes *a)
{
    for (size_t i = 0; i < a->n_bands; ++i) {
        const gdr_band_ *b = &a->bands[i];
        int ax = (int)b->axis;
        double lo = b->lo, hi = b->hi;
        if (t->log[ax]) {
            if (hi <= 0.0)
                continue;
            lo = fmax(lo, t->lo[ax] * 1e-3);
        }
        double p0 = map1(t, ax, lo), p1 = map1(t, ax, hi);
        band_color(d->cr, b);
        if (ax == GDR_AXIS_X)
            cairo_rectangle(d->cr, fmin(p0, p1), t->y0, fabs(p1 - p0), t->h);
        else
            cairo_rectangle(d->cr, t->x0, fmin(p0, p1), t->w, fabs(p1 - p0));
        cairo_fill(d->cr);
    }
}

static bool inside_range(const xform *t, int axis, double v)
{
    double lo = t->lo[axis], hi = t->hi[axis], e = 1e-9 * (hi - lo);
    return usable(t, axis, v) && v >= lo - e && v <= hi + e;
}

static void draw_grid(dc *d, const xform *t, const gdr_axes *a)
{
    cairo_t *cr = d->cr;
    cairo_set_line_width(cr, 0.5 * d->k);
    for (int ax = 0; ax < 2; ++ax) {
        const gdr_ticks *tk = &a->ax[ax].ticks;
        for (int pass = 0; pass < 2; ++pass) {
            int n = pass == 0 ? tk->n_minor : tk->n;
            const double *v = pass == 0 ? tk->minor : tk->value;
            double g = pass == 0 ? 0.94 : 0.86;
            cairo_set_source_rgb(cr, g, g, g);
            for (int i = 0; i < n; ++i) {
                if (!inside_range(t, ax, v[i]))
                    continue;
                double p = map1(t, ax, v[i]);
                if (ax == GDR_AXIS_X) {
                    cairo_move_to(cr, p, t->y0);
                    cairo_line_to(cr, p, t->y0 + t->h);
                } else {
                    cairo_move_to(cr, t->x0, p);
                    cairo_line_to(cr, t->x0 + t->w, p);
                }
            }
            cairo_stroke(cr);
        }
    }
}

static void refline_color(cairo_t *cr, const gdr_refline_ *l, double grey)
{
    if (l->color >= 0)
        set_rgb(cr, gdr_palette_color(l->color), 1.0);
    else
        cairo_set_source_rgb(cr, grey, grey, grey);
}

static double refline_lw(const dc *d, const gdr_refline_ *l)
{
    return (l->color >= 0 ? 1.0 : 0.7) * d->k;
}

static void draw_reflines(dc *d, const xform *t, const gdr_axes *a, double strip_h)
{
    cairo_t *cr = d->cr;
    enum { MAX_SPANS = 64 };
    double span[MAX_SPANS][3]; /* x extents and row of the strip labels drawn so far */
    int n_span = 0;
    const int rows = a->refline_rows > 1 ? a->refline_rows : 1;
    for (size_t i = 0; i < a->n_lines; ++i) {
        const gdr_refline_ *l = &a->lines[i];
        int ax = (int)l->axis;
        if (!inside_range(t, ax, l->value))
            continue;
        double p = map1(t, ax, l->value);
        refline_color(cr, l, 0.35);
        cairo_set_line_width(cr, refline_lw(d, l));
        set_dash(d, l->dash, refline_lw(d, l));
        if (ax == GDR_AXIS_X) {
            cairo_move_to(cr, p, t->y0);
            cairo_line_to(cr, p, t->y0 + t->h);
        } else {
            cairo_move_to(cr, t->x0, p);
            cairo_line_to(cr, t->x0 + t->w, p);
        }
        cairo_stroke(cr);
        set_dash(d, GDR_DASH_SOLID, 0.0);
        if (l->label == NULL)
            continue;
        double w, h;
        measure(d, F_NOTE, l->label, &w, &h);
        refline_color(cr, l, 0.25);
        if (ax == GDR_AXIS_X) {
            /* in the strip above the frame, in the lowest row where it
             * touches no label drawn before; with every row taken it is
             * left out (its line still shows the order) */
            double l0 = p - 0.5 * w - 0.3 * d->em, l1 = p + 0.5 * w + 0.3 * d->em;
            int row = 0;
            for (; row < rows; ++row) {
                bool clash = n_span == MAX_SPANS;
                for (int k = 0; k < n_span && !clash; ++k)
                    clash = (int)span[k][2] == row && l0 < span[k][1] && l1 > span[k][0];
                if (!clash)
                    break;
            }
            if (row == rows)
                continue;
            draw_text(d, F_NOTE, l->label, p, t->y0 - 2.0 * d->k - row * (h + 1.0 * d->k), 0.5,
                      1.0);
            span[n_span][0] = l0;
            span[n_span][1] = l1;
            span[n_span][2] = row;
            ++n_span;
            (void)strip_h;
        } else {
            draw_text(d, F_NOTE, l->label, t->x0 + t->w - 0.4 * d->em, p - 1.0 * d->k, 1.0,
                      1.0);
        }
    }
}

static void draw_notes(dc *d, const xform *t, const gdr_axes *a)
{
    cairo_t *cr = d->cr;
    for (size_t i = 0; i < a->n_notes; ++i) {
        const gdr_note_ *n = &a->notes[i];
        if (!inside_range(t, 0, n->x) || !inside_range(t, 1, n->y))
            continue;
        double x = map1(t, 0, n->x), y = map1(t, 1, n->y), w, h;
        cairo_set_source_rgb(cr, text_gray, text_gray, text_gray);
        if (n->marker) {
            cairo_new_path(cr);
            cairo_arc(cr, x, y, 1.8 * d->k, 0.0, 2.0 * k_pi);
            cairo_fill(cr);
        }
        measure(d, F_NOTE, n->markup, &w, &h);
        double off = 0.35 * d->em;
        gdr_anchor an = n->anchor;
        /* keep the text inside the plot area: flip to the other side */
        if (an == GDR_ANCHOR_BOTTOM && y - off - h < t->y0)
            an = GDR_ANCHOR_TOP;
        else if (an == GDR_ANCHOR_TOP && y + off + h > t->y0 + t->h)
            an = GDR_ANCHOR_BOTTOM;
        else if (an == GDR_ANCHOR_LEFT && x + off + w > t->x0 + t->w)
            an = GDR_ANCHOR_RIGHT;
        else if (an == GDR_ANCHOR_RIGHT && x - off - w < t->x0)
            an = GDR_ANCHOR_LEFT;
        double tx = x, ty = y, axf = 0.5, ayf = 0.5;
        switch (an) {
        case GDR_ANCHOR_BOTTOM: ty = y - off; ayf = 1.0; break;
        case GDR_ANCHOR_TOP: ty = y + off; ayf = 0.0; break;
        case GDR_ANCHOR_LEFT: tx = x + off; axf = 0.0; break;
        case GDR_ANCHOR_RIGHT: tx = x - off; axf = 1.0; break;
        case GDR_ANCHOR_CENTER: break;
        }
        double left = tx - axf * w, top = ty - ayf * h, m = 0.2 * d->em;
        if (left < t->x0 + m)
            tx += t->x0 + m - left;
        else if (left + w > t->x0 + t->w - m)
            tx -= left + w - (t->x0 + t->w - m);
        if (top < t->y0 + m)
            ty += t->y0 + m - top;
        else if (top + h > t->y0 + t->h - m)
            ty -= top + h - (t->y0 + t->h - m);
        draw_text(d, F_NOTE, n->markup, tx, ty, axf, ayf);
    }
}

static void draw_swatch(dc *d, const entry *e, double x, double yc)
{
    cairo_t *cr = d->cr;
    double sw = swatch_w(d);
    if (e->b) {
        band_color(cr, e->b);
        cairo_rectangle(cr, x, yc - 0.35 * d->em, sw, 0.7 * d->em);
        cairo_fill(cr);
        return;
    }
    if (e->l) {
        refline_color(cr, e->l, 0.35);
        cairo_set_line_width(cr, 1.3 * refline_lw(d, e->l));
        set_dash(d, e->l->dash, refline_lw(d, e->l));
        cairo_move_to(cr, x, yc);
        cairo_line_to(cr, x + sw, yc);
        cairo_stroke(cr);
        set_dash(d, GDR_DASH_SOLID, 0.0);
        return;
    }
    const gdr_series_ *s = e->s;
    set_rgb(cr, gdr_palette_color(s->color), 1.0);
    if (s->st.style != GDR_STYLE_MARKERS) {
        double lw = series_lw(d, s);
        cairo_set_line_width(cr, lw);
        set_dash(d, s->st.dash, lw);
        cairo_move_to(cr, x, yc);
        cairo_line_to(cr, x + sw, yc);
        cairo_stroke(cr);
        set_dash(d, GDR_DASH_SOLID, lw);
    }
    if (s->st.style == GDR_STYLE_MARKERS || s->st.style == GDR_STYLE_LINE_MARKERS) {
        cairo_new_path(cr);
        marker_path(d, s, x + 0.5 * sw, yc);
        cairo_fill(cr);
    }
}

static void draw_legend(dc *d, const gdr_axes *a, const axes_meas *m)
{
    if (!a->has_legend)
        return;
    cairo_t *cr = d->cr;
    const double *r = a->legend;
    double pad = 0.5 * d->em, sw = swatch_w(d);
    if (a->legend_inside) {
        cairo_rectangle(cr, r[0], r[1], r[2], r[3]);
        cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.92);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
        cairo_set_line_width(cr, 0.6 * d->k);
        cairo_stroke(cr);
        double y = r[1] + pad;
        for (int i = 0; i < m->n_entries; ++i) {
            const entry *e = &m->e[i];
            draw_swatch(d, e, r[0] + pad, y + 0.5 * e->h);
            cairo_set_source_rgb(cr, text_gray, text_gray, text_gray);
            draw_text(d, F_TICK, e->label, r[0] + pad + sw + 0.5 * d->em, y, 0.0, 0.0);
            y += e->h + 0.15 * d->em;
        }
        return;
    }
    double x = 0.0, y = r[1], hmax = 0.0;
    for (int i = 0; i < m->n_entries; ++i)
        hmax = fmax(hmax, m->e[i].h);
    for (int i = 0; i < m->n_entries; ++i) {
        const entry *e = &m->e[i];
        double ew = sw + 0.5 * d->em + e->w + 1.5 * d->em;
        if (x > 0.0 && x + ew > r[2]) {
            x = 0.0;
            y += hmax + 0.2 * d->em;
        }
        draw_swatch(d, e, r[0] + x, y + 0.5 * hmax);
        cairo_set_source_rgb(cr, text_gray, text_gray, text_gray);
        draw_text(d, F_TICK, e->label, r[0] + x + sw + 0.5 * d->em, y + 0.5 * hmax, 0.0, 0.5);
        x += ew;
    }
}

static void draw_frame_and_ticks(dc *d, const xform *t, const gdr_axes *a)
{
    cairo_t *cr = d->cr;
    double tick = 3.5 * d->k, minor = 2.0 * d->k, gap = 3.0 * d->k;
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, 0.8 * d->k);
    cairo_rectangle(cr, t->x0, t->y0, t->w, t->h);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 0.7 * d->k);
    for (int ax = 0; ax < 2; ++ax) {
        const gdr_ticks *tk = &a->ax[ax].ticks;
        for (int pass = 0; pass < 2; ++pass) {
            int n = pass == 0 ? tk->n_minor : tk->n;
            const double *v = pass == 0 ? tk->minor : tk->value;
            double len = pass == 0 ? minor : tick;
            for (int i = 0; i < n; ++i) {
                if (!inside_range(t, ax, v[i]))
                    continue;
                double p = map1(t, ax, v[i]);
                if (ax == GDR_AXIS_X) {
                    cairo_move_to(cr, p, t->y0 + t->h);
                    cairo_line_to(cr, p, t->y0 + t->h + len);
                } else {
                    cairo_move_to(cr, t->x0, p);
                    cairo_line_to(cr, t->x0 - len, p);
                }
            }
        }
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, text_gray, text_gray, text_gray);
    for (int ax = 0; ax < 2; ++ax) {
        const gdr_ticks *tk = &a->ax[ax].ticks;
        for (int i = 0; i < tk->n; ++i) {
            if (!inside_range(t, ax, tk->value[i]))
                continue;
            double p = map1(t, ax, tk->value[i]);
            if (ax == GDR_AXIS_X)
                draw_text(d, F_TICK, tk->label[i], p, t->y0 + t->h + tick + gap, 0.5, 0.0);
            else
                draw_text(d, F_TICK, tk->label[i], t->x0 - tick - gap, p, 1.0, 0.5);
        }
    }
}

static void draw_labels(dc *d, const xform *t, const gdr_axes *a, const axes_meas *m)
{
    cairo_t *cr = d->cr;
    double pad = 6.0 * d->k, gap = 3.0 * d->k, tick = 3.5 * d->k;
    char buf[2 * GDR_UNIT_LABEL_MAX + 64];
    cairo_set_source_rgb(cr, text_gray, text_gray, text_gray);
    axis_label(&a->ax[GDR_AXIS_X], buf, sizeof buf);
    if (buf[0])
        draw_text(d, F_LABEL, buf, t->x0 + 0.5 * t->w,
                  t->y0 + t->h + tick + gap + m->xtick_h + gap, 0.5, 0.0);
    axis_label(&a->ax[GDR_AXIS_Y], buf, sizeof buf);
    if (buf[0]) {
        cairo_save(cr);
        cairo_translate(cr, a->cell[0] + pad, t->y0 + 0.5 * t->h);
        cairo_rotate(cr, -0.5 * k_pi);
        draw_text(d, F_LABEL, buf, 0.0, 0.0, 0.5, 0.0);
        cairo_restore(cr);
    }
    if (a->title)
        draw_text(d, F_TITLE, a->title, t->x0, a->cell[1] + pad, 0.0, 0.0);
}

/* The map's cells, without antialiasing so that neighbours meet without
 * a seam. */
static void draw_map(dc *d, const xform *t, const gdr_map_ *m)
{
    cairo_t *cr = d->cr;
    cairo_save(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (size_t j = 0; j < m->ny; ++j) {
        if (!usable(t, 1, m->ye[j]) || !usable(t, 1, m->ye[j + 1]))
            continue;
        double y0 = map1(t, 1, m->ye[j]), y1 = map1(t, 1, m->ye[j + 1]);
        for (size_t i = 0; i < m->nx; ++i) {
            gdr_rgb c = gdr_plot_map_color(m, m->z[j * m->nx + i]);
            if (isnan(c.r) || !usable(t, 0, m->xe[i]) || !usable(t, 0, m->xe[i + 1]))
                continue;
            double x0 = map1(t, 0, m->xe[i]), x1 = map1(t, 0, m->xe[i + 1]);
            set_rgb(cr, c, 1.0);
            cairo_rectangle(cr, fmin(x0, x1), fmin(y0, y1), fabs(x1 - x0), fabs(y1 - y0));
            cairo_fill(cr);
        }
    }
    cairo_restore(cr);
}

static void draw_colorbar(dc *d, const xform *t, gdr_map_ *m)
{
    cairo_t *cr = d->cr;
    double tick = 3.5 * d->k, minor = 2.0 * d->k, gap = 3.0 * d->k;
    double x0 = t->x0 + t->w + CB_GAP_EM * d->em, w = CB_W_EM * d->em, y0 = t->y0, h = t->h;
    colorbar_ticks(d, m, h);
    cairo_pattern_t *pat = cairo_pattern_create_linear(0.0, y0 + h, 0.0, y0);
    for (int k = 0; k <= 10; ++k) {
        gdr_rgb c = gdr_colormap_viridis(k / 10.0);
        cairo_pattern_add_color_stop_rgb(pat, k / 10.0, c.r, c.g, c.b);
    }
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_set_source(cr, pat);
    cairo_fill(cr);
    cairo_pattern_destroy(pat);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, 0.8 * d->k);
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_stroke(cr);
    /* the bar as a y axis of its own */
    xform bt = {x0, y0, w, h, {0.0, m->cbar.lo}, {1.0, m->cbar.hi}, {false, m->cbar.log}};
    const gdr_ticks *tk = &m->cbar.ticks;
    cairo_set_line_width(cr, 0.7 * d->k);
    for (int pass = 0; pass < 2; ++pass) {
        int n = pass == 0 ? tk->n_minor : tk->n;
        const double *v = pass == 0 ? tk->minor : tk->value;
        for (int i = 0; i < n; ++i) {
            if (!inside_range(&bt, 1, v[i]))
                continue;
            double p = map1(&bt, 1, v[i]);
            cairo_move_to(cr, x0 + w, p);
            cairo_line_to(cr, x0 + w + (pass == 0 ? minor : tick), p);
        }
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, text_gray, text_gray, text_gray);
    double tw = 0.0;
    for (int i = 0; i < tk->n; ++i) {
        double lw, lh;
        measure(d, F_TICK, tk->label[i], &lw, &lh);
        tw = fmax(tw, lw);
        if (inside_range(&bt, 1, tk->value[i]))
            draw_text(d, F_TICK, tk->label[i], x0 + w + tick + gap, map1(&bt, 1, tk->value[i]),
                      0.0, 0.5);
    }
    char buf[2 * GDR_UNIT_LABEL_MAX + 64];
    axis_label(&m->cbar, buf, sizeof buf);
    if (buf[0]) {
        cairo_save(cr);
        cairo_translate(cr, x0 + w + tick + gap + tw + gap, y0 + 0.5 * h);
        cairo_rotate(cr, -0.5 * k_pi);
        draw_text(d, F_LABEL, buf, 0.0, 0.0, 0.5, 0.0);
        cairo_restore(cr);
    }
}

static void draw_axes(dc *d, const gdr_axes *a, const axes_meas *m)
{
    cairo_t *cr = d->cr;
    xform t;
    make_xform(a, &t);
    cairo_save(cr);
    cairo_rectangle(cr, t.x0, t.y0, t.w, t.h);
    cairo_clip(cr);
    if (a->map != NULL)
        draw_map(d, &t, a->map);
    draw_bands(d, &t, a);
    if (a->grid)
        draw_grid(d, &t, a);
    cairo_restore(cr);
    cairo_save(cr);
    /* reference lines are clipped, their labels (above the frame) not */
    draw_reflines(d, &t, a, m->strip_h);
    cairo_restore(cr);
    cairo_save(cr);
    cairo_rectangle(cr, t.x0, t.y0, t.w, t.h);
    cairo_clip(cr);
    for (size_t i = 0; i < a->n_series; ++i)
        draw_series(d, &t, &a->series[i]);
    draw_notes(d, &t, a);
    cairo_restore(cr);
    draw_frame_and_ticks(d, &t, a);
    if (a->map != NULL)
        draw_colorbar(d, &t, a->map);
    draw_labels(d, &t, a, m);
    draw_legend(d, a, m);
}

void gdr_plot_draw(gdr_figure *f, cairo_t *cr)
{
    dc d = {0};
    d.cr = cr;
    d.f = f;
    d.k = f->dpi / 72.0;
    d.em = f->font_pt * d.k;
    d.lay = pango_cairo_create_layout(cr);
    PangoContext *ctx = pango_layout_get_context(d.lay);
    pango_cairo_context_set_resolution(ctx, f->dpi);
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    pango_cairo_context_set_font_options(ctx, fo);
    cairo_font_options_destroy(fo);
    pango_layout_context_changed(d.lay);
    static const double dsize[F_COUNT] = {0.0, 1.0, 1.0, 3.0, -0.5};
    static const bool bold[F_COUNT] = {false, false, true, true, false};
    for (int i = 0; i < F_COUNT; ++i) {
        d.fd[i] = pango_font_description_from_string("DejaVu Sans");
        pango_font_description_set_size(d.fd[i],
                                        (gint)lround((f->font_pt + dsize[i]) * PANGO_SCALE));
        if (bold[i])
            pango_font_description_set_weight(d.fd[i], PANGO_WEIGHT_BOLD);
    }

    d.cache = g_new0(measure_slot, MEASURE_SLOTS);
    d.cache_serial = pango_context_get_serial(ctx);
    int n = f->rows * f->cols;
    axes_meas *meas = g_new0(axes_meas, (gsize)n);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    layout_figure(&d, meas);
    if (f->title) {
        cairo_set_source_rgb(cr, text_gray, text_gray, text_gray);
        draw_text(&d, F_FIG_TITLE, f->title, 0.5 * f->width_px, 6.0 * d.k * 0.5, 0.5, 0.0);
    }
    for (int i = 0; i < n; ++i)
        draw_axes(&d, &f->axes[i], &meas[i]);

    g_free(meas);
    g_free(d.cache);
    for (int i = 0; i < F_COUNT; ++i)
        pango_font_description_free(d.fd[i]);
    g_object_unref(d.lay);
}
