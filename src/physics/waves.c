/* The wave field (waves.h): sea states, their components, and the field at points by time step
 * or by FFT. Equations: docs/theory.md, section "Waves". The engine never reads files: tables
 * come in through fbSeaStateDef.table (waves_io.c reads them).
 */
#include <freeboard/waves.h>
#include <freeboard/extremes.h>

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

#include "internal.h"
#include "range.h"
#include "rng.h"
#include "vmath.h"

#define PI 3.14159265358979323846
#define TWO_PI (2.0 * PI)
#define DEG (PI / 180.0)

/** Most directions a spread sea is cut into. */
#define MAX_DIRECTIONS FB_WAVES_MAX_DIRECTIONS

/** Panels of the spectral quadrature per sea state, and its range in units of wp. */
#define QUAD_PANELS 2000
#define QUAD_LO 0.1
#define QUAD_HI 200.0

/** Shortest automatic repeat period [s]. */
#define MIN_REPEAT 600.0

/** Five-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double gl_x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                               0.9061798459386640};
static const double gl_w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                               0.2369268850561891, 0.2369268850561891};

/** One sea state as the model keeps it: parameters resolved, table copied, quadrature panels. */
typedef struct SeaState {
    fbSpectrum spectrum;     /* REGULAR, JONSWAP, PM or TABLE */
    double hs, tp, wp;       /* [m], [s], 2 pi / tp [rad/s] */
    double gamma;            /* resolved (DNV's rule applied) */
    double sigma_a, sigma_b; /* JONSWAP widths */
    double A;                /* A_gamma used */
    double dir;              /* mean direction [rad] */
    double phase;            /* regular: phase [rad] */
    fbSpreading spreading;
    double exponent;
    int table_count;
    double* tw; /* table frequencies [rad/s] (owned) */
    double* tS; /* table densities [m^2 s/rad] (owned) */
    int panels; /* quadrature panels: edges[0..panels] */
    double* edges;
    double* cum;       /* m0 from edges[0] to edges[p] [m^2] */
    double tail_c;     /* JONSWAP/PM: S ~ tail_c w^-5 above edges[panels] */
    double m0;         /* over [0, inf) [m^2] */
    double w_lo, w_hi; /* cut-off band [rad/s] */
    double steepness;  /* Sp = 2 pi Hs / (g Tp^2) [-] */
} SeaState;

struct fbWaves {
    int count;
    double *a, *w, *k, *beta, *e; /* components */
    double g, depth, ramp, T_rep, dw;
    fbStretching stretching;
    int sea_count;
    SeaState seas[FB_WAVE_MAX_SEA_STATES];
    double w_lo, w_hi, w_max;
    double m0_unscaled, m0_target;
    double sp_max; /* largest irregular steepness */
    long m_max;    /* largest grid index */
};

struct fbWaveField {
    const fbWaves* waves;
    int n;
    double *x, *y;
    double* nu;      /* n * count, or NULL */
    double *Ar, *Ai; /* STEP: complex amplitude at each point, n * count */
    double *c, *s;   /* STEP: cos, sin of w_j t, count each */
    double *cb, *sb; /* cos and sin of beta_j, once (here, not in the model: only a field uses
                        them, and a long record has hundreds of thousands of components) */
    long* m;         /* grid index of each component, or -1 off the grid (grid_index) */
    /* Records: the transform of rec_M points, its input and output scratch, kept from call to
     * call so that a long record made block by block plans and allocates once. */
    long rec_M;
    fftw_plan rec_plan;
    fftw_complex* rec_X;
    double* rec_y;
};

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
 * Formulas
 * ------------------------------------------------------------------------------------------- */

double fb_jonswap_gamma_dnv(double hs, double tp) {
    /* DNV-RP-C205 3.5.5.5: from r = Tp / sqrt(Hs). */
    if (!(hs > 0.0)) {
        return 1.0;
    }
    double r = tp / sqrt(hs);
    if (r <= 3.6) {
        return 5.0;
    }
    if (r < 5.0) {
        return exp(5.75 - 1.15 * r);
    }
    return 1.0;
}

double fb_jonswap(double w, double hs, double tp, double gamma, double sigma_a, double sigma_b,
                  double a_gamma) {
    if (!(w > 0.0) || !(hs > 0.0)) {
        return 0.0;
    }
    double wp = TWO_PI / tp;
    double r = wp / w;
    double r4 = r * r * r * r;
    /* Pierson-Moskowitz part: (5/16) Hs^2 wp^4 w^-5 exp(-1.25 (w/wp)^-4). */
    double pm = 0.3125 * hs * hs * r4 / w * exp(-1.25 * r4);
    if (gamma == 1.0) {
        return a_gamma * pm;
    }
    /* Peak enhancement gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)). */
    double sigma = w <= wp ? sigma_a : sigma_b;
    double d = (w - wp) / (sigma * wp);
    return a_gamma * pm * pow(gamma, exp(-0.5 * d * d));
}

