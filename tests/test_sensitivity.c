/* test_sensitivity.c — one-at-a-time sensitivity runs (gd_sensitivity.h) on
 * the paper's case file.
 *
 * What is asserted:
 * - Torque 100 -> 200 N m on helix-18 doubles every amplitude, the p2p of
 *   F_n and the mean F_z (rel_change = 1) and leaves the dynamic factor as
 *   it is. Why exactly: the teeth never separate here (loss fraction 0), so
 *   f(delta) = delta - D throughout; the constant D is absorbed by a shift
 *   of the rigid-body rotation (no stiffness acts on it), which leaves a
 *   linear system forced in proportion to T_p, started from a static state
 *   proportional to T_p. RK4 is a linear map on a linear system, so the
 *   scaling holds to round-off: 1e-9.
 * - Doubling the mesh damping lowers the deflection amplitude and the
 *   dynamic factor, by less than a single mode's estimate allows (1e-3).
 * - The rows' timings sum to no more than the run's, which lies within the
 *   test's own wall time around it.
 * - damping.in_backlash = false changes nothing, bit for bit, when the
 *   teeth never separate (the in-contact damper is the one used throughout).
 * - The base value of every key is reported as case-file text.
 * - A variation that breaks the case is a row with an error, not a failed run.
 * - sensitivity.json carries the numbers (null for rel_change where base = 0).
 * - The base case's figures from a summary of the case's own solve
 *   (gd_sensitivity_run_case_solved, what a study hands over) are the bits
 *   of the run that solves the base itself: the base, its round-off floors
 *   and every row compared as bytes; and the summary handed over is the
 *   one used (another case's summary gives that case's figures).
 * - A study's sensitivity.json (gd_study_run, whose sensitivity takes its
 *   base from the study's solve) is the bytes of the one written from
 *   gd_sensitivity_run_case_lanes, which solves the base again.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_sensitivity.h"
#include "geardyn/solve.h"
#include "geardyn/study.h"
#include "geardyn/summary.h"
#include "paper_case.h"

static gd_case_list paper;

static int setup(void **state)
{
    (void)state;
    gd_error e = {0};
    if (gd_casefile_load(GD_SOURCE_DIR "/examples/paper.ini", &paper, &e) != GD_OK) {
        print_error("%s\n", e.message);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    gd_case_list_fini(&paper);
    return 0;
}

static const gd_sensitivity_row *row_of(const gd_sensitivity_result *r, const char *text)
{
    for (size_t i = 0; i < r->n_rows; i++)
        if (strcmp(r->rows[i].variation.text, text) == 0)
            return &r->rows[i];
    fail_msg("no variation '%s'", text);
    return NULL;
}

static void test_paper_helix_18(void **state)
{
    (void)state;
    gd_sensitivity_result r;
    gd_error e = {0};
    const double t0 = gd_test_now_s();
    assert_int_equal(gd_sensitivity_run_case(&paper, "helix-18", &r, &e), GD_OK);
    const double wall_s = gd_test_now_s() - t0;
    print_message("sensitivity of helix-18: %zu variations in %.3f s\n", r.n_rows, r.seconds);
    double rows_s = 0.0;
    for (size_t i = 0; i < r.n_rows; i++) {
        print_message("  %-50s (base %s): max |rel change| %.3g, %.3f s\n",
                      r.rows[i].variation.text, r.rows[i].base_value[0],
                      r.rows[i].max_abs_rel_change, r.rows[i].seconds);
        gd_assert_seconds(r.rows[i].seconds, r.seconds);
        rows_s += r.rows[i].seconds;
    }
    /* The rows are disjoint parts of the run (which also solves the base),
     * and the run lies within the test's wall time around it. */
    gd_assert_seconds(r.seconds, wall_s);
    gd_assert_seconds(rows_s, r.seconds);
    /* [sensitivity] has 6 entries for every case, [sensitivity helix] one. */
    assert_int_equal(r.n_rows, 7);
    assert_string_equal(r.case_id, "helix-18");
    /* The base figures: F_z mean = T_p tan(beta) / R_p = 551.8 N at 18 deg
     * (R_p = 58.8819 mm); the dynamic factor is just above 1. */
    gd_assert_rel(r.base[GD_HL_MEAN_F_Z], 100.0 * tan(18.0 * 3.14159265358979323846 / 180.0)
                                              / 0.0588819,
                  1e-4);
    assert_true(r.base[GD_HL_DYNAMIC_FACTOR] > 1.0 && r.base[GD_HL_DYNAMIC_FACTOR] < 1.1);
    assert_true(r.base[GD_HL_LOSS_FRACTION] == 0.0);

    const gd_sensitivity_row *t = row_of(&r, "operation.pinion_torque_N_m = 200");
    assert_int_equal(t->status, GD_OK);
    assert_string_equal(t->base_value[0], "100");
    for (int h = GD_HL_AMP_Y_P; h <= GD_HL_MEAN_F_Z; h++)
        gd_assert_rel(t->rel_change[h], 1.0, 1e-9);
    gd_assert_abs(t->change[GD_HL_DYNAMIC_FACTOR], 0.0, 1e-12);
    assert_true(isnan(t->rel_change[GD_HL_LOSS_FRACTION]));   /* base 0 */
    gd_assert_rel(t->max_abs_rel_change, 1.0, 1e-9);

    const gd_sensitivity_row *b = row_of(&r, "damping.in_backlash = false");
    assert_string_equal(b->base_value[0], "true");
    for (int h = 0; h < GD_HEADLINE_COUNT; h++)
        assert_true(b->change[h] == 0.0);

    const gd_sensitivity_row *m = row_of(&r, "damping.mesh_ratio = 0.10");
    assert_string_equal(m->base_value[0], "0.05");
    /* More mesh damping, less dynamic deflection: the amplitude of delta
     * and the dynamic factor (max F_n / F_static) drop. Below the
     * resonances (mesh 140 Hz, first mode 801 Hz: r = 0.175) a single mode's
     * amplitude 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2) falls by 4.9e-4 when
     * zeta goes 0.05 -> 0.10, so the drop is bounded by 1e-3 (measured
     * 2.1e-4). The p2p of F_n = k delta + c delta' rises instead (1.2e-4):
     * the damper's own force grows with c. */
    print_message("mesh damping 0.05 -> 0.10: amplitude delta %+.3g, dynamic factor %+.3g, "
                  "p2p F_n %+.3g (relative)\n",
                  m->rel_change[GD_HL_AMP_DELTA], m->rel_change[GD_HL_DYNAMIC_FACTOR],
                  m->rel_change[GD_HL_P2P_F_N]);
    assert_true(m->rel_change[GD_HL_AMP_DELTA] < 0.0);
    assert_true(m->rel_change[GD_HL_AMP_DELTA] > -1e-3);
    assert_true(m->change[GD_HL_DYNAMIC_FACTOR] < 0.0);
    assert_true(m->rel_change[GD_HL_DYNAMIC_FACTOR] > -1e-3);
    assert_true(m->change[GD_HL_P2P_F_N] > 0.0);

    const gd_sensitivity_row *two = row_of(&r, "solver.t_end_s = 2.0 & solver.t_steady_s = 1.0");
    assert_int_equal(two->variation.n_keys, 2);
    assert_string_equal(two->base_value[0], "1");
    assert_string_equal(two->base_value[1], "0.5");
    /* Settled by 0.5 s (the slowest mode decays by e^-50): a
     * longer run moves nothing beyond the periodicity mark, 1e-3. */
    assert_true(two->max_abs_rel_change < 1e-3);

    assert_string_equal(row_of(&r, "pair.projection = line_of_action")->base_value[0], "pitch");
    assert_string_equal(row_of(&r, "solver.start = zero")->base_value[0], "static");
    gd_sensitivity_result_fini(&r);
}

