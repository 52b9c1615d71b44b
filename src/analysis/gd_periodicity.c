/* gd_periodicity.c — Poincaré-section classification of the steady
 * response (definitions and thresholds in gd_periodicity.h).
 *
 * Deliberately simple: distances to an n-cycle in the sup norm, no
 * Lyapunov exponents or correlation dimensions. Telling period-n from
 * "not periodic" and "still settling" is what the report needs; deciding
 * between quasi-periodic and chaotic is not attempted.
 */
#include "gd_periodicity.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const gd_signal sampled[GD_PERIODICITY_SIGNALS] = {
    GD_SIG_Y_P, GD_SIG_Z_P, GD_SIG_Y_G, GD_SIG_Z_G, GD_SIG_DELTA,
};

/* Column names, from the contract's list (for messages). */
static const char *const column[GD_SIGNAL_COUNT] = {
#define GD_COLUMN_NAME(name, col) col,
    GD_SIGNAL_LIST(GD_COLUMN_NAME)
#undef GD_COLUMN_NAME
};

const gd_signal *gd_periodicity_signals(void)
{
    return sampled;
}

/* Samples at rows u_j = steady_begin + j T_m / dt that lie within the rows. */
static size_t sample_count(size_t rows, size_t steady_begin, double rpp)
{
    if (rows == 0 || steady_begin >= rows)
        return 0;
    double last = (double)(rows - 1 - steady_begin);
    return (size_t)floor(last / rpp + 1e-9) + 1;
}

gd_status gd_periodicity_plan_make(size_t rows, size_t steady_begin, double dt_row_s,
                                   double mesh_period_s, size_t max_samples,
                                   gd_periodicity_plan *out, gd_error *err)
{
    assert(out != NULL);
    memset(out, 0, sizeof *out);
    if (!(mesh_period_s > 0.0) || !(dt_row_s > 0.0))
        return gd_error_set(err, GD_ERR_INPUT,
                            "periodicity: mesh period %g s and row spacing %g s must be > 0",
                            mesh_period_s, dt_row_s);
    out->rows = rows;
    out->steady_begin = steady_begin;
    out->dt_row_s = dt_row_s;
    out->mesh_period_s = mesh_period_s;
    out->rows_per_period = mesh_period_s / dt_row_s;
    const size_t all = sample_count(rows, steady_begin, out->rows_per_period);
    out->j0 = max_samples > 0 && all > max_samples ? all - max_samples : 0;
    out->samples = all - out->j0;
    out->first_row = steady_begin;
    if (out->j0 > 0)
        out->first_row =
            (size_t)floor((double)steady_begin + (double)out->j0 * out->rows_per_period + 1e-9);
    out->keep_begin = out->first_row > 0 ? out->first_row - 1 : 0;
    return GD_OK;
}

size_t gd_periodicity_scratch_size(const gd_response *r, double mesh_period_s)
{
    assert(r != NULL);
    if (!(mesh_period_s > 0.0) || !(r->dt_row_s > 0.0))
        return 0;
    return GD_PERIODICITY_SIGNALS
           * sample_count(r->rows, r->steady_begin, mesh_period_s / r->dt_row_s);
}
static double spread_of_cycle(const double *s, size_t P, int n)
{
    double worst = 0.0;
    for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++) {
        const double *x = s + (size_t)q * P;
        for (int r = 0; r < n; r++) {
            double sum = 0.0;
            size_t cnt = 0;
            for (size_t j = (size_t)r; j < P; j += (size_t)n) {
                sum += x[j];
                cnt++;
            }
            double c = sum / (double)cnt;
            for (size_t j = (size_t)r; j < P; j += (size_t)n) {
                double d = fabs(x[j] - c);
                if (d > worst)
                    worst = d;
            }
        }
    }
    return worst;
}

/* max over j in [j0, j1) of ||s_(j+n) - s_j||_inf. */
static double max_change(const double *s, size_t P, int n, size_t j0, size_t j1)
{
    double worst = 0.0;
    for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++) {
        const double *x = s + (size_t)q * P;
        for (size_t j = j0; j < j1; j++) {
            double d = fabs(x[j + (size_t)n] - x[j]);
            if (d > worst)
                worst = d;
        }
    }
    return worst;
}

