/* gd_pipeline_shared.c — the shared list of cases of gd_pipeline_shared.h.
 *
 * Each thread runs one gd_solve_batch_fed whose feed takes the next case
 * of the thread's own share (begin: the case folder, params.json, the
 * open response.csv) and, when the share is empty, asks
 * gd_pipeline_steal_from; a case is finished (analysis, files, commit) in
 * the feed's done, on the thread that solved it, or handed to a thread
 * that has run out of cases (below). So a thread holds at most its lanes'
 * cases in flight (and the finishes it handed over, below), and each
 * case's files are those of
 * gd_pipeline_run_case_ex: the lanes give the scalar path's bits in any
 * lane of any thread, and a case's finish does not depend on the thread.
 *
 * The hand-off. At the end of a run one thread's lanes empty while
 * another's still hold cases, which cannot move; each of those then
 * finishes on its owner one after the other (about 8 ms a case of the
 * paper's pair for 1 s), while the first thread waits: perf sched showed
 * the main thread idle for 41 ms at the end of a 250 ms `run --jobs 2`.
 * So a thread whose batch is over helps: it waits for finishes, and a
 * lane's done hands its case's finish over when a helper is waiting and
 * not yet given one, and finishes it itself otherwise. While no finish is
 * handed over, the helper removes replaced folders queued for the reaper
 * (gd_casedir_reaper_help).
 *
 * Whole rounds. Shares of whole rounds of the lanes (20 cases on two
 * threads of four: 12 and 8, gd_pipeline_share_bounds) leave one thread a
 * round short; a lane's done of the other hands its finish over even with
 * no helper waiting yet (gd_pipeline_defer_finish), its lanes take their
 * next cases at once, and the first thread finishes those cases once its
 * own are solved. Traced on two vCPUs: the 12-case thread solved its three
 * rounds back to back while the other finished its 8 cases and then 8 of
 * the first's, and the run took 5 rounds of the lanes where even shares
 * of 10 took 6 (4 + 4 + 2 on each thread).
 */
#include "gd_pipeline_shared.h"

#include <assert.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>

#include "gd_casedir_reaper.h"
#include "gd_clock.h"
#include "gd_parallel.h"
#include "geardyn/solve.h"

static int busy_lanes(const gd_pipeline_share *s)
{
    int k = 0;
    for (int l = 0; l < GD_PIPELINE_SHARED_LANES; l++)
        k += s->busy[l];
    return k;
}

int gd_pipeline_steal_from(const gd_pipeline_share *shares, int count, int thief, double now_s)
{
    const gd_pipeline_share *t = &shares[thief];
    int best = -1;
    double best_ahead = 0.0;
    const int thief_busy = busy_lanes(t);
    for (int v = 0; v < count; v++) {
        const gd_pipeline_share *s = &shares[v];
        if (v == thief || s->next >= s->end)
            continue;
        const int in_flight = busy_lanes(s);
        if (in_flight == 0) {
            /* Between rounds (its lanes about to refill) unless it never
             * took a case: a thread not yet running, whose share the idle
             * thief starts from the end. */
            if (thief_busy == 0 && s->solve_s == 0.0 && best < 0)
                best = v;
            continue;
        }
        const bool own = s->solve_s > 0.0;
        const double solve = own ? s->solve_s : t->solve_s;
        const double finish = own ? s->finish_s : t->finish_s;
        if (!(solve > 0.0))
            continue;
        double first = INFINITY;
        for (int l = 0; l < GD_PIPELINE_SHARED_LANES; l++)
            if (s->busy[l] && s->began_s[l] < first)
                first = s->began_s[l];
        const double round = solve + in_flight * finish;
        const double ahead = first + round - now_s;
        if (ahead >= GD_PIPELINE_STEAL_AHEAD * round && ahead > best_ahead) {
            best = v;
            best_ahead = ahead;
        }
    }
    return best;
}

void gd_pipeline_share_bounds(size_t n, int jobs, int lanes, int w, size_t *lo, size_t *hi)
{
    assert(jobs >= 1 && lanes >= 1 && w >= 0 && w < jobs);
    const size_t J = (size_t)jobs, L = (size_t)lanes, W = (size_t)w;
    if (n <= J * L) {
        *lo = W * n / J;
        *hi = (W + 1) * n / J;
        return;
    }
    const size_t rounds = (n + L - 1) / L, base = rounds / J, extra = rounds % J;
    const size_t before = W * base + (W < extra ? W : extra);
    const size_t mine = base + (W < extra ? 1 : 0);
    *lo = before * L;                     /* < n: rounds before the last */
    *hi = (before + mine) * L < n ? (before + mine) * L : n;
}

