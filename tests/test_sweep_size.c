/* test_sweep_size.c — what a sweep and a Monte Carlo section are estimated
 * to cost before they run (src/io/gd_sweep_size.h) against what they then
 * do, on tests/data/bad_inputs/base.ini:
 *   - a sweep of 3 speeds (1000, 1500, 2000 rpm) both ways, 5 + 10 mesh
 *     periods a point, saving 1500 rpm: its steps are exactly twice the sum
 *     over the points of 15 x that speed's steps per mesh period (each
 *     resolved alone); one save point per direction; the two response.csv
 *     it writes are within 5 % of the estimate; the tables (sweep.csv,
 *     orders.csv, poincare.csv, the JSON) are not above their estimate;
 *   - a Monte Carlo section of 4 samples with save_responses: 4 x the base
 *     case's steps, and its four response.csv within 5 % of the estimate;
 *   - the checks refuse one step over the count and pass at it; the space
 *     check refuses one byte under the total and passes at it, naming the
 *     section's line.
 * The messages word for word are tests/data/bad_inputs.txt's.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "gd_sweep_size.h"
#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/montecarlo.h"
#include "geardyn/sweep.h"

static double file_bytes(const char *dir, const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat sb;
    if (stat(path, &sb) != 0)
        fail_msg("%s: missing", path);
    return (double)sb.st_size;
}

/* The steps per mesh period of the base case at speed rpm. */
static int steps_per_period(const gd_case_spec *base, double rpm)
{
    gd_case_spec spec = *base;
    spec.pinion_speed_rpm = rpm;
    gd_model m;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
    int s = m.steps_per_mesh_period;
    gd_model_fini(&m);
    return s;
}

static void test_sweep_estimate(void **state)
{
    (void)state;
    char work[] = "/tmp/gd_sweep_size_XXXXXX", path[512], out[600];
    assert_non_null(mkdtemp(work));
    gd_test_write_edited_case(GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini", work, "case",
                              NULL, NULL,
                              "[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = 1000\n"
                              "to = 2000\npoints = 3\ndirection = both\nsettle_periods = 5\n"
                              "record_periods = 10\nsave_points = 1500\n",
                              path, sizeof path);
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_OK);
    assert_int_equal(list.n_sweeps, 1);
    const gd_sweep_spec *s = &list.sweeps[0];
    gd_sweep_size z;
    assert_int_equal(gd_sweep_check_size(s, &z, &err), GD_OK);
    assert_int_equal(z.directions, 2);
    assert_int_equal(z.saved, 1);
    double want = 0.0;
    const double rpm[3] = {1000.0, 1500.0, 2000.0};
    for (int i = 0; i < 3; i++)
        want += 2.0 * 15.0 * steps_per_period(&s->base, rpm[i]);
    assert_true(z.steps == want);
    /* the limits, at and one past */
    assert_int_equal(gd_sweep_size_check_steps(s, &z, z.steps, &err), GD_OK);
    assert_int_equal(gd_sweep_size_check_steps(s, &z, z.steps - 1.0, &err), GD_ERR_INPUT);
    char prefix[600];
    snprintf(prefix, sizeof prefix, "%s:41: sweep 's': %.3g steps: 3 points both ways", path,
             z.steps);
    if (strncmp(err.message, prefix, strlen(prefix)) != 0)
        fail_msg("got %s\nexpected %s...", err.message, prefix);
    const double total = gd_sweep_size_bytes(&z);
    gd_error_init(&err);
    assert_int_equal(gd_sweep_size_check_space(s, &z, total, 1, total, ".", &err), GD_OK);
    assert_int_equal(gd_sweep_size_check_space(s, &z, total, 1, total - 1.0, ".", &err),
                     GD_ERR_INPUT);
    snprintf(prefix, sizeof prefix, "%s:41: sweep 's': the output would take ", path);
    assert_int_equal(strncmp(err.message, prefix, strlen(prefix)), 0);

    /* what the sweep then writes */
    snprintf(out, sizeof out, "%s/out", work);
    gd_sweep_outcome o;
    gd_error_init(&err);
    assert_int_equal(gd_sweep_run_all(&list, 1, out, NULL, NULL, &o, &err), GD_OK);
    char sdir[700];
    snprintf(sdir, sizeof sdir, "%s/s", out);
    const double resp = file_bytes(sdir, "up-1/response.csv") +
                        file_bytes(sdir, "down-1/response.csv");
    print_message("response.csv: %.0f bytes written, %.0f estimated\n", resp, z.response_bytes);
    assert_true(fabs(z.response_bytes / resp - 1.0) < 0.05);
    static const char *const tables[] = {"sweep.csv", "orders.csv", "poincare.csv",
                                         "jumps.json", "params.json", "summary.json"};
    double tb = 0.0;
    for (size_t k = 0; k < sizeof tables / sizeof tables[0]; k++)
        tb += file_bytes(sdir, tables[k]);
    print_message("tables: %.0f bytes written, %.0f estimated\n", tb, z.table_bytes);
    assert_true(tb <= z.table_bytes);
    gd_case_list_fini(&list);
    gd_test_remove_dir(work);
}

