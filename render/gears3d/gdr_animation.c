/* gdr_animation.c — frames of a solved case: pose of the gears, contact
 * lines, 3D frame with labels, plane-of-action picture, animated WebP,
 * frames.json (what is shown is specified in gdr_animation.h).
 *
 * Pose (world frame of gdr_plane_of_action.h; derivation in
 * gdr_poa_pose_offsets): with psi_p the pinion's un-thinned half base angle, a
 * pinion tooth's drive flank at section z crosses the drive line of action
 * at distance s = r_bp (angle + psi_p + alpha_wt) + z tan(beta_b) from T1.
 * The pinion's angle offset puts the leading corner of a line at A at
 * tau = 0; the wheel's offset makes s + s' = T1 T2 (tight mesh of the
 * un-thinned teeth). The coast flanks then cross the mirrored line of
 * action at phase tau + c0, c0 = (s_A + s_E - 2 r_bp (psi_p + alpha_wt)) / p_bt.
 *
 * The default view (GDR_VIEW_OVERVIEW) shows both gears whole, named, from
 * above the pinion's end face: the camera is aimed from the gears' blanks
 * (cylinders of the tip radius), fitted to the part of the frame the text
 * panels and the colour bar leave (frame_gears), so that none is cut off
 * and little is empty. The lines sit inside the mesh, behind teeth from
 * any distant eye: they are drawn dashed there (gdr_gl_frame.c). The load
 * colour spans the loads of the frames drawn (gdr_load_range).
 *
 * The close view (GDR_VIEW_MESH). The contact lines lie in the plane of
 * action, and the flanks' normals at them lie in it too (inclined by beta_b
 * to the line of action d). Looking along the flank normal, as a first
 * guess would, puts the plane edge-on: all 2-3 lines of the instant fall on
 * one screen line and each hides behind the next pinion tooth, which stands
 * p_bt further along d. So the camera looks from off the plane, by
 * phi = 30 deg towards its normal n = (cos a_wt, -sin a_wt, 0) (the wheel's
 * side, from where the tooth spaces of the pinion open outwards), and
 * tilted by psi = 15 deg towards +z within it: the lines then spread over
 * sin(phi) of the zone's depth on screen while the drive flanks still face
 * the eye at about 33 deg. From there the wheel's teeth at the mesh are in
 * front of every line, so the wheel is cut along the loaded side's plane
 * of action, keeping only the part behind it (the pinion's side), and a
 * second cut 0.3 p_bt beyond the zone's end E removes its rim; the hatched
 * sections are then the wheel's teeth in the plane of action, each bounding
 * a contact line: which wheel tooth touches which pinion tooth. The true
 * geometry is kept (nothing moved or scaled). Measured on the paper's pair
 * (tests/test_gl_frame.c): 80-89 % of each line's pixels are seen and
 * seen apart from the others (the earlier view from (0.25, 0.75, 0.60),
 * wheel cut at z = 0: 10-83 %, the worst line of each instant 10-29 %).
 * What a tooth still hides is drawn dashed through it (gdr_gl_frame.c).
 *
 * Encoding: frame i's two PNGs and its WebP frame are written on a
 * second thread while frame i + 1 renders (two slots of frames between
 * the threads, encoded in frame order, so the files are those of one
 * thread; gdr_animate_options.encode_beside). Each WebP frame is a whole
 * lossy key frame of its own (WebPEncode, method 0, the RGB imported
 * straight into YUV), and contact.webp is their sequence put together by
 * the mux (WebPMuxPushFrame, WebPMuxAssemble): about half the CPU of
 * WebPAnimEncoder, which compares every frame with the one before, makes
 * the blocks alike transparent and compresses that alpha plane losslessly
 * (48 overview frames at 800 x 600, quality 80: 0.82 -> 0.41 s of CPU,
 * the same 41.9 dB PSNR against the PNGs; the file 0.82 -> 1.50 MB, since
 * nothing is taken from the frame before).
 *
 * Does not: draw shafts, housings or tooth deflection; the contact lines
 * sit where the rigid kinematics put them (the vibratory theta, about a
 * milliradian, moves the teeth by tens of micrometres: invisible at frame
 * scale, and the load it carries is in the colour).
 */
#define _XOPEN_SOURCE 700 /* M_PI */
#include "gdr_animation.h"

#include <cairo.h>
#include <cjson/cJSON.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <webp/encode.h>
#include <webp/mux.h>

#include "gd_atomic_file.h"
#include "gd_clock.h"
#include "gd_json.h"
#include "geardyn/version.h"
#include "gdr_gl_frame.h"
#include "gdr_png.h"
#include "geardyn/solve.h"

#define TUBE_SIDES 10
/* The mesh view's direction (see the top comment). */
#define VIEW_PHI_DEG 30.0
#define VIEW_PSI_DEG 15.0

struct gdr_scene {
    const gd_model *m;
    gdr_animate_options opt;
    gdr_poa poa;
    gdr_gear_form form[2];
    gdr_mesh mesh[2];
    gdr_gl *gl;
    gdr_gl_overlay overlay;
    gdr_camera cam;
    double pinion_offset, wheel_offset, coast_phase;
    double view_phi, view_psi, wheel_margin;
    double tube_radius;
    double load_min, load_max;   /* colour scale (N/m): gdr_load_range of the frames shown */
    double gear_box[2][4];       /* projected boxes of the gears (px), gdr_scene_gear_boxes */
    char note[96];               /* gdr_scene_note: "" or the line the frame adds */
    int only_line;         /* gdr_scene_probe: < 0 all lines, else only this one */
    int probe_gears, probe_hidden;   /* gdr_scene_probe: draw the gears, the hidden dashes */
    float background[3];
    uint32_t *argb;        /* cairo surface for the labels */
};

void gdr_animate_options_default(gdr_animate_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->frames = 48;
    opt->width = 800;
    opt->height = 600;
    opt->supersample = 2;
    opt->periods = 1;
    opt->view = GDR_VIEW_OVERVIEW;
    gdr_mesh_density_default(&opt->density);
    gdr_mesh_density_overview(&opt->overview_density);
    opt->display_bore_ratio = 0.45;
    opt->fps = 16;
    opt->webp_quality = 80;
    opt->write_webp = true;
    opt->write_poa = true;
    opt->encode_beside = true;
}

static void pose_offsets(gdr_scene *s)
{
    gdr_poa_pose_offsets(&s->poa, s->form[GDR_GEAR_PINION].half_base_angle_nominal_rad,
                         s->form[GDR_GEAR_WHEEL].half_base_angle_nominal_rad,
                         &s->pinion_offset, &s->wheel_offset, &s->coast_phase);
}

/* Pixel position of world point p in a w x h frame seen by camera c: the
 * same look-at and perspective as gdr_gl_render (glm_lookat,
 * glm_perspective), in double. False when p is not in front of the eye. */
