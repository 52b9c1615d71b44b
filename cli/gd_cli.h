/* gd_cli.h — the command-line program's own pieces (not part of the solver
 * library): option parsing shared by the subcommands, and the subcommands.
 *
 * Exit status: 0 all cases done; 1 a case failed while solving or writing
 * (a study goes on with its other cases); 2 bad input or usage, and then
 * nothing has been written.
 */
#ifndef GD_CLI_H
#define GD_CLI_H

#include <stdbool.h>
#include <stdio.h>
#include <sys/types.h>

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "gd_pipeline.h"
#include "geardyn/spectrum.h"

enum { GD_EXIT_OK = 0, GD_EXIT_FAILED = 1, GD_EXIT_USAGE = 2, GD_EXIT_REVIEW = 3 };

typedef struct {
    const char *casefile;   /* positional */
    const char *out_dir;    /* --out, default "out" */
    const char *case_id;    /* --case, NULL = all (animate: the first) */
    const char *from_dir;   /* --from (report) */
    int stride;             /* --stride, 0 = from the case file */
    int frames;             /* --frames (animate) */
    int width, height;      /* --size WxH (animate) */
    int view;               /* --view (animate): 0 pair (default), 1 mesh */
    bool quiet;             /* --quiet */
    gd_window window;       /* --window (spectra), default rectangular */
    double max_steps;       /* --max-steps, default GD_CASE_SIZE_MAX_STEPS */
    bool no_response;       /* --no-response: solver.write_response = false */
    int jobs;               /* --jobs: cases solved at once, default the online cores */
    const char *spectrum_scale; /* --spectrum-scale (report): linear, db, log; NULL: linear */
    bool fail_on_review;    /* --fail-on-review (report): a failed review verdict is exit 3 */
    bool pdf;               /* --pdf (report): also DIR/report.pdf by headless Chromium */
    const char *shard;      /* --shard (run): "K/N" or "slurm", NULL: the whole file */
    const char *command;    /* "run", "report" ...: what the checks count */
} gd_cli_options;

typedef gd_pipeline_timing gd_cli_case_timing;



/* Parses argv[first..] into opt. Known options per subcommand are given as
 * a string of letters: o(ut) c(ase) s(tride) f(rom) F(rames) S(ize) q(uiet)
 * w(indow) m(ax-steps) r (--no-response) j(obs) V(iew) P (--spectrum-scale)
 * R (--fail-on-review) D (--pdf) Z (--shard).
 * Prints a one-line error and returns false on a bad option. */
bool gd_cli_parse(int argc, char **argv, int first, const char *allowed,
                  const char *command, gd_cli_options *opt);

/* Loads the case file and resolves the selected cases' models, then checks
 * what they will cost (gd_case_size.h: the steps against --max-steps, the
 * memory, and for run and report the output against the free space of
 * --out), all before anything is written; a run whose output is over 1 GB
 * says so. On failure prints the one-line error and returns false. On success models[0..*count) are owned by the caller
 * (gd_cli_models_free). */
bool gd_cli_load_models(const gd_cli_options *opt, gd_model **models, size_t *count);
void gd_cli_models_free(gd_model *models, size_t count);

/* GD_BATCH_LANES as the study reads it (gd_study_options_default) into
 * *lanes (0 when unset: the default width); prints "geardyn run:
 * GD_BATCH_LANES=...: not 0, 1, 2, 4 or 8" and returns false for another
 * value. */
bool gd_cli_batch_lanes(int *lanes);

/* The free bytes of --out's filesystem (gd_case_size_free_bytes) and the
 * folder they were read at; false after one line on stderr. */
bool gd_cli_free_space(const gd_cli_options *opt, double *free_bytes, char *where,
                       size_t where_size);

/* A solved case's lines, printed after its group in case order (--jobs):
 * the one-line error naming the case, or the note about a replaced folder
 * that was kept. */
void gd_cli_print_case_outcome(const gd_model *m, gd_status st,
                               const gd_cli_case_timing *timing, const gd_error *err);

/* The report's animation (gd_cli_report_anim.c): rendered into
 * DIR/GD_CLI_ANIM_REL_DIR by a child process that gd_cli_anim_start forks
 * (or, when it cannot, at the join); gd_cli_anim_join waits for it, sets
 * *seconds to the time it took and says (printing why not) whether it was
 * written. models must live until the join. */
