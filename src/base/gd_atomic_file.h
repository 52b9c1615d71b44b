/* gd_atomic_file.h — whole-file writes that never leave a half-written file
 * under the final name, and mkdir -p.
 *
 * A file is written to "<path>.tmp.<pid>" in the same folder and renamed
 * onto <path> (rename(2) within one file system replaces the name in one
 * step), so a reader sees the old file or the complete new one, never a
 * part. On any failure the temporary is removed and GD_ERR_IO names the path
 * and strerror.
 *
 * Durability: no fsync. A failed or killed run cannot expose a partial file,
 * which is what the output contract needs; surviving a power cut in the
 * middle would need fsync of the file and the folder, which costs tens of
 * milliseconds per file on ordinary disks and buys nothing for results that
 * are re-computable.
 *
 * Use: open -> write ... -> finish (the temporary is complete on disk,
 * still under its temporary name) -> commit (rename). abort removes the
 * temporary in any state and may always be called. A caller writing
 * several files stages them all (finish) and commits only when every one
 * succeeded.
 *
 * Writes are unbuffered: each gd_atomic_file_write is one write(2) of what
 * it is given, so a writer of many lines hands it whole blocks
 * (gd_atomic_blocks below), not a line at a time.
 */
#ifndef GD_ATOMIC_FILE_H
#define GD_ATOMIC_FILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "geardyn/status.h"

#define GD_ATOMIC_PATH_MAX 4096

typedef enum {
    GD_ATOMIC_IDLE,       /* nothing on disk from this object */
    GD_ATOMIC_OPEN,       /* fp open on the temporary */
    GD_ATOMIC_STAGED,     /* temporary complete and closed */
    GD_ATOMIC_COMMITTED   /* renamed onto path */
} gd_atomic_state;

/* Caller storage; no heap memory. Zero-initialise or let open fill it. */
typedef struct {
    FILE *fp;                              /* the temporary while OPEN */
    gd_atomic_state state;
    bool over_spare;                       /* written over a spare: cut at finish */
    char path[GD_ATOMIC_PATH_MAX];         /* final name */
    char tmp_path[GD_ATOMIC_PATH_MAX + 32];
} gd_atomic_file;

/* Creates "<path>.tmp.<pid>" for writing (binary, no stdio buffer: stdio
 * would first top up its 4 KiB buffer from each block and write it apart,
 * and every block after the first would begin off a page boundary). */
gd_status gd_atomic_file_open(gd_atomic_file *f, const char *path, gd_error *err);
/* fwrite of n bytes to the temporary; on failure aborts f. From
 * GD_ATOMIC_RESERVE_MIN bytes on, the blocks are allocated first, in one
 * call (Linux fallocate; gd_atomic_file.c says why). */
#define GD_ATOMIC_RESERVE_MIN ((size_t)256 << 10)
gd_status gd_atomic_file_write(gd_atomic_file *f, const void *data, size_t n,
                               gd_error *err);
/* Flushes and closes the temporary, checking for write errors; on failure
 * aborts f. After success f is STAGED. */
gd_status gd_atomic_file_finish(gd_atomic_file *f, gd_error *err);
/* finish (if still OPEN), then rename onto path; on failure aborts f. */
gd_status gd_atomic_file_commit(gd_atomic_file *f, gd_error *err);
/* Closes and removes the temporary unless committed. Idempotent. */
void gd_atomic_file_abort(gd_atomic_file *f);

/* open + write + commit of one buffer. */
gd_status gd_atomic_file_write_all(const char *path, const void *data, size_t n,
                                   gd_error *err);

