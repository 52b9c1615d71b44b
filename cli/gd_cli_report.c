/* gd_cli_report.c — `geardyn report CASEFILE --out DIR` and `--from DIR`:
 * options, progress lines and the animation process around gd_study_run
 * (geardyn/study.h: the results folder) and gdr_report_build (render/report:
 * figures and index.html from the folder's files; `--from` is that call
 * only). Without --from the cases' response.csv rows and spectrum.csv
 * columns reach the report in memory, told by the study as it writes
 * them (gdr_results_memory), and the other files are read. The animation
 * of the helix study's middle case (else the
 * first) is rendered into DIR/animation/ by a child process forked once the
 * models are resolved (gd_cli_report_anim.c) and joined just before the
 * page is written: it runs beside the study and the figures on the second
 * core. Progress goes to stderr, only when it is a terminal.
 *
 * `--from DIR` reads the folder's sweep, tolerance-study and rating files
 * first (gdr_folder_check.h): one that is not as written is bad input,
 * exit 2, before anything is drawn or written.
 *
 * After the page: --pdf prints it to DIR/report.pdf with headless Chromium
 * (found on PATH when the command starts: without it the command is
 * refused before anything is solved, exit 2), and --fail-on-review turns a
 * failed design-review verdict (DIR/review.csv) into exit status 3; without
 * it the verdicts do not change the exit status.
 */
#define _XOPEN_SOURCE 700 /* isatty, fileno */

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gd_case_size.h"
#include "gd_cli.h"
#include "gd_clock.h"
#include "gdr_report_module.h"
#include "geardyn/study.h"

static bool progress_on;

/* One \r-updated line (line NULL: cleared). */
static void progress(const char *what, const char *arg)
{
    if (progress_on) {
        fputs("\r\033[K", stderr);
        if (what != NULL)
            fprintf(stderr, "geardyn report: %s%s", what, arg ? arg : "");
        fflush(stderr);
    }
}

static void on_study(const gd_study_event *ev, void *user)
{
    gd_cli_anim *job = user;
    char line[GD_CASE_ID_MAX + 64];
    gd_study_event_kind k = ev->kind;
    if (k == GD_STUDY_AUDIT || k == GD_STUDY_SENSITIVITY) {
        if (k == GD_STUDY_AUDIT)
            snprintf(line, sizeof line, "audit %zu/%zu %s", ev->index + 1, ev->count, ev->case_id);
        else
            snprintf(line, sizeof line, "sensitivity %s (%zu variations)", ev->case_id, ev->count);
        progress(line, NULL);
        return;
    }
    job->case_failed = job->case_failed || (k == GD_STUDY_CASE_FAILED && ev->index == job->index);
    if (k != GD_STUDY_CASE_FAILED)
        progress(NULL, NULL);
    if (k == GD_STUDY_CASE_FAILED) /* no progress line while solving: its own line */
        fprintf(stderr, "geardyn: %s: not written: %s\n", ev->case_id, ev->message);
    else if (k == GD_STUDY_FILE_FAILED)
        fprintf(stderr, "geardyn report: %s\n", ev->message);
    else
        fprintf(stderr, "geardyn report: %s: %s failed: %s\n", ev->case_id,
                k == GD_STUDY_AUDIT_FAILED ? "audit" : "sensitivity", ev->message);
}

static void on_stage(gdr_build_stage s, const char *dir, void *user)
{
    (void)user;
    char line[GD_PATH_MAX + 16];
    snprintf(line, sizeof line, "%s/index.html", dir);
    progress(s == GDR_BUILD_READING ? "reading " : s == GDR_BUILD_DRAWING ? "drawing the figures"
             : s == GDR_BUILD_WAITING ? "waiting for the animation" : "writing ",
             s == GDR_BUILD_READING ? dir : s == GDR_BUILD_WRITING ? line : NULL);
}

/* The stage gdr_report_build reached: an error while still reading is the
 * folder's (bad input), a later one the writing's. */
