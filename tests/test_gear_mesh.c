/* test_gear_mesh.c — the helical gear meshes of gdr_gear_mesh.c against
 * closed forms: the involute relation of every flank vertex to the base
 * circle, the transverse tooth thickness on the reference circle, the
 * tooth count and pitch, and, with both gears placed at the working centre
 * distance, flanks that do not intersect with the backlash as the smallest
 * coast-flank distance. The pair is the paper's (z 28/70, m_n 4 mm,
 * alpha_n 20 deg, beta 18 deg, b 70/65 mm, backlash 100 um): only
 * gd_geometry_resolve is needed.
 */
#include "gd_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geardyn/geometry.h"
#include "gdr_gear_mesh.h"
#include "gdr_plane_of_action.h"

#define PI 3.14159265358979323846

static void paper_pair(gd_pair_teeth *t, gd_pair_geometry *g)
{
    memset(t, 0, sizeof *t);
    t->normal_module_m = 4e-3;
    t->normal_pressure_angle_rad = 20 * PI / 180;
    t->helix_angle_rad = 18 * PI / 180;
    t->pinion = (gd_gear_teeth){.teeth = 28, .face_width_m = 0.070, .addendum_coeff = 1.0,
                                .dedendum_coeff = 1.25};
    t->gear = (gd_gear_teeth){.teeth = 70, .face_width_m = 0.065, .addendum_coeff = 1.0,
                              .dedendum_coeff = 1.25};
    gd_error err = {0};
    assert_int_equal(gd_geometry_resolve(t, g, &err), GD_OK);
}

static double wrap(double a)   /* to (-pi, pi] */
{
    return a - 2 * PI * ceil((a - PI) / (2 * PI));
}

/* Every flank vertex above the base circle satisfies the involute relation
 * theta = +-(psi_b - inv(acos(r_b / r))) once the tooth's index and the
 * helix twist are undone; inv from gd_geometry_involute (independent of the
 * mesh code). Tolerance 2e-6 rad: float positions of about 0.15 m carry a
 * relative rounding of 6e-8, i.e. 1e-7 rad in angle, and the subtraction of
 * the twist adds a few of those. */
static void test_involute_relation(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    paper_pair(&t, &g);
    for (int w = 0; w < 2; w++) {
        gdr_gear_form f;
        gd_error err = {0};
        assert_int_equal(gdr_gear_form_init(&t, &g, (gdr_gear_which)w, 100e-6, 0.02, &f, &err), GD_OK);
        gdr_mesh_density d;
        gdr_mesh_density_default(&d);
        gdr_mesh m;
        assert_int_equal(gdr_gear_mesh_build(&f, &d, &m, &err), GD_OK);
        size_t checked = 0;
        double worst = 0;
        for (size_t i = 0; i < m.n_vertices; i++) {
            int ccw = m.part[i] == GDR_PART_FLANK_CCW, cw = m.part[i] == GDR_PART_FLANK_CW;
            if (!ccw && !cw) continue;
            double x = m.position[3 * i], y = m.position[3 * i + 1], z = m.position[3 * i + 2];
            double r = hypot(x, y);
            if (r <= f.base_radius_m * (1 + 1e-6)) continue;
            double th = wrap(atan2(y, x) - 2 * PI * m.tooth[i] / f.teeth - f.twist_rad_per_m * z);
            double want = f.half_base_angle_rad - gd_geometry_involute(acos(f.base_radius_m / r));
            double e = fabs(th - (ccw ? want : -want));
            if (e > worst) worst = e;
            assert_true(r <= f.tip_radius_m * (1 + 1e-6));
            checked++;
        }
        assert_true(checked >= (size_t)f.teeth * 2 * (size_t)(d.flank_points - 2) * (size_t)d.face_sections);
        gd_assert_abs(worst, 0.0, 2e-6);
        gdr_mesh_fini(&m);
    }
}

