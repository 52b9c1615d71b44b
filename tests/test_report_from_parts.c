/* test_report_from_parts.c — `geardyn report --from DIR` on a results
 * folder whose sweep, tolerance-study or rating files are not as written
 * (README, Commands: "2 for bad input ... a --from folder that is not a
 * results folder ... and then nothing has been written"):
 *   - a folder made of a shortened one-case report, the sweep fixture
 *     tests/data/sweep/run-up with the rating.csv of tests/data/rating, the
 *     tolerance-study fixture of mc_fixture.h and a rating.json of
 *     tests/data/rating in its case folder is reported (exit 0): the
 *     fixtures are good, so each refusal below is the edit's;
 *   - a copy of it with one file edited (a bad cell, a missing key, a file
 *     cut short mid-line or at a line end, a row at another speed) is
 *     refused with exit status 2 and exactly one line on stderr naming the
 *     file, the line or key, what was expected and what such a folder
 *     holds, and leaves no index.html, review.csv or figures/ behind.
 * Slow (a report and ten refusals, ~8 s on a loaded machine).
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mc_fixture.h"

static int sh(const char *cmd)
{
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

#define SWEEP_HOLDS                                                                         \
    "a sweep folder is what a [sweep NAME] section wrote: sweep.csv, orders.csv, "         \
    "poincare.csv, summary.json, jumps.json (README, Output files)"
#define SWEEP_RATING_HOLDS                                                                  \
    "a sweep's rating.csv is what [rating] wrote beside its sweep.csv, a row per point of " \
    "sweep.csv (README, Output files)"
#define MC_HOLDS                                                                            \
    "a tolerance-study folder is what a [montecarlo NAME] section wrote: statistics.json "  \
    "and samples.csv, a row per sample (README, Output files)"
#define RATING_HOLDS "a case's rating.json is what [rating] wrote (README, Output files)"

/* One edit of the folder: in file (relative to it) the first `from`
 * replaced by `to`; or, with from NULL, the file cut to its length minus
 * `cut` bytes (cut -1: its last line removed whole). A '*' in message is
 * the line the cut ends in. The expected stderr is "geardyn report: --from DIR: not a
 * results folder: DIR/<message>; <holds>\n". */
typedef struct {
    const char *file, *from, *to;
    long cut;
    const char *message, *holds;
} bad_part;

static const bad_part parts[] = {
    {"run-up/sweep.csv", ",2080,1920,", ",2080,x1920,", 0,
     "run-up/sweep.csv:3: F_n_min_N (column 9) is not a finite number: \"x1920\"", SWEEP_HOLDS},
    /* cut 3 bytes: the last row loses its line end and the last two
     * digits of swept_value, which would still parse */
    {"run-up/sweep.csv", NULL, NULL, 3,
     "run-up/sweep.csv:21: the line has no end (the file is cut short)", SWEEP_HOLDS},
    {"run-up/summary.json", "\"settle_periods\": 37,", "", 0,
     "run-up/summary.json: key \"settle_periods\": missing", SWEEP_HOLDS},
    {"run-up/poincare.csv", NULL, NULL, 1,
     "run-up/poincare.csv:*: the line has no end (the file is cut short)", SWEEP_HOLDS},
    {"run-up/rating.csv", "up,0,1000,1.04,", "up,0,1000,x,", 0,
     "run-up/rating.csv:2: K_v_method_B is not a finite number: \"x\"", SWEEP_RATING_HOLDS},
    {"run-up/rating.csv", "\nup,1,1500,", "\nup,1,1501,", 0,
     "run-up/rating.csv:3: pinion_speed_rpm 1501 is not sweep.csv's 1500 of that point",
     SWEEP_RATING_HOLDS},
    {"tolerances/statistics.json", "\"seed\": 1, ", "", 0,
     "tolerances/statistics.json: key \"seed\": missing", MC_HOLDS},
    {"tolerances/samples.csv", NULL, NULL, 10,
     "tolerances/samples.csv:201: the line has no end (the file is cut short)", MC_HOLDS},
    /* cut at a line end: the last sample's row gone, every line whole */
    {"tolerances/samples.csv", NULL, NULL, -1,
     "tolerances/samples.csv: 199 data rows, expected statistics.json's \"samples\" 200 (one "
     "row per sample)", MC_HOLDS},
    {"one/rating.json", "\"torque_N_m\": 100,", "", 0,
     "one/rating.json: operating.torque_N_m: missing", RATING_HOLDS},
};

static void replace_in_file(const char *path, const char *from, const char *to)
{
    size_t len = 0;
    char *text = gd_test_read_file(path, &len);
    assert_non_null(text);
    char *at = strstr(text, from);
    if (at == NULL)
        fail_msg("%s: no \"%s\" to edit", path, from);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fwrite(text, 1, (size_t)(at - text), fp);
    fputs(to, fp);
    fputs(at + strlen(from), fp);
    assert_int_equal(fclose(fp), 0);
    free(text);
}

