/* gdr_results.h — a results folder read back from disk: what `geardyn run`
 * and `geardyn report` wrote, so that figures and the report are drawn from
 * files alone (`geardyn report --from DIR` redraws without solving).
 *
 * The folder (written by the CLI, read here):
 *   DIR/case.ini                 a byte copy of the input case file
 *   DIR/provenance.json          {"geardyn_version", "input_path", "input_sha256",
 *                                 "date_utc", "cases": [{"id", "written",
 *                                 "error" (only when not written), "solve_s",
 *                                 "analysis_s", "write_s"}], "timings": {...}}
 *   DIR/audit.json               numerics audit (src/gd_audit.h documents it)
 *   DIR/sensitivity.json         one-at-a-time sensitivity (gd_sensitivity.h)
 *   DIR/<id>/params.json, response.csv, summary.json      the contract
 *   DIR/<id>/spectrum.csv, modes.json                     the analysis
 *   DIR/figures/<name>.png|.svg|.pdf|.csv                 drawn by gdr_figures
 *   DIR/index.html, DIR/report.css                        written by gdr_report
 *
 * The models are resolved again from DIR/case.ini (cheap: no solve), so the
 * geometry, stiffness models and modes are the solver library's own.
 * Ownership: gdr_results_load fills caller storage that owns its memory;
 * gdr_results_fini frees it (safe on a zeroed struct).
 */
#ifndef GDR_RESULTS_H
#define GDR_RESULTS_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/modes.h"
#include "geardyn/response.h"
#include "geardyn/status.h"
#include "geardyn/summary.h"

struct cJSON;

/* One case's files, parsed. A case that provenance.json marks
 * "written": false (it failed while solving or writing) is loaded
 * as failed: its model is resolved, everything read from its folder is
 * left zero (no response, summary, spectrum, modes) and failure holds
 * provenance.json's "error" message. */
typedef struct {
    bool failed;                    /* not written: only model and failure are set */
    char failure[GD_ERROR_MESSAGE_MAX]; /* why, from provenance.json ("" if not failed) */
    gd_model model;                 /* resolved again from case.ini */
    gd_modes modes;
    gd_response response;           /* response.csv */
    gd_summary summary;             /* summary.json's contract keys */
    struct cJSON *summary_json;     /* the whole summary.json (harmonics, periodicity) */
    struct cJSON *modes_json;       /* modes.json (resonances, labels, campbell) */
    size_t spectrum_bins;
    double *spectrum_frequency_Hz;  /* [bins] */
    double *spectrum_order;         /* [bins] */
    double *spectrum[GD_SIGNAL_COUNT]; /* [bins] each: amplitude in the signal's unit */
} gdr_case_results;

typedef struct {
    char dir[GD_PATH_MAX];
    char casefile_path[GD_PATH_MAX];   /* DIR/case.ini */
    size_t count;
    gdr_case_results *cases;           /* in case-file order */
    size_t failed_count;               /* cases with .failed set */
    struct cJSON *provenance;          /* provenance.json, or NULL if absent */
    struct cJSON *audit;               /* audit.json, or NULL if absent */
    struct cJSON *sensitivity;         /* sensitivity.json, or NULL if absent */
} gdr_results;

/* Reads DIR. Fails (GD_ERR_IO / GD_ERR_INPUT, naming the file) when a case
 * folder or one of its five files is missing or malformed, unless
 * provenance.json marks that case "written": false (then it is loaded as
 * failed, see gdr_case_results). */
gd_status gdr_results_load(const char *dir, gdr_results *out, gd_error *err);
void gdr_results_fini(gdr_results *res);

/* The first case that did not fail, or NULL when every case failed. */
const gdr_case_results *gdr_results_first_solved(const gdr_results *res);

/* The case with this id, or NULL. */
const gdr_case_results *gdr_results_find(const gdr_results *res, const char *id);

#endif
