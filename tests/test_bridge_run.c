/* The bridge run (bridge_run.h) and girder stations (bridge_sim.h): a station placed at a pontoon
 * gives the pontoon station's channel exactly; section forces along a fixed-fixed span with one
 * pontoon under a static load against beam statics; the summary written and read back exactly;
 * stations beyond the girder refused. */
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
#include "bridge_run_private.h"

/* A tiny straight bridge case: 3 pontoons 125 m apart, 20 s at dt 0.1 s, Hs 3 m (wet decks). */
static fbCaseDef tiny_case(void) {
    fbCaseDef def = fb_case_def_default();
    def.bridge.bridge.pontoon_count = 3;
    def.bridge.bridge.radius = 0.0;
    def.sim.duration = 20.0;
    def.sim.dt = 0.1;
    def.sim.output_interval = 0.1;
    def.waves.sea.hs = 3.0;
    def.waves.seed = 7;
    return def;
}

/* The rows of one run, kept for comparison. */
typedef struct Rows {
    int channels;
    long count;
    double* v; /* count x channels */
} Rows;

static int keep_row(void* user, double t, const double* values, const fbBridgeSimState* state,
                    long step, long steps) {
    Rows* r = user;
    (void)t;
    (void)state;
    (void)step;
    (void)steps;
    if (values) {
        double* grown = realloc(r->v, (size_t)(r->count + 1) * r->channels * sizeof *grown);
        assert_non_null(grown);
        r->v = grown;
        memcpy(r->v + r->count * r->channels, values, (size_t)r->channels * sizeof *values);
        r->count++;
    }
    return 0;
}

static void run_rows(const fbCaseDef* def, Rows* rows, fbBridgeRun** keep) {
    char msg[512];
    fbBridgeRun* run = NULL;
    fbBridgeRunStats* st = NULL;
    assert_int_equal(fb_bridge_run_create(def, NULL, &run, msg, sizeof msg, NULL, 0), FB_OK);
    assert_int_equal(fb_bridge_run_stats_create(run, &st), FB_OK);
    memset(rows, 0, sizeof *rows);
    rows->channels = fb_bridge_run_channel_count(run);
    assert_int_equal(fb_bridge_run_model(run, 0, st, keep_row, rows, NULL, msg, sizeof msg), FB_OK);
    fb_bridge_run_stats_destroy(st);
    if (keep) {
        *keep = run;
    } else {
        fb_bridge_run_destroy(run);
    }
}

/* Stations listed at pontoon 2 and pontoon 1 give, bit for bit, the channels of the default
 * stations s02 and s01; the dynamics do not depend on where forces are taken. */
static void test_station_at_pontoon(void** state) {
    (void)state;
    fbCaseDef def = tiny_case();
    Rows a, b;
    fbBridgeRun* run = NULL;
    run_rows(&def, &a, &run);
    const fbBridge* bridge = fb_bridge_sim_bridge(fb_bridge_run_sim(run));
    def.bridge.force_station_count = 3;
    def.bridge.force_stations[0] = bridge->pontoons[1].station; /* 250 m */
    def.bridge.force_stations[1] = bridge->pontoons[0].station; /* 125 m */
    def.bridge.force_stations[2] = 78.125;                      /* inside element 2 */
    run_rows(&def, &b, NULL);
    assert_int_equal(a.count, 201);
    assert_int_equal(b.count, a.count);
    assert_int_equal(b.channels, a.channels);
    int P = 3 * FB_BRIDGE_PONTOON_CHANNELS;
    long same = 0;
    for (long r = 0; r < a.count; ++r) {
        const double* x = a.v + r * a.channels;
        const double* y = b.v + r * b.channels;
        assert_memory_equal(x, y, (size_t)P * sizeof *x); /* pontoons unchanged */
        for (int c = 0; c < FB_BRIDGE_STATION_CHANNELS; ++c) {
            same += x[P + FB_BRIDGE_STATION_CHANNELS + c] == y[P + c];
            same += x[P + c] == y[P + FB_BRIDGE_STATION_CHANNELS + c];
        }
    }
    assert_int_equal(same, 2 * FB_BRIDGE_STATION_CHANNELS * a.count);

    /* The mid-element station lies in the element from 62.5 to 93.75 m, a half in. */
    fbCaseDef d2 = def;
    fbBridgeRun* r2 = NULL;
    char msg[256];
    assert_int_equal(fb_bridge_run_create(&d2, NULL, &r2, msg, sizeof msg, NULL, 0), FB_OK);
    const fbBridgeStation* s3 = fb_bridge_run_station(r2, 2);
    assert_int_equal(s3->element, 2);
    assert_float_equal(s3->xi, 0.5, 1e-15);
    assert_float_equal(fb_bridge_run_station(r2, 1)->xi, 1.0, 0.0);
    char name[32];
    assert_string_equal(fb_bridge_run_channel_name(r2, P + 2 * 4 + 2, name, sizeof name), "s03_My");
    assert_string_equal(
        fb_bridge_run_channel_name(r2, 2 * FB_BRIDGE_PONTOON_CHANNELS + 3, name, sizeof name),
        "p03_eta3");
    assert_string_equal(fb_bridge_run_channel_name(r2, FB_BRIDGE_P_CHI_MAX, name, sizeof name),
                        "p01_chi_max");
    fb_bridge_run_destroy(r2);
    fb_bridge_run_destroy(run);
    free(a.v);
    free(b.v);
}

