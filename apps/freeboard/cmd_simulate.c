/* freeboard simulate: the time-domain simulation of one pontoon with water on deck, and the same
 * run without the deck loads (the baseline), side by side. */
#define _GNU_SOURCE /* open_memstream, gmtime_r */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <pthread.h>
#include <stdatomic.h>
#include <time.h>

#include "cli.h"
#include "plot.h"
#include "runout.h"
#include "simulate_report.h"

static const CliOption simulate_options[] = {
    {"case", "FILE", "the case file (alias of the first argument)"},
    {"out", "DIR", "output directory (default results/<case name>/)"},
    {"duration", "S", "recorded time [s] (overrides simulation.duration)"},
    {"dt", "S", "time step [s] (overrides simulation.dt)"},
    {"output-interval", "S",
     "output interval [s], a whole multiple of dt (overrides "
     "simulation.output_interval)"},
    {"seed", "N", "wave seed (overrides waves.seed)"},
    {"no-baseline", NULL, "skip the run without water-on-deck loads"},
    {"cells", NULL, "also write zeta_1..zeta_N, the incident elevation at each cell"},
    {"format", "nc|csv|both", "time-series file: timeseries.nc (default), timeseries.csv or both"},
    {"channels", "LIST",
     "write only these channels (comma-separated names with * and ?, e.g. "
     "'eta*,H_max' or 'p0*_H_max,s12_*'); statistics cover every channel"},
    {"deflate", "0..9",
     "zlib level of timeseries.nc (default 1, with the shuffle filter; 0: none)"},
    {"threads", "N",
     "threads (default: the CPUs this process may use); the run and its baseline "
     "go side by side with 2 or more; results are the same for any N"},
};

/* Set by SIGINT / SIGTERM (and by a failed run, to stop the other): the runs stop at the next
 * step and nothing complete is written. */
static atomic_int interrupted = 0;

static void on_signal(int sig) {
    (void)sig;
    atomic_store(&interrupted, 1);
}

static void draw_progress(const char* label, double fraction) {
    int width = 40, filled = (int)(fraction * width + 0.5);
    fprintf(stderr, "\r  %-18s [", label);
    for (int i = 0; i < width; ++i) {
        fputc(i < filled ? '#' : ' ', stderr);
    }
    fprintf(stderr, "] %3.0f %%", 100.0 * fraction);
    fflush(stderr);
}

int cli_simulate_options(const CliArgs* args, SimulateOptions* o) {
    memset(o, 0, sizeof *o);
    o->formats = SERIES_OUT_NC;
    o->deflate = 1;
    o->threads = runout_cpus();
    o->channels = cli_value(args, "channels");
    const char* format = cli_value(args, "format");
    if (format) {
        if (strcmp(format, "nc") == 0) {
            o->formats = SERIES_OUT_NC;
        } else if (strcmp(format, "csv") == 0) {
            o->formats = SERIES_OUT_CSV;
        } else if (strcmp(format, "both") == 0) {
            o->formats = SERIES_OUT_NC | SERIES_OUT_CSV;
        } else {
            cli_error(args, "--format must be nc, csv or both, got '%s'", format);
            return CLI_EXIT_USAGE;
        }
    }
    double v;
    if (cli_value(args, "deflate")) {
        if (cli_number(args, "deflate", &v) != CLI_EXIT_OK || v < 0 || v > 9 || v != floor(v)) {
            cli_error(args, "--deflate must be a whole number 0..9");
            return CLI_EXIT_USAGE;
        }
        o->deflate = (int)v;
    }
    if (cli_value(args, "threads")) {
        if (cli_number(args, "threads", &v) != CLI_EXIT_OK || v < 1 || v > 1024 || v != floor(v)) {
            cli_error(args, "--threads must be a whole number 1..1024");
            return CLI_EXIT_USAGE;
        }
        o->threads = (int)v;
    }
    o->progress = isatty(STDERR_FILENO);
    o->baseline = !cli_flag(args, "no-baseline");
    return CLI_EXIT_OK;
}

