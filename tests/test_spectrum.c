/* test_spectrum.c — amplitude spectra, windows, peak refinement, the
 * trimmed steady window and the mesh-harmonics table, on synthetic sums of
 * sinusoids whose amplitudes, frequencies and phases are known exactly.
 *
 * Tolerances:
 * - On bins, periodic cosine-sum windows have no leakage between components
 *   more than (terms - 1) bins apart, so only FFT round-off remains:
 *   O(eps log2 N) times the largest amplitude, ~1e-14 here; asserted 1e-11
 *   absolute on amplitudes of order 1 and 1e-10 rad on phases.
 * - Between bins: the only errors are the large-N form of the window
 *   transform (relative O(1/N)) and leakage from the negative-frequency
 *   image 2k bins away, which decays like the window's sidelobes:
 *   1/(pi 2k) for the rectangle (~3e-4 at k = 500), 1/(2k)^3 for Hann,
 *   faster for the flat-top. The asserted bounds (below, per window) are
 *   these estimates times a safety factor of about 3.
 */
#include "gd_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geardyn/response.h"
#include "geardyn/spectrum.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const gd_window all_windows[] = {GD_WINDOW_RECT, GD_WINDOW_HANN, GD_WINDOW_FLATTOP};

static void test_window_names(void **state)
{
    (void)state;
    gd_window w;
    assert_true(gd_window_parse("none", &w) && w == GD_WINDOW_RECT);
    assert_true(gd_window_parse("hann", &w) && w == GD_WINDOW_HANN);
    assert_true(gd_window_parse("flattop", &w) && w == GD_WINDOW_FLATTOP);
    assert_true(gd_window_parse("flat-top", &w) && w == GD_WINDOW_FLATTOP);
    assert_false(gd_window_parse("hamming", &w));
    assert_string_equal(gd_window_name(GD_WINDOW_RECT), "rectangular");
}

/* The closed form of |W(d)|/W(0) against what the transform reads. */
static void test_window_response_matches_transform(void **state)
{
    (void)state;
    const size_t n = 4096;
    gd_error err = {0};
    gd_spectrum *ws = gd_spectrum_alloc(n, &err);
    assert_non_null(ws);
    double *x = malloc(n * sizeof *x), *amp = malloc(gd_spectrum_bins(n) * sizeof *amp);
    const double ds[] = {0.1, 0.25, 0.5};
    for (size_t wi = 0; wi < 3; wi++) {
        for (size_t di = 0; di < 3; di++) {
            /* A complex-exponential-like real sinusoid far from DC and Nyquist
             * so the image contributes < 1e-9 (Hann, flat-top). */
            double f = 1000.0 + ds[di];
            for (size_t i = 0; i < n; i++)
                x[i] = cos(2.0 * M_PI * f * (double)i / (double)n);
            assert_int_equal(gd_spectrum_amplitude(ws, x, n, all_windows[wi], amp, NULL, &err),
                             GD_OK);
            double expected = gd_window_response(all_windows[wi], ds[di]);
            /* Rectangle: image leakage 1/(pi 2000) = 1.6e-4 of A. */
            double tol = all_windows[wi] == GD_WINDOW_RECT ? 5e-4 : 1e-5;
            gd_assert_abs(amp[1000], expected, tol);
        }
    }
    /* Known scalloping values: sinc(1/2) = 2/pi; Hann 0.8488; flat-top 0.99888. */
    gd_assert_rel(gd_window_response(GD_WINDOW_RECT, 0.5), 2.0 / M_PI, 1e-14);
    gd_assert_rel(gd_window_response(GD_WINDOW_HANN, 0.5), 8.0 / (3.0 * M_PI), 1e-14);
    gd_assert_abs(gd_window_response(GD_WINDOW_FLATTOP, 0.5), 0.99888, 1e-5);
    free(x);
    free(amp);
    gd_spectrum_free(ws);
}

