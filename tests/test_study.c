/* test_study.c — the study runner (geardyn/study.h) and `geardyn report`
 * on a folder that must stand alone, with tests/data/casefile/table.ini
 * (a table stiffness read from k_table.csv beside it, and a study of two
 * cases: table, iso6336) shortened to t_end 0.2 s, t_steady 0.1 s:
 * - gd_study_run (the library, no binary) writes case.ini, cases.json,
 *   provenance.json, audit.json and each case's contract files and
 *   derived.json; derived.json's as-solved stiffness at tau = 0 is the
 *   table's first sample, 5.0e8 N/m, and at tau = 1/4 (100 of 400 samples
 *   per period, a table of 4 samples at tau = i/4) its second, 5.5e8 N/m;
 *   its mesh period equals params.json's, 60 / (300 rpm * 28) s; a bad
 *   case file is GD_ERR_INPUT with nothing written;
 * - a case file with a relative table_file in a folder in/: `report
 *   in/table.ini --out OUT` exits 0 and writes index.html (it once re-read
 *   OUT/case.ini, whose table_file then pointed into OUT/), and `report
 *   --from OUT` exits 0 too;
 * - that folder copied to OUT2, the case file and its table deleted:
 *   `report --from OUT2` exits 0, every figure file is byte-identical to
 *   OUT's and index.html equals OUT's outside the volatile block (the date
 *   and the timings).
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"
#include "report_html.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>

#include "gdr_report.h"
#include "geardyn/study.h"

static char work[256];

static bool exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* work/in/table.ini (shortened) and work/in/k_table.csv. */
static void make_input(void)
{
    char path[600];
    snprintf(path, sizeof path, "%s/in", work);
    mkdir(path, 0755);
    char *ini = gd_test_read_file(GD_SOURCE_DIR "/tests/data/casefile/table.ini", NULL);
    char *csv = gd_test_read_file(GD_SOURCE_DIR "/tests/data/casefile/k_table.csv", NULL);
    assert_non_null(ini);
    assert_non_null(csv);
    size_t n = strlen(ini);
    char *text = malloc(n + 64);
    snprintf(text, n + 64, "%s[solver]\nt_end_s = 0.2\nt_steady_s = 0.1\n", ini);
    snprintf(path, sizeof path, "%s/in/table.ini", work);
    write_text(path, text);
    snprintf(path, sizeof path, "%s/in/k_table.csv", work);
    write_text(path, csv);
    free(text);
    free(ini);
    free(csv);
}

static int run(const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s >/dev/null 2>>'%s/stderr.txt'", work,
             GD_GEARDYN_EXE, args, work);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_study.XXXXXX");
    return mkdtemp(work) != NULL ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

static cJSON *read_json(const char *path)
{
    char *text = gd_test_read_file(path, NULL);
    if (text == NULL)
        fail_msg("%s: cannot read", path);
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_non_null(j);
    return j;
}

static double num(const cJSON *j, const char *a, const char *b, int index)
{
    const cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(j, a), b);
    if (index >= 0)
        v = cJSON_GetArrayItem(v, index);
    assert_true(cJSON_IsNumber(v));
    return v->valuedouble;
}

typedef struct {
    size_t events, failed;
} counts;

static void count_event(const gd_study_event *ev, void *user)
{
    counts *c = user;
    c->events++;
    c->failed += ev->kind != GD_STUDY_AUDIT && ev->kind != GD_STUDY_SENSITIVITY;
}

