/* gd_audit.c — the numerics audit of one case (definitions, formulas and
 * pass marks at the top of gd_audit.h): half step, RK4 against the adaptive
 * method, the energy balance over every step of the steady window,
 * periodicity; and audit.json.
 *
 * Deliberately not here: any file but audit.json, the report's wording, the
 * sensitivity study (gd_sensitivity.c). The extra solves write nothing.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_clock.h"
#include "gd_audit.h"
#include "gd_mesh_sum.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_atomic_file.h"
#include "gd_json.h"
#include "geardyn/solve.h"

#define PI 3.14159265358979323846

/* ---- comparisons ------------------------------------------------------- */

double gd_audit_rel_change(double a, double b, double level)
{
    const double den = fmax(fabs(a), GD_AUDIT_LEVEL_FLOOR * fabs(level));
    const double d = fabs(b - a);
    if (den > 0.0)
        return d / den;
    return d == 0.0 ? 0.0 : INFINITY;
}

void gd_audit_range_init(gd_audit_range *g)
{
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        g->lo[s] = INFINITY;
        g->hi[s] = -INFINITY;
    }
}

void gd_audit_range_add(gd_audit_range *g, const double *signal)
{
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        g->lo[s] = fmin(g->lo[s], signal[s]);
        g->hi[s] = fmax(g->hi[s], signal[s]);
    }
}

/* The range of r's steady rows, row by row as a stream adds them. */
static void response_range(const gd_response *r, gd_audit_range *g)
{
    gd_audit_range_init(g);
    for (size_t i = r->steady_begin; i < r->rows; i++)
        for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
            g->lo[s] = fmin(g->lo[s], r->signal[s][i]);
            g->hi[s] = fmax(g->hi[s], r->signal[s][i]);
        }
}

void gd_audit_compare_ranges(const gd_audit_range *base, const gd_audit_range *other,
                             double mark, gd_audit_compare *out)
{
    assert(base != NULL && other != NULL && out != NULL);
    out->max_rel_change = 0.0;
    out->worst = (gd_signal)0;
    out->mark = mark;
    /* The level of the rotations: the larger of the two (header). */
    double rot_level = 0.0;
    static const gd_signal rotations[2] = {GD_SIG_TH_P, GD_SIG_TH_G};
    for (int k = 0; k < 2; k++)
        rot_level = fmax(rot_level,
                         fmax(fabs(base->lo[rotations[k]]), fabs(base->hi[rotations[k]])));
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        const double lo = base->lo[s], hi = base->hi[s];
        const double olo = other->lo[s], ohi = other->hi[s];
        out->base_p2p[s] = hi - lo;
        out->other_p2p[s] = ohi - olo;
        const bool rotation = s == GD_SIG_TH_P || s == GD_SIG_TH_G;
        out->rel_change[s] = gd_audit_rel_change(hi - lo, ohi - olo,
                                                 rotation ? rot_level : fmax(fabs(lo), fabs(hi)));
        /* NaN must not hide: it fails every comparison, so test it first. */
        if (isnan(out->rel_change[s]) || out->rel_change[s] > out->max_rel_change) {
            out->max_rel_change = isnan(out->rel_change[s]) ? INFINITY : out->rel_change[s];
            out->worst = (gd_signal)s;
        }
    }
    out->pass = out->max_rel_change < mark;
}

void gd_audit_compare_responses(const gd_response *base, const gd_response *other, double mark,
                                gd_audit_compare *out)
{
    assert(base != NULL && other != NULL && out != NULL);
    gd_audit_range a, b;
    response_range(base, &a);
    response_range(other, &b);
    gd_audit_compare_ranges(&a, &b, mark, out);
}

/* ---- quadrature -------------------------------------------------------- */

/* Gregory's rule over samples handed over one at a time: the first three
 * and the last three samples and the running sum of those in between. The
 * interior is summed in sample order and the end terms added after it, so
 * that neither the array form nor a stream needs the last sample before
 * the others. */
typedef struct {
    double first[3], last[3];   /* last[0] the newest */
    double interior;            /* f[1] + ... + f[n-2], in order */
    size_t n;
} quad_acc;

static void quad_add(quad_acc *q, double f)
{
    /* The sample before f is interior unless it was f[0]. */
    if (q->n >= 2)
        q->interior += q->last[0];
    if (q->n < 3)
        q->first[q->n] = f;
    q->last[2] = q->last[1];
    q->last[1] = q->last[0];
    q->last[0] = f;
    q->n++;
}

static double quad_finish(const quad_acc *q, double h)
{
    if (q->n <= 1)
        return 0.0;
    /* The trapezoid, then Gregory's corrections at each end, which cancel
     * the h^2 and h^4 terms of the Euler–Maclaurin error with forward
     * (backward) differences: weights (-1/8, 1/6, -1/24) on the first
     * (last) three samples. They add up to 0, so the sum of the weights
     * stays n - 1. */
    double s = q->interior;
    s += 0.5 * (q->first[0] + q->last[0]);
    if (q->n >= 3) {
        s += -q->first[0] / 8.0 + q->first[1] / 6.0 - q->first[2] / 24.0;
        s += -q->last[0] / 8.0 + q->last[1] / 6.0 - q->last[2] / 24.0;
    }
    return h * s;
}

double gd_audit_quadrature(const double *f, size_t n, double h)
{
    assert(f != NULL && n >= 1);
    quad_acc q = {0};
    for (size_t i = 0; i < n; i++)
        quad_add(&q, f[i]);
    return quad_finish(&q, h);
}

/* ---- energy balance ---------------------------------------------------- */

/* dk/dt at time t (header: analytic where the model has a closed form). */
static double stiffness_rate(const gd_model *m, double t)
{
    const gd_stiffness *k = &m->stiffness;
    const double T = m->mesh_period_s, tau = t / T;
    switch (k->model) {
    case GD_STIFFNESS_HARMONIC:
        return -k->amplitude_N_per_m * (2.0 * PI / T) * sin(2.0 * PI * tau + k->phase_rad);
    case GD_STIFFNESS_ISO6336:
        return 0.0;
    default: {
        const double d = 1e-6;
        return (gd_stiffness_eval(k, tau + d) - gd_stiffness_eval(k, tau - d)) / (2.0 * d * T);
    }
    }
}

