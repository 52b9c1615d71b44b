/* gdr_json_read.c — a number of a results folder's JSON files, checked
 * (gdr_json_read.h). */
#include "gdr_json_read.h"

#include <math.h>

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
