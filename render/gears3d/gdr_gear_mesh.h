/* gdr_gear_mesh.h — one helical involute gear as a triangle mesh, built from
 * the pair's resolved geometry (gd_geometry.h), for the OSMesa frames.
 *
 * The transverse tooth (ISO 21771 notation):
 *   - flanks: true involutes of the base circle, polar angle
 *       theta(r) = +-(psi_b - inv(alpha(r))),  alpha(r) = acos(r_b / r),
 *     psi_b the half tooth angle on the base circle,
 *       psi_b = pi/(2z) + inv(alpha_t) + 2 x tan(alpha_n)/z - j_bt/(4 r_b),
 *     the last term sharing the transverse backlash j_bt = j_bn / cos(beta_b)
 *     equally between the two gears (each flank recedes j_bt/4 along the
 *     line of action); j_bn is the case's total backlash 2D, read as the
 *     normal backlash along the line of action (the direction of delta);
 *   - below the base circle (r_f < r_b, the paper's pinion) a radial line;
 *   - root fillet: a circular arc of radius rho = 0.38 m_n (the basic rack's
 *     tip radius rho_fP) tangent to the flank and to the root circle. This is
 *     an approximation of the generated trochoid, not the trochoid itself;
 *     rho shrinks when the space is too narrow for it;
 *   - tip land: an arc of the tip circle.
 * Helix: the transverse section at axial z is turned by z tan(beta)/r
 * (the pinion right-hand, the wheel left-hand, so that they mesh).
 *
 * Frames: the gear's own frame has its axis along z, z = 0 mid-face, tooth 0
 * centred on +x at z = 0. In the outline the tooth's counter-clockwise side
 * flank (polar angle +psi_b - inv) is GDR_PART_FLANK_CCW; with the pinion
 * turning counter-clockwise it is the drive flank of both gears.
 *
 * Normals are smooth across each flank-fillet-root patch (tangent there by
 * construction) and sharp at the tip edges, the end faces and the bore.
 */
#ifndef GDR_GEAR_MESH_H
#define GDR_GEAR_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "geardyn/geometry.h"
#include "geardyn/status.h"

typedef enum { GDR_GEAR_PINION = 0, GDR_GEAR_WHEEL = 1 } gdr_gear_which;

typedef enum {
    GDR_PART_END = 0,      /* end faces z = +-b/2 */
    GDR_PART_FLANK_CCW,    /* counter-clockwise-side flank (drive) */
    GDR_PART_FLANK_CW,     /* clockwise-side flank (coast) */
    GDR_PART_FILLET,       /* root fillet arc */
    GDR_PART_ROOT,         /* root circle arc */
    GDR_PART_TIP,          /* tip land */
    GDR_PART_BORE
} gdr_mesh_part;

/* One gear's transverse tooth form (SI, radians). */
typedef struct {
    int teeth;
    double reference_radius_m, base_radius_m, tip_radius_m, root_radius_m;
    double half_base_angle_rad;     /* psi_b, thinned by the backlash share */
    double half_base_angle_nominal_rad; /* psi_b without backlash */
    double twist_rad_per_m;         /* section turn per axial metre: +-tan(beta)/r */
    double face_width_m;
    double bore_radius_m;           /* 0: solid blank */
    double fillet_radius_m;         /* rho asked; the built one may be smaller */
} gdr_gear_form;

/* Mesh density: points per patch of one transverse tooth, sections across
 * the face. The default (gdr_mesh_density_default) keeps a 48-frame 800x600
 * supersampled animation of the paper's pair within a few seconds. */
typedef struct {
    int flank_points;     /* along each involute flank, >= 3 */
    int fillet_points;    /* along each fillet arc, >= 2 */
    int root_points;      /* along each half root arc, >= 2 */
    int tip_points;       /* along the tip land, >= 2 */
    int face_sections;    /* intervals across the face width, >= 1 */
    int bore_points;      /* around the bore, >= 8 */
} gdr_mesh_density;

void gdr_mesh_density_default(gdr_mesh_density *d);

/* The density of the animation's overview (both gears whole at 800x600):
 * 6 points a flank and 4 face sections instead of 9 and 8, the rest as
 * the default. Measured on the paper's pair (48 frames, 4x multisampling):
 * 23 904 triangles instead of 51 344, about a quarter less rasterising
 * CPU, frames differing by a mean of 0.009 and at most 84 of 255 per
 * channel, 0.017 % of the bytes by more than 16 (silhouette pixels of the
 * tooth tips). The close view keeps the default: its sections' outlines
 * would show the coarser flanks. (Since the end faces became a band and a
 * disc, gdr_gear_mesh.c, the counts are 20 948 and 47 212.) */
void gdr_mesh_density_overview(gdr_mesh_density *d);

/* Fills *out for one gear of the pair. backlash_normal_m is j_bn (the
 * case's backlash_m, total); bore_radius_m overrides the tooth data's bore
 * when > 0 (the renderer's display bore for solid blanks). Fails
 * (GD_ERR_INPUT) on forms that cannot be built: tip below base circle,
 * teeth thinner than zero at the tip. */
gd_status gdr_gear_form_init(const gd_pair_teeth *t, const gd_pair_geometry *g,
                             gdr_gear_which which, double backlash_normal_m,
                             double bore_radius_m, gdr_gear_form *out, gd_error *err);

/* One point of the transverse outline: position, unit tangent in the
 * direction of travel (counter-clockwise around the gear), its part. */
typedef struct {
    double x, y, tx, ty;
    gdr_mesh_part part;
} gdr_outline_point;

/* The outline of tooth 0 from polar angle -pi/z to +pi/z, counter-clockwise,
 * as three patches: clockwise side (root, fillet, flank up to the tip
 * corner), tip land, counter-clockwise side (tip corner down to root).
 * Patch p holds points [begin[p], begin[p] + count[p]); the tip corners are
 * repeated in both adjacent patches (sharp edges). */
typedef struct {
    gdr_outline_point *pt;     /* owned */
    size_t n;
    size_t begin[3], count[3];
    double fillet_radius_m;    /* rho actually built */
    double fillet_tangent_radius_m; /* where the fillet meets the flank */
} gdr_tooth_outline;

gd_status gdr_tooth_outline_init(const gdr_gear_form *f, const gdr_mesh_density *d,
                                 gdr_tooth_outline *out, gd_error *err);
void gdr_tooth_outline_fini(gdr_tooth_outline *o);

/* Triangle mesh in the gear's frame (float: it goes to OpenGL). */
typedef struct {
    size_t n_vertices, n_triangles;
    float *position;      /* [3 n_vertices], m */
    float *normal;        /* [3 n_vertices], unit, outward from the material */
    uint8_t *part;        /* [n_vertices], gdr_mesh_part */
    int16_t *tooth;       /* [n_vertices], tooth index, -1 for end faces and bore */
    uint32_t *index;      /* [3 n_triangles] */
} gdr_mesh;

/* Builds the whole gear. On success *out owns memory (gdr_mesh_fini). */
gd_status gdr_gear_mesh_build(const gdr_gear_form *f, const gdr_mesh_density *d,
                              gdr_mesh *out, gd_error *err);
void gdr_mesh_fini(gdr_mesh *m);

/* Polar angle (gear frame, tooth 0, z = 0) of the counter-clockwise-side
 * flank at radius r in [r_b, r_a]: psi_b - inv(acos(r_b / r)). */
double gdr_gear_flank_angle(const gdr_gear_form *f, double r_m);

#endif
