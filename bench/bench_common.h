/* What the benches share: the wall clock, and a coupled bridge built and stepped through. */
#ifndef FREEBOARD_BENCH_COMMON_H
#define FREEBOARD_BENCH_COMMON_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <freeboard/freeboard.h>

/* Monotonic wall time [s]. */
static inline double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A bridge built and stepped through its whole record (bench_bridge_run); free with
 * bench_bridge_free. */
typedef struct BenchBridge {
    fbWaves* waves;
    fbBridgeSim* model;
    fbBridgeSimState* st;
    long steps;
    double setup, stepping; /* wall time of the set-up (waves and model) and of the steps [s] */
} BenchBridge;

/* Synthesises the waves, builds the bridge and steps it to the end; on an error prints
 * "who: message" and exits 1 (a bench has nothing to go on with). */
static inline void bench_bridge_run(const char* who, const fbBridgeSimDef* bd,
                                    const fbPontoonDef* p, const fbDeckDef* d,
                                    const fbDeckModelDef* m, const fbWaterDef* w,
                                    const fbBodyDef* b, const fbSimDef* s, const fbWaveDef* wd,
                                    BenchBridge* out) {
    char msg[512] = "";
    double t0 = now();
    out->waves = NULL;
    out->model = NULL;
    out->st = NULL;
    if (fb_waves_create(wd, w->gravity, s->duration, s->ramp, &out->waves, msg, sizeof msg) !=
            FB_OK ||
        fb_bridge_sim_create(bd, p, d, m, w, b, s, out->waves, &out->model, msg, sizeof msg) !=
            FB_OK ||
        fb_bridge_sim_state_create(out->model, &out->st) != FB_OK) {
        fprintf(stderr, "%s: %s\n", who, msg);
        exit(1);
    }
    double t1 = now();
    out->steps = fb_bridge_sim_step_count(out->model);
    for (long k = 0; k < out->steps; ++k) {
        if (fb_bridge_sim_step(out->model, out->st, msg, sizeof msg) != FB_OK) {
            fprintf(stderr, "%s: %s\n", who, msg);
            exit(1);
        }
    }
    out->setup = t1 - t0;
    out->stepping = now() - t1;
}

static inline void bench_bridge_free(BenchBridge* r) {
    fb_bridge_sim_state_destroy(r->st);
    fb_bridge_sim_destroy(r->model);
    fb_waves_destroy(r->waves);
}

#endif
