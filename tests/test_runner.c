/* The one runner (runner.h) over a pontoon and a bridge: its rows equal the structure's own run
 * (fb_run_model with fb_run_row, fb_bridge_run_model) bit for bit, its layout is as wide as its
 * rows, its summary.json is the structure's byte for byte and reads back exactly through the one
 * reader, a run asked for a baseline it was made without is refused. */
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

/* The default pontoon over 30 s (Hs 2.1 m: its deck gets wet at times). */
static fbCaseDef pontoon_case(void) {
    fbCaseDef def = fb_case_def_default();
    def.sim.duration = 30.0;
    return def;
}

/* A tiny straight bridge: 3 pontoons, 10 s at dt 0.1 s, Hs 3 m. */
static fbCaseDef bridge_case(void) {
    fbCaseDef def = fb_case_def_default();
    def.bridge.bridge.pontoon_count = 3;
    def.bridge.bridge.radius = 0.0;
    def.sim.duration = 10.0;
    def.sim.dt = 0.1;
    def.sim.output_interval = 0.1;
    def.waves.sea.hs = 3.0;
    def.waves.seed = 7;
    return def;
}

/* The rows of a run, t and the values, kept for comparison. */
typedef struct Rows {
    int width; /* values a row besides t */
    long count;
    double* v; /* count x (1 + width) */
} Rows;

static void rows_add(Rows* r, double t, const double* values) {
    double* grown = realloc(r->v, (size_t)(r->count + 1) * (size_t)(r->width + 1) * sizeof *grown);
    assert_non_null(grown);
    r->v = grown;
    double* row = r->v + r->count * (r->width + 1);
    row[0] = t;
    memcpy(row + 1, values, (size_t)r->width * sizeof *values);
    r->count++;
}

static int runner_row(void* user, const fbRunnerRow* row) {
    if (row->values) {
        rows_add(user, row->t, row->values);
    }
    return 0;
}

/* The pontoon's rows by its own time loop. */
typedef struct PontoonRows {
    Rows* rows;
    const fbSim* sim;
    double* buf;
} PontoonRows;

static int pontoon_row(void* user, const fbSimSample* s, const fbSimState* state, int recorded,
                       long step, long steps) {
    PontoonRows* p = user;
    (void)step;
    (void)steps;
    if (recorded) {
        fb_run_row(p->sim, s, state, 1, 1, p->buf);
        rows_add(p->rows, s->t, p->buf);
    }
    return 0;
}

static int bridge_row(void* user, double t, const double* values, const fbBridgeSimState* state,
                      long step, long steps) {
    (void)state;
    (void)step;
    (void)steps;
    if (values) {
        rows_add(user, t, values);
    }
    return 0;
}

/* summary.json of a run as text. */
static char* summary_text(const fbRunner* r, const fbRunnerStats* with,
                          const fbRunnerStats* without, size_t* length) {
    char* text = NULL;
    FILE* f = open_memstream(&text, length);
    assert_non_null(f);
    assert_int_equal(fb_runner_summary_write(f, r, with, without), FB_OK);
    assert_int_equal(fclose(f), 0);
    return text;
}

