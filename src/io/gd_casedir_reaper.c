/* gd_casedir_reaper.c — the thread of gd_casedir_reaper.h: a queue of
 * replaced folders under one mutex, taken in order by one thread (and by
 * any thread that calls gd_casedir_reaper_help) that removes each with
 * gd_casedir_remove_replaced (gd_casedir.c).
 *
 * The queue is a ring of REAPER_QUEUE paths. When it is full the
 * committing thread removes its folder itself: the disk is then the
 * bottleneck, and waiting is what the caller would do anyway.
 */
#define _GNU_SOURCE   /* SCHED_BATCH (Linux); otherwise POSIX.1-2008 */

#include "gd_casedir_reaper.h"

#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_atomic_file.h"
#include "gd_casedir.h"

#define REAPER_QUEUE 64

typedef struct {
    char *old, *final_path;
    unsigned spent;   /* spare_names given out of it (bit i: spare_names[i]) */
} reaper_item;

/* The files a queued folder gives out as spares (gd_atomic_file.h): the
 * large ones, written in blocks. */
static const char *const spare_names[] = {"response.csv", "spectrum.csv", "samples.csv"};

/* scope: held through each begin and end, so that a begin cannot start a
 * thread while the last end still joins the one before (the thread never
 * takes it). lock: the queue and the counts. */
static pthread_mutex_t scope = PTHREAD_MUTEX_INITIALIZER;

static struct {
    pthread_mutex_t lock;
    pthread_cond_t wake;   /* the thread: an item or the stop */
    pthread_cond_t idle;   /* gd_casedir_reaper_end: queue empty, nothing in hand */
    int users;             /* begins without their end */
    int working;           /* folders taken from the queue and not yet removed */
    bool running, stop;
    pthread_t thread;
    reaper_item ring[REAPER_QUEUE];
    size_t head, count;
} reaper = {.lock = PTHREAD_MUTEX_INITIALIZER,
            .wake = PTHREAD_COND_INITIALIZER,
            .idle = PTHREAD_COND_INITIALIZER};

/* The oldest queued folder into *it, counted as in hand; under the lock.
 * False: none. */
static bool pop(reaper_item *it)
{
    if (reaper.count == 0)
        return false;
    *it = reaper.ring[reaper.head];
    reaper.head = (reaper.head + 1) % REAPER_QUEUE;
    reaper.count--;
    reaper.working++;
    return true;
}

/* Removes a popped folder outside the lock, then counts it done. */
static void remove_item(reaper_item it)
{
    (void)gd_casedir_remove_replaced(it.old, it.final_path, NULL, 0);
    free(it.old);
    free(it.final_path);
    pthread_mutex_lock(&reaper.lock);
    if (--reaper.working == 0 && reaper.count == 0)
        pthread_cond_broadcast(&reaper.idle);
    pthread_mutex_unlock(&reaper.lock);
}

static void *reaper_main(void *arg)
{
    (void)arg;
#if defined(SCHED_BATCH)
    /* A batch thread does not preempt the solving threads when it wakes.
     * Why: on ext4 without a journal each unlink of a file with blocks
     * waits for its discard (blkdev_issue_discard, about 0.2 ms a file
     * here), so this thread woke some 200 times a `run --jobs 2` of 20
     * cases and each time took a busy vCPU from a solver at once. As a
     * batch thread it runs at the busy vCPU's next scheduler tick, or at
     * once on an idle one, with the same share of the CPU: --jobs 2 of
     * that study 0.152 -> 0.145 s wall, 0.266 -> 0.250 s CPU (medians of
     * 16 interleaved pairs; README, Speed, "Page faults"). No privilege
     * is needed. */
    struct sched_param sp = {0};
    (void)pthread_setschedparam(pthread_self(), SCHED_BATCH, &sp);
#endif
    pthread_mutex_lock(&reaper.lock);
    for (;;) {
        reaper_item it;
        if (pop(&it)) {
            pthread_mutex_unlock(&reaper.lock);
            remove_item(it);
            pthread_mutex_lock(&reaper.lock);
        } else if (reaper.stop) {
            break;
        } else {
            pthread_cond_wait(&reaper.wake, &reaper.lock);
        }
    }
    pthread_mutex_unlock(&reaper.lock);
    return NULL;
}

