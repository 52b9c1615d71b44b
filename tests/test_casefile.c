/* test_casefile.c — case files into gd_case_spec lists: the paper's
 * examples/paper.ini (6 cases, SI values), the documented defaults, studies
 * (ids, overrides, order), and every class of bad input with its exact
 * one-line message (file:line: key = value: what is allowed) and status.
 *
 * Fixtures are strings written into a fresh temporary folder that the test
 * makes its working directory, so messages start with the bare file name;
 * tests/data/casefile/ holds the one that needs a file beside it (a table).
 * Tolerances: values are decimal text converted by one multiplication
 * (mm -> m, deg -> rad), so they match to a few ulp: rtol 1e-15.
 */
#define _POSIX_C_SOURCE 200809L   /* mkdtemp, chdir */

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "geardyn/casefile.h"
#include "gd_text_file.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define RTOL 1e-15

static char work[256];
static char cwd_before[1024];

static int setup(void **state)
{
    (void)state;
    if (getcwd(cwd_before, sizeof cwd_before) == NULL)
        return -1;
    snprintf(work, sizeof work, "/tmp/gd_test_casefile.XXXXXX");
    if (mkdtemp(work) == NULL)
        return -1;
    return chdir(work);
}

static int teardown(void **state)
{
    (void)state;
    if (chdir(cwd_before) != 0)
        return -1;
    return gd_test_remove_dir(work);
}

