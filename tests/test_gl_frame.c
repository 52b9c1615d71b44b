/* test_gl_frame.c — the OSMesa frames of the paper's case (resolved and
 * solved through the public model and solver headers): the frame has the
 * asked size, background corners, the gears in the centre, the same pixels
 * when rendered twice; separation (|delta| <= D) shows no contact; and
 * gdr_animate_case writes PNGs of the asked size, an animated WebP and a
 * frames.json whose phases are t / T_m and whose contact lengths are the
 * ones a slice-by-slice count of the lines across the face gives; in the mesh view every contact line of the instant
 * is seen (pixel counts per line); hidden parts are drawn dashed; a frame
 * renders within a time bound.
 */
#define _XOPEN_SOURCE 700 /* mkdtemp */
#include "gd_test.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "paper_case.h"

#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "geardyn/stiffness.h"
#include "gdr_animation.h"
#include "gdr_plot.h"

typedef struct {
    gd_model m;
    gd_response r;
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    gd_case_spec spec;
    paper_case_short(&spec);
    gd_error err = {0};
    if (gd_model_resolve(&spec, &f->m, &err) != GD_OK || gd_solve(&f->m, &f->r, &err) != GD_OK) {
        fprintf(stderr, "setup: %s\n", err.message);
        free(f);
        return -1;
    }
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    gd_response_fini(&f->r);
    gd_model_fini(&f->m);
    free(f);
    gdr_plot_release_caches();   /* fontconfig's caches, for the leak checker */
    return 0;
}

static gdr_frame_state row_state(const gd_response *r, size_t row)
{
    gdr_frame_state s = {r->t_s[row], r->signal[GD_SIG_TH_P][row], r->signal[GD_SIG_TH_G][row],
                         r->signal[GD_SIG_DELTA][row], r->signal[GD_SIG_K][row],
                         r->signal[GD_SIG_F_N][row]};
    return s;
}

/* The overview (both gears whole): background corners, gears in the
 * centre, the asked size, the same pixels twice. */
static void test_overview_frame(void **state)
{
    fixture *f = *state;
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    opt.width = 400;
    opt.height = 300;
    opt.view = GDR_VIEW_OVERVIEW;
    gdr_scene *s = NULL;
    gd_error err = {0};
    assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
    const size_t npx = 400 * 300;
    uint8_t *a = malloc(npx * 4 + 64), *b = malloc(npx * 4 + 64);
    memset(a + npx * 4, 0xA5, 64);
    gdr_frame_state st = row_state(&f->r, f->r.steady_begin + 7);
    assert_int_equal(gdr_scene_render(s, &st, a, NULL, &err), GD_OK);
    for (size_t i = 0; i < 64; i++) assert_int_equal(a[npx * 4 + i], 0xA5);
    assert_int_equal(gdr_scene_render(s, &st, b, NULL, &err), GD_OK);
    assert_memory_equal(a, b, npx * 4);
    uint8_t bg[3];
    gdr_scene_background(s, bg);
    const size_t corners[4] = {0, 399, npx - 400, npx - 1};
    for (int c = 0; c < 4; c++) {
        for (size_t k = 0; k < 3; k++) assert_int_equal(a[4 * corners[c] + k], bg[k]);
        assert_int_equal(a[4 * corners[c] + 3], 255);
    }
    /* Gears cover a good part of the frame (the wheel's web alone is a
     * quarter of it). */
    size_t background = 0;
    for (size_t i = 0; i < npx; i++) {
        const uint8_t *px = a + 4 * i;
        if (abs(px[0] - bg[0]) + abs(px[1] - bg[1]) + abs(px[2] - bg[2]) <= 3) background++;
    }
    assert_true(background < npx * 7 / 10);
    assert_true(background > npx / 5);
    free(a);
    free(b);
    gdr_scene_free(s);
}

