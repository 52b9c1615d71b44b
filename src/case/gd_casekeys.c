/* gd_casekeys.c — every key of a case file: its section, the unit in its
 * name, what values it allows, and where it lands in gd_case_spec (SI).
 *
 * README.md's case-file reference is the user's copy of this table; keep the two in step.
 * Units convert here and nowhere else (mm -> m, deg -> rad, um -> m), and
 * ranges are checked in the file's units, so the message repeats what the
 * user wrote. Checks that involve two keys (t_steady_s < t_end_s, the
 * harmonic amplitude below the mean) need the whole file and live in
 * gd_casefile.c.
 *
 * Numbers: strtod must consume the whole value; nan, inf and hexadecimal
 * floats are refused (a case file is decimal text).
 */
#include "gd_casekeys.h"
#include "gd_text_file.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* M_PI is POSIX, not C17. */
#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

typedef enum {
    K_REAL,       /* double */
    K_INT,        /* int */
    K_AUTO_INT,   /* int; "auto" -> 0 */
    K_CHOICE,     /* one of choices[], stored by store_choice */
    K_MODEL,      /* gd_stiffness_model by gd_stiffness_model_parse */
    K_BOOL,       /* true | false */
    K_NOT_BOOL,   /* true | false, stored negated */
    K_TEXT,       /* char[size] */
    K_ID,         /* char[size], id charset */
    K_PATH,       /* char[size], resolved against the case file's folder, readable */
    K_LIST,       /* up to GD_TE_ORDERS_MAX reals (commas or blanks), stored by store_list */
    K_WORD_REAL   /* double, or the word choices[0], stored as 0 */
} key_kind;

typedef enum {
    R_ANY,        /* any finite number */
    R_GT,         /* > lo */
    R_GE,         /* >= lo */
    R_CO,         /* [lo, hi) */
    R_OO,         /* (lo, hi) */
    R_CC          /* [lo, hi] */
} range_kind;

typedef struct {
    gd_casekey_section section;
    const char *name;
    key_kind kind;
    range_kind range;
    double lo, hi;
    double to_si;                  /* SI value = file value * to_si */
    size_t offset, size;           /* of the field in gd_case_spec */
    const char *const *choices;    /* K_CHOICE: NULL-terminated */
    gd_casekey_need need;
} key_desc;

static const char *const projection_names[] = {"pitch", "line_of_action", NULL};
static const char *const method_names[] = {"rk4", "adaptive", NULL};
static const char *const start_names[] = {"static", "zero", NULL};
static const char *const te_source_names[] = {"none", "static_te", "harmonic", "table", NULL};
static const char *const relief_shape_names[] = {"linear", "parabolic", NULL};
static const char *const material_names[] = {"case_hardened", "nitrided", NULL};
static const char *const quality_names[] = {"ML", "MQ", "ME", NULL};
static const char *const estimate_word[] = {"estimate", NULL};
static const char *const material_word[] = {"material", NULL};

#define OFF(m) offsetof(gd_case_spec, m)
#define SZ(m) sizeof(((gd_case_spec *)0)->m)
#define REAL(sec, name, range, lo, hi, to_si, m, need) \
    {sec, name, K_REAL, range, lo, hi, to_si, OFF(m), SZ(m), NULL, need}

