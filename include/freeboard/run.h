/* A single pontoon's run as the runner's callers see it (runner.h: fb_runner_pontoon_run,
 * fb_runner_stats_pontoon, fbRunnerSummary): the body's hydrodynamic files (also for `freeboard
 * hydro`), the prepared run's case and model, the named channels FB_RUN_CH_*, the one statistics
 * accumulator's types (fbChannelStats, fbDeckStats: a single pontoon's and each of a bridge's
 * pontoons), a single pontoon's statistics and its summary.json read back. Preparing the run,
 * its time loop and summary.json are the library's own (src/run/run_private.h), behind the runner.
 */
#ifndef FREEBOARD_RUN_H
#define FREEBOARD_RUN_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/case.h>
#include <freeboard/export.h>
#include <freeboard/series.h>
#include <freeboard/sim.h>
#include <freeboard/stats.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The files a case's body refers to: `hydro.coefficients` and `hydro.wamit` (the body
 * definition points into them, so they live as long as the models built from it). */
typedef struct fbRunFiles {
    fbCoefficients* coefficients; /* or NULL */
    fbWamitData wamit;
    int have_wamit;
} fbRunFiles;

/** Reads them, relative to `case_path`'s directory (NULL: the current directory), points
 * def->body at them and resolves an automatic excitation (WAMIT's when the data have it, else
 * the built-in). Returns the status with "hydro.KEY: sentence" in msg. `files` is zeroed first;
 * free it with fb_run_files_free, also after a failure. Used by fb_run_create and
 * fb_bridge_run_create. */
FB_API fbStatus fb_run_load_files(fbCaseDef* def, const char* case_path, fbRunFiles* files,
                                  char* msg, size_t msg_size);

/** Frees what fb_run_load_files read. NULL is allowed. */
FB_API void fb_run_files_free(fbRunFiles* files);

/** A prepared run. */
typedef struct fbRun fbRun;

/** The case with every default resolved (what case.resolved.yml holds). */
FB_API const fbCaseDef* fb_run_case(const fbRun* run);

/** The model with deck loads as the case says. */
FB_API const fbSim* fb_run_sim(const fbRun* run);

/** Number of channels of a sample, their names (timeseries.csv's columns after t, then
 * `Fz_exc` and `iterations`) and values. */
#define FB_RUN_CHANNELS 22
#define FB_RUN_WRITTEN 20 /* the first channels that timeseries.csv holds */

/** The index of each channel of a single pontoon's sample (fb_run_channel_values). */
enum {
    FB_RUN_CH_ZETA = 0,           /* incident elevation at the body origin [m] */
    FB_RUN_CH_ETA1 = 1,           /* motions eta1..eta6 are FB_RUN_CH_ETA1 + 0..5 [m, rad] */
    FB_RUN_CH_ETA3_ACC = 7,       /* heave acceleration [m/s^2] */
    FB_RUN_CH_ETA4_ACC = 8,       /* roll acceleration [rad/s^2] */
    FB_RUN_CH_ETA5_ACC = 9,       /* pitch acceleration [rad/s^2] */
    FB_RUN_CH_CHI_MAX = 10,       /* largest upwell over the cells (eq. 3) [m] */
    FB_RUN_CH_H_MAX = 11,         /* largest freeboard exceedance (eq. 5) [m] */
    FB_RUN_CH_WET_CELLS = 12,     /* cells with water on deck */
    FB_RUN_CH_CLEARANCE_MIN = 13, /* smallest deck height above still water [m] */
    FB_RUN_CH_FZ_DECK = 14,       /* water-on-deck loads (eq. 8) [N, N m] */
    FB_RUN_CH_MX_DECK = 15,
    FB_RUN_CH_MY_DECK = 16,
    FB_RUN_CH_DFZ = 17, /* restoring correction (eq. 12) [N, N m] */
    FB_RUN_CH_DMX = 18,
    FB_RUN_CH_DMY = 19,
    FB_RUN_CH_FZ_EXC = 20,    /* heave excitation [N] (summary only) */
    FB_RUN_CH_ITERATIONS = 21 /* Newton iterations of the step (summary only) */
};

/** The name of a channel (timeseries.csv's column) and the channels' values of a sample. */
FB_API const char* fb_run_channel_name(int channel);
/** Its unit (UDUNITS text, "m", "N m") and its long name (timeseries.nc's long_name); NULL out
 * of range. A single pontoon's channels and a bridge's pontoon channels. */
