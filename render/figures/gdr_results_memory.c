/* gdr_results_memory.c — the study's observer (gd_study_observer,
 * geardyn/study.h) that keeps, per case, what gdr_results_load would read
 * of its response.csv and spectrum.csv (gdr_results.h): each row goes into
 * the same accumulator the file's parser feeds (gdr_response_acc.h), so
 * the windows are the same bits, and spectrum.csv's columns are copied as
 * the writer printed them. gdr_results_load_memory (gdr_results.c) then
 * takes a case from here instead of parsing its files.
 *
 * A case is given only when it is whole: the folder committed, every row
 * told, nothing refused or out of memory; anything less and its files are
 * read (the error, if any, is then the file's, with its path and line).
 * Not here: any other file of the folder, and any check the parser makes
 * of the text (the doubles never were text).
 */
#include "gdr_results_memory.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gdr_response_acc.h"

typedef struct {
    char id[GD_CASE_ID_MAX];
    char path[GD_CASE_ID_MAX + 32];   /* "<id>/response.csv", the accumulator's messages */
    double dt_s, t_steady_s, mesh_period_s;   /* the model's: checked against params.json */
    size_t rows_expected;
    bool broken;          /* a row refused, out of memory, or not written */
    bool whole;           /* written, every row: part holds the response */
    bool spectrum;        /* part holds the spectrum */
    gdr_response_acc acc;
    gdr_case_results part;   /* the response windows and the spectrum */
} mem_case;

struct gdr_results_memory {
    pthread_mutex_t lock;       /* the table; a case's own data is its thread's */
    size_t cap;
    mem_case **cases;           /* by the study's case index; NULL: not told */
};

gdr_results_memory *gdr_results_memory_new(void)
{
    gdr_results_memory *mem = calloc(1, sizeof *mem);
    if (mem != NULL && pthread_mutex_init(&mem->lock, NULL) != 0) {
        free(mem);
        mem = NULL;
    }
    return mem;
}

static void part_fini(gdr_case_results *c)
{
    gd_response_fini(&c->response);
    gd_response_fini(&c->response_head);
    free(c->delta_envelope);
    free(c->spectrum_frequency_Hz);
    memset(c, 0, sizeof *c);
}

static void case_free(mem_case *mc)
{
    if (mc == NULL)
        return;
    gdr_response_acc_fini(&mc->acc);
    part_fini(&mc->part);
    free(mc);
}

void gdr_results_memory_free(gdr_results_memory *mem)
{
    if (mem == NULL)
        return;
    for (size_t i = 0; i < mem->cap; i++)
        case_free(mem->cases[i]);
    free(mem->cases);
    pthread_mutex_destroy(&mem->lock);
    free(mem);
}

/* Puts mc at index (replacing what was there); false when out of memory. */
static bool store(gdr_results_memory *mem, size_t index, mem_case *mc)
{
    bool ok = true;
    pthread_mutex_lock(&mem->lock);
    if (index >= mem->cap) {
        size_t cap = mem->cap ? mem->cap : 16;
        while (cap <= index)
            cap *= 2;
        mem_case **t = realloc(mem->cases, cap * sizeof *t);
        if (t == NULL) {
            ok = false;
        } else {
            memset(t + mem->cap, 0, (cap - mem->cap) * sizeof *t);
            mem->cases = t;
            mem->cap = cap;
        }
    }
    if (ok) {
        case_free(mem->cases[index]);
        mem->cases[index] = mc;
    }
    pthread_mutex_unlock(&mem->lock);
    return ok;
}

static mem_case *case_new(size_t index, const gd_model *m)
{
    mem_case *mc = calloc(1, sizeof *mc);
    if (mc == NULL)
        return NULL;
    snprintf(mc->id, sizeof mc->id, "%s", m->spec.id);
    snprintf(mc->path, sizeof mc->path, "%s/response.csv", mc->id);
    mc->dt_s = m->dt_s;
    mc->t_steady_s = m->t_steady_s;
    mc->mesh_period_s = m->mesh_period_s;
    (void)index;
    return mc;
}

static void *obs_begin(void *user, size_t index, const gd_model *m, size_t rows)
{
    gdr_results_memory *mem = user;
    mem_case *mc = case_new(index, m);
    if (mc == NULL)
        return NULL;   /* its files are read */
    mc->rows_expected = rows;
    gdr_response_acc_init(&mc->acc, mc->path, mc->dt_s, mc->t_steady_s, mc->mesh_period_s);
    if (!store(mem, index, mc)) {
        case_free(mc);
        return NULL;
    }
    return mc;
}

static void obs_row(void *ctx, const gd_row *row)
{
    mem_case *mc = ctx;
    if (!mc->broken && gdr_response_acc_row(&mc->acc, row->t_s, row->signal, NULL) != GD_OK)
        mc->broken = true;
}

static void obs_spectrum(void *ctx, size_t bins, const double *frequency_Hz,
                         const double *order, const double *const *amplitude)
{
    mem_case *mc = ctx;
    gdr_case_results *c = &mc->part;
    /* The parser refuses a file without rows or with a number that is not
     * finite: such a spectrum is left to it. */
    if (mc->broken || bins == 0)
        return;
    const size_t cols = 2 + GD_SIGNAL_COUNT;
    double *block = malloc(bins * cols * sizeof *block);
    if (block == NULL)
        return;
    memcpy(block, frequency_Hz, bins * sizeof *block);
    memcpy(block + bins, order, bins * sizeof *block);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        memcpy(block + (size_t)(2 + s) * bins, amplitude[s], bins * sizeof *block);
    for (size_t i = 0; i < bins * cols; i++)
        if (!isfinite(block[i])) {
            free(block);
            return;
        }
    c->spectrum_bins = bins;
    c->spectrum_frequency_Hz = block;   /* owns the block */
    c->spectrum_order = block + bins;
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        c->spectrum[s] = block + (size_t)(2 + s) * bins;
    mc->spectrum = true;
}

