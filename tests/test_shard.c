/* test_shard.c — a study split into shards and merged (geardyn/shard.h,
 * `geardyn run --shard`, `geardyn merge`; README, "Clusters: Slurm and MPI"):
 * - a file of five cases (helix 10/18/25, torque 100/200; torque-100 the
 *   twin of helix-10), one [sensitivity] and a 3-point sweep run up and
 *   down: 5 items (4 case items, the sweep), shards 0/3, 1/3 (--jobs 2),
 *   2/3 own items {0, 3}, {1, 4}, {2}; their merge equals, file for file
 *   and byte for byte (diff -r), the folder gd_study_run and
 *   gd_sweep_run_all write in one process, provenance.json apart, which
 *   equals once date_utc, the "timings" object and every *_s number are
 *   removed; `geardyn report --from` draws the merged folder (exit 0);
 * - merge refuses, exit 2, word for word and writing nothing: a shard of
 *   another case file, a missing shard, two folders of one shard, shards
 *   of different N, a folder without shard.json, a folder without a case
 *   folder its shard.json lists, a folder whose case.ini is not the file
 *   its shard.json names, no --out;
 * - --shard errors word for word (exit 2, nothing written): 3/3, 1/0, x,
 *   slurm without SLURM_ARRAY_TASK_ID, slurm out of the array's range,
 *   --shard with --case; --shard slurm with SLURM_ARRAY_TASK_ID=3,
 *   SLURM_ARRAY_TASK_MIN=1, SLURM_ARRAY_TASK_COUNT=3 is shard 2 of 3;
 * - geardyn merge --help: its usage line and two examples;
 * - the same file with a 16-sample [montecarlo] section (saved responses):
 *   21 items, the samples one per block; 2 shards merged equal the
 *   one-process study with gd_montecarlo_run's folder byte for byte;
 * - built with GD_MPI: `mpirun -np 2 --oversubscribe` (and
 *   --allow-run-as-root when root) of that file writes the folder of
 *   the one-process study, byte for byte (diff -r, provenance.json apart),
 *   with no rank's folder left in it; -np 3 too.
 * About 15 s (the merged report draws every figure): slow.
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_sha256.h"
#include "geardyn/casefile.h"
#include "geardyn/montecarlo.h"
#include "geardyn/study.h"
#include "geardyn/sweep.h"

static char work[256];

static const char tail[] =
    "\n[study helix]\npair.helix_angle_deg = 10, 18, 25\n"
    "stiffness.mean_N_per_m = 5.2e8, 4.9e8, 4.7e8\n"
    "stiffness.amplitude_N_per_m = 1.8e8, 1.2e8, 0.9e8\nids = helix-10, helix-18, helix-25\n"
    "\n[study torque]\noperation.pinion_torque_N_m = 100, 200\nids = torque-100, torque-200\n"
    "\n[sensitivity]\ndamping.mesh_ratio = 0.10\n"
    "\n[sweep up]\nkey = operation.pinion_speed_rpm\nfrom = 1000\nto = 2000\npoints = 3\n"
    "direction = both\nsettle_periods = 4\nrecord_periods = 4\nsave_points = 1500\n";

/* work/name: the paper's case at 0.04 s (steady from 0.02 s), the tail
 * above and extra (a comment making another case file). */
static void write_case(const char *name, const char *extra)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", work, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(gd_test_write_short_case(f, GD_SOURCE_DIR "/examples/paper.ini", "0.04",
                                              "0.02"), 0);
    fputs(tail, f);
    fputs(extra, f);
    assert_int_equal(fclose(f), 0);
}

/* geardyn args in work, with env before it; stderr into *err_text. */
static int run_env(const char *env, const char *args, char **err_text)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "cd '%s' && env %s '%s' %s >stdout.txt 2>stderr.txt", work, env,
             GD_GEARDYN_EXE, args);
    int st = system(cmd);
    char path[512];
    snprintf(path, sizeof path, "%s/stderr.txt", work);
    *err_text = gd_test_read_file(path, NULL);
    assert_non_null(*err_text);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int run(const char *args, char **err_text)
{
    return run_env("-u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_MIN -u SLURM_ARRAY_TASK_COUNT",
                   args, err_text);
}

static int sh(const char *fmt, const char *a)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, fmt, a, a, a);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static bool exists(const char *rel)
{
    char path[512];
    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", work, rel);
    return stat(path, &sb) == 0;
}

static cJSON *read_json(const char *rel)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", work, rel);
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    cJSON *o = cJSON_Parse(text);
    free(text);
    assert_non_null(o);
    return o;
}

