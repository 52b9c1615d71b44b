/* test_model.c — the resolved model (gd_model.c) against closed forms:
 * the paper's Table 2 solid discs, the static mesh force, the equivalent
 * mass, damping from ratios, the default time grid, the static start,
 * the projection options, and the right-hand side against the equations of
 * README, The model, energy balance and the conserved angular momentum
 * combination. */
#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "geardyn/model.h"
#include "gd_model_rhs.h"
#include "paper_case.h"

static const double betas[3] = {10.0, 18.0, 25.0};

static void resolve_ok(const gd_case_spec *s, gd_model *m)
{
    gd_error e = {0};
    const gd_status st = gd_model_resolve(s, m, &e);
    if (st != GD_OK)
        print_error("gd_model_resolve: %s\n", e.message);
    assert_int_equal(st, GD_OK);
}

/* Deterministic pseudo-random numbers in [-1, 1) (a 64-bit LCG, Knuth's
 * MMIX constants): reproducible without depending on rand(). */
static double rnd(unsigned long long *x)
{
    *x = *x * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*x >> 11) / 4503599627370496.0 - 1.0;
}

/* A state around the static one: translations of some um, rotations such
 * that delta ranges over about +-3 D (both flanks and the clearance). */
static void random_state(const gd_model *m, unsigned long long *x, double y[GD_STATE_DIM])
{
    for (int i = 0; i < GD_DOF; i++) {
        const bool rot = i == GD_Q_THP || i == GD_Q_THG;
        const double R = i == GD_Q_THP ? m->pinion.mesh_radius_m : m->gear.mesh_radius_m;
        y[i] = 1.5e-4 * rnd(x) / (rot ? R : 10.0);
        y[GD_DOF + i] = 1e-2 * rnd(x) / (rot ? R : 1.0);
    }
}

/* ---- masses, inertias, equivalent mass ---- */

/* The paper's Table 2 (README, Where the paper is wrong, and what geardyn
 * does, point 5): masses and inertias are solid discs of the pitch
 * diameter and face width at beta = 18 deg; compare to the printed digits
 * (half a unit of the last digit). */
static void test_solid_disc_table2(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.pinion.mass_kg = s.pinion.inertia_kg_m2 = 0.0;
    s.gear.mass_kg = s.gear.inertia_kg_m2 = 0.0;
    gd_model m;
    resolve_ok(&s, &m);
    assert_true(m.pinion.mass_derived && m.pinion.inertia_derived);
    assert_true(m.gear.mass_derived && m.gear.inertia_derived);
    gd_assert_abs(m.pinion.mass_kg, 5.985, 0.0005);
    gd_assert_abs(m.gear.mass_kg, 34.736, 0.0005);
    gd_assert_abs(m.pinion.inertia_kg_m2, 0.01038, 0.000005);
    gd_assert_abs(m.gear.inertia_kg_m2, 0.3763, 0.00005);
    gd_model_fini(&m);

    /* Given values are kept and flagged as such. */
    paper_case(&s, 18.0);
    resolve_ok(&s, &m);
    assert_false(m.pinion.mass_derived || m.gear.inertia_derived);
    gd_assert_rel(m.pinion.mass_kg, 5.98, 1e-15);
    gd_assert_rel(m.gear.inertia_kg_m2, 0.3762, 1e-15);
    gd_model_fini(&m);
}

/* An annulus: m = rho pi (r^2 - r_i^2) b, I = m (r^2 + r_i^2)/2 with the
 * pitch radius r = 58.8819 mm at 18 deg (ISO 21771; 4 decimals in mm: relative
 * error of r^2 - r_i^2 below 2e-6, hence the 5e-6). */
static void test_solid_disc_bore(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.pinion.mass_kg = s.pinion.inertia_kg_m2 = 0.0;
    s.teeth.pinion.bore_radius_m = 0.020;
    gd_model m;
    resolve_ok(&s, &m);
    const double r = 58.8819e-3, ri = 0.020, pi = acos(-1.0);
    const double mass = 7850.0 * pi * (r * r - ri * ri) * 0.070;
    gd_assert_rel(m.pinion.mass_kg, mass, 5e-6);
    gd_assert_rel(m.pinion.inertia_kg_m2, 0.5 * mass * (r * r + ri * ri), 5e-6);
    gd_model_fini(&m);

    /* A bore outside the pitch circle cannot be a blank. */
    s.teeth.pinion.bore_radius_m = 0.070;
    gd_error e = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "bore"));
    gd_model_fini(&m);
}

