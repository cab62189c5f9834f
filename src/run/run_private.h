/* The single pontoon's run behind the runner (runner.h), private to the library and its tests:
 * preparing a case, the row of its channels, the statistics accumulator's functions, the time
 * loop with a per-sample callback, the model's range of validity, summary.json written and
 * read back (src/run/run.c, src/run/runstats.c). The public part (run.h) keeps the types the
 * callers read: the channels, fbRunStats, fbRunSummary. */
#ifndef FREEBOARD_RUN_PRIVATE_H
#define FREEBOARD_RUN_PRIVATE_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/run.h>

/* Rewrites every file path of a case as an absolute path: `hydro.wamit`,
 * `hydro.coefficients`, `waves.spectrum_file` and each `waves.components[i].spectrum_file`. A
 * relative path is taken relative to `case_path`'s directory (NULL: the current directory), so
 * that the case written back (case.resolved.yml) names the same files from wherever it lies.
 * Returns FB_ERR_INVALID with "KEY: sentence" in msg when a path made absolute does not fit its
 * field. Called by fb_run_create and fb_bridge_run_create. */
fbStatus fb_run_absolute_paths(fbCaseDef* def, const char* case_path, char* msg, size_t msg_size);

/* Prepares a case: reads its files (relative to `case_path`'s directory; NULL: the current
 * directory), resolves its defaults (one build-up for waves and motions, the mass, the
 * excitation), builds the wave field and the models. With `baseline` non-zero a second model
 * without deck loads is built. Returns the status with "key: sentence" in msg. `warnings` (may
 * be NULL) receives the wave field's warnings, one a line. */
fbStatus fb_run_create(const fbCaseDef* def, const char* case_path, int baseline, fbRun** out,
                       char* msg, size_t msg_size, char* warnings, size_t warnings_size);

/* Frees a run. NULL is allowed. */
void fb_run_destroy(fbRun* run);

/* The baseline's model (NULL when not built). */
const fbSim* fb_run_baseline(const fbRun* run);

/* The channels a single pontoon's time series holds (the first FB_RUN_WRITTEN, or with `all`
 * non-zero all FB_RUN_CHANNELS, named as timeseries.csv's columns, with units and long names;
 * with `cells` non-zero also zeta_1..N, quantity zeta_cell over the dimension cell with the
 * cells' positions). Free it with fb_series_layout_destroy. Returns FB_ERR_NOMEM. Used by
 * fb_runner_layout (runner.h). */
fbStatus fb_run_layout(const fbSim* sim, int cells, int all, fbSeriesLayout** out);

/* The values of a row of that layout for a sample (and, with `cells`, the state's cell
 * elevations): FB_RUN_WRITTEN values (FB_RUN_CHANNELS with `all`), then the cells'. */
void fb_run_row(const fbSim* sim, const fbSimSample* sample, const fbSimState* state, int cells,
                int all, double* values);

/* `count` empty channels (min +inf, max -inf, the rest 0). */
void fb_channels_init(fbChannelStats* channels, int count);

/* Adds values[c] to channel c for c = 0..count-1 (fb_channel_add). */
void fb_channels_add(fbChannelStats* channels, int count, const double* values);

/* An empty set. */
void fb_deck_stats_init(fbDeckStats* deck);

/* Adds a recorded sample's deck loads at time t [s]. */
void fb_deck_stats_add(fbDeckStats* deck, double t, const fbDeckLoads* loads);

/* Closes the events still open at the last sample. */
void fb_deck_stats_finish(fbDeckStats* deck);

/* An empty set of statistics. */
void fb_run_stats_init(fbRunStats* stats);

/* Adds a recorded sample (its channels, fb_run_channel_values, and its deck). */
void fb_run_stats_add(fbRunStats* stats, const fbSimSample* sample);

/* Makes `stats` (initialised) count the upcrossings of s0 per deck cell of `sim`'s deck (the
 * run and its baseline have the same cells); summary.json then holds "upcrossings". Returns
 * FB_ERR_NOMEM. Free with fb_run_stats_release. */
fbStatus fb_run_stats_upcrossings(fbRunStats* stats, const fbSim* sim);

/* Frees what fb_run_stats_upcrossings allocated (nothing otherwise) and stops the counting. */
void fb_run_stats_release(fbRunStats* stats);

