/* test_commit.c — case folders committed whole (gd_casedir.h; README,
 * Output files): a failure after every file of the case was written leaves
 * the old folder byte for byte and no temporary; a rerun replaces a folder
 * holding a stale geardyn file (derived.json of an earlier report); a
 * folder holding a file geardyn did not write is refused and left alone;
 * temporaries of a dead process are removed (an old folder restored),
 * those of a live one kept; `geardyn run` with paper/response.csv a folder
 * exits 1 and the folder survives; on a full 1000 kB tmpfs (root only)
 * every case folder is complete or absent, and an earlier complete set
 * survives a rerun that no longer fits.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../tests/paper_case.h"
#include "gd_casedir.h"
#include "gd_casedir_reaper.h"
#include "gd_pipeline.h"
#include "geardyn/casefile.h"
#include "geardyn/model.h"

#define MAX_FILES 16

static char *make_dir(void)
{
    char *dir = strdup("/tmp/gd_commit_XXXXXX");
    assert_non_null(mkdtemp(dir));
    return dir;
}

/* A short paper case (0.1 s) with the given id. */
static void short_model(gd_model *m, const char *id)
{
    gd_case_spec spec;
    paper_case(&spec, 18.0);
    snprintf(spec.id, sizeof spec.id, "%s", id);
    spec.t_end_s = 0.1;
    spec.t_steady_s = 0.05;
    spec.spectrum_periods = 100;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_model_resolve(&spec, m, &err), GD_OK);
}

static gd_status run_case(const gd_model *m, const char *dir, gd_pipeline_extra_fn extra,
                          gd_error *err)
{
    gd_spectrum *ws = NULL;
    gd_pipeline_timing t;
    gd_error_init(err);
    gd_status st = gd_pipeline_run_case_ex(m, dir, GD_WINDOW_RECT, &ws, extra, NULL, &t, err);
    gd_spectrum_free(ws);
    return st;
}

/* The sorted entry names of dir (no . and ..), joined by ' '. */
static void list_dir(const char *dir, char *out, size_t cap)
{
    char *names[64];
    size_t n = 0;
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL && n < 64)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            names[n++] = strdup(e->d_name);
    closedir(d);
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (strcmp(names[j], names[i]) < 0) {
                char *t = names[i];
                names[i] = names[j];
                names[j] = t;
            }
    out[0] = '\0';
    for (size_t i = 0; i < n; i++) {
        strncat(out, names[i], cap - strlen(out) - 2);
        if (i + 1 < n)
            strncat(out, " ", cap - strlen(out) - 1);
        free(names[i]);
    }
}

typedef struct {
    size_t n;
    char name[MAX_FILES][64];
    char *data[MAX_FILES];
    size_t len[MAX_FILES];
} snapshot;

static void snap(const char *folder, snapshot *s)
{
    char list[2048];
    list_dir(folder, list, sizeof list);
    memset(s, 0, sizeof *s);
    for (char *tok = strtok(list, " "); tok != NULL; tok = strtok(NULL, " ")) {
        assert_true(s->n < MAX_FILES);
        snprintf(s->name[s->n], sizeof s->name[s->n], "%s", tok);
        char path[512];
        snprintf(path, sizeof path, "%s/%s", folder, tok);
        s->data[s->n] = gd_test_read_file(path, &s->len[s->n]);
        assert_non_null(s->data[s->n]);
        s->n++;
    }
}

static void assert_same_snapshot(const snapshot *a, const snapshot *b)
{
    assert_int_equal(a->n, b->n);
    for (size_t i = 0; i < a->n; i++) {
        assert_string_equal(a->name[i], b->name[i]);
        assert_int_equal(a->len[i], b->len[i]);
        assert_memory_equal(a->data[i], b->data[i], a->len[i]);
    }
}

static void snap_free(snapshot *s)
{
    for (size_t i = 0; i < s->n; i++)
        free(s->data[i]);
}

static const char five[] = "modes.json params.json response.csv spectrum.csv summary.json";

