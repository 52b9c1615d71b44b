/* gd_shard.h — the work items of a case file one at a time, for a driver
 * that hands them out itself (cli/gd_cli_mpi.c: rank 0 gives items to the
 * ranks as they ask) as well as for gd_shard_run (geardyn/shard.h, whose
 * comment says what an item is). An item writes its folders into a results
 * folder and gives back its fragment: a JSON tree of what the study-level
 * files need from it (its cases' audit entries, sensitivity entries and
 * provenance entries, its sweep's outcome). gd_shard_assemble writes
 * audit.json, sensitivity.json and provenance.json from every item's
 * fragment. Not here: who runs which item.
 */
#ifndef GD_SHARD_H
#define GD_SHARD_H

#include <limits.h>
#include <stdbool.h>
#include <stddef.h>

#include "gd_sha256.h"
#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/spectrum.h"
#include "geardyn/study.h"

struct cJSON;
struct gd_mc_plan;

/* What an item is. A kind is added here (and in gd_shard_item_run, its
 * fragment read by gd_shard_assemble) for more work of a case file, e.g.
 * a block of Monte Carlo samples whose rows the assembly would join. */
typedef enum {
    GD_SHARD_CASES,       /* a case and its twins */
    GD_SHARD_SWEEP,       /* a [sweep NAME], both directions */
    GD_SHARD_MC           /* a block of a [montecarlo NAME]'s samples */
} gd_shard_item_kind;

typedef struct {
    gd_shard_item_kind kind;
    size_t index;         /* the first case's index, the sweep's or the section's */
    size_t first, count;  /* GD_SHARD_MC: samples first .. first + count - 1 */
} gd_shard_item;

/* The samples of a Monte Carlo block: N / 256 rounded up (at least 1, at
 * most 1024), so that a section is at most 256 items (for 977 and more
 * blocks: at most 1024 samples each). */
size_t gd_shard_mc_block(size_t samples);

typedef struct {
    char casefile[PATH_MAX];
    gd_study_options opt;
    gd_model *models;
    size_t n;
    long *dup_of;          /* [n] gd_study_find_duplicates */
    bool *middle;          /* [n] a study's middle case (its sensitivity) */
    gd_case_list list;     /* the file as read: sweeps, [sensitivity] */
    gd_report_settings settings;
    struct gd_mc_plan **mc;  /* [list.n_montecarlo] each section's plan */
    gd_shard_item *items;
    size_t n_items;
    char sha256[GD_SHA256_HEX_SIZE];
} gd_shard_plan;

/* Reads and resolves casefile (bad input: GD_ERR_INPUT naming file, line
 * or case) and enumerates its items. */
gd_status gd_shard_plan_make(const char *casefile, const gd_study_options *opt,
                             gd_shard_plan *p, gd_error *err);
void gd_shard_plan_fini(gd_shard_plan *p);

/* dir/case.ini, dir/cases.json, dir/report_settings.json. */
gd_status gd_shard_write_common(const gd_shard_plan *p, const char *dir, gd_error *err);

/* Runs item k into dir (jobs: threads inside the item, a sweep's
 * directions; *ws: the caller's spectrum workspace) and returns its
 * fragment; NULL only out of memory (err). *ok: every file written. */
struct cJSON *gd_shard_item_run(const gd_shard_plan *p, size_t k, const char *dir, int jobs,
                                gd_spectrum **ws, bool *ok, gd_error *err);

/* dir/audit.json, dir/sensitivity.json (when has_sensitivity) and
 * dir/provenance.json from the fragments of all n_items items (in any
 * order; each once) of a file of n_cases cases; prov_head: a provenance
 * tree whose geardyn_version, input_path and input_sha256 are used. */
gd_status gd_shard_assemble(const char *dir, struct cJSON *const *fragments, size_t n_items,
                            size_t n_cases, bool has_sensitivity, const struct cJSON *prov_head,
                            gd_error *err);

/* Item frag's folders, written into from_dir, put into out_dir (each
 * committed whole, gd_casedir.h; hard links where the filesystem allows)
 * and then removed from from_dir. */
gd_status gd_shard_take_item(const struct cJSON *frag, const char *from_dir,
                             const char *out_dir, gd_error *err);

/* frag as text whose numbers read back bitwise (gd_json.h's numbers;
 * cJSON's own printer rounds), for sending; malloc'd, NULL out of memory. */
char *gd_shard_fragment_text(const struct cJSON *frag);

/* Every [montecarlo NAME] folder of list into out_dir from the fragments of
 * its blocks (frags[0..n_items), NULL or other kinds skipped): the rows
 * joined, samples.csv, statistics.json and params.json written as
 * gd_montecarlo_run writes them, and the sample-NNNNN/ folders of
 * save_responses taken from src_dirs[k]/.mc-<NAME>/ of the block's source
 * folder (removed from there when remove_staged). */
gd_status gd_shard_assemble_montecarlo(const gd_case_list *list, struct cJSON *const *frags,
                                       const char *const *src_dirs, size_t n_items,
                                       const char *out_dir, bool remove_staged, gd_error *err);

/* A provenance tree with no case (the head gd_shard_assemble takes). */
struct cJSON *gd_shard_provenance_head(const gd_shard_plan *p);

#endif
