/* gd_montecarlo.c — the plan of a [montecarlo NAME] section, its samples
 * and their solve, one alone or a block of consecutive ones in the lanes
 * of the batched RK4 (geardyn/montecarlo.h); the whole section in process
 * (gd_montecarlo_run, in blocks per thread).
 *
 * The generator. SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable
 * pseudorandom number generators", OOPSLA) is a counter passed through a
 * mixing function: its n-th output from seed s is mix(s + n G), G the
 * golden-ratio increment 0x9e3779b97f4a7c15. Used as a hash of a counter:
 *   key seed      k_j    = mix(seed + (j + 1) G)      (output j + 1 from seed)
 *   sample draw   x_ij   = mix(k_j + (i + 1) G)       (output i + 1 from k_j)
 *   u_ij = ((x_ij >> 11) + 0.5) 2^-53, in (0, 1), exact in a double.
 * Latin hypercube (McKay, Beckman & Conover 1979): the stratum of sample i
 * for key j is pi_j(i), pi_j a bijection of 0..N-1: a four-round Feistel
 * network on 2h bits (2^2h >= N, round keys mix(mix(k_j ^ T) + (r + 1) G),
 * T a constant) with cycle walking (re-encrypt while >= N; a bijection on
 * 0..N-1 since the network is one on 0..2^2h-1), and u = (pi_j(i) + u_ij) / N.
 * Everything is integer arithmetic and one division: the same bits on any
 * machine, and any process computes any sample alone.
 *
 * The inverse CDFs: GSL's gsl_cdf_ugaussian_Pinv (normal), and for
 * truncnormal MEAN SD LOW HIGH the same between the bounds' CDF values,
 * taken from the upper tail (Q, Qinv) when LOW is above the mean so that
 * no digits cancel; the result is clamped into [LOW, HIGH] against the
 * last-bit rounding of the inverse.
 *
 * A sample is the base case with each drawn key set as a case file would
 * (gd_casefile_apply_override, the value as %.17g text in the key's unit),
 * resolved and solved streaming: summary.json's figures (gd_summary_acc,
 * the tracks of F_n and delta alone) and its periodicity class (the same
 * plan as a case's analysis) from the rows, no response kept, no file
 * unless save_responses. A block's samples are prepared together, step
 * together in gd_solve_batch's lanes, each into its own sink, and are
 * finished one by one; gd_solve_batch gives gd_solve_stream's bits, so a
 * row does not depend on the block, the lanes or the thread. Not here:
 * which process solves which block (gd_shard.c, cli/gd_cli_mpi.c).
 */
#include "geardyn/montecarlo.h"

#include <assert.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "gd_atomic_file.h"
#include "gd_casedir.h"
#include "gd_clock.h"
#include "gd_montecarlo_impl.h"
#include "gd_output.h"
#include "gd_parallel.h"
#include "gd_periodicity.h"
#include "gd_pipeline.h"
#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "geardyn/study.h"
#include "geardyn/summary.h"

#define GOLDEN 0x9e3779b97f4a7c15ULL
#define FEISTEL_TAG 0x6a09e667f3bcc909ULL   /* sqrt(2)'s fraction, as SHA-256's H0 */

static uint64_t mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static const char *const output_names[GD_MC_OUTPUTS] = {
    "dynamic_factor",        "F_n_max_N",         "delta_rms_m",
    "delta_p2p_m",           "contact_loss_time_fraction", "backside_time_fraction"};

const char *gd_mc_output_name(int output)
{
    return output >= 0 && output < GD_MC_OUTPUTS ? output_names[output] : NULL;
}

/* ---- the plan ---------------------------------------------------------- */

