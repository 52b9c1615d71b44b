/* geardyn/rating.h — the load capacity of a helical pair after ISO 6336-2
 * (pitting) and ISO 6336-3 (tooth bending, method B), with the dynamic
 * factor K_v twice: ISO 6336-1 method B's empirical K_v, and K_v,sim, the
 * simulated dynamic factor max F_n / F_static of the steady window
 * (ISO 6336-1 allows K_v by method A, a comprehensive dynamic analysis).
 * The formulas and their sources are in the comment blocks of
 * src/analysis/gd_rating*.c.
 *
 * Pure functions: no allocation, no state, no files (src/io/gd_rating_output.c in the
 * io layer writes rating.json). Units: SI in the geometry, and the ISO
 * units (N, mm, um, MPa) in the factors, as the standard prints them.
 */
#ifndef GEARDYN_RATING_H
#define GEARDYN_RATING_H

#include "geardyn/case.h"
#include "geardyn/export.h"
#include "geardyn/geometry.h"
#include "geardyn/status.h"

/* Everything a rating needs beyond the geometry. */
typedef struct {
    double torque_N_m;                 /* pinion torque T_1 > 0 */
    double pinion_speed_rpm;           /* n_1 > 0 */
    gd_rating_spec spec;               /* material, lubricant, roughness, life, K_A, ... */
    /* ISO 6336-1 method B K_v: the reduced mass per unit face width
     * m_red = m1* m2* / (m1* + m2*), m* = J / (r_b^2 b) [kg/mm]. */
    double reduced_mass_kg_per_mm;
    /* Deviations [um]; a value < 0 means "from spec.accuracy_grade"
     * (ISO 1328-1:1995 formulas at the gear's own d, m_n, b). */
    double f_pb_um, f_falpha_um, f_Hbeta_um;
    double tip_relief_um;              /* C_a; 0: C_ay of running-in (ISO 6336-1) */
    double c_m;                        /* C_M of c' (ISO 6336-1 §9), 0.8 solid discs */
    double pinion_bore_radius_m, gear_bore_radius_m;   /* 0: solid (Y_B = 1) */
} gd_rating_input;

/* The factors that differ between the two K_v, and the stresses. */
typedef struct {
    double sigma_H0_MPa, sigma_H_MPa, S_H;
    double sigma_F0_MPa, sigma_F_MPa, S_F;
} gd_rating_gear_stress;

typedef struct {
    double K_v, K_Halpha, K_Falpha;
    gd_rating_gear_stress pinion, gear;
} gd_rating_dynamic;

/* Per-gear factors that do not depend on K_v. */
typedef struct {
    double Z_BD;                       /* Z_B of the pinion, Z_D of the gear */
    double Z_NT, Z_X;
    double Y_F, Y_S, Y_B, Y_DT, Y_ST, Y_NT, Y_delta_rel_T, Y_R_rel_T, Y_X;
    double sigma_H_lim_MPa, sigma_F_lim_MPa, sigma_HP_MPa, sigma_FP_MPa;
    double life_cycles;                /* N_L */
    double s_Fn_mm, h_Fe_mm, rho_F_mm, q_s;   /* root section of Y_F, Y_S */
} gd_rating_gear;

typedef struct {
    /* operating point */
    double F_t_N, v_m_per_s, u;
    /* shared factors */
    double Z_H, Z_E_sqrt_MPa, Z_eps, Z_beta, K_A, K_Hbeta, K_Fbeta, Z_L, Z_v, Z_R, Z_W, Y_beta;
    /* what they come from */
    double eps_alpha, eps_beta, eps_gamma;
    double c_prime_N_per_mm_um, c_gamma_alpha_N_per_mm_um;
    double f_pb_um, f_falpha_um, f_Hbeta_um, C_a_um, y_alpha_um;
    double resonance_speed_rpm, resonance_ratio_N;   /* n_E1, N = n_1 / n_E1 */
    gd_rating_gear pinion, gear;
    gd_rating_dynamic method_B, simulated;
} gd_rating_result;

/* The ISO 6336-5 limit stresses of a material class and quality grade at
 * surface hardness hv (README.md, [rating]). GD_ERR_INPUT when hv is
 * outside the figure's range. */
GD_API gd_status gd_rating_material_limits(gd_rating_material mat, gd_rating_quality q,
                                           double hv, double *sigma_H_lim_MPa,
                                           double *sigma_F_lim_MPa, gd_error *err);

/* ISO 6336-1 method B K_v at the pinion speed of in (c', c_gamma_alpha,
 * deviations as gd_rating_compute derives them). */
GD_API gd_status gd_rating_kv_method_b(const gd_pair_geometry *g, const gd_rating_input *in,
                                       double *K_v, gd_error *err);

/* Rates the pair with both dynamic factors (K_v_sim: the simulated one).
 * GD_ERR_INPUT, naming the case-file key, for a pair outside the formulas'
 * range (helix angle > 30 deg, eps_alpha < 1 or >= 2.5, x1 + x2 outside
 * [-0.5, 2], q_s outside [1, 8), a thin rim, torque or speed <= 0, a
 * non-finite K_v_sim); *out is written only on success. */
GD_API gd_status gd_rating_compute(const gd_pair_geometry *g, const gd_rating_input *in,
                                   double K_v_sim, gd_rating_result *out, gd_error *err);

/* The range checks of gd_rating_compute alone (what the case-file reader
 * checks before anything is solved). */
GD_API gd_status gd_rating_check(const gd_pair_geometry *g, const gd_rating_input *in,
                                 gd_error *err);

#endif
