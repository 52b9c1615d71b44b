/* geardyn/spectrum.h — single-sided amplitude spectra of the response signals
 * (FFTW3 real-to-complex transforms) and the mesh-harmonics table.
 *
 * Conventions (each one what a gear engineer reads off a spectrum):
 * - The steady window starts at row r->steady_begin and is trimmed to a
 *   whole number P of mesh periods, so mesh order h falls on bin h P
 *   (gd_spectrum_steady_window).
 * - The mean is removed before windowing, then the window w_n is applied and
 *   the transform X_k = sum_n w_n x_n exp(-2 pi i k n / N) is scaled by the
 *   coherent gain: amp_k = c_k |X_k| / sum_n w_n with c_0 = c_{N/2} = 1
 *   (N even) and c_k = 2 otherwise. A sinusoid of amplitude A on a bin then
 *   reads A for every window; between bins the rectangular and Hann
 *   windows read low by their scalloping loss (up to 36 % and 15 %), the
 *   flat-top by at most 0.11 %, and gd_spectrum_peak corrects it.
 * - Windows are the periodic (DFT-even) cosine sums
 *   w_n = sum_m (-1)^m a_m cos(2 pi m n / N): rectangular a = {1}; Hann
 *   a = {1/2, 1/2}; flat-top the five-term window of ISO 18431-2 (the same
 *   coefficients as MATLAB's flattopwin). Periodic windows have an exact
 *   coherent gain N a_0 and a spectrum that vanishes at integer bin offsets
 *   beyond the m-range, so harmonics on bins do not leak into each other.
 * - Phase: cosine phase at the window's first sample, x = A cos(2 pi f
 *   (t - t_first) + phase). The harmonics table refers it to t = 0
 *   instead (see gd_harmonics).
 *
 * Not thread-safe: FFTW's planner is not, and a workspace holds plans.
 * The workspace never allocates while a transform executes; it allocates
 * only when a signal length is seen for the first time (the plan for it).
 */
#ifndef GEARDYN_SPECTRUM_H
#define GEARDYN_SPECTRUM_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/export.h"
#include "geardyn/response.h"
#include "geardyn/status.h"

typedef enum { GD_WINDOW_RECT, GD_WINDOW_HANN, GD_WINDOW_FLATTOP, GD_WINDOW_COUNT } gd_window;

/* "rectangular", "hann", "flattop"; a static string. */
GD_API const char *gd_window_name(gd_window w);
/* Parses the names above (and "none" for rectangular); false if unknown. */
GD_API bool gd_window_parse(const char *name, gd_window *out);

/* |W(delta)| / W(0): the amplitude a window reads for a sinusoid delta bins
 * off the bin centre (large-N closed form of the cosine-sum window's
 * transform). 1 at delta = 0. Used to correct the scalloping loss. */
GD_API double gd_window_response(gd_window w, double delta_bins);

/* Opaque workspace: aligned buffers of max_n samples and plans cached per
 * transform length (a few lengths; FFTW_ESTIMATE, so planning is quick and
 * deterministic and never overwrites data). */
typedef struct gd_spectrum gd_spectrum;

/* NULL with GD_ERR_NOMEM (or GD_ERR_INPUT for max_n < 2) on failure.
 * Owned: gd_spectrum_free. */
GD_API gd_spectrum *gd_spectrum_alloc(size_t max_n, gd_error *err);
/* Frees the workspace, its buffers and plans; ws may be NULL. */
GD_API void gd_spectrum_free(gd_spectrum *ws);
/* The largest transform length ws takes (its max_n). */
GD_API size_t gd_spectrum_max_n(const gd_spectrum *ws);

/* Makes (or finds) the plan and window tables for length n ahead of the
 * transforms, so that gd_spectrum_amplitude never allocates afterwards.
 * GD_ERR_INPUT for n outside [2, max_n], GD_ERR_NOMEM or GD_ERR_NUMERIC
 * when FFTW cannot make the plan. */
GD_API gd_status gd_spectrum_prepare(gd_spectrum *ws, size_t n, gd_error *err);

/* Number of single-sided bins for n samples: n / 2 + 1. */
GD_API size_t gd_spectrum_bins(size_t n);

/* Amplitude spectrum of x[0..n-1] (2 <= n <= max_n), mean removed, window
 * w, into amp[gd_spectrum_bins(n)] (units of x); phase_rad may be NULL,
 * else receives the cosine phase of each bin at x[0] (0 where the
 * amplitude is 0). Bin k is at frequency k / (n dt). Fails with
 * GD_ERR_INPUT on a non-finite sample (naming its index). */
GD_API gd_status gd_spectrum_amplitude(gd_spectrum *ws, const double *x, size_t n, gd_window w,
                                       double *amp, double *phase_rad, gd_error *err);

