/* gd_casefile_review.c — the three sections of a case file that say how
 * the report presents the cases, not what is solved (README.md, "Design
 * review"):
 *
 *   [review]      dynamic_factor_max, resonance_margin_min_percent,
 *                 contact_loss_allowed, safety_contact_min,
 *                 safety_bending_min: the limits the design review
 *                 judges each case against (the last two the minimum
 *                 safety factors S_H, S_F of a case's ISO 6336 rating);
 *   [reproduces]  reference, doi (free text), claims (the compiled-in claim
 *                 set, "paper-2019"): the cases reproduce a published study,
 *                 and the report gets the paper chapter;
 *   [report]      animate = ID: the case the report animates.
 *
 * Each value is checked as it is read, with the file, line and key in the
 * message; that animate names a case of the file is checked once the case
 * list is built. Nothing here changes a case.
 */
#include "gd_casefile_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_casekeys.h"

void gd_report_settings_default(gd_report_settings *s)
{
    memset(s, 0, sizeof *s);
    s->dynamic_factor_max = NAN;
    s->resonance_margin_min_percent = NAN;
    s->contact_loss_allowed = -1;
    s->safety_contact_min = NAN;
    s->safety_bending_min = NAN;
}

/* The keys, by section; the index is the slot of r->report_line. */
static const struct {
    int section;
    const char *name;
} keys[] = {
    {GD_CF_REVIEW, "dynamic_factor_max"},
    {GD_CF_REVIEW, "resonance_margin_min_percent"},
    {GD_CF_REVIEW, "contact_loss_allowed"},
    {GD_CF_REVIEW, "safety_contact_min"},
    {GD_CF_REVIEW, "safety_bending_min"},
    {GD_CF_REPRODUCES, "reference"},
    {GD_CF_REPRODUCES, "doi"},
    {GD_CF_REPRODUCES, "claims"},
    {GD_CF_REPORT, "animate"},
};
enum { N_KEYS = sizeof keys / sizeof keys[0] };
_Static_assert(N_KEYS < GD_CF_REPORT_LINES, "r->report_line holds the keys and the [reproduces] line");
/* the slots of the keys the switch below and gd_casefile_check_report name */
enum { K_SAFETY_CONTACT = 3, K_SAFETY_BENDING = 4, K_ANIMATE = 8 };

static const char *section_name(int s)
{
    return s == GD_CF_REVIEW ? "review" : s == GD_CF_REPRODUCES ? "reproduces" : "report";
}

bool gd_casefile_open_report_section(gd_casefile_reader *r, const char *name)
{
    for (int s = GD_CF_REVIEW; s <= GD_CF_REPORT; s++)
        if (strcmp(name, section_name(s)) == 0) {
            r->report_section = s;
            if (s == GD_CF_REVIEW)
                r->report.review = true;
            if (s == GD_CF_REPRODUCES) {
                r->report.reproduces = true;
                r->report_line[N_KEYS] = r->line; /* for "needs claims" */
            }
            return true;
        }
    return false;
}

/* A finite decimal number, all of value. */
static bool number(const char *value, double *out)
{
    if (*value == '\0' || strpbrk(value, "xX") != NULL)
        return false;
    char *end;
    errno = 0;
    double v = strtod(value, &end);
    if (end == value || *end != '\0' || !isfinite(v))
        return false;
    *out = v;
    return true;
}

static void text(gd_casefile_reader *r, const char *name, const char *value, char *out,
                 size_t size)
{
    size_t n = strlen(value);
    if (n >= size) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s: %zu characters, at most %zu", r->path,
                         r->line, name, n, size - 1);
        return;
    }
    memcpy(out, value, n + 1);
}

void gd_casefile_report_key(gd_casefile_reader *r, const char *name, const char *value)
{
    const int sec = r->report_section;
    int k = -1;
    for (int i = 0; i < N_KEYS; i++)
        if (keys[i].section == sec && strcmp(keys[i].name, name) == 0)
            k = i;
    if (k < 0) {
        char list[160] = "";
        size_t used = 0;
        for (int i = 0; i < N_KEYS; i++)
            if (keys[i].section == sec && used < sizeof list) {
                int w = snprintf(list + used, sizeof list - used, "%s%s", used ? ", " : "",
                                 keys[i].name);
                used += w > 0 ? (size_t)w : 0;
            }
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: unknown key '%s' in [%s]; its keys are %s",
                         r->path, r->line, name, section_name(sec), list);
        return;
    }
    if (r->report_line[k] > 0) {
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s is set twice in [%s] (first at line %d)",
                         r->path, r->line, name, section_name(sec), r->report_line[k]);
        return;
    }
    r->report_line[k] = r->line;
    gd_report_settings *s = &r->report;
    double v = 0.0;
    switch (k) {
    case 0:
        /* max(F_n) / F_static of a loaded mesh is at least about 1 */
        if (!number(value, &v) || v < 1.0)
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: dynamic_factor_max = %s: must be a number >= 1",
                             r->path, r->line, value);
        s->dynamic_factor_max = v;
        break;
    case 1:
        if (!number(value, &v) || v < 0.0 || v > 100.0)
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: resonance_margin_min_percent = %s: must be a number in [0, 100]",
                             r->path, r->line, value);
        s->resonance_margin_min_percent = v;
        break;
    case 2:
        if (strcmp(value, "true") == 0)
            s->contact_loss_allowed = 1;
        else if (strcmp(value, "false") == 0)
            s->contact_loss_allowed = 0;
        else
            gd_casefile_fail(r, GD_ERR_INPUT,
                             "%s:%d: contact_loss_allowed = %s: must be true or false", r->path,
                             r->line, value);
        break;
    case K_SAFETY_CONTACT:
    case K_SAFETY_BENDING:
        /* a safety factor is a positive ratio; above 10 is a slip of the keyboard */
        if (!number(value, &v) || !(v > 0.0) || v > 10.0)
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: %s = %s: must be a number in (0, 10]",
                             r->path, r->line, name, value);
        if (k == K_SAFETY_CONTACT)
            s->safety_contact_min = v;
        else
            s->safety_bending_min = v;
        break;
    case 5:
        text(r, name, value, s->reference, sizeof s->reference);
        break;
    case 6:
        text(r, name, value, s->doi, sizeof s->doi);
        break;
    case 7:
        /* the one claim set compiled into the report (render/report/gdr_paper.c) */
        if (strcmp(value, "paper-2019") != 0)
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: claims = %s: must be paper-2019", r->path,
                             r->line, value);
        else
            text(r, name, value, s->claims, sizeof s->claims);
        break;
    default: {
        char why[128];
        if (!gd_casekeys_valid_id(value, why, sizeof why))
            gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: animate = %s: a case id %s", r->path,
                             r->line, value, why);
        else
            text(r, name, value, s->animate, sizeof s->animate);
        break;
    }
    }
}

void gd_casefile_check_report(gd_casefile_reader *r, const gd_case_list *list)
{
    if (r->report.reproduces && r->report.claims[0] == '\0')
        gd_casefile_fail(r, GD_ERR_INPUT,
                         "%s:%d: [reproduces]: missing key claims (claims = paper-2019, the claim "
                         "set the report checks)",
                         r->path, r->report_line[N_KEYS]);
    if (r->report.animate[0] != '\0' && gd_case_list_find(list, r->report.animate) < 0)
        gd_casefile_fail(r, GD_ERR_INPUT, "%s:%d: animate = %s: no case with this id in the file",
                         r->path, r->report_line[K_ANIMATE], r->report.animate);
}
