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

#endif