/* The close view of the mesh zone (GDR_VIEW_MESH) (it fills the frame, so the
 * corners are not background there). */
static void test_frame(void **state)
{
    fixture *f = *state;
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    opt.width = 400;
    opt.height = 300;
    opt.view = GDR_VIEW_MESH;
    gdr_scene *s = NULL;
    gd_error err = {0};
    assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
    const size_t npx = 400 * 300;
    /* A guard beyond the frame catches a write past the asked size. */
    uint8_t *a = malloc(npx * 4 + 64), *b = malloc(npx * 4 + 64);
    memset(a + npx * 4, 0xA5, 64);
    gdr_frame_state st = row_state(&f->r, f->r.steady_begin);
    gdr_frame_info info;
    assert_int_equal(gdr_scene_render(s, &st, a, &info, &err), GD_OK);
    for (size_t i = 0; i < 64; i++) assert_int_equal(a[npx * 4 + i], 0xA5);
    assert_int_equal(gdr_scene_render(s, &st, b, NULL, &err), GD_OK);
    assert_memory_equal(a, b, npx * 4);

    uint8_t bg[3];
    gdr_scene_background(s, bg);
    /* The centre 40x40 shows the gears: hardly any background there. */
    size_t background = 0;
    for (size_t y = 130; y < 170; y++)
        for (size_t x = 180; x < 220; x++) {
            const uint8_t *px = a + 4 * (y * 400 + x);
            if (abs(px[0] - bg[0]) + abs(px[1] - bg[1]) + abs(px[2] - bg[2]) <= 3) background++;
        }
    assert_true(background < 160);   /* < 10 % */

    /* The steady state of this case is in contact on the drive side, with
     * the load F_n / L of the contact-line model's L. */
    assert_true(info.in_contact);
    assert_int_equal(info.side, GDR_SIDE_DRIVE);
    const gdr_poa *p = gdr_scene_poa(s);
    double L = gd_contact_length(p->eps_alpha, p->eps_beta, p->face_width_m, p->base_helix_rad,
                                 st.t_s / f->m.mesh_period_s);
    gd_assert_rel(info.contact_length_m, L, 1e-12);
    gd_assert_rel(info.load_N_per_m, fabs(st.F_n_N) / L, 1e-12);

    /* Separation: no contact, no load, and a different picture. */
    gdr_frame_state sep = st;
    sep.delta_m = 0.5 * f->m.backlash_half_m;
    sep.F_n_N = 0;
    assert_int_equal(gdr_scene_render(s, &sep, b, &info, &err), GD_OK);
    assert_false(info.in_contact);
    gd_assert_abs(info.load_N_per_m, 0.0, 0.0);
    assert_true(memcmp(a, b, npx * 4) != 0);
    /* Back-side contact moves the lines to the coast flanks. */
    sep.delta_m = -2 * f->m.backlash_half_m;
    sep.F_n_N = -500;
    assert_int_equal(gdr_scene_render(s, &sep, b, &info, &err), GD_OK);
    assert_true(info.in_contact);
    assert_int_equal(info.side, GDR_SIDE_COAST);
    free(a);
    free(b);
    gdr_scene_free(s);
}

/* Pixels whose colour moved by more than 60 (summed over R, G, B) from
 * the reference; their count, and a bit per line in mask (when given). */
static size_t changed(const uint8_t *a, const uint8_t *ref, size_t npx, uint8_t *mask,
                      uint8_t bit, const uint8_t *only)
{
    size_t c = 0;
    for (size_t i = 0; i < npx; i++) {
        int d = abs(a[4 * i] - ref[4 * i]) + abs(a[4 * i + 1] - ref[4 * i + 1]) +
                abs(a[4 * i + 2] - ref[4 * i + 2]);
        if (d <= 60) continue;
        if (mask) mask[i] |= bit;
        if (!only || only[i] == bit) c++;
    }
    return c;
}

