/* gdr_figures.c — the report's figures from a results folder:
 * which figures a case file gets, in what order, and the writing of each
 * as PNG, SVG, PDF and CSV. The figures themselves are drawn by the
 * families in gdr_fig_*.c (stiffness, time histories, spectra, trends,
 * per-case figures, the potential-energy TE and stiffness figures and a
 * study's TE design curve, the sensitivity tornado), on the helpers of
 * gdr_fig_common.c.
 *
 * Time split: draw_seconds is the building of the figures (data chosen,
 * decimated, added to axes), write_seconds the rendering and writing of
 * the four files (cairo draws while it writes, so the two cannot be
 * separated further without rendering twice).
 *
 * Not here: the HTML report (gdr_report) and any solving.
 */
#include "gd_clock.h"
#include "gdr_figures.h"

#include <assert.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "gd_atomic_file.h"
#include "gdr_fig_impl.h"
#include "gdr_fig_montecarlo.h"
#include "gdr_fig_sweep.h"

static size_t list_studies(const gdr_results *res, const char **names)
{
    size_t n = 0;
    for (size_t i = 0; i < res->count; ++i) {
        const char *s = res->cases[i].info.study;
        if (s[0] == '\0')
            continue;
        size_t k = 0;
        while (k < n && strcmp(names[k], s) != 0)
            k++;
        if (k == n)
            names[n++] = s;
    }
    return n;
}

/* Whether cases a and b have the same Campbell diagram (the same
 * campbell block, operating speed and teeth) or, with shapes, the same
 * modes (frequencies and shapes). */
static bool same_modes(const gdr_case_results *a, const gdr_case_results *b, bool shapes)
{
    static const char *const campbell_keys[] = {"campbell", "operating_speed_rpm",
                                                 "pinion_teeth", "resonances"};
    static const char *const mode_keys[] = {"modes"};
    const char *const *keys = shapes ? mode_keys : campbell_keys;
    size_t nk = shapes ? 1 : 4;
    if (a->modes_json == NULL || b->modes_json == NULL)
        return false;
    for (size_t i = 0; i < nk; ++i) {
        const cJSON *x = cJSON_GetObjectItemCaseSensitive(a->modes_json, keys[i]);
        const cJSON *y = cJSON_GetObjectItemCaseSensitive(b->modes_json, keys[i]);
        if (x == NULL || y == NULL || !cJSON_Compare(x, y, true))
            return false;
    }
    return true;
}

/* For case i: false when an earlier solved case has the same diagram
 * (drawn there); else true, with the later ones' ids in also. */
static bool first_of_group(const gdr_results *res, size_t i, bool shapes, char *also,
                           size_t n)
{
    also[0] = '\0';
    for (size_t j = 0; j < i; ++j)
        if (!res->cases[j].failed && same_modes(&res->cases[j], &res->cases[i], shapes))
            return false;
    for (size_t j = i + 1; j < res->count; ++j)
        if (!res->cases[j].failed && same_modes(&res->cases[j], &res->cases[i], shapes)) {
            size_t len = strlen(also);
            snprintf(also + len, n - len, "%s%s", len ? ", " : "", res->cases[j].info.id);
        }
    return true;
}

static gd_status draw_study(gdr_fig_ctx *ctx, const char *study, const size_t *idx, size_t n,
                            gd_error *err)
{
    gd_status st = GD_OK;
    if (strcmp(study, "helix") == 0) {
        static const gd_signal sig[3] = {GD_SIG_Z_P, GD_SIG_TH_P, GD_SIG_F_Z};
        st = gdr_fig_histories(ctx, study, idx, n, sig, GDR_SECTION_HELIX, err);
        if (st == GD_OK)
            st = gdr_fig_spectra(ctx, study, idx, n, sig, err);
        if (st == GD_OK)
            st = gdr_fig_helix_trend(ctx, idx, n, err);
    } else if (strcmp(study, "torque") == 0) {
        static const gd_signal sig[3] = {GD_SIG_Y_P, GD_SIG_TH_P, GD_SIG_F_Y};
        st = gdr_fig_histories(ctx, study, idx, n, sig, GDR_SECTION_TORQUE, err);
        if (st == GD_OK)
            st = gdr_fig_spectra(ctx, study, idx, n, sig, err);
        if (st == GD_OK)
            st = gdr_fig_torque_trend(ctx, idx, n, err);
    } else {
        st = gdr_fig_generic_trend(ctx, study, idx, n, err);
    }
    /* A study of a tooth modification: its TE design curve (else nothing). */
    if (st == GD_OK)
        st = gdr_fig_te_design(ctx, study, idx, n, err);
    return st;
}

