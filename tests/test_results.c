/* test_results.c — the results-folder loader (render/gdr_results.c) on a
 * folder written by the built geardyn (figures_results.h):
 *   - every statistic of summary.json is reproduced bit for bit by
 *     the running summary of response.csv's rows from the loader's first
 *     steady row and the model resolved from case.ini by the test (this
 *     holds only if response.csv round-trips, the steady window starts at
 *     the same row and the model is the one solved), and the rows the
 *     loader keeps (the tail) are the file's last rows, bit for bit;
 *   - the case info read from params.json and derived.json equals the
 *     resolved model's (ids, torque, dt, mesh period, geometry) bit for bit;
 *   - the parsed summary equals summary.json read independently;
 *   - spectrum.csv's order-1 bin equals summary.json's order-1 harmonic, and
 *     derived.json's eigenvalues equal modes.json's natural frequencies;
 *   - a missing or malformed file fails with a message naming it, and
 *     leaves the struct empty;
 *   - a case that provenance.json marks "written": false (it
 *     failed, the study went on) loads as failed, its folder holding only
 *     derived.json (with "params"): beta = 10 deg, T_p = 200 N m, nothing
 *     read (0 rows, no summary, spectrum or modes), provenance's "error"
 *     as the message (a default one when there is none), failed_count 1;
 *     the same folder without that mark is an error naming the case's
 *     params.json; no folder at all is an error naming derived.json.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "figures_results.h"
#include "gdr_results.h"

static char dir[512];

static int setup(void **state)
{
    (void)state;
    return figures_make_results(dir, sizeof dir, "results");
}

static int teardown(void **state)
{
    (void)state;
    gd_test_remove_dir(dir);
    return 0;
}

static cJSON *read_json(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    cJSON *j = cJSON_Parse(buf);
    assert_non_null(j);
    return j;
}

/* Reads response.csv: every row from c's first steady row into a running
 * summary (*out), the rows c holds compared with the file's, bit for bit. */
static void recompute_from_csv(const char *path, const gd_model *m, const gdr_case_results *c,
                               gd_summary *out)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    gd_summary_acc acc;
    gd_summary_acc_init(&acc, m);
    size_t i = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        double v[1 + GD_SIGNAL_COUNT];
        char *p = line;
        for (int k = 0; k <= GD_SIGNAL_COUNT; k++) {
            char *end = NULL;
            v[k] = strtod(p, &end);
            assert_true(end != p);
            p = end + 1;
        }
        if (i >= c->response_steady_begin)
            gd_summary_acc_add(&acc, v + 1);
        if (i >= c->response_first) {
            const size_t j = i - c->response_first;
            assert_true(j < c->response.rows);
            assert_true(c->response.t_s[j] == v[0]);
            for (int k = 0; k < GD_SIGNAL_COUNT; k++)
                assert_true(c->response.signal[k][j] == v[1 + k]);
        }
        i++;
    }
    fclose(f);
    assert_int_equal(i, c->response_rows);
    assert_int_equal(c->response_first + c->response.rows, c->response_rows);
    gd_summary_acc_finish(&acc, m, out);
}

