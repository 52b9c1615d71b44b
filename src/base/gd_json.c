/* gd_json.c — JSON files with round-tripping numbers, written atomically
 * (why cJSON's number printer is not used: gd_json.h).
 *
 * The numbers are printed by turning every number node into a raw node
 * holding our text just before cJSON_Print, which copies raw nodes
 * verbatim; the rest of the layout is cJSON's. The text is
 * gd_format_double_shortest's, the first of %.15g, %.16g and %.17g that
 * reads back, exactly as glibc's correctly rounded printf and strtod
 * decide it, so it is deterministic.
 *
 * Why not a library's printer: cJSON (the project's JSON library, reader
 * and writer) lays the tree out; only its print_number is bypassed. In
 * libcjson 1.7.15 that tries %1.15g, keeps it when sscanf reads back a value
 * within a relative DBL_EPSILON (compare_double), else prints %1.17g: on
 * this machine 0.1 + 0.2 comes out as 0.3 and DBL_MAX as
 * 1.79769313486232e+308, which reads back as inf. json-c and jansson are
 * packaged too, but would be a second JSON library for the same trees.
 */
#include "gd_json.h"

#include <assert.h>
#include <errno.h>
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_format.h"

#define KEY_PATH_MAX 512       /* "a.b[3].c" of a node, for messages */

void gd_json_format_number(char out[GD_JSON_NUMBER_MAX], double v)
{
    /* The first of %.15g, %.16g, %.17g that reads back, mostly without
     * snprintf or strtod (gd_format.h); a snprintf loop took some 9 000
     * instructions a number, a ninth of `run` (README, Speed). */
    _Static_assert(GD_JSON_NUMBER_MAX >= GD_FORMAT_DOUBLE17_MAX + 1, "room for the text");
    if (isfinite(v))
        gd_format_double_shortest(v, out);
    else
        snprintf(out, GD_JSON_NUMBER_MAX, "%.17g", v);   /* inf, nan: as %.15g has them */
}

bool gd_json_add(cJSON *obj, const char *key, cJSON *item)
{
    if (obj == NULL || item == NULL) {
        cJSON_Delete(item);
        return false;
    }
    /* cJSON copies the key; when that copy fails the item is not added and
     * is still ours to free. */
    if (!cJSON_AddItemToObject(obj, key, item)) {
        cJSON_Delete(item);
        return false;
    }
    return true;
}

bool gd_json_append(cJSON *arr, cJSON *item)
{
    if (arr == NULL || item == NULL || !cJSON_AddItemToArray(arr, item)) {
        cJSON_Delete(item);
        return false;
    }
    return true;
}

cJSON *gd_json_finish(cJSON *o, bool ok)
{
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

cJSON *gd_json_number_or_null(double x)
{
    return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull();
}

bool gd_json_add_number(cJSON *obj, const char *key, double x)
{
    return gd_json_add(obj, key, gd_json_number_or_null(x));
}

cJSON *gd_json_number_array(const double *x, size_t n)
{
    assert(x != NULL || n == 0);
    cJSON *a = cJSON_CreateArray();
    for (size_t i = 0; a != NULL && i < n; i++) {
        if (!gd_json_append(a, cJSON_CreateNumber(x[i]))) {
            cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

/* Where raw_numbers is: the item and its index in its parent, below the
 * frame of the parent (NULL at the root's children). */
typedef struct key_frame {
    const struct key_frame *up;
    const cJSON *item;
    size_t index;
} key_frame;

/* The key path "a.b[3].c" of frame f into out (cap bytes, truncated as
 * snprintf truncates). Made only for the message of a refused number:
 * making it for every node took a snprintf each, 7 692 of them in `run
 * examples/paper.ini`, 1.4 % of its instructions (callgrind). */
static void key_path_of(const key_frame *f, char *out, size_t cap)
{
    if (f == NULL) {
        out[0] = '\0';
        return;
    }
    key_path_of(f->up, out, cap);
    const size_t len = strlen(out);
    if (f->item->string != NULL)
        snprintf(out + len, cap - len, "%s%s", len > 0 ? "." : "", f->item->string);
    else
        snprintf(out + len, cap - len, "[%zu]", f->index);
}

/* Turns every number below node into a raw token of our form, refusing a
 * non-finite one by its key path (up: node's frame). The node is changed
 * in place: cJSON_Delete frees valuestring of any node with cJSON's
 * allocator, which cJSON_malloc is. */
static gd_status raw_numbers(cJSON *node, const char *file, const key_frame *up, gd_error *err)
{
    gd_status st = GD_OK;
    size_t index = 0;
    for (cJSON *c = node->child; c != NULL && st == GD_OK; c = c->next, index++) {
        const key_frame here = {up, c, index};
        if (cJSON_IsNumber(c)) {
            if (!isfinite(c->valuedouble)) {
                char path[KEY_PATH_MAX];
                key_path_of(&here, path, sizeof path);
                st = gd_error_set(err, GD_ERR_INPUT, "'%s': %s = %g is not a finite number",
                                  file, path, c->valuedouble);
                break;
            }
            char text[GD_JSON_NUMBER_MAX];
            gd_json_format_number(text, c->valuedouble);
            size_t size = strlen(text) + 1;
            char *raw = cJSON_malloc(size);
            if (raw == NULL) {
                st = gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory printing the JSON",
                                  file);
                break;
            }
            memcpy(raw, text, size);
            c->type = cJSON_Raw;
            c->valuestring = raw;
        } else if (cJSON_IsObject(c) || cJSON_IsArray(c)) {
            st = raw_numbers(c, file, &here, err);
        }
    }
    return st;
}

gd_status gd_json_stage_file(gd_atomic_file *f, const char *path, cJSON *root, gd_error *err)
{
    assert(f != NULL && path != NULL);
    if (root == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory building the JSON", path);
    gd_status st = raw_numbers(root, path, NULL, err);
    if (st != GD_OK)
        return st;
    char *text = cJSON_Print(root);
    if (text == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory printing the JSON", path);
    st = gd_atomic_file_open(f, path, err);
    if (st == GD_OK)
        st = gd_atomic_file_write(f, text, strlen(text), err);
    if (st == GD_OK)
        st = gd_atomic_file_write(f, "\n", 1, err);
    if (st == GD_OK)
        st = gd_atomic_file_finish(f, err);
    cJSON_free(text);
    return st;
}

gd_status gd_json_write_file(const char *path, cJSON *root, gd_error *err)
{
    gd_atomic_file f = {0};
    gd_status st = gd_json_stage_file(&f, path, root, err);
    if (st == GD_OK)
        st = gd_atomic_file_commit(&f, err);
    gd_atomic_file_abort(&f);
    return st;
}

gd_status gd_json_write_file_in(const char *dir, const char *name, cJSON *root,
                                gd_error *err)
{
    char path[GD_ATOMIC_PATH_MAX];
    gd_status st;
    if (root == NULL)
        st = gd_error_set(err, GD_ERR_NOMEM, "%s/%s: out of memory", dir, name);
    else if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path)
        st = gd_error_set(err, GD_ERR_IO, "'%s/%s': path too long", dir, name);
    else
        st = gd_json_write_file(path, root, err);
    cJSON_Delete(root);
    return st;
}

gd_status gd_json_read_file(const char *path, struct cJSON **out, gd_error *err)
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
