/* The frequency domain's cost (spectral.h): the default pontoon and the default bridge (38
 * pontoons) at 200 frequencies (uniform, and refined as freeboard spectral does), long-crested
 * (the default sea) and spread over 15 directions, drag linearised to the fixed point; then a
 * scatter diagram of sea states on the default bridge (fb_spectral_sea_states: one model, its
 * transfer functions weighted by each sea state), and the adaptive grid's convergence (the
 * default bridge from 200 and 400 frequencies). Prints wall and processor time against the
 * issue's targets (2 s for the bridge; 60 s for 1,000 sea states). Usage: bench_spectral [sea
 * states, default 100; the time for 1,000 is then scaled]. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <freeboard/freeboard.h>
#include <freeboard/spectral.h>

#include "bench_common.h"

static double cpu(void) {
    return (double)clock() / CLOCKS_PER_SEC;
}

/* One fb_spectral_case: prints its wall and processor time and the linearisation's iterations. */
static void one(const char* label, const fbCaseDef* def, int refine, double target) {
    char msg[512];
    fbSpectralResult* r = NULL;
    fbSpectralDef sd = fb_spectral_def_default();
    sd.refine = refine;
    double t0 = now(), c0 = cpu();
    if (fb_spectral_case(def, NULL, 200, &sd, &r, NULL, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_spectral: %s\n", msg);
        exit(1);
    }
    double wall = now() - t0, proc = cpu() - c0;
    printf("  %-44s %8.3f s wall %8.3f s cpu  %3d iterations  %6d frequencies", label, wall, proc,
           r->iterations, r->frequency_count);
    if (target > 0.0) {
        printf("  (target %.0f s: %s)", target, proc <= target ? "met" : "missed");
    }
    printf("\n");
    fb_spectral_result_destroy(r);
}

/* The adaptive grid from 200 and from 400 frequencies: the largest relative change of an m0
 * (the bound 0.5 %). */
static void refined_convergence(const fbCaseDef* def) {
    char msg[512];
    fbSpectralResult* r[2] = {NULL, NULL};
    for (int k = 0; k < 2; ++k) {
        if (fb_spectral_case(def, NULL, 200 * (k + 1), NULL, &r[k], NULL, msg, sizeof msg) !=
            FB_OK) {
            fprintf(stderr, "bench_spectral: %s\n", msg);
            exit(1);
        }
    }
    double top = 0.0, worst = 0.0;
    int at = 0;
    for (int c = 0; c < r[1]->channel_count; ++c) {
        top = fmax(top, r[1]->channels[c].m[0]);
    }
    for (int c = 0; c < r[1]->channel_count; ++c) {
        double x = r[0]->channels[c].m[0], y = r[1]->channels[c].m[0];
        if (y > 1e-20 * top && fabs(x / y - 1.0) > worst) {
            worst = fabs(x / y - 1.0);
            at = c;
        }
    }
    printf("  refined from 200 and 400 frequencies (%d and %d): largest m0 change %.2g %% (%s; "
           "bound 0.5 %%: %s)\n",
           r[0]->frequency_count, r[1]->frequency_count, 100.0 * worst, r[1]->channels[at].name,
           worst < 0.005 ? "met" : "missed");
    fb_spectral_result_destroy(r[0]);
    fb_spectral_result_destroy(r[1]);
}

static int count_iterations(void* user, int index, const fbSpectralResult* r) {
    (void)index;
    *(int*)user += r->iterations;
    return 0;
}

int main(int argc, char** argv) {
    int states = argc > 1 ? atoi(argv[1]) : 100;
    if (states < 1) {
        states = 1;
    }
    printf("bench_spectral: fb_spectral_case at 200 frequencies, drag linearised (tolerance "
           "1e-4)\n");
    fbCaseDef pontoon = fb_case_def_default();
    one("default pontoon, long-crested, uniform", &pontoon, 0, 0.0);
    one("default pontoon, long-crested, refined", &pontoon, 1, 0.0);
    fbCaseDef bridge = fb_case_def_default();
    bridge.bridge.bridge.pontoon_count = 38;
    one("default bridge (38 pontoons), uniform", &bridge, 0, 2.0);
    fbCaseDef spread = bridge;
    spread.waves.sea.spreading = FB_SPREADING_COS2S;
    spread.waves.sea.direction = 60.0;
    spread.waves.directions = 15;
    one("default bridge, cos-2s 15 directions, uniform", &spread, 0, 2.0);
    one("default bridge (38 pontoons), refined", &bridge, 1, 0.0);
    refined_convergence(&bridge);

    /* A scatter diagram: Hs 0.5-3.2 m, Tp 3-7.5 s, ten directions, in that order. */
    fbCaseDef* cases = malloc((size_t)states * sizeof *cases);
    if (!cases) {
        return 1;
    }
    static const double dirs[10] = {0, 10, 20, 30, 45, 60, 75, 90, 120, 150};
    for (int i = 0; i < states; ++i) {
        cases[i] = bridge;
        cases[i].waves.sea.hs = 0.5 + 0.3 * ((i / 100) % 10);
        cases[i].waves.sea.tp = 3.0 + 0.5 * ((i / 10) % 10);
        cases[i].waves.sea.direction = dirs[i % 10];
    }
    char msg[512];
    int iterations = 0, reused = 0;
    double t0 = now(), c0 = cpu();
    if (fb_spectral_sea_states(cases, states, NULL, 200, count_iterations, &iterations, &reused,
                               msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_spectral: %s\n", msg);
        return 1;
    }
    double wall = now() - t0, proc = cpu() - c0;
    printf("  %-44s %8.3f s wall %8.3f s cpu  %3d iterations (%s)\n", "default bridge, sea states",
           wall, proc, iterations, reused ? "one model" : "a model each");
    printf("  %d sea states: %.3f s cpu each; 1,000 sea states: %.1f s cpu%s (target 60 s: %s)\n",
           states, proc / states, 1000.0 * proc / states, states == 1000 ? "" : " (scaled)",
           1000.0 * proc / states <= 60.0 ? "met" : "missed");
    free(cases);
    return 0;
}
