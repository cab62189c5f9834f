/* The shallow-water deck model on chosen pontoons of a bridge (bridge.deck_models; docs/theory.md,
 * "Shallow-water decks in a bridge"), on the tiny bridge of tests/data/bridge_tiny (3 pontoons,
 * Hs 3 m, wet decks):
 *  - held still, a pontoon with swe has the deck loads of a single pontoon with swe held at the
 *    same place and heading in the same sea (to 1e-6 relative);
 *  - the water on each shallow-water deck balances its inflow and outflow (to 1e-12 relative of
 *    the inflow) over a free, coupled run of 120 s (not 3 h: the unit test's cost);
 *  - held still, the pontoons with cells have bit for bit the same loads whatever the others;
 *  - the coupled run converges, its swe decks carry water, and the case keys are read, checked
 *    (line and key named) and written back. */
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

#include "bridge_private.h"

#define TINY FB_TEST_DATA_DIR "/bridge_tiny/case.yml"

/* The tiny bridge's case, resolved as a run resolves it, with `count` deck_models entries of
 * one pontoon each (0-based `pontoons`) with swe at dx [m]. */
static fbCaseDef tiny_case(int count, const int* pontoons, double dx, double duration) {
    fbCaseDef def;
    char msg[512] = "";
    if (fb_case_load(TINY, &def, msg, sizeof msg) != FB_OK) {
        fail_msg("%s", msg);
    }
    def.sim.duration = duration;
    def.bridge.deck_model_count = count;
    for (int i = 0; i < count; ++i) {
        fbBridgeDeckModel e = fb_bridge_deck_model_default();
        e.pontoon_count = 1;
        e.pontoons[0] = pontoons[i];
        e.flow = FB_DECK_SWE;
        e.swe.dx = dx;
        def.bridge.deck_models[i] = e;
    }
    fb_case_resolve_bridge(&def);
    fb_case_resolve_nu(&def);
    def.waves.ramp = def.sim.ramp;
    assert_int_equal(fb_case_validate(&def, msg, sizeof msg), FB_OK);
    return def;
}

static fbWaves* tiny_waves(const fbCaseDef* def) {
    fbWaves* w = NULL;
    char msg[512] = "";
    if (fb_waves_create(&def->waves, def->water.gravity, def->sim.duration, def->sim.ramp, &w, msg,
                        sizeof msg) != FB_OK) {
        fail_msg("%s", msg);
    }
    return w;
}

static fbBridgeSim* tiny_bridge(const fbCaseDef* def, const fbWaves* waves) {
    fbBridgeSim* m = NULL;
    char msg[512] = "";
    if (fb_bridge_sim_create(&def->bridge, &def->pontoon, &def->deck, &def->model, &def->water,
                             &def->body, &def->sim, waves, &m, msg, sizeof msg) != FB_OK) {
        fail_msg("fb_bridge_sim_create: %s", msg);
    }
    return m;
}

/* The deck loads of every pontoon at every step of a run (held still or free). */
typedef struct Decks {
    int np;
    long steps;
    fbDeckLoads* d; /* steps x np */
    long unconverged;
} Decks;

static Decks run_bridge(const fbBridgeSim* m, int hold) {
    Decks r;
    char msg[512] = "";
    fbBridgeSimState* s = NULL;
    assert_int_equal(fb_bridge_sim_state_create(m, &s), FB_OK);
    if (hold) {
        fb_bridge_sim_state_hold(m, s, 1);
    }
    r.np = fb_bridge_sim_pontoon_count(m);
    r.steps = fb_bridge_sim_step_count(m);
    r.d = calloc((size_t)(r.steps * r.np), sizeof *r.d);
    assert_non_null(r.d);
    for (long k = 0; k < r.steps; ++k) {
        if (fb_bridge_sim_step(m, s, msg, sizeof msg) != FB_OK) {
            fail_msg("step %ld: %s", k, msg);
        }
        for (int p = 0; p < r.np; ++p) {
            fbSimSample sample;
            fb_bridge_sim_sample(m, s, p, &sample);
            r.d[k * r.np + p] = sample.deck;
        }
    }
    r.unconverged = fb_bridge_sim_unconverged_steps(s);
    fb_bridge_sim_state_destroy(s);
    return r;
}