static bool project(const gdr_camera *c, int w, int h, const double p[3], double *px, double *py)
{
    double f[3], up[3], r[3], u[3], d[3];
    for (int i = 0; i < 3; i++) {
        f[i] = (double)c->target[i] - c->eye[i];
        up[i] = c->up[i];
        d[i] = p[i] - c->eye[i];
    }
    double lf = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int i = 0; i < 3; i++) f[i] /= lf;
    r[0] = f[1] * up[2] - f[2] * up[1];
    r[1] = f[2] * up[0] - f[0] * up[2];
    r[2] = f[0] * up[1] - f[1] * up[0];
    double lr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (int i = 0; i < 3; i++) r[i] /= lr;
    u[0] = r[1] * f[2] - r[2] * f[1];
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
    double xc = r[0] * d[0] + r[1] * d[1] + r[2] * d[2];
    double yc = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
    double zc = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
    if (!(zc > 0)) return false;
    double t = tan(0.5 * (double)c->fovy_deg * M_PI / 180), aspect = (double)w / h;
    *px = 0.5 * (1 + xc / (zc * t * aspect)) * w;
    *py = 0.5 * (1 - yc / (zc * t)) * h;
    return true;
}

/* The projected box (x0, y0, x1, y1 in pixels, y down) of a gear: the
 * convex hull of its blank, a cylinder of the tip radius over the face
 * width about (cx, 0), projects onto the hull of its two rim circles,
 * sampled every degree (the box is then short by at most r (1 - cos 0.5
 * deg), 4e-5 r). */
#define RIM_POINTS 360
static void gear_box(const gdr_camera *c, int w, int h, double cx, double r, double half_b,
                     double box[4])
{
    box[0] = box[1] = INFINITY;
    box[2] = box[3] = -INFINITY;
    for (int k = 0; k < RIM_POINTS; k++)
        for (int e = -1; e <= 1; e += 2) {
            double a = 2 * M_PI * k / RIM_POINTS, p[3] = {cx + r * cos(a), r * sin(a), e * half_b};
            double x, y;
            if (!project(c, w, h, p, &x, &y)) x = y = NAN;
            box[0] = fmin(box[0], x); box[1] = fmin(box[1], y);
            box[2] = fmax(box[2], x); box[3] = fmax(box[3], y);
        }
}

/* Both gears' boxes for the scene's camera. */
static void gear_boxes(gdr_scene *s)
{
    for (int g = 0; g < 2; g++)
        gear_box(&s->cam, s->opt.width, s->opt.height, g ? s->poa.centre_distance_m : 0,
                 s->form[g].tip_radius_m, 0.5 * s->form[g].face_width_m, s->gear_box[g]);
}

/* Label font size at this frame size (the labels' own rule). */
static double label_font(int w, int h)
{
    double fs = 13.0 * fmin(w / 800.0, h / 600.0);
    return fs < 8 ? 8 : fs;
}

void gdr_scene_view_area(const gdr_scene *s, double area[4])
{
    /* Between the text panels above and below and left of the colour
     * bar's panel (draw_labels places them). */
    int W = s->opt.width, H = s->opt.height;
    double fs = label_font(W, H);
    area[0] = 0;
    area[1] = 0.055 * H + 4.4 * fs;
    area[2] = W - 0.075 * W - 5.2 * fs;
    area[3] = H - 0.03 * H - 2.7 * fs;
}

const char *gdr_scene_note(const gdr_scene *s) { return s->note; }

void gdr_scene_gear_boxes(const gdr_scene *s, double box[2][4])
{
    memcpy(box, s->gear_box, sizeof s->gear_box);
}

/* Margin of the framing (each side, of the area's width or height) on the
 * axis that binds. */
#define FRAME_MARGIN 0.06

/* Aims the camera looking along -dir so that the union of both gears'
 * boxes fills gdr_scene_view_area less FRAME_MARGIN on the axis that
 * binds and is centred in it on the other. Perspective makes the box a
 * nonlinear function of the distance and the target, so the fit is a
 * fixed point: shift the target by the box's offset from the area's
 * centre (at the target's depth), scale the distance by the box's size
 * over the wanted size; from the bounding sphere's distance it settles to
 * well under a pixel in a dozen rounds (20 are done). */
static void frame_gears(gdr_scene *s, const double dir[3])
{
    gdr_camera *c = &s->cam;
    const gdr_poa *p = &s->poa;
    const gdr_gear_form *fp = &s->form[GDR_GEAR_PINION], *fg = &s->form[GDR_GEAR_WHEEL];
    int H = s->opt.height;
    double l = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]), v[3];
    for (int i = 0; i < 3; i++) v[i] = dir[i] / l;
    /* Up: the component of +y (or of +z when looking along y) normal to
     * the view, so that the centre line stays level on screen. */
    double up[3] = {0, 1, 0};
    if (fabs(v[1]) > 0.6) { up[1] = v[2]; up[2] = -v[1]; }
    double k = up[0] * v[0] + up[1] * v[1] + up[2] * v[2];
    for (int i = 0; i < 3; i++) up[i] -= k * v[i];
    double right[3] = {up[1] * v[2] - up[2] * v[1], up[2] * v[0] - up[0] * v[2],
                       up[0] * v[1] - up[1] * v[0]};
    double lu = sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    double lr = sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
    for (int i = 0; i < 3; i++) { up[i] /= lu; right[i] /= lr; }
    double x0 = -fp->tip_radius_m, x1 = p->centre_distance_m + fg->tip_radius_m;
    double hb = 0.5 * fmax(fp->face_width_m, fg->face_width_m);
    double tgt[3] = {0.5 * (x0 + x1), 0, 0};
    double R = sqrt(0.25 * (x1 - x0) * (x1 - x0) + hb * hb);
    c->fovy_deg = 30;
    double t = tan(0.5 * c->fovy_deg * M_PI / 180), dist = R / sin(0.5 * c->fovy_deg * M_PI / 180);
    double area[4];
    gdr_scene_view_area(s, area);
    double aw = area[2] - area[0], ah = area[3] - area[1];
    double want_w = (1 - 2 * FRAME_MARGIN) * aw, want_h = (1 - 2 * FRAME_MARGIN) * ah;
    double acx = 0.5 * (area[0] + area[2]), acy = 0.5 * (area[1] + area[3]);
    for (int it = 0; it < 20; it++) {
        for (int i = 0; i < 3; i++) {
            c->eye[i] = (float)(tgt[i] + dist * v[i]);
            c->target[i] = (float)tgt[i];
            c->up[i] = (float)up[i];
        }
        gear_boxes(s);
        double b0 = fmin(s->gear_box[0][0], s->gear_box[1][0]);
        double b1 = fmin(s->gear_box[0][1], s->gear_box[1][1]);
        double b2 = fmax(s->gear_box[0][2], s->gear_box[1][2]);
        double b3 = fmax(s->gear_box[0][3], s->gear_box[1][3]);
        double m_per_px = 2 * dist * t / H;
        double du = 0.5 * (b0 + b2) - acx, dv = 0.5 * (b1 + b3) - acy;
        for (int i = 0; i < 3; i++)
            tgt[i] += m_per_px * (du * right[i] - dv * up[i]);
        double scale = fmax((b2 - b0) / want_w, (b3 - b1) / want_h);
        if (scale > 0 && isfinite(scale)) dist *= scale;
    }
    for (int i = 0; i < 3; i++) {
        c->eye[i] = (float)(tgt[i] + dist * v[i]);
        c->target[i] = (float)tgt[i];
    }
    c->near_m = (float)(0.05 * dist);
    c->far_m = (float)(4 * dist + 1);
    gear_boxes(s);
    /* Tubes a fixed share of the pair's size, so that they read at frame
     * scale whatever the gears. */
    s->tube_radius = 0.004 * (x1 - x0);
}