gd_status gd_mc_plan_make(const gd_case_list *list, size_t section, gd_mc_plan **out,
                          gd_error *err)
{
    assert(list != NULL && out != NULL && section < list->n_montecarlo);
    *out = NULL;
    const gd_mc_spec *s = &list->montecarlo[section];
    assert(s->base_case < list->count);
    gd_mc_plan *p = calloc(1, sizeof *p);
    if (p == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "montecarlo '%s': out of memory", s->name);
    p->spec = *s;
    p->base = list->cases[s->base_case];
    snprintf(p->base.id, sizeof p->base.id, "%s", s->name);
    p->base.omit_response = false;
    p->report = list->report;
    gd_model m;
    gd_error e;
    gd_error_init(&e);
    gd_status st = gd_model_resolve(&p->base, &m, &e);
    if (st != GD_OK) {
        gd_error_set(err, st, "%s:%d: montecarlo '%s': the base case does not resolve: %s",
                     p->base.source_path, s->line, s->name, e.message);
        free(p);
        return st;
    }
    gd_model_fini(&m);
    const size_t N = s->samples;
    unsigned bits = 2;
    while (bits < 64 && (N - 1) >> bits != 0)
        bits++;
    bits += bits & 1u;
    p->half_bits = bits / 2;
    p->half_mask = (1ULL << p->half_bits) - 1;
    for (size_t j = 0; j < s->n_inputs; j++) {
        const uint64_t k = mix(s->seed + (uint64_t)(j + 1) * GOLDEN);
        p->key_seed[j] = k;
        for (int r = 0; r < MC_FEISTEL_ROUNDS; r++)
            p->round_key[j][r] = mix(mix(k ^ FEISTEL_TAG) + ((uint64_t)r + 1) * GOLDEN);
        const gd_mc_input *in = &s->input[j];
        if (in->distribution == GD_MC_TRUNCNORMAL) {
            const double a = (in->parameter[2] - in->parameter[0]) / in->parameter[1];
            const double b = (in->parameter[3] - in->parameter[0]) / in->parameter[1];
            p->upper_tail[j] = a > 0.0;
            p->cdf_lo[j] = a > 0.0 ? gsl_cdf_ugaussian_Q(a) : gsl_cdf_ugaussian_P(a);
            p->cdf_hi[j] = a > 0.0 ? gsl_cdf_ugaussian_Q(b) : gsl_cdf_ugaussian_P(b);
        }
    }
    *out = p;
    return GD_OK;
}

void gd_mc_plan_free(gd_mc_plan *p) { free(p); }
size_t gd_mc_plan_samples(const gd_mc_plan *p) { return p->spec.samples; }
size_t gd_mc_plan_inputs(const gd_mc_plan *p) { return p->spec.n_inputs; }
const gd_mc_spec *gd_mc_plan_spec(const gd_mc_plan *p) { return &p->spec; }

/* ---- sampling ---------------------------------------------------------- */

static double unit(uint64_t x) { return ((double)(x >> 11) + 0.5) * 0x1p-53; }

static uint64_t feistel(const gd_mc_plan *p, size_t j, uint64_t x)
{
    uint64_t l = x >> p->half_bits, r = x & p->half_mask;
    for (int k = 0; k < MC_FEISTEL_ROUNDS; k++) {
        const uint64_t t = l ^ (mix(r ^ p->round_key[j][k]) & p->half_mask);
        l = r;
        r = t;
    }
    return (l << p->half_bits) | r;
}

size_t gd_mc_stratum(const gd_mc_plan *p, size_t i, size_t j)
{
    assert(i < p->spec.samples && j < p->spec.n_inputs);
    uint64_t x = (uint64_t)i;
    do
        x = feistel(p, j, x);
    while (x >= (uint64_t)p->spec.samples);
    return (size_t)x;
}

double gd_mc_uniform(const gd_mc_plan *p, size_t i, size_t j)
{
    assert(i < p->spec.samples && j < p->spec.n_inputs);
    const double v = unit(mix(p->key_seed[j] + (uint64_t)(i + 1) * GOLDEN));
    if (p->spec.design == GD_MC_RANDOM)
        return v;
    const double N = (double)p->spec.samples;
    double u = ((double)gd_mc_stratum(p, i, j) + v) / N;
    /* (N - 1 + v) / N rounds to 1 for a large N: keep u inside (0, 1). */
    if (!(u < 1.0))
        u = 1.0 - 0x1p-54;
    return u;
}

