/* A prepared simulation of a case (io + engine): its data files read (spectrum tables, WAMIT,
 * coefficient files, relative to the case file), its defaults resolved, its models built (with
 * deck loads as the case says, and the baseline without); and the statistics of a run's
 * channels. Shared by `freeboard simulate`, `freeboard sweep` and the Python package. */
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

/** Rewrites every file path of a case as an absolute path: `hydro.wamit`,
 * `hydro.coefficients`, `waves.spectrum_file` and each `waves.components[i].spectrum_file`. A
 * relative path is taken relative to `case_path`'s directory (NULL: the current directory), so
 * that the case written back (case.resolved.yml) names the same files from wherever it lies.
 * Returns FB_ERR_INVALID with "KEY: sentence" in msg when a path made absolute does not fit its
 * field. Called by fb_run_create and fb_bridge_run_create. */
FB_API fbStatus fb_run_absolute_paths(fbCaseDef* def, const char* case_path, char* msg,
                                      size_t msg_size);

/** Frees what fb_run_load_files read. NULL is allowed. */
FB_API void fb_run_files_free(fbRunFiles* files);

/** A prepared run. */
typedef struct fbRun fbRun;

/** Prepares a case: reads its files (relative to `case_path`'s directory; NULL: the current
 * directory), resolves its defaults (one build-up for waves and motions, the mass, the
 * excitation), builds the wave field and the models. With `baseline` non-zero a second model
 * without deck loads is built. Returns the status with "key: sentence" in msg. `warnings` (may
 * be NULL) receives the wave field's warnings, one a line. */
FB_API fbStatus fb_run_create(const fbCaseDef* def, const char* case_path, int baseline,
                              fbRun** out, char* msg, size_t msg_size, char* warnings,
                              size_t warnings_size);

/** Frees a run. NULL is allowed. */
FB_API void fb_run_destroy(fbRun* run);

/** The case with every default resolved (what case.resolved.yml holds). */
FB_API const fbCaseDef* fb_run_case(const fbRun* run);

/** The model with deck loads as the case says, and the baseline (NULL when not built). */
FB_API const fbSim* fb_run_sim(const fbRun* run);
FB_API const fbSim* fb_run_baseline(const fbRun* run);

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

/** The channels a single pontoon's time series holds (the first FB_RUN_WRITTEN, or with `all`
 * non-zero all FB_RUN_CHANNELS, named as timeseries.csv's columns, with units and long names;
 * with `cells` non-zero also zeta_1..N, quantity zeta_cell over the dimension cell with the
 * cells' positions). Free it with fb_series_layout_destroy. Returns FB_ERR_NOMEM. Used by
 * fb_runner_layout (runner.h). */
FB_API fbStatus fb_run_layout(const fbSim* sim, int cells, int all, fbSeriesLayout** out);

/** The values of a row of that layout for a sample (and, with `cells`, the state's cell
 * elevations): FB_RUN_WRITTEN values (FB_RUN_CHANNELS with `all`), then the cells'. */
FB_API void fb_run_row(const fbSim* sim, const fbSimSample* sample, const fbSimState* state,
                       int cells, int all, double* values);
FB_API const char* fb_run_channel_name(int channel);
FB_API void fb_run_channel_values(const fbSimSample* sample, double values[FB_RUN_CHANNELS]);

/* ---- The one statistics accumulator of a run, a single pontoon's or a bridge's ---------- */

/** Running statistics of one channel (Welford). */
typedef struct fbChannelStats {
    long n;
    double min, max, mean, m2;
} fbChannelStats;

/** `count` empty channels (min +inf, max -inf, the rest 0). */
FB_API void fb_channels_init(fbChannelStats* channels, int count);

/** Adds values[c] to channel c for c = 0..count-1 (fb_channel_add). */
FB_API void fb_channels_add(fbChannelStats* channels, int count, const double* values);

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

/** An empty set. */
FB_API void fb_deck_stats_init(fbDeckStats* deck);

/** Adds a recorded sample's deck loads at time t [s]. */
FB_API void fb_deck_stats_add(fbDeckStats* deck, double t, const fbDeckLoads* loads);

/** Closes the events still open at the last sample. */
FB_API void fb_deck_stats_finish(fbDeckStats* deck);

/** Statistics of a single pontoon's run: its channels and its deck (the accumulator above, as
 * each pontoon of a bridge has it, fbBridgeRunStats), the upcrossings per cell, the solver's
 * counters and the shallow-water model's water balance. */