static void test_load_reproduces_summary(void **state)
{
    (void)state;
    gd_error err = {0};
    gdr_results res = {0};
    assert_int_equal(gdr_results_load(dir, &res, &err), GD_OK);
    assert_int_equal(res.count, 6);
    static const char *const ids[6] = {"helix-10",   "helix-18",   "helix-25",
                                       "torque-100", "torque-200", "torque-300"};
    size_t nm = 0;
    gd_model *models = figures_models(dir, &nm);
    assert_non_null(models);
    assert_int_equal(nm, 6);
    for (size_t i = 0; i < 6; ++i) {
        const gdr_case_results *c = &res.cases[i];
        const gd_model *m = &models[i];
        assert_string_equal(c->info.id, ids[i]);
        assert_string_equal(c->info.study, m->spec.study);
        assert_ptr_equal(gdr_results_find(&res, ids[i]), c);
        /* the info is the resolved model's, to the bit */
        assert_true(c->info.pinion_torque_N_m == m->spec.pinion_torque_N_m);
        assert_true(c->info.helix_angle_rad == m->spec.teeth.helix_angle_rad);
        assert_true(c->info.dt_s == m->dt_s);
        assert_true(c->info.mesh_period_s == m->mesh_period_s);
        assert_true(c->info.pinion.mass_kg == m->pinion.mass_kg);
        assert_true(c->info.geometry.transverse_contact_ratio ==
                    m->geometry.transverse_contact_ratio);
        assert_true(c->info.stiffness.mean_N_per_m == m->stiffness.mean_N_per_m);
        /* rows: n_steps / stride + 1 (t = 0 to t_end). */
        assert_int_equal(c->response_rows, m->n_steps / (size_t)m->output_stride + 1);
        gd_assert_rel(c->response.t_s[c->response.rows - 1], c->info.t_end_s, 1e-12);

        /* The loader keeps only the tail (gdr_results.h): the summary again
         * from response.csv read here, from the loader's first steady row
         * (the running summary gives gd_summary_compute's bits), and the
         * kept rows equal to the file's. */
        gd_summary again;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s/response.csv", dir, ids[i]);
        recompute_from_csv(path, m, c, &again);
        snprintf(path, sizeof path, "%s/%s/summary.json", dir, ids[i]);
        cJSON *j = read_json(path);
        const cJSON *steady = cJSON_GetObjectItem(j, "steady");
        for (int s = 0; s < GD_SIGNAL_COUNT; ++s) {
            const cJSON *o = cJSON_GetObjectItem(steady, gd_signal_name((gd_signal)s));
            static const char *const keys[5] = {"mean", "rms", "p2p", "min", "max"};
            const double loaded[5] = {c->summary.steady[s].mean, c->summary.steady[s].rms,
                                      c->summary.steady[s].p2p, c->summary.steady[s].min,
                                      c->summary.steady[s].max};
            const double recomputed[5] = {again.steady[s].mean, again.steady[s].rms,
                                          again.steady[s].p2p, again.steady[s].min,
                                          again.steady[s].max};
            for (int k = 0; k < 5; ++k) {
                double file = cJSON_GetObjectItem(o, keys[k])->valuedouble;
                /* Exact: %.17g and strtod round-trip doubles. */
                assert_true(loaded[k] == file);
                if (recomputed[k] != file) {
                    fprintf(stderr, "%s %s.%s: recomputed %.17g, file %.17g\n", ids[i],
                            gd_signal_name((gd_signal)s), keys[k], recomputed[k], file);
                    fail();
                }
            }
        }
        const cJSON *contact = cJSON_GetObjectItem(j, "contact");
        assert_true(again.loss_fraction ==
                    cJSON_GetObjectItem(contact, "loss_fraction")->valuedouble);
        assert_true(again.backside_fraction ==
                    cJSON_GetObjectItem(contact, "backside_fraction")->valuedouble);
        assert_true(again.dynamic_factor ==
                    cJSON_GetObjectItem(j, "dynamic_factor")->valuedouble);
        assert_true(c->summary.mesh_frequency_Hz ==
                    cJSON_GetObjectItem(j, "mesh_frequency_Hz")->valuedouble);
        /* 300 rpm, 28 teeth: 140 Hz. */
        gd_assert_rel(c->summary.mesh_frequency_Hz, 140.0, 1e-12);
        assert_int_equal(c->summary.steady_rows, again.steady_rows);

        /* spectrum.csv: N/2 + 1 bins of the N-row window; the bin at order 1
         * holds the order-1 harmonic of summary.json (the same DFT bin; the
         * tolerance covers printing through two formats). */
        const cJSON *h = cJSON_GetObjectItem(j, "harmonics");
        size_t N = (size_t)cJSON_GetObjectItem(h, "rows")->valuedouble;
        size_t P = (size_t)cJSON_GetObjectItem(h, "mesh_periods")->valuedouble;
        assert_int_equal(c->spectrum_bins, N / 2 + 1);
        gd_assert_rel(c->spectrum_order[P], 1.0, 1e-12);
        double a1 = cJSON_GetArrayItem(
                        cJSON_GetObjectItem(
                            cJSON_GetObjectItem(cJSON_GetObjectItem(h, "signals"), "F_z_N"),
                            "amplitude"),
                        0)
                        ->valuedouble;
        gd_assert_rel(c->spectrum[GD_SIG_F_Z][P], a1, 1e-9);
        cJSON_Delete(j);

        /* derived.json's eigenvalues are modes.json's natural frequencies. */
        const cJSON *nat = cJSON_GetObjectItem(cJSON_GetObjectItem(c->modes_json, "campbell"),
                                               "natural_frequencies_Hz");
        assert_int_equal(cJSON_GetArraySize(nat), GD_DOF - 1);
        assert_true(c->info.derived.modes_ok);
        for (int k = 1; k < GD_DOF; ++k)
            gd_assert_rel(sqrt(c->info.derived.omega2_per_s2[k]) / (2.0 * 3.14159265358979323846),
                          cJSON_GetArrayItem(nat, k - 1)->valuedouble, 1e-12);
    }
    figures_models_free(models, nm);
    /* Optional files absent here. */
    assert_null(res.provenance);
    assert_null(res.audit);
    assert_null(res.sensitivity);
    assert_null(gdr_results_find(&res, "nope"));
    gdr_results_fini(&res);
    gdr_results_fini(&res); /* safe twice */
}

