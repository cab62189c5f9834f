/* The coupled bridge (bridge_sim.h): one pontoon on a massless girder against the single-pontoon
 * solver (with constant coefficients, with the shallow-water deck model, and with the radiation
 * memory of the WAMIT hemisphere), the
 * phase of a long-crested wave along a straight bridge, a two-pontoon static case by hand, the
 * energy of undamped free vibration, and its loss to radiation damping. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/freeboard.h>

#include "bridge_private.h"

#define PI 3.14159265358979323846

/* The WAMIT hemisphere of tests/data/wamit (radius 5 m, 50 m of water). */
#define SPHERE FB_TEST_DATA_DIR "/wamit/sphere/sphere"

/* The pontoon type and the run, as for one pontoon. */
typedef struct Case {
    fbPontoonDef pontoon;
    fbDeckDef deck;
    fbDeckModelDef model;
    fbWaterDef water;
    fbBodyDef body;
    fbSimDef sim;
    fbBridgeSimDef bridge;
} Case;

static Case make_case(void) {
    Case c;
    c.pontoon = fb_pontoon_def_default();
    c.deck = fb_deck_def_default();
    c.model = fb_deck_model_def_default();
    c.water = fb_water_def_default();
    c.body = fb_body_def_default();
    memset(c.body.springs, 0, sizeof c.body.springs);
    c.sim = fb_sim_def_default();
    c.bridge = fb_bridge_sim_def_default();
    return c;
}

/* A straight girder along +x at a constant height of 14 m with `count` pontoons `spacing` apart
 * (one spacing from each abutment). */
static void straight(Case* c, int count, double spacing) {
    fbBridgeDef* b = &c->bridge.bridge;
    b->radius = 0.0;
    b->pontoon_count = count;
    b->length = spacing * (count + 1);
    for (int i = 0; i < count; ++i) {
        b->heights[i] = 14.0;
    }
    b->end_heights[0] = b->end_heights[1] = 14.0;
}

/* Regular long-crested waves of height H [m], period T [s], travelling towards `dir` [deg]. */
static fbWaves* regular(const Case* c, double H, double T, double dir) {
    fbWaveDef w = fb_wave_def_default();
    w.sea.spectrum = FB_SPECTRUM_REGULAR;
    w.sea.hs = H;
    w.sea.tp = T;
    w.sea.direction = dir;
    w.ramp = c->sim.ramp;
    fbWaves* waves = NULL;
    char msg[256] = "";
    if (fb_waves_create(&w, c->water.gravity, c->sim.duration, c->sim.ramp, &waves, msg,
                        sizeof msg) != FB_OK) {
        fail_msg("waves: %s", msg);
    }
    return waves;
}

static fbBridgeSim* make_bridge(const Case* c, const fbWaves* waves) {
    fbBridgeSim* m = NULL;
    char msg[512] = "";
    if (fb_bridge_sim_create(&c->bridge, &c->pontoon, &c->deck, &c->model, &c->water, &c->body,
                             &c->sim, waves, &m, msg, sizeof msg) != FB_OK) {
        fail_msg("fb_bridge_sim_create: %s", msg);
    }
    return m;
}

/* Inverts a 6x6 matrix in place (Gauss-Jordan, partial pivoting). */
static void invert6(double a[36]) {
    double b[36];
    memset(b, 0, sizeof b);
    for (int i = 0; i < 6; ++i) {
        b[7 * i] = 1.0;
    }
    for (int c = 0; c < 6; ++c) {
        int p = c;
        for (int i = c + 1; i < 6; ++i) {
            if (fabs(a[6 * i + c]) > fabs(a[6 * p + c])) {
                p = i;
            }
        }
        for (int j = 0; j < 6; ++j) {
            double t = a[6 * c + j];
            a[6 * c + j] = a[6 * p + j];
            a[6 * p + j] = t;
            t = b[6 * c + j];
            b[6 * c + j] = b[6 * p + j];
            b[6 * p + j] = t;
        }
        double d = a[7 * c];
        assert_true(d != 0.0);
        for (int j = 0; j < 6; ++j) {
            a[6 * c + j] /= d;
            b[6 * c + j] /= d;
        }
        for (int i = 0; i < 6; ++i) {
            if (i != c) {
                double f = a[6 * i + c];
                for (int j = 0; j < 6; ++j) {
                    a[6 * i + j] -= f * a[6 * c + j];
                    b[6 * i + j] -= f * b[6 * c + j];
                }
            }
        }
    }
    memcpy(a, b, sizeof b);
}

/* ---- One pontoon on a massless girder = the single-pontoon solver ------------------------ */

/* The girder is massless and undamped, so its dofs follow the pontoon statically and the pontoon
 * sees exactly the girder's stiffness condensed to its body node: the single-pontoon solver with
 * that 6x6 spring (turned into the pontoon's body frame) must give the same run. Steps both in the
 * waves and returns, per motion of the body (and the deck's Fz as the seventh), the largest
 * difference and the largest value; `wet` receives the steps with water on deck. */
static void one_pontoon_compare(const Case* c, const fbWaves* waves, double dmax[7], double vmax[7],
                                int* wet) {
    fbBridgeSim* m = make_bridge(c, waves);
    const fbBridge* br = fb_bridge_sim_bridge(m);
    const fbBeam* beam = br->beam;
    const int n = fb_beam_dof_count(beam);
    assert_int_equal(fb_bridge_sim_pontoon_count(m), 1);

    /* The condensed girder stiffness at the body node, (flexibility)^-1 in the global frame,
     * turned into the body frame (Q G Q^T, Q = diag(R, R)), less the hydrostatics. */
    double flex[36], loads[6], Mp[36], Bp[36], Cp[36], Gb[36];
    double* u = calloc((size_t)n, sizeof *u);
    for (int k = 0; k < 6; ++k) {
        memset(loads, 0, sizeof loads);
        loads[k] = 1.0;
        assert_int_equal(fb_bridge_sim_static(m, loads, u), FB_OK);
        double mo[6];
        fb_beam_node_motion(beam, u, br->pontoons[0].body_node, mo);
        for (int i = 0; i < 6; ++i) {
            flex[6 * i + k] = mo[i];
        }
    }
    invert6(flex);
    const double h = br->pontoons[0].heading * PI / 180.0;
    double Q[36];
    memset(Q, 0, sizeof Q);
    const double R[9] = {sin(h), -cos(h), 0.0, cos(h), sin(h), 0.0, 0.0, 0.0, 1.0};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            Q[6 * i + j] = Q[6 * (i + 3) + j + 3] = R[3 * i + j];
        }
    }
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            double sum = 0.0;
            for (int k = 0; k < 6; ++k) {
                for (int l = 0; l < 6; ++l) {
                    sum += Q[6 * i + k] * flex[6 * k + l] * Q[6 * j + l];
                }
            }
            Gb[6 * i + j] = sum;
        }
    }
    fb_sim_matrices(fb_bridge_sim_pontoon(m, 0), Mp, Bp, Cp);
    Case single = *c;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            double kij = Gb[6 * i + j] - Cp[6 * i + j];
            double kji = Gb[6 * j + i] - Cp[6 * j + i];
            single.body.springs[6 * i + j] = 0.5 * (kij + kji);
        }
    }
    single.sim.position[0] = br->pontoons[0].body[0];
    single.sim.position[1] = br->pontoons[0].body[1];
    single.sim.heading = br->pontoons[0].heading;
    char msg[512] = "";
    fbSim* sim = NULL;
    assert_int_equal(fb_sim_create(&single.pontoon, &single.deck, &single.model, &single.water,
                                   &single.body, &single.sim, waves, &sim, msg, sizeof msg),
                     FB_OK);
    assert_true((fb_sim_memory(sim, NULL) != NULL) ==
                (fb_sim_memory(fb_bridge_sim_pontoon(m, 0), NULL) != NULL));
    fbSimState* ss = NULL;
    fbBridgeSimState* bs = NULL;
    assert_int_equal(fb_sim_state_create(sim, &ss), FB_OK);
    assert_int_equal(fb_bridge_sim_state_create(m, &bs), FB_OK);
    assert_int_equal(fb_sim_step_count(sim), fb_bridge_sim_step_count(m));

    /* Step both; the largest difference and value of each motion, and of the deck's Fz. */
    memset(dmax, 0, 7 * sizeof dmax[0]);
    memset(vmax, 0, 7 * sizeof vmax[0]);
    *wet = 0;
    for (long k = 0; k < fb_sim_step_count(sim); ++k) {
        assert_int_equal(fb_sim_step(sim, ss, msg, sizeof msg), FB_OK);
        assert_int_equal(fb_bridge_sim_step(m, bs, msg, sizeof msg), FB_OK);
        fbSimSample a, b;
        fb_sim_sample(sim, ss, &a);
        fb_bridge_sim_sample(m, bs, 0, &b);
        assert_true(fabs(a.t - b.t) < 1e-9);
        for (int i = 0; i < 6; ++i) {
            dmax[i] = fmax(dmax[i], fabs(a.eta[i] - b.eta[i]));
            vmax[i] = fmax(vmax[i], fabs(a.eta[i]));
        }
        dmax[6] = fmax(dmax[6], fabs(a.deck.Fz - b.deck.Fz));
        vmax[6] = fmax(vmax[6], fabs(a.deck.Fz));
        *wet += a.deck.wet_cells > 0;
    }
    print_message("one pontoon (heading %.1f deg): wet steps %d, factorisations %ld\n",
                  br->pontoons[0].heading, *wet, fb_bridge_sim_factorisations(bs));
    for (int i = 0; i < 7; ++i) {
        print_message("  %s %d: max %.4g, difference %.3g (relative %.3g)\n",
                      i < 6 ? "eta" : "Fz_deck", i + 1, vmax[i], dmax[i],
                      vmax[i] > 0.0 ? dmax[i] / vmax[i] : 0.0);
    }
    free(u);
    fb_sim_state_destroy(ss);
    fb_sim_destroy(sim);
    fb_bridge_sim_state_destroy(bs);
    fb_bridge_sim_destroy(m);
}

