/* gd_bigbuf.c — see gd_bigbuf.h. */
#define _DEFAULT_SOURCE   /* MAP_ANONYMOUS, madvise */

#include "gd_bigbuf.h"

#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>

#if defined(__SANITIZE_ADDRESS__)
#define GD_BIGBUF_MAPPED 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GD_BIGBUF_MAPPED 0
#endif
#endif
#if !defined(GD_BIGBUF_MAPPED)
#if defined(MADV_HUGEPAGE) && defined(MAP_ANONYMOUS)
#define GD_BIGBUF_MAPPED 1
#else
#define GD_BIGBUF_MAPPED 0
#endif
#endif

#define HUGE_BYTES ((size_t)2 << 20)
#define PIECE_ALIGN ((size_t)4 << 10)
#define SPANS_MAX 128
#define IDLE_MAX 256

/* Under the lock: the buffers not in use, by size (pieces of spans, or
 * malloc's where there are no spans or they are used up), and the bytes
 * of the malloc'd ones among them. */
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static struct {
    char *p;
    size_t size;
} idle[IDLE_MAX];
static int idle_n;
static size_t idle_malloc_bytes;

static size_t round_up(size_t n, size_t to)
{
    return (n + to - 1) & ~(to - 1);
}

static void push_idle(char *p, size_t size)
{
    idle[idle_n].p = p;
    idle[idle_n].size = size;
    idle_n++;
}

#if GD_BIGBUF_MAPPED

/* Under the lock: the spans mapped, never unmapped (a span holds several
 * pieces, each of which may be in use). */
static struct {
    char *p;
    size_t len;
} spans[SPANS_MAX];
static int spans_n;
static size_t mapped_bytes;

/* A fresh span of len bytes (a multiple of HUGE_BYTES), 2 MiB aligned:
 * mapped HUGE_BYTES longer, the ends cut off. */
static char *map_span(size_t len)
{
    const size_t raw_len = len + HUGE_BYTES;
    char *raw = mmap(NULL, raw_len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED)
        return NULL;
    char *p = (char *)round_up((uintptr_t)raw, HUGE_BYTES);
    if (p > raw)
        munmap(raw, (size_t)(p - raw));
    const size_t tail = (size_t)(raw + raw_len - (p + len));
    if (tail > 0)
        munmap(p + len, tail);
    /* Refused (THP compiled out, or "never"): 4 KiB pages, as malloc's. */
    (void)madvise(p, len, MADV_HUGEPAGE);
    return p;
}

/* A new span cut into as many pieces of `size` as fit (a study's cases
 * ask for the same sizes, so the rest are taken by the next cases in
 * flight): the first, the rest idle. NULL when the spans are used up. */
static char *new_piece(size_t size)
{
    const size_t len = round_up(size, HUGE_BYTES);
    if (spans_n == SPANS_MAX || mapped_bytes + len > GD_BIGBUF_KEEP)
        return NULL;
    char *span = map_span(len);
    if (span == NULL)
        return NULL;
    spans[spans_n].p = span;
    spans[spans_n].len = len;
    spans_n++;
    mapped_bytes += len;
    /* Pushed from the span's end, so that they are taken in address order. */
    for (size_t k = len / size - 1; k >= 1 && idle_n < IDLE_MAX; k--)
        push_idle(span + k * size, size);
    return span;
}

static int in_a_span(const char *p)
{
    for (int i = 0; i < spans_n; i++)
        if (p >= spans[i].p && p < spans[i].p + spans[i].len)
            return 1;
    return 0;
}

int gd_bigbuf_mapped(void)
{
    return 1;
}

#else

static char *new_piece(size_t size)
{
    (void)size;
    return NULL;
}

static int in_a_span(const char *p)
{
    (void)p;
    return 0;
}

int gd_bigbuf_mapped(void)
{
    return 0;
}

#endif

void *gd_bigbuf_alloc(size_t n)
{
    if (n < GD_BIGBUF_MIN || n > GD_BIGBUF_KEEP)
        return malloc(n);
    const size_t size = round_up(n, PIECE_ALIGN);
    char *p = NULL;
    pthread_mutex_lock(&lock);
    for (int i = idle_n - 1; i >= 0; i--)   /* the last freed first: likely in cache */
        if (idle[i].size == size) {
            p = idle[i].p;
            if (!in_a_span(p))
                idle_malloc_bytes -= size;
            idle[i] = idle[--idle_n];
            break;
        }
    if (p == NULL)
        p = new_piece(size);
    pthread_mutex_unlock(&lock);
    /* malloc's are of the size's whole bytes: kept, they serve any
     * request that rounds to it. */
    return p != NULL ? p : malloc(size);
}

void gd_bigbuf_free(void *p, size_t n)
{
    if (p == NULL)
        return;
    if (n < GD_BIGBUF_MIN || n > GD_BIGBUF_KEEP) {
        free(p);
        return;
    }
    const size_t size = round_up(n, PIECE_ALIGN);
    pthread_mutex_lock(&lock);
    const int in_span = in_a_span(p);
    /* Kept while there is room; a piece of a span that finds none stays
     * unused in its span to the end of the process, a malloc'd one is
     * freed. */
    const int keep =
        idle_n < IDLE_MAX && (in_span || idle_malloc_bytes + size <= GD_BIGBUF_KEEP);
    if (keep) {
        push_idle(p, size);
        if (!in_span)
            idle_malloc_bytes += size;
    }
    pthread_mutex_unlock(&lock);
    if (!keep && !in_span)
        free(p);
}
