/* gd_spectrum.c — amplitude spectra with FFTW3 and the mesh-harmonics table
 * (conventions in gd_spectrum.h).
 *
 * Window transform used for the scalloping correction: for a periodic
 * cosine-sum window w_n = sum_m (-1)^m a_m cos(2 pi m n / N) and N large,
 *     |W(d)| / W(0) = |sinc(d) [1 + sum_{m>=1} (-1)^m (a_m / a_0) d^2 / (d^2 - m^2)]|
 * (each cosine term shifts the rectangular window's Dirichlet kernel by m
 * bins; the (-1)^m of the coefficients cancels the kernel's linear phase).
 * Hann: 1 at d = 0, 0.8488 at d = 1/2; flat-top: 0.99888 at d = 1/2.
 *
 * Not here: averaging of several windows (Welch), PSDs, zero padding. A
 * steady window of whole mesh periods puts the harmonics on bins, which is
 * what the analysis needs; the between-bin machinery serves other peaks.
 */
#include "geardyn/spectrum.h"

#include <assert.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* FFTW's planner is not thread-safe (FFTW 3 manual, "Thread safety": only
 * fftw_execute is; fftw_plan_* and fftw_destroy_plan touch the planner's
 * shared tables and must be serialised). Each workspace has its own plans,
 * so the cases of --jobs N execute concurrently; only making and
 * destroying a plan takes this lock. FFTW_ESTIMATE plans do not depend on
 * which thread makes them or in what order, so the bits do not either. */
static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;

/* Enough for the lengths one report touches (the steady window, a few test
 * lengths); beyond it the oldest plan is replaced. */
#define PLAN_SLOTS 8

#define MAX_TERMS 5
typedef struct {
    const char *name;
    int terms;
    double a[MAX_TERMS];
} window_def;

/* ISO 18431-2 five-term flat-top (as MATLAB flattopwin). */
static const window_def windows[GD_WINDOW_COUNT] = {
    [GD_WINDOW_RECT] = {"rectangular", 1, {1.0}},
    [GD_WINDOW_HANN] = {"hann", 2, {0.5, 0.5}},
    [GD_WINDOW_FLATTOP] = {"flattop", 5,
                           {0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368}},
};

typedef struct {
    size_t n;                          /* 0: empty slot */
    fftw_plan plan;
    double *coef[GD_WINDOW_COUNT];     /* window samples; [RECT] stays NULL */
} plan_slot;

struct gd_spectrum {
    size_t max_n;
    double *in;                        /* fftw_malloc'd, max_n */
    fftw_complex *out;                 /* max_n / 2 + 1 */
    plan_slot slot[PLAN_SLOTS];
    size_t next_victim;
};

const char *gd_window_name(gd_window w)
{
    assert((unsigned)w < (unsigned)GD_WINDOW_COUNT);
    return windows[w].name;
}

bool gd_window_parse(const char *name, gd_window *out)
{
    if (name == NULL)
        return false;
    if (strcmp(name, "none") == 0 || strcmp(name, "rect") == 0) {
        *out = GD_WINDOW_RECT;
        return true;
    }
    if (strcmp(name, "flat-top") == 0) {
        *out = GD_WINDOW_FLATTOP;
        return true;
    }
    for (int i = 0; i < GD_WINDOW_COUNT; i++) {
        if (strcmp(name, windows[i].name) == 0) {
            *out = (gd_window)i;
            return true;
        }
    }
    return false;
}

double gd_window_response(gd_window w, double d)
{
    assert((unsigned)w < (unsigned)GD_WINDOW_COUNT);
    const window_def *def = &windows[w];
    if (fabs(d) < 1e-12)
        return 1.0;
    double sinc = sin(M_PI * d) / (M_PI * d);
    double bracket = 1.0;
    double d2 = d * d;
    for (int m = 1; m < def->terms; m++) {
        double sign = (m % 2) ? -1.0 : 1.0;
        double denom = d2 - (double)(m * m);
        /* d = +-m is a removable singularity only reached far outside the
         * main lobe's use here; keep it finite. */
        if (fabs(denom) < 1e-12)
            denom = 1e-12;
        bracket += sign * def->a[m] / def->a[0] * d2 / denom;
    }
    return fabs(sinc * bracket);
}

