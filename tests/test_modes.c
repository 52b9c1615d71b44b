/* test_modes.c — the linearised modes (gd_modes.c) of the paper's pair
 * against closed forms (stated at each test) and against an independent root search
 * of det(K - lambda M) by bisection, which uses no LAPACK. */
#include "gd_test.h"

#include <math.h>
#include <string.h>

#include "geardyn/model.h"
#include "geardyn/modes.h"
#include "paper_case.h"

static const double betas[3] = {10.0, 18.0, 25.0};
static const double two_pi = 6.28318530717958647692;

static void resolve_ok(const gd_case_spec *s, gd_model *m, gd_modes *md)
{
    gd_error e = {0};
    gd_status st = gd_model_resolve(s, m, &e);
    if (st == GD_OK)
        st = gd_modes_compute(m, md, &e);
    if (st != GD_OK)
        print_error("resolve/modes: %s\n", e.message);
    assert_int_equal(st, GD_OK);
}

/* det(K - lambda M) by Gaussian elimination with partial pivoting: a second,
 * LAPACK-free way to locate eigenvalues (only its sign is used). */
static double det_shifted(const double K[36], const double mass[6], double lambda)
{
    double A[36];
    memcpy(A, K, sizeof A);
    for (int i = 0; i < 6; i++)
        A[i * 6 + i] -= lambda * mass[i];
    double det = 1.0;
    for (int c = 0; c < 6; c++) {
        int p = c;
        for (int r = c + 1; r < 6; r++)
            if (fabs(A[r * 6 + c]) > fabs(A[p * 6 + c]))
                p = r;
        if (A[p * 6 + c] == 0.0)
            return 0.0;
        if (p != c) {
            for (int j = 0; j < 6; j++) {
                const double t = A[c * 6 + j];
                A[c * 6 + j] = A[p * 6 + j];
                A[p * 6 + j] = t;
            }
            det = -det;
        }
        det *= A[c * 6 + c];
        for (int r = c + 1; r < 6; r++) {
            const double f = A[r * 6 + c] / A[c * 6 + c];
            for (int j = c; j < 6; j++)
                A[r * 6 + j] -= f * A[c * 6 + j];
        }
    }
    return det;
}

static bool has_frequency(const gd_modes *md, double f, double rtol)
{
    for (int i = 0; i < GD_DOF; i++)
        if (fabs(md->frequency_Hz[i] - f) <= rtol * f)
            return true;
    return false;
}

/* A gear (pinion) translation perpendicular to the mesh
 * direction (sin b, -cos b) in the y-z plane leaves delta unchanged, so with
 * k_y = k_z sqrt(k/m)/2pi is a natural frequency at every helix angle and in
 * either projection: 801.26 and 1794.22 Hz (printed to 0.01 Hz, ~6e-6). The
 * eigensolver's error is ~eps ||K|| / min(M) / w^2 < 1e-12; 1e-10 is asked. */
static void test_exact_frequencies(void **state)
{
    (void)state;
    for (int v = 0; v < 4; v++) {
        gd_case_spec s;
        paper_case(&s, betas[v % 3]);
        if (v == 3)
            s.projection = GD_PROJECTION_LINE_OF_ACTION;
        gd_model m;
        gd_modes md;
        resolve_ok(&s, &m, &md);
        assert_true(has_frequency(&md, 801.26, 1e-5));
        assert_true(has_frequency(&md, 1794.22, 1e-5));
        assert_true(has_frequency(&md, sqrt(8.8e8 / 34.72) / two_pi, 1e-10));
        assert_true(has_frequency(&md, sqrt(7.6e8 / 5.98) / two_pi, 1e-10));
        /* ascending, and what the model stores */
        for (int i = 0; i < GD_DOF; i++) {
            if (i > 0)
                assert_true(md.frequency_Hz[i] >= md.frequency_Hz[i - 1]);
            gd_assert_rel(m.natural_frequencies_Hz[i], md.frequency_Hz[i], 0.0);
        }
        gd_model_fini(&m);
    }
}

/* One rigid-body mode: frequency 0 (|w^2| ~ eps ||K||/min M ~ 1e-7 s^-2,
 * i.e. < 1e-4 Hz) with R_p th_p = R_g th_g and no translation. */
static void test_rigid_body_mode(void **state)
{
    (void)state;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        gd_model m;
        gd_modes md;
        resolve_ok(&s, &m, &md);
        assert_true(md.frequency_Hz[0] < 1e-3);
        assert_true(md.frequency_Hz[1] > 100.0); /* only one */
        const double *phi = md.shape[0];
        const double Rp = m.pinion.mesh_radius_m, Rg = m.gear.mesh_radius_m;
        const double size = Rp * fabs(phi[GD_Q_THP]);
        gd_assert_rel(Rg * phi[GD_Q_THG], Rp * phi[GD_Q_THP], 1e-10);
        for (int i = 0; i < GD_DOF; i++)
            if (i != GD_Q_THP && i != GD_Q_THG)
                gd_assert_abs(phi[i], 0.0, 1e-10 * size);
        gd_model_fini(&m);
    }
}

