/* gd_shard_merge.c — gd_shard_merge (geardyn/shard.h): N shard folders
 * joined into one results folder. Every check is made before anything is
 * written: each folder's shard.json read (no shard.json: the shard did not
 * finish), the same case file (sha256) and geardyn version in all, the
 * same N, each K once and none missing, each item of the file in exactly
 * the shard that owns it, every folder a shard.json lists present. Then
 * case.ini, cases.json and report_settings.json are copied from shard 0,
 * each item's folders copied whole (gd_casedir.h: a temporary folder
 * renamed into place; the files hard-linked when the filesystem allows,
 * else copied), and the study-level files written from the fragments
 * (gd_shard_assemble).
 *
 * Not here: solving anything, reading the case file (a shard folder
 * holds all the merge needs; the case file's tables may not be reachable
 * from where the merge runs).
 */
#define _XOPEN_SOURCE 700

#include "geardyn/shard.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_casedir.h"
#include "gd_sha256.h"
#include "gd_shard.h"
#include "gd_study_parts.h"

typedef struct {
    const char *dir;
    cJSON *root;
    const char *sha, *version;
    int shard, shards;
    size_t items, cases;
    bool has_sensitivity;
} manifest;

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf != NULL) {
        if (n + 1 >= cap) {
            char *q = realloc(buf, cap * 2);
            if (q == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = q;
            cap *= 2;
        }
        size_t k = fread(buf + n, 1, cap - n - 1, f);
        n += k;
        if (k == 0)
            break;
    }
    if (buf != NULL && ferror(f)) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    if (buf != NULL)
        buf[n] = '\0';
    return buf;
}

static bool whole_number(const cJSON *o, const char *key, double lo, double hi, double *out)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsNumber(v) || v->valuedouble < lo || v->valuedouble > hi ||
        v->valuedouble != (double)(long long)v->valuedouble)
        return false;
    *out = v->valuedouble;
    return true;
}

static gd_status read_manifest(const char *dir, manifest *m, gd_error *err)
{
    memset(m, 0, sizeof *m);
    m->dir = dir;
    char path[GD_ATOMIC_PATH_MAX];
    if ((size_t)snprintf(path, sizeof path, "%s/shard.json", dir) >= sizeof path)
        return gd_error_set(err, GD_ERR_INPUT, "%s: path too long", dir);
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return gd_error_set(err, GD_ERR_INPUT, "%s: no such folder", dir);
    char *text = read_all(path);
    if (text == NULL)
        return gd_error_set(err, GD_ERR_INPUT,
                            "%s: not a finished shard: no shard.json (its geardyn run --shard "
                            "did not end)", dir);
    m->root = cJSON_Parse(text);
    free(text);
    const cJSON *r = m->root;
    const cJSON *sha = cJSON_GetObjectItemCaseSensitive(r, "case_file_sha256");
    const cJSON *ver = cJSON_GetObjectItemCaseSensitive(r, "geardyn_version");
    double k = 0, n = 0, items = 0, cases = 0;
    if (!cJSON_IsString(sha) || !cJSON_IsString(ver) ||
        !whole_number(r, "shards", 1, GD_SHARD_MAX, &n) ||
        !whole_number(r, "shard", 0, n - 1, &k) || !whole_number(r, "items", 0, 1e15, &items) ||
        !whole_number(r, "cases", 0, 1e15, &cases) ||
        !cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(r, "owned")) ||
        !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(r, "provenance_head"))) {
        cJSON_Delete(m->root);
        m->root = NULL;
        return gd_error_set(err, GD_ERR_INPUT,
                            "%s: shard.json is not a shard manifest (README, Output files)", path);
    }
    m->sha = sha->valuestring;
    m->version = ver->valuestring;
    m->shard = (int)k;
    m->shards = (int)n;
    m->items = (size_t)items;
    m->cases = (size_t)cases;
    m->has_sensitivity = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(r, "has_sensitivity"));
    return GD_OK;
}

