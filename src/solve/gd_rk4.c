/* gd_rk4.c — classical RK4 (Abramowitz & Stegun 25.5.10) specialised for
 * the 12-state helical pair of README, The model:
 *
 *   delta = cos b (y_p - y_g + R_p th_p - R_g th_g) + sin b (z_p - z_g)
 *   x = delta - e(t),  F_n = k(t) f(x) + c_m x',  f the dead zone of half-width D
 *   m y'' + c y' + k y = -/+ cos b F_n,  m z'' + c z' + k z = -/+ sin b F_n
 *   I_p th_p'' = T_p(t) - R_p cos b F_n,   I_g th_g'' = R_g cos b F_n - T_g
 *
 * Why specialised: the generic path (gd_ode.c with gd_model_rhs) costs four
 * indirect calls, a stiffness evaluation (a cos) and the case analysis of
 * the dead zone per stage. Here the right-hand side is inline, divisions are
 * products with precomputed inverses, the dead zone is a clamp
 * (f = delta - clamp(delta, -D, D), which the compiler turns into min/max
 * rather than branches), and k, the excitation e, e' at the stage times
 * t_n, t_n + dt/2, t_n + dt come from a table over one mesh period: with
 * dt = T_m / N the stage times modulo T_m are exactly j dt/2, j = 0..2N-1
 * (a fluctuating torque from a table over its own period when that is a
 * whole number of steps). After every step x = delta - e goes into the
 * steady window's contact (gd_contact_time: time shares, impacts), so that
 * those do not depend on which steps are stored as rows.
 *
 * The update keeps the association of gd_ode.c's rk4_step,
 * y + h/6 (((k1 + 2 k2) + 2 k3) + k4), so the two paths agree to round-off
 * (tests/test_solve.c checks 1e-12).
 *
 * Deliberately not here: step control, the adaptive method (gd_ode.c),
 * output formatting (gd_output.c), where the rows go (gd_solve.c's sinks).
 */
#include "gd_rk4.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gd_mesh_sum.h"

/* Everything the right-hand side needs, precomputed once. The mesh
 * direction v = d(delta)/dq and the products -F_n v_i are formed as
 * gd_model_rhs forms them: the rotational rows subtract F_n R cos b from a
 * torque of the same size (T_g = T_p R_g / R_p), so any other rounding of
 * that product would show as a 1e-10 relative difference in theta_g. */
typedef struct {
    double v[GD_DOF];
    double cb, sb, d;
    double c_gap, c_contact;  /* c_m applied inside / outside the dead zone */
    double kpy, kpz, kgy, kgz, cpy, cpz, cgy, cgz;
    double inv_mp, inv_mg, inv_ip, inv_ig;
    double tp, tg;
} pair;

static void pair_init(const gd_model *m, pair *p)
{
    gd_model_mesh_direction(m, p->v);
    p->cb = cos(m->helix_angle_rad);
    p->sb = sin(m->helix_angle_rad);
    p->d = m->backlash_half_m;
    p->c_contact = m->c_m_N_s_per_m;
    p->c_gap = m->damping_in_backlash ? m->c_m_N_s_per_m : 0.0;
    p->kpy = m->pinion.k_y_N_per_m;
    p->kpz = m->pinion.k_z_N_per_m;
    p->kgy = m->gear.k_y_N_per_m;
    p->kgz = m->gear.k_z_N_per_m;
    p->cpy = m->pinion.c_y_N_s_per_m;
    p->cpz = m->pinion.c_z_N_s_per_m;
    p->cgy = m->gear.c_y_N_s_per_m;
    p->cgz = m->gear.c_z_N_s_per_m;
    p->inv_mp = 1.0 / m->pinion.mass_kg;
    p->inv_mg = 1.0 / m->gear.mass_kg;
    p->inv_ip = 1.0 / m->pinion.inertia_kg_m2;
    p->inv_ig = 1.0 / m->gear.inertia_kg_m2;
    p->tp = m->pinion.torque_N_m;
    p->tg = m->gear.torque_N_m;
}

