/* gd_casefile_study.c — [study NAME] sections of a case file, and the
 * finished case list: the base case, or one case per study value.
 *
 * [study NAME] entries are collected while reading (each value is already
 * checked against the key's rules, so a bad one is reported at its study
 * line, in file order) and applied to copies of the base case at the end,
 * through the same gd_casekeys_apply as ordinary keys. Checks that need the
 * whole case (required keys, t_steady_s < t_end_s, the harmonic amplitude
 * below the mean, unique ids) run on each finished case.
 *
 * It does not read lines or sections, nor ordinary keys (gd_casefile.c), and
 * does not touch [sensitivity] (gd_casefile_sensitivity.c), which is checked
 * against the list built here.
 */
#include "gd_casefile_impl.h"

#include <assert.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_casekeys.h"

static void keep_origins(gd_case_origins *dst, const gd_casefile_origin *o)
{
    memset(dst, 0, sizeof *dst);
    for (size_t k = 0; k < gd_casekeys_count(); k++) {
        dst->line[k] = o[k].line;
        dst->from_study[k] = o[k].study != NULL;
    }
}

static const char *study_name(const gd_casefile_reader *r)
{
    return r->cur_study >= 0 ? r->studies[r->cur_study].name : NULL;
}

void gd_casefile_open_study(gd_casefile_reader *r, const char *name)
{
    char why[128];
    if (*name == '\0') {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [study] needs a name, as in [study helix]",
                         r->path, r->line);
        return;
    }
    if (!gd_casekeys_valid_id(name, why, sizeof why)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: study name '%s': %s", r->path, r->line, name,
                         why);
        return;
    }
    for (size_t i = 0; i < r->n_studies; i++)
        if (strcmp(r->studies[i].name, name) == 0) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: study '%s' is defined twice (first at line %d)", r->path,
                             r->line, name, r->studies[i].line);
            return;
        }
    if (r->n_studies == r->cap_studies) {
        size_t cap = r->cap_studies ? 2 * r->cap_studies : 4;
        gd_casefile_study *p = realloc(r->studies, cap * sizeof *p);
        if (p == NULL) {
            gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
            return;
        }
        r->studies = p;
        r->cap_studies = cap;
    }
    gd_casefile_study *s = &r->studies[r->n_studies];
    memset(s, 0, sizeof *s);
    memcpy(s->name, name, strlen(name) + 1);
    s->line = r->line;
    r->cur_study = (long)r->n_studies++;
}

/* ---- keys of a study --------------------------------------------------- */

static void list_fini(gd_casefile_study_list *l)
{
    free(l->text);
    free(l->items);
    memset(l, 0, sizeof *l);
}

/* Splits "a, b, c" into trimmed items; names the empty one. `label` is how
 * the list is named in messages ("ids", "pair.helix_angle_deg"). */
static bool list_split(gd_casefile_reader *r, const char *label, const char *value,
                       gd_casefile_study_list *l)
{
    const char *sname = study_name(r);
    if (*value == '\0') {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: study '%s': %s has no values", r->path, r->line,
                         sname, label);
        return false;
    }
    size_t count = 1;
    for (const char *p = value; *p; p++)
        count += *p == ',';
    l->text = malloc(strlen(value) + 1);
    l->items = malloc(count * sizeof *l->items);
    if (l->text == NULL || l->items == NULL) {
        gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
        return false;
    }
    memcpy(l->text, value, strlen(value) + 1);
    char *p = l->text;
    for (size_t i = 0; i < count; i++) {
        char *comma = strchr(p, ',');
        if (comma != NULL)
            *comma = '\0';
        l->items[i] = gd_casefile_trim(p);
        if (*l->items[i] == '\0') {
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: study '%s': %s = %s: value %zu is empty",
                             r->path, r->line, sname, label, value, i + 1);
            return false;
        }
        p = comma != NULL ? comma + 1 : p + strlen(p);
    }
    l->count = count;
    l->line = r->line;
    return true;
}

