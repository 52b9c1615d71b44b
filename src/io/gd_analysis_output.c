/* gd_analysis_output.c — assembles the frequency-domain analysis of a case
 * and writes spectrum.csv, modes.json and the summary.json additions
 * (formats at the top of gd_analysis_output.h).
 *
 * Not here: the contract files (gd_output.c) and any figure; this module
 * only serialises what gd_spectrum, gd_periodicity and gd_resonance computed.
 */
#include "gd_analysis_output.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_format.h"
#include "gd_json.h"

static const char *const kinetic_keys[GD_DOF] = {"y_p", "z_p", "theta_p", "y_g", "z_g", "theta_g"};
static const char *const support_keys[GD_SUPPORT_COUNT] = {"support_y_p", "support_z_p",
                                                           "support_y_g", "support_z_g"};

/* At most the last spectrum_periods periods (0: all); the periodicity
 * takes the samples of those periods and the one after them. */
static size_t max_periods(const gd_model *m)
{
    return m->spec.spectrum_periods > 0 ? (size_t)m->spec.spectrum_periods : 0;
}

gd_status gd_analysis_plan_make(const gd_model *m, size_t rows, size_t steady_begin,
                                double dt_row_s, gd_analysis_plan *out, gd_error *err)
{
    assert(m != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    /* The layout alone: rows, steady_begin and the spacing (no t_s). */
    const gd_response shape = {.rows = rows, .dt_row_s = dt_row_s, .steady_begin = steady_begin};
    gd_status st = gd_spectrum_trailing_window(&shape, m->mesh_period_s,
                                               m->rows_per_mesh_period, max_periods(m),
                                               &out->spectrum, err);
    if (st != GD_OK)
        return st;
    const size_t mp = max_periods(m);
    st = gd_periodicity_plan_make(rows, steady_begin, dt_row_s, m->mesh_period_s,
                                  mp > 0 ? mp + 1 : 0, &out->periodicity, err);
    if (st != GD_OK)
        return st;
    out->keep_begin = out->spectrum.begin < out->periodicity.keep_begin
                          ? out->spectrum.begin
                          : out->periodicity.keep_begin;
    return GD_OK;
}

/* The plan of r, with the window's start time from r's own row times. */
static gd_status plan_of(const gd_model *m, const gd_response *r, gd_analysis_plan *plan,
                         gd_analysis_rows *rows, gd_error *err)
{
    gd_status st = gd_analysis_plan_make(m, r->rows, r->steady_begin, r->dt_row_s, plan, err);
    if (st != GD_OK)
        return st;
    if (r->t_s != NULL)
        plan->spectrum.t_begin_s = r->t_s[plan->spectrum.begin];
    rows->row0 = 0;
    rows->t_s = r->t_s;
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        rows->signal[s] = r->signal[s];
    return GD_OK;
}

size_t gd_analysis_window_rows(const gd_model *m, const gd_response *r)
{
    gd_analysis_plan plan;
    if (gd_analysis_plan_make(m, r->rows, r->steady_begin, r->dt_row_s, &plan, NULL) != GD_OK)
        return 0;
    return plan.spectrum.rows;
}

gd_status gd_analysis_compute_rows(const gd_model *m, const gd_analysis_plan *plan,
                                   const gd_analysis_rows *rows, gd_window w, gd_spectrum *ws,
                                   gd_analysis *out, gd_error *err)
{
    return gd_analysis_compute_rows_keep(m, plan, rows, w, ws, NULL, out, err);
}

gd_status gd_analysis_compute_rows_keep(const gd_model *m, const gd_analysis_plan *plan,
                                        const gd_analysis_rows *rows, gd_window w,
                                        gd_spectrum *ws, double *amp_all, gd_analysis *out,
                                        gd_error *err)
{
    assert(m != NULL && plan != NULL && rows != NULL && ws != NULL && out != NULL);
    assert(rows->row0 <= plan->keep_begin);
    memset(out, 0, sizeof *out);
    out->window = w;
    const gd_spectrum_window *win = &plan->spectrum;
    size_t bins = gd_spectrum_bins(win->rows);
    size_t pscratch = GD_PERIODICITY_SIGNALS * plan->periodicity.samples;
    /* One signal's amplitudes at a time, unless amp_all keeps them all. */
    const size_t amp_room = amp_all != NULL ? 0 : bins;
    double *scratch = malloc((amp_room + pscratch + 1) * sizeof *scratch);
    if (scratch == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "analysis: out of memory for %zu bins", bins);
    const double *sig[GD_SIGNAL_COUNT];
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        sig[s] = rows->signal[s] + (win->begin - rows->row0);
    gd_status st = amp_all != NULL
                       ? gd_spectrum_harmonics_keep(ws, sig, win, w, amp_all, &out->harmonics,
                                                    err)
                       : gd_spectrum_harmonics_at(ws, sig, win, w, scratch, NULL,
                                                  &out->harmonics, err);
    if (st == GD_OK) {
        const gd_periodicity_plan *pp = &plan->periodicity;
        const gd_signal *which = gd_periodicity_signals();
        const double *x[GD_PERIODICITY_SIGNALS];
        for (int q = 0; q < GD_PERIODICITY_SIGNALS; q++)
            x[q] = rows->signal[which[q]];
        double t_first = (double)pp->first_row * pp->dt_row_s;
        if (rows->t_s != NULL && pp->first_row < pp->rows)
            t_first = rows->t_s[pp->first_row - rows->row0];
        st = gd_periodicity_classify_rows(pp, x, rows->row0, t_first, scratch + amp_room,
                                          &out->periodicity, err);
    }
    free(scratch);
    return st;
}

gd_status gd_analysis_compute(const gd_model *m, const gd_response *r, gd_window w,
                              gd_spectrum *ws, gd_analysis *out, gd_error *err)
{
    assert(m != NULL && r != NULL && ws != NULL && out != NULL);
    gd_analysis_plan plan;
    gd_analysis_rows rows;
    gd_status st = plan_of(m, r, &plan, &rows, err);
    if (st != GD_OK) {
        memset(out, 0, sizeof *out);
        return st;
    }
    return gd_analysis_compute_rows(m, &plan, &rows, w, ws, out, err);
}

/* cJSON_Create* return NULL on out-of-memory and gd_json_add refuses a
 * NULL; one flag collects every failure so each builder has a single exit.
 * Numbers go in as cJSON numbers: the writer (gd_json.h) prints them so
 * that they read back exactly and refuses a non-finite one. */
cJSON *gd_analysis_harmonics_json(const gd_harmonics *h)
{
    assert(h != NULL);
    cJSON *o = cJSON_CreateObject();
    bool ok = o != NULL;
    const gd_spectrum_window *w = &h->window;
    ok = ok && gd_json_add(o, "window", cJSON_CreateString(gd_window_name(h->window_kind)));
    ok = ok && gd_json_add(o, "t_begin_s", cJSON_CreateNumber(w->t_begin_s));
    ok = ok && gd_json_add(o, "rows", cJSON_CreateNumber((double)w->rows));
    ok = ok && gd_json_add(o, "mesh_periods", cJSON_CreateNumber((double)w->periods));
    ok = ok && gd_json_add(o, "mesh_frequency_Hz", cJSON_CreateNumber(h->mesh_frequency_Hz));
    ok = ok && gd_json_add(o, "frequency_resolution_Hz",
                           cJSON_CreateNumber(1.0 / ((double)w->rows * w->dt_s)));
    ok = ok && gd_json_add(o, "phase_reference",
                           cJSON_CreateString("x(t) = mean + sum_h amplitude_h cos(2 pi h t / "
                                              "T_m + phase_h), t from 0"));
    double orders[GD_HARMONIC_ORDERS];
    for (int i = 0; i < GD_HARMONIC_ORDERS; i++)
        orders[i] = i + 1;
    ok = ok && gd_json_add(o, "orders", gd_json_number_array(orders, GD_HARMONIC_ORDERS));
    cJSON *sig = ok ? cJSON_CreateObject() : NULL;   /* after a failure: added nowhere, a leak */
    ok = ok && gd_json_add(o, "signals", sig);
    for (int s = 0; ok && s < GD_SIGNAL_COUNT; s++) {
        cJSON *e = cJSON_CreateObject();
        ok = gd_json_add(sig, gd_signal_name((gd_signal)s), e);
        ok = ok && gd_json_add(e, "amplitude",
                               gd_json_number_array(h->amplitude[s], GD_HARMONIC_ORDERS));
        ok = ok && gd_json_add(e, "phase_rad",
                               gd_json_number_array(h->phase_rad[s], GD_HARMONIC_ORDERS));
    }
    return gd_json_finish(o, ok);
}

cJSON *gd_analysis_periodicity_json(const gd_periodicity *p)
{
    assert(p != NULL);
    char msg[512];
    cJSON *o = cJSON_CreateObject();
    bool ok = o != NULL;
    ok = ok && gd_json_add(o, "class", cJSON_CreateString(p->class_name));
    ok = ok && gd_json_add(o, "n", cJSON_CreateNumber(p->n));
    /* spread is finite whenever samples >= 2; 0 for "too short". */
    ok = ok && gd_json_add(o, "spread", cJSON_CreateNumber(isfinite(p->spread) ? p->spread : 0.0));
    ok = ok && gd_json_add(o, "tolerance", cJSON_CreateNumber(GD_PERIODICITY_TOL));
    ok = ok && gd_json_add(o, "samples", cJSON_CreateNumber((double)p->samples));
    ok = ok && gd_json_add(o, "settled", cJSON_CreateBool(p->cls == GD_PERIODIC));
    cJSON *by = ok ? cJSON_CreateObject() : NULL;
    ok = ok && gd_json_add(o, "spread_by_n", by);
    for (int n = 1; ok && n <= GD_PERIODICITY_MAX_N; n++) {
        if (p->spread_n[n] < 0.0)
            continue;
        char key[4];
        snprintf(key, sizeof key, "%d", n);
        ok = gd_json_add(by, key, cJSON_CreateNumber(p->spread_n[n]));
    }
    ok = ok && gd_json_add(o, "message",
                           cJSON_CreateString(gd_periodicity_describe(p, msg, sizeof msg)));
    if (p->cls == GD_NOT_SETTLED || p->cls == GD_TOO_SHORT)
        ok = ok && gd_json_add(o, "suggestion",
                               cJSON_CreateString("lengthen the run: raise t_end (and t_steady "
                                                  "with it) until the steady window starts "
                                                  "after the transient"));
    return gd_json_finish(o, ok);
}

gd_status gd_analysis_summary_extend(cJSON *summary, void *ctx, gd_error *err)
{
    assert(summary != NULL && ctx != NULL);
    const gd_analysis *a = ctx;
    if (cJSON_GetObjectItemCaseSensitive(summary, "harmonics") != NULL ||
        cJSON_GetObjectItemCaseSensitive(summary, "periodicity") != NULL)
        return gd_error_set(err, GD_ERR_INPUT,
                            "summary.json already has \"harmonics\" or \"periodicity\"");
    if (!gd_json_add(summary, "harmonics", gd_analysis_harmonics_json(&a->harmonics)) ||
        !gd_json_add(summary, "periodicity", gd_analysis_periodicity_json(&a->periodicity)))
        return gd_error_set(err, GD_ERR_NOMEM, "summary.json: out of memory for the analysis");
    return GD_OK;
}

/* %.17g: always reads back as the same double. (Searching for the
 * shortest of %.15g..%.17g that round-trips made the file 10 % smaller
 * but writing it three times slower, slower than the solve itself.)
 * gd_format_double17 writes snprintf's exact bytes, faster; it takes
 * finite values only, so anything else still goes through snprintf. */
static int format_double(char *buf, size_t size, double x)
{
    if (!isfinite(x) || size <= GD_FORMAT_DOUBLE17_MAX)
        return snprintf(buf, size, "%.17g", x);
    return (int)gd_format_double17(x, buf);
}

gd_status gd_analysis_write_spectrum_rows(const char *path, const gd_analysis_plan *plan,
                                          const gd_analysis_rows *rows, gd_window w,
                                          gd_spectrum *ws, gd_error *err)
{
    return gd_analysis_write_spectrum_rows_seen(path, plan, rows, w, ws, NULL, NULL, err);
}

gd_status gd_analysis_write_spectrum_rows_seen(const char *path, const gd_analysis_plan *plan,
                                               const gd_analysis_rows *rows, gd_window w,
                                               gd_spectrum *ws, gd_analysis_spectrum_seen_fn seen,
                                               void *ctx, gd_error *err)
{
    assert(path != NULL && plan != NULL && rows != NULL && ws != NULL);
    const gd_spectrum_window win = plan->spectrum;
    gd_status st = GD_OK;
    size_t bins = gd_spectrum_bins(win.rows);
    double *amp = malloc(GD_ANALYSIS_SPECTRUM_COLUMNS * bins * sizeof *amp);
    if (amp == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "spectrum.csv: out of memory for %zu bins", bins);
    for (int s = 0; st == GD_OK && s < GD_SIGNAL_COUNT; s++)
        st = gd_spectrum_amplitude(ws, rows->signal[s] + (win.begin - rows->row0), win.rows, w,
                                   amp + (size_t)s * bins, NULL, err);
    if (st == GD_OK)
        st = gd_analysis_write_spectrum_amps(path, plan, amp, seen, ctx, err);
    free(amp);
    return st;
}

/* A line of spectrum.csv: the two columns and the amplitudes, each at most
 * 24 characters and a separator; the header is shorter. */
#define SPECTRUM_LINE_MAX ((size_t)(GD_FORMAT_DOUBLE17_MAX + 1) * (GD_SIGNAL_COUNT + 2) + \
                           GD_FORMAT_DOUBLE17_ROOM + 1)

