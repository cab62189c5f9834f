/* freeboard simulate on a bridge case: every pontoon on the girder in one time-domain model,
 * with and without the water-on-deck loads, run by the library's bridge run (bridge_run.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

/* Writes each recorded row to timeseries.csv as it is produced. */
typedef struct RowWriter {
    FILE* csv;
    const fbBridgeRun* run;
} RowWriter;

static int write_row(void* user, double t, const double* values, const fbBridgeSimState* state,
                     long step, long steps) {
    RowWriter* w = user;
    (void)state;
    (void)step;
    (void)steps;
    if (values && w->csv) {
        fb_bridge_run_write_timeseries_row(w->csv, w->run, t, values);
    }
    return 0;
}

/* Prints the table a person reads: per pontoon events, H, Fz, heave and the girder moment at
 * the station of the same number. */
static void print_table(const fbBridgeRun* run, const fbBridgeRunStats* with,
                        const fbBridgeRunStats* without, const char* dir) {
    const fbCaseDef* def = fb_bridge_run_case(run);
    int n = fb_bridge_run_pontoon_count(run), ns = fb_bridge_run_station_count(run);
    printf("\nfreeboard simulate: bridge '%s', %d pontoons, %.0f s recorded\n\n", def->name, n,
           def->sim.duration);
    /* With the stations at the pontoons, the girder moment at each pontoon beside it. */
    int at_pontoons = def->bridge.force_station_count == 0 && ns == n;
    printf("  %7s %7s %10s %12s %12s", "pontoon", "events", "H_max [m]", "Fz_min [kN]",
           "eta3 max [m]");
    if (at_pontoons) {
        printf(" %12s", "My max [MNm]");
    }
    if (without) {
        printf(" %12s", "base eta3");
        if (at_pontoons) {
            printf(" %12s", "base My");
        }
    }
    printf("\n");
    for (int p = 0; p < n; ++p) {
        const fbChannelStats* e3 = &with->eta[6 * p + 2];
        printf("  %7d %7d %10.3f %12.4g %12.4f", p + 1, with->exceedance[p].count, with->H_max[p],
               with->Fz_min[p] / 1e3, fmax(fabs(e3->min), fabs(e3->max)));
        if (at_pontoons) {
            printf(" %12.4g", with->station_max[FB_BRIDGE_STATION_CHANNELS * p + 2] / 1e6);
        }
        if (without) {
            const fbChannelStats* b3 = &without->eta[6 * p + 2];
            printf(" %12.4f", fmax(fabs(b3->min), fabs(b3->max)));
            if (at_pontoons) {
                printf(" %12.4g", without->station_max[FB_BRIDGE_STATION_CHANNELS * p + 2] / 1e6);
            }
        }
        printf("\n");
    }
    if (!at_pontoons) {
        /* Stations the case chose: the girder's extremes at each. */
        printf("\n  %7s %10s %12s %12s %12s %12s\n", "station", "s [m]", "|N| [MN]", "|T| [MNm]",
               "|My| [MNm]", "|Mz| [MNm]");
        for (int i = 0; i < ns; ++i) {
            const double* m = &with->station_max[FB_BRIDGE_STATION_CHANNELS * i];
            printf("  %7d %10.2f %12.4g %12.4g %12.4g %12.4g\n", i + 1,
                   fb_bridge_run_station(run, i)->s, m[0] / 1e6, m[1] / 1e6, m[2] / 1e6,
                   m[3] / 1e6);
        }
    }
    printf("\n  wrote %s/{case.resolved.yml,timeseries.csv,summary.json}\n", dir);
}

/* The bars along the bridge (gnuplot): per pontoon the exceedance events, the largest H and
 * downward deck force; per girder station the largest |My| and |Mz|; with and without deck
 * loads. */
