/* gd_cli_sweeps.c — the [sweep NAME] sections of a case file for `run` and
 * `report`: read and checked (every point's model resolved, and the
 * [montecarlo NAME] plans made, gd_cli_montecarlo.c) before anything
 * is solved, run after the cases with one live progress line on a terminal
 * (rewritten with \r) and one closing line per sweep (README, Commands).
 * Not here: the sweep itself (geardyn/sweep.h), its figures (render/).
 */
#include <stdio.h>
#include <unistd.h>

#include "gd_cli.h"
#include "geardyn/sweep.h"

bool gd_cli_sweeps_load(const gd_cli_options *opt, gd_case_list *out)
{
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(opt->casefile, out, &err) != GD_OK) {
        fprintf(stderr, "%s\n", err.message);
        return false;
    }
    for (size_t i = 0; opt->case_id == NULL && i < out->n_sweeps; i++)
        if (gd_sweep_check(&out->sweeps[i], &err) != GD_OK) {
            fprintf(stderr, "%s\n", err.message);
            gd_case_list_fini(out);
            return false;
        }
    if (!gd_cli_montecarlo_check(opt, out)) {
        gd_case_list_fini(out);
        return false;
    }
    return true;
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

