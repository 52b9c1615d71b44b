/* geardyn/sweep.h — speed sweeps with continuation: the [sweep NAME]
 * sections of a case file (gd_sweep_spec, geardyn/casefile.h) solved point
 * by point, each point continued from the state the previous one ended in,
 * up and down, and written to OUT/<NAME>/ (README.md, "Output files",
 * Sweep folders): sweep.csv, orders.csv, poincare.csv, jumps.json,
 * params.json, summary.json and the response.csv of the save_points.
 *
 * Each point: the base case with the swept key set to the point's value,
 * resolved at its own speed (the step from the modal analysis, as a case),
 * started from the last state (q, q') of the previous point, or from the
 * static equilibrium for the first point of a direction; settle_periods
 * mesh periods discarded, then record_periods recorded. Not here: figures,
 * the report, printing (progress goes through the callback only).
 */
#ifndef GEARDYN_SWEEP_H
#define GEARDYN_SWEEP_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/casefile.h"
#include "geardyn/export.h"
#include "geardyn/model.h"
#include "geardyn/status.h"

/* Mesh orders of orders.csv: 0.5, 1, ..., 8. */
#define GD_SWEEP_ORDERS 16
/* settle_periods = auto is capped at this many mesh periods. */
#define GD_SWEEP_SETTLE_CAP 2000
/* Up and down differ (a jump interval) where their delta p2p differ by more
 * than this fraction of the larger. */
#define GD_SWEEP_JUMP_THRESHOLD 0.05
/* A point is settled when the two halves of its recorded periods agree:
 * their delta means and their delta p2p differ by at most this fraction
 * of the larger p2p. */
#define GD_SWEEP_SETTLED_TOL 0.02
/* Mesh-coupled modes (the resonances of jumps.json): mesh strain share at
 * least this (gd_resonance.h defines the share). */
#define GD_SWEEP_MESH_SHARE_MIN 0.1

/* One solved point. */
typedef struct {
    double swept_value;                    /* in the key's case-file unit */
    double pinion_speed_rpm, mesh_frequency_Hz;
    double delta_rms_m, delta_p2p_m, delta_min_m;
    double F_n_max_N, F_n_min_N, dynamic_factor;
    double contact_loss_time_fraction, backside_time_fraction;
    char periodicity[24];                  /* gd_periodicity's class name */
    double order_m[GD_SWEEP_ORDERS];       /* |delta| at mesh order (i + 1) / 2 */
    bool settled;
    int settle_periods;                    /* used at this point */
    int rows_per_mesh_period;
    double start_state[GD_STATE_DIM];      /* the state the integration started from */
    double record_state[GD_STATE_DIM];     /* at the first recorded row */
    double end_state[GD_STATE_DIM];        /* at the last row */
} gd_sweep_point;

/* The swept values of s in ascending order into values[s->points]. */
GD_API void gd_sweep_values(const gd_sweep_spec *s, double *values);

/* Resolves the model of every point of s (nothing solved): GD_ERR_INPUT
 * (or the resolve's status) when one does not resolve, err reading
 * "FILE:LINE: sweep 'NAME': KEY = VALUE: why", LINE the [sweep NAME]
 * header's. What `geardyn run` checks before anything is solved. */
GD_API gd_status gd_sweep_check(const gd_sweep_spec *s, gd_error *err);

/* Solves one direction (GD_SWEEP_UP: ascending values, GD_SWEEP_DOWN:
 * descending) of s into points[s->points], in sweep order, and, when
 * poincare is not NULL, the Poincare samples (delta, delta') of every
 * recorded period into poincare[2 (k record_periods + p) + {0, 1}].
 * save_dir not NULL: the response.csv of the save_points into
 * save_dir/<up|down>-<index>/. progress(k, user) after point k (may be
 * NULL). Fails on a point that does not resolve or diverges, err naming
 * the sweep, the direction and the value. */
GD_API gd_status gd_sweep_solve_branch(const gd_sweep_spec *s, gd_sweep_direction dir,
                                       gd_sweep_point *points, double *poincare,
                                       const char *save_dir,
                                       void (*progress)(size_t k, void *user), void *user,
                                       gd_error *err);

/* What the progress callback is told. */
typedef enum {
    GD_SWEEP_POINT,      /* a point was solved */
    GD_SWEEP_WROTE,      /* the folder of sweep `sweep` was written */
    GD_SWEEP_FAILED      /* sweep `sweep` failed: message */
} gd_sweep_event_kind;

typedef struct {
    gd_sweep_event_kind kind;
    const char *sweep;
    const char *direction;     /* "up" or "down" (POINT) */
    size_t index, count;       /* the point within its direction, and the points */
    double swept_value, pinion_speed_rpm;
    size_t done, total;        /* points solved in the whole run so far, and in all */
    double elapsed_s;          /* wall time since the run started */
    const char *message;       /* FAILED */
} gd_sweep_event;

/* Never called by two threads at once. */
typedef void (*gd_sweep_progress_fn)(const gd_sweep_event *ev, void *user);

typedef struct {
    size_t sweeps, failed;
    size_t points;             /* solved */
    double wall_s;
} gd_sweep_outcome;

/* Runs every sweep of list into out_dir/<name>/, the directions of all
 * sweeps shared by `jobs` threads (<= 1: the calling thread), each thread
 * stepping the directions it holds together in the lanes of the batched
 * RK4 (at most GD_BATCH_LANES of them, read as gd_study_options_default
 * reads it; 1, or one direction a thread: the scalar loop); the files are
 * the same bytes whatever jobs and the lanes are. A GD_BATCH_LANES other
 * than unset, empty, 0, 1, 2, 4 or 8 fails with GD_ERR_INPUT before
 * anything is solved. A sweep that fails is told through progress
 * (FAILED) and counted; its folder is left as it was. Returns GD_OK when
 * every sweep was written, else the first failure's status (err its
 * message). *out is filled on every return. */
GD_API gd_status gd_sweep_run_all(const gd_case_list *list, int jobs, const char *out_dir,
                                  gd_sweep_progress_fn progress, void *user,
                                  gd_sweep_outcome *out, gd_error *err);

#endif
