/* test_report_montecarlo.c — the tolerance-study chapter of the report
 * (render/report/gdr_report_montecarlo.c), its figures
 * (render/figures/gdr_fig_montecarlo.c) and the folder reader
 * (render/figures/gdr_mc_results.c) on a fixture this test writes: a
 * folder "tolerances" with 200 samples of three drawn inputs (file order
 * pair.backlash_um, stiffness.mean_N_per_m, damping.mesh_ratio) whose
 * outputs follow a closed form of the inputs, and a hand-written
 * statistics.json (the report prints it; it computes none of it):
 *   - the reader gives back the files' numbers exactly, and a header that
 *     does not name statistics.json's inputs in order, a number that does
 *     not parse and a quantile without its interval are one-line errors
 *     naming file and line or key, word for word;
 *   - the Freedman–Diaconis bin count on data with a known IQR, the sqrt(n)
 *     fallback when the IQR is 0, one bin for equal values;
 *   - the five figures are listed and written (PNG 1200 px wide, more
 *     than 20 kB); the histogram's CSV counts all 200 samples and the
 *     CDF ends at 1; the scatter is drawn against the most influential
 *     input (stiffness.mean_N_per_m, |rho| 0.912) in its unit;
 *   - the chapter holds the numbers as formatted: "p = 8.5 % (5.4–13.2 %,
 *     95 %)" for contact loss, the 99 % quantile of the dynamic factor with
 *     its interval, delta in µm, the inputs table, the ranking stiffness
 *     (+0.912), damping (−0.371), backlash (+0.054) in that order, the
 *     boxes amber where samples exceed a limit;
 *   - a sample that did not solve (NaN outputs) is left out of the figures
 *     (199 counted) and named in the chapter; a limit no sample exceeds
 *     gets a green box "0 %" with its interval "0–1.9 %", counted among
 *     the file's "samples" (199, those that solved);
 *   - a results folder without a statistics.json folder has no chapter and
 *     no navigation entry.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, strdup */

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "gdr_fig_montecarlo.h"
#include "gdr_mc_results.h"
#include "gdr_plot.h"
#include "gdr_report.h"
#include "mc_fixture.h"

static void assert_has(const char *text, const char *what)
{
    if (strstr(text, what) == NULL)
        fail_msg("missing: %s", what);
}

static char *make_dir(void)
{
    char tmpl[] = "/tmp/gd_repmc_XXXXXX";
    assert_non_null(mkdtemp(tmpl));
    char *d = strdup(tmpl);
    assert_non_null(d);
    return d;
}

/* ---- the reader ----------------------------------------------------- */

