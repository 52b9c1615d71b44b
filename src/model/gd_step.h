/* gd_step.h — the stability limit of classical RK4 on the resolved model
 * (internal to the model layer; gd_model_resolve.c chooses and checks the
 * step with it, tests check it).
 *
 * The pair is linearised with the mesh closed and frozen coefficients,
 * y' = A y with A = [[0, I], [-M^-1 K, -M^-1 C]], at the largest and the
 * smallest mesh stiffness of the period and, when there is backlash, with
 * the clearance open. RK4 advances each mode by R(lambda dt), R(z) = 1 + z +
 * z^2/2 + z^3/6 + z^4/24: a step is stable when |R(lambda dt)| <= 1 for
 * every eigenvalue lambda of every such A.
 */
#ifndef GD_STEP_H
#define GD_STEP_H

#include <complex.h>

#include "geardyn/model.h"
#include "geardyn/status.h"

/* The automatic step puts the worst eigenvalue at this fraction of the
 * distance from the origin to the boundary of RK4's region along its ray. */
#define GD_STEP_RK4_MARGIN 0.8

/* The distance r from the origin along the ray of direction d (any nonzero
 * complex; a direction in the right half-plane is taken on the imaginary
 * axis) to the first point where |R(r d)| = 1, to 1e-12 relative. Along the
 * negative real axis it is 2.7853, along the imaginary axis 2 sqrt 2. */
double gd_step_rk4_boundary(double complex d);

/* The 12 eigenvalues of A for mesh stiffness k and mesh damping c (N s/m)
 * with the model's masses, supports and support dampings; all NaN when A
 * itself is not finite (a stiffness near the double range). */
gd_status gd_step_eigenvalues(const gd_model *m, double k_N_per_m, double c_N_s_per_m,
                              double complex lambda[GD_STATE_DIM], gd_error *err);

/* The largest step dt with |R(lambda dt)| <= 1 for every eigenvalue of the
 * linearised systems above (no margin). Eigenvalues below 1e-6 of the
 * largest modulus (the rigid-body rotation) are left out: R of a tiny z is
 * e^z to O(z^5). */
gd_status gd_step_rk4_dt_max(const gd_model *m, double *dt_max_s, gd_error *err);

#endif
