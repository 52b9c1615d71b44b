/* geardyn/geometry.h — helical gear pair geometry after ISO 21771
 * (the formulas are in the comment block of gd_geometry.c).
 *
 * Pure functions of the tooth data: no allocation, no state.
 */
#ifndef GEARDYN_GEOMETRY_H
#define GEARDYN_GEOMETRY_H

#include "geardyn/export.h"
#include "geardyn/status.h"

/* One gear's tooth data (SI; angles in radians). */
typedef struct {
    int teeth;
    double face_width_m;
    double profile_shift;          /* x, dimensionless (x * m_n is the shift) */
    double addendum_coeff;         /* h_aP / m_n, default 1.0 */
    double dedendum_coeff;         /* h_fP / m_n, default 1.25 */
    double bore_radius_m;          /* 0 for a solid blank */
} gd_gear_teeth;

/* The pair's common cutting data and both gears. */
typedef struct {
    double normal_module_m;
    double normal_pressure_angle_rad;
    double helix_angle_rad;        /* reference helix angle beta, >= 0 */
    gd_gear_teeth pinion, gear;
} gd_pair_teeth;

/* Per-gear derived quantities. */
typedef struct {
    double pitch_radius_m;         /* r = z m_t / 2 */
    double base_radius_m;          /* r_b = r cos(alpha_t) */
    double tip_radius_m;           /* r_a = r + m_n (h_a + x) */
    double root_radius_m;          /* r_f = r - m_n (h_f - x) */
    double virtual_teeth;          /* z_n = z / (cos^2 beta_b cos beta) */
    /* The tooth data as used (0 coefficients of gd_gear_teeth replaced by
     * their defaults), so that a stiffness model needs only this struct. */
    double profile_shift;          /* x */
    double addendum_coeff;         /* h_aP / m_n */
    double dedendum_coeff;         /* h_fP / m_n */
    double face_width_m;           /* this gear's own face width */
} gd_gear_geometry;

typedef struct {
    double transverse_module_m;            /* m_t */
    double transverse_pressure_angle_rad;  /* alpha_t */
    double working_pressure_angle_rad;     /* alpha_wt */
    double base_helix_angle_rad;           /* beta_b */
    double centre_distance_m;              /* a_w, working */
    double transverse_base_pitch_m;        /* p_bt = pi m_t cos(alpha_t) */
    double length_of_action_m;             /* g_alpha */
    double common_face_width_m;            /* b = min(b_p, b_g) */
    double transverse_contact_ratio;       /* eps_alpha */
    double overlap_ratio;                  /* eps_beta = b sin(beta) / (pi m_n) */
    gd_gear_geometry pinion, gear;
    /* The cutting data the pair was resolved from (copied from gd_pair_teeth). */
    double normal_module_m;                /* m_n */
    double normal_pressure_angle_rad;      /* alpha_n */
    double helix_angle_rad;                /* beta */
} gd_pair_geometry;

/* Resolves the pair. Fails with GD_ERR_INPUT (one sentence naming the
 * quantity and its value) on geometry that cannot mesh: a non-positive
 * module, teeth < 5, helix angle outside [0, 45 deg), pressure angle outside
 * (0, 45 deg), a non-positive face width, negative addendum or dedendum
 * coefficients, a tip circle not outside the base circle, a non-positive
 * root radius, profile shifts whose sum gives no working pressure angle, or
 * g_alpha <= 0. eps_alpha < 1 is allowed (reported by the caller if it
 * wants). An addendum or dedendum coefficient of 0 means the default (1.0,
 * 1.25). Tips are not shortened: r_a = r + m_n (h_a + x). *out is written
 * only on success. */
GD_API gd_status gd_geometry_resolve(const gd_pair_teeth *in, gd_pair_geometry *out,
                                     gd_error *err);

/* inv(a) = tan(a) - a, and its inverse by Newton iteration (a in [0, pi/2));
 * the inverse returns NaN for a negative or non-finite argument. */
GD_API double gd_geometry_involute(double a_rad);
GD_API double gd_geometry_involute_inverse(double inv_value);

#endif
