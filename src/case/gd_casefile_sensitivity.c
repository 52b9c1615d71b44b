/* gd_casefile_sensitivity.c — the [sensitivity] and [sensitivity STUDY]
 * sections of a case file: each entry's keys and values are checked alone
 * while reading, and each whole entry against a copy of every finished case
 * it applies to once the list is built.
 *
 * It does not build or change the cases (gd_casefile_study.c) and does not
 * run the variations: it only records them, in file order.
 */
#include "gd_casefile_impl.h"

#include <assert.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_casekeys.h"

/* [sensitivity] or [sensitivity STUDY]; the study may be defined later in
 * the file, so that it exists is checked at the end. */
void gd_casefile_open_sensitivity(gd_casefile_reader *r, const char *study_name_)
{
    char why[128];
    if (*study_name_ != '\0' && !gd_casekeys_valid_id(study_name_, why, sizeof why)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sensitivity %s]: study name %s", r->path,
                         r->line, study_name_, why);
        return;
    }
    snprintf(r->sens_study, sizeof r->sens_study, "%s", study_name_);
    r->sens_line = r->line;
    r->in_sens = true;
}

/* ---- keys of [sensitivity] ------------------------------------------- */

/* One part "section.key = value" of an entry: the name and value already
 * split and trimmed. Checks the key and the value alone (cross-key checks
 * come when the whole variation is applied to each case). */
static void sens_part(gd_casefile_reader *r, gd_sensitivity_variation *v, const char *name,
                      const char *value)
{
    long k = gd_casefile_find_dotted(name);
    if (k < 0) {
        gd_casefile_fail(
            r, GD_ERR_INPUT,
            "%s:%d: [sensitivity]: unknown key '%s'; an entry is section.key = value, "
            "several joined with '&' (pair.helix_angle_deg = 18 & stiffness.mean_N_per_m = "
            "4.9e8)",
            r->path, r->line, name);
        return;
    }
    if (!gd_casekeys_variable((size_t)k)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sensitivity]: %s cannot be varied", r->path,
                         r->line, name);
        return;
    }
    for (size_t i = 0; i < v->n_keys; i++)
        if (strcmp(v->key[i], name) == 0) {
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sensitivity]: %s appears twice in one entry",
                             r->path, r->line, name);
            return;
        }
    if (v->n_keys == GD_SENSITIVITY_MAX_KEYS) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sensitivity]: more than %d keys in one entry",
                         r->path, r->line, GD_SENSITIVITY_MAX_KEYS);
        return;
    }
    if (*value == '\0' || strlen(value) >= GD_SENSITIVITY_VALUE_MAX) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sensitivity]: %s = '%s': %s", r->path, r->line,
                         name, value, *value == '\0' ? "missing value" : "value too long");
        return;
    }
    gd_case_spec scratch;
    gd_case_spec_defaults(&scratch);
    gd_casekey_where w = {r->path, r->line, r->dir, NULL};
    r->st = gd_casekeys_apply(&scratch, (size_t)k, value, &w, r->err);
    if (gd_casefile_failed(r))
        return;
    snprintf(v->key[v->n_keys], sizeof v->key[0], "%s", name);
    snprintf(v->value[v->n_keys], sizeof v->value[0], "%s", value);
    v->n_keys++;
}

/* "a.b = 1 & c.d = 2": inih has split off the first name; value holds
 * "1 & c.d = 2". '&' joins keys because ';' would start an inline comment
 * after a blank and ',' already means "a list" in studies. */
void gd_casefile_sensitivity_key(gd_casefile_reader *r, const char *name, const char *value)
{
    gd_sensitivity_variation v;
    memset(&v, 0, sizeof v);
    v.line = r->line;
    snprintf(v.study, sizeof v.study, "%s", r->sens_study);
    char buf[GD_SENSITIVITY_TEXT_MAX];
    if (strlen(value) >= sizeof buf) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sensitivity]: entry too long", r->path, r->line);
        return;
    }
    memcpy(buf, value, strlen(value) + 1);
    char *part = buf;
    const char *part_name = name;
    char name_buf[GD_SENSITIVITY_KEY_MAX];
    for (;;) {
        char *amp = strchr(part, '&');
        if (amp != NULL)
            *amp = '\0';
        sens_part(r, &v, part_name, gd_casefile_trim(part));
        if (gd_casefile_failed(r) || amp == NULL)
            break;
        char *next = amp + 1, *eq = strchr(next, '=');
        if (eq == NULL) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: [sensitivity]: '%s' after '&' is not section.key = value",
                             r->path, r->line, gd_casefile_trim(next));
            return;
        }
        *eq = '\0';
        snprintf(name_buf, sizeof name_buf, "%s", gd_casefile_trim(next));
        part_name = name_buf;
        part = eq + 1;
    }
    if (gd_casefile_failed(r))
        return;
    size_t used = 0;
    for (size_t i = 0; i < v.n_keys; i++) {
        int n = snprintf(v.text + used, sizeof v.text - used, "%s%s = %s", i ? " & " : "",
                         v.key[i], v.value[i]);
        used += n > 0 ? (size_t)n : 0;
        if (used >= sizeof v.text)
            break;
    }
    if (r->n_sens == r->cap_sens) {
        size_t cap = r->cap_sens ? 2 * r->cap_sens : 8;
        gd_sensitivity_variation *p = realloc(r->sens, cap * sizeof *p);
        if (p == NULL) {
            gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
            return;
        }
        r->sens = p;
        r->cap_sens = cap;
    }
    r->sens[r->n_sens++] = v;
}

