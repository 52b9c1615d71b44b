/* gd_resonance.h — what each natural mode is, and at which speeds the mesh
 * excites it: energy shares and labels of the modes of gd_modes, the
 * speeds where mesh harmonic h meets natural frequency f_i
 * (n = 60 f_i / (h z_p) rpm), the principal parametric
 * resonance (mesh frequency = 2 f_i, n = 120 f_i / z_p), and the data of a
 * Campbell diagram (mesh orders as lines f = h z_p n / 60 against the
 * natural frequencies as horizontal lines).
 *
 * Energy shares of a mass-normalised mode phi with w^2 = phi^T K phi:
 * - kinetic: m_j phi_j^2 for each DOF j (y_p, z_p, th_p, y_g, z_g, th_g with
 *   the inertias for th), over their sum (= 1 for a mass-normalised shape);
 * - strain: mesh k_mean (v . phi)^2 and each support k phi_j^2 (y_p, z_p,
 *   y_g, z_g), over their sum (= w^2), v = d(delta)/dq (README, The model).
 * A mode with w^2 <= 1e-9 max w^2 is the rigid-body rotation: strain shares 0.
 *
 * Label, built from the shares so a reader knows what a crossing excites:
 *   ["mesh "] if the mesh strain share >= 0.5,
 *   ["pinion " | "gear "] if that body's kinetic share is >= 0.6,
 *   then the dominant direction if its kinetic share (both bodies) is
 *   >= 0.5: "line-of-action" (y), "axial" (z), "torsional" (theta), else
 *   "coupled". The rigid mode is "rigid-body rotation".
 *   Examples: "mesh torsional", "gear axial", "pinion line-of-action".
 */
#ifndef GD_RESONANCE_H
#define GD_RESONANCE_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/model.h"
#include "geardyn/modes.h"
#include "geardyn/status.h"

#define GD_RESONANCE_HARMONICS 4
#define GD_MODE_LABEL_MAX 48

enum { GD_SUPPORT_Y_P, GD_SUPPORT_Z_P, GD_SUPPORT_Y_G, GD_SUPPORT_Z_G, GD_SUPPORT_COUNT };

typedef struct {
    double frequency_Hz;
    bool rigid;
    double kinetic[GD_DOF];                  /* shares in DOF order, sum 1 */
    double strain_mesh;                      /* share of mesh strain energy */
    double strain_support[GD_SUPPORT_COUNT]; /* shares; mesh + supports sum 1 (0 if rigid) */
    double shape[GD_DOF];                    /* mass-normalised: m/sqrt(kg), rad/sqrt(kg m2) */
    char label[GD_MODE_LABEL_MAX];
} gd_mode_energy;

/* One speed at which the mesh excites a mode. */
typedef struct {
    int mode;                    /* index into gd_resonance.mode */
    int harmonic;                /* h: mesh order (parametric: 0) */
    double speed_rpm;            /* pinion speed */
    double mesh_frequency_Hz;    /* at that speed */
    double mode_frequency_Hz;
    double strain_mesh;          /* the mode's mesh strain share: 0 means the mesh cannot excite it */
} gd_crossing;

typedef struct {
    int modes;                                        /* GD_DOF */
    gd_mode_energy mode[GD_DOF];
    int pinion_teeth;
    double operating_speed_rpm;
    double operating_mesh_frequency_Hz;
    gd_crossing crossing[GD_DOF * GD_RESONANCE_HARMONICS];  /* by mode, then h = 1..4 */
    size_t crossing_count;
    gd_crossing parametric[GD_DOF];                   /* mesh frequency = 2 f_i */
    size_t parametric_count;
    double campbell_speed_max_rpm;                    /* 1.1 x max(operating, h = 1 crossings) */
} gd_resonance;

/* Needs from m: masses, inertias, supports, mesh radii, helix angle,
 * stiffness.mean_N_per_m, pinion teeth, spec.pinion_speed_rpm. Fails with
 * GD_ERR_INPUT on a non-positive mass or tooth count. */
gd_status gd_resonance_compute(const gd_model *m, const gd_modes *modes, gd_resonance *out,
                               gd_error *err);

/* Energy shares and label of one mode alone (mass[6] diagonal, supports
 * k[4] in GD_SUPPORT order, k_mean, v[6] = d(delta)/dq). */
void gd_resonance_mode_energy(const double mass[GD_DOF], const double k_support[GD_SUPPORT_COUNT],
                              double k_mean, const double v[GD_DOF], const double shape[GD_DOF],
                              double omega2, double omega2_max, double frequency_Hz,
                              gd_mode_energy *out);

/* n = 60 f / (h z) rpm: the pinion speed at which mesh order h is at f. */
double gd_resonance_speed_rpm(double frequency_Hz, int harmonic, int pinion_teeth);

/* The Campbell line of mesh order h: f = h z n / 60 at speed n. */
double gd_resonance_campbell_Hz(int harmonic, int pinion_teeth, double speed_rpm);

#endif
