/* gd_cli_options.c — the command line's options, parsed once for every
 * subcommand: each says which options apply to it, and a bad one is a
 * one-line error before anything runs.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_case_size.h"
#include "gd_cli.h"
#include "gd_parallel.h"

static bool parse_positive_int(const char *text, int *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || v < 1 || v > INT_MAX)
        return false;
    *out = (int)v;
    return true;
}

/* --max-steps: a whole number, written plainly or as 1e10. The top is the
 * resolver's own limit (gd_model_resolve refuses more steps outright). */
#define MAX_STEPS_TOP 1e11
static bool parse_max_steps(const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (errno != 0 || end == text || *end != '\0' || strpbrk(text, "xXnN") != NULL ||
        !(v >= 1.0 && v <= MAX_STEPS_TOP) || v != floor(v))
        return false;
    *out = v;
    return true;
}

/* The frame sizes `animate` can draw, checked here so that a bad --size is
 * refused before any case is solved or any folder made. The top is the 3D
 * frame's own limit (gdr_gl_alloc takes 4096 a side; llvmpipe itself would
 * go to 16384, its GL_MAX_RENDERBUFFER_SIZE and OSMESA_MAX_WIDTH; a
 * 4096x4096 frame renders in about 6 s and 1.4 GB). The bottom is where
 * the plane-of-action frame's text stops fitting: it scales its font with
 * min(W/800, H/600) down to an 8 px floor, reached at 480x360; at 400x300
 * the labels overlap and run off the frame. */
enum { SIZE_MIN_W = 480, SIZE_MIN_H = 360, SIZE_MAX = 4096 };

/* "WxH" with both whole numbers; the range is checked by the caller. */
static bool parse_size(const char *text, int *w, int *h)
{
    char buf[64];
    if (strlen(text) >= sizeof buf)
        return false;
    strcpy(buf, text);
    char *x = strchr(buf, 'x');
    if (x == NULL)
        return false;
    *x = '\0';
    return parse_positive_int(buf, w) && parse_positive_int(x + 1, h);
}