/* A bridge held still with swe on pontoon 2 (dx 0.5 m, the default) against the single pontoon
 * with swe held still (every dof) at pontoon 2's place and heading in the same sea, 120 s: the
 * deck loads Fz, Mx, My and the restoring correction agree to 1e-6 of each channel's largest
 * value over the run, step by step (observed: bit for bit, the same model on the same inputs;
 * peak Fz 51 kN). */
static void held_compare(fbDeckCoupling coupling) {
    const int p = 1;
    fbCaseDef def = tiny_case(1, &p, 0.5, 120.0);
    def.sim.deck = coupling;
    fbWaves* waves = tiny_waves(&def);
    fbBridgeSim* m = tiny_bridge(&def, waves);
    Decks b = run_bridge(m, 1);

    /* The single pontoon: the same deck model, at the bridge pontoon's position and heading. */
    const fbBridgePontoon* bp = fb_bridge_sim_bridge(m)->pontoons + p;
    fbSimDef sd = def.sim;
    sd.position[0] = bp->body[0];
    sd.position[1] = bp->body[1];
    sd.heading = bp->heading;
    for (int i = 0; i < 6; ++i) {
        sd.dofs[i] = 0;
        sd.eta0[i] = 0.0;
        sd.eta_dot0[i] = 0.0;
    }
    fbDeckModelDef md = fb_bridge_pontoon_deck_model(&def.bridge, &def.model, p);
    assert_int_equal(md.flow, FB_DECK_SWE);
    fbSim* sim = NULL;
    fbSimState* ss = NULL;
    char msg[512] = "";
    if (fb_sim_create(&def.pontoon, &def.deck, &md, &def.water, &def.body, &sd, waves, &sim, msg,
                      sizeof msg) != FB_OK) {
        fail_msg("fb_sim_create: %s", msg);
    }
    assert_int_equal(fb_sim_state_create(sim, &ss), FB_OK);
    assert_int_equal(fb_sim_step_count(sim), b.steps);
    fbDeckLoads* one = calloc((size_t)b.steps, sizeof *one);
    assert_non_null(one);
    for (long k = 0; k < b.steps; ++k) {
        assert_int_equal(fb_sim_step(sim, ss, msg, sizeof msg), FB_OK);
        fbSimSample sample;
        fb_sim_sample(sim, ss, &sample);
        one[k] = sample.deck;
    }

    /* Each channel's scale: its largest magnitude over the run (the decks are wet). */
    double scale[6] = {0, 0, 0, 0, 0, 0}, worst = 0.0;
    for (long k = 0; k < b.steps; ++k) {
        const fbDeckLoads* a = &one[k];
        const double v[6] = {a->Fz, a->Mx, a->My, a->dFz, a->dMx, a->dMy};
        for (int c = 0; c < 6; ++c) {
            scale[c] = fmax(scale[c], fabs(v[c]));
        }
    }
    assert_true(scale[0] > 1e4); /* water on deck: more than a tonne-force at the peak */
    for (long k = 0; k < b.steps; ++k) {
        const fbDeckLoads* a = &one[k];
        const fbDeckLoads* c = &b.d[k * b.np + p];
        const double va[6] = {a->Fz, a->Mx, a->My, a->dFz, a->dMx, a->dMy};
        const double vc[6] = {c->Fz, c->Mx, c->My, c->dFz, c->dMx, c->dMy};
        for (int j = 0; j < 6; ++j) {
            if (scale[j] > 0.0) {
                const double rel = fabs(va[j] - vc[j]) / scale[j];
                worst = fmax(worst, rel);
                if (!(rel <= 1e-6)) {
                    fail_msg("step %ld, channel %d: bridge %.17g, single %.17g (%.3g relative)", k,
                             j, vc[j], va[j], rel);
                }
            }
        }
    }
    print_message("held swe pontoon vs single (%s coupling): largest difference %.3g of the "
                  "channel's peak (peak Fz %.4g kN)\n",
                  coupling == FB_DECK_IMPLICIT ? "implicit" : "lagged", worst, scale[0] / 1e3);
    free(one);
    free(b.d);
    fb_sim_state_destroy(ss);
    fb_sim_destroy(sim);
    fb_bridge_sim_destroy(m);
    fb_waves_destroy(waves);
}

