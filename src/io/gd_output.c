/* gd_output.c — the three contract files of one case (README, Output files):
 * params.json (the resolved model), response.csv (the rows), summary.json
 * (the steady-state figures plus an extension hook's keys).
 *
 * Numbers. The JSON files go through gd_json_stage_file (gd_json.h): every
 * number is the shortest of %.15g, %.16g, %.17g that reads back to the same
 * bits, and a NaN or Inf is refused, naming the key. response.csv uses
 * %.17g as the contract says, written by gd_format.c's formatter,
 * which gives snprintf's exact bytes at a tenth of its cost and always a
 * '.' for the point. glibc's printf is correctly rounded, so both are
 * deterministic.
 *
 * Speed. response.csv is formatted a row at a time with one
 * gd_format_doubles17_room call (which overlaps the row's numbers,
 * gd_format.c) straight into the buffer of a gd_atomic_blocks, which
 * writes it in aligned 512 KiB blocks (gd_atomic_file.h says why); there is
 * no stdio call per number. The same writer takes rows one at a
 * time (gd_output_csv_*), so the pipeline streams them as they are solved
 * and never holds more than the buffer.
 *
 * All three are written through gd_atomic_file; gd_output_write_case stages
 * all three to temporaries and renames them only when all were written.
 */
#include "gd_output.h"

#include <assert.h>
#include <cJSON.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "gd_atomic_file.h"
#include "gd_format.h"
#include "gd_json.h"
#include "gd_pe_output.h"
#include "geardyn/solve.h"

#define SAMPLES_N 512          /* mesh.stiffness.samples_N_per_m (contract: N >= 256) */
#define NUM_MAX 48             /* longest %.17g of a double is 24 characters;
                                  GD_FORMAT_DOUBLE17_ROOM of room for each */

static const char *const column_names[GD_SIGNAL_COUNT] = {
#define GD_SIGNAL_NAME(name, column) column,
    GD_SIGNAL_LIST(GD_SIGNAL_NAME)
#undef GD_SIGNAL_NAME
};

/* ------------------------------------------------------------------ JSON */

/* A tree under construction; the first failure is kept and later adds are
 * skipped (cJSON_Add* on a NULL object are no-ops). Numbers go in as cJSON
 * numbers: gd_json_stage_file prints them and refuses non-finite ones by
 * their key path. */
typedef struct {
    const char *path; /* the file, for messages */
    gd_error *err;
    gd_status st;
} builder;

static void fail_nomem(builder *b)
{
    if (b->st == GD_OK)
        b->st = gd_error_set(b->err, GD_ERR_NOMEM, "'%s': out of memory building JSON",
                             b->path);
}

static cJSON *add_obj(builder *b, cJSON *parent, const char *key)
{
    if (b->st != GD_OK)
        return NULL;
    cJSON *o = cJSON_AddObjectToObject(parent, key);
    if (o == NULL)
        fail_nomem(b);
    return o;
}

static void add_num(builder *b, cJSON *obj, const char *key, double v)
{
    if (b->st == GD_OK && cJSON_AddNumberToObject(obj, key, v) == NULL)
        fail_nomem(b);
}

static void add_bool(builder *b, cJSON *obj, const char *key, bool v)
{
    if (b->st == GD_OK && cJSON_AddBoolToObject(obj, key, v) == NULL)
        fail_nomem(b);
}

static void add_str(builder *b, cJSON *obj, const char *key, const char *v)
{
    if (b->st == GD_OK && cJSON_AddStringToObject(obj, key, v) == NULL)
        fail_nomem(b);
}

static void add_num_array(builder *b, cJSON *obj, const char *key, const double *v, size_t n)
{
    if (b->st == GD_OK && !gd_json_add(obj, key, gd_json_number_array(v, n)))
        fail_nomem(b);
}

/* --------------------------------------------------------- params.json */

