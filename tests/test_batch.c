/* test_batch.c — the batched RK4 (gd_solve_batch, gd_rk4_batch.c) against
 * the scalar hot path (gd_solve_stream): eleven cases that differ in helix
 * angle, speed (so step and steps per mesh period), torque, backlash,
 * damping in the backlash, start (static or from rest), stride and length,
 * four of them with a transmission-error excitation and/or a fluctuating
 * torque (one whose period is a whole number of steps, one whose period is
 * not), rattling onto both flanks; solved together at every lane width (1,
 * 2, 4, 8) and in two orders. Every row (time, the eleven signals, te_m,
 * the six velocities) and the steady window's contact (time shares and
 * impact counts) must be the scalar path's bit for bit, which is stronger
 * than the 1e-12 relative agreement asked of it.
 * Also: a sink that fails or a case that diverges stops that case alone
 * with the scalar path's status and message, the others unchanged; the
 * predicate refuses the adaptive method and a step that is not T_m / N,
 * and takes the excited cases; bad lane widths and unsupported cases are
 * refused before anything runs.
 */
#define _GNU_SOURCE /* mkdtemp */
#include "gd_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "paper_case.h"

#include "geardyn/solve.h"
#include "geardyn/study.h"

#define NCASES 11
#define ROW_DOUBLES (3 + GD_SIGNAL_COUNT + GD_DOF)   /* index, t, signals, te, velocity */

/* All rows of one case, as doubles (the index as a double too). */
typedef struct {
    double *rows;
    size_t n, cap;
    size_t fail_at;            /* the sink fails at this row index (SIZE_MAX: never) */
} rows_buf;

static gd_status keep_row(const gd_row *row, void *ctx, gd_error *err)
{
    rows_buf *b = ctx;
    if (row->index == b->fail_at)
        return gd_error_set(err, GD_ERR_IO, "test sink: refused row %zu", row->index);
    assert_int_equal(row->index, b->n);             /* in row order, none skipped */
    if (b->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 256;
        b->rows = realloc(b->rows, b->cap * ROW_DOUBLES * sizeof(double));
        assert_non_null(b->rows);
    }
    double *r = b->rows + b->n * ROW_DOUBLES;
    r[0] = (double)row->index;
    r[1] = row->t_s;
    memcpy(r + 2, row->signal, sizeof row->signal);
    r[2 + GD_SIGNAL_COUNT] = row->te_m;
    memcpy(r + 3 + GD_SIGNAL_COUNT, row->velocity, GD_DOF * sizeof(double));
    b->n++;
    return GD_OK;
}

/* Case i of the set: all different, short (0.03-0.09 s). Cases 7-10 are
 * excited: 7 a two-order TE from rest with a small torque (rattle onto both
 * flanks), 8 a torque fluctuation of order 2 (14 N steps a period: the
 * torque table), 9 a TE and a torque fluctuation of order 1.3 (not a whole
 * number of steps: T_p evaluated at every stage), 10 a TE and an order-4
 * fluctuation from rest, without damping in the backlash. */
static void make_case(int i, gd_model *m)
{
    static const double beta[NCASES] = {10.0, 18.0, 25.0, 18.0, 10.0, 25.0, 18.0,
                                         18.0, 10.0, 25.0, 18.0};
    static const double rpm[NCASES] = {300.0, 450.0, 300.0, 1200.0, 700.0, 300.0, 300.0,
                                        600.0, 450.0, 300.0, 900.0};
    static const double torque[NCASES] = {100.0, 60.0, 150.0, 20.0, 5.0, 100.0, 100.0,
                                           2.0, 10.0, 60.0, 5.0};
    static const double backlash[NCASES] = {100e-6, 60e-6, 100e-6, 200e-6, 100e-6, 0.0, 100e-6,
                                             60e-6, 100e-6, 100e-6, 80e-6};
    static const double t_end[NCASES] = {0.05, 0.03, 0.09, 0.04, 0.06, 0.03, 0.05,
                                          0.06, 0.05, 0.04, 0.05};
    static const int stride[NCASES] = {0, 7, 1, 0, 3, 0, 64, 0, 5, 0, 2};
    static const double te_um[NCASES][2] = {[7] = {40.0, 15.0}, [9] = {8.0, 0.0},
                                            [10] = {30.0, 5.0}};
    static const double fluct[NCASES] = {[8] = 12.0, [9] = 30.0, [10] = 4.0};
    static const double order[NCASES] = {[8] = 2.0, [9] = 1.3, [10] = 4.0};
    gd_case_spec s;
    paper_case(&s, beta[i]);
    snprintf(s.id, sizeof s.id, "batch%d", i);
    s.pinion_speed_rpm = rpm[i];
    s.pinion_torque_N_m = torque[i];
    s.backlash_m = backlash[i];
    s.t_end_s = t_end[i];
    s.t_steady_s = 0.5 * t_end[i];
    s.output_stride = stride[i];
    s.damping_in_backlash = i != 4 && i != 10;   /* two cases with c = 0 in the gap */
    s.start = i == 4 || i == 1 || i == 7 || i == 10 ? GD_START_ZERO : GD_START_STATIC;
    if (te_um[i][0] > 0.0) {
        s.te_source = GD_TE_HARMONIC;
        s.te_orders = te_um[i][1] > 0.0 ? 2 : 1;
        s.te_amplitude_m[0] = te_um[i][0] * 1e-6;
        s.te_amplitude_m[1] = te_um[i][1] * 1e-6;
        s.te_phases = s.te_orders;
        s.te_phase_rad[0] = 0.3;
        s.te_phase_rad[1] = 1.1;
    }
    if (fluct[i] > 0.0) {
        s.torque_fluctuation_N_m = fluct[i];
        s.torque_order = order[i];
    }
    gd_error err = {0};
    const gd_status st = gd_model_resolve(&s, m, &err);
    if (st != GD_OK)
        print_error("case %d: %s\n", i, err.message);
    assert_int_equal(st, GD_OK);
    assert_true(gd_rk4_batch_supports(m));
}