/* The rounds of `lanes` a share has left to solve: its cases untaken and
 * in flight, a round begun counted whole. */
static size_t rounds_left(const gd_pipeline_share *s, int lanes)
{
    const size_t left = (s->end - s->next) + (size_t)busy_lanes(s);
    return (left + (size_t)lanes - 1) / (size_t)lanes;
}

bool gd_pipeline_defer_finish(const gd_pipeline_share *shares, int count, int own, int lanes)
{
    const gd_pipeline_share *o = &shares[own];
    if (o->next >= o->end)
        return false;
    const size_t mine = rounds_left(o, lanes);
    for (int v = 0; v < count; v++)
        if (v != own && rounds_left(&shares[v], lanes) < mine)
            return true;
    return false;
}

typedef struct {
    const gd_model *const *models;
    size_t n;
    int jobs, lanes;
    const char *out_dir;
    gd_window window;
    gd_spectrum **ws;
    gd_pipeline_timing *const *timing;
    gd_status *st;
    gd_error *const *err;
    gd_pipeline_done_fn done;
    void *ctx;
    pthread_mutex_t lock;
    gd_pipeline_share *shares;
    atomic_size_t untaken;      /* read without the lock: nothing to take */
    /* Counts the changes of any share (what gd_pipeline_steal_from reads),
     * under the lock; read without it (take). */
    atomic_ulong changes;
    bool *finished;
    size_t next_done;
    /* The hand-off, under the lock: finishes waiting for a helper (a ring
     * of jobs * lanes, more than can be in flight), the helpers waiting,
     * the threads still in their batches. */
    pthread_cond_t wake;
    struct handoff *ring;
    size_t ring_cap, ring_head, pending;
    size_t pending_bytes;   /* what the finishes waiting hold (held_bytes) */
    /* The workspaces made ahead (prewarm), under the lock: spare[w] is
     * worker w's until it takes it; taken[w] once it no longer may. */
    gd_spectrum **spare;
    bool *taken;
    int idle, solvers;
} shared_list;

/* A case's finish handed to a helper: what feed_done would pass. */
struct handoff {
    size_t i;
    gd_pipeline_case *pc;
    gd_status status;
    gd_solve_stats stats;
    size_t held_bytes;
};

/* One thread's feed: its lanes' cases in flight (which lanes hold one:
 * its share's busy[], written by this thread alone, under the lock). */
typedef struct {
    shared_list *s;
    int share, worker;
    /* changes when this thread's last steal was refused: the engine asks
     * for a case at every stored row of any lane while one is free, and a
     * refusal holds until a share changes (steal_from's "ahead" only
     * shrinks as time passes), so until then take asks nothing. A run of
     * `--jobs 2` asked 4 000 to 19 000 times so, each time under the lock. */
    unsigned long refused_at;
    bool refused;
    gd_batch_case bc[GD_PIPELINE_SHARED_LANES];
    gd_pipeline_case *pc[GD_PIPELINE_SHARED_LANES];
    size_t idx[GD_PIPELINE_SHARED_LANES];
} share_feed;

/* A share changed (under the lock). */
static void changed(shared_list *s)
{
    atomic_fetch_add_explicit(&s->changes, 1, memory_order_relaxed);
}

/* Case i is final: done() for every case in order up to the first not. */
static void mark_finished(shared_list *s, size_t i)
{
    s->finished[i] = true;
    while (s->next_done < s->n && s->finished[s->next_done]) {
        if (s->done != NULL)
            s->done(s->next_done, s->ctx);
        s->next_done++;
    }
}

/* Case i is final, under the lock. */
static void publish(shared_list *s, size_t i)
{
    pthread_mutex_lock(&s->lock);
    mark_finished(s, i);
    pthread_mutex_unlock(&s->lock);
}

/* Worker w's spectrum workspace for a finish: the one made ahead, when
 * the worker has none of its own and it is ready (else the finish makes
 * its own, as without one). */
static gd_spectrum **workspace(shared_list *s, int w)
{
    pthread_mutex_lock(&s->lock);
    if (!s->taken[w]) {
        s->taken[w] = true;
        if (s->ws[w] == NULL) {
            s->ws[w] = s->spare[w];
            s->spare[w] = NULL;
        }
    }
    pthread_mutex_unlock(&s->lock);
    return &s->ws[w];
}

