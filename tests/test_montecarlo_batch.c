/* test_montecarlo_batch.c — Monte Carlo samples in the lanes of the batched
 * RK4 (gd_mc_solve_block, gd_montecarlo_run_ex; README "Speed" and
 * "[montecarlo NAME]"): the batch must give the scalar bits.
 *   - blocks: 40 samples of six drawn keys (the speed among them, so the
 *     lanes have different steps, stiffness tables and row counts), some
 *     breaking a rule between keys (amplitude above the mean) inside the
 *     blocks, solved by gd_mc_solve_block at lanes 0, 2 and 8 against
 *     gd_mc_solve_sample one by one: every row the same bytes, every status
 *     and message the same; a lane width of 3 refused word for word;
 *   - the folder: gd_montecarlo_run_ex with batch_lanes 1 (the scalar
 *     path) at jobs 1 against lanes 0 at jobs 1 and 2 and lanes 8 at jobs
 *     2, and gd_montecarlo_run under GD_BATCH_LANES=1: samples.csv,
 *     statistics.json, params.json and every saved response.csv the same
 *     bytes, the same folder entries; the progress events the same
 *     sequence (samples in order, the failures told);
 *   - the adaptive method: refused by the lanes, solved on the scalar path
 *     inside a block, the same rows;
 *   - geardyn run --shard (and without) with GD_BATCH_LANES=3: exit status
 *     2, one line; gd_shard_run with batch_lanes 3: GD_ERR_INPUT;
 *   - gd_summary_acc_add_some: the signals asked for the bits of
 *     gd_summary_acc_add_te, GD_SUMMARY_ALL the whole summary.
 * The cases are tests/data/bad_inputs/base.ini (40 lines) with a section
 * appended from line 41.
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/montecarlo.h"
#include "geardyn/shard.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"

#define N_SAMPLES 40
/* The samples of seed 3 whose drawn amplitude is not below the drawn mean
 * (found by the draws alone, the test checks it from them). */
#define N_FAILED 5

static char work[256];

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_mc_batch_XXXXXX");
    return mkdtemp(work) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    unsetenv("GD_BATCH_LANES");
    return gd_test_remove_dir(work);
}

static const char section[] =
    "[montecarlo mix]\n"
    "samples = 40\n"
    "seed = 3\n"
    "design = latin_hypercube\n"
    "save_responses = true\n"
    "pair.backlash_um = truncnormal 100 10 70 130\n"
    "stiffness.mean_N_per_m = uniform 4.6e8 5.2e8\n"
    "stiffness.amplitude_N_per_m = uniform 0.8e8 5.3e8\n"
    "damping.mesh_ratio = truncnormal 0.05 0.01 0.02 0.1\n"
    "operation.pinion_speed_rpm = uniform 250 350\n"
    "gear.support_stiffness_y_N_per_m = uniform 7.5e8 10e8\n";

static void load(const char *name, const char *edit_old, const char *edit_new,
                 const char *extra, char *path, size_t cap, gd_case_list *list)
{
    gd_test_write_edited_case(GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini", work, name,
                              edit_old, edit_new, extra, path, cap);
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(path, list, &err) != GD_OK)
        fail_msg("%s", err.message);
}

static gd_mc_plan *plan_of(const gd_case_list *list)
{
    gd_mc_plan *p;
    gd_error err;
    gd_error_init(&err);
    if (gd_mc_plan_make(list, 0, &p, &err) != GD_OK)
        fail_msg("%s", err.message);
    return p;
}

/* Whether the base case of list is one the lanes take. */
static bool base_batches(const gd_case_list *list)
{
    gd_model m;
    gd_error err;
    gd_error_init(&err);
    if (gd_model_resolve(&list->cases[0], &m, &err) != GD_OK)
        fail_msg("%s", err.message);
    const bool yes = gd_rk4_batch_supports(&m);
    gd_model_fini(&m);
    return yes;
}

/* The samples one by one, then in blocks of 16 at each lane width: the
 * same rows (bytes), statuses and messages. */