static void scalar_rows(const gd_model *m, rows_buf *out, gd_contact_time *contact)
{
    *out = (rows_buf){.fail_at = SIZE_MAX};
    gd_solve_stats stats;
    gd_error err = {0};
    assert_int_equal(gd_solve_stream(m, NULL, keep_row, out, &stats, &err), GD_OK);
    assert_int_equal(out->n, stats.layout.rows);
    assert_true(stats.contact.valid);
    *contact = stats.contact;
}

/* The contact of a batched case is the scalar path's to the bit. */
static void assert_same_contact(const gd_contact_time *a, const gd_contact_time *b)
{
    assert_int_equal(a->valid, b->valid);
    assert_memory_equal(&a->t_begin_s, &b->t_begin_s, sizeof a->t_begin_s);
    assert_memory_equal(&a->window_s, &b->window_s, sizeof a->window_s);
    assert_memory_equal(&a->gap_s, &b->gap_s, sizeof a->gap_s);
    assert_memory_equal(&a->back_s, &b->back_s, sizeof a->back_s);
    assert_int_equal(a->drive_impacts, b->drive_impacts);
    assert_int_equal(a->back_impacts, b->back_impacts);
}

static void assert_same_rows(const rows_buf *a, const rows_buf *b)
{
    assert_int_equal(a->n, b->n);
    assert_true(memcmp(a->rows, b->rows, a->n * ROW_DOUBLES * sizeof(double)) == 0);
}

static gd_model models[NCASES];
static rows_buf scalar[NCASES];
static gd_contact_time scalar_contact[NCASES];

static int setup(void **state)
{
    (void)state;
    for (int i = 0; i < NCASES; i++) {
        make_case(i, &models[i]);
        scalar_rows(&models[i], &scalar[i], &scalar_contact[i]);
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    for (int i = 0; i < NCASES; i++) {
        gd_model_fini(&models[i]);
        free(scalar[i].rows);
    }
    return 0;
}

/* The set batched in the order `order` with `lanes` lanes; the rows of
 * each case compared with the scalar path's. */
static void check_batch(int lanes, const int order[NCASES])
{
    gd_batch_case cases[NCASES];
    rows_buf got[NCASES];
    for (int j = 0; j < NCASES; j++) {
        got[j] = (rows_buf){.fail_at = SIZE_MAX};
        cases[j] = (gd_batch_case){.model = &models[order[j]], .sink = keep_row,
                                   .ctx = &got[j]};
    }
    gd_error err = {0};
    assert_int_equal(gd_solve_batch(cases, NCASES, lanes, &err), GD_OK);
    for (int j = 0; j < NCASES; j++) {
        const gd_model *m = &models[order[j]];
        assert_int_equal(cases[j].status, GD_OK);
        assert_int_equal(cases[j].stats.layout.rows, m->n_steps / (size_t)m->output_stride + 1);
        assert_int_equal(cases[j].stats.steps, m->n_steps);
        assert_int_equal(cases[j].stats.rhs_calls, 4 * m->n_steps);
        assert_same_rows(&got[j], &scalar[order[j]]);
        assert_same_contact(&cases[j].stats.contact, &scalar_contact[order[j]]);
        free(got[j].rows);
    }
}

static void test_every_width_same_bits(void **state)
{
    (void)state;
    static const int forward[NCASES] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    static const int backward[NCASES] = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0};
    const int widths[] = {1, 2, 4, 8, 0};
    for (size_t w = 0; w < sizeof widths / sizeof widths[0]; w++) {
        check_batch(widths[w], forward);
        check_batch(widths[w], backward);
    }
}

/* The set contains what it should: a rattling case (rows in the gap) and
 * one that stays in contact, so both sides of the selects are used; impacts
 * on both flanks; both kinds of fluctuating torque. */
