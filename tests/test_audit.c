/* test_audit.c — the numerics audit (gd_audit.h) and the velocity storage of
 * the solver it needs (gd_solve_ex).
 *
 * What is asserted, and where the tolerances come from:
 * - Gregory's quadrature is exact for cubics (to round-off, 1e-13) and
 *   converges at order 4 (halving h divides the error by 16 within 10 %).
 * - The half-step change of the paper's case (18 deg) is below the mark,
 *   and shrinks by 2^4 = 16 when the base step halves (RK4's order; the
 *   band [13, 19] allows the next term of the error expansion).
 * - RK4 against rk8pd: the difference equals RK4's own error, which the
 *   half step estimates as 16/15 of its change (Richardson): the two
 *   independent estimates agree within 10 % (rk8pd's error, ~rtol = 1e-8,
 *   is 1 % of the 9e-7 measured).
 * - The energy balance closes on the paper's case (below the mark, and
 *   falling at order >= 3 with the step), exactly on a conservative case
 *   (D = 0 and W_param = 0 exactly, W_in = Delta E to RK4's energy error),
 *   and fails the mark when the parametric term is left out.
 * - The pass flags say pass where the numbers the test predicts on its own
 *   lie three decades below the marks (N = 1024) and fail where they lie
 *   above them (N = 128: order 4 predicts 4096 times the change).
 * - The recorded timings are finite, non-negative, within the test's wall
 *   time, and the checks' parts sum to no more than the whole.
 * - Stored velocities integrate to the stored displacements.
 * - An impacting case (examples/rattle.ini, both flanks): the balance over
 *   its rows fails the mark by an order of magnitude, over every step it
 *   passes, and the per-period residual's RMS falls at the order of the
 *   damper's jump at an impact, 1 (band [0.6, 1.4]); the audit's balance
 *   (in memory, and batched) is a stride-1 solve's to the bit, its base
 *   range the case's rows'; not periodic, it fails the half step, whose
 *   window's own halves differ by more than the mark.
 * - The streamed audit (gd_audit_case_stream) gives every number of the
 *   in-memory one on the paper's helix-18, and the numbers the in-memory
 *   implementation wrote before the audit streamed; what it holds (rows,
 *   bytes) is the same at t_end = 2 s and 8 s.
 * - The audit whose energy solve is fused into the caller's solve
 *   (gd_audit_early_*, gd_audit_cases_stream_early: what the study does
 *   with its case solves) writes audit.json's text of gd_audit_cases_stream
 *   to the byte, for the rattle and two of the paper's cases, with the
 *   fused set-up given for all of them and for some; the adaptive method
 *   gets none.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_audit.h"
#include "geardyn/casefile.h"
#include "geardyn/solve.h"
#include "paper_case.h"

static void resolve_or_fail(const gd_case_spec *s, gd_model *m)
{
    gd_error e = {0};
    gd_status st = gd_model_resolve(s, m, &e);
    if (st != GD_OK)
        fail_msg("resolve: %s", e.message);
}

static void solve_or_fail(const gd_model *m, bool velocities, gd_response *r)
{
    gd_error e = {0};
    gd_solve_options opt = {0};
    opt.store_velocity = velocities;
    gd_status st = gd_solve_ex(m, &opt, r, &e);
    if (st != GD_OK)
        fail_msg("solve: %s", e.message);
}

/* ---- quadrature -------------------------------------------------------- */

static void test_quadrature_cubic(void **state)
{
    (void)state;
    /* f = 1 - 2t + 3t^2 + 4t^3 on [0.3, 1.7]: F = t - t^2 + t^3 + t^4. */
    for (size_t n = 3; n <= 12; n++) {
        double f[12];
        const double a = 0.3, b = 1.7, h = (b - a) / (double)(n - 1);
        for (size_t i = 0; i < n; i++) {
            const double t = a + h * (double)i;
            f[i] = 1.0 - 2.0 * t + 3.0 * t * t + 4.0 * t * t * t;
        }
#define F(t) ((t) - (t) * (t) + (t) * (t) * (t) + (t) * (t) * (t) * (t))
        gd_assert_rel(gd_audit_quadrature(f, n, h), F(b) - F(a), 1e-13);
#undef F
    }
    /* Two samples: the trapezoid; one sample: nothing. */
    const double two[2] = {1.0, 3.0};
    gd_assert_rel(gd_audit_quadrature(two, 2, 0.5), 1.0, 1e-15);
    assert_true(gd_audit_quadrature(two, 1, 0.5) == 0.0);
}

static double exp_error(size_t n)
{
    double *f = malloc(n * sizeof *f);
    assert_non_null(f);
    const double h = 1.0 / (double)(n - 1);
    for (size_t i = 0; i < n; i++)
        f[i] = exp(2.0 * h * (double)i);
    const double q = gd_audit_quadrature(f, n, h);
    free(f);
    return fabs(q - 0.5 * (exp(2.0) - 1.0));
}

static void test_quadrature_order(void **state)
{
    (void)state;
    /* exp(2t) on [0, 1]: not a polynomial, so only the order is exact. */
    for (size_t n = 17; n <= 129; n = 2 * n - 1) {
        const double ratio = exp_error(n) / exp_error(2 * n - 1);
        print_message("quadrature: %zu -> %zu samples, error ratio %.3f (16 for order 4)\n", n,
                      2 * n - 1, ratio);
        gd_assert_rel(ratio, 16.0, 0.1);
    }
}

static void test_rel_change(void **state)
{
    (void)state;
    gd_assert_rel(gd_audit_rel_change(2.0, 2.002, 5.0), 1e-3, 1e-9);
    /* p2p 1e-12 of a level 1: compared to 1e-6 of the level. */
    gd_assert_rel(gd_audit_rel_change(1e-12, 2e-12, 1.0), 1e-6, 1e-9);
    assert_true(gd_audit_rel_change(0.0, 0.0, 0.0) == 0.0);
    assert_true(isinf(gd_audit_rel_change(0.0, 1e-300, 0.0)));
}

/* ---- velocities -------------------------------------------------------- */

