/* gdr_review.h — the design review of a results folder: per case the
 * numbers a reviewer checks first, each judged against the case file's
 * optional [review] limits (README.md, "Design review"), written to
 * DIR/review.csv and DIR/review.json and shown at the top of the report.
 *
 * Every number is read from the case's files, none is solved again:
 *   dynamic factor               summary.json dynamic_factor
 *   max / min mesh force         summary.json steady.F_n_N.max / .min
 *   contact margin               min δ − D (steady.delta_m.min, params.json
 *                                mesh.backlash_half_m), in m, and as a share
 *                                of the mean tooth deflection mean δ − D
 *   contact loss, back side      summary.json contact.loss_fraction, .backside_fraction
 *   periodicity                  summary.json periodicity.class
 *   nearest resonance            modes.json resonances: of the first mesh
 *                                harmonic (h = 1) and of a mode with at least
 *                                1 % of its strain energy in the mesh, the
 *                                speed nearest the operating speed; its
 *                                margin |n_res − n| / n in % (ISO 6336-1's
 *                                resonance ratio N = n / n_E1 uses the same
 *                                first harmonic of the mesh-coupled mode)
 *   smallest safety factors      rating.json (only for a case that has one):
 *                                min over pinion and gear of S_H and of S_F,
 *                                under method B's K_v and under K_v,sim
 *
 * Verdicts ("badges"): a limit L that a value must not exceed (the dynamic
 * factor) passes below 0.9 L, warns in [0.9 L, L] and fails above L; a limit
 * M that a value must reach (the resonance margin) fails below M, warns in
 * [M, 1.1 M) and passes from 1.1 M: warn = within 10 % of the limit. With
 * contact_loss_allowed = false, any contact loss or back-side contact
 * fails, a contact margin below 10 % of the mean deflection warns. The
 * safety factors of a rated case must reach safety_contact_min (S_H) and
 * safety_bending_min (S_F), each the default of gdr_rating_results.h when
 * the file gives none; a rating.json that cannot be read fails. A case's
 * verdict is its worst badge. Without a limit, no badge.
 *
 * Not here: the page around the table (gdr_report.c) and any solving.
 */
#ifndef GDR_REVIEW_H
#define GDR_REVIEW_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/status.h"
#include "gdr_html.h"
#include "gdr_results.h"

struct cJSON;

/* Warn within this share of a limit. */
#define GDR_REVIEW_WARN_BAND 0.10
/* The smallest mesh strain share of a mode whose resonance counts. */
#define GDR_REVIEW_MESH_SHARE_MIN 0.01

typedef enum { GDR_BADGE_NONE, GDR_BADGE_PASS, GDR_BADGE_WARN, GDR_BADGE_FAIL } gdr_badge;

/* "", "pass", "warn", "fail". */
const char *gdr_badge_name(gdr_badge b);

typedef struct {
    bool set;                             /* the case file has [review] */
    double dynamic_factor_max;            /* NaN: no limit */
    double resonance_margin_min_percent;  /* NaN: no limit */
    int contact_loss_allowed;             /* -1: no limit, 0 false, 1 true */
    double safety_contact_min;            /* NaN: not given (a rating gets the default) */
    double safety_bending_min;            /* NaN likewise */
} gdr_review_limits;

/* From report_settings.json's "review" (NULL or null: no limits). */
void gdr_review_limits_from_json(const struct cJSON *settings, gdr_review_limits *out);

typedef struct {
    char case_id[64];
    bool solved;
    double speed_rpm, torque_N_m;
    double dynamic_factor, F_n_max_N, F_n_min_N;
    double contact_margin_m, contact_margin_share;
    double loss_fraction, backside_fraction;
    char periodicity[48];
    double resonance_speed_rpm;           /* NaN: no mesh-coupled resonance */
    double resonance_margin_percent;      /* NaN likewise */
    int resonance_mode;                   /* -1 likewise */
    gdr_badge dynamic_factor_badge, resonance_badge, contact_badge, verdict;
    /* The rating (gdr_review_row_rating): 0 none, 1 read, -1 unreadable. */
    int rating;
    double S_H_min_B, S_F_min_B, S_H_min_sim, S_F_min_sim;   /* NaN: not computed */
    double S_H_limit, S_F_limit;          /* the limits applied; NaN without a rating */
    gdr_badge safety_badge;               /* the worst of the four against the limits */
} gdr_review_row;

/* value must not exceed limit / must reach limit (NaN limit: NONE; NaN
 * value under a limit: FAIL, a number that cannot be checked). */
gdr_badge gdr_review_badge_max(double value, double limit);
gdr_badge gdr_review_badge_min(double value, double limit);
/* allowed -1: NONE; 1: PASS; 0: as the header says. */
gdr_badge gdr_review_badge_contact(int allowed, double loss_fraction, double backside_fraction,
                                   double margin_share);

/* One case's row (a failed case: solved false, numbers NaN, no badges). */
void gdr_review_row_compute(const gdr_case_results *c, const gdr_review_limits *lim,
                            gdr_review_row *row);

/* The limits a rating is judged against: the given ones, else the defaults. */
double gdr_review_safety_contact_limit(const gdr_review_limits *lim);
double gdr_review_safety_bending_limit(const gdr_review_limits *lim);

/* Adds a solved row's rating from the file rating_path (absent: nothing
 * changes): the smallest safety factors, their badge, and the verdict
 * made the worst of it and the row's others. */
void gdr_review_row_rating(const char *rating_path, const gdr_review_limits *lim,
                           gdr_review_row *row);

/* review.csv of rows (header line first, README.md "Design review"). */
void gdr_review_csv(const gdr_review_row *rows, size_t n, gdr_buf *out);
/* review.json of rows (NULL when out of memory). */
struct cJSON *gdr_review_json(const gdr_review_row *rows, size_t n,
                              const gdr_review_limits *lim);

/* Every case's row, res->count of them, into *rows (malloc'd, caller
 * frees); NULL when out of memory or no cases. */
gdr_review_row *gdr_review_rows(const gdr_results *res, const gdr_review_limits *lim);

/* DIR/review.csv and DIR/review.json, atomically; *failed (may be NULL)
 * the number of cases whose verdict is fail. */
gd_status gdr_review_write(const gdr_results *res, size_t *failed, gd_error *err);

#endif