/* The energy balance's running state: caller storage, nothing allocated. */
typedef struct {
    const gd_model *m;
    double mass[GD_DOF], spring[GD_DOF], damper[GD_DOF], v[GD_DOF];
    quad_acc diss, param;
    /* With an excitation: its work -F_n e' (into W_param); with a
     * fluctuating torque: the fluctuation's A sin(W t) th_p' (into W_in). */
    quad_acc te, fluct;
    bool has_te, has_fluct;
    double e_max, th_p_max, th_g_max;    /* the scale's magnitudes (header) */
    double t_a, t_b, th_p_a, th_p_b, th_g_a, th_g_b, e_a, e_b;
    size_t rows;
} energy_acc;

static void energy_init(const gd_model *m, energy_acc *e)
{
    memset(e, 0, sizeof *e);
    e->m = m;
    gd_model_mass_diagonal(m, e->mass);
    const gd_body *b[2] = {&m->pinion, &m->gear};
    for (int j = 0; j < 2; j++) {
        e->spring[3 * j + 0] = b[j]->k_y_N_per_m;
        e->spring[3 * j + 1] = b[j]->k_z_N_per_m;
        e->spring[3 * j + 2] = 0.0;
        e->damper[3 * j + 0] = b[j]->c_y_N_s_per_m;
        e->damper[3 * j + 1] = b[j]->c_z_N_s_per_m;
        e->damper[3 * j + 2] = 0.0;
    }
    gd_model_mesh_direction(m, e->v);
    e->has_te = gd_model_has_excitation(m);
    e->has_fluct = m->torque_fluctuation_N_m != 0.0;
}

/* T + V of one row; x = delta - e the mesh's relative coordinate. */
static double stored_energy(const energy_acc *e, const double *signal, const double *velocity,
                            double x)
{
    double s = 0.0;
    for (int j = 0; j < GD_DOF; j++) {
        const double q = signal[GD_SIG_Y_P + j], u = velocity[j];
        s += 0.5 * (e->mass[j] * u * u + e->spring[j] * q * q);
    }
    return s + signal[GD_SIG_K] * gd_model_backlash_potential(x, e->m->backlash_half_m);
}

/* One steady row, in row order. */
static void energy_add(energy_acc *e, double t, const double *signal, const double *velocity)
{
    const gd_model *m = e->m;
    const double D = m->backlash_half_m;
    e->th_p_max = fmax(e->th_p_max, fabs(signal[GD_SIG_TH_P]));
    e->th_g_max = fmax(e->th_g_max, fabs(signal[GD_SIG_TH_G]));
    double diss = 0.0;
    for (int j = 0; j < GD_DOF; j++)
        diss += e->damper[j] * velocity[j] * velocity[j];
    double ddot = 0.0 + GD_MESH_DOT_ARRAY(e->v, velocity);
    /* The mesh works on x = delta - e (README, The model): its spring
     * stores k Phi(x), its damper takes c_m x'^2, and the excitation puts
     * in -F_n e' (d/dt k Phi(x) = k' Phi + k f(x) (delta' - e')). Without
     * one, e = e' = 0 and these are the bits of delta alone. */
    double te = 0.0, te_dot = 0.0;
    if (e->has_te)
        gd_model_excitation(m, t / m->mesh_period_s, &te, &te_dot);
    const double delta = signal[GD_SIG_DELTA] - te;
    ddot -= te_dot;
    if (m->damping_in_backlash || fabs(delta) > D)
        diss += m->c_m_N_s_per_m * ddot * ddot;
    quad_add(&e->diss, diss);
    quad_add(&e->param, stiffness_rate(m, t) * gd_model_backlash_potential(delta, D));
    if (e->has_te)
        quad_add(&e->te, -signal[GD_SIG_F_N] * te_dot);
    if (e->has_fluct)
        quad_add(&e->fluct, (gd_model_pinion_torque(m, t) - m->pinion.torque_N_m) *
                                velocity[GD_Q_THP]);
    const double E = stored_energy(e, signal, velocity, delta);
    e->e_max = fmax(e->e_max, E);
    if (e->rows == 0) {
        e->t_a = t;
        e->th_p_a = signal[GD_SIG_TH_P];
        e->th_g_a = signal[GD_SIG_TH_G];
        e->e_a = E;
    }
    e->t_b = t;
    e->th_p_b = signal[GD_SIG_TH_P];
    e->th_g_b = signal[GD_SIG_TH_G];
    e->e_b = E;
    e->rows++;
}

/* The balance from the rows added (h: their spacing). */
static void energy_finish(const energy_acc *e, double h, bool include_parametric,
                          gd_audit_energy *out)
{
    const gd_model *m = e->m;
    out->t_begin_s = e->t_a;
    out->t_end_s = e->t_b;
    out->rows = e->rows;
    out->dissipated_J = quad_finish(&e->diss, h);
    out->w_param_J = quad_finish(&e->param, h);
    if (e->has_te)
        out->w_param_J += quad_finish(&e->te, h);
    out->w_in_J = m->pinion.torque_N_m * (e->th_p_b - e->th_p_a)
                  - m->gear.torque_N_m * (e->th_g_b - e->th_g_a);
    if (e->has_fluct)
        out->w_in_J += quad_finish(&e->fluct, h);
    out->e_begin_J = e->e_a;
    out->e_end_J = e->e_b;
    out->delta_e_J = out->e_end_J - out->e_begin_J;
    out->parametric_included = include_parametric;
    const double w_param = include_parametric ? out->w_param_J : 0.0;
    out->residual_J = out->w_in_J + w_param - out->dissipated_J - out->delta_e_J;
    const double magnitude = e->e_max + fabs(m->pinion.torque_N_m) * e->th_p_max +
                             fabs(m->gear.torque_N_m) * e->th_g_max;
    out->scale_J = fmax(fmax(fabs(out->w_in_J) + fabs(out->w_param_J),
                             out->dissipated_J + fabs(out->delta_e_J)),
                        GD_AUDIT_ENERGY_FLOOR * magnitude);
    out->rel_residual = out->scale_J > 0.0 ? fabs(out->residual_J) / out->scale_J
                        : out->residual_J == 0.0 ? 0.0 : INFINITY;
    out->pass = out->rel_residual < GD_AUDIT_ENERGY_MARK;
}

