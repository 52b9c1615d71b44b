/* geardyn/model.h — the resolved 6-DOF bending–torsion–axial model of one
 * helical pair (README.md, "The model", gives the equations), built from a
 * gd_case_spec: geometry, masses, supports, damping, stiffness, time step
 * and initial state, exactly as solved and as params.json records it.
 *
 * State vector (GD_STATE_DIM = 12): q = (y_p, z_p, th_p, y_g, z_g, th_g),
 * then their velocities in the same order.
 */
#ifndef GEARDYN_MODEL_H
#define GEARDYN_MODEL_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/case.h"
#include "geardyn/export.h"
#include "geardyn/geometry.h"
#include "geardyn/stiffness.h"
#include "geardyn/status.h"

#define GD_DOF 6
#define GD_STATE_DIM 12

enum { GD_Q_YP, GD_Q_ZP, GD_Q_THP, GD_Q_YG, GD_Q_ZG, GD_Q_THG };

typedef struct {
    int teeth;
    double mass_kg, inertia_kg_m2;
    double mesh_radius_m;                  /* R used by the equations */
    double k_y_N_per_m, k_z_N_per_m;
    double c_y_N_s_per_m, c_z_N_s_per_m;
    double torque_N_m;                     /* pinion: T_p driving; gear: T_g load */
    bool mass_derived, inertia_derived;    /* true: from density and geometry */
} gd_body;

/* The transmission-error excitation e(t) in the mesh (README, The model,
 * Transmission-error excitation): harmonic as a closed form; table and
 * static_te as a periodic table of e over one mesh period at the phases
 * j / table_count, interpolated by periodic cubic Hermite (Catmull-Rom)
 * so that e and e' are continuous. */
typedef struct {
    gd_te_source source;                   /* GD_TE_NONE: e = 0 */
    int orders;                            /* harmonic: a_h, phi_h of h = 1 .. orders */
    double amplitude_m[GD_TE_ORDERS_MAX];
    double phase_rad[GD_TE_ORDERS_MAX];
    size_t table_count;                    /* table, static_te: >= 4 values; else 0 */
    double *table_m;                       /* [table_count], owned */
} gd_excitation;

typedef struct {
    gd_case_spec spec;                     /* what it was resolved from */
    gd_pair_geometry geometry;
    gd_body pinion, gear;

    double helix_angle_rad;                /* b used by the equations */
    double backlash_half_m;                /* D */
    double c_m_N_s_per_m;
    bool damping_in_backlash;
    double mesh_period_s;                  /* T_m = 60 / (n_p z_p) */
    double equivalent_mass_kg;             /* m_e of the relative torsional coordinate */
    double static_force_N;                 /* F_n static = T_p / (R_p cos b), T_p the mean */
    double torque_fluctuation_N_m;         /* A: T_p(t) = T_p + A sin(2 pi t / torque_period_s) */
    double torque_period_s;                /* 60 / (n_p order); the load torque stays constant */
    gd_excitation excitation;              /* owned (the table) */
    gd_stiffness stiffness;                /* owned */

    gd_method method;
    int steps_per_mesh_period;             /* dt = T_m / steps_per_mesh_period */
    double dt_s;
    double t_end_s, t_steady_s;            /* t_end_s = n_steps dt exactly */
    size_t n_steps;                        /* a multiple of output_stride */
    double rtol, atol;
    int output_stride;                     /* a row every output_stride steps */
    int rows_per_mesh_period;              /* steps_per_mesh_period / output_stride when whole, else 0 */
    gd_start start;
    double initial_state[GD_STATE_DIM];

    double natural_frequencies_Hz[GD_DOF]; /* ascending; [0] the rigid-body mode */
} gd_model;

/* Resolves spec into *out (which then owns memory: gd_model_fini). Runs the
 * modal analysis for the default step and the damping ratios. Fails with
 * GD_ERR_INPUT (err->key, when set, names the case-file key at fault),
 * GD_ERR_STIFFNESS, GD_ERR_IO (a stiffness table) or GD_ERR_NUMERIC (the
 * eigenproblem); *out then owns nothing (gd_model_fini is harmless). */
GD_API gd_status gd_model_resolve(const gd_case_spec *spec, gd_model *out, gd_error *err);
/* Frees what *m owns (the stiffness table; m->stiffness is zeroed); safe on
 * a zeroed or finalised model and on NULL. */
GD_API void gd_model_fini(gd_model *m);

/* v = d(delta)/dq: (cos b, sin b, R_p cos b, -cos b, -sin b, -R_g cos b). */
GD_API void gd_model_mesh_direction(const gd_model *m, double v[GD_DOF]);

/* delta of a state, the backlash function f(delta), and the mesh forces. */
GD_API double gd_model_delta(const gd_model *m, const double *state);
GD_API double gd_model_backlash(double delta, double D);
/* Phi(delta) = 1/2 (|delta| - D)^2 outside the clearance, else 0: the mesh
 * potential per unit stiffness, Phi' = f. */
GD_API double gd_model_backlash_potential(double delta, double D);
/* F_n = k f(x) + c_m x' with x = delta - e the mesh's relative
 * coordinate (x = delta without excitation); the c_m term only in contact
 * (|x| > D) when damping_in_backlash is false. */
GD_API double gd_model_mesh_force(const gd_model *m, double k, double x, double x_dot);

/* True when the model has a transmission-error excitation (te_m column). */
GD_API bool gd_model_has_excitation(const gd_model *m);
/* e and e' (m, m/s) at the mesh phase tau = t / T_m (any real; reduced to
 * [0, 1) first). Both 0 without excitation. Allocation-free. */
GD_API void gd_model_excitation(const gd_model *m, double tau, double *e_m, double *e_dot_m_per_s);
/* T_p(t) = T_p + A sin(2 pi frac(t / torque_period_s)): the driving torque at t. */
GD_API double gd_model_pinion_torque(const gd_model *m, double t);

/* The generic right-hand side (gd_ode_rhs signature; params is the gd_model),
 * with k from gd_stiffness_eval at t / T_m. Returns 0. */
GD_API int gd_model_rhs(double t, const double *y, double *dydt, void *params);

/* Static equilibrium at the initial mesh phase into state[12]:
 * delta - e(0) = D + F_n static / k(0) (-D + F/k(0) for a negative
 * torque, 0 for none: the middle of the gap), the supports deflected by
 * F_y and F_z, th_g = 0, velocities 0 but for a fluctuating torque
 * A sin(W t): then the pair turns as a rigid body at -A / (I_rb W) at the
 * pinion (R_p th_p' = R_g th_g', delta' = 0), the velocity of its periodic
 * swing, so that it swings about the nominal speed instead of drifting
 * off it (README, The model, Load states). */
GD_API void gd_model_static_state(const gd_model *m, double state[GD_STATE_DIM]);

/* Diagonal mass and the linearised stiffness K = K_supports + k_mean v v^T
 * (row-major 6x6). printed_signs: the paper's printed rotational rows. */
GD_API void gd_model_mass_diagonal(const gd_model *m, double mass[GD_DOF]);
GD_API void gd_model_stiffness_matrix(const gd_model *m, bool printed_signs,
                                      double K[GD_DOF * GD_DOF]);

#endif
