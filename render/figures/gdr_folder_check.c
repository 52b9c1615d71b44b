/* gdr_folder_check.c — a results folder's sweep, tolerance-study and
 * rating files read once, strictly, before a report is drawn from it
 * (gdr_folder_check.h). Each file goes through the reader the figures and
 * the chapters use, so that what passes here is what they will read; the
 * parts are found the way they find them (gdr_sweeps_find, gdr_mc_find,
 * gdr_folders_with_file).
 *
 * Not here: the case folders' own files (gdr_results_load), anything
 * drawn or written.
 */
#include "gdr_folder_check.h"

#include <stdio.h>
#include <stdlib.h>

#include "gdr_folder_find.h"
#include "gdr_mc_results.h"
#include "gdr_rating_results.h"
#include "gdr_sweep_results.h"

/* <results_dir>/<name>[/<file>] into path[size]: GD_ERR_INPUT when longer. */
static gd_status join(char *path, size_t size, const char *dir, const char *name,
                      const char *file, gd_error *err)
{
    int n = file ? snprintf(path, size, "%s/%s/%s", dir, name, file)
                 : snprintf(path, size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= size)
        return gd_error_set(err, GD_ERR_INPUT, "%s/%s: path too long", dir, name);
    return GD_OK;
}

static gd_status check_sweeps(const char *dir, gdr_folder_part *bad, gd_error *err)
{
    gdr_sweep_names names;
    gd_status st = gdr_sweeps_find(dir, &names, err);
    gdr_sweep *s = malloc(sizeof *s); /* 4 kB of paths: not on the stack */
    if (st == GD_OK && s == NULL)
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", dir);
    for (size_t i = 0; i < names.count && st == GD_OK; ++i) {
        char sdir[4200], rpath[4200];
        st = join(sdir, sizeof sdir, dir, names.names[i], NULL, err);
        if (st == GD_OK)
            st = join(rpath, sizeof rpath, dir, names.names[i], "rating.csv", err);
        if (st == GD_OK) {
            st = gdr_sweep_load(sdir, s, err);
            if (st != GD_OK)
                *bad = GDR_PART_SWEEP;
        }
        if (st == GD_OK && gdr_rating_file_exists(rpath)) {
            gdr_rating_sweep r;
            st = gdr_rating_sweep_load(rpath, &r, err);
            if (st == GD_OK)
                st = gdr_rating_sweep_match(&r, s, rpath, err);
            if (st != GD_OK)
                *bad = GDR_PART_SWEEP_RATING;
            gdr_rating_sweep_fini(&r);
        }
        gdr_sweep_fini(s);
    }
    free(s);
    gdr_sweep_names_fini(&names);
    return st;
}

static gd_status check_montecarlo(const char *dir, gdr_folder_part *bad, gd_error *err)
{
    gdr_mc_names names;
    gd_status st = gdr_mc_find(dir, &names, err);
    gdr_mc *m = malloc(sizeof *m); /* large: not on the stack */
    if (st == GD_OK && m == NULL)
        st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", dir);
    for (size_t i = 0; i < names.count && st == GD_OK; ++i) {
        char mdir[4200];
        st = join(mdir, sizeof mdir, dir, names.names[i], NULL, err);
        if (st == GD_OK) {
            st = gdr_mc_load(mdir, m, err);
            if (st != GD_OK)
                *bad = GDR_PART_MONTECARLO;
            gdr_mc_fini(m);
        }
    }
    free(m);
    gdr_mc_names_fini(&names);
    return st;
}

static gd_status check_ratings(const char *dir, gdr_folder_part *bad, gd_error *err)
{
    char(*names)[GDR_FOLDER_NAME_MAX] = NULL;
    size_t count = 0;
    gd_status st = gdr_folders_with_file(dir, "rating.json", &names, &count, err);
    for (size_t i = 0; i < count && st == GD_OK; ++i) {
        char path[4200];
        st = join(path, sizeof path, dir, names[i], "rating.json", err);
        if (st == GD_OK) {
            gdr_rating r;
            st = gdr_rating_load(path, &r, err);
            if (st != GD_OK)
                *bad = GDR_PART_CASE_RATING;
            gdr_rating_fini(&r);
        }
    }
    free(names);
    return st;
}

gd_status gdr_folder_check_parts(const char *results_dir, gdr_folder_part *bad, gd_error *err)
{
    *bad = GDR_PART_NONE;
    gd_status st = check_sweeps(results_dir, bad, err);
    if (st == GD_OK)
        st = check_montecarlo(results_dir, bad, err);
    if (st == GD_OK)
        st = check_ratings(results_dir, bad, err);
    return st;
}