double fb_wave_number(double w, double gravity, double depth) {
    double k0 = w * w / gravity;
    if (!(depth > 0.0) || !(w > 0.0)) {
        return k0;
    }
    /* Deep enough that tanh(k h) = 1 in double precision. */
    double x0 = k0 * depth;
    if (x0 > 40.0) {
        return k0;
    }
    /* Solve f(x) = x tanh(x) - x0 = 0 for x = k h. tanh x <= min(1, x) puts the root above
     * lo = max(x0, sqrt(x0)), and f(lo + 2) > 0 for every x0 <= 40: Newton steps from the
     * estimate x0 / sqrt(tanh x0), kept inside the bracket (f increases for x > 0), bisection
     * when a step would leave it. */
    double lo = fmax(x0, sqrt(x0)), hi = lo + 2.0;
    double x = x0 / sqrt(tanh(x0));
    if (!(x > lo && x < hi)) {
        x = 0.5 * (lo + hi);
    }
    for (int it = 0; it < 100; it++) {
        double t = tanh(x);
        double f = x * t - x0;
        if (f > 0.0) {
            hi = x;
        } else {
            lo = x;
        }
        double df = t + x * (1.0 - t * t);
        double next = x - f / df;
        if (!(next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        }
        if (fabs(next - x) <= 4.0 * DBL_EPSILON * x) {
            x = next;
            break;
        }
        x = next;
    }
    return x / depth;
}

/* log of the normalisation constant of a spreading. */
static double spreading_log_constant(fbSpreading spreading, double e) {
    if (spreading == FB_SPREADING_COS2S) {
        /* [2^(2s) G(s+1)^2 / G(2s+1)] / (2 pi) */
        return 2.0 * e * log(2.0) + 2.0 * lgamma(e + 1.0) - lgamma(2.0 * e + 1.0) - log(TWO_PI);
    }
    /* G(1 + n/2) / (sqrt(pi) G(1/2 + n/2)) */
    return lgamma(1.0 + 0.5 * e) - lgamma(0.5 + 0.5 * e) - 0.5 * log(PI);
}

double fb_spreading_density(fbSpreading spreading, double exponent, double dth) {
    if (spreading != FB_SPREADING_COS2S && spreading != FB_SPREADING_COSN) {
        return 0.0;
    }
    /* Wrap into [-pi, pi]. */
    double d = remainder(dth, TWO_PI);
    double c;
    if (spreading == FB_SPREADING_COS2S) {
        c = cos(0.5 * d);
        if (c <= 0.0) {
            return 0.0;
        }
        return exp(spreading_log_constant(spreading, exponent) + 2.0 * exponent * log(c));
    }
    if (fabs(d) >= 0.5 * PI) {
        return 0.0;
    }
    c = cos(d);
    if (c <= 0.0) {
        return 0.0;
    }
    return exp(spreading_log_constant(spreading, exponent) + exponent * log(c));
}

fbStatus fb_spreading_directions(fbSpreading spreading, double exponent, int count,
                                 fbDirectionRule rule, double* offset, double* weight) {
    /* Long-crested: one direction. */
    if (spreading == FB_SPREADING_NONE || count == 1) {
        if (count < 1) {
            return FB_ERR_INVALID;
        }
        offset[0] = 0.0;
        weight[0] = 1.0;
        return FB_OK;
    }
    if (count < 1 || count > MAX_DIRECTIONS || !(exponent > 0.0) || !isfinite(exponent) ||
        (spreading != FB_SPREADING_COS2S && spreading != FB_SPREADING_COSN)) {
        return FB_ERR_INVALID;
    }
    double width = spreading == FB_SPREADING_COS2S ? TWO_PI : PI;

    /* Equal angle: sectors of width/count, each weighted by its integral of D (GL-5 on 16
     * sub-panels), then normalised so that the weights sum to 1. */
    if (rule == FB_DIRECTIONS_EQUAL_ANGLE) {
        double sum = 0.0, h = width / count;
        for (int d = 0; d < count; d++) {
            double lo = -0.5 * width + d * h, q = 0.0, hs = h / 16.0;
            for (int p = 0; p < 16; p++) {
                double mid = lo + (p + 0.5) * hs;
                for (int g = 0; g < 5; g++) {
                    q += gl_w[g] * 0.5 * hs *
                         fb_spreading_density(spreading, exponent, mid + 0.5 * hs * gl_x[g]);
                }
            }
            offset[d] = lo + 0.5 * h;
            weight[d] = q;
            sum += q;
        }
        if (!(sum > 0.0)) {
            return FB_ERR_INVALID;
        }
        for (int d = 0; d < count; d++) {
            weight[d] /= sum;
        }
        return FB_OK;
    }

    /* Equal energy: directions at the mid-quantiles (d + 1/2) / count of the cumulative D,
     * tabulated by the trapezoidal rule on 40000 intervals and inverted linearly. */
    enum { N = 40000 };
    double* cdf = malloc((N + 1) * sizeof *cdf);
    if (cdf == NULL) {
        return FB_ERR_NOMEM;
    }
    double h = width / N, prev = fb_spreading_density(spreading, exponent, -0.5 * width);
    cdf[0] = 0.0;
    for (int i = 1; i <= N; i++) {
        double v = fb_spreading_density(spreading, exponent, -0.5 * width + i * h);
        cdf[i] = cdf[i - 1] + 0.5 * h * (prev + v);
        prev = v;
    }
    double total = cdf[N];
    int i = 0;
    for (int d = 0; d < count; d++) {
        double p = (d + 0.5) / count * total;
        while (i < N - 1 && cdf[i + 1] < p) {
            i++;
        }
        double span = cdf[i + 1] - cdf[i];
        double f = span > 0.0 ? (p - cdf[i]) / span : 0.5;
        offset[d] = -0.5 * width + (i + f) * h;
        weight[d] = 1.0 / count;
    }
    free(cdf);
    return FB_OK;
}

/* ---------------------------------------------------------------------------------------------
 * One sea state's spectrum and its quadrature
 * ------------------------------------------------------------------------------------------- */

/* S(w) of a sea state [m^2 s/rad] (regular: 0). */
static double sea_S(const SeaState* s, double w) {
    switch (s->spectrum) {
        case FB_SPECTRUM_JONSWAP:
        case FB_SPECTRUM_PM:
            return fb_jonswap(w, s->hs, s->tp, s->gamma, s->sigma_a, s->sigma_b, s->A);
        case FB_SPECTRUM_TABLE: {
            /* Linear between points, zero outside; binary search. */
            const double* tw = s->tw;
            int n = s->table_count;
            if (!(w >= tw[0]) || !(w <= tw[n - 1])) {
                return 0.0;
            }
            int lo = 0, hi = n - 1;
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (tw[mid] <= w) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            double f = (w - tw[lo]) / (tw[hi] - tw[lo]);
            return s->tS[lo] + f * (s->tS[hi] - s->tS[lo]);
        }
        default:
            return 0.0;
    }
}

/* int_a^b w^n S(w) dw by 5-point Gauss-Legendre (in ln w for JONSWAP/PM, in w for a table). */
static double panel_moment(const SeaState* s, int n, double a, double b) {
    double q = 0.0;
    if (!(b > a)) {
        return 0.0;
    }
    if (s->spectrum == FB_SPECTRUM_TABLE) {
        double mid = 0.5 * (a + b), half = 0.5 * (b - a);
        for (int g = 0; g < 5; g++) {
            double w = mid + half * gl_x[g];
            q += gl_w[g] * pow(w, n) * sea_S(s, w);
        }
        return q * half;
    }
    double la = log(a), lb = log(b), mid = 0.5 * (la + lb), half = 0.5 * (lb - la);
    for (int g = 0; g < 5; g++) {
        double w = exp(mid + half * gl_x[g]);
        q += gl_w[g] * pow(w, n + 1) * sea_S(s, w);
    }
    return q * half;
}

/* Sets up the panels, the cumulative m0, the tail and m0 of a non-regular sea state. */
static fbStatus sea_quadrature(SeaState* s) {
    if (s->spectrum == FB_SPECTRUM_TABLE) {
        s->panels = s->table_count - 1;
    } else {
        s->panels = QUAD_PANELS;
    }
    s->edges = malloc((size_t)(s->panels + 1) * sizeof *s->edges);
    s->cum = malloc((size_t)(s->panels + 1) * sizeof *s->cum);
    if (s->edges == NULL || s->cum == NULL) {
        return FB_ERR_NOMEM;
    }

    /* Edges: the table's points, or log-spaced from 0.1 wp to 200 wp. */
    for (int p = 0; p <= s->panels; p++) {
        if (s->spectrum == FB_SPECTRUM_TABLE) {
            s->edges[p] = s->tw[p];
        } else {
            s->edges[p] = s->wp * QUAD_LO * pow(QUAD_HI / QUAD_LO, (double)p / s->panels);
        }
    }

    /* Cumulative m0 at the edges. */
    s->cum[0] = 0.0;
    for (int p = 0; p < s->panels; p++) {
        s->cum[p + 1] = s->cum[p] + panel_moment(s, 0, s->edges[p], s->edges[p + 1]);
    }

    /* The w^-5 tail above the last edge (below 0.1 wp JONSWAP is below 1e-300). */
    s->tail_c = 0.0;
    if (s->spectrum != FB_SPECTRUM_TABLE) {
        double W = s->edges[s->panels];
        s->tail_c = sea_S(s, W) * pow(W, 5.0);
    }
    double W = s->edges[s->panels];
    s->m0 = s->cum[s->panels] + s->tail_c * pow(W, -4.0) / 4.0;
    return FB_OK;
}

/* int_a^b w^n S(w) dw of a non-regular sea state over its panels and tail. */
static double sea_moment(const SeaState* s, int n, double a, double b) {
    double q = 0.0;
    const double* e = s->edges;
    int P = s->panels;
    if (!(b > a)) {
        return 0.0;
    }

    /* Panels overlapping [a, b] (first by bisection). */
    int lo = 0, hi = P;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (e[mid] <= a) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    for (int p = lo; p < P && e[p] < b; p++) {
        q += panel_moment(s, n, fmax(a, e[p]), fmin(b, e[p + 1]));
    }

    /* The tail above the last edge: tail_c int w^(n-5) dw. */
    if (s->tail_c > 0.0 && b > e[P]) {
        double W = fmax(a, e[P]);
        if (n == 4) {
            q += isfinite(b) ? s->tail_c * log(b / W) : INFINITY;
        } else {
            double hiv = isfinite(b) ? pow(b, n - 4.0) : 0.0;
            q += s->tail_c * (pow(W, n - 4.0) - hiv) / (4.0 - n);
        }
    }
    return q;
}

/* The frequency where the cumulative m0 reaches `target` [m^2] (bisection inside its panel). */
static double sea_quantile(const SeaState* s, double target) {
    int P = s->panels;
    if (target <= 0.0) {
        return s->edges[0];
    }
    if (target >= s->cum[P]) {
        /* In the tail: cum(W) + c (W^-4 - w^-4) / 4 = target. */
        double W = s->edges[P];
        double rest = target - s->cum[P];
        if (s->tail_c <= 0.0) {
            return W;
        }
        double inv = pow(W, -4.0) - 4.0 * rest / s->tail_c;
        return inv > 0.0 ? pow(inv, -0.25) : W * 1e3;
    }
    int p = 0;
    while (p < P - 1 && s->cum[p + 1] < target) {
        p++;
    }
    double a = s->edges[p], b = s->edges[p + 1];
    for (int it = 0; it < 80 && b - a > 1e-14 * b; it++) {
        double mid = 0.5 * (a + b);
        if (s->cum[p] + panel_moment(s, 0, s->edges[p], mid) < target) {
            a = mid;
        } else {
            b = mid;
        }
    }
    return 0.5 * (a + b);
}

static void sea_free(SeaState* s) {
    free(s->tw);
    free(s->tS);
    free(s->edges);
    free(s->cum);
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
    fbStatus status = sea_quadrature(s);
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
        s->w_lo = sea_quantile(s, 0.5 * (1.0 - cutoff) * s->m0);
        s->w_hi = sea_quantile(s, (1.0 - 0.5 * (1.0 - cutoff)) * s->m0);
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
static long grid_index(const fbWaves* m, int j) {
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
                    double a2 = 2.0 * sea_S(s, w) * weight[d] * m->dw;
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
        m->m_max = grid_index(m, j) > m->m_max ? grid_index(m, j) : m->m_max;
    }
    *out = m;
    return FB_OK;
}

void fb_waves_destroy(fbWaves* waves) {
    if (waves == NULL) {
        return;
    }
    for (int i = 0; i < waves->sea_count; i++) {
        sea_free(&waves->seas[i]);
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
        S += sea_S(&waves->seas[i], w);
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
            m[n] += sea_moment(s, n, w_lo, w_hi);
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
 * The field at points
 * ------------------------------------------------------------------------------------------- */

fbStatus fb_wave_field_create(const fbWaves* waves, int n, const double* x, const double* y,
                              const double* nu, int flags, fbWaveField** out, char* msg,
                              size_t msg_size) {
    assert(waves != NULL && out != NULL && (n < 1 || (x != NULL && y != NULL)));
    *out = NULL;
    if (n < 1) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "a wave field needs at least one point, got %d", n);
    }
    size_t J = (size_t)waves->count;
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "point %d: x and y must be finite",
                           i + 1);
        }
    }
    if (nu != NULL) {
        for (size_t q = 0; q < (size_t)n * J; q++) {
            if (!isfinite(nu[q])) {
                return fb_fail(FB_ERR_INVALID, msg, msg_size,
                               "point %zu: the filter nu must be finite for every component",
                               q / (J ? J : 1) + 1);
            }
        }
    }

    /* Copies of the points (and of the filter when recording). */
    fbWaveField* f = calloc(1, sizeof *f);
    if (f == NULL) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave field's points");
    }
    f->waves = waves;
    f->n = n;
    f->x = malloc((size_t)n * sizeof *f->x);
    f->y = malloc((size_t)n * sizeof *f->y);
    f->cb = malloc((J > 0 ? J : 1) * sizeof *f->cb);
    f->sb = malloc((J > 0 ? J : 1) * sizeof *f->sb);
    f->m = malloc((J > 0 ? J : 1) * sizeof *f->m);
    int ok = f->x != NULL && f->y != NULL && f->cb != NULL && f->sb != NULL && f->m != NULL;
    for (size_t j = 0; ok && j < J; j++) {
        f->cb[j] = cos(waves->beta[j]);
        f->sb[j] = sin(waves->beta[j]);
        f->m[j] = grid_index(waves, (int)j);
    }
    if (ok && nu != NULL && J > 0) {
        f->nu = malloc((size_t)n * J * sizeof *f->nu);
        ok = f->nu != NULL;
        if (ok) {
            memcpy(f->nu, nu, (size_t)n * J * sizeof *f->nu);
        }
    }
    if (ok) {
        memcpy(f->x, x, (size_t)n * sizeof *f->x);
        memcpy(f->y, y, (size_t)n * sizeof *f->y);
    }

    /* For stepping: a_j nu_ij exp(i (e_j - k_j (x cos b_j + y sin b_j))) at every point. */
    if (ok && (flags & FB_WAVE_FIELD_STEP) && J > 0) {
        f->Ar = malloc((size_t)n * J * sizeof *f->Ar);
        f->Ai = malloc((size_t)n * J * sizeof *f->Ai);
        f->c = malloc(J * sizeof *f->c);
        f->s = malloc(J * sizeof *f->s);
        ok = f->Ar && f->Ai && f->c && f->s;
        for (int i = 0; ok && i < n; i++) {
            for (size_t j = 0; j < J; j++) {
                double phi = waves->e[j] - waves->k[j] * (x[i] * f->cb[j] + y[i] * f->sb[j]);
                double a = waves->a[j] * (f->nu ? f->nu[(size_t)i * J + j] : 1.0);
                f->Ar[(size_t)i * J + j] = a * cos(phi);
                f->Ai[(size_t)i * J + j] = a * sin(phi);
            }
        }
    }
    if (!ok) {
        fb_wave_field_destroy(f);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave field's points");
    }
    *out = f;
    return FB_OK;
}

