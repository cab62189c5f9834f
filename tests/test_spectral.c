/* The frequency domain (spectral.h) against the time domain it linearises: Rice's rate and
 * Davenport's peak factor against their formulas; with the drag off, the response to one regular
 * wave against `simulate`'s steady state (also with the radiation memory); the standard deviations
 * over one record of the default pontoon in a spread sea and of a small bridge against the spectral
 * ones computed on the time domain's own components; the frequency grid's m0 against the target's;
 * the grid converging. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/freeboard.h>
#include <freeboard/spectral.h>
#include "bridge_run_private.h"

#define PI 3.14159265358979323846

/* ---- Rice and Davenport ------------------------------------------------------------------------
 */

static void test_rice(void** state) {
    (void)state;
    /* m0 = 0.25 m^2, m2 = 1 (rad/s)^2 m^2: nu0 = sqrt(4) / 2 pi; at one sigma above the mean the
     * rate is nu0 e^{-1/2} (the formula, to rounding). */
    double nu0 = 2.0 / (2.0 * PI);
    assert_true(fabs(fb_rice_rate(0.25, 1.0, 0.0, 0.0) - nu0) < 1e-15);
    assert_true(fabs(fb_rice_rate(0.25, 1.0, 0.1, 0.6) - nu0 * exp(-0.5)) < 1e-15);
    assert_true(fb_rice_rate(0.0, 1.0, 0.0, 1.0) == 0.0);
    assert_true(fabs(fb_spectral_tz(0.25, 1.0) - PI) < 1e-15);
    /* Davenport over 10800 s: mu + sigma (r + 0.5772 / r), r = sqrt(2 ln(nu0 T)). */
    double r = sqrt(2.0 * log(nu0 * 10800.0));
    double expect = 0.3 + 0.5 * (r + 0.5772156649015329 / r);
    assert_true(fabs(fb_spectral_expected_max(0.25, 1.0, 0.3, 10800.0) - expect) < 1e-12);
}

/* ---- One pontoon -------------------------------------------------------------------------------
 */

/* Standard deviations of the time domain's baseline of a case against the spectral ones on the
 * run's own components (coherent: one realisation over its repeat period). */
typedef struct Compare {
    double spec[4], td[4]; /* eta3, eta4, eta5, zeta */
} Compare;

static void compare_pontoon(const fbCaseDef* def, Compare* out) {
    static const char* const names[4] = {"eta3", "eta4", "eta5", "zeta"};
    static const int channels[4] = {3, 4, 5, 0}; /* fb_run_channel_name's order */
    char msg[512];
    fbRun* run = NULL;
    assert_int_equal(fb_run_create(def, NULL, 1, &run, msg, sizeof msg, NULL, 0), FB_OK);
    const fbSim* sim = fb_run_baseline(run);
    fbSpectralDef sd = fb_spectral_def_default();
    sd.coherent = 1;
    fbSpectralResult* r = NULL;
    assert_int_equal(fb_spectral_sim(sim, def->model.alpha, &sd, &r, msg, sizeof msg), FB_OK);
    fbRunStats stats;
    fb_run_stats_init(&stats);
    assert_int_equal(fb_run_model(sim, &stats, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    for (int k = 0; k < 4; ++k) {
        assert_string_equal(fb_run_channel_name(channels[k]), names[k]);
        int c = fb_spectral_channel(r, names[k]);
        assert_true(c >= 0);
        out->spec[k] = sqrt(r->channels[c].m[0]);
        out->td[k] = fb_channel_std(&stats.ch[channels[k]]);
    }
    fb_spectral_result_destroy(r);
    fb_run_destroy(run);
}

static void test_pontoon_spread_sea(void** state) {
    (void)state;
    /* The default pontoon, drag on (linearised in the frequency domain, quadratic in the time
     * domain), the 100-year sea from 45 deg spread cos-2s over 15 directions, 1180 s after a 20 s
     * ramp (repeat period 1200 s). Measured: heave, roll and pitch within 0.4 %, zeta within
     * 0.1 % (the record is 1180 s of a 1200 s period). 1 % is the bound. Pinned to the
     * constant-coefficient model these figures were measured on (hydro.wamit: none). */
    fbCaseDef def = fb_case_def_default();
    def.body.wamit_prefix[0] = '\0';
    def.sim.duration = 1180.0;
    def.waves.sea.direction = 45.0;
    def.waves.sea.spreading = FB_SPREADING_COS2S;
    def.waves.directions = 15;
    Compare c;
    compare_pontoon(&def, &c);
    for (int k = 0; k < 4; ++k) {
        assert_true(fabs(c.td[k] / c.spec[k] - 1.0) < 0.01);
    }
}

/* The steady amplitudes of heave, roll and pitch from t_from on at frequency w (least squares of
 * a cos + b sin + c). */
typedef struct Fit {
    double w, t_from;
    double s[3][3], r[3][3]; /* r[dof - 2][basis] */
} Fit;

static int fit_sample(void* user, const fbSimSample* sample, const fbSimState* st, int recorded,
                      long step, long steps) {
    (void)st, (void)step, (void)steps;
    Fit* f = user;
    if (!recorded || sample->t < f->t_from) {
        return 0;
    }
    double b[3] = {cos(f->w * sample->t), sin(f->w * sample->t), 1.0};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            f->s[i][j] += b[i] * b[j];
        }
        for (int k = 0; k < 3; ++k) {
            f->r[k][i] += b[i] * sample->eta[2 + k];
        }
    }
    return 0;
}

