/* test_study_batch.c — the study solves its cases in the lanes of the
 * batched RK4 (gd_study_options.batch_lanes, GD_BATCH_LANES; README
 * "Speed") and writes the same bytes as with every case on the scalar path:
 * - examples/rattle.ini shortened to 0.1 s (steady from 0.05 s) with a
 *   study of eight cases of mixed excitation: a fluctuating torque of
 *   order 28, 2, 3 and 1.3 (the last not a whole number of steps a
 *   period), a harmonic TE of one and of two orders, a TE of amplitude 0
 *   (te_m column, no excitation in the lanes), two speeds (two steps),
 *   one adaptive case (not batched: solved alone in its group) and a twin
 *   of another case (copied, not solved); and a [sensitivity] of five
 *   variations of the middle case (one adaptive), which go in the lanes
 *   too (gd_sensitivity_run_case_lanes). Solved with batch_lanes 1 and
 *   jobs 1 (the reference), batch_lanes 4 with jobs 1 (groups of 4), and
 *   batch_lanes 0 (the default, 4) with jobs 2 (groups of 4 on two
 *   threads; the audit's RK4 solves batched too, gd_audit_cases_stream):
 *   every file of the three folders byte-identical (diff -r: the case
 *   folders, audit.json with the half-step and energy checks,
 *   sensitivity.json, ...),
 *   provenance.json apart, which holds timings; the three provenance.json
 *   files equal once every "..._s" number and the date are masked;
 * - `geardyn run` of the same file (its groups of 4 through
 *   gd_pipeline_run_group) with GD_BATCH_LANES unset and =1, --jobs 2: the
 *   two folders byte-identical, and identical to the study's case folders
 *   (the study's own files apart); GD_BATCH_LANES=3: exit status 2, the
 *   one-line message naming the variable, nothing written;
 * - the environment: GD_BATCH_LANES=1 gives batch_lanes 1 in
 *   gd_study_options_default, unset 0; GD_BATCH_LANES=3 and =x are refused
 *   by gd_study_run with GD_ERR_INPUT and the message naming the variable,
 *   before anything is written (no results folder).
 */
#define _GNU_SOURCE /* mkdtemp, setenv */

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geardyn/study.h"

static char work[256];

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_study_batch.XXXXXX");
    return mkdtemp(work) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

static const char mixed_study[] =
    "\n[excitation]\nte_source = harmonic\nte_amplitude_um = 0\n"
    "\n[study mix]\nids = a, b, c, d, e, f, g, h\n"
    "operation.torque_fluctuation_N_m = 20, 0, 0, 5, 20, 0, 3, 0\n"
    "operation.torque_order = 28, 1, 1, 1.3, 2, 1, 3, 1\n"
    "excitation.te_amplitude_um = 0, 5, 0, 2 1, 0, 8, 0, 5\n"
    "operation.pinion_speed_rpm = 300, 300, 450, 300, 600, 300, 300, 300\n"
    "solver.method = rk4, rk4, rk4, rk4, rk4, rk4, adaptive, rk4\n"
    "\n[sensitivity]\ndamping.mesh_ratio = 0.10\npair.backlash_um = 60\n"
    "operation.torque_fluctuation_N_m = 5\nsolver.method = adaptive\n"
    "excitation.te_amplitude_um = 3 1\n";

/* work/case.ini: rattle.ini with 0.1 s, steady from 0.05 s, and the study. */
static void write_case(void)
{
    char *ini = gd_test_read_file(GD_SOURCE_DIR "/examples/rattle.ini", NULL);
    assert_non_null(ini);
    char path[512];
    snprintf(path, sizeof path, "%s/case.ini", work);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    char *line = ini;
    while (*line) {
        char *nl = strchr(line, '\n');
        size_t len = nl ? (size_t)(nl - line + 1) : strlen(line);
        if (strncmp(line, "t_end_s = ", 10) == 0)
            fputs("t_end_s = 0.1\n", f);
        else if (strncmp(line, "t_steady_s = ", 13) == 0)
            fputs("t_steady_s = 0.05\n", f);
        else
            fwrite(line, 1, len, f);
        line += len;
    }
    fputs(mixed_study, f);
    assert_int_equal(fclose(f), 0);
    free(ini);
}

static int sh(const char *fmt, const char *a, const char *b)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, fmt, a, b);
    return system(cmd);
}

/* DIR/provenance.json with every "..._s" number and the date replaced
 * by T, into DIR.prov. */
static int mask_provenance(const char *dir)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "sed -E 's/(_s\"|date_utc\"): *[^,}]+/\\1: T/g' '%s/provenance.json' > '%s.prov'",
             dir, dir);
    return system(cmd);
}

static void run_study(const char *name, int lanes, int jobs)
{
    char ini[512], dir[512];
    snprintf(ini, sizeof ini, "%s/case.ini", work);
    snprintf(dir, sizeof dir, "%s/%s", work, name);
    gd_study_options opt;
    gd_study_options_default(&opt);
    opt.batch_lanes = lanes;
    opt.jobs = jobs;
    gd_study_outcome o;
    gd_error err = {0};
    const gd_status st = gd_study_run(ini, &opt, dir, NULL, NULL, &o, &err);
    if (st != GD_OK)
        print_error("%s\n", err.message);
    assert_int_equal(st, GD_OK);
    assert_int_equal(o.cases, 8);
    assert_int_equal(o.failed, 0);
    assert_true(o.side_ok);
}

