/* gd_casefile.c — reads an INI case file with inih into the list of cases it
 * defines (README.md's case-file reference is the user's reference).
 *
 * inih is driven through ini_parse_stream with our own line reader, because
 * Debian's build hands the handler no line numbers (INI_HANDLER_LINENO 0)
 * and silently splits lines longer than INI_MAX_LINE. The reader, called once
 * per physical line, therefore:
 *   - reads through gd_text_file: a regular file of at most 1 MiB, every
 *     line UTF-8 without NUL bytes (an error naming the line otherwise);
 *   - counts lines, so the key handler knows where it is;
 *   - refuses a line that does not fit inih's buffer instead of truncating
 *     it, and stops reading at its first byte too many;
 *   - strips leading blanks, so an indented line is never taken for inih's
 *     multi-line continuation of the previous value;
 *   - checks each line's syntax with inih's own rules (inline ';' comments
 *     after a blank), so a malformed line gets a message, not a bare number;
 *   - tracks the current section itself (inih truncates long section names
 *     and does not report empty sections).
 * It returns NULL after the first error, which ends the parse: the first
 * error is the one the user reads.
 *
 * This file is the reader itself: the line reader, sections, the keys of
 * ordinary sections, gd_casefile_load and the list's lookups. The error
 * latch and the string helpers all the reader's files share are in
 * gd_casefile_reader.c, below them all. It does not
 * read studies or build the case list (gd_casefile_study.c), does not read
 * or check [sensitivity] (gd_casefile_sensitivity.c), [sweep NAME]
 * (gd_casefile_sweep.c) or [montecarlo NAME] (gd_casefile_montecarlo.c),
 * and does not set or
 * format single keys outside a file (gd_casefile_value.c).
 */
#include "geardyn/casefile.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "gd_casefile_impl.h"
#include "gd_casekeys.h"
#include "gd_text_file.h"

/* ---- small string helpers ---------------------------------------------- */

/* inih's rule for where a name or value ends: at a character of `chars`, or
 * at an inline ';' comment that follows a blank. */
static const char *find_chars_or_comment(const char *s, const char *chars)
{
    bool was_space = false;
    while (*s && !(chars != NULL && strchr(chars, *s)) && !(was_space && *s == ';')) {
        was_space = isspace((unsigned char)*s) != 0;
        s++;
    }
    return s;
}

/* ---- sections ---------------------------------------------------------- */

/* Ends the current section: a study with no varied key is an error. */
static void close_section(gd_casefile_reader *r)
{
    if (r->cur_study >= 0 && !gd_casefile_failed(r)) {
        const gd_casefile_study *s = &r->studies[r->cur_study];
        if (s->n_lists == 0)
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: study '%s' varies no key; add a list such as "
                             "pair.helix_angle_deg = 10, 18, 25",
                             r->path, s->line, s->name);
    }
    if (r->cur_sweep >= 0 && !gd_casefile_failed(r))
        gd_casefile_close_sweep(r);
    if (r->cur_mc >= 0 && !gd_casefile_failed(r))
        gd_casefile_close_montecarlo(r);
    r->section = -1;
    r->cur_study = -1;
    r->cur_sweep = -1;
    r->cur_mc = -1;
    r->in_sens = false;
    r->report_section = 0;
}

static void unknown_section(gd_casefile_reader *r, const char *name)
{
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    static const char *const report_sections[] = {"review", "reproduces", "report"};
    for (int s = 0; s < GD_SEC_COUNT + 3; s++) {
        const char *cand = s < GD_SEC_COUNT ? gd_casekeys_section_name(s)
                                            : report_sections[s - GD_SEC_COUNT];
        size_t d = gd_casekeys_distance(name, cand);
        if (d < best_d && gd_casekeys_close(name, cand)) {
            best = cand;
            best_d = d;
        }
    }
    if (best != NULL)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: unknown section [%s]; did you mean [%s]?",
                         r->path, r->line, name, best);
    else if (gd_casekeys_close(name, "study"))
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: unknown section [%s]; did you mean [study NAME]?",
                         r->path, r->line, name);
    else
        gd_casefile_fail(
            r, GD_ERR_INPUT,
            "%s:%d: unknown section [%s]; the sections are [case], [pair], [pinion], [gear], "
            "[operation], [stiffness], [damping], [excitation], [solver], [analysis], "
            "[study NAME], [sensitivity], [sweep NAME], [montecarlo NAME], [review], "
            "[reproduces] and [report]",
            r->path, r->line, name);
}