static void test_torque_200_helix_variation(void **state)
{
    (void)state;
    gd_sensitivity_result r;
    gd_error e = {0};
    assert_int_equal(gd_sensitivity_run_case(&paper, "torque-200", &r, &e), GD_OK);
    print_message("sensitivity of torque-200: %zu variations in %.3f s\n", r.n_rows, r.seconds);
    assert_int_equal(r.n_rows, 7);
    const gd_sensitivity_row *h = row_of(&r, "pair.helix_angle_deg = 18 & stiffness.mean_N_per_m "
                                             "= 4.9e8 & stiffness.amplitude_N_per_m = 1.2e8");
    assert_int_equal(h->status, GD_OK);
    assert_string_equal(h->base_value[0], "10");
    assert_string_equal(h->base_value[1], "520000000");
    /* Mean F_z = T_p tan(beta) / R_p with R_p = z m_n / (2 cos beta):
     * 200 tan(18)/0.0588819 over 200 tan(10)/0.0568639. */
    const double d = 3.14159265358979323846 / 180.0;
    const double want = (tan(18 * d) / 0.0588819) / (tan(10 * d) / 0.0568639) - 1.0;
    gd_assert_rel(h->rel_change[GD_HL_MEAN_F_Z], want, 1e-4);
    gd_sensitivity_result_fini(&r);

    gd_error e2 = {0};
    assert_int_equal(gd_sensitivity_run_case(&paper, "nope", &r, &e2), GD_ERR_INPUT);
    assert_non_null(strstr(e2.message, "nope"));
}

