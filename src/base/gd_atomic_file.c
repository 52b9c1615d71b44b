/* gd_atomic_file.c — temporary-then-rename file writes and mkdir -p
 * (POSIX: getpid, rename(2), mkdir(2), stat(2)).
 *
 * Deliberately not done: fsync (see gd_atomic_file.h), locking against a
 * second process writing the same path (the pid in the temporary's name
 * keeps two runs from writing into each other's temporary; the last rename
 * wins).
 */
#define _GNU_SOURCE       /* fallocate (Linux); otherwise POSIX.1-2008 */

#include "gd_atomic_file.h"
#include "gd_bigbuf.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

static _Atomic gd_atomic_spare_fn spares;

void gd_atomic_file_set_spares(gd_atomic_spare_fn fn)
{
    atomic_store(&spares, fn);
}

int gd_atomic_file_adopt(const char *old_path, const char *tmp_path)
{
#if defined(__linux__) && defined(F_SETLEASE) && defined(F_SETSIG)
    char dir[GD_ATOMIC_PATH_MAX + 32];
    const char *slash = strrchr(tmp_path, '/');
    if (slash == NULL)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - tmp_path), tmp_path);
    struct stat ds, fs;
    if (stat(dir, &ds) != 0)
        return -1;
    /* O_NONBLOCK: a file someone else holds a lease on fails at once
     * instead of waiting for the lease to break. */
    const int fd = open(old_path, O_WRONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return -1;
    /* What a new file in dir gets: dir's owner and group (ours, or the
     * group of a set-group-ID parent) and 0666 less the umask, as dir got
     * 0777 less it. */
    bool ok = fstat(fd, &fs) == 0 && S_ISREG(fs.st_mode) && fs.st_nlink == 1
              && fs.st_dev == ds.st_dev && fs.st_uid == ds.st_uid && fs.st_gid == ds.st_gid
              && (fs.st_mode & 07777) == (ds.st_mode & 0666);
    /* The lease's break signal, should a process open the file in the
     * moment the lease is held, is SIGURG, which is ignored unless handled
     * (SIGIO, the default, would end the process). */
    ok = ok && fcntl(fd, F_SETSIG, SIGURG) == 0 && fcntl(fd, F_SETLEASE, F_WRLCK) == 0;
    if (ok)
        (void)fcntl(fd, F_SETLEASE, F_UNLCK);
    ok = ok && fcntl(fd, F_SETFL, 0) == 0 && rename(old_path, tmp_path) == 0;
    if (!ok) {
        close(fd);
        return -1;
    }
    return fd;
#else
    (void)old_path, (void)tmp_path;
    return -1;
#endif
}

/* The file's temporary over a spare (gd_atomic_file_set_spares) when
 * spare is true and one is given; NULL: none. */
static FILE *open_spare(gd_atomic_file *f, bool spare)
{
    const gd_atomic_spare_fn fn = spare ? atomic_load(&spares) : NULL;
    if (fn == NULL)
        return NULL;
    const char *slash = strrchr(f->path, '/');
    const int fd = fn(slash != NULL ? slash + 1 : f->path, f->tmp_path);
    if (fd < 0)
        return NULL;
    /* "w" does not truncate a stream from fdopen (POSIX): the old bytes
     * stay until they are written over or cut at finish. */
    FILE *fp = fdopen(fd, "wb");
    if (fp == NULL) {
        close(fd);
        (void)remove(f->tmp_path);
    }
    return fp;
}

static gd_status open_file(gd_atomic_file *f, const char *path, bool spare, gd_error *err)
{
    assert(f != NULL && path != NULL);
    f->fp = NULL;
    f->state = GD_ATOMIC_IDLE;
    f->over_spare = false;
    f->path[0] = '\0';
    f->tmp_path[0] = '\0';

    size_t len = strlen(path);
    if (len == 0)
        return gd_error_set(err, GD_ERR_IO, "cannot write a file with an empty path");
    if (len >= sizeof f->path)
        return gd_error_set(err, GD_ERR_IO, "cannot write '%.64s...': path longer than %d bytes",
                            path, GD_ATOMIC_PATH_MAX - 1);
    memcpy(f->path, path, len + 1);
    /* The pid keeps concurrent runs writing the same folder apart. */
    snprintf(f->tmp_path, sizeof f->tmp_path, "%s.tmp.%ld", path, (long)getpid());

    f->fp = open_spare(f, spare);
    f->over_spare = f->fp != NULL;
    if (f->fp == NULL)
        f->fp = fopen(f->tmp_path, "wb");
    if (f->fp == NULL) {
        int e = errno;
        return gd_error_set(err, GD_ERR_IO, "cannot create '%s': %s", f->tmp_path, strerror(e));
    }
    /* Before any I/O on the stream, as C17 7.21.5.6 requires; it cannot
     * fail for _IONBF in glibc, and a stream left buffered would only be
     * slower. */
    (void)setvbuf(f->fp, NULL, _IONBF, 0);
    f->state = GD_ATOMIC_OPEN;
    return GD_OK;
}

