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

int cli_simulate_interrupted(void) {
    return atomic_load(&interrupted);
}

void cli_simulate_stop(void) {
    atomic_store(&interrupted, 1);
}

void cli_simulate_attributes(const CliArgs* args, const fbCaseDef* def, const char* case_path,
                             char* case_text, fbSeriesWriterDef* attrs, char* title,
                             size_t title_size, char* history, size_t history_size) {
    (void)args;
    *attrs = fb_series_writer_def_default();
    snprintf(title, title_size, "freeboard simulate: case '%s'", def->name);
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

/* What the main run's time loop feeds: the series, the event windows, the progress bar, the
 * shallow-water depth field at the largest event. */
typedef struct MainLoop {
    const fbSim* sim;
    SeriesOut* series;
    RowWindow* window_H;     /* around the largest H */
    RowWindow* window_clear; /* around the lowest deck clearance */
    double* row;
    int cells, progress;
    const char* label;
    long next_bar;
    double write_time; /* [s] in the writers */
    double* depth;     /* the depth field at the largest event, or NULL */
    double depth_Fz, depth_t;
} MainLoop;

static int main_sample(void* user, const fbSimSample* s, const fbSimState* st, int recorded, long k,
                       long steps) {
    MainLoop* ml = user;
    if (atomic_load(&interrupted)) {
        return 1;
    }
    if (!recorded) {
        return 0;
    }
    fb_run_row(ml->sim, s, st, ml->cells, ml->row);
    double t0 = runout_now();
    if (series_out_write(ml->series, s->t, ml->row) != 0) {
        return 1;
    }
    ml->write_time += runout_now() - t0;
    row_window_add(ml->window_H, s->t, ml->row, s->deck.H_max > 0.0 ? s->deck.H_max : -INFINITY);
    row_window_add(ml->window_clear, s->t, ml->row, -s->deck.clearance_min);
    if (ml->depth && s->deck.Fz < ml->depth_Fz) {
        ml->depth_Fz = s->deck.Fz;
        ml->depth_t = s->t;
        fb_sim_flow_depth(ml->sim, st, ml->depth);
    }
    if (ml->progress && k >= ml->next_bar) {
        draw_progress(ml->label, (double)k / steps);
        ml->next_bar = k + steps / 200 + 1;
    }
    return 0;
}

static int stop_sample(void* user, const fbSimSample* s, const fbSimState* st, int recorded, long k,
                       long steps) {
    (void)user;
    (void)s;
    (void)st;
    (void)recorded;
    (void)k;
    (void)steps;
    return atomic_load(&interrupted);
}

/* The baseline's run, in a thread of its own or in turn. */
typedef struct BaselineJob {
    const fbSim* sim;
    fbRunStats* stats;
    fbStatus status;
    int stopped;
    char msg[512];
} BaselineJob;

static void* baseline_thread(void* user) {
    BaselineJob* j = user;
    j->status =
        fb_run_model(j->sim, j->stats, stop_sample, NULL, &j->stopped, j->msg, sizeof j->msg);
    if (j->status != FB_OK) {
        atomic_store(&interrupted, 1); /* stop the other run too */
    }
    return NULL;
}

/* Runs the model (feeding `ml`) and the baseline (may be NULL), side by side with two threads.
 * Returns CLI_EXIT_OK, 130 when interrupted, or an error (printed). */
static int run_models(const CliArgs* args, const fbSim* sim, fbRunStats* r, MainLoop* ml,
                      const fbSim* baseline, fbRunStats* rb, int threads) {
    char msg[512];
    BaselineJob job = {baseline, rb, FB_OK, 0, ""};
    pthread_t thread;
    int side =
        baseline && threads >= 2 && pthread_create(&thread, NULL, baseline_thread, &job) == 0;
    int stopped = 0;
    fbStatus st = fb_run_model(sim, r, main_sample, ml, &stopped, msg, sizeof msg);
    if (st != FB_OK) {
        atomic_store(&interrupted, 1);
    }
    if (side) {
        pthread_join(thread, NULL);
    } else if (baseline && st == FB_OK && !stopped) {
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
        cli_error(args, "%s (%s)", st != FB_OK ? msg : job.msg,
                  st != FB_OK ? "with deck loads" : "baseline");
        return CLI_EXIT_ERROR;
    }
    if (stopped || job.stopped) {
        cli_error(args, "interrupted; nothing was written");
        return 130;
    }
    return CLI_EXIT_OK;
}

/* Prints the side-by-side table of the run with and without deck loads. */
static void print_table(const fbCaseDef* def, const fbRunStats* r, const fbRunStats* base) {
    printf("\nfreeboard simulate: case '%s', %.0f s recorded\n\n", def->name, def->sim.duration);
    printf("  %-14s %14s %14s", "channel", "max |x|", "std");
    if (base) {
        printf(" %14s %14s", "baseline max", "baseline std");
    }
    printf("\n");
    static const int rows[] = {0, 3, 4, 5, 7, 11, 14, 15};
    static const char* const units[] = {"m", "m", "rad", "rad", "m/s^2", "m", "N", "N m"};
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        int c = rows[i];
        const fbChannelStats* s = &r->ch[c];
        printf("  %-8s %-5s %14.5g %14.5g", fb_run_channel_name(c), units[i],
               fmax(fabs(s->min), fabs(s->max)), fb_channel_std(s));
        if (base) {
            const fbChannelStats* b = &base->ch[c];
            printf(" %14.5g %14.5g", fmax(fabs(b->min), fabs(b->max)), fb_channel_std(b));
        }
        printf("\n");
    }
    printf("\n  freeboard exceedance: %d events, %.2f s in all", r->exceedance.count,
           r->exceedance.duration);
    if (r->exceedance.count) {
        printf(", largest H %.3f m at t = %.2f s, largest Fz %.4g kN at t = %.2f s", r->H_max,
               r->H_max_t, r->Fz_min / 1e3, r->Fz_min_t);
    }
    printf("\n  deck below still water: %d events, lowest clearance %.3f m at t = %.2f s\n",
           r->submerged.count, r->clearance_min, r->clearance_min_t);
    if (r->unconverged > 0) {
        printf("  warning: %ld steps did not converge within simulation.max_iterations\n",
               r->unconverged);
    }
}

