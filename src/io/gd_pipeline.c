/* gd_pipeline.c — solve, summarise, analyse and write one case (see
 * gd_pipeline.h). The contract files are written together (gd_output), then
 * the analysis files; each file is atomic.
 */
#include "gd_pipeline.h"

#include <stdio.h>

#include "gd_analysis_output.h"
#include "gd_clock.h"
#include "gd_output.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"

/* Grows the shared spectrum workspace to hold n samples. */
static gd_status ensure_workspace(gd_spectrum **ws, size_t n, gd_error *err)
{
    if (*ws != NULL && gd_spectrum_max_n(*ws) >= n)
        return GD_OK;
    gd_spectrum_free(*ws);
    *ws = gd_spectrum_alloc(n < 2 ? 2 : n, err);
    return *ws != NULL ? GD_OK : err->status;
}

gd_status gd_pipeline_run_case(const gd_model *m, const char *out_dir, gd_window window,
                               gd_spectrum **ws, gd_pipeline_timing *timing, gd_error *err)
{
    *timing = (gd_pipeline_timing){0};
    gd_response r = {0};
    gd_status st = gd_solve(m, &r, err);
    if (st != GD_OK)
        return st;
    timing->solve_s = r.solve_seconds;
    timing->rows = r.rows;
    timing->steps = r.steps;

    double t0 = gd_clock_seconds();
    gd_summary s;
    gd_summary_compute(m, &r, &s);
    gd_analysis analysis;
    st = ensure_workspace(ws, gd_analysis_window_rows(m, &r), err);
    if (st == GD_OK)
        st = gd_analysis_compute(m, &r, window, *ws, &analysis, err);
    double t1 = gd_clock_seconds();
    timing->analysis_s = t1 - t0;

    char case_dir[GD_PATH_MAX + GD_CASE_ID_MAX + 2];
    snprintf(case_dir, sizeof case_dir, "%s/%s", out_dir, m->spec.id);
    if (st == GD_OK)
        st = gd_output_write_case(out_dir, m, &r, &s, gd_analysis_summary_extend, &analysis,
                                  err);
    if (st == GD_OK)
        st = gd_analysis_write_case(case_dir, m, &r, window, *ws, err);
    timing->write_s = gd_clock_seconds() - t1;
    gd_response_fini(&r);
    return st;
}