/* delta = v . q (README, The model), summed as gd_model_delta sums it:
 * 0.0 plus GD_MESH_DOT (the 0.0 makes an all-zero sum +0.0). */
static inline double mesh_delta(const pair *p, const double *q)
{
    return 0.0 + GD_MESH_DOT_ARRAY(p->v, q);
}

/* F_n = k f(x) + c x', x = delta - e; c depends on contact only when
 * damping_in_backlash is false (c_gap = 0). */
static inline double mesh_force(const pair *p, double k, double x, double x_dot)
{
    double clamp = x > p->d ? p->d : x;
    clamp = clamp < -p->d ? -p->d : clamp;
    const double c = fabs(x) > p->d ? p->c_contact : p->c_gap;
    return k * (x - clamp) + c * x_dot;
}

/* What the right-hand side needs of time at one stage: k, e, e', T_p. */
typedef struct {
    double k, e, ed, tp;
} stage;

/* The sum v . x over the six coordinates in GD_MESH_DOT's order, as
 * mesh_delta sums it but without its start from 0.0: one add less on the
 * chain every stage waits for. The two differ only in the sign of an
 * all-zero sum (0.0 + -0.0 = +0.0), and that sign reaches nothing: F_n is
 * the same for either sign of a zero x = delta - e and x' (k (x -
 * clamp(x)) is +0.0 and +0.0 + -0.0 = +0.0), and 0.0 + (this sum) is
 * mesh_delta's value to the bit, which is how the contact's x is formed
 * from it. */
#define GD_RK4_DOT(p, x0, x1, x2, x3, x4, x5)                                                \
    GD_MESH_DOT((p)->v[0], (p)->v[1], (p)->v[2], (p)->v[3], (p)->v[4], (p)->v[5], x0, x1, x2, \
                x3, x4, x5)

/* The accelerations a0..a5 of the stage (q0..q5, u0..u5) with the stage
 * values K, E, ED, TP, given DQ = v . q and DU = v . u: the lower half of
 * the right-hand side (the upper half is u itself), term by term as
 * gd_model_rhs forms it (the supported coordinates' forces in
 * GD_MESH_SUPPORTED_FORCE's order), times the inverse masses. */
#define GD_RK4_ACCEL(p, K, E, ED, TP, DQ, DU, q0, q1, q2, q3, q4, q5, u0, u1, u2, u3, u4, \
                     u5, a0, a1, a2, a3, a4, a5)                                           \
    do {                                                                                   \
        const double fn_ = mesh_force((p), (K), (DQ) - (E), (DU) - (ED));                  \
        a0 = GD_MESH_SUPPORTED_FORCE(fn_, (p)->v[0], (p)->cpy, u0, (p)->kpy, q0) * (p)->inv_mp; \
        a1 = GD_MESH_SUPPORTED_FORCE(fn_, (p)->v[1], (p)->cpz, u1, (p)->kpz, q1) * (p)->inv_mp; \
        a2 = ((TP) - fn_ * (p)->v[2]) * (p)->inv_ip;                                         \
        a3 = GD_MESH_SUPPORTED_FORCE(fn_, (p)->v[3], (p)->cgy, u3, (p)->kgy, q3) * (p)->inv_mg; \
        a4 = GD_MESH_SUPPORTED_FORCE(fn_, (p)->v[4], (p)->cgz, u4, (p)->kgz, q4) * (p)->inv_mg; \
        a5 = (-(p)->tg - fn_ * (p)->v[5]) * (p)->inv_ig;                                   \
    } while (0)