/* Both gears have the same keys in their own section. */
#define BODY_KEYS(SEC, G)                                                                   \
    {SEC, "teeth", K_INT, R_CC, 5, 1000, 1, OFF(teeth.G.teeth), SZ(teeth.G.teeth), NULL,    \
     GD_NEED_ALWAYS},                                                                       \
    REAL(SEC, "face_width_mm", R_GT, 0, 0, 1e-3, teeth.G.face_width_m, GD_NEED_ALWAYS),     \
    REAL(SEC, "profile_shift", R_CC, -1, 2, 1, teeth.G.profile_shift, GD_NEED_NO),          \
    REAL(SEC, "addendum_coeff", R_OO, 0, 2, 1, teeth.G.addendum_coeff, GD_NEED_NO),         \
    REAL(SEC, "dedendum_coeff", R_OO, 0, 2, 1, teeth.G.dedendum_coeff, GD_NEED_NO),         \
    REAL(SEC, "bore_diameter_mm", R_GE, 0, 0, 0.5e-3, teeth.G.bore_radius_m, GD_NEED_NO),   \
    REAL(SEC, "density_kg_per_m3", R_GT, 0, 0, 1, G.density_kg_per_m3, GD_NEED_NO),         \
    REAL(SEC, "mass_kg", R_GT, 0, 0, 1, G.mass_kg, GD_NEED_NO),                             \
    REAL(SEC, "inertia_kg_m2", R_GT, 0, 0, 1, G.inertia_kg_m2, GD_NEED_NO),                 \
    REAL(SEC, "support_stiffness_y_N_per_m", R_GT, 0, 0, 1, G.support_k_y_N_per_m,          \
         GD_NEED_ALWAYS),                                                                   \
    REAL(SEC, "support_stiffness_z_N_per_m", R_GT, 0, 0, 1, G.support_k_z_N_per_m,          \
         GD_NEED_ALWAYS),                                                                   \
    REAL(SEC, "support_damping_y_N_s_per_m", R_GE, 0, 0, 1, G.support_c_y_N_s_per_m,        \
         GD_NEED_NO),                                                                       \
    REAL(SEC, "support_damping_z_N_s_per_m", R_GE, 0, 0, 1, G.support_c_z_N_s_per_m,        \
         GD_NEED_NO),                                                                       \
    /* Material and tooth modifications: stiffness.model = potential_energy. */             \
    REAL(SEC, "youngs_modulus_GPa", R_GT, 0, 0, 1e9, stiffness.pe.G.youngs_modulus_Pa,      \
         GD_NEED_NO),                                                                       \
    REAL(SEC, "poisson_ratio", R_CO, 0, 0.5, 1, stiffness.pe.G.poisson_ratio, GD_NEED_NO),  \
    REAL(SEC, "tip_relief_um", R_GE, 0, 0, 1e-6, stiffness.pe.G.tip_relief_m, GD_NEED_NO),  \
    REAL(SEC, "tip_relief_length_mm", R_GT, 0, 0, 1e-3, stiffness.pe.G.tip_relief_length_m, \
         GD_NEED_NO),                                                                       \
    REAL(SEC, "tip_relief_start_diameter_mm", R_GT, 0, 0, 1e-3,                             \
         stiffness.pe.G.tip_relief_start_diameter_m, GD_NEED_NO),                           \
    {SEC, "tip_relief_shape", K_CHOICE, R_ANY, 0, 0, 1, OFF(stiffness.pe.G.tip_relief_shape), \
     SZ(stiffness.pe.G.tip_relief_shape), relief_shape_names, GD_NEED_NO},                  \
    REAL(SEC, "lead_crowning_um", R_GE, 0, 0, 1e-6, stiffness.pe.G.lead_crowning_m,         \
         GD_NEED_NO)