gd_status gd_audit_energy_balance(const gd_model *m, const gd_response *r,
                                  bool include_parametric, gd_audit_energy *out, gd_error *err)
{
    assert(m != NULL && r != NULL && out != NULL);
    const double t0 = gd_clock_seconds();
    memset(out, 0, sizeof *out);
    if (r->velocity[0] == NULL)
        return gd_error_set(err, GD_ERR_INPUT,
                            "energy balance: the response holds no velocities (solve with "
                            "store_velocity)");
    if (r->steady_begin >= r->rows)
        return gd_error_set(err, GD_ERR_INPUT, "energy balance: the steady window is empty");
    energy_acc e;
    energy_init(m, &e);
    double signal[GD_SIGNAL_COUNT], velocity[GD_RESPONSE_VELOCITIES];
    for (size_t i = r->steady_begin; i < r->rows; i++) {
        for (int c = 0; c < GD_SIGNAL_COUNT; c++)
            signal[c] = r->signal[c][i];
        for (int j = 0; j < GD_RESPONSE_VELOCITIES; j++)
            velocity[j] = r->velocity[j][i];
        energy_add(&e, r->t_s[i], signal, velocity);
    }
    energy_finish(&e, r->dt_row_s, include_parametric, out);
    out->seconds = gd_clock_seconds() - t0;
    return GD_OK;
}

/* ---- the streamed solves ----------------------------------------------- */

/* What a sink keeps of one solve at the case's stride: the steady range;
 * optionally the rows the periodicity plan reads. */
typedef struct {
    size_t steady_begin;
    gd_audit_range range;
    size_t keep_begin, keep_rows;                /* periodicity rows [keep_begin, rows) */
    double *kept[GD_PERIODICITY_SIGNALS];        /* keep_rows each, or NULL */
    size_t first_row;
    double t_first_s;                            /* t of first_row as the solve gave it */
} audit_sink;

static gd_status sink_row(const gd_row *row, void *ctx, gd_error *err)
{
    (void)err;
    audit_sink *k = ctx;
    if (row->index >= k->steady_begin)
        gd_audit_range_add(&k->range, row->signal);
    if (k->kept[0] != NULL && row->index >= k->keep_begin) {
        const size_t i = row->index - k->keep_begin;
        assert(i < k->keep_rows);
        const gd_signal *which = gd_periodicity_signals();
        for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
            k->kept[q][i] = row->signal[which[q]];
        if (row->index == k->first_row)
            k->t_first_s = row->t_s;
    }
    return GD_OK;
}

/* The energy balance's solve takes every step of the case's grid (header,
 * check 3): a row at every step, of which those at the case's stride are
 * also handed on, renumbered, to the case-stride sink. */
typedef struct {
    audit_sink *base;        /* the case-stride rows go here; NULL: none */
    size_t stride;           /* the case's output_stride */
    size_t energy_begin;     /* first step of the window: the case's steady_begin * stride */
    energy_acc *energy;
} step_sink;

static gd_status step_row(const gd_row *row, void *ctx, gd_error *err)
{
    step_sink *s = ctx;
    if (row->index >= s->energy_begin)
        energy_add(s->energy, row->t_s, row->signal, row->velocity);
    if (s->base != NULL && row->index % s->stride == 0) {
        gd_row r = *row;
        r.index = row->index / s->stride;
        return sink_row(&r, s->base, err);
    }
    return GD_OK;
}

/* *v = m with a row at every step. A shallow copy: it shares m's owned
 * tables (stiffness, excitation), so it must never be finalised. The fixed
 * step's rows at m's stride are then the bits of a solve of m (the same
 * steps, gd_rk4.c and gd_rk4_batch.c count time in steps, not rows). */
static void every_step_model(const gd_model *m, gd_model *v)
{
    *v = *m;
    v->output_stride = 1;
    v->spec.output_stride = 1;
    v->rows_per_mesh_period = m->steps_per_mesh_period;
}

/* The every-step solve's sink for m, with k (may be NULL) to receive the
 * case-stride rows and e, set up, to receive the window's steps. */
static gd_status step_sink_init(const gd_model *m, audit_sink *k, energy_acc *e,
                                step_sink *s, gd_error *err)
{
    gd_solve_layout layout;
    gd_status st = gd_solve_layout_of(m, &layout, err);
    if (st != GD_OK)
        return st;
    if (layout.steady_begin >= layout.rows)
        return gd_error_set(err, GD_ERR_INPUT, "energy balance: the steady window is empty");
    energy_init(m, e);
    s->base = k;
    s->stride = (size_t)m->output_stride;
    s->energy_begin = layout.steady_begin * s->stride;
    s->energy = e;
    return GD_OK;
}

/* Solves v through k; *layout is v's. */
static gd_status solve_into(const gd_model *v, audit_sink *k, gd_solve_stats *stats,
                            gd_error *err)
{
    return gd_solve_stream(v, NULL, sink_row, k, stats, err);
}

/* Resolves m's spec with a different method or grid and solves it for its
 * steady range (and steps). */