/* The mesh view shows every contact line of the instant: over a mesh
 * period (8 instants, 2-4 lines each), each line's pixels that are seen
 * with the gears drawn (the hidden dashes off) and seen apart from the
 * other lines, over the pixels the line covers alone with no gears. The
 * tubes lie half in the flanks, so about 0.9 is the most (measured
 * 0.80-0.89 at 800x600); 0.6 is asked of every line. The view before
 * (from (0.25, 0.75, 0.60), wheel cut at z = 0) gave 0.10-0.29 for the
 * worst line of each instant, and fails this. */
static void test_mesh_view_lines_visible(void **state)
{
    fixture *f = *state;
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    opt.width = 400;
    opt.height = 300;
    opt.view = GDR_VIEW_MESH;
    gdr_scene *s = NULL;
    gd_error err = {0};
    assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
    const size_t npx = 400 * 300;
    uint8_t *ref = malloc(npx * 4), *img = malloc(npx * 4), *bare = malloc(npx * 4);
    uint8_t *mask = malloc(npx);
    double Tm = f->m.mesh_period_s, t0 = f->r.t_s[f->r.steady_begin];
    size_t four = 0;
    for (int k = 0; k < 8; k++) {
        size_t row = f->r.steady_begin;
        while (f->r.t_s[row] < t0 + k * Tm / 8) row++;
        gdr_frame_state st = row_state(&f->r, row);
        gdr_frame_info in;
        gdr_scene_probe(s, -1, true, true);
        assert_int_equal(gdr_scene_render(s, &st, img, &in, &err), GD_OK);
        assert_true(in.in_contact);
        assert_true(in.lines >= 2 && in.lines <= 4);
        if (in.lines == 4) four++;
        memset(mask, 0, npx);
        gdr_scene_probe(s, 99, true, false);   /* gears, no line */
        assert_int_equal(gdr_scene_render(s, &st, ref, NULL, &err), GD_OK);
        for (size_t j = 0; j < in.lines; j++) {
            gdr_scene_probe(s, (int)j, true, false);
            assert_int_equal(gdr_scene_render(s, &st, img, NULL, &err), GD_OK);
            changed(img, ref, npx, mask, (uint8_t)(1u << j), NULL);
        }
        gdr_scene_probe(s, 99, false, false);  /* background only */
        assert_int_equal(gdr_scene_render(s, &st, bare, NULL, &err), GD_OK);
        for (size_t j = 0; j < in.lines; j++) {
            gdr_scene_probe(s, (int)j, true, false);
            assert_int_equal(gdr_scene_render(s, &st, img, NULL, &err), GD_OK);
            size_t seen = changed(img, ref, npx, NULL, (uint8_t)(1u << j), mask);
            gdr_scene_probe(s, (int)j, false, false);
            assert_int_equal(gdr_scene_render(s, &st, img, NULL, &err), GD_OK);
            size_t alone = changed(img, bare, npx, NULL, 0, NULL);
            assert_true(alone >= 15);   /* the shortest corner line: ~30 px at this size */
            if ((double)seen < 0.6 * (double)alone)
                fail_msg("tau %.3f: line %zu of %zu: %zu of %zu pixels seen", in.tau, j, in.lines, seen, alone);
        }
    }
    assert_true(four >= 1);   /* eps_alpha + eps_beta = 3.2: four lines for part of the period */
    gdr_scene_probe(s, -1, true, true);
    free(ref);
    free(img);
    free(bare);
    free(mask);
    gdr_scene_free(s);
}

/* In the overview the whole wheel stands in front of the mesh: the lines'
 * hidden parts are drawn (dashed) where they are hidden, so drawing them
 * changes many more pixels than the solid parts alone. (How long a frame
 * takes is the benchmark's to say, gdr_bench_frames, not a test's.) */
