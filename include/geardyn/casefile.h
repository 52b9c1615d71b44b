/* geardyn/casefile.h — reads an INI case file (inih) into the list of cases it
 * defines: the base case, or, when the file has studies, one case per study
 * value (several studies per file).
 *
 * Every error names the file, the line, the key, the value and what is
 * allowed, as one line: "examples/paper.ini:14: helix_angle_deg = 95: must be
 * in [0, 45)". Nothing is returned half-filled: on error the list is empty.
 *
 * A [sensitivity] section (or [sensitivity STUDY], for one study's cases)
 * lists one-at-a-time variations of the cases' assumptions; each is checked
 * at load time against a copy of every case it applies to.
 *
 * Three sections say how the report presents the cases and change none
 * (README.md, "Design review"): [review] (the design limits the review
 * judges against), [reproduces] (the cases reproduce a published study: the
 * report gets its paper chapter) and [report] (animate = ID). They are read
 * into gd_case_list.report.
 *
 * [sweep NAME] and [montecarlo NAME] sections are read into the list's
 * sweeps and montecarlo arrays (geardyn/sweep.h, geardyn/montecarlo.h run
 * them).
 */
#ifndef GEARDYN_CASEFILE_H
#define GEARDYN_CASEFILE_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/case.h"
#include "geardyn/export.h"
#include "geardyn/status.h"

/* One entry of a [sensitivity] section (README.md's case-file reference): one or more
 * keys changed together, `section.key = value & section.key = value`. */
#define GD_SENSITIVITY_MAX_KEYS 4
#define GD_SENSITIVITY_KEY_MAX 64
#define GD_SENSITIVITY_VALUE_MAX 200
#define GD_SENSITIVITY_TEXT_MAX 1024

typedef struct {
    int line;                                  /* of the entry in the case file */
    char study[GD_CASE_ID_MAX];                /* "" : every case; else that study's cases */
    size_t n_keys;                             /* 1 .. GD_SENSITIVITY_MAX_KEYS */
    char key[GD_SENSITIVITY_MAX_KEYS][GD_SENSITIVITY_KEY_MAX];        /* "section.key" */
    char value[GD_SENSITIVITY_MAX_KEYS][GD_SENSITIVITY_VALUE_MAX];    /* as written */
    char text[GD_SENSITIVITY_TEXT_MAX];        /* "damping.mesh_ratio = 0.10" (normalised) */
} gd_sensitivity_variation;

/* One [sweep NAME] section (README.md's case-file reference, [sweep NAME]):
 * a numeric key of the base case stepped from `from` to `to`, each point
 * continued from the state the previous one ended in (geardyn/sweep.h runs
 * it). Values are in the key's case-file unit, as written. */
#define GD_SWEEP_MAX_SAVE 32

typedef enum { GD_SWEEP_LINEAR, GD_SWEEP_LOG } gd_sweep_spacing;
typedef enum { GD_SWEEP_UP = 1, GD_SWEEP_DOWN = 2, GD_SWEEP_BOTH = 3 } gd_sweep_direction;

typedef struct {
    char name[GD_CASE_ID_MAX];                 /* the folder OUT/<name>/ */
    int line;                                  /* of the [sweep NAME] header */
    char key[GD_SENSITIVITY_KEY_MAX];          /* "operation.pinion_speed_rpm" */
    double from, to;                           /* from < to, in the key's unit */
    int points;                                /* >= 2 */
    gd_sweep_spacing spacing;
    gd_sweep_direction direction;
    int settle_periods;                        /* mesh periods discarded per point; -1: auto */
    int record_periods;                        /* mesh periods recorded per point, >= 2 */
    size_t n_save;
    double save[GD_SWEEP_MAX_SAVE];            /* swept values whose response.csv is written */
    gd_case_spec base;                         /* the base case (id = name) it varies */
} gd_sweep_spec;
/* One [montecarlo NAME] section (README.md's case-file reference,
 * [montecarlo NAME]): numeric keys of a base case drawn from distributions,
 * `samples` cases solved independently (geardyn/montecarlo.h runs it).
 * Parameters are in the key's case-file unit, as written. */
#define GD_MC_MAX_INPUTS 16
#define GD_MC_SAMPLES_MAX 100000000

typedef enum {
    GD_MC_NORMAL,        /* normal MEAN SD */
    GD_MC_UNIFORM,       /* uniform LOW HIGH */
    GD_MC_TRUNCNORMAL    /* truncnormal MEAN SD LOW HIGH */
} gd_mc_distribution;

typedef enum { GD_MC_RANDOM, GD_MC_LATIN_HYPERCUBE } gd_mc_design;

typedef struct {
    char key[GD_SENSITIVITY_KEY_MAX];      /* "damping.mesh_ratio" */
    int line;                              /* of its line in the case file */
    gd_mc_distribution distribution;
    size_t n_parameters;                   /* 2 or 4 */
    double parameter[4];                   /* as written: MEAN SD [LOW HIGH] or LOW HIGH */
    char text[GD_SENSITIVITY_VALUE_MAX];   /* the value as written: "normal 100 10" */
} gd_mc_input;

