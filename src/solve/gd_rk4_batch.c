/* gd_rk4_batch.c — the batched fixed-step RK4 (geardyn/solve.h,
 * gd_solve_batch): independent cases of the pair model stepped together,
 * one SIMD lane per case, in structure-of-arrays form (each state
 * component and each constant an array over the lanes).
 *
 * Every lane has its own step h, stage table (k, e, e' at the 2N + 1 stage
 * times of gd_rk4.c), torque table (T_p at the stage times over the
 * torque's period, or evaluated at every stage when that period is not a
 * whole number of steps), phases in them, backlash, masses, supports and
 * stride, and sums its own steady window's contact (time shares, impacts:
 * gd_contact_time_step's arithmetic) at every step. The
 * lanes advance by the largest number of steps that takes none of them
 * past its next stored row (the smallest "steps to the next row" over the
 * lanes); the lanes then at a row hand it to their case's sink, after the
 * divergence check of the hot path (gd_rk4_state_ok), and a lane whose
 * case is done (or failed) is refilled with the next case. The cases come
 * from a feed (gd_solve_batch_fed), asked whenever a lane is free and told
 * when a case is done, so a chain of cases (a sweep direction, each point
 * started from the last one's end state) can hand over its next case only
 * once the previous one finished; gd_solve_batch is the feed of an array.
 * An empty lane
 * runs a case of zeros (no NaN, nothing read). So memory is a stiffness
 * table per lane, whatever the cases' lengths, and rows stream as in
 * gd_solve_stream.
 *
 * Same bits as the scalar path: the kernel (gd_rk4_batch_lanes.h) is
 * GD_RK4_STEP of gd_rk4.c lane by lane, and the rows are made as gd_rk4.c
 * makes them, so a case's response.csv does not depend on whether it was
 * batched or with which other cases (tests/test_batch.c checks every row
 * bit for bit). The kernels of width 2, 4 and 8 are compiled twice, for
 * AVX2 and for baseline x86-64 (function multiversioning: the loader picks
 * one by the processor), so no -march is needed.
 *
 * The kernel runs in the highest mode any lane needs (gd_rk4_batch_lanes.h:
 * 0 no excitation, 1 tables, 2 torque evaluated per stage), chosen again
 * whenever the lanes change.
 *
 * Deliberately not here: a step that is not T_m / N (no stage table: only
 * a model changed by hand; gd_rk4_batch_supports refuses it, and the caller
 * solves such a case with gd_solve_stream), threads (a caller runs one
 * batch per thread), files.
 */
#include "geardyn/solve.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "gd_clock.h"
#include "gd_mesh_sum.h"
#include "gd_rk4.h"

#define MAX_W 8

/* The constants of a lane, in the order the kernel loads them. */
enum {
    P_V0, P_V1, P_V2, P_V3, P_V4, P_V5, P_D, P_ND, P_CGAP, P_CCONTACT,
    P_KPY, P_KPZ, P_KGY, P_KGZ, P_CPY, P_CPZ, P_CGY, P_CGZ,
    P_IMP, P_IMG, P_IIP, P_IIG, P_TP, P_MTG, P_H, P_H2, P_H6, P_COUNT
};

typedef struct {
    double p[P_COUNT][MAX_W];          /* constants, lane by lane */
    double y[GD_STATE_DIM][MAX_W];     /* state */
    double x[MAX_W];                   /* x = delta - e at the last step's end */
    /* The steady window's contact so far (gd_contact_time's sums). */
    double c_window[MAX_W], c_gap[MAX_W], c_back[MAX_W];
    long long c_drive[MAX_W], c_backimp[MAX_W];
    long long n[MAX_W], s0[MAX_W];     /* steps taken; the first steady step */
    /* The lane's stage table: k at table[j], e at table[toff + j], e' at
     * table[2 toff + j], j = 0..2N (toff = 2N + 1), phase the step modulo N. */
    const double *table[MAX_W];
    size_t toff[MAX_W], phase[MAX_W], period[MAX_W];
    /* T_p at j dt/2, j = 0..2P, tphase the step modulo P; NULL: evaluated
     * at every stage (mode 2) from model. */
    const double *tq[MAX_W];
    size_t tphase[MAX_W], tperiod[MAX_W];
    const gd_model *model[MAX_W];
} batch_lanes;