/* The amplitude of heave (k = 0), roll (1) or pitch (2). */
static double fit_amplitude(Fit* f, int k_dof) {
    /* 3 x 3 normal equations by Cramer's rule. */
    double(*m)[3] = f->s;
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    double x[2];
    for (int k = 0; k < 2; ++k) {
        double a[3][3];
        memcpy(a, m, sizeof a);
        for (int i = 0; i < 3; ++i) {
            a[i][k] = f->r[k_dof][i];
        }
        x[k] = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])) /
               det;
    }
    return hypot(x[0], x[1]);
}

static void test_regular_rao(void** state) {
    (void)state;
    /* Drag off: the time domain is linear, so its steady heave amplitude in a regular wave is
     * |X(w)| of the frequency domain up to the integrator's error (generalised-alpha at dt 0.02 s,
     * w dt <= 0.025: a relative error of order (w dt)^2 / 12 ~ 1e-4 in period). The bound
     * is 0.5 %; measured below 0.05 % at 6, 8 and 11 s. */
    const double periods[3] = {6.0, 8.0, 11.0};
    for (int i = 0; i < 3; ++i) {
        fbCaseDef def = fb_case_def_default();
        def.waves.sea.spectrum = FB_SPECTRUM_REGULAR;
        def.waves.sea.hs = 1.0;
        def.waves.sea.tp = periods[i];
        def.waves.sea.direction = 60.0;
        def.body.viscous = FB_VISCOUS_NONE;
        def.sim.duration = 400.0;
        def.sim.dt = 0.02;
        def.sim.output_interval = 0.02;
        char msg[512];
        fbRun* run = NULL;
        assert_int_equal(fb_run_create(&def, NULL, 1, &run, msg, sizeof msg, NULL, 0), FB_OK);
        const fbSim* sim = fb_run_baseline(run);
        fbSpectralDef sd = fb_spectral_def_default();
        fbSpectralResult* r = NULL;
        assert_int_equal(fb_spectral_sim(sim, def.model.alpha, &sd, &r, msg, sizeof msg), FB_OK);
        assert_int_equal(r->frequency_count, 1);
        double spec = sqrt(2.0 * r->channels[fb_spectral_channel(r, "eta3")].m[0]);
        Fit f;
        memset(&f, 0, sizeof f);
        f.w = 2.0 * PI / periods[i];
        f.t_from = 200.0; /* the start-up transient has decayed (pontoon53: heave zeta 0.11) */
        fbRunStats stats;
        fb_run_stats_init(&stats);
        assert_int_equal(fb_run_model(sim, &stats, fit_sample, &f, NULL, msg, sizeof msg), FB_OK);
        double td = fit_amplitude(&f, 0);
        assert_true(fabs(td / spec - 1.0) < 0.005);
        fb_spectral_result_destroy(r);
        fb_run_destroy(run);
    }
}

