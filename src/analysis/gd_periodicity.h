/* gd_periodicity.h — is the steady response periodic, and with how many
 * mesh periods? Classified from Poincaré samples: one elastic state per
 * mesh period, at the phase of the steady window's first row.
 *
 * Definitions (what summary.json's "periodicity" reports):
 * - State sampled: the elastic coordinates y_p, z_p, y_g, z_g and delta
 *   (delta carries R_p th_p - R_g th_g; the rotations themselves are left
 *   out because they include the rigid-body mode, whose position is
 *   arbitrary). Each is divided by its p2p over the steady window, so that
 *   distances are fractions of the signal's own range; a signal with
 *   p2p = 0 is constant and drops out. The divisor is floored at
 *   GD_PERIODICITY_LEVEL_FLOOR = 1e-6 of the signal's level max(|min|,
 *   |max|) (as the audit's comparisons do, gd_audit.h): a steady state at
 *   rest (a constant mesh stiffness from the static start) moves by
 *   round-off only, and round-off divided by its own p2p would read as an
 *   O(1) spread, "not periodic", where the motion is a fixed point.
 * - Samples s_j, j = 0..P-1, at t_j = t_begin + j T_m (cubic interpolation
 *   between rows; exact rows when the period is a whole number of rows).
 * - For n = 1..8 (when P >= 2n): the n-cycle c_r = mean of the s_j with
 *   j = r mod n; spread_n = max_j || s_j - c_(j mod n) ||_inf.
 * - class "period-n": the smallest n with spread_n <= GD_PERIODICITY_TOL.
 *   "spread" is then spread_n.
 * - class "not settled": no n fits, but the motion is converging: for some
 *   n, the largest successive change d_j = ||s_(j+n) - s_j||_inf over the
 *   last third of the samples is less than GD_PERIODICITY_DECAY times that
 *   over the first third. The transient has not died out by t_steady; the
 *   suggestion is to lengthen t_end and t_steady.
 * - class "not periodic": neither. "n" is 0 and "spread" is the smallest
 *   spread_n over n = 1..8.
 * - class "too short": P < 2 (fewer than two samples): nothing to compare.
 *
 * Thresholds: GD_PERIODICITY_TOL = 1e-3 (0.1 % of each signal's p2p: far
 * above the RK4 phase error of a settled periodic orbit, which repeats to
 * round-off at the same mesh phase, and far below what a subharmonic or a
 * beat produces). GD_PERIODICITY_DECAY = 0.5.
 */
#ifndef GD_PERIODICITY_H
#define GD_PERIODICITY_H

#include <stddef.h>

#include "geardyn/response.h"
#include "geardyn/status.h"

#define GD_PERIODICITY_MAX_N 8
#define GD_PERIODICITY_TOL 1e-3
#define GD_PERIODICITY_DECAY 0.5
#define GD_PERIODICITY_LEVEL_FLOOR 1e-6
#define GD_PERIODICITY_SIGNALS 5

typedef enum {
    GD_PERIODIC,        /* period-n, n in 1..8 */
    GD_NOT_SETTLED,     /* converging, transient still present */
    GD_NOT_PERIODIC,
    GD_TOO_SHORT
} gd_periodicity_class;

typedef struct {
    gd_periodicity_class cls;
    int n;                                        /* period in mesh periods; 0 unless GD_PERIODIC */
    double spread;                                /* see the definitions above */
    double spread_n[GD_PERIODICITY_MAX_N + 1];    /* [n] for n = 1..8; -1 where P < 2n */
    double decay_ratio;                           /* smallest last-third/first-third ratio; -1 if not computed */
    size_t samples;                               /* P */
    double t_begin_s, mesh_period_s;
    double t_steady_s;                            /* for the message */
    char class_name[24];                          /* "period-2", "not settled", ... */
} gd_periodicity;

/* The signals sampled, in order (a static array of GD_PERIODICITY_SIGNALS). */
const gd_signal *gd_periodicity_signals(void);

/* Classifies r's steady window (from r->steady_begin to the last row).
 * scratch: caller storage of at least GD_PERIODICITY_SIGNALS * P doubles,
 * P = the whole mesh periods in the window + 1 (gd_periodicity_scratch_size).
 * Fails with GD_ERR_INPUT on a non-positive period. */
size_t gd_periodicity_scratch_size(const gd_response *r, double mesh_period_s);
gd_status gd_periodicity_classify(const gd_response *r, double mesh_period_s, double *scratch,
                                  gd_periodicity *out, gd_error *err);

/* ---- The same classification from only the rows it reads (streaming). ----
 * A plan fixes, before the solve, which Poincare samples are used (the last
 * max_samples of the steady window's, all when max_samples = 0) and which
 * rows they read: [keep_begin, rows). The scale of each signal is its
 * p2p over [first_row, rows), first_row = the row of the first sample used
 * (steady_begin when every sample is). With every sample used this is
 * gd_periodicity_classify, bit for bit. */
typedef struct {
    size_t rows, steady_begin;
    double dt_row_s, mesh_period_s, rows_per_period;
    size_t j0;            /* first sample used */
    size_t samples;       /* P: samples j0 .. j0 + P - 1 */
    size_t first_row;     /* row of sample j0 (rounded down) */
    size_t keep_begin;    /* the first row the classification reads */
} gd_periodicity_plan;

/* GD_ERR_INPUT on a non-positive period or row spacing. */
gd_status gd_periodicity_plan_make(size_t rows, size_t steady_begin, double dt_row_s,
                                   double mesh_period_s, size_t max_samples,
                                   gd_periodicity_plan *out, gd_error *err);
/* x_rows[q] holds signal gd_periodicity_signals()[q] at rows row0 .. rows - 1
 * (row0 <= plan->keep_begin), x_rows[q][i - row0] being row i; t_first_s
 * is the time of plan->first_row. scratch: GD_PERIODICITY_SIGNALS *
 * plan->samples doubles. Fails with GD_ERR_INPUT on a non-finite value. */
gd_status gd_periodicity_classify_rows(const gd_periodicity_plan *plan,
                                       const double *const x_rows[GD_PERIODICITY_SIGNALS],
                                       size_t row0, double t_first_s, double *scratch,
                                       gd_periodicity *out, gd_error *err);

/* A sentence for a person: "period-1 (spread 2.1e-07 of p2p)", or for a
 * transient "the transient has not died out by t_steady = 0.5 s ...".
 * Writes at most size bytes; returns buf. */
const char *gd_periodicity_describe(const gd_periodicity *p, char *buf, size_t size);

#endif