/* All lists of a study have one length: the first list sets it. */
static bool check_length(gd_casefile_reader *r, gd_casefile_study *s, const char *label,
                         size_t count)
{
    if (s->length == 0) {
        s->length = count;
        snprintf(s->first_list, sizeof s->first_list, "%s", label);
        return true;
    }
    if (count != s->length) {
        gd_casefile_fail(
            r, GD_ERR_INPUT,
            "%s:%d: study '%s': %s has %zu value%s but %s has %zu; all lists of a study must "
            "have the same length",
            r->path, r->line, s->name, s->first_list, s->length, s->length == 1 ? "" : "s", label,
            count);
        return false;
    }
    return true;
}

static void study_ids(gd_casefile_reader *r, gd_casefile_study *s, const char *value)
{
    if (s->ids.count > 0) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: study '%s': ids is set twice (first at line %d)",
                         r->path, r->line, s->name, s->ids.line);
        return;
    }
    gd_casefile_study_list l = {0};
    if (!list_split(r, "ids", value, &l) || !check_length(r, s, "ids", l.count)) {
        list_fini(&l);
        return;
    }
    char why[128];
    for (size_t i = 0; i < l.count; i++)
        if (!gd_casekeys_valid_id(l.items[i], why, sizeof why)) {
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: study '%s': ids = %s: '%s' %s", r->path,
                             r->line, s->name, value, l.items[i], why);
            list_fini(&l);
            return;
        }
    s->ids = l;
}

static void study_title(gd_casefile_reader *r, gd_casefile_study *s, const char *value)
{
    if (s->title_line > 0) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: study '%s': title is set twice (first at line %d)", r->path,
                         r->line, s->name, s->title_line);
        return;
    }
    size_t len = strlen(value);
    if (len >= sizeof s->title) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: study '%s': title is too long (%zu characters, at most %zu)",
                         r->path, r->line, s->name, len, sizeof s->title - 1);
        return;
    }
    memcpy(s->title, value, len + 1);
    s->title_line = r->line;
}

static void unknown_study_key(gd_casefile_reader *r, const char *name)
{
    const char *sname = study_name(r);
    size_t n = gd_casekeys_count();
    char full[128], best[128] = "";
    size_t best_d = (size_t)-1;
    if (strchr(name, '.') == NULL) {
        /* A bare key name: say which section it lives in. */
        for (size_t k = 0; k < n; k++)
            if (strcmp(gd_casekeys_name(k), name) == 0) {
                snprintf(best, sizeof best, "%s.%s",
                         gd_casekeys_section_name(gd_casekeys_section_of(k)), name);
                break;
            }
    }
    if (best[0] == '\0') {
        for (size_t k = 0; k < n; k++) {
            snprintf(full, sizeof full, "%s.%s",
                     gd_casekeys_section_name(gd_casekeys_section_of(k)), gd_casekeys_name(k));
            size_t d = gd_casekeys_distance(name, full);
            if (d < best_d && gd_casekeys_close(name, full)) {
                memcpy(best, full, sizeof best);
                best_d = d;
            }
        }
        const char *extra[] = {"ids", "title"};
        for (size_t i = 0; i < 2; i++) {
            size_t d = gd_casekeys_distance(name, extra[i]);
            if (d < best_d && gd_casekeys_close(name, extra[i])) {
                snprintf(best, sizeof best, "%s", extra[i]);
                best_d = d;
            }
        }
    }
    if (best[0] != '\0')
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: unknown key '%s' in [study %s]; did you mean '%s'?", r->path,
                         r->line, name, sname, best);
    else
        gd_casefile_fail(
            r, GD_ERR_INPUT,
            "%s:%d: unknown key '%s' in [study %s]; a study takes section.key = v1, v2, ..., "
            "ids and title",
            r->path, r->line, name, sname);
}