size_t gd_spectrum_bins(size_t n)
{
    return n / 2 + 1;
}

size_t gd_spectrum_max_n(const gd_spectrum *ws)
{
    assert(ws != NULL);
    return ws->max_n;
}

static void slot_clear(plan_slot *s)
{
    if (s->n == 0)
        return;
    pthread_mutex_lock(&planner_lock);
    fftw_destroy_plan(s->plan);
    pthread_mutex_unlock(&planner_lock);
    for (int w = 0; w < GD_WINDOW_COUNT; w++) {
        fftw_free(s->coef[w]);
        s->coef[w] = NULL;
    }
    s->n = 0;
}

void gd_spectrum_free(gd_spectrum *ws)
{
    if (ws == NULL)
        return;
    for (int i = 0; i < PLAN_SLOTS; i++)
        slot_clear(&ws->slot[i]);
    fftw_free(ws->in);
    fftw_free(ws->out);
    free(ws);
}

gd_spectrum *gd_spectrum_alloc(size_t max_n, gd_error *err)
{
    if (max_n < 2 || max_n > (size_t)INT32_MAX) {
        gd_error_set(err, GD_ERR_INPUT,
                     "spectrum workspace of %zu samples: must be in [2, 2^31)", max_n);
        return NULL;
    }
    gd_spectrum *ws = calloc(1, sizeof *ws);
    if (ws == NULL)
        goto fail;
    ws->max_n = max_n;
    ws->in = fftw_alloc_real(max_n);
    ws->out = fftw_alloc_complex(gd_spectrum_bins(max_n));
    if (ws->in == NULL || ws->out == NULL)
        goto fail;
    return ws;
fail:
    gd_spectrum_free(ws);
    gd_error_set(err, GD_ERR_NOMEM, "spectrum workspace of %zu samples: out of memory", max_n);
    return NULL;
}

static plan_slot *find_slot(gd_spectrum *ws, size_t n)
{
    for (int i = 0; i < PLAN_SLOTS; i++)
        if (ws->slot[i].n == n)
            return &ws->slot[i];
    return NULL;
}

gd_status gd_spectrum_prepare(gd_spectrum *ws, size_t n, gd_error *err)
{
    assert(ws != NULL);
    if (n < 2 || n > ws->max_n)
        return gd_error_set(err, GD_ERR_INPUT,
                            "spectrum of %zu samples: must be in [2, %zu] (the workspace size)",
                            n, ws->max_n);
    if (find_slot(ws, n) != NULL)
        return GD_OK;

    plan_slot *s = NULL;
    for (int i = 0; i < PLAN_SLOTS && s == NULL; i++)
        if (ws->slot[i].n == 0)
            s = &ws->slot[i];
    if (s == NULL) {
        s = &ws->slot[ws->next_victim];
        ws->next_victim = (ws->next_victim + 1) % PLAN_SLOTS;
        slot_clear(s);
    }
    /* FFTW_ESTIMATE: no measurement runs, so the plan is the same on every
     * run and the buffers are not touched. */
    pthread_mutex_lock(&planner_lock);
    s->plan = fftw_plan_dft_r2c_1d((int)n, ws->in, ws->out, FFTW_ESTIMATE);
    pthread_mutex_unlock(&planner_lock);
    if (s->plan == NULL)
        return gd_error_set(err, GD_ERR_NUMERIC, "FFTW could not plan a transform of %zu", n);
    s->n = n;
    for (int w = 0; w < GD_WINDOW_COUNT; w++) {
        const window_def *def = &windows[w];
        if (w == GD_WINDOW_RECT)
            continue;
        s->coef[w] = fftw_alloc_real(n);
        if (s->coef[w] == NULL) {
            slot_clear(s);
            return gd_error_set(err, GD_ERR_NOMEM, "window of %zu samples: out of memory", n);
        }
        for (size_t i = 0; i < n; i++) {
            double v = 0.0;
            for (int m = 0; m < def->terms; m++) {
                double sign = (m % 2) ? -1.0 : 1.0;
                v += sign * def->a[m] * cos(2.0 * M_PI * (double)m * (double)i / (double)n);
            }
            s->coef[w][i] = v;
        }
    }
    return GD_OK;
}