static gd_status solve_variant(const gd_model *m, gd_case_spec *spec, gd_audit_range *range,
                               gd_solve_stats *stats, int *steps_per_period, gd_error *err)
{
    gd_model v;
    gd_status st = gd_model_resolve(spec, &v, err);
    if (st != GD_OK)
        return st;
    /* The same row times, or the comparison is meaningless. */
    assert(fabs(v.dt_s * v.output_stride - m->dt_s * m->output_stride)
           <= 1e-12 * m->dt_s * m->output_stride);
    gd_solve_layout layout;
    st = gd_solve_layout_of(&v, &layout, err);
    audit_sink k = {0};
    k.steady_begin = layout.steady_begin;
    gd_audit_range_init(&k.range);
    if (st == GD_OK)
        st = solve_into(&v, &k, stats, err);
    *range = k.range;
    if (steps_per_period != NULL)
        *steps_per_period = v.steps_per_mesh_period;
    gd_model_fini(&v);
    return st;
}

static gd_status half_step(const gd_model *m, const gd_audit_range *base, gd_audit_compare *out,
                           gd_error *err)
{
    const double t0 = gd_clock_seconds();
    gd_case_spec spec = m->spec;
    if (m->method == GD_METHOD_ADAPTIVE) {
        /* The same grid, tolerances tightened as a halved RK4 step is
         * (gd_audit.h, check 2). */
        spec.method = GD_METHOD_ADAPTIVE;
        spec.rtol = m->rtol / 16.0;
        spec.atol = m->atol / 16.0;
        spec.steps_per_mesh_period = m->steps_per_mesh_period;
        spec.output_stride = m->output_stride;
    } else {
        spec.method = GD_METHOD_RK4;
        spec.steps_per_mesh_period = 2 * m->steps_per_mesh_period;
        spec.output_stride = 2 * m->output_stride;
    }
    gd_audit_range other;
    gd_solve_stats stats = {0};
    int n2 = 0;
    gd_status st = solve_variant(m, &spec, &other, &stats, &n2, err);
    if (st != GD_OK)
        return st;
    gd_audit_compare_ranges(base, &other, GD_AUDIT_HALF_STEP_MARK, out);
    out->steps_per_mesh_period[0] = m->steps_per_mesh_period;
    out->steps_per_mesh_period[1] = n2;
    out->steps = stats.steps;
    out->rejected_steps = stats.rejected_steps;
    out->seconds = gd_clock_seconds() - t0;
    return GD_OK;
}

static gd_status adaptive(const gd_model *m, const gd_audit_range *base, gd_audit_compare *out,
                          gd_error *err)
{
    const double t0 = gd_clock_seconds();
    gd_case_spec spec = m->spec;
    /* The other method: never a solve compared with itself. */
    spec.method = m->method == GD_METHOD_ADAPTIVE ? GD_METHOD_RK4 : GD_METHOD_ADAPTIVE;
    spec.rtol = m->rtol;
    spec.atol = m->atol;
    /* The base's grid, so that the rows fall at the same instants. */
    spec.steps_per_mesh_period = m->steps_per_mesh_period;
    spec.output_stride = m->output_stride;
    gd_audit_range other;
    gd_solve_stats stats = {0};
    gd_status st = solve_variant(m, &spec, &other, &stats, NULL, err);
    if (st != GD_OK)
        return st;
    gd_audit_compare_ranges(base, &other, GD_AUDIT_ADAPTIVE_MARK, out);
    out->steps_per_mesh_period[0] = m->steps_per_mesh_period;
    out->steps_per_mesh_period[1] = m->steps_per_mesh_period;
    out->steps = stats.steps;
    out->rejected_steps = stats.rejected_steps;
    out->seconds = gd_clock_seconds() - t0;
    return GD_OK;
}

/* The base solved again with its own method at every step of its grid,
 * streamed into the energy balance (nothing kept). */
static gd_status energy_solve(const gd_model *m, gd_audit_energy *out, gd_error *err)
{
    const double t0 = gd_clock_seconds();
    energy_acc e;
    step_sink s;
    gd_status st = step_sink_init(m, NULL, &e, &s, err);
    if (st != GD_OK)
        return st;
    gd_model v;
    every_step_model(m, &v);
    gd_solve_stats stats = {0};
    st = gd_solve_stream(&v, NULL, step_row, &s, &stats, err);
    if (st != GD_OK)
        return st;
    energy_finish(&e, m->dt_s, true, out);
    out->seconds = gd_clock_seconds() - t0;
    return GD_OK;
}

static void result_begin(const gd_model *m, gd_audit_result *out)
{
    memset(out, 0, sizeof *out);
    snprintf(out->id, sizeof out->id, "%s", m->spec.id);
    out->other_method = m->method == GD_METHOD_ADAPTIVE ? GD_METHOD_RK4 : GD_METHOD_ADAPTIVE;
    out->adaptive_rtol = m->rtol;
    out->adaptive_atol = m->atol;
    /* Cheap (one stiffness resolve) and not a solve: a failure to resolve
     * leaves the checks out of audit.json rather than failing the audit. */
    if (gd_audit_pe_check(m, &out->pe, NULL) != GD_OK)
        out->pe.present = false;
}

static void result_end(gd_audit_result *out, gd_status st, double t0)
{
    out->periodicity_pass = st == GD_OK && out->periodicity.cls == GD_PERIODIC;
    out->pass = st == GD_OK && out->half_step.pass && out->adaptive.pass && out->energy.pass &&
                out->periodicity_pass;
    out->seconds = gd_clock_seconds() - t0;
}

gd_status gd_audit_case(const gd_model *m, const gd_response *base, gd_audit_result *out,
                        gd_error *err)
{
    assert(m != NULL && base != NULL && out != NULL);
    const double t0 = gd_clock_seconds();
    result_begin(m, out);
    gd_audit_range range;
    response_range(base, &range);
    gd_status st = half_step(m, &range, &out->half_step, err);
    if (st == GD_OK)
        st = adaptive(m, &range, &out->adaptive, err);
    if (st == GD_OK) {
        /* A base with velocities at every step is the energy solve's
         * rows; else the case is solved again at every step, streamed. */
        if (base->velocity[0] != NULL && m->output_stride == 1)
            st = gd_audit_energy_balance(m, base, true, &out->energy, err);
        else
            st = energy_solve(m, &out->energy, err);
    }
    if (st == GD_OK) {
        const size_t ns = gd_periodicity_scratch_size(base, m->mesh_period_s);
        double *scratch = malloc((ns + 1) * sizeof *scratch);
        if (scratch == NULL)
            return gd_error_set(err, GD_ERR_NOMEM, "audit: out of memory for %zu doubles", ns);
        st = gd_periodicity_classify(base, m->mesh_period_s, scratch, &out->periodicity, err);
        free(scratch);
    }
    result_end(out, st, t0);
    return st;
}