static void test_reader(void **state)
{
    (void)state;
    char *dir = make_dir(), mdir[600];
    write_fixture(dir, "tolerances", mdir, sizeof mdir);
    gdr_mc *m = malloc(sizeof *m);
    assert_non_null(m);
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gdr_mc_load(mdir, m, &err), GD_OK);
    assert_string_equal(m->name, "tolerances");
    assert_int_equal(m->samples, 200);
    assert_int_equal(m->rows, ROWS);
    assert_int_equal(m->n_inputs, 3);
    assert_string_equal(m->inputs[2].key, "damping.mesh_ratio");
    assert_string_equal(m->inputs[2].distribution, "truncnormal");
    assert_int_equal(m->inputs[2].n_parameters, 4);
    assert_true(m->inputs[2].parameters[3] == 0.1);
    assert_true(m->out[GDR_MC_DYNAMIC_FACTOR].present);
    assert_false(m->out[GDR_MC_DELTA_RMS].present); /* statistics.json leaves it out */
    assert_true(m->out[GDR_MC_DYNAMIC_FACTOR].q[4].value == 1.5633);
    assert_true(m->out[GDR_MC_DELTA_P2P].q[4].ci_lo == 6.1648e-06);
    assert_true(isnan(m->out[GDR_MC_DELTA_P2P].q[4].ci_hi)); /* null */
    assert_int_equal(m->n_probabilities, 3);
    assert_string_equal(m->probabilities[1].key, "review.dynamic_factor_max");
    assert_true(m->probabilities[1].count == 3.0 && m->probabilities[1].ci_hi == 0.0432);
    assert_true(m->probabilities[1].samples == 200.0 && m->probabilities[1].limit == 1.5);
    assert_true(isnan(m->probabilities[0].samples) && isnan(m->probabilities[0].limit));
    assert_true(isnan(m->probabilities[2].limit)); /* a boolean limit: not a number */
    assert_true(m->failed == 0.0);
    assert_true(m->out[GDR_MC_DYNAMIC_FACTOR].count == 200.0);
    assert_true(isnan(m->out[GDR_MC_F_N_MAX].count));
    assert_true(m->rho[2][GDR_MC_DYNAMIC_FACTOR] == -0.371);
    assert_true(isnan(m->rho[0][GDR_MC_BACKSIDE]));
    assert_int_equal(gdr_mc_most_influential(m, GDR_MC_DYNAMIC_FACTOR), 1);
    /* the rows bit for bit */
    for (size_t i = 0; i < ROWS; i += 37) {
        double in[3], o[6];
        row_values(i, in, o);
        for (size_t k = 0; k < 3; ++k)
            assert_true(m->input_value[i * 3 + k] == in[k]);
        for (size_t k = 0; k < 6; ++k)
            assert_true(m->output_value[i * GDR_MC_OUTPUTS + k] == o[k]);
    }
    gdr_mc_fini(m);
    assert_string_equal(gdr_mc_key_unit("pair.backlash_um", NULL), "µm");
    size_t stem = 0;
    assert_string_equal(gdr_mc_key_unit("stiffness.mean_N_per_m", &stem), "N/m");
    assert_int_equal(stem, strlen("stiffness.mean"));
    assert_string_equal(gdr_mc_key_unit("damping.mesh_ratio", NULL), "");

    /* the folders a results folder holds */
    char other[700];
    snprintf(other, sizeof other, "%s/a-sweep", dir);
    assert_int_equal(mkdir(other, 0777), 0);
    gdr_mc_names names;
    assert_int_equal(gdr_mc_find(dir, &names, &err), GD_OK);
    assert_int_equal(names.count, 1);
    assert_string_equal(names.names[0], "tolerances");
    gdr_mc_names_fini(&names);

    /* errors, word for word */
    char path[1024], want[2048];
    snprintf(path, sizeof path, "%s/samples.csv", mdir);
    write_text(path, "sample,damping.mesh_ratio\n0,1\n");
    gd_error_init(&err);
    assert_int_equal(gdr_mc_load(mdir, m, &err), GD_ERR_INPUT);
    snprintf(want, sizeof want, "%s:1: the header is not \"" HEADER "\" (statistics.json's "
                                "inputs in order)", path);
    assert_string_equal(err.message, want);
    write_text(path, HEADER "\n0,100,5e8,0.05,1.3,1300,2e-6,4e-6,0,0,period-1\n"
                            "1,x,5e8,0.05,1.3,1300,2e-6,4e-6,0,0,period-1\n");
    gd_error_init(&err);
    assert_int_equal(gdr_mc_load(mdir, m, &err), GD_ERR_INPUT);
    snprintf(want, sizeof want, "%s:3: pair.backlash_um is not a finite number: \"x\"", path);
    assert_string_equal(err.message, want);
    /* an unsolved sample reads as NaN; rows must rise */
    write_text(path, HEADER "\n0,100,5e8,0.05,nan,,,,,,\n0,100,5e8,0.05,1,1,1,1,0,0,period-1\n");
    gd_error_init(&err);
    assert_int_equal(gdr_mc_load(mdir, m, &err), GD_ERR_INPUT);
    snprintf(want, sizeof want, "%s:3: sample 0 is not a whole number above the row before's",
             path);
    assert_string_equal(err.message, want);
    snprintf(path, sizeof path, "%s/statistics.json", mdir);
    char *broken = strdup(statistics_json);
    assert_non_null(broken);
    char *ci = strstr(broken, "\"ci\": [1.1103, 1.1487]");
    assert_non_null(ci);
    memcpy(ci, "\"cj\"", 4);
    write_text(path, broken);
    free(broken);
    gd_error_init(&err);
    assert_int_equal(gdr_mc_load(mdir, m, &err), GD_ERR_INPUT);
    snprintf(want, sizeof want, "%s: key \"outputs.dynamic_factor.quantiles.1.ci\": not [lo, hi] "
                                "with lo <= hi", path);
    assert_string_equal(err.message, want);
    gdr_mc_fini(m);
    free(m);
    gd_test_remove_dir(dir);
    free(dir);
}

