/* test_sweep_batch.c — sweep directions in the lanes of the batched RK4
 * (gd_sweep_solve_pool, gd_sweep_impl.h; README, Speed, Batched RK4): a
 * file with three sweeps (two both ways, one up only: five directions of
 * 4-7 points, with save points and [rating]) on the base case of
 * tests/data/bad_inputs/base.ini.
 *   - The pool with 2, 3, 4 and 5 directions held in 2, 4, 4 and 8 lanes
 *     (so directions that end make room for the pool's next, and a last
 *     direction left alone goes on the scalar path) gives every point
 *     (every field, the start, record and end states bit for bit) and
 *     every Poincare sample of gd_sweep_solve_branch, the scalar path.
 *   - a direction that fails in the lanes (a save point's folder that
 *     cannot be made) fails alone, with the scalar path's status and
 *     message, and the other direction still gives the scalar bits;
 *   - gd_sweep_run_all with GD_BATCH_LANES=1 at jobs 1 against the default
 *     lanes at jobs 1 and 2, and 2 and 8 lanes at jobs 1: every file of
 *     every sweep folder (sweep.csv, orders.csv, poincare.csv, jumps.json,
 *     params.json, summary.json, rating.csv, the save points'
 *     response.csv) the same bytes, and the same set of files.
 *   - GD_BATCH_LANES=3 is refused before anything is solved.
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <dirent.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "gd_sweep_impl.h"
#include "geardyn/casefile.h"
#include "geardyn/sweep.h"

static char work[256];
static char casefile[512];

static const char sweeps[] =
    "[rating]\n"
    "[sweep jump]\nkey = operation.pinion_speed_rpm\nfrom = 5158.8235294117649\nto = "
    "5950\npoints = 7\ndirection = both\nsettle_periods = 40\nrecord_periods = 16\n"
    "save_points = 5554\n"
    "[sweep low]\nkey = operation.pinion_speed_rpm\nfrom = 3000\nto = 3600\npoints = 5\n"
    "direction = both\nsettle_periods = 20\nrecord_periods = 10\nsave_points = 3300\n"
    "[sweep tq]\nkey = operation.pinion_torque_N_m\nfrom = 30\nto = 150\npoints = 4\n"
    "direction = up\nsettle_periods = 10\nrecord_periods = 8\n";

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_sweep_batch_XXXXXX");
    if (mkdtemp(work) == NULL)
        return -1;
    gd_test_write_edited_case(GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini", work, "three",
                              NULL, NULL, sweeps, casefile, sizeof casefile);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unsetenv("GD_BATCH_LANES");
    return gd_test_remove_dir(work);
}

static gd_case_list load(void)
{
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(casefile, &list, &err) != GD_OK)
        fail_msg("%s", err.message);
    assert_int_equal(list.n_sweeps, 3);
    return list;
}

/* The five directions: (sweep, direction). */
static const int dir_sweep[5] = {0, 0, 1, 1, 2};
static const gd_sweep_direction dir_dir[5] = {GD_SWEEP_UP, GD_SWEEP_DOWN, GD_SWEEP_UP,
                                              GD_SWEEP_DOWN, GD_SWEEP_UP};

