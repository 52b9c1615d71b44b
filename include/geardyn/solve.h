/* geardyn/solve.h — integrates a resolved model over [0, t_end] into a
 * gd_response: fixed-step RK4 (the paper's method, specialised for the pair
 * in gd_rk4.c) or the adaptive embedded method (GSL's rk8pd through
 * gd_ode.c), by m->method.
 *
 * Rows are stored every m->output_stride steps of dt (for the adaptive
 * method: at the same instants, reached exactly), so both methods give the
 * same row times t_i = i output_stride dt, i = 0 .. n_steps / output_stride.
 * Divergence (NaN, Inf, |displacement| or |R theta| beyond
 * gd_rk4_divergence_bound) fails with GD_ERR_DIVERGED and a message naming
 * t and the state.
 */
#ifndef GEARDYN_SOLVE_H
#define GEARDYN_SOLVE_H

#include <stdbool.h>

#include "geardyn/export.h"
#include "geardyn/model.h"
#include "geardyn/response.h"
#include "geardyn/status.h"

/* On success *out owns memory (gd_response_fini); on failure it is empty
 * (zeroed). Fills rows, t_s, the signals, dt_row_s, steady_begin (the first
 * row with t >= t_steady), the statistics and solve_seconds (wall time of
 * the integration, CLOCK_MONOTONIC). */
GD_API gd_status gd_solve(const gd_model *m, gd_response *out, gd_error *err);

/* What gd_solve_ex may do beyond gd_solve. Zero-initialised (or
 * gd_solve_options_default) it is gd_solve. */
typedef struct {
    bool store_velocity;   /* also fill out->velocity[] at every row (gd_response.h) */
    bool generic;          /* the generic path, as gd_solve_generic */
} gd_solve_options;

/* Sets *opt to the options of gd_solve (everything false). */
GD_API void gd_solve_options_default(gd_solve_options *opt);

/* gd_solve with options; same contract. The velocities cost 6 more columns
 * of memory and six stores per row; the integration itself is unchanged. */
GD_API gd_status gd_solve_ex(const gd_model *m, const gd_solve_options *opt, gd_response *out,
                             gd_error *err);

/* The same through the generic path only: gd_model_rhs driven by gd_ode.c
 * (its classical RK4 for GD_METHOD_RK4). Slower; it is what the hot path
 * is tested and benchmarked against. Same contract as gd_solve. */
GD_API gd_status gd_solve_generic(const gd_model *m, gd_response *out, gd_error *err);

/* The integrator's name for params.json: "rk4" or the adaptive stepper,
 * "rk8pd". A static string. */
GD_API const char *gd_solve_method_name(gd_method method);

#endif
