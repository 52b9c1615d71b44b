/* gdr_gl_frame.h — off-screen OpenGL frames through OSMesa (llvmpipe, no
 * display, no GPU; OpenGL 4.5 in Mesa 22): a compatibility-profile
 * context from OSMesaCreateContextAttribs, GLSL per-pixel lighting
 * (Blinn-Phong, a key and a fill light fixed to the camera), meshes held in
 * vertex buffers, contact-line tubes drawn solid where visible and dashed
 * (a screen-space checker of bright fragments) where a tooth hides them, anti-aliasing by supersampling (render at s
 * times the size, box-filter down), RGBA read back top row first.
 *
 * One gdr_gl owns one OSMesa context and makes it current on the calling
 * thread for each call; it is not thread-safe.
 */
#ifndef GDR_GL_FRAME_H
#define GDR_GL_FRAME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "geardyn/status.h"
#include "gdr_gear_mesh.h"

#define GDR_GL_MAX_MESHES 4

typedef struct gdr_gl gdr_gl;

/* width x height output pixels; supersample 1..4 (s x s samples a pixel);
 * background RGB in [0, 1]. With multisampling only the rectangle the
 * frame's meshes and tubes can cover is resolved, the rest cleared to the
 * background (the same bytes: gdr_gl_frame.c); resolve_whole resolves
 * every pixel (for the tests that compare the two). */
typedef struct {
    int width, height;
    int supersample;
    float background[3];
    bool resolve_whole;
} gdr_gl_config;

/* On success *out is owned by the caller (gdr_gl_free). Fails with
 * GD_ERR_NUMERIC naming what OSMesa or the GLSL compiler said. */
gd_status gdr_gl_alloc(const gdr_gl_config *cfg, gdr_gl **out, gd_error *err);
void gdr_gl_free(gdr_gl *gl);

/* Copies the mesh into vertex buffers of slot 0..GDR_GL_MAX_MESHES-1. */
gd_status gdr_gl_set_mesh(gdr_gl *gl, int slot, const gdr_mesh *m, gd_error *err);

typedef struct {
    float eye[3], target[3], up[3];   /* m */
    float fovy_deg;
    float near_m, far_m;
} gdr_camera;

/* One drawn mesh: the slot, its model matrix (column-major 4x4, as OpenGL
 * and cglm store it), its colour, and up to two cut-away planes in world
 * coordinates (a, b, c, d): only a x + b y + c z + d >= 0 is drawn, the cut
 * shown as a hatched section; all zero: no cut. */
typedef struct {
    int slot;
    float model[16];
    float rgb[3];
    float clip[2][4];
} gdr_gl_instance;

/* Non-indexed triangles with a colour per vertex (the contact tubes), in
 * world coordinates. Storage owned by the caller. */
typedef struct {
    float *position, *normal, *rgb;  /* [3 capacity] each */
    size_t n_vertices, capacity;
    int show_hidden;                 /* parts behind a surface drawn dashed (init: 1) */
    double hidden_margin_m;          /* ... only where behind it by more than this
                                      * (at the camera's target distance; init 0), so that
                                      * a tube half sunk in a flank is not dashed over */
} gdr_gl_overlay;

/* Allocates room for `tubes` tubes of `sides` sides. Owned: _fini. */
gd_status gdr_gl_overlay_init(gdr_gl_overlay *o, size_t tubes, int sides, gd_error *err);
void gdr_gl_overlay_fini(gdr_gl_overlay *o);
/* Appends a closed-sided cylinder from p0 to p1 (nothing if it is full). */
void gdr_gl_overlay_add_tube(gdr_gl_overlay *o, const double p0[3], const double p1[3],
                             double radius_m, int sides, const float rgb[3]);

/* Rotation by angle about z, then translation: the pose of a gear. */
void gdr_gl_model_matrix(float m[16], double angle_rad, double tx_m, double ty_m, double tz_m);

/* Renders the instances and the overlay (may be NULL) and writes
 * width x height RGBA (4 bytes a pixel, top row first, opaque) into rgba. */
gd_status gdr_gl_render(gdr_gl *gl, const gdr_camera *cam, const gdr_gl_instance *inst,
                        int n_inst, const gdr_gl_overlay *overlay, uint8_t *rgba,
                        gd_error *err);

/* What the context is (GL_RENDERER and GL_VERSION), for reports. */
const char *gdr_gl_renderer(const gdr_gl *gl);

#endif
