/* The one runner of a case, a single pontoon or a bridge (runner.h): it holds the structure's
 * own run (run.c or bridge_run.c) and gives the callers one layout, one time loop with one row
 * callback, one set of statistics and one summary, written and read back. What differs by kind
 * is one table of functions (RunnerKind), chosen once when the runner is made. */
#include <assert.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "timeloop.h"
#include <freeboard/runner.h>
#include "bridge_run_private.h"

typedef struct RunnerKind RunnerKind;

struct fbRunner {
    const RunnerKind* kind;
    fbRun* run;           /* a single pontoon's, or NULL */
    fbBridgeRun* bridge;  /* a bridge's, or NULL */
    const fbCaseDef* def; /* the resolved case (the structure's run's) */
    int pontoon_count;    /* 1 for a single pontoon */
    int station_count;    /* 0 for a single pontoon */
    int cells, all;       /* a single pontoon's row: the cell elevations, every channel */
};

struct fbRunnerStats {
    fbRunStats* pontoon;      /* a single pontoon's, or NULL */
    fbBridgeRunStats* bridge; /* a bridge's, or NULL */
    const fbDeckStats* deck;  /* per pontoon (in the one or the other) */
    int deck_count;
};

/* What the runner does by kind of structure. */
struct RunnerKind {
    fbStatus (*layout)(const fbRunner* r, fbSeriesLayout** out);
    int (*width)(const fbRunner* r);
    /* Allocates the structure's statistics into `s`. Returns FB_ERR_NOMEM. */
    fbStatus (*stats_create)(const fbRunner* r, fbRunnerStats* s);
    /* Opens the structure's model of a run for the one time loop; `rows` 1: the caller takes
     * rows. */
    fbStatus (*open)(fbRunner* r, int baseline, fbRunnerStats* stats, int rows,
                     fbTimeLoopModel* out, char* msg, size_t msg_size);
    fbStatus (*summary_write)(FILE* f, const fbRunner* r, const fbRunnerStats* stats,
                              const fbRunnerStats* baseline);
};

fbRunnerDef fb_runner_def_default(void) {
    fbRunnerDef d;
    memset(&d, 0, sizeof d);
    d.baseline = 1;
    return d;
}

/* ---- A single pontoon ------------------------------------------------------------------- */

static fbStatus pontoon_layout(const fbRunner* r, fbSeriesLayout** out) {
    return fb_run_layout(fb_run_sim(r->run), r->cells, r->all, out);
}

static int pontoon_width(const fbRunner* r) {
    const fbSim* sim = fb_run_sim(r->run);
    return (r->all ? FB_RUN_CHANNELS : FB_RUN_WRITTEN) +
           (r->cells ? fb_deck_cells(fb_sim_deck(sim))->count : 0);
}

static fbStatus pontoon_stats_create(const fbRunner* r, fbRunnerStats* s) {
    s->pontoon = calloc(1, sizeof *s->pontoon);
    if (!s->pontoon) {
        return FB_ERR_NOMEM;
    }
    fb_run_stats_init(s->pontoon);
    s->deck = &s->pontoon->deck;
    s->deck_count = 1;
    return fb_run_stats_upcrossings(s->pontoon, fb_run_sim(r->run));
}

static fbStatus pontoon_open(fbRunner* r, int baseline, fbRunnerStats* stats, int rows,
                             fbTimeLoopModel* out, char* msg, size_t msg_size) {
    const fbSim* sim = baseline ? fb_run_baseline(r->run) : fb_run_sim(r->run);
    if (!sim) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "the run was prepared without its baseline (fbRunnerDef.baseline 0)");
    }
    return fb_run_loop_open(sim, stats->pontoon, rows, r->cells, r->all, out, msg, msg_size);
}

static fbStatus pontoon_summary_write(FILE* f, const fbRunner* r, const fbRunnerStats* stats,
                                      const fbRunnerStats* baseline) {
    return fb_run_write_summary(f, r->def, stats->pontoon, baseline ? baseline->pontoon : NULL);
}

static const RunnerKind pontoon_kind = {pontoon_layout, pontoon_width, pontoon_stats_create,
                                        pontoon_open, pontoon_summary_write};

/* ---- A bridge --------------------------------------------------------------------------- */

static fbStatus bridge_layout(const fbRunner* r, fbSeriesLayout** out) {
    return fb_bridge_run_layout(r->bridge, out);
}

static int bridge_width(const fbRunner* r) {
    return fb_bridge_run_channel_count(r->bridge);
}

static fbStatus bridge_stats_create(const fbRunner* r, fbRunnerStats* s) {
    fbStatus st = fb_bridge_run_stats_create(r->bridge, &s->bridge);
    if (st == FB_OK) {
        s->deck = s->bridge->deck;
        s->deck_count = s->bridge->pontoon_count;
    }
    return st;
}

