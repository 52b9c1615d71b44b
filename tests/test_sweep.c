/* test_sweep.c — speed sweeps with continuation (geardyn/sweep.h, README
 * "[sweep NAME]"):
 *   - the [sweep NAME] errors, word for word;
 *   - continuation: each point starts from the bits the previous one ended
 *     with, the first from the static equilibrium;
 *   - a linear pair (no backlash, a small stiffness ripple): up and down
 *     agree to round-off, and the peak of delta rms is at the speed where
 *     the mesh frequency meets the most mesh-coupled natural frequency,
 *     within one sweep step;
 *   - the paper's pair with its backlash across its main resonance: the
 *     branches differ, jumps.json reports the interval and both jump
 *     speeds, and the folder is the same bytes run twice and with jobs 2.
 * The sweep cases are the base of tests/data/bad_inputs/base.ini (the
 * paper's pair at 18 deg) with a [sweep] appended.
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dirent.h>

#include <cjson/cJSON.h>

#include "gd_resonance.h"
#include "geardyn/casefile.h"
#include "geardyn/modes.h"
#include "geardyn/sweep.h"

static char work[256];

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_sweep_XXXXXX");
    return mkdtemp(work) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

/* work/name.ini = base.ini with `edit_old` replaced by `edit_new` (may be
 * NULL) and `extra` appended (base.ini has 40 lines: extra starts at 41). */
static void write_case(const char *name, const char *edit_old, const char *edit_new,
                       const char *extra, char *path, size_t cap)
{
    gd_test_write_edited_case(GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini", work, name,
                              edit_old, edit_new, extra, path, cap);
}

static void expect_error(const char *extra, const char *message)
{
    char path[512];
    write_case("bad", NULL, NULL, extra, path, sizeof path);
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_ERR_INPUT);
    char want[1024];
    snprintf(want, sizeof want, "%s/bad.ini:%s", work, message);
    assert_string_equal(err.message, want);
    assert_int_equal(list.n_sweeps, 0);
    assert_null(list.sweeps);
}

#define SW "[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = 1000\nto = 2000\n"

static void test_errors(void **state)
{
    (void)state;
    expect_error(SW "points = 1\n", "45: sweep 's': points = 1: must be an integer in [2, 100000]");
    expect_error(SW "points = 2.5\n",
                 "45: sweep 's': points = 2.5: must be an integer in [2, 100000]");
    expect_error("[sweep s]\nkey = operation.pinion_speed\n",
                 "42: sweep 's': key = operation.pinion_speed: unknown key; name a numeric "
                 "case-file key as section.key (operation.pinion_speed_rpm)");
    expect_error("[sweep s]\nkey = solver.method\n",
                 "42: sweep 's': key = solver.method: not a numeric key; a sweep steps a real "
                 "number");
    expect_error("[sweep s]\nkey = pinion.teeth\n",
                 "42: sweep 's': key = pinion.teeth: not a numeric key; a sweep steps a real "
                 "number");
    expect_error("[sweep s]\nkey = pair.helix_angle_deg\n",
                 "42: sweep 's': key = pair.helix_angle_deg: changes the mesh geometry, across "
                 "which a continued state means nothing; vary it in a [study NAME]");
    expect_error("[sweep s]\nkey = solver.t_end_s\n",
                 "42: sweep 's': key = solver.t_end_s: cannot be swept (the sweep sets the "
                 "solver's times itself)");
    expect_error("[sweep s]\nfrom = 1\nto = 2\npoints = 3\n", "41: sweep 's': missing key key");
    expect_error("[sweep s]\nkey = operation.pinion_speed_rpm\nto = 2\npoints = 3\n",
                 "41: sweep 's': missing key from");
    expect_error("[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = 2\npoints = 3\n",
                 "41: sweep 's': missing key to");
    expect_error("[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = 2\nto = 3\n",
                 "41: sweep 's': missing key points");
    expect_error(SW "points = 3\nspacing = cubic\n",
                 "46: sweep 's': spacing = cubic: must be linear or log");
    expect_error(SW "points = 3\ndirection = sideways\n",
                 "46: sweep 's': direction = sideways: must be up, down or both");
    expect_error("[sweep s]\nkey = operation.pinion_torque_N_m\nfrom = 0\nto = 200\npoints = "
                 "3\nspacing = log\n",
                 "46: sweep 's': spacing = log needs from > 0 (from = 0)");
    expect_error(SW "points = 3\n[sweep s]\n", "46: sweep 's' is defined twice (first at line 41)");
    expect_error("[sweep bad/name]\n", "41: sweep name 'bad/name': may contain only A-Z a-z 0-9 "
                                       ". _ - (it becomes a folder name)");
    expect_error("[sweep]\n", "41: [sweep] needs a name, as in [sweep run-up]");
    expect_error(SW "points = 3\nspeed = 4\n",
                 "46: unknown key 'speed' in [sweep s]; a sweep takes key, from, to, points, "
                 "spacing, direction, settle_periods, record_periods and save_points");
    expect_error("[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = fast\n",
                 "43: sweep 's': from = fast: not a number");
    expect_error(SW "points = 3\nfrom = 5\n", "46: sweep 's': from is set twice (first at line 43)");
    expect_error("[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = 2000\nto = 1000\npoints = "
                 "3\n",
                 "44: sweep 's': to = 1000: must be > from = 2000");
    expect_error("[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = -5\nto = 1000\npoints = "
                 "3\n",
                 "43: pinion_speed_rpm = -5: must be > 0");
    expect_error(SW "points = 3\nsave_points = 1500, 2500\n",
                 "46: sweep 's': save_points: 2500 is outside from .. to = 1000 .. 2000");
    expect_error(SW "points = 3\nrecord_periods = 1\n",
                 "46: sweep 's': record_periods = 1: must be an integer in [2, 100000]");
    expect_error(SW "points = 3\nsettle_periods = soon\n",
                 "46: sweep 's': settle_periods = soon: must be auto or an integer in [0, "
                 "100000]");
    expect_error("[sweep base]\nkey = operation.pinion_speed_rpm\nfrom = 1\nto = 2\npoints = 2\n",
                 "41: sweep 'base': a case has the same id; OUT/base/ cannot hold both");
}

