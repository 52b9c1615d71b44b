/* gd_rating_iso6336_2.c — the pitting factors of ISO 6336-2:2006/2019
 * (method B) that depend on the material and the lubricant, and the
 * ISO 6336-5 limit stresses.
 *
 *   Z_NT  life factor, Table 2, interpolated linearly in log N_L and log Z_NT
 *         between its points (the 0.85 line at N_L = 1e10 and beyond, as
 *         ISO/TR 6336-30 Example 1 uses it):
 *           case hardened (no pitting permitted): 1e5 1.6, 5e7 1.0, 1e10 0.85
 *           nitrided:                            1e5 1.3, 2e6 1.0, 1e10 0.85
 *   Z_X   size factor, Table 3: case hardened 1 up to m_n 10 mm, then
 *         1.05 - 0.005 m_n, at least 0.9; nitrided 1 up to 7.5 mm, then
 *         1.08 - 0.011 m_n, at least 0.75
 *   Z_L = C_ZL + 4 (1 - C_ZL) / (1.2 + 134 / nu_40)^2
 *   Z_v = C_Zv + 2 (1 - C_Zv) / sqrt(0.8 + 32 / v),    C_Zv = C_ZL + 0.02
 *         C_ZL = 0.83 below sigma_H,lim 850 MPa, 0.91 above 1200 MPa,
 *         sigma_H,lim / 4375 + 0.6357 between
 *   Z_R = (3 / R_z10)^C_ZR,  R_z10 = R_z (10 / rho_red)^(1/3)  [um, mm]
 *         C_ZR = 0.15 below 1000 MPa, 0.08 above 1200 MPa,
 *         0.32 - 0.0002 sigma_H,lim between
 *
 * ISO 6336-5:2016 limit stresses (its sigma_H,lim and sigma_F,lim figures
 * for case-hardened wrought steel and for nitrided nitriding steel),
 * written as the figures' lines sigma = A HV + B. Both lines are flat over their
 * hardness range (A = 0), so the hardness only has to lie in it:
 *   case hardened, HV 600..800: sigma_H,lim ML 1300, MQ 1500, ME 1650;
 *                               sigma_F,lim ML 312, MQ 425, ME 525 MPa
 *   nitrided, HV 650..900:      sigma_H,lim ML 1125, MQ 1250, ME 1450;
 *                               sigma_F,lim ML 270, MQ 420, ME 468 MPa
 *
 * Not here: through-hardened, cast and other materials (give
 * sigma_H_lim_MPa and sigma_F_lim_MPa; the curves stay the class's); the
 * work hardening factor Z_W of a soft gear against a hard pinion (both
 * gears are of one material, so Z_W = 1).
 */
#include "gd_rating_impl.h"

#include <math.h>

/* Log-log interpolation through the points (n[i], z[i]), flat outside. */
static double loglog(const double *n, const double *z, int count, double N_L)
{
    if (N_L <= n[0])
        return z[0];
    for (int i = 1; i < count; i++)
        if (N_L <= n[i]) {
            const double t = log(N_L / n[i - 1]) / log(n[i] / n[i - 1]);
            return exp(log(z[i - 1]) + t * log(z[i] / z[i - 1]));
        }
    return z[count - 1];
}

double gd_rating_Z_NT(gd_rating_material mat, double N_L)
{
    static const double n_eh[] = {1e5, 5e7, 1e10}, z_eh[] = {1.6, 1.0, 0.85};
    static const double n_nt[] = {1e5, 2e6, 1e10}, z_nt[] = {1.3, 1.0, 0.85};
    return mat == GD_RATING_NITRIDED ? loglog(n_nt, z_nt, 3, N_L) : loglog(n_eh, z_eh, 3, N_L);
}

double gd_rating_Z_X(gd_rating_material mat, double m)
{
    if (mat == GD_RATING_NITRIDED)
        return m <= 7.5 ? 1.0 : m >= 30.0 ? 0.75 : 1.08 - 0.011 * m;
    return m <= 10.0 ? 1.0 : m >= 30.0 ? 0.9 : 1.05 - 0.005 * m;
}

static double c_ZL(double s)
{
    return s < 850.0 ? 0.83 : s > 1200.0 ? 0.91 : s / 4375.0 + 0.6357;
}

void gd_rating_lubrication(double sigma_H_lim, double nu_40, double v, double *Z_L,
                           double *Z_v)
{
    const double cl = c_ZL(sigma_H_lim), cv = cl + 0.02;
    const double a = 1.2 + 134.0 / nu_40;
    *Z_L = cl + 4.0 * (1.0 - cl) / (a * a);
    *Z_v = cv + 2.0 * (1.0 - cv) / sqrt(0.8 + 32.0 / v);
}

double gd_rating_Z_R(double s, double Rz_um, double rho_red_mm)
{
    const double c = s < 1000.0 ? 0.15 : s > 1200.0 ? 0.08 : 0.32 - 0.0002 * s;
    const double Rz10 = Rz_um * cbrt(10.0 / rho_red_mm);
    return pow(3.0 / Rz10, c);
}

gd_status gd_rating_material_limits(gd_rating_material mat, gd_rating_quality q, double hv,
                                    double *sigma_H_lim_MPa, double *sigma_F_lim_MPa,
                                    gd_error *err)
{
    /* [material][quality ML, MQ, ME]: the B of sigma = A HV + B, A = 0. */
    static const double H[2][3] = {{1300.0, 1500.0, 1650.0}, {1125.0, 1250.0, 1450.0}};
    static const double F[2][3] = {{312.0, 425.0, 525.0}, {270.0, 420.0, 468.0}};
    static const double lo[2] = {600.0, 650.0}, hi[2] = {800.0, 900.0};
    const int m = mat == GD_RATING_NITRIDED ? 1 : 0;
    const int k = q == GD_RATING_ML ? 0 : q == GD_RATING_MQ ? 1 : 2;
    if (!(hv >= lo[m] && hv <= hi[m])) {
        gd_error_set(err, GD_ERR_INPUT,
                     "hardness_HV = %g: the ISO 6336-5 %s lines cover HV %g to %g", hv,
                     m ? "nitrided" : "case-hardened", lo[m], hi[m]);
        gd_error_set_key(err, "rating.hardness_HV");
        return GD_ERR_INPUT;
    }
    *sigma_H_lim_MPa = H[m][k];   /* A = 0: the line is flat over [lo, hi] */
    *sigma_F_lim_MPa = F[m][k];
    return GD_OK;
}
