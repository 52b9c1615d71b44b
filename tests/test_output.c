/* test_output.c — the three contract files (README, Output files) and the
 * atomic writer: every value read back bitwise (0.1, 1/3, 0.1 + 0.2, 5e-324,
 * DBL_MAX, -0.0, 1 + 2^-52), key names and order as the contract lists them,
 * response.csv header, row count and strtod round trip, byte-identical
 * repeated writes, and failures (a failing or non-finite extension, a
 * non-finite cell, a folder that cannot be made) that leave no file and no
 * temporary behind; the atomic writer's blocks allocated ahead (fallocate)
 * and the file still exactly the bytes written. Also measures the CSV
 * writer's time per number.
 */
#define _GNU_SOURCE       /* fallocate, to ask whether the file system has it */

#include "gd_test.h"

#include <cJSON.h>
#include <dirent.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gd_atomic_file.h"
#include "gd_output.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"

#define PI 3.14159265358979323846

/* Values whose shortest decimal form needs 1 to 17 digits, a subnormal, the
 * largest double and a negative zero: cJSON 1.7.15's own printer loses
 * 0.1 + 0.2, DBL_MAX and 1 + 2^-52. */
static const double specials[] = {0.1,    1.0 / 3.0, 0.1 + 0.2, 5e-324, 1.7976931348623157e308,
                                  -0.0,   1.0000000000000002, -2.5e-7, 4.9e8, 123456789.12345679};
#define N_SPECIALS (sizeof specials / sizeof specials[0])

static bool same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static void assert_same_bits_at(double actual, double expected, const char *what)
{
    if (!same_bits(actual, expected))
        fail_msg("%s: read back %.17g, wrote %.17g", what, actual, expected);
}

/* ------------------------------------------------------------ fixtures */

static char tmp_root[64];

static int setup(void **state)
{
    (void)state;
    snprintf(tmp_root, sizeof tmp_root, "/tmp/gd_test_output_XXXXXX");
    return mkdtemp(tmp_root) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(tmp_root);
}

static void path_in(char *out, size_t n, const char *sub)
{
    snprintf(out, n, "%s/%s", tmp_root, sub);
}

/* path: the file `name` in the made folder `sub` (a '/' at its end) of the
 * tests' root. */
static void file_in_new_folder(const char *sub, const char *name, char *path, size_t n)
{
    char dir[512];
    path_in(dir, sizeof dir, sub);
    gd_error e = {0};
    assert_int_equal(gd_atomic_file_mkdirs(dir, &e), GD_OK);
    snprintf(path, n, "%s%s", dir, name);
}

/* The file at path is exactly the n bytes at want. */
static void assert_file_bytes(const char *path, const void *want, size_t n)
{
    size_t len = 0;
    char *back = gd_test_read_file(path, &len);
    assert_non_null(back);
    assert_int_equal(len, n);
    assert_memory_equal(back, want, n);
    free(back);
}

/* Names in a folder (not . and ..), sorted into one comma-joined string. */
static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void list_dir(const char *dir, char *out, size_t n)
{
    out[0] = '\0';
    DIR *d = opendir(dir);
    if (d == NULL)
        return;
    char *names[64];
    size_t count = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL && count < 64;)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            names[count++] = strdup(e->d_name);
    closedir(d);
    qsort(names, count, sizeof names[0], cmp_str);
    for (size_t i = 0; i < count; i++) {
        strncat(out, names[i], n - strlen(out) - 1);
        if (i + 1 < count)
            strncat(out, ",", n - strlen(out) - 1);
        free(names[i]);
    }
}

static cJSON *parse_file(const char *path)
{
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_non_null(j);
    return j;
}

/* A model with every field params.json writes, some set to the specials. */
static void model_make(gd_model *m)
{
    memset(m, 0, sizeof *m);
    snprintf(m->spec.id, sizeof m->spec.id, "beta18_T100");
    gd_body *p = &m->pinion, *g = &m->gear;
    p->teeth = 28;
    p->mass_kg = specials[0];
    p->inertia_kg_m2 = specials[1];
    p->mesh_radius_m = 0.0589;
    p->k_y_N_per_m = specials[4];
    p->k_z_N_per_m = specials[2];
    p->c_y_N_s_per_m = specials[5];
    p->c_z_N_s_per_m = specials[3];
    p->torque_N_m = 100.0;
    g->teeth = 56;
    g->mass_kg = 23.9;
    g->inertia_kg_m2 = specials[6];
    g->mesh_radius_m = 0.1178;
    g->k_y_N_per_m = 7.6e8;
    g->k_z_N_per_m = 7.6e8;
    g->c_y_N_s_per_m = 1234.5;
    g->c_z_N_s_per_m = 0.0;
    g->torque_N_m = 200.0;
    m->helix_angle_rad = 18.0 * PI / 180.0;
    m->backlash_half_m = 5e-5;
    m->c_m_N_s_per_m = 987.25;
    m->damping_in_backlash = true;
    m->mesh_period_s = 60.0 / (1500.0 * 28.0);
    m->stiffness.model = GD_STIFFNESS_HARMONIC;
    m->stiffness.mean_N_per_m = 4.9e8;
    m->stiffness.amplitude_N_per_m = 1.2e8;
    m->stiffness.phase_rad = 0.3;
    m->method = GD_METHOD_RK4;
    m->dt_s = m->mesh_period_s / 200.0;
    m->t_end_s = 1.0;
    m->t_steady_s = 0.5;
    for (int i = 0; i < GD_STATE_DIM; i++)
        m->initial_state[i] = specials[(size_t)i % N_SPECIALS] * (i % 2 ? -1.0 : 1.0);
}