static void add_body(builder *b, cJSON *root, const char *key, const gd_body *body)
{
    cJSON *o = add_obj(b, root, key);
    add_num(b, o, "teeth", (double)body->teeth);
    add_num(b, o, "mass_kg", body->mass_kg);
    add_num(b, o, "inertia_kg_m2", body->inertia_kg_m2);
    add_num(b, o, "mesh_radius_m", body->mesh_radius_m);
    add_num(b, o, "k_y_N_per_m", body->k_y_N_per_m);
    add_num(b, o, "k_z_N_per_m", body->k_z_N_per_m);
    add_num(b, o, "c_y_N_s_per_m", body->c_y_N_s_per_m);
    add_num(b, o, "c_z_N_s_per_m", body->c_z_N_s_per_m);
    add_num(b, o, "torque_N_m", body->torque_N_m);
}

static void add_stiffness(builder *b, cJSON *mesh, const gd_stiffness *k)
{
    cJSON *o = add_obj(b, mesh, "stiffness");
    add_str(b, o, "model", gd_stiffness_model_name(k->model));
    add_num(b, o, "mean_N_per_m", k->mean_N_per_m);
    add_num(b, o, "amplitude_N_per_m", k->amplitude_N_per_m);
    add_num(b, o, "phase_rad", k->phase_rad);
    switch (k->model) {
    case GD_STIFFNESS_HARMONIC:
        break;
    case GD_STIFFNESS_CONTACT_LINE:
        add_num(b, o, "per_length_N_per_m2", k->per_length_N_per_m2);
        add_num(b, o, "transverse_contact_ratio", k->eps_alpha);
        add_num(b, o, "overlap_ratio", k->eps_beta);
        add_num(b, o, "face_width_m", k->face_width_m);
        add_num(b, o, "base_helix_angle_rad", k->base_helix_rad);
        break;
    case GD_STIFFNESS_ISO6336:
        add_num(b, o, "q_prime_mm_um_per_N", k->iso.q_prime_mm_um_per_N);
        add_num(b, o, "c_th_N_per_mm_um", k->iso.c_th_N_per_mm_um);
        add_num(b, o, "c_B", k->iso.c_B);
        add_num(b, o, "c_prime_N_per_mm_um", k->iso.c_prime_N_per_mm_um);
        add_num(b, o, "c_gamma_alpha_N_per_mm_um", k->iso.c_gamma_alpha_N_per_mm_um);
        add_num(b, o, "c_gamma_beta_N_per_mm_um", k->iso.c_gamma_beta_N_per_mm_um);
        add_num(b, o, "mesh_stiffness_N_per_m", k->iso.mesh_stiffness_N_per_m);
        break;
    case GD_STIFFNESS_TABLE:
        add_num(b, o, "table_samples", (double)k->table_count);
        break;
    case GD_STIFFNESS_PAPER_LITERAL:
        add_num(b, o, "per_length_N_per_m2", k->per_length_N_per_m2);
        add_num(b, o, "transverse_contact_ratio", k->eps_alpha);
        add_num(b, o, "face_width_m", k->face_width_m);
        break;
    case GD_STIFFNESS_POTENTIAL_ENERGY:
        /* Along the tooth normal, k_t / cos^2(beta_b) (gd_stiffness_pe.c). */
        add_str(b, o, "direction", "tooth_normal");
        add_num(b, o, "slices", (double)k->slices);
        add_num(b, o, "youngs_modulus_pinion_Pa", k->pe.pinion.youngs_modulus_Pa);
        add_num(b, o, "youngs_modulus_gear_Pa", k->pe.gear.youngs_modulus_Pa);
        add_num(b, o, "poisson_ratio_pinion", k->pe.pinion.poisson_ratio);
        add_num(b, o, "poisson_ratio_gear", k->pe.gear.poisson_ratio);
        add_num(b, o, "min_N_per_m", k->min_N_per_m);
        add_num(b, o, "max_N_per_m", k->max_N_per_m);
        add_num(b, o, "iso_mesh_stiffness_N_per_m", k->iso.mesh_stiffness_N_per_m);
        break;
    }
    double samples[SAMPLES_N];
    gd_stiffness_sample(k, SAMPLES_N, samples);
    add_num_array(b, o, "samples_N_per_m", samples, SAMPLES_N);
}

