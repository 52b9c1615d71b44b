/* test_report_rating.c — the report's load-capacity chapter
 * (render/report/gdr_report_rating.c), the rating's columns of the design
 * review (gdr_review.c), the [review] keys safety_contact_min and
 * safety_bending_min (src/case/gd_casefile_review.c) and the sweep's
 * safety-factor figures (render/figures/gdr_fig_rating.c), on the
 * hand-made fixtures tests/data/rating (two cases' rating.json, "pass" and
 * "fail", and a rating.csv for the sweep tests/data/sweep/run-up):
 *   - the design review's table gets the smallest S_H, S_F per rated case
 *     and its findings the smallest over the cases;
 *   - the chapter holds the files' numbers as the report formats them
 *     (4 significant digits, safety factors 3) under the ISO symbols, the
 *     two K_v side by side, and the badges: the "fail" case's S_F of 1.31
 *     under K_v,sim fails against the default 1.4, its S_H of 1.05 under
 *     method B warns against 1.0 (within 10 %), the "pass" case passes;
 *   - with [review] safety_bending_min = 1.2 the same 1.31 warns, and the
 *     chapter names the case file's limit, not the default;
 *   - review.csv ends each rated row in the smallest safety factors, the
 *     limits applied and the safety verdict; a case's verdict takes it;
 *     an unreadable rating.json fails and the chapter says why;
 *   - the [review] keys parse, and their bad values give the one-line
 *     errors word for word;
 *   - the figures are drawn from rating.csv (PNG of 1200 x 700 px, their
 *     data files hold rating.csv's numbers) and sit in the sweep chapter;
 *     drawn for a results folder they take its [review]'s minimum;
 *     a rating.csv row at another speed than sweep.csv's is refused at its
 *     line;
 *   - a rating.json without the simulated K_v shows method B alone;
 *   - a folder without rating.json has no chapter.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "geardyn/casefile.h"
#include "gdr_fig_impl.h"
#include "gdr_fig_sweep.h"
#include "gdr_plot.h"
#include "gdr_rating_results.h"
#include "gdr_report.h"
#include "gdr_review.h"
#include "gdr_sweep_results.h"

#define FIXTURE GD_SOURCE_DIR "/tests/data/rating"
#define SWEEP_FIXTURE GD_SOURCE_DIR "/tests/data/sweep/run-up"

static void copy_file(const char *src, const char *dst)
{
    size_t len = 0;
    char *text = gd_test_read_file(src, &len);
    assert_non_null(text);
    FILE *fp = fopen(dst, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(text, 1, len, fp), len);
    fclose(fp);
    free(text);
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

/* A results folder at dir with the cases ids[0..n), each folder holding
 * the fixture's rating.json when it has one; the cases are solved ones
 * with zero numbers (the chapter reads rating.json alone). */
static void make_results(gdr_results *res, const char *dir, const char *const *ids, size_t n)
{
    memset(res, 0, sizeof *res);
    snprintf(res->dir, sizeof res->dir, "%s", dir);
    res->count = n;
    res->cases = calloc(n, sizeof *res->cases);
    assert_non_null(res->cases);
    for (size_t i = 0; i < n; i++) {
        snprintf(res->cases[i].info.id, sizeof res->cases[i].info.id, "%s", ids[i]);
        char d[600], src[600], dst[700];
        snprintf(d, sizeof d, "%s/%s", dir, ids[i]);
        mkdir(d, 0777);
        snprintf(src, sizeof src, "%s/%s/rating.json", FIXTURE, ids[i]);
        snprintf(dst, sizeof dst, "%s/rating.json", d);
        struct stat st;
        if (stat(src, &st) == 0)
            copy_file(src, dst);
    }
}

static void results_fini(gdr_results *res)
{
    free(res->cases);
    cJSON_Delete(res->settings);
    memset(res, 0, sizeof *res);
}

static char *render(const gdr_results *res, const gdr_figure_list *figs)
{
    gd_error err;
    gd_error_init(&err);
    gdr_buf html = {0};
    assert_int_equal(gdr_report_render(res, figs, NULL, &html, &err), GD_OK);
    char *out = strdup(gdr_buf_str(&html));
    gdr_buf_fini(&html);
    assert_non_null(out);
    return out;
}

static void assert_has(const char *html, const char *what)
{
    if (strstr(html, what) == NULL)
        fail_msg("the report lacks: %s", what);
}