static void test_held_swe_matches_single(void** state) {
    (void)state;
    held_compare(FB_DECK_IMPLICIT);
}

/* The same with the deck loads lagged a step (simulation.deck_coupling: lagged): the flow is
 * advanced at the end of each step with the accepted motion, in the bridge as for one pontoon. */
static void test_held_swe_matches_single_lagged(void** state) {
    (void)state;
    held_compare(FB_DECK_LAGGED);
}

/* Held still, pontoons 1 and 3 (cells) have bit for bit the same deck loads with pontoon 2 on
 * cells as with pontoon 2 on swe: the choice on one pontoon reaches the others only through the
 * structure. Pontoon 2's own loads do change (the check can fail). */
static void test_held_cells_unchanged(void** state) {
    (void)state;
    const int p = 1;
    fbCaseDef cells = tiny_case(0, NULL, 0.5, 20.0);
    fbCaseDef swe = tiny_case(1, &p, 0.5, 20.0);
    fbWaves* waves = tiny_waves(&cells);
    fbBridgeSim* mc = tiny_bridge(&cells, waves);
    fbBridgeSim* ms = tiny_bridge(&swe, waves);
    Decks a = run_bridge(mc, 1);
    Decks b = run_bridge(ms, 1);
    assert_int_equal(a.steps, b.steps);
    int differs = 0;
    for (long k = 0; k < a.steps; ++k) {
        for (int q = 0; q < a.np; ++q) {
            const fbDeckLoads* x = &a.d[k * a.np + q];
            const fbDeckLoads* y = &b.d[k * b.np + q];
            if (q == p) {
                differs = differs || x->Fz != y->Fz;
            } else if (memcmp(x, y, sizeof *x) != 0) {
                fail_msg("step %ld: pontoon %d's deck loads changed (Fz %.17g, %.17g)", k, q + 1,
                         x->Fz, y->Fz);
            }
        }
    }
    assert_true(differs);
    free(a.d);
    free(b.d);
    fb_bridge_sim_destroy(mc);
    fb_bridge_sim_destroy(ms);
    fb_waves_destroy(waves);
}

/* A free, coupled run of 120 s (dx 1 m) with swe on pontoons 1 and 2: every step converges, the
 * swe decks carry water (their inflow is more than 10 t), and on each the water on deck at the
 * end equals inflow less outflow to 1e-12 of the inflow (the flux form conserves mass to
 * rounding; observed about 1e-15). The cell pontoon has no flow to report. */