static void test_pool_same_points(void **state)
{
    (void)state;
    gd_case_list list = load();
    gd_sweep_point *ref[5], *got[5];
    double *ref_pc[5], *got_pc[5];
    size_t np[5], npc[5];
    for (int d = 0; d < 5; d++) {
        const gd_sweep_spec *s = &list.sweeps[dir_sweep[d]];
        np[d] = (size_t)s->points;
        npc[d] = 2 * np[d] * (size_t)s->record_periods;
        ref[d] = calloc(np[d], sizeof *ref[d]);
        got[d] = calloc(np[d], sizeof *got[d]);
        ref_pc[d] = calloc(npc[d], sizeof(double));
        got_pc[d] = calloc(npc[d], sizeof(double));
        assert_true(ref[d] && got[d] && ref_pc[d] && got_pc[d]);
        gd_error err;
        gd_error_init(&err);
        if (gd_sweep_solve_branch(s, dir_dir[d], ref[d], ref_pc[d], NULL, NULL, NULL, &err)
                != GD_OK)
            fail_msg("%s", err.message);
    }
    static const int hold[] = {2, 3, 4, 5}, lanes[] = {2, 4, 4, 8};
    for (size_t v = 0; v < sizeof hold / sizeof hold[0]; v++) {
        gd_sweep_branch_job jobs[5];
        for (int d = 0; d < 5; d++) {
            memset(got[d], 0xa5, np[d] * sizeof *got[d]);
            memset(got_pc[d], 0, npc[d] * sizeof(double));
            jobs[d] = (gd_sweep_branch_job){&list.sweeps[dir_sweep[d]], dir_dir[d], got[d],
                                            got_pc[d], NULL, NULL, NULL, GD_ERR_IO, {0}};
        }
        gd_sweep_pool pool = {jobs, 5, 0, PTHREAD_MUTEX_INITIALIZER};
        gd_sweep_solve_pool(&pool, hold[v], lanes[v]);
        assert_int_equal(pool.next, 5);
        for (int d = 0; d < 5; d++) {
            if (jobs[d].status != GD_OK)
                fail_msg("hold %d: %s", hold[v], jobs[d].err.message);
            for (size_t k = 0; k < np[d]; k++) {
                /* field by field (the struct's padding is not a value) */
                const gd_sweep_point *a = &got[d][k], *b = &ref[d][k];
                assert_memory_equal(&a->swept_value, &b->swept_value,
                                    offsetof(gd_sweep_point, periodicity));
                assert_string_equal(a->periodicity, b->periodicity);
                assert_memory_equal(a->order_m, b->order_m, sizeof a->order_m);
                assert_int_equal(a->settled, b->settled);
                assert_int_equal(a->settle_periods, b->settle_periods);
                assert_int_equal(a->rows_per_mesh_period, b->rows_per_mesh_period);
                assert_memory_equal(a->start_state, b->start_state, sizeof a->start_state);
                assert_memory_equal(a->record_state, b->record_state, sizeof a->record_state);
                assert_memory_equal(a->end_state, b->end_state, sizeof a->end_state);
            }
            assert_memory_equal(got_pc[d], ref_pc[d], npc[d] * sizeof(double));
        }
        pthread_mutex_destroy(&pool.lock);
    }
    /* the points are real: continued, and the jump sweep's branches differ */
    assert_memory_equal(ref[0][1].start_state, ref[0][0].end_state,
                        sizeof ref[0][0].end_state);
    assert_true(ref[0][0].delta_p2p_m > 0.0 && ref[4][3].dynamic_factor > 1.0);
    for (int d = 0; d < 5; d++) {
        free(ref[d]);
        free(got[d]);
        free(ref_pc[d]);
        free(got_pc[d]);
    }
    gd_case_list_fini(&list);
}

/* A direction that fails (its save point's folder cannot be made, at its
 * fourth point) fails alone in the lanes with the scalar path's status
 * and message; the other direction, then alone, finishes on the scalar
 * path with the scalar bits. */
static void test_pool_failure_alone(void **state)
{
    (void)state;
    gd_case_list list = load();
    const gd_sweep_spec *s = &list.sweeps[0];
    const char *bad = "/dev/null/no";
    gd_sweep_point ref_up[7], ref_dn[7], up[7], dn[7];
    gd_error ref_err;
    gd_error_init(&ref_err);
    assert_int_equal(gd_sweep_solve_branch(s, GD_SWEEP_UP, ref_up, NULL, NULL, NULL, NULL,
                                           &ref_err), GD_OK);
    const gd_status ref_st = gd_sweep_solve_branch(s, GD_SWEEP_DOWN, ref_dn, NULL, bad, NULL,
                                                   NULL, &ref_err);
    assert_int_not_equal(ref_st, GD_OK);
    assert_non_null(strstr(ref_err.message, "sweep 'jump' down, operation.pinion_speed_rpm = "));
    gd_sweep_branch_job jobs[2] = {
        {s, GD_SWEEP_UP, up, NULL, NULL, NULL, NULL, GD_ERR_IO, {0}},
        {s, GD_SWEEP_DOWN, dn, NULL, bad, NULL, NULL, GD_OK, {0}},
    };
    gd_sweep_pool pool = {jobs, 2, 0, PTHREAD_MUTEX_INITIALIZER};
    gd_sweep_solve_pool(&pool, 2, 2);
    pthread_mutex_destroy(&pool.lock);
    assert_int_equal(jobs[1].status, ref_st);
    assert_string_equal(jobs[1].err.message, ref_err.message);
    assert_int_equal(jobs[0].status, GD_OK);
    for (int k = 0; k < 7; k++) {
        assert_memory_equal(&up[k].swept_value, &ref_up[k].swept_value,
                            offsetof(gd_sweep_point, periodicity));
        assert_memory_equal(up[k].end_state, ref_up[k].end_state, sizeof up[k].end_state);
    }
    /* the down branch's first three points were solved, and the same */
    for (int k = 0; k < 3; k++)
        assert_memory_equal(dn[k].end_state, ref_dn[k].end_state, sizeof dn[k].end_state);
    gd_case_list_fini(&list);
}