static const key_desc keys[] = {
    {GD_SEC_CASE, "id", K_ID, R_ANY, 0, 0, 1, OFF(id), SZ(id), NULL, GD_NEED_NO},
    {GD_SEC_CASE, "title", K_TEXT, R_ANY, 0, 0, 1, OFF(title), SZ(title), NULL, GD_NEED_NO},

    REAL(GD_SEC_PAIR, "normal_module_mm", R_GT, 0, 0, 1e-3, teeth.normal_module_m,
         GD_NEED_ALWAYS),
    REAL(GD_SEC_PAIR, "normal_pressure_angle_deg", R_OO, 0, 45, DEG,
         teeth.normal_pressure_angle_rad, GD_NEED_NO),
    REAL(GD_SEC_PAIR, "helix_angle_deg", R_CO, 0, 45, DEG, teeth.helix_angle_rad,
         GD_NEED_ALWAYS),
    REAL(GD_SEC_PAIR, "backlash_um", R_GE, 0, 0, 1e-6, backlash_m, GD_NEED_ALWAYS),
    {GD_SEC_PAIR, "projection", K_CHOICE, R_ANY, 0, 0, 1, OFF(projection), SZ(projection),
     projection_names, GD_NEED_NO},

    BODY_KEYS(GD_SEC_PINION, pinion),
    BODY_KEYS(GD_SEC_GEAR, gear),

    REAL(GD_SEC_OPERATION, "pinion_speed_rpm", R_GT, 0, 0, 1, pinion_speed_rpm, GD_NEED_ALWAYS),
    /* Any sign: 0 is an unloaded pair (it rattles in its backlash when
     * excited), < 0 drives the back flanks (coast). */
    REAL(GD_SEC_OPERATION, "pinion_torque_N_m", R_ANY, 0, 0, 1, pinion_torque_N_m,
         GD_NEED_ALWAYS),
    REAL(GD_SEC_OPERATION, "torque_fluctuation_N_m", R_GE, 0, 0, 1, torque_fluctuation_N_m,
         GD_NEED_NO),
    REAL(GD_SEC_OPERATION, "torque_order", R_GT, 0, 0, 1, torque_order, GD_NEED_NO),

    {GD_SEC_STIFFNESS, "model", K_MODEL, R_ANY, 0, 0, 1, OFF(stiffness.model),
     SZ(stiffness.model), NULL, GD_NEED_ALWAYS},
    REAL(GD_SEC_STIFFNESS, "mean_N_per_m", R_GT, 0, 0, 1, stiffness.mean_N_per_m,
         GD_NEED_HARMONIC),
    REAL(GD_SEC_STIFFNESS, "amplitude_N_per_m", R_GE, 0, 0, 1, stiffness.amplitude_N_per_m,
         GD_NEED_HARMONIC),
    REAL(GD_SEC_STIFFNESS, "phase_deg", R_ANY, 0, 0, DEG, stiffness.phase_rad, GD_NEED_NO),
    REAL(GD_SEC_STIFFNESS, "per_length_N_per_m2", R_GE, 0, 0, 1, stiffness.per_length_N_per_m2,
         GD_NEED_NO),
    REAL(GD_SEC_STIFFNESS, "iso_c_m", R_GT, 0, 0, 1, stiffness.c_m, GD_NEED_NO),
    REAL(GD_SEC_STIFFNESS, "iso_c_r", R_GT, 0, 0, 1, stiffness.c_r, GD_NEED_NO),
    {GD_SEC_STIFFNESS, "table_file", K_PATH, R_ANY, 0, 0, 1, OFF(stiffness.table_path),
     SZ(stiffness.table_path), NULL, GD_NEED_TABLE},
    {GD_SEC_STIFFNESS, "slices", K_INT, R_CC, 1, 10000, 1, OFF(stiffness.slices),
     SZ(stiffness.slices), NULL, GD_NEED_NO},

    REAL(GD_SEC_DAMPING, "mesh_ratio", R_CO, 0, 1, 1, mesh_damping_ratio, GD_NEED_NO),
    REAL(GD_SEC_DAMPING, "support_ratio", R_CO, 0, 1, 1, support_damping_ratio, GD_NEED_NO),
    REAL(GD_SEC_DAMPING, "mesh_N_s_per_m", R_GE, 0, 0, 1, mesh_damping_N_s_per_m, GD_NEED_NO),
    {GD_SEC_DAMPING, "in_backlash", K_BOOL, R_ANY, 0, 0, 1, OFF(damping_in_backlash),
     SZ(damping_in_backlash), NULL, GD_NEED_NO},

    {GD_SEC_SOLVER, "method", K_CHOICE, R_ANY, 0, 0, 1, OFF(method), SZ(method), method_names,
     GD_NEED_NO},
    {GD_SEC_SOLVER, "steps_per_mesh_period", K_AUTO_INT, R_GE, 100, 0, 1,
     OFF(steps_per_mesh_period), SZ(steps_per_mesh_period), NULL, GD_NEED_NO},
    REAL(GD_SEC_SOLVER, "t_end_s", R_GT, 0, 0, 1, t_end_s, GD_NEED_NO),
    REAL(GD_SEC_SOLVER, "t_steady_s", R_GE, 0, 0, 1, t_steady_s, GD_NEED_NO),
    REAL(GD_SEC_SOLVER, "rtol", R_GT, 0, 0, 1, rtol, GD_NEED_NO),
    REAL(GD_SEC_SOLVER, "atol", R_GT, 0, 0, 1, atol, GD_NEED_NO),
    {GD_SEC_SOLVER, "start", K_CHOICE, R_ANY, 0, 0, 1, OFF(start), SZ(start), start_names,
     GD_NEED_NO},
    {GD_SEC_SOLVER, "output_stride", K_AUTO_INT, R_GE, 1, 0, 1, OFF(output_stride),
     SZ(output_stride), NULL, GD_NEED_NO},
    /* stored negated: a zeroed spec writes response.csv */
    {GD_SEC_SOLVER, "write_response", K_NOT_BOOL, R_ANY, 0, 0, 1, OFF(omit_response),
     SZ(omit_response), NULL, GD_NEED_NO},

    {GD_SEC_ANALYSIS, "spectrum_periods", K_INT, R_GE, 1, 0, 1, OFF(spectrum_periods),
     SZ(spectrum_periods), NULL, GD_NEED_NO},

    {GD_SEC_EXCITATION, "te_source", K_CHOICE, R_ANY, 0, 0, 1, OFF(te_source), SZ(te_source),
     te_source_names, GD_NEED_NO},
    {GD_SEC_EXCITATION, "te_amplitude_um", K_LIST, R_GE, 0, 0, 1e-6, OFF(te_amplitude_m),
     SZ(te_amplitude_m), NULL, GD_NEED_TE_HARMONIC},
    {GD_SEC_EXCITATION, "te_phase_deg", K_LIST, R_ANY, 0, 0, DEG, OFF(te_phase_rad),
     SZ(te_phase_rad), NULL, GD_NEED_NO},
    {GD_SEC_EXCITATION, "te_table", K_PATH, R_ANY, 0, 0, 1, OFF(te_table_path),
     SZ(te_table_path), NULL, GD_NEED_TE_TABLE},

    /* [rating]: ISO 6336-2/-3 (README.md, case-file reference). The ranges
     * are the formulas' own where they have one (R_z of Y_R_rel_T, the
     * accuracy grades of ISO 1328-1). */
    REAL(GD_SEC_RATING, "application_factor", R_CC, 1, 4, 1, rating.application_factor,
         GD_NEED_NO),
    {GD_SEC_RATING, "material", K_CHOICE, R_ANY, 0, 0, 1, OFF(rating.material),
     SZ(rating.material), material_names, GD_NEED_NO},
    {GD_SEC_RATING, "quality", K_CHOICE, R_ANY, 0, 0, 1, OFF(rating.quality),
     SZ(rating.quality), quality_names, GD_NEED_NO},
    REAL(GD_SEC_RATING, "hardness_HV", R_CC, 100, 1000, 1, rating.hardness_HV, GD_NEED_NO),
    {GD_SEC_RATING, "sigma_H_lim_MPa", K_WORD_REAL, R_CC, 200, 2500, 1,
     OFF(rating.sigma_H_lim_MPa), SZ(rating.sigma_H_lim_MPa), material_word, GD_NEED_NO},
    {GD_SEC_RATING, "sigma_F_lim_MPa", K_WORD_REAL, R_CC, 100, 1000, 1,
     OFF(rating.sigma_F_lim_MPa), SZ(rating.sigma_F_lim_MPa), material_word, GD_NEED_NO},
    REAL(GD_SEC_RATING, "nu_40_mm2_per_s", R_CC, 10, 3200, 1, rating.nu_40_mm2_per_s,
         GD_NEED_NO),
    REAL(GD_SEC_RATING, "Rz_flank_um", R_CC, 0.5, 40, 1, rating.Rz_flank_um, GD_NEED_NO),
    REAL(GD_SEC_RATING, "Rz_root_um", R_CC, 1, 40, 1, rating.Rz_root_um, GD_NEED_NO),
    REAL(GD_SEC_RATING, "required_life_cycles", R_CC, 1, 1e13, 1, rating.required_life_cycles,
         GD_NEED_NO),
    {GD_SEC_RATING, "K_Hbeta", K_WORD_REAL, R_CC, 1, 5, 1, OFF(rating.K_Hbeta),
     SZ(rating.K_Hbeta), estimate_word, GD_NEED_NO},
    REAL(GD_SEC_RATING, "S_H_min", R_CC, 1, 3, 1, rating.S_H_min, GD_NEED_NO),
    REAL(GD_SEC_RATING, "S_F_min", R_CC, 1, 3, 1, rating.S_F_min, GD_NEED_NO),
    {GD_SEC_RATING, "accuracy_grade", K_INT, R_CC, 1, 12, 1, OFF(rating.accuracy_grade),
     SZ(rating.accuracy_grade), NULL, GD_NEED_NO},
    REAL(GD_SEC_RATING, "rack_fillet_radius_coeff", R_CC, 0.1, 0.5, 1,
         rating.rack_fillet_radius_coeff, GD_NEED_NO),
};