FB_API const char* fb_run_channel_unit(int channel);
FB_API const char* fb_run_channel_long_name(int channel);
FB_API void fb_run_channel_values(const fbSimSample* sample, double values[FB_RUN_CHANNELS]);

/* ---- The one statistics accumulator of a run, a single pontoon's or a bridge's ---------- */

/** Running statistics of one channel (Welford). */
typedef struct fbChannelStats {
    long n;
    double min, max, mean, m2;
} fbChannelStats;

/** Running statistics of one pontoon's deck over the recorded samples, the same for a single
 * pontoon and for each pontoon of a bridge. */
typedef struct fbDeckStats {
    fbEvents exceedance;     /* deck.exceedance > 0: water outside above the freeboard */
    double H_max, H_max_t;   /* largest H_max [m] (the shallow-water model: depth) and its time;
                                0 while none */
    double Fz_min, Fz_min_t; /* most negative deck force [N] and its time; 0 while none */
    fbEvents submerged;      /* lowest deck clearance < 0 */
    double clearance_min, clearance_min_t; /* lowest deck clearance [m] (+inf while none) */
} fbDeckStats;

/** Statistics of a single pontoon's run: its channels and its deck (the accumulator above, as
 * each pontoon of a bridge has it, fbBridgeRunStats), the upcrossings per cell, the solver's
 * counters and the shallow-water model's water balance. */
typedef struct fbRunStats {
    fbChannelStats ch[FB_RUN_CHANNELS];
    fbDeckStats deck;            /* the deck's events and extremes */
    long unconverged, cut_steps; /* from the state, at the end */
    int has_flow;                /* 1 with the shallow-water deck model: its water balance [kg] */
    double flow_water, flow_in, flow_out; /* on deck at the end, total inflow and outflow */
    const fbSim* sim; /* the model run (not owned; set by the time loop): summary.json's
                         radiation_memory */
    /* Upcrossings of the freeboard s0 per deck cell (fb_run_stats_upcrossings; 0 cells: not
     * counted): r_c(t_{k-1}) <= s0 < r_c(t_k) over the solver's steps at t >= 0, r_c = alpha nu
     * zeta_c - (eta3 + y_c eta4 - x_c eta5) the relative elevation of eq. 3 [m]. */
    int upcross_cells;
    double upcross_s0;    /* the freeboard [m] */
    long* upcross_count;  /* per cell, in the cell numbering of cells.csv (owned) */
    double* upcross_prev; /* r_c at the previous step [m] (owned) */
    int upcross_started;  /* 1 once a step at t >= 0 was seen */
} fbRunStats;

/** Standard deviation of a channel (0 with fewer than two samples). */
FB_API double fb_channel_std(const fbChannelStats* channel);

/** What summary.json holds, read back (fb_run_read_summary). */
typedef struct fbRunSummary {
    char name[FB_CASE_NAME_MAX];                       /* "case" */
    double duration;                                   /* recorded time [s] */
    double min[FB_RUN_CHANNELS], max[FB_RUN_CHANNELS]; /* per channel, SI units (NaN: null) */
    double mean[FB_RUN_CHANNELS], std[FB_RUN_CHANNELS];
    int exceedance_count;                  /* freeboard exceedance events */
    double exceedance_duration;            /* [s] */
    double H_max, H_max_t;                 /* largest exceedance [m], its time [s] (NaN: none) */
    double Fz_min, Fz_min_t;               /* most negative deck force [N], its time [s] */
    int submerged_count;                   /* deck-below-still-water events */
    double submerged_duration;             /* [s] */
    double clearance_min, clearance_min_t; /* [m], [s] */
    long unconverged_steps, cut_cell_steps;
    int has_baseline; /* 1 when "baseline" was present */
    double baseline_min[FB_RUN_CHANNELS], baseline_max[FB_RUN_CHANNELS];
    double baseline_mean[FB_RUN_CHANNELS], baseline_std[FB_RUN_CHANNELS];
    /* "upcrossings" (absent in the file: 0 cells, NULL): s0 [m] and the count per deck cell;
     * the baseline's likewise. Owned (fb_runner_summary_destroy frees them). */
    int upcross_cells, baseline_upcross_cells;
    double upcross_s0, baseline_upcross_s0;
    long *upcross_count, *baseline_upcross_count;
} fbRunSummary;

#ifdef __cplusplus
}
#endif

#endif