static void obs_end(void *ctx, bool written)
{
    mem_case *mc = ctx;
    if (written && !mc->broken && mc->acc.rows == mc->rows_expected &&
        gdr_response_acc_finish(&mc->acc, &mc->part, NULL) == GD_OK) {
        mc->whole = true;
    } else {
        mc->broken = true;
        part_fini(&mc->part);
        mc->spectrum = false;
    }
    gdr_response_acc_fini(&mc->acc);
}

/* dst = a copy of src (allocated); false when out of memory. */
static bool copy_response(gd_response *dst, const gd_response *src)
{
    if (gd_response_init(dst, src->capacity, NULL) != GD_OK)
        return false;
    memcpy(dst->t_s, src->t_s,
           (size_t)(1 + GD_SIGNAL_COUNT) * src->capacity * sizeof *dst->t_s);
    dst->rows = src->rows;
    dst->dt_row_s = src->dt_row_s;
    dst->steady_begin = src->steady_begin;
    return true;
}

/* Case of's windows and spectrum for its twin at index (after every end,
 * on the study's calling thread). */
static void obs_twin(void *user, size_t index, const gd_model *m, size_t of)
{
    gdr_results_memory *mem = user;
    const mem_case *src = of < mem->cap ? mem->cases[of] : NULL;
    if (src == NULL || !src->whole)
        return;
    mem_case *mc = case_new(index, m);
    if (mc == NULL)
        return;
    const gdr_case_results *a = &src->part;
    gdr_case_results *b = &mc->part;
    bool ok = copy_response(&b->response, &a->response) &&
              copy_response(&b->response_head, &a->response_head);
    b->response_rows = a->response_rows;
    b->response_steady_begin = a->response_steady_begin;
    b->response_first = a->response_first;
    b->head_first = a->head_first;
    b->delta_periods = a->delta_periods;
    const size_t env_n = 3 * a->delta_periods;
    b->delta_envelope = ok ? malloc((env_n ? env_n : 1) * sizeof *b->delta_envelope) : NULL;
    ok = ok && b->delta_envelope != NULL;
    if (ok && env_n > 0)
        memcpy(b->delta_envelope, a->delta_envelope, env_n * sizeof *b->delta_envelope);
    if (ok && src->spectrum) {
        const size_t n = a->spectrum_bins * (2 + GD_SIGNAL_COUNT);
        double *block = malloc(n * sizeof *block);
        if (block != NULL) {
            memcpy(block, a->spectrum_frequency_Hz, n * sizeof *block);
            b->spectrum_bins = a->spectrum_bins;
            b->spectrum_frequency_Hz = block;
            b->spectrum_order = block + b->spectrum_bins;
            for (int s = 0; s < GD_SIGNAL_COUNT; s++)
                b->spectrum[s] = block + (size_t)(2 + s) * b->spectrum_bins;
            mc->spectrum = true;
        }
    }
    mc->whole = ok;
    if (!ok || !store(mem, index, mc))
        case_free(mc);
}

void gdr_results_memory_observer(gdr_results_memory *mem, gd_study_observer *obs)
{
    *obs = (gd_study_observer){.user = mem, .begin = obs_begin, .row = obs_row,
                               .spectrum = obs_spectrum, .end = obs_end, .twin = obs_twin};
}

size_t gdr_results_memory_cases(const gdr_results_memory *mem)
{
    size_t n = 0;
    for (size_t i = 0; mem != NULL && i < mem->cap; i++)
        n += mem->cases[i] != NULL && mem->cases[i]->whole && mem->cases[i]->spectrum;
    return n;
}

/* The same bits (a NaN is never one of them: the rows are finite). */
static bool same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

void gdr_results_memory_take(gdr_results_memory *mem, size_t index, gdr_case_results *c)
{
    mem_case *mc = mem != NULL && index < mem->cap ? mem->cases[index] : NULL;
    const gdr_case_info *m = &c->info;
    if (mc == NULL || !mc->whole || strcmp(mc->id, m->id) != 0 ||
        !same_bits(mc->dt_s, m->dt_s) || !same_bits(mc->t_steady_s, m->t_steady_s) ||
        !same_bits(mc->mesh_period_s, m->mesh_period_s))
        return;
    gdr_case_results *p = &mc->part;
    c->response = p->response;
    c->response_rows = p->response_rows;
    c->response_steady_begin = p->response_steady_begin;
    c->response_first = p->response_first;
    c->response_head = p->response_head;
    c->head_first = p->head_first;
    c->delta_periods = p->delta_periods;
    c->delta_envelope = p->delta_envelope;
    c->response_from_memory = true;
    if (mc->spectrum) {
        c->spectrum_bins = p->spectrum_bins;
        c->spectrum_frequency_Hz = p->spectrum_frequency_Hz;
        c->spectrum_order = p->spectrum_order;
        memcpy(c->spectrum, p->spectrum, sizeof c->spectrum);
        c->spectrum_from_memory = true;
    }
    /* moved: the next load reads the files */
    memset(p, 0, sizeof *p);
    mc->whole = mc->spectrum = false;
}