/* Arc tooth thickness on the reference circle, interpolated between the
 * outline's flank points (1000 of them: the linear-interpolation error of
 * the involute angle falls as h^2, 1.1e-7 m of thickness with 60 points,
 * so 4e-10 m with 1000), against s = m_t (pi/2 + 2 x tan a_n)
 * minus the gear's share of the backlash, j_bt/2 on the base circle, i.e.
 * (j_bn / cos beta_b) / 2 / cos alpha_t on the reference circle. Numbers:
 * m_t = 4 / cos 18deg = 4.205849 mm, s = 6.606532 mm without backlash and
 * 6.550585 mm with 100 um shared. */
static double thickness_at(const gdr_tooth_outline *o, double r)
{
    double ang[2] = {0, 0};
    for (int side = 0; side < 2; side++) {
        gdr_mesh_part want = side ? GDR_PART_FLANK_CCW : GDR_PART_FLANK_CW;
        for (size_t i = 0; i + 1 < o->n; i++) {
            const gdr_outline_point *a = &o->pt[i], *b = &o->pt[i + 1];
            if (a->part != want || b->part != want) continue;
            double ra = hypot(a->x, a->y), rb = hypot(b->x, b->y);
            if ((ra - r) * (rb - r) > 0 || ra == rb) continue;
            double u = (r - ra) / (rb - ra);
            ang[side] = (1 - u) * atan2(a->y, a->x) + u * atan2(b->y, b->x);
        }
    }
    return r * (ang[1] - ang[0]);
}

static void test_tooth_thickness(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    paper_pair(&t, &g);
    gdr_mesh_density d;
    gdr_mesh_density_default(&d);
    d.flank_points = 1000;
    double mt = t.normal_module_m / cos(t.helix_angle_rad);
    gd_assert_rel(mt, 4.205849e-3, 1e-6);
    for (int w = 0; w < 2; w++) {
        for (int with_backlash = 0; with_backlash < 2; with_backlash++) {
            double jbn = with_backlash ? 100e-6 : 0;
            gdr_gear_form f;
            gd_error err = {0};
            assert_int_equal(gdr_gear_form_init(&t, &g, (gdr_gear_which)w, jbn, 0, &f, &err), GD_OK);
            gdr_tooth_outline o;
            assert_int_equal(gdr_tooth_outline_init(&f, &d, &o, &err), GD_OK);
            double s = thickness_at(&o, f.reference_radius_m);
            double want = mt * PI / 2 - (jbn / cos(g.base_helix_angle_rad)) / 2 /
                                            cos(g.transverse_pressure_angle_rad);
            gd_assert_abs(s, want, 1e-9);
            gd_assert_abs(s, with_backlash ? 6.550585e-3 : 6.606532e-3, 2e-9);
            gdr_tooth_outline_fini(&o);
        }
    }
}

/* z teeth, each tip land centred on 2 pi k / z (after the twist), at r_a. */
static void test_tooth_count(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    paper_pair(&t, &g);
    for (int w = 0; w < 2; w++) {
        gdr_gear_form f;
        gd_error err = {0};
        assert_int_equal(gdr_gear_form_init(&t, &g, (gdr_gear_which)w, 100e-6, 0, &f, &err), GD_OK);
        gdr_mesh_density d;
        gdr_mesh_density_default(&d);
        gdr_mesh m;
        assert_int_equal(gdr_gear_mesh_build(&f, &d, &m, &err), GD_OK);
        int z = f.teeth;
        double *sum = calloc((size_t)z, sizeof *sum);
        int *cnt = calloc((size_t)z, sizeof *cnt);
        int max_tooth = -1;
        for (size_t i = 0; i < m.n_vertices; i++) {
            if (m.part[i] != GDR_PART_TIP) continue;
            int k = m.tooth[i];
            assert_true(k >= 0 && k < z);
            if (k > max_tooth) max_tooth = k;
            double x = m.position[3 * i], y = m.position[3 * i + 1], zz = m.position[3 * i + 2];
            gd_assert_rel(hypot(x, y), f.tip_radius_m, 1e-6);
            sum[k] += wrap(atan2(y, x) - f.twist_rad_per_m * zz - 2 * PI * k / z);
            cnt[k]++;
        }
        assert_int_equal(max_tooth + 1, w ? 70 : 28);
        for (int k = 0; k < z; k++) {
            assert_true(cnt[k] == d.tip_points * (d.face_sections + 1));
            gd_assert_abs(sum[k] / cnt[k], 0.0, 1e-6);
        }
        free(sum);
        free(cnt);
        gdr_mesh_fini(&m);
    }
}

