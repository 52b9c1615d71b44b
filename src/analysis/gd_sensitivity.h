/* gd_sensitivity.h — one-at-a-time sensitivity of a case's headline figures
 * to its assumptions: the base case and, for each variation (one or more
 * case-file keys changed together, gd_sensitivity_variation of
 * gd_casefile.h), the same case with those keys changed, solved, and its
 * figures compared to the base's. The variations come from the case file's
 * [sensitivity] sections (README.md's case-file reference).
 *
 * Headline figures (GD_HEADLINE_LIST, over the steady window t >= t_steady):
 *   amplitude_y_p_m, amplitude_z_p_m, amplitude_theta_p_rad, amplitude_delta_m
 *       half the steady p2p ("amplitude" as the report measures it),
 *   p2p_F_n_N   the steady p2p of the mesh force,
 *   mean_F_z_N  the steady mean of the axial force,
 *   dynamic_factor, loss_fraction   as in summary.json.
 * change = varied - base; rel_change = change / |base|, and null in JSON
 * (NaN here) when base = 0 (a loss fraction of 0 that becomes 0.1 has no
 * relative change: read change) or when base is round-off: an amplitude
 * or p2p at most GD_SENSITIVITY_LEVEL_FLOOR = 1e-6 of its signal's level
 * max(|min|, |max|) (the floor of the audit's comparisons, gd_audit.h). A
 * case at rest (constant mesh stiffness from the static start) has
 * amplitudes of ~1e-16 of the level; divided by them any variation reads
 * as a change of order 1 .. 1e10, and would be max_abs_rel_change.
 *
 * A variation that fails (it diverges, or resolves to an invalid model) is
 * not an error of the run: its row carries the status and message and NaN
 * figures, since "this assumption breaks the solve" is itself a finding.
 * An error of the base case fails the run.
 *
 * sensitivity.json:
 *   {"cases": [{"id": "helix-18",
 * *               "base": {"amplitude_y_p_m": .., ... every headline figure},
 *               "variations": [{"text": "damping.mesh_ratio = 0.10",
 *                               "line": 101, "study": "",
 *                               "keys": [{"key": "damping.mesh_ratio",
 *                                         "base": "0.05", "value": "0.10"}, ...],
 *                               "figures": {...}, "change": {...},
 *                               "rel_change": {...},          (null where base = 0 or round-off)
 *                               "max_abs_rel_change": ..,      (over the finite ones)
 *                               "status": "ok" | "error", "message": "..",   (on error)
 *                               }, ...]}, ...],
 *    "figures": ["amplitude_y_p_m", ...],        the keys, in order
 *    "definition": "one at a time: ..."}
 *   Numbers that are not finite are null; the others read back to the same
 *   double (gd_json.h).
 */
#ifndef GD_SENSITIVITY_H
#define GD_SENSITIVITY_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/response.h"
#include "geardyn/status.h"
#include "geardyn/summary.h"

#define GD_SENSITIVITY_LEVEL_FLOOR 1e-6

#define GD_HEADLINE_LIST(X)                            \
    X(GD_HL_AMP_Y_P, "amplitude_y_p_m")                \
    X(GD_HL_AMP_Z_P, "amplitude_z_p_m")                \
    X(GD_HL_AMP_TH_P, "amplitude_theta_p_rad")         \
    X(GD_HL_AMP_DELTA, "amplitude_delta_m")            \
    X(GD_HL_P2P_F_N, "p2p_F_n_N")                      \
    X(GD_HL_MEAN_F_Z, "mean_F_z_N")                    \
    X(GD_HL_DYNAMIC_FACTOR, "dynamic_factor")          \
    X(GD_HL_LOSS_FRACTION, "loss_fraction")

typedef enum {
#define GD_HL_ENUM(name, key) name,
    GD_HEADLINE_LIST(GD_HL_ENUM)
#undef GD_HL_ENUM
    GD_HEADLINE_COUNT
} gd_headline;