static void test_cases_cover_the_dead_zone(void **state)
{
    (void)state;
    size_t gap = 0, contact = 0;
    for (int i = 0; i < NCASES; i++)
        for (size_t r = 0; r < scalar[i].n; r++) {
            const double delta = scalar[i].rows[r * ROW_DOUBLES + 2 + GD_SIG_DELTA];
            if (fabs(delta) <= models[i].backlash_half_m)
                gap++;
            else
                contact++;
        }
    assert_true(gap > 100);
    assert_true(contact > 1000);
    /* Rattle onto both flanks in the excited cases from rest (case 7: 11
     * drive and 16 back impacts, case 10: 16 and 15 when this was
     * written), so the impact counts and the back-flank share are summed
     * through both sides of their selects. */
    for (int i = 7; i <= 10; i += 3) {
        assert_true(scalar_contact[i].drive_impacts >= 5);
        assert_true(scalar_contact[i].back_impacts >= 5);
        assert_true(scalar_contact[i].back_s > 0.1 * scalar_contact[i].window_s);
    }
    /* Case 8's torque period is a whole number of steps (the torque
     * table), case 9's is not (T_p evaluated at every stage, mode 2). */
    const double p8 = models[8].torque_period_s / models[8].dt_s;
    const double p9 = models[9].torque_period_s / models[9].dt_s;
    assert_true(fabs(p8 - nearbyint(p8)) < 1e-9 * p8);
    assert_true(fabs(p9 - nearbyint(p9)) > 0.1);
    for (int i = 7; i < NCASES; i++)
        assert_true(gd_model_has_excitation(&models[i]) || models[i].torque_fluctuation_N_m > 0.0);
}

/* Case 2 refuses its row 40 and case 5 diverges (negative mesh damping):
 * each fails as the scalar path fails; the others are unchanged. */
static void test_failures_stop_one_lane(void **state)
{
    (void)state;
    gd_model bad = models[5];
    bad.c_m_N_s_per_m = -10.0 * models[5].c_m_N_s_per_m;
    gd_error serr = {0};
    rows_buf sref = {.fail_at = SIZE_MAX};
    gd_solve_stats sst;
    const gd_status sstatus = gd_solve_stream(&bad, NULL, keep_row, &sref, &sst, &serr);
    assert_int_equal(sstatus, GD_ERR_DIVERGED);

    gd_batch_case cases[NCASES];
    rows_buf got[NCASES];
    for (int j = 0; j < NCASES; j++) {
        got[j] = (rows_buf){.fail_at = j == 2 ? 40 : SIZE_MAX};
        cases[j] = (gd_batch_case){.model = j == 5 ? &bad : &models[j], .sink = keep_row,
                                   .ctx = &got[j]};
    }
    gd_error err = {0};
    assert_int_equal(gd_solve_batch(cases, NCASES, 4, &err), GD_OK);
    for (int j = 0; j < NCASES; j++) {
        if (j == 2) {
            assert_int_equal(cases[j].status, GD_ERR_IO);
            assert_string_equal(cases[j].err.message, "test sink: refused row 40");
            assert_int_equal(got[j].n, 40);
            assert_true(memcmp(got[j].rows, scalar[2].rows,
                               40 * ROW_DOUBLES * sizeof(double)) == 0);
        } else if (j == 5) {
            assert_int_equal(cases[j].status, GD_ERR_DIVERGED);
            assert_string_equal(cases[j].err.message, serr.message);
            assert_same_rows(&got[j], &sref);
        } else {
            assert_int_equal(cases[j].status, GD_OK);
            assert_same_rows(&got[j], &scalar[j]);
        }
        free(got[j].rows);
    }
    free(sref.rows);
}

static void test_refusals(void **state)
{
    (void)state;
    gd_model m = models[0];
    m.method = GD_METHOD_ADAPTIVE;
    assert_false(gd_rk4_batch_supports(&m));
    m = models[0];
    m.dt_s *= 1.0 + 1e-6;                      /* no stage table */
    assert_false(gd_rk4_batch_supports(&m));
    assert_false(gd_rk4_batch_supports(NULL));

    rows_buf b = {.fail_at = SIZE_MAX};
    gd_batch_case c[2] = {{.model = &models[0], .sink = keep_row, .ctx = &b},
                          {.model = &m, .sink = keep_row, .ctx = &b}};
    gd_error err = {0};
    assert_int_equal(gd_solve_batch(c, 2, 4, &err), GD_ERR_INPUT);
    assert_string_equal(err.message, "batched RK4: case 1 ('batch0') needs the scalar path");
    assert_int_equal(b.n, 0);                  /* nothing ran */
    gd_error_init(&err);
    assert_int_equal(gd_solve_batch(c, 1, 3, &err), GD_ERR_INPUT);
    assert_string_equal(err.message, "batched RK4: 3 lanes (1, 2, 4 or 8)");
    assert_int_equal(b.n, 0);
    gd_error_init(&err);
    assert_int_equal(gd_solve_batch(NULL, 0, 4, &err), GD_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_width_same_bits),
        cmocka_unit_test(test_cases_cover_the_dead_zone),
        cmocka_unit_test(test_failures_stop_one_lane),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