gd_status gd_spectrum_amplitude(gd_spectrum *ws, const double *x, size_t n, gd_window w,
                                double *amp, double *phase_rad, gd_error *err)
{
    assert(ws != NULL && x != NULL && amp != NULL);
    assert((unsigned)w < (unsigned)GD_WINDOW_COUNT);
    gd_status st = gd_spectrum_prepare(ws, n, err);
    if (st != GD_OK)
        return st;
    plan_slot *s = find_slot(ws, n);

    double sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]))
            return gd_error_set(err, GD_ERR_INPUT, "spectrum: sample %zu is %g", i, x[i]);
        sum += x[i];
    }
    double mean = sum / (double)n;
    const double *c = s->coef[w];
    if (c == NULL) {
        for (size_t i = 0; i < n; i++)
            ws->in[i] = x[i] - mean;
    } else {
        for (size_t i = 0; i < n; i++)
            ws->in[i] = (x[i] - mean) * c[i];
    }
    fftw_execute(s->plan);

    /* Coherent gain of a periodic cosine-sum window: sum w_n = N a_0 exactly. */
    double gain = (double)n * windows[w].a[0];
    size_t bins = gd_spectrum_bins(n);
    for (size_t k = 0; k < bins; k++) {
        double re = ws->out[k][0], im = ws->out[k][1];
        bool edge = (k == 0) || (n % 2 == 0 && k == n / 2);
        double a = hypot(re, im) / gain;
        amp[k] = edge ? a : 2.0 * a;
        if (phase_rad != NULL)
            phase_rad[k] = (a > 0.0) ? atan2(im, re) : 0.0;
    }
    return GD_OK;
}

void gd_spectrum_peak(const double *amp, size_t bins, gd_window w, size_t k_lo, size_t k_hi,
                      size_t *k_peak, double *bin_offset, double *amplitude)
{
    assert(amp != NULL && bins > 0 && k_peak != NULL && bin_offset != NULL && amplitude != NULL);
    if (k_hi >= bins)
        k_hi = bins - 1;
    if (k_lo > k_hi)
        k_lo = k_hi;
    size_t k = k_lo;
    for (size_t i = k_lo; i <= k_hi; i++)
        if (amp[i] > amp[k])
            k = i;
    double a0 = amp[k];
    double am = (k > 0) ? amp[k - 1] : 0.0;
    double ap = (k + 1 < bins) ? amp[k + 1] : 0.0;
    double d = 0.0;
    if (a0 > 0.0) {
        double side = (ap >= am) ? 1.0 : -1.0;
        double r = ((ap >= am) ? ap : am) / a0;
        double mag;
        /* Two-bin ratio of the window transform r = |W(1-d)| / |W(d)|
         * (gd_spectrum.c top), solved for d: closed forms for the rectangle
         * r = d/(1-d) and Hann r = (1+d)/(2-d); bisection for the flat-top,
         * whose ratio is monotone on [0, 1/2] but has no simple inverse. */
        if (w == GD_WINDOW_RECT) {
            mag = r / (1.0 + r);
        } else if (w == GD_WINDOW_HANN) {
            mag = (2.0 * r - 1.0) / (1.0 + r);
        } else {
            double lo = 1e-9, hi = 0.5;
            for (int it = 0; it < 60; it++) {
                double mid = 0.5 * (lo + hi);
                double rm = gd_window_response(w, 1.0 - mid) / gd_window_response(w, mid);
                if (rm < r)
                    lo = mid;
                else
                    hi = mid;
            }
            mag = 0.5 * (lo + hi);
        }
        if (mag < 0.0)
            mag = 0.0;
        d = side * mag;
    }
    if (d > 0.5)
        d = 0.5;
    if (d < -0.5)
        d = -0.5;
    *k_peak = k;
    *bin_offset = d;
    *amplitude = a0 / gd_window_response(w, d);
}

