/* gd_montecarlo_impl.h — NOT a public header: the plan of a Monte Carlo
 * section as gd_montecarlo.c (sampling, solving) and gd_montecarlo_output.c
 * (samples.csv, statistics.json) both read it. The interface is
 * geardyn/montecarlo.h. No logic here.
 */
#ifndef GD_MONTECARLO_IMPL_H
#define GD_MONTECARLO_IMPL_H

#include <stdbool.h>
#include <stdint.h>

#include "geardyn/case.h"
#include "geardyn/casefile.h"
#include "geardyn/montecarlo.h"

#define MC_FEISTEL_ROUNDS 4

struct gd_mc_plan {
    gd_mc_spec spec;
    gd_case_spec base;                    /* the base case, id = the section's name */
    gd_report_settings report;            /* the file's [review] limits */
    char casefile[GD_PATH_MAX];           /* for messages; "" : base.source_path */
    uint64_t key_seed[GD_MC_MAX_INPUTS];  /* k_j (gd_montecarlo.c) */
    uint64_t round_key[GD_MC_MAX_INPUTS][MC_FEISTEL_ROUNDS];
    unsigned half_bits;                   /* h: the Feistel network works on 2h bits */
    uint64_t half_mask;
    bool upper_tail[GD_MC_MAX_INPUTS];    /* truncnormal: CDF values are of Q */
    double cdf_lo[GD_MC_MAX_INPUTS], cdf_hi[GD_MC_MAX_INPUTS];
};

#endif
