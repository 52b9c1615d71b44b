/* gd_rating_output.h — rating.json of a case whose file has a [rating]
 * section (README.md, Output files): the ISO 6336-2/-3 rating of the
 * solved case with method B's K_v and the simulated K_v,sim, and the
 * rating input built from a resolved model.
 */
#ifndef GD_RATING_OUTPUT_H
#define GD_RATING_OUTPUT_H

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/rating.h"
#include "geardyn/status.h"

/* The rating input of model m: its torque and speed, the [rating] spec,
 * the reduced mass from its inertias (m* = J / (r_b^2 b)), the deviations
 * from the accuracy grade, C_a = the larger tip relief of the two gears
 * (0: running-in C_ay), C_M of its stiffness spec, the bores. */
void gd_rating_output_input(const gd_model *m, gd_rating_input *out);

/* Whether m can be rated at all (the range checks and the root factors,
 * with K_v,sim = 1): called before the solve, so that a case outside the
 * formulas is refused before its time is spent. GD_OK without [rating]. */
gd_status gd_rating_output_check(const gd_model *m, gd_error *err);

/* Writes DIR/rating.json for m with K_v,sim = k_v_sim; nothing (GD_OK)
 * when m's file has no [rating]. */
gd_status gd_rating_output_write(const char *dir, const gd_model *m, double k_v_sim,
                                 gd_error *err);

/* The same with K_v,sim = dynamic_factor of DIR/summary.json (a twin's
 * folder, whose summary is a copy). */
gd_status gd_rating_output_write_from_summary(const char *dir, const gd_model *m,
                                              gd_error *err);

/* The rating of sweep s's point at swept_value (the base case with the
 * swept key set to it, resolved) with K_v,sim = k_v_sim. */
gd_status gd_rating_output_sweep_point(const gd_sweep_spec *s, double swept_value,
                                       double k_v_sim, gd_rating_result *out, gd_error *err);

#endif
