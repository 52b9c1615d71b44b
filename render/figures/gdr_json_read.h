/* gdr_json_read.h — reading the JSON files of a results folder back for
 * the figures and the report: a whole file parsed with cJSON (an error
 * names the file and the line cJSON stopped at), and a number at a key
 * with the key's dotted path in the message. Not here: writing (src/base
 * gd_json.h writes every JSON file of the solver). */
#ifndef GDR_JSON_READ_H
#define GDR_JSON_READ_H

#include <stdbool.h>

#include <cjson/cJSON.h>

#include "geardyn/status.h"

/* Parses the file at path into *out (the caller frees it with
 * cJSON_Delete). GD_ERR_IO "PATH: cannot open: why" / "PATH: read failed",
 * GD_ERR_INPUT "PATH:LINE: not valid JSON", GD_ERR_NOMEM; *out NULL then. */
gd_status gdr_json_read_file(const char *path, cJSON **out, gd_error *err);

/* The finite number at key of o into *v; where is the dotted path to o
 * ("outputs.dynamic_factor.", "" at the top) for the message
 * `PATH: key "WHEREKEY": missing | not a number [or null]`. null_ok: a JSON
 * null gives NaN. */
gd_status gdr_json_number(const char *path, const cJSON *o, const char *key, const char *where,
                          bool null_ok, double *v, gd_error *err);

#endif