/* One pontoon at the middle of a straight, level girder fixed at both ends, a vertical load at
 * the pontoon: whatever share of it the girder carries (the rest goes into the pontoon's
 * buoyancy), the span is a fixed-fixed beam with a central point load P_b, so
 * M(s) = P_b (s / 2 - L / 8) for s <= L / 2: zero at L / 4, M(L / 8) = M(0) / 2,
 * M(L / 2) = -M(0), and M at 78.125 m (mid-element) = M(L / 2) / 4 with L = 250 m; N, T zero. */
static void test_static_span(void** state) {
    (void)state;
    char msg[512];
    fbCaseDef def = fb_case_def_default();
    fbBridgeDef* b = &def.bridge.bridge;
    b->pontoon_count = 1;
    b->radius = 0.0;
    b->length = 250.0;
    b->heights[0] = 14.0;
    b->end_heights[0] = b->end_heights[1] = 14.0;
    def.waves.sea.spectrum = FB_SPECTRUM_NONE;
    def.sim.duration = 1.0;
    fbBridgeRun* run = NULL;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &run, msg, sizeof msg, NULL, 0), FB_OK);
    const fbBridgeSim* model = fb_bridge_run_sim(run);
    const fbBridge* bridge = fb_bridge_sim_bridge(model);
    int n = fb_beam_dof_count(bridge->beam);
    double* u = calloc((size_t)n, sizeof *u);
    double load[6] = {0.0, 0.0, -1e6, 0.0, 0.0, 0.0};
    assert_int_equal(fb_bridge_sim_static(model, load, u), FB_OK);

    const double s[5] = {0.0, 31.25, 62.5, 78.125, 125.0};
    double f[5][4];
    for (int i = 0; i < 5; ++i) {
        fbBridgeStation st;
        assert_int_equal(fb_bridge_station_locate(bridge, s[i], &st), FB_OK);
        fb_bridge_station_forces(bridge, &st, u, f[i]);
    }
    double m0 = f[0][2];
    assert_true(fabs(m0) > 1e5); /* the girder carries part of the load */
    assert_float_equal(f[4][2], -m0, 1e-6 * fabs(m0));
    assert_float_equal(f[2][2], 0.0, 1e-6 * fabs(m0));
    assert_float_equal(f[1][2], 0.5 * m0, 1e-6 * fabs(m0));
    assert_float_equal(f[3][2], 0.25 * f[4][2], 1e-6 * fabs(m0));
    for (int i = 0; i < 5; ++i) {
        assert_float_equal(f[i][0], 0.0, 1e-6 * fabs(m0) / 250.0); /* N */
        assert_float_equal(f[i][1], 0.0, 1e-6 * fabs(m0));         /* T */
        assert_float_equal(f[i][3], 0.0, 1e-6 * fabs(m0));         /* Mz */
    }

    /* Beyond the girder: refused. */
    fbBridgeStation st;
    assert_int_equal(fb_bridge_station_locate(bridge, 250.1, &st), FB_ERR_INVALID);
    assert_int_equal(fb_bridge_station_locate(bridge, -1.0, &st), FB_ERR_INVALID);
    assert_int_equal(fb_bridge_station_locate(bridge, 250.0, &st), FB_OK);
    assert_int_equal(st.element, bridge->girder_elements - 1);
    free(u);
    fb_bridge_run_destroy(run);

    def.bridge.force_station_count = 1;
    def.bridge.force_stations[0] = 300.0;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &run, msg, sizeof msg, NULL, 0),
                     FB_ERR_INVALID);
    assert_non_null(strstr(msg, "bridge.force_stations: item 1 (300 m)"));
}