static void test_montecarlo_estimate(void **state)
{
    (void)state;
    char work[] = "/tmp/gd_mc_size_XXXXXX", path[512], out[600];
    assert_non_null(mkdtemp(work));
    gd_test_write_edited_case(GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini", work, "case",
                              NULL, NULL,
                              "[montecarlo t]\nsamples = 4\nsave_responses = true\n"
                              "pair.backlash_um = uniform 90 110\n",
                              path, sizeof path);
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_OK);
    gd_mc_plan *p;
    assert_int_equal(gd_mc_plan_make(&list, 0, &p, &err), GD_OK);
    gd_mc_size z;
    assert_int_equal(gd_mc_size_estimate(p, &z, &err), GD_OK);
    gd_model m;
    assert_int_equal(gd_model_resolve(&list.cases[0], &m, &err), GD_OK);
    assert_true(z.sample_steps == (double)m.n_steps);
    assert_true(z.steps == 4.0 * (double)m.n_steps);
    gd_model_fini(&m);
    assert_int_equal(gd_mc_size_check_steps(p, &z, z.steps, &err), GD_OK);
    assert_int_equal(gd_mc_size_check_steps(p, &z, z.steps - 1.0, &err), GD_ERR_INPUT);
    char prefix[600];
    snprintf(prefix, sizeof prefix, "%s:41: montecarlo 't': %.3g steps: 4 samples of ", path,
             z.steps);
    if (strncmp(err.message, prefix, strlen(prefix)) != 0)
        fail_msg("got %s\nexpected %s...", err.message, prefix);
    gd_mc_plan_free(p);

    snprintf(out, sizeof out, "%s/out", work);
    gd_error_init(&err);
    assert_int_equal(gd_montecarlo_run(path, &list, 0, 1, out, NULL, NULL, &err), GD_OK);
    char mdir[700];
    snprintf(mdir, sizeof mdir, "%s/t", out);
    double resp = 0.0;
    for (int i = 0; i < 4; i++) {
        char name[64];
        snprintf(name, sizeof name, "sample-%05d/response.csv", i);
        resp += file_bytes(mdir, name);
    }
    print_message("response.csv: %.0f bytes written, %.0f estimated\n", resp, z.response_bytes);
    assert_true(fabs(z.response_bytes / resp - 1.0) < 0.05);
    assert_true(file_bytes(mdir, "samples.csv") + file_bytes(mdir, "statistics.json") <=
                z.table_bytes);
    gd_case_list_fini(&list);
    gd_test_remove_dir(work);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sweep_estimate),
        cmocka_unit_test(test_montecarlo_estimate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
