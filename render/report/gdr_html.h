/* gdr_html.h — the small pieces the HTML report is built from: a growable
 * text buffer with a sticky failure flag (cairo's status idea: append
 * freely, check once at the end), HTML escaping of every text that comes
 * from outside the program (case ids, titles, paths), number formatting to
 * significant digits, and a template filler for "{{name}}" slots.
 *
 * Deliberately not here: any notion of the report's sections (gdr_report_*)
 * or of files (gdr_report.c writes them).
 */
#ifndef GDR_HTML_H
#define GDR_HTML_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/status.h"

/* Caller storage; zero-initialise or gdr_buf_init. Owns data: gdr_buf_fini. */
typedef struct {
    char *data;     /* NUL-terminated while len > 0 or after any append */
    size_t len, cap;
    bool failed;    /* an allocation failed: the content is incomplete */
} gdr_buf;

void gdr_buf_init(gdr_buf *b);
void gdr_buf_fini(gdr_buf *b);
/* The text ("" when empty); owned by b. */
const char *gdr_buf_str(const gdr_buf *b);

void gdr_buf_append_n(gdr_buf *b, const char *s, size_t n);
void gdr_buf_append(gdr_buf *b, const char *s);
void gdr_buf_printf(gdr_buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Appends text with & < > " ' replaced by entities (safe in element
 * content and in quoted attribute values). */
void gdr_buf_escape(gdr_buf *b, const char *text);

/* Escapes text into out[size] (truncated at a whole entity); returns out. */
char *gdr_html_escape(const char *text, char *out, size_t size);

/* A number to sig significant digits, as HTML: plain decimals for
 * 1e-3 <= |x| < 1e5 ("0.00560", "1759"), else "5.60 × 10<sup>−9</sup>"
 * (U+00D7, U+2212). Zero prints "0", NaN "n/a", Inf "∞". sig in [1, 17].
 * Returns out. */
char *gdr_html_number(double x, int sig, char *out, size_t size);
/* The same appended to b. */
void gdr_buf_number(gdr_buf *b, double x, int sig);
/* An input value as a person wrote it: up to 6 significant digits with
 * trailing zeros dropped ("100", "0.05", "7.6 × 10<sup>8</sup>"). */
char *gdr_html_value(double x, char *out, size_t size);
void gdr_buf_value(gdr_buf *b, double x);
/* The same with at most max_sig digits: a published value as the paper
 * prints it (8.5, 0.002, 15.2), not padded to a fixed precision (8.50). */
char *gdr_html_value_max(double x, int max_sig, char *out, size_t size);
void gdr_buf_value_max(gdr_buf *b, double x, int max_sig);

/* One template slot: "{{name}}" in the template is replaced by value
 * (already HTML: the filler does not escape). */
typedef struct {
    const char *name;
    const char *value;
} gdr_html_slot;

/* Appends tmpl[0..n) to out with every {{name}} replaced. A slot name that
 * the template uses but slots do not give, or an unterminated "{{", is
 * GD_ERR_INPUT naming it (a template and the code that fills it must
 * agree). Slots the template does not use are allowed. */
gd_status gdr_html_fill(const char *tmpl, size_t n, const gdr_html_slot *slots,
                        size_t nslots, gdr_buf *out, gd_error *err);

#endif
