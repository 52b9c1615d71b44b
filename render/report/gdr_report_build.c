/* gdr_report_build.c — a results folder to its report in one call
 * (gdr_report.h): read back, every figure drawn, the page written, with
 * the caller's hook between the figures and the page (where `geardyn
 * report` joins the animation it renders beside). The cases' rows and
 * spectra come from the caller's in-memory store when it gives one
 * (gdr_results_memory: `geardyn report CASEFILE`), else from the files.
 * Not here: solving or
 * anything of the case file (the study wrote the folder), and printing.
 */
#define _XOPEN_SOURCE 700 /* access */

#include "gdr_report.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "gd_clock.h"
#include "gdr_figures.h"
#include "gdr_plot.h"
#include "gdr_results.h"
#include "gdr_review.h"

/* The process's CPU seconds (all threads): the stages' CPU split, which a
 * loaded machine's wall times cannot give. */
static double cpu_seconds(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void stage(const gdr_build_options *opt, gdr_build_stage s, const char *dir)
{
    if (opt != NULL && opt->stage != NULL)
        opt->stage(s, dir, opt->user);
}

gd_status gdr_report_build(const char *dir, const gdr_build_options *opt,
                           gdr_build_outcome *out, gd_error *err)
{
    gdr_build_outcome o = {0};
    gdr_results res = {0};
    gdr_figure_list figs = {0};
    stage(opt, GDR_BUILD_READING, dir);
    double t0 = gd_clock_seconds(), c0 = cpu_seconds();
    gd_status st = gdr_results_load_memory(dir, opt != NULL ? opt->memory : NULL, &res, err);
    double t1 = gd_clock_seconds(), c1 = cpu_seconds();
    o.load_s = t1 - t0;
    o.load_cpu_s = c1 - c0;
    o.failed_cases = st == GD_OK ? res.failed_count : 0;
    char figdir[GD_PATH_MAX + 16];
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    if (st == GD_OK)
        st = gdr_review_write(&res, &o.review_failed, err);
    if (st == GD_OK) {
        stage(opt, GDR_BUILD_DRAWING, dir);
        /* The Campbell diagrams' margin bands: [review]'s
         * resonance_margin_min_percent when the case file sets it. */
        gdr_figure_options fo;
        if (opt != NULL)
            fo = opt->figures;
        else
            memset(&fo, 0, sizeof fo);
        gdr_review_limits lim;
        gdr_review_limits_from_json(res.settings, &lim);
        if (lim.set && isfinite(lim.resonance_margin_min_percent) &&
            lim.resonance_margin_min_percent > 0.0)
            fo.resonance_margin_percent = lim.resonance_margin_min_percent;
        st = gdr_figures_draw_all_opts(&res, figdir, &fo, &figs, err);
    }
    double t2 = gd_clock_seconds();
    o.draw_cpu_s = cpu_seconds() - c1;
    /* Drawing = the whole figure stage: building, rendering and writing
     * each figure as PNG, SVG, PDF and CSV. */
    o.draw_s = t2 - t1;
    const char *rel = opt != NULL ? opt->animation_rel_dir : NULL;
    bool have_anim = false;
    double anim_s = -1.0;
    if (opt != NULL && opt->before_page != NULL) {
        stage(opt, GDR_BUILD_WAITING, dir);
        have_anim = opt->before_page(opt->user, &anim_s);
    } else if (rel != NULL) {
        char fj[GD_PATH_MAX + 64];
        snprintf(fj, sizeof fj, "%s/%s/frames.json", dir, rel);
        have_anim = access(fj, R_OK) == 0;
    }
    double t3 = gd_clock_seconds(), c3 = cpu_seconds();
    o.wait_s = t3 - t2;
    if (st == GD_OK) {
        stage(opt, GDR_BUILD_WRITING, dir);
        gdr_report_options ro;
        gdr_report_options_default(&ro);
        ro.draw_s = o.draw_s;
        ro.animation_rel_dir = have_anim ? rel : NULL;
        ro.animation_s = have_anim ? anim_s : -1.0;
        st = gdr_report_write(&res, &figs, &ro, err);
    }
    o.report_s = gd_clock_seconds() - t3;
    o.report_cpu_s = cpu_seconds() - c3;
    gdr_figure_list_fini(&figs);
    gdr_results_fini(&res);
    /* the font caches, once, so that a leak checker sees a clean heap */
    gdr_plot_release_caches();
    if (out != NULL)
        *out = o;
    return st;
}
