/* test_anim_encoder.c — the animation's encoder thread
 * (render/gears3d/gdr_animation.c, gdr_animate_options.encode_beside) on
 * the short paper case at 18 deg, 5 frames of 320 x 240:
 *   - with the PNGs and WebP frames encoded beside the rendering and one
 *     after the other on the calling thread, every file (frame_*.png,
 *     poa_*.png, contact.webp, frames.json) is the same bytes;
 *   - the frames are stored as RGB (opaque: gdr_png.c), 320 x 240;
 *   - a frame the encoder cannot write (frame_0003.png is a folder) fails
 *     the animation with GD_ERR_IO naming that file, and leaves no
 *     temporary file and no frames.json behind.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "paper_case.h"

#include "geardyn/model.h"
#include "geardyn/solve.h"
#include "gdr_animation.h"
#include "gdr_plot.h"

#define FRAMES 5

typedef struct {
    gd_model m;
    gd_response r;
    char dir[64];
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    gd_case_spec spec;
    paper_case_short(&spec);
    gd_error err = {0};
    if (f == NULL || gd_model_resolve(&spec, &f->m, &err) != GD_OK ||
        gd_solve(&f->m, &f->r, &err) != GD_OK) {
        fprintf(stderr, "setup: %s\n", err.message);
        free(f);
        return -1;
    }
    snprintf(f->dir, sizeof f->dir, "/tmp/gdr_test_anim_enc_XXXXXX");
    if (mkdtemp(f->dir) == NULL) {
        free(f);
        return -1;
    }
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    gd_test_remove_dir(f->dir);
    gd_response_fini(&f->r);
    gd_model_fini(&f->m);
    free(f);
    gdr_plot_release_caches();
    return 0;
}

static gd_status animate(fixture *f, const char *sub, bool beside, gd_error *err)
{
    gdr_animate_options opt;
    gdr_animate_options_default(&opt);
    assert_true(opt.encode_beside); /* the default */
    opt.frames = FRAMES;
    opt.width = 320;
    opt.height = 240;
    opt.encode_beside = beside;
    char out[256];
    snprintf(out, sizeof out, "%s/%s", f->dir, sub);
    return gdr_animate_case(&f->m, &f->r, &opt, out, err);
}

static size_t be32(const unsigned char *p)
{
    return (size_t)p[0] << 24 | (size_t)p[1] << 16 | (size_t)p[2] << 8 | (size_t)p[3];
}

static void test_same_bytes_beside_and_inline(void **state)
{
    fixture *f = *state;
    gd_error err = {0};
    assert_int_equal(animate(f, "beside", true, &err), GD_OK);
    assert_int_equal(animate(f, "inline", false, &err), GD_OK);
    char a[512], b[512], name[64];
    for (int i = 0; i < 2 * FRAMES + 2; i++) {
        if (i < FRAMES)
            snprintf(name, sizeof name, "frame_%04d.png", i);
        else if (i < 2 * FRAMES)
            snprintf(name, sizeof name, "poa_%04d.png", i - FRAMES);
        else
            snprintf(name, sizeof name, "%s", i == 2 * FRAMES ? "contact.webp" : "frames.json");
        snprintf(a, sizeof a, "%s/beside/%s", f->dir, name);
        snprintf(b, sizeof b, "%s/inline/%s", f->dir, name);
        gd_test_assert_same_file(a, b);
        if (i < 2 * FRAMES) {
            size_t n = 0;
            unsigned char *png = (unsigned char *)gd_test_read_file(a, &n);
            assert_non_null(png);
            assert_true(n > 33);
            assert_memory_equal(png + 12, "IHDR", 4);
            assert_int_equal(be32(png + 16), 320);
            assert_int_equal(be32(png + 20), 240);
            assert_int_equal(png[24], 8); /* bit depth */
            assert_int_equal(png[25], 2); /* colour type 2: RGB */
            free(png);
        }
    }
}

static void test_encoder_failure(void **state)
{
    fixture *f = *state;
    char blocked[512];
    snprintf(blocked, sizeof blocked, "%s/bad/frame_0003.png/x", f->dir);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", blocked);
    assert_int_equal(system(cmd), 0);
    gd_error err = {0};
    assert_int_equal(animate(f, "bad", true, &err), GD_ERR_IO);
    if (strstr(err.message, "bad/frame_0003.png") == NULL)
        fail_msg("the error does not name frame_0003.png: %s", err.message);
    char path[600];
    snprintf(path, sizeof path, "%s/bad/frames.json", f->dir);
    assert_int_equal(access(path, F_OK), -1);
    snprintf(path, sizeof path, "%s/bad", f->dir);
    DIR *d = opendir(path);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strstr(e->d_name, ".tmp") != NULL)
            fail_msg("temporary file left behind: %s", e->d_name);
    closedir(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_bytes_beside_and_inline),
        cmocka_unit_test(test_encoder_failure),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
