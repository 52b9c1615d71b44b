/* gd_cli_mpi.c — `mpirun -np N geardyn run CASEFILE --out DIR` (built only
 * with -DGD_MPI=ON): the study's work items (gd_shard.h) spread over the
 * ranks with dynamic load balancing, and DIR the same bytes as the study
 * run in one process (provenance.json apart; README, "Clusters: Slurm and
 * MPI").
 *
 * Rank 0 hands out the items in file order: each other rank asks for one
 * (sending the fragment of the item it has just finished) and is given the
 * next, or -1 when none is left. Rank 0 also solves items itself, on a
 * second thread, so that N ranks on N cores keep N cores busy; its MPI
 * calls stay on the main thread (MPI_THREAD_FUNNELED), which polls with
 * MPI_Iprobe and sleeps 2 ms between polls instead of blocking in
 * MPI_Recv, which spins a core in Open MPI.
 *
 * Each rank writes its item folders (and a Monte Carlo block's saved
 * responses) into DIR/.rank-R/ and rank 0 moves them into DIR at the end (gd_shard_take_item: hard links on a shared
 * filesystem) before it writes audit.json, sensitivity.json and
 * provenance.json from the fragments: a folder is never written into DIR
 * by two processes, and gd_casedir's clean-up of a dead process's
 * temporaries (it asks kill(pid, 0), which on another node knows nothing
 * of the pid) never sees another node's work in progress.
 *
 * Every rank solves its item on one thread (a rank per core; --jobs does
 * not apply). Progress: one line on rank 0's stderr, rewritten with \r on
 * a terminal, else printed every 10 s: items done of all, items per
 * second, time left, over all ranks. Not here: what an item is.
 */
#define _XOPEN_SOURCE 700 /* nanosleep, isatty */

#include <mpi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gd_cli.h"
#include "gd_clock.h"
#include "gd_shard.h"

enum { TAG_ASK = 1, TAG_ITEM = 2 };

bool gd_cli_mpi_launched(void)
{
    /* set by Open MPI's mpirun (and PMIx/PMI launchers such as srun) */
    return getenv("OMPI_COMM_WORLD_SIZE") != NULL || getenv("PMIX_RANK") != NULL ||
           getenv("PMI_RANK") != NULL;
}

typedef struct {
    const gd_shard_plan *p;
    const char *out_dir;
    char rank_dir[GD_ATOMIC_PATH_MAX];
    pthread_mutex_t lock;
    size_t next;               /* the next item to hand out */
    size_t done;
    cJSON **frag;              /* [n_items] */
    int *owner;                /* [n_items]: the rank that solved it */
    size_t failed;
    size_t samples_done, samples;  /* Monte Carlo samples solved, and in all */
    bool local_done;
} coordinator;

/* The next item, or -1. */
static long long take(coordinator *c)
{
    pthread_mutex_lock(&c->lock);
    long long k = c->next < c->p->n_items ? (long long)c->next++ : -1;
    pthread_mutex_unlock(&c->lock);
    return k;
}

static void store(coordinator *c, cJSON *frag, int rank, bool ok)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(frag, "item");
    const cJSON *count = cJSON_GetObjectItemCaseSensitive(frag, "count");
    pthread_mutex_lock(&c->lock);
    if (cJSON_IsNumber(count) && cJSON_GetObjectItemCaseSensitive(frag, "rows") != NULL)
        c->samples_done += (size_t)count->valuedouble;
    if (cJSON_IsNumber(item) && item->valuedouble >= 0 &&
        item->valuedouble < (double)c->p->n_items && c->frag[(size_t)item->valuedouble] == NULL) {
        c->frag[(size_t)item->valuedouble] = frag;
        c->owner[(size_t)item->valuedouble] = rank;
        frag = NULL;
    }
    c->done++;
    c->failed += !ok;
    pthread_mutex_unlock(&c->lock);
    cJSON_Delete(frag);
}

/* A fragment's failures (the sender's own "ok" is not sent). */
static bool fragment_ok(const cJSON *f)
{
    if (cJSON_GetObjectItemCaseSensitive(f, "error") != NULL)
        return false;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(f, "cases")) {
        if (!cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(c, "written")) ||
            cJSON_GetObjectItemCaseSensitive(c, "audit_failed") != NULL ||
            cJSON_GetObjectItemCaseSensitive(c, "sensitivity_failed") != NULL)
            return false;
    }
    return true;
}

static void *local_worker(void *arg)
{
    coordinator *c = arg;
    gd_spectrum *ws = NULL;
    for (long long k; (k = take(c)) >= 0;) {
        gd_error err;
        gd_error_init(&err);
        bool ok = false;
        cJSON *f = gd_shard_item_run(c->p, (size_t)k, c->rank_dir, 1, &ws, &ok, &err);
        if (f == NULL)
            fprintf(stderr, "geardyn run: item %lld: %s\n", k, err.message);
        store(c, f, 0, ok && f != NULL);
    }
    gd_spectrum_free(ws);
    pthread_mutex_lock(&c->lock);
    c->local_done = true;
    pthread_mutex_unlock(&c->lock);
    return NULL;
}