static void set_camera(gdr_scene *s)
{
    const gdr_poa *p = &s->poa;
    double a = p->working_pressure_rad, rbp = p->base_radius_p_m;
    double sm = 0.5 * (p->s_start_m + p->s_end_m);
    double cx = rbp * cos(a) + sm * sin(a), cy = -rbp * sin(a) + sm * cos(a);
    double dir[3], dist, tx = cx, ty = cy, tz = 0;
    gdr_camera *c = &s->cam;
    if (s->opt.view == GDR_VIEW_OVERVIEW) {
        /* From above the pinion's face end, tilted down by 33 deg from the
         * axis, both gears fitted to the frame (frame_gears). */
        dir[0] = 0.0; dir[1] = -0.55; dir[2] = 0.84;
        if (s->opt.view_dir[0] != 0 || s->opt.view_dir[1] != 0 || s->opt.view_dir[2] != 0)
            for (int i = 0; i < 3; i++) dir[i] = s->opt.view_dir[i];
        frame_gears(s, dir);
        if (s->opt.view_zoom > 0) {
            for (int i = 0; i < 3; i++)
                c->eye[i] = c->target[i] + (c->eye[i] - c->target[i]) / (float)s->opt.view_zoom;
            gear_boxes(s);
        }
        return;
    }
    /* Off the plane of action by phi towards its normal n, tilted by
     * psi towards +z within it (the top comment says why). */
    double phi = s->view_phi, psi = s->view_psi;
    double d[3] = {sin(a), cos(a), 0}, nn[3] = {cos(a), -sin(a), 0};
    for (int i = 0; i < 3; i++)
        dir[i] = cos(phi) * (cos(psi) * d[i] + sin(psi) * (i == 2)) + sin(phi) * nn[i];
    dist = 0.85 * fmax(p->face_width_m, 6 * p->base_pitch_m) / tan(0.5 * 30 * M_PI / 180);
    c->fovy_deg = 30;
    s->tube_radius = 0.011 * fmax(p->face_width_m, 4 * p->base_pitch_m);
    if (s->opt.view_dir[0] != 0 || s->opt.view_dir[1] != 0 || s->opt.view_dir[2] != 0)
        for (int i = 0; i < 3; i++) dir[i] = s->opt.view_dir[i];
    if (s->opt.view_zoom > 0) dist /= s->opt.view_zoom;
    double l = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    c->eye[0] = (float)(tx + dist * dir[0] / l);
    c->eye[1] = (float)(ty + dist * dir[1] / l);
    c->eye[2] = (float)(tz + dist * dir[2] / l);
    c->target[0] = (float)tx; c->target[1] = (float)ty; c->target[2] = (float)tz;
    double u[3] = {sin(a), cos(a), 0};   /* the line of action, up on screen */
    double k = (u[0] * dir[0] + u[1] * dir[1] + u[2] * dir[2]) / (l * l);
    for (int i = 0; i < 3; i++) c->up[i] = (float)(u[i] - k * dir[i]);
    c->near_m = (float)(0.05 * dist);
    c->far_m = (float)(4 * dist + 1);
    gear_boxes(s);
}

gd_status gdr_scene_alloc(const gd_model *m, const gdr_animate_options *opt,
                          gdr_scene **out, gd_error *err)
{
    *out = NULL;
    gdr_scene *s = calloc(1, sizeof *s);
    if (!s) return gd_error_set(err, GD_ERR_NOMEM, "animation scene");
    gd_status st = GD_OK;
    s->m = m;
    s->opt = *opt;
    gdr_scene_probe(s, -1, true, true);
    s->background[0] = 0.93f; s->background[1] = 0.935f; s->background[2] = 0.94f;
    gdr_poa_init(&m->geometry, &s->poa);
    for (int w = 0; w < 2; w++) {
        const gd_gear_teeth *gt = w ? &m->spec.teeth.gear : &m->spec.teeth.pinion;
        const gd_gear_geometry *gg = w ? &m->geometry.gear : &m->geometry.pinion;
        double bore = gt->bore_radius_m > 0 ? 0 : opt->display_bore_ratio * gg->root_radius_m;
        st = gdr_gear_form_init(&m->spec.teeth, &m->geometry, (gdr_gear_which)w,
                                2 * m->backlash_half_m, bore, &s->form[w], err);
        if (st != GD_OK) goto fail;
        st = gdr_gear_mesh_build(&s->form[w], opt->view == GDR_VIEW_OVERVIEW ? &opt->overview_density : &opt->density,
                                 &s->mesh[w], err);
        if (st != GD_OK) goto fail;
    }
    pose_offsets(s);
    s->view_phi = VIEW_PHI_DEG * M_PI / 180;
    s->view_psi = VIEW_PSI_DEG * M_PI / 180;
    s->wheel_margin = 0.3 * s->poa.base_pitch_m;
    set_camera(s);
    gdr_gl_config cfg = {opt->width, opt->height, opt->supersample,
                         {s->background[0], s->background[1], s->background[2]},
                         opt->resolve_whole};
    if ((st = gdr_gl_alloc(&cfg, &s->gl, err)) != GD_OK) goto fail;
    for (int w = 0; w < 2; w++)
        if ((st = gdr_gl_set_mesh(s->gl, w, &s->mesh[w], err)) != GD_OK) goto fail;
    if ((st = gdr_gl_overlay_init(&s->overlay, GDR_POA_MAX_LINES, TUBE_SIDES, err)) != GD_OK) goto fail;
    s->argb = malloc((size_t)opt->width * (size_t)opt->height * 4);
    if (!s->argb) { st = gd_error_set(err, GD_ERR_NOMEM, "label surface"); goto fail; }
    double lmean = 0, lmin = 0, lmax = 0;
    gd_contact_length_extrema(s->poa.eps_alpha, s->poa.eps_beta, s->poa.face_width_m,
                              s->poa.base_helix_rad, &lmean, &lmin, &lmax);
    s->load_max = lmin > 0 ? 1.25 * m->static_force_N / lmin : 1;
    /* The lines are the exact geometry; k(t) of the solve is built from
     * them only by the contact_line model (c' L(tau), the same L): else
     * the frame says so, as the load's colour comes from that solve. */
    if (m->stiffness.model != GD_STIFFNESS_CONTACT_LINE)
        snprintf(s->note, sizeof s->note, "lines: exact geometry; the solve's k(t): %s model",
                 gd_stiffness_model_name(m->stiffness.model));
    *out = s;
    return GD_OK;
fail:
    gdr_scene_free(s);
    return st;
}