/* Cuts path by `cut` bytes (-1: its last line); the number of the line
 * the cut ends in. */
static size_t cut_file(const char *path, long cut)
{
    size_t len = 0;
    char *text = gd_test_read_file(path, &len);
    assert_non_null(text);
    assert_true(len > 2 && (long)len > cut);
    size_t keep = len - (size_t)cut, line = 1;
    if (cut < 0) { /* after the line end before the last one */
        keep = len - 1;
        while (keep > 0 && text[keep - 1] != '\n')
            keep--;
    }
    for (size_t i = 0; i < keep; ++i)
        line += text[i] == '\n';
    assert_int_equal(truncate(path, (off_t)keep), 0);
    free(text);
    return line;
}

static bool exists(const char *dir, const char *name)
{
    char path[1400];
    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return stat(path, &sb) == 0;
}

static void test_bad_parts_refused(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_fromparts_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char cmd[4096], rep[700], mdir[1024];
    snprintf(cmd, sizeof cmd, "cp '%s/examples/one_case.ini' '%s/case.ini' && sed -i "
             "-e 's/^t_end_s = .*/t_end_s = 0.04/' -e 's/^t_steady_s = .*/t_steady_s = 0.02/' "
             "'%s/case.ini'", GD_SOURCE_DIR, dir, dir);
    assert_int_equal(sh(cmd), 0);
    snprintf(rep, sizeof rep, "%s/rep", dir);
    snprintf(cmd, sizeof cmd, "'%s' report '%s/case.ini' --out '%s' --quiet", GD_GEARDYN_EXE,
             dir, rep);
    assert_int_equal(sh(cmd), 0);
    snprintf(cmd, sizeof cmd, "cp -r '%s/tests/data/sweep/run-up' '%s/run-up' && "
             "cp '%s/tests/data/rating/rating.csv' '%s/run-up/' && "
             "cp '%s/tests/data/rating/pass/rating.json' '%s/one/rating.json'",
             GD_SOURCE_DIR, rep, GD_SOURCE_DIR, rep, GD_SOURCE_DIR, rep);
    assert_int_equal(sh(cmd), 0);
    write_fixture(rep, "tolerances", mdir, sizeof mdir);
    /* the fixtures as they are: a report */
    snprintf(cmd, sizeof cmd, "'%s' report --from '%s' --quiet", GD_GEARDYN_EXE, rep);
    assert_int_equal(sh(cmd), 0);
    assert_true(exists(rep, "index.html"));

    for (size_t k = 0; k < sizeof parts / sizeof parts[0]; ++k) {
        const bad_part *b = &parts[k];
        char work[800], path[1400], errpath[900];
        snprintf(work, sizeof work, "%s/w%zu", dir, k);
        snprintf(cmd, sizeof cmd, "cp -r '%s' '%s' && rm -rf '%s/index.html' '%s/review.csv' "
                 "'%s/figures'", rep, work, work, work, work);
        assert_int_equal(sh(cmd), 0);
        snprintf(path, sizeof path, "%s/%s", work, b->file);
        char message[600];
        snprintf(message, sizeof message, "%s", b->message);
        if (b->from != NULL) {
            replace_in_file(path, b->from, b->to);
        } else {
            size_t line = cut_file(path, b->cut);
            char *star = strchr(message, '*');
            if (star != NULL) { /* the line number follows from the file */
                char tail[600];
                snprintf(tail, sizeof tail, "%s", star + 1);
                snprintf(star, sizeof message - (size_t)(star - message), "%zu%s", line, tail);
            }
        }
        snprintf(errpath, sizeof errpath, "%s/err%zu.txt", dir, k);
        snprintf(cmd, sizeof cmd, "'%s' report --from '%s' --quiet 2>'%s'", GD_GEARDYN_EXE,
                 work, errpath);
        int rc = sh(cmd);
        char *got = gd_test_read_file(errpath, NULL);
        assert_non_null(got);
        char want[2400];
        snprintf(want, sizeof want, "geardyn report: --from %s: not a results folder: %s/%s; "
                 "%s\n", work, work, message, b->holds);
        if (rc != 2 || strcmp(got, want) != 0)
            fail_msg("edit %zu (%s): exit %d\ngot      %sexpected %s", k, b->file, rc, got, want);
        free(got);
        /* nothing written, not even the review */
        assert_false(exists(work, "index.html"));
        assert_false(exists(work, "review.csv"));
        assert_false(exists(work, "figures"));
    }
    gd_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_parts_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
