/* test_report_montecarlo_cli.c — the tolerance-study chapter end to end:
 * `geardyn report` of the one-case example (shortened to 0.04 s), the
 * fixture folder of mc_fixture.h put beside its case as rep/tolerances,
 * then `geardyn report --from rep`:
 *   - the page has the chapter and its navigation entry once, after the
 *     design review, with the study's numbers (the Wilson interval of
 *     contact loss as formatted);
 *   - the five figures are in rep/figures (PNG, SVG, PDF, CSV each) and
 *     the page links them;
 *   - the example's [review] limit (dynamic_factor_max = 1.5) is the one
 *     the chapter and the dynamic factor's figure name;
 *   - a statistics.json that does not parse is bad input: exit status 2
 *     and one line naming the file and line.
 * Slow (two reports, ~10 s on a loaded machine).
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "mc_fixture.h"

static int sh(const char *cmd)
{
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void assert_has(const char *text, const char *what)
{
    if (strstr(text, what) == NULL)
        fail_msg("missing: %s", what);
}

static void test_end_to_end(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd_repmc_cli_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char cmd[2048], path[1200], mdir[1024], rep[700];
    snprintf(cmd, sizeof cmd, "cp '%s/examples/one_case.ini' '%s/case.ini' && sed -i "
             "-e 's/^t_end_s = .*/t_end_s = 0.04/' -e 's/^t_steady_s = .*/t_steady_s = 0.02/' "
             "'%s/case.ini'", GD_SOURCE_DIR, dir, dir);
    assert_int_equal(sh(cmd), 0);
    snprintf(rep, sizeof rep, "%s/rep", dir);
    snprintf(cmd, sizeof cmd, "'%s' report '%s/case.ini' --out '%s' --quiet", GD_GEARDYN_EXE,
             dir, rep);
    assert_int_equal(sh(cmd), 0);
    write_fixture(rep, "tolerances", mdir, sizeof mdir);
    snprintf(cmd, sizeof cmd, "'%s' report --from '%s' --quiet", GD_GEARDYN_EXE, rep);
    assert_int_equal(sh(cmd), 0);

    snprintf(path, sizeof path, "%s/index.html", rep);
    char *html = gd_test_read_file(path, NULL);
    assert_non_null(html);
    assert_has(html, "<li><a href=\"#montecarlo\">Tolerance study</a></li>");
    const char *review = strstr(html, "<section id=\"review\">");
    const char *mc = strstr(html, "<section id=\"montecarlo\">");
    assert_non_null(mc);
    assert_null(strstr(mc + 1, "<section id=\"montecarlo\">"));
    if (review != NULL)
        assert_true(review < mc);
    assert_has(html, "<span class=\"nw\">p = 8.5&#8239;% (5.4–13.2&#8239;%, 95&#8239;%)</span>");
    assert_has(html, "dynamic factor above the [review] limit 1.5: 3 of 200 samples</div>");
    static const char *const figs[] = {"df", "fn", "p2p", "loss", "scatter"};
    static const char *const ext[] = {"png", "svg", "pdf", "csv"};
    for (size_t i = 0; i < 5; ++i) {
        char img[128];
        snprintf(img, sizeof img, "<img src=\"figures/mc_tolerances_%s.png\"", figs[i]);
        assert_has(html, img);
        for (size_t e = 0; e < 4; ++e) {
            struct stat sb;
            snprintf(path, sizeof path, "%s/figures/mc_tolerances_%s.%s", rep, figs[i], ext[e]);
            if (stat(path, &sb) != 0 || sb.st_size < 1000)
                fail_msg("%s: missing or under 1000 bytes", path);
        }
    }
    assert_has(html, "Dashed: the [review] limit 1.5.");
    free(html);

    /* a statistics.json that does not parse: no report, one line */
    snprintf(path, sizeof path, "%s/statistics.json", mdir);
    write_text(path, "{\"name\": \"tolerances\",\n\"samples\": }\n");
    snprintf(cmd, sizeof cmd, "'%s' report --from '%s' --quiet 2>'%s/err.txt'", GD_GEARDYN_EXE,
             rep, dir);
    assert_int_equal(sh(cmd), 2);
    snprintf(path, sizeof path, "%s/err.txt", dir);
    char *msg = gd_test_read_file(path, NULL);
    assert_non_null(msg);
    char want[1200];
    snprintf(want, sizeof want, "%s/statistics.json:2: not valid JSON; a tolerance-study "
             "folder is", mdir);
    if (strstr(msg, want) == NULL)
        fail_msg("stderr lacks \"%s\": %s", want, msg);
    free(msg);
    gd_test_remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_end_to_end),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
