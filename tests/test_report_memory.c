/* test_report_memory.c — the report drawn from what the study handed its
 * observer in this process (gd_study_observer, geardyn/study.h;
 * gdr_results_memory, gdr_results.h) instead of parsing response.csv and
 * spectrum.csv back, on examples/paper.ini cut before its [sensitivity]
 * sections and shortened to t_end 0.2 s, t_steady 0.1 s (six cases;
 * torque-100 is helix-10's twin, solved once and copied):
 * - the study on 2 threads in the batched lanes, the store attached:
 *   all 6 cases held whole (the twin's copy included); the report built
 *   from the files (no store) and then, with every case's response.csv and
 *   spectrum.csv moved away, from the store: the build succeeds, every
 *   figure file and review.csv are byte for byte the files' build's, and
 *   index.html too outside its volatile block; the store is consumed (0
 *   cases left) and a build from the files alone now fails with GD_ERR_IO
 *   naming helix-10/response.csv (so it was the store that drew it);
 * - the study on 1 thread on the scalar path (GD_BATCH_LANES 1's
 *   gd_study_options.batch_lanes = 1) through an observer that forwards
 *   to the store but drops helix-18's last row, never begins torque-200
 *   and withholds torque-300's spectrum: gdr_results_load_memory takes
 *   helix-10, helix-25, torque-100 whole from memory, torque-300's
 *   response only, and reads helix-18 (incomplete) and torque-200 (not
 *   told) from their files; every case's windows (tail response, head,
 *   row counts and offsets, delta envelope) and spectrum are bit for bit
 *   gdr_results_load's; a store never attached gives every case from the
 *   files, the same bits;
 * - the study's files are the same bytes with the observer as without
 *   (response.csv and spectrum.csv of every case).
 */
#define _GNU_SOURCE /* mkdtemp, memmem */

#include "gd_test.h"
#include "report_html.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "gdr_report.h"
#include "gdr_results.h"
#include "geardyn/study.h"

static char work[256];
static char casefile[600];

static const char *const ids[6] = {"helix-10",   "helix-18",   "helix-25",
                                   "torque-100", "torque-200", "torque-300"};


static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_report_memory.XXXXXX");
    if (mkdtemp(work) == NULL)
        return -1;
    char *ini = gd_test_read_file(GD_SOURCE_DIR "/examples/paper.ini", NULL);
    if (ini == NULL)
        return -1;
    gd_test_replace(&ini, "t_end_s = 1.0", "t_end_s = 0.2");
    gd_test_replace(&ini, "t_steady_s = 0.5", "t_steady_s = 0.1");
    char *cut = strstr(ini, "\n[sensitivity]");
    if (cut == NULL)
        return -1;
    cut[1] = '\0';
    snprintf(casefile, sizeof casefile, "%s/short.ini", work);
    FILE *f = fopen(casefile, "wb");
    if (f == NULL)
        return -1;
    fputs(ini, f);
    fclose(f);
    free(ini);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

static void run_study(const char *out, const gd_study_observer *obs, int jobs, int lanes)
{
    gd_study_options opt;
    gd_study_options_default(&opt);
    opt.jobs = jobs;
    opt.batch_lanes = lanes;
    opt.observer = obs;
    gd_study_outcome o;
    gd_error err;
    gd_error_init(&err);
    gd_status st = gd_study_run(casefile, &opt, out, NULL, NULL, &o, &err);
    if (st != GD_OK)
        fail_msg("gd_study_run: %s", err.message);
    assert_int_equal(o.cases, 6);
    assert_int_equal(o.failed, 0);
}

/* ---- the report's files, kept to compare */

typedef struct {
    char name[300];
    char *data;
    size_t len;
} file_copy;

enum { MAXF = 1024 };

/* Every file of dir/figures, review.csv and the stable part of index.html. */
static size_t snapshot(const char *dir, file_copy *out)
{
    char figdir[700];
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    DIR *d = opendir(figdir);
    assert_non_null(d);
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        assert_true(n + 2 < MAXF);
        char path[sizeof figdir + 260];
        snprintf(out[n].name, sizeof out[n].name, "figures/%.250s", e->d_name);
        snprintf(path, sizeof path, "%s/%.250s", figdir, e->d_name);
        out[n].data = gd_test_read_file(path, &out[n].len);
        assert_non_null(out[n].data);
        n++;
    }
    closedir(d);
    char path[800];
    snprintf(out[n].name, sizeof out[n].name, "review.csv");
    snprintf(path, sizeof path, "%s/review.csv", dir);
    out[n].data = gd_test_read_file(path, &out[n].len);
    assert_non_null(out[n].data);
    n++;
    snprintf(out[n].name, sizeof out[n].name, "index.html (stable part)");
    out[n].data = report_stable_html(dir);
    out[n].len = strlen(out[n].data);
    n++;
    return n;
}

static void snapshot_free(file_copy *f, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(f[i].data);
}

static const file_copy *find_copy(const file_copy *f, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(f[i].name, name) == 0)
            return &f[i];
    return NULL;
}

/* cairo may stamp a PDF with the second it was written: b's
 * "/CreationDate (D:...)" value copied into a when that is all that
 * differs in it. */