/* A valid sweep section parses into the spec. */
static void test_parse(void **state)
{
    (void)state;
    char path[512];
    write_case("ok", NULL, NULL,
               "[sweep s]\nkey = operation.pinion_speed_rpm\nfrom = 100\nto = 10000\npoints = "
               "3\nspacing = log\ndirection = both\nsettle_periods = 7\nrecord_periods = 9\n"
               "save_points = 1000, 100\n",
               path, sizeof path);
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_OK);
    assert_int_equal(list.count, 1);   /* the base case runs as a case too */
    assert_int_equal(list.n_sweeps, 1);
    const gd_sweep_spec *s = &list.sweeps[0];
    assert_string_equal(s->name, "s");
    assert_string_equal(s->base.id, "s");
    assert_int_equal(s->line, 41);
    assert_int_equal(s->points, 3);
    assert_int_equal(s->spacing, GD_SWEEP_LOG);
    assert_int_equal(s->direction, GD_SWEEP_BOTH);
    assert_int_equal(s->settle_periods, 7);
    assert_int_equal(s->record_periods, 9);
    assert_int_equal(s->n_save, 2);
    double v[3];
    gd_sweep_values(s, v);
    assert_true(v[0] == 100.0 && v[2] == 10000.0);
    gd_assert_rel(v[1], 1000.0, 1e-14);
    gd_case_list_fini(&list);
}

static gd_case_list load_or_fail(const char *path)
{
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    gd_status st = gd_casefile_load(path, &list, &err);
    if (st != GD_OK)
        fail_msg("%s", err.message);
    return list;
}

/* The first point starts from the static equilibrium, every later one from
 * the last state of the one before, bit for bit; with settle_periods = 0
 * the first recorded row is that state. */
