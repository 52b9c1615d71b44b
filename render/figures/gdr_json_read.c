/* gdr_json_read.c — a results folder's JSON files read back
 * (gdr_json_read.h): the file read whole in 4 KiB pieces, parsed by cJSON. */
#include "gdr_json_read.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

gd_status gdr_json_read_file(const char *path, cJSON **out, gd_error *err)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    char *buf = NULL;
    size_t len = 0, cap = 0;
    gd_status st = GD_OK;
    for (;;) {
        if (len + 4096 + 1 > cap) {
            size_t nc = cap ? 2 * cap : 8192;
            char *q = realloc(buf, nc);
            if (q == NULL) {
                st = gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            buf = q;
            cap = nc;
        }
        size_t got = fread(buf + len, 1, 4096, fp);
        len += got;
        if (got < 4096) {
            if (ferror(fp))
                st = gd_error_set(err, GD_ERR_IO, "%s: read failed", path);
            break;
        }
    }
    fclose(fp);
    if (st == GD_OK) {
        buf[len] = '\0';
        *out = cJSON_Parse(buf);
        if (*out == NULL) {
            /* The line cJSON stopped at, for the message. */
            const char *at = cJSON_GetErrorPtr();
            long line = 1;
            for (const char *c = buf; at != NULL && c < at && *c; ++c)
                line += *c == '\n';
            st = gd_error_set(err, GD_ERR_INPUT, "%s:%ld: not valid JSON", path, line);
        }
    }
    free(buf);
    return st;
}

gd_status gdr_json_number(const char *path, const cJSON *o, const char *key, const char *where,
                          bool null_ok, double *v, gd_error *err)
{
    const cJSON *j = cJSON_GetObjectItemCaseSensitive(o, key);
    if (null_ok && cJSON_IsNull(j)) {
        *v = NAN;
        return GD_OK;
    }
    if (!cJSON_IsNumber(j) || !isfinite(j->valuedouble))
        return gd_error_set(err, GD_ERR_INPUT, "%s: key \"%s%s\": %s", path, where, key,
                            j == NULL ? "missing"
                                      : (null_ok ? "not a number or null" : "not a number"));
    *v = j->valuedouble;
    return GD_OK;
}
