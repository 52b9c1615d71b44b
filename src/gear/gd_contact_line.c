/* gd_contact_line.c — total length of the contact lines of a helical pair
 * over one mesh period: the exact sum, its Fourier series and the closed
 * forms of its mean, minimum and maximum.
 *
 * The model. The plane of action is a rectangle
 * g_alpha (along the transverse line of action) by b (along the face).
 * Contact lines are inclined at the base helix angle beta_b, spaced p_bt
 * apart along the line of action; each spans eps_beta p_bt along it and is
 * b / cos(beta_b) long when whole. In units of p_bt, with tau = t / T_m and
 * the origin when a new line's leading corner enters the field:
 *
 *   u_j(tau) = tau - j - eps_beta                                  (j integer)
 *   L(tau)   = b / (eps_beta cos beta_b) * sum_j |[u_j, u_j + eps_beta] ∩ [0, eps_alpha]|
 *
 * and for eps_beta = 0 (spur) each line is b long while its position
 * tau - j lies in [0, eps_alpha). L is the periodised convolution of two
 * boxes of widths eps_alpha and eps_beta, so it is piecewise linear with
 * breakpoints tau = 0, eps_alpha, eps_beta, eps_alpha + eps_beta (mod 1), and
 * its Fourier coefficients are products of sincs (Maatar & Velex, J. Mech.
 * Des. 118 (1996) 586):
 *
 *   L(tau) = L_mean [1 + 2 sum_{k>=1} sinc(k eps_alpha) sinc(k eps_beta)
 *                         cos(pi k (eps_alpha + eps_beta - 2 tau))],
 *   sinc(x) = sin(pi x) / (pi x).
 *
 * With a = frac(eps_alpha), c = frac(eps_beta):
 *
 *   L_mean = eps_alpha b / cos(beta_b)
 *   L_min  = L_mean [1 - a c / (eps_alpha eps_beta)]               if a + c <= 1
 *          = L_mean [1 - (1 - a)(1 - c) / (eps_alpha eps_beta)]    if a + c >  1
 *   L_max  = L_mean [1 + min(a, c) (1 - max(a, c)) / (eps_alpha eps_beta)]
 *
 * and, as eps_beta -> 0 (c = eps_beta), L_min -> floor(eps_alpha) b and
 * L_max -> ceil(eps_alpha) b. L is constant when eps_alpha or eps_beta is an
 * integer. No allocation; the direct sum has about eps_alpha + eps_beta + 2
 * terms, cheap enough for a right-hand side.
 */
#include "geardyn/stiffness.h"

#include <assert.h>
#include <math.h>

#define PI 3.14159265358979323846

static double frac_part(double x)
{
    double f = x - floor(x);
    return f >= 1.0 ? 0.0 : f;   /* x = -1e-18 rounds to 1.0 */
}

double gd_contact_length(double eps_alpha, double eps_beta, double face_width_m,
                         double base_helix_rad, double tau)
{
    const double t = frac_part(tau);
    const double ea = eps_alpha, eb = eps_beta;
    if (!(eb > 0.0)) {
        /* Spur: count the integers j with 0 <= t - j < eps_alpha, i.e.
         * t - eps_alpha < j <= floor(t) = 0: there are -floor(t - eps_alpha). */
        double n = -floor(t - ea);
        return n * face_width_m / cos(base_helix_rad);
    }
    /* Lines with u_j + eb > 0 and u_j < ea: t - ea - eb < j < t. */
    double sum = 0.0;
    for (double j = floor(t - ea - eb); j <= t; j += 1.0) {
        double u = t - j - eb;
        double lo = u > 0.0 ? u : 0.0;
        double hi = u + eb < ea ? u + eb : ea;
        if (hi > lo)
            sum += hi - lo;
    }
    return face_width_m * sum / (eb * cos(base_helix_rad));
}

static double sinc(double x)
{
    return x == 0.0 ? 1.0 : sin(PI * x) / (PI * x);
}

double gd_contact_length_fourier(double eps_alpha, double eps_beta, double face_width_m,
                                 double base_helix_rad, double tau, int n_terms)
{
    const double mean = eps_alpha * face_width_m / cos(base_helix_rad);
    double s = 0.0;
    for (int k = 1; k <= n_terms; k++)
        s += sinc(k * eps_alpha) * sinc(k * eps_beta) *
             cos(PI * k * (eps_alpha + eps_beta - 2.0 * tau));
    return mean * (1.0 + 2.0 * s);
}

void gd_contact_length_extrema(double eps_alpha, double eps_beta, double face_width_m,
                               double base_helix_rad, double *mean, double *min, double *max)
{
    assert(mean != NULL && min != NULL && max != NULL);
    const double lm = eps_alpha * face_width_m / cos(base_helix_rad);
    const double a = frac_part(eps_alpha);
    *mean = lm;
    if (!(eps_beta > 0.0)) {
        /* The eps_beta -> 0 limit of the closed forms. */
        const double w = face_width_m / cos(base_helix_rad);
        *min = floor(eps_alpha) * w;
        *max = (a > 0.0 ? floor(eps_alpha) + 1.0 : eps_alpha) * w;
        return;
    }
    const double c = frac_part(eps_beta);
    const double p = eps_alpha * eps_beta;
    if (a + c <= 1.0)
        *min = lm * (1.0 - a * c / p);
    else
        *min = lm * (1.0 - (1.0 - a) * (1.0 - c) / p);
    *max = lm * (1.0 + fmin(a, c) * (1.0 - fmax(a, c)) / p);
}