static void test_continuation(void **state)
{
    (void)state;
    for (int settle = 0; settle < 2; settle++) {
        char path[512];
        write_case("cont", NULL, NULL,
                   settle == 0 ? "[sweep c]\nkey = operation.pinion_speed_rpm\nfrom = 3000\nto "
                                 "= 3400\npoints = 4\nsettle_periods = 0\nrecord_periods = 4\n"
                               : "[sweep c]\nkey = operation.pinion_speed_rpm\nfrom = 3000\nto "
                                 "= 3400\npoints = 4\nsettle_periods = 3\nrecord_periods = 4\n",
                   path, sizeof path);
        gd_case_list list = load_or_fail(path);
        gd_sweep_point pts[4];
        double poincare[2 * 4 * 4];
        gd_error err;
        gd_error_init(&err);
        for (int d = 0; d < 2; d++) {
            gd_status st = gd_sweep_solve_branch(&list.sweeps[0], d == 0 ? GD_SWEEP_UP
                                                                        : GD_SWEEP_DOWN,
                                                 pts, poincare, NULL, NULL, NULL, &err);
            if (st != GD_OK)
                fail_msg("%s", err.message);
            /* the first: the static state of its model */
            gd_case_spec spec = list.sweeps[0].base;
            spec.pinion_speed_rpm = d == 0 ? 3000.0 : 3400.0;
            gd_model m;
            assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
            double st0[GD_STATE_DIM];
            gd_model_static_state(&m, st0);
            gd_model_fini(&m);
            assert_memory_equal(pts[0].start_state, st0, sizeof st0);
            for (int k = 0; k + 1 < 4; k++) {
                assert_memory_equal(pts[k + 1].start_state, pts[k].end_state,
                                    sizeof pts[k].end_state);
                if (settle == 0)
                    assert_memory_equal(pts[k + 1].record_state, pts[k].end_state,
                                        sizeof pts[k].end_state);
                else
                    assert_memory_not_equal(pts[k + 1].record_state, pts[k].end_state,
                                            sizeof pts[k].end_state);
                /* and the state moved: the points are not copies */
                assert_memory_not_equal(pts[k].start_state, pts[k].end_state,
                                        sizeof pts[k].end_state);
                assert_int_equal(pts[k].settle_periods, settle == 0 ? 0 : 3);
                /* 4 periods straight after a step: the halves differ */
                if (settle == 0)
                    assert_false(pts[k].settled);
            }
            /* the Poincare sample of period 0 is delta at the first recorded row */
            gd_model_resolve(&spec, &m, &err);
            gd_assert_rel(poincare[0], gd_model_delta(&m, pts[0].record_state), 1e-15);
            gd_model_fini(&m);
            assert_true(d == 0 ? pts[1].swept_value > pts[0].swept_value
                               : pts[1].swept_value < pts[0].swept_value);
        }
        gd_case_list_fini(&list);
    }
}

static double json_number(const cJSON *o, const char *key)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, key);
    assert_true(cJSON_IsNumber(x));
    return x->valuedouble;
}

/* A linear pair: no backlash, a 0.2 % stiffness ripple. */
static void test_linear(void **state)
{
    (void)state;
    char path[512];
    write_case("lin", "backlash_um = 100", "backlash_um = 0",
               "[sweep lin]\nkey = operation.pinion_speed_rpm\nfrom = 5500\nto = 6700\npoints "
               "= 25\ndirection = both\nsettle_periods = 1500\nrecord_periods = 20\n",
               path, sizeof path);
    /* the ripple small */
    char *text = gd_test_read_file(path, NULL);
    char *amp = strstr(text, "amplitude_N_per_m = 1.2e8");
    assert_non_null(amp);
    memcpy(amp, "amplitude_N_per_m = 1.0e6", strlen("amplitude_N_per_m = 1.0e6"));
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
    free(text);

    gd_case_list list = load_or_fail(path);
    const gd_sweep_spec *s = &list.sweeps[0];
    gd_sweep_point up[25], dn[25];
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_sweep_solve_branch(s, GD_SWEEP_UP, up, NULL, NULL, NULL, NULL, &err),
                     GD_OK);
    assert_int_equal(gd_sweep_solve_branch(s, GD_SWEEP_DOWN, dn, NULL, NULL, NULL, NULL, &err),
                     GD_OK);
    size_t peak = 0;
    for (size_t i = 0; i < 25; i++) {
        const gd_sweep_point *a = &up[i], *b = &dn[24 - i];
        assert_true(a->swept_value == b->swept_value);
        /* 1500 settling periods leave e^-40 of the transient: round-off */
        gd_assert_rel(a->delta_rms_m, b->delta_rms_m, 1e-12);
        gd_assert_rel(a->delta_p2p_m, b->delta_p2p_m, 1e-8);
        gd_assert_rel(a->order_m[1], b->order_m[1], 1e-8);
        assert_true(a->contact_loss_time_fraction == 0.0);
        assert_true(a->settled);
        if (a->delta_rms_m > up[peak].delta_rms_m)
            peak = i;
    }
    /* the mesh-coupled mode with the largest mesh strain share */
    gd_model m;
    assert_int_equal(gd_model_resolve(&s->base, &m, &err), GD_OK);
    gd_modes modes;
    gd_resonance r;
    assert_int_equal(gd_modes_compute(&m, &modes, &err), GD_OK);
    assert_int_equal(gd_resonance_compute(&m, &modes, &r, &err), GD_OK);
    int best = 1;
    for (int i = 1; i < GD_DOF; i++)
        if (r.mode[i].strain_mesh > r.mode[best].strain_mesh)
            best = i;
    const double predicted = gd_resonance_speed_rpm(r.mode[best].frequency_Hz, 1, m.pinion.teeth);
    gd_model_fini(&m);
    const double step = (s->to - s->from) / (double)(s->points - 1);
    print_message("linear: peak of delta rms at %.1f rpm, mode %d (%.1f Hz) predicts %.1f rpm\n",
                  up[peak].pinion_speed_rpm, best, r.mode[best].frequency_Hz, predicted);
    assert_true(peak > 0 && peak < 24);
    assert_true(fabs(up[peak].pinion_speed_rpm - predicted) <= step);
    gd_case_list_fini(&list);
}

