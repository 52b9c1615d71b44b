/* gd_casefile_montecarlo.c — the [montecarlo NAME] sections of a case file
 * (README.md, case-file reference, [montecarlo NAME]): each key checked
 * alone while reading, the section's required keys when it ends, and, on
 * the finished case list, the base case it varies (study = / case =) and
 * every drawn key's distribution against the key's own allowed range on
 * that case.
 *
 * The range rule: a section is refused when its distribution can draw a
 * value the key does not allow. A uniform or truncated normal reaches
 * exactly [LOW, HIGH], so both ends go through the key's own check; a
 * normal reaches every real number, so it is allowed only for a key with
 * no bound (one that takes -1e308 and 1e308) and otherwise refused with a
 * pointer to truncnormal. Checks between keys (amplitude below mean, ...)
 * need a whole case: a sample that breaks one fails alone when it is
 * solved (geardyn/montecarlo.h), it does not refuse the section.
 *
 * What may be drawn: any real-valued key of the case (unlike a sweep, each
 * sample is solved on its own, so mesh geometry may vary too). Not here:
 * the sampling, the solving and the files (src/io/gd_montecarlo*.c).
 */
#include "gd_casefile_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_casekeys.h"

/* The section's own keys, in the order of gd_casefile_mc_extra.line. */
static const char *const mc_keys[] = {"samples", "seed", "design", "study", "case",
                                      "save_responses"};
enum { MK_SAMPLES, MK_SEED, MK_DESIGN, MK_STUDY, MK_CASE, MK_SAVE, MK_COUNT };

struct gd_casefile_mc_extra {
    int line[MK_COUNT];                  /* of each key (0: unset) */
    char study[GD_CASE_ID_MAX];          /* as written, "" when not given */
    char case_id[GD_CASE_ID_MAX];
};

/* The smallest probability a truncnormal's [LOW, HIGH] may hold: below it
 * the inverse CDF between the bounds has no digits left to work with. */
#define TRUNC_MASS_MIN 1e-12

void gd_casefile_open_montecarlo(gd_casefile_reader *r, const char *name)
{
    char why[128];
    if (*name == '\0') {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: [montecarlo] needs a name, as in [montecarlo tolerances]",
                         r->path, r->line);
        return;
    }
    if (!gd_casekeys_valid_id(name, why, sizeof why)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo name '%s': %s", r->path, r->line,
                         name, why);
        return;
    }
    for (size_t i = 0; i < r->n_mc; i++)
        if (strcmp(r->mc[i].name, name) == 0) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s' is defined twice (first at line %d)",
                             r->path, r->line, name, r->mc[i].line);
            return;
        }
    if (r->n_mc == r->cap_mc) {
        size_t cap = r->cap_mc ? 2 * r->cap_mc : 2;
        gd_mc_spec *p = realloc(r->mc, cap * sizeof *p);
        if (p == NULL) {
            gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
            return;
        }
        r->mc = p;
        struct gd_casefile_mc_extra *x = realloc(r->mc_extra, cap * sizeof *x);
        if (x == NULL) {
            gd_casefile_fail(r, GD_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
            return;
        }
        r->mc_extra = x;
        r->cap_mc = cap;
    }
    gd_mc_spec *s = &r->mc[r->n_mc];
    memset(s, 0, sizeof *s);
    memset(&r->mc_extra[r->n_mc], 0, sizeof r->mc_extra[0]);
    memcpy(s->name, name, strlen(name) + 1);
    s->line = r->line;
    s->seed = 1;
    s->design = GD_MC_RANDOM;
    r->cur_mc = (long)r->n_mc++;
}