/* A case at rest (mesh stiffness amplitude 0 from the static start): the
 * amplitudes and the p2p of F_n are round-off (~1e-16 of their levels), so
 * they have no relative change (NaN, null in JSON) and must not be the
 * max_abs_rel_change. Doubling the torque doubles the static mean F_z
 * (rel_change 1 to round-off, the linear scaling of test_paper_helix_18)
 * and leaves the dynamic factor at 1 (rel_change 0 to 1e-9): the largest
 * finite change is 1. */
static void test_rest_case_round_off(void **state)
{
    (void)state;
    const long c = gd_case_list_find(&paper, "helix-18");
    assert_true(c >= 0);
    gd_case_spec base = paper.cases[c];
    gd_error e = {0};
    assert_int_equal(gd_casefile_apply_override(&base, "stiffness.amplitude_N_per_m", "0", &e),
                     GD_OK);
    assert_int_equal(gd_casefile_apply_override(&base, "solver.t_end_s", "0.2", &e), GD_OK);
    assert_int_equal(gd_casefile_apply_override(&base, "solver.t_steady_s", "0.1", &e), GD_OK);
    gd_sensitivity_variation v;
    memset(&v, 0, sizeof v);
    v.n_keys = 1;
    snprintf(v.key[0], sizeof v.key[0], "operation.pinion_torque_N_m");
    snprintf(v.value[0], sizeof v.value[0], "200");
    snprintf(v.text, sizeof v.text, "operation.pinion_torque_N_m = 200");
    gd_sensitivity_result r;
    assert_int_equal(gd_sensitivity_run(&base, &v, 1, &r, &e), GD_OK);
    const gd_sensitivity_row *row = &r.rows[0];
    assert_int_equal(row->status, GD_OK);
    print_message("at rest: amplitude delta %.3g m (floor %.3g), max |rel change| %.9g\n",
                  r.base[GD_HL_AMP_DELTA], r.base_floor[GD_HL_AMP_DELTA],
                  row->max_abs_rel_change);
    static const gd_headline round_off[] = {GD_HL_AMP_Y_P, GD_HL_AMP_Z_P, GD_HL_AMP_TH_P,
                                            GD_HL_AMP_DELTA, GD_HL_P2P_F_N};
    for (size_t i = 0; i < sizeof round_off / sizeof round_off[0]; i++) {
        assert_true(r.base[round_off[i]] <= r.base_floor[round_off[i]]);
        assert_true(isnan(row->rel_change[round_off[i]]));
        assert_true(isfinite(row->change[round_off[i]]));
    }
    gd_assert_rel(row->rel_change[GD_HL_MEAN_F_Z], 1.0, 1e-9);
    gd_assert_abs(row->rel_change[GD_HL_DYNAMIC_FACTOR], 0.0, 1e-9);
    gd_assert_rel(row->max_abs_rel_change, 1.0, 1e-9);
    gd_sensitivity_result_fini(&r);
}