/* The stepping kernels for each lane width and mode. */
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define GD_BATCH_CLONES 1
#endif
#define GD_BATCH_W 1
#define GD_BATCH_MODE 0
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 1
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 2
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#undef GD_BATCH_W
#define GD_BATCH_W 2
#define GD_BATCH_MODE 0
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 1
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 2
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#undef GD_BATCH_W
#define GD_BATCH_W 4
#define GD_BATCH_MODE 0
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 1
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 2
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#undef GD_BATCH_W
#define GD_BATCH_W 8
#define GD_BATCH_MODE 0
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 1
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#define GD_BATCH_MODE 2
#include "gd_rk4_batch_lanes.h"
#undef GD_BATCH_MODE
#undef GD_BATCH_W

/* What the engine keeps of the case in each lane. */
typedef struct {
    gd_batch_case *c;                  /* NULL: the lane is empty */
    double *table;                     /* owned: k, e, e' and the torque table */
    int mode;                          /* the kernel mode the lane needs (0, 1, 2) */
    size_t row, rows, stride, left;    /* next row index, rows, steps per row, steps to it */
    double bound, cb, sb, t0_wall;
} lane_case;

/* The stage table of gd_rk4.c: k at j dt/2, j = 0..2N, the last = the
 * first, exists when dt is T_m / N (the test of gd_rk4.c). */
static bool has_table(const gd_model *m)
{
    const int n = m->steps_per_mesh_period;
    return n > 0 && fabs(m->dt_s * n - m->mesh_period_s) <= 1e-12 * m->mesh_period_s;
}

bool gd_rk4_batch_supports(const gd_model *m)
{
    /* Every resolved model has the stage table (gd_model_resolve sets dt
     * = T_m / N); only a step changed by hand lacks it, and gd_rk4.c then
     * evaluates every stage value, which is not done in lanes. */
    return m != NULL && m->method == GD_METHOD_RK4 && has_table(m) && m->output_stride > 0
           && m->n_steps > 0 && m->n_steps % (size_t)m->output_stride == 0;
}

/* The torque table's period P in steps when a fluctuating torque has one
 * that is a whole number of steps (gd_rk4.c's stage_table), else 0. */
static size_t torque_steps(const gd_model *m)
{
    const double steps = m->torque_period_s / m->dt_s, pr = nearbyint(steps);
    if (pr >= 1.0 && pr <= 16777216.0 && fabs(steps - pr) <= 1e-9 * pr)
        return (size_t)pr;
    return 0;
}

/* The lane's tables in one block, built as gd_rk4.c's stage_table builds
 * them (the same calls at the same arguments): k, e, e' at j dt/2, j =
 * 0..2N, then T_p at j dt/2, j = 0..2P (P = 1 for a constant torque, whose
 * table repeats it). *mode: 0 without excitation and fluctuation, 1 with
 * the tables, 2 when the fluctuating torque's period is not a whole number
 * of steps (then no torque table: *tq_out = NULL). */
static double *make_table(const gd_model *m, double **tq_out, size_t *tperiod, int *mode)
{
    const size_t n = (size_t)m->steps_per_mesh_period, count = 2 * n + 1;
    const bool fluct = m->torque_fluctuation_N_m != 0.0;
    const size_t P = fluct ? torque_steps(m) : 1;
    const size_t tcount = P > 0 ? 2 * P + 1 : 0;
    if (P > 0 && count > (SIZE_MAX / sizeof(double) - tcount) / 3)
        return NULL;
    double *k = malloc((3 * count + tcount) * sizeof *k);
    if (k == NULL)
        return NULL;
    double *e = k + count, *ed = e + count;
    bool plain = !fluct;
    for (size_t j = 0; j + 1 < count; j++) {
        const double tau = (double)j / (double)(2 * n);
        k[j] = gd_stiffness_eval(&m->stiffness, tau);
        gd_model_excitation(m, tau, &e[j], &ed[j]);
        plain = plain && e[j] == 0.0 && ed[j] == 0.0;
    }
    k[count - 1] = k[0];
    e[count - 1] = e[0];
    ed[count - 1] = ed[0];
    double *tq = P > 0 ? ed + count : NULL;
    if (tq != NULL && !fluct) {
        tq[0] = tq[1] = tq[2] = m->pinion.torque_N_m;
    } else if (tq != NULL) {
        for (size_t j = 0; j < 2 * P; j++)
            tq[j] = gd_model_pinion_torque(m, (double)j * 0.5 * m->dt_s);
        tq[2 * P] = gd_model_pinion_torque(m, 0.0);
    }
    *tq_out = tq;
    *tperiod = P > 0 ? P : 1;
    *mode = plain ? 0 : tq != NULL ? 1 : 2;
    return k;
}

