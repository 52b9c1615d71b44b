/* test_plane_of_action.c — the contact lines of gdr_plane_of_action.c:
 * their clipped lengths equal gd_contact_length (interval overlap, the
 * contact_line stiffness model) at the same phases, their mean the closed
 * form eps_alpha b / cos(beta_b); their 3D points lie on both gears'
 * un-thinned flanks as gdr_poa_pose_offsets places the gears (drive and
 * coast), so the 3D frames and the stiffness model share one phase; the
 * picture renders at its size, with background corners, deterministically.
 */
#include "gd_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geardyn/geometry.h"
#include "geardyn/stiffness.h"
#include "gdr_gear_mesh.h"
#include "gdr_plane_of_action.h"
#include "gdr_plot.h"

#define PI 3.14159265358979323846

static void pair(double beta_deg, gd_pair_teeth *t, gd_pair_geometry *g)
{
    memset(t, 0, sizeof *t);
    t->normal_module_m = 4e-3;
    t->normal_pressure_angle_rad = 20 * PI / 180;
    t->helix_angle_rad = beta_deg * PI / 180;
    t->pinion = (gd_gear_teeth){.teeth = 28, .face_width_m = 0.070, .addendum_coeff = 1.0,
                                .dedendum_coeff = 1.25};
    t->gear = (gd_gear_teeth){.teeth = 70, .face_width_m = 0.065, .addendum_coeff = 1.0,
                              .dedendum_coeff = 1.25};
    gd_error err = {0};
    assert_int_equal(gd_geometry_resolve(t, g, &err), GD_OK);
}

/* Two computations of one function: 2D clipping of straight lines here,
 * interval overlaps in gd_contact_length; both exact, so they agree to
 * rounding (1e-12 m on lengths of 0.1 m). Spur (0 deg), the paper's 18 deg
 * (eps_alpha 1.603, eps_beta 1.598) and 25 deg, 1000 phases over two
 * periods. */
static void test_lengths_equal_contact_line_model(void **state)
{
    (void)state;
    const double betas[] = {0, 10, 18, 25};
    for (int b = 0; b < 4; b++) {
        gd_pair_teeth t;
        gd_pair_geometry g;
        pair(betas[b], &t, &g);
        gdr_poa p;
        gdr_poa_init(&g, &p);
        gd_assert_rel(p.s_end_m - p.s_start_m, g.length_of_action_m, 1e-12);
        double sum = 0;
        const int n = 1000;
        for (int i = 0; i < n; i++) {
            double tau = 2.0 * i / n, total = 0;
            gdr_poa_segment seg[GDR_POA_MAX_LINES];
            size_t k = gdr_poa_lines(&p, tau, seg, GDR_POA_MAX_LINES, &total);
            double want = gd_contact_length(g.transverse_contact_ratio, g.overlap_ratio,
                                            g.common_face_width_m, g.base_helix_angle_rad, tau);
            gd_assert_abs(total, want, 1e-12);
            double s = 0;
            for (size_t j = 0; j < k; j++) {
                s += seg[j].length_m;
                /* Inside the zone, inclined at beta_b. */
                assert_true(seg[j].x0 >= -1e-12 && seg[j].x1 <= p.g_alpha_m + 1e-12);
                assert_true(seg[j].y0 >= -1e-12 && seg[j].y1 <= p.face_width_m + 1e-12);
                if (betas[b] > 0)
                    gd_assert_rel((seg[j].x1 - seg[j].x0) / (seg[j].y1 - seg[j].y0),
                                  tan(g.base_helix_angle_rad), 1e-9);
            }
            gd_assert_abs(s, total, 1e-15);
            sum += total;
        }
        /* Helical: L is continuous, piecewise linear with 4 kinks a period,
         * so the rectangle rule over 500 points a period errs by O(h^2)
         * (below 1e-5 relative). Spur: L jumps by b twice a period, an
         * error of up to 2 b h / L_mean = 2.3e-3 relative. */
        double mean = sum / n;
        gd_assert_rel(mean, g.transverse_contact_ratio * g.common_face_width_m /
                                cos(g.base_helix_angle_rad), betas[b] > 0 ? 1e-5 : 2.5e-3);
    }
}

/* At the paper's 18 deg and tau = 0.25: two or three lines of 67.9 mm
 * when whole (b / cos beta_b = 65 / 0.95691). */
static void test_whole_line_length(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    pair(18, &t, &g);
    gdr_poa p;
    gdr_poa_init(&g, &p);
    double whole = p.face_width_m / cos(p.base_helix_rad);
    gd_assert_rel(whole, 0.0679272, 1e-5);
    double total = 0;
    gdr_poa_segment seg[GDR_POA_MAX_LINES];
    size_t k = gdr_poa_lines(&p, 0.25, seg, GDR_POA_MAX_LINES, &total);
    assert_true(k >= 2 && k <= 3);
    for (size_t j = 0; j < k; j++) assert_true(seg[j].length_m <= whole * (1 + 1e-12));
}

/* Polar angle of point (x, y, z) in a gear's tooth frame: angle about the
 * centre (cx, 0) minus the gear's angle and the section twist, reduced to
 * the nearest tooth. */
static double tooth_angle(double x, double y, double z, double cx, double angle, const gdr_gear_form *f)
{
    double th = atan2(y, x - cx) - angle - f->twist_rad_per_m * z;
    double pitch = 2 * PI / f->teeth;
    return th - pitch * round(th / pitch);
}

