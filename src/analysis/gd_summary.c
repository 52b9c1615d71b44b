/* gd_summary.c — steady-state figures of a response, as summary.json states
 * them (README, Output files, "summary.json"):
 *
 *   over rows i >= steady_begin (t >= t_steady), n of them:
 *     mean = (1/n) sum x_i,   rms = sqrt((1/n) sum x_i^2)  (not the std. deviation)
 *     p2p  = max - min
 *     loss_fraction     = #{|delta_i| <= D} / n     (teeth apart)
 *     backside_fraction = #{delta_i < -D} / n       (back flanks in contact)
 *     dynamic_factor    = max F_n / F_static,  F_static = T_p / (R_p cos b)
 *     mesh_frequency_Hz = 1 / T_m
 *
 * Sums are compensated (Neumaier's variant of Kahan summation) and taken in
 * row order, so the result is deterministic and its error does not grow
 * with the row count: a million rows of k ~ 5e8 N/m would otherwise lose
 * about six digits of the mean's ripple. The sum of squares is taken of x
 * scaled by a power of two near max|x| (exact scaling), so it neither
 * overflows nor underflows for any finite signal.
 *
 * gd_summary_acc_* give the same figures from rows handed over one at a
 * time (the streamed solve), with the same bits (see the streaming part).
 *
 * Not done here: anything spectral (gd_spectrum.c), any check that the
 * steady window is steady (gd_periodicity.c).
 */
#include "geardyn/summary.h"

#include <assert.h>
#include <limits.h>
#include <math.h>
#include <stdbool.h>
#include <string.h>

/* Neumaier summation: s + c is the sum to about one rounding of the result. */
typedef struct {
    double s, c;
} csum;

static void csum_add(csum *a, double x)
{
    double t = a->s + x;
    if (fabs(a->s) >= fabs(x))
        a->c += (a->s - t) + x;
    else
        a->c += (x - t) + a->s;
    a->s = t;
}

static void stats_of(const double *x, size_t n, gd_stats *out)
{
    if (n == 0) {
        out->mean = out->rms = out->p2p = out->min = out->max = NAN;
        return;
    }
    double lo = x[0], hi = x[0];
    csum sum = {0.0, 0.0};
    for (size_t i = 0; i < n; i++) {
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
        csum_add(&sum, x[i]);
    }
    double dn = (double)n;
    double amax = fmax(fabs(lo), fabs(hi));
    double rms = 0.0;
    if (amax > 0.0 && isfinite(amax)) {
        int e;
        frexp(amax, &e); /* amax in [2^(e-1), 2^e): x * 2^-e in (-1, 1), exact */
        csum sq = {0.0, 0.0};
        for (size_t i = 0; i < n; i++) {
            double u = ldexp(x[i], -e);
            csum_add(&sq, u * u);
        }
        rms = ldexp(sqrt((sq.s + sq.c) / dn), e);
    } else if (!isfinite(amax)) {
        rms = amax; /* Inf or NaN in, the same out: the writer refuses it */
    }
    out->mean = (sum.s + sum.c) / dn;
    out->rms = rms;
    out->min = lo;
    out->max = hi;
    out->p2p = hi - lo;
}

/* mesh_frequency_Hz and dynamic_factor, once steady[] is filled. */
static void finish_common(const gd_model *m, gd_summary *out)
{
    out->mesh_frequency_Hz = 1.0 / m->mesh_period_s;
    /* The contract's F_static (README, Output files) from the torque and
     * the geometry the equations use; m->static_force_N is the same number by
     * construction, but the contract's formula is the definition. */
    double f_static =
        m->pinion.torque_N_m / (m->pinion.mesh_radius_m * cos(m->helix_angle_rad));
    out->dynamic_factor = out->steady[GD_SIG_F_N].max / f_static;
}

void gd_summary_compute(const gd_model *m, const gd_response *r, gd_summary *out)
{
    assert(m != NULL && r != NULL && out != NULL);
    size_t begin = r->steady_begin < r->rows ? r->steady_begin : r->rows;
    size_t n = r->rows - begin;
    out->steady_rows = n;

    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        stats_of(r->signal[s] != NULL ? r->signal[s] + begin : NULL, n, &out->steady[s]);

    const double D = m->backlash_half_m;
    size_t loss = 0, back = 0;
    if (n > 0) {
        const double *delta = r->signal[GD_SIG_DELTA] + begin;
        for (size_t i = 0; i < n; i++) {
            if (fabs(delta[i]) <= D)
                loss++;
            else if (delta[i] < -D)
                back++;
        }
        out->loss_fraction = (double)loss / (double)n;
        out->backside_fraction = (double)back / (double)n;
    } else {
        out->loss_fraction = out->backside_fraction = NAN;
    }
    finish_common(m, out);
}