static void write_file(const char *name, const char *text)
{
    FILE *f = fopen(name, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* A complete case with only the keys that have no default; 23 lines, so
 * appended text starts at line 24. */
static const char base_text[] =
    "[case]\n"                                   /* 1 */
    "title = test pair\n"                        /* 2 */
    "[pair]\n"                                   /* 3 */
    "normal_module_mm = 4\n"                     /* 4 */
    "helix_angle_deg = 18\n"                     /* 5 */
    "backlash_um = 100\n"                        /* 6 */
    "[pinion]\n"                                 /* 7 */
    "teeth = 28\n"                               /* 8 */
    "face_width_mm = 70\n"                       /* 9 */
    "support_stiffness_y_N_per_m = 7.6e8\n"      /* 10 */
    "support_stiffness_z_N_per_m = 7.6e8\n"      /* 11 */
    "[gear]\n"                                   /* 12 */
    "teeth = 70\n"                               /* 13 */
    "face_width_mm = 65\n"                       /* 14 */
    "support_stiffness_y_N_per_m = 8.8e8\n"      /* 15 */
    "support_stiffness_z_N_per_m = 8.8e8\n"      /* 16 */
    "[operation]\n"                              /* 17 */
    "pinion_speed_rpm = 300\n"                   /* 18 */
    "pinion_torque_N_m = 100\n"                  /* 19 */
    "[stiffness]\n"                              /* 20 */
    "model = harmonic\n"                         /* 21 */
    "mean_N_per_m = 4.9e8\n"                     /* 22 */
    "amplitude_N_per_m = 1.2e8\n";               /* 23 */

/* base_text with the first `from` replaced by `to` (NULL: none), then
 * `append`; written to `name`. */
static void write_case(const char *name, const char *from, const char *to, const char *append)
{
    static char text[16384];
    const char *at = from != NULL ? strstr(base_text, from) : NULL;
    if (from != NULL)
        assert_non_null(at);
    if (at != NULL)
        snprintf(text, sizeof text, "%.*s%s%s%s", (int)(at - base_text), base_text, to,
                 at + strlen(from), append ? append : "");
    else
        snprintf(text, sizeof text, "%s%s", base_text, append ? append : "");
    write_file(name, text);
}

/* Loads `name` and expects failure with exactly `message` and status st;
 * nothing may be returned. */
static void expect_error(const char *name, gd_status st, const char *message)
{
    gd_case_list list = {0};
    gd_error err;
    gd_error_init(&err);
    gd_status got = gd_casefile_load(name, &list, &err);
    if (strcmp(err.message, message) != 0)
        print_error("got      '%s'\nexpected '%s'\n", err.message, message);
    assert_string_equal(err.message, message);
    assert_int_equal(got, st);
    assert_int_equal(err.status, st);
    assert_int_equal(list.count, 0);
    assert_null(list.cases);
}

static void load_ok(const char *name, gd_case_list *list)
{
    gd_error err;
    gd_error_init(&err);
    gd_status st = gd_casefile_load(name, list, &err);
    if (st != GD_OK)
        print_error("%s\n", err.message);
    assert_int_equal(st, GD_OK);
    assert_int_equal(err.status, GD_OK);
}

/* ---- the paper's case file --------------------------------------------- */

static void check_paper_common(const gd_case_spec *c)
{
    assert_int_equal(c->teeth.pinion.teeth, 28);
    assert_int_equal(c->teeth.gear.teeth, 70);
    gd_assert_rel(c->teeth.normal_module_m, 4e-3, RTOL);
    gd_assert_rel(c->teeth.normal_pressure_angle_rad, 20 * DEG, RTOL);
    gd_assert_rel(c->teeth.pinion.face_width_m, 0.070, RTOL);
    gd_assert_rel(c->teeth.gear.face_width_m, 0.065, RTOL);
    gd_assert_rel(c->backlash_m, 100e-6, RTOL);
    assert_int_equal(c->projection, GD_PROJECTION_PITCH);
    gd_assert_rel(c->pinion.density_kg_per_m3, 7850, RTOL);
    gd_assert_rel(c->gear.density_kg_per_m3, 7850, RTOL);
    gd_assert_rel(c->pinion.mass_kg, 5.98, RTOL);
    gd_assert_rel(c->gear.mass_kg, 34.72, RTOL);
    gd_assert_rel(c->pinion.inertia_kg_m2, 0.0104, RTOL);
    gd_assert_rel(c->gear.inertia_kg_m2, 0.3762, RTOL);
    gd_assert_rel(c->pinion.support_k_y_N_per_m, 7.6e8, RTOL);
    gd_assert_rel(c->pinion.support_k_z_N_per_m, 7.6e8, RTOL);
    gd_assert_rel(c->gear.support_k_y_N_per_m, 8.8e8, RTOL);
    gd_assert_rel(c->gear.support_k_z_N_per_m, 8.8e8, RTOL);
    assert_true(c->pinion.support_c_y_N_s_per_m < 0 && c->gear.support_c_z_N_s_per_m < 0);
    gd_assert_rel(c->pinion_speed_rpm, 300, RTOL);
    assert_int_equal(c->stiffness.model, GD_STIFFNESS_HARMONIC);
    gd_assert_abs(c->stiffness.phase_rad, 0.0, 0.0);
    gd_assert_rel(c->mesh_damping_ratio, 0.05, RTOL);
    gd_assert_rel(c->support_damping_ratio, 0.02, RTOL);
    assert_true(c->mesh_damping_N_s_per_m < 0);
    assert_true(c->damping_in_backlash);   /* paper.ini keeps the paper's form */
    assert_int_equal(c->method, GD_METHOD_RK4);
    assert_int_equal(c->steps_per_mesh_period, 0);
    gd_assert_rel(c->t_end_s, 1.0, RTOL);
    gd_assert_rel(c->t_steady_s, 0.5, RTOL);
    assert_int_equal(c->start, GD_START_STATIC);
    assert_string_equal(c->source_path, GD_SOURCE_DIR "/examples/paper.ini");
}

static void test_paper_ini(void **state)
{
    (void)state;
    gd_case_list list = {0};
    load_ok(GD_SOURCE_DIR "/examples/paper.ini", &list);
    assert_int_equal(list.count, 6);
    const char *ids[6] = {"helix-10", "helix-18", "helix-25", "torque-100", "torque-200",
                          "torque-300"};
    const double helix[6] = {10, 18, 25, 10, 10, 10};
    const double mean[6] = {5.2e8, 4.9e8, 4.7e8, 5.2e8, 5.2e8, 5.2e8};
    const double amp[6] = {1.8e8, 1.2e8, 0.9e8, 1.8e8, 1.8e8, 1.8e8};
    const double torque[6] = {100, 100, 100, 100, 200, 300};
    for (size_t i = 0; i < 6; i++) {
        const gd_case_spec *c = &list.cases[i];
        assert_string_equal(c->id, ids[i]);
        assert_string_equal(c->study, i < 3 ? "helix" : "torque");
        check_paper_common(c);
        gd_assert_rel(c->teeth.helix_angle_rad, helix[i] * DEG, RTOL);
        gd_assert_rel(c->stiffness.mean_N_per_m, mean[i], RTOL);
        gd_assert_rel(c->stiffness.amplitude_N_per_m, amp[i], RTOL);
        gd_assert_rel(c->pinion_torque_N_m, torque[i], RTOL);
        assert_int_equal(gd_case_list_find(&list, ids[i]), (long)i);
    }
    gd_assert_rel(list.cases[2].teeth.helix_angle_rad, 0.43633231299858238, RTOL);
    assert_string_equal(list.cases[0].title,
                        "Helix-angle study (Table 1, Figure 2), pair.helix_angle_deg = 10");
    assert_string_equal(list.cases[5].title,
                        "Driving-torque study (Table 3), operation.pinion_torque_N_m = 300");
    assert_int_equal(gd_case_list_find(&list, "paper"), -1);   /* studies only */
    gd_case_list_fini(&list);
    assert_int_equal(list.count, 0);
    assert_null(list.cases);
}

/* ---- defaults and every key -------------------------------------------- */

static void test_defaults(void **state)
{
    (void)state;
    write_case("base.ini", NULL, NULL, NULL);
    gd_case_list list = {0};
    load_ok("base.ini", &list);
    assert_int_equal(list.count, 1);
    const gd_case_spec *c = &list.cases[0];
    assert_string_equal(c->id, "base");                 /* the file name without .ini */
    assert_string_equal(c->title, "test pair");
    assert_string_equal(c->study, "");
    assert_string_equal(c->source_path, "base.ini");
    gd_assert_rel(c->teeth.normal_module_m, 4e-3, RTOL);
    gd_assert_rel(c->teeth.helix_angle_rad, 18 * DEG, RTOL);
    gd_assert_rel(c->backlash_m, 1e-4, RTOL);
    /* The documented defaults. */
    gd_assert_rel(c->teeth.normal_pressure_angle_rad, 0.3490658503988659, RTOL);
    const gd_gear_teeth *t[2] = {&c->teeth.pinion, &c->teeth.gear};
    const gd_body_spec *b[2] = {&c->pinion, &c->gear};
    for (int i = 0; i < 2; i++) {
        assert_true(t[i]->profile_shift == 0.0);
        assert_true(t[i]->addendum_coeff == 1.0);
        assert_true(t[i]->dedendum_coeff == 1.25);
        assert_true(t[i]->bore_radius_m == 0.0);
        assert_true(b[i]->density_kg_per_m3 == 7850.0);
        assert_true(b[i]->mass_kg == 0.0);
        assert_true(b[i]->inertia_kg_m2 == 0.0);
        assert_true(b[i]->support_c_y_N_s_per_m == -1.0);
        assert_true(b[i]->support_c_z_N_s_per_m == -1.0);
    }
    assert_int_equal(c->projection, GD_PROJECTION_PITCH);
    assert_true(c->stiffness.phase_rad == 0.0);
    assert_true(c->stiffness.per_length_N_per_m2 == 0.0);
    assert_true(c->stiffness.c_m == 0.8);
    assert_true(c->stiffness.c_r == 1.0);
    assert_string_equal(c->stiffness.table_path, "");
    assert_true(c->mesh_damping_ratio == 0.05);
    assert_true(c->support_damping_ratio == 0.02);
    assert_true(c->mesh_damping_N_s_per_m == -1.0);
    assert_false(c->damping_in_backlash);   /* damping only in contact (README) */
    assert_true(c->torque_fluctuation_N_m == 0.0 && c->torque_order == 1.0);
    assert_int_equal(c->te_source, GD_TE_NONE);
    assert_int_equal(c->method, GD_METHOD_RK4);
    assert_int_equal(c->steps_per_mesh_period, 0);
    assert_true(c->t_end_s == 1.0);
    assert_true(c->t_steady_s == 0.5);
    assert_true(c->rtol == 1e-8);
    assert_true(c->atol == 1e-12);
    assert_int_equal(c->start, GD_START_STATIC);
    assert_int_equal(c->output_stride, 0);
    gd_case_list_fini(&list);
}

static void test_every_optional_key(void **state)
{
    (void)state;
    write_case("all.ini", "title = test pair\n",
               "id = my-case_1.0\n"
               "title = all keys\n",
               "[pair]\n"
               "normal_pressure_angle_deg = 22.5\n"
               "projection = line_of_action\n"
               "[pinion]\n"
               "profile_shift = 0.25\n"
               "addendum_coeff = 0.9\n"
               "dedendum_coeff = 1.4\n"
               "bore_diameter_mm = 20\n"
               "density_kg_per_m3 = 7800\n"
               "mass_kg = 6\n"
               "inertia_kg_m2 = 0.01\n"
               "support_damping_y_N_s_per_m = 1000\n"
               "support_damping_z_N_s_per_m = 0\n"
               "[gear]\n"
               "profile_shift = -0.25\n"
               "bore_diameter_mm = 50\n"
               "[stiffness]\n"
               "phase_deg = -90\n"
               "per_length_N_per_m2 = 1.5e10\n"
               "iso_c_m = 0.75\n"
               "iso_c_r = 0.9\n"
               "[damping]\n"
               "mesh_ratio = 0.1\n"
               "support_ratio = 0\n"
               "mesh_N_s_per_m = 2500\n"
               "in_backlash = false\n"
               "[solver]\n"
               "method = adaptive\n"
               "steps_per_mesh_period = 256\n"
               "t_end_s = 0.2\n"
               "t_steady_s = 0\n"
               "rtol = 1e-6\n"
               "atol = 1e-10\n"
               "start = zero\n"
               "output_stride = 4\n");
    gd_case_list list = {0};
    load_ok("all.ini", &list);
    assert_int_equal(list.count, 1);
    const gd_case_spec *c = &list.cases[0];
    assert_string_equal(c->id, "my-case_1.0");
    assert_string_equal(c->title, "all keys");
    gd_assert_rel(c->teeth.normal_pressure_angle_rad, 22.5 * DEG, RTOL);
    assert_int_equal(c->projection, GD_PROJECTION_LINE_OF_ACTION);
    gd_assert_rel(c->teeth.pinion.profile_shift, 0.25, RTOL);
    gd_assert_rel(c->teeth.gear.profile_shift, -0.25, RTOL);
    gd_assert_rel(c->teeth.pinion.addendum_coeff, 0.9, RTOL);
    gd_assert_rel(c->teeth.pinion.dedendum_coeff, 1.4, RTOL);
    gd_assert_rel(c->teeth.pinion.bore_radius_m, 0.010, RTOL);   /* diameter 20 mm */
    gd_assert_rel(c->teeth.gear.bore_radius_m, 0.025, RTOL);
    gd_assert_rel(c->pinion.density_kg_per_m3, 7800, RTOL);
    gd_assert_rel(c->pinion.mass_kg, 6, RTOL);
    gd_assert_rel(c->pinion.inertia_kg_m2, 0.01, RTOL);
    gd_assert_rel(c->pinion.support_c_y_N_s_per_m, 1000, RTOL);
    assert_true(c->pinion.support_c_z_N_s_per_m == 0.0);
    assert_true(c->gear.support_c_y_N_s_per_m == -1.0);          /* untouched */
    gd_assert_rel(c->stiffness.phase_rad, -PI / 2, RTOL);
    gd_assert_rel(c->stiffness.per_length_N_per_m2, 1.5e10, RTOL);
    gd_assert_rel(c->stiffness.c_m, 0.75, RTOL);
    gd_assert_rel(c->stiffness.c_r, 0.9, RTOL);
    gd_assert_rel(c->mesh_damping_ratio, 0.1, RTOL);
    assert_true(c->support_damping_ratio == 0.0);
    gd_assert_rel(c->mesh_damping_N_s_per_m, 2500, RTOL);
    assert_false(c->damping_in_backlash);
    assert_int_equal(c->method, GD_METHOD_ADAPTIVE);
    assert_int_equal(c->steps_per_mesh_period, 256);
    gd_assert_rel(c->t_end_s, 0.2, RTOL);
    assert_true(c->t_steady_s == 0.0);
    gd_assert_rel(c->rtol, 1e-6, RTOL);
    gd_assert_rel(c->atol, 1e-10, RTOL);
    assert_int_equal(c->start, GD_START_ZERO);
    assert_int_equal(c->output_stride, 4);
    gd_case_list_fini(&list);
}

/* Indentation, inline comments, CRLF, a byte-order mark, "auto", ':' as
 * the separator, and a 197-character line (the longest inih holds). */
static void test_syntax_accepted(void **state)
{
    (void)state;
    char line197[256];
    memset(line197, '#', 197);
    line197[197] = '\0';
    char text[8192];
    snprintf(text, sizeof text,
             "\xEF\xBB\xBF[case]\r\n"
             "  title = indented ; with a comment\r\n"
             "%s\r\n"
             "[pair]\r\n"
             "normal_module_mm: 4\r\n"
             "\thelix_angle_deg = 18  ; deg\r\n"
             "    backlash_um = 100\r\n"
             "[pinion]\nteeth = 28\nface_width_mm = 70\n"
             "support_stiffness_y_N_per_m = 7.6e8\nsupport_stiffness_z_N_per_m = 7.6e8\n"
             "[gear]\nteeth = 70\nface_width_mm = 65\n"
             "support_stiffness_y_N_per_m = 8.8e8\nsupport_stiffness_z_N_per_m = 8.8e8\n"
             "[ operation ]  ; spaces inside the brackets\n"
             "pinion_speed_rpm = 300\npinion_torque_N_m = 100\n"
             "[stiffness]\nmodel = harmonic\nmean_N_per_m = 4.9e8\namplitude_N_per_m = 0\n"
             "[solver]\nsteps_per_mesh_period = auto\noutput_stride = auto\n",
             line197);
    write_file("syntax.ini", text);
    gd_case_list list = {0};
    load_ok("syntax.ini", &list);
    assert_int_equal(list.count, 1);
    const gd_case_spec *c = &list.cases[0];
    assert_string_equal(c->title, "indented");
    gd_assert_rel(c->teeth.helix_angle_rad, 18 * DEG, RTOL);
    gd_assert_rel(c->backlash_m, 1e-4, RTOL);
    gd_assert_rel(c->pinion_speed_rpm, 300, RTOL);
    assert_true(c->stiffness.amplitude_N_per_m == 0.0);
    assert_int_equal(c->steps_per_mesh_period, 0);
    assert_int_equal(c->output_stride, 0);
    gd_case_list_fini(&list);
}

/* ---- studies ----------------------------------------------------------- */

static void test_studies(void **state)
{
    (void)state;
    write_case("st.ini", NULL, NULL,
               "[study a]\n"                                          /* 24 */
               "pinion.teeth = 20, 30\n"
               "gear.teeth = 60, 90\n"
               "[study b]\n"
               "title = explicit ids\n"
               "ids = soft, stiff, rigid\n"
               "pinion.support_stiffness_y_N_per_m = 1e8, 1e9, 1e10\n"
               "solver.t_end_s = 2, 3, 4\n"
               "case.title = one, two, three\n");
    gd_case_list list = {0};
    load_ok("st.ini", &list);
    assert_int_equal(list.count, 5);
    const char *ids[5] = {"a-20", "a-30", "soft", "stiff", "rigid"};
    for (size_t i = 0; i < 5; i++)
        assert_string_equal(list.cases[i].id, ids[i]);
    assert_int_equal(list.cases[1].teeth.pinion.teeth, 30);
    assert_int_equal(list.cases[1].teeth.gear.teeth, 90);
    assert_string_equal(list.cases[1].study, "a");
    assert_string_equal(list.cases[1].title, "test pair, pinion.teeth = 30");
    /* The other keys are the base case's. */
    gd_assert_rel(list.cases[1].teeth.helix_angle_rad, 18 * DEG, RTOL);
    gd_assert_rel(list.cases[1].pinion.support_k_y_N_per_m, 7.6e8, RTOL);
    gd_assert_rel(list.cases[4].pinion.support_k_y_N_per_m, 1e10, RTOL);
    gd_assert_rel(list.cases[4].t_end_s, 4, RTOL);
    assert_int_equal(list.cases[4].teeth.pinion.teeth, 28);
    assert_string_equal(list.cases[3].title, "two");
    assert_string_equal(list.cases[3].study, "b");
    assert_int_equal(gd_case_list_find(&list, "stiff"), 3);
    assert_int_equal(gd_case_list_find(&list, "base"), -1);
    gd_case_list_fini(&list);
}

/* The stiffness table is found beside the case file, not in the working
 * directory; a study can switch the model. */
static void test_table_beside_case_file(void **state)
{
    (void)state;
    gd_case_list list = {0};
    load_ok(GD_SOURCE_DIR "/tests/data/casefile/table.ini", &list);
    assert_int_equal(list.count, 2);
    assert_string_equal(list.cases[0].id, "model-table");
    assert_int_equal(list.cases[0].stiffness.model, GD_STIFFNESS_TABLE);
    assert_string_equal(list.cases[0].stiffness.table_path,
                        GD_SOURCE_DIR "/tests/data/casefile/k_table.csv");
    assert_int_equal(list.cases[1].stiffness.model, GD_STIFFNESS_ISO6336);
    gd_case_list_fini(&list);
}

/* ---- errors ------------------------------------------------------------ */

typedef struct {
    const char *from, *to, *append;
    const char *message;
} bad_case;

static void run_bad_cases(const bad_case *cases, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        write_case("bad.ini", cases[i].from, cases[i].to, cases[i].append);
        expect_error("bad.ini", GD_ERR_INPUT, cases[i].message);
    }
}

static void test_out_of_range(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        {"helix_angle_deg = 18", "helix_angle_deg = 95", NULL,
         "bad.ini:5: helix_angle_deg = 95: must be in [0, 45)"},
        {"helix_angle_deg = 18", "helix_angle_deg = 45", NULL,
         "bad.ini:5: helix_angle_deg = 45: must be in [0, 45)"},
        {"helix_angle_deg = 18", "helix_angle_deg = -1", NULL,
         "bad.ini:5: helix_angle_deg = -1: must be in [0, 45)"},
        {"helix_angle_deg = 18", "normal_pressure_angle_deg = 0\nhelix_angle_deg = 18", NULL,
         "bad.ini:5: normal_pressure_angle_deg = 0: must be in (0, 45)"},
        {"normal_module_mm = 4", "normal_module_mm = 0", NULL,
         "bad.ini:4: normal_module_mm = 0: must be > 0"},
        {"backlash_um = 100", "backlash_um = -5", NULL,
         "bad.ini:6: backlash_um = -5: must be >= 0"},
        {"teeth = 28", "teeth = 4", NULL, "bad.ini:8: teeth = 4: must be an integer in [5, 1000]"},
        {"teeth = 70", "teeth = 1001", NULL,
         "bad.ini:13: teeth = 1001: must be an integer in [5, 1000]"},
        {"face_width_mm = 65", "face_width_mm = -65", NULL,
         "bad.ini:14: face_width_mm = -65: must be > 0"},
        {"pinion_speed_rpm = 300", "pinion_speed_rpm = 0", NULL,
         "bad.ini:18: pinion_speed_rpm = 0: must be > 0"},
        {"pinion_torque_N_m = 100", "pinion_torque_N_m = nan", NULL,
         "bad.ini:19: pinion_torque_N_m = nan: must be a finite number"},
        {"mean_N_per_m = 4.9e8", "mean_N_per_m = 0", NULL,
         "bad.ini:22: mean_N_per_m = 0: must be > 0"},
        {NULL, NULL, "[pinion]\nmass_kg = 0\n", "bad.ini:25: mass_kg = 0: must be > 0"},
        {NULL, NULL, "[gear]\ninertia_kg_m2 = -1\n", "bad.ini:25: inertia_kg_m2 = -1: must be > 0"},
        {NULL, NULL, "[gear]\ndensity_kg_per_m3 = 0\n",
         "bad.ini:25: density_kg_per_m3 = 0: must be > 0"},
        {NULL, NULL, "[damping]\nmesh_ratio = 1\n",
         "bad.ini:25: mesh_ratio = 1: must be in [0, 1)"},
        {NULL, NULL, "[damping]\nsupport_ratio = -0.01\n",
         "bad.ini:25: support_ratio = -0.01: must be in [0, 1)"},
        {NULL, NULL, "[solver]\nsteps_per_mesh_period = 99\n",
         "bad.ini:25: steps_per_mesh_period = 99: must be 'auto' or an integer >= 100"},
        {NULL, NULL, "[solver]\nsteps_per_mesh_period = 128.5\n",
         "bad.ini:25: steps_per_mesh_period = 128.5: must be 'auto' or an integer >= 100"},
        {NULL, NULL, "[solver]\noutput_stride = 0\n",
         "bad.ini:25: output_stride = 0: must be 'auto' or an integer >= 1"},
        {NULL, NULL, "[solver]\nt_end_s = 0\n", "bad.ini:25: t_end_s = 0: must be > 0"},
        {NULL, NULL, "[solver]\nrtol = 0\n", "bad.ini:25: rtol = 0: must be > 0"},
        {NULL, NULL, "[solver]\natol = -1e-12\n", "bad.ini:25: atol = -1e-12: must be > 0"},
        {NULL, NULL, "[solver]\nt_steady_s = -0.1\n",
         "bad.ini:25: t_steady_s = -0.1: must be >= 0"},
        /* Checked after the whole file: t_steady_s < t_end_s. */
        {NULL, NULL, "[solver]\nt_steady_s = 2\nt_end_s = 1.5\n",
         "bad.ini:25: t_steady_s = 2: must be in [0, t_end_s) = [0, 1.5)"},
        {NULL, NULL, "[solver]\nt_end_s = 0.3\n",
         "bad.ini:25: t_end_s = 0.3: must be > t_steady_s = 0.5 (its default)"},
        {"amplitude_N_per_m = 1.2e8", "amplitude_N_per_m = 4.9e8", NULL,
         "bad.ini:23: amplitude_N_per_m = 4.9e+08: must be < mean_N_per_m = 4.9e+08, else "
         "k = mean + amplitude cos(2 pi t / T_m) reaches 0"},
    };
    run_bad_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_not_a_number(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        {"face_width_mm = 70", "face_width_mm = 6O", NULL,
         "bad.ini:9: face_width_mm = 6O: not a number"},
        {"face_width_mm = 70", "face_width_mm =", NULL,
         "bad.ini:9: face_width_mm = : not a number"},
        {"face_width_mm = 70", "face_width_mm = 70 mm", NULL,
         "bad.ini:9: face_width_mm = 70 mm: not a number"},
        {"face_width_mm = 70", "face_width_mm = 7,0", NULL,
         "bad.ini:9: face_width_mm = 7,0: not a number"},
        {"face_width_mm = 70", "face_width_mm = 0x46", NULL,
         "bad.ini:9: face_width_mm = 0x46: not a number"},
        {"face_width_mm = 70", "face_width_mm = nan", NULL,
         "bad.ini:9: face_width_mm = nan: must be a finite number"},
        {"face_width_mm = 70", "face_width_mm = inf", NULL,
         "bad.ini:9: face_width_mm = inf: must be a finite number"},
        {"face_width_mm = 70", "face_width_mm = 1e999", NULL,
         "bad.ini:9: face_width_mm = 1e999: must be a finite number"},
        {"teeth = 28", "teeth = 28.0", NULL, "bad.ini:8: teeth = 28.0: not an integer"},
        {"teeth = 28", "teeth = twenty", NULL, "bad.ini:8: teeth = twenty: not a number"},
        {"teeth = 28", "teeth = 99999999999999999999", NULL,
         "bad.ini:8: teeth = 99999999999999999999: must be an integer in [5, 1000]"},
        /* Above the int cap (1e9) but inside a long: still the key's own range. */
        {"teeth = 28", "teeth = 2147483648", NULL,
         "bad.ini:8: teeth = 2147483648: must be an integer in [5, 1000]"},
        {NULL, NULL, "[solver]\nsteps_per_mesh_period = 2000000000\n",
         "bad.ini:25: steps_per_mesh_period = 2000000000: too large (at most 1000000000)"},
        {NULL, NULL, "[solver]\nsteps_per_mesh_period = many\n",
         "bad.ini:25: steps_per_mesh_period = many: must be 'auto' or an integer >= 100"},
        {"model = harmonic", "model = harmonik", NULL,
         "bad.ini:21: model = harmonik: must be one of harmonic, contact_line, iso6336, table, "
         "paper_literal, potential_energy; did you mean 'harmonic'?"},
        {NULL, NULL, "[pair]\nprojection = normal\n",
         "bad.ini:25: projection = normal: must be one of pitch, line_of_action"},
        {NULL, NULL, "[solver]\nmethod = rk45\n",
         "bad.ini:25: method = rk45: must be one of rk4, adaptive; did you mean 'rk4'?"},
        {NULL, NULL, "[damping]\nin_backlash = yes\n",
         "bad.ini:25: in_backlash = yes: must be true or false"},
        {"title = test pair", "id = my case", NULL,
         "bad.ini:2: id = my case: may contain only A-Z a-z 0-9 . _ - (it becomes a folder name)"},
        {"title = test pair", "id = ..", NULL,
         "bad.ini:2: id = ..: '.' and '..' are not folder names"},
    };
    run_bad_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_unknown_names(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        {"helix_angle_deg = 18", "helix_angel_deg = 18", NULL,
         "bad.ini:5: unknown key 'helix_angel_deg' in [pair]; did you mean 'helix_angle_deg'?"},
        {"face_width_mm = 70", "face_width = 70", NULL,
         "bad.ini:9: unknown key 'face_width' in [pinion]; did you mean 'face_width_mm'?"},
        {"backlash_um = 100", "backlash_um = 100\nfrobnicate = 1", NULL,
         "bad.ini:7: unknown key 'frobnicate' in [pair]"},
        {"backlash_um = 100", "backlash_um = 100\nteeth = 28", NULL,
         "bad.ini:7: unknown key 'teeth' in [pair]; it belongs in [pinion] and [gear]"},
        {"[pinion]", "[pinon]", NULL, "bad.ini:7: unknown section [pinon]; did you mean [pinion]?"},
        {"[gear]", "[Gear]", NULL, "bad.ini:12: unknown section [Gear]; did you mean [gear]?"},
        {NULL, NULL, "[studdy helix]\n",
         "bad.ini:24: unknown section [studdy helix]; the sections are [case], [pair], [pinion], "
         "[gear], [operation], [stiffness], [damping], [excitation], [solver], [analysis], "
         "[study NAME], [sensitivity], [sweep NAME], [montecarlo NAME], [review], [reproduces] "
         "and [report]"},
        {NULL, NULL, "[foo]\n",
         "bad.ini:24: unknown section [foo]; the sections are [case], [pair], [pinion], [gear], "
         "[operation], [stiffness], [damping], [excitation], [solver], [analysis], "
         "[study NAME], [sensitivity], [sweep NAME], [montecarlo NAME], [review], [reproduces] "
         "and [report]"},
    };
    run_bad_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_missing_keys(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        {"backlash_um = 100\n", "", NULL, "bad.ini: missing key backlash_um in [pair]"},
        {"teeth = 70\n", "", NULL, "bad.ini: missing key teeth in [gear]"},
        {"model = harmonic\n", "", NULL, "bad.ini: missing key model in [stiffness]"},
        {"mean_N_per_m = 4.9e8\n", "", NULL,
         "bad.ini: missing key mean_N_per_m in [stiffness] (stiffness model harmonic needs it)"},
        {"model = harmonic", "model = table", NULL,
         "bad.ini: missing key table_file in [stiffness] (stiffness model table needs it)"},
        /* A study case lacks it too: the message points at the study. */
        {"helix_angle_deg = 18\n", "", "[study t]\noperation.pinion_torque_N_m = 1, 2\n",
         "bad.ini:23: study 't': missing key helix_angle_deg in [pair]; set it in [pair] or vary "
         "it in the study"},
    };
    run_bad_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_bad_lines(void **state)
{
    (void)state;
    char longline[300];
    memset(longline, 'x', 198);
    memcpy(longline, "title = ", 8);
    longline[198] = '\n';
    longline[199] = '\0';
    const bad_case cases[] = {
        {"title = test pair\n", longline, NULL,
         "bad.ini:2: line is longer than the 197 characters allowed"},
        {NULL, NULL, "no equals sign\n",
         "bad.ini:24: no equals sign: expected key = value, a [section] or a comment"},
        {NULL, NULL, "[solver\n", "bad.ini:24: [solver: missing ']' of the section header"},
        {NULL, NULL, "[solver] t_end_s = 1\n",
         "bad.ini:24: [solver] t_end_s = 1: text after the section header"},
        {NULL, NULL, "= 5\n", "bad.ini:24: = 5: missing key name before '='"},
        {"[case]\n", "", NULL, "bad.ini:1: key 'title' comes before any [section]"},
        {"backlash_um = 100", "backlash_um = 100\nhelix_angle_deg = 20", NULL,
         "bad.ini:7: helix_angle_deg is set twice in [pair] (first at line 5)"},
        /* The first error wins: line 5 before line 9. */
        {"helix_angle_deg = 18", "helix_angle_deg = 50", "[pinion]\nteeth = 2\n",
         "bad.ini:5: helix_angle_deg = 50: must be in [0, 45)"},
    };
    run_bad_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_bad_studies(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        {NULL, NULL,
         "[study helix]\npair.helix_angle_deg = 10, 18, 25\n"
         "stiffness.mean_N_per_m = 5.2e8, 4.9e8\n",
         "bad.ini:26: study 'helix': pair.helix_angle_deg has 3 values but stiffness.mean_N_per_m "
         "has 2; all lists of a study must have the same length"},
        {NULL, NULL, "[study helix]\nids = a, b\npair.helix_angle_deg = 10, 18, 25\n",
         "bad.ini:26: study 'helix': ids has 2 values but pair.helix_angle_deg has 3; all lists "
         "of a study must have the same length"},
        /* Overrides go through the key's own rules and name the study line. */
        {NULL, NULL, "[study helix]\ntitle = x\npair.helix_angle_deg = 10, 95, 25\n",
         "bad.ini:26: study 'helix': pair.helix_angle_deg = 95: must be in [0, 45)"},
        {NULL, NULL, "[study t]\npinion.teeth = 20, 2O\n",
         "bad.ini:25: study 't': pinion.teeth = 2O: not a number"},
        {NULL, NULL, "[study t]\nsolver.t_steady_s = 0.2, 1.2\n",
         "bad.ini:25: study 't': solver.t_steady_s = 1.2: must be in [0, t_end_s) = [0, 1)"},
        /* Both keys written, only one varied: the study's line is the cause. */
        {NULL, NULL, "[solver]\nt_steady_s = 0.5\n[study t]\nsolver.t_end_s = 1, 0.25\n",
         "bad.ini:27: study 't': solver.t_end_s = 0.25: must be > t_steady_s = 0.5"},
        {NULL, NULL, "[study k]\nstiffness.mean_N_per_m = 4.9e8, 1e8\n",
         "bad.ini:25: study 'k': stiffness.mean_N_per_m = 1e+08: must be > amplitude_N_per_m = "
         "1.2e+08, else k = mean + amplitude cos(2 pi t / T_m) reaches 0"},
        {NULL, NULL, "[study t]\nstiffness.table_file = k.csv\n",
         "bad.ini:25: study 't': stiffness.table_file = k.csv: cannot open 'k.csv': No such file "
         "or directory"},
        {NULL, NULL, "[study empty]\ntitle = nothing varied\n[solver]\nt_end_s = 2\n",
         "bad.ini:24: study 'empty' varies no key; add a list such as "
         "pair.helix_angle_deg = 10, 18, 25"},
        {NULL, NULL, "[study empty]\n",
         "bad.ini:24: study 'empty' varies no key; add a list such as "
         "pair.helix_angle_deg = 10, 18, 25"},
        {NULL, NULL, "[study]\n", "bad.ini:24: [study] needs a name, as in [study helix]"},
        {NULL, NULL, "[study a b]\n",
         "bad.ini:24: study name 'a b': may contain only A-Z a-z 0-9 . _ - (it becomes a folder "
         "name)"},
        {NULL, NULL, "[study a]\npinion.teeth = 20\n[study a]\n",
         "bad.ini:26: study 'a' is defined twice (first at line 24)"},
        {NULL, NULL, "[study a]\npinion.teeth = 20, 30, 20\n",
         "bad.ini:24: study 'a': case id 'a-20' is used twice"},
        {NULL, NULL,
         "[study a]\nids = x, y\npinion.teeth = 20, 30\n[study b]\nids = y\ngear.teeth = 80\n",
         "bad.ini:28: study 'b': case id 'y' is used twice (also in study 'a')"},
        {NULL, NULL, "[study a]\nstiffness.mean_N_per_m = 1e+8\n",
         "bad.ini:25: study 'a': case id 'a-1e+8' (made from the study name and the value of "
         "stiffness.mean_N_per_m) may contain only A-Z a-z 0-9 . _ - (it becomes a folder name); "
         "name the cases with ids = ..."},
        {NULL, NULL, "[study a]\nids = ok, not ok\npinion.teeth = 20, 30\n",
         "bad.ini:25: study 'a': ids = ok, not ok: 'not ok' may contain only A-Z a-z 0-9 . _ - "
         "(it becomes a folder name)"},
        {NULL, NULL, "[study a]\npinion.teeth = 20, , 30\n",
         "bad.ini:25: study 'a': pinion.teeth = 20, , 30: value 2 is empty"},
        {NULL, NULL, "[study a]\npinion.teeth =\n",
         "bad.ini:25: study 'a': pinion.teeth has no values"},
        {NULL, NULL, "[study a]\npinion.teeth = 20\npinion.teeth = 30\n",
         "bad.ini:26: study 'a': pinion.teeth is set twice (first at line 25)"},
        {NULL, NULL, "[study a]\ncase.id = x\n",
         "bad.ini:25: study 'a': case.id cannot be varied; name the cases with ids = ..."},
        {NULL, NULL, "[study a]\npair.helix_angel_deg = 10\n",
         "bad.ini:25: unknown key 'pair.helix_angel_deg' in [study a]; did you mean "
         "'pair.helix_angle_deg'?"},
        {NULL, NULL, "[study a]\nhelix_angle_deg = 10\n",
         "bad.ini:25: unknown key 'helix_angle_deg' in [study a]; did you mean "
         "'pair.helix_angle_deg'?"},
        {NULL, NULL, "[study a]\nwhatever = 10\n",
         "bad.ini:25: unknown key 'whatever' in [study a]; a study takes section.key = v1, v2, "
         "..., ids and title"},
    };
    run_bad_cases(cases, sizeof cases / sizeof cases[0]);
}

static void test_files(void **state)
{
    (void)state;
    expect_error("nope.ini", GD_ERR_IO, "nope.ini: cannot open: No such file or directory");
    assert_int_equal(mkdir("folder.ini", 0700), 0);
    expect_error("folder.ini", GD_ERR_INPUT, "folder.ini: is a directory, not a regular file");
    /* A missing or unreadable stiffness table is a case-file error. */
    write_case("bad.ini", "model = harmonic", "model = table\ntable_file = k.csv", NULL);
    expect_error("bad.ini", GD_ERR_INPUT,
                 "bad.ini:22: table_file = k.csv: cannot open 'k.csv': No such file or directory");
    assert_int_equal(mkdir("sub", 0700), 0);
    write_case("sub/t.ini", "model = harmonic", "model = table\ntable_file = .", NULL);
    expect_error("sub/t.ini", GD_ERR_INPUT,
                 "sub/t.ini:22: table_file = .: 'sub/.' is a directory, not a regular file");
    /* The id from a file name that is not a valid id. */
    write_case("my case.ini", NULL, NULL, NULL);
    expect_error("my case.ini", GD_ERR_INPUT,
                 "my case.ini: case id 'my case' (from the file name) may contain only A-Z a-z "
                 "0-9 . _ - (it becomes a folder name); set id in [case]");
    /* ... which [case] id fixes; the id of sub/x.ini is x. */
    write_case("my case.ini", "title = test pair", "id = mine", NULL);
    gd_case_list list = {0};
    load_ok("my case.ini", &list);
    assert_string_equal(list.cases[0].id, "mine");
    gd_case_list_fini(&list);
    write_case("sub/x.ini", NULL, NULL, NULL);
    load_ok("sub/x.ini", &list);
    assert_string_equal(list.cases[0].id, "x");
    gd_case_list_fini(&list);
}

/* ---- [sensitivity] and overrides (gd_audit's helper) ----------------- */

static void test_sensitivity_section(void **state)
{
    (void)state;
    gd_case_list list = {0};
    load_ok(GD_SOURCE_DIR "/examples/paper.ini", &list);
    assert_int_equal(list.n_sensitivity, 8);
    const gd_sensitivity_variation *v = list.sensitivity;
    assert_string_equal(v[0].key[0], "damping.mesh_ratio");
    assert_string_equal(v[0].value[0], "0.10");
    assert_string_equal(v[0].study, "");
    assert_int_equal(v[5].n_keys, 2);
    assert_string_equal(v[5].text, "solver.t_end_s = 2.0 & solver.t_steady_s = 1.0");
    assert_string_equal(v[6].study, "helix");
    assert_int_equal(v[7].n_keys, 3);
    assert_string_equal(v[7].key[2], "stiffness.amplitude_N_per_m");
    assert_true(gd_sensitivity_variation_applies(&v[7], &list.cases[4]));    /* torque-200 */
    assert_false(gd_sensitivity_variation_applies(&v[7], &list.cases[1]));   /* helix-18 */
    assert_true(gd_sensitivity_variation_applies(&v[0], &list.cases[1]));
    gd_case_list_fini(&list);
    assert_null(list.sensitivity);
    assert_int_equal(list.n_sensitivity, 0);

    /* Several entries may start with the same key (a step each way). */
    write_case("sens.ini", NULL, NULL,
               "[sensitivity]\ndamping.mesh_ratio = 0.1\ndamping.mesh_ratio = 0.025\n");
    load_ok("sens.ini", &list);
    assert_int_equal(list.n_sensitivity, 2);
    assert_int_equal(list.sensitivity[1].line, 26);
    gd_case_list_fini(&list);

    const struct {
        const char *append, *message;
    } bad[] = {
        {"[sensitivity]\ndamping.mesh_rato = 0.1\n",
         "bad.ini:25: [sensitivity]: unknown key 'damping.mesh_rato'; an entry is section.key = "
         "value, several joined with '&' (pair.helix_angle_deg = 18 & stiffness.mean_N_per_m = "
         "4.9e8)"},
        {"[sensitivity]\ndamping.mesh_ratio = 1.5\n",
         "bad.ini:25: mesh_ratio = 1.5: must be in [0, 1)"},
        {"[sensitivity]\nsolver.t_end_s = 2 & t_steady\n",
         "bad.ini:25: [sensitivity]: 't_steady' after '&' is not section.key = value"},
        {"[sensitivity]\nsolver.t_end_s = 2 & solver.t_end_s = 3\n",
         "bad.ini:25: [sensitivity]: solver.t_end_s appears twice in one entry"},
        {"[sensitivity]\ncase.id = x\n", "bad.ini:25: [sensitivity]: case.id cannot be varied"},
        {"[sensitivity]\nsolver.t_steady_s = 1.5\n",
         "bad.ini:25: [sensitivity]: solver.t_steady_s = 1.5: on case 'bad' t_steady_s = 1.5 is "
         "not before t_end_s = 1; change both in one entry (solver.t_end_s = 2.0 & "
         "solver.t_steady_s = 1.0)"},
        {"[sensitivity]\nstiffness.amplitude_N_per_m = 5e8\n",
         "bad.ini:25: [sensitivity]: stiffness.amplitude_N_per_m = 5e8: on case 'bad' "
         "amplitude_N_per_m = 5e+08 is not below mean_N_per_m = 4.9e+08"},
        {"[sensitivity helix]\ndamping.mesh_ratio = 0.1\n",
         "bad.ini:25: [sensitivity helix]: no study 'helix' in the file"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        write_case("bad.ini", NULL, NULL, bad[i].append);
        expect_error("bad.ini", GD_ERR_INPUT, bad[i].message);
    }
}

static void test_apply_override(void **state)
{
    (void)state;
    gd_case_list list = {0};
    load_ok(GD_SOURCE_DIR "/examples/paper.ini", &list);
    gd_case_spec c = list.cases[1];   /* helix-18 */
    gd_error err = {0};
    assert_int_equal(gd_casefile_apply_override(&c, "damping.mesh_ratio", "0.1", &err), GD_OK);
    gd_assert_rel(c.mesh_damping_ratio, 0.1, 1e-15);
    assert_int_equal(gd_casefile_apply_override(&c, "pair.helix_angle_deg", "25", &err), GD_OK);
    gd_assert_rel(c.teeth.helix_angle_rad, 25.0 * DEG, 1e-15);
    assert_int_equal(gd_casefile_apply_override(&c, "pair.projection", "line_of_action", &err),
                     GD_OK);
    assert_int_equal(c.projection, GD_PROJECTION_LINE_OF_ACTION);
    assert_int_equal(gd_casefile_apply_override(&c, "solver.steps_per_mesh_period", "auto", &err),
                     GD_OK);
    assert_int_equal(c.steps_per_mesh_period, 0);

    /* Errors name the key, the value and the rule, and leave c as it was. */
    const gd_case_spec before = c;
    gd_error e1 = {0};
    assert_int_equal(gd_casefile_apply_override(&c, "damping.mesh_ratio", "2", &e1), GD_ERR_INPUT);
    char want[GD_PATH_MAX + 64];
    snprintf(want, sizeof want, "%s: damping.mesh_ratio = 2: must be in [0, 1)", c.source_path);
    assert_string_equal(e1.message, want);
    gd_error e2 = {0};
    assert_int_equal(gd_casefile_apply_override(&c, "damping.ratio", "0.1", &e2), GD_ERR_INPUT);
    assert_non_null(strstr(e2.message, "unknown key 'damping.ratio'"));
    gd_error e3 = {0};
    assert_int_equal(gd_casefile_apply_override(&c, "case.id", "x", &e3), GD_ERR_INPUT);
    assert_non_null(strstr(e3.message, "case.id cannot be changed"));
    assert_memory_equal(&c, &before, sizeof c);
    gd_case_list_fini(&list);
}

static void test_format_value(void **state)
{
    (void)state;
    gd_case_list list = {0};
    load_ok(GD_SOURCE_DIR "/examples/paper.ini", &list);
    const gd_case_spec *c = &list.cases[1];   /* helix-18 */
    const struct {
        const char *key, *text;
    } want[] = {
        {"pair.helix_angle_deg", "18"},       {"pair.backlash_um", "100"},
        {"pair.projection", "pitch"},         {"pinion.teeth", "28"},
        {"pinion.mass_kg", "5.98"},           {"gear.support_damping_y_N_s_per_m", "derived"},
        {"damping.mesh_ratio", "0.05"},       {"damping.in_backlash", "true"},
        {"damping.mesh_N_s_per_m", "derived"}, {"stiffness.model", "harmonic"},
        {"stiffness.mean_N_per_m", "490000000"}, {"solver.method", "rk4"},
        {"solver.steps_per_mesh_period", "auto"}, {"solver.start", "static"},
        {"solver.t_steady_s", "0.5"},         {"operation.pinion_torque_N_m", "100"},
        {"case.id", "helix-18"},
    };
    char buf[128];
    gd_error err = {0};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        assert_int_equal(gd_casefile_format_value(c, want[i].key, buf, sizeof buf, &err), GD_OK);
        if (strcmp(buf, want[i].text) != 0)
            print_error("%s: got '%s'\n", want[i].key, buf);
        assert_string_equal(buf, want[i].text);
    }
    /* The text applies back to the same value. */
    gd_case_spec copy = *c;
    assert_int_equal(gd_casefile_format_value(c, "pair.helix_angle_deg", buf, sizeof buf, &err),
                     GD_OK);
    copy.teeth.helix_angle_rad = 0.0;
    assert_int_equal(gd_casefile_apply_override(&copy, "pair.helix_angle_deg", buf, &err), GD_OK);
    gd_assert_rel(copy.teeth.helix_angle_rad, c->teeth.helix_angle_rad, 1e-15);
    gd_error e2 = {0};
    assert_int_equal(gd_casefile_format_value(c, "pair.nothing", buf, sizeof buf, &e2),
                     GD_ERR_INPUT);
    assert_string_equal(buf, "");
    gd_case_list_fini(&list);
}

/* Where each value of each case came from (examples/paper.ini: [pair]
 * helix_angle_deg at line 17, [pinion] teeth 22, [operation] torque 46,
 * [stiffness] model 53 and mean 54; the helix study's lists at 85-87, the
 * torque study's at 93). */
static void expect_origin(const gd_case_list *l, size_t i, const char *key, int line, bool study)
{
    int got = -1;
    bool from_study = !study;
    assert_true(gd_case_list_origin(l, i, key, &got, &from_study));
    if (got != line || from_study != study)
        print_error("case %zu %s: line %d%s, expected %d%s\n", i, key, got,
                    from_study ? " (study)" : "", line, study ? " (study)" : "");
    assert_int_equal(got, line);
    assert_true(from_study == study);
}

static void test_origins(void **state)
{
    (void)state;
    gd_case_list list = {0};
    load_ok(GD_SOURCE_DIR "/examples/paper.ini", &list);
    assert_int_equal(list.count, 6);
    for (size_t i = 0; i < 6; i++) {
        const bool helix = i < 3;
        expect_origin(&list, i, "pair.helix_angle_deg", helix ? 85 : 17, helix);
        expect_origin(&list, i, "stiffness.mean_N_per_m", helix ? 86 : 54, helix);
        expect_origin(&list, i, "operation.pinion_torque_N_m", helix ? 46 : 93, !helix);
        expect_origin(&list, i, "pinion.teeth", 22, false);
        expect_origin(&list, i, "stiffness.model", 53, false);
        expect_origin(&list, i, "pinion.profile_shift", 0, false);   /* not written */
    }
    int line = 7;
    bool from_study = true;
    assert_false(gd_case_list_origin(&list, 0, "pinion.teef", &line, &from_study));
    assert_int_equal(line, 0);
    assert_false(from_study);
    gd_case_list_fini(&list);
    assert_null(list.origins);

    /* A file without studies: one case, every origin a line of its own. */
    write_file("origins.ini", base_text);
    load_ok("origins.ini", &list);
    assert_int_equal(list.count, 1);
    expect_origin(&list, 0, "pair.normal_module_mm", 4, false);
    expect_origin(&list, 0, "gear.teeth", 13, false);
    expect_origin(&list, 0, "stiffness.amplitude_N_per_m", 23, false);
    expect_origin(&list, 0, "solver.t_end_s", 0, false);   /* the default */
    gd_case_list_fini(&list);

    /* A list built by hand has no origins: every key reads as not written. */
    gd_case_spec spec;
    gd_case_spec_defaults(&spec);
    gd_case_list hand = {.count = 1, .cases = &spec};
    assert_true(gd_case_list_origin(&hand, 0, "solver.t_end_s", &line, &from_study));
    assert_int_equal(line, 0);
    assert_false(from_study);
}

/* Writes n bytes (NULs allowed) to name. */
static void write_bytes(const char *name, const char *bytes, size_t n)
{
    FILE *f = fopen(name, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, n, f), n);
    fclose(f);
}