static void test_failing_variation(void **state)
{
    (void)state;
    gd_sensitivity_variation v[2];
    memset(v, 0, sizeof v);
    /* Valid alone, but leaves no steady window: the model refuses it. */
    v[0].n_keys = 1;
    snprintf(v[0].key[0], sizeof v[0].key[0], "solver.t_steady_s");
    snprintf(v[0].value[0], sizeof v[0].value[0], "5");
    snprintf(v[0].text, sizeof v[0].text, "solver.t_steady_s = 5");
    v[1].n_keys = 1;
    snprintf(v[1].key[0], sizeof v[1].key[0], "damping.mesh_rato");
    snprintf(v[1].value[0], sizeof v[1].value[0], "0.1");
    const long c = gd_case_list_find(&paper, "helix-10");
    assert_true(c >= 0);
    gd_sensitivity_result r;
    gd_error e = {0};
    assert_int_equal(gd_sensitivity_run(&paper.cases[c], v, 2, &r, &e), GD_OK);
    assert_int_equal(r.rows[0].status, GD_ERR_INPUT);
    assert_non_null(strstr(r.rows[0].message, "t_steady"));
    assert_true(isnan(r.rows[0].figures[GD_HL_P2P_F_N]));
    assert_true(isnan(r.rows[0].max_abs_rel_change));
    assert_int_equal(r.rows[1].status, GD_ERR_INPUT);
    assert_non_null(strstr(r.rows[1].message, "damping.mesh_rato"));

    /* The JSON: errors and nulls. */
    char dir[] = "/tmp/gd_sens_XXXXXX";
    assert_non_null(mkdtemp(dir));
    assert_int_equal(gd_sensitivity_write_json(dir, &r, 1, &e), GD_OK);
    char path[256];
    snprintf(path, sizeof path, "%s/sensitivity.json", dir);
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    cJSON *o = cJSON_Parse(text);
    free(text);
    assert_non_null(o);
    cJSON *cs = cJSON_GetArrayItem(cJSON_GetObjectItem(o, "cases"), 0);
    assert_string_equal(cJSON_GetObjectItem(cs, "id")->valuestring, "helix-10");
    gd_assert_rel(cJSON_GetObjectItem(cJSON_GetObjectItem(cs, "base"), "p2p_F_n_N")->valuedouble,
                  r.base[GD_HL_P2P_F_N], 1e-14);
    cJSON *v0 = cJSON_GetArrayItem(cJSON_GetObjectItem(cs, "variations"), 0);
    assert_string_equal(cJSON_GetObjectItem(v0, "status")->valuestring, "error");
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(cJSON_GetObjectItem(v0, "figures"),
                                                 "dynamic_factor")));
    cJSON *k0 = cJSON_GetArrayItem(cJSON_GetObjectItem(v0, "keys"), 0);
    assert_string_equal(cJSON_GetObjectItem(k0, "key")->valuestring, "solver.t_steady_s");
    assert_string_equal(cJSON_GetObjectItem(k0, "base")->valuestring, "0.5");
    assert_string_equal(cJSON_GetObjectItem(k0, "value")->valuestring, "5");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "figures")), GD_HEADLINE_COUNT);
    cJSON_Delete(o);
    remove(path);
    rmdir(dir);
    gd_sensitivity_result_fini(&r);
    assert_null(r.rows);
}

