/* gd_casefile_impl.h — NOT a public header: the case-file reader's state
 * and the few functions its files call across one another
 * (gd_casefile.c, gd_casefile_study.c, gd_casefile_sensitivity.c,
 * gd_casefile_sweep.c, gd_casefile_montecarlo.c, gd_casefile_value.c).
 * Nothing outside those files includes it; the interface is gd_casefile.h.
 *
 * It holds no logic beyond the reader's error latch: the line reader and
 * load live in gd_casefile.c, studies and the finished case list in
 * gd_casefile_study.c, [sensitivity] in gd_casefile_sensitivity.c, single
 * keys outside a file in gd_casefile_value.c.
 */
#ifndef GD_CASEFILE_IMPL_H
#define GD_CASEFILE_IMPL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "geardyn/casefile.h"
#include "gd_casekeys.h"

/* Where a key's value came from: its line (0: the default) and the study
 * that set it (NULL: the base case). */
typedef struct {
    int line;
    const char *study;
} gd_casefile_origin;

/* What the list keeps of a case's origins: the study's name is the case's
 * own (gd_case_spec.study), so a flag replaces the reader's pointer. */
struct gd_case_origins {
    int line[GD_CASEKEYS_MAX];
    bool from_study[GD_CASEKEYS_MAX];
};

/* One `section.key = v1, v2, ...` (or `ids = ...`) of a study. */
typedef struct {
    size_t key;
    int line;
    size_t count;
    char *text;        /* owned: the list with each ',' replaced by '\0' */
    char **items;      /* owned: count pointers into text, trimmed */
} gd_casefile_study_list;

typedef struct {
    char name[GD_CASE_ID_MAX];
    int line;                         /* of the [study NAME] header */
    char title[GD_CASE_TITLE_MAX];
    int title_line;
    gd_casefile_study_list ids;                   /* count 0: ids not given */
    gd_casefile_study_list *lists;                /* owned */
    size_t n_lists, cap_lists;
    size_t length;                    /* common length of its lists, 0 before the first */
    char first_list[96];              /* the list that set length, for messages */
} gd_casefile_study;

/* [review], [reproduces] and [report] keys (gd_casefile_review.c), and the [reproduces] line. */
#define GD_CF_REPORT_LINES 10

typedef struct {
    const char *path;                 /* as the user gave it: every message starts with it */
    char dir[GD_PATH_MAX];            /* its folder, "" for the current one */
    FILE *fp;
    size_t bytes;                     /* read so far (gd_text_file) */
    int line;
    gd_status st;
    gd_error *err;

    int section;                      /* a gd_casekey_section, or -1 */
    long cur_study;                   /* index into studies, or -1 */

    gd_case_spec base;
    gd_casefile_origin base_origin[GD_CASEKEYS_MAX];

    gd_casefile_study *studies;                   /* owned */
    size_t n_studies, cap_studies;

    bool in_sens;                     /* inside [sensitivity] or [sensitivity STUDY] */
    char sens_study[GD_CASE_ID_MAX];  /* that STUDY, "" for all cases */
    int sens_line;                    /* of the header */
    gd_sensitivity_variation *sens;   /* owned until handed to the list */
    size_t n_sens, cap_sens;

    long cur_sweep;                   /* index into sweeps, or -1 */
    gd_sweep_spec *sweeps;            /* owned until handed to the list */
    int (*sweep_lines)[16];           /* per sweep: the line of each of its keys (0: unset) */
    size_t n_sweeps, cap_sweeps;
    long cur_mc;                      /* index into mc, or -1 */
    gd_mc_spec *mc;                   /* owned until handed to the list */
    struct gd_casefile_mc_extra *mc_extra;   /* per section: key lines, study, case */
    size_t n_mc, cap_mc;
    int report_section;               /* a gd_casefile_report_section, or 0 */
    gd_report_settings report;
    int report_line[GD_CF_REPORT_LINES]; /* of each key of those sections (0: not set) */
    int rating_line;                  /* of the first [rating] header, 0: none */
} gd_casefile_reader;

