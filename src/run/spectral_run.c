/* The frequency domain of a case (spectral.h, fb_spectral_case): the case resolved as the time
 * domain resolves it, its files read, the grid of components and the baseline model built. */
#include <freeboard/waves_io.h>
#include <freeboard/spectral.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/run.h>
#include "bridge_run_private.h"

#include "bridge_private.h"
#include "forcing.h"
#include "internal.h"
#include "spectral_plan.h"

/* The girder stations of a bridge case: its list, or one at each pontoon's girder node. */
static fbStatus case_stations(const fbCaseDef* d, const fbBridge* bridge, fbBridgeStation** out,
                              int* count, char* msg, size_t msg_size) {
    const fbBridgeSimDef* b = &d->bridge;
    int n = b->force_station_count > 0 ? b->force_station_count : bridge->pontoon_count;
    fbBridgeStation* st = calloc((size_t)(n > 0 ? n : 1), sizeof *st);
    if (!st) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the girder stations");
    }
    for (int i = 0; i < n; ++i) {
        if (b->force_station_count == 0) {
            st[i] = fb_bridge_station_at_pontoon(bridge, i);
        } else if (fb_bridge_station_locate(bridge, b->force_stations[i], &st[i]) != FB_OK) {
            snprintf(msg, msg_size,
                     "bridge.force_stations: item %d (%g m) must lie on the girder, 0 to %g m "
                     "from its start",
                     i + 1, b->force_stations[i], b->bridge.length);
            free(st);
            return FB_ERR_INVALID;
        }
    }
    *out = st;
    *count = n;
    return FB_OK;
}

/* The resolution of fb_run_create / fb_bridge_run_create. */
static void case_resolve(fbCaseDef* d) {
    if (d->bridge.bridge.pontoon_count > 0) {
        fb_case_resolve_bridge(d);
        int heading_auto = isnan(d->model.nu_heading);
        fb_case_resolve_nu(d);
        if (heading_auto) {
            d->bridge.nu_sea_direction = d->model.nu_heading + d->sim.heading;
            d->model.nu_heading = NAN;
        }
    } else {
        fb_case_resolve_nu(d);
        if (d->body.mass <= 0.0 && d->body.wamit_prefix[0] == '\0') {
            d->body.mass = d->water.density * fb_plan_area(&d->pontoon) * d->pontoon.draft;
        }
    }
    d->waves.ramp = d->sim.ramp;
    d->sim.deck = FB_DECK_OFF;
    /* The frequency domain takes A(w), B(w) from the table (the memory's own form); the time
     * domain's state-space fit of the memory is not needed: the convolution's model has the same
     * A_inf, and the instantaneous part K0 it puts into the bridge's damping band is taken out
     * again (the same numbers to rounding). */
    if (d->body.radiation_memory == FB_MEMORY_STATE_SPACE ||
        d->body.radiation_memory == FB_MEMORY_STATE_SPACE_ONLY) {
        d->body.radiation_memory = FB_MEMORY_CONVOLUTION;
    }
}

/* The pontoons' arc lengths into a bridge's result. */
static fbStatus result_stations(fbSpectralResult* r, const fbBridge* br) {
    r->pontoon_s = malloc((size_t)br->pontoon_count * sizeof *r->pontoon_s);
    if (!r->pontoon_s) {
        return FB_ERR_NOMEM;
    }
    for (int p = 0; p < br->pontoon_count; ++p) {
        r->pontoon_s[p] = br->pontoons[p].station;
    }
    return FB_OK;
}

/* The first model of a refined case, kept so that the later rounds' models take its radiation
 * memory (the same data, dt and memory time: the same numbers) instead of making it again
 * (unit_prepare). */
typedef struct Like {
    fbBridgeSim* bridge;
    fbSim* sim;
    fbWaves* waves; /* the kept model's */
} Like;

static void like_free(Like* like) {
    fb_bridge_sim_destroy(like->bridge);
    fb_sim_destroy(like->sim);
    fb_waves_destroy(like->waves);
    memset(like, 0, sizeof *like);
}

/* The bridge's model and its solution. */
static fbStatus case_bridge(fbCaseDef* d, const fbWaves* waves, const fbSpectralDef* sdef,
                            fbSpectralResult** out, char* msg, size_t msg_size) {
    fbBridgeSim* model = NULL;
    fbBridgeStation* st = NULL;
    int ns = 0;
    fbStatus s = fb_bridge_sim_create(&d->bridge, &d->pontoon, &d->deck, &d->model, &d->water,
                                      &d->body, &d->sim, waves, &model, msg, msg_size);
    if (s == FB_OK) {
        s = case_stations(d, fb_bridge_sim_bridge(model), &st, &ns, msg, msg_size);
    }
    if (s == FB_OK) {
        s = fb_spectral_bridge(model, d->model.alpha, st, ns, sdef, out, msg, msg_size);
    }
    if (s == FB_OK) {
        s = result_stations(*out, fb_bridge_sim_bridge(model));
        if (s != FB_OK) {
            fb_spectral_result_destroy(*out);
            *out = NULL;
        }
    }
    free(st);
    fb_bridge_sim_destroy(model);
    return s;
}

/* The single pontoon's model and its solution. */
static fbStatus case_sim(fbCaseDef* d, const fbWaves* waves, const fbSpectralDef* sdef,
                         fbSpectralResult** out, char* msg, size_t msg_size) {
    fbSim* sim = NULL;
    fbStatus st = fb_sim_create(&d->pontoon, &d->deck, &d->model, &d->water, &d->body, &d->sim,
                                waves, &sim, msg, msg_size);
    if (st == FB_OK) {
        st = fb_spectral_sim(sim, d->model.alpha, sdef, out, msg, msg_size);
    }
    fb_sim_destroy(sim);
    return st;
}

static int case_refinable(const fbCaseDef* d);
static fbStatus case_refined(fbCaseDef* d, int frequencies, const fbSpectralDef* sdef,
                             fbSpectralResult** out, char* msg, size_t msg_size);

