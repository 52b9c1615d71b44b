/* gd_case_size.h — what a resolved case will cost before it runs: its
 * integration steps, its rows, the bytes of every file it writes and the
 * memory its solve holds; and the checks that refuse a case whose cost
 * exceeds a limit (the steps allowed, the machine's memory, the free space
 * of the output filesystem), each an error naming the keys to change, so
 * that the command line refuses it with file:line:key before anything is
 * solved or written.
 *
 * Estimates, not promises: the CSV sizes use the average cell of a measured
 * paper run (README, Output files), the memory the arrays the solve and the
 * analysis allocate today. Not here: solving, writing, or any file of the
 * report beyond a fixed allowance for its figures and page.
 */
#ifndef GD_CASE_SIZE_H
#define GD_CASE_SIZE_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/model.h"
#include "geardyn/status.h"

/* Bytes of one CSV cell with its separator, measured: response.csv of the
 * paper's run averages 20.4 characters + 1 a cell (1000 s of it: 21.3 + 1);
 * spectrum.csv 20.3 + 1 (1000 s: 21.3 + 1, its frequencies grow longer).
 * The longest cell %.17g prints is 24 characters
 * ("-1.2345678901234567e-308"), 25 with its separator. */
#define GD_CASE_SIZE_RESPONSE_CELL_BYTES 21.5
#define GD_CASE_SIZE_SPECTRUM_CELL_BYTES 22.5
#define GD_CASE_SIZE_CELL_MAX_BYTES 25.0

/* The default --max-steps: integration steps per case (about 2 minutes of
 * RK4 at the paper pair's ~110 ns a step). */
#define GD_CASE_SIZE_MAX_STEPS 1e9

/* What the run writes: `geardyn run`'s case files, or those and the
 * report's (derived.json, the figures, the page). */
typedef enum { GD_CASE_SIZE_RUN, GD_CASE_SIZE_REPORT } gd_case_size_kind;

/* The report's files beside its cases': page, stylesheet, animation and
 * the figures that do not scale with the spectra (the paper's report: 4 MB
 * of animation, 0.2 MB of page). */
#define GD_CASE_SIZE_REPORT_BYTES (16.0 * 1024 * 1024)

typedef struct {
    double steps;           /* integration steps (the fixed grid's) */
    double rows;            /* rows of the response (response.csv's, held by the solve) */
    double response_bytes;  /* response.csv; 0 with solver.write_response = false */
    double spectrum_bytes;  /* spectrum.csv */
    double other_bytes;     /* params.json, summary.json, modes.json (and the report's) */
    double memory_bytes;    /* the arrays the solve and the analysis hold at once */
} gd_case_size;

/* The estimate of one resolved case. Cannot fail. */
void gd_case_size_estimate(const gd_model *m, gd_case_size_kind kind, gd_case_size *out);

/* Every file of the case together. */
double gd_case_size_bytes(const gd_case_size *s);

/* "1.23 GB", "456 MB", "12 kB", "17 B" into buf. */
void gd_case_size_format(double bytes, char *buf, size_t size);

/* The free bytes (for an unprivileged user) of the filesystem that holds
 * dir, or of its nearest existing parent when dir does not exist yet (the
 * run would make it there); *where gets the folder asked. GD_ERR_INPUT
 * when that is not a folder or cannot be written into, GD_ERR_IO when not
 * even that can be asked. */
gd_status gd_case_size_free_bytes(const char *dir, double *bytes, char *where,
                                  size_t where_size, gd_error *err);

/* The machine's physical memory in bytes (0 when it cannot be told). */
double gd_case_size_memory_limit(void);

/* GD_ERR_INPUT, with the keys to change (gd_error_set_key), when the case
 * needs more than max_steps steps or more than memory_limit bytes of memory
 * (memory_limit 0: not checked). */
gd_status gd_case_size_check(const gd_model *m, const gd_case_size *s, double max_steps,
                             double memory_limit, gd_error *err);

/* GD_ERR_INPUT, naming the largest case's keys, when total bytes would not
 * fit free bytes of the filesystem of where. */
gd_status gd_case_size_check_space(const gd_model *largest, const gd_case_size *largest_size,
                                   double total, size_t cases, double free_bytes,
                                   const char *where, gd_error *err);

#endif