/* The sections of gd_casefile_review.c (0: none of them). */
enum { GD_CF_REVIEW = 1, GD_CF_REPRODUCES, GD_CF_REPORT };

static inline bool gd_casefile_failed(const gd_casefile_reader *r)
{
    return r->st != GD_OK;
}

/* Records the first error (later ones are dropped) and latches r->st. */
void gd_casefile_fail(gd_casefile_reader *r, gd_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Trims blanks at both ends, in place; returns the first non-blank. */
char *gd_casefile_trim(char *s);

/* The key of "section.key", or -1. */
long gd_casefile_find_dotted(const char *name);

/* gd_casefile_value.c: a decimal number taking the whole text, finite;
 * no nan, inf or hex (as the case keys, gd_casekeys.c). For the values of
 * the [sweep] and [montecarlo] sections. */
bool gd_casefile_parse_number(const char *s, double *out);

/* gd_casefile_study.c */
void gd_casefile_open_study(gd_casefile_reader *r, const char *name);
void gd_casefile_study_key(gd_casefile_reader *r, const char *name, const char *value);
void gd_casefile_studies_fini(gd_casefile_reader *r);
gd_status gd_casefile_build_list(gd_casefile_reader *r, gd_case_list *out);

/* gd_casefile_sensitivity.c */
void gd_casefile_open_sensitivity(gd_casefile_reader *r, const char *study_name_);
void gd_casefile_sensitivity_key(gd_casefile_reader *r, const char *name, const char *value);
void gd_casefile_check_sensitivity(gd_casefile_reader *r, const gd_case_list *list);

/* gd_casefile_sweep.c */
void gd_casefile_open_sweep(gd_casefile_reader *r, const char *name);
void gd_casefile_sweep_key(gd_casefile_reader *r, const char *name, const char *value);
/* The checks of a sweep's whole section (required keys), at its end. */
void gd_casefile_close_sweep(gd_casefile_reader *r);
/* Gives each sweep the finished base case and checks it, and the names
 * against the case ids of list. */
void gd_casefile_finish_sweeps(gd_casefile_reader *r, const gd_case_list *list);
void gd_casefile_sweeps_fini(gd_casefile_reader *r);

/* gd_casefile_montecarlo.c */
void gd_casefile_open_montecarlo(gd_casefile_reader *r, const char *name);
void gd_casefile_montecarlo_key(gd_casefile_reader *r, const char *name, const char *value);
/* The checks of the whole section (required keys), at its end. */
void gd_casefile_close_montecarlo(gd_casefile_reader *r);
/* Picks each section's base case from list and checks the draws against
 * the keys' ranges on it, and the names against the case ids. */
void gd_casefile_finish_montecarlo(gd_casefile_reader *r, const gd_case_list *list);
void gd_casefile_montecarlo_fini(gd_casefile_reader *r);

/* gd_casefile_study.c: the checks that need a whole case (required keys,
 * t_steady_s < t_end_s, ...); o: where each value came from. */
void gd_casefile_check_case(gd_casefile_reader *r, const gd_case_spec *c,
                            const gd_casefile_origin *o);
/* gd_casefile_rating.c: whether a case with [rating] is inside the ISO 6336
 * formulas' range (helix angle, contact ratio, profile shifts, torque,
 * the material's hardness range). */
void gd_casefile_check_rating(gd_casefile_reader *r, const gd_case_spec *c,
                              const gd_casefile_origin *o);
/* gd_casefile_review.c: [review], [reproduces], [report]. open returns
 * whether name is one of them (and opens it). */
bool gd_casefile_open_report_section(gd_casefile_reader *r, const char *name);
void gd_casefile_report_key(gd_casefile_reader *r, const char *name, const char *value);
/* After the list is built: animate names one of its cases. */
void gd_casefile_check_report(gd_casefile_reader *r, const gd_case_list *list);

#endif
