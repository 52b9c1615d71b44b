/* test_bigbuf.c — the huge-page working buffers (gd_bigbuf.h): buffers of
 * every kind of size hold their own bytes and none of another's; a freed
 * buffer is what the next request of its size gets; where spans are
 * mapped, a span is cut into pieces of the size asked for, and a buffer
 * written whole sits in huge pages when the kernel gives them to
 * madvise(MADV_HUGEPAGE) regions. */
#define _POSIX_C_SOURCE 200809L

#include "gd_test.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_bigbuf.h"

#define KIB ((size_t)1 << 10)

static void fill(unsigned char *p, size_t n, unsigned seed)
{
    for (size_t i = 0; i < n; i++)
        p[i] = (unsigned char)(seed * 131u + i * 7u + (i >> 12));
}

static int holds(const unsigned char *p, size_t n, unsigned seed)
{
    for (size_t i = 0; i < n; i++)
        if (p[i] != (unsigned char)(seed * 131u + i * 7u + (i >> 12)))
            return 0;
    return 1;
}

/* Small (malloc), a piece of a span, pieces of the same size side by side,
 * one over 2 MiB: each written whole, then each read back whole. */
static void test_buffers_hold_their_bytes(void **state)
{
    (void)state;
    const size_t sizes[] = {100 * KIB, 300 * KIB, 800 * KIB, 800 * KIB, 800 * KIB,
                            1300 * KIB, 5000 * KIB, GD_BIGBUF_MIN, GD_BIGBUF_MIN - 1};
    enum { N = sizeof sizes / sizeof sizes[0] };
    unsigned char *p[N];
    for (unsigned i = 0; i < N; i++) {
        p[i] = gd_bigbuf_alloc(sizes[i]);
        assert_non_null(p[i]);
        assert_int_equal((uintptr_t)p[i] % 16, 0);
        fill(p[i], sizes[i], i);
    }
    for (unsigned i = 0; i < N; i++)
        assert_true(holds(p[i], sizes[i], i));
    for (unsigned i = 0; i < N; i++)
        gd_bigbuf_free(p[i], sizes[i]);
    gd_bigbuf_free(NULL, 800 * KIB);   /* ignored */
}

/* A freed buffer is what the next request of its size gets (in every
 * build: spans or malloc's), and a request of another size does not take
 * it. */
static void test_reuse(void **state)
{
    (void)state;
    const size_t n = 520 * KIB, other = 900 * KIB;   /* sizes no other test asks for */
    unsigned char *a = gd_bigbuf_alloc(n), *b = gd_bigbuf_alloc(n);
    assert_non_null(a);
    assert_non_null(b);
    assert_true(a != b);
    gd_bigbuf_free(a, n);
    unsigned char *c = gd_bigbuf_alloc(other);
    assert_true(c != a);
    /* A request that rounds to the same 4 KiB multiple is the same size. */
    unsigned char *d = gd_bigbuf_alloc(n - 100);
    assert_ptr_equal(d, a);
    fill(d, n - 100, 7);
    assert_true(holds(d, n - 100, 7));
    gd_bigbuf_free(b, n);
    gd_bigbuf_free(c, other);
    gd_bigbuf_free(d, n - 100);
}

static void test_pieces_of_a_span(void **state)
{
    (void)state;
    if (!gd_bigbuf_mapped()) {
        printf("# malloc build (AddressSanitizer or no MADV_HUGEPAGE): no spans\n");
        return;
    }
    /* 600 KiB pieces (a size no other test asks for): three to a 2 MiB
     * span, one after the other from its start. */
    const size_t n = 600 * KIB;
    unsigned char *a = gd_bigbuf_alloc(n), *b = gd_bigbuf_alloc(n), *c = gd_bigbuf_alloc(n);
    assert_non_null(a);
    assert_int_equal((uintptr_t)a % (2 * 1024 * KIB), 0);
    assert_ptr_equal(b, a + n);
    assert_ptr_equal(c, a + 2 * n);
    /* The fourth does not fit: a new span. */
    unsigned char *d = gd_bigbuf_alloc(n);
    assert_int_equal((uintptr_t)d % (2 * 1024 * KIB), 0);
    gd_bigbuf_free(a, n);
    gd_bigbuf_free(b, n);
    gd_bigbuf_free(c, n);
    gd_bigbuf_free(d, n);
}

/* The kernel's THP mode: "[madvise]" or "[always]" gives huge pages to the
 * spans; "[never]", or no file, none. */
static int thp_for_madvise(void)
{
    FILE *f = fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
    if (f == NULL)
        return 0;
    char line[128] = "";
    const int ok = fgets(line, sizeof line, f) != NULL;
    fclose(f);
    return ok && strstr(line, "[never]") == NULL;
}

/* AnonHugePages of the mapping holding p, in kB (/proc/self/smaps); -1
 * when not found. */
static long huge_kb_at(const void *p)
{
    FILE *f = fopen("/proc/self/smaps", "r");
    if (f == NULL)
        return -1;
    char line[512];
    int inside = 0;
    long kb = -1;
    while (fgets(line, sizeof line, f) != NULL) {
        unsigned long lo, hi;
        if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2) {   /* a mapping's first line */
            inside = (uintptr_t)p >= lo && (uintptr_t)p < hi;
            continue;
        }
        if (inside && sscanf(line, "AnonHugePages: %ld kB", &kb) == 1)
            break;
    }
    fclose(f);
    return kb;
}

static void test_huge_pages(void **state)
{
    (void)state;
    if (!gd_bigbuf_mapped() || !thp_for_madvise()) {
        printf("# no spans, or the kernel's THP mode is never: no huge pages to see\n");
        return;
    }
    const size_t n = 1900 * KIB;   /* one piece to its span */
    unsigned char *p = gd_bigbuf_alloc(n);
    assert_non_null(p);
    memset(p, 1, n);
    const long kb = huge_kb_at(p);
    printf("# a %zu KiB buffer written whole: AnonHugePages %ld kB\n", n / KIB, kb);
    assert_true(kb >= 2048);
    gd_bigbuf_free(p, n);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_buffers_hold_their_bytes),
        cmocka_unit_test(test_reuse),
        cmocka_unit_test(test_pieces_of_a_span),
        cmocka_unit_test(test_huge_pages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