/* One RK4 step of h on the state in twelve named locals q0..q5, u0..u5 of
 * the enclosing scope, with dq = v . q and du = v . u of the state carried
 * in and out (the first stage's sums are the last step's final ones, so
 * they are formed once a step, not twice). Stage values: A at t_n, B at
 * t_n + h/2 (stages 2 and 3), C at t_n + h, each as K, E, ED, TP. The
 * slopes of q at a stage are that stage's velocities, those of u the
 * accelerations; the update is gd_ode.c's y + h/6 (((k1 + 2 k2) + 2 k3)
 * + k4) term by term. Its sums are formed as soon as their terms exist
 * (sq = u + 2 w_b after stage 1, then + 2 w_c, then + w_d; sa likewise
 * from the accelerations), the same operations in the same order, so that
 * a stage's velocities w and accelerations f die with the next stage
 * instead of all four stages' living to the end of the step: 42 doubles
 * live at once on 16 registers, spilled. Measured: 0.94 of the time of
 * the form that summed at the end (the batched lanes, the same change in
 * gd_rk4_batch_lanes.h: 0.88).
 * Why named scalars and a macro rather than 12-vectors and loops: the loop
 * form (a slope vector per stage copied into an accumulator) keeps the
 * stages in memory and ran at 0.85 of the hand-written kernel
 * (bench/gd_ref_kernel.c) at -O3, this form at 0.98 on the same case;
 * named locals whose address never escapes stay in registers (README
 * "Speed"). */
/* One stage of GD_RK4_STEP: positions q + C w and velocities u + C f from
 * the previous stage's velocities w and accelerations f, then this
 * stage's accelerations at them with the stage values K, E, ED, TP; the
 * new velocities and accelerations in w and f. */
#define GD_RK4_STAGE(p, C, K, E, ED, TP)                                                    \
    do {                                                                                    \
        const double p0 = q0 + (C) * w0, p1 = q1 + (C) * w1, p2 = q2 + (C) * w2;            \
        const double p3 = q3 + (C) * w3, p4 = q4 + (C) * w4, p5 = q5 + (C) * w5;            \
        w0 = u0 + (C) * f0, w1 = u1 + (C) * f1, w2 = u2 + (C) * f2;                         \
        w3 = u3 + (C) * f3, w4 = u4 + (C) * f4, w5 = u5 + (C) * f5;                         \
        GD_RK4_ACCEL(p, K, E, ED, TP, GD_RK4_DOT(p, p0, p1, p2, p3, p4, p5),                \
                     GD_RK4_DOT(p, w0, w1, w2, w3, w4, w5), p0, p1, p2, p3, p4, p5, w0, w1, \
                     w2, w3, w4, w5, f0, f1, f2, f3, f4, f5);                               \
    } while (0)

/* s_i + 2 x_i into s_i for i = 0..5: a stage's term joins a sum. */
#define GD_RK4_ADD2(s0, s1, s2, s3, s4, s5, x0, x1, x2, x3, x4, x5)                         \
    (s0 += 2.0 * (x0), s1 += 2.0 * (x1), s2 += 2.0 * (x2), s3 += 2.0 * (x3),                \
     s4 += 2.0 * (x4), s5 += 2.0 * (x5))

