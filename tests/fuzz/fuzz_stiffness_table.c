/* fuzz_stiffness_table.c — libFuzzer target for the mesh-stiffness table
 * reader: the input bytes are the CSV file. It is read by
 * gd_stiffness_table_load; when that accepts it, a fixed case file with
 * `model = table` naming the same file is loaded and its model resolved,
 * so the table also goes through gd_stiffness_resolve (mean, extrema, the
 * k > 0 check) and the modal analysis, and the resolved stiffness is
 * evaluated at phases inside, outside and on the edges of [0, 1).
 *
 * Nothing is solved (fuzz_casefile.c covers the integrator); rejected
 * tables stop after the reader, which is the code under test.
 */
#define _POSIX_C_SOURCE 200809L /* strdup */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/stiffness.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char *case_path;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    /* tests/data/casefile/table.ini without its study. */
    static const char ini[] =
        "[pair]\nnormal_module_mm = 4\nhelix_angle_deg = 18\nbacklash_um = 100\n"
        "[pinion]\nteeth = 28\nface_width_mm = 70\n"
        "support_stiffness_y_N_per_m = 7.6e8\nsupport_stiffness_z_N_per_m = 7.6e8\n"
        "[gear]\nteeth = 70\nface_width_mm = 65\n"
        "support_stiffness_y_N_per_m = 8.8e8\nsupport_stiffness_z_N_per_m = 8.8e8\n"
        "[operation]\npinion_speed_rpm = 300\npinion_torque_N_m = 100\n"
        "[stiffness]\nmodel = table\ntable_file = k.csv\n";
    case_path = strdup(fuzz_write_file("table.ini", (const uint8_t *)ini, strlen(ini)));
    if (case_path == NULL)
        abort();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *csv = fuzz_write_file("k.csv", data, size);
    double *values = NULL;
    size_t count = 0;
    gd_error err;
    gd_error_init(&err);
    if (gd_stiffness_table_load(csv, &values, &count, &err) != GD_OK) {
        if (getenv("GD_FUZZ_VERBOSE") != NULL)   /* why a seed was refused */
            fprintf(stderr, "fuzz_stiffness_table: %s\n", err.message);
        if (values != NULL || count != 0)
            abort();   /* the contract: nothing returned on error */
        return 0;
    }
    for (size_t i = 0; i < count; i++)
        if (!(values[i] > 0.0) || !isfinite(values[i]))
            abort();   /* the contract: every k > 0 and finite */
    free(values);

    gd_case_list list = {0};
    gd_error_init(&err);
    if (gd_casefile_load(case_path, &list, &err) != GD_OK)
        abort();   /* the case file is fixed and the table was accepted */
    gd_model m;
    if (gd_model_resolve(&list.cases[0], &m, &err) == GD_OK) {
        static const double taus[] = {0.0, 0.25, 0.5, 0.999999, 1.0, -0.3, 7.75, 1e9};
        for (size_t i = 0; i < sizeof taus / sizeof taus[0]; i++) {
            double k = gd_stiffness_eval(&m.stiffness, taus[i]);
            if (!(k > 0.0) || !isfinite(k))
                abort();
        }
        if (getenv("GD_FUZZ_VERBOSE") != NULL)
            fprintf(stderr, "fuzz_stiffness_table: resolved: k mean %g min %g max %g N/m, "
                    "f %g .. %g Hz\n", m.stiffness.mean_N_per_m, m.stiffness.min_N_per_m,
                    m.stiffness.max_N_per_m, m.natural_frequencies_Hz[0],
                    m.natural_frequencies_Hz[GD_DOF - 1]);
        gd_model_fini(&m);
    } else if (getenv("GD_FUZZ_VERBOSE") != NULL) {
        fprintf(stderr, "fuzz_stiffness_table: resolve: %s\n", err.message);
    }
    gd_case_list_fini(&list);
    return 0;
}
