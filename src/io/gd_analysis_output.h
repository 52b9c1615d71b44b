/* gd_analysis_output.h — the frequency-domain analysis of one case, put
 * together and written: spectrum.csv, modes.json, and the "harmonics" and
 * "periodicity" keys that summary.json gains (through the summary extension
 * hook of gd_output.h; the contract's keys are not touched).
 *
 * ---- spectrum.csv ----
 * Header: frequency_Hz,order,y_p_m,z_p_m,theta_p_rad,y_g_m,z_g_m,theta_g_rad,
 *         delta_m,k_N_per_m,F_n_N,F_y_N,F_z_N
 * One row per bin k = 0 .. N/2 of the steady window trimmed to P whole mesh
 * periods (gd_spectrum.h), the last analysis.spectrum_periods of them when it
 * holds more (gd_spectrum_trailing_window): frequency_Hz = k / (N dt), order = f T_m (= k / P
 * when the period is a whole number of rows), then the single-sided
 * amplitude of each signal in its own unit (mean removed, window scaling so
 * a sinusoid of amplitude A reads A). Numbers are printed with %.17g, so
 * the file round-trips exactly; no NaN or Inf can appear (non-finite input
 * is refused).
 *
 * ---- modes.json ----
 *   {"case": "<id>",
 *    "pinion_teeth": 28, "operating_speed_rpm": 300,
 *    "operating_mesh_frequency_Hz": 140,
 *    "modes": [{"index": 0, "frequency_Hz": 0, "label": "rigid-body rotation",
 *               "rigid": true,
 *               "kinetic": {"y_p": .., "z_p": .., "theta_p": .., "y_g": .., "z_g": .., "theta_g": ..},
 *               "strain": {"mesh": .., "support_y_p": .., "support_z_p": ..,
 *                          "support_y_g": .., "support_z_g": ..},
 *               "shape": [6 numbers, mass-normalised: m/sqrt(kg), rad/sqrt(kg m^2)]}, ...],
 *    "resonances": [{"mode": 1, "harmonic": 1, "speed_rpm": .., "mesh_frequency_Hz": ..,
 *                    "mode_frequency_Hz": .., "mesh_strain_share": ..}, ...],
 *    "parametric": [{"mode": 1, "speed_rpm": .., "mesh_frequency_Hz": (= 2 f_i),
 *                    "mode_frequency_Hz": .., "mesh_strain_share": ..}, ...],
 *    "campbell": {"speed_rpm": [0, n_max], "natural_frequencies_Hz": [..non-rigid..],
 *                 "orders": [{"h": 1, "frequency_Hz": [0, h z n_max / 60]}, ... h = 4]}}
 * Shares are fractions (kinetic sums to 1; mesh + supports sums to 1, all
 * 0 for the rigid mode). "resonances" lists, for every non-rigid mode and
 * h = 1..4, the pinion speed n = 60 f_i / (h z_p); "parametric" the speed at
 * which the mesh frequency is 2 f_i. A mode with mesh_strain_share 0 is not
 * excited by the mesh. Labels: gd_resonance.h. Numbers read back to the
 * same double; a non-finite one is refused (gd_json.h), as in the summary.
 *
 * ---- summary.json additions ----
 *   "harmonics": {"window": "rectangular", "t_begin_s": .., "rows": N,
 *                 "mesh_periods": P, "mesh_frequency_Hz": ..,
 *                 "frequency_resolution_Hz": 1 / (N dt),
 *                 "phase_reference": "x(t) = mean + sum_h amplitude_h cos(2 pi h t / T_m + phase_h), t from 0",
 *                 "orders": [1, 2, 3, 4, 5, 6],
 *                 "signals": {"y_p_m": {"amplitude": [6], "phase_rad": [6]}, ...}}
 *   "periodicity": {"class": "period-1" | ... | "period-8" | "not settled" |
 *                            "not periodic" | "too short",
 *                   "n": 1 (0 unless periodic), "spread": ..,
 *                   "tolerance": 0.001, "samples": P, "settled": true|false,
 *                   "spread_by_n": {"1": .., "2": .., ...},
 *                   "message": "<a sentence>",
 *                   "suggestion": "lengthen the run ..." (only when not settled or too short)}
 *   "settled" is true only for a period-n class. Definitions: gd_periodicity.h.
 */
#ifndef GD_ANALYSIS_OUTPUT_H
#define GD_ANALYSIS_OUTPUT_H

#include "geardyn/model.h"
#include "geardyn/modes.h"
#include "gd_periodicity.h"
#include "gd_resonance.h"
#include "geardyn/response.h"
#include "geardyn/spectrum.h"
#include "geardyn/status.h"

struct cJSON;

/* Everything summary.json gains. Plain data. */
typedef struct {
    gd_window window;
    gd_harmonics harmonics;
    gd_periodicity periodicity;
} gd_analysis;

/* Which rows the analysis reads, fixed before the solve from the layout
 * alone: the spectrum's window (the steady window's last
 * m->spec.spectrum_periods whole mesh periods, all when 0) and the
 * periodicity's samples (those periods' and the one after). Rows before
 * keep_begin are never read. spectrum.t_begin_s is begin dt_row until the
 * caller sets the row's actual time. Fails (GD_ERR_INPUT) when the steady
 * window holds no whole mesh period. */
typedef struct {
    gd_spectrum_window spectrum;
    gd_periodicity_plan periodicity;
    size_t keep_begin;
} gd_analysis_plan;

