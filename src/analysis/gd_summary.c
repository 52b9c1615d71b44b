/* gd_summary.c — steady-state figures of a response, as summary.json states
 * them (README, Output files, "summary.json"):
 *
 *   over rows i >= steady_begin (t >= t_steady), n of them:
 *     mean = (1/n) sum x_i,   rms = sqrt((1/n) sum x_i^2)  (not the std. deviation)
 *     p2p  = max - min          (also of te_m = e(t_i) when the model has an excitation)
 *     dynamic_factor    = max F_n / F_static,  F_static = T_p / (R_p cos b)
 *                         (min F_n / F_static for T_p < 0; NaN for T_p = 0)
 *     mesh_frequency_Hz = 1 / T_m
 *   over the steady steps (gd_contact_time, filled by the solver), x = delta - e:
 *     loss_fraction     = time{|x| <= D} / window     (teeth apart)
 *     backside_fraction = time{x < -D} / window       (back flanks in contact)
 *     impacts per mesh period on each flank, and their class (MODEL: drive
 *     side = x rising through +D, back side = x falling through -D)
 *   A response or a row stream without the solver's contact (built by
 *   hand, read back from a file) gets the shares and impacts of its rows.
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
#include <stdint.h>
#include <string.h>

/* fmin and fmax as glibc's x86-64 ones give them (minsd / maxsd after a
 * NaN test: the second argument when equal, so fmin(-0, +0) = +0, and the
 * other argument when one is NaN), inline. Why: GCC calls them (their NaN
 * rule is not minsd's), and the calls on every row of every signal were
 * a fiftieth of `run` (callgrind; README, Speed). The same bits as the
 * library for every pair of finite, infinite, signed-zero or NaN
 * arguments, a NaN result being a NaN (checked on all pairs of 0, -0,
 * +-1, +-inf, +-NaN, a subnormal and 5 by a throwaway program, not in the
 * suite; test_stream compares the two summaries that use them). */
static inline double min_of(double a, double b)
{
    return isnan(b) ? a : (a < b ? a : b);
}

static inline double max_of(double a, double b)
{
    return isnan(b) ? a : (a > b ? a : b);
}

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
        lo = min_of(lo, x[i]);
        hi = max_of(hi, x[i]);
        csum_add(&sum, x[i]);
    }
    double dn = (double)n;
    double amax = max_of(fabs(lo), fabs(hi));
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

const char *gd_impact_class_name(gd_impact_class c)
{
    switch (c) {
    case GD_IMPACT_NONE: return "no impact";
    case GD_IMPACT_SINGLE_SIDED: return "single-sided";
    case GD_IMPACT_DOUBLE_SIDED: return "double-sided";
    }
    return "unknown";
}

/* The shares, impacts and their class from a solve's contact. */
static void contact_figures(const gd_model *m, const gd_contact_time *c, gd_summary *out)
{
    out->contact_from_steps = true;
    if (!(c->window_s > 0.0)) {
        out->loss_fraction = out->backside_fraction = NAN;
        out->drive_impacts_per_mesh_period = out->back_impacts_per_mesh_period = NAN;
        out->impacts = GD_IMPACT_NONE;
        return;
    }
    out->loss_fraction = c->gap_s / c->window_s;
    out->backside_fraction = c->back_s / c->window_s;
    const double periods = c->window_s / m->mesh_period_s;
    out->drive_impacts_per_mesh_period = (double)c->drive_impacts / periods;
    out->back_impacts_per_mesh_period = (double)c->back_impacts / periods;
    out->impacts = c->drive_impacts > 0 && c->back_impacts > 0 ? GD_IMPACT_DOUBLE_SIDED
                   : c->drive_impacts > 0 || c->back_impacts > 0 ? GD_IMPACT_SINGLE_SIDED
                                                                 : GD_IMPACT_NONE;
}

/* Row-sample fallback (no solve's steps): shares of rows; the impacts are
 * not known (NaN), as gd_summary_acc_finish has them. */
typedef struct {
    size_t rows, loss, back;
} row_contact;

static void row_contact_add(row_contact *c, double D, double x)
{
    if (fabs(x) <= D)
        c->loss++;
    else if (x < -D)
        c->back++;
    c->rows++;
}

static void row_contact_figures(const row_contact *c, gd_summary *out)
{
    out->contact_from_steps = false;
    out->loss_fraction = c->rows > 0 ? (double)c->loss / (double)c->rows : NAN;
    out->backside_fraction = c->rows > 0 ? (double)c->back / (double)c->rows : NAN;
    out->drive_impacts_per_mesh_period = out->back_impacts_per_mesh_period = NAN;
    out->impacts = GD_IMPACT_NONE;
}