static void show(const gd_cli_options *opt, coordinator *c, double t0, double *last, bool tty,
                 bool final)
{
    if (opt->quiet)
        return;
    const double now = gd_clock_seconds();
    if (!final && (tty ? now - *last < 0.2 : now - *last < 10.0))
        return;
    *last = now;
    pthread_mutex_lock(&c->lock);
    const size_t done = c->done, n = c->p->n_items, sd = c->samples_done;
    pthread_mutex_unlock(&c->lock);
    const double el = now - t0, rate = el > 0.0 ? (double)done / el : 0.0;
    const double left = rate > 0.0 ? (double)(n - done) / rate : 0.0;
    char samples[96] = "";
    if (c->samples > 0)
        snprintf(samples, sizeof samples, " (%zu of %zu samples, %.3g samples/s)", sd,
                 c->samples, el > 0.0 ? (double)sd / el : 0.0);
    fprintf(stderr, "%sgeardyn run: %zu of %zu items%s, %.3g items/s, %.0f s left%s",
            tty ? "\r" : "", done, n, samples, rate, left, tty && !final ? "   " : "\n");
    fflush(stderr);
}

static int coordinate(const gd_cli_options *opt, const gd_shard_plan *p, int size)
{
    const double t0 = gd_clock_seconds();
    coordinator c = {.p = p, .out_dir = opt->out_dir};
    for (size_t m = 0; m < p->list.n_montecarlo; m++)
        c.samples += p->list.montecarlo[m].samples;
    pthread_mutex_init(&c.lock, NULL);
    snprintf(c.rank_dir, sizeof c.rank_dir, "%s/.rank-0", opt->out_dir);
    c.frag = calloc(p->n_items + 1, sizeof *c.frag);
    c.owner = calloc(p->n_items + 1, sizeof *c.owner);
    gd_error err;
    gd_error_init(&err);
    gd_status st = c.frag != NULL && c.owner != NULL
                       ? gd_shard_write_common(p, opt->out_dir, &err)
                       : gd_error_set(&err, GD_ERR_NOMEM, "out of memory");
    if (st == GD_OK)
        st = gd_atomic_file_mkdirs(c.rank_dir, &err);
    if (st != GD_OK) /* no item is given out: the others stop at once */
        c.next = p->n_items;
    pthread_t th;
    const bool threaded = st == GD_OK && pthread_create(&th, NULL, local_worker, &c) == 0;
    if (st == GD_OK && !threaded)
        local_worker(&c); /* no thread: rank 0 solves its part before it hands out */
    const bool tty = isatty(STDERR_FILENO) != 0;
    double last = t0;
    int active = size - 1;
    while (active > 0) {
        int flag = 0;
        MPI_Status ms;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_ASK, MPI_COMM_WORLD, &flag, &ms);
        if (!flag) {
            show(opt, &c, t0, &last, tty, false);
            const struct timespec nap = {0, 2000000};
            nanosleep(&nap, NULL);
            continue;
        }
        int len = 0;
        MPI_Get_count(&ms, MPI_CHAR, &len);
        char *text = malloc((size_t)len + 1);
        MPI_Recv(text, len, MPI_CHAR, ms.MPI_SOURCE, TAG_ASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (text != NULL && len > 0) {
            text[len] = '\0';
            cJSON *f = cJSON_Parse(text);
            store(&c, f, ms.MPI_SOURCE, f != NULL && fragment_ok(f));
        }
        free(text);
        long long k = take(&c);
        MPI_Send(&k, 1, MPI_LONG_LONG, ms.MPI_SOURCE, TAG_ITEM, MPI_COMM_WORLD);
        active -= k < 0;
    }
    if (threaded)
        pthread_join(th, NULL);
    show(opt, &c, t0, &last, tty, true);
    /* every item's folders into DIR, then the study-level files */
    for (size_t k = 0; st == GD_OK && k < p->n_items; k++) {
        if (c.frag[k] == NULL) {
            st = gd_error_set(&err, GD_ERR_IO, "item %zu of %zu was not solved", k, p->n_items);
            break;
        }
        char from[GD_ATOMIC_PATH_MAX];
        snprintf(from, sizeof from, "%s/.rank-%d", opt->out_dir, c.owner[k]);
        st = gd_shard_take_item(c.frag[k], from, opt->out_dir, &err);
    }
    cJSON *head = st == GD_OK ? gd_shard_provenance_head(p) : NULL;
    if (st == GD_OK)
        st = gd_shard_assemble(opt->out_dir, c.frag, p->n_items, p->n,
                               p->list.n_sensitivity > 0, head, &err);
    cJSON_Delete(head);
    /* the Monte Carlo folders from the blocks' rows (and staged responses) */
    char (*src)[GD_ATOMIC_PATH_MAX] = calloc(p->n_items + 1, sizeof *src);
    const char **srcp = calloc(p->n_items + 1, sizeof *srcp);
    if (st == GD_OK && (src == NULL || srcp == NULL))
        st = gd_error_set(&err, GD_ERR_NOMEM, "out of memory");
    for (size_t k = 0; st == GD_OK && k < p->n_items; k++) {
        snprintf(src[k], sizeof src[k], "%s/.rank-%d", opt->out_dir, c.owner[k]);
        srcp[k] = src[k];
    }
    if (st == GD_OK)
        st = gd_shard_assemble_montecarlo(&p->list, c.frag, srcp, p->n_items, opt->out_dir,
                                          true, &err);
    free(src);
    free(srcp);
    for (int r = 0; st == GD_OK && r < size; r++) {
        char from[GD_ATOMIC_PATH_MAX];
        snprintf(from, sizeof from, "%s/.rank-%d", opt->out_dir, r);
        rmdir(from); /* empty once every item was taken */
    }
    if (st != GD_OK)
        fprintf(stderr, "geardyn run: %s\n", err.message);
    else if (!opt->quiet || c.failed > 0)
        fprintf(stderr, "geardyn run: wrote %s: %zu items on %d ranks, %zu failed, in %.2f s\n",
                opt->out_dir, p->n_items, size, c.failed, gd_clock_seconds() - t0);
    for (size_t k = 0; c.frag != NULL && k < p->n_items; k++)
        cJSON_Delete(c.frag[k]);
    free(c.frag);
    free(c.owner);
    pthread_mutex_destroy(&c.lock);
    return st != GD_OK ? GD_EXIT_FAILED : c.failed > 0 ? GD_EXIT_FAILED : GD_EXIT_OK;
}

