/* gd_fault.c — failure injection for the instrumented geardyn_faulty
 * (tests/fault.cmake links it with -Wl,--wrap=SYMBOL for each function
 * below): counts geardyn's own allocations and I/O calls and makes the
 * N-th one fail, the way SQLite's malloc and I/O fault tests do (run once to
 * count, then once for every N).
 *
 *   GD_FAULT_ALLOC=N    the N-th allocation (malloc, calloc, realloc,
 *                       posix_memalign, strdup; cJSON's too, routed here
 *                       through cJSON_InitHooks) returns NULL, errno ENOMEM
 *   GD_FAULT_IO=N       the N-th I/O call fails: fopen/fdopen/open (EIO),
 *                       fwrite/fputs/fputc/fprintf (ENOSPC, and the
 *                       stream's error flag set, as glibc does on a failed
 *                       write), fflush/fclose (ENOSPC after doing the real
 *                       work: fclose still closes), rename/mkdir (EIO),
 *                       write(2) (ENOSPC)
 *   GD_FAULT_PERSIST=1  every call from the N-th on fails, not only the N-th
 *   GD_FAULT_COUNT=PATH at exit, "alloc A\nio I\ninjected K\n" into PATH (A,
 *                       I: the calls counted; K: the failures injected),
 *                       then the backtrace of the first injected failure
 *   GD_FAULT_SITES=PATH one line a call into PATH: "a HASH" (allocation) or
 *                       "i HASH" (I/O), HASH the call's stack of return
 *                       addresses hashed; test_faults fails the first call
 *                       of every distinct stack (all within one process, so
 *                       address randomisation does not matter)
 *
 * Only references from geardyn's own objects are wrapped (that is what
 * --wrap does), so "the N-th" counts our call sites and not those inside
 * cairo, FFTW or libc. Writes to stdout and stderr are neither counted nor
 * failed: the test reads geardyn's messages there.
 *
 * Deliberately not injected: failures of unlink, rmdir, remove and
 * opendir, the clean-up calls (a clean-up that cannot clean leaves a
 * temporary behind by definition; the next run removes a dead run's
 * temporaries, tests/test_kill.c), and of reads (fread, read, getc).
 */
#define _GNU_SOURCE

#include <cjson/cJSON.h>
#include <errno.h>
#include <execinfo.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The real functions, resolved by the linker's --wrap. */
void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
int __real_posix_memalign(void **p, size_t align, size_t n);
char *__real_strdup(const char *s);
FILE *__real_fopen(const char *path, const char *mode);
FILE *__real_fdopen(int fd, const char *mode);
int __real_open(const char *path, int flags, ...);
size_t __real_fwrite(const void *p, size_t size, size_t n, FILE *f);
int __real_fputs(const char *s, FILE *f);
int __real_fputc(int c, FILE *f);
int __real_fflush(FILE *f);
int __real_fclose(FILE *f);
int __real_rename(const char *from, const char *to);
int __real_mkdir(const char *path, mode_t mode);
ssize_t __real_write(int fd, const void *p, size_t n);

/* Every wrapper is a definition the linker asks for; none is declared in a
 * header. */
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);
int __wrap_posix_memalign(void **p, size_t align, size_t n);
char *__wrap_strdup(const char *s);
FILE *__wrap_fopen(const char *path, const char *mode);
FILE *__wrap_fdopen(int fd, const char *mode);
int __wrap_open(const char *path, int flags, ...);
size_t __wrap_fwrite(const void *p, size_t size, size_t n, FILE *f);
int __wrap_fputs(const char *s, FILE *f);
int __wrap_fputc(int c, FILE *f);
int __wrap_fprintf(FILE *f, const char *fmt, ...);
int __wrap_fflush(FILE *f);
int __wrap_fclose(FILE *f);
int __wrap_rename(const char *from, const char *to);
int __wrap_mkdir(const char *path, mode_t mode);
ssize_t __wrap_write(int fd, const void *p, size_t n);

typedef struct {
    unsigned long count;   /* calls so far */
    unsigned long fail_at; /* 0: never */
} counter;

static counter alloc_calls, io_calls;
static bool persist;
static unsigned long injected;
static void *first_trace[32];
static int first_trace_n;

static FILE *sites;

/* FNV-1a of the return addresses of the current stack. */
static void note_site(char kind)
{
    void *frames[24];
    int n = backtrace(frames, 24);
    unsigned long long h = 1469598103934665603ULL;
    for (int i = 0; i < n; i++) {
        h ^= (unsigned long long)(uintptr_t)frames[i];
        h *= 1099511628211ULL;
    }
    char line[32];
    int len = snprintf(line, sizeof line, "%c %016llx\n", kind, h);
    __real_fwrite(line, 1, (size_t)len, sites);
}

static unsigned long env_number(const char *name)
{
    const char *v = getenv(name);
    return v != NULL ? strtoul(v, NULL, 10) : 0;
}

/* Whether this call (counted now) is to fail. */
static bool hit(counter *c)
{
    c->count++;
    if (sites != NULL)
        note_site(c == &alloc_calls ? 'a' : 'i');
    bool fail = c->fail_at != 0 && (c->count == c->fail_at || (persist && c->count > c->fail_at));
    if (fail && injected++ == 0)
        first_trace_n = backtrace(first_trace, 32);
    return fail;
}

static bool is_console(const FILE *f)
{
    return f == stdout || f == stderr;
}

/* A failed write as glibc leaves it: errno, and the stream's error flag
 * that ferror reports (set by the library when write(2) fails). */
