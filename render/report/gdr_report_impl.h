/* gdr_report_impl.h — what the report's section files share (not public):
 * the rendering context, the claim verdicts, lookups of study cases and
 * the table-cell writers that carry data-* sources (gdr_report.h).
 */
#ifndef GDR_REPORT_IMPL_H
#define GDR_REPORT_IMPL_H

#include <stdbool.h>
#include <stddef.h>

#include "geardyn/response.h"
#include "gdr_html.h"
#include "gdr_paper.h"
#include "gdr_report.h"
#include "gdr_review.h"

/* M_PI is POSIX, not C17. */
#define GDR_PI 3.14159265358979323846

typedef enum {
    GDR_VERDICT_REPRODUCED,
    GDR_VERDICT_TREND,
    GDR_VERDICT_NOT,
    GDR_VERDICT_NOT_COMPUTED,
    GDR_VERDICT_COUNT
} gdr_verdict;

typedef struct {
    size_t points;
    const gdr_case_results *cases[GDR_CLAIM_POINTS_MAX];
    double model[GDR_CLAIM_POINTS_MAX];     /* same unit as the claim's paper values */
    double rel_diff[GDR_CLAIM_POINTS_MAX];  /* (model - paper) / |paper| */
    int paper_trend, model_trend;           /* -1, 0, +1 */
    gdr_verdict verdict;
    bool off_by_factor;                     /* a point off by more than GDR_CLAIM_FACTOR */
    const gdr_case_results *failed_case;    /* not computed because this case failed, or NULL */
} gdr_claim_result;

typedef struct {
    const gdr_results *res;
    const gdr_figure_list *figs;
    const gdr_report_options *opt;
    int figure_number, table_number;
    gdr_claim_result claims[GDR_PAPER_CLAIMS];
    size_t verdict_count[GDR_VERDICT_COUNT];
    bool paper;                   /* the case file has [reproduces]: the paper's chapters */
    gdr_review_limits limits;     /* its [review] */
    gdr_review_row *rows;         /* the design review, res->count rows (NULL: out of memory) */
    gdr_buf nav;                  /* one <li> per section opened */
    gd_error *err;
} gdr_report_ctx;

/* The most cases a study chapter lists. */
#define GDR_REPORT_CASES_MAX 256

/* Statistics of a signal: the contract's five and two derived ones. */
typedef enum {
    GDR_STAT_MEAN, GDR_STAT_RMS, GDR_STAT_P2P, GDR_STAT_MIN, GDR_STAT_MAX,
    GDR_STAT_AMP,     /* p2p / 2: "amplitude" in this report */
    GDR_STAT_ABSMAX   /* max(|min|, |max|): "peak |x|" */
} gdr_stat;

double gdr_rep_stat(const gdr_case_results *c, gd_signal s, gdr_stat k);
const char *gdr_rep_stat_key(gdr_stat k);

/* Solved cases (failed ones left out) of the study named study_name
 * (spec.study), in file order, into idx[max]; returns how many. */
size_t gdr_rep_study_cases(const gdr_results *res, const char *study_name, size_t *idx,
                           size_t max);
/* How many cases of the study (NULL: of all) failed. */
size_t gdr_rep_failed_cases(const gdr_results *res, const char *study_name);
/* One paragraph per failed case of the study (NULL: of all): "Case X failed
 * and is left out of <left_out_of>: <message>". left_out_of is our HTML. */
void gdr_rep_failed_notes(const gdr_results *res, gdr_buf *b, const char *study_name,
                          const char *left_out_of);
/* The case of a helix study with this helix angle (deg), or of a torque
 * study with this torque (N m), failed or not; NULL if none. */
const gdr_case_results *gdr_rep_study_case(const gdr_results *res, gdr_study_kind kind,
                                           double value);
const char *gdr_rep_study_name(gdr_study_kind kind);
double gdr_rep_helix_deg(const gdr_case_results *c);

/* Table cells. A plain number, right-aligned. */
void gdr_rep_td_num(gdr_buf *b, double v, int sig);
/* An input value, compact (gdr_html_value). */
void gdr_rep_td_value(gdr_buf *b, double v);
/* A number from a case's file: value shown times scale, with its source
 * (sig 0: an input value, compact: gdr_html_value). */
void gdr_rep_td_src(gdr_buf *b, const gdr_case_results *c, const char *file, const char *key,
                    double value, double scale, int sig);
/* A signal statistic of summary.json, with its source. */
void gdr_rep_td_stat(gdr_buf *b, const gdr_case_results *c, gd_signal s, gdr_stat k,
                     double scale, int sig);
