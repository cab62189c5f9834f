/* The one time loop of a run, a single pontoon's or a bridge's (src/run/timeloop.c): it steps a
 * model from its initial state to the end, puts each step on the output grid, checks the
 * motion, feeds the statistics and hands each step to the caller, through a small interface
 * that each structure implements over its own solver (the single pontoon over fbSim in
 * src/run/run.c, the bridge over fbBridgeSim in src/run/bridge_run.c). Private: the public loops
 * are fb_runner_model (runner.h) and the wrappers fb_run_model and fb_bridge_run_model. */
#ifndef FREEBOARD_TIMELOOP_H
#define FREEBOARD_TIMELOOP_H

#include <stddef.h>

#include <freeboard/bridge_run.h>
#include <freeboard/run.h>
#include <freeboard/sim.h>
#include <freeboard/status.h>

/* What a structure's model does for the loop; `self` is the adapter's own state (the model,
 * its solver state, the statistics it feeds). Called in this order per step k = 0..steps:
 * step (k > 0), sample, check, record, then the caller's callback (which may ask row and
 * pontoon_state); finish once at the end, then destroy. */
typedef struct fbTimeLoopOps {
    /* One solver step. Returns the solver's status with its message. */
    fbStatus (*step)(void* self, char* msg, size_t msg_size);
    /* Reads the state after the step (what check and record use); returns its time t [s]. */
    double (*sample)(void* self);
    /* The motion's range of validity; `on_grid` is 1 when the step lies on the output grid
     * (build-up included). Returns FB_ERR_NUMERIC with its message. */
    fbStatus (*check)(void* self, int on_grid, char* msg, size_t msg_size);
    /* Feeds the statistics: `m` is the step's index on the solver's grid from t = 0 (negative in
     * the build-up), `recorded` 1 on the output grid at t >= 0. */
    void (*record)(void* self, long m, int recorded);
    /* The row of channels of a recorded step (the layout's values), or NULL when the adapter
     * was opened without rows. */
    const double* (*row)(void* self);
    /* A single pontoon's solver state (NULL on a bridge). */
    const fbSimState* (*pontoon_state)(void* self);
    /* A bridge's solver state (NULL for a single pontoon). */
    const fbBridgeSimState* (*bridge_state)(void* self);
    /* Closes the statistics when the run is `complete` (neither failed nor stopped). */
    void (*finish)(void* self, int complete);
    /* Frees the adapter. */
    void (*destroy)(void* self);
} fbTimeLoopOps;

/* A model opened for the loop. */
typedef struct fbTimeLoopModel {
    const fbTimeLoopOps* ops;
    void* self;
    long steps; /* solver steps of the run (k = 0..steps) */
    int stride; /* solver steps per output interval */
    double dt;  /* [s] */
} fbTimeLoopModel;

/* A step as the loop hands it to the caller. */
typedef struct fbTimeLoopStep {
    double t;         /* [s] */
    int recorded;     /* 1 on the output grid at t >= 0 (added to the statistics) */
    long step, steps; /* from 0 to steps */
} fbTimeLoopStep;

/* Called after every step; return non-zero to stop the run. */
typedef int (*fbTimeLoopFn)(void* user, const fbTimeLoopModel* model, const fbTimeLoopStep* step);

/* Runs an opened model to the end (or until `on_step`, may be NULL, stops it: *stopped = 1;
 * `stopped` may be NULL), then finishes and destroys it. Returns FB_OK or the model's error
 * with its message. */
fbStatus fb_timeloop_run(fbTimeLoopModel* model, fbTimeLoopFn on_step, void* user, int* stopped,
                         char* msg, size_t msg_size);

/* The single pontoon's adapter (src/run/run.c): a run of `sim` feeding `stats` (initialised by the
 * caller). With `row` non-zero, `row` gives the layout's row of fb_run_layout(sim, cells, all).
 * Returns FB_ERR_NOMEM with its message. */
fbStatus fb_run_loop_open(const fbSim* sim, fbRunStats* stats, int row, int cells, int all,
                          fbTimeLoopModel* out, char* msg, size_t msg_size);

/* The single pontoon adapter's current sample and solver state (for fb_run_model's callback). */
const fbSimSample* fb_run_loop_sample(const fbTimeLoopModel* model);

/* The bridge's adapter (src/run/bridge_run.c): a run of the model with deck loads (`baseline` 0)
 * or without (1), built first when it is not the one in memory, feeding `stats` (from
 * fb_bridge_run_stats_create); `row` always gives the row (the statistics are made from it).
 * Returns FB_ERR_NOMEM or a model's error with its message. */
fbStatus fb_bridge_run_loop_open(fbBridgeRun* run, int baseline, fbBridgeRunStats* stats,
                                 fbTimeLoopModel* out, char* msg, size_t msg_size);

/* The bridge adapter's solver state (for fb_bridge_run_model's callback). */
const fbBridgeSimState* fb_bridge_run_loop_state(const fbTimeLoopModel* model);

#endif