/* The largest bin of amp within [k_lo, k_hi] (clamped to the spectrum),
 * refined to a frequency between bins and the amplitude corrected for
 * scalloping, from the ratio of the larger neighbour to the peak bin and
 * the window's transform (closed forms for rectangular and Hann, bisection
 * for the flat-top).
 * *k_peak the bin, *bin_offset in [-0.5, 0.5], *amplitude corrected. */
GD_API void gd_spectrum_peak(const double *amp, size_t bins, gd_window w, size_t k_lo, size_t k_hi,
                             size_t *k_peak, double *bin_offset, double *amplitude);

/* ---- The steady window of a response, trimmed to whole mesh periods. ---- */

typedef struct {
    size_t begin;            /* first row (r->steady_begin) */
    size_t rows;             /* N: the rows analysed */
    size_t periods;          /* P: whole mesh periods in it */
    double t_begin_s;        /* time of row `begin` */
    double dt_s;             /* row spacing */
    double mesh_period_s;
    double rows_per_period;  /* T_m / dt (whole when the model's rows_per_mesh_period > 0) */
} gd_spectrum_window;

/* P = the whole mesh periods that fit between steady_begin and the last
 * row; N = round(P T_m / dt) (exactly P rows_per_mesh_period when that is
 * given > 0). Fails with GD_ERR_INPUT when not even one period (and 2 rows)
 * fits, naming the steady time span. */
GD_API gd_status gd_spectrum_steady_window(const gd_response *r, double mesh_period_s,
                                           int rows_per_mesh_period, gd_spectrum_window *out,
                                           gd_error *err);

/* gd_spectrum_steady_window limited to its last max_periods whole mesh
 * periods (all of them when max_periods = 0 or the window holds no more):
 * the front periods are dropped, so begin moves by whole periods (by
 * round(periods T_m / dt) rows when the period is not whole in rows) and
 * the harmonics stay on bins h P. t_begin_s is r->t_s[begin], or begin dt
 * when r->t_s is NULL (r then only gives rows, steady_begin and dt_row_s).
 * Fails as gd_spectrum_steady_window. */
GD_API gd_status gd_spectrum_trailing_window(const gd_response *r, double mesh_period_s,
                                             int rows_per_mesh_period, size_t max_periods,
                                             gd_spectrum_window *out, gd_error *err);

/* ---- Mesh-harmonics table. ---- */

#define GD_HARMONIC_ORDERS 6

/* Orders h = 1..6 of every signal, read at bin h P of the trimmed window.
 * Phase is referred to t = 0 so the table reads
 *     x(t) ~ mean + sum_h A_h cos(2 pi h t / T_m + phase_h)
 * which makes the k_N_per_m row directly comparable with the stiffness
 * phase of params.json. Orders above Nyquist read 0. */
typedef struct {
    gd_spectrum_window window;
    gd_window window_kind;
    double mesh_frequency_Hz;
    double amplitude[GD_SIGNAL_COUNT][GD_HARMONIC_ORDERS];  /* units of the signal */
    double phase_rad[GD_SIGNAL_COUNT][GD_HARMONIC_ORDERS];  /* in (-pi, pi] */
} gd_harmonics;

/* Needs ws with max_n >= the window's N; amp_scratch of
 * gd_spectrum_bins(N) doubles (caller storage, so nothing allocates).
 * phase_scratch is not written: the phases are read at the harmonics' bins
 * alone (it may be NULL; it stays for the callers that pass one). Fills
 * caller storage *out; fails as gd_spectrum_steady_window and
 * gd_spectrum_amplitude do. */
GD_API gd_status gd_spectrum_harmonics(gd_spectrum *ws, const gd_response *r, double mesh_period_s,
                                       int rows_per_mesh_period, gd_window w, double *amp_scratch,
                                       double *phase_scratch, gd_harmonics *out, gd_error *err);

/* The same table over a given window: signal[s][0 .. win->rows - 1] are
 * signal s's rows win->begin .. (the caller's storage need hold only the
 * window). Same scratch and failures as gd_spectrum_harmonics, which is this
 * on gd_spectrum_steady_window's window. */
GD_API gd_status gd_spectrum_harmonics_at(gd_spectrum *ws,
                                          const double *const signal[GD_SIGNAL_COUNT],
                                          const gd_spectrum_window *win, gd_window w,
                                          double *amp_scratch, double *phase_scratch,
                                          gd_harmonics *out, gd_error *err);

/* gd_spectrum_harmonics_at keeping every signal's amplitude spectrum:
 * amp_all[s * gd_spectrum_bins(N) + k] is gd_spectrum_amplitude's bin k of
 * signal s over the window (GD_SIGNAL_COUNT x bins doubles, caller
 * storage), for a writer of the spectra (spectrum.csv) that would
 * otherwise transform every signal again. */
GD_API gd_status gd_spectrum_harmonics_keep(gd_spectrum *ws,
                                            const double *const signal[GD_SIGNAL_COUNT],
                                            const gd_spectrum_window *win, gd_window w,
                                            double *amp_all, gd_harmonics *out, gd_error *err);

#endif
