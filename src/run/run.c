/* A prepared simulation of a case and the statistics of its channels (io + engine). */
#define _POSIX_C_SOURCE 200809L /* getcwd */
#include <freeboard/waves_io.h>
#include <freeboard/run.h>
#include <freeboard/coefficients.h>
#include <freeboard/wamit.h>
#include "bridge_run_private.h"
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "forcing.h"
#include "summary_json.h"
#include "timeloop.h"
#include "yamltree.h"

struct fbRun {
    fbCaseDef def; /* resolved */
    fbWaveTables* tables;
    fbWaves* waves;
    fbRunFiles files; /* hydro.coefficients and hydro.wamit */
    fbSim* sim;
    fbSim* baseline;
};

/* A path relative to the case file's directory (absolute paths and no case: as given). */
static void relative_to_case(const char* case_path, const char* rel, char* out, size_t size) {
    const char* slash = case_path ? strrchr(case_path, '/') : NULL;
    if (rel[0] == '/' || !slash) {
        snprintf(out, size, "%s", rel);
    } else {
        snprintf(out, size, "%.*s/%s", (int)(slash - case_path), case_path, rel);
    }
}

/* `path` (a buffer of `size`) made absolute: a relative path is joined to the directory of
 * `case_path` and that to the working directory when it is relative too; "./" segments are
 * dropped. Returns 0 if the result does not fit or the working directory is unknown. */
static int absolute_path(const char* case_path, char* path, size_t size) {
    char joined[4096], cwd[2048];
    if (path[0] == '\0' || path[0] == '/' || fb_case_path_is_data(path)) {
        return 1; /* "data:REL": the data folder's, wherever the case is */
    }
    const char* slash = case_path ? strrchr(case_path, '/') : NULL;
    int dir_len = slash ? (int)(slash - case_path) : 0;
    if (case_path != NULL && case_path[0] == '/') {
        snprintf(joined, sizeof joined, "%.*s/%s", dir_len, case_path, path);
    } else {
        if (getcwd(cwd, sizeof cwd) == NULL) {
            return 0;
        }
        snprintf(joined, sizeof joined, "%s/%.*s%s%s", cwd, dir_len, slash ? case_path : "",
                 slash ? "/" : "", path);
    }

    /* Drop "./" segments and doubled slashes. */
    char* out = joined;
    for (const char* in = joined; *in != '\0';) {
        if (in[0] == '/' && in[1] == '.' && in[2] == '/') {
            in += 2;
        } else if (in[0] == '/' && in[1] == '/') {
            in += 1;
        } else {
            *out++ = *in++;
        }
    }
    *out = '\0';
    if (strlen(joined) >= size) {
        return 0;
    }
    memcpy(path, joined, strlen(joined) + 1);
    return 1;
}