#define GD_RK4_STEP(p, KA, EA, EDA, TPA, KB, EB, EDB, TPB, KC, EC, EDC, TPC, h)             \
    do {                                                                                    \
        const double h2_ = 0.5 * (h), h6_ = (h) / 6.0;                                      \
        double sa0, sa1, sa2, sa3, sa4, sa5, sq0, sq1, sq2, sq3, sq4, sq5;                  \
        double w0 = u0, w1 = u1, w2 = u2, w3 = u3, w4 = u4, w5 = u5;                        \
        double f0, f1, f2, f3, f4, f5;                                                      \
        GD_RK4_ACCEL(p, KA, EA, EDA, TPA, dq, du, q0, q1, q2, q3, q4, q5, u0, u1, u2, u3,   \
                     u4, u5, f0, f1, f2, f3, f4, f5);                                       \
        sa0 = f0, sa1 = f1, sa2 = f2, sa3 = f3, sa4 = f4, sa5 = f5;                         \
        GD_RK4_STAGE(p, h2_, KB, EB, EDB, TPB);              /* at q + h/2 u, u + h/2 a */  \
        sq0 = u0 + 2.0 * w0, sq1 = u1 + 2.0 * w1, sq2 = u2 + 2.0 * w2;                      \
        sq3 = u3 + 2.0 * w3, sq4 = u4 + 2.0 * w4, sq5 = u5 + 2.0 * w5;                      \
        GD_RK4_ADD2(sa0, sa1, sa2, sa3, sa4, sa5, f0, f1, f2, f3, f4, f5);                  \
        GD_RK4_STAGE(p, h2_, KB, EB, EDB, TPB);                                             \
        GD_RK4_ADD2(sq0, sq1, sq2, sq3, sq4, sq5, w0, w1, w2, w3, w4, w5);                  \
        GD_RK4_ADD2(sa0, sa1, sa2, sa3, sa4, sa5, f0, f1, f2, f3, f4, f5);                  \
        GD_RK4_STAGE(p, (h), KC, EC, EDC, TPC);                                             \
        q0 += h6_ * (sq0 + w0), q1 += h6_ * (sq1 + w1), q2 += h6_ * (sq2 + w2);             \
        q3 += h6_ * (sq3 + w3), q4 += h6_ * (sq4 + w4), q5 += h6_ * (sq5 + w5);             \
        u0 += h6_ * (sa0 + f0), u1 += h6_ * (sa1 + f1), u2 += h6_ * (sa2 + f2);             \
        u3 += h6_ * (sa3 + f3), u4 += h6_ * (sa4 + f4), u5 += h6_ * (sa5 + f5);             \
        dq = GD_RK4_DOT(p, q0, q1, q2, q3, q4, q5);                                         \
        du = GD_RK4_DOT(p, u0, u1, u2, u3, u4, u5);                                         \
    } while (0)

/* The integration's state between calls of the step loops: y, x = delta -
 * e at the last step's end, the step count, the table phases (the step
 * index modulo N and modulo P) and the contact so far. */
typedef struct {
    double y[GD_STATE_DIM];
    double x;
    size_t n, phase, tphase;
    gd_contact_time contact;
} run;

/* The loops below copy the run into locals whose address never escapes
 * (gd_contact_time_add is inline), so that the compiler keeps the state
 * and the contact sums in registers across the steps; the caller's run is
 * handed to functions that are not inlined, so it lives in memory. */
#define GD_RK4_LOAD(r)                                                                       \
    double q0 = (r)->y[0], q1 = (r)->y[1], q2 = (r)->y[2], q3 = (r)->y[3], q4 = (r)->y[4];   \
    double q5 = (r)->y[5], u0 = (r)->y[6], u1 = (r)->y[7], u2 = (r)->y[8], u3 = (r)->y[9];   \
    double u4 = (r)->y[10], u5 = (r)->y[11];                                                 \
    double dq = GD_RK4_DOT(p, q0, q1, q2, q3, q4, q5);                                       \
    double du = GD_RK4_DOT(p, u0, u1, u2, u3, u4, u5);                                       \
    double x = (r)->x;                                                                       \
    size_t n = (r)->n;                                                                       \
    gd_contact_time ct = (r)->contact

#define GD_RK4_STORE(r)                                                                      \
    do {                                                                                     \
        (r)->y[0] = q0, (r)->y[1] = q1, (r)->y[2] = q2, (r)->y[3] = q3, (r)->y[4] = q4;      \
        (r)->y[5] = q5, (r)->y[6] = u0, (r)->y[7] = u1, (r)->y[8] = u2, (r)->y[9] = u3;      \
        (r)->y[10] = u4, (r)->y[11] = u5;                                                    \
        (r)->x = x, (r)->n = n, (r)->contact = ct;                                           \
        (void)du;                                                                            \
    } while (0)

/* After a step whose end-of-step excitation is EC: x = delta - e at the
 * step's end, 0.0 + dq being mesh_delta of the state to the bit, into the
 * steady window's contact from step s0 on. */
#define GD_RK4_CONTACT(p, EC, s0, h)                                                         \
    do {                                                                                     \
        const double x1_ = (0.0 + dq) - (EC);                                                \
        if (n >= (s0))                                                                       \
            gd_contact_time_add(&ct, (p)->d, x, x1_, (h));                                   \
        x = x1_;                                                                             \
        n++;                                                                                 \
    } while (0)

