/* gd_parallel.c — the ordered parallel loop of gd_parallel.h on POSIX
 * threads. The calling thread is worker 0 and works too, so jobs = 2 makes
 * one extra thread. Completion order is kept with one flag per item and
 * the index of the next item to hand over; no condition variable is needed
 * because done() is called by whichever worker completes the run of
 * finished items, never waited for.
 *
 * Not here: any knowledge of what an item is (cases, audits, variations).
 */
#define _POSIX_C_SOURCE 200809L /* sysconf(_SC_NPROCESSORS_ONLN) */

#include "gd_parallel.h"

#include <pthread.h>
#include <stdbool.h>
#include <stdlib.h>
#include <unistd.h>

typedef struct {
    const gd_parallel_loop *loop;
    size_t n;
    pthread_mutex_t lock;
    size_t next_take;     /* the next item to start */
    size_t next_done;     /* the next item to hand to done() */
    bool *finished;       /* n flags */
} shared_state;

typedef struct {
    shared_state *s;
    int worker;
} worker_arg;

static void *worker_main(void *p)
{
    const worker_arg *a = p;
    shared_state *s = a->s;
    const gd_parallel_loop *loop = s->loop;
    for (;;) {
        pthread_mutex_lock(&s->lock);
        if (s->next_take >= s->n) {
            pthread_mutex_unlock(&s->lock);
            return NULL;
        }
        const size_t i = s->next_take++;
        if (loop->start != NULL)
            loop->start(i, loop->ctx);
        pthread_mutex_unlock(&s->lock);

        loop->work(i, a->worker, loop->ctx);

        pthread_mutex_lock(&s->lock);
        s->finished[i] = true;
        while (s->next_done < s->n && s->finished[s->next_done]) {
            if (loop->done != NULL)
                loop->done(s->next_done, loop->ctx);
            s->next_done++;
        }
        pthread_mutex_unlock(&s->lock);
    }
}

gd_status gd_parallel_run(size_t n, int jobs, const gd_parallel_loop *loop, gd_error *err)
{
    if (jobs > GD_PARALLEL_MAX_JOBS)
        jobs = GD_PARALLEL_MAX_JOBS;
    if ((size_t)jobs > n)
        jobs = (int)n;
    if (jobs <= 1) {
        for (size_t i = 0; i < n; i++) {
            if (loop->start != NULL)
                loop->start(i, loop->ctx);
            loop->work(i, 0, loop->ctx);
            if (loop->done != NULL)
                loop->done(i, loop->ctx);
        }
        return GD_OK;
    }
    shared_state s = {.loop = loop, .n = n};
    s.finished = calloc(n, sizeof *s.finished);
    pthread_t *threads = calloc((size_t)jobs, sizeof *threads);
    worker_arg *args = calloc((size_t)jobs, sizeof *args);
    if (s.finished == NULL || threads == NULL || args == NULL) {
        free(s.finished);
        free(threads);
        free(args);
        return gd_error_set(err, GD_ERR_NOMEM, "parallel loop of %zu items: out of memory", n);
    }
    pthread_mutex_init(&s.lock, NULL);
    int started = 0;
    for (int w = 1; w < jobs; w++) {
        args[w] = (worker_arg){&s, w};
        if (pthread_create(&threads[w], NULL, worker_main, &args[w]) != 0)
            break; /* the ones made (and this thread) do the rest */
        started = w;
    }
    args[0] = (worker_arg){&s, 0};
    worker_main(&args[0]);
    for (int w = 1; w <= started; w++)
        pthread_join(threads[w], NULL);
    pthread_mutex_destroy(&s.lock);
    free(s.finished);
    free(threads);
    free(args);
    return GD_OK;
}

int gd_parallel_cores(void)
{
    const long c = sysconf(_SC_NPROCESSORS_ONLN);
    if (c < 1)
        return 1;
    return c > GD_PARALLEL_MAX_JOBS ? GD_PARALLEL_MAX_JOBS : (int)c;
}