static void test_regular_rao_memory(void** state) {
    (void)state;
    /* As test_regular_rao, on the default pontoon53 data (drag off, the baseline without deck
     * loads) with the radiation memory carried both ways: the state-space fits (the default) and
     * Cummins' convolution of K(t) over 40 s; heave, roll and pitch from 60 deg at 5, 6 and 8 s,
     * the fit over the last whole periods of 600 s (from 296-304 s on). The frequency domain takes
     * A(w), B(w) of the data at w; the time domain takes A_inf and a K(t) that is truncated at
     * 40 s and summed by the trapezoid rule at dt 0.02 s, or fitted pair by pair to an error of
     * 2 % (radiation_ss.h): its radiation impedance is the frequency domain's only to that fit's
     * error or the truncation and quadrature, a part of the total impedance (with hydrostatics and
     * inertia), plus what remains of the lightly damped pitch transient at 8 s (+0.26 % and
     * +0.41 % with the fit over 400-800 s). Hence the 2 %, not test_regular_rao's 0.5 %
     * (the integrator's share is the same ~1e-4 as there). Measured: heave and roll within
     * 0.29 % both ways; pitch -0.63 %, -0.79 %, +0.67 % (state-space) and -0.04 %, -0.37 %,
     * +0.82 % (convolution) at 5, 6 and 8 s. */
    const int memories[2] = {FB_MEMORY_STATE_SPACE, FB_MEMORY_CONVOLUTION};
    const double periods[3] = {5.0, 6.0, 8.0};
    const char* names[3] = {"eta3", "eta4", "eta5"};
    double worst[2] = {0.0, 0.0};
    for (int m = 0; m < 2; ++m) {
        for (int i = 0; i < 3; ++i) {
            fbCaseDef def = fb_case_def_default();
            assert_true(def.body.wamit_prefix[0] != '\0');
            def.body.radiation_memory = memories[m];
            def.waves.sea.spectrum = FB_SPECTRUM_REGULAR;
            def.waves.sea.hs = 1.0;
            def.waves.sea.tp = periods[i];
            def.waves.sea.direction = 60.0;
            def.body.viscous = FB_VISCOUS_NONE;
            def.sim.duration = 600.0;
            def.sim.dt = 0.02;
            def.sim.output_interval = 0.02;
            char msg[512];
            fbRun* run = NULL;
            assert_int_equal(fb_run_create(&def, NULL, 1, &run, msg, sizeof msg, NULL, 0), FB_OK);
            const fbSim* sim = fb_run_baseline(run);
            assert_non_null(fb_sim_memory(sim, NULL));
            assert_true((fb_sim_radiation_fit(sim) != NULL) == (m == 0));
            fbSpectralDef sd = fb_spectral_def_default();
            fbSpectralResult* r = NULL;
            assert_int_equal(fb_spectral_sim(sim, def.model.alpha, &sd, &r, msg, sizeof msg),
                             FB_OK);
            assert_int_equal(r->frequency_count, 1);
            Fit f;
            memset(&f, 0, sizeof f);
            f.w = 2.0 * PI / periods[i];
            f.t_from = 600.0 - periods[i] * floor(300.0 / periods[i]); /* whole periods */
            fbRunStats stats;
            fb_run_stats_init(&stats);
            assert_int_equal(fb_run_model(sim, &stats, fit_sample, &f, NULL, msg, sizeof msg),
                             FB_OK);
            for (int k = 0; k < 3; ++k) {
                double spec = sqrt(2.0 * r->channels[fb_spectral_channel(r, names[k])].m[0]);
                double td = fit_amplitude(&f, k);
                worst[m] = fmax(worst[m], fabs(td / spec - 1.0));
                assert_true(fabs(td / spec - 1.0) < 0.02);
            }
            fb_spectral_result_destroy(r);
            fb_run_destroy(run);
        }
    }
    printf("regular RAO with the memory: worst |td / spectral - 1| state-space %.2e, "
           "convolution %.2e\n",
           worst[0], worst[1]);
}

/* ---- Rayleigh amplitudes over seeds ------------------------------------------------------------
 */

/* Upcrossings of s0 by every cell's relative elevation in a record (at the output samples). */
typedef struct Crossings {
    const fbSim* sim;
    double an[64], s0;
    int cells;
    double prev[64];
    int started;
    long count[64];
} Crossings;

static int count_crossings(void* user, const fbSimSample* sample, const fbSimState* st,
                           int recorded, long step, long steps) {
    (void)step, (void)steps;
    Crossings* c = user;
    if (!recorded) {
        return 0;
    }
    const fbCells* cells = fb_deck_cells(fb_sim_deck(c->sim));
    const double* zeta = fb_sim_cell_zeta(st);
    for (int i = 0; i < c->cells; ++i) {
        double zp = sample->eta[2] + cells->y[i] * sample->eta[3] - cells->x[i] * sample->eta[4];
        double r = c->an[i] * zeta[i] - zp;
        if (c->started && c->prev[i] < c->s0 && r >= c->s0) {
            c->count[i]++;
        }
        c->prev[i] = r;
    }
    c->started = 1;
    return 0;
}