/* Equivalent mass: m_e = I_p I_g / (I_p R_g^2 + I_g R_p^2) = 2.5577 kg at 18 deg. */
static void test_equivalent_mass(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    gd_model m;
    resolve_ok(&s, &m);
    gd_assert_abs(m.equivalent_mass_kg, 2.5577, 0.00005);
    /* the same from the tabulated radii (1e-7 m digits: relative 2e-6) */
    const double Rp = 58.8819e-3, Rg = 147.2047e-3, Ip = 0.0104, Ig = 0.3762;
    gd_assert_rel(m.equivalent_mass_kg, Ip * Ig / (Ip * Rg * Rg + Ig * Rp * Rp), 4e-6);
    gd_model_fini(&m);
}

/* ---- torques and static force ---- */

/* F_n = T_p / (R_p cos b) = 2 T_p / (z_p m_n) in the pitch projection:
 * 1785.714 N per 100 N m at every helix angle; T_g = T_p z_g / z_p. */
static void test_static_force(void **state)
{
    (void)state;
    for (int i = 0; i < 3; i++) {
        gd_case_spec s;
        paper_case(&s, betas[i]);
        gd_model m;
        resolve_ok(&s, &m);
        gd_assert_rel(m.static_force_N, 2.0 * 100.0 / (28 * 4e-3), 1e-12);
        gd_assert_abs(m.static_force_N, 1785.7, 0.05);
        gd_assert_rel(m.pinion.torque_N_m, 100.0, 1e-15);
        gd_assert_rel(m.gear.torque_N_m, 100.0 * 70.0 / 28.0, 1e-12);
        gd_assert_rel(m.helix_angle_rad, betas[i] * paper_deg, 1e-15);
        gd_assert_rel(m.pinion.mesh_radius_m, m.geometry.pinion.pitch_radius_m, 1e-15);
        gd_assert_rel(m.backlash_half_m, 50e-6, 1e-15);
        gd_assert_rel(m.mesh_period_s, 1.0 / 140.0, 1e-15);
        gd_model_fini(&m);
    }
}

/* Line-of-action projection: R = r_b, b = beta_b (ISO 21771 at 18 deg:
 * 54.9923 / 137.4809 mm, 16.8808 deg), and F_n = T_p / (r_bp cos beta_b) =
 * 2 T_p / (z_p m_n cos alpha_n), the normal tooth force (1900.33 N). */
static void test_line_of_action(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.projection = GD_PROJECTION_LINE_OF_ACTION;
    gd_model m;
    resolve_ok(&s, &m);
    gd_assert_abs(m.pinion.mesh_radius_m, 54.9923e-3, 0.6e-7);
    gd_assert_abs(m.gear.mesh_radius_m, 137.4809e-3, 0.6e-7);
    gd_assert_abs(m.helix_angle_rad / paper_deg, 16.8808, 0.6e-4);
    gd_assert_rel(m.helix_angle_rad, m.geometry.base_helix_angle_rad, 1e-15);
    gd_assert_rel(m.static_force_N, 200.0 / (28 * 4e-3 * cos(20.0 * paper_deg)), 1e-12);
    gd_assert_rel(m.gear.torque_N_m, 250.0, 1e-12);
    const double Rp = m.pinion.mesh_radius_m, Rg = m.gear.mesh_radius_m;
    gd_assert_rel(m.equivalent_mass_kg, 0.0104 * 0.3762 / (0.0104 * Rg * Rg + 0.3762 * Rp * Rp),
                  1e-14);
    double v[GD_DOF];
    gd_model_mesh_direction(&m, v);
    gd_assert_rel(v[GD_Q_THP], Rp * cos(m.geometry.base_helix_angle_rad), 1e-15);
    gd_assert_rel(v[GD_Q_ZG], -sin(m.geometry.base_helix_angle_rad), 1e-15);
    gd_model_fini(&m);
}

/* ---- damping from ratios ---- */

static void test_damping(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    gd_model m;
    resolve_ok(&s, &m);
    gd_assert_rel(m.c_m_N_s_per_m, 2.0 * 0.05 * sqrt(4.9e8 * m.equivalent_mass_kg), 1e-14);
    gd_assert_rel(m.c_m_N_s_per_m, 2.0 * 0.05 * sqrt(4.9e8 * 2.5577), 2e-5);
    gd_assert_rel(m.pinion.c_y_N_s_per_m, 2.0 * 0.02 * sqrt(7.6e8 * 5.98), 1e-14);
    gd_assert_rel(m.pinion.c_z_N_s_per_m, 2.0 * 0.02 * sqrt(7.6e8 * 5.98), 1e-14);
    gd_assert_rel(m.gear.c_y_N_s_per_m, 2.0 * 0.02 * sqrt(8.8e8 * 34.72), 1e-14);
    gd_assert_rel(m.gear.c_z_N_s_per_m, 2.0 * 0.02 * sqrt(8.8e8 * 34.72), 1e-14);
    gd_model_fini(&m);

    /* given values (0 included) win over the ratios */
    s.mesh_damping_N_s_per_m = 1234.5;
    s.pinion.support_c_z_N_s_per_m = 0.0;
    s.gear.support_c_y_N_s_per_m = 77.0;
    resolve_ok(&s, &m);
    gd_assert_rel(m.c_m_N_s_per_m, 1234.5, 1e-15);
    gd_assert_abs(m.pinion.c_z_N_s_per_m, 0.0, 0.0);
    gd_assert_rel(m.gear.c_y_N_s_per_m, 77.0, 1e-15);
    gd_assert_rel(m.pinion.c_y_N_s_per_m, 2.0 * 0.02 * sqrt(7.6e8 * 5.98), 1e-14);
    gd_model_fini(&m);
}