/* One bin's line at line (SPECTRUM_LINE_MAX of room); its length. The
 * numbers in one gd_format_doubles17_room call, as response.csv's rows,
 * when all are finite (a spectrum of finite samples is); otherwise each by
 * format_double. */
static size_t spectrum_line(char *line, const double *cells)
{
    bool finite = true;
    for (int c = 0; c < GD_SIGNAL_COUNT + 2; c++)
        finite = finite && isfinite(cells[c]);
    size_t len = 0;
    if (finite) {
        len = gd_format_doubles17_room(cells, GD_SIGNAL_COUNT + 2, line);
    } else {
        for (int c = 0; c < GD_SIGNAL_COUNT + 2; c++) {
            if (c > 0)
                line[len++] = ',';
            len += (size_t)format_double(line + len, SPECTRUM_LINE_MAX - len, cells[c]);
        }
    }
    line[len++] = '\n';
    return len;
}

gd_status gd_analysis_write_spectrum_amps(const char *path, const gd_analysis_plan *plan,
                                          double *amp_all, gd_analysis_spectrum_seen_fn seen,
                                          void *ctx, gd_error *err)
{
    assert(path != NULL && plan != NULL && amp_all != NULL);
    const gd_spectrum_window win = plan->spectrum;
    const size_t bins = gd_spectrum_bins(win.rows);
    double *freq = amp_all + (size_t)GD_SIGNAL_COUNT * bins, *ord = freq + bins;
    gd_atomic_blocks b = {0};
    gd_status st = gd_atomic_blocks_open(&b, path, SPECTRUM_LINE_MAX, err);
    if (st == GD_OK) {
        char *line = gd_atomic_blocks_end(&b);
        size_t len = (size_t)snprintf(line, SPECTRUM_LINE_MAX, "frequency_Hz,order");
        for (int s = 0; s < GD_SIGNAL_COUNT; s++)
            len += (size_t)snprintf(line + len, SPECTRUM_LINE_MAX - len, ",%s",
                                    gd_signal_name((gd_signal)s));
        line[len++] = '\n';
        st = gd_atomic_blocks_add(&b, len, err);
        double df = 1.0 / ((double)win.rows * win.dt_s);
        for (size_t k = 0; st == GD_OK && k < bins; k++) {
            double cells[GD_SIGNAL_COUNT + 2];
            cells[0] = freq[k] = (double)k * df;
            cells[1] = ord[k] = win.rows_per_period * (double)k / (double)win.rows;
            for (int s = 0; s < GD_SIGNAL_COUNT; s++)
                cells[s + 2] = amp_all[(size_t)s * bins + k];
            st = gd_atomic_blocks_add(&b, spectrum_line(gd_atomic_blocks_end(&b), cells), err);
        }
        if (st == GD_OK)
            st = gd_atomic_blocks_finish(&b, err);
        if (st == GD_OK)
            st = gd_atomic_file_commit(&b.file, err);
    }
    gd_atomic_blocks_abort(&b);
    if (st == GD_OK && seen != NULL) {
        const double *a[GD_SIGNAL_COUNT];
        for (int s = 0; s < GD_SIGNAL_COUNT; s++)
            a[s] = amp_all + (size_t)s * bins;
        seen(ctx, bins, freq, ord, a);
    }
    return st;
}