static gdr_build_stage reached;

static void on_stage_track(gdr_build_stage s, const char *dir, void *user)
{
    reached = s;
    on_stage(s, dir, user);
}

/* What `--from` needs, said whenever a folder does not hold it: the files
 * gdr_results_load reads (render/figures/gdr_results.c). */
#define RESULTS_FOLDER_HOLDS                                                                \
    "a results folder is what 'geardyn report CASEFILE --out DIR' wrote: cases.json, "    \
    "provenance.json and per case ID/derived.json, params.json, response.csv, "           \
    "summary.json, spectrum.csv, modes.json"

/* Reads dir back, draws, writes the page; job NULL: --from, where a folder
 * that cannot be read back is bad input (*bad_input). mem: what the study
 * of this process handed over (the cases' rows and spectra), or NULL (all
 * from the files). */
/* The figures' choices of the command line (--spectrum-scale). */
static gdr_figure_options figure_opt;
/* The figures and the report, from the module loaded when the command
 * starts (gd_cli_report_module.c): the other commands map no cairo. */
static const gdr_report_module *rm;

static bool build(const char *dir, gd_cli_anim *job, gdr_results_memory *mem,
                  gdr_build_outcome *bo, bool *bad_input)
{
    gdr_build_options bopt = {GD_CLI_ANIM_REL_DIR, job ? gd_cli_anim_join : NULL,
                              on_stage_track, job, figure_opt, mem};
    gd_error err;
    gd_error_init(&err);
    reached = GDR_BUILD_READING;
    gd_status st = rm->report_build(dir, &bopt, bo, &err);
    progress(NULL, NULL);
    *bad_input = job == NULL && st != GD_OK && reached == GDR_BUILD_READING &&
                 st != GD_ERR_NOMEM;
    if (*bad_input)
        fprintf(stderr, "geardyn report: --from %s: not a results folder: %s; "
                RESULTS_FOLDER_HOLDS "\n", dir, err.message);
    else if (st != GD_OK)
        fprintf(stderr, "geardyn report: report not written: %s\n", err.message);
    return st == GD_OK;
}

/* The headless browser that prints the PDF: the first of these names on
 * PATH, into out[size]; false when none is there. */
static bool find_chromium(char *out, size_t size)
{
    static const char *const names[] = {"chromium", "chromium-browser", "google-chrome"};
    const char *path = getenv("PATH");
    if (path == NULL)
        return false;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        const char *p = path;
        while (*p != '\0') {
            const char *colon = strchr(p, ':');
            size_t len = colon ? (size_t)(colon - p) : strlen(p);
            if (len > 0) {
                snprintf(out, size, "%.*s/%s", (int)len, p, names[k]);
                if (access(out, X_OK) == 0)
                    return true;
            }
            p += len + (colon != NULL);
        }
    }
    return false;
}

/* DIR/index.html printed to DIR/report.pdf (A4, the page's print style)
 * through a temporary renamed into place: a failed print leaves no PDF. */