/* ---- time grid ---- */

static void test_default_step(void **state)
{
    (void)state;
    for (int i = 0; i < 3; i++) {
        gd_case_spec s;
        paper_case(&s, betas[i]);
        gd_model m;
        resolve_ok(&s, &m);
        const double f_max = m.natural_frequencies_Hz[GD_DOF - 1];
        const double need = fmax(100.0, 50.0 * f_max * m.mesh_period_s);
        const int N = m.steps_per_mesh_period;
        assert_int_equal(N % 128, 0);
        assert_true(N >= need);
        assert_true(N - 128 < need); /* the smallest such multiple */
        assert_int_equal(m.output_stride, N / 128);
        assert_int_equal(m.rows_per_mesh_period, 128);
        gd_assert_rel(m.dt_s, m.mesh_period_s / N, 1e-15);
        assert_int_equal(m.n_steps % (size_t)m.output_stride, 0);
        gd_assert_rel((double)m.n_steps * m.dt_s, 1.0, 1e-12);
        gd_assert_rel(m.t_end_s, 1.0, 1e-12);
        gd_assert_rel(m.t_steady_s, 0.5, 1e-15);
        assert_int_equal(m.method, GD_METHOD_RK4);
        gd_assert_rel(m.rtol, 1e-8, 0.0);
        gd_assert_rel(m.atol, 1e-12, 0.0);
        /* the highest mode near 2.9 kHz: 1024 or 1152 steps */
        assert_true(f_max > 2500.0 && f_max < 3500.0);
        gd_model_fini(&m);
    }
}

static void test_given_step(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    gd_model m;

    s.steps_per_mesh_period = 1000; /* largest divisor leaving >= 100 rows: 10 */
    resolve_ok(&s, &m);
    assert_int_equal(m.output_stride, 10);
    assert_int_equal(m.rows_per_mesh_period, 100);
    gd_assert_rel(m.dt_s, 1.0 / 140000.0, 1e-15);
    assert_int_equal(m.n_steps, 140000);
    gd_model_fini(&m);

    s.steps_per_mesh_period = 997; /* prime: every step is a row */
    resolve_ok(&s, &m);
    assert_int_equal(m.output_stride, 1);
    assert_int_equal(m.rows_per_mesh_period, 997);
    gd_model_fini(&m);

    s.steps_per_mesh_period = 1000;
    s.output_stride = 7; /* does not divide: rows drift in phase */
    resolve_ok(&s, &m);
    assert_int_equal(m.output_stride, 7);
    assert_int_equal(m.rows_per_mesh_period, 0);
    assert_int_equal(m.n_steps % 7, 0);
    assert_true((double)m.n_steps * m.dt_s >= 1.0 - 1e-12);
    assert_true((double)m.n_steps * m.dt_s < 1.0 + 7 * m.dt_s);
    gd_model_fini(&m);

    s.steps_per_mesh_period = 0; /* automatic N, given stride: N a multiple of it */
    s.output_stride = 10;
    resolve_ok(&s, &m);
    assert_int_equal(m.steps_per_mesh_period % 10, 0);
    assert_true(m.steps_per_mesh_period >= 50.0 * m.natural_frequencies_Hz[5] * m.mesh_period_s);
    assert_int_equal(m.rows_per_mesh_period, m.steps_per_mesh_period / 10);
    gd_model_fini(&m);

    /* A stride dividing the default N keeps N (the rows are a subset or a
     * superset of the default ones, at the same steps); another stride
     * rounds it up to the next multiple. At 10 deg 50 f_max T_m = 1046.8,
     * so N_default = 1152, where the old rule (a multiple of the stride
     * above 1046.8) gave 1056 for a stride of 16 and 1047 for 3. */
    paper_case(&s, 10.0);
    resolve_ok(&s, &m);
    const int n_default = m.steps_per_mesh_period;
    gd_model_fini(&m);
    const int strides[] = {1, 2, 16, 128, 3};
    for (size_t i = 0; i < sizeof strides / sizeof strides[0]; i++) {
        s.output_stride = strides[i];
        resolve_ok(&s, &m);
        const int expect = strides[i] * ((n_default + strides[i] - 1) / strides[i]);
        if (m.steps_per_mesh_period != expect)
            print_error("stride %d: N = %d, expected %d (default %d)\n", strides[i],
                        m.steps_per_mesh_period, expect, n_default);
        assert_int_equal(m.steps_per_mesh_period, expect);
        gd_model_fini(&m);
    }
    /* A stride beyond the step limit per period is refused, not run. */
    s.output_stride = 100000000;
    gd_error e = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e), GD_ERR_INPUT);
    assert_non_null(strstr(e.message, "use a smaller stride"));
    paper_case(&s, 18.0);

    /* t_end off the grid is rounded up to the next row */
    s.steps_per_mesh_period = 1000;
    s.output_stride = 10;
    s.t_end_s = 0.0101;
    s.t_steady_s = 0.0;
    resolve_ok(&s, &m);
    assert_int_equal(m.n_steps, 1420);
    gd_assert_rel(m.t_end_s, 1420.0 / 140000.0, 1e-15);
    gd_model_fini(&m);
}