/* Frees a field's record scratch (plan and buffers). */
static void record_scratch_free(fbWaveField* field) {
    if (field->rec_plan != NULL) {
        fftw_destroy_plan(field->rec_plan);
    }
    fftw_free(field->rec_X);
    fftw_free(field->rec_y);
    field->rec_plan = NULL;
    field->rec_X = NULL;
    field->rec_y = NULL;
    field->rec_M = 0;
}

void fb_wave_field_destroy(fbWaveField* field) {
    if (field == NULL) {
        return;
    }
    record_scratch_free(field);
    free(field->x);
    free(field->y);
    free(field->nu);
    free(field->Ar);
    free(field->Ai);
    free(field->c);
    free(field->s);
    free(field->cb);
    free(field->sb);
    free(field->m);
    free(field);
}

int fb_wave_field_count(const fbWaveField* field) {
    return field->n;
}

/* cos and sin of w_j t for every component into the field's scratch. */
static void step_phases(fbWaveField* f, double t) {
    const fbWaves* m = f->waves;
    for (int j = 0; j < m->count; j++) {
        double p = m->w[j] * t;
        f->c[j] = cos(p);
        f->s[j] = sin(p);
    }
}

void fb_wave_field_elevation(fbWaveField* field, double t, double* zeta) {
    const fbWaves* m = field->waves;
    size_t J = (size_t)m->count;
    assert(J == 0 || field->Ar != NULL);
    double r = fb_waves_ramp_factor(m, t);

    /* zeta_i = r sum_j Re[A_ij exp(i w_j t)]. */
    if (J > 0 && r > 0.0) {
        step_phases(field, t);
    }
    for (int i = 0; i < field->n; i++) {
        double z = 0.0;
        if (J > 0 && r > 0.0) {
            const double* Ar = field->Ar + (size_t)i * J;
            const double* Ai = field->Ai + (size_t)i * J;
            for (size_t j = 0; j < J; j++) {
                z += Ar[j] * field->c[j] - Ai[j] * field->s[j];
            }
        }
        zeta[i] = r * z;
    }
}

