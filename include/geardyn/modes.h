/* geardyn/modes.h — natural frequencies and mass-normalised mode shapes of the
 * linearised pair (mean stiffness, backlash closed): the generalised
 * symmetric eigenproblem K phi = w^2 M phi (LAPACKE dsygv); README.md, "The model", Modes.
 */
#ifndef GEARDYN_MODES_H
#define GEARDYN_MODES_H

#include "geardyn/export.h"
#include "geardyn/model.h"
#include "geardyn/status.h"

typedef struct {
    double frequency_Hz[GD_DOF];         /* ascending; a rigid-body mode is 0 */
    double omega2[GD_DOF];               /* eigenvalues w^2, s^-2 (may be tiny negative from round-off) */
    double shape[GD_DOF][GD_DOF];        /* shape[i] = mode i, phi^T M phi = 1 */
} gd_modes;

/* Needs the mass and stiffness fields of m (not natural_frequencies_Hz).
 * Fills caller storage *out (nothing allocated); GD_ERR_NUMERIC when LAPACK
 * fails (a mass that is not positive definite). */
GD_API gd_status gd_modes_compute(const gd_model *m, gd_modes *out, gd_error *err);

/* The smallest real eigenvalue of M^-1 K with the paper's printed rotational
 * signs (non-symmetric, LAPACKE dgeev) into *lambda_min, s^-2: negative
 * means unstable. GD_ERR_NUMERIC when LAPACK fails. */
GD_API gd_status gd_modes_printed_sign_min_eigenvalue(const gd_model *m, double *lambda_min,
                                                      gd_error *err);

#endif