/* The text between '[' and ']', already trimmed. */
static void open_section(gd_casefile_reader *r, char *name)
{
    close_section(r);
    if (gd_casefile_failed(r))
        return;
    if (strncmp(name, "study", 5) == 0 && (name[5] == '\0' || isspace((unsigned char)name[5]))) {
        gd_casefile_open_study(r, gd_casefile_trim(name + 5));
        return;
    }
    if (strncmp(name, "sweep", 5) == 0 && (name[5] == '\0' || isspace((unsigned char)name[5]))) {
        gd_casefile_open_sweep(r, gd_casefile_trim(name + 5));
        return;
    }
    if (strncmp(name, "montecarlo", 10) == 0 &&
        (name[10] == '\0' || isspace((unsigned char)name[10]))) {
        gd_casefile_open_montecarlo(r, gd_casefile_trim(name + 10));
        return;
    }
    if (strncmp(name, "sensitivity", 11) == 0 &&
        (name[11] == '\0' || isspace((unsigned char)name[11]))) {
        gd_casefile_open_sensitivity(r, gd_casefile_trim(name + 11));
        return;
    }
    if (gd_casefile_open_report_section(r, name))
        return;
    int s = gd_casekeys_section_find(name);
    if (s < 0) {
        unknown_section(r, name);
        return;
    }
    r->section = s;
}

/* ---- the line reader --------------------------------------------------- */

/* Checks one line (leading blanks already stripped) with inih's rules and
 * opens sections. */
static void check_line(gd_casefile_reader *r, const char *s)
{
    if (*s == '\0' || *s == ';' || *s == '#')
        return;
    if (*s == '[') {
        const char *end = find_chars_or_comment(s + 1, "]");
        if (*end != ']') {
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s: missing ']' of the section header",
                             r->path, r->line, s);
            return;
        }
        const char *rest = end + 1;
        while (isspace((unsigned char)*rest))
            rest++;
        if (*rest != '\0' && *rest != ';' && *rest != '#') {
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s: text after the section header", r->path,
                             r->line, s);
            return;
        }
        /* A copy: trimming must not change the line inih is given. */
        char name[GD_PATH_MAX];
        snprintf(name, sizeof name, "%.*s", (int)(end - (s + 1)), s + 1);
        open_section(r, gd_casefile_trim(name));
        return;
    }
    const char *end = find_chars_or_comment(s, "=:");
    if (*end != '=' && *end != ':') {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: %s: expected key = value, a [section] or a comment", r->path,
                         r->line, s);
        return;
    }
    if (end == s)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s: missing key name before '%c'", r->path,
                         r->line, s, *end);
}

/* An ini_reader: fgets-shaped, called once per physical line. */
static char *read_line(char *str, int num, void *stream)
{
    gd_casefile_reader *r = stream;
    if (gd_casefile_failed(r))
        return NULL;
    /* inih needs 3 bytes beyond the text ('\r', '\n', '\0'). */
    assert(num > 3);
    char buf[1024];
    size_t max_text = (size_t)num - 3;
    if (max_text > sizeof buf - 1)
        max_text = sizeof buf - 1;     /* an inih built with longer lines: our buffer rules */
    size_t len = 0, column = 0;
    const gd_text_result got = gd_text_file_read_line(r->fp, buf, max_text, &len, &r->bytes,
                                                      &column);
    if (got == GD_TEXT_END)
        return NULL;
    if (got == GD_TEXT_READ_ERROR) {
        gd_casefile_fail(r, GD_ERR_IO, "%s: cannot read: %s", r->path, strerror(errno));
        return NULL;
    }
    r->line++;
    if (got != GD_TEXT_LINE) {
        char why[160];
        gd_text_file_describe(got, buf, len, max_text, column, why, sizeof why);
        if (got == GD_TEXT_TOO_BIG)
            gd_casefile_fail(r, GD_ERR_INPUT, "%s: %s", r->path, why);
        else
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s", r->path, r->line, why);
        return NULL;
    }
    char *s = buf;
    if (r->line == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF)
        s += 3;                          /* UTF-8 byte-order mark */
    while (isspace((unsigned char)*s))
        s++;
    check_line(r, s);
    if (gd_casefile_failed(r))
        return NULL;
    size_t n = strlen(s);
    memcpy(str, s, n);
    str[n] = '\n';
    str[n + 1] = '\0';
    return str;
}

