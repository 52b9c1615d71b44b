/* test_montecarlo.c — Monte Carlo tolerance studies (geardyn/montecarlo.h,
 * README "[montecarlo NAME]"):
 *   - the [montecarlo NAME] errors, word for word;
 *   - sampling: the first draws of a fixed seed bit for bit (and u against
 *     an independent SplitMix64 written here from its published form), a
 *     Latin hypercube's strata (each of N hit once per key), the mean and
 *     SD of 1e5 draws of each distribution;
 *   - a known answer: the pair reduced to its SDOF form (spur, constant k,
 *     backlash closed, the bodies held by their inertia; the numerics
 *     audit's model, gd_audit_sdof.c) under a harmonic TE at r = 0.9, the
 *     mesh damping ratio drawn uniform in [0.03, 0.10]: each sample's
 *     dynamic factor is 1 + k a r^2 sqrt(1 + (2 zeta r)^2) / sqrt((1 -
 *     r^2)^2 + (2 zeta r)^2) / F_s, and statistics.json's mean and
 *     quantiles hold the closed form's within their 95 % intervals;
 *   - statistics.json the same bytes from the rows and from the rows read
 *     back from samples.csv; samples.csv the same bytes from rows in
 *     reverse order; the folder the same bytes at jobs 1 and 2.
 * The cases are tests/data/bad_inputs/base.ini (40 lines) with sections
 * appended from line 41.
 */
#define _GNU_SOURCE /* mkdtemp */

#include "gd_test.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <sys/stat.h>

#include "geardyn/casefile.h"
#include "geardyn/model.h"
#include "geardyn/montecarlo.h"

#define PI 3.14159265358979323846

static char work[256];

static int setup(void **state)
{
    (void)state;
    snprintf(work, sizeof work, "/tmp/gd_test_montecarlo_XXXXXX");
    return mkdtemp(work) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    return gd_test_remove_dir(work);
}

/* work/name.ini = base.ini with `edit_old` replaced by `edit_new` (may be
 * NULL) and `extra` appended. */
static void write_case(const char *name, const char *edit_old, const char *edit_new,
                       const char *extra, char *path, size_t cap)
{
    gd_test_write_edited_case(GD_SOURCE_DIR "/tests/data/bad_inputs/base.ini", work, name,
                              edit_old, edit_new, extra, path, cap);
}

static void load(const char *path, gd_case_list *list)
{
    gd_error err;
    gd_error_init(&err);
    if (gd_casefile_load(path, list, &err) != GD_OK)
        fail_msg("%s", err.message);
}

static void expect_error(const char *extra, const char *message)
{
    char path[512];
    write_case("bad", NULL, NULL, extra, path, sizeof path);
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_ERR_INPUT);
    char want[1024];
    snprintf(want, sizeof want, "%s/bad.ini:%s", work, message);
    assert_string_equal(err.message, want);
    assert_int_equal(list.n_montecarlo, 0);
    assert_null(list.montecarlo);
}

#define MC "[montecarlo t]\nsamples = 10\n"

