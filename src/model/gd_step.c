/* gd_step.c — the stability limit of classical RK4 on the resolved model
 * (gd_step.h): the eigenvalues of the damped first-order system, linearised
 * with frozen coefficients, and the boundary of RK4's stability region along
 * each eigenvalue's ray.
 *
 * A = [[0, I], [-M^-1 K, -M^-1 C]] with K = K_supports + k v v^T and
 * C = C_supports + c_m v v^T, exactly as gd_model_rhs applies them (the mesh
 * force F_n = k f(delta) + c_m delta' acts along v = d delta / dq; the
 * supports act on y and z of each body; nothing damps the rotations but the
 * mesh). The general eigensolver LAPACKE_dgeev gives its eigenvalues.
 *
 * What it deliberately does not do: choose the step (gd_model_resolve.c
 * combines this limit with the accuracy rule), or say anything about the
 * adaptive integrator, which controls its own step.
 */
#include "gd_step.h"

#include <assert.h>
#include <math.h>
#include <stdbool.h>
#include <string.h>

#include <lapacke.h>

/* glibc's <complex.h> defines CMPLX only for GCC >= 4.7, so clang (the
 * fuzz build) lacks it; both compilers have __builtin_complex. */
#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

/* |R(r u)|^2 along the ray of the unit direction u, as the real
 * polynomial sum_m c[m] r^m, m = 0..8: with a_k = u^k / k!, R(r u) =
 * sum_k a_k r^k and c[m] = sum_{j+k=m} Re(a_j conj(a_k)). Why: the scan
 * and bisection below ask |R| > 1 some 300 times a direction and 36
 * directions a case; cabs of the complex Horner form (a hypot, three
 * complex divisions) was a third of resolving a case, the polynomial is
 * eight products and sums. Its rounding moves the boundary by about 1e-14,
 * far inside the bisection's 1e-12. */
typedef struct {
    double c[9];
} ray_poly;

static ray_poly ray_poly_of(double complex u)
{
    static const double inv_fact[5] = {1.0, 1.0, 0.5, 1.0 / 6.0, 1.0 / 24.0};
    double complex a[5];
    double complex p = 1.0;
    for (int k = 0; k < 5; k++) {
        a[k] = p * inv_fact[k];
        p *= u;
    }
    ray_poly q = {{0.0}};
    for (int j = 0; j < 5; j++)
        for (int k = 0; k < 5; k++)
            q.c[j + k] += creal(a[j] * conj(a[k]));
    return q;
}

static bool ray_outside(const ray_poly *q, double r)
{
    double s = q->c[8];
    for (int m = 7; m >= 0; m--)
        s = s * r + q->c[m];
    return s > 1.0;
}

double gd_step_rk4_boundary(double complex d)
{
    assert(cabs(d) > 0.0);
    /* A direction right of the imaginary axis can only come from round-off
     * (K and C are positive semi-definite): take it on the axis. */
    double re = creal(d), im = cimag(d);
    if (re > 0.0)
        re = 0.0;
    const double n = hypot(re, im);
    if (n == 0.0)
        return 2.0 * sqrt(2.0);   /* a round-off eigenvalue +eps: the imaginary axis */
    const ray_poly q = ray_poly_of(CMPLX(re / n, im / n));
    /* Scan outward for the first point outside, then bisect. The scan starts
     * at 0.01: close to the origin |R| is 1 - O(r^6) on the imaginary axis,
     * which round-off could not tell from 1. Every ray of the closed left
     * half-plane leaves the region before r = 3. */
    const double h = 0.01;
    double lo = h, hi = 0.0;
    for (double r = h; r <= 4.0; r += h) {
        if (ray_outside(&q, r)) {
            hi = r;
            break;
        }
        lo = r;
    }
    if (!(hi > 0.0))
        return lo;   /* not reached: no ray of the left half-plane stays inside to 4 */
    for (int i = 0; i < 60 && hi - lo > 1e-12 * hi; i++) {
        const double mid = 0.5 * (lo + hi);
        if (ray_outside(&q, mid))
            hi = mid;
        else
            lo = mid;
    }
    return lo;
}

