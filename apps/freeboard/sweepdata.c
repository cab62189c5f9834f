/* The results of a sweep in memory, the group statistics and the CSV tables (sweepdata.h). */
#define _POSIX_C_SOURCE 200809L
#include "sweepdata.h"
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- Variables ------------------------------------------------------------------------- */

static const char* const stat_names[SD_STATS] = {"min", "max", "mean", "std"};
static const char* const stat_long[SD_STATS] = {"minimum", "maximum", "mean", "standard deviation"};

int sd_channel_var(int channel, int stat, int baseline) {
    return (baseline * FB_RUN_CHANNELS + channel) * SD_STATS + stat;
}

void sd_var_info(int v, SdVarInfo* info) {
    /* Channels: name, long name and units as in timeseries.nc (run.h). */
    if (v < SD_CHANNEL_VARS) {
        int stat = v % SD_STATS, ch = (v / SD_STATS) % FB_RUN_CHANNELS;
        int base = v / (SD_STATS * FB_RUN_CHANNELS);
        snprintf(info->name, sizeof info->name, "%s%s_%s", base ? "baseline_" : "",
                 fb_run_channel_name(ch), stat_names[stat]);
        snprintf(info->long_name, sizeof info->long_name, "%s of the %s%s", stat_long[stat],
                 fb_run_channel_long_name(ch), base ? ", without water-on-deck loads" : "");
        snprintf(info->units, sizeof info->units, "%s", fb_run_channel_unit(ch));
        return;
    }
    /* Events and counters. */
    static const struct {
        const char *name, *long_name, *units;
    } ev[SD_VARS - SD_CHANNEL_VARS] = {
        {"duration", "recorded time of the case", "s"},
        {"exceedance_count", "freeboard exceedance events", "1"},
        {"exceedance_duration", "time inside freeboard exceedance events", "s"},
        {"H_max_t", "time of the largest freeboard exceedance", "s"},
        {"Fz_min_t", "time of the largest downward water-on-deck force", "s"},
        {"submerged_count", "events of the deck below still water", "1"},
        {"submerged_duration", "time with the deck below still water", "s"},
        {"clearance_min_t", "time of the lowest deck clearance", "s"},
        {"unconverged_steps", "steps whose Newton iterations did not converge", "1"},
        {"cut_cell_steps", "steps with cut deck cells", "1"},
        {"baseline_exceedance_count", "freeboard exceedance events, without water-on-deck loads",
         "1"},
        {"baseline_exceedance_duration",
         "time inside freeboard exceedance events, without water-on-deck loads", "s"},
        {"baseline_submerged_count",
         "events of the deck below still water, without water-on-deck loads", "1"},
    };
    int i = v - SD_CHANNEL_VARS;
    snprintf(info->name, sizeof info->name, "%s", ev[i].name);
    snprintf(info->long_name, sizeof info->long_name, "%s", ev[i].long_name);
    snprintf(info->units, sizeof info->units, "%s", ev[i].units);
}

/* ---- Quantities and group statistics --------------------------------------------------- */

static const SdQuantity quantities[SD_QUANTITIES] = {
    {"H_max", "largest freeboard exceedance H", "m", 11, 1},
    {"Fz_deck", "largest downward water-on-deck force -Fz", "N", 14, -1},
    {"Mx_deck", "largest water-on-deck roll moment |Mx|", "N m", 15, 0},
    {"eta3", "largest heave |eta3|", "m", 3, 0},
    {"eta4", "largest roll |eta4|", "rad", 4, 0},
    {"eta3_acc", "largest heave acceleration |a3|", "m s-2", 7, 0},
};

/* A bridge's: the largest over its pontoons or girder stations (channel: unused). */
static const SdQuantity bridge_quantities[SD_QUANTITIES] = {
    {"H_max", "largest freeboard exceedance H of any pontoon", "m", 0, 1},
    {"Fz_deck", "largest downward water-on-deck force -Fz of any pontoon", "N", 0, -1},
    {"My", "largest vertical girder moment |My| at any station", "N m", 0, 0},
    {"eta3", "largest heave |eta3| of any pontoon", "m", 0, 0},
    {"eta4", "largest roll |eta4| of any pontoon", "rad", 0, 0},
    {"Mz", "largest horizontal girder moment |Mz| at any station", "N m", 0, 0},
};

const SdQuantity* sd_quantity(const SweepData* d, int q) {
    return d && d->bridge ? &bridge_quantities[q] : &quantities[q];
}

double sd_case_maximum(const SweepData* d, long c, int q, int baseline) {
    if (d->bridge) {
        return d->bmax[baseline * SD_QUANTITIES + q][c];
    }
    const SdQuantity* Q = &quantities[q];
    double mn = d->var[sd_channel_var(Q->channel, 0, baseline)][c];
    double mx = d->var[sd_channel_var(Q->channel, 1, baseline)][c];
    /* 0 - mn: a force that stayed 0 is a largest downward force of 0, not -0. */
    return Q->mode > 0 ? mx : Q->mode < 0 ? 0.0 - mn : fmax(fabs(mn), fabs(mx));
}