bool gd_cli_parse(int argc, char **argv, int first, const char *allowed,
                  const char *command, gd_cli_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->out_dir = "out";
    opt->window = GD_WINDOW_RECT;
    opt->max_steps = GD_CASE_SIZE_MAX_STEPS;
    opt->command = command;
    opt->jobs = gd_parallel_cores();
    for (int i = first; i < argc; i++) {
        const char *a = argv[i];
        const char *value = (i + 1 < argc) ? argv[i + 1] : NULL;
        char letter = 0;
        if (strcmp(a, "--out") == 0 || strcmp(a, "-o") == 0) letter = 'o';
        else if (strcmp(a, "--case") == 0) letter = 'c';
        else if (strcmp(a, "--stride") == 0) letter = 's';
        else if (strcmp(a, "--from") == 0) letter = 'f';
        else if (strcmp(a, "--frames") == 0) letter = 'F';
        else if (strcmp(a, "--size") == 0) letter = 'S';
        else if (strcmp(a, "--quiet") == 0) letter = 'q';
        else if (strcmp(a, "--window") == 0) letter = 'w';
        else if (strcmp(a, "--max-steps") == 0) letter = 'm';
        else if (strcmp(a, "--no-response") == 0) letter = 'r';
        else if (strcmp(a, "--jobs") == 0) letter = 'j';
        else if (strcmp(a, "--view") == 0) letter = 'V';
        else if (strcmp(a, "--spectrum-scale") == 0) letter = 'P';
        else if (strcmp(a, "--fail-on-review") == 0) letter = 'R';
        else if (strcmp(a, "--pdf") == 0) letter = 'D';
        else if (strcmp(a, "--shard") == 0) letter = 'Z';
        else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "geardyn %s: unknown option '%s' (see geardyn --help)\n", command, a);
            return false;
        } else {
            if (opt->casefile != NULL) {
                fprintf(stderr, "geardyn %s: one case file only, got '%s' and '%s'\n", command,
                        opt->casefile, a);
                return false;
            }
            opt->casefile = a;
            continue;
        }
        if (strchr(allowed, letter) == NULL) {
            fprintf(stderr, "geardyn %s: option '%s' does not apply here (see geardyn --help)\n",
                    command, a);
            return false;
        }
        if (letter == 'q' || letter == 'r' || letter == 'R' || letter == 'D') {
            opt->quiet = opt->quiet || letter == 'q';
            opt->no_response = opt->no_response || letter == 'r';
            opt->fail_on_review = opt->fail_on_review || letter == 'R';
            opt->pdf = opt->pdf || letter == 'D';
            continue;
        }
        if (value == NULL) {
            fprintf(stderr, "geardyn %s: option '%s' needs a value\n", command, a);
            return false;
        }
        i++;
        switch (letter) {
        case 'o': opt->out_dir = value; break;
        case 'c': opt->case_id = value; break;
        case 'f': opt->from_dir = value; break;
        case 'Z': opt->shard = value; break; /* K/N checked by gd_cli_run_shard */
        case 'V':
            if (strcmp(value, "pair") != 0 && strcmp(value, "mesh") != 0) {
                fprintf(stderr, "geardyn %s: --view %s: must be pair or mesh\n", command, value);
                return false;
            }
            opt->view = strcmp(value, "mesh") == 0;
            break;
        case 'P': /* the names of gdr_spectrum_scale_parse (render/figures) */
            if (strcmp(value, "linear") != 0 && strcmp(value, "db") != 0 &&
                strcmp(value, "log") != 0) {
                fprintf(stderr, "geardyn %s: --spectrum-scale %s: must be linear, db or log\n",
                        command, value);
                return false;
            }
            opt->spectrum_scale = value;
            break;
        case 'w':
            if (!gd_window_parse(value, &opt->window)) {
                fprintf(stderr, "geardyn %s: --window %s: must be rectangular, hann or flattop\n",
                        command, value);
                return false;
            }
            break;
        case 's':
            if (!parse_positive_int(value, &opt->stride)) {
                fprintf(stderr, "geardyn %s: --stride %s: must be a whole number >= 1\n",
                        command, value);
                return false;
            }
            break;
        case 'm':
            if (!parse_max_steps(value, &opt->max_steps)) {
                fprintf(stderr, "geardyn %s: --max-steps %s: must be a whole number in [1, %g] "
                        "(default %g)\n", command, value, MAX_STEPS_TOP, GD_CASE_SIZE_MAX_STEPS);
                return false;
            }
            break;
        case 'j':
            if (!parse_positive_int(value, &opt->jobs) || opt->jobs > GD_PARALLEL_MAX_JOBS) {
                fprintf(stderr, "geardyn %s: --jobs %s: must be a whole number in [1, %d] "
                        "(default: the online cores, here %d)\n", command, value,
                        GD_PARALLEL_MAX_JOBS, gd_parallel_cores());
                return false;
            }
            break;
        case 'F':
            if (!parse_positive_int(value, &opt->frames) || opt->frames > 10000) {
                fprintf(stderr, "geardyn %s: --frames %s: must be a whole number in [1, 10000]\n",
                        command, value);
                return false;
            }
            break;
        case 'S':
            if (!parse_size(value, &opt->width, &opt->height) || opt->width < SIZE_MIN_W ||
                opt->height < SIZE_MIN_H || opt->width > SIZE_MAX || opt->height > SIZE_MAX) {
                fprintf(stderr,
                        "geardyn %s: --size %s: must be WxH with W in [%d, %d] and H in "
                        "[%d, %d] pixels, e.g. 800x600\n", command, value, SIZE_MIN_W, SIZE_MAX,
                        SIZE_MIN_H, SIZE_MAX);
                return false;
            }
            break;
        default: break;
        }
    }
    if (opt->casefile == NULL && opt->from_dir == NULL) {
        fprintf(stderr, "geardyn %s: missing CASEFILE (see geardyn --help)\n", command);
        return false;
    }
    return true;
}