/* Lane l's constants from m, as gd_rk4.c's pair_init forms them. */
static void set_constants(batch_lanes *b, int l, const gd_model *m)
{
    double v[GD_DOF];
    gd_model_mesh_direction(m, v);
    for (int i = 0; i < GD_DOF; i++)
        b->p[P_V0 + i][l] = v[i];
    b->p[P_D][l] = m->backlash_half_m;
    b->p[P_ND][l] = -m->backlash_half_m;
    b->p[P_CCONTACT][l] = m->c_m_N_s_per_m;
    b->p[P_CGAP][l] = m->damping_in_backlash ? m->c_m_N_s_per_m : 0.0;
    b->p[P_KPY][l] = m->pinion.k_y_N_per_m;
    b->p[P_KPZ][l] = m->pinion.k_z_N_per_m;
    b->p[P_KGY][l] = m->gear.k_y_N_per_m;
    b->p[P_KGZ][l] = m->gear.k_z_N_per_m;
    b->p[P_CPY][l] = m->pinion.c_y_N_s_per_m;
    b->p[P_CPZ][l] = m->pinion.c_z_N_s_per_m;
    b->p[P_CGY][l] = m->gear.c_y_N_s_per_m;
    b->p[P_CGZ][l] = m->gear.c_z_N_s_per_m;
    b->p[P_IMP][l] = 1.0 / m->pinion.mass_kg;
    b->p[P_IMG][l] = 1.0 / m->gear.mass_kg;
    b->p[P_IIP][l] = 1.0 / m->pinion.inertia_kg_m2;
    b->p[P_IIG][l] = 1.0 / m->gear.inertia_kg_m2;
    b->p[P_TP][l] = m->pinion.torque_N_m;
    b->p[P_MTG][l] = -m->gear.torque_N_m;
    b->p[P_H][l] = m->dt_s;
    b->p[P_H2][l] = 0.5 * m->dt_s;
    b->p[P_H6][l] = m->dt_s / 6.0;
}

/* An empty lane: every constant and the state zero, k, e, e' and T_p from
 * tables of zeros; it computes zeros (and crossing quotients it discards)
 * and nobody reads them. */
static const double zero_table[9] = {0.0};

static void clear_lane(batch_lanes *b, int l)
{
    for (int i = 0; i < P_COUNT; i++)
        b->p[i][l] = 0.0;
    for (int i = 0; i < GD_STATE_DIM; i++)
        b->y[i][l] = 0.0;
    b->x[l] = b->c_window[l] = b->c_gap[l] = b->c_back[l] = 0.0;
    b->c_drive[l] = b->c_backimp[l] = b->n[l] = b->s0[l] = 0;
    b->table[l] = zero_table;
    b->toff[l] = 3;
    b->phase[l] = b->tphase[l] = 0;
    b->period[l] = b->tperiod[l] = 1;
    b->tq[l] = zero_table;
    b->model[l] = NULL;
}

/* The row of lane l at its current state, as gd_rk4.c's make_row: delta
 * summed as mesh_delta sums it (0.0 + GD_MESH_DOT), F_n from the stage table's k, e, e' at
 * the step's end, te_m = e at the row time itself. */
static void lane_row(const batch_lanes *b, int l, const lane_case *lc, double *vel,
                     gd_row *row)
{
    const gd_model *m = lc->c->model;
    double y[GD_STATE_DIM];
    for (int i = 0; i < GD_STATE_DIM; i++)
        y[i] = b->y[i][l];
    double v[GD_DOF];
    for (int i = 0; i < GD_DOF; i++)
        v[i] = b->p[P_V0 + i][l];
    const double delta = 0.0 + GD_MESH_DOT_ARRAY(v, y);
    const double delta_dot = 0.0 + GD_MESH_DOT_ARRAY(v, y + GD_DOF);
    const size_t j = 2 * b->phase[l];
    const double k = b->table[l][j], e = b->table[l][b->toff[l] + j];
    const double ed = b->table[l][2 * b->toff[l] + j];
    const double x = delta - e, x_dot = delta_dot - ed;
    const double d = b->p[P_D][l];
    double clamp = x > d ? d : x;
    clamp = clamp < -d ? -d : clamp;
    const double c = fabs(x) > d ? b->p[P_CCONTACT][l] : b->p[P_CGAP][l];
    const double fn = k * (x - clamp) + c * x_dot;
    row->index = lc->row;
    row->t_s = (double)(lc->row * lc->stride) * m->dt_s;
    double e_dot;
    row->te_m = 0.0;
    if (gd_model_has_excitation(m))
        gd_model_excitation(m, row->t_s / m->mesh_period_s, &row->te_m, &e_dot);
    for (int i = 0; i < GD_DOF; i++)
        row->signal[GD_SIG_Y_P + i] = y[i];
    row->signal[GD_SIG_DELTA] = delta;
    row->signal[GD_SIG_K] = k;
    row->signal[GD_SIG_F_N] = fn;
    row->signal[GD_SIG_F_Y] = lc->cb * fn;
    row->signal[GD_SIG_F_Z] = lc->sb * fn;
    for (int i = 0; i < GD_DOF; i++)
        vel[i] = y[GD_DOF + i];
    row->velocity = vel;
}