gd_status gd_periodicity_classify_rows(const gd_periodicity_plan *plan,
                                       const double *const x_rows[GD_PERIODICITY_SIGNALS],
                                       size_t row0, double t_first_s, double *scratch,
                                       gd_periodicity *out, gd_error *err)
{
    assert(plan != NULL && x_rows != NULL && out != NULL && row0 <= plan->keep_begin);
    memset(out, 0, sizeof *out);
    out->decay_ratio = -1.0;
    for (int n = 0; n <= GD_PERIODICITY_MAX_N; n++)
        out->spread_n[n] = -1.0;
    const size_t rows = plan->rows, j0 = plan->j0;
    double rpp = plan->rows_per_period;
    size_t P = plan->samples;
    out->samples = P;
    out->mesh_period_s = plan->mesh_period_s;
    out->t_begin_s = t_first_s;
    out->t_steady_s = out->t_begin_s;
    if (P < 2) {
        out->cls = GD_TOO_SHORT;
        snprintf(out->class_name, sizeof out->class_name, "too short");
        return GD_OK;
    }
    assert(scratch != NULL);

    for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++) {
        /* x[i] for absolute rows i >= row0 (the pointer is never formed
         * below the caller's array). */
        const double *xr = x_rows[q];
#define X(i) xr[(i) - row0]
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = plan->first_row; i < rows; i++) {
            if (!isfinite(X(i)))
                return gd_error_set(err, GD_ERR_INPUT, "periodicity: %s row %zu is %g",
                                    column[sampled[q]], i, X(i));
            if (X(i) < lo)
                lo = X(i);
            if (X(i) > hi)
                hi = X(i);
        }
        /* Floored at a millionth of the level (header): round-off about a
         * rest state must not be its own yardstick. */
        double scale = fmax(hi - lo, GD_PERIODICITY_LEVEL_FLOOR * fmax(fabs(lo), fabs(hi)));
        double *s = scratch + (size_t)q * P;
        for (size_t j = 0; j < P; j++) {
            double u = (double)plan->steady_begin + (double)(j0 + j) * rpp;
            size_t i = (size_t)floor(u + 1e-9);
            double f = u - (double)i;
            double v = X(i);
            if (f > 1e-9 && i >= 1 && i + 2 < rows) {
                /* Cubic Lagrange through rows i-1..i+2: its error,
                 * ~(2 pi h / rows per period)^4 / 24 of a harmonic h, stays
                 * well under GD_PERIODICITY_TOL at 40 rows per period, where
                 * linear interpolation (~(2 pi / 40)^2 / 8 = 3e-3) would not. */
                double lm = -f * (f - 1.0) * (f - 2.0) / 6.0;
                double l0 = (f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0;
                double l1 = -(f + 1.0) * f * (f - 2.0) / 2.0;
                double l2 = (f + 1.0) * f * (f - 1.0) / 6.0;
                v = lm * X(i - 1) + l0 * X(i) + l1 * X(i + 1) + l2 * X(i + 2);
            } else if (f > 1e-9 && i + 1 < rows) {
                v += f * (X(i + 1) - X(i));
            }
#undef X
            /* Constant signals carry no information on the period. */
            s[j] = scale > 0.0 ? (v - lo) / scale : 0.0;
        }
    }

    double best = INFINITY;
    for (int n = 1; n <= GD_PERIODICITY_MAX_N; n++) {
        if (P < 2 * (size_t)n)
            break;
        out->spread_n[n] = spread_of_cycle(scratch, P, n);
        if (out->spread_n[n] < best)
            best = out->spread_n[n];
        if (out->n == 0 && out->spread_n[n] <= GD_PERIODICITY_TOL) {
            out->cls = GD_PERIODIC;
            out->n = n;
            out->spread = out->spread_n[n];
        }
    }
    if (out->n > 0) {
        snprintf(out->class_name, sizeof out->class_name, "period-%d", out->n);
        return GD_OK;
    }
    out->spread = best;

    /* Converging? Compare the successive changes of the first and the last
     * third of the section, for each candidate period. */
    double ratio = INFINITY;
    for (int n = 1; n <= GD_PERIODICITY_MAX_N; n++) {
        if (P < (size_t)n + 6)
            break;
        size_t M = P - (size_t)n;
        size_t third = M / 3;
        double first = max_change(scratch, P, n, 0, third);
        double last = max_change(scratch, P, n, M - third, M);
        if (first > 0.0 && last / first < ratio)
            ratio = last / first;
    }
    if (isfinite(ratio))
        out->decay_ratio = ratio;
    if (isfinite(ratio) && ratio < GD_PERIODICITY_DECAY) {
        out->cls = GD_NOT_SETTLED;
        snprintf(out->class_name, sizeof out->class_name, "not settled");
    } else {
        out->cls = GD_NOT_PERIODIC;
        snprintf(out->class_name, sizeof out->class_name, "not periodic");
    }
    return GD_OK;
}


gd_status gd_periodicity_classify(const gd_response *r, double mesh_period_s, double *scratch,
                                  gd_periodicity *out, gd_error *err)
{
    assert(r != NULL && out != NULL);
    gd_periodicity_plan plan;
    gd_status st =
        gd_periodicity_plan_make(r->rows, r->steady_begin, r->dt_row_s, mesh_period_s, 0, &plan,
                                 err);
    if (st != GD_OK) {
        memset(out, 0, sizeof *out);
        out->decay_ratio = -1.0;
        for (int n = 0; n <= GD_PERIODICITY_MAX_N; n++)
            out->spread_n[n] = -1.0;
        return st;
    }
    const double *x[GD_PERIODICITY_SIGNALS];
    for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
        x[q] = r->signal[sampled[q]];
    double t_first = (double)r->steady_begin * r->dt_row_s;
    if (r->t_s != NULL && r->steady_begin < r->rows)
        t_first = r->t_s[r->steady_begin];
    return gd_periodicity_classify_rows(&plan, x, 0, t_first, scratch, out, err);
}

const char *gd_periodicity_describe(const gd_periodicity *p, char *buf, size_t size)
{
    assert(p != NULL && buf != NULL);
    switch (p->cls) {
    case GD_PERIODIC:
        snprintf(buf, size, "period-%d: the %zu Poincare samples lie within %.3g of each "
                 "signal's p2p of their %d-cycle", p->n, p->samples, p->spread, p->n);
        break;
    case GD_NOT_SETTLED:
        snprintf(buf, size, "the transient has not died out by t_steady = %g s: the Poincare "
                 "samples still converge (last/first-third change ratio %.3g, spread %.3g of "
                 "p2p); lengthen t_end and t_steady", p->t_steady_s, p->decay_ratio, p->spread);
        break;
    case GD_NOT_PERIODIC:
        snprintf(buf, size, "not periodic within %d mesh periods: the best n-cycle leaves a "
                 "spread of %.3g of p2p (tolerance %g)", GD_PERIODICITY_MAX_N, p->spread,
                 GD_PERIODICITY_TOL);
        break;
    case GD_TOO_SHORT:
        snprintf(buf, size, "the steady window holds %zu mesh period sample(s): too short to "
                 "classify; lengthen t_end", p->samples);
        break;
    }
    return buf;
}
