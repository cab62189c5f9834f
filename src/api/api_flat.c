/* Flat entry points for foreign-function callers (include/freeboard/flat.h): a thin layer over
 * the public API, no physics of its own. */
#include <freeboard/waves_io.h>
#include <freeboard/flat.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/frame.h>
#include <freeboard/geometry.h>
#include <freeboard/harmonic.h>
#include <freeboard/version.h>
#include <freeboard/water.h>

#include "internal.h"
#include "range.h"

/* Writes a message into a caller's buffer (msg may be NULL). */
static void flat_msg(char* msg, size_t msg_size, const char* fmt, ...) {
    if (!msg || msg_size == 0) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, msg_size, fmt, ap);
    va_end(ap);
}

int fb_flat_features(void) {
#ifdef FB_CORE_ONLY
    return 0;
#else
    return FB_FLAT_HAS_CASE | FB_FLAT_HAS_WAVES | FB_FLAT_HAS_SIM;
#endif
}

const char* fb_flat_version(void) {
    return FB_VERSION_STRING;
}

/* ---- Deck from plain values ----------------------------------------------------------- */

static const char* const deck_value_names[FB_FLAT_DECK_VALUES] = {
    "shape", "length", "beam",    "draft", "freeboard", "bow_length", "grid",    "nx",      "ny",
    "area",  "alpha",  "nu_mode", "nu",    "nu_period", "nu_heading", "density", "gravity",
};

const char* fb_flat_deck_value_name(int i) {
    return i >= 0 && i < FB_FLAT_DECK_VALUES ? deck_value_names[i] : NULL;
}

/* The definitions as values, in the order of deck_value_names. */
static void deck_to_values(const fbPontoonDef* p, const fbDeckDef* d, const fbDeckModelDef* m,
                           const fbWaterDef* w, double v[FB_FLAT_DECK_VALUES]) {
    const double values[FB_FLAT_DECK_VALUES] = {
        (double)p->shape, p->length,          p->beam,       p->draft,      p->freeboard,
        p->bow_length,    (double)d->grid,    (double)d->nx, (double)d->ny, (double)d->area,
        m->alpha,         (double)m->nu_mode, m->nu,         m->nu_period,  m->nu_heading,
        w->density,       w->gravity,
    };
    memcpy(v, values, sizeof values);
}

void fb_flat_deck_defaults(double values[FB_FLAT_DECK_VALUES]) {
    fbPontoonDef p = fb_pontoon_def_default();
    fbDeckDef d = fb_deck_def_default();
    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    deck_to_values(&p, &d, &m, &w, values);
}

/* A value that must be one of the whole numbers 0 .. max. */
static int flat_choice(double v, int max) {
    return v == floor(v) && v >= 0.0 && v <= max;
}

fbStatus fb_flat_deck_create(const double values[FB_FLAT_DECK_VALUES], fbDeck** out, char* msg,
                             size_t msg_size) {
    *out = NULL;
    for (int i = 0; i < FB_FLAT_DECK_VALUES; ++i) {
        /* nu_heading may be NaN: auto (0 deg without a sea state). */
        if (!isfinite(values[i]) && !(i == 14 && isnan(values[i]))) {
            flat_msg(msg, msg_size, "%s: must be a finite number", deck_value_names[i]);
            return FB_ERR_INVALID;
        }
    }

    /* The enumerations and counts must be whole numbers in range. */
    static const struct {
        int index, max;
    } choices[] = {{0, 1}, {6, 1}, {7, 100000}, {8, 100000}, {9, 1}, {11, 2}};
    for (size_t c = 0; c < sizeof choices / sizeof choices[0]; ++c) {
        double v = values[choices[c].index];
        if (!flat_choice(v, choices[c].max)) {
            flat_msg(msg, msg_size, "%s: must be a whole number in 0..%d, got %g",
                     deck_value_names[choices[c].index], choices[c].max, v);
            return FB_ERR_INVALID;
        }
    }

    /* The definitions, from the defaults. */
    fbPontoonDef p = fb_pontoon_def_default();
    fbDeckDef d = fb_deck_def_default();
    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    p.shape = values[0] == 0.0 ? FB_SHAPE_RECTANGLE : FB_SHAPE_CIRCTANGLE;
    p.length = values[1];
    p.beam = values[2];
    p.draft = values[3];
    p.freeboard = values[4];
    p.bow_length = values[5];
    d.grid = (int)values[6];
    d.nx = (int)values[7];
    d.ny = (int)values[8];
    d.area = values[9] == 0.0 ? FB_AREA_EXACT : FB_AREA_UNIFORM;
    m.alpha = values[10];
    m.nu_mode = values[11] == 0.0   ? FB_NU_CONSTANT
                : values[11] == 1.0 ? FB_NU_TABLE
                                    : FB_NU_PER_COMPONENT;
    m.nu = values[12];
    m.nu_period = values[13];
    m.nu_heading = values[14];
    w.density = values[15];
    w.gravity = values[16];
    if (!(w.density > 0.0 && w.density <= 2000.0) || !(w.gravity > 0.0 && w.gravity <= 20.0)) {
        flat_msg(msg, msg_size, "density must be in (0, 2000] kg/m^3 and gravity in (0, 20] m/s^2");
        return FB_ERR_INVALID;
    }
    return fb_deck_create(&p, &d, &m, &w, out, msg, msg_size);
}

