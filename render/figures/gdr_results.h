/* gdr_results.h — a results folder read back from disk: what `geardyn
 * report` wrote (gd_study_run, geardyn/study.h), so that figures and the
 * report are drawn from files alone (`geardyn report --from DIR` redraws
 * without solving, without the case file and without its table file).
 *
 * The folder (written by the study, read here):
 *   DIR/case.ini                 a byte copy of the input case file (not read)
 *   DIR/cases.json               the case list: [{"id", "title", "study"}]
 *   DIR/provenance.json          {"geardyn_version", "input_path", "input_sha256",
 *                                 "date_utc", "cases": [{"id", "written",
 *                                 "error" (only when not written), "solve_s",
 *                                 "analysis_s", "write_s"}], "timings": {...}}
 *   DIR/audit.json               numerics audit (src/analysis/gd_audit.h documents it)
 *   DIR/sensitivity.json         one-at-a-time sensitivity (src/analysis/gd_sensitivity.h)
 *   DIR/report_settings.json     the case file's [review], [reproduces], [report]
 *                                (README.md, "Design review"); optional
 *   DIR/<id>/params.json, response.csv, summary.json      the contract
 *   DIR/<id>/spectrum.csv, modes.json                     the analysis
 *   DIR/<id>/derived.json        inputs, geometry, solid discs, stiffness
 *                                curves, eigenvalues (README.md, "Output files")
 *   DIR/figures/<name>.png|.svg|.pdf|.csv                 drawn by gdr_figures
 *   DIR/index.html, DIR/report.css                        written by gdr_report
 *
 * Nothing is resolved or computed again here: every number the report
 * shows is one of these files'. Ownership: gdr_results_load fills caller
 * storage that owns its memory; gdr_results_fini frees it (safe on a
 * zeroed struct).
 *
 * In one process with the study (`geardyn report CASEFILE`), the rows of
 * each response.csv and the columns of each spectrum.csv can be taken from
 * what the study handed its observer instead of parsing the files
 * (gdr_results_memory: the same doubles, fed to the same accumulator,
 * gdr_response_acc.h), so the figures and the page are the same bytes as
 * `report --from` gives on the folder. Every other file is read as always.
 */
#ifndef GDR_RESULTS_H
#define GDR_RESULTS_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/case.h"
#include "geardyn/response.h"
#include "geardyn/status.h"
#include "geardyn/stiffness.h"
#include "geardyn/study.h"
#include "geardyn/summary.h"

struct cJSON;

/* One body of params.json ("pinion", "gear"). */
typedef struct {
    int teeth;
    double mass_kg, inertia_kg_m2, mesh_radius_m;
    double k_y_N_per_m, k_z_N_per_m, c_y_N_s_per_m, c_z_N_s_per_m;
    double torque_N_m;
} gdr_body;

/* One gear of derived.json's "geometry". */
typedef struct {
    double pitch_radius_m, base_radius_m, face_width_m;
    double profile_shift, addendum_coeff, dedendum_coeff;
} gdr_gear_geometry;

/* derived.json's "geometry": the pair as resolved (ISO 21771). */
typedef struct {
    double normal_module_m, normal_pressure_angle_rad;
    double transverse_pressure_angle_rad, base_helix_angle_rad;
    double transverse_contact_ratio, overlap_ratio, common_face_width_m;
    gdr_gear_geometry pinion, gear;
} gdr_geometry;

/* derived.json's computed numbers. NaN (and ok false) where the study
 * could not compute one (JSON null). */
typedef struct {
    bool solid_disc_ok;                 /* solid-disc masses and inertias */
    double solid_pinion_mass_kg, solid_pinion_inertia_kg_m2;
    double solid_gear_mass_kg, solid_gear_inertia_kg_m2;
    /* stiffness curves at tau = i / samples_per_period, i < samples */
    size_t samples, samples_per_period;
    double *k_as_solved_N_per_m;        /* [samples], owned */
    double *k_contact_line_N_per_m;     /* [samples] or NULL (not resolved) */
    double *k_iso6336_N_per_m;          /* [samples] or NULL */
    double contact_line_mean_N_per_m, contact_line_min_N_per_m, contact_line_max_N_per_m;
    double contact_line_iso_mesh_N_per_m;   /* the contact-line model's ISO c_gamma_alpha b */
    double iso6336_mean_N_per_m;
    double contact_line_unloaded_rel_fluct; /* (max - min) / (2 mean) without load */
    bool modes_ok;
    double omega2_per_s2[6];            /* the modes' eigenvalues, ascending */
    double printed_sign_min_eigenvalue_per_s2;
} gdr_derived;

/* What the report needs of one case's resolved model, filled from
 * cases.json (id, title, study), derived.json ("inputs", "geometry" and
 * the rest) and params.json (bodies, mesh, stiffness, solver; derived.json's
 * "params" for a case that was not written). */
typedef struct {
    char id[GD_CASE_ID_MAX];
    char title[GD_CASE_TITLE_MAX];
    char study[GD_CASE_ID_MAX];         /* "" for the base case */
    /* derived.json "inputs": the case file's values */
    double pinion_torque_N_m, pinion_speed_rpm, helix_angle_rad;
    double normal_module_m, normal_pressure_angle_rad;
    double pinion_face_width_m, gear_face_width_m;
    double pinion_density_kg_per_m3, gear_density_kg_per_m3;
    double backlash_m, mesh_damping_ratio, support_damping_ratio;
    gd_projection projection;
    gd_start start;
    int steps_per_mesh_period;
    /* params.json */
    gdr_body pinion, gear;
    double mesh_period_s, backlash_half_m, c_m_N_s_per_m;
    bool damping_in_backlash;
    struct {
        gd_stiffness_model model;
        double mean_N_per_m, amplitude_N_per_m, phase_rad;
    } stiffness;
    gd_method method;
    double dt_s, t_end_s, t_steady_s;
    /* derived.json */
    gdr_geometry geometry;
    gdr_derived derived;
} gdr_case_info;

