/* gd_rating_output.c — rating.json (README.md, Output files): the
 * ISO 6336-2/-3 rating (geardyn/rating.h) of one solved case, with the two
 * dynamic factors side by side:
 *   method_B   ISO 6336-1 method B's K_v at the case's speed
 *   simulated  K_v,sim = max F_n / F_static over the steady window, the
 *              summary's dynamic_factor (ISO 6336-1 method A: K_v from a
 *              dynamic analysis)
 * K_Halpha and K_Falpha depend on F_tH = F_t K_A K_v K_Hbeta, so each K_v
 * has its own; every other factor is shared.
 *
 * Not here: the judgement against S_H_min / S_F_min of a review (the
 * report reads this file), sweeps (gd_sweep_output.c writes rating.csv).
 */
#include "gd_rating_output.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_json.h"

#define STANDARD "ISO 6336-1:2019, ISO 6336-2:2019, ISO 6336-3:2019 (method B)"
#define DEFINITION "max F_n / F_static over the steady window"

void gd_rating_output_input(const gd_model *m, gd_rating_input *out)
{
    const gd_pair_geometry *g = &m->geometry;
    const double b_mm = g->common_face_width_m * 1e3;
    const double rb1 = g->pinion.base_radius_m, rb2 = g->gear.base_radius_m;
    const double m1 = m->pinion.inertia_kg_m2 / (rb1 * rb1) / b_mm;
    const double m2 = m->gear.inertia_kg_m2 / (rb2 * rb2) / b_mm;
    const gd_pe_body *p = &m->spec.stiffness.pe.pinion, *q = &m->spec.stiffness.pe.gear;
    const double relief = p->tip_relief_m > q->tip_relief_m ? p->tip_relief_m : q->tip_relief_m;
    *out = (gd_rating_input){.torque_N_m = m->spec.pinion_torque_N_m,
                             .pinion_speed_rpm = m->spec.pinion_speed_rpm,
                             .spec = m->spec.rating,
                             .reduced_mass_kg_per_mm = m1 * m2 / (m1 + m2),
                             .f_pb_um = -1.0,
                             .f_falpha_um = -1.0,
                             .f_Hbeta_um = -1.0,
                             .tip_relief_um = relief * 1e6,
                             .c_m = m->spec.stiffness.c_m,
                             .pinion_bore_radius_m = m->spec.teeth.pinion.bore_radius_m,
                             .gear_bore_radius_m = m->spec.teeth.gear.bore_radius_m};
}

gd_status gd_rating_output_check(const gd_model *m, gd_error *err)
{
    if (!m->spec.rating.enabled)
        return GD_OK;
    gd_rating_input in;
    gd_rating_output_input(m, &in);
    gd_rating_result r;
    return gd_rating_compute(&m->geometry, &in, 1.0, &r, err);
}

static bool num(cJSON *o, const char *key, double v)
{
    return gd_json_add(o, key, cJSON_CreateNumber(v));
}

static cJSON *gear_json(const gd_rating_gear *g, bool pinion)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = num(o, pinion ? "Z_B" : "Z_D", g->Z_BD) && num(o, "Z_NT", g->Z_NT) &&
              num(o, "Z_X", g->Z_X) && num(o, "Y_F", g->Y_F) && num(o, "Y_S", g->Y_S) &&
              num(o, "Y_B", g->Y_B) && num(o, "Y_DT", g->Y_DT) && num(o, "Y_ST", g->Y_ST) &&
              num(o, "Y_NT", g->Y_NT) && num(o, "Y_delta_rel_T", g->Y_delta_rel_T) &&
              num(o, "Y_R_rel_T", g->Y_R_rel_T) && num(o, "Y_X", g->Y_X) &&
              num(o, "sigma_H_lim_MPa", g->sigma_H_lim_MPa) &&
              num(o, "sigma_F_lim_MPa", g->sigma_F_lim_MPa) &&
              num(o, "sigma_HP_MPa", g->sigma_HP_MPa) && num(o, "sigma_FP_MPa", g->sigma_FP_MPa) &&
              /* added keys: where the factors come from */
              num(o, "life_cycles", g->life_cycles) && num(o, "q_s", g->q_s) &&
              num(o, "s_Fn_mm", g->s_Fn_mm) && num(o, "h_Fe_mm", g->h_Fe_mm) &&
              num(o, "rho_F_mm", g->rho_F_mm);
    return gd_json_finish(o, ok);
}

static cJSON *stress_json(const gd_rating_gear_stress *s)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = num(o, "sigma_H0_MPa", s->sigma_H0_MPa) && num(o, "sigma_H_MPa", s->sigma_H_MPa) &&
              num(o, "S_H", s->S_H) && num(o, "sigma_F0_MPa", s->sigma_F0_MPa) &&
              num(o, "sigma_F_MPa", s->sigma_F_MPa) && num(o, "S_F", s->S_F);
    return gd_json_finish(o, ok);
}

static cJSON *dynamic_json(const gd_rating_dynamic *d, bool simulated)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = num(o, "K_v", d->K_v);
    if (simulated)
        ok = ok && gd_json_add(o, "definition", cJSON_CreateString(DEFINITION));
    ok = ok && num(o, "K_Halpha", d->K_Halpha) && num(o, "K_Falpha", d->K_Falpha) &&
         gd_json_add(o, "pinion", stress_json(&d->pinion)) &&
         gd_json_add(o, "gear", stress_json(&d->gear));
    return gd_json_finish(o, ok);
}