/* `count` steps with k from the stage table and e = e' = 0, T_p = p->tp:
 * the case without excitation and torque fluctuation. Why a path of its
 * own: with e, e' and T_p constants the compiler drops the subtractions
 * of +0.0 (x - 0.0 is x to the bit, also for -0.0) and the loads of three
 * of the four stage values, which it cannot know are constant in the
 * general loop (README "Speed" gives the difference). A zero e in the
 * table of either sign gives the same bits: 0.0 + dq is never -0.0, and
 * the sign of a zero x reaches no F_n (GD_RK4_DOT). */
static void steps_plain(const pair *restrict p, const stage *restrict gt, size_t n_period,
                        size_t count, size_t s0, double h, run *restrict r)
{
    GD_RK4_LOAD(r);
    size_t phase = r->phase;
    for (size_t s = 0; s < count; s++) {
        const stage *g = gt + 2 * phase;
        const double tp = p->tp;
        GD_RK4_STEP(p, g[0].k, 0.0, 0.0, tp, g[1].k, 0.0, 0.0, tp, g[2].k, 0.0, 0.0, tp, h);
        GD_RK4_CONTACT(p, 0.0, s0, h);
        phase = phase + 1 == n_period ? 0 : phase + 1;
    }
    GD_RK4_STORE(r);
    r->phase = phase;
}

/* `count` steps with k, e, e' from the stage table and T_p from the torque
 * table tq over P = n_torque steps, or (tq == NULL) the stage table's
 * constant. No call in the loop (the torque evaluated per stage has a loop
 * of its own): the x86-64 ABI preserves no register holding a double
 * across a call, so a call on any path of the loop makes GCC save or keep
 * in memory the state it could otherwise leave in registers. */
static void steps_table(const pair *restrict p, const stage *restrict gt, size_t n_period,
                        const double *restrict tq, size_t n_torque, size_t count, size_t s0,
                        double h, run *restrict r)
{
    GD_RK4_LOAD(r);
    size_t phase = r->phase, tphase = r->tphase;
    for (size_t s = 0; s < count; s++) {
        const stage *g = gt + 2 * phase;
        double ta = g[0].tp, tb = g[1].tp, tc = g[2].tp;
        if (tq != NULL) {
            const double *t3 = tq + 2 * tphase;
            ta = t3[0], tb = t3[1], tc = t3[2];
            tphase = tphase + 1 == n_torque ? 0 : tphase + 1;
        }
        GD_RK4_STEP(p, g[0].k, g[0].e, g[0].ed, ta, g[1].k, g[1].e, g[1].ed, tb, g[2].k,
                    g[2].e, g[2].ed, tc, h);
        GD_RK4_CONTACT(p, g[2].e, s0, h);
        phase = phase + 1 == n_period ? 0 : phase + 1;
    }
    GD_RK4_STORE(r);
    r->phase = phase, r->tphase = tphase;
}

/* `count` steps with k, e, e' from the stage table and a fluctuating T_p
 * evaluated at every stage (its period is not a whole number of steps). */
static void steps_table_torque(const pair *restrict p, const gd_model *m,
                               const stage *restrict gt, size_t n_period, size_t count,
                               size_t s0, double h, run *restrict r)
{
    GD_RK4_LOAD(r);
    size_t phase = r->phase;
    for (size_t s = 0; s < count; s++) {
        const stage *g = gt + 2 * phase;
        const double t = (double)n * h;
        const double ta = gd_model_pinion_torque(m, t);
        const double tb = gd_model_pinion_torque(m, t + 0.5 * h);
        const double tc = gd_model_pinion_torque(m, t + h);
        GD_RK4_STEP(p, g[0].k, g[0].e, g[0].ed, ta, g[1].k, g[1].e, g[1].ed, tb, g[2].k,
                    g[2].e, g[2].ed, tc, h);
        GD_RK4_CONTACT(p, g[2].e, s0, h);
        phase = phase + 1 == n_period ? 0 : phase + 1;
    }
    GD_RK4_STORE(r);
    r->phase = phase;
}