static void test_errors(void **state)
{
    (void)state;
    expect_error("[montecarlo]\n",
                 "41: [montecarlo] needs a name, as in [montecarlo tolerances]");
    expect_error("[montecarlo a/b]\n", "41: montecarlo name 'a/b': may contain only A-Z a-z 0-9 "
                                       ". _ - (it becomes a folder name)");
    expect_error(MC "damping.mesh_ratio = uniform 0.03 0.07\n[montecarlo t]\n",
                 "44: montecarlo 't' is defined twice (first at line 41)");
    expect_error(MC "runs = 4\n",
                 "43: unknown key 'runs' in [montecarlo t]; a Monte Carlo section takes "
                 "samples, seed, design, study, case, save_responses and section.key = "
                 "DISTRIBUTION PARAMETERS");
    expect_error(MC "samples = 20\n", "43: montecarlo 't': samples is set twice (first at line "
                                      "42)");
    expect_error("[montecarlo t]\nsamples = 0\n",
                 "42: montecarlo 't': samples = 0: must be an integer in [1, 100000000]");
    expect_error("[montecarlo t]\nsamples = 2.5\n",
                 "42: montecarlo 't': samples = 2.5: must be an integer in [1, 100000000]");
    expect_error(MC "seed = -1\n",
                 "43: montecarlo 't': seed = -1: must be an integer in [0, 9007199254740992]");
    expect_error(MC "seed = 9007199254740993\n",
                 "43: montecarlo 't': seed = 9007199254740993: must be an integer in [0, "
                 "9007199254740992]");
    expect_error(MC "design = sobol\n",
                 "43: montecarlo 't': design = sobol: must be random or latin_hypercube");
    expect_error(MC "save_responses = yes\n",
                 "43: montecarlo 't': save_responses = yes: must be true or false");
    expect_error(MC "damping.mesh_ration = uniform 0.03 0.07\n",
                 "43: montecarlo 't': damping.mesh_ration = uniform 0.03 0.07: unknown key; "
                 "draw a numeric case-file key as section.key (damping.mesh_ratio)");
    expect_error(MC "solver.method = uniform 1 2\n",
                 "43: montecarlo 't': solver.method = uniform 1 2: not a numeric key; a Monte "
                 "Carlo section draws real numbers");
    expect_error(MC "damping.mesh_ratio = beta 2 3\n",
                 "43: montecarlo 't': damping.mesh_ratio = beta 2 3: unknown distribution "
                 "'beta'; the distributions are normal MEAN SD, uniform LOW HIGH and "
                 "truncnormal MEAN SD LOW HIGH");
    expect_error(MC "damping.mesh_ratio = truncnormal 0.05 0.01 0.02\n",
                 "43: montecarlo 't': damping.mesh_ratio = truncnormal 0.05 0.01 0.02: "
                 "truncnormal takes 4 numbers (MEAN SD LOW HIGH), got 3");
    expect_error(MC "damping.mesh_ratio = uniform 0.03 x\n",
                 "43: montecarlo 't': damping.mesh_ratio = uniform 0.03 x: 'x' is not a number");
    expect_error(MC "damping.mesh_ratio = uniform 0.03 nan\n",
                 "43: montecarlo 't': damping.mesh_ratio = uniform 0.03 nan: 'nan' is not a "
                 "number");
    expect_error(MC "pair.backlash_um = truncnormal 100 0 50 150\n",
                 "43: montecarlo 't': pair.backlash_um = truncnormal 100 0 50 150: SD must be "
                 "> 0");
    expect_error(MC "pair.backlash_um = uniform 120 80\n",
                 "43: montecarlo 't': pair.backlash_um = uniform 120 80: HIGH must be > LOW");
    expect_error(MC "pair.backlash_um = truncnormal 100 1 200 300\n",
                 "43: montecarlo 't': pair.backlash_um = truncnormal 100 1 200 300: [LOW, "
                 "HIGH] holds less than 1e-12 of the normal's probability");
    expect_error(MC "pair.backlash_um = normal 100 10\npair.backlash_um = normal 100 5\n",
                 "44: montecarlo 't': pair.backlash_um is drawn twice (first at line 43)");
    expect_error("[montecarlo t]\ndamping.mesh_ratio = uniform 0.03 0.07\n",
                 "41: montecarlo 't': missing key samples");
    expect_error(MC, "41: montecarlo 't' draws no key; add one such as damping.mesh_ratio = "
                     "uniform 0.03 0.07");
    /* the range rule: a normal can leave a bounded key's range */
    expect_error(MC "pair.backlash_um = normal 100 10\n",
                 "43: montecarlo 't': pair.backlash_um = normal 100 10: a normal draw can leave "
                 "the key's range (must be >= 0); use truncnormal MEAN SD LOW HIGH with LOW and "
                 "HIGH inside it");
    expect_error(MC "damping.mesh_ratio = uniform -0.01 0.07\n",
                 "43: montecarlo 't': damping.mesh_ratio = uniform -0.01 0.07: LOW = -0.01 is "
                 "outside the key's range (must be in [0, 1))");
    expect_error(MC "damping.mesh_ratio = truncnormal 0.5 0.2 0.1 1\n",
                 "43: montecarlo 't': damping.mesh_ratio = truncnormal 0.5 0.2 0.1 1: HIGH = 1 "
                 "is outside the key's range (must be in [0, 1))");
    expect_error(MC "damping.mesh_ratio = uniform 0.03 0.07\ncase = nobody\n",
                 "44: montecarlo 't': case = nobody: no such case");
    expect_error(MC "damping.mesh_ratio = uniform 0.03 0.07\nstudy = nothing\n",
                 "44: montecarlo 't': study = nothing: no such study");
    expect_error("[montecarlo base]\nsamples = 3\ndamping.mesh_ratio = uniform 0.03 0.07\n",
                 "41: montecarlo 'base': a case has the same id; OUT/base/ cannot hold both");
}

