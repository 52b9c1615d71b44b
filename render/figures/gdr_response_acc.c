/* gdr_response_acc.c — the rows of a response.csv into what the figures
 * keep (gdr_response_acc.h): the tail ring, the head of the steady window
 * and delta's per-period envelope, computed as the rows pass with the
 * period boundaries and operations the whole-run figure used. The same
 * code whether the rows were parsed from the file or handed over by the
 * study that wrote it, so both give the same bits.
 *
 * Not here: parsing (gdr_results.c) or the observer (gdr_results_memory.c).
 */
#include "gdr_response_acc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Ring slot of file row i (i among the last cap rows). */
static size_t ring_slot(const gdr_row_ring *g, size_t i)
{
    return i % g->cap;
}

static size_t env_i0(const gdr_env_acc *e, size_t p)
{
    return (size_t)ceil((double)p * e->rpp - 1e-9);
}

static size_t env_i1(const gdr_env_acc *e, size_t p)
{
    return (size_t)floor((double)(p + 1) * e->rpp + 1e-9);
}

/* Period p from rows i0 .. i1 of the ring (all of them in it). */
static gd_status env_finish(gdr_env_acc *e, const gdr_row_ring *g, size_t p, size_t i1,
                            gd_error *err)
{
    if (p >= e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 256;
        double *v = realloc(e->v, 3 * cap * sizeof *v);
        if (v == NULL)
            return gd_error_set(err, GD_ERR_NOMEM, "delta envelope: out of memory");
        e->v = v, e->cap = cap;
    }
    const size_t i0 = env_i0(e, p);
    const double *d = g->x[GD_SIG_DELTA];
    double lo = d[ring_slot(g, i0)], hi = lo;
    for (size_t i = i0 + 1; i <= i1; ++i) {
        lo = fmin(lo, d[ring_slot(g, i)]);
        hi = fmax(hi, d[ring_slot(g, i)]);
    }
    e->v[3 * p] = 0.5 * (g->t[ring_slot(g, i0)] + g->t[ring_slot(g, i1)]);
    e->v[3 * p + 1] = lo;
    e->v[3 * p + 2] = hi;
    e->done = p + 1;
    return GD_OK;
}

/* After file row i entered the ring: every period whose last row is i. */
static gd_status env_row(gdr_env_acc *e, const gdr_row_ring *g, size_t i, gd_error *err)
{
    gd_status st = GD_OK;
    for (size_t p = e->done; st == GD_OK; p++) {
        const size_t i0 = env_i0(e, p), i1 = env_i1(e, p);
        const size_t end = i1 > i0 ? i1 : i0;
        if (end > i)
            break;
        st = env_finish(e, g, p, i1, err);
    }
    return st;
}

/* Copies file rows [first, first + n) from the ring into r (allocated). */
static gd_status ring_copy(const gdr_row_ring *g, size_t first, size_t n, gd_response *r,
                           gd_error *err)
{
    gd_status st = gd_response_init(r, n, err);
    for (size_t j = 0; st == GD_OK && j < n; j++) {
        const size_t s = ring_slot(g, first + j);
        r->t_s[j] = g->t[s];
        for (int c = 0; c < GD_SIGNAL_COUNT; c++)
            r->signal[c][j] = g->x[c][s];
    }
    return st;
}

static gd_status ring_alloc(gdr_row_ring *g, size_t cap, gd_error *err)
{
    g->cap = cap;
    g->t = malloc((size_t)(1 + GD_SIGNAL_COUNT) * cap * sizeof *g->t);
    if (g->t == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "response: out of memory for %zu rows", cap);
    for (int c = 0; c < GD_SIGNAL_COUNT; c++)
        g->x[c] = g->t + (size_t)(c + 1) * cap;
    return GD_OK;
}

void gdr_response_acc_init(gdr_response_acc *a, const char *path, double dt_s,
                           double t_steady_s, double mesh_period_s)
{
    memset(a, 0, sizeof *a);
    a->path = path;
    a->dt_s = dt_s;
    a->t_steady_s = t_steady_s;
    a->mesh_period_s = mesh_period_s;
}