/* Here the girder is ten times the default one (stiff), fixed at both ends 125 m away; oblique
 * regular waves of 8 m at 9 s wet the deck, with drag on. Agreement: 1e-6 of each motion's
 * largest value (observed 1e-11 or less; yaw, which nothing excites, stays at round-off in
 * both). */
static void test_one_pontoon(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 1, 125.0);
    fbBeamSection* z = &c.bridge.bridge.zones[0];
    z->EA *= 10.0, z->EIy *= 10.0, z->EIz *= 10.0, z->GJ *= 10.0;
    z->mass = 0.0;
    z->polar = 0.0;
    c.sim.duration = 60.0;
    c.sim.ramp = 10.0;
    c.sim.dt = 0.05;
    c.sim.output_interval = 0.05;
    fbWaves* waves = regular(&c, 8.0, 9.0, 30.0);
    double dmax[7], vmax[7];
    int wet = 0;
    one_pontoon_compare(&c, waves, dmax, vmax, &wet);
    assert_true(wet > 0);
    for (int i = 0; i < 7; ++i) {
        if (i == 5) {
            /* No yaw excitation (built-in loads): yaw stays at round-off in both. */
            assert_true(vmax[i] < 1e-15 && dmax[i] < 1e-15);
            continue;
        }
        assert_true(vmax[i] > 0.0);
        assert_true(dmax[i] <= 1e-6 * vmax[i]);
    }
    fb_waves_destroy(waves);
}

/* The same with the shallow-water deck model on the pontoon (model.deck: swe, dx 1 m): its flow,
 * sub-steps, water mass and tangent go into the bridge's step as into the single pontoon's, so
 * the two runs agree while the pontoon moves: 1e-6 of each motion's largest value and of the
 * largest deck Fz, as with cells. */
static void test_one_pontoon_swe(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 1, 125.0);
    fbBeamSection* z = &c.bridge.bridge.zones[0];
    z->EA *= 10.0, z->EIy *= 10.0, z->EIz *= 10.0, z->GJ *= 10.0;
    z->mass = 0.0;
    z->polar = 0.0;
    c.model.flow = FB_DECK_SWE;
    c.model.swe.dx = 1.0;
    c.sim.duration = 60.0;
    c.sim.ramp = 10.0;
    c.sim.dt = 0.05;
    c.sim.output_interval = 0.05;
    fbWaves* waves = regular(&c, 8.0, 9.0, 30.0);
    double dmax[7], vmax[7];
    int wet = 0;
    one_pontoon_compare(&c, waves, dmax, vmax, &wet);
    assert_true(wet > 0);
    for (int i = 0; i < 7; ++i) {
        if (i == 5) {
            assert_true(vmax[i] < 1e-15 && dmax[i] < 1e-15);
            continue;
        }
        assert_true(vmax[i] > 0.0);
        assert_true(dmax[i] <= 1e-6 * vmax[i]);
    }
    fb_waves_destroy(waves);
}

/* The wet decks' blocks as a low-rank (Woodbury) update of the linear part's factor against the
 * band refactored with them, on `count` pontoons 125 m apart on the default girder in 8 m, 9 s
 * waves towards `dir` (decks wet in most steps). The iteration matrices are the same matrix, so the
 * runs differ by rounding only: each motion and each deck Fz within 1e-9 of its largest value
 * (observed 3e-13 or less; the Newton iterations stop at |da| <= 1e-10 g, so a step that
 * converged one iteration apart in the two would differ by about that). Returns the steps with
 * two or more wet decks; the counters in *updates and *factorisations (low-rank run), *band
 * (the other). */
static int low_rank_compare(int count, double duration, double dir, long* updates,
                            long* factorisations, long* band) {
    Case c = make_case();
    straight(&c, count, 125.0);
    c.sim.duration = duration;
    c.sim.ramp = 10.0;
    fbWaves* waves = regular(&c, 8.0, 9.0, dir);
    fbBridgeSim* m = make_bridge(&c, waves);
    fbBridgeSimState *a = NULL, *b = NULL;
    assert_int_equal(fb_bridge_sim_state_create(m, &a), FB_OK);
    assert_int_equal(fb_bridge_sim_state_create(m, &b), FB_OK);
    fb_bridge_sim_state_low_rank(b, 0);
    char msg[512] = "";
    double dmax[7] = {0}, vmax[7] = {0};
    int wet2 = 0;
    for (long k = 0; k < fb_bridge_sim_step_count(m); ++k) {
        assert_int_equal(fb_bridge_sim_step(m, a, msg, sizeof msg), FB_OK);
        assert_int_equal(fb_bridge_sim_step(m, b, msg, sizeof msg), FB_OK);
        int wet = 0;
        for (int p = 0; p < count; ++p) {
            fbSimSample sa, sb;
            fb_bridge_sim_sample(m, a, p, &sa);
            fb_bridge_sim_sample(m, b, p, &sb);
            for (int i = 0; i < 6; ++i) {
                dmax[i] = fmax(dmax[i], fabs(sa.eta[i] - sb.eta[i]));
                vmax[i] = fmax(vmax[i], fabs(sa.eta[i]));
            }
            dmax[6] = fmax(dmax[6], fabs(sa.deck.Fz - sb.deck.Fz));
            vmax[6] = fmax(vmax[6], fabs(sa.deck.Fz));
            wet += sa.deck.wet_cells > 0;
        }
        wet2 += wet >= 2;
    }
    *updates = fb_bridge_sim_low_rank_updates(a);
    *factorisations = fb_bridge_sim_factorisations(a);
    *band = fb_bridge_sim_factorisations(b);
    print_message("%d pontoons: low rank %ld updates, %ld factorisations; band %ld "
                  "factorisations, %ld updates; steps with two or more wet decks %d\n",
                  count, *updates, *factorisations, *band, fb_bridge_sim_low_rank_updates(b), wet2);
    assert_int_equal(fb_bridge_sim_low_rank_updates(b), 0);
    for (int i = 0; i < 7; ++i) {
        print_message("  %s %d: max %.4g, difference %.3g\n", i < 6 ? "eta" : "Fz_deck", i + 1,
                      vmax[i], dmax[i]);
        assert_true(vmax[i] > 0.0);
        assert_true(dmax[i] <= 1e-9 * vmax[i]);
    }
    fb_bridge_sim_state_destroy(a);
    fb_bridge_sim_state_destroy(b);
    fb_bridge_sim_destroy(m);
    fb_waves_destroy(waves);
    return wet2;
}