static void test_velocity_storage(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    gd_model m;
    resolve_or_fail(&s, &m);
    gd_response plain, with;
    solve_or_fail(&m, false, &plain);
    solve_or_fail(&m, true, &with);
    assert_null(plain.velocity[0]);
    assert_non_null(with.velocity[5]);
    assert_int_equal(plain.rows, with.rows);
    /* Storing velocities changes nothing else, bit for bit. */
    for (int c = 0; c < GD_SIGNAL_COUNT; c++)
        assert_memory_equal(plain.signal[c], with.signal[c], plain.rows * sizeof(double));
    /* The velocity of each coordinate integrates to its change over the
     * steady window. On a periodic integrand the trapezoid is exact for
     * every harmonic below the row rate; Gregory's end corrections add
     * about (w h)^3 / 12 of the amplitude at w, 1e-5 for the mesh frequency
     * at 128 rows per period (w h = 2 pi / 128) and more for the small
     * higher harmonics: 1e-4 of the coordinate's p2p. */
    const size_t a = with.steady_begin, n = with.rows - a;
    for (int j = 0; j < GD_DOF; j++) {
        const double *q = with.signal[GD_SIG_Y_P + j];
        const double dq = q[with.rows - 1] - q[a];
        const double integral = gd_audit_quadrature(with.velocity[j] + a, n, with.dt_row_s);
        double lo = q[a], hi = q[a];
        for (size_t i = a; i < with.rows; i++) {
            lo = fmin(lo, q[i]);
            hi = fmax(hi, q[i]);
        }
        gd_assert_abs(integral, dq, 1e-4 * (hi - lo));
    }
    /* The generic path stores them too, and agrees (1e-9 of the p2p: the
     * two paths agree to round-off, test_solve.c). */
    gd_solve_options opt = {.store_velocity = true, .generic = true};
    gd_response gen;
    gd_error e = {0};
    assert_int_equal(gd_solve_ex(&m, &opt, &gen, &e), GD_OK);
    assert_non_null(gen.velocity[0]);
    for (int j = 0; j < GD_DOF; j++) {
        double lo = with.velocity[j][0], hi = lo;
        for (size_t i = 0; i < with.rows; i++) {
            lo = fmin(lo, with.velocity[j][i]);
            hi = fmax(hi, with.velocity[j][i]);
        }
        for (size_t i = 0; i < with.rows; i += 97)
            gd_assert_abs(gen.velocity[j][i], with.velocity[j][i], 1e-9 * (hi - lo));
    }
    gd_response_fini(&gen);
    gd_response_fini(&plain);
    gd_response_fini(&with);
    gd_model_fini(&m);
}

/* ---- the audit of the paper's case ------------------------------------- */

static void audit_paper(int steps_per_period, int stride, gd_audit_result *a, double *solve_s)
{
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.steps_per_mesh_period = steps_per_period;
    s.output_stride = stride;
    gd_model m;
    resolve_or_fail(&s, &m);
    gd_response r;
    solve_or_fail(&m, false, &r);
    gd_error e = {0};
    const double t0 = gd_test_now_s();
    gd_status st = gd_audit_case(&m, &r, a, &e);
    const double wall_s = gd_test_now_s() - t0;
    if (st != GD_OK)
        fail_msg("audit: %s", e.message);
    /* The three timed checks are disjoint parts of the audit, which lies
     * within the test's wall time around it. */
    gd_assert_seconds(a->seconds, wall_s);
    gd_assert_seconds(a->half_step.seconds + a->adaptive.seconds + a->energy.seconds,
                      a->seconds);
    *solve_s = r.solve_seconds;
    gd_response_fini(&r);
    gd_model_fini(&m);
}

static void test_audit_paper_case(void **state)
{
    (void)state;
    gd_audit_result a, b;
    double t_solve_a, t_solve_b;
    audit_paper(0, 0, &a, &t_solve_a);          /* automatic: 1024 steps, stride 8 */
    assert_int_equal(a.half_step.steps_per_mesh_period[0], 1024);
    assert_int_equal(a.half_step.steps_per_mesh_period[1], 2048);
    audit_paper(2048, 16, &b, &t_solve_b);
    print_message("audit (18 deg, N = 1024): %.3f s (base solve %.3f s; half step %.3f s, "
                  "adaptive %.3f s, energy %.3f s)\n",
                  a.seconds, t_solve_a, a.half_step.seconds, a.adaptive.seconds,
                  a.energy.seconds);
    print_message("half step: max change %.3g (%s) at N = 1024, %.3g at N = 2048: ratio %.2f\n",
                  a.half_step.max_rel_change, gd_signal_name(a.half_step.worst),
                  b.half_step.max_rel_change,
                  a.half_step.max_rel_change / b.half_step.max_rel_change);
    print_message("adaptive: max difference %.3g (%s); 16/15 of the half-step change %.3g\n",
                  a.adaptive.max_rel_change, gd_signal_name(a.adaptive.worst),
                  16.0 / 15.0 * a.half_step.max_rel_change);
    print_message("energy: W_in %.3g J, W_param %.6g J, D %.6g J, Delta E %.3g J, "
                  "residual %.3g J, rel %.3g (N = 2048: %.3g)\n",
                  a.energy.w_in_J, a.energy.w_param_J, a.energy.dissipated_J,
                  a.energy.delta_e_J, a.energy.residual_J, a.energy.rel_residual,
                  b.energy.rel_residual);
    const double ratio = a.half_step.max_rel_change / b.half_step.max_rel_change;
    assert_true(ratio > 13.0 && ratio < 19.0);
    /* The signals that carry no discretisation error: k is exact at the rows. */
    assert_true(a.half_step.rel_change[GD_SIG_K] == 0.0);

    assert_true(a.adaptive.steps > 0);
    gd_assert_rel(a.adaptive.max_rel_change, 16.0 / 15.0 * a.half_step.max_rel_change, 0.1);

    assert_true(a.energy.parametric_included);
    /* Steady and periodic: W_in and Delta E vanish against the flow. */
    assert_true(fabs(a.energy.w_in_J) < 1e-9 * a.energy.dissipated_J);
    assert_true(fabs(a.energy.delta_e_J) < 1e-9 * a.energy.dissipated_J);
    assert_true(a.energy.w_param_J > 0.0 && a.energy.dissipated_J > 0.0);
    /* RK4's energy error: order 4 in dt, so halving the step must divide
     * the residual by more than 2^3. */
    assert_true(a.energy.rel_residual > 8.0 * b.energy.rel_residual);

    assert_int_equal(a.periodicity.cls, GD_PERIODIC);
    assert_int_equal(a.periodicity.n, 1);
    assert_string_equal(a.id, "paper");

    /* The pass flags against numbers the test predicts on its own. RK4's
     * order (the ratio above) predicts the half-step change at N = 128,
     * 8 times coarser, as 8^4 = 4096 times the N = 1024 one, and rk8pd
     * measures RK4's error there directly (16/15 of the change, as above).
     * At N = 1024 both are three decades below their marks, at N = 128
     * above them: the flags must say pass at N = 1024 and fail at N = 128,
     * whatever they compare inside. */
    gd_audit_result c;
    double t_solve_c;
    audit_paper(128, 1, &c, &t_solve_c);
    const double predicted = 4096.0 * a.half_step.max_rel_change;
    print_message("N = 128: half step %.3g (order 4 predicts %.3g), adaptive %.3g, energy %.3g\n",
                  c.half_step.max_rel_change, predicted, c.adaptive.max_rel_change,
                  c.energy.rel_residual);
    assert_true(a.half_step.max_rel_change < 1e-2 * GD_AUDIT_HALF_STEP_MARK);
    assert_true(a.adaptive.max_rel_change < 1e-2 * GD_AUDIT_ADAPTIVE_MARK);
    assert_true(predicted > 2.0 * GD_AUDIT_HALF_STEP_MARK);
    /* Measured 3.5e-3 against 3.4e-3: the next term of the error
     * expansion is 3 % at this step; 25 % allowed. */
    gd_assert_rel(c.half_step.max_rel_change, predicted, 0.25);
    gd_assert_rel(c.adaptive.max_rel_change, 16.0 / 15.0 * c.half_step.max_rel_change, 0.1);
    assert_true(a.half_step.pass && a.adaptive.pass);
    assert_false(c.half_step.pass);
    assert_false(c.adaptive.pass);
    /* The energy residual (1.3e-8 at N = 1024) falls at order >= 3: it is
     * below 1e-2 of its mark at N = 1024, and the aggregate flag is the
     * four together. */
    assert_true(a.energy.rel_residual < 1e-2 * GD_AUDIT_ENERGY_MARK);
    assert_true(a.energy.pass && a.periodicity_pass);
    assert_true(a.pass);
    assert_false(c.pass);
}

