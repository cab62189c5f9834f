/* The wave channels of one body (src/solve/forcing.c): a table synthesised by the four-step
 * transform into its temporary file (a period too long to keep in memory) against the direct sum of
 * the components, every row; a baseline model sharing the table of its model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/freeboard.h>
#include <freeboard/sim.h>

#include "forcing.h"

typedef struct Case {
    fbPontoonDef pontoon;
    fbDeckDef deck;
    fbDeckModelDef model;
    fbWaterDef water;
    fbBodyDef body;
    fbSimDef sim;
    fbWaveDef wave;
    fbWaves* waves;
} Case;

/* The default pontoon, fixed (no free dof: only its channels matter), in the default sea. */
static void make_case(Case* c, double duration) {
    c->pontoon = fb_pontoon_def_default();
    c->deck = fb_deck_def_default();
    c->model = fb_deck_model_def_default();
    c->water = fb_water_def_default();
    c->body = fb_body_def_default();
    c->sim = fb_sim_def_default();
    memset(c->sim.dofs, 0, sizeof c->sim.dofs);
    c->sim.duration = duration;
    c->sim.ramp = 10.0;
    c->sim.position[0] = 80.0;
    c->sim.heading = 30.0;
    c->wave = fb_wave_def_default();
    c->wave.ramp = c->sim.ramp;
    char msg[256];
    assert_int_equal(fb_waves_create(&c->wave, c->water.gravity, duration, c->sim.ramp, &c->waves,
                                     msg, sizeof msg),
                     FB_OK);
}

/* Row q at step n by the direct sum r(t) sum_j Re[c_qj e^{i w_j t}], every row at once. */
static void direct_rows(const fbForcing* f, const fbWaves* waves, double t, double* out) {
    int rows = fb_forcing_row_count(f), J = fb_forcing_component_count(f);
    double* re = malloc((size_t)rows * sizeof *re);
    double* im = malloc((size_t)rows * sizeof *im);
    assert_non_null(re);
    assert_non_null(im);
    memset(out, 0, (size_t)rows * sizeof *out);
    for (int j = 0; j < J; ++j) {
        double w = fb_forcing_component(f, j, re, im);
        double c = cos(w * t), s = sin(w * t);
        for (int q = 0; q < rows; ++q) {
            out[q] += re[q] * c - im[q] * s;
        }
    }
    double r = fb_waves_ramp_factor(waves, t);
    for (int q = 0; q < rows; ++q) {
        out[q] *= r;
    }
    free(re);
    free(im);
}

/* A 2-hour record (T_rep 7200 s, M = 144000 samples at 0.05 s; its 17 non-zero rows take
 * 17 x 144000 x 8 B = 19.6 MB, over the 16 MB kept in memory: paged, synthesised by the
 * four-step transform, M = 18 x 8000). At 211 steps spread over the whole period, the first
 * and the last included, every row equals the direct sum of the components within 1e-9 of the
 * row's largest value (the transform's round-off is about 1e-15 relative; a wrong bin, sign or
 * twiddle gives errors of order one). */
static void test_paged_table_matches_direct_sums(void** state) {
    (void)state;
    Case c;
    make_case(&c, 7000.0);
    char msg[256];
    fbSim* sim = NULL;
    assert_int_equal(fb_sim_create(&c.pontoon, &c.deck, &c.model, &c.water, &c.body, &c.sim,
                                   c.waves, &sim, msg, sizeof msg),
                     FB_OK);
    const fbForcing* f = fb_sim_forcing(sim);
    long M = lround(fb_waves_repeat_period(c.waves) / c.sim.dt);
    assert_int_equal(M, 144000);
    int rows = fb_forcing_row_count(f), nch = fb_forcing_channel_count(f);
    double* got = malloc((size_t)rows * sizeof *got);
    double* ref = malloc((size_t)rows * sizeof *ref);
    double* peak = calloc((size_t)rows, sizeof *peak);
    double* worst = calloc((size_t)rows, sizeof *worst);
    fbForcingCursor* cur = NULL;
    assert_int_equal(fb_forcing_cursor_create(f, &cur), FB_OK);
    double t0 = -floor(c.sim.ramp / c.sim.dt + 0.5) * c.sim.dt;
    for (int k = 0; k <= 210; ++k) {
        long n = k == 210 ? M - 1 : k * (M / 210) + 37 * k % 1024;
        fb_forcing_at(f, cur, n, got, got + nch);
        direct_rows(f, c.waves, t0 + (double)n * c.sim.dt, ref);
        for (int q = 0; q < rows; ++q) {
            peak[q] = fmax(peak[q], fabs(ref[q]));
            worst[q] = fmax(worst[q], fabs(got[q] - ref[q]));
        }
    }
    int nonzero = 0;
    for (int q = 0; q < rows; ++q) {
        nonzero += peak[q] > 0.0;
        if (!(worst[q] <= 1e-9 * peak[q])) {
            fail_msg("row %d: largest difference %.3e of %.3e", q, worst[q], peak[q]);
        }
    }
    print_message("%d components, %d non-zero rows of %d; elevation at the origin: largest "
                  "difference %.3e m\n",
                  fb_forcing_component_count(f), nonzero, rows,
                  worst[nch + fb_deck_cells(fb_sim_deck(sim))->count]);
    assert_int_equal(nonzero, 17);
    fb_forcing_cursor_destroy(cur);
    free(got);
    free(ref);
    free(peak);
    free(worst);
    fb_sim_destroy(sim);
    fb_waves_destroy(c.waves);
}

/* A model made like another of the same case (its baseline without deck loads) reads the same
 * channels, bit for bit, from the shared table (paged here). */
static void test_like_shares_the_table(void** state) {
    (void)state;
    Case c;
    make_case(&c, 7000.0);
    char msg[256];
    fbSim *sim = NULL, *base = NULL;
    assert_int_equal(fb_sim_create(&c.pontoon, &c.deck, &c.model, &c.water, &c.body, &c.sim,
                                   c.waves, &sim, msg, sizeof msg),
                     FB_OK);
    fbSimDef off = c.sim;
    off.deck = FB_DECK_OFF;
    assert_int_equal(fb_sim_create_like(&c.pontoon, &c.deck, &c.model, &c.water, &c.body, &off,
                                        c.waves, sim, &base, msg, sizeof msg),
                     FB_OK);
    const fbForcing *f = fb_sim_forcing(sim), *g = fb_sim_forcing(base);
    int rows = fb_forcing_row_count(f), nch = fb_forcing_channel_count(f);
    double* a = malloc((size_t)rows * sizeof *a);
    double* b = malloc((size_t)rows * sizeof *b);
    fbForcingCursor *ca = NULL, *cb = NULL;
    assert_int_equal(fb_forcing_cursor_create(f, &ca), FB_OK);
    assert_int_equal(fb_forcing_cursor_create(g, &cb), FB_OK);
    for (long n = 0; n < 140000; n += 997) {
        fb_forcing_at(f, ca, n, a, a + nch);
        fb_forcing_at(g, cb, n, b, b + nch);
        assert_memory_equal(a, b, (size_t)rows * sizeof *a);
    }
    fb_forcing_cursor_destroy(ca);
    fb_forcing_cursor_destroy(cb);
    free(a);
    free(b);
    fb_sim_destroy(base);
    fb_sim_destroy(sim);
    fb_waves_destroy(c.waves);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paged_table_matches_direct_sums),
        cmocka_unit_test(test_like_shares_the_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
