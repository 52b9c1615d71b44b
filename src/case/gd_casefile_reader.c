/* gd_casefile_reader.c — what every file of the case-file reader shares:
 * the error latch that keeps the first error (the one the user reads), and
 * the small string and key helpers. It calls nothing of the reader's other
 * files, so they all depend on it and not on one another.
 */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "gd_casefile_impl.h"
#include "gd_casekeys.h"

void gd_casefile_fail(gd_casefile_reader *r, gd_status st, const char *fmt, ...)
{
    if (gd_casefile_failed(r))
        return;
    char msg[GD_ERROR_MESSAGE_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    r->st = st;
    gd_error_set(r->err, st, "%s", msg);
}

char *gd_casefile_trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* The key of "section.key", or -1. */
long gd_casefile_find_dotted(const char *name)
{
    const char *dot = strchr(name, '.');
    if (dot == NULL || (size_t)(dot - name) >= 32)
        return -1;
    char sec[32];
    memcpy(sec, name, (size_t)(dot - name));
    sec[dot - name] = '\0';
    int si = gd_casekeys_section_find(sec);
    return si >= 0 ? gd_casekeys_find(si, dot + 1) : -1;
}
