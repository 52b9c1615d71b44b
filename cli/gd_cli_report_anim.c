/* gd_cli_report_anim.c — the report's tooth-contact animation, rendered
 * by a child process (gd_cli.h): the case gd_cli_anim_pick names (an id
 * given, else the helix study's middle case, else the first) solved again (streamed, holding only the rows drawn) and drawn into DIR/animation/
 * (gdr_animate_case), its status and time sent back through a pipe. It is
 * forked once the models are resolved and joined just before the page is
 * written, so it runs beside the study and the figures on the second core
 * (24 frames at 640 x 480: about 1.6 s, under the paper report's 2 s of
 * solves and figures; 48 at 800 x 600, the animate defaults, would make
 * the page wait). A process rather than a thread: it keeps OSMesa and
 * libLLVM (loaded after the fork) and their memory out of the report's
 * process. (The figures' SVGs no longer carry cairo's process-wide surface
 * number, which once made them depend on what else the process drew:
 * gdr_plot.c fixes their root id.)
 */
#define _XOPEN_SOURCE 700 /* fork, pipe */

#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gd_cli.h"
#include "gd_clock.h"
#include "gdr_gl_module.h"

enum { ANIM_FRAMES = 24, ANIM_WIDTH = 640, ANIM_HEIGHT = 480 };

static void anim_render(gd_cli_anim *job)
{
    double t0 = gd_clock_seconds();
    gd_error_init(&job->res.err);
    /* The renderer module is loaded here, in the child when there is one,
     * so the report's own process never maps OpenGL. */
    const gdr_gl_module *gl = gd_cli_gl(&job->res.err);
    if (gl == NULL) {
        job->res.st = job->res.err.status;
        job->res.seconds = gd_clock_seconds() - t0;
        return;
    }
    gdr_animate_options ao;
    gl->options_default(&ao);
    ao.frames = ANIM_FRAMES, ao.width = ANIM_WIDTH, ao.height = ANIM_HEIGHT;
    /* Streamed: only the rows the frames read are held (gdr_animation.h). */
    job->res.st = gl->animate_solve_case(job->m, &ao, job->dir, NULL, NULL, &job->res.err);
    job->res.seconds = gd_clock_seconds() - t0;
}

long gd_cli_anim_pick(const gd_model *models, size_t n, const char *case_id)
{
    if (case_id != NULL) {
        for (size_t i = 0; i < n; i++)
            if (strcmp(models[i].spec.id, case_id) == 0)
                return (long)i;
        return -1;
    }
    size_t count = 0, k = 0;
    for (size_t i = 0; i < n; i++)
        count += strcmp(models[i].spec.study, "helix") == 0;
    for (size_t i = 0; i < n; i++)
        if (strcmp(models[i].spec.study, "helix") == 0 && k++ == count / 2)
            return (long)i;
    return 0;
}

void gd_cli_print_ids(FILE *to, const gd_model *models, size_t n)
{
    for (size_t i = 0; i < n; i++)
        fprintf(to, "%s%s", i ? ", " : "", models[i].spec.id);
    fputc('\n', to);
}

/* Forks the rendering of models[index]. */
void gd_cli_anim_start(gd_cli_anim *job, const char *dir, const gd_model *models, size_t index)
{
    *job = (gd_cli_anim){.child = -1, .fd = -1};
    job->index = index;
    job->m = &models[job->index];
    snprintf(job->dir, sizeof job->dir, "%s/%s", dir, GD_CLI_ANIM_REL_DIR);
    int fds[2];
    if (pipe(fds) != 0)
        return;     /* rendered at the join instead */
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
bool gd_cli_anim_join(void *user, double *seconds)
{
    gd_cli_anim *job = user;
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
    if (!(job->ok = job->res.st == GD_OK))
        fprintf(stderr, "geardyn report: %s: animation not written: %s\n", job->m->spec.id,
                job->res.err.message);
    return job->ok;
}