/* Ends lane l's case with status st (its err already set) and empties it;
 * the contact is the lane's so far, valid on success (as gd_rk4.c). Then
 * tells the feed (done->done, when there is one), the lane already free. */
static void finish_lane(batch_lanes *b, int l, lane_case *lc, gd_status st,
                        const gd_batch_feed *done)
{
    gd_batch_case *c = lc->c;
    c->status = st;
    c->stats.solve_seconds = gd_clock_seconds() - lc->t0_wall;
    if (lc->table != NULL) {
        gd_contact_time *ct = &c->stats.contact;
        ct->t_begin_s = (double)b->s0[l] * c->model->dt_s;
        ct->window_s = b->c_window[l];
        ct->gap_s = b->c_gap[l];
        ct->back_s = b->c_back[l];
        ct->drive_impacts = (unsigned long)b->c_drive[l];
        ct->back_impacts = (unsigned long)b->c_backimp[l];
        ct->valid = st == GD_OK;
    }
    if (st == GD_OK) {                 /* as gd_solve_stream fills them */
        c->stats.steps = (unsigned long)c->model->n_steps;
        c->stats.rhs_calls = 4 * (unsigned long)c->model->n_steps;
    }
    free(lc->table);
    *lc = (lane_case){0};
    clear_lane(b, l);
    if (done != NULL && done->done != NULL)   /* the lane is free: the feed may refill it */
        done->done(c, done->ctx);
}

/* The row lane l is at: checked, handed to the sink; the lane emptied when
 * the case is done or fails. */
static void lane_at_row(batch_lanes *b, int l, lane_case *lc, const gd_batch_feed *feed)
{
    gd_batch_case *c = lc->c;
    double y[GD_STATE_DIM];
    for (int i = 0; i < GD_STATE_DIM; i++)
        y[i] = b->y[i][l];
    const double t = (double)(lc->row * lc->stride) * c->model->dt_s;
    if (!gd_rk4_state_ok(c->model, lc->bound, y)) {
        finish_lane(b, l, lc, gd_rk4_diverged(c->model, t, y, lc->bound, &c->err), feed);
        return;
    }
    gd_row row;
    double vel[GD_DOF];
    lane_row(b, l, lc, vel, &row);
    const gd_status st = c->sink(&row, c->ctx, &c->err);
    if (st != GD_OK) {
        finish_lane(b, l, lc, st, feed);
        return;
    }
    if (++lc->row == lc->rows) {
        finish_lane(b, l, lc, GD_OK, feed);
        return;
    }
    lc->left = lc->stride;
}

/* Puts case c into the empty lane l and hands over its first row; short
 * of memory for its table, c fails with GD_ERR_NOMEM and the lane stays
 * empty. */
static void start_lane(batch_lanes *b, int l, lane_case *lc, gd_batch_case *c,
                       const gd_batch_feed *feed)
{
    assert(c->model != NULL && c->sink != NULL);
    const gd_model *m = c->model;
    *lc = (lane_case){0};
    lc->c = c;
    lc->t0_wall = gd_clock_seconds();
    c->status = GD_OK;
    gd_error_init(&c->err);
    memset(&c->stats, 0, sizeof c->stats);
    if (!gd_rk4_batch_supports(m)) {
        gd_error_set(&c->err, GD_ERR_INPUT, "batched RK4: case '%s' needs the scalar path",
                     m->spec.id);
        finish_lane(b, l, lc, GD_ERR_INPUT, feed);
        return;
    }
    (void)gd_solve_layout_of(m, &c->stats.layout, NULL);   /* supported: OK */
    double *tq = NULL;
    size_t tperiod = 1;
    lc->table = make_table(m, &tq, &tperiod, &lc->mode);
    if (lc->table == NULL) {
        gd_error_set(&c->err, GD_ERR_NOMEM, "RK4: out of memory for the stage table "
                     "of %d steps a mesh period", m->steps_per_mesh_period);
        finish_lane(b, l, lc, GD_ERR_NOMEM, feed);
        return;
    }
    set_constants(b, l, m);
    for (int i = 0; i < GD_STATE_DIM; i++)
        b->y[i][l] = m->initial_state[i];
    const size_t n = (size_t)m->steps_per_mesh_period;
    b->table[l] = lc->table;
    b->toff[l] = 2 * n + 1;
    b->phase[l] = 0;
    b->period[l] = n;
    b->tq[l] = tq;
    b->tphase[l] = 0;
    b->tperiod[l] = tperiod;
    b->model[l] = m;
    /* x at t = 0 and the window's start, as gd_rk4_integrate sets them. */
    b->x[l] = gd_model_delta(m, m->initial_state) - lc->table[b->toff[l]];
    b->n[l] = 0;
    b->s0[l] = (long long)gd_solve_steady_step(m);
    lc->stride = (size_t)m->output_stride;
    lc->rows = c->stats.layout.rows;
    lc->bound = gd_rk4_divergence_bound(m);
    lc->cb = cos(m->helix_angle_rad);
    lc->sb = sin(m->helix_angle_rad);
    lane_at_row(b, l, lc, feed);
}