gd_status gd_analysis_write_spectrum(const char *path, const gd_model *m, const gd_response *r,
                                     gd_window w, gd_spectrum *ws, gd_error *err)
{
    assert(path != NULL && m != NULL && r != NULL && ws != NULL);
    gd_analysis_plan plan;
    gd_analysis_rows rows;
    gd_status st = plan_of(m, r, &plan, &rows, err);
    return st == GD_OK ? gd_analysis_write_spectrum_rows(path, &plan, &rows, w, ws, err) : st;
}

cJSON *gd_analysis_modes_json(const char *case_id, const gd_resonance *res)
{
    assert(res != NULL);
    cJSON *o = cJSON_CreateObject();
    bool ok = o != NULL;
    ok = ok && gd_json_add(o, "case", cJSON_CreateString(case_id != NULL ? case_id : ""));
    ok = ok && gd_json_add(o, "pinion_teeth", cJSON_CreateNumber(res->pinion_teeth));
    ok = ok && gd_json_add(o, "operating_speed_rpm", cJSON_CreateNumber(res->operating_speed_rpm));
    ok = ok && gd_json_add(o, "operating_mesh_frequency_Hz",
                           cJSON_CreateNumber(res->operating_mesh_frequency_Hz));

    cJSON *modes = ok ? cJSON_CreateArray() : NULL;
    ok = ok && gd_json_add(o, "modes", modes);
    double nat[GD_DOF];
    size_t n_nat = 0;
    for (int i = 0; ok && i < res->modes; i++) {
        const gd_mode_energy *e = &res->mode[i];
        if (!e->rigid)
            nat[n_nat++] = e->frequency_Hz;
        cJSON *j = cJSON_CreateObject();
        ok = gd_json_append(modes, j);
        if (!ok)
            break;
        ok = ok && gd_json_add(j, "index", cJSON_CreateNumber(i));
        ok = ok && gd_json_add(j, "frequency_Hz", cJSON_CreateNumber(e->frequency_Hz));
        ok = ok && gd_json_add(j, "label", cJSON_CreateString(e->label));
        ok = ok && gd_json_add(j, "rigid", cJSON_CreateBool(e->rigid));
        cJSON *kin = ok ? cJSON_CreateObject() : NULL;
        ok = ok && gd_json_add(j, "kinetic", kin);
        for (int d = 0; ok && d < GD_DOF; d++)
            ok = gd_json_add(kin, kinetic_keys[d], cJSON_CreateNumber(e->kinetic[d]));
        cJSON *str = ok ? cJSON_CreateObject() : NULL;
        ok = ok && gd_json_add(j, "strain", str);
        ok = ok && gd_json_add(str, "mesh", cJSON_CreateNumber(e->strain_mesh));
        for (int s = 0; ok && s < GD_SUPPORT_COUNT; s++)
            ok = gd_json_add(str, support_keys[s], cJSON_CreateNumber(e->strain_support[s]));
        ok = ok && gd_json_add(j, "shape", gd_json_number_array(e->shape, GD_DOF));
    }

    const struct {
        const char *key;
        const gd_crossing *c;
        size_t n;
    } lists[2] = {{"resonances", res->crossing, res->crossing_count},
                  {"parametric", res->parametric, res->parametric_count}};
    for (int l = 0; ok && l < 2; l++) {
        cJSON *arr = cJSON_CreateArray();
        ok = gd_json_add(o, lists[l].key, arr);
        for (size_t i = 0; ok && i < lists[l].n; i++) {
            const gd_crossing *c = &lists[l].c[i];
            cJSON *j = cJSON_CreateObject();
            ok = gd_json_append(arr, j);
            if (!ok)
                break;
            ok = ok && gd_json_add(j, "mode", cJSON_CreateNumber(c->mode));
            if (l == 0)
                ok = ok && gd_json_add(j, "harmonic", cJSON_CreateNumber(c->harmonic));
            ok = ok && gd_json_add(j, "speed_rpm", cJSON_CreateNumber(c->speed_rpm));
            ok = ok && gd_json_add(j, "mesh_frequency_Hz",
                                   cJSON_CreateNumber(c->mesh_frequency_Hz));
            ok = ok && gd_json_add(j, "mode_frequency_Hz",
                                   cJSON_CreateNumber(c->mode_frequency_Hz));
            ok = ok && gd_json_add(j, "mesh_strain_share", cJSON_CreateNumber(c->strain_mesh));
        }
    }

    cJSON *camp = ok ? cJSON_CreateObject() : NULL;
    ok = ok && gd_json_add(o, "campbell", camp);
    double speeds[2] = {0.0, res->campbell_speed_max_rpm};
    ok = ok && gd_json_add(camp, "speed_rpm", gd_json_number_array(speeds, 2));
    ok = ok && gd_json_add(camp, "natural_frequencies_Hz", gd_json_number_array(nat, n_nat));
    cJSON *orders = ok ? cJSON_CreateArray() : NULL;
    ok = ok && gd_json_add(camp, "orders", orders);
    for (int h = 1; ok && h <= GD_RESONANCE_HARMONICS; h++) {
        cJSON *j = cJSON_CreateObject();
        ok = gd_json_append(orders, j);
        if (!ok)
            break;
        double f[2] = {0.0, gd_resonance_campbell_Hz(h, res->pinion_teeth,
                                                     res->campbell_speed_max_rpm)};
        ok = gd_json_add(j, "h", cJSON_CreateNumber(h));
        ok = ok && gd_json_add(j, "frequency_Hz", gd_json_number_array(f, 2));
    }
    return gd_json_finish(o, ok);
}

