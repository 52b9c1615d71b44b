/* test_bench_idle.c — the benchmark's test of a free machine
 * (bench/gd_bench_idle.c), on made-up /proc/stat lines and numbers:
 * - a "cpu" line sums to busy = user + nice + system + irq + softirq,
 *   steal apart, all = busy + idle + iowait + steal; a line with only the
 *   first four columns (old kernels) parses with the rest 0; "cpu0 ..."
 *   and text are refused (0, the counts zero);
 * - two runs of 0.5 s whose tree took 1.0 s of CPU while the machine's
 *   busy ticks grew by 1.12 s: the others took 0.12 s over 1.0 s wall =
 *   0.12 of a core, not quiet at 0.10, quiet at 0.15; steal 2 ticks of
 *   200 = 1 %; a reading that went backwards, or a file not read, makes
 *   the whole not quiet; a tree that read more CPU than the ticks (tick
 *   sampling) gives 0 cores, never a negative share;
 * - /proc/stat itself reads on Linux and its counts do not go backwards.
 */
#include "gd_test.h"

#include "gd_bench_idle.h"

static void test_parse(void **state)
{
    (void)state;
    gd_bench_ticks t;
    assert_int_equal(gd_bench_ticks_parse("cpu  100 20 30 400 50 6 7 8 9 10\n", &t), 1);
    assert_int_equal(t.busy, 100 + 20 + 30 + 6 + 7);
    assert_int_equal(t.steal, 8);
    assert_int_equal(t.all, 163 + 400 + 50 + 8);
    assert_int_equal(gd_bench_ticks_parse("cpu 1 2 3 4\n", &t), 1);
    assert_int_equal(t.busy, 6);
    assert_int_equal(t.steal, 0);
    assert_int_equal(t.all, 10);
    assert_int_equal(gd_bench_ticks_parse("cpu0 1 2 3 4 5 6 7 8\n", &t), 0);
    assert_int_equal(t.all, 0);
    assert_int_equal(gd_bench_ticks_parse("intr 5 6 7 8\n", &t), 0);
    assert_int_equal(gd_bench_ticks_parse("cpu 1 2\n", &t), 0);
}

static void test_others(void **state)
{
    (void)state;
    const double tick = 0.01;
    gd_bench_idle acc = {0};
    /* Run 1: 0.5 s wall on 2 CPUs = 100 ticks; busy +56, steal +1. */
    gd_bench_ticks a = {1000, 10, 5000}, b = {1056, 11, 5100};
    gd_bench_idle_add(&acc, 1, &a, 1, &b, tick, 0.5, 0.5);
    /* Run 2: the same again. */
    gd_bench_ticks c = {2000, 20, 9000}, d = {2056, 21, 9100};
    gd_bench_idle_add(&acc, 1, &c, 1, &d, tick, 0.5, 0.5);
    assert_int_equal(acc.runs, 2);
    gd_assert_abs(acc.wall_s, 1.0, 1e-12);
    gd_assert_abs(acc.busy_s, 1.12, 1e-12);
    gd_assert_abs(gd_bench_idle_others_cores(&acc), 0.12, 1e-12);
    gd_assert_abs(gd_bench_idle_steal_share(&acc), 0.01, 1e-12);
    assert_int_equal(gd_bench_idle_quiet(&acc, 0.10, 0.03), 0);
    assert_int_equal(gd_bench_idle_quiet(&acc, 0.15, 0.03), 1);
    assert_int_equal(gd_bench_idle_quiet(&acc, 0.15, 0.005), 0);

    /* A counter that went backwards: the runs are not judged. */
    gd_bench_idle bad = acc;
    gd_bench_idle_add(&bad, 1, &b, 1, &a, tick, 0.5, 0.5);
    assert_int_equal(bad.unreadable, 1);
    gd_assert_abs(bad.wall_s, 1.0, 1e-12);
    assert_int_equal(gd_bench_idle_quiet(&bad, 0.15, 0.03), 0);
    /* /proc/stat not read. */
    gd_bench_idle unread = acc;
    gd_bench_idle_add(&unread, 0, &a, 1, &b, tick, 0.5, 0.5);
    assert_int_equal(gd_bench_idle_quiet(&unread, 0.15, 0.03), 0);

    /* The tree read more than the ticks: 0, not negative. */
    gd_bench_idle low = {0};
    gd_bench_idle_add(&low, 1, &a, 1, &b, tick, 0.5, 0.60);
    gd_assert_abs(gd_bench_idle_others_cores(&low), 0.0, 0.0);
    assert_int_equal(gd_bench_idle_quiet(&low, 0.10, 0.03), 1);
    /* Nothing added: not quiet (nothing was measured). */
    const gd_bench_idle none = {0};
    assert_int_equal(gd_bench_idle_quiet(&none, 1.0, 1.0), 0);
    gd_assert_abs(gd_bench_idle_others_cores(&none), 0.0, 0.0);
}

static void test_proc_stat(void **state)
{
    (void)state;
    gd_bench_ticks a, b;
    assert_int_equal(gd_bench_ticks_read(&a), 1);
    assert_int_equal(gd_bench_ticks_read(&b), 1);
    assert_true(a.all > 0);
    assert_true(b.all >= a.all && b.busy >= a.busy && b.steal >= a.steal);
    assert_true(gd_bench_tick_seconds() > 0.0 && gd_bench_tick_seconds() <= 0.01);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_others),
        cmocka_unit_test(test_proc_stat),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