double gd_mc_draw(const gd_mc_plan *p, size_t i, size_t j)
{
    const gd_mc_input *in = &p->spec.input[j];
    const double u = gd_mc_uniform(p, i, j), *a = in->parameter;
    switch (in->distribution) {
    case GD_MC_NORMAL:
        return a[0] + a[1] * gsl_cdf_ugaussian_Pinv(u);
    case GD_MC_UNIFORM: {
        const double x = a[0] + u * (a[1] - a[0]);
        return x > a[1] ? a[1] : x;
    }
    default: {
        const double q = p->cdf_lo[j] + u * (p->cdf_hi[j] - p->cdf_lo[j]);
        const double z = p->upper_tail[j] ? gsl_cdf_ugaussian_Qinv(q) : gsl_cdf_ugaussian_Pinv(q);
        const double x = a[0] + a[1] * z;
        return x < a[2] ? a[2] : x > a[3] ? a[3] : x;
    }
    }
}

/* ---- samples ----------------------------------------------------------- */

typedef struct {
    size_t steady_begin;
    gd_summary_acc acc;
    size_t keep_begin, first_row;
    double t_first_s;
    double *keep[GD_PERIODICITY_SIGNALS];
    const gd_signal *psig;
    gd_output_csv *csv;
} sample_sink;

static gd_status sink_row(const gd_row *row, void *ctx, gd_error *err)
{
    sample_sink *k = ctx;
    if (k->csv != NULL) {
        gd_status st =
            gd_output_csv_row_te(k->csv, row->index, row->t_s, row->signal, row->te_m, err);
        if (st != GD_OK)
            return st;
    }
    const size_t i = row->index;
    /* The figures of samples.csv need F_n's max and delta's rms and range
     * alone (the contact shares come from the steps): the other tracks
     * would be most of a sample's time. */
    if (i >= k->steady_begin)
        gd_summary_acc_add_some(&k->acc, row->signal, row->te_m,
                                (1u << GD_SIG_F_N) | (1u << GD_SIG_DELTA));
    if (i == k->first_row)
        k->t_first_s = row->t_s;
    if (i >= k->keep_begin)
        for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
            k->keep[q][i - k->keep_begin] = row->signal[k->psig[q]];
    return GD_OK;
}

static void fail_row(gd_mc_row *row)
{
    for (int o = 0; o < GD_MC_OUTPUTS; o++)
        row->output[o] = NAN;
    snprintf(row->periodicity, sizeof row->periodicity, "%s", "failed");
    row->ok = false;
}

/* A sample in flight. prepare: drawn, its case resolved, its sink set up
 * and its response.csv open; then solved alone (gd_solve_stream) or in a
 * lane of gd_solve_batch beside others, each into its own sink; finish:
 * the periodicity class and the summary's figures into the row, or the
 * failure. The three steps are apart so that a block of samples can share
 * the lanes; a sample's bits do not depend on which way it was solved. */
typedef struct {
    const gd_mc_plan *p;
    size_t i;
    gd_mc_row *row;
    gd_error *err;
    gd_case_spec *spec;
    gd_model m;
    bool resolved;               /* m to be freed */
    bool prepared;               /* ready to solve: plan, buf, k (and csv) set */
    bool prefix;                 /* a failure's message gets the sample's prefix */
    gd_periodicity_plan plan;
    double *buf;                 /* the kept rows, then the classifier's scratch */
    size_t n_keep, keep_begin;
    sample_sink k;
    gd_output_csv csv;
} sample_job;

static void job_init(sample_job *j, const gd_mc_plan *p, size_t i, gd_mc_row *row,
                     gd_error *err)
{
    memset(j, 0, sizeof *j);
    j->p = p;
    j->i = i;
    j->row = row;
    j->err = err;
    memset(row, 0, sizeof *row);
    row->sample = i;
}