static void test_parse(void **state)
{
    (void)state;
    char path[512];
    write_case("parse", NULL, NULL,
               "[study tq]\noperation.pinion_torque_N_m = 100, 200\nids = a, b\n"
               "[montecarlo m1]\nsamples = 12\nseed = 9007199254740992\ndesign = "
               "latin_hypercube\n"
               "pair.backlash_um = truncnormal 100 10 70 130\n"
               "stiffness.mean_N_per_m = uniform 4.5e8 5.5e8\n"
               "operation.pinion_speed_rpm = normal 300 10\n"   /* not normal: > 0 */
               "[montecarlo m2]\nsamples = 3\ncase = b\nsave_responses = true\n"
               "damping.mesh_ratio = uniform 0.03 0.07\n",
               path, sizeof path);
    gd_case_list list;
    gd_error err;
    gd_error_init(&err);
    /* operation.pinion_speed_rpm must be > 0: normal is refused */
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_ERR_INPUT);
    char want[1024];
    snprintf(want, sizeof want,
             "%s/parse.ini:50: montecarlo 'm1': operation.pinion_speed_rpm = normal 300 10: a "
             "normal draw can leave the key's range (must be > 0); use truncnormal MEAN SD LOW "
             "HIGH with LOW and HIGH inside it",
             work);
    assert_string_equal(err.message, want);
    write_case("parse", NULL, NULL,
               "[study tq]\noperation.pinion_torque_N_m = 100, 200\nids = a, b\n"
               "[montecarlo m1]\nsamples = 12\nseed = 9007199254740992\ndesign = "
               "latin_hypercube\n"
               "pair.backlash_um = truncnormal 100 10 70 130\n"
               "stiffness.mean_N_per_m = uniform 4.5e8 5.5e8\n"
               "stiffness.phase_deg = normal 0 10\n"
               "[montecarlo m2]\nsamples = 3\ncase = b\nsave_responses = true\n"
               "damping.mesh_ratio = uniform 0.03 0.07\n",
               path, sizeof path);
    load(path, &list);
    assert_int_equal(list.n_montecarlo, 2);
    const gd_mc_spec *a = &list.montecarlo[0], *b = &list.montecarlo[1];
    assert_string_equal(a->name, "m1");
    assert_int_equal(a->line, 44);
    assert_int_equal(a->samples, 12);
    assert_true(a->seed == 9007199254740992ULL);
    assert_int_equal(a->design, GD_MC_LATIN_HYPERCUBE);
    assert_false(a->save_responses);
    assert_int_equal(a->base_case, 0);   /* the first case, a */
    assert_int_equal(a->n_inputs, 3);
    assert_string_equal(a->input[0].key, "pair.backlash_um");
    assert_int_equal(a->input[0].distribution, GD_MC_TRUNCNORMAL);
    assert_int_equal(a->input[0].n_parameters, 4);
    assert_true(a->input[0].parameter[3] == 130.0);
    assert_int_equal(a->input[1].distribution, GD_MC_UNIFORM);
    assert_true(a->input[1].parameter[1] == 5.5e8);
    assert_int_equal(a->input[2].distribution, GD_MC_NORMAL);   /* a key without bounds */
    assert_string_equal(a->input[2].text, "normal 0 10");
    assert_int_equal(b->samples, 3);
    assert_true(b->seed == 1);                 /* the defaults */
    assert_int_equal(b->design, GD_MC_RANDOM);
    assert_true(b->save_responses);
    assert_int_equal(b->base_case, 1);         /* case = b */
    gd_case_list_fini(&list);
    assert_int_equal(list.n_montecarlo, 0);
    assert_null(list.montecarlo);

    /* study = picks that study's first case; case = must be one of it */
    const char *two = "[study tq]\noperation.pinion_torque_N_m = 100, 200\nids = a, b\n"
                      "[study sp]\noperation.pinion_speed_rpm = 300, 400\nids = c, d\n"
                      "[montecarlo m]\nsamples = 3\nstudy = sp\n"
                      "damping.mesh_ratio = uniform 0.03 0.07\n";
    write_case("parse", NULL, NULL, two, path, sizeof path);
    load(path, &list);
    assert_int_equal(list.montecarlo[0].base_case, 2);   /* c */
    gd_case_list_fini(&list);
    char text[512];
    snprintf(text, sizeof text, "%scase = b\n", two);
    write_case("parse", NULL, NULL, text, path, sizeof path);
    gd_error_init(&err);
    assert_int_equal(gd_casefile_load(path, &list, &err), GD_ERR_INPUT);
    snprintf(want, sizeof want,
             "%s/parse.ini:51: montecarlo 'm': case = b is not a case of study = sp", work);
    assert_string_equal(err.message, want);
}

/* ---- sampling ---------------------------------------------------------- */

/* SplitMix64's output function (Steele, Lea & Flood 2014), written out
 * here again so that the library's counter hashing is checked against it. */
