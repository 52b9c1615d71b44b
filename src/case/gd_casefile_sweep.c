/* gd_casefile_sweep.c — the [sweep NAME] sections of a case file (README.md,
 * case-file reference, [sweep NAME]): each key is checked alone while
 * reading, the section's required keys when it ends, and the swept values
 * against the key's own rules on the finished base case (so that
 * `from = -5` on the speed reads as the speed key's own message).
 *
 * What may be swept: a real-valued key of the case outside [case], [solver]
 * and [analysis] (the sweep sets the solver's times itself), and not one of
 * the mesh geometry (pair.* but backlash_um; a gear's teeth, face width,
 * profile shift, addendum, dedendum): a continued sweep carries the state
 * q, q' from one point to the next, and a change of the mesh radii or the
 * helix angle changes what those coordinates mean (R theta, the mesh
 * direction), so the carried state would be a jump, not a continuation.
 *
 * It does not run the sweep (src/io/gd_sweep.c) nor build the cases.
 */
#include "gd_casefile_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_casekeys.h"

/* The keys of a section, in the order of sweep_lines. */
static const char *const sweep_keys[] = {"key",          "from",           "to",
                                         "points",       "spacing",        "direction",
                                         "settle_periods", "record_periods", "save_points"};
enum { SK_KEY, SK_FROM, SK_TO, SK_POINTS, SK_SPACING, SK_DIRECTION, SK_SETTLE, SK_RECORD,
       SK_SAVE, SK_COUNT };
_Static_assert(SK_COUNT <= 16, "sweep_lines holds 16 keys");

/* Caps: a point is at most this many mesh periods settled, and recorded. */
#define SETTLE_MAX 100000
#define RECORD_MAX 100000
#define POINTS_MAX 100000

void gd_casefile_open_sweep(gd_casefile_reader *r, const char *name)
{
    char why[128];
    if (*name == '\0') {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sweep] needs a name, as in [sweep run-up]",
                         r->path, r->line);
        return;
    }
    if (!gd_casekeys_valid_id(name, why, sizeof why)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: sweep name '%s': %s", r->path, r->line, name,
                         why);
        return;
    }
    for (size_t i = 0; i < r->n_sweeps; i++)
        if (strcmp(r->sweeps[i].name, name) == 0) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s' is defined twice (first at line %d)", r->path,
                             r->line, name, r->sweeps[i].line);
            return;
        }
    if (r->n_sweeps == r->cap_sweeps) {
        size_t cap = r->cap_sweeps ? 2 * r->cap_sweeps : 2;
        gd_sweep_spec *p = realloc(r->sweeps, cap * sizeof *p);
        if (p == NULL) {
            gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
            return;
        }
        r->sweeps = p;
        int (*l)[16] = realloc(r->sweep_lines, cap * sizeof *l);
        if (l == NULL) {
            gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
            return;
        }
        r->sweep_lines = l;
        r->cap_sweeps = cap;
    }
    gd_sweep_spec *s = &r->sweeps[r->n_sweeps];
    memset(s, 0, sizeof *s);
    memset(r->sweep_lines[r->n_sweeps], 0, sizeof r->sweep_lines[0]);
    memcpy(s->name, name, strlen(name) + 1);
    s->line = r->line;
    s->spacing = GD_SWEEP_LINEAR;
    s->direction = GD_SWEEP_UP;
    s->settle_periods = -1;
    s->record_periods = 60;
    r->cur_sweep = (long)r->n_sweeps++;
}

