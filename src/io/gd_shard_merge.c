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
#include <math.h>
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
#include "geardyn/casefile.h"
#include "geardyn/montecarlo.h"

typedef struct {
    const char *dir;
    cJSON *root;
    const char *sha, *version;
    int shard, shards;
    size_t items, cases, montecarlo;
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
    double mc = 0;
    m->montecarlo = whole_number(r, "montecarlo", 0, 1e9, &mc) ? (size_t)mc : 0;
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

/* A row of a block's fragment back into *row (numbers read back bitwise;
 * null: NaN). */
static bool row_of(const cJSON *r, size_t n_in, gd_mc_row *row)
{
    memset(row, 0, sizeof *row);
    const cJSON *sample = cJSON_GetArrayItem(r, 0), *ok = cJSON_GetArrayItem(r, 1);
    const cJSON *per = cJSON_GetArrayItem(r, 2), *in = cJSON_GetArrayItem(r, 3);
    const cJSON *out = cJSON_GetArrayItem(r, 4);
    if (!cJSON_IsNumber(sample) || !cJSON_IsBool(ok) || !cJSON_IsString(per) ||
        !cJSON_IsArray(in) || !cJSON_IsArray(out) || cJSON_GetArraySize(in) != (int)n_in ||
        cJSON_GetArraySize(out) != GD_MC_OUTPUTS || sample->valuedouble < 0)
        return false;
    row->sample = (size_t)sample->valuedouble;
    row->ok = cJSON_IsTrue(ok);
    snprintf(row->periodicity, sizeof row->periodicity, "%s", per->valuestring);
    for (size_t j = 0; j < n_in; j++) {
        const cJSON *x = cJSON_GetArrayItem(in, (int)j);
        row->input[j] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
    }
    for (int q = 0; q < GD_MC_OUTPUTS; q++) {
        const cJSON *x = cJSON_GetArrayItem(out, q);
        row->output[q] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
    }
    return true;
}

static bool is_block_of(const cJSON *f, size_t section)
{
    const cJSON *kind = cJSON_GetObjectItemCaseSensitive(f, "kind");
    const cJSON *sec = cJSON_GetObjectItemCaseSensitive(f, "section");
    return cJSON_IsString(kind) && strcmp(kind->valuestring, "montecarlo") == 0 &&
           cJSON_IsNumber(sec) && sec->valuedouble == (double)section;
}

/* One section's folder: see gd_shard.h. */
static gd_status assemble_section(const gd_case_list *list, size_t m, cJSON *const *frags,
                                  const char *const *src_dirs, size_t n_items,
                                  const char *out_dir, bool remove_staged, gd_error *err)
{
    const gd_mc_spec *s = &list->montecarlo[m];
    gd_mc_plan *plan = NULL;
    gd_status st = gd_mc_plan_make(list, m, &plan, err);
    if (st != GD_OK)
        return st;
    const size_t N = s->samples, n_in = gd_mc_plan_inputs(plan);
    gd_mc_row *rows = calloc(N ? N : 1, sizeof *rows);
    size_t n = 0;
    if (rows == NULL)
        st = gd_error_set(err, GD_ERR_NOMEM, "montecarlo '%s': out of memory", s->name);
    for (size_t k = 0; st == GD_OK && k < n_items; k++) {
        if (frags[k] == NULL || !is_block_of(frags[k], m))
            continue;
        const cJSON *e = cJSON_GetObjectItemCaseSensitive(frags[k], "error");
        if (cJSON_IsString(e)) {
            st = gd_error_set(err, GD_ERR_IO, "montecarlo '%s': a block was not solved (%s): "
                              "%s", s->name, src_dirs[k], e->valuestring);
            break;
        }
        const cJSON *r;
        cJSON_ArrayForEach(r, cJSON_GetObjectItemCaseSensitive(frags[k], "rows")) {
            if (st == GD_OK && (n >= N || !row_of(r, n_in, &rows[n++])))
                st = gd_error_set(err, GD_ERR_INPUT, "%s: montecarlo '%s': a row that is not "
                                  "one of its %zu samples", src_dirs[k], s->name, N);
        }
    }
    if (st == GD_OK && n != N)
        st = gd_error_set(err, GD_ERR_INPUT, "montecarlo '%s': %zu of its %zu samples in the "
                          "shards", s->name, n, N);
    gd_casedir cd;
    bool begun = false;
    if (st == GD_OK) {
        st = gd_casedir_begin(&cd, out_dir, s->name, err);
        begun = st == GD_OK;
    }
    char path[GD_ATOMIC_PATH_MAX];
    if (st == GD_OK &&
        (size_t)snprintf(path, sizeof path, "%s/samples.csv", cd.tmp_path) >= sizeof path)
        st = gd_error_set(err, GD_ERR_IO, "'%s': path too long", cd.tmp_path);
    if (st == GD_OK)
        st = gd_mc_write_samples(plan, rows, N, path, err);
    if (st == GD_OK)
        st = gd_mc_write_statistics(plan, rows, N, cd.tmp_path, err);
    if (st == GD_OK)
        st = gd_mc_write_params(plan, cd.tmp_path, err);
    /* the saved responses, staged by each block in its folder */
    for (size_t k = 0; st == GD_OK && s->save_responses && k < n_items; k++) {
        if (frags[k] == NULL || !is_block_of(frags[k], m))
            continue;
        char stage[GD_ATOMIC_PATH_MAX];
        snprintf(stage, sizeof stage, "%s/.mc-%s", src_dirs[k], s->name);
        const cJSON *r;
        cJSON_ArrayForEach(r, cJSON_GetObjectItemCaseSensitive(frags[k], "rows")) {
            const cJSON *i = cJSON_GetArrayItem(r, 0);
            char name[64], from[GD_ATOMIC_PATH_MAX], to[GD_ATOMIC_PATH_MAX];
            snprintf(name, sizeof name, "sample-%05zu", (size_t)i->valuedouble);
            if (st != GD_OK || !is_dir(stage, name))
                continue; /* a failed sample saves nothing */
            if ((size_t)snprintf(from, sizeof from, "%s/%s", stage, name) >= sizeof from ||
                (size_t)snprintf(to, sizeof to, "%s/%s", cd.tmp_path, name) >= sizeof to) {
                st = gd_error_set(err, GD_ERR_IO, "%s/%s: path too long", stage, name);
                break;
            }
            if (mkdir(to, 0777) != 0)
                st = gd_error_set(err, GD_ERR_IO, "%s: cannot create: %s", to, strerror(errno));
            else
                st = copy_tree(from, to, 1, err);
        }
    }
    if (st == GD_OK)
        st = gd_casedir_commit(&cd, err);
    else if (begun)
        gd_casedir_abort(&cd);
    for (size_t k = 0; st == GD_OK && remove_staged && k < n_items; k++) {
        if (frags[k] == NULL || !is_block_of(frags[k], m))
            continue;
        char stage[GD_ATOMIC_PATH_MAX];
        snprintf(stage, sizeof stage, ".mc-%s", s->name);
        remove_tree(src_dirs[k], stage);
    }
    free(rows);
    gd_mc_plan_free(plan);
    return st;
}

gd_status gd_shard_assemble_montecarlo(const gd_case_list *list, cJSON *const *frags,
                                       const char *const *src_dirs, size_t n_items,
                                       const char *out_dir, bool remove_staged, gd_error *err)
{
    gd_status st = GD_OK;
    for (size_t m = 0; st == GD_OK && m < list->n_montecarlo; m++)
        st = assemble_section(list, m, frags, src_dirs, n_items, out_dir, remove_staged, err);
    return st;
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

/* The Monte Carlo folders need the sections' plans, so the case file: the
 * one the shards were run from (provenance's input_path) when it is still
 * there with the same sha256, else shard 0's case.ini (which finds a
 * table_file only when it is an absolute path). */
static gd_status merge_montecarlo(const manifest *a, const manifest *first, cJSON *const *frag,
                                  const char *const *src, size_t n_items, const char *out_dir,
                                  gd_error *err)
{
    const cJSON *in = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(first->root, "provenance_head"), "input_path");
    char path[GD_ATOMIC_PATH_MAX], hex[GD_SHA256_HEX_SIZE];
    gd_error e;
    gd_error_init(&e);
    if (!cJSON_IsString(in) || gd_sha256_file_hex(in->valuestring, hex, &e) != GD_OK ||
        strcmp(hex, a->sha) != 0)
        snprintf(path, sizeof path, "%s/case.ini", first->dir);
    else
        snprintf(path, sizeof path, "%s", in->valuestring);
    gd_case_list list;
    gd_status st = gd_casefile_load(path, &list, err);
    if (st != GD_OK)
        return st;
    if (list.n_montecarlo != a->montecarlo)
        st = gd_error_set(err, GD_ERR_INPUT, "%s: %zu [montecarlo] sections, the shards have %zu",
                          path, list.n_montecarlo, a->montecarlo);
    if (st == GD_OK)
        st = gd_shard_assemble_montecarlo(&list, frag, src, n_items, out_dir, false, err);
    gd_case_list_fini(&list);
    return st;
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
    if (st == GD_OK && a->montecarlo > 0)
        st = merge_montecarlo(a, by_k[0], frag, src, n_items, out_dir, err);
    free(frag);
    free(src);
    free(by_k);
    for (size_t i = 0; i < n; i++)
        cJSON_Delete(m[i].root);
    free(m);
    return st;
}
