/* gd_model.c — the 6-DOF bending–torsion–axial model that the integrators
 * solve: its right-hand side, the mesh deflection and force with backlash,
 * the static equilibrium, and the mass and stiffness matrices of the
 * linearised pair. How a case becomes a model is gd_model_resolve.c.
 *
 * The equations are those of README, The model (the energy-consistent
 * signs, not the paper's printed ones); the resolution: geometry after
 * ISO 21771 (gd_geometry), the static mesh force, equilibrium start and
 * equivalent mass (Lagrange's equations of the pair), the modal analysis
 * (gd_modes), damping from ratios, stiffness (gd_stiffness) and the
 * default time step from the highest natural frequency.
 *
 * What it deliberately does not do: integrate, write files, or check the
 * case file's syntax and ranges of single keys (gd_casefile does that).
 * Only checks that need resolved numbers, or that would make the model
 * meaningless (a zero mass, a zero support), are repeated here, so that a
 * hand-built spec cannot produce NaNs.
 */
#include "geardyn/model.h"

#include "gd_excitation.h"
#include "gd_mesh_sum.h"
#include "gd_model_rhs.h"

#include <assert.h>
#include <math.h>
#include <string.h>

void gd_model_fini(gd_model *m)
{
    if (m == NULL)
        return;
    gd_stiffness_fini(&m->stiffness);
    memset(&m->stiffness, 0, sizeof m->stiffness);
    gd_excitation_fini(&m->excitation);
}

/* ---- the equations ---- */

void gd_model_mesh_direction(const gd_model *m, double v[GD_DOF])
{
    const double c = cos(m->helix_angle_rad), s = sin(m->helix_angle_rad);
    v[GD_Q_YP] = c;
    v[GD_Q_ZP] = s;
    v[GD_Q_THP] = m->pinion.mesh_radius_m * c;
    v[GD_Q_YG] = -c;
    v[GD_Q_ZG] = -s;
    v[GD_Q_THG] = -m->gear.mesh_radius_m * c;
}

double gd_model_delta(const gd_model *m, const double *state)
{
    double v[GD_DOF];
    gd_model_mesh_direction(m, v);
    return 0.0 + GD_MESH_DOT_ARRAY(v, state);
}

double gd_model_backlash(double delta, double D)
{
    if (delta > D)
        return delta - D;
    if (delta < -D)
        return delta + D;
    return 0.0;
}

double gd_model_backlash_potential(double delta, double D)
{
    const double gap = fabs(delta) - D;
    return gap > 0.0 ? 0.5 * gap * gap : 0.0;
}

double gd_model_mesh_force(const gd_model *m, double k, double x, double x_dot)
{
    const double D = m->backlash_half_m;
    const double elastic = k * gd_model_backlash(x, D);
    if (!m->damping_in_backlash && fabs(x) <= D)
        return elastic;
    return elastic + m->c_m_N_s_per_m * x_dot;
}

/* The generalised forces are -F_n v (v = d delta / dq) plus the supports and
 * the torques: the energy-consistent signs of README, The model. */
int gd_model_rhs(double t, const double *y, double *dydt, void *params)
{
    const gd_model *m = params;
    double v[GD_DOF];
    gd_model_mesh_direction(m, v);
    return gd_model_rhs_along(m, v, t, y, dydt);
}

int gd_model_rhs_along(const gd_model *m, const double v[GD_DOF], double t, const double *y,
                       double *dydt)
{
    const double delta = 0.0 + GD_MESH_DOT_ARRAY(v, y);
    const double delta_dot = 0.0 + GD_MESH_DOT_ARRAY(v, y + GD_DOF);
    const double tau = t / m->mesh_period_s;
    const double k = gd_stiffness_eval(&m->stiffness, tau);
    double e = 0.0, e_dot = 0.0;
    gd_model_excitation(m, tau, &e, &e_dot);
    /* The spring and the damper act on x = delta - e (README, The model). */
    const double Fn = gd_model_mesh_force(m, k, delta - e, delta_dot - e_dot);

    const gd_body *p = &m->pinion, *g = &m->gear;
    const double *q = y, *u = y + GD_DOF;
    double *a = dydt + GD_DOF;
    for (int i = 0; i < GD_DOF; i++)
        dydt[i] = u[i];
    a[GD_Q_YP] = GD_MESH_SUPPORTED_FORCE(Fn, v[GD_Q_YP], p->c_y_N_s_per_m, u[GD_Q_YP],
                                         p->k_y_N_per_m, q[GD_Q_YP]) / p->mass_kg;
    a[GD_Q_ZP] = GD_MESH_SUPPORTED_FORCE(Fn, v[GD_Q_ZP], p->c_z_N_s_per_m, u[GD_Q_ZP],
                                         p->k_z_N_per_m, q[GD_Q_ZP]) / p->mass_kg;
    a[GD_Q_THP] = (gd_model_pinion_torque(m, t) - Fn * v[GD_Q_THP]) / p->inertia_kg_m2;
    a[GD_Q_YG] = GD_MESH_SUPPORTED_FORCE(Fn, v[GD_Q_YG], g->c_y_N_s_per_m, u[GD_Q_YG],
                                         g->k_y_N_per_m, q[GD_Q_YG]) / g->mass_kg;
    a[GD_Q_ZG] = GD_MESH_SUPPORTED_FORCE(Fn, v[GD_Q_ZG], g->c_z_N_s_per_m, u[GD_Q_ZG],
                                         g->k_z_N_per_m, q[GD_Q_ZG]) / g->mass_kg;
    a[GD_Q_THG] = (-g->torque_N_m - Fn * v[GD_Q_THG]) / g->inertia_kg_m2;
    return 0;
}