static uint64_t splitmix_out(uint64_t state)
{
    uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static gd_mc_plan *plan_of(const char *extra)
{
    char path[512];
    write_case("plan", NULL, NULL, extra, path, sizeof path);
    gd_case_list list;
    load(path, &list);
    gd_mc_plan *p;
    gd_error err;
    gd_error_init(&err);
    if (gd_mc_plan_make(&list, 0, &p, &err) != GD_OK)
        fail_msg("%s", err.message);
    gd_case_list_fini(&list);
    return p;
}

static void test_first_draws(void **state)
{
    (void)state;
    gd_mc_plan *p = plan_of("[montecarlo r]\nsamples = 1000\nseed = 42\n"
                            "pair.backlash_um = truncnormal 100 10 70 130\n"
                            "stiffness.phase_deg = normal 0 10\n"
                            "damping.mesh_ratio = uniform 0.03 0.07\n");
    assert_int_equal(gd_mc_plan_samples(p), 1000);
    assert_int_equal(gd_mc_plan_inputs(p), 3);
    const uint64_t G = 0x9e3779b97f4a7c15ULL;
    for (size_t j = 0; j < 3; j++) {
        const uint64_t k = splitmix_out(42 + (uint64_t)(j + 1) * G);
        for (size_t i = 0; i < 4; i++) {
            const uint64_t x = splitmix_out(k + (uint64_t)(i + 1) * G);
            const double u = ((double)(x >> 11) + 0.5) * 0x1p-53;
            assert_true(gd_mc_uniform(p, i, j) == u);
        }
    }
    /* The values themselves, bit for bit (%a), on any machine. Python's
     * statistics.NormalDist on the same u gives the same decimal digits
     * (95.97654813412865, 22.176677050576036, 0.03001504518413259, ...). */
    static const char *const want[3][3] = {
        {"0x1.7fe7fc3bec35ap+6", "0x1.d39cd7a4194cbp+6", "0x1.8ea27fee3fe04p+6"},
        {"0x1.62d3ab50a2d85p+4", "-0x1.3fc5d17eb804p+2", "0x1.5a82294146f7cp-3"},
        {"0x1.ebc4395d0b409p-6", "0x1.f9d6318f8e42ep-5", "0x1.4c16c3bc1fa4fp-5"},
    };
    for (size_t j = 0; j < 3; j++)
        for (size_t i = 0; i < 3; i++) {
            char got[64];
            snprintf(got, sizeof got, "%a", gd_mc_draw(p, i, j));
            assert_string_equal(got, want[j][i]);
        }
    /* pure functions of (seed, i, j): asked again, in another order */
    for (size_t i = 1000; i-- > 0;)
        assert_true(gd_mc_uniform(p, i, 2) == gd_mc_uniform(p, i, 2));
    assert_true(gd_mc_draw(p, 999, 0) >= 70.0 && gd_mc_draw(p, 999, 0) <= 130.0);
    gd_mc_plan_free(p);
}

static void test_latin_hypercube(void **state)
{
    (void)state;
    /* N = 1000 (10 bits: a Feistel domain of 1024, cycle walking) and 7. */
    const size_t sizes[] = {1000, 7, 1};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        const size_t N = sizes[s];
        char extra[256];
        snprintf(extra, sizeof extra,
                 "[montecarlo l]\nsamples = %zu\nseed = 3\ndesign = latin_hypercube\n"
                 "damping.mesh_ratio = uniform 0.03 0.07\n"
                 "stiffness.mean_N_per_m = uniform 4.5e8 5.5e8\n",
                 N);
        gd_mc_plan *p = plan_of(extra);
        for (size_t j = 0; j < 2; j++) {
            unsigned char *hit = calloc(N, 1);
            assert_non_null(hit);
            size_t identity = 0;
            for (size_t i = 0; i < N; i++) {
                const size_t k = gd_mc_stratum(p, i, j);
                assert_true(k < N);
                assert_int_equal(hit[k], 0);
                hit[k] = 1;
                identity += k == i;
                /* u lies in its stratum [k / N, (k + 1) / N) */
                const double u = gd_mc_uniform(p, i, j);
                assert_true(u > 0.0 && u < 1.0);
                assert_int_equal((size_t)floor(u * (double)N), k);
            }
            free(hit);
            if (N == 1000)
                assert_true(identity < 20);   /* shuffled, not the identity */
        }
        if (N == 1000) {
            /* one permutation per key: the keys' strata differ */
            size_t same = 0;
            for (size_t i = 0; i < N; i++)
                same += gd_mc_stratum(p, i, 0) == gd_mc_stratum(p, i, 1);
            assert_true(same < 20);
        }
        gd_mc_plan_free(p);
    }
}

static void moments(const gd_mc_plan *p, size_t j, size_t n, double *mean, double *sd,
                    double *lo, double *hi)
{
    double s = 0.0, q = 0.0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        const double x = gd_mc_draw(p, i, j);
        s += x;
        *lo = fmin(*lo, x);
        *hi = fmax(*hi, x);
    }
    *mean = s / (double)n;
    for (size_t i = 0; i < n; i++) {
        const double d = gd_mc_draw(p, i, j) - *mean;
        q += d * d;
    }
    *sd = sqrt(q / (double)(n - 1));
}