void gd_casefile_study_key(gd_casefile_reader *r, const char *name, const char *value)
{
    gd_casefile_study *s = &r->studies[r->cur_study];
    if (strcmp(name, "ids") == 0) {
        study_ids(r, s, value);
        return;
    }
    if (strcmp(name, "title") == 0) {
        study_title(r, s, value);
        return;
    }
    long k = -1;
    const char *dot = strchr(name, '.');
    if (dot != NULL && (size_t)(dot - name) < 32) {
        char sec[32];
        memcpy(sec, name, (size_t)(dot - name));
        sec[dot - name] = '\0';
        int si = gd_casekeys_section_find(sec);
        if (si >= 0)
            k = gd_casekeys_find(si, dot + 1);
    }
    if (k < 0) {
        unknown_study_key(r, name);
        return;
    }
    if (!gd_casekeys_variable((size_t)k)) {
        if (gd_casekeys_section_of((size_t)k) == GD_SEC_RATING)
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: study '%s': %s cannot be varied: [rating] applies to every "
                             "case of the file",
                             r->path, r->line, s->name, name);
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: study '%s': %s cannot be varied; name the cases with ids = ...",
                             r->path, r->line, s->name, name);
        return;
    }
    for (size_t i = 0; i < s->n_lists; i++)
        if (s->lists[i].key == (size_t)k) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: study '%s': %s is set twice (first at line %d)", r->path,
                             r->line, s->name, name, s->lists[i].line);
            return;
        }
    gd_casefile_study_list l = {0};
    if (!list_split(r, name, value, &l) || !check_length(r, s, name, l.count)) {
        list_fini(&l);
        return;
    }
    /* Each value through the key's own rules now, so that a bad one is
     * reported at this line and in file order. */
    gd_case_spec scratch;
    gd_case_spec_defaults(&scratch);
    gd_casekey_where w = {r->path, r->line, r->dir, s->name};
    for (size_t i = 0; i < l.count; i++) {
        r->st = gd_casekeys_apply(&scratch, (size_t)k, l.items[i], &w, r->err);
        if (gd_casefile_failed(r)) {
            list_fini(&l);
            return;
        }
    }
    if (s->n_lists == s->cap_lists) {
        size_t cap = s->cap_lists ? 2 * s->cap_lists : 4;
        gd_casefile_study_list *p = realloc(s->lists, cap * sizeof *p);
        if (p == NULL) {
            list_fini(&l);
            gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
            return;
        }
        s->lists = p;
        s->cap_lists = cap;
    }
    l.key = (size_t)k;
    s->lists[s->n_lists++] = l;
}

/* ---- finished cases ---------------------------------------------------- */

/* "file:line: key = v: why" or "file:line: study 'S': sec.key = v: why". */
static void fail_key(gd_casefile_reader *r, const gd_casefile_origin *o, size_t key, double value,
                     const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

static void fail_key(gd_casefile_reader *r, const gd_casefile_origin *o, size_t key, double value,
                     const char *fmt, ...)
{
    char why[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    if (o->study != NULL)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: study '%s': %s.%s = %g: %s", r->path, o->line,
                         o->study, gd_casekeys_section_name(gd_casekeys_section_of(key)),
                         gd_casekeys_name(key), value, why);
    else
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s = %g: %s", r->path, o->line,
                         gd_casekeys_name(key), value, why);
}

static size_t key_index(int section, const char *name)
{
    long k = gd_casekeys_find(section, name);
    assert(k >= 0);
    return (size_t)k;
}

