/* gd_resonance.c — modal energy shares, labels, mesh-harmonic and
 * parametric resonance speeds, Campbell data (definitions in
 * gd_resonance.h).
 *
 * The mesh direction v is rebuilt here from the helix angle and the mesh
 * radii, the same formula gd_model_mesh_direction documents, so that this
 * module needs only the model's data fields.
 */
#include "gd_resonance.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

double gd_resonance_speed_rpm(double frequency_Hz, int harmonic, int pinion_teeth)
{
    assert(harmonic > 0 && pinion_teeth > 0);
    return 60.0 * frequency_Hz / ((double)harmonic * (double)pinion_teeth);
}

double gd_resonance_campbell_Hz(int harmonic, int pinion_teeth, double speed_rpm)
{
    return (double)harmonic * (double)pinion_teeth * speed_rpm / 60.0;
}

static void make_label(gd_mode_energy *e)
{
    if (e->rigid) {
        snprintf(e->label, sizeof e->label, "rigid-body rotation");
        return;
    }
    const double *k = e->kinetic;
    double pinion = k[GD_Q_YP] + k[GD_Q_ZP] + k[GD_Q_THP];
    double dir[3] = {k[GD_Q_YP] + k[GD_Q_YG], k[GD_Q_ZP] + k[GD_Q_ZG], k[GD_Q_THP] + k[GD_Q_THG]};
    static const char *const dir_word[3] = {"line-of-action", "axial", "torsional"};
    int d = 0;
    for (int i = 1; i < 3; i++)
        if (dir[i] > dir[d])
            d = i;
    const char *body = pinion >= 0.6 ? "pinion " : (1.0 - pinion >= 0.6 ? "gear " : "");
    snprintf(e->label, sizeof e->label, "%s%s%s", e->strain_mesh >= 0.5 ? "mesh " : "", body,
             dir[d] >= 0.5 ? dir_word[d] : "coupled");
}

void gd_resonance_mode_energy(const double mass[GD_DOF], const double k_support[GD_SUPPORT_COUNT],
                              double k_mean, const double v[GD_DOF], const double shape[GD_DOF],
                              double omega2, double omega2_max, double frequency_Hz,
                              gd_mode_energy *out)
{
    memset(out, 0, sizeof *out);
    out->frequency_Hz = frequency_Hz;
    memcpy(out->shape, shape, sizeof out->shape);

    double kin = 0.0;
    for (int j = 0; j < GD_DOF; j++) {
        out->kinetic[j] = mass[j] * shape[j] * shape[j];
        kin += out->kinetic[j];
    }
    if (kin > 0.0)
        for (int j = 0; j < GD_DOF; j++)
            out->kinetic[j] /= kin;

    out->rigid = !(omega2 > 1e-9 * omega2_max);
    if (!out->rigid) {
        static const int dof_of_support[GD_SUPPORT_COUNT] = {GD_Q_YP, GD_Q_ZP, GD_Q_YG, GD_Q_ZG};
        double vphi = 0.0;
        for (int j = 0; j < GD_DOF; j++)
            vphi += v[j] * shape[j];
        out->strain_mesh = k_mean * vphi * vphi;
        double total = out->strain_mesh;
        for (int s = 0; s < GD_SUPPORT_COUNT; s++) {
            double q = shape[dof_of_support[s]];
            out->strain_support[s] = k_support[s] * q * q;
            total += out->strain_support[s];
        }
        if (total > 0.0) {
            out->strain_mesh /= total;
            for (int s = 0; s < GD_SUPPORT_COUNT; s++)
                out->strain_support[s] /= total;
        }
    }
    make_label(out);
}

gd_status gd_resonance_compute(const gd_model *m, const gd_modes *modes, gd_resonance *out,
                               gd_error *err)
{
    assert(m != NULL && modes != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    const gd_body *p = &m->pinion, *g = &m->gear;
    double mass[GD_DOF] = {p->mass_kg, p->mass_kg, p->inertia_kg_m2,
                           g->mass_kg, g->mass_kg, g->inertia_kg_m2};
    for (int j = 0; j < GD_DOF; j++)
        if (!(mass[j] > 0.0))
            return gd_error_set(err, GD_ERR_INPUT,
                                "resonance map: mass/inertia %d is %g: must be > 0", j, mass[j]);
    if (p->teeth <= 0)
        return gd_error_set(err, GD_ERR_INPUT, "resonance map: pinion teeth %d: must be > 0",
                            p->teeth);
    double cb = cos(m->helix_angle_rad), sb = sin(m->helix_angle_rad);
    double v[GD_DOF] = {cb, sb, p->mesh_radius_m * cb, -cb, -sb, -g->mesh_radius_m * cb};
    double ks[GD_SUPPORT_COUNT] = {p->k_y_N_per_m, p->k_z_N_per_m, g->k_y_N_per_m, g->k_z_N_per_m};

    double w2max = 0.0;
    for (int i = 0; i < GD_DOF; i++)
        if (modes->omega2[i] > w2max)
            w2max = modes->omega2[i];

    out->modes = GD_DOF;
    out->pinion_teeth = p->teeth;
    out->operating_speed_rpm = m->spec.pinion_speed_rpm;
    out->operating_mesh_frequency_Hz = gd_resonance_campbell_Hz(1, p->teeth,
                                                                 out->operating_speed_rpm);
    double top = out->operating_speed_rpm;
    for (int i = 0; i < GD_DOF; i++) {
        gd_mode_energy *e = &out->mode[i];
        gd_resonance_mode_energy(mass, ks, m->stiffness.mean_N_per_m, v, modes->shape[i],
                                 modes->omega2[i], w2max, modes->frequency_Hz[i], e);
        if (e->rigid)
            continue;
        for (int h = 1; h <= GD_RESONANCE_HARMONICS; h++) {
            gd_crossing *c = &out->crossing[out->crossing_count++];
            c->mode = i;
            c->harmonic = h;
            c->mode_frequency_Hz = e->frequency_Hz;
            c->speed_rpm = gd_resonance_speed_rpm(e->frequency_Hz, h, p->teeth);
            c->mesh_frequency_Hz = e->frequency_Hz / h;
            c->strain_mesh = e->strain_mesh;
            if (h == 1 && c->speed_rpm > top)
                top = c->speed_rpm;
        }
        gd_crossing *q = &out->parametric[out->parametric_count++];
        q->mode = i;
        q->harmonic = 0;
        q->mode_frequency_Hz = e->frequency_Hz;
        q->mesh_frequency_Hz = 2.0 * e->frequency_Hz;
        q->speed_rpm = gd_resonance_speed_rpm(2.0 * e->frequency_Hz, 1, p->teeth);
        q->strain_mesh = e->strain_mesh;
    }
    out->campbell_speed_max_rpm = 1.1 * top;
    return GD_OK;
}