static void test_bins(void **state)
{
    (void)state;
    double v[100];
    /* 0..99 reversed: IQR 74.25 - 24.75 = 49.5, width 99 / 100^(1/3) = 21.3,
     * range 99: ceil(4.64) = 5 bins */
    for (int i = 0; i < 100; ++i)
        v[i] = 99.0 - i;
    assert_int_equal(gdr_mc_histogram_bins(v, 100), 5);
    /* 90 zeros and 10 ones: IQR 0, sqrt(100) = 10 bins */
    for (int i = 0; i < 100; ++i)
        v[i] = i < 90 ? 0.0 : 1.0;
    assert_int_equal(gdr_mc_histogram_bins(v, 100), 10);
    for (int i = 0; i < 100; ++i)
        v[i] = 2.5;
    assert_int_equal(gdr_mc_histogram_bins(v, 100), 1);
    /* 1000 values: the cap */
    double *w = malloc(1000 * sizeof *w);
    assert_non_null(w);
    for (int i = 0; i < 1000; ++i)
        w[i] = i == 999 ? 1e9 : (double)i;
    assert_int_equal(gdr_mc_histogram_bins(w, 1000), GDR_MC_BINS_MAX);
    free(w);
}

/* ---- the figures ---------------------------------------------------- */

static const gdr_mc_limits limits = {1.5, 0};

/* The PNG's width and height from its IHDR chunk; its size in bytes. */
static size_t png_size(const char *path, unsigned *w, unsigned *h)
{
    size_t len = 0;
    unsigned char *p = (unsigned char *)gd_test_read_file(path, &len);
    assert_non_null(p);
    assert_true(len > 24 && memcmp(p + 1, "PNG", 3) == 0);
    *w = (unsigned)p[16] << 24 | (unsigned)p[17] << 16 | (unsigned)p[18] << 8 | p[19];
    *h = (unsigned)p[20] << 24 | (unsigned)p[21] << 16 | (unsigned)p[22] << 8 | p[23];
    free(p);
    return len;
}

static void draw_figures(const char *dir, const char *mdir, gdr_figure_list *figs)
{
    gdr_mc *m = malloc(sizeof *m);
    assert_non_null(m);
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gdr_mc_load(mdir, m, &err), GD_OK);
    char figdir[600];
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    if (gdr_figures_draw_montecarlo(m, &limits, figdir, "", figs, &err) != GD_OK)
        fail_msg("%s", err.message);
    gdr_mc_fini(m);
    free(m);
}

