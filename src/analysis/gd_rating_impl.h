/* gd_rating_impl.h — NOT a public header: the pieces of the ISO 6336
 * rating that gd_rating.c assembles (gd_rating_kv.c: ISO 6336-1 load
 * factors; gd_rating_iso6336_2.c: pitting; gd_rating_iso6336_3.c: bending).
 * Nothing outside those files includes it; the interface is geardyn/rating.h.
 */
#ifndef GD_RATING_IMPL_H
#define GD_RATING_IMPL_H

#include "geardyn/rating.h"

#define GD_RATING_PI 3.14159265358979323846

/* ISO 6336-1 §6.5 method B, in the standard's units: N, mm, um, rpm. */
typedef struct {
    double line_load_N_per_mm;       /* K_A F_t / b */
    double c_prime, c_gamma_alpha;   /* N/(mm um) */
    double f_pb_eff_um, f_falpha_eff_um, C_a_um;
    double eps_alpha, eps_gamma;
    double resonance_ratio;          /* N = n_1 / n_E1 */
} gd_rating_kv_in;

double gd_rating_kv_from_range(const gd_rating_kv_in *k);

/* ISO 6336-1 §8.3.4 method B: K_Halpha and K_Falpha at the determinant
 * load F_tH / b [N/mm]. */
void gd_rating_transverse_factors(double eps_alpha, double eps_gamma, double Z_eps,
                                  double c_gamma_alpha, double f_pb_minus_y_alpha_um,
                                  double F_tH_per_b, double *K_Halpha, double *K_Falpha);

/* ISO 6336-1 §7: K_Hbeta from the effective misalignment F_beta_y [um]
 * at the mean line load F_m / b [N/mm]; K_Fbeta = K_Hbeta^N_F. */
double gd_rating_face_factor(double F_beta_y_um, double c_gamma_beta, double F_m_per_b);
double gd_rating_face_factor_root(double K_Hbeta, double b_over_h);

/* ISO 6336-2 and -5 curves of a material: life factors by log-log
 * interpolation of the standard's tables, size factors. */
double gd_rating_Z_NT(gd_rating_material mat, double N_L);
double gd_rating_Y_NT(gd_rating_material mat, double N_L);
double gd_rating_Z_X(gd_rating_material mat, double m_n_mm);
double gd_rating_Y_X(gd_rating_material mat, double m_n_mm);

/* ISO 6336-2 §9-11: Z_L and Z_v (from C_ZL of sigma_H_lim), Z_R. */
void gd_rating_lubrication(double sigma_H_lim, double nu_40, double v, double *Z_L,
                           double *Z_v);
double gd_rating_Z_R(double sigma_H_lim, double Rz_um, double rho_red_mm);

/* ISO 6336-3 method B: Y_F and Y_S of one gear. */
typedef struct {
    double z, z_n;                 /* teeth, virtual teeth */
    double m_n, alpha_n, beta, beta_b;
    double d, d_a;                 /* reference and tip diameters [mm] */
    double x, h_fP, rho_fP;        /* h_fP, rho_fP in mm */
    double eps_alpha;
} gd_rating_tooth;

typedef struct {
    double Y_F, Y_S, s_Fn, h_Fe, rho_F, q_s, alpha_Fen;
} gd_rating_root;

void gd_rating_root_factors(const gd_rating_tooth *t, gd_rating_root *out);

/* ISO 6336-3: relative notch sensitivity and relative surface factor. */
double gd_rating_Y_delta_rel_T(gd_rating_material mat, double q_s);
double gd_rating_Y_R_rel_T(gd_rating_material mat, double Rz_um);

#endif
