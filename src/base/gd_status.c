/* gd_status.c — status strings and first-error-wins recording. */
#include "geardyn/status.h"

#include <assert.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

static const char *const status_strings[] = {
#define GD_STATUS_STRING(name, msg) msg,
    GD_STATUS_LIST(GD_STATUS_STRING)
#undef GD_STATUS_STRING
};

const char *gd_status_string(gd_status s)
{
    if ((unsigned)s >= (unsigned)GD_STATUS_COUNT)
        return "unknown status";
    return status_strings[s];
}

void gd_error_init(gd_error *err)
{
    err->status = GD_OK;
    err->message[0] = '\0';
    err->key[0] = '\0';
    err->detail = 0;
}

gd_status gd_error_set(gd_error *err, gd_status s, const char *fmt, ...)
{
    if (err == NULL || err->status != GD_OK || s == GD_OK)
        return s;
    err->status = s;
    err->key[0] = '\0';
    err->detail = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return s;
}

static void set_key(gd_error *err, bool restated, const char *fmt, va_list ap)
{
    if (err == NULL || err->status == GD_OK || err->key[0] != '\0')
        return;
    vsnprintf(err->key, sizeof err->key, fmt, ap);
    const char *colon = restated ? strstr(err->message, ": ") : NULL;
    err->detail = colon != NULL ? (unsigned)(colon - err->message) + 2u : 0u;
}

void gd_error_set_key(gd_error *err, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    set_key(err, false, fmt, ap);
    va_end(ap);
}

void gd_error_set_key_restated(gd_error *err, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    set_key(err, true, fmt, ap);
    va_end(ap);
}

const char *gd_error_detail(const gd_error *err)
{
    assert(err != NULL);
    return err->message + (err->detail < sizeof err->message ? err->detail : 0u);
}
