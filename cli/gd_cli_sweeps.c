/* gd_cli_sweeps.c — the [sweep NAME] sections of a case file for `run` and
 * `report`: read and checked (every point's model resolved, its steps
 * against --max-steps, and the [montecarlo NAME] plans made and their
 * steps checked, gd_cli_montecarlo.c; the files of all of them together
 * against the free space: gd_sweep_size.h) before anything is solved;
 * run after the cases with one live progress line on a terminal
 * (rewritten with \r) and one closing line per sweep (README, Commands).
 * Not here: the sweep itself (geardyn/sweep.h), its figures (render/).
 */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "gd_case_size.h"
#include "gd_cli.h"
#include "gd_sweep_size.h"
#include "geardyn/montecarlo.h"
#include "geardyn/sweep.h"

/* The files of the sweeps and the Monte Carlo sections together against
 * the free space of --out's filesystem, the largest of them blamed (the
 * cases' own files are checked with the cases, gd_cli_cases.c). */
static bool check_space(const gd_cli_options *opt, const gd_case_list *list,
                        const gd_sweep_size *sizes, double mc_bytes, size_t mc_largest,
                        double mc_largest_bytes)
{
    const size_t count = list->n_sweeps + list->n_montecarlo;
    double total = mc_bytes, largest = -1.0;
    size_t largest_sweep = 0;
    for (size_t i = 0; i < list->n_sweeps; i++) {
        total += gd_sweep_size_bytes(&sizes[i]);
        if (gd_sweep_size_bytes(&sizes[i]) > largest) {
            largest = gd_sweep_size_bytes(&sizes[i]);
            largest_sweep = i;
        }
    }
    gd_error err;
    gd_error_init(&err);
    double free_bytes = 0.0;
    char where[GD_PATH_MAX];
    if (!gd_cli_free_space(opt, &free_bytes, where, sizeof where))
        return false;
    gd_status st = GD_OK;
    if (largest >= mc_largest_bytes) {
        st = gd_sweep_size_check_space(&list->sweeps[largest_sweep], &sizes[largest_sweep], total,
                                       count, free_bytes, where, &err);
    } else if (total > free_bytes) {
        gd_mc_plan *p;
        st = gd_mc_plan_make(list, mc_largest, &p, &err); /* made once already: cannot fail */
        if (st == GD_OK) {
            gd_mc_size z;
            st = gd_mc_size_estimate(p, &z, &err);
            if (st == GD_OK)
                st = gd_mc_size_check_space(p, &z, total, count, free_bytes, where, &err);
            gd_mc_plan_free(p);
        }
    }
    if (st != GD_OK)
        fprintf(stderr, "%s\n", err.message);
    return st == GD_OK;
}

bool gd_cli_sweeps_load(const gd_cli_options *opt, gd_case_list *out)
{
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(opt->casefile, out, &err) != GD_OK) {
        fprintf(stderr, "%s\n", err.message);
        return false;
    }
    if (opt->case_id != NULL)
        return true;
    gd_sweep_size *sizes = calloc(out->n_sweeps ? out->n_sweeps : 1, sizeof *sizes);
    bool ok = sizes != NULL;
    if (!ok)
        fprintf(stderr, "geardyn: out of memory\n");
    for (size_t i = 0; ok && i < out->n_sweeps; i++) {
        if (gd_sweep_check_size(&out->sweeps[i], &sizes[i], &err) != GD_OK ||
            gd_sweep_size_check_steps(&out->sweeps[i], &sizes[i], opt->max_steps, &err) !=
                GD_OK) {
            fprintf(stderr, "%s\n", err.message);
            ok = false;
        }
    }
    double mc_bytes = 0.0, mc_largest_bytes = -1.0;
    size_t mc_largest = 0;
    ok = ok && gd_cli_montecarlo_check(opt, out, &mc_bytes, &mc_largest, &mc_largest_bytes);
    if (ok && out->n_sweeps + out->n_montecarlo > 0)
        ok = check_space(opt, out, sizes, mc_bytes, mc_largest, mc_largest_bytes);
    free(sizes);
    if (!ok)
        gd_case_list_fini(out);
    return ok;
}

typedef struct {
    const gd_cli_options *opt;
    bool tty;
    bool line_open;          /* a progress line is on the terminal */
} sweep_print;

static void on_sweep(const gd_sweep_event *ev, void *user)
{
    sweep_print *p = user;
    if (p->opt->quiet)
        return;
    const double rate = ev->elapsed_s > 0.0 ? (double)ev->done / ev->elapsed_s : 0.0;
    if (ev->kind == GD_SWEEP_POINT) {
        if (!p->tty)
            return;
        const double left = rate > 0.0 ? (double)(ev->total - ev->done) / rate : 0.0;
        fprintf(stderr, "\rgeardyn: %s: %s point %zu of %zu at %.6g rpm, %.3g points/s, %.0f s "
                        "left   ",
                ev->sweep, ev->direction, ev->index + 1, ev->count, ev->pinion_speed_rpm, rate,
                left);
        fflush(stderr);
        p->line_open = true;
        return;
    }
    if (p->line_open)
        fputc('\n', stderr);
    p->line_open = false;
    if (ev->kind == GD_SWEEP_WROTE)
        fprintf(stderr,
                "geardyn: %s: wrote %s/%s/ (sweep.csv, orders.csv, poincare.csv, jumps.json, "
                "params.json, summary.json); %zu of %zu points solved in %.3f s, %.3g "
                "points/s\n",
                ev->sweep, p->opt->out_dir, ev->sweep, ev->done, ev->total, ev->elapsed_s, rate);
    else
        fprintf(stderr, "geardyn: sweep %s: %s\n", ev->sweep, ev->message);
}

int gd_cli_sweeps_run(const gd_cli_options *opt, const gd_case_list *list)
{
    if (opt->case_id != NULL || list->n_sweeps == 0)
        return GD_EXIT_OK;
    sweep_print p = {opt, isatty(STDERR_FILENO) != 0, false};
    gd_sweep_outcome out;
    gd_error err;
    gd_error_init(&err);
    return gd_sweep_run_all(list, opt->jobs, opt->out_dir, on_sweep, &p, &out, &err) == GD_OK
               ? GD_EXIT_OK
               : GD_EXIT_FAILED;
}