void gdr_scene_free(gdr_scene *s)
{
    if (!s) return;
    gdr_gl_free(s->gl);
    gdr_gl_overlay_fini(&s->overlay);
    for (int w = 0; w < 2; w++) gdr_mesh_fini(&s->mesh[w]);
    free(s->argb);
    free(s);
}

void gdr_scene_set_load_max(gdr_scene *s, double v) { if (v > 0) s->load_min = 0, s->load_max = v; }
void gdr_scene_set_load_range(gdr_scene *s, double lo, double hi)
{
    if (lo >= 0 && hi > lo) s->load_min = lo, s->load_max = hi;
}
void gdr_scene_load_range(const gdr_scene *s, double *lo, double *hi)
{
    *lo = s->load_min;
    *hi = s->load_max;
}
void gdr_scene_probe(gdr_scene *s, int j, bool gears, bool hidden)
{
    s->only_line = j < 0 ? -1 : j;
    s->probe_gears = gears;
    s->probe_hidden = hidden;
}
const gdr_poa *gdr_scene_poa(const gdr_scene *s) { return &s->poa; }
const gdr_gear_form *gdr_scene_form(const gdr_scene *s, gdr_gear_which w) { return &s->form[w]; }
size_t gdr_scene_triangles(const gdr_scene *s) { return s->mesh[0].n_triangles + s->mesh[1].n_triangles; }

void gdr_scene_background(const gdr_scene *s, uint8_t rgb[3])
{
    for (int i = 0; i < 3; i++) rgb[i] = (uint8_t)lround(s->background[i] * 255.0);
}

void gdr_scene_pose(const gdr_scene *s, const gdr_frame_state *st, gdr_frame_info *info)
{
    memset(info, 0, sizeof *info);
    double D = s->m->backlash_half_m;
    info->tau = st->t_s / s->m->mesh_period_s;
    info->in_contact = fabs(st->delta_m) > D;
    info->side = st->delta_m < -D ? GDR_SIDE_COAST : GDR_SIDE_DRIVE;
    info->tau_side = info->side == GDR_SIDE_DRIVE ? info->tau : info->tau + s->coast_phase;
    gdr_poa_segment seg[GDR_POA_MAX_LINES];
    info->lines = gdr_poa_lines(&s->poa, info->tau_side, seg, GDR_POA_MAX_LINES,
                                &info->contact_length_m);
    info->load_N_per_m = info->in_contact && info->contact_length_m > 0
                             ? fabs(st->F_n_N) / info->contact_length_m : 0;
    int zp = s->form[GDR_GEAR_PINION].teeth, zg = s->form[GDR_GEAR_WHEEL].teeth;
    info->pinion_angle_rad = s->pinion_offset + 2 * M_PI * info->tau / zp + st->theta_p_rad;
    info->wheel_angle_rad = s->wheel_offset - 2 * M_PI * info->tau / zg - st->theta_g_rad;
}

static void label(cairo_t *cr, double x, double y, const char *txt)
{
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, txt);
}

/* Labels and the colour bar over the 3D frame. */
static gd_status draw_labels(gdr_scene *s, const gdr_frame_state *st, const gdr_frame_info *in,
                             uint8_t *rgba, gd_error *err)
{
    int W = s->opt.width, H = s->opt.height;
    for (size_t i = 0; i < (size_t)W * (size_t)H; i++)
        s->argb[i] = 0xff000000u | (uint32_t)rgba[4 * i] << 16 | (uint32_t)rgba[4 * i + 1] << 8 | rgba[4 * i + 2];
    cairo_surface_t *sf = cairo_image_surface_create_for_data((unsigned char *)s->argb, CAIRO_FORMAT_ARGB32,
                                                              W, H, W * 4);
    cairo_t *cr = cairo_create(sf);
    double fs = label_font(W, H);
    char buf[200];
    /* Light panels under the text and the bar, so that they read over the
     * gears as well as over the background. */
    cairo_set_source_rgba(cr, 1, 1, 1, 0.72);
    cairo_rectangle(cr, 0.012 * W, 0.055 * H - 1.4 * fs, 27 * fs, 5.8 * fs);
    cairo_rectangle(cr, 0.012 * W, H - 0.03 * H - 2.7 * fs, 36 * fs, 3.4 * fs);
    cairo_rectangle(cr, W - 0.075 * W - 5.2 * fs, 0.2 * H - 2.8 * fs, 0.075 * W + 5.0 * fs, 0.5 * H + 3.8 * fs);
    cairo_fill(cr);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, 1.2 * fs);
    cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
    snprintf(buf, sizeof buf, "%s: z %d/%d, \xce\xb2 = %.1f\xc2\xb0", s->m->spec.id[0] ? s->m->spec.id : "case",
             s->form[0].teeth, s->form[1].teeth, s->m->spec.teeth.helix_angle_rad * 180 / M_PI);
    label(cr, 0.025 * W, 0.055 * H, buf);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, fs);
    snprintf(buf, sizeof buf, "t = %.3f ms    \xcf\x84 = t/T_m = %.3f", st->t_s * 1e3, in->tau);
    label(cr, 0.025 * W, 0.055 * H + 1.5 * fs, buf);
    if (in->in_contact)
        snprintf(buf, sizeof buf, "%s flanks in contact: %zu lines, L = %.1f mm", in->side == GDR_SIDE_DRIVE ? "drive" : "coast (back)",
                 in->lines, in->contact_length_m * 1e3);
    else
        snprintf(buf, sizeof buf, "no contact: |\xce\xb4| \xe2\x89\xa4 D, teeth separated");
    label(cr, 0.025 * W, H - 0.03 * H - 1.5 * fs, buf);
    snprintf(buf, sizeof buf, "F_n = %.0f N   F_n/L = %.2f N/mm   k = %.3g N/m   \xce\xb4 = %.2f \xc2\xb5m",
             st->F_n_N, in->load_N_per_m * 1e-3, st->k_N_per_m, st->delta_m * 1e6);
    label(cr, 0.025 * W, H - 0.03 * H, buf);
    cairo_set_font_size(cr, 0.8 * fs);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    label(cr, 0.025 * W, 0.055 * H + 2.8 * fs, "contact lines: solid where seen, dashed where hidden;");
    if (s->opt.view == GDR_VIEW_MESH)
        label(cr, 0.025 * W, 0.055 * H + 3.9 * fs, "wheel cut along the plane of action (hatched: its teeth there)");
    else if (s->note[0] != '\0')
        label(cr, 0.025 * W, 0.055 * H + 3.9 * fs, s->note);
    if (s->opt.view == GDR_VIEW_OVERVIEW) {
        /* The names at the centre of each gear's box (its bore there). */
        static const char *const names[2] = {"pinion", "gear"};
        cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
        cairo_set_font_size(cr, 1.1 * fs);
        for (int g = 0; g < 2; g++) {
            cairo_text_extents_t te;
            cairo_text_extents(cr, names[g], &te);
            double x = 0.5 * (s->gear_box[g][0] + s->gear_box[g][2]) - 0.5 * te.x_advance;
            double y = 0.5 * (s->gear_box[g][1] + s->gear_box[g][3]) + 0.4 * fs;
            cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
            cairo_rectangle(cr, x - 0.4 * fs, y - 1.2 * fs, te.x_advance + 0.8 * fs, 1.6 * fs);
            cairo_fill(cr);
            cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
            label(cr, x, y, names[g]);
        }
        cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    }
    gdr_draw_load_bar(cr, W - 0.085 * W, 0.2 * H, 0.022 * W, 0.5 * H, s->load_min, s->load_max,
                      in->in_contact ? in->load_N_per_m : -1, fs);
    cairo_destroy(cr);
    cairo_surface_flush(sf);
    cairo_status_t cs = cairo_surface_status(sf);
    cairo_surface_destroy(sf);
    if (cs != CAIRO_STATUS_SUCCESS)
        return gd_error_set(err, GD_ERR_NUMERIC, "frame labels: %s", cairo_status_to_string(cs));
    for (size_t i = 0; i < (size_t)W * (size_t)H; i++) {
        uint32_t px = s->argb[i];
        rgba[4 * i] = (uint8_t)(px >> 16);
        rgba[4 * i + 1] = (uint8_t)(px >> 8);
        rgba[4 * i + 2] = (uint8_t)px;
        rgba[4 * i + 3] = 255;
    }
    return GD_OK;
}

