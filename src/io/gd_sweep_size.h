/* gd_sweep_size.h — what a [sweep NAME] or a [montecarlo NAME] section will
 * cost before it runs, as gd_case_size.h says it of a case: its integration
 * steps (every point of every direction; every sample) and the bytes of
 * the files it writes (the save points' or the samples' response.csv, and
 * its tables), and the checks that refuse a section over --max-steps or
 * over the free space of the output filesystem with one line naming the
 * section's line and the keys to change, before anything is solved.
 *
 * Estimates, not promises: the response.csv of a save point is
 * gd_case_size_estimate's of that point's model; the tables count every
 * cell at the longest %.17g cell (GD_CASE_SIZE_CELL_MAX_BYTES). A Monte
 * Carlo section's samples are counted at the base case's steps and rows
 * (a drawn key that changes the step, such as a stiffness, changes each
 * sample's a little; the samples are not resolved one by one here). Not
 * here: solving, writing, resolving the sweep's points (gd_sweep_check_size
 * in gd_sweep.c does, and adds each point here).
 */
#ifndef GD_SWEEP_SIZE_H
#define GD_SWEEP_SIZE_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/montecarlo.h"
#include "geardyn/status.h"

typedef struct {
    int directions;               /* solved: 1 (up or down) or 2 (both) */
    double steps;                 /* every point, every direction */
    double response_bytes;        /* the save points' response.csv, every direction */
    double table_bytes;           /* sweep.csv, orders.csv, poincare.csv, rating.csv, JSON */
    size_t saved;                 /* distinct save points (per direction) */
    size_t n_save;
    size_t save_index[GD_SWEEP_MAX_SAVE]; /* the point each save value names */
    /* the point of most steps (one direction) */
    double most_steps, most_value, most_mesh_period_s;
    int most_settle, most_steps_per_period;
} gd_sweep_size;

/* Zeroes *z for sweep s of values[s->points] (ascending, gd_sweep_values):
 * its directions, its tables' bytes and its save points (the nearest point
 * of each save_points value, the lower on a tie, as gd_sweep_solve_branch
 * picks). */
void gd_sweep_size_init(const gd_sweep_spec *s, const double *values, gd_sweep_size *z);

/* Adds point i (of values, as given to init) with its resolved model m
 * and settle periods: its steps in every direction, its response.csv when
 * it is a save point. */
void gd_sweep_size_add_point(const double *values, size_t i, const gd_model *m, int settle,
                             gd_sweep_size *z);

/* Every file of the sweep together. */
double gd_sweep_size_bytes(const gd_sweep_size *z);

/* GD_ERR_INPUT "FILE:LINE: sweep 'NAME': N steps: ...; more than
 * --max-steps M: ..." when the sweep's steps exceed max_steps. */
gd_status gd_sweep_size_check_steps(const gd_sweep_spec *s, const gd_sweep_size *z,
                                    double max_steps, gd_error *err);

/* GD_ERR_INPUT "FILE:LINE: sweep 'NAME': the output would take ..." when
 * total bytes (every sweep and section, `count` of them) do not fit
 * free_bytes of the filesystem of where; s, z: the largest sweep. */
gd_status gd_sweep_size_check_space(const gd_sweep_spec *s, const gd_sweep_size *z,
                                    double total, size_t count, double free_bytes,
                                    const char *where, gd_error *err);

/* gd_sweep_check (geardyn/sweep.h) that also adds every point to *z
 * (initialised here). Defined in gd_sweep.c, beside the point models. */
gd_status gd_sweep_check_size(const gd_sweep_spec *s, gd_sweep_size *z, gd_error *err);

/* A Monte Carlo section: samples x the base case's steps and, with
 * save_responses, its response.csv per sample; samples.csv and the JSON. */
typedef struct {
    size_t samples;
    double steps, sample_steps;   /* all samples; one (the base case's) */
    double response_bytes, table_bytes;
    double mesh_period_s, t_end_s, periods; /* t_end as written; the model's mesh periods */
    int steps_per_period;
    bool save;
} gd_mc_size;

/* Resolves the plan's base case (GD_ERR_INPUT or the resolve's status when
 * it does not resolve, which gd_mc_plan_make already checked). */
gd_status gd_mc_size_estimate(const gd_mc_plan *p, gd_mc_size *z, gd_error *err);

double gd_mc_size_bytes(const gd_mc_size *z);

/* GD_ERR_INPUT "FILE:LINE: montecarlo 'NAME': N steps: ..." over max_steps. */
gd_status gd_mc_size_check_steps(const gd_mc_plan *p, const gd_mc_size *z, double max_steps,
                                 gd_error *err);

/* The same as gd_sweep_size_check_space for a section that is the largest. */
gd_status gd_mc_size_check_space(const gd_mc_plan *p, const gd_mc_size *z, double total,
                                 size_t count, double free_bytes, const char *where,
                                 gd_error *err);

#endif