static void build_params(builder *b, cJSON *root, const gd_model *m)
{
    add_str(b, root, "case", m->spec.id);
    add_body(b, root, "pinion", &m->pinion);
    add_body(b, root, "gear", &m->gear);

    cJSON *mesh = add_obj(b, root, "mesh");
    add_num(b, mesh, "helix_angle_rad", m->helix_angle_rad);
    add_num(b, mesh, "backlash_half_m", m->backlash_half_m);
    add_num(b, mesh, "c_m_N_s_per_m", m->c_m_N_s_per_m);
    add_bool(b, mesh, "damping_in_backlash", m->damping_in_backlash);
    add_num(b, mesh, "period_s", m->mesh_period_s);
    add_stiffness(b, mesh, &m->stiffness);

    cJSON *solver = add_obj(b, root, "solver");
    add_str(b, solver, "method", gd_solve_method_name(m->method));
    add_num(b, solver, "dt_s", m->dt_s);
    add_num(b, solver, "t_end_s", m->t_end_s);
    add_num(b, solver, "t_steady_s", m->t_steady_s);

    /* The state vector's order (gd_model.h) is the contract's order. */
    static const char *const state_keys[GD_STATE_DIM] = {
        "y_p_m",         "z_p_m",         "theta_p_rad",       "y_g_m",
        "z_g_m",         "theta_g_rad",   "v_y_p_m_per_s",     "v_z_p_m_per_s",
        "omega_p_rad_per_s", "v_y_g_m_per_s", "v_z_g_m_per_s", "omega_g_rad_per_s"};
    cJSON *init = add_obj(b, root, "initial_state");
    for (int i = 0; i < GD_STATE_DIM; i++)
        add_num(b, init, state_keys[i], m->initial_state[i]);
}

static gd_status stage_params(const char *path, const gd_model *m, gd_atomic_file *f,
                              gd_error *err)
{
    builder b = {path, err, GD_OK};
    cJSON *root = cJSON_CreateObject();
    if (root == NULL)
        fail_nomem(&b);
    else
        build_params(&b, root, m);
    gd_status st = b.st == GD_OK ? gd_json_stage_file(f, path, root, err) : b.st;
    cJSON_Delete(root);
    return st;
}

/* --------------------------------------------------------- summary.json */

static void build_summary(builder *b, cJSON *root, const gd_model *m, const gd_summary *s)
{
    add_str(b, root, "case", m->spec.id);
    cJSON *steady = add_obj(b, root, "steady");
    for (int c = 0; c < GD_SIGNAL_COUNT; c++) {
        const char *name = column_names[c];
        cJSON *o = add_obj(b, steady, name);
        add_num(b, o, "mean", s->steady[c].mean);
        add_num(b, o, "rms", s->steady[c].rms);
        add_num(b, o, "p2p", s->steady[c].p2p);
        add_num(b, o, "min", s->steady[c].min);
        add_num(b, o, "max", s->steady[c].max);
    }
    if (s->has_te) {
        cJSON *o = add_obj(b, steady, "te_m");
        add_num(b, o, "mean", s->te.mean);
        add_num(b, o, "rms", s->te.rms);
        add_num(b, o, "p2p", s->te.p2p);
        add_num(b, o, "min", s->te.min);
        add_num(b, o, "max", s->te.max);
    }
    add_num(b, root, "mesh_frequency_Hz", s->mesh_frequency_Hz);
    cJSON *contact = add_obj(b, root, "contact");
    add_num(b, contact, "loss_fraction", s->loss_fraction);
    add_num(b, contact, "backside_fraction", s->backside_fraction);
    /* An unloaded pair (T_p = 0) has no static force to divide by: null. */
    if (m->pinion.torque_N_m == 0.0) {
        if (b->st == GD_OK && cJSON_AddNullToObject(root, "dynamic_factor") == NULL)
            fail_nomem(b);
    } else {
        add_num(b, root, "dynamic_factor", s->dynamic_factor);
    }
    /* Known only from a solve's steps (a summary of rows alone has none). */
    if (s->contact_from_steps) {
        cJSON *imp = add_obj(b, root, "impacts");
        add_num(b, imp, "drive_side_per_mesh_period", s->drive_impacts_per_mesh_period);
        add_num(b, imp, "back_side_per_mesh_period", s->back_impacts_per_mesh_period);
        add_str(b, imp, "classification", gd_impact_class_name(s->impacts));
    }
}