/* Three pontoons, waves at 30 deg: every change of the blocks is a low-rank update (no
 * refactorisation). Fourteen in waves across the girder (90 deg: all in phase), more than the
 * half-bandwidth, 11, the most wet pontoons the update takes: steps with more wet decks refactor
 * the band, the others are updated, and both agree with the band run. */
static void test_low_rank_update(void** state) {
    (void)state;
    long updates, factorisations, band;
    assert_true(low_rank_compare(3, 40.0, 30.0, &updates, &factorisations, &band) > 0);
    assert_true(updates > 100);
    assert_int_equal(factorisations, 0);
    assert_true(band > 100);
    assert_true(low_rank_compare(14, 20.0, 90.0, &updates, &factorisations, &band) > 0);
    assert_true(updates > 0 && factorisations > 0);
    assert_true(band > 0);
}

/* Loads the WAMIT hemisphere of tests/data into d (the test fails when it is missing). Returns
 * 1. */
static int load_sphere(fbWamitData* d) {
    char msg[512] = "";
    if (fb_wamit_load(SPHERE, 1025.0, 9.81, 1.0, NULL, d, msg, sizeof msg) != FB_OK) {
        fail_msg("wamit: %s", msg);
    }
    return 1;
}

/* The same with the radiation memory: the WAMIT hemisphere (mass from its .mmx, A_inf and the
 * convolution over 40 s of K or its state-space model, both run; its excitation) as the pontoon,
 * turned 35 deg off the girder's normal so that the rings, the history force and K0 pass through
 * the rotation, on a massless girder a thousand times softer than the default (so that the body
 * moves at its own frequencies and the memory matters), in 2 m, 6 s waves at 30 deg that wet its
 * deck (667 of 1400 steps). Agreement: 1e-6 of each motion's and the deck Fz's largest value, as
 * without the memory (observed 2.4e-12 or less, deck Fz 5e-14; yaw, moved only by the girder's
 * couplings, against the largest rotation). (The hemisphere under the default pontoon's 53 m deck
 * is unstable in the single-pontoon solver itself: a deck's water far heavier than the body.) Not
 * tighter, for the same reason as without the memory: the two converge to the Newton tolerance by
 * different iterations (the bridge's is a modified Newton without the drag's derivative) and the
 * condensed spring carries the round-off of inverting the flexibility. */
static void test_one_pontoon_memory(void** state) {
    (void)state;
    fbWamitData wd;
    if (!load_sphere(&wd)) {
        skip();
    }
    /* The band is symmetric, so the bridge takes the symmetric part of a pontoon's mass; WAMIT's
     * A_inf is not quite symmetric (A15 -39.91 against A51 -39.81 kg m), so it is made so here
     * for both solvers (with it as read they agree to 5e-8). K(0)'s skew part is the bridge's
     * own business (a load), and is left as it is. */
    double* Ai = wd.radiation.A_inf;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < i; ++j) {
            Ai[6 * i + j] = Ai[6 * j + i] = 0.5 * (Ai[6 * i + j] + Ai[6 * j + i]);
        }
    }
    /* Both models of the memory: the convolution, and the state-space fits with their states
     * in the rings' buffers. */
    const int modes[2] = {FB_MEMORY_CONVOLUTION, FB_MEMORY_STATE_SPACE};
    for (int mode = 0; mode < 2; ++mode) {
        Case c = make_case();
        straight(&c, 1, 125.0);
        c.bridge.bridge.heading_offset[0] = 35.0;
        fbBeamSection* z = &c.bridge.bridge.zones[0];
        z->EA *= 1e-3, z->EIy *= 1e-3, z->EIz *= 1e-3, z->GJ *= 1e-3, z->GAy *= 1e-3,
            z->GAz *= 1e-3;
        z->mass = 0.0;
        z->polar = 0.0;
        /* A deck of the hemisphere's size (a 10 m circle, 0.8 m above still water), so that the
         * water on deck and the memory act together. */
        c.pontoon.length = c.pontoon.beam = 10.0;
        c.pontoon.freeboard = 0.8;
        c.body.wamit = &wd;
        c.body.excitation = FB_EXCITATION_WAMIT;
        c.body.radiation_memory = modes[mode];
        /* The .mmx mass and the displaced volume leave a static heave force; the bridge on a
         * massless girder starts with a = 0 (its mass band is singular) where the single pontoon
         * solves for its first acceleration, so the force is cancelled and both start at rest. */
        c.body.load[2] = -(1025.0 * 9.81 * wd.volume - wd.mass * 9.81);
        c.sim.duration = 60.0;
        c.sim.ramp = 10.0;
        c.sim.dt = 0.05;
        c.sim.output_interval = 0.05;
        fbWaves* waves = regular(&c, 2.0, 6.0, 30.0);
        double dmax[7], vmax[7];
        int wet = 0;
        one_pontoon_compare(&c, waves, dmax, vmax, &wet);
        assert_true(wet > 0);
        const double rot = fmax(vmax[3], fmax(vmax[4], vmax[5]));
        for (int i = 0; i < 7; ++i) {
            /* Yaw (no excitation or memory of its own: the girder's couplings) against the largest
             * rotation. */
            assert_true(vmax[i] > 0.0);
            assert_true(dmax[i] <= 1e-6 * (i == 5 ? rot : vmax[i]));
        }
        fb_waves_destroy(waves);
    }
    fb_wamit_free(&wd);
}

/* ---- The phase k dx along a straight bridge ---------------------------------------------- */

/* A regular wave travelling along a straight bridge (+x) reaches pontoon p with the phase
 * -k (x_p - x_0) of pontoon 0: the first-harmonic amplitudes of the incident elevation at the
 * body origins and of the Froude-Krylov heave force, by projection over whole periods, agree in
 * size within 1e-9 and in phase within 1e-9 rad. */
static void test_phase(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 5, 90.0);
    const double T = 8.0;
    c.sim.duration = 5 * T;
    c.sim.ramp = 10.0;
    c.sim.output_interval = c.sim.dt;
    fbWaves* waves = regular(&c, 2.0, T, 0.0);
    fbWaveComponents wc = fb_waves_components(waves);
    assert_int_equal(wc.count, 1);
    const double k = wc.k[0], w = wc.w[0];
    fbBridgeSim* m = make_bridge(&c, waves);
    const fbBridge* br = fb_bridge_sim_bridge(m);
    fbBridgeSimState* bs = NULL;
    assert_int_equal(fb_bridge_sim_state_create(m, &bs), FB_OK);
    double complex Z[5] = {0}, E[5] = {0};
    char msg[256];
    for (long s = 0; s < fb_bridge_sim_step_count(m); ++s) {
        assert_int_equal(fb_bridge_sim_step(m, bs, msg, sizeof msg), FB_OK);
        double t = fb_bridge_sim_time(bs);
        if (t <= 1e-9) {
            continue; /* whole periods in (0, 5 T] */
        }
        for (int p = 0; p < 5; ++p) {
            fbSimSample smp;
            fb_bridge_sim_sample(m, bs, p, &smp);
            Z[p] += smp.zeta * cexp(-I * w * t);
            E[p] += smp.exc[2] * cexp(-I * w * t);
        }
    }
    for (int p = 1; p < 5; ++p) {
        double dx = br->pontoons[p].body[0] - br->pontoons[0].body[0];
        double complex expect = cexp(-I * k * dx);
        double complex rz = Z[p] / Z[0], re = E[p] / E[0];
        print_message("pontoon %d: dx %.1f m, k dx mod 2 pi %.9f rad, lag of zeta %.9f, of the "
                      "heave force %.9f rad\n",
                      p, dx, fmod(k * dx, 2.0 * PI), fmod(-carg(rz) + 2.0 * PI, 2.0 * PI),
                      fmod(-carg(re) + 2.0 * PI, 2.0 * PI));
        assert_true(cabs(rz - expect) < 1e-9);
        assert_true(cabs(re - expect) < 1e-9);
    }
    fb_bridge_sim_state_destroy(bs);
    fb_bridge_sim_destroy(m);
    fb_waves_destroy(waves);
}