#define KEY_COUNT (sizeof keys / sizeof keys[0])
_Static_assert(KEY_COUNT <= GD_CASEKEYS_MAX, "raise GD_CASEKEYS_MAX");

static const char *const section_names[GD_SEC_COUNT] = {
    "case", "pair", "pinion", "gear", "operation", "stiffness", "damping", "solver",
    "analysis", "excitation", "rating",
};

const char *gd_casekeys_section_name(int section)
{
    if (section < 0 || section >= GD_SEC_COUNT)
        return NULL;
    return section_names[section];
}

int gd_casekeys_section_find(const char *name)
{
    for (int s = 0; s < GD_SEC_COUNT; s++)
        if (strcmp(section_names[s], name) == 0)
            return s;
    return -1;
}

size_t gd_casekeys_count(void) { return KEY_COUNT; }

int gd_casekeys_section_of(size_t key)
{
    assert(key < KEY_COUNT);
    return (int)keys[key].section;
}

const char *gd_casekeys_name(size_t key) { return keys[key].name; }
gd_casekey_need gd_casekeys_need(size_t key) { return keys[key].need; }

/* [rating] applies to every case of the file: a study or a sensitivity
 * entry that varied it would rate twins of one solve differently. */
bool gd_casekeys_variable(size_t key)
{
    return !(keys[key].section == GD_SEC_CASE && keys[key].kind == K_ID) &&
           keys[key].section != GD_SEC_RATING;
}

