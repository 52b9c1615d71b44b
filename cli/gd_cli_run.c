/* gd_cli_run.c — `geardyn run`: every selected case is resolved first (bad
 * input stops everything before a file is written), then solved, analysed
 * and written, --jobs of them at once (gd_parallel.h: each worker thread
 * with its own spectrum workspace, the cases taken in file order); a case
 * that fails to solve or write is reported and the others go on (exit
 * status 1). What the cases will cost (steps, memory, the output's bytes
 * against the free space) is checked with the case file
 * (gd_cli_load_models).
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

#include "gd_cli.h"
#include "gd_parallel.h"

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
} run_state;

static void solve_one(size_t i, int worker, void *ctx)
{
    run_state *s = ctx;
    case_result *r = &s->res[i];
    r->st = gd_cli_solve_case_quietly(s->opt, &s->models[i], &s->ws[worker], &r->t, &r->err);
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
                "spectrum.csv, modes.json; %zu rows, %lu steps; solve %.3f s, analysis "
                "%.3f s, write %.3f s)\n",
                m->spec.id, s->opt->out_dir, m->spec.id,
                !m->spec.omit_response ? "response.csv, " : "", r->t.rows, r->t.steps,
                r->t.solve_s, r->t.analysis_s, r->t.write_s);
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
    run_state s = {&opt, models, calloc((size_t)jobs, sizeof(gd_spectrum *)),
                   calloc(n ? n : 1, sizeof(case_result)), 0};
    gd_error err;
    gd_error_init(&err);
    int rc = GD_EXIT_OK;
    const gd_parallel_loop loop = {NULL, solve_one, print_one, &s};
    /* Either failure comes before any case runs: nothing is written. */
    if (s.ws == NULL || s.res == NULL) {
        fprintf(stderr, "geardyn run: out of memory for %zu cases: nothing solved\n", n);
        rc = GD_EXIT_FAILED;
    } else if (gd_parallel_run(n, jobs, &loop, &err) != GD_OK) {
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
    gd_case_list_fini(&sweeps);
    return rc != GD_EXIT_OK ? rc : sweep_rc != GD_EXIT_OK ? sweep_rc : mc_rc;
}