static void test_free_run_balance(void** state) {
    (void)state;
    const int ps[2] = {0, 1};
    fbCaseDef def = tiny_case(2, ps, 1.0, 120.0);
    fbWaves* waves = tiny_waves(&def);
    fbBridgeSim* m = tiny_bridge(&def, waves);
    char msg[512] = "";
    fbBridgeSimState* s = NULL;
    assert_int_equal(fb_bridge_sim_state_create(m, &s), FB_OK);
    const long steps = fb_bridge_sim_step_count(m);
    double worst[2] = {0.0, 0.0};
    for (long k = 0; k < steps; ++k) {
        if (fb_bridge_sim_step(m, s, msg, sizeof msg) != FB_OK) {
            fail_msg("step %ld: %s", k, msg);
        }
        for (int i = 0; i < 2; ++i) {
            double water, in, out;
            assert_int_equal(fb_bridge_sim_deck_flow(m, s, ps[i], &water, &in, &out), 1);
            if (in > 0.0) {
                worst[i] = fmax(worst[i], fabs(water - (in - out)) / in);
            }
        }
    }
    for (int i = 0; i < 2; ++i) {
        double water, in, out;
        assert_int_equal(fb_bridge_sim_deck_flow(m, s, ps[i], &water, &in, &out), 1);
        print_message("pontoon %d: inflow %.6g kg, outflow %.6g kg, on deck %.6g kg; largest "
                      "imbalance %.3g of the inflow\n",
                      ps[i] + 1, in, out, water, worst[i]);
        assert_true(in > 1e4);
        assert_true(worst[i] <= 1e-12);
    }
    assert_int_equal(fb_bridge_sim_deck_flow(m, s, 2, NULL, NULL, NULL), 0);
    assert_int_equal(fb_bridge_sim_flow_depth(m, s, 2, NULL), 0);
    const fbCells* grid = fb_sim_flow_cells(fb_bridge_sim_pontoon(m, 0));
    assert_non_null(grid);
    assert_null(fb_sim_flow_cells(fb_bridge_sim_pontoon(m, 2)));
    double* h = calloc((size_t)grid->count, sizeof *h);
    assert_non_null(h);
    assert_int_equal(fb_bridge_sim_flow_depth(m, s, 0, h), 1);
    for (int i = 0; i < grid->count; ++i) {
        assert_true(h[i] >= 0.0 && isfinite(h[i]));
    }
    assert_int_equal(fb_bridge_sim_unconverged_steps(s), 0);
    free(h);
    fb_bridge_sim_state_destroy(s);
    fb_bridge_sim_destroy(m);
    fb_waves_destroy(waves);
}