static void check_blocks(const gd_mc_plan *p, size_t n, size_t *failed)
{
    gd_mc_row ref[N_SAMPLES];
    gd_error ref_err[N_SAMPLES];
    assert_true(n <= N_SAMPLES);
    *failed = 0;
    for (size_t i = 0; i < n; i++) {
        gd_error_init(&ref_err[i]);
        assert_int_equal(gd_mc_solve_sample(p, i, NULL, &ref[i], &ref_err[i]), GD_OK);
        *failed += !ref[i].ok;
    }
    const int lanes[] = {0, 2, 8};
    for (size_t l = 0; l < sizeof lanes / sizeof lanes[0]; l++) {
        for (size_t first = 0; first < n; first += GD_MC_BLOCK_MAX) {
            const size_t count = n - first < GD_MC_BLOCK_MAX ? n - first : GD_MC_BLOCK_MAX;
            gd_mc_row rows[GD_MC_BLOCK_MAX];
            gd_status st[GD_MC_BLOCK_MAX];
            gd_error err[GD_MC_BLOCK_MAX];
            assert_int_equal(gd_mc_solve_block(p, first, count, NULL, lanes[l], rows, st, err),
                             GD_OK);
            for (size_t k = 0; k < count; k++) {
                const size_t i = first + k;
                assert_int_equal(st[k], GD_OK);
                assert_int_equal(rows[k].sample, i);
                assert_int_equal(rows[k].ok, ref[i].ok);
                assert_memory_equal(&rows[k], &ref[i], sizeof rows[k]);
                if (!ref[i].ok)
                    assert_string_equal(err[k].message, ref_err[i].message);
            }
        }
    }
}

static void test_blocks(void **state)
{
    (void)state;
    char path[512];
    gd_case_list list;
    load("mix", NULL, NULL, section, path, sizeof path, &list);
    assert_true(base_batches(&list));
    gd_mc_plan *p = plan_of(&list);
    /* the failures from the draws alone: amplitude (key 2) not below the
     * mean (key 1) */
    size_t want_failed = 0, lone_block = 0;
    for (size_t i = 0; i < N_SAMPLES; i++) {
        const bool bad = gd_mc_draw(p, i, 2) >= gd_mc_draw(p, i, 1);
        want_failed += bad;
        /* a failure with good samples on both sides in its block of 16 */
        lone_block += bad && i % GD_MC_BLOCK_MAX != 0 &&
                      i % GD_MC_BLOCK_MAX != GD_MC_BLOCK_MAX - 1;
    }
    assert_int_equal(want_failed, N_FAILED);
    assert_true(lone_block >= 1);
    size_t failed;
    check_blocks(p, N_SAMPLES, &failed);
    assert_int_equal(failed, N_FAILED);

    /* a failed sample's row: NaN outputs, "failed", the sample's message */
    gd_mc_row row;
    gd_error err;
    for (size_t i = 0; i < N_SAMPLES; i++) {
        if (gd_mc_draw(p, i, 2) < gd_mc_draw(p, i, 1))
            continue;
        gd_mc_row rows[2];
        gd_status st[2];
        gd_error e2[2];
        const size_t first = i > 0 ? i - 1 : i;
        assert_int_equal(gd_mc_solve_block(p, first, 2, NULL, 2, rows, st, e2), GD_OK);
        row = rows[i - first];
        err = e2[i - first];
        assert_false(row.ok);
        assert_true(isnan(row.output[GD_MC_OUT_DYNAMIC_FACTOR]));
        assert_string_equal(row.periodicity, "failed");
        char want[700];
        snprintf(want, sizeof want, "%s:41: montecarlo 'mix': sample %zu: ", path, i);
        assert_int_equal(strncmp(err.message, want, strlen(want)), 0);
        assert_non_null(strstr(err.message, "must be smaller than the mean"));
        break;
    }

    /* a lane width the batch does not have: refused, nothing solved */
    gd_mc_row rows[4];
    gd_status st[4];
    gd_error e4[4];
    assert_int_equal(gd_mc_solve_block(p, 0, 4, NULL, 3, rows, st, e4), GD_ERR_INPUT);
    for (int k = 0; k < 4; k++) {
        assert_int_equal(st[k], GD_ERR_INPUT);
        assert_false(rows[k].ok);
        assert_string_equal(e4[k].message,
                            "montecarlo 'mix': batch lanes 3 (GD_BATCH_LANES or "
                            "gd_mc_options.batch_lanes: 0, 1, 2, 4 or 8)");
    }
    gd_mc_plan_free(p);
    gd_case_list_fini(&list);
}

