/* gd_cli_report.c — `geardyn report CASEFILE --out DIR` and
 * `geardyn report --from DIR`.
 *
 * From a case file: every case is resolved first (bad input: one line,
 * exit 2, nothing written); the case file is copied byte for byte to
 * DIR/case.ini; each case is solved, analysed and written
 * (gd_cli_solve_case; a failed case is reported, its message kept for
 * provenance.json, and the others go on, exit 1 at the end); each written case is audited (gd_audit_case) and each
 * study's middle case gets the one-at-a-time sensitivity of the case file's
 * [sensitivity] sections; audit.json, sensitivity.json and provenance.json
 * are written; then, as `--from DIR` alone does, the folder is read back
 * (gdr_results_load), every figure drawn (gdr_figures_draw_all) and the
 * report written (gdr_report_write) — also when a case failed: the report
 * then shows the written cases and names the failed one with its message.
 *
 * The tooth-contact animation of one case (the helix study's middle case,
 * else the first) is rendered into DIR/animation/ by a child process that
 * is forked once the models are resolved and waited for just before the
 * page is written, so it runs beside the solves, the audit and the figures
 * on the second core. A process rather than a thread: cairo numbers every
 * surface from one process-wide counter and writes that number into each
 * SVG ("surface1006"), so the animation's cairo surfaces drawn beside the
 * figures in the same process would make the SVGs differ from run to run
 * and from `--from`; a separate process also keeps OSMesa's memory out of
 * this one. The child solves its case again (gd_solve) and sends back its
 * status and time through a pipe. `--from DIR` renders nothing: it shows
 * DIR/animation/ when frames.json is there.
 *
 * Progress goes to stderr, \r-updated, only when stderr is a terminal; the
 * final line gives the time split. Deterministic output: the date and the
 * timings live only in provenance.json and in the report's volatile block.
 */
#define _XOPEN_SOURCE 700 /* realpath, gmtime_r, isatty, fileno */

#include <limits.h>
#include <sys/wait.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "gd_json.h"
#include "gd_clock.h"
#include "gd_atomic_file.h"
#include "gd_audit.h"
#include "gd_cli.h"
#include "gd_sensitivity.h"
#include "gd_sha256.h"
#include "geardyn/solve.h"
#include "geardyn/version.h"
#include "gdr_animation.h"
#include "gdr_figures.h"
#include "gdr_plot.h"
#include "gdr_report.h"
#include "gdr_results.h"

/* The time split of one report. */
typedef struct {
    double solve_s, analysis_s, write_s;    /* the cases (gd_cli_solve_case) */
    double audit_s, sensitivity_s;          /* the extra solves */
    double load_s, draw_s, report_s;
    double animation_s, animation_wait_s;   /* the animation process; waiting for it */
    double total_s;
} split;

/* The report's animation: sized to the 5 s budget of the whole paper
 * report. 24 frames over one mesh period at 640 x 480 take about
 * 1.5-1.7 s alone on this 2-core machine and run beside the 2.0-2.4 s of
 * solves, audit and figures, so the report waits for none of it (48 frames
 * at 800 x 600, the animate defaults, take 3.8 s: the page would wait
 * about 2 s for them). 24 frames move the contact lines by 1/24 of a base pitch each, small
 * enough to follow by stepping, and 640 px is about what each of the
 * player's two columns shows on a laptop screen. */
enum { ANIM_FRAMES = 24, ANIM_WIDTH = 640, ANIM_HEIGHT = 480 };
#define ANIM_REL_DIR "animation"

typedef struct {
    const gd_model *m;
    char dir[GD_PATH_MAX + 16];
    gd_status st;
    gd_error err;
    double seconds;
    pid_t child;    /* > 0: rendering there */
    int fd;         /* read end of its result pipe */
    bool pending;   /* not rendered yet (no child: render at the join) */
} anim_job;

/* What the child sends back. */
typedef struct {
    gd_status st;
    double seconds;
    gd_error err;
} anim_result;