/* Up to the solve. On failure j->prepared stays false (finish tidies up). */
static gd_status prepare(sample_job *j, const char *save_dir)
{
    const gd_mc_plan *p = j->p;
    gd_error *e = j->err;
    j->spec = malloc(sizeof *j->spec);
    if (j->spec == NULL)
        return gd_error_set(e, GD_ERR_NOMEM, "montecarlo '%s': sample %zu: out of memory",
                            p->spec.name, j->i);
    *j->spec = p->base;
    for (size_t q = 0; q < p->spec.n_inputs; q++)
        j->row->input[q] = gd_mc_draw(p, j->i, q);
    j->prefix = true;
    gd_status st = GD_OK;
    for (size_t q = 0; q < p->spec.n_inputs && st == GD_OK; q++) {
        char text[40];
        snprintf(text, sizeof text, "%.17g", j->row->input[q]);
        st = gd_casefile_apply_override(j->spec, p->spec.input[q].key, text, e);
    }
    if (st != GD_OK)
        return st;
    char csv_path[GD_ATOMIC_PATH_MAX];
    if (save_dir != NULL) {
        /* The folder's own failures are the machine's, told as they are. */
        j->prefix = false;
        char dir[GD_ATOMIC_PATH_MAX];
        if ((size_t)snprintf(dir, sizeof dir, "%s/sample-%05zu", save_dir, j->i) >=
                sizeof dir ||
            (size_t)snprintf(csv_path, sizeof csv_path, "%s/response.csv", dir) >=
                sizeof csv_path)
            return gd_error_set(e, GD_ERR_IO, "'%s': path too long", save_dir);
        st = gd_atomic_file_mkdirs(dir, e);
        if (st != GD_OK)
            return st;
        j->prefix = true;
    }
    st = gd_model_resolve(j->spec, &j->m, e);
    if (st != GD_OK)
        return st;
    j->resolved = true;
    const gd_model *m = &j->m;
    gd_solve_layout layout;
    st = gd_solve_layout_of(m, &layout, e);
    if (st != GD_OK)
        return st;
    const size_t mp = m->spec.spectrum_periods > 0 ? (size_t)m->spec.spectrum_periods : 0;
    st = gd_periodicity_plan_make(layout.rows, layout.steady_begin, layout.dt_row_s,
                                  m->mesh_period_s, mp > 0 ? mp + 1 : 0, &j->plan, e);
    if (st != GD_OK)
        return st;
    const gd_periodicity_plan *plan = &j->plan;
    j->keep_begin = plan->keep_begin < layout.rows ? plan->keep_begin : layout.rows;
    const size_t keep_rows = layout.rows - j->keep_begin;
    j->n_keep = GD_PERIODICITY_SIGNALS * keep_rows;
    const size_t n_scratch = GD_PERIODICITY_SIGNALS * (plan->samples + 1);
    if (keep_rows > (SIZE_MAX / sizeof(double) - n_scratch) / GD_PERIODICITY_SIGNALS)
        return gd_error_set(e, GD_ERR_NOMEM, "%zu rows do not fit in memory", keep_rows);
    j->buf = malloc((j->n_keep + n_scratch + 1) * sizeof *j->buf);
    if (j->buf == NULL)
        return gd_error_set(e, GD_ERR_NOMEM, "out of memory for %zu rows", keep_rows);
    sample_sink *k = &j->k;
    k->steady_begin = layout.steady_begin;
    gd_summary_acc_init(&k->acc, m);
    k->keep_begin = j->keep_begin;
    k->first_row = plan->first_row;
    k->t_first_s = (double)plan->first_row * plan->dt_row_s;
    k->psig = gd_periodicity_signals();
    for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
        k->keep[q] = j->buf + (size_t)q * keep_rows;
    if (save_dir != NULL) {
        st = gd_output_csv_open_te(&j->csv, csv_path, gd_model_has_excitation(m), e);
        if (st != GD_OK)
            return st;
        k->csv = &j->csv;
    }
    j->prepared = true;
    return GD_OK;
}

/* Whether a failed solve is the sample's (values that do not resolve
 * together, an unphysical stiffness, a divergence, ...) and not the
 * machine's (memory, files). */