/* ---- Streaming. The same operations in the same order as stats_of,
 * except that the sum of squares is scaled by 2^-e with e the exponent of
 * the running max|x| rather than the final one, and rescaled (exactly, by
 * a power of two) whenever e grows. Scaling by a power of two commutes
 * with every rounding of Neumaier's sum, u * u, the division by n and the
 * square root while the numbers stay normal, so the result has the same
 * bits. Rows before the first nonzero |x| are zeros (adding 0 changes
 * neither s nor c) or NaN, remembered in sq_exp = NAN_SEEN. */
enum { EXP_UNSET = INT_MIN, NAN_SEEN = INT_MIN + 1 };

void gd_summary_acc_init(gd_summary_acc *acc, const gd_model *m)
{
    assert(acc != NULL && m != NULL);
    memset(acc, 0, sizeof *acc);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        acc->sq_exp[s] = EXP_UNSET;
    acc->backlash_half_m = m->backlash_half_m;
}

void gd_summary_acc_add(gd_summary_acc *acc, const double *signal)
{
    assert(acc != NULL && signal != NULL);
    const bool first = acc->rows == 0;
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        const double x = signal[s];
        if (first)
            acc->lo[s] = acc->hi[s] = x;
        acc->lo[s] = fmin(acc->lo[s], x);
        acc->hi[s] = fmax(acc->hi[s], x);
        csum sum = {acc->sum_s[s], acc->sum_c[s]};
        csum_add(&sum, x);
        acc->sum_s[s] = sum.s, acc->sum_c[s] = sum.c;

        const double amax = fmax(fabs(acc->lo[s]), fabs(acc->hi[s]));
        int e = acc->sq_exp[s];
        if (amax > 0.0 && isfinite(amax)) {
            int ea;
            frexp(amax, &ea);
            if (e == EXP_UNSET) {
                e = ea;
            } else if (e == NAN_SEEN) {
                e = ea;
                acc->sq_s[s] = acc->sq_c[s] = NAN;   /* as stats_of: the NaN was summed */
            } else if (ea > e) {
                acc->sq_s[s] = ldexp(acc->sq_s[s], -2 * (ea - e));
                acc->sq_c[s] = ldexp(acc->sq_c[s], -2 * (ea - e));
                e = ea;
            }
        }
        if (e != EXP_UNSET && e != NAN_SEEN) {
            csum sq = {acc->sq_s[s], acc->sq_c[s]};
            const double u = ldexp(x, -e);
            csum_add(&sq, u * u);
            acc->sq_s[s] = sq.s, acc->sq_c[s] = sq.c;
        } else if (isnan(x)) {
            e = NAN_SEEN;
        }
        acc->sq_exp[s] = e;
    }
    const double delta = signal[GD_SIG_DELTA], D = acc->backlash_half_m;
    if (fabs(delta) <= D)
        acc->loss++;
    else if (delta < -D)
        acc->back++;
    acc->rows++;
}

void gd_summary_acc_finish(const gd_summary_acc *acc, const gd_model *m, gd_summary *out)
{
    assert(acc != NULL && m != NULL && out != NULL);
    const size_t n = acc->rows;
    out->steady_rows = n;
    const double dn = (double)n;
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        gd_stats *o = &out->steady[s];
        if (n == 0) {
            o->mean = o->rms = o->p2p = o->min = o->max = NAN;
            continue;
        }
        const double lo = acc->lo[s], hi = acc->hi[s];
        const double amax = fmax(fabs(lo), fabs(hi));
        double rms = 0.0;
        if (amax > 0.0 && isfinite(amax))
            rms = ldexp(sqrt((acc->sq_s[s] + acc->sq_c[s]) / dn), acc->sq_exp[s]);
        else if (!isfinite(amax))
            rms = amax;
        o->mean = (acc->sum_s[s] + acc->sum_c[s]) / dn;
        o->rms = rms;
        o->min = lo;
        o->max = hi;
        o->p2p = hi - lo;
    }
    if (n > 0) {
        out->loss_fraction = (double)acc->loss / dn;
        out->backside_fraction = (double)acc->back / dn;
    } else {
        out->loss_fraction = out->backside_fraction = NAN;
    }
    finish_common(m, out);
}