static void expect_failure(gd_status want, const char *needle)
{
    gd_error err = {0};
    gdr_results res;
    memset(&res, 0xab, sizeof res); /* load must not read it */
    assert_int_equal(gdr_results_load(dir, &res, &err), want);
    if (strstr(err.message, needle) == NULL) {
        fprintf(stderr, "message \"%s\" does not name \"%s\"\n", err.message, needle);
        fail();
    }
    assert_int_equal(res.count, 0);
    assert_null(res.cases);
}

static void test_missing_file_is_named(void **state)
{
    (void)state;
    char a[1024], b[1100];
    static const char *const files[6] = {"params.json", "response.csv", "summary.json",
                                         "spectrum.csv", "modes.json", "derived.json"};
    for (int i = 0; i < 6; ++i) {
        snprintf(a, sizeof a, "%s/torque-200/%s", dir, files[i]);
        snprintf(b, sizeof b, "%s.hidden", a);
        assert_int_equal(rename(a, b), 0);
        char needle[128];
        snprintf(needle, sizeof needle, "torque-200/%s", files[i]);
        expect_failure(GD_ERR_IO, needle);
        assert_int_equal(rename(b, a), 0);
    }
    snprintf(a, sizeof a, "%s/cases.json", dir);
    snprintf(b, sizeof b, "%s.hidden", a);
    assert_int_equal(rename(a, b), 0);
    expect_failure(GD_ERR_IO, "cases.json");
    assert_int_equal(rename(b, a), 0);
}