/* A file of lines written in blocks of exactly GD_ATOMIC_BLOCK bytes, so
 * that every write but the last begins and ends on a GD_ATOMIC_BLOCK
 * boundary of the file. Why: the page cache (Linux 6.x; ext4 among others)
 * sizes the folios of a write by its length and the alignment of its
 * offset. Blocks of about 1 MiB, each starting where the last line ended,
 * each began with a single page and went on in folios of growing size,
 * and lines written through stdio went in 4 KiB writes, a page each;
 * every folio costs its allocation and block reservation in write(2).
 * Exact blocks make one folio each (README, Speed, Writing, third round:
 * the six cases of examples/paper.ini, 2 093 folios before, 114 after).
 * Why 512 KiB: the block is copied out of the buffer by write(2), and a
 * buffer larger than a core's L2 (512 KiB on this host's Zen 3) has
 * likely lost its first half to L3 or memory by then. In ABBA order, the
 * write calls of a 20-case `run --jobs 2` (eight buffers filling at once)
 * took 38.0 ms of thread CPU time with 1 MiB blocks (third quartile 51.4),
 * 34.0 ms with 512 KiB (38.6), and response.csv / solve in `gd_bench
 * --writing` was lower with 512 KiB in each of four pairs (README, Speed,
 * Writing, the block size). Smaller blocks cost more folios and write
 * calls: 256 KiB 43.8 ms, 128 KiB 51.6, 64 KiB 60.4 in one sitting.
 * The buffer holds a block and one line more: a line is made in
 * place at gd_atomic_blocks_end, and when the block is full it is written
 * whole and the part of the line past it moves to the front.
 *
 * Use: open -> (make a line of at most line_max bytes at end(); add(n))
 * ... -> finish (writes the rest; f is STAGED: commit b.file to rename it)
 * or abort. Any failure aborts: the temporary is removed. */
#define GD_ATOMIC_BLOCK ((size_t)512 << 10)
#define GD_ATOMIC_LINE_MAX ((size_t)4096)  /* the largest line_max */
typedef struct {
    gd_atomic_file file;
    char *buf;                           /* GD_ATOMIC_BLOCK + line_max bytes at least */
    size_t used, line_max;
} gd_atomic_blocks;

/* line_max <= GD_ATOMIC_LINE_MAX. The buffer comes from gd_bigbuf (huge
 * pages, kept for the next file: gd_atomic_file.c says why) and goes back
 * to it at finish or abort. */
gd_status gd_atomic_blocks_open(gd_atomic_blocks *b, const char *path, size_t line_max,
                                gd_error *err);
/* Where the next line goes, with line_max bytes of room. */
static inline char *gd_atomic_blocks_end(const gd_atomic_blocks *b)
{
    return b->buf + b->used;
}
/* The n <= line_max bytes made at gd_atomic_blocks_end belong to the file;
 * a full block is written. */
gd_status gd_atomic_blocks_add(gd_atomic_blocks *b, size_t n, gd_error *err);
/* The bytes yet unwritten, then gd_atomic_file_finish; frees the buffer. */
gd_status gd_atomic_blocks_finish(gd_atomic_blocks *b, gd_error *err);
/* gd_atomic_file_abort, and frees the buffer. Idempotent. */
void gd_atomic_blocks_abort(gd_atomic_blocks *b);

/* Spares: files of a replaced folder written over instead of deleted
 * (README, Output files, "How a case folder is written"). Why: deleting
 * a replaced folder's 4.6 MB response.csv empties its page cache (0.2 ms
 * of CPU) and, where the disk is mounted with online discard, waits for
 * the discard of its blocks (0.2 ms more), while the next case's file
 * takes fresh pages and blocks of the same size. Written over, the old
 * file's cached pages and blocks are used again. A 20-case study
 * rewritten at --jobs 2 took 11-12 % longer than into an empty folder;
 * with spares the rewrite is 2.6-5.8 % faster (median pairs; README,
 * Speed, "Spares").
 *
 * gd_atomic_blocks_open asks the process's source of spares, when one is
 * set, for a file to write over under the new temporary's name (fn gets
 * the final name's last component, "response.csv", and the temporary's
 * path, and returns a descriptor open for writing on a file it has moved
 * there with gd_atomic_file_adopt, or -1). The bytes past the new end are
 * cut at finish, so the file is the same bytes as a new one. NULL: none. */
typedef int (*gd_atomic_spare_fn)(const char *name, const char *tmp_path);
void gd_atomic_file_set_spares(gd_atomic_spare_fn fn);

/* Moves old_path (a file geardyn wrote, in a folder it replaced) to
 * tmp_path and returns a descriptor open for writing on it, when nobody
 * could see it change: a regular file with one link, the owner, group and
 * permissions a new file in tmp_path's folder gets, on the same file
 * system, and open nowhere else (Linux: a write lease is refused when any
 * other descriptor is open on the file; the lease is given back at once).
 * Otherwise, or elsewhere than Linux, -1 and old_path is untouched. */
int gd_atomic_file_adopt(const char *old_path, const char *tmp_path);

/* mkdir -p: creates the folder and any missing parents (mode 0777 & umask).
 * An existing folder is success; an existing non-folder or a failed mkdir is
 * GD_ERR_IO naming the folder that could not be made. */
gd_status gd_atomic_file_mkdirs(const char *dir, gd_error *err);

#endif