/* summary.json written and read back: every number exactly. */
static void test_summary_round_trip(void** state) {
    (void)state;
    char msg[512];
    fbCaseDef def = tiny_case();
    def.bridge.force_station_count = 2;
    def.bridge.force_stations[0] = 10.0;
    def.bridge.force_stations[1] = 200.0;
    fbBridgeRun* run = NULL;
    fbBridgeRunStats *w = NULL, *o = NULL;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &run, msg, sizeof msg, NULL, 0), FB_OK);
    assert_int_equal(fb_bridge_run_stats_create(run, &w), FB_OK);
    assert_int_equal(fb_bridge_run_stats_create(run, &o), FB_OK);
    assert_int_equal(fb_bridge_run_model(run, 0, w, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    assert_int_equal(fb_bridge_run_model(run, 1, o, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    /* One model in memory at a time: the baseline's replaced the other; built again, the model
     * with deck loads runs the same. */
    assert_null(fb_bridge_run_sim(run));
    fbBridgeRunStats* again = NULL;
    assert_int_equal(fb_bridge_run_stats_create(run, &again), FB_OK);
    assert_int_equal(fb_bridge_run_model(run, 0, again, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    assert_non_null(fb_bridge_run_sim(run));
    for (int p = 0; p < 3; ++p) {
        assert_true(again->deck[p].H_max == w->deck[p].H_max &&
                    again->deck[p].Fz_min == w->deck[p].Fz_min);
        assert_int_equal(again->deck[p].exceedance.count, w->deck[p].exceedance.count);
        assert_memory_equal(&again->eta[6 * p], &w->eta[6 * p], 6 * sizeof *w->eta);
    }
    assert_memory_equal(again->station_max, w->station_max, 8 * sizeof *w->station_max);
    fb_bridge_run_stats_destroy(again);

    char* text = NULL;
    size_t len = 0;
    FILE* mem = open_memstream(&text, &len);
    assert_int_equal(fb_bridge_run_write_summary(mem, run, w, o), FB_OK);
    fclose(mem);
    assert_true(fb_bridge_run_is_summary(text, len));
    fbBridgeRunSummary* s = malloc(sizeof *s);
    assert_int_equal(fb_bridge_run_read_summary(text, len, "summary.json", s, msg, sizeof msg),
                     FB_OK);
    assert_int_equal(s->pontoon_count, 3);
    assert_int_equal(s->station_count, 2);
    assert_int_equal(s->has_baseline, 1);
    assert_true(s->duration == 20.0);
    for (int p = 0; p < 3; ++p) {
        assert_int_equal(s->pontoons[p].exceedance_count, w->deck[p].exceedance.count);
        assert_true(s->pontoons[p].H_max == w->deck[p].H_max);
        assert_true(s->pontoons[p].Fz_min == w->deck[p].Fz_min);
        assert_true(s->baseline_pontoons[p].Fz_min == o->deck[p].Fz_min);
        assert_true(s->pontoons[p].max[2] == w->eta[6 * p + 2].max);
        assert_true(s->pontoons[p].s == 125.0 * (p + 1));
    }
    assert_true(w->deck[0].exceedance.count > 0);
    for (int i = 0; i < 2; ++i) {
        for (int c = 0; c < 4; ++c) {
            assert_true(s->stations[i].absmax[c] == w->station_max[4 * i + c]);
            assert_true(s->baseline_stations[i].absmax[c] == o->station_max[4 * i + c]);
        }
    }
    assert_true(s->stations[1].s == 200.0);

    /* Not a bridge summary: refused with the key. */
    const char* bad = "{\"case\": \"x\", \"duration\": 1}";
    assert_int_equal(fb_bridge_run_read_summary(bad, strlen(bad), "b.json", s, msg, sizeof msg),
                     FB_ERR_PARSE);
    assert_non_null(strstr(msg, "'pontoons'"));
    free(s);
    free(text);
    fb_bridge_run_stats_destroy(w);
    fb_bridge_run_stats_destroy(o);
    fb_bridge_run_destroy(run);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_station_at_pontoon),
        cmocka_unit_test(test_static_span),
        cmocka_unit_test(test_summary_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