int sd_var_applies(const SweepData* d, int v) {
    if (!d->bridge) {
        return 1;
    }
    return v == SD_EV_DURATION || v == SD_EV_EXCEEDANCE_COUNT || v == SD_EV_EXCEEDANCE_DURATION ||
           v == SD_EV_H_MAX_T || v == SD_EV_FZ_MIN_T || v == SD_EV_UNCONVERGED ||
           v == SD_EV_BASE_EXCEEDANCE_COUNT || v == SD_EV_BASE_EXCEEDANCE_DURATION;
}

/* ---- A bridge's per-pontoon and per-station variables ---------------------------------- */

void sd_pvar_info(int v, SdVarInfo* info) {
    static const struct {
        const char *name, *long_name, *units;
    } ev[SD_PV_ETA] = {
        {"exceedance_count", "freeboard exceedance events", "1"},
        {"exceedance_duration", "time inside freeboard exceedance events", "s"},
        {"H_max", "largest freeboard exceedance H", "m"},
        {"H_max_t", "time of the largest freeboard exceedance", "s"},
        {"Fz_min", "most negative (downward) water-on-deck force", "N"},
        {"Fz_min_t", "time of the most negative water-on-deck force", "s"},
    };
    static const char* const eta_long[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
    if (v == SD_PV_S) {
        snprintf(info->name, sizeof info->name, "pontoon_s");
        snprintf(info->long_name, sizeof info->long_name,
                 "arc length of the pontoon along the girder from its start");
        snprintf(info->units, sizeof info->units, "m");
        return;
    }
    int base = v >= SD_PV_BASE, k = v % SD_PV_BASE;
    const char* without = base ? ", without water-on-deck loads" : "";
    if (k < SD_PV_ETA) {
        snprintf(info->name, sizeof info->name, "%spontoon_%s", base ? "baseline_" : "",
                 ev[k].name);
        snprintf(info->long_name, sizeof info->long_name, "%s of the pontoon%s", ev[k].long_name,
                 without);
        snprintf(info->units, sizeof info->units, "%s", ev[k].units);
        return;
    }
    int dof = (k - SD_PV_ETA) / SD_STATS, stat = (k - SD_PV_ETA) % SD_STATS;
    snprintf(info->name, sizeof info->name, "%spontoon_eta%d_%s", base ? "baseline_" : "", dof + 1,
             stat_names[stat]);
    snprintf(info->long_name, sizeof info->long_name, "%s of the pontoon's %s%s", stat_long[stat],
             eta_long[dof], without);
    snprintf(info->units, sizeof info->units, "%s", dof < 3 ? "m" : "rad");
}

void sd_svar_info(int v, SdVarInfo* info) {
    static const char* const names[4] = {"N", "T", "My", "Mz"};
    static const char* const longs[4] = {"axial force |N|", "torsion |T|",
                                         "vertical bending moment |My|",
                                         "horizontal bending moment |Mz|"};
    if (v == SD_SV_S) {
        snprintf(info->name, sizeof info->name, "station_s");
        snprintf(info->long_name, sizeof info->long_name,
                 "arc length of the girder station from the girder's start");
        snprintf(info->units, sizeof info->units, "m");
        return;
    }
    int base = v >= SD_SV_BASE, k = v % SD_SV_BASE;
    snprintf(info->name, sizeof info->name, "%sstation_%s_absmax", base ? "baseline_" : "",
             names[k]);
    snprintf(info->long_name, sizeof info->long_name, "largest girder %s at the station%s",
             longs[k], base ? ", without water-on-deck loads" : "");
    snprintf(info->units, sizeof info->units, "%s", k == 0 ? "N" : "N m");
}

int sd_alloc_bridge(SweepData* d, int pontoons, int stations) {
    size_t n = (size_t)(d->cases > 0 ? d->cases : 1);
    size_t np = n * (size_t)(pontoons > 0 ? pontoons : 1);
    size_t ns = n * (size_t)(stations > 0 ? stations : 1);
    d->bridge = 1;
    d->pontoons = pontoons;
    d->stations = stations;
    int bad = 0;
    for (int v = 0; v < SD_PVARS && !bad; ++v) {
        d->pvar[v] = malloc(np * sizeof(double));
        bad = !d->pvar[v];
        for (size_t i = 0; !bad && i < np; ++i) {
            d->pvar[v][i] = NAN;
        }
    }
    for (int v = 0; v < SD_SVARS && !bad; ++v) {
        d->svar[v] = malloc(ns * sizeof(double));
        bad = !d->svar[v];
        for (size_t i = 0; !bad && i < ns; ++i) {
            d->svar[v][i] = NAN;
        }
    }
    for (int v = 0; v < 2 * SD_QUANTITIES && !bad; ++v) {
        d->bmax[v] = malloc(n * sizeof(double));
        bad = !d->bmax[v];
        for (size_t i = 0; !bad && i < n; ++i) {
            d->bmax[v][i] = NAN;
        }
    }
    return bad ? -1 : 0;
}

int sd_setup_kind(SweepData* d, const fbSweep* sweep) {
    static fbCaseDef def;
    char msg[512];
    int pontoons = 0, stations = 0, bridge = 0;
    for (long c = 0; c < d->cases; ++c) {
        if (fb_sweep_case(sweep, c, &def, msg, sizeof msg) != FB_OK) {
            continue;
        }
        int p = def.bridge.bridge.pontoon_count;
        if (c == 0) {
            bridge = p > 0;
        }
        if (bridge && p > 0) {
            int st = def.bridge.force_station_count > 0 ? def.bridge.force_station_count : p;
            pontoons = p > pontoons ? p : pontoons;
            stations = st > stations ? st : stations;
        }
    }
    return bridge ? sd_alloc_bridge(d, pontoons, stations) : 0;
}

void sd_bridge_derive(SweepData* d, long c) {
    for (int b = 0; b < 2; ++b) {
        double q[SD_QUANTITIES];
        for (int k = 0; k < SD_QUANTITIES; ++k) {
            q[k] = NAN;
        }
        /* The pontoons: H, -Fz, |eta3|, |eta4|; NaN (no such pontoon) is passed over. */
        for (int p = 0; p < d->pontoons; ++p) {
            size_t i = (size_t)c * d->pontoons + p;
            int o = b ? SD_PV_BASE : 0;
            double h = d->pvar[o + SD_PV_H_MAX][i], fz = 0.0 - d->pvar[o + SD_PV_FZ_MIN][i];
            double e3 = fmax(fabs(d->pvar[o + SD_PV_ETA + 2 * SD_STATS][i]),
                             fabs(d->pvar[o + SD_PV_ETA + 2 * SD_STATS + 1][i]));
            double e4 = fmax(fabs(d->pvar[o + SD_PV_ETA + 3 * SD_STATS][i]),
                             fabs(d->pvar[o + SD_PV_ETA + 3 * SD_STATS + 1][i]));
            const double v[4] = {h, fz, e3, e4};
            const int k[4] = {0, 1, 3, 4};
            for (int j = 0; j < 4; ++j) {
                if (isfinite(v[j]) && !(v[j] <= q[k[j]])) {
                    q[k[j]] = v[j];
                }
            }
        }
        /* The girder stations: |My|, |Mz|. */
        for (int st = 0; st < d->stations; ++st) {
            size_t i = (size_t)c * d->stations + st;
            int o = b ? SD_SV_BASE : 0;
            const double v[2] = {d->svar[o + 2][i], d->svar[o + 3][i]};
            const int k[2] = {2, 5};
            for (int j = 0; j < 2; ++j) {
                if (isfinite(v[j]) && !(v[j] <= q[k[j]])) {
                    q[k[j]] = v[j];
                }
            }
        }
        for (int k = 0; k < SD_QUANTITIES; ++k) {
            d->bmax[b * SD_QUANTITIES + k][c] = q[k];
        }
    }
}

static const char* const gstat_names[SD_GSTATS] = {
    "n",         "mean",         "std",         "gumbel_mu_moments", "gumbel_beta_moments",
    "gumbel_mu", "gumbel_mu_se", "gumbel_beta", "gumbel_beta_se",    "p90",
    "p90_lower", "p90_upper",    "p90_moments", "events_per_hour",   "events_per_hour_se"};
static const char* const gstat_long[SD_GSTATS] = {
    "number of seeds with results",
    "mean of the maxima",
    "standard deviation of the maxima",
    "Gumbel location by moments",
    "Gumbel scale by moments",
    "Gumbel location by maximum likelihood",
    "standard error of the Gumbel location (expected information)",
    "Gumbel scale by maximum likelihood",
    "standard error of the Gumbel scale (expected information)",
    "90 % fractile of the maximum (maximum likelihood)",
    "lower limit of the 90 % confidence band of the 90 % fractile (delta method)",
    "upper limit of the 90 % confidence band of the 90 % fractile (delta method)",
    "90 % fractile of the maximum (moments)",
    "freeboard exceedance events per hour",
    "standard error of the events per hour (Poisson)"};

const char* sd_gstat_name(int k) {
    return gstat_names[k];
}
const char* sd_gstat_long_name(int k) {
    return gstat_long[k];
}
int sd_gstat_is_count(int k) {
    return k == 0;
}
int sd_gstat_is_rate(int k) {
    return k >= 13;
}

SdGroupStats* sd_gstats(const SweepData* d, long g, int q, int variant) {
    return &d->gstats[(g * SD_QUANTITIES + q) * 2 + variant];
}

/* ---- Allocation ------------------------------------------------------------------------ */

int sd_alloc(SweepData* d, long cases, long groups) {
    memset(d, 0, sizeof *d);
    d->cases = cases;
    d->groups = groups;
    size_t n = (size_t)(cases > 0 ? cases : 1), ng = (size_t)(groups > 0 ? groups : 1);
    d->name = calloc(n, sizeof *d->name);
    d->status = calloc(n, sizeof *d->status);
    d->error = calloc(n, sizeof *d->error);
    d->group = calloc(n, sizeof *d->group);
    d->gstats = calloc(ng * SD_QUANTITIES * 2, sizeof *d->gstats);
    d->group_label = calloc(ng, sizeof *d->group_label);
    d->group_first = calloc(ng, sizeof *d->group_first);
    int bad = !d->name || !d->status || !d->error || !d->group || !d->gstats || !d->group_label ||
              !d->group_first;
    for (int v = 0; v < SD_VARS && !bad; ++v) {
        d->var[v] = malloc(n * sizeof(double));
        bad = !d->var[v];
        for (size_t c = 0; !bad && c < n; ++c) {
            d->var[v][c] = NAN;
        }
    }
    for (size_t c = 0; !bad && c < n; ++c) {
        d->status[c] = SD_MISSING;
    }
    return bad ? -1 : 0;
}

void sd_free(SweepData* d) {
    free(d->name);
    free(d->status);
    free(d->error);
    free(d->group);
    free(d->gstats);
    free(d->group_label);
    free(d->group_first);
    for (int v = 0; v < SD_VARS; ++v) {
        free(d->var[v]);
    }
    for (int i = 0; i < d->coord_count; ++i) {
        free(d->coord[i].number);
        free(d->coord[i].text);
    }
    for (int v = 0; v < SD_PVARS; ++v) {
        free(d->pvar[v]);
    }
    for (int v = 0; v < SD_SVARS; ++v) {
        free(d->svar[v]);
    }
    for (int v = 0; v < 2 * SD_QUANTITIES; ++v) {
        free(d->bmax[v]);
    }
    memset(d, 0, sizeof *d);
}

int sd_from_sweep(SweepData* d, const fbSweep* s) {
    int values[FB_SWEEP_MAX_AXES];
    /* One coordinate per key of each axis. */
    for (int a = 0; a < fb_sweep_axis_count(s); ++a) {
        for (int k = 0; k < fb_sweep_axis_key_count(s, a) && d->coord_count < SD_MAX_COORDS; ++k) {
            SdCoord* co = &d->coord[d->coord_count++];
            snprintf(co->key, sizeof co->key, "%s", fb_sweep_axis_key(s, a, k));
            snprintf(co->axis, sizeof co->axis, "%s", fb_sweep_axis_name(s, a));
            memcpy(co->name, co->key, sizeof co->name);
            for (char* p = co->name; *p; ++p) {
                *p = *p == '.' || *p == '[' || *p == ']' ? '_' : *p;
            }
            co->is_seed = a == fb_sweep_seed_axis(s);
            co->numeric = 1;
            for (int i = 0; i < fb_sweep_axis_size(s, a); ++i) {
                co->numeric &= isfinite(fb_sweep_value_number(s, a, i, k)) != 0;
            }
            co->number = calloc((size_t)d->cases, sizeof *co->number);
            co->text = calloc((size_t)d->cases, sizeof *co->text);
            if (!co->number || !co->text) {
                return -1;
            }
        }
    }

    /* Per case: name, group and the values of every coordinate. */
    for (long c = 0; c < d->cases; ++c) {
        fb_sweep_case_name(s, c, d->name[c], sizeof d->name[c]);
        d->group[c] = fb_sweep_group_of(s, c);
        fb_sweep_case_values(s, c, values);
        int i = 0;
        for (int a = 0; a < fb_sweep_axis_count(s); ++a) {
            for (int k = 0; k < fb_sweep_axis_key_count(s, a) && i < d->coord_count; ++k, ++i) {
                d->coord[i].number[c] = fb_sweep_value_number(s, a, values[a], k);
                if (d->coord[i].numeric) {
                    snprintf(d->coord[i].text[c], SD_TEXT, "%.15g", d->coord[i].number[c]);
                } else {
                    snprintf(d->coord[i].text[c], SD_TEXT, "%s",
                             fb_sweep_value_text(s, a, values[a], k));
                }
            }
        }
    }
    return 0;
}

/* Reads a whole small file; NULL when it cannot. */
static char* read_text(const char* path, size_t* length) {
    FILE* f = fopen(path, "rb");
    if (!f) {
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char* buf = malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) {
            break;
        }
        if (n + 1 == cap) {
            char* bigger = realloc(buf, cap * 2);
            if (!bigger) {
                free(buf);
                buf = NULL;
            }
            buf = bigger;
            cap *= 2;
        }
    }
    fclose(f);
    if (buf) {
        buf[n] = '\0';
        *length = n;
    }
    return buf;
}

/* Case c of a bridge sweep from its summary (the baseline is inside it). */
static void read_bridge_case(SweepData* d, long c, const fbRunnerSummary* s) {
    if (!s->has_baseline || s->pontoon_count > d->pontoons || s->station_count > d->stations) {
        d->status[c] = SD_FAILED;
        snprintf(d->error[c], sizeof d->error[c], "%s",
                 !s->has_baseline
                     ? "the summary has no baseline"
                     : "the summary has more pontoons or stations than the sweep's cases");
        return;
    }
    d->status[c] = SD_FINISHED;
    d->error[c][0] = '\0';

    /* Per pontoon, with and without deck loads; the case's events summed over the pontoons and
     * the times of its largest H and Fz. */
    double events[2] = {0.0, 0.0}, duration[2] = {0.0, 0.0}, hmax = -INFINITY, fzmin = INFINITY;
    double hmax_t = NAN, fzmin_t = NAN;
    for (int p = 0; p < s->pontoon_count; ++p) {
        size_t i = (size_t)c * d->pontoons + p;
        d->pvar[SD_PV_S][i] = s->pontoons[p].s;
        for (int b = 0; b < 2; ++b) {
            const fbBridgeSummaryPontoon* q = b ? &s->baseline_pontoons[p] : &s->pontoons[p];
            double* const* v = d->pvar + (b ? SD_PV_BASE : 0);
            v[SD_PV_EXCEEDANCE_COUNT][i] = q->exceedance_count;
            v[SD_PV_EXCEEDANCE_DURATION][i] = q->exceedance_duration;
            v[SD_PV_H_MAX][i] = q->H_max;
            v[SD_PV_H_MAX_T][i] = q->H_max_t;
            v[SD_PV_FZ_MIN][i] = q->Fz_min;
            v[SD_PV_FZ_MIN_T][i] = q->Fz_min_t;
            for (int k = 0; k < 6; ++k) {
                const double st[SD_STATS] = {q->min[k], q->max[k], q->mean[k], q->std[k]};
                for (int m = 0; m < SD_STATS; ++m) {
                    v[SD_PV_ETA + SD_STATS * k + m][i] = st[m];
                }
            }
            events[b] += q->exceedance_count;
            duration[b] += q->exceedance_duration;
        }
        if (s->pontoons[p].exceedance_count > 0 && s->pontoons[p].H_max > hmax) {
            hmax = s->pontoons[p].H_max;
            hmax_t = s->pontoons[p].H_max_t;
        }
        if (s->pontoons[p].exceedance_count > 0 && s->pontoons[p].Fz_min < fzmin) {
            fzmin = s->pontoons[p].Fz_min;
            fzmin_t = s->pontoons[p].Fz_min_t;
        }
    }
    for (int k = 0; k < s->station_count; ++k) {
        size_t i = (size_t)c * d->stations + k;
        d->svar[SD_SV_S][i] = s->stations[k].s;
        for (int m = 0; m < 4; ++m) {
            d->svar[SD_SV_ABSMAX + m][i] = s->stations[k].absmax[m];
            d->svar[SD_SV_BASE + m][i] = s->baseline_stations[k].absmax[m];
        }
    }
    d->var[SD_EV_DURATION][c] = s->duration;
    d->var[SD_EV_EXCEEDANCE_COUNT][c] = events[0];
    d->var[SD_EV_EXCEEDANCE_DURATION][c] = duration[0];
    d->var[SD_EV_H_MAX_T][c] = hmax_t;
    d->var[SD_EV_FZ_MIN_T][c] = fzmin_t;
    d->var[SD_EV_UNCONVERGED][c] = (double)s->unconverged_steps;
    d->var[SD_EV_BASE_EXCEEDANCE_COUNT][c] = events[1];
    d->var[SD_EV_BASE_EXCEEDANCE_DURATION][c] = duration[1];
    sd_bridge_derive(d, c);
}

/* Case c of a pontoon sweep in `dir` from its summary and the baseline's own summary
 * (baseline.json beside summary.json). */
static void read_pontoon_case(SweepData* d, long c, const fbRunnerSummary* r, const char* dir) {
    char path[2048], msg[512];
    size_t len = 0;
    const fbRunSummary* s = r->pontoon;
    fbRunnerSummary* base = NULL;
    fbStatus st = FB_OK;
    snprintf(path, sizeof path, "%s/cases/%s/baseline.json", dir, d->name[c]);
    char* text = read_text(path, &len);
    const int found = text != NULL;
    if (found) {
        st = fb_runner_summary_read(text, len, path, &base, msg, sizeof msg);
        free(text);
    }
    if (st != FB_OK || !found || !base->pontoon) {
        d->status[c] = SD_FAILED;
        snprintf(d->error[c], sizeof d->error[c], "%s",
                 st != FB_OK ? msg
                 : !found    ? "baseline.json is missing"
                             : "baseline.json is a bridge's summary");
        fb_runner_summary_destroy(base);
        return;
    }
    const fbRunSummary* b = base->pontoon;
    d->status[c] = SD_FINISHED;
    d->error[c][0] = '\0';
    for (int ch = 0; ch < FB_RUN_CHANNELS; ++ch) {
        const double* w[SD_STATS] = {s->min, s->max, s->mean, s->std};
        const double* o[SD_STATS] = {s->baseline_min, s->baseline_max, s->baseline_mean,
                                     s->baseline_std};
        for (int k = 0; k < SD_STATS; ++k) {
            d->var[sd_channel_var(ch, k, 0)][c] = w[k][ch];
            d->var[sd_channel_var(ch, k, 1)][c] = s->has_baseline ? o[k][ch] : NAN;
        }
    }
    d->var[SD_EV_DURATION][c] = s->duration;
    d->var[SD_EV_EXCEEDANCE_COUNT][c] = s->exceedance_count;
    d->var[SD_EV_EXCEEDANCE_DURATION][c] = s->exceedance_duration;
    d->var[SD_EV_H_MAX_T][c] = s->H_max_t;
    d->var[SD_EV_FZ_MIN_T][c] = s->Fz_min_t;
    d->var[SD_EV_SUBMERGED_COUNT][c] = s->submerged_count;
    d->var[SD_EV_SUBMERGED_DURATION][c] = s->submerged_duration;
    d->var[SD_EV_CLEARANCE_MIN_T][c] = s->clearance_min_t;
    d->var[SD_EV_UNCONVERGED][c] = (double)s->unconverged_steps;
    d->var[SD_EV_CUT_CELL][c] = (double)s->cut_cell_steps;
    d->var[SD_EV_BASE_EXCEEDANCE_COUNT][c] = b->exceedance_count;
    d->var[SD_EV_BASE_EXCEEDANCE_DURATION][c] = b->exceedance_duration;
    d->var[SD_EV_BASE_SUBMERGED_COUNT][c] = b->submerged_count;
    fb_runner_summary_destroy(base);
}

void sd_read_case(SweepData* d, long c, const char* dir) {
    char path[2048], msg[512];
    size_t len = 0;
    d->status[c] = SD_MISSING;

    /* A failure recorded. */
    snprintf(path, sizeof path, "%s/cases/%s/error.txt", dir, d->name[c]);
    char* text = read_text(path, &len);
    if (text) {
        d->status[c] = SD_FAILED;
        while (len > 0 && (text[len - 1] == '\n' || text[len - 1] == '\r')) {
            text[--len] = '\0';
        }
        snprintf(d->error[c], sizeof d->error[c], "%s", text);
        free(text);
    }

    /* The summary (with the baseline's channels) and the baseline's own summary. */
    snprintf(path, sizeof path, "%s/cases/%s/summary.json", dir, d->name[c]);
    text = read_text(path, &len);
    if (!text) {
        return;
    }
    /* One reader for either kind; a summary of the other kind than the sweep's fails the case. */
    fbRunnerSummary* s = NULL;
    fbStatus st = fb_runner_summary_read(text, len, path, &s, msg, sizeof msg);
    free(text);
    if (st != FB_OK) {
        d->status[c] = SD_FAILED;
        snprintf(d->error[c], sizeof d->error[c], "%s", msg);
    } else if ((s->pontoon != NULL) == (d->bridge != 0)) {
        d->status[c] = SD_FAILED;
        snprintf(d->error[c], sizeof d->error[c], "the summary is a %s's, the sweep's cases are %s",
                 s->pontoon ? "pontoon" : "bridge", d->bridge ? "bridges" : "pontoons");
    } else if (d->bridge) {
        read_bridge_case(d, c, s);
    } else {
        read_pontoon_case(d, c, s, dir);
    }
    fb_runner_summary_destroy(s);
}

/* ---- Statistics ------------------------------------------------------------------------ */

void sd_compute_stats(SweepData* d) {
    double* x = malloc((size_t)(d->cases > 0 ? d->cases : 1) * sizeof *x);
    if (!x) {
        return;
    }
    for (long g = 0; g < d->groups; ++g) {
        /* The group's label from its first case's non-seed coordinates. */
        long first = -1;
        for (long c = 0; c < d->cases && first < 0; ++c) {
            first = d->group[c] == g ? c : -1;
        }
        d->group_first[g] = first;
        size_t len = 0;
        d->group_label[g][0] = '\0';
        for (int i = 0; i < d->coord_count && first >= 0; ++i) {
            if (d->coord[i].is_seed) {
                continue;
            }
            int w = snprintf(d->group_label[g] + len, sizeof d->group_label[g] - len, "%s%s=%s",
                             len ? " " : "", d->coord[i].key, d->coord[i].text[first]);
            len = w > 0 && len + (size_t)w < sizeof d->group_label[g] ? len + (size_t)w : len;
        }
        if (len == 0) {
            snprintf(d->group_label[g], sizeof d->group_label[g], "all");
        }

        /* Per quantity and variant: the maxima of the finished cases of the group. */
        for (int q = 0; q < SD_QUANTITIES; ++q) {
            for (int variant = 0; variant < 2; ++variant) {
                SdGroupStats* gs = sd_gstats(d, g, q, variant);
                int n = 0;
                double count = 0.0, duration = 0.0;
                for (long c = 0; c < d->cases; ++c) {
                    if (d->group[c] != g || d->status[c] != SD_FINISHED) {
                        continue;
                    }
                    double m = sd_case_maximum(d, c, q, variant);
                    if (isfinite(m)) {
                        x[n++] = m;
                    }
                    count +=
                        d->var[variant ? SD_EV_BASE_EXCEEDANCE_COUNT : SD_EV_EXCEEDANCE_COUNT][c];
                    duration += d->var[SD_EV_DURATION][c];
                }
                for (int k = 0; k < SD_GSTATS; ++k) {
                    gs->v[k] = NAN;
                }
                gs->v[0] = n;
                if (n >= 1) {
                    double mean = 0.0, m2 = 0.0;
                    for (int i = 0; i < n; ++i) {
                        double dd = x[i] - mean;
                        mean += dd / (i + 1);
                        m2 += dd * (x[i] - mean);
                    }
                    gs->v[1] = mean;
                    gs->v[2] = n > 1 ? sqrt(m2 / (n - 1)) : NAN;
                }
                fbGumbel mom, ml;
                if (fb_gumbel_fit_moments(x, n, &mom) == FB_OK) {
                    gs->v[3] = mom.mu;
                    gs->v[4] = mom.beta;
                    gs->v[12] = fb_gumbel_fractile(mom.mu, mom.beta, 0.9);
                }
                if (fb_gumbel_fit_ml(x, n, &ml) == FB_OK) {
                    gs->v[5] = ml.mu;
                    gs->v[6] = ml.se_mu;
                    gs->v[7] = ml.beta;
                    gs->v[8] = ml.se_beta;
                    gs->v[9] = fb_gumbel_fractile(ml.mu, ml.beta, 0.9);
                    fb_gumbel_fractile_band(&ml, 0.9, 0.9, &gs->v[10], &gs->v[11]);
                }
                double rate, se;
                fb_event_rate(count, duration, &rate, &se);
                gs->v[13] = rate * 3600.0;
                gs->v[14] = se * 3600.0;
            }
        }
    }
    free(x);
}

/* ---- Tables ---------------------------------------------------------------------------- */

int sd_make_dirs(const char* path) {
    char buf[1024];
    size_t n = strlen(path);
    if (n == 0 || n >= sizeof buf) {
        return -1;
    }
    memcpy(buf, path, n + 1);
    for (size_t i = 1; i <= n; ++i) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char saved = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                return -1;
            }
            buf[i] = saved;
        }
    }
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode) ? 0 : -1;
}

/* A CSV number: 10 significant digits, empty for NaN. */
static void csv_number(FILE* f, double v) {
    if (isfinite(v)) {
        fprintf(f, ",%.10g", v);
    } else {
        fputs(",", f);
    }
}

/* A CSV text field, quoted when it holds a comma or a quote. */
static void csv_text(FILE* f, const char* t, int first) {
    if (!first) {
        fputc(',', f);
    }
    if (strpbrk(t, ",\"\n")) {
        fputc('"', f);
        for (; *t; ++t) {
            if (*t == '"') {
                fputc('"', f);
            }
            fputc(*t == '\n' ? ' ' : *t, f);
        }
        fputc('"', f);
    } else {
        fputs(t, f);
    }
}

static const char* const status_names[] = {"finished", "failed", "missing"};

static int commit(fbAtomicFile* file) {
    char msg[512];
    if (fb_atomic_commit(file, msg, sizeof msg) != FB_OK) {
        cli_error_here("%s", msg);
        return -1;
    }
    return 0;
}

int sd_write_cases_csv(const SweepData* d, const char* path) {
    fbAtomicFile file;
    char msg[512];
    if (fb_atomic_open(&file, path, msg, sizeof msg) != FB_OK) {
        cli_error_here("%s", msg);
        return -1;
    }
    FILE* f = file.stream;

    /* Header: the case, its axis values, status, then the main statistics. */
    fputs("case", f);
    for (int i = 0; i < d->coord_count; ++i) {
        csv_text(f, d->coord[i].key, 0);
    }
    fputs(",status", f);
    for (int q = 0; q < SD_QUANTITIES; ++q) {
        fprintf(f, ",%s_max", sd_quantity(d, q)->name);
    }
    fputs(",exceedance_count,exceedance_duration", f);
    for (int q = 0; q < SD_QUANTITIES; ++q) {
        fprintf(f, ",baseline_%s_max", sd_quantity(d, q)->name);
    }
    fputs(",baseline_exceedance_count\n", f);

    /* One row per case. */
    for (long c = 0; c < d->cases; ++c) {
        csv_text(f, d->name[c], 1);
        for (int i = 0; i < d->coord_count; ++i) {
            csv_text(f, d->coord[i].text[c], 0);
        }
        fprintf(f, ",%s", status_names[d->status[c]]);
        for (int q = 0; q < SD_QUANTITIES; ++q) {
            csv_number(f, sd_case_maximum(d, c, q, 0));
        }
        csv_number(f, d->var[SD_EV_EXCEEDANCE_COUNT][c]);
        csv_number(f, d->var[SD_EV_EXCEEDANCE_DURATION][c]);
        for (int q = 0; q < SD_QUANTITIES; ++q) {
            csv_number(f, sd_case_maximum(d, c, q, 1));
        }
        csv_number(f, d->var[SD_EV_BASE_EXCEEDANCE_COUNT][c]);
        fputc('\n', f);
    }
    return commit(&file);
}

/* The finished cases of group g whose maximum of quantity q (variant 0 with deck loads, 1
 * without) is zero, their number in *n. */
static long zero_maxima(const SweepData* d, long g, int q, int variant, long* n) {
    long zero = 0;
    *n = 0;
    for (long c = 0; c < d->cases; ++c) {
        if (d->group[c] == g && d->status[c] == SD_FINISHED) {
            double m = sd_case_maximum(d, c, q, variant);
            ++*n;
            zero += m == 0.0;
        }
    }
    return zero;
}

int sd_mostly_zero(const SweepData* d, long g, int q, int variant) {
    long n = 0, zero = zero_maxima(d, g, q, variant, &n);
    return n > 0 && 2 * zero > n && zero < n;
}

int sd_write_statistics_csv(const SweepData* d, const char* path) {
    fbAtomicFile file;
    char msg[512];
    if (fb_atomic_open(&file, path, msg, sizeof msg) != FB_OK) {
        cli_error_here("%s", msg);
        return -1;
    }
    FILE* f = file.stream;
    fputs("group", f);
    for (int i = 0; i < d->coord_count; ++i) {
        if (!d->coord[i].is_seed) {
            csv_text(f, d->coord[i].key, 0);
        }
    }
    fputs(",quantity,units,deck_loads", f);
    for (int k = 0; k < SD_GSTATS; ++k) {
        fprintf(f, ",%s", gstat_names[k]);
    }
    /* The caveat of the printed table's '*': how many maxima are zero, and whether most are. */
    fputs(",zero_maxima,mostly_zero\n", f);
    for (long g = 0; g < d->groups; ++g) {
        for (int q = 0; q < SD_QUANTITIES; ++q) {
            for (int variant = 0; variant < 2; ++variant) {
                fprintf(f, "%ld", g);
                for (int i = 0; i < d->coord_count; ++i) {
                    if (!d->coord[i].is_seed) {
                        csv_text(f,
                                 d->group_first[g] >= 0 ? d->coord[i].text[d->group_first[g]] : "",
                                 0);
                    }
                }
                fprintf(f, ",%s,%s,%s", sd_quantity(d, q)->name, sd_quantity(d, q)->units,
                        variant ? "without" : "with");
                const SdGroupStats* gs = sd_gstats(d, g, q, variant);
                for (int k = 0; k < SD_GSTATS; ++k) {
                    csv_number(f, gs->v[k]);
                }
                long n = 0, zero = zero_maxima(d, g, q, variant, &n);
                fprintf(f, ",%ld,%d\n", zero, sd_mostly_zero(d, g, q, variant));
            }
        }
    }
    return commit(&file);
}

void sd_print_table(const SweepData* d, FILE* out) {
    long finished = 0, failed = 0;
    for (long c = 0; c < d->cases; ++c) {
        finished += d->status[c] == SD_FINISHED;
        failed += d->status[c] == SD_FAILED;
    }
    fprintf(out, "%ld case%s: %ld finished, %ld failed, %ld missing; %ld group%s of seeds\n\n",
            d->cases, d->cases == 1 ? "" : "s", finished, failed, d->cases - finished - failed,
            d->groups, d->groups == 1 ? "" : "s");

    /* The group column as wide as the longest label (whole labels: model.alpha=1 and
     * model.alpha=1. must be told apart). */
    int width = 40;
    for (long g = 0; g < d->groups; ++g) {
        int n = (int)strlen(d->group_label[g]);
        width = n > width ? n : width;
    }
    fprintf(out, "  %-*s %-9s %3s %12s %25s %12s %7s\n", width, "group", "quantity", "n",
            "p90 (ML)", "90 % band", "without", "ratio");
    int zeros = 0;
    for (long g = 0; g < d->groups; ++g) {
        for (int q = 0; q < SD_QUANTITIES; ++q) {
            const SdGroupStats* w = sd_gstats(d, g, q, 0);
            const SdGroupStats* o = sd_gstats(d, g, q, 1);
            char band[64];
            int z = sd_mostly_zero(d, g, q, 0);
            zeros |= z;
            snprintf(band, sizeof band, "[%.4g, %.4g]", w->v[10], w->v[11]);
            fprintf(out, "  %-*s %-9s %3.0f %12.5g %25s %12.5g %7.3f%s\n", width,
                    q == 0 ? d->group_label[g] : "", sd_quantity(d, q)->name, w->v[0], w->v[9],
                    band, o->v[9], o->v[9] != 0.0 ? w->v[9] / o->v[9] : NAN, z ? " *" : "");
        }
        const SdGroupStats* w = sd_gstats(d, g, 0, 0);
        const SdGroupStats* o = sd_gstats(d, g, 0, 1);
        fprintf(out, "  %-*s exceedance events per hour: %.4g +- %.2g (without deck loads %.4g)\n",
                width, "", w->v[13], w->v[14], o->v[13]);
    }
    if (zeros) {
        fprintf(out, "\n  *: most of the group's maxima are zero (no exceedance in most seeds): "
                     "its Gumbel fit rests on the few\n     that are not; read it with caution "
                     "(longer runs or more seeds)\n");
    }
    int unfitted = 0;
    for (long g = 0; g < d->groups; ++g) {
        for (int q = 0; q < SD_QUANTITIES; ++q) {
            unfitted |= isnan(sd_gstats(d, g, q, 0)->v[9]) || isnan(sd_gstats(d, g, q, 1)->v[9]);
        }
    }
    if (unfitted) {
        fprintf(out, "\n  nan: no Gumbel fit, for fewer than two finished seeds or maxima all "
                     "equal (no exceedance in any seed)\n");
    }
}
