/* The wave model (waves.h): definitions with defaults, building the components of the sea
 * states, their accessors and moments, and the frequency domain's component set. The spectra
 * and their quadrature are waves_spectrum.c, the field at points wave_field.c. Equations:
 * docs/theory.md, section "Waves". The engine never reads files: tables come in through
 * fbSeaStateDef.table (waves_io.c reads them).
 */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#include <freeboard/deck.h>
#include <freeboard/extremes.h>
#include <freeboard/waves.h>

#include "internal.h"
#include "range.h"
#include "rng.h"
#include "vmath.h"
#include "waves_private.h"

/* ---------------------------------------------------------------------------------------------
 * Definitions with defaults
 * ------------------------------------------------------------------------------------------- */

fbSeaStateDef fb_sea_state_def_default(void) {
    fbSeaStateDef s;
    memset(&s, 0, sizeof s);
    s.spectrum = FB_SPECTRUM_JONSWAP;
    s.hs = 2.1;
    s.tp = 5.2;
    s.gamma = 3.3;
    s.sigma_a = 0.07;
    s.sigma_b = 0.09;
    s.a_gamma = FB_AGAMMA_DNV;
    s.direction = 90.0;
    s.phase = 0.0;
    s.spreading = FB_SPREADING_NONE;
    s.spreading_exponent = 2.0;
    s.table = NULL;
    return s;
}

fbWaveDef fb_wave_def_default(void) {
    fbWaveDef def;
    memset(&def, 0, sizeof def);
    def.sea = fb_sea_state_def_default();
    def.component_count = 0;
    for (int i = 0; i < FB_WAVE_MAX_SEA_STATES; i++) {
        def.components[i] = fb_sea_state_def_default();
    }
    def.directions = 15;
    def.direction_rule = FB_DIRECTIONS_EQUAL_ENERGY;
    def.amplitudes = FB_AMPLITUDES_DETERMINISTIC;
    def.depth = FB_DEPTH_DEEP;
    def.seed = 1;
    def.cutoff = 0.999;
    def.repeat_period = 0.0;
    def.scale_m0 = 0;
    def.stretching = FB_STRETCHING_VERTICAL;
    def.ramp = 20.0;
    return def;
}

/* ---------------------------------------------------------------------------------------------
 * Building the model
 * ------------------------------------------------------------------------------------------- */

/* Smallest whole number >= x whose only prime factors are 2, 3 and 5. */
static double smooth_ceiling(double x) {
    double best = INFINITY;
    double lim = ceil(x);
    for (double p2 = 1.0; p2 < 2.0 * lim; p2 *= 2.0) {
        for (double p3 = p2; p3 < 2.0 * lim; p3 *= 3.0) {
            for (double p5 = p3; p5 < 2.0 * lim; p5 *= 5.0) {
                if (p5 >= lim && p5 < best) {
                    best = p5;
                }
            }
        }
    }
    return best;
}

/* Checks and resolves one sea state; `where` names it in messages ("waves", "components[1]"). */
/* Checks field `name` of the sea state `field` ("sea", "components[1]") against the range
 * table: "sea.hs = -1: must be in [0, 30] m". */
static fbStatus check_sea_field(const char* field, const char* name, double v, fbRange r,
                                const char* unit, char* msg, size_t size) {
    char path[96];
    snprintf(path, sizeof path, "%s.%s", field, name);
    return fb_range_check(path, v, r, unit, msg, size);
}

/* Sets up one sea state. Range errors name the field of fbWaveDef (`field`: "sea",
 * "components[1]"); the others the key `where` ("waves", "waves.components[1]"). */
