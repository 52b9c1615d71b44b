/* gdr_folder_find.c — the sub-folders of a results folder holding a file
 * (gdr_folder_find.h): readdir, stat, qsort. */
#include "gdr_folder_find.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int cmp_name(const void *a, const void *b)
{
    return strcmp((const char *)a, (const char *)b);
}

gd_status gdr_folders_with_file(const char *results_dir, const char *file,
                                char (**names)[GDR_FOLDER_NAME_MAX], size_t *count,
                                gd_error *err)
{
    *names = NULL;
    *count = 0;
    DIR *d = opendir(results_dir);
    if (d == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot list: %s", results_dir, strerror(errno));
    gd_status st = GD_OK;
    size_t cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strlen(e->d_name) >= GDR_FOLDER_NAME_MAX)
            continue;
        char path[4200];
        snprintf(path, sizeof path, "%s/%s/%s", results_dir, e->d_name, file);
        struct stat sb;
        if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode))
            continue;
        if (*count == cap) {
            size_t nc = cap ? 2 * cap : 8;
            char(*q)[GDR_FOLDER_NAME_MAX] = realloc(*names, nc * sizeof *q);
            if (q == NULL) {
                st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", results_dir);
                break;
            }
            *names = q;
            cap = nc;
        }
        memcpy((*names)[(*count)++], e->d_name, strlen(e->d_name) + 1); /* < NAME_MAX */
    }
    closedir(d);
    if (st != GD_OK) {
        free(*names);
        *names = NULL;
        *count = 0;
        return st;
    }
    if (*count > 1)
        qsort(*names, *count, sizeof **names, cmp_name);
    return GD_OK;
}