/* The streamed figures (gd_solve_stream into the running summary) are
 * the figures of the whole response through gd_summary_compute, bit for
 * bit: the paper's 18 deg case and the same with one variation. */
static void test_streamed_figures_equal_summary(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case_short(&s);
    gd_sensitivity_variation v;
    memset(&v, 0, sizeof v);
    snprintf(v.text, sizeof v.text, "damping.mesh_ratio = 0.10");
    v.n_keys = 1;
    snprintf(v.key[0], sizeof v.key[0], "damping.mesh_ratio");
    snprintf(v.value[0], sizeof v.value[0], "0.10");
    gd_sensitivity_result out;
    gd_error e = {0};
    assert_int_equal(gd_sensitivity_run(&s, &v, 1, &out, &e), GD_OK);
    assert_int_equal(out.n_rows, 1);
    assert_int_equal(out.rows[0].status, GD_OK);
    for (int k = 0; k < 2; k++) {
        gd_case_spec spec = s;
        if (k == 1)
            assert_int_equal(gd_casefile_apply_override(&spec, v.key[0], v.value[0], &e), GD_OK);
        gd_model m;
        assert_int_equal(gd_model_resolve(&spec, &m, &e), GD_OK);
        gd_response r;
        assert_int_equal(gd_solve(&m, &r, &e), GD_OK);
        double h[GD_HEADLINE_COUNT];
        gd_sensitivity_headline(&m, &r, h);
        const double *got = k == 0 ? out.base : out.rows[0].figures;
        for (int j = 0; j < GD_HEADLINE_COUNT; j++)
            assert_true(got[j] == h[j]);
        gd_response_fini(&r);
        gd_model_fini(&m);
    }
    assert_true(out.rows[0].change[GD_HL_AMP_DELTA] != 0.0);
    gd_sensitivity_result_fini(&out);
}

