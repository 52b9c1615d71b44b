/* test_anim_frame_cost.c — what made the animation's 3D frames cheaper
 * (README, Speed) keeps the frames as they were, on the short paper case
 * at 18 deg, 800 x 600, 4x multisampling (the defaults):
 *   - the overview's lighter mesh (gdr_mesh_density_overview): 6 flank
 *     points and 4 face sections, the rest as gdr_mesh_density_default;
 *     the scene has 20 948 triangles in the overview and 47 212 in the
 *     close view (which keeps the default density; both counts with the
 *     end faces as a band and a disc, gdr_gear_mesh.c);
 *   - three overview frames of the lighter mesh against the same frames
 *     of the default mesh: a mean channel difference under 0.03 of 255
 *     and under 0.05 % of the channels more than 16 apart (measured:
 *     0.009 and 0.017 %), while frames a tenth of a mesh period apart
 *     differ far more (the bound is a real one: asserted >= 10x);
 *   - the same frame rendered twice is the same bytes (the plain and the
 *     full fragment programs, the copy of the resolved frame);
 *   - the multisample resolve limited to the rectangle the gears and
 *     lines can cover gives the same bytes as resolving every pixel
 *     (gdr_animate_options.resolve_whole), in the overview, the overview
 *     seen from twice as far (the gears in a small part of the frame) and
 *     the close view (the wheel cut, the gears past the frame's edges).
 * Does not time anything: bench/gdr_bench_frames measures the cost.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "paper_case.h"

#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "gdr_animation.h"
#include "gdr_plot.h"

#define W 800
#define H 600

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
    if (f == NULL || gd_model_resolve(&spec, &f->m, &err) != GD_OK ||
        gd_solve(&f->m, &f->r, &err) != GD_OK) {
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
    gdr_plot_release_caches();
    return 0;
}

static gdr_frame_state row_state(const gd_response *r, size_t row)
{
    gdr_frame_state st = {r->t_s[row],                 r->signal[GD_SIG_TH_P][row],
                          r->signal[GD_SIG_TH_G][row], r->signal[GD_SIG_DELTA][row],
                          r->signal[GD_SIG_K][row],    r->signal[GD_SIG_F_N][row]};
    return st;
}

/* Mean absolute channel difference (of 255) and the share of channels
 * more than 16 apart. */
static void diff(const uint8_t *a, const uint8_t *b, size_t n, double *mean, double *share)
{
    unsigned long long sum = 0, big = 0;
    for (size_t i = 0; i < n; i++) {
        int d = abs((int)a[i] - (int)b[i]);
        sum += (unsigned)d;
        big += d > 16;
    }
    *mean = (double)sum / (double)n;
    *share = (double)big / (double)n;
}

static void test_overview_density(void **state)
{
    (void)state;
    gdr_mesh_density d, o;
    gdr_mesh_density_default(&d);
    gdr_mesh_density_overview(&o);
    assert_int_equal(o.flank_points, 6);
    assert_int_equal(o.face_sections, 4);
    assert_int_equal(o.fillet_points, d.fillet_points);
    assert_int_equal(o.root_points, d.root_points);
    assert_int_equal(o.tip_points, d.tip_points);
    assert_int_equal(o.bore_points, d.bore_points);
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    assert_int_equal(opt.view, GDR_VIEW_OVERVIEW);
    assert_memory_equal(&opt.overview_density, &o, sizeof o);
    assert_memory_equal(&opt.density, &d, sizeof d);
}

static void test_triangles_by_view(void **state)
{
    fixture *f = *state;
    gd_error err = {0};
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    opt.width = 320;
    opt.height = 240;
    gdr_scene *s = NULL;
    assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
    assert_int_equal(gdr_scene_triangles(s), 20948);
    gdr_scene_free(s);
    opt.view = GDR_VIEW_MESH;
    assert_int_equal(gdr_scene_alloc(&f->m, &opt, &s, &err), GD_OK);
    assert_int_equal(gdr_scene_triangles(s), 47212);
    gdr_scene_free(s);
}