/* The stage values at t when no table serves: what gd_model_rhs evaluates. */
static void stage_at(const gd_model *m, double t, stage *g)
{
    const double tau = t / m->mesh_period_s;
    g->k = gd_stiffness_eval(&m->stiffness, tau);
    gd_model_excitation(m, tau, &g->e, &g->ed);
    g->tp = gd_model_pinion_torque(m, t);
}

/* `count` steps with every stage value evaluated (dt is not T_m / N). */
static void steps_eval(const pair *restrict p, const gd_model *m, size_t count, size_t s0,
                       double h, run *restrict r)
{
    GD_RK4_LOAD(r);
    for (size_t s = 0; s < count; s++) {
        const double t = (double)n * h;
        stage ga, gb, gc;
        stage_at(m, t, &ga);
        stage_at(m, t + 0.5 * h, &gb);
        stage_at(m, t + h, &gc);
        GD_RK4_STEP(p, ga.k, ga.e, ga.ed, ga.tp, gb.k, gb.e, gb.ed, gb.tp, gc.k, gc.e, gc.ed,
                    gc.tp, h);
        GD_RK4_CONTACT(p, gc.e, s0, h);
    }
    GD_RK4_STORE(r);
}

_Static_assert(GD_RESPONSE_VELOCITIES == GD_DOF, "one velocity column per coordinate");

/* The row at t with the stage values g at t: the signals as gd_model.c
 * defines them. */
static void make_row(const gd_model *m, const pair *p, size_t index, double t, const stage *g,
                     const double *y, gd_row *row)
{
    /* te_m is e at the row time itself, as the generic path and the
     * writers of a stored response have it (the table's e may differ in
     * the last bits). */
    double e_dot;
    row->te_m = 0.0;
    if (gd_model_has_excitation(m))
        gd_model_excitation(m, t / m->mesh_period_s, &row->te_m, &e_dot);
    row->index = index;
    row->t_s = t;
    for (int i = 0; i < GD_DOF; i++)
        row->signal[GD_SIG_Y_P + i] = y[i];
    const double delta = mesh_delta(p, y);
    const double fn = mesh_force(p, g->k, delta - g->e, mesh_delta(p, y + GD_DOF) - g->ed);
    row->signal[GD_SIG_DELTA] = delta;
    row->signal[GD_SIG_K] = g->k;
    row->signal[GD_SIG_F_N] = fn;
    row->signal[GD_SIG_F_Y] = p->cb * fn;
    row->signal[GD_SIG_F_Z] = p->sb * fn;
    row->velocity = y + GD_DOF;
}

double gd_rk4_divergence_bound(const gd_model *m)
{
    /* |F|: a negative torque deflects as far the other way. A fluctuating
     * torque A sin(W t) also swings the rigid-body rotation, by
     * R_p A / (I_rb W^2) with I_rb = I_p + I_g (R_p / R_g)^2 the pair's
     * inertia at the pinion: a low order swings it by far more than the
     * mesh deflection, and that is motion, not divergence. */
    double swing = 0.0;
    if (m->torque_fluctuation_N_m > 0.0 && m->torque_period_s > 0.0) {
        const double w = 2.0 * 3.14159265358979323846 / m->torque_period_s;
        const double ratio = m->pinion.mesh_radius_m / m->gear.mesh_radius_m;
        const double i_rb = m->pinion.inertia_kg_m2 + m->gear.inertia_kg_m2 * ratio * ratio;
        swing = m->pinion.mesh_radius_m * m->torque_fluctuation_N_m / (i_rb * w * w);
    }
    const double b = 1000.0 * (m->backlash_half_m
                               + fabs(m->static_force_N) / m->stiffness.mean_N_per_m + swing);
    return b > 1e-3 ? b : 1e-3;
}