/* ---- Two pontoons, static, by hand ------------------------------------------------------- */

/* Two pontoons s = 125 m apart on a straight girder with free ends (zero end springs), weak
 * horizontal springs at the pontoons (1 kN/m, 1 kN m/rad) so that nothing drifts, a vertical load
 * P on pontoon 0. Split into symmetric and antisymmetric halves: symmetric, the segment between
 * the pontoons does not bend, w_s = P / (2 k); antisymmetric (w, theta at pontoon 0, -w, theta at
 * pontoon 1), with k the heave and k_t the pitch stiffness of a pontoon and the Euler-Bernoulli
 * segment (the free overhangs carry nothing):
 *   (k + 24 EI / s^3) w + 12 EI / s^2 theta = P / 2,   12 EI / s^2 w + (k_t + 6 EI / s) theta = 0.
 * Heave at the two pontoons: w_s + w and w_s - w, within 1e-6 relative. */
static void test_two_pontoon_static(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 2, 125.0);
    fbBridgeDef* b = &c.bridge.bridge;
    b->ends[0] = b->ends[1] = FB_BRIDGE_END_SPRING;
    memset(b->end_springs, 0, sizeof b->end_springs);
    b->zones[0].GAy = b->zones[0].GAz = 0.0; /* Euler-Bernoulli, as the hand solution */
    c.body.springs[0] = c.body.springs[7] = 1e3;
    c.body.springs[35] = 1e3;
    fbBridgeSim* m = make_bridge(&c, NULL);
    const fbBridge* br = fb_bridge_sim_bridge(m);
    double Mp[36], Bp[36], Cp[36];
    fb_sim_matrices(fb_bridge_sim_pontoon(m, 0), Mp, Bp, Cp);
    assert_true(fabs(Cp[6 * 2 + 4]) < 1e-9 * Cp[14]); /* no heave-pitch coupling */
    const double k = Cp[14], kt = Cp[28], EI = b->zones[0].EIy, s = 125.0, P = 1e6;

    /* By hand. */
    double a11 = k + 24.0 * EI / (s * s * s), a12 = 12.0 * EI / (s * s);
    double a22 = kt + 6.0 * EI / s;
    double det = a11 * a22 - a12 * a12;
    double wa = 0.5 * P * a22 / det, ws = 0.5 * P / k;

    /* The model. */
    int n = fb_beam_dof_count(br->beam);
    double* u = calloc((size_t)n, sizeof *u);
    double loads[12] = {0};
    loads[2] = -P;
    assert_int_equal(fb_bridge_sim_static(m, loads, u), FB_OK);
    double m0[6], m1[6];
    fb_beam_node_motion(br->beam, u, br->pontoons[0].body_node, m0);
    fb_beam_node_motion(br->beam, u, br->pontoons[1].body_node, m1);
    print_message("two pontoons: w0 %.9g m (hand %.9g), w1 %.9g m (hand %.9g)\n", m0[2], -(ws + wa),
                  m1[2], -(ws - wa));
    assert_true(fabs(m0[2] + (ws + wa)) < 1e-6 * (ws + wa));
    assert_true(fabs(m1[2] + (ws - wa)) < 1e-6 * (ws + wa));
    free(u);
    fb_bridge_sim_destroy(m);
}

/* ---- The pontoon mass in a bridge ------------------------------------------------------- */

/* body.mass 0 in a bridge: each pontoon takes its displaced mass less its share of the girder's
 * mass (the static reaction with the girder clamped at the pontoons) and the share's weight as a
 * load. Five pontoons on a straight girder of six equal 125 m spans between fixed ends, rigid
 * (massless) columns: each span is a fixed-ended beam under its own weight, so each pontoon
 * carries one span's mass, w L (the abutments half a span each); 1e-6 relative for the supports'
 * penalty stiffness (bridge_mass.c; measured 1.6e-7 at the end spans, 1e-12 inside). At rest in
 * still water the static balance of every pontoon is zero (to round-off against the 3.7e7 N of
 * its buoyancy) and 60 s of stepping leave every pontoon's heave below 1e-9 m: no drift of the
 * mean heave. */
static void test_girder_shares(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 5, 125.0);
    c.sim.duration = 60.0;
    c.sim.ramp = 0.0;
    const double wL = c.bridge.bridge.zones[0].mass * 125.0;
    double share[5];
    char msg[256] = "";
    assert_int_equal(
        fb_bridge_girder_shares(&c.bridge.bridge, c.water.gravity, share, msg, sizeof msg), FB_OK);
    fbBridgeSim* m = make_bridge(&c, NULL);
    for (int p = 0; p < 5; ++p) {
        double load[6], mass, displaced;
        fb_sim_static_balance(fb_bridge_sim_pontoon(m, p), load, &mass, &displaced);
        print_message("pontoon %d: share %.6f t (w L %.6f t), mass %.6f t of %.6f t displaced, "
                      "static heave force %.3g N\n",
                      p + 1, share[p] / 1e3, wL / 1e3, mass / 1e3, displaced / 1e3, load[2]);
        assert_true(fabs(share[p] - wL) < 1e-6 * wL);
        assert_true(fabs(mass - (displaced - share[p])) < 1e-9 * displaced);
        assert_true(fabs(load[2]) < 1e-6 * displaced * c.water.gravity);
    }

    /* Still water: no drift. */
    fbBridgeSimState* st = NULL;
    assert_int_equal(fb_bridge_sim_state_create(m, &st), FB_OK);
    const fbBridge* br = fb_bridge_sim_bridge(m);
    double worst = 0.0;
    for (long k = 0; k < fb_bridge_sim_step_count(m); ++k) {
        assert_int_equal(fb_bridge_sim_step(m, st, msg, sizeof msg), FB_OK);
        for (int p = 0; p < 5; ++p) {
            double u[6];
            fb_beam_node_motion(br->beam, fb_bridge_sim_displacement(st), br->pontoons[p].body_node,
                                u);
            worst = fmax(worst, fabs(u[2]));
        }
    }
    print_message("still water, %ld steps: largest |heave| %.3g m\n", fb_bridge_sim_step_count(m),
                  worst);
    assert_true(worst < 1e-9);
    fb_bridge_sim_state_destroy(st);
    fb_bridge_sim_destroy(m);
}

/* A share at least the displaced mass is refused, naming the pontoon and the masses. */
static void test_girder_share_too_heavy(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 3, 125.0);
    c.bridge.bridge.zones[0].mass = 40000.0; /* 5000 t a span against 3803 t displaced */
    fbBridgeSim* m = NULL;
    char msg[512] = "";
    assert_int_equal(fb_bridge_sim_create(&c.bridge, &c.pontoon, &c.deck, &c.model, &c.water,
                                          &c.body, &c.sim, NULL, &m, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_non_null(strstr(msg, "body.mass"));
    assert_non_null(strstr(msg, "pontoon 1"));
    assert_null(m);
}

/* ---- Moorings at chosen pontoons -------------------------------------------------------- */

/* Solves the n x n system a x = b in place (Gauss elimination, partial pivoting; b becomes x). */
static void solve_small(int n, double* a, double* b) {
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int i = c + 1; i < n; ++i) {
            if (fabs(a[n * i + c]) > fabs(a[n * p + c])) {
                p = i;
            }
        }
        for (int j = 0; j < n; ++j) {
            double t = a[n * c + j];
            a[n * c + j] = a[n * p + j];
            a[n * p + j] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int i = c + 1; i < n; ++i) {
            double f = a[n * i + c] / a[n * c + c];
            for (int j = c; j < n; ++j) {
                a[n * i + j] -= f * a[n * c + j];
            }
            b[i] -= f * b[c];
        }
    }
    for (int i = n - 1; i >= 0; --i) {
        for (int j = i + 1; j < n; ++j) {
            b[i] -= a[n * i + j] * b[j];
        }
        b[i] /= a[n * i + i];
    }
}

