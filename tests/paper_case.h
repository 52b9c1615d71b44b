/* paper_case.h — the paper's case (Tables 1 and 2) as a hand-filled
 * gd_case_spec, the one copy shared by the tests and the benchmarks:
 * z = 28/70, m_n = 4 mm, alpha_n = 20 deg, b = 70/65 mm, ISO 53 rack
 * (h_a 1.0, h_f 1.25), no profile shift, solid blanks, backlash 100 um
 * total, masses 5.98/34.72 kg and inertias 0.0104/0.3762 kg m2 (Table 2),
 * supports 7.6e8 (pinion) / 8.8e8 (gear) N/m in y and z, 300 rpm, 100 N m,
 * harmonic stiffness of Table 1 (10/18/25 deg: mean 5.2/4.9/4.7e8, amplitude
 * 1.8/1.2/0.9e8 N/m, phase 0, C_M 0.8, C_R 1), damping ratios 0.05 (mesh) /
 * 0.02 (supports) with the dampers derived from them and active in the
 * backlash, 1 s with the steady window from 0.5 s, RK4 with automatic step
 * and stride, rtol/atol 1e-8/1e-12, static start, id "paper".
 *
 * Filled field by field rather than from gd_case_spec_defaults or the
 * case-file reader, so that the tests pin the model and the solver alone,
 * whatever the case-file defaults become. A caller that wants another
 * duration, id or load sets those fields after the call. */
#ifndef PAPER_CASE_H
#define PAPER_CASE_H

#include <string.h>

#include "geardyn/case.h"

static const double paper_deg = 3.14159265358979323846 / 180.0;

/* beta_deg: 10, 18 or 25 (Table 1 gives the stiffness for those three; an
 * angle between takes the nearest row's stiffness). */
static inline void paper_case(gd_case_spec *s, double beta_deg)
{
    memset(s, 0, sizeof *s);
    strcpy(s->id, "paper");
    s->teeth.normal_module_m = 4e-3;
    s->teeth.normal_pressure_angle_rad = 20.0 * paper_deg;
    s->teeth.helix_angle_rad = beta_deg * paper_deg;
    s->teeth.pinion = (gd_gear_teeth){.teeth = 28, .face_width_m = 0.070, .profile_shift = 0.0,
                                      .addendum_coeff = 1.0, .dedendum_coeff = 1.25,
                                      .bore_radius_m = 0.0};
    s->teeth.gear = (gd_gear_teeth){.teeth = 70, .face_width_m = 0.065, .profile_shift = 0.0,
                                    .addendum_coeff = 1.0, .dedendum_coeff = 1.25,
                                    .bore_radius_m = 0.0};
    s->backlash_m = 100e-6;
    s->projection = GD_PROJECTION_PITCH;
    s->pinion = (gd_body_spec){.density_kg_per_m3 = 7850.0, .mass_kg = 5.98,
                               .inertia_kg_m2 = 0.0104, .support_k_y_N_per_m = 7.6e8,
                               .support_k_z_N_per_m = 7.6e8, .support_c_y_N_s_per_m = -1.0,
                               .support_c_z_N_s_per_m = -1.0};
    s->gear = (gd_body_spec){.density_kg_per_m3 = 7850.0, .mass_kg = 34.72,
                             .inertia_kg_m2 = 0.3762, .support_k_y_N_per_m = 8.8e8,
                             .support_k_z_N_per_m = 8.8e8, .support_c_y_N_s_per_m = -1.0,
                             .support_c_z_N_s_per_m = -1.0};
    s->pinion_speed_rpm = 300.0;
    s->pinion_torque_N_m = 100.0;
    s->stiffness.model = GD_STIFFNESS_HARMONIC;
    const int row = beta_deg < 14.0 ? 0 : beta_deg < 21.5 ? 1 : 2;
    const double mean[] = {5.2e8, 4.9e8, 4.7e8}, amp[] = {1.8e8, 1.2e8, 0.9e8};
    s->stiffness.mean_N_per_m = mean[row];
    s->stiffness.amplitude_N_per_m = amp[row];
    s->stiffness.phase_rad = 0.0;
    s->stiffness.c_m = 0.8;
    s->stiffness.c_r = 1.0;
    s->mesh_damping_ratio = 0.05;
    s->support_damping_ratio = 0.02;
    s->mesh_damping_N_s_per_m = -1.0;
    s->damping_in_backlash = true;
    s->method = GD_METHOD_RK4;
    s->steps_per_mesh_period = 0;
    s->t_end_s = 1.0;
    s->t_steady_s = 0.5;
    s->rtol = 1e-8;
    s->atol = 1e-12;
    s->start = GD_START_STATIC;
    s->output_stride = 0;
}

/* The short run of the gears3d tests and the frame benchmark: 18 deg,
 * 0.1 s with the steady window from 0.05 s (enough rows to animate). */
static inline void paper_case_short(gd_case_spec *s)
{
    paper_case(s, 18.0);
    strcpy(s->id, "paper_beta18");
    s->t_end_s = 0.1;
    s->t_steady_s = 0.05;
}

#endif