/* Three components on bins, a mean: every window reads A and the phase. */
static void test_exact_bins(void **state)
{
    (void)state;
    const size_t n = 1000;
    const double dt = 1e-4; /* df = 10 Hz */
    const size_t k[3] = {50, 123, 300};
    const double A[3] = {1.5, 0.25, 0.01}, ph[3] = {0.7, -2.0, 1.0};
    double *x = malloc(n * sizeof *x), *amp = malloc(gd_spectrum_bins(n) * sizeof *amp);
    double *phase = malloc(gd_spectrum_bins(n) * sizeof *phase);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt;
        x[i] = 0.3;
        for (int c = 0; c < 3; c++)
            x[i] += A[c] * cos(2.0 * M_PI * (double)k[c] * 10.0 * t + ph[c]);
    }
    gd_error err = {0};
    gd_spectrum *ws = gd_spectrum_alloc(n, &err);
    for (size_t wi = 0; wi < 3; wi++) {
        assert_int_equal(gd_spectrum_amplitude(ws, x, n, all_windows[wi], amp, phase, &err),
                         GD_OK);
        for (int c = 0; c < 3; c++) {
            gd_assert_abs(amp[k[c]], A[c], 1e-11);
            gd_assert_abs(phase[k[c]], ph[c], 1e-9);
        }
        gd_assert_abs(amp[0], 0.0, 1e-12); /* mean removed */
        /* Bins more than 5 away from every component hold only round-off. */
        double worst = 0.0;
        for (size_t b = 0; b < gd_spectrum_bins(n); b++) {
            int near = 0;
            for (int c = 0; c < 3; c++)
                near |= (b + 5 > k[c] && b < k[c] + 5);
            if (!near && b > 5 && fabs(amp[b]) > worst)
                worst = fabs(amp[b]);
        }
        gd_assert_abs(worst, 0.0, 1e-12);
    }
    free(x);
    free(amp);
    free(phase);
    gd_spectrum_free(ws);
}

/* Parseval for the rectangular window: variance = sum amp^2/2 over the
 * interior bins + amp^2 at DC and Nyquist, for an arbitrary signal. */
static void test_parseval_rect(void **state)
{
    (void)state;
    const size_t sizes[2] = {1024, 999}; /* even (with Nyquist) and odd */
    gd_error err = {0};
    gd_spectrum *ws = gd_spectrum_alloc(1024, &err);
    double *x = malloc(1024 * sizeof *x), *amp = malloc(513 * sizeof *amp);
    for (int si = 0; si < 2; si++) {
        size_t n = sizes[si];
        unsigned long s = 12345;
        double mean = 0.0;
        for (size_t i = 0; i < n; i++) {
            s = s * 6364136223846793005UL + 1442695040888963407UL;
            x[i] = (double)(s >> 11) / 9007199254740992.0 - 0.3;
            mean += x[i];
        }
        mean /= (double)n;
        double var = 0.0;
        for (size_t i = 0; i < n; i++)
            var += (x[i] - mean) * (x[i] - mean);
        var /= (double)n;
        assert_int_equal(gd_spectrum_amplitude(ws, x, n, GD_WINDOW_RECT, amp, NULL, &err), GD_OK);
        size_t bins = gd_spectrum_bins(n);
        double sum = 0.0;
        for (size_t b = 0; b < bins; b++) {
            bool edge = b == 0 || (n % 2 == 0 && b == n / 2);
            sum += edge ? amp[b] * amp[b] : 0.5 * amp[b] * amp[b];
        }
        gd_assert_rel(sum, var, 1e-12);
    }
    free(x);
    free(amp);
    gd_spectrum_free(ws);
}

/* Between bins: gd_spectrum_peak recovers frequency and amplitude. */
static void test_between_bins(void **state)
{
    (void)state;
    const size_t n = 4096;
    const double dt = 1.0 / 4096.0; /* df = 1 Hz */
    /* Frequency tolerance in bins and amplitude tolerance (relative), per
     * window; see the top of the file. */
    /* Measured: rectangle 2.7e-4 bin / 8.6e-5, Hann 7e-10 / 3e-10, flat-top
     * 4.3e-5 bin / 3.1e-7 (its nearly flat ratio makes the frequency the
     * sensitive part; the amplitude barely depends on it). */
    const double ftol[3] = {1e-3, 1e-6, 2e-4};
    const double atol[3] = {5e-4, 1e-6, 2e-6};
    const double offs[] = {0.0, 0.13, 0.25, 0.37, 0.5, -0.3};
    gd_error err = {0};
    gd_spectrum *ws = gd_spectrum_alloc(n, &err);
    double *x = malloc(n * sizeof *x), *amp = malloc(gd_spectrum_bins(n) * sizeof *amp);
    for (size_t wi = 0; wi < 3; wi++) {
        for (size_t oi = 0; oi < sizeof offs / sizeof offs[0]; oi++) {
            double f = 500.0 + offs[oi], A = 2.5;
            /* A second, weaker tone 300 bins away must not disturb the first. */
            for (size_t i = 0; i < n; i++) {
                double t = (double)i * dt;
                x[i] = A * cos(2.0 * M_PI * f * t + 0.4) + 0.1 * cos(2.0 * M_PI * 800.3 * t);
            }
            assert_int_equal(gd_spectrum_amplitude(ws, x, n, all_windows[wi], amp, NULL, &err),
                             GD_OK);
            size_t k;
            double d, a;
            gd_spectrum_peak(amp, gd_spectrum_bins(n), all_windows[wi], 480, 520, &k, &d, &a);
            gd_assert_abs((double)k + d, f, ftol[wi]);
            gd_assert_rel(a, A, atol[wi]);
        }
    }
    free(x);
    free(amp);
    gd_spectrum_free(ws);
}

