/* geardyn/montecarlo.h — Monte Carlo tolerance studies: the [montecarlo
 * NAME] sections of a case file (gd_mc_spec, geardyn/casefile.h), each a
 * base case whose drawn keys take `samples` values, every sample solved as
 * a case of its own (no continuation), reduced to a row of figures, and
 * the rows to statistics (README.md, "Output files", Monte Carlo folders):
 * OUT/<NAME>/samples.csv, statistics.json, params.json (of the base case).
 *
 * Sampling (README, case-file reference, [montecarlo NAME]): the value of
 * drawn key j in sample i is a pure function of (seed, i, j): a uniform
 * u in (0, 1) from SplitMix64's output function applied to a counter
 * hashed from the three, then the distribution's inverse CDF
 * (gsl_cdf_ugaussian_Pinv for normal and, between the bounds' CDF values,
 * truncnormal). latin_hypercube (McKay, Beckman & Conover 1979,
 * Technometrics 21(2)) replaces u by (pi_j(i) + u) / N, pi_j a permutation
 * of 0..N-1 per key made from the seed alone (a Feistel bijection with
 * cycle walking), so that any process computes any sample alone: the same
 * samples on any machine, thread, rank or shard count.
 *
 * The split is for shards and MPI ranks: solve any subset of samples
 * (gd_mc_solve_sample, or a run of consecutive ones in the lanes of the
 * batched RK4: gd_mc_solve_block, the same bits), write those rows (gd_mc_write_samples), read rows
 * back (gd_mc_read_samples, the same bits: %.17g), and compute the
 * statistics from any joined set of rows (gd_mc_write_statistics: the same
 * bytes for the same rows in any order). gd_montecarlo_run does the whole
 * section in one process. Not here: printing (progress goes through the
 * callback), figures, the report.
 */
#ifndef GEARDYN_MONTECARLO_H
#define GEARDYN_MONTECARLO_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/casefile.h"
#include "geardyn/export.h"
#include "geardyn/status.h"

/* The numeric outputs of a sample, in samples.csv's column order:
 * dynamic_factor, F_n_max_N, delta_rms_m, delta_p2p_m,
 * contact_loss_time_fraction, backside_time_fraction (summary.json's
 * figures of the steady window), then the periodicity class. */
#define GD_MC_OUTPUTS 6
enum {
    GD_MC_OUT_DYNAMIC_FACTOR,
    GD_MC_OUT_F_N_MAX,
    GD_MC_OUT_DELTA_RMS,
    GD_MC_OUT_DELTA_P2P,
    GD_MC_OUT_CONTACT_LOSS,
    GD_MC_OUT_BACKSIDE
};

/* The column names of the outputs ("dynamic_factor", ...); static strings. */
GD_API const char *gd_mc_output_name(int output);

/* The confidence level of every interval of statistics.json. */
#define GD_MC_CONFIDENCE 0.95

/* The resolved base case and the section: what every sample needs. Opaque;
 * read-only once made, so any number of threads may solve from it. */
typedef struct gd_mc_plan gd_mc_plan;

/* Makes the plan of list->montecarlo[section]: its base case resolved once
 * (GD_ERR_INPUT or the resolve's status when it does not, err naming the
 * file, the section and why) and the Latin hypercube's keys. The plan
 * copies what it needs: list may be freed after. */
GD_API gd_status gd_mc_plan_make(const gd_case_list *list, size_t section, gd_mc_plan **out,
                                 gd_error *err);
GD_API void gd_mc_plan_free(gd_mc_plan *p);
GD_API size_t gd_mc_plan_samples(const gd_mc_plan *p);
/* The drawn keys (samples.csv's input columns), and each one's spec. */
GD_API size_t gd_mc_plan_inputs(const gd_mc_plan *p);
GD_API const gd_mc_spec *gd_mc_plan_spec(const gd_mc_plan *p);

/* The uniform number in (0, 1) that sample i of drawn key j is made from
 * (after the Latin hypercube's stratum, if any), and the value drawn, in
 * the key's case-file unit. Pure functions of (seed, design, N, i, j). */
GD_API double gd_mc_uniform(const gd_mc_plan *p, size_t i, size_t j);
GD_API double gd_mc_draw(const gd_mc_plan *p, size_t i, size_t j);
/* The Latin hypercube's stratum of sample i for key j: pi_j(i) in 0..N-1
 * (a permutation of the samples for each j). */
GD_API size_t gd_mc_stratum(const gd_mc_plan *p, size_t i, size_t j);

/* One solved sample. ok false: the sample did not resolve or diverged;
 * its outputs are NaN and periodicity "failed". */
typedef struct {
    size_t sample;
    double input[GD_MC_MAX_INPUTS];     /* the drawn values, case-file units */
    double output[GD_MC_OUTPUTS];
    char periodicity[24];               /* gd_periodicity's class name, or "failed" */
    bool ok;
} gd_mc_row;

/* Solves sample i (< samples) into *row. Thread-safe; allocates only for
 * the call; the row's bits depend on (plan, i) alone. A sample that does
 * not resolve or diverges is no error: GD_OK with row->ok false and err
 * set to why (when err is not NULL): "FILE:LINE: montecarlo 'NAME':
 * sample I: why", LINE the section header's. save_dir not NULL: also writes the
 * sample's response.csv into save_dir/sample-NNNNN/ (its number, at least
 * five digits). Other statuses: out of memory, or a file not written. */
GD_API gd_status gd_mc_solve_sample(const gd_mc_plan *p, size_t i, const char *save_dir,
                                    gd_mc_row *row, gd_error *err);

/* The most samples gd_mc_solve_block takes (GD_PIPELINE_GROUP_MAX, the
 * cases a study's thread holds in flight). */