typedef struct {
    char name[GD_CASE_ID_MAX];             /* the folder OUT/<name>/ */
    int line;                              /* of the [montecarlo NAME] header */
    size_t samples;                        /* 1 .. GD_MC_SAMPLES_MAX */
    unsigned long long seed;               /* 0 .. 2^53 */
    gd_mc_design design;
    bool save_responses;                   /* each sample's response.csv written */
    size_t base_case;                      /* index into the list's cases: the base */
    size_t n_inputs;                       /* 1 .. GD_MC_MAX_INPUTS, in file order */
    gd_mc_input input[GD_MC_MAX_INPUTS];
} gd_mc_spec;

/* [review], [reproduces] and [report] of a case file. */
#define GD_REPORT_TEXT_MAX 256

typedef struct {
    bool review;                          /* the file has a [review] section */
    double dynamic_factor_max;            /* NaN: no limit */
    double resonance_margin_min_percent;  /* NaN: no limit */
    int contact_loss_allowed;             /* -1: no limit; 0: false; 1: true */
    double safety_contact_min;            /* minimum S_H of a rating; NaN: not given */
    double safety_bending_min;            /* minimum S_F of a rating; NaN: not given */
    bool reproduces;                      /* the file has a [reproduces] section */
    char reference[GD_REPORT_TEXT_MAX];   /* free text, "" if not given */
    char doi[GD_REPORT_TEXT_MAX];         /* free text, "" if not given */
    char claims[GD_CASE_ID_MAX];          /* the claim set: "paper-2019" */
    char animate[GD_CASE_ID_MAX];         /* [report] animate: a case id, "" if not given */
} gd_report_settings;

/* The settings of a file without those sections. */
GD_API void gd_report_settings_default(gd_report_settings *s);

/* Where each key's value of each case came from (gd_case_list_origin reads
 * it); opaque, one entry per case. */
typedef struct gd_case_origins gd_case_origins;

typedef struct {
    size_t count;
    gd_case_spec *cases;    /* owned; gd_case_list_fini frees */
    gd_case_origins *origins;   /* owned; count entries, or NULL (a list built by hand) */
    size_t n_sensitivity;
    gd_sensitivity_variation *sensitivity;   /* owned; in file order */
    size_t n_sweeps;
    gd_sweep_spec *sweeps;                   /* owned; in file order */
    gd_report_settings report;               /* [review], [reproduces], [report] */
    size_t n_montecarlo;
    gd_mc_spec *montecarlo;                  /* owned; in file order */
} gd_case_list;

/* Reads the case file at path into *out (overwritten; at least one case;
 * the caller owns the arrays: gd_case_list_fini). GD_ERR_IO when the file
 * cannot be read, GD_ERR_INPUT on any bad line, key or value (err->message
 * names the file, line and key), GD_ERR_NOMEM; *out is then empty and needs
 * no fini. */
GD_API gd_status gd_casefile_load(const char *path, gd_case_list *out, gd_error *err);
/* Frees what gd_casefile_load allocated and empties *list; safe on an
 * empty or finalised list and on NULL. */
GD_API void gd_case_list_fini(gd_case_list *list);

/* The index of the case with this id, or -1. */
GD_API long gd_case_list_find(const gd_case_list *list, const char *id);

/* Where the value of key section_dot_key ("pinion.teeth") of case i came
 * from, for messages about errors found after loading (when the model is
 * resolved): *line is its line in the case file, 0 when the key was not
 * written (its default, or a list without origins); *from_study is true when
 * the line is a list of the case's study (list->cases[i].study). Returns
 * false for an unknown key. */
GD_API bool gd_case_list_origin(const gd_case_list *list, size_t i, const char *section_dot_key,
                                int *line, bool *from_study);

/* Sets one key of spec as a case file would: section_dot_key is
 * "section.key" ("damping.mesh_ratio"), value the text after '='. The same
 * parsing, ranges and SI conversion as the case-file reader (a relative
 * table_file path is taken from spec->source_path's folder). On error spec
 * is unchanged and err says "section.key = value: reason" (with
 * spec->source_path in front when it has one). case.id cannot be set. */
GD_API gd_status gd_casefile_apply_override(gd_case_spec *spec, const char *section_dot_key,
                                            const char *value, gd_error *err);

/* The value of a key in spec as case-file text, in the key's unit
 * ("0.05", "pitch", "true", "auto", "derived" for a mass, inertia or damper
 * left to be derived), into buf[size]. GD_ERR_INPUT for an unknown key. */
GD_API gd_status gd_casefile_format_value(const gd_case_spec *spec, const char *section_dot_key,
                                          char *buf, size_t size, gd_error *err);

/* Whether variation v applies to case c (v->study empty, or c's study). */
GD_API bool gd_sensitivity_variation_applies(const gd_sensitivity_variation *v,
                                             const gd_case_spec *c);

#endif
