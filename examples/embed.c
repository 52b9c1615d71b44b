/* embed.c — geardyn as a library: loads a case file, resolves its first
 * case, solves it and prints the dynamic factor max(F_n) / F_n static, the
 * figure summary.json calls dynamic_factor.
 *
 *     cc embed.c $(pkg-config --cflags --libs geardyn) -o embed
 *     ./embed examples/paper.ini
 *
 * Only the public API (<geardyn/geardyn.h>); no output files are written.
 * Every error is the library's one-line message, and exit status 2.
 */
#include <stdio.h>

#include <geardyn/geardyn.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s CASEFILE\n", argv[0]);
        return 2;
    }
    gd_error err = {0};
    gd_case_list cases = {0};
    gd_model model = {0};
    gd_response response = {0};
    int status = 2;

    if (gd_casefile_load(argv[1], &cases, &err) != GD_OK)
        goto done;
    if (gd_model_resolve(&cases.cases[0], &model, &err) != GD_OK)
        goto done;
    if (gd_solve(&model, &response, &err) != GD_OK)
        goto done;
    gd_summary summary;
    gd_summary_compute(&model, &response, &summary);
    printf("%s dynamic_factor %.17g\n", cases.cases[0].id, summary.dynamic_factor);
    status = 0;

done:
    if (status != 0)
        fprintf(stderr, "embed: %s\n", err.message);
    gd_response_fini(&response);
    gd_model_fini(&model);
    gd_case_list_fini(&cases);
    return status;
}