static void test_pontoon(void** state) {
    (void)state;
    char msg[512];
    fbCaseDef def = pontoon_case();
    fbRunnerDef rd = fb_runner_def_default();
    rd.def = &def;
    rd.cells = 1;
    rd.all_channels = 1;
    fbRunner* r = NULL;
    assert_int_equal(fb_runner_create(&rd, &r, msg, sizeof msg, NULL, 0), FB_OK);
    assert_int_equal(fb_runner_pontoon_count(r), 1);
    assert_int_equal(fb_runner_station_count(r), 0);
    assert_null(fb_runner_bridge_run(r));
    const fbSim* sim = fb_run_sim(fb_runner_pontoon_run(r));
    int width = fb_runner_width(r);
    assert_int_equal(width, FB_RUN_CHANNELS + fb_deck_cells(fb_sim_deck(sim))->count);
    fbSeriesLayout* layout = NULL;
    assert_int_equal(fb_runner_layout(r, &layout), FB_OK);
    assert_int_equal(fb_series_layout_count(layout), width);
    assert_string_equal(fb_series_layout_channel(layout, FB_RUN_CH_FZ_EXC)->name, "Fz_exc");
    assert_string_equal(fb_series_layout_channel(layout, FB_RUN_CHANNELS)->name, "zeta_1");
    fb_series_layout_destroy(layout);

    /* The runner's rows and statistics against the pontoon's own loop. */
    Rows a = {width, 0, NULL}, b = {width, 0, NULL};
    fbRunnerStats *with = NULL, *without = NULL;
    assert_int_equal(fb_runner_stats_create(r, &with), FB_OK);
    assert_int_equal(fb_runner_stats_create(r, &without), FB_OK);
    assert_int_equal(fb_runner_model(r, 0, with, runner_row, &a, NULL, msg, sizeof msg), FB_OK);
    assert_int_equal(fb_runner_model(r, 1, without, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    static fbRunStats own;
    fb_run_stats_init(&own);
    PontoonRows p = {&b, sim, malloc((size_t)width * sizeof(double))};
    assert_non_null(p.buf);
    assert_int_equal(fb_run_model(sim, &own, pontoon_row, &p, NULL, msg, sizeof msg), FB_OK);
    assert_int_equal(a.count, b.count);
    assert_true(a.count > 100);
    assert_memory_equal(a.v, b.v, (size_t)a.count * (size_t)(width + 1) * sizeof(double));
    assert_memory_equal(fb_runner_stats_pontoon(with)->ch, own.ch, sizeof own.ch);
    assert_int_equal(fb_runner_stats_exceedances(with), own.deck.exceedance.count);

    /* summary.json as the pontoon's writer gives it, read back exactly by the one reader. */
    size_t length = 0;
    char* text = summary_text(r, with, without, &length);
    char* own_text = NULL;
    size_t own_length = 0;
    FILE* f = open_memstream(&own_text, &own_length);
    fb_run_write_summary(f, fb_runner_case(r), fb_runner_stats_pontoon(with),
                         fb_runner_stats_pontoon(without));
    fclose(f);
    assert_int_equal(length, own_length);
    assert_memory_equal(text, own_text, length);
    fbRunnerSummary* s = NULL;
    assert_int_equal(fb_runner_summary_read(text, length, "summary.json", &s, msg, sizeof msg),
                     FB_OK);
    assert_int_equal(s->pontoon_count, 1);
    assert_int_equal(s->station_count, 0);
    assert_non_null(s->pontoon);
    assert_null(s->pontoons);
    assert_int_equal(s->has_baseline, 1);
    assert_string_equal(s->name, def.name);
    for (int c = 0; c < FB_RUN_CHANNELS; ++c) {
        const fbChannelStats* ch = &fb_runner_stats_pontoon(with)->ch[c];
        if (ch->n > 0) {
            assert_true(s->pontoon->max[c] == ch->max); /* exact: 17 digits */
            assert_true(s->pontoon->min[c] == ch->min);
        }
    }
    fb_runner_summary_destroy(s);
    free(text);
    free(own_text);
    free(p.buf);
    free(a.v);
    free(b.v);
    fb_runner_stats_destroy(with);
    fb_runner_stats_destroy(without);
    fb_runner_destroy(r);
}

static void test_bridge(void** state) {
    (void)state;
    char msg[512];
    fbCaseDef def = bridge_case();
    fbRunnerDef rd = fb_runner_def_default();
    rd.def = &def;
    rd.side_by_side = 1;
    fbRunner* r = NULL;
    assert_int_equal(fb_runner_create(&rd, &r, msg, sizeof msg, NULL, 0), FB_OK);
    assert_int_equal(fb_runner_pontoon_count(r), 3);
    assert_null(fb_runner_pontoon_run(r));
    assert_null(fb_runner_flow_cells(r));
    int width = fb_runner_width(r);
    fbSeriesLayout* layout = NULL;
    assert_int_equal(fb_runner_layout(r, &layout), FB_OK);
    assert_int_equal(fb_series_layout_count(layout), width);
    assert_int_equal(width, 3 * FB_BRIDGE_PONTOON_CHANNELS +
                                fb_runner_station_count(r) * FB_BRIDGE_STATION_CHANNELS);
    fb_series_layout_destroy(layout);

    /* The runner's rows against the bridge's own loop on another run of the same case. */
    Rows a = {width, 0, NULL}, b = {width, 0, NULL};
    fbRunnerStats *with = NULL, *without = NULL;
    assert_int_equal(fb_runner_stats_create(r, &with), FB_OK);
    assert_int_equal(fb_runner_stats_create(r, &without), FB_OK);
    assert_int_equal(fb_runner_model(r, 0, with, runner_row, &a, NULL, msg, sizeof msg), FB_OK);
    assert_int_equal(fb_runner_model(r, 1, without, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    fbBridgeRun* own = NULL;
    fbBridgeRunStats* own_stats = NULL;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &own, msg, sizeof msg, NULL, 0), FB_OK);
    assert_int_equal(fb_bridge_run_stats_create(own, &own_stats), FB_OK);
    assert_int_equal(fb_bridge_run_model(own, 0, own_stats, bridge_row, &b, NULL, msg, sizeof msg),
                     FB_OK);
    assert_int_equal(a.count, b.count);
    assert_true(a.count == 101);
    assert_memory_equal(a.v, b.v, (size_t)a.count * (size_t)(width + 1) * sizeof(double));

    /* The summary through the one reader: per pontoon and station, exactly. */
    size_t length = 0;
    char* text = summary_text(r, with, without, &length);
    fbRunnerSummary* s = NULL;
    assert_int_equal(fb_runner_summary_read(text, length, "summary.json", &s, msg, sizeof msg),
                     FB_OK);
    const fbBridgeRunStats* bs = fb_runner_stats_bridge(with);
    assert_int_equal(s->pontoon_count, 3);
    assert_int_equal(s->station_count, fb_runner_station_count(r));
    assert_null(s->pontoon);
    assert_int_equal(s->has_baseline, 1);
    assert_non_null(s->baseline_pontoons);
    for (int p = 0; p < 3; ++p) {
        assert_int_equal(s->pontoons[p].exceedance_count, bs->deck[p].exceedance.count);
        assert_true(s->pontoons[p].max[2] == bs->eta[6 * p + 2].max);
    }
    for (int i = 0; i < s->station_count; ++i) {
        assert_true(s->stations[i].absmax[2] == bs->station_max[4 * i + 2]);
    }
    fb_runner_summary_destroy(s);

    /* Not a summary: the reader's message names the file. */
    assert_int_equal(fb_runner_summary_read("[1, 2]", 6, "x.json", &s, msg, sizeof msg),
                     FB_ERR_PARSE);
    assert_null(s);
    assert_non_null(strstr(msg, "x.json"));
    free(text);
    free(a.v);
    free(b.v);
    fb_bridge_run_stats_destroy(own_stats);
    fb_bridge_run_destroy(own);
    fb_runner_stats_destroy(with);
    fb_runner_stats_destroy(without);
    fb_runner_destroy(r);
}

static void test_no_baseline(void** state) {
    (void)state;
    char msg[512];
    fbCaseDef def = pontoon_case();
    def.sim.duration = 1.0;
    fbRunnerDef rd = fb_runner_def_default();
    rd.def = &def;
    rd.baseline = 0;
    fbRunner* r = NULL;
    fbRunnerStats* st = NULL;
    assert_int_equal(fb_runner_create(&rd, &r, msg, sizeof msg, NULL, 0), FB_OK);
    assert_int_equal(fb_runner_width(r), FB_RUN_WRITTEN);
    assert_int_equal(fb_runner_stats_create(r, &st), FB_OK);
    assert_int_equal(fb_runner_model(r, 1, st, NULL, NULL, NULL, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "baseline"));
    fb_runner_stats_destroy(st);
    fb_runner_destroy(r);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pontoon),
        cmocka_unit_test(test_bridge),
        cmocka_unit_test(test_no_baseline),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