static void mask_pdf_date(char *a, const char *b, size_t len)
{
    const char key[] = "/CreationDate (D:";
    char *p = memmem(a, len, key, sizeof key - 1);
    if (p == NULL)
        return;
    size_t off = (size_t)(p - a) + sizeof key - 1, k = 0;
    while (off + k < len && a[off + k] != ')')
        k++;
    memcpy(a + off, b + off, k);
}

static void build(const char *dir, gdr_results_memory *mem, gd_status want, gd_error *err)
{
    gdr_build_options bo = {0};
    bo.memory = mem;
    gdr_build_outcome o;
    gd_error_init(err);
    gd_status st = gdr_report_build(dir, &bo, &o, err);
    if (st != want)
        fail_msg("gdr_report_build(%s, memory %s): status %d, want %d: %s", dir,
                 mem ? "on" : "off", (int)st, (int)want, err->message);
}

static void move_csvs(const char *dir, const char *from_suffix, const char *to_suffix)
{
    static const char *const files[2] = {"response.csv", "spectrum.csv"};
    for (int i = 0; i < 6; i++)
        for (int f = 0; f < 2; f++) {
            char a[900], b[900];
            snprintf(a, sizeof a, "%s/%s/%s%s", dir, ids[i], files[f], from_suffix);
            snprintf(b, sizeof b, "%s/%s/%s%s", dir, ids[i], files[f], to_suffix);
            assert_int_equal(rename(a, b), 0);
        }
}

static void test_memory_same_bytes_without_csvs(void **state)
{
    (void)state;
    char dir[600];
    snprintf(dir, sizeof dir, "%s/a", work);
    gdr_results_memory *mem = gdr_results_memory_new();
    assert_non_null(mem);
    gd_study_observer obs;
    gdr_results_memory_observer(mem, &obs);
    run_study(dir, &obs, 2, 0);
    assert_int_equal(gdr_results_memory_cases(mem), 6);

    gd_error err;
    build(dir, NULL, GD_OK, &err);
    static file_copy disk[MAXF], memory[MAXF];
    const size_t nd = snapshot(dir, disk);
    assert_true(nd >= 40);

    move_csvs(dir, "", ".away");
    build(dir, mem, GD_OK, &err);
    assert_int_equal(gdr_results_memory_cases(mem), 0);   /* taken by the build */
    const size_t nm = snapshot(dir, memory);
    assert_int_equal(nm, nd);
    for (size_t i = 0; i < nm; i++) {
        const file_copy *d = find_copy(disk, nd, memory[i].name);
        if (d == NULL)
            fail_msg("%s: drawn from memory only", memory[i].name);
        if (d->len == memory[i].len)
            mask_pdf_date(memory[i].data, d->data, d->len);
        if (d->len != memory[i].len || memcmp(d->data, memory[i].data, d->len) != 0)
            fail_msg("%s: not the same bytes from memory as from the files", d->name);
    }
    /* the files are gone: only the store could have drawn it */
    build(dir, NULL, GD_ERR_IO, &err);
    assert_non_null(strstr(err.message, "helix-10/response.csv"));
    move_csvs(dir, ".away", "");
    snapshot_free(disk, nd);
    snapshot_free(memory, nm);
    gdr_results_memory_free(mem);
}

/* ---- an observer that forwards to the store, with gaps */

typedef struct {
    void *ctx;          /* the store's */
    size_t index;
    size_t rows;
} gap_case;

static gd_study_observer gap_inner;

static void *gap_begin(void *user, size_t index, const gd_model *m, size_t rows)
{
    (void)user;
    if (index == 4)
        return NULL;   /* torque-200: never told */
    void *ctx = gap_inner.begin(gap_inner.user, index, m, rows);
    if (ctx == NULL)
        return NULL;
    gap_case *g = malloc(sizeof *g);
    assert_non_null(g);
    g->ctx = ctx;
    g->index = index;
    g->rows = rows;
    return g;
}

static void gap_row(void *ctx, const gd_row *row)
{
    gap_case *g = ctx;
    if (g->index == 1 && row->index + 1 == g->rows)
        return;   /* helix-18: its last row dropped */
    gap_inner.row(g->ctx, row);
}

static void gap_spectrum(void *ctx, size_t bins, const double *f, const double *order,
                         const double *const *amp)
{
    gap_case *g = ctx;
    if (g->index != 5)   /* torque-300: its spectrum withheld */
        gap_inner.spectrum(g->ctx, bins, f, order, amp);
}

static void gap_end(void *ctx, bool written)
{
    gap_case *g = ctx;
    gap_inner.end(g->ctx, written);
    free(g);
}

static void gap_twin(void *user, size_t index, const gd_model *m, size_t of)
{
    (void)user;
    gap_inner.twin(gap_inner.user, index, m, of);
}