/* The hook that fails after a file of its own was written: the last step
 * before the commit, with every file of the case complete. */
static gd_status fail_last(const char *folder, const gd_model *m, void *ctx, gd_error *err)
{
    (void)m;
    (void)ctx;
    char path[512];
    snprintf(path, sizeof path, "%s/derived.json", folder);
    FILE *f = fopen(path, "w");
    if (f != NULL) {
        fputs("{\"partial\": ", f);
        fclose(f);
    }
    return gd_error_set(err, GD_ERR_IO, "injected failure at the last file");
}

static void failure_leaves_old_folder(void **state)
{
    (void)state;
    char *dir = make_dir();
    gd_model a, b;
    short_model(&a, "c");
    gd_error err;
    assert_int_equal(run_case(&a, dir, NULL, &err), GD_OK);
    char folder[512], list[2048];
    snprintf(folder, sizeof folder, "%s/c", dir);
    list_dir(folder, list, sizeof list);
    assert_string_equal(list, five);
    snapshot before, after;
    snap(folder, &before);

    /* Another model (a different torque): every file would differ. */
    gd_case_spec spec = a.spec;
    spec.pinion_torque_N_m = 200.0;
    gd_error_init(&err);
    assert_int_equal(gd_model_resolve(&spec, &b, &err), GD_OK);
    assert_int_equal(run_case(&b, dir, fail_last, &err), GD_ERR_IO);
    assert_non_null(strstr(err.message, "injected failure"));
    snap(folder, &after);
    assert_same_snapshot(&before, &after);
    list_dir(dir, list, sizeof list);
    assert_string_equal(list, "c");   /* no temporary left */
    snap_free(&after);

    /* The same model succeeding replaces every file. */
    assert_int_equal(run_case(&b, dir, NULL, &err), GD_OK);
    snap(folder, &after);
    assert_int_equal(after.n, 5);
    assert_true(after.len[1] != before.len[1] || memcmp(after.data[1], before.data[1],
                                                        before.len[1]) != 0);
    snap_free(&after);
    snap_free(&before);
    gd_model_fini(&a);
    gd_model_fini(&b);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* A report wrote derived.json and an animation; `run` then replaces the
 * folder: the stale derived.json and frames do not survive beside the new
 * files. */
static void rerun_replaces_stale_files(void **state)
{
    (void)state;
    char *dir = make_dir();
    gd_model m;
    short_model(&m, "c");
    gd_error err;
    assert_int_equal(run_case(&m, dir, NULL, &err), GD_OK);
    char path[512], list[2048];
    snprintf(path, sizeof path, "%s/c/derived.json", dir);
    write_text(path, "{\"case\": \"c\"}\n");
    snprintf(path, sizeof path, "%s/c/animation", dir);
    assert_int_equal(mkdir(path, 0777), 0);
    snprintf(path, sizeof path, "%s/c/animation/frame_0000.png", dir);
    write_text(path, "png");
    snprintf(path, sizeof path, "%s/c/animation/frames.json", dir);
    write_text(path, "{}");
    assert_int_equal(run_case(&m, dir, NULL, &err), GD_OK);
    snprintf(path, sizeof path, "%s/c", dir);
    list_dir(path, list, sizeof list);
    assert_string_equal(list, five);
    list_dir(dir, list, sizeof list);
    assert_string_equal(list, "c");
    gd_model_fini(&m);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* A file geardyn did not write: the case fails naming it, nothing moves. */
static void foreign_file_refused(void **state)
{
    (void)state;
    char *dir = make_dir();
    gd_model m;
    short_model(&m, "c");
    gd_error err;
    assert_int_equal(run_case(&m, dir, NULL, &err), GD_OK);
    char path[512], list[2048];
    snprintf(path, sizeof path, "%s/c/notes.txt", dir);
    write_text(path, "mine\n");
    snapshot before, after;
    snprintf(path, sizeof path, "%s/c", dir);
    snap(path, &before);
    assert_int_equal(run_case(&m, dir, NULL, &err), GD_ERR_IO);
    assert_non_null(strstr(err.message, "notes.txt' was not written by geardyn"));
    snap(path, &after);
    assert_same_snapshot(&before, &after);
    list_dir(dir, list, sizeof list);
    assert_string_equal(list, "c");
    snap_free(&before);
    snap_free(&after);
    gd_model_fini(&m);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* A pid that no longer exists: a child that has exited and been reaped. */
static long dead_pid(void)
{
    pid_t pid = fork();
    if (pid == 0)
        _exit(0);
    assert_true(pid > 0);
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    return (long)pid;
}

static void make_temporary(const char *dir, const char *name, const char *file)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    assert_int_equal(mkdir(path, 0777), 0);
    snprintf(path, sizeof path, "%s/%s/%s", dir, name, file);
    write_text(path, "{}\n");
}

/* The reaper (gd_casedir_reaper.h): outside a begin/end pair it takes
 * nothing; inside, what it takes is gone by the end: a replaced folder of
 * geardyn files removed, one that holds a file geardyn did not write
 * kept whole as <id>.kept-<pid>; and a case rerun in the pair leaves its
 * folder as the synchronous removal does. */
static void reaper_removes_replaced(void **state)
{
    (void)state;
    char *dir = make_dir();
    char old[512], final_path[512], path[600], list[2048], expect[512];
    snprintf(old, sizeof old, "%s/.a.old-%ld-0", dir, (long)getpid());
    snprintf(final_path, sizeof final_path, "%s/a", dir);
    make_temporary(dir, strrchr(old, '/') + 1, "params.json");
    assert_false(gd_casedir_reaper_running());
    assert_false(gd_casedir_reaper_take(old, final_path));

    gd_casedir_reaper_begin();
    assert_true(gd_casedir_reaper_running());
    gd_casedir_reaper_begin();   /* nested: the inner end leaves it running */
    assert_true(gd_casedir_reaper_take(old, final_path));
    gd_casedir_reaper_end();
    struct stat sb;
    assert_int_equal(lstat(old, &sb), -1);
    make_temporary(dir, strrchr(old, '/') + 1, "summary.json");
    snprintf(path, sizeof path, "%s/notes.txt", old);
    write_text(path, "mine\n");
    assert_true(gd_casedir_reaper_take(old, final_path));
    gd_model m;
    short_model(&m, "c");
    gd_error err;
    assert_int_equal(run_case(&m, dir, NULL, &err), GD_OK);
    snprintf(path, sizeof path, "%s/c/derived.json", dir);
    write_text(path, "{\"case\": \"c\"}\n");
    assert_int_equal(run_case(&m, dir, NULL, &err), GD_OK);
    gd_casedir_reaper_end();
    assert_false(gd_casedir_reaper_running());

    snprintf(path, sizeof path, "%s/c", dir);
    list_dir(path, list, sizeof list);
    assert_string_equal(list, five);
    list_dir(dir, list, sizeof list);
    snprintf(expect, sizeof expect, "a.kept-%ld c", (long)getpid());
    assert_string_equal(list, expect);
    snprintf(path, sizeof path, "%s/a.kept-%ld", dir, (long)getpid());
    list_dir(path, list, sizeof list);
    assert_string_equal(list, "notes.txt");   /* geardyn's file went, the user's stayed */
    gd_model_fini(&m);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

static void stale_temporaries(void **state)
{
    (void)state;
    char *dir = make_dir();
    const long dead = dead_pid();
    char dead_tmp[64], dead_user[64], dead_old[64], live1[64], live2[64];
    snprintf(dead_tmp, sizeof dead_tmp, ".c.tmp-%ld-0", dead);
    snprintf(dead_user, sizeof dead_user, ".c.tmp-%ld-1", dead);
    snprintf(dead_old, sizeof dead_old, ".d.old-%ld-0", dead);
    snprintf(live1, sizeof live1, ".c.tmp-1-0");
    snprintf(live2, sizeof live2, ".c.tmp-%ld-0", (long)getppid());
    make_temporary(dir, dead_tmp, "params.json");
    make_temporary(dir, dead_user, "params.json");
    make_temporary(dir, dead_old, "summary.json");
    make_temporary(dir, live1, "params.json");
    make_temporary(dir, live2, "response.csv");
    char path[512];
    snprintf(path, sizeof path, "%s/%s/notes.txt", dir, dead_user);
    write_text(path, "mine\n");

    gd_model m;
    short_model(&m, "c");
    gd_error err;
    assert_int_equal(run_case(&m, dir, NULL, &err), GD_OK);

    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", dir, dead_tmp);
    assert_int_equal(lstat(path, &sb), -1);   /* removed */
    snprintf(path, sizeof path, "%s/%s/notes.txt", dir, dead_user);
    assert_int_equal(lstat(path, &sb), 0);    /* the user's file stays ... */
    snprintf(path, sizeof path, "%s/%s/params.json", dir, dead_user);
    assert_int_equal(lstat(path, &sb), -1);   /* ... geardyn's went */
    snprintf(path, sizeof path, "%s/d/summary.json", dir);
    assert_int_equal(lstat(path, &sb), 0);    /* the old folder restored */
    snprintf(path, sizeof path, "%s/%s/params.json", dir, live1);
    assert_int_equal(lstat(path, &sb), 0);    /* pid 1 lives */
    snprintf(path, sizeof path, "%s/%s/response.csv", dir, live2);
    assert_int_equal(lstat(path, &sb), 0);    /* so does ctest */
    char list[2048], expect[512];
    list_dir(dir, list, sizeof list);
    snprintf(expect, sizeof expect, "%s %s %s c d", live2, dead_user, live1);
    /* sorted: ".c.tmp-1-0" sorts by byte value against the pid names */
    char *names[5] = {live2, dead_user, live1, "c", "d"};
    for (int i = 0; i < 5; i++)
        for (int j = i + 1; j < 5; j++)
            if (strcmp(names[j], names[i]) < 0) {
                char *t = names[i];
                names[i] = names[j];
                names[j] = t;
            }
    snprintf(expect, sizeof expect, "%s %s %s %s %s", names[0], names[1], names[2], names[3],
             names[4]);
    assert_string_equal(list, expect);
    gd_model_fini(&m);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* Runs the geardyn binary; its exit status, stderr into err_text. */
static int run_geardyn(const char *args, char *err_text, size_t cap)
{
    char errf[] = "/tmp/gd_commit_err_XXXXXX";
    int fd = mkstemp(errf);
    assert_true(fd >= 0);
    close(fd);
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s %s 2>%s >/dev/null", GD_GEARDYN_EXE, args, errf);
    int st = system(cmd);
    char *text = gd_test_read_file(errf, NULL);
    snprintf(err_text, cap, "%s", text != NULL ? text : "");
    free(text);
    unlink(errf);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* examples/paper.ini without its studies, t_end 0.1 s, written to path. */
static void short_case_file(const char *path, const char *stride)
{
    FILE *out = fopen(path, "w");
    assert_non_null(out);
    assert_int_equal(
        gd_test_write_short_case(out, GD_SOURCE_DIR "/examples/paper.ini", "0.1", "0.05"), 0);
    if (stride != NULL)
        fprintf(out, "output_stride = %s\n", stride);
    assert_int_equal(fclose(out), 0);
}

static void response_csv_folder_survives(void **state)
{
    (void)state;
    char *dir = make_dir();
    char ini[512], out[512], path[600], args[1400], err[4096];
    snprintf(ini, sizeof ini, "%s/case.ini", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    short_case_file(ini, NULL);
    snprintf(path, sizeof path, "%s/out", dir);
    assert_int_equal(mkdir(path, 0777), 0);
    snprintf(path, sizeof path, "%s/out/paper", dir);
    assert_int_equal(mkdir(path, 0777), 0);
    snprintf(path, sizeof path, "%s/out/paper/response.csv", dir);
    assert_int_equal(mkdir(path, 0777), 0);
    snprintf(path, sizeof path, "%s/out/paper/response.csv/keep.txt", dir);
    write_text(path, "mine\n");
    snprintf(args, sizeof args, "run %s --out %s", ini, out);
    assert_int_equal(run_geardyn(args, err, sizeof err), 1);
    assert_non_null(strstr(err, "paper/response.csv' is a folder, not a file geardyn wrote"));
    struct stat sb;
    assert_int_equal(lstat(path, &sb), 0);
    char list[2048];
    snprintf(path, sizeof path, "%s/out/paper", dir);
    list_dir(path, list, sizeof list);
    assert_string_equal(list, "response.csv");
    list_dir(out, list, sizeof list);
    assert_string_equal(list, "paper");
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

/* Whether folder holds a whole case: the five files, the JSON ones
 * parse, and response.csv ends with a newline after a row of 12 numbers at
 * t = params.json's t_end_s. */
static void assert_whole_case(const char *folder)
{
    char list[2048], path[700];
    list_dir(folder, list, sizeof list);
    assert_string_equal(list, five);
    static const char *const json[] = {"params.json", "summary.json", "modes.json"};
    double t_end = -1.0;
    for (int j = 0; j < 3; j++) {
        snprintf(path, sizeof path, "%s/%s", folder, json[j]);
        char *text = gd_test_read_file(path, NULL);
        cJSON *root = cJSON_Parse(text);
        assert_non_null(root);
        if (j == 0)
            t_end = cJSON_GetObjectItemCaseSensitive(
                        cJSON_GetObjectItemCaseSensitive(root, "solver"), "t_end_s")
                        ->valuedouble;
        cJSON_Delete(root);
        free(text);
    }
    snprintf(path, sizeof path, "%s/response.csv", folder);
    size_t len;
    char *csv = gd_test_read_file(path, &len);
    assert_true(len > 1 && csv[len - 1] == '\n');
    csv[len - 1] = '\0';
    const char *last = strrchr(csv, '\n') + 1;
    int commas = 0;
    for (const char *c = last; *c; c++)
        commas += *c == ',';
    assert_int_equal(commas, 11);
    gd_assert_rel(strtod(last, NULL), t_end, 1e-12);
    free(csv);
}

/* Every entry of out is a whole case folder, none a temporary; returns how
 * many there are. */
static int check_complete(const char *out)
{
    DIR *d = opendir(out);
    assert_non_null(d);
    struct dirent *e;
    int complete = 0;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        assert_true(e->d_name[0] != '.');   /* no temporary left */
        char folder[600];
        snprintf(folder, sizeof folder, "%s/%s", out, e->d_name);
        assert_whole_case(folder);
        complete++;
    }
    closedir(d);
    return complete;
}

/* The cases of ini solved and written into out through the library's
 * pipeline, as `geardyn run --stride N` does but without the command
 * line's free-space check (which refuses up front what would not fit):
 * here the disk fills while the cases are written, as when another program
 * fills it. Returns 0 when every case was written, 1 otherwise, with the
 * first error's message in err_text. */
static int run_pipeline(const char *ini, const char *out, int stride, char *err_text, size_t cap)
{
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(ini, &list, &err), GD_OK);
    err_text[0] = '\0';
    int rc = 0;
    gd_spectrum *ws = NULL;
    for (size_t i = 0; i < list.count; i++) {
        gd_case_spec spec = list.cases[i];
        spec.output_stride = stride;
        gd_model m;
        assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
        gd_pipeline_timing t;
        gd_error_init(&err);
        if (gd_pipeline_run_case(&m, out, GD_WINDOW_RECT, &ws, &t, &err) != GD_OK) {
            if (rc == 0)
                snprintf(err_text, cap, "%s", err.message);
            rc = 1;
        }
        gd_model_fini(&m);
    }
    gd_spectrum_free(ws);
    gd_case_list_fini(&list);
    return rc;
}

static void full_disk(void **state)
{
    (void)state;
    if (geteuid() != 0) {
        printf("[  SKIP    ] full_disk: needs root to mount a 1000 kB tmpfs\n");
        skip();
    }
    char *dir = make_dir();
    char mnt[512], cmd[1200];
    snprintf(mnt, sizeof mnt, "%s/mnt", dir);
    assert_int_equal(mkdir(mnt, 0777), 0);
    snprintf(cmd, sizeof cmd, "mount -t tmpfs -o size=1000k tmpfs '%s' 2>/dev/null", mnt);
    if (system(cmd) != 0) {
        printf("[  SKIP    ] full_disk: mount -t tmpfs failed (no CAP_SYS_ADMIN here?)\n");
        assert_int_equal(gd_test_remove_dir(dir), 0);
        free(dir);
        skip();
    }
    /* Six cases of the paper file (its studies) at 0.1 s: stride 16 (64
     * or 72 rows per period) makes each folder ~0.3 MB, so about three
     * fit; stride 8 twice that. */
    char ini[512], err[8192];
    snprintf(ini, sizeof ini, "%s/case.ini", dir);
    FILE *in = fopen(GD_SOURCE_DIR "/examples/paper.ini", "r");
    FILE *out = fopen(ini, "w");
    assert_non_null(in);
    assert_non_null(out);
    char line[512];
    while (fgets(line, sizeof line, in) != NULL) {
        /* the file's last section, [rating], adds rating.json: not what
         * this test counts */
        if (strncmp(line, "[rating]", 8) == 0)
            break;
        if (strncmp(line, "t_end_s", 7) == 0)
            fputs("t_end_s = 0.1\n", out);
        else if (strncmp(line, "t_steady_s", 10) == 0)
            fputs("t_steady_s = 0.05\n", out);
        else
            fputs(line, out);
    }
    fclose(in);
    assert_int_equal(fclose(out), 0);

    int rc = run_pipeline(ini, mnt, 16, err, sizeof err);
    const int first = check_complete(mnt);
    assert_true(first >= 1 && first < 6);
    assert_int_equal(rc, 1);
    assert_non_null(strstr(err, "No space left on device"));

    /* A snapshot of the complete folders, then a rerun at twice the rows:
     * the folders it cannot replace must stay as they were. */
    char names[6][256];
    snapshot before[6];
    int n = 0;
    DIR *d = opendir(mnt);
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (e->d_name[0] != '.' && n < 6) {
            snprintf(names[n], sizeof names[n], "%s", e->d_name);
            char folder[1024];
            snprintf(folder, sizeof folder, "%s/%s", mnt, e->d_name);
            snap(folder, &before[n]);
            n++;
        }
    closedir(d);
    assert_int_equal(run_pipeline(ini, mnt, 8, err, sizeof err), 1);
    /* Complete at one row count or the other; count which. */
    int same = 0;
    for (int i = 0; i < n; i++) {
        char folder[2048];
        snprintf(folder, sizeof folder, "%s/%s", mnt, names[i]);
        struct stat sb;
        assert_int_equal(lstat(folder, &sb), 0);   /* never lost */
        snapshot now;
        snap(folder, &now);
        bool equal = now.n == before[i].n;
        for (size_t k = 0; equal && k < now.n; k++)
            equal = now.len[k] == before[i].len[k]
                    && memcmp(now.data[k], before[i].data[k], now.len[k]) == 0;
        same += equal;
        snap_free(&now);
        snap_free(&before[i]);
    }
    assert_true(same >= 1);   /* at least one rerun case did not fit */
    printf("full_disk: %d of 6 cases fitted the first run; %d kept as they were\n", first,
           same);
    /* Whatever is there is whole, from one run or the other. */
    assert_int_equal(check_complete(mnt), n);

    snprintf(cmd, sizeof cmd, "umount '%s'", mnt);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(gd_test_remove_dir(dir), 0);
    free(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(failure_leaves_old_folder),
        cmocka_unit_test(rerun_replaces_stale_files),
        cmocka_unit_test(foreign_file_refused),
        cmocka_unit_test(stale_temporaries),
        cmocka_unit_test(reaper_removes_replaced),
        cmocka_unit_test(response_csv_folder_survives),
        cmocka_unit_test(full_disk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