/* Decimal digits only, in [lo, hi]. */
static bool parse_unsigned(const char *s, unsigned long long lo, unsigned long long hi,
                           unsigned long long *out)
{
    if (*s < '0' || *s > '9')
        return false;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

/* P(a <= Z <= b) of the standard normal, without cancellation in either
 * tail. */
static double normal_mass(double a, double b)
{
    if (a > 0.0)
        return 0.5 * (erfc(a / sqrt(2.0)) - erfc(b / sqrt(2.0)));
    if (b < 0.0)
        return 0.5 * (erfc(-b / sqrt(2.0)) - erfc(-a / sqrt(2.0)));
    return 1.0 - 0.5 * (erfc(-a / sqrt(2.0)) + erfc(b / sqrt(2.0)));
}

static void mc_input(gd_casefile_reader *r, gd_mc_spec *s, const char *name, const char *value)
{
    long k = gd_casefile_find_dotted(name);
    if (k < 0) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: montecarlo '%s': %s = %s: unknown key; draw a numeric "
                         "case-file key as section.key (damping.mesh_ratio)",
                         r->path, r->line, s->name, name, value);
        return;
    }
    if (!gd_casekeys_real((size_t)k)) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: montecarlo '%s': %s = %s: not a numeric key; a Monte Carlo "
                         "section draws real numbers",
                         r->path, r->line, s->name, name, value);
        return;
    }
    for (size_t i = 0; i < s->n_inputs; i++)
        if (strcmp(s->input[i].key, name) == 0) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': %s is drawn twice (first at line %d)",
                             r->path, r->line, s->name, name, s->input[i].line);
            return;
        }
    if (s->n_inputs == GD_MC_MAX_INPUTS) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo '%s': more than %d drawn keys",
                         r->path, r->line, s->name, GD_MC_MAX_INPUTS);
        return;
    }
    char text[GD_SENSITIVITY_VALUE_MAX];
    if (strlen(value) >= sizeof text) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo '%s': %s: the value is too long",
                         r->path, r->line, s->name, name);
        return;
    }
    memcpy(text, value, strlen(value) + 1);
    char *words[6];
    size_t n = 0;
    for (char *tok = strtok(text, " \t"); tok != NULL; tok = strtok(NULL, " \t"))
        if (n < sizeof words / sizeof words[0])
            words[n++] = tok;
        else
            n++;
    gd_mc_input in;
    memset(&in, 0, sizeof in);
    snprintf(in.key, sizeof in.key, "%s", name);
    snprintf(in.text, sizeof in.text, "%s", value);
    in.line = r->line;
    size_t want;
    const char *form;
    if (n > 0 && strcmp(words[0], "normal") == 0) {
        in.distribution = GD_MC_NORMAL;
        want = 2;
        form = "MEAN SD";
    } else if (n > 0 && strcmp(words[0], "uniform") == 0) {
        in.distribution = GD_MC_UNIFORM;
        want = 2;
        form = "LOW HIGH";
    } else if (n > 0 && strcmp(words[0], "truncnormal") == 0) {
        in.distribution = GD_MC_TRUNCNORMAL;
        want = 4;
        form = "MEAN SD LOW HIGH";
    } else {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: montecarlo '%s': %s = %s: unknown distribution '%s'; the "
                         "distributions are normal MEAN SD, uniform LOW HIGH and truncnormal "
                         "MEAN SD LOW HIGH",
                         r->path, r->line, s->name, name, value, n > 0 ? words[0] : "");
        return;
    }
    if (n - 1 != want) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: montecarlo '%s': %s = %s: %s takes %zu numbers (%s), got %zu",
                         r->path, r->line, s->name, name, value, words[0], want, form, n - 1);
        return;
    }
    for (size_t i = 0; i < want; i++)
        if (!gd_casefile_parse_number(words[i + 1], &in.parameter[i])) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': %s = %s: '%s' is not a number", r->path,
                             r->line, s->name, name, value, words[i + 1]);
            return;
        }
    in.n_parameters = want;
    const double *p = in.parameter;
    if (in.distribution != GD_MC_UNIFORM && !(p[1] > 0.0)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo '%s': %s = %s: SD must be > 0",
                         r->path, r->line, s->name, name, value);
        return;
    }
    const double lo = in.distribution == GD_MC_UNIFORM ? p[0] : p[2];
    const double hi = in.distribution == GD_MC_UNIFORM ? p[1] : p[3];
    if (in.distribution != GD_MC_NORMAL && !(hi > lo)) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo '%s': %s = %s: HIGH must be > LOW",
                         r->path, r->line, s->name, name, value);
        return;
    }
    if (in.distribution == GD_MC_TRUNCNORMAL &&
        !(normal_mass((lo - p[0]) / p[1], (hi - p[0]) / p[1]) >= TRUNC_MASS_MIN)) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: montecarlo '%s': %s = %s: [LOW, HIGH] holds less than %g of "
                         "the normal's probability",
                         r->path, r->line, s->name, name, value, TRUNC_MASS_MIN);
        return;
    }
    s->input[s->n_inputs++] = in;
}

