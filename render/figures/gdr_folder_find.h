/* gdr_folder_find.h — the sub-folders of a results folder that hold a
 * given file (a sweep folder holds sweep.csv, a tolerance-study folder
 * statistics.json), by name: how the figures and the report find the
 * folders beside the case folders. */
#ifndef GDR_FOLDER_FIND_H
#define GDR_FOLDER_FIND_H

#include <stddef.h>

#include "geardyn/status.h"

/* Longest folder name taken, with its NUL (longer names are skipped). */
#define GDR_FOLDER_NAME_MAX 64

/* The names of results_dir's sub-folders (not starting with '.') that
 * hold the regular file `file`, sorted by strcmp, into *names (malloc'd,
 * the caller frees; NULL when none) and *count. GD_ERR_IO when the folder
 * cannot be listed, GD_ERR_NOMEM; *names NULL and *count 0 then. */
gd_status gdr_folders_with_file(const char *results_dir, const char *file,
                                char (**names)[GDR_FOLDER_NAME_MAX], size_t *count,
                                gd_error *err);

/* dir without its trailing slashes into path[path_size], and its last
 * component into name[name_size]: a sweep's or a study's folder and the
 * name the report calls it by. GD_ERR_INPUT "DIR: path too long" or
 * "DIR: WHAT name longer than N bytes" (what: "sweep", "study"). */
gd_status gdr_folder_path_and_name(const char *dir, char *path, size_t path_size, char *name,
                                   size_t name_size, const char *what, gd_error *err);

#endif
