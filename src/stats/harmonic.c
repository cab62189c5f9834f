/* Coefficients from force signals (docs/theory.md, "Coefficients from CFD force signals").
 *
 * One pass over the whole periods accumulates everything both fits need: the Gram matrix X^T X
 * and X^T y of the basis 1, cos(k w tau), sin(k w tau) (k = 1 .. K), y^T y, and the peaks of each
 * period. The normal equations (at most 17 unknowns, nearly diagonal over whole periods) are
 * solved by Cholesky in plain C; the force is centred on its window mean first, so that a large
 * mean (a steady current) does not cost digits in the sums. cos and sin are evaluated exactly
 * every RESYNC samples and carried between by rotation through w dt, which is recomputed only
 * when the step changes.
 */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <freeboard/harmonic.h>

#include "internal.h"

/* Samples between exact evaluations of cos and sin (rotation in between). */
#define RESYNC 32

/* Unknowns of the largest model: the mean and a cos and a sin per harmonic. */
#define P_MAX (1 + 2 * FB_HARMONIC_MAX)

/* Relative slack on times at the ends of the window (rounding of the times written). */
#define TIME_SLACK 1e-9

/* Writes a sentence into msg and returns `status`. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static fbStatus
fail(char* msg, size_t msg_size, fbStatus status, const char* fmt, ...) {
    if (msg != NULL && msg_size > 0) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(msg, msg_size, fmt, args);
        va_end(args);
    }
    return status;
}

fbHarmonicDef fb_harmonic_def_default(void) {
    fbHarmonicDef d;
    d.period = 0.0;
    d.velocity = NAN;
    d.kc = NAN;
    d.length = NAN;
    d.displaced_mass = 0.0;
    d.ramp = 0.0;
    d.time_shift = 0.0;
    d.oscillating = FB_OSCILLATING_FLUID;
    d.harmonics = 3;
    return d;
}

fbStatus fb_harmonic_motion(const fbHarmonicDef* def, double* velocity, double* kc, char* msg,
                            size_t msg_size) {
    assert(def != NULL && velocity != NULL);

    /* Ranges of the plain numbers. */
    if (!(def->period > 0.0) || !isfinite(def->period)) {
        return fail(msg, msg_size, FB_ERR_INVALID, "the period %g s is not positive", def->period);
    }
    if (!isnan(def->length) && !(def->length > 0.0 && isfinite(def->length))) {
        return fail(msg, msg_size, FB_ERR_INVALID, "the length L %g m is not positive",
                    def->length);
    }
    if (!(def->displaced_mass >= 0.0) || !isfinite(def->displaced_mass)) {
        return fail(msg, msg_size, FB_ERR_INVALID, "the displaced mass %g kg is negative",
                    def->displaced_mass);
    }
    if (!isfinite(def->ramp) || !isfinite(def->time_shift)) {
        return fail(msg, msg_size, FB_ERR_INVALID, "the ramp and the time shift must be finite");
    }
    if (def->harmonics < 1 || def->harmonics > FB_HARMONIC_MAX) {
        return fail(msg, msg_size, FB_ERR_INVALID, "harmonics %d is not in 1 .. %d", def->harmonics,
                    FB_HARMONIC_MAX);
    }
    if (def->oscillating != FB_OSCILLATING_FLUID && def->oscillating != FB_OSCILLATING_BODY) {
        return fail(msg, msg_size, FB_ERR_INVALID, "unknown oscillating side %d",
                    (int)def->oscillating);
    }

    /* The velocity: given, or from KC and L; exactly one way. */
    double v = def->velocity;
    if (!isnan(def->velocity) && !isnan(def->kc)) {
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "both the velocity and KC are given; give one (V = KC L / T)");
    }
    if (isnan(v)) {
        if (isnan(def->kc) || isnan(def->length)) {
            return fail(msg, msg_size, FB_ERR_INVALID,
                        "the motion needs the velocity amplitude, or KC with the length L");
        }
        if (!(def->kc > 0.0) || !isfinite(def->kc)) {
            return fail(msg, msg_size, FB_ERR_INVALID, "KC %g is not positive", def->kc);
        }
        v = def->kc * def->length / def->period;
    }
    if (!(v > 0.0) || !isfinite(v)) {
        return fail(msg, msg_size, FB_ERR_INVALID, "the velocity amplitude %g m/s is not positive",
                    v);
    }
    *velocity = v;
    if (kc != NULL) {
        *kc = isnan(def->length) ? NAN : v * def->period / def->length;
    }
    return FB_OK;
}