void gd_casefile_montecarlo_key(gd_casefile_reader *r, const char *name, const char *value)
{
    gd_mc_spec *s = &r->mc[r->cur_mc];
    struct gd_casefile_mc_extra *x = &r->mc_extra[r->cur_mc];
    if (strchr(name, '.') != NULL) {
        mc_input(r, s, name, value);
        return;
    }
    int which = -1;
    for (int i = 0; i < MK_COUNT; i++)
        if (strcmp(mc_keys[i], name) == 0)
            which = i;
    if (which < 0) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: unknown key '%s' in [montecarlo %s]; a Monte Carlo section "
                         "takes samples, seed, design, study, case, save_responses and "
                         "section.key = DISTRIBUTION PARAMETERS",
                         r->path, r->line, name, s->name);
        return;
    }
    if (x->line[which] > 0) {
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: montecarlo '%s': %s is set twice (first at line %d)", r->path,
                         r->line, s->name, name, x->line[which]);
        return;
    }
    x->line[which] = r->line;
    unsigned long long v;
    switch (which) {
    case MK_SAMPLES:
        if (parse_unsigned(value, 1, GD_MC_SAMPLES_MAX, &v))
            s->samples = (size_t)v;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': samples = %s: must be an integer in [1, "
                             "%d]",
                             r->path, r->line, s->name, value, GD_MC_SAMPLES_MAX);
        break;
    case MK_SEED:
        /* At most 2^53: statistics.json holds it as a JSON number, exactly. */
        if (parse_unsigned(value, 0, 9007199254740992ULL, &v))
            s->seed = v;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': seed = %s: must be an integer in [0, "
                             "9007199254740992]",
                             r->path, r->line, s->name, value);
        break;
    case MK_DESIGN:
        if (strcmp(value, "random") == 0)
            s->design = GD_MC_RANDOM;
        else if (strcmp(value, "latin_hypercube") == 0)
            s->design = GD_MC_LATIN_HYPERCUBE;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': design = %s: must be random or "
                             "latin_hypercube",
                             r->path, r->line, s->name, value);
        break;
    case MK_STUDY:
    case MK_CASE:
        if (strlen(value) >= GD_CASE_ID_MAX || *value == '\0')
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo '%s': %s = %s: no such %s",
                             r->path, r->line, s->name, name, value, name);
        else
            snprintf(which == MK_STUDY ? x->study : x->case_id, GD_CASE_ID_MAX, "%s", value);
        break;
    default:
        if (strcmp(value, "true") == 0)
            s->save_responses = true;
        else if (strcmp(value, "false") == 0)
            s->save_responses = false;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': save_responses = %s: must be true or "
                             "false",
                             r->path, r->line, s->name, value);
        break;
    }
}

void gd_casefile_close_montecarlo(gd_casefile_reader *r)
{
    const gd_mc_spec *s = &r->mc[r->cur_mc];
    const struct gd_casefile_mc_extra *x = &r->mc_extra[r->cur_mc];
    if (x->line[MK_SAMPLES] == 0) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo '%s': missing key samples",
                         r->path, s->line, s->name);
        return;
    }
    if (s->n_inputs == 0)
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: montecarlo '%s' draws no key; add one such as "
                         "damping.mesh_ratio = uniform 0.03 0.07",
                         r->path, s->line, s->name);
}

/* The reason of a key's error message "FILE:LINE: key = value: reason". */
static const char *reason_of(const char *message, const char *value)
{
    char pat[96];
    snprintf(pat, sizeof pat, " = %s: ", value);
    const char *p = strstr(message, pat);
    return p != NULL ? p + strlen(pat) : message;
}

