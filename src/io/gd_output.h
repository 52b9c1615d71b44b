/* gd_output.h — writes one case's contract files (README, Output files, is
 * the contract) into DIR/<id>/:
 * params.json, response.csv, summary.json.
 *
 * Each file is written under a temporary name in the same folder and
 * renamed into place, so an interrupted or failed run leaves no half-written
 * result. Identical input gives byte-identical files.
 */
#ifndef GD_OUTPUT_H
#define GD_OUTPUT_H

#include <stdbool.h>
#include <stddef.h>

#include "gd_atomic_file.h"
#include "geardyn/model.h"
#include "geardyn/response.h"
#include "geardyn/status.h"
#include "geardyn/summary.h"

struct cJSON;

/* Adds keys beyond the contract's to the summary object before it is
 * written (the analysis adds "harmonics" and "periodicity"). The contract's
 * keys are already in `summary` and must not be changed. Add numbers as
 * ordinary cJSON numbers: the writer prints every one of them so that it
 * reads back to the same double (cJSON 1.7.15's printer does not), and
 * refuses a NaN or Inf with GD_ERR_INPUT naming its key path
 * ("harmonics.amplitudes[3]"). A status other than GD_OK aborts the write
 * (no file is left); the hook's own gd_error message is kept. */
typedef gd_status (*gd_output_summary_extend_fn)(struct cJSON *summary, void *ctx,
                                                  gd_error *err);

/* Creates DIR/<m->spec.id>/ (and DIR) if needed and writes the three files.
 * extend may be NULL. All three are written to temporaries first and renamed
 * only when all succeeded, so a failure leaves the folder as it was (an
 * earlier run's set untouched). Should a rename fail after another one
 * succeeded, all three names are removed rather than leave a mixed set.
 * Refuses (GD_ERR_INPUT) a case id that is empty, "." or ".." or holds '/';
 * GD_ERR_IO names a folder that cannot be made. Non-finite values are
 * refused with GD_ERR_INPUT naming the key (JSON) or the row and column
 * (CSV). summary.json needs s->steady_rows > 0. */
gd_status gd_output_write_case(const char *dir, const gd_model *m, const gd_response *r,
                               const gd_summary *s, gd_output_summary_extend_fn extend,
                               void *extend_ctx, gd_error *err);

/* Each file alone, to a path (written atomically). */
gd_status gd_output_write_params(const char *path, const gd_model *m, gd_error *err);
gd_status gd_output_write_response(const char *path, const gd_response *r, gd_error *err);
gd_status gd_output_write_summary(const char *path, const gd_model *m, const gd_summary *s,
                                  gd_output_summary_extend_fn extend, void *extend_ctx,
                                  gd_error *err);

/* response.csv row by row: the header at open, one row per call (%.17g,
 * checked finite first: GD_ERR_INPUT naming the row, time and column, the
 * file left open for abort), formatted into the buffer of a
 * gd_atomic_blocks, written in 512 KiB blocks as it fills. finish writes the
 * rest and closes the temporary (gd_atomic_file STAGED: commit
 * w.blocks.file to rename it); on a write error the temporary is removed.
 * abort removes it in any state. Holds the buffer only, whatever the row
 * count. */
typedef struct {
    gd_atomic_blocks blocks;
    char path[GD_ATOMIC_PATH_MAX];   /* for messages */
    bool te;                         /* a te_m column after F_z_N */
} gd_output_csv;

gd_status gd_output_csv_open(gd_output_csv *w, const char *path, gd_error *err);
gd_status gd_output_csv_row(gd_output_csv *w, size_t row, double t, const double *signal,
                            gd_error *err);
/* The same with the te_m column (README, Output files: only when the case
 * sets an excitation); gd_output_csv_row writes no te_m then. */
gd_status gd_output_csv_open_te(gd_output_csv *w, const char *path, bool te, gd_error *err);
gd_status gd_output_csv_row_te(gd_output_csv *w, size_t row, double t, const double *signal,
                               double te_m, gd_error *err);
gd_status gd_output_csv_finish(gd_output_csv *w, gd_error *err);
void gd_output_csv_abort(gd_output_csv *w);
/* The end of a file whose rows came from a solve of status st: when st is
 * GD_OK, finish and rename onto its name (gd_atomic_file_commit), else
 * abort. Returns st, or the write's failure (named in err). */
gd_status gd_output_csv_end(gd_output_csv *w, gd_status st, gd_error *err);

/* params.json's tree of m (the caller cJSON_Deletes it), for a file that
 * carries it for a case without params.json; NULL (err set) when out of
 * memory. */
struct cJSON *gd_output_params_json(const gd_model *m, gd_error *err);

#endif