static void test_malformed_file_is_named(void **state)
{
    (void)state;
    char a[1024], b[1100];
    snprintf(a, sizeof a, "%s/helix-18/response.csv", dir);
    snprintf(b, sizeof b, "%s.hidden", a);
    assert_int_equal(rename(a, b), 0);
    FILE *f = fopen(a, "wb");
    assert_non_null(f);
    fputs("t_s,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,theta_g_rad,delta_m,k_N_per_m,F_n_N,"
          "F_y_N,F_z_N\n0,1,2,3,4,5,6,7,8,9,10,11\n1e-5,1,2,oops\n",
          f);
    fclose(f);
    expect_failure(GD_ERR_INPUT, "helix-18/response.csv:3");
    assert_int_equal(rename(b, a), 0);

    snprintf(a, sizeof a, "%s/helix-25/summary.json", dir);
    snprintf(b, sizeof b, "%s.hidden", a);
    assert_int_equal(rename(a, b), 0);
    f = fopen(a, "wb");
    assert_non_null(f);
    fputs("{\"case\": \"helix-25\", \"steady\": {", f);
    fclose(f);
    expect_failure(GD_ERR_INPUT, "helix-25/summary.json: not valid JSON");
    assert_int_equal(rename(b, a), 0);

    /* Everything back: loads again. */
    gd_error err = {0};
    gdr_results res = {0};
    assert_int_equal(gdr_results_load(dir, &res, &err), GD_OK);
    gdr_results_fini(&res);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void test_failed_case_loads_as_failed(void **state)
{
    (void)state;
    char folder[1024], hidden[1100], prov[1024];
    snprintf(folder, sizeof folder, "%s/torque-200", dir);
    snprintf(hidden, sizeof hidden, "%s.hidden", folder);
    snprintf(prov, sizeof prov, "%s/provenance.json", dir);
    assert_int_equal(rename(folder, hidden), 0);

    /* Without the folder: an error naming derived.json. */
    expect_failure(GD_ERR_IO, "torque-200/derived.json");
    /* The folder as the study leaves a failed case: derived.json alone,
     * carrying "params". */
    size_t nm = 0;
    gd_model *models = figures_models(dir, &nm);
    assert_non_null(models);
    gd_error werr;
    gd_error_init(&werr);
    assert_int_equal(gd_study_write_derived(dir, &models[4], false, &werr), GD_OK);
    figures_models_free(models, nm);
    /* Without the mark: the missing params.json is an error. */
    expect_failure(GD_ERR_IO, "torque-200/params.json");
    write_text(prov, "{\"cases\": [{\"id\": \"torque-200\", \"written\": true}]}");
    expect_failure(GD_ERR_IO, "torque-200/params.json");

    static const char msg[] = "t = 0.000111607 s: delta = 50.3 m (diverged)";
    char text[512];
    snprintf(text, sizeof text,
             "{\"cases\": [{\"id\": \"helix-10\", \"written\": true}, "
             "{\"id\": \"torque-200\", \"written\": false, \"error\": \"%s\"}]}",
             msg);
    write_text(prov, text);
    gd_error err = {0};
    gdr_results res = {0};
    assert_int_equal(gdr_results_load(dir, &res, &err), GD_OK);
    assert_int_equal(res.count, 6);
    assert_int_equal(res.failed_count, 1);
    const gdr_case_results *c = gdr_results_find(&res, "torque-200");
    assert_non_null(c);
    assert_ptr_equal(c, &res.cases[4]);
    assert_true(c->failed);
    assert_string_equal(c->failure, msg);
    /* the info is derived.json's: the torque study's 10 deg, 200 N m, and
     * its "params" (60 / (300 rpm * 28) s) */
    gd_assert_rel(c->info.pinion_torque_N_m, 200.0, 1e-15);
    gd_assert_rel(c->info.helix_angle_rad * 180.0 / 3.14159265358979323846, 10.0, 1e-12);
    gd_assert_rel(c->info.mesh_period_s, 60.0 / (300.0 * 28.0), 1e-12);
    /* nothing read from the (absent) folder */
    assert_int_equal(c->response.rows, 0);
    assert_null(c->summary_json);
    assert_null(c->modes_json);
    assert_int_equal(c->spectrum_bins, 0);
    assert_null(c->spectrum_frequency_Hz);
    /* the others load as before */
    for (size_t i = 0; i < res.count; ++i) {
        if (i == 4)
            continue;
        assert_false(res.cases[i].failed);
        assert_string_equal(res.cases[i].failure, "");
        assert_true(res.cases[i].response.rows > 0);
    }
    assert_ptr_equal(gdr_results_first_solved(&res), &res.cases[0]);
    gdr_results_fini(&res);

    /* no message recorded: a default one, never an empty string */
    write_text(prov, "{\"cases\": [{\"id\": \"torque-200\", \"written\": false}]}");
    assert_int_equal(gdr_results_load(dir, &res, &err), GD_OK);
    assert_true(res.cases[4].failed);
    assert_non_null(strstr(res.cases[4].failure, "not written"));
    gdr_results_fini(&res);

    assert_int_equal(remove(prov), 0);
    assert_int_equal(gd_test_remove_dir(folder), 0);
    assert_int_equal(rename(hidden, folder), 0);
    assert_int_equal(gdr_results_load(dir, &res, &err), GD_OK);
    assert_int_equal(res.failed_count, 0);
    gdr_results_fini(&res);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_load_reproduces_summary),
        cmocka_unit_test(test_missing_file_is_named),
        cmocka_unit_test(test_malformed_file_is_named),
        cmocka_unit_test(test_failed_case_loads_as_failed),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
