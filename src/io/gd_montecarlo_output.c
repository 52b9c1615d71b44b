/* gd_montecarlo_output.c — the files of a Monte Carlo folder
 * (geardyn/montecarlo.h; README.md, "Output files", Monte Carlo folders):
 * samples.csv written and read back, statistics.json computed from rows,
 * params.json of the base case.
 *
 * Statistics are over the samples that solved (ok) and, per output, over
 * those whose value is finite. Sums are compensated (Neumaier) and taken
 * in sample order after the rows are sorted by sample, so the same rows in
 * any order (a merge of shards, rows read back from samples.csv) give the
 * same bytes.
 *   mean, sd (n - 1 in the denominator), min, max;
 *   quantile p (p = 1, 5, 50, 95, 99 %): x_(k), k = ceil(n p), the
 *     smallest order statistic whose empirical CDF reaches p; its interval
 *     [x_(l), x_(u)] distribution-free from the order statistics (David &
 *     Nagaraja 2003, "Order Statistics", 3rd ed., section 7.1): with B ~
 *     Binomial(n, p), l the largest rank with P(B <= l - 1) <= 0.025 and u
 *     the smallest with P(B <= u - 1) >= 0.975, so that the interval covers
 *     the true quantile with probability >= 0.95 for any continuous
 *     distribution; null where no such rank exists (too few samples);
 *   probabilities: count / n with the Wilson score interval (Wilson 1927,
 *     JASA 22(158)), z = 1.959963984540054;
 *   rank correlations: Spearman's rho, the Pearson correlation of the
 *     mid-ranks (ties share the mean of their ranks), null when either
 *     side is constant.
 * Latin hypercube samples are not independent; the intervals above assume
 * they are, which for a Latin hypercube is conservative for means (McKay
 * et al. 1979 show its variance of a mean is no larger for monotone
 * outputs) and not proven for quantiles (README says so).
 */
#define _POSIX_C_SOURCE 200809L /* getline */
#include "geardyn/montecarlo.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <gsl/gsl_cdf.h>

#include "gd_atomic_file.h"
#include "gd_format.h"
#include "gd_json.h"
#include "gd_montecarlo_impl.h"
#include "gd_output.h"
#include "geardyn/model.h"

#define WILSON_Z 1.959963984540054   /* the standard normal's 97.5 % point */

static const int quantile_percent[] = {1, 5, 50, 95, 99};
#define N_QUANTILES (sizeof quantile_percent / sizeof quantile_percent[0])

/* ---- rows sorted by sample --------------------------------------------- */

static int by_sample(const void *a, const void *b)
{
    const gd_mc_row *x = *(const gd_mc_row *const *)a, *y = *(const gd_mc_row *const *)b;
    return x->sample < y->sample ? -1 : x->sample > y->sample;
}

/* rows[0..n) as pointers sorted by sample (malloc'd); GD_ERR_INPUT on a
 * sample twice or out of range. */
static gd_status sorted_rows(const gd_mc_plan *p, const gd_mc_row *rows, size_t n,
                             const gd_mc_row ***out, gd_error *err)
{
    *out = NULL;
    const gd_mc_row **v = malloc((n ? n : 1) * sizeof *v);
    if (v == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "montecarlo '%s': out of memory for %zu rows",
                            p->spec.name, n);
    for (size_t i = 0; i < n; i++) {
        if (rows[i].sample >= p->spec.samples) {
            free(v);
            return gd_error_set(err, GD_ERR_INPUT,
                                "montecarlo '%s': sample %zu is out of range (%zu samples)",
                                p->spec.name, rows[i].sample, p->spec.samples);
        }
        v[i] = &rows[i];
    }
    qsort(v, n, sizeof *v, by_sample);
    for (size_t i = 1; i < n; i++)
        if (v[i]->sample == v[i - 1]->sample) {
            const size_t s = v[i]->sample;
            free(v);
            return gd_error_set(err, GD_ERR_INPUT, "montecarlo '%s': sample %zu is given twice",
                                p->spec.name, s);
        }
    *out = v;
    return GD_OK;
}

/* ---- samples.csv ------------------------------------------------------- */