bool gd_casekeys_real(size_t key)
{
    return keys[key].kind == K_REAL && keys[key].section != GD_SEC_RATING;
}

const char *gd_casekeys_word(size_t key)
{
    return keys[key].kind == K_WORD_REAL ? keys[key].choices[0] : NULL;
}

long gd_casekeys_find(int section, const char *name)
{
    for (size_t k = 0; k < KEY_COUNT; k++)
        if ((int)keys[k].section == section && strcmp(keys[k].name, name) == 0)
            return (long)k;
    return -1;
}

/* ---- messages ---------------------------------------------------------- */

static gd_status fail(const gd_casekey_where *w, size_t key, const char *value, gd_status st,
                      gd_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

static gd_status fail(const gd_casekey_where *w, size_t key, const char *value, gd_status st,
                      gd_error *err, const char *fmt, ...)
{
    char why[GD_ERROR_MESSAGE_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    const key_desc *d = &keys[key];
    if (w->study != NULL)
        return gd_error_set(err, st, "%s:%d: study '%s': %s.%s = %s: %s", w->file, w->line,
                            w->study, section_names[d->section], d->name, value, why);
    return gd_error_set(err, st, "%s:%d: %s = %s: %s", w->file, w->line, d->name, value, why);
}

/* The bound part of "must be > 0", "must be in [0, 45)". */
static void describe_range(const key_desc *d, char *out, size_t size)
{
    switch (d->range) {
    case R_ANY: snprintf(out, size, "finite"); break;
    case R_GT: snprintf(out, size, "> %g", d->lo); break;
    case R_GE: snprintf(out, size, ">= %g", d->lo); break;
    case R_CO: snprintf(out, size, "in [%g, %g)", d->lo, d->hi); break;
    case R_OO: snprintf(out, size, "in (%g, %g)", d->lo, d->hi); break;
    case R_CC: snprintf(out, size, "in [%g, %g]", d->lo, d->hi); break;
    }
}

static bool in_range(const key_desc *d, double v)
{
    switch (d->range) {
    case R_ANY: return true;
    case R_GT: return v > d->lo;
    case R_GE: return v >= d->lo;
    case R_CO: return v >= d->lo && v < d->hi;
    case R_OO: return v > d->lo && v < d->hi;
    case R_CC: return v >= d->lo && v <= d->hi;
    }
    return false;
}

/* ---- numbers ----------------------------------------------------------- */

/* A decimal number that strtod consumes entirely. nan/inf parse but are
 * refused by the caller; hexadecimal is refused here. */
static bool parse_real(const char *s, double *out)
{
    if (*s == '\0' || strpbrk(s, "xX") != NULL)
        return false;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        return false;
    *out = v;
    return true;
}

typedef enum { INT_OK, INT_NOT_NUMBER, INT_NOT_INTEGER, INT_TOO_BIG } int_parse;

static int_parse parse_int(const char *s, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end != s && *end == '\0') {
        if (errno == ERANGE)
            return INT_TOO_BIG;
        *out = v;
        return INT_OK;
    }
    double r;
    if (parse_real(s, &r) && isfinite(r))
        return INT_NOT_INTEGER;
    return INT_NOT_NUMBER;
}

static gd_status apply_real(gd_case_spec *spec, size_t key, const char *value,
                            const gd_casekey_where *w, gd_error *err)
{
    const key_desc *d = &keys[key];
    double v;
    if (!parse_real(value, &v))
        return fail(w, key, value, GD_ERR_INPUT, err, "not a number");
    if (!isfinite(v))
        return fail(w, key, value, GD_ERR_INPUT, err, "must be a finite number");
    if (!in_range(d, v)) {
        char bound[96];
        describe_range(d, bound, sizeof bound);
        return fail(w, key, value, GD_ERR_INPUT, err, "must be %s", bound);
    }
    *(double *)(void *)((char *)spec + d->offset) = v * d->to_si;
    return GD_OK;
}

/* The word (stored as 0) or a number in the key's range. */
static gd_status apply_word_real(gd_case_spec *spec, size_t key, const char *value,
                                 const gd_casekey_where *w, gd_error *err)
{
    const key_desc *d = &keys[key];
    double v;
    if (strcmp(value, d->choices[0]) == 0) {
        *(double *)(void *)((char *)spec + d->offset) = 0.0;
        return GD_OK;
    }
    char bound[96];
    describe_range(d, bound, sizeof bound);
    if (!parse_real(value, &v) || !isfinite(v) || !in_range(d, v))
        return fail(w, key, value, GD_ERR_INPUT, err, "must be '%s' or a number %s",
                    d->choices[0], bound);
    *(double *)(void *)((char *)spec + d->offset) = v * d->to_si;
    return GD_OK;
}

static gd_status apply_int(gd_case_spec *spec, size_t key, const char *value,
                           const gd_casekey_where *w, gd_error *err)
{
    const key_desc *d = &keys[key];
    bool automatic = d->kind == K_AUTO_INT;
    if (automatic && strcmp(value, "auto") == 0) {
        *(int *)(void *)((char *)spec + d->offset) = 0;
        return GD_OK;
    }
    char bound[96];
    describe_range(d, bound, sizeof bound);
    long v = 0;
    int_parse p = parse_int(value, &v);
    /* Cap what an int holds: every range here is far inside it. A key with
     * an upper bound of its own names that bound instead (below). */
    if (p == INT_OK && v > 1000000000L && in_range(d, (double)v))
        return fail(w, key, value, GD_ERR_INPUT, err, "too large (at most 1000000000)");
    if (p == INT_OK && v <= 1000000000L && in_range(d, (double)v)) {
        *(int *)(void *)((char *)spec + d->offset) = (int)v;
        return GD_OK;
    }
    if (automatic)
        return fail(w, key, value, GD_ERR_INPUT, err, "must be 'auto' or an integer %s", bound);
    if (p == INT_NOT_NUMBER)
        return fail(w, key, value, GD_ERR_INPUT, err, "not a number");
    if (p == INT_NOT_INTEGER)
        return fail(w, key, value, GD_ERR_INPUT, err, "not an integer");
    return fail(w, key, value, GD_ERR_INPUT, err, "must be an integer %s", bound);
}

/* ---- words ------------------------------------------------------------- */

static void list_words(const char *const *words, char *out, size_t size)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t i = 0; words[i] != NULL && used < size; i++) {
        int n = snprintf(out + used, size - used, "%s%s", i ? ", " : "", words[i]);
        if (n < 0)
            break;
        used += (size_t)n;
    }
}

