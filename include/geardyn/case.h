/* geardyn/case.h — one case as the case file states it (SI inside), before the
 * model is resolved. Plain data: copyable by assignment, owns no memory.
 *
 * A value of 0 in a "0: derive" field means "not given": the model derives
 * it (masses from density and geometry, damping from the ratios, the step
 * from the modal analysis).
 */
#ifndef GEARDYN_CASE_H
#define GEARDYN_CASE_H

#include <stdbool.h>

#include "geardyn/export.h"
#include "geardyn/geometry.h"
#include "geardyn/stiffness.h"

#define GD_CASE_ID_MAX 64
#define GD_CASE_TITLE_MAX 256
#define GD_PATH_MAX 1024

typedef enum {
    GD_PROJECTION_PITCH,          /* the paper's: pitch radius and beta */
    GD_PROJECTION_LINE_OF_ACTION  /* base radius and base helix angle beta_b */
} gd_projection;

typedef enum { GD_METHOD_RK4, GD_METHOD_ADAPTIVE } gd_method;
typedef enum { GD_START_STATIC, GD_START_ZERO } gd_start;

/* [excitation] te_source: where the transmission error e(t) comes from
 * (README.md, "The model", Transmission-error excitation). */
typedef enum {
    GD_TE_NONE,        /* no excitation: e = 0, response.csv without te_m */
    GD_TE_STATIC,      /* the static TE of the loaded teeth (needs a stiffness model that
                          computes it; refused at resolve time for now) */
    GD_TE_HARMONIC,    /* e = sum_h a_h cos(2 pi h t / T_m + phi_h) */
    GD_TE_TABLE        /* e over one mesh period from a CSV file */
} gd_te_source;

/* Mesh orders a harmonic excitation may list. */
#define GD_TE_ORDERS_MAX 8

/* [rating] (README.md, case-file reference): the ISO 6336-2/-3 load
 * capacity rating of every case of the file. Material class of both gears
 * (one material for the pair). Values in the case file's units. */
typedef enum { GD_RATING_CASE_HARDENED, GD_RATING_NITRIDED } gd_rating_material;
typedef enum { GD_RATING_ML, GD_RATING_MQ, GD_RATING_ME } gd_rating_quality;

typedef struct {
    bool enabled;                          /* the file has a [rating] section */
    double application_factor;             /* K_A */
    gd_rating_material material;
    gd_rating_quality quality;
    double hardness_HV;                    /* surface hardness, in the ISO 6336-5 figure's range */
    double sigma_H_lim_MPa;                /* 0: from the material, quality and hardness */
    double sigma_F_lim_MPa;                /* 0: from the material, quality and hardness */
    double nu_40_mm2_per_s;                /* kinematic viscosity at 40 deg C */
    double Rz_flank_um;                    /* mean peak-to-valley roughness of the flanks */
    double Rz_root_um;                     /* of the root fillets */
    double required_life_cycles;           /* N_L of the pinion; the gear's is N_L / u */
    double K_Hbeta;                        /* 0: estimate (ISO 6336-1 from F_beta_y) */
    double S_H_min, S_F_min;
    int accuracy_grade;                    /* ISO 1328-1 Q: f_pb, f_falpha, f_Hbeta */
    double rack_fillet_radius_coeff;       /* rho_fP / m_n of the basic rack */
} gd_rating_spec;

/* One body: mass, supports (the tooth data live in gd_pair_teeth). */
typedef struct {
    double density_kg_per_m3;
    double mass_kg;                        /* 0: solid disc of pitch diameter and face width */
    double inertia_kg_m2;                  /* 0: solid disc */
    double support_k_y_N_per_m;            /* "radial" support, along the line of action */
    double support_k_z_N_per_m;            /* axial support */
    double support_c_y_N_s_per_m;          /* < 0: from damping.support_ratio */
    double support_c_z_N_s_per_m;          /* < 0: from damping.support_ratio */
} gd_body_spec;

typedef struct {
    char id[GD_CASE_ID_MAX];               /* folder name under OUT/ */
    char title[GD_CASE_TITLE_MAX];         /* free text for reports */
    char source_path[GD_PATH_MAX];         /* the case file it came from */
    char study[GD_CASE_ID_MAX];            /* study name, "" for the base case */

    gd_pair_teeth teeth;
    double backlash_m;                     /* total 2D; D = backlash_m / 2 */
    gd_projection projection;
    gd_body_spec pinion, gear;

    double pinion_speed_rpm;
    double pinion_torque_N_m;              /* T_p mean (any sign; 0: unloaded); the load
                                              torque is T_p R_g / R_p */
    double torque_fluctuation_N_m;         /* A of T_p(t) = T_p + A sin(2 pi order n_p/60 t) */
    double torque_order;                   /* per pinion revolution (> 0) */

    gd_te_source te_source;
    int te_orders;                         /* amplitudes given (harmonic) */
    double te_amplitude_m[GD_TE_ORDERS_MAX];   /* a_h of order h = 1 .. te_orders */
    int te_phases;                         /* phases given (<= te_orders; the rest 0) */
    double te_phase_rad[GD_TE_ORDERS_MAX];
    char te_table_path[GD_PATH_MAX];       /* table: resolved against the case file's folder */

    gd_stiffness_spec stiffness;

    double mesh_damping_ratio;             /* zeta_m (README.md, "The model", Damping) */
    double support_damping_ratio;          /* zeta_b */
    double mesh_damping_N_s_per_m;         /* < 0: from mesh_damping_ratio */
    bool damping_in_backlash;              /* true: c_m delta' always (the paper's form) */

    gd_method method;
    int steps_per_mesh_period;             /* 0: from the modal analysis (README.md,
                                              "The model", Modes) */
    double t_end_s;
    double t_steady_s;
    double rtol, atol;                     /* adaptive method */
    gd_start start;
    int output_stride;                     /* 0: automatic; rows every stride steps */
    bool omit_response;                    /* solver.write_response = false: no response.csv
                                              (false, the zero, writes it) */

    /* [analysis] spectrum_periods: spectrum.csv, the harmonics and the
     * periodicity use at most the last this many whole mesh periods of the
     * steady window, so that their memory does not grow with t_end
     * (README.md, case-file reference). 0 (a spec built by hand): all. */
    int spectrum_periods;

    gd_rating_spec rating;                 /* [rating]; enabled false: no rating */
} gd_case_spec;

/* Fills every field of *spec with the defaults the case-file reference
 * (README.md) documents; the id, title and paths are "". Cannot fail. */
GD_API void gd_case_spec_defaults(gd_case_spec *spec);

#endif