/* ---- validation that needs the resolved model ---- */

static void expect_error(const gd_case_spec *s, gd_status want, const char *needle)
{
    gd_model m;
    gd_error e = {0};
    assert_int_equal(gd_model_resolve(s, &m, &e), want);
    assert_int_equal(e.status, want);
    if (needle != NULL && strstr(e.message, needle) == NULL) {
        print_error("message \"%s\" lacks \"%s\"\n", e.message, needle);
        fail();
    }
    gd_model_fini(&m); /* safe after a failed resolve */
}

static void test_validation(void **state)
{
    (void)state;
    gd_case_spec s;
    const double T = 1.0 / 140.0;

    paper_case(&s, 18.0);
    s.t_steady_s = 1.0;
    expect_error(&s, GD_ERR_INPUT, "t_steady = 1 s");

    paper_case(&s, 18.0);
    s.t_steady_s = 1.0 - 0.5 * T; /* half a mesh period of steady state */
    expect_error(&s, GD_ERR_INPUT, "0.5 mesh periods");

    paper_case(&s, 18.0);
    s.t_steady_s = 1.0 - 1.5 * T; /* between 1 and 2 periods: allowed */
    gd_model m;
    resolve_ok(&s, &m);
    gd_model_fini(&m);

    paper_case(&s, 18.0);
    s.pinion.mass_kg = -1.0;
    expect_error(&s, GD_ERR_INPUT, "pinion: mass = -1 kg");

    paper_case(&s, 18.0);
    s.gear.support_k_z_N_per_m = 0.0;
    expect_error(&s, GD_ERR_INPUT, "gear: axial support stiffness = 0");

    paper_case(&s, 18.0);
    s.pinion_speed_rpm = 0.0;
    expect_error(&s, GD_ERR_INPUT, "speed");

    /* the stiffness module's refusal is passed on as it is */
    paper_case(&s, 18.0);
    s.stiffness.amplitude_N_per_m = 6e8;
    expect_error(&s, GD_ERR_STIFFNESS, NULL);

    /* fini on a zeroed model */
    gd_model z;
    memset(&z, 0, sizeof z);
    gd_model_fini(&z);
}

/* Each refusal names the case-file key(s) at fault, most responsible first,
 * so that the CLI can point at their lines; detail is the message without a
 * subject that only restates the first key's value. */
static void expect_key(const gd_case_spec *s, const char *key, const char *detail_start)
{
    gd_model m;
    gd_error e = {0};
    assert_int_not_equal(gd_model_resolve(s, &m, &e), GD_OK);
    if (strcmp(e.key, key) != 0)
        print_error("\"%s\": key \"%s\", expected \"%s\"\n", e.message, e.key, key);
    assert_string_equal(e.key, key);
    if (strncmp(gd_error_detail(&e), detail_start, strlen(detail_start)) != 0) {
        print_error("detail \"%s\" does not start with \"%s\"\n", gd_error_detail(&e),
                    detail_start);
        fail();
    }
    gd_model_fini(&m);
}