fbStatus fb_spectral_case(const fbCaseDef* def, const char* case_path, int frequencies,
                          const fbSpectralDef* sdef, fbSpectralResult** out, fbCaseDef* resolved,
                          char* msg, size_t msg_size) {
    *out = NULL;
    fbStatus st = fb_case_validate(def, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbCaseDef* d = malloc(sizeof *d);
    if (!d) {
        return FB_ERR_NOMEM;
    }
    *d = *def;
    case_resolve(d);
    fbSpectralDef defaults = fb_spectral_def_default();
    if (!sdef) {
        sdef = &defaults;
    }

    /* The grid of components, the hydrodynamic files, the model and its solution. */
    fbWaveTables* tables = NULL;
    fbWaves* waves = NULL;
    fbRunFiles files;
    memset(&files, 0, sizeof files);
    st = fb_wave_tables_load(&d->waves, case_path, &tables, msg, msg_size);
    if (st == FB_OK) {
        st = fb_waves_create_grid(&d->waves, d->water.gravity, d->sim.ramp, frequencies, &waves,
                                  msg, msg_size);
    }
    if (st == FB_OK) {
        st = fb_run_load_files(d, case_path, &files, msg, msg_size);
    }
    if (st == FB_OK && sdef->refine && case_refinable(d)) {
        st = case_refined(d, frequencies, sdef, out, msg, msg_size);
    } else if (st == FB_OK && d->bridge.bridge.pontoon_count > 0) {
        st = case_bridge(d, waves, sdef, out, msg, msg_size);
    } else if (st == FB_OK) {
        st = case_sim(d, waves, sdef, out, msg, msg_size);
    }
    if (st == FB_OK && resolved) {
        *resolved = *d;
        resolved->body.radiation_memory = def->body.radiation_memory; /* as the case asks */
    }
    fb_run_files_free(&files);
    fb_waves_destroy(waves);
    fb_wave_tables_destroy(tables);
    free(d);
    return st;
}

/* ---- Many sea states on one case ------------------------------------------------------------- */

/* Whether a case's linear model is the same in every sea state: nu constant or per component
 * (not the table at the sea's period and heading), no CFD rule or coefficients file (chosen at
 * the sea's KC and period), WAMIT coefficients not at the sea's peak frequency, spectra given by
 * formula. */
static int model_independent_of_sea(const fbCaseDef* d) {
    if (d->model.nu_mode == FB_NU_TABLE || d->body.viscous == FB_VISCOUS_CFD ||
        d->body.coefficients_path[0] != '\0' ||
        (d->body.wamit_prefix[0] != '\0' && !d->body.radiation_memory &&
         !(d->body.frequency > 0.0))) {
        return 0;
    }
    const fbWaveDef* w = &d->waves;
    int n = w->sea.spectrum == FB_SPECTRUM_SUM ? w->component_count : 1;
    for (int s = 0; s < n; ++s) {
        const fbSeaStateDef* sea = w->sea.spectrum == FB_SPECTRUM_SUM ? &w->components[s] : &w->sea;
        if (sea->spectrum != FB_SPECTRUM_JONSWAP && sea->spectrum != FB_SPECTRUM_PM) {
            return 0;
        }
    }
    return 1;
}

/* One sea state of a case: its definition alone, its directions [rad] and weights. */
typedef struct Sea {
    fbWaves* waves; /* for S(w) and the band */
    int nd;
    double beta[721], weight[721];
} Sea;

static fbStatus sea_make(const fbCaseDef* d, int s, Sea* out, char* msg, size_t msg_size) {
    const fbWaveDef* w = &d->waves;
    fbWaveDef one = *w;
    one.sea = w->sea.spectrum == FB_SPECTRUM_SUM ? w->components[s] : w->sea;
    one.component_count = 0;
    fbStatus st =
        fb_waves_create(&one, d->water.gravity, 0.0, d->sim.ramp, &out->waves, msg, msg_size);
    out->nd = one.sea.spreading == FB_SPREADING_NONE ? 1 : w->directions;
    double offset[721];
    if (st == FB_OK) {
        st = fb_spreading_directions(one.sea.spreading, one.sea.spreading_exponent, out->nd,
                                     w->direction_rule, offset, out->weight);
    }
    for (int k = 0; st == FB_OK && k < out->nd; ++k) {
        out->beta[k] = one.sea.direction * FB_PI / 180.0 + offset[k];
    }
    return st;
}

static int sea_count(const fbCaseDef* d) {
    return d->waves.sea.spectrum == FB_SPECTRUM_SUM ? d->waves.component_count : 1;
}

static int cmp_double(const void* a, const void* b) {
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

/* The unit components: the union of the cases' bands on `frequencies` midpoints, times the union
 * of their directions. */
typedef struct Unit {
    int nf, nb;
    double* beta;    /* nb distinct directions [rad] */
    double *wq, *dq; /* nf frequencies, the midpoints of intervals of these widths [rad/s] */
    double *w, *b;   /* nf x nb components */
} Unit;

/* The components of the frequencies wq times the directions. */
static fbStatus unit_components(Unit* u) {
    size_t J = (size_t)u->nf * (size_t)u->nb;
    free(u->w);
    free(u->b);
    u->w = malloc(J * sizeof *u->w);
    u->b = malloc(J * sizeof *u->b);
    if (!u->w || !u->b) {
        return FB_ERR_NOMEM;
    }
    for (int q = 0; q < u->nf; ++q) {
        for (int d = 0; d < u->nb; ++d) {
            u->w[(size_t)q * (size_t)u->nb + (size_t)d] = u->wq[q];
            u->b[(size_t)q * (size_t)u->nb + (size_t)d] = u->beta[d];
        }
    }
    return FB_OK;
}

static fbStatus unit_make(const fbCaseDef* cases, int count, int frequencies, Unit* u, char* msg,
                          size_t msg_size) {
    memset(u, 0, sizeof *u);
    double lo = INFINITY, hi = 0.0;
    size_t cap = 0, nb = 0;
    fbStatus st = FB_OK;
    Sea* sea = malloc(sizeof *sea);
    if (!sea) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sea state");
    }
    for (int i = 0; st == FB_OK && i < count; ++i) {
        for (int s = 0; st == FB_OK && s < sea_count(&cases[i]); ++s) {
            st = sea_make(&cases[i], s, sea, msg, msg_size);
            if (st == FB_OK) {
                double a, b;
                fb_waves_band(sea->waves, &a, &b);
                if (b > a) {
                    lo = fmin(lo, a);
                    hi = fmax(hi, b);
                }
                if (nb + (size_t)sea->nd > cap) {
                    cap = 2 * (nb + (size_t)sea->nd);
                    double* p = realloc(u->beta, cap * sizeof *p);
                    st = p ? FB_OK : FB_ERR_NOMEM;
                    u->beta = p ? p : u->beta;
                }
                for (int k = 0; st == FB_OK && k < sea->nd; ++k) {
                    u->beta[nb++] = sea->beta[k];
                }
            }
            fb_waves_destroy(sea->waves);
        }
    }
    free(sea);
    if (st != FB_OK || !(hi > lo)) {
        free(u->beta);
        u->beta = NULL;
        return st != FB_OK
                   ? st
                   : fb_fail(FB_ERR_INVALID, msg, msg_size, "waves: no sea state has waves");
    }
    qsort(u->beta, nb, sizeof *u->beta, cmp_double);
    size_t k = 0;
    for (size_t i = 0; i < nb; ++i) {
        if (k == 0 || u->beta[i] != u->beta[k - 1]) {
            u->beta[k++] = u->beta[i];
        }
    }
    u->nb = (int)k;
    u->nf = frequencies;
    u->wq = malloc((size_t)frequencies * sizeof *u->wq);
    u->dq = malloc((size_t)frequencies * sizeof *u->dq);
    if (!u->wq || !u->dq) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the frequency grid");
    }
    for (int q = 0; q < frequencies; ++q) {
        u->dq[q] = (hi - lo) / frequencies;
        u->wq[q] = lo + (q + 0.5) * u->dq[q];
    }
    return unit_components(u);
}