static size_t header_of(const gd_mc_plan *p, char *buf, size_t cap)
{
    size_t n = (size_t)snprintf(buf, cap, "sample");
    for (size_t j = 0; j < p->spec.n_inputs && n < cap; j++)
        n += (size_t)snprintf(buf + n, cap - n, ",%s", p->spec.input[j].key);
    for (int o = 0; o < GD_MC_OUTPUTS && n < cap; o++)
        n += (size_t)snprintf(buf + n, cap - n, ",%s", gd_mc_output_name(o));
    if (n < cap)
        n += (size_t)snprintf(buf + n, cap - n, ",periodicity\n");
    return n;
}

#define LINE_MAX_BYTES 2048

/* One row as a line of samples.csv into buf (LINE_MAX_BYTES); its length. */
static size_t line_of(const gd_mc_plan *p, const gd_mc_row *r, char *buf)
{
    size_t n = (size_t)snprintf(buf, LINE_MAX_BYTES, "%zu", r->sample);
    for (size_t j = 0; j < p->spec.n_inputs; j++) {
        buf[n++] = ',';
        if (isfinite(r->input[j]))
            n += gd_format_double17(r->input[j], buf + n);
    }
    for (int o = 0; o < GD_MC_OUTPUTS; o++) {
        buf[n++] = ',';
        if (isfinite(r->output[o]))
            n += gd_format_double17(r->output[o], buf + n);
    }
    n += (size_t)snprintf(buf + n, LINE_MAX_BYTES - n, ",%s\n",
                          r->ok ? r->periodicity : "failed");
    return n;
}

gd_status gd_mc_write_samples(const gd_mc_plan *p, const gd_mc_row *rows, size_t n,
                              const char *path, gd_error *err)
{
    assert(p != NULL && (rows != NULL || n == 0) && path != NULL);
    const gd_mc_row **v;
    gd_status st = sorted_rows(p, rows, n, &v, err);
    if (st != GD_OK)
        return st;
    gd_atomic_blocks b = {0};
    st = gd_atomic_blocks_open(&b, path, LINE_MAX_BYTES, err);
    if (st == GD_OK)
        st = gd_atomic_blocks_add(&b, header_of(p, gd_atomic_blocks_end(&b), LINE_MAX_BYTES),
                                  err);
    for (size_t i = 0; i < n && st == GD_OK; i++)
        st = gd_atomic_blocks_add(&b, line_of(p, v[i], gd_atomic_blocks_end(&b)), err);
    if (st == GD_OK)
        st = gd_atomic_blocks_finish(&b, err);
    if (st == GD_OK)
        st = gd_atomic_file_commit(&b.file, err);
    gd_atomic_blocks_abort(&b);   /* idempotent; after commit it does nothing */
    free(v);
    return st;
}

/* The next comma-separated field of *s (NUL-terminated in place). */
static char *field(char **s)
{
    char *f = *s;
    if (f == NULL)
        return NULL;
    char *c = strchr(f, ',');
    if (c != NULL) {
        *c = '\0';
        *s = c + 1;
    } else {
        *s = NULL;
    }
    return f;
}

static bool number_of(const char *f, bool empty_ok, double *out)
{
    if (*f == '\0') {
        *out = NAN;
        return empty_ok;
    }
    char *end;
    errno = 0;
    *out = strtod(f, &end);
    return *end == '\0' && errno != ERANGE && isfinite(*out);
}