#define GD_MC_BLOCK_MAX 16

/* Solves samples first .. first + count - 1 (1 <= count <= GD_MC_BLOCK_MAX)
 * on this thread: rows[k], st[k] and err[k] are sample first + k's, as
 * gd_mc_solve_sample gives them (the same bits). Those the batched RK4
 * takes (gd_rk4_batch_supports) are solved together in the lanes of
 * gd_solve_batch, `lanes` wide (0: GD_BATCH_LANES_DEFAULT; 1: every
 * sample alone, one at a time), the others (the adaptive method) and a
 * sample that would be alone on the lanes on the scalar path. With lanes
 * the block's samples are in memory together (their models, kept rows and,
 * with save_dir, open response.csv). Returns GD_OK when every st[k] is,
 * else the first that is not; a lane width not 0, 1, 2, 4 or 8: nothing
 * solved, every sample GD_ERR_INPUT. */
GD_API gd_status gd_mc_solve_block(const gd_mc_plan *p, size_t first, size_t count,
                                   const char *save_dir, int lanes, gd_mc_row *rows,
                                   gd_status *st, gd_error *err);

/* Writes rows[0..n) (any order, any subset of the samples) to path
 * atomically, sorted by sample: the header, then one line per row,
 * numbers %.17g, a failed sample's outputs empty. GD_ERR_INPUT on a
 * sample given twice or out of range. */
GD_API gd_status gd_mc_write_samples(const gd_mc_plan *p, const gd_mc_row *rows, size_t n,
                                     const char *path, gd_error *err);

/* Reads a samples.csv of this plan into *rows (malloc'd, the caller frees)
 * and *n, in file order. GD_ERR_INPUT naming path:line when the header is
 * not this plan's, a field does not parse, or a sample is out of range. */
GD_API gd_status gd_mc_read_samples(const gd_mc_plan *p, const char *path, gd_mc_row **rows,
                                    size_t *n, gd_error *err);

/* Writes dir/statistics.json from rows[0..n) (any order; sorted by sample
 * first, so the same rows give the same bytes): README, Output files,
 * statistics.json. GD_ERR_INPUT on a sample given twice. */
GD_API gd_status gd_mc_write_statistics(const gd_mc_plan *p, const gd_mc_row *rows, size_t n,
                                        const char *dir, gd_error *err);

/* Writes dir/params.json: the base case's, as a case folder's. */
GD_API gd_status gd_mc_write_params(const gd_mc_plan *p, const char *dir, gd_error *err);

/* What the progress callback of gd_montecarlo_run is told. */
typedef enum {
    GD_MC_SAMPLE,        /* samples 0..done-1 are solved */
    GD_MC_SAMPLE_FAILED, /* sample `sample` failed: message (the run goes on) */
    GD_MC_WROTE,         /* the folder was written */
    GD_MC_FAILED         /* the section failed: message */
} gd_mc_event_kind;

typedef struct {
    gd_mc_event_kind kind;
    const char *name;          /* the section's */
    size_t sample;             /* SAMPLE_FAILED */
    size_t done, total;        /* samples solved so far (in order), and N */
    size_t failed;             /* samples failed so far */
    double elapsed_s;          /* wall time since the section started */
    const char *message;       /* SAMPLE_FAILED, FAILED */
} gd_mc_event;

/* Never called by two threads at once; SAMPLE events in sample order. */
typedef void (*gd_mc_progress_fn)(const gd_mc_event *ev, void *user);

/* Runs list->montecarlo[section] into out_dir/<name>/ whole (a temporary
 * folder renamed into place; an old folder replaced only when every file
 * is written): the samples `jobs` at once (<= 1: on the calling thread;
 * the files are the same bytes whatever jobs is), then samples.csv,
 * statistics.json, params.json, and with save_responses the samples'
 * response.csv. casefile: the path the samples' messages name (NULL: the
 * base case's source_path, the path the case file was loaded from). Failed samples are told (SAMPLE_FAILED), written as
 * failed rows and left out of the statistics: no error. Returns GD_OK
 * when the folder was written, else the first failure (err). */
GD_API gd_status gd_montecarlo_run(const char *casefile, const gd_case_list *list,
                                   size_t section, int jobs, const char *out_dir,
                                   gd_mc_progress_fn progress, void *user, gd_error *err);

/* What gd_montecarlo_run_ex may change. */
typedef struct {
    int jobs;           /* threads solving samples at once; <= 1: the calling thread */
    int batch_lanes;    /* samples each thread solves at once in the lanes of the
                         * batched RK4 (gd_mc_solve_block): 2, 4 or 8; 0 the
                         * default (GD_BATCH_LANES_DEFAULT); 1 every sample
                         * alone on the scalar path. The same bytes whatever
                         * it is (timings apart) */
} gd_mc_options;

/* jobs 1; batch_lanes 0, or GD_BATCH_LANES as gd_study_options_default
 * reads it (geardyn/study.h; a value that is not a lane width makes the
 * run fail with GD_ERR_INPUT naming it). */
GD_API void gd_mc_options_default(gd_mc_options *opt);

/* gd_montecarlo_run with options: the samples in blocks of up to
 * GD_MC_BLOCK_MAX (each thread's even share when it fits, as a study's
 * groups), each block by gd_mc_solve_block. gd_montecarlo_run is this with
 * gd_mc_options_default's options and its jobs. */
GD_API gd_status gd_montecarlo_run_ex(const char *casefile, const gd_case_list *list,
                                      size_t section, const gd_mc_options *opt,
                                      const char *out_dir, gd_mc_progress_fn progress,
                                      void *user, gd_error *err);

#endif
