/* The radiation memory of the single pontoon's steps (docs/theory.md, "Radiation memory"): the
 * convolution over the ring of past velocities (four lanes, compiled for AVX2 and plain x86-64),
 * the state-space pairs' history and advance, and the queries the bridge's steps make. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/sim.h>
#include <freeboard/swe.h>

#include "forcing.h"
#include "integrator.h"
#include "internal.h"
#include "sim_private.h"

/* sum_{q < n} K[q] v[-q], in four interleaved partial sums s_l over q = l mod 4 (independent
 * chains of additions; the order is fixed, so the result does not depend on the compiler or the
 * machine). With GCC the four sums are the lanes of one vector (the same products and sums,
 * lane by lane), and fb_sim_memory_sum, its caller, is compiled for AVX2 as well as for plain
 * x86-64, chosen when the library loads: the radiation memory is most of a step of a bridge
 * on WAMIT data. */
#if defined(__GNUC__) && !defined(__clang__)
typedef double fbVec4 __attribute__((vector_size(32)));
typedef long long fbVec4i __attribute__((vector_size(32)));
static inline __attribute__((always_inline)) double dot_reversed(const double* K, const double* v,
                                                                 int n) {
    fbVec4 acc = {0.0, 0.0, 0.0, 0.0};
    const fbVec4i reverse = {3, 2, 1, 0};
    int q = 0;
    for (; q + 3 < n; q += 4) {
        fbVec4 k, x;
        memcpy(&k, K + q, sizeof k);     /* K[q], ..., K[q + 3] */
        memcpy(&x, v - q - 3, sizeof x); /* v[-q - 3], ..., v[-q] */
        acc += k * __builtin_shuffle(x, reverse);
    }
    double s0 = acc[0], s1 = acc[1], s2 = acc[2], s3 = acc[3];
    for (; q < n; ++q) {
        s0 += K[q] * v[-q];
    }
    return (s0 + s1) + (s2 + s3);
}
#else
static double dot_reversed(const double* K, const double* v, int n) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int q = 0;
    for (; q + 3 < n; q += 4) {
        s0 += K[q] * v[-q];
        s1 += K[q + 1] * v[-q - 1];
        s2 += K[q + 2] * v[-q - 2];
        s3 += K[q + 3] * v[-q - 3];
    }
    for (; q < n; ++q) {
        s0 += K[q] * v[-q];
    }
    return (s0 + s1) + (s2 + s3);
}
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define FB_MEMORY_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FB_MEMORY_CLONES
#endif

/* The memory integral of the velocities before the newest ring row (which holds v_{n+1}, not
 * yet known, and is skipped): sum_{k=1}^{filled-1} c_k K_k v(t_{n+1} - k dt) dt, c = 1/2 at the
 * far end; the same sum as fb_memory_force with a zero newest row, over the coupled pairs. */
FB_MEMORY_CLONES void fb_sim_memory_sum(const fbSim* s, const double* ring, int newest, int filled,
                                        double out[6]) {
    const int count = s->memory->count;
    memset(out, 0, 6 * sizeof out[0]);
    if (filled < 2) {
        return;
    }
    /* The state-space pairs: their states after the ring, v(t_n) in the row before newest. */
    if (s->ss) {
        int prev = newest > 0 ? newest - 1 : count - 1;
        double v[6];
        for (int j = 0; j < 6; ++j) {
            v[j] = ring[(size_t)j * (size_t)count + (size_t)prev];
        }
        fb_radiation_step_history(s->ss, ring + 6 * (size_t)count, v, out);
    }
    for (int p = 0; p < s->pair_count; ++p) {
        const double* K = s->pair_K + (size_t)p * (size_t)count;
        const double* v = ring + (size_t)s->pair_j[p] * (size_t)count;
        double sum = 0.0;
        /* Rows newest-1 down to newest-(filled-1), in at most two contiguous runs. */
        int k = 1, row = newest - 1;
        while (k < filled) {
            if (row < 0) {
                row += count;
            }
            int run = row + 1 < filled - k ? row + 1 : filled - k;
            sum += dot_reversed(K + k, v + row, run);
            k += run;
            row -= run;
        }
        /* The trapezoid's half weight at the far end. */
        int far_row = (newest - (filled - 1)) % count;
        if (far_row < 0) {
            far_row += count;
        }
        sum -= 0.5 * K[filled - 1] * v[far_row];
        out[s->pair_i[p]] += sum;
    }
}

/* Advances the state-space states over the step to the ring's row `newest` (which holds
 * v(t_{n+1}); the row before it v(t_n)). */
void fb_sim_memory_step(const fbSim* s, double* ring, int newest) {
    if (!s->ss) {
        return;
    }
    const int count = s->memory->count;
    int prev = newest > 0 ? newest - 1 : count - 1;
    double v0[6], v1[6];
    for (int j = 0; j < 6; ++j) {
        v0[j] = ring[(size_t)j * (size_t)count + (size_t)prev];
        v1[j] = ring[(size_t)j * (size_t)count + (size_t)newest];
    }
    fb_radiation_step_advance(s->ss, ring + 6 * (size_t)count, v0, v1);
}

int fb_sim_memory_rows(const fbSim* sim) {
    return sim->memory ? sim->memory->count : 0;
}

size_t fb_sim_memory_size(const fbSim* sim) {
    return sim->memory ? 6 * (size_t)sim->memory->count + (size_t)sim->ss_states : 0;
}

void fb_sim_memory_advance(const fbSim* sim, double* ring, int newest) {
    if (sim->memory) {
        fb_sim_memory_step(sim, ring, newest);
    }
}

const fbRadiationFit* fb_sim_radiation_fit(const fbSim* sim) {
    return sim->fit;
}

void fb_sim_memory_history(const fbSim* sim, const double* ring, int newest, int filled,
                           double out[6]) {
    if (!sim->memory) {
        memset(out, 0, 6 * sizeof out[0]);
        return;
    }
    fb_sim_memory_sum(sim, ring, newest, filled, out);
}

void fb_sim_memory_k0(const fbSim* sim, double K0[36]) {
    memcpy(K0, sim->K0, sizeof sim->K0);
}