/* The two-pontoon bridge of test_two_pontoon_static with a heave mooring k_m = k / 2 at the
 * second pontoon only (p02): the pontoons' heave stiffnesses differ, so the symmetric split no
 * longer applies and the hand solution is the 4 x 4 system of the one span between them (heave
 * w and slope theta at each pontoon; the free overhangs carry nothing):
 *   EI / s^3 [12, 6s, -12, 6s; 6s, 4s^2, -6s, 2s^2; -12, -6s, 12, -6s; 6s, 2s^2, -6s, 4s^2]
 *     + diag(k, k_t, k + k_m, k_t),   load (P, 0, 0, 0).
 * The heave of each pontoon within 1e-6 of itself (observed to 9 digits), with the mooring and
 * without it; the mooring takes a third off p02's heave. */
static void test_mooring_static(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 2, 125.0);
    fbBridgeDef* b = &c.bridge.bridge;
    b->ends[0] = b->ends[1] = FB_BRIDGE_END_SPRING;
    memset(b->end_springs, 0, sizeof b->end_springs);
    b->zones[0].GAy = b->zones[0].GAz = 0.0;
    c.body.springs[0] = c.body.springs[7] = 1e3;
    c.body.springs[35] = 1e3;
    fbBridgeSim* m0 = make_bridge(&c, NULL);
    double Mp[36], Bp[36], Cp[36];
    fb_sim_matrices(fb_bridge_sim_pontoon(m0, 0), Mp, Bp, Cp);
    const double k = Cp[14], kt = Cp[28], km = 0.5 * k, EI = b->zones[0].EIy, s = 125.0, P = 1e6;
    c.bridge.mooring_count = 1;
    memset(&c.bridge.moorings[0], 0, sizeof c.bridge.moorings[0]);
    c.bridge.moorings[0].pontoon = 1;
    c.bridge.moorings[0].stiffness[14] = km;
    fbBridgeSim* m1 = make_bridge(&c, NULL);

    /* By hand, with and without the mooring. */
    double w[2][2];
    for (int moored = 0; moored < 2; ++moored) {
        const double e = EI / (s * s * s);
        double a[16] = {12 * e,    6 * s * e,     -12 * e,    6 * s * e,
                        6 * s * e, 4 * s * s * e, -6 * s * e, 2 * s * s * e,
                        -12 * e,   -6 * s * e,    12 * e,     -6 * s * e,
                        6 * s * e, 2 * s * s * e, -6 * s * e, 4 * s * s * e};
        double f[4] = {P, 0.0, 0.0, 0.0};
        a[0] += k;
        a[5] += kt;
        a[10] += k + (moored ? km : 0.0);
        a[15] += kt;
        solve_small(4, a, f);
        w[moored][0] = -f[0];
        w[moored][1] = -f[2];
    }

    /* The models. */
    double loads[12] = {0};
    loads[2] = -P;
    for (int moored = 0; moored < 2; ++moored) {
        fbBridgeSim* m = moored ? m1 : m0;
        const fbBridge* br = fb_bridge_sim_bridge(m);
        int n = fb_beam_dof_count(br->beam);
        double* u = calloc((size_t)n, sizeof *u);
        assert_int_equal(fb_bridge_sim_static(m, loads, u), FB_OK);
        double a0[6], a1[6];
        fb_beam_node_motion(br->beam, u, br->pontoons[0].body_node, a0);
        fb_beam_node_motion(br->beam, u, br->pontoons[1].body_node, a1);
        print_message("mooring %s: w0 %.9g m (hand %.9g), w1 %.9g m (hand %.9g)\n",
                      moored ? "at p02" : "none", a0[2], w[moored][0], a1[2], w[moored][1]);
        assert_true(fabs(a0[2] - w[moored][0]) < 1e-6 * fabs(w[moored][0]));
        assert_true(fabs(a1[2] - w[moored][1]) < 1e-6 * fabs(w[moored][1]));
        free(u);
    }
    /* The mooring holds p02 up: its heave drops by about a third. */
    assert_true(fabs(w[1][1]) < 0.7 * fabs(w[0][1]));
    fb_bridge_sim_destroy(m0);
    fb_bridge_sim_destroy(m1);
}

/* A full 6x6 mooring in the body frame of a pontoon on a curved bridge with its own heading
 * offset: the global stiffness gains exactly Q^T K_m Q at its body node, so for any displacement
 * u, u^T (K_moored - K) u = u_b^T K_m u_b with u_b = Q u(body node) (within 1e-9 of the largest
 * term). A mooring at a pontoon that does not exist is refused with its index named. */