void cli_simulate_attributes(const CliArgs* args, const fbCaseDef* def, const char* case_path,
                             char* case_text, fbSeriesWriterDef* attrs, char* title,
                             size_t title_size, char* history, size_t history_size) {
    (void)args;
    *attrs = fb_series_writer_def_default();
    size_t n = (size_t)snprintf(title, title_size, "freeboard simulate: case '%s'", def->name);
    /* A bridge's shallow-water pontoons (bridge.deck_models, model.deck), named in the title. */
    int swe = 0;
    for (int p = 0; p < def->bridge.bridge.pontoon_count && n < title_size; ++p) {
        if (fb_bridge_pontoon_deck_model(&def->bridge, &def->model, p).flow == FB_DECK_SWE) {
            n += (size_t)snprintf(title + n, title_size - n, "%s%d",
                                  swe++ ? ", " : " (shallow-water decks on pontoons ", p + 1);
        }
    }
    if (swe && n < title_size) {
        snprintf(title + n, title_size - n, "; cells on the others)");
    }
    time_t now = time(NULL);
    struct tm tm;
    char date[64];
    gmtime_r(&now, &tm);
    strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    snprintf(history, history_size, "%s freeboard simulate %s", date,
             case_path ? case_path : "(the embedded default case)");
    attrs->title = title;
    attrs->history = history;
    attrs->source = "freeboard " FB_VERSION_STRING;
    attrs->case_text = case_text;
}

/* The resolved case as text (for case.resolved.yml and the NetCDF attribute). */
char* cli_case_text(const fbCaseDef* def) {
    char* text = NULL;
    size_t size = 0;
    FILE* f = open_memstream(&text, &size);
    if (!f) {
        return NULL;
    }
    fbStatus st = fb_case_write(f, def, 0);
    if (fclose(f) != 0 || st != FB_OK) {
        free(text);
        return NULL;
    }
    return text;
}

/* What the time loop of the run with deck loads feeds: the series, the event windows (keyed by
 * the layout's H_max channels, and by its clearance_min channel or else its eta3 channels), the
 * shallow-water depth field at the largest event, the progress bar. */
typedef struct MainLoop {
    const fbRunner* runner;
    SeriesOut* series;
    SimulateEvents* events;
    int *wet_cols, wet_count; /* the H_max channels */
    int *dry_cols, dry_count; /* clearance_min (keyed by -value) or eta3 (by |value|) */
    int dry_clearance;
    int progress;
    const char* label;
    long next_bar;
} MainLoop;

/* The channels of a quantity in a layout (into cols, at most `max`). */
static int quantity_columns(const fbSeriesLayout* layout, const char* quantity, int* cols) {
    int n = 0;
    for (int c = 0; c < fb_series_layout_count(layout); ++c) {
        if (strcmp(fb_series_layout_channel(layout, c)->quantity, quantity) == 0) {
            cols[n++] = c;
        }
    }
    return n;
}

static int main_row(void* user, const fbRunnerRow* row) {
    MainLoop* ml = user;
    if (atomic_load(&interrupted)) {
        return 1;
    }
    if (ml->progress && row->step >= ml->next_bar) {
        draw_progress(ml->label, (double)row->step / row->steps);
        ml->next_bar = row->step + row->steps / 200 + 1;
    }
    if (!row->values) {
        return 0;
    }
    const double* v = row->values;
    if (series_out_write(ml->series, row->t, v) != 0) {
        return 1;
    }

    /* The keys of the event windows. */
    double H = -INFINITY, dry = ml->dry_clearance ? -INFINITY : 0.0;
    for (int i = 0; i < ml->wet_count; ++i) {
        if (v[ml->wet_cols[i]] > 0.0 && v[ml->wet_cols[i]] > H) {
            H = v[ml->wet_cols[i]];
        }
    }
    for (int i = 0; i < ml->dry_count; ++i) {
        double x = v[ml->dry_cols[i]];
        dry = fmax(dry, ml->dry_clearance ? -x : fabs(x));
    }
    SimulateEvents* ev = ml->events;
    row_window_add(&ev->wet, row->t, v, H);
    row_window_add(&ev->dry, row->t, v, dry);
    for (int p = 0; ev->depth && p < ev->pontoons; ++p) {
        DeckDepth* d = ev->depth + p;
        if (d->h && v[d->fz_col] < d->Fz) {
            d->Fz = v[d->fz_col];
            d->t = row->t;
            fb_runner_deck_flow_depth(ml->runner, row, p, d->h);
        }
    }
    return 0;
}

static int stop_row(void* user, const fbRunnerRow* row) {
    (void)user;
    (void)row;
    return atomic_load(&interrupted);
}

/* The baseline's run, in a thread of its own or in turn. */
typedef struct BaselineJob {
    fbRunner* runner;
    fbRunnerStats* stats;
    fbStatus status;
    int stopped;
    char msg[512];
} BaselineJob;

static void* baseline_thread(void* user) {
    BaselineJob* j = user;
    j->status =
        fb_runner_model(j->runner, 1, j->stats, stop_row, NULL, &j->stopped, j->msg, sizeof j->msg);
    if (j->status != FB_OK) {
        atomic_store(&interrupted, 1); /* stop the other run too */
    }
    return NULL;
}

