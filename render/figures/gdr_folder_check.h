/* gdr_folder_check.h — every file of a results folder's sweep folders,
 * tolerance-study folders and rating files read once with the strict
 * readers the figures and the report use (gdr_sweep_results.h,
 * gdr_mc_results.h, gdr_rating_results.h), before anything is drawn or
 * written: `geardyn report --from DIR` refuses a folder one of them
 * rejects as bad input, with that reader's one-line error (file, line or
 * key, what was expected), instead of failing halfway through the figures.
 *
 * Not here: the case folders (gdr_results_load reads those), and keeping
 * what was read (the figures and the chapters read the files again; they
 * are small beside the cases' response.csv).
 */
#ifndef GDR_FOLDER_CHECK_H
#define GDR_FOLDER_CHECK_H

#include "geardyn/status.h"

/* Which kind of part was rejected. */
typedef enum {
    GDR_PART_NONE = 0,
    GDR_PART_SWEEP,        /* a sweep folder's sweep.csv, orders.csv, poincare.csv, JSON */
    GDR_PART_SWEEP_RATING, /* a sweep folder's rating.csv */
    GDR_PART_MONTECARLO,   /* a tolerance-study folder (statistics.json, samples.csv) */
    GDR_PART_CASE_RATING   /* a case folder's rating.json */
} gdr_folder_part;

/* Reads, in this order, every sweep folder of results_dir and its
 * rating.csv (when there is one; its rows matched to sweep.csv), every
 * tolerance-study folder and every sub-folder's rating.json (each kind in
 * name order), and stops at the first that a reader rejects: its status
 * (GD_ERR_INPUT for a file that is not as written, GD_ERR_IO for one that
 * cannot be opened, GD_ERR_NOMEM) and message, *bad its kind (GDR_PART_NONE
 * on GD_OK, and on a results_dir that cannot be listed). */
gd_status gdr_folder_check_parts(const char *results_dir, gdr_folder_part *bad, gd_error *err);

#endif