/* The summary of case id of list, solved as a study solves it. */
static void summary_of(const gd_case_list *list, const char *id, gd_summary *out)
{
    const long c = gd_case_list_find(list, id);
    assert_true(c >= 0);
    gd_model m;
    gd_error e = {0};
    assert_int_equal(gd_model_resolve(&list->cases[c], &m, &e), GD_OK);
    gd_response r;
    assert_int_equal(gd_solve(&m, &r, &e), GD_OK);
    gd_summary_compute(&m, &r, out);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

static void assert_same_result(const gd_sensitivity_result *a, const gd_sensitivity_result *b)
{
    assert_string_equal(a->case_id, b->case_id);
    assert_memory_equal(a->base, b->base, sizeof a->base);
    assert_memory_equal(a->base_floor, b->base_floor, sizeof a->base_floor);
    assert_int_equal(a->n_rows, b->n_rows);
    for (size_t i = 0; i < a->n_rows; i++) {
        const gd_sensitivity_row *x = &a->rows[i], *y = &b->rows[i];
        assert_string_equal(x->variation.text, y->variation.text);
        assert_int_equal(x->status, y->status);
        assert_memory_equal(x->figures, y->figures, sizeof x->figures);
        assert_memory_equal(x->change, y->change, sizeof x->change);
        assert_memory_equal(x->rel_change, y->rel_change, sizeof x->rel_change);
        assert_memory_equal(&x->max_abs_rel_change, &y->max_abs_rel_change,
                            sizeof x->max_abs_rel_change);
    }
}

static void test_base_from_solve_same_bits(void **state)
{
    (void)state;
    gd_error e = {0};
    gd_summary s18, s200;
    summary_of(&paper, "helix-18", &s18);
    summary_of(&paper, "torque-200", &s200);
    gd_sensitivity_result solved, own;
    assert_int_equal(gd_sensitivity_run_case_solved(&paper, "helix-18", 0, &s18, &solved, &e),
                     GD_OK);
    assert_int_equal(gd_sensitivity_run_case_lanes(&paper, "helix-18", 0, &own, &e), GD_OK);
    assert_true(own.n_rows >= 7);
    assert_same_result(&solved, &own);
    /* NULL: solved here, the same run */
    gd_sensitivity_result none;
    assert_int_equal(gd_sensitivity_run_case_solved(&paper, "helix-18", 1, NULL, &none, &e),
                     GD_OK);
    assert_same_result(&none, &own);
    gd_sensitivity_result_fini(&none);
    /* The summary handed over is the one read: torque-200's figures as
     * helix-18's base (they differ: 10 deg and 200 N m against 18 deg and
     * 100 N m). */
    gd_sensitivity_result other;
    assert_int_equal(gd_sensitivity_run_case_solved(&paper, "helix-18", 0, &s200, &other, &e),
                     GD_OK);
    gd_assert_rel(other.base[GD_HL_P2P_F_N], s200.steady[GD_SIG_F_N].p2p, 0.0);
    gd_assert_rel(other.base[GD_HL_AMP_DELTA], 0.5 * s200.steady[GD_SIG_DELTA].p2p, 0.0);
    gd_assert_rel(other.base[GD_HL_DYNAMIC_FACTOR], s200.dynamic_factor, 0.0);
    assert_true(other.base[GD_HL_MEAN_F_Z] != own.base[GD_HL_MEAN_F_Z]);
    gd_sensitivity_result_fini(&other);
    gd_sensitivity_result_fini(&solved);
    gd_sensitivity_result_fini(&own);
}

static void test_study_sensitivity_same_bytes(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_sens_study_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char ini[300], out[300], ref[300];
    snprintf(ini, sizeof ini, "%s/short.ini", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(ref, sizeof ref, "%s/ref", dir);
    FILE *f = fopen(ini, "w");
    assert_non_null(f);
    assert_int_equal(gd_test_write_short_case(f, GD_SOURCE_DIR "/examples/paper.ini", "0.2",
                                              "0.1"), 0);
    fputs("\n[study torque]\noperation.pinion_torque_N_m = 100, 200, 300\n"
          "ids = torque-100, torque-200, torque-300\n"
          "[sensitivity]\ndamping.mesh_ratio = 0.10\nsolver.start = zero\n"
          "solver.t_end_s = 0.4 & solver.t_steady_s = 0.2\n", f);
    assert_int_equal(fclose(f), 0);
    gd_study_options opt;
    gd_study_options_default(&opt);
    opt.jobs = 1;
    gd_study_outcome o;
    gd_error e = {0};
    assert_int_equal(gd_study_run(ini, &opt, out, NULL, NULL, &o, &e), GD_OK);
    assert_true(o.side_ok);
    gd_case_list list = {0};
    assert_int_equal(gd_casefile_load(ini, &list, &e), GD_OK);
    gd_sensitivity_result r;
    assert_int_equal(gd_sensitivity_run_case_lanes(&list, "torque-200", 0, &r, &e), GD_OK);
    assert_int_equal(r.n_rows, 3);
    assert_int_equal(mkdir(ref, 0700), 0);
    assert_int_equal(gd_sensitivity_write_json(ref, &r, 1, &e), GD_OK);
    char a[320], b[320];
    snprintf(a, sizeof a, "%s/sensitivity.json", out);
    snprintf(b, sizeof b, "%s/sensitivity.json", ref);
    gd_test_assert_same_file(a, b);
    gd_sensitivity_result_fini(&r);
    gd_case_list_fini(&list);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_helix_18),
        cmocka_unit_test(test_torque_200_helix_variation),
        cmocka_unit_test(test_failing_variation),
        cmocka_unit_test(test_rest_case_round_off),
        cmocka_unit_test(test_streamed_figures_equal_summary),
        cmocka_unit_test(test_base_from_solve_same_bits),
        cmocka_unit_test(test_study_sensitivity_same_bytes),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