fbStatus fb_run_absolute_paths(fbCaseDef* d, const char* case_path, char* msg, size_t msg_size) {
    struct {
        char* path;
        size_t size;
        const char* key;
        int index; /* waves.components[index]; -1: not a list item */
    } keys[3 + FB_WAVE_MAX_SEA_STATES];
    int n = 0;
    keys[n].path = d->body.wamit_prefix, keys[n].size = sizeof d->body.wamit_prefix;
    keys[n].key = "hydro.wamit", keys[n++].index = -1;
    keys[n].path = d->body.coefficients_path, keys[n].size = sizeof d->body.coefficients_path;
    keys[n].key = "hydro.coefficients", keys[n++].index = -1;
    keys[n].path = d->waves.sea.spectrum_file, keys[n].size = sizeof d->waves.sea.spectrum_file;
    keys[n].key = "waves.spectrum_file", keys[n++].index = -1;
    for (int i = 0; i < FB_WAVE_MAX_SEA_STATES; i++) {
        keys[n].path = d->waves.components[i].spectrum_file;
        keys[n].size = sizeof d->waves.components[i].spectrum_file;
        keys[n].key = "waves.components", keys[n++].index = i;
    }
    for (int k = 0; k < n; k++) {
        if (!absolute_path(case_path, keys[k].path, keys[k].size)) {
            char where[48] = "";
            if (keys[k].index >= 0) {
                snprintf(where, sizeof where, "[%d].spectrum_file", keys[k].index);
            }
            snprintf(msg, msg_size,
                     "%s%s: '%s' made absolute (relative to the case file's directory) is longer "
                     "than %zu characters: give a shorter path",
                     keys[k].key, where, keys[k].path, keys[k].size - 1);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

void fb_run_destroy(fbRun* run) {
    if (!run) {
        return;
    }
    fb_sim_destroy(run->baseline);
    fb_sim_destroy(run->sim);
    fb_waves_destroy(run->waves);
    fb_wave_tables_destroy(run->tables);
    fb_run_files_free(&run->files);
    free(run);
}

fbStatus fb_run_load_files(fbCaseDef* d, const char* case_path, fbRunFiles* files, char* msg,
                           size_t msg_size) {
    char sub[1024], path[2048];
    memset(files, 0, sizeof *files);
    if (d->body.coefficients_path[0] != '\0') {
        relative_to_case(case_path, d->body.coefficients_path, path, sizeof path);
        fbStatus st = fb_coefficients_read(path, &files->coefficients, sub, sizeof sub);
        if (st != FB_OK) {
            snprintf(msg, msg_size, "hydro.coefficients: %s", sub);
            return st;
        }
        d->body.coefficients = files->coefficients;
    }
    if (d->body.wamit_prefix[0] != '\0') {
        fbStatus st = fb_case_wamit_check(d, msg, msg_size);
        if (st != FB_OK) {
            return st;
        }
        st = fb_case_file_path(case_path, d->body.wamit_prefix, path, sizeof path, sub, sizeof sub);
        if (st == FB_OK) {
            st = fb_wamit_load(path, d->water.density, d->water.gravity, 1.0, NULL, &files->wamit,
                               sub, sizeof sub);
        }
        if (st != FB_OK) {
            snprintf(msg, msg_size, "hydro.wamit: %s", sub);
            return st;
        }
        files->have_wamit = 1;
        d->body.wamit = &files->wamit;
    }
    if (d->body.excitation == FB_EXCITATION_AUTO) {
        d->body.excitation = files->have_wamit && files->wamit.has_excitation
                                 ? FB_EXCITATION_WAMIT
                                 : FB_EXCITATION_BUILTIN;
    }
    return FB_OK;
}

void fb_run_files_free(fbRunFiles* files) {
    if (!files) {
        return;
    }
    if (files->have_wamit) {
        fb_wamit_free(&files->wamit);
    }
    fb_coefficients_destroy(files->coefficients);
    memset(files, 0, sizeof *files);
}

fbStatus fb_run_create(const fbCaseDef* def, const char* case_path, int baseline, fbRun** out,
                       char* msg, size_t msg_size, char* warnings, size_t warnings_size) {
    *out = NULL;
    if (warnings && warnings_size) {
        warnings[0] = '\0';
    }
    fbStatus st = fb_case_validate(def, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    if (def->bridge.bridge.pontoon_count > 0) {
        snprintf(
            msg, msg_size,
            "bridge.pontoons: a bridge case is prepared by fb_bridge_run_create (bridge_run.h; "
            "freeboard simulate, sweep and modes take it); fb_run_create, and the Python "
            "package over it, take one pontoon (remove the bridge: section)");
        return FB_ERR_UNSUPPORTED;
    }
    fbRun* r = calloc(1, sizeof *r);
    if (!r) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the run");
    }
    r->def = *def;
    fbCaseDef* d = &r->def;

    /* One build-up for waves and motions (simulation.ramp), the mass the model uses, and nu's
     * period and heading from the sea state. */
    d->waves.ramp = d->sim.ramp;
    fb_case_resolve_nu(d);
    st = fb_run_absolute_paths(d, case_path, msg, msg_size);
    if (st != FB_OK) {
        fb_run_destroy(r);
        return st;
    }
    if (d->body.mass <= 0.0 && d->body.wamit_prefix[0] == '\0') {
        d->body.mass = d->water.density * fb_plan_area(&d->pontoon) * d->pontoon.draft;
    }

    /* The wave field. */
    st = fb_wave_tables_load(&d->waves, case_path, &r->tables, msg, msg_size);
    if (st == FB_OK) {
        st = fb_waves_create(&d->waves, d->water.gravity, d->sim.duration, d->sim.ramp, &r->waves,
                             msg, msg_size);
    }
    if (st != FB_OK) {
        fb_run_destroy(r);
        return st;
    }
    if (warnings && warnings_size) {
        fb_waves_warnings(r->waves, warnings, warnings_size);
    }

    /* A coefficient file and WAMIT data. */
    st = fb_run_load_files(d, case_path, &r->files, msg, msg_size);
    if (st != FB_OK) {
        fb_run_destroy(r);
        return st;
    }

    /* The models: with deck loads as the case says, and the baseline without. */
    st = fb_sim_create(&d->pontoon, &d->deck, &d->model, &d->water, &d->body, &d->sim, r->waves,
                       &r->sim, msg, msg_size);
    if (st == FB_OK && baseline) {
        fbSimDef bdef = d->sim;
        bdef.deck = FB_DECK_OFF;
        st = fb_sim_create_like(&d->pontoon, &d->deck, &d->model, &d->water, &d->body, &bdef,
                                r->waves, r->sim, &r->baseline, msg, msg_size);
    }

    /* The mass used, written into the resolved case when it came from the displaced volume (a
     * WAMIT .mmx's mass matrix stays its own: body.mass 0). */
    if (st == FB_OK && d->body.mass <= 0.0 && !(r->files.have_wamit && r->files.wamit.has_mass)) {
        double load[6], displaced;
        fb_sim_static_balance(r->sim, load, &d->body.mass, &displaced);
    }

    /* A body far from floating at its waterline is refused before it runs away. */
    if (st == FB_OK) {
        st = fb_run_check_balance(r->sim, d->pontoon.draft, d->pontoon.freeboard, msg, msg_size);
    }
    if (st != FB_OK) {
        fb_run_destroy(r);
        return st;
    }
    *out = r;
    return FB_OK;
}

const fbCaseDef* fb_run_case(const fbRun* run) {
    return &run->def;
}

const fbSim* fb_run_sim(const fbRun* run) {
    return run->sim;
}

const fbSim* fb_run_baseline(const fbRun* run) {
    return run->baseline;
}

/* ---- Channels and statistics ------------------------------------------------------------ */

static const char* const channel_names[FB_RUN_CHANNELS] = {
    "zeta",     "eta1",     "eta2",    "eta3",  "eta4",      "eta5",          "eta6",    "eta3_acc",
    "eta4_acc", "eta5_acc", "chi_max", "H_max", "wet_cells", "clearance_min", "Fz_deck", "Mx_deck",
    "My_deck",  "dFz",      "dMx",     "dMy",   "Fz_exc",    "iterations"};

const char* fb_run_channel_name(int channel) {
    return channel >= 0 && channel < FB_RUN_CHANNELS ? channel_names[channel] : NULL;
}

/* Units and long names of the written channels (UDUNITS text). */
static const char* const channel_units[FB_RUN_CHANNELS] = {
    "m", "m", "m", "m", "rad", "rad", "rad", "m s-2", "rad s-2", "rad s-2", "m",
    "m", "1", "m", "N", "N m", "N m", "N",   "N m",   "N m",     "N",       "1"};
static const char* const channel_long_names[FB_RUN_CHANNELS] = {
    "incident wave elevation at the body origin",
    "surge of the body origin",
    "sway of the body origin",
    "heave of the body origin",
    "roll (right-handed about the body x axis)",
    "pitch (right-handed about the body y axis)",
    "yaw (right-handed about the body z axis)",
    "heave acceleration",
    "roll acceleration",
    "pitch acceleration",
    "largest upwell over the deck cells (memo eq. 3)",
    "largest freeboard exceedance over the deck cells (memo eq. 5)",
    "deck cells with water on deck",
    "smallest height of the deck above still water",
    "water-on-deck heave force, z up (memo eq. 8)",
    "water-on-deck roll moment (memo eq. 8, right-handed)",
    "water-on-deck pitch moment",
    "restoring correction, heave force (memo eq. 12)",
    "restoring correction, roll moment (memo eq. 12)",
    "restoring correction, pitch moment (memo eq. 12)",
    "heave excitation force",
    "Newton iterations of the step"};

const char* fb_run_channel_unit(int channel) {
    return channel >= 0 && channel < FB_RUN_CHANNELS ? channel_units[channel] : NULL;
}

const char* fb_run_channel_long_name(int channel) {
    return channel >= 0 && channel < FB_RUN_CHANNELS ? channel_long_names[channel] : NULL;
}

fbStatus fb_run_layout(const fbSim* sim, int cells, int all, fbSeriesLayout** out) {
    fbSeriesLayout* l = NULL;
    fbStatus st = fb_series_layout_create(&l);
    for (int c = 0; st == FB_OK && c < (all ? FB_RUN_CHANNELS : FB_RUN_WRITTEN); ++c) {
        fbSeriesChannel ch = {channel_names[c],      channel_names[c], channel_units[c],
                              channel_long_names[c], FB_SERIES_SCALAR, 0};
        st = fb_series_layout_add(l, &ch);
    }
    const fbCells* cl = fb_deck_cells(fb_sim_deck(sim));
    for (int i = 0; st == FB_OK && cells && i < cl->count; ++i) {
        char name[32];
        snprintf(name, sizeof name, "zeta_%d", i + 1);
        fbSeriesChannel ch = {name,
                              "zeta_cell",
                              "m",
                              "elevation at the deck cell given to the deck model",
                              FB_SERIES_CELL,
                              i};
        st = fb_series_layout_add(l, &ch);
    }
    if (st == FB_OK && cells && cl->count > 0) {
        double* xy = malloc(2 * (size_t)cl->count * sizeof *xy);
        if (!xy) {
            st = FB_ERR_NOMEM;
        } else {
            memcpy(xy, cl->x, (size_t)cl->count * sizeof *xy);
            memcpy(xy + cl->count, cl->y, (size_t)cl->count * sizeof *xy);
            st = fb_series_layout_coordinate(l, FB_SERIES_CELL, cl->count, xy);
            free(xy);
        }
    }
    if (st != FB_OK) {
        fb_series_layout_destroy(l);
        l = NULL;
    }
    *out = l;
    return st;
}

void fb_run_row(const fbSim* sim, const fbSimSample* s, const fbSimState* state, int cells, int all,
                double* values) {
    double v[FB_RUN_CHANNELS];
    const int n = all ? FB_RUN_CHANNELS : FB_RUN_WRITTEN;
    fb_run_channel_values(s, v);
    memcpy(values, v, (size_t)n * sizeof *values);
    if (cells) {
        const fbCells* cl = fb_deck_cells(fb_sim_deck(sim));
        memcpy(values + n, fb_sim_cell_zeta(state), (size_t)cl->count * sizeof *values);
    }
}

void fb_run_channel_values(const fbSimSample* s, double v[FB_RUN_CHANNELS]) {
    v[0] = s->zeta;
    for (int i = 0; i < 6; ++i) {
        v[1 + i] = s->eta[i];
    }
    v[7] = s->eta_acc[2];
    v[8] = s->eta_acc[3];
    v[9] = s->eta_acc[4];
    v[10] = s->deck.chi_max;
    v[11] = s->deck.H_max;
    v[12] = s->deck.wet_cells;
    v[13] = s->deck.clearance_min;
    v[14] = s->deck.Fz;
    v[15] = s->deck.Mx;
    v[16] = s->deck.My;
    v[17] = s->deck.dFz;
    v[18] = s->deck.dMx;
    v[19] = s->deck.dMy;
    v[20] = s->exc[2];
    v[21] = s->iterations;
}

void fb_run_stats_init(fbRunStats* r) {
    memset(r, 0, sizeof *r);
    fb_channels_init(r->ch, FB_RUN_CHANNELS);
    fb_deck_stats_init(&r->deck);
}

void fb_run_stats_add(fbRunStats* r, const fbSimSample* s) {
    double v[FB_RUN_CHANNELS];
    fb_run_channel_values(s, v);
    fb_channels_add(r->ch, FB_RUN_CHANNELS, v);
    fb_deck_stats_add(&r->deck, s->t, &s->deck);
}

fbStatus fb_run_stats_upcrossings(fbRunStats* r, const fbSim* sim) {
    const fbDeck* deck = fb_sim_deck(sim);
    int n = fb_deck_cells(deck)->count;
    fb_run_stats_release(r);
    r->upcross_count = calloc((size_t)(n > 0 ? n : 1), sizeof *r->upcross_count);
    r->upcross_prev = calloc((size_t)(n > 0 ? n : 1), sizeof *r->upcross_prev);
    if (!r->upcross_count || !r->upcross_prev) {
        fb_run_stats_release(r);
        return FB_ERR_NOMEM;
    }
    r->upcross_cells = n;
    r->upcross_s0 = fb_deck_freeboard(deck);
    return FB_OK;
}

void fb_run_stats_release(fbRunStats* r) {
    free(r->upcross_count);
    free(r->upcross_prev);
    r->upcross_count = NULL;
    r->upcross_prev = NULL;
    r->upcross_cells = 0;
    r->upcross_started = 0;
}

/* Counts the step's upcrossings of s0 by every cell's relative elevation (eq. 3 before the
 * threshold, from the cell elevations the step gave the deck model). */
static void count_upcrossings(fbRunStats* r, const fbSim* sim, const fbSimState* st,
                              const fbSimSample* s) {
    const fbDeck* deck = fb_sim_deck(sim);
    const fbCells* cells = fb_deck_cells(deck);
    const double* zeta = fb_sim_cell_zeta(st);
    const double s0 = r->upcross_s0;
    for (int i = 0; i < r->upcross_cells; ++i) {
        double zp = s->eta[2] + cells->y[i] * s->eta[3] - cells->x[i] * s->eta[4];
        double rel = fb_deck_cell_amplification(deck, i) * zeta[i] - zp;
        if (r->upcross_started && r->upcross_prev[i] <= s0 && rel > s0) {
            r->upcross_count[i]++;
        }
        r->upcross_prev[i] = rel;
    }
    r->upcross_started = 1;
}

void fb_run_stats_finish(fbRunStats* r, const fbSimState* state) {
    fb_deck_stats_finish(&r->deck);
    if (state) {
        r->unconverged = fb_sim_unconverged_steps(state);
        r->cut_steps = fb_sim_cut_cell_steps(state);
    }
}

/* ---- The time loop ---------------------------------------------------------------------- */

fbStatus fb_run_check_motion(const fbSimSample* s, double draft, double freeboard,
                             const char* prefix, char* msg, size_t msg_size) {
    static const char* const names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
    double heave_max = FB_RUN_HEAVE_FACTOR * (draft + freeboard);
    for (int i = 2; i < 6; ++i) {
        double limit = i == 2 ? heave_max : FB_RUN_ROTATION_MAX;
        if (isfinite(s->eta[i]) && fabs(s->eta[i]) <= limit) {
            continue;
        }
        if (i == 2) {
            snprintf(msg, msg_size,
                     "t = %.6g s: %seta3 (heave) = %.4g m, beyond %g x (draft + freeboard) = "
                     "%.4g m: the pontoon has left the model's range (a body near its waterline) "
                     "and the run stops. Likely cause: the body is not in balance (body.mass far "
                     "from the displaced mass, or a body.load the springs do not carry) or "
                     "simulation.dt is too large for the case",
                     s->t, prefix, s->eta[i], FB_RUN_HEAVE_FACTOR, heave_max);
        } else {
            snprintf(msg, msg_size,
                     "t = %.6g s: %seta%d (%s) = %.4g rad, beyond %g rad: the pontoon has left "
                     "the model's range (small rotations) and the run stops. Likely cause: a "
                     "body.load moment or a mass (body.mass, body.gyration, body.cog) the "
                     "stiffness (hydrostatics and body.springs) cannot hold, or simulation.dt "
                     "too large for the case",
                     s->t, prefix, i + 1, names[i], s->eta[i], FB_RUN_ROTATION_MAX);
        }
        return FB_ERR_NUMERIC; /* its message is written above */
    }
    return FB_OK;
}

fbStatus fb_run_check_balance(const fbSim* sim, double draft, double freeboard, char* msg,
                              size_t msg_size) {
    double load[6], M[36], B[36], C[36], mass, displaced;
    fb_sim_static_balance(sim, load, &mass, &displaced);
    fb_sim_matrices(sim, M, B, C);
    double c33 = C[7 * 2];
    if (!(c33 > 0.0)) {
        return FB_OK; /* no heave stiffness: nothing to settle on (heave held, or a case of its own)
                       */
    }

    /* The static heave offset and the range it must lie in. */
    double offset = load[2] / c33, up = 0.5 * draft, down = 0.5 * freeboard;
    if (offset <= up && -offset <= down) {
        return FB_OK;
    }
    snprintf(msg, msg_size,
             "body.mass: %.4g kg is %.3g %% of the displaced mass %.4g kg (rho x the volume below "
             "the waterline): buoyancy minus weight plus body.load is %.4g N, and on the heave "
             "stiffness %.4g N/m (hydrostatics and body.springs) the pontoon would settle %.3g m "
             "%s, beyond half its "
             "%s (%.3g m), outside the model's range: give a body.mass near %.4g kg (0: the "
             "displaced mass; a mass in tonnes?), or the body.load or body.springs that carry "
             "the difference",
             mass, 100.0 * mass / displaced, displaced, load[2], c33, fabs(offset),
             offset > 0.0 ? "upwards" : "downwards", offset > 0.0 ? "draft" : "freeboard",
             offset > 0.0 ? up : down, displaced);
    return FB_ERR_INVALID; /* its message is written above */
}

/* The single pontoon's adapter of the time loop (timeloop.h): a state of `sim` stepping, its
 * sample read after each step and fed to the statistics. */
typedef struct PontoonLoop {
    const fbSim* sim;
    fbRunStats* stats;
    fbSimState* state;
    fbSimSample sample;      /* of the current step */
    int cells, all;          /* the row's layout (fb_run_layout) */
    double* row;             /* the row, or NULL when opened without rows */
    double draft, freeboard; /* the motion's range of validity [m] */
} PontoonLoop;

static fbStatus pontoon_step(void* self, char* msg, size_t msg_size) {
    PontoonLoop* l = self;
    return fb_sim_step(l->sim, l->state, msg, msg_size);
}

static double pontoon_sample(void* self) {
    PontoonLoop* l = self;
    fb_sim_sample(l->sim, l->state, &l->sample);
    return l->sample.t;
}

/* Every step's motion is checked (the single pontoon's step is cheap beside it). */
static fbStatus pontoon_check(void* self, int on_grid, char* msg, size_t msg_size) {
    PontoonLoop* l = self;
    (void)on_grid;
    return fb_run_check_motion(&l->sample, l->draft, l->freeboard, "", msg, msg_size);
}

static void pontoon_record(void* self, long m, int recorded) {
    PontoonLoop* l = self;
    if (recorded) {
        fb_run_stats_add(l->stats, &l->sample);
    }
    if (m >= 0 && l->stats->upcross_cells > 0) {
        count_upcrossings(l->stats, l->sim, l->state, &l->sample); /* every step of the record */
    }
}

static const double* pontoon_row(void* self) {
    PontoonLoop* l = self;
    if (l->row) {
        fb_run_row(l->sim, &l->sample, l->state, l->cells, l->all, l->row);
    }
    return l->row;
}

static const fbSimState* pontoon_state(void* self) {
    return ((PontoonLoop*)self)->state;
}

static const fbBridgeSimState* pontoon_bridge_state(void* self) {
    (void)self;
    return NULL;
}

static void pontoon_finish(void* self, int complete) {
    PontoonLoop* l = self;
    fbRunStats* r = l->stats;
    r->sim = l->sim;
    if (complete) {
        fb_run_stats_finish(r, l->state);
        r->has_flow = fb_sim_deck_flow(l->sim, l->state, &r->flow_water, &r->flow_in, &r->flow_out);
    }
}

static void pontoon_destroy(void* self) {
    PontoonLoop* l = self;
    if (l) {
        fb_sim_state_destroy(l->state);
        free(l->row);
        free(l);
    }
}

static const fbTimeLoopOps pontoon_ops = {pontoon_step,         pontoon_sample, pontoon_check,
                                          pontoon_record,       pontoon_row,    pontoon_state,
                                          pontoon_bridge_state, pontoon_finish, pontoon_destroy};

fbStatus fb_run_loop_open(const fbSim* sim, fbRunStats* stats, int row, int cells, int all,
                          fbTimeLoopModel* out, char* msg, size_t msg_size) {
    memset(out, 0, sizeof *out);
    PontoonLoop* l = calloc(1, sizeof *l);
    if (!l || fb_sim_state_create(sim, &l->state) != FB_OK) {
        pontoon_destroy(l);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the simulation state");
    }
    if (row) {
        int width = (all ? FB_RUN_CHANNELS : FB_RUN_WRITTEN) +
                    (cells ? fb_deck_cells(fb_sim_deck(sim))->count : 0);
        l->row = malloc((size_t)width * sizeof *l->row);
        if (!l->row) {
            pontoon_destroy(l);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for a row of the run");
        }
    }
    const fbDeck* deck = fb_sim_deck(sim);
    l->sim = sim;
    l->stats = stats;
    l->cells = cells;
    l->all = all;
    l->draft = fb_deck_draft(deck);
    l->freeboard = fb_deck_freeboard(deck);
    out->ops = &pontoon_ops;
    out->self = l;
    out->steps = fb_sim_step_count(sim);
    out->stride = fb_sim_output_stride(sim);
    out->dt = fb_sim_dt(sim);
    return FB_OK;
}

const fbSimSample* fb_run_loop_sample(const fbTimeLoopModel* model) {
    return &((const PontoonLoop*)model->self)->sample;
}

/* fb_run_model's callback through the loop's. */
typedef struct SampleCall {
    fbRunSampleFn on_sample;
    void* user;
} SampleCall;

static int call_sample(void* user, const fbTimeLoopModel* model, const fbTimeLoopStep* s) {
    const SampleCall* c = user;
    return c->on_sample(c->user, fb_run_loop_sample(model), pontoon_state(model->self), s->recorded,
                        s->step, s->steps);
}

fbStatus fb_run_model(const fbSim* sim, fbRunStats* r, fbRunSampleFn on_sample, void* user,
                      int* stopped, char* msg, size_t msg_size) {
    if (stopped) {
        *stopped = 0;
    }
    fbTimeLoopModel model;
    fbStatus st = fb_run_loop_open(sim, r, 0, 0, 0, &model, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    SampleCall call = {on_sample, user};
    return fb_timeloop_run(&model, on_sample ? call_sample : NULL, &call, stopped, msg, msg_size);
}

/* ---- summary.json --------------------------------------------------------------------- */

static void json_channels(FILE* f, const fbRunStats* r, const char* indent) {
    fprintf(f, "{\n");
    for (int c = 0; c < FB_RUN_CHANNELS; ++c) {
        fprintf(f, "%s  ", indent);
        fb_summary_write_channel(f, channel_names[c], &r->ch[c]);
        fprintf(f, "%s\n", c + 1 < FB_RUN_CHANNELS ? "," : "");
    }
    fprintf(f, "%s}", indent);
}

/* The names of fbRadiationPairKind in summary.json. */
static const char* const pair_kind_names[] = {[FB_SS_FITTED] = "state-space",
                                              [FB_SS_CONVOLUTION] = "convolution",
                                              [FB_SS_DROPPED] = "dropped"};

void fb_run_write_radiation(FILE* f, const fbSim* sim, const char* indent) {
    fbMemoryReport rep;
    if (!sim || !fb_sim_memory(sim, &rep)) {
        return;
    }
    const fbRadiationFit* fit = fb_sim_radiation_fit(sim);
    fprintf(f, ",\n%s\"radiation_memory\": {\"model\": \"%s\", \"a_inf\": \"%s\"", indent,
            fit ? "state-space" : "convolution", rep.a_inf_from_table ? "table" : "ogilvie");
    /* How far A(w) and B(w) agree: the spread of Ogilvie's A_inf over the frequencies. */
    fprintf(f, ", \"ogilvie_spread\": [");
    for (int i = 0; i < 6; ++i) {
        fb_json_number(f, rep.ogilvie_spread[i] >= 0.0 ? rep.ogilvie_spread[i] : NAN);
        fprintf(f, "%s", i < 5 ? ", " : "]");
    }
    /* The error of A(w) rebuilt from the A_inf used and K(t); that A_inf's diagonal. */
    fprintf(f, ", \"a_inf_rebuild_error\": [");
    for (int i = 0; i < 6; ++i) {
        fb_json_number(f, rep.ogilvie_rebuild[i] >= 0.0 ? rep.ogilvie_rebuild[i] : NAN);
        fprintf(f, "%s", i < 5 ? ", " : "]");
    }
    fprintf(f, ", \"a_inf_used\": [");
    for (int i = 0; i < 6; ++i) {
        fb_json_number(f, fb_sim_memory(sim, NULL)->A_inf[7 * i]);
        fprintf(f, "%s", i < 5 ? ", " : "]");
    }
    if (fit) {
        fprintf(f, ", \"passive\": %s, \"passivity_min\": ", fit->passive ? "true" : "false");
        fb_json_number(f, fit->passivity_min);
        fprintf(f, ", \"a_inf_fit\": [");
        for (int i = 0; i < 6; ++i) {
            fb_json_number(f, fit->A_inf_fit[7 * i]);
            fprintf(f, "%s", i < 5 ? ", " : "]");
        }
        fprintf(f, ",\n%s  \"pairs\": [", indent);
        for (int p = 0; p < fit->pair_count; ++p) {
            const fbRadiationPair* pr = fit->pairs + p;
            fprintf(f,
                    "%s\n%s    {\"i\": %d, \"j\": %d, \"model\": \"%s\", \"order\": %d, "
                    "\"damping_poles\": %d, \"error\": ",
                    p ? "," : "", indent, pr->i + 1, pr->j + 1, pair_kind_names[pr->kind],
                    pr->order, pr->damping);
            fb_json_number(f, pr->error >= 0.0 ? pr->error : NAN);
            fprintf(f, ", \"reason\": ");
            fb_json_string(f, pr->reason);
            fprintf(f, "}");
        }
        fprintf(f, "]");
    }
    fprintf(f, "}");
}

/* `,\n<indent>"upcrossings": {"s0": S0, "count": [...]}` when counted, nothing otherwise. */
static void json_upcrossings(FILE* f, const fbRunStats* r, const char* indent) {
    if (r->upcross_cells <= 0) {
        return;
    }
    fprintf(f, ",\n%s\"upcrossings\": {\"s0\": ", indent);
    fb_json_number(f, r->upcross_s0);
    fprintf(f, ", \"count\": [");
    for (int i = 0; i < r->upcross_cells; ++i) {
        fprintf(f, "%s%ld", i ? ", " : "", r->upcross_count[i]);
    }
    fprintf(f, "]}");
}

fbStatus fb_run_write_summary(FILE* f, const fbCaseDef* def, const fbRunStats* r,
                              const fbRunStats* base) {
    fb_summary_write_head(f, def);
    fprintf(f, ",\n  \"channels\": ");
    json_channels(f, r, "  ");
    fprintf(f, ",\n  \"exceedance\": ");
    fb_summary_write_exceedance(f, &r->deck);
    fprintf(f, ",\n  \"deck_submerged\": {\"count\": %d, \"duration\": ", r->deck.submerged.count);
    fb_json_number(f, r->deck.submerged.duration);
    fprintf(f, ", \"clearance_min\": ");
    fb_json_number(f, r->deck.clearance_min);
    fprintf(f, ", \"clearance_min_t\": ");
    fb_json_number(f, r->deck.clearance_min_t);
    fprintf(f, "},\n  \"solver\": {\"unconverged_steps\": %ld, \"cut_cell_steps\": %ld}",
            r->unconverged, r->cut_steps);
    if (r->has_flow) {
        /* The shallow-water model's water balance: inflow - outflow = water on deck. */
        fprintf(f, ",\n  ");
        fb_summary_write_deck_flow(f, r->flow_water, r->flow_in, r->flow_out);
    }
    fb_run_write_radiation(f, r->sim, "  ");
    json_upcrossings(f, r, "  ");
    if (base) {
        fprintf(f, ",\n  \"baseline\": {\"channels\": ");
        json_channels(f, base, "    ");
        json_upcrossings(f, base, "    ");
        fprintf(f, "}");
    }
    fprintf(f, "\n}\n");
    return ferror(f) ? FB_ERR_IO : FB_OK;
}

/* The "channels" mapping into four arrays. */
static fbStatus summary_channels(const fbYamlNode* map, double* mn, double* mx, double* mean,
                                 double* sd, const char** bad) {
    for (int c = 0; c < FB_RUN_CHANNELS; ++c) {
        *bad = channel_names[c];
        if (fb_summary_read_channel(map, channel_names[c], &mn[c], &mx[c], &mean[c], &sd[c]) !=
            FB_OK) {
            return FB_ERR_PARSE;
        }
    }
    return FB_OK;
}

void fb_run_summary_release(fbRunSummary* s) {
    free(s->upcross_count);
    free(s->baseline_upcross_count);
    s->upcross_count = s->baseline_upcross_count = NULL;
    s->upcross_cells = s->baseline_upcross_cells = 0;
}

/* An optional "upcrossings" mapping of `map` into s0 and a count array (absent: 0 cells).
 * FB_ERR_PARSE when present but mistyped, FB_ERR_NOMEM. */
static fbStatus summary_upcrossings(const fbYamlNode* map, int* cells, double* s0, long** count) {
    const fbYamlNode* up = fb_yaml_find(map, "upcrossings", NULL);
    if (!up) {
        return FB_OK;
    }
    const fbYamlNode* seq = fb_yaml_find(up, "count", NULL);
    if (fb_yaml_number(up, "s0", s0) != FB_OK || !seq || seq->kind != FB_YAML_SEQUENCE ||
        seq->count > (size_t)FB_COUNT_MAX_CELLS) {
        return FB_ERR_PARSE;
    }
    *count = calloc(seq->count ? seq->count : 1, sizeof **count);
    if (!*count) {
        return FB_ERR_NOMEM;
    }
    for (size_t i = 0; i < seq->count; ++i) {
        double v;
        if (fb_yaml_double(fb_yaml_item(seq, i), &v) != FB_OK || !(v >= 0.0) || v != floor(v)) {
            return FB_ERR_PARSE; /* the caller releases the array */
        }
        (*count)[i] = (long)v;
    }
    *cells = (int)seq->count;
    return FB_OK;
}

fbStatus fb_run_read_summary(const char* text, size_t length, const char* name, fbRunSummary* out,
                             char* msg, size_t msg_size) {
    fbYamlNode* root = NULL;
    fbStatus st = fb_summary_parse(text, length, name, &root, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    memset(out, 0, sizeof *out);
    const char* bad = "case";
    const fbYamlNode *node, *sub, *solver, *base;
    double v;

    /* The case, its duration and channels. */
    st = FB_ERR_PARSE; /* until read through; the message names `bad` at the end */
    if (fb_summary_read_head(root, out->name, sizeof out->name, &out->duration, &bad) != FB_OK) {
        goto done;
    }
    node = fb_yaml_find(root, "channels", NULL);
    if (!node || summary_channels(node, out->min, out->max, out->mean, out->std, &bad) != FB_OK) {
        goto done;
    }

    /* Events and the solver's counters. */
    bad = "exceedance";
    if (fb_summary_read_exceedance(fb_yaml_find(root, "exceedance", NULL), &out->exceedance_count,
                                   &out->exceedance_duration, &out->H_max, &out->H_max_t,
                                   &out->Fz_min, &out->Fz_min_t) != FB_OK) {
        goto done;
    }
    bad = "deck_submerged";
    sub = fb_yaml_find(root, "deck_submerged", NULL);
    if (!sub || fb_yaml_number(sub, "count", &v) != FB_OK ||
        fb_yaml_number(sub, "duration", &out->submerged_duration) != FB_OK ||
        fb_yaml_number(sub, "clearance_min", &out->clearance_min) != FB_OK ||
        fb_yaml_number(sub, "clearance_min_t", &out->clearance_min_t) != FB_OK) {
        goto done;
    }
    out->submerged_count = (int)v;
    bad = "solver";
    solver = fb_yaml_find(root, "solver", NULL);
    if (!solver || fb_yaml_number(solver, "unconverged_steps", &v) != FB_OK) {
        goto done;
    }
    out->unconverged_steps = (long)v;
    if (fb_yaml_number(solver, "cut_cell_steps", &v) != FB_OK) {
        goto done;
    }
    out->cut_cell_steps = (long)v;
    bad = "upcrossings";
    if (summary_upcrossings(root, &out->upcross_cells, &out->upcross_s0, &out->upcross_count) !=
        FB_OK) {
        goto done;
    }

    /* The baseline, when there is one. */
    base = fb_yaml_find(root, "baseline", NULL);
    if (base) {
        bad = "baseline";
        node = fb_yaml_find(base, "channels", NULL);
        if (!node || summary_channels(node, out->baseline_min, out->baseline_max,
                                      out->baseline_mean, out->baseline_std, &bad) != FB_OK) {
            goto done;
        }
        bad = "baseline.upcrossings";
        if (summary_upcrossings(base, &out->baseline_upcross_cells, &out->baseline_upcross_s0,
                                &out->baseline_upcross_count) != FB_OK) {
            goto done;
        }
        out->has_baseline = 1;
    }
    st = FB_OK;

done:
    if (st != FB_OK) {
        fb_run_summary_release(out);
        fb_summary_fail(msg, msg_size, name, root, "summary", bad);
    }
    fb_yaml_free(root);
    return st;
}
