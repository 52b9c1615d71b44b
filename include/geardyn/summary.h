/* geardyn/summary.h — steady-state figures of a response (summary.json):
 * per-signal mean, rms = sqrt(mean(x^2)), p2p = max - min, min, max over
 * t >= t_steady; contact-loss and back-side fractions; dynamic factor.
 */
#ifndef GEARDYN_SUMMARY_H
#define GEARDYN_SUMMARY_H

#include <stddef.h>

#include "geardyn/export.h"
#include "geardyn/model.h"
#include "geardyn/response.h"

typedef struct {
    double mean, rms, p2p, min, max;
} gd_stats;

typedef struct {
    gd_stats steady[GD_SIGNAL_COUNT];
    double mesh_frequency_Hz;
    double loss_fraction;       /* share of steady rows with |delta| <= D */
    double backside_fraction;   /* share with delta < -D */
    double dynamic_factor;      /* max(F_n) / (T_p / (R_p cos b)) */
    size_t steady_rows;
} gd_summary;

/* Fills caller storage *out (nothing allocated; cannot fail) from rows
 * r->steady_begin .. r->rows - 1 (README.md, "Output files"). With no
 * steady rows every figure but mesh_frequency_Hz is NaN (steady_rows = 0);
 * with T_p = 0 dynamic_factor is not finite (`geardyn run` refuses to
 * write either into summary.json). Deterministic: compensated sums in row order. */
GD_API void gd_summary_compute(const gd_model *m, const gd_response *r, gd_summary *out);

/* ---- The same figures row by row (gd_solve_stream's rows). ---- */

/* Running sums of the steady rows: caller storage, plain data. Fill it with
 * gd_summary_acc_init, add the steady rows in row order, then finish. */
typedef struct {
    double sum_s[GD_SIGNAL_COUNT], sum_c[GD_SIGNAL_COUNT];   /* compensated sum of x */
    double sq_s[GD_SIGNAL_COUNT], sq_c[GD_SIGNAL_COUNT];     /* of (x 2^-sq_exp)^2 */
    int sq_exp[GD_SIGNAL_COUNT];                             /* binary exponent of max|x| */
    double lo[GD_SIGNAL_COUNT], hi[GD_SIGNAL_COUNT];
    size_t rows, loss, back;
    double backlash_half_m;                                  /* D, for the contact counts */
} gd_summary_acc;

/* Empty sums for model m. Cannot fail. */
GD_API void gd_summary_acc_init(gd_summary_acc *acc, const gd_model *m);
/* Adds one steady row (signal[GD_SIGNAL_COUNT] in contract order). */
GD_API void gd_summary_acc_add(gd_summary_acc *acc, const double *signal);
/* The summary of the rows added, into caller storage *out: the bits
 * gd_summary_compute gives for a response whose steady rows are these,
 * whenever no scaled square or partial sum of squares falls below the
 * normal range (a signal whose range spans less than ~2^900, true of any
 * physical one). Cannot fail. */
GD_API void gd_summary_acc_finish(const gd_summary_acc *acc, const gd_model *m,
                                  gd_summary *out);

#endif