static fbStatus sea_setup(const fbSeaStateDef* d, double g, double depth, double cutoff,
                          const char* field, const char* where, SeaState* s, char* msg,
                          size_t size) {
    memset(s, 0, sizeof *s);
    s->spectrum = d->spectrum;
    s->hs = d->hs;
    s->tp = d->tp;
    s->dir = d->direction * DEG;
    s->phase = d->phase * DEG;
    s->spreading = d->spreading;
    s->exponent = d->spreading_exponent;

    /* Ranges common to every spectrum (range.h). */
    if (check_sea_field(field, "hs", d->hs, (fbRange)FB_RANGE_SEA_HS, "m", msg, size) != FB_OK ||
        check_sea_field(field, "tp", d->tp, (fbRange)FB_RANGE_SEA_TP, "s", msg, size) != FB_OK) {
        return FB_ERR_INVALID;
    }
    if (!isfinite(d->direction) || !isfinite(d->phase)) {
        return fb_fail(FB_ERR_INVALID, msg, size,
                       "%s.direction = %g, %s.phase = %g: must be finite", field, d->direction,
                       field, d->phase);
    }
    if (d->spreading != FB_SPREADING_NONE &&
        check_sea_field(field, "spreading_exponent", d->spreading_exponent,
                        (fbRange)FB_RANGE_SEA_SPREADING_EXPONENT, NULL, msg, size) != FB_OK) {
        return FB_ERR_INVALID;
    }
    s->wp = TWO_PI / d->tp;
    s->steepness = TWO_PI * d->hs / (g * d->tp * d->tp);

    switch (d->spectrum) {
        case FB_SPECTRUM_REGULAR: {
            /* H / lambda at most 1/7 (the breaking limit of deep-water Stokes waves). */
            double k = fb_wave_number(s->wp, g, depth);
            double ratio = d->hs * k / TWO_PI;
            if (ratio > 1.0 / 7.0) {
                return fb_fail(FB_ERR_INVALID, msg, size,
                               "%s: a regular wave of height %g m and period %g s is steeper than "
                               "H/lambda = 1/7 (H/lambda = %.4f, lambda = %.4g m): it would break",
                               where, d->hs, d->tp, ratio, TWO_PI / k);
            }
            s->w_lo = s->w_hi = s->wp;
            s->m0 = 0.125 * d->hs * d->hs;
            return FB_OK;
        }
        case FB_SPECTRUM_JONSWAP:
        case FB_SPECTRUM_PM:
            if (d->spectrum == FB_SPECTRUM_PM) {
                s->gamma = 1.0;
            } else if (d->gamma == FB_GAMMA_DNV) {
                s->gamma = fb_jonswap_gamma_dnv(d->hs, d->tp);
            } else if (fb_range_contains(d->gamma, (fbRange)FB_RANGE_SEA_GAMMA)) {
                s->gamma = d->gamma;
            } else {
                char interval[64];
                return fb_fail(
                    FB_ERR_INVALID, msg, size, "%s.gamma = %g: must be in %s, or FB_GAMMA_DNV",
                    field, d->gamma,
                    fb_range_text((fbRange)FB_RANGE_SEA_GAMMA, interval, sizeof interval));
            }
            if (check_sea_field(field, "sigma_a", d->sigma_a, (fbRange)FB_RANGE_SEA_SIGMA, NULL,
                                msg, size) != FB_OK ||
                check_sea_field(field, "sigma_b", d->sigma_b, (fbRange)FB_RANGE_SEA_SIGMA, NULL,
                                msg, size) != FB_OK) {
                return FB_ERR_INVALID;
            }
            s->sigma_a = d->sigma_a;
            s->sigma_b = d->sigma_b;
            s->A = s->gamma == 1.0 ? 1.0 : 1.0 - 0.287 * log(s->gamma);
            break;
        case FB_SPECTRUM_TABLE: {
            /* Copy the points, checking them. */
            const fbSpectrumTable* t = d->table;
            if (t == NULL) {
                return fb_fail(FB_ERR_INVALID, msg, size,
                               "%s: spectrum table '%s' is not loaded (fb_wave_tables_load)", where,
                               d->spectrum_file);
            }
            if (t->count < 2) {
                return fb_fail(FB_ERR_INVALID, msg, size,
                               "%s: a spectrum table needs at least 2 points, got %d", where,
                               t->count);
            }
            s->table_count = t->count;
            s->tw = malloc((size_t)t->count * sizeof *s->tw);
            s->tS = malloc((size_t)t->count * sizeof *s->tS);
            if (s->tw == NULL || s->tS == NULL) {
                return fb_fail(FB_ERR_NOMEM, msg, size, "%s: out of memory for the spectrum table",
                               where);
            }
            for (int i = 0; i < t->count; i++) {
                if (!(t->w[i] > 0.0) || !isfinite(t->w[i]) || (i > 0 && !(t->w[i] > t->w[i - 1])) ||
                    !(t->S[i] >= 0.0) || !isfinite(t->S[i])) {
                    return fb_fail(FB_ERR_INVALID, msg, size,
                                   "%s: spectrum table point %d: w must be positive and increase "
                                   "strictly, S must be >= 0",
                                   where, i + 1);
                }
                s->tw[i] = t->w[i];
                s->tS[i] = t->S[i];
            }
            s->A = 1.0;
            break;
        }
        default:
            return fb_fail(FB_ERR_INVALID, msg, size,
                           "%s: spectrum must be regular, jonswap, pierson-moskowitz or table here",
                           where);
    }

    /* Quadrature, exact normalisation if asked, cut-off band. */
    fbStatus status = fb_waves_sea_quadrature(s);
    if (status != FB_OK) {
        return fb_fail(status, msg, size, "%s: out of memory for the spectrum's quadrature", where);
    }
    /* A table's own Hs within the range of a given one (S = 1e300 ended as a singular
     * iteration matrix). */
    if (s->spectrum == FB_SPECTRUM_TABLE && !(4.0 * sqrt(s->m0) <= 30.0)) {
        return fb_fail(FB_ERR_INVALID, msg, size,
                       "%s: the spectrum table gives Hs = 4 sqrt(m0) = %g m, more than 30 m "
                       "(the range of waves.hs): are S in m^2 s/rad?",
                       where, 4.0 * sqrt(s->m0));
    }
    if (d->a_gamma == FB_AGAMMA_EXACT && s->spectrum != FB_SPECTRUM_TABLE && s->m0 > 0.0) {
        double f = d->hs * d->hs / 16.0 / s->m0;
        s->A *= f;
        for (int p = 0; p <= s->panels; p++) {
            s->cum[p] *= f;
        }
        s->tail_c *= f;
        s->m0 *= f;
    }
    if (s->m0 > 0.0) {
        s->w_lo = fb_waves_sea_quantile(s, 0.5 * (1.0 - cutoff) * s->m0);
        s->w_hi = fb_waves_sea_quantile(s, (1.0 - 0.5 * (1.0 - cutoff)) * s->m0);
    }
    return FB_OK;
}