/* Prints what the models chose: the CFD rule and the radiation memory. */
static void print_model_notes(const fbSim* sim) {
    fbCfdChoice cfd = fb_sim_cfd_choice(sim);
    if (cfd.used) {
        printf("  long axis (%s): KC %.3g at Tp %.3g s -> added mass %.4g t, damping %.4g kN s/m "
               "(%s at T %.3g s%s)\n",
               cfd.from_file ? "coefficients file" : "viscous cfd", cfd.kc, cfd.period,
               cfd.added_mass / 1e3, cfd.damping / 1e3,
               cfd.from_file ? "entry" : "CFD report Table 20", cfd.table_period,
               cfd.clamped ? ", KC clamped to the cases" : "");
    }
    fbMemoryReport mem;
    if (fb_sim_memory(sim, &mem)) {
        /* With A_inf in the table, how far Ogilvie's estimate is from it; without, how much
         * that estimate spreads over the frequencies (the one A_inf the memory uses), how well
         * A(w) is rebuilt from it, and how far the state-space fit's own estimate is. */
        double spread = 0.0, rebuild = 0.0, own = -1.0;
        for (int i = 0; i < 6; ++i) {
            spread = fmax(spread, mem.ogilvie_spread[i]);
            rebuild = fmax(rebuild, mem.ogilvie_rebuild[i]);
        }
        const fbRadiationFit* fit = fb_sim_radiation_fit(sim);
        for (int i = 0; fit && i < 6; ++i) {
            double a = fit->A_inf[7 * i];
            if (fabs(a) > 0.0 && fit->A_inf_fit[7 * i] != a) {
                own = fmax(own, fabs(fit->A_inf_fit[7 * i] - a) / fabs(a));
            }
        }
        printf("  radiation memory: K(t) to %.4g s from B(w) up to %.4g rad/s; A_inf from %s",
               mem.t_max, mem.w_max, mem.a_inf_from_table ? "the table" : "the Ogilvie relation");
        if (mem.a_inf_from_table && mem.ogilvie_error >= 0) {
            printf(", Ogilvie check %.2g %%", 100.0 * mem.ogilvie_error);
        } else {
            printf(" (no A_inf rows in the table): its spread over the frequencies up to %.2g %%",
                   100.0 * spread);
        }
        printf(", A(w) rebuilt from it within %.2g %%", 100.0 * rebuild);
        if (own >= 0.0) {
            printf(", the state-space fit's own A_inf within %.2g %% of it", 100.0 * own);
        }
        printf("\n");
    }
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

/* deck_depth.csv and its figure: the depth over the deck at the largest event (shallow-water
 * model). Returns 0, or -1 with the reason in msg when the file cannot be written whole. */
static int write_deck_depth(const ResultSet* rs, const fbSim* sim, const MainLoop* ml, char* msg,
                            size_t msg_size) {
    const fbCells* flow = fb_sim_flow_cells(sim);
    char path[1200];
    FILE* f =
        runout_create(result_set_path(rs, "deck_depth.csv", path, sizeof path), msg, msg_size);
    if (!f) {
        return -1;
    }
    fprintf(f, "t,x,y,h\n");
    for (int i = 0; i < flow->count; ++i) {
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", ml->depth_t, flow->x[i], flow->y[i], ml->depth[i]);
    }
    if (runout_close(f, path, msg, msg_size) != 0) {
        return -1;
    }
    char title[160];
    snprintf(title, sizeof title, "water on deck at t = %.2f s (largest Fz %.4g kN)", ml->depth_t,
             ml->depth_Fz / 1e3);
    if (plot_available()) {
        plot_deck_depth(rs->tmp, "deck_depth", "deck_depth.csv", title);
    }
    return 0;
}

/* The time window around the largest exceedance (or the lowest clearance) from the rows kept
 * during the run: window.csv (timeseries.csv's first columns) and its figure. Returns 1 when
 * drawn. */
static int write_window(const ResultSet* rs, const fbCaseDef* def, const fbRunStats* r,
                        const RowWindow* w, const fbSeriesLayout* layout, char* msg,
                        size_t msg_size) {
    int columns[FB_RUN_WRITTEN];
    const char* names[FB_RUN_WRITTEN];
    for (int c = 0; c < FB_RUN_WRITTEN; ++c) {
        columns[c] = c;
        names[c] = fb_series_layout_channel(layout, c)->name;
    }
    char path[1200];
    if (row_window_write(w, result_set_path(rs, "window.csv", path, sizeof path), FB_RUN_WRITTEN,
                         columns, names, msg, msg_size) != 0) {
        return -1;
    }
    if (!plot_available()) {
        return 0;
    }
    char title[512];
    double t = r->exceedance.count ? r->H_max_t : r->clearance_min_t;
    snprintf(title, sizeof title, "%s: the largest freeboard exceedance, H = %.3f m at t = %.2f s",
             def->name, r->H_max, t);
    return plot_time_window(rs->tmp, "window", "window.csv", t, 30.0, title,
                            def->pontoon.freeboard) == 0;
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

    /* A bridge case: every pontoon on the girder in one model. */
    if (def.bridge.bridge.pontoon_count > 0) {
        return cli_simulate_bridge(args, &def, case_path, dir, &opt, &log);
    }

    /* The prepared run: files read, defaults resolved, models built. */
    fbRun* run = NULL;
    if (fb_run_create(&def, case_path, opt.baseline, &run, msg, sizeof msg, warnings,
                      sizeof warnings) != FB_OK) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }
    if (warnings[0] != '\0') {
        fprintf(stderr, "freeboard simulate: warning: %s", warnings);
    }
    const fbCaseDef* resolved = fb_run_case(run);
    const fbSim* sim = fb_run_sim(run);
    int cells = cli_flag(args, "cells");

    /* The result set and its first files: the resolved case, the time series' headers. */
    ResultSet rs;
    SeriesOut series;
    fbSeriesLayout* layout = NULL;
    RowWindow wh, wc;
    MainLoop ml;
    memset(&series, 0, sizeof series);
    memset(&wh, 0, sizeof wh);
    memset(&wc, 0, sizeof wc);
    memset(&ml, 0, sizeof ml);
    char* case_text = cli_case_text(resolved);
    char title[256], history[1400];
    fbSeriesWriterDef attrs;
    cli_simulate_attributes(args, resolved, case_path, case_text, &attrs, title, sizeof title,
                            history, sizeof history);
    if (result_set_open(&rs, dir, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        free(case_text);
        fb_run_destroy(run);
        return CLI_EXIT_ERROR;
    }
    rc = CLI_EXIT_ERROR;
    if (!case_text || fb_run_layout(sim, cells, &layout) != FB_OK) {
        cli_error(args, "out of memory");
        goto done;
    }
    if (result_set_write_text(&rs, "case.resolved.yml", case_text, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    int so = series_out_open(&series, &rs, layout, opt.formats, opt.channels, opt.deflate, &attrs,
                             msg, sizeof msg);
    if (so != 0) {
        cli_error(args, "%s%s", so == 2 ? "--channels: " : "", msg);
        rc = so == 2 ? CLI_EXIT_USAGE : CLI_EXIT_ERROR;
        goto done;
    }
    int width = fb_series_layout_count(layout);
    ml = (MainLoop){sim,
                    &series,
                    &wh,
                    &wc,
                    malloc((size_t)width * sizeof(double)),
                    cells,
                    opt.progress,
                    "with deck loads",
                    0,
                    0.0,
                    NULL,
                    0.0,
                    0.0};
    if (fb_sim_flow_cells(sim)) {
        ml.depth = calloc((size_t)fb_sim_flow_cells(sim)->count, sizeof *ml.depth);
    }
    if (!ml.row || row_window_init(&wh, width, resolved->sim.output_interval, 30.0) != 0 ||
        row_window_init(&wc, width, resolved->sim.output_interval, 30.0) != 0) {
        cli_error(args, "out of memory");
        goto done;
    }
    run_log_phase(&log, "set-up");

    /* The runs, side by side when two threads may run. */
    static fbRunStats main_stats, base_stats;
    fb_run_stats_init(&main_stats);
    fb_run_stats_init(&base_stats);
    rc = run_models(args, sim, &main_stats, &ml, opt.baseline ? fb_run_baseline(run) : NULL,
                    &base_stats, opt.threads);
    if (rc != CLI_EXIT_OK) {
        goto done;
    }
    run_log_phase(&log, "solve");

    /* The series closed, the summary, the event window. */
    rc = CLI_EXIT_ERROR;
    if (series_out_close(&series, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    char path[1200];
    FILE* sf =
        runout_create(result_set_path(&rs, "summary.json", path, sizeof path), msg, sizeof msg);
    if (sf) {
        fb_run_write_summary(sf, resolved, &main_stats, opt.baseline ? &base_stats : NULL);
    }
    if (!sf || runout_close(sf, path, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    run_log_phase(&log, "output");

    /* The figures, in the new set. */
    int drawn = write_window(&rs, resolved, &main_stats, main_stats.exceedance.count ? &wh : &wc,
                             layout, msg, sizeof msg);
    if (drawn < 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    if (ml.depth && ml.depth_Fz < 0.0 && write_deck_depth(&rs, sim, &ml, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    if (atomic_load(&interrupted)) {
        cli_error(args, "interrupted while drawing the figures; nothing was written");
        rc = 130;
        goto done;
    }
    run_log_phase(&log, "figures");

    /* log.txt, then the set in place. */
    if (run_log_write(&log, &rs, "freeboard simulate", msg, sizeof msg) != 0 ||
        result_set_commit(&rs, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        goto done;
    }
    rc = CLI_EXIT_OK;
    print_table(resolved, &main_stats, opt.baseline ? &base_stats : NULL);
    print_model_notes(sim);
    if (main_stats.has_flow) {
        printf("  deck flow: inflow %.6g kg, outflow %.6g kg, on deck at the end %.6g kg "
               "(balance %.2g kg)\n",
               main_stats.flow_in, main_stats.flow_out, main_stats.flow_water,
               main_stats.flow_in - main_stats.flow_out - main_stats.flow_water);
    }
    if (ml.depth && ml.depth_Fz < 0.0) {
        printf("  deck depth at the largest event (t = %.2f s): %s/deck_depth.csv\n", ml.depth_t,
               dir);
    }
    printf("\n  wrote %s/{case.resolved.yml,%s,summary.json,window.csv,log.txt}\n", dir,
           series_out_names(opt.formats));
    if (drawn) {
        printf("  plot: %s/window.svg, window.png (script window.gp)\n", dir);
    } else if (!plot_available()) {
        printf("  note: gnuplot was not found; no time-window plot (install gnuplot-nox)\n");
    }

done:
    if (rc != CLI_EXIT_OK) {
        series_out_close(&series, msg, sizeof msg);
        result_set_abort(&rs);
    }
    row_window_free(&wh);
    row_window_free(&wc);
    free(ml.row);
    free(ml.depth);
    free(case_text);
    fb_series_layout_destroy(layout);
    fb_run_destroy(run);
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
