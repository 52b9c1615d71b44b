/* gd_study_parts.h — the pieces of gd_study_run (gd_study.c) that a partial
 * run needs (gd_shard.c: a shard of a study, or one MPI rank's items):
 * the same functions the study calls, so that a case solved in a shard is
 * the same bytes as in the study. Not here: the order in which the study
 * calls them (gd_study.c), what a shard owns (gd_shard.h).
 */
#ifndef GD_STUDY_PARTS_H
#define GD_STUDY_PARTS_H

#include <stdbool.h>
#include <stddef.h>

#include "gd_pipeline.h"
#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/study.h"

struct cJSON;

/* Every case of casefile resolved with opt's stride override (bad input:
 * GD_ERR_INPUT naming file and case). */
gd_status gd_study_load_models(const char *casefile, const gd_study_options *opt,
                               gd_model **models, size_t *count, gd_report_settings *settings,
                               gd_error *err);
/* DIR/case.ini (a byte copy), DIR/report_settings.json. */
gd_status gd_study_copy_file(const char *from, const char *to, gd_error *err);
gd_status gd_study_write_report_settings(const char *dir, const gd_report_settings *s,
                                         gd_error *err);
/* dup_of[i]: the first case solving as case i, or -1. */
void gd_study_find_duplicates(const gd_model *models, size_t n, long *dup_of);
/* m's folder in dir as a copy of dir/<from>/ (a twin, see gd_study.c). */
gd_status gd_study_copy_case(const char *dir, const char *from, const gd_model *m,
                             gd_error *err);
/* gd_pipeline_extra_fn of the study: derived.json into the case folder. */
gd_status gd_study_extra_derived(const char *folder, const gd_model *m, void *ctx,
                                 gd_error *err);
/* provenance.json's tree for models[0..n) (README, Output files). */
struct cJSON *gd_study_provenance_json(const char *input, const gd_model *models, size_t n,
                                       const long *dup_of, const gd_pipeline_timing *t,
                                       const bool *ok, const gd_error *case_err,
                                       const double *audit_s, const gd_study_outcome *o);

#endif