/* ---- keys of ordinary sections ----------------------------------------- */

static void unknown_key(gd_casefile_reader *r, const char *name)
{
    const char *sec = gd_casekeys_section_name(r->section);
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    size_t n = gd_casekeys_count();
    for (size_t k = 0; k < n; k++) {
        if (gd_casekeys_section_of(k) != r->section)
            continue;
        size_t d = gd_casekeys_distance(name, gd_casekeys_name(k));
        if (d < best_d && gd_casekeys_close(name, gd_casekeys_name(k))) {
            best = gd_casekeys_name(k);
            best_d = d;
        }
    }
    if (best != NULL) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: unknown key '%s' in [%s]; did you mean '%s'?",
                         r->path, r->line, name, sec, best);
        return;
    }
    /* The right key in the wrong section. */
    char where[96] = "";
    size_t used = 0;
    for (size_t k = 0; k < n; k++)
        if (strcmp(gd_casekeys_name(k), name) == 0 && used < sizeof where) {
            int w = snprintf(where + used, sizeof where - used, "%s[%s]", used ? " and " : "",
                             gd_casekeys_section_name(gd_casekeys_section_of(k)));
            used += w > 0 ? (size_t)w : 0;
        }
    if (used > 0)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: unknown key '%s' in [%s]; it belongs in %s",
                         r->path, r->line, name, sec, where);
    else
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: unknown key '%s' in [%s]", r->path, r->line, name,
                         sec);
}

static void base_key(gd_casefile_reader *r, const char *name, const char *value)
{
    if (r->section < 0) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: key '%s' comes before any [section]", r->path,
                         r->line, name);
        return;
    }
    long k = gd_casekeys_find(r->section, name);
    if (k < 0) {
        unknown_key(r, name);
        return;
    }
    gd_casefile_origin *o = &r->base_origin[k];
    if (o->line > 0) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s is set twice in [%s] (first at line %d)",
                         r->path, r->line, name, gd_casekeys_section_name(r->section), o->line);
        return;
    }
    gd_casekey_where w = {r->path, r->line, r->dir, NULL};
    r->st = gd_casekeys_apply(&r->base, (size_t)k, value, &w, r->err);
    o->line = r->line;
    o->study = NULL;
}

/* The ini_handler. The section comes from the reader's state, not from
 * inih's (truncated) copy. */
static int on_key(void *user, const char *section, const char *name, const char *value)
{
    (void)section;
    gd_casefile_reader *r = user;
    if (gd_casefile_failed(r))
        return 0;
    if (r->cur_study >= 0)
        gd_casefile_study_key(r, name, value);
    else if (r->in_sens)
        gd_casefile_sensitivity_key(r, name, value);
    else if (r->cur_sweep >= 0)
        gd_casefile_sweep_key(r, name, value);
    else if (r->cur_mc >= 0)
        gd_casefile_montecarlo_key(r, name, value);
    else if (r->report_section != 0)
        gd_casefile_report_key(r, name, value);
    else
        base_key(r, name, value);
    return !gd_casefile_failed(r);
}

/* ---- the public functions ---------------------------------------------- */

static void reader_fini(gd_casefile_reader *r)
{
    gd_casefile_studies_fini(r);
    gd_casefile_sweeps_fini(r);
    gd_casefile_montecarlo_fini(r);
    free(r->sens);
    if (r->fp != NULL)
        fclose(r->fp);
}

