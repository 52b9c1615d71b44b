/* gd_text_file.h — opening and reading the small text files a user names
 * (case files, stiffness tables) so that no such name can hang or flood the
 * reader: only regular files of at most GD_TEXT_FILE_MAX_BYTES, read a line
 * at a time with the line-length limit applied as the bytes arrive, and
 * every line checked to be UTF-8 text without NUL bytes.
 *
 * It formats no "path:line:" prefixes: each reader words its own messages
 * around the reasons this gives.
 */
#ifndef GD_TEXT_FILE_H
#define GD_TEXT_FILE_H

#include <stddef.h>
#include <stdio.h>

#include "geardyn/status.h"

/* 1 MiB: a case file is a few kB, a stiffness table of 10^4 rows ~200 kB. */
#define GD_TEXT_FILE_MAX_BYTES ((size_t)1 << 20)

/* Opens path for reading. Never blocks (a FIFO is opened non-blocking and
 * refused). On failure *out is NULL and why holds the reason: GD_ERR_IO
 * with strerror's text when it cannot be opened or examined, GD_ERR_INPUT
 * with "is a directory, not a regular file", "is a FIFO, ...", "is
 * 2097152 bytes; at most 1048576 (1 MiB) are read" and the like. */
gd_status gd_text_file_open(const char *path, FILE **out, char *why, size_t why_size);

typedef enum {
    GD_TEXT_LINE,        /* a line in buf */
    GD_TEXT_END,         /* end of file, nothing read */
    GD_TEXT_TOO_LONG,    /* more than max_text characters: reading stopped there */
    GD_TEXT_NUL,         /* a NUL byte at *column */
    GD_TEXT_BAD_UTF8,    /* an invalid UTF-8 sequence starting at *column */
    GD_TEXT_TOO_BIG,     /* the file passed GD_TEXT_FILE_MAX_BYTES while being read */
    GD_TEXT_READ_ERROR   /* ferror; errno says why */
} gd_text_result;

/* Reads one line (the '\n' dropped, a final '\r' kept) into buf, which
 * holds max_text + 1 bytes, NUL-terminated, its length in *len. *bytes
 * counts the bytes read from the file so far (start it at 0). On
 * GD_TEXT_NUL and GD_TEXT_BAD_UTF8 *column is the 1-based byte column. */
gd_text_result gd_text_file_read_line(FILE *fp, char *buf, size_t max_text, size_t *len,
                                      size_t *bytes, size_t *column);

/* A reason for a failed read, e.g. "invalid UTF-8 at column 9 (bytes 0xC3
 * 0x28)", "a NUL byte at column 5", "line is longer than the 197
 * characters allowed"; buf and len as gd_text_file_read_line left them. */
void gd_text_file_describe(gd_text_result r, const char *buf, size_t len, size_t max_text,
                           size_t column, char *out, size_t size);

#endif
