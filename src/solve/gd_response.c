/* gd_response.c — storage of a solved time series (gd_response.h): the row
 * times and the eleven signals in one owned, column-major block, and the
 * column names of response.csv (README, Output files); optionally the six
 * velocities (for the energy balance of gd_audit.c) in the same block. */
/* madvise and MADV_HUGEPAGE are not in C17 or POSIX: ask for them. */
#define _DEFAULT_SOURCE

#include "geardyn/response.h"

#include <assert.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

/* Blocks from this size on are aligned to 2 MB and marked for transparent
 * huge pages where the platform has them: the integrator writes the rows
 * of a fresh block, and on the virtual machines we measured each first
 * touch of a 4 kB page costs ~12 us, which is 285 ns per stored row, as
 * much as 3.6 RK4 steps (bench/gd_bench.c). Huge pages cut the faults by 512. */
#define HUGE_BLOCK_BYTES ((size_t)4 << 20)
#define HUGE_PAGE_BYTES ((size_t)2 << 20)

static double *block_alloc(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= HUGE_BLOCK_BYTES) {
        const size_t rounded = (bytes + HUGE_PAGE_BYTES - 1) / HUGE_PAGE_BYTES * HUGE_PAGE_BYTES;
        void *p = NULL;
        if (posix_memalign(&p, HUGE_PAGE_BYTES, rounded) != 0)
            return NULL;
        (void)madvise(p, rounded, MADV_HUGEPAGE);   /* a hint: failure is harmless */
        memset(p, 0, bytes);
        return p;
    }
#endif
    return calloc(1, bytes);
}

static const char *const signal_names[] = {
#define GD_SIGNAL_NAME(name, column) column,
    GD_SIGNAL_LIST(GD_SIGNAL_NAME)
#undef GD_SIGNAL_NAME
};

const char *gd_signal_name(gd_signal s)
{
    if ((unsigned)s >= (unsigned)GD_SIGNAL_COUNT)
        return "unknown";
    return signal_names[s];
}

gd_status gd_response_init(gd_response *r, size_t rows, gd_error *err)
{
    return gd_response_init_ex(r, rows, false, err);
}

gd_status gd_response_init_ex(gd_response *r, size_t rows, bool velocities, gd_error *err)
{
    assert(r != NULL);
    memset(r, 0, sizeof *r);
    const size_t columns = 1 + GD_SIGNAL_COUNT + (velocities ? GD_RESPONSE_VELOCITIES : 0);
    /* The block is columns * rows doubles: check before multiplying. */
    if (rows == 0 || rows > SIZE_MAX / columns / sizeof(double))
        return gd_error_set(err, rows == 0 ? GD_ERR_INPUT : GD_ERR_NOMEM,
                            "response: cannot hold %zu rows of %zu columns", rows, columns);
    double *block = block_alloc(columns * rows * sizeof *block);
    if (block == NULL)
        return gd_error_set(err, GD_ERR_NOMEM,
                            "response: out of memory for %zu rows (%zu MB)", rows,
                            columns * rows * sizeof *block >> 20);
    r->t_s = block;
    for (size_t c = 0; c < GD_SIGNAL_COUNT; c++)
        r->signal[c] = block + (c + 1) * rows;
    if (velocities)
        for (size_t c = 0; c < GD_RESPONSE_VELOCITIES; c++)
            r->velocity[c] = block + (1 + GD_SIGNAL_COUNT + c) * rows;
    r->rows = rows;
    r->capacity = rows;
    return GD_OK;
}

void gd_response_fini(gd_response *r)
{
    if (r == NULL)
        return;
    free(r->t_s);   /* the start of the one block */
    memset(r, 0, sizeof *r);
}
