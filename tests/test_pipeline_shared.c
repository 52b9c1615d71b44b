/* test_pipeline_shared.c — the shared list of a run's cases
 * (gd_pipeline_shared.h):
 * - the stealing rule on shares made by hand: no steal from a thread that
 *   takes its next case within GD_PIPELINE_STEAL_AHEAD of its round (equal
 *   cores at their last cases), a steal from one further behind, the
 *   furthest of two, a finish counted for each case in flight, none from a
 *   thread between rounds or without untaken cases, a thread never started
 *   only by an idle thief, the thief's times for a thread that has
 *   finished no case;
 * - the shares' bounds (whole rounds of the lanes beyond a round a thread,
 *   the short round the last thread's; even shares up to it; every count
 *   covered once in order) and the rule that hands a finish over (only
 *   with untaken cases of its own, to a thread with fewer rounds left);
 * - seven short cases of the paper's pair (four helix angles, a TE, a
 *   diverging one, one on the adaptive method, which the lanes do not
 *   take) run on 1, 2 and 3 threads of four lanes and of two (shares of
 *   whole rounds, finishes handed over): every file of every case the bytes
 *   gd_pipeline_run_case_ex writes for it alone, the statuses and messages
 *   the same, done() called once a case in case order.
 */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_pipeline_shared.h"
#include "paper_case.h"

/* A share with `untaken` cases left and lanes that took their cases at
 * began[0..in_flight-1], its last case solved in solve_s and finished in
 * finish_s. */
static gd_pipeline_share share(size_t untaken, int in_flight, const double *began,
                               double solve_s, double finish_s)
{
    gd_pipeline_share s = {.next = 0, .end = untaken, .solve_s = solve_s, .finish_s = finish_s};
    for (int l = 0; l < in_flight; l++) {
        s.busy[l] = true;
        s.began_s[l] = began[l];
    }
    return s;
}

static void test_steal_rule(void **state)
{
    (void)state;
    /* A case solves in 0.6 s and finishes in 0.1 s: a round of four lanes
     * is 0.6 + 4 x 0.1 = 1.0 s. */
    const double now = 10.0, in_sync[4] = {9.02, 9.02, 9.02, 9.02};
    const double two_now[2] = {10.0, 10.0};
    /* Equal cores: the thief (0) has just taken its last two cases at 10.0;
     * the victim's four lanes took theirs 0.02 s later in the round before,
     * so it takes its next at 10.02. */
    gd_pipeline_share s[3];
    s[0] = share(0, 2, two_now, 0.6, 0.1);
    s[1] = share(2, 4, in_sync, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), -1);
    /* The victim a third of a round behind: its next take at 10.33. */
    const double behind[4] = {9.33, 9.33, 9.33, 9.33};
    s[1] = share(2, 4, behind, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), 1);
    /* ... but not when one of its lanes took its case earlier. */
    const double mixed[4] = {9.33, 9.1, 9.33, 9.33};
    s[1] = share(2, 4, mixed, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), -1);
    /* Each case in flight is finished before the lanes take again: one lane
     * busy since 9.35 takes at 10.05, four at 10.35. */
    const double late[4] = {9.35, 9.35, 9.35, 9.35};
    s[1] = share(2, 1, late, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), -1);
    s[1] = share(2, 4, late, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), 1);
    /* Nothing untaken: nothing to steal, however far behind. */
    s[1] = share(0, 4, behind, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), -1);
    /* Of two behind, the one that takes last (2: at 10.6). */
    const double further[4] = {9.6, 9.6, 9.6, 9.6};
    s[1] = share(3, 4, behind, 0.6, 0.1);
    s[2] = share(1, 4, further, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 3, 0, now), 2);
    /* A victim between rounds (no lane busy, a case done): about to take
     * its own untaken cases, so not stolen from. */
    s[1] = share(2, 0, NULL, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), -1);
    /* A thread that never started: only a thief with no lane busy takes
     * from it. */
    s[1] = share(5, 0, NULL, 0.0, 0.0);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), -1);
    s[0] = share(0, 0, NULL, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), 1);
    /* A victim that has finished no case yet is judged by the thief's
     * times: a round of 0.3 + 4 x 0.05 s puts its take at 9.83, one of
     * 1.0 s at 10.33. */
    s[1] = share(2, 4, behind, 0.0, 0.0);
    s[0] = share(0, 2, two_now, 0.3, 0.05);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), -1);
    s[0] = share(0, 2, two_now, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 2, 0, now), 1);
    /* The thief is never its own victim. */
    s[0] = share(3, 4, behind, 0.6, 0.1);
    assert_int_equal(gd_pipeline_steal_from(s, 1, 0, now), -1);
}

/* share w's bounds as [lo, hi). */
static void assert_share(size_t n, int jobs, int lanes, int w, size_t lo, size_t hi)
{
    size_t a = 99, b = 99;
    gd_pipeline_share_bounds(n, jobs, lanes, w, &a, &b);
    assert_int_equal(a, lo);
    assert_int_equal(b, hi);
}