/* A response whose rows cycle through the specials (and their negatives). */
static void response_make(gd_response *r, size_t rows)
{
    gd_error e = {0};
    assert_int_equal(gd_response_init(r, rows, &e), GD_OK);
    r->steady_begin = rows / 2;
    for (size_t i = 0; i < rows; i++) {
        r->t_s[i] = (double)i * 1.0e-4;
        for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
            double v = specials[(i + (size_t)s) % N_SPECIALS];
            r->signal[s][i] = (i + (size_t)s) % 3 == 0 ? -v : v;
        }
    }
}

static void summary_make(gd_summary *s)
{
    memset(s, 0, sizeof *s);
    size_t k = 0;
    for (int c = 0; c < GD_SIGNAL_COUNT; c++) {
        s->steady[c].mean = specials[k++ % N_SPECIALS];
        s->steady[c].rms = specials[k++ % N_SPECIALS];
        s->steady[c].p2p = specials[k++ % N_SPECIALS];
        s->steady[c].min = -specials[k++ % N_SPECIALS];
        s->steady[c].max = specials[k++ % N_SPECIALS];
    }
    s->mesh_frequency_Hz = 700.0;
    s->loss_fraction = 1.0 / 3.0;
    s->backside_fraction = 0.1 + 0.2;
    s->dynamic_factor = 1.0000000000000002;
    s->steady_rows = 10;
}

static const char *const columns[] = {"t_s",         "y_p_m",   "z_p_m",     "theta_p_rad",
                                      "y_g_m",       "z_g_m",   "theta_g_rad", "delta_m",
                                      "k_N_per_m",   "F_n_N",   "F_y_N",     "F_z_N"};

/* The object's keys are exactly keys[0..n-1], in that order. */
static void assert_keys(const cJSON *obj, const char *const *keys, size_t n, const char *what)
{
    assert_true(cJSON_IsObject(obj));
    size_t i = 0;
    for (const cJSON *c = obj->child; c != NULL; c = c->next, i++) {
        if (i >= n)
            fail_msg("%s: extra key '%s'", what, c->string);
        if (strcmp(c->string, keys[i]) != 0)
            fail_msg("%s: key %zu is '%s', the contract has '%s'", what, i, c->string, keys[i]);
    }
    if (i != n)
        fail_msg("%s: %zu keys, the contract has %zu", what, i, n);
}

static double num(const cJSON *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!cJSON_IsNumber(v))
        fail_msg("key '%s' is not a number", key);
    return v->valuedouble;
}

/* ---------------------------------------------------------- params.json */

static void check_body(const cJSON *o, const gd_body *b, const char *what)
{
    static const char *const keys[] = {"teeth",         "mass_kg",       "inertia_kg_m2",
                                       "mesh_radius_m", "k_y_N_per_m",   "k_z_N_per_m",
                                       "c_y_N_s_per_m", "c_z_N_s_per_m", "torque_N_m"};
    assert_keys(o, keys, 9, what);
    const double v[9] = {(double)b->teeth,  b->mass_kg,       b->inertia_kg_m2,
                         b->mesh_radius_m,  b->k_y_N_per_m,   b->k_z_N_per_m,
                         b->c_y_N_s_per_m,  b->c_z_N_s_per_m, b->torque_N_m};
    for (int i = 0; i < 9; i++)
        assert_same_bits_at(num(o, keys[i]), v[i], keys[i]);
}

