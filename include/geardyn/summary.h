/* geardyn/summary.h — steady-state figures of a response (summary.json):
 * per-signal mean, rms = sqrt(mean(x^2)), p2p = max - min, min, max over
 * t >= t_steady; contact-loss and back-side time shares and impacts (from
 * the solve's steps, gd_contact_time); dynamic factor.
 */
#ifndef GEARDYN_SUMMARY_H
#define GEARDYN_SUMMARY_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/export.h"
#include "geardyn/model.h"
#include "geardyn/response.h"

typedef struct {
    double mean, rms, p2p, min, max;
} gd_stats;

/* How the teeth meet over the steady window (README, Output files,
 * summary.json "impacts"; judged on x = delta - e from the steps). */
typedef enum {
    GD_IMPACT_NONE,           /* "no impact": no flank is struck */
    GD_IMPACT_SINGLE_SIDED,   /* "single-sided": impacts on one flank only */
    GD_IMPACT_DOUBLE_SIDED    /* "double-sided": on the drive and the back flank */
} gd_impact_class;

/* "no impact", "single-sided", "double-sided"; a static string. */
GD_API const char *gd_impact_class_name(gd_impact_class c);

typedef struct {
    gd_stats steady[GD_SIGNAL_COUNT];
    bool has_te;                /* the model has an excitation: te is filled */
    gd_stats te;                /* of te_m, e(t) at the steady rows */
    double mesh_frequency_Hz;
    double loss_fraction;       /* share of the steady time with |delta - e| <= D */
    double backside_fraction;   /* share with delta - e < -D */
    bool contact_from_steps;    /* false: the shares are of rows (no solve's steps known) */
    double drive_impacts_per_mesh_period, back_impacts_per_mesh_period;
    gd_impact_class impacts;
    double dynamic_factor;      /* max(F_n) / (T_p / (R_p cos b)) */
    size_t steady_rows;
} gd_summary;

/* Fills caller storage *out (nothing allocated; cannot fail) from rows
 * r->steady_begin .. r->rows - 1 (README.md, "Output files"). With no
 * steady rows every figure but mesh_frequency_Hz is NaN (steady_rows = 0);
 * with T_p = 0 dynamic_factor is NaN (summary.json writes null; `geardyn
 * run` refuses the other). Deterministic: compensated sums in row order. */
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
    /* te_m, e(t), kept as one more signal (index 0 of these) */
    double te_sum_s, te_sum_c, te_sq_s, te_sq_c, te_lo, te_hi;
    int te_sq_exp;
    gd_contact_time contact;                                 /* from the solve's steps */
} gd_summary_acc;

/* Empty sums for model m. Cannot fail. */
GD_API void gd_summary_acc_init(gd_summary_acc *acc, const gd_model *m);
/* Adds one steady row (signal[GD_SIGNAL_COUNT] in contract order), with
 * te_m = 0. */
GD_API void gd_summary_acc_add(gd_summary_acc *acc, const double *signal);
/* The same with the row's excitation e(t) (gd_row.te_m). */
GD_API void gd_summary_acc_add_te(gd_summary_acc *acc, const double *signal, double te_m);
/* gd_summary_acc_add_te for the figures of some signals alone: bit
 * (1u << s) of mask for signal s, GD_SUMMARY_TE for te_m's (GD_SUMMARY_ALL:
 * gd_summary_acc_add_te). Those figures are the same bits; the others are
 * not kept (finish gives zeros for them: not to be read). The rows and the
 * row contact shares are counted as by gd_summary_acc_add_te. For a caller
 * that reads a few figures per row of a long stream (a Monte Carlo
 * sample's: F_n and delta), where the other tracks cost most of the sink. */
#define GD_SUMMARY_TE (1u << GD_SIGNAL_COUNT)
#define GD_SUMMARY_ALL (((1u << GD_SIGNAL_COUNT) - 1u) | GD_SUMMARY_TE)
GD_API void gd_summary_acc_add_some(gd_summary_acc *acc, const double *signal, double te_m,
                                    unsigned mask);
/* The steady window's contact from the solve's steps (gd_solve_stats.contact),
 * once the solve is done: the shares and impacts then come from it, as
 * gd_summary_compute takes them from the response. Without it (a contact
 * not valid) they are shares of the rows added. */
GD_API void gd_summary_acc_set_contact(gd_summary_acc *acc, const gd_contact_time *contact);
/* The summary of the rows added, into caller storage *out: the bits
 * gd_summary_compute gives for a response whose steady rows are these,
 * whenever no scaled square or partial sum of squares falls below the
 * normal range (a signal whose range spans less than ~2^900, true of any
 * physical one). Cannot fail. */
GD_API void gd_summary_acc_finish(const gd_summary_acc *acc, const gd_model *m,
                                  gd_summary *out);

#endif