/* The progress a run tells, as text lines (no times). */
typedef struct {
    char *text;
    size_t len, cap;
} events;

static void on_event(const gd_mc_event *ev, void *user)
{
    events *e = user;
    char line[900];
    const int n = snprintf(line, sizeof line, "%d %s %zu %zu/%zu %zu %s\n", (int)ev->kind,
                           ev->name, ev->kind == GD_MC_SAMPLE_FAILED ? ev->sample : 0,
                           ev->done, ev->total, ev->failed,
                           ev->message != NULL ? ev->message : "-");
    assert_true(n > 0 && (size_t)n < sizeof line);
    if (e->len + (size_t)n + 1 > e->cap) {
        e->cap = 2 * (e->len + (size_t)n + 1);
        e->text = realloc(e->text, e->cap);
        assert_non_null(e->text);
    }
    memcpy(e->text + e->len, line, (size_t)n + 1);
    e->len += (size_t)n;
}

/* The entries of dir, sorted, one per line. */
static char *listing(const char *dir)
{
    struct dirent **names;
    const int n = scandir(dir, &names, NULL, alphasort);
    assert_true(n >= 0);
    size_t cap = 1, len = 0;
    for (int k = 0; k < n; k++)
        cap += strlen(names[k]->d_name) + 1;
    char *text = malloc(cap);
    assert_non_null(text);
    for (int k = 0; k < n; k++) {
        len += (size_t)sprintf(text + len, "%s\n", names[k]->d_name);
        free(names[k]);
    }
    free(names);
    text[len] = '\0';
    return text;
}

static void assert_same_folder(const char *a, const char *b)
{
    char *la = listing(a), *lb = listing(b);
    assert_string_equal(la, lb);
    free(la);
    free(lb);
    const char *const files[] = {"samples.csv", "statistics.json", "params.json"};
    for (size_t f = 0; f < 3; f++) {
        char x[800], y[800];
        snprintf(x, sizeof x, "%s/%s", a, files[f]);
        snprintf(y, sizeof y, "%s/%s", b, files[f]);
        gd_test_assert_same_file(x, y);
    }
    size_t saved = 0;
    for (size_t i = 0; i < N_SAMPLES; i++) {
        char x[800], y[800];
        snprintf(x, sizeof x, "%s/sample-%05zu/response.csv", a, i);
        snprintf(y, sizeof y, "%s/sample-%05zu/response.csv", b, i);
        FILE *fx = fopen(x, "rb"), *fy = fopen(y, "rb");
        assert_int_equal(fx != NULL, fy != NULL);
        if (fx != NULL) {
            fclose(fx);
            fclose(fy);
            gd_test_assert_same_file(x, y);
            saved++;
        }
    }
    assert_int_equal(saved, N_SAMPLES - N_FAILED);
}

