/* Benchmark of the wave field: the elevation at 400 points (10 pontoons of 40 deck cells) for
 * 3 hours at 10 Hz by the FFT path, and at 1600 points; CPU time and peak memory, one core.
 * Target (issue 3): 400 points within 2 s; memory linear in points and bounded in duration.
 * Blocked runs (output memory points x rows; one transform over the repeat period per point per
 * block, so time grows with duration x blocks) in 30-minute and 1-hour blocks, a 6-hour record
 * in 30-minute blocks (memory unchanged but for the repeat period's scratch), then whole
 * records (output memory points x samples). Peak memory (getrusage) is monotone over the run,
 * so the smaller runs go first. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include <freeboard/wave_field.h>
#include <freeboard/waves.h>

#include "bench_common.h"

/* Wall-clock seconds. */
/* CPU seconds of this process: the figure judged, as other work on the machine inflates the
 * wall time. */
static double cpu(void) {
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Peak resident memory so far [MiB]. */
static double peak_mib(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0;
}

/* Generates the record at `points` cells in blocks of `rows` samples; returns CPU seconds and
 * the wall seconds in *wall. */
static double run(const fbWaves* waves, int pontoons, int cells, long samples, long rows, double dt,
                  double* checksum, double* wall) {
    int n = pontoons * cells;
    double* x = malloc((size_t)n * sizeof *x);
    double* y = malloc((size_t)n * sizeof *y);
    /* Pontoons every 125 m along the bridge (global x), cells along each pontoon's 53 m axis. */
    for (int p = 0; p < pontoons; p++) {
        for (int c = 0; c < cells; c++) {
            x[p * cells + c] = 125.0 * p;
            y[p * cells + c] = -26.5 + (c + 0.5) * 53.0 / cells;
        }
    }
    double* out = malloc((size_t)rows * (size_t)n * sizeof *out);
    fbWaveField* field = NULL;
    double t0 = now(), c0 = cpu(), sum = 0.0;
    if (!x || !y || !out ||
        fb_wave_field_create(waves, n, x, y, NULL, 0, &field, NULL, 0) != FB_OK) {
        fprintf(stderr, "bench_waves: setup failed\n");
        exit(1);
    }
    for (long s0 = 0; s0 < samples; s0 += rows) {
        int count = (int)(samples - s0 < rows ? samples - s0 : rows);
        if (fb_wave_field_record(field, s0 * dt, dt, count, out, NULL, 0) != FB_OK) {
            fprintf(stderr, "bench_waves: record failed\n");
            exit(1);
        }
        sum += out[(size_t)(count - 1) * (size_t)n];
    }
    double elapsed = cpu() - c0;
    *wall = now() - t0;
    *checksum = sum;
    fb_wave_field_destroy(field);
    free(out);
    free(x);
    free(y);
    return elapsed;
}

int main(void) {
    fbWaveDef def = fb_wave_def_default();
    const double duration = 10800.0, dt = 0.1;
    const long samples = 108001;
    fbWaves* waves = NULL;
    char msg[256];
    if (fb_waves_create(&def, 9.81, duration, def.ramp, &waves, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_waves: %s\n", msg);
        return 1;
    }
    fbWaveComponents c = fb_waves_components(waves);
    printf("bench_waves: 100-year JONSWAP, %d components, repeat period %.0f s, FFT of %ld "
           "points, 3 h at 10 Hz (%ld samples), one core\n",
           c.count, fb_waves_repeat_period(waves), fb_waves_fft_size(waves, dt), samples);

    /* Blocked runs first (bounded output memory), then whole records; the 6-hour blocked run
     * shows the memory staying put when the duration doubles (only the repeat period's
     * scratch and the component list grow). */
    struct {
        int pontoons;
        long rows;
        int hours;
    } cases[] = {{10, 18000, 3}, {10, 18000, 6},   {10, 36000, 3},
                 {40, 18000, 3}, {10, samples, 3}, {40, samples, 3}};
    const int count = (int)(sizeof cases / sizeof cases[0]);
    double t_block = 0.0, t_hour = 0.0, t400 = 0.0, t1600 = 0.0, m_base = peak_mib();
    for (int i = 0; i < count; i++) {
        double checksum, wall;
        const fbWaves* w = waves;
        fbWaves* longer = NULL;
        long n_samples = samples;
        if (cases[i].hours != 3) {
            n_samples = (long)cases[i].hours * 36000 + 1;
            if (fb_waves_create(&def, 9.81, cases[i].hours * 3600.0, def.ramp, &longer, msg,
                                sizeof msg) != FB_OK) {
                fprintf(stderr, "bench_waves: %s\n", msg);
                return 1;
            }
            w = longer;
        }
        double t = run(w, cases[i].pontoons, 40, n_samples, cases[i].rows, dt, &checksum, &wall);
        int n = cases[i].pontoons * 40;
        printf("  %4d points, %d h, blocks of %6ld rows: %7.3f s CPU (%.3f s wall; %7.1f us per "
               "point-hour), peak memory %7.1f MiB (started at %.1f), checksum %.6f\n",
               n, cases[i].hours, cases[i].rows, t, wall, 1e6 * t / n / cases[i].hours, peak_mib(),
               m_base, checksum);
        fb_waves_destroy(longer);
        if (i == 0) {
            t_block = t;
        }
        if (i == 2) {
            t_hour = t;
        }
        if (i == 4) {
            t400 = t;
        }
        if (i == 5) {
            t1600 = t;
        }
    }
    printf("  whole records: 1600 / 400 points time ratio %.2f (4 = linear)\n", t1600 / t400);
    printf("  target: 400 points x 3 h within 2 s with memory bounded in duration: in 30-minute "
           "blocks %.3f s (%s), in 1-hour blocks %.3f s (%s)\n",
           t_block, t_block <= 2.0 ? "met" : "NOT met", t_hour, t_hour <= 2.0 ? "met" : "NOT met");
    fb_waves_destroy(waves);
    return 0;
}