static void unit_free(Unit* u) {
    free(u->beta);
    free(u->wq);
    free(u->dq);
    free(u->w);
    free(u->b);
}

/* A case's amplitudes on the unit components: a = sqrt(2 sum_s S_s(w) D_sd dw) at each of its
 * sea states' directions, zero elsewhere. */
static fbStatus unit_amplitudes(const Unit* u, const fbCaseDef* d, int cut_weakest, double* a,
                                char* msg, size_t msg_size) {
    size_t J = (size_t)u->nf * (size_t)u->nb;
    for (size_t j = 0; j < J; ++j) {
        a[j] = 0.0;
    }
    Sea* sea = malloc(sizeof *sea);
    fbStatus st = sea ? FB_OK : FB_ERR_NOMEM;
    for (int s = 0; st == FB_OK && s < sea_count(d); ++s) {
        st = sea_make(d, s, sea, msg, msg_size);
        for (int k = 0; st == FB_OK && k < sea->nd; ++k) {
            double* hit =
                bsearch(&sea->beta[k], u->beta, (size_t)u->nb, sizeof *u->beta, cmp_double);
            size_t col = (size_t)(hit - u->beta);
            for (int q = 0; hit && q < u->nf; ++q) {
                a[(size_t)q * (size_t)u->nb + col] +=
                    2.0 * fb_waves_spectrum(sea->waves, u->wq[q]) * sea->weight[k] * u->dq[q];
            }
        }
        fb_waves_destroy(sea->waves);
    }
    free(sea);
    /* The components that carry the least variance, together no more than the part of m0 the
     * time domain's cut-off leaves out (1 - waves.cutoff), are dropped: as in the case's own band
     * (fb_waves_band), and they are the ones not solved for. */
    if (st == FB_OK && !cut_weakest) {
        for (size_t j = 0; j < J; ++j) {
            a[j] = sqrt(a[j]);
        }
        return st;
    }
    double* sorted = st == FB_OK ? malloc(J * sizeof *sorted) : NULL;
    if (st == FB_OK && !sorted) {
        st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the frequency grid");
    }
    if (sorted) {
        double total = 0.0, cum = 0.0, cut = -1.0;
        for (size_t j = 0; j < J; ++j) {
            sorted[j] = a[j];
            total += a[j];
        }
        qsort(sorted, J, sizeof *sorted, cmp_double);
        for (size_t j = 0; j < J && cum + sorted[j] <= (1.0 - d->waves.cutoff) * total; ++j) {
            cum += sorted[j];
            cut = sorted[j];
        }
        for (size_t j = 0; j < J; ++j) {
            a[j] = a[j] > cut ? sqrt(a[j]) : 0.0;
        }
        free(sorted);
    }
    return st;
}

/* A sea state's place in the order of the runs: by its first sea state's direction, peak
 * period, height. */
typedef struct CaseKey {
    double k[3];
    int index;
} CaseKey;

static int key_cmp(const void* a, const void* b) {
    const CaseKey* x = a;
    const CaseKey* y = b;
    for (int i = 0; i < 3; ++i) {
        if (x->k[i] != y->k[i]) {
            return x->k[i] < y->k[i] ? -1 : 1;
        }
    }
    return (x->index > y->index) - (x->index < y->index);
}

