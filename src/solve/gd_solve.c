/* gd_solve.c — runs a resolved model through an integrator into a
 * gd_response (gd_solve.h), or row by row into a sink (gd_solve_stream): the
 * hot RK4 of gd_rk4.c, or the generic path of gd_ode.c (classical RK4, or
 * GSL's rk8pd advanced to each row time exactly with
 * gsl_odeiv2_evolve_apply), with the shared divergence check at every
 * stored row. The in-memory solve is the streamed one with a sink that
 * stores each row, so both give the same bits.
 *
 * Deliberately not here: the equations (gd_model.c, gd_rk4.c), statistics
 * of the response (gd_summary.c), files (gd_output.c).
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_clock.h"
#include "geardyn/solve.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "gd_mesh_sum.h"
#include "gd_model_rhs.h"
#include "gd_ode.h"
#include "gd_rk4.h"

/* The adaptive method's stepper: Prince–Dormand 8(7), the most accurate
 * explicit pair GSL offers, so that it is a strong reference for RK4. */
#define ADAPTIVE_STEPPER GD_ODE_RK8PD

const char *gd_solve_method_name(gd_method method)
{
    return gd_ode_method_name(method == GD_METHOD_RK4 ? GD_ODE_RK4 : ADAPTIVE_STEPPER);
}

/* gd_model_rhs with the mesh direction taken once per solve (it depends
 * on the helix angle alone): the same bits, without a sin and a cos per
 * call, which were a sixth of the adaptive method's time on the paper's
 * pair (gd_model_rhs.h). The rows and the step hook take delta along the
 * same v, the sum gd_model_delta forms, and F_y, F_z with its cos and
 * sin of the helix angle (v[y_p], v[z_p]). */
typedef struct {
    const gd_model *m;
    double v[GD_DOF];
} generic_rhs_ctx;

static int generic_rhs(double t, const double *y, double *dydt, void *params)
{
    const generic_rhs_ctx *c = params;
    return gd_model_rhs_along(c->m, c->v, t, y, dydt);
}

/* delta (or delta') along v: gd_model_delta's sum, in its order. */
static double delta_along(const double v[GD_DOF], const double *state)
{
    return 0.0 + GD_MESH_DOT_ARRAY(v, state);
}

/* A row from the generic model functions (the hot path has its own). */
static void make_row(const generic_rhs_ctx *rc, size_t index, double t, const double *y,
                     gd_row *row)
{
    const gd_model *m = rc->m;
    const double tau = t / m->mesh_period_s;
    const double k = gd_stiffness_eval(&m->stiffness, tau);
    double e = 0.0, e_dot = 0.0;
    if (gd_model_has_excitation(m))
        gd_model_excitation(m, tau, &e, &e_dot);
    const double delta = delta_along(rc->v, y);
    const double fn = gd_model_mesh_force(m, k, delta - e, delta_along(rc->v, y + GD_DOF) - e_dot);
    row->te_m = e;
    row->index = index;
    row->t_s = t;
    for (int i = 0; i < GD_DOF; i++)
        row->signal[GD_SIG_Y_P + i] = y[i];
    row->signal[GD_SIG_DELTA] = delta;
    row->signal[GD_SIG_K] = k;
    row->signal[GD_SIG_F_N] = fn;
    row->signal[GD_SIG_F_Y] = rc->v[GD_Q_YP] * fn;   /* cos(beta) */
    row->signal[GD_SIG_F_Z] = rc->v[GD_Q_ZP] * fn;   /* sin(beta) */
    row->velocity = y + GD_DOF;
}

/* The generic path's per-step hook: the steady window's contact from every
 * accepted step, as gd_rk4.c adds it (x = delta - e at each step's end). */
typedef struct {
    const generic_rhs_ctx *rc;
    gd_contact_time *contact;
    double t_prev, x_prev, t_from;
} step_watch;

static double relative_x(const generic_rhs_ctx *rc, double t, const double *y)
{
    double e = 0.0, e_dot = 0.0;
    gd_model_excitation(rc->m, t / rc->m->mesh_period_s, &e, &e_dot);
    return delta_along(rc->v, y) - e;
}

static void watch_step(double t, const double *y, void *ctx)
{
    step_watch *w = ctx;
    const double x = relative_x(w->rc, t, y);
    if (w->t_prev >= w->t_from)
        gd_contact_time_add(w->contact, w->rc->m->backlash_half_m, w->x_prev, x, t - w->t_prev);
    w->t_prev = t;
    w->x_prev = x;
}

