/* gd_sweep_size.c — the cost of a sweep or a Monte Carlo section before it
 * runs, and the checks against --max-steps and the free space
 * (gd_sweep_size.h).
 *
 * A sweep point lasts settle + record whole mesh periods of its own model
 * (gd_sweep.c), so its steps are that model's n_steps, once per direction.
 * A save point writes its response.csv once per direction, the rows of its
 * automatic output grid (gd_case_size_estimate of the point's model). The
 * tables: sweep.csv and orders.csv a row of 19 cells per point and
 * direction, poincare.csv a row of 6 per recorded period, rating.csv 13,
 * and params.json, summary.json, jumps.json; each cell counted at the
 * longest %.17g text, so the estimate is above what is written.
 *
 * A Monte Carlo sample is the base case with drawn values, solved as a
 * case: the base case's steps and response.csv per sample, samples.csv a
 * row of 1 + inputs + 7 cells per sample.
 *
 * Not here: resolving the sweep's points (gd_sweep.c), the free space
 * itself (gd_case_size_free_bytes).
 */
#include "gd_sweep_size.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gd_case_size.h"
#include "gd_montecarlo_impl.h"

/* The JSON files beside the tables, generously (as a case's). */
#define JSON_BYTES 65536.0
#define SWEEP_COLUMNS 19.0
#define ORDERS_COLUMNS 19.0
#define POINCARE_COLUMNS 6.0
#define RATING_COLUMNS 13.0
#define MC_OUTPUT_COLUMNS 7.0   /* six numbers and the periodicity */

void gd_sweep_size_init(const gd_sweep_spec *s, const double *values, gd_sweep_size *z)
{
    memset(z, 0, sizeof *z);
    z->directions = s->direction == GD_SWEEP_BOTH ? 2 : 1;
    const double rows = (double)s->points * z->directions;
    const double cell = GD_CASE_SIZE_CELL_MAX_BYTES;
    z->table_bytes = 3.0 * JSON_BYTES +
                     rows * (SWEEP_COLUMNS + ORDERS_COLUMNS + RATING_COLUMNS) * cell +
                     rows * (double)s->record_periods * POINCARE_COLUMNS * cell;
    /* each save value's nearest point, the lower on a tie (the rule of
     * gd_sweep_solve_branch) */
    const size_t n = (size_t)s->points;
    z->n_save = s->n_save;
    for (size_t j = 0; j < s->n_save; j++) {
        size_t best = 0;
        for (size_t k = 1; k < n; k++)
            if (fabs(values[k] - s->save[j]) < fabs(values[best] - s->save[j]))
                best = k;
        z->save_index[j] = best;
    }
}

static bool is_saved(const gd_sweep_size *z, size_t i)
{
    for (size_t j = 0; j < z->n_save; j++)
        if (z->save_index[j] == i)
            return true;
    return false;
}

void gd_sweep_size_add_point(const double *values, size_t i, const gd_model *m, int settle,
                             gd_sweep_size *z)
{
    const double steps = (double)m->n_steps;
    z->steps += steps * z->directions;
    if (steps > z->most_steps) {
        z->most_steps = steps;
        z->most_value = values[i];
        z->most_mesh_period_s = m->mesh_period_s;
        z->most_settle = settle;
        z->most_steps_per_period = m->steps_per_mesh_period;
    }
    if (is_saved(z, i)) {
        gd_case_size cs;
        gd_case_size_estimate(m, GD_CASE_SIZE_RUN, &cs);
        z->response_bytes += cs.response_bytes * z->directions;
        z->saved++;
    }
}

double gd_sweep_size_bytes(const gd_sweep_size *z)
{
    return z->response_bytes + z->table_bytes;
}

static const char *source_of(const gd_sweep_spec *s)
{
    return s->base.source_path;
}

gd_status gd_sweep_size_check_steps(const gd_sweep_spec *s, const gd_sweep_size *z,
                                    double max_steps, gd_error *err)
{
    if (!(z->steps > max_steps))
        return GD_OK;
    return gd_error_set(
        err, GD_ERR_INPUT,
        "%s:%d: sweep '%s': %.3g steps: %d points%s, the most at %s = %.15g: %d + %d mesh "
        "periods of %.3g s, %d steps each; more than --max-steps %g: lower points, "
        "record_periods or settle_periods, or raise --max-steps",
        source_of(s), s->line, s->name, z->steps, s->points,
        z->directions == 2 ? " both ways" : "", s->key, z->most_value, z->most_settle,
        s->record_periods, z->most_mesh_period_s, z->most_steps_per_period, max_steps);
}

/* "N sweeps and sections" / "1 sweep" for the message. */
static void count_words(size_t count, const char *one, char *buf, size_t size)
{
    if (count == 1)
        snprintf(buf, size, "1 %s", one);
    else
        snprintf(buf, size, "%zu sweeps and Monte Carlo sections", count);
}

