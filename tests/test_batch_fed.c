/* test_batch_fed.c — the fed batched RK4 (gd_solve_batch_fed,
 * geardyn/solve.h) with chains of cases, each case of a chain started from
 * the state (q, q') of the last row of the case before it, as a sweep
 * direction continues point to point (README, Speed, Batched RK4): the
 * feed can hand out a chain's next case only after done told it the last
 * one finished. Four chains of 4, 3, 2 and 1 cases (different speeds so
 * different steps, strides and lengths; one with a transmission-error
 * excitation, one rattling onto the back flank from rest with a small
 * torque and a larger transmission error) are solved fed
 * at every lane width and against the same chains solved one case after
 * the other by gd_solve_stream: every row (index, time, the eleven
 * signals, te_m, the six velocities) and every case's contact must be the
 * scalar path's bit for bit. Also: done comes once per case, before that
 * chain's next case is asked for; a feed that has nothing ends the call
 * at once; an unsupported case (the adaptive method) fails alone with
 * GD_ERR_INPUT while the others finish; a bad lane width is refused before
 * the feed is asked anything.
 */
#include "gd_test.h"

#include <stdlib.h>
#include <string.h>

#include "paper_case.h"

#include "geardyn/solve.h"

#define NCHAINS 4
#define MAXLINKS 4
#define ROW_DOUBLES (3 + GD_SIGNAL_COUNT + GD_DOF)   /* index, t, signals, te, velocity */

static const int links[NCHAINS] = {4, 3, 2, 1};

/* All rows of one case as doubles, and the state of its last row. */
typedef struct {
    double *rows;
    size_t n, cap;
    double last[GD_STATE_DIM];
} rows_buf;

static gd_status keep_row(const gd_row *row, void *ctx, gd_error *err)
{
    (void)err;
    rows_buf *b = ctx;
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
    for (int i = 0; i < GD_DOF; i++) {
        b->last[i] = row->signal[GD_SIG_Y_P + i];
        b->last[GD_DOF + i] = row->velocity[i];
    }
    b->n++;
    return GD_OK;
}

/* Link j of chain c: all short (0.02-0.04 s of the pair). */
static void make_link(int c, int j, gd_model *m)
{
    static const double rpm[NCHAINS][MAXLINKS] = {{300.0, 450.0, 600.0, 750.0},
                                                  {500.0, 400.0, 350.0},
                                                  {600.0, 900.0},
                                                  {650.0}};
    gd_case_spec s;
    paper_case(&s, c == 1 ? 10.0 : 18.0);
    snprintf(s.id, sizeof s.id, "chain%d-%d", c, j);
    s.pinion_speed_rpm = rpm[c][j];
    s.t_end_s = c == 2 ? 0.04 : 0.02 + 0.005 * j;
    s.t_steady_s = 0.5 * s.t_end_s;
    s.output_stride = c == 3 ? 3 : 0;
    if (c == 1 || c == 2) {  /* a two-order transmission error */
        s.te_source = GD_TE_HARMONIC;
        s.te_orders = 2;
        s.te_amplitude_m[0] = c == 1 ? 20e-6 : 40e-6;
        s.te_amplitude_m[1] = c == 1 ? 6e-6 : 15e-6;
        s.te_phases = 2;
        s.te_phase_rad[0] = 0.4;
        s.te_phase_rad[1] = 1.3;
    }
    if (c == 2) {            /* rattle onto both flanks: a small torque from rest */
        s.pinion_torque_N_m = 2.0;
        s.start = GD_START_ZERO;
    }
    gd_error err = {0};
    const gd_status st = gd_model_resolve(&s, m, &err);
    if (st != GD_OK)
        print_error("chain %d link %d: %s\n", c, j, err.message);
    assert_int_equal(st, GD_OK);
    assert_true(gd_rk4_batch_supports(m));
}

static gd_model base[NCHAINS][MAXLINKS];
static rows_buf scalar[NCHAINS][MAXLINKS];
static gd_contact_time scalar_contact[NCHAINS][MAXLINKS];