int fb_flat_deck_cell_count(const fbDeck* deck) {
    return fb_deck_cells(deck)->count;
}

void fb_flat_deck_cells(const fbDeck* deck, double* x, double* y, double* deck_area,
                        double* bottom_area, double* nu, int* region) {
    const fbCells* c = fb_deck_cells(deck);
    for (int i = 0; i < c->count; ++i) {
        if (x) {
            x[i] = c->x[i];
        }
        if (y) {
            y[i] = c->y[i];
        }
        if (deck_area) {
            deck_area[i] = c->deck_area[i];
        }
        if (bottom_area) {
            bottom_area[i] = c->bottom_area[i];
        }
        if (nu) {
            nu[i] = fb_deck_cell_nu(deck, i);
        }
        if (region) {
            region[i] = c->region[i];
        }
    }
}

/* ---- Deck loads ------------------------------------------------------------------------ */

static const char* const loads_names[FB_FLAT_LOADS] = {
    "Fz",
    "Mx",
    "My",
    "dFz",
    "dMx",
    "dMy",
    "chi_max",
    "H_max",
    "clearance_min",
    "wet_cells",
    "cut_cells",
    "submerged_cells",
    "emerged_cells",
    "mass",
};

const char* fb_flat_loads_name(int i) {
    return i >= 0 && i < FB_FLAT_LOADS ? loads_names[i] : NULL;
}

fbStatus fb_flat_deck_loads(const fbDeck* deck, long rows, const double* zeta, const double* eta,
                            const double* acc, double* out, double* H, double* z_p, char* msg,
                            size_t msg_size) {
    const int n = fb_deck_cells(deck)->count;
    if (rows < 1) {
        flat_msg(msg, msg_size, "rows must be at least 1, got %ld", rows);
        return FB_ERR_INVALID;
    }
    static const char* const motion_names[3] = {"heave", "roll", "pitch"};
    for (long r = 0; r < rows; ++r) {
        /* The inputs of the row, checked. */
        fbDeckInput in;
        in.zeta = zeta + (size_t)r * (size_t)n;
        for (int k = 0; k < 3; ++k) {
            in.eta[k] = eta[3 * r + k];
            in.acc[k] = acc[3 * r + k];
            if (!isfinite(in.eta[k]) || !isfinite(in.acc[k])) {
                flat_msg(msg, msg_size, "row %ld: the %s %s is not finite", r, motion_names[k],
                         isfinite(in.eta[k]) ? "acceleration" : "motion");
                return FB_ERR_INVALID;
            }
        }
        for (int i = 0; i < n; ++i) {
            if (!isfinite(in.zeta[i])) {
                flat_msg(msg, msg_size, "row %ld: the elevation at cell %d is not finite", r, i);
                return FB_ERR_INVALID;
            }
        }

        /* One evaluation, flattened. */
        fbDeckLoads L;
        fb_deck_loads(deck, &in, &L, H ? H + (size_t)r * (size_t)n : NULL,
                      z_p ? z_p + (size_t)r * (size_t)n : NULL);
        char why[160];
        if (fb_deck_loads_check(&L, why, sizeof why) != FB_OK) {
            flat_msg(msg, msg_size, "row %ld: %s", r, why);
            return FB_ERR_NUMERIC;
        }
        double* o = out + (size_t)r * FB_FLAT_LOADS;
        const double v[FB_FLAT_LOADS] = {
            L.Fz,
            L.Mx,
            L.My,
            L.dFz,
            L.dMx,
            L.dMy,
            L.chi_max,
            L.H_max,
            L.clearance_min,
            L.wet_cells,
            L.cut_cells,
            L.submerged_cells,
            L.emerged_cells,
            L.mass,
        };
        memcpy(o, v, sizeof v);
    }
    return FB_OK;
}

