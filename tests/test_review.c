/* test_review.c — the design review (render/report/gdr_review.h) and the
 * case-file sections it reads (src/case/gd_casefile_review.c):
 *   - every badge at, just inside and just beyond its limit (warn = within
 *     10 % of the limit, README "Design review");
 *   - one case's row from hand-made files: the contact margin min δ − D and
 *     its share of mean δ − D, the nearest resonance picked among the first
 *     harmonic of modes with at least 1 % mesh strain share only;
 *   - review.csv byte for byte, review.json's nulls without limits;
 *   - [review], [reproduces] and [report] read into gd_case_list.report,
 *     and their bad values refused naming file:line:key;
 *   - a study with two cases of the same operating point solves it once:
 *     the twin's five contract and analysis files are byte for byte what
 *     `geardyn run --case` writes for it, provenance.json names the twin
 *     ("same_as") and the page says so.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>

#include "gdr_review.h"
#include "geardyn/casefile.h"

static void test_badges_at_limits(void **state)
{
    (void)state;
    /* a limit not to exceed: L = 1.5, warn from 0.9 L = 1.35 */
    assert_int_equal(gdr_review_badge_max(1.0, 1.5), GDR_BADGE_PASS);
    assert_int_equal(gdr_review_badge_max(1.3499, 1.5), GDR_BADGE_PASS);
    assert_int_equal(gdr_review_badge_max(1.35, 1.5), GDR_BADGE_WARN);
    assert_int_equal(gdr_review_badge_max(1.5, 1.5), GDR_BADGE_WARN);
    assert_int_equal(gdr_review_badge_max(1.5000001, 1.5), GDR_BADGE_FAIL);
    assert_int_equal(gdr_review_badge_max(2.0, NAN), GDR_BADGE_NONE);
    assert_int_equal(gdr_review_badge_max(NAN, 1.5), GDR_BADGE_FAIL);
    /* a limit to reach: M = 15 %, warn below 1.1 M = 16.5 % */
    assert_int_equal(gdr_review_badge_min(14.999, 15.0), GDR_BADGE_FAIL);
    assert_int_equal(gdr_review_badge_min(15.0, 15.0), GDR_BADGE_WARN);
    assert_int_equal(gdr_review_badge_min(16.49, 15.0), GDR_BADGE_WARN);
    assert_int_equal(gdr_review_badge_min(16.5, 15.0), GDR_BADGE_PASS);
    assert_int_equal(gdr_review_badge_min(700.0, 15.0), GDR_BADGE_PASS);
    assert_int_equal(gdr_review_badge_min(1.0, NAN), GDR_BADGE_NONE);
    /* contact: not allowed, allowed, not judged */
    assert_int_equal(gdr_review_badge_contact(0, 0.0, 0.0, 0.5), GDR_BADGE_PASS);
    assert_int_equal(gdr_review_badge_contact(0, 0.0, 0.0, 0.1), GDR_BADGE_PASS);
    assert_int_equal(gdr_review_badge_contact(0, 0.0, 0.0, 0.0999), GDR_BADGE_WARN);
    assert_int_equal(gdr_review_badge_contact(0, 1e-4, 0.0, 0.5), GDR_BADGE_FAIL);
    assert_int_equal(gdr_review_badge_contact(0, 0.0, 1e-4, 0.5), GDR_BADGE_FAIL);
    assert_int_equal(gdr_review_badge_contact(1, 0.3, 0.1, -1.0), GDR_BADGE_PASS);
    assert_int_equal(gdr_review_badge_contact(-1, 0.3, 0.1, -1.0), GDR_BADGE_NONE);
    assert_string_equal(gdr_badge_name(GDR_BADGE_WARN), "warn");
    assert_string_equal(gdr_badge_name(GDR_BADGE_NONE), "");
}