/* Depth factors cosh(k (z + h)) / sinh(k h) and sinh(k (z + h)) / sinh(k h) (deep: e^{k z}),
 * written with decaying exponentials only. */
static void depth_factors(double k, double z, double h, double* Fc, double* Fs) {
    double e = exp(k * z);
    if (!(h > 0.0) || k * h > 350.0) {
        *Fc = *Fs = e;
        return;
    }
    double b = exp(-k * (z + 2.0 * h));
    double d = 1.0 - exp(-2.0 * k * h);
    *Fc = (e + b) / d;
    *Fs = (e - b) / d;
}

void fb_wave_field_kinematics(fbWaveField* field, double t, const double* z, double* zeta,
                              double (*vel)[3], double (*acc)[3]) {
    const fbWaves* m = field->waves;
    size_t J = (size_t)m->count;
    assert(J == 0 || field->Ar != NULL);
    double r = fb_waves_ramp_factor(m, t), h = m->depth;
    if (J > 0 && r > 0.0) {
        step_phases(field, t);
    }
    for (int i = 0; i < field->n; i++) {
        const double* Ar = field->Ar + (size_t)i * J;
        const double* Ai = field->Ai + (size_t)i * J;

        /* The elevation first: stretching and the dry test need it. */
        double el = 0.0;
        if (r > 0.0) {
            for (size_t j = 0; j < J; j++) {
                el += Ar[j] * field->c[j] - Ai[j] * field->s[j];
            }
        }
        el *= r;
        if (zeta) {
            zeta[i] = el;
        }
        double u[3] = {0, 0, 0}, du[3] = {0, 0, 0};

        /* The evaluation depth: dry above the surface; vertical: z capped at 0; Wheeler:
         * z' = h (z - zeta) / (h + zeta), deep z' = z - zeta. */
        int wet = z[i] <= el && r > 0.0 && J > 0;
        double ze = z[i];
        if (m->stretching == FB_STRETCHING_WHEELER) {
            ze = h > 0.0 ? h * (z[i] - el) / (h + el) : z[i] - el;
        } else if (ze > 0.0) {
            ze = 0.0;
        }
        if (h > 0.0 && ze < -h) {
            ze = -h;
        }

        /* Sum of the components: u_h = a w Fc cos, w = a w Fs sin, and their derivatives. */
        for (size_t j = 0; wet && j < J; j++) {
            double C = Ar[j] * field->c[j] - Ai[j] * field->s[j]; /* a cos(theta) */
            double S = Ar[j] * field->s[j] + Ai[j] * field->c[j]; /* a sin(theta) */
            double w = m->w[j], Fc, Fs;
            depth_factors(m->k[j], ze, h, &Fc, &Fs);
            double cb = field->cb[j], sb = field->sb[j];
            double uh = w * Fc * C, ah = -w * w * Fc * S;
            u[0] += uh * cb;
            u[1] += uh * sb;
            u[2] += w * Fs * S;
            du[0] += ah * cb;
            du[1] += ah * sb;
            du[2] += w * w * Fs * C;
        }
        for (int c = 0; c < 3; c++) {
            if (vel) {
                vel[i][c] = r * u[c];
            }
            if (acc) {
                acc[i][c] = r * du[c];
            }
        }
    }
}