static void test_mooring_body_frame(void** state) {
    (void)state;
    Case c = make_case();
    fbBridgeDef* b = &c.bridge.bridge;
    b->pontoon_count = 3;
    b->length = 500.0;
    b->radius = 800.0;
    b->zone_end[0] = 500.0;
    b->heading_offset[1] = 35.0;
    fbBridgeSim* m0 = make_bridge(&c, NULL);
    double Km[36];
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            Km[6 * i + j] = 1e8 / (1.0 + i + j) + (i == j ? 1e9 * (i + 1) : 0.0); /* Hilbert-like */
        }
    }
    c.bridge.mooring_count = 1;
    c.bridge.moorings[0].pontoon = 1;
    memcpy(c.bridge.moorings[0].stiffness, Km, sizeof Km);
    fbBridgeSim* m1 = make_bridge(&c, NULL);
    const fbBridge* br = fb_bridge_sim_bridge(m1);
    const int n = fb_beam_dof_count(br->beam);
    double *u = calloc((size_t)n, sizeof *u), *y0 = calloc((size_t)n, sizeof *y0),
           *y1 = calloc((size_t)n, sizeof *y1);
    unsigned long r = 12345u;
    for (int i = 0; i < n; ++i) {
        r = r * 6364136223846793005u + 1442695040888963407u;
        u[i] = (double)(r >> 11) / 9007199254740992.0 - 0.5;
    }
    fb_beam_band_multiply(fb_bridge_sim_stiffness(m0), u, y0);
    fb_beam_band_multiply(fb_bridge_sim_stiffness(m1), u, y1);
    double q = 0.0, scale = 0.0;
    for (int i = 0; i < n; ++i) {
        q += u[i] * (y1[i] - y0[i]);
        scale += fabs(u[i] * y1[i]);
    }
    double ug[6], ub[6];
    fb_beam_node_motion(br->beam, u, br->pontoons[1].body_node, ug);
    double h = br->pontoons[1].heading * PI / 180.0;
    const double R[9] = {sin(h), -cos(h), 0.0, cos(h), sin(h), 0.0, 0.0, 0.0, 1.0};
    for (int g = 0; g < 2; ++g) {
        for (int i = 0; i < 3; ++i) {
            ub[3 * g + i] =
                R[3 * i] * ug[3 * g] + R[3 * i + 1] * ug[3 * g + 1] + R[3 * i + 2] * ug[3 * g + 2];
        }
    }
    double expect = 0.0;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            expect += ub[i] * Km[6 * i + j] * ub[j];
        }
    }
    print_message("mooring in the body frame (heading %.3f deg): u^T dK u %.12g, u_b^T K_m u_b "
                  "%.12g\n",
                  br->pontoons[1].heading, q, expect);
    assert_true(fabs(q - expect) <= 1e-9 * scale);
    free(u);
    free(y0);
    free(y1);
    fb_bridge_sim_destroy(m0);
    fb_bridge_sim_destroy(m1);

    /* At a pontoon that does not exist. */
    c.bridge.moorings[0].pontoon = 3;
    fbBridgeSim* bad = NULL;
    char msg[256] = "";
    assert_int_equal(fb_bridge_sim_create(&c.bridge, &c.pontoon, &c.deck, &c.model, &c.water,
                                          &c.body, &c.sim, NULL, &bad, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_null(bad);
    assert_string_equal(msg, "bridge.moorings[0].pontoon: must be a pontoon index from 0 to 2, "
                             "got 3");
    c.bridge.moorings[0].pontoon = 0;
    c.bridge.moorings[0].stiffness[1] += 1.0e3;
    assert_int_equal(fb_bridge_sim_create(&c.bridge, &c.pontoon, &c.deck, &c.model, &c.water,
                                          &c.body, &c.sim, NULL, &bad, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_string_equal(msg, "bridge.moorings[0].stiffness: must be a finite symmetric 6x6 "
                             "matrix");
}

/* ---- Bridge keys of case files: the same models ------------------------------------------ */

/* A bridge model from case-file text (resolved as freeboard modes and simulate resolve it). */
static fbBridgeSim* bridge_from_yaml(const char* text) {
    fbCaseDef def;
    char msg[512] = "";
    if (fb_case_load_string(text, strlen(text), "case.yml", &def, msg, sizeof msg) != FB_OK) {
        fail_msg("%s", msg);
    }
    fb_case_resolve_bridge(&def);
    fbBridgeSim* m = NULL;
    if (fb_bridge_sim_create(&def.bridge, &def.pontoon, &def.deck, &def.model, &def.water,
                             &def.body, &def.sim, NULL, &m, msg, sizeof msg) != FB_OK) {
        fail_msg("fb_bridge_sim_create: %s", msg);
    }
    return m;
}

/* 1 if two bands hold the same numbers, bit for bit. */
static int band_same(const fbBeamBand* a, const fbBeamBand* b) {
    return a->n == b->n && a->kd == b->kd &&
           memcmp(a->ab, b->ab, (size_t)(a->kd + 1) * (size_t)a->n * sizeof(double)) == 0;
}

/* Explicit stations at the default spacing, and zones that all have the single girder's
 * section, build exactly (bit for bit) the same bridge as the defaults: the same mass and
 * stiffness bands. Different zones do change the stiffness. */
static void test_case_stations_zones_exact(void** state) {
    (void)state;
    /* Every pontoon at the displaced mass given (with body.mass 0 a girder of another stiffness
     * shares its mass out otherwise, and the masses would differ with it). */
#define FULL_MASS "body:\n  mass: 3803038.262061321\n"
    const char* plain =
        "bridge:\n  pontoons: 3\n  radius: 1000\n  girder: {EIy: 1.5e12}\n" FULL_MASS;
    const char* stations = "bridge:\n  pontoons: 3\n  radius: 1000\n  girder: {EIy: 1.5e12}\n"
                           "  stations: [125, 250, 375]\n" FULL_MASS;
    const char* zones = "bridge:\n  pontoons: 3\n  radius: 1000\n  zones:\n"
                        "    - {end: 140, EIy: 1.5e12}\n    - {end: 260, EIy: 1.5e12}\n"
                        "    - {end: 500, EIy: 1.5e12}\n" FULL_MASS;
    const char* other = "bridge:\n  pontoons: 3\n  radius: 1000\n  zones:\n"
                        "    - {end: 140, EIy: 1.5e12}\n    - {end: 260, EIy: 3.0e12}\n"
                        "    - {end: 500, EIy: 1.5e12}\n" FULL_MASS;
    fbBridgeSim* a = bridge_from_yaml(plain);
    fbBridgeSim* b = bridge_from_yaml(stations);
    fbBridgeSim* c = bridge_from_yaml(zones);
    fbBridgeSim* d = bridge_from_yaml(other);
    assert_true(band_same(fb_bridge_sim_stiffness(a), fb_bridge_sim_stiffness(b)));
    assert_true(band_same(fb_bridge_sim_mass(a), fb_bridge_sim_mass(b)));
    assert_true(band_same(fb_bridge_sim_stiffness(a), fb_bridge_sim_stiffness(c)));
    assert_true(band_same(fb_bridge_sim_mass(a), fb_bridge_sim_mass(c)));
    assert_false(band_same(fb_bridge_sim_stiffness(a), fb_bridge_sim_stiffness(d)));
    assert_true(band_same(fb_bridge_sim_mass(a), fb_bridge_sim_mass(d)));
    fb_bridge_sim_destroy(a);
    fb_bridge_sim_destroy(b);
    fb_bridge_sim_destroy(c);
    fb_bridge_sim_destroy(d);
#undef FULL_MASS
}

/* Spring ends of 1e17 [N/m, N m/rad] on every dof against fixed ends (a straight three-pontoon
 * bridge with beam columns): the static motions of every pontoon under a load in each direction
 * at each pontoon agree within 1e-5 of the largest, and the ten lowest periods within 1e-5
 * relative (observed 1.6e-6 and 1.4e-6). The difference is the springs' flexibility: it scales
 * as 1 / k (1.6e-5 at 1e16, 1.6e-7 at 1e18 for the static motions); beyond 1e17 the periods stop
 * improving, the eigen-solver's round-off on the stiffness's spread taking over. */
static void test_case_spring_end_is_fixed(void** state) {
    (void)state;
    const char* fixed = "bridge:\n  pontoons: 3\n  radius: 0\n  columns: beam\n";
    const char* spring = "bridge:\n  pontoons: 3\n  radius: 0\n  columns: beam\n"
                         "  start: spring\n  start_spring: [1e17, 1e17, 1e17, 1e17, 1e17, 1e17]\n"
                         "  end: spring\n  end_spring: [1e17, 1e17, 1e17, 1e17, 1e17, 1e17]\n";
    fbBridgeSim* a = bridge_from_yaml(fixed);
    fbBridgeSim* b = bridge_from_yaml(spring);
    const fbBridge* ba = fb_bridge_sim_bridge(a);
    const fbBridge* bb = fb_bridge_sim_bridge(b);
    const int na = fb_beam_dof_count(ba->beam), nb = fb_beam_dof_count(bb->beam);
    assert_int_equal(nb, na + 12); /* the ends' dofs are free, on springs */
    double* ua = calloc((size_t)na, sizeof *ua);
    double* ub = calloc((size_t)nb, sizeof *ub);
    double worst = 0.0;
    for (int p = 0; p < 3; ++p) {
        for (int k = 0; k < 6; ++k) {
            double loads[18] = {0};
            loads[6 * p + k] = k < 3 ? 1e6 : 1e8;
            assert_int_equal(fb_bridge_sim_static(a, loads, ua), FB_OK);
            assert_int_equal(fb_bridge_sim_static(b, loads, ub), FB_OK);
            double big = 0.0, diff = 0.0;
            for (int q = 0; q < 3; ++q) {
                double ma[6], mb[6];
                fb_beam_node_motion(ba->beam, ua, ba->pontoons[q].body_node, ma);
                fb_beam_node_motion(bb->beam, ub, bb->pontoons[q].body_node, mb);
                for (int i = 0; i < 6; ++i) {
                    big = fmax(big, fabs(ma[i]));
                    diff = fmax(diff, fabs(ma[i] - mb[i]));
                }
            }
            worst = fmax(worst, diff / big);
        }
    }
    fbBeamMode modes_a[10], modes_b[10];
    assert_int_equal(fb_beam_modes(ba->beam, fb_bridge_sim_stiffness(a), fb_bridge_sim_mass(a), 10,
                                   modes_a, NULL),
                     FB_OK);
    assert_int_equal(fb_beam_modes(bb->beam, fb_bridge_sim_stiffness(b), fb_bridge_sim_mass(b), 10,
                                   modes_b, NULL),
                     FB_OK);
    double worst_period = 0.0;
    for (int r = 0; r < 10; ++r) {
        worst_period =
            fmax(worst_period, fabs(modes_a[r].period - modes_b[r].period) / modes_a[r].period);
    }
    print_message("spring ends of 1e17 against fixed ends: static %.3g, periods %.3g relative\n",
                  worst, worst_period);
    assert_true(worst <= 1e-5);
    assert_true(worst_period <= 1e-5);
    free(ua);
    free(ub);
    fb_bridge_sim_destroy(a);
    fb_bridge_sim_destroy(b);
}

/* bridge.moorings from a case file reach the model at their pontoon: a heave spring k_m at
 * p02 (pontoon index 1) and a vertical load f there. With g the unmoored heave flexibility at
 * that point (w_0 = g f), the mooring adds k_m t t^T to K for the same vector t that carries the
 * load, so (Sherman-Morrison) the moored heave is exactly w = f / (1 / g + k_m): within 1e-9. */
static void test_case_mooring(void** state) {
    (void)state;
    const char* plain = "bridge:\n  pontoons: 3\n  radius: 0\n";
    const char* moored = "bridge:\n  pontoons: 3\n  radius: 0\n  moorings:\n"
                         "    - {pontoon: 2, stiffness: [0, 0, 1e7, 0, 0, 0]}\n";
    fbBridgeSim* a = bridge_from_yaml(plain);
    fbBridgeSim* b = bridge_from_yaml(moored);
    const fbBridge* br = fb_bridge_sim_bridge(b);
    const int n = fb_beam_dof_count(br->beam);
    double *ua = calloc((size_t)n, sizeof *ua), *ubv = calloc((size_t)n, sizeof *ubv);
    double loads[18] = {0};
    loads[6 * 1 + 2] = 1e6;
    assert_int_equal(fb_bridge_sim_static(a, loads, ua), FB_OK);
    assert_int_equal(fb_bridge_sim_static(b, loads, ubv), FB_OK);
    double ma[6], mb[6];
    fb_beam_node_motion(br->beam, ua, br->pontoons[1].body_node, ma);
    fb_beam_node_motion(br->beam, ubv, br->pontoons[1].body_node, mb);
    double expect = 1e6 / (1e6 / ma[2] + 1e7);
    print_message("mooring from a case at p02: heave %.12g m, unmoored %.12g m, by hand %.12g m\n",
                  mb[2], ma[2], expect);
    assert_true(fabs(mb[2] - expect) < 1e-9 * expect);
    assert_true(mb[2] < ma[2]);
    free(ua);
    free(ubv);
    fb_bridge_sim_destroy(a);
    fb_bridge_sim_destroy(b);
}

/* ---- Energy of undamped free vibration --------------------------------------------------- */

/* A straight bridge of three pontoons, fixed ends, no structural or hydrodynamic damping, no
 * drag, no waves, no deck, rho_inf = 1: started in its first mode (largest motion 0.5 m), the
 * energy (v^T M v + u^T K u) / 2 stays within 1e-9 of its start over 100 periods of the first mode
 * (40 steps a period). */
static void test_energy(void** state) {
    (void)state;
    Case c = make_case();
    straight(&c, 3, 125.0);
    memset(c.body.damping, 0, sizeof c.body.damping);
    c.body.viscous = FB_VISCOUS_NONE;
    c.body.excitation = FB_EXCITATION_NONE;
    c.sim.deck = FB_DECK_OFF;
    c.sim.rho_inf = 1.0;
    c.sim.ramp = 0.0;
    fbBridgeSim* m = make_bridge(&c, NULL);
    const fbBridge* br = fb_bridge_sim_bridge(m);
    int n = fb_beam_dof_count(br->beam);
    fbBeamMode mode;
    double* phi = calloc((size_t)n, sizeof *phi);
    assert_int_equal(
        fb_beam_modes(br->beam, fb_bridge_sim_stiffness(m), fb_bridge_sim_mass(m), 1, &mode, phi),
        FB_OK);
    fb_bridge_sim_destroy(m);

    /* Again with dt = T1 / 40. */
    c.sim.dt = mode.period / 40.0;
    c.sim.output_interval = c.sim.dt;
    c.sim.duration = 100.0 * mode.period;
    m = make_bridge(&c, NULL);
    double big = 0.0;
    for (int i = 0; i < n; ++i) {
        big = fmax(big, fabs(phi[i]));
    }
    for (int i = 0; i < n; ++i) {
        phi[i] *= 0.5 / big;
    }
    fbBridgeSimState* bs = NULL;
    assert_int_equal(fb_bridge_sim_state_create(m, &bs), FB_OK);
    fb_bridge_sim_state_set(m, bs, phi, NULL);
    const double e0 = fb_bridge_sim_energy(m, bs);
    double drift = 0.0;
    char msg[256];
    for (long s = 0; s < fb_bridge_sim_step_count(m); ++s) {
        assert_int_equal(fb_bridge_sim_step(m, bs, msg, sizeof msg), FB_OK);
        drift = fmax(drift, fabs(fb_bridge_sim_energy(m, bs) - e0));
    }
    print_message("energy: first mode %.3f s (%s), E0 %.6g J, largest drift %.3g relative over "
                  "%ld steps\n",
                  mode.period, fb_beam_direction_name(mode.direction), e0, drift / e0,
                  fb_bridge_sim_step_count(m));
    assert_true(e0 > 0.0);
    assert_true(drift <= 1e-9 * e0);
    free(phi);
    fb_bridge_sim_state_destroy(bs);
    fb_bridge_sim_destroy(m);
}

/* Free decay of a bridge whose pontoons are the WAMIT hemisphere with the radiation memory on (or
 * with a kernel of zero, B(w) = 0): three pontoons on the straight default girder, fixed ends,
 * rho_inf = 1, no structural damping, drag, waves or deck, started in the first mode of the bands
 * (mass with A_inf) at 0.5 m. Returns the energy (v^T M v + u^T K u) / 2 at the end of each of
 * `periods` periods of that mode (e[0] the start) and its largest rise above the start. */
static void memory_decay(const fbWamitData* wd, int periods, double* e, double* rise,
                         fbBeamMode* mode_out, double* zeta) {
    Case c = make_case();
    straight(&c, 3, 125.0);
    c.pontoon.freeboard = 100.0;
    c.body.wamit = wd;
    c.body.excitation = FB_EXCITATION_NONE;
    c.body.viscous = FB_VISCOUS_NONE;
    c.body.radiation_memory = 1;
    c.body.load[2] = -(1025.0 * 9.81 * wd->volume - wd->mass * 9.81); /* in equilibrium at 0 */
    c.sim.deck = FB_DECK_OFF;
    c.sim.rho_inf = 1.0;
    c.sim.ramp = 0.0;
    fbBridgeSim* m = make_bridge(&c, NULL);
    const fbBridge* br = fb_bridge_sim_bridge(m);
    const int n = fb_beam_dof_count(br->beam);
    fbBeamMode mode;
    double* phi = calloc((size_t)n, sizeof *phi);
    assert_int_equal(
        fb_beam_modes(br->beam, fb_bridge_sim_stiffness(m), fb_bridge_sim_mass(m), 1, &mode, phi),
        FB_OK);
    *mode_out = mode;

    /* The mode's damping ratio by the frequency-domain damping at its frequency: zeta =
     * sum_p phi_p^T B_p(w) phi_p / (2 w phi^T M phi), phi_p the mode at pontoon p's body origin
     * in its body frame. */
    double Ar[36], Br[36], num = 0.0;
    const double w = 2.0 * PI / mode.period;
    fb_radiation_at(&wd->radiation, w, Ar, Br);
    for (int p = 0; p < 3; ++p) {
        double ug[6], ub[6];
        fb_beam_node_motion(br->beam, phi, br->pontoons[p].body_node, ug);
        double h = br->pontoons[p].heading * PI / 180.0;
        const double R[9] = {sin(h), -cos(h), 0.0, cos(h), sin(h), 0.0, 0.0, 0.0, 1.0};
        for (int g = 0; g < 2; ++g) {
            for (int i = 0; i < 3; ++i) {
                ub[3 * g + i] = R[3 * i] * ug[3 * g] + R[3 * i + 1] * ug[3 * g + 1] +
                                R[3 * i + 2] * ug[3 * g + 2];
            }
        }
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) {
                num += ub[i] * Br[6 * i + j] * ub[j];
            }
        }
    }
    double* Mphi = calloc((size_t)n, sizeof *Mphi);
    fb_beam_band_multiply(fb_bridge_sim_mass(m), phi, Mphi);
    double den = 0.0;
    for (int i = 0; i < n; ++i) {
        den += phi[i] * Mphi[i];
    }
    free(Mphi);
    *zeta = num / (2.0 * w * den);
    fb_bridge_sim_destroy(m);

    /* Again with 40 steps a period. */
    const int per = 40;
    c.sim.dt = mode.period / per;
    c.sim.output_interval = c.sim.dt;
    c.sim.duration = periods * mode.period;
    m = make_bridge(&c, NULL);
    assert_non_null(fb_sim_memory(fb_bridge_sim_pontoon(m, 0), NULL));
    double big = 0.0;
    for (int i = 0; i < n; ++i) {
        big = fmax(big, fabs(phi[i]));
    }
    for (int i = 0; i < n; ++i) {
        phi[i] *= 0.5 / big;
    }
    fbBridgeSimState* bs = NULL;
    assert_int_equal(fb_bridge_sim_state_create(m, &bs), FB_OK);
    fb_bridge_sim_state_set(m, bs, phi, NULL);
    e[0] = fb_bridge_sim_energy(m, bs);
    *rise = 0.0;
    char msg[256];
    for (long s = 0; s < fb_bridge_sim_step_count(m); ++s) {
        assert_int_equal(fb_bridge_sim_step(m, bs, msg, sizeof msg), FB_OK);
        double en = fb_bridge_sim_energy(m, bs);
        *rise = fmax(*rise, en - e[0]);
        if ((s + 1) % per == 0 && (s + 1) / per <= periods) {
            e[(s + 1) / per] = en;
        }
    }
    free(phi);
    fb_bridge_sim_state_destroy(bs);
    fb_bridge_sim_destroy(m);
}

/* The radiation memory takes energy out of a free decay and gives none back: over 20 periods of
 * the first mode (7.54 s, vertical) the energy at the end of each period is below the one
 * before, and it never rises above its start (beyond 1e-9 of it). Its rate is the radiation
 * damping's: from period 5 to 20 the energy falls by exp(-r) a period with r within 5 % of
 * 4 pi zeta, zeta the mode's damping ratio by B(w) at its frequency (observed 0.2294 against
 * 0.2333: 1.7 %, the mode with A(w) against A_inf). The same bridge with B(w) = 0 (so K = 0: A_inf
 * alone) keeps its energy within 1e-9 (observed 7e-14), as test_energy does without the
 * memory. */
static void test_memory_energy(void** state) {
    (void)state;
    fbWamitData wd;
    if (!load_sphere(&wd)) {
        skip();
    }
    enum { PERIODS = 20 };
    double e[PERIODS + 1], rise;
    fbBeamMode mode;
    double zeta, zeta0;
    memory_decay(&wd, PERIODS, e, &rise, &mode, &zeta);
    double rate = log(e[5] / e[PERIODS]) / (PERIODS - 5);
    print_message("memory decay: first mode %.3f s (%s), E0 %.6g J, after 1, 5, 20 periods %.6f, "
                  "%.6f, %.6f of it, largest rise %.3g\n",
                  mode.period, fb_beam_direction_name(mode.direction), e[0], e[1] / e[0],
                  e[5] / e[0], e[PERIODS] / e[0], rise / e[0]);
    print_message("  decay per period from 5 to 20 periods %.5f, 4 pi zeta from B(w) at the mode "
                  "%.5f (zeta %.5f)\n",
                  rate, 4.0 * PI * zeta, zeta);
    for (int k = 1; k <= PERIODS; ++k) {
        assert_true(e[k] < e[k - 1]);
    }
    assert_true(rise <= 1e-9 * e[0]);
    assert_true(fabs(rate - 4.0 * PI * zeta) <= 0.05 * 4.0 * PI * zeta);

    /* B = 0: the memory's machinery with a zero kernel. */
    fbWamitData zero = wd;
    const size_t nb = (size_t)wd.radiation.count * 36;
    zero.radiation.B = calloc(nb, sizeof(double));
    assert_non_null(zero.radiation.B);
    double e0[PERIODS + 1], rise0;
    memory_decay(&zero, PERIODS, e0, &rise0, &mode, &zeta0);
    double drift = 0.0;
    for (int k = 1; k <= PERIODS; ++k) {
        drift = fmax(drift, fabs(e0[k] - e0[0]));
    }
    print_message("zero kernel: largest change %.3g of E0 at the period ends, largest rise %.3g\n",
                  drift / e0[0], rise0 / e0[0]);
    assert_true(drift <= 1e-9 * e0[0]);
    free(zero.radiation.B);
    fb_wamit_free(&wd);
}

/* nu: table with an auto heading on a curved bridge: each pontoon takes the memo's Tables 1-2 at
 * the sea's direction relative to its own long axis. */
static void test_nu_heading_per_pontoon(void** state) {
    (void)state;
    Case c = make_case();
    c.bridge.bridge.pontoon_count = 5;
    c.bridge.bridge.length = 750.0;
    c.bridge.bridge.radius = 1000.0;
    c.model.nu_mode = FB_NU_TABLE;
    c.model.nu_period = 5.0;
    c.model.nu_heading = NAN;
    c.bridge.nu_sea_direction = 100.0;
    fbBridgeSim* m = make_bridge(&c, NULL);
    const fbBridge* br = fb_bridge_sim_bridge(m);
    int differ = 0;
    for (int p = 0; p < 5; ++p) {
        const fbDeck* deck = fb_sim_deck(fb_bridge_sim_pontoon(m, p));
        const fbCells* cells = fb_deck_cells(deck);
        double rel = 100.0 - br->pontoons[p].heading;
        for (int i = 0; i < cells->count; ++i) {
            double expect = fb_nu_table((fbRegion)cells->region[i], 5.0, rel, NULL);
            assert_true(fabs(fb_deck_cell_nu(deck, i) - expect) < 1e-15);
        }
        differ |= p > 0 && fb_deck_cell_nu(deck, 4) !=
                               fb_deck_cell_nu(fb_sim_deck(fb_bridge_sim_pontoon(m, 0)), 4);
    }
    assert_true(differ); /* the headings differ along the curve, and so does the side's nu */
    fb_bridge_sim_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_pontoon),
        cmocka_unit_test(test_one_pontoon_swe),
        cmocka_unit_test(test_low_rank_update),
        cmocka_unit_test(test_one_pontoon_memory),
        cmocka_unit_test(test_phase),
        cmocka_unit_test(test_two_pontoon_static),
        cmocka_unit_test(test_girder_shares),
        cmocka_unit_test(test_girder_share_too_heavy),
        cmocka_unit_test(test_mooring_static),
        cmocka_unit_test(test_mooring_body_frame),
        cmocka_unit_test(test_case_stations_zones_exact),
        cmocka_unit_test(test_case_spring_end_is_fixed),
        cmocka_unit_test(test_case_mooring),
        cmocka_unit_test(test_energy),
        cmocka_unit_test(test_memory_energy),
        cmocka_unit_test(test_nu_heading_per_pontoon),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