/* The checks that need the whole case. s is the study it belongs to, or NULL. */
static void check_case(gd_casefile_reader *r, const gd_case_spec *c, const gd_casefile_origin *o,
                       const gd_casefile_study *s)
{
    size_t n = gd_casekeys_count();
    for (size_t k = 0; k < n && !gd_casefile_failed(r); k++) {
        gd_casekey_need need = gd_casekeys_need(k);
        bool needed = need == GD_NEED_ALWAYS ||
                      (need == GD_NEED_HARMONIC && c->stiffness.model == GD_STIFFNESS_HARMONIC) ||
                      (need == GD_NEED_TABLE && c->stiffness.model == GD_STIFFNESS_TABLE) ||
                      (need == GD_NEED_TE_HARMONIC && c->te_source == GD_TE_HARMONIC) ||
                      (need == GD_NEED_TE_TABLE && c->te_source == GD_TE_TABLE);
        if (!needed || o[k].line > 0)
            continue;
        const char *sec = gd_casekeys_section_name(gd_casekeys_section_of(k));
        const char *because = need == GD_NEED_HARMONIC ? " (stiffness model harmonic needs it)"
                              : need == GD_NEED_TABLE  ? " (stiffness model table needs it)"
                              : need == GD_NEED_TE_HARMONIC ? " (te_source = harmonic needs it)"
                              : need == GD_NEED_TE_TABLE    ? " (te_source = table needs it)"
                                                            : "";
        if (s != NULL)
            gd_casefile_fail(
                r, GD_ERR_INPUT,
                "%s:%d: study '%s': missing key %s in [%s]%s; set it in [%s] or vary it in "
                "the study",
                r->path, s->line, s->name, gd_casekeys_name(k), sec, because, sec);
        else
            gd_casefile_fail(r, GD_ERR_INPUT, "%s: missing key %s in [%s]%s", r->path,
                             gd_casekeys_name(k), sec, because);
    }
    if (gd_casefile_failed(r))
        return;

    size_t ks = key_index(GD_SEC_SOLVER, "t_steady_s");
    size_t ke = key_index(GD_SEC_SOLVER, "t_end_s");
    if (!(c->t_steady_s < c->t_end_s)) {
        /* Blame the one the user wrote; when both, the one a study varied
         * (that line made this case wrong), else t_steady_s. */
        const bool end_from_study = o[ke].study != NULL && o[ks].study == NULL;
        if (o[ks].line > 0 && !end_from_study)
            fail_key(r, &o[ks], ks, c->t_steady_s, "must be in [0, t_end_s) = [0, %g)", c->t_end_s);
        else
            fail_key(r, &o[ke], ke, c->t_end_s, "must be > t_steady_s = %g%s", c->t_steady_s,
                     o[ks].line > 0 ? "" : " (its default)");
        return;
    }
    if (c->te_source == GD_TE_HARMONIC && c->te_phases > c->te_orders) {
        size_t kp = key_index(GD_SEC_EXCITATION, "te_phase_deg");
        size_t ka = key_index(GD_SEC_EXCITATION, "te_amplitude_um");
        /* Blame a study's line when one of the two came from it. */
        const gd_casefile_origin *from = o[kp].study != NULL ? &o[kp]
                                         : o[ka].study != NULL ? &o[ka] : NULL;
        if (from != NULL)
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: study '%s': %d phases (te_phase_deg) for %d amplitudes "
                             "(te_amplitude_um): at most one phase per amplitude",
                             r->path, from->line, from->study, c->te_phases, c->te_orders);
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: te_phase_deg: %d phases for %d amplitudes "
                             "(te_amplitude_um): at most one phase per amplitude",
                             r->path, o[kp].line, c->te_phases, c->te_orders);
        return;
    }
    if (c->stiffness.model == GD_STIFFNESS_HARMONIC &&
        !(c->stiffness.amplitude_N_per_m < c->stiffness.mean_N_per_m)) {
        size_t ka = key_index(GD_SEC_STIFFNESS, "amplitude_N_per_m");
        size_t km = key_index(GD_SEC_STIFFNESS, "mean_N_per_m");
        /* As above: blame the mean when a study varied it and not the amplitude. */
        if (o[km].study != NULL && o[ka].study == NULL)
            fail_key(r, &o[km], km, c->stiffness.mean_N_per_m,
                     "must be > amplitude_N_per_m = %g, else k = mean + amplitude cos(2 pi t "
                     "/ T_m) reaches 0",
                     c->stiffness.amplitude_N_per_m);
        else
            fail_key(r, &o[ka], ka, c->stiffness.amplitude_N_per_m,
                     "must be < mean_N_per_m = %g, else k = mean + amplitude cos(2 pi t / T_m) "
                     "reaches 0",
                     c->stiffness.mean_N_per_m);
    }
    if (!gd_casefile_failed(r) && c->rating.enabled)
        gd_casefile_check_rating(r, c, o);
}