static bool is_dir(const char *dir, const char *name)
{
    char path[GD_ATOMIC_PATH_MAX];
    struct stat sb;
    return (size_t)snprintf(path, sizeof path, "%s/%s", dir, name) < sizeof path &&
           stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* The folders item frag puts in a results folder, and whether each must
 * be there (written) or may be (a failed case's folder of derived.json). */
typedef void (*folder_fn)(const char *name, bool required, void *ctx);

static void each_folder(const cJSON *frag, folder_fn fn, void *ctx)
{
    const cJSON *kind = cJSON_GetObjectItemCaseSensitive(frag, "kind");
    if (cJSON_IsString(kind) && strcmp(kind->valuestring, "sweep") == 0) {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(frag, "name");
        if (cJSON_IsString(name) && cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(frag, "written")))
            fn(name->valuestring, true, ctx);
        return;
    }
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(frag, "cases")) {
        const cJSON *id = cJSON_GetObjectItemCaseSensitive(c, "id");
        if (cJSON_IsString(id))
            fn(id->valuestring, cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(c, "written")), ctx);
    }
}

typedef struct {
    const char *dir;
    const char *missing;      /* the first required folder not there */
} check_ctx;

static void check_folder(const char *name, bool required, void *ctx)
{
    check_ctx *c = ctx;
    if (required && c->missing == NULL && !is_dir(c->dir, name))
        c->missing = name;
}

/* from -> to: a hard link, else a copy (atomic either way). */
static gd_status copy_one(const char *from, const char *to, gd_error *err)
{
    if (link(from, to) == 0)
        return GD_OK;
    return gd_study_copy_file(from, to, err);
}

/* The regular files of src into dst, and one level of folders (a sweep's
 * save points up-K/, down-K/; a case's animation/ is not a shard's). */
static gd_status copy_tree(const char *src, const char *dst, int depth, gd_error *err)
{
    DIR *d = opendir(src);
    if (d == NULL)
        return gd_error_set(err, GD_ERR_IO, "%s: cannot read: %s", src, strerror(errno));
    gd_status st = GD_OK;
    struct dirent *e;
    while (st == GD_OK && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue; /* . .. and temporaries */
        char from[GD_ATOMIC_PATH_MAX], to[GD_ATOMIC_PATH_MAX];
        if ((size_t)snprintf(from, sizeof from, "%s/%s", src, e->d_name) >= sizeof from ||
            (size_t)snprintf(to, sizeof to, "%s/%s", dst, e->d_name) >= sizeof to) {
            st = gd_error_set(err, GD_ERR_IO, "%s/%s: path too long", src, e->d_name);
            break;
        }
        struct stat sb;
        if (lstat(from, &sb) != 0)
            st = gd_error_set(err, GD_ERR_IO, "%s: %s", from, strerror(errno));
        else if (S_ISREG(sb.st_mode))
            st = copy_one(from, to, err);
        else if (S_ISDIR(sb.st_mode) && depth == 0) {
            if (mkdir(to, 0777) != 0)
                st = gd_error_set(err, GD_ERR_IO, "%s: cannot create: %s", to, strerror(errno));
            else
                st = copy_tree(from, to, 1, err);
        }
    }
    closedir(d);
    return st;
}

typedef struct {
    const char *src, *out;
    gd_status st;
    gd_error *err;
} copy_ctx;

static void copy_folder(const char *name, bool required, void *ctx)
{
    (void)required;
    copy_ctx *c = ctx;
    if (c->st != GD_OK || !is_dir(c->src, name))
        return;
    char from[GD_ATOMIC_PATH_MAX];
    snprintf(from, sizeof from, "%s/%s", c->src, name);
    gd_casedir cd;
    c->st = gd_casedir_begin(&cd, c->out, name, c->err);
    if (c->st != GD_OK)
        return;
    c->st = copy_tree(from, cd.tmp_path, 0, c->err);
    if (c->st == GD_OK)
        c->st = gd_casedir_commit(&cd, c->err);
    else
        gd_casedir_abort(&cd);
}