static void stream_failed(FILE *f)
{
    errno = ENOSPC;
    if (f != NULL)
        f->_flags |= _IO_ERR_SEEN;
}

static void *cjson_malloc(size_t n)
{
    return __wrap_malloc(n);
}

static void cjson_free(void *p)
{
    free(p);
}

__attribute__((constructor)) static void fault_init(void)
{
    alloc_calls.fail_at = env_number("GD_FAULT_ALLOC");
    io_calls.fail_at = env_number("GD_FAULT_IO");
    persist = env_number("GD_FAULT_PERSIST") != 0;
    const char *path = getenv("GD_FAULT_SITES");
    if (path != NULL)
        sites = __real_fopen(path, "w");
    cJSON_Hooks hooks = {cjson_malloc, cjson_free};
    cJSON_InitHooks(&hooks);
}

__attribute__((destructor)) static void fault_report(void)
{
    if (sites != NULL)
        __real_fclose(sites);
    sites = NULL;
    const char *path = getenv("GD_FAULT_COUNT");
    if (path == NULL)
        return;
    FILE *f = __real_fopen(path, "w");
    if (f == NULL)
        return;
    char line[128];
    int n = snprintf(line, sizeof line, "alloc %lu\nio %lu\ninjected %lu\n", alloc_calls.count,
                     io_calls.count, injected);
    __real_fwrite(line, 1, (size_t)n, f);
    __real_fflush(f);
    if (first_trace_n > 0)
        backtrace_symbols_fd(first_trace, first_trace_n, fileno(f));
    __real_fclose(f);
}

/* ---------------------------------------------------------- allocation */

void *__wrap_malloc(size_t n)
{
    if (hit(&alloc_calls)) {
        errno = ENOMEM;
        return NULL;
    }
    return __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t size)
{
    if (hit(&alloc_calls)) {
        errno = ENOMEM;
        return NULL;
    }
    return __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t n)
{
    if (hit(&alloc_calls)) {
        errno = ENOMEM;
        return NULL;   /* p stays allocated, as realloc leaves it */
    }
    return __real_realloc(p, n);
}

int __wrap_posix_memalign(void **p, size_t align, size_t n)
{
    if (hit(&alloc_calls))
        return ENOMEM;
    return __real_posix_memalign(p, align, n);
}

char *__wrap_strdup(const char *s)
{
    if (hit(&alloc_calls)) {
        errno = ENOMEM;
        return NULL;
    }
    return __real_strdup(s);
}

/* ------------------------------------------------------------------ I/O */

FILE *__wrap_fopen(const char *path, const char *mode)
{
    if (hit(&io_calls)) {
        errno = EIO;
        return NULL;
    }
    return __real_fopen(path, mode);
}

FILE *__wrap_fdopen(int fd, const char *mode)
{
    if (hit(&io_calls)) {
        errno = EIO;
        return NULL;   /* fd stays open, as fdopen leaves it */
    }
    return __real_fdopen(fd, mode);
}

int __wrap_open(const char *path, int flags, ...)
{
    mode_t mode = 0;
    if (flags & (O_CREAT | O_TMPFILE)) {
        va_list ap;
        va_start(ap, flags);
        mode = (mode_t)va_arg(ap, unsigned int);
        va_end(ap);
    }
    if (hit(&io_calls)) {
        errno = EIO;
        return -1;
    }
    return __real_open(path, flags, mode);
}

size_t __wrap_fwrite(const void *p, size_t size, size_t n, FILE *f)
{
    if (!is_console(f) && hit(&io_calls)) {
        stream_failed(f);
        return 0;
    }
    return __real_fwrite(p, size, n, f);
}

int __wrap_fputs(const char *s, FILE *f)
{
    if (!is_console(f) && hit(&io_calls)) {
        stream_failed(f);
        return EOF;
    }
    return __real_fputs(s, f);
}

int __wrap_fputc(int c, FILE *f)
{
    if (!is_console(f) && hit(&io_calls)) {
        stream_failed(f);
        return EOF;
    }
    return __real_fputc(c, f);
}

int __wrap_fprintf(FILE *f, const char *fmt, ...)
{
    if (!is_console(f) && hit(&io_calls)) {
        stream_failed(f);
        return -1;
    }
    va_list ap;
    va_start(ap, fmt);
    int r = vfprintf(f, fmt, ap);
    va_end(ap);
    return r;
}

int __wrap_fflush(FILE *f)
{
    int r = __real_fflush(f);
    if (f != NULL && !is_console(f) && hit(&io_calls)) {
        stream_failed(f);
        return EOF;
    }
    return r;
}

int __wrap_fclose(FILE *f)
{
    bool fail = !is_console(f) && hit(&io_calls);
    int r = __real_fclose(f);   /* closed either way, as fclose does */
    if (fail) {
        errno = ENOSPC;
        return EOF;
    }
    return r;
}

int __wrap_rename(const char *from, const char *to)
{
    if (hit(&io_calls)) {
        errno = EIO;
        return -1;
    }
    return __real_rename(from, to);
}

int __wrap_mkdir(const char *path, mode_t mode)
{
    if (hit(&io_calls)) {
        errno = EIO;
        return -1;
    }
    return __real_mkdir(path, mode);
}

ssize_t __wrap_write(int fd, const void *p, size_t n)
{
    if (fd > 2 && hit(&io_calls)) {
        errno = ENOSPC;
        return -1;
    }
    return __real_write(fd, p, n);
}
