/* gdr_bench_frames.c — figures for the lead, not a test: frames per second
 * of the 3D contact frame at 800x600 (anti-aliasing levels 1-3, the
 * default mesh density) for the paper's pair at 18 deg, with the CPU time
 * of a frame (every thread: on a loaded machine the steadier figure when
 * two builds are compared, interleaved), and the wall time of a 48-frame
 * animation of the paper's case (3D frames, plane-of-action frames, PNGs,
 * animated WebP, frames.json), split by stage, with its CPU time (every
 * thread of the process: llvmpipe's and the encoder's) and against the
 * target of 2.5 s wall, and the load average before and after (on a shared
 * machine the wall time is the machine's; the CPU time is the program's).
 *
 *     gdr_bench_frames [--quick] [OUT_DIR]    (default /tmp/gdr_bench_frames)
 *
 * --quick: the default level's frame line only (3 x 24 frames), for
 * comparing builds or settings in many interleaved runs.
 */
#define _DEFAULT_SOURCE 1 /* getloadavg */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "gd_clock.h"
#include "paper_case.h"

#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "gdr_animation.h"
#include "gdr_plot.h"

int main(int argc, char **argv);

/* The 48-frame 800x600 animation under 2.5 s wall (README, Speed). */
#define TARGET_ANIMATION_S 2.5

/* The 1-minute load average, or -1 when it cannot be read. */
static double load1(void)
{
    double l[1];
    return getloadavg(l, 1) == 1 ? l[0] : -1;
}

/* CPU time of the process (every thread: llvmpipe's too), s. */
static double cpu_seconds(void)
{
    struct timespec c;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c);
    return (double)c.tv_sec + 1e-9 * (double)c.tv_nsec;
}

/* The pose of response row `row`. */
static gdr_frame_state row_state(const gd_response *r, size_t row)
{
    gdr_frame_state st = {r->t_s[row],                 r->signal[GD_SIG_TH_P][row],
                          r->signal[GD_SIG_TH_G][row], r->signal[GD_SIG_DELTA][row],
                          r->signal[GD_SIG_K][row],    r->signal[GD_SIG_F_N][row]};
    return st;
}

int main(int argc, char **argv)
{
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const char *out = argc > 1 + quick ? argv[1 + quick] : "/tmp/gdr_bench_frames";
    gd_case_spec spec;
    paper_case_short(&spec);
    gd_model m;
    gd_response r;
    gd_error err = {0};
    double t0 = gd_clock_seconds();
    if (gd_model_resolve(&spec, &m, &err) != GD_OK || gd_solve(&m, &r, &err) != GD_OK) {
        fprintf(stderr, "gdr_bench_frames: %s\n", err.message);
        return 1;
    }
    printf("paper case 18 deg: resolve + solve of %.2f s in %.3f s (%zu rows)\n", m.t_end_s,
           gd_clock_seconds() - t0, r.rows);

    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    gdr_scene *s = NULL;
    uint8_t *rgba = malloc((size_t)opt.width * (size_t)opt.height * 4);
    if (!rgba) return 1;
    const int n = 24;
    for (int ss = quick ? 2 : 1; ss <= (quick ? 2 : 3); ss++) {
        gdr_animate_options o = opt;
        o.supersample = ss;
        t0 = gd_clock_seconds();
        if (gdr_scene_alloc(&m, &o, &s, &err) != GD_OK) {
            fprintf(stderr, "gdr_bench_frames: %s\n", err.message);
            return 1;
        }
        if (ss == 1)
            printf("scene: %zu triangles, set up in %.3f s\n", gdr_scene_triangles(s), gd_clock_seconds() - t0);
        double best = 1e30, best_cpu = 1e30;
        for (int rep = 0; rep < 3; rep++) {
            double a = gd_clock_seconds(), ca = cpu_seconds();
            for (int i = 0; i < n; i++) {
                size_t row = r.steady_begin + (size_t)i;
                gdr_frame_state st = row_state(&r, row);
                if (gdr_scene_render(s, &st, rgba, NULL, &err) != GD_OK) {
                    fprintf(stderr, "gdr_bench_frames: %s\n", err.message);
                    return 1;
                }
            }
            double dt = gd_clock_seconds() - a, dc = cpu_seconds() - ca;
            if (dt < best) best = dt;
            if (dc < best_cpu) best_cpu = dc;
        }
        printf("3D frame %dx%d, anti-aliasing level %d (%dx multisampling)%s: %.1f frames/s (%.1f ms a frame wall, "
               "%.1f ms CPU, best of 3 x %d)\n",
               o.width, o.height, ss, ss * ss > 4 ? 4 : ss * ss, ss == opt.supersample ? " (default)" : "", n / best,
               1e3 * best / n, 1e3 * best_cpu / n, n);
        if (ss < 3 && !quick) gdr_scene_free(s);
    }
    if (quick) {
        gdr_scene_free(s);
        free(rgba);
        goto done;
    }
    double a = gd_clock_seconds();
    for (int i = 0; i < n; i++) {
        size_t row = r.steady_begin + (size_t)i;
        gdr_frame_state st = row_state(&r, row);
        if (gdr_scene_render_poa(s, &st, rgba, &err) != GD_OK) {
            fprintf(stderr, "gdr_bench_frames: %s\n", err.message);
            return 1;
        }
    }
    printf("plane-of-action frame: %.1f frames/s\n", n / (gd_clock_seconds() - a));
    gdr_scene_free(s);
    free(rgba);

    gdr_animate_stats stats;
    double load_before = load1();
    double c0 = cpu_seconds();
    gd_status ast = gdr_animate_case_stats(&m, &r, &opt, out, &stats, &err);
    double cpu = cpu_seconds() - c0;
    if (ast != GD_OK) {
        fprintf(stderr, "gdr_bench_frames: %s\n", err.message);
        return 1;
    }
    printf("48-frame animation into %s: %.2f s wall (setup %.2f, 3D %.2f, plane of action %.2f, "
           "PNG %.2f, WebP %.2f)\n", out, stats.total_s, stats.setup_s, stats.render_s,
           stats.poa_s, stats.png_s, stats.webp_s);
    printf("48-frame animation: %zu triangles, %.2f s wall, %.2f s CPU (target < %.1f s wall: %s; "
           "load average %.2f before, %.2f after, on %ld cores)\n",
           stats.triangles, stats.total_s, cpu, TARGET_ANIMATION_S,
           stats.total_s < TARGET_ANIMATION_S ? "met" : "MISSED", load_before, load1(),
           sysconf(_SC_NPROCESSORS_ONLN));
done:
    gd_response_fini(&r);
    gd_model_fini(&m);
    gdr_plot_release_caches(); /* fontconfig's caches: clean exit under LeakSanitizer */
    return 0;
}