typedef void (*steps_fn)(batch_lanes *b, size_t n);

gd_status gd_solve_batch_fed(const gd_batch_feed *feed, int lanes, gd_error *err)
{
    assert(feed != NULL && feed->next != NULL);
    const int w = lanes == 0 ? GD_BATCH_LANES_DEFAULT : lanes;
    static const steps_fn kernels[4][3] = {
        {batch_steps_0_1, batch_steps_1_1, batch_steps_2_1},
        {batch_steps_0_2, batch_steps_1_2, batch_steps_2_2},
        {batch_steps_0_4, batch_steps_1_4, batch_steps_2_4},
        {batch_steps_0_8, batch_steps_1_8, batch_steps_2_8},
    };
    const int wi = w == 1 ? 0 : w == 2 ? 1 : w == 4 ? 2 : w == 8 ? 3 : -1;
    if (wi < 0)
        return gd_error_set(err, GD_ERR_INPUT, "batched RK4: %d lanes (1, 2, 4 or 8)", lanes);
    batch_lanes *b = aligned_alloc(64, sizeof *b);
    if (b == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "batched RK4: out of memory for the lanes");
    lane_case lc[MAX_W];
    for (int l = 0; l < MAX_W; l++) {
        lc[l] = (lane_case){0};
        clear_lane(b, l);
    }
    for (;;) {
        /* Fill the empty lanes while the feed has cases (a case may end at
         * its first row, and its successor may then be ready at once). */
        for (int l = 0; l < w; l++)
            while (lc[l].c == NULL) {
                gd_batch_case *c = feed->next(feed->ctx);
                if (c == NULL)
                    break;
                start_lane(b, l, &lc[l], c, feed);
            }
        size_t n = SIZE_MAX;
        int mode = 0;                   /* the highest any lane needs */
        for (int l = 0; l < w; l++)
            if (lc[l].c != NULL) {
                n = lc[l].left < n ? lc[l].left : n;
                mode = lc[l].mode > mode ? lc[l].mode : mode;
            }
        if (n == SIZE_MAX)
            break;                      /* every lane empty and the feed has none */
        kernels[wi][mode](b, n);
        for (int l = 0; l < w; l++) {
            if (lc[l].c == NULL)
                continue;
            lc[l].left -= n;
            if (lc[l].left == 0)
                lane_at_row(b, l, &lc[l], feed);
        }
    }
    free(b);
    return GD_OK;
}

/* The array as a feed: its cases in index order. */
typedef struct {
    gd_batch_case *cases;
    size_t count, next;
} array_feed;

static gd_batch_case *array_next(void *ctx)
{
    array_feed *a = ctx;
    return a->next < a->count ? &a->cases[a->next++] : NULL;
}

gd_status gd_solve_batch(gd_batch_case *cases, size_t count, int lanes, gd_error *err)
{
    assert(cases != NULL || count == 0);
    const int w = lanes == 0 ? GD_BATCH_LANES_DEFAULT : lanes;
    if (w != 1 && w != 2 && w != 4 && w != 8)
        return gd_error_set(err, GD_ERR_INPUT, "batched RK4: %d lanes (1, 2, 4 or 8)", lanes);
    /* Every case checked before any runs (the fed engine would fail an
     * unsupported one alone). */
    for (size_t i = 0; i < count; i++) {
        assert(cases[i].model != NULL && cases[i].sink != NULL);
        if (!gd_rk4_batch_supports(cases[i].model))
            return gd_error_set(err, GD_ERR_INPUT, "batched RK4: case %zu ('%s') needs the "
                                "scalar path", i, cases[i].model->spec.id);
    }
    array_feed a = {cases, count, 0};
    const gd_batch_feed feed = {array_next, NULL, &a};
    return gd_solve_batch_fed(&feed, lanes, err);
}
