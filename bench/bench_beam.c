/* Beam model cost on one core: build and assemble a bridge, factor the Newmark effective matrix
 * 4/dt^2 M + 2/dt C + K (Rayleigh C), one step's work (a band product and a band solve; and the
 * same with the fast bands, fbBeamBandDiag and fbBeamBandLdl, with the ratio), and
 * the lowest 20 modes (dsbgvx), for 10, 20 and 40 pontoons and the default Bjornafjorden bridge
 * (38), each pontoon carrying a lumped mass and heave, roll and pitch springs at its body node
 * (placeholders for the pontoon body the solver will attach). Prints the figures and each
 * one's ratio to the 10-pontoon bridge. Usage: bench_beam [seconds per timing, default 0.2]. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <freeboard/freeboard.h>

#include "bench_common.h"

/* One bridge's figures [s]. */
typedef struct Figures {
    int pontoons, n, kd;
    double build, factor, step, fast, modes, t1;
    const char* dir1;
} Figures;

/* Builds a bridge of `pontoons` pontoons (0: the default) with pontoon placeholders. */
static fbBridge* make(int pontoons) {
    fbBridgeDef d = fb_bridge_def_default();
    if (pontoons > 0) {
        d.pontoon_count = pontoons;
        d.length = 125.0 * (pontoons + 1);
        d.zone_end[0] = d.length;
    }
    fbBridge* br = NULL;
    char msg[256];
    if (fb_bridge_create(&d, &br, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_beam: %s\n", msg);
        exit(1);
    }
    /* The default pontoon's displaced mass (3803 t, inertias of a 53 x 14.9 x 8.5 m box) and its
     * hydrostatic heave, roll and pitch stiffness (estimates). */
    double m6[36] = {0}, k6[36] = {0};
    m6[0] = m6[7] = m6[14] = 3.803e6;
    m6[21] = 3.803e6 * 15.3 * 15.3;
    m6[28] = 3.803e6 * 4.9 * 4.9;
    m6[35] = 3.803e6 * 15.9 * 15.9;
    k6[14] = 1025.0 * 9.81 * 742.0;
    k6[21] = 1.5e9;
    k6[28] = 1.2e8;
    for (int i = 0; i < br->pontoon_count; ++i) {
        fb_beam_add_mass(br->beam, br->pontoons[i].body_node, m6);
        fb_beam_add_spring(br->beam, br->pontoons[i].body_node, k6);
    }
    if (fb_beam_finish(br->beam, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_beam: %s\n", msg);
        exit(1);
    }
    return br;
}

static Figures measure(int pontoons, double budget) {
    Figures f = {0};
    const double dt = 0.05;

    /* Build and assemble, repeated over the budget. */
    double t0 = now(), t1;
    long reps = 0;
    fbBridge* br = NULL;
    do {
        fb_bridge_destroy(br);
        br = make(pontoons);
        ++reps;
        t1 = now();
    } while (t1 - t0 < budget);
    f.build = (t1 - t0) / reps;
    const fbBeam* b = br->beam;
    f.pontoons = br->pontoon_count;
    f.n = fb_beam_dof_count(b);
    f.kd = fb_beam_bandwidth(b);

    /* Effective matrix: combine and factor. */
    fbBeamBand *C = NULL, *E = NULL;
    fb_beam_band_create(b, &C);
    fb_beam_band_create(b, &E);
    double ra, rb;
    fb_beam_rayleigh(2 * 3.14159265358979 / 100.0, 0.005, 2 * 3.14159265358979 / 2.0, 0.005, &ra,
                     &rb);
    fb_beam_band_combine(C, ra, fb_beam_mass(b), rb, fb_beam_stiffness(b), 0.0, NULL);
    t0 = now();
    reps = 0;
    do {
        fb_beam_band_combine(E, 4 / (dt * dt), fb_beam_mass(b), 2 / dt, C, 1.0,
                             fb_beam_stiffness(b));
        if (fb_beam_band_factor(E) != FB_OK) {
            fprintf(stderr, "bench_beam: the effective matrix is not positive definite\n");
            exit(1);
        }
        ++reps;
        t1 = now();
    } while (t1 - t0 < budget);
    f.factor = (t1 - t0) / reps;

    /* One step's linear algebra: M times a vector, C times a vector, one solve. */
    double* x = malloc((size_t)f.n * sizeof *x);
    double* y = malloc((size_t)f.n * sizeof *y);
    for (int i = 0; i < f.n; ++i) {
        x[i] = sin(0.1 * i);
    }
    t0 = now();
    reps = 0;
    double sink = 0.0;
    do {
        for (int r = 0; r < 100; ++r) {
            fb_beam_band_multiply(fb_beam_mass(b), x, y);
            fb_beam_band_multiply(C, x, y);
            fb_beam_band_solve(E, y, 1);
            sink += y[r % f.n];
        }
        reps += 100;
        t1 = now();
    } while (t1 - t0 < budget);
    f.step = (t1 - t0) / reps;

    /* The same with the bands for fast products and solves (fbBeamBandDiag, fbBeamBandLdl), as
     * the bridge's step uses them. */
    fbBeamBandDiag *Md = NULL, *Cd = NULL;
    fbBeamBandLdl* El = NULL;
    if (fb_beam_band_diag_create(fb_beam_mass(b), &Md) != FB_OK ||
        fb_beam_band_diag_create(C, &Cd) != FB_OK || fb_beam_band_ldl_create(E, &El) != FB_OK) {
        fprintf(stderr, "bench_beam: out of memory\n");
        exit(1);
    }
    t0 = now();
    reps = 0;
    do {
        for (int r = 0; r < 100; ++r) {
            fb_beam_band_diag_multiply(Md, x, y);
            fb_beam_band_diag_multiply(Cd, x, y);
            fb_beam_band_ldl_solve(El, y);
            sink += y[r % f.n];
        }
        reps += 100;
        t1 = now();
    } while (t1 - t0 < budget);
    f.fast = (t1 - t0) / reps;
    fb_beam_band_diag_destroy(Md);
    fb_beam_band_diag_destroy(Cd);
    fb_beam_band_ldl_destroy(El);

    /* 20 modes. */
    fbBeamMode modes[20];
    t0 = now();
    if (fb_beam_modes(b, fb_beam_stiffness(b), fb_beam_mass(b), 20, modes, NULL) != FB_OK) {
        fprintf(stderr, "bench_beam: fb_beam_modes failed\n");
        exit(1);
    }
    f.modes = now() - t0;
    f.t1 = modes[0].period;
    f.dir1 = fb_beam_direction_name(modes[0].direction);
    if (pontoons == 0) {
        printf("default bridge, lowest 20 modes (girder, pontoon mass and hydrostatics, no added "
               "mass):\n");
        for (int i = 0; i < 20; ++i) {
            printf("  %2d  T %8.2f s  %-10s (vertical %.3f, horizontal %.3f, torsion %.3f)\n",
                   i + 1, modes[i].period, fb_beam_direction_name(modes[i].direction),
                   modes[i].share[0], modes[i].share[1], modes[i].share[2]);
        }
    }
    if (sink == 12345.0) {
        printf(" ");
    }
    free(x);
    free(y);
    fb_beam_band_destroy(C);
    fb_beam_band_destroy(E);
    fb_bridge_destroy(br);
    return f;
}

int main(int argc, char** argv) {
    double budget = argc > 1 ? atof(argv[1]) : 0.2;
    const int counts[4] = {10, 20, 40, 0};
    Figures f[4];
    for (int k = 0; k < 4; ++k) {
        f[k] = measure(counts[k], budget);
    }
    printf("bench_beam: bridge beam model, one core (dt 0.05 s for the effective matrix)\n");
    printf("%-9s %6s %4s %11s %11s %11s %11s %11s %9s  %s\n", "pontoons", "dofs", "kd",
           "build [ms]", "factor [ms]", "step [us]", "fast [us]", "20 modes [s]", "T1 [s]",
           "(ratio to 10 pontoons)");
    for (int k = 0; k < 4; ++k) {
        printf("%-9d %6d %4d %11.3f %11.3f %11.2f %11.2f %11.3f %9.1f  (dofs %.2f, build %.2f, "
               "factor %.2f, step %.2f, modes %.2f; step before/fast %.2f) %s\n",
               f[k].pontoons, f[k].n, f[k].kd, 1e3 * f[k].build, 1e3 * f[k].factor, 1e6 * f[k].step,
               1e6 * f[k].fast, f[k].modes, f[k].t1, (double)f[k].n / f[0].n,
               f[k].build / f[0].build, f[k].factor / f[0].factor, f[k].step / f[0].step,
               f[k].modes / f[0].modes, f[k].step / f[k].fast, f[k].dir1);
    }
    printf("step: two band products (fb_beam_band_multiply) and a solve (dpbtrs); fast: the same "
           "with fbBeamBandDiag and fbBeamBandLdl\n");
    printf("a 3-hour run at dt 0.05 s (216,000 steps) of the default bridge: %.2f s of beam "
           "linear algebra\n",
           216000.0 * f[3].step);
    return 0;
}