/* Phi^T M Phi = I and Phi^T K Phi = diag(w^2) (to 1e-10 of max w^2: the
 * eigensolver's backward error is ~1e-15 ||K||), and the sign convention. */
static void test_orthonormal(void **state)
{
    (void)state;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        gd_model m;
        gd_modes md;
        resolve_ok(&s, &m, &md);
        double K[36], mass[6];
        gd_model_stiffness_matrix(&m, false, K);
        gd_model_mass_diagonal(&m, mass);
        const double wmax = md.omega2[GD_DOF - 1];
        for (int a = 0; a < GD_DOF; a++) {
            for (int b = 0; b < GD_DOF; b++) {
                double mm = 0.0, kk = 0.0;
                for (int i = 0; i < GD_DOF; i++) {
                    mm += md.shape[a][i] * mass[i] * md.shape[b][i];
                    for (int j = 0; j < GD_DOF; j++)
                        kk += md.shape[a][i] * K[i * 6 + j] * md.shape[b][j];
                }
                gd_assert_abs(mm, a == b ? 1.0 : 0.0, 1e-10);
                gd_assert_abs(kk, a == b ? md.omega2[a] : 0.0, 1e-10 * wmax);
            }
            gd_assert_rel(md.frequency_Hz[a], sqrt(fmax(md.omega2[a], 0.0)) / two_pi, 1e-15);
            /* the largest-magnitude component is positive */
            int imax = 0;
            for (int i = 1; i < GD_DOF; i++)
                if (fabs(md.shape[a][i]) > fabs(md.shape[a][imax]))
                    imax = i;
            assert_true(md.shape[a][imax] > 0.0);
        }
        gd_model_fini(&m);
    }
}

/* Every nonzero eigenvalue w^2 brackets a sign change of det(K - l M) within
 * 1e-8 relative: the bisection-free form of "a second method agrees". The
 * determinant's own error (backward stable elimination, ~1e-16 ||K|| over
 * the smallest mass 0.01 kg, i.e. 1e-5 s^-2) is far below 1e-8 w^2 >= 0.2 s^-2. */
static void test_against_determinant(void **state)
{
    (void)state;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        gd_model m;
        gd_modes md;
        resolve_ok(&s, &m, &md);
        double K[36], mass[6];
        gd_model_stiffness_matrix(&m, false, K);
        gd_model_mass_diagonal(&m, mass);
        for (int i = 1; i < GD_DOF; i++) {
            const double w2 = md.omega2[i];
            const double lo = det_shifted(K, mass, w2 * (1.0 - 1e-8));
            const double hi = det_shifted(K, mass, w2 * (1.0 + 1e-8));
            assert_true(lo * hi < 0.0);
        }
        gd_model_fini(&m);
    }
}

/* The pure-torsion estimate w_t^2 = k_mean cos^2 b / m_e is the Rayleigh
 * quotient of the torsional shape x = (0, 0, R_p/I_p, 0, 0, -R_g/I_g), which is
 * M-orthogonal to the rigid-body mode. It is NOT within 20 % of a mode for
 * the paper's pair: the supports (7.6e8, 8.8e8 N/m) are as stiff as the
 * mesh (4.9e8) and the pinion's mass (5.98 kg) is of the order of m_e
 * (2.56 kg), so torsion couples with the pinion's translation along the mesh
 * normal and splits into two modes on either side (1381 and 2863 Hz at 18
 * deg around 2095 Hz, -34 % / +37 %). What holds and is tested:
 *  - the modal expansion of x reproduces the Rayleigh quotient exactly
 *    (sum c_j^2 w_j^2 / sum c_j^2 with c_j = phi_j^T M x), to 1e-10;
 *  - w_t lies strictly between the two torsion-dominated modes;
 *  - with the supports made 1e4 times stiffer the translations freeze and a
 *    mode tends to w_t (frequency error ~ k_mean/k_support ~ 1e-4; 1e-3 asked). */
