/* gdr_rating_results.h — the load-capacity rating files of a results
 * folder read back from disk, as the study writes them for a case file
 * with a [rating] section (README.md, "Output files"):
 *   OUT/<case>/rating.json   one case's ISO 6336 rating (ISO 6336-1/-2/-3,
 *                            method B): the operating point, the factors,
 *                            the permissible stresses per wheel, and the
 *                            stresses and safety factors under two dynamic
 *                            factors, ISO 6336-1 method B's K_v and the
 *                            simulated K_v,sim
 *   OUT/<sweep>/rating.csv   per sweep point K_v and the safety factors
 *                            S_H, S_F of pinion and gear under both
 *
 * Strict like the sweep reader: a wrong header, a row out of order, a key
 * of the wrong type gives one error naming the file and the line or key.
 * A number may be JSON null (an empty CSV cell): not computed, NaN here.
 * Nothing is rated here: the report and the figures show these numbers
 * as read (the rating itself is src/'s).
 *
 * The minimum safety factors a review applies when the case file gives
 * none ([review] safety_contact_min, safety_bending_min) are here too, so
 * that the figures and the report's chapter use the same ones.
 */
#ifndef GDR_RATING_RESULTS_H
#define GDR_RATING_RESULTS_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/status.h"
#include "gdr_sweep_results.h"

struct cJSON;

/* S_H >= 1.0 and S_F >= 1.4: the minimum safety factors commonly
 * required of industrial gears. ISO 6336-1 leaves the minimum safety
 * factors to agreement between manufacturer and purchaser; these are the
 * figures commonly required in gear-design practice, applied only when
 * the case file gives no limits (the report's chapter says so). */
#define GDR_RATING_SAFETY_CONTACT_DEFAULT 1.0
#define GDR_RATING_SAFETY_BENDING_DEFAULT 1.4

/* The limits report_settings.json's "review" gives (its keys
 * safety_contact_min, safety_bending_min), each the default above when
 * absent or null; *given (may be NULL) whether the file gave each. */
void gdr_rating_limits_from_settings(const struct cJSON *settings, double *contact_min,
                                     double *bending_min, bool given[2]);

/* Stresses and safety factors of one wheel under one K_v. */
typedef struct {
    double sigma_H0_MPa, sigma_H_MPa, S_H;
    double sigma_F0_MPa, sigma_F_MPa, S_F;
} gdr_rating_stress;

/* "dynamic"."method_B" or "dynamic"."simulated". */
typedef struct {
    bool present;                  /* simulated may be absent or null */
    double K_v, K_Halpha, K_Falpha;
    char definition[512];          /* the simulated K_v's, "" for method B */
    gdr_rating_stress wheel[2];    /* [0] pinion, [1] gear */
} gdr_rating_kv;

typedef struct {
    struct cJSON *json;            /* the whole file (owned): factors, pinion, gear */
    char case_id[64];
    char standard[256];
    double torque_N_m, pinion_speed_rpm, F_t_N, v_m_per_s, u;
    gdr_rating_kv method_B, simulated;
} gdr_rating;

/* Reads path (a rating.json). On failure *out is left empty
 * (gdr_rating_fini is still safe). */
gd_status gdr_rating_load(const char *path, gdr_rating *out, gd_error *err);
void gdr_rating_fini(gdr_rating *r);

/* Whether path names an existing file (the rating is optional). */
bool gdr_rating_file_exists(const char *path);

/* The safety factors of rating.csv, in its column order. */
enum {
    GDR_RS_H_PINION_B, GDR_RS_H_GEAR_B, GDR_RS_F_PINION_B, GDR_RS_F_GEAR_B,
    GDR_RS_H_PINION_SIM, GDR_RS_H_GEAR_SIM, GDR_RS_F_PINION_SIM, GDR_RS_F_GEAR_SIM,
    GDR_RS_COUNT
};

typedef struct {
    gdr_sweep_dir direction;
    size_t index;
    double pinion_speed_rpm, K_v_B, K_v_sim;
    double S[GDR_RS_COUNT];
} gdr_rating_point;

/* rating.csv: up rows (index 0, 1, ...) before down rows (0, 1, ...). */
typedef struct {
    size_t n;
    gdr_rating_point *pt;          /* [n], owned */
} gdr_rating_sweep;

gd_status gdr_rating_sweep_load(const char *path, gdr_rating_sweep *out, gd_error *err);
/* Every row of r (read from path) names a point of sweep s, its direction
 * and index, at that point's pinion speed (to 1e-9 relative); else
 * GD_ERR_INPUT "PATH:LINE: no up point 7 in sweep.csv" or "PATH:LINE:
 * pinion_speed_rpm X is not sweep.csv's Y of that point". */
gd_status gdr_rating_sweep_match(const gdr_rating_sweep *r, const gdr_sweep *s,
                                 const char *path, gd_error *err);
void gdr_rating_sweep_fini(gdr_rating_sweep *s);

#endif