static gd_status stage_summary(const char *path, const gd_model *m, const gd_summary *s,
                               gd_output_summary_extend_fn extend, void *extend_ctx,
                               gd_atomic_file *f, gd_error *err)
{
    builder b = {path, err, GD_OK};
    if (s->steady_rows == 0)
        return gd_error_set(err, GD_ERR_INPUT,
                            "'%s': no rows with t >= t_steady = %g s (t_end = %g s)", path,
                            m->t_steady_s, m->t_end_s);
    cJSON *root = cJSON_CreateObject();
    if (root == NULL)
        fail_nomem(&b);
    else
        build_summary(&b, root, m, s);
    /* An added key the contract allows (README, Output files). */
    if (b.st == GD_OK)
        b.st = gd_pe_output_summary(root, m, err);
    if (b.st == GD_OK && extend != NULL) {
        gd_status st = extend(root, extend_ctx, err);
        if (st != GD_OK)
            b.st = gd_error_set(err, st, "'%s': the summary extension failed", path);
    }
    gd_status st = b.st == GD_OK ? gd_json_stage_file(f, path, root, err) : b.st;
    cJSON_Delete(root);
    return st;
}

/* --------------------------------------------------------- response.csv */

/* One row of response.csv is at most this long, with the room each
 * number's formatting may write past its text. */
_Static_assert(NUM_MAX >= GD_FORMAT_DOUBLE17_ROOM, "room for gd_format_double17_room");
#define ROW_MAX ((size_t)(GD_SIGNAL_COUNT + 2) * (NUM_MAX + 1) + 1)   /* with te_m */
_Static_assert(ROW_MAX >= GD_FORMAT_DOUBLES17_ROOM(GD_SIGNAL_COUNT + 2) + 1,
               "room for gd_format_doubles17_room and the newline");

static gd_status not_finite_cell(const gd_output_csv *w, size_t row, double t,
                                 const char *column, double v, gd_error *err)
{
    return gd_error_set(err, GD_ERR_INPUT,
                        "'%s': row %zu (t = %.17g s), column %s = %g is not a finite number",
                        w->path, row, t, column, v);
}

gd_status gd_output_csv_open(gd_output_csv *w, const char *path, gd_error *err)
{
    return gd_output_csv_open_te(w, path, false, err);
}

gd_status gd_output_csv_open_te(gd_output_csv *w, const char *path, bool te, gd_error *err)
{
    assert(w != NULL && path != NULL);
    memset(w, 0, sizeof *w);
    w->te = te;
    snprintf(w->path, sizeof w->path, "%s", path);
    gd_status st = gd_atomic_blocks_open(&w->blocks, path, ROW_MAX, err);
    if (st != GD_OK)
        return st;
    char *at = gd_atomic_blocks_end(&w->blocks);
    size_t used = (size_t)snprintf(at, ROW_MAX, "%s", "t_s");
    for (int c = 0; c < GD_SIGNAL_COUNT; c++)
        used += (size_t)snprintf(at + used, ROW_MAX - used, ",%s", column_names[c]);
    if (te)
        used += (size_t)snprintf(at + used, ROW_MAX - used, ",te_m");
    at[used++] = '\n';
    return gd_atomic_blocks_add(&w->blocks, used, err);
}