/* "must be one of a, b, c" and, if a choice is close, "; did you mean 'a'?" */
static gd_status fail_choice(const gd_casekey_where *w, size_t key, const char *value,
                             const char *const *words, gd_error *err)
{
    char all[256];
    list_words(words, all, sizeof all);
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    for (size_t i = 0; words[i] != NULL; i++) {
        size_t dist = gd_casekeys_distance(value, words[i]);
        if (dist < best_d && gd_casekeys_close(value, words[i])) {
            best = words[i];
            best_d = dist;
        }
    }
    if (best != NULL)
        return fail(w, key, value, GD_ERR_INPUT, err, "must be one of %s; did you mean '%s'?",
                    all, best);
    return fail(w, key, value, GD_ERR_INPUT, err, "must be one of %s", all);
}

static gd_status apply_choice(gd_case_spec *spec, size_t key, const char *value,
                              const gd_casekey_where *w, gd_error *err)
{
    const key_desc *d = &keys[key];
    int idx = -1;
    for (int i = 0; d->choices[i] != NULL; i++)
        if (strcmp(d->choices[i], value) == 0)
            idx = i;
    if (idx < 0)
        return fail_choice(w, key, value, d->choices, err);
    switch (d->offset) {
    case OFF(projection):
        spec->projection = idx == 0 ? GD_PROJECTION_PITCH : GD_PROJECTION_LINE_OF_ACTION;
        break;
    case OFF(method):
        spec->method = idx == 0 ? GD_METHOD_RK4 : GD_METHOD_ADAPTIVE;
        break;
    case OFF(start):
        spec->start = idx == 0 ? GD_START_STATIC : GD_START_ZERO;
        break;
    case OFF(te_source):
        spec->te_source = (gd_te_source)idx;   /* te_source_names in enum order */
        break;
    case OFF(stiffness.pe.pinion.tip_relief_shape):
        spec->stiffness.pe.pinion.tip_relief_shape =
            idx == 0 ? GD_RELIEF_LINEAR : GD_RELIEF_PARABOLIC;
        break;
    case OFF(stiffness.pe.gear.tip_relief_shape):
        spec->stiffness.pe.gear.tip_relief_shape =
            idx == 0 ? GD_RELIEF_LINEAR : GD_RELIEF_PARABOLIC;
        break;
    case OFF(rating.material):
        spec->rating.material = idx == 0 ? GD_RATING_CASE_HARDENED : GD_RATING_NITRIDED;
        break;
    case OFF(rating.quality):
        spec->rating.quality = idx == 0 ? GD_RATING_ML : idx == 1 ? GD_RATING_MQ : GD_RATING_ME;
        break;
    default:
        assert(0 && "choice key without a store");
    }
    return GD_OK;
}

