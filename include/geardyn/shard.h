/* geardyn/shard.h — a study split over processes: the work of a case file
 * enumerated as work items in file order, a shard (K of N) that solves only
 * the items it owns into its own folder with DIR/shard.json, and the merge
 * of the N shard folders into one results folder that is the same bytes as
 * the study run in one process (gd_study_run and then gd_sweep_run_all into
 * one folder, what `geardyn report CASEFILE` writes before it draws),
 * provenance.json apart (its date and timings; README, "Clusters: Slurm
 * and MPI").
 *
 * Work items, in this order: one per case that is not a twin of an earlier
 * case (gd_study.c: a twin solves as an earlier case and is copied from
 * it), holding that case and its twins, each with its audit and, for a
 * study's middle case, the [sensitivity] variations; then one per [sweep
 * NAME], both its directions (its files compare them: jumps.json); then
 * per [montecarlo NAME] its samples in blocks (gd_shard_mc_block samples
 * each), whose rows the merge joins. Item k belongs to shard k mod N.
 *
 * Not here: Slurm's environment and the command line (cli/), MPI (the
 * optional cli/gd_cli_mpi.c drives the same items, gd_shard.h).
 */
#ifndef GEARDYN_SHARD_H
#define GEARDYN_SHARD_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/export.h"
#include "geardyn/status.h"
#include "geardyn/study.h"

/* The most shards of one study. */
#define GD_SHARD_MAX 1000000

/* Told after each owned item (never by two threads at once). */
typedef struct {
    size_t item;            /* the item's number in the whole file (0-based) */
    size_t done, owned;     /* items of this shard done so far, and in all */
    const char *name;       /* the item's case id, sweep or Monte Carlo section */
    const char *kind;       /* "case", "sweep" or "montecarlo" (a block of samples) */
    bool ok;                /* every file of the item written */
    const char *message;    /* why not, else NULL */
    double elapsed_s;       /* wall time since the shard started */
} gd_shard_event;

typedef void (*gd_shard_progress_fn)(const gd_shard_event *ev, void *user);

typedef struct {
    size_t items, owned;    /* items of the file, and of this shard */
    size_t failed;          /* owned items with a case, audit, sensitivity or
                             * sweep not written */
    double wall_s;
} gd_shard_outcome;

/* Shard `shard` of `shards` (0 <= shard < shards) of casefile's study into
 * dir: case.ini, cases.json and report_settings.json (every shard writes
 * them), the folders of its items, and last DIR/shard.json (README,
 * "Output files"), so that a folder without shard.json is an unfinished
 * shard. opt as gd_study_run's (jobs: owned items at once). Bad input:
 * GD_ERR_INPUT, nothing written. An item that fails is told and counted
 * and the others go on. */
GD_API gd_status gd_shard_run(const char *casefile, const gd_study_options *opt, int shard,
                              int shards, const char *dir, gd_shard_progress_fn progress,
                              void *user, gd_shard_outcome *out, gd_error *err);

/* Joins the shard folders dirs[0..n) (in any order) into out_dir: refuses
 * with GD_ERR_INPUT (nothing written; err one line naming the folder)
 * shards of different case files (sha256) or geardyn versions, of
 * different N, two folders of the same shard, a shard missing, and a
 * folder without shard.json or without a folder its shard.json lists. */
GD_API gd_status gd_shard_merge(const char *const *dirs, size_t n, const char *out_dir,
                                gd_error *err);

#endif