/* One streamed audit in its phases (gd_audit_case_stream, and the group
 * of gd_audit_cases_stream that solves the RK4 solves of several cases in
 * the batched lanes): begin (the periodicity plan, the kept rows, the
 * energy balance set up), the energy solve into k, the half-step solve,
 * then finish (the comparisons, the adaptive solve, the periodicity). */
typedef struct {
    const gd_model *m;
    gd_audit_result *out;
    double t0;
    gd_solve_layout layout;
    gd_periodicity_plan plan;
    audit_sink k;
    double *block;
    size_t kept;
    energy_acc e;
    gd_model every;          /* m at every step (every_step_model: never finalised) */
    step_sink steps;         /* the energy solve's sink: e, and k at m's stride */
    double t_energy0;
} stream_job;

static gd_status stream_begin(const gd_model *m, gd_audit_result *out, stream_job *j,
                              gd_error *err)
{
    memset(j, 0, sizeof *j);
    j->m = m;
    j->out = out;
    j->t0 = gd_clock_seconds();
    result_begin(m, out);
    gd_solve_layout *layout = &j->layout;
    gd_status st = gd_solve_layout_of(m, layout, err);
    if (st != GD_OK)
        return st;
    /* The periodicity's rows: the plan of the case's own analysis (its
     * trailing spectrum_periods mesh periods and the sample after them),
     * so that the audit classifies what summary.json does. */
    const size_t mp = m->spec.spectrum_periods > 0 ? (size_t)m->spec.spectrum_periods : 0;
    gd_periodicity_plan *plan = &j->plan;
    st = gd_periodicity_plan_make(layout->rows, layout->steady_begin, layout->dt_row_s,
                                  m->mesh_period_s, mp > 0 ? mp + 1 : 0, plan, err);
    if (st != GD_OK)
        return st;
    audit_sink *k = &j->k;
    gd_audit_range_init(&k->range);
    k->keep_begin = plan->keep_begin < layout->rows ? plan->keep_begin : layout->rows;
    k->keep_rows = layout->rows - k->keep_begin;
    k->first_row = plan->first_row;
    k->t_first_s = (double)plan->first_row * plan->dt_row_s;
    /* Checked before the product: a library caller is not bounded by the
     * command line's size checks. */
    if (k->keep_rows + plan->samples >= SIZE_MAX / sizeof(double) / GD_PERIODICITY_SIGNALS)
        return gd_error_set(err, GD_ERR_NOMEM, "audit: %zu rows do not fit in memory",
                            k->keep_rows);
    j->kept = GD_PERIODICITY_SIGNALS * k->keep_rows;
    const size_t ns = GD_PERIODICITY_SIGNALS * plan->samples;
    j->block = malloc((j->kept + ns + 1) * sizeof *j->block);
    if (j->block == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "audit: out of memory for %zu rows",
                            k->keep_rows);
    for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
        k->kept[q] = j->block + (size_t)q * k->keep_rows;
    out->held_rows = k->keep_rows;
    out->held_bytes = (j->kept + ns + 1) * sizeof *j->block;
    /* The energy solve's set-up, as energy_solve. Its steps at m's stride
     * are the rows of a solve of m (every_step_model), so the same solve
     * gives k the base's range and kept rows; not so for the adaptive
     * method, whose steps depend on where rows are (solve.h: reached
     * exactly), so its base rows are a solve of m of their own
     * (stream_base_solve). */
    j->t_energy0 = gd_clock_seconds();
    k->steady_begin = layout->steady_begin;
    st = step_sink_init(m, m->method == GD_METHOD_ADAPTIVE ? NULL : k, &j->e, &j->steps, err);
    if (st != GD_OK)
        return st;
    every_step_model(m, &j->every);
    return GD_OK;
}

/* The base rows of an adaptive case (stream_begin): m solved into k. */
static gd_status stream_base_solve(stream_job *j, gd_error *err)
{
    if (j->steps.base != NULL)
        return GD_OK;
    gd_solve_stats stats = {0};
    const gd_status st = solve_into(j->m, &j->k, &stats, err);
    j->t_energy0 = gd_clock_seconds();
    return st;
}

/* After the energy solve (status st): the balance, as energy_solve. */
static gd_status stream_energy_done(stream_job *j, gd_status st)
{
    if (st != GD_OK)
        return st;
    energy_finish(&j->e, j->m->dt_s, true, &j->out->energy);
    j->out->energy.seconds = gd_clock_seconds() - j->t_energy0;
    return GD_OK;
}

/* The rest after the energy solve and, when half_done, the half-step check
 * (else it is run here); frees the job. */
static gd_status stream_finish(stream_job *j, gd_status st, bool half_done, gd_error *err)
{
    const gd_model *m = j->m;
    gd_audit_result *out = j->out;
    const gd_audit_range base = j->k.range;
    if (st == GD_OK && !half_done)
        st = half_step(m, &base, &out->half_step, err);
    if (st == GD_OK)
        st = adaptive(m, &base, &out->adaptive, err);
    if (st == GD_OK) {
        const double *x[GD_PERIODICITY_SIGNALS];
        for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
            x[q] = j->k.kept[q];
        st = gd_periodicity_classify_rows(&j->plan, x, j->k.keep_begin, j->k.t_first_s,
                                          j->block + j->kept, &out->periodicity, err);
    }
    free(j->block);
    j->block = NULL;
    result_end(out, st, j->t0);
    return st;
}

