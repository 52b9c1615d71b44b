/* gdr_gear_mesh.c — the helical involute gear as triangles (the tooth form
 * and its formulas are in gdr_gear_mesh.h).
 *
 * Construction: the transverse outline of one tooth is built once in
 * double precision (involute points spaced evenly in arc length, i.e.
 * evenly in u^2 with u the roll angle, because the involute's arc length
 * from the base circle is r_b u^2 / 2: even spacing in u would crowd the
 * tip). Each patch of the outline is swept along the helix over
 * face_sections + 1 sections; the normal is the cross product of the swept
 * curve's tangent and d/dz of the helical sweep, both exact, so that the
 * flank shading is smooth. End faces are two parts, so that none of
 * their triangles is a sliver: a band, each tooth from the outline down
 * to the chord between two points of a circle just inside the root circle
 * (under the space middles on either side), zipped across the tooth
 * (zip_band), and a disc
 * of bore_points quads between the bore and a polygon whose sides lie
 * beyond that circle and whose corners lie inside the root circle: the
 * two overlap in a thin ring of the same plane, so the face has no crack
 * (a T-junction would let single samples of the background through).
 * (A bore too near the root circle for the disc keeps strips from each
 * outline point down to the bore matched by polar angle: the outline is
 * star-shaped about the axis, so the strip does not fold.) Strips from
 * the outline down to the bore, as before, were triangles a
 * pixel wide and half the gear's radius long: llvmpipe shades 4 x 4 pixel
 * blocks, and such a triangle touched tens of blocks for a few pixels each
 * (a frame without its end faces cost half as much; README, Speed: the
 * animation). Every triangle is counter-clockwise seen from outside
 * the material, so back faces can be culled.
 *
 * It does not model undercut, tip relief, crowning or the generated
 * trochoid; the fillet is the circular-arc approximation named in the header.
 */
#define _XOPEN_SOURCE 700 /* M_PI */
#include "gdr_gear_mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void gdr_mesh_density_default(gdr_mesh_density *d)
{
    d->flank_points = 9;
    d->fillet_points = 4;
    d->root_points = 2;
    d->tip_points = 3;
    d->face_sections = 8;
    d->bore_points = 96;
}

void gdr_mesh_density_overview(gdr_mesh_density *d)
{
    gdr_mesh_density_default(d);
    d->flank_points = 6;
    d->face_sections = 4;
}

static double involute(double a) { return tan(a) - a; }

gd_status gdr_gear_form_init(const gd_pair_teeth *t, const gd_pair_geometry *g,
                             gdr_gear_which which, double backlash_normal_m,
                             double bore_radius_m, gdr_gear_form *out, gd_error *err)
{
    const gd_gear_teeth *gt = which == GDR_GEAR_PINION ? &t->pinion : &t->gear;
    const gd_gear_geometry *gg = which == GDR_GEAR_PINION ? &g->pinion : &g->gear;
    memset(out, 0, sizeof *out);
    if (gt->teeth < 5 || !(gg->base_radius_m > 0) || !(gg->tip_radius_m > gg->base_radius_m))
        return gd_error_set(err, GD_ERR_INPUT,
                            "gear mesh: z = %d, r_b = %g m, r_a = %g m: the tip circle must lie outside the base circle",
                            gt->teeth, gg->base_radius_m, gg->tip_radius_m);
    out->teeth = gt->teeth;
    out->reference_radius_m = gg->pitch_radius_m;
    out->base_radius_m = gg->base_radius_m;
    out->tip_radius_m = gg->tip_radius_m;
    out->root_radius_m = gg->root_radius_m;
    out->face_width_m = gt->face_width_m;
    out->bore_radius_m = bore_radius_m > 0 ? bore_radius_m : gt->bore_radius_m;
    out->fillet_radius_m = 0.38 * t->normal_module_m;
    double z = gt->teeth;
    /* psi_b = s_b / (2 r_b): half the base tooth thickness (ISO 21771). */
    double psi = M_PI / (2 * z) + involute(g->transverse_pressure_angle_rad) +
                 2 * gt->profile_shift * tan(t->normal_pressure_angle_rad) / z;
    double j_bt = backlash_normal_m / cos(g->base_helix_angle_rad);
    out->half_base_angle_nominal_rad = psi;
    out->half_base_angle_rad = psi - j_bt / (4 * gg->base_radius_m);
    double hand = which == GDR_GEAR_PINION ? 1.0 : -1.0;
    out->twist_rad_per_m = hand * tan(t->helix_angle_rad) / gg->pitch_radius_m;
    double a_tip = acos(gg->base_radius_m / gg->tip_radius_m);
    if (out->half_base_angle_rad - involute(a_tip) <= 0)
        return gd_error_set(err, GD_ERR_INPUT,
                            "gear mesh: z = %d: the tooth comes to a point below the tip circle (r_a = %g m)",
                            gt->teeth, gg->tip_radius_m);
    if (out->bore_radius_m >= gg->root_radius_m)
        return gd_error_set(err, GD_ERR_INPUT,
                            "gear mesh: bore radius %g m is not inside the root circle %g m",
                            out->bore_radius_m, gg->root_radius_m);
    return GD_OK;
}

