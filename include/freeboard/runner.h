/* The one runner of a case, for a single pontoon on springs or a bridge of N pontoons on the
 * beam model (io + engine): the case resolved and its models built, one series layout, one
 * time loop with one row callback, one set of statistics, summary.json written and read back.
 * `freeboard simulate`, `freeboard sweep` and the Python package call it without asking which
 * kind of case they hold; the structure's own pieces (run.h for a pontoon, bridge_run.h for a
 * bridge) stay behind it. docs/architecture.md, "One run pipeline for one or many bodies". */
#ifndef FREEBOARD_RUNNER_H
#define FREEBOARD_RUNNER_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/bridge_run.h>
#include <freeboard/case.h>
#include <freeboard/export.h>
#include <freeboard/run.h>
#include <freeboard/series.h>
#include <freeboard/sim.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** What a runner is made from. */
typedef struct fbRunnerDef {
    const fbCaseDef* def;  /* the case (copied; its defaults are resolved in the runner) */
    const char* case_path; /* the case file, for its relative files; NULL: the current dir */
    int baseline;          /* 1: the run without deck loads is wanted too (default 1) */
    int side_by_side;      /* 1: both models held at once, so that the two runs may go in two
                              threads (default 0; a bridge otherwise builds the baseline's model
                              in place of the other when its run starts) */
    int cells;             /* 1: a single pontoon's rows also hold zeta_1..N, the incident
                              elevation at each deck cell (a bridge has none; default 0) */
    int all_channels;      /* 1: a single pontoon's rows also hold Fz_exc and iterations, the
                              channels timeseries.csv leaves out (default 0) */
} fbRunnerDef;

/** The defaults: no case (def must be set), baseline 1, the rest 0. */
FB_API fbRunnerDef fb_runner_def_default(void);

/** A prepared run of a case. */
typedef struct fbRunner fbRunner;

/** Prepares a case, a pontoon (fb_run_create) or a bridge (bridge.pontoons > 0:
 * fb_bridge_run_create). Returns the status with "key: sentence" in msg; `warnings` (may be
 * NULL) receives the wave field's warnings, one a line. */
FB_API fbStatus fb_runner_create(const fbRunnerDef* def, fbRunner** out, char* msg, size_t msg_size,
                                 char* warnings, size_t warnings_size);

/** Frees a runner. NULL is allowed. */
FB_API void fb_runner_destroy(fbRunner* runner);

/** The case with every default resolved (what case.resolved.yml holds). */
FB_API const fbCaseDef* fb_runner_case(const fbRunner* runner);

/** Pontoons (1 for a single pontoon) and girder stations (0 for a single pontoon). */
FB_API int fb_runner_pontoon_count(const fbRunner* runner);
FB_API int fb_runner_station_count(const fbRunner* runner);

/** The structure's own run behind the runner: a single pontoon's (NULL for a bridge) and a
 * bridge's (NULL for a pontoon), for what only one kind has (model notes, stations). */
FB_API const fbRun* fb_runner_pontoon_run(const fbRunner* runner);
FB_API const fbBridgeRun* fb_runner_bridge_run(const fbRunner* runner);

/** The channels of a row as a series layout (timeseries.csv's columns after t, named, with
 * units and long names; a bridge's quantities over the dimensions pontoon and station). Free
 * it with fb_series_layout_destroy. Returns FB_ERR_NOMEM. */
FB_API fbStatus fb_runner_layout(const fbRunner* runner, fbSeriesLayout** out);

/** The values of a row (the layout's channel count). */
FB_API int fb_runner_width(const fbRunner* runner);

/** Running statistics of one run (owned by the caller; opaque). */
typedef struct fbRunnerStats fbRunnerStats;

/** Allocates empty statistics for a runner's case. Returns FB_ERR_NOMEM. */
FB_API fbStatus fb_runner_stats_create(const fbRunner* runner, fbRunnerStats** out);

/** Frees statistics. NULL is allowed. */
FB_API void fb_runner_stats_destroy(fbRunnerStats* stats);

/** The statistics by structure: a single pontoon's (NULL for a bridge) and a bridge's (NULL for
 * a pontoon). */
FB_API const fbRunStats* fb_runner_stats_pontoon(const fbRunnerStats* stats);
FB_API const fbBridgeRunStats* fb_runner_stats_bridge(const fbRunnerStats* stats);

/** Freeboard exceedance events of a run, over every pontoon. */
FB_API int fb_runner_stats_exceedances(const fbRunnerStats* stats);