gd_status gd_output_csv_row(gd_output_csv *w, size_t row, double t, const double *signal,
                            gd_error *err)
{
    return gd_output_csv_row_te(w, row, t, signal, 0.0, err);
}

gd_status gd_output_csv_row_te(gd_output_csv *w, size_t row, double t, const double *signal,
                               double te_m, gd_error *err)
{
    assert(w != NULL && w->blocks.buf != NULL && signal != NULL);
    /* Check the whole row before formatting any of it: a refused row leaves
     * nothing behind in the buffer. */
    if (!isfinite(t))
        return not_finite_cell(w, row, t, "t_s", t, err);
    for (int c = 0; c < GD_SIGNAL_COUNT; c++)
        if (!isfinite(signal[c]))
            return not_finite_cell(w, row, t, column_names[c], signal[c], err);
    if (w->te && !isfinite(te_m))
        return not_finite_cell(w, row, t, "te_m", te_m, err);
    /* One call for the row (the formatter's loop inlines its fast path);
     * ROW_MAX leaves it GD_FORMAT_DOUBLES17_ROOM of the row's numbers. */
    double cells[GD_SIGNAL_COUNT + 2];
    cells[0] = t;
    memcpy(cells + 1, signal, sizeof(double) * GD_SIGNAL_COUNT);
    cells[GD_SIGNAL_COUNT + 1] = te_m;
    char *at = gd_atomic_blocks_end(&w->blocks);
    size_t len = gd_format_doubles17_room(cells, (size_t)GD_SIGNAL_COUNT + 1 + (w->te ? 1 : 0),
                                          at);
    at[len++] = '\n';
    return gd_atomic_blocks_add(&w->blocks, len, err);
}

gd_status gd_output_csv_finish(gd_output_csv *w, gd_error *err)
{
    assert(w != NULL && w->blocks.buf != NULL);
    return gd_atomic_blocks_finish(&w->blocks, err);
}

void gd_output_csv_abort(gd_output_csv *w)
{
    assert(w != NULL);
    gd_atomic_blocks_abort(&w->blocks);
}

gd_status gd_output_csv_end(gd_output_csv *w, gd_status st, gd_error *err)
{
    if (st != GD_OK) {
        gd_output_csv_abort(w);
        return st;
    }
    st = gd_output_csv_finish(w, err);
    if (st == GD_OK)
        st = gd_atomic_file_commit(&w->blocks.file, err);
    return st;
}

/* m: the model the response was solved from, for te_m (e at the row
 * times, as the streamed rows carry it); NULL writes no te_m. */
static gd_status stage_response(const char *path, const gd_model *m, const gd_response *r,
                                gd_atomic_file *f, gd_error *err)
{
    gd_output_csv w;
    const bool te = m != NULL && gd_model_has_excitation(m);
    gd_status st = gd_output_csv_open_te(&w, path, te, err);
    if (st != GD_OK)
        return st;
    double signal[GD_SIGNAL_COUNT];
    for (size_t i = 0; i < r->rows && st == GD_OK; i++) {
        for (int c = 0; c < GD_SIGNAL_COUNT; c++)
            signal[c] = r->signal[c][i];
        double e = 0.0, e_dot;
        if (te)
            gd_model_excitation(m, r->t_s[i] / m->mesh_period_s, &e, &e_dot);
        st = gd_output_csv_row_te(&w, i, r->t_s[i], signal, e, err);
    }
    if (st == GD_OK)
        st = gd_output_csv_finish(&w, err);
    else
        gd_output_csv_abort(&w);
    if (st == GD_OK)
        *f = w.blocks.file;
    return st;
}

/* ---------------------------------------------------------- public API */

