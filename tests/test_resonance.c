/* test_resonance.c — modal energy shares, labels, resonance speeds and
 * Campbell data for the paper's pair (beta = 18 deg, pitch projection).
 *
 * The modes come from LAPACKE_dsygv called here on M and K built in the
 * test from the equations of README, The model, independently of gd_modes.c. Exact
 * checks: a gear translation perpendicular to the mesh
 * direction in the y-z plane, (y_g, z_g) ~ (-sin b, cos b), leaves delta
 * unchanged, so it is a mode at sqrt(k_g/m_g)/2pi = 801.26 Hz with kinetic
 * shares sin^2 b (y_g) and cos^2 b (z_g), no mesh strain, and support strain
 * split the same way (k_y = k_z); likewise the pinion at 1794.22 Hz. The
 * rigid mode has R_p th_p = R_g th_g, kinetic shares I_p R_g^2 : I_g R_p^2.
 * Shares are ratios of sums of O(1) terms of eigenvectors accurate to
 * ~1e-13 relative: asserted to 1e-9.
 */
#include "gd_test.h"

#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "gd_resonance.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double beta = 18.0 * M_PI / 180.0;
static const double R_p = 0.0588819, R_g = 0.1472047;

static void paper_model(gd_model *m)
{
    memset(m, 0, sizeof *m);
    m->pinion = (gd_body){.teeth = 28, .mass_kg = 5.98, .inertia_kg_m2 = 0.0104,
                          .mesh_radius_m = R_p, .k_y_N_per_m = 7.6e8, .k_z_N_per_m = 7.6e8};
    m->gear = (gd_body){.teeth = 70, .mass_kg = 34.72, .inertia_kg_m2 = 0.3762,
                        .mesh_radius_m = R_g, .k_y_N_per_m = 8.8e8, .k_z_N_per_m = 8.8e8};
    m->helix_angle_rad = beta;
    m->stiffness.mean_N_per_m = 4.9e8;
    m->spec.pinion_speed_rpm = 300.0;
}

