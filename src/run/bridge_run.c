/* A prepared run of a bridge case, its channels, statistics and summary (bridge_run.h). */
#include <freeboard/waves_io.h>
#include <freeboard/bridge_run.h>
#include <freeboard/run.h>
#include "bridge_run_private.h"

#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_private.h"
#include "summary_json.h"
#include "timeloop.h"
#include "yamltree.h"

struct fbBridgeRun {
    fbCaseDef def; /* resolved */
    fbWaveTables* tables;
    fbWaves* waves;
    fbBridgeSim* model;  /* the one in memory: with deck loads (variant 0) or without (1) */
    int variant;         /* of the model in memory; -1: none */
    fbBridgeSim* beside; /* the baseline's model built beside the other (fb_bridge_run_prepare) */
    int pontoon_count, station_count;
    double* pontoon_s;          /* arc length of each pontoon [m] */
    unsigned char* pontoon_swe; /* 1 for each pontoon with the shallow-water deck model */
    fbBridgeStation* stations;  /* station_count */
    fbRunFiles files;           /* hydro.coefficients and hydro.wamit */
};

/* Each pontoon channel as the single pontoon's channel it is (run.h, FB_RUN_CH_*): one set of
 * names, units and values for both kinds. */
static const int pontoon_channel_of[FB_BRIDGE_PONTOON_CHANNELS] = {
    [FB_BRIDGE_P_ZETA] = FB_RUN_CH_ZETA,         [FB_BRIDGE_P_ETA1] = FB_RUN_CH_ETA1,
    [FB_BRIDGE_P_ETA1 + 1] = FB_RUN_CH_ETA1 + 1, [FB_BRIDGE_P_ETA1 + 2] = FB_RUN_CH_ETA1 + 2,
    [FB_BRIDGE_P_ETA1 + 3] = FB_RUN_CH_ETA1 + 3, [FB_BRIDGE_P_ETA1 + 4] = FB_RUN_CH_ETA1 + 4,
    [FB_BRIDGE_P_ETA1 + 5] = FB_RUN_CH_ETA1 + 5, [FB_BRIDGE_P_CHI_MAX] = FB_RUN_CH_CHI_MAX,
    [FB_BRIDGE_P_H_MAX] = FB_RUN_CH_H_MAX,       [FB_BRIDGE_P_WET_CELLS] = FB_RUN_CH_WET_CELLS,
    [FB_BRIDGE_P_FZ_DECK] = FB_RUN_CH_FZ_DECK,   [FB_BRIDGE_P_MX_DECK] = FB_RUN_CH_MX_DECK,
    [FB_BRIDGE_P_MY_DECK] = FB_RUN_CH_MY_DECK};
static const char* const station_channels[FB_BRIDGE_STATION_CHANNELS] = {"N", "T", "My", "Mz"};

const char* fb_bridge_pontoon_channel_name(int c) {
    return c >= 0 && c < FB_BRIDGE_PONTOON_CHANNELS ? fb_run_channel_name(pontoon_channel_of[c])
                                                    : NULL;
}

const char* fb_bridge_station_channel_name(int c) {
    return c >= 0 && c < FB_BRIDGE_STATION_CHANNELS ? station_channels[c] : NULL;
}

/* ---- The prepared run ------------------------------------------------------------------- */

void fb_bridge_run_destroy(fbBridgeRun* run) {
    if (!run) {
        return;
    }
    fb_bridge_sim_destroy(run->beside);
    fb_bridge_sim_destroy(run->model);
    free(run->pontoon_s);
    free(run->pontoon_swe);
    fb_waves_destroy(run->waves);
    fb_wave_tables_destroy(run->tables);
    free(run->stations);
    fb_run_files_free(&run->files);
    free(run);
}