static void test_error_keys(void **state)
{
    (void)state;
    const double T = 1.0 / 140.0;
    gd_case_spec s;

    /* eps_alpha = 1.6028 > 1 at 18 deg makes the paper's L = b (1 + eps_alpha
     * cos 2 pi tau) negative first at tau = acos(-1/1.6028)/(2 pi) = 0.3572. */
    paper_case(&s, 18.0);
    s.stiffness.model = GD_STIFFNESS_PAPER_LITERAL;
    expect_key(&s, "stiffness.model", "k <= 0 at mesh phase tau = 0.3572 ");

    /* 5 pinion teeth: interference (test_geometry's numbers), the pinion's
     * teeth then its shift, as the message advises. */
    paper_case(&s, 18.0);
    s.teeth.pinion.teeth = 5;
    expect_key(&s, "pinion.teeth,pinion.profile_shift", "involute interference: the gear tip");

    /* x = 2: a pointed pinion tooth (test_geometry's numbers). */
    paper_case(&s, 18.0);
    s.teeth.pinion.profile_shift = s.teeth.gear.profile_shift = 2.0;
    expect_key(&s, "pinion.profile_shift,pinion.addendum_coeff", "pinion: pointed teeth");

    /* Half a mesh period of steady window: t_steady_s, then t_end_s, then
     * the speed that sets T_m. */
    paper_case(&s, 18.0);
    s.t_steady_s = 1.0 - 0.5 * T;
    expect_key(&s, "solver.t_steady_s,solver.t_end_s,operation.pinion_speed_rpm",
               "the steady window");

    paper_case(&s, 18.0);
    s.t_steady_s = 1.0;
    expect_key(&s, "solver.t_steady_s,solver.t_end_s", "t_steady = 1 s");

    paper_case(&s, 18.0);
    s.pinion.mass_kg = s.pinion.inertia_kg_m2 = 0.0;
    s.teeth.gear.bore_radius_m = 0.200;   /* outside r = 147.2 mm */
    s.gear.mass_kg = 0.0;
    expect_key(&s, "gear.bore_diameter_mm", "gear: bore radius = 200 mm");

    paper_case(&s, 18.0);
    s.output_stride = 100000000;
    expect_key(&s, "solver.output_stride", "an output stride of 100000000");

    paper_case(&s, 18.0);
    s.gear.support_k_z_N_per_m = 0.0;
    expect_key(&s, "gear.support_stiffness_z_N_per_m", "gear: axial support stiffness = 0");

    /* Too many steps for the highest natural frequency: the support that
     * makes the fastest mode is named. */
    paper_case(&s, 18.0);
    s.pinion.support_k_y_N_per_m = s.pinion.support_k_z_N_per_m = 1e22;
    expect_key(&s, "pinion.support_stiffness_y_N_per_m", "highest natural frequency");
}

/* ---- the equations ---- */

/* f and its potential: Phi' = f (central differences are exact for the
 * piecewise quadratic Phi away from the kinks at +-D, so only round-off,
 * ~ eps Phi / h, remains). */
static void test_backlash_function(void **state)
{
    (void)state;
    const double D = 50e-6;
    gd_assert_rel(gd_model_backlash(2.0 * D, D), D, 1e-15);
    gd_assert_rel(gd_model_backlash(-3.0 * D, D), -2.0 * D, 1e-15);
    assert_true(gd_model_backlash(0.5 * D, D) == 0.0);
    assert_true(gd_model_backlash(D, D) == 0.0 && gd_model_backlash(-D, D) == 0.0);
    assert_true(gd_model_backlash(0.0, 0.0) == 0.0);
    gd_assert_rel(gd_model_backlash(1e-7, 0.0), 1e-7, 0.0);
    gd_assert_rel(gd_model_backlash_potential(3.0 * D, D), 2.0 * D * D, 1e-15);
    gd_assert_rel(gd_model_backlash_potential(-2.0 * D, D), 0.5 * D * D, 1e-15);
    assert_true(gd_model_backlash_potential(0.9 * D, D) == 0.0);

    const double h = 1e-3 * D;
    for (int i = -400; i <= 400; i++) {
        const double x = 4.0 * D * i / 400.0 + 0.37 * h; /* off the kinks by > h */
        if (fabs(fabs(x) - D) <= h)
            continue;
        const double dPhi = (gd_model_backlash_potential(x + h, D) -
                             gd_model_backlash_potential(x - h, D)) / (2.0 * h);
        gd_assert_abs(dPhi, gd_model_backlash(x, D), 1e-9 * D);
    }
}

/* Mesh damping only in contact when damping_in_backlash is false. */
static void test_mesh_force(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    gd_model m;
    resolve_ok(&s, &m);
    const double D = m.backlash_half_m, c = m.c_m_N_s_per_m, k = 4.9e8;
    gd_assert_rel(gd_model_mesh_force(&m, k, 0.5 * D, 0.1), c * 0.1, 1e-15);
    gd_assert_rel(gd_model_mesh_force(&m, k, 2.0 * D, 0.1), k * D + c * 0.1, 1e-15);
    m.damping_in_backlash = false;
    assert_true(gd_model_mesh_force(&m, k, 0.5 * D, 0.1) == 0.0);
    gd_assert_rel(gd_model_mesh_force(&m, k, -2.0 * D, 0.1), -k * D + c * 0.1, 1e-15);
    gd_model_fini(&m);
}