/* Grows the component arrays to hold `need` components. */
static fbStatus reserve(fbWaves* m, int* capacity, int need, char* msg, size_t msg_size) {
    if (need <= *capacity) {
        return FB_OK;
    }
    int cap = *capacity ? *capacity : 1024;
    while (cap < need) {
        cap *= 2;
    }
    double** arrays[5] = {&m->a, &m->w, &m->k, &m->beta, &m->e};
    for (int i = 0; i < 5; i++) {
        double* p = realloc(*arrays[i], (size_t)cap * sizeof(double));
        if (p == NULL) {
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for %d wave components",
                           need);
        }
        *arrays[i] = p;
    }
    *capacity = cap;
    return FB_OK;
}

/* Component j's grid index m (w_j = m dw), or -1 off the grid: the grid components' own q
 * (w = q dw: (q dw) / dw rounds to q), a regular wave's when its frequency falls on the grid. */
long fb_waves_grid_index(const fbWaves* m, int j) {
    if (!(m->dw > 0.0)) {
        return -1;
    }
    double r = m->w[j] / m->dw;
    return r < 1e15 && fabs(r - nearbyint(r)) < 1e-9 * r ? (long)nearbyint(r) : -1;
}

/* Gives back the capacity beyond the components (up to half the arrays: reserve doubles them;
 * a long record's hundreds of thousands of components). A failed shrink keeps the arrays. */