static void test_folder(void **state)
{
    (void)state;
    char path[512];
    gd_case_list list;
    load("fold", NULL, NULL, section, path, sizeof path, &list);
    struct {
        int jobs, lanes;
        const char *out;
    } runs[] = {{1, 1, "s1"}, {1, 0, "b1"}, {2, 0, "b2"}, {2, 8, "w2"}};
    events ev[4] = {{NULL, 0, 0}};
    char out[4][512];
    for (int r = 0; r < 4; r++) {
        snprintf(out[r], sizeof out[r], "%s/%s", work, runs[r].out);
        gd_mc_options opt;
        gd_mc_options_default(&opt);
        assert_int_equal(opt.jobs, 1);
        opt.jobs = runs[r].jobs;
        opt.batch_lanes = runs[r].lanes;
        gd_error err;
        gd_error_init(&err);
        if (gd_montecarlo_run_ex(path, &list, 0, &opt, out[r], on_event, &ev[r], &err) != GD_OK)
            fail_msg("%s", err.message);
    }
    /* the environment's scalar path through gd_montecarlo_run */
    setenv("GD_BATCH_LANES", "1", 1);
    gd_mc_options opt;
    gd_mc_options_default(&opt);
    assert_int_equal(opt.batch_lanes, 1);
    char env_out[512];
    snprintf(env_out, sizeof env_out, "%s/env1", work);
    gd_error err;
    gd_error_init(&err);
    if (gd_montecarlo_run(path, &list, 0, 2, env_out, NULL, NULL, &err) != GD_OK)
        fail_msg("%s", err.message);
    /* a lane width the batch does not have: the run refused, nothing written */
    setenv("GD_BATCH_LANES", "3", 1);
    char bad_out[512];
    snprintf(bad_out, sizeof bad_out, "%s/bad", work);
    assert_int_equal(gd_montecarlo_run(path, &list, 0, 1, bad_out, NULL, NULL, &err),
                     GD_ERR_INPUT);
    assert_string_equal(err.message, "montecarlo 'mix': batch lanes 3 (GD_BATCH_LANES or "
                                     "gd_mc_options.batch_lanes: 0, 1, 2, 4 or 8)");
    FILE *none = fopen(bad_out, "r");
    assert_null(none);
    unsetenv("GD_BATCH_LANES");
    gd_mc_options_default(&opt);
    assert_int_equal(opt.batch_lanes, 0);

    char a[600], b[700];
    snprintf(a, sizeof a, "%s/mix", out[0]);
    for (int r = 1; r <= 4; r++) {
        snprintf(b, sizeof b, "%s/mix", r < 4 ? out[r] : env_out);
        assert_same_folder(a, b);
    }
    /* samples.csv has the failed rows */
    snprintf(b, sizeof b, "%s/samples.csv", a);
    char *text = gd_test_read_file(b, NULL);
    assert_non_null(text);
    size_t failed_rows = 0;
    for (const char *q = text; (q = strstr(q, ",,,,,,,failed\n")) != NULL; q++)
        failed_rows++;
    assert_int_equal(failed_rows, N_FAILED);
    free(text);
    /* the progress: the same events in the same order */
    for (int r = 0; r < 4; r++)
        assert_non_null(ev[r].text);
    size_t sample_events = 0, failed_events = 0;
    for (const char *q = ev[0].text; *q != '\0'; q = strchr(q, '\n') + 1) {
        sample_events += q[0] == '0' + GD_MC_SAMPLE;
        failed_events += q[0] == '0' + GD_MC_SAMPLE_FAILED;
    }
    assert_int_equal(sample_events, N_SAMPLES);
    assert_int_equal(failed_events, N_FAILED);
    for (int r = 1; r < 4; r++)
        assert_string_equal(ev[r].text, ev[0].text);
    for (int r = 0; r < 4; r++)
        free(ev[r].text);
    gd_case_list_fini(&list);
}

static void test_adaptive(void **state)
{
    (void)state;
    char path[512];
    gd_case_list list;
    load("adaptive", "method = rk4", "method = adaptive",
         "[montecarlo mix]\nsamples = 6\nseed = 4\n"
         "stiffness.mean_N_per_m = uniform 4.6e8 5.2e8\n"
         "damping.mesh_ratio = truncnormal 0.05 0.01 0.02 0.1\n",
         path, sizeof path, &list);
    assert_false(base_batches(&list));
    gd_mc_plan *p = plan_of(&list);
    size_t failed;
    check_blocks(p, 6, &failed);
    assert_int_equal(failed, 0);
    gd_mc_plan_free(p);
    gd_case_list_fini(&list);
}

