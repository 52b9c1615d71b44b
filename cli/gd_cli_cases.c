/* gd_cli_cases.c — what the subcommands share about cases: load the case
 * file and resolve every selected case before anything is written (--jobs
 * of them at once, then checked in case order), with errors that name
 * file, line and key; solve one case into the output folder.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_case_size.h"
#include "gd_cli.h"
#include "gd_parallel.h"

static void print_ids(const gd_case_list *list)
{
    for (size_t i = 0; i < list->count; i++)
        fprintf(stderr, "%s%s", i ? ", " : "", list->cases[i].id);
    fputc('\n', stderr);
}

/* The key the user should change, among the comma-separated candidates of
 * the error (most responsible first): the first one a study or --stride
 * set for this case (that value made it fail where the base case may not),
 * else the first one written in the file, else the first. Writes it to
 * key[size]; false when the error names none. */
static bool blamed_key(const gd_cli_options *opt, const gd_case_list *list, size_t i,
                       const char *keys, char *key, size_t size)
{
    key[0] = '\0';
    int best_rank = -1;
    for (const char *p = keys; *p != '\0';) {
        const char *comma = strchr(p, ',');
        const size_t len = comma != NULL ? (size_t)(comma - p) : strlen(p);
        char cand[GD_ERROR_KEY_MAX];
        snprintf(cand, sizeof cand, "%.*s", (int)len, p);
        p += len + (comma != NULL);
        int line = 0;
        bool from_study = false;
        if (!gd_case_list_origin(list, i, cand, &line, &from_study))
            continue;   /* not a case-file key: nothing to point at */
        const bool override = opt->stride > 0 && strcmp(cand, "solver.output_stride") == 0;
        const int rank = override || from_study ? 2 : line > 0 ? 1 : 0;
        if (rank > best_rank) {
            best_rank = rank;
            snprintf(key, size, "%s", cand);
        }
    }
    return best_rank >= 0;
}

/* An error of gd_model_resolve, as the case-file reader words its own:
 *   FILE:LINE: key = value: message                     (a key of a section)
 *   FILE:LINE: study 'S': section.key = value: message  (a study's list)
 *   FILE: section.key = value (the default): message    (a key not written)
 *   FILE: --stride N: message
 * with " (case ID)" after the value when the file has several cases; when
 * the error names no key, "FILE: case 'ID': message". */
static void print_resolve_error(const gd_cli_options *opt, const gd_case_list *list, size_t i,
                                const gd_case_spec *spec, const gd_error *err)
{
    const char *file = opt->casefile;
    char key[GD_ERROR_KEY_MAX], value[256];
    if (!blamed_key(opt, list, i, err->key, key, sizeof key) ||
        gd_casefile_format_value(spec, key, value, sizeof value, NULL) != GD_OK) {
        fprintf(stderr, "%s: case '%s': %s\n", file, spec->id, err->message);
        return;
    }
    /* The message's restated subject only when the blamed key is the one
     * it restates (the first candidate). */
    const size_t first_len = strcspn(err->key, ",");
    const bool restated_key = strlen(key) == first_len && strncmp(key, err->key, first_len) == 0;
    const char *why = restated_key ? gd_error_detail(err) : err->message;
    char which[GD_CASE_ID_MAX + 16] = "";
    if (list->count > 1)
        snprintf(which, sizeof which, "case %s", spec->id);
    int line = 0;
    bool from_study = false;
    gd_case_list_origin(list, i, key, &line, &from_study);
    if (opt->stride > 0 && strcmp(key, "solver.output_stride") == 0)
        fprintf(stderr, "%s: --stride %d%s%s%s: %s\n", file, opt->stride, *which ? " (" : "",
                which, *which ? ")" : "", why);
    else if (from_study)
        fprintf(stderr, "%s:%d: study '%s': %s = %s%s%s%s: %s\n", file, line, spec->study, key,
                value, *which ? " (" : "", which, *which ? ")" : "", why);
    else if (line > 0)
        fprintf(stderr, "%s:%d: %s = %s%s%s%s: %s\n", file, line, strchr(key, '.') + 1, value,
                *which ? " (" : "", which, *which ? ")" : "", why);
    else
        fprintf(stderr, "%s: %s = %s (the default%s%s): %s\n", file, key, value,
                *which ? ", " : "", which, why);
}