gd_status gd_casefile_load(const char *path, gd_case_list *out, gd_error *err)
{
    assert(path != NULL && out != NULL);
    out->count = 0;
    out->cases = NULL;
    out->origins = NULL;
    out->n_sensitivity = 0;
    out->sensitivity = NULL;
    out->n_sweeps = 0;
    out->sweeps = NULL;
    out->n_montecarlo = 0;
    out->montecarlo = NULL;
    gd_report_settings_default(&out->report);

    /* ~3 kB of base case and origins: not on the stack */
    gd_casefile_reader *r = calloc(1, sizeof *r);
    if (r == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
    r->path = path;
    r->err = err;
    r->section = -1;
    r->cur_study = -1;
    r->cur_sweep = -1;
    r->cur_mc = -1;
    gd_case_spec_defaults(&r->base);
    gd_report_settings_default(&r->report);

    size_t plen = strlen(path);
    if (plen >= sizeof r->base.source_path) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s: path too long (%zu characters, at most %zu)", path,
                         plen, sizeof r->base.source_path - 1);
        goto done;
    }
    memcpy(r->base.source_path, path, plen + 1);
    const char *slash = strrchr(path, '/');
    if (slash == path)
        snprintf(r->dir, sizeof r->dir, "/");
    else if (slash != NULL)
        snprintf(r->dir, sizeof r->dir, "%.*s", (int)(slash - path), path);

    char why[160];
    gd_status ost = gd_text_file_open(path, &r->fp, why, sizeof why);
    if (ost != GD_OK) {
        if (ost == GD_ERR_IO)
            gd_casefile_fail(r, ost, "%s: cannot open: %s", path, why);
        else
            gd_casefile_fail(r, ost, "%s: %s", path, why);
        goto done;
    }
    int rc = ini_parse_stream(read_line, r, on_key, r);
    if (!gd_casefile_failed(r))
        close_section(r);
    if (!gd_casefile_failed(r) && rc == -2)
        gd_casefile_fail(r, GD_ERR_NOMEM, "%s: out of memory", path);
    else if (!gd_casefile_failed(r) && rc != 0)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: syntax error", path, rc); /* checked first */
    if (!gd_casefile_failed(r))
        gd_casefile_build_list(r, out);
    if (!gd_casefile_failed(r))
        gd_casefile_check_sensitivity(r, out);
    if (!gd_casefile_failed(r))
        gd_casefile_finish_sweeps(r, out);
    if (!gd_casefile_failed(r))
        gd_casefile_finish_montecarlo(r, out);
    if (!gd_casefile_failed(r))
        gd_casefile_check_report(r, out);
    if (gd_casefile_failed(r)) {
        gd_case_list_fini(out);
    } else {
        out->sensitivity = r->sens;   /* handed over */
        out->n_sensitivity = r->n_sens;
        r->sens = NULL;
        out->sweeps = r->sweeps;
        out->n_sweeps = r->n_sweeps;
        r->sweeps = NULL;
        out->montecarlo = r->mc;
        out->n_montecarlo = r->n_mc;
        r->mc = NULL;
        out->report = r->report;
    }

done:;
    gd_status st = r->st;
    reader_fini(r);
    free(r);
    return st;
}

void gd_case_list_fini(gd_case_list *list)
{
    if (list == NULL)
        return;
    free(list->cases);
    free(list->origins);
    free(list->sensitivity);
    free(list->sweeps);
    list->sweeps = NULL;
    list->n_sweeps = 0;
    free(list->montecarlo);
    list->montecarlo = NULL;
    list->n_montecarlo = 0;
    list->cases = NULL;
    list->origins = NULL;
    list->count = 0;
    list->sensitivity = NULL;
    list->n_sensitivity = 0;
    gd_report_settings_default(&list->report);
}

long gd_case_list_find(const gd_case_list *list, const char *id)
{
    for (size_t i = 0; i < list->count; i++)
        if (strcmp(list->cases[i].id, id) == 0)
            return (long)i;
    return -1;
}

bool gd_case_list_origin(const gd_case_list *list, size_t i, const char *section_dot_key,
                         int *line, bool *from_study)
{
    assert(list != NULL && i < list->count && section_dot_key != NULL);
    assert(line != NULL && from_study != NULL);
    *line = 0;
    *from_study = false;
    long k = gd_casefile_find_dotted(section_dot_key);
    if (k < 0)
        return false;
    if (list->origins != NULL) {
        *line = list->origins[i].line[k];
        *from_study = list->origins[i].from_study[k];
    }
    return true;
}