/* The lines' world points at phase tau lie on the pinion's and the wheel's
 * un-thinned flanks when the gears stand at the nominal angles for tau
 * (pinion offset + 2 pi tau / z_p, wheel offset - 2 pi tau / z_g): drive
 * lines on the counter-clockwise flanks, coast lines (phase tau + c0) on
 * the clockwise ones. The involute relation holds to 1e-11 rad (the
 * closed forms only round). */
static void test_lines_lie_on_the_flanks(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    pair(18, &t, &g);
    gdr_poa p;
    gdr_poa_init(&g, &p);
    gdr_gear_form fp, fg;
    gd_error err = {0};
    assert_int_equal(gdr_gear_form_init(&t, &g, GDR_GEAR_PINION, 0, 0, &fp, &err), GD_OK);
    assert_int_equal(gdr_gear_form_init(&t, &g, GDR_GEAR_WHEEL, 0, 0, &fg, &err), GD_OK);
    double ap, ag, c0;
    gdr_poa_pose_offsets(&p, fp.half_base_angle_nominal_rad, fg.half_base_angle_nominal_rad, &ap, &ag, &c0);
    size_t points = 0;
    for (int side = 0; side < 2; side++) {
        for (int i = 0; i < 37; i++) {
            double tau = 0.05 + 0.11 * i;
            double a_p = ap + 2 * PI * tau / fp.teeth, a_g = ag - 2 * PI * tau / fg.teeth;
            gdr_poa_segment seg[GDR_POA_MAX_LINES];
            double total;
            size_t k = gdr_poa_lines(&p, side ? tau + c0 : tau, seg, GDR_POA_MAX_LINES, &total);
            for (size_t j = 0; j < k; j++)
                for (int e = 0; e <= 4; e++) {
                    double u = e / 4.0, xyz[3];
                    gdr_poa_point_world(&p, (gdr_side)side, seg[j].x0 + u * (seg[j].x1 - seg[j].x0),
                                        seg[j].y0 + u * (seg[j].y1 - seg[j].y0), xyz);
                    double rp = hypot(xyz[0], xyz[1]), rg = hypot(xyz[0] - g.centre_distance_m, xyz[1]);
                    double wp = gdr_gear_flank_angle(&fp, rp), wg = gdr_gear_flank_angle(&fg, rg);
                    double sgn = side ? -1 : 1;
                    gd_assert_abs(tooth_angle(xyz[0], xyz[1], xyz[2], 0, a_p, &fp), sgn * wp, 1e-11);
                    gd_assert_abs(tooth_angle(xyz[0], xyz[1], xyz[2], g.centre_distance_m, a_g, &fg),
                                  sgn * wg, 1e-11);
                    /* Between the base and tip circles of both. */
                    assert_true(rp <= g.pinion.tip_radius_m * (1 + 1e-12) && rp >= g.pinion.base_radius_m);
                    assert_true(rg <= g.gear.tip_radius_m * (1 + 1e-12) && rg >= g.gear.base_radius_m);
                    points++;
                }
        }
    }
    assert_true(points > 500);
}

/* The picture: asked size, background corners, opaque, and the same
 * pixels twice. */
static void test_render(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    pair(18, &t, &g);
    gdr_poa p;
    gdr_poa_init(&g, &p);
    enum { W = 640, H = 480 };
    const size_t NPX = (size_t)W * (size_t)H;
    uint8_t *a = malloc(NPX * 4), *b = malloc(NPX * 4);
    gdr_poa_frame f = {0};
    f.title = "test";
    f.t_s = 0.0123;
    f.tau = f.tau_side = 0.3;
    f.delta_m = 60e-6;
    f.backlash_half_m = 50e-6;
    f.k_N_per_m = 4.9e8;
    f.F_n_N = 1785.7;
    f.load_max_N_per_m = 20e3;
    f.in_contact = 1;
    gd_error err = {0};
    assert_int_equal(gdr_poa_render(&p, &f, W, H, a, &err), GD_OK);
    assert_int_equal(gdr_poa_render(&p, &f, W, H, b, &err), GD_OK);
    assert_memory_equal(a, b, NPX * 4);
    const size_t corners[4] = {0, W - 1, NPX - W, NPX - 1};
    for (int c = 0; c < 4; c++) {
        const uint8_t *px = a + 4 * corners[c];
        /* (0.96, 0.96, 0.95) through cairo's 16-bit colours: 245, 245, 243. */
        assert_int_equal(px[0], 245);
        assert_int_equal(px[1], 245);
        assert_int_equal(px[2], 243);
        assert_int_equal(px[3], 255);
    }
    /* The line colour of the load (1785.7 N over L(0.3)) appears. */
    double total;
    gdr_poa_segment seg[GDR_POA_MAX_LINES];
    gdr_poa_lines(&p, 0.3, seg, GDR_POA_MAX_LINES, &total);
    double rgb[3];
    gdr_load_colour(f.F_n_N / total / f.load_max_N_per_m, rgb);
    size_t hits = 0;
    for (size_t i = 0; i < NPX; i++) {
        int ok = 1;
        for (size_t c = 0; c < 3; c++)
            if (abs((int)a[4 * i + c] - (int)lround(rgb[c] * 255)) > 2) ok = 0;
        hits += (size_t)ok;
    }
    assert_true(hits > 500);
    free(a);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lengths_equal_contact_line_model),
        cmocka_unit_test(test_whole_line_length),
        cmocka_unit_test(test_lines_lie_on_the_flanks),
        cmocka_unit_test(test_render),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    gdr_plot_release_caches();   /* fontconfig's caches, for the leak checker */
    return failed;
}
