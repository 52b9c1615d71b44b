/* test_step.c — the RK4 step of gd_model_resolve against RK4's stability
 * region (gd_step.c): the boundary of |R(z)| = 1 along rays in closed form,
 * the paper's step unchanged, heavy damping that shrinks the automatic step
 * (and solves as the adaptive method does), the chosen step checked with
 * eigenvalues this test computes itself, and explicit steps refused. */
#include "gd_test.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "geardyn/summary.h"
#include "gd_step.h"
#include "paper_case.h"

static void resolve_ok(const gd_case_spec *s, gd_model *m)
{
    gd_error e = {0};
    const gd_status st = gd_model_resolve(s, m, &e);
    if (st != GD_OK)
        print_error("gd_model_resolve: %s\n", e.message);
    assert_int_equal(st, GD_OK);
}

/* R(z) of classical RK4 written out term by term (not gd_step's Horner). */
static double amp(double complex z)
{
    return cabs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0);
}

/* The largest |R(lambda dt)| over the eigenvalues of the linearised pair at
 * mesh stiffness k and mesh damping c, built here from the model's fields
 * (the equations of gd_model_rhs), leaving out the rigid-body pair. */
static double max_amp(const gd_model *m, double k, double c, double dt)
{
    double v[GD_DOF], M[GD_DOF], A[144] = {0};
    gd_model_mesh_direction(m, v);
    gd_model_mass_diagonal(m, M);
    const double kd[GD_DOF] = {m->pinion.k_y_N_per_m, m->pinion.k_z_N_per_m, 0,
                               m->gear.k_y_N_per_m, m->gear.k_z_N_per_m, 0};
    const double cd[GD_DOF] = {m->pinion.c_y_N_s_per_m, m->pinion.c_z_N_s_per_m, 0,
                               m->gear.c_y_N_s_per_m, m->gear.c_z_N_s_per_m, 0};
    for (int i = 0; i < 6; i++) {
        A[i * 12 + 6 + i] = 1.0;
        for (int j = 0; j < 6; j++) {
            A[(6 + i) * 12 + j] = -(k * v[i] * v[j] + (i == j ? kd[i] : 0.0)) / M[i];
            A[(6 + i) * 12 + 6 + j] = -(c * v[i] * v[j] + (i == j ? cd[i] : 0.0)) / M[i];
        }
    }
    double wr[12], wi[12], dummy[1];
    assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 12, A, 12, wr, wi, dummy, 1,
                                   dummy, 1), 0);
    double big = 0.0, worst = 0.0;
    for (int i = 0; i < 12; i++)
        big = fmax(big, hypot(wr[i], wi[i]));
    for (int i = 0; i < 12; i++)
        if (hypot(wr[i], wi[i]) > 1e-6 * big)
            worst = fmax(worst, amp(CMPLX(fmin(wr[i], 0.0), wi[i]) * dt));
    return worst;
}

static double worst_amp(const gd_model *m, double dt)
{
    double w = fmax(max_amp(m, m->stiffness.max_N_per_m, m->c_m_N_s_per_m, dt),
                    max_amp(m, m->stiffness.min_N_per_m, m->c_m_N_s_per_m, dt));
    return fmax(w, max_amp(m, 0.0, m->c_m_N_s_per_m, dt));   /* clearance open */
}

/* Heavy dampers: 1e6 N s/m in the mesh, or 1e7 N s/m on the pinion's
 * radial support. */
static void heavy_mesh(gd_case_spec *s)
{
    paper_case(s, 10.0);
    s->mesh_damping_N_s_per_m = 1e6;
}

static void heavy_support(gd_case_spec *s)
{
    paper_case(s, 10.0);
    s->pinion.support_c_y_N_s_per_m = 1e7;
}

static void test_boundary_closed_forms(void **state)
{
    (void)state;
    /* Along the negative real axis 1 + x + x^2/2 + x^3/6 + x^4/24 = -1 at
     * x = -2.785293563405282; along the imaginary axis |R(iy)|^2 =
     * 1 - y^6/72 + y^8/576 = 1 at y = 2 sqrt 2. */
    gd_assert_abs(gd_step_rk4_boundary(-1.0), 2.785293563405282, 1e-9);
    gd_assert_abs(gd_step_rk4_boundary(CMPLX(0.0, 1.0)), 2.0 * sqrt(2.0), 1e-9);
    gd_assert_abs(gd_step_rk4_boundary(CMPLX(1e-12, -1.0)), 2.0 * sqrt(2.0), 1e-9);
    /* A damped oscillator: lambda = -zeta w +- i w sqrt(1 - zeta^2); the
     * boundary is where |R| = 1, and inside it |R| < 1. */
    const double zetas[] = {0.01, 0.2, 0.5, 0.9};
    for (int i = 0; i < 4; i++) {
        const double zeta = zetas[i];
        const double complex lam = CMPLX(-zeta, sqrt(1.0 - zeta * zeta));
        const double r = gd_step_rk4_boundary(lam);
        assert_true(r > 2.5 && r < 3.0);
        gd_assert_abs(amp(r * lam), 1.0, 1e-9);
        assert_true(amp(1.001 * r * lam) > 1.0);
        for (int j = 1; j < 100; j++)
            assert_true(amp(r * lam * j / 100.0) < 1.0);
        gd_assert_abs(gd_step_rk4_boundary(conj(lam)), r, 1e-12);
    }
}