/* The paper's pair across its main resonance, both ways. */
static const char backlash_sweep[] =
    "[sweep jump]\nkey = operation.pinion_speed_rpm\nfrom = 5158.8235294117649\nto = "
    "5950\npoints = 9\ndirection = both\nrecord_periods = 20\nsave_points = 5554\n";

static void run_into(const char *path, const char *out, int jobs)
{
    gd_case_list list = load_or_fail(path);
    gd_sweep_outcome o;
    gd_error err;
    gd_error_init(&err);
    gd_status st = gd_sweep_run_all(&list, jobs, out, NULL, NULL, &o, &err);
    if (st != GD_OK)
        fail_msg("%s", err.message);
    assert_int_equal(o.sweeps, 1);
    assert_int_equal(o.failed, 0);
    assert_int_equal(o.points, 18);
    gd_case_list_fini(&list);
}

static void test_backlash_jump(void **state)
{
    (void)state;
    char path[512], out[3][600];
    write_case("jump", NULL, NULL, backlash_sweep, path, sizeof path);
    for (int i = 0; i < 3; i++) {
        snprintf(out[i], sizeof out[i], "%s/out%d", work, i);
        run_into(path, out[i], i == 2 ? 2 : 1);
    }
    static const char *const files[] = {"sweep.csv",   "orders.csv",   "poincare.csv",
                                        "jumps.json",  "params.json",  "summary.json",
                                        "up-4/response.csv", "down-4/response.csv"};
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++)
        for (int i = 1; i < 3; i++) {
            char a[700], b[700];
            snprintf(a, sizeof a, "%s/jump/%s", out[0], files[f]);
            snprintf(b, sizeof b, "%s/jump/%s", out[i], files[f]);
            gd_test_assert_same_file(a, b);
        }
    char p[700];
    snprintf(p, sizeof p, "%s/jump/jumps.json", out[0]);
    char *text = gd_test_read_file(p, NULL);
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_non_null(j);
    assert_string_equal(cJSON_GetObjectItem(j, "measure")->valuestring, "delta_p2p_m");
    gd_assert_rel(json_number(j, "threshold_relative"), 0.05, 0.0);
    const cJSON *jumps = cJSON_GetObjectItem(j, "jumps");
    assert_true(cJSON_GetArraySize(jumps) >= 1);
    const cJSON *first = cJSON_GetArrayItem(jumps, 0);
    const double from = json_number(first, "from"), to = json_number(first, "to");
    const double ju = json_number(first, "jump_up"), jd = json_number(first, "jump_down");
    print_message("backlash: up and down differ over %.1f .. %.1f rpm (by up to %.3f); jump "
                  "up at %.1f, jump down at %.1f rpm\n",
                  from, to, json_number(first, "max_relative_difference"), ju, jd);
    assert_true(from >= 5158.8 && to <= 5950.0 && from <= to);
    assert_true(json_number(first, "max_relative_difference") > 0.05);
    /* a hysteresis loop: the up branch holds on longer than the down one */
    assert_true(ju >= jd);
    assert_true(ju >= from - 100.0 && ju <= to + 100.0);
    /* the mesh mode's primary resonance (6134 rpm) is beyond the range; its
     * h = 2 at 3067 rpm too: none of its resonances is listed */
    const cJSON *res = cJSON_GetObjectItem(j, "resonances");
    const cJSON *x;
    cJSON_ArrayForEach(x, res) {
        const double rpm = json_number(x, "pinion_speed_rpm");
        assert_true(rpm >= 5158.8 && rpm <= 5950.0);
    }
    cJSON_Delete(j);

    snprintf(p, sizeof p, "%s/jump/summary.json", out[0]);
    text = gd_test_read_file(p, NULL);
    j = cJSON_Parse(text);
    free(text);
    assert_int_equal((int)json_number(j, "points"), 9);
    assert_int_equal((int)json_number(j, "record_periods"), 20);
    const cJSON *df = cJSON_GetObjectItem(j, "dynamic_factor_max");
    assert_true(json_number(df, "value") > 2.0);
    cJSON_Delete(j);

    /* sweep.csv: a header and 18 rows, up ascending then down descending */
    snprintf(p, sizeof p, "%s/jump/sweep.csv", out[0]);
    text = gd_test_read_file(p, NULL);
    assert_true(strncmp(text, "direction,index,pinion_speed_rpm,mesh_frequency_Hz,delta_rms_m,"
                              "delta_p2p_m,delta_min_m,F_n_max_N,F_n_min_N,dynamic_factor,"
                              "contact_loss_time_fraction,backside_time_fraction,periodicity,"
                              "delta_order_0.5_m,delta_order_1_m,delta_order_2_m,"
                              "delta_order_3_m,settled,swept_value\nup,0,"
                              "5158.8235294117649,",
                    strlen("direction,index,pinion_speed_rpm,mesh_frequency_Hz,delta_rms_m,"
                           "delta_p2p_m,delta_min_m,F_n_max_N,F_n_min_N,dynamic_factor,"
                           "contact_loss_time_fraction,backside_time_fraction,periodicity,"
                           "delta_order_0.5_m,delta_order_1_m,delta_order_2_m,"
                           "delta_order_3_m,settled,swept_value\nup,0,5158.8235294117649,"))
                == 0);
    size_t lines = 0;
    for (const char *c = text; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, 19);
    assert_non_null(strstr(text, "\ndown,0,5950,"));
    free(text);
}