/* The static start, exact at the initial mesh phase: the supports carry
 * the static mesh force; the pinion turns so that x = delta - e(0) closes
 * the clearance and compresses the mesh by F_n / k(0), so that F_n(0) is
 * the static force (with k_mean it would be off by k(0) / k_mean). A
 * negative torque loads the back flanks: x = -D + F_n / k(0); no torque
 * leaves the teeth in the middle of the gap, x = 0. */
void gd_model_static_state(const gd_model *m, double state[GD_STATE_DIM])
{
    const double b = m->helix_angle_rad, c = cos(b), s = sin(b);
    const double F = m->static_force_N, D = m->backlash_half_m;
    const gd_body *p = &m->pinion, *g = &m->gear;
    memset(state, 0, GD_STATE_DIM * sizeof *state);
    state[GD_Q_YP] = -F * c / p->k_y_N_per_m;
    state[GD_Q_ZP] = -F * s / p->k_z_N_per_m;
    state[GD_Q_YG] = F * c / g->k_y_N_per_m;
    state[GD_Q_ZG] = F * s / g->k_z_N_per_m;
    double e0 = 0.0, e_dot0 = 0.0;
    gd_model_excitation(m, 0.0, &e0, &e_dot0);
    const double side = F > 0.0 ? D : F < 0.0 ? -D : 0.0;
    const double delta_s = e0 + side + F / gd_stiffness_eval(&m->stiffness, 0.0);
    state[GD_Q_THP] = ((delta_s - s * (state[GD_Q_ZP] - state[GD_Q_ZG])) / c -
                       (state[GD_Q_YP] - state[GD_Q_YG])) / p->mesh_radius_m;
    state[GD_Q_THG] = 0.0;
    /* A fluctuating torque A sin(W t) against a constant load drives the
     * pair's free rotation, I_rb th_p'' = A sin(W t) with I_rb = I_p +
     * I_g (R_p / R_g)^2: from rest its velocity is A / (I_rb W) (1 - cos W t),
     * a mean of A / (I_rb W) on top of the nominal speed, and the angle
     * drifts without bound (a drive without speed control). Started at
     * -A / (I_rb W), it swings about the nominal speed by A / (I_rb W^2),
     * as a drive that holds its mean speed does; delta' stays 0. */
    if (m->torque_fluctuation_N_m > 0.0 && m->torque_period_s > 0.0) {
        const double w = 2.0 * 3.14159265358979323846 / m->torque_period_s;
        const double ratio = p->mesh_radius_m / g->mesh_radius_m;
        const double i_rb = p->inertia_kg_m2 + g->inertia_kg_m2 * ratio * ratio;
        const double w_p = -m->torque_fluctuation_N_m / (i_rb * w);
        state[GD_DOF + GD_Q_THP] = w_p;
        state[GD_DOF + GD_Q_THG] = w_p * ratio;
    }
}

void gd_model_mass_diagonal(const gd_model *m, double mass[GD_DOF])
{
    mass[GD_Q_YP] = m->pinion.mass_kg;
    mass[GD_Q_ZP] = m->pinion.mass_kg;
    mass[GD_Q_THP] = m->pinion.inertia_kg_m2;
    mass[GD_Q_YG] = m->gear.mass_kg;
    mass[GD_Q_ZG] = m->gear.mass_kg;
    mass[GD_Q_THG] = m->gear.inertia_kg_m2;
}

/* Linearised: K = K_supports + k_mean v v^T. The paper prints the
 * rotational equations with the generalised force +R F_y instead of
 * -R F_y, which flips the sign of the mesh terms of those two rows (the
 * supports have none there): K is then no longer symmetric. */
void gd_model_stiffness_matrix(const gd_model *m, bool printed_signs,
                               double K[GD_DOF * GD_DOF])
{
    double v[GD_DOF];
    gd_model_mesh_direction(m, v);
    const double k = m->stiffness.mean_N_per_m;
    for (int i = 0; i < GD_DOF; i++) {
        const double row_sign =
            printed_signs && (i == GD_Q_THP || i == GD_Q_THG) ? -1.0 : 1.0;
        for (int j = 0; j < GD_DOF; j++)
            K[i * GD_DOF + j] = row_sign * k * (v[i] * v[j]); /* exactly symmetric */
    }
    K[GD_Q_YP * GD_DOF + GD_Q_YP] += m->pinion.k_y_N_per_m;
    K[GD_Q_ZP * GD_DOF + GD_Q_ZP] += m->pinion.k_z_N_per_m;
    K[GD_Q_YG * GD_DOF + GD_Q_YG] += m->gear.k_y_N_per_m;
    K[GD_Q_ZG * GD_DOF + GD_Q_ZG] += m->gear.k_z_N_per_m;
}