gd_status gdr_scene_render(gdr_scene *s, const gdr_frame_state *st, uint8_t *rgba,
                           gdr_frame_info *info, gd_error *err)
{
    gdr_frame_info in;
    gdr_scene_pose(s, st, &in);
    gdr_gl_instance inst[2];
    inst[0].slot = 0;
    gdr_gl_model_matrix(inst[0].model, in.pinion_angle_rad, 0, 0, 0);
    inst[0].rgb[0] = 0.60f; inst[0].rgb[1] = 0.66f; inst[0].rgb[2] = 0.74f;
    inst[1].slot = 1;
    gdr_gl_model_matrix(inst[1].model, in.wheel_angle_rad, s->poa.centre_distance_m, 0, 0);
    inst[1].rgb[0] = 0.78f; inst[1].rgb[1] = 0.74f; inst[1].rgb[2] = 0.66f;
    memset(inst[0].clip, 0, sizeof inst[0].clip);
    memset(inst[1].clip, 0, sizeof inst[1].clip);
    if (s->opt.view == GDR_VIEW_MESH) {
        /* The wheel cut along the loaded side's plane of action, keeping the
         * part on the pinion's side of it (behind the lines from the eye),
         * and beyond the zone's end E by a base pitch. */
        double a = s->poa.working_pressure_rad, sg = in.side == GDR_SIDE_DRIVE ? 1 : -1;
        double nx = cos(a), ny = -sg * sin(a), dx = sin(a), dy = sg * cos(a);
        inst[1].clip[0][0] = (float)-nx;
        inst[1].clip[0][1] = (float)-ny;
        inst[1].clip[0][3] = (float)s->poa.base_radius_p_m;
        double smax = s->poa.s_end_m + s->wheel_margin;
        inst[1].clip[1][0] = (float)-dx;
        inst[1].clip[1][1] = (float)-dy;
        inst[1].clip[1][3] = (float)smax;
    }
    /* Contact lines: coloured by load when in contact, grey when separated. */
    s->overlay.n_vertices = 0;
    gdr_poa_segment seg[GDR_POA_MAX_LINES];
    double total = 0;
    size_t n = gdr_poa_lines(&s->poa, in.tau_side, seg, GDR_POA_MAX_LINES, &total);
    double rgb[3] = {0.55, 0.55, 0.55};
    if (in.in_contact) gdr_load_colour(gdr_load_fraction(in.load_N_per_m, s->load_min, s->load_max), rgb);
    float frgb[3] = {(float)rgb[0], (float)rgb[1], (float)rgb[2]};
    double r = in.in_contact ? s->tube_radius : 0.5 * s->tube_radius;
    for (size_t i = 0; i < n; i++) {
        if (s->only_line >= 0 && (size_t)s->only_line != i) continue;
        double p0[3], p1[3];
        gdr_poa_point_world(&s->poa, in.side, seg[i].x0, seg[i].y0, p0);
        gdr_poa_point_world(&s->poa, in.side, seg[i].x1, seg[i].y1, p1);
        gdr_gl_overlay_add_tube(&s->overlay, p0, p1, r, TUBE_SIDES, frgb);
    }
    s->overlay.show_hidden = s->probe_hidden;
    s->overlay.hidden_margin_m = 3 * r;
    gd_status stt = gdr_gl_render(s->gl, &s->cam, inst, s->probe_gears ? 2 : 0, &s->overlay, rgba, err);
    if (stt != GD_OK) return stt;
    if ((stt = draw_labels(s, st, &in, rgba, err)) != GD_OK) return stt;
    if (info) *info = in;
    return GD_OK;
}

gd_status gdr_scene_render_poa(gdr_scene *s, const gdr_frame_state *st, uint8_t *rgba,
                               gd_error *err)
{
    gdr_frame_info in;
    gdr_scene_pose(s, st, &in);
    gdr_poa_frame f = {0};
    f.title = s->m->spec.id[0] ? s->m->spec.id : NULL;
    f.t_s = st->t_s;
    f.tau = in.tau;
    f.delta_m = st->delta_m;
    f.backlash_half_m = s->m->backlash_half_m;
    f.k_N_per_m = st->k_N_per_m;
    f.F_n_N = st->F_n_N;
    f.load_min_N_per_m = s->load_min;
    f.load_max_N_per_m = s->load_max;
    f.side = in.side;
    f.in_contact = in.in_contact;
    f.tau_side = in.tau_side;
    f.stiffness = &s->m->stiffness;
    f.k_curve_min_N_per_m = s->m->stiffness.min_N_per_m;
    f.k_curve_max_N_per_m = s->m->stiffness.max_N_per_m;
    return gdr_poa_render(&s->poa, &f, s->opt.width, s->opt.height, rgba, err);
}

/* ---- The animation. */

/* Linear interpolation of signal sig at time t (rows sorted by t). */
static double interp(const gd_response *r, gd_signal sig, double t)
{
    size_t lo = 0, hi = r->rows - 1;
    if (t <= r->t_s[0]) return r->signal[sig][0];
    if (t >= r->t_s[hi]) return r->signal[sig][hi];
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (r->t_s[mid] <= t) lo = mid; else hi = mid;
    }
    double w = (t - r->t_s[lo]) / (r->t_s[hi] - r->t_s[lo]);
    return (1 - w) * r->signal[sig][lo] + w * r->signal[sig][hi];
}

static gd_status join(char *dst, size_t cap, const char *dir, const char *name, gd_error *err)
{
    int n = snprintf(dst, cap, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= cap)
        return gd_error_set(err, GD_ERR_INPUT, "output path too long: %s/%s", dir, name);
    return GD_OK;
}

