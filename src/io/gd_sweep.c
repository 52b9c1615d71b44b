/* gd_sweep.c — one direction of a [sweep NAME] solved point by point with
 * continuation (geardyn/sweep.h): each point's model resolved at its value,
 * started from the previous point's last state, its rows reduced as they
 * are computed (gd_solve_stream, or a lane of the batched RK4) to the
 * figures of sweep.csv, the mesh
 * orders of orders.csv, the Poincare samples and the settled check.
 *
 * Why the state carries over as it is: the coordinates are vibratory
 * (README, The model: theta is measured from the nominal rigid rotation),
 * so at a new speed the same q, q' are the same elastic state on a new
 * nominal rotation. Each point lasts a whole number of mesh periods, so it
 * ends at mesh phase 0, where the next begins (t = 0).
 *
 * settle_periods = auto: the slowest decay exp(-zeta_i omega_i t) of the
 * damped linearised pair (the eigenvalues lambda of gd_step.h with the mesh
 * closed at k_mean: zeta_i omega_i = -Re lambda), ln(10^3) / min(-Re lambda)
 * of time (0.1 % of a linear transient left; README, case-file reference,
 * [sweep NAME]), in whole mesh periods rounded
 * up, at most GD_SWEEP_SETTLE_CAP. Eigenvalues below 1e-6 of the largest
 * modulus (the rigid rotation) and undamped ones (-Re lambda <= 1e-9
 * |lambda|) are left out.
 *
 * A direction is a state machine (begin point k, solve it, end it, begin
 * k + 1), so that the directions a thread holds can step together in the
 * lanes of the batched RK4 (gd_solve_batch_fed): each lane solves a point
 * of its own direction, and a direction's next point takes a lane as soon
 * as its last one is done (gd_sweep_solve_pool). The batched RK4 gives the
 * rows of gd_solve_stream bit for bit, so the points and files do not
 * depend on it.
 *
 * Memory: per point in flight, the periodicity's rows of the recorded
 * window and the model's stiffness table (freed after the point); the sink
 * itself does not allocate. Not here: the threads and the sweep's files
 * (gd_sweep_output.c).
 */
#include "geardyn/sweep.h"

#include <assert.h>
#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_atomic_file.h"
#include "gd_mesh_sum.h"
#include "gd_output.h"
#include "gd_periodicity.h"
#include "gd_rating_output.h"
#include "gd_step.h"
#include "gd_sweep_impl.h"
#include "gd_sweep_size.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"

static const double two_pi = 6.28318530717958647692;

void gd_sweep_values(const gd_sweep_spec *s, double *values)
{
    const int n = s->points;
    for (int i = 0; i < n; i++) {
        const double f = (double)i / (double)(n - 1);
        if (s->spacing == GD_SWEEP_LOG)
            values[i] = exp(log(s->from) + f * (log(s->to) - log(s->from)));
        else
            values[i] = s->from + f * (s->to - s->from);
    }
    values[0] = s->from;        /* the ends exactly as written */
    values[n - 1] = s->to;
}

/* ---- the row sink ---------------------------------------------------- */

typedef struct {
    size_t steady_begin, rows, R;          /* R rows per mesh period */
    size_t P, half;                        /* recorded periods, and the first half's */
    gd_summary_acc acc;
    double v[GD_DOF];                      /* d(delta)/dq */
    /* orders: sums of delta e^{-i 2 pi (m / 2) j / R}, m = 1..16 */
    const double *cos2R, *sin2R;           /* [2R]: angle 2 pi q / (2R) */
    double re[GD_SWEEP_ORDERS], im[GD_SWEEP_ORDERS];
    size_t q[GD_SWEEP_ORDERS];             /* the next row's table index of each order */
    size_t n_orders;                       /* samples summed: P R */
    /* halves: delta min, max, sum */
    double lo[2], hi[2], sum[2];
    size_t cnt[2];
    /* periodicity rows from keep_begin */
    size_t keep_begin;
    double *keep[GD_PERIODICITY_SIGNALS];
    const gd_signal *psig;
    double *poincare;                      /* [2 P] or NULL */
    gd_output_csv *csv;                    /* a save point's response.csv, or NULL */
    gd_sweep_point *pt;
} point_sink;