/* A solved case with the numbers the review reads, the rest zero. */
static void fake_case(gdr_case_results *c, const char *id, double speed_rpm)
{
    memset(c, 0, sizeof *c);
    snprintf(c->info.id, sizeof c->info.id, "%s", id);
    c->info.pinion_speed_rpm = speed_rpm;
    c->info.pinion_torque_N_m = 100.0;
    c->info.backlash_half_m = 50e-6;
    c->summary.dynamic_factor = 1.4;
    c->summary.steady[GD_SIG_F_N].max = 2500.0;
    c->summary.steady[GD_SIG_F_N].min = 1250.0;
    c->summary.steady[GD_SIG_DELTA].min = 51e-6;   /* 1 um above D */
    c->summary.steady[GD_SIG_DELTA].mean = 54e-6;  /* 4 um of tooth deflection */
    c->summary.loss_fraction = 0.0;
    c->summary.backside_fraction = 0.0;
    c->summary_json = cJSON_Parse("{\"periodicity\": {\"class\": \"period-1\"}}");
    /* mode 1 is nearest (h = 1, 2 % mesh share); mode 2 nearer but with no
     * mesh share; mode 3 nearer but h = 2: both left out */
    c->modes_json = cJSON_Parse(
        "{\"operating_speed_rpm\": 2000, \"resonances\": ["
        "{\"mode\": 1, \"harmonic\": 1, \"speed_rpm\": 2300, \"mesh_strain_share\": 0.02},"
        "{\"mode\": 2, \"harmonic\": 1, \"speed_rpm\": 2010, \"mesh_strain_share\": 0.0},"
        "{\"mode\": 3, \"harmonic\": 2, \"speed_rpm\": 1990, \"mesh_strain_share\": 0.8},"
        "{\"mode\": 4, \"harmonic\": 1, \"speed_rpm\": 6000, \"mesh_strain_share\": 0.8}]}");
    assert_non_null(c->summary_json);
    assert_non_null(c->modes_json);
}

static void fake_fini(gdr_case_results *c)
{
    cJSON_Delete(c->summary_json);
    cJSON_Delete(c->modes_json);
}

static void test_row(void **state)
{
    (void)state;
    gdr_case_results c;
    fake_case(&c, "a", 2000.0);
    gdr_review_limits lim = {true, 1.5, 15.0, 0, NAN, NAN};
    gdr_review_row r;
    gdr_review_row_compute(&c, &lim, &r);
    assert_true(r.solved);
    gd_assert_rel(r.contact_margin_m, 1e-6, 1e-9);
    gd_assert_rel(r.contact_margin_share, 0.25, 1e-9);
    assert_int_equal(r.resonance_mode, 1);
    gd_assert_rel(r.resonance_speed_rpm, 2300.0, 0.0);
    gd_assert_rel(r.resonance_margin_percent, 15.0, 1e-12);
    assert_string_equal(r.periodicity, "period-1");
    assert_int_equal(r.dynamic_factor_badge, GDR_BADGE_WARN);   /* 1.4 >= 1.35 */
    assert_int_equal(r.resonance_badge, GDR_BADGE_WARN);        /* 15 % = the limit */
    assert_int_equal(r.contact_badge, GDR_BADGE_PASS);          /* 25 % of the deflection */
    assert_int_equal(r.verdict, GDR_BADGE_WARN);
    /* without limits: the same numbers, no badges */
    gdr_review_limits none = {false, NAN, NAN, -1, NAN, NAN};
    gdr_review_row_compute(&c, &none, &r);
    assert_int_equal(r.verdict, GDR_BADGE_NONE);
    gd_assert_rel(r.resonance_margin_percent, 15.0, 1e-12);
    /* a failed case: no numbers, no verdict */
    c.failed = true;
    gdr_review_row_compute(&c, &lim, &r);
    assert_false(r.solved);
    assert_true(isnan(r.dynamic_factor));
    assert_int_equal(r.verdict, GDR_BADGE_NONE);
    fake_fini(&c);
}