gd_status gd_spectrum_steady_window(const gd_response *r, double mesh_period_s,
                                    int rows_per_mesh_period, gd_spectrum_window *out,
                                    gd_error *err)
{
    assert(r != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    if (!(mesh_period_s > 0.0) || !(r->dt_row_s > 0.0))
        return gd_error_set(err, GD_ERR_INPUT,
                            "steady window: mesh period %g s and row spacing %g s must be > 0",
                            mesh_period_s, r->dt_row_s);
    size_t avail = (r->steady_begin < r->rows) ? r->rows - r->steady_begin : 0;
    double rpp = rows_per_mesh_period > 0 ? (double)rows_per_mesh_period
                                          : mesh_period_s / r->dt_row_s;
    /* The 1e-9 absorbs round-off in T_m / dt when the period is whole in
     * fact but was not declared so. */
    double periods = floor((double)avail / rpp + 1e-9);
    size_t n = rows_per_mesh_period > 0 ? (size_t)periods * (size_t)rows_per_mesh_period
                                        : (size_t)llround(periods * rpp);
    if (n > avail)
        n = avail;
    if (periods < 1.0 || n < 2)
        return gd_error_set(err, GD_ERR_INPUT,
                            "steady window: %zu rows of %g s (%g s) hold no whole mesh period "
                            "of %g s; lengthen t_end or lower t_steady",
                            avail, r->dt_row_s, (double)avail * r->dt_row_s, mesh_period_s);
    out->begin = r->steady_begin;
    out->rows = n;
    out->periods = (size_t)periods;
    out->t_begin_s = (r->t_s != NULL) ? r->t_s[r->steady_begin]
                                      : (double)r->steady_begin * r->dt_row_s;
    out->dt_s = r->dt_row_s;
    out->mesh_period_s = mesh_period_s;
    out->rows_per_period = rpp;
    return GD_OK;
}

gd_status gd_spectrum_trailing_window(const gd_response *r, double mesh_period_s,
                                      int rows_per_mesh_period, size_t max_periods,
                                      gd_spectrum_window *out, gd_error *err)
{
    gd_status st = gd_spectrum_steady_window(r, mesh_period_s, rows_per_mesh_period, out, err);
    if (st != GD_OK || max_periods == 0 || out->periods <= max_periods)
        return st;
    /* Drop whole periods from the front: the kept ones keep their rows and
     * phase, so the harmonics still fall on bins h P. */
    const size_t skip = out->periods - max_periods;
    const size_t n_skip = rows_per_mesh_period > 0
                              ? skip * (size_t)rows_per_mesh_period
                              : (size_t)llround((double)skip * out->rows_per_period);
    const size_t n_keep = rows_per_mesh_period > 0
                              ? max_periods * (size_t)rows_per_mesh_period
                              : (size_t)llround((double)max_periods * out->rows_per_period);
    out->begin += n_skip;
    out->rows = n_keep;
    out->periods = max_periods;
    out->t_begin_s = (r->t_s != NULL) ? r->t_s[out->begin] : (double)out->begin * r->dt_row_s;
    return GD_OK;
}

static double wrap_phase(double p)
{
    p = fmod(p, 2.0 * M_PI);
    if (p <= -M_PI)
        p += 2.0 * M_PI;
    else if (p > M_PI)
        p -= 2.0 * M_PI;
    return p;
}

/* The table over win from each signal's amplitudes, made into amp +
 * s * stride (stride 0: the same bins doubles for every signal). The
 * phase is atan2 of the bin's transform, which ws->out still holds after
 * the signal's gd_spectrum_amplitude, at the harmonics' bins only: the
 * same value gd_spectrum_amplitude's phase_rad gives there (the cosine
 * phase where the amplitude is not 0), without an atan2 for each of the
 * other bins, which were never read (their atan2 was 3 % of `run`'s
 * instructions; README, Speed). */
static gd_status harmonics_over(gd_spectrum *ws, const double *const signal[GD_SIGNAL_COUNT],
                                const gd_spectrum_window *win, gd_window w, double *amp,
                                size_t stride, gd_harmonics *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    out->window = *win;
    out->window_kind = w;
    out->mesh_frequency_Hz = 1.0 / win->mesh_period_s;
    size_t bins = gd_spectrum_bins(win->rows);
    /* Cycles of order h between t = 0 and the window start, reduced mod 1
     * first: h t_begin / T_m can be hundreds of cycles. */
    double cycles0 = fmod(win->t_begin_s / win->mesh_period_s, 1.0);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        double *a = amp + (size_t)s * stride;
        gd_status st = gd_spectrum_amplitude(ws, signal[s], win->rows, w, a, NULL, err);
        if (st != GD_OK)
            return st;
        for (int h = 1; h <= GD_HARMONIC_ORDERS; h++) {
            size_t k = (size_t)h * win->periods;
            if (k >= bins)
                continue;
            out->amplitude[s][h - 1] = a[k];
            if (a[k] > 0.0) {
                const double phase = atan2(ws->out[k][1], ws->out[k][0]);
                out->phase_rad[s][h - 1] =
                    wrap_phase(phase - 2.0 * M_PI * fmod((double)h * cycles0, 1.0));
            }
        }
    }
    return GD_OK;
}