double gdr_gear_flank_angle(const gdr_gear_form *f, double r_m)
{
    double c = f->base_radius_m / r_m;
    if (c > 1) c = 1;
    return f->half_base_angle_rad - involute(acos(c));
}

/* A point of the counter-clockwise-side flank at radius r (involute above
 * r_b, radial line below), with the tangent pointing inward (the outline's
 * direction of travel there) and the unit normal into the tooth space. */
static void flank_point(const gdr_gear_form *f, double r, double p[2], double tng[2],
                        double nrm[2])
{
    double rb = f->base_radius_m, psi = f->half_base_angle_rad;
    if (r <= rb) {
        p[0] = r * cos(psi); p[1] = r * sin(psi);
        tng[0] = -cos(psi); tng[1] = -sin(psi);
        nrm[0] = -sin(psi); nrm[1] = cos(psi);
        return;
    }
    /* The involute as the end of a string unwound from the base circle:
     * tangent point at angle th_T = psi - u, point r_b (e(th_T) + u t(th_T));
     * its derivative is r_b u e(th_T), so the flank normal is t(th_T), the
     * direction of the line of action. */
    double u = sqrt(r * r / (rb * rb) - 1);
    double th = psi - u, c = cos(th), s = sin(th);
    p[0] = rb * (c - u * s); p[1] = rb * (s + u * c);
    tng[0] = -c; tng[1] = -s;
    nrm[0] = -s; nrm[1] = c;
}

static void put(gdr_outline_point *q, double x, double y, double tx, double ty,
                gdr_mesh_part part)
{
    q->x = x; q->y = y; q->tx = tx; q->ty = ty; q->part = part;
}

/* Fillet: centre C = F(r_t) + rho n(r_t) with |C| = r_f + rho (the arc
 * touches the root circle from outside), r_t found by bisection: |C| - r_f
 * - rho is negative at r_t = r_f and positive at the tip. */
static int fillet_fit(const gdr_gear_form *f, double rho, double *r_t, double c[2])
{
    double lo = f->root_radius_m, hi = f->tip_radius_m, p[2], t[2], n[2];
    for (int it = 0; it < 100; it++) {
        double mid = 0.5 * (lo + hi);
        flank_point(f, mid, p, t, n);
        double cx = p[0] + rho * n[0], cy = p[1] + rho * n[1];
        if (hypot(cx, cy) < f->root_radius_m + rho) lo = mid; else hi = mid;
    }
    *r_t = 0.5 * (lo + hi);
    flank_point(f, *r_t, p, t, n);
    c[0] = p[0] + rho * n[0];
    c[1] = p[1] + rho * n[1];
    /* The fillet must end on the root circle before the middle of the space. */
    double half_space = M_PI / f->teeth;
    return *r_t < f->tip_radius_m && atan2(c[1], c[0]) < half_space;
}