/* The shared model on the unit components, and each case's solution on it. */
static fbStatus sea_states_reused(fbCaseDef* cases, int count, const char* case_path,
                                  int frequencies, fbSpectralCaseFn fn, void* user, char* msg,
                                  size_t msg_size) {
    Unit u;
    fbStatus st = unit_make(cases, count, frequencies, &u, msg, msg_size);
    fbCaseDef* d = &cases[0];
    fbWaves* waves = NULL;
    fbRunFiles files;
    memset(&files, 0, sizeof files);
    if (st == FB_OK) {
        st = fb_waves_create_unit(&d->waves, d->water.gravity, d->sim.ramp, u.nf * u.nb, u.w, u.b,
                                  &waves, msg, msg_size);
    }
    if (st == FB_OK) {
        st = fb_run_load_files(d, case_path, &files, msg, msg_size);
    }
    fbSim* sim = NULL;
    fbBridgeSim* bridge = NULL;
    fbBridgeStation* stations = NULL;
    int ns = 0;
    if (st == FB_OK && d->bridge.bridge.pontoon_count > 0) {
        st = fb_bridge_sim_create(&d->bridge, &d->pontoon, &d->deck, &d->model, &d->water, &d->body,
                                  &d->sim, waves, &bridge, msg, msg_size);
        if (st == FB_OK) {
            st = case_stations(d, fb_bridge_sim_bridge(bridge), &stations, &ns, msg, msg_size);
        }
    } else if (st == FB_OK) {
        st = fb_sim_create(&d->pontoon, &d->deck, &d->model, &d->water, &d->body, &d->sim, waves,
                           &sim, msg, msg_size);
    }
    /* The plan: every unit component's loads once, each sea state weighting them. */
    fbSpectralPlan* plan = NULL;
    if (st == FB_OK) {
        st = bridge ? fb_spectral_plan_bridge(bridge, d->model.alpha, stations, ns, 1, &plan, msg,
                                              msg_size)
                    : fb_spectral_plan_sim(sim, d->model.alpha, &plan, msg, msg_size);
    }
    double* a = st == FB_OK ? malloc((size_t)u.nf * (size_t)u.nb * sizeof *a) : NULL;
    if (st == FB_OK && !a) {
        st = FB_ERR_NOMEM;
    }
    /* The sea states in an order where neighbours are alike (direction, then Tp, then Hs), so
     * that each linearisation starts near its fixed point. */
    CaseKey* order = st == FB_OK ? malloc((size_t)count * sizeof *order) : NULL;
    if (st == FB_OK && !order) {
        st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sea states' order");
    }
    for (int i = 0; order && i < count; ++i) {
        const fbWaveDef* w = &cases[i].waves;
        const fbSeaStateDef* p = w->sea.spectrum == FB_SPECTRUM_SUM ? &w->components[0] : &w->sea;
        order[i] = (CaseKey){{p->direction, p->tp, p->hs}, i};
    }
    if (order) {
        qsort(order, (size_t)count, sizeof *order, key_cmp);
    }
    fbSpectralResult* prev = NULL;
    for (int n = 0; st == FB_OK && n < count; ++n) {
        int i = order[n].index;
        st = unit_amplitudes(&u, &cases[i], 1, a, msg, msg_size);
        fbSpectralDef sd = fb_spectral_def_default();
        sd.amplitude = a;
        sd.sigma_start = prev ? prev->sigma : NULL; /* the neighbour's fixed point */
        fbSpectralResult* r = NULL;
        if (st == FB_OK) {
            st = fb_spectral_plan_solve(plan, &sd, &r, msg, msg_size);
        }
        if (st == FB_OK && bridge) {
            st = result_stations(r, fb_bridge_sim_bridge(bridge));
        }
        if (st == FB_OK && fn(user, i, r) != 0) {
            fb_spectral_result_destroy(r);
            break;
        }
        fb_spectral_result_destroy(prev);
        prev = r;
    }
    fb_spectral_result_destroy(prev);
    free(order);
    free(a);
    fb_spectral_plan_destroy(plan);
    free(stations);
    fb_sim_destroy(sim);
    fb_bridge_sim_destroy(bridge);
    fb_run_files_free(&files);
    fb_waves_destroy(waves);
    unit_free(&u);
    return st;
}

fbStatus fb_spectral_sea_states(const fbCaseDef* cases, int count, const char* case_path,
                                int frequencies, fbSpectralCaseFn fn, void* user, int* reused,
                                char* msg, size_t msg_size) {
    if (reused) {
        *reused = 0;
    }
    fbCaseDef* d = malloc((size_t)(count > 0 ? count : 1) * sizeof *d);
    if (!d) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sea states' cases");
    }
    fbStatus st = FB_OK;
    for (int i = 0; st == FB_OK && i < count; ++i) {
        st = fb_case_validate(&cases[i], msg, msg_size);
        d[i] = cases[i];
        case_resolve(&d[i]);
    }
    if (st == FB_OK && count > 0 && model_independent_of_sea(&d[0])) {
        if (reused) {
            *reused = 1;
        }
        st = sea_states_reused(d, count, case_path, frequencies, fn, user, msg, msg_size);
        free(d);
        return st;
    }
    /* Each case built and solved on its own, from the previous fixed point. */
    fbSpectralResult* prev = NULL;
    for (int i = 0; st == FB_OK && i < count; ++i) {
        fbSpectralDef sd = fb_spectral_def_default();
        sd.sigma_start = prev ? prev->sigma : NULL;
        fbSpectralResult* r = NULL;
        st = fb_spectral_case(&cases[i], case_path, frequencies, &sd, &r, NULL, msg, msg_size);
        if (st == FB_OK && fn(user, i, r) != 0) {
            fb_spectral_result_destroy(r);
            break;
        }
        fb_spectral_result_destroy(prev);
        prev = r;
    }
    fb_spectral_result_destroy(prev);
    free(d);
    return st;
}

/* ---- The refined grid of one case ------------------------------------------------------------ */

/* The adaptive grid (spectral.h, fbSpectralDef.refine). The spectra of a bridge are full of
 * structure narrower than a uniform grid: its girder modes in the wave band are lightly damped,
 * and the loads of pontoons kilometres apart interfere with a phase k . x that turns quickly with
 * the frequency. The midpoint rule converges only once that structure is resolved, so every
 * interval is split in three (the middle one keeps the midpoint and its solution), and a split's
 * children are split again where the split changed some channel's m0 by more than the
 * tolerance times the interval's share of the band. The drag's linearisation is held at the first
 * grid's fixed point while the grid is refined (each new frequency is solved once), and then the
 * final grid is solved to its own fixed point. */