/* provenance.json without its date and times. */
static void strip_times(cJSON *o)
{
    cJSON_DeleteItemFromObjectCaseSensitive(o, "date_utc");
    cJSON_DeleteItemFromObjectCaseSensitive(o, "timings");
    cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(o, "cases")) {
        static const char *const keys[] = {"solve_s", "analysis_s", "write_s", "audit_s"};
        for (size_t k = 0; k < 4; k++) {
            assert_non_null(cJSON_GetObjectItemCaseSensitive(c, keys[k]));
            cJSON_DeleteItemFromObjectCaseSensitive(c, keys[k]);
        }
    }
}

/* A 16-sample Monte Carlo section with its saved responses (16 items of
 * one sample each: gd_shard_mc_block). */
static const char mc_section[] =
    "\n[montecarlo tol]\nsamples = 16\nseed = 3\ndesign = latin_hypercube\n"
    "pair.backlash_um = truncnormal 100 10 70 130\n"
    "damping.mesh_ratio = truncnormal 0.05 0.01 0.02 0.10\nsave_responses = true\n";

/* The one-process study of work/name into work/dir: the library calls
 * `geardyn report` makes before it draws (study, sweeps, Monte Carlo). */
static void reference(const char *name, const char *dir)
{
    char path[512], ref[512];
    snprintf(path, sizeof path, "%s/%s", work, name);
    snprintf(ref, sizeof ref, "%s/%s", work, dir);
    gd_study_options so;
    gd_study_options_default(&so);
    gd_study_outcome o;
    gd_error e;
    gd_error_init(&e);
    assert_int_equal(gd_study_run(path, &so, ref, NULL, NULL, &o, &e), GD_OK);
    assert_int_equal(o.failed, 0);
    gd_case_list list;
    assert_int_equal(gd_casefile_load(path, &list, &e), GD_OK);
    gd_sweep_outcome so2;
    assert_int_equal(gd_sweep_run_all(&list, 1, ref, NULL, NULL, &so2, &e), GD_OK);
    for (size_t m = 0; m < list.n_montecarlo; m++)
        assert_int_equal(gd_montecarlo_run(path, &list, m, 2, ref, NULL, NULL, &e), GD_OK);
    gd_case_list_fini(&list);
}

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_shard.XXXXXX");
    if (mkdtemp(work) == NULL)
        return -1;
    write_case("s.ini", "");
    write_case("other.ini", "# another file\n");
    write_case("mc.ini", mc_section);
    char *err = NULL;
    static const char *const args[] = {"run s.ini --shard 0/3 --out s0 --jobs 1",
                                       "run s.ini --shard 1/3 --out s1 --jobs 2",
                                       "run s.ini --shard 2/3 --out s2 --jobs 1"};
    for (int k = 0; k < 3; k++) {
        if (run(args[k], &err) != 0)
            return -1;
        free(err);
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

/* The owned item numbers of shard folder dir. */
static void assert_owned(const char *dir, const int *want, int n)
{
    char rel[64];
    snprintf(rel, sizeof rel, "%s/shard.json", dir);
    cJSON *o = read_json(rel);
    assert_int_equal(cJSON_GetObjectItemCaseSensitive(o, "items")->valueint, 5);
    assert_int_equal(cJSON_GetObjectItemCaseSensitive(o, "shards")->valueint, 3);
    cJSON *owned = cJSON_GetObjectItemCaseSensitive(o, "owned");
    assert_int_equal(cJSON_GetArraySize(owned), n);
    for (int i = 0; i < n; i++)
        assert_int_equal(
            cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(owned, i), "item")->valueint,
            want[i]);
    cJSON_Delete(o);
}

static void test_merge_equals_one_process(void **state)
{
    (void)state;
    const int o0[] = {0, 3}, o1[] = {1, 4}, o2[] = {2};
    assert_owned("s0", o0, 2);
    assert_owned("s1", o1, 2);
    assert_owned("s2", o2, 1);
    /* each shard holds its items' folders only: the twin with its case */
    assert_true(exists("s0/helix-10") && exists("s0/torque-100") && exists("s0/torque-200"));
    assert_false(exists("s0/helix-18") || exists("s0/up"));
    assert_true(exists("s1/helix-18") && exists("s1/up/up-1/response.csv"));
    assert_true(exists("s2/helix-25") && !exists("s2/helix-10"));

    char *err = NULL;
    assert_int_equal(run("merge s2 s0 s1 --out merged", &err), 0);
    assert_string_equal(err, "geardyn merge: wrote merged from 3 shards\n");
    free(err);

    reference("s.ini", "ref");

    assert_int_equal(sh("diff -r -x provenance.json '%s/merged' '%s/ref'", work), 0);
    assert_true(exists("merged/sensitivity.json") && exists("merged/audit.json"));
    cJSON *a = read_json("merged/provenance.json"), *b = read_json("ref/provenance.json");
    strip_times(a);
    strip_times(b);
    char *ta = cJSON_Print(a), *tb = cJSON_Print(b);
    assert_string_equal(ta, tb);
    assert_non_null(strstr(ta, "\"same_as\":\t\"helix-10\""));
    free(ta);
    free(tb);
    cJSON_Delete(a);
    cJSON_Delete(b);

    assert_int_equal(run("report --from merged --quiet", &err), 0);
    free(err);
    assert_true(exists("merged/index.html"));
}