/* The windows of response.csv the figures read (mesh periods): the last
 * 10 (the phase portrait; the delta zoom and the histories draw fewer)
 * with room to spare, and the steady window's first 4 (the animation's 1). */
#define GDR_RESULTS_TAIL_PERIODS 12.0
#define GDR_RESULTS_HEAD_PERIODS 4.0

/* One case's files, parsed. A case that provenance.json marks
 * "written": false (it failed while solving or writing) is loaded as
 * failed: its info is read (derived.json), everything of the solved
 * response is left zero (no response, summary, spectrum, modes.json) and
 * failure holds provenance.json's "error" message. */
typedef struct {
    bool failed;                    /* not written: only info and failure are set */
    char failure[GD_ERROR_MESSAGE_MAX]; /* why, from provenance.json ("" if not failed) */
    gdr_case_info info;
    /* response.csv, read row by row: only what the figures draw is held,
     * so memory does not grow with the rows. response holds the last
     * GDR_RESULTS_TAIL_PERIODS mesh periods: file rows [response_first,
     * response_rows), indices relative to response_first (its
     * steady_begin too, 0 when the steady window starts before it);
     * response_head the first GDR_RESULTS_HEAD_PERIODS of the steady
     * window from the row before it (file rows from head_first: the
     * animation's curves); delta_envelope the per-mesh-period mid-time,
     * minimum and maximum of delta over the whole run (the delta figure). */
    gd_response response;
    size_t response_rows;           /* data rows of response.csv */
    size_t response_steady_begin;   /* its first steady row */
    size_t response_first;          /* file row of response's row 0 */
    gd_response response_head;
    size_t head_first;
    size_t delta_periods;
    double *delta_envelope;         /* [3 delta_periods]: t_mid, min, max */
    gd_summary summary;             /* summary.json's contract keys */
    struct cJSON *summary_json;     /* the whole summary.json (harmonics, periodicity) */
    struct cJSON *modes_json;       /* modes.json (resonances, labels, campbell) */
    size_t spectrum_bins;
    double *spectrum_frequency_Hz;  /* [bins] */
    double *spectrum_order;         /* [bins] */
    double *spectrum[GD_SIGNAL_COUNT]; /* [bins] each: amplitude in the signal's unit */
    /* Where response.csv's and spectrum.csv's numbers came from: the
     * study's observer (gdr_results_memory) or the files. */
    bool response_from_memory, spectrum_from_memory;
} gdr_case_results;

typedef struct {
    char dir[GD_PATH_MAX];
    size_t count;
    gdr_case_results *cases;           /* in case-file order */
    size_t failed_count;               /* cases with .failed set */
    struct cJSON *provenance;          /* provenance.json, or NULL if absent */
    struct cJSON *audit;               /* audit.json, or NULL if absent */
    struct cJSON *sensitivity;         /* sensitivity.json, or NULL if absent */
    struct cJSON *settings;            /* report_settings.json, or NULL if absent */
} gdr_results;

/* Reads DIR. Fails (GD_ERR_IO / GD_ERR_INPUT, naming the file and key)
 * when cases.json, a case folder or one of its six files is missing or
 * malformed, unless
 * provenance.json marks that case "written": false (then it is loaded as
 * failed, see gdr_case_results: derived.json alone is read). */
gd_status gdr_results_load(const char *dir, gdr_results *out, gd_error *err);
void gdr_results_fini(gdr_results *res);

/* ---- What a study in this process handed over (gd_study_observer) ----
 * Per case of the study: the accumulated windows of its response.csv rows
 * (the same accumulator as the file's parser) and its spectrum.csv
 * columns, held until gdr_results_load_memory takes them. Memory is the
 * windows', not the responses'. Safe to be told from the study's threads at
 * once (one case on one thread). A case is taken from memory only when it
 * was written whole (end with written true, every row told) and its
 * params.json gives the same solver.dt_s, solver.t_steady_s and
 * mesh.period_s bits as the model the observer saw, with the same case id
 * at the same position of cases.json; else its files are read. */
typedef struct gdr_results_memory gdr_results_memory;

/* A new, empty store; NULL when out of memory. */
gdr_results_memory *gdr_results_memory_new(void);
void gdr_results_memory_free(gdr_results_memory *mem);   /* NULL: nothing */

/* The observer that fills mem, for gd_study_options.observer (mem must
 * outlive the study). */
void gdr_results_memory_observer(gdr_results_memory *mem, gd_study_observer *obs);

/* Cases of mem that hold a whole response and a spectrum (the twins'
 * copies included). */
size_t gdr_results_memory_cases(const gdr_results_memory *mem);

/* gdr_results_load, with each written case's response.csv and
 * spectrum.csv taken from mem where it holds them (moved out of mem: a
 * second load reads the files); mem NULL: gdr_results_load. The result is
 * the same either way. */
gd_status gdr_results_load_memory(const char *dir, gdr_results_memory *mem, gdr_results *out,
                                  gd_error *err);

/* The first case that did not fail, or NULL when every case failed. */
const gdr_case_results *gdr_results_first_solved(const gdr_results *res);

/* The case with this id, or NULL. */
const gdr_case_results *gdr_results_find(const gdr_results *res, const char *id);

#endif