gd_status gd_spectrum_harmonics_at(gd_spectrum *ws, const double *const signal[GD_SIGNAL_COUNT],
                                   const gd_spectrum_window *win, gd_window w,
                                   double *amp_scratch, double *phase_scratch,
                                   gd_harmonics *out, gd_error *err)
{
    assert(ws != NULL && signal != NULL && win != NULL && amp_scratch != NULL && out != NULL);
    (void)phase_scratch;
    return harmonics_over(ws, signal, win, w, amp_scratch, 0, out, err);
}

gd_status gd_spectrum_harmonics_keep(gd_spectrum *ws, const double *const signal[GD_SIGNAL_COUNT],
                                     const gd_spectrum_window *win, gd_window w, double *amp_all,
                                     gd_harmonics *out, gd_error *err)
{
    assert(ws != NULL && signal != NULL && win != NULL && amp_all != NULL && out != NULL);
    return harmonics_over(ws, signal, win, w, amp_all, gd_spectrum_bins(win->rows), out, err);
}

gd_status gd_spectrum_harmonics(gd_spectrum *ws, const gd_response *r, double mesh_period_s,
                                int rows_per_mesh_period, gd_window w, double *amp_scratch,
                                double *phase_scratch, gd_harmonics *out, gd_error *err)
{
    assert(ws != NULL && r != NULL && amp_scratch != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    gd_spectrum_window win;
    gd_status st = gd_spectrum_steady_window(r, mesh_period_s, rows_per_mesh_period, &win, err);
    if (st != GD_OK)
        return st;
    const double *sig[GD_SIGNAL_COUNT];
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        sig[s] = r->signal[s] + win.begin;
    return gd_spectrum_harmonics_at(ws, sig, &win, w, amp_scratch, phase_scratch, out, err);
}
