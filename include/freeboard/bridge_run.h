/* A bridge case's run as the runner's callers see it (runner.h: fb_runner_bridge_run,
 * fb_runner_stats_bridge, fbRunnerSummary): the bridge's channels (per pontoon `pNN_*`, per
 * girder station `sNN_*`), its pontoons and girder stations, its running statistics (the one
 * accumulator of run.h, per pontoon and station) and the summary's per-pontoon and per-station
 * values read back. Preparing the run, its time loop and summary.json are the library's own
 * (src/run/bridge_run_private.h), behind the runner. */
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

/** A prepared bridge run. */
typedef struct fbBridgeRun fbBridgeRun;

/** The case with its defaults resolved (what case.resolved.yml holds). */
FB_API const fbCaseDef* fb_bridge_run_case(const fbBridgeRun* run);

/** Pontoons, girder stations, and the channels of a row (FB_BRIDGE_PONTOON_CHANNELS per pontoon,
 * then FB_BRIDGE_STATION_CHANNELS per station). */
FB_API int fb_bridge_run_pontoon_count(const fbBridgeRun* run);
FB_API int fb_bridge_run_station_count(const fbBridgeRun* run);
FB_API int fb_bridge_run_channel_count(const fbBridgeRun* run);

/** Arc length of pontoon p from the girder's start [m]. */
FB_API double fb_bridge_run_pontoon_station(const fbBridgeRun* run, int p);

/** Pontoon p's deck model (0-based): model.deck, or that of its bridge.deck_models entry. */
FB_API fbDeckFlow fb_bridge_run_pontoon_deck(const fbBridgeRun* run, int p);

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
    double* deck_flow;   /* 3 per pontoon: with a shallow-water deck (and deck loads) the water
                            on it at the end, the total inflow and outflow [kg]; NaN otherwise */
} fbBridgeRunStats;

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

#ifdef __cplusplus
}
#endif

#endif
