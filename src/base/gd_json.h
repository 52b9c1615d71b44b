/* gd_json.h — the one way geardyn writes a JSON file: a cJSON tree printed
 * with numbers that read back to the same double, and written atomically
 * (gd_atomic_file.h).
 *
 * Numbers. Every number of the tree is printed as the shortest of %.15g,
 * %.16g, %.17g that reads back (strtod) to the same bits, always with '.'
 * for the point. cJSON's own printer is not used for numbers because
 * libcjson 1.7.15 accepts its %.15g form whenever it is within a relative
 * DBL_EPSILON of the value, not when it is equal: 0.1 + 0.2 comes out as
 * 0.3, 1.0000000000000002 as 1, and DBL_MAX as 1.79769313486232e+308, which
 * reads back as infinity. It also prints NaN and Inf as null; the writer
 * refuses them instead (GD_ERR_INPUT naming the key path, e.g.
 * "'out/x/summary.json': harmonics.amplitudes[3] = nan is not a finite
 * number"). A format that documents null for a non-finite value builds a
 * null node for it (gd_json_number_or_null).
 *
 * Layout: cJSON_Print's (tabs, one key per line) and a final newline.
 * Identical trees give byte-identical files.
 */
#ifndef GD_JSON_H
#define GD_JSON_H

#include <stdbool.h>
#include <stddef.h>

#include "gd_atomic_file.h"
#include "geardyn/status.h"

struct cJSON;

/* Room for the longest text gd_json_format_number writes (%.17g of a
 * double is at most 24 characters) and its NUL. */
#define GD_JSON_NUMBER_MAX 32

/* The shortest %.{15,16,17}g text of finite v that reads back bitwise,
 * with '.' as the point whatever the locale. */
void gd_json_format_number(char out[GD_JSON_NUMBER_MAX], double v);

/* Adds item to obj under key. On a NULL obj or item (a failed cJSON_Create*),
 * or when cJSON cannot copy the key,
 * deletes item and returns false, so builders chain "ok = ok && ...". */
bool gd_json_add(struct cJSON *obj, const char *key, struct cJSON *item);

/* Appends item to the array arr; on a NULL arr or item deletes item and
 * returns false, like gd_json_add. */
bool gd_json_append(struct cJSON *arr, struct cJSON *item);

/* The end of a builder: o when ok, otherwise o deleted and NULL (a builder
 * that ran out of memory hands back nothing, never half a tree). */
struct cJSON *gd_json_finish(struct cJSON *o, bool ok);

/* A number node for finite x, a null node otherwise (for the formats that
 * document null). NULL when out of memory. */
struct cJSON *gd_json_number_or_null(double x);

/* gd_json_add of gd_json_number_or_null(x): a number, or null when x is
 * not finite; false (nothing added) when out of memory. */
bool gd_json_add_number(struct cJSON *obj, const char *key, double x);

/* An array of the n numbers x (NULL when out of memory). Non-finite
 * entries are left as numbers: the writer refuses them. */
struct cJSON *gd_json_number_array(const double *x, size_t n);

/* Prints root into a temporary of path (gd_atomic_file_open ... finish): f
 * is STAGED on success, for a caller that commits several files together;
 * on failure nothing is left on disk. root NULL (a builder that ran out of
 * memory) is GD_ERR_NOMEM. Every number node of root is turned into a raw
 * node holding its text: the tree stays the caller's to cJSON_Delete. */
gd_status gd_json_stage_file(gd_atomic_file *f, const char *path, struct cJSON *root,
                             gd_error *err);

/* gd_json_stage_file, then the rename onto path. */
gd_status gd_json_write_file(const char *path, struct cJSON *root, gd_error *err);

/* gd_json_write_file onto dir/name, taking root (deleted on every return):
 * for the builders whose tree is written once and dropped. root NULL is
 * GD_ERR_NOMEM "dir/name: out of memory"; a path over GD_ATOMIC_PATH_MAX
 * is GD_ERR_IO "'dir/name': path too long". */
gd_status gd_json_write_file_in(const char *dir, const char *name, struct cJSON *root,
                                gd_error *err);

/* Reads the file at path whole and parses it into *out (the caller frees
 * it with cJSON_Delete). GD_ERR_IO "PATH: cannot open: why" / "PATH: read
 * failed", GD_ERR_INPUT "PATH:LINE: not valid JSON" (the line cJSON
 * stopped at), GD_ERR_NOMEM; *out is NULL then. */
gd_status gd_json_read_file(const char *path, struct cJSON **out, gd_error *err);

#endif