static gd_status sink_row(const gd_row *row, void *ctx, gd_error *err)
{
    point_sink *k = ctx;
    const size_t i = row->index;
    if (k->csv != NULL) {
        gd_status st = gd_output_csv_row(k->csv, i, row->t_s, row->signal, err);
        if (st != GD_OK)
            return st;
    }
    if (i == 0)
        for (int c = 0; c < GD_DOF; c++) {
            k->pt->start_state[c] = row->signal[GD_SIG_Y_P + c];
            k->pt->start_state[GD_DOF + c] = row->velocity[c];
        }
    if (i == k->steady_begin)
        for (int c = 0; c < GD_DOF; c++) {
            k->pt->record_state[c] = row->signal[GD_SIG_Y_P + c];
            k->pt->record_state[GD_DOF + c] = row->velocity[c];
        }
    if (i + 1 == k->rows)
        for (int c = 0; c < GD_DOF; c++) {
            k->pt->end_state[c] = row->signal[GD_SIG_Y_P + c];
            k->pt->end_state[GD_DOF + c] = row->velocity[c];
        }
    if (i >= k->keep_begin)
        for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
            k->keep[q][i - k->keep_begin] = row->signal[k->psig[q]];
    if (i < k->steady_begin)
        return GD_OK;
    gd_summary_acc_add(&k->acc, row->signal);
    const size_t j = i - k->steady_begin;   /* 0 .. P R */
    if (j >= k->P * k->R)
        return GD_OK;                        /* the closing row: not in a whole period */
    const double d = row->signal[GD_SIG_DELTA];
    /* q[m] = ((m + 1) j) mod 2R, carried from row to row (j rises by one
     * a row): the table index without a division per order. */
    const size_t two_r = 2 * k->R;
    for (size_t m = 0; m < GD_SWEEP_ORDERS; m++) {
        const size_t q = k->q[m];
        k->re[m] += d * k->cos2R[q];
        k->im[m] -= d * k->sin2R[q];
        size_t next = q + m + 1;
        while (next >= two_r)
            next -= two_r;
        k->q[m] = next;
    }
    k->n_orders++;
    const int h = j < k->half * k->R ? 0 : 1;
    if (k->cnt[h] == 0 || d < k->lo[h])
        k->lo[h] = d;
    if (k->cnt[h] == 0 || d > k->hi[h])
        k->hi[h] = d;
    k->sum[h] += d;
    k->cnt[h]++;
    if (j % k->R == 0 && k->poincare != NULL) {
        const size_t p = j / k->R;
        const double dd = 0.0 + GD_MESH_DOT_ARRAY(k->v, row->velocity);
        k->poincare[2 * p] = d;
        k->poincare[2 * p + 1] = dd;
    }
    return GD_OK;
}

/* ---- one point ------------------------------------------------------- */

/* The settling periods of m (see the file comment). */
static gd_status auto_settle(const gd_model *m, int *periods, gd_error *err)
{
    double complex lambda[GD_STATE_DIM];
    gd_status st = gd_step_eigenvalues(m, m->stiffness.mean_N_per_m, m->c_m_N_s_per_m, lambda,
                                       err);
    if (st != GD_OK)
        return st;
    double big = 0.0;
    for (int i = 0; i < GD_STATE_DIM; i++)
        if (cabs(lambda[i]) > big)
            big = cabs(lambda[i]);
    double slow = INFINITY;
    for (int i = 0; i < GD_STATE_DIM; i++) {
        const double a = cabs(lambda[i]), decay = -creal(lambda[i]);
        if (a > 1e-6 * big && decay > 1e-9 * a && decay < slow)
            slow = decay;
    }
    const double p = isfinite(slow) ? ceil(log(1e3) / slow / m->mesh_period_s - 1e-9)
                                    : (double)GD_SWEEP_SETTLE_CAP;
    *periods = p > GD_SWEEP_SETTLE_CAP ? GD_SWEEP_SETTLE_CAP : (p < 0.0 ? 0 : (int)p);
    return GD_OK;
}

/* The model of the point: the base with key = value, times for settle +
 * record whole mesh periods, the automatic output grid. */
