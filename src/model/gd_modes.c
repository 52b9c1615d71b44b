/* gd_modes.c — natural frequencies and mode shapes of the linearised pair
 * (README, The model): mean mesh stiffness, clearance closed, no damping, so
 * M q'' + K q = 0 with K = K_supports + k_mean v v^T and M diagonal.
 *
 * K phi = w^2 M phi is a generalised symmetric-definite eigenproblem:
 * LAPACKE_dsygv (itype 1) solves it and returns M-orthonormal vectors, which
 * is what a hand-rolled Jacobi would have to redo. The paper's printed signs
 * make the rotational rows of K antisymmetric to their columns; that system
 * is checked with the general eigensolver dgeev on M^-1 K.
 *
 * Not done here: damped (complex) modes, or modes of the time-varying system.
 */
#include "geardyn/modes.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

static const double two_pi = 6.28318530717958647692;

gd_status gd_modes_compute(const gd_model *m, gd_modes *out, gd_error *err)
{
    assert(m != NULL && out != NULL);
    double A[GD_DOF * GD_DOF], B[GD_DOF * GD_DOF] = {0}, mass[GD_DOF], w[GD_DOF];
    gd_model_stiffness_matrix(m, false, A);
    gd_model_mass_diagonal(m, mass);
    for (int i = 0; i < GD_DOF; i++)
        B[i * GD_DOF + i] = mass[i];

    const lapack_int info =
        LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', GD_DOF, A, GD_DOF, B, GD_DOF, w);
    if (info != 0)
        return gd_error_set(err, GD_ERR_NUMERIC,
                            "modal analysis: LAPACKE_dsygv returned info = %d (masses "
                            "%g, %g kg, inertias %g, %g kg m^2, k_mean = %g N/m)",
                            (int)info, m->pinion.mass_kg, m->gear.mass_kg,
                            m->pinion.inertia_kg_m2, m->gear.inertia_kg_m2,
                            m->stiffness.mean_N_per_m);

    /* dsygv returns w ascending and the vectors as the columns of A,
     * normalised to Z^T B Z = I. The sign of an eigenvector is arbitrary;
     * making its largest component positive makes the output reproducible. */
    for (int j = 0; j < GD_DOF; j++) {
        int imax = 0;
        for (int i = 1; i < GD_DOF; i++)
            if (fabs(A[i * GD_DOF + j]) > fabs(A[imax * GD_DOF + j]))
                imax = i;
        const double sign = A[imax * GD_DOF + j] < 0.0 ? -1.0 : 1.0;
        for (int i = 0; i < GD_DOF; i++)
            out->shape[j][i] = sign * A[i * GD_DOF + j];
        out->omega2[j] = w[j];
        /* The rigid-body eigenvalue comes out as +-1e-7 s^-2 or so. */
        out->frequency_Hz[j] = sqrt(fmax(w[j], 0.0)) / two_pi;
    }
    return GD_OK;
}

gd_status gd_modes_printed_sign_min_eigenvalue(const gd_model *m, double *lambda_min,
                                               gd_error *err)
{
    assert(m != NULL && lambda_min != NULL);
    double A[GD_DOF * GD_DOF], mass[GD_DOF], wr[GD_DOF], wi[GD_DOF];
    double unused[1];
    gd_model_stiffness_matrix(m, true, A);
    gd_model_mass_diagonal(m, mass);
    for (int i = 0; i < GD_DOF; i++)
        for (int j = 0; j < GD_DOF; j++)
            A[i * GD_DOF + j] /= mass[i];

    const lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', GD_DOF, A, GD_DOF,
                                          wr, wi, unused, 1, unused, 1);
    if (info != 0)
        return gd_error_set(err, GD_ERR_NUMERIC,
                            "printed-sign eigenvalues: LAPACKE_dgeev returned info = %d",
                            (int)info);
    double lo = wr[0];
    for (int i = 1; i < GD_DOF; i++)
        lo = fmin(lo, wr[i]);
    *lambda_min = lo;
    return GD_OK;
}