bool gd_rk4_state_ok(const gd_model *m, double bound_m, const double state[GD_STATE_DIM])
{
    const double *q = state;
    bool ok = fabs(q[GD_Q_YP]) <= bound_m && fabs(q[GD_Q_ZP]) <= bound_m
              && fabs(m->pinion.mesh_radius_m * q[GD_Q_THP]) <= bound_m
              && fabs(q[GD_Q_YG]) <= bound_m && fabs(q[GD_Q_ZG]) <= bound_m
              && fabs(m->gear.mesh_radius_m * q[GD_Q_THG]) <= bound_m;
    for (int i = GD_DOF; i < GD_STATE_DIM; i++)
        ok = ok && fabs(state[i]) <= DBL_MAX;
    return ok;
}

gd_status gd_rk4_diverged(const gd_model *m, double t, const double state[GD_STATE_DIM],
                          double bound_m, gd_error *err)
{
    const double *q = state;
    return gd_error_set(err, GD_ERR_DIVERGED,
                        "t = %.6g s: delta = %.6g m, y_p = %.6g m, z_p = %.6g m, "
                        "theta_p = %.6g rad, y_g = %.6g m, z_g = %.6g m, theta_g = %.6g rad "
                        "(a displacement or R theta beyond %.3g m, or a velocity not finite)",
                        t, gd_model_delta(m, state), q[GD_Q_YP], q[GD_Q_ZP], q[GD_Q_THP],
                        q[GD_Q_YG], q[GD_Q_ZG], q[GD_Q_THG], bound_m);
}

/* Builds the stage values at j dt/2, j = 0..2N (the last equal to the
 * first, so that the end-of-step stage of the last step of a period needs
 * no wrap): k, e and e' over one mesh period. The torque's period is its
 * own: when it is a whole number P of steps (P <= 2^24), T_p at j dt/2,
 * j = 0..2P, in *tq (else *tq = NULL and T_p is evaluated at every stage).
 * Returns NULL when dt is not T_m / N: the caller then evaluates at every
 * stage. Short of memory it sets *nomem: the stages evaluated one by one
 * differ from the table's in the last bits, and a run's numbers must not
 * depend on whether the table was to be had. */
static stage *stage_table(const gd_model *m, size_t *n_out, double **tq, size_t *p_out,
                          bool *nomem)
{
    *nomem = false;
    *tq = NULL;
    *p_out = 0;
    const int n = m->steps_per_mesh_period;
    if (n <= 0 || fabs(m->dt_s * n - m->mesh_period_s) > 1e-12 * m->mesh_period_s)
        return NULL;
    const size_t count = 2 * (size_t)n + 1;
    stage *g = malloc(count * sizeof *g);
    if (g == NULL) {
        *nomem = true;
        return NULL;
    }
    for (size_t j = 0; j + 1 < count; j++) {
        const double tau = (double)j / (double)(2 * (size_t)n);
        g[j].k = gd_stiffness_eval(&m->stiffness, tau);
        gd_model_excitation(m, tau, &g[j].e, &g[j].ed);
        g[j].tp = m->pinion.torque_N_m;
    }
    g[count - 1] = g[0];
    *n_out = (size_t)n;
    if (m->torque_fluctuation_N_m != 0.0) {
        const double steps = m->torque_period_s / m->dt_s, pr = nearbyint(steps);
        if (pr >= 1.0 && pr <= 16777216.0 && fabs(steps - pr) <= 1e-9 * pr) {
            const size_t P = (size_t)pr;
            double *t = malloc((2 * P + 1) * sizeof *t);
            if (t == NULL) {
                free(g);
                *nomem = true;
                return NULL;
            }
            for (size_t j = 0; j < 2 * P; j++)
                t[j] = gd_model_pinion_torque(m, (double)j * 0.5 * m->dt_s);
            /* = t[0] (j = 0 gives t = +0.0), written so that no reader of
             * the code (nor -Wmaybe-uninitialized) needs P >= 1 for it. */
            t[2 * P] = gd_model_pinion_torque(m, 0.0);
            *tq = t;
            *p_out = P;
        }
    }
    return g;
}

size_t gd_solve_steady_step(const gd_model *m)
{
    const double s = m->t_steady_s / m->dt_s - 1e-6;
    if (!(s > 0.0))
        return 0;
    const double c = ceil(s);
    return c >= (double)m->n_steps ? m->n_steps : (size_t)c;
}

