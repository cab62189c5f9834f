/* A prepared run of a bridge case (io + engine), the sibling of run.h for cases with `bridge:`:
 * its defaults resolved, its wave field and coupled models built (with deck loads as the case
 * says, and the baseline without), its girder stations placed; the time loop that turns each
 * recorded step into the bridge's channels (per pontoon `pNN_*`, per girder station `sNN_*`) and
 * feeds running statistics; the time series and summary.json of `freeboard simulate` and
 * `freeboard sweep` on a bridge, and the summary read back. Memory is bounded: a channel row is
 * handed to the caller as it is produced (and may be written at once), the statistics hold a few
 * numbers per pontoon and station. */
#ifndef FREEBOARD_BRIDGE_RUN_H
#define FREEBOARD_BRIDGE_RUN_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/bridge_sim.h>
#include <freeboard/case.h>
#include <freeboard/export.h>
#include <freeboard/run.h>
#include <freeboard/series.h>
#include <freeboard/stats.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Channels per pontoon, in the order of a row: zeta, eta1..eta6, chi_max, H_max, wet_cells,
 * Fz_deck, Mx_deck, My_deck (body frame, SI). */
#define FB_BRIDGE_PONTOON_CHANNELS 13
/** Channels per girder station: N, T, My, Mz (fb_bridge_station_forces). */
#define FB_BRIDGE_STATION_CHANNELS 4

/** The index of each pontoon channel in its pontoon's FB_BRIDGE_PONTOON_CHANNELS; eta1..eta6
 * are FB_BRIDGE_P_ETA1 + 0..5. */
enum {
    FB_BRIDGE_P_ZETA = 0,      /* the incident wave at the pontoon's origin [m] */
    FB_BRIDGE_P_ETA1 = 1,      /* the motions [m, rad] */
    FB_BRIDGE_P_CHI_MAX = 7,   /* the largest upwell over the deck's edge (eq. 3) [m] */
    FB_BRIDGE_P_H_MAX = 8,     /* the largest freeboard exceedance (eq. 5) [m] */
    FB_BRIDGE_P_WET_CELLS = 9, /* cells with water on deck */
    FB_BRIDGE_P_FZ_DECK = 10,  /* the water-on-deck loads (eq. 8) [N, N m] */
    FB_BRIDGE_P_MX_DECK = 11,
    FB_BRIDGE_P_MY_DECK = 12
};
/** The index of each station channel in its station's FB_BRIDGE_STATION_CHANNELS. */
enum { FB_BRIDGE_S_N = 0, FB_BRIDGE_S_T = 1, FB_BRIDGE_S_MY = 2, FB_BRIDGE_S_MZ = 3 };

/** The name of pontoon channel c ("eta3") and of station channel c ("My"); NULL out of range. */
FB_API const char* fb_bridge_pontoon_channel_name(int channel);
FB_API const char* fb_bridge_station_channel_name(int channel);

/** A prepared bridge run. */
typedef struct fbBridgeRun fbBridgeRun;

/** Prepares a bridge case (bridge.bridge.pontoon_count > 0): validates it, resolves the bridge's
 * automatic values (fb_case_resolve_bridge), nu's period and heading (an automatic heading is
 * taken per pontoon relative to its own long axis), one build-up for waves and motions; reads
 * the spectrum tables (relative to `case_path`'s directory; NULL: the current one), builds the
 * wave field and the coupled model with deck loads as the case says, and places the girder
 * stations (bridge.force_stations; none given: at the pontoons). The model without deck loads
 * (the baseline) is built when its run starts (fb_bridge_run_model), in place of the other, so
 * that one run holds one model's wave channels at a time. Returns the status with a sentence in
 * msg; FB_ERR_INVALID for a case without a bridge. `warnings` (may be NULL) receives the wave
 * field's warnings, one a line. */
FB_API fbStatus fb_bridge_run_create(const fbCaseDef* def, const char* case_path, fbBridgeRun** out,
                                     char* msg, size_t msg_size, char* warnings,
                                     size_t warnings_size);