#define REFINE_ROUNDS 16
#define REFINE_BLOCKS 20
#define REFINE_MAX 40000

/* Whether the sea has densities for the unit components (JONSWAP, PM, tables) and waves. */
static int case_refinable(const fbCaseDef* d) {
    const fbWaveDef* w = &d->waves;
    int n = sea_count(d), waves = 0;
    for (int s = 0; s < n; ++s) {
        const fbSeaStateDef* sea = w->sea.spectrum == FB_SPECTRUM_SUM ? &w->components[s] : &w->sea;
        if (sea->spectrum != FB_SPECTRUM_JONSWAP && sea->spectrum != FB_SPECTRUM_PM &&
            sea->spectrum != FB_SPECTRUM_TABLE) {
            return 0;
        }
        waves = waves || sea->hs > 0.0;
    }
    return waves;
}

/* The case's model on the unit components of a grid, its plan and the sea's weights, for one
 * solve or several (the refined grid's passes). */
typedef struct Prepared {
    fbWaves* waves;
    fbBridgeSim* bridge;
    fbSim* sim;
    int owned; /* 0: the model and its waves are the Like's */
    fbBridgeStation* stations;
    int ns;
    fbSpectralPlan* plan;
    double* a; /* the amplitude factors */
} Prepared;

static void prepared_free(Prepared* p) {
    fb_spectral_plan_destroy(p->plan);
    free(p->stations);
    free(p->a);
    if (p->owned) {
        fb_bridge_sim_destroy(p->bridge);
        fb_sim_destroy(p->sim);
        fb_waves_destroy(p->waves);
    }
    memset(p, 0, sizeof *p);
}

/* The model of u's components weighted by the case's sea (the weakest components cut as the time
 * domain's band cuts them, or all kept). `like` (may be NULL): its model gives the radiation
 * memory; one made while it holds none is kept in it. */
static fbStatus unit_prepare(fbCaseDef* d, const Unit* u, int cut, Like* like, Prepared* p,
                             char* msg, size_t msg_size) {
    memset(p, 0, sizeof *p);
    p->owned = 1;
    p->a = malloc((size_t)u->nf * (size_t)u->nb * sizeof *p->a);
    fbStatus st = p->a ? FB_OK : FB_ERR_NOMEM;
    if (st == FB_OK) {
        st = fb_waves_create_unit(&d->waves, d->water.gravity, d->sim.ramp, u->nf * u->nb, u->w,
                                  u->b, &p->waves, msg, msg_size);
    }
    if (st == FB_OK) {
        st = unit_amplitudes(u, d, cut, p->a, msg, msg_size);
    }
    if (st == FB_OK && d->bridge.bridge.pontoon_count > 0) {
        st = fb_bridge_sim_create_like(&d->bridge, &d->pontoon, &d->deck, &d->model, &d->water,
                                       &d->body, &d->sim, p->waves, like ? like->bridge : NULL,
                                       &p->bridge, msg, msg_size);
        if (st == FB_OK) {
            st = case_stations(d, fb_bridge_sim_bridge(p->bridge), &p->stations, &p->ns, msg,
                               msg_size);
        }
        if (st == FB_OK) {
            st = fb_spectral_plan_bridge(p->bridge, d->model.alpha, p->stations, p->ns, 0, &p->plan,
                                         msg, msg_size);
        }
    } else if (st == FB_OK) {
        st = fb_sim_create_like(&d->pontoon, &d->deck, &d->model, &d->water, &d->body, &d->sim,
                                p->waves, like ? like->sim : NULL, &p->sim, msg, msg_size);
        if (st == FB_OK) {
            st = fb_spectral_plan_sim(p->sim, d->model.alpha, &p->plan, msg, msg_size);
        }
    }
    if (st == FB_OK && like && !like->bridge && !like->sim) {
        /* Kept: the model and its waves live as long as the Like. */
        like->bridge = p->bridge;
        like->sim = p->sim;
        like->waves = p->waves;
        p->owned = 0;
    }
    if (st != FB_OK) {
        prepared_free(p);
    }
    return st;
}

/* One solve of a prepared model with its sea's weights. */
static fbStatus prepared_solve(const Prepared* p, const fbSpectralDef* sdef, fbSpectralResult** out,
                               char* msg, size_t msg_size) {
    fbSpectralDef sd = *sdef;
    sd.amplitude = p->a;
    fbStatus st = fb_spectral_plan_solve(p->plan, &sd, out, msg, msg_size);
    if (st == FB_OK && p->bridge) {
        st = result_stations(*out, fb_bridge_sim_bridge(p->bridge));
        if (st != FB_OK) {
            fb_spectral_result_destroy(*out);
            *out = NULL;
        }
    }
    return st;
}

/* The result of a prepared model's last fb_spectral_plan_iterate. */
static fbStatus prepared_result(const Prepared* p, const fbSpectralDef* sdef,
                                fbSpectralResult** out, char* msg, size_t msg_size) {
    fbSpectralDef sd = *sdef;
    sd.amplitude = p->a;
    fbStatus st = fb_spectral_plan_result(p->plan, &sd, out, msg, msg_size);
    if (st == FB_OK && p->bridge) {
        st = result_stations(*out, fb_bridge_sim_bridge(p->bridge));
        if (st != FB_OK) {
            fb_spectral_result_destroy(*out);
            *out = NULL;
        }
    }
    return st;
}

/* The case's model on the unit components of u and its solution (unit_prepare's arguments). */
static fbStatus unit_solve(fbCaseDef* d, const Unit* u, const fbSpectralDef* sdef, int cut,
                           Like* like, fbSpectralResult** out, char* msg, size_t msg_size) {
    Prepared p;
    fbStatus st = unit_prepare(d, u, cut, like, &p, msg, msg_size);
    if (st == FB_OK) {
        st = prepared_solve(&p, sdef, out, msg, msg_size);
    }
    prepared_free(&p);
    return st;
}