static void test_params_round_trip(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    char path[512];
    path_in(path, sizeof path, "params.json");
    gd_error e = {0};
    assert_int_equal(gd_output_write_params(path, &m, &e), GD_OK);

    cJSON *j = parse_file(path);
    static const char *const top[] = {"case", "pinion", "gear", "mesh", "solver", "initial_state"};
    assert_keys(j, top, 6, "params.json");
    assert_string_equal(cJSON_GetObjectItem(j, "case")->valuestring, "beta18_T100");
    check_body(cJSON_GetObjectItem(j, "pinion"), &m.pinion, "pinion");
    check_body(cJSON_GetObjectItem(j, "gear"), &m.gear, "gear");

    const cJSON *mesh = cJSON_GetObjectItem(j, "mesh");
    static const char *const mesh_keys[] = {"helix_angle_rad", "backlash_half_m",
                                            "c_m_N_s_per_m",   "damping_in_backlash",
                                            "period_s",        "stiffness"};
    assert_keys(mesh, mesh_keys, 6, "mesh");
    assert_same_bits_at(num(mesh, "helix_angle_rad"), m.helix_angle_rad, "helix_angle_rad");
    assert_same_bits_at(num(mesh, "backlash_half_m"), m.backlash_half_m, "backlash_half_m");
    assert_same_bits_at(num(mesh, "c_m_N_s_per_m"), m.c_m_N_s_per_m, "c_m");
    assert_same_bits_at(num(mesh, "period_s"), m.mesh_period_s, "period_s");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(mesh, "damping_in_backlash")));

    const cJSON *k = cJSON_GetObjectItem(mesh, "stiffness");
    static const char *const k_keys[] = {"model", "mean_N_per_m", "amplitude_N_per_m",
                                         "phase_rad", "samples_N_per_m"};
    assert_keys(k, k_keys, 5, "mesh.stiffness");
    assert_string_equal(cJSON_GetObjectItem(k, "model")->valuestring, "harmonic");
    assert_same_bits_at(num(k, "mean_N_per_m"), 4.9e8, "mean");
    assert_same_bits_at(num(k, "amplitude_N_per_m"), 1.2e8, "amplitude");
    assert_same_bits_at(num(k, "phase_rad"), 0.3, "phase");
    const cJSON *samples = cJSON_GetObjectItem(k, "samples_N_per_m");
    assert_int_equal(cJSON_GetArraySize(samples), 512);
    double expect[512];
    gd_stiffness_sample(&m.stiffness, 512, expect);
    int i = 0;
    for (const cJSON *c = samples->child; c != NULL; c = c->next, i++) {
        assert_same_bits_at(c->valuedouble, expect[i], "samples_N_per_m[i]");
        /* and they are the harmonic law: mean + amp cos(2 pi i/512 + phase),
         * to the rounding of a sum of 5e8-sized terms (a few eps). */
        gd_assert_rel(c->valuedouble, 4.9e8 + 1.2e8 * cos(2.0 * PI * i / 512.0 + 0.3), 1e-15);
    }

    const cJSON *solver = cJSON_GetObjectItem(j, "solver");
    static const char *const s_keys[] = {"method", "dt_s", "t_end_s", "t_steady_s"};
    assert_keys(solver, s_keys, 4, "solver");
    assert_string_equal(cJSON_GetObjectItem(solver, "method")->valuestring, "rk4");
    assert_same_bits_at(num(solver, "dt_s"), m.dt_s, "dt_s");
    assert_same_bits_at(num(solver, "t_end_s"), 1.0, "t_end_s");
    assert_same_bits_at(num(solver, "t_steady_s"), 0.5, "t_steady_s");

    const cJSON *init = cJSON_GetObjectItem(j, "initial_state");
    static const char *const i_keys[] = {
        "y_p_m",         "z_p_m",         "theta_p_rad",       "y_g_m",
        "z_g_m",         "theta_g_rad",   "v_y_p_m_per_s",     "v_z_p_m_per_s",
        "omega_p_rad_per_s", "v_y_g_m_per_s", "v_z_g_m_per_s", "omega_g_rad_per_s"};
    assert_keys(init, i_keys, 12, "initial_state");
    for (int q = 0; q < 12; q++)
        assert_same_bits_at(num(init, i_keys[q]), m.initial_state[q], i_keys[q]);
    cJSON_Delete(j);

    /* the adaptive method is named by the solver (the stepper's name) */
    m.method = GD_METHOD_ADAPTIVE;
    assert_int_equal(gd_output_write_params(path, &m, &e), GD_OK);
    j = parse_file(path);
    assert_string_equal(
        cJSON_GetObjectItem(cJSON_GetObjectItem(j, "solver"), "method")->valuestring,
        gd_solve_method_name(GD_METHOD_ADAPTIVE));
    cJSON_Delete(j);
    remove(path);
}

static void test_params_refuses_non_finite(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    m.gear.c_z_N_s_per_m = NAN;
    char path[512], dir[300];
    path_in(dir, sizeof dir, "nf");
    assert_int_equal(gd_atomic_file_mkdirs(dir, NULL), GD_OK);
    snprintf(path, sizeof path, "%s/params.json", dir);
    gd_error e = {0};
    assert_int_equal(gd_output_write_params(path, &m, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "gear.c_z_N_s_per_m = nan"));
    assert_non_null(strstr(e.message, path));
    char names[1024];
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "");
}