gd_status gdr_tooth_outline_init(const gdr_gear_form *f, const gdr_mesh_density *d,
                                 gdr_tooth_outline *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    int nf = d->flank_points, nfi = d->fillet_points, nr = d->root_points, nt = d->tip_points;
    if (nf < 3 || nfi < 2 || nr < 2 || nt < 2)
        return gd_error_set(err, GD_ERR_INPUT,
                            "gear mesh density: flank %d, fillet %d, root %d, tip %d points: need at least 3, 2, 2, 2",
                            nf, nfi, nr, nt);
    double rho = f->fillet_radius_m, r_t = 0, c[2] = {0, 0};
    int fits = 0;
    for (int it = 0; it < 40 && !fits; it++) {
        fits = fillet_fit(f, rho, &r_t, c);
        if (!fits) rho *= 0.8;
    }
    if (!fits)
        return gd_error_set(err, GD_ERR_INPUT,
                            "gear mesh: z = %d: no root fillet fits between r_f = %g m and r_a = %g m",
                            f->teeth, f->root_radius_m, f->tip_radius_m);
    out->fillet_radius_m = rho;
    out->fillet_tangent_radius_m = r_t;

    /* The half H on the counter-clockwise side, from the tooth's centre line
     * at the tip down to the middle of the space; the other side is its
     * mirror image (y -> -y), traversed backwards. */
    int n_below = f->base_radius_m > r_t ? 2 : 0;   /* radial segment: two points suffice */
    size_t nh_side = (size_t)(nf + n_below + nfi - 1 + nr - 1);
    size_t n_tip = (size_t)nt;
    size_t n = 2 * nh_side + n_tip;
    out->pt = calloc(n, sizeof *out->pt);
    if (!out->pt) return gd_error_set(err, GD_ERR_NOMEM, "gear mesh: outline of %zu points", n);
    gdr_outline_point *side = calloc(nh_side, sizeof *side);
    if (!side) {
        gdr_tooth_outline_fini(out);
        return gd_error_set(err, GD_ERR_NOMEM, "gear mesh: outline of %zu points", n);
    }
    size_t k = 0;
    double p[2], t[2], nn[2];
    /* Flank from the tip down to max(r_t, r_b), evenly in u^2. */
    double rb = f->base_radius_m, ra = f->tip_radius_m;
    double r_low = r_t > rb ? r_t : rb;
    double u2a = ra * ra / (rb * rb) - 1, u2l = r_low * r_low / (rb * rb) - 1;
    for (int i = 0; i < nf; i++) {
        double u2 = u2a + (u2l - u2a) * i / (nf - 1);
        double r = rb * sqrt(1 + u2);
        if (i == nf - 1) r = r_low;
        flank_point(f, r, p, t, nn);
        put(&side[k++], p[0], p[1], t[0], t[1], GDR_PART_FLANK_CCW);
    }
    if (n_below) {   /* radial line from r_b (already placed) to r_t */
        flank_point(f, 0.5 * (rb + r_t), p, t, nn);
        put(&side[k++], p[0], p[1], t[0], t[1], GDR_PART_FLANK_CCW);
        flank_point(f, r_t, p, t, nn);
        put(&side[k++], p[0], p[1], t[0], t[1], GDR_PART_FLANK_CCW);
    }
    /* Fillet arc from the tangent point around C (clockwise about C) to the
     * root circle. */
    flank_point(f, r_t, p, t, nn);
    double a0 = atan2(p[1] - c[1], p[0] - c[0]);
    double a1 = atan2(-c[1], -c[0]);           /* towards the axis: the root contact */
    while (a1 > a0) a1 -= 2 * M_PI;
    while (a0 - a1 > 2 * M_PI) a1 += 2 * M_PI;
    for (int i = 1; i < nfi; i++) {
        double a = a0 + (a1 - a0) * i / (nfi - 1);
        put(&side[k++], c[0] + rho * cos(a), c[1] + rho * sin(a), sin(a), -cos(a),
            i == nfi - 1 ? GDR_PART_ROOT : GDR_PART_FILLET);
    }
    /* Root arc to the middle of the space. */
    double rf = f->root_radius_m, th0 = atan2(c[1], c[0]), th1 = M_PI / f->teeth;
    for (int i = 1; i < nr; i++) {
        double th = th0 + (th1 - th0) * i / (nr - 1);
        put(&side[k++], rf * cos(th), rf * sin(th), -sin(th), cos(th), GDR_PART_ROOT);
    }
    /* Assemble: mirrored side reversed (clockwise side, root to tip), tip
     * land, side (tip to root). The mirror of a travel tangent (tx, ty)
     * traversed backwards is (-tx, ty). */
    size_t m = 0;
    out->begin[0] = 0;
    for (size_t i = nh_side; i-- > 0;) {
        gdr_mesh_part part = side[i].part == GDR_PART_FLANK_CCW ? GDR_PART_FLANK_CW : side[i].part;
        put(&out->pt[m++], side[i].x, -side[i].y, -side[i].tx, side[i].ty, part);
    }
    out->count[0] = nh_side;
    out->begin[1] = m;
    double th_tip = atan2(side[0].y, side[0].x);
    for (size_t i = 0; i < n_tip; i++) {
        double th = -th_tip + 2 * th_tip * (double)i / (double)(n_tip - 1);
        put(&out->pt[m++], ra * cos(th), ra * sin(th), -sin(th), cos(th), GDR_PART_TIP);
    }
    out->count[1] = n_tip;
    out->begin[2] = m;
    for (size_t i = 0; i < nh_side; i++) out->pt[m++] = side[i];
    out->count[2] = nh_side;
    out->n = m;
    free(side);
    return GD_OK;
}

