/* Gumbel fits, fractiles and event rates (see extremes.h and docs/theory.md). */
#include <freeboard/extremes.h>

#include <math.h>
#include <stddef.h>

#define PI 3.14159265358979323846

/* Mean and sample standard deviation (n - 1); FB_ERR_INVALID unless n >= 2 finite values with
 * a spread. */
static fbStatus mean_std(const double* x, int n, double* mean, double* sd) {
    if (x == NULL || n < 2) {
        return FB_ERR_INVALID;
    }
    double m = 0.0, m2 = 0.0;
    for (int i = 0; i < n; ++i) {
        if (!isfinite(x[i])) {
            return FB_ERR_INVALID;
        }
        double d = x[i] - m;
        m += d / (i + 1);
        m2 += d * (x[i] - m);
    }
    double s = sqrt(m2 / (n - 1));
    if (!(s > 1e-300) || !(s > 1e-14 * fabs(m))) {
        return FB_ERR_INVALID;
    }
    *mean = m;
    *sd = s;
    return FB_OK;
}

fbStatus fb_gumbel_fit_moments(const double* x, int n, fbGumbel* out) {
    double m, s;
    fbStatus st = mean_std(x, n, &m, &s);
    if (st != FB_OK) {
        return st;
    }
    out->n = n;
    out->beta = s * sqrt(6.0) / PI;
    out->mu = m - FB_EULER_GAMMA * out->beta;
    out->se_mu = out->se_beta = out->cov = NAN;
    return FB_OK;
}

/* The likelihood equation for beta, g(beta) = beta - mean + S1 / S0 with S0 = sum e^(-y/beta),
 * S1 = sum y e^(-y/beta), y = x - min(x) (the shift cancels and keeps e^ <= 1); and g'. */
static double ml_equation(const double* x, int n, double xmin, double mean, double beta,
                          double* slope) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < n; ++i) {
        double y = x[i] - xmin;
        double e = exp(-y / beta);
        s0 += e;
        s1 += y * e;
        s2 += y * y * e;
    }
    double r = s1 / s0;
    /* d(S1/S0)/dbeta = (S2 S0 - S1^2) / (S0^2 beta^2) */
    *slope = 1.0 + (s2 / s0 - r * r) / (beta * beta);
    return beta - (mean - xmin) + r;
}

fbStatus fb_gumbel_fit_ml(const double* x, int n, fbGumbel* out) {
    double m, s;
    fbStatus st = mean_std(x, n, &m, &s);
    if (st != FB_OK) {
        return st;
    }
    double xmin = x[0];
    for (int i = 1; i < n; ++i) {
        xmin = x[i] < xmin ? x[i] : xmin;
    }

    /* Bracket the root: g -> min(x) - mean < 0 as beta -> 0+, g -> beta > 0 for large beta. */
    double lo = 1e-6 * s, hi = s, slope;
    while (ml_equation(x, n, xmin, m, hi, &slope) < 0.0) {
        hi *= 2.0;
        if (hi > 1e6 * s) {
            return FB_ERR_NUMERIC;
        }
    }
    while (ml_equation(x, n, xmin, m, lo, &slope) > 0.0) {
        lo *= 0.5;
        if (lo < 1e-12 * s) {
            return FB_ERR_NUMERIC;
        }
    }

    /* Newton from the moment estimate, falling back to bisection outside the bracket. */
    double beta = s * sqrt(6.0) / PI;
    if (beta <= lo || beta >= hi) {
        beta = 0.5 * (lo + hi);
    }
    int converged = 0;
    for (int it = 0; it < 200; ++it) {
        double g = ml_equation(x, n, xmin, m, beta, &slope);
        if (g > 0.0) {
            hi = beta;
        } else {
            lo = beta;
        }
        double next = beta - g / slope;
        if (!(next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        }
        if (fabs(next - beta) <= 1e-12 * beta) {
            beta = next;
            converged = 1;
            break;
        }
        beta = next;
    }
    if (!converged) {
        return FB_ERR_NUMERIC;
    }

    /* mu from its likelihood equation, then the asymptotic covariance (expected information). */
    double s0 = 0.0;
    for (int i = 0; i < n; ++i) {
        s0 += exp(-(x[i] - xmin) / beta);
    }
    out->n = n;
    out->beta = beta;
    out->mu = xmin - beta * log(s0 / n);
    double b2n = beta * beta / n, c = 1.0 - FB_EULER_GAMMA;
    out->se_mu = sqrt((1.0 + 6.0 * c * c / (PI * PI)) * b2n);
    out->se_beta = sqrt(6.0 / (PI * PI) * b2n);
    out->cov = 6.0 * c / (PI * PI) * b2n;
    return FB_OK;
}

double fb_gumbel_cdf(double mu, double beta, double x) {
    return exp(-exp(-(x - mu) / beta));
}

double fb_gumbel_fractile(double mu, double beta, double p) {
    return mu - beta * log(-log(p));
}

double fb_gumbel_fractile_se(const fbGumbel* g, double p) {
    double y = -log(-log(p));
    double v = g->se_mu * g->se_mu + y * y * g->se_beta * g->se_beta + 2.0 * y * g->cov;
    return v >= 0.0 ? sqrt(v) : NAN;
}

void fb_gumbel_fractile_band(const fbGumbel* g, double p, double level, double* lower,
                             double* upper) {
    double x = fb_gumbel_fractile(g->mu, g->beta, p);
    double z = fb_normal_quantile(0.5 * (1.0 + level));
    double se = fb_gumbel_fractile_se(g, p);
    *lower = x - z * se;
    *upper = x + z * se;
}

double fb_normal_quantile(double p) {
    /* Acklam's rational approximation (relative error 1.15e-9). */
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                               -2.759285104469687e+02, 1.383577518672690e+02,
                               -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                               -1.556989798598866e+02, 6.680131188771972e+01,
                               -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                               -2.400758277161838e+00, -2.549732539343734e+00,
                               4.374664141464968e+00,  2.938163982698783e+00};
    static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                               3.754408661907416e+00};
    if (!(p > 0.0 && p < 1.0)) {
        return p == 0.0 ? -INFINITY : p == 1.0 ? INFINITY : NAN;
    }
    double x, q, r;
    if (p < 0.02425) {
        q = sqrt(-2.0 * log(p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    } else if (p <= 1.0 - 0.02425) {
        q = p - 0.5;
        r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
    } else {
        q = sqrt(-2.0 * log(1.0 - p));
        x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    }

    /* One Halley step on Phi(x) - p with Phi from erfc. */
    double e = 0.5 * erfc(-x / sqrt(2.0)) - p;
    double u = e * sqrt(2.0 * PI) * exp(0.5 * x * x);
    return x - u / (1.0 + 0.5 * x * u);
}

void fb_gumbel_plotting_positions(int n, double* reduced) {
    for (int i = 1; i <= n; ++i) {
        reduced[i - 1] = -log(-log((double)i / (n + 1)));
    }
}

void fb_event_rate(double count, double duration, double* rate, double* se) {
    if (!(duration > 0.0)) {
        *rate = *se = NAN;
        return;
    }
    *rate = count / duration;
    *se = sqrt(count) / duration;
}