/* ---- Motion records and force signals ------------------------------------------------- */

fbStatus fb_flat_motions_read(const char* path, int cell_count, const char* frame,
                              fbMotionRecord** out, char* msg, size_t msg_size) {
    *out = NULL;
    fbFrame f = FB_FRAME_FREEBOARD;
    if (frame && fb_frame_parse(frame, &f) != FB_OK) {
        flat_msg(msg, msg_size, "frame must be freeboard, memo or long-x, got '%s'", frame);
        return FB_ERR_INVALID;
    }
    return fb_motions_read(path, cell_count, f, out, msg, msg_size);
}

void fb_flat_motions_shape(const fbMotionRecord* record, int* rows, int* cells) {
    *rows = record->rows;
    *cells = record->cells;
}

void fb_flat_motions_copy(const fbMotionRecord* record, double* t, double* eta, double* acc,
                          double* zeta) {
    for (int r = 0; r < record->rows; ++r) {
        if (t) {
            t[r] = record->t[r];
        }
        for (int k = 0; k < 3; ++k) {
            if (eta) {
                eta[3 * r + k] = record->eta[k][r];
            }
            if (acc) {
                acc[3 * r + k] = record->acc[k][r];
            }
        }
        if (zeta) {
            memcpy(zeta + (size_t)r * (size_t)record->cells, fb_motions_zeta_row(record, r),
                   (size_t)record->cells * sizeof *zeta);
        }
    }
}

fbStatus fb_flat_forces_read(const char* path, const char* column, int part, int component,
                             fbForceSignal** out, char* msg, size_t msg_size) {
    *out = NULL;
    if (part < 0 || part > 2 || component < 0 || component > 2) {
        flat_msg(msg, msg_size, "part and component must be 0, 1 or 2, got %d and %d", part,
                 component);
        return FB_ERR_INVALID;
    }
    fbForceSelect select = fb_forces_select_default();
    select.column = column;
    select.part = (fbForcePart)part;
    select.component = component;
    return fb_forces_read(path, &select, out, msg, msg_size);
}

long fb_flat_forces_count(const fbForceSignal* signal) {
    return signal->count;
}

void fb_flat_forces_copy(const fbForceSignal* signal, double* t, double* f) {
    if (t) {
        memcpy(t, signal->t, (size_t)signal->count * sizeof *t);
    }
    if (f) {
        memcpy(f, signal->f, (size_t)signal->count * sizeof *f);
    }
}

/* ---- Harmonic analysis ----------------------------------------------------------------- */

static const char* const fit_names[24] = {
    "omega",
    "velocity",
    "kc",
    "mean",
    "phase",
    "amplitude",
    "inertia_amplitude",
    "viscous_amplitude",
    "residual_rms",
    "added_mass",
    "ca",
    "damping",
    "periods_used",
    "t_start",
    "t_stop",
    "samples",
    "mean_se",
    "amplitude_se",
    "phase_se",
    "inertia_amplitude_se",
    "viscous_amplitude_se",
    "added_mass_se",
    "damping_se",
    "harmonics",
};

const char* fb_flat_fit_name(int i) {
    static char names[2 * FB_HARMONIC_MAX][24];
    if (i >= 0 && i < 24) {
        return fit_names[i];
    }
    if (i >= 24 && i < FB_FLAT_FIT_VALUES) {
        /* harmonic_k then harmonic_phase_k, written once (static, the same every call). */
        int j = i - 24, k = j % FB_HARMONIC_MAX + 1;
        if (names[j][0] == '\0') {
            snprintf(names[j], sizeof names[j], "%s_%d",
                     j < FB_HARMONIC_MAX ? "harmonic" : "harmonic_phase", k);
        }
        return names[j];
    }
    return NULL;
}