void gdr_tooth_outline_fini(gdr_tooth_outline *o)
{
    free(o->pt);
    memset(o, 0, sizeof *o);
}

void gdr_mesh_fini(gdr_mesh *m)
{
    free(m->position);
    free(m->normal);
    free(m->part);
    free(m->tooth);
    free(m->index);
    memset(m, 0, sizeof *m);
}

typedef struct {
    gdr_mesh *m;
    size_t nv, nt;
} builder;

static uint32_t vert(builder *b, double x, double y, double z, double nx, double ny,
                     double nz, gdr_mesh_part part, int tooth)
{
    size_t i = b->nv++;
    double l = sqrt(nx * nx + ny * ny + nz * nz);
    if (l > 0) { nx /= l; ny /= l; nz /= l; }
    float *p = b->m->position + 3 * i, *n = b->m->normal + 3 * i;
    p[0] = (float)x; p[1] = (float)y; p[2] = (float)z;
    n[0] = (float)nx; n[1] = (float)ny; n[2] = (float)nz;
    b->m->part[i] = (uint8_t)part;
    b->m->tooth[i] = (int16_t)tooth;
    return (uint32_t)i;
}

static void tri(builder *b, uint32_t i0, uint32_t i1, uint32_t i2)
{
    uint32_t *t = b->m->index + 3 * b->nt++;
    t[0] = i0; t[1] = i1; t[2] = i2;
}

/* The band of one end face (at z = zz, the outline turned by (ca, sa)):
 * each tooth's polygon, from the ring point under the space middle before
 * it (A, at r_band) up its clockwise side and tip land and down its
 * counter-clockwise side to the next space middle and its ring point (B),
 * zipped across the tooth from the bottom edge A B upwards: the side whose
 * next point is lower advances, so every triangle spans the tooth at
 * about one height (chords below the outline: the tooth is one interval
 * of angle at every radius) instead of a wedge from one flank point down
 * to the circle. ex: the outline points, per_tooth a tooth (the last one
 * its space middle), patch counts as gdr_tooth_outline's. */
#define ZIP_MAX 256   /* points of a chain; a denser outline keeps the strips */