/* Only regular files of at most 1 MiB are read, every line UTF-8 without
 * NUL bytes; each refusal is one line naming the file (and the line). */
static void test_not_text_files(void **state)
{
    (void)state;
    expect_error("/dev/null", GD_ERR_INPUT, "/dev/null: is a character device, not a regular file");
    expect_error("/dev/zero", GD_ERR_INPUT, "/dev/zero: is a character device, not a regular file");
    /* A FIFO without a writer: refused at once, not waited on. */
    assert_int_equal(mkfifo("pipe.ini", 0600), 0);
    expect_error("pipe.ini", GD_ERR_INPUT, "pipe.ini: is a FIFO, not a regular file");
    /* An empty regular file is read as before: its first missing key. */
    write_bytes("empty.ini", "", 0);
    expect_error("empty.ini", GD_ERR_INPUT, "empty.ini: missing key normal_module_mm in [pair]");
    /* 2 MiB: refused by its size before a byte is parsed; 1 MiB exactly is
     * read (and is then a comment-only file). */
    static char big[2u << 20];
    memset(big, '#', sizeof big);
    for (size_t i = 79; i < sizeof big; i += 80)
        big[i] = '\n';
    write_bytes("big.ini", big, sizeof big);
    expect_error("big.ini", GD_ERR_INPUT, "big.ini: is 2097152 bytes; at most 1048576 (1 MiB) are read");
    write_bytes("mib.ini", big, 1u << 20);
    expect_error("mib.ini", GD_ERR_INPUT, "mib.ini: missing key normal_module_mm in [pair]");

    /* A NUL byte at line 3, column 4. */
    char text[4096];
    int n = snprintf(text, sizeof text, "%s", base_text);
    text[strlen("[case]\ntitle = test pair\n") + 3] = '\0';
    write_bytes("nul.ini", text, (size_t)n);
    expect_error("nul.ini", GD_ERR_INPUT, "nul.ini:3: a NUL byte at column 4: not a text file");

    /* Invalid UTF-8 in the title (line 2): a lead byte with no continuation,
     * overlong forms, a surrogate, a code point above U+10FFFF, a stray
     * continuation byte, a sequence cut by the end of the line. */
    const struct { const char *title, *bytes; } bad[] = {
        {"title = a\xC3\x28", "0xC3 0x28"},
        {"title = a\xC0\xAF", "0xC0 0xAF"},
        {"title = a\xE0\x80\xAF", "0xE0 0x80 0xAF"},
        {"title = a\xF0\x80\x80\xAF", "0xF0 0x80 0x80 0xAF"},
        {"title = a\xED\xA0\x80", "0xED 0xA0 0x80"},
        {"title = a\xF4\x90\x80\x80", "0xF4 0x90 0x80 0x80"},
        {"title = a\x80z", "0x80 0x7A"},
        {"title = a\xE2\x82", "0xE2 0x82"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        write_case("utf.ini", "title = test pair", bad[i].title, NULL);
        char want[256];
        snprintf(want, sizeof want,
                 "utf.ini:2: invalid UTF-8 at column 10 (bytes %s): the file must be UTF-8 text",
                 bad[i].bytes);
        expect_error("utf.ini", GD_ERR_INPUT, want);
    }
    /* Valid UTF-8 is read as it is: 2-, 3- and 4-byte characters. */
    write_case("ok.ini", "title = test pair", "title = Zahnr\xC3\xA4" "der \xE2\x80\x94 \xF0\x9F\x94\xA7", NULL);
    gd_case_list list = {0};
    load_ok("ok.ini", &list);
    assert_string_equal(list.cases[0].title, "Zahnr\xC3\xA4" "der \xE2\x80\x94 \xF0\x9F\x94\xA7");
    gd_case_list_fini(&list);
}

/* The line-length limit stops reading at the first byte too many: the rest
 * of a 900 kB line is never read. */
static void test_line_limit_stops_reading(void **state)
{
    (void)state;
    static char line[900000];
    memset(line, 'x', sizeof line);
    write_bytes("long.ini", line, sizeof line);
    FILE *f = NULL;
    char why[160];
    assert_int_equal(gd_text_file_open("long.ini", &f, why, sizeof why), GD_OK);
    char buf[198];
    size_t len = 0, bytes = 0, column = 0;
    assert_int_equal(gd_text_file_read_line(f, buf, 197, &len, &bytes, &column), GD_TEXT_TOO_LONG);
    assert_int_equal(bytes, 198);
    assert_int_equal(ftell(f), 198);
    fclose(f);
    expect_error("long.ini", GD_ERR_INPUT, "long.ini:1: line is longer than the 197 characters allowed");
}

/* ---- a [sensitivity] entry that switches the stiffness model ---------- */

/* An entry that switches to a model needing keys the case does not set is
 * refused at load time, like a study that does the same, naming the entry's
 * line and the missing key (it used to be accepted, and the variation failed
 * only when the report ran it). */
static void test_sensitivity_model_needs_keys(void **state)
{
    (void)state;
    write_case("bad.ini", NULL, NULL, "[sensitivity]\nstiffness.model = table\n");
    expect_error("bad.ini", GD_ERR_INPUT,
                 "bad.ini:25: [sensitivity]: stiffness.model = table: on case 'bad' missing key "
                 "table_file in [stiffness] (stiffness model table needs it); set it in "
                 "[stiffness] or join stiffness.table_file = ... to the entry with '&'");
    write_case("bad.ini", "model = harmonic\nmean_N_per_m = 4.9e8\namplitude_N_per_m = 1.2e8\n",
               "model = iso6336\n", "[sensitivity]\nstiffness.model = harmonic\n");
    expect_error("bad.ini", GD_ERR_INPUT,
                 "bad.ini:23: [sensitivity]: stiffness.model = harmonic: on case 'bad' missing "
                 "key mean_N_per_m in [stiffness] (stiffness model harmonic needs it); set it in "
                 "[stiffness] or join stiffness.mean_N_per_m = ... to the entry with '&'");

    /* The key in the entry, or in the case, is enough. */
    write_file("k.csv", "5e8\n5.5e8\n6e8\n5.5e8\n");
    write_case("ok.ini", NULL, NULL,
               "[sensitivity]\nstiffness.model = table & stiffness.table_file = k.csv\n");
    gd_case_list list = {0};
    load_ok("ok.ini", &list);
    assert_int_equal(list.n_sensitivity, 1);
    assert_int_equal(list.sensitivity[0].n_keys, 2);
    gd_case_list_fini(&list);
    write_case("ok.ini", "model = harmonic\n", "model = iso6336\n",
               "[sensitivity]\nstiffness.model = harmonic\n");
    load_ok("ok.ini", &list);
    assert_int_equal(list.n_sensitivity, 1);
    gd_case_list_fini(&list);
}

/* ---- a value just inside an open end of its range --------------------- */

/* gd_casefile_format_value's text reads back (gd_casefile_apply_override)
 * to the same value even where %.15g would round it onto the end of its
 * range: 44.99999999999999 deg is inside [0, 45), "45" is not. */
static void test_format_value_at_range_end(void **state)
{
    (void)state;
    write_case("edge.ini", "helix_angle_deg = 18", "helix_angle_deg = 44.99999999999999", NULL);
    gd_case_list list = {0};
    load_ok("edge.ini", &list);
    const gd_case_spec *c = &list.cases[0];
    char buf[64];
    gd_error err = {0};
    assert_int_equal(gd_casefile_format_value(c, "pair.helix_angle_deg", buf, sizeof buf, &err),
                     GD_OK);
    assert_string_equal(buf, "44.99999999999999");
    gd_case_spec copy = *c;
    copy.teeth.helix_angle_rad = 0.0;
    assert_int_equal(gd_casefile_apply_override(&copy, "pair.helix_angle_deg", buf, &err), GD_OK);
    assert_true(copy.teeth.helix_angle_rad == c->teeth.helix_angle_rad);
    /* Values %.15g prints exactly keep their short text. */
    assert_int_equal(gd_casefile_format_value(c, "pinion.face_width_mm", buf, sizeof buf, &err),
                     GD_OK);
    assert_string_equal(buf, "70");
    gd_case_list_fini(&list);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_ini),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_every_optional_key),
        cmocka_unit_test(test_syntax_accepted),
        cmocka_unit_test(test_studies),
        cmocka_unit_test(test_table_beside_case_file),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_not_a_number),
        cmocka_unit_test(test_unknown_names),
        cmocka_unit_test(test_missing_keys),
        cmocka_unit_test(test_bad_lines),
        cmocka_unit_test(test_bad_studies),
        cmocka_unit_test(test_files),
        cmocka_unit_test(test_sensitivity_section),
        cmocka_unit_test(test_apply_override),
        cmocka_unit_test(test_format_value),
        cmocka_unit_test(test_origins),
        cmocka_unit_test(test_not_text_files),
        cmocka_unit_test(test_line_limit_stops_reading),
        cmocka_unit_test(test_sensitivity_model_needs_keys),
        cmocka_unit_test(test_format_value_at_range_end),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