gd_status gd_atomic_file_open(gd_atomic_file *f, const char *path, gd_error *err)
{
    return open_file(f, path, false, err);
}

/* Allocates the blocks of the n bytes about to be written at the end of
 * the temporary in one call (Linux fallocate, mode 0: the file's size
 * becomes what the write then makes it). Why: ext4's delayed allocation
 * otherwise reserves the blocks page by page inside write(2); ahead of
 * response.csv's blocks (of 1 MiB then) this took 0.35-0.5 of the 1.7 ms of kernel
 * time of the paper case's 4.6 MB, thread CPU time (README, Speed,
 * Formatting). A file system without it (EOPNOTSUPP) or a failure leaves
 * the write to do as before (a full disk then fails the write, as before);
 * posix_fallocate is not used, as glibc emulates it by writing every
 * block. The bytes of the file are the same. */
static void reserve(FILE *fp, size_t n)
{
#if defined(__linux__)
    if (n < GD_ATOMIC_RESERVE_MIN)
        return;
    const off_t at = ftello(fp);
    if (at >= 0)
        (void)fallocate(fileno(fp), 0, at, (off_t)n);
#else
    (void)fp, (void)n;
#endif
}

gd_status gd_atomic_file_write(gd_atomic_file *f, const void *data, size_t n, gd_error *err)
{
    assert(f != NULL && f->state == GD_ATOMIC_OPEN);
    if (n == 0)
        return GD_OK;
    reserve(f->fp, n);
    if (fwrite(data, 1, n, f->fp) != n) {
        int e = errno;
        gd_atomic_file_abort(f);
        return gd_error_set(err, GD_ERR_IO, "cannot write '%s': %s", f->path, strerror(e));
    }
    return GD_OK;
}

gd_status gd_atomic_file_finish(gd_atomic_file *f, gd_error *err)
{
    assert(f != NULL && f->state == GD_ATOMIC_OPEN);
    /* fclose flushes; a full disk often shows only here. ferror catches an
     * earlier failed write that fwrite's count did not report. */
    int bad = ferror(f->fp), e = 0;
    if (!bad && f->over_spare) {   /* the spare's bytes past the new end */
        const off_t end = ftello(f->fp);
        bad = end < 0 || ftruncate(fileno(f->fp), end) != 0;
        if (bad)
            e = errno;
    }
    int rc = fclose(f->fp);
    if (rc != 0)
        e = errno;
    f->fp = NULL;
    f->state = GD_ATOMIC_STAGED;
    if (bad || rc != 0) {
        gd_atomic_file_abort(f);
        return gd_error_set(err, GD_ERR_IO, "cannot write '%s': %s", f->path,
                            e != 0 ? strerror(e) : "write error");
    }
    return GD_OK;
}

gd_status gd_atomic_file_commit(gd_atomic_file *f, gd_error *err)
{
    assert(f != NULL);
    if (f->state == GD_ATOMIC_OPEN) {
        gd_status st = gd_atomic_file_finish(f, err);
        if (st != GD_OK)
            return st;
    }
    assert(f->state == GD_ATOMIC_STAGED);
    if (rename(f->tmp_path, f->path) != 0) {
        int e = errno;
        gd_atomic_file_abort(f);
        return gd_error_set(err, GD_ERR_IO, "cannot rename '%s' to '%s': %s", f->tmp_path,
                            f->path, strerror(e));
    }
    f->state = GD_ATOMIC_COMMITTED;
    return GD_OK;
}

void gd_atomic_file_abort(gd_atomic_file *f)
{
    assert(f != NULL);
    if (f->state == GD_ATOMIC_OPEN) {
        fclose(f->fp);
        f->fp = NULL;
    }
    if (f->state == GD_ATOMIC_OPEN || f->state == GD_ATOMIC_STAGED)
        remove(f->tmp_path);
    if (f->state != GD_ATOMIC_COMMITTED)
        f->state = GD_ATOMIC_IDLE;
}

gd_status gd_atomic_file_write_all(const char *path, const void *data, size_t n,
                                   gd_error *err)
{
    gd_atomic_file f;
    gd_status st = gd_atomic_file_open(&f, path, err);
    if (st == GD_OK)
        st = gd_atomic_file_write(&f, data, n, err);
    if (st == GD_OK)
        st = gd_atomic_file_commit(&f, err);
    return st;
}