/* Each stiffness model's own keys sit between phase_rad and the samples. */
static void test_params_stiffness_models(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    gd_stiffness *k = &m.stiffness;
    k->per_length_N_per_m2 = 1.1e10;
    k->eps_alpha = 1.6;
    k->eps_beta = 1.2;
    k->face_width_m = 0.025;
    k->base_helix_rad = 0.29;
    k->iso.q_prime_mm_um_per_N = 0.056;
    k->iso.c_th_N_per_mm_um = 17.856;
    k->iso.c_B = 0.975;
    k->iso.c_prime_N_per_mm_um = 12.370;
    k->iso.c_gamma_alpha_N_per_mm_um = 17.465;
    k->iso.c_gamma_beta_N_per_mm_um = 0.85 * 17.465;
    k->iso.mesh_stiffness_N_per_m = 1.7465e9;
    double table[4] = {4e8, 5e8, 6e8, 5e8};
    k->table_count = 4;
    k->table_N_per_m = table;

    static const char *const contact_keys[] = {
        "model", "mean_N_per_m", "amplitude_N_per_m", "phase_rad", "per_length_N_per_m2",
        "transverse_contact_ratio", "overlap_ratio", "face_width_m", "base_helix_angle_rad",
        "samples_N_per_m"};
    static const char *const iso_keys[] = {
        "model", "mean_N_per_m", "amplitude_N_per_m", "phase_rad", "q_prime_mm_um_per_N",
        "c_th_N_per_mm_um", "c_B", "c_prime_N_per_mm_um", "c_gamma_alpha_N_per_mm_um",
        "c_gamma_beta_N_per_mm_um", "mesh_stiffness_N_per_m", "samples_N_per_m"};
    static const char *const table_keys[] = {"model", "mean_N_per_m", "amplitude_N_per_m",
                                             "phase_rad", "table_samples", "samples_N_per_m"};
    const struct {
        gd_stiffness_model model;
        const char *name;
        const char *const *keys;
        size_t n;
        const char *key;   /* one model-specific value to compare */
        double value;
    } cases[] = {
        {GD_STIFFNESS_CONTACT_LINE, "contact_line", contact_keys, 10, "overlap_ratio", 1.2},
        {GD_STIFFNESS_ISO6336, "iso6336", iso_keys, 12, "c_gamma_alpha_N_per_mm_um", 17.465},
        {GD_STIFFNESS_TABLE, "table", table_keys, 6, "table_samples", 4.0},
    };
    char path[512];
    path_in(path, sizeof path, "params_models.json");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        k->model = cases[c].model;
        if (k->model == GD_STIFFNESS_ISO6336) {
            k->amplitude_N_per_m = 0.0; /* constant */
            k->mean_N_per_m = 1.7465e9;
        }
        gd_error e = {0};
        assert_int_equal(gd_output_write_params(path, &m, &e), GD_OK);
        cJSON *j = parse_file(path);
        const cJSON *o = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "mesh"), "stiffness");
        assert_keys(o, cases[c].keys, cases[c].n, cases[c].name);
        assert_string_equal(cJSON_GetObjectItem(o, "model")->valuestring, cases[c].name);
        assert_same_bits_at(num(o, cases[c].key), cases[c].value, cases[c].key);
        assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "samples_N_per_m")), 512);
        cJSON_Delete(j);
    }
    remove(path);
}

/* --------------------------------------------------------- response.csv */

static void test_response_round_trip(void **state)
{
    (void)state;
    const size_t rows = 23;
    gd_response r;
    response_make(&r, rows);
    char path[512];
    path_in(path, sizeof path, "response.csv");
    gd_error e = {0};
    assert_int_equal(gd_output_write_response(path, &r, &e), GD_OK);

    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    char *line = strtok(text, "\n");
    assert_string_equal(line, "t_s,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,theta_g_rad,"
                              "delta_m,k_N_per_m,F_n_N,F_y_N,F_z_N");
    size_t row = 0;
    while ((line = strtok(NULL, "\n")) != NULL) {
        assert_true(row < rows);
        char *p = line;
        for (int c = 0; c <= GD_SIGNAL_COUNT; c++) {
            char *end;
            double v = strtod(p, &end);
            assert_true(end != p);
            assert_same_bits_at(v, c == 0 ? r.t_s[row] : r.signal[c - 1][row], columns[c]);
            assert_true(*end == (c == GD_SIGNAL_COUNT ? '\0' : ','));
            p = end + 1;
        }
        row++;
    }
    assert_int_equal(row, rows);
    free(text);
    remove(path);
    gd_response_fini(&r);
}

static void test_response_refuses_non_finite(void **state)
{
    (void)state;
    gd_response r;
    /* Rows here are ~220 bytes, so 1 MiB holds ~4700 of them: the bad cell
     * comes after the first block went to the temporary. */
    response_make(&r, 6000);
    r.signal[GD_SIG_F_Z][5900] = -INFINITY;
    char dir[300], path[512];
    path_in(dir, sizeof dir, "nfcsv");
    assert_int_equal(gd_atomic_file_mkdirs(dir, NULL), GD_OK);
    snprintf(path, sizeof path, "%s/response.csv", dir);
    gd_error e = {0};
    assert_int_equal(gd_output_write_response(path, &r, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "row 5900 (t = "));
    assert_non_null(strstr(e.message, "column F_z_N = -inf"));
    char names[1024];
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "");
    gd_response_fini(&r);
}

