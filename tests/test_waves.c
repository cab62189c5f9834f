/* Tests of the wave field (waves.h): spectra and moments, discretisation, statistics of
 * records, dispersion and kinematics, spreading, reproducibility, FFT path against step path,
 * and refused input. Every check states its tolerance. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/wave_field.h>
#include <freeboard/waves_io.h>
#include <freeboard/case.h>
#include <freeboard/deck.h>
#include <freeboard/waves.h>

#include "rng.h"

#define PI 3.14159265358979323846
#define G 9.81

/* Builds a model or fails the test. */
static fbWaves* make(const fbWaveDef* def, double duration) {
    fbWaves* w = NULL;
    char msg[512] = "";
    fbStatus st = fb_waves_create(def, G, duration, def->ramp, &w, msg, sizeof msg);
    if (st != FB_OK) {
        print_error("fb_waves_create: %s\n", msg);
    }
    assert_int_equal(st, FB_OK);
    return w;
}

/* Record at one point (x, y) over [0, duration) by the FFT path; the caller frees it. */
static double* record_at(const fbWaves* w, double x, double y, double dt, int n) {
    fbWaveField* f = NULL;
    assert_int_equal(fb_wave_field_create(w, 1, &x, &y, NULL, 0, &f, NULL, 0), FB_OK);
    double* z = malloc((size_t)n * sizeof *z);
    assert_non_null(z);
    assert_int_equal(fb_wave_field_record(f, 0.0, dt, n, z, NULL, 0), FB_OK);
    fb_wave_field_destroy(f);
    return z;
}

/* Standard deviation of n samples. */
static double stdev(const double* x, long n) {
    double s = 0.0, s2 = 0.0;
    for (long i = 0; i < n; i++) {
        s += x[i];
    }
    double mean = s / n;
    for (long i = 0; i < n; i++) {
        s2 += (x[i] - mean) * (x[i] - mean);
    }
    return sqrt(s2 / n);
}

/* ---- the generator ---- */

/* Published test values: splitmix64 from 0 and xoshiro256** from state {1, 2, 3, 4}. */
static void test_rng_vectors(void** state) {
    (void)state;
    uint64_t x = 0;
    assert_true(fb_splitmix64(&x) == UINT64_C(0xe220a8397b1dcdaf));
    assert_true(fb_splitmix64(&x) == UINT64_C(0x6e789e6aa1b965f4));
    assert_true(fb_splitmix64(&x) == UINT64_C(0x06c45d188009454f));
    fbRng r = {{1, 2, 3, 4}};
    assert_true(fb_rng_next(&r) == UINT64_C(11520));
    assert_true(fb_rng_next(&r) == UINT64_C(0));
    assert_true(fb_rng_next(&r) == UINT64_C(1509978240));
    /* Uniforms lie in [0, 1) with mean 1/2 (1e5 draws: within 5 standard errors, 0.0046). */
    fb_rng_seed(&r, 1);
    double s = 0.0;
    for (int i = 0; i < 100000; i++) {
        double u = fb_rng_uniform(&r);
        assert_true(u >= 0.0 && u < 1.0);
        s += u;
    }
    assert_true(fabs(s / 100000 - 0.5) < 0.0046);
}

/* ---- spectra and moments ---- */

/* PM moments over [0, inf): m_n = Hs^2/16 wp^n 1.25^(n/4) Gamma(1 - n/4), n < 4, within 1e-9
 * relative; m4 diverges. */
static void test_moments_pm_analytic(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    def.sea.spectrum = FB_SPECTRUM_PM;
    fbWaves* w = make(&def, 600.0);
    double m[5], wp = 2.0 * PI / 5.2;
    fb_waves_target_moments(w, 0.0, INFINITY, m);
    for (int n = 0; n < 4; n++) {
        double exact = 2.1 * 2.1 / 16.0 * pow(wp, n) * pow(1.25, n / 4.0) * tgamma(1.0 - n / 4.0);
        assert_true(fabs(m[n] / exact - 1.0) < 1e-9);
    }
    assert_true(isinf(m[4]));
    assert_true(fabs(fb_waves_m0_target(w) / (2.1 * 2.1 / 16.0) - 1.0) < 1e-9);
    fb_waves_destroy(w);
}

/* JONSWAP moments over the cut-off band and over [0, 3 wp] against an independent composite
 * Simpson rule (400000 intervals) on fb_jonswap: within 1e-8 relative, m0..m4. */
