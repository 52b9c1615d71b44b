/* gd_pipeline.h — one case from resolved model to files on disk: solve,
 * steady-state summary, frequency-domain analysis, and the five files of
 * DIR/<id>/ (params.json, response.csv, summary.json by the contract;
 * spectrum.csv and modes.json). The CLI's run and report, and the
 * benchmark, all go through here, so they write the same thing.
 */
#ifndef GD_PIPELINE_H
#define GD_PIPELINE_H

#include <stddef.h>

#include "geardyn/model.h"
#include "geardyn/spectrum.h"
#include "geardyn/status.h"

/* What solving and writing one case cost (wall seconds). */
typedef struct {
    double solve_s, analysis_s, write_s;
    size_t rows;
    unsigned long steps;
} gd_pipeline_timing;

/* Solves m and writes out_dir/<id>/. *ws is a spectrum workspace reused
 * across cases: grown as needed, NULL at first, freed by the caller with
 * gd_spectrum_free. On failure nothing of the case is left half-written and
 * err names what failed (divergence: the time and the state). */
gd_status gd_pipeline_run_case(const gd_model *m, const char *out_dir, gd_window window,
                               gd_spectrum **ws, gd_pipeline_timing *timing, gd_error *err);

#endif