gd_status gd_audit_case_stream(const gd_model *m, gd_audit_result *out, gd_error *err)
{
    assert(m != NULL && out != NULL);
    stream_job j;
    gd_status st = stream_begin(m, out, &j, err);
    if (st != GD_OK) {
        free(j.block);
        /* As before the phases: a failed set-up of the energy solve still
         * ends the result (its time); one before it does not. */
        if (j.k.kept[0] != NULL)
            result_end(out, st, j.t0);
        return st;
    }
    gd_solve_stats stats = {0};
    st = stream_base_solve(&j, err);
    if (st == GD_OK)
        st = gd_solve_stream(&j.every, NULL, step_row, &j.steps, &stats, err);
    st = stream_energy_done(&j, st);
    return stream_finish(&j, st, false, err);
}

/* ---- the energy solve taken from the caller's solve (gd_audit.h) ------ */

struct gd_audit_early {
    stream_job j;            /* begun: its every-step sink fed by the caller */
    gd_audit_result res;     /* result_begin's part, copied out when audited */
    size_t rows_fed;         /* every-step rows the sink took */
};

gd_audit_early *gd_audit_early_begin(const gd_model *m)
{
    assert(m != NULL);
    /* Only where the every-step solve's rows at m's stride are a solve of
     * m (fixed-step RK4, stream_begin), in the lanes the caller solves in. */
    if (m->method != GD_METHOD_RK4 || !gd_rk4_batch_supports(m))
        return NULL;
    gd_audit_early *a = calloc(1, sizeof *a);
    if (a == NULL)
        return NULL;
    gd_error e;
    gd_error_init(&e);
    /* A set-up that fails is left to the audit, which meets it again and
     * reports it where it did. */
    if (stream_begin(m, &a->res, &a->j, &e) != GD_OK) {
        free(a->j.block);
        free(a);
        return NULL;
    }
    return a;
}

const gd_model *gd_audit_early_model(const gd_audit_early *a)
{
    assert(a != NULL);
    return &a->j.every;
}

gd_status gd_audit_early_row(const gd_row *row, void *ctx, gd_error *err)
{
    gd_audit_early *a = ctx;
    a->rows_fed++;
    return step_row(row, &a->j.steps, err);
}

size_t gd_audit_early_held_bytes(const gd_audit_early *a)
{
    return a != NULL ? sizeof *a + a->res.held_bytes : 0;
}

void gd_audit_early_free(gd_audit_early *a)
{
    if (a == NULL)
        return;
    free(a->j.block);
    free(a);
}

/* The half-step check's variant of an RK4 case (as half_step resolves
 * it), its sink and the check's start time. */
typedef struct {
    gd_model v;
    bool resolved;
    audit_sink k;
    double t0;
} half_job;

static gd_status half_begin(const gd_model *m, half_job *h, gd_error *err)
{
    memset(h, 0, sizeof *h);
    h->t0 = gd_clock_seconds();
    gd_case_spec spec = m->spec;
    spec.method = GD_METHOD_RK4;
    spec.steps_per_mesh_period = 2 * m->steps_per_mesh_period;
    spec.output_stride = 2 * m->output_stride;
    gd_status st = gd_model_resolve(&spec, &h->v, err);
    if (st != GD_OK)
        return st;
    h->resolved = true;
    assert(fabs(h->v.dt_s * h->v.output_stride - m->dt_s * m->output_stride)
           <= 1e-12 * m->dt_s * m->output_stride);
    gd_solve_layout layout;
    st = gd_solve_layout_of(&h->v, &layout, err);
    h->k.steady_begin = layout.steady_begin;
    gd_audit_range_init(&h->k.range);
    return st;
}

/* After the half-step solve (status st, stats): the comparison, as
 * half_step. */
static gd_status half_done(const gd_model *m, half_job *h, gd_status st,
                           const gd_solve_stats *stats, const gd_audit_range *base,
                           gd_audit_compare *out)
{
    if (st != GD_OK)
        return st;
    gd_audit_compare_ranges(base, &h->k.range, GD_AUDIT_HALF_STEP_MARK, out);
    out->steps_per_mesh_period[0] = m->steps_per_mesh_period;
    out->steps_per_mesh_period[1] = h->v.steps_per_mesh_period;
    out->steps = stats->steps;
    out->rejected_steps = stats->rejected_steps;
    out->seconds = gd_clock_seconds() - h->t0;
    return GD_OK;
}

/* gd_audit_cases_stream's limit on a group (the pipeline's,
 * GD_PIPELINE_GROUP_MAX: the study audits its cases in the same groups). */
#define GROUP_MAX 16

gd_status gd_audit_cases_stream(const gd_model *const *models, size_t count, int lanes,
                                gd_audit_result *out, gd_status *st, gd_error *err)
{
    return gd_audit_cases_stream_early(models, NULL, count, lanes, out, st, err);
}