/* The source of spares (gd_atomic_file_set_spares): name from the folder
 * queued last that has not given it out yet. Why the last: the thread
 * takes the first, so the two seldom meet; when they do, either the
 * rename or the unlink comes first and the other finds nothing, and the
 * file is new or gone as without spares. */
static int take_spare(const char *name, const char *tmp_path)
{
    unsigned bit = 0;
    for (size_t i = 0; i < sizeof spare_names / sizeof spare_names[0]; i++)
        if (strcmp(name, spare_names[i]) == 0)
            bit = 1u << i;
    if (bit == 0)
        return -1;
    char path[GD_ATOMIC_PATH_MAX];
    bool found = false;
    pthread_mutex_lock(&reaper.lock);
    for (size_t k = reaper.count; k-- > 0 && !found;) {
        reaper_item *it = &reaper.ring[(reaper.head + k) % REAPER_QUEUE];
        if ((it->spent & bit) == 0
            && (size_t)snprintf(path, sizeof path, "%s/%s", it->old, name) < sizeof path) {
            it->spent |= bit;
            found = true;
        }
    }
    pthread_mutex_unlock(&reaper.lock);
    return found ? gd_atomic_file_adopt(path, tmp_path) : -1;
}

void gd_casedir_reaper_begin(void)
{
    pthread_mutex_lock(&scope);
    pthread_mutex_lock(&reaper.lock);
    if (reaper.users++ == 0) {
        reaper.stop = false;
        /* No thread (EAGAIN): the commits remove their folders themselves. */
        reaper.running = pthread_create(&reaper.thread, NULL, reaper_main, NULL) == 0;
        if (reaper.running)
            gd_atomic_file_set_spares(take_spare);
    }
    pthread_mutex_unlock(&reaper.lock);
    pthread_mutex_unlock(&scope);
}

bool gd_casedir_reaper_running(void)
{
    pthread_mutex_lock(&reaper.lock);
    const bool on = reaper.running && !reaper.stop;
    pthread_mutex_unlock(&reaper.lock);
    return on;
}

bool gd_casedir_reaper_help(void)
{
    reaper_item it;
    pthread_mutex_lock(&reaper.lock);
    const bool got = pop(&it);
    pthread_mutex_unlock(&reaper.lock);
    if (got)
        remove_item(it);
    return got;
}

void gd_casedir_reaper_end(void)
{
    pthread_mutex_lock(&scope);
    /* The queue emptied by this thread too: at the end of a run the last
     * cases' folders are queued together, and two threads waiting on the
     * disk at once wait about half as long. */
    while (gd_casedir_reaper_help())
        ;
    pthread_mutex_lock(&reaper.lock);
    while (reaper.count > 0 || reaper.working > 0)
        pthread_cond_wait(&reaper.idle, &reaper.lock);
    const bool last = --reaper.users == 0 && reaper.running;
    if (last) {
        gd_atomic_file_set_spares(NULL);
        reaper.stop = true;
        pthread_cond_signal(&reaper.wake);
    }
    pthread_mutex_unlock(&reaper.lock);
    if (last) {
        pthread_join(reaper.thread, NULL);
        pthread_mutex_lock(&reaper.lock);
        reaper.running = false;
        pthread_mutex_unlock(&reaper.lock);
    }
    pthread_mutex_unlock(&scope);
}

bool gd_casedir_reaper_take(const char *old, const char *final_path)
{
    pthread_mutex_lock(&reaper.lock);
    bool taken = false;
    if (reaper.running && !reaper.stop && reaper.count < REAPER_QUEUE) {
        reaper_item it = {strdup(old), strdup(final_path), 0};
        if (it.old != NULL && it.final_path != NULL) {
            reaper.ring[(reaper.head + reaper.count++) % REAPER_QUEUE] = it;
            pthread_cond_signal(&reaper.wake);
            taken = true;
        } else {
            free(it.old);
            free(it.final_path);
        }
    }
    pthread_mutex_unlock(&reaper.lock);
    return taken;
}