/* Monte Carlo blocks: 2 shards of mc.ini (5 items, then 16 blocks of one
 * sample) merged equal the one-process study with its section's folder
 * (samples.csv, statistics.json, params.json, 16 sample-NNNNN/). */
static void test_montecarlo_shards(void **state)
{
    (void)state;
    char *err = NULL;
    assert_int_equal(run("run mc.ini --shard 0/2 --out m0 --jobs 2 --quiet", &err), 0);
    free(err);
    assert_int_equal(run("run mc.ini --shard 1/2 --out m1 --jobs 1 --quiet", &err), 0);
    free(err);
    cJSON *o = read_json("m1/shard.json");
    assert_int_equal(cJSON_GetObjectItemCaseSensitive(o, "items")->valueint, 21);
    /* shard 1 owns items 1, 3, ..., 19: samples 0, 2, ..., 14 */
    cJSON *owned = cJSON_GetObjectItemCaseSensitive(o, "owned");
    assert_int_equal(cJSON_GetArraySize(owned), 10);
    cJSON *last = cJSON_GetArrayItem(owned, 9);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(last, "kind")->valuestring, "montecarlo");
    assert_int_equal(cJSON_GetObjectItemCaseSensitive(last, "first")->valueint, 14);
    cJSON_Delete(o);
    assert_true(exists("m1/.mc-tol/sample-00014/response.csv"));
    assert_int_equal(run("merge m0 m1 --out mm --quiet", &err), 0);
    assert_string_equal(err, "");
    free(err);
    reference("mc.ini", "ref-mc");
    assert_true(exists("ref-mc/tol/sample-00015/response.csv"));
    assert_int_equal(sh("diff -r -x provenance.json '%s/mm' '%s/ref-mc'", work), 0);
}

/* geardyn args exits 2 with exactly want on stderr, and no folder x. */
static void refused(const char *args, const char *want)
{
    char *err = NULL;
    assert_int_equal(run(args, &err), 2);
    assert_string_equal(err, want);
    free(err);
    assert_false(exists("x"));
}

static void test_merge_refusals(void **state)
{
    (void)state;
    char *err = NULL;
    assert_int_equal(run("run other.ini --shard 1/3 --out o1 --quiet", &err), 0);
    free(err);
    char path[512], hs[GD_SHA256_HEX_SIZE], ho[GD_SHA256_HEX_SIZE];
    gd_error e;
    gd_error_init(&e);
    snprintf(path, sizeof path, "%s/s.ini", work);
    assert_int_equal(gd_sha256_file_hex(path, hs, &e), GD_OK);
    snprintf(path, sizeof path, "%s/other.ini", work);
    assert_int_equal(gd_sha256_file_hex(path, ho, &e), GD_OK);
    char want[512];
    snprintf(want, sizeof want,
             "geardyn merge: o1 is a shard of another case file than s0 (case file sha256 "
             "%.12s..., not %.12s...)\n", ho, hs);
    refused("merge s0 o1 s2 --out x", want);
    refused("merge s0 s2 --out x", "geardyn merge: shard 1 of 3 is missing (2 folders given)\n");
    assert_int_equal(sh("cp -r '%s/s1' '%s/s1b'", work), 0);
    refused("merge s0 s1 s1b s2 --out x", "geardyn merge: s1 and s1b are both shard 1 of 3\n");
    assert_int_equal(run("run s.ini --shard 0/2 --out t0 --quiet", &err), 0);
    free(err);
    refused("merge s0 t0 --out x", "geardyn merge: t0 is shard 0 of 2, s0 is of 3 shards\n");
    assert_int_equal(sh("cp -r '%s/s2' '%s/s2x' && rm '%s/s2x/shard.json'", work), 0);
    refused("merge s0 s1 s2x --out x",
            "geardyn merge: s2x: not a finished shard: no shard.json (its geardyn run --shard "
            "did not end)\n");
    assert_int_equal(sh("cp -r '%s/s2' '%s/s2y' && rm -r '%s/s2y/helix-25'", work), 0);
    refused("merge s0 s1 s2y --out x",
            "geardyn merge: s2y: an incomplete shard: s2y/helix-25/ is missing (its shard.json "
            "lists it)\n");
    assert_int_equal(sh("cp -r '%s/s2' '%s/s2z' && echo '# changed' >> '%s/s2z/case.ini'", work),
                     0);
    snprintf(want, sizeof want,
             "geardyn merge: s2z: an incomplete shard: s2z/case.ini is not the case file its "
             "shard.json names (sha256 %.12s...)\n", hs);
    refused("merge s0 s1 s2z --out x", want);
    refused("merge s0 s1 s2",
            "geardyn merge: --out DIR is required (usage: geardyn merge DIR... --out DIR)\n");
}

