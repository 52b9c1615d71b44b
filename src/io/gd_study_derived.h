/* gd_study_derived.h — the study's files that the report reads instead of
 * resolving the case file again: DIR/cases.json (the case list) and
 * DIR/<id>/derived.json (README.md, "Output files", lists the keys).
 * Written by gd_study_run (geardyn/study.h); internal to src/io.
 */
#ifndef GD_STUDY_DERIVED_H
#define GD_STUDY_DERIVED_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/model.h"
#include "geardyn/status.h"

/* The stiffness curves of derived.json: samples per mesh period and the
 * number of periods (samples at tau = i / per_period, i = 0 .. n - 1). */
enum { GD_DERIVED_SAMPLES_PER_PERIOD = 400, GD_DERIVED_PERIODS = 2,
       GD_DERIVED_SAMPLES = GD_DERIVED_SAMPLES_PER_PERIOD * GD_DERIVED_PERIODS + 1 };

/* DIR/cases.json: {"cases": [{"id", "title", "study"}, ...]} in file order. */
gd_status gd_study_write_cases(const char *dir, const gd_model *models, size_t n,
                               gd_error *err);

/* DIR/<id>/derived.json of the resolved model m (no solve). written: the
 * case's params.json exists; when not (the case failed), derived.json
 * carries the same object under "params" so that the report still shows
 * the resolved inputs. */
gd_status gd_study_write_derived(const char *dir, const gd_model *m, bool written,
                                 gd_error *err);

/* The same file into an existing folder (the temporary case folder of
 * gd_pipeline_run_case_ex, so that it is committed with the case). */
gd_status gd_study_write_derived_into(const char *folder, const gd_model *m, bool written,
                                      gd_error *err);

/* The folder of a case that failed: DIR/<id>/ committed whole
 * (gd_casedir.h) with derived.json alone, written = false. */
gd_status gd_study_write_failed_case(const char *dir, const gd_model *m, gd_error *err);

#endif