/** Frees a run. NULL is allowed. */
FB_API void fb_bridge_run_destroy(fbBridgeRun* run);

/** Builds the baseline's model beside the model with deck loads (both then stay in memory,
 * sharing the wave-channel tables), so that fb_bridge_run_model may run the two at once, one
 * thread each (each with its own statistics). Returns a model's error. */
FB_API fbStatus fb_bridge_run_prepare(fbBridgeRun* run, char* msg, size_t msg_size);

/** The case with its defaults resolved (what case.resolved.yml holds). */
FB_API const fbCaseDef* fb_bridge_run_case(const fbBridgeRun* run);

/** The model with deck loads as the case says (owned; NULL while the baseline's is built in its
 * place by fb_bridge_run_model). */
FB_API const fbBridgeSim* fb_bridge_run_sim(const fbBridgeRun* run);

/** Pontoons, girder stations, and the channels of a row (FB_BRIDGE_PONTOON_CHANNELS per pontoon,
 * then FB_BRIDGE_STATION_CHANNELS per station). */
FB_API int fb_bridge_run_pontoon_count(const fbBridgeRun* run);
FB_API int fb_bridge_run_station_count(const fbBridgeRun* run);
FB_API int fb_bridge_run_channel_count(const fbBridgeRun* run);

/** The channels of a row as a series layout: per pontoon the quantities zeta .. My_deck over
 * the dimension pontoon (arc lengths pontoon_s), per station N, T, My, Mz over the dimension
 * station (station_s), named as timeseries.csv's columns, with units and long names. Free it
 * with fb_series_layout_destroy. Returns FB_ERR_NOMEM. */
FB_API fbStatus fb_bridge_run_layout(const fbBridgeRun* run, fbSeriesLayout** out);

/** Arc length of pontoon p from the girder's start [m]. */
FB_API double fb_bridge_run_pontoon_station(const fbBridgeRun* run, int p);

/** Girder station i (0-based; its channels are named s<i+1>_*). */
FB_API const fbBridgeStation* fb_bridge_run_station(const fbBridgeRun* run, int i);

/** The name of channel c of a row into buf ("p03_eta3", "s12_My"). Returns buf. */
FB_API const char* fb_bridge_run_channel_name(const fbBridgeRun* run, int channel, char* buf,
                                              size_t size);

/** Running statistics of one run, with the accumulator of a single pontoon's (run.h): per
 * pontoon its deck (the exceedance events, H_max > 0, the largest H and the most negative deck
 * force Fz with their times, the deck below still water) and eta1..eta6; per station the largest
 * |N|, |T|, |My|, |Mz|; the solver's counters. Arrays are owned. */
typedef struct fbBridgeRunStats {
    int pontoon_count, station_count;
    fbDeckStats* deck;   /* per pontoon */
    fbChannelStats* eta; /* 6 per pontoon: eta[6 p + k] */
    double* station_max; /* 4 per station: max |N|, |T|, |My|, |Mz| [N, N m] */
    long unconverged;    /* steps whose Newton iterations hit the limit (at the end) */
} fbBridgeRunStats;

/** Allocates empty statistics for a run's pontoons and stations. Returns FB_ERR_NOMEM. */
FB_API fbStatus fb_bridge_run_stats_create(const fbBridgeRun* run, fbBridgeRunStats** out);

/** Frees statistics. NULL is allowed. */
FB_API void fb_bridge_run_stats_destroy(fbBridgeRunStats* stats);

/** Called by fb_bridge_run_model after every step. On the output grid at t >= 0 (`values` not
 * NULL) it gets the row of fb_bridge_run_channel_count values at time t, already added to the
 * statistics; between those `values` is NULL. `step` counts from 0 to `steps`. Return non-zero
 * to stop the run. */
