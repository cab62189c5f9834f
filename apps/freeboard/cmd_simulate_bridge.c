/* freeboard simulate on a bridge case: every pontoon on the girder in one time-domain model,
 * with and without the water-on-deck loads, run by the library's bridge run (bridge_run.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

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

int cli_simulate_bridge(const CliArgs* args, fbCaseDef* def, const char* case_path, const char* dir,
                        int baseline) {
    char msg[1024], path[1200], warnings[1024];
    int rc = CLI_EXIT_OK;
    fbBridgeRun* run = NULL;
    fbBridgeRunStats *with = NULL, *without = NULL;
    fbAtomicFile files[3];
    memset(files, 0, sizeof files);

    /* The prepared run: defaults resolved, waves and models built, stations placed. */
    if (fb_bridge_run_create(def, case_path, baseline, &run, msg, sizeof msg, warnings,
                             sizeof warnings) != FB_OK) {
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
    if (fb_bridge_run_model(run, fb_bridge_run_sim(run), with, write_row, &w, NULL, msg,
                            sizeof msg) != FB_OK ||
        (baseline && fb_bridge_run_model(run, fb_bridge_run_baseline(run), without, NULL, NULL,
                                         NULL, msg, sizeof msg) != FB_OK)) {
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