static void test_lighter_mesh_same_look(void **state)
{
    fixture *f = *state;
    gd_error err = {0};
    gdr_animate_options light, full;
    gdr_animate_options_default(&light);
    full = light;
    full.overview_density = full.density;
    gdr_scene *sl = NULL, *sf = NULL;
    assert_int_equal(gdr_scene_alloc(&f->m, &light, &sl, &err), GD_OK);
    assert_int_equal(gdr_scene_alloc(&f->m, &full, &sf, &err), GD_OK);
    const size_t n = (size_t)W * H * 4;
    uint8_t *a = malloc(n), *b = malloc(n), *c = malloc(n);
    assert_non_null(a);
    assert_non_null(b);
    assert_non_null(c);
    /* A tenth of a mesh period in rows: the frames' own change. */
    size_t step = (size_t)(0.1 * f->m.mesh_period_s / f->r.dt_row_s + 0.5);
    assert_true(step >= 1);
    for (int k = 0; k < 3; k++) {
        size_t row = f->r.steady_begin + (size_t)k * 7;
        gdr_frame_state st = row_state(&f->r, row), later = row_state(&f->r, row + step);
        assert_int_equal(gdr_scene_render(sl, &st, a, NULL, &err), GD_OK);
        assert_int_equal(gdr_scene_render(sf, &st, b, NULL, &err), GD_OK);
        double mean, share;
        diff(a, b, n, &mean, &share);
        print_message("frame at row %zu: lighter mesh vs default: mean %.4f, %.4f %% > 16\n", row, mean,
                      100 * share);
        assert_true(mean < 0.03);
        assert_true(share < 5e-4);
        assert_int_equal(gdr_scene_render(sf, &later, c, NULL, &err), GD_OK);
        double mean_t, share_t;
        diff(b, c, n, &mean_t, &share_t);
        assert_true(mean_t > 10 * 0.03);
        assert_true(share_t > 10 * 5e-4);
        /* The same frame again: the same bytes. */
        assert_int_equal(gdr_scene_render(sl, &st, c, NULL, &err), GD_OK);
        assert_memory_equal(a, c, n);
    }
    free(a);
    free(b);
    free(c);
    gdr_scene_free(sl);
    gdr_scene_free(sf);
}

static void test_partial_resolve_same_bytes(void **state)
{
    fixture *f = *state;
    gd_error err = {0};
    const size_t n = (size_t)W * H * 4;
    uint8_t *a = malloc(n), *b = malloc(n);
    assert_non_null(a);
    assert_non_null(b);
    for (int v = 0; v < 3; v++) {
        gdr_animate_options part, whole;
        gdr_animate_options_default(&part);
        assert_false(part.resolve_whole); /* the default */
        if (v == 1) part.view_zoom = 0.5;
        if (v == 2) part.view = GDR_VIEW_MESH;
        whole = part;
        whole.resolve_whole = true;
        gdr_scene *sp = NULL, *sw = NULL;
        assert_int_equal(gdr_scene_alloc(&f->m, &part, &sp, &err), GD_OK);
        assert_int_equal(gdr_scene_alloc(&f->m, &whole, &sw, &err), GD_OK);
        uint8_t bg[3];
        gdr_scene_background(sp, bg);
        for (int k = 0; k < 3; k++) {
            gdr_frame_state st = row_state(&f->r, f->r.steady_begin + (size_t)k * 11);
            assert_int_equal(gdr_scene_render(sp, &st, a, NULL, &err), GD_OK);
            assert_int_equal(gdr_scene_render(sw, &st, b, NULL, &err), GD_OK);
            assert_memory_equal(a, b, n);
            /* not a blank frame: most pixels are the background, not all */
            size_t background = 0;
            for (size_t i = 0; i < (size_t)W * H; i++)
                background += a[4 * i] == bg[0] && a[4 * i + 1] == bg[1] && a[4 * i + 2] == bg[2];
            assert_true(background < (size_t)W * H * 95 / 100);
        }
        gdr_scene_free(sp);
        gdr_scene_free(sw);
    }
    free(a);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_overview_density),
        cmocka_unit_test(test_triangles_by_view),
        cmocka_unit_test(test_lighter_mesh_same_look),
        cmocka_unit_test(test_partial_resolve_same_bytes),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