static void zip_band(builder *b, const double *ex, size_t z, size_t per_tooth, const size_t count[3],
                     double r_band, double ca, double sa, double zz, double nz, int side)
{
    uint32_t first = (uint32_t)b->nv;
    for (size_t i = 0; i < z * per_tooth; i++) {
        double x = ca * ex[2 * i] - sa * ex[2 * i + 1], y = sa * ex[2 * i] + ca * ex[2 * i + 1];
        vert(b, x, y, zz, 0, 0, nz, GDR_PART_END, -1);
    }
    uint32_t ring = (uint32_t)b->nv;   /* ring point k: under the space middle ending tooth k */
    for (size_t k = 0; k < z; k++) {
        size_t i = k * per_tooth + per_tooth - 1;
        double x = ca * ex[2 * i] - sa * ex[2 * i + 1], y = sa * ex[2 * i] + ca * ex[2 * i + 1];
        double th = atan2(y, x);
        vert(b, r_band * cos(th), r_band * sin(th), zz, 0, 0, nz, GDR_PART_END, -1);
    }
    size_t c0 = count[0] - 1, c1 = count[1] - 1;   /* points up to TL; tip land after TL up to TR */
    for (size_t k = 0; k < z; k++) {
        size_t kp = (k + z - 1) % z;
        uint32_t t0 = first + (uint32_t)(k * per_tooth);
        /* left chain: A, S0, the clockwise side up to TL, the tip land before TR */
        uint32_t L[ZIP_MAX], R[ZIP_MAX];
        double hl[ZIP_MAX], hr[ZIP_MAX];
        size_t nl = 0, nr = 0;
        L[nl] = ring + (uint32_t)kp; hl[nl++] = r_band;
        L[nl] = first + (uint32_t)(kp * per_tooth + per_tooth - 1); hl[nl++] = 0;
        for (size_t i = 0; i + 1 < c0 + c1; i++) { L[nl] = t0 + (uint32_t)i; hl[nl++] = 0; }
        /* right chain: B, S1, the counter-clockwise side up to TR */
        R[nr] = ring + (uint32_t)k; hr[nr++] = r_band;
        for (size_t i = per_tooth; i-- > c0 + c1 - 1;) { R[nr] = t0 + (uint32_t)i; hr[nr++] = 0; }
        for (size_t i = 1; i < nl; i++) {
            const float *p = b->m->position + 3 * (size_t)L[i];
            hl[i] = hypot((double)p[0], (double)p[1]);
        }
        for (size_t j = 1; j < nr; j++) {
            const float *p = b->m->position + 3 * (size_t)R[j];
            hr[j] = hypot((double)p[0], (double)p[1]);
        }
        size_t i = 0, j = 0;
        while (i + 1 < nl || j + 1 < nr) {
            int left = j + 1 == nr || (i + 1 < nl && hl[i + 1] <= hr[j + 1]);
            uint32_t a = L[i], c = R[j], d = left ? L[i + 1] : R[j + 1];
            /* counter-clockwise seen from +z: (L_i, L_i+1, R_j), (L_i, R_j+1, R_j) */
            if (left) { if (side) tri(b, a, d, c); else tri(b, a, c, d); i++; }
            else { if (side) tri(b, a, d, c); else tri(b, a, c, d); j++; }
        }
    }
}

