/* gdr_response_acc.h — what the figures keep of a response.csv, row by
 * row: the one piece of code that both the file's parser (gdr_results.c,
 * `report --from`) and the study's observer (gdr_results_memory.c, `report
 * CASEFILE` in one process) feed, so that the two paths cannot differ.
 *
 * Kept (gdr_results.h, gdr_case_results): the last
 * GDR_RESULTS_TAIL_PERIODS mesh periods (a ring while the rows pass), the
 * first GDR_RESULTS_HEAD_PERIODS of the steady window from the row before
 * it, and delta's minimum and maximum in each mesh period of the whole run
 * with the mid-times; memory does not grow with the rows.
 *
 * It takes the three numbers of params.json it needs (solver.dt_s,
 * solver.t_steady_s, mesh.period_s) and the rows' doubles; nothing is
 * parsed or re-derived from the solver here. Not here: reading files.
 */
#ifndef GDR_RESPONSE_ACC_H
#define GDR_RESPONSE_ACC_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/response.h"
#include "geardyn/status.h"
#include "gdr_results.h"

typedef struct {
    size_t cap, n;        /* rows the ring holds; rows seen */
    double *t, *x[GD_SIGNAL_COUNT];
} gdr_row_ring;

/* The envelope under construction: periods [0, done) finished. */
typedef struct {
    double rpp;
    size_t done, cap;
    double *v;            /* [3 cap]: mid-time, min, max */
} gdr_env_acc;

typedef struct {
    const char *path;     /* named in messages (response.csv); the caller's */
    double dt_s, t_steady_s, mesh_period_s;
    double first2[2][1 + GD_SIGNAL_COUNT];
    gdr_row_ring tail, head;
    gdr_env_acc env;
    size_t rows, steady_begin, head_first, head_rows, head_next;
    double dt_row, t_begin;
    bool steady_found;
} gdr_response_acc;

/* Begins with params.json's solver.dt_s, solver.t_steady_s and
 * mesh.period_s; path names the file in messages (kept, not copied). */
void gdr_response_acc_init(gdr_response_acc *a, const char *path, double dt_s,
                           double t_steady_s, double mesh_period_s);

/* The next row: t_s and the GD_SIGNAL_COUNT signals in contract order.
 * GD_ERR_INPUT when rows 0 and 1 are not a whole number of steps of dt_s
 * apart (the rows do not belong to these parameters), GD_ERR_NOMEM. */
gd_status gdr_response_acc_row(gdr_response_acc *a, double t_s, const double *signal,
                               gd_error *err);

/* After the last row: fills c's response, response_rows,
 * response_steady_begin, response_first, response_head, head_first,
 * delta_periods and delta_envelope (owned by c; on failure what was filled
 * is freed with c). GD_ERR_INPUT for fewer than 2 rows. */
gd_status gdr_response_acc_finish(gdr_response_acc *a, gdr_case_results *c, gd_error *err);

/* Frees what a holds (safe after finish, on a zeroed one, twice). */
void gdr_response_acc_fini(gdr_response_acc *a);

#endif
