/* test_jobs.c — parallel cases (--jobs, gd_study_options.jobs) give the
 * same bytes as one thread:
 * - gd_parallel_run (src/base/gd_parallel.h) over 40 items with 1, 2 and 5
 *   workers: every item runs once, on a worker in [0, jobs); start() and
 *   done() are called in index order 0..39, never two at once; with 2 or
 *   more workers two items do run at the same time (item 0 waits, up to
 *   10 s, for item 1 to start);
 * - `geardyn run` of examples/paper.ini plus a study of two short
 *   adaptive cases, the first of which hits rk8pd's step limit (exit 1),
 *   --jobs 1 against --jobs 3 (more threads than this machine's 2 cores):
 *   every file of the two folders byte-identical (diff -r), stderr
 *   identical once the numbers after "solve", "analysis" and "write" are
 *   masked, the failed case's line in its place between torque-300 and
 *   soft;
 * - `geardyn report` of the same paper.ini shortened to 0.2 s (steady
 *   from 0.1 s), --jobs 1 against --jobs 2: every file byte-identical
 *   except index.html, equal outside its volatile block, and
 *   provenance.json, equal once date_utc and the timings (the "timings"
 *   object and each case's *_s seconds) are removed;
 * - gd_study_run (the library) with jobs 2 on that file: the progress
 *   callback is never entered twice at once and each kind of event comes
 *   in case order; options_default gives jobs 1.
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"
#include "report_html.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "gd_parallel.h"
#include "gdr_report.h"
#include "geardyn/study.h"

static char work[256];

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_jobs.XXXXXX");
    return mkdtemp(work) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

/* ---- gd_parallel_run */

#define ITEMS 40
typedef struct {
    int jobs;
    atomic_int runs[ITEMS];
    atomic_int in_callback;      /* > 1: two callbacks at once */
    int max_in_callback;
    size_t next_start, next_done;
    bool start_in_order, done_in_order, worker_in_range;
    atomic_bool item1_started;
    bool overlapped;
} loop_probe;

static void probe_enter(loop_probe *p)
{
    int k = atomic_fetch_add(&p->in_callback, 1) + 1;
    if (k > p->max_in_callback)
        p->max_in_callback = k;
}

static void probe_start(size_t i, void *ctx)
{
    loop_probe *p = ctx;
    probe_enter(p);
    p->start_in_order = p->start_in_order && i == p->next_start++;
    atomic_fetch_sub(&p->in_callback, 1);
}

static void probe_work(size_t i, int worker, void *ctx)
{
    loop_probe *p = ctx;
    atomic_fetch_add(&p->runs[i], 1);
    if (worker < 0 || worker >= p->jobs)
        p->worker_in_range = false;
    if (i == 1)
        atomic_store(&p->item1_started, true);
    if (i == 0 && p->jobs > 1) {
        /* item 1 must start while item 0 runs */
        for (int k = 0; k < 10000 && !atomic_load(&p->item1_started); k++)
            nanosleep(&(struct timespec){0, 1000000}, NULL);
        p->overlapped = atomic_load(&p->item1_started);
    }
    /* later items finish at uneven times */
    nanosleep(&(struct timespec){0, (long)((i * 7919) % 5) * 200000L}, NULL);
}

static void probe_done(size_t i, void *ctx)
{
    loop_probe *p = ctx;
    probe_enter(p);
    p->done_in_order = p->done_in_order && i == p->next_done++;
    atomic_fetch_sub(&p->in_callback, 1);
}

static void test_parallel_loop_order(void **state)
{
    (void)state;
    const int jobs[] = {1, 2, 5};
    for (int j = 0; j < 3; j++) {
        loop_probe *p = calloc(1, sizeof *p);
        assert_non_null(p);
        p->jobs = jobs[j];
        p->start_in_order = p->done_in_order = p->worker_in_range = true;
        const gd_parallel_loop loop = {probe_start, probe_work, probe_done, p};
        gd_error err;
        gd_error_init(&err);
        assert_int_equal(gd_parallel_run(ITEMS, jobs[j], &loop, &err), GD_OK);
        for (int i = 0; i < ITEMS; i++)
            assert_int_equal(atomic_load(&p->runs[i]), 1);
        assert_true(p->start_in_order);
        assert_true(p->done_in_order);
        assert_int_equal(p->next_start, ITEMS);
        assert_int_equal(p->next_done, ITEMS);
        assert_true(p->worker_in_range);
        assert_int_equal(p->max_in_callback, 1);
        if (jobs[j] > 1)
            assert_true(p->overlapped);
        free(p);
    }
    assert_true(gd_parallel_cores() >= 1);
}

