/* gd_casefile_rating.c — the load-time checks of a case the file's [rating]
 * section rates (README.md, case-file reference, [rating]): a pair outside
 * the range of the ISO 6336 formulas the rating uses is refused here, with
 * the file, the line and the key, before anything is solved:
 *
 *   helix angle > 30 deg                    ISO 6336-3's Y_beta
 *   eps_alpha outside [1, 2.5)              ISO 6336-2's Z_eps, ISO 6336-1's C_v
 *   x1 + x2 outside [-0.5, 2]               ISO 6336-1 Table 9's c' (method B K_v)
 *   pinion torque <= 0                      a rating of the driving flanks
 *   hardness outside the ISO 6336-5 line    when a limit stress comes from the material
 *
 * The rating library (geardyn/rating.h, analysis layer) refuses the same
 * pairs again, and those it can only judge from the tooth root (q_s of
 * Y_S, the rim of Y_B); this file cannot call it (the case layer sits below
 * it), so the ranges are repeated here and kept in step with gd_rating.c.
 */
#include "gd_casefile_impl.h"

#include <assert.h>
#include <stdarg.h>
#include <stdio.h>

#include "gd_casekeys.h"
#include "geardyn/geometry.h"

#define PI 3.14159265358979323846

static void blame(gd_casefile_reader *r, const gd_casefile_origin *o, const char *section,
                  const char *name, double value, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* "FILE:LINE: key = value: [rating]: why" at the key's line, or at the
 * [rating] header for a key left at its default. */
static void blame(gd_casefile_reader *r, const gd_casefile_origin *o, const char *section,
                  const char *name, double value, const char *fmt, ...)
{
    char why[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    long k = gd_casekeys_find(gd_casekeys_section_find(section), name);
    assert(k >= 0);
    const gd_casefile_origin *at = &o[k];
    if (at->line > 0 && at->study != NULL)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: study '%s': %s.%s = %g: [rating]: %s", r->path,
                         at->line, at->study, section, name, value, why);
    else if (at->line > 0)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s = %g: [rating]: %s", r->path, at->line,
                         name, value, why);
    else
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [rating]: %s.%s = %g (its default): %s",
                         r->path, r->rating_line, section, name, value, why);
}

void gd_casefile_check_rating(gd_casefile_reader *r, const gd_case_spec *c,
                              const gd_casefile_origin *o)
{
    const double beta_deg = c->teeth.helix_angle_rad * 180.0 / PI;
    if (beta_deg > 30.0 + 1e-12) {
        blame(r, o, "pair", "helix_angle_deg", beta_deg,
              "the rating needs a helix angle <= 30 deg (ISO 6336-3's Y_beta holds up to 30 "
              "deg)");
        return;
    }
    if (!(c->pinion_torque_N_m > 0.0)) {
        blame(r, o, "operation", "pinion_torque_N_m", c->pinion_torque_N_m,
              "the rating needs a positive driving torque");
        return;
    }
    const gd_rating_spec *s = &c->rating;
    const bool from_material = s->sigma_H_lim_MPa <= 0.0 || s->sigma_F_lim_MPa <= 0.0;
    const bool nitrided = s->material == GD_RATING_NITRIDED;
    const double lo = nitrided ? 650.0 : 600.0, hi = nitrided ? 900.0 : 800.0;
    if (from_material && !(s->hardness_HV >= lo && s->hardness_HV <= hi)) {
        blame(r, o, "rating", "hardness_HV", s->hardness_HV,
              "the ISO 6336-5 %s lines cover HV %g to %g; give sigma_H_lim_MPa and "
              "sigma_F_lim_MPa for another hardness",
              nitrided ? "nitrided" : "case-hardened", lo, hi);
        return;
    }
    gd_pair_geometry g;
    gd_error e;
    gd_error_init(&e);
    if (gd_geometry_resolve(&c->teeth, &g, &e) != GD_OK)
        return;   /* the model's resolve reports the geometry with its key */
    const double xs = c->teeth.pinion.profile_shift + c->teeth.gear.profile_shift;
    if (!(xs >= -0.5 && xs <= 2.0)) {
        /* the pinion's shift, unless only the gear's was written */
        const long kp = gd_casekeys_find(GD_SEC_PINION, "profile_shift");
        const long kg = gd_casekeys_find(GD_SEC_GEAR, "profile_shift");
        assert(kp >= 0 && kg >= 0);
        const bool gear = o[kp].line == 0 && o[kg].line > 0;
        blame(r, o, gear ? "gear" : "pinion", "profile_shift",
              gear ? c->teeth.gear.profile_shift : c->teeth.pinion.profile_shift,
              "x1 + x2 = %.6g outside [-0.5, 2], where ISO 6336-1 Table 9's c' (for method "
              "B K_v) holds",
              xs);
        return;
    }
    const double ea = g.transverse_contact_ratio;
    if (!(ea >= 1.0 && ea < 2.5)) {
        blame(r, o, "pinion", "addendum_coeff", c->teeth.pinion.addendum_coeff,
              "case '%s': eps_alpha = %.6g outside [1, 2.5), where ISO 6336-2's Z_eps and "
              "ISO 6336-1's method B K_v hold",
              c->id, ea);
    }
}