static gd_status integrate_generic(const gd_model *m, size_t rows, gd_row_sink_fn sink,
                                   void *ctx, gd_solve_stats *stats, gd_error *err)
{
    const gd_ode_method method = m->method == GD_METHOD_RK4 ? GD_ODE_RK4 : ADAPTIVE_STEPPER;
    /* The rhs only reads the model through params. */
    generic_rhs_ctx rc = {m, {0.0}};
    gd_model_mesh_direction(m, rc.v);
    const gd_ode_system sys = {generic_rhs, GD_STATE_DIM, &rc};
    gd_ode_driver *d = gd_ode_driver_alloc(&sys, method, m->dt_s, err);
    if (d == NULL)
        return err != NULL ? err->status : GD_ERR_NOMEM;
    gd_status st = GD_OK;
    if (gd_ode_method_is_adaptive(method)) {
        st = gd_ode_driver_set_tolerances(d, m->rtol, m->atol, err);
        /* A guard against a step size collapsing, not a real limit: the
         * adaptive method needs far fewer steps than RK4 on smooth parts. */
        gd_ode_driver_set_max_steps(d, 100 * (unsigned long)m->n_steps + 100000UL);
    }
    const size_t stride = (size_t)m->output_stride;
    const double bound = gd_rk4_divergence_bound(m);
    double y[GD_STATE_DIM];
    for (int i = 0; i < GD_STATE_DIM; i++)
        y[i] = m->initial_state[i];
    double t = 0.0;
    memset(&stats->contact, 0, sizeof stats->contact);
    const size_t s0 = gd_solve_steady_step(m);
    stats->contact.t_begin_s = (double)s0 * m->dt_s;
    step_watch watch = {&rc, &stats->contact, 0.0, relative_x(&rc, 0.0, y),
                        stats->contact.t_begin_s - 1e-6 * m->dt_s};
    gd_ode_driver_set_step_hook(d, watch_step, &watch);
    gd_row row;
    /* The divergence check before the sink, as in gd_rk4.c. */
    if (st == GD_OK && !gd_rk4_state_ok(m, bound, y))
        st = gd_rk4_diverged(m, t, y, bound, err);
    if (st == GD_OK) {
        make_row(&rc, 0, t, y, &row);
        st = sink(&row, ctx, err);
    }
    for (size_t r = 1; st == GD_OK && r < rows; r++) {
        const double t1 = (double)(r * stride) * m->dt_s;
        if (method == GD_ODE_RK4) {
            st = gd_ode_driver_apply_fixed(d, &t, (unsigned long)stride, y, err);
            if (st == GD_OK)
                t = t1;   /* the hot path's row time, not t + stride dt rounded */
        } else {
            st = gd_ode_driver_apply(d, &t, t1, y, err);
        }
        if (st != GD_OK)
            break;
        if (!gd_rk4_state_ok(m, bound, y)) {
            st = gd_rk4_diverged(m, t, y, bound, err);
            break;
        }
        /* The hook saw the step end before t was set to the row time. */
        watch.t_prev = t;
        make_row(&rc, r, t, y, &row);
        st = sink(&row, ctx, err);
    }
    stats->contact.valid = st == GD_OK;
    gd_ode_stats ode;
    gd_ode_driver_stats(d, &ode);
    stats->steps = ode.steps;
    stats->rejected_steps = ode.rejected_steps;
    stats->rhs_calls = ode.rhs_calls;
    gd_ode_driver_free(d);
    return st;
}