/* The refined grid: its intervals (midpoint wq, width dq, increasing), each one's density of every
 * channel, and whether it is to be split in the next round. */
typedef struct Grid {
    int n, cap, channels;
    double *wq, *dq, *S; /* S: n x channels */
    int nv;              /* pontoons x FB_SPECTRAL_SIGMAS */
    double* V;           /* n x nv: the densities of the linearisation's variances */
    unsigned char* split;
    int* block;          /* n: the block of the first grid an interval lies in */
    int blocks;          /* REFINE_BLOCKS, or fewer intervals */
    double* block_width; /* blocks [rad/s] */
    double* m0;          /* channels: the m0 on the grid */
    double top;          /* the largest m0 */
    double band;         /* the width of the band [rad/s] */
} Grid;

static void grid_free(Grid* g) {
    free(g->wq);
    free(g->dq);
    free(g->S);
    free(g->V);
    free(g->split);
    free(g->block);
    free(g->block_width);
    free(g->m0);
}

static fbStatus grid_reserve(Grid* g, int n) {
    if (n <= g->cap) {
        return FB_OK;
    }
    int cap = 2 * n;
    double* wq = realloc(g->wq, (size_t)cap * sizeof *wq);
    g->wq = wq ? wq : g->wq;
    double* dq = realloc(g->dq, (size_t)cap * sizeof *dq);
    g->dq = dq ? dq : g->dq;
    double* S = realloc(g->S, (size_t)cap * (size_t)g->channels * sizeof *S);
    g->S = S ? S : g->S;
    double* V = realloc(g->V, (size_t)cap * (size_t)g->nv * sizeof *V);
    g->V = V ? V : g->V;
    unsigned char* split = realloc(g->split, (size_t)cap);
    g->split = split ? split : g->split;
    int* block = realloc(g->block, (size_t)cap * sizeof *block);
    g->block = block ? block : g->block;
    if (!wq || !dq || !S || !V || !split || !block) {
        return FB_ERR_NOMEM;
    }
    g->cap = cap;
    return FB_OK;
}

/* Interval q's densities from a solution on unit components: the variance of its frequency
 * (zero when the solution left it out) over the interval's width. */
static void grid_take(Grid* g, int q, const fbSpectralResult* r, int f) {
    double* S = g->S + (size_t)q * (size_t)g->channels;
    for (int c = 0; c < g->channels; ++c) {
        S[c] = f < 0
                   ? 0.0
                   : r->S[(size_t)c * (size_t)r->frequency_count + (size_t)f] * r->dw[f] / g->dq[q];
    }
    double* V = g->V + (size_t)q * (size_t)g->nv;
    for (int i = 0; i < g->nv; ++i) {
        V[i] = f < 0 ? 0.0 : r->variance_w[(size_t)f * (size_t)g->nv + (size_t)i] / g->dq[q];
    }
}

/* The index of frequency w in a result (its increasing axis), or -1. */
static int result_frequency(const fbSpectralResult* r, double w) {
    int lo = 0, hi = r->frequency_count - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (r->w[mid] == w) {
            return mid;
        }
        if (r->w[mid] < w) {
            lo = mid + 1;
        } else {
            hi = mid - 1;
        }
    }
    return -1;
}

static void grid_moments(Grid* g) {
    g->top = 0.0;
    for (int c = 0; c < g->channels; ++c) {
        double m0 = 0.0;
        for (int q = 0; q < g->n; ++q) {
            m0 += g->S[(size_t)q * (size_t)g->channels + (size_t)c] * g->dq[q];
        }
        g->m0[c] = m0;
        g->top = fmax(g->top, m0);
    }
}

/* The first grid's intervals from its solution, every one to be split. */
static fbStatus grid_start(Grid* g, const Unit* u, const fbSpectralResult* r) {
    memset(g, 0, sizeof *g);
    g->channels = r->channel_count;
    g->nv = r->pontoon_count * FB_SPECTRAL_SIGMAS;
    g->blocks = u->nf < REFINE_BLOCKS ? u->nf : REFINE_BLOCKS;
    g->m0 = malloc((size_t)g->channels * sizeof *g->m0);
    g->block_width = calloc((size_t)g->blocks, sizeof *g->block_width);
    if (!g->m0 || !g->block_width || grid_reserve(g, u->nf) != FB_OK) {
        return FB_ERR_NOMEM;
    }
    g->n = u->nf;
    g->band = 0.0;
    for (int q = 0; q < u->nf; ++q) {
        g->wq[q] = u->wq[q];
        g->dq[q] = u->dq[q];
        g->band += u->dq[q];
        g->split[q] = 1;
        g->block[q] = (int)((long)q * g->blocks / u->nf);
        g->block_width[g->block[q]] += u->dq[q];
        grid_take(g, q, r, result_frequency(r, u->wq[q]));
    }
    grid_moments(g);
    return FB_OK;
}

/* The new frequencies of a round (the outer thirds of every interval to split) as unit
 * components. */
static fbStatus grid_new_unit(const Grid* g, const Unit* base, Unit* u) {
    memset(u, 0, sizeof *u);
    int n = 0;
    for (int q = 0; q < g->n; ++q) {
        n += g->split[q] ? 2 : 0;
    }
    u->nb = base->nb;
    u->beta = malloc((size_t)u->nb * sizeof *u->beta);
    u->wq = malloc((size_t)(n > 0 ? n : 1) * sizeof *u->wq);
    u->dq = malloc((size_t)(n > 0 ? n : 1) * sizeof *u->dq);
    if (!u->beta || !u->wq || !u->dq) {
        return FB_ERR_NOMEM;
    }
    memcpy(u->beta, base->beta, (size_t)u->nb * sizeof *u->beta);
    for (int q = 0; q < g->n; ++q) {
        for (int i = -1; g->split[q] && i <= 1; i += 2) {
            u->wq[u->nf] = g->wq[q] + i * g->dq[q] / 3.0;
            u->dq[u->nf++] = g->dq[q] / 3.0;
        }
    }
    return unit_components(u);
}