/* ---- the program */

/* Runs geardyn in work/sub with args; stderr into work/sub/stderr.txt. */
static int run_in(const char *sub, const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/%s' && cd '%s/%s' && '%s' %s >/dev/null "
             "2>stderr.txt", work, sub, work, sub, GD_GEARDYN_EXE, args);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int sh(const char *fmt, const char *a, const char *b)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, fmt, a, b);
    return system(cmd);
}

/* work/NAME: examples/paper.ini with t_end/t_steady replaced (NULL: as it
 * is) and tail after it. */
static void write_paper(const char *name, const char *t_end, const char *t_steady,
                        const char *tail)
{
    char *ini = gd_test_read_file(GD_SOURCE_DIR "/examples/paper.ini", NULL);
    assert_non_null(ini);
    char path[512];
    snprintf(path, sizeof path, "%s/%s", work, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    char *line = ini;
    while (*line) {
        char *nl = strchr(line, '\n');
        size_t len = nl ? (size_t)(nl - line + 1) : strlen(line);
        if (t_end != NULL && strncmp(line, "t_end_s = ", 10) == 0)
            fprintf(f, "t_end_s = %s\n", t_end);
        else if (t_steady != NULL && strncmp(line, "t_steady_s = ", 13) == 0)
            fprintf(f, "t_steady_s = %s\n", t_steady);
        else
            fwrite(line, 1, len, f);
        line += len;
    }
    fputs(tail, f);
    assert_int_equal(fclose(f), 0);
    free(ini);
}

static const char diverging_study[] =
    "\n[study stiff]\nids = rigid, soft\nsolver.method = adaptive, adaptive\n"
    "solver.steps_per_mesh_period = 128, 128\nsolver.t_end_s = 0.05, 0.05\n"
    "solver.t_steady_s = 0.025, 0.025\npinion.support_stiffness_y_N_per_m = 1e17, 7.6e8\n";

static void test_run_jobs_identical(void **state)
{
    (void)state;
    write_paper("paper.ini", NULL, NULL, diverging_study);
    assert_int_equal(run_in("j1", "run ../paper.ini --out out --jobs 1"), 1);
    assert_int_equal(run_in("j3", "run ../paper.ini --out out --jobs 3"), 1);
    assert_int_equal(sh("diff -r '%s/j1/out' '%s/j3/out'", work, work), 0);
    /* 7 case folders (helix 3, torque 3, soft; rigid failed) and no temporary left */
    assert_int_equal(sh("test $(ls '%s/j1/out' | wc -l) -eq 7 && test -z \"$(ls -A '%s/j1/out' "
                        "| grep '^\\.')\"", work, work), 0);
    const char mask[] = "sed -E 's/(solve|analysis|write) [0-9.]+ s/\\1 T s/g' '%s/%s' > '%s/%s.masked'";
    char cmd[2048];
    snprintf(cmd, sizeof cmd, mask, work, "j1/stderr.txt", work, "j1");
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, mask, work, "j3/stderr.txt", work, "j3");
    assert_int_equal(system(cmd), 0);
    assert_int_equal(sh("cmp '%s/j1.masked' '%s/j3.masked'", work, work), 0);
    /* the mask did mask: no "solve 0." left */
    assert_int_equal(sh("! grep -q 'solve [0-9]' '%s/j1.masked' && grep -q 'solve T s' '%s/j1.masked'",
                        work, work), 0);
    char path[512];
    snprintf(path, sizeof path, "%s/j3/stderr.txt", work);
    char *err = gd_test_read_file(path, NULL);
    assert_non_null(err);
    const char *t300 = strstr(err, "geardyn: torque-300: wrote");
    const char *rigid = strstr(err, "geardyn: rigid: not written: ");
    const char *soft = strstr(err, "geardyn: soft: wrote");
    const char *tail = strstr(err, "geardyn: 1 of 8 cases failed\n");
    assert_non_null(t300);
    assert_non_null(rigid);
    assert_non_null(soft);
    assert_non_null(tail);
    assert_true(t300 < rigid && rigid < soft && soft < tail);
    assert_non_null(strstr(rigid, "step limit"));
    int lines = 0;
    for (const char *c = err; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, 9);   /* 8 cases and the count: no line split or merged */
    free(err);
}