static gd_status point_model(const gd_sweep_spec *s, double value, gd_model *m, int *settle,
                             gd_error *err)
{
    gd_case_spec spec = s->base;
    char text[64];
    snprintf(text, sizeof text, "%.17g", value);
    gd_status st = gd_casefile_apply_override(&spec, s->key, text, err);
    if (st != GD_OK)
        return st;
    spec.output_stride = 0;
    spec.start = GD_START_STATIC;
    spec.omit_response = false;
    /* A first resolve for the mesh period and the modes, over the recorded
     * periods alone; then the final one with the settling in front. */
    const double T_guess = 60.0 / (spec.pinion_speed_rpm * (double)spec.teeth.pinion.teeth);
    spec.t_steady_s = 0.0;
    spec.t_end_s = (double)s->record_periods * T_guess;
    st = gd_model_resolve(&spec, m, err);
    if (st != GD_OK)
        return st;
    int S = s->settle_periods;
    if (S < 0)
        st = auto_settle(m, &S, err);
    const double T = m->mesh_period_s;
    gd_model_fini(m);
    if (st != GD_OK)
        return st;
    spec.t_steady_s = (double)S * T;
    spec.t_end_s = (double)(S + s->record_periods) * T;
    st = gd_model_resolve(&spec, m, err);
    if (st != GD_OK)
        return st;
    *settle = S;
    return GD_OK;
}

typedef struct {
    double *keep;             /* GD_PERIODICITY_SIGNALS blocks of keep_cap */
    size_t keep_cap;
    double *scratch;
    size_t scratch_cap;
    double *table;            /* cos, sin of 2 pi q / (2R): 4R */
    size_t table_cap;
} branch_buffers;

static gd_status grow(double **p, size_t *cap, size_t n, gd_error *err)
{
    if (n <= *cap)
        return GD_OK;
    if (n > SIZE_MAX / sizeof(double))
        return gd_error_set(err, GD_ERR_NOMEM, "sweep: %zu values do not fit in memory", n);
    double *q = realloc(*p, n * sizeof *q);
    if (q == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "sweep: out of memory for %zu values", n);
    *p = q;
    *cap = n;
    return GD_OK;
}

/* Every point's model resolved and, with z, added to the sweep's cost
 * (gd_sweep_size.h: the steps and bytes the command line checks). */
gd_status gd_sweep_check_size(const gd_sweep_spec *s, gd_sweep_size *z, gd_error *err)
{
    assert(s != NULL);
    const size_t n = (size_t)s->points;
    double *values = malloc(n * sizeof *values);
    if (values == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "sweep '%s': out of memory", s->name);
    gd_sweep_values(s, values);
    if (z != NULL)
        gd_sweep_size_init(s, values, z);
    gd_status st = GD_OK;
    for (size_t i = 0; i < n && st == GD_OK; i++) {
        gd_model m;
        int settle;
        gd_error e;
        gd_error_init(&e);
        st = point_model(s, values[i], &m, &settle, &e);
        if (st == GD_OK) {
            st = gd_rating_output_check(&m, &e);   /* [rating]: rating.csv rates every point */
            if (z != NULL)
                gd_sweep_size_add_point(values, i, &m, settle, z);
            gd_model_fini(&m);
        }
        if (st != GD_OK)
            gd_error_set(err, st, "%s:%d: sweep '%s': %s = %.15g: %s", s->base.source_path,
                         s->line, s->name, s->key, values[i], e.message);
    }
    free(values);
    return st;
}

/* ---- a direction as a state machine ------------------------------------
 *
 * A direction is a chain: begin point k (its model, its sink, the file of
 * a save point), solve it (alone on gd_solve_stream, or in a lane of the
 * batched RK4 beside other chains' points), end point k (the file
 * committed, the figures of the point, the state carried over), begin
 * point k + 1. Everything a point needs in flight lives in its chain, so
 * several chains of one thread can be in flight at once. */

typedef struct {
    gd_sweep_branch_job *job;
    size_t n, k;               /* points; the point in flight or next */
    double *values;            /* [n] ascending */
    branch_buffers b;
    double state[GD_STATE_DIM];
    double current;            /* the value of point k (for the message) */
    bool live;                 /* opened and not closed */
    bool running;              /* point k is in a lane */
    /* point k in flight */
    gd_model m;                /* resolved at the point's value (owns its tables) */
    gd_model mm;               /* m with the point's start state */
    gd_periodicity_plan plan;
    point_sink sink;
    gd_output_csv csv;
    bool has_m, has_csv;
    gd_batch_case bc;
} sweep_chain;