void gd_contact_time_step(gd_contact_time *c, double D, double x0, double x1, double h)
{
    gd_contact_time_add(c, D, x0, x1, h);
}

gd_status gd_rk4_integrate(const gd_model *m, size_t rows, gd_row_sink_fn sink, void *ctx,
                           gd_contact_time *contact, gd_error *err)
{
    assert(m != NULL && sink != NULL && m->output_stride > 0 && contact != NULL);
    const size_t stride = (size_t)m->output_stride;
    assert(m->n_steps % stride == 0 && rows == m->n_steps / stride + 1);
    pair p;
    pair_init(m, &p);
    const double h = m->dt_s;
    const double bound = gd_rk4_divergence_bound(m);
    run rs;
    memset(&rs, 0, sizeof rs);
    for (int i = 0; i < GD_STATE_DIM; i++)
        rs.y[i] = m->initial_state[i];

    size_t n_period = 0, n_torque = 0;
    bool nomem;
    double *tq = NULL;
    stage *gt = stage_table(m, &n_period, &tq, &n_torque, &nomem);
    if (nomem)
        return gd_error_set(err, GD_ERR_NOMEM, "RK4: out of memory for the stage table "
                            "of %d steps a mesh period", m->steps_per_mesh_period);
    const bool fluct = m->torque_fluctuation_N_m != 0.0;
    /* The plain loop when no stage carries an excitation (either sign of
     * zero gives the same bits, see steps_plain) and T_p is constant. */
    bool plain = gt != NULL && !fluct;
    for (size_t j = 0; plain && j <= 2 * n_period; j++)
        plain = gt[j].e == 0.0 && gt[j].ed == 0.0;

    const size_t s0 = gd_solve_steady_step(m);
    stage first;
    if (gt != NULL) {
        first = gt[0];
        if (fluct)
            first.tp = tq != NULL ? tq[0] : gd_model_pinion_torque(m, 0.0);
    } else {
        stage_at(m, 0.0, &first);
    }
    rs.x = mesh_delta(&p, rs.y) - first.e;
    rs.contact.t_begin_s = (double)s0 * h;

    /* Once per stored row, not per step: the step loops are unchanged. The
     * check comes before the sink, so no diverged row is handed over. */
    gd_row row;
    gd_status st = GD_OK;
    if (!gd_rk4_state_ok(m, bound, rs.y)) {
        st = gd_rk4_diverged(m, 0.0, rs.y, bound, err);
        goto done;
    }
    make_row(m, &p, 0, 0.0, &first, rs.y, &row);
    if ((st = sink(&row, ctx, err)) != GD_OK)
        goto done;
    for (size_t r = 1; r < rows; r++) {
        if (plain)
            steps_plain(&p, gt, n_period, stride, s0, h, &rs);
        else if (gt != NULL && (tq != NULL || !fluct))
            steps_table(&p, gt, n_period, tq, n_torque, stride, s0, h, &rs);
        else if (gt != NULL)
            steps_table_torque(&p, m, gt, n_period, stride, s0, h, &rs);
        else
            steps_eval(&p, m, stride, s0, h, &rs);
        const double t = (double)rs.n * h;
        if (!gd_rk4_state_ok(m, bound, rs.y)) {
            st = gd_rk4_diverged(m, t, rs.y, bound, err);
            goto done;
        }
        /* The row's stage values as the generic path's row has them: the
         * last step's end-of-step stage (gt[2N] = gt[0] at a wrap), or at
         * t itself when no table serves. */
        stage g;
        if (gt != NULL)
            g = gt[2 * rs.phase];
        else
            stage_at(m, t, &g);
        make_row(m, &p, r, t, &g, rs.y, &row);
        if ((st = sink(&row, ctx, err)) != GD_OK)
            goto done;
    }
    rs.contact.valid = true;
done:
    *contact = rs.contact;
    free(gt);
    free(tq);
    return st;
}
