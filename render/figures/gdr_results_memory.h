/* gdr_results_memory.h — the part of the in-memory results
 * (gdr_results_memory, gdr_results.h) that gdr_results.c takes a case
 * from; internal to render/figures. Not here: the observer's calls
 * (gdr_results_memory.c).
 */
#ifndef GDR_RESULTS_MEMORY_H
#define GDR_RESULTS_MEMORY_H

#include <stddef.h>

#include "gdr_results.h"

/* Moves case index's response windows into c (its response,
 * response_rows, response_steady_begin, response_first, response_head,
 * head_first, delta_periods, delta_envelope: response_from_memory set) and
 * its spectrum (spectrum_from_memory) when mem holds them whole for the
 * case c->info names (its id, and params.json's solver.dt_s,
 * solver.t_steady_s and mesh.period_s the same bits as the model the
 * observer saw); else leaves c as it is (its files are read). mem NULL:
 * nothing. */
void gdr_results_memory_take(gdr_results_memory *mem, size_t index, gdr_case_results *c);

#endif
