/* gdr_animation.h — animated tooth contact of one solved case:
 * 3D frames of the meshing pair (OSMesa), the same instants in the plane of
 * action (cairo), an animated WebP for slides, and frames.json for the
 * report's player.
 *
 * Frame i shows the state at t_i = t_0 + i * periods * T_m / frames, t_0
 * the first steady row: the pinion at its nominal angle 2 pi t / (z_p T_m)
 * plus theta_p(t), the wheel at its nominal angle (opposite sense, ratio
 * z_p / z_g) plus theta_g(t) (the model measures both in each gear's own
 * sense of rotation), the contact lines where the plane-of-action model puts
 * them at tau = t / T_m (the origin of gd_contact_length), coloured by the
 * load per unit length F_n(t) / L(t); |delta| <= D is drawn as no contact
 * (grey lines), delta < -D on the coast flanks. Signals between response
 * rows are interpolated linearly.
 *
 * Nominal placement: the wheel's angle is chosen so that the un-thinned
 * teeth would mesh without backlash; the thinned teeth then have D of
 * normal clearance on each side, and the vibratory theta (which contains
 * delta = D + F/k at rest) closes the drive side, as the model says.
 */
#ifndef GDR_ANIMATION_H
#define GDR_ANIMATION_H

#include <stdbool.h>
#include <stdint.h>

#include "geardyn/model.h"
#include "geardyn/response.h"
#include "geardyn/status.h"
#include "gdr_gear_mesh.h"
#include "gdr_plane_of_action.h"

typedef enum {
    GDR_VIEW_MESH = 0,      /* close on the mesh zone, from off the plane of action,
                             * wheel cut along it (gdr_animation.c says why) */
    GDR_VIEW_OVERVIEW = 1   /* both gears whole, fitted to the frame, named (default) */
} gdr_view;

typedef struct {
    int frames;                  /* default 48 */
    int width, height;           /* default 800 x 600 */
    int supersample;             /* 1..4, default 2 */
    double periods;              /* mesh periods spanned by the frames, default 1 */
    gdr_view view;
    double view_dir[3];          /* from the target towards the eye; all 0: the view's default */
    double view_zoom;            /* > 1 closer; 0: 1 */
    gdr_mesh_density density;    /* the close view's (GDR_VIEW_MESH) gears, default gdr_mesh_density_default */
    /* the overview's (GDR_VIEW_OVERVIEW) gears, default gdr_mesh_density_overview:
     * whole gears a few hundred pixels across need fewer points than the
     * close view's teeth (README, Speed, gives the measured difference) */
    gdr_mesh_density overview_density;
    double display_bore_ratio;   /* bore drawn as this fraction of r_f when the case has none; default 0.45 */
    int fps;                     /* animated file frame rate, default 16 */
    float webp_quality;          /* 0..100, default 80 */
    bool write_webp;             /* default true */
    bool write_poa;              /* default true */
    /* default true: frame i's PNGs and WebP frame are encoded on a second
     * thread while frame i + 1 renders; false: one after the other on the
     * calling thread. The files are the same bytes either way. */
    bool encode_beside;
    /* default false: the 3D frame's multisample resolve only where the
     * gears and lines can be (gdr_gl_config.resolve_whole); true: every
     * pixel. The same bytes either way (test_anim_frame_cost). */
    bool resolve_whole;
} gdr_animate_options;

void gdr_animate_options_default(gdr_animate_options *opt);

/* Wall-clock split of one animation (s), for the benchmark. png_s and
 * webp_s are the encoder's (beside the rendering, with encode_beside:
 * the parts then add up to more than total_s). */
typedef struct {
    double setup_s, render_s, poa_s, png_s, webp_s, total_s;
    int frames;
    size_t triangles;
} gdr_animate_stats;

/* Writes out_dir/frame_0000.png ..., out_dir/poa_0000.png ...,
 * out_dir/contact.webp and out_dir/frames.json (creating out_dir). */
gd_status gdr_animate_case(const gd_model *m, const gd_response *r,
                           const gdr_animate_options *opt, const char *out_dir,
                           gd_error *err);
/* The same, filling *stats (may be NULL). */
gd_status gdr_animate_case_stats(const gd_model *m, const gd_response *r,
                                 const gdr_animate_options *opt, const char *out_dir,
                                 gdr_animate_stats *stats, gd_error *err);