static void test_figures(void **state)
{
    (void)state;
    char *dir = make_dir(), mdir[600];
    write_fixture(dir, "tolerances", mdir, sizeof mdir);
    gdr_figure_list figs = {0};
    draw_figures(dir, mdir, &figs);
    static const char *const names[] = {"mc_tolerances_df", "mc_tolerances_fn",
                                        "mc_tolerances_p2p", "mc_tolerances_loss",
                                        "mc_tolerances_scatter"};
    assert_int_equal(figs.count, 5);
    for (size_t i = 0; i < 5; ++i) {
        assert_string_equal(figs.items[i].name, names[i]);
        assert_int_equal(figs.items[i].section, GDR_SECTION_MONTECARLO);
        assert_string_equal(figs.items[i].case_id, "tolerances");
        char path[1024];
        snprintf(path, sizeof path, "%s/figures/%s.png", dir, names[i]);
        unsigned w = 0, h = 0;
        size_t bytes = png_size(path, &w, &h);
        assert_int_equal(w, 1200);
        assert_int_equal(h, i < 4 ? 560 : 640);
        if (bytes < 20000)
            fail_msg("%s: %zu bytes, an empty figure?", path, bytes);
    }
    assert_has(figs.items[0].caption, "(9 equal bins from the smallest to the largest sample, "
                                      "Freedman–Diaconis rule: width 2 IQR/n^(1/3))");
    assert_has(figs.items[3].caption, "(15 equal bins from the smallest to the largest sample, "
                                      "sqrt(n) rule: the interquartile range is 0)");
    assert_has(figs.items[0].caption, "Dashed: the [review] limit 1.5.");
    assert_has(figs.items[3].caption, "no contact loss allowed");
    assert_has(figs.items[4].caption, "against stiffness.mean_N_per_m (N/m)");
    assert_has(figs.items[4].caption, "rho = 0.912");

    /* the dynamic factor's histogram counts every sample; the CDF ends at 1 */
    char path[1024];
    snprintf(path, sizeof path, "%s/figures/mc_tolerances_df.csv", dir);
    char *csv = gd_test_read_file(path, NULL);
    assert_non_null(csv);
    double total = 0.0, last_cdf = -1.0, cdf_points = 0;
    for (char *line = strtok(csv, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        if (strncmp(line, "panel,", 6) == 0)
            continue; /* the header */
        int panel = atoi(line); /* 1: the histogram, 2: the CDF (one series each) */
        const char *y = strrchr(line, ',');
        assert_non_null(y);
        if (panel == 1)
            total += strtod(y + 1, NULL);
        if (panel == 2) {
            last_cdf = strtod(y + 1, NULL);
            cdf_points++;
        }
    }
    free(csv);
    assert_true(total == ROWS);
    assert_true(last_cdf == 1.0);
    assert_true(cdf_points == ROWS + 1);
    gdr_figure_list_fini(&figs);
    gd_test_remove_dir(dir);
    free(dir);
}

/* ---- the chapter ---------------------------------------------------- */

/* index.html of a results folder at dir with no cases; with_mc puts the
 * fixture at dir/tolerances (then patch(its path) when not NULL) and its
 * figures in dir/figures (into *figs_out when not NULL, else freed). */
static char *render_patched(const char *dir, bool with_mc, void (*patch)(const char *mdir),
                            gdr_figure_list *figs_out)
{
    gdr_figure_list figs = {0};
    char mdir[600];
    if (with_mc) {
        write_fixture(dir, "tolerances", mdir, sizeof mdir);
        if (patch != NULL)
            patch(mdir);
        draw_figures(dir, mdir, &figs);
    }
    gdr_results res;
    memset(&res, 0, sizeof res);
    snprintf(res.dir, sizeof res.dir, "%s", dir);
    res.settings = cJSON_Parse("{\"review\": {\"dynamic_factor_max\": 1.5, "
                               "\"contact_loss_allowed\": false}}");
    assert_non_null(res.settings);
    gdr_buf html = {0};
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gdr_report_render(&res, &figs, NULL, &html, &err), GD_OK);
    cJSON_Delete(res.settings);
    if (figs_out != NULL)
        *figs_out = figs;
    else
        gdr_figure_list_fini(&figs);
    char *out = strdup(gdr_buf_str(&html));
    gdr_buf_fini(&html);
    assert_non_null(out);
    return out;
}

static char *render(const char *dir, bool with_mc)
{
    return render_patched(dir, with_mc, NULL, NULL);
}

#define SRC(key, scale) \
    "<td class=\"num\" data-mc=\"tolerances\" data-mc-file=\"statistics.json\" data-key=\"" key \
    "\" data-scale=\"" scale "\">"

