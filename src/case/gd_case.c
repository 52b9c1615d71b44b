/* gd_case.c — the defaults of a case, as README.md's case-file reference documents them.
 *
 * Keys the case file must state (module, teeth, helix angle, supports, speed,
 * torque, the stiffness model ...) stay 0 here: the case-file reader refuses
 * a file that leaves them out, so no default is ever mistaken for data.
 * The assumed values (damping ratios, simulated time) are the README's
 * (Case-file reference, [damping] and [solver]).
 */
#include "geardyn/case.h"

#include <string.h>

/* M_PI is POSIX, not C17. */
#define PI 3.14159265358979323846

static void body_defaults(gd_body_spec *b)
{
    b->density_kg_per_m3 = 7850.0;     /* steel; the paper's 7.85 g/cm3 */
    b->mass_kg = 0.0;                  /* derive: solid disc */
    b->inertia_kg_m2 = 0.0;
    b->support_c_y_N_s_per_m = -1.0;   /* from damping.support_ratio */
    b->support_c_z_N_s_per_m = -1.0;
}

static void teeth_defaults(gd_gear_teeth *t)
{
    t->profile_shift = 0.0;
    t->addendum_coeff = 1.0;           /* ISO 53 basic rack */
    t->dedendum_coeff = 1.25;
    t->bore_radius_m = 0.0;
}

void gd_case_spec_defaults(gd_case_spec *spec)
{
    memset(spec, 0, sizeof *spec);
    spec->teeth.normal_pressure_angle_rad = 20.0 * PI / 180.0;
    teeth_defaults(&spec->teeth.pinion);
    teeth_defaults(&spec->teeth.gear);
    spec->projection = GD_PROJECTION_PITCH;
    body_defaults(&spec->pinion);
    body_defaults(&spec->gear);

    spec->torque_fluctuation_N_m = 0.0;         /* a constant torque */
    spec->torque_order = 1.0;                   /* once per pinion revolution */
    spec->te_source = GD_TE_NONE;

    spec->stiffness.model = GD_STIFFNESS_HARMONIC;
    spec->stiffness.phase_rad = 0.0;
    spec->stiffness.per_length_N_per_m2 = 0.0;  /* from ISO 6336 */
    spec->stiffness.c_m = 0.8;                  /* ISO 6336-1 C_M, solid discs */
    spec->stiffness.c_r = 1.0;                  /* C_R, solid blanks */
    spec->stiffness.slices = 0;                 /* GD_PE_SLICES_DEFAULT */
    spec->stiffness.pe.pinion.youngs_modulus_Pa = 206e9;   /* steel (ISO 6336-1) */
    spec->stiffness.pe.pinion.poisson_ratio = 0.3;
    spec->stiffness.pe.gear = spec->stiffness.pe.pinion;

    spec->mesh_damping_ratio = 0.05;            /* README, The model: Damping */
    spec->support_damping_ratio = 0.02;
    spec->mesh_damping_N_s_per_m = -1.0;        /* from the ratio */
    /* Damping only in contact: a mesh damper acts through the oil film and
     * the tooth contact, not across an open gap. The paper's c_m delta'
     * everywhere is damping.in_backlash = true (examples/paper.ini). */
    spec->damping_in_backlash = false;

    spec->method = GD_METHOD_RK4;
    spec->steps_per_mesh_period = 0;            /* from the modal analysis */
    spec->t_end_s = 1.0;
    spec->t_steady_s = 0.5;
    spec->rtol = 1e-8;
    spec->atol = 1e-12;
    spec->start = GD_START_STATIC;
    spec->output_stride = 0;
    spec->omit_response = false;                /* response.csv is a contract file */
    /* More than the paper's steady window (70 periods: README, case-file
     * reference), a resolution of 1 % of the mesh frequency. */
    spec->spectrum_periods = 100;

    /* [rating]: README, case-file reference. */
    gd_rating_spec *r = &spec->rating;
    r->enabled = false;
    r->application_factor = 1.0;
    r->material = GD_RATING_CASE_HARDENED;
    r->quality = GD_RATING_MQ;
    r->hardness_HV = 700.0;                     /* 60 HRC, mid of ISO 6336-5's Eh range */
    r->sigma_H_lim_MPa = 0.0;                   /* from the material */
    r->sigma_F_lim_MPa = 0.0;
    r->nu_40_mm2_per_s = 220.0;                 /* ISO VG 220 */
    r->Rz_flank_um = 3.0;                       /* ground flanks */
    r->Rz_root_um = 10.0;
    r->required_life_cycles = 1e9;
    r->K_Hbeta = 0.0;                           /* estimate */
    r->S_H_min = 1.0;
    r->S_F_min = 1.0;
    r->accuracy_grade = 6;
    r->rack_fillet_radius_coeff = 0.38;         /* ISO 53 profile A */
}