long fb_waves_fft_size(const fbWaves* waves, double dt) {
    if (!(dt > 0.0)) {
        return 0;
    }
    double M = waves->T_rep / dt;
    double r = nearbyint(M);
    if (r < 4.0 || r > 1e9 || fabs(M - r) > 1e-9 * M) {
        return 0;
    }
    long n = (long)r;
    return n % 2 == 0 ? n : 0; /* even, so that the half-spectrum layout is simple */
}

/* Sum of the components of point i directly at t (off-grid ones only, or all). */
static double direct_sum(const fbWaveField* f, int i, double t, int off_grid_only) {
    const fbWaves* m = f->waves;
    size_t J = (size_t)m->count;
    double z = 0.0;
    for (size_t j = 0; j < J; j++) {
        if (off_grid_only && f->m[j] >= 0) {
            continue;
        }
        double a = m->a[j] * (f->nu ? f->nu[(size_t)i * J + j] : 1.0);
        z += a * cos(m->w[j] * t - m->k[j] * (f->x[i] * f->cb[j] + f->y[i] * f->sb[j]) + m->e[j]);
    }
    return z;
}

fbStatus fb_wave_field_record(fbWaveField* field, double t0, double dt, int samples, double* out,
                              char* msg, size_t msg_size) {
    const fbWaves* m = field->waves;
    size_t J = (size_t)m->count;
    int n = field->n;
    if (samples < 1 || !(dt > 0.0) || !isfinite(t0)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "a record needs samples >= 1 and dt > 0, got %d and %g", samples, dt);
    }
    if (dt > fb_waves_max_dt(m)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "dt %g s is larger than a quarter of the shortest component period (%g s)",
                       dt, fb_waves_max_dt(m));
    }

    /* Still water. */
    if (J == 0) {
        memset(out, 0, (size_t)samples * (size_t)n * sizeof *out);
        return FB_OK;
    }

    /* Without an FFT grid for this dt, or for a block so short that summing costs less than
     * one transform per point (J cosines a sample against about 5 M log2 M flops): direct
     * summation. */
    long M = fb_waves_fft_size(m, dt);
    if (M == 0 || m->m_max >= M / 2 || (double)samples * (double)J < 0.5 * (double)M) {
        for (int s = 0; s < samples; s++) {
            double t = t0 + s * dt, r = fb_waves_ramp_factor(m, t);
            for (int i = 0; i < n; i++) {
                out[(size_t)s * (size_t)n + (size_t)i] =
                    r > 0.0 ? r * direct_sum(field, i, t, 0) : 0.0;
            }
        }
        return FB_OK;
    }

    /* One c2r transform of M points: y[q] = sum_m X[m] e^{2 pi i m q / M} with the Hermitian
     * half implied, so X[m] = A / 2 gives y = Re sum A e^{i w t}. Points go in groups of
     * GROUP so that the time-major block is written a row of GROUP values at a time. */
    enum { GROUP = 16 };
    size_t half = (size_t)M / 2 + 1;
    size_t stride = ((size_t)M + 7) / 8 * 8; /* 64-byte aligned outputs, as the plan's */
    if (field->rec_M != M) {
        record_scratch_free(field);
        field->rec_X = fftw_malloc(half * sizeof *field->rec_X);
        field->rec_y = fftw_malloc((size_t)GROUP * stride * sizeof *field->rec_y);
        if (field->rec_X == NULL || field->rec_y == NULL) {
            record_scratch_free(field);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave record");
        }
        field->rec_plan = fftw_plan_dft_c2r_1d((int)M, field->rec_X, field->rec_y, FFTW_ESTIMATE);
        if (field->rec_plan == NULL) {
            record_scratch_free(field);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "FFTW could not plan %ld points", M);
        }
        field->rec_M = M;
    }
    fftw_complex* X = field->rec_X;
    double* y = field->rec_y;
    fftw_plan plan = field->rec_plan;
    double* ramp = malloc((size_t)samples * sizeof *ramp);
    size_t* grid = malloc(J * sizeof *grid); /* the components on the grid */
    double* phi = malloc(3 * J * sizeof *phi);
    if (ramp == NULL || grid == NULL || phi == NULL) {
        free(ramp);
        free(grid);
        free(phi);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave record");
    }
    double *cphi = phi + J, *sphi = phi + 2 * J;
    size_t n_grid = 0;
    for (size_t j = 0; j < J; j++) {
        if (field->m[j] >= 0) {
            grid[n_grid++] = j;
        }
    }
    int has_off_grid = n_grid < J;
    for (int s = 0; s < samples; s++) {
        ramp[s] = fb_waves_ramp_factor(m, t0 + s * dt);
    }

    for (int i0 = 0; i0 < n; i0 += GROUP) {
        int g_count = n - i0 < GROUP ? n - i0 : GROUP;

        /* Each point of the group: the half spectrum at t0, then the transform (the new-array
         * execute needs the plan's alignment: outputs `stride` doubles apart). The phases of
         * the grid components first, their cosines and sines in one vector call. */
        for (int g = 0; g < g_count; g++) {
            int i = i0 + g;
            memset(X, 0, half * sizeof *X);
            for (size_t q = 0; q < n_grid; q++) {
                size_t j = grid[q];
                phi[q] = m->e[j] + m->w[j] * t0 -
                         m->k[j] * (field->x[i] * field->cb[j] + field->y[i] * field->sb[j]);
            }
            fb_cos_sin(phi, n_grid, cphi, sphi);
            for (size_t q = 0; q < n_grid; q++) {
                size_t j = grid[q];
                double a = 0.5 * m->a[j] * (field->nu ? field->nu[(size_t)i * J + j] : 1.0);
                X[field->m[j]][0] += a * cphi[q];
                X[field->m[j]][1] += a * sphi[q];
            }
            fftw_execute_dft_c2r(plan, X, y + (size_t)g * stride);
        }

        /* The block, row by row; off-grid components (regular waves) summed directly. */
        long q = 0; /* s modulo M */
        for (int s = 0; s < samples; s++, q = q + 1 == M ? 0 : q + 1) {
            double* row = out + (size_t)s * (size_t)n + (size_t)i0;
            for (int g = 0; g < g_count; g++) {
                double v = y[(size_t)g * stride + (size_t)q];
                if (has_off_grid && ramp[s] > 0.0) {
                    v += direct_sum(field, i0 + g, t0 + s * dt, 1);
                }
                row[g] = ramp[s] * v;
            }
        }
    }
    free(ramp);
    free(grid);
    free(phi);
    return FB_OK;
}