static void shrink(fbWaves* m, int capacity) {
    if (m->count >= capacity || m->count == 0) {
        return;
    }
    double** arrays[5] = {&m->a, &m->w, &m->k, &m->beta, &m->e};
    for (int i = 0; i < 5; i++) {
        double* p = realloc(*arrays[i], (size_t)m->count * sizeof(double));
        if (p != NULL) {
            *arrays[i] = p;
        }
    }
}

fbStatus fb_waves_create(const fbWaveDef* def, double gravity, double duration, double ramp,
                         fbWaves** out, char* msg, size_t msg_size) {
    assert(def != NULL && out != NULL);
    *out = NULL;
    if (msg != NULL && msg_size > 0) {
        msg[0] = '\0';
    }

    /* The scalar parameters. */
    if (!(gravity > 0.0) || !isfinite(gravity)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "gravity must be positive, got %g", gravity);
    }
    if (!(duration >= 0.0) || !isfinite(duration) || !(ramp >= 0.0) || !isfinite(ramp)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "duration and ramp must be >= 0 seconds, got %g and %g", duration, ramp);
    }
    /* The definition's fields (range.h); depth FB_DEPTH_DEEP (0) is deep water. */
    if ((def->depth != FB_DEPTH_DEEP &&
         fb_range_check("depth", def->depth, (fbRange)FB_RANGE_WAVES_DEPTH, "m (or FB_DEPTH_DEEP)",
                        msg, msg_size) != FB_OK) ||
        fb_range_check("cutoff", def->cutoff, (fbRange)FB_RANGE_WAVES_CUTOFF, NULL, msg,
                       msg_size) != FB_OK ||
        fb_range_check("seed", def->seed, (fbRange)FB_RANGE_WAVES_SEED, NULL, msg, msg_size) !=
            FB_OK ||
        fb_range_check("directions", def->directions, (fbRange)FB_RANGE_WAVES_DIRECTIONS, NULL, msg,
                       msg_size) != FB_OK) {
        return FB_ERR_INVALID;
    }

    fbWaves* m = calloc(1, sizeof *m);
    if (m == NULL) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave components");
    }
    m->g = gravity;
    m->depth = def->depth;
    m->ramp = ramp;
    m->stretching = def->stretching;

    /* The repeat period: given (and long enough) or the smooth number above duration + ramp. */
    double need = duration + ramp;
    if (def->repeat_period > 0.0) {
        if (def->repeat_period < need) {
            fbStatus st =
                fb_fail(FB_ERR_INVALID, msg, msg_size,
                        "waves.repeat_period: the component set repeats after %g s, within "
                        "the duration plus ramp (%g s); give at least %g s or 0 (automatic)",
                        def->repeat_period, need, need);
            fb_waves_destroy(m);
            return st;
        }
        m->T_rep = def->repeat_period;
    } else if (def->repeat_period == 0.0) {
        m->T_rep = smooth_ceiling(fmax(need, MIN_REPEAT));
    } else {
        fb_waves_destroy(m);
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "repeat_period = %g: must be >= 0 s",
                       def->repeat_period);
    }
    m->dw = TWO_PI / m->T_rep;

    /* The sea states: one, or the components of a sum. */
    const fbSeaStateDef* defs[FB_WAVE_MAX_SEA_STATES];
    int count = 0;
    if (def->sea.spectrum == FB_SPECTRUM_SUM) {
        if (def->component_count < 1 || def->component_count > FB_WAVE_MAX_SEA_STATES) {
            fb_waves_destroy(m);
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "waves.components: a sum needs 1 to %d sea states, got %d",
                           FB_WAVE_MAX_SEA_STATES, def->component_count);
        }
        for (int i = 0; i < def->component_count; i++) {
            defs[count++] = &def->components[i];
        }
    } else if (def->sea.spectrum != FB_SPECTRUM_NONE) {
        defs[count++] = &def->sea;
    }
    for (int i = 0; i < count; i++) {
        char field[48], where[48];
        if (def->sea.spectrum == FB_SPECTRUM_SUM) {
            snprintf(field, sizeof field, "components[%d]", i);
            snprintf(where, sizeof where, "waves.components[%d]", i);
        } else {
            snprintf(field, sizeof field, "sea");
            snprintf(where, sizeof where, "waves");
        }
        fbStatus st = sea_setup(defs[i], gravity, def->depth, def->cutoff, field, where,
                                &m->seas[i], msg, msg_size);
        m->sea_count = i + 1;
        if (st != FB_OK) {
            fb_waves_destroy(m);
            return st;
        }
    }

    /* The components: per sea state, per direction, per frequency; the generator draws a
     * phase and an amplitude variate for every grid component in that order. */
    fbRng rng;
    fb_rng_seed(&rng, (uint64_t)def->seed);
    int capacity = 0;
    double offset[MAX_DIRECTIONS], weight[MAX_DIRECTIONS];
    m->w_lo = INFINITY;
    m->w_hi = 0.0;
    for (int i = 0; i < m->sea_count; i++) {
        const SeaState* s = &m->seas[i];
        fbStatus st = FB_OK;
        m->m0_target += s->m0;
        if (s->hs == 0.0) {
            continue;
        }
        m->w_lo = fmin(m->w_lo, s->w_lo);
        m->w_hi = fmax(m->w_hi, s->w_hi);
        if (s->spectrum == FB_SPECTRUM_REGULAR) {
            /* One component, on the grid if its frequency happens to be. */
            st = reserve(m, &capacity, m->count + 1, msg, msg_size);
            if (st == FB_OK) {
                int j = m->count++;
                m->a[j] = 0.5 * s->hs;
                m->w[j] = s->wp;
                m->k[j] = fb_wave_number(s->wp, gravity, def->depth);
                m->beta[j] = s->dir;
                m->e[j] = s->phase;
            }
        } else {
            /* Directions, then the frequencies of the grid inside the band. */
            int nd = s->spreading == FB_SPREADING_NONE ? 1 : def->directions;
            st = fb_spreading_directions(s->spreading, s->exponent, nd, def->direction_rule, offset,
                                         weight);
            if (st != FB_OK) {
                st = fb_fail(st, msg, msg_size, "waves: the %d spreading directions: %s", nd,
                             fb_status_str(st));
            }
            /* The grid's frequencies in the band, counted before they become integers (six
             * numbers of 8 bytes a component). */
            double f_lo = fmax(1.0, ceil(s->w_lo / m->dw)), f_hi = floor(s->w_hi / m->dw);
            if (f_hi < f_lo) {
                f_hi = f_lo = fmax(1.0, nearbyint(s->wp / m->dw));
            }
            if (st == FB_OK) {
                char what[160];
                snprintf(what, sizeof what,
                         "waves: the number of components (frequencies x directions at the "
                         "frequency step 2 pi / %g s, the repeat period)",
                         m->T_rep);
                st = fb_count_check((f_hi - f_lo + 1.0) * nd + m->count, FB_COUNT_MAX_VALUES, 48.0,
                                    what, "of memory", msg, msg_size);
            }
            long m_lo = st == FB_OK ? (long)f_lo : 1, m_hi = st == FB_OK ? (long)f_hi : 0;
            long nf = m_hi - m_lo + 1;
            if (st == FB_OK) {
                st = reserve(m, &capacity, m->count + (int)(nf * nd), msg, msg_size);
            }
            int count_before = m->count;
            for (int d = 0; st == FB_OK && d < nd; d++) {
                double beta = s->dir + offset[d];
                for (long q = m_lo; q <= m_hi; q++) {
                    double w = (double)q * m->dw;
                    double u_phase = fb_rng_uniform(&rng);
                    double u_amp = fb_rng_uniform(&rng);
                    double a2 = 2.0 * fb_waves_sea_density(s, w) * weight[d] * m->dw;
                    double a = sqrt(a2);
                    if (def->amplitudes == FB_AMPLITUDES_RAYLEIGH) {
                        a *= sqrt(-log(1.0 - u_amp)); /* 1 - u in (0, 1] */
                    }
                    if (!(a > 0.0)) {
                        continue;
                    }
                    int j = m->count++;
                    m->a[j] = a;
                    m->w[j] = w;
                    m->k[j] = fb_wave_number(w, gravity, def->depth);
                    m->beta[j] = beta;
                    m->e[j] = TWO_PI * u_phase;
                }
            }
            /* A sea with energy and no component: its band lies between two frequencies of
             * the grid (a spectrum near 1e-6 rad/s gave a calm sea without a word). */
            if (st == FB_OK && m->count == count_before && s->m0 > 0.0) {
                st = fb_fail(FB_ERR_INVALID, msg, msg_size,
                             "waves: the spectrum's energy lies in %.4g to %.4g rad/s, inside "
                             "one frequency step 2 pi / T_rep = %.4g rad/s (T_rep = %g s): no "
                             "component carries it; a longer waves.repeat_period makes the step "
                             "finer",
                             s->w_lo, s->w_hi, m->dw, m->T_rep);
            }
            if (s->steepness > m->sp_max) {
                m->sp_max = s->steepness;
            }
        }
        if (st != FB_OK) {
            fb_waves_destroy(m);
            return st;
        }
    }
    if (m->count == 0) {
        m->w_lo = m->w_hi = 0.0;
    }
    shrink(m, capacity);

    /* Realised m0, optional exact scaling, the largest frequency and grid index. */
    for (int j = 0; j < m->count; j++) {
        m->m0_unscaled += 0.5 * m->a[j] * m->a[j];
    }
    if (def->scale_m0 && m->m0_unscaled > 0.0) {
        double f = sqrt(m->m0_target / m->m0_unscaled);
        for (int j = 0; j < m->count; j++) {
            m->a[j] *= f;
        }
    }
    for (int j = 0; j < m->count; j++) {
        m->w_max = fmax(m->w_max, m->w[j]);
        m->m_max = fb_waves_grid_index(m, j) > m->m_max ? fb_waves_grid_index(m, j) : m->m_max;
    }
    *out = m;
    return FB_OK;
}

