/* The bridge's run behind the runner (runner.h), private to the library and its tests:
 * preparing a bridge case, its layout, its statistics, the time loop with the bridge's callback,
 * summary.json written and read back, the balance check (src/run/bridge_run.c,
 * src/run/bridge_balance.c). The public part (bridge_run.h) keeps what the callers read: the
 * channels' names, the pontoons and stations, fbBridgeRunStats and the summary's per-pontoon and
 * per-station structs. */
#ifndef FREEBOARD_BRIDGE_RUN_PRIVATE_H
#define FREEBOARD_BRIDGE_RUN_PRIVATE_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/bridge_run.h>

#include "run_private.h"

/* The name of pontoon channel c ("eta3") and of station channel c ("My"); NULL out of range. */
const char* fb_bridge_pontoon_channel_name(int channel);
const char* fb_bridge_station_channel_name(int channel);

/* Prepares a bridge case (bridge.bridge.pontoon_count > 0): validates it, resolves the bridge's
 * automatic values (fb_case_resolve_bridge), nu's period and heading (an automatic heading is
 * taken per pontoon relative to its own long axis), one build-up for waves and motions; reads
 * the spectrum tables (relative to `case_path`'s directory; NULL: the current one), builds the
 * wave field and the coupled model with deck loads as the case says, and places the girder
 * stations (bridge.force_stations; none given: at the pontoons). The model without deck loads
 * (the baseline) is built when its run starts (fb_bridge_run_model), in place of the other, so
 * that one run holds one model's wave channels at a time. Returns the status with a sentence in
 * msg; FB_ERR_INVALID for a case without a bridge. `warnings` (may be NULL) receives the wave
 * field's warnings, one a line. */
fbStatus fb_bridge_run_create(const fbCaseDef* def, const char* case_path, fbBridgeRun** out,
                              char* msg, size_t msg_size, char* warnings, size_t warnings_size);

/* Frees a run. NULL is allowed. */
void fb_bridge_run_destroy(fbBridgeRun* run);

/* Builds the baseline's model beside the model with deck loads (both then stay in memory,
 * sharing the wave-channel tables), so that fb_bridge_run_model may run the two at once, one
 * thread each (each with its own statistics). Returns a model's error. */
fbStatus fb_bridge_run_prepare(fbBridgeRun* run, char* msg, size_t msg_size);

/* The model with deck loads as the case says (owned; NULL while the baseline's is built in its
 * place by fb_bridge_run_model). */
const fbBridgeSim* fb_bridge_run_sim(const fbBridgeRun* run);

/* The channels of a row as a series layout: per pontoon the quantities zeta .. My_deck over
 * the dimension pontoon (arc lengths pontoon_s), per station N, T, My, Mz over the dimension
 * station (station_s), named as timeseries.csv's columns, with units and long names. Free it
 * with fb_series_layout_destroy. Returns FB_ERR_NOMEM. */
fbStatus fb_bridge_run_layout(const fbBridgeRun* run, fbSeriesLayout** out);

/* Allocates empty statistics for a run's pontoons and stations. Returns FB_ERR_NOMEM. */
fbStatus fb_bridge_run_stats_create(const fbBridgeRun* run, fbBridgeRunStats** out);

/* Frees statistics. NULL is allowed. */
void fb_bridge_run_stats_destroy(fbBridgeRunStats* stats);

/* Called by fb_bridge_run_model after every step. On the output grid at t >= 0 (`values` not
 * NULL) it gets the row of fb_bridge_run_channel_count values at time t, already added to the
 * statistics; between those `values` is NULL. `step` counts from 0 to `steps`. Return non-zero
 * to stop the run. */
typedef int (*fbBridgeRunSampleFn)(void* user, double t, const double* values,
                                   const fbBridgeSimState* state, long step, long steps);

/* Runs the model with deck loads (`baseline` 0) or without them (1) from rest to the end, feeding
 * `stats` (from fb_bridge_run_stats_create, empty) and `on_sample` (may be NULL); closes the
 * statistics when the run completes. The model is built first when it is not the one in memory
 * (freeing the other; the models are deterministic, so a rebuilt model runs the same). Returns
 * FB_OK (*stopped = 1 when on_sample stopped it; `stopped` may be NULL), FB_ERR_NOMEM, a model's
 * error, or the solver's FB_ERR_NUMERIC with its message. */
fbStatus fb_bridge_run_model(fbBridgeRun* run, int baseline, fbBridgeRunStats* stats,
                             fbBridgeRunSampleFn on_sample, void* user, int* stopped, char* msg,
                             size_t msg_size);

/* Writes summary.json: {"case", "duration", "pontoons": [per pontoon: "pontoon", "s",
 * "exceedance", "channels"], "girder": {"stations": [...]}, "solver", "baseline"} (baseline may
 * be NULL). Numbers with 17 significant digits, null for none. */
fbStatus fb_bridge_run_write_summary(FILE* stream, const fbBridgeRun* run,
                                     const fbBridgeRunStats* stats,
                                     const fbBridgeRunStats* baseline);

/* A bridge summary.json read back (fb_bridge_run_read_summary). */
typedef struct fbBridgeRunSummary {
    char name[FB_CASE_NAME_MAX];
    double duration; /* recorded time [s] */
    int pontoon_count, station_count;
    long unconverged_steps;
    fbBridgeSummaryPontoon pontoons[FB_BRIDGE_MAX_PONTOONS];
    fbBridgeSummaryStation stations[FB_BRIDGE_MAX_STATIONS];
    int has_baseline; /* 1 when "baseline" was present */
    fbBridgeSummaryPontoon baseline_pontoons[FB_BRIDGE_MAX_PONTOONS];
    fbBridgeSummaryStation baseline_stations[FB_BRIDGE_MAX_STATIONS];
} fbBridgeRunSummary;

/* Reads a summary.json written by fb_bridge_run_write_summary (`length` bytes of `text`; `name`
 * for messages). Numbers come back exactly. Returns FB_ERR_PARSE with "name:line:column:
 * sentence" in msg when the text is not such a summary. */
fbStatus fb_bridge_run_read_summary(const char* text, size_t length, const char* name,
                                    fbBridgeRunSummary* out, char* msg, size_t msg_size);

/* 1 when a summary.json text is a bridge's (it has "pontoons"), else 0; no full parse. */
int fb_bridge_run_is_summary(const char* text, size_t length);

/* FB_OK when the bridge floats near its waterline before a run: the static response of the
 * whole bridge (fb_bridge_sim_static: girder, hydrostatics, body.springs and moorings together)
 * to every pontoon's buoyancy minus weight plus body.load (fb_sim_static_balance, in the global
 * frame), plus `extra` (may be NULL: 6 values per pontoon [N, N m], global frame, at the body
 * origins: static loads the model applies besides the pontoons', e.g. a girder's weight), leaves
 * every pontoon's heave within half its draft upwards and half its freeboard downwards (as
 * fb_run_check_balance asks of one pontoon). Else FB_ERR_INVALID with "body.mass: ..." naming
 * the mass, the displaced mass, the pontoon and its offset. A bridge without a static solution
 * (free ends, no moorings) is checked pontoon by pontoon with fb_run_check_balance. draft and
 * freeboard [m]. Called by fb_bridge_run_create (src/run/bridge_balance.c). */
fbStatus fb_bridge_run_check_balance(const fbBridgeSim* model, double draft, double freeboard,
                                     const double* extra, char* msg, size_t msg_size);

#endif
