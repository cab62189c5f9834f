/* The one runner of a case, a single pontoon or a bridge (runner.h): it holds the structure's
 * own run (run.c or bridge_run.c) and gives the callers one layout, one time loop with one row
 * callback, one set of statistics and one summary, written and read back. */
#include <assert.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include <freeboard/runner.h>

struct fbRunner {
    fbRun* run;          /* a single pontoon's, or NULL */
    fbBridgeRun* bridge; /* a bridge's, or NULL */
    int cells, all;      /* a single pontoon's row: the cell elevations, every channel */
};

struct fbRunnerStats {
    fbRunStats* pontoon;      /* a single pontoon's, or NULL */
    fbBridgeRunStats* bridge; /* a bridge's, or NULL */
};

fbRunnerDef fb_runner_def_default(void) {
    fbRunnerDef d;
    memset(&d, 0, sizeof d);
    d.baseline = 1;
    return d;
}

/* ---- The prepared case ------------------------------------------------------------------ */

fbStatus fb_runner_create(const fbRunnerDef* def, fbRunner** out, char* msg, size_t msg_size,
                          char* warnings, size_t warnings_size) {
    assert(def && def->def && out);
    *out = NULL;
    fbRunner* r = calloc(1, sizeof *r);
    if (!r) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the run");
    }
    r->cells = def->cells;
    r->all = def->all_channels;
    fbStatus st;
    if (def->def->bridge.bridge.pontoon_count > 0) {
        /* A bridge: the coupled model; the baseline's beside it when both go at once. */
        st = fb_bridge_run_create(def->def, def->case_path, &r->bridge, msg, msg_size, warnings,
                                  warnings_size);
        if (st == FB_OK && def->baseline && def->side_by_side) {
            st = fb_bridge_run_prepare(r->bridge, msg, msg_size);
        }
    } else {
        st = fb_run_create(def->def, def->case_path, def->baseline, &r->run, msg, msg_size,
                           warnings, warnings_size);
    }
    if (st != FB_OK) {
        fb_runner_destroy(r);
        return st;
    }
    *out = r;
    return FB_OK;
}

void fb_runner_destroy(fbRunner* r) {
    if (!r) {
        return;
    }
    fb_run_destroy(r->run);
    fb_bridge_run_destroy(r->bridge);
    free(r);
}

const fbCaseDef* fb_runner_case(const fbRunner* r) {
    return r->run ? fb_run_case(r->run) : fb_bridge_run_case(r->bridge);
}

int fb_runner_pontoon_count(const fbRunner* r) {
    return r->run ? 1 : fb_bridge_run_pontoon_count(r->bridge);
}

int fb_runner_station_count(const fbRunner* r) {
    return r->run ? 0 : fb_bridge_run_station_count(r->bridge);
}

const fbRun* fb_runner_pontoon_run(const fbRunner* r) {
    return r->run;
}

const fbBridgeRun* fb_runner_bridge_run(const fbRunner* r) {
    return r->bridge;
}

fbStatus fb_runner_layout(const fbRunner* r, fbSeriesLayout** out) {
    if (r->run) {
        return fb_run_layout(fb_run_sim(r->run), r->cells, r->all, out);
    }
    return fb_bridge_run_layout(r->bridge, out);
}

int fb_runner_width(const fbRunner* r) {
    if (r->run) {
        const fbSim* sim = fb_run_sim(r->run);
        return (r->all ? FB_RUN_CHANNELS : FB_RUN_WRITTEN) +
               (r->cells ? fb_deck_cells(fb_sim_deck(sim))->count : 0);
    }
    return fb_bridge_run_channel_count(r->bridge);
}

const fbCells* fb_runner_flow_cells(const fbRunner* r) {
    return r->run ? fb_sim_flow_cells(fb_run_sim(r->run)) : NULL;
}

int fb_runner_flow_depth(const fbRunner* r, const fbRunnerRow* row, double* h) {
    if (!r->run || !row->sim || !fb_sim_flow_cells(fb_run_sim(r->run))) {
        return 0;
    }
    return fb_sim_flow_depth(fb_run_sim(r->run), row->sim, h);
}