gd_status gd_sweep_size_check_space(const gd_sweep_spec *s, const gd_sweep_size *z,
                                    double total, size_t count, double free_bytes,
                                    const char *where, gd_error *err)
{
    if (!(total > free_bytes))
        return GD_OK;
    char need[32], have[32], resp[32], tables[32], what[64];
    gd_case_size_format(total, need, sizeof need);
    gd_case_size_format(free_bytes, have, sizeof have);
    gd_case_size_format(z->response_bytes, resp, sizeof resp);
    gd_case_size_format(z->table_bytes, tables, sizeof tables);
    count_words(count, "sweep", what, sizeof what);
    return gd_error_set(
        err, GD_ERR_INPUT,
        "%s:%d: sweep '%s': the output would take %s (%s; this one: response.csv of %zu "
        "save point%s %s, its tables %s) but the filesystem of '%s' has %s free: fewer "
        "save_points, lower record_periods or settle_periods",
        source_of(s), s->line, s->name, need, what, z->saved * (size_t)z->directions,
        z->saved * (size_t)z->directions == 1 ? "" : "s", resp, tables, where, have);
}

/* ---- Monte Carlo sections ---------------------------------------------- */

gd_status gd_mc_size_estimate(const gd_mc_plan *p, gd_mc_size *z, gd_error *err)
{
    memset(z, 0, sizeof *z);
    gd_model m;
    gd_status st = gd_model_resolve(&p->base, &m, err);
    if (st != GD_OK)
        return st;
    gd_case_size cs;
    gd_case_size_estimate(&m, GD_CASE_SIZE_RUN, &cs);
    z->samples = p->spec.samples;
    z->sample_steps = (double)m.n_steps;
    z->steps = z->sample_steps * (double)z->samples;
    z->save = p->spec.save_responses;
    z->response_bytes = z->save ? cs.response_bytes * (double)z->samples : 0.0;
    z->table_bytes = 2.0 * JSON_BYTES + (double)z->samples *
                                            (1.0 + (double)p->spec.n_inputs + MC_OUTPUT_COLUMNS) *
                                            GD_CASE_SIZE_CELL_MAX_BYTES;
    z->mesh_period_s = m.mesh_period_s;
    z->t_end_s = p->base.t_end_s;   /* as written (the model rounds it to whole steps) */
    z->periods = m.t_end_s / m.mesh_period_s;
    z->steps_per_period = m.steps_per_mesh_period;
    gd_model_fini(&m);
    return GD_OK;
}

double gd_mc_size_bytes(const gd_mc_size *z)
{
    return z->response_bytes + z->table_bytes;
}

static const char *mc_source(const gd_mc_plan *p)
{
    return p->casefile[0] != '\0' ? p->casefile : p->base.source_path;
}

gd_status gd_mc_size_check_steps(const gd_mc_plan *p, const gd_mc_size *z, double max_steps,
                                 gd_error *err)
{
    if (!(z->steps > max_steps))
        return GD_OK;
    return gd_error_set(
        err, GD_ERR_INPUT,
        "%s:%d: montecarlo '%s': %.3g steps: %zu samples of %.3g steps (t_end = %g s is %.3g "
        "mesh periods of %.3g s, %d steps each); more than --max-steps %g: lower samples or "
        "the base case's solver.t_end_s, or raise --max-steps",
        mc_source(p), p->spec.line, p->spec.name, z->steps, z->samples, z->sample_steps,
        z->t_end_s, z->periods, z->mesh_period_s, z->steps_per_period,
        max_steps);
}

gd_status gd_mc_size_check_space(const gd_mc_plan *p, const gd_mc_size *z, double total,
                                 size_t count, double free_bytes, const char *where,
                                 gd_error *err)
{
    if (!(total > free_bytes))
        return GD_OK;
    char need[32], have[32], resp[32], tables[32], what[64];
    gd_case_size_format(total, need, sizeof need);
    gd_case_size_format(free_bytes, have, sizeof have);
    gd_case_size_format(z->response_bytes, resp, sizeof resp);
    gd_case_size_format(z->table_bytes, tables, sizeof tables);
    count_words(count, "Monte Carlo section", what, sizeof what);
    return gd_error_set(
        err, GD_ERR_INPUT,
        "%s:%d: montecarlo '%s': the output would take %s (%s; this one: %zu samples, "
        "response.csv %s, samples.csv and the JSON %s) but the filesystem of '%s' has %s "
        "free: %slower samples",
        mc_source(p), p->spec.line, p->spec.name, need, what, z->samples, resp, tables, where,
        have, z->save ? "set save_responses = false or " : "");
}
