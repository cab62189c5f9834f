/* Harmonic-fit throughput: a 10-million-sample force signal fitted both ways (least squares of
 * the mean and 3 harmonics with standard errors, and the report's method) on one core, against
 * the target of 0.5 s. Usage: bench_harmonic [samples, default 10000000]. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <freeboard/harmonic.h>

#include "bench_common.h"

int main(int argc, char** argv) {
    long n = argc > 1 ? atol(argv[1]) : 10000000L;
    const double target = 0.5, T = 15.0, w = 2.0 * 3.14159265358979323846 / T, dt = 0.01;
    double* t = malloc((size_t)n * sizeof *t);
    double* f = malloc((size_t)n * sizeof *f);
    if (n < 1000 || !t || !f) {
        fprintf(stderr, "bench_harmonic: need at least 1000 samples and the memory for them\n");
        return 1;
    }

    /* The report's KC 4 force with a second harmonic, sampled every 0.01 s. */
    for (long i = 0; i < n; i++) {
        t[i] = i * dt;
        f[i] = 7.3e6 * cos(w * t[i] - 0.0667) + 6.5e4 * cos(2.0 * w * t[i] + 0.7);
    }
    fbHarmonicDef d = fb_harmonic_def_default();
    d.period = T;
    d.velocity = 3.97;
    d.displaced_mass = 3803e3;
    d.ramp = 7.5;

    /* Best of three fits. */
    fbHarmonicFit ls, rep;
    char msg[256];
    double best = INFINITY;
    for (int r = 0; r < 3; r++) {
        double t0 = now();
        if (fb_harmonic_fit(&d, t, f, n, &ls, &rep, msg, sizeof msg) != FB_OK) {
            fprintf(stderr, "bench_harmonic: %s\n", msg);
            return 1;
        }
        double el = now() - t0;
        best = el < best ? el : best;
    }
    printf("bench_harmonic: fb_harmonic_fit of %ld samples (%d periods, K = %d, both methods), "
           "one core\n",
           n, ls.periods_used, ls.harmonics);
    printf("  time %.3f s (best of 3), %.1f million samples/s; target %.2f s: ratio %.2f "
           "(< 1 meets it)\n",
           best, n / best / 1e6, target, best / target);
    printf("  check: A %.2f t, B %.2f kN s/m\n", ls.added_mass / 1e3, ls.damping / 1e3);
    free(t);
    free(f);
    return 0;
}
