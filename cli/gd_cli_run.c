/* gd_cli_run.c — `geardyn run`: every selected case is resolved first (bad
 * input stops everything before a file is written), then solved, analysed
 * and written, --jobs of them at once (gd_parallel.h: each worker thread
 * with its own spectrum workspace, the cases taken in file order); a case
 * that fails to solve or write is reported and the others go on (exit
 * status 1). What the cases will cost (steps, memory, the output's bytes
 * against the free space) is checked with the case file
 * (gd_cli_load_models).
 *
 * The cases go through the lanes of the batched RK4, each thread's fed
 * from one shared list (gd_pipeline_shared.h: a thread starts on its even
 * share of consecutive cases and, once that is taken, takes from one that
 * is behind); the same bytes: GD_BATCH_LANES=1 solves each alone, a case
 * at a time on each worker (README "Speed").
 *
 * The per-case lines are printed in case order, each when every earlier
 * case has printed, so stderr reads the same whatever --jobs is (only the
 * timings differ); the folders are the same bytes (tests/jobs.cmake).
 *
 * Then the file's [sweep NAME] sections (geardyn/sweep.h; the file is read
 * for them first and every point's model resolved, so a bad one stops
 * everything too), unless --case
 * picked one case: their directions --jobs at once, with one live progress
 * line on a terminal (rewritten with \r) and, on a terminal or not, one
 * closing line per sweep (README, Commands).
 */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "gd_casedir_reaper.h"
#include "gd_cli.h"
#include "gd_parallel.h"
#include "gd_pipeline_shared.h"
#include "geardyn/study.h"

typedef struct {
    gd_status st;
    gd_cli_case_timing t;
    gd_error err;
} case_result;

typedef struct {
    const gd_cli_options *opt;
    const gd_model *models;
    gd_spectrum **ws;        /* one per worker */
    case_result *res;
    size_t failed;
    size_t n, group;         /* cases, and cases per item of the loop */
    int lanes;
    gd_status *st;           /* the shared list's statuses (solve_shared) */
} run_state;

/* Item g: cases g group .. (g + 1) group - 1. */
static void solve_group(size_t g, int worker, void *ctx)
{
    run_state *s = ctx;
    const size_t lo = g * s->group, k = lo + s->group < s->n ? s->group : s->n - lo;
    const gd_model *m[GD_PIPELINE_GROUP_MAX] = {NULL};
    gd_cli_case_timing *t[GD_PIPELINE_GROUP_MAX] = {NULL};
    gd_status st[GD_PIPELINE_GROUP_MAX];
    gd_error *e[GD_PIPELINE_GROUP_MAX] = {NULL};
    for (size_t j = 0; j < k; j++) {
        case_result *r = &s->res[lo + j];
        gd_error_init(&r->err);
        m[j] = &s->models[lo + j], t[j] = &r->t, e[j] = &r->err;
    }
    gd_pipeline_run_group(m, k, s->lanes, s->opt->out_dir, s->opt->window, &s->ws[worker],
                          NULL, NULL, t, st, e);
    for (size_t j = 0; j < k; j++)
        s->res[lo + j].st = st[j];
}

/* In case order, serialised (gd_parallel.h). */
static void print_one(size_t i, void *ctx)
{
    run_state *s = ctx;
    const case_result *r = &s->res[i];
    const gd_model *m = &s->models[i];
    gd_cli_print_case_outcome(m, r->st, &r->t, &r->err);
    if (r->st != GD_OK) {
        s->failed++;
        return;
    }
    if (!s->opt->quiet)
        fprintf(stderr,
                "geardyn: %s: wrote %s/%s/ (params.json, %ssummary.json, "
                "spectrum.csv, modes.json%s; %zu rows, %lu steps; solve %.3f s, analysis "
                "%.3f s, write %.3f s)\n",
                m->spec.id, s->opt->out_dir, m->spec.id,
                !m->spec.omit_response ? "response.csv, " : "",
                m->spec.rating.enabled ? ", rating.json" : "", r->t.rows, r->t.steps,
                r->t.solve_s, r->t.analysis_s, r->t.write_s);
}

/* The cases of models[0..n-1] the lanes take. Fewer than two: each alone
 * on the scalar path, which is faster for a case without company. */
static size_t batched_cases(const gd_model *models, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        k += gd_rk4_batch_supports(&models[i]);
    return k;
}

/* Case i of the shared list, final: its line, in case order. */
static void print_shared(size_t i, void *ctx)
{
    run_state *s = ctx;
    s->res[i].st = s->st[i];
    print_one(i, ctx);
}