static void anim_render(anim_job *job)
{
    double t0 = gd_clock_seconds();
    gd_error_init(&job->err);
    gd_response r = {0};
    gdr_animate_options ao;
    gdr_animate_options_default(&ao);
    ao.frames = ANIM_FRAMES;
    ao.width = ANIM_WIDTH;
    ao.height = ANIM_HEIGHT;
    job->st = gd_solve(job->m, &r, &job->err);
    if (job->st == GD_OK)
        job->st = gdr_animate_case(job->m, &r, &ao, job->dir, &job->err);
    gd_response_fini(&r);
    job->seconds = gd_clock_seconds() - t0;
}

/* The case the report animates: the middle case of the helix study, else
 * the first case. */
static size_t anim_case(const gd_model *models, size_t n)
{
    size_t count = 0;
    for (size_t i = 0; i < n; i++)
        count += strcmp(models[i].spec.study, "helix") == 0;
    for (size_t i = 0, k = 0; i < n; i++)
        if (strcmp(models[i].spec.study, "helix") == 0 && k++ == count / 2)
            return i;
    return 0;
}

static void anim_start(anim_job *job, const char *dir, const gd_model *m)
{
    job->m = m;
    job->st = GD_OK;
    job->child = -1;
    job->fd = -1;
    job->pending = true;
    snprintf(job->dir, sizeof job->dir, "%s/%s", dir, ANIM_REL_DIR);
    int fds[2];
    if (pipe(fds) != 0)
        return;   /* rendered at the join instead */
    fflush(NULL);   /* nothing buffered is written twice */
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        anim_render(job);
        anim_result res = {.st = job->st, .seconds = job->seconds, .err = job->err};
        ssize_t w = write(fds[1], &res, sizeof res);
        _exit(w == (ssize_t)sizeof res ? 0 : 1);
    }
    close(fds[1]);
    if (pid < 0) {
        close(fds[0]);
        return;
    }
    job->child = pid;
    job->fd = fds[0];
}

/* Waits for the animation (or renders it now, when no child could be
 * started); whether it was written (else says why). */
static bool anim_join(anim_job *job)
{
    if (!job->pending)
        return job->st == GD_OK;
    job->pending = false;
    if (job->child > 0) {
        anim_result res;
        size_t got = 0;
        while (got < sizeof res) {
            ssize_t k = read(job->fd, (char *)&res + got, sizeof res - got);
            if (k <= 0)
                break;
            got += (size_t)k;
        }
        close(job->fd);
        int status = 0;
        waitpid(job->child, &status, 0);
        if (got == sizeof res) {
            job->st = res.st;
            job->seconds = res.seconds;
            job->err = res.err;
        } else {
            gd_error_init(&job->err);
            job->st = gd_error_set(&job->err, GD_ERR_IO,
                                   "the animation process ended without a result (wait status %d)",
                                   status);
        }
    } else {
        anim_render(job);
    }
    if (job->st != GD_OK) {
        fprintf(stderr, "geardyn report: %s: animation not written: %s\n", job->m->spec.id,
                job->err.message);
        return false;
    }
    return true;
}

static bool progress_on;