/* Removes dir/name/ as copy_tree made it: its files and one level of
 * folders. */
static void remove_tree(const char *dir, const char *name)
{
    char path[GD_ATOMIC_PATH_MAX];
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path)
        return;
    DIR *d = opendir(path);
    if (d == NULL)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char sub[GD_ATOMIC_PATH_MAX];
        struct stat sb;
        if ((size_t)snprintf(sub, sizeof sub, "%s/%s", path, e->d_name) >= sizeof sub ||
            lstat(sub, &sb) != 0)
            continue;
        if (S_ISDIR(sb.st_mode))
            remove_tree(path, e->d_name);
        else
            unlink(sub);
    }
    closedir(d);
    rmdir(path);
}

typedef struct {
    const char *from;
} remove_ctx;

static void remove_folder(const char *name, bool required, void *ctx)
{
    (void)required;
    remove_tree(((remove_ctx *)ctx)->from, name);
}

gd_status gd_shard_take_item(const cJSON *frag, const char *from_dir, const char *out_dir,
                             gd_error *err)
{
    copy_ctx c = {from_dir, out_dir, GD_OK, err};
    each_folder(frag, copy_folder, &c);
    if (c.st == GD_OK) {
        remove_ctx r = {from_dir};
        each_folder(frag, remove_folder, &r);
    }
    return c.st;
}