void fb_waves_destroy(fbWaves* waves) {
    if (waves == NULL) {
        return;
    }
    for (int i = 0; i < waves->sea_count; i++) {
        fb_waves_sea_free(&waves->seas[i]);
    }
    free(waves->a);
    free(waves->w);
    free(waves->k);
    free(waves->beta);
    free(waves->e);
    free(waves);
}

/* ---------------------------------------------------------------------------------------------
 * Accessors, moments, warnings
 * ------------------------------------------------------------------------------------------- */

fbWaveComponents fb_waves_components(const fbWaves* waves) {
    fbWaveComponents c = {waves->count, waves->a, waves->w, waves->k, waves->beta, waves->e};
    return c;
}

double fb_waves_repeat_period(const fbWaves* waves) {
    return waves->T_rep;
}

double fb_waves_ramp(const fbWaves* waves) {
    return waves->ramp;
}

double fb_waves_depth(const fbWaves* waves) {
    return waves->depth;
}

double fb_waves_ramp_factor(const fbWaves* waves, double t) {
    double T = waves->ramp;
    if (t >= 0.0) {
        return 1.0;
    }
    if (T <= 0.0 || t <= -T) {
        return 0.0;
    }
    return 0.5 * (1.0 - cos(PI * (t + T) / T));
}

