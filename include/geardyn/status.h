/* geardyn/status.h — the one status type of the solver library and the one place
 * that records an error with its context.
 *
 * Every fallible library function returns gd_status and, on failure, fills a
 * caller-owned gd_error with a sentence for a person ("t = 0.01234 s:
 * delta = nan"). The first error recorded is kept (cairo's sticky status):
 * later gd_error_set calls on an error that already holds one do nothing, so
 * the root cause is what the user reads. The library never prints and never
 * aborts on data errors; programmer errors are assert()s.
 */
#ifndef GEARDYN_STATUS_H
#define GEARDYN_STATUS_H

#include <stddef.h>

#include "geardyn/export.h"

/* X-macro list: name, short message (as SUNDIALS' SUN_ERR_CODE_LIST). */
#define GD_STATUS_LIST(X)                                         \
    X(GD_OK, "success")                                           \
    X(GD_ERR_INPUT, "invalid input")                              \
    X(GD_ERR_IO, "input/output error")                            \
    X(GD_ERR_NOMEM, "out of memory")                              \
    X(GD_ERR_STIFFNESS, "unphysical mesh stiffness")              \
    X(GD_ERR_DIVERGED, "solution diverged")                       \
    X(GD_ERR_STEP, "step size control failed")                    \
    X(GD_ERR_NUMERIC, "numerical library failure")

typedef enum {
#define GD_STATUS_ENUM(name, msg) name,
    GD_STATUS_LIST(GD_STATUS_ENUM)
#undef GD_STATUS_ENUM
    GD_STATUS_COUNT
} gd_status;

#define GD_ERROR_MESSAGE_MAX 512
#define GD_ERROR_KEY_MAX 128

/* Caller storage: zero-initialise (gd_error e = {0};) or gd_error_init.
 *
 * key optionally names the case-file input at fault, so that a caller that
 * knows where each input came from (the CLI knows the case file's lines) can
 * say "paper.ini:53: model = paper_literal: ...": "section.key" as in the
 * case-file reference, or several comma-separated, most responsible first
 * ("solver.t_steady_s,solver.t_end_s,operation.pinion_speed_rpm"); "" when
 * no single input is to blame. detail is the offset in message past a
 * leading "subject: " that only restates that key's value, 0 if none. */
typedef struct {
    gd_status status;
    char message[GD_ERROR_MESSAGE_MAX];
    char key[GD_ERROR_KEY_MAX];
    unsigned detail;
} gd_error;

/* The short generic message of a status; a static string. */
GD_API const char *gd_status_string(gd_status s);

/* Sets *err to "no error": GD_OK, empty message and key. */
GD_API void gd_error_init(gd_error *err);

/* Records status s with a printf-style message unless err already holds an
 * error (the first one wins). err may be NULL. Returns s, so that callers
 * can write `return gd_error_set(err, GD_ERR_INPUT, "...", ...);`. */
GD_API gd_status gd_error_set(gd_error *err, gd_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Names the input(s) at fault (printf-style, "section.key[,section.key]")
 * for the error err holds; call it right after the gd_error_set of that
 * error. Does nothing when err is NULL, holds no error, or already has a key
 * (the innermost, most specific caller wins, like the message). */
GD_API void gd_error_set_key(gd_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The same, for a message whose text before its first ": " only restates
 * the first key's value ("stiffness model paper_literal: k <= 0 ..."), so
 * that gd_error_detail can leave it out where "key = value" is printed. */
GD_API void gd_error_set_key_restated(gd_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* err's message without the restated subject (the whole message when
 * there is none). */
GD_API const char *gd_error_detail(const gd_error *err);

#endif