/* The rhs against an independent transcription of README, The model. */
static void test_rhs_equations(void **state)
{
    (void)state;
    unsigned long long x = 12345;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        gd_model m;
        resolve_ok(&s, &m);
        const double b = betas[ib] * paper_deg, D = 50e-6;
        const double Rp = m.pinion.mesh_radius_m, Rg = m.gear.mesh_radius_m;
        for (int trial = 0; trial < 50; trial++) {
            double y[GD_STATE_DIM], dy[GD_STATE_DIM];
            random_state(&m, &x, y);
            const double t = 0.01 * (rnd(&x) + 1.0);
            assert_int_equal(gd_model_rhs(t, y, dy, &m), 0);
            const double yp = y[0], zp = y[1], thp = y[2], yg = y[3], zg = y[4], thg = y[5];
            const double vyp = y[6], vzp = y[7], wp = y[8], vyg = y[9], vzg = y[10], wg = y[11];
            const double delta = cos(b) * (yp - yg + Rp * thp - Rg * thg) + sin(b) * (zp - zg);
            const double ddelta = cos(b) * (vyp - vyg + Rp * wp - Rg * wg) + sin(b) * (vzp - vzg);
            const double k_mean[3] = {5.2e8, 4.9e8, 4.7e8}, k_amp[3] = {1.8e8, 1.2e8, 0.9e8};
            const double k = k_mean[ib] + k_amp[ib] * cos(2.0 * acos(-1.0) * t * 140.0);
            const double f = delta > D ? delta - D : delta < -D ? delta + D : 0.0;
            const double Fn = k * f + m.c_m_N_s_per_m * ddelta;
            const double Fy = cos(b) * Fn, Fz = sin(b) * Fn;
            const double mp = 5.98, mg = 34.72, Ip = 0.0104, Ig = 0.3762;
            const gd_body *p = &m.pinion, *g = &m.gear;
            const double want[GD_DOF] = {
                (-Fy - p->c_y_N_s_per_m * vyp - 7.6e8 * yp) / mp,
                (-Fz - p->c_z_N_s_per_m * vzp - 7.6e8 * zp) / mp,
                (100.0 - Rp * Fy) / Ip,
                (Fy - g->c_y_N_s_per_m * vyg - 8.8e8 * yg) / mg,
                (Fz - g->c_z_N_s_per_m * vzg - 8.8e8 * zg) / mg,
                (Rg * Fy - 100.0 * Rg / Rp) / Ig,
            };
            /* scale: the largest force in the equation over the mass */
            const double scale[GD_DOF] = {
                (fabs(Fn) + 1e5) / mp, (fabs(Fn) + 1e5) / mp, (100.0 + Rp * fabs(Fn)) / Ip,
                (fabs(Fn) + 1e5) / mg, (fabs(Fn) + 1e5) / mg, (250.0 + Rg * fabs(Fn)) / Ig,
            };
            for (int i = 0; i < GD_DOF; i++) {
                gd_assert_rel(dy[i], y[GD_DOF + i], 0.0);
                gd_assert_abs(dy[GD_DOF + i], want[i], 1e-12 * scale[i]);
            }
        }
        gd_model_fini(&m);
    }
}

/* Energy balance: E = T + sum k_i q_i^2/2 + k Phi(delta) - T_p th_p + T_g th_g
 * with constant k has dE/dt = -sum c_i q_i'^2 - c_m delta'^2 (the mesh term
 * only in contact when damping_in_backlash is false). Checks every sign of
 * the rhs at once. Tolerance: 1e-11 of the largest power term. */