static gd_status apply_model(gd_case_spec *spec, size_t key, const char *value,
                             const gd_casekey_where *w, gd_error *err)
{
    gd_stiffness_model m;
    if (gd_stiffness_model_parse(value, &m)) {
        spec->stiffness.model = m;
        return GD_OK;
    }
    const char *names[GD_STIFFNESS_MODEL_LAST + 2];
    int n = 0;
    for (int i = GD_STIFFNESS_HARMONIC; i <= GD_STIFFNESS_MODEL_LAST; i++)
        names[n++] = gd_stiffness_model_name((gd_stiffness_model)i);
    names[n] = NULL;
    return fail_choice(w, key, value, names, err);
}

static gd_status apply_text(gd_case_spec *spec, size_t key, const char *value,
                            const gd_casekey_where *w, gd_error *err)
{
    const key_desc *d = &keys[key];
    size_t len = strlen(value);
    if (d->kind == K_ID) {
        char why[128];
        if (!gd_casekeys_valid_id(value, why, sizeof why))
            return fail(w, key, value, GD_ERR_INPUT, err, "%s", why);
    } else if (len >= d->size) {
        return fail(w, key, value, GD_ERR_INPUT, err, "too long (%zu characters, at most %zu)",
                    len, d->size - 1);
    }
    memcpy((char *)spec + d->offset, value, len + 1);
    return GD_OK;
}

/* A list of up to GD_TE_ORDERS_MAX numbers separated by commas or blanks,
 * one per mesh order 1, 2, 3, ...; each checked as a REAL key is. */
static gd_status apply_list(gd_case_spec *spec, size_t key, const char *value,
                            const gd_casekey_where *w, gd_error *err)
{
    const key_desc *d = &keys[key];
    double v[GD_TE_ORDERS_MAX];
    int n = 0;
    const char *p = value;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (*p == '\0')
            break;
        const char *q = p;
        while (*q != '\0' && *q != ' ' && *q != '\t' && *q != ',')
            q++;
        char word[64];
        const size_t len = (size_t)(q - p);
        if (n == GD_TE_ORDERS_MAX)
            return fail(w, key, value, GD_ERR_INPUT, err,
                        "at most %d values (mesh orders 1 to %d)", GD_TE_ORDERS_MAX,
                        GD_TE_ORDERS_MAX);
        bool number = len < sizeof word;
        if (number) {
            memcpy(word, p, len);
            word[len] = '\0';
            number = parse_real(word, &v[n]);
        }
        if (!number)
            return fail(w, key, value, GD_ERR_INPUT, err, "value %d is not a number", n + 1);
        if (!isfinite(v[n]))
            return fail(w, key, value, GD_ERR_INPUT, err, "value %d must be a finite number",
                        n + 1);
        if (!in_range(d, v[n])) {
            char bound[96];
            describe_range(d, bound, sizeof bound);
            return fail(w, key, value, GD_ERR_INPUT, err, "value %d must be %s", n + 1, bound);
        }
        n++;
        p = q;
    }
    if (n == 0)
        return fail(w, key, value, GD_ERR_INPUT, err, "not a number");
    double *dst = (double *)(void *)((char *)spec + d->offset);
    for (int i = 0; i < GD_TE_ORDERS_MAX; i++)
        dst[i] = i < n ? v[i] * d->to_si : 0.0;
    switch (d->offset) {
    case OFF(te_amplitude_m): spec->te_orders = n; break;
    case OFF(te_phase_rad): spec->te_phases = n; break;
    default: assert(0 && "list key without a count");
    }
    return GD_OK;
}

/* Resolves against the case file's folder and checks that the file can be
 * read now, so that a wrong path is reported with its line, not later by
 * the stiffness module without one. */
static gd_status apply_path(gd_case_spec *spec, size_t key, const char *value,
                            const gd_casekey_where *w, gd_error *err)
{
    const key_desc *d = &keys[key];
    char path[GD_PATH_MAX];
    if (*value == '\0')
        return fail(w, key, value, GD_ERR_INPUT, err, "missing file name");
    int n;
    if (value[0] == '/' || w->dir[0] == '\0')
        n = snprintf(path, sizeof path, "%s", value);
    else
        n = snprintf(path, sizeof path, "%s/%s", w->dir, value);
    if (n < 0 || (size_t)n >= sizeof path || (size_t)n >= d->size)
        return fail(w, key, value, GD_ERR_INPUT, err, "path too long (at most %zu characters)",
                    d->size - 1);
    /* Only opened and examined here (never blocking: a FIFO is refused);
     * the stiffness resolution reads it. */
    FILE *f = NULL;
    char why[160];
    const gd_status ost = gd_text_file_open(path, &f, why, sizeof why);
    if (ost == GD_ERR_IO)
        return fail(w, key, value, GD_ERR_INPUT, err, "cannot open '%s': %s", path, why);
    if (ost != GD_OK)
        return fail(w, key, value, GD_ERR_INPUT, err, "'%s' %s", path, why);
    fclose(f);
    memcpy((char *)spec + d->offset, path, (size_t)n + 1);
    return GD_OK;
}