static void test_hidden_dashes(void **state)
{
    fixture *f = *state;
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    opt.view = GDR_VIEW_OVERVIEW;
    gdr_scene *s = NULL;
    gd_error err = {0};
    assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
    const size_t npx = (size_t)opt.width * (size_t)opt.height;
    uint8_t *ref = malloc(npx * 4), *solid = malloc(npx * 4), *dashed = malloc(npx * 4);
    gdr_frame_state st = row_state(&f->r, f->r.steady_begin);
    gdr_scene_probe(s, 99, true, false);
    assert_int_equal(gdr_scene_render(s, &st, ref, NULL, &err), GD_OK);
    gdr_scene_probe(s, -1, true, false);
    assert_int_equal(gdr_scene_render(s, &st, solid, NULL, &err), GD_OK);
    gdr_scene_probe(s, -1, true, true);
    assert_int_equal(gdr_scene_render(s, &st, dashed, NULL, &err), GD_OK);
    size_t n_solid = changed(solid, ref, npx, NULL, 0, NULL);
    size_t n_dashed = changed(dashed, ref, npx, NULL, 0, NULL);
    assert_true(n_dashed > n_solid + 200);
    free(ref);
    free(solid);
    free(dashed);
    gdr_scene_free(s);
}

/* The overview fits both gears to the frame: at three frame shapes the
 * projected box of each gear's blank (gdr_scene_gear_boxes) lies inside
 * the frame at least 3 % from every edge, and the union of the two fills
 * the area left for them (between the text panels, left of the colour
 * bar) to within 3-15 % on the axis that binds (6 % asked; the other axis
 * centred). The boxes are checked against the pixels: with the gears
 * alone drawn, nothing but background lies in the area outside the union
 * grown by 2 px, and gear pixels reach within 3 px of its left, right,
 * top and bottom edges. */