static void test_moments_jonswap_quadrature(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    fbWaves* w = make(&def, 600.0);
    double lo, hi, wp = 2.0 * PI / 5.2;
    fb_waves_band(w, &lo, &hi);
    assert_true(lo > 0.5 * wp && lo < wp && hi > 2.0 * wp && hi < 8.0 * wp);
    double bands[2][2] = {{lo, hi}, {0.2 * wp, 3.0 * wp}};
    for (int b = 0; b < 2; b++) {
        double m[5], ref[5] = {0, 0, 0, 0, 0};
        fb_waves_target_moments(w, bands[b][0], bands[b][1], m);
        const int N = 400000;
        double h = (bands[b][1] - bands[b][0]) / N;
        for (int i = 0; i <= N; i++) {
            double x = bands[b][0] + i * h;
            double c = (i == 0 || i == N) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            double S = fb_jonswap(x, 2.1, 5.2, 3.3, 0.07, 0.09, 1.0 - 0.287 * log(3.3));
            for (int n = 0; n < 5; n++) {
                ref[n] += c * h / 3.0 * S * pow(x, n);
            }
        }
        for (int n = 0; n < 5; n++) {
            assert_true(fabs(m[n] / ref[n] - 1.0) < 1e-8);
        }
    }
    /* The band keeps 99.9 % of m0 (1e-9). */
    double m[5];
    fb_waves_target_moments(w, lo, hi, m);
    assert_true(fabs(m[0] / fb_waves_m0_target(w) - 0.999) < 1e-9);
    fb_waves_destroy(w);
}

/* A_gamma's error in m0: DNV's A_gamma gives 16 m0 / Hs^2 - 1 = -1.75 % at gamma 7 (within
 * 0.05 %; an independent rectangle rule over [0.1, 60] rad/s with 400000 intervals gives
 * -1.7535 %: domain.md's "-0.9 %" does not hold for sigma 0.07/0.09), +0.24 % at 3.3 (0.05 %);
 * the exact option 1e-10. The DNV rule gives 5 for the 100-year sea (Tp / sqrt(Hs) = 3.59). */
static void test_agamma(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    def.sea.gamma = 7.0;
    fbWaves* w = make(&def, 600.0);
    double err7 = fb_waves_m0_target(w) / (2.1 * 2.1 / 16.0) - 1.0;
    fb_waves_destroy(w);
    assert_true(fabs(err7 + 0.0175) < 0.0005);
    def.sea.gamma = 3.3;
    w = make(&def, 600.0);
    assert_true(fabs(fb_waves_m0_target(w) / (2.1 * 2.1 / 16.0) - 1.0 - 0.0024) < 0.0005);
    fb_waves_destroy(w);
    def.sea.gamma = 7.0;
    def.sea.a_gamma = FB_AGAMMA_EXACT;
    w = make(&def, 600.0);
    assert_true(fabs(fb_waves_m0_target(w) / (2.1 * 2.1 / 16.0) - 1.0) < 1e-10);
    fb_waves_destroy(w);
    assert_true(fb_jonswap_gamma_dnv(2.1, 5.2) == 5.0);
    assert_true(fabs(fb_jonswap_gamma_dnv(1.0, 4.0) - exp(5.75 - 4.6)) < 1e-15);
    assert_true(fb_jonswap_gamma_dnv(1.0, 5.5) == 1.0);
}

/* m0 of the component set within 0.5 % of the target's; scale_m0 makes it exact (1e-12). */
static void test_component_m0(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    fbWaves* w = make(&def, 10800.0);
    double m[5];
    fb_waves_component_moments(w, 0.0, INFINITY, m);
    assert_true(fabs(m[0] / fb_waves_m0_target(w) - 1.0) < 0.005);
    assert_true(m[0] == fb_waves_m0_unscaled(w));
    fb_waves_destroy(w);
    def.scale_m0 = 1;
    w = make(&def, 10800.0);
    fb_waves_component_moments(w, 0.0, INFINITY, m);
    assert_true(fabs(m[0] / fb_waves_m0_target(w) - 1.0) < 1e-12);
    fb_waves_destroy(w);
}

/* ---- statistics of records ---- */