static void test_csv_bytes(void **state)
{
    (void)state;
    gdr_case_results c[2];
    fake_case(&c[0], "a", 2000.0);
    fake_case(&c[1], "b", 2000.0);
    c[1].summary.dynamic_factor = 1.75;
    c[1].summary.loss_fraction = 0.125;
    gdr_review_limits lim = {true, 1.5, 15.0, 0, NAN, NAN};
    gdr_review_row rows[3];
    gdr_review_row_compute(&c[0], &lim, &rows[0]);
    gdr_review_row_compute(&c[1], &lim, &rows[1]);
    c[1].failed = true;
    snprintf(c[1].info.id, sizeof c[1].info.id, "c");
    gdr_review_row_compute(&c[1], &lim, &rows[2]);
    gdr_buf b = {0};
    gdr_review_csv(rows, 3, &b);
    /* numbers as the shortest text that reads back (Python's repr of
     * 51e-6 - 50e-6 and of that over 54e-6 - 50e-6 gives the same) */
    assert_false(b.failed);
    assert_string_equal(
        gdr_buf_str(&b),
        "case,solved,dynamic_factor,F_n_max_N,F_n_min_N,contact_margin_m,contact_margin_share,"
        "loss_fraction,backside_fraction,periodicity,resonance_speed_rpm,resonance_margin_percent,"
        "dynamic_factor_verdict,resonance_verdict,contact_verdict,verdict,S_H_min_method_B,"
        "S_F_min_method_B,S_H_min_sim,S_F_min_sim,S_H_limit,S_F_limit,safety_verdict\n"
        "a,true,1.4,2500,1250,9.999999999999972e-07,0.24999999999999958,0,0,period-1,2300,15,"
        "warn,warn,pass,warn,,,,,,,\n"
        "b,true,1.75,2500,1250,9.999999999999972e-07,0.24999999999999958,0.125,0,period-1,2300,15,"
        "fail,warn,fail,fail,,,,,,,\n"
        "c,false,,,,,,,,,,,,,,,,,,,,,\n");
    gdr_buf_fini(&b);

    /* review.json: without [review] the limits and every verdict are null */
    gdr_review_limits none = {false, NAN, NAN, -1, NAN, NAN};
    gdr_review_row_compute(&c[0], &none, &rows[0]);
    cJSON *j = gdr_review_json(rows, 1, &none);
    assert_non_null(j);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "limits")));
    const cJSON *r0 = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "cases"), 0);
    assert_string_equal(cJSON_GetObjectItem(r0, "case")->valuestring, "a");
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(r0, "verdict")));
    assert_true(cJSON_GetObjectItem(r0, "dynamic_factor")->valuedouble == 1.4);
    assert_true(cJSON_GetObjectItem(r0, "resonance_mode")->valuedouble == 1.0);
    cJSON_Delete(j);
    fake_fini(&c[0]);
    fake_fini(&c[1]);
}

/* ---- the case-file sections ------------------------------------------ */

static char dir[64];

static const char *write_case(const char *extra)
{
    static char path[128];
    snprintf(path, sizeof path, "%s/case.ini", dir);
    char *base = gd_test_read_file(GD_SOURCE_DIR "/examples/one_case.ini", NULL);
    assert_non_null(base);
    /* the example without its own [review], then the test's sections */
    char *cut = strstr(base, "[review]");
    if (cut != NULL)
        *cut = '\0';
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(base, f);
    fputs(extra, f);
    fclose(f);
    free(base);
    return path;
}

static int count_lines(const char *path)
{
    char *t = gd_test_read_file(path, NULL);
    int n = 0;
    for (const char *p = t; p && *p; p++)
        n += *p == '\n';
    free(t);
    return n;
}