void fb_waves_band(const fbWaves* waves, double* w_lo, double* w_hi) {
    *w_lo = waves->w_lo;
    *w_hi = waves->w_hi;
}

double fb_waves_max_dt(const fbWaves* waves) {
    return waves->w_max > 0.0 ? 0.25 * TWO_PI / waves->w_max : INFINITY;
}

double fb_waves_spectrum(const fbWaves* waves, double w) {
    double S = 0.0;
    for (int i = 0; i < waves->sea_count; i++) {
        S += fb_waves_sea_density(&waves->seas[i], w);
    }
    return S;
}

void fb_waves_target_moments(const fbWaves* waves, double w_lo, double w_hi, double m[5]) {
    for (int n = 0; n < 5; n++) {
        m[n] = 0.0;
    }
    for (int i = 0; i < waves->sea_count; i++) {
        const SeaState* s = &waves->seas[i];
        if (s->spectrum == FB_SPECTRUM_REGULAR) {
            /* A line of variance H^2 / 8. */
            if (s->wp >= w_lo && s->wp <= w_hi) {
                for (int n = 0; n < 5; n++) {
                    m[n] += s->m0 * pow(s->wp, n);
                }
            }
            continue;
        }
        for (int n = 0; n < 5; n++) {
            m[n] += fb_waves_sea_moment(s, n, w_lo, w_hi);
        }
    }
}