static void test_batched_study_same_bytes(void **state)
{
    (void)state;
    unsetenv("GD_BATCH_LANES");
    write_case();
    run_study("scalar", 1, 1);
    run_study("lanes4", 4, 1);
    run_study("jobs2", 0, 2);
    char a[512], b[512];
    snprintf(a, sizeof a, "%s/scalar", work);
    /* the folders hold what they should: 8 cases, te_m columns, a twin */
    snprintf(b, sizeof b, "%s/scalar/d/response.csv", work);
    char *csv = gd_test_read_file(b, NULL);
    assert_non_null(csv);
    assert_non_null(strstr(csv, "te_m"));
    free(csv);
    snprintf(b, sizeof b, "%s/scalar/sensitivity.json", work);
    char *sens = gd_test_read_file(b, NULL);
    assert_non_null(sens);
    assert_non_null(strstr(sens, "\"e\""));              /* the middle case */
    assert_non_null(strstr(sens, "te_amplitude_um"));
    free(sens);
    const char *others[] = {"lanes4", "jobs2"};
    for (int k = 0; k < 2; k++) {
        snprintf(b, sizeof b, "%s/%s", work, others[k]);
        assert_int_equal(sh("diff -r -x provenance.json '%s' '%s'", a, b), 0);
        /* provenance.json with the seconds and the date masked */
        assert_int_equal(mask_provenance(a), 0);
        assert_int_equal(mask_provenance(b), 0);
        assert_int_equal(sh("cmp '%s.prov' '%s.prov'", a, b), 0);
    }
    /* the mask did not mask everything: the case ids are still there */
    assert_int_equal(sh("grep -q '\"h\"' '%s.prov' && grep -q T '%s.prov'", a, a), 0);
}

static void test_run_command_same_bytes(void **state)
{
    (void)state;
    write_case();
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "cd '%s' && env -u GD_BATCH_LANES '%s' run case.ini --out run4 "
             "--jobs 2 2> run4.err && GD_BATCH_LANES=1 '%s' run case.ini --out run1 --jobs 2 "
             "2> run1.err", work, GD_GEARDYN_EXE, GD_GEARDYN_EXE);
    assert_int_equal(system(cmd), 0);
    char a[512], b[512];
    snprintf(a, sizeof a, "%s/run1", work);
    snprintf(b, sizeof b, "%s/run4", work);
    assert_int_equal(sh("diff -r '%s' '%s'", a, b), 0);
    assert_int_equal(sh("test $(ls '%s' | wc -l) -eq 8 && test -s '%s/d/response.csv'", a, a),
                     0);
    /* the same case files as the study writes (run writes no derived.json) */
    snprintf(b, sizeof b, "%s/scalar", work);
    assert_int_equal(sh("for c in a b c d e f g h; do diff -r -x derived.json \"%s/$c\" \"%s/$c\" "
                        "|| exit 1; done", a, b), 0);
    snprintf(cmd, sizeof cmd, "cd '%s' && GD_BATCH_LANES=3 '%s' run case.ini --out run3 "
             "2> run3.err; test $? -eq 2 && test ! -e run3", work, GD_GEARDYN_EXE);
    assert_int_equal(system(cmd), 0);
    snprintf(a, sizeof a, "%s/run3.err", work);
    char *msg = gd_test_read_file(a, NULL);
    assert_non_null(msg);
    assert_string_equal(msg, "geardyn run: GD_BATCH_LANES=3: not 0, 1, 2, 4 or 8\n");
    free(msg);
}

static void test_environment(void **state)
{
    (void)state;
    gd_study_options opt;
    unsetenv("GD_BATCH_LANES");
    gd_study_options_default(&opt);
    assert_int_equal(opt.batch_lanes, 0);
    setenv("GD_BATCH_LANES", "1", 1);
    gd_study_options_default(&opt);
    assert_int_equal(opt.batch_lanes, 1);
    setenv("GD_BATCH_LANES", "8", 1);
    gd_study_options_default(&opt);
    assert_int_equal(opt.batch_lanes, 8);
    write_case();
    char ini[512], dir[512];
    snprintf(ini, sizeof ini, "%s/case.ini", work);
    snprintf(dir, sizeof dir, "%s/bad", work);
    const char *bad[] = {"3", "x"};
    const char *msg[] = {"batch lanes 3 (GD_BATCH_LANES or gd_study_options.batch_lanes: "
                         "0, 1, 2, 4 or 8)",
                         "batch lanes -1 (GD_BATCH_LANES or gd_study_options.batch_lanes: "
                         "0, 1, 2, 4 or 8)"};
    for (int k = 0; k < 2; k++) {
        setenv("GD_BATCH_LANES", bad[k], 1);
        gd_study_options_default(&opt);
        gd_study_outcome o;
        gd_error err = {0};
        assert_int_equal(gd_study_run(ini, &opt, dir, NULL, NULL, &o, &err), GD_ERR_INPUT);
        assert_string_equal(err.message, msg[k]);
        assert_null(fopen(dir, "r"));          /* nothing written, not even the folder */
    }
    unsetenv("GD_BATCH_LANES");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batched_study_same_bytes),
        cmocka_unit_test(test_run_command_same_bytes),
        cmocka_unit_test(test_environment),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