/* Rows past one 1 MiB buffer (each row here is ~250 bytes: 20000 rows are
 * ~5 MB), and the writer's speed: nanoseconds per number written. */
static void test_response_large_and_speed(void **state)
{
    (void)state;
    const size_t rows = 20000;
    gd_response r;
    gd_error e = {0};
    assert_int_equal(gd_response_init(&r, rows, &e), GD_OK);
    for (size_t i = 0; i < rows; i++) {
        r.t_s[i] = (double)i * 3.5e-5;
        for (int s = 0; s < GD_SIGNAL_COUNT; s++)
            r.signal[s][i] = sin(0.001 * (double)i + s) * pow(10.0, (double)(s - 6));
    }
    char path[512];
    path_in(path, sizeof path, "large.csv");
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(gd_output_write_response(path, &r, &e), GD_OK);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ns = (double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec);
    print_message("response.csv: %zu rows, %.1f ns per number\n", rows,
                  ns / (double)(rows * (GD_SIGNAL_COUNT + 1)));

    size_t len;
    char *text = gd_test_read_file(path, &len);
    assert_non_null(text);
    size_t lines = 0;
    for (size_t i = 0; i < len; i++)
        lines += text[i] == '\n';
    assert_int_equal(lines, rows + 1);
    /* The last row is the last sample, bit for bit (the tail of the final block). */
    char *last = text + len - 1;
    *last = '\0';
    while (last > text && last[-1] != '\n')
        last--;
    assert_same_bits_at(strtod(last, NULL), r.t_s[rows - 1], "last t_s");
    free(text);
    remove(path);
    gd_response_fini(&r);
}

/* --------------------------------------------------------- summary.json */

static gd_status extend_ok(cJSON *summary, void *ctx, gd_error *err)
{
    (void)err;
    (void)ctx;
    cJSON *h = cJSON_AddObjectToObject(summary, "harmonics");
    cJSON_AddNumberToObject(h, "sum", 0.1 + 0.2);  /* cJSON alone would print 0.3 */
    cJSON *a = cJSON_AddArrayToObject(h, "amplitudes");
    cJSON_AddItemToArray(a, cJSON_CreateNumber(1.7976931348623157e308));
    cJSON_AddItemToArray(a, cJSON_CreateNumber(-0.0));
    cJSON_AddStringToObject(summary, "periodicity", "period-1");
    return GD_OK;
}

static gd_status extend_fails(cJSON *summary, void *ctx, gd_error *err)
{
    (void)summary;
    (void)ctx;
    return gd_error_set(err, GD_ERR_NUMERIC, "spectrum: FFTW plan failed");
}

static gd_status extend_nan(cJSON *summary, void *ctx, gd_error *err)
{
    (void)ctx;
    (void)err;
    cJSON *h = cJSON_AddObjectToObject(summary, "harmonics");
    cJSON *a = cJSON_AddArrayToObject(h, "amplitudes");
    cJSON_AddItemToArray(a, cJSON_CreateNumber(1.0));
    cJSON *bad = cJSON_CreateNumber(0.0);
    bad->valuedouble = NAN; /* as an analysis gone wrong would leave it */
    cJSON_AddItemToArray(a, bad);
    return GD_OK;
}

static void test_summary_round_trip(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    gd_summary s;
    summary_make(&s);
    char path[512];
    path_in(path, sizeof path, "summary.json");
    gd_error e = {0};
    assert_int_equal(gd_output_write_summary(path, &m, &s, extend_ok, NULL, &e), GD_OK);

    cJSON *j = parse_file(path);
    static const char *const top[] = {"case",    "steady",         "mesh_frequency_Hz",
                                      "contact", "dynamic_factor", "harmonics",
                                      "periodicity"};
    assert_keys(j, top, 7, "summary.json");
    assert_string_equal(cJSON_GetObjectItem(j, "case")->valuestring, "beta18_T100");
    const cJSON *steady = cJSON_GetObjectItem(j, "steady");
    assert_keys(steady, columns + 1, GD_SIGNAL_COUNT, "steady");
    static const char *const st_keys[] = {"mean", "rms", "p2p", "min", "max"};
    for (int c = 0; c < GD_SIGNAL_COUNT; c++) {
        const cJSON *o = cJSON_GetObjectItem(steady, columns[c + 1]);
        assert_keys(o, st_keys, 5, columns[c + 1]);
        assert_same_bits_at(num(o, "mean"), s.steady[c].mean, "mean");
        assert_same_bits_at(num(o, "rms"), s.steady[c].rms, "rms");
        assert_same_bits_at(num(o, "p2p"), s.steady[c].p2p, "p2p");
        assert_same_bits_at(num(o, "min"), s.steady[c].min, "min");
        assert_same_bits_at(num(o, "max"), s.steady[c].max, "max");
    }
    assert_same_bits_at(num(j, "mesh_frequency_Hz"), 700.0, "mesh_frequency_Hz");
    const cJSON *contact = cJSON_GetObjectItem(j, "contact");
    static const char *const c_keys[] = {"loss_fraction", "backside_fraction"};
    assert_keys(contact, c_keys, 2, "contact");
    assert_same_bits_at(num(contact, "loss_fraction"), 1.0 / 3.0, "loss_fraction");
    assert_same_bits_at(num(contact, "backside_fraction"), 0.1 + 0.2, "backside_fraction");
    assert_same_bits_at(num(j, "dynamic_factor"), 1.0000000000000002, "dynamic_factor");
    /* The extension's cJSON numbers are written exactly too. */
    const cJSON *h = cJSON_GetObjectItem(j, "harmonics");
    assert_same_bits_at(num(h, "sum"), 0.1 + 0.2, "harmonics.sum");
    const cJSON *a = cJSON_GetObjectItem(h, "amplitudes");
    assert_same_bits_at(cJSON_GetArrayItem(a, 0)->valuedouble, 1.7976931348623157e308, "[0]");
    assert_same_bits_at(cJSON_GetArrayItem(a, 1)->valuedouble, -0.0, "[1]");
    cJSON_Delete(j);
    remove(path);
}