/* "helix-10" from the study name and the first list's value as written. */
static void study_case_id(gd_casefile_reader *r, const gd_casefile_study *s, size_t i,
                          gd_case_spec *c)
{
    if (s->ids.count > 0) {
        snprintf(c->id, sizeof c->id, "%s", s->ids.items[i]);
        return;
    }
    const gd_casefile_study_list *first = &s->lists[0];
    char id[2 * GD_CASE_ID_MAX + 200];
    snprintf(id, sizeof id, "%s-%s", s->name, first->items[i]);
    char why[128];
    if (!gd_casekeys_valid_id(id, why, sizeof why)) {
        gd_casefile_fail(
            r, GD_ERR_INPUT,
            "%s:%d: study '%s': case id '%s' (made from the study name and the value of %s.%s) "
            "%s; name the cases with ids = ...",
            r->path, first->line, s->name, id,
            gd_casekeys_section_name(gd_casekeys_section_of(first->key)),
            gd_casekeys_name(first->key), why);
        return;
    }
    memcpy(c->id, id, strlen(id) + 1);
}

/* The title of a study case: the study's title (else the base title) and
 * the first varied value, unless the study varies case.title itself. */
static void study_case_title(const gd_casefile_reader *r, const gd_casefile_study *s, size_t i,
                             gd_case_spec *c)
{
    size_t kt = key_index(GD_SEC_CASE, "title");
    for (size_t j = 0; j < s->n_lists; j++)
        if (s->lists[j].key == kt)
            return;
    const char *head = s->title_line > 0 ? s->title : r->base.title;
    const gd_casefile_study_list *first = &s->lists[0];
    char t[GD_CASE_TITLE_MAX + 256];
    snprintf(t, sizeof t, "%s%s%s.%s = %s", head, *head ? ", " : "",
             gd_casekeys_section_name(gd_casekeys_section_of(first->key)),
             gd_casekeys_name(first->key), first->items[i]);
    /* A title is free text: cut a long one, at a UTF-8 character boundary. */
    size_t len = strlen(t);
    if (len >= sizeof c->title) {
        len = sizeof c->title - 1;
        while (len > 0 && ((unsigned char)t[len] & 0xC0) == 0x80)
            len--;
    }
    memcpy(c->title, t, len);
    c->title[len] = '\0';
}

/* o: GD_CASEKEYS_MAX entries, filled with where c's values came from. */
static void build_study_case(gd_casefile_reader *r, const gd_casefile_study *s, size_t i,
                             gd_case_spec *c, gd_casefile_origin *o)
{
    *c = r->base;
    memcpy(o, r->base_origin, sizeof r->base_origin);
    for (size_t j = 0; j < s->n_lists && !gd_casefile_failed(r); j++) {
        const gd_casefile_study_list *l = &s->lists[j];
        gd_casekey_where w = {r->path, l->line, r->dir, s->name};
        r->st = gd_casekeys_apply(c, l->key, l->items[i], &w, r->err);
        o[l->key].line = l->line;
        o[l->key].study = s->name;
    }
    if (gd_casefile_failed(r))
        return;
    snprintf(c->study, sizeof c->study, "%s", s->name);
    study_case_title(r, s, i, c);
    study_case_id(r, s, i, c);
    if (!gd_casefile_failed(r))
        check_case(r, c, o, s);
}