static void test_chapter(void **state)
{
    (void)state;
    char *dir = make_dir();
    char *html = render(dir, true);
    assert_has(html, "<li><a href=\"#montecarlo\">Tolerance study</a></li>");
    assert_has(html, "<section id=\"montecarlo\">");
    assert_has(html, "<section class=\"montecarlo\" id=\"mc-tolerances\">");
    assert_has(html, "<p>200 samples of the base case, drawn by Latin hypercube");
    assert_has(html, ", seed 1: the same seed draws the same samples.");
    /* probabilities as "p = 1.2 % (0.9–1.6 %, 95 %)" */
    assert_has(html, "<li>Probability of contact loss (the teeth separate): 17 of 200 samples, "
                     "<span class=\"nw\">p = 8.5&#8239;% (5.4–13.2&#8239;%, 95&#8239;%)</span>."
                     "</li>");
    assert_has(html, "<li>Probability of dynamic factor above the [review] limit 1.5: 3 of 200 "
                     "samples, <span class=\"nw\">p = 1.5&#8239;% (0.5–4.3&#8239;%, "
                     "95&#8239;%)</span>.</li>");
    assert_has(html, "<div class=\"box v-trend\"><span class=\"n\">1.5&#8239;%</span>dynamic "
                     "factor above the [review] limit 1.5: 3 of 200 samples</div>");
    assert_has(html, "The dynamic factor exceeded by 1&#8239;% of the builds (its 99&#8239;% "
                     "quantile): <strong>1.563</strong> (1.541–1.590, 95&#8239;%); the median "
                     "build: 1.350.");
    /* the inputs table */
    assert_has(html, "<tr><td><code>pair.backlash_um</code></td><td>µm</td><td>normal</td>"
                     "<td>mean 100, SD 10</td></tr>");
    assert_has(html, "<tr><td><code>stiffness.mean_N_per_m</code></td><td>N/m</td><td>uniform"
                     "</td><td>from 4.5&#8202;×&#8202;10<sup>8</sup> to "
                     "5.5&#8202;×&#8202;10<sup>8</sup></td></tr>");
    assert_has(html, "<tr><td><code>damping.mesh_ratio</code></td><td>—</td><td>truncnormal"
                     "</td><td>mean 0.05, SD 0.01, cut to 0.02–0.1</td></tr>");
    /* the outputs table: values with their intervals, delta in µm, shares in % */
    assert_has(html, SRC("outputs.dynamic_factor.mean", "1") "1.350</td>");
    assert_has(html, SRC("outputs.dynamic_factor.quantiles.99.value", "1")
                     "1.563<br><small class=\"ci\">1.541–1.590</small></td>");
    assert_has(html, SRC("outputs.delta_p2p_m.mean", "1e+06") "5.401</td>");
    assert_has(html, SRC("outputs.delta_p2p_m.quantiles.99.value", "1e+06")
                     "6.253<br><small class=\"ci\">≥ 6.165</small></td>");
    assert_has(html, SRC("outputs.contact_loss_time_fraction.quantiles.95.value", "100")
                     "2.560<br><small class=\"ci\">1.790–3.510</small></td>");
    assert_null(strstr(html, "outputs.delta_rms_m")); /* not in statistics.json: no row */
    /* the ranking: by |rho| with the dynamic factor, with its sign */
    const char *r1 = strstr(html, "<tr><td class=\"num\">1</td><td><code>stiffness.mean_N_per_m");
    const char *r2 = strstr(html, "<tr><td class=\"num\">2</td><td><code>damping.mesh_ratio");
    const char *r3 = strstr(html, "<tr><td class=\"num\">3</td><td><code>pair.backlash_um");
    assert_non_null(r1);
    assert_non_null(r2);
    assert_non_null(r3);
    assert_true(r1 < r2 && r2 < r3);
    assert_has(r2, "data-key=\"rank_correlations.damping.mesh_ratio.dynamic_factor\">−0.371"
                   "</td>");
    assert_has(r1, "data-key=\"rank_correlations.stiffness.mean_N_per_m.dynamic_factor\">"
                   "+0.912</td>");
    assert_has(html, "The input that moves the dynamic factor most: <code>stiffness.mean_N_per_m"
                     "</code> (ρ = +0.912).");
    /* the figures, in the chapter */
    assert_has(html, "<img src=\"figures/mc_tolerances_df.png\"");
    assert_has(html, "<img src=\"figures/mc_tolerances_scatter.png\"");
    free(html);
    gd_test_remove_dir(dir);
    free(dir);
}

/* Sample 5 did not solve (its outputs "nan" and empty), and no sample
 * exceeds the dynamic factor's limit. */