/* A fit, flattened in the order of fb_flat_fit_name. */
static void fit_to_values(const fbHarmonicFit* f, double* v) {
    const double head[24] = {
        f->omega,
        f->velocity,
        f->kc,
        f->mean,
        f->phase,
        f->amplitude,
        f->inertia_amplitude,
        f->viscous_amplitude,
        f->residual_rms,
        f->added_mass,
        f->ca,
        f->damping,
        (double)f->periods_used,
        f->t_start,
        f->t_stop,
        (double)f->samples,
        f->mean_se,
        f->amplitude_se,
        f->phase_se,
        f->inertia_amplitude_se,
        f->viscous_amplitude_se,
        f->added_mass_se,
        f->damping_se,
        (double)f->harmonics,
    };
    memcpy(v, head, sizeof head);
    for (int k = 1; k <= FB_HARMONIC_MAX; ++k) {
        v[24 + k - 1] = k <= f->harmonics ? f->harmonic[k] : NAN;
        v[24 + FB_HARMONIC_MAX + k - 1] = k <= f->harmonics ? f->harmonic_phase[k] : NAN;
    }
}

fbStatus fb_flat_harmonic_fit(const double def[FB_FLAT_HARMONIC_VALUES], const double* t,
                              const double* f, long n, double* least_squares, double* report,
                              char* msg, size_t msg_size) {
    /* The definition, with the enumeration and the count checked here. */
    if (!flat_choice(def[7], 1) || !flat_choice(def[8], FB_HARMONIC_MAX) || def[8] < 1) {
        flat_msg(msg, msg_size,
                 "oscillating must be 0 (fluid) or 1 (body) and harmonics a whole number in "
                 "1..%d, got %g and %g",
                 FB_HARMONIC_MAX, def[7], def[8]);
        return FB_ERR_INVALID;
    }
    fbHarmonicDef d = fb_harmonic_def_default();
    d.period = def[0];
    d.velocity = def[1];
    d.kc = def[2];
    d.length = def[3];
    d.displaced_mass = def[4];
    d.ramp = def[5];
    d.time_shift = def[6];
    d.oscillating = def[7] == 0.0 ? FB_OSCILLATING_FLUID : FB_OSCILLATING_BODY;
    d.harmonics = (int)def[8];
    for (long i = 0; i < n; ++i) {
        if (!isfinite(t[i]) || !isfinite(f[i])) {
            flat_msg(msg, msg_size, "sample %ld: time or force is not finite", i);
            return FB_ERR_INVALID;
        }
    }

    /* Both fits, flattened. */
    fbHarmonicFit ls, rep;
    fbStatus st = fb_harmonic_fit(&d, t, f, n, &ls, &rep, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    if (least_squares) {
        fit_to_values(&ls, least_squares);
    }
    if (report) {
        fit_to_values(&rep, report);
    }
    return FB_OK;
}

#ifndef FB_CORE_ONLY
/* ---- Cases ------------------------------------------------------------------------------ */

fbStatus fb_flat_case_load(const char* path, fbCaseDef** out, char* msg, size_t msg_size) {
    *out = NULL;
    fbCaseDef* def = malloc(sizeof *def);
    if (!def) {
        flat_msg(msg, msg_size, "out of memory for a case");
        return FB_ERR_NOMEM;
    }
    if (!path) {
        *def = fb_case_def_default();
    } else {
        fbStatus st = fb_case_load(path, def, msg, msg_size);
        if (st != FB_OK) {
            free(def);
            return st;
        }
    }
    *out = def;
    return FB_OK;
}

void fb_flat_case_destroy(fbCaseDef* def) {
    free(def);
}

const char* fb_flat_case_name(const fbCaseDef* def) {
    return def->name;
}

int fb_flat_case_pontoon_count(const fbCaseDef* def) {
    return def->bridge.bridge.pontoon_count;
}

fbStatus fb_flat_case_set(fbCaseDef* def, const char* key, double value, char* msg,
                          size_t msg_size) {
    int is_dt = strcmp(key, "simulation.dt") == 0;
    if (!is_dt && strcmp(key, "simulation.duration") != 0 && strcmp(key, "waves.seed") != 0) {
        flat_msg(msg, msg_size,
                 "unknown setting '%s' (simulation.duration, simulation.dt or waves.seed)", key);
        return FB_ERR_INVALID;
    }
    /* --dt raises the output interval to dt if smaller, as freeboard simulate does; undone if
     * the value is refused. */
    double interval = def->sim.output_interval;
    if (is_dt && isfinite(value) && value > interval) {
        def->sim.output_interval = value;
    }
    /* The value as the shortest text that reads back exactly, read and checked by the case
     * file's rules (the schema's range). */
    char text[48];
    fbStatus st =
        fb_case_set(def, key, fb_range_number_text(value, text, sizeof text), msg, msg_size);
    if (st != FB_OK) {
        def->sim.output_interval = interval;
        return st == FB_ERR_PARSE ? FB_ERR_INVALID : st;
    }
    return FB_OK;
}

fbStatus fb_flat_deck_from_case(const fbCaseDef* def, fbDeck** out, char* msg, size_t msg_size) {
    /* nu's auto period and heading resolved from the sea state, as `freeboard loads` does. */
    fbCaseDef d = *def;
    fb_case_resolve_nu(&d);
    return fb_deck_create(&d.pontoon, &d.deck, &d.model, &d.water, out, msg, msg_size);
}

/* ---- Waves ------------------------------------------------------------------------------ */

fbStatus fb_flat_waves_create(const fbCaseDef* def, const char* case_path, double duration,
                              fbWaves** out, char* msg, size_t msg_size) {
    *out = NULL;
    if (!(duration >= 0.0) || !isfinite(duration)) {
        flat_msg(msg, msg_size, "duration must be a finite number >= 0, got %g", duration);
        return FB_ERR_INVALID;
    }
    /* The tables need only outlive fb_waves_create (the model copies them). */
    fbWaveDef w = def->waves;
    fbWaveTables* tables = NULL;
    fbStatus st = fb_wave_tables_load(&w, case_path, &tables, msg, msg_size);
    if (st == FB_OK) {
        st = fb_waves_create(&w, def->water.gravity, duration, w.ramp, out, msg, msg_size);
    }
    fb_wave_tables_destroy(tables);
    return st;
}

/* ---- Simulation ------------------------------------------------------------------------- */

fbStatus fb_flat_sim_advance(const fbSim* sim, fbSimState* state, long* step, long max_rows,
                             double* out, double* zeta, long* rows, char* msg, size_t msg_size) {
    const long steps = fb_sim_step_count(sim);
    const int stride = fb_sim_output_stride(sim);
    const int n = fb_deck_cells(fb_sim_deck(sim))->count;
    const double dt = fb_sim_dt(sim);
    *rows = 0;
    while (*step <= steps && *rows < max_rows) {
        /* One step (none for the initial sample), as cmd_simulate.c's loop. */
        if (*step > 0) {
            fbStatus st = fb_sim_step(sim, state, msg, msg_size);
            if (st != FB_OK) {
                return st;
            }
        }
        ++*step;
        fbSimSample s;
        fb_sim_sample(sim, state, &s);

        /* Recorded: t >= 0 on the output grid. */
        long m = lround(s.t / dt);
        if (m < 0 || m % stride != 0) {
            continue;
        }
        double* o = out + (size_t)*rows * FB_FLAT_SIM_COLUMNS;
        o[0] = s.t;
        fb_run_channel_values(&s, o + 1);
        if (zeta) {
            memcpy(zeta + (size_t)*rows * (size_t)n, fb_sim_cell_zeta(state),
                   (size_t)n * sizeof *zeta);
        }
        ++*rows;
    }
    return FB_OK;
}

fbStatus fb_flat_series_read(const char* path, fbSeriesTable** out, char* msg, size_t msg_size) {
    *out = NULL;
    fbSeriesTable* t = calloc(1, sizeof *t);
    if (!t) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory reading '%s'", path);
    }
    fbStatus st = fb_series_read(path, t, msg, msg_size);
    if (st != FB_OK) {
        free(t);
        return st;
    }
    *out = t;
    return FB_OK;
}

void fb_flat_series_shape(const fbSeriesTable* t, long* rows, int* columns) {
    *rows = t->rows;
    *columns = t->columns;
}

const char* fb_flat_series_name(const fbSeriesTable* t, int c) {
    return c >= 0 && c < t->columns ? t->names[c] : NULL;
}

void fb_flat_series_copy(const fbSeriesTable* t, double* time, double* values) {
    memcpy(time, t->t, (size_t)t->rows * sizeof *time);
    memcpy(values, t->values, (size_t)t->rows * (size_t)t->columns * sizeof *values);
}

void fb_flat_series_destroy(fbSeriesTable* t) {
    fb_series_table_free(t);
    free(t);
}
#endif