static void assert_lacks(const char *html, const char *what)
{
    if (strstr(html, what) != NULL)
        fail_msg("the report has: %s", what);
}

#define CELL(id, key, text) \
    "<td class=\"num\" data-rating=\"" id "\" data-key=\"" key "\">" text "</td>"
#define CELL2(id, key, text)                                                              \
    "<td class=\"num\" colspan=\"2\" data-rating=\"" id "\" data-key=\"" key "\">" text \
    "</td>"
#define BADGE(g) " <span class=\"badge " g "\">" g "</span>"

static void test_chapter(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_reprating_XXXXXX";
    assert_non_null(mkdtemp(dir));
    static const char *const ids[] = {"pass", "fail", "unrated"};
    gdr_results res;
    make_results(&res, dir, ids, 3);
    char *html = render(&res, NULL);
    assert_has(html, "<li><a href=\"#rating\">Load capacity (ISO 6336)</a></li>");
    assert_has(html, "<section class=\"rating\" id=\"rating-pass\">");
    assert_has(html, "<section class=\"rating\" id=\"rating-fail\">");
    assert_lacks(html, "id=\"rating-unrated\"");
    assert_has(html, "of 2 rated cases");
    /* the defaults, said to be the defaults */
    assert_has(html, "<var>S</var><sub>H</sub> ≥ 1 (as commonly required: the case file's "
                     "<code>[review]</code> sets no <code>safety_contact_min</code>)");
    assert_has(html, "<var>S</var><sub>F</sub> ≥ 1.4 (as commonly required");
    /* the operating point and the standard as the file has them */
    assert_has(html, "ISO 6336-1:2019, ISO 6336-2:2019, ISO 6336-3:2019 (method B), at "
                     "<var>T</var><sub>p</sub> = 100 N&#8239;m and <var>n</var><sub>p</sub> = "
                     "3000 rpm: nominal tangential load <var>F</var><sub>t</sub> = 3284 N, "
                     "pitch-line velocity <var>v</var> = 9.566 m/s, gear ratio <var>u</var> = "
                     "2.000.");
    /* factors of the pair: ISO symbols, one cell over both wheels */
    assert_has(html, "<tr><th scope=\"row\"><var>Z</var><sub>H</sub></th><td>zone factor</td>" CELL2(
                         "pass", "factors.Z_H", "2.390") "</tr>");
    assert_has(html, "<tr><th scope=\"row\"><var>Z</var><sub>E</sub> (√MPa)</th><td>elasticity "
                     "factor</td>" CELL2("pass", "factors.Z_E_sqrt_MPa", "189.8") "</tr>");
    assert_has(html, "<var>Z</var><sub>ε</sub></th><td>contact ratio factor (contact)</td>" CELL2(
                         "pass", "factors.Z_eps", "0.7810"));
    assert_has(html, "<var>K</var><sub>Hβ</sub></th><td>face load factor (contact)</td>" CELL2(
                         "pass", "factors.K_Hbeta", "1.153"));
    assert_has(html, "<var>Y</var><sub>β</sub></th>");
    /* per wheel: Z_B beside the gear's Z_D, Y_delta_rel_T, the permissible stresses */
    assert_has(html, "<tr><th scope=\"row\"><var>Z</var><sub>B</sub> / <var>Z</var><sub>D</sub>"
                     "</th><td>single pair tooth contact factor</td>" CELL("pass", "pinion.Z_B",
                                                                             "1.021")
                         CELL("pass", "gear.Z_D", "1.000") "</tr>");
    assert_has(html, "<var>Y</var><sub>F</sub></th><td>tooth form factor</td>" CELL(
                         "pass", "pinion.Y_F", "2.453") CELL("pass", "gear.Y_F", "2.213"));
    assert_has(html, "<var>Y</var><sub>δ rel T</sub></th><td>relative notch sensitivity "
                     "factor</td>" CELL("pass", "pinion.Y_delta_rel_T", "0.9940"));
    assert_has(html, "<var>σ</var><sub>HP</sub> (MPa)</th><td>permissible contact stress</td>" CELL(
                         "pass", "pinion.sigma_HP_MPa", "1392") CELL("pass", "gear.sigma_HP_MPa",
                                                                     "1392"));
    assert_has(html, "<var>σ</var><sub>F lim</sub> (MPa)</th>");
    /* the two K_v side by side, and the definition of the simulated one */
    assert_has(html, "<th colspan=\"2\">method B <var>K</var><sub>v</sub></th><th colspan=\"2\">"
                     "simulated <var>K</var><sub>v,sim</sub></th>");
    assert_has(html, "(max F_n / F_n static over the steady window of the simulated response)");
    assert_has(html, "<var>K</var><sub>v</sub></th><td>dynamic factor</td>" CELL2(
                         "pass", "dynamic.method_B.K_v", "1.118")
                         CELL2("pass", "dynamic.simulated.K_v", "1.042") "</tr>");
    assert_has(html, "<var>K</var><sub>Fα</sub></th>");
    assert_has(html, "<var>σ</var><sub>H</sub> (MPa)</th><td>contact stress</td>" CELL(
                         "fail", "dynamic.method_B.pinion.sigma_H_MPa", "1326")
                         CELL("fail", "dynamic.method_B.gear.sigma_H_MPa", "1305")
                             CELL("fail", "dynamic.simulated.pinion.sigma_H_MPa", "1495")
                                 CELL("fail", "dynamic.simulated.gear.sigma_H_MPa", "1471"));
    /* badges: S_H against 1 (1.05 warns, 0.931 fails), S_F against 1.4 */
    assert_has(html, CELL("fail", "dynamic.method_B.pinion.S_H", "1.05" BADGE("warn"))
                         CELL("fail", "dynamic.method_B.gear.S_H", "1.07" BADGE("warn"))
                             CELL("fail", "dynamic.simulated.pinion.S_H", "0.931" BADGE("fail")));
    assert_has(html, CELL("fail", "dynamic.method_B.pinion.S_F", "1.55" BADGE("pass"))
                         CELL("fail", "dynamic.method_B.gear.S_F", "1.56" BADGE("pass"))
                             CELL("fail", "dynamic.simulated.pinion.S_F", "0.976" BADGE("fail"))
                                 CELL("fail", "dynamic.simulated.gear.S_F", "1.31" BADGE("fail")));
    assert_has(html, CELL("pass", "dynamic.simulated.gear.S_F", "2.16" BADGE("pass")));
    /* the verdict per K_v */
    assert_has(html, "<section class=\"rating\" id=\"rating-pass\">");
    const char *pass = strstr(html, "id=\"rating-pass\""), *fail = strstr(html, "id=\"rating-fail\"");
    assert_non_null(pass);
    assert_non_null(fail);
    assert_true(pass < fail);
    assert_non_null(strstr(pass, "data-rating-verdict=\"method_B\"><span class=\"badge pass\">pass"));
    assert_non_null(strstr(pass, "data-rating-verdict=\"simulated\"><span class=\"badge pass\">pass"));
    assert_non_null(strstr(fail, "data-rating-verdict=\"method_B\"><span class=\"badge warn\">warn"));
    assert_non_null(strstr(fail, "data-rating-verdict=\"simulated\"><span class=\"badge fail\">fail"));
    /* the design review's column: the smallest S_H, S_F of each rated case */
    assert_has(html, "<th class=\"num\">smallest <var>S</var><sub>H</sub>, <var>S</var><sub>F</sub></th>");
    assert_has(html, "<td class=\"num\"><a href=\"#rating-fail\">0.931, 0.976</a>" BADGE("fail") "</td>");
    assert_has(html, "<td class=\"num\"><a href=\"#rating-pass\">1.36, 2.00</a>" BADGE("pass") "</td>");
    /* the finding at the top, and the limits without [review] */
    assert_has(html, "<li>Load capacity (<a href=\"#rating\">ISO 6336</a>, either dynamic factor): "
                     "smallest <var>S</var><sub>H</sub> <strong>0.931</strong> (<span "
                     "class=\"caseid\">fail</span>), smallest <var>S</var><sub>F</sub> "
                     "<strong>0.976</strong> (<span class=\"caseid\">fail</span>).</li>");
    assert_has(html, "set limits), but for the safety factors of the rated cases, judged against "
                     "the minimums commonly required");
    free(html);

    /* with [review] safety_bending_min = 1.2: 1.31 is within 10 % of it */
    res.settings = cJSON_Parse("{\"review\": {\"dynamic_factor_max\": null, "
                               "\"resonance_margin_min_percent\": null, "
                               "\"contact_loss_allowed\": null, \"safety_contact_min\": null, "
                               "\"safety_bending_min\": 1.2}}");
    assert_non_null(res.settings);
    html = render(&res, NULL);
    assert_has(html, CELL("fail", "dynamic.simulated.gear.S_F", "1.31" BADGE("warn")));
    assert_has(html, "<var>S</var><sub>F</sub> ≥ 1.2 (the case file's <code>[review]</code> "
                     "<code>safety_bending_min</code>)");
    assert_has(html, "<var>S</var><sub>H</sub> ≥ 1 (as commonly required");
    free(html);
    results_fini(&res);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

static void test_review_columns(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_reprating_XXXXXX";
    assert_non_null(mkdtemp(dir));
    static const char *const ids[] = {"pass", "fail", "unrated", "broken"};
    gdr_results res;
    make_results(&res, dir, ids, 4);
    char broken[600];
    snprintf(broken, sizeof broken, "%s/broken/rating.json", dir);
    write_text(broken, "{\"case\": \"broken\", \"operating\": {\"torque_N_m\": 100}}\n");
    gdr_review_limits lim;
    gdr_review_limits_from_json(NULL, &lim);
    gdr_review_row *rows = gdr_review_rows(&res, &lim);
    assert_non_null(rows);
    assert_int_equal(rows[0].rating, 1);
    assert_int_equal(rows[0].safety_badge, GDR_BADGE_PASS);
    assert_int_equal(rows[0].verdict, GDR_BADGE_PASS); /* no other limit: the rating's */
    assert_int_equal(rows[1].safety_badge, GDR_BADGE_FAIL);
    assert_int_equal(rows[1].verdict, GDR_BADGE_FAIL);
    assert_int_equal(rows[2].rating, 0);
    assert_int_equal(rows[2].verdict, GDR_BADGE_NONE);
    assert_int_equal(rows[3].rating, -1);
    assert_int_equal(rows[3].verdict, GDR_BADGE_FAIL);
    gdr_buf csv = {0};
    gdr_review_csv(rows, 4, &csv);
    const char *t = gdr_buf_str(&csv);
    assert_non_null(strstr(t, ",verdict,S_H_min_method_B,S_F_min_method_B,S_H_min_sim,"
                              "S_F_min_sim,S_H_limit,S_F_limit,safety_verdict\n"));
    /* the smallest of pinion and gear under each K_v, the limits, the verdict */
    assert_non_null(strstr(t, ",pass,1.357,1.998,1.405,2.144,1,1.4,pass\nfail,"));
    assert_non_null(strstr(t, ",fail,1.05,1.55,0.931,0.976,1,1.4,fail\nunrated,"));
    assert_non_null(strstr(t, ",,,,,,,\nbroken,"));
    assert_non_null(strstr(t, ",fail,,,,,1,1.4,fail\n"));
    gdr_buf_fini(&csv);
    cJSON *j = gdr_review_json(rows, 4, &lim);
    assert_non_null(j);
    const cJSON *c1 = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "cases"), 1);
    assert_true(cJSON_GetObjectItem(c1, "S_F_min_sim")->valuedouble == 0.976);
    assert_true(cJSON_GetObjectItem(c1, "S_F_limit")->valuedouble == 1.4);
    assert_string_equal(cJSON_GetObjectItem(c1, "safety_verdict")->valuestring, "fail");
    const cJSON *c2 = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "cases"), 2);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(c2, "S_H_min_method_B")));
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(c2, "safety_verdict")));
    cJSON_Delete(j);
    free(rows);
    /* the chapter names the file and what is wrong with it */
    char *html = render(&res, NULL);
    char want[900];
    snprintf(want, sizeof want,
             "<strong>The rating of case <span class=\"caseid\">broken</span> could not be "
             "read</strong> (its verdict fails): %s: operating.pinion_speed_rpm: missing</p>",
             broken);
    assert_has(html, want);
    assert_has(html, "(<span class=\"caseid\">fail</span>); 1 rating could not be read.</li>");
    assert_has(html, "<td class=\"num\"><a href=\"#rating-broken\">unreadable</a>" BADGE("fail"));
    free(html);
    results_fini(&res);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