/* Runs the model (feeding `ml`) and, with `with_baseline`, the baseline, side by side with two
 * threads. Returns CLI_EXIT_OK, 130 when interrupted, or an error (printed). */
static int run_models(const CliArgs* args, fbRunner* runner, fbRunnerStats* with, MainLoop* ml,
                      int with_baseline, fbRunnerStats* without, int threads) {
    char msg[512];
    BaselineJob job = {runner, without, FB_OK, 0, ""};
    pthread_t thread;
    int side =
        with_baseline && threads >= 2 && pthread_create(&thread, NULL, baseline_thread, &job) == 0;
    int stopped = 0;
    fbStatus st = fb_runner_model(runner, 0, with, main_row, ml, &stopped, msg, sizeof msg);
    if (st != FB_OK) {
        atomic_store(&interrupted, 1);
    }
    if (side) {
        pthread_join(thread, NULL);
    } else if (with_baseline && st == FB_OK && !stopped) {
        baseline_thread(&job);
    }
    if (ml->progress) {
        fputc('\n', stderr);
    }
    if (ml->series->error[0] != '\0') {
        cli_error(args, "%s", ml->series->error);
        return CLI_EXIT_ERROR;
    }
    if (st != FB_OK || job.status != FB_OK) {
        /* A pontoon's message names the run; a bridge's names the pontoon and time. */
        if (fb_runner_bridge_run(runner)) {
            cli_error(args, "%s", st != FB_OK ? msg : job.msg);
        } else {
            cli_error(args, "%s (%s)", st != FB_OK ? msg : job.msg,
                      st != FB_OK ? "with deck loads" : "baseline");
        }
        return CLI_EXIT_ERROR;
    }
    if (stopped || job.stopped) {
        cli_error(args, "interrupted; nothing was written");
        return 130;
    }
    return CLI_EXIT_OK;
}

/* The loop's event keys and buffers for a layout. Returns 0, or -1 out of memory. */
static int main_loop_init(MainLoop* ml, const fbRunner* runner, const fbSeriesLayout* layout,
                          SeriesOut* series, SimulateEvents* ev, int progress) {
    int width = fb_series_layout_count(layout);
    double interval = fb_runner_case(runner)->sim.output_interval;
    memset(ml, 0, sizeof *ml);
    ml->runner = runner;
    ml->series = series;
    ml->events = ev;
    ml->progress = progress;
    ml->label = fb_runner_bridge_run(runner) ? "bridge" : "with deck loads";
    ml->wet_cols = malloc((size_t)width * sizeof *ml->wet_cols);
    ml->dry_cols = malloc((size_t)width * sizeof *ml->dry_cols);
    if (!ml->wet_cols || !ml->dry_cols || row_window_init(&ev->wet, width, interval, 30.0) != 0 ||
        row_window_init(&ev->dry, width, interval, 30.0) != 0) {
        return -1;
    }
    ml->wet_count = quantity_columns(layout, "H_max", ml->wet_cols);
    ml->dry_count = quantity_columns(layout, "clearance_min", ml->dry_cols);
    ml->dry_clearance = ml->dry_count > 0;
    if (!ml->dry_clearance) {
        ml->dry_count = quantity_columns(layout, "eta3", ml->dry_cols);
    }
    /* Each shallow-water deck's depth field, at its pontoon's Fz_deck channel (in pontoon
     * order). */
    const int np = fb_runner_pontoon_count(runner);
    int* fz_cols = malloc((size_t)width * sizeof *fz_cols);
    ev->pontoons = np;
    ev->depth = calloc((size_t)np, sizeof *ev->depth);
    if (!fz_cols || !ev->depth) {
        free(fz_cols);
        return -1;
    }
    int fz_count = quantity_columns(layout, "Fz_deck", fz_cols);
    for (int p = 0; p < np && p < fz_count; ++p) {
        const fbCells* flow = fb_runner_deck_flow_cells(runner, p);
        ev->depth[p].fz_col = fz_cols[p];
        if (flow) {
            DeckDepth* d = ev->depth + p;
            const size_t n = (size_t)flow->count;
            d->h = calloc(n, sizeof *d->h);
            d->x = malloc(n * sizeof *d->x);
            d->y = malloc(n * sizeof *d->y);
            if (!d->h || !d->x || !d->y) {
                free(fz_cols);
                return -1;
            }
            memcpy(d->x, flow->x, n * sizeof *d->x);
            memcpy(d->y, flow->y, n * sizeof *d->y);
            d->count = flow->count;
        }
    }
    free(fz_cols);
    return 0;
}