gd_status gd_audit_cases_stream_early(const gd_model *const *models,
                                      gd_audit_early *const *early, size_t count, int lanes,
                                      gd_audit_result *out, gd_status *st, gd_error *err)
{
    assert(count <= GROUP_MAX);
    stream_job *j = calloc(GROUP_MAX, sizeof *j);
    half_job *h = calloc(GROUP_MAX, sizeof *h);
    if (j == NULL || h == NULL) {
        free(j);
        free(h);
        for (size_t i = 0; i < count; i++)
            st[i] = gd_audit_case_stream(models[i], &out[i], &err[i]);
        return GD_OK;
    }
    gd_batch_case bc[2 * GROUP_MAX];
    size_t who[2 * GROUP_MAX], nb = 0;
    bool batched[GROUP_MAX] = {false};
    gd_status es[GROUP_MAX], hs[GROUP_MAX];
    size_t can = 0;
    for (size_t i = 0; i < count; i++)
        can += gd_rk4_batch_supports(models[i]);
    for (size_t i = 0; i < count; i++) {
        gd_audit_early *a = early != NULL ? early[i] : NULL;
        if (a != NULL) {
            /* Its energy solve is done: every step of m's grid went through
             * a's sink (the rows a solve of a->j.every hands over). The job
             * moves here, with its rows; the result begun in a is out[i]. */
            assert(a->j.m == models[i] && a->rows_fed == a->j.every.n_steps + 1);
            j[i] = a->j;
            a->j.block = NULL;
            out[i] = a->res;
            j[i].out = &out[i];
            j[i].steps.base = &j[i].k;
            j[i].steps.energy = &j[i].e;
            batched[i] = true;
            es[i] = GD_OK;
        } else if (lanes == 1 || can < 2 || !gd_rk4_batch_supports(models[i])) {
            st[i] = gd_audit_case_stream(models[i], &out[i], &err[i]);
            continue;
        } else {
            st[i] = stream_begin(models[i], &out[i], &j[i], &err[i]);
            if (st[i] != GD_OK) {
                free(j[i].block);
                if (j[i].k.kept[0] != NULL)
                    result_end(&out[i], st[i], j[i].t0);
                continue;
            }
            batched[i] = true;
            /* The energy solve at every step; its rows at the case's stride
             * feed the base's range and kept rows (stream_begin). */
            assert(gd_rk4_batch_supports(&j[i].every));   /* as models[i]: stride 1 divides */
            bc[nb] = (gd_batch_case){.model = &j[i].every, .sink = step_row, .ctx = &j[i].steps};
            who[nb++] = i;
        }
        /* A variant that does not resolve (or that the lanes refuse) is
         * left to stream_finish, whose half_step resolves and solves it
         * after the energy solve, so that its error comes where it came. */
        gd_error herr;
        gd_error_init(&herr);
        if (half_begin(models[i], &h[i], &herr) == GD_OK && gd_rk4_batch_supports(&h[i].v)) {
            bc[nb] = (gd_batch_case){.model = &h[i].v, .sink = sink_row, .ctx = &h[i].k};
            who[nb++] = GROUP_MAX + i;
        }
    }
    gd_error berr;
    gd_error_init(&berr);
    const gd_status bst = nb > 0 ? gd_solve_batch(bc, nb, lanes == 0 ? GD_BATCH_LANES_DEFAULT
                                                                    : lanes, &berr)
                                 : GD_OK;
    gd_solve_stats hstats[GROUP_MAX];
    bool hsolved[GROUP_MAX] = {false};
    for (size_t b = 0; b < nb; b++) {
        const size_t w = who[b];
        const gd_status s1 = bst != GD_OK ? bst : bc[b].status;
        gd_error *e1 = bst != GD_OK ? &berr : &bc[b].err;
        if (w < GROUP_MAX) {
            es[w] = s1;
            if (s1 != GD_OK)
                err[w] = *e1;
        } else {
            const size_t i = w - GROUP_MAX;
            hs[i] = s1;
            hstats[i] = bc[b].stats;
            hsolved[i] = true;
            if (s1 != GD_OK && es[i] == GD_OK)
                err[i] = *e1;
        }
    }
    for (size_t i = 0; i < count; i++) {
        if (!batched[i])
            continue;
        gd_status s = stream_energy_done(&j[i], es[i]);
        bool done = false;
        if (s == GD_OK && hsolved[i]) {
            s = half_done(models[i], &h[i], hs[i], &hstats[i], &j[i].k.range,
                          &out[i].half_step);
            done = true;
        }
        /* not batched (its variant did not resolve, or the lanes refuse
         * it): half_step as gd_audit_case_stream runs it */
        st[i] = stream_finish(&j[i], s, done, &err[i]);
    }
    for (size_t i = 0; i < count; i++)
        if (h[i].resolved)
            gd_model_fini(&h[i].v);
    free(j);
    free(h);
    return GD_OK;
}

/* ---- audit.json -------------------------------------------------------- */

/* Non-finite numbers are written as null (the format documents it:
 * gd_audit.h), through gd_json_add_number. */

static cJSON *compare_json(const gd_audit_compare *c)
{
    cJSON *o = cJSON_CreateObject(), *sig = cJSON_CreateObject();
    bool ok = gd_json_add(o, "signals", sig);
    ok = ok && gd_json_add_number(o, "max_rel_change", c->max_rel_change);
    ok = ok && gd_json_add(o, "worst", cJSON_CreateString(gd_signal_name(c->worst)));
    cJSON *n = ok ? cJSON_CreateArray() : NULL;   /* after a failure: added nowhere, a leak */
    ok = ok && gd_json_add(o, "steps_per_mesh_period", n);
    for (int i = 0; ok && i < 2; i++)
        ok = gd_json_append(n, cJSON_CreateNumber(c->steps_per_mesh_period[i]));
    ok = ok && gd_json_add_number(o, "steps", (double)c->steps);
    ok = ok && gd_json_add_number(o, "rejected_steps", (double)c->rejected_steps);
    for (int s = 0; ok && s < GD_SIGNAL_COUNT; s++) {
        cJSON *e = cJSON_CreateObject();
        ok = gd_json_add(sig, gd_signal_name((gd_signal)s), e);
        ok = ok && gd_json_add_number(e, "base_p2p", c->base_p2p[s]);
        ok = ok && gd_json_add_number(e, "other_p2p", c->other_p2p[s]);
        ok = ok && gd_json_add_number(e, "rel_change", c->rel_change[s]);
    }
    ok = ok && gd_json_add(o, "mark", cJSON_CreateNumber(c->mark));
    ok = ok && gd_json_add(o, "pass", cJSON_CreateBool(c->pass));
    return gd_json_finish(o, ok);
}