static void test_casefile_sections(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/gd_test_review.XXXXXX");
    assert_non_null(mkdtemp(dir));
    gd_case_list l;
    gd_error err;
    gd_error_init(&err);
    const char *p = write_case("[review]\ndynamic_factor_max = 1.4\ncontact_loss_allowed = true\n"
                               "[reproduces]\nreference = A, B & C (2019)\ndoi = 10.1000/x\n"
                               "claims = paper-2019\n[report]\nanimate = one\n");
    assert_int_equal(gd_casefile_load(p, &l, &err), GD_OK);
    assert_true(l.report.review);
    gd_assert_rel(l.report.dynamic_factor_max, 1.4, 0.0);
    assert_true(isnan(l.report.resonance_margin_min_percent));
    assert_int_equal(l.report.contact_loss_allowed, 1);
    assert_true(l.report.reproduces);
    assert_string_equal(l.report.reference, "A, B & C (2019)");
    assert_string_equal(l.report.doi, "10.1000/x");
    assert_string_equal(l.report.claims, "paper-2019");
    assert_string_equal(l.report.animate, "one");
    gd_case_list_fini(&l);

    /* without the sections: nothing set */
    p = write_case("");
    assert_int_equal(gd_casefile_load(p, &l, &err), GD_OK);
    assert_false(l.report.review);
    assert_false(l.report.reproduces);
    assert_int_equal(l.report.contact_loss_allowed, -1);
    assert_string_equal(l.report.animate, "");
    gd_case_list_fini(&l);

    /* bad values: file:line: key = value: what is allowed */
    static const struct {
        const char *extra, *want_fmt;
    } bad[] = {
        {"[review]\ndynamic_factor_max = 0.9\n",
         "%s:%d: dynamic_factor_max = 0.9: must be a number >= 1"},
        {"[review]\nresonance_margin_min_percent = 101\n",
         "%s:%d: resonance_margin_min_percent = 101: must be a number in [0, 100]"},
        {"[review]\ncontact_loss_allowed = maybe\n",
         "%s:%d: contact_loss_allowed = maybe: must be true or false"},
        {"[review]\ndynamic_factor = 1.5\n",
         "%s:%d: unknown key 'dynamic_factor' in [review]; its keys are dynamic_factor_max, "
         "resonance_margin_min_percent, contact_loss_allowed, safety_contact_min, "
         "safety_bending_min"},
        {"[reproduces]\nclaims = paper-2020\n", "%s:%d: claims = paper-2020: must be paper-2019"},
        {"[report]\nanimate = nosuch\n", "%s:%d: animate = nosuch: no case with this id in the file"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        p = write_case(bad[i].extra);
        int line = count_lines(p); /* every bad key is the file's last line */
        gd_error_init(&err);
        assert_int_equal(gd_casefile_load(p, &l, &err), GD_ERR_INPUT);
        char want[512];
        snprintf(want, sizeof want, bad[i].want_fmt, p, line);
        assert_string_equal(err.message, want);
    }
    /* [reproduces] without claims names the section's line */
    p = write_case("[reproduces]\nreference = x\n");
    int line = count_lines(p) - 1;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(p, &l, &err), GD_ERR_INPUT);
    char want[512];
    snprintf(want, sizeof want,
             "%s:%d: [reproduces]: missing key claims (claims = paper-2019, the claim set the "
             "report checks)",
             p, line);
    assert_string_equal(err.message, want);
    gd_test_remove_dir(dir);
}

static int sh(const char *cmd)
{
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A fresh dir holding the one-case example with `extra` appended, shortened
 * to 0.04 s (window from 0.02 s), reported into dir/rep; returns the case
 * file's path. */
static const char *short_report(const char *extra)
{
    snprintf(dir, sizeof dir, "/tmp/gd_test_review.XXXXXX");
    assert_non_null(mkdtemp(dir));
    const char *p = write_case(extra);
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "sed -i -e 's/^t_end_s = .*/t_end_s = 0.04/' "
             "-e 's/^t_steady_s = .*/t_steady_s = 0.02/' '%s'", p);
    assert_int_equal(sh(cmd), 0);
    snprintf(cmd, sizeof cmd, "'%s' report '%s' --out '%s/rep' --quiet 2>/dev/null",
             GD_GEARDYN_EXE, p, dir);
    assert_int_equal(sh(cmd), 0);
    return p;
}