gd_status gd_solve_layout_of(const gd_model *m, gd_solve_layout *out, gd_error *err)
{
    assert(m != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    if (m->output_stride <= 0 || m->n_steps == 0
        || m->n_steps % (size_t)m->output_stride != 0 || !(m->dt_s > 0.0))
        return gd_error_set(err, GD_ERR_INPUT,
                            "solve: %zu steps of dt = %g s with a row every %d steps: the "
                            "step count must be a positive multiple of the stride",
                            m->n_steps, m->dt_s, m->output_stride);
    const size_t stride = (size_t)m->output_stride;
    out->rows = m->n_steps / stride + 1;
    out->dt_row_s = (double)stride * m->dt_s;
    /* Row times are i dt_row up to round-off: allow a millionth of a row so
     * that t_steady = 0.5 s picks the row at 0.5 s, not the one after. The
     * times are those both integrators give their rows. */
    const double t_begin = m->t_steady_s - 1e-6 * out->dt_row_s;
    size_t b = 0;
    while (b < out->rows && (double)(b * stride) * m->dt_s < t_begin)
        b++;
    out->steady_begin = b;
    return GD_OK;
}

/* The integration of either path into sink; stats filled. */
static gd_status integrate(const gd_model *m, bool hot, const gd_solve_layout *layout,
                           gd_row_sink_fn sink, void *ctx, gd_solve_stats *stats,
                           gd_error *err)
{
    stats->layout = *layout;
    const double t0 = gd_clock_seconds();
    gd_status st;
    if (hot && m->method == GD_METHOD_RK4) {
        st = gd_rk4_integrate(m, layout->rows, sink, ctx, &stats->contact, err);
        if (st == GD_OK) {
            stats->steps = (unsigned long)m->n_steps;
            stats->rhs_calls = 4 * (unsigned long)m->n_steps;
            stats->rejected_steps = 0;
        }
    } else {
        st = integrate_generic(m, layout->rows, sink, ctx, stats, err);
    }
    stats->solve_seconds = gd_clock_seconds() - t0;
    return st;
}

/* The in-memory sink: row index into the response's columns. */
static gd_status store_row(const gd_row *row, void *ctx, gd_error *err)
{
    (void)err;
    gd_response *r = ctx;
    const size_t i = row->index;
    r->t_s[i] = row->t_s;
    for (int c = 0; c < GD_SIGNAL_COUNT; c++)
        r->signal[c][i] = row->signal[c];
    if (r->velocity[0] != NULL)
        for (int c = 0; c < GD_RESPONSE_VELOCITIES; c++)
            r->velocity[c][i] = row->velocity[c];
    return GD_OK;
}

static gd_status solve(const gd_model *m, bool hot, bool velocities, gd_response *out,
                       gd_error *err)
{
    assert(m != NULL && out != NULL);
    memset(out, 0, sizeof *out);   /* empty unless we succeed */
    gd_solve_layout layout;
    gd_status st = gd_solve_layout_of(m, &layout, err);
    if (st != GD_OK)
        return st;
    st = gd_response_init_ex(out, layout.rows, velocities, err);
    if (st != GD_OK)
        return st;
    out->dt_row_s = layout.dt_row_s;

    gd_solve_stats stats = {0};
    st = integrate(m, hot, &layout, store_row, out, &stats, err);
    if (st != GD_OK) {
        gd_response_fini(out);
        return st;
    }
    out->steps = stats.steps;
    out->rejected_steps = stats.rejected_steps;
    out->rhs_calls = stats.rhs_calls;
    out->solve_seconds = stats.solve_seconds;
    out->contact = stats.contact;
    /* From the stored times (the same as the layout's: both integrators
     * put row i at (i stride) dt). */
    const double t_begin = m->t_steady_s - 1e-6 * out->dt_row_s;
    size_t b = 0;
    while (b < out->rows && out->t_s[b] < t_begin)
        b++;
    out->steady_begin = b;
    return GD_OK;
}

gd_status gd_solve_stream(const gd_model *m, const gd_solve_options *opt, gd_row_sink_fn sink,
                          void *ctx, gd_solve_stats *stats, gd_error *err)
{
    assert(m != NULL && sink != NULL && stats != NULL);
    memset(stats, 0, sizeof *stats);
    gd_solve_layout layout;
    gd_status st = gd_solve_layout_of(m, &layout, err);
    if (st != GD_OK)
        return st;
    return integrate(m, opt == NULL || !opt->generic, &layout, sink, ctx, stats, err);
}

void gd_solve_options_default(gd_solve_options *opt)
{
    assert(opt != NULL);
    memset(opt, 0, sizeof *opt);
}

gd_status gd_solve(const gd_model *m, gd_response *out, gd_error *err)
{
    return solve(m, true, false, out, err);
}

gd_status gd_solve_ex(const gd_model *m, const gd_solve_options *opt, gd_response *out,
                      gd_error *err)
{
    assert(opt != NULL);
    return solve(m, !opt->generic, opt->store_velocity, out, err);
}

gd_status gd_solve_generic(const gd_model *m, gd_response *out, gd_error *err)
{
    return solve(m, false, false, out, err);
}