gd_status gd_mc_read_samples(const gd_mc_plan *p, const char *path, gd_mc_row **rows_out,
                             size_t *n_out, gd_error *err)
{
    assert(p != NULL && path != NULL && rows_out != NULL && n_out != NULL);
    *rows_out = NULL;
    *n_out = 0;
    FILE *fp = fopen(path, "r");
    if (fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "'%s': cannot open: %s", path, strerror(errno));
    char want[LINE_MAX_BYTES];
    header_of(p, want, sizeof want);
    char *line = NULL;
    size_t cap = 0, n = 0, rcap = 0;
    gd_mc_row *rows = NULL;
    gd_status st = GD_OK;
    long lineno = 0;
    ssize_t len;
    while (st == GD_OK && (len = getline(&line, &cap, fp)) >= 0) {
        lineno++;
        if (lineno == 1) {
            if (strcmp(line, want) != 0) {
                want[strlen(want) - 1] = '\0';
                st = gd_error_set(err, GD_ERR_INPUT,
                                  "%s:1: the header is not montecarlo '%s''s: expected %s",
                                  path, p->spec.name, want);
            }
            continue;
        }
        if (len == 0 || line[len - 1] != '\n') {
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%ld: the line does not end", path, lineno);
            break;
        }
        line[len - 1] = '\0';
        if (n == rcap) {
            size_t nc = rcap ? 2 * rcap : 1024;
            gd_mc_row *q = realloc(rows, nc * sizeof *q);
            if (q == NULL) {
                st = gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory", path);
                break;
            }
            rows = q;
            rcap = nc;
        }
        gd_mc_row *r = &rows[n];
        memset(r, 0, sizeof *r);
        char *s = line, *f = field(&s), *end;
        errno = 0;
        unsigned long long idx = f != NULL && *f >= '0' && *f <= '9' ? strtoull(f, &end, 10) : 0;
        bool good = f != NULL && *f >= '0' && *f <= '9' && *end == '\0' && errno != ERANGE &&
                    idx < p->spec.samples;
        r->sample = (size_t)idx;
        for (size_t j = 0; good && j < p->spec.n_inputs; j++)
            good = (f = field(&s)) != NULL && number_of(f, false, &r->input[j]);
        for (int o = 0; good && o < GD_MC_OUTPUTS; o++)
            good = (f = field(&s)) != NULL && number_of(f, true, &r->output[o]);
        good = good && s != NULL && strchr(s, ',') == NULL && *s != '\0' &&
               strlen(s) < sizeof r->periodicity;
        if (!good) {
            st = gd_error_set(err, GD_ERR_INPUT,
                              "%s:%ld: not a row of montecarlo '%s' (sample in [0, %zu), %zu "
                              "numbers, the periodicity)",
                              path, lineno, p->spec.name, p->spec.samples,
                              p->spec.n_inputs + GD_MC_OUTPUTS);
            break;
        }
        snprintf(r->periodicity, sizeof r->periodicity, "%s", s);
        r->ok = strcmp(s, "failed") != 0;
        n++;
    }
    if (st == GD_OK && lineno == 0)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: empty (no header)", path);
    if (st == GD_OK && ferror(fp))
        st = gd_error_set(err, GD_ERR_IO, "'%s': read error", path);
    free(line);
    fclose(fp);
    if (st != GD_OK) {
        free(rows);
        return st;
    }
    *rows_out = rows;
    *n_out = n;
    return GD_OK;
}

/* ---- statistics.json --------------------------------------------------- */

/* Neumaier's compensated sum. */
typedef struct {
    double s, c;
} ksum;

static void kadd(ksum *k, double x)
{
    const double t = k->s + x;
    k->c += fabs(k->s) >= fabs(x) ? (k->s - t) + x : (x - t) + k->s;
    k->s = t;
}

static double kval(const ksum *k) { return k->s + k->c; }

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* P(B <= k), B ~ Binomial(n, p). */
static double binom_cdf(size_t k, double p, size_t n)
{
    return gsl_cdf_binomial_P((unsigned int)k, p, (unsigned int)n);
}

/* The interval ranks of quantile p among n (1-based; 0 where none). */
static void quantile_ranks(size_t n, double p, size_t *lo, size_t *hi)
{
    const double a = 0.5 * (1.0 - GD_MC_CONFIDENCE);
    /* l: the largest in [1, n] with F(l - 1) <= a; F increasing in l. */
    *lo = 0;
    if (binom_cdf(0, p, n) <= a) {
        size_t g = 1, b = n + 1;     /* F(g - 1) <= a; b: F(b - 1) > a or b = n + 1 */
        while (b - g > 1) {
            const size_t m = g + (b - g) / 2;
            if (binom_cdf(m - 1, p, n) <= a)
                g = m;
            else
                b = m;
        }
        *lo = g;
    }
    /* u: the smallest in [1, n] with F(u - 1) >= 1 - a. */
    *hi = 0;
    if (n >= 1 && binom_cdf(n - 1, p, n) >= 1.0 - a) {
        size_t g = n, b = 0;         /* F(g - 1) >= 1 - a; b: F(b - 1) < 1 - a or b = 0 */
        while (g - b > 1) {
            const size_t m = b + (g - b) / 2;
            if (binom_cdf(m - 1, p, n) >= 1.0 - a)
                g = m;
            else
                b = m;
        }
        *hi = g;
    }
}

