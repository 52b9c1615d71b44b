/* gdr_json_read.h — a number at a key of a results folder's JSON file
 * (read with gd_json_read_file, src/base/gd_json.h), with the key's
 * dotted path in the message. */
#ifndef GDR_JSON_READ_H
#define GDR_JSON_READ_H

#include <stdbool.h>

#include <cjson/cJSON.h>

#include "geardyn/status.h"

/* The finite number at key of o into *v; where is the dotted path to o
 * ("outputs.dynamic_factor.", "" at the top) for the message
 * `PATH: key "WHEREKEY": missing | not a number [or null]`. null_ok: a JSON
 * null gives NaN. */
gd_status gdr_json_number(const char *path, const cJSON *o, const char *key, const char *where,
                          bool null_ok, double *v, gd_error *err);

#endif