static void test_rayleigh_seeds(void** state) {
    (void)state;
    /* The default pontoon in the 100-year sea from 60 deg with Rayleigh amplitudes: over 20 seeds
     * of 3 hours, the mean standard deviation of heave, roll and pitch is within 3 standard errors
     * (of the mean over the seeds) of the spectral one (on the grid of 400 frequencies: the
     * expectation over amplitudes and phases), and per deck cell the mean count of upcrossings of
     * s0 by the relative elevation (counted at the 0.1 s output samples) is within 3 standard
     * errors of Rice's expected number, for cells where Rice expects at least 20. */
    enum { SEEDS = 20 };
    const char* names[3] = {"eta3", "eta4", "eta5"};
    const int channels[3] = {3, 4, 5};
    fbCaseDef def = fb_case_def_default();
    def.waves.sea.direction = 60.0;
    def.waves.amplitudes = FB_AMPLITUDES_RAYLEIGH;
    char msg[512];
    fbSpectralResult* r = NULL;
    assert_int_equal(fb_spectral_case(&def, NULL, 400, NULL, &r, NULL, msg, sizeof msg), FB_OK);
    double sum[3] = {0}, sum2[3] = {0}, csum[64] = {0}, csum2[64] = {0};
    int cells = r->cell_count[0];
    assert_true(cells <= 64);
    for (int seed = 1; seed <= SEEDS; ++seed) {
        def.waves.seed = seed;
        fbRun* run = NULL;
        assert_int_equal(fb_run_create(&def, NULL, 1, &run, msg, sizeof msg, NULL, 0), FB_OK);
        const fbSim* sim = fb_run_baseline(run);
        Crossings c;
        memset(&c, 0, sizeof c);
        c.sim = sim;
        c.cells = cells;
        c.s0 = r->s0;
        for (int i = 0; i < cells; ++i) {
            c.an[i] = def.model.alpha * fb_deck_cell_nu(fb_sim_deck(sim), i);
        }
        fbRunStats stats;
        fb_run_stats_init(&stats);
        assert_int_equal(fb_run_model(sim, &stats, count_crossings, &c, NULL, msg, sizeof msg),
                         FB_OK);
        for (int k = 0; k < 3; ++k) {
            double sd = fb_channel_std(&stats.ch[channels[k]]);
            sum[k] += sd;
            sum2[k] += sd * sd;
        }
        for (int i = 0; i < cells; ++i) {
            csum[i] += (double)c.count[i];
            csum2[i] += (double)c.count[i] * (double)c.count[i];
        }
        fb_run_destroy(run);
    }
    for (int k = 0; k < 3; ++k) {
        double mean = sum[k] / SEEDS, se = sqrt((sum2[k] / SEEDS - mean * mean) / (SEEDS - 1));
        double spec = sqrt(r->channels[fb_spectral_channel(r, names[k])].m[0]);
        assert_true(fabs(mean - spec) <= 3.0 * se);
    }
    int compared = 0;
    for (int i = 0; i < cells; ++i) {
        const fbSpectralChannel* ch = &r->channels[r->cell_channel[0] + i];
        double rice = fb_rice_rate(ch->m[0], ch->m[2], ch->mean, r->s0) * def.sim.duration;
        if (rice < 20.0) {
            continue;
        }
        double mean = csum[i] / SEEDS, se = sqrt((csum2[i] / SEEDS - mean * mean) / (SEEDS - 1));
        assert_true(fabs(mean - rice) <= 3.0 * se);
        compared++;
    }
    assert_true(compared >= 3);
    fb_spectral_result_destroy(r);
}

/* ---- The frequency grid ------------------------------------------------------------------------
 */