/* The workspaces made ahead, one a worker, on a thread of their own while
 * the lanes solve their first cases. Why: a case's first finish in a
 * process planned its transform (FFTW_ESTIMATE for the paper's 8 960
 * samples: 6.5-7 ms the first time in a process, 0.02 ms after, FFTW
 * keeping what it planned) and computed the window tables (1.3 ms), on
 * the path of the run, and on two threads the second waited for the
 * planner's lock (gd_spectrum.c) the first held. Here the planning is
 * done on the other vCPU at --jobs 1 and beside the first round at
 * --jobs 2. The workspace is what the worker would have made (the same
 * length, plan and tables), so the bytes are the same. */
typedef struct {
    shared_list *s;
    size_t n;
} prewarm_job;

static void *prewarm(void *p)
{
    prewarm_job *j = p;
    shared_list *s = j->s;
    for (int w = 0; w < s->jobs; w++) {
        pthread_mutex_lock(&s->lock);
        const bool wanted = !s->taken[w];
        pthread_mutex_unlock(&s->lock);
        if (!wanted)
            continue;
        gd_spectrum *ws = gd_spectrum_alloc(j->n, NULL);
        if (ws != NULL && gd_spectrum_prepare(ws, j->n, NULL) != GD_OK) {
            gd_spectrum_free(ws);
            ws = NULL;
        }
        pthread_mutex_lock(&s->lock);
        if (!s->taken[w]) {
            s->spare[w] = ws;
            ws = NULL;
        }
        pthread_mutex_unlock(&s->lock);
        gd_spectrum_free(ws);   /* too late: the worker made its own */
    }
    return NULL;
}

/* Case i alone on the scalar path (gd_pipeline_run_case_ex), on this
 * thread's worker. */
static void run_alone(share_feed *f, size_t i)
{
    shared_list *s = f->s;
    s->st[i] = gd_pipeline_run_case_ex(s->models[i], s->out_dir, s->window,
                                       workspace(s, f->worker), NULL, NULL, s->timing[i],
                                       s->err[i]);
    publish(s, i);
}

/* The next case for this thread, taken under the lock: its own share's
 * next, or a steal; SIZE_MAX: none now. */
static size_t take(share_feed *f)
{
    shared_list *s = f->s;
    if (atomic_load_explicit(&s->untaken, memory_order_relaxed) == 0)
        return SIZE_MAX;
    if (f->refused && atomic_load_explicit(&s->changes, memory_order_relaxed) == f->refused_at)
        return SIZE_MAX;
    pthread_mutex_lock(&s->lock);
    gd_pipeline_share *own = &s->shares[f->share];
    size_t i = SIZE_MAX;
    f->refused = false;
    if (own->next < own->end) {
        i = own->next++;
    } else {
        const int v = gd_pipeline_steal_from(s->shares, s->jobs, f->share, gd_clock_seconds());
        if (v >= 0)
            i = --s->shares[v].end;
        f->refused = v < 0;
        f->refused_at = atomic_load_explicit(&s->changes, memory_order_relaxed);
    }
    if (i != SIZE_MAX) {
        atomic_fetch_sub_explicit(&s->untaken, 1, memory_order_relaxed);
        changed(s);
    }
    pthread_mutex_unlock(&s->lock);
    return i;
}

static gd_batch_case *feed_next(void *ctx)
{
    share_feed *f = ctx;
    shared_list *s = f->s;
    gd_pipeline_share *own = &s->shares[f->share];
    int lane = 0;
    while (lane < GD_PIPELINE_SHARED_LANES && own->busy[lane])
        lane++;
    assert(lane < s->lanes);
    for (;;) {
        const size_t i = take(f);
        if (i == SIZE_MAX)
            return NULL;
        const gd_model *m = s->models[i];
        if (!gd_rk4_batch_supports(m)) {
            run_alone(f, i);   /* here and now, between the lanes' steps */
            continue;
        }
        const double t0 = gd_clock_seconds();
        s->st[i] = gd_pipeline_case_begin(m, s->out_dir, s->window, NULL, NULL, s->timing[i],
                                          &f->pc[lane], s->err[i]);
        if (s->st[i] != GD_OK) {
            publish(s, i);
            continue;
        }
        f->bc[lane] = (gd_batch_case){.model = m, .sink = gd_pipeline_case_row,
                                      .ctx = f->pc[lane]};
        f->idx[lane] = i;
        pthread_mutex_lock(&s->lock);
        own->busy[lane] = true;
        own->began_s[lane] = t0;
        changed(s);
        pthread_mutex_unlock(&s->lock);
        return &f->bc[lane];
    }
}