static void test_cli_lanes(void **state)
{
    (void)state;
    char path[512];
    gd_case_list list;
    load("cli", NULL, NULL, section, path, sizeof path, &list);
    gd_case_list_fini(&list);
    char cmd[2048], log[600];
    snprintf(log, sizeof log, "%s/cli.log", work);
    const char *const how[] = {"--shard 1/2", ""};
    for (int k = 0; k < 2; k++) {
        snprintf(cmd, sizeof cmd, "GD_BATCH_LANES=3 '%s' run '%s' --out '%s/cli' %s 2>'%s'",
                 GD_GEARDYN_EXE, path, work, how[k], log);
        const int rc = system(cmd);
        assert_true(WIFEXITED(rc));
        assert_int_equal(WEXITSTATUS(rc), 2);
        char *text = gd_test_read_file(log, NULL);
        assert_non_null(text);
        assert_string_equal(text, "geardyn run: GD_BATCH_LANES=3: not 0, 1, 2, 4 or 8\n");
        free(text);
    }
    /* the library's shard: refused before anything is read */
    gd_study_options so;
    gd_study_options_default(&so);
    so.batch_lanes = 3;
    gd_shard_outcome out;
    gd_error err;
    gd_error_init(&err);
    char dir[600];
    snprintf(dir, sizeof dir, "%s/shard", work);
    assert_int_equal(gd_shard_run(path, &so, 0, 2, dir, NULL, NULL, &out, &err), GD_ERR_INPUT);
    assert_string_equal(err.message, "batch lanes 3 (GD_BATCH_LANES or "
                                     "gd_study_options.batch_lanes: 0, 1, 2, 4 or 8)");
}

/* gd_summary_acc_add_some (what a sample's sink adds): the signals asked
 * for the same bits as gd_summary_acc_add_te gives, over rows of ripples
 * and a NaN-free spread of magnitudes; GD_SUMMARY_ALL the whole summary. */
static void test_summary_some(void **state)
{
    (void)state;
    char path[512];
    gd_case_list list;
    load("sum", NULL, NULL, "", path, sizeof path, &list);
    gd_model m;
    gd_error err;
    gd_error_init(&err);
    if (gd_model_resolve(&list.cases[0], &m, &err) != GD_OK)
        fail_msg("%s", err.message);
    gd_summary_acc all, some, every;
    gd_summary_acc_init(&all, &m);
    gd_summary_acc_init(&some, &m);
    gd_summary_acc_init(&every, &m);
    const unsigned mask = (1u << GD_SIG_F_N) | (1u << GD_SIG_DELTA);
    for (int i = 0; i < 5000; i++) {
        double sig[GD_SIGNAL_COUNT];
        for (int q = 0; q < GD_SIGNAL_COUNT; q++)
            sig[q] = ldexp(1.0 + 0.3 * sin(0.37 * i + q), (i / 700) - 20 + q) - 1e-7 * q;
        const double te = 1e-6 * cos(0.11 * i);
        gd_summary_acc_add_te(&all, sig, te);
        gd_summary_acc_add_some(&some, sig, te, mask);
        gd_summary_acc_add_some(&every, sig, te, GD_SUMMARY_ALL);
    }
    gd_summary a, b, c;
    memset(&a, 0, sizeof a);   /* padding compared too */
    memset(&b, 0, sizeof b);
    memset(&c, 0, sizeof c);
    gd_summary_acc_finish(&all, &m, &a);
    gd_summary_acc_finish(&some, &m, &b);
    gd_summary_acc_finish(&every, &m, &c);
    assert_memory_equal(&a, &c, sizeof a);
    assert_memory_equal(&a.steady[GD_SIG_F_N], &b.steady[GD_SIG_F_N], sizeof(gd_stats));
    assert_memory_equal(&a.steady[GD_SIG_DELTA], &b.steady[GD_SIG_DELTA], sizeof(gd_stats));
    assert_memory_equal(&a.dynamic_factor, &b.dynamic_factor, sizeof(double));
    assert_true(a.steady[GD_SIG_DELTA].rms > 0.0);
    assert_true(a.steady_rows == 5000 && b.steady_rows == 5000);
    /* a signal not asked for: not kept */
    assert_true(a.steady[GD_SIG_K].max != 0.0 && b.steady[GD_SIG_K].max == 0.0);
    assert_true(a.te.p2p > 0.0 && b.te.p2p == 0.0);
    gd_model_fini(&m);
    gd_case_list_fini(&list);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_blocks),
        cmocka_unit_test(test_folder),
        cmocka_unit_test(test_adaptive),
        cmocka_unit_test(test_cli_lanes),
        cmocka_unit_test(test_summary_some),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