static void plot_along(const fbBridgeRun* run, const fbBridgeRunStats* with,
                       const fbBridgeRunStats* without, const char* dir) {
    int n = fb_bridge_run_pontoon_count(run), ns = fb_bridge_run_station_count(run);
    double* buf = malloc((size_t)(7 * n + 5 * ns) * sizeof *buf);
    if (!buf) {
        return;
    }
    double *sp = buf, *w[3] = {buf + n, buf + 2 * n, buf + 3 * n};
    double* o[3] = {buf + 4 * n, buf + 5 * n, buf + 6 * n};
    for (int p = 0; p < n; ++p) {
        sp[p] = fb_bridge_run_pontoon_station(run, p);
        w[0][p] = with->exceedance[p].count;
        w[1][p] = with->H_max[p];
        w[2][p] = -with->Fz_min[p] / 1e3;
        o[0][p] = without ? without->exceedance[p].count : NAN;
        o[1][p] = without ? without->H_max[p] : NAN;
        o[2][p] = without ? -without->Fz_min[p] / 1e3 : NAN;
    }
    static const char* const pl[3] = {"exceedance events", "largest H [m]",
                                      "largest -Fz deck [kN]"};
    int drawn = plot_bridge_bars(dir, "bridge_pontoons",
                                 "Along the bridge: freeboard exceedance per pontoon", "pontoon", n,
                                 sp, 3, pl, (const double* const*)w,
                                 without ? (const double* const*)o : NULL) == 0;
    double *ss = buf + 7 * n, *gw[2] = {ss + ns, ss + 2 * ns}, *go[2] = {ss + 3 * ns, ss + 4 * ns};
    for (int i = 0; i < ns; ++i) {
        ss[i] = fb_bridge_run_station(run, i)->s;
        gw[0][i] = with->station_max[FB_BRIDGE_STATION_CHANNELS * i + 2] / 1e6;
        gw[1][i] = with->station_max[FB_BRIDGE_STATION_CHANNELS * i + 3] / 1e6;
        go[0][i] = without ? without->station_max[FB_BRIDGE_STATION_CHANNELS * i + 2] / 1e6 : NAN;
        go[1][i] = without ? without->station_max[FB_BRIDGE_STATION_CHANNELS * i + 3] / 1e6 : NAN;
    }
    static const char* const gl[2] = {"largest |My| [MN m]", "largest |Mz| [MN m]"};
    drawn &= plot_bridge_bars(dir, "bridge_girder", "Along the bridge: girder moments per station",
                              "station", ns, ss, 2, gl, (const double* const*)gw,
                              without ? (const double* const*)go : NULL) == 0;
    if (drawn) {
        printf("  plot: %s/bridge_pontoons.svg, bridge_girder.svg (.png; scripts beside them)\n",
               dir);
    }
    free(buf);
}

/* The time window around the bridge's largest exceedance (or, with dry decks, around the
 * largest heave), at the pontoon where it happened. */
static void plot_window(const fbBridgeRun* run, const fbBridgeRunStats* with, const char* dir) {
    int n = fb_bridge_run_pontoon_count(run), best = 0;
    double score = -INFINITY, t = 0.0;
    for (int p = 0; p < n; ++p) {
        if (with->exceedance[p].count > 0 && with->H_max[p] > score) {
            score = with->H_max[p];
            best = p;
            t = with->H_max_t[p];
        }
    }
    if (!isfinite(score)) {
        /* Dry decks: the pontoon with the largest heave; its time is not kept, so the middle of
         * the record is shown. */
        for (int p = 0; p < n; ++p) {
            const fbChannelStats* e3 = &with->eta[6 * p + 2];
            double a = fmax(fabs(e3->min), fabs(e3->max));
            if (a > score) {
                score = a;
                best = p;
            }
        }
        t = 0.5 * fb_bridge_run_case(run)->sim.duration;
    }
    int at_pontoons = fb_bridge_run_case(run)->bridge.force_station_count == 0;
    int cols[PLOT_BRIDGE_COLUMNS];
    plot_bridge_window_columns(n, best, at_pontoons, cols);
    char title[256];
    snprintf(title, sizeof title,
             "%s: pontoon %d, the largest freeboard exceedance H = %.3f m at t = %.2f s",
             fb_bridge_run_case(run)->name, best + 1,
             with->exceedance[best].count ? with->H_max[best] : 0.0, t);
    /* 30 s either side, inside the record. */
    double duration = fb_bridge_run_case(run)->sim.duration;
    double t0 = fmax(0.0, t - 30.0), t1 = fmin(duration, t + 30.0);
    if (plot_bridge_window(dir, "window", "timeseries.csv", 0.5 * (t0 + t1), 0.5 * (t1 - t0), title,
                           best + 1, cols, fb_bridge_run_case(run)->pontoon.freeboard) == 0) {
        printf("  plot: %s/window.svg, window.png (script window.gp; pontoon %d)\n", dir, best + 1);
    }
}