static void run_into(const char *lanes, int jobs, const char *out)
{
    if (lanes != NULL)
        setenv("GD_BATCH_LANES", lanes, 1);
    else
        unsetenv("GD_BATCH_LANES");
    gd_case_list list = load();
    gd_sweep_outcome o;
    gd_error err;
    gd_error_init(&err);
    if (gd_sweep_run_all(&list, jobs, out, NULL, NULL, &o, &err) != GD_OK)
        fail_msg("lanes %s jobs %d: %s", lanes ? lanes : "default", jobs, err.message);
    assert_int_equal(o.sweeps, 3);
    assert_int_equal(o.failed, 0);
    assert_int_equal(o.points, 2 * 7 + 2 * 5 + 4);
    gd_case_list_fini(&list);
    unsetenv("GD_BATCH_LANES");
}

/* Every file under a (recursively) is the same bytes under b, and b has
 * no other; returns the files compared. */
static size_t compare_trees(const char *a, const char *b)
{
    DIR *da = opendir(a);
    assert_non_null(da);
    size_t files = 0, entries = 0;
    const struct dirent *e;
    while ((e = readdir(da)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char pa[1024], pb[1024];
        snprintf(pa, sizeof pa, "%s/%s", a, e->d_name);
        snprintf(pb, sizeof pb, "%s/%s", b, e->d_name);
        struct stat st;
        assert_int_equal(stat(pa, &st), 0);
        entries++;
        if (S_ISDIR(st.st_mode)) {
            files += compare_trees(pa, pb);
        } else {
            gd_test_assert_same_file(pa, pb);
            files++;
        }
    }
    closedir(da);
    DIR *db = opendir(b);
    assert_non_null(db);
    size_t entries_b = 0;
    while ((e = readdir(db)) != NULL)
        entries_b += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(db);
    assert_int_equal(entries_b, entries);
    return files;
}

static void test_files_same_bytes(void **state)
{
    (void)state;
    char ref[512];
    snprintf(ref, sizeof ref, "%s/scalar", work);
    run_into("1", 1, ref);
    static const struct {
        const char *lanes;
        int jobs;
    } runs[] = {{NULL, 1}, {NULL, 2}, {"2", 1}, {"8", 1}, {"4", 2}};
    for (size_t r = 0; r < sizeof runs / sizeof runs[0]; r++) {
        char out[512];
        snprintf(out, sizeof out, "%s/run%zu", work, r);
        run_into(runs[r].lanes, runs[r].jobs, out);
        /* jump: 6 files + rating.csv + up-3 and down-3's response.csv;
         * low: the same with up-2 and down-2; tq: 7 files */
        assert_int_equal(compare_trees(ref, out), 9 + 9 + 7);
    }
    char p[700];
    snprintf(p, sizeof p, "%s/jump/down-3/response.csv", ref);
    size_t len = 0;
    char *text = gd_test_read_file(p, &len);
    assert_true(len > 1000);
    free(text);
}

static void test_bad_lanes(void **state)
{
    (void)state;
    gd_case_list list = load();
    setenv("GD_BATCH_LANES", "3", 1);
    char out[512];
    snprintf(out, sizeof out, "%s/bad", work);
    gd_sweep_outcome o;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_sweep_run_all(&list, 1, out, NULL, NULL, &o, &err), GD_ERR_INPUT);
    unsetenv("GD_BATCH_LANES");
    assert_string_equal(err.message, "GD_BATCH_LANES=3: not 0, 1, 2, 4 or 8: nothing solved");
    assert_int_equal(o.failed, 3);
    assert_int_equal(o.points, 0);
    struct stat st;
    assert_int_not_equal(stat(out, &st), 0);     /* nothing written */
    gd_case_list_fini(&list);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pool_same_points),
        cmocka_unit_test(test_pool_failure_alone),
        cmocka_unit_test(test_files_same_bytes),
        cmocka_unit_test(test_bad_lanes),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
