/* figures_results.h — a results folder for the figure tests: a short copy
 * of the paper's case (examples/paper.ini with t_end 0.2 s and t_steady
 * 0.1 s, 28 mesh periods, 14 steady; the [sensitivity] sections, which do
 * not change the cases, left out) written to DIR/case.ini and run with the
 * built geardyn into DIR; then the study's own files that the report reads
 * (cases.json, each case's derived.json: src/io/gd_study_derived.h) are
 * written from the same case file, as `geardyn report` lays the folder out
 * (without its audit, sensitivity and provenance, which these tests add
 * themselves where they need them).
 */
#ifndef FIGURES_RESULTS_H
#define FIGURES_RESULTS_H

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "gd_study_derived.h"

/* The cases of dir/case.ini resolved (caller frees with
 * figures_models_free); NULL on failure. */
static gd_model *figures_models(const char *dir, size_t *n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/case.ini", dir);
    gd_case_list list = {0};
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(path, &list, &err) != GD_OK)
        return NULL;
    gd_model *m = calloc(list.count, sizeof *m);
    for (size_t i = 0; m != NULL && i < list.count; i++)
        if (gd_model_resolve(&list.cases[i], &m[i], &err) != GD_OK) {
            free(m);
            m = NULL;
        }
    *n = list.count;
    gd_case_list_fini(&list);
    return m;
}

static void figures_models_free(gd_model *m, size_t n)
{
    for (size_t i = 0; m != NULL && i < n; i++)
        gd_model_fini(&m[i]);
    free(m);
}

/* cases.json and every case's derived.json (written: params.json exists). */
static int figures_write_derived(const char *dir)
{
    size_t n = 0;
    gd_model *m = figures_models(dir, &n);
    if (m == NULL)
        return -1;
    gd_error err;
    gd_error_init(&err);
    int rc = gd_study_write_cases(dir, m, n, &err) == GD_OK ? 0 : -1;
    for (size_t i = 0; rc == 0 && i < n; i++)
        rc = gd_study_write_derived(dir, &m[i], true, &err) == GD_OK ? 0 : -1;
    figures_models_free(m, n);
    return rc;
}

/* Fills dir (a fresh mkdtemp folder); returns 0 on success. */
static int figures_make_results(char *dir, size_t n, const char *tag)
{
    snprintf(dir, n, "/tmp/gd_test_%s.XXXXXX", tag);
    if (mkdtemp(dir) == NULL)
        return -1;
    FILE *in = fopen(GD_SOURCE_DIR "/examples/paper.ini", "rb");
    char path[1024];
    snprintf(path, sizeof path, "%s/case.ini", dir);
    FILE *out = fopen(path, "wb");
    if (in == NULL || out == NULL) {
        if (in)
            fclose(in);
        if (out)
            fclose(out);
        return -1;
    }
    char line[1024];
    bool skip = false;
    while (fgets(line, sizeof line, in)) {
        if (line[0] == '[')
            skip = strncmp(line, "[sensitivity", 12) == 0;
        if (skip)
            continue;
        if (strncmp(line, "t_end_s", 7) == 0)
            fputs("t_end_s = 0.2\n", out);
        else if (strncmp(line, "t_steady_s", 10) == 0)
            fputs("t_steady_s = 0.1\n", out);
        else
            fputs(line, out);
    }
    fclose(in);
    if (fclose(out) != 0)
        return -1;
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' run '%s/case.ini' --out '%s' >'%s/run.log' 2>&1",
             GD_GEARDYN_EXE, dir, dir, dir);
    if (system(cmd) != 0)
        return -1;
    return figures_write_derived(dir);
}

#endif
