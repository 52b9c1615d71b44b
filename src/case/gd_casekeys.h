/* gd_casekeys.h — internal to the case-file reader (gd_casefile.c): the table
 * of every section and key of a case file, and the one function that parses,
 * range-checks, converts to SI and stores a value. Ordinary keys and study
 * overrides both go through gd_casekeys_apply, so they are validated alike.
 *
 * Not a public interface: nothing outside gd_casefile.c includes it.
 */
#ifndef GD_CASEKEYS_H
#define GD_CASEKEYS_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/case.h"
#include "geardyn/status.h"

typedef enum {
    GD_SEC_CASE,
    GD_SEC_PAIR,
    GD_SEC_PINION,
    GD_SEC_GEAR,
    GD_SEC_OPERATION,
    GD_SEC_STIFFNESS,
    GD_SEC_DAMPING,
    GD_SEC_SOLVER,
    GD_SEC_ANALYSIS,
    GD_SEC_EXCITATION,
    GD_SEC_RATING,
    GD_SEC_COUNT
} gd_casekey_section;

/* More than the number of keys (a compile-time check in gd_casekeys.c):
 * callers size per-key arrays with it. */
#define GD_CASEKEYS_MAX 128

/* When a key must be stated. */
typedef enum {
    GD_NEED_NO,         /* has a default */
    GD_NEED_ALWAYS,
    GD_NEED_HARMONIC,   /* when stiffness.model = harmonic */
    GD_NEED_TABLE,      /* when stiffness.model = table */
    GD_NEED_TE_HARMONIC, /* when excitation.te_source = harmonic */
    GD_NEED_TE_TABLE    /* when excitation.te_source = table */
} gd_casekey_need;

/* Where a value was written, for the message of an error. */
typedef struct {
    const char *file;    /* the case file's path as the user gave it */
    int line;
    const char *dir;     /* its folder ("" for the current one): relative paths start there */
    const char *study;   /* NULL for an ordinary key; else the study's name */
} gd_casekey_where;

/* The section's name ("pair"), or NULL for an index out of range. */
const char *gd_casekeys_section_name(int section);
/* The section with this name, or -1. */
int gd_casekeys_section_find(const char *name);

size_t gd_casekeys_count(void);
int gd_casekeys_section_of(size_t key);
const char *gd_casekeys_name(size_t key);
gd_casekey_need gd_casekeys_need(size_t key);
/* false for the keys a study may not vary (case.id). */
bool gd_casekeys_variable(size_t key);
/* true for the keys that hold a real number (what a [sweep] may step). */
bool gd_casekeys_real(size_t key);
/* The word a number-or-word key stores as 0 ("estimate" for
 * rating.K_Hbeta, "material" for the limit stresses), or NULL. */
const char *gd_casekeys_word(size_t key);
/* The key `name` of `section`, or -1. */
long gd_casekeys_find(int section, const char *name);

/* Parses value for key, checks it against the key's allowed values and
 * stores it in spec (SI). On error records "file:line: key = value: reason"
 * (with "study 'NAME': section.key" in a study) and leaves spec unchanged. */
gd_status gd_casekeys_apply(gd_case_spec *spec, size_t key, const char *value,
                            const gd_casekey_where *where, gd_error *err);

/* The number stored for a real-valued (or number-or-word) key, in the unit of its name (the
 * inverse of the SI conversion): what messages about cross-key checks print. */
double gd_casekeys_file_value(const gd_case_spec *spec, size_t key);

/* Optimal-string-alignment edit distance (a transposition counts 1), and
 * whether a word at that distance from a name is close enough to suggest it. */
size_t gd_casekeys_distance(const char *a, const char *b);
bool gd_casekeys_close(const char *word, const char *name);

/* Checks a case id or study name: 1 to GD_CASE_ID_MAX - 1 characters of
 * [A-Za-z0-9._-], not "." or "..". On failure writes the reason (no
 * period) into why[why_size] and returns false. */
bool gd_casekeys_valid_id(const char *id, char *why, size_t why_size);

#endif