static void test_torsion_estimate(void **state)
{
    (void)state;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        gd_model m;
        gd_modes md;
        resolve_ok(&s, &m, &md);
        const double cb = cos(m.helix_angle_rad);
        const double wt2 = m.stiffness.mean_N_per_m * cb * cb / m.equivalent_mass_kg;
        const double ft = sqrt(wt2) / two_pi;
        double x[GD_DOF] = {0}, mass[GD_DOF];
        x[GD_Q_THP] = m.pinion.mesh_radius_m / m.pinion.inertia_kg_m2;
        x[GD_Q_THG] = -m.gear.mesh_radius_m / m.gear.inertia_kg_m2;
        gd_model_mass_diagonal(&m, mass);
        double num = 0.0, den = 0.0, c[GD_DOF];
        for (int j = 0; j < GD_DOF; j++) {
            c[j] = 0.0;
            for (int i = 0; i < GD_DOF; i++)
                c[j] += md.shape[j][i] * mass[i] * x[i];
            num += c[j] * c[j] * md.omega2[j];
            den += c[j] * c[j];
        }
        gd_assert_rel(num / den, wt2, 1e-10);
        /* The rigid-body mode and the two exact (untwisted) modes have no
         * torsion in them; of those that have, none is within 20 %. (At 10
         * deg the untwisted 1794 Hz pinion mode happens to lie 17 % below
         * w_t: a coincidence, not the torsional mode.) */
        gd_assert_abs(c[0], 0.0, 1e-10 * sqrt(den));
        for (int j = 1; j < GD_DOF; j++) {
            const bool twisted = c[j] * c[j] > 1e-6 * den;
            const bool exact = fabs(md.frequency_Hz[j] - 801.26) < 0.01 ||
                               fabs(md.frequency_Hz[j] - 1794.22) < 0.01;
            assert_true(twisted != exact);
            if (twisted)
                assert_true(fabs(md.frequency_Hz[j] - ft) > 0.2 * ft);
        }
        assert_true(md.frequency_Hz[3] < ft && ft < md.frequency_Hz[5]);
        gd_model_fini(&m);

        s.pinion.support_k_y_N_per_m *= 1e4;
        s.pinion.support_k_z_N_per_m *= 1e4;
        s.gear.support_k_y_N_per_m *= 1e4;
        s.gear.support_k_z_N_per_m *= 1e4;
        resolve_ok(&s, &m, &md);
        assert_true(has_frequency(&md, ft, 1e-3));
        gd_model_fini(&m);
    }
}

/* The paper's printed signs (README, Where the paper is wrong, and what
 * geardyn does, point 1): M^-1 K has a negative eigenvalue,
 * about -1.2e8 s^-2 at 18 deg (two digits: within 0.05e8). dgeev's value is
 * checked against a bisection root of det(K_printed - l M) on l < 0 (the
 * most negative sign change on a fine geometric scan of [-1e10, -1e5]); the
 * nonsymmetric eigenvalue's condition number is modest for a 6x6 with a mass
 * ratio of 3000, so 1e-8 covers dgeev's error eps ||A|| cond. */
static void test_printed_signs_unstable(void **state)
{
    (void)state;
    for (int ib = 0; ib < 3; ib++) {
        gd_case_spec s;
        paper_case(&s, betas[ib]);
        gd_model m;
        gd_modes md;
        resolve_ok(&s, &m, &md);
        double lambda = 0.0;
        gd_error e = {0};
        assert_int_equal(gd_modes_printed_sign_min_eigenvalue(&m, &lambda, &e), GD_OK);
        assert_true(lambda < 0.0);
        if (betas[ib] == 18.0)
            gd_assert_abs(lambda, -1.2e8, 0.05e8);

        double P[36], mass[6];
        gd_model_stiffness_matrix(&m, true, P);
        gd_model_mass_diagonal(&m, mass);
        const int n = 4000;
        double a = -1e10, fa = det_shifted(P, mass, a), b = a;
        bool found = false;
        for (int i = 1; i <= n && !found; i++) {
            b = -1e10 * pow(1e-5, (double)i / n);
            const double fb = det_shifted(P, mass, b);
            if (fa * fb < 0.0)
                found = true;
            else
                a = b, fa = fb;
        }
        assert_true(found);
        for (int it = 0; it < 200 && (b - a) > 1e-15 * fabs(a); it++) {
            const double c = 0.5 * (a + b), fc = det_shifted(P, mass, c);
            if (fa * fc <= 0.0)
                b = c;
            else
                a = c, fa = fc;
        }
        gd_assert_rel(lambda, 0.5 * (a + b), 1e-8);

        /* the energy-consistent system has no negative eigenvalue beyond
         * round-off of the rigid-body mode */
        assert_true(md.omega2[0] > -1e-6 * md.omega2[GD_DOF - 1]);
        gd_model_fini(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_frequencies),
        cmocka_unit_test(test_rigid_body_mode),
        cmocka_unit_test(test_orthonormal),
        cmocka_unit_test(test_against_determinant),
        cmocka_unit_test(test_torsion_estimate),
        cmocka_unit_test(test_printed_signs_unstable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