/* Whether the draws of in can leave its key's range on case c; fails r. */
static void check_range(gd_casefile_reader *r, const gd_mc_spec *s, const gd_mc_input *in,
                        const gd_case_spec *c)
{
    const size_t k = (size_t)gd_casefile_find_dotted(in->key);
    const gd_casekey_where w = {r->path, in->line, r->dir, NULL};
    const double *p = in->parameter;
    const char *value = in->text;
    const bool normal = in->distribution == GD_MC_NORMAL;
    const double ends[2] = {normal ? -1e308 : in->n_parameters == 2 ? p[0] : p[2],
                            normal ? 1e308 : in->n_parameters == 2 ? p[1] : p[3]};
    for (int e = 0; e < 2; e++) {
        char text[64];
        snprintf(text, sizeof text, "%.17g", ends[e]);
        gd_case_spec scratch = *c;
        gd_error e2;
        gd_error_init(&e2);
        if (gd_casekeys_apply(&scratch, k, text, &w, &e2) == GD_OK)
            continue;
        if (normal)
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': %s = %s: a normal draw can leave the "
                             "key's range (%s); use truncnormal MEAN SD LOW HIGH with LOW and "
                             "HIGH inside it",
                             r->path, in->line, s->name, in->key, value,
                             reason_of(e2.message, text));
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': %s = %s: %s = %s is outside the key's "
                             "range (%s)",
                             r->path, in->line, s->name, in->key, value, e == 0 ? "LOW" : "HIGH",
                             text, reason_of(e2.message, text));
        return;
    }
}

void gd_casefile_finish_montecarlo(gd_casefile_reader *r, const gd_case_list *list)
{
    for (size_t i = 0; i < r->n_mc && !gd_casefile_failed(r); i++) {
        gd_mc_spec *s = &r->mc[i];
        const struct gd_casefile_mc_extra *x = &r->mc_extra[i];
        if (gd_case_list_find(list, s->name) >= 0) {
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: montecarlo '%s': a case has the same id; OUT/%s/ cannot "
                             "hold both",
                             r->path, s->line, s->name, s->name);
            return;
        }
        for (size_t j = 0; j < r->n_sweeps; j++)
            if (strcmp(r->sweeps[j].name, s->name) == 0) {
                gd_casefile_fail(r, GD_ERR_INPUT,
                                 "%s:%d: montecarlo '%s': a sweep has the same name; OUT/%s/ "
                                 "cannot hold both",
                                 r->path, s->line, s->name, s->name);
                return;
            }
        long base = 0;
        if (x->case_id[0] != '\0') {
            base = gd_case_list_find(list, x->case_id);
            if (base < 0) {
                gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: montecarlo '%s': case = %s: no such "
                                                  "case",
                                 r->path, x->line[MK_CASE], s->name, x->case_id);
                return;
            }
            if (x->study[0] != '\0' && strcmp(list->cases[base].study, x->study) != 0) {
                gd_casefile_fail(r, GD_ERR_INPUT,
                                 "%s:%d: montecarlo '%s': case = %s is not a case of study = %s",
                                 r->path, x->line[MK_CASE], s->name, x->case_id, x->study);
                return;
            }
        } else if (x->study[0] != '\0') {
            base = -1;
            for (size_t c = 0; c < list->count && base < 0; c++)
                if (strcmp(list->cases[c].study, x->study) == 0)
                    base = (long)c;
            if (base < 0) {
                gd_casefile_fail(r, GD_ERR_INPUT,
                                 "%s:%d: montecarlo '%s': study = %s: no such study", r->path,
                                 x->line[MK_STUDY], s->name, x->study);
                return;
            }
        }
        s->base_case = (size_t)base;
        for (size_t j = 0; j < s->n_inputs && !gd_casefile_failed(r); j++)
            check_range(r, s, &s->input[j], &list->cases[base]);
    }
}

void gd_casefile_montecarlo_fini(gd_casefile_reader *r)
{
    free(r->mc);
    free(r->mc_extra);
    r->mc = NULL;
    r->mc_extra = NULL;
}