gd_status gdr_gear_mesh_build(const gdr_gear_form *f, const gdr_mesh_density *d,
                              gdr_mesh *out, gd_error *err)
{
    memset(out, 0, sizeof *out);
    if (d->face_sections < 1 || d->bore_points < 8)
        return gd_error_set(err, GD_ERR_INPUT,
                            "gear mesh density: %d face sections, %d bore points: need at least 1 and 8",
                            d->face_sections, d->bore_points);
    gdr_tooth_outline o;
    gd_status st = gdr_tooth_outline_init(f, d, &o, err);
    if (st != GD_OK) return st;

    size_t z = (size_t)f->teeth, S = (size_t)d->face_sections, nb = (size_t)d->bore_points;
    /* End outline: every tooth's points without the repeated ones (tip
     * corners and the shared space middle). */
    size_t per_tooth = o.n - 3;
    size_t n_end = z * per_tooth;
    size_t nv = z * o.n * (S + 1) + 2 * 2 * n_end + 2 * 2 * nb + 2 * (nb + 1) + 2;
    size_t nt = z * (o.n - 3) * S * 2 + 2 * 2 * n_end + 2 * 2 * nb + 2 * nb;
    if (nv > UINT32_MAX / 2 || nt > SIZE_MAX / (3 * sizeof(uint32_t))) {
        gdr_tooth_outline_fini(&o);
        return gd_error_set(err, GD_ERR_INPUT, "gear mesh: %zu vertices is too many", nv);
    }
    out->position = malloc(3 * nv * sizeof(float));
    out->normal = malloc(3 * nv * sizeof(float));
    out->part = malloc(nv);
    out->tooth = malloc(nv * sizeof(int16_t));
    out->index = malloc(3 * nt * sizeof(uint32_t));
    double *ex = malloc(2 * n_end * sizeof(double));
    if (!out->position || !out->normal || !out->part || !out->tooth || !out->index || !ex) {
        free(ex);
        gdr_mesh_fini(out);
        gdr_tooth_outline_fini(&o);
        return gd_error_set(err, GD_ERR_NOMEM, "gear mesh: %zu vertices", nv);
    }
    builder b = {out, 0, 0};
    double half_b = 0.5 * f->face_width_m, tw = f->twist_rad_per_m;

    /* Flank patches swept along the helix. */
    for (size_t k = 0; k < z; k++) {
        double rot0 = 2 * M_PI * (double)k / (double)z;
        for (int p = 0; p < 3; p++) {
            size_t np = o.count[p];
            uint32_t first = (uint32_t)b.nv;
            for (size_t j = 0; j <= S; j++) {
                double zz = -half_b + f->face_width_m * (double)j / (double)S;
                double a = rot0 + tw * zz, ca = cos(a), sa = sin(a);
                for (size_t i = 0; i < np; i++) {
                    const gdr_outline_point *q = &o.pt[o.begin[p] + i];
                    double x = ca * q->x - sa * q->y, y = sa * q->x + ca * q->y;
                    double tx = ca * q->tx - sa * q->ty, ty = sa * q->tx + ca * q->ty;
                    /* d/dz of the sweep: (-y tw, x tw, 1); normal = T x dP/dz. */
                    double ax = -y * tw, ay = x * tw;
                    double nx = ty, ny = -tx, nz = tx * ay - ty * ax;
                    vert(&b, x, y, zz, nx, ny, nz, q->part, (int)k);
                }
            }
            for (size_t j = 0; j < S; j++)
                for (size_t i = 0; i + 1 < np; i++) {
                    uint32_t v00 = first + (uint32_t)(j * np + i), v10 = v00 + 1;
                    uint32_t v01 = v00 + (uint32_t)np, v11 = v01 + 1;
                    tri(&b, v00, v10, v11);
                    tri(&b, v00, v11, v01);
                }
        }
    }
    /* End faces (the top comment): the band's inner circle r_band and the
     * disc's polygon of nb corners at r_poly, its sides at r_poly cos(pi /
     * nb) from the axis, overlapping the band by 0.4 % of the root radius
     * (a pixel or two at frame scale, far more than the rasteriser's
     * 1/256 pixel of rounding). The corners stay 0.4 % inside the lowest
     * point of the outline (the root circle). A bore too near the root
     * circle for that keeps the strips down to the bore. */
    size_t e = 0;
    double r_low = f->root_radius_m;
    for (size_t k = 0; k < z; k++) {
        double rot0 = 2 * M_PI * (double)k / (double)z, ca = cos(rot0), sa = sin(rot0);
        for (size_t i = 0; i < o.n; i++) {
            if (i == 0 || i == o.begin[1] || i == o.begin[2]) continue;
            const gdr_outline_point *q = &o.pt[i];
            ex[2 * e] = ca * q->x - sa * q->y;
            ex[2 * e + 1] = sa * q->x + ca * q->y;
            r_low = fmin(r_low, hypot(ex[2 * e], ex[2 * e + 1]));
            e++;
        }
    }
    double rbore = f->bore_radius_m;
    double r_poly = (1 - 0.004) * r_low, r_band = r_poly * cos(M_PI / (double)nb) - 0.004 * r_low;
    int disc = r_band > rbore * (1 + 1e-3) && per_tooth + 2 <= ZIP_MAX;
    for (int side = 0; side < 2; side++) {
        double zz = side ? half_b : -half_b, a = tw * zz, ca = cos(a), sa = sin(a);
        double nz = side ? 1.0 : -1.0;
        uint32_t first = (uint32_t)b.nv;
        if (disc) {
            zip_band(&b, ex, z, per_tooth, o.count, r_band, ca, sa, zz, nz, side);
        } else {
            for (size_t i = 0; i < n_end; i++) {
                double x = ca * ex[2 * i] - sa * ex[2 * i + 1], y = sa * ex[2 * i] + ca * ex[2 * i + 1];
                vert(&b, x, y, zz, 0, 0, nz, GDR_PART_END, -1);
                double th = atan2(y, x);
                vert(&b, rbore * cos(th), rbore * sin(th), zz, 0, 0, nz, GDR_PART_END, -1);
            }
            for (size_t i = 0; i < n_end; i++) {
                size_t i1 = (i + 1) % n_end;
                uint32_t o0 = first + (uint32_t)(2 * i), b0 = o0 + 1;
                uint32_t o1 = first + (uint32_t)(2 * i1), b1 = o1 + 1;
                /* Counter-clockwise seen from outside (+z side), reversed on -z. */
                if (side) { tri(&b, o0, o1, b1); tri(&b, o0, b1, b0); }
                else { tri(&b, o0, b1, o1); tri(&b, o0, b0, b1); }
            }
        }
        if (!disc) continue;
        /* The disc: corner i and bore point i at the bore cylinder's
         * angles (2 pi i / nb), so that the face meets the bore's rim. */
        first = (uint32_t)b.nv;
        for (size_t i = 0; i < nb; i++) {
            double th = 2 * M_PI * (double)i / (double)nb, c = cos(th), s = sin(th);
            vert(&b, r_poly * c, r_poly * s, zz, 0, 0, nz, GDR_PART_END, -1);
            vert(&b, rbore * c, rbore * s, zz, 0, 0, nz, GDR_PART_END, -1);
        }
        for (size_t i = 0; i < nb; i++) {
            size_t i1 = (i + 1) % nb;
            uint32_t p0 = first + (uint32_t)(2 * i), q0 = p0 + 1;
            uint32_t p1 = first + (uint32_t)(2 * i1), q1 = p1 + 1;
            if (side) tri(&b, p0, p1, q1); else tri(&b, p0, q1, p1);
            if (rbore > 0) {   /* a solid blank: a fan to the axis, one triangle a corner */
                if (side) tri(&b, p0, q1, q0); else tri(&b, p0, q0, q1);
            }
        }
    }
    /* Bore cylinder, normals towards the axis. */
    if (rbore > 0) {
        uint32_t first = (uint32_t)b.nv;
        for (size_t i = 0; i <= nb; i++) {
            double th = 2 * M_PI * (double)i / (double)nb, c = cos(th), s = sin(th);
            vert(&b, rbore * c, rbore * s, -half_b, -c, -s, 0, GDR_PART_BORE, -1);
            vert(&b, rbore * c, rbore * s, half_b, -c, -s, 0, GDR_PART_BORE, -1);
        }
        for (size_t i = 0; i < nb; i++) {
            uint32_t a0 = first + (uint32_t)(2 * i), a1 = a0 + 1, c0 = a0 + 2, c1 = a0 + 3;
            tri(&b, a0, c1, c0);   /* counter-clockwise seen from the axis */
            tri(&b, a0, a1, c1);
        }
    }
    out->n_vertices = b.nv;
    out->n_triangles = b.nt;
    free(ex);
    gdr_tooth_outline_fini(&o);
    return GD_OK;
}