static cJSON *number_pair(double a, double b)
{
    cJSON *arr = cJSON_CreateArray();
    bool ok = gd_json_append(arr, gd_json_number_or_null(a)) &&
              gd_json_append(arr, gd_json_number_or_null(b));
    return gd_json_finish(arr, ok);
}

/* The finite values of output o of the ok rows, in sample order. */
static size_t output_values(const gd_mc_row *const *v, size_t n, int o, double *x)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (v[i]->ok && isfinite(v[i]->output[o]))
            x[m++] = v[i]->output[o];
    return m;
}

static cJSON *output_json(double *x, size_t m)
{
    ksum s = {0, 0};
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < m; i++) {
        kadd(&s, x[i]);
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
    }
    const double mean = m > 0 ? kval(&s) / (double)m : NAN;
    ksum q = {0, 0};
    for (size_t i = 0; i < m; i++)
        kadd(&q, (x[i] - mean) * (x[i] - mean));
    const double sd = m > 1 ? sqrt(kval(&q) / (double)(m - 1)) : NAN;
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add_number(o, "count", (double)m) && gd_json_add_number(o, "mean", mean) &&
              gd_json_add_number(o, "sd", sd) && gd_json_add_number(o, "min", m ? lo : NAN) &&
              gd_json_add_number(o, "max", m ? hi : NAN);
    cJSON *qs = cJSON_CreateObject();
    ok = ok && gd_json_add(o, "quantiles", qs);
    qsort(x, m, sizeof *x, by_value);
    for (size_t k = 0; ok && k < N_QUANTILES; k++) {
        const size_t P = (size_t)quantile_percent[k];
        char key[8];
        snprintf(key, sizeof key, "%zu", P);
        cJSON *e = cJSON_CreateObject();
        ok = gd_json_add(qs, key, e);
        double value = NAN, a = NAN, b = NAN;
        if (m > 0) {
            size_t r = (m * P + 99) / 100;   /* ceil(m P / 100), at least 1 */
            if (r < 1)
                r = 1;
            value = x[r - 1];
            size_t l, u;
            quantile_ranks(m, (double)P / 100.0, &l, &u);
            a = l > 0 ? x[l - 1] : NAN;
            b = u > 0 ? x[u - 1] : NAN;
        }
        ok = ok && gd_json_add_number(e, "value", value) && gd_json_add(e, "ci", number_pair(a, b));
    }
    return gd_json_finish(o, ok);
}

static cJSON *probability_json(size_t count, size_t n, double limit, bool has_limit,
                               bool limit_bool)
{
    const double z = WILSON_Z, nn = (double)n;
    double p = NAN, a = NAN, b = NAN;
    if (n > 0) {
        p = (double)count / nn;
        const double d = 1.0 + z * z / nn;
        const double c = (p + z * z / (2.0 * nn)) / d;
        const double h = z / d * sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn));
        /* exactly 0 and 1 at the ends (c - h is round-off there) */
        a = count == 0 ? 0.0 : fmax(0.0, c - h);
        b = count == n ? 1.0 : fmin(1.0, c + h);
    }
    cJSON *o = cJSON_CreateObject();
    bool ok = true;
    if (has_limit)
        ok = limit_bool ? gd_json_add(o, "limit", cJSON_CreateBool(limit != 0.0))
                        : gd_json_add_number(o, "limit", limit);
    ok = ok && gd_json_add_number(o, "count", (double)count) &&
         gd_json_add_number(o, "samples", (double)n) && gd_json_add_number(o, "p", p) &&
         gd_json_add(o, "ci", number_pair(a, b));
    return gd_json_finish(o, ok);
}