static void test_moments(void **state)
{
    (void)state;
    const size_t n = 100000;
    /* truncnormal 0.05 0.01 0.02 0.10: cut at -3 and +5 SD: mean and SD of
     * the truncated normal, mu + s (phi(a) - phi(b)) / Z and
     * s sqrt(1 + (a phi(a) - b phi(b)) / Z - ((phi(a) - phi(b)) / Z)^2). */
    const double a = -3.0, b = 5.0;
    const double pa = exp(-a * a / 2) / sqrt(2 * PI), pb = exp(-b * b / 2) / sqrt(2 * PI);
    const double Z = 0.5 * (erfc(-b / sqrt(2.0)) - erfc(-a / sqrt(2.0)));
    const double tmean = 0.05 + 0.01 * (pa - pb) / Z;
    const double tsd = 0.01 * sqrt(1 + (a * pa - b * pb) / Z - ((pa - pb) / Z) * ((pa - pb) / Z));
    for (int design = 0; design < 2; design++) {
        char extra[400];
        snprintf(extra, sizeof extra,
                 "[montecarlo m]\nsamples = %zu\nseed = 11\ndesign = %s\n"
                 "stiffness.phase_deg = normal 5 2\n"
                 "damping.mesh_ratio = truncnormal 0.05 0.01 0.02 0.10\n"
                 "stiffness.mean_N_per_m = uniform 4.5e8 5.5e8\n",
                 n, design ? "latin_hypercube" : "random");
        gd_mc_plan *p = plan_of(extra);
        /* 5 standard errors for random draws (the mean's is sd / sqrt(n), the
         * SD's about sd / sqrt(2 n)); a Latin hypercube is far closer. */
        const double k = design ? 0.2 : 5.0;
        double mean, sd, lo, hi;
        moments(p, 0, n, &mean, &sd, &lo, &hi);
        assert_true(fabs(mean - 5.0) < k * 2.0 / sqrt((double)n));
        assert_true(fabs(sd - 2.0) < k * 2.0 / sqrt(2.0 * (double)n));
        moments(p, 1, n, &mean, &sd, &lo, &hi);
        assert_true(fabs(mean - tmean) < k * tsd / sqrt((double)n));
        assert_true(fabs(sd - tsd) < k * tsd / sqrt(2.0 * (double)n));
        assert_true(lo >= 0.02 && hi <= 0.10);
        moments(p, 2, n, &mean, &sd, &lo, &hi);
        const double usd = 1e8 / sqrt(12.0);
        assert_true(fabs(mean - 5e8) < k * usd / sqrt((double)n));
        assert_true(fabs(sd - usd) < k * usd / sqrt(2.0 * (double)n));
        assert_true(lo >= 4.5e8 && hi <= 5.5e8);
        gd_mc_plan_free(p);
    }
}


/* ---- a known answer: the SDOF pair ------------------------------------- */

/* The numerics audit's SDOF pair (gd_audit_sdof.c) as a case file: spur,
 * constant k = 5e8 N/m, backlash closed by 1000 N m, 1e10 kg bodies on
 * 1e10 N/m supports, e = 1 um cos(w t). */
static void write_sdof(const char *path, double rpm, double t_steady, double t_end,
                       const char *sections)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "[case]\nid = sdof\n[pair]\nnormal_module_mm = 4\nnormal_pressure_angle_deg = 20\n"
            "helix_angle_deg = 0\nbacklash_um = 100\n"
            "[pinion]\nteeth = 28\nface_width_mm = 70\nmass_kg = 1e10\ninertia_kg_m2 = 0.0104\n"
            "support_stiffness_y_N_per_m = 1e10\nsupport_stiffness_z_N_per_m = 1e10\n"
            "[gear]\nteeth = 70\nface_width_mm = 65\nmass_kg = 1e10\ninertia_kg_m2 = 0.3762\n"
            "support_stiffness_y_N_per_m = 1e10\nsupport_stiffness_z_N_per_m = 1e10\n"
            "[operation]\npinion_speed_rpm = %.17g\npinion_torque_N_m = 1000\n"
            "[stiffness]\nmodel = harmonic\nmean_N_per_m = 5e8\namplitude_N_per_m = 0\n"
            "[damping]\nmesh_ratio = 0.05\nsupport_ratio = 0\n"
            "[excitation]\nte_source = harmonic\nte_amplitude_um = 1\n"
            "[solver]\nmethod = rk4\nsteps_per_mesh_period = 256\noutput_stride = 2\n"
            "t_end_s = %.17g\nt_steady_s = %.17g\nstart = static\n%s",
            rpm, t_end, t_steady, sections);
    fclose(f);
}

typedef struct {
    double k, a, r, F_s;
} sdof_form;

/* The dynamic factor of the linear oscillator at damping ratio zeta. */
static double sdof_df(const sdof_form *c, double zeta)
{
    const double z2 = (2 * zeta * c->r) * (2 * zeta * c->r);
    const double den = sqrt((1 - c->r * c->r) * (1 - c->r * c->r) + z2);
    return 1.0 + c->k * c->a * c->r * c->r * sqrt(1 + z2) / den / c->F_s;
}

static cJSON *read_json(const char *path)
{
    char *text = gd_test_read_file(path, NULL);
    assert_non_null(text);
    cJSON *j = cJSON_Parse(text);
    free(text);
    assert_non_null(j);
    return j;
}

static double jnum(const cJSON *o, const char *key)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, key);
    assert_non_null(x);
    assert_true(cJSON_IsNumber(x));
    return x->valuedouble;
}

#define Z_LO 0.03
#define Z_HI 0.10
/* The dynamic factor is the largest of 128 rows a mesh period: below the
 * sinusoid's peak by at most F_dyn (1 - cos(pi / 128)), 3e-4 of F_dyn,
 * 4e-5 of the factor here. */
#define ROW_SLACK 1e-4