/* A relative difference in %, signed, with a class for large ones; a
 * ratio model/paper outside [0.1, 10] is shown as "×ratio" instead. */
void gdr_rep_td_diff(gdr_buf *b, double model, double paper);
/* A nonzero |relative difference| below this is shown as "≈ 0". */
#define GDR_DIFF_ZERO_REL 1e-6
void gdr_rep_td_text(gdr_buf *b, const char *plain);   /* escaped */
/* summary.json's "impacts" of c: the cell "drive, back" (per mesh period,
 * GDR_IMPACT_COUNTS) and the one of the classification (GDR_IMPACT_CLASS),
 * as parts asks; "—" where absent. */
#define GDR_IMPACT_COUNTS 1
#define GDR_IMPACT_CLASS 2
void gdr_rep_td_impacts(gdr_buf *b, const gdr_case_results *c, int parts);
/* params.json's mesh.damping_in_backlash in words: "in contact only" or
 * "also in the backlash (the paper's form)"; a static string. */
const char *gdr_rep_damping_form(const gdr_case_info *m);
/* One paragraph naming the mesh damping form of the n cases of idx: once
 * when they share it, else per case (a table column would wrap). */
void gdr_rep_damping_note(const gdr_results *res, gdr_buf *b, const size_t *idx, size_t n);

/* <section id=...><h2>, and its entry in the navigation (ctx->nav): the
 * navigation lists exactly the sections opened. Open a section only when
 * it has content. A table caption with a running number. */
void gdr_rep_section_open(gdr_report_ctx *ctx, gdr_buf *b, const char *id, const char *title_html);
void gdr_rep_section_close(gdr_buf *b);
void gdr_rep_table_open(gdr_report_ctx *ctx, gdr_buf *b, const char *caption_html);
void gdr_rep_table_open_class(gdr_report_ctx *ctx, gdr_buf *b, const char *cls,
                              const char *caption_html);

/* The figures of a section (case_id NULL: all of the section; "" only
 * those over several cases; else that case's), in list order. */
void gdr_rep_figures(gdr_report_ctx *ctx, gdr_buf *b, gdr_section section, const char *case_id);
/* One figure at its natural size up to the column width; a click opens the PNG. */
void gdr_rep_one_figure(gdr_report_ctx *ctx, gdr_buf *b, const gdr_figure_info *f);
/* "Per-case figures" of the cases idx[0..n) (their delta and phase figures). */
void gdr_rep_case_figures(gdr_report_ctx *ctx, gdr_buf *b, const size_t *idx, size_t n);

/* The sections, each appended to b. */
void gdr_report_claims_evaluate(gdr_report_ctx *ctx);
const char *gdr_report_verdict_name(gdr_verdict v);
void gdr_report_sec_summary(gdr_report_ctx *ctx, gdr_buf *b);     /* gdr_report_review.c */
void gdr_report_sec_studies(gdr_report_ctx *ctx, gdr_buf *b);     /* gdr_report_review.c */
void gdr_report_sec_cases(gdr_report_ctx *ctx, gdr_buf *b);       /* gdr_report_review.c */
void gdr_report_sec_paper(gdr_report_ctx *ctx, gdr_buf *b);       /* gdr_report.c */
void gdr_report_sec_model(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_assumptions(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_parameters(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_stiffness(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_helix(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_torque(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_spectra(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_modes(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_sweeps(gdr_report_ctx *ctx, gdr_buf *b); /* gdr_report_sweep.c */
void gdr_report_sec_rating(gdr_report_ctx *ctx, gdr_buf *b); /* gdr_report_rating.c */
void gdr_report_sec_montecarlo(gdr_report_ctx *ctx, gdr_buf *b); /* gdr_report_montecarlo.c */
void gdr_report_sec_claims(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_audit(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_animation(gdr_report_ctx *ctx, gdr_buf *b);
void gdr_report_sec_provenance(gdr_report_ctx *ctx, gdr_buf *b);

/* gdr_report_sens.c: the sensitivity column and tables. */
/* quiet: an empty cell (not "not varied"/"not computed") when nothing varies key;
 * study: only the variations of that study's cases (NULL: every case's). */
void gdr_report_sensitivity_cell(gdr_report_ctx *ctx, gdr_buf *b, const char *key, bool quiet,
                                 const char *study);
void gdr_report_sensitivity_tables(gdr_report_ctx *ctx, gdr_buf *b);

/* The compiled-in templates (generated by render/report.cmake). */
extern const unsigned char gdr_template_report_html[];
extern const size_t gdr_template_report_html_len;
extern const unsigned char gdr_template_report_css[];
extern const size_t gdr_template_report_css_len;

#endif