/* The spectral run of the default pontoon on a grid of n frequencies. */
static fbSpectralResult* grid_run(const fbCaseDef* def, int n) {
    char msg[512];
    fbWaves* waves = NULL;
    assert_int_equal(fb_waves_create_grid(&def->waves, def->water.gravity, def->sim.ramp, n, &waves,
                                          msg, sizeof msg),
                     FB_OK);
    fbSimDef sd = def->sim;
    sd.deck = FB_DECK_OFF;
    fbSim* sim = NULL;
    assert_int_equal(fb_sim_create(&def->pontoon, &def->deck, &def->model, &def->water, &def->body,
                                   &sd, waves, &sim, msg, sizeof msg),
                     FB_OK);
    fbSpectralDef spec = fb_spectral_def_default();
    fbSpectralResult* r = NULL;
    assert_int_equal(fb_spectral_sim(sim, def->model.alpha, &spec, &r, msg, sizeof msg), FB_OK);
    fb_sim_destroy(sim);
    fb_waves_destroy(waves);
    return r;
}

static void test_grid(void** state) {
    (void)state;
    fbCaseDef def = fb_case_def_default();
    def.waves.sea.direction = 30.0;
    def.waves.sea.spreading = FB_SPREADING_COS2S;
    def.waves.directions = 9;
    fbSpectralResult* a = grid_run(&def, 200);
    fbSpectralResult* b = grid_run(&def, 400);
    /* The elevation's m0 is the target's within the cut-off band: the midpoint rule on 200 bands
     * of a smooth JONSWAP (bound 0.1 %). */
    char msg[256];
    fbWaves* waves = NULL;
    assert_int_equal(fb_waves_create(&def.waves, def.water.gravity, def.sim.duration, def.sim.ramp,
                                     &waves, msg, sizeof msg),
                     FB_OK);
    double lo, hi, target[5];
    fb_waves_band(waves, &lo, &hi);
    fb_waves_target_moments(waves, lo, hi, target);
    fb_waves_destroy(waves);
    double m0 = a->channels[fb_spectral_channel(a, "zeta")].m[0];
    assert_true(fabs(m0 / target[0] - 1.0) < 1e-3);
    /* Every m0 changes by less than 0.5 % when the frequencies double (the bound). */
    assert_int_equal(a->channel_count, b->channel_count);
    for (int c = 0; c < a->channel_count; ++c) {
        double x = a->channels[c].m[0], y = b->channels[c].m[0];
        if (y > 0.0) {
            assert_true(fabs(x / y - 1.0) < 0.005);
        }
    }
    /* The density integrates to m0. */
    double sum = 0.0;
    for (int f = 0; f < a->frequency_count; ++f) {
        sum += a->S[f] * a->dw[f];
    }
    assert_true(fabs(sum / m0 - 1.0) < 1e-12);
    fb_spectral_result_destroy(a);
    fb_spectral_result_destroy(b);
}

/* The largest relative change of an m0 between two results of one case (channels whose m0 is
 * above 1e-20 of the largest, as the command-line test takes them). */
static double worst_change(const fbSpectralResult* a, const fbSpectralResult* b) {
    assert_int_equal(a->channel_count, b->channel_count);
    double top = 0.0, worst = 0.0;
    for (int c = 0; c < b->channel_count; ++c) {
        top = fmax(top, b->channels[c].m[0]);
    }
    for (int c = 0; c < b->channel_count; ++c) {
        assert_string_equal(a->channels[c].name, b->channels[c].name);
        double x = a->channels[c].m[0], y = b->channels[c].m[0];
        if (y > 1e-20 * top) {
            worst = fmax(worst, fabs(x / y - 1.0));
        }
    }
    return worst;
}

static void test_bridge_grid(void** state) {
    (void)state;
    /* A three-pontoon bridge (straight, 125 m spans, no structural damping, the built-in
     * coefficients pinned), the 100-year sea from 45 deg. Its girder modes are lightly damped and
     * the uniform grid does not converge: measured 45 % between 100 and 200 frequencies (the
     * check below asks for more than the 0.5 %, so that the refined grid is shown to be
     * needed). The adaptive grid (fbSpectralDef.refine) from 100 and from 200 frequencies (2250
     * and 2280 after refinement): every m0 within 0.5 % (the bound; measured 5e-5), and
     * each fixed point's change within the tolerance. */
    fbCaseDef def = fb_case_def_default();
    def.bridge.bridge.pontoon_count = 3;
    def.bridge.bridge.radius = 0.0;
    def.body.wamit_prefix[0] = '\0';
    def.waves.sea.direction = 45.0;
    char msg[512];
    fbSpectralResult* r[4] = {NULL, NULL, NULL, NULL};
    for (int k = 0; k < 4; ++k) {
        fbSpectralDef sd = fb_spectral_def_default();
        sd.refine = k < 2;
        assert_int_equal(
            fb_spectral_case(&def, NULL, k % 2 ? 200 : 100, &sd, &r[k], NULL, msg, sizeof msg),
            FB_OK);
        assert_true(r[k]->change <= sd.tolerance);
    }
    double refined = worst_change(r[0], r[1]), uniform = worst_change(r[2], r[3]);
    printf("bridge grid: refined %d and %d frequencies, worst m0 change %.3g; uniform %.3g\n",
           r[0]->frequency_count, r[1]->frequency_count, refined, uniform);
    assert_true(refined < 0.005);
    assert_true(uniform > 0.005);
    for (int k = 0; k < 4; ++k) {
        fb_spectral_result_destroy(r[k]);
    }
}

