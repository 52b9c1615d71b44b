/* gd_cli_run.c — `geardyn run`: every selected case is resolved first (bad
 * input stops everything before a file is written), then solved, analysed
 * and written one by one; a case that fails to solve or write is reported
 * and the others go on (exit status 1). What the cases will cost (steps,
 * memory, the output's bytes against the free space) is checked with the
 * case file (gd_cli_load_models).
 */
#include <stdio.h>

#include "gd_cli.h"

int gd_cli_run(int argc, char **argv)
{
    gd_cli_options opt;
    if (!gd_cli_parse(argc, argv, 2, "ocsqwmr", "run", &opt))
        return GD_EXIT_USAGE;
    gd_model *models = NULL;
    size_t n = 0;
    if (!gd_cli_load_models(&opt, &models, &n))
        return GD_EXIT_USAGE;
    size_t failed = 0;
    gd_spectrum *ws = NULL;
    for (size_t i = 0; i < n; i++) {
        gd_cli_case_timing t;
        gd_error err;
        if (!gd_cli_solve_case(&opt, &models[i], &ws, &t, &err)) {
            failed++;
            continue;
        }
        if (!opt.quiet)
            fprintf(stderr,
                    "geardyn: %s: wrote %s/%s/ (params.json, %ssummary.json, "
                    "spectrum.csv, modes.json; %zu rows, %lu steps; solve %.3f s, analysis "
                    "%.3f s, write %.3f s)\n",
                    models[i].spec.id, opt.out_dir, models[i].spec.id,
                    !models[i].spec.omit_response ? "response.csv, " : "", t.rows, t.steps,
                    t.solve_s, t.analysis_s, t.write_s);
    }
    gd_spectrum_free(ws);
    gd_cli_models_free(models, n);
    if (failed > 0) {
        fprintf(stderr, "geardyn: %zu of %zu cases failed\n", failed, n);
        return GD_EXIT_FAILED;
    }
    return GD_EXIT_OK;
}