/* The cases through the shared list of the lanes (gd_pipeline_shared.h). */
static gd_status solve_shared(run_state *s, int jobs, gd_error *err)
{
    const gd_model **m = calloc(s->n, sizeof *m);
    gd_cli_case_timing **t = calloc(s->n, sizeof *t);
    gd_error **e = calloc(s->n, sizeof *e);
    gd_status *st = calloc(s->n, sizeof *st);
    gd_status rc = GD_OK;
    if (m == NULL || t == NULL || e == NULL || st == NULL) {
        rc = gd_error_set(err, GD_ERR_NOMEM, "out of memory for %zu cases", s->n);
    } else {
        for (size_t i = 0; i < s->n; i++) {
            gd_error_init(&s->res[i].err);
            m[i] = &s->models[i], t[i] = &s->res[i].t, e[i] = &s->res[i].err;
        }
        s->st = st;
        rc = gd_pipeline_run_shared(m, s->n, jobs, s->lanes, s->opt->out_dir, s->opt->window,
                                    s->ws, t, st, e, print_shared, s, err);
    }
    free(m);
    free(t);
    free(e);
    free(st);
    return rc;
}

static void print_group(size_t g, void *ctx)
{
    run_state *s = ctx;
    for (size_t i = g * s->group; i < (g + 1) * s->group && i < s->n; i++)
        print_one(i, ctx);
}

bool gd_cli_batch_lanes(int *lanes)
{
    gd_study_options so;
    gd_study_options_default(&so);
    const int w = so.batch_lanes;
    *lanes = w;
    if (w == 0 || w == 1 || w == 2 || w == 4 || w == 8)
        return true;
    fprintf(stderr, "geardyn run: GD_BATCH_LANES=%s: not 0, 1, 2, 4 or 8\n",
            getenv("GD_BATCH_LANES"));
    return false;
}

int gd_cli_run(int argc, char **argv)
{
    gd_cli_options opt;
    if (!gd_cli_parse(argc, argv, 2, "ocsqwmrjZ", "run", &opt))
        return GD_EXIT_USAGE;
#ifdef GD_MPI
    if (gd_cli_mpi_launched()) /* under mpirun: the items over the ranks */
        return gd_cli_mpi_run(&opt);
#endif
    if (opt.shard != NULL) /* the study's items of one shard (gd_cli_shard.c) */
        return gd_cli_run_shard(&opt);
    /* The file's sweeps, read (and checked) before anything is solved; the
     * cases are read again with their models below. */
    gd_case_list sweeps;
    if (!gd_cli_sweeps_load(&opt, &sweeps))
        return GD_EXIT_USAGE;
    gd_model *models = NULL;
    size_t n = 0;
    if (!gd_cli_load_models(&opt, &models, &n)) {
        gd_case_list_fini(&sweeps);
        return GD_EXIT_USAGE;
    }
    const int jobs = (size_t)opt.jobs > n ? (int)(n ? n : 1) : opt.jobs;
    int lanes;
    if (!gd_cli_batch_lanes(&lanes)) {
        gd_cli_models_free(models, n);
        gd_case_list_fini(&sweeps);
        return GD_EXIT_USAGE;
    }
    if (lanes == 0)
        lanes = GD_BATCH_LANES_DEFAULT;
    const size_t group = gd_pipeline_group_size(n, jobs, lanes);
    run_state s = {&opt, models, calloc((size_t)jobs, sizeof(gd_spectrum *)),
                   calloc(n ? n : 1, sizeof(case_result)), 0, n, group, lanes, NULL};
    gd_error err;
    gd_error_init(&err);
    int rc = GD_EXIT_OK;
    /* print_one per case, in case order, after the group that holds it. */
    const gd_parallel_loop loop = {NULL, solve_group, print_group, &s};
    /* Replaced folders go to the reaper (gd_casedir_reaper.h) until every
     * case, sweep and Monte Carlo section below is written. */
    gd_casedir_reaper_begin();
    /* Either failure comes before any case runs: nothing is written. */
    if (s.ws == NULL || s.res == NULL) {
        fprintf(stderr, "geardyn run: out of memory for %zu cases: nothing solved\n", n);
        rc = GD_EXIT_FAILED;
    } else if (lanes > 1 && batched_cases(models, n) >= 2
                   ? solve_shared(&s, jobs, &err) != GD_OK
                   : gd_parallel_run((n + group - 1) / group, jobs, &loop, &err) != GD_OK) {
        fprintf(stderr, "geardyn run: %s: nothing solved\n", err.message);
        rc = GD_EXIT_FAILED;
    } else if (s.failed > 0) {
        fprintf(stderr, "geardyn: %zu of %zu cases failed\n", s.failed, n);
        rc = GD_EXIT_FAILED;
    }
    for (int w = 0; s.ws != NULL && w < jobs; w++)
        gd_spectrum_free(s.ws[w]);
    free(s.ws);
    free(s.res);
    gd_cli_models_free(models, n);
    const int sweep_rc = gd_cli_sweeps_run(&opt, &sweeps);
    const int mc_rc = gd_cli_montecarlo_run(&opt, &sweeps);
    gd_casedir_reaper_end();
    gd_case_list_fini(&sweeps);
    return rc != GD_EXIT_OK ? rc : sweep_rc != GD_EXIT_OK ? sweep_rc : mc_rc;
}
