/* gd_case_size.c — the cost of a resolved case before it runs, and the
 * checks against the limits (gd_case_size.h).
 *
 * Sizes. response.csv: one header line and rows x (1 + GD_SIGNAL_COUNT)
 * cells; the paper's run (examples/paper.ini, 17921 rows) averages 256.8
 * bytes a row (at most 261), 12 cells of 21.5 bytes = 258; with t_end =
 * 1000 s, 255.9 a row. spectrum.csv: n/2 + 1 bins of 2 + GD_SIGNAL_COUNT
 * cells, n the steady window's rows trimmed to whole mesh periods (the
 * paper: 4481 bins of 263.5 bytes; 1000 s: 8955521 bins of 289.6 bytes,
 * estimated 292.5). The whole 1000 s run: 43.07 GB written, 43.5 GB
 * estimated. The JSON files are a few
 * kB (params.json 11 kB, summary.json 6.5 kB, modes.json 10 kB); the
 * report's folder adds derived.json per case and figures whose data scale
 * with the spectra (the paper's report: 11 MB of figures for 7 MB of
 * spectra).
 *
 * Memory. The solve streams its rows to response.csv (gd_pipeline.c) and
 * holds only the analysis window: the last analysis.spectrum_periods mesh
 * periods of the steady window and one period more, 1 + GD_SIGNAL_COUNT
 * doubles a row, beside the write buffer (GD_ATOMIC_BLOCK), and the spectrum a few
 * doubles per window row; the report's audit streams too and holds the
 * same window with the velocities. So memory grows with the rows per mesh
 * period and the window, not with t_end.
 *
 * Not here: the time a run takes (GD_CASE_SIZE_MAX_STEPS says what the
 * default step limit means in seconds).
 */
#define _XOPEN_SOURCE 700 /* statvfs, sysconf */

#include "gd_case_size.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "gd_atomic_file.h"
#include "geardyn/response.h"

/* JSON files of one case, generously (the paper's: 27 kB). */
#define CASE_JSON_BYTES 65536.0
/* Mesh frequencies above this are no gear pair's (a turbine's is some
 * 20 kHz): then the speed is the likely mistake, not the simulated time. */
#define MESH_FREQUENCY_PLAUSIBLE_HZ 1e5

void gd_case_size_estimate(const gd_model *m, gd_case_size_kind kind, gd_case_size *out)
{
    /* response.csv's columns: t_s, the signals, and te_m with an excitation. */
    const double cols = 1.0 + GD_SIGNAL_COUNT + (gd_model_has_excitation(m) ? 1.0 : 0.0);
    const double stride = m->output_stride > 0 ? (double)m->output_stride : 1.0;
    *out = (gd_case_size){0};
    out->steps = (double)m->n_steps;
    out->rows = floor(out->steps / stride) + 1.0;
    /* The steady window trimmed to whole mesh periods, in rows. */
    const double dt_row = m->dt_s * stride;
    double periods = floor((m->t_end_s - m->t_steady_s) / m->mesh_period_s + 1e-9);
    if (m->spec.spectrum_periods > 0 && periods > (double)m->spec.spectrum_periods)
        periods = (double)m->spec.spectrum_periods;
    const double window = m->rows_per_mesh_period > 0
                              ? periods * (double)m->rows_per_mesh_period
                              : floor((m->t_end_s - m->t_steady_s) / dt_row);
    const double bins = floor(fmax(window, 0.0) / 2.0) + 1.0;
    const double header = 128.0;
    if (!m->spec.omit_response)
        out->response_bytes = header + out->rows * cols * GD_CASE_SIZE_RESPONSE_CELL_BYTES;
    out->spectrum_bytes = header + bins * (cols + 1.0) * GD_CASE_SIZE_SPECTRUM_CELL_BYTES;
    out->other_bytes = CASE_JSON_BYTES;
    /* The rows held: the window and one mesh period more (at most all). */
    const double per_period = m->rows_per_mesh_period > 0 ? (double)m->rows_per_mesh_period
                                                          : m->mesh_period_s / dt_row;
    const double held_rows = fmin(out->rows, fmax(window, 0.0) + per_period + 1.0);
    const double response_mem = held_rows * cols * sizeof(double) + (double)GD_ATOMIC_BLOCK;
    /* The spectrum: its input (n doubles), output (n/2 complex) and the
     * amplitudes of every signal (GD_SIGNAL_COUNT n/2 doubles). */
    const double spectrum_mem = (2.0 + 0.5 * GD_SIGNAL_COUNT) * fmax(window, 2.0) *
                                sizeof(double);
    out->memory_bytes = response_mem + spectrum_mem;
    if (kind == GD_CASE_SIZE_REPORT) {
        out->other_bytes += 2.0 * out->spectrum_bytes;
        /* the audit's window with velocities, the animation's rows */
        const double with_velocities =
            held_rows * (cols + GD_RESPONSE_VELOCITIES) * sizeof(double);
        out->memory_bytes += with_velocities + response_mem;
    }
}

double gd_case_size_bytes(const gd_case_size *s)
{
    return s->response_bytes + s->spectrum_bytes + s->other_bytes;
}

void gd_case_size_format(double bytes, char *buf, size_t size)
{
    static const char *const unit[] = {"B", "kB", "MB", "GB", "TB", "PB"};
    int u = 0;
    while (bytes >= 1000.0 && u < 5) {
        bytes /= 1000.0;
        u++;
    }
    snprintf(buf, size, u == 0 ? "%.0f %s" : "%.3g %s", bytes, unit[u]);
}