const fbCells* fb_runner_deck_flow_cells(const fbRunner* r, int p) {
    if (r->run) {
        return p == 0 ? fb_runner_flow_cells(r) : NULL;
    }
    const fbBridgeSim* m = fb_bridge_run_sim(r->bridge);
    return m && p >= 0 && p < fb_bridge_sim_pontoon_count(m)
               ? fb_sim_flow_cells(fb_bridge_sim_pontoon(m, p))
               : NULL;
}

int fb_runner_deck_flow_depth(const fbRunner* r, const fbRunnerRow* row, int p, double* h) {
    if (r->run) {
        return p == 0 ? fb_runner_flow_depth(r, row, h) : 0;
    }
    const fbBridgeSim* m = fb_bridge_run_sim(r->bridge);
    if (!m || !row->bridge || p < 0 || p >= fb_bridge_sim_pontoon_count(m)) {
        return 0;
    }
    return fb_bridge_sim_flow_depth(m, row->bridge, p, h);
}

/* ---- Statistics ------------------------------------------------------------------------- */

fbStatus fb_runner_stats_create(const fbRunner* r, fbRunnerStats** out) {
    *out = NULL;
    fbRunnerStats* s = calloc(1, sizeof *s);
    fbStatus st = s ? FB_OK : FB_ERR_NOMEM;
    if (st == FB_OK && r->run) {
        s->pontoon = calloc(1, sizeof *s->pontoon);
        st = s->pontoon ? FB_OK : FB_ERR_NOMEM;
        if (st == FB_OK) {
            fb_run_stats_init(s->pontoon);
            st = fb_run_stats_upcrossings(s->pontoon, fb_run_sim(r->run));
        }
    } else if (st == FB_OK) {
        st = fb_bridge_run_stats_create(r->bridge, &s->bridge);
    }
    if (st != FB_OK) {
        fb_runner_stats_destroy(s);
        return st;
    }
    *out = s;
    return FB_OK;
}

void fb_runner_stats_destroy(fbRunnerStats* s) {
    if (!s) {
        return;
    }
    if (s->pontoon) {
        fb_run_stats_release(s->pontoon);
    }
    free(s->pontoon);
    fb_bridge_run_stats_destroy(s->bridge);
    free(s);
}

const fbRunStats* fb_runner_stats_pontoon(const fbRunnerStats* s) {
    return s->pontoon;
}

const fbBridgeRunStats* fb_runner_stats_bridge(const fbRunnerStats* s) {
    return s->bridge;
}

int fb_runner_stats_exceedances(const fbRunnerStats* s) {
    if (s->pontoon) {
        return s->pontoon->exceedance.count;
    }
    int n = 0;
    for (int p = 0; p < s->bridge->pontoon_count; ++p) {
        n += s->bridge->exceedance[p].count;
    }
    return n;
}

/* ---- The time loop ---------------------------------------------------------------------- */

/* What the structure's time loop hands on to the caller's row callback. */
typedef struct RowLoop {
    const fbRunner* runner;
    const fbSim* sim; /* a single pontoon's model run */
    double* row;      /* a single pontoon's row */
    fbRunnerRowFn on_row;
    void* user;
} RowLoop;

static int pontoon_sample(void* user, const fbSimSample* s, const fbSimState* state, int recorded,
                          long step, long steps) {
    RowLoop* l = user;
    if (!l->on_row) {
        return 0;
    }
    fbRunnerRow row = {s->t, NULL, step, steps, state, NULL};
    if (recorded) {
        fb_run_row(l->sim, s, state, l->runner->cells, l->runner->all, l->row);
        row.values = l->row;
    }
    return l->on_row(l->user, &row);
}

static int bridge_sample(void* user, double t, const double* values, const fbBridgeSimState* state,
                         long step, long steps) {
    RowLoop* l = user;
    if (!l->on_row) {
        return 0;
    }
    fbRunnerRow row = {t, values, step, steps, NULL, state};
    return l->on_row(l->user, &row);
}