void fb_waves_component_moments(const fbWaves* waves, double w_lo, double w_hi, double m[5]) {
    for (int n = 0; n < 5; n++) {
        m[n] = 0.0;
    }
    for (int j = 0; j < waves->count; j++) {
        double w = waves->w[j];
        if (w < w_lo || w > w_hi) {
            continue;
        }
        double v = 0.5 * waves->a[j] * waves->a[j];
        for (int n = 0; n < 5; n++) {
            m[n] += v;
            v *= w;
        }
    }
}

double fb_waves_m0_unscaled(const fbWaves* waves) {
    return waves->m0_unscaled;
}

double fb_waves_m0_target(const fbWaves* waves) {
    return waves->m0_target;
}

int fb_waves_warnings(const fbWaves* waves, char* buf, size_t size) {
    int count = 0;
    size_t used = 0;
    if (buf != NULL && size > 0) {
        buf[0] = '\0';
    }
    for (int i = 0; i < waves->sea_count; i++) {
        const SeaState* s = &waves->seas[i];
        if (s->spectrum == FB_SPECTRUM_REGULAR || s->spectrum == FB_SPECTRUM_TABLE ||
            s->steepness <= 1.0 / 15.0) {
            continue;
        }
        count++;
        if (buf != NULL && used < size) {
            int k = snprintf(buf + used, size - used,
                             "sea state %d (Hs %g m, Tp %g s) is steeper than DNV's limit for "
                             "wind sea: Sp = 2 pi Hs / (g Tp^2) = %.4f > 1/15\n",
                             i + 1, s->hs, s->tp, s->steepness);
            used += k > 0 ? (size_t)k : 0;
        }
    }
    return count;
}

/* ---------------------------------------------------------------------------------------------
 * The frequency domain's component set (spectral.c)
 * ------------------------------------------------------------------------------------------- */

fbStatus fb_waves_create_grid(const fbWaveDef* def, double gravity, double ramp, int frequencies,
                              fbWaves** out, char* msg, size_t msg_size) {
    assert(def != NULL && out != NULL);
    *out = NULL;
    if (frequencies < 2 || frequencies > 100000) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "frequencies must be 2 to 100000, got %d",
                       frequencies);
    }
    /* The sea states, their band and target as the time domain's; the components replaced. */
    fbWaves* m = NULL;
    fbStatus st = fb_waves_create(def, gravity, 0.0, ramp, &m, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    m->count = 0;
    m->T_rep = 0.0; /* off every grid: the channels are summed directly, never synthesised */
    m->dw = 0.0;
    m->m_max = 0;
    m->w_max = 0.0;
    int capacity = 0;
    double offset[MAX_DIRECTIONS], weight[MAX_DIRECTIONS];
    const double dw = (m->w_hi - m->w_lo) / frequencies;
    for (int i = 0; i < m->sea_count && st == FB_OK; i++) {
        const SeaState* s = &m->seas[i];
        if (s->hs == 0.0) {
            continue;
        }
        if (s->spectrum == FB_SPECTRUM_REGULAR) {
            st = reserve(m, &capacity, m->count + 1, msg, msg_size);
            if (st == FB_OK) {
                int j = m->count++;
                m->a[j] = 0.5 * s->hs;
                m->w[j] = s->wp;
                m->k[j] = fb_wave_number(s->wp, gravity, def->depth);
                m->beta[j] = s->dir;
                m->e[j] = 0.0;
            }
            continue;
        }
        /* The directions of the time domain; the midpoints of N equal bands of the union band. */
        int nd = s->spreading == FB_SPREADING_NONE ? 1 : def->directions;
        st = fb_spreading_directions(s->spreading, s->exponent, nd, def->direction_rule, offset,
                                     weight);
        if (st == FB_OK) {
            st = reserve(m, &capacity, m->count + nd * frequencies, msg, msg_size);
        }
        for (int d = 0; st == FB_OK && d < nd; d++) {
            for (int q = 0; q < frequencies; q++) {
                double w = m->w_lo + (q + 0.5) * dw;
                double a2 = 2.0 * fb_waves_sea_density(s, w) * weight[d] * dw;
                if (!(a2 > 0.0)) {
                    continue;
                }
                int j = m->count++;
                m->a[j] = sqrt(a2);
                m->w[j] = w;
                m->k[j] = fb_wave_number(w, gravity, def->depth);
                m->beta[j] = s->dir + offset[d];
                m->e[j] = 0.0;
            }
        }
    }
    if (st != FB_OK) {
        fb_waves_destroy(m);
        return st;
    }
    m->m0_unscaled = 0.0;
    for (int j = 0; j < m->count; j++) {
        m->m0_unscaled += 0.5 * m->a[j] * m->a[j];
        m->w_max = fmax(m->w_max, m->w[j]);
    }
    *out = m;
    return FB_OK;
}

fbStatus fb_waves_create_unit(const fbWaveDef* def, double gravity, double ramp, int count,
                              const double* w, const double* beta, fbWaves** out, char* msg,
                              size_t msg_size) {
    assert(def != NULL && out != NULL);
    *out = NULL;
    fbWaves* m = NULL;
    fbStatus st = fb_waves_create(def, gravity, 0.0, ramp, &m, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    /* The sea states as the definition's; the components replaced by the given ones. */
    int capacity = 0;
    m->count = 0;
    m->T_rep = 0.0; /* off every grid: the channels are summed directly, never synthesised */
    m->dw = 0.0;
    m->m_max = 0;
    m->w_max = 0.0;
    m->m0_unscaled = 0.0;
    st = reserve(m, &capacity, count > 0 ? count : 1, msg, msg_size);
    if (st != FB_OK) {
        fb_waves_destroy(m);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size,
                       "out of memory for the wave components' phasors");
    }
    for (int j = 0; j < count; j++) {
        if (!(w[j] > 0.0) || !isfinite(w[j]) || !isfinite(beta[j])) {
            fb_waves_destroy(m);
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "component %d: the frequency must be positive and the direction "
                           "finite",
                           j + 1);
        }
        m->a[j] = 1.0;
        m->w[j] = w[j];
        m->k[j] = fb_wave_number(w[j], gravity, def->depth);
        m->beta[j] = beta[j];
        m->e[j] = 0.0;
        m->w_max = fmax(m->w_max, w[j]);
        m->m0_unscaled += 0.5;
    }
    m->count = count;
    *out = m;
    return FB_OK;
}
