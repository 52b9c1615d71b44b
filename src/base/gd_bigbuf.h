/* gd_bigbuf.h — working buffers of a quarter megabyte and more, in
 * transparent huge pages, kept for the next case.
 *
 * Why: a case's large buffers (the analysis's kept rows, response.csv's
 * write blocks) are written from their first byte to their last, and each
 * 4 KiB page so touched for the first time is a page fault. On the
 * virtual machines this runs on, a fault cost 13.8 us a page (a program
 * touching 64 MiB, best of 5), and 0.3 us a 4 KiB page inside a 2 MiB
 * huge page. And glibc's malloc maps a block of this size afresh for each
 * request (its mmap threshold) or gives the top of its heap back at free
 * (its trim threshold), so every case touched its buffers anew: a 20-case
 * study of the paper's pair took 5 932 page faults at --jobs 1 and 6 667
 * at --jobs 2, and 705 and 906 with these buffers (README, Speed, "Page
 * faults"). glibc's malloc asks for huge pages only when the environment
 * says so, for the whole process (GLIBC_TUNABLES=glibc.malloc.hugetlb=1,
 * read at start-up), so these buffers are mapped here: spans of 2 MiB and
 * multiples, 2 MiB aligned, madvise(MADV_HUGEPAGE) (the kernel's THP
 * modes "madvise", this host's, and "always" give them huge pages). A
 * span is cut into as many pieces of the size asked for as fit (a study's
 * cases ask for the same sizes: two analysis buffers of the paper's 1 s
 * case, or three write blocks, to a span), and a piece freed is kept for
 * the next request of its size. Spans are never unmapped; they stop at
 * GD_BIGBUF_KEEP bytes in all.
 *
 * A request under GD_BIGBUF_MIN bytes is malloc's and free's. Without
 * spans (a system without MADV_HUGEPAGE, or a build under
 * AddressSanitizer, which sees overruns only in its own allocations), and
 * once the spans are used up, a buffer is malloc'd and kept on free the
 * same way, up to GD_BIGBUF_KEEP bytes idle. Thread-safe. */
#ifndef GD_BIGBUF_H
#define GD_BIGBUF_H

#include <stddef.h>

#define GD_BIGBUF_MIN ((size_t)256 << 10)
#define GD_BIGBUF_KEEP ((size_t)256 << 20)

/* n bytes, uninitialised, aligned for any type; NULL when out of memory. */
void *gd_bigbuf_alloc(size_t n);
/* p from gd_bigbuf_alloc(n), with the same n; NULL is ignored. */
void gd_bigbuf_free(void *p, size_t n);
/* 1 where requests of GD_BIGBUF_MIN bytes and more are pieces of mapped
 * spans, 0 where they are malloc's (for the tests). */
int gd_bigbuf_mapped(void);

#endif