static void test_share_bounds(void **state)
{
    (void)state;
    /* Twenty cases on two threads of four lanes: five rounds, 3 + 2. */
    assert_share(20, 2, 4, 0, 0, 12);
    assert_share(20, 2, 4, 1, 12, 20);
    /* Eighteen: the short round (two cases) is the last thread's. */
    assert_share(18, 2, 4, 0, 0, 12);
    assert_share(18, 2, 4, 1, 12, 18);
    /* Twenty-two: six rounds, 3 + 3, the last short. */
    assert_share(22, 2, 4, 0, 0, 12);
    assert_share(22, 2, 4, 1, 12, 22);
    /* Thirty on three threads: eight rounds, 3 + 3 + 2. */
    assert_share(30, 3, 4, 0, 0, 12);
    assert_share(30, 3, 4, 1, 12, 24);
    assert_share(30, 3, 4, 2, 24, 30);
    /* Seven on two threads of two lanes: four rounds, 2 + 2, the last
     * short; on three: 2 + 1 + 1. */
    assert_share(7, 2, 2, 0, 0, 4);
    assert_share(7, 2, 2, 1, 4, 7);
    assert_share(7, 3, 2, 0, 0, 4);
    assert_share(7, 3, 2, 1, 4, 6);
    assert_share(7, 3, 2, 2, 6, 7);
    /* At most a round a thread: even shares, as before. */
    assert_share(8, 2, 4, 0, 0, 4);
    assert_share(8, 2, 4, 1, 4, 8);
    assert_share(7, 2, 4, 0, 0, 3);
    assert_share(7, 2, 4, 1, 3, 7);
    assert_share(1, 2, 4, 0, 0, 0);
    assert_share(1, 2, 4, 1, 0, 1);
    assert_share(0, 2, 4, 1, 0, 0);
    /* One thread: everything. */
    assert_share(20, 1, 4, 0, 0, 20);
    /* The shares cover the cases once, in order, for every count. */
    for (int jobs = 1; jobs <= 5; jobs++)
        for (int lanes = 1; lanes <= 8; lanes *= 2)
            for (size_t n = 0; n <= 60; n++) {
                size_t at = 0;
                for (int w = 0; w < jobs; w++) {
                    size_t lo, hi;
                    gd_pipeline_share_bounds(n, jobs, lanes, w, &lo, &hi);
                    assert_int_equal(lo, at);
                    assert_true(hi >= lo);
                    at = hi;
                }
                assert_int_equal(at, n);
            }
}

static void test_defer_rule(void **state)
{
    (void)state;
    const double t[4] = {1.0, 1.0, 1.0, 1.0};
    gd_pipeline_share s[3];
    /* 12 + 8 after the first round: the first thread has 8 untaken and 4
     * in flight (three rounds), the second 4 and 4 (two): the first hands
     * its finishes over, the second does its own. */
    s[0] = share(8, 4, t, 0.6, 0.1);
    s[1] = share(4, 4, t, 0.6, 0.1);
    assert_true(gd_pipeline_defer_finish(s, 2, 0, 4));
    assert_false(gd_pipeline_defer_finish(s, 2, 1, 4));
    /* Its lanes refilling one by one: 8 + 3, then 7 + 4 are still three
     * rounds. */
    s[0] = share(8, 3, t, 0.6, 0.1);
    assert_true(gd_pipeline_defer_finish(s, 2, 0, 4));
    s[0] = share(7, 4, t, 0.6, 0.1);
    assert_true(gd_pipeline_defer_finish(s, 2, 0, 4));
    /* Even shares (10 + 10, then one lane ahead): the same rounds left, so
     * each thread finishes its own cases. */
    s[0] = share(6, 4, t, 0.6, 0.1);
    s[1] = share(6, 4, t, 0.6, 0.1);
    assert_false(gd_pipeline_defer_finish(s, 2, 0, 4));
    s[1] = share(6, 3, t, 0.6, 0.1);
    assert_false(gd_pipeline_defer_finish(s, 2, 0, 4));
    assert_false(gd_pipeline_defer_finish(s, 2, 1, 4));
    /* Nothing untaken of its own: its lanes will not refill, so it
     * finishes its cases (a helper waiting takes them, feed_done). */
    s[0] = share(0, 4, t, 0.6, 0.1);
    s[1] = share(0, 0, NULL, 0.6, 0.1);
    assert_false(gd_pipeline_defer_finish(s, 2, 0, 4));
    /* A thread done solving, against one with a round to go. */
    s[0] = share(4, 4, t, 0.6, 0.1);
    assert_true(gd_pipeline_defer_finish(s, 2, 0, 4));
    /* Of three threads, one with fewer rounds left is enough. */
    s[0] = share(8, 4, t, 0.6, 0.1);
    s[1] = share(8, 4, t, 0.6, 0.1);
    s[2] = share(2, 4, t, 0.6, 0.1);
    assert_true(gd_pipeline_defer_finish(s, 3, 0, 4));
    assert_false(gd_pipeline_defer_finish(s, 2, 0, 4));
    /* One thread: nobody to hand over to. */
    assert_false(gd_pipeline_defer_finish(s, 1, 0, 4));
}