/* dir/rep/provenance.json, parsed (the caller deletes it). */
static cJSON *report_provenance(void)
{
    char path[256];
    snprintf(path, sizeof path, "%s/rep/provenance.json", dir);
    char *prov = gd_test_read_file(path, NULL);
    assert_non_null(prov);
    cJSON *pj = cJSON_Parse(prov);
    free(prov);
    assert_non_null(pj);
    return pj;
}

static void test_twins_solved_once(void **state)
{
    (void)state;
    const char *p = short_report("[study t]\noperation.pinion_torque_N_m = 100, 200, 100\n"
                                 "ids = a, b, c\n");
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "'%s' run '%s' --case c --out '%s/run' --quiet 2>/dev/null",
             GD_GEARDYN_EXE, p, dir);
    assert_int_equal(sh(cmd), 0);
    static const char *const files[] = {"params.json", "response.csv", "summary.json",
                                        "spectrum.csv", "modes.json"};
    for (size_t f = 0; f < 5; f++) {
        char a[256], b[256];
        snprintf(a, sizeof a, "%s/rep/c/%s", dir, files[f]);
        snprintf(b, sizeof b, "%s/run/c/%s", dir, files[f]);
        gd_test_assert_same_file(a, b);
    }
    char path[256];
    cJSON *pj = report_provenance();
    const cJSON *cases = cJSON_GetObjectItem(pj, "cases");
    assert_null(cJSON_GetObjectItem(cJSON_GetArrayItem(cases, 1), "same_as"));
    assert_string_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(cases, 2), "same_as")->valuestring, "a");
    cJSON_Delete(pj);
    snprintf(path, sizeof path, "%s/rep/index.html", dir);
    char *html = gd_test_read_file(path, NULL);
    assert_non_null(html);
    assert_non_null(strstr(html, "<span class=\"caseid\">c</span> is the operating point of "
                                 "<span class=\"caseid\">a</span>"));
    free(html);
    gd_test_remove_dir(dir);
}

/* Cases that differ only in what params.json does not hold (the
 * transmission-error excitation, the torque fluctuation) are not twins:
 * each is solved, and their summaries differ. */
static void test_not_twins_by_excitation(void **state)
{
    (void)state;
    short_report("[excitation]\nte_source = harmonic\nte_amplitude_um = 1\n"
                 "[study x]\nexcitation.te_amplitude_um = 1, 3, 1, 1\n"
                 "operation.torque_fluctuation_N_m = 0, 0, 0, 10\n"
                 "operation.torque_order = 28, 28, 28, 28\n"
                 "ids = a, b, c, d\n");
    char path[256];
    cJSON *pj = report_provenance();
    const cJSON *cases = cJSON_GetObjectItem(pj, "cases");
    assert_null(cJSON_GetObjectItem(cJSON_GetArrayItem(cases, 1), "same_as"));
    assert_string_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(cases, 2), "same_as")->valuestring,
                        "a");
    assert_null(cJSON_GetObjectItem(cJSON_GetArrayItem(cases, 3), "same_as"));
    cJSON_Delete(pj);
    char *sum[4];
    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/rep/%c/summary.json", dir, 'a' + i);
        sum[i] = gd_test_read_file(path, NULL);
        assert_non_null(sum[i]);
        assert_non_null(strstr(sum[i], "\"steady\"")); /* compared from there on: "case" differs */
    }
    assert_string_not_equal(strstr(sum[0], "\"steady\""), strstr(sum[1], "\"steady\""));
    assert_string_equal(strstr(sum[0], "\"steady\""), strstr(sum[2], "\"steady\""));
    assert_string_not_equal(strstr(sum[0], "\"steady\""), strstr(sum[3], "\"steady\""));
    for (int i = 0; i < 4; i++)
        free(sum[i]);
    gd_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_badges_at_limits),
        cmocka_unit_test(test_row),
        cmocka_unit_test(test_csv_bytes),
        cmocka_unit_test(test_casefile_sections),
        cmocka_unit_test(test_twins_solved_once),
        cmocka_unit_test(test_not_twins_by_excitation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
