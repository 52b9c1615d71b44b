/* gd_cli_report.c — `geardyn report CASEFILE --out DIR` and
 * `geardyn report --from DIR`: the options, the progress lines and the
 * animation process around two library calls, gd_study_run (geardyn/
 * study.h: solve, analyse, audit and write the folder; bad input is one
 * line, exit 2, nothing written; a failed case is exit 1, the report still
 * written and naming it) and gdr_report_build (render/report: figures and
 * index.html from the folder's files alone). `--from DIR` is the second.
 *
 * The tooth-contact animation of one case (the helix study's middle case,
 * else the first) is rendered into DIR/animation/ by a child process forked
 * once the models are resolved and waited for just before the page is
 * written, so it runs beside the study and the figures on the second core.
 * A process rather than a thread: cairo numbers every surface from one
 * process-wide counter and writes that number into each SVG, so surfaces
 * drawn beside the figures in one process would make the SVGs differ from
 * run to run and from `--from`; it also keeps OSMesa's memory out of this
 * one. The child solves its case (gd_solve) and sends back its status and
 * time through a pipe. 24 frames at 640 x 480 take about 1.6 s beside the
 * 2 s of solves and figures of the paper's report, so the page waits for
 * none of it. `--from DIR` renders nothing: it shows DIR/animation/ when
 * frames.json is there.
 *
 * Progress goes to stderr, \r-updated, only when stderr is a terminal; the
 * final line gives the time split.
 */
#define _XOPEN_SOURCE 700 /* isatty, fileno */

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gd_cli.h"
#include "gd_clock.h"
#include "gdr_animation.h"
#include "gdr_report.h"
#include "geardyn/solve.h"
#include "geardyn/study.h"

enum { ANIM_FRAMES = 24, ANIM_WIDTH = 640, ANIM_HEIGHT = 480 };
#define ANIM_REL_DIR "animation"

typedef struct { gd_status st; double seconds; gd_error err; } anim_result;

typedef struct {
    const gd_model *m;
    size_t index;           /* the animated case */
    char dir[GD_PATH_MAX + 16];
    anim_result res;
    pid_t child;            /* > 0: rendering there; else rendered at the join */
    int fd;                 /* read end of its result pipe */
    bool case_failed, ok;
} anim_job;

static bool progress_on;

static void __attribute__((format(printf, 1, 2))) progress(const char *fmt, ...)
{
    if (!progress_on)
        return;
    va_list ap;
    va_start(ap, fmt);
    fputs("\r\033[K", stderr);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fflush(stderr);
}

static void progress_end(void)
{
    if (progress_on)
        fputs("\r\033[K", stderr);
}

static void anim_render(anim_job *job)
{
    double t0 = gd_clock_seconds();
    gd_error_init(&job->res.err);
    gd_response r = {0};
    gdr_animate_options ao;
    gdr_animate_options_default(&ao);
    ao.frames = ANIM_FRAMES, ao.width = ANIM_WIDTH, ao.height = ANIM_HEIGHT;
    job->res.st = gd_solve(job->m, &r, &job->res.err);
    if (job->res.st == GD_OK)
        job->res.st = gdr_animate_case(job->m, &r, &ao, job->dir, &job->res.err);
    gd_response_fini(&r);
    job->res.seconds = gd_clock_seconds() - t0;
}

/* The helix study's middle case, else the first; forked at once. */
static void anim_start(anim_job *job, const char *dir, const gd_model *models, size_t n)
{
    size_t count = 0, k = 0;
    job->index = 0;
    for (size_t i = 0; i < n; i++)
        count += strcmp(models[i].spec.study, "helix") == 0;
    for (size_t i = 0; i < n; i++)
        if (strcmp(models[i].spec.study, "helix") == 0 && k++ == count / 2) {
            job->index = i;
            break;
        }
    job->m = &models[job->index];
    job->child = job->fd = -1;
    job->case_failed = job->ok = false;
    snprintf(job->dir, sizeof job->dir, "%s/%s", dir, ANIM_REL_DIR);
    int fds[2];
    if (pipe(fds) != 0)
        return;
    fflush(NULL);   /* nothing buffered is written twice */
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        anim_render(job);
        _exit(write(fds[1], &job->res, sizeof job->res) == (ssize_t)sizeof job->res ? 0 : 1);
    }
    close(fds[1]);
    if (pid < 0)
        close(fds[0]);
    else
        job->child = pid, job->fd = fds[0];
}

/* Waits for the animation (or renders it now); whether it was written. */
static bool anim_join(void *user, double *seconds)
{
    anim_job *job = user;
    if (job->child > 0) {
        size_t got = 0;
        for (ssize_t k = 1; got < sizeof job->res && k > 0; got += k > 0 ? (size_t)k : 0)
            k = read(job->fd, (char *)&job->res + got, sizeof job->res - got);
        close(job->fd);
        int status = 0;
        waitpid(job->child, &status, 0);
        job->child = -1;
        if (got != sizeof job->res) {
            gd_error_init(&job->res.err);
            job->res.st = gd_error_set(&job->res.err, GD_ERR_IO, "the animation process "
                                       "ended without a result (wait status %d)", status);
        }
    } else {
        anim_render(job);
    }
    *seconds = job->res.seconds;
    job->ok = job->res.st == GD_OK;
    if (!job->ok)
        fprintf(stderr, "geardyn report: %s: animation not written: %s\n", job->m->spec.id,
                job->res.err.message);
    return job->ok;
}