static void unsolved_and_none(const char *mdir)
{
    char path[700];
    snprintf(path, sizeof path, "%s/samples.csv", mdir);
    char *csv = gd_test_read_file(path, NULL);
    assert_non_null(csv);
    char *row = strstr(csv, "\n5,");
    assert_non_null(row);
    char *end = strchr(row + 1, '\n');
    assert_non_null(end);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fprintf(fp, "%.*s\n5,100,500000000,0.05,nan,nan,,,,,%s", (int)(row - csv), csv, end);
    assert_int_equal(fclose(fp), 0);
    free(csv);
    snprintf(path, sizeof path, "%s/statistics.json", mdir);
    char *js = gd_test_read_file(path, NULL);
    assert_non_null(js);
    const char *from = "\"review.dynamic_factor_max\": {\"count\": 3, \"samples\": 200, "
                       "\"p\": 0.015, \"ci\": [0.0051, 0.0432], \"limit\": 1.5}";
    char *at = strstr(js, from);
    assert_non_null(at);
    fp = fopen(path, "wb");
    assert_non_null(fp);
    fprintf(fp, "%.*s\"review.dynamic_factor_max\": {\"count\": 0, \"samples\": 199, \"p\": 0, "
                "\"ci\": [0, 0.0189], \"limit\": 1.5}%s", (int)(at - js), js, at + strlen(from));
    assert_int_equal(fclose(fp), 0);
    free(js);
}

static void test_unsolved_and_none(void **state)
{
    (void)state;
    char *dir = make_dir();
    gdr_figure_list figs = {0};
    char *html = render_patched(dir, true, unsolved_and_none, &figs);
    assert_has(html, " <strong>1 of 200 samples did not solve</strong> (no numbers in "
                     "samples.csv).");
    assert_has(html, "<div class=\"box v-ok\"><span class=\"n\">0&#8239;%</span>dynamic "
                     "factor above the [review] limit 1.5: 0 of 199 samples</div>");
    assert_has(html, "<div class=\"box v-trend\"><span class=\"n\">8.5&#8239;%</span>contact "
                     "loss (the teeth separate): 17 of 200 samples</div>");
    assert_has(html, "limit 1.5: 0 of 199 samples, <span class=\"nw\">p = 0&#8239;% "
                     "(0–1.9&#8239;%, 95&#8239;%)</span>.</li>");
    /* the figures leave the sample out and say so */
    assert_int_equal(figs.count, 5);
    assert_has(figs.items[0].caption, "The dynamic factor of the 199 solved samples");
    assert_has(figs.items[0].caption, "1 of 200 samples did not solve and are left out.");
    assert_has(figs.items[4].caption, "each of the 199 solved samples");
    char path[700];
    snprintf(path, sizeof path, "%s/figures/mc_tolerances_df.csv", dir);
    char *csv = gd_test_read_file(path, NULL);
    assert_non_null(csv);
    double total = 0.0;
    for (char *line = strtok(csv, "\n"); line != NULL; line = strtok(NULL, "\n"))
        if (atoi(line) == 1)
            total += strtod(strrchr(line, ',') + 1, NULL);
    free(csv);
    assert_true(total == ROWS - 1);
    gdr_figure_list_fini(&figs);
    free(html);
    gd_test_remove_dir(dir);
    free(dir);
}

static void test_no_chapter(void **state)
{
    (void)state;
    char *dir = make_dir();
    char sub[600];
    snprintf(sub, sizeof sub, "%s/not-a-study", dir); /* a folder without statistics.json */
    assert_int_equal(mkdir(sub, 0777), 0);
    char *html = render(dir, false);
    assert_null(strstr(html, "id=\"montecarlo\""));
    assert_null(strstr(html, "#montecarlo"));
    assert_null(strstr(html, "data-mc"));
    free(html);
    gd_test_remove_dir(dir);
    free(dir);
}

static int teardown(void **state)
{
    (void)state;
    gdr_plot_release_caches();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reader),
        cmocka_unit_test(test_bins),
        cmocka_unit_test(test_figures),
        cmocka_unit_test(test_chapter),
        cmocka_unit_test(test_unsolved_and_none),
        cmocka_unit_test(test_no_chapter),
    };
    return cmocka_run_group_tests(tests, NULL, teardown);
}