static gd_status chain_fail(sweep_chain *ch, gd_status st)
{
    ch->job->status = st;
    return st;
}

/* Opens ch on job (its values; nothing solved). */
static gd_status chain_open(sweep_chain *ch, gd_sweep_branch_job *job)
{
    memset(ch, 0, sizeof *ch);
    ch->job = job;
    job->status = GD_OK;
    gd_error_init(&job->err);
    const gd_sweep_spec *s = job->s;
    assert(s != NULL && job->points != NULL &&
           (job->dir == GD_SWEEP_UP || job->dir == GD_SWEEP_DOWN));
    ch->n = (size_t)s->points;
    ch->live = true;
    ch->values = malloc(ch->n * sizeof *ch->values);
    if (ch->values == NULL)
        return chain_fail(ch, gd_error_set(&job->err, GD_ERR_NOMEM, "sweep '%s': out of memory",
                                           s->name));
    gd_sweep_values(s, ch->values);
    ch->current = ch->values[job->dir == GD_SWEEP_UP ? 0 : ch->n - 1];
    return GD_OK;
}

/* Point ch->k made ready to solve: its model (resolved at its value, with
 * the start state), the sink and, at a save point, its response.csv
 * opened. On failure nothing of the point is left open. */
static gd_status chain_begin(sweep_chain *ch)
{
    gd_sweep_branch_job *job = ch->job;
    const gd_sweep_spec *s = job->s;
    gd_error *err = &job->err;
    const size_t n = ch->n, k = ch->k;
    const bool up = job->dir == GD_SWEEP_UP;
    const size_t iu = up ? k : n - 1 - k;   /* ascending index */
    gd_sweep_point *pt = &job->points[k];
    memset(pt, 0, sizeof *pt);
    pt->swept_value = ch->values[iu];
    ch->current = ch->values[iu];
    int settle = 0;
    gd_status st = point_model(s, ch->values[iu], &ch->m, &settle, err);
    if (st != GD_OK)
        return chain_fail(ch, st);
    ch->has_m = true;
    pt->settle_periods = settle;
    char path[GD_ATOMIC_PATH_MAX];
    const char *csv_path = NULL;
    /* A save point: the nearest point to a save value (the lower on a tie). */
    for (size_t j = 0; job->save_dir != NULL && j < s->n_save; j++) {
        size_t best = 0;
        for (size_t i = 1; i < n; i++)
            if (fabs(ch->values[i] - s->save[j]) < fabs(ch->values[best] - s->save[j]))
                best = i;
        if (best == iu)
            csv_path = path;
    }
    if (csv_path != NULL) {
        char dirpath[GD_ATOMIC_PATH_MAX];
        if ((size_t)snprintf(dirpath, sizeof dirpath, "%s/%s-%zu", job->save_dir,
                             up ? "up" : "down", k) >= sizeof dirpath - 16)
            st = gd_error_set(err, GD_ERR_IO, "'%s': path too long", job->save_dir);
        if (st == GD_OK)
            st = gd_atomic_file_mkdirs(dirpath, err);
        if (st == GD_OK && (size_t)snprintf(path, sizeof path, "%s/response.csv", dirpath)
                               >= sizeof path)
            st = gd_error_set(err, GD_ERR_IO, "'%s': path too long", dirpath);
    }

    gd_model *mm = &ch->mm;
    *mm = ch->m;   /* shares m's stiffness; only the start changes */
    if (k == 0)
        gd_model_static_state(mm, mm->initial_state);
    else
        memcpy(mm->initial_state, ch->state, sizeof mm->initial_state);
    gd_solve_layout layout;
    if (st == GD_OK)
        st = gd_solve_layout_of(mm, &layout, err);
    const size_t R = (size_t)mm->rows_per_mesh_period, P = (size_t)s->record_periods;
    const size_t S = (size_t)pt->settle_periods;
    if (st == GD_OK && (R == 0 || layout.rows != (S + P) * R + 1 ||
                        layout.steady_begin != S * R))
        st = gd_error_set(err, GD_ERR_NUMERIC,
                          "sweep '%s': point %zu: the grid (%zu rows, steady from %zu, %d "
                          "rows per mesh period) is not %zu + %zu whole mesh periods",
                          s->name, k, layout.rows, layout.steady_begin,
                          mm->rows_per_mesh_period, S, P);
    gd_periodicity_plan *plan = &ch->plan;
    if (st == GD_OK)
        st = gd_periodicity_plan_make(layout.rows, layout.steady_begin, layout.dt_row_s,
                                      mm->mesh_period_s, 0, plan, err);
    const size_t keep_rows = st == GD_OK ? layout.rows - plan->keep_begin : 0;
    branch_buffers *b = &ch->b;
    if (st == GD_OK)
        st = grow(&b->keep, &b->keep_cap, GD_PERIODICITY_SIGNALS * keep_rows, err);
    if (st == GD_OK)
        st = grow(&b->scratch, &b->scratch_cap, GD_PERIODICITY_SIGNALS * (plan->samples + 1),
                  err);
    if (st == GD_OK)
        st = grow(&b->table, &b->table_cap, 4 * R, err);
    if (st != GD_OK) {
        gd_model_fini(&ch->m);
        ch->has_m = false;
        return chain_fail(ch, st);
    }
    for (size_t q = 0; q < 2 * R; q++) {
        b->table[q] = cos(two_pi * (double)q / (double)(2 * R));
        b->table[2 * R + q] = sin(two_pi * (double)q / (double)(2 * R));
    }

    point_sink *sk = &ch->sink;
    memset(sk, 0, sizeof *sk);
    sk->steady_begin = layout.steady_begin;
    sk->rows = layout.rows;
    sk->R = R;
    sk->P = P;
    sk->half = P / 2;
    gd_summary_acc_init(&sk->acc, mm);
    gd_model_mesh_direction(mm, sk->v);
    sk->cos2R = b->table;
    sk->sin2R = b->table + 2 * R;
    sk->keep_begin = plan->keep_begin;
    sk->psig = gd_periodicity_signals();
    for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
        sk->keep[q] = b->keep + (size_t)q * keep_rows;
    sk->poincare = job->poincare != NULL ? job->poincare + 2 * k * P : NULL;
    sk->pt = pt;
    if (csv_path != NULL) {
        st = gd_output_csv_open(&ch->csv, csv_path, err);
        if (st != GD_OK) {
            gd_model_fini(&ch->m);
            ch->has_m = false;
            return chain_fail(ch, st);
        }
        ch->has_csv = true;
        sk->csv = &ch->csv;
    }
    return GD_OK;
}