gd_status gdr_figures_draw_all(const gdr_results *res, const char *figdir,
                               gdr_figure_list *out, gd_error *err)
{
    return gdr_figures_draw_all_opts(res, figdir, NULL, out, err);
}

gd_status gdr_figures_draw_all_opts(const gdr_results *res, const char *figdir,
                                    const gdr_figure_options *opt, gdr_figure_list *out,
                                    gd_error *err)
{
    assert(res != NULL && figdir != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    gd_error local;
    if (err == NULL) { /* the families read err->status: give them storage */
        gd_error_init(&local);
        err = &local;
    }
    if (res->count == 0)
        return gd_error_set(err, GD_ERR_INPUT, "%s: no cases to draw", res->dir);
    gd_status st = gd_atomic_file_mkdirs(figdir, err);
    if (st != GD_OK)
        return st;
    gdr_fig_ctx ctx = {.res = res, .figdir = figdir, .input_hash = "", .list = out};
    if (opt != NULL)
        ctx.opt = *opt;
    if (!(ctx.opt.resonance_margin_percent > 0.0))
        ctx.opt.resonance_margin_percent = 10.0;
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(res->provenance, "input_sha256");
    if (cJSON_IsString(h) && h->valuestring != NULL)
        ctx.input_hash = h->valuestring;

    size_t *idx = malloc(res->count * sizeof *idx);
    const char **studies = malloc(res->count * sizeof *studies);
    if (idx == NULL || studies == NULL) {
        st = gd_error_set(err, GD_ERR_NOMEM, "figures: out of memory");
        goto done;
    }
    /* The stiffness figure over the helix study's angles, else the first
     * case (its model only: drawn even when every case failed). */
    size_t n = gdr_fig_study_cases(res, "helix", idx);
    if (n == 0) {
        const gdr_case_results *first = gdr_results_first_solved(res);
        idx[0] = first != NULL ? (size_t)(first - res->cases) : 0;
        n = 1;
    }
    st = gdr_fig_stiffness(&ctx, idx, n, err);

    size_t n_studies = list_studies(res, studies);
    for (size_t s = 0; s < n_studies && st == GD_OK; ++s) {
        /* the study's solved cases only; none solved: no study figures */
        n = gdr_fig_study_cases(res, studies[s], idx);
        if (n > 0)
            st = draw_study(&ctx, studies[s], idx, n, err);
    }
    for (size_t i = 0; i < res->count && st == GD_OK; ++i) {
        const gdr_case_results *c = &res->cases[i];
        if (c->failed) /* nothing of it on disk to draw */
            continue;
        st = gdr_fig_delta(&ctx, c, err);
        if (st == GD_OK)
            st = gdr_fig_phase(&ctx, c, err);
        /* potential_energy cases only (their two extra files) */
        if (st == GD_OK)
            st = gdr_fig_te_case(&ctx, c, err);
        if (st == GD_OK)
            st = gdr_fig_mesh_stiffness_case(&ctx, c, err);
        /* Identical diagrams once (the torque study's cases share their
         * linearised modes): the first case's, naming the others. */
        char also[1024];
        if (st == GD_OK && first_of_group(res, i, false, also, sizeof also))
            st = gdr_fig_campbell(&ctx, c, also, err);
        if (st == GD_OK && first_of_group(res, i, true, also, sizeof also))
            st = gdr_fig_modes(&ctx, c, also, err);
    }
    if (st == GD_OK) /* the sweep folders beside the cases */
        st = gdr_fig_sweeps(&ctx, err);
    if (st == GD_OK) /* the tolerance-study folders likewise */
        st = gdr_fig_montecarlos(&ctx, err);
    if (st == GD_OK)
        st = gdr_fig_sensitivity_tornado(&ctx, err);
done:
    free(idx);
    free(studies);
    if (st != GD_OK)
        gdr_figure_list_fini(out);
    return st;
}

void gdr_figure_list_fini(gdr_figure_list *list)
{
    if (list == NULL)
        return;
    free(list->items);
    memset(list, 0, sizeof *list);
}