/* Splits the flagged intervals with the new frequencies' solution, and flags every interval of a
 * block for the next round when the split changed some channel's m0 over the block by more than
 * the tolerance (relative, times the block's share of the band). Returns the number flagged, or
 * -1 (no memory). */
static int grid_split(Grid* g, const fbSpectralResult* r) {
    int n = 0;
    for (int q = 0; q < g->n; ++q) {
        n += g->split[q] ? 3 : 1;
    }
    const size_t C = (size_t)g->channels;
    double* change = calloc((size_t)g->blocks * C, sizeof *change);
    if (!change || grid_reserve(g, n) != FB_OK) {
        free(change);
        return -1;
    }
    /* The middle third keeps its interval's place and densities, the outer thirds go to the end
     * (the intervals are ordered by frequency only in grid_unit): nothing is moved. */
    const int old = g->n;
    for (int q = 0, k = old; q < old; ++q) {
        if (!g->split[q]) {
            continue;
        }
        int blk = g->block[q];
        double w = g->wq[q], d = g->dq[q] / 3.0;
        g->dq[q] = d;
        for (int i = -1; i <= 1; i += 2, ++k) {
            g->wq[k] = w + i * d;
            g->dq[k] = d;
            g->block[k] = blk;
            grid_take(g, k, r, result_frequency(r, g->wq[k]));
        }
        /* The change of the interval's contribution to each m0, summed over its block. */
        const double *L = g->S + (size_t)(k - 2) * C, *M = g->S + (size_t)q * C, *R = L + C;
        double* sum = change + (size_t)blk * C;
        for (size_t c = 0; c < C; ++c) {
            sum[c] += (L[c] + R[c] - 2.0 * M[c]) * d;
        }
    }
    g->n = n;
    grid_moments(g);
    /* The blocks to split again. */
    unsigned char* again = calloc((size_t)g->blocks, 1);
    if (!again) {
        free(change);
        return -1;
    }
    for (int b = 0; b < g->blocks; ++b) {
        double limit = FB_SPECTRAL_REFINE_TOLERANCE * g->block_width[b] / g->band;
        for (size_t c = 0; c < C && !again[b]; ++c) {
            double m0 = g->m0[c];
            again[b] = m0 > 1e-20 * g->top && fabs(change[(size_t)b * C + c]) > limit * m0;
        }
    }
    int flagged = 0;
    for (int q = 0; q < g->n; ++q) {
        g->split[q] = again[g->block[q]];
        flagged += g->split[q];
    }
    free(again);
    free(change);
    return flagged;
}

/* An interval of the grid, its midpoint first (ordered by cmp_double). */
typedef struct Interval {
    double w, d;
} Interval;

/* The refined grid as unit components. */
static fbStatus grid_unit(const Grid* g, const Unit* base, Unit* u) {
    memset(u, 0, sizeof *u);
    u->nb = base->nb;
    u->nf = g->n;
    u->beta = malloc((size_t)u->nb * sizeof *u->beta);
    u->wq = malloc((size_t)g->n * sizeof *u->wq);
    u->dq = malloc((size_t)g->n * sizeof *u->dq);
    if (!u->beta || !u->wq || !u->dq) {
        return FB_ERR_NOMEM;
    }
    memcpy(u->beta, base->beta, (size_t)u->nb * sizeof *u->beta);
    /* The intervals in the order of their frequencies. */
    Interval* iv = malloc((size_t)g->n * sizeof *iv);
    if (!iv) {
        return FB_ERR_NOMEM;
    }
    for (int q = 0; q < g->n; ++q) {
        iv[q] = (Interval){g->wq[q], g->dq[q]};
    }
    qsort(iv, (size_t)g->n, sizeof *iv, cmp_double);
    for (int q = 0; q < g->n; ++q) {
        u->wq[q] = iv[q].w;
        u->dq[q] = iv[q].d;
    }
    free(iv);
    return unit_components(u);
}

/* The rounds of splitting with the linearisation of `sigma` held. */
static fbStatus grid_refine(fbCaseDef* d, Grid* g, const Unit* base, const fbSpectralDef* sdef,
                            const double* sigma, Like* like, char* msg, size_t msg_size) {
    fbSpectralDef sd = *sdef;
    sd.sigma_start = sigma;
    sd.fixed = 1;
    fbStatus st = FB_OK;
    int flagged = g->n;
    for (int round = 0; st == FB_OK && round < REFINE_ROUNDS && flagged > 0; ++round) {
        if (g->n + 2 * flagged > REFINE_MAX) {
            break;
        }
        Unit u;
        fbSpectralResult* r = NULL;
        st = grid_new_unit(g, base, &u);
        if (st == FB_OK) {
            st = unit_solve(d, &u, &sd, 0, like, &r, msg, msg_size);
        }
        if (st == FB_OK) {
            flagged = grid_split(g, r);
            st = flagged < 0
                     ? fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the frequency grid")
                     : FB_OK;
        }
        fb_spectral_result_destroy(r);
        unit_free(&u);
    }
    return st;
}

/* The standard deviations of the linearisation on the refined grid (the square roots of its
 * variances). */
static void grid_sigma(const Grid* g, double* sigma) {
    for (int i = 0; i < g->nv; ++i) {
        double v = 0.0;
        for (int q = 0; q < g->n; ++q) {
            v += g->V[(size_t)q * (size_t)g->nv + (size_t)i] * g->dq[q];
        }
        sigma[i] = sqrt(v);
    }
}

/* The final grid's fixed point by defect correction (docs/theory.md, "The directional sea"): the
 * first grid's fixed point with its standard deviations scaled by rho (the refined grid's over
 * the first grid's at the same linearisation) predicts the refined grid's; one pass of the
 * refined grid with that linearisation is the answer when its standard deviations change by no
 * more than the tolerance, else rho is corrected by that pass and the prediction made again. */