/* Point ch->k solved with status st (its message in job->err): the file
 * finished, the point's figures, its end state carried to the next; the
 * model freed either way. */
static gd_status chain_end(sweep_chain *ch, gd_status st)
{
    gd_sweep_branch_job *job = ch->job;
    gd_error *err = &job->err;
    const gd_model *mm = &ch->mm;
    point_sink *sk = &ch->sink;
    gd_sweep_point *pt = sk->pt;
    if (ch->has_csv) {
        st = gd_output_csv_end(&ch->csv, st, err);
        ch->has_csv = false;
    }
    if (st == GD_OK) {
        gd_summary sm;
        gd_summary_acc_finish(&sk->acc, mm, &sm);
        pt->pinion_speed_rpm = mm->spec.pinion_speed_rpm;
        pt->mesh_frequency_Hz = sm.mesh_frequency_Hz;
        pt->delta_rms_m = sm.steady[GD_SIG_DELTA].rms;
        pt->delta_p2p_m = sm.steady[GD_SIG_DELTA].p2p;
        pt->delta_min_m = sm.steady[GD_SIG_DELTA].min;
        pt->F_n_max_N = sm.steady[GD_SIG_F_N].max;
        pt->F_n_min_N = sm.steady[GD_SIG_F_N].min;
        pt->dynamic_factor = sm.dynamic_factor;
        pt->contact_loss_time_fraction = sm.loss_fraction;
        pt->backside_time_fraction = sm.backside_fraction;
        pt->rows_per_mesh_period = (int)sk->R;
        const double n = (double)sk->n_orders;
        for (int m2 = 0; m2 < GD_SWEEP_ORDERS; m2++)
            pt->order_m[m2] = 2.0 * hypot(sk->re[m2], sk->im[m2]) / n;
        /* Settled: the halves agree in mean and p2p (GD_SWEEP_SETTLED_TOL of
         * the larger p2p, floored at 1e-6 of the level as the periodicity's
         * scale is, gd_periodicity.h). */
        const double p2p0 = sk->hi[0] - sk->lo[0], p2p1 = sk->hi[1] - sk->lo[1];
        const double mean0 = sk->sum[0] / (double)sk->cnt[0];
        const double mean1 = sk->sum[1] / (double)sk->cnt[1];
        const double scale = fmax(fmax(p2p0, p2p1), 1e-6 * fmax(fabs(mean0), fabs(mean1)));
        pt->settled = fabs(p2p0 - p2p1) <= GD_SWEEP_SETTLED_TOL * scale &&
                      fabs(mean0 - mean1) <= GD_SWEEP_SETTLED_TOL * scale;

        const double *x[GD_PERIODICITY_SIGNALS];
        for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
            x[q] = sk->keep[q];
        const gd_periodicity_plan *plan = &ch->plan;
        const double t_first =
            (double)(plan->first_row * (size_t)mm->output_stride) * mm->dt_s;
        gd_periodicity per;
        st = gd_periodicity_classify_rows(plan, x, plan->keep_begin, t_first, ch->b.scratch,
                                          &per, err);
        if (st == GD_OK)
            snprintf(pt->periodicity, sizeof pt->periodicity, "%s", per.class_name);
    }
    gd_model_fini(&ch->m);
    ch->has_m = false;
    if (st != GD_OK)
        return chain_fail(ch, st);
    memcpy(ch->state, pt->end_state, sizeof ch->state);
    if (job->progress != NULL)
        job->progress(ch->k, job->user);
    ch->k++;
    return GD_OK;
}