static double energy_rate_error(const gd_model *m, const double *y, double *scale)
{
    double dy[GD_STATE_DIM], mass[GD_DOF], ks[GD_DOF] = {0}, cs[GD_DOF] = {0};
    gd_model_rhs(0.0, y, dy, (void *)m);
    gd_model_mass_diagonal(m, mass);
    ks[0] = m->pinion.k_y_N_per_m, ks[1] = m->pinion.k_z_N_per_m;
    ks[3] = m->gear.k_y_N_per_m, ks[4] = m->gear.k_z_N_per_m;
    cs[0] = m->pinion.c_y_N_s_per_m, cs[1] = m->pinion.c_z_N_s_per_m;
    cs[3] = m->gear.c_y_N_s_per_m, cs[4] = m->gear.c_z_N_s_per_m;
    const double delta = gd_model_delta(m, y), ddelta = gd_model_delta(m, y + GD_DOF);
    const double k = m->stiffness.mean_N_per_m, D = m->backlash_half_m;
    double terms[4 * GD_DOF + 4];
    int n = 0;
    for (int i = 0; i < GD_DOF; i++) {
        const double u = y[GD_DOF + i];
        terms[n++] = mass[i] * u * dy[GD_DOF + i];
        terms[n++] = ks[i] * y[i] * u;
        terms[n++] = cs[i] * u * u; /* dissipation, added back */
    }
    terms[n++] = k * gd_model_backlash(delta, D) * ddelta;
    terms[n++] = -m->pinion.torque_N_m * y[GD_DOF + GD_Q_THP];
    terms[n++] = m->gear.torque_N_m * y[GD_DOF + GD_Q_THG];
    const bool in_contact = fabs(delta) > D;
    terms[n++] = m->damping_in_backlash || in_contact ? m->c_m_N_s_per_m * ddelta * ddelta : 0.0;
    double sum = 0.0;
    *scale = 0.0;
    for (int i = 0; i < n; i++) {
        sum += terms[i];
        *scale = fmax(*scale, fabs(terms[i]));
    }
    return sum;
}

static void test_energy_balance(void **state)
{
    (void)state;
    unsigned long long x = 777;
    for (int variant = 0; variant < 3; variant++) {
        gd_case_spec s;
        paper_case(&s, betas[variant]);
        s.stiffness.amplitude_N_per_m = 0.0;
        s.damping_in_backlash = variant != 1;
        if (variant == 2)
            s.projection = GD_PROJECTION_LINE_OF_ACTION;
        gd_model m;
        resolve_ok(&s, &m);
        for (int trial = 0; trial < 200; trial++) {
            double y[GD_STATE_DIM], scale;
            random_state(&m, &x, y);
            const double r = energy_rate_error(&m, y, &scale);
            gd_assert_abs(r, 0.0, 1e-11 * scale);
        }
        gd_model_fini(&m);
    }
}

/* Rigid-body mode: with T_g = T_p R_g / R_p, R_g I_p th_p' + R_p I_g th_g' is
 * conserved whatever the state, stiffness phase and damping. */
static void test_rigid_body_invariant(void **state)
{
    (void)state;
    unsigned long long x = 4242;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        if (ib == 1)
            s.projection = GD_PROJECTION_LINE_OF_ACTION;
        gd_model m;
        resolve_ok(&s, &m);
        const double Rp = m.pinion.mesh_radius_m, Rg = m.gear.mesh_radius_m;
        const double Ip = m.pinion.inertia_kg_m2, Ig = m.gear.inertia_kg_m2;
        for (int trial = 0; trial < 200; trial++) {
            double y[GD_STATE_DIM], dy[GD_STATE_DIM];
            random_state(&m, &x, y);
            gd_model_rhs(0.05 * (rnd(&x) + 1.0), y, dy, &m);
            const double a = Rg * Ip * dy[GD_DOF + GD_Q_THP], b = Rp * Ig * dy[GD_DOF + GD_Q_THG];
            /* each term is R_g (T_p - R_p F_y): compare to its size */
            gd_assert_abs(a + b, 0.0, 1e-13 * (fabs(a) + fabs(b) + Rg * 100.0));
        }
        gd_model_fini(&m);
    }
}

/* gd_model_rhs_along (the mesh direction handed in, as the generic and
 * adaptive solves call it) gives gd_model_rhs's bits: every derivative
 * compared as bytes, over random states, times and both projections, with
 * damping in and out of the backlash. */
static void test_rhs_along_same_bits(void **state)
{
    (void)state;
    unsigned long long x = 777;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        if (ib == 1)
            s.projection = GD_PROJECTION_LINE_OF_ACTION;
        if (ib == 2)
            s.damping_in_backlash = false;
        gd_model m;
        resolve_ok(&s, &m);
        double v[GD_DOF];
        gd_model_mesh_direction(&m, v);
        for (int trial = 0; trial < 200; trial++) {
            double y[GD_STATE_DIM], a[GD_STATE_DIM], b[GD_STATE_DIM];
            random_state(&m, &x, y);
            const double t = 0.05 * (rnd(&x) + 1.0);
            assert_int_equal(gd_model_rhs(t, y, a, &m), 0);
            assert_int_equal(gd_model_rhs_along(&m, v, t, y, b), 0);
            assert_memory_equal(a, b, sizeof a);
        }
        gd_model_fini(&m);
    }
}

