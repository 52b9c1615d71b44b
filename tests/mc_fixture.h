/* mc_fixture.h — a tolerance-study (Monte Carlo) folder for the report's
 * tests, written by the test itself: "tolerances" with 200 samples of three
 * drawn inputs (file order pair.backlash_um, stiffness.mean_N_per_m,
 * damping.mesh_ratio) whose outputs follow a closed form of the inputs
 * (row_values), and a hand-written statistics.json in the layout of README
 * "Output files" (the report prints its numbers; it computes none): contact
 * loss without "samples" and "limit", the dynamic factor's limit with both.
 * Included by one test file each (static functions).
 */
#ifndef MC_FIXTURE_H
#define MC_FIXTURE_H

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "gd_test.h"

#define ROWS 200

/* The i-th of ROWS stratified draws of key j (a fixed permutation of the
 * strata per key, as a Latin hypercube has): u in (0, 1). */
static double draw(size_t i, size_t j)
{
    static const size_t mult[3] = {37, 73, 131}; /* coprime to ROWS */
    return ((double)((i * mult[j] + 11 * j) % ROWS) + 0.5) / ROWS;
}

static void row_values(size_t i, double in[3], double out[6])
{
    in[0] = 80.0 + 40.0 * draw(i, 0);       /* backlash, µm */
    in[1] = 4.5e8 + 1.0e8 * draw(i, 1);     /* stiffness, N/m */
    in[2] = 0.02 + 0.08 * draw(i, 2);       /* damping ratio */
    double df = 1.2 + 0.3 * (in[1] - 4.5e8) / 1e8 - 2.0 * (in[2] - 0.05) +
                0.001 * (in[0] - 100.0);
    out[0] = df;
    out[1] = 1000.0 * df;
    out[2] = 2.0e-6 * df;
    out[3] = 4.0e-6 * df;
    out[4] = df > 1.45 ? 0.5 * (df - 1.45) : 0.0;
    out[5] = 0.0;
}