/* ---- A bridge ----------------------------------------------------------------------------------
 */

/* A channel's running statistics from the bridge's rows. */
typedef struct Channel {
    int index;
    fbChannelStats stats;
} Channel;

static int channel_sample(void* user, double t, const double* values, const fbBridgeSimState* st,
                          long step, long steps) {
    (void)t, (void)st, (void)step, (void)steps;
    Channel* c = user;
    if (values) {
        fb_channel_add(&c->stats, values[c->index]);
    }
    return 0;
}

static void test_bridge(void** state) {
    (void)state;
    /* Three pontoons on a straight girder 125 m apart, the 100-year sea from 45 deg, drag on,
     * Rayleigh damping a = 0.02 1/s, b = 0.002 s; 1180 s after a 20 s ramp. The time domain's
     * standard deviations against the frequency domain's on its own components. Heave, pitch
     * and the girder's vertical moment My at the middle pontoon: measured within 0.8 %, bound 1 %
     * (the issue's). The lateral motions and the torsion T start more slowly from rest (their
     * girder modes are the least damped): 3 % below in this record, 0.6 % over 3 hours
     * (docs/theory.md); they are not asserted here. */
    fbCaseDef def = fb_case_def_default();
    def.bridge.bridge.pontoon_count = 3;
    def.bridge.bridge.radius = 0.0;
    def.bridge.rayleigh[0] = 0.02;
    def.bridge.rayleigh[1] = 0.002;
    def.waves.sea.direction = 45.0;
    def.sim.duration = 1180.0;
    char msg[512];
    fbBridgeRun* run = NULL;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &run, msg, sizeof msg, NULL, 0), FB_OK);
    int ns = fb_bridge_run_station_count(run);
    fbBridgeStation* st = malloc((size_t)ns * sizeof *st);
    for (int i = 0; i < ns; ++i) {
        st[i] = *fb_bridge_run_station(run, i);
    }
    fbSpectralDef sd = fb_spectral_def_default();
    sd.coherent = 1;
    fbSpectralResult* r = NULL;
    assert_int_equal(fb_spectral_bridge(fb_bridge_run_sim(run), def.model.alpha, st, ns, &sd, &r,
                                        msg, sizeof msg),
                     FB_OK);
    assert_true(r->iterations > 1 && r->change <= sd.tolerance);
    fbBridgeRunStats* stats = NULL;
    assert_int_equal(fb_bridge_run_stats_create(run, &stats), FB_OK);
    Channel my = {3 * FB_BRIDGE_PONTOON_CHANNELS + FB_BRIDGE_STATION_CHANNELS + FB_BRIDGE_S_MY,
                  {0, INFINITY, -INFINITY, 0.0, 0.0}};
    char name[32];
    assert_string_equal(fb_bridge_run_channel_name(run, my.index, name, sizeof name), "s02_My");
    assert_int_equal(fb_bridge_run_model(run, 1, stats, channel_sample, &my, NULL, msg, sizeof msg),
                     FB_OK);
    double my_spec = sqrt(r->channels[fb_spectral_channel(r, "s02_My")].m[0]);
    assert_true(fabs(fb_channel_std(&my.stats) / my_spec - 1.0) < 0.01);
    /* Pontoon 2's heave and roll about its long axis (eta3, eta5). */
    const int dofs[2] = {2, 4};
    for (int k = 0; k < 2; ++k) {
        snprintf(name, sizeof name, "p02_eta%d", dofs[k] + 1);
        double spec = sqrt(r->channels[fb_spectral_channel(r, name)].m[0]);
        double td = fb_channel_std(&stats->eta[6 * 1 + dofs[k]]);
        assert_true(fabs(td / spec - 1.0) < 0.01);
    }
    fb_bridge_run_stats_destroy(stats);
    fb_spectral_result_destroy(r);
    free(st);
    fb_bridge_run_destroy(run);
}