static bool write_pdf(const char *chromium, const char *dir)
{
    char abs_dir[PATH_MAX], url[PATH_MAX + 32], arg[PATH_MAX + 64], tmp[PATH_MAX + 32],
        pdf[PATH_MAX + 32];
    if (realpath(dir, abs_dir) == NULL) {
        fprintf(stderr, "geardyn report: --pdf: %s: %s\n", dir, strerror(errno));
        return false;
    }
    snprintf(url, sizeof url, "file://%s/index.html", abs_dir);
    snprintf(tmp, sizeof tmp, "%s/.report.pdf.tmp-%ld", abs_dir, (long)getpid());
    snprintf(pdf, sizeof pdf, "%s/report.pdf", abs_dir);
    snprintf(arg, sizeof arg, "--print-to-pdf=%s", tmp);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "geardyn report: --pdf: cannot start %s: %s\n", chromium, strerror(errno));
        return false;
    }
    if (pid == 0) {
        /* the browser's own chatter is not ours to print */
        int null = open("/dev/null", O_WRONLY);
        if (null >= 0) {
            dup2(null, STDOUT_FILENO);
            dup2(null, STDERR_FILENO);
        }
        execl(chromium, chromium, "--headless", "--no-sandbox", "--disable-gpu",
              "--no-pdf-header-footer", "--run-all-compositor-stages-before-draw",
              "--virtual-time-budget=10000", arg, url, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    struct stat sb;
    bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && stat(tmp, &sb) == 0 &&
              sb.st_size > 0 && rename(tmp, pdf) == 0;
    if (!ok) {
        unlink(tmp);
        fprintf(stderr, "geardyn report: --pdf: %s did not print %s/index.html (exit status %d)\n",
                chromium, dir, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    }
    return ok;
}

/* --jobs on the command line (its default is not a sentinel). */
static bool jobs_given(int argc, char **argv)
{
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--jobs") == 0)
            return true;
    return false;
}

static int after_page(const gd_cli_options *opt, const char *chromium, const char *dir,
                      const gdr_build_outcome *bo, int status)
{
    if (opt->pdf && !write_pdf(chromium, dir) && status == GD_EXIT_OK)
        status = GD_EXIT_FAILED;
    if (bo->review_failed > 0 && (!opt->quiet || opt->fail_on_review))
        fprintf(stderr, "geardyn report: design review: %zu case%s fail%s a [review] limit (%s/review.csv)\n",
                bo->review_failed, bo->review_failed == 1 ? "" : "s",
                bo->review_failed == 1 ? "s" : "", dir);
    if (opt->fail_on_review && bo->review_failed > 0 && status == GD_EXIT_OK)
        status = GD_EXIT_REVIEW;
    return status;
}

/* What a rejected part of a --from folder should have held. */
static const char *part_holds(gdr_folder_part part)
{
    switch (part) {
    case GDR_PART_SWEEP:
        return "a sweep folder is what a [sweep NAME] section wrote: sweep.csv, orders.csv, "
               "poincare.csv, summary.json, jumps.json (README, Output files)";
    case GDR_PART_SWEEP_RATING:
        return "a sweep's rating.csv is what [rating] wrote beside its sweep.csv, a row per "
               "point of sweep.csv (README, Output files)";
    case GDR_PART_MONTECARLO:
        return "a tolerance-study folder is what a [montecarlo NAME] section wrote: "
               "statistics.json and samples.csv, a row per sample (README, Output files)";
    case GDR_PART_CASE_RATING:
        return "a case's rating.json is what [rating] wrote (README, Output files)";
    default:
        return RESULTS_FOLDER_HOLDS;
    }
}

/* The sweep, tolerance-study and rating files of the folder, read before
 * anything is drawn or written (the figures would otherwise meet a bad one
 * halfway, exit 1, with the review written): bad input, exit 2. */
static bool parts_readable(const char *dir, int *rc)
{
    gd_error err;
    gd_error_init(&err);
    gdr_folder_part part;
    gd_status st = rm->folder_check_parts(dir, &part, &err);
    if (st == GD_OK)
        return true;
    if (st == GD_ERR_NOMEM) {
        fprintf(stderr, "geardyn report: report not written: %s\n", err.message);
        *rc = GD_EXIT_FAILED;
    } else {
        fprintf(stderr, "geardyn report: --from %s: not a results folder: %s; %s\n", dir,
                err.message, part_holds(part));
        *rc = GD_EXIT_USAGE;
    }
    return false;
}

static int report_from(const gd_cli_options *opt, const char *chromium, double t0)
{
    gdr_build_outcome bo = {0};
    struct stat sb;
    if (stat(opt->from_dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        fprintf(stderr, "geardyn report: --from %s: %s; " RESULTS_FOLDER_HOLDS "\n",
                opt->from_dir, errno == ENOENT ? "no such folder" : "not a folder");
        return GD_EXIT_USAGE;
    }
    int rc = GD_EXIT_OK;
    if (!parts_readable(opt->from_dir, &rc))
        return rc;
    bool bad_input = false;
    bool ok = build(opt->from_dir, NULL, NULL, &bo, &bad_input);
    if (bad_input)
        return GD_EXIT_USAGE;
    size_t f = bo.failed_cases;
    if (ok && !opt->quiet)
        fprintf(stderr, "geardyn report: wrote %s/index.html in %.2f s (reading %.2f s, drawing "
                "%.2f s, writing %.2f s)\n", opt->from_dir, gd_clock_seconds() - t0, bo.load_s,
                bo.draw_s, bo.report_s);
    if (ok && f > 0) /* as the run that wrote the folder: a failed case is exit 1 */
        fprintf(stderr, "geardyn report: %zu case%s of %s failed when it was written; the "
                "report names %s\n", f, f == 1 ? "" : "s", opt->from_dir, f == 1 ? "it" : "them");
    if (!ok)
        return GD_EXIT_FAILED;
    return after_page(opt, chromium, opt->from_dir, &bo, f == 0 ? GD_EXIT_OK : GD_EXIT_FAILED);
}

int gd_cli_report(int argc, char **argv)
{
    gd_cli_options opt;
    if (!gd_cli_parse(argc, argv, 2, "ofsqwmrjPRD", "report", &opt))
        return GD_EXIT_USAGE;
    gd_error load_err;
    gd_error_init(&load_err);
    if ((rm = gd_cli_report_module(&load_err)) == NULL) {
        fprintf(stderr, "geardyn report: %s\n", load_err.message);
        return GD_EXIT_FAILED;
    }
    if (opt.spectrum_scale != NULL && /* checked by gd_cli_parse: cannot fail */
        rm->spectrum_scale_parse(opt.spectrum_scale, &figure_opt.spectrum_scale, NULL) != GD_OK)
        return GD_EXIT_USAGE;
    char chromium[PATH_MAX] = "";
    if (opt.pdf && !find_chromium(chromium, sizeof chromium)) {
        fprintf(stderr, "geardyn report: --pdf needs headless Chromium: no chromium, "
                "chromium-browser or google-chrome on PATH (install chromium, or leave out --pdf)\n");
        return GD_EXIT_USAGE;
    }
    progress_on = !opt.quiet && isatty(fileno(stderr));
    double t0 = gd_clock_seconds();
    if (opt.from_dir != NULL && opt.casefile != NULL) {
        fprintf(stderr, "geardyn report: give a CASEFILE or --from DIR, not both\n");
        return GD_EXIT_USAGE;
    }
    if (opt.no_response) {
        fprintf(stderr, "geardyn report: --no-response: the report draws every case's time "
                "histories from its response.csv; geardyn run --no-response writes the "
                "summaries alone\n");
        return GD_EXIT_USAGE;
    }
    if (opt.from_dir != NULL) {
        /* Only the folder is read: the options of solving do not apply. */
        const char *given = opt.stride > 0 ? "--stride" : opt.window != GD_WINDOW_RECT ?
                            "--window" : opt.max_steps != GD_CASE_SIZE_MAX_STEPS ?
                            "--max-steps" : strcmp(opt.out_dir, "out") != 0 ? "--out" :
                            jobs_given(argc, argv) ? "--jobs" : NULL;
        if (given != NULL) {
            fprintf(stderr, "geardyn report: %s does not apply to --from (the report is "
                    "rewritten in the folder, its cases are not solved again)\n", given);
            return GD_EXIT_USAGE;
        }
        return report_from(&opt, chromium, t0);
    }
    /* Resolved here for the case-file errors' wording (gd_cli_cases.c) and
     * the animation; the study resolves them again (milliseconds). */
    /* The file itself for its sweeps (checked before anything is solved)
     * and [report] animate. */
    gd_case_list file;
    if (!gd_cli_sweeps_load(&opt, &file))
        return GD_EXIT_USAGE;
    gd_model *models = NULL;
    size_t n = 0;
    if (!gd_cli_load_models(&opt, &models, &n)) {
        gd_case_list_fini(&file);
        return GD_EXIT_USAGE;
    }
    const char *dir = opt.out_dir;
    gd_cli_anim anim;
    /* The animated case: [report] animate = ID (the reader checked that it
     * names a case), else the default of gd_cli_anim_pick. */
    long pick = gd_cli_anim_pick(models, n, file.report.animate[0] ? file.report.animate : NULL);
    if (pick < 0)
        pick = gd_cli_anim_pick(models, n, NULL);
    gd_cli_anim_start(&anim, dir, models, (size_t)pick);
    gd_study_options so = {.stride = opt.stride, .window = opt.window, .jobs = opt.jobs};
    /* The report draws each case's rows and spectrum from what the study
     * hands over as it writes them, not from parsing response.csv and
     * spectrum.csv again (README, Commands: report); without the store
     * (out of memory) every file is read. */
    gdr_results_memory *mem = rm->results_memory_new();
    gd_study_observer observer;
    if (mem != NULL) {
        rm->results_memory_observer(mem, &observer);
        so.observer = &observer;
    }
    gd_study_outcome o;
    gd_error err;
    gd_error_init(&err);
    gd_status st = gd_study_run(opt.casefile, &so, dir, on_study, &anim, &o, &err);
    /* The sweeps beside the cases, before the page that draws them. */
    const int sweep_rc = st == GD_OK ? gd_cli_sweeps_run(&opt, &file) : GD_EXIT_OK;
    /* The Monte Carlo sections after the sweeps (geardyn/montecarlo.h). */
    const int mc_rc = st == GD_OK ? gd_cli_montecarlo_run(&opt, &file) : GD_EXIT_OK;
    gd_case_list_fini(&file);
    gdr_build_outcome bo = {0};
    double ignored;
    if (st != GD_OK && anim.child > 0)
        gd_cli_anim_join(&anim, &ignored);
    if (st != GD_OK)
        fprintf(stderr, st == GD_ERR_INPUT ? "%s\n" : "geardyn report: %s\n", err.message);
    bool unused = false;
    bool report_ok = st == GD_OK && build(dir, &anim, mem, &bo, &unused);
    rm->results_memory_free(mem);
    if (st == GD_OK && o.failed == n)
        fprintf(stderr, "geardyn report: every case (%zu) failed; the report names them\n", n);
    else if (st == GD_OK && o.failed > 0)
        fprintf(stderr, "geardyn report: %zu of %zu cases failed; the report shows the other "
                "%zu and names the failed\n", o.failed, n, n - o.failed);
    if (report_ok && !opt.quiet)
        fprintf(stderr, "geardyn report: wrote %s/index.html (%zu case%s) in %.2f s: solve %.2f s, "
                "analysis %.2f s, audit %.2f s, sensitivity %.2f s, reading %.2f s, drawing %.2f s, "
                "writing %.2f s; animation %.2f s beside them (waited %.2f s)\n",
                dir, n, n == 1 ? "" : "s", gd_clock_seconds() - t0, o.solve_s, o.analysis_s, o.audit_s,
                o.sensitivity_s, bo.load_s, bo.draw_s, o.write_s + bo.report_s,
                anim.res.seconds, bo.wait_s);
    gd_cli_models_free(models, n);
    if (st != GD_OK)
        return st == GD_ERR_INPUT ? GD_EXIT_USAGE : GD_EXIT_FAILED;
    /* the animated case failing is the case's failure, already counted */
    bool side_ok = o.side_ok && (anim.ok || anim.case_failed);
    if (!report_ok)
        return GD_EXIT_FAILED;
    return after_page(&opt, chromium, dir, &bo,
                      (o.failed == 0 && side_ok && sweep_rc == GD_EXIT_OK && mc_rc == GD_EXIT_OK)
                          ? GD_EXIT_OK
                          : GD_EXIT_FAILED);
}