/* The static start makes the rhs vanish with constant stiffness: every
 * acceleration below 1e-10 of F/m (round-off in delta is ~1e-16 of
 * R th ~ 1e-4 m, times k / m). */
static void test_static_state(void **state)
{
    (void)state;
    for (int variant = 0; variant < 5; variant++) {
        gd_case_spec s;
        paper_case(&s, betas[variant % 3]);
        s.stiffness.amplitude_N_per_m = 0.0;
        if (variant == 3)
            s.projection = GD_PROJECTION_LINE_OF_ACTION;
        if (variant == 4)
            s.pinion_torque_N_m = -300.0; /* reverse: back flanks */
        gd_model m;
        resolve_ok(&s, &m);
        const double *y = m.initial_state;
        double dy[GD_STATE_DIM], mass[GD_DOF];
        gd_model_rhs(0.0, y, dy, &m);
        gd_model_mass_diagonal(&m, mass);
        const double F = fabs(m.static_force_N);
        for (int i = 0; i < GD_DOF; i++) {
            assert_true(y[GD_DOF + i] == 0.0);
            assert_true(dy[i] == 0.0);
            const double R = i == GD_Q_THP ? m.pinion.mesh_radius_m
                             : i == GD_Q_THG ? m.gear.mesh_radius_m
                                             : 1.0;
            gd_assert_abs(dy[GD_DOF + i], 0.0, 1e-10 * F * R / mass[i]);
        }
        const double D = 50e-6, sgn = m.static_force_N > 0 ? 1.0 : -1.0;
        gd_assert_rel(gd_model_delta(&m, y), sgn * D + m.static_force_N / m.stiffness.mean_N_per_m,
                      1e-12);
        assert_true(y[GD_Q_THG] == 0.0);
        gd_assert_rel(y[GD_Q_YP], -m.static_force_N * cos(m.helix_angle_rad) / 7.6e8, 1e-15);
        gd_assert_rel(y[GD_Q_ZG], m.static_force_N * sin(m.helix_angle_rad) / 8.8e8, 1e-15);
        gd_model_fini(&m);
    }

    gd_case_spec s;
    paper_case(&s, 18.0);
    s.start = GD_START_ZERO;
    gd_model m;
    resolve_ok(&s, &m);
    for (int i = 0; i < GD_STATE_DIM; i++)
        assert_true(m.initial_state[i] == 0.0);
    gd_model_fini(&m);
}

/* K = K_supports + k_mean v v^T, symmetric; printed signs flip the mesh
 * terms of the rotational rows only. */
static void test_stiffness_matrix(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    gd_model m;
    resolve_ok(&s, &m);
    double K[36], P[36], v[GD_DOF];
    gd_model_stiffness_matrix(&m, false, K);
    gd_model_stiffness_matrix(&m, true, P);
    gd_model_mesh_direction(&m, v);
    const double b = 18.0 * paper_deg, Rp = m.pinion.mesh_radius_m;
    gd_assert_rel(K[0 * 6 + 0], 7.6e8 + 4.9e8 * cos(b) * cos(b), 1e-15);
    gd_assert_rel(K[4 * 6 + 4], 8.8e8 + 4.9e8 * sin(b) * sin(b), 1e-15);
    gd_assert_rel(K[2 * 6 + 2], 4.9e8 * Rp * Rp * cos(b) * cos(b), 1e-15);
    gd_assert_rel(K[2 * 6 + 3], -4.9e8 * Rp * cos(b) * cos(b), 1e-15);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            assert_true(K[i * 6 + j] == K[j * 6 + i]);
            const bool rot = i == 2 || i == 5;
            assert_true(P[i * 6 + j] == (rot ? -K[i * 6 + j] : K[i * 6 + j]));
        }
    double mass[GD_DOF];
    gd_model_mass_diagonal(&m, mass);
    gd_assert_rel(mass[1], 5.98, 0.0);
    gd_assert_rel(mass[5], 0.3762, 0.0);
    gd_model_fini(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solid_disc_table2),
        cmocka_unit_test(test_solid_disc_bore),
        cmocka_unit_test(test_equivalent_mass),
        cmocka_unit_test(test_static_force),
        cmocka_unit_test(test_line_of_action),
        cmocka_unit_test(test_damping),
        cmocka_unit_test(test_default_step),
        cmocka_unit_test(test_given_step),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_backlash_function),
        cmocka_unit_test(test_mesh_force),
        cmocka_unit_test(test_rhs_equations),
        cmocka_unit_test(test_energy_balance),
        cmocka_unit_test(test_rigid_body_invariant),
        cmocka_unit_test(test_rhs_along_same_bits),
        cmocka_unit_test(test_static_state),
        cmocka_unit_test(test_stiffness_matrix),
        cmocka_unit_test(test_error_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
