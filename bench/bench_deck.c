/* Deck-model throughput: cell updates per second on one core.
 *
 * Runs fb_deck_loads on the default pontoon as strips (10 cells) and as grids (40 and 3,000
 * cells) with an elevation that wets about half of the deck, and prints cell updates per second
 * against the target of 50 million. Usage: bench_deck [seconds per layout, default 1]. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <freeboard/freeboard.h>

#include "bench_common.h"

int main(int argc, char** argv) {
    double budget = argc > 1 ? atof(argv[1]) : 1.0;
    const int layouts[][3] = {{0, 1, 10}, {1, 4, 10}, {1, 30, 100}};
    const double target = 50e6;
    printf("bench_deck: fb_deck_loads throughput, one core (target %.0f million cell updates/s)\n",
           target / 1e6);
    printf("%-16s %10s %14s %16s %8s\n", "layout", "cells", "calls", "cell updates/s", "ratio");
    double worst = INFINITY;
    for (size_t k = 0; k < sizeof layouts / sizeof layouts[0]; ++k) {
        fbPontoonDef p = fb_pontoon_def_default();
        fbDeckDef d = {layouts[k][0], layouts[k][1], layouts[k][2], FB_AREA_EXACT};
        fbDeckModelDef m = fb_deck_model_def_default();
        fbWaterDef w = fb_water_def_default();
        fbDeck* deck = NULL;
        char msg[256];
        if (fb_deck_create(&p, &d, &m, &w, &deck, msg, sizeof msg) != FB_OK) {
            fprintf(stderr, "bench_deck: %s\n", msg);
            return 1;
        }
        const fbCells* c = fb_deck_cells(deck);
        double* zeta = malloc((size_t)c->count * sizeof *zeta);
        double* H = malloc((size_t)c->count * sizeof *H);
        for (int i = 0; i < c->count; ++i) {
            zeta[i] = 1.62 + 0.01 * c->y[i];
        }

        /* Calls in batches until the time budget is spent; motions vary so nothing is hoisted. */
        long calls = 0;
        double sink = 0.0, t0 = now(), t1 = t0;
        while (t1 - t0 < budget) {
            for (int r = 0; r < 1000; ++r) {
                double ph = 1e-3 * (double)(calls + r);
                fbDeckInput in = {zeta, {0.01 * sin(ph), 0.001 * cos(ph), 0.0}, {0.1, 0.0, 0.0}};
                fbDeckLoads out;
                fb_deck_loads(deck, &in, &out, H, NULL);
                sink += out.Fz;
            }
            calls += 1000;
            t1 = now();
        }
        double rate = (double)calls * c->count / (t1 - t0);
        char name[32];
        snprintf(name, sizeof name, "%s %dx%d", layouts[k][0] ? "grid" : "strips", c->nx, c->ny);
        printf("%-16s %10d %14ld %16.3e %8.2f\n", name, c->count, calls, rate, rate / target);
        worst = rate < worst ? rate : worst;
        if (sink == 1.2345) {
            printf("(unlikely)\n");
        }
        free(zeta);
        free(H);
        fb_deck_destroy(deck);
    }
    printf("slowest layout: %.1f million cell updates/s = %.2f x target\n", worst / 1e6,
           worst / target);
    return 0;
}