int cli_simulate_bridge(const CliArgs* args, fbCaseDef* def, const char* case_path, const char* dir,
                        int baseline) {
    char msg[1024], path[1200], warnings[1024];
    int rc = CLI_EXIT_OK;
    fbBridgeRun* run = NULL;
    fbBridgeRunStats *with = NULL, *without = NULL;
    fbAtomicFile files[3];
    memset(files, 0, sizeof files);

    /* The prepared run: defaults resolved, waves and models built, stations placed. */
    if (fb_bridge_run_create(def, case_path, &run, msg, sizeof msg, warnings, sizeof warnings) !=
        FB_OK) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }
    if (warnings[0] != '\0') {
        fprintf(stderr, "freeboard simulate: warning: %s", warnings);
    }
    if (fb_bridge_run_stats_create(run, &with) != FB_OK ||
        fb_bridge_run_stats_create(run, &without) != FB_OK) {
        cli_error(args, "out of memory");
        rc = CLI_EXIT_ERROR;
        goto done;
    }

    /* The files, under temporary names. */
    const char* names[3] = {"case.resolved.yml", "timeseries.csv", "summary.json"};
    for (int i = 0; i < 3; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (fb_atomic_open(&files[i], path, msg, sizeof msg) != FB_OK) {
            cli_error(args, "%s", msg);
            rc = CLI_EXIT_ERROR;
            goto done;
        }
    }
    fb_case_write(files[0].stream, fb_bridge_run_case(run), 0);
    fb_bridge_run_write_timeseries_header(files[1].stream, run);

    /* The runs: with deck loads (its rows written as they come), then the baseline. */
    RowWriter w = {files[1].stream, run};
    if (fb_bridge_run_model(run, 0, with, write_row, &w, NULL, msg, sizeof msg) != FB_OK ||
        (baseline &&
         fb_bridge_run_model(run, 1, without, NULL, NULL, NULL, msg, sizeof msg) != FB_OK)) {
        cli_error(args, "%s", msg);
        rc = CLI_EXIT_ERROR;
        goto done;
    }

    /* The summary, then the files in place. */
    fb_bridge_run_write_summary(files[2].stream, run, with, baseline ? without : NULL);
    for (int i = 0; i < 3; ++i) {
        if (fb_atomic_commit(&files[i], msg, sizeof msg) != FB_OK) {
            cli_error(args, "%s", msg);
            rc = CLI_EXIT_ERROR;
            goto done;
        }
    }
    print_table(run, with, baseline ? without : NULL, dir);
    if (plot_available()) {
        plot_along(run, with, baseline ? without : NULL, dir);
        plot_window(run, with, dir);
    } else {
        printf("  note: gnuplot was not found; no bars along the bridge (install gnuplot-nox)\n");
    }

done:
    for (int i = 0; i < 3; ++i) {
        if (files[i].stream) {
            fb_atomic_abort(&files[i]);
        }
    }
    fb_bridge_run_stats_destroy(with);
    fb_bridge_run_stats_destroy(without);
    fb_bridge_run_destroy(run);
    return rc;
}