/* A rating.json without "simulated": method B alone, the other columns
 * say so, and review.csv's K_v,sim columns are empty. */
static void test_method_B_only(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_reprating_XXXXXX";
    assert_non_null(mkdtemp(dir));
    static const char *const ids[] = {"pass"};
    gdr_results res;
    make_results(&res, dir, ids, 1);
    char path[600];
    snprintf(path, sizeof path, "%s/pass/rating.json", dir);
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_non_null(j);
    cJSON_ReplaceItemInObject(cJSON_GetObjectItem(j, "dynamic"), "simulated", cJSON_CreateNull());
    char *out = cJSON_Print(j);
    cJSON_Delete(j);
    write_text(path, out);
    free(out);
    char *html = render(&res, NULL);
    assert_has(html, "<var>K</var><sub>v</sub></th><td>dynamic factor</td>" CELL2(
                         "pass", "dynamic.method_B.K_v", "1.118") "<td colspan=\"2\" "
                         "rowspan=\"11\">not in rating.json</td></tr>");
    assert_has(html, "data-rating-verdict=\"method_B\"><span class=\"badge pass\">pass</span></td>"
                     "<td colspan=\"2\">—</td></tr>");
    free(html);
    gdr_review_limits lim;
    gdr_review_limits_from_json(NULL, &lim);
    gdr_review_row *rows = gdr_review_rows(&res, &lim);
    assert_non_null(rows);
    gdr_buf csv = {0};
    gdr_review_csv(rows, 1, &csv);
    assert_non_null(strstr(gdr_buf_str(&csv), ",pass,1.357,1.998,,,1,1.4,pass\n"));
    gdr_buf_fini(&csv);
    free(rows);
    results_fini(&res);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

static void test_no_rating_no_chapter(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_reprating_XXXXXX";
    assert_non_null(mkdtemp(dir));
    static const char *const ids[] = {"unrated"};
    gdr_results res;
    make_results(&res, dir, ids, 1);
    char *html = render(&res, NULL);
    assert_lacks(html, "href=\"#rating\"");
    assert_lacks(html, "<section id=\"rating\">");
    assert_lacks(html, "smallest <var>S</var>");
    free(html);
    results_fini(&res);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

/* ---- the [review] keys ----------------------------------------------- */

static const char *write_case(const char *dir, const char *extra)
{
    static char path[128];
    snprintf(path, sizeof path, "%s/case.ini", dir);
    char *base = gd_test_read_file(GD_SOURCE_DIR "/examples/one_case.ini", NULL);
    assert_non_null(base);
    char *cut = strstr(base, "[review]"); /* the example's own [review] out */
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
    assert_non_null(t);
    int n = 0;
    for (const char *p = t; *p; p++)
        n += *p == '\n';
    free(t);
    return n;
}

static void test_casefile_keys(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_reprating_XXXXXX";
    assert_non_null(mkdtemp(dir));
    gd_case_list l;
    gd_error err;
    gd_error_init(&err);
    const char *p = write_case(dir, "[review]\nsafety_contact_min = 1.25\nsafety_bending_min = 2\n");
    assert_int_equal(gd_casefile_load(p, &l, &err), GD_OK);
    assert_true(l.report.safety_contact_min == 1.25);
    assert_true(l.report.safety_bending_min == 2.0);
    assert_true(isnan(l.report.dynamic_factor_max));
    gd_case_list_fini(&l);
    p = write_case(dir, "[review]\ndynamic_factor_max = 1.5\n");
    assert_int_equal(gd_casefile_load(p, &l, &err), GD_OK);
    assert_true(isnan(l.report.safety_contact_min));
    assert_true(isnan(l.report.safety_bending_min));
    gd_case_list_fini(&l);
    static const struct {
        const char *extra, *want_fmt;
    } bad[] = {
        {"[review]\nsafety_contact_min = 0\n",
         "%s:%d: safety_contact_min = 0: must be a number in (0, 10]"},
        {"[review]\nsafety_contact_min = -1\n",
         "%s:%d: safety_contact_min = -1: must be a number in (0, 10]"},
        {"[review]\nsafety_bending_min = 10.5\n",
         "%s:%d: safety_bending_min = 10.5: must be a number in (0, 10]"},
        {"[review]\nsafety_bending_min = 1.4x\n",
         "%s:%d: safety_bending_min = 1.4x: must be a number in (0, 10]"},
        {"[review]\nsafety_bending_min = nan\n",
         "%s:%d: safety_bending_min = nan: must be a number in (0, 10]"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        p = write_case(dir, bad[i].extra);
        int line = count_lines(p); /* the bad key is the file's last line */
        gd_error_init(&err);
        assert_int_equal(gd_casefile_load(p, &l, &err), GD_ERR_INPUT);
        char want[512];
        snprintf(want, sizeof want, bad[i].want_fmt, p, line);
        assert_string_equal(err.message, want);
    }
    /* set twice */
    p = write_case(dir, "[review]\nsafety_contact_min = 1.1\nsafety_contact_min = 1.2\n");
    int line = count_lines(p);
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(p, &l, &err), GD_ERR_INPUT);
    char want[512];
    snprintf(want, sizeof want, "%s:%d: safety_contact_min is set twice in [review] (first at line %d)",
             p, line, line - 1);
    assert_string_equal(err.message, want);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

/* ---- the sweep's figures ---------------------------------------------- */

/* The sweep fixture at dir/run-up, with rating_csv as its rating.csv. */
static void make_sweep(const char *dir, const char *rating_csv)
{
    static const char *const files[] = {"sweep.csv", "orders.csv", "poincare.csv",
                                        "jumps.json", "summary.json", "params.json"};
    char sdir[600], src[1024], dst[1024];
    snprintf(sdir, sizeof sdir, "%s/run-up", dir);
    assert_int_equal(mkdir(sdir, 0777), 0);
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(src, sizeof src, "%s/%s", SWEEP_FIXTURE, files[i]);
        snprintf(dst, sizeof dst, "%s/%s", sdir, files[i]);
        copy_file(src, dst);
    }
    snprintf(dst, sizeof dst, "%s/rating.csv", sdir);
    copy_file(rating_csv, dst);
}

static unsigned be32(const unsigned char *p)
{
    return (unsigned)p[0] << 24 | (unsigned)p[1] << 16 | (unsigned)p[2] << 8 | p[3];
}

static void test_figures(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_reprating_XXXXXX";
    assert_non_null(mkdtemp(dir));
    make_sweep(dir, FIXTURE "/rating.csv");
    char sdir[600], figdir[600];
    snprintf(sdir, sizeof sdir, "%s/run-up", dir);
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    gdr_sweep s;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gdr_sweep_load(sdir, &s, &err), GD_OK);
    gdr_figure_list figs = {0};
    assert_int_equal(gdr_figures_draw_sweep(&s, figdir, "", &figs, &err), GD_OK);
    gdr_sweep_fini(&s);
    assert_int_equal(figs.count, 7); /* the sweep's five and the two of rating.csv */
    assert_string_equal(figs.items[5].name, "sweep_run-up_safety_contact");
    assert_string_equal(figs.items[6].name, "sweep_run-up_safety_bending");
    assert_string_equal(figs.items[6].case_id, "run-up");
    assert_int_equal(figs.items[6].section, GDR_SECTION_SWEEPS);
    /* the smallest S_F drawn: the pinion's 1.0938 under K_v,sim at 4500 rpm, up */
    assert_non_null(strstr(figs.items[6].caption,
                           "Smallest: 1.09 (pinion, K_v,sim, up sweep at 4500 rpm), below the "
                           "minimum."));
    assert_non_null(strstr(figs.items[6].caption, "the minimum S_F = 1.4 (commonly required"));
    for (int k = 5; k < 7; k++) {
        char path[800];
        snprintf(path, sizeof path, "%s/%s.png", figdir, figs.items[k].name);
        size_t len = 0;
        unsigned char *png = (unsigned char *)gd_test_read_file(path, &len);
        assert_non_null(png);
        assert_true(len > 20000); /* a drawn figure, not an empty frame */
        assert_memory_equal(png, "\x89PNG", 4);
        assert_int_equal(be32(png + 16), 1200);
        assert_int_equal(be32(png + 20), 700);
        free(png);
    }
    /* the data file: rating.csv's numbers, B once (10 points per wheel),
     * K_v,sim per direction (20 per wheel) */
    char path[800];
    snprintf(path, sizeof path, "%s/sweep_run-up_safety_bending.csv", figdir);
    char *data = gd_test_read_file(path, NULL);
    assert_non_null(data);
    size_t lines = 0;
    for (const char *p = data; *p; p++)
        lines += *p == '\n';
    assert_int_equal(lines, 1 + 2 * 10 + 2 * 20);
    /* %.17g of the values: 1.0938 reads "1.0938000000000001" */
    assert_non_null(strstr(data, ",4500,1.0938"));  /* pinion, K_v,sim, up */
    assert_non_null(strstr(data, ",4500,1.7797"));  /* pinion, method B */
    free(data);

    /* the sweep chapter shows them */
    gdr_results res;
    memset(&res, 0, sizeof res);
    snprintf(res.dir, sizeof res.dir, "%s", dir);
    char *html = render(&res, &figs);
    assert_has(html, "<img src=\"figures/sweep_run-up_safety_contact.png\"");
    assert_has(html, "<img src=\"figures/sweep_run-up_safety_bending.png\"");
    free(html);
    gdr_figure_list_fini(&figs);

    /* drawn for a results folder, the limit is its [review]'s */
    res.settings = cJSON_Parse("{\"review\": {\"safety_bending_min\": 1.2}}");
    assert_non_null(res.settings);
    gdr_figure_list all = {0};
    gdr_fig_ctx ctx = {.res = &res, .figdir = figdir, .input_hash = "", .list = &all};
    assert_int_equal(gdr_fig_sweeps(&ctx, &err), GD_OK);
    assert_int_equal(all.count, 7);
    assert_non_null(strstr(all.items[6].caption, "the minimum S_F = 1.2 (the case file's [review])"));
    assert_non_null(strstr(all.items[5].caption, "the minimum S_H = 1 (commonly required"));
    gdr_figure_list_fini(&all);
    cJSON_Delete(res.settings);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

static void test_bad_rating_csv(void **state)
{
    (void)state;
    static const struct {
        const char *edit_from, *edit_to, *want_fmt;
    } bad[] = {
        {"up,1,1500,", "up,1,1499,",
         "%s:3: pinion_speed_rpm 1499 is not sweep.csv's 1500 of that point"},
        {"up,1,1500,", "up,2,1500,", "%s:3: index is \"2\", expected 1 (the up rows count from 0)"},
        {"up,1,1500,1.06,", "up,1,1500,fast,", "%s:3: K_v_method_B is not a finite number: \"fast\""},
        {"direction,index,", "dir,index,", "%s:1: the header is not \"direction,index,..."},
    };
    char *good = gd_test_read_file(FIXTURE "/rating.csv", NULL);
    assert_non_null(good);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char dir[] = "/tmp/gd_reprating_XXXXXX";
        assert_non_null(mkdtemp(dir));
        char *at = strstr(good, bad[i].edit_from);
        assert_non_null(at);
        char edited[8192], csv[600];
        snprintf(edited, sizeof edited, "%.*s%s%s", (int)(at - good), good, bad[i].edit_to,
                 at + strlen(bad[i].edit_from));
        snprintf(csv, sizeof csv, "%s/edited.csv", dir);
        write_text(csv, edited);
        make_sweep(dir, csv);
        char sdir[600], figdir[600], rpath[700];
        snprintf(sdir, sizeof sdir, "%s/run-up", dir);
        snprintf(figdir, sizeof figdir, "%s/figures", dir);
        snprintf(rpath, sizeof rpath, "%s/rating.csv", sdir);
        gdr_sweep s;
        gd_error err;
        gd_error_init(&err);
        assert_int_equal(gdr_sweep_load(sdir, &s, &err), GD_OK);
        gdr_figure_list figs = {0};
        assert_int_equal(gdr_figures_draw_sweep(&s, figdir, "", &figs, &err), GD_ERR_INPUT);
        gdr_sweep_fini(&s);
        gdr_figure_list_fini(&figs);
        char want[900];
        snprintf(want, sizeof want, bad[i].want_fmt, rpath);
        size_t n = strlen(want);
        if (n > 3 && strcmp(want + n - 3, "...") == 0) /* only the start */
            assert_memory_equal(err.message, want, n - 3);
        else
            assert_string_equal(err.message, want);
        assert_int_equal(gd_test_remove_dir(dir), 0);
    }
    free(good);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chapter),
        cmocka_unit_test(test_review_columns),
        cmocka_unit_test(test_method_B_only),
        cmocka_unit_test(test_no_rating_no_chapter),
        cmocka_unit_test(test_casefile_keys),
        cmocka_unit_test(test_figures),
        cmocka_unit_test(test_bad_rating_csv),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    gdr_plot_release_caches();
    return rc;
}