/* The case of m solved (gd_solve_stream) and animated, holding only the
 * rows the frames interpolate: from the row before the first steady row
 * to two rows past t_0 + periods T_m (*held_rows, when not NULL: how many;
 * it depends on periods and the row spacing, not on t_end). The frames
 * and files are those gdr_animate_case_stats writes from the whole
 * response of gd_solve, bit for bit. */
gd_status gdr_animate_solve_case(const gd_model *m, const gdr_animate_options *opt,
                                 const char *out_dir, gdr_animate_stats *stats,
                                 size_t *held_rows, gd_error *err);

/* ---- The scene, for tests and the benchmark: one case's gears, set up
 * once, rendered at any state. */
typedef struct gdr_scene gdr_scene;

/* The state a frame shows. */
typedef struct {
    double t_s;
    double theta_p_rad, theta_g_rad;   /* vibratory rotations */
    double delta_m, k_N_per_m, F_n_N;
} gdr_frame_state;

/* What a frame showed (for frames.json and the tests). */
typedef struct {
    double tau;                 /* t / T_m */
    gdr_side side;              /* drive unless delta < -D */
    bool in_contact;            /* |delta| > D */
    double tau_side;            /* phase of the drawn side's lines */
    double contact_length_m;    /* total, plane-of-action model */
    double load_N_per_m;        /* |F_n| / L, 0 when separated */
    size_t lines;
    double pinion_angle_rad, wheel_angle_rad;   /* world angles of tooth 0 at z = 0 */
} gdr_frame_info;

gd_status gdr_scene_alloc(const gd_model *m, const gdr_animate_options *opt,
                          gdr_scene **out, gd_error *err);
void gdr_scene_free(gdr_scene *s);
/* For the tests' visibility count: draw only contact line j of the
 * instant (0 .. lines - 1 in gdr_poa_lines' order; none when j >= lines)
 * or all of them when j < 0; the gears or not; the hidden parts of the
 * lines (dashed) or not. Default: -1, true, true. */
void gdr_scene_probe(gdr_scene *s, int j, bool gears, bool hidden);
/* Colour scale of the load per unit length (N/m): [0, max], or [lo, hi]
 * (gdr_animate_case sets gdr_load_range of the frames it draws). */
void gdr_scene_set_load_max(gdr_scene *s, double load_max_N_per_m);
void gdr_scene_set_load_range(gdr_scene *s, double lo_N_per_m, double hi_N_per_m);
void gdr_scene_load_range(const gdr_scene *s, double *lo_N_per_m, double *hi_N_per_m);
/* The overview's framing, for the tests: the projected box (x0, y0, x1,
 * y1 in pixels, y down) of each gear's blank (a cylinder of its tip
 * radius over its face width) for the scene's camera, and the part of the
 * frame the gears are fitted into (between the text panels, left of the
 * colour bar); the union of the boxes fills that area less 6 % of it on
 * the axis that binds. */
void gdr_scene_gear_boxes(const gdr_scene *s, double box[2][4]);
void gdr_scene_view_area(const gdr_scene *s, double area[4]);
/* The line the 3D frame adds when the contact lines drawn (the exact
 * geometry) are not what the solve's stiffness model is built from (any
 * model but contact_line); "" when they are. */
const char *gdr_scene_note(const gdr_scene *s);
/* The 3D frame (with colour bar and labels) into rgba[4 w h]. */
gd_status gdr_scene_render(gdr_scene *s, const gdr_frame_state *st, uint8_t *rgba,
                           gdr_frame_info *info, gd_error *err);
/* The plane-of-action picture of the same state into rgba[4 w h]. */
gd_status gdr_scene_render_poa(gdr_scene *s, const gdr_frame_state *st, uint8_t *rgba,
                               gd_error *err);
/* Geometry the scene uses (owned by the scene). */
const gdr_poa *gdr_scene_poa(const gdr_scene *s);
const gdr_gear_form *gdr_scene_form(const gdr_scene *s, gdr_gear_which which);
size_t gdr_scene_triangles(const gdr_scene *s);
/* World angles of tooth 0 of each gear (at z = 0) for a state, and which
 * side is loaded, without rendering. */
void gdr_scene_pose(const gdr_scene *s, const gdr_frame_state *st, gdr_frame_info *info);
/* Background colour of the 3D frames, RGB 0..255. */
void gdr_scene_background(const gdr_scene *s, uint8_t rgb[3]);

#endif