fbStatus fb_runner_model(fbRunner* r, int baseline, fbRunnerStats* stats, fbRunnerRowFn on_row,
                         void* user, int* stopped, char* msg, size_t msg_size) {
    assert(r && stats);
    RowLoop l = {r, NULL, NULL, on_row, user};
    if (r->bridge) {
        return fb_bridge_run_model(r->bridge, baseline, stats->bridge, bridge_sample, &l, stopped,
                                   msg, msg_size);
    }
    l.sim = baseline ? fb_run_baseline(r->run) : fb_run_sim(r->run);
    if (!l.sim) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "the run was prepared without its baseline (fbRunnerDef.baseline 0)");
    }
    l.row = malloc((size_t)fb_runner_width(r) * sizeof *l.row);
    if (!l.row) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for a row of the run");
    }
    fbStatus st = fb_run_model(l.sim, stats->pontoon, pontoon_sample, &l, stopped, msg, msg_size);
    free(l.row);
    return st;
}

/* ---- summary.json ----------------------------------------------------------------------- */

fbStatus fb_runner_summary_write(FILE* f, const fbRunner* r, const fbRunnerStats* stats,
                                 const fbRunnerStats* baseline) {
    if (r->run) {
        return fb_run_write_summary(f, fb_run_case(r->run), stats->pontoon,
                                    baseline ? baseline->pontoon : NULL);
    }
    return fb_bridge_run_write_summary(f, r->bridge, stats->bridge,
                                       baseline ? baseline->bridge : NULL);
}

void fb_runner_summary_destroy(fbRunnerSummary* s) {
    if (!s) {
        return;
    }
    if (s->pontoon) {
        fb_run_summary_release(s->pontoon);
    }
    free(s->pontoon);
    free(s->pontoons);
    free(s->stations);
    free(s->baseline_pontoons);
    free(s->baseline_stations);
    free(s);
}

/* A copy of `count` items of `size` bytes (NULL for none, or out of memory: *fail set). */
static void* copy_items(const void* from, int count, size_t size, int* fail) {
    if (count <= 0) {
        return NULL;
    }
    void* p = malloc((size_t)count * size);
    if (!p) {
        *fail = 1;
        return NULL;
    }
    memcpy(p, from, (size_t)count * size);
    return p;
}

/* A bridge's summary into the runner's (the fixed arrays of fbBridgeRunSummary read once). */
static fbStatus read_bridge(const char* text, size_t length, const char* name, fbRunnerSummary* out,
                            char* msg, size_t msg_size) {
    fbBridgeRunSummary* b = malloc(sizeof *b);
    if (!b) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the summary");
    }
    fbStatus st = fb_bridge_run_read_summary(text, length, name, b, msg, msg_size);
    if (st == FB_OK) {
        int fail = 0;
        memcpy(out->name, b->name, sizeof out->name);
        out->duration = b->duration;
        out->pontoon_count = b->pontoon_count;
        out->station_count = b->station_count;
        out->unconverged_steps = b->unconverged_steps;
        out->has_baseline = b->has_baseline;
        const size_t ps = sizeof *b->pontoons, ss = sizeof *b->stations;
        out->pontoons = copy_items(b->pontoons, b->pontoon_count, ps, &fail);
        out->stations = copy_items(b->stations, b->station_count, ss, &fail);
        if (b->has_baseline) {
            out->baseline_pontoons = copy_items(b->baseline_pontoons, b->pontoon_count, ps, &fail);
            out->baseline_stations = copy_items(b->baseline_stations, b->station_count, ss, &fail);
        }
        if (fail) {
            st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the summary");
        }
    }
    free(b);
    return st;
}

fbStatus fb_runner_summary_read(const char* text, size_t length, const char* name,
                                fbRunnerSummary** out, char* msg, size_t msg_size) {
    assert(text && out);
    *out = NULL;
    fbRunnerSummary* s = calloc(1, sizeof *s);
    if (!s) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the summary");
    }
    fbStatus st;
    if (fb_bridge_run_is_summary(text, length)) {
        st = read_bridge(text, length, name, s, msg, msg_size);
    } else {
        s->pontoon = calloc(1, sizeof *s->pontoon);
        st = s->pontoon ? fb_run_read_summary(text, length, name, s->pontoon, msg, msg_size)
                        : fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the summary");
        if (st == FB_OK) {
            memcpy(s->name, s->pontoon->name, sizeof s->name);
            s->duration = s->pontoon->duration;
            s->pontoon_count = 1;
            s->unconverged_steps = s->pontoon->unconverged_steps;
            s->has_baseline = s->pontoon->has_baseline;
        }
    }
    if (st != FB_OK) {
        fb_runner_summary_destroy(s);
        return st;
    }
    *out = s;
    return FB_OK;
}