static fbStatus bridge_open(fbRunner* r, int baseline, fbRunnerStats* stats, int rows,
                            fbTimeLoopModel* out, char* msg, size_t msg_size) {
    (void)rows; /* a bridge's statistics are made from its rows */
    return fb_bridge_run_loop_open(r->bridge, baseline, stats->bridge, out, msg, msg_size);
}

static fbStatus bridge_summary_write(FILE* f, const fbRunner* r, const fbRunnerStats* stats,
                                     const fbRunnerStats* baseline) {
    return fb_bridge_run_write_summary(f, r->bridge, stats->bridge,
                                       baseline ? baseline->bridge : NULL);
}

static const RunnerKind bridge_kind = {bridge_layout, bridge_width, bridge_stats_create,
                                       bridge_open, bridge_summary_write};

/* ---- The prepared case ------------------------------------------------------------------ */

/* The structure's run of a case: a bridge (the coupled model; the baseline's beside it when both
 * go at once) or a single pontoon. */
static fbStatus create_structure(fbRunner* r, const fbRunnerDef* def, char* msg, size_t msg_size,
                                 char* warnings, size_t warnings_size) {
    fbStatus st;
    if (def->def->bridge.bridge.pontoon_count > 0) {
        r->kind = &bridge_kind;
        st = fb_bridge_run_create(def->def, def->case_path, &r->bridge, msg, msg_size, warnings,
                                  warnings_size);
        if (st == FB_OK && def->baseline && def->side_by_side) {
            st = fb_bridge_run_prepare(r->bridge, msg, msg_size);
        }
        if (st == FB_OK) {
            r->def = fb_bridge_run_case(r->bridge);
            r->pontoon_count = fb_bridge_run_pontoon_count(r->bridge);
            r->station_count = fb_bridge_run_station_count(r->bridge);
        }
        return st;
    }
    r->kind = &pontoon_kind;
    st = fb_run_create(def->def, def->case_path, def->baseline, &r->run, msg, msg_size, warnings,
                       warnings_size);
    if (st == FB_OK) {
        r->def = fb_run_case(r->run);
        r->pontoon_count = 1;
        r->station_count = 0;
    }
    return st;
}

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
    fbStatus st = create_structure(r, def, msg, msg_size, warnings, warnings_size);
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
    return r->def;
}

int fb_runner_pontoon_count(const fbRunner* r) {
    return r->pontoon_count;
}

int fb_runner_station_count(const fbRunner* r) {
    return r->station_count;
}

const fbRun* fb_runner_pontoon_run(const fbRunner* r) {
    return r->run;
}

const fbBridgeRun* fb_runner_bridge_run(const fbRunner* r) {
    return r->bridge;
}

fbStatus fb_runner_layout(const fbRunner* r, fbSeriesLayout** out) {
    return r->kind->layout(r, out);
}

int fb_runner_width(const fbRunner* r) {
    return r->kind->width(r);
}

/* The shallow-water deck model is a single pontoon's (a bridge's decks have the cell model). */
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
    fbStatus st = s ? r->kind->stats_create(r, s) : FB_ERR_NOMEM;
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
    int n = 0;
    for (int p = 0; p < s->deck_count; ++p) {
        n += s->deck[p].exceedance.count;
    }
    return n;
}

/* ---- The time loop ---------------------------------------------------------------------- */

/* The caller's row callback through the loop's. */
typedef struct RowCall {
    fbRunnerRowFn on_row;
    void* user;
} RowCall;

static int call_row(void* user, const fbTimeLoopModel* model, const fbTimeLoopStep* s) {
    const RowCall* c = user;
    const fbTimeLoopOps* ops = model->ops;
    fbRunnerRow row = {s->t,
                       s->recorded ? ops->row(model->self) : NULL,
                       s->step,
                       s->steps,
                       ops->pontoon_state(model->self),
                       ops->bridge_state(model->self)};
    return c->on_row(c->user, &row);
}

fbStatus fb_runner_model(fbRunner* r, int baseline, fbRunnerStats* stats, fbRunnerRowFn on_row,
                         void* user, int* stopped, char* msg, size_t msg_size) {
    assert(r && stats);
    if (stopped) {
        *stopped = 0;
    }
    fbTimeLoopModel model;
    fbStatus st = r->kind->open(r, baseline, stats, on_row != NULL, &model, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    RowCall call = {on_row, user};
    return fb_timeloop_run(&model, on_row ? call_row : NULL, &call, stopped, msg, msg_size);
}

/* ---- summary.json ----------------------------------------------------------------------- */

fbStatus fb_runner_summary_write(FILE* f, const fbRunner* r, const fbRunnerStats* stats,
                                 const fbRunnerStats* baseline) {
    return r->kind->summary_write(f, r, stats, baseline);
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