/* ---- energy balances --------------------------------------------------- */

/* No damping, constant stiffness, no backlash, from rest under the torque:
 * the pair oscillates forever about the static deflection. D and W_param
 * are exactly 0; W_in and Delta E are exact from the end rows, so what is
 * left is RK4's own numerical dissipation. For y' = i w y RK4's
 * amplification is |R(i w h)| = 1 - (w h)^6 / 144 + ..., so the energy
 * error per step is O(h^6) and over a fixed time O(h^5): halving the step
 * divides the residual by 2^5 = 32 (band [25, 40]). */
static double conservative_residual(int steps_per_period, gd_audit_energy *e)
{
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.mesh_damping_ratio = s.support_damping_ratio = 0.0;
    s.stiffness.amplitude_N_per_m = 0.0;
    s.backlash_m = 0.0;
    s.start = GD_START_ZERO;
    s.t_end_s = 0.2;
    s.t_steady_s = 0.1;
    s.steps_per_mesh_period = steps_per_period;
    s.output_stride = steps_per_period / 128;
    gd_model m;
    resolve_or_fail(&s, &m);
    gd_response r;
    solve_or_fail(&m, true, &r);
    gd_error err = {0};
    assert_int_equal(gd_audit_energy_balance(&m, &r, true, e, &err), GD_OK);
    gd_response_fini(&r);
    gd_model_fini(&m);
    return e->rel_residual;
}

static void test_energy_conservative(void **state)
{
    (void)state;
    gd_audit_energy e, e2;
    const double r1 = conservative_residual(1024, &e);
    const double r2 = conservative_residual(2048, &e2);
    print_message("conservative: W_in %.9g J, Delta E %.9g J, rel residual %.3g at N = 1024, "
                  "%.3g at N = 2048 (ratio %.1f)\n",
                  e.w_in_J, e.delta_e_J, r1, r2, r1 / r2);
    assert_true(e.dissipated_J == 0.0);
    assert_true(e.w_param_J == 0.0);
    /* The oscillation exchanges work with the torques: W_in is not ~0. */
    assert_true(fabs(e.w_in_J) > 1e-3 * e.e_begin_J);
    assert_true(e.pass);
    gd_assert_rel(e.delta_e_J, e.w_in_J, GD_AUDIT_ENERGY_MARK);
    /* RK4 dissipates: the stored energy gains less than the torques give. */
    assert_true(e.delta_e_J < e.w_in_J);
    assert_true(r1 / r2 > 25.0 && r1 / r2 < 40.0);
}

static void test_energy_wrong_balance(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 10.0);     /* the largest fluctuation, 1.8e8 of 5.2e8 N/m */
    gd_model m;
    resolve_or_fail(&s, &m);
    gd_response r;
    solve_or_fail(&m, true, &r);
    gd_audit_energy good, wrong;
    gd_error err = {0};
    assert_int_equal(gd_audit_energy_balance(&m, &r, true, &good, &err), GD_OK);
    assert_int_equal(gd_audit_energy_balance(&m, &r, false, &wrong, &err), GD_OK);
    print_message("balance with W_param: rel %.3g; without: rel %.3g\n", good.rel_residual,
                  wrong.rel_residual);
    assert_true(good.pass);
    assert_false(wrong.pass);
    assert_false(wrong.parametric_included);
    /* Without the pump the dissipation is unaccounted for: residual -D. */
    gd_assert_rel(wrong.residual_J, -wrong.dissipated_J, 1e-6);
    gd_assert_rel(wrong.rel_residual, 1.0, 1e-6);

    /* No velocities: refused with a message. */
    gd_response plain;
    solve_or_fail(&m, false, &plain);
    gd_error e2 = {0};
    assert_int_equal(gd_audit_energy_balance(&m, &plain, true, &good, &e2), GD_ERR_INPUT);
    assert_non_null(strstr(e2.message, "velocities"));

    /* A base with velocities at a stride of 8 steps is not the energy
     * solve's rows (every step, gd_audit.h check 3): both audits solve
     * every step, so the same balance, exactly. */
    gd_audit_result a1, a2;
    assert_int_equal(gd_audit_case(&m, &r, &a1, &err), GD_OK);
    assert_int_equal(gd_audit_case(&m, &plain, &a2, &err), GD_OK);
    assert_true(a1.energy.residual_J == a2.energy.residual_J);
    assert_true(a1.half_step.max_rel_change == a2.half_step.max_rel_change);
    gd_response_fini(&plain);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

/* A damped transient from rest, window from t = 0: D and Delta E are large
 * and nothing is periodic, so the quadrature's order shows. The balance
 * still closes; with rows every step it closes to RK4's error. */
static void test_energy_transient(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.start = GD_START_ZERO;
    s.t_end_s = 0.05;
    s.t_steady_s = 0.0;
    double rel[2];
    for (int k = 0; k < 2; k++) {
        s.steps_per_mesh_period = 1024;
        s.output_stride = k == 0 ? 8 : 4;
        gd_model m;
        resolve_or_fail(&s, &m);
        gd_response r;
        solve_or_fail(&m, true, &r);
        gd_audit_energy e;
        gd_error err = {0};
        assert_int_equal(gd_audit_energy_balance(&m, &r, true, &e, &err), GD_OK);
        print_message("transient, stride %d: W_in %.6g J, W_param %.3g J, D %.6g J, "
                      "Delta E %.6g J, rel %.3g\n",
                      m.output_stride, e.w_in_J, e.w_param_J, e.dissipated_J, e.delta_e_J,
                      e.rel_residual);
        rel[k] = e.rel_residual;
        assert_true(e.pass);
        assert_true(e.dissipated_J > 0.1 * fabs(e.delta_e_J));
        gd_response_fini(&r);
        gd_model_fini(&m);
    }
    /* Halving the row spacing: the quadrature error falls (order 4: 16x;
     * asserted as more than 4x, since RK4's part stays). */
    assert_true(rel[0] > 4.0 * rel[1]);
}

/* Resolves and solves s, then audits it into *a. */
static void audit_of(const gd_case_spec *s, gd_audit_result *a)
{
    gd_model m;
    resolve_or_fail(s, &m);
    gd_response r;
    solve_or_fail(&m, false, &r);
    gd_error err = {0};
    gd_status st = gd_audit_case(&m, &r, a, &err);
    if (st != GD_OK)
        fail_msg("audit: %s", err.message);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

/* A case at rest: constant mesh stiffness (amplitude 0) from the static
 * start, so the steady state is the static equilibrium and every signal
 * moves by round-off only (th_g sits at 0). All four checks must pass:
 * before the level floors, th_g's round-off was its own yardstick (half
 * step and adaptive "changes" of 1e-3 and 3e3), the energy scale 1e-12 E
 * divided round-off by round-off (0.17 at 1 N m) and the periodicity
 * normalised round-off by its p2p ("not periodic"). Bounds: 1e-3 of the
 * marks for the half step and the energy (measured 1e-8 and 1e-9: a rest
 * state has nothing to change but round-off), 1e-2 for rk8pd, whose
 * atol = 1e-12 m steps leave ~1e-6 of the 1e-6-level floor (measured 1.2e-6
 * to 2.3e-6 at 300 .. 1000 rpm). */
static void test_audit_at_rest(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.stiffness.amplitude_N_per_m = 0.0;
    s.pinion_torque_N_m = 1.0;  /* deflections beyond the backlash ~ 1e-8 m, theta ~ D / R */
    s.t_end_s = 0.2;
    s.t_steady_s = 0.1;
    gd_audit_result a;
    audit_of(&s, &a);
    print_message("at rest: half step %.3g (%s), adaptive %.3g (%s), energy %.3g "
                  "(residual %.3g J of scale %.3g J), %s\n",
                  a.half_step.max_rel_change, gd_signal_name(a.half_step.worst),
                  a.adaptive.max_rel_change, gd_signal_name(a.adaptive.worst),
                  a.energy.rel_residual, a.energy.residual_J, a.energy.scale_J,
                  a.periodicity.class_name);
    assert_true(a.half_step.max_rel_change < 1e-3 * GD_AUDIT_HALF_STEP_MARK);
    assert_true(a.adaptive.max_rel_change < 1e-2 * GD_AUDIT_ADAPTIVE_MARK);
    assert_true(a.energy.rel_residual < 1e-3 * GD_AUDIT_ENERGY_MARK);
    assert_int_equal(a.periodicity.cls, GD_PERIODIC);
    assert_int_equal(a.periodicity.n, 1);
    assert_true(a.pass);
}

/* A case solved with the adaptive method is audited against RK4 and against
 * itself at tighter tolerances: neither check may compare a solve with
 * itself (both changes would read exactly 0). */
static void test_audit_adaptive_case(void **state)
{
    (void)state;
    gd_case_spec s;
    paper_case(&s, 18.0);
    s.method = GD_METHOD_ADAPTIVE;
    s.t_end_s = 0.3;
    s.t_steady_s = 0.15;
    gd_audit_result a;
    audit_of(&s, &a);
    print_message("adaptive case: vs rk4 %.3g, tighter tolerances %.3g\n",
                  a.adaptive.max_rel_change, a.half_step.max_rel_change);
    assert_int_equal(a.other_method, GD_METHOD_RK4);
    assert_true(a.adaptive.max_rel_change > 0.0);
    assert_true(a.adaptive.max_rel_change < GD_AUDIT_ADAPTIVE_MARK);
    assert_true(a.half_step.max_rel_change > 0.0);
    assert_true(a.half_step.max_rel_change < GD_AUDIT_HALF_STEP_MARK);
    assert_true(a.pass);
}

/* ---- audit.json -------------------------------------------------------- */

static void test_audit_json(void **state)
{
    (void)state;
    gd_audit_result a;
    double t;
    audit_paper(0, 0, &a, &t);
    a.adaptive.rel_change[GD_SIG_K] = INFINITY;   /* must come out as null */
    char dir[] = "/tmp/gd_audit_XXXXXX";
    assert_non_null(mkdtemp(dir));
    gd_error e = {0};
    assert_int_equal(gd_audit_write_json(dir, &a, 1, &e), GD_OK);
    char path[256];
    snprintf(path, sizeof path, "%s/audit.json", dir);
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    cJSON *o = cJSON_Parse(text);
    free(text);
    assert_non_null(o);
    cJSON *c = cJSON_GetArrayItem(cJSON_GetObjectItem(o, "cases"), 0);
    assert_string_equal(cJSON_GetObjectItem(c, "id")->valuestring, "paper");
    cJSON *hs = cJSON_GetObjectItem(c, "half_step");
    gd_assert_rel(cJSON_GetObjectItem(hs, "max_rel_change")->valuedouble,
                  a.half_step.max_rel_change, 1e-14);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(hs, "pass")));
    cJSON *sig = cJSON_GetObjectItem(cJSON_GetObjectItem(c, "adaptive"), "signals");
    assert_int_equal(cJSON_GetArraySize(sig), GD_SIGNAL_COUNT);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(cJSON_GetObjectItem(sig, "k_N_per_m"),
                                                 "rel_change")));
    cJSON *en = cJSON_GetObjectItem(c, "energy");
    gd_assert_rel(cJSON_GetObjectItem(en, "D_J")->valuedouble, a.energy.dissipated_J, 1e-14);
    assert_string_equal(
        cJSON_GetObjectItem(cJSON_GetObjectItem(c, "periodicity"), "class")->valuestring,
        "period-1");
    cJSON *marks = cJSON_GetObjectItem(o, "pass_marks");
    gd_assert_rel(cJSON_GetObjectItem(marks, "half_step")->valuedouble, 9.375e-4, 1e-15);
    gd_assert_rel(cJSON_GetObjectItem(marks, "energy")->valuedouble, 1e-3, 1e-15);
    cJSON_Delete(o);
    remove(path);
    rmdir(dir);
}

/* ---- the streamed audit ------------------------------------------------ */

static void assert_compare_equal(const gd_audit_compare *a, const gd_audit_compare *b)
{
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        assert_true(a->base_p2p[s] == b->base_p2p[s]);
        assert_true(a->other_p2p[s] == b->other_p2p[s]);
        assert_true(a->rel_change[s] == b->rel_change[s]);
    }
    assert_true(a->max_rel_change == b->max_rel_change);
    assert_int_equal(a->worst, b->worst);
    assert_int_equal(a->steps_per_mesh_period[1], b->steps_per_mesh_period[1]);
    assert_int_equal(a->steps, b->steps);
    assert_int_equal(a->rejected_steps, b->rejected_steps);
    assert_true(a->pass == b->pass);
}

/* The study's helix-18 of examples/paper.ini audited streamed, against
 * the in-memory audit of a solve with velocities (every number ==; the
 * steady window of 70 mesh periods is shorter than the analysis window,
 * so the periodicity reads every sample, as gd_periodicity_classify), and
 * against the numbers the in-memory implementation wrote into audit.json
 * before the audit streamed (read back from its %.17g text). */
static void test_audit_stream_equals_memory(void **state)
{
    (void)state;
    gd_case_list list = {0};
    gd_error e = {0};
    if (gd_casefile_load(GD_SOURCE_DIR "/examples/paper.ini", &list, &e) != GD_OK)
        fail_msg("%s", e.message);
    const long c = gd_case_list_find(&list, "helix-18");
    assert_true(c >= 0);
    gd_model m;
    resolve_or_fail(&list.cases[c], &m);
    gd_case_list_fini(&list);
    gd_response r;
    solve_or_fail(&m, true, &r);
    gd_audit_result *a = calloc(2, sizeof *a);
    assert_non_null(a);
    assert_int_equal(gd_audit_case(&m, &r, &a[0], &e), GD_OK);
    assert_int_equal(gd_audit_case_stream(&m, &a[1], &e), GD_OK);
    gd_response_fini(&r);
    gd_model_fini(&m);

    assert_compare_equal(&a[0].half_step, &a[1].half_step);
    assert_compare_equal(&a[0].adaptive, &a[1].adaptive);
    const gd_audit_energy *x = &a[0].energy, *y = &a[1].energy;
    assert_true(x->t_begin_s == y->t_begin_s && x->t_end_s == y->t_end_s);
    assert_int_equal(x->rows, y->rows);
    assert_true(x->w_in_J == y->w_in_J && x->w_param_J == y->w_param_J);
    assert_true(x->dissipated_J == y->dissipated_J && x->delta_e_J == y->delta_e_J);
    assert_true(x->e_begin_J == y->e_begin_J && x->e_end_J == y->e_end_J);
    assert_true(x->residual_J == y->residual_J && x->scale_J == y->scale_J);
    assert_true(x->rel_residual == y->rel_residual && x->pass == y->pass);
    const gd_periodicity *p = &a[0].periodicity, *q = &a[1].periodicity;
    assert_int_equal(p->cls, q->cls);
    assert_int_equal(p->n, q->n);
    assert_int_equal(p->samples, q->samples);
    assert_true(p->spread == q->spread && p->t_begin_s == q->t_begin_s);
    for (int n = 1; n <= GD_PERIODICITY_MAX_N; n++)
        assert_true(p->spread_n[n] == q->spread_n[n]);
    assert_true(a[0].pass == a[1].pass && a[1].pass);

    /* audit.json of helix-18 (the static start exact at k(0), README,
     * The model: the last digits moved from the k_mean start's). The
     * energy balance integrates every step since (gd_audit.h, check 3):
     * its rows, D and W_param moved (D by 2.5e-11 relative; rel_residual
     * from 1.3312e-8 to 1.3322e-8: on this smooth periodic case it is
     * RK4's own error, not the quadrature's), the rest kept its bits. They
     * moved again with the order of the mesh sums (src/model/gd_mesh_sum.h):
     * F_n's p2p by 1.4e-12 relative, the half-step change by 1.4e-6 of
     * itself (a difference of two solves), the energies in their last
     * digits, the adaptive solve one step fewer (33182). */
    const gd_audit_result *s = &a[1];
    assert_true(s->half_step.max_rel_change == 8.2262960639606128e-07);
    /* F_Y and F_Z change by the same ratio to 1e-13: which one is the
     * worst moves with the last bits (F_Z, F_Y, and F_Z again). */
    assert_int_equal(s->half_step.worst, GD_SIG_F_Z);
    assert_true(s->half_step.base_p2p[GD_SIG_F_N] == 4.8802175991304466);
    assert_true(s->half_step.other_p2p[GD_SIG_DELTA] == 1.9104443762964348e-06);
    assert_int_equal(s->half_step.steps, 286720);
    assert_true(s->adaptive.max_rel_change == 8.8187348251294804e-07);
    assert_true(s->adaptive.other_p2p[GD_SIG_DELTA] == 1.9104443756446193e-06);
    assert_int_equal(s->adaptive.steps, 33182);
    assert_int_equal(y->rows, 71681);   /* every step: 8960 rows of 8 steps, and the first */
    assert_true(y->w_in_J == -3.4841260991039802e-17);
    assert_true(y->w_param_J == 0.00064480397747566616);
    assert_true(y->dissipated_J == 0.00064480398606565513);
    assert_true(y->delta_e_J == -3.2959746043559335e-17);
    assert_true(y->e_begin_J == 0.0065141142519004654);
    assert_true(y->e_end_J == 0.0065141142519004325);
    assert_true(y->residual_J == -8.5899908063361008e-12);
    assert_true(y->scale_J == 0.00064480398606568809);
    assert_true(y->rel_residual == 1.332186368565813e-08);
    assert_string_equal(q->class_name, "period-1");
    assert_true(q->spread == 9.4930729943598635e-12);
    free(a);
}

/* What the streamed audit holds: the periodicity's trailing rows, fixed by
 * analysis.spectrum_periods (100 mesh periods and the sample after them),
 * the same at t_end = 2 s and 8 s (210 and 1050 steady periods). */
static void test_audit_stream_memory_flat(void **state)
{
    (void)state;
    size_t rows[2], bytes[2], steady[2];
    static const double t_end[2] = {2.0, 8.0};
    for (int k = 0; k < 2; k++) {
        gd_case_spec s;
        paper_case(&s, 18.0);
        s.t_end_s = t_end[k];
        s.spectrum_periods = 100;   /* the case file's default */
        gd_model m;
        resolve_or_fail(&s, &m);
        gd_audit_result *a = calloc(1, sizeof *a);
        assert_non_null(a);
        gd_error e = {0};
        assert_int_equal(gd_audit_case_stream(&m, a, &e), GD_OK);
        rows[k] = a->held_rows;
        bytes[k] = a->held_bytes;
        steady[k] = a->energy.rows;
        assert_true(a->pass);
        assert_int_equal(a->periodicity.samples, 101);
        free(a);
        gd_model_fini(&m);
    }
    print_message("streamed audit holds %zu rows (%zu bytes) at %zu and %zu steady rows\n",
                  rows[0], bytes[0], steady[0], steady[1]);
    assert_true(steady[1] > 4 * steady[0]);
    assert_int_equal(rows[0], rows[1]);
    assert_int_equal(bytes[0], bytes[1]);
    /* 100 periods of 128 rows and the row of the 101st sample, 5 signals. */
    assert_true(rows[0] >= 100 * 128 && rows[0] <= 100 * 128 + 2);
    assert_true(bytes[0] < 8 * 5 * (rows[0] + 101) + 64);
}

/* ---- an impacting case ------------------------------------------------- */

/* examples/rattle.ini: the paper's pair at 2 N m with a fluctuating torque
 * of 20 N m once a mesh period, rattling on both flanks, the mesh damper
 * only in contact (a jump of c_m x' at every impact). */
static void rattle_spec(gd_case_spec *out)
{
    gd_case_list list = {0};
    gd_error e = {0};
    if (gd_casefile_load(GD_SOURCE_DIR "/examples/rattle.ini", &list, &e) != GD_OK)
        fail_msg("%s", e.message);
    assert_int_equal(list.count, 1);
    *out = list.cases[0];
    gd_case_list_fini(&list);
}

/* The RMS over the steady window's mesh periods of each period's own
 * balance residual (gd_audit_energy_balance over a view of r whose window
 * is that period), over the mean D of a period; r at every step. */
static double period_residual_rms(const gd_model *m, const gd_response *r)
{
    const size_t n = (size_t)m->steps_per_mesh_period;
    double sum2 = 0.0, d = 0.0;
    size_t k = 0;
    for (size_t a = r->steady_begin; a + n < r->rows; a += n, k++) {
        gd_response v = *r;      /* a view: the same arrays, never finalised */
        v.steady_begin = a;
        v.rows = a + n + 1;
        gd_audit_energy e;
        gd_error err = {0};
        assert_int_equal(gd_audit_energy_balance(m, &v, true, &e, &err), GD_OK);
        sum2 += e.residual_J * e.residual_J;
        d += e.dissipated_J;
    }
    assert_true(k >= 50);
    return sqrt(sum2 / (double)k) / (d / (double)k);
}

/* The rattle's balance from a solve with velocities at (N steps per mesh
 * period, stride): the row quadrature of gd_audit_energy_balance; and at
 * stride 1 the per-period RMS residual into *rms. */
static void rattle_balance(int steps_per_period, int stride, gd_audit_energy *e,
                           gd_contact_time *contact, double *rms)
{
    gd_case_spec s;
    rattle_spec(&s);
    s.steps_per_mesh_period = steps_per_period;
    s.output_stride = stride;
    gd_model m;
    resolve_or_fail(&s, &m);
    gd_response r;
    solve_or_fail(&m, true, &r);
    gd_error err = {0};
    assert_int_equal(gd_audit_energy_balance(&m, &r, true, e, &err), GD_OK);
    if (contact != NULL)
        *contact = r.contact;
    if (rms != NULL)
        *rms = period_residual_rms(&m, &r);
    gd_response_fini(&r);
    gd_model_fini(&m);
}

/* The balance of an impacting case. At every impact the mesh damper's
 * c_m x' switches on or off (damping only in contact), a jump inside one
 * step: the trapezoid over it and RK4's stages across it each leave an
 * error of order h c_m x'^2 with a sign set by where in the step the
 * impact falls. Order 1 per impact, random in sign: over the rows (9 steps
 * apart) the balance misses by several times the mark (13 times, and 3.2
 * times since the mesh sums' order changed the last bits of this irregular
 * motion, src/model/gd_mesh_sum.h), over every step
 * (what the audit integrates, gd_audit.h check 3) it closes below it. The
 * total, a sum of ~370 such errors, is a random walk that need not shrink
 * with h from one step to another (measured 3.4e-4, 3.2e-6, 2.4e-4 at N,
 * 2N, 4N); its spread does: the RMS over the mesh periods of each period's
 * own residual falls as h^1 (measured orders 0.94 from N to 2N, 0.98 from
 * 2N to 4N; RK4's order 4 or a kink's 2 lie outside the band). */
static void test_energy_impacts(void **state)
{
    (void)state;
    gd_case_spec s;
    rattle_spec(&s);
    gd_model m;
    resolve_or_fail(&s, &m);
    const int N = m.steps_per_mesh_period, S = m.output_stride;
    gd_model_fini(&m);
    gd_audit_energy rows, steps, fine;
    gd_contact_time c;
    double q[2];
    rattle_balance(N, S, &rows, &c, NULL);
    rattle_balance(N, 1, &steps, NULL, &q[0]);
    rattle_balance(2 * N, 1, &fine, NULL, &q[1]);
    const double order = log2(q[0] / q[1]);
    print_message("rattle, N = %d, stride %d: %lu drive and %lu back impacts; rel residual over "
                  "the rows %.3g (%zu rows), over every step %.3g (%zu), at 2N %.3g; per-period "
                  "RMS %.3g, %.3g of D: order %.3f\n",
                  N, S, c.drive_impacts, c.back_impacts, rows.rel_residual, rows.rows,
                  steps.rel_residual, steps.rows, fine.rel_residual, q[0], q[1], order);
    /* Impacts on both flanks, in the window the balance integrates. */
    assert_true(c.drive_impacts > 100 && c.back_impacts > 100);
    assert_int_equal(S, 9);
    assert_int_equal(steps.rows, (size_t)S * (rows.rows - 1) + 1);
    assert_true(steps.t_begin_s == rows.t_begin_s && steps.t_end_s == rows.t_end_s);
    /* The row quadrature fails (3.2e-3); every step passes (2.4e-4). */
    assert_true(rows.rel_residual > 2.0 * GD_AUDIT_ENERGY_MARK);
    assert_true(rows.rel_residual < 1e2 * GD_AUDIT_ENERGY_MARK);
    assert_false(rows.pass);
    assert_true(steps.rel_residual < GD_AUDIT_ENERGY_MARK);
    assert_true(steps.pass);
    assert_true(fine.rel_residual < GD_AUDIT_ENERGY_MARK);
    /* The jump's order 1: a band of +-0.4 for the RMS of 70 periods
     * (each RMS is good to ~9 %, the order to ~0.17). */
    assert_true(order > 0.6 && order < 1.4);
}

/* The audit of an impacting case integrates its balance over every step,
 * in memory (gd_audit_case, a base without velocities) as streamed
 * through the batched lanes (gd_audit_cases_stream, the rattle and the
 * paper's case together): both are the balance of a solve with a row at
 * every step, bit for bit, and the base's ranges are those of the case's
 * own rows (the half step's p2p, equal to a solve at the case's stride). */
static void test_audit_impacts_every_step(void **state)
{
    (void)state;
    gd_case_spec s[2];
    rattle_spec(&s[0]);
    s[0].t_end_s = 0.7;       /* 28 steady mesh periods, 0.2 s, enough to rattle */
    paper_case(&s[1], 18.0);
    s[1].t_end_s = 0.7;
    gd_model m[2];
    for (int i = 0; i < 2; i++)
        resolve_or_fail(&s[i], &m[i]);
    gd_response r;
    solve_or_fail(&m[0], false, &r);
    gd_audit_result *a = calloc(3, sizeof *a);
    assert_non_null(a);
    gd_error e = {0};
    assert_int_equal(gd_audit_case(&m[0], &r, &a[0], &e), GD_OK);
    const gd_model *mp[2] = {&m[0], &m[1]};
    gd_status st[2];
    gd_error errs[2] = {{0}};
    assert_int_equal(gd_audit_cases_stream(mp, 2, 2, &a[1], st, errs), GD_OK);
    assert_int_equal(st[0], GD_OK);
    assert_int_equal(st[1], GD_OK);
    /* The balance over a response at every step, with velocities. */
    gd_case_spec one = s[0];
    one.steps_per_mesh_period = m[0].steps_per_mesh_period;
    one.output_stride = 1;
    gd_model m1;
    resolve_or_fail(&one, &m1);
    gd_response r1;
    solve_or_fail(&m1, true, &r1);
    gd_audit_energy ref;
    assert_int_equal(gd_audit_energy_balance(&m1, &r1, true, &ref, &e), GD_OK);
    print_message("rattle to 0.7 s: energy over every step %.3g (%zu rows), half step %.3g, "
                  "%s\n",
                  ref.rel_residual, ref.rows, a[0].half_step.max_rel_change,
                  a[0].periodicity.class_name);
    for (int k = 0; k < 2; k++) {
        const gd_audit_energy *x = &a[k].energy;
        assert_int_equal(x->rows, ref.rows);
        assert_true(x->rows == (size_t)m[0].output_stride * (r.rows - 1 - r.steady_begin) + 1);
        assert_true(x->t_begin_s == ref.t_begin_s && x->t_end_s == ref.t_end_s);
        assert_true(x->dissipated_J == ref.dissipated_J && x->w_param_J == ref.w_param_J);
        assert_true(x->w_in_J == ref.w_in_J && x->delta_e_J == ref.delta_e_J);
        assert_true(x->rel_residual == ref.rel_residual);
    }
    assert_compare_equal(&a[0].half_step, &a[1].half_step);
    /* The base's p2p from the case's rows (stride 9), not every step's. */
    for (int sg = 0; sg < GD_SIGNAL_COUNT; sg++) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = r.steady_begin; i < r.rows; i++) {
            lo = fmin(lo, r.signal[sg][i]);
            hi = fmax(hi, r.signal[sg][i]);
        }
        assert_true(a[1].half_step.base_p2p[sg] == hi - lo);
    }
    assert_true(a[1].periodicity.spread == a[0].periodicity.spread);
    /* Not periodic, and failed (gd_audit.h, "Responses that are not
     * periodic"): the halves of the base's own steady window differ in
     * p2p by more than the half step's mark, so no step can make the p2p
     * good to it. */
    double spread = 0.0;
    const size_t mid = r.steady_begin + (r.rows - r.steady_begin) / 2;
    for (int sg = 0; sg < GD_SIGNAL_COUNT; sg++) {
        double p2p[2];
        for (int h = 0; h < 2; h++) {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = h == 0 ? r.steady_begin : mid; i < (h == 0 ? mid : r.rows); i++) {
                lo = fmin(lo, r.signal[sg][i]);
                hi = fmax(hi, r.signal[sg][i]);
            }
            p2p[h] = hi - lo;
        }
        spread = fmax(spread, gd_audit_rel_change(p2p[0], p2p[1], 0.0));
    }
    print_message("  the window's halves differ in p2p by up to %.3g\n", spread);
    assert_true(a[0].periodicity.cls != GD_PERIODIC);
    assert_true(spread > 10.0 * GD_AUDIT_HALF_STEP_MARK);
    assert_false(a[0].half_step.pass);
    assert_false(a[0].pass);
    gd_response_fini(&r1);
    gd_model_fini(&m1);
    gd_response_fini(&r);
    for (int i = 0; i < 2; i++)
        gd_model_fini(&m[i]);
    free(a);
}