gd_status gdr_response_acc_row(gdr_response_acc *a, double t_s, const double *signal,
                               gd_error *err)
{
    gd_status st = GD_OK;
    const size_t rows = a->rows;
    if (rows < 2) {
        a->first2[rows][0] = t_s;
        memcpy(&a->first2[rows][1], signal, GD_SIGNAL_COUNT * sizeof *signal);
    }
    size_t from_row = rows;   /* the rows [from_row, rows] enter the windows now */
    if (rows == 0) {
        a->rows++;
        return GD_OK;
    }
    if (rows == 1) {
        /* Rows 0 and 1 first: their spacing sizes the windows. The row
         * spacing is a whole number of solver steps (a --stride may thin
         * the rows); rounding the ratio recovers it exactly, as gd_solve
         * computes it. */
        double ratio = (a->first2[1][0] - a->first2[0][0]) / a->dt_s;
        double stride = floor(ratio + 0.5);
        if (!(stride >= 1.0) || fabs(ratio - stride) > 1e-6 * stride)
            return gd_error_set(err, GD_ERR_INPUT,
                                "%s: rows are %.6g s apart, not a whole number of steps of "
                                "dt = %.6g s: the folder does not belong to its params.json",
                                a->path, a->first2[1][0] - a->first2[0][0], a->dt_s);
        a->dt_row = stride * a->dt_s;
        /* As gd_solve: a millionth of a row of slack on t_steady. */
        a->t_begin = a->t_steady_s - 1e-6 * a->dt_row;
        const double rpp = a->mesh_period_s / a->dt_row;
        a->env.rpp = rpp;
        st = ring_alloc(&a->tail, (size_t)ceil(GDR_RESULTS_TAIL_PERIODS * rpp) + 4, err);
        if (st == GD_OK)
            st = ring_alloc(&a->head, (size_t)ceil(GDR_RESULTS_HEAD_PERIODS * rpp) + 4, err);
        if (st != GD_OK)
            return st;
        from_row = 0;
    }
    gdr_row_ring *tail = &a->tail, *head = &a->head;
    for (size_t i = from_row; st == GD_OK && i <= rows; i++) {
        const size_t s = ring_slot(tail, i);
        if (i < 2) {
            tail->t[s] = a->first2[i][0];
            for (int k = 0; k < GD_SIGNAL_COUNT; k++)
                tail->x[k][s] = a->first2[i][k + 1];
        } else {
            tail->t[s] = t_s;
            for (int k = 0; k < GD_SIGNAL_COUNT; k++)
                tail->x[k][s] = signal[k];
        }
        tail->n = i + 1;
        if (!a->steady_found && tail->t[s] >= a->t_begin)
            a->steady_found = true, a->steady_begin = i;
        /* The head: from the row before the first steady row (still in
         * the ring when the steady row comes). */
        if (a->steady_found) {
            const size_t from = a->steady_begin > 0 ? a->steady_begin - 1 : 0;
            a->head_first = from;
            for (size_t j = a->head_next > from ? a->head_next : from; j <= i; j++)
                if (j - from < head->cap) {
                    head->t[j - from] = tail->t[ring_slot(tail, j)];
                    for (int k = 0; k < GD_SIGNAL_COUNT; k++)
                        head->x[k][j - from] = tail->x[k][ring_slot(tail, j)];
                    a->head_rows = j - from + 1;
                }
            a->head_next = i + 1;
        }
        st = env_row(&a->env, tail, i, err);
    }
    a->rows++;
    return st;
}

gd_status gdr_response_acc_finish(gdr_response_acc *a, gdr_case_results *c, gd_error *err)
{
    gd_status st = GD_OK;
    const size_t rows = a->rows;
    if (!a->steady_found)
        a->steady_begin = rows;
    const size_t steady_begin = a->steady_begin;
    if (rows < 2)
        return gd_error_set(err, GD_ERR_INPUT, "%s: %zu data rows: need at least 2", a->path,
                            rows);
    gdr_env_acc *env = &a->env;
    gdr_row_ring *tail = &a->tail;
    /* The whole-run figure's periods; the last may end at the last row. */
    const size_t periods = (size_t)floor((double)(rows - 1) / env->rpp);
    for (size_t p = env->done; st == GD_OK && p < periods; p++) {
        size_t i1 = env_i1(env, p);
        st = env_finish(env, tail, p, i1 >= rows ? rows - 1 : i1, err);
    }
    if (st != GD_OK)
        return st;
    c->delta_periods = periods < env->done ? periods : env->done;
    c->delta_envelope = env->v;
    env->v = NULL;
    const size_t n = rows < tail->cap ? rows : tail->cap;
    c->response_rows = rows;
    c->response_steady_begin = steady_begin;
    c->response_first = rows - n;
    st = ring_copy(tail, rows - n, n, &c->response, err);
    if (st != GD_OK)
        return st;
    c->response.dt_row_s = a->dt_row;
    c->response.steady_begin =
        steady_begin > c->response_first ? steady_begin - c->response_first : 0;
    c->head_first = a->head_first;
    const size_t head_rows = a->head_rows;
    st = gd_response_init(&c->response_head, head_rows > 0 ? head_rows : 1, err);
    if (st != GD_OK)
        return st;
    c->response_head.rows = head_rows;
    for (size_t j = 0; j < head_rows; j++) {
        c->response_head.t_s[j] = a->head.t[j];
        for (int k = 0; k < GD_SIGNAL_COUNT; k++)
            c->response_head.signal[k][j] = a->head.x[k][j];
    }
    c->response_head.dt_row_s = a->dt_row;
    c->response_head.steady_begin = steady_begin - a->head_first;
    return GD_OK;
}

void gdr_response_acc_fini(gdr_response_acc *a)
{
    free(a->env.v);
    free(a->tail.t);
    free(a->head.t);
    a->env.v = NULL;
    a->tail.t = a->head.t = NULL;
}