static void same_response(const gd_response *a, const gd_response *b, const char *what,
                          const char *id)
{
    if (a->rows != b->rows || a->steady_begin != b->steady_begin ||
        memcmp(&a->dt_row_s, &b->dt_row_s, sizeof a->dt_row_s) != 0)
        fail_msg("%s %s: rows %zu/%zu, steady_begin %zu/%zu", id, what, a->rows, b->rows,
                 a->steady_begin, b->steady_begin);
    assert_true(a->rows > 0);
    if (memcmp(a->t_s, b->t_s, a->rows * sizeof *a->t_s) != 0)
        fail_msg("%s %s: t_s differs", id, what);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        if (memcmp(a->signal[s], b->signal[s], a->rows * sizeof(double)) != 0)
            fail_msg("%s %s: %s differs", id, what, gd_signal_name((gd_signal)s));
}

static void same_case(const gdr_case_results *a, const gdr_case_results *b)
{
    const char *id = a->info.id;
    assert_string_equal(a->info.id, b->info.id);
    same_response(&a->response, &b->response, "response", id);
    same_response(&a->response_head, &b->response_head, "response_head", id);
    assert_int_equal(a->response_rows, b->response_rows);
    assert_int_equal(a->response_steady_begin, b->response_steady_begin);
    assert_int_equal(a->response_first, b->response_first);
    assert_int_equal(a->head_first, b->head_first);
    assert_int_equal(a->delta_periods, b->delta_periods);
    assert_true(a->delta_periods > 10);
    assert_memory_equal(a->delta_envelope, b->delta_envelope,
                        3 * a->delta_periods * sizeof(double));
    assert_int_equal(a->spectrum_bins, b->spectrum_bins);
    assert_true(a->spectrum_bins > 1);
    const size_t n = a->spectrum_bins;
    assert_memory_equal(a->spectrum_frequency_Hz, b->spectrum_frequency_Hz, n * sizeof(double));
    assert_memory_equal(a->spectrum_order, b->spectrum_order, n * sizeof(double));
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        assert_memory_equal(a->spectrum[s], b->spectrum[s], n * sizeof(double));
}

static void test_memory_gaps_fall_back(void **state)
{
    (void)state;
    char dir[600], plain[600];
    snprintf(dir, sizeof dir, "%s/b", work);
    snprintf(plain, sizeof plain, "%s/plain", work);
    gdr_results_memory *mem = gdr_results_memory_new();
    assert_non_null(mem);
    gdr_results_memory_observer(mem, &gap_inner);
    const gd_study_observer gap = {.user = NULL, .begin = gap_begin, .row = gap_row,
                                   .spectrum = gap_spectrum, .end = gap_end,
                                   .twin = gap_twin};
    run_study(dir, &gap, 1, 1);
    /* helix-10, helix-25, torque-100 (the twin) whole; torque-300 without
     * its spectrum; helix-18 incomplete; torque-200 not told */
    assert_int_equal(gdr_results_memory_cases(mem), 3);

    /* the observer changes no byte of the files */
    run_study(plain, NULL, 1, 1);
    for (int i = 0; i < 6; i++) {
        char a[900], b[900];
        snprintf(a, sizeof a, "%s/%s/response.csv", dir, ids[i]);
        snprintf(b, sizeof b, "%s/%s/response.csv", plain, ids[i]);
        gd_test_assert_same_file(a, b);
        snprintf(a, sizeof a, "%s/%s/spectrum.csv", dir, ids[i]);
        snprintf(b, sizeof b, "%s/%s/spectrum.csv", plain, ids[i]);
        gd_test_assert_same_file(a, b);
    }

    gdr_results disk = {0}, got = {0}, none = {0};
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gdr_results_load(dir, &disk, &err), GD_OK);
    assert_int_equal(gdr_results_load_memory(dir, mem, &got, &err), GD_OK);
    assert_int_equal(got.count, 6);
    static const bool resp_mem[6] = {true, false, true, true, false, true};
    static const bool spec_mem[6] = {true, false, true, true, false, false};
    for (size_t i = 0; i < 6; i++) {
        assert_string_equal(got.cases[i].info.id, ids[i]);
        if (got.cases[i].response_from_memory != resp_mem[i] ||
            got.cases[i].spectrum_from_memory != spec_mem[i])
            fail_msg("%s: response from %s, spectrum from %s", ids[i],
                     got.cases[i].response_from_memory ? "memory" : "the file",
                     got.cases[i].spectrum_from_memory ? "memory" : "the file");
        assert_false(disk.cases[i].response_from_memory);
        assert_false(disk.cases[i].spectrum_from_memory);
        same_case(&got.cases[i], &disk.cases[i]);
    }
    /* a store the study never told anything: every case from its files */
    gdr_results_memory *empty = gdr_results_memory_new();
    assert_non_null(empty);
    assert_int_equal(gdr_results_load_memory(dir, empty, &none, &err), GD_OK);
    for (size_t i = 0; i < 6; i++) {
        assert_false(none.cases[i].response_from_memory);
        assert_false(none.cases[i].spectrum_from_memory);
        same_case(&none.cases[i], &disk.cases[i]);
    }
    gdr_results_memory_free(empty);
    gdr_results_fini(&disk);
    gdr_results_fini(&got);
    gdr_results_fini(&none);
    gdr_results_memory_free(mem);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memory_same_bytes_without_csvs),
        cmocka_unit_test(test_memory_gaps_fall_back),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