/* (a) The paper's cases keep today's step: 1152 steps per mesh period at
 * 10 deg (50 per period of the highest mode, rounded up to 128 rows), and
 * the same without any damping. */
static void test_paper_step_unchanged(void **state)
{
    (void)state;
    for (int undamped = 0; undamped < 2; undamped++) {
        gd_case_spec s;
        paper_case(&s, 10.0);
        if (undamped)
            s.mesh_damping_ratio = s.support_damping_ratio = 0.0;
        gd_model m;
        resolve_ok(&s, &m);
        assert_int_equal(m.steps_per_mesh_period, 1152);
        assert_int_equal(m.output_stride, 9);
        assert_true(m.dt_s == m.mesh_period_s / 1152.0);
        assert_int_equal(m.n_steps, 161280);
        /* The accuracy rule is the one that binds: stability alone would
         * allow a step several times as long. */
        double dt_max;
        gd_error e = {0};
        assert_int_equal(gd_step_rk4_dt_max(&m, &dt_max, &e), GD_OK);
        assert_true(dt_max > 5.0 * m.dt_s);
        gd_model_fini(&m);
    }
}

/* (b) + (c) Heavy damping: the automatic step is shorter than the paper's,
 * every eigenvalue times it is inside RK4's region with the margin, and the
 * solve agrees with the adaptive method on delta's peak-to-peak. */
static void check_heavy(void (*make)(gd_case_spec *), int expect_n)
{
    gd_case_spec s;
    make(&s);
    s.t_end_s = 0.2;
    s.t_steady_s = 0.1;
    gd_model m;
    resolve_ok(&s, &m);
    assert_int_equal(m.steps_per_mesh_period, expect_n);
    assert_true(m.steps_per_mesh_period > 1152);
    assert_true(worst_amp(&m, m.dt_s) <= 1.0);
    /* The margin: 1/0.8 of the step is still inside, 1/0.8 of the limit
     * that gd_step found (plus 1 %) is outside. */
    double dt_max;
    gd_error e = {0};
    assert_int_equal(gd_step_rk4_dt_max(&m, &dt_max, &e), GD_OK);
    assert_true(m.dt_s <= GD_STEP_RK4_MARGIN * dt_max);
    assert_true(worst_amp(&m, dt_max) <= 1.0 + 1e-9);
    assert_true(worst_amp(&m, 1.01 * dt_max) > 1.0);

    gd_response r;
    assert_int_equal(gd_solve(&m, &r, &e), GD_OK);
    gd_summary sum;
    gd_summary_compute(&m, &r, &sum);

    /* The adaptive method on the same output grid. */
    gd_case_spec sa = s;
    sa.method = GD_METHOD_ADAPTIVE;
    sa.steps_per_mesh_period = m.steps_per_mesh_period;
    sa.output_stride = m.output_stride;
    gd_model ma;
    resolve_ok(&sa, &ma);
    assert_int_equal(ma.n_steps, m.n_steps);
    gd_response ra;
    assert_int_equal(gd_solve(&ma, &ra, &e), GD_OK);
    gd_summary suma;
    gd_summary_compute(&ma, &ra, &suma);
    const double p = sum.steady[GD_SIG_DELTA].p2p, pa = suma.steady[GD_SIG_DELTA].p2p;
    print_message("N = %d, dt = %.6g s, dt_max = %.6g s, delta p2p rk4 %.9g m, adaptive "
                  "%.9g m (%.3g relative)\n", m.steps_per_mesh_period, m.dt_s, dt_max, p, pa,
                  fabs(p - pa) / pa);
    assert_true(pa > 0.0);
    assert_true(fabs(p - pa) <= 1e-3 * pa);
    gd_response_fini(&r);
    gd_response_fini(&ra);
    gd_model_fini(&m);
    gd_model_fini(&ma);
}

static void test_heavy_mesh_damping(void **state)
{
    (void)state;
    check_heavy(heavy_mesh, 1792);
}

static void test_heavy_support_damping(void **state)
{
    (void)state;
    check_heavy(heavy_support, 5376);
}

/* (d) An explicit step outside the region is refused with the key and the
 * limit; the limit itself is accepted. Without damping the same step is
 * fine. Past 1e7 steps per period the step is refused whatever it is. */