static void test_sdof_closed_form(void **state)
{
    (void)state;
    char path[512];
    snprintf(path, sizeof path, "%s/sdof.ini", work);
    write_sdof(path, 300.0, 0.0, 0.01, "");
    gd_case_list list;
    load(path, &list);
    gd_model m;
    gd_error err;
    gd_error_init(&err);
    if (gd_model_resolve(&list.cases[0], &m, &err) != GD_OK)
        fail_msg("%s", err.message);
    const double k = m.stiffness.mean_N_per_m, me = m.equivalent_mass_kg;
    double wn = 0.0;   /* the torsional mode: nearest sqrt(k / m_e) */
    for (int i = 0; i < GD_DOF; i++) {
        const double w = 2.0 * PI * m.natural_frequencies_Hz[i];
        if (fabs(w - sqrt(k / me)) < fabs(wn - sqrt(k / me)))
            wn = w;
    }
    /* mesh_ratio is zeta of the relative coordinate: c_m = 2 zeta sqrt(k m_e) */
    assert_true(fabs(m.c_m_N_s_per_m / (2.0 * sqrt(k * me)) / 0.05 - 1.0) < 1e-14);
    const double F_s = m.static_force_N;
    gd_model_fini(&m);
    gd_case_list_fini(&list);

    /* r = 0.9; 12 e-foldings of the least damped transient, then 20 periods */
    const double rpm = 60.0 * 0.9 * wn / (2.0 * PI) / 28.0, tm = 60.0 / (rpm * 28.0);
    const double t_steady = tm * ceil(12.0 / (Z_LO * wn) / tm);
    write_sdof(path, rpm, t_steady, t_steady + 20.0 * tm,
               "[montecarlo zeta]\nsamples = 200\nseed = 5\ndesign = random\n"
               "damping.mesh_ratio = uniform 0.03 0.10\n"
               "[montecarlo small]\nsamples = 12\nseed = 8\ndesign = latin_hypercube\n"
               "save_responses = true\n"
               "damping.mesh_ratio = uniform 0.03 0.10\npair.backlash_um = uniform 90 110\n");
    load(path, &list);
    char out[512];
    snprintf(out, sizeof out, "%s/out", work);
    if (gd_montecarlo_run(path, &list, 0, 2, out, NULL, NULL, &err) != GD_OK)
        fail_msg("%s", err.message);

    gd_mc_plan *p;
    if (gd_mc_plan_make(&list, 0, &p, &err) != GD_OK)
        fail_msg("%s", err.message);
    /* r from the solved model's own mesh period, as the audit takes it */
    sdof_form c = {k, 1e-6, (2.0 * PI * rpm * 28.0 / 60.0) / wn, F_s};
    assert_true(fabs(c.r - 0.9) < 1e-12);

    /* every sample against the closed form at its drawn zeta */
    char csv[600];
    snprintf(csv, sizeof csv, "%s/zeta/samples.csv", out);
    gd_mc_row *rows;
    size_t n;
    if (gd_mc_read_samples(p, csv, &rows, &n, &err) != GD_OK)
        fail_msg("%s", err.message);
    assert_int_equal(n, 200);
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(rows[i].sample, i);
        assert_true(rows[i].ok);
        assert_string_equal(rows[i].periodicity, "period-1");
        assert_true(rows[i].input[0] == gd_mc_draw(p, i, 0));
        const double want = sdof_df(&c, rows[i].input[0]);
        /* above only by the reduction's own error (the audit's mark, 1e-6) */
        assert_true(rows[i].output[GD_MC_OUT_DYNAMIC_FACTOR] <= want + 1e-6);
        assert_true(rows[i].output[GD_MC_OUT_DYNAMIC_FACTOR] >= want - ROW_SLACK);
        assert_true(rows[i].output[GD_MC_OUT_CONTACT_LOSS] == 0.0);
    }

    /* the statistics against the closed form's distribution: zeta uniform,
     * the factor decreasing in zeta, so its p-quantile is df(zeta at 1 - p);
     * its mean by Simpson's rule (2000 panels, error ~1e-15) */
    char stats[600];
    snprintf(stats, sizeof stats, "%s/zeta/statistics.json", out);
    cJSON *j = read_json(stats);
    const cJSON *df = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(j, "outputs"), "dynamic_factor");
    assert_non_null(df);
    assert_true(jnum(df, "count") == 200.0);
    double integral = 0.0;
    const int panels = 2000;
    for (int q = 0; q <= panels; q++) {
        const double w = (q == 0 || q == panels) ? 1.0 : (q % 2 ? 4.0 : 2.0);
        integral += w * sdof_df(&c, Z_LO + (Z_HI - Z_LO) * q / panels);
    }
    const double mean_cf = integral / (3.0 * panels);
    const double half = 1.959963984540054 * jnum(df, "sd") / sqrt(200.0);
    print_message("sdof: mean %.9f, closed form %.9f (95 %% half width %.3g)\n",
                  jnum(df, "mean"), mean_cf, half);
    assert_true(fabs(jnum(df, "mean") - mean_cf) <= half + ROW_SLACK);
    const cJSON *qs = cJSON_GetObjectItemCaseSensitive(df, "quantiles");
    const char *const keys[] = {"5", "50", "95"};
    const double ps[] = {0.05, 0.50, 0.95};
    for (int q = 0; q < 3; q++) {
        const cJSON *e = cJSON_GetObjectItemCaseSensitive(qs, keys[q]);
        const cJSON *ci = cJSON_GetObjectItemCaseSensitive(e, "ci");
        const double lo = cJSON_GetArrayItem(ci, 0)->valuedouble;
        const double hi = cJSON_GetArrayItem(ci, 1)->valuedouble;
        const double want = sdof_df(&c, Z_LO + (1.0 - ps[q]) * (Z_HI - Z_LO));
        print_message("sdof: q%s %.9f in [%.9f, %.9f], closed form %.9f\n", keys[q],
                      jnum(e, "value"), lo, hi, want);
        assert_true(lo <= hi);
        assert_true(want >= lo - ROW_SLACK && want <= hi + ROW_SLACK);
    }
    /* rank correlation of the factor with zeta: strictly decreasing, -1 */
    const cJSON *rc = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(j, "rank_correlations"), "damping.mesh_ratio");
    assert_true(jnum(rc, "dynamic_factor") == -1.0);
    cJSON_Delete(j);

    /* statistics.json from the rows read back: the same bytes */
    char again[512];
    snprintf(again, sizeof again, "%s/again", work);
    assert_int_equal(mkdir(again, 0777), 0);
    /* in reverse order too: the writers sort by sample */
    for (size_t i = 0; i < n / 2; i++) {
        const gd_mc_row t = rows[i];
        rows[i] = rows[n - 1 - i];
        rows[n - 1 - i] = t;
    }
    if (gd_mc_write_statistics(p, rows, n, again, &err) != GD_OK)
        fail_msg("%s", err.message);
    char a2[600];
    snprintf(a2, sizeof a2, "%s/statistics.json", again);
    gd_test_assert_same_file(stats, a2);
    snprintf(a2, sizeof a2, "%s/samples.csv", again);
    if (gd_mc_write_samples(p, rows, n, a2, &err) != GD_OK)
        fail_msg("%s", err.message);
    gd_test_assert_same_file(csv, a2);
    /* a sample twice is refused */
    rows[1] = rows[0];
    assert_int_equal(gd_mc_write_samples(p, rows, n, a2, &err), GD_ERR_INPUT);
    assert_string_equal(err.message, "montecarlo 'zeta': sample 199 is given twice");
    free(rows);
    /* another plan's samples.csv is refused by its header */
    gd_mc_plan *p2;
    gd_error_init(&err);
    if (gd_mc_plan_make(&list, 1, &p2, &err) != GD_OK)
        fail_msg("%s", err.message);
    assert_int_equal(gd_mc_read_samples(p2, csv, &rows, &n, &err), GD_ERR_INPUT);
    char want[1024];
    snprintf(want, sizeof want,
             "%s:1: the header is not montecarlo 'small''s: expected sample,damping.mesh_ratio,"
             "pair.backlash_um,dynamic_factor,F_n_max_N,delta_rms_m,delta_p2p_m,"
             "contact_loss_time_fraction,backside_time_fraction,periodicity",
             csv);
    assert_string_equal(err.message, want);
    gd_mc_plan_free(p2);
    /* a row that does not parse, a last line cut short: named by line */
    char *whole = gd_test_read_file(csv, NULL);
    assert_non_null(whole);
    char *third = strchr(strchr(whole, '\n') + 1, '\n') + 1;   /* line 3: sample 1 */
    const char *const bad[] = {"1,0.05,x,1,1,1,0,0,period-1\n", "1,0.05,1,1,1,1,0,0\n",
                               "200,0.05,1,1,1,1,0,0,period-1\n", "1,0.05,1,1,1,1,0,0,period-1"};
    for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
        FILE *f = fopen(a2, "w");
        assert_non_null(f);
        fwrite(whole, 1, (size_t)(third - whole), f);
        fputs(bad[b], f);
        fclose(f);
        gd_error_init(&err);
        assert_int_equal(gd_mc_read_samples(p, a2, &rows, &n, &err), GD_ERR_INPUT);
        if (b < 3)
            snprintf(want, sizeof want,
                     "%s:3: not a row of montecarlo 'zeta' (sample in [0, 200), 7 numbers, the "
                     "periodicity)",
                     a2);
        else
            snprintf(want, sizeof want, "%s:3: the line does not end", a2);
        assert_string_equal(err.message, want);
        assert_null(rows);
    }
    free(whole);
    gd_mc_plan_free(p);

    /* the small section (save_responses) at jobs 1 and 2: the same bytes */
    char o1[512], o2[512];
    snprintf(o1, sizeof o1, "%s/j1", work);
    snprintf(o2, sizeof o2, "%s/j2", work);
    for (int run = 0; run < 3; run++)   /* j2 twice: the folder replaced */
        if (gd_montecarlo_run(path, &list, 1, run == 0 ? 1 : 2, run == 0 ? o1 : o2, NULL, NULL,
                              &err) != GD_OK)
            fail_msg("%s", err.message);
    const char *const files[] = {"samples.csv", "statistics.json", "params.json",
                                 "sample-00000/response.csv", "sample-00011/response.csv"};
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        char x[700], y[700];
        snprintf(x, sizeof x, "%s/small/%s", o1, files[f]);
        snprintf(y, sizeof y, "%s/small/%s", o2, files[f]);
        gd_test_assert_same_file(x, y);
    }
    gd_case_list_fini(&list);
}