gd_status gd_case_size_free_bytes(const char *dir, double *bytes, char *where,
                                  size_t where_size, gd_error *err)
{
    char path[GD_PATH_MAX];
    if (snprintf(path, sizeof path, "%s", dir[0] != '\0' ? dir : ".") >= (int)sizeof path)
        return gd_error_set(err, GD_ERR_INPUT, "output folder '%s': path too long", dir);
    /* The nearest existing parent: strip the last component until statvfs
     * answers (a relative path ends at "."). */
    for (;;) {
        struct statvfs vfs;
        struct stat sb;
        if (stat(path, &sb) == 0 && !S_ISDIR(sb.st_mode))
            return gd_error_set(err, GD_ERR_INPUT, "'%s' is not a folder", path);
        if (statvfs(path, &vfs) == 0) {
            if (access(path, W_OK | X_OK) != 0)
                return gd_error_set(err, GD_ERR_INPUT, "cannot write into '%s': %s", path,
                                    strerror(errno));
            *bytes = (double)vfs.f_bavail * (double)vfs.f_frsize;
            snprintf(where, where_size, "%s", path);
            return GD_OK;
        }
        if (errno != ENOENT && errno != ENOTDIR)
            return gd_error_set(err, GD_ERR_IO, "output folder '%s': cannot ask its free "
                                "space: %s", path, strerror(errno));
        size_t n = strlen(path);
        while (n > 1 && path[n - 1] == '/')
            path[--n] = '\0';
        char *slash = strrchr(path, '/');
        if (slash == NULL)
            snprintf(path, sizeof path, ".");
        else if (slash == path)
            path[1] = '\0';
        else
            *slash = '\0';
    }
}

double gd_case_size_memory_limit(void)
{
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? (double)pages * (double)page : 0.0;
}

gd_status gd_case_size_check(const gd_model *m, const gd_case_size *s, double max_steps,
                             double memory_limit, gd_error *err)
{
    const bool fast = 1.0 / m->mesh_period_s > MESH_FREQUENCY_PLAUSIBLE_HZ;
    if (s->steps > max_steps) {
        const double periods = m->t_end_s / m->mesh_period_s;
        gd_status st = gd_error_set(
            err, GD_ERR_INPUT,
            "%.3g steps: t_end = %g s is %.3g mesh periods of %.3g s (%g rpm), %d steps "
            "each; more than --max-steps %g: shorten solver.t_end_s%s, or raise "
            "--max-steps", s->steps, m->spec.t_end_s, periods, m->mesh_period_s,
            m->spec.pinion_speed_rpm, m->steps_per_mesh_period, max_steps,
            fast ? " or check the speed" : "");
        gd_error_set_key(err, fast ? "operation.pinion_speed_rpm,solver.t_end_s"
                                   : "solver.t_end_s,operation.pinion_speed_rpm");
        return st;
    }
    if (memory_limit > 0.0 && s->memory_bytes > memory_limit) {
        char need[32], have[32];
        gd_case_size_format(s->memory_bytes, need, sizeof need);
        gd_case_size_format(memory_limit, have, sizeof have);
        /* What is held is the analysis window, not the run (the rows
         * stream to disk): name what sets its size. */
        double periods = floor((m->t_end_s - m->t_steady_s) / m->mesh_period_s + 1e-9);
        if (m->spec.spectrum_periods > 0 && periods > (double)m->spec.spectrum_periods)
            periods = (double)m->spec.spectrum_periods;
        gd_status st = gd_error_set(
            err, GD_ERR_INPUT,
            "the analysis window of %.0f mesh periods at %d steps each, a row every %d, "
            "needs %s of memory, more than this machine's %s: lower "
            "analysis.spectrum_periods or raise solver.output_stride", periods,
            m->steps_per_mesh_period, m->output_stride, need, have);
        gd_error_set_key(err, "analysis.spectrum_periods,solver.output_stride,"
                              "solver.steps_per_mesh_period");
        return st;
    }
    return GD_OK;
}

gd_status gd_case_size_check_space(const gd_model *largest, const gd_case_size *largest_size,
                                   double total, size_t cases, double free_bytes,
                                   const char *where, gd_error *err)
{
    if (!(total > free_bytes))
        return GD_OK;
    char need[32], have[32], resp[48] = "", spec[32];
    gd_case_size_format(total, need, sizeof need);
    gd_case_size_format(free_bytes, have, sizeof have);
    const bool response = !largest->spec.omit_response;
    if (response) {
        gd_case_size_format(largest_size->response_bytes, spec, sizeof spec);
        snprintf(resp, sizeof resp, "response.csv %s, ", spec);
    }
    gd_case_size_format(largest_size->spectrum_bytes, spec, sizeof spec);
    gd_status st = gd_error_set(
        err, GD_ERR_INPUT,
        "the output would take %s (%zu case%s; the largest, '%s', %.3g rows: %sspectrum.csv "
        "%s) but the filesystem of '%s' has %s free: shorten solver.t_end_s%s raise "
        "solver.output_stride%s", need, cases, cases == 1 ? "" : "s", largest->spec.id,
        largest_size->rows, resp, spec, where, have, response ? "," : " or",
        response ? " or set solver.write_response = false" : "");
    gd_error_set_key(err, !largest->spec.omit_response
                              ? "solver.t_end_s,solver.output_stride,solver.write_response"
                              : "solver.t_end_s,solver.output_stride");
    return st;
}