#define NCASES 7

typedef struct {
    size_t calls, next;
    bool in_order;
} done_log;

static void log_done(size_t i, void *ctx)
{
    done_log *d = ctx;
    d->in_order = d->in_order && i == d->next;
    d->next = i + 1;
    d->calls++;
}

static void test_shared_same_bytes(void **state)
{
    (void)state;
    static const double beta[NCASES] = {10.0, 18.0, 25.0, 18.0, 14.0, 18.0, 18.0};
    static const char *const ids[NCASES] = {"b10", "b18", "b25", "te", "b14", "bad", "adapt"};
    gd_model m[NCASES];
    gd_error e = {0};
    for (int i = 0; i < NCASES; i++) {
        gd_case_spec s;
        paper_case(&s, beta[i]);
        snprintf(s.id, sizeof s.id, "%s", ids[i]);
        s.t_end_s = 0.1;
        s.t_steady_s = 0.05;
        if (i == 3) {
            s.te_source = GD_TE_HARMONIC;
            s.te_orders = 1;
            s.te_amplitude_m[0] = 2e-6;
        }
        if (i == 6)
            s.method = GD_METHOD_ADAPTIVE;
        assert_int_equal(gd_model_resolve(&s, &m[i], &e), GD_OK);
    }
    m[5].c_m_N_s_per_m = -10.0 * m[5].c_m_N_s_per_m;   /* diverges, as in test_batch */
    assert_false(gd_rk4_batch_supports(&m[6]));
    char dir[] = "/tmp/gd_shared_XXXXXX";
    assert_non_null(mkdtemp(dir));
    const gd_model *mp[NCASES];
    for (int i = 0; i < NCASES; i++)
        mp[i] = &m[i];

    /* Each case alone: the reference bytes. */
    char ref[300];
    snprintf(ref, sizeof ref, "%s/alone", dir);
    gd_status st0[NCASES];
    gd_error err0[NCASES];
    gd_spectrum *ws[3] = {NULL, NULL, NULL};
    for (int i = 0; i < NCASES; i++) {
        gd_pipeline_timing t;
        gd_error_init(&err0[i]);
        st0[i] = gd_pipeline_run_case_ex(&m[i], ref, GD_WINDOW_RECT, &ws[0], NULL, NULL, &t,
                                         &err0[i]);
    }
    for (int run = 0; run < 6; run++) {
        /* Four lanes: at most a round a thread, even shares; two lanes:
         * shares of whole rounds on two and three threads, finishes
         * handed over (gd_pipeline_defer_finish). */
        const int jobs = 1 + run % 3, lanes = run < 3 ? 4 : 2;
        char out[300];
        snprintf(out, sizeof out, "%s/jobs%d_lanes%d", dir, jobs, lanes);
        gd_pipeline_timing t[NCASES];
        gd_pipeline_timing *tp[NCASES];
        gd_status st[NCASES];
        gd_error err[NCASES];
        gd_error *ep[NCASES];
        for (int i = 0; i < NCASES; i++) {
            tp[i] = &t[i];
            gd_error_init(&err[i]);
            ep[i] = &err[i];
        }
        done_log d = {0, 0, true};
        assert_int_equal(gd_pipeline_run_shared(mp, NCASES, jobs, lanes, out, GD_WINDOW_RECT, ws,
                                                tp, st, ep, log_done, &d, &e),
                         GD_OK);
        assert_int_equal(d.calls, NCASES);
        assert_true(d.in_order);
        for (int i = 0; i < NCASES; i++) {
            assert_int_equal(st[i], st0[i]);
            assert_string_equal(err[i].message, err0[i].message);
            if (st[i] == GD_OK)
                gd_test_assert_same_case_files(ref, out, ids[i]);
        }
        assert_int_equal(st[5], GD_ERR_DIVERGED);
        assert_int_equal(st[6], GD_OK);
        print_message("%d thread(s) of %d lanes: %d cases, the same bytes as each alone\n", jobs,
                      lanes, NCASES);
    }
    for (int w = 0; w < 3; w++)
        gd_spectrum_free(ws[w]);
    for (int i = 0; i < NCASES; i++)
        gd_model_fini(&m[i]);
    assert_int_equal(gd_test_remove_dir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_steal_rule),
        cmocka_unit_test(test_share_bounds),
        cmocka_unit_test(test_defer_rule),
        cmocka_unit_test(test_shared_same_bytes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