/* geardyn run: the section after the cases; plain progress lines when
 * stderr is not a terminal (one per tenth of the samples), a failed sample
 * named and left out, the closing line; nothing with --quiet; the folder
 * the library's at jobs 1. */
static void test_cli(void **state)
{
    (void)state;
    char path[512];
    /* amplitudes above the mean 4.9e8 do not resolve: those samples fail */
    write_case("cli", NULL, NULL,
               "[montecarlo tiny]\nsamples = 20\nseed = 2\n"
               "stiffness.amplitude_N_per_m = uniform 0.8e8 5.1e8\n",
               path, sizeof path);
    char cmd[2048], log[600];
    snprintf(log, sizeof log, "%s/cli.log", work);
    snprintf(cmd, sizeof cmd, "'%s' run '%s' --out '%s/cli' --jobs 2 2>'%s'", GD_GEARDYN_EXE,
             path, work, log);
    assert_int_equal(system(cmd), 0);
    char *text = gd_test_read_file(log, NULL);
    assert_non_null(text);
    assert_null(strchr(text, '\r'));
    assert_int_equal(strncmp(text, "geardyn: base: wrote ", 21), 0);
    char want[1024];
    size_t progress = 0;
    for (const char *q = text; (q = strstr(q, "geardyn: tiny: ")) != NULL; q++)
        progress += strncmp(strstr(q, ": ") + 8, "wrote", 5) != 0;
    assert_int_equal(progress, 10);   /* at 1, 3, ..., 19 of 20 */
    assert_non_null(strstr(text, "\ngeardyn: tiny: 1 of 20 samples, "));
    snprintf(want, sizeof want, "\ngeardyn: %s:41: montecarlo 'tiny': sample ", path);
    assert_non_null(strstr(text, want));
    assert_non_null(strstr(text, "must be smaller than the mean 4.9e+08 N/m\n"));
    snprintf(want, sizeof want,
             "\ngeardyn: tiny: wrote %s/cli/tiny/ (samples.csv, statistics.json, params.json); "
             "20 samples in ",
             work);
    const char *closing = strstr(text, want);
    assert_non_null(closing);
    assert_non_null(strstr(closing, " failed (left out of the statistics)\n"));
    free(text);

    /* the library's own run at jobs 1: the same bytes */
    gd_case_list list;
    load(path, &list);
    gd_error err;
    gd_error_init(&err);
    char out[600];
    snprintf(out, sizeof out, "%s/lib", work);
    if (gd_montecarlo_run(path, &list, 0, 1, out, NULL, NULL, &err) != GD_OK)
        fail_msg("%s", err.message);
    gd_case_list_fini(&list);
    const char *const files[] = {"samples.csv", "statistics.json", "params.json"};
    for (size_t f = 0; f < 3; f++) {
        char x[700], y[700];
        snprintf(x, sizeof x, "%s/cli/tiny/%s", work, files[f]);
        snprintf(y, sizeof y, "%s/tiny/%s", out, files[f]);
        gd_test_assert_same_file(x, y);
    }
    /* failed rows: empty outputs, "failed", counted */
    char f[700];
    snprintf(f, sizeof f, "%s/tiny/statistics.json", out);
    cJSON *j = read_json(f);
    const double failed = jnum(j, "failed");
    assert_true(failed > 0.0 && failed < 20.0);
    const cJSON *df = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(j, "outputs"), "dynamic_factor");
    assert_true(jnum(df, "count") == 20.0 - failed);
    cJSON_Delete(j);
    snprintf(f, sizeof f, "%s/tiny/samples.csv", out);
    text = gd_test_read_file(f, NULL);
    assert_non_null(text);
    assert_non_null(strstr(text, ",,,,,,,failed\n"));
    free(text);

    /* On a terminal (script(1) gives it one): the line rewritten with \r,
     * always once at the last sample, then the closing line on its own. */
    if (system("command -v script >/dev/null 2>&1") == 0) {
        snprintf(cmd, sizeof cmd,
                 "script -qec \"'%s' run '%s' --out '%s/cli' --jobs 2\" /dev/null >'%s' "
                 "2>&1",
                 GD_GEARDYN_EXE, path, work, log);
        assert_int_equal(system(cmd), 0);
        text = gd_test_read_file(log, NULL);
        assert_non_null(text);
        assert_non_null(strstr(text, "\rgeardyn: tiny: 20 of 20 samples, "));
        assert_null(strstr(text, "\ngeardyn: tiny: 1 of 20 samples"));   /* no plain lines */
        snprintf(want, sizeof want, "left   \r\ngeardyn: tiny: wrote %s/cli/tiny/", work);
        assert_non_null(strstr(text, want));
        free(text);
    }

    snprintf(cmd, sizeof cmd, "'%s' run '%s' --out '%s/cli' --quiet 2>'%s'", GD_GEARDYN_EXE,
             path, work, log);
    assert_int_equal(system(cmd), 0);
    size_t len;
    text = gd_test_read_file(log, &len);
    assert_non_null(text);
    assert_int_equal(len, 0);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_first_draws),
        cmocka_unit_test(test_latin_hypercube),
        cmocka_unit_test(test_moments),
        cmocka_unit_test(test_sdof_closed_form),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
