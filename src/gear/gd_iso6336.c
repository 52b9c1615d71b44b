/* gd_iso6336.c — single-pair and mesh stiffness of a spur or helical pair
 * after ISO 6336-1:2006 §9 (method B), as checked against ISO/TR 6336-30
 * Example 1.
 *
 * The formulas:
 *
 *   q'    = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2 + C7 x2/z_n2
 *           + C8 x1^2 + C9 x2^2                                 [mm um / N]
 *   C1..C9 = 0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193,
 *            -0.24188, 0.00529, 0.00182                      (ISO 6336-1 Table 9)
 *   c'_th = 1 / q'                                              [N / (mm um)]
 *   C_B   = [1 + 0.5 (1.2 - h_fP/m_n)] [1 - 0.02 (20 deg - alpha_Pn)]  basic rack factor
 *           (h_fP/m_n = 1.25, alpha_Pn = 20 deg: 0.975; 1.4: 0.9)
 *   c'    = c'_th C_M C_R C_B cos(beta)        C_M = 0.8 solid discs, C_R = 1 solid blanks
 *   c_gamma_alpha = c' (0.75 eps_alpha + 0.25),  c_gamma_beta = 0.85 c_gamma_alpha
 *   mesh stiffness [N/m] = c_gamma_alpha [N/(mm um)] * b [mm] * 1e6
 *
 * Low-load correction (ISO 6336-1 §9.3):
 * for F_t K_A / b < 100 N/mm, c' is multiplied by ((F_t K_A / b) / 100)^0.25.
 * It applies before c_gamma, so the mesh stiffness carries it too.
 *
 * Not done here: the validity range (x1 >= x2, -0.5 <= x1 + x2 <= 2) is
 * not enforced; C_R for webbed blanks is the caller's. Pure function.
 */
#include "geardyn/stiffness.h"

#include <assert.h>
#include <math.h>

#define PI 3.14159265358979323846

/* 100 N/mm in N/m: the load per width above which c' is not corrected. */
#define LOW_LOAD_LIMIT_N_PER_M 1.0e5

void gd_iso6336_compute(const gd_iso6336_input *in, gd_iso6336_result *out)
{
    assert(in != NULL && out != NULL);
    static const double C[9] = {0.04723,  0.15551,  0.25791, -0.00635, -0.11654,
                                -0.00193, -0.24188, 0.00529, 0.00182};
    const double zn1 = in->virtual_teeth_1, zn2 = in->virtual_teeth_2;
    const double x1 = in->profile_shift_1, x2 = in->profile_shift_2;

    gd_iso6336_result r = {0};
    r.q_prime_mm_um_per_N = C[0] + C[1] / zn1 + C[2] / zn2 + C[3] * x1 + C[4] * x1 / zn1 +
                            C[5] * x2 + C[6] * x2 / zn2 + C[7] * x1 * x1 + C[8] * x2 * x2;
    r.c_th_N_per_mm_um = 1.0 / r.q_prime_mm_um_per_N;

    const double alpha_pn_deg = in->pressure_angle_rad * 180.0 / PI;
    r.c_B = (1.0 + 0.5 * (1.2 - in->dedendum_coeff)) * (1.0 - 0.02 * (20.0 - alpha_pn_deg));

    double c_prime =
        r.c_th_N_per_mm_um * in->c_m * in->c_r * r.c_B * cos(in->helix_angle_rad);
    const double w = in->load_per_width_N_per_m;
    if (w > 0.0 && w < LOW_LOAD_LIMIT_N_PER_M)
        c_prime *= pow(w / LOW_LOAD_LIMIT_N_PER_M, 0.25);
    r.c_prime_N_per_mm_um = c_prime;

    r.c_gamma_alpha_N_per_mm_um = c_prime * (0.75 * in->transverse_contact_ratio + 0.25);
    r.c_gamma_beta_N_per_mm_um = 0.85 * r.c_gamma_alpha_N_per_mm_um;
    /* N/(mm um) * mm = N/um = 1e6 N/m; b in m is 1e3 b in mm. */
    r.mesh_stiffness_N_per_m = r.c_gamma_alpha_N_per_mm_um * (in->face_width_m * 1e3) * 1e6;
    *out = r;
}