/* A value and its position, for ranking: ordered by value, then position
 * (ties then sit in sample order, which the mid-ranks do not depend on). */
typedef struct {
    double x;
    size_t i;
} ranked;

static int by_ranked(const void *a, const void *b)
{
    const ranked *x = a, *y = b;
    return x->x < y->x ? -1 : x->x > y->x ? 1 : (x->i > y->i) - (x->i < y->i);
}

/* Mid-ranks (1-based) of x[0..m) into r; t is scratch of m. */
static void mid_ranks(const double *x, size_t m, ranked *t, double *r)
{
    for (size_t i = 0; i < m; i++)
        t[i] = (ranked){x[i], i};
    qsort(t, m, sizeof *t, by_ranked);
    for (size_t i = 0; i < m;) {
        size_t j = i + 1;
        while (j < m && t[j].x == t[i].x)
            j++;
        const double mid = 0.5 * ((double)(i + 1) + (double)j);
        for (size_t k = i; k < j; k++)
            r[t[k].i] = mid;
        i = j;
    }
}

static double pearson(const double *a, const double *b, size_t m)
{
    if (m < 2)
        return NAN;
    ksum sa = {0, 0}, sb = {0, 0};
    for (size_t i = 0; i < m; i++) {
        kadd(&sa, a[i]);
        kadd(&sb, b[i]);
    }
    const double ma = kval(&sa) / (double)m, mb = kval(&sb) / (double)m;
    ksum sab = {0, 0}, saa = {0, 0}, sbb = {0, 0};
    for (size_t i = 0; i < m; i++) {
        kadd(&sab, (a[i] - ma) * (b[i] - mb));
        kadd(&saa, (a[i] - ma) * (a[i] - ma));
        kadd(&sbb, (b[i] - mb) * (b[i] - mb));
    }
    const double d = sqrt(kval(&saa) * kval(&sbb));
    return d > 0.0 ? kval(&sab) / d : NAN;
}

static cJSON *correlations_json(const gd_mc_plan *p, const gd_mc_row *const *v, size_t n,
                                double *buf, ranked *t)
{
    /* buf: 4 n doubles, then t */
    double *xi = buf, *xo = buf + n, *ri = buf + 2 * n, *ro = buf + 3 * n;
    cJSON *o = cJSON_CreateObject();
    bool ok = o != NULL;
    for (size_t j = 0; ok && j < p->spec.n_inputs; j++) {
        cJSON *e = cJSON_CreateObject();
        ok = gd_json_add(o, p->spec.input[j].key, e);
        for (int out = 0; ok && out < GD_MC_OUTPUTS; out++) {
            size_t m = 0;
            for (size_t i = 0; i < n; i++)
                if (v[i]->ok && isfinite(v[i]->output[out]) && isfinite(v[i]->input[j])) {
                    xi[m] = v[i]->input[j];
                    xo[m] = v[i]->output[out];
                    m++;
                }
            mid_ranks(xi, m, t, ri);
            mid_ranks(xo, m, t, ro);
            ok = gd_json_add_number(e, gd_mc_output_name(out), pearson(ri, ro, m));
        }
    }
    return gd_json_finish(o, ok);
}

static const char *distribution_name(gd_mc_distribution d)
{
    return d == GD_MC_NORMAL ? "normal" : d == GD_MC_UNIFORM ? "uniform" : "truncnormal";
}