/* A whole number in [lo, hi]. */
static bool parse_count(const char *s, long lo, long hi, long *out)
{
    if (*s == '\0')
        return false;
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

/* Whether section.key k changes the mesh geometry (see the file comment). */
static bool geometry_key(size_t k)
{
    int sec = gd_casekeys_section_of(k);
    const char *n = gd_casekeys_name(k);
    if (sec == GD_SEC_PAIR)
        return strcmp(n, "backlash_um") != 0;
    if (sec == GD_SEC_PINION || sec == GD_SEC_GEAR)
        return strcmp(n, "teeth") == 0 || strcmp(n, "face_width_mm") == 0 ||
               strcmp(n, "profile_shift") == 0 || strcmp(n, "addendum_coeff") == 0 ||
               strcmp(n, "dedendum_coeff") == 0;
    return false;
}

static void sweep_key_key(gd_casefile_reader *r, gd_sweep_spec *s, const char *value)
{
    long k = gd_casefile_find_dotted(value);
    if (k < 0) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: sweep '%s': key = %s: unknown key; name a numeric case-file "
                         "key as section.key (operation.pinion_speed_rpm)",
                         r->path, r->line, s->name, value);
        return;
    }
    if (!gd_casekeys_real((size_t)k)) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: sweep '%s': key = %s: not a numeric key; a sweep steps a real "
                         "number",
                         r->path, r->line, s->name, value);
        return;
    }
    int sec = gd_casekeys_section_of((size_t)k);
    if (sec == GD_SEC_SOLVER || sec == GD_SEC_ANALYSIS || sec == GD_SEC_CASE) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: sweep '%s': key = %s: cannot be swept (the sweep sets the "
                         "solver's times itself)",
                         r->path, r->line, s->name, value);
        return;
    }
    if (geometry_key((size_t)k)) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: sweep '%s': key = %s: changes the mesh geometry, across which "
                         "a continued state means nothing; vary it in a [study NAME]",
                         r->path, r->line, s->name, value);
        return;
    }
    snprintf(s->key, sizeof s->key, "%s", value);
}

static void sweep_save_points(gd_casefile_reader *r, gd_sweep_spec *s, const char *value)
{
    char text[1024];
    if (strlen(value) >= sizeof text) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: sweep '%s': save_points is too long", r->path,
                         r->line, s->name);
        return;
    }
    memcpy(text, value, strlen(value) + 1);
    size_t n = 0;
    for (char *p = text, *next; p != NULL; p = next) {
        char *comma = strchr(p, ',');
        next = comma != NULL ? comma + 1 : NULL;
        if (comma != NULL)
            *comma = '\0';
        const char *item = gd_casefile_trim(p);
        double v;
        if (!gd_casefile_parse_number(item, &v)) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': save_points = %s: value %zu '%s' is not a "
                             "number",
                             r->path, r->line, s->name, value, n + 1, item);
            return;
        }
        if (n == GD_SWEEP_MAX_SAVE) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': save_points = %s: more than %d values", r->path,
                             r->line, s->name, value, GD_SWEEP_MAX_SAVE);
            return;
        }
        s->save[n++] = v;
    }
    s->n_save = n;
}

void gd_casefile_sweep_key(gd_casefile_reader *r, const char *name, const char *value)
{
    gd_sweep_spec *s = &r->sweeps[r->cur_sweep];
    int *lines = r->sweep_lines[r->cur_sweep];
    int which = -1;
    for (int i = 0; i < SK_COUNT; i++)
        if (strcmp(sweep_keys[i], name) == 0)
            which = i;
    if (which < 0) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: unknown key '%s' in [sweep %s]; a sweep takes key, from, to, "
                         "points, spacing, direction, settle_periods, record_periods and "
                         "save_points",
                         r->path, r->line, name, s->name);
        return;
    }
    if (lines[which] > 0) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: sweep '%s': %s is set twice (first at line %d)",
                         r->path, r->line, s->name, name, lines[which]);
        return;
    }
    lines[which] = r->line;
    long n;
    switch (which) {
    case SK_KEY:
        sweep_key_key(r, s, value);
        break;
    case SK_FROM:
    case SK_TO:
        if (!gd_casefile_parse_number(value, which == SK_FROM ? &s->from : &s->to))
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: sweep '%s': %s = %s: not a number",
                             r->path, r->line, s->name, name, value);
        break;
    case SK_POINTS:
        if (!parse_count(value, 2, POINTS_MAX, &n))
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': points = %s: must be an integer in [2, %d]",
                             r->path, r->line, s->name, value, POINTS_MAX);
        else
            s->points = (int)n;
        break;
    case SK_SPACING:
        if (strcmp(value, "linear") == 0)
            s->spacing = GD_SWEEP_LINEAR;
        else if (strcmp(value, "log") == 0)
            s->spacing = GD_SWEEP_LOG;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': spacing = %s: must be linear or log", r->path,
                             r->line, s->name, value);
        break;
    case SK_DIRECTION:
        if (strcmp(value, "up") == 0)
            s->direction = GD_SWEEP_UP;
        else if (strcmp(value, "down") == 0)
            s->direction = GD_SWEEP_DOWN;
        else if (strcmp(value, "both") == 0)
            s->direction = GD_SWEEP_BOTH;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': direction = %s: must be up, down or both",
                             r->path, r->line, s->name, value);
        break;
    case SK_SETTLE:
        if (strcmp(value, "auto") == 0)
            s->settle_periods = -1;
        else if (parse_count(value, 0, SETTLE_MAX, &n))
            s->settle_periods = (int)n;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': settle_periods = %s: must be auto or an "
                             "integer in [0, %d]",
                             r->path, r->line, s->name, value, SETTLE_MAX);
        break;
    case SK_RECORD:
        if (parse_count(value, 2, RECORD_MAX, &n))
            s->record_periods = (int)n;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': record_periods = %s: must be an integer in "
                             "[2, %d]",
                             r->path, r->line, s->name, value, RECORD_MAX);
        break;
    default:
        sweep_save_points(r, s, value);
        break;
    }
}

