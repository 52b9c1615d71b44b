/* gdr_html.c — text buffer, HTML escaping, numbers to significant digits,
 * and the "{{name}}" template filler (gdr_html.h).
 *
 * Hand-written rather than taken from a library: Debian 12 packages no C
 * template engine (its Mustache and ctemplate are C++: libkainjow-mustache-dev,
 * libctemplate-dev), and Mustache renders a missing name as empty text where
 * this filler refuses it. glib (under pango) has g_markup_escape_text, but it
 * allocates per call and writes ' as &apos;; the escape here is a switch.
 */
#include "gdr_html.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void gdr_buf_init(gdr_buf *b)
{
    memset(b, 0, sizeof *b);
}

void gdr_buf_fini(gdr_buf *b)
{
    free(b->data);
    memset(b, 0, sizeof *b);
}

const char *gdr_buf_str(const gdr_buf *b)
{
    return b->data != NULL ? b->data : "";
}

/* Room for n more bytes and the NUL; doubles the capacity (amortised
 * linear). Sets the sticky flag on failure. */
static bool reserve(gdr_buf *b, size_t n)
{
    if (b->failed)
        return false;
    if (n > SIZE_MAX / 2 - b->len - 1) {
        b->failed = true;
        return false;
    }
    size_t need = b->len + n + 1;
    if (need <= b->cap)
        return true;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < need)
        cap *= 2;
    char *p = realloc(b->data, cap);
    if (p == NULL) {
        b->failed = true;
        return false;
    }
    b->data = p;
    b->cap = cap;
    return true;
}

void gdr_buf_append_n(gdr_buf *b, const char *s, size_t n)
{
    if (!reserve(b, n))
        return;
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
}

void gdr_buf_append(gdr_buf *b, const char *s)
{
    gdr_buf_append_n(b, s, strlen(s));
}

void gdr_buf_printf(gdr_buf *b, const char *fmt, ...)
{
    char small[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->failed = true;
        return;
    }
    if ((size_t)n < sizeof small) {
        gdr_buf_append_n(b, small, (size_t)n);
        return;
    }
    if (!reserve(b, (size_t)n))
        return;
    va_start(ap, fmt);
    vsnprintf(b->data + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

static const char *entity(char c)
{
    switch (c) {
    case '&': return "&amp;";
    case '<': return "&lt;";
    case '>': return "&gt;";
    case '"': return "&quot;";
    case '\'': return "&#39;";
    default: return NULL;
    }
}

void gdr_buf_escape(gdr_buf *b, const char *text)
{
    const char *run = text;
    for (const char *p = text; *p; p++) {
        const char *e = entity(*p);
        if (e == NULL)
            continue;
        gdr_buf_append_n(b, run, (size_t)(p - run));
        gdr_buf_append(b, e);
        run = p + 1;
    }
    gdr_buf_append(b, run);
}

char *gdr_html_escape(const char *text, char *out, size_t size)
{
    size_t k = 0;
    if (size == 0)
        return out;
    for (const char *p = text; *p; p++) {
        const char *e = entity(*p);
        size_t n = e ? strlen(e) : 1;
        if (k + n >= size)
            break;
        if (e)
            memcpy(out + k, e, n);
        else
            out[k] = *p;
        k += n;
    }
    out[k] = '\0';
    return out;
}

char *gdr_html_number(double x, int sig, char *out, size_t size)
{
    if (sig < 1)
        sig = 1;
    if (sig > 17)
        sig = 17;
    if (isnan(x)) {
        snprintf(out, size, "n/a");
        return out;
    }
    if (isinf(x)) {
        snprintf(out, size, "%s\xe2\x88\x9e", x < 0 ? "\xe2\x88\x92" : "");
        return out;
    }
    if (x == 0.0) {
        snprintf(out, size, "0");
        return out;
    }
    /* %e rounds first, so the exponent is that of the printed mantissa:
     * 9.996 to 3 digits is 1.00e+01, printed "10.0", not "10.00". */
    char e[64];
    snprintf(e, sizeof e, "%.*e", sig - 1, fabs(x));
    char *ep = strchr(e, 'e');
    int ex = ep ? atoi(ep + 1) : 0;
    const char *minus = x < 0 ? "\xe2\x88\x92" : "";
    if (ex >= -3 && ex < 5) {
        int dec = sig - 1 - ex;
        if (dec < 0)
            dec = 0;
        snprintf(out, size, "%s%.*f", minus, dec, fabs(x));
    } else {
        if (ep)
            *ep = '\0';
        snprintf(out, size, "%s%s&#8202;\xc3\x97&#8202;10<sup>%s%d</sup>", minus, e,
                 ex < 0 ? "\xe2\x88\x92" : "", ex < 0 ? -ex : ex);
    }
    return out;
}

void gdr_buf_number(gdr_buf *b, double x, int sig)
{
    char s[96];
    gdr_buf_append(b, gdr_html_number(x, sig, s, sizeof s));
}

char *gdr_html_value(double x, char *out, size_t size)
{
    return gdr_html_value_max(x, 6, out, size);
}

char *gdr_html_value_max(double x, int max_sig, char *out, size_t size)
{
    /* The shortest of 1..max_sig significant digits that prints x to
     * max_sig digits. */
    if (max_sig < 1)
        max_sig = 1;
    if (max_sig > 17)
        max_sig = 17;
    char want[64], got[64];
    snprintf(want, sizeof want, "%.*e", max_sig - 1, x);
    int sig = 1;
    for (; sig < max_sig; sig++) {
        snprintf(got, sizeof got, "%.*e", sig - 1, x);
        if (strtod(got, NULL) == strtod(want, NULL))
            break;
    }
    return gdr_html_number(x, sig, out, size);
}

void gdr_buf_value(gdr_buf *b, double x)
{
    char s[96];
    gdr_buf_append(b, gdr_html_value(x, s, sizeof s));
}

void gdr_buf_value_max(gdr_buf *b, double x, int max_sig)
{
    char s[96];
    gdr_buf_append(b, gdr_html_value_max(x, max_sig, s, sizeof s));
}

static const char *find_slot(const gdr_html_slot *slots, size_t nslots, const char *name,
                             size_t len)
{
    for (size_t i = 0; i < nslots; i++)
        if (strlen(slots[i].name) == len && memcmp(slots[i].name, name, len) == 0)
            return slots[i].value;
    return NULL;
}

gd_status gdr_html_fill(const char *tmpl, size_t n, const gdr_html_slot *slots,
                        size_t nslots, gdr_buf *out, gd_error *err)
{
    size_t i = 0, run = 0;
    while (i + 1 < n) {
        if (tmpl[i] != '{' || tmpl[i + 1] != '{') {
            i++;
            continue;
        }
        size_t start = i + 2, j = start;
        while (j + 1 < n && !(tmpl[j] == '}' && tmpl[j + 1] == '}'))
            j++;
        if (j + 1 >= n)
            return gd_error_set(err, GD_ERR_INPUT,
                                "report template: '{{' at byte %zu is never closed", i);
        const char *v = find_slot(slots, nslots, tmpl + start, j - start);
        if (v == NULL)
            return gd_error_set(err, GD_ERR_INPUT,
                                "report template: slot '{{%.*s}}' has no value", (int)(j - start),
                                tmpl + start);
        gdr_buf_append_n(out, tmpl + run, i - run);
        gdr_buf_append(out, v);
        i = j + 2;
        run = i;
    }
    gdr_buf_append_n(out, tmpl + run, n - run);
    if (out->failed)
        return gd_error_set(err, GD_ERR_NOMEM, "report: out of memory while filling the template");
    return GD_OK;
}