/* Every row of an every-step solve into a fused audit's sink, counted. */
typedef struct {
    gd_audit_early *a;
    size_t rows;
} early_feed;

static gd_status feed_row(const gd_row *row, void *ctx, gd_error *err)
{
    early_feed *f = ctx;
    f->rows++;
    return gd_audit_early_row(row, f->a, err);
}

static char *audit_text(const gd_audit_result *r, size_t n)
{
    cJSON *o = gd_audit_json(r, n);
    assert_non_null(o);
    char *t = cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    assert_non_null(t);
    return t;
}

static void test_audit_early_same_bits(void **state)
{
    (void)state;
    gd_case_spec s[3];
    rattle_spec(&s[0]);
    s[0].t_end_s = 0.7;
    paper_case(&s[1], 18.0);
    s[1].t_end_s = 0.7;
    paper_case(&s[2], 25.0);
    s[2].t_end_s = 0.6;
    gd_model m[3];
    const gd_model *mp[3];
    for (int i = 0; i < 3; i++) {
        resolve_or_fail(&s[i], &m[i]);
        mp[i] = &m[i];
    }
    gd_audit_result *ref = calloc(3, sizeof *ref), *got = calloc(3, sizeof *got);
    assert_non_null(ref);
    assert_non_null(got);
    gd_status st[3];
    gd_error errs[3] = {{0}};
    assert_int_equal(gd_audit_cases_stream(mp, 3, 4, ref, st, errs), GD_OK);
    for (int i = 0; i < 3; i++)
        assert_int_equal(st[i], GD_OK);
    char *want = audit_text(ref, 3);
    for (int variant = 0; variant < 2; variant++) {
        /* all three fused; then the paper's 18 deg left to its own solve */
        gd_audit_early *early[3] = {NULL};
        early_feed feed[3] = {{0}};
        gd_batch_case bc[3];
        size_t nb = 0;
        for (int i = 0; i < 3; i++) {
            if (variant == 1 && i == 1)
                continue;
            early[i] = gd_audit_early_begin(&m[i]);
            assert_non_null(early[i]);
            assert_true(gd_audit_early_held_bytes(early[i]) > 0);
            feed[i].a = early[i];
            bc[nb++] = (gd_batch_case){.model = gd_audit_early_model(early[i]),
                                       .sink = feed_row, .ctx = &feed[i]};
        }
        gd_error e = {0};
        assert_int_equal(gd_solve_batch(bc, nb, 4, &e), GD_OK);
        for (size_t b = 0; b < nb; b++)
            assert_int_equal(bc[b].status, GD_OK);
        for (int i = 0; i < 3; i++)
            if (early[i] != NULL)
                assert_int_equal(feed[i].rows, m[i].n_steps + 1);
        assert_int_equal(gd_audit_cases_stream_early(mp, early, 3, 4, got, st, errs), GD_OK);
        for (int i = 0; i < 3; i++) {
            assert_int_equal(st[i], GD_OK);
            gd_audit_early_free(early[i]);
        }
        char *have = audit_text(got, 3);
        assert_string_equal(have, want);
        cJSON_free(have);
    }
    cJSON_free(want);
    /* The adaptive method's steps depend on where its rows are: no fusion. */
    gd_case_spec ad = s[2];
    ad.method = GD_METHOD_ADAPTIVE;
    gd_model ma;
    resolve_or_fail(&ad, &ma);
    assert_null(gd_audit_early_begin(&ma));
    gd_model_fini(&ma);
    for (int i = 0; i < 3; i++)
        gd_model_fini(&m[i]);
    free(ref);
    free(got);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quadrature_cubic),    cmocka_unit_test(test_quadrature_order),
        cmocka_unit_test(test_rel_change),          cmocka_unit_test(test_velocity_storage),
        cmocka_unit_test(test_audit_paper_case),    cmocka_unit_test(test_energy_conservative),
        cmocka_unit_test(test_energy_wrong_balance), cmocka_unit_test(test_energy_transient),
        cmocka_unit_test(test_audit_json),          cmocka_unit_test(test_audit_at_rest),
        cmocka_unit_test(test_audit_adaptive_case),
        cmocka_unit_test(test_audit_stream_equals_memory),
        cmocka_unit_test(test_audit_stream_memory_flat),
        cmocka_unit_test(test_energy_impacts),
        cmocka_unit_test(test_audit_impacts_every_step),
        cmocka_unit_test(test_audit_early_same_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