gd_status gdr_animate_case(const gd_model *m, const gd_response *r,
                           const gdr_animate_options *opt, const char *out_dir,
                           gd_error *err)
{
    return gdr_animate_case_stats(m, r, opt, out_dir, NULL, err);
}

/* ---- The encoder thread: frame i's PNGs and WebP frame are written
 * while frame i + 1 renders. Two slots: the renderer fills one while the
 * encoder empties the other, in frame order, so the files and the WebP
 * (its frames added in order) are those of one thread. */
#define ENC_SLOTS 2

typedef struct {
    uint8_t *rgba, *poa;       /* the 3D frame, the plane-of-action frame */
    int index;
    char t_txt[64];
    bool full;
} enc_slot;

typedef struct {
    pthread_mutex_t lock;
    pthread_cond_t cond;
    enc_slot slot[ENC_SLOTS];
    int frames;                /* frames to encode */
    bool stop;                 /* the renderer failed: encode nothing more */
    /* read-only while the thread runs */
    const gdr_animate_options *opt;
    const char *out_dir, *case_id;
    WebPData *webp;            /* frame i's WebP bitstream in webp[i]; NULL: no WebP */
    int frame_ms;
    /* the encoder's own */
    gd_status st;
    gd_error err;
    double png_s, webp_s;
} encoder;

static gd_status encode_frame(encoder *e, const enc_slot *sl)
{
    const gdr_animate_options *opt = e->opt;
    char path[GD_ATOMIC_PATH_MAX], name[64];
    gdr_png_text texts[3] = {{"geardyn:case", e->case_id}, {"geardyn:version", GD_VERSION},
                             {"geardyn:t_s", sl->t_txt}};
    gd_status st;
    double b = gd_clock_seconds();
    snprintf(name, sizeof name, "frame_%04d.png", sl->index);
    if ((st = join(path, sizeof path, e->out_dir, name, &e->err)) != GD_OK) return st;
    if ((st = gdr_png_write_rgba(path, opt->width, opt->height, (size_t)opt->width * 4, sl->rgba, texts, 3, &e->err)) != GD_OK) return st;
    double c = gd_clock_seconds();
    e->png_s += c - b;
    if (e->webp) {
        WebPConfig cfg;
        WebPPicture pic;
        WebPMemoryWriter w;
        if (!WebPConfigInit(&cfg) || !WebPPictureInit(&pic)) return gd_error_set(&e->err, GD_ERR_NUMERIC, "libwebp: version mismatch");
        cfg.quality = opt->webp_quality;
        /* fastest: the frames are smooth shading and flat background, and
         * method 0 gives them the PSNR of method 1 (the top comment) */
        cfg.method = 0;
        pic.use_argb = 0;   /* RGB -> YUV 4:2:0 at the import, no ARGB copy */
        pic.width = opt->width;
        pic.height = opt->height;
        WebPMemoryWriterInit(&w);
        pic.writer = WebPMemoryWrite;
        pic.custom_ptr = &w;
        /* RGBX: the frames are opaque, so no alpha plane */
        int ok = WebPPictureImportRGBX(&pic, sl->rgba, opt->width * 4) && WebPEncode(&cfg, &pic);
        int code = (int)pic.error_code;
        WebPPictureFree(&pic);
        if (!ok) {
            WebPMemoryWriterClear(&w);
            return gd_error_set(&e->err, code == VP8_ENC_ERROR_OUT_OF_MEMORY ? GD_ERR_NOMEM : GD_ERR_NUMERIC,
                                "libwebp: frame %d: encoding error %d", sl->index, code);
        }
        e->webp[sl->index].bytes = w.mem;
        e->webp[sl->index].size = w.size;
    }
    double d = gd_clock_seconds();
    e->webp_s += d - c;
    if (opt->write_poa) {
        snprintf(name, sizeof name, "poa_%04d.png", sl->index);
        if ((st = join(path, sizeof path, e->out_dir, name, &e->err)) != GD_OK) return st;
        if ((st = gdr_png_write_rgba(path, opt->width, opt->height, (size_t)opt->width * 4, sl->poa, texts, 3, &e->err)) != GD_OK) return st;
        e->png_s += gd_clock_seconds() - d;
    }
    return GD_OK;
}

static void *encoder_main(void *p)
{
    encoder *e = p;
    for (int i = 0; i < e->frames; i++) {
        enc_slot *sl = &e->slot[i % ENC_SLOTS];
        pthread_mutex_lock(&e->lock);
        while (!sl->full && !e->stop)
            pthread_cond_wait(&e->cond, &e->lock);
        bool stop = !sl->full;
        pthread_mutex_unlock(&e->lock);
        if (stop)
            break;
        gd_status st = encode_frame(e, sl);
        pthread_mutex_lock(&e->lock);
        sl->full = false;
        if (st != GD_OK) {
            e->st = st;
            e->stop = true;
        }
        pthread_cond_broadcast(&e->cond);
        pthread_mutex_unlock(&e->lock);
        if (st != GD_OK)
            break;
    }
    return NULL;
}

/* The renderer's side: waits until slot k is empty; false when the
 * encoder has failed. */
static bool slot_wait_empty(encoder *e, enc_slot *sl)
{
    pthread_mutex_lock(&e->lock);
    while (sl->full && !e->stop)
        pthread_cond_wait(&e->cond, &e->lock);
    bool ok = !e->stop;
    pthread_mutex_unlock(&e->lock);
    return ok;
}

static void slot_post(encoder *e, enc_slot *sl)
{
    pthread_mutex_lock(&e->lock);
    sl->full = true;
    pthread_cond_broadcast(&e->cond);
    pthread_mutex_unlock(&e->lock);
}

static void encoder_stop(encoder *e)
{
    pthread_mutex_lock(&e->lock);
    e->stop = true;
    pthread_cond_broadcast(&e->cond);
    pthread_mutex_unlock(&e->lock);
}

