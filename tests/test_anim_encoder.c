/* test_anim_encoder.c — the animation's encoder thread
 * (render/gears3d/gdr_animation.c, gdr_animate_options.encode_beside) on
 * the short paper case at 18 deg, 5 frames of 320 x 240:
 *   - with the PNGs and WebP frames encoded beside the rendering and one
 *     after the other on the calling thread, every file (frame_*.png,
 *     poa_*.png, contact.webp, frames.json) is the same bytes;
 *   - the frames are stored as RGB (opaque: gdr_png.c), 320 x 240;
 *   - contact.webp is, chunk by chunk (the WebP container specification:
 *     RIFF, VP8X, ANIM, ANMF), an animation of 320 x 240 on white looping
 *     forever, of the 5 frames in order, each a whole-canvas lossy key
 *     frame ("VP8 ", no ALPH) shown 62 ms with no blending; each decodes
 *     to over 35 dB PSNR against its frame_*.png (measured 38.6-38.8 at
 *     quality 80) and under 30 dB against the frame two after it (23-25:
 *     the bound tells frames apart); a second run gives the same bytes;
 *   - a frame the encoder cannot write (frame_0003.png is a folder) fails
 *     the animation with GD_ERR_IO naming that file, and leaves no
 *     temporary file and no frames.json behind.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include "gd_test.h"

#include <dirent.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <webp/decode.h>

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

static size_t le(const unsigned char *p, int bytes)
{
    size_t v = 0;
    for (int i = bytes - 1; i >= 0; i--) v = v << 8 | p[i];
    return v;
}

/* PSNR (dB) of RGB over all pixels of two w x h RGBA images. */
static double psnr(const uint8_t *a, const uint8_t *b, int w, int h)
{
    double se = 0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
        for (int c = 0; c < 3; c++) {
            double d = (double)a[4 * i + (size_t)c] - b[4 * i + (size_t)c];
            se += d * d;
        }
    return 10 * log10(255.0 * 255.0 / (se / (3.0 * w * h)));
}

static uint8_t *read_png_rgba(const char *path)
{
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    assert_true(png_image_begin_read_from_file(&im, path));
    assert_int_equal(im.width, 320);
    assert_int_equal(im.height, 240);
    im.format = PNG_FORMAT_RGBA;
    uint8_t *px = malloc(PNG_IMAGE_SIZE(im));
    assert_non_null(px);
    assert_true(png_image_finish_read(&im, NULL, px, 0, NULL));
    return px;
}

static void test_webp_frames(void **state)
{
    fixture *f = *state;
    gd_error err = {0};
    assert_int_equal(animate(f, "webp1", true, &err), GD_OK);
    assert_int_equal(animate(f, "webp2", true, &err), GD_OK);
    char a[512], b[512];
    snprintf(a, sizeof a, "%s/webp1/contact.webp", f->dir);
    snprintf(b, sizeof b, "%s/webp2/contact.webp", f->dir);
    gd_test_assert_same_file(a, b);
    size_t n = 0;
    unsigned char *w = (unsigned char *)gd_test_read_file(a, &n);
    assert_non_null(w);
    assert_true(n > 12 + 18 + 14);
    assert_memory_equal(w, "RIFF", 4);
    assert_int_equal(le(w + 4, 4), n - 8);
    assert_memory_equal(w + 8, "WEBP", 4);
    size_t at = 12;
    assert_memory_equal(w + at, "VP8X", 4);
    assert_int_equal(le(w + at + 4, 4), 10);
    assert_int_equal(w[at + 8], 0x02); /* the animation flag only: no alpha */
    assert_int_equal(le(w + at + 12, 3), 319);
    assert_int_equal(le(w + at + 15, 3), 239);
    at += 18;
    assert_memory_equal(w + at, "ANIM", 4);
    assert_int_equal(le(w + at + 4, 4), 6);
    assert_int_equal(le(w + at + 8, 4), 0xffffffffu); /* white */
    assert_int_equal(le(w + at + 12, 2), 0);          /* loop forever */
    at += 14;
    double own[FRAMES], other[FRAMES];
    for (int i = 0; i < FRAMES; i++) {
        assert_true(at + 24 + 8 <= n);
        assert_memory_equal(w + at, "ANMF", 4);
        size_t len = le(w + at + 4, 4);
        assert_true(at + 8 + len <= n);
        const unsigned char *h = w + at + 8;
        assert_int_equal(le(h, 3), 0);        /* x / 2 */
        assert_int_equal(le(h + 3, 3), 0);    /* y / 2 */
        assert_int_equal(le(h + 6, 3), 319);  /* width - 1 */
        assert_int_equal(le(h + 9, 3), 239);  /* height - 1 */
        assert_int_equal(le(h + 12, 3), 62);  /* 1000 / 16 fps, ms */
        assert_int_equal(h[15], 0x02);        /* no blending, not disposed */
        assert_memory_equal(h + 16, "VP8 ", 4);
        assert_int_equal(16 + 8 + le(h + 20, 4) + (le(h + 20, 4) & 1), len);
        int dw = 0, dh = 0;
        uint8_t *px = WebPDecodeRGBA(h + 16, len - 16, &dw, &dh);
        assert_non_null(px);
        assert_int_equal(dw, 320);
        assert_int_equal(dh, 240);
        char p[600];
        snprintf(p, sizeof p, "%s/webp1/frame_%04d.png", f->dir, i);
        uint8_t *ref = read_png_rgba(p);
        snprintf(p, sizeof p, "%s/webp1/frame_%04d.png", f->dir, (i + 2) % FRAMES);
        uint8_t *ref2 = read_png_rgba(p);
        own[i] = psnr(px, ref, 320, 240);
        other[i] = psnr(px, ref2, 320, 240);
        print_message("frame %d: PSNR %.2f dB against its PNG, %.2f dB against frame %d's\n", i,
                      own[i], other[i], (i + 2) % FRAMES);
        free(ref);
        free(ref2);
        WebPFree(px);
        at += 8 + len + (len & 1);
    }
    assert_int_equal(at, n);
    for (int i = 0; i < FRAMES; i++) {
        assert_true(own[i] > 35.0);   /* measured 38.6-38.8 dB */
        assert_true(other[i] < 30.0); /* measured 23.2-24.8 dB */
    }
    free(w);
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
        cmocka_unit_test(test_webp_frames),
        cmocka_unit_test(test_encoder_failure),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