/* The keys: read, written back to the same definition, and refused with the key and line. */
static void test_case_keys(void** state) {
    (void)state;
    const char* good = "bridge:\n  pontoons: 4\n  deck_models:\n"
                       "    - {pontoons: [2, 4], deck: swe, swe: {dx: 1.0}}\n"
                       "    - {pontoons: [1], deck: cells}\n";
    fbCaseDef def;
    char msg[512] = "";
    if (fb_case_load_string(good, strlen(good), "case.yml", &def, msg, sizeof msg) != FB_OK) {
        fail_msg("%s", msg);
    }
    assert_int_equal(def.bridge.deck_model_count, 2);
    assert_int_equal(def.bridge.deck_models[0].pontoon_count, 2);
    assert_int_equal(def.bridge.deck_models[0].pontoons[1], 3);
    assert_true(def.bridge.deck_models[0].swe.dx == 1.0);
    assert_int_equal(fb_bridge_pontoon_deck_model(&def.bridge, &def.model, 3).flow, FB_DECK_SWE);
    assert_int_equal(fb_bridge_pontoon_deck_model(&def.bridge, &def.model, 2).flow, FB_DECK_CELLS);
    assert_true(fb_bridge_pontoon_deck_model(&def.bridge, &def.model, 1).swe.dx == 1.0);

    /* Written and read back: the same definition. */
    char* text = NULL;
    size_t size = 0;
    FILE* f = open_memstream(&text, &size);
    assert_non_null(f);
    assert_int_equal(fb_case_write(f, &def, 0), FB_OK);
    fclose(f);
    fbCaseDef back;
    if (fb_case_load_string(text, size, "resolved.yml", &back, msg, sizeof msg) != FB_OK) {
        fail_msg("%s\n%s", msg, text);
    }
    assert_int_equal(back.bridge.deck_model_count, 2);
    for (int m = 0; m < 2; ++m) {
        /* Field by field: the structs' padding is not part of the definition. */
        const fbBridgeDeckModel *a = back.bridge.deck_models + m, *b = def.bridge.deck_models + m;
        assert_int_equal(a->all, b->all);
        assert_int_equal(a->pontoon_count, b->pontoon_count);
        assert_memory_equal(a->pontoons, b->pontoons,
                            (size_t)b->pontoon_count * sizeof b->pontoons[0]);
        assert_int_equal(a->flow, b->flow);
        assert_true(a->swe.dx == b->swe.dx && a->swe.cfl == b->swe.cfl &&
                    a->swe.h_film == b->swe.h_film);
        assert_int_equal(a->swe.scheme, b->swe.scheme);
    }
    free(text);

    /* Set by its dotted path, as a sweep sets it. */
    assert_int_equal(
        fb_case_set(&def, "bridge.deck_models", "[{pontoons: all, deck: swe}]", msg, sizeof msg),
        FB_OK);
    assert_int_equal(def.bridge.deck_model_count, 1);
    assert_int_equal(def.bridge.deck_models[0].all, 1);
    assert_int_equal(fb_bridge_pontoon_deck_model(&def.bridge, &def.model, 2).flow, FB_DECK_SWE);
    assert_true(fb_bridge_pontoon_deck_model(&def.bridge, &def.model, 2).swe.dx == 0.5);
    assert_int_not_equal(
        fb_case_set(&def, "bridge.deck_models", "[{pontoons: [9], deck: swe}]", msg, sizeof msg),
        FB_OK);
    assert_string_equal(msg, "bridge.deck_models[0].pontoons: pontoon 9 does not exist: the "
                             "bridge has pontoons 1 to 4 (bridge.pontoons)");
    assert_int_equal(def.bridge.deck_models[0].all, 1); /* unchanged on failure */

    /* Refused: the file, line and key named. */
    static const struct {
        const char* entries;
        const char* message;
    } bad[] = {
        {"    - {pontoons: [2, 2], deck: swe}\n",
         "case.yml:4:22: bridge.deck_models[0].pontoons: pontoon 2 is listed twice (items 1 and "
         "2)"},
        {"    - {pontoons: [5], deck: swe}\n",
         "case.yml:4:8: bridge.deck_models[0].pontoons: pontoon 5 does not exist: the bridge has "
         "pontoons 1 to 4 (bridge.pontoons)"},
        {"    - {pontoons: [1], deck: sph}\n",
         "case.yml:4:23: bridge.deck_models[0].deck: must be cells or swe, got 'sph'"},
        {"    - {pontoons: all, deck: swe}\n    - {pontoons: [3], deck: cells}\n",
         "case.yml:5:8: bridge.deck_models[1].pontoons: pontoon 3 is named twice (here and in "
         "deck_models[0]); a pontoon has one deck model"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        char doc[512];
        snprintf(doc, sizeof doc, "bridge:\n  pontoons: 4\n  deck_models:\n%s", bad[i].entries);
        fbCaseDef d;
        assert_int_not_equal(fb_case_load_string(doc, strlen(doc), "case.yml", &d, msg, sizeof msg),
                             FB_OK);
        assert_string_equal(msg, bad[i].message);
    }

    /* The engine's own check, in fields. */
    fbBridgeSimDef b = fb_bridge_sim_def_default();
    b.bridge.pontoon_count = 3;
    b.deck_model_count = 1;
    b.deck_models[0] = fb_bridge_deck_model_default();
    b.deck_models[0].pontoon_count = 1;
    b.deck_models[0].pontoons[0] = 3;
    char field[64];
    assert_int_equal(fb_bridge_deck_models_check(&b, field, sizeof field, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_string_equal(field, "deck_models[0].pontoons");
}

/* The frequency domain has the cell model only: a bridge with a swe pontoon is refused, naming
 * it (not run on a model it cannot hold). */
static void test_spectral_refused(void** state) {
    (void)state;
    const int p = 2;
    fbCaseDef def = tiny_case(1, &p, 1.0, 20.0);
    fbWaves* waves = tiny_waves(&def);
    fbBridgeSim* m = tiny_bridge(&def, waves);
    fbSpectralDef sd = fb_spectral_def_default();
    fbSpectralResult* out = NULL;
    char msg[512] = "";
    assert_int_equal(fb_spectral_bridge(m, def.model.alpha, NULL, 0, &sd, &out, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_null(out);
    assert_string_equal(msg, "model.deck, bridge.deck_models: the frequency domain has the cell "
                             "model only (pontoon 3 has swe)");
    fb_bridge_sim_destroy(m);
    fb_waves_destroy(waves);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_held_swe_matches_single),
        cmocka_unit_test(test_held_swe_matches_single_lagged),
        cmocka_unit_test(test_held_cells_unchanged),
        cmocka_unit_test(test_free_run_balance),
        cmocka_unit_test(test_case_keys),
        cmocka_unit_test(test_spectral_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
