/* test_pipeline_tap.c — a tapped case solve (gd_pipeline_run_group_tapped,
 * gd_pipeline.h: the case solved with a row at every step, every row to the
 * tap, every stride-th to the case's files; what the study does to fuse its
 * audit's energy solve into the case solve) against the untapped group:
 * - three short cases of the paper's pair (10, 18 and 25 deg, 0.1 s) and
 *   one that diverges (the 18 deg case with the mesh damping negated and
 *   scaled by 10, as test_batch makes it), in one group of four lanes;
 * - every file of each written case folder byte-identical to the untapped
 *   group's; the statuses equal; the diverging case's message the same
 *   text (the tapped solve fails at a step, so that case is solved again
 *   untapped and names its row, as the untapped group does);
 * - the tap of each written case fed (fed true) with every step's row,
 *   n_steps + 1 of them, in order; the diverging case's tap not fed.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_pipeline.h"
#include "paper_case.h"

#define NCASES 4

typedef struct {
    size_t rows;
    bool in_order;
} tap_count;

static gd_status count_row(const gd_row *row, void *ctx, gd_error *err)
{
    (void)err;
    tap_count *c = ctx;
    if (row->index != c->rows)
        c->in_order = false;
    c->rows++;
    return GD_OK;
}

static void test_tapped_group_same_bytes(void **state)
{
    (void)state;
    static const double beta[NCASES] = {10.0, 18.0, 25.0, 18.0};
    static const char *const ids[NCASES] = {"b10", "b18", "b25", "bad"};
    gd_model m[NCASES], every[NCASES];
    gd_error e = {0};
    for (int i = 0; i < NCASES; i++) {
        gd_case_spec s;
        paper_case(&s, beta[i]);
        snprintf(s.id, sizeof s.id, "%s", ids[i]);
        s.t_end_s = 0.1;
        s.t_steady_s = 0.05;
        assert_int_equal(gd_model_resolve(&s, &m[i], &e), GD_OK);
    }
    m[3].c_m_N_s_per_m = -10.0 * m[3].c_m_N_s_per_m;
    for (int i = 0; i < NCASES; i++) {
        /* a shallow copy at a row every step (never finalised) */
        every[i] = m[i];
        every[i].output_stride = 1;
        every[i].spec.output_stride = 1;
        every[i].rows_per_mesh_period = m[i].steps_per_mesh_period;
        assert_true(m[i].output_stride > 1);
    }
    char dir[] = "/tmp/gd_tap_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char out[2][300];
    snprintf(out[0], sizeof out[0], "%s/plain", dir);
    snprintf(out[1], sizeof out[1], "%s/tapped", dir);
    const gd_model *mp[NCASES];
    for (int i = 0; i < NCASES; i++)
        mp[i] = &m[i];
    gd_pipeline_timing t[2][NCASES];
    gd_pipeline_timing *tp[2][NCASES];
    gd_status st[2][NCASES];
    gd_error err[2][NCASES];
    gd_error *ep[2][NCASES];
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < NCASES; i++) {
            tp[k][i] = &t[k][i];
            gd_error_init(&err[k][i]);
            ep[k][i] = &err[k][i];
        }
    gd_spectrum *ws = NULL;
    gd_pipeline_run_group(mp, NCASES, 4, out[0], GD_WINDOW_RECT, &ws, NULL, NULL, tp[0], st[0],
                          ep[0]);
    tap_count count[NCASES];
    gd_pipeline_tap tap[NCASES];
    for (int i = 0; i < NCASES; i++) {
        count[i] = (tap_count){0, true};
        tap[i] = (gd_pipeline_tap){&every[i], count_row, &count[i], true};
    }
    gd_pipeline_run_group_tapped(mp, NCASES, 4, out[1], GD_WINDOW_RECT, &ws, NULL, NULL, NULL,
                                 NULL, tap, tp[1], st[1], ep[1]);
    gd_spectrum_free(ws);
    for (int i = 0; i < NCASES; i++) {
        assert_int_equal(st[1][i], st[0][i]);
        assert_string_equal(err[1][i].message, err[0][i].message);
        assert_int_equal(t[1][i].rows, t[0][i].rows);
        assert_int_equal(t[1][i].steps, t[0][i].steps);
    }
    for (int i = 0; i < 3; i++) {
        assert_int_equal(st[1][i], GD_OK);
        assert_true(tap[i].fed);
        assert_int_equal(count[i].rows, m[i].n_steps + 1);
        assert_true(count[i].in_order);
        gd_test_assert_same_case_files(out[0], out[1], ids[i]);
    }
    assert_int_equal(st[1][3], GD_ERR_DIVERGED);
    assert_false(tap[3].fed);
    assert_non_null(strstr(err[1][3].message, "t = "));
    print_message("diverging case, tapped as untapped: %s\n", err[1][3].message);
    for (int i = 0; i < NCASES; i++)
        gd_model_fini(&m[i]);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tapped_group_same_bytes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
