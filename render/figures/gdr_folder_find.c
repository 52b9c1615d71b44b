/* gdr_folder_find.c — the sub-folders of a results folder holding a file
 * (gdr_folder_find.h): readdir, stat, qsort; and a folder's name. */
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

gd_status gdr_folder_path_and_name(const char *dir, char *path, size_t path_size, char *name,
                                   size_t name_size, const char *what, gd_error *err)
{
    size_t len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/')
        len--;
    if (len >= path_size)
        return gd_error_set(err, GD_ERR_INPUT, "%s: path too long", dir);
    memcpy(path, dir, len);
    path[len] = '\0';
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (strlen(base) >= name_size)
        return gd_error_set(err, GD_ERR_INPUT, "%s: %s name longer than %zu bytes", dir, what,
                            name_size - 1);
    memcpy(name, base, strlen(base) + 1); /* fits: checked above */
    return GD_OK;
}