/* Block buffers from gd_bigbuf (huge pages, kept for the next file).
 * Why: a buffer of a block is above malloc's mmap threshold, which glibc
 * moves to the size of the last mapped block freed; buffers of different
 * sizes (a line_max each) therefore kept crossing it, and each crossing
 * was fresh pages, a page fault for each of its 129 pages, their zeroing
 * and their unmapping at free: gd_bench --writing took 36 036 page faults
 * so, 2 300 with a pool of these buffers (README, Speed, Writing, third
 * round), which gd_bigbuf now is. All buffers are one size. */
#define POOL_BYTES (GD_ATOMIC_BLOCK + GD_ATOMIC_LINE_MAX)

static char *buffer_take(void)
{
    return gd_bigbuf_alloc(POOL_BYTES);
}

static void buffer_give(char *buf)
{
    gd_bigbuf_free(buf, POOL_BYTES);
}

gd_status gd_atomic_blocks_open(gd_atomic_blocks *b, const char *path, size_t line_max,
                                gd_error *err)
{
    assert(b != NULL && path != NULL && line_max > 0 && line_max <= GD_ATOMIC_LINE_MAX);
    b->used = 0;
    b->line_max = line_max;
    b->file.state = GD_ATOMIC_IDLE;
    b->buf = buffer_take();
    if (b->buf == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "'%s': out of memory for the write buffer", path);
    gd_status st = open_file(&b->file, path, true, err);
    if (st != GD_OK)
        gd_atomic_blocks_abort(b);
    return st;
}

gd_status gd_atomic_blocks_add(gd_atomic_blocks *b, size_t n, gd_error *err)
{
    assert(b != NULL && b->buf != NULL && n <= b->line_max);
    b->used += n;
    if (b->used < GD_ATOMIC_BLOCK)
        return GD_OK;
    gd_status st = gd_atomic_file_write(&b->file, b->buf, GD_ATOMIC_BLOCK, err);
    if (st != GD_OK) {
        gd_atomic_blocks_abort(b);
        return st;
    }
    b->used -= GD_ATOMIC_BLOCK;
    memmove(b->buf, b->buf + GD_ATOMIC_BLOCK, b->used);
    return GD_OK;
}

gd_status gd_atomic_blocks_finish(gd_atomic_blocks *b, gd_error *err)
{
    assert(b != NULL && b->buf != NULL);
    gd_status st = gd_atomic_file_write(&b->file, b->buf, b->used, err);
    if (st == GD_OK)
        st = gd_atomic_file_finish(&b->file, err);   /* aborts f itself on failure */
    buffer_give(b->buf);
    b->buf = NULL;
    return st;
}

void gd_atomic_blocks_abort(gd_atomic_blocks *b)
{
    assert(b != NULL);
    buffer_give(b->buf);
    b->buf = NULL;
    gd_atomic_file_abort(&b->file);
}

/* One level: 0 if dir exists as a folder afterwards, else an errno value. */
static int make_one(const char *dir)
{
    if (mkdir(dir, 0777) == 0)
        return 0;
    int e = errno;
    struct stat sb;
    /* EEXIST, or a race with another process making it: fine if a folder. */
    if (stat(dir, &sb) == 0)
        return S_ISDIR(sb.st_mode) ? 0 : ENOTDIR;
    return e;
}

static gd_status mkdirs_error(const char *dir, const char *part, int e, gd_error *err)
{
    if (strcmp(dir, part) == 0)
        return gd_error_set(err, GD_ERR_IO, "cannot create folder '%s': %s", dir, strerror(e));
    return gd_error_set(err, GD_ERR_IO, "cannot create folder '%s': '%s': %s", dir, part,
                        strerror(e));
}

gd_status gd_atomic_file_mkdirs(const char *dir, gd_error *err)
{
    assert(dir != NULL);
    char buf[GD_ATOMIC_PATH_MAX];
    size_t len = strlen(dir);
    if (len == 0)
        return gd_error_set(err, GD_ERR_IO, "cannot create a folder with an empty name");
    if (len >= sizeof buf)
        return gd_error_set(err, GD_ERR_IO,
                            "cannot create folder '%.64s...': path longer than %d bytes", dir,
                            GD_ATOMIC_PATH_MAX - 1);
    memcpy(buf, dir, len + 1);
    while (len > 1 && buf[len - 1] == '/')
        buf[--len] = '\0';

    /* Each prefix ending before a '/' (skipping a leading one), then the whole. */
    for (size_t i = 1; i < len; i++) {
        if (buf[i] != '/' || buf[i - 1] == '/')
            continue;
        buf[i] = '\0';
        int e = make_one(buf);
        if (e != 0)
            return mkdirs_error(dir, buf, e, err);
        buf[i] = '/';
    }
    int e = make_one(buf);
    return e != 0 ? mkdirs_error(dir, buf, e, err) : GD_OK;
}
