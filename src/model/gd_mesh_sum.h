/* gd_mesh_sum.h — the order in which every path of the solver forms the
 * mesh deflection delta = v . q (and delta' = v . u) and the forces on the
 * supported coordinates, so that the generic right-hand side, the RK4 hot
 * loop, its SIMD lanes, the rows and the analyses that recompute delta from
 * a state all give the same bits.
 *
 * Why these orders and not index order: an RK4 stage waits on one chain of
 * dependent operations, a -> u + h/2 a -> v . u -> F_n -> a (README
 * "Speed"). Summed in index order, v . x is five dependent additions on
 * that chain; as the tree below it is three, the products being
 * independent. Likewise the force on y or z, -(c u + k q) - F_n v, takes
 * the newest value F_n in its last subtraction, where -F_n v - c u - k q
 * would wait two subtractions for it. Both are the same sums, rounded in
 * another order: a change of the last bits, not of the model.
 *
 * Macros, not functions: the SIMD lanes (gd_rk4_batch_lanes.h) apply them
 * to GCC vector types as well as to doubles.
 */
#ifndef GD_MESH_SUM_H
#define GD_MESH_SUM_H

/* v . x over the six coordinates, as ((v0 x0 + v1 x1) + (v2 x2 + v3 x3))
 * + (v4 x4 + v5 x5). */
#define GD_MESH_DOT(v0, v1, v2, v3, v4, v5, x0, x1, x2, x3, x4, x5)                       \
    ((((v0) * (x0) + (v1) * (x1)) + ((v2) * (x2) + (v3) * (x3)))                            \
     + ((v4) * (x4) + (v5) * (x5)))

/* GD_MESH_DOT of the arrays v and x. */
#define GD_MESH_DOT_ARRAY(v, x)                                                             \
    GD_MESH_DOT((v)[0], (v)[1], (v)[2], (v)[3], (v)[4], (v)[5], (x)[0], (x)[1], (x)[2],     \
                (x)[3], (x)[4], (x)[5])

/* The force on a supported coordinate (y or z of a body): its support's
 * spring k and damper c at q, u, and the mesh force F_n along its
 * component v of the mesh direction. */
#define GD_MESH_SUPPORTED_FORCE(FN, v, c, u, k, q) (-((c) * (u) + (k) * (q)) - (FN) * (v))

#endif