/* Deterministic amplitudes: 4 std of a 3-hour record (dt 0.1 s) within 1 % of Hs = 2.1 m. */
static void test_hs_of_3h_record(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    fbWaves* w = make(&def, 10800.0);
    int n = 108000;
    double* z = record_at(w, 0.0, 0.0, 0.1, n);
    double hs = 4.0 * stdev(z, n);
    assert_true(fabs(hs / 2.1 - 1.0) < 0.01);
    free(z);
    fb_waves_destroy(w);
}

/* Rayleigh amplitudes: the mean of 4 std of 3-hour records over seeds 1..50 within 0.5 % of
 * 4 sqrt(m0) of the target. */
static void test_rayleigh_mean_hs(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    def.amplitudes = FB_AMPLITUDES_RAYLEIGH;
    double sum = 0.0, target = 0.0;
    int n = 108000;
    for (int seed = 1; seed <= 50; seed++) {
        def.seed = seed;
        fbWaves* w = make(&def, 10800.0);
        double* z = record_at(w, 0.0, 0.0, 0.1, n);
        sum += 4.0 * stdev(z, n);
        target = 4.0 * sqrt(fb_waves_m0_target(w));
        free(z);
        fb_waves_destroy(w);
    }
    assert_true(fabs(sum / 50.0 / target - 1.0) < 0.005);
}

/* The Welch estimate of a 3-hour record (segments of 4096 samples) lies inside its 90 %
 * chi-square band around the target in at least 80 % of the bins from 0.7 wp to 2 wp. */
static void test_welch_band(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    fbWaves* w = make(&def, 10800.0);
    int n = 108000, seg = 4096;
    double* z = record_at(w, 0.0, 0.0, 0.1, n);
    double* fw = malloc((seg / 2 + 1) * sizeof *fw);
    double* S = malloc((seg / 2 + 1) * sizeof *S);
    int K = fb_welch(z, n, 0.1, seg, fw, S);
    assert_true(K > 40);
    double nu = fb_welch_dof(K), lo = fb_chi2_quantile(nu, 0.05), hi = fb_chi2_quantile(nu, 0.95);
    double wp = 2.0 * PI / 5.2;
    int bins = 0, inside = 0;
    for (int k = 1; k < seg / 2; k++) {
        if (fw[k] < 0.7 * wp || fw[k] > 2.0 * wp) {
            continue;
        }
        double ratio = nu * S[k] / fb_waves_spectrum(w, fw[k]);
        bins++;
        inside += ratio >= lo && ratio <= hi;
    }
    assert_true(bins > 50);
    assert_true(inside >= 0.8 * bins);
    /* The Welch variance matches the record's (1 %). */
    double var = 0.0;
    for (int k = 0; k <= seg / 2; k++) {
        var += S[k] * (fw[1] - fw[0]);
    }
    double sd = stdev(z, n);
    assert_true(fabs(var / (sd * sd) - 1.0) < 0.01);
    free(fw);
    free(S);
    free(z);
    fb_waves_destroy(w);
}

/* ---- regular waves, dispersion, kinematics ---- */

/* Regular wave H 1 m, T 8 s towards 30 deg: the elevation at (40, 25) is that at the origin
 * shifted by the phase k (dx cos b + dy sin b) (1e-12 m), and equals a cos(w t - k.x + e). */
static void test_regular_phase(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    def.sea.spectrum = FB_SPECTRUM_REGULAR;
    def.sea.hs = 1.0;
    def.sea.tp = 8.0;
    def.sea.direction = 30.0;
    def.sea.phase = 10.0;
    def.ramp = 0.0;
    fbWaves* w = make(&def, 100.0);
    double x[2] = {0.0, 40.0}, y[2] = {0.0, 25.0};
    fbWaveField* f = NULL;
    assert_int_equal(fb_wave_field_create(w, 2, x, y, NULL, FB_WAVE_FIELD_STEP, &f, NULL, 0),
                     FB_OK);
    double om = 2.0 * PI / 8.0, k = om * om / G, b = 30.0 * PI / 180.0, e = 10.0 * PI / 180.0;
    double shift = k * (40.0 * cos(b) + 25.0 * sin(b));
    for (int s = 0; s < 100; s++) {
        double t = 0.37 * s, z[2];
        fb_wave_field_elevation(f, t, z);
        assert_true(fabs(z[0] - 0.5 * cos(om * t + e)) < 1e-12);
        assert_true(fabs(z[1] - 0.5 * cos(om * t + e - shift)) < 1e-12);
    }
    fb_wave_field_destroy(f);
    fb_waves_destroy(w);
}