gd_status gd_analysis_plan_make(const gd_model *m, size_t rows, size_t steady_begin,
                                double dt_row_s, gd_analysis_plan *out, gd_error *err);

/* Rows row0 .. of a solve: t_s[i - row0] and signal[s][i - row0] are row i
 * (t_s may be NULL). A whole gd_response is row0 = 0. */
typedef struct {
    size_t row0;
    const double *t_s;
    const double *signal[GD_SIGNAL_COUNT];
} gd_analysis_rows;

/* Harmonics and periodicity from the rows the plan reads (row0 <=
 * plan->keep_begin); ws must hold plan->spectrum.rows samples. */
gd_status gd_analysis_compute_rows(const gd_model *m, const gd_analysis_plan *plan,
                                   const gd_analysis_rows *rows, gd_window w, gd_spectrum *ws,
                                   gd_analysis *out, gd_error *err);

/* spectrum.csv's columns of doubles: the frequency, the order and every
 * signal's amplitude. */
#define GD_ANALYSIS_SPECTRUM_COLUMNS ((size_t)GD_SIGNAL_COUNT + 2)

/* The same, keeping every signal's amplitude spectrum over the window in
 * amp_all (GD_ANALYSIS_SPECTRUM_COLUMNS x gd_spectrum_bins(N) doubles;
 * signal s's bin k at s * bins + k, the last two rows of bins room for
 * gd_analysis_write_spectrum_amps), so that spectrum.csv is written
 * without transforming the signals again; amp_all NULL is
 * gd_analysis_compute_rows. */
gd_status gd_analysis_compute_rows_keep(const gd_model *m, const gd_analysis_plan *plan,
                                        const gd_analysis_rows *rows, gd_window w,
                                        gd_spectrum *ws, double *amp_all, gd_analysis *out,
                                        gd_error *err);

/* spectrum.csv from those rows, written atomically to path. */
gd_status gd_analysis_write_spectrum_rows(const char *path, const gd_analysis_plan *plan,
                                          const gd_analysis_rows *rows, gd_window w,
                                          gd_spectrum *ws, gd_error *err);

/* What spectrum.csv holds, told once it is written: its columns, the
 * doubles its text prints (amplitude[s]: signal s's). */
typedef void (*gd_analysis_spectrum_seen_fn)(void *ctx, size_t bins, const double *frequency_Hz,
                                             const double *order,
                                             const double *const *amplitude);

/* The same, then seen(ctx, ...) when the file is committed (seen NULL:
 * gd_analysis_write_spectrum_rows). */
gd_status gd_analysis_write_spectrum_rows_seen(const char *path, const gd_analysis_plan *plan,
                                               const gd_analysis_rows *rows, gd_window w,
                                               gd_spectrum *ws, gd_analysis_spectrum_seen_fn seen,
                                               void *ctx, gd_error *err);

/* spectrum.csv from the amplitudes gd_analysis_compute_rows_keep kept in
 * amp_all (which this fills with the frequencies and orders it prints),
 * then seen as above. The same bytes as gd_analysis_write_spectrum_rows_seen
 * over the same window. */
gd_status gd_analysis_write_spectrum_amps(const char *path, const gd_analysis_plan *plan,
                                          double *amp_all, gd_analysis_spectrum_seen_fn seen,
                                          void *ctx, gd_error *err);

/* modes.json of m into case_dir (which must exist). */
gd_status gd_analysis_write_modes_case(const char *case_dir, const gd_model *m, gd_error *err);

/* Harmonics (window w) and periodicity of r's steady window, as limited
 * by m->spec.spectrum_periods: gd_analysis_compute_rows on the whole of r.
 * ws must hold the window's N samples (gd_analysis_window_rows gives N).
 * Allocates and frees its scratch once per call. */
gd_status gd_analysis_compute(const gd_model *m, const gd_response *r, gd_window w,
                              gd_spectrum *ws, gd_analysis *out, gd_error *err);

/* N of r's trimmed steady window (0 when it holds no whole period). */
size_t gd_analysis_window_rows(const gd_model *m, const gd_response *r);

/* A gd_output_summary_extend_fn: ctx is a const gd_analysis *. Adds
 * "harmonics" and "periodicity"; fails (GD_ERR_INPUT) if either key is
 * already present, since the contract's keys must not change. */
gd_status gd_analysis_summary_extend(struct cJSON *summary, void *ctx, gd_error *err);

/* The two JSON objects alone (owned by the caller: cJSON_Delete); NULL on
 * out-of-memory. */
struct cJSON *gd_analysis_harmonics_json(const gd_harmonics *h);
struct cJSON *gd_analysis_periodicity_json(const gd_periodicity *p);

/* spectrum.csv of every signal of r over the trimmed steady window (window
 * w), written atomically to path. */
gd_status gd_analysis_write_spectrum(const char *path, const gd_model *m, const gd_response *r,
                                     gd_window w, gd_spectrum *ws, gd_error *err);

/* modes.json, written atomically. case_id may be "". */
gd_status gd_analysis_write_modes(const char *path, const char *case_id,
                                  const gd_resonance *res, gd_error *err);
struct cJSON *gd_analysis_modes_json(const char *case_id, const gd_resonance *res);

/* Both files into case_dir (created if needed): modes from gd_modes_compute,
 * resonance from gd_resonance_compute. */
gd_status gd_analysis_write_case(const char *case_dir, const gd_model *m, const gd_response *r,
                                 gd_window w, gd_spectrum *ws, gd_error *err);

#endif