/* Applies --duration, --dt, --output-interval and --seed to a case; `case_path` (may be NULL)
 * for where a key the options do not set comes from. */
static int apply_overrides(const CliArgs* args, fbCaseDef* def, const char* case_path) {
    double value;
    if (cli_value(args, "duration")) {
        if (cli_positive(args, "duration", &value) != CLI_EXIT_OK) {
            return CLI_EXIT_USAGE;
        }
        def->sim.duration = value;
    }
    if (cli_value(args, "dt")) {
        if (cli_positive(args, "dt", &value) != CLI_EXIT_OK) {
            return CLI_EXIT_USAGE;
        }
        def->sim.dt = value;
        if (def->sim.output_interval < value) {
            def->sim.output_interval = value;
        }
    }
    if (cli_value(args, "output-interval")) {
        if (cli_positive(args, "output-interval", &value) != CLI_EXIT_OK) {
            return CLI_EXIT_USAGE;
        }
        def->sim.output_interval = value;
    }
    int rc = cli_check_output_interval(args, def, case_path);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    if (cli_value(args, "seed")) {
        if (cli_number(args, "seed", &value) != CLI_EXIT_OK || value < 0 || value != floor(value) ||
            value > 2147483647.0) {
            cli_error(args, "--seed must be a whole number >= 0");
            return CLI_EXIT_USAGE;
        }
        def->waves.seed = (int)value;
    }
    return CLI_EXIT_OK;
}

/* The run's result set: the resolved case, the series, the summary, the figures, log.txt,
 * then the set in place. Returns the exit code (errors printed). */