/* The chain has more to solve. */
static bool chain_open_ahead(const sweep_chain *ch)
{
    return ch->live && ch->job->status == GD_OK && ch->k < ch->n;
}

/* Closes ch: a failure's message names the sweep, the direction and the
 * value; everything freed. */
static void chain_close(sweep_chain *ch)
{
    gd_sweep_branch_job *job = ch->job;
    if (job->status != GD_OK && ch->values != NULL) {   /* not a failed open */
        char msg[GD_ERROR_MESSAGE_MAX];
        snprintf(msg, sizeof msg, "%s", job->err.message);
        gd_error_init(&job->err);
        gd_error_set(&job->err, job->status, "sweep '%s' %s, %s = %.17g: %s", job->s->name,
                     job->dir == GD_SWEEP_UP ? "up" : "down", job->s->key, ch->current, msg);
    }
    free(ch->values);
    free(ch->b.keep);
    free(ch->b.scratch);
    free(ch->b.table);
    ch->values = NULL;
    ch->b = (branch_buffers){0};
    ch->live = false;
}

/* Point ch->k (begun) on the scalar path, and ended. */
static gd_status chain_solve_scalar(sweep_chain *ch)
{
    gd_solve_stats stats;
    const gd_status st = gd_solve_stream(&ch->mm, NULL, sink_row, &ch->sink, &stats,
                                         &ch->job->err);
    return chain_end(ch, st);
}

/* The rest of ch on the scalar path, then closed. */
static void chain_run_scalar(sweep_chain *ch)
{
    while (chain_open_ahead(ch))
        if (chain_begin(ch) == GD_OK)
            (void)chain_solve_scalar(ch);
    chain_close(ch);
}

gd_status gd_sweep_check(const gd_sweep_spec *s, gd_error *err)
{
    return gd_sweep_check_size(s, NULL, err);
}

gd_status gd_sweep_solve_branch(const gd_sweep_spec *s, gd_sweep_direction dir,
                                gd_sweep_point *points, double *poincare,
                                const char *save_dir, void (*progress)(size_t k, void *user),
                                void *user, gd_error *err)
{
    assert(s != NULL && points != NULL && (dir == GD_SWEEP_UP || dir == GD_SWEEP_DOWN));
    gd_sweep_branch_job job = {s, dir, points, poincare, save_dir, progress, user, GD_OK, {0}};
    sweep_chain ch;
    if (chain_open(&ch, &job) == GD_OK)
        chain_run_scalar(&ch);
    else
        chain_close(&ch);
    if (job.status != GD_OK && err != NULL)
        *err = job.err;
    return job.status;
}