/* The free bytes of --out's filesystem (of its nearest existing parent)
 * into *free_bytes and that folder into where; false after the one line
 * that says why it could not be read. */
bool gd_cli_free_space(const gd_cli_options *opt, double *free_bytes, char *where,
                       size_t where_size)
{
    gd_error err;
    gd_error_init(&err);
    if (gd_case_size_free_bytes(opt->out_dir, free_bytes, where, where_size, &err) != GD_OK) {
        fprintf(stderr, "geardyn %s: --out %s: %s\n", opt->command, opt->out_dir, err.message);
        return false;
    }
    return true;
}

/* The free space of --out's filesystem against every case's files (the
 * largest case blamed), and the one line that announces an output over
 * 1 GB. */
static bool check_space(const gd_cli_options *opt, const gd_case_list *list, size_t first,
                        const gd_model *m, size_t n, const gd_case_size *largest,
                        size_t largest_i, double total)
{
    gd_error err;
    gd_error_init(&err);
    double free_bytes = 0.0;
    char where[GD_PATH_MAX];
    if (!gd_cli_free_space(opt, &free_bytes, where, sizeof where))
        return false;
    if (strcmp(opt->command, "animate") == 0)
        return true; /* its frames are a few MB (not counted) */
    if (gd_case_size_check_space(&m[largest_i], largest, total, n, free_bytes, where, &err) !=
        GD_OK) {
        print_resolve_error(opt, list, first + largest_i, &m[largest_i].spec, &err);
        return false;
    }
    if (total > 1e9) { /* even with --quiet: it is not a per-case line */
        char size[32];
        gd_case_size_format(total, size, sizeof size);
        fprintf(stderr, "geardyn %s: the output will take about %s in %s (%zu case%s)\n",
                opt->command, size, opt->out_dir, n, n == 1 ? "" : "s");
    }
    return true;
}

/* --stride and --no-response over a case's own values. */
static void apply_overrides(const gd_cli_options *opt, gd_case_spec *spec)
{
    if (opt->stride > 0)
        spec->output_stride = opt->stride;
    if (opt->no_response)
        spec->omit_response = true;
}

/* The cases' models resolved by a parallel loop (gd_parallel.h): case i
 * into m[i], its status and error into st[i], err[i]. */
typedef struct {
    const gd_cli_options *opt;
    const gd_case_list *list;
    size_t first;
    gd_model *m;
    gd_status *st;
    gd_error *err;
} resolve_state;

static void resolve_one(size_t i, int worker, void *ctx)
{
    (void)worker;
    resolve_state *rs = ctx;
    gd_case_spec spec = rs->list->cases[rs->first + i];
    apply_overrides(rs->opt, &spec);
    gd_error_init(&rs->err[i]);
    rs->st[i] = gd_model_resolve(&spec, &rs->m[i], &rs->err[i]);
}