static void test_summary_failures_leave_nothing(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    gd_summary s;
    summary_make(&s);
    char dir[300], path[512], names[1024];
    path_in(dir, sizeof dir, "sfail");
    assert_int_equal(gd_atomic_file_mkdirs(dir, NULL), GD_OK);
    snprintf(path, sizeof path, "%s/summary.json", dir);

    gd_error e = {0};
    assert_int_equal(gd_output_write_summary(path, &m, &s, extend_fails, NULL, &e),
                     GD_ERR_NUMERIC);
    assert_string_equal(e.message, "spectrum: FFTW plan failed"); /* the root cause kept */
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "");

    gd_error_init(&e);
    assert_int_equal(gd_output_write_summary(path, &m, &s, extend_nan, NULL, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "harmonics.amplitudes[1] = nan is not a finite number"));
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "");

    gd_error_init(&e);
    s.steady[GD_SIG_F_N].rms = NAN;
    assert_int_equal(gd_output_write_summary(path, &m, &s, NULL, NULL, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "steady.F_n_N.rms = nan"));
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "");

    gd_error_init(&e);
    summary_make(&s);
    s.steady_rows = 0;
    assert_int_equal(gd_output_write_summary(path, &m, &s, NULL, NULL, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "no rows with t >= t_steady = 0.5 s"));
}

/* ----------------------------------------------------- the case folder */

static void test_write_case_deterministic(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    gd_response r;
    response_make(&r, 101);
    gd_summary s;
    summary_make(&s);
    char d1[512], d2[512], names[1024];
    path_in(d1, sizeof d1, "run1/nested");
    path_in(d2, sizeof d2, "run2");
    gd_error e = {0};
    assert_int_equal(gd_output_write_case(d1, &m, &r, &s, extend_ok, NULL, &e), GD_OK);
    assert_int_equal(gd_output_write_case(d2, &m, &r, &s, extend_ok, NULL, &e), GD_OK);

    static const char *const files[] = {"params.json", "response.csv", "summary.json"};
    char folder[600];
    snprintf(folder, sizeof folder, "%s/beta18_T100", d1);
    list_dir(folder, names, sizeof names);
    assert_string_equal(names, "params.json,response.csv,summary.json");
    for (int i = 0; i < 3; i++) {
        char p1[700], p2[700];
        snprintf(p1, sizeof p1, "%s/beta18_T100/%s", d1, files[i]);
        snprintf(p2, sizeof p2, "%s/beta18_T100/%s", d2, files[i]);
        gd_test_assert_same_file(p1, p2);
    }
    gd_response_fini(&r);
}

static void test_write_case_failure_keeps_previous_set(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    gd_response r;
    response_make(&r, 11);
    gd_summary s;
    summary_make(&s);
    char dir[512], folder[600], names[1024], p[700];
    path_in(dir, sizeof dir, "keep");
    snprintf(folder, sizeof folder, "%s/beta18_T100", dir);
    gd_error e = {0};

    /* A fresh folder: a failing extension (the last of the three) leaves no file. */
    assert_int_equal(gd_output_write_case(dir, &m, &r, &s, extend_fails, NULL, &e),
                     GD_ERR_NUMERIC);
    list_dir(folder, names, sizeof names);
    assert_string_equal(names, "");

    /* A complete earlier set survives a failing later run untouched. */
    gd_error_init(&e);
    assert_int_equal(gd_output_write_case(dir, &m, &r, &s, NULL, NULL, &e), GD_OK);
    snprintf(p, sizeof p, "%s/params.json", folder);
    char *before = gd_test_read_file(p, NULL);
    m.pinion.mass_kg = 9.75; /* would change params.json */
    r.signal[GD_SIG_K][3] = NAN; /* and response.csv refuses */
    gd_error_init(&e);
    assert_int_equal(gd_output_write_case(dir, &m, &r, &s, NULL, NULL, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "column k_N_per_m = nan"));
    list_dir(folder, names, sizeof names);
    assert_string_equal(names, "params.json,response.csv,summary.json");
    char *after = gd_test_read_file(p, NULL);
    assert_string_equal(after, before);
    free(before);
    free(after);
    gd_response_fini(&r);
}

static void test_folder_cannot_be_created(void **state)
{
    (void)state;
    gd_model m;
    model_make(&m);
    gd_response r;
    response_make(&r, 3);
    gd_summary s;
    summary_make(&s);
    /* A regular file where a folder must go (fails as root too, unlike permissions). */
    char file[128], dir[300];
    path_in(file, sizeof file, "a_file");
    gd_error e = {0};
    assert_int_equal(gd_atomic_file_write_all(file, "x", 1, &e), GD_OK);
    snprintf(dir, sizeof dir, "%s/sub", file);
    assert_int_equal(gd_output_write_case(dir, &m, &r, &s, NULL, NULL, &e), GD_ERR_IO);
    char expect[1024];
    snprintf(expect, sizeof expect, "cannot create folder '%s/beta18_T100': '%s': Not a directory",
             dir, file);
    assert_string_equal(e.message, expect);

    /* An unusable case id is refused before anything is made. */
    snprintf(m.spec.id, sizeof m.spec.id, "../escape");
    gd_error_init(&e);
    path_in(dir, sizeof dir, "ids");
    assert_int_equal(gd_output_write_case(dir, &m, &r, &s, NULL, NULL, &e), GD_ERR_INPUT);
    assert_int_equal(access(dir, F_OK), -1);
    gd_response_fini(&r);
}

/* ------------------------------------------------------ gd_atomic_file */

static void test_atomic_file_abort_and_replace(void **state)
{
    (void)state;
    char dir[512], path[600], names[1024];
    path_in(dir, sizeof dir, "atomic/a/b/");
    gd_error e = {0};
    assert_int_equal(gd_atomic_file_mkdirs(dir, &e), GD_OK);
    assert_int_equal(gd_atomic_file_mkdirs(dir, &e), GD_OK); /* exists: fine */
    snprintf(path, sizeof path, "%sout.txt", dir);
    assert_int_equal(gd_atomic_file_write_all(path, "old\n", 4, &e), GD_OK);

    /* While open, the temporary sits beside the old file, which is unchanged. */
    gd_atomic_file f;
    assert_int_equal(gd_atomic_file_open(&f, path, &e), GD_OK);
    assert_int_equal(gd_atomic_file_write(&f, "new\n", 4, &e), GD_OK);
    char expect[64];
    snprintf(expect, sizeof expect, "out.txt,out.txt.tmp.%ld", (long)getpid());
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, expect);
    gd_atomic_file_abort(&f);
    gd_atomic_file_abort(&f); /* idempotent */
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "out.txt");
    char *t = gd_test_read_file(path, NULL);
    assert_string_equal(t, "old\n");
    free(t);

    assert_int_equal(gd_atomic_file_open(&f, path, &e), GD_OK);
    assert_int_equal(gd_atomic_file_write(&f, "new\n", 4, &e), GD_OK);
    assert_int_equal(gd_atomic_file_commit(&f, &e), GD_OK);
    gd_atomic_file_abort(&f); /* after commit: does nothing */
    t = gd_test_read_file(path, NULL);
    assert_string_equal(t, "new\n");
    free(t);
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "out.txt");

    /* A temporary that cannot be created names itself. */
    char bad[700];
    snprintf(bad, sizeof bad, "%snope/x.txt", dir);
    assert_int_equal(gd_atomic_file_open(&f, bad, &e), GD_ERR_IO);
    assert_non_null(strstr(e.message, "nope/x.txt.tmp."));
    assert_non_null(strstr(e.message, "No such file or directory"));
}

/* Writes of GD_ATOMIC_RESERVE_MIN bytes and more allocate their blocks
 * first (fallocate, mode 0), and no write is held back in a stdio buffer:
 * after every call the temporary's size is the bytes written so far. The
 * file is the bytes written, of exactly their length, whatever the block
 * sizes. */