/* The girder stations: the case's list, or one at each pontoon. */
static fbStatus place_stations(fbBridgeRun* r, char* msg, size_t msg_size) {
    const fbBridge* bridge = fb_bridge_sim_bridge(r->model);
    const fbBridgeSimDef* b = &r->def.bridge;
    int n = b->force_station_count > 0 ? b->force_station_count : r->pontoon_count;
    r->stations = calloc((size_t)n, sizeof *r->stations);
    if (!r->stations) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the girder stations");
    }
    r->station_count = n;
    for (int i = 0; i < n; ++i) {
        if (b->force_station_count == 0) {
            r->stations[i] = fb_bridge_station_at_pontoon(bridge, i);
        } else if (fb_bridge_station_locate(bridge, b->force_stations[i], &r->stations[i]) !=
                   FB_OK) {
            snprintf(msg, msg_size,
                     "bridge.force_stations: item %d (%g m) must lie on the girder, 0 to %g m "
                     "from its start",
                     i + 1, b->force_stations[i], b->bridge.length);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* Builds the model of a variant (0 with deck loads as the case says, 1 without) in place of the
 * one in memory. */
static fbStatus build_model(fbBridgeRun* r, int variant, char* msg, size_t msg_size) {
    fbCaseDef* d = &r->def;
    fbSimDef sdef = d->sim;
    if (variant) {
        sdef.deck = FB_DECK_OFF;
    }
    /* The new model takes the old one's wave-channel tables (the same channels: deck loads
     * change nothing in them) before the old one goes. */
    fbBridgeSim* model = NULL;
    fbStatus st =
        fb_bridge_sim_create_like(&d->bridge, &d->pontoon, &d->deck, &d->model, &d->water, &d->body,
                                  &sdef, r->waves, r->model, &model, msg, msg_size);
    fb_bridge_sim_destroy(r->model);
    r->model = model;
    r->variant = st == FB_OK ? variant : -1;
    return st;
}

fbStatus fb_bridge_run_prepare(fbBridgeRun* r, char* msg, size_t msg_size) {
    if (r->beside) {
        return FB_OK;
    }
    if (r->variant != 0) {
        fbStatus st = build_model(r, 0, msg, msg_size);
        if (st != FB_OK) {
            return st;
        }
    }
    fbCaseDef* d = &r->def;
    fbSimDef sdef = d->sim;
    sdef.deck = FB_DECK_OFF;
    return fb_bridge_sim_create_like(&d->bridge, &d->pontoon, &d->deck, &d->model, &d->water,
                                     &d->body, &sdef, r->waves, r->model, &r->beside, msg,
                                     msg_size);
}

fbStatus fb_bridge_run_create(const fbCaseDef* def, const char* case_path, fbBridgeRun** out,
                              char* msg, size_t msg_size, char* warnings, size_t warnings_size) {
    *out = NULL;
    if (warnings && warnings_size) {
        warnings[0] = '\0';
    }
    if (def->bridge.bridge.pontoon_count <= 0) {
        snprintf(msg, msg_size, "bridge.pontoons: not a bridge case (give bridge.pontoons > 0)");
        return FB_ERR_INVALID;
    }
    fbStatus st = fb_case_validate(def, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbBridgeRun* r = calloc(1, sizeof *r);
    if (!r) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge run");
    }
    r->def = *def;
    r->variant = -1;
    fbCaseDef* d = &r->def;

    /* The bridge's automatic values; nu: table's period from the sea state, its heading per
     * pontoon relative to the pontoon's own long axis (bridge_sim); one build-up. */
    fb_case_resolve_bridge(d);
    int heading_auto = isnan(d->model.nu_heading);
    fb_case_resolve_nu(d);
    if (heading_auto) {
        d->bridge.nu_sea_direction = d->model.nu_heading + d->sim.heading;
        d->model.nu_heading = NAN;
    }
    d->waves.ramp = d->sim.ramp;

    /* The files named absolutely (case.resolved.yml names the same files from anywhere); the
     * wave field and the model with deck loads; the pontoons and the girder stations. */
    st = fb_run_absolute_paths(d, case_path, msg, msg_size);
    if (st == FB_OK) {
        st = fb_wave_tables_load(&d->waves, case_path, &r->tables, msg, msg_size);
    }
    if (st == FB_OK) {
        st = fb_waves_create(&d->waves, d->water.gravity, d->sim.duration, d->sim.ramp, &r->waves,
                             msg, msg_size);
    }
    if (st == FB_OK && warnings && warnings_size) {
        fb_waves_warnings(r->waves, warnings, warnings_size);
    }
    /* A coefficient file and WAMIT data, as for one pontoon (with hydro.radiation_memory each
     * pontoon carries its own convolution). */
    if (st == FB_OK) {
        st = fb_run_load_files(d, case_path, &r->files, msg, msg_size);
    }
    if (st == FB_OK) {
        st = build_model(r, 0, msg, msg_size);
    }
    if (st == FB_OK) {
        st = fb_bridge_run_check_balance(r->model, d->pontoon.draft, d->pontoon.freeboard, NULL,
                                         msg, msg_size);
    }
    /* body.mass 0 stays in the resolved case: each pontoon's mass is its displaced mass less its
     * own share of the girder's (fb_bridge_sim_create), not one number. */
    if (st == FB_OK) {
        const fbBridge* bridge = fb_bridge_sim_bridge(r->model);
        r->pontoon_count = fb_bridge_sim_pontoon_count(r->model);
        r->pontoon_s = malloc((size_t)r->pontoon_count * sizeof *r->pontoon_s);
        r->pontoon_swe = malloc((size_t)r->pontoon_count);
        st = r->pontoon_s && r->pontoon_swe
                 ? FB_OK
                 : fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge run");
        for (int p = 0; st == FB_OK && p < r->pontoon_count; ++p) {
            r->pontoon_s[p] = bridge->pontoons[p].station;
            r->pontoon_swe[p] =
                fb_bridge_pontoon_deck_model(&d->bridge, &d->model, p).flow == FB_DECK_SWE;
        }
    }
    if (st == FB_OK) {
        st = place_stations(r, msg, msg_size);
    }
    if (st != FB_OK) {
        fb_bridge_run_destroy(r);
        return st;
    }
    *out = r;
    return FB_OK;
}

const fbCaseDef* fb_bridge_run_case(const fbBridgeRun* run) {
    return &run->def;
}

const fbBridgeSim* fb_bridge_run_sim(const fbBridgeRun* run) {
    return run->variant == 0 ? run->model : NULL;
}

double fb_bridge_run_pontoon_station(const fbBridgeRun* run, int p) {
    return run->pontoon_s[p];
}

fbDeckFlow fb_bridge_run_pontoon_deck(const fbBridgeRun* run, int p) {
    return run->pontoon_swe[p] ? FB_DECK_SWE : FB_DECK_CELLS;
}

int fb_bridge_run_pontoon_count(const fbBridgeRun* run) {
    return run->pontoon_count;
}

int fb_bridge_run_station_count(const fbBridgeRun* run) {
    return run->station_count;
}

int fb_bridge_run_channel_count(const fbBridgeRun* run) {
    return FB_BRIDGE_PONTOON_CHANNELS * run->pontoon_count +
           FB_BRIDGE_STATION_CHANNELS * run->station_count;
}

const fbBridgeStation* fb_bridge_run_station(const fbBridgeRun* run, int i) {
    return &run->stations[i];
}

const char* fb_bridge_run_channel_name(const fbBridgeRun* run, int c, char* buf, size_t size) {
    int np = FB_BRIDGE_PONTOON_CHANNELS * run->pontoon_count;
    if (c < np) {
        snprintf(buf, size, "p%02d_%s", c / FB_BRIDGE_PONTOON_CHANNELS + 1,
                 fb_bridge_pontoon_channel_name(c % FB_BRIDGE_PONTOON_CHANNELS));
    } else {
        c -= np;
        snprintf(buf, size, "s%02d_%s", c / FB_BRIDGE_STATION_CHANNELS + 1,
                 station_channels[c % FB_BRIDGE_STATION_CHANNELS]);
    }
    return buf;
}

/* Long names of the pontoon channels (their names and units are the single pontoon's), units
 * and long names of the station channels. */
static const char* const pontoon_long_names[FB_BRIDGE_PONTOON_CHANNELS] = {
    "incident wave elevation at the pontoon's body origin",
    "surge of the pontoon (body frame)",
    "sway of the pontoon (body frame)",
    "heave of the pontoon",
    "roll of the pontoon (right-handed about its body x axis)",
    "pitch of the pontoon (right-handed about its body y axis)",
    "yaw of the pontoon",
    "largest upwell over the pontoon's deck cells (memo eq. 3)",
    "largest freeboard exceedance over the pontoon's deck cells (memo eq. 5)",
    "deck cells with water on deck",
    "water-on-deck heave force, z up (memo eq. 8)",
    "water-on-deck roll moment (memo eq. 8, body frame)",
    "water-on-deck pitch moment (body frame)"};
static const char* const station_units[FB_BRIDGE_STATION_CHANNELS] = {"N", "N m", "N m", "N m"};
static const char* const station_long_names[FB_BRIDGE_STATION_CHANNELS] = {
    "girder axial force", "girder torsional moment",
    "girder bending moment about the section's horizontal axis",
    "girder bending moment about the section's vertical axis"};

fbStatus fb_bridge_run_layout(const fbBridgeRun* run, fbSeriesLayout** out) {
    fbSeriesLayout* l = NULL;
    fbStatus st = fb_series_layout_create(&l);
    char name[32];
    for (int c = 0; st == FB_OK && c < fb_bridge_run_channel_count(run); ++c) {
        int np = FB_BRIDGE_PONTOON_CHANNELS * run->pontoon_count;
        int station = c >= np;
        int k = station ? (c - np) % FB_BRIDGE_STATION_CHANNELS : c % FB_BRIDGE_PONTOON_CHANNELS;
        int index =
            station ? (c - np) / FB_BRIDGE_STATION_CHANNELS : c / FB_BRIDGE_PONTOON_CHANNELS;
        fbSeriesChannel ch = {fb_bridge_run_channel_name(run, c, name, sizeof name),
                              station ? station_channels[k] : fb_bridge_pontoon_channel_name(k),
                              station ? station_units[k]
                                      : fb_run_channel_unit(pontoon_channel_of[k]),
                              station ? station_long_names[k] : pontoon_long_names[k],
                              station ? FB_SERIES_STATION : FB_SERIES_PONTOON,
                              index};
        st = fb_series_layout_add(l, &ch);
    }
    if (st == FB_OK) {
        st = fb_series_layout_coordinate(l, FB_SERIES_PONTOON, run->pontoon_count, run->pontoon_s);
    }
    double* s = malloc((size_t)(run->station_count + 1) * sizeof *s);
    for (int i = 0; s && i < run->station_count; ++i) {
        s[i] = run->stations[i].s;
    }
    if (st == FB_OK) {
        st = s ? fb_series_layout_coordinate(l, FB_SERIES_STATION, run->station_count, s)
               : FB_ERR_NOMEM;
    }
    free(s);
    if (st != FB_OK) {
        fb_series_layout_destroy(l);
        l = NULL;
    }
    *out = l;
    return st;
}

/* ---- Statistics ------------------------------------------------------------------------- */

void fb_bridge_run_stats_destroy(fbBridgeRunStats* s) {
    if (!s) {
        return;
    }
    free(s->deck);
    free(s->eta);
    free(s->station_max);
    free(s->deck_flow);
    free(s);
}

fbStatus fb_bridge_run_stats_create(const fbBridgeRun* run, fbBridgeRunStats** out) {
    int n = run->pontoon_count, ns = run->station_count;
    fbBridgeRunStats* s = calloc(1, sizeof *s);
    *out = NULL;
    if (!s) {
        return FB_ERR_NOMEM;
    }
    s->pontoon_count = n;
    s->station_count = ns;
    s->deck = calloc((size_t)n, sizeof *s->deck);
    s->eta = calloc((size_t)n * 6, sizeof *s->eta);
    s->station_max = calloc((size_t)ns * FB_BRIDGE_STATION_CHANNELS, sizeof(double));
    s->deck_flow = malloc((size_t)n * 3 * sizeof(double));
    if (!s->deck || !s->eta || !s->station_max || !s->deck_flow) {
        fb_bridge_run_stats_destroy(s);
        return FB_ERR_NOMEM;
    }
    for (int p = 0; p < n; ++p) {
        s->deck_flow[3 * p] = s->deck_flow[3 * p + 1] = s->deck_flow[3 * p + 2] = NAN;
        fb_deck_stats_init(&s->deck[p]);
    }
    fb_channels_init(s->eta, 6 * n);
    *out = s;
    return FB_OK;
}

/* ---- The time loop ---------------------------------------------------------------------- */

/* One row of channels at the state's time, added to the statistics. */
/* fb_run_check_motion for every pontoon (the channel named pNN_). */
static fbStatus check_pontoons(const fbBridgeRun* run, const fbBridgeSim* model,
                               const fbBridgeSimState* st, char* msg, size_t msg_size) {
    for (int p = 0; p < run->pontoon_count; ++p) {
        fbSimSample smp;
        char prefix[16];
        fb_bridge_sim_sample(model, st, p, &smp);
        snprintf(prefix, sizeof prefix, "p%02d_", p + 1);
        fbStatus status = fb_run_check_motion(&smp, run->def.pontoon.draft,
                                              run->def.pontoon.freeboard, prefix, msg, msg_size);
        if (status != FB_OK) {
            return status;
        }
    }
    return FB_OK;
}

static void sample_row(const fbBridgeRun* run, const fbBridgeSim* model, const fbBridgeSimState* st,
                       fbBridgeRunStats* s, double* row) {
    const fbBridge* bridge = fb_bridge_sim_bridge(model);
    double t = fb_bridge_sim_time(st);
    int n = run->pontoon_count;

    /* The pontoons: motions and deck loads in their body frames. */
    for (int p = 0; p < n; ++p) {
        fbSimSample smp;
        fb_bridge_sim_sample(model, st, p, &smp);
        double all[FB_RUN_CHANNELS], *v = row + FB_BRIDGE_PONTOON_CHANNELS * p;
        fb_run_channel_values(&smp, all);
        for (int c = 0; c < FB_BRIDGE_PONTOON_CHANNELS; ++c) {
            v[c] = all[pontoon_channel_of[c]];
        }
        fb_deck_stats_add(&s->deck[p], t, &smp.deck);
        fb_channels_add(&s->eta[6 * p], 6, smp.eta);
    }

    /* The girder's section forces at the stations. */
    const double* u = fb_bridge_sim_displacement(st);
    double* w = row + FB_BRIDGE_PONTOON_CHANNELS * n;
    for (int i = 0; i < run->station_count; ++i) {
        double* v = w + FB_BRIDGE_STATION_CHANNELS * i;
        fb_bridge_station_forces(bridge, &run->stations[i], u, v);
        for (int c = 0; c < FB_BRIDGE_STATION_CHANNELS; ++c) {
            double* mx = &s->station_max[FB_BRIDGE_STATION_CHANNELS * i + c];
            *mx = fabs(v[c]) > *mx ? fabs(v[c]) : *mx;
        }
    }
}

/* The bridge's adapter of the time loop (timeloop.h): a state of the variant's model stepping,
 * a row of channels made at each recorded step and fed to the statistics. */
typedef struct BridgeLoop {
    const fbBridgeRun* run;
    const fbBridgeSim* model;
    fbBridgeRunStats* stats;
    fbBridgeSimState* state;
    double* row;
    int baseline; /* 1: the run without deck loads */
} BridgeLoop;

static fbStatus bridge_step(void* self, char* msg, size_t msg_size) {
    BridgeLoop* l = self;
    return fb_bridge_sim_step(l->model, l->state, msg, msg_size);
}

static double bridge_sample(void* self) {
    return fb_bridge_sim_time(((BridgeLoop*)self)->state);
}

/* The motion is checked on the output grid (build-up included), every pontoon. */
static fbStatus bridge_check(void* self, int on_grid, char* msg, size_t msg_size) {
    BridgeLoop* l = self;
    return on_grid ? check_pontoons(l->run, l->model, l->state, msg, msg_size) : FB_OK;
}

static void bridge_record(void* self, long m, int recorded) {
    BridgeLoop* l = self;
    (void)m;
    if (recorded) {
        sample_row(l->run, l->model, l->state, l->stats, l->row);
    }
}

static const double* bridge_row(void* self) {
    return ((BridgeLoop*)self)->row;
}

static const fbSimState* bridge_pontoon_state(void* self) {
    (void)self;
    return NULL;
}

static const fbBridgeSimState* bridge_bridge_state(void* self) {
    return ((const BridgeLoop*)self)->state;
}

static void bridge_finish(void* self, int complete) {
    BridgeLoop* l = self;
    fbBridgeRunStats* s = l->stats;
    if (complete) {
        for (int p = 0; p < s->pontoon_count; ++p) {
            fb_deck_stats_finish(&s->deck[p]);
        }
        s->unconverged = fb_bridge_sim_unconverged_steps(l->state);
        /* The shallow-water decks' water balance (their water moves with the deck loads). */
        for (int p = 0; p < s->pontoon_count && !l->baseline; ++p) {
            double* f = s->deck_flow + 3 * p;
            fb_bridge_sim_deck_flow(l->model, l->state, p, f, f + 1, f + 2);
        }
    }
}

static void bridge_destroy(void* self) {
    BridgeLoop* l = self;
    if (l) {
        fb_bridge_sim_state_destroy(l->state);
        free(l->row);
        free(l);
    }
}

static const fbTimeLoopOps bridge_ops = {bridge_step,         bridge_sample, bridge_check,
                                         bridge_record,       bridge_row,    bridge_pontoon_state,
                                         bridge_bridge_state, bridge_finish, bridge_destroy};

fbStatus fb_bridge_run_loop_open(fbBridgeRun* run, int baseline, fbBridgeRunStats* s,
                                 fbTimeLoopModel* out, char* msg, size_t msg_size) {
    memset(out, 0, sizeof *out);
    /* The variant's model: the one prepared beside the other, or built in place of the other
     * when that is the one in memory. */
    int variant = baseline ? 1 : 0;
    if (!(baseline && run->beside) && run->variant != variant) {
        fbStatus built = build_model(run, variant, msg, msg_size);
        if (built != FB_OK) {
            return built;
        }
    }
    const fbBridgeSim* model = baseline && run->beside ? run->beside : run->model;
    BridgeLoop* l = calloc(1, sizeof *l);
    if (l) {
        l->row = malloc((size_t)fb_bridge_run_channel_count(run) * sizeof *l->row);
    }
    if (!l || !l->row || fb_bridge_sim_state_create(model, &l->state) != FB_OK) {
        bridge_destroy(l);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge state");
    }
    l->run = run;
    l->model = model;
    l->stats = s;
    l->baseline = baseline;
    out->ops = &bridge_ops;
    out->self = l;
    out->steps = fb_bridge_sim_step_count(model);
    out->stride = fb_bridge_sim_output_stride(model);
    out->dt = fb_bridge_sim_dt(model);
    return FB_OK;
}

const fbBridgeSimState* fb_bridge_run_loop_state(const fbTimeLoopModel* model) {
    return bridge_bridge_state(model->self);
}

/* fb_bridge_run_model's callback through the loop's. */
typedef struct SampleCall {
    fbBridgeRunSampleFn on_sample;
    void* user;
} SampleCall;

static int call_sample(void* user, const fbTimeLoopModel* model, const fbTimeLoopStep* s) {
    const SampleCall* c = user;
    return c->on_sample(c->user, s->t, s->recorded ? bridge_row(model->self) : NULL,
                        fb_bridge_run_loop_state(model), s->step, s->steps);
}

fbStatus fb_bridge_run_model(fbBridgeRun* run, int baseline, fbBridgeRunStats* s,
                             fbBridgeRunSampleFn on_sample, void* user, int* stopped, char* msg,
                             size_t msg_size) {
    if (stopped) {
        *stopped = 0;
    }
    fbTimeLoopModel model;
    fbStatus st = fb_bridge_run_loop_open(run, baseline, s, &model, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    SampleCall call = {on_sample, user};
    return fb_timeloop_run(&model, on_sample ? call_sample : NULL, &call, stopped, msg, msg_size);
}

/* ---- summary.json ----------------------------------------------------------------------- */

static void write_pontoons(FILE* f, const fbBridgeRun* run, const fbBridgeRunStats* s,
                           const char* indent) {
    fprintf(f, "[\n");
    for (int p = 0; p < s->pontoon_count; ++p) {
        fprintf(f, "%s  {\"pontoon\": %d, \"s\": ", indent, p + 1);
        fb_json_number(f, run->pontoon_s[p]);
        fprintf(f, ", \"deck\": \"%s\"", run->pontoon_swe[p] ? "swe" : "cells");
        const double* flow = s->deck_flow + 3 * p;
        if (!isnan(flow[0])) {
            /* The shallow-water deck's balance: inflow - outflow - water on deck at the end. */
            fprintf(f, ", ");
            fb_summary_write_deck_flow(f, flow[0], flow[1], flow[2]);
        }
        fprintf(f, ", \"exceedance\": ");
        fb_summary_write_exceedance(f, &s->deck[p]);
        fprintf(f, ", \"channels\": {");
        for (int d = 0; d < 6; ++d) {
            fprintf(f, "%s", d ? ", " : "");
            fb_summary_write_channel(f, fb_bridge_pontoon_channel_name(FB_BRIDGE_P_ETA1 + d),
                                     &s->eta[6 * p + d]);
        }
        fprintf(f, "}}%s\n", p + 1 < s->pontoon_count ? "," : "");
    }
    fprintf(f, "%s]", indent);
}

static void write_girder(FILE* f, const fbBridgeRun* run, const fbBridgeRunStats* s,
                         const char* indent) {
    fprintf(f, "{\"stations\": [\n");
    for (int i = 0; i < s->station_count; ++i) {
        const double* m = &s->station_max[FB_BRIDGE_STATION_CHANNELS * i];
        fprintf(f, "%s  {\"station\": %d, \"s\": ", indent, i + 1);
        fb_json_number(f, run->stations[i].s);
        for (int c = 0; c < FB_BRIDGE_STATION_CHANNELS; ++c) {
            fprintf(f, ", \"%s_absmax\": ", station_channels[c]);
            fb_json_number(f, m[c]);
        }
        fprintf(f, "}%s\n", i + 1 < s->station_count ? "," : "");
    }
    fprintf(f, "%s]}", indent);
}

fbStatus fb_bridge_run_write_summary(FILE* f, const fbBridgeRun* run, const fbBridgeRunStats* s,
                                     const fbBridgeRunStats* base) {
    fb_summary_write_head(f, &run->def);
    fprintf(f, ",\n  \"pontoons\": ");
    write_pontoons(f, run, s, "  ");
    fprintf(f, ",\n  \"girder\": ");
    write_girder(f, run, s, "  ");
    fprintf(f, ",\n  \"solver\": {\"unconverged_steps\": %ld}", s->unconverged);
    if (run->model) {
        /* Every pontoon carries the first one's memory (the same data). */
        fb_run_write_radiation(f, fb_bridge_sim_pontoon(run->model, 0), "  ");
    }
    if (base) {
        fprintf(f, ",\n  \"baseline\": {\"pontoons\": ");
        write_pontoons(f, run, base, "    ");
        fprintf(f, ",\n    \"girder\": ");
        write_girder(f, run, base, "    ");
        fprintf(f, "}");
    }
    fprintf(f, "\n}\n");
    return ferror(f) ? FB_ERR_IO : FB_OK;
}

/* ---- Reading a summary back ------------------------------------------------------------- */

/* The "pontoons" sequence. */
static fbStatus read_pontoons(const fbYamlNode* seq, fbBridgeSummaryPontoon* out, int* count) {
    if (!seq || seq->kind != FB_YAML_SEQUENCE || seq->count > FB_BRIDGE_MAX_PONTOONS) {
        return FB_ERR_PARSE;
    }
    *count = (int)seq->count;
    for (size_t i = 0; i < seq->count; ++i) {
        const fbYamlNode* p = fb_yaml_item(seq, i);
        const fbYamlNode* ch = fb_yaml_find(p, "channels", NULL);
        fbBridgeSummaryPontoon* o = &out[i];
        if (fb_yaml_number(p, "s", &o->s) != FB_OK ||
            fb_summary_read_exceedance(fb_yaml_find(p, "exceedance", NULL), &o->exceedance_count,
                                       &o->exceedance_duration, &o->H_max, &o->H_max_t, &o->Fz_min,
                                       &o->Fz_min_t) != FB_OK ||
            !ch) {
            return FB_ERR_PARSE;
        }
        for (int d = 0; d < 6; ++d) {
            if (fb_summary_read_channel(ch, fb_bridge_pontoon_channel_name(FB_BRIDGE_P_ETA1 + d),
                                        &o->min[d], &o->max[d], &o->mean[d], &o->std[d]) != FB_OK) {
                return FB_ERR_PARSE;
            }
        }
    }
    return FB_OK;
}

/* The "girder" mapping's stations. */
static fbStatus read_girder(const fbYamlNode* girder, fbBridgeSummaryStation* out, int* count) {
    const fbYamlNode* seq = girder ? fb_yaml_find(girder, "stations", NULL) : NULL;
    if (!seq || seq->kind != FB_YAML_SEQUENCE || seq->count > FB_BRIDGE_MAX_STATIONS) {
        return FB_ERR_PARSE;
    }
    *count = (int)seq->count;
    for (size_t i = 0; i < seq->count; ++i) {
        const fbYamlNode* st = fb_yaml_item(seq, i);
        if (fb_yaml_number(st, "s", &out[i].s) != FB_OK) {
            return FB_ERR_PARSE;
        }
        for (int c = 0; c < FB_BRIDGE_STATION_CHANNELS; ++c) {
            char key[32];
            snprintf(key, sizeof key, "%s_absmax", station_channels[c]);
            if (fb_yaml_number(st, key, &out[i].absmax[c]) != FB_OK) {
                return FB_ERR_PARSE;
            }
        }
    }
    return FB_OK;
}

int fb_bridge_run_is_summary(const char* text, size_t length) {
    const char key[] = "\"pontoons\"";
    size_t k = sizeof key - 1;
    for (size_t i = 0; i + k <= length; ++i) {
        if (memcmp(text + i, key, k) == 0) {
            return 1;
        }
    }
    return 0;
}

fbStatus fb_bridge_run_read_summary(const char* text, size_t length, const char* name,
                                    fbBridgeRunSummary* out, char* msg, size_t msg_size) {
    fbYamlNode* root = NULL;
    fbStatus st = fb_summary_parse(text, length, name, &root, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    memset(out, 0, sizeof *out);
    const char* bad = "case";
    const fbYamlNode* base;
    int n = 0;
    double v;
    st = FB_ERR_PARSE; /* until read through; the message names `bad` at the end */
    if (fb_summary_read_head(root, out->name, sizeof out->name, &out->duration, &bad) != FB_OK) {
        goto done;
    }
    bad = "pontoons";
    if (read_pontoons(fb_yaml_find(root, "pontoons", NULL), out->pontoons, &out->pontoon_count) !=
        FB_OK) {
        goto done;
    }
    bad = "girder";
    if (read_girder(fb_yaml_find(root, "girder", NULL), out->stations, &out->station_count) !=
        FB_OK) {
        goto done;
    }
    bad = "solver";
    if (fb_yaml_number(fb_yaml_find(root, "solver", NULL), "unconverged_steps", &v) != FB_OK) {
        goto done;
    }
    out->unconverged_steps = (long)v;

    /* The baseline, when there is one: the same pontoons and stations. */
    base = fb_yaml_find(root, "baseline", NULL);
    if (base) {
        bad = "baseline";
        if (read_pontoons(fb_yaml_find(base, "pontoons", NULL), out->baseline_pontoons, &n) !=
                FB_OK ||
            n != out->pontoon_count ||
            read_girder(fb_yaml_find(base, "girder", NULL), out->baseline_stations, &n) != FB_OK ||
            n != out->station_count) {
            goto done;
        }
        out->has_baseline = 1;
    }
    st = FB_OK;

done:
    if (st != FB_OK) {
        fb_summary_fail(msg, msg_size, name, root, "bridge summary", bad);
    }
    fb_yaml_free(root);
    return st;
}
