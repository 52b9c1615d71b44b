/* fuzz_casefile.c — libFuzzer target for the case-file reader: the input
 * bytes are a case file; it is loaded (gd_casefile_load), every case's
 * model is resolved (gd_model_resolve, which runs the modal analysis), and
 * a case whose RK4 run is at most SOLVE_MAX_STEPS steps is also solved, so
 * that odd but accepted values reach the integrator. Each key the file
 * wrote must also read back from its formatted text (gd_casefile_format_value
 * then gd_casefile_apply_override), else the target aborts. Everything is
 * freed, so LeakSanitizer sees a leak on any path.
 *
 * Longer runs and the adaptive method are not solved: one would take
 * milliseconds to seconds per input and the fuzzer would spend its time
 * integrating instead of reading. A valid k_table.csv sits beside the case
 * file, so `table_file = k_table.csv` resolves; the table's own parser has
 * its own target (fuzz_stiffness_table.c).
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "gd_casekeys.h"

#define SOLVE_MAX_STEPS 2000

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Every key the file wrote for case i, formatted as case-file text
 * (gd_casefile_format_value), reads back (gd_casefile_apply_override): a
 * value the reader accepted must not print as one it refuses. */
static void check_round_trip(const gd_case_list *list, size_t i)
{
    const gd_case_spec *c = &list->cases[i];
    for (size_t k = 0; k < gd_casekeys_count(); k++) {
        if (!gd_casekeys_variable(k))
            continue;
        char name[128], text[2048];
        snprintf(name, sizeof name, "%s.%s", gd_casekeys_section_name(gd_casekeys_section_of(k)),
                 gd_casekeys_name(k));
        int line;
        bool from_study;
        if (!gd_case_list_origin(list, i, name, &line, &from_study))
            abort();
        if (line == 0)
            continue;   /* a default: it need not be in the key's range */
        gd_error err;
        gd_error_init(&err);
        if (gd_casefile_format_value(c, name, text, sizeof text, &err) != GD_OK)
            abort();
        if (strcmp(text, "derived") == 0)
            continue;
        gd_case_spec copy = *c;
        if (gd_casefile_apply_override(&copy, name, text, &err) != GD_OK) {
            fprintf(stderr, "round trip: %s = %s: %s\n", name, text, err.message);
            abort();
        }
    }
}

/* GD_FUZZ_VERBOSE=1 prints why an input was refused (for checking seeds). */
static bool verbose;

static void say(const char *what, const gd_error *err)
{
    if (verbose)
        fprintf(stderr, "fuzz_casefile: %s: %s\n", what, err->message);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    verbose = getenv("GD_FUZZ_VERBOSE") != NULL;
    (void)argc;
    (void)argv;
    static const char table[] = "k_N_per_m\n5.0e8\n5.5e8\n6.0e8\n5.5e8\n";
    fuzz_write_file("k_table.csv", (const uint8_t *)table, strlen(table));
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_write_file("case.ini", data, size);
    gd_case_list list = {0};
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(path, &list, &err) != GD_OK) {
        say("load", &err);
        return 0;
    }
    for (size_t i = 0; i < list.count; i++) {
        check_round_trip(&list, i);
        gd_model m;
        gd_error_init(&err);
        if (gd_model_resolve(&list.cases[i], &m, &err) != GD_OK) {
            say("resolve", &err);
            continue;
        }
        if (m.method == GD_METHOD_RK4 && m.n_steps <= SOLVE_MAX_STEPS) {
            gd_response r;
            if (gd_solve(&m, &r, &err) == GD_OK)
                gd_response_fini(&r);
            else
                say("solve", &err);
            if (verbose)
                fprintf(stderr, "fuzz_casefile: case %s: solved %zu steps\n",
                        list.cases[i].id, m.n_steps);
        }
        gd_model_fini(&m);
    }
    gd_case_list_fini(&list);
    return 0;
}