static void on_study(const gd_study_event *ev, void *user)
{
    anim_job *job = user;
    switch (ev->kind) {
    case GD_STUDY_CASE_FAILED:
        job->case_failed = job->case_failed || ev->index == job->index;
        fprintf(stderr, "geardyn: %s: not written: %s\n", ev->case_id, ev->message);
        break;
    case GD_STUDY_AUDIT:
        progress("geardyn report: audit %zu/%zu %s", ev->index + 1, ev->count, ev->case_id);
        break;
    case GD_STUDY_SENSITIVITY:
        progress("geardyn report: sensitivity %s (%zu variations)", ev->case_id, ev->count);
        break;
    default:
        progress_end();
        if (ev->kind == GD_STUDY_FILE_FAILED)
            fprintf(stderr, "geardyn report: %s\n", ev->message);
        else
            fprintf(stderr, "geardyn report: %s: %s failed: %s\n", ev->case_id,
                    ev->kind == GD_STUDY_AUDIT_FAILED ? "audit" : "sensitivity", ev->message);
    }
}

static void on_stage(gdr_build_stage s, const char *dir, void *user)
{
    (void)user;
    if (s == GDR_BUILD_READING) progress("geardyn report: reading %s", dir);
    else if (s == GDR_BUILD_DRAWING) progress("geardyn report: drawing the figures");
    else if (s == GDR_BUILD_WAITING) progress("geardyn report: waiting for the animation");
    else progress("geardyn report: writing %s/index.html", dir);
}

/* Reads dir back, draws, writes the page; job NULL: --from. */
static bool build(const char *dir, anim_job *job, gdr_build_outcome *bo)
{
    gdr_build_options bopt = {ANIM_REL_DIR, job ? anim_join : NULL, on_stage, job};
    gd_error err;
    gd_error_init(&err);
    gd_status st = gdr_report_build(dir, &bopt, bo, &err);
    progress_end();
    if (st != GD_OK)
        fprintf(stderr, "geardyn report: report not written: %s\n", err.message);
    return st == GD_OK;
}

int gd_cli_report(int argc, char **argv)
{
    gd_cli_options opt;
    if (!gd_cli_parse(argc, argv, 2, "ofsqw", "report", &opt))
        return GD_EXIT_USAGE;
    progress_on = !opt.quiet && isatty(fileno(stderr));
    double t0 = gd_clock_seconds();
    gdr_build_outcome bo;
    if (opt.from_dir != NULL) {
        if (opt.casefile != NULL) {
            fprintf(stderr, "geardyn report: give a CASEFILE or --from DIR, not both\n");
            return GD_EXIT_USAGE;
        }
        bool ok = build(opt.from_dir, NULL, &bo);
        if (ok && !opt.quiet)
            fprintf(stderr, "geardyn report: wrote %s/index.html in %.2f s (reading %.2f s, "
                    "drawing %.2f s, writing %.2f s)\n", opt.from_dir,
                    gd_clock_seconds() - t0, bo.load_s, bo.draw_s, bo.report_s);
        /* as the run that wrote the folder: a failed case is exit 1 */
        size_t f = bo.failed_cases;
        if (ok && f > 0)
            fprintf(stderr, "geardyn report: %zu case%s of %s failed when it was written; the "
                    "report names %s\n", f, f == 1 ? "" : "s", opt.from_dir, f == 1 ? "it" : "them");
        return ok && f == 0 ? GD_EXIT_OK : GD_EXIT_FAILED;
    }
    /* Resolved here first for the case-file errors' wording (gd_cli_cases.c)
     * and for the animation; the study resolves them again (milliseconds). */
    gd_model *models = NULL;
    size_t n = 0;
    if (!gd_cli_load_models(&opt, &models, &n))
        return GD_EXIT_USAGE;
    const char *dir = opt.out_dir;
    anim_job anim;
    anim_start(&anim, dir, models, n);
    gd_study_options so;
    gd_study_options_default(&so);
    so.stride = opt.stride;
    so.window = opt.window;
    gd_study_outcome o;
    gd_error err;
    gd_error_init(&err);
    gd_status st = gd_study_run(opt.casefile, &so, dir, on_study, &anim, &o, &err);
    if (st != GD_OK) {
        double ignored;
        fprintf(stderr, st == GD_ERR_INPUT ? "%s\n" : "geardyn report: %s\n", err.message);
        if (anim.child > 0)
            anim_join(&anim, &ignored);
        gd_cli_models_free(models, n);
        return st == GD_ERR_INPUT ? GD_EXIT_USAGE : GD_EXIT_FAILED;
    }
    bool report_ok = build(dir, &anim, &bo);
    if (o.failed == n)
        fprintf(stderr, "geardyn report: every case (%zu) failed; the report names them\n", n);
    else if (o.failed > 0)
        fprintf(stderr, "geardyn report: %zu of %zu cases failed; the report shows the other "
                "%zu and names the failed\n", o.failed, n, n - o.failed);
    /* the animated case failing is the case's failure, already counted */
    bool side_ok = o.side_ok && (anim.ok || anim.case_failed);
    if (report_ok && !opt.quiet)
        fprintf(stderr, "geardyn report: wrote %s/index.html (%zu cases) in %.2f s: solve %.2f s, "
                "analysis %.2f s, audit %.2f s, sensitivity %.2f s, reading %.2f s, drawing %.2f s, "
                "writing %.2f s; animation %.2f s beside them (waited %.2f s)\n",
                dir, n, gd_clock_seconds() - t0, o.solve_s, o.analysis_s, o.audit_s,
                o.sensitivity_s, bo.load_s, bo.draw_s, o.write_s + bo.report_s,
                anim.res.seconds, bo.wait_s);
    gd_cli_models_free(models, n);
    return (o.failed == 0 && report_ok && side_ok) ? GD_EXIT_OK : GD_EXIT_FAILED;
}