gd_status gdr_animate_case_stats(const gd_model *m, const gd_response *r,
                                 const gdr_animate_options *opt, const char *out_dir,
                                 gdr_animate_stats *stats, gd_error *err)
{
    double t_start = gd_clock_seconds();
    gdr_animate_stats stt = {0};
    int N = opt->frames;
    if (N < 1 || N > 10000 || !(opt->periods > 0))
        return gd_error_set(err, GD_ERR_INPUT, "animation: %d frames over %g mesh periods: need 1..10000 frames and periods > 0",
                            N, opt->periods);
    if (r->rows < 2)
        return gd_error_set(err, GD_ERR_INPUT, "animation: the response has %zu rows, need at least 2", r->rows);
    gd_status st = gd_atomic_file_mkdirs(out_dir, err);
    if (st != GD_OK) return st;

    size_t npx = (size_t)opt->width * (size_t)opt->height;
    gdr_scene *scene = NULL;
    uint8_t *pixels = NULL;   /* the slots' frames */
    encoder ecd;
    memset(&ecd, 0, sizeof ecd);
    bool ecd_sync = false, ecd_thread = false;
    pthread_t ecd_tid;
    double *tv = calloc((size_t)N * 9, sizeof(double));
    gdr_frame_state *fs = calloc((size_t)N, sizeof *fs);
    WebPData *frames_webp = NULL;   /* each frame's bitstream (encode_frame) */
    WebPMux *mux = NULL;
    WebPData webp = {NULL, 0};
    cJSON *root = NULL;
    if (!tv || !fs) { st = gd_error_set(err, GD_ERR_NOMEM, "animation of %d frames", N); goto done; }
    if ((st = gdr_scene_alloc(m, opt, &scene, err)) != GD_OK) goto done;
    pixels = malloc(npx * 4 * 2 * ENC_SLOTS);
    if (!pixels) { st = gd_error_set(err, GD_ERR_NOMEM, "a %dx%d frame", opt->width, opt->height); goto done; }

    /* Frame states and the colour scale over all of them. */
    size_t i0 = r->steady_begin < r->rows ? r->steady_begin : 0;
    double t0 = r->t_s[i0], span = opt->periods * m->mesh_period_s;
    if (t0 + span > r->t_s[r->rows - 1]) span = r->t_s[r->rows - 1] - t0;
    double *T = tv, *TAU = tv + N, *DEL = tv + 2 * N, *K = tv + 3 * N, *F = tv + 4 * N;
    double *L = tv + 5 * N, *W = tv + 6 * N, *PA = tv + 7 * N, *WA = tv + 8 * N;
    for (int i = 0; i < N; i++) {
        double t = t0 + span * i / N;
        fs[i].t_s = t;
        fs[i].theta_p_rad = interp(r, GD_SIG_TH_P, t);
        fs[i].theta_g_rad = interp(r, GD_SIG_TH_G, t);
        fs[i].delta_m = interp(r, GD_SIG_DELTA, t);
        fs[i].k_N_per_m = interp(r, GD_SIG_K, t);
        fs[i].F_n_N = interp(r, GD_SIG_F_N, t);
        gdr_frame_info in;
        gdr_scene_pose(scene, &fs[i], &in);
        W[i] = in.load_N_per_m;   /* 0 when separated */
    }
    /* The colour scale spans the loads of the frames shown, not of the
     * whole run: the reader sees the variation the animation has. */
    double lo = 0, hi = 1;
    if (gdr_load_range(W, (size_t)N, &lo, &hi))
        gdr_scene_set_load_range(scene, lo, hi);
    stt.triangles = gdr_scene_triangles(scene);

    if (opt->write_webp) {
        frames_webp = calloc((size_t)N, sizeof *frames_webp);
        if (!frames_webp) { st = gd_error_set(err, GD_ERR_NOMEM, "animation: %d WebP frames", N); goto done; }
    }
    int frame_ms = 1000 / (opt->fps > 0 ? opt->fps : 16);
    for (int k = 0; k < ENC_SLOTS; k++) {
        ecd.slot[k].rgba = pixels + npx * 4 * (size_t)(2 * k);
        ecd.slot[k].poa = pixels + npx * 4 * (size_t)(2 * k + 1);
    }
    ecd.frames = N;
    ecd.opt = opt;
    ecd.out_dir = out_dir;
    ecd.case_id = m->spec.id;
    ecd.webp = frames_webp;
    ecd.frame_ms = frame_ms;
    gd_error_init(&ecd.err);
    if (pthread_mutex_init(&ecd.lock, NULL) != 0) { st = gd_error_set(err, GD_ERR_NOMEM, "animation: a mutex"); goto done; }
    if (pthread_cond_init(&ecd.cond, NULL) != 0) {
        pthread_mutex_destroy(&ecd.lock);
        st = gd_error_set(err, GD_ERR_NOMEM, "animation: a condition variable");
        goto done;
    }
    ecd_sync = true;
    /* No thread: each frame is encoded right after it is rendered. */
    ecd_thread = opt->encode_beside && pthread_create(&ecd_tid, NULL, encoder_main, &ecd) == 0;
    stt.setup_s = gd_clock_seconds() - t_start;
    for (int i = 0; i < N; i++) {
        enc_slot *sl = &ecd.slot[i % ENC_SLOTS];
        if (ecd_thread && !slot_wait_empty(&ecd, sl)) break;   /* the encoder failed */
        double a = gd_clock_seconds();
        gdr_frame_info in;
        if ((st = gdr_scene_render(scene, &fs[i], sl->rgba, &in, err)) != GD_OK) goto done;
        double b = gd_clock_seconds();
        stt.render_s += b - a;
        if (opt->write_poa) {
            if ((st = gdr_scene_render_poa(scene, &fs[i], sl->poa, err)) != GD_OK) goto done;
            stt.poa_s += gd_clock_seconds() - b;
        }
        sl->index = i;
        snprintf(sl->t_txt, sizeof sl->t_txt, "%.9f", fs[i].t_s);
        if (ecd_thread) {
            slot_post(&ecd, sl);
        } else if ((st = encode_frame(&ecd, sl)) != GD_OK) {
            if (err) *err = ecd.err;
            goto done;
        }
        T[i] = fs[i].t_s; TAU[i] = in.tau; DEL[i] = fs[i].delta_m; K[i] = fs[i].k_N_per_m;
        F[i] = fs[i].F_n_N; L[i] = in.contact_length_m; W[i] = in.load_N_per_m;
        PA[i] = in.pinion_angle_rad; WA[i] = in.wheel_angle_rad;
        if (!in.in_contact) W[i] = 0;
    }
    if (ecd_thread) {
        pthread_join(ecd_tid, NULL);
        ecd_thread = false;
        if (ecd.st != GD_OK) {
            if (err) *err = ecd.err;
            st = ecd.st;
            goto done;
        }
    }
    stt.png_s = ecd.png_s;
    stt.webp_s = ecd.webp_s;
    char path[GD_ATOMIC_PATH_MAX];
    if (frames_webp) {
        /* The frames in order, each shown frame_ms, each a whole canvas
         * (opaque: no blending, nothing disposed), looped forever on the
         * white background WebPAnimEncoder used. The mux refers to the
         * frames' bytes (copy_data 0) until it is assembled. */
        double c = gd_clock_seconds();
        mux = WebPMuxNew();
        if (!mux) { st = gd_error_set(err, GD_ERR_NOMEM, "libwebp: a mux for %d frames", N); goto done; }
        for (int i = 0; i < N; i++) {
            WebPMuxFrameInfo fi;
            memset(&fi, 0, sizeof fi);
            fi.bitstream = frames_webp[i];
            fi.duration = frame_ms;
            fi.id = WEBP_CHUNK_ANMF;
            fi.dispose_method = WEBP_MUX_DISPOSE_NONE;
            fi.blend_method = WEBP_MUX_NO_BLEND;
            WebPMuxError me = WebPMuxPushFrame(mux, &fi, 0);
            if (me != WEBP_MUX_OK) {
                st = gd_error_set(err, me == WEBP_MUX_MEMORY_ERROR ? GD_ERR_NOMEM : GD_ERR_NUMERIC,
                                  "libwebp: adding frame %d to the animation: mux error %d", i, (int)me);
                goto done;
            }
        }
        WebPMuxAnimParams ap = {0xffffffffu, 0};   /* bgcolor white, loop_count 0: forever */
        WebPMuxError me = WebPMuxSetAnimationParams(mux, &ap);
        if (me == WEBP_MUX_OK) me = WebPMuxAssemble(mux, &webp);
        if (me != WEBP_MUX_OK) {
            st = gd_error_set(err, me == WEBP_MUX_MEMORY_ERROR ? GD_ERR_NOMEM : GD_ERR_NUMERIC,
                              "libwebp: assembling the animation: mux error %d", (int)me);
            goto done;
        }
        if ((st = join(path, sizeof path, out_dir, "contact.webp", err)) != GD_OK) goto done;
        if ((st = gd_atomic_file_write_all(path, webp.bytes, webp.size, err)) != GD_OK) goto done;
        stt.webp_s += gd_clock_seconds() - c;
    }
    /* frames.json for the report's player. */
    /* Every add checked: out of memory anywhere leaves root NULL, which the
     * writer refuses (GD_ERR_NOMEM) rather than write half a frames.json. */
    root = cJSON_CreateObject();
    bool ok = gd_json_add(root, "case", cJSON_CreateString(m->spec.id));
    ok = ok && gd_json_add(root, "frames", cJSON_CreateNumber(N));
    ok = ok && gd_json_add(root, "width", cJSON_CreateNumber(opt->width));
    ok = ok && gd_json_add(root, "height", cJSON_CreateNumber(opt->height));
    ok = ok && gd_json_add(root, "frame_ms", cJSON_CreateNumber(frame_ms));
    ok = ok && gd_json_add(root, "mesh_period_s", cJSON_CreateNumber(m->mesh_period_s));
    ok = ok && gd_json_add(root, "backlash_half_m", cJSON_CreateNumber(m->backlash_half_m));
    ok = ok && gd_json_add(root, "load_min_N_per_m", cJSON_CreateNumber(scene->load_min));
    ok = ok && gd_json_add(root, "load_max_N_per_m", cJSON_CreateNumber(scene->load_max));
    ok = ok && gd_json_add(root, "frame_pattern", cJSON_CreateString("frame_%04d.png"));
    ok = ok && gd_json_add(root, "poa_pattern",
                           cJSON_CreateString(opt->write_poa ? "poa_%04d.png" : ""));
    ok = ok && gd_json_add(root, "animation",
                           cJSON_CreateString(opt->write_webp ? "contact.webp" : ""));
    const struct {
        const char *key;
        const double *v;
    } series[] = {{"t_s", T},           {"tau", TAU},
                  {"delta_m", DEL},     {"k_N_per_m", K},
                  {"F_n_N", F},         {"contact_length_m", L},
                  {"load_N_per_m", W},  {"pinion_angle_rad", PA},
                  {"wheel_angle_rad", WA}};
    for (size_t k = 0; ok && k < sizeof series / sizeof series[0]; k++)
        ok = gd_json_add(root, series[k].key, gd_json_number_array(series[k].v, (size_t)N));
    cJSON *sides = ok ? cJSON_CreateArray() : NULL;
    ok = ok && gd_json_add(root, "contact", sides);
    for (int i = 0; ok && i < N; i++) {
        const char *c = fabs(DEL[i]) <= m->backlash_half_m ? "none" : DEL[i] > 0 ? "drive" : "coast";
        ok = gd_json_append(sides, cJSON_CreateString(c));
    }
    root = gd_json_finish(root, ok);
    if ((st = join(path, sizeof path, out_dir, "frames.json", err)) != GD_OK) goto done;
    if ((st = gd_json_write_file(path, root, err)) != GD_OK) goto done;
    stt.frames = N;
done:
    if (ecd_thread) {   /* a render failed: the encoder stops after its frame */
        encoder_stop(&ecd);
        pthread_join(ecd_tid, NULL);
    }
    if (ecd_sync) {
        pthread_cond_destroy(&ecd.cond);
        pthread_mutex_destroy(&ecd.lock);
    }
    cJSON_Delete(root);
    WebPDataClear(&webp);
    WebPMuxDelete(mux);
    if (frames_webp)
        for (int i = 0; i < N; i++) WebPDataClear(&frames_webp[i]);
    free(frames_webp);
    free(pixels);
    free(fs);
    free(tv);
    gdr_scene_free(scene);
    stt.total_s = gd_clock_seconds() - t_start;
    if (stats) *stats = stt;
    return st;
}