/* provenance.json without date_utc and the timings. */
static char *stable_provenance(const char *dir)
{
    char path[800];
    snprintf(path, sizeof path, "%s/provenance.json", dir);
    char *t = gd_test_read_file(path, NULL);
    assert_non_null(t);
    cJSON *j = cJSON_Parse(t);
    free(t);
    assert_non_null(j);
    assert_non_null(cJSON_GetObjectItem(j, "date_utc"));
    cJSON_DeleteItemFromObject(j, "date_utc");
    assert_non_null(cJSON_GetObjectItem(j, "timings"));
    cJSON_DeleteItemFromObject(j, "timings");
    const char *secs[] = {"solve_s", "analysis_s", "write_s", "audit_s"};
    cJSON *c;
    int cases = 0;
    cJSON_ArrayForEach(c, cJSON_GetObjectItem(j, "cases")) {
        for (int k = 0; k < 4; k++) {
            assert_non_null(cJSON_GetObjectItem(c, secs[k]));
            cJSON_DeleteItemFromObject(c, secs[k]);
        }
        cases++;
    }
    assert_int_equal(cases, 6);
    char *out = cJSON_Print(j);
    cJSON_Delete(j);
    return out;
}

static void test_report_jobs_identical(void **state)
{
    (void)state;
    write_paper("short.ini", "0.2", "0.1", "");
    assert_int_equal(run_in("r1", "report ../short.ini --out rep --jobs 1 --quiet"), 0);
    assert_int_equal(run_in("r2", "report ../short.ini --out rep --jobs 2 --quiet"), 0);
    assert_int_equal(sh("diff -r -x index.html -x provenance.json '%s/r1/rep' '%s/r2/rep'",
                        work, work), 0);
    /* what the comparison covered: the figures, audit and sensitivity */
    assert_int_equal(sh("test -s '%s/r1/rep/audit.json' && test -s '%s/r1/rep/sensitivity.json'",
                        work, work), 0);
    char a[600], b[600];
    snprintf(a, sizeof a, "%s/r1/rep", work);
    snprintf(b, sizeof b, "%s/r2/rep", work);
    char *ha = report_stable_html(a), *hb = report_stable_html(b);
    assert_string_equal(ha, hb);
    free(ha);
    free(hb);
    char *pa = stable_provenance(a), *pb = stable_provenance(b);
    assert_string_equal(pa, pb);
    free(pa);
    free(pb);
}

/* ---- the library's progress events */

typedef struct {
    atomic_int inside;
    int max_inside;
    long last[6];     /* the last index told, per kind */
    bool in_order;
    int events;
} event_probe;

static void on_event(const gd_study_event *ev, void *user)
{
    event_probe *p = user;
    int k = atomic_fetch_add(&p->inside, 1) + 1;
    if (k > p->max_inside)
        p->max_inside = k;
    nanosleep(&(struct timespec){0, 2000000}, NULL); /* widen any overlap */
    if (ev->kind != GD_STUDY_FILE_FAILED) {
        p->in_order = p->in_order && (long)ev->index > p->last[ev->kind];
        p->last[ev->kind] = (long)ev->index;
    }
    p->events++;
    atomic_fetch_sub(&p->inside, 1);
}

static void test_study_events_serialised(void **state)
{
    (void)state;
    gd_study_options opt;
    gd_study_options_default(&opt);
    assert_int_equal(opt.jobs, 1);
    opt.jobs = 2;
    write_paper("short.ini", "0.2", "0.1", "");
    char ini[600], dir[600];
    snprintf(ini, sizeof ini, "%s/short.ini", work);
    snprintf(dir, sizeof dir, "%s/lib", work);
    event_probe p = {.in_order = true};
    for (int k = 0; k < 6; k++)
        p.last[k] = -1;
    gd_study_outcome o;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_study_run(ini, &opt, dir, on_event, &p, &o, &err), GD_OK);
    assert_int_equal(o.cases, 6);
    assert_int_equal(o.failed, 0);
    assert_true(o.side_ok);
    assert_int_equal(p.max_inside, 1);
    assert_true(p.in_order);
    /* 6 audits and the sensitivity of helix-18 and torque-200 */
    assert_int_equal(p.events, 8);
    assert_int_equal(p.last[GD_STUDY_AUDIT], 5);
    assert_int_equal(p.last[GD_STUDY_SENSITIVITY], 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parallel_loop_order),
        cmocka_unit_test_setup_teardown(test_run_jobs_identical, setup, teardown),
        cmocka_unit_test_setup_teardown(test_report_jobs_identical, setup, teardown),
        cmocka_unit_test_setup_teardown(test_study_events_serialised, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