/* ---- [sensitivity] against the finished cases -------------------------- */

/* Whether entry v sets key k. */
static bool variation_sets(const gd_sensitivity_variation *v, size_t k)
{
    for (size_t i = 0; i < v->n_keys; i++)
        if (gd_casefile_find_dotted(v->key[i]) == (long)k)
            return true;
    return false;
}

/* Applies every key of v to a copy of c (whose origins are o), then the
 * whole-case checks that involve its keys, naming the entry's line: an entry
 * that switches the stiffness model must leave the keys the new model needs
 * set, by the case or by the entry, as a study must. */
static void check_variation(gd_casefile_reader *r, const gd_sensitivity_variation *v,
                            const gd_case_spec *c, const gd_case_origins *o)
{
    gd_case_spec copy = *c;
    gd_casekey_where w = {r->path, v->line, r->dir, NULL};
    for (size_t i = 0; i < v->n_keys && !gd_casefile_failed(r); i++)
        r->st = gd_casekeys_apply(&copy, (size_t)gd_casefile_find_dotted(v->key[i]), v->value[i],
                                  &w, r->err);
    if (gd_casefile_failed(r))
        return;
    for (size_t k = 0; k < gd_casekeys_count(); k++) {
        gd_casekey_need need = gd_casekeys_need(k);
        bool needed = (need == GD_NEED_HARMONIC && copy.stiffness.model == GD_STIFFNESS_HARMONIC) ||
                      (need == GD_NEED_TABLE && copy.stiffness.model == GD_STIFFNESS_TABLE);
        if (!needed || o->line[k] > 0 || variation_sets(v, k))
            continue;
        const char *sec = gd_casekeys_section_name(gd_casekeys_section_of(k));
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: [sensitivity]: %s: on case '%s' missing key %s in [%s] "
                         "(stiffness model %s needs it); set it in [%s] or join %s.%s = ... "
                         "to the entry with '&'",
                         r->path, v->line, v->text, c->id, gd_casekeys_name(k), sec,
                         gd_stiffness_model_name(copy.stiffness.model), sec, sec,
                         gd_casekeys_name(k));
        return;
    }
    if (!(copy.t_steady_s < copy.t_end_s))
        gd_casefile_fail(
            r, GD_ERR_INPUT,
            "%s:%d: [sensitivity]: %s: on case '%s' t_steady_s = %g is not before t_end_s = %g; "
            "change both in one entry (solver.t_end_s = 2.0 & solver.t_steady_s = 1.0)",
            r->path, v->line, v->text, c->id, copy.t_steady_s, copy.t_end_s);
    else if (copy.stiffness.model == GD_STIFFNESS_HARMONIC &&
             !(copy.stiffness.amplitude_N_per_m < copy.stiffness.mean_N_per_m))
        gd_casefile_fail(
            r, GD_ERR_INPUT,
            "%s:%d: [sensitivity]: %s: on case '%s' amplitude_N_per_m = %g is not below "
            "mean_N_per_m = %g",
            r->path, v->line, v->text, c->id, copy.stiffness.amplitude_N_per_m,
            copy.stiffness.mean_N_per_m);
}

void gd_casefile_check_sensitivity(gd_casefile_reader *r, const gd_case_list *list)
{
    for (size_t i = 0; i < r->n_sens && !gd_casefile_failed(r); i++) {
        const gd_sensitivity_variation *v = &r->sens[i];
        bool known = v->study[0] == '\0';
        for (size_t j = 0; j < r->n_studies && !known; j++)
            known = strcmp(r->studies[j].name, v->study) == 0;
        if (!known) {
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: [sensitivity %s]: no study '%s' in the file",
                             r->path, v->line, v->study, v->study);
            return;
        }
        for (size_t c = 0; c < list->count && !gd_casefile_failed(r); c++)
            if (gd_sensitivity_variation_applies(v, &list->cases[c]))
                check_variation(r, v, &list->cases[c], &list->origins[c]);
    }
}

bool gd_sensitivity_variation_applies(const gd_sensitivity_variation *v, const gd_case_spec *c)
{
    assert(v != NULL && c != NULL);
    return v->study[0] == '\0' || strcmp(v->study, c->study) == 0;
}