static void work(const gd_cli_options *opt, const gd_shard_plan *p, int rank)
{
    char dir[GD_ATOMIC_PATH_MAX];
    snprintf(dir, sizeof dir, "%s/.rank-%d", opt->out_dir, rank);
    gd_error err;
    gd_error_init(&err);
    const bool made = gd_atomic_file_mkdirs(dir, &err) == GD_OK;
    if (!made)
        fprintf(stderr, "geardyn run: rank %d: %s\n", rank, err.message);
    gd_spectrum *ws = NULL;
    char *text = NULL; /* the finished item's fragment, sent with the next ask */
    for (;;) {
        MPI_Send(text != NULL ? text : "", text != NULL ? (int)strlen(text) : 0, MPI_CHAR, 0,
                 TAG_ASK, MPI_COMM_WORLD);
        free(text);
        text = NULL;
        long long k = -1;
        MPI_Recv(&k, 1, MPI_LONG_LONG, 0, TAG_ITEM, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (k < 0)
            break;
        bool ok = false;
        gd_error_init(&err);
        cJSON *f = made ? gd_shard_item_run(p, (size_t)k, dir, 1, &ws, &ok, &err) : NULL;
        text = f != NULL ? gd_shard_fragment_text(f) : NULL;
        if (text == NULL)
            fprintf(stderr, "geardyn run: rank %d: item %lld: %s\n", rank, k,
                    f == NULL && made ? err.message : "not solved");
        cJSON_Delete(f);
    }
    gd_spectrum_free(ws);
}

int gd_cli_mpi_run(const gd_cli_options *opt)
{
    int provided = 0, rank = 0, size = 1;
    MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    /* the checks of a run, once, on rank 0: every rank stops on bad input */
    int good = 1;
    if (rank == 0) {
        if (opt->case_id != NULL || opt->no_response || opt->shard != NULL) {
            fprintf(stderr, "geardyn run: %s does not apply under mpirun (the ranks run the "
                    "whole file's items)\n", opt->case_id != NULL ? "--case"
                    : opt->no_response ? "--no-response" : "--shard");
            good = 0;
        }
        int lanes_checked;
        if (good && !gd_cli_batch_lanes(&lanes_checked))
            good = 0;
        gd_case_list sweeps;
        if (good && !gd_cli_sweeps_load(opt, &sweeps))
            good = 0;
        else if (good)
            gd_case_list_fini(&sweeps);
        gd_model *models = NULL;
        size_t count = 0;
        if (good && !gd_cli_load_models(opt, &models, &count))
            good = 0;
        else if (good)
            gd_cli_models_free(models, count);
    }
    MPI_Bcast(&good, 1, MPI_INT, 0, MPI_COMM_WORLD);
    int rc = GD_EXIT_USAGE;
    gd_shard_plan p;
    int lanes = 0;
    if (good)
        (void)gd_cli_batch_lanes(&lanes); /* checked on rank 0 */
    gd_study_options so = {.stride = opt->stride, .window = opt->window, .jobs = 1,
                           .batch_lanes = lanes};
    gd_error err;
    gd_error_init(&err);
    if (good && gd_shard_plan_make(opt->casefile, &so, &p, &err) != GD_OK) {
        if (rank == 0)
            fprintf(stderr, "%s\n", err.message);
        good = 0;
    }
    if (good) {
        if (rank == 0) {
            rc = coordinate(opt, &p, size);
        } else {
            work(opt, &p, rank);
            rc = GD_EXIT_OK; /* rank 0's status is the run's */
        }
        gd_shard_plan_fini(&p);
    }
    MPI_Finalize();
    return rc;
}