static void track_finish(double sum_s, double sum_c, double sq_s, double sq_c, int sq_exp,
                         double lo, double hi, size_t n, gd_stats *o);

/* e(t) at a row, as response.csv's te_m has it. */
static double te_at(const gd_model *m, double t)
{
    double e = 0.0, e_dot;
    if (gd_model_has_excitation(m))
        gd_model_excitation(m, t / m->mesh_period_s, &e, &e_dot);
    return e;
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
    /* Coast (T_p < 0): the same ratio for the back flanks, min(F_n) / F_static
     * (both negative). Unloaded (T_p = 0): no static force, not finite (NaN;
     * summary.json writes null). */
    if (f_static > 0.0)
        out->dynamic_factor = out->steady[GD_SIG_F_N].max / f_static;
    else if (f_static < 0.0)
        out->dynamic_factor = out->steady[GD_SIG_F_N].min / f_static;
    else
        out->dynamic_factor = NAN;
}

void gd_summary_compute(const gd_model *m, const gd_response *r, gd_summary *out)
{
    assert(m != NULL && r != NULL && out != NULL);
    size_t begin = r->steady_begin < r->rows ? r->steady_begin : r->rows;
    size_t n = r->rows - begin;
    out->steady_rows = n;

    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        stats_of(r->signal[s] != NULL ? r->signal[s] + begin : NULL, n, &out->steady[s]);

    /* te_m through the streaming sums, row by row: the bits the streamed
     * summary gives (no column of e is stored to take stats_of over). */
    out->has_te = gd_model_has_excitation(m);
    gd_summary_acc te;
    gd_summary_acc_init(&te, m);
    row_contact rc = {0};
    const double D = m->backlash_half_m;
    for (size_t i = 0; i < n; i++) {
        const double e = out->has_te ? te_at(m, r->t_s[begin + i]) : 0.0;
        double zero[GD_SIGNAL_COUNT] = {0};
        if (out->has_te)
            gd_summary_acc_add_te(&te, zero, e);
        row_contact_add(&rc, D, r->signal[GD_SIG_DELTA][begin + i] - e);
    }
    if (out->has_te) {
        gd_summary tmp;
        gd_summary_acc_finish(&te, m, &tmp);
        out->te = tmp.te;
    } else {
        /* e = 0 at every row, as the streaming sums have it. */
        track_finish(0.0, 0.0, 0.0, 0.0, 0, 0.0, 0.0, n, &out->te);
    }
    if (r->contact.valid)
        contact_figures(m, &r->contact, out);
    else
        row_contact_figures(&rc, out);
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
    acc->te_sq_exp = EXP_UNSET;
    acc->backlash_half_m = m->backlash_half_m;
}

/* 2^k for |k| < POW2_PLAIN from its bits (pow2_plain(k)): normal, and
 * exact. */
#define POW2_PLAIN 1000
static inline bool pow2_plain(int k)
{
    return k > -POW2_PLAIN && k < POW2_PLAIN;
}

static inline double pow2i(int k)
{
    const uint64_t bits = (uint64_t)(k + 1023) << 52;
    double d;
    memcpy(&d, &bits, sizeof d);
    return d;
}

/* The running sums of one signal (the fields of gd_summary_acc). */
typedef struct {
    double *sum_s, *sum_c, *sq_s, *sq_c, *lo, *hi;
    int *sq_exp;
} track;