/* The id of a file without studies: [case] id, else the file name without
 * ".ini". */
static void base_case_id(gd_casefile_reader *r, gd_case_spec *c)
{
    if (r->base_origin[key_index(GD_SEC_CASE, "id")].line > 0)
        return;
    const char *slash = strrchr(r->path, '/');
    const char *name = slash != NULL ? slash + 1 : r->path;
    size_t len = strlen(name);
    if (len > 4 && strcmp(name + len - 4, ".ini") == 0)
        len -= 4;
    char id[GD_PATH_MAX];
    snprintf(id, sizeof id, "%.*s", (int)len, name);
    char why[128];
    if (!gd_casekeys_valid_id(id, why, sizeof why)) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s: case id '%s' (from the file name) %s; set id in [case]", r->path, id,
                         why);
        return;
    }
    memcpy(c->id, id, strlen(id) + 1);
}

gd_status gd_casefile_build_list(gd_casefile_reader *r, gd_case_list *out)
{
    size_t count = 0;
    for (size_t i = 0; i < r->n_studies; i++)
        count += r->studies[i].length;
    if (r->n_studies == 0)
        count = 1;
    gd_case_spec *cases = calloc(count, sizeof *cases);
    gd_case_origins *origins = calloc(count, sizeof *origins);
    if (cases == NULL || origins == NULL) {
        free(cases);
        free(origins);
        gd_casefile_fail(r, GD_ERR_NOMEM, "%s: out of memory for %zu cases", r->path, count);
        return r->st;
    }
    if (r->n_studies == 0) {
        cases[0] = r->base;
        keep_origins(&origins[0], r->base_origin);
        base_case_id(r, &cases[0]);
        if (!gd_casefile_failed(r))
            check_case(r, &cases[0], r->base_origin, NULL);
    }
    gd_casefile_origin o[GD_CASEKEYS_MAX];
    size_t n = 0;
    for (size_t si = 0; si < r->n_studies && !gd_casefile_failed(r); si++) {
        const gd_casefile_study *s = &r->studies[si];
        for (size_t i = 0; i < s->length && !gd_casefile_failed(r); i++, n++) {
            build_study_case(r, s, i, &cases[n], o);
            keep_origins(&origins[n], o);
            for (size_t j = 0; j < n && !gd_casefile_failed(r); j++)
                if (strcmp(cases[j].id, cases[n].id) == 0)
                    gd_casefile_fail(
                        r, GD_ERR_INPUT, "%s:%d: study '%s': case id '%s' is used twice%s%s%s",
                        r->path, s->ids.count > 0 ? s->ids.line : s->line, s->name, cases[n].id,
                        strcmp(cases[j].study, s->name) != 0 ? " (also in study '" : "",
                        strcmp(cases[j].study, s->name) != 0 ? cases[j].study : "",
                        strcmp(cases[j].study, s->name) != 0 ? "')" : "");
        }
    }
    if (gd_casefile_failed(r)) {
        free(cases);
        free(origins);
        return r->st;
    }
    out->cases = cases;
    out->origins = origins;
    out->count = count;
    return GD_OK;
}

void gd_casefile_check_case(gd_casefile_reader *r, const gd_case_spec *c,
                            const gd_casefile_origin *o)
{
    check_case(r, c, o, NULL);
}

/* ---- freeing ------------------------------------------------------------ */

/* The reader's studies and their lists (the reader itself is the caller's). */
void gd_casefile_studies_fini(gd_casefile_reader *r)
{
    for (size_t i = 0; i < r->n_studies; i++) {
        gd_casefile_study *s = &r->studies[i];
        for (size_t j = 0; j < s->n_lists; j++)
            list_fini(&s->lists[j]);
        free(s->lists);
        list_fini(&s->ids);
    }
    free(r->studies);
}
