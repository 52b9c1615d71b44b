/* geardyn/solve.h — integrates a resolved model over [0, t_end] into a
 * gd_response: fixed-step RK4 (the paper's method, specialised for the pair
 * in gd_rk4.c) or the adaptive embedded method (GSL's rk8pd through
 * gd_ode.c), by m->method.
 *
 * Every integration step of the steady window also goes into the solve's
 * contact (gd_contact_time, geardyn/response.h): the time shares of the
 * clearance and the back flanks and the impacts, from the steps, not the
 * rows.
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
#include <stddef.h>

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

/* ---- Streaming: rows handed to a callback as they are computed. ---- */

/* The row layout of a solve, known before it runs: rows, their spacing and
 * the first steady row, as gd_solve fills them into a gd_response. Row i
 * is at t_i = (i output_stride) dt. */
typedef struct {
    size_t rows;           /* n_steps / output_stride + 1 */
    double dt_row_s;       /* output_stride dt */
    size_t steady_begin;   /* first row with t >= t_steady (a millionth of a row of slack) */
} gd_solve_layout;

/* Fills *out from m; GD_ERR_INPUT when the step count is not a positive
 * multiple of the stride (as gd_solve fails). Allocates nothing. */
GD_API gd_status gd_solve_layout_of(const gd_model *m, gd_solve_layout *out, gd_error *err);

/* One stored row: its time, the eleven signals of response.csv in contract
 * order, the excitation e(t) (0 without one; response.csv's te_m column is
 * written from t by the model), and q' (6 values in q's order,
 * gd_response.h). Valid only during the callback. */
typedef struct {
    size_t index;                      /* 0 .. layout.rows - 1 */
    double t_s;
    double signal[GD_SIGNAL_COUNT];
    double te_m;
    const double *velocity;            /* [GD_RESPONSE_VELOCITIES] */
} gd_row;

/* Called once per stored row, in row order, after the row passed the
 * divergence check. A status other than GD_OK stops the solve, which then
 * returns that status (the sink's own message kept in err). */
typedef gd_status (*gd_row_sink_fn)(const gd_row *row, void *ctx, gd_error *err);

/* What a streamed solve did (the statistics of a gd_response). */
typedef struct {
    gd_solve_layout layout;
    unsigned long steps, rejected_steps, rhs_calls;
    double solve_seconds;              /* wall time of the integration, sink included */
    gd_contact_time contact;           /* the steady window's contact, from every step
                                          (valid only on success) */
} gd_solve_stats;

/* gd_solve_ex without the response: every row goes to sink(row, ctx, err)
 * as soon as it is computed, so memory does not grow with t_end. opt may
 * be NULL (gd_solve's options; store_velocity is irrelevant: velocity is
 * always passed). The rows are the bits gd_solve would store. On a
 * divergence no row past the last good one reaches the sink, and the
 * solve fails as gd_solve does. *stats is filled in any case (rows handed
 * over: stats->layout.rows only on success). */
GD_API gd_status gd_solve_stream(const gd_model *m, const gd_solve_options *opt,
                                 gd_row_sink_fn sink, void *ctx, gd_solve_stats *stats,
                                 gd_error *err);

/* The first step of the steady window: the smallest n with n dt >= t_steady
 * (a millionth of a step of slack, as the rows have). */
GD_API size_t gd_solve_steady_step(const gd_model *m);

/* Adds one step from x0 to x1 (x = delta - e, linear in between) of length
 * h to *c: the time with |x| <= D and with x < -D, and the impacts (x rising
 * through +D, falling through -D). What every solve does per steady step;
 * public for tests and for other integrators. */
GD_API void gd_contact_time_step(gd_contact_time *c, double D, double x0, double x1, double h);
/* ---- Batched RK4: many independent cases at once, one SIMD lane each. ---- */

/* True when gd_solve_batch can take m: fixed-step RK4 with the stage
 * table of the hot path (dt = T_m / steps_per_mesh_period, which every
 * resolved model has), with or without a transmission-error excitation
 * and a fluctuating torque. A case it refuses (the adaptive method, a step
 * changed by hand) is solved by gd_solve_stream instead. */
GD_API bool gd_rk4_batch_supports(const gd_model *m);

/* One case of a batch: the model and where its rows go (in), what
 * happened (out: status, err and stats as gd_solve_stream gives them;
 * stats.solve_seconds is the wall time from the case's first step to its
 * last row, while other lanes ran beside it). */
typedef struct {
    const gd_model *model;
    gd_row_sink_fn sink;
    void *ctx;
    gd_status status;
    gd_error err;
    gd_solve_stats stats;
} gd_batch_case;

/* Lane widths gd_solve_batch takes: 1 (the scalar lane loop), 2, 4, 8.
 * GD_BATCH_LANES_DEFAULT: four doubles, one AVX2 register. */
#define GD_BATCH_LANES_DEFAULT 4

/* Solves cases[0 .. count-1] (each gd_rk4_batch_supports) with `lanes`
 * lanes (0: the default) of the batched RK4 on this thread: up to `lanes`
 * cases step together, each with its own step, stiffness table, backlash
 * and stride, and a lane that finishes takes the next case. Each case's
 * rows reach its own sink in row order as they are computed (nothing is
 * buffered: memory is a stage table per lane), bit for bit the rows and
 * stats.contact of gd_solve_stream; a case whose sink fails or that
 * diverges stops alone.
 * Returns GD_OK when every case was attempted (then see each status),
 * GD_ERR_INPUT for an unsupported case or lane width (nothing run), or
 * GD_ERR_NOMEM. */
GD_API gd_status gd_solve_batch(gd_batch_case *cases, size_t count, int lanes, gd_error *err);

/* Where gd_solve_batch_fed takes its cases from. next(ctx) is asked
 * whenever a lane is free: the next case (model and sink filled; the
 * engine fills status, err and stats as gd_solve_batch does), or NULL when
 * the feed has none now (a chain waiting for its running case); it is
 * asked again at the next stored row of any lane, and after every done.
 * done(c, ctx) (may be NULL) is called as soon as case c is finished (its
 * status, err and stats final, its lane already free), so that the feed
 * can build c's successor, say from the end state its sink saw. The case
 * handed over must stay valid (and is not touched by the feed's owner)
 * until its done; it may then be reused for the next case. The callbacks
 * run on the calling thread, between steps. */
typedef struct {
    gd_batch_case *(*next)(void *ctx);
    void (*done)(gd_batch_case *c, void *ctx);
    void *ctx;
} gd_batch_feed;

/* gd_solve_batch with the cases taken from *feed as lanes free up: up to
 * `lanes` (0: the default) at once, each the bits of gd_solve_stream as
 * in gd_solve_batch. Returns once every lane is empty and next gives
 * NULL; a case gd_rk4_batch_supports refuses fails alone (GD_ERR_INPUT,
 * its err naming it, done called). Returns GD_OK (then see each case's
 * status), GD_ERR_INPUT for a bad lane width or GD_ERR_NOMEM for the
 * lanes' block (nothing asked of the feed either way). Nothing is
 * allocated per step; a case's stage table is allocated when it takes a
 * lane and freed when it leaves it. */
GD_API gd_status gd_solve_batch_fed(const gd_batch_feed *feed, int lanes, gd_error *err);

/* The integrator's name for params.json: "rk4" or the adaptive stepper,
 * "rk8pd". A static string. */
GD_API const char *gd_solve_method_name(gd_method method);

#endif