/* The JSON key of a figure; a static string. */
const char *gd_headline_name(gd_headline h);

/* The headline figures of a solved case into out[GD_HEADLINE_COUNT]. */
void gd_sensitivity_headline(const gd_model *m, const gd_response *r,
                             double out[GD_HEADLINE_COUNT]);

typedef struct {
    gd_sensitivity_variation variation;                   /* a copy */
    char base_value[GD_SENSITIVITY_MAX_KEYS][GD_SENSITIVITY_VALUE_MAX];   /* per key */
    double figures[GD_HEADLINE_COUNT];
    double change[GD_HEADLINE_COUNT];
    double rel_change[GD_HEADLINE_COUNT];                  /* NaN where base = 0 */
    double max_abs_rel_change;                             /* over the finite ones; NaN if none */
    gd_status status;                                      /* GD_OK, or why it failed */
    char message[GD_ERROR_MESSAGE_MAX];
    double seconds;                                        /* resolve + solve + figures */
} gd_sensitivity_row;

typedef struct {
    char case_id[GD_CASE_ID_MAX];
    double base[GD_HEADLINE_COUNT];
    double base_floor[GD_HEADLINE_COUNT];                  /* |base| <= this: no rel_change */
    size_t n_rows;
    gd_sensitivity_row *rows;                              /* owned */
    double seconds;                                        /* the whole run */
} gd_sensitivity_result;

/* Runs base and each of the n variations (all of them: the caller filters)
 * into *out (owned: gd_sensitivity_result_fini). Fails only on the base
 * case (resolve, solve) or memory; then *out is empty. Writes no files. */
gd_status gd_sensitivity_run(const gd_case_spec *base, const gd_sensitivity_variation *v,
                             size_t n, gd_sensitivity_result *out, gd_error *err);

/* The run for case `case_id` of a loaded case file, with the variations
 * that apply to it (gd_sensitivity_variation_applies). GD_ERR_INPUT when
 * there is no such case. */
gd_status gd_sensitivity_run_case(const gd_case_list *list, const char *case_id,
                                  gd_sensitivity_result *out, gd_error *err);

/* The same two with the variations solved in `lanes` lanes of the batched
 * RK4 (gd_solve_batch; 0 the default, 1 each alone, which the two above
 * do): up to 8 variations at a time, the same rows to the bit. */
gd_status gd_sensitivity_run_lanes(const gd_case_spec *base, const gd_sensitivity_variation *v,
                                   size_t n, int lanes, gd_sensitivity_result *out,
                                   gd_error *err);
gd_status gd_sensitivity_run_case_lanes(const gd_case_list *list, const char *case_id,
                                        int lanes, gd_sensitivity_result *out, gd_error *err);

/* gd_sensitivity_run_case_lanes with the base case's figures taken from
 * *solved instead of a solve of its own (NULL: solved here, which is
 * gd_sensitivity_run_case_lanes): the summary of the case's spec as
 * list holds it, solved and summarised as summary.json is (gd_summary_acc
 * over a gd_solve_stream or gd_solve_batch solve: the bits of the base
 * solve here), so that a study that has solved the case does not solve it
 * again. The same result to the bit. */
gd_status gd_sensitivity_run_case_solved(const gd_case_list *list, const char *case_id,
                                         int lanes, const gd_summary *solved,
                                         gd_sensitivity_result *out, gd_error *err);

void gd_sensitivity_result_fini(gd_sensitivity_result *r);

/* sensitivity.json as a cJSON tree (caller owns), NULL when out of memory;
 * and the file DIR/sensitivity.json written atomically. */
cJSON *gd_sensitivity_json(const gd_sensitivity_result *results, size_t n);
gd_status gd_sensitivity_write_json(const char *dir, const gd_sensitivity_result *results,
                                    size_t n, gd_error *err);

#endif