typedef int (*fbBridgeRunSampleFn)(void* user, double t, const double* values,
                                   const fbBridgeSimState* state, long step, long steps);

/** Runs the model with deck loads (`baseline` 0) or without them (1) from rest to the end, feeding
 * `stats` (from fb_bridge_run_stats_create, empty) and `on_sample` (may be NULL); closes the
 * statistics when the run completes. The model is built first when it is not the one in memory
 * (freeing the other; the models are deterministic, so a rebuilt model runs the same). Returns
 * FB_OK (*stopped = 1 when on_sample stopped it; `stopped` may be NULL), FB_ERR_NOMEM, a model's
 * error, or the solver's FB_ERR_NUMERIC with its message. */
FB_API fbStatus fb_bridge_run_model(fbBridgeRun* run, int baseline, fbBridgeRunStats* stats,
                                    fbBridgeRunSampleFn on_sample, void* user, int* stopped,
                                    char* msg, size_t msg_size);

/** Writes summary.json: {"case", "duration", "pontoons": [per pontoon: "pontoon", "s",
 * "exceedance", "channels"], "girder": {"stations": [...]}, "solver", "baseline"} (baseline may
 * be NULL). Numbers with 17 significant digits, null for none. */
FB_API fbStatus fb_bridge_run_write_summary(FILE* stream, const fbBridgeRun* run,
                                            const fbBridgeRunStats* stats,
                                            const fbBridgeRunStats* baseline);

/** What summary.json holds per pontoon and per station, read back. */
typedef struct fbBridgeSummaryPontoon {
    double s;                               /* arc length of the pontoon [m] */
    int exceedance_count;                   /* events */
    double exceedance_duration;             /* [s] */
    double H_max, H_max_t;                  /* [m], [s] (NaN: none) */
    double Fz_min, Fz_min_t;                /* [N], [s] */
    double min[6], max[6], mean[6], std[6]; /* eta1..eta6 [m, rad] */
} fbBridgeSummaryPontoon;
typedef struct fbBridgeSummaryStation {
    double s;         /* arc length [m] */
    double absmax[4]; /* max |N|, |T|, |My|, |Mz| [N, N m] */
} fbBridgeSummaryStation;

/** A bridge summary.json read back (fb_bridge_run_read_summary). */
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

/** Reads a summary.json written by fb_bridge_run_write_summary (`length` bytes of `text`; `name`
 * for messages). Numbers come back exactly. Returns FB_ERR_PARSE with "name:line:column:
 * sentence" in msg when the text is not such a summary. */
FB_API fbStatus fb_bridge_run_read_summary(const char* text, size_t length, const char* name,
                                           fbBridgeRunSummary* out, char* msg, size_t msg_size);

/** 1 when a summary.json text is a bridge's (it has "pontoons"), else 0; no full parse. */
FB_API int fb_bridge_run_is_summary(const char* text, size_t length);

/** FB_OK when the bridge floats near its waterline before a run: the static response of the
 * whole bridge (fb_bridge_sim_static: girder, hydrostatics, body.springs and moorings together)
 * to every pontoon's buoyancy minus weight plus body.load (fb_sim_static_balance, in the global
 * frame), plus `extra` (may be NULL: 6 values per pontoon [N, N m], global frame, at the body
 * origins: static loads the model applies besides the pontoons', e.g. a girder's weight), leaves
 * every pontoon's heave within half its draft upwards and half its freeboard downwards (as
 * fb_run_check_balance asks of one pontoon). Else FB_ERR_INVALID with "body.mass: ..." naming
 * the mass, the displaced mass, the pontoon and its offset. A bridge without a static solution
 * (free ends, no moorings) is checked pontoon by pontoon with fb_run_check_balance. draft and
 * freeboard [m]. Called by fb_bridge_run_create (src/bridge_balance.c). */
FB_API fbStatus fb_bridge_run_check_balance(const fbBridgeSim* model, double draft,
                                            double freeboard, const double* extra, char* msg,
                                            size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif
