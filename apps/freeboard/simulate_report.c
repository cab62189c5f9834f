/* What freeboard simulate reports besides the files every run writes (cmd_simulate.c): the
 * figures and the table a person reads, for a pontoon (the time window around the largest
 * event, the deck's depth at it) or a bridge (the bars along the bridge, the window at the
 * pontoon of the largest event). The run itself is the one runner's (runner.h) for both. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"
#include "runout.h"
#include "simulate_report.h"

/* ---- A single pontoon ------------------------------------------------------------------- */

/* Prints the side-by-side table of the run with and without deck loads. */
static void print_pontoon_table(const fbCaseDef* def, const fbRunStats* r, const fbRunStats* base) {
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
    printf("\n  freeboard exceedance: %d events, %.2f s in all", r->deck.exceedance.count,
           r->deck.exceedance.duration);
    if (r->deck.exceedance.count) {
        printf(", largest H %.3f m at t = %.2f s, largest Fz %.4g kN at t = %.2f s", r->deck.H_max,
               r->deck.H_max_t, r->deck.Fz_min / 1e3, r->deck.Fz_min_t);
    }
    printf("\n  deck below still water: %d events, lowest clearance %.3f m at t = %.2f s\n",
           r->deck.submerged.count, r->deck.clearance_min, r->deck.clearance_min_t);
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

/* The name of pontoon p's depth files: deck_depth for a single pontoon, deck_depth_pNN on a
 * bridge. */
static const char* deck_depth_name(const fbRunner* runner, int p, char* buf, size_t size) {
    if (fb_runner_bridge_run(runner)) {
        snprintf(buf, size, "deck_depth_p%02d", p + 1);
    } else {
        snprintf(buf, size, "deck_depth");
    }
    return buf;
}

/* deck_depth.csv (a bridge: deck_depth_pNN.csv per shallow-water pontoon) and its figure: the
 * depth over the deck at the pontoon's largest event (shallow-water model). Returns 0, or -1
 * with the reason in msg when the file cannot be written whole. */
static int write_deck_depth(const ResultSet* rs, const fbRunner* runner, int p, const DeckDepth* d,
                            char* msg, size_t msg_size) {
    char name[32], csv[40], path[1200];
    deck_depth_name(runner, p, name, sizeof name);
    snprintf(csv, sizeof csv, "%s.csv", name);
    FILE* f = runout_create(result_set_path(rs, csv, path, sizeof path), msg, msg_size);
    if (!f) {
        return -1;
    }
    fprintf(f, "t,x,y,h\n");
    for (int i = 0; i < d->count; ++i) {
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", d->t, d->x[i], d->y[i], d->h[i]);
    }
    if (runout_close(f, path, msg, msg_size) != 0) {
        return -1;
    }
    char title[160], who[32] = "";
    if (fb_runner_bridge_run(runner)) {
        snprintf(who, sizeof who, "pontoon %d: ", p + 1);
    }
    snprintf(title, sizeof title, "%swater on deck at t = %.2f s (largest Fz %.4g kN)", who, d->t,
             d->Fz / 1e3);
    if (plot_available()) {
        plot_deck_depth(rs->tmp, name, csv, title);
    }
    return 0;
}

/* Every shallow-water deck's depth file (those with water on deck). */
static int write_deck_depths(const ResultSet* rs, const fbRunner* runner, const SimulateEvents* ev,
                             char* msg, size_t msg_size) {
    for (int p = 0; ev->depth && p < ev->pontoons; ++p) {
        const DeckDepth* d = ev->depth + p;
        if (d->h && d->Fz < 0.0 && write_deck_depth(rs, runner, p, d, msg, msg_size) != 0) {
            return -1;
        }
    }
    return 0;
}

/* The lines naming the depth files. */
static void print_deck_depths(const fbRunner* runner, const SimulateEvents* ev, const char* dir) {
    for (int p = 0; ev->depth && p < ev->pontoons; ++p) {
        const DeckDepth* d = ev->depth + p;
        char name[32], who[32] = "";
        if (!d->h || !(d->Fz < 0.0)) {
            continue;
        }
        if (fb_runner_bridge_run(runner)) {
            snprintf(who, sizeof who, " of pontoon %d", p + 1);
        }
        printf("  deck depth at the largest event%s (t = %.2f s): %s/%s.csv\n", who, d->t, dir,
               deck_depth_name(runner, p, name, sizeof name));
    }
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
    double t = r->deck.exceedance.count ? r->deck.H_max_t : r->deck.clearance_min_t;
    snprintf(title, sizeof title, "%s: the largest freeboard exceedance, H = %.3f m at t = %.2f s",
             def->name, r->deck.H_max, t);
    return plot_time_window(rs->tmp, "window", "window.csv", t, 30.0, title,
                            def->pontoon.freeboard) == 0;
}

/* ---- A bridge --------------------------------------------------------------------------- */

/* Prints the table a person reads: per pontoon events, H, Fz, heave and the girder moment at
 * the station of the same number. */
static void print_bridge_table(const fbBridgeRun* run, const fbBridgeRunStats* with,
                               const fbBridgeRunStats* without, const char* dir, int formats) {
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
        printf("  %7d %7d %10.3f %12.4g %12.4f", p + 1, with->deck[p].exceedance.count,
               with->deck[p].H_max, with->deck[p].Fz_min / 1e3, fmax(fabs(e3->min), fabs(e3->max)));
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
    printf("\n  wrote %s/{case.resolved.yml,%s,summary.json,window.csv,log.txt}\n", dir,
           series_out_names(formats));
}

/* The bars along the bridge (gnuplot): per pontoon the exceedance events, the largest H and
 * downward deck force; per girder station the largest |My| and |Mz|; with and without deck
 * loads. */
static int plot_along(const fbBridgeRun* run, const fbBridgeRunStats* with,
                      const fbBridgeRunStats* without, const char* dir) {
    int n = fb_bridge_run_pontoon_count(run), ns = fb_bridge_run_station_count(run);
    double* buf = malloc((size_t)(7 * n + 5 * ns) * sizeof *buf);
    if (!buf) {
        return 0;
    }
    double *sp = buf, *w[3] = {buf + n, buf + 2 * n, buf + 3 * n};
    double* o[3] = {buf + 4 * n, buf + 5 * n, buf + 6 * n};
    for (int p = 0; p < n; ++p) {
        sp[p] = fb_bridge_run_pontoon_station(run, p);
        w[0][p] = with->deck[p].exceedance.count;
        w[1][p] = with->deck[p].H_max;
        w[2][p] = -with->deck[p].Fz_min / 1e3;
        o[0][p] = without ? without->deck[p].exceedance.count : NAN;
        o[1][p] = without ? without->deck[p].H_max : NAN;
        o[2][p] = without ? -without->deck[p].Fz_min / 1e3 : NAN;
    }
    static const char* const pl[3] = {"exceedance events", "largest H [m]",
                                      "largest -Fz deck [kN]"};
    /* The title names the pontoons with the shallow-water deck model (the others: cells). */
    char title[512] = "Along the bridge: freeboard exceedance per pontoon";
    size_t len = strlen(title);
    int swe = 0;
    for (int p = 0; p < n && len < sizeof title; ++p) {
        if (fb_bridge_run_pontoon_deck(run, p) == FB_DECK_SWE) {
            len += (size_t)snprintf(title + len, sizeof title - len, "%s%d",
                                    swe++ ? ", " : " (shallow-water decks: ", p + 1);
        }
    }
    if (swe && len < sizeof title) {
        snprintf(title + len, sizeof title - len, "; cells elsewhere)");
    }
    int drawn =
        plot_bridge_bars(dir, "bridge_pontoons", title, "pontoon", n, sp, 3, pl,
                         (const double* const*)w, without ? (const double* const*)o : NULL) == 0;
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
    free(buf);
    return drawn;
}

/* The time window around the bridge's largest exceedance (or, with dry decks, around the
 * largest heave), at the pontoon where it happened, from the rows kept during the run:
 * window.csv (that pontoon's channels and those of the girder station at it) and its figure.
 * Returns 1 when drawn, 0 when not, -1 on a write error (msg). */
static int plot_window(const fbBridgeRun* run, const fbBridgeRunStats* with, const RowWindow* wh,
                       const RowWindow* wz, const char* dir, char* msg, size_t msg_size) {
    int n = fb_bridge_run_pontoon_count(run), best = 0;
    double score = -INFINITY;
    for (int p = 0; p < n; ++p) {
        if (with->deck[p].exceedance.count > 0 && with->deck[p].H_max > score) {
            score = with->deck[p].H_max;
            best = p;
        }
    }
    const RowWindow* w = wh;
    if (!isfinite(score)) {
        /* Dry decks: the pontoon with the largest heave. */
        w = wz;
        for (int p = 0; p < n; ++p) {
            const fbChannelStats* e3 = &with->eta[6 * p + 2];
            double a = fmax(fabs(e3->min), fabs(e3->max));
            if (a > score) {
                score = a;
                best = p;
            }
        }
    }
    const fbCaseDef* def = fb_bridge_run_case(run);
    int at_pontoons = def->bridge.force_station_count == 0;
    int columns[FB_BRIDGE_PONTOON_CHANNELS + FB_BRIDGE_STATION_CHANNELS];
    const char* names[FB_BRIDGE_PONTOON_CHANNELS + FB_BRIDGE_STATION_CHANNELS];
    char text[FB_BRIDGE_PONTOON_CHANNELS + FB_BRIDGE_STATION_CHANNELS][32];
    int count = 0;
    for (int c = 0; c < FB_BRIDGE_PONTOON_CHANNELS; ++c, ++count) {
        columns[count] = FB_BRIDGE_PONTOON_CHANNELS * best + c;
        names[count] = fb_bridge_run_channel_name(run, columns[count], text[count], 32);
    }
    for (int c = 0; at_pontoons && c < FB_BRIDGE_STATION_CHANNELS; ++c, ++count) {
        columns[count] = FB_BRIDGE_PONTOON_CHANNELS * n + FB_BRIDGE_STATION_CHANNELS * best + c;
        names[count] = fb_bridge_run_channel_name(run, columns[count], text[count], 32);
    }
    char path[1200];
    snprintf(path, sizeof path, "%s/window.csv", dir);
    if (row_window_write(w, path, count, columns, names, msg, msg_size) != 0) {
        return -1;
    }
    if (!plot_available()) {
        return 0;
    }
    double t = w->best_t;
    int cols[PLOT_BRIDGE_COLUMNS];
    plot_bridge_window_columns(1, 0, at_pontoons, cols);
    char title[256];
    snprintf(title, sizeof title,
             "%s: pontoon %d%s, the largest freeboard exceedance H = %.3f m at t = %.2f s",
             def->name, best + 1,
             fb_bridge_run_pontoon_deck(run, best) == FB_DECK_SWE ? " (shallow-water deck)" : "",
             with->deck[best].exceedance.count ? with->deck[best].H_max : 0.0, t);
    /* 30 s either side, inside the record. */
    double t0 = fmax(0.0, t - 30.0), t1 = fmin(def->sim.duration, t + 30.0);
    return plot_bridge_window(dir, "window", "window.csv", 0.5 * (t0 + t1), 0.5 * (t1 - t0), title,
                              best + 1, cols, def->pontoon.freeboard) == 0;
}

/* ---- Either ----------------------------------------------------------------------------- */

int simulate_figures(const ResultSet* rs, const fbRunner* runner, const fbRunnerStats* with,
                     const fbRunnerStats* without, const SimulateEvents* ev,
                     const fbSeriesLayout* layout, int* drawn, int* along, char* msg,
                     size_t msg_size) {
    *drawn = *along = 0;
    const fbBridgeRun* bridge = fb_runner_bridge_run(runner);
    if (!bridge) {
        /* A pontoon: the window around its largest event, the deck's depth at it. */
        const fbRunStats* r = fb_runner_stats_pontoon(with);
        *drawn =
            write_window(rs, fb_runner_case(runner), r,
                         r->deck.exceedance.count ? &ev->wet : &ev->dry, layout, msg, msg_size);
        if (*drawn < 0) {
            return -1;
        }
        return write_deck_depths(rs, runner, ev, msg, msg_size);
    }

    /* A bridge: the bars along it and the window, their gnuplot processes shared over the
     * cores. */
    const fbBridgeRunStats* w = fb_runner_stats_bridge(with);
    const fbBridgeRunStats* wo = without ? fb_runner_stats_bridge(without) : NULL;
    if (plot_available()) {
        plot_batch_begin(rs->tmp);
        *along = plot_along(bridge, w, wo, rs->tmp);
    }
    *drawn = plot_window(bridge, w, &ev->wet, &ev->dry, rs->tmp, msg, msg_size);
    if (*drawn < 0 || write_deck_depths(rs, runner, ev, msg, msg_size) != 0) {
        return -1;
    }
    if (plot_available() && plot_batch_end() != 0) {
        *along = *drawn = 0;
    }
    return 0;
}

void simulate_print(const fbRunner* runner, const fbRunnerStats* with, const fbRunnerStats* without,
                    const SimulateEvents* ev, const char* dir, int formats, int drawn, int along) {
    const fbBridgeRun* bridge = fb_runner_bridge_run(runner);
    if (bridge) {
        print_bridge_table(bridge, fb_runner_stats_bridge(with),
                           without ? fb_runner_stats_bridge(without) : NULL, dir, formats);
        /* The shallow-water decks (bridge.deck_models, model.deck): their water balance. */
        const fbBridgeRunStats* w = fb_runner_stats_bridge(with);
        for (int p = 0; p < w->pontoon_count; ++p) {
            const double* f = w->deck_flow + 3 * p;
            if (fb_bridge_run_pontoon_deck(bridge, p) == FB_DECK_SWE && !isnan(f[0])) {
                printf("  pontoon %d, shallow-water deck: inflow %.6g kg, outflow %.6g kg, on "
                       "deck at the end %.6g kg (balance %.2g kg)\n",
                       p + 1, f[1], f[2], f[0], f[1] - f[2] - f[0]);
            }
        }
        print_deck_depths(runner, ev, dir);
        if (along) {
            printf(
                "  plot: %s/bridge_pontoons.svg, bridge_girder.svg (.png; scripts beside them)\n",
                dir);
        }
        if (drawn) {
            printf("  plot: %s/window.svg, window.png (script window.gp)\n", dir);
        } else if (!plot_available()) {
            printf(
                "  note: gnuplot was not found; no bars along the bridge (install gnuplot-nox)\n");
        }
        return;
    }
    const fbRunStats* r = fb_runner_stats_pontoon(with);
    print_pontoon_table(fb_runner_case(runner), r,
                        without ? fb_runner_stats_pontoon(without) : NULL);
    print_model_notes(fb_run_sim(fb_runner_pontoon_run(runner)));
    if (r->has_flow) {
        printf("  deck flow: inflow %.6g kg, outflow %.6g kg, on deck at the end %.6g kg "
               "(balance %.2g kg)\n",
               r->flow_in, r->flow_out, r->flow_water, r->flow_in - r->flow_out - r->flow_water);
    }
    print_deck_depths(runner, ev, dir);
    printf("\n  wrote %s/{case.resolved.yml,%s,summary.json,window.csv,log.txt}\n", dir,
           series_out_names(formats));
    if (drawn) {
        printf("  plot: %s/window.svg, window.png (script window.gp)\n", dir);
    } else if (!plot_available()) {
        printf("  note: gnuplot was not found; no time-window plot (install gnuplot-nox)\n");
    }
}