long fb_waves_nu_per_component(const fbWaves* waves, int n, const unsigned char* region,
                               double axis_deg, double* nu) {
    long outside = 0;
    size_t J = (size_t)waves->count;
    for (int i = 0; i < n; i++) {
        for (size_t j = 0; j < J; j++) {
            int out = 0;
            double heading = fb_heading_fold(waves->beta[j] / DEG - axis_deg);
            nu[(size_t)i * J + j] =
                fb_nu_table((fbRegion)region[i], TWO_PI / waves->w[j], heading, &out);
            outside += out;
        }
    }
    return outside;
}

/* ---------------------------------------------------------------------------------------------
 * Signal tools
 * ------------------------------------------------------------------------------------------- */

int fb_welch(const double* x, long n, double dt, int segment, double* w, double* S) {
    if (segment < 8 || segment % 2 != 0 || segment > n || !(dt > 0.0)) {
        return FB_ERR_INVALID;
    }
    int N = segment, K = N / 2 + 1;
    double* buf = fftw_malloc((size_t)N * sizeof *buf);
    fftw_complex* F = fftw_malloc((size_t)K * sizeof *F);
    double* win = malloc((size_t)N * sizeof *win);
    if (buf == NULL || F == NULL || win == NULL) {
        fftw_free(buf);
        fftw_free(F);
        free(win);
        return FB_ERR_NOMEM;
    }
    fftw_plan plan = fftw_plan_dft_r2c_1d(N, buf, F, FFTW_ESTIMATE);

    /* Periodic Hann window and its power. */
    double U = 0.0;
    for (int q = 0; q < N; q++) {
        win[q] = 0.5 * (1.0 - cos(TWO_PI * q / N));
        U += win[q] * win[q];
    }
    for (int k = 0; k < K; k++) {
        w[k] = TWO_PI * k / (N * dt);
        S[k] = 0.0;
    }

    /* Segments at half overlap: mean removed, windowed, |F|^2 accumulated. */
    int segments = 0;
    for (long start = 0; start + N <= n; start += N / 2) {
        double mean = 0.0;
        for (int q = 0; q < N; q++) {
            mean += x[start + q];
        }
        mean /= N;
        for (int q = 0; q < N; q++) {
            buf[q] = (x[start + q] - mean) * win[q];
        }
        fftw_execute(plan);
        for (int k = 0; k < K; k++) {
            S[k] += F[k][0] * F[k][0] + F[k][1] * F[k][1];
        }
        segments++;
    }

    /* One-sided density in rad/s: 2 |F|^2 dt / (2 pi U), the ends counted once. */
    for (int k = 0; k < K; k++) {
        double factor = (k == 0 || k == K - 1 ? 1.0 : 2.0) * dt / (TWO_PI * U * segments);
        S[k] *= factor;
    }
    fftw_destroy_plan(plan);
    fftw_free(buf);
    fftw_free(F);
    free(win);
    return segments;
}

double fb_welch_dof(int segments) {
    if (segments <= 1) {
        return 2.0;
    }
    const double c = 0.1667; /* correlation of half-overlapping Hann segments */
    return 2.0 * segments / (1.0 + 2.0 * c * c);
}

double fb_chi2_quantile(double dof, double p) {
    /* Wilson-Hilferty: (X / k)^(1/3) is nearly normal with mean 1 - 2/(9k), variance 2/(9k). */
    double z = fb_normal_quantile(p);
    double v = 2.0 / (9.0 * dof);
    double c = 1.0 - v + z * sqrt(v);
    return dof * c * c * c;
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
                double a2 = 2.0 * sea_S(s, w) * weight[d] * dw;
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