static void feed_done(gd_batch_case *c, void *ctx)
{
    share_feed *f = ctx;
    shared_list *s = f->s;
    gd_pipeline_share *own = &s->shares[f->share];
    const int lane = (int)(c - f->bc);
    assert(lane >= 0 && lane < s->lanes && own->busy[lane]);
    const size_t i = f->idx[lane];
    const double t0 = gd_clock_seconds();
    if (c->status != GD_OK)
        *s->err[i] = c->err;
    /* response.csv ended here, on the solving thread, whoever finishes:
     * its write buffer goes back for the case its lane takes next, and a
     * finish handed over holds only the analysis rows. */
    const gd_status solved = gd_pipeline_case_end_rows(f->pc[lane], c->status, s->err[i]);
    const size_t held = gd_pipeline_case_rows_bytes(f->pc[lane]);
    pthread_mutex_lock(&s->lock);
    /* A helper is free, or a thread with a round less to solve will be
     * (gd_pipeline_defer_finish): the finish is a helper's, the lane
     * refills now. A case waiting so holds its analysis rows: at most a
     * round of every thread's lanes, and GD_PIPELINE_DEFER_BYTES, wait. */
    if (s->idle > (int)s->pending ||
        (s->pending < (size_t)s->jobs * (size_t)s->lanes &&
         s->pending_bytes + held <= GD_PIPELINE_DEFER_BYTES &&
         gd_pipeline_defer_finish(s->shares, s->jobs, f->share, s->lanes))) {
        assert(s->pending < s->ring_cap);
        s->ring[(s->ring_head + s->pending++) % s->ring_cap] =
            (struct handoff){i, f->pc[lane], solved, c->stats, held};
        s->pending_bytes += held;
        pthread_cond_signal(&s->wake);
        own->busy[lane] = false;
        own->solve_s = t0 - own->began_s[lane];
        changed(s);
        pthread_mutex_unlock(&s->lock);
        return;
    }
    pthread_mutex_unlock(&s->lock);
    s->st[i] = gd_pipeline_case_finish(f->pc[lane], solved, &c->stats,
                                       workspace(s, f->worker), s->err[i]);
    const double t1 = gd_clock_seconds();
    pthread_mutex_lock(&s->lock);
    own->busy[lane] = false;
    own->solve_s = t0 - own->began_s[lane];
    own->finish_s = t1 - t0;
    changed(s);
    mark_finished(s, i);
    pthread_mutex_unlock(&s->lock);
}

/* After this thread's batch: the finishes handed over, until no thread
 * is in its batch and none is left. A thread counts as in its batch from
 * its start (a thread not started yet finishes its own cases). */
static void help(shared_list *s, int worker)
{
    pthread_mutex_lock(&s->lock);
    if (--s->solvers == 0)
        pthread_cond_broadcast(&s->wake);
    bool reaper_tried = false;
    for (;;) {
        if (s->pending > 0) {
            const struct handoff h = s->ring[s->ring_head];
            s->ring_head = (s->ring_head + 1) % s->ring_cap;
            s->pending--;
            s->pending_bytes -= h.held_bytes;
            pthread_mutex_unlock(&s->lock);
            s->st[h.i] = gd_pipeline_case_finish(h.pc, h.status, &h.stats,
                                                 workspace(s, worker), s->err[h.i]);
            pthread_mutex_lock(&s->lock);
            mark_finished(s, h.i);
            continue;
        }
        if (s->solvers == 0)
            break;
        /* Nothing handed over yet: remove a replaced folder meanwhile
         * (gd_casedir_reaper.h), the end of a run queues several at once.
         * Outside the lock, so the tests above are made again before the
         * wait: a broadcast sent meanwhile (the last solver's) would be
         * missed by a wait that did not look first. */
        if (!reaper_tried) {
            pthread_mutex_unlock(&s->lock);
            reaper_tried = !gd_casedir_reaper_help();
            pthread_mutex_lock(&s->lock);
            continue;
        }
        reaper_tried = false;
        s->idle++;
        pthread_cond_wait(&s->wake, &s->lock);
        s->idle--;
    }
    pthread_mutex_unlock(&s->lock);
}