static void test_explicit_step(void **state)
{
    (void)state;
    gd_case_spec s;
    heavy_mesh(&s);
    gd_model m;
    resolve_ok(&s, &m);
    double dt_max;
    gd_error e = {0};
    assert_int_equal(gd_step_rk4_dt_max(&m, &dt_max, &e), GD_OK);
    const int n_min = (int)ceil(m.mesh_period_s / dt_max);
    assert_int_equal(n_min, 1410);
    gd_model_fini(&m);

    s.steps_per_mesh_period = n_min - 1;
    gd_error e2 = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e2), GD_ERR_INPUT);
    assert_string_equal(e2.key, "solver.steps_per_mesh_period");
    char want[128];
    snprintf(want, sizeof want, "steps per mesh period %d (dt = ", n_min - 1);
    assert_non_null(strstr(e2.message, want));
    assert_non_null(strstr(e2.message, "needs at least 1410 steps per mesh period for RK4 "
                                       "stability"));
    assert_string_equal(gd_error_detail(&e2), strchr(e2.message, ':') + 2);

    s.steps_per_mesh_period = n_min;
    resolve_ok(&s, &m);
    assert_true(worst_amp(&m, m.dt_s) <= 1.0);
    gd_model_fini(&m);

    /* The adaptive method needs no such check. */
    s.steps_per_mesh_period = 200;
    s.method = GD_METHOD_ADAPTIVE;
    resolve_ok(&s, &m);
    gd_model_fini(&m);
    /* Nor does the paper's own damping at 200 steps. */
    paper_case(&s, 10.0);
    s.steps_per_mesh_period = 200;
    resolve_ok(&s, &m);
    gd_model_fini(&m);

    /* 5e8 steps per period: 8 GB of k(t) stage values, refused up front. */
    s.steps_per_mesh_period = 500000000;
    gd_error e3 = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e3), GD_ERR_INPUT);
    assert_string_equal(e3.key, "solver.steps_per_mesh_period");
    assert_string_equal(e3.message, "steps per mesh period 500000000: more than 1e+07 "
                                    "(k(t) at the stage times alone would take 8 GB)");
    /* 1e7 per period for 1e5 s: more than 1e11 steps in all. */
    s.steps_per_mesh_period = 10000000;
    s.t_end_s = 1e5;
    gd_error e4 = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e4), GD_ERR_INPUT);
    assert_string_equal(e4.key, "solver.t_end_s,solver.steps_per_mesh_period");
    assert_non_null(strstr(e4.message, "t_end = 100000 s with dt = "));
    assert_non_null(strstr(e4.message, "(more than 1e+11)"));
}

/* Too many automatic steps name one key: the speed for a slow pinion, the
 * stiffness or damping that makes the fastest motion otherwise. */
static void test_too_many_steps_keys(void **state)
{
    (void)state;
    gd_case_spec s;
    gd_model m;
    paper_case(&s, 10.0);
    s.pinion_speed_rpm = 0.001;
    gd_error e = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e), GD_ERR_INPUT);
    assert_string_equal(e.key, "operation.pinion_speed_rpm");
    assert_non_null(strstr(e.message, "steps per mesh period (more than 1e+07)"));

    paper_case(&s, 10.0);
    s.stiffness.mean_N_per_m = 1e20;
    gd_error e2 = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e2), GD_ERR_INPUT);
    assert_string_equal(e2.key, "stiffness.mean_N_per_m");

    paper_case(&s, 10.0);
    s.gear.support_k_z_N_per_m = 8.8e18;
    gd_error e3 = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e3), GD_ERR_INPUT);
    assert_string_equal(e3.key, "gear.support_stiffness_z_N_per_m");
    assert_non_null(strstr(e3.message, "; the stiffest part is the gear's axial support "
                                       "(k = 8.8e+18 N/m on 34.72 kg): "));

    paper_case(&s, 10.0);
    s.gear.support_c_y_N_s_per_m = 1e13;
    gd_error e4 = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e4), GD_ERR_INPUT);
    assert_string_equal(e4.key, "gear.support_damping_y_N_s_per_m");
    assert_non_null(strstr(e4.message, "RK4 stability with this damping needs a step of at most"));
}

/* A mesh stiffness near the double range (a table of k up to 1e308 was
 * one the table fuzzer made) gives eigenvalues that are not finite: the
 * case is refused as bad input naming the stiffness, not an assertion. */
static void test_eigenvalues_not_finite(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 10.0);
    s.stiffness.mean_N_per_m = 1e308;
    s.stiffness.amplitude_N_per_m = 0.0;
    gd_model m;
    gd_error e = {0};
    assert_int_equal(gd_model_resolve(&s, &m, &e), GD_ERR_INPUT);
    assert_string_equal(e.key, "stiffness.mean_N_per_m");
    assert_non_null(strstr(e.message, "eigenvalues of the linearised pair are not finite"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_boundary_closed_forms),
        cmocka_unit_test(test_paper_step_unchanged),
        cmocka_unit_test(test_heavy_mesh_damping),
        cmocka_unit_test(test_heavy_support_damping),
        cmocka_unit_test(test_explicit_step),
        cmocka_unit_test(test_too_many_steps_keys),
        cmocka_unit_test(test_eigenvalues_not_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