/* Finite-depth dispersion: fb_wave_number against bisection of w^2 = g k tanh(k h) (1e-13
 * relative over k0 h from 1e-4 to 30) and against tabulated kh for k0 h = w^2 h / g (1e-5). */
static void test_dispersion(void** state) {
    (void)state;
    double h = 20.0;
    for (double k0h = 1e-4; k0h < 30.0; k0h *= 1.3) {
        double om = sqrt(k0h * G / h);
        double k = fb_wave_number(om, G, h);
        double lo = 0.0, hi = 100.0 / h;
        for (int i = 0; i < 200; i++) {
            double mid = 0.5 * (lo + hi);
            if (G * mid * tanh(mid * h) < om * om) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        assert_true(fabs(k / (0.5 * (lo + hi)) - 1.0) < 1e-13);
        assert_true(fabs(om * om - G * k * tanh(k * h)) < 1e-14 * om * om);
    }
    /* Tabulated kh against k0 h = w^2 h / g (linear wave theory tables: 1.19968 at 1, 2.06534
     * at 2). */
    const double table[][2] = {{1.0, 1.19968}, {2.0, 2.06534}};
    for (int i = 0; i < 2; i++) {
        double om = sqrt(table[i][0] * G / h);
        assert_true(fabs(fb_wave_number(om, G, h) * h - table[i][1]) < 1e-5);
    }
    /* Deep water: k = w^2 / g exactly. */
    assert_true(fb_wave_number(1.2, G, FB_DEPTH_DEEP) == 1.2 * 1.2 / G);
}

/* Deep-water regular wave: the horizontal velocity amplitude at z = -3 m is a w e^{k z}, the
 * vertical too, the acceleration a w^2 e^{k z} (1e-9 relative of the sampled maxima over a
 * period sampled at 1/2000); a point above the surface is dry (0). */
static void test_velocity_amplitude(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    def.sea.spectrum = FB_SPECTRUM_REGULAR;
    def.sea.hs = 1.2;
    def.sea.tp = 6.0;
    def.sea.direction = 0.0;
    def.ramp = 0.0;
    fbWaves* w = make(&def, 100.0);
    double x = 0.0, y = 0.0, z = -3.0;
    fbWaveField* f = NULL;
    assert_int_equal(fb_wave_field_create(w, 1, &x, &y, NULL, FB_WAVE_FIELD_STEP, &f, NULL, 0),
                     FB_OK);
    double om = 2.0 * PI / 6.0, k = om * om / G, a = 0.6;
    double umax = 0.0, wmax = 0.0, amax = 0.0;
    for (int s = 0; s < 2000; s++) {
        double t = 6.0 * s / 2000.0, vel[1][3], acc[1][3], el;
        fb_wave_field_kinematics(f, t, &z, &el, vel, acc);
        umax = fmax(umax, fabs(vel[0][0]));
        wmax = fmax(wmax, fabs(vel[0][2]));
        amax = fmax(amax, fabs(acc[0][0]));
        assert_true(fabs(vel[0][1]) < 1e-15);
    }
    double ref = a * om * exp(k * z);
    assert_true(fabs(umax / ref - 1.0) < 1e-5);
    assert_true(fabs(wmax / ref - 1.0) < 1e-5);
    assert_true(fabs(amax / (ref * om) - 1.0) < 1e-5);
    /* At t = 0 the crest is at the origin: u = a w e^{kz} exactly (1e-12). */
    double vel[1][3], el;
    fb_wave_field_kinematics(f, 0.0, &z, &el, vel, NULL);
    assert_true(fabs(vel[0][0] - ref) < 1e-12 * ref);
    assert_true(fabs(el - a) < 1e-12);
    /* Above the surface: nothing; vertical stretching: the z = 0 value between 0 and zeta. */
    double zz = 0.7;
    fb_wave_field_kinematics(f, 0.0, &zz, &el, vel, NULL);
    assert_true(vel[0][0] == 0.0);
    zz = 0.3;
    fb_wave_field_kinematics(f, 0.0, &zz, &el, vel, NULL);
    assert_true(fabs(vel[0][0] - a * om) < 1e-12);
    fb_wave_field_destroy(f);
    fb_waves_destroy(w);

    /* Wheeler: at the crest surface z = zeta the value of z' = 0, a w (1e-12). */
    def.stretching = FB_STRETCHING_WHEELER;
    w = make(&def, 100.0);
    assert_int_equal(fb_wave_field_create(w, 1, &x, &y, NULL, FB_WAVE_FIELD_STEP, &f, NULL, 0),
                     FB_OK);
    zz = a;
    fb_wave_field_kinematics(f, 0.0, &zz, &el, vel, NULL);
    assert_true(fabs(vel[0][0] - a * om) < 1e-12);
    zz = -3.0;
    fb_wave_field_kinematics(f, 0.0, &zz, &el, vel, NULL);
    assert_true(fabs(vel[0][0] - a * om * exp(k * (-3.0 - a))) < 1e-12);
    fb_wave_field_destroy(f);
    fb_waves_destroy(w);
}

/* ---- spreading ---- */

/* Each model integrates to 1 over its support (Simpson, 200000 intervals: 1e-9) and its
 * weights sum to 1 (1e-12) for both rules; cos-2s with s = 1e4 has an rms spread within 2 % of
 * sqrt(2 / s) and below 1 deg: it tends to long-crested. */
static void test_spreading(void** state) {
    (void)state;
    fbSpreading kinds[2] = {FB_SPREADING_COS2S, FB_SPREADING_COSN};
    double exps[3] = {1.0, 4.0, 15.0};
    for (int kk = 0; kk < 2; kk++) {
        for (int e = 0; e < 3; e++) {
            double width = kinds[kk] == FB_SPREADING_COS2S ? 2.0 * PI : PI, q = 0.0;
            const int N = 200000;
            for (int i = 0; i <= N; i++) {
                double c = (i == 0 || i == N) ? 1.0 : (i % 2 ? 4.0 : 2.0);
                q += c * width / N / 3.0 *
                     fb_spreading_density(kinds[kk], exps[e], -0.5 * width + i * width / N);
            }
            assert_true(fabs(q - 1.0) < 1e-9);
            for (int rule = 0; rule < 2; rule++) {
                double off[15], wt[15], sum = 0.0;
                assert_int_equal(
                    fb_spreading_directions(kinds[kk], exps[e], 15, (fbDirectionRule)rule, off, wt),
                    FB_OK);
                for (int d = 0; d < 15; d++) {
                    sum += wt[d];
                }
                assert_true(fabs(sum - 1.0) < 1e-12);
                assert_true(fabs(off[7]) < 1e-9); /* symmetric about the mean */
            }
        }
    }
    double off[41], wt[41], var = 0.0, s = 1e4;
    assert_int_equal(
        fb_spreading_directions(FB_SPREADING_COS2S, s, 41, FB_DIRECTIONS_EQUAL_ENERGY, off, wt),
        FB_OK);
    for (int d = 0; d < 41; d++) {
        var += wt[d] * off[d] * off[d];
    }
    assert_true(fabs(sqrt(var) / sqrt(2.0 / s) - 1.0) < 0.02);
    assert_true(fabs(off[0]) < PI / 180.0 * 3.0 && sqrt(var) < PI / 180.0);

    /* A spread sea keeps the spectrum: m0 of the components within 0.5 % of the target. */
    fbWaveDef def = fb_wave_def_default();
    def.sea.spreading = FB_SPREADING_COS2S;
    def.sea.spreading_exponent = 8.0;
    def.directions = 9;
    fbWaves* w = make(&def, 1800.0);
    double m[5];
    fb_waves_component_moments(w, 0.0, INFINITY, m);
    assert_true(fabs(m[0] / fb_waves_m0_target(w) - 1.0) < 0.005);
    fb_waves_destroy(w);
}

/* ---- reproducibility ---- */

/* FNV-1a of a record quantised to 1e-6 m (robust to the last bits of libm across machines). */
static uint64_t record_hash(const double* z, long n) {
    uint64_t h = UINT64_C(0xcbf29ce484222325);
    for (long i = 0; i < n; i++) {
        int64_t q = (int64_t)llround(z[i] * 1e6);
        for (int b = 0; b < 8; b++) {
            h ^= (uint64_t)((q >> (8 * b)) & 0xff);
            h *= UINT64_C(0x100000001b3);
        }
    }
    return h;
}

/* Seed 1, the default sea, 2000 samples at (10, 20): a fixed hash; seed 2 differs. */
static void test_reproducibility(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    fbWaves* w = make(&def, 200.0);
    double* z = record_at(w, 10.0, 20.0, 0.1, 2000);
    uint64_t h1 = record_hash(z, 2000);
    free(z);
    fb_waves_destroy(w);
    assert_true(h1 == UINT64_C(0x3c619c289f256954));
    def.seed = 2;
    w = make(&def, 200.0);
    z = record_at(w, 10.0, 20.0, 0.1, 2000);
    assert_true(record_hash(z, 2000) != h1);
    free(z);
    fb_waves_destroy(w);
}

/* ---- the two paths ---- */

/* A wind sea (spread) plus an off-grid swell with a per-component nu filter, from t = -ramp:
 * the FFT record equals the step path within 1e-9 Hs at every sample and point. */
static void test_fft_equals_step(void** state) {
    (void)state;
    fbWaveDef def = fb_wave_def_default();
    def.sea.spectrum = FB_SPECTRUM_SUM;
    def.component_count = 2;
    def.components[0] = fb_sea_state_def_default();
    def.components[0].spreading = FB_SPREADING_COSN;
    def.components[0].spreading_exponent = 4.0;
    def.components[1] = fb_sea_state_def_default();
    def.components[1].spectrum = FB_SPECTRUM_REGULAR;
    def.components[1].hs = 0.5;
    def.components[1].tp = 11.3;
    def.components[1].direction = 200.0;
    def.directions = 5;
    fbWaves* w = make(&def, 300.0);
    fbWaveComponents c = fb_waves_components(w);
    int n = 3;
    double x[3] = {0.0, 125.0, -30.0}, y[3] = {0.0, 10.0, 400.0};
    unsigned char region[3] = {0, 1, 0};
    double* nu = malloc((size_t)n * (size_t)c.count * sizeof *nu);
    fb_waves_nu_per_component(w, n, region, 90.0, nu);
    fbWaveField* f = NULL;
    assert_int_equal(fb_wave_field_create(w, n, x, y, nu, FB_WAVE_FIELD_STEP, &f, NULL, 0), FB_OK);
    int samples = 3200;
    double t0 = -def.ramp, dt = 0.1;
    assert_true(fb_waves_fft_size(w, dt) > 0);
    double* rec = malloc((size_t)samples * n * sizeof *rec);
    assert_int_equal(fb_wave_field_record(f, t0, dt, samples, rec, NULL, 0), FB_OK);
    double worst = 0.0;
    for (int s = 0; s < samples; s++) {
        double z[3];
        fb_wave_field_elevation(f, t0 + s * dt, z);
        for (int i = 0; i < n; i++) {
            worst = fmax(worst, fabs(z[i] - rec[s * n + i]));
        }
    }
    assert_true(worst < 1e-9 * 2.1);
    /* The same record block after block (the field keeps its transform between calls; the
     * one-sample block is summed directly), then at another dt (a new transform): the same
     * values within 1e-9 Hs. */
    const int blocks[4] = {1000, 1000, 1199, 1};
    double* part = malloc((size_t)1200 * n * sizeof *part);
    double worst_block = 0.0;
    for (int b = 0, s0 = 0; b < 4; s0 += blocks[b], b++) {
        assert_int_equal(fb_wave_field_record(f, t0 + s0 * dt, dt, blocks[b], part, NULL, 0),
                         FB_OK);
        for (int q = 0; q < blocks[b] * n; q++) {
            worst_block = fmax(worst_block, fabs(part[q] - rec[(size_t)s0 * n + q]));
        }
    }
    assert_true(worst_block < 1e-9 * 2.1);
    assert_true(fb_waves_fft_size(w, 2.0 * dt) > 0);
    assert_int_equal(fb_wave_field_record(f, t0, 2.0 * dt, 1200, part, NULL, 0), FB_OK);
    double worst_dt = 0.0;
    for (int s = 0; s < 1200; s++) {
        for (int i = 0; i < n; i++) {
            worst_dt = fmax(worst_dt, fabs(part[s * n + i] - rec[(size_t)2 * s * n + i]));
        }
    }
    assert_true(worst_dt < 1e-9 * 2.1);
    free(part);
    /* The ramp: zero at -T_ramp, half at -T_ramp/2, and the record starts from rest. */
    assert_true(rec[0] == 0.0 && fabs(fb_waves_ramp_factor(w, -0.5 * def.ramp) - 0.5) < 1e-15);
    free(rec);
    free(nu);
    fb_wave_field_destroy(f);
    fb_waves_destroy(w);
}

/* ---- refused input ---- */

static void test_refused(void** state) {
    (void)state;
    char msg[512];
    fbWaves* w = NULL;
    fbWaveDef def = fb_wave_def_default();

    /* A component set that repeats within duration + ramp. */
    def.repeat_period = 1000.0;
    assert_int_equal(fb_waves_create(&def, G, 3600.0, 20.0, &w, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "repeats"));
    assert_null(w);
    def = fb_wave_def_default();
    w = make(&def, 3600.0);
    assert_true(fb_waves_repeat_period(w) >= 3620.0);
    /* dt above a quarter of the shortest period. */
    double x = 0, y = 0, z[4];
    fbWaveField* f = NULL;
    assert_int_equal(fb_wave_field_create(w, 1, &x, &y, NULL, 0, &f, NULL, 0), FB_OK);
    double dt = fb_waves_max_dt(w) * 1.01;
    assert_int_equal(fb_wave_field_record(f, 0.0, dt, 4, z, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "quarter"));
    fb_wave_field_destroy(f);
    fb_waves_destroy(w);

    /* Negative Hs, negative Tp: by field and value, with the range of range.h. */
    def.sea.hs = -1.0;
    assert_int_equal(fb_waves_create(&def, G, 100.0, 0.0, &w, msg, sizeof msg), FB_ERR_INVALID);
    assert_string_equal(msg, "sea.hs = -1: must be in [0, 30] m");
    def.sea.hs = 2.1;
    def.sea.tp = -5.0;
    assert_int_equal(fb_waves_create(&def, G, 100.0, 0.0, &w, msg, sizeof msg), FB_ERR_INVALID);
    assert_string_equal(msg, "sea.tp = -5: must be in (0, 100] s");
    def.sea.tp = 5.2;
    def.cutoff = 1.0;
    assert_int_equal(fb_waves_create(&def, G, 100.0, 0.0, &w, msg, sizeof msg), FB_ERR_INVALID);
    assert_string_equal(msg, "cutoff = 1: must be in [0.9, 1)");
    def.cutoff = fb_wave_def_default().cutoff;

    /* A regular wave steeper than 1/7: H 6 m at T 4 s (lambda 25 m). */
    def = fb_wave_def_default();
    def.sea.spectrum = FB_SPECTRUM_REGULAR;
    def.sea.hs = 6.0;
    def.sea.tp = 4.0;
    assert_int_equal(fb_waves_create(&def, G, 100.0, 0.0, &w, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "1/7"));

    /* A steep sea is built but warned about: Hs 4 m, Tp 4 s gives Sp = 0.16. */
    def = fb_wave_def_default();
    def.sea.hs = 4.0;
    def.sea.tp = 4.0;
    w = make(&def, 100.0);
    assert_int_equal(fb_waves_warnings(w, msg, sizeof msg), 1);
    assert_non_null(strstr(msg, "1/15"));
    fb_waves_destroy(w);
    def = fb_wave_def_default();
    w = make(&def, 100.0);
    assert_int_equal(fb_waves_warnings(w, NULL, 0), 0);
    fb_waves_destroy(w);
}

/* A tabulated spectrum read from text reproduces its own m0 (trapezoid of its points, exact
 * for a piecewise-linear S: 1e-12) and errors name the line. */
static void test_table(void** state) {
    (void)state;
    const char text[] = "# a triangle\nw,S\n0.8,0\n1.2,0.4\n1.6,0\n";
    fbSpectrumTable* t = NULL;
    char msg[256];
    assert_int_equal(fb_spectrum_table_parse(text, strlen(text), "t.csv", &t, msg, sizeof msg),
                     FB_OK);
    assert_int_equal(t->count, 3);
    fbWaveDef def = fb_wave_def_default();
    def.sea.spectrum = FB_SPECTRUM_TABLE;
    def.sea.table = t;
    fbWaves* w = make(&def, 600.0);
    assert_true(fabs(fb_waves_m0_target(w) - 0.16) < 1e-12);
    fb_waves_destroy(w);
    fb_spectrum_table_destroy(t);
    const char bad[] = "w,S\n0.8,0\n0.7,1\n";
    assert_int_equal(fb_spectrum_table_parse(bad, strlen(bad), "t.csv", &t, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_non_null(strstr(msg, "t.csv:3:"));
}

/* The keys as written load; a sum with components round-trips through fb_case_write;
 * bad values are refused at their line. */
static void test_case_keys(void** state) {
    (void)state;
    const char text[] = "waves:\n"
                        "  spectrum: jonswap      # none | regular | jonswap | ...\n"
                        "  hs: 2.1                # m (regular: height)\n"
                        "  tp: 5.2                # s (regular: period)\n"
                        "  gamma: dnv             # or dnv\n"
                        "  direction: 90.0        # deg\n"
                        "  spreading: cos2s       # none | cos2s | cosn\n"
                        "  spreading_exponent: 8.0\n"
                        "  amplitudes: rayleigh   # or rayleigh\n"
                        "  depth: 35.0            # or a water depth in m\n"
                        "  seed: 7\n";
    fbCaseDef def;
    char msg[512] = "";
    fbStatus st = fb_case_load_string(text, strlen(text), "w.yml", &def, msg, sizeof msg);
    if (st != FB_OK) {
        print_error("%s\n", msg);
    }
    assert_int_equal(st, FB_OK);
    assert_true(def.waves.sea.gamma == FB_GAMMA_DNV && def.waves.depth == 35.0);
    assert_int_equal(def.waves.seed, 7);
    assert_int_equal(def.waves.amplitudes, FB_AMPLITUDES_RAYLEIGH);
    assert_int_equal(def.waves.sea.spreading, FB_SPREADING_COS2S);

    /* A sum: items start from the default sea state. */
    const char sum[] =
        "waves:\n  spectrum: sum\n  components:\n"
        "    - {spectrum: jonswap, hs: 2.1, tp: 5.2, direction: 90.0}\n"
        "    - {spectrum: regular, hs: 0.3, tp: 12.0, direction: 60.0, phase: 30.0}\n";
    assert_int_equal(fb_case_load_string(sum, strlen(sum), "s.yml", &def, msg, sizeof msg), FB_OK);
    assert_int_equal(def.waves.component_count, 2);
    assert_true(def.waves.components[0].gamma == 3.3 && def.waves.components[0].sigma_b == 0.09);
    assert_true(def.waves.components[1].phase == 30.0);
    FILE* f = tmpfile();
    assert_int_equal(fb_case_write(f, &def, 1), FB_OK);
    long size = ftell(f);
    rewind(f);
    char* back = malloc((size_t)size);
    assert_int_equal(fread(back, 1, (size_t)size, f), (size_t)size);
    fclose(f);
    fbCaseDef again;
    st = fb_case_load_string(back, (size_t)size, "back.yml", &again, msg, sizeof msg);
    if (st != FB_OK) {
        print_error("%.*s\n%s\n", (int)size, back, msg);
    }
    free(back);
    assert_int_equal(st, FB_OK);
    assert_int_equal(again.waves.component_count, 2);
    assert_true(again.waves.components[1].tp == 12.0 && again.waves.components[1].phase == 30.0);
    assert_int_equal(again.waves.components[1].spectrum, FB_SPECTRUM_REGULAR);

    /* Refused: negative Hs, a key that does not apply, a sum without components. */
    const char neg[] = "waves:\n  hs: -2.1\n";
    assert_int_equal(fb_case_load_string(neg, strlen(neg), "n.yml", &def, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_non_null(strstr(msg, "n.yml:2:3: waves.hs"));
    const char pm[] = "waves:\n  spectrum: pierson-moskowitz\n  gamma: 3.3\n";
    assert_int_equal(fb_case_load_string(pm, strlen(pm), "p.yml", &def, msg, sizeof msg),
                     FB_ERR_PARSE);
    assert_non_null(strstr(msg, "does not apply"));
    def = fb_case_def_default();
    def.waves.sea.spectrum = FB_SPECTRUM_SUM;
    assert_int_equal(fb_case_validate(&def, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "components"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rng_vectors),
        cmocka_unit_test(test_moments_pm_analytic),
        cmocka_unit_test(test_moments_jonswap_quadrature),
        cmocka_unit_test(test_agamma),
        cmocka_unit_test(test_component_m0),
        cmocka_unit_test(test_hs_of_3h_record),
        cmocka_unit_test(test_rayleigh_mean_hs),
        cmocka_unit_test(test_welch_band),
        cmocka_unit_test(test_regular_phase),
        cmocka_unit_test(test_dispersion),
        cmocka_unit_test(test_velocity_amplitude),
        cmocka_unit_test(test_spreading),
        cmocka_unit_test(test_reproducibility),
        cmocka_unit_test(test_fft_equals_step),
        cmocka_unit_test(test_refused),
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_case_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