static void test_errors_and_plan_reuse(void **state)
{
    (void)state;
    gd_error err = {0};
    assert_null(gd_spectrum_alloc(1, &err));
    assert_int_equal(err.status, GD_ERR_INPUT);

    gd_error_init(&err);
    gd_spectrum *ws = gd_spectrum_alloc(64, &err);
    double x[128], amp[65], ref[65];
    for (int i = 0; i < 128; i++)
        x[i] = sin(0.3 * i) + 0.01 * i;
    assert_int_equal(gd_spectrum_amplitude(ws, x, 128, GD_WINDOW_HANN, amp, NULL, &err),
                     GD_ERR_INPUT);
    assert_non_null(strstr(err.message, "128"));

    /* More lengths than plan slots: evicted plans are rebuilt and give the
     * same numbers bit for bit (FFTW_ESTIMATE is deterministic). */
    gd_error_init(&err);
    assert_int_equal(gd_spectrum_amplitude(ws, x, 64, GD_WINDOW_HANN, ref, NULL, &err), GD_OK);
    for (size_t n = 20; n < 64; n += 3)
        assert_int_equal(gd_spectrum_amplitude(ws, x, n, GD_WINDOW_FLATTOP, amp, NULL, &err),
                         GD_OK);
    assert_int_equal(gd_spectrum_amplitude(ws, x, 64, GD_WINDOW_HANN, amp, NULL, &err), GD_OK);
    assert_memory_equal(amp, ref, 33 * sizeof ref[0]);

    x[7] = NAN;
    assert_int_equal(gd_spectrum_amplitude(ws, x, 64, GD_WINDOW_RECT, amp, NULL, &err),
                     GD_ERR_INPUT);
    assert_non_null(strstr(err.message, "sample 7"));
    gd_spectrum_free(ws);
    gd_spectrum_free(NULL);
}

/* A response whose every signal is mean + sum_h A_h cos(2 pi h t/T + phi_h). */
static void fill_response(gd_response *r, size_t rows, double dt, size_t steady_begin,
                          double T, const double A[6], const double phi[6])
{
    gd_error err = {0};
    assert_int_equal(gd_response_init(r, rows, &err), GD_OK);
    r->dt_row_s = dt;
    r->steady_begin = steady_begin;
    for (size_t i = 0; i < rows; i++) {
        double t = (double)i * dt;
        r->t_s[i] = t;
        for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
            double v = 10.0 * s - 3.0;
            for (int h = 1; h <= 6; h++)
                v += (1.0 + s) * A[h - 1] * cos(2.0 * M_PI * h * t / T + phi[h - 1] + 0.1 * s);
            r->signal[s][i] = v;
        }
    }
}

static double wrap(double p)
{
    while (p > M_PI)
        p -= 2.0 * M_PI;
    while (p <= -M_PI)
        p += 2.0 * M_PI;
    return p;
}