struct cJSON *gd_output_params_json(const gd_model *m, gd_error *err)
{
    builder b = {"params.json", err, GD_OK};
    cJSON *root = cJSON_CreateObject();
    if (root == NULL)
        fail_nomem(&b);
    else
        build_params(&b, root, m);
    if (b.st != GD_OK) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

gd_status gd_output_write_params(const char *path, const gd_model *m, gd_error *err)
{
    assert(path != NULL && m != NULL);
    gd_atomic_file f = {0};
    gd_status st = stage_params(path, m, &f, err);
    return st == GD_OK ? gd_atomic_file_commit(&f, err) : st;
}

gd_status gd_output_write_response(const char *path, const gd_response *r, gd_error *err)
{
    assert(path != NULL && r != NULL);
    gd_atomic_file f = {0};
    gd_status st = stage_response(path, NULL, r, &f, err);
    return st == GD_OK ? gd_atomic_file_commit(&f, err) : st;
}

gd_status gd_output_write_summary(const char *path, const gd_model *m, const gd_summary *s,
                                  gd_output_summary_extend_fn extend, void *extend_ctx,
                                  gd_error *err)
{
    assert(path != NULL && m != NULL && s != NULL);
    gd_atomic_file f = {0};
    gd_status st = stage_summary(path, m, s, extend, extend_ctx, &f, err);
    return st == GD_OK ? gd_atomic_file_commit(&f, err) : st;
}

gd_status gd_output_write_case(const char *dir, const gd_model *m, const gd_response *r,
                               const gd_summary *s, gd_output_summary_extend_fn extend,
                               void *extend_ctx, gd_error *err)
{
    assert(dir != NULL && m != NULL && r != NULL && s != NULL);
    const char *id = m->spec.id;
    if (id[0] == '\0' || strchr(id, '/') != NULL || strcmp(id, ".") == 0 ||
        strcmp(id, "..") == 0)
        return gd_error_set(err, GD_ERR_INPUT,
                            "case id '%s' cannot be a folder name (empty, '.', '..' or with '/')",
                            id);

    /* Room for "/" and the longest file name within GD_ATOMIC_PATH_MAX. */
    char folder[GD_ATOMIC_PATH_MAX - 16];
    char paths[3][GD_ATOMIC_PATH_MAX];
    static const char *const names[3] = {"params.json", "response.csv", "summary.json"};
    if ((size_t)snprintf(folder, sizeof folder, "%s/%s", dir, id) >= sizeof folder)
        return gd_error_set(err, GD_ERR_IO, "output folder '%s/%s' is too long", dir, id);
    for (int i = 0; i < 3; i++)
        snprintf(paths[i], sizeof paths[i], "%s/%s", folder, names[i]);

    gd_status st = gd_atomic_file_mkdirs(folder, err);
    if (st != GD_OK)
        return st;

    /* Stage all three, rename only when all are complete: a failure leaves
     * whatever the folder held before, untouched. */
    gd_atomic_file f[3] = {{0}};
    /* solver.write_response = false: no response.csv (README, Output files). */
    const bool response = !m->spec.omit_response;
    st = stage_params(paths[0], m, &f[0], err);
    if (st == GD_OK && response)
        st = stage_response(paths[1], m, r, &f[1], err);
    if (st == GD_OK)
        st = stage_summary(paths[2], m, s, extend, extend_ctx, &f[2], err);
    int committed = 0;
    for (; st == GD_OK && committed < 3; committed++)
        if (committed != 1 || response)
            st = gd_atomic_file_commit(&f[committed], err);
    /* An earlier run's response.csv would not be of these params.json. */
    if (st == GD_OK && !response)
        remove(paths[1]);
    if (st != GD_OK) {
        for (int i = 0; i < 3; i++)
            gd_atomic_file_abort(&f[i]);
        /* A rename failed after another succeeded (rare: the same folder
         * took the temporaries): remove all three names, so that no mixed
         * set of this run's and an earlier run's files remains. */
        bool any = false;
        for (int i = 0; i < 3; i++)
            any = any || f[i].state == GD_ATOMIC_COMMITTED;
        for (int i = 0; any && i < 3; i++)
            remove(paths[i]);
    }
    return st;
}
