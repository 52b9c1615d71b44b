/* gd_rating_kv.c — the load factors of ISO 6336-1:2006/2019 that the
 * ratings of parts 2 and 3 share: the dynamic factor K_v by method B, the
 * transverse load factors K_Halpha, K_Falpha (method B) and the face load
 * factors K_Hbeta (from an effective misalignment) and K_Fbeta.
 *
 * K_v, method B (ISO 6336-1 §6.5), with N = n_1 / n_E1 the resonance ratio:
 *   B_p = c' f_pb,eff / (K_A F_t / b), B_f = c' f_falpha,eff / (K_A F_t / b),
 *   B_k = |1 - c' C_a / (K_A F_t / b)|
 *   N_S = 0.5 + 0.35 sqrt(K_A F_t / b / 100) below 100 N/mm, else 0.85
 *   N <= N_S (subcritical):     K_v = N (C_v1 B_p + C_v2 B_f + C_v3 B_k) + 1
 *   N_S < N <= 1.15 (main):      K_v = C_v1 B_p + C_v2 B_f + C_v4 B_k + 1
 *   1.15 < N < 1.5:              linear between K_v(1.15) and K_v(1.5)
 *   N >= 1.5 (supercritical):   K_v = C_v5 B_p + C_v6 B_f + C_v7
 *   C_v1..C_v7 of eps_gamma: ISO 6336-1 Table 8.
 *
 * K_Halpha = K_Falpha (§8.3.4):
 *   eps_gamma <= 2: eps_gamma / 2 (0.9 + 0.4 c_gamma_alpha (f_pb - y_alpha) / (F_tH / b))
 *   eps_gamma >  2: 0.9 + 0.4 sqrt(2 (eps_gamma - 1) / eps_gamma) c_gamma_alpha
 *                   (f_pb - y_alpha) / (F_tH / b)
 *   bounded below by 1 and above by eps_gamma / (eps_alpha Z_eps^2) (H) and
 *   eps_gamma / (0.25 eps_alpha + 0.75) (F).
 *
 * K_Hbeta (§7.6): 1 + c_gamma_beta F_beta_y / (2 F_m / b) while that is
 * <= 2, else sqrt(2 c_gamma_beta F_beta_y / (F_m / b)).
 * K_Fbeta = K_Hbeta^N_F, N_F = (b/h)^2 / (1 + b/h + (b/h)^2), b/h >= 3.
 *
 * Not here: the reduced mass, deviations and running-in (gd_rating.c);
 * methods A and C of any factor.
 */
#include "gd_rating_impl.h"

#include <math.h>

/* C_v1 .. C_v7 of ISO 6336-1 Table 8 (index 1..7). */
static void cv_table(double eg, double cv[8])
{
    cv[1] = 0.32;
    cv[5] = 0.47;
    if (eg <= 2.0) {
        cv[2] = 0.34;
        cv[3] = 0.23;
        cv[4] = 0.90;
        cv[6] = 0.47;
    } else {
        cv[2] = 0.57 / (eg - 0.3);
        cv[3] = 0.096 / (eg - 1.56);
        cv[4] = (0.57 - 0.05 * eg) / (eg - 1.44);
        cv[6] = 0.12 / (eg - 1.74);
    }
    if (eg <= 1.5)
        cv[7] = 0.75;
    else if (eg <= 2.5)
        cv[7] = 0.125 * sin(GD_RATING_PI * (eg - 2.0)) + 0.875;
    else
        cv[7] = 1.0;
}

double gd_rating_kv_from_range(const gd_rating_kv_in *k)
{
    double cv[8];
    cv_table(k->eps_gamma, cv);
    const double w = k->line_load_N_per_mm;
    const double Bp = k->c_prime * k->f_pb_eff_um / w;
    const double Bf = k->c_prime * k->f_falpha_eff_um / w;
    const double Bk = fabs(1.0 - k->c_prime * k->C_a_um / w);
    const double NS = w < 100.0 ? 0.5 + 0.35 * sqrt(w / 100.0) : 0.85;
    const double N = k->resonance_ratio;
    const double main = cv[1] * Bp + cv[2] * Bf + cv[4] * Bk + 1.0;
    const double super = cv[5] * Bp + cv[6] * Bf + cv[7];
    if (N <= NS)
        return N * (cv[1] * Bp + cv[2] * Bf + cv[3] * Bk) + 1.0;
    if (N <= 1.15)
        return main;
    if (N < 1.5)
        return super + (main - super) * (1.5 - N) / 0.35;
    return super;
}

void gd_rating_transverse_factors(double eps_alpha, double eps_gamma, double Z_eps,
                                  double c_gamma_alpha, double f_pb_minus_y_alpha_um,
                                  double F_tH_per_b, double *K_Halpha, double *K_Falpha)
{
    const double q = 0.4 * c_gamma_alpha * f_pb_minus_y_alpha_um / F_tH_per_b;
    double k = eps_gamma <= 2.0 ? eps_gamma / 2.0 * (0.9 + q)
                                : 0.9 + sqrt(2.0 * (eps_gamma - 1.0) / eps_gamma) * q;
    const double h_max = eps_gamma / (eps_alpha * Z_eps * Z_eps);
    const double f_max = eps_gamma / (0.25 * eps_alpha + 0.75);
    double kh = k > h_max ? h_max : k, kf = k > f_max ? f_max : k;
    *K_Halpha = kh < 1.0 ? 1.0 : kh;
    *K_Falpha = kf < 1.0 ? 1.0 : kf;
}

double gd_rating_face_factor(double F_beta_y_um, double c_gamma_beta, double F_m_per_b)
{
    const double k = 1.0 + c_gamma_beta * F_beta_y_um / (2.0 * F_m_per_b);
    return k <= 2.0 ? k : sqrt(2.0 * c_gamma_beta * F_beta_y_um / F_m_per_b);
}

double gd_rating_face_factor_root(double K_Hbeta, double b_over_h)
{
    const double r = b_over_h < 3.0 ? 3.0 : b_over_h;
    const double N_F = r * r / (1.0 + r + r * r);
    return pow(K_Hbeta, N_F);
}