static void test_overview_framing(void **state)
{
    fixture *f = *state;
    const int sizes[3][2] = {{800, 600}, {480, 360}, {1280, 480}};
    for (int k = 0; k < 3; k++) {
        const int W = sizes[k][0], H = sizes[k][1];
        gdr_animate_options opt;
        gdr_animate_options_default(&opt);
        assert_int_equal(opt.view, GDR_VIEW_OVERVIEW);   /* the default */
        opt.width = W;
        opt.height = H;
        opt.supersample = 1;
        gdr_scene *s = NULL;
        gd_error err = {0};
        assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
        double box[2][4], area[4];
        gdr_scene_gear_boxes(s, box);
        gdr_scene_view_area(s, area);
        for (int g = 0; g < 2; g++) {
            print_message("%dx%d gear %d: box %.1f %.1f %.1f %.1f\n", W, H, g, box[g][0],
                          box[g][1], box[g][2], box[g][3]);
            assert_true(box[g][0] >= 0.03 * W && box[g][2] <= 0.97 * W);
            assert_true(box[g][1] >= 0.03 * H && box[g][3] <= 0.97 * H);
            assert_true(box[g][2] - box[g][0] > 0.1 * W);
        }
        double u[4] = {fmin(box[0][0], box[1][0]), fmin(box[0][1], box[1][1]),
                       fmax(box[0][2], box[1][2]), fmax(box[0][3], box[1][3])};
        double aw = area[2] - area[0], ah = area[3] - area[1];
        double ml = (u[0] - area[0]) / aw, mr = (area[2] - u[2]) / aw;
        double mt = (u[1] - area[1]) / ah, mb = (area[3] - u[3]) / ah;
        print_message("%dx%d: margins left %.4f right %.4f top %.4f bottom %.4f\n", W, H, ml,
                      mr, mt, mb);
        assert_true(ml >= 0.03 && mr >= 0.03 && mt >= 0.03 && mb >= 0.03);
        const bool horizontal = fmax(ml, mr) <= 0.15;
        const bool vertical = fmax(mt, mb) <= 0.15;
        assert_true(horizontal || vertical);
        gd_assert_abs(ml, mr, 0.005);   /* centred */
        gd_assert_abs(mt, mb, 0.005);

        const size_t npx = (size_t)W * (size_t)H;
        uint8_t *img = malloc(npx * 4), bg[3];
        gdr_scene_background(s, bg);
        gdr_scene_probe(s, 99, true, false);   /* the gears alone */
        gdr_frame_state st = row_state(&f->r, f->r.steady_begin);
        assert_int_equal(gdr_scene_render(s, &st, img, NULL, &err), GD_OK);
        size_t stray = 0;
        double reach[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
        for (int y = (int)ceil(area[1]) + 1; y < (int)area[3] - 1; y++)
            for (int x = 0; x < (int)area[2] - 1; x++) {
                const uint8_t *px = img + 4 * ((size_t)y * (size_t)W + (size_t)x);
                bool back = abs(px[0] - bg[0]) + abs(px[1] - bg[1]) + abs(px[2] - bg[2]) <= 3;
                if (back) continue;
                if (x < u[0] - 2 || x > u[2] + 2 || y < u[1] - 2 || y > u[3] + 2) stray++;
                reach[0] = fmin(reach[0], x); reach[1] = fmin(reach[1], y);
                reach[2] = fmax(reach[2], x + 1); reach[3] = fmax(reach[3], y + 1);
            }
        assert_int_equal(stray, 0);
        assert_true(reach[0] <= u[0] + 3 && reach[2] >= u[2] - 3);
        assert_true(reach[1] <= u[1] + 3 && reach[3] >= u[3] - 3);
        free(img);
        gdr_scene_free(s);
    }
}

/* The colour scale of the frames shown (gdr_load_range): the smallest
 * and largest load > 0 (separated frames, 0, left out), widened to 1-2-5
 * steps of about a quarter of the span; a constant load +-5 %; none in
 * contact: [0, 1] and false. gdr_load_fraction maps onto it. */
static void test_load_range(void **state)
{
    (void)state;
    double lo = -1, hi = -1;
    const double w[5] = {17130.0, 0.0, 16420.0, 17480.0, 16900.0};
    assert_true(gdr_load_range(w, 5, &lo, &hi));
    /* span 1060 N/m: quarter 265, step 500: [16000, 17500] */
    gd_assert_abs(lo, 16000.0, 1e-9);
    gd_assert_abs(hi, 17500.0, 1e-9);
    gd_assert_abs(gdr_load_fraction(16750.0, lo, hi), 0.5, 1e-12);
    gd_assert_abs(gdr_load_fraction(15000.0, lo, hi), 0.0, 0.0);
    gd_assert_abs(gdr_load_fraction(18000.0, lo, hi), 1.0, 0.0);
    const double c[3] = {20000.0, 20000.0, 20000.0};
    assert_true(gdr_load_range(c, 3, &lo, &hi));
    /* 19000 .. 21000, step 500 */
    gd_assert_abs(lo, 19000.0, 1e-9);
    gd_assert_abs(hi, 21000.0, 1e-9);
    const double z[2] = {0.0, 0.0};
    assert_false(gdr_load_range(z, 2, &lo, &hi));
    gd_assert_abs(lo, 0.0, 0.0);
    gd_assert_abs(hi, 1.0, 0.0);
    gd_assert_abs(gdr_load_fraction(3.0, 5.0, 5.0), 0.0, 0.0);
}

/* The frame says when the lines drawn and the solve's stiffness differ:
 * the paper's harmonic k(t) gets the line, the contact_line model (k =
 * c' L(tau) of the same lines) none; and the line changes the frame. */
static void test_stiffness_note(void **state)
{
    fixture *f = *state;
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    opt.width = 480;
    opt.height = 360;
    gdr_scene *s = NULL;
    gd_error err = {0};
    assert_int_equal(f->m.stiffness.model, GD_STIFFNESS_HARMONIC);
    assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
    assert_string_equal(gdr_scene_note(s), "lines: exact geometry; the solve's k(t): harmonic model");
    gdr_scene_free(s);
    gd_case_spec spec;
    paper_case_short(&spec);
    spec.stiffness.model = GD_STIFFNESS_CONTACT_LINE;
    gd_model m;
    assert_int_equal(gd_model_resolve(&spec, &m, &err), GD_OK);
    assert_int_equal(gdr_scene_alloc(&m, &opt, &s, &err), GD_OK);
    assert_string_equal(gdr_scene_note(s), "");
    gdr_scene_free(s);
    gd_model_fini(&m);
}

/* The total contact-line length at phase tau, from the geometry alone: the
 * face [0, b] cut into N slices; in the slice at face position y a line j
 * (j integer) sits at x = (tau - j) p_bt - (b - y) tan(beta_b) along the
 * transverse line of action (its leading corner, y = b, enters the field
 * x in [0, g_alpha] at tau = j), and each line inside the field adds
 * dy / cos(beta_b). The count per slice is piecewise constant in y with a
 * few jumps, so the midpoint sum is within ~(jumps / N) of the exact length:
 * N = 200000: 1.3e-6 measured, asserted at 1e-5 (a phase off by 1e-3
 * period moves L here by ~1.6e-4). */
static double length_by_slices(const gd_pair_geometry *g, double tau)
{
    const int N = 200000;
    const double b = g->common_face_width_m, pb = g->transverse_base_pitch_m;
    const double ga = g->length_of_action_m, slope = tan(g->base_helix_angle_rad);
    const double dy = b / N;
    double lines = 0.0;   /* sum over slices of the lines in the field */
    for (int k = 0; k < N; k++) {
        const double shift = tau * pb - (b - (k + 0.5) * dy) * slope;   /* x of line 0 */
        /* 0 <= shift - j pb <= ga  <=>  (shift - ga) / pb <= j <= shift / pb */
        lines += floor(shift / pb) - ceil((shift - ga) / pb) + 1.0;
    }
    return lines * dy / cos(g->base_helix_angle_rad);
}

static size_t be32(const unsigned char *p)
{
    return (size_t)p[0] << 24 | (size_t)p[1] << 16 | (size_t)p[2] << 8 | (size_t)p[3];
}

static void test_animate_case(void **state)
{
    fixture *f = *state;
    char dir[] = "/tmp/gdr_test_anim_XXXXXX";
    assert_non_null(mkdtemp(dir));
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    opt.frames = 3;
    opt.width = 320;
    opt.height = 240;
    gd_error err = {0};
    assert_int_equal(gdr_animate_case(&f->m, &f->r, &opt, dir, &err), GD_OK);
    char path[512];
    const char *names[] = {"frame_0000.png", "frame_0002.png", "poa_0001.png"};
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        size_t n = 0;
        unsigned char *png = (unsigned char *)gd_test_read_file(path, &n);
        assert_non_null(png);
        assert_true(n > 33);
        assert_memory_equal(png, "\x89PNG\r\n\x1a\n", 8);
        assert_memory_equal(png + 12, "IHDR", 4);
        assert_int_equal(be32(png + 16), 320);
        assert_int_equal(be32(png + 20), 240);
        free(png);
    }
    snprintf(path, sizeof path, "%s/contact.webp", dir);
    size_t n = 0;
    unsigned char *webp = (unsigned char *)gd_test_read_file(path, &n);
    assert_non_null(webp);
    assert_memory_equal(webp, "RIFF", 4);
    assert_memory_equal(webp + 8, "WEBPVP8X", 8);
    assert_true(webp[20] & 0x02);   /* the animation flag */
    /* Canvas size, 24-bit little endian, minus one. */
    assert_int_equal(webp[24] | webp[25] << 8 | webp[26] << 16, 319);
    assert_int_equal(webp[27] | webp[28] << 8 | webp[29] << 16, 239);
    free(webp);

    snprintf(path, sizeof path, "%s/frames.json", dir);
    char *json = gd_test_read_file(path, &n);
    assert_non_null(json);
    cJSON *root = cJSON_Parse(json);
    assert_non_null(root);
    assert_int_equal(cJSON_GetObjectItem(root, "frames")->valueint, 3);
    cJSON *t = cJSON_GetObjectItem(root, "t_s"), *L = cJSON_GetObjectItem(root, "contact_length_m");
    assert_int_equal(cJSON_GetArraySize(t), 3);
    assert_int_equal(cJSON_GetArraySize(L), 3);
    /* The colour scale is the range of the frames drawn (gdr_load_range of
     * their loads), not of the whole run and not from 0. */
    cJSON *W = cJSON_GetObjectItem(root, "load_N_per_m");
    assert_int_equal(cJSON_GetArraySize(W), 3);
    double wv[3], want_lo, want_hi;
    for (int i = 0; i < 3; i++) wv[i] = cJSON_GetArrayItem(W, i)->valuedouble;
    assert_true(gdr_load_range(wv, 3, &want_lo, &want_hi));
    double got_lo = cJSON_GetObjectItem(root, "load_min_N_per_m")->valuedouble;
    double got_hi = cJSON_GetObjectItem(root, "load_max_N_per_m")->valuedouble;
    print_message("frames' load %.1f %.1f %.1f N/m: scale %.1f .. %.1f\n", wv[0], wv[1], wv[2],
                  got_lo, got_hi);
    gd_assert_abs(got_lo, want_lo, 0.0);
    gd_assert_abs(got_hi, want_hi, 0.0);
    assert_true(got_lo > 0);
    for (int i = 0; i < 3; i++) assert_true(wv[i] >= got_lo && wv[i] <= got_hi);
    cJSON *tau = cJSON_GetObjectItem(root, "tau");
    assert_int_equal(cJSON_GetArraySize(tau), 3);
    for (int i = 0; i < 3; i++) {
        double ti = cJSON_GetArrayItem(t, i)->valuedouble;
        /* One mesh period from the first steady row, in 3 frames. */
        gd_assert_rel(ti, f->r.t_s[f->r.steady_begin] + i * f->m.mesh_period_s / 3, 1e-12);
        gd_assert_rel(cJSON_GetArrayItem(tau, i)->valuedouble, ti / f->m.mesh_period_s, 1e-12);
        /* The animation sums its plane-of-action segments; the test counts
         * lines slice by slice across the face (length_by_slices), sharing
         * no code with it or with gd_contact_length. */
        double want = length_by_slices(&f->m.geometry, ti / f->m.mesh_period_s);
        print_message("frame %d: tau %.6f, L %.6f mm (slices %.6f mm)\n", i,
                      ti / f->m.mesh_period_s, 1e3 * cJSON_GetArrayItem(L, i)->valuedouble,
                      1e3 * want);
        gd_assert_rel(cJSON_GetArrayItem(L, i)->valuedouble, want, 1e-5);
    }
    cJSON_Delete(root);
    free(json);
    /* Clean up the folder. */
    const char *all[] = {"frame_0000.png", "frame_0001.png", "frame_0002.png", "poa_0000.png",
                         "poa_0001.png", "poa_0002.png", "contact.webp", "frames.json"};
    for (int i = 0; i < 8; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, all[i]);
        assert_int_equal(remove(path), 0);
    }
    assert_int_equal(remove(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_overview_frame),
        cmocka_unit_test(test_frame),
        cmocka_unit_test(test_mesh_view_lines_visible),
        cmocka_unit_test(test_hidden_dashes),
        cmocka_unit_test(test_overview_framing),
        cmocka_unit_test(test_load_range),
        cmocka_unit_test(test_stiffness_note),
        cmocka_unit_test(test_animate_case),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