static bool sample_fault(gd_status st) { return st != GD_ERR_NOMEM && st != GD_ERR_IO; }

/* After the solve (st its status, stats its statistics; st is the
 * preparation's when that failed): the row, everything freed. Returns as
 * gd_mc_solve_sample. */
static gd_status finish(sample_job *j, gd_status st, const gd_solve_stats *stats)
{
    gd_error *e = j->err;
    if (j->prepared) {
        sample_sink *k = &j->k;
        if (st == GD_OK)
            gd_summary_acc_set_contact(&k->acc, &stats->contact);
        if (k->csv != NULL)
            st = gd_output_csv_end(&j->csv, st, e);
        gd_periodicity per;
        if (st == GD_OK) {
            const double *x[GD_PERIODICITY_SIGNALS];
            for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
                x[q] = k->keep[q];
            st = gd_periodicity_classify_rows(&j->plan, x, j->keep_begin, k->t_first_s,
                                              j->buf + j->n_keep, &per, e);
        }
        if (st == GD_OK) {
            gd_summary sm;
            gd_summary_acc_finish(&k->acc, &j->m, &sm);
            gd_mc_row *row = j->row;
            row->output[GD_MC_OUT_DYNAMIC_FACTOR] = sm.dynamic_factor;
            row->output[GD_MC_OUT_F_N_MAX] = sm.steady[GD_SIG_F_N].max;
            row->output[GD_MC_OUT_DELTA_RMS] = sm.steady[GD_SIG_DELTA].rms;
            row->output[GD_MC_OUT_DELTA_P2P] = sm.steady[GD_SIG_DELTA].p2p;
            row->output[GD_MC_OUT_CONTACT_LOSS] = sm.loss_fraction;
            row->output[GD_MC_OUT_BACKSIDE] = sm.backside_fraction;
            snprintf(row->periodicity, sizeof row->periodicity, "%s", per.class_name);
            row->ok = true;
        }
    }
    free(j->buf);
    j->buf = NULL;
    if (j->resolved)
        gd_model_fini(&j->m);
    j->resolved = false;
    free(j->spec);
    j->spec = NULL;
    if (st == GD_OK)
        return GD_OK;
    fail_row(j->row);
    if (!j->prefix)
        return st;
    const gd_mc_plan *p = j->p;
    char msg[GD_ERROR_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", e->message);
    gd_error_init(e);
    gd_error_set(e, st, "%s:%d: montecarlo '%s': sample %zu: %s",
                 p->casefile[0] != '\0' ? p->casefile : p->base.source_path, p->spec.line,
                 p->spec.name, j->i, msg);
    return sample_fault(st) ? GD_OK : st;
}

/* A prepared sample solved on the scalar path, then finished. */
static gd_status solve_alone(sample_job *j)
{
    gd_solve_stats stats;
    const gd_status st = gd_solve_stream(&j->m, NULL, sink_row, &j->k, &stats, j->err);
    return finish(j, st, &stats);
}

gd_status gd_mc_solve_sample(const gd_mc_plan *p, size_t i, const char *save_dir,
                             gd_mc_row *row, gd_error *err)
{
    assert(p != NULL && row != NULL && i < p->spec.samples);
    gd_error local;
    gd_error_init(&local);
    sample_job j;
    job_init(&j, p, i, row, err != NULL ? err : &local);
    const gd_status st = prepare(&j, save_dir);
    return st == GD_OK ? solve_alone(&j) : finish(&j, st, NULL);
}

static bool lanes_valid(int lanes)
{
    return lanes == 0 || lanes == 1 || lanes == 2 || lanes == 4 || lanes == 8;
}

gd_status gd_mc_solve_block(const gd_mc_plan *p, size_t first, size_t count,
                            const char *save_dir, int lanes, gd_mc_row *rows, gd_status *st,
                            gd_error *err)
{
    assert(p != NULL && rows != NULL && st != NULL && err != NULL);
    assert(count >= 1 && count <= GD_MC_BLOCK_MAX && first + count <= p->spec.samples);
    /* About 19 kB a sample (its model, its response.csv writer): on the
     * heap, not on a caller's thread stack. */
    sample_job *job = lanes_valid(lanes) ? malloc(count * sizeof *job) : NULL;
    for (size_t k = 0; k < count; k++) {
        gd_error_init(&err[k]);
        memset(&rows[k], 0, sizeof rows[k]);
        rows[k].sample = first + k;
        if (job != NULL) {
            job_init(&job[k], p, first + k, &rows[k], &err[k]);
            continue;
        }
        fail_row(&rows[k]);
        if (lanes_valid(lanes))
            st[k] = gd_error_set(&err[k], GD_ERR_NOMEM,
                                 "montecarlo '%s': sample %zu: out of memory", p->spec.name,
                                 first + k);
        else
            st[k] = gd_error_set(&err[k], GD_ERR_INPUT,
                                 "montecarlo '%s': batch lanes %d (GD_BATCH_LANES or "
                                 "gd_mc_options.batch_lanes: 0, 1, 2, 4 or 8)",
                                 p->spec.name, lanes);
    }
    if (job == NULL)
        return st[0];
    const int w = lanes == 0 ? GD_BATCH_LANES_DEFAULT : lanes;
    if (w <= 1 || count < 2) {
        /* One at a time: a sample in memory at once, as gd_mc_solve_sample. */
        for (size_t k = 0; k < count; k++) {
            st[k] = prepare(&job[k], save_dir);
            st[k] = st[k] == GD_OK ? solve_alone(&job[k]) : finish(&job[k], st[k], NULL);
        }
    } else {
        bool lane[GD_MC_BLOCK_MAX];
        size_t nb = 0;
        for (size_t k = 0; k < count; k++) {
            st[k] = prepare(&job[k], save_dir);
            lane[k] = st[k] == GD_OK && gd_rk4_batch_supports(&job[k].m);
            nb += lane[k];
        }
        /* Alone on the lanes, a sample runs faster on the scalar path. */
        gd_batch_case bc[GD_MC_BLOCK_MAX];
        size_t idx[GD_MC_BLOCK_MAX], n = 0;
        for (size_t k = 0; k < count; k++) {
            if (lane[k] && nb >= 2) {
                bc[n] = (gd_batch_case){.model = &job[k].m, .sink = sink_row,
                                        .ctx = &job[k].k};
                idx[n++] = k;
            } else if (st[k] == GD_OK) {
                st[k] = solve_alone(&job[k]);
            } else {
                st[k] = finish(&job[k], st[k], NULL);
            }
        }
        if (n > 0) {
            /* The narrowest width that holds the samples, so that no lane
             * runs empty (more samples than lanes: a lane that finishes
             * takes the next). */
            const int fit = n <= 2 ? 2 : n <= 4 ? 4 : 8;
            gd_error berr;
            gd_error_init(&berr);
            const gd_status bst = gd_solve_batch(bc, n, fit < w ? fit : w, &berr);
            const gd_solve_stats zero = {0};
            for (size_t b = 0; b < n; b++) {
                sample_job *j = &job[idx[b]];
                if (bst != GD_OK)
                    *j->err = berr;
                else if (bc[b].status != GD_OK)
                    *j->err = bc[b].err;
                st[idx[b]] = finish(j, bst == GD_OK ? bc[b].status : bst,
                                    bst == GD_OK ? &bc[b].stats : &zero);
            }
        }
    }
    free(job);
    for (size_t k = 0; k < count; k++)
        if (st[k] != GD_OK)
            return st[k];
    return GD_OK;
}

/* ---- the whole section ------------------------------------------------- */

void gd_mc_options_default(gd_mc_options *opt)
{
    /* GD_BATCH_LANES read as the study reads it. */
    gd_study_options so;
    gd_study_options_default(&so);
    opt->jobs = 1;
    opt->batch_lanes = so.batch_lanes;
}

typedef struct {
    const gd_mc_plan *plan;
    gd_mc_row *rows;
    gd_status *st;
    gd_error *err;               /* per worker: GD_MC_BLOCK_MAX each */
    char **sample_msg;           /* per sample: the failure, or NULL */
    const char *save_dir;
    int lanes;
    size_t group;                /* samples per block */
    gd_mc_progress_fn progress;
    void *user;
    size_t done, failed;
    gd_status first;
    gd_error first_err;
    double t0;
} run_ctx;

static size_t block_count(const run_ctx *c, size_t g)
{
    const size_t first = g * c->group, N = c->plan->spec.samples;
    return N - first < c->group ? N - first : c->group;
}

static void work(size_t g, int worker, void *ctx)
{
    run_ctx *c = ctx;
    const size_t first = g * c->group, n = block_count(c, g);
    gd_error *e = &c->err[(size_t)worker * GD_MC_BLOCK_MAX];
    (void)gd_mc_solve_block(c->plan, first, n, c->save_dir, c->lanes, &c->rows[first],
                            &c->st[first], e);
    for (size_t k = 0; k < n; k++) {
        if (c->rows[first + k].ok)
            continue;
        const size_t len = strlen(e[k].message);
        c->sample_msg[first + k] = malloc(len + 1);
        if (c->sample_msg[first + k] != NULL)
            memcpy(c->sample_msg[first + k], e[k].message, len + 1);
    }
}

static void done_sample(run_ctx *c, size_t i)
{
    c->done = i + 1;
    if (c->st[i] != GD_OK && c->first == GD_OK) {
        c->first = c->st[i];
        gd_error_init(&c->first_err);
        gd_error_set(&c->first_err, c->st[i], "%s",
                     c->sample_msg[i] != NULL ? c->sample_msg[i] : "out of memory");
    }
    if (!c->rows[i].ok)
        c->failed++;
    if (c->progress == NULL)
        return;
    const double t = gd_clock_seconds() - c->t0;
    if (!c->rows[i].ok && c->st[i] == GD_OK) {
        gd_mc_event ev = {GD_MC_SAMPLE_FAILED, c->plan->spec.name, i,      c->done,
                          c->plan->spec.samples, c->failed, t, c->sample_msg[i]};
        c->progress(&ev, c->user);
    }
    gd_mc_event ev = {GD_MC_SAMPLE, c->plan->spec.name, i, c->done, c->plan->spec.samples,
                      c->failed, t, NULL};
    c->progress(&ev, c->user);
}

/* A block's samples told in sample order, once it and every earlier block
 * are done (gd_parallel_run's order). */
static void done(size_t g, void *ctx)
{
    run_ctx *c = ctx;
    for (size_t k = 0, n = block_count(c, g); k < n; k++)
        done_sample(c, g * c->group + k);
}

static void tell(const run_ctx *c, gd_mc_event_kind kind, const char *name, const char *msg)
{
    if (c->progress == NULL)
        return;
    gd_mc_event ev = {kind, name, 0, c->done, c->plan != NULL ? c->plan->spec.samples : 0,
                      c->failed, gd_clock_seconds() - c->t0, msg};
    c->progress(&ev, c->user);
}

gd_status gd_montecarlo_run(const char *casefile, const gd_case_list *list, size_t section,
                            int jobs, const char *out_dir, gd_mc_progress_fn progress,
                            void *user, gd_error *err)
{
    gd_mc_options opt;
    gd_mc_options_default(&opt);
    opt.jobs = jobs;
    return gd_montecarlo_run_ex(casefile, list, section, &opt, out_dir, progress, user, err);
}

gd_status gd_montecarlo_run_ex(const char *casefile, const gd_case_list *list, size_t section,
                               const gd_mc_options *opt, const char *out_dir,
                               gd_mc_progress_fn progress, void *user, gd_error *err)
{
    assert(list != NULL && section < list->n_montecarlo && out_dir != NULL && opt != NULL);
    const gd_mc_spec *s = &list->montecarlo[section];
    run_ctx c;
    memset(&c, 0, sizeof c);
    c.progress = progress;
    c.user = user;
    c.t0 = gd_clock_seconds();
    gd_error e;
    gd_error_init(&e);
    gd_mc_plan *plan = NULL;
    gd_status st = GD_OK;
    if (!lanes_valid(opt->batch_lanes))
        st = gd_error_set(&e, GD_ERR_INPUT,
                          "montecarlo '%s': batch lanes %d (GD_BATCH_LANES or "
                          "gd_mc_options.batch_lanes: 0, 1, 2, 4 or 8)",
                          s->name, opt->batch_lanes);
    if (st == GD_OK)
        st = gd_mc_plan_make(list, section, &plan, &e);
    if (st == GD_OK && casefile != NULL)
        snprintf(plan->casefile, sizeof plan->casefile, "%s", casefile);
    c.plan = plan;
    const size_t N = s->samples;
    const int jobs = opt->jobs;
    const int workers = jobs < 1 ? 1 : jobs > GD_PARALLEL_MAX_JOBS ? GD_PARALLEL_MAX_JOBS : jobs;
    c.lanes = opt->batch_lanes;
    /* Each worker's even share in one block when it fits, as the study's
     * groups (gd_pipeline_group_size); 1 on the scalar path. */
    c.group = gd_pipeline_group_size(N, workers,
                                     c.lanes == 0 ? GD_BATCH_LANES_DEFAULT : c.lanes);
    if (c.group > GD_MC_BLOCK_MAX)
        c.group = GD_MC_BLOCK_MAX;
    if (c.group < 1)
        c.group = 1;
    if (st == GD_OK) {
        c.rows = malloc(N * sizeof *c.rows);
        c.st = malloc(N * sizeof *c.st);
        c.sample_msg = calloc(N, sizeof *c.sample_msg);
        c.err = calloc((size_t)workers * GD_MC_BLOCK_MAX, sizeof *c.err);
        if (c.rows == NULL || c.st == NULL || c.sample_msg == NULL || c.err == NULL)
            st = gd_error_set(&e, GD_ERR_NOMEM, "montecarlo '%s': out of memory for %zu samples",
                              s->name, N);
    }
    gd_casedir cd;
    bool begun = false;
    if (st == GD_OK) {
        st = gd_casedir_begin(&cd, out_dir, s->name, &e);
        begun = st == GD_OK;
    }
    if (st == GD_OK) {
        c.save_dir = s->save_responses ? cd.tmp_path : NULL;
        const gd_parallel_loop loop = {NULL, work, done, &c};
        st = gd_parallel_run((N + c.group - 1) / c.group, workers, &loop, &e);
    }
    if (st == GD_OK && c.first != GD_OK) {
        st = c.first;
        e = c.first_err;
    }
    char path[GD_ATOMIC_PATH_MAX];
    if (st == GD_OK &&
        (size_t)snprintf(path, sizeof path, "%s/samples.csv", cd.tmp_path) >= sizeof path)
        st = gd_error_set(&e, GD_ERR_IO, "'%s': path too long", cd.tmp_path);
    if (st == GD_OK)
        st = gd_mc_write_samples(plan, c.rows, N, path, &e);
    if (st == GD_OK)
        st = gd_mc_write_statistics(plan, c.rows, N, cd.tmp_path, &e);
    if (st == GD_OK)
        st = gd_mc_write_params(plan, cd.tmp_path, &e);
    if (st == GD_OK)
        st = gd_casedir_commit(&cd, &e);
    else if (begun)
        gd_casedir_abort(&cd);
    if (st == GD_OK)
        tell(&c, GD_MC_WROTE, s->name, NULL);
    else
        tell(&c, GD_MC_FAILED, s->name, e.message);
    if (c.sample_msg != NULL)
        for (size_t i = 0; i < N; i++)
            free(c.sample_msg[i]);
    free(c.sample_msg);
    free(c.rows);
    free(c.st);
    free(c.err);
    gd_mc_plan_free(plan);
    if (st != GD_OK && err != NULL)
        *err = e;
    return st;
}