typedef struct fbRunStats {
    fbChannelStats ch[FB_RUN_CHANNELS];
    fbDeckStats deck;            /* the deck's events and extremes */
    long unconverged, cut_steps; /* from the state, at the end */
    int has_flow;                /* 1 with the shallow-water deck model: its water balance [kg] */
    double flow_water, flow_in, flow_out; /* on deck at the end, total inflow and outflow */
    const fbSim* sim; /* the model run (not owned; set by fb_run_model): summary.json's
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

/** An empty set of statistics. */
FB_API void fb_run_stats_init(fbRunStats* stats);

/** Adds a recorded sample (its channels, fb_run_channel_values, and its deck). */
FB_API void fb_run_stats_add(fbRunStats* stats, const fbSimSample* sample);

/** Makes `stats` (initialised) count the upcrossings of s0 per deck cell of `sim`'s deck (the
 * run and its baseline have the same cells); summary.json then holds "upcrossings". Returns
 * FB_ERR_NOMEM. Free with fb_run_stats_release. */
FB_API fbStatus fb_run_stats_upcrossings(fbRunStats* stats, const fbSim* sim);

/** Frees what fb_run_stats_upcrossings allocated (nothing otherwise) and stops the counting. */
FB_API void fb_run_stats_release(fbRunStats* stats);

/** Closes open events and takes the solver's counters from the final state. */
FB_API void fb_run_stats_finish(fbRunStats* stats, const fbSimState* state);

/** Standard deviation of a channel (0 with fewer than two samples). */
FB_API double fb_channel_std(const fbChannelStats* channel);

/** Adds a value to a channel's running statistics (Welford). */
FB_API void fb_channel_add(fbChannelStats* channel, double value);

/** Called by fb_run_model after every step with the step's sample. `recorded` is 1 when the
 * sample lies on the output grid at t >= 0 (it was then added to the statistics); `step` counts
 * from 0 to `steps`. Return non-zero to stop the run. `user` is the caller's, passed through. */
typedef int (*fbRunSampleFn)(void* user, const fbSimSample* sample, const fbSimState* state,
                             int recorded, long step, long steps);

/** Steps a model from its initial state to the end of the run, feeding the recorded samples to
 * `stats` (initialised by the caller) and every sample to `on_sample` (may be NULL). Closes
 * the statistics with fb_run_stats_finish when the run completes. Returns FB_OK (with *stopped
 * = 1 when `on_sample` stopped it early; `stopped` may be NULL), FB_ERR_NOMEM, or the solver's
 * error (FB_ERR_NUMERIC) with its message in msg. The one time loop of simulate and sweep. */
FB_API fbStatus fb_run_model(const fbSim* sim, fbRunStats* stats, fbRunSampleFn on_sample,
                             void* user, int* stopped, char* msg, size_t msg_size);

/** The model's range of validity for a pontoon's motion, checked by fb_run_check_motion: the
 * deck model and the linear hydrostatics assume small rotations and a pontoon near its
 * waterline. */
#define FB_RUN_ROTATION_MAX 0.5 /* |roll|, |pitch|, |yaw| [rad] */
#define FB_RUN_HEAVE_FACTOR 3.0 /* |heave| in units of draft + freeboard [-] */

/** FB_OK when a sample's motion lies within the range of validity, else FB_ERR_NUMERIC with
 * "t = T s: CHANNEL (name) = V, beyond LIMIT: ...; likely cause" in msg. `prefix` goes before the
 * channel name ("" for one pontoon, "p03_" on a bridge); draft and freeboard [m]. The one check
 * of both time loops (fb_run_model, fb_bridge_run_model). */
FB_API fbStatus fb_run_check_motion(const fbSimSample* sample, double draft, double freeboard,
                                    const char* prefix, char* msg, size_t msg_size);

/** FB_OK when the body floats near its waterline before a run: the static offset in heave that
 * buoyancy minus weight plus `body.load` gives on the heave stiffness (hydrostatics and
 * `body.springs`) lies within half the draft upwards and half the freeboard downwards. Else
 * FB_ERR_INVALID with "body.mass: ..." naming the mass, the displaced mass and the offset.
 * Called by fb_run_create. */
FB_API fbStatus fb_run_check_balance(const fbSim* sim, double draft, double freeboard, char* msg,
                                     size_t msg_size);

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
     * the baseline's likewise. Owned: free with fb_run_summary_release. */
    int upcross_cells, baseline_upcross_cells;
    double upcross_s0, baseline_upcross_s0;
    long *upcross_count, *baseline_upcross_count;
} fbRunSummary;

/** Frees the arrays fb_run_read_summary allocated in `summary` (the struct itself is the
 * caller's). */
FB_API void fb_run_summary_release(fbRunSummary* summary);

/** Writes `,\n<indent>"radiation_memory": {...}` for a model with a radiation memory (nothing
 * otherwise): the model (state-space or convolution), where A_inf came from, the spread of
 * Ogilvie's A_inf per dof, and with state-space the passivity check, the fit's own A_inf
 * (diagonal) and per pair (i, j, 1-based) its model, order, damping poles, error e_ij and the
 * reason of a fallback. */
FB_API void fb_run_write_radiation(FILE* stream, const fbSim* sim, const char* indent);

/** Reads a summary.json written by fb_run_write_summary (`length` bytes of `text`; `name` for
 * messages). Numbers come back exactly (17 digits). Release the result with
 * fb_run_summary_release (whatever `out` held before is overwritten, not freed). Returns
 * FB_ERR_PARSE with "name:line:column: sentence" in msg when the text is not such a summary. */
FB_API fbStatus fb_run_read_summary(const char* text, size_t length, const char* name,
                                    fbRunSummary* out, char* msg, size_t msg_size);

/** Writes summary.json: {"case", "duration", "channels", "exceedance", "deck_submerged",
 * "solver", "upcrossings" (when counted), "baseline"} (baseline may be NULL; its own
 * "upcrossings" inside it when counted). */
FB_API fbStatus fb_run_write_summary(FILE* stream, const fbCaseDef* def, const fbRunStats* stats,
                                     const fbRunStats* baseline);

#ifdef __cplusplus
}
#endif

#endif