/* K = K_supports + k_mean v v^T, M diagonal; dsygv, shapes phi^T M phi = 1. */
static void solve_modes(const gd_model *m, gd_modes *out)
{
    double cb = cos(beta), sb = sin(beta);
    double v[6] = {cb, sb, R_p * cb, -cb, -sb, -R_g * cb};
    double ks[6] = {m->pinion.k_y_N_per_m, m->pinion.k_z_N_per_m, 0,
                    m->gear.k_y_N_per_m, m->gear.k_z_N_per_m, 0};
    double M[36] = {0}, K[36];
    double mass[6] = {m->pinion.mass_kg, m->pinion.mass_kg, m->pinion.inertia_kg_m2,
                      m->gear.mass_kg, m->gear.mass_kg, m->gear.inertia_kg_m2};
    for (int i = 0; i < 6; i++) {
        M[i * 6 + i] = mass[i];
        for (int j = 0; j < 6; j++)
            K[i * 6 + j] = m->stiffness.mean_N_per_m * v[i] * v[j] + (i == j ? ks[i] : 0.0);
    }
    double w[6];
    assert_int_equal(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', 6, K, 6, M, 6, w), 0);
    for (int i = 0; i < 6; i++) {
        out->omega2[i] = w[i];
        out->frequency_Hz[i] = w[i] > 0 ? sqrt(w[i]) / (2.0 * M_PI) : 0.0;
        for (int j = 0; j < 6; j++)
            out->shape[i][j] = K[j * 6 + i]; /* column i is mode i */
    }
}

static int find_mode(const gd_resonance *r, double f)
{
    for (int i = 0; i < r->modes; i++)
        if (fabs(r->mode[i].frequency_Hz - f) < 0.01)
            return i;
    return -1;
}

static void test_paper_pair_shares_and_labels(void **state)
{
    (void)state;
    gd_model m;
    gd_modes modes;
    gd_resonance res;
    gd_error err = {0};
    paper_model(&m);
    solve_modes(&m, &modes);
    assert_int_equal(gd_resonance_compute(&m, &modes, &res, &err), GD_OK);

    for (int i = 0; i < 6; i++) {
        const gd_mode_energy *e = &res.mode[i];
        double ks = 0.0, ss = e->strain_mesh;
        for (int j = 0; j < 6; j++)
            ks += e->kinetic[j];
        for (int s = 0; s < GD_SUPPORT_COUNT; s++)
            ss += e->strain_support[s];
        gd_assert_rel(ks, 1.0, 1e-12);
        if (!e->rigid)
            gd_assert_rel(ss, 1.0, 1e-12);
        assert_true(strlen(e->label) > 0);
    }

    double sb2 = sin(beta) * sin(beta), cb2 = cos(beta) * cos(beta);
    const double f_gear = sqrt(8.8e8 / 34.72) / (2.0 * M_PI);
    const double f_pinion = sqrt(7.6e8 / 5.98) / (2.0 * M_PI);
    gd_assert_rel(f_gear, 801.26, 1e-5);
    gd_assert_rel(f_pinion, 1794.22, 1e-4);

    int g = find_mode(&res, f_gear);
    assert_true(g >= 0);
    gd_assert_rel(res.mode[g].kinetic[GD_Q_YG], sb2, 1e-9);
    gd_assert_rel(res.mode[g].kinetic[GD_Q_ZG], cb2, 1e-9);
    gd_assert_abs(res.mode[g].strain_mesh, 0.0, 1e-12);
    gd_assert_rel(res.mode[g].strain_support[GD_SUPPORT_Y_G], sb2, 1e-9);
    gd_assert_rel(res.mode[g].strain_support[GD_SUPPORT_Z_G], cb2, 1e-9);
    assert_string_equal(res.mode[g].label, "gear axial");

    int p = find_mode(&res, f_pinion);
    assert_true(p >= 0);
    gd_assert_rel(res.mode[p].kinetic[GD_Q_ZP], cb2, 1e-9);
    assert_string_equal(res.mode[p].label, "pinion axial");

    /* Rigid body. */
    assert_true(res.mode[0].rigid);
    assert_string_equal(res.mode[0].label, "rigid-body rotation");
    double a = 0.0104 * R_g * R_g, b = 0.3762 * R_p * R_p;
    gd_assert_rel(res.mode[0].kinetic[GD_Q_THP], a / (a + b), 1e-9);
    gd_assert_rel(res.mode[0].kinetic[GD_Q_THG], b / (a + b), 1e-9);
    gd_assert_abs(res.mode[0].strain_mesh, 0.0, 0.0);

    /* The mode with the most mesh strain is the mesh mode the load drives. */
    int best = 1;
    for (int i = 1; i < 6; i++)
        if (res.mode[i].strain_mesh > res.mode[best].strain_mesh)
            best = i;
    assert_true(res.mode[best].strain_mesh >= 0.5);
    assert_memory_equal(res.mode[best].label, "mesh ", 5);
}

static void test_crossings_and_campbell(void **state)
{
    (void)state;
    gd_model m;
    gd_modes modes;
    gd_resonance res;
    gd_error err = {0};
    paper_model(&m);
    solve_modes(&m, &modes);
    assert_int_equal(gd_resonance_compute(&m, &modes, &res, &err), GD_OK);
    assert_int_equal(res.crossing_count, 5 * GD_RESONANCE_HARMONICS);
    assert_int_equal(res.parametric_count, 5);
    gd_assert_rel(res.operating_mesh_frequency_Hz, 140.0, 1e-14);

    int g = find_mode(&res, sqrt(8.8e8 / 34.72) / (2.0 * M_PI));
    double top = 300.0;
    for (size_t i = 0; i < res.crossing_count; i++) {
        const gd_crossing *c = &res.crossing[i];
        /* n = 60 f / (h z_p), and the Campbell line of order h passes
         * through (n, f). */
        gd_assert_rel(c->speed_rpm, 60.0 * c->mode_frequency_Hz / (c->harmonic * 28.0), 1e-14);
        gd_assert_rel(gd_resonance_campbell_Hz(c->harmonic, 28, c->speed_rpm),
                      c->mode_frequency_Hz, 1e-14);
        if (c->mode == g && c->harmonic == 1)
            gd_assert_rel(c->speed_rpm, 1716.99, 1e-5); /* 60 * 801.26 / 28 */
        if (c->harmonic == 1 && c->speed_rpm > top)
            top = c->speed_rpm;
    }
    for (size_t i = 0; i < res.parametric_count; i++) {
        const gd_crossing *q = &res.parametric[i];
        gd_assert_rel(q->mesh_frequency_Hz, 2.0 * q->mode_frequency_Hz, 1e-15);
        gd_assert_rel(q->speed_rpm, 120.0 * q->mode_frequency_Hz / 28.0, 1e-14);
    }
    gd_assert_rel(res.campbell_speed_max_rpm, 1.1 * top, 1e-15);

    m.pinion.mass_kg = 0.0;
    assert_int_equal(gd_resonance_compute(&m, &modes, &res, &err), GD_ERR_INPUT);
}

/* Labels from hand-made shapes. */
static void test_labels(void **state)
{
    (void)state;
    const double mass[6] = {1, 1, 1, 1, 1, 1};
    const double ks[4] = {1, 1, 1, 1};
    const double v[6] = {0, 0, 1, 0, 0, -1};
    gd_mode_energy e;
    const double torsion[6] = {0, 0, 1, 0, 0, -1};
    gd_resonance_mode_energy(mass, ks, 1.0, v, torsion, 4.0, 4.0, 1.0, &e);
    assert_string_equal(e.label, "mesh torsional");
    gd_assert_rel(e.strain_mesh, 1.0, 1e-15);

    const double lateral[6] = {1, 0, 0, 0, 0, 0};
    gd_resonance_mode_energy(mass, ks, 1.0, v, lateral, 1.0, 4.0, 1.0, &e);
    assert_string_equal(e.label, "pinion line-of-action");
    gd_assert_rel(e.strain_support[GD_SUPPORT_Y_P], 1.0, 1e-15);

    const double mixed[6] = {1, 1, 1, 1, 1, 1}; /* a third in each direction */
    gd_resonance_mode_energy(mass, ks, 1.0, v, mixed, 1.0, 4.0, 1.0, &e);
    assert_string_equal(e.label, "coupled");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_pair_shares_and_labels),
        cmocka_unit_test(test_crossings_and_campbell),
        cmocka_unit_test(test_labels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