static void track_add(const track *k, bool first, double x)
{
    if (first)
        *k->lo = *k->hi = x;
    *k->lo = min_of(*k->lo, x);
    *k->hi = max_of(*k->hi, x);
    csum sum = {*k->sum_s, *k->sum_c};
    csum_add(&sum, x);
    *k->sum_s = sum.s, *k->sum_c = sum.c;

    const double amax = max_of(fabs(*k->lo), fabs(*k->hi));
    int e = *k->sq_exp;
    /* Why the two shortcuts: frexp and ldexp on every row of every signal
     * were an eighth of `run`'s instructions (callgrind; README, Speed).
     * frexp's ea exceeds e exactly when amax >= 2^e (amax lies in
     * [2^(ea-1), 2^ea)), so below 2^e nothing changes and frexp is not
     * needed; x 2^-e by a multiplication is ldexp's value, both being the
     * correctly rounded x 2^-e. Outside |e| < POW2_PLAIN (and for the two
     * markers, which lie there) the library does both, as before. */
    if (amax > 0.0 && isfinite(amax) && !(pow2_plain(e) && amax < pow2i(e))) {
        int ea;
        frexp(amax, &ea);
        if (e == EXP_UNSET) {
            e = ea;
        } else if (e == NAN_SEEN) {
            e = ea;
            *k->sq_s = *k->sq_c = NAN;   /* as stats_of: the NaN was summed */
        } else if (ea > e) {
            *k->sq_s = ldexp(*k->sq_s, -2 * (ea - e));
            *k->sq_c = ldexp(*k->sq_c, -2 * (ea - e));
            e = ea;
        }
    }
    if (e != EXP_UNSET && e != NAN_SEEN) {
        csum sq = {*k->sq_s, *k->sq_c};
        const double u = pow2_plain(e) ? x * pow2i(-e) : ldexp(x, -e);
        csum_add(&sq, u * u);
        *k->sq_s = sq.s, *k->sq_c = sq.c;
    } else if (isnan(x)) {
        e = NAN_SEEN;
    }
    *k->sq_exp = e;
}

static void track_finish(double sum_s, double sum_c, double sq_s, double sq_c, int sq_exp,
                         double lo, double hi, size_t n, gd_stats *o)
{
    if (n == 0) {
        o->mean = o->rms = o->p2p = o->min = o->max = NAN;
        return;
    }
    const double dn = (double)n;
    const double amax = max_of(fabs(lo), fabs(hi));
    double rms = 0.0;
    if (amax > 0.0 && isfinite(amax))
        rms = ldexp(sqrt((sq_s + sq_c) / dn), sq_exp);
    else if (!isfinite(amax))
        rms = amax;
    o->mean = (sum_s + sum_c) / dn;
    o->rms = rms;
    o->min = lo;
    o->max = hi;
    o->p2p = hi - lo;
}

void gd_summary_acc_add_te(gd_summary_acc *acc, const double *signal, double te_m)
{
    gd_summary_acc_add_some(acc, signal, te_m, GD_SUMMARY_ALL);
}

void gd_summary_acc_add_some(gd_summary_acc *acc, const double *signal, double te_m,
                             unsigned mask)
{
    assert(acc != NULL && signal != NULL);
    const bool first = acc->rows == 0;
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        if (!(mask & (1u << s)))
            continue;
        const track k = {&acc->sum_s[s], &acc->sum_c[s], &acc->sq_s[s], &acc->sq_c[s],
                         &acc->lo[s],    &acc->hi[s],    &acc->sq_exp[s]};
        track_add(&k, first, signal[s]);
    }
    if (mask & GD_SUMMARY_TE) {
        const track t = {&acc->te_sum_s, &acc->te_sum_c, &acc->te_sq_s, &acc->te_sq_c,
                         &acc->te_lo,    &acc->te_hi,    &acc->te_sq_exp};
        track_add(&t, first, te_m);
    }
    /* The row fallback of the contact figures (gd_summary_acc_set_contact
     * replaces it): shares of rows, on x = delta - e. */
    const double x = signal[GD_SIG_DELTA] - te_m, D = acc->backlash_half_m;
    if (fabs(x) <= D)
        acc->loss++;
    else if (x < -D)
        acc->back++;
    acc->rows++;
}

void gd_summary_acc_add(gd_summary_acc *acc, const double *signal)
{
    gd_summary_acc_add_te(acc, signal, 0.0);
}

void gd_summary_acc_set_contact(gd_summary_acc *acc, const gd_contact_time *contact)
{
    assert(acc != NULL && contact != NULL);
    acc->contact = *contact;
}

void gd_summary_acc_finish(const gd_summary_acc *acc, const gd_model *m, gd_summary *out)
{
    assert(acc != NULL && m != NULL && out != NULL);
    const size_t n = acc->rows;
    out->steady_rows = n;
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        track_finish(acc->sum_s[s], acc->sum_c[s], acc->sq_s[s], acc->sq_c[s], acc->sq_exp[s],
                     acc->lo[s], acc->hi[s], n, &out->steady[s]);
    out->has_te = gd_model_has_excitation(m);
    track_finish(acc->te_sum_s, acc->te_sum_c, acc->te_sq_s, acc->te_sq_c, acc->te_sq_exp,
                 acc->te_lo, acc->te_hi, n, &out->te);
    if (acc->contact.valid) {
        contact_figures(m, &acc->contact, out);
    } else {
        const row_contact rc = {n, acc->loss, acc->back};
        row_contact_figures(&rc, out);
    }
    finish_common(m, out);
}