static cJSON *energy_json(const gd_audit_energy *e)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add_number(o, "t_begin_s", e->t_begin_s);
    ok = ok && gd_json_add_number(o, "t_end_s", e->t_end_s);
    ok = ok && gd_json_add_number(o, "rows", (double)e->rows);
    ok = ok && gd_json_add(o, "quadrature", cJSON_CreateString("gregory-4"));
    ok = ok && gd_json_add_number(o, "W_in_J", e->w_in_J);
    ok = ok && gd_json_add_number(o, "W_param_J", e->w_param_J);
    ok = ok && gd_json_add_number(o, "D_J", e->dissipated_J);
    ok = ok && gd_json_add_number(o, "Delta_E_J", e->delta_e_J);
    ok = ok && gd_json_add_number(o, "E_begin_J", e->e_begin_J);
    ok = ok && gd_json_add_number(o, "E_end_J", e->e_end_J);
    ok = ok && gd_json_add_number(o, "residual_J", e->residual_J);
    ok = ok && gd_json_add_number(o, "scale_J", e->scale_J);
    ok = ok && gd_json_add_number(o, "rel_residual", e->rel_residual);
    ok = ok && gd_json_add(o, "mark", cJSON_CreateNumber(GD_AUDIT_ENERGY_MARK));
    ok = ok && gd_json_add(o, "pass", cJSON_CreateBool(e->pass));
    return gd_json_finish(o, ok);
}

static cJSON *case_json(const gd_audit_result *r)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add(o, "id", cJSON_CreateString(r->id));
    ok = ok && gd_json_add(o, "pass", cJSON_CreateBool(r->pass));
    ok = ok && gd_json_add(o, "half_step", compare_json(&r->half_step));
    cJSON *ad = compare_json(&r->adaptive);
    ok = gd_json_add(o, "adaptive", ad) && ok;
    ok = ok && gd_json_add(ad, "method",
                           cJSON_CreateString(gd_solve_method_name(r->other_method)));
    ok = ok && gd_json_add_number(ad, "rtol", r->adaptive_rtol);
    ok = ok && gd_json_add_number(ad, "atol", r->adaptive_atol);
    ok = ok && gd_json_add(o, "energy", energy_json(&r->energy));
    cJSON *p = ok ? cJSON_CreateObject() : NULL;
    ok = ok && gd_json_add(o, "periodicity", p);
    ok = ok && gd_json_add(p, "class", cJSON_CreateString(r->periodicity.class_name));
    ok = ok && gd_json_add_number(p, "n", r->periodicity.n);
    ok = ok && gd_json_add_number(p, "spread", r->periodicity.spread);
    ok = ok && gd_json_add(p, "pass", cJSON_CreateBool(r->periodicity_pass));
    return gd_json_finish(o, ok);
}

static cJSON *marks_json(void)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add(o, "half_step", cJSON_CreateNumber(GD_AUDIT_HALF_STEP_MARK));
    ok = ok && gd_json_add(o, "adaptive", cJSON_CreateNumber(GD_AUDIT_ADAPTIVE_MARK));
    ok = ok && gd_json_add(o, "energy", cJSON_CreateNumber(GD_AUDIT_ENERGY_MARK));
    ok = ok && gd_json_add(o, "periodicity", cJSON_CreateString("period-n"));
    ok = ok &&
         gd_json_add(o, "half_step_basis",
                     cJSON_CreateString("RK4 is order 4: the change from h to h/2 is 15/16 of the "
                                        "error at h; the figures must be good to 1e-3"));
    ok = ok &&
         gd_json_add(o, "adaptive_basis",
                     cJSON_CreateString("an independent method (rk8pd, rtol 1e-8) agreeing with "
                                        "RK4 to 1e-3 in every steady p2p"));
    ok = ok &&
         gd_json_add(o, "energy_basis",
                     cJSON_CreateString("W_in + W_param - D - Delta E, integrated over every "
                                        "step of the steady window, within 1e-3 of the energy "
                                        "flow max(|W_in| + |W_param|, D + |Delta E|)"));
    ok = ok &&
         gd_json_add(o, "periodicity_basis",
                     cJSON_CreateString("the steady window repeats after n mesh periods to 1e-3 "
                                        "of each signal's p2p (gd_periodicity.h)"));
    return gd_json_finish(o, ok);
}

cJSON *gd_audit_json(const gd_audit_result *results, size_t n)
{
    assert(results != NULL || n == 0);
    cJSON *o = cJSON_CreateObject();
    cJSON *cases = cJSON_CreateArray();
    bool ok = gd_json_add(o, "cases", cases);
    for (size_t i = 0; ok && i < n; i++) {
        cJSON *c = case_json(&results[i]);
        ok = gd_json_append(cases, c);
    }
    ok = ok && gd_json_add(o, "pass_marks", marks_json());
    /* Model checks: of the model and integrator, not of a case (the same
     * on every run). A check that cannot be solved is left out. */
    cJSON *checks = cJSON_CreateArray();
    ok = ok && gd_json_add(o, "model_checks", checks);
    gd_audit_sdof sdof;
    if (ok && gd_audit_sdof_check(&sdof, NULL) == GD_OK)
        ok = gd_json_append(checks, gd_audit_sdof_json(&sdof));
    for (size_t i = 0; ok && i < n; i++) {
        if (!results[i].pe.present)
            continue;
        ok = gd_json_append(checks, gd_audit_pe_iso_json(results[i].id, &results[i].pe));
        ok = ok && gd_json_append(checks, gd_audit_pe_slices_json(results[i].id, &results[i].pe));
    }
    return gd_json_finish(o, ok);
}

gd_status gd_audit_write_json(const char *dir, const gd_audit_result *results, size_t n,
                              gd_error *err)
{
    assert(dir != NULL);
    char path[GD_ATOMIC_PATH_MAX];
    int len = snprintf(path, sizeof path, "%s/audit.json", dir);
    if (len < 0 || (size_t)len >= sizeof path)
        return gd_error_set(err, GD_ERR_IO, "%s/audit.json: path too long", dir);
    cJSON *o = gd_audit_json(results, n);
    gd_status st = gd_json_write_file(path, o, err);
    cJSON_Delete(o);
    return st;
}