gd_status gd_step_eigenvalues(const gd_model *m, double k_N_per_m, double c_N_s_per_m,
                              double complex lambda[GD_STATE_DIM], gd_error *err)
{
    assert(m != NULL && lambda != NULL);
    enum { N = GD_STATE_DIM, D = GD_DOF };
    double v[D], mass[D], A[N * N] = {0};
    gd_model_mesh_direction(m, v);
    gd_model_mass_diagonal(m, mass);
    const double ks[D] = {m->pinion.k_y_N_per_m, m->pinion.k_z_N_per_m, 0.0,
                          m->gear.k_y_N_per_m, m->gear.k_z_N_per_m, 0.0};
    const double cs[D] = {m->pinion.c_y_N_s_per_m, m->pinion.c_z_N_s_per_m, 0.0,
                          m->gear.c_y_N_s_per_m, m->gear.c_z_N_s_per_m, 0.0};
    for (int i = 0; i < D; i++) {
        A[i * N + D + i] = 1.0;
        for (int j = 0; j < D; j++) {
            const double K = k_N_per_m * v[i] * v[j] + (i == j ? ks[i] : 0.0);
            const double C = c_N_s_per_m * v[i] * v[j] + (i == j ? cs[i] : 0.0);
            A[(D + i) * N + j] = -K / mass[i];
            A[(D + i) * N + D + j] = -C / mass[i];
        }
    }
    /* A stiffness or damping near the double range overflows A; LAPACK
     * would print its own complaint and fail. Not finite in, not finite
     * out: gd_step_rk4_dt_max refuses the case by its key. */
    for (int i = 0; i < N * N; i++)
        if (!isfinite(A[i])) {
            for (int j = 0; j < N; j++)
                lambda[j] = CMPLX(NAN, NAN);
            return GD_OK;
        }
    double wr[N], wi[N], unused[1];
    const lapack_int info =
        LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', N, A, N, wr, wi, unused, 1, unused, 1);
    if (info != 0)
        return gd_error_set(err, GD_ERR_NUMERIC,
                            "RK4 stability: LAPACKE_dgeev returned info = %d (k = %g N/m, "
                            "c_m = %g N s/m)", (int)info, k_N_per_m, c_N_s_per_m);
    for (int i = 0; i < N; i++)
        lambda[i] = CMPLX(wr[i], wi[i]);
    return GD_OK;
}

gd_status gd_step_rk4_dt_max(const gd_model *m, double *dt_max_s, gd_error *err)
{
    assert(m != NULL && dt_max_s != NULL);
    /* The mesh at both ends of its stiffness range, and the open clearance
     * (damped by the mesh only with damping_in_backlash). */
    const double k[3] = {m->stiffness.max_N_per_m, m->stiffness.min_N_per_m, 0.0};
    const double c[3] = {m->c_m_N_s_per_m, m->c_m_N_s_per_m,
                         m->damping_in_backlash ? m->c_m_N_s_per_m : 0.0};
    const int states = m->backlash_half_m > 0.0 ? 3 : 2;
    double complex lambda[3][GD_STATE_DIM];
    double scale = 0.0;
    for (int s = 0; s < states; s++) {
        gd_status st = gd_step_eigenvalues(m, k[s], c[s], lambda[s], err);
        if (st != GD_OK)
            return st;
        for (int i = 0; i < GD_STATE_DIM; i++) {
            /* fmax would pass over a NaN: each modulus is checked itself. */
            const double a = cabs(lambda[s][i]);
            scale = isfinite(a) ? fmax(scale, a) : INFINITY;
        }
    }
    if (!(scale > 0.0) || !isfinite(scale)) {
        /* Only a stiffness or damping near the double range gets here (a
         * table of k up to 1e308, say): bad input, named by its key. */
        gd_status st = gd_error_set(err, GD_ERR_INPUT,
                                    "RK4 stability: the eigenvalues of the linearised pair are "
                                    "not finite (k up to %g N/m, c_m = %g N s/m): the stiffness "
                                    "or damping is beyond any gear pair's",
                                    m->stiffness.max_N_per_m, m->c_m_N_s_per_m);
        gd_error_set_key(err, m->stiffness.model == GD_STIFFNESS_TABLE
                                  ? "stiffness.table_file"
                                  : "stiffness.mean_N_per_m");
        return st;
    }
    double dt = INFINITY;
    for (int s = 0; s < states; s++)
        for (int i = 0; i < GD_STATE_DIM; i++) {
            const double a = cabs(lambda[s][i]);
            if (a < 1e-6 * scale)
                continue;
            dt = fmin(dt, gd_step_rk4_boundary(lambda[s][i]) / a);
        }
    *dt_max_s = dt;
    return GD_OK;
}
