/* gd_text_file.c — opens and reads the small text files a user names
 * (gd_text_file.h): regular files only, at most 1 MiB, a line at a time
 * with the length limit applied as the bytes arrive, UTF-8 (RFC 3629: no
 * overlong forms, no surrogates, nothing above U+10FFFF) without NUL bytes.
 *
 * What it deliberately does not do: parse anything, or word "path:line:"
 * messages (each reader prefixes its own).
 */
#define _POSIX_C_SOURCE 200809L /* fdopen, O_CLOEXEC */

#include "gd_text_file.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *kind_of(mode_t mode)
{
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

gd_status gd_text_file_open(const char *path, FILE **out, char *why, size_t why_size)
{
    assert(path != NULL && out != NULL && why != NULL);
    *out = NULL;
    why[0] = '\0';
    /* Non-blocking, so that opening a FIFO without a writer returns at once;
     * it is refused below. */
    errno = 0;
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        snprintf(why, why_size, "%s", strerror(errno));
        return GD_ERR_IO;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        snprintf(why, why_size, "%s", strerror(errno));
        close(fd);
        return GD_ERR_IO;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(why, why_size, "is %s, not a regular file", kind_of(st.st_mode));
        close(fd);
        return GD_ERR_INPUT;
    }
    if ((unsigned long long)st.st_size > GD_TEXT_FILE_MAX_BYTES) {
        snprintf(why, why_size, "is %lld bytes; at most %zu (1 MiB) are read",
                 (long long)st.st_size, GD_TEXT_FILE_MAX_BYTES);
        close(fd);
        return GD_ERR_INPUT;
    }
    const int flags = fcntl(fd, F_GETFL);
    if (flags >= 0)
        (void)fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    FILE *fp = fdopen(fd, "r");
    if (fp == NULL) {
        snprintf(why, why_size, "%s", strerror(errno));
        close(fd);
        return GD_ERR_IO;
    }
    *out = fp;
    return GD_OK;
}

/* The length of the valid UTF-8 sequence at s (n bytes left), or 0. */
static size_t utf8_sequence(const unsigned char *s, size_t n)
{
    const unsigned char c = s[0];
    if (c < 0x80)
        return 1;
    size_t len;
    unsigned char lo = 0x80, hi = 0xBF;   /* range of the second byte */
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) { len = 3; lo = 0xA0; }                 /* no overlong */
    else if (c >= 0xE1 && c <= 0xEC) len = 3;
    else if (c == 0xED) { len = 3; hi = 0x9F; }                 /* no surrogates */
    else if (c >= 0xEE && c <= 0xEF) len = 3;
    else if (c == 0xF0) { len = 4; lo = 0x90; }                 /* no overlong */
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else if (c == 0xF4) { len = 4; hi = 0x8F; }                 /* <= U+10FFFF */
    else return 0;                                              /* 80..C1, F5..FF */
    if (n < len || s[1] < lo || s[1] > hi)
        return 0;
    for (size_t i = 2; i < len; i++)
        if (s[i] < 0x80 || s[i] > 0xBF)
            return 0;
    return len;
}

gd_text_result gd_text_file_read_line(FILE *fp, char *buf, size_t max_text, size_t *len,
                                      size_t *bytes, size_t *column)
{
    assert(fp != NULL && buf != NULL && len != NULL && bytes != NULL && column != NULL);
    size_t n = 0;
    bool any = false;
    int ch;
    *column = 0;
    buf[0] = '\0';
    while ((ch = getc(fp)) != EOF) {
        any = true;
        if (++*bytes > GD_TEXT_FILE_MAX_BYTES) {
            *len = n;
            return GD_TEXT_TOO_BIG;
        }
        if (ch == '\n')
            break;
        if (ch == '\r') {   /* CR LF, or CR at the end: the line ends */
            const int next = getc(fp);
            if (next == '\n' || next == EOF) {
                if (next == '\n')
                    ++*bytes;
                break;
            }
            ungetc(next, fp);
        }
        if (ch == '\0') {
            buf[n] = '\0';
            *len = n;
            *column = n + 1;
            return GD_TEXT_NUL;
        }
        if (n == max_text) {   /* stop at once: the rest of the line is never read */
            buf[n] = '\0';
            *len = n;
            return GD_TEXT_TOO_LONG;
        }
        buf[n++] = (char)ch;
    }
    buf[n] = '\0';
    *len = n;
    if (ferror(fp))
        return GD_TEXT_READ_ERROR;
    if (!any)
        return GD_TEXT_END;
    const unsigned char *s = (const unsigned char *)buf;
    for (size_t i = 0; i < n;) {
        const size_t k = utf8_sequence(s + i, n - i);
        if (k == 0) {
            *column = i + 1;
            return GD_TEXT_BAD_UTF8;
        }
        i += k;
    }
    return GD_TEXT_LINE;
}

void gd_text_file_describe(gd_text_result r, const char *buf, size_t len, size_t max_text,
                           size_t column, char *out, size_t size)
{
    switch (r) {
    case GD_TEXT_TOO_LONG:
        snprintf(out, size, "line is longer than the %zu characters allowed", max_text);
        break;
    case GD_TEXT_NUL:
        snprintf(out, size, "a NUL byte at column %zu: not a text file", column);
        break;
    case GD_TEXT_BAD_UTF8: {
        /* The bytes from the bad one on, up to 4. */
        char hex[32] = "";
        const unsigned char *s = (const unsigned char *)buf;
        size_t used = 0;
        for (size_t i = column - 1; i < len && i < column + 3 && used + 6 < sizeof hex; i++)
            used += (size_t)snprintf(hex + used, sizeof hex - used, "%s0x%02X",
                                     i == column - 1 ? "" : " ", s[i]);
        snprintf(out, size, "invalid UTF-8 at column %zu (bytes %s): the file must be UTF-8 text",
                 column, hex);
        break;
    }
    case GD_TEXT_TOO_BIG:
        snprintf(out, size, "more than %zu bytes (1 MiB): not read further",
                 GD_TEXT_FILE_MAX_BYTES);
        break;
    case GD_TEXT_READ_ERROR:
        snprintf(out, size, "cannot read: %s", strerror(errno));
        break;
    default:
        snprintf(out, size, "no error");
        break;
    }
}