static const char *const statistics_json =
    "{\"name\": \"tolerances\", \"samples\": 200, \"failed\": 0, \"seed\": 1, "
    "\"design\": \"latin_hypercube\", "
    "\"confidence\": 0.95,\n"
    "\"inputs\": [{\"key\": \"pair.backlash_um\", \"distribution\": \"normal\", \"parameters\": "
    "[100, 10]},\n"
    " {\"key\": \"stiffness.mean_N_per_m\", \"distribution\": \"uniform\", \"parameters\": "
    "[450000000, 550000000]},\n"
    " {\"key\": \"damping.mesh_ratio\", \"distribution\": \"truncnormal\", \"parameters\": "
    "[0.05, 0.01, 0.02, 0.1]}],\n"
    "\"outputs\": {\n"
    " \"dynamic_factor\": {\"count\": 200, \"mean\": 1.3502, \"sd\": 0.0931, \"min\": 1.1103, "
    "\"max\": 1.5897, "
    "\"quantiles\": {\"1\": {\"value\": 1.1362, \"ci\": [1.1103, 1.1487]}, "
    "\"5\": {\"value\": 1.1991, "
    "\"ci\": [1.1801, 1.2136]}, \"50\": {\"value\": 1.3498, \"ci\": [1.3347, 1.3655]}, \"95\": "
    "{\"value\": 1.5012, \"ci\": [1.4857, 1.5201]}, \"99\": {\"value\": 1.5633, \"ci\": [1.5412, "
    "1.5897]}}},\n"
    " \"F_n_max_N\": {\"mean\": 1350.2, \"sd\": 93.1, \"min\": 1110.3, \"max\": 1589.7, "
    "\"quantiles\": {\"1\": {\"value\": 1136.2, \"ci\": [1110.3, 1148.7]}, "
    "\"5\": {\"value\": 1199.1, "
    "\"ci\": [1180.1, 1213.6]}, \"50\": {\"value\": 1349.8, \"ci\": [1334.7, 1365.5]}, \"95\": "
    "{\"value\": 1501.2, \"ci\": [1485.7, 1520.1]}, \"99\": {\"value\": 1563.3, \"ci\": [1541.2, "
    "1589.7]}}},\n"
    " \"delta_p2p_m\": {\"mean\": 5.4008e-06, \"sd\": 3.724e-07, \"min\": 4.4412e-06, \"max\": "
    "6.3588e-06, \"quantiles\": {\"1\": {\"value\": 4.5448e-06, \"ci\": [4.4412e-06, 4.5948e-06]}, "
    "\"5\": {\"value\": 4.7964e-06, \"ci\": [4.7204e-06, 4.8544e-06]}, \"50\": {\"value\": "
    "5.3992e-06, \"ci\": [5.3388e-06, 5.462e-06]}, \"95\": {\"value\": 6.0048e-06, \"ci\": "
    "[5.9428e-06, 6.0804e-06]}, \"99\": {\"value\": 6.2532e-06, \"ci\": [6.1648e-06, null]}}},\n"
    " \"contact_loss_time_fraction\": {\"mean\": 0.0021, \"sd\": 0.0083, \"min\": 0, \"max\": "
    "0.0699, \"quantiles\": {\"1\": {\"value\": 0, \"ci\": [0, 0]}, "
    "\"5\": {\"value\": 0, \"ci\": [0, "
    "0]}, \"50\": {\"value\": 0, \"ci\": [0, 0]}, \"95\": {\"value\": 0.0256, \"ci\": [0.0179, "
    "0.0351]}, \"99\": {\"value\": 0.0567, \"ci\": [0.0456, 0.0699]}}}},\n"
    "\"probabilities\": {\"contact_loss\": {\"count\": 17, \"p\": 0.085, \"ci\": [0.0537, "
    "0.1321]},\n"
    " \"review.dynamic_factor_max\": {\"count\": 3, \"samples\": 200, \"p\": 0.015, \"ci\": "
    "[0.0051, 0.0432], \"limit\": 1.5},\n"
    " \"review.contact_loss_allowed\": {\"count\": 17, \"p\": 0.085, \"ci\": [0.0537, 0.1321], "
    "\"limit\": false}},\n"
    "\"rank_correlations\": {\"pair.backlash_um\": {\"dynamic_factor\": 0.054, \"F_n_max_N\": "
    "0.054, \"delta_p2p_m\": 0.054, \"contact_loss_time_fraction\": 0.031, "
    "\"backside_time_fraction\": null},\n"
    " \"stiffness.mean_N_per_m\": {\"dynamic_factor\": 0.912, \"F_n_max_N\": 0.912, "
    "\"delta_p2p_m\": 0.912, \"contact_loss_time_fraction\": 0.402, \"backside_time_fraction\": "
    "null},\n"
    " \"damping.mesh_ratio\": {\"dynamic_factor\": -0.371, \"F_n_max_N\": -0.371, "
    "\"delta_p2p_m\": -0.371, \"contact_loss_time_fraction\": -0.166, \"backside_time_fraction\": "
    "null}}}\n";

#define HEADER                                                                              \
    "sample,pair.backlash_um,stiffness.mean_N_per_m,damping.mesh_ratio,dynamic_factor,"     \
    "F_n_max_N,delta_rms_m,delta_p2p_m,contact_loss_time_fraction,backside_time_fraction,"  \
    "periodicity"

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fputs(text, fp) >= 0, 1);
    assert_int_equal(fclose(fp), 0);
}

/* dir/<name>/ with samples.csv, statistics.json and params.json; the
 * folder's path into out. */
static void write_fixture(const char *dir, const char *name, char *out, size_t n)
{
    snprintf(out, n, "%s/%s", dir, name);
    assert_int_equal(mkdir(out, 0777), 0);
    char path[4200];
    snprintf(path, sizeof path, "%s/statistics.json", out);
    write_text(path, statistics_json);
    snprintf(path, sizeof path, "%s/params.json", out);
    write_text(path, "{}\n");
    snprintf(path, sizeof path, "%s/samples.csv", out);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fprintf(fp, "%s\n", HEADER);
    for (size_t i = 0; i < ROWS; ++i) {
        double in[3], o[6];
        row_values(i, in, o);
        fprintf(fp, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,period-1\n", i,
                in[0], in[1], in[2], o[0], o[1], o[2], o[3], o[4], o[5]);
    }
    assert_int_equal(fclose(fp), 0);
}

#endif
