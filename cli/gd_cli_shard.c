/* gd_cli_shard.c — `geardyn run CASEFILE --shard K/N` (or `--shard slurm`)
 * and `geardyn merge DIR... --out DIR` (geardyn/shard.h; README, "Clusters:
 * Slurm and MPI").
 *
 * K is 0-based: the shards of N are 0/N .. (N-1)/N. `--shard slurm` takes
 * K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN and N =
 * SLURM_ARRAY_TASK_COUNT, so that an array of --array=0-(N-1) and one of
 * --array=1-N both give shards 0..N-1 (Slurm's sbatch(1), "OUTPUT
 * ENVIRONMENT VARIABLES"); an array with a step (--array=0-9:2) counts
 * tasks that are not consecutive and is refused. A shard runs what
 * `geardyn report CASEFILE` solves (the cases with derived.json, their
 * audit, the sensitivity of each study's middle case, the sweeps, the Monte
 * Carlo samples in blocks) for the
 * items it owns, so that the merged folder is what `report --from` draws.
 *
 * Not here: what an item is and the merge's checks (src/io/gd_shard*.c).
 */
#define _XOPEN_SOURCE 700 /* realpath */

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_cli.h"
#include "geardyn/shard.h"

/* A whole number in [lo, hi] and nothing after it. */
static bool parse_long(const char *text, long lo, long hi, long *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

static bool slurm_shard(int *k, int *n)
{
    static const char *const need[] = {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT"};
    for (int i = 0; i < 2; i++)
        if (getenv(need[i]) == NULL) {
            fprintf(stderr, "geardyn run: --shard slurm: %s is not set (not a task of a Slurm "
                    "job array: sbatch --array=0-N-1, or give --shard K/N)\n", need[i]);
            return false;
        }
    const char *min_text = getenv("SLURM_ARRAY_TASK_MIN");
    long id = 0, count = 0, min = 0;
    if (!parse_long(getenv("SLURM_ARRAY_TASK_ID"), 0, LONG_MAX, &id) ||
        !parse_long(getenv("SLURM_ARRAY_TASK_COUNT"), 1, GD_SHARD_MAX, &count) ||
        (min_text != NULL && !parse_long(min_text, 0, LONG_MAX, &min))) {
        fprintf(stderr, "geardyn run: --shard slurm: SLURM_ARRAY_TASK_ID '%s', "
                "SLURM_ARRAY_TASK_MIN '%s', SLURM_ARRAY_TASK_COUNT '%s' are not whole numbers "
                "(COUNT at most %d)\n", getenv("SLURM_ARRAY_TASK_ID"), min_text ? min_text : "",
                getenv("SLURM_ARRAY_TASK_COUNT"), GD_SHARD_MAX);
        return false;
    }
    if (id < min || id - min >= count) {
        fprintf(stderr, "geardyn run: --shard slurm: task %ld of an array from %ld of %ld tasks "
                "is not one of %ld consecutive tasks (an array with a step or a list? use "
                "--array=0-%ld)\n", id, min, count, count, count - 1);
        return false;
    }
    *k = (int)(id - min);
    *n = (int)count;
    return true;
}

/* "K/N" (0 <= K < N) or "slurm". */
static bool parse_shard(const char *text, int *k, int *n)
{
    if (strcmp(text, "slurm") == 0)
        return slurm_shard(k, n);
    const char *slash = strchr(text, '/');
    char left[32];
    long kk = -1, nn = 0;
    if (slash != NULL && (size_t)(slash - text) < sizeof left) {
        memcpy(left, text, (size_t)(slash - text));
        left[slash - text] = '\0';
    }
    if (slash == NULL || (size_t)(slash - text) >= sizeof left ||
        !parse_long(slash + 1, 1, GD_SHARD_MAX, &nn) || !parse_long(left, 0, nn - 1, &kk)) {
        fprintf(stderr, "geardyn run: --shard %s: must be K/N with 0 <= K < N <= %d (K from "
                "0), or slurm\n", text, GD_SHARD_MAX);
        return false;
    }
    *k = (int)kk;
    *n = (int)nn;
    return true;
}

typedef struct {
    const gd_cli_options *opt;
    int k, n;
} shard_print;

static void on_item(const gd_shard_event *ev, void *user)
{
    const shard_print *p = user;
    if (!ev->ok)
        fprintf(stderr, "geardyn: shard %d/%d: %s %s: not written: %s\n", p->k, p->n,
                ev->kind, ev->name, ev->message ? ev->message : "failed");
    else if (!p->opt->quiet)
        fprintf(stderr, "geardyn: shard %d/%d: %s %s written (item %zu; %zu of %zu in %.2f s)\n",
                p->k, p->n, ev->kind, ev->name, ev->item, ev->done, ev->owned, ev->elapsed_s);
}

int gd_cli_run_shard(const gd_cli_options *opt)
{
    int k = 0, n = 0;
    if (!parse_shard(opt->shard, &k, &n))
        return GD_EXIT_USAGE;
    if (opt->case_id != NULL || opt->no_response) {
        fprintf(stderr, "geardyn run: %s does not apply to --shard (a shard runs its part of "
                "the whole file, and the merged folder is drawn by report --from from every "
                "response.csv)\n", opt->case_id != NULL ? "--case" : "--no-response");
        return GD_EXIT_USAGE;
    }
    /* the run's checks before anything is solved: the sweeps' points, the
     * cases' steps, memory and output size */
    gd_case_list sweeps;
    if (!gd_cli_sweeps_load(opt, &sweeps))
        return GD_EXIT_USAGE;
    gd_case_list_fini(&sweeps);
    gd_model *models = NULL;
    size_t count = 0;
    if (!gd_cli_load_models(opt, &models, &count))
        return GD_EXIT_USAGE;
    gd_cli_models_free(models, count);

    int lanes;
    if (!gd_cli_batch_lanes(&lanes))
        return GD_EXIT_USAGE;
    gd_study_options so = {.stride = opt->stride, .window = opt->window, .jobs = opt->jobs,
                           .batch_lanes = lanes};
    shard_print p = {opt, k, n};
    gd_shard_outcome out;
    gd_error err;
    gd_error_init(&err);
    gd_status st = gd_shard_run(opt->casefile, &so, k, n, opt->out_dir, on_item, &p, &out, &err);
    if (st != GD_OK) {
        fprintf(stderr, st == GD_ERR_INPUT ? "%s\n" : "geardyn run: %s\n", err.message);
        return st == GD_ERR_INPUT ? GD_EXIT_USAGE : GD_EXIT_FAILED;
    }
    if (!opt->quiet || out.failed > 0)
        fprintf(stderr, "geardyn: shard %d/%d: wrote %s/shard.json: %zu of the file's %zu items, "
                "%zu failed, in %.2f s\n", k, n, opt->out_dir, out.owned, out.items, out.failed,
                out.wall_s);
    return out.failed > 0 ? GD_EXIT_FAILED : GD_EXIT_OK;
}

int gd_cli_merge(int argc, char **argv)
{
    const char *out_dir = NULL;
    bool quiet = false;
    const char **dirs = calloc((size_t)argc + 1, sizeof *dirs);
    size_t n = 0;
    if (dirs == NULL) {
        fprintf(stderr, "geardyn merge: out of memory\n");
        return GD_EXIT_FAILED;
    }
    int rc = GD_EXIT_OK;
    for (int i = 2; i < argc && rc == GD_EXIT_OK; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--out") == 0 || strcmp(a, "-o") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "geardyn merge: option '%s' needs a value\n", a);
                rc = GD_EXIT_USAGE;
            } else {
                out_dir = argv[++i];
            }
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = true;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "geardyn merge: unknown option '%s' (see geardyn merge --help)\n", a);
            rc = GD_EXIT_USAGE;
        } else {
            dirs[n++] = a;
        }
    }
    if (rc == GD_EXIT_OK && (n == 0 || out_dir == NULL)) {
        fprintf(stderr, "geardyn merge: %s (usage: geardyn merge DIR... --out DIR)\n",
                n == 0 ? "no shard folder given" : "--out DIR is required");
        rc = GD_EXIT_USAGE;
    }
    char out_real[PATH_MAX], real[PATH_MAX];
    const bool have_out = rc == GD_EXIT_OK && realpath(out_dir, out_real) != NULL;
    for (size_t i = 0; have_out && rc == GD_EXIT_OK && i < n; i++)
        if (realpath(dirs[i], real) != NULL && strcmp(real, out_real) == 0) {
            fprintf(stderr, "geardyn merge: --out %s is one of the shard folders\n", out_dir);
            rc = GD_EXIT_USAGE;
        }
    if (rc == GD_EXIT_OK) {
        gd_error err;
        gd_error_init(&err);
        gd_status st = gd_shard_merge(dirs, n, out_dir, &err);
        if (st != GD_OK) {
            fprintf(stderr, "geardyn merge: %s\n", err.message);
            rc = st == GD_ERR_INPUT ? GD_EXIT_USAGE : GD_EXIT_FAILED;
        } else if (!quiet) {
            fprintf(stderr, "geardyn merge: wrote %s from %zu shard%s\n", out_dir, n,
                    n == 1 ? "" : "s");
        }
    }
    free(dirs);
    return rc;
}