static void test_study_run_library(void **state)
{
    (void)state;
    make_input();
    char in[600], out[600], path[800];
    snprintf(in, sizeof in, "%s/in/table.ini", work);
    snprintf(out, sizeof out, "%s/lib", work);
    gd_study_options opt;
    gd_study_options_default(&opt);
    gd_study_outcome o;
    gd_error err;
    gd_error_init(&err);
    counts c = {0};
    assert_int_equal(gd_study_run(in, &opt, out, count_event, &c, &o, &err), GD_OK);
    assert_int_equal(o.cases, 2);
    assert_int_equal(o.failed, 0);
    assert_true(o.side_ok);
    assert_int_equal(c.failed, 0);
    assert_int_equal(c.events, 2); /* one audit line per case, no [sensitivity] */
    static const char *const files[] = {"case.ini", "cases.json", "provenance.json",
                                        "audit.json"};
    for (size_t i = 0; i < sizeof files / sizeof *files; i++) {
        snprintf(path, sizeof path, "%s/%s", out, files[i]);
        assert_true(exists(path));
    }
    snprintf(path, sizeof path, "%s/sensitivity.json", out);
    assert_false(exists(path));
    cJSON *cases = read_json((snprintf(path, sizeof path, "%s/cases.json", out), path));
    const cJSON *list = cJSON_GetObjectItem(cases, "cases");
    assert_int_equal(cJSON_GetArraySize(list), 2);
    const char *id = cJSON_GetStringValue(cJSON_GetObjectItem(cJSON_GetArrayItem(list, 0), "id"));
    assert_non_null(id);
    static const char *const case_files[] = {"params.json", "response.csv", "summary.json",
                                             "spectrum.csv", "modes.json", "derived.json"};
    for (size_t i = 0; i < sizeof case_files / sizeof *case_files; i++) {
        snprintf(path, sizeof path, "%s/%s/%s", out, id, case_files[i]);
        assert_true(exists(path));
    }
    snprintf(path, sizeof path, "%s/%s/derived.json", out, id);
    cJSON *d = read_json(path);
    snprintf(path, sizeof path, "%s/%s/params.json", out, id);
    cJSON *p = read_json(path);
    assert_true(num(d, "stiffness", "as_solved_N_per_m", 0) == 5.0e8);
    assert_true(num(d, "stiffness", "as_solved_N_per_m", 100) == 5.5e8);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(d, "stiffness"),
                                                            "as_solved_N_per_m")), 801);
    assert_null(cJSON_GetObjectItem(d, "params")); /* written: params.json has it */
    gd_assert_rel(num(p, "mesh", "period_s", -1), 60.0 / (300.0 * 28.0), 1e-12);
    cJSON_Delete(p);
    cJSON_Delete(d);
    cJSON_Delete(cases);

    /* bad input: an error, nothing written */
    snprintf(path, sizeof path, "%s/bad.ini", work);
    write_text(path, "[pinion]\nteeth = -3\n");
    snprintf(out, sizeof out, "%s/bad", work);
    gd_error_init(&err);
    assert_int_equal(gd_study_run(path, NULL, out, NULL, NULL, &o, &err), GD_ERR_INPUT);
    assert_non_null(strstr(err.message, "bad.ini"));
    assert_false(exists(out));
}

static void test_relative_table_and_copied_folder(void **state)
{
    (void)state;
    make_input();
    char path[800], a[1200], b[1200];
    /* the folder beside in/: table_file must not be looked for in it */
    assert_int_equal(run("report in/table.ini --out rep --quiet"), 0);
    snprintf(path, sizeof path, "%s/rep/index.html", work);
    assert_true(exists(path));
    assert_int_equal(run("report --from rep --quiet"), 0);

    /* the folder alone: copied, the case file and its table gone */
    snprintf(a, sizeof a, "cp -r '%s/rep' '%s/rep2' && rm '%s/in/table.ini' '%s/in/k_table.csv'",
             work, work, work, work);
    assert_int_equal(system(a), 0);
    assert_int_equal(run("report --from rep2 --quiet"), 0);
    snprintf(path, sizeof path, "%s/rep/figures", work);
    DIR *dp = opendir(path);
    assert_non_null(dp);
    size_t figures = 0;
    for (struct dirent *e; (e = readdir(dp)) != NULL;) {
        if (e->d_name[0] == '.')
            continue;
        snprintf(a, sizeof a, "%s/rep/figures/%s", work, e->d_name);
        snprintf(b, sizeof b, "%s/rep2/figures/%s", work, e->d_name);
        if (!gd_test_same_file(a, b))
            fail_msg("%s differs after report --from on the copy", e->d_name);
        figures++;
    }
    closedir(dp);
    assert_true(figures >= 20);
    snprintf(a, sizeof a, "%s/rep", work);
    snprintf(b, sizeof b, "%s/rep2", work);
    char *x = report_stable_html(a), *y = report_stable_html(b);
    assert_string_equal(x, y);
    free(x);
    free(y);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_study_run_library),
        cmocka_unit_test(test_relative_table_and_copied_folder),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
