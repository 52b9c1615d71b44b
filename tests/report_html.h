/* report_html.h — what the report tests compare of an index.html: the page
 * without its volatile block (the date and the timings), so that two
 * reports of the same input compare equal. Header-only because only the
 * tests that link the report library (for the block's markers) need it.
 */
#ifndef GD_TEST_REPORT_HTML_H
#define GD_TEST_REPORT_HTML_H

#include <stdio.h>
#include <string.h>

#include "gd_test.h"
#include "gdr_report.h"

/* DIR/index.html without its volatile block; the caller frees it. */
static inline char *report_stable_html(const char *dir)
{
    char path[4096];
    const int n = snprintf(path, sizeof path, "%s/index.html", dir);
    assert_true(n > 0 && (size_t)n < sizeof path);
    char *t = gd_test_read_file(path, NULL);
    assert_non_null(t);
    char *a = strstr(t, GDR_REPORT_VOLATILE_BEGIN), *b = strstr(t, GDR_REPORT_VOLATILE_END);
    assert_non_null(a);
    assert_non_null(b);
    memmove(a, b, strlen(b) + 1);
    return t;
}

#endif