/* The chains one case after the other on the scalar path. */
static int setup(void **state)
{
    (void)state;
    for (int c = 0; c < NCHAINS; c++)
        for (int j = 0; j < links[c]; j++) {
            make_link(c, j, &base[c][j]);
            gd_model m = base[c][j];
            if (j > 0)
                memcpy(m.initial_state, scalar[c][j - 1].last, sizeof m.initial_state);
            scalar[c][j] = (rows_buf){0};
            gd_solve_stats stats;
            gd_error err = {0};
            assert_int_equal(gd_solve_stream(&m, NULL, keep_row, &scalar[c][j], &stats, &err),
                             GD_OK);
            assert_int_equal(scalar[c][j].n, stats.layout.rows);
            assert_true(stats.contact.valid);
            scalar_contact[c][j] = stats.contact;
        }
    /* the chains continue: a link's start is not its own static state */
    assert_memory_not_equal(scalar[0][0].last, base[0][1].initial_state,
                            sizeof base[0][1].initial_state);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    for (int c = 0; c < NCHAINS; c++)
        for (int j = 0; j < links[c]; j++) {
            gd_model_fini(&base[c][j]);
            free(scalar[c][j].rows);
        }
    return 0;
}

/* The feed: a chain's next link only once its last one is done. */
typedef struct {
    int next_link;             /* links handed out */
    bool running;
    gd_model m;                /* the running link's model (base with the start) */
    gd_batch_case bc;          /* reused link after link */
    rows_buf got[MAXLINKS];
    int dones;
    gd_status status[MAXLINKS];
} chain;

typedef struct {
    chain ch[NCHAINS];
    int asked, nulls;
    int fail_chain;            /* this chain's link 1 made adaptive (-1: none) */
} feed_state;

static gd_batch_case *feed_next(void *ctx)
{
    feed_state *f = ctx;
    f->asked++;
    for (int c = 0; c < NCHAINS; c++) {
        chain *ch = &f->ch[c];
        if (ch->running || ch->next_link == links[c])
            continue;
        const int j = ch->next_link++;
        ch->m = base[c][j];
        if (j > 0)
            memcpy(ch->m.initial_state, ch->got[j - 1].last, sizeof ch->m.initial_state);
        if (c == f->fail_chain && j == 1)
            ch->m.method = GD_METHOD_ADAPTIVE;
        ch->got[j] = (rows_buf){0};
        ch->bc = (gd_batch_case){.model = &ch->m, .sink = keep_row, .ctx = &ch->got[j]};
        ch->running = true;
        return &ch->bc;
    }
    f->nulls++;
    return NULL;
}

static void feed_done(gd_batch_case *bc, void *ctx)
{
    feed_state *f = ctx;
    for (int c = 0; c < NCHAINS; c++) {
        chain *ch = &f->ch[c];
        if (bc != &ch->bc)
            continue;
        assert_true(ch->running);
        ch->running = false;
        ch->status[ch->next_link - 1] = bc->status;
        ch->dones++;
        if (bc->status != GD_OK) {
            ch->next_link = links[c];            /* a failed chain stops */
            return;
        }
        const int j = ch->next_link - 1;
        assert_int_equal(bc->stats.steps, base[c][j].n_steps);
        assert_int_equal(bc->stats.contact.valid, scalar_contact[c][j].valid);
        assert_memory_equal(&bc->stats.contact.t_begin_s, &scalar_contact[c][j].t_begin_s,
                            sizeof(double));
        assert_memory_equal(&bc->stats.contact.window_s, &scalar_contact[c][j].window_s,
                            sizeof(double));
        assert_memory_equal(&bc->stats.contact.gap_s, &scalar_contact[c][j].gap_s,
                            sizeof(double));
        assert_memory_equal(&bc->stats.contact.back_s, &scalar_contact[c][j].back_s,
                            sizeof(double));
        assert_int_equal(bc->stats.contact.drive_impacts, scalar_contact[c][j].drive_impacts);
        assert_int_equal(bc->stats.contact.back_impacts, scalar_contact[c][j].back_impacts);
        return;
    }
    fail_msg("done for a case the feed did not hand out");
}

