/* test_figure_threads.c — the report's figures written on several threads
 * and the results folder read on two (render/figures: gdr_fig_flush,
 * gdr_results_load), on the short paper folder of figures_results.h:
 *   - every figure drawn with gdr_figure_options.threads = 1, 2 and 3 has
 *     the same PNG, SVG, PDF and CSV bytes, and the same list (names,
 *     sizes, captions) in the same order;
 *   - every SVG's root group is id="surface1" whatever cairo's
 *     process-wide surface counter stands at (the counter is advanced
 *     between the runs here, as any earlier drawing would);
 *   - a folder with two bad response.csv files is refused with the error
 *     of the first in cases.json order (the one a case-by-case reading
 *     stops at), not the other's.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <cairo.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figures_results.h"
#include "gdr_figures.h"
#include "gdr_plot.h"
#include "gdr_results.h"

static char dir[512];
static gdr_results res;

static int setup(void **state)
{
    (void)state;
    if (figures_make_results(dir, sizeof dir, "figthreads") != 0)
        return -1;
    gd_error err = {0};
    if (gdr_results_load(dir, &res, &err) != GD_OK) {
        fprintf(stderr, "%s\n", err.message);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    gdr_results_fini(&res);
    gd_test_remove_dir(dir);
    gdr_plot_release_caches();
    return 0;
}

static gdr_figure_list draw(const char *sub, int threads)
{
    char figdir[1024];
    snprintf(figdir, sizeof figdir, "%s/%s", dir, sub);
    gdr_figure_options opt = {.threads = threads};
    gd_error err = {0};
    gdr_figure_list list = {0};
    gd_status st = gdr_figures_draw_all_opts(&res, figdir, &opt, &list, &err);
    if (st != GD_OK)
        fprintf(stderr, "%s\n", err.message);
    assert_int_equal(st, GD_OK);
    return list;
}

/* A few surfaces made and dropped: cairo's serial numbers move on. */
static void advance_cairo_counter(int n)
{
    for (int i = 0; i < n; ++i)
        cairo_surface_destroy(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
}

static void test_threads_same_bytes(void **state)
{
    (void)state;
    gdr_figure_list one = draw("figures1", 1);
    advance_cairo_counter(7);
    gdr_figure_list two = draw("figures2", 2);
    advance_cairo_counter(3);
    gdr_figure_list three = draw("figures3", 3);
    assert_true(one.count >= 20); /* the short paper folder: 25 figures */
    assert_int_equal(two.count, one.count);
    assert_int_equal(three.count, one.count);
    static const char *const ext[4] = {"png", "svg", "pdf", "csv"};
    for (size_t i = 0; i < one.count; ++i) {
        const gdr_figure_info *a = &one.items[i];
        const gdr_figure_info *lists[2] = {&two.items[i], &three.items[i]};
        for (int k = 0; k < 2; ++k) {
            assert_string_equal(lists[k]->name, a->name);
            assert_string_equal(lists[k]->caption, a->caption);
            assert_int_equal(lists[k]->width_px, a->width_px);
            assert_int_equal(lists[k]->height_px, a->height_px);
        }
        for (int e = 0; e < 4; ++e) {
            char p1[1200], p2[1200], p3[1200];
            snprintf(p1, sizeof p1, "%s/figures1/%s.%s", dir, a->name, ext[e]);
            snprintf(p2, sizeof p2, "%s/figures2/%s.%s", dir, a->name, ext[e]);
            snprintf(p3, sizeof p3, "%s/figures3/%s.%s", dir, a->name, ext[e]);
            gd_test_assert_same_file(p1, p2);
            gd_test_assert_same_file(p1, p3);
        }
        char svg[1200];
        snprintf(svg, sizeof svg, "%s/figures2/%s.svg", dir, a->name);
        char *text = gd_test_read_file(svg, NULL);
        assert_non_null(text);
        const char *g = strstr(text, "<g id=\"surface");
        assert_non_null(g);
        assert_memory_equal(g, "<g id=\"surface1\"", 16);
        assert_null(strstr(g + 1, "<g id=\"surface")); /* one root group */
        free(text);
    }
    gdr_figure_list_fini(&one);
    gdr_figure_list_fini(&two);
    gdr_figure_list_fini(&three);
}

/* Cuts path's file after its header and `keep` more bytes. */
static void truncate_csv(const char *path, size_t keep)
{
    size_t n = 0;
    char *text = gd_test_read_file(path, &n);
    assert_non_null(text);
    char *nl = strchr(text, '\n');
    assert_non_null(nl);
    size_t len = (size_t)(nl + 1 - text) + keep;
    assert_true(len < n);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
    free(text);
}

static void test_first_bad_case_in_order(void **state)
{
    (void)state;
    /* The cases of the folder in cases.json order: helix-10, helix-18,
     * helix-25, torque-100, ... (figures_results.h). Bad: the 2nd and 5th;
     * the 5th would finish first on a second thread, not named. */
    assert_true(res.count >= 5);
    char cmd[2048], bad_dir[600], path[1200];
    snprintf(bad_dir, sizeof bad_dir, "%s-bad", dir);
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && cp -r '%s' '%s'", bad_dir, dir, bad_dir);
    assert_int_equal(system(cmd), 0);
    snprintf(path, sizeof path, "%s/%s/response.csv", bad_dir, res.cases[1].info.id);
    truncate_csv(path, 40); /* a row cut in the middle */
    snprintf(path, sizeof path, "%s/%s/response.csv", bad_dir, res.cases[4].info.id);
    truncate_csv(path, 3);
    gdr_results r = {0};
    gd_error err = {0};
    assert_int_not_equal(gdr_results_load(bad_dir, &r, &err), GD_OK);
    char want[800];
    snprintf(want, sizeof want, "%s/%s/response.csv", bad_dir, res.cases[1].info.id);
    if (strstr(err.message, want) == NULL)
        fail_msg("error names another file: %s (wanted %s)", err.message, want);
    assert_int_equal(r.count, 0); /* nothing left loaded */
    gd_test_remove_dir(bad_dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_threads_same_bytes),
        cmocka_unit_test(test_first_bad_case_in_order),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
