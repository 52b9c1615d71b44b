/* gdr_mc_results.h — a Monte Carlo (tolerance study) folder read back from
 * disk, as a [montecarlo NAME] section writes it (README.md, "Output
 * files", the Monte Carlo folder):
 *   OUT/<NAME>/samples.csv      one row per sample, sorted by sample:
 *       sample,<each drawn key, file order>,dynamic_factor,F_n_max_N,
 *       delta_rms_m,delta_p2p_m,contact_loss_time_fraction,
 *       backside_time_fraction,periodicity
 *   OUT/<NAME>/statistics.json  the inputs' distributions, the outputs'
 *       mean, SD, range and quantiles with their intervals, the
 *       probabilities with their Wilson intervals, the Spearman rank
 *       correlations of every input with every output
 *   OUT/<NAME>/params.json      the base case (not read here)
 *
 * Strict like the sweep reader: a missing file, a header that does not
 * name statistics.json's inputs in order, a row out of order or a number
 * that does not parse gives one error naming the file and the line (CSV)
 * or the key (JSON). An output field that is empty or "nan" (a sample that
 * did not solve) reads as NaN. Nothing is computed here that the library
 * wrote: the chapter shows statistics.json's numbers as read, the figures
 * draw samples.csv's rows.
 *
 * Where the studies are: gdr_mc_find lists the subfolders of a results
 * folder that hold a statistics.json, sorted by name — the same rule as
 * gdr_sweeps_find (a folder per section, found by its file), the one place
 * that decides which studies the figures and the chapter show.
 */
#ifndef GDR_MC_RESULTS_H
#define GDR_MC_RESULTS_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/status.h"

#define GDR_MC_NAME_MAX 64
#define GDR_MC_KEY_MAX 96
#define GDR_MC_INPUTS_MAX 32
#define GDR_MC_PARAMS_MAX 8
#define GDR_MC_PROBS_MAX 16

/* The numeric outputs, in samples.csv's column order. */
typedef enum {
    GDR_MC_DYNAMIC_FACTOR = 0,
    GDR_MC_F_N_MAX,
    GDR_MC_DELTA_RMS,
    GDR_MC_DELTA_P2P,
    GDR_MC_CONTACT_LOSS,
    GDR_MC_BACKSIDE,
    GDR_MC_OUTPUTS
} gdr_mc_output;

/* The quantiles statistics.json gives, in percent: 1, 5, 50, 95, 99. */
#define GDR_MC_QUANTILES 5
extern const int gdr_mc_quantile_percent[GDR_MC_QUANTILES];

/* samples.csv's column / statistics.json's key ("F_n_max_N"). */
const char *gdr_mc_output_key(gdr_mc_output o);
/* Its SI unit ("N", "m", "" for the dynamic factor and the shares). */
const char *gdr_mc_output_unit(gdr_mc_output o);
/* Plain words ("largest mesh force F_n"). */
const char *gdr_mc_output_name(gdr_mc_output o);

/* The unit a case-file key's name ends with (README, "Case-file
 * reference": backlash_um -> "µm", mean_N_per_m -> "N/m"), "" when none;
 * *stem (may be NULL) is the key's length without it. A static string. */
const char *gdr_mc_key_unit(const char *key, size_t *stem);

typedef struct {
    char key[GDR_MC_KEY_MAX];        /* "pair.backlash_um" */
    char distribution[32];           /* "normal", "uniform", "truncnormal" */
    size_t n_parameters;
    double parameters[GDR_MC_PARAMS_MAX];
} gdr_mc_input;

typedef struct {
    double value, ci_lo, ci_hi;
} gdr_mc_quantile;

typedef struct {
    bool present;                    /* statistics.json has the output */
    double count;                    /* samples with a value; NaN when not given */
    double mean, sd, min, max;       /* NaN where the file has null (no value) */
    gdr_mc_quantile q[GDR_MC_QUANTILES];
} gdr_mc_stats;

typedef struct {
    char key[GDR_MC_KEY_MAX];        /* "contact_loss", "review.dynamic_factor_max" */
    double count, p, ci_lo, ci_hi;   /* p NaN where null (no sample solved) */
    double samples;                  /* the count's denominator; NaN when not given */
    double limit;                    /* the [review] limit it checks; NaN when not given */
} gdr_mc_probability;

typedef struct {
    char name[GDR_MC_NAME_MAX];      /* the folder's name */
    char dir[4096];
    /* statistics.json */
    size_t samples;
    double seed;                     /* a whole number */
    double failed;                   /* samples that did not solve; NaN when not given */
    char design[32];                 /* "random", "latin_hypercube" */
    double confidence;               /* 0.95 */
    size_t n_inputs;
    gdr_mc_input inputs[GDR_MC_INPUTS_MAX];
    gdr_mc_stats out[GDR_MC_OUTPUTS];
    size_t n_probabilities;          /* in file order */
    gdr_mc_probability probabilities[GDR_MC_PROBS_MAX];
    double rho[GDR_MC_INPUTS_MAX][GDR_MC_OUTPUTS]; /* NaN: null or absent */
    /* samples.csv */
    size_t rows;
    double *input_value;             /* [rows * n_inputs], row-major, owned */
    double *output_value;            /* [rows * GDR_MC_OUTPUTS], owned; NaN: not solved */
} gdr_mc;

/* Reads the folder dir (its name is the last path component). On failure
 * *out is left empty (gdr_mc_fini is still safe). */
gd_status gdr_mc_load(const char *dir, gdr_mc *out, gd_error *err);
void gdr_mc_fini(gdr_mc *m);

/* The probability with this key, or NULL. */
const gdr_mc_probability *gdr_mc_probability_find(const gdr_mc *m, const char *key);

/* The input with the largest |rho| with output o (the first of equals;
 * NaN ones never), or -1 when none has a number. */
int gdr_mc_most_influential(const gdr_mc *m, gdr_mc_output o);

typedef struct {
    size_t count;
    char (*names)[GDR_MC_NAME_MAX];  /* owned, sorted by strcmp */
} gdr_mc_names;

/* The subfolders of results_dir that hold a statistics.json, sorted. A
 * folder that cannot be listed is an error; none found is count 0. */
gd_status gdr_mc_find(const char *results_dir, gdr_mc_names *out, gd_error *err);
void gdr_mc_names_fini(gdr_mc_names *n);

#endif