static void free_feed(feed_state *f)
{
    for (int c = 0; c < NCHAINS; c++)
        for (int j = 0; j < MAXLINKS; j++)
            free(f->ch[c].got[j].rows);
}

static void test_chains_every_width_same_bits(void **state)
{
    (void)state;
    const int widths[] = {1, 2, 4, 8, 0};
    for (size_t w = 0; w < sizeof widths / sizeof widths[0]; w++) {
        feed_state f;
        memset(&f, 0, sizeof f);
        f.fail_chain = -1;
        const gd_batch_feed feed = {feed_next, feed_done, &f};
        gd_error err = {0};
        assert_int_equal(gd_solve_batch_fed(&feed, widths[w], &err), GD_OK);
        int rattled = 0;
        for (int c = 0; c < NCHAINS; c++) {
            assert_int_equal(f.ch[c].dones, links[c]);
            assert_false(f.ch[c].running);
            for (int j = 0; j < links[c]; j++) {
                assert_int_equal(f.ch[c].status[j], GD_OK);
                const rows_buf *a = &f.ch[c].got[j], *b = &scalar[c][j];
                assert_int_equal(a->n, b->n);
                assert_true(memcmp(a->rows, b->rows, a->n * ROW_DOUBLES * sizeof(double)) == 0);
                rattled += scalar_contact[c][j].back_impacts > 0;
            }
        }
        /* the rattling chain reaches the back flank, so the selects are tried */
        assert_true(rattled > 0);
        /* a NULL at least once with more lanes than idle chains, and at the end */
        assert_true(f.nulls >= 1);
        free_feed(&f);
    }
}

/* A feed with nothing: the call returns at once, done never called. */
static gd_batch_case *empty_next(void *ctx)
{
    (*(int *)ctx)++;
    return NULL;
}

static void never_done(gd_batch_case *c, void *ctx)
{
    (void)c;
    (void)ctx;
    fail_msg("done without a case");
}

static void test_empty_feed_and_bad_width(void **state)
{
    (void)state;
    int asked = 0;
    const gd_batch_feed feed = {empty_next, never_done, &asked};
    gd_error err = {0};
    assert_int_equal(gd_solve_batch_fed(&feed, 4, &err), GD_OK);
    assert_int_equal(asked, 4);                 /* once per lane */
    asked = 0;
    assert_int_equal(gd_solve_batch_fed(&feed, 3, &err), GD_ERR_INPUT);
    assert_string_equal(err.message, "batched RK4: 3 lanes (1, 2, 4 or 8)");
    assert_int_equal(asked, 0);
}

/* Chain 0's second link is made adaptive: it fails alone with GD_ERR_INPUT
 * (its chain stops there), the other chains give the scalar bits. */
static void test_unsupported_fails_alone(void **state)
{
    (void)state;
    feed_state f;
    memset(&f, 0, sizeof f);
    f.fail_chain = 0;
    const gd_batch_feed feed = {feed_next, feed_done, &f};
    gd_error err = {0};
    assert_int_equal(gd_solve_batch_fed(&feed, 4, &err), GD_OK);
    assert_int_equal(f.ch[0].dones, 2);
    assert_int_equal(f.ch[0].status[0], GD_OK);
    assert_int_equal(f.ch[0].status[1], GD_ERR_INPUT);
    assert_string_equal(f.ch[0].bc.err.message,
                        "batched RK4: case 'chain0-1' needs the scalar path");
    assert_int_equal(f.ch[0].got[1].n, 0);      /* no row reached its sink */
    for (int c = 1; c < NCHAINS; c++)
        for (int j = 0; j < links[c]; j++) {
            assert_int_equal(f.ch[c].status[j], GD_OK);
            assert_int_equal(f.ch[c].got[j].n, scalar[c][j].n);
            assert_true(memcmp(f.ch[c].got[j].rows, scalar[c][j].rows,
                               scalar[c][j].n * ROW_DOUBLES * sizeof(double)) == 0);
        }
    free_feed(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chains_every_width_same_bits),
        cmocka_unit_test(test_empty_feed_and_bad_width),
        cmocka_unit_test(test_unsupported_fails_alone),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