/* Writes the tree o (NULL: out of memory) and deletes it. */
static gd_status write_json(const char *path, cJSON *o, gd_error *err)
{
    gd_status st = gd_json_write_file(path, o, err);
    cJSON_Delete(o);
    return st;
}

gd_status gd_analysis_write_modes(const char *path, const char *case_id,
                                  const gd_resonance *res, gd_error *err)
{
    assert(path != NULL && res != NULL);
    return write_json(path, gd_analysis_modes_json(case_id, res), err);
}

gd_status gd_analysis_write_modes_case(const char *case_dir, const gd_model *m, gd_error *err)
{
    assert(case_dir != NULL && m != NULL);
    char path[GD_ATOMIC_PATH_MAX];
    if (snprintf(path, sizeof path, "%s/modes.json", case_dir) >= (int)sizeof path)
        return gd_error_set(err, GD_ERR_IO, "%s: path too long", case_dir);
    gd_modes modes;
    gd_status st = gd_modes_compute(m, &modes, err);
    if (st != GD_OK)
        return st;
    gd_resonance res;
    st = gd_resonance_compute(m, &modes, &res, err);
    if (st != GD_OK)
        return st;
    return write_json(path, gd_analysis_modes_json(m->spec.id, &res), err);
}

gd_status gd_analysis_write_case(const char *case_dir, const gd_model *m, const gd_response *r,
                                 gd_window w, gd_spectrum *ws, gd_error *err)
{
    assert(case_dir != NULL && m != NULL && r != NULL && ws != NULL);
    char path[GD_ATOMIC_PATH_MAX];
    gd_status st = gd_atomic_file_mkdirs(case_dir, err);
    if (st != GD_OK)
        return st;
    if (snprintf(path, sizeof path, "%s/spectrum.csv", case_dir) >= (int)sizeof path)
        return gd_error_set(err, GD_ERR_IO, "%s: path too long", case_dir);
    st = gd_analysis_write_spectrum(path, m, r, w, ws, err);
    if (st != GD_OK)
        return st;
    return gd_analysis_write_modes_case(case_dir, m, err);
}