/* ---- The animation of a streamed solve. */

/* The rows the frames read: the rows [first, first + rows) of the solve. */
typedef struct {
    size_t first;
    gd_response r;
} anim_rows;

static gd_status anim_sink(const gd_row *row, void *ctx, gd_error *err)
{
    (void)err;
    anim_rows *k = ctx;
    if (row->index < k->first || row->index - k->first >= k->r.rows)
        return GD_OK;
    const size_t i = row->index - k->first;
    k->r.t_s[i] = row->t_s;
    for (int c = 0; c < GD_SIGNAL_COUNT; c++)
        k->r.signal[c][i] = row->signal[c];
    return GD_OK;
}

gd_status gdr_animate_solve_case(const gd_model *m, const gdr_animate_options *opt,
                                 const char *out_dir, gdr_animate_stats *stats,
                                 size_t *held_rows, gd_error *err)
{
    gd_solve_layout layout;
    gd_status st = gd_solve_layout_of(m, &layout, err);
    if (st != GD_OK)
        return st;
    /* The frames span [t_0, t_0 + span) from the first steady row (as the
     * whole response would give them): keep the row before it, so that
     * the bisection in interp() brackets t_0 as it does on every row, and
     * two rows past the span, so that the clamp of the span to the last
     * row acts only where the solve itself ends. (Bad options keep few
     * rows and fail in gdr_animate_case_stats, with its message.) */
    const size_t i0 = layout.steady_begin < layout.rows ? layout.steady_begin : 0;
    const size_t first = i0 > 0 ? i0 - 1 : 0;
    const double span_rows = opt->periods > 0 ? ceil(opt->periods * m->mesh_period_s /
                                                     layout.dt_row_s) : 0.0;
    size_t last = layout.rows - 1;
    if (span_rows + 2.0 < (double)(layout.rows - 1 - i0))
        last = i0 + (size_t)span_rows + 2;
    anim_rows k = {.first = first};
    st = gd_response_init(&k.r, last - first + 1, err);
    if (st != GD_OK)
        return st;
    gd_solve_stats ss;
    st = gd_solve_stream(m, NULL, anim_sink, &k, &ss, err);
    k.r.dt_row_s = layout.dt_row_s;
    k.r.steady_begin = i0 - first;
    k.r.steps = ss.steps;
    k.r.solve_seconds = ss.solve_seconds;
    if (held_rows != NULL)
        *held_rows = k.r.rows;
    if (st == GD_OK)
        st = gdr_animate_case_stats(m, &k.r, opt, out_dir, stats, err);
    gd_response_fini(&k.r);
    return st;
}