/* ---- several chains in the lanes --------------------------------------- */

typedef struct {
    gd_sweep_pool *pool;
    sweep_chain ch[GD_SWEEP_MAX_LANES];
    int cap;                   /* chains in hand at most (at most the lane width) */
    bool pool_empty;           /* the pool had none left (it only shrinks) */
} chain_feed;

/* The next direction of the pool into a free slot, or false. */
static bool take_job(chain_feed *f, sweep_chain *ch)
{
    gd_sweep_pool *p = f->pool;
    if (f->pool_empty)
        return false;           /* asked at every row: no lock once it is empty */
    pthread_mutex_lock(&p->lock);
    gd_sweep_branch_job *job = p->next < p->count ? &p->jobs[p->next++] : NULL;
    pthread_mutex_unlock(&p->lock);
    if (job == NULL) {
        f->pool_empty = true;
        return false;
    }
    if (chain_open(ch, job) != GD_OK)
        chain_close(ch);
    return true;
}

/* A lane is free: the next point of a chain whose last one is done, taking
 * directions from the pool while slots are free. NULL when fewer than two
 * chains have points left: the lanes then drain and the one left goes on
 * the scalar path (gd_sweep_solve_pool). */
static gd_batch_case *feed_next(void *ctx)
{
    chain_feed *f = ctx;
    for (;;) {
        int live = 0;
        for (int i = 0; i < f->cap; i++) {
            sweep_chain *ch = &f->ch[i];
            while (!ch->live && take_job(f, ch))
                ;
            live += ch->live;
        }
        if (live < 2)
            return NULL;
        sweep_chain *idle = NULL;
        for (int i = 0; i < f->cap && idle == NULL; i++)
            if (f->ch[i].live && !f->ch[i].running)
                idle = &f->ch[i];
        if (idle == NULL)
            return NULL;                  /* every chain's point is in a lane */
        if (chain_begin(idle) != GD_OK) {
            chain_close(idle);
            continue;
        }
        if (!gd_rk4_batch_supports(&idle->mm)) {
            /* not for the lanes (the adaptive method): solved here, alone */
            (void)chain_solve_scalar(idle);
            if (!chain_open_ahead(idle))
                chain_close(idle);
            continue;
        }
        idle->bc = (gd_batch_case){.model = &idle->mm, .sink = sink_row, .ctx = &idle->sink};
        idle->running = true;
        return &idle->bc;
    }
}

static void feed_done(gd_batch_case *c, void *ctx)
{
    chain_feed *f = ctx;
    sweep_chain *ch = NULL;
    for (int i = 0; i < f->cap && ch == NULL; i++)
        if (&f->ch[i].bc == c)
            ch = &f->ch[i];
    assert(ch != NULL && ch->running);
    ch->running = false;
    if (c->status != GD_OK)
        ch->job->err = c->err;
    (void)chain_end(ch, c->status);
    if (!chain_open_ahead(ch))
        chain_close(ch);
}

void gd_sweep_solve_pool(gd_sweep_pool *pool, int hold, int lanes)
{
    assert(pool != NULL && hold <= lanes && lanes <= GD_SWEEP_MAX_LANES);
    chain_feed *f = NULL;
    if (hold >= 2)
        f = calloc(1, sizeof *f);
    if (f != NULL) {
        f->pool = pool;
        f->cap = hold;
        const gd_batch_feed feed = {feed_next, feed_done, f};
        gd_error e;
        gd_error_init(&e);
        /* A failure here (no memory for the lanes) asked the feed nothing:
         * everything goes on the scalar path below. */
        (void)gd_solve_batch_fed(&feed, lanes, &e);
        for (int i = 0; i < f->cap; i++)
            if (f->ch[i].live)
                chain_run_scalar(&f->ch[i]);
        free(f);
    }
    /* The scalar path: one direction after the other. */
    for (;;) {
        pthread_mutex_lock(&pool->lock);
        gd_sweep_branch_job *job = pool->next < pool->count ? &pool->jobs[pool->next++] : NULL;
        pthread_mutex_unlock(&pool->lock);
        if (job == NULL)
            break;
        sweep_chain ch;
        if (chain_open(&ch, job) == GD_OK)
            chain_run_scalar(&ch);
        else
            chain_close(&ch);
    }
}