void gd_casefile_close_sweep(gd_casefile_reader *r)
{
    const gd_sweep_spec *s = &r->sweeps[r->cur_sweep];
    const int *lines = r->sweep_lines[r->cur_sweep];
    static const int required[] = {SK_KEY, SK_FROM, SK_TO, SK_POINTS};
    for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
        if (lines[required[i]] == 0) {
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: sweep '%s': missing key %s", r->path,
                             s->line, s->name, sweep_keys[required[i]]);
            return;
        }
    if (!(s->from < s->to)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: sweep '%s': to = %.17g: must be > from = %.17g",
                         r->path, lines[SK_TO], s->name, s->to, s->from);
        return;
    }
    if (s->spacing == GD_SWEEP_LOG && !(s->from > 0.0)) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: sweep '%s': spacing = log needs from > 0 (from = %.17g)",
                         r->path, lines[SK_SPACING], s->name, s->from);
        return;
    }
    for (size_t i = 0; i < s->n_save; i++)
        if (!(s->save[i] >= s->from && s->save[i] <= s->to)) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': save_points: %.17g is outside from .. to = "
                             "%.17g .. %.17g",
                             r->path, lines[SK_SAVE], s->name, s->save[i], s->from, s->to);
            return;
        }
}

void gd_casefile_finish_sweeps(gd_casefile_reader *r, const gd_case_list *list)
{
    if (r->n_sweeps == 0)
        return;
    /* With studies the base case is not in the list: check it here. */
    if (r->n_studies > 0)
        gd_casefile_check_case(r, &r->base, r->base_origin);
    for (size_t i = 0; i < r->n_sweeps && !gd_casefile_failed(r); i++) {
        gd_sweep_spec *s = &r->sweeps[i];
        const int *lines = r->sweep_lines[i];
        if (gd_case_list_find(list, s->name) >= 0) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: sweep '%s': a case has the same id; OUT/%s/ cannot hold "
                             "both",
                             r->path, s->line, s->name, s->name);
            return;
        }
        s->base = r->base;
        snprintf(s->base.id, sizeof s->base.id, "%s", s->name);
        snprintf(s->base.study, sizeof s->base.study, "%s", "");
        /* Both ends through the key's own rules (a speed > 0, a ratio < 1). */
        long k = gd_casefile_find_dotted(s->key);
        const double ends[2] = {s->from, s->to};
        for (int e = 0; e < 2 && !gd_casefile_failed(r); e++) {
            char text[64];
            snprintf(text, sizeof text, "%.17g", ends[e]);
            gd_case_spec scratch = s->base;
            gd_casekey_where w = {r->path, lines[e == 0 ? SK_FROM : SK_TO], r->dir, NULL};
            r->st = gd_casekeys_apply(&scratch, (size_t)k, text, &w, r->err);
        }
    }
}

void gd_casefile_sweeps_fini(gd_casefile_reader *r)
{
    free(r->sweeps);
    free(r->sweep_lines);
    r->sweeps = NULL;
    r->sweep_lines = NULL;
}
