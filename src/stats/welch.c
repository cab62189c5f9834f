/* Welch estimates of a spectral density and the chi-square quantile of their bands. */
#include <freeboard/welch.h>

#include <math.h>
#include <stdlib.h>

#include <fftw3.h>

#include <freeboard/extremes.h>
#include <freeboard/status.h>

#define PI 3.14159265358979323846
#define TWO_PI (2.0 * PI)

/* ---------------------------------------------------------------------------------------------
 * Signal tools
 * ------------------------------------------------------------------------------------------- */

int fb_welch(const double* x, long n, double dt, int segment, double* w, double* S) {
    if (segment < 8 || segment % 2 != 0 || segment > n || !(dt > 0.0)) {
        return FB_ERR_INVALID;
    }
    int N = segment, K = N / 2 + 1;
    double* buf = fftw_malloc((size_t)N * sizeof *buf);
    fftw_complex* F = fftw_malloc((size_t)K * sizeof *F);
    double* win = malloc((size_t)N * sizeof *win);
    if (buf == NULL || F == NULL || win == NULL) {
        fftw_free(buf);
        fftw_free(F);
        free(win);
        return FB_ERR_NOMEM;
    }
    fftw_plan plan = fftw_plan_dft_r2c_1d(N, buf, F, FFTW_ESTIMATE);

    /* Periodic Hann window and its power. */
    double U = 0.0;
    for (int q = 0; q < N; q++) {
        win[q] = 0.5 * (1.0 - cos(TWO_PI * q / N));
        U += win[q] * win[q];
    }
    for (int k = 0; k < K; k++) {
        w[k] = TWO_PI * k / (N * dt);
        S[k] = 0.0;
    }

    /* Segments at half overlap: mean removed, windowed, |F|^2 accumulated. */
    int segments = 0;
    for (long start = 0; start + N <= n; start += N / 2) {
        double mean = 0.0;
        for (int q = 0; q < N; q++) {
            mean += x[start + q];
        }
        mean /= N;
        for (int q = 0; q < N; q++) {
            buf[q] = (x[start + q] - mean) * win[q];
        }
        fftw_execute(plan);
        for (int k = 0; k < K; k++) {
            S[k] += F[k][0] * F[k][0] + F[k][1] * F[k][1];
        }
        segments++;
    }

    /* One-sided density in rad/s: 2 |F|^2 dt / (2 pi U), the ends counted once. */
    for (int k = 0; k < K; k++) {
        double factor = (k == 0 || k == K - 1 ? 1.0 : 2.0) * dt / (TWO_PI * U * segments);
        S[k] *= factor;
    }
    fftw_destroy_plan(plan);
    fftw_free(buf);
    fftw_free(F);
    free(win);
    return segments;
}

double fb_welch_dof(int segments) {
    if (segments <= 1) {
        return 2.0;
    }
    const double c = 0.1667; /* correlation of half-overlapping Hann segments */
    return 2.0 * segments / (1.0 + 2.0 * c * c);
}

double fb_chi2_quantile(double dof, double p) {
    /* Wilson-Hilferty: (X / k)^(1/3) is nearly normal with mean 1 - 2/(9k), variance 2/(9k). */
    double z = fb_normal_quantile(p);
    double v = 2.0 / (9.0 * dof);
    double c = 1.0 - v + z * sqrt(v);
    return dof * c * c * c;
}