void fb_harmonic_decompose(double amplitude, double phase, double* inertia, double* viscous) {
    *inertia = amplitude * cos(phase);
    *viscous = -amplitude * sin(phase);
}

void fb_harmonic_coefficients(fbOscillating oscillating, double inertia, double viscous,
                              double velocity, double omega, double displaced_mass,
                              double* added_mass, double* damping) {
    if (oscillating == FB_OSCILLATING_BODY) {
        *added_mass = -inertia / (velocity * omega);
        *damping = -viscous / velocity;
    } else {
        *added_mass = inertia / (velocity * omega) - displaced_mass;
        *damping = viscous / velocity;
    }
}

/* Cholesky factor of the leading p x p block of the symmetric matrix a (row-major, stride
 * P_MAX, upper triangle used) into l (lower triangle). Returns 0 unless positive definite. */
static int cholesky(const double a[P_MAX][P_MAX], int p, double l[P_MAX][P_MAX]) {
    for (int j = 0; j < p; j++) {
        /* Diagonal: what remains of a_jj after the columns before it. */
        double d = a[j][j];
        for (int k = 0; k < j; k++) {
            d -= l[j][k] * l[j][k];
        }
        if (!(d > 1e-13 * a[j][j]) || !(d > 0.0)) {
            return 0;
        }
        l[j][j] = sqrt(d);

        /* The column below it (a is read from its upper triangle). */
        for (int i = j + 1; i < p; i++) {
            double s = a[j][i];
            for (int k = 0; k < j; k++) {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / l[j][j];
        }
    }
    return 1;
}

/* Solves L L^T x = b for x (p unknowns); l is not changed. */
static void cholesky_solve(double l[P_MAX][P_MAX], int p, const double* b, double* x) {
    double y[P_MAX];
    for (int i = 0; i < p; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++) {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    for (int i = p - 1; i >= 0; i--) {
        double s = y[i];
        for (int k = i + 1; k < p; k++) {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
}

/* Everything one pass over the window gathers. Index 0 is the constant, 2k-1 cos(k w tau),
 * 2k sin(k w tau). */
typedef struct Sums {
    double g[P_MAX][P_MAX]; /* X^T X, upper triangle */
    double r[P_MAX];        /* X^T y, y centred on ybar */
    double yy;              /* y^T y */
    double ybar;            /* the window mean that was removed */
    long n;                 /* samples */
    double peak_max_sum;    /* sum over periods of each period's largest force */
    double peak_min_sum;    /* ... and smallest */
    int peak_periods;       /* periods with at least one sample */
} Sums;

/* The window [t_start, t_stop) as sample indices [first, last). */
typedef struct Window {
    long first, last;
    double t_start, t_stop;
    int periods;
} Window;

/* Finds the whole periods after the ramp. */
static fbStatus find_window(const fbHarmonicDef* def, const double* t, long n, Window* w, char* msg,
                            size_t msg_size) {
    double T = def->period;
    if (n < 2) {
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "the signal has %ld sample%s; at least two "
                    "whole periods are needed",
                    n, n == 1 ? "" : "s");
    }

    /* Whole periods from the ramp (or the first sample, if later) to the last sample. */
    w->t_start = def->ramp > t[0] ? def->ramp : t[0];
    double span = (t[n - 1] - w->t_start) / T;
    fbStatus st = fb_count_check(span > 0.0 ? span : 0.0, 1e9, 0.0,
                                 "the number of periods the signal spans (after the ramp)", NULL,
                                 msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    w->periods = span > 0.0 ? (int)floor(span + TIME_SLACK) : 0;
    if (w->periods < 2) {
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "the signal has %.3g period%s of %g s after the ramp (t = %g .. %g s); at "
                    "least two whole periods are needed",
                    span > 0.0 ? span : 0.0, span == 1.0 ? "" : "s", T, w->t_start, t[n - 1]);
    }
    w->t_stop = w->t_start + w->periods * T;

    /* Sample indices: t in [t_start, t_stop), with a little slack for written times. */
    double slack = TIME_SLACK * T;
    long i = 0;
    while (i < n && t[i] < w->t_start - slack) {
        i++;
    }
    w->first = i;
    while (i < n && t[i] < w->t_stop - slack) {
        i++;
    }
    w->last = i;
    return FB_OK;
}

/* One pass over the window: the sums of both fits. */
static void accumulate(const fbHarmonicDef* def, const double* t, const double* f, const Window* w,
                       Sums* s) {
    const int K = def->harmonics;
    const int p = 1 + 2 * K;
    const double T = def->period;
    const double omega = 2.0 * FB_PI / T;
    memset(s, 0, sizeof *s);

    /* Window mean, removed before the products are summed. */
    double sum = 0.0;
    for (long i = w->first; i < w->last; i++) {
        sum += f[i];
    }
    s->n = w->last - w->first;
    s->ybar = sum / (double)s->n;

    /* Phase at the window's start, reduced to [0, 2 pi): tau = t + shift. */
    double theta0 = fmod(omega * (w->t_start + def->time_shift), 2.0 * FB_PI);

    /* The pass. c[k], sn[k]: cos and sin of k w tau. */
    double c[FB_HARMONIC_MAX + 1], sn[FB_HARMONIC_MAX + 1];
    double x[P_MAX];
    double c1 = 1.0, s1 = 0.0; /* cos, sin of w tau at the current sample */
    double cd = 1.0, sd = 0.0; /* cos, sin of w dt for the current step */
    double dt_rot = -1.0;      /* the step cd, sd belong to */
    double inv_T = 1.0 / T;

    /* A step is taken as the previous one (no new cos, sin) when the two differ by less than
     * the rounding of the times written (4 ulp of the last time) plus 1e-12 rad of phase: the
     * phase error this carries is bounded by RESYNC times that before the next exact value. */
    double t_max =
        fabs(t[w->last - 1]) > fabs(t[w->first]) ? fabs(t[w->last - 1]) : fabs(t[w->first]);
    double dt_slack = 4.0 * DBL_EPSILON * t_max + 1e-12 / omega;
    int period = -1;
    double pmax = 0.0, pmin = 0.0;
    for (long i = w->first; i < w->last; i++) {
        double elapsed = t[i] - w->t_start;

        /* cos and sin of w tau: exactly now and then, else one rotation through w dt. */
        long k_in = i - w->first;
        if (k_in % RESYNC == 0) {
            double theta = theta0 + omega * elapsed;
            c1 = cos(theta);
            s1 = sin(theta);
        } else {
            double dt = t[i] - t[i - 1];
            if (!(fabs(dt - dt_rot) <= dt_slack)) {
                cd = cos(omega * dt);
                sd = sin(omega * dt);
                dt_rot = dt;
            }
            double cn = c1 * cd - s1 * sd;
            s1 = s1 * cd + c1 * sd;
            c1 = cn;
        }

        /* The basis row: 1, cos k w tau, sin k w tau by the angle-addition recurrence. */
        c[1] = c1;
        sn[1] = s1;
        x[0] = 1.0;
        x[1] = c1;
        x[2] = s1;
        for (int k = 2; k <= K; k++) {
            c[k] = c[k - 1] * c1 - sn[k - 1] * s1;
            sn[k] = sn[k - 1] * c1 + c[k - 1] * s1;
            x[2 * k - 1] = c[k];
            x[2 * k] = sn[k];
        }

        /* Products: X^T X (upper triangle), X^T y, y^T y. */
        double y = f[i] - s->ybar;
        for (int a = 0; a < p; a++) {
            double xa = x[a];
            for (int b = a; b < p; b++) {
                s->g[a][b] += xa * x[b];
            }
            s->r[a] += xa * y;
        }
        s->yy += y * y;

        /* Peaks of each whole period (the report's amplitude). */
        int j = (int)(elapsed * inv_T);
        j = j >= w->periods ? w->periods - 1 : j;
        if (j != period) {
            if (period >= 0) {
                s->peak_max_sum += pmax;
                s->peak_min_sum += pmin;
                s->peak_periods++;
            }
            period = j;
            pmax = f[i];
            pmin = f[i];
        } else {
            pmax = f[i] > pmax ? f[i] : pmax;
            pmin = f[i] < pmin ? f[i] : pmin;
        }
    }
    if (period >= 0) {
        s->peak_max_sum += pmax;
        s->peak_min_sum += pmin;
        s->peak_periods++;
    }
}

/* Residual sum of squares of y - b0 - b1 cos - b2 sin, from the sums. */
static double rss_first(const Sums* s, const double b[3]) {
    double q = s->yy;
    for (int a = 0; a < 3; a++) {
        q -= 2.0 * b[a] * s->r[a];
        for (int c = 0; c < 3; c++) {
            double g = a <= c ? s->g[a][c] : s->g[c][a];
            q += b[a] * g * b[c];
        }
    }
    return q > 0.0 ? q : 0.0;
}

/* The parts of a fit both methods share: motion, window, amplitudes, coefficients. */
static void fill_common(const fbHarmonicDef* def, double velocity, double kc, const Window* w,
                        long samples, fbHarmonicFit* fit) {
    fit->omega = 2.0 * FB_PI / def->period;
    fit->velocity = velocity;
    fit->kc = kc;
    fit->amplitude = hypot(fit->inertia_amplitude, fit->viscous_amplitude);
    fit->phase = atan2(-fit->viscous_amplitude, fit->inertia_amplitude);
    fb_harmonic_coefficients(def->oscillating, fit->inertia_amplitude, fit->viscous_amplitude,
                             velocity, fit->omega, def->displaced_mass, &fit->added_mass,
                             &fit->damping);
    fit->ca = def->displaced_mass > 0.0 ? fit->added_mass / def->displaced_mass : NAN;
    fit->periods_used = w->periods;
    fit->t_start = w->t_start;
    fit->t_stop = w->t_stop;
    fit->samples = samples;
}

/* Marks a fit's standard errors as unknown. */
static void no_errors(fbHarmonicFit* fit) {
    fit->mean_se = NAN;
    fit->amplitude_se = NAN;
    fit->phase_se = NAN;
    fit->inertia_amplitude_se = NAN;
    fit->viscous_amplitude_se = NAN;
    fit->added_mass_se = NAN;
    fit->damping_se = NAN;
}

/* The least-squares fit from the sums. Returns 0 when the normal equations are singular. */
static int solve_least_squares(const fbHarmonicDef* def, const Sums* s, double velocity, double kc,
                               const Window* w, fbHarmonicFit* fit) {
    const int K = def->harmonics;
    const int p = 1 + 2 * K;
    double l[P_MAX][P_MAX];
    memset(l, 0, sizeof l);
    if (!cholesky(s->g, p, l)) {
        return 0;
    }
    double beta[P_MAX];
    cholesky_solve(l, p, s->r, beta);

    /* Coefficients: mean, first harmonic, higher harmonics as amplitude and phase. */
    memset(fit, 0, sizeof *fit);
    fit->mean = s->ybar + beta[0];
    fit->inertia_amplitude = beta[1];
    fit->viscous_amplitude = beta[2];
    fit->harmonics = K;
    for (int k = 1; k <= K; k++) {
        fit->harmonic[k] = hypot(beta[2 * k - 1], beta[2 * k]);
        fit->harmonic_phase[k] = atan2(-beta[2 * k], beta[2 * k - 1]);
    }
    fill_common(def, velocity, kc, w, s->n, fit);
    fit->residual_rms = sqrt(rss_first(s, beta) / (double)s->n);

    /* Standard errors: sigma^2 (X^T X)^-1 with sigma^2 from the residual of the whole model. */
    double rss = s->yy;
    for (int a = 0; a < p; a++) {
        rss -= beta[a] * s->r[a];
    }
    rss = rss > 0.0 ? rss : 0.0;
    double sigma2 = s->n > p ? rss / (double)(s->n - p) : NAN;
    double cov[3][3];
    for (int j = 0; j < 3; j++) {
        double e[P_MAX] = {0.0}, col[P_MAX];
        e[j] = 1.0;
        cholesky_solve(l, p, e, col);
        for (int i = 0; i < 3; i++) {
            cov[i][j] = sigma2 * col[i];
        }
    }
    double fi = fit->inertia_amplitude, fv = fit->viscous_amplitude, ft = fit->amplitude;
    fit->mean_se = sqrt(cov[0][0]);
    fit->inertia_amplitude_se = sqrt(cov[1][1]);
    fit->viscous_amplitude_se = sqrt(cov[2][2]);

    /* Amplitude and phase by the delta method. */
    if (ft > 0.0) {
        double va =
            (fi * fi * cov[1][1] + fv * fv * cov[2][2] + 2.0 * fi * fv * cov[1][2]) / (ft * ft);
        double vp = (fv * fv * cov[1][1] + fi * fi * cov[2][2] - 2.0 * fi * fv * cov[1][2]) /
                    (ft * ft * ft * ft);
        fit->amplitude_se = sqrt(va > 0.0 ? va : 0.0);
        fit->phase_se = sqrt(vp > 0.0 ? vp : 0.0);
    } else {
        fit->amplitude_se = NAN;
        fit->phase_se = NAN;
    }
    fit->added_mass_se = fit->inertia_amplitude_se / (velocity * fit->omega);
    fit->damping_se = fit->viscous_amplitude_se / velocity;
    return 1;
}

/* The report's method from the sums: Ft from the peaks, phi minimising the squared error with
 * Ft fixed (Newton on J(phi) from the orthogonal-basis solution). */
static void solve_report(const fbHarmonicDef* def, const Sums* s, double velocity, double kc,
                         const Window* w, fbHarmonicFit* fit) {
    memset(fit, 0, sizeof *fit);
    double ft = (s->peak_max_sum - s->peak_min_sum) / (2.0 * (double)s->peak_periods);
    double sc = s->r[1], ss = s->r[2];
    double scc = s->g[1][1], sss = s->g[2][2], scs = s->g[1][2];

    /* J(phi) = yy - 2 Ft (cos phi Sc - sin phi Ss) + Ft^2 (cos^2 Scc - sin 2phi Scs + sin^2 Sss)
     * (y centred on the window mean). */
    double phi = atan2(-ss, sc);
    for (int it = 0; it < 8; it++) {
        double d1 = 2.0 * ft * (sin(phi) * sc + cos(phi) * ss) +
                    ft * ft * (sin(2.0 * phi) * (sss - scc) - 2.0 * cos(2.0 * phi) * scs);
        double d2 = 2.0 * ft * (cos(phi) * sc - sin(phi) * ss) +
                    ft * ft * (2.0 * cos(2.0 * phi) * (sss - scc) + 4.0 * sin(2.0 * phi) * scs);
        if (!(d2 > 0.0)) {
            break;
        }
        double step = d1 / d2;
        phi -= step;
        if (fabs(step) < 1e-15) {
            break;
        }
    }

    /* Decomposition and coefficients; the residual after the window mean and this harmonic. */
    fb_harmonic_decompose(ft, phi, &fit->inertia_amplitude, &fit->viscous_amplitude);
    fit->mean = s->ybar;
    fit->harmonics = 1;
    fit->harmonic[1] = ft;
    fit->harmonic_phase[1] = phi;
    fill_common(def, velocity, kc, w, s->n, fit);
    fit->amplitude = ft;
    fit->phase = phi;
    double b[3] = {0.0, fit->inertia_amplitude, fit->viscous_amplitude};
    fit->residual_rms = sqrt(rss_first(s, b) / (double)s->n);
    no_errors(fit);
}

fbStatus fb_harmonic_fit(const fbHarmonicDef* def, const double* t, const double* f, long n,
                         fbHarmonicFit* least_squares, fbHarmonicFit* report, char* msg,
                         size_t msg_size) {
    assert(def != NULL && (n == 0 || (t != NULL && f != NULL)));

    /* The motion and the window of whole periods. */
    double velocity = 0.0, kc = NAN;
    fbStatus status = fb_harmonic_motion(def, &velocity, &kc, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    Window w = {0, 0, 0.0, 0.0, 0};
    status = find_window(def, t, n, &w, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }

    /* Enough samples for the model: more than 2 K per period on average, and more than p. */
    const int K = def->harmonics;
    long samples = w.last - w.first;
    if (samples < (long)(2 * K + 1) * w.periods || samples <= 2 * (2 * K + 1)) {
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "%ld samples in %d periods cannot resolve %d harmonic%s (more than %d per "
                    "period are needed)",
                    samples, w.periods, K, K == 1 ? "" : "s", 2 * K);
    }
    for (long i = w.first; i < w.last; i++) {
        if (!isfinite(f[i]) || (i > w.first && !(t[i] > t[i - 1]))) {
            return fail(msg, msg_size, FB_ERR_INVALID,
                        "sample %ld (t = %g s): the force is not finite or time does not "
                        "increase",
                        i + 1, t[i]);
        }
    }

    /* The pass, then both solutions from its sums. */
    Sums s;
    accumulate(def, t, f, &w, &s);
    if (least_squares != NULL && !solve_least_squares(def, &s, velocity, kc, &w, least_squares)) {
        return fail(msg, msg_size, FB_ERR_NUMERIC,
                    "the normal equations of %d harmonics are singular for these sample times", K);
    }
    if (report != NULL) {
        solve_report(def, &s, velocity, kc, &w, report);
    }
    return FB_OK;
}

fbStatus fb_harmonic_mean(const double* t, const double* f, long n, double skip, double* mean) {
    double sum = 0.0;
    long count = 0;
    for (long i = 0; i < n; i++) {
        if (t[i] >= skip) {
            sum += f[i];
            count++;
        }
    }
    if (count == 0) {
        return FB_ERR_INVALID;
    }
    *mean = sum / (double)count;
    return FB_OK;
}

double fb_harmonic_drag_cd(double force, double density, double area, double speed) {
    if (!(area > 0.0) || !(speed > 0.0) || !(density > 0.0)) {
        return NAN;
    }
    return fabs(force) / (0.5 * density * area * speed * speed);
}

fbStatus fb_harmonic_morison(const double* velocity, const double* damping, int n, double density,
                             double area, fbMorisonFit* out, char* msg, size_t msg_size) {
    assert(out != NULL && (n == 0 || (velocity != NULL && damping != NULL)));
    memset(out, 0, sizeof *out);
    if (!(density > 0.0) || !(area > 0.0)) {
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "the Morison fit needs a positive density and projected area");
    }
    if (n < 2) {
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "the Morison fit needs at least two cases (%d given)", n);
    }

    /* Straight line B = B1 + k V by least squares, about the mean velocity. */
    double vm = 0.0, bm = 0.0;
    out->v_min = INFINITY;
    out->v_max = -INFINITY;
    for (int i = 0; i < n; i++) {
        vm += velocity[i];
        bm += damping[i];
        out->v_min = velocity[i] < out->v_min ? velocity[i] : out->v_min;
        out->v_max = velocity[i] > out->v_max ? velocity[i] : out->v_max;
    }
    vm /= n;
    bm /= n;
    double svv = 0.0, svb = 0.0, sbb = 0.0;
    for (int i = 0; i < n; i++) {
        svv += (velocity[i] - vm) * (velocity[i] - vm);
        svb += (velocity[i] - vm) * (damping[i] - bm);
        sbb += (damping[i] - bm) * (damping[i] - bm);
    }
    if (!(svv > 1e-24 * vm * vm)) {
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "the Morison fit needs at least two different velocities");
    }
    double k = svb / svv;
    double factor = 8.0 / (3.0 * FB_PI) * 0.5 * density * area; /* dB/dV per unit Cd */
    out->cases = n;
    out->b1 = bm - k * vm;
    out->bq = k / (8.0 / (3.0 * FB_PI));
    out->cd = k / factor;

    /* Quality: residuals, R^2, standard errors (none with two points). */
    double rss = 0.0, max_rel = 0.0;
    for (int i = 0; i < n; i++) {
        double e = damping[i] - (out->b1 + k * velocity[i]);
        rss += e * e;
        double rel = damping[i] != 0.0 ? fabs(e / damping[i]) : fabs(e);
        max_rel = rel > max_rel ? rel : max_rel;
    }
    out->rms = sqrt(rss / n);
    out->max_rel = max_rel;
    out->r2 = sbb > 0.0 ? 1.0 - rss / sbb : NAN;
    if (n > 2) {
        double s2 = rss / (n - 2);
        out->cd_se = sqrt(s2 / svv) / factor;
        out->b1_se = sqrt(s2 * (1.0 / n + vm * vm / svv));
    } else {
        out->cd_se = NAN;
        out->b1_se = NAN;
    }
    return FB_OK;
}
