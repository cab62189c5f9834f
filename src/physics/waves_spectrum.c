/* Sea-state spectra (JONSWAP, PM, tables, regular), DNV's gamma, dispersion, spreading, and one
 * sea state's spectral quadrature, moments and quantiles. docs/theory.md, section "Waves". */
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
double fb_waves_sea_density(const SeaState* s, double w) {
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
            q += gl_w[g] * pow(w, n) * fb_waves_sea_density(s, w);
        }
        return q * half;
    }
    double la = log(a), lb = log(b), mid = 0.5 * (la + lb), half = 0.5 * (lb - la);
    for (int g = 0; g < 5; g++) {
        double w = exp(mid + half * gl_x[g]);
        q += gl_w[g] * pow(w, n + 1) * fb_waves_sea_density(s, w);
    }
    return q * half;
}

/* Sets up the panels, the cumulative m0, the tail and m0 of a non-regular sea state. */
fbStatus fb_waves_sea_quadrature(SeaState* s) {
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
        s->tail_c = fb_waves_sea_density(s, W) * pow(W, 5.0);
    }
    double W = s->edges[s->panels];
    s->m0 = s->cum[s->panels] + s->tail_c * pow(W, -4.0) / 4.0;
    return FB_OK;
}

/* int_a^b w^n S(w) dw of a non-regular sea state over its panels and tail. */
double fb_waves_sea_moment(const SeaState* s, int n, double a, double b) {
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
double fb_waves_sea_quantile(const SeaState* s, double target) {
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

void fb_waves_sea_free(SeaState* s) {
    free(s->tw);
    free(s->tS);
    free(s->edges);
    free(s->cum);
}