gd_status gd_casekeys_apply(gd_case_spec *spec, size_t key, const char *value,
                            const gd_casekey_where *where, gd_error *err)
{
    assert(key < KEY_COUNT);
    switch (keys[key].kind) {
    case K_REAL: return apply_real(spec, key, value, where, err);
    case K_WORD_REAL: return apply_word_real(spec, key, value, where, err);
    case K_INT:
    case K_AUTO_INT: return apply_int(spec, key, value, where, err);
    case K_CHOICE: return apply_choice(spec, key, value, where, err);
    case K_MODEL: return apply_model(spec, key, value, where, err);
    case K_BOOL:
    case K_NOT_BOOL:
        if (strcmp(value, "true") == 0 || strcmp(value, "false") == 0) {
            *(bool *)(void *)((char *)spec + keys[key].offset) =
                (value[0] == 't') != (keys[key].kind == K_NOT_BOOL);
            return GD_OK;
        }
        return fail(where, key, value, GD_ERR_INPUT, err, "must be true or false");
    case K_TEXT:
    case K_ID: return apply_text(spec, key, value, where, err);
    case K_PATH: return apply_path(spec, key, value, where, err);
    case K_LIST: return apply_list(spec, key, value, where, err);
    }
    return GD_OK;
}

double gd_casekeys_file_value(const gd_case_spec *spec, size_t key)
{
    const key_desc *d = &keys[key];
    assert(d->kind == K_REAL || d->kind == K_WORD_REAL);
    return *(const double *)(const void *)((const char *)spec + d->offset) / d->to_si;
}

/* ---- suggestions ------------------------------------------------------- */

size_t gd_casekeys_distance(const char *a, const char *b)
{
    /* Three rows of the dynamic-programming table; names are short (a key
     * line is at most 197 characters), so fixed rows suffice. */
    enum { MAXLEN = 200 };
    size_t la = strlen(a), lb = strlen(b);
    if (la >= MAXLEN || lb >= MAXLEN)
        return (size_t)-1;
    size_t r0[MAXLEN + 1], r1[MAXLEN + 1], r2[MAXLEN + 1];
    size_t *prev2 = r0, *prev = r1, *cur = r2;
    for (size_t j = 0; j <= lb; j++)
        prev[j] = j;
    for (size_t i = 1; i <= la; i++) {
        cur[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            size_t v = prev[j] + 1;
            if (cur[j - 1] + 1 < v)
                v = cur[j - 1] + 1;
            if (prev[j - 1] + cost < v)
                v = prev[j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                prev2[j - 2] + 1 < v)
                v = prev2[j - 2] + 1;
            cur[j] = v;
        }
        size_t *t = prev2;
        prev2 = prev;
        prev = cur;
        cur = t;
    }
    return prev[lb];
}

bool gd_casekeys_close(const char *word, const char *name)
{
    /* One edit in 4 letters, at most 3: "pinon" -> "pinion", "helix_angel_deg"
     * -> "helix_angle_deg", but not "foo" -> "gear". */
    size_t len = strlen(name);
    size_t limit = len <= 4 ? 1 : len <= 8 ? 2 : 3;
    size_t d = gd_casekeys_distance(word, name);
    return d > 0 && d <= limit && d < strlen(word);
}

bool gd_casekeys_valid_id(const char *id, char *why, size_t why_size)
{
    size_t len = strlen(id);
    if (len == 0) {
        snprintf(why, why_size, "must not be empty");
        return false;
    }
    if (len >= GD_CASE_ID_MAX) {
        snprintf(why, why_size, "too long (%zu characters, at most %d)", len,
                 GD_CASE_ID_MAX - 1);
        return false;
    }
    if (strcmp(id, ".") == 0 || strcmp(id, "..") == 0) {
        snprintf(why, why_size, "'.' and '..' are not folder names");
        return false;
    }
    for (const char *p = id; *p; p++) {
        char c = *p;
        bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                  c == '.' || c == '_' || c == '-';
        if (!ok) {
            snprintf(why, why_size,
                     "may contain only A-Z a-z 0-9 . _ - (it becomes a folder name)");
            return false;
        }
    }
    return true;
}