/* Closes open events and takes the solver's counters from the final state. */
void fb_run_stats_finish(fbRunStats* stats, const fbSimState* state);

/* Adds a value to a channel's running statistics (Welford). */
void fb_channel_add(fbChannelStats* channel, double value);

/* Called by fb_run_model after every step with the step's sample. `recorded` is 1 when the
 * sample lies on the output grid at t >= 0 (it was then added to the statistics); `step` counts
 * from 0 to `steps`. Return non-zero to stop the run. `user` is the caller's, passed through. */
typedef int (*fbRunSampleFn)(void* user, const fbSimSample* sample, const fbSimState* state,
                             int recorded, long step, long steps);

/* Steps a model from its initial state to the end of the run, feeding the recorded samples to
 * `stats` (initialised by the caller) and every sample to `on_sample` (may be NULL). Closes
 * the statistics with fb_run_stats_finish when the run completes. Returns FB_OK (with *stopped
 * = 1 when `on_sample` stopped it early; `stopped` may be NULL), FB_ERR_NOMEM, or the solver's
 * error (FB_ERR_NUMERIC) with its message in msg. The one time loop of simulate and sweep. */
fbStatus fb_run_model(const fbSim* sim, fbRunStats* stats, fbRunSampleFn on_sample, void* user,
                      int* stopped, char* msg, size_t msg_size);

/* The model's range of validity for a pontoon's motion, checked by fb_run_check_motion: the
 * deck model and the linear hydrostatics assume small rotations and a pontoon near its
 * waterline. */
#define FB_RUN_ROTATION_MAX 0.5 /* |roll|, |pitch|, |yaw| [rad] */
#define FB_RUN_HEAVE_FACTOR 3.0 /* |heave| in units of draft + freeboard [-] */

/* FB_OK when a sample's motion lies within the range of validity, else FB_ERR_NUMERIC with
 * "t = T s: CHANNEL (name) = V, beyond LIMIT: ...; likely cause" in msg. `prefix` goes before the
 * channel name ("" for one pontoon, "p03_" on a bridge); draft and freeboard [m]. The one check
 * of both time loops (fb_run_model, fb_bridge_run_model). */
fbStatus fb_run_check_motion(const fbSimSample* sample, double draft, double freeboard,
                             const char* prefix, char* msg, size_t msg_size);

/* FB_OK when the body floats near its waterline before a run: the static offset in heave that
 * buoyancy minus weight plus `body.load` gives on the heave stiffness (hydrostatics and
 * `body.springs`) lies within half the draft upwards and half the freeboard downwards. Else
 * FB_ERR_INVALID with "body.mass: ..." naming the mass, the displaced mass and the offset.
 * Called by fb_run_create. */
fbStatus fb_run_check_balance(const fbSim* sim, double draft, double freeboard, char* msg,
                              size_t msg_size);

/* Frees the arrays fb_run_read_summary allocated in `summary` (the struct itself is the
 * caller's). */
void fb_run_summary_release(fbRunSummary* summary);

/* Writes `,\n<indent>"radiation_memory": {...}` for a model with a radiation memory (nothing
 * otherwise): the model (state-space or convolution), where A_inf came from, the spread of
 * Ogilvie's A_inf per dof, and with state-space the passivity check, the fit's own A_inf
 * (diagonal) and per pair (i, j, 1-based) its model, order, damping poles, error e_ij and the
 * reason of a fallback. */
void fb_run_write_radiation(FILE* stream, const fbSim* sim, const char* indent);

/* Reads a summary.json written by fb_run_write_summary (`length` bytes of `text`; `name` for
 * messages). Numbers come back exactly (17 digits). Release the result with
 * fb_run_summary_release (whatever `out` held before is overwritten, not freed). Returns
 * FB_ERR_PARSE with "name:line:column: sentence" in msg when the text is not such a summary. */
fbStatus fb_run_read_summary(const char* text, size_t length, const char* name, fbRunSummary* out,
                             char* msg, size_t msg_size);

/* Writes summary.json: {"case", "duration", "channels", "exceedance", "deck_submerged",
 * "solver", "upcrossings" (when counted), "baseline"} (baseline may be NULL; its own
 * "upcrossings" inside it when counted). */
fbStatus fb_run_write_summary(FILE* stream, const fbCaseDef* def, const fbRunStats* stats,
                              const fbRunStats* baseline);

#endif