/* ---- Sea states through one model ---------------------------------------------------------------
 */

typedef struct Kept {
    int count, stop_after; /* stop_after: return 1 after this many (0: never) */
    double* m0[6];         /* per sea state index: its channels' m0 */
    int channels;
} Kept;

/* Keeps each sea state's m0 (the callback's result is valid during the call only). */
static int keep_m0(void* user, int index, const fbSpectralResult* r) {
    Kept* k = user;
    k->channels = r->channel_count;
    k->m0[index] = malloc((size_t)r->channel_count * sizeof *k->m0[index]);
    assert_non_null(k->m0[index]);
    for (int c = 0; c < r->channel_count; ++c) {
        k->m0[index][c] = r->channels[c].m[0];
    }
    k->count++;
    return k->stop_after > 0 && k->count >= k->stop_after;
}

static void test_sea_states(void** state) {
    (void)state;
    /* A three-pontoon bridge (built-in coefficients pinned) in six sea states (Hs 1-3 m, Tp 4-7 s,
     * 30 and 60 deg) through one model, each sea state's linearisation started from its
     * neighbour's fixed point. Every m0 must equal that of the same sea state solved first, from
     * the fluid's standard deviations, on the same unit components (the same union of bands: the
     * other five given again but turned by 100 deg, so that they sort after it and their
     * directions carry none of its weight) within 1e-3: both stop where no standard deviation
     * changes by more than 1e-4 of itself, so their linearisations differ by about that much and
     * a response's m0 by a few times it. */
    enum { N = 6 };
    fbCaseDef cases[N];
    for (int i = 0; i < N; ++i) {
        cases[i] = fb_case_def_default();
        cases[i].bridge.bridge.pontoon_count = 3;
        cases[i].bridge.bridge.radius = 0.0;
        cases[i].body.wamit_prefix[0] = '\0';
        cases[i].waves.sea.hs = 1.0 + 0.4 * i;
        cases[i].waves.sea.tp = 4.0 + 0.6 * i;
        cases[i].waves.sea.direction = i % 2 ? 30.0 : 60.0;
    }
    char msg[512];
    Kept all;
    memset(&all, 0, sizeof all);
    int reused = 0;
    assert_int_equal(
        fb_spectral_sea_states(cases, N, NULL, 100, keep_m0, &all, &reused, msg, sizeof msg),
        FB_OK);
    assert_int_equal(reused, 1);
    assert_int_equal(all.count, N);
    double worst = 0.0;
    for (int i = 0; i < N; ++i) {
        fbCaseDef alone[N];
        alone[0] = cases[i];
        for (int j = 1, k = 0; j < N; ++k) {
            if (k != i) {
                alone[j] = cases[k];
                alone[j++].waves.sea.direction = cases[i].waves.sea.direction + 100.0;
            }
        }
        Kept one;
        memset(&one, 0, sizeof one);
        one.stop_after = 1;
        assert_int_equal(
            fb_spectral_sea_states(alone, N, NULL, 100, keep_m0, &one, &reused, msg, sizeof msg),
            FB_OK);
        assert_non_null(one.m0[0]);
        assert_int_equal(one.channels, all.channels);
        for (int c = 0; c < all.channels; ++c) {
            double x = all.m0[i][c], y = one.m0[0][c];
            if (y > 0.0) {
                worst = fmax(worst, fabs(x / y - 1.0));
            }
        }
        free(one.m0[0]);
    }
    printf("sea states through one model: worst m0 change against each alone %.3g\n", worst);
    assert_true(worst < 1e-3);
    for (int i = 0; i < N; ++i) {
        free(all.m0[i]);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rice),           cmocka_unit_test(test_pontoon_spread_sea),
        cmocka_unit_test(test_regular_rao),    cmocka_unit_test(test_regular_rao_memory),
        cmocka_unit_test(test_grid),           cmocka_unit_test(test_bridge),
        cmocka_unit_test(test_rayleigh_seeds), cmocka_unit_test(test_bridge_grid),
        cmocka_unit_test(test_sea_states),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