/* `geardyn run` off a terminal: the base case, then the sweep with one
 * closing line and no progress line (no '\r'); run again into the same
 * OUT, the sweep folder (with its save-point folders) is replaced whole. */
static void test_cli(void **state)
{
    (void)state;
    char path[512];
    write_case("tiny", NULL, NULL,
               "[sweep tiny]\nkey = operation.pinion_speed_rpm\nfrom = 3000\nto = 3200\npoints "
               "= 3\ndirection = both\nsettle_periods = 2\nrecord_periods = 4\nsave_points = "
               "3100\n",
               path, sizeof path);
    for (int run = 0; run < 2; run++) {
        char cmd[2048], log[600];
        snprintf(log, sizeof log, "%s/cli%d.log", work, run);
        snprintf(cmd, sizeof cmd, "'%s' run '%s' --out '%s/cli' --jobs 2 2>'%s'",
                 GD_GEARDYN_EXE, path, work, log);
        assert_int_equal(system(cmd), 0);
        char *text = gd_test_read_file(log, NULL);
        assert_non_null(text);
        assert_null(strchr(text, '\r'));
        char want[700];
        snprintf(want, sizeof want,
                 "\ngeardyn: tiny: wrote %s/cli/tiny/ (sweep.csv, orders.csv, poincare.csv, "
                 "jumps.json, params.json, summary.json); 6 of 6 points solved in ",
                 work);
        assert_non_null(strstr(text, want));
        assert_int_equal(strncmp(text, "geardyn: base: wrote ", 21), 0);
        free(text);
        char f[700];
        snprintf(f, sizeof f, "%s/cli/tiny/up-1/response.csv", work);
        text = gd_test_read_file(f, NULL);
        assert_non_null(text);
        assert_int_equal(strncmp(text, "t_s,y_p_m,", 10), 0);
        free(text);
    }
    /* the old folder replaced, no temporary or old copy left beside it */
    char dir[600];
    snprintf(dir, sizeof dir, "%s/cli", work);
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    size_t entries = 0;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            assert_true(e->d_name[0] != '.');
            entries++;
        }
    closedir(d);
    assert_int_equal(entries, 2);   /* base/ and tiny/ */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_continuation),
        cmocka_unit_test(test_linear),
        cmocka_unit_test(test_backlash_jump),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