gd_status gd_shard_merge(const char *const *dirs, size_t n, const char *out_dir, gd_error *err)
{
    if (n == 0)
        return gd_error_set(err, GD_ERR_INPUT, "no shard folder given");
    manifest *m = calloc(n, sizeof *m);
    if (m == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "out of memory for %zu shards", n);
    gd_status st = GD_OK;
    for (size_t i = 0; i < n && st == GD_OK; i++)
        st = read_manifest(dirs[i], &m[i], err);
    const manifest *a = &m[0];
    for (size_t i = 1; i < n && st == GD_OK; i++) {
        const manifest *b = &m[i];
        if (strcmp(a->sha, b->sha) != 0)
            st = gd_error_set(err, GD_ERR_INPUT,
                              "%s is a shard of another case file than %s (case file sha256 "
                              "%.12s..., not %.12s...)", b->dir, a->dir, b->sha, a->sha);
        else if (strcmp(a->version, b->version) != 0)
            st = gd_error_set(err, GD_ERR_INPUT, "%s was written by geardyn %s, %s by %s",
                              b->dir, b->version, a->dir, a->version);
        else if (a->shards != b->shards)
            st = gd_error_set(err, GD_ERR_INPUT, "%s is shard %d of %d, %s is of %d shards",
                              b->dir, b->shard, b->shards, a->dir, a->shards);
        else if (a->items != b->items || a->cases != b->cases)
            st = gd_error_set(err, GD_ERR_INPUT, "%s and %s list different items", a->dir, b->dir);
    }
    const manifest **by_k = NULL;
    if (st == GD_OK) {
        by_k = calloc((size_t)a->shards, sizeof *by_k);
        if (by_k == NULL)
            st = gd_error_set(err, GD_ERR_NOMEM, "out of memory for %d shards", a->shards);
    }
    for (size_t i = 0; i < n && st == GD_OK; i++) {
        const manifest *b = &m[i];
        if (by_k[b->shard] != NULL)
            st = gd_error_set(err, GD_ERR_INPUT, "%s and %s are both shard %d of %d",
                              by_k[b->shard]->dir, b->dir, b->shard, b->shards);
        else
            by_k[b->shard] = b;
    }
    for (int k = 0; st == GD_OK && k < a->shards; k++)
        if (by_k[k] == NULL)
            st = gd_error_set(err, GD_ERR_INPUT, "shard %d of %d is missing (%zu folder%s given)",
                              k, a->shards, n, n == 1 ? "" : "s");
    /* every item once, in the shard that owns it, its folders there */
    const size_t n_items = st == GD_OK ? a->items : 0;
    cJSON **frag = calloc(n_items + 1, sizeof *frag);
    const char **src = calloc(n_items + 1, sizeof *src);
    if (st == GD_OK && (frag == NULL || src == NULL))
        st = gd_error_set(err, GD_ERR_NOMEM, "out of memory for %zu items", n_items);
    for (size_t i = 0; i < n && st == GD_OK; i++) {
        cJSON *f;
        cJSON_ArrayForEach(f, cJSON_GetObjectItemCaseSensitive(m[i].root, "owned")) {
            double k = -1;
            if (!whole_number(f, "item", 0, (double)n_items - 1, &k) || frag[(size_t)k] != NULL ||
                (size_t)k % (size_t)m[i].shards != (size_t)m[i].shard) {
                st = gd_error_set(err, GD_ERR_INPUT,
                                  "%s/shard.json: an item it lists is not shard %d's or is "
                                  "listed twice", m[i].dir, m[i].shard);
                break;
            }
            frag[(size_t)k] = f;
            src[(size_t)k] = m[i].dir;
            check_ctx c = {m[i].dir, NULL};
            each_folder(f, check_folder, &c);
            if (c.missing != NULL) {
                st = gd_error_set(err, GD_ERR_INPUT,
                                  "%s: an incomplete shard: %s/%s/ is missing (its shard.json "
                                  "lists it)", m[i].dir, m[i].dir, c.missing);
                break;
            }
        }
    }
    for (size_t k = 0; k < n_items && st == GD_OK; k++)
        if (frag[k] == NULL)
            st = gd_error_set(err, GD_ERR_INPUT, "%s: an incomplete shard: item %zu of %zu is "
                              "not in its shard.json", by_k[k % (size_t)a->shards]->dir, k,
                              n_items);
    static const char *const common[] = {"case.ini", "cases.json", "report_settings.json"};
    for (size_t i = 0; i < n && st == GD_OK; i++)
        for (size_t q = 0; q < 3 && st == GD_OK; q++) {
            char path[GD_ATOMIC_PATH_MAX];
            snprintf(path, sizeof path, "%s/%s", m[i].dir, common[q]);
            if (access(path, R_OK) != 0)
                st = gd_error_set(err, GD_ERR_INPUT, "%s: an incomplete shard: %s is missing",
                                  m[i].dir, path);
            char hex[GD_SHA256_HEX_SIZE];
            gd_error e;
            gd_error_init(&e);
            /* case.ini is the copy merged: it must be the file shard.json names */
            if (st == GD_OK && q == 0 &&
                (gd_sha256_file_hex(path, hex, &e) != GD_OK || strcmp(hex, m[i].sha) != 0))
                st = gd_error_set(err, GD_ERR_INPUT, "%s: an incomplete shard: %s is not the "
                                  "case file its shard.json names (sha256 %.12s...)", m[i].dir,
                                  path, m[i].sha);
        }
    /* Checked: now the folder. */
    if (st == GD_OK)
        st = gd_atomic_file_mkdirs(out_dir, err);
    for (size_t q = 0; q < 3 && st == GD_OK; q++) {
        char from[GD_ATOMIC_PATH_MAX], to[GD_ATOMIC_PATH_MAX];
        snprintf(from, sizeof from, "%s/%s", by_k[0]->dir, common[q]);
        snprintf(to, sizeof to, "%s/%s", out_dir, common[q]);
        st = gd_study_copy_file(from, to, err);
    }
    for (size_t k = 0; k < n_items && st == GD_OK; k++) {
        copy_ctx c = {src[k], out_dir, GD_OK, err};
        each_folder(frag[k], copy_folder, &c);
        st = c.st;
    }
    if (st == GD_OK)
        st = gd_shard_assemble(out_dir, frag, n_items, a->cases, a->has_sensitivity,
                               cJSON_GetObjectItemCaseSensitive(by_k[0]->root, "provenance_head"),
                               err);
    free(frag);
    free(src);
    free(by_k);
    for (size_t i = 0; i < n; i++)
        cJSON_Delete(m[i].root);
    free(m);
    return st;
}