static cJSON *rating_json(const gd_model *m, const gd_rating_result *r)
{
    cJSON *root = cJSON_CreateObject();
    bool ok = gd_json_add(root, "case", cJSON_CreateString(m->spec.id)) &&
              gd_json_add(root, "standard", cJSON_CreateString(STANDARD));
    cJSON *op = cJSON_CreateObject();
    ok = ok && gd_json_add(root, "operating", op) &&
         num(op, "torque_N_m", m->spec.pinion_torque_N_m) &&
         num(op, "pinion_speed_rpm", m->spec.pinion_speed_rpm) && num(op, "F_t_N", r->F_t_N) &&
         num(op, "v_m_per_s", r->v_m_per_s) && num(op, "u", r->u);
    cJSON *f = cJSON_CreateObject();
    ok = ok && gd_json_add(root, "factors", f) && num(f, "Z_H", r->Z_H) &&
         num(f, "Z_E_sqrt_MPa", r->Z_E_sqrt_MPa) && num(f, "Z_eps", r->Z_eps) &&
         num(f, "Z_beta", r->Z_beta) && num(f, "K_A", r->K_A) && num(f, "K_Hbeta", r->K_Hbeta) &&
         num(f, "K_Fbeta", r->K_Fbeta) && num(f, "Z_L", r->Z_L) && num(f, "Z_v", r->Z_v) &&
         num(f, "Z_R", r->Z_R) && num(f, "Z_W", r->Z_W) && num(f, "Y_beta", r->Y_beta) &&
         /* added keys: the inputs of the factors */
         num(f, "eps_alpha", r->eps_alpha) && num(f, "eps_beta", r->eps_beta) &&
         num(f, "c_prime_N_per_mm_um", r->c_prime_N_per_mm_um) &&
         num(f, "c_gamma_alpha_N_per_mm_um", r->c_gamma_alpha_N_per_mm_um) &&
         num(f, "f_pb_um", r->f_pb_um) && num(f, "f_falpha_um", r->f_falpha_um) &&
         num(f, "f_Hbeta_um", r->f_Hbeta_um) && num(f, "C_a_um", r->C_a_um) &&
         num(f, "resonance_speed_rpm", r->resonance_speed_rpm) &&
         num(f, "resonance_ratio_N", r->resonance_ratio_N) &&
         num(f, "S_H_min", m->spec.rating.S_H_min) && num(f, "S_F_min", m->spec.rating.S_F_min);
    ok = ok && gd_json_add(root, "pinion", gear_json(&r->pinion, true)) &&
         gd_json_add(root, "gear", gear_json(&r->gear, false));
    cJSON *d = cJSON_CreateObject();
    ok = ok && gd_json_add(root, "dynamic", d) &&
         gd_json_add(d, "method_B", dynamic_json(&r->method_B, false)) &&
         gd_json_add(d, "simulated", dynamic_json(&r->simulated, true));
    return gd_json_finish(root, ok);
}

gd_status gd_rating_output_write(const char *dir, const gd_model *m, double k_v_sim,
                                 gd_error *err)
{
    if (!m->spec.rating.enabled)
        return GD_OK;
    gd_rating_input in;
    gd_rating_output_input(m, &in);
    gd_rating_result r;
    gd_status st = gd_rating_compute(&m->geometry, &in, k_v_sim, &r, err);
    if (st != GD_OK)
        return st;
    char path[GD_PATH_MAX + 16];
    if ((size_t)snprintf(path, sizeof path, "%s/rating.json", dir) >= sizeof path)
        return gd_error_set(err, GD_ERR_IO, "'%s/rating.json': path too long", dir);
    cJSON *root = rating_json(m, &r);
    st = gd_json_write_file(path, root, err);
    cJSON_Delete(root);
    return st;
}

gd_status gd_rating_output_write_from_summary(const char *dir, const gd_model *m,
                                              gd_error *err)
{
    if (!m->spec.rating.enabled)
        return GD_OK;
    char path[GD_PATH_MAX + 16];
    if ((size_t)snprintf(path, sizeof path, "%s/summary.json", dir) >= sizeof path)
        return gd_error_set(err, GD_ERR_IO, "'%s/summary.json': path too long", dir);
    cJSON *root = NULL;
    gd_status st = gd_json_read_file(path, &root, err);
    if (st != GD_OK && st != GD_ERR_INPUT)   /* unparsable: no dynamic_factor, below */
        return st;
    const cJSON *k = cJSON_GetObjectItemCaseSensitive(root, "dynamic_factor");
    if (!cJSON_IsNumber(k)) {
        cJSON_Delete(root);
        return gd_error_set(err, GD_ERR_IO, "%s: no dynamic_factor to rate with", path);
    }
    const double kv = k->valuedouble;
    cJSON_Delete(root);
    return gd_rating_output_write(dir, m, kv, err);
}

gd_status gd_rating_output_sweep_point(const gd_sweep_spec *s, double swept_value,
                                       double k_v_sim, gd_rating_result *out, gd_error *err)
{
    gd_case_spec spec = s->base;
    char value[64];
    snprintf(value, sizeof value, "%.17g", swept_value);
    gd_status st = gd_casefile_apply_override(&spec, s->key, value, err);
    gd_model m;
    if (st == GD_OK)
        st = gd_model_resolve(&spec, &m, err);
    if (st != GD_OK)
        return st;
    gd_rating_input in;
    gd_rating_output_input(&m, &in);
    st = gd_rating_compute(&m.geometry, &in, k_v_sim, out, err);
    gd_model_fini(&m);
    return st;
}