static cJSON *statistics_json(const gd_mc_plan *p, const gd_mc_row *const *v, size_t n,
                              double *buf, ranked *t)
{
    const gd_mc_spec *s = &p->spec;
    size_t solved = 0;
    for (size_t i = 0; i < n; i++)
        solved += v[i]->ok;
    cJSON *o = cJSON_CreateObject();
    bool ok = gd_json_add(o, "name", cJSON_CreateString(s->name)) &&
              gd_json_add_number(o, "samples", (double)n) &&
              gd_json_add_number(o, "failed", (double)(n - solved)) &&
              gd_json_add_number(o, "seed", (double)s->seed) &&
              gd_json_add(o, "design", cJSON_CreateString(s->design == GD_MC_RANDOM
                                                               ? "random"
                                                               : "latin_hypercube")) &&
              gd_json_add_number(o, "confidence", GD_MC_CONFIDENCE);
    cJSON *inputs = cJSON_CreateArray();
    ok = ok && gd_json_add(o, "inputs", inputs);
    for (size_t j = 0; ok && j < s->n_inputs; j++) {
        const gd_mc_input *in = &s->input[j];
        cJSON *e = cJSON_CreateObject();
        ok = gd_json_append(inputs, e) && gd_json_add(e, "key", cJSON_CreateString(in->key)) &&
             gd_json_add(e, "distribution",
                         cJSON_CreateString(distribution_name(in->distribution))) &&
             gd_json_add(e, "parameters", gd_json_number_array(in->parameter, in->n_parameters));
    }
    cJSON *outs = cJSON_CreateObject();
    ok = ok && gd_json_add(o, "outputs", outs);
    for (int k = 0; ok && k < GD_MC_OUTPUTS; k++) {
        const size_t m = output_values(v, n, k, buf);
        ok = gd_json_add(outs, gd_mc_output_name(k), output_json(buf, m));
    }
    cJSON *probs = cJSON_CreateObject();
    ok = ok && gd_json_add(o, "probabilities", probs);
    size_t loss = 0, df_over = 0, df_n = 0;
    const double df_max = p->report.dynamic_factor_max;
    for (size_t i = 0; i < n; i++) {
        if (!v[i]->ok)
            continue;
        loss += v[i]->output[GD_MC_OUT_CONTACT_LOSS] > 0.0;
        const double df = v[i]->output[GD_MC_OUT_DYNAMIC_FACTOR];
        if (isfinite(df)) {
            df_n++;
            df_over += df > df_max;
        }
    }
    ok = ok && gd_json_add(probs, "contact_loss", probability_json(loss, solved, 0, false, false));
    if (ok && p->report.review && !isnan(df_max))
        ok = gd_json_add(probs, "review.dynamic_factor_max",
                         probability_json(df_over, df_n, df_max, true, false));
    if (ok && p->report.review && p->report.contact_loss_allowed == 0)
        ok = gd_json_add(probs, "review.contact_loss_allowed",
                         probability_json(loss, solved, 0.0, true, true));
    ok = ok && gd_json_add(o, "rank_correlations", correlations_json(p, v, n, buf, t));
    return gd_json_finish(o, ok);
}

gd_status gd_mc_write_statistics(const gd_mc_plan *p, const gd_mc_row *rows, size_t n,
                                 const char *dir, gd_error *err)
{
    assert(p != NULL && (rows != NULL || n == 0) && dir != NULL);
    char path[GD_ATOMIC_PATH_MAX];
    if ((size_t)snprintf(path, sizeof path, "%s/statistics.json", dir) >= sizeof path)
        return gd_error_set(err, GD_ERR_IO, "'%s': path too long", dir);
    const gd_mc_row **v;
    gd_status st = sorted_rows(p, rows, n, &v, err);
    if (st != GD_OK)
        return st;
    double *buf = malloc((4 * n + 1) * sizeof *buf);
    ranked *t = malloc((n + 1) * sizeof *t);
    if (buf == NULL || t == NULL) {
        free(buf);
        free(t);
        free(v);
        return gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory for %zu rows", path, n);
    }
    cJSON *j = statistics_json(p, v, n, buf, t);
    free(buf);
    free(t);
    free(v);
    st = gd_json_write_file(path, j, err);
    cJSON_Delete(j);
    return st;
}

gd_status gd_mc_write_params(const gd_mc_plan *p, const char *dir, gd_error *err)
{
    assert(p != NULL && dir != NULL);
    char path[GD_ATOMIC_PATH_MAX];
    if ((size_t)snprintf(path, sizeof path, "%s/params.json", dir) >= sizeof path)
        return gd_error_set(err, GD_ERR_IO, "'%s': path too long", dir);
    gd_model m;
    gd_status st = gd_model_resolve(&p->base, &m, err);
    if (st != GD_OK)
        return st;
    st = gd_output_write_params(path, &m, err);
    gd_model_fini(&m);
    return st;
}