static int write_run(const CliArgs* args, fbRunner* runner, const char* case_path, const char* dir,
                     const SimulateOptions* opt, RunLog* log) {
    char msg[1024];
    const fbCaseDef* resolved = fb_runner_case(runner);
    ResultSet rs;
    SeriesOut series;
    SimulateEvents ev;
    MainLoop ml;
    fbSeriesLayout* layout = NULL;
    fbRunnerStats *with = NULL, *without = NULL;
    memset(&series, 0, sizeof series);
    memset(&ev, 0, sizeof ev);
    memset(&ml, 0, sizeof ml);
    char* case_text = cli_case_text(resolved);
    char title[640], history[1400];
    fbSeriesWriterDef attrs;
    cli_simulate_attributes(args, resolved, case_path, case_text, &attrs, title, sizeof title,
                            history, sizeof history);
    if (result_set_open(&rs, dir, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        free(case_text);
        return CLI_EXIT_ERROR;
    }

    /* The first files: the resolved case, the time series' headers. */
    int rc = CLI_EXIT_ERROR;
    if (!case_text || fb_runner_layout(runner, &layout) != FB_OK ||
        fb_runner_stats_create(runner, &with) != FB_OK ||
        fb_runner_stats_create(runner, &without) != FB_OK) {
        cli_error(args, "out of memory");
        goto done;
    }
    if (result_set_write_text(&rs, "case.resolved.yml", case_text, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    int so = series_out_open(&series, &rs, layout, opt->formats, opt->channels, opt->deflate,
                             &attrs, msg, sizeof msg);
    if (so != 0) {
        cli_error(args, "%s%s", so == 2 ? "--channels: " : "", msg);
        rc = so == 2 ? CLI_EXIT_USAGE : CLI_EXIT_ERROR;
        goto done;
    }
    if (main_loop_init(&ml, runner, layout, &series, &ev, opt->progress) != 0) {
        cli_error(args, "out of memory");
        goto done;
    }
    run_log_phase(log, "set-up");

    /* The runs, side by side when two threads may run. */
    rc = run_models(args, runner, with, &ml, opt->baseline, without, opt->threads);
    if (rc != CLI_EXIT_OK) {
        goto done;
    }
    run_log_phase(log, "solve");

    /* The series closed, the summary. */
    rc = CLI_EXIT_ERROR;
    if (series_out_close(&series, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    char path[1200];
    FILE* sf =
        runout_create(result_set_path(&rs, "summary.json", path, sizeof path), msg, sizeof msg);
    if (sf) {
        fb_runner_summary_write(sf, runner, with, opt->baseline ? without : NULL);
    }
    if (!sf || runout_close(sf, path, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    run_log_phase(log, "output");

    /* The figures, in the new set. */
    int drawn = 0, along = 0;
    if (simulate_figures(&rs, runner, with, opt->baseline ? without : NULL, &ev, layout, &drawn,
                         &along, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    if (atomic_load(&interrupted)) {
        cli_error(args, "interrupted while drawing the figures; nothing was written");
        rc = 130;
        goto done;
    }
    run_log_phase(log, "figures");

    /* log.txt, then the set in place. */
    if (run_log_write(log, &rs, "freeboard simulate", msg, sizeof msg) != 0 ||
        result_set_commit(&rs, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    rc = CLI_EXIT_OK;
    simulate_print(runner, with, opt->baseline ? without : NULL, &ev, dir, opt->formats, drawn,
                   along);

done:
    if (rc != CLI_EXIT_OK) {
        series_out_close(&series, msg, sizeof msg);
        result_set_abort(&rs);
    }
    row_window_free(&ev.wet);
    row_window_free(&ev.dry);
    for (int p = 0; ev.depth && p < ev.pontoons; ++p) {
        free(ev.depth[p].h);
        free(ev.depth[p].x);
        free(ev.depth[p].y);
    }
    free(ev.depth);
    free(ml.wet_cols);
    free(ml.dry_cols);
    free(case_text);
    fb_series_layout_destroy(layout);
    fb_runner_stats_destroy(with);
    fb_runner_stats_destroy(without);
    return rc;
}

static int run_simulate(const CliArgs* args) {
    char msg[1024], warnings[1024];
    RunLog log;
    run_log_begin(&log);
    fbCaseDef def;
    const char* case_path;
    SimulateOptions opt;
    int rc = cli_load_case(args, &def, &case_path);
    if (rc == CLI_EXIT_OK) {
        rc = apply_overrides(args, &def, case_path);
    }
    if (rc == CLI_EXIT_OK) {
        rc = cli_simulate_options(args, &opt);
    }
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    char dir[1024];
    const char* out = cli_value(args, "out");
    snprintf(dir, sizeof dir, "%s", out ? out : "");
    if (!out) {
        snprintf(dir, sizeof dir, "results/%s", def.name);
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    /* The prepared run, a pontoon or a bridge: files read, defaults resolved, models built
     * (the state-space fits in the run's threads: the same fits for any number). */
    def.body.state_space.threads = opt.threads < 8 ? opt.threads : 8;
    fbRunnerDef rd = fb_runner_def_default();
    rd.def = &def;
    rd.case_path = case_path;
    rd.baseline = opt.baseline;
    rd.side_by_side = opt.threads >= 2;
    rd.cells = cli_flag(args, "cells");
    fbRunner* runner = NULL;
    if (fb_runner_create(&rd, &runner, msg, sizeof msg, warnings, sizeof warnings) != FB_OK) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }
    if (warnings[0] != '\0') {
        fprintf(stderr, "freeboard simulate: warning: %s", warnings);
    }
    rc = write_run(args, runner, case_path, dir, &opt, &log);
    fb_runner_destroy(runner);
    return rc;
}

const CliCommand cli_cmd_simulate = {
    "simulate",
    "time-domain simulation of the pontoon with water on deck, and without (baseline)",
    "freeboard simulate [CASE.yml] [--out DIR] [--duration S] [--dt S] [--output-interval S] "
    "[--seed N] [--no-baseline] [--cells] [--format nc|csv|both] [--channels LIST] "
    "[--deflate 0..9] [--threads N]",
    "Writes into DIR (default results/<case name>/) as one set (written beside DIR and swapped\n"
    "in whole, so that an interrupted run leaves the old set): case.resolved.yml (every default\n"
    "filled in; running it repeats the run), timeseries.nc (NetCDF-4; or timeseries.csv with\n"
    "--format csv, 17 significant digits: t, zeta, eta1..eta6, accelerations, deck quantities and\n"
    "loads at the output interval; with --cells also the elevation at each cell), summary.json\n"
    "(statistics of every channel, exceedance and deck-submergence events, and the baseline's\n"
    "statistics), window.csv (the rows around the largest event) with its figure window.svg and\n"
    "window.png, and log.txt (the phases' wall times). Without a case: the embedded default\n"
    "(Bjornafjorden pontoon, 100-year JONSWAP Hs 2.1 m Tp 5.2 s, alpha 1.2, nu 1.8, 3 h).\n"
    "A bridge case (bridge.pontoons > 0): channels pNN_* per pontoon and sNN_* per girder\n"
    "station (bridge.force_stations; in timeseries.nc quantities over the dimensions pontoon and\n"
    "station), the summary per pontoon and station, and the bars along the bridge\n"
    "(bridge_pontoons, bridge_girder).",
    simulate_options,
    (int)(sizeof simulate_options / sizeof simulate_options[0]),
    run_simulate,
};