static void test_shard_option_errors(void **state)
{
    (void)state;
    static const char bad_kn[] =
        "geardyn run: --shard %s: must be K/N with 0 <= K < N <= 1000000 (K from 0), or slurm\n";
    static const char *const values[] = {"3/3", "1/0", "x"};
    for (size_t i = 0; i < 3; i++) {
        char args[128], want[256];
        snprintf(args, sizeof args, "run s.ini --shard %s --out x", values[i]);
        snprintf(want, sizeof want, bad_kn, values[i]);
        refused(args, want);
    }
    refused("run s.ini --shard slurm --out x",
            "geardyn run: --shard slurm: SLURM_ARRAY_TASK_ID is not set (not a task of a Slurm "
            "job array: sbatch --array=0-N-1, or give --shard K/N)\n");
    char *err = NULL;
    assert_int_equal(run_env("SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_MIN=1 "
                             "SLURM_ARRAY_TASK_COUNT=3",
                             "run s.ini --shard slurm --out x", &err), 2);
    assert_string_equal(err, "geardyn run: --shard slurm: task 5 of an array from 1 of 3 tasks "
                             "is not one of 3 consecutive tasks (an array with a step or a list? "
                             "use --array=0-2)\n");
    free(err);
    assert_false(exists("x"));
    refused("run s.ini --shard 0/2 --case helix-10 --out x",
            "geardyn run: --case does not apply to --shard (a shard runs its part of the whole "
            "file, and the merged folder is drawn by report --from from every response.csv)\n");
    /* Slurm's 1-based array: task 3 of 1..3 is shard 2 */
    assert_int_equal(run_env("SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=1 "
                             "SLURM_ARRAY_TASK_COUNT=3",
                             "run s.ini --shard slurm --out sl --quiet", &err), 0);
    assert_string_equal(err, "");
    free(err);
    cJSON *o = read_json("sl/shard.json");
    assert_int_equal(cJSON_GetObjectItemCaseSensitive(o, "shard")->valueint, 2);
    assert_int_equal(cJSON_GetObjectItemCaseSensitive(o, "shards")->valueint, 3);
    cJSON_Delete(o);
    assert_int_equal(sh("diff -r -x shard.json '%s/sl' '%s/s2' >/dev/null", work), 0);
}

static void test_merge_help(void **state)
{
    (void)state;
    char *err = NULL;
    assert_int_equal(run("merge --help", &err), 0);
    assert_string_equal(err, "");
    free(err);
    char path[512];
    snprintf(path, sizeof path, "%s/stdout.txt", work);
    char *out = gd_test_read_file(path, NULL);
    assert_non_null(out);
    const char first[] = "usage: geardyn merge DIR... --out DIR [--quiet]\n";
    assert_memory_equal(out, first, strlen(first));
    int n = 0;
    for (const char *p = strstr(out, "\nexamples:\n"); p && (p = strstr(p, "\n  geardyn merge "));
         p++)
        n++;
    assert_int_equal(n, 2);
    free(out);
}

#ifdef GD_TEST_MPI
static void test_mpirun_equals_one_process(void **state)
{
    (void)state;
    /* the reference of test_montecarlo_shards: the study with 16 samples */
    assert_true(exists("ref-mc/tol/samples.csv"));
    static const int np[] = {2, 3};
    for (size_t i = 0; i < 2; i++) {
        char cmd[2048];
        snprintf(cmd, sizeof cmd,
                 "cd '%s' && '%s' -np %d --oversubscribe %s '%s' run mc.ini --out mpi%d --quiet "
                 ">/dev/null 2>mpi.txt", work, GD_TEST_MPIRUN, np[i],
                 geteuid() == 0 ? "--allow-run-as-root" : "", GD_GEARDYN_EXE, np[i]);
        int st = system(cmd);
        assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
        char sub[64];
        snprintf(sub, sizeof sub, "mpi%d/.rank-0", np[i]);
        assert_false(exists(sub));
        snprintf(cmd, sizeof cmd, "diff -r -x provenance.json '%s/mpi%d' '%s/ref-mc'", work, np[i],
                 work);
        st = system(cmd);
        assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    }
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_merge_equals_one_process),
        cmocka_unit_test(test_montecarlo_shards),
        cmocka_unit_test(test_merge_refusals),
        cmocka_unit_test(test_shard_option_errors),
        cmocka_unit_test(test_merge_help),
#ifdef GD_TEST_MPI
        cmocka_unit_test(test_mpirun_equals_one_process),
#endif
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