/* Share `share` on worker `worker`: its lanes until nothing is left to
 * take. Without the lanes' block (out of memory) its cases go one at a
 * time on the scalar path, so that none is left untaken. */
static void run_share(size_t share, int worker, void *ctx)
{
    shared_list *s = ctx;
    share_feed f = {.s = s, .share = (int)share, .worker = worker};
    const gd_batch_feed feed = {feed_next, feed_done, &f};
    gd_error berr;
    gd_error_init(&berr);
    pthread_mutex_lock(&s->lock);
    s->solvers++;
    pthread_mutex_unlock(&s->lock);
    if (gd_solve_batch_fed(&feed, s->lanes, &berr) != GD_OK)
        for (size_t i; (i = take(&f)) != SIZE_MAX;)
            run_alone(&f, i);
    help(s, worker);
}

gd_status gd_pipeline_run_shared(const gd_model *const *models, size_t n, int jobs, int lanes,
                                 const char *out_dir, gd_window window, gd_spectrum **ws,
                                 gd_pipeline_timing *const *timing, gd_status *st,
                                 gd_error *const *err, gd_pipeline_done_fn done, void *ctx,
                                 gd_error *e)
{
    assert(lanes == 2 || lanes == 4 || lanes == 8);
    if (jobs < 1)
        jobs = 1;
    if ((size_t)jobs > n)
        jobs = n > 0 ? (int)n : 1;
    shared_list s = {.models = models, .n = n, .jobs = jobs, .lanes = lanes,
                     .out_dir = out_dir, .window = window, .ws = ws, .timing = timing,
                     .st = st, .err = err, .done = done, .ctx = ctx};
    s.shares = calloc((size_t)jobs, sizeof *s.shares);
    s.finished = calloc(n ? n : 1, sizeof *s.finished);
    s.ring_cap = (size_t)jobs * GD_PIPELINE_SHARED_LANES;
    s.ring = calloc(s.ring_cap, sizeof *s.ring);
    s.spare = calloc((size_t)jobs, sizeof *s.spare);
    s.taken = calloc((size_t)jobs, sizeof *s.taken);
    if (s.shares == NULL || s.finished == NULL || s.ring == NULL || s.spare == NULL ||
        s.taken == NULL) {
        free(s.shares);
        free(s.finished);
        free(s.ring);
        free(s.spare);
        free(s.taken);
        return gd_error_set(e, GD_ERR_NOMEM, "%zu cases on %d threads: out of memory", n, jobs);
    }
    for (int w = 0; w < jobs; w++)
        gd_pipeline_share_bounds(n, jobs, lanes, w, &s.shares[w].next, &s.shares[w].end);
    atomic_init(&s.untaken, n);
    atomic_init(&s.changes, 0);
    pthread_mutex_init(&s.lock, NULL);
    pthread_cond_init(&s.wake, NULL);
    /* The workspaces made ahead for the first case's window (a caller's
     * own workspace is kept: taken from the start). */
    bool want = false;
    for (int w = 0; w < jobs; w++) {
        s.taken[w] = ws[w] != NULL;
        want = want || !s.taken[w];
    }
    prewarm_job pj = {&s, n > 0 ? gd_pipeline_window_rows(models[0]) : 0};
    pthread_t pt;
    const bool prewarming = want && pj.n >= 2 && pthread_create(&pt, NULL, prewarm, &pj) == 0;
    const gd_parallel_loop loop = {NULL, run_share, NULL, &s};
    gd_casedir_reaper_begin();
    gd_status rc = gd_parallel_run((size_t)jobs, jobs, &loop, e);
    if (rc != GD_OK) /* its bookkeeping only: every share on this thread */
        for (int w = 0; w < jobs; w++)
            run_share((size_t)w, 0, &s);
    if (prewarming)
        pthread_join(pt, NULL);
    gd_casedir_reaper_end();
    assert(s.pending == 0 && s.solvers == 0);
    pthread_cond_destroy(&s.wake);
    pthread_mutex_destroy(&s.lock);
    for (int w = 0; w < jobs; w++)   /* a worker that finished no case */
        gd_spectrum_free(s.spare[w]);
    free(s.shares);
    free(s.finished);
    free(s.ring);
    free(s.spare);
    free(s.taken);
    return GD_OK;
}
