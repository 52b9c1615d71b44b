/* gd_cli_montecarlo.c — the [montecarlo NAME] sections of a case file for
 * `run` and `report`: each section's plan made (its base case resolved)
 * and its steps checked against --max-steps before anything is solved;
 * the sections run after the cases and the sweeps with --jobs threads,
 * one live progress line on a terminal (rewritten with \r at most five
 * times a second: samples done of N,
 * samples per second, time left), plain lines when stderr is not a
 * terminal (one per tenth of the samples), nothing with --quiet; one
 * closing line per section (README, Commands).
 * Not here: the section itself (geardyn/montecarlo.h), its report chapter.
 */
#include <stdio.h>
#include <unistd.h>

#include "gd_cli.h"
#include "gd_sweep_size.h"
#include "geardyn/montecarlo.h"

bool gd_cli_montecarlo_check(const gd_cli_options *opt, const gd_case_list *list,
                             double *bytes, size_t *largest, double *largest_bytes)
{
    *bytes = 0.0;
    *largest = 0;
    *largest_bytes = -1.0;
    for (size_t i = 0; opt->case_id == NULL && i < list->n_montecarlo; i++) {
        gd_mc_plan *p;
        gd_error err;
        gd_error_init(&err);
        gd_mc_size z;
        gd_status st = gd_mc_plan_make(list, i, &p, &err);
        if (st == GD_OK) {
            st = gd_mc_size_estimate(p, &z, &err);
            if (st == GD_OK)
                st = gd_mc_size_check_steps(p, &z, opt->max_steps, &err);
            gd_mc_plan_free(p);
        }
        if (st != GD_OK) {
            fprintf(stderr, "%s\n", err.message);
            return false;
        }
        *bytes += gd_mc_size_bytes(&z);
        if (gd_mc_size_bytes(&z) > *largest_bytes) {
            *largest = i;
            *largest_bytes = gd_mc_size_bytes(&z);
        }
    }
    return true;
}

typedef struct {
    const gd_cli_options *opt;
    bool tty;
    bool line_open;          /* a progress line is on the terminal */
    double last_s;           /* when the progress line was last written */
    size_t next_plain;       /* not a terminal: the next count that gets a line */
    size_t failed_told;      /* SAMPLE_FAILED lines printed (at most a few) */
} mc_print;

#define FAILED_LINES_MAX 5

static void end_line(mc_print *p)
{
    if (p->line_open)
        fputc('\n', stderr);
    p->line_open = false;
}

static void on_mc(const gd_mc_event *ev, void *user)
{
    mc_print *p = user;
    if (p->opt->quiet)
        return;
    const double rate = ev->elapsed_s > 0.0 ? (double)ev->done / ev->elapsed_s : 0.0;
    const double left = rate > 0.0 ? (double)(ev->total - ev->done) / rate : 0.0;
    switch (ev->kind) {
    case GD_MC_SAMPLE:
        if (p->tty) {
            if (ev->done < ev->total && ev->elapsed_s - p->last_s < 0.2)
                return;
            p->last_s = ev->elapsed_s;
            fprintf(stderr, "\rgeardyn: %s: %zu of %zu samples, %.3g samples/s, %.0f s left   ",
                    ev->name, ev->done, ev->total, rate, left);
            fflush(stderr);
            p->line_open = true;
        } else if (ev->done >= p->next_plain && ev->done < ev->total) {
            fprintf(stderr, "geardyn: %s: %zu of %zu samples, %.3g samples/s, %.0f s left\n",
                    ev->name, ev->done, ev->total, rate, left);
            p->next_plain = ev->done + (ev->total / 10 > 0 ? ev->total / 10 : 1);
        }
        return;
    case GD_MC_SAMPLE_FAILED:
        if (p->failed_told++ < FAILED_LINES_MAX) {
            end_line(p);
            fprintf(stderr, "geardyn: %s\n", ev->message);
        }
        return;
    case GD_MC_WROTE:
        end_line(p);
        fprintf(stderr,
                "geardyn: %s: wrote %s/%s/ (samples.csv, statistics.json, params.json); %zu "
                "samples in %.3f s, %.3g samples/s",
                ev->name, p->opt->out_dir, ev->name, ev->total, ev->elapsed_s, rate);
        if (ev->failed > 0)
            fprintf(stderr, "; %zu failed (left out of the statistics)", ev->failed);
        fputc('\n', stderr);
        return;
    default:
        end_line(p);
        fprintf(stderr, "geardyn: montecarlo %s: %s\n", ev->name, ev->message);
        return;
    }
}

int gd_cli_montecarlo_run(const gd_cli_options *opt, const gd_case_list *list)
{
    if (opt->case_id != NULL)
        return GD_EXIT_OK;
    int rc = GD_EXIT_OK;
    for (size_t i = 0; i < list->n_montecarlo; i++) {
        mc_print p = {opt, isatty(STDERR_FILENO) != 0, false, 0.0, 0, 0};
        gd_error err;
        gd_error_init(&err);
        if (gd_montecarlo_run(opt->casefile, list, i, opt->jobs, opt->out_dir, on_mc, &p,
                              &err) != GD_OK)
            rc = GD_EXIT_FAILED;
    }
    return rc;
}