static void progress(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

static void progress(const char *fmt, ...)
{
    if (!progress_on)
        return;
    char line[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\r\033[K%s", line);
    fflush(stderr);
}

static void progress_end(void)
{
    if (progress_on)
        fputs("\r\033[K", stderr);
}

static bool copy_file(const char *from, const char *to)
{
    FILE *f = fopen(from, "rb");
    if (f == NULL) {
        fprintf(stderr, "geardyn report: %s: cannot open\n", from);
        return false;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    bool ok = buf != NULL;
    while (ok) {
        if (n == cap) {
            char *p = realloc(buf, cap * 2);
            if (p == NULL) {
                ok = false;
                break;
            }
            buf = p;
            cap *= 2;
        }
        size_t k = fread(buf + n, 1, cap - n, f);
        n += k;
        if (k == 0)
            break;
    }
    ok = ok && !ferror(f);
    fclose(f);
    gd_error err;
    gd_error_init(&err);
    if (ok && gd_atomic_file_write_all(to, buf, n, &err) != GD_OK) {
        fprintf(stderr, "geardyn report: %s\n", err.message);
        ok = false;
    } else if (!ok) {
        fprintf(stderr, "geardyn report: %s: read failed\n", from);
    }
    free(buf);
    return ok;
}

static gd_status write_json(const char *dir, const char *name, cJSON *root, gd_error *err)
{
    char path[GD_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (root == NULL)
        return gd_error_set(err, GD_ERR_NOMEM, "%s: out of memory", path);
    return gd_json_write_file(path, root, err);
}

/* provenance.json (gdr_results.h documents it). */
static cJSON *provenance_json(const char *input, const gd_model *models, size_t n,
                              const gd_cli_case_timing *t, const bool *ok,
                              const gd_error *case_err, const double *audit_s,
                              const split *sp)
{
    cJSON *root = cJSON_CreateObject();
    char real[PATH_MAX];
    const char *path = realpath(input, real) ? real : input;
    char hex[GD_SHA256_HEX_SIZE] = "";
    gd_error err;
    gd_error_init(&err);
    cJSON_AddStringToObject(root, "geardyn_version", GD_VERSION);
    cJSON_AddStringToObject(root, "input_path", path);
    if (gd_sha256_file_hex(input, hex, &err) == GD_OK)
        cJSON_AddStringToObject(root, "input_sha256", hex);
    else
        cJSON_AddNullToObject(root, "input_sha256");
    char date[32];
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    cJSON_AddStringToObject(root, "date_utc", date);
    cJSON *cases = cJSON_AddArrayToObject(root, "cases");
    for (size_t i = 0; i < n; i++) {
        cJSON *c = cJSON_CreateObject();
        const gd_model *m = &models[i];
        cJSON_AddStringToObject(c, "id", m->spec.id);
        cJSON_AddBoolToObject(c, "written", ok[i]);
        if (!ok[i]) /* why: the report names it (gdr_results loads the case as failed) */
            cJSON_AddStringToObject(c, "error", case_err[i].message);
        cJSON *s = cJSON_AddObjectToObject(c, "solver");
        cJSON_AddStringToObject(s, "method", gd_solve_method_name(m->method));
        cJSON_AddNumberToObject(s, "steps_per_mesh_period", m->steps_per_mesh_period);
        cJSON_AddNumberToObject(s, "dt_s", m->dt_s);
        cJSON_AddNumberToObject(s, "t_end_s", m->t_end_s);
        cJSON_AddNumberToObject(s, "t_steady_s", m->t_steady_s);
        cJSON_AddNumberToObject(s, "output_stride", m->output_stride);
        if (m->method == GD_METHOD_ADAPTIVE) {
            cJSON_AddNumberToObject(s, "rtol", m->rtol);
            cJSON_AddNumberToObject(s, "atol", m->atol);
        }
        cJSON_AddNumberToObject(c, "steps", (double)t[i].steps);
        cJSON_AddNumberToObject(c, "rows", (double)t[i].rows);
        cJSON_AddNumberToObject(c, "solve_s", t[i].solve_s);
        cJSON_AddNumberToObject(c, "analysis_s", t[i].analysis_s);
        cJSON_AddNumberToObject(c, "write_s", t[i].write_s);
        cJSON_AddNumberToObject(c, "audit_s", audit_s[i]);
        cJSON_AddItemToArray(cases, c);
    }
    cJSON *tm_ = cJSON_AddObjectToObject(root, "timings");
    cJSON_AddNumberToObject(tm_, "solve_s", sp->solve_s);
    cJSON_AddNumberToObject(tm_, "analysis_s", sp->analysis_s);
    cJSON_AddNumberToObject(tm_, "write_s", sp->write_s);
    cJSON_AddNumberToObject(tm_, "audit_s", sp->audit_s);
    cJSON_AddNumberToObject(tm_, "sensitivity_s", sp->sensitivity_s);
    return root;
}

/* Audits every written case. Each is solved once more with velocities
 * stored, so the energy balance needs no further solve. */
static bool run_audit(const char *dir, const gd_model *models, size_t n, const bool *ok,
                      double *audit_s)
{
    gd_audit_result *res = calloc(n ? n : 1, sizeof *res);
    if (res == NULL)
        return false;
    size_t k = 0;
    bool all = true;
    for (size_t i = 0; i < n; i++) {
        audit_s[i] = 0.0;
        if (!ok[i])
            continue;
        progress("geardyn report: audit %zu/%zu %s", i + 1, n, models[i].spec.id);
        double t0 = gd_clock_seconds();
        gd_error err;
        gd_error_init(&err);
        gd_response r = {0};
        gd_solve_options so;
        gd_solve_options_default(&so);
        so.store_velocity = true;
        gd_status st = gd_solve_ex(&models[i], &so, &r, &err);
        if (st == GD_OK)
            st = gd_audit_case(&models[i], &r, &res[k], &err);
        gd_response_fini(&r);
        audit_s[i] = gd_clock_seconds() - t0;
        if (st != GD_OK) {
            progress_end();
            fprintf(stderr, "geardyn report: %s: audit failed: %s\n", models[i].spec.id, err.message);
            all = false;
            continue;
        }
        k++;
    }
    gd_error err;
    gd_error_init(&err);
    if (gd_audit_write_json(dir, res, k, &err) != GD_OK) {
        progress_end();
        fprintf(stderr, "geardyn report: %s\n", err.message);
        all = false;
    }
    free(res);
    return all;
}

/* Sensitivity of each study's middle case (the base case when the file
 * has no study). Nothing is written when the file has no [sensitivity]. */
static bool run_sensitivity(const char *dir, const char *casefile, const gd_model *models,
                            size_t n, const bool *ok)
{
    gd_case_list list = {0};
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(casefile, &list, &err) != GD_OK) {
        fprintf(stderr, "geardyn report: %s\n", err.message);
        return false;
    }
    if (list.n_sensitivity == 0) {
        gd_case_list_fini(&list);
        return true;
    }
    gd_sensitivity_result *res = calloc(n ? n : 1, sizeof *res);
    size_t k = 0;
    bool all = res != NULL;
    for (size_t i = 0; i < n && res; i++) {
        /* only the middle case of each study (the base case has study "") */
        const char *study = models[i].spec.study;
        size_t count = 0, pos = 0;
        for (size_t j = 0; j < n; j++) {
            if (strcmp(models[j].spec.study, study) != 0)
                continue;
            pos += j < i;
            count++;
        }
        if (pos != count / 2 || !ok[i])
            continue;
        progress("geardyn report: sensitivity %s (%zu variations)", models[i].spec.id,
                 list.n_sensitivity);
        gd_error_init(&err);
        if (gd_sensitivity_run_case(&list, models[i].spec.id, &res[k], &err) != GD_OK) {
            progress_end();
            fprintf(stderr, "geardyn report: %s: sensitivity failed: %s\n", models[i].spec.id,
                    err.message);
            all = false;
            continue;
        }
        k++;
    }
    gd_error_init(&err);
    if (res && gd_sensitivity_write_json(dir, res, k, &err) != GD_OK) {
        progress_end();
        fprintf(stderr, "geardyn report: %s\n", err.message);
        all = false;
    }
    for (size_t j = 0; j < k; j++)
        gd_sensitivity_result_fini(&res[j]);
    free(res);
    gd_case_list_fini(&list);
    return all;
}

/* Step 4: read the folder back, draw, write the report. job: the
 * animation being rendered (joined before the page is written), or NULL:
 * show DIR/animation/ if it holds frames.json. *anim_ok: whether the job's
 * animation was written. *failed_cases (if not NULL): how many cases the
 * folder records as failed. */
static bool build_report(const char *dir, split *sp, anim_job *job, bool *anim_ok,
                         size_t *failed_cases)
{
    gd_error err;
    gd_error_init(&err);
    gdr_results res = {0};
    gdr_figure_list figs = {0};
    progress("geardyn report: reading %s", dir);
    double t0 = gd_clock_seconds();
    gd_status st = gdr_results_load(dir, &res, &err);
    double t1 = gd_clock_seconds();
    sp->load_s = t1 - t0;
    if (failed_cases != NULL)
        *failed_cases = st == GD_OK ? res.failed_count : 0;
    char figdir[GD_PATH_MAX + 16];
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    if (st == GD_OK) {
        progress("geardyn report: drawing the figures");
        st = gdr_figures_draw_all(&res, figdir, &figs, &err);
    }
    double t2 = gd_clock_seconds();
    /* Drawing = the whole figure stage: building, rendering and writing
     * each figure as PNG, SVG, PDF and CSV (gdr_figures' own split puts
     * cairo's rendering in write_seconds, so it is not used here). */
    sp->draw_s = t2 - t1;
    bool have_anim = false;
    if (job != NULL) {
        progress("geardyn report: waiting for the animation");
        *anim_ok = anim_join(job);
        have_anim = *anim_ok;
        sp->animation_s = job->seconds;
    } else {
        char fj[GD_PATH_MAX + 64];
        snprintf(fj, sizeof fj, "%s/%s/frames.json", dir, ANIM_REL_DIR);
        have_anim = access(fj, R_OK) == 0;
    }
    double t3 = gd_clock_seconds();
    sp->animation_wait_s = t3 - t2;
    if (st == GD_OK) {
        progress("geardyn report: writing %s/index.html", dir);
        gdr_report_options ro;
        gdr_report_options_default(&ro);
        ro.draw_s = t2 - t1;
        ro.animation_rel_dir = have_anim ? ANIM_REL_DIR : NULL;
        ro.animation_s = job != NULL && have_anim ? job->seconds : -1.0;
        st = gdr_report_write(&res, &figs, &ro, &err);
    }
    sp->report_s = gd_clock_seconds() - t3;
    progress_end();
    if (st != GD_OK)
        fprintf(stderr, "geardyn report: report not written: %s\n", err.message);
    gdr_figure_list_fini(&figs);
    gdr_results_fini(&res);
    /* the font caches, once, so that a leak checker sees a clean heap */
    gdr_plot_release_caches();
    return st == GD_OK;
}

static void final_line(const char *dir, size_t ncases, const split *sp, bool from)
{
    if (from)
        fprintf(stderr,
                "geardyn report: wrote %s/index.html in %.2f s (reading %.2f s, drawing %.2f s, "
                "writing %.2f s)\n",
                dir, sp->total_s, sp->load_s, sp->draw_s, sp->report_s);
    else
        fprintf(stderr,
                "geardyn report: wrote %s/index.html (%zu cases) in %.2f s: solve %.2f s, "
                "analysis %.2f s, audit %.2f s, sensitivity %.2f s, reading %.2f s, drawing %.2f s, "
                "writing %.2f s; animation %.2f s beside them (waited %.2f s)\n",
                dir, ncases, sp->total_s, sp->solve_s, sp->analysis_s, sp->audit_s,
                sp->sensitivity_s, sp->load_s, sp->draw_s,
                sp->write_s + sp->report_s, sp->animation_s, sp->animation_wait_s);
}

/* Declared here and in geardyn.c because gd_cli.h belongs to another
 * module's owner; it should move there. */

int gd_cli_report(int argc, char **argv)
{
    gd_cli_options opt;
    if (!gd_cli_parse(argc, argv, 2, "ofsqw", "report", &opt))
        return GD_EXIT_USAGE;
    progress_on = !opt.quiet && isatty(fileno(stderr));
    split sp = {0};
    double t_start = gd_clock_seconds();
    if (opt.from_dir != NULL) {
        if (opt.casefile != NULL) {
            fprintf(stderr, "geardyn report: give a CASEFILE or --from DIR, not both\n");
            return GD_EXIT_USAGE;
        }
        size_t failed = 0;
        bool ok = build_report(opt.from_dir, &sp, NULL, NULL, &failed);
        sp.total_s = gd_clock_seconds() - t_start;
        if (ok && !opt.quiet)
            final_line(opt.from_dir, 0, &sp, true);
        /* as the run that wrote the folder: a failed case is exit 1 */
        if (ok && failed > 0)
            fprintf(stderr, "geardyn report: %zu case%s of %s failed when it was written; the "
                            "report names %s\n",
                    failed, failed == 1 ? "" : "s", opt.from_dir, failed == 1 ? "it" : "them");
        return ok && failed == 0 ? GD_EXIT_OK : GD_EXIT_FAILED;
    }

    gd_model *models = NULL;
    size_t n = 0;
    if (!gd_cli_load_models(&opt, &models, &n))
        return GD_EXIT_USAGE;
    const char *dir = opt.out_dir;
    gd_error err;
    gd_error_init(&err);
    char path[GD_PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/case.ini", dir);
    if (gd_atomic_file_mkdirs(dir, &err) != GD_OK) {
        fprintf(stderr, "geardyn report: %s\n", err.message);
        gd_cli_models_free(models, n);
        return GD_EXIT_FAILED;
    }
    if (!copy_file(opt.casefile, path)) {
        gd_cli_models_free(models, n);
        return GD_EXIT_FAILED;
    }

    gd_cli_case_timing *t = calloc(n, sizeof *t);
    bool *ok = calloc(n, sizeof *ok);
    double *audit_s = calloc(n, sizeof *audit_s);
    gd_error *case_err = calloc(n, sizeof *case_err);
    if (t == NULL || ok == NULL || audit_s == NULL || case_err == NULL) {
        fprintf(stderr, "geardyn report: out of memory\n");
        free(t);
        free(ok);
        free(audit_s);
        free(case_err);
        gd_cli_models_free(models, n);
        return GD_EXIT_FAILED;
    }
    /* The animation runs beside everything below (see the top of the file). */
    anim_job anim;
    anim_start(&anim, dir, &models[anim_case(models, n)]);
    bool anim_ok = false;

    size_t failed = 0;
    gd_spectrum *ws = NULL;
    for (size_t i = 0; i < n; i++) {
        /* No progress line while solving (0.1 s for the paper's six cases):
         * a failed case's message gets a line of its own. */
        ok[i] = gd_cli_solve_case(&opt, &models[i], &ws, &t[i], &case_err[i]);
        if (!ok[i])
            failed++;
        sp.solve_s += t[i].solve_s;
        sp.analysis_s += t[i].analysis_s;
        sp.write_s += t[i].write_s;
    }
    gd_spectrum_free(ws);

    double ta = gd_clock_seconds();
    bool side_ok = run_audit(dir, models, n, ok, audit_s);
    double tb = gd_clock_seconds();
    side_ok = run_sensitivity(dir, opt.casefile, models, n, ok) && side_ok;
    double tc = gd_clock_seconds();
    sp.audit_s = tb - ta;
    sp.sensitivity_s = tc - tb;

    cJSON *prov = provenance_json(opt.casefile, models, n, t, ok, case_err, audit_s, &sp);
    gd_error_init(&err);
    if (write_json(dir, "provenance.json", prov, &err) != GD_OK) {
        fprintf(stderr, "geardyn report: %s\n", err.message);
        side_ok = false;
    }
    cJSON_Delete(prov);

    /* A failed case does not stop the report; it is drawn from
     * the written cases and names the failed ones (exit 1 still). */
    bool report_ok = build_report(dir, &sp, &anim, &anim_ok, NULL);
    if (failed == n)
        fprintf(stderr, "geardyn report: every case (%zu) failed; the report names them\n", n);
    else if (failed > 0)
        fprintf(stderr, "geardyn report: %zu of %zu cases failed; the report shows the other "
                        "%zu and names the failed\n",
                failed, n, n - failed);
    /* the animated case failing is the case's failure, already counted */
    side_ok = side_ok && (anim_ok || !ok[anim_case(models, n)]);
    sp.total_s = gd_clock_seconds() - t_start;
    if (report_ok && !opt.quiet)
        final_line(dir, n, &sp, false);
    free(t);
    free(ok);
    free(audit_s);
    free(case_err);
    gd_cli_models_free(models, n);
    return (failed == 0 && report_ok && side_ok) ? GD_EXIT_OK : GD_EXIT_FAILED;
}