static void test_atomic_file_reserves_blocks(void **state)
{
    (void)state;
    char path[600], tmp[GD_ATOMIC_PATH_MAX + 32];
    file_in_new_folder("reserve/", "blocks.bin", path, sizeof path);
    gd_error e = {0};
    static const size_t sizes[] = {(300u << 10) + 100u, 1u, (1u << 20) + 7u, 256u << 10,
                                   (256u << 10) - 1u, 4096u, (512u << 10) + 3u};
    size_t total = 0;
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
        total += sizes[i];
    unsigned char *data = malloc(total);
    assert_non_null(data);
    for (size_t i = 0; i < total; i++)
        data[i] = (unsigned char)(i * 2654435761u >> 13);
    gd_atomic_file f;
    assert_int_equal(gd_atomic_file_open(&f, path, &e), GD_OK);
    snprintf(tmp, sizeof tmp, "%s", f.tmp_path);
    /* Whether this file system allocates ahead at all (tmpfs and ext4 do). */
    int fd = open(tmp, O_WRONLY);
    assert_true(fd >= 0);
    const bool ahead = fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, 4096) == 0;
    close(fd);
    size_t at = 0;
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        assert_int_equal(gd_atomic_file_write(&f, data + at, sizes[i], &e), GD_OK);
        at += sizes[i];
        struct stat sb;
        assert_int_equal(stat(tmp, &sb), 0);
        assert_int_equal((size_t)sb.st_size, at);
    }
    print_message("reserve: the file system %s allocate ahead\n", ahead ? "does" : "does not");
    assert_int_equal(gd_atomic_file_commit(&f, &e), GD_OK);
    assert_file_bytes(path, data, total);
    free(data);
}

/* gd_atomic_blocks writes only whole blocks until finish: after each line
 * the temporary holds exactly the completed GD_ATOMIC_BLOCKs, and what it
 * writes at the end is the lines in order, whatever their lengths (the
 * lines here run from 1 to line_max bytes, so blocks end inside lines).
 * Its buffer is used again by the next file. */
static void test_atomic_blocks_whole_blocks(void **state)
{
    (void)state;
    char path[600], tmp[GD_ATOMIC_PATH_MAX + 32];
    file_in_new_folder("blocks/", "lines.txt", path, sizeof path);
    gd_error e = {0};
    const size_t line_max = 701, total_max = 3 * GD_ATOMIC_BLOCK + 5 * line_max;
    char *want = malloc(total_max);
    assert_non_null(want);
    gd_atomic_blocks b;
    assert_int_equal(gd_atomic_blocks_open(&b, path, line_max, &e), GD_OK);
    snprintf(tmp, sizeof tmp, "%s", b.file.tmp_path);
    size_t total = 0, lines = 0;
    while (total + line_max <= total_max - line_max) {
        const size_t n = 1 + (lines * 2654435761u >> 7) % line_max;
        char *at = gd_atomic_blocks_end(&b);
        for (size_t i = 0; i < n; i++)
            at[i] = (char)('a' + (lines + i) % 26);
        at[n - 1] = '\n';
        memcpy(want + total, at, n);
        assert_int_equal(gd_atomic_blocks_add(&b, n, &e), GD_OK);
        total += n;
        lines++;
        struct stat sb;
        assert_int_equal(stat(tmp, &sb), 0);
        assert_int_equal((size_t)sb.st_size, total / GD_ATOMIC_BLOCK * GD_ATOMIC_BLOCK);
    }
    assert_true(total > 3 * GD_ATOMIC_BLOCK);
    char *const first = b.buf;
    assert_int_equal(gd_atomic_blocks_finish(&b, &e), GD_OK);
    assert_null(b.buf);
    assert_int_equal(gd_atomic_file_commit(&b.file, &e), GD_OK);
    gd_atomic_blocks_abort(&b);                   /* after commit: does nothing */
    /* The next file takes the buffer the last one gave back (its pages
     * already mapped), not a fresh one; an abort gives it back too. */
    gd_atomic_blocks b2;
    snprintf(tmp, sizeof tmp, "%s2", path);
    assert_int_equal(gd_atomic_blocks_open(&b2, tmp, line_max, &e), GD_OK);
    assert_ptr_equal(b2.buf, first);
    gd_atomic_blocks_abort(&b2);
    assert_int_equal(gd_atomic_blocks_open(&b2, tmp, 1, &e), GD_OK);
    assert_ptr_equal(b2.buf, first);
    gd_atomic_blocks_abort(&b2);
    assert_file_bytes(path, want, total);
    free(want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_params_round_trip),
        cmocka_unit_test(test_params_refuses_non_finite),
        cmocka_unit_test(test_params_stiffness_models),
        cmocka_unit_test(test_response_round_trip),
        cmocka_unit_test(test_response_refuses_non_finite),
        cmocka_unit_test(test_response_large_and_speed),
        cmocka_unit_test(test_summary_round_trip),
        cmocka_unit_test(test_summary_failures_leave_nothing),
        cmocka_unit_test(test_write_case_deterministic),
        cmocka_unit_test(test_write_case_failure_keeps_previous_set),
        cmocka_unit_test(test_folder_cannot_be_created),
        cmocka_unit_test(test_atomic_file_abort_and_replace),
        cmocka_unit_test(test_atomic_file_reserves_blocks),
        cmocka_unit_test(test_atomic_blocks_whole_blocks),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