bool gd_cli_load_models(const gd_cli_options *opt, gd_model **models, size_t *count)
{
    gd_case_list list = {0};
    gd_error err;
    gd_error_init(&err);
    *models = NULL;
    *count = 0;
    if (gd_casefile_load(opt->casefile, &list, &err) != GD_OK) {
        fprintf(stderr, "%s\n", err.message);
        return false;
    }
    size_t first = 0, n = list.count;
    if (opt->case_id != NULL) {
        long k = gd_case_list_find(&list, opt->case_id);
        if (k < 0) {
            fprintf(stderr, "%s: no case '%s'; the cases are: ", opt->casefile, opt->case_id);
            print_ids(&list);
            gd_case_list_fini(&list);
            return false;
        }
        first = (size_t)k;
        n = 1;
    }
    gd_model *m = calloc(n, sizeof *m);
    if (m == NULL) {
        fprintf(stderr, "geardyn: out of memory\n");
        gd_case_list_fini(&list);
        return false;
    }
    /* Everything but modes solves, and writes into --out. */
    const bool solves = strcmp(opt->command, "modes") != 0;
    const gd_case_size_kind kind =
        strcmp(opt->command, "report") == 0 ? GD_CASE_SIZE_REPORT : GD_CASE_SIZE_RUN;
    const double memory = gd_case_size_memory_limit();
    double total = kind == GD_CASE_SIZE_REPORT ? GD_CASE_SIZE_REPORT_BYTES : 0.0;
    gd_case_size largest = {0};
    size_t largest_i = 0;
    /* The models resolved --jobs at once (each resolve is independent and
     * the modal analysis in it is a good part of the serial start of a
     * many-case run), then checked in case order, so that the error printed
     * is the first case's that fails, as on one thread. */
    resolve_state rs = {opt, &list, first, m, calloc(n ? n : 1, sizeof *rs.st),
                        calloc(n ? n : 1, sizeof *rs.err)};
    if (rs.st == NULL || rs.err == NULL) {
        fprintf(stderr, "geardyn: out of memory\n");
        free(rs.st);
        free(rs.err);
        free(m);
        gd_case_list_fini(&list);
        return false;
    }
    const gd_parallel_loop loop = {NULL, resolve_one, NULL, &rs};
    if (gd_parallel_run(n, opt->jobs, &loop, &err) != GD_OK) {
        /* Its bookkeeping only: resolve on this thread instead. */
        for (size_t i = 0; i < n; i++)
            resolve_one(i, 0, &rs);
    }
    for (size_t i = 0; i < n; i++) {
        gd_case_spec spec = list.cases[first + i];
        apply_overrides(opt, &spec);
        gd_status st = rs.st[i];
        err = rs.err[i];
        if (st == GD_OK && kind == GD_CASE_SIZE_REPORT && spec.omit_response) {
            st = gd_error_set(&err, GD_ERR_INPUT, "the report draws every case's time "
                              "histories from its response.csv: remove it, or use geardyn run "
                              "for the summaries alone");
            gd_error_set_key(&err, "solver.write_response");
        }
        gd_case_size size = {0};
        if (st == GD_OK)
            gd_case_size_estimate(&m[i], kind, &size);
        if (st == GD_OK && solves) /* the steps here, the memory and the space below */
            st = gd_case_size_check(&m[i], &size, opt->max_steps, 0.0, &err);
        if (st != GD_OK) {
            print_resolve_error(opt, &list, first + i, &spec, &err);
            gd_cli_models_free(m, n); /* a failed resolve left its model finalised */
            free(rs.st);
            free(rs.err);
            gd_case_list_fini(&list);
            return false;
        }
        total += gd_case_size_bytes(&size);
        if (gd_case_size_bytes(&size) > gd_case_size_bytes(&largest) || i == 0) {
            largest = size;
            largest_i = i;
        }
    }
    free(rs.st);
    free(rs.err);
    /* The memory before the space: memory grows only with the analysis
     * window (the rows stream to disk), so a case that needs more than the
     * machine has is refused for that, however large its output. */
    bool ok = true;
    for (size_t i = 0; ok && solves && i < n; i++) {
        gd_case_size size;
        gd_case_size_estimate(&m[i], kind, &size);
        if (gd_case_size_check(&m[i], &size, INFINITY, memory, &err) != GD_OK) {
            print_resolve_error(opt, &list, first + i, &m[i].spec, &err);
            ok = false;
        }
    }
    ok = ok && (!solves || check_space(opt, &list, first, m, n, &largest, largest_i, total));
    gd_case_list_fini(&list);
    if (!ok) {
        gd_cli_models_free(m, n);
        return false;
    }
    *models = m;
    *count = n;
    return true;
}

void gd_cli_models_free(gd_model *models, size_t count)
{
    if (models == NULL)
        return;
    for (size_t i = 0; i < count; i++)
        gd_model_fini(&models[i]);
    free(models);
}

void gd_cli_print_case_outcome(const gd_model *m, gd_status st,
                               const gd_cli_case_timing *timing, const gd_error *err)
{
    if (st != GD_OK) {
        fprintf(stderr, "geardyn: %s: not written: %s\n", m->spec.id, err->message);
        return;
    }
    if (timing->kept_path[0] != '\0')
        fprintf(stderr, "geardyn: %s: the replaced folder gained files geardyn did not write "
                "while the case ran; it is kept as %s\n", m->spec.id, timing->kept_path);
}
