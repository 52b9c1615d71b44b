/* gd_model_rhs.h — the generic right-hand side with the mesh direction
 * v = d delta / dq handed in (gd_model_mesh_direction of the same model),
 * for an integrator that calls it many times: v depends only on the helix
 * angle, so the cos and sin gd_model_rhs takes at every call are taken
 * once. gd_model_rhs is this with v computed, so both give the same bits.
 * Not public: the public entry stays gd_model_rhs (geardyn/model.h).
 */
#ifndef GD_MODEL_RHS_H
#define GD_MODEL_RHS_H

#include "geardyn/model.h"

/* gd_model_rhs(t, y, dydt, m) with v = gd_model_mesh_direction(m). Returns 0. */
int gd_model_rhs_along(const gd_model *m, const double v[GD_DOF], double t, const double *y,
                       double *dydt);

#endif