/** A step as the time loop hands it to the caller. */
typedef struct fbRunnerRow {
    double t;                       /* [s] */
    const double* values;           /* the layout's row on the output grid at t >= 0, else NULL */
    long step, steps;               /* from 0 to steps */
    const fbSimState* sim;          /* a single pontoon's state (NULL on a bridge) */
    const fbBridgeSimState* bridge; /* a bridge's state (NULL for a single pontoon) */
} fbRunnerRow;

/** Called by fb_runner_model after every step. Return non-zero to stop the run. */
typedef int (*fbRunnerRowFn)(void* user, const fbRunnerRow* row);

/** Runs the model with deck loads (`baseline` 0) or without them (1) from its initial state to
 * the end, feeding `stats` (from fb_runner_stats_create, empty) and `on_row` (may be NULL);
 * the statistics are closed when the run completes. With def.side_by_side the two runs may go
 * at once in two threads, each with its own statistics. Returns FB_OK (*stopped = 1 when
 * on_row stopped it; `stopped` may be NULL), FB_ERR_NOMEM, a model's error, or the solver's
 * FB_ERR_NUMERIC with its message (the time named). */
FB_API fbStatus fb_runner_model(fbRunner* runner, int baseline, fbRunnerStats* stats,
                                fbRunnerRowFn on_row, void* user, int* stopped, char* msg,
                                size_t msg_size);

/** The deck cells of the shallow-water deck model (NULL without it, and on a bridge), and the
 * water depth on them in a row's state [m] (fb_runner_flow_cells(runner)->count values).
 * fb_runner_flow_depth returns 0 without a flow model. */
FB_API const fbCells* fb_runner_flow_cells(const fbRunner* runner);
FB_API int fb_runner_flow_depth(const fbRunner* runner, const fbRunnerRow* row, double* h);

/** The same for pontoon p (0-based; a single pontoon is pontoon 0) of either kind of case: the
 * grid of its shallow-water deck (model.deck or its bridge.deck_models entry: swe; NULL with the
 * cell model), and the depth on it in a row of the run with deck loads [m]
 * (fb_runner_deck_flow_cells(runner, p)->count values; returns 0 with the cell model). */
FB_API const fbCells* fb_runner_deck_flow_cells(const fbRunner* runner, int p);
FB_API int fb_runner_deck_flow_depth(const fbRunner* runner, const fbRunnerRow* row, int p,
                                     double* h);

/** Writes summary.json for a run and its baseline (`baseline` may be NULL): the keys of
 * docs/cli.md for a pontoon ({"case", "duration", "channels", "exceedance", ...}) or a bridge
 * ({"case", "duration", "pontoons", "girder", ...}), numbers with 17 significant digits. */
FB_API fbStatus fb_runner_summary_write(FILE* stream, const fbRunner* runner,
                                        const fbRunnerStats* stats, const fbRunnerStats* baseline);

/** A summary.json read back, of either kind (numbers exact; arrays owned). */
typedef struct fbRunnerSummary {
    char name[FB_CASE_NAME_MAX]; /* "case" */
    double duration;             /* recorded time [s] */
    int pontoon_count;           /* 1 for a single pontoon */
    int station_count;           /* 0 for a single pontoon */
    long unconverged_steps;
    int has_baseline;                          /* 1 when "baseline" was present */
    fbRunSummary* pontoon;                     /* a single pontoon's summary, else NULL */
    fbBridgeSummaryPontoon* pontoons;          /* a bridge's: pontoon_count, else NULL */
    fbBridgeSummaryStation* stations;          /* station_count, else NULL */
    fbBridgeSummaryPontoon* baseline_pontoons; /* with has_baseline, else NULL */
    fbBridgeSummaryStation* baseline_stations;
} fbRunnerSummary;

/** Reads a summary.json written by fb_runner_summary_write (`length` bytes of `text`; `name`
 * for messages), a pontoon's or a bridge's as the text is. Returns FB_ERR_PARSE with
 * "name:line:column: sentence" in msg when it is not such a summary, FB_ERR_NOMEM. Free the
 * summary with fb_runner_summary_destroy (also NULL). */
FB_API fbStatus fb_runner_summary_read(const char* text, size_t length, const char* name,
                                       fbRunnerSummary** out, char* msg, size_t msg_size);
FB_API void fb_runner_summary_destroy(fbRunnerSummary* summary);

#ifdef __cplusplus
}
#endif

#endif