/* ---- Flank distances at the working centre distance. */

typedef struct {
    double a[3], b[3], c[3], n[3];   /* world vertices, outward unit normal */
    double zmin, zmax;
} wtri;

static void to_world(const gdr_mesh *m, size_t i, double angle, double ox, double p[3])
{
    double c = cos(angle), s = sin(angle), x = m->position[3 * i], y = m->position[3 * i + 1];
    p[0] = ox + c * x - s * y;
    p[1] = s * x + c * y;
    p[2] = m->position[3 * i + 2];
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void sub3(const double *a, const double *b, double *o) { for (int i = 0; i < 3; i++) o[i] = a[i] - b[i]; }
static void cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Distance from p to segment [a, b]. */
static double seg_dist(const double *p, const double *a, const double *b)
{
    double ab[3], ap[3];
    sub3(b, a, ab);
    sub3(p, a, ap);
    double u = dot3(ap, ab) / dot3(ab, ab);
    if (u < 0) u = 0;
    if (u > 1) u = 1;
    double d[3] = {ap[0] - u * ab[0], ap[1] - u * ab[1], ap[2] - u * ab[2]};
    return sqrt(dot3(d, d));
}

/* Signed distance from p to triangle t: positive outside the material. */
static double tri_dist(const double *p, const wtri *t)
{
    double ap[3];
    sub3(p, t->a, ap);
    double h = dot3(ap, t->n);
    double q[3] = {p[0] - h * t->n[0], p[1] - h * t->n[1], p[2] - h * t->n[2]};
    /* Inside test of the projection by the edge normals. */
    double e[3], v[3], c[3];
    const double *V[4] = {t->a, t->b, t->c, t->a};
    int inside = 1;
    for (int k = 0; k < 3; k++) {
        sub3(V[k + 1], V[k], e);
        sub3(q, V[k], v);
        cross3(e, v, c);
        if (dot3(c, t->n) < 0) inside = 0;
    }
    if (inside) return h;
    double d = fmin(seg_dist(p, t->a, t->b), fmin(seg_dist(p, t->b, t->c), seg_dist(p, t->c, t->a)));
    return h < 0 ? -d : d;
}

/* Smallest signed distance from the pinion's flank vertices of `part` to
 * the wheel's flank triangles of the same part, both near the mesh zone. */
static double flank_gap(const gdr_mesh *mp, double ap, const gdr_mesh *mg, double ag, double a_w,
                        gdr_mesh_part part)
{
    size_t cap = mg->n_triangles, n = 0;
    wtri *tris = malloc(cap * sizeof *tris);
    for (size_t k = 0; k < mg->n_triangles; k++) {
        const uint32_t *ix = mg->index + 3 * k;
        if (mg->part[ix[0]] != part || mg->part[ix[1]] != part || mg->part[ix[2]] != part) continue;
        wtri *t = &tris[n];
        to_world(mg, ix[0], ag, a_w, t->a);
        to_world(mg, ix[1], ag, a_w, t->b);
        to_world(mg, ix[2], ag, a_w, t->c);
        if (t->a[0] > 0.075 || fabs(t->a[1]) > 0.03) continue;   /* near the zone only */
        double e1[3], e2[3];
        sub3(t->b, t->a, e1);
        sub3(t->c, t->a, e2);
        cross3(e1, e2, t->n);
        double l = sqrt(dot3(t->n, t->n));
        for (int i = 0; i < 3; i++) t->n[i] /= l;
        t->zmin = fmin(t->a[2], fmin(t->b[2], t->c[2]));
        t->zmax = fmax(t->a[2], fmax(t->b[2], t->c[2]));
        n++;
    }
    double best = 1e9;
    for (size_t i = 0; i < mp->n_vertices; i++) {
        if (mp->part[i] != part) continue;
        double p[3];
        to_world(mp, i, ap, 0, p);
        if (p[0] < 0.045 || fabs(p[1]) > 0.03) continue;
        for (size_t k = 0; k < n; k++) {
            if (p[2] < tris[k].zmin - 3e-3 || p[2] > tris[k].zmax + 3e-3) continue;
            double d = tri_dist(p, &tris[k]);
            if (fabs(d) < fabs(best)) best = d;
        }
    }
    free(tris);
    return best;
}

/* With the teeth placed as gdr_poa_pose_offsets places them (un-thinned
 * teeth in tight mesh), each flank pair has half the backlash j_bn/2 =
 * 50 um; turning the pinion on by j_bt / (2 r_bp) closes the drive side to
 * 0 and opens the coast side to the whole backlash, 100 um. Tolerance
 * 5 um, the mesh resolution at this density (40 flank points, 30 sections):
 * flank points 0.2-0.3 mm apart give a chord sag h^2/(8 rho) <= 1 um at the
 * smallest radius of curvature in the zone (rho = s_A = 10.7 mm on the
 * pinion), the nearest vertex lies up to h/2 off the line of closest
 * approach (another (h/2)^2 (1/rho_1 + 1/rho_2)/2 <= 1.5 um), and the
 * sections 2.2 mm apart add a helix chord sag r (dphi)^2/8 of about 1.5 um. */
static void test_backlash_at_working_centre_distance(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    paper_pair(&t, &g);
    gd_error err = {0};
    gdr_gear_form fp, fg;
    assert_int_equal(gdr_gear_form_init(&t, &g, GDR_GEAR_PINION, 100e-6, 0.02, &fp, &err), GD_OK);
    assert_int_equal(gdr_gear_form_init(&t, &g, GDR_GEAR_WHEEL, 100e-6, 0.05, &fg, &err), GD_OK);
    gdr_mesh_density d;
    gdr_mesh_density_default(&d);
    d.flank_points = 40;
    d.face_sections = 30;
    gdr_mesh mp, mg;
    assert_int_equal(gdr_gear_mesh_build(&fp, &d, &mp, &err), GD_OK);
    assert_int_equal(gdr_gear_mesh_build(&fg, &d, &mg, &err), GD_OK);
    gdr_poa poa;
    gdr_poa_init(&g, &poa);
    double ap, ag, c0;
    gdr_poa_pose_offsets(&poa, fp.half_base_angle_nominal_rad, fg.half_base_angle_nominal_rad, &ap, &ag, &c0);
    const double tol = 5e-6, aw = g.centre_distance_m;
    for (int phase = 0; phase < 3; phase++) {   /* three mesh phases */
        double dphi = 2 * PI * phase / (3.0 * fp.teeth);
        double a_p = ap + dphi, a_g = ag - dphi * fp.teeth / fg.teeth;
        double drive = flank_gap(&mp, a_p, &mg, a_g, aw, GDR_PART_FLANK_CCW);
        double coast = flank_gap(&mp, a_p, &mg, a_g, aw, GDR_PART_FLANK_CW);
        gd_assert_abs(drive, 50e-6, tol);
        gd_assert_abs(coast, 50e-6, tol);
        /* Drive flanks closed. */
        double close = 100e-6 / cos(g.base_helix_angle_rad) / 2 / g.pinion.base_radius_m;
        drive = flank_gap(&mp, a_p + close, &mg, a_g, aw, GDR_PART_FLANK_CCW);
        coast = flank_gap(&mp, a_p + close, &mg, a_g, aw, GDR_PART_FLANK_CW);
        assert_true(drive > -tol);   /* no intersection */
        gd_assert_abs(drive, 0.0, tol);
        gd_assert_abs(coast, 100e-6, tol);
    }
    gdr_mesh_fini(&mp);
    gdr_mesh_fini(&mg);
}

/* Every triangle is counter-clockwise seen from outside: its geometric
 * normal agrees with the vertex normals (needed for back-face culling). */
static void test_winding(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    paper_pair(&t, &g);
    gd_error err = {0};
    gdr_gear_form f;
    assert_int_equal(gdr_gear_form_init(&t, &g, GDR_GEAR_PINION, 100e-6, 0.02, &f, &err), GD_OK);
    gdr_mesh_density d;
    gdr_mesh_density_default(&d);
    gdr_mesh m;
    assert_int_equal(gdr_gear_mesh_build(&f, &d, &m, &err), GD_OK);
    size_t bad = 0;
    for (size_t k = 0; k < m.n_triangles; k++) {
        const uint32_t *ix = m.index + 3 * k;
        double p[3][3], e1[3], e2[3], n[3], vn[3] = {0, 0, 0};
        for (int j = 0; j < 3; j++)
            for (int c = 0; c < 3; c++) {
                p[j][c] = m.position[3 * (size_t)ix[j] + (size_t)c];
                vn[c] += m.normal[3 * (size_t)ix[j] + (size_t)c];
            }
        sub3(p[1], p[0], e1);
        sub3(p[2], p[0], e2);
        cross3(e1, e2, n);
        if (dot3(n, n) < 1e-24) continue;   /* degenerate strip corners */
        if (dot3(n, vn) <= 0) bad++;
    }
    assert_int_equal(bad, 0);
    gdr_mesh_fini(&m);
}

/* The end faces (gdr_gear_mesh.c, top comment) at z = +b/2 of both gears,
 * with the test's bore (20 mm) and the animation's display bore (0.45 of
 * the root radius), at the overview's density:
 *   - no crack: every point of a polar grid between the bore and the root
 *     circle (40 radii across, 30 more within 1.5 % below the root circle,
 *     where the band and the disc overlap; 1440 angles) lies in one of
 *     the face's triangles;
 *   - no triangle over a tooth space: the middle of every space, halfway
 *     from the root to the tip circle, lies in none;
 *   - no slivers: the face's triangles' edges add up to under 150 tip
 *     circumferences (measured 55-78; the strips from the outline down to
 *     the bore that the disc replaced: 191-743). */
typedef struct { double x[3], y[3]; } tri2;

static int in_tri(const tri2 *t, double x, double y, double eps)
{
    double d0 = (t->x[1] - t->x[0]) * (y - t->y[0]) - (t->y[1] - t->y[0]) * (x - t->x[0]);
    double d1 = (t->x[2] - t->x[1]) * (y - t->y[1]) - (t->y[2] - t->y[1]) * (x - t->x[1]);
    double d2 = (t->x[0] - t->x[2]) * (y - t->y[2]) - (t->y[0] - t->y[2]) * (x - t->x[2]);
    return (d0 >= -eps && d1 >= -eps && d2 >= -eps) || (d0 <= eps && d1 <= eps && d2 <= eps);
}

#define END_BINS 720

static void test_end_faces(void **state)
{
    (void)state;
    gd_pair_teeth t;
    gd_pair_geometry g;
    paper_pair(&t, &g);
    for (int w = 0; w < 2; w++)
        for (int bore_kind = 0; bore_kind < 2; bore_kind++) {
            const gd_gear_geometry *gg = w ? &g.gear : &g.pinion;
            double bore = bore_kind ? 0.45 * gg->root_radius_m : 0.02;
            gdr_gear_form f;
            gd_error err = {0};
            assert_int_equal(gdr_gear_form_init(&t, &g, (gdr_gear_which)w, 100e-6, bore, &f, &err), GD_OK);
            gdr_mesh_density d;
            gdr_mesh_density_overview(&d);
            gdr_mesh m;
            assert_int_equal(gdr_gear_mesh_build(&f, &d, &m, &err), GD_OK);
            /* The +z face's triangles, binned by the polar angles they span. */
            tri2 *tr = malloc(m.n_triangles * sizeof *tr);
            size_t nt = 0;
            double edges = 0;
            for (size_t k = 0; k < m.n_triangles; k++) {
                const uint32_t *ix = m.index + 3 * k;
                int end = 1;
                for (int j = 0; j < 3; j++)
                    end = end && m.part[ix[j]] == GDR_PART_END && m.normal[3 * (size_t)ix[j] + 2] > 0.5f;
                if (!end) continue;
                for (int j = 0; j < 3; j++) {
                    tr[nt].x[j] = m.position[3 * (size_t)ix[j]];
                    tr[nt].y[j] = m.position[3 * (size_t)ix[j] + 1];
                }
                for (int j = 0; j < 3; j++)
                    edges += hypot(tr[nt].x[(j + 1) % 3] - tr[nt].x[j], tr[nt].y[(j + 1) % 3] - tr[nt].y[j]);
                nt++;
            }
            assert_true(nt > 0);
            size_t *bin_n = calloc(END_BINS, sizeof *bin_n), **bin = calloc(END_BINS, sizeof *bin);
            for (int pass = 0; pass < 2; pass++)
                for (size_t k = 0; k < nt; k++) {
                    double a[3];
                    for (int j = 0; j < 3; j++) a[j] = atan2(tr[k].y[j], tr[k].x[j]);
                    double lo = fmin(a[0], fmin(a[1], a[2])), hi = fmax(a[0], fmax(a[1], a[2]));
                    int wrapped = hi - lo > PI;   /* spans the -x axis: [-pi, lo] and [hi, pi] */
                    if (wrapped) {
                        lo = -PI;
                        hi = PI;
                        for (int j = 0; j < 3; j++) {
                            if (a[j] < 0) lo = fmax(lo, a[j]);
                            else hi = fmin(hi, a[j]);
                        }
                    }
                    for (int b = 0; b < END_BINS; b++) {
                        double b0 = -PI + 2 * PI * b / END_BINS, b1 = b0 + 2 * PI / END_BINS;
                        int hit = wrapped ? (b0 <= lo + 1e-9 || b1 >= hi - 1e-9) : (b1 >= lo - 1e-9 && b0 <= hi + 1e-9);
                        if (!hit) continue;
                        if (pass) bin[b][bin_n[b]] = k;
                        bin_n[b]++;
                    }
                    if (pass == 0 && k == nt - 1)
                        for (int b = 0; b < END_BINS; b++) {
                            bin[b] = malloc((bin_n[b] + 1) * sizeof **bin);
                            bin_n[b] = 0;
                        }
                }
            double rr = gg->root_radius_m, eps = 1e-12;
            size_t holes = 0, points = 0;
            for (int ia = 0; ia < 1440; ia++) {
                double th = -PI + 2 * PI * (ia + 0.37) / 1440, c = cos(th), sn = sin(th);
                int b = (int)((th + PI) / (2 * PI) * END_BINS);
                if (b >= END_BINS) b = END_BINS - 1;
                for (int ir = 0; ir < 70; ir++) {
                    double r = ir < 40 ? bore + (rr - bore) * (ir + 0.5) / 40 : rr * (1 - 0.0005 * (ir - 39));
                    int cov = 0;
                    for (size_t q = 0; q < bin_n[b] && !cov; q++) cov = in_tri(&tr[bin[b][q]], r * c, r * sn, eps);
                    holes += cov ? 0u : 1u;
                    points++;
                }
            }
            assert_int_equal(points, 1440 * 70);
            assert_int_equal(holes, 0);
            /* The spaces' middles: at +-pi/z of the tooth, turned by the helix at z = +b/2. */
            size_t over_space = 0;
            double tw = f.twist_rad_per_m * 0.5 * f.face_width_m, rs = 0.5 * (rr + gg->tip_radius_m);
            for (int k = 0; k < f.teeth; k++) {
                double th = (2 * k + 1) * PI / f.teeth + tw;
                for (size_t q = 0; q < nt; q++) over_space += (size_t)in_tri(&tr[q], rs * cos(th), rs * sin(th), 0);
            }
            assert_int_equal(over_space, 0);
            double ratio = edges / (2 * PI * gg->tip_radius_m);
            print_message("%s, bore %.1f mm: %zu end triangles, edges %.0f tip circumferences\n",
                          w ? "wheel" : "pinion", bore * 1e3, nt, ratio);
            assert_true(ratio < 150);
            for (int b = 0; b < END_BINS; b++) free(bin[b]);
            free(bin);
            free(bin_n);
            free(tr);
            gdr_mesh_fini(&m);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_involute_relation),
        cmocka_unit_test(test_tooth_thickness),
        cmocka_unit_test(test_tooth_count),
        cmocka_unit_test(test_winding),
        cmocka_unit_test(test_end_faces),
        cmocka_unit_test(test_backlash_at_working_centre_distance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