#define GD_CLI_ANIM_REL_DIR "animation"
typedef struct {
    const gd_model *m;
    size_t index;                /* the animated case */
    char dir[GD_PATH_MAX + 16];
    struct { gd_status st; double seconds; gd_error err; } res; /* through the pipe */
    pid_t child;                 /* > 0: rendering there; else rendered at the join */
    int fd;                      /* read end of its result pipe */
    bool case_failed, ok;        /* the animated case failed; the animation was written */
} gd_cli_anim;
/* The animated case among models[0..n): the one whose id is case_id (the
 * report's [report] animate = ID), or when case_id is NULL the helix
 * study's middle case, else the first; -1 when case_id is not one of them
 * (the caller's one-line error then lists the ids: gd_cli_print_ids). */
long gd_cli_anim_pick(const gd_model *models, size_t n, const char *case_id);
void gd_cli_print_ids(FILE *to, const gd_model *models, size_t n);
/* Forks the rendering of models[index] into DIR/GD_CLI_ANIM_REL_DIR. */
void gd_cli_anim_start(gd_cli_anim *job, const char *dir, const gd_model *models, size_t index);
bool gd_cli_anim_join(void *job, double *seconds);

/* The 3D renderer module (render/gears3d/gdr_gl_module.h), loaded by the
 * first call (gd_cli_gl.c); NULL with err set when it cannot be. */
typedef struct gdr_gl_module gdr_gl_module;
const gdr_gl_module *gd_cli_gl(gd_error *err);
/* The module's font caches released, when it was loaded. */
void gd_cli_gl_release_caches(void);
/* The figures-and-report module (render/report/gdr_report_module.h),
 * loaded by the first call (gd_cli_report_module.c); NULL with err set
 * when it cannot be. */
typedef struct gdr_report_module gdr_report_module;
const gdr_report_module *gd_cli_report_module(gd_error *err);
/* A renderer module's entry symbol (gd_cli_module.c): the file looked for
 * beside the program, at install_rel from it, then at build_path; NULL
 * with err naming `what` and where it looked. *handle: the dlopen handle. */
void *gd_cli_module_entry(const char *what, const char *file, const char *install_rel,
                          const char *build_path, const char *entry, void **handle,
                          gd_error *err);

int gd_cli_run(int argc, char **argv);

/* gd_cli_shard.c. `geardyn run CASEFILE --shard K/N|slurm` (opt parsed by
 * gd_cli_run): the shard's items into opt->out_dir with shard.json. */
int gd_cli_run_shard(const gd_cli_options *opt);
/* `geardyn merge DIR... --out DIR`. */
int gd_cli_merge(int argc, char **argv);
#ifdef GD_MPI
/* gd_cli_mpi.c (-DGD_MPI=ON). Whether this process was started by mpirun
 * (or another MPI launcher); then gd_cli_mpi_run runs the study's items
 * over the ranks and returns this rank's exit status. */
bool gd_cli_mpi_launched(void);
int gd_cli_mpi_run(const gd_cli_options *opt);
#endif

/* gd_cli_sweeps.c. The case file read into *out and its sweeps and Monte
 * Carlo sections checked (every point's model resolved, each section's
 * steps against --max-steps, their files together against the free space
 * of --out's filesystem: gd_sweep_size.h; none with --case): false after a
 * one-line error (exit status 2), *out then empty. */
bool gd_cli_sweeps_load(const gd_cli_options *opt, gd_case_list *out);
/* The sweeps of list into opt->out_dir (none with --case), with their
 * progress and closing lines: GD_EXIT_OK, or GD_EXIT_FAILED when one failed. */
int gd_cli_sweeps_run(const gd_cli_options *opt, const gd_case_list *list);

/* gd_cli_montecarlo.c. Every [montecarlo NAME] plan of list made (its base
 * case resolved; none with --case) and its steps checked against
 * --max-steps: false after a one-line error. *bytes gets what the
 * sections will write together, *largest the index of the largest
 * section (its bytes *largest_bytes), for the free-space check of
 * gd_cli_sweeps_load. */
bool gd_cli_montecarlo_check(const gd_cli_options *opt, const gd_case_list *list,
                             double *bytes, size_t *largest, double *largest_bytes);
/* The sections of list into opt->out_dir (none with --case), with their
 * progress and closing lines: GD_EXIT_OK, or GD_EXIT_FAILED when one failed. */
int gd_cli_montecarlo_run(const gd_cli_options *opt, const gd_case_list *list);
int gd_cli_report(int argc, char **argv);
int gd_cli_animate(int argc, char **argv);
int gd_cli_modes(int argc, char **argv);

#endif