static void test_harmonics_table(void **state)
{
    (void)state;
    const double A[6] = {1.0, 0.5, 0.2, 0.05, 0.02, 0.01};
    const double phi[6] = {0.0, 1.0, -1.0, 2.5, -3.0, 0.3};
    const double T = 40 * 1e-4; /* 40 rows per period */
    gd_response r;
    /* steady_begin = 17 rows: the window does not start on a period, so the
     * phase referral to t = 0 is exercised; 1017 rows leave 1000 = 25 periods. */
    fill_response(&r, 1017, 1e-4, 17, T, A, phi);
    gd_error err = {0};
    gd_spectrum *ws = gd_spectrum_alloc(1000, &err);
    double amp[501], phase[501];
    for (size_t wi = 0; wi < 3; wi++) {
        gd_harmonics h;
        assert_int_equal(gd_spectrum_harmonics(ws, &r, T, 40, all_windows[wi], amp, phase, &h,
                                               &err),
                         GD_OK);
        assert_int_equal(h.window.periods, 25);
        assert_int_equal(h.window.rows, 1000);
        gd_assert_rel(h.mesh_frequency_Hz, 250.0, 1e-14);
        for (int s = 0; s < GD_SIGNAL_COUNT; s++)
            for (int o = 0; o < 6; o++) {
                gd_assert_rel(h.amplitude[s][o], (1.0 + s) * A[o], 1e-10);
                gd_assert_abs(wrap(h.phase_rad[s][o] - (phi[o] + 0.1 * s)), 0.0, 1e-9);
            }
    }
    /* Keeping every signal's spectrum: the same table bit for bit, and each
     * signal's amplitudes those gd_spectrum_amplitude gives alone. */
    gd_spectrum_window win;
    assert_int_equal(gd_spectrum_steady_window(&r, T, 40, &win, &err), GD_OK);
    const double *sig[GD_SIGNAL_COUNT];
    for (int s = 0; s < GD_SIGNAL_COUNT; s++)
        sig[s] = r.signal[s] + win.begin;
    double *all = malloc(GD_SIGNAL_COUNT * 501 * sizeof *all);
    assert_non_null(all);
    gd_harmonics at, kept;
    assert_int_equal(gd_spectrum_harmonics_at(ws, sig, &win, GD_WINDOW_HANN, amp, NULL, &at,
                                              &err),
                     GD_OK);
    assert_int_equal(gd_spectrum_harmonics_keep(ws, sig, &win, GD_WINDOW_HANN, all, &kept, &err),
                     GD_OK);
    assert_memory_equal(at.amplitude, kept.amplitude, sizeof at.amplitude);
    assert_memory_equal(at.phase_rad, kept.phase_rad, sizeof at.phase_rad);
    for (int s = 0; s < GD_SIGNAL_COUNT; s++) {
        assert_int_equal(gd_spectrum_amplitude(ws, sig[s], win.rows, GD_WINDOW_HANN, amp, phase,
                                               &err),
                         GD_OK);
        assert_memory_equal(all + (size_t)s * 501, amp, 501 * sizeof *amp);
        /* The phases read at the harmonics' bins are this call's there. */
        for (int o = 0; o < 6; o++)
            gd_assert_abs(wrap(kept.phase_rad[s][o] - phase[(size_t)(o + 1) * win.periods] +
                               2.0 * M_PI * (o + 1) * 17e-4 / T),
                          0.0, 1e-12);
    }
    free(all);
    gd_response_fini(&r);

    /* A period that is not a whole number of rows (37.3): the window is
     * round(P 37.3) rows, harmonics sit within 0.01 h bins of their bins;
     * the flat-top reads them within its 0.11 % scalloping bound. */
    const double T2 = 37.3e-4;
    fill_response(&r, 3717, 1e-4, 17, T2, A, phi);
    gd_harmonics h;
    gd_spectrum *ws2 = gd_spectrum_alloc(3700, &err);
    double *amp2 = malloc(1851 * sizeof *amp2), *ph2 = malloc(1851 * sizeof *ph2);
    assert_int_equal(gd_spectrum_harmonics(ws2, &r, T2, 0, GD_WINDOW_FLATTOP, amp2, ph2, &h, &err),
                     GD_OK);
    assert_int_equal(h.window.periods, 99);
    assert_int_equal(h.window.rows, 3693);
    for (int o = 0; o < 6; o++)
        gd_assert_rel(h.amplitude[0][o], A[o], 1.2e-3);
    free(amp2);
    free(ph2);
    gd_spectrum_free(ws2);
    gd_response_fini(&r);

    /* Too short: 30 steady rows of a 40-row period. */
    fill_response(&r, 50, 1e-4, 20, T, A, phi);
    gd_error_init(&err);
    assert_int_equal(gd_spectrum_harmonics(ws, &r, T, 40, GD_WINDOW_RECT, amp, phase, &h, &err),
                     GD_ERR_INPUT);
    assert_non_null(strstr(err.message, "no whole mesh period"));
    gd_response_fini(&r);
    gd_spectrum_free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_window_names),
        cmocka_unit_test(test_window_response_matches_transform),
        cmocka_unit_test(test_exact_bins),
        cmocka_unit_test(test_parseval_rect),
        cmocka_unit_test(test_between_bins),
        cmocka_unit_test(test_errors_and_plan_reuse),
        cmocka_unit_test(test_harmonics_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