#define CORRECTIONS 3

static fbStatus refined_fixed_point(const Prepared* base, const Prepared* fine,
                                    const fbSpectralDef* sdef, const fbSpectralResult* first,
                                    double* rho, fbSpectralResult** out, int* passes, char* msg,
                                    size_t msg_size) {
    const size_t nv = (size_t)first->pontoon_count * FB_SPECTRAL_SIGMAS;
    double* sigma = malloc(2 * nv * sizeof *sigma);
    if (!sigma) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the linearisation");
    }
    double* next = sigma + nv; /* a check's standard deviations */
    memcpy(sigma, first->sigma, nv * sizeof *sigma);
    fbStatus st = FB_OK;
    for (int k = 0; st == FB_OK && k < CORRECTIONS; ++k) {
        /* The prediction: the first grid's fixed point, corrected (a tighter tolerance, so that
         * the prediction's own error does not decide the check). */
        fbSpectralDef sd = *sdef;
        sd.sigma_start = sigma;
        sd.sigma_scale = rho;
        sd.tolerance = 0.1 * sdef->tolerance;
        fbSpectralResult* c = NULL;
        st = prepared_solve(base, &sd, &c, msg, msg_size);
        if (st != FB_OK) {
            break;
        }
        *passes += c->iterations;
        memcpy(sigma, c->sigma, nv * sizeof *sigma);
        fb_spectral_result_destroy(c);
        /* The check: one pass of the refined grid with the predicted linearisation (its
         * channels only when it holds). */
        sd = *sdef;
        sd.sigma_start = sigma;
        sd.fixed = 1;
        sd.amplitude = fine->a;
        double change = 0.0;
        st = fb_spectral_plan_iterate(fine->plan, &sd, next, &change, msg, msg_size);
        if (st != FB_OK) {
            break;
        }
        *passes += 1;
        if (change <= sdef->tolerance) {
            free(sigma);
            return prepared_result(fine, &sd, out, msg, msg_size);
        }
        /* rho corrected by the pass: its standard deviations over the first grid's there
         * (sigma / rho, the prediction unscaled). The next start is the pass's, with the first
         * grid's fluid velocities (so that it is not scaled again). */
        for (size_t i = 0; i < nv; ++i) {
            double c0 = rho[i] > 0.0 ? sigma[i] / rho[i] : 0.0;
            rho[i] = next[i] > 0.0 && c0 > 0.0 ? next[i] / c0 : 1.0;
            sigma[i] = i % FB_SPECTRAL_SIGMAS < FB_SPECTRAL_SIGMAS - 2 ? next[i] : first->sigma[i];
        }
    }
    /* Not there: the refined grid iterated to its own fixed point from the last pass. */
    if (st == FB_OK) {
        fbSpectralDef sd = *sdef;
        sd.sigma_start = sigma;
        st = prepared_solve(fine, &sd, out, msg, msg_size);
        if (st == FB_OK) {
            *passes += (*out)->iterations;
        }
    }
    free(sigma);
    return st;
}

static fbStatus case_refined(fbCaseDef* d, int frequencies, const fbSpectralDef* sdef,
                             fbSpectralResult** out, char* msg, size_t msg_size) {
    Unit base, fine;
    memset(&fine, 0, sizeof fine);
    Grid g;
    memset(&g, 0, sizeof g);
    Like like;
    memset(&like, 0, sizeof like);
    fbSpectralResult* first = NULL;
    double* rho = NULL;
    Prepared pb, pf; /* the first grid's and the refined grid's models */
    memset(&pb, 0, sizeof pb);
    memset(&pf, 0, sizeof pf);
    /* The first grid to its fixed point, its refinement, the final grid to its own. */
    fbStatus st = unit_make(d, 1, frequencies, &base, msg, msg_size);
    if (st == FB_OK) {
        st = unit_prepare(d, &base, 0, &like, &pb, msg, msg_size);
    }
    if (st == FB_OK) {
        /* Converged tighter than asked, so that the refinement's linearisation and the first
         * grid's last pass agree (the prediction below takes both). */
        fbSpectralDef sd = *sdef;
        sd.tolerance = 0.01 * sdef->tolerance;
        st = prepared_solve(&pb, &sd, &first, msg, msg_size);
    }
    if (st == FB_OK) {
        st = grid_start(&g, &base, first) == FB_OK
                 ? FB_OK
                 : fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the frequency grid");
    }
    if (st == FB_OK) {
        st = grid_refine(d, &g, &base, sdef, first->sigma, &like, msg, msg_size);
    }
    if (st == FB_OK) {
        st = grid_unit(&g, &base, &fine);
    }
    if (st == FB_OK) {
        rho = malloc((size_t)g.nv * sizeof *rho);
        st = rho ? FB_OK : fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the grid");
    }
    if (st == FB_OK) {
        /* rho of the refinement's linearisation (the first grid's fixed point). */
        grid_sigma(&g, rho);
        for (int i = 0; i < g.nv; ++i) {
            double c = first->sigma[i];
            rho[i] = rho[i] > 0.0 && c > 0.0 ? rho[i] / c : 1.0;
        }
    }
    /* The grid has been decided and rho taken from it: its densities' memory goes to the refined
     * grid's model (the heap keeps it, cmd_spectral.c) before that is made. */
    grid_free(&g);
    memset(&g, 0, sizeof g);
    if (st == FB_OK) {
        st = unit_prepare(d, &fine, 0, &like, &pf, msg, msg_size);
    }
    int passes = 0;
    if (st == FB_OK) {
        st = refined_fixed_point(&pb, &pf, sdef, first, rho, out, &passes, msg, msg_size);
    }
    if (st == FB_OK) {
        (*out)->iterations = first->iterations + passes;
    }
    free(rho);
    fb_spectral_result_destroy(first);
    prepared_free(&pf);
    prepared_free(&pb);
    like_free(&like);
    grid_free(&g);
    unit_free(&fine);
    unit_free(&base);
    return st;
}
