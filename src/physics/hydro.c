/* One body's frequency-domain hydrodynamic data and the radiation memory (engine: no files).
 *
 * The small-motion rigid map used to move 6x6 data: a point displaced by r from the old
 * reference point moves by u_old = u_new + theta x (old - new) = u_new + r x theta, so
 * eta_old = T eta_new with T = [[I, [r]x], [0, I]] and [r]x the cross-product matrix
 * ([r]x v = r x v). Loads transform with T^T (virtual work), inertia matrices as T^T M T;
 * stiffness matrices need the extra term of fb_stiffness_move. docs/theory.md, section
 * "Frequency-domain data and radiation memory", derives all three.
 */
#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/hydro.h>

#include "internal.h"

/* B is tapered by a cosine from 1 at TAPER_B_START w_max to 0 at w_max (and is zero above). */
#define TAPER_B_START 0.8

/* K is tapered from 1 at TAPER_K_START t_max to 0 at t_max. */
#define TAPER_K_START 0.8

/* Most samples of K accepted (10^7 x 36 doubles is 2.9 GB). */
#define MEMORY_MAX_SAMPLES 10000000

void fb_radiation_free(fbRadiation* radiation) {
    if (radiation == NULL) {
        return;
    }
    free(radiation->w);
    free(radiation->A);
    free(radiation->B);
    radiation->w = NULL;
    radiation->A = NULL;
    radiation->B = NULL;
    radiation->count = 0;
}

void fb_excitation_free(fbExcitation* excitation) {
    if (excitation == NULL) {
        return;
    }
    free(excitation->w);
    free(excitation->beta);
    free(excitation->re);
    free(excitation->im);
    excitation->w = NULL;
    excitation->beta = NULL;
    excitation->re = NULL;
    excitation->im = NULL;
    excitation->freq_count = 0;
    excitation->heading_count = 0;
}

/* Index i of the interval [x[i], x[i+1]] holding v, for x strictly increasing with n >= 2 and
 * x[0] <= v <= x[n-1] (binary search). */
static int bracket(const double* x, int n, double v) {
    int lo = 0;
    int hi = n - 1;
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (x[mid] <= v) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

void fb_radiation_at(const fbRadiation* radiation, double w, double A[36], double B[36]) {
    assert(radiation != NULL && radiation->count >= 1 && A != NULL && B != NULL);
    int n = radiation->count;

    /* Held at the ends. */
    if (n == 1 || !(w > radiation->w[0])) {
        memcpy(A, radiation->A, 36 * sizeof *A);
        memcpy(B, radiation->B, 36 * sizeof *B);
        return;
    }
    if (w >= radiation->w[n - 1]) {
        memcpy(A, radiation->A + 36 * (size_t)(n - 1), 36 * sizeof *A);
        memcpy(B, radiation->B + 36 * (size_t)(n - 1), 36 * sizeof *B);
        return;
    }

    /* Linear between the two frequencies around w. */
    int i = bracket(radiation->w, n, w);
    double f = (w - radiation->w[i]) / (radiation->w[i + 1] - radiation->w[i]);
    const double* a0 = radiation->A + 36 * (size_t)i;
    const double* b0 = radiation->B + 36 * (size_t)i;
    for (int k = 0; k < 36; k++) {
        A[k] = a0[k] + f * (a0[36 + k] - a0[k]);
        B[k] = b0[k] + f * (b0[36 + k] - b0[k]);
    }
}

/* The two headings to blend and the weight of the second, for heading beta [rad]: periodic over
 * 2 pi when the headings go round the circle (the gap from the last back to the first is no
 * wider than the widest step, or the table spans 2 pi), held at the ends otherwise. */
static void heading_weights(const fbExcitation* e, double beta, int* h0, int* h1, double* f) {
    int n = e->heading_count;
    *h0 = 0;
    *h1 = 0;
    *f = 0.0;
    if (n == 1) {
        return;
    }
    const double* b = e->beta;
    double span = b[n - 1] - b[0];
    double widest = 0.0;
    for (int h = 0; h + 1 < n; h++) {
        widest = fmax(widest, b[h + 1] - b[h]);
    }
    double gap = 2.0 * FB_PI - span;
    int periodic = gap <= widest * (1.0 + 1e-9) || gap <= 1e-9;

    if (periodic) {
        /* Fold beta into [b0, b0 + 2 pi); beyond the last heading, blend across the gap. */
        double x = b[0] + fmod(beta - b[0], 2.0 * FB_PI);
        if (x < b[0]) {
            x += 2.0 * FB_PI;
        }
        if (x >= b[n - 1]) {
            *h0 = n - 1;
            *h1 = 0;
            *f = gap > 1e-12 ? (x - b[n - 1]) / gap : 0.0;
            return;
        }
        int i = bracket(b, n, x);
        *h0 = i;
        *h1 = i + 1;
        *f = (x - b[i]) / (b[i + 1] - b[i]);
        return;
    }

    /* Not periodic: held at the ends. */
    if (!(beta > b[0])) {
        return;
    }
    if (beta >= b[n - 1]) {
        *h0 = n - 1;
        *h1 = n - 1;
        return;
    }
    int i = bracket(b, n, beta);
    *h0 = i;
    *h1 = i + 1;
    *f = (beta - b[i]) / (b[i + 1] - b[i]);
}

void fb_excitation_at(const fbExcitation* excitation, double w, double beta, double re[6],
                      double im[6]) {
    assert(excitation != NULL && re != NULL && im != NULL);
    const fbExcitation* e = excitation;
    for (int d = 0; d < 6; d++) {
        re[d] = 0.0;
        im[d] = 0.0;
    }

    /* Zero outside the table's frequencies. */
    int nf = e->freq_count;
    if (nf < 1 || e->heading_count < 1 || !(w >= e->w[0]) || !(w <= e->w[nf - 1])) {
        return;
    }
    int i0 = 0;
    double fw = 0.0;
    if (nf > 1) {
        i0 = bracket(e->w, nf, w);
        fw = (w - e->w[i0]) / (e->w[i0 + 1] - e->w[i0]);
    }
    int i1 = nf > 1 ? i0 + 1 : 0;

    /* Bilinear blend of the four corners (frequency x heading). */
    int h0, h1;
    double fh;
    heading_weights(e, beta, &h0, &h1, &fh);
    int hc = e->heading_count;
    const size_t corner[4] = {((size_t)i0 * hc + h0) * 6, ((size_t)i0 * hc + h1) * 6,
                              ((size_t)i1 * hc + h0) * 6, ((size_t)i1 * hc + h1) * 6};
    const double weight[4] = {(1.0 - fw) * (1.0 - fh), (1.0 - fw) * fh, fw * (1.0 - fh), fw * fh};
    for (int c = 0; c < 4; c++) {
        for (int d = 0; d < 6; d++) {
            re[d] += weight[c] * e->re[corner[c] + d];
            im[d] += weight[c] * e->im[corner[c] + d];
        }
    }
}

/* The map T(r) of small rigid motions, eta_old = T eta_new for a new point at old + r. */
static void rigid_map(const double r[3], double t[36]) {
    memset(t, 0, 36 * sizeof *t);
    for (int k = 0; k < 6; k++) {
        t[6 * k + k] = 1.0;
    }
    /* Upper-right block [r]x. */
    t[6 * 0 + 4] = -r[2];
    t[6 * 0 + 5] = r[1];
    t[6 * 1 + 3] = r[2];
    t[6 * 1 + 5] = -r[0];
    t[6 * 2 + 3] = -r[1];
    t[6 * 2 + 4] = r[0];
}

/* out = T^T m T for the map T(r); out may be m. */
static void congruence(const double m[36], const double r[3], double out[36]) {
    double t[36], mt[36];
    rigid_map(r, t);

    /* m T, then T^T (m T). */
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int k = 0; k < 6; k++) {
                s += m[6 * i + k] * t[6 * k + j];
            }
            mt[6 * i + j] = s;
        }
    }
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int k = 0; k < 6; k++) {
                s += t[6 * k + i] * mt[6 * k + j];
            }
            out[6 * i + j] = s;
        }
    }
}

void fb_matrix_move(const double m[36], const double r[3], double out[36]) {
    assert(m != NULL && r != NULL && out != NULL);
    congruence(m, r, out);
}

void fb_load_move(const double f[6], const double r[3], double out[6]) {
    assert(f != NULL && r != NULL && out != NULL);
    /* M_new = M_old - r x F; the force is unchanged. */
    double F[3] = {f[0], f[1], f[2]};
    double M[3] = {f[3], f[4], f[5]};
    out[0] = F[0];
    out[1] = F[1];
    out[2] = F[2];
    out[3] = M[0] - (r[1] * F[2] - r[2] * F[1]);
    out[4] = M[1] - (r[2] * F[0] - r[0] * F[2]);
    out[5] = M[2] - (r[0] * F[1] - r[1] * F[0]);
}

void fb_stiffness_move(const double c[36], const double r[3], const double f0[3], double out[36]) {
    assert(c != NULL && r != NULL && out != NULL);
    congruence(c, r, out);
    if (f0 == NULL) {
        return;
    }

    /* The static force's moment arm turns with the body: G = -(f0 . r) I + r f0^T. */
    double dot = f0[0] * r[0] + f0[1] * r[1] + f0[2] * r[2];
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            out[6 * (3 + a) + 3 + b] += (a == b ? -dot : 0.0) + r[a] * f0[b];
        }
    }
}

void fb_stiffness_weight(double m, double g, const double cg[3], double out[36]) {
    assert(cg != NULL && out != NULL);
    /* A weight at its own centre has no stiffness; move it to the reference point (r = -cg). */
    double zero[36] = {0.0};
    double r[3] = {-cg[0], -cg[1], -cg[2]};
    double f0[3] = {0.0, 0.0, -m * g};
    fb_stiffness_move(zero, r, f0, out);
}

/* sin(x) / x. */
static double sinc(double x) {
    if (fabs(x) < 1e-4) {
        return 1.0 - x * x / 6.0;
    }
    return sin(x) / x;
}

/* (sin x - x cos x) / x^3, by its series near zero where the difference cancels. */
static double q_func(double x) {
    if (fabs(x) < 0.05) {
        double x2 = x * x;
        return 1.0 / 3.0 - x2 / 30.0 + x2 * x2 / 840.0;
    }
    return (sin(x) - x * cos(x)) / (x * x * x);
}

/* Exact integral of a linear function over [c - h, c + h] (mean value fm, slope s) against
 * cos(u t) (sine = 0) or sin(u t) (sine = 1), returned as the two coefficients P, Q of
 * fm P + s Q: integral (fm + s (u - c)) cos(u t) du = fm 2h cos(ct) sinc(ht) - s 2 sin(ct) h^3 t
 * q(ht), and with sin: fm 2h sin(ct) sinc(ht) + s 2 cos(ct) h^3 t q(ht). */
static void segment_weights(double c, double h, double t, int sine, double* P, double* Q) {
    double ct = c * t;
    double ht = h * t;
    double even = 2.0 * h * sinc(ht);
    double odd = 2.0 * h * h * h * t * q_func(ht);
    if (sine) {
        *P = even * sin(ct);
        *Q = odd * cos(ct);
    } else {
        *P = even * cos(ct);
        *Q = -odd * sin(ct);
    }
}

/* Checks a radiation table for fb_memory_create. */
static fbStatus check_radiation(const fbRadiation* rad, char* msg, size_t msg_size) {
    if (rad->count < 2 || rad->w == NULL || rad->A == NULL || rad->B == NULL) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "radiation memory: the table has %d frequencies (at least 2 needed)",
                       rad->count);
    }
    for (int k = 0; k < rad->count; k++) {
        if (!(rad->w[k] > 0.0) || !isfinite(rad->w[k]) || (k > 0 && !(rad->w[k] > rad->w[k - 1]))) {
            return fb_fail(
                FB_ERR_INVALID, msg, msg_size,
                "radiation memory: frequency %d (%g rad/s) is not positive and above the "
                "previous one",
                k + 1, rad->w[k]);
        }
        for (int j = 0; j < 36; j++) {
            if (!isfinite(rad->A[36 * (size_t)k + j]) || !isfinite(rad->B[36 * (size_t)k + j])) {
                return fb_fail(FB_ERR_INVALID, msg, msg_size,
                               "radiation memory: A or B (%d,%d) at %g rad/s is not finite",
                               j / 6 + 1, j % 6 + 1, rad->w[k]);
            }
        }
    }
    if (rad->has_A_inf) {
        for (int j = 0; j < 36; j++) {
            if (!isfinite(rad->A_inf[j])) {
                return fb_fail(FB_ERR_INVALID, msg, msg_size,
                               "radiation memory: A_inf (%d,%d) is not finite", j / 6 + 1,
                               j % 6 + 1);
            }
        }
    }
    return FB_OK;
}

/* The frequency nodes of the integration of B and the values of the 36 entries there: w = 0
 * (B = 0) and the table, with diagonal negatives set to zero (counted) and the cosine taper
 * over [TAPER_B_START w_max, w_max]. */
typedef struct Nodes {
    int n;        /* nodes */
    double* w;    /* n frequencies [rad/s] */
    double* b;    /* n x 36 values of B */
    int negative; /* diagonal samples set to zero */
    int negative_dof[6];
} Nodes;

/* Builds the nodes. Returns 0 when out of memory. */
static int nodes_build(const fbRadiation* rad, Nodes* nd) {
    int count = rad->count;
    nd->n = 1 + count;
    nd->w = malloc((size_t)nd->n * sizeof *nd->w);
    nd->b = calloc((size_t)nd->n * 36, sizeof *nd->b);
    nd->negative = 0;
    memset(nd->negative_dof, 0, sizeof nd->negative_dof);
    if (nd->w == NULL || nd->b == NULL) {
        return 0;
    }

    /* B(0) = 0: a body radiates no energy at zero frequency. */
    nd->w[0] = 0.0;

    /* The table, with negative diagonal damping set to zero. */
    double w_max = rad->w[count - 1];
    double w_taper = TAPER_B_START * w_max;
    for (int k = 0; k < count; k++) {
        nd->w[1 + k] = rad->w[k];
        double* row = nd->b + 36 * (size_t)(1 + k);
        memcpy(row, rad->B + 36 * (size_t)k, 36 * sizeof *row);
        for (int d = 0; d < 6; d++) {
            if (row[7 * d] < 0.0) {
                row[7 * d] = 0.0;
                nd->negative++;
                nd->negative_dof[d]++;
            }
        }

        /* The cosine taper of the top of the table. */
        if (rad->w[k] > w_taper) {
            double f = 0.5 * (1.0 + cos(FB_PI * (rad->w[k] - w_taper) / (w_max - w_taper)));
            for (int e = 0; e < 36; e++) {
                row[e] *= f;
            }
        }
    }
    return 1;
}

/* K(t) at the sample times from the nodes, for the entries marked active. */
static void memory_integrate(const Nodes* nd, const int active[36], fbMemory* mem) {
    int segments = nd->n - 1;
    for (int k = 0; k < mem->count; k++) {
        double t = k * mem->dt;
        double* K = mem->K + 36 * (size_t)k;
        double sum[36] = {0.0};

        /* Each segment: exact integral of the linear interpolant against cos(w t). */
        for (int s = 0; s < segments; s++) {
            double w0 = nd->w[s];
            double w1 = nd->w[s + 1];
            double P, Q;
            segment_weights(0.5 * (w0 + w1), 0.5 * (w1 - w0), t, 0, &P, &Q);
            const double* b0 = nd->b + 36 * (size_t)s;
            const double* b1 = b0 + 36;
            double inv = 1.0 / (w1 - w0);
            for (int e = 0; e < 36; e++) {
                if (active[e]) {
                    sum[e] += 0.5 * (b0[e] + b1[e]) * P + (b1[e] - b0[e]) * inv * Q;
                }
            }
        }

        /* (2 / pi) and the taper towards t_max. */
        double t_end = (mem->count - 1) * mem->dt;
        double t_taper = TAPER_K_START * t_end;
        double window = 1.0;
        if (t > t_taper) {
            window = 0.5 * (1.0 + cos(FB_PI * (t - t_taper) / (t_end - t_taper)));
        }
        if (k == mem->count - 1) {
            window = 0.0;
        }
        for (int e = 0; e < 36; e++) {
            K[e] = 2.0 / FB_PI * sum[e] * window;
        }
    }
}

/* The Ogilvie estimates of A_inf: the mean over the table's frequencies of
 * A(w) + (1 / w) integral_0^t_max K(t) sin(w t) dt (K linear between samples, integrated
 * exactly), and the spread of the diagonal estimates. */
static void ogilvie(const fbRadiation* rad, const fbMemory* mem, const int active[36],
                    double mean[36], double spread[6], double est_diag[]) {
    double sum[36] = {0.0};
    double sum2[6] = {0.0};
    double h = 0.5 * mem->dt;
    for (int m = 0; m < rad->count; m++) {
        double w = rad->w[m];
        double integral[36] = {0.0};

        /* integral K sin(w t) dt, segment by segment. */
        for (int k = 0; k + 1 < mem->count; k++) {
            double P, Q;
            segment_weights((k + 0.5) * mem->dt, h, w, 1, &P, &Q);
            const double* k0 = mem->K + 36 * (size_t)k;
            const double* k1 = k0 + 36;
            for (int e = 0; e < 36; e++) {
                if (active[e]) {
                    integral[e] += 0.5 * (k0[e] + k1[e]) * P + (k1[e] - k0[e]) / mem->dt * Q;
                }
            }
        }

        /* This frequency's estimate. */
        const double* A = rad->A + 36 * (size_t)m;
        for (int e = 0; e < 36; e++) {
            double est = A[e] + integral[e] / w;
            sum[e] += est;
            if (e % 7 == 0) {
                sum2[e / 7] += est * est;
                est_diag[6 * m + e / 7] = est;
            }
        }
    }

    /* Mean and relative standard deviation. */
    double n = rad->count;
    for (int e = 0; e < 36; e++) {
        mean[e] = sum[e] / n;
    }
    double scale = 0.0;
    for (int d = 0; d < 6; d++) {
        scale = fmax(scale, fabs(mean[7 * d]));
    }
    for (int d = 0; d < 6; d++) {
        double mu = mean[7 * d];
        double var = fmax(0.0, sum2[d] / n - mu * mu);
        spread[d] = fabs(mu) > 1e-9 * scale && scale > 0.0 ? sqrt(var) / fabs(mu) : -1.0;
    }
}

/* The error of A_ii(w) rebuilt from a_inf and K(t): at frequency m the rebuilt value is a_inf -
 * (1/w) int K sin(w t) dt = A_ii(w_m) + a_inf - est_m (est the per-frequency Ogilvie estimate),
 * so the RMS of a_inf - est_m over the RMS of A_ii(w_m); -1 where that is ~0 against the
 * largest diagonal's. */
static void rebuild_error(const fbRadiation* rad, const double a_inf[36], const double* est,
                          double out[6]) {
    double rms_a[6] = {0.0}, rms_d[6] = {0.0}, top = 0.0;
    for (int m = 0; m < rad->count; m++) {
        for (int d = 0; d < 6; d++) {
            double a = rad->A[36 * (size_t)m + 7 * (size_t)d], diff = a_inf[7 * d] - est[6 * m + d];
            rms_a[d] += a * a;
            rms_d[d] += diff * diff;
        }
    }
    for (int d = 0; d < 6; d++) {
        top = fmax(top, sqrt(rms_a[d]));
    }
    for (int d = 0; d < 6; d++) {
        double a = sqrt(rms_a[d]);
        out[d] = a > 1e-9 * top && top > 0.0 ? sqrt(rms_d[d]) / a : -1.0;
    }
}

fbStatus fb_memory_create(const fbRadiation* radiation, double dt, double t_max, fbMemory** out,
                          fbMemoryReport* report, char* msg, size_t msg_size) {
    assert(radiation != NULL && out != NULL);
    *out = NULL;

    /* The table and the sampling. */
    fbStatus status = check_radiation(radiation, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    if (!(dt > 0.0) || !isfinite(dt) || !(t_max >= 2.0 * dt) || !isfinite(t_max)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "radiation memory: step %g s and truncation time %g s (need dt > 0 and "
                       "t_max >= 2 dt)",
                       dt, t_max);
    }
    double samples = floor(t_max / dt * (1.0 + 1e-12)) + 1.0;
    if (samples > MEMORY_MAX_SAMPLES) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "radiation memory: t_max / dt = %g samples, more than %d", samples,
                       MEMORY_MAX_SAMPLES);
    }

    /* The memory and the integration nodes. */
    fbMemory* mem = calloc(1, sizeof *mem);
    Nodes nd = {0, NULL, NULL, 0, {0}};
    if (mem != NULL) {
        mem->count = (int)samples;
        mem->dt = dt;
        mem->K = calloc((size_t)mem->count * 36, sizeof *mem->K);
    }
    if (mem == NULL || mem->K == NULL || !nodes_build(radiation, &nd)) {
        free(nd.w);
        free(nd.b);
        fb_memory_destroy(mem);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "radiation memory: out of memory");
    }

    /* Entries with any nonzero damping. */
    int active[36] = {0};
    for (int s = 0; s < nd.n; s++) {
        for (int e = 0; e < 36; e++) {
            active[e] |= nd.b[36 * (size_t)s + e] != 0.0;
        }
    }

    /* K(t), then A_inf by Ogilvie. */
    memory_integrate(&nd, active, mem);
    double a_ogilvie[36], spread[6];
    double* est = malloc(6 * (size_t)radiation->count * sizeof *est);
    if (est == NULL) {
        free(nd.w);
        free(nd.b);
        fb_memory_destroy(mem);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "radiation memory: out of memory");
    }
    ogilvie(radiation, mem, active, a_ogilvie, spread, est);
    for (size_t k = 0; k < (size_t)mem->count * 36; k++) {
        if (!isfinite(mem->K[k])) {
            free(nd.w);
            free(nd.b);
            free(est);
            fb_memory_destroy(mem);
            return fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                           "radiation memory: K is not finite at t = %g s", (double)(k / 36) * dt);
        }
    }

    /* A_inf: the table's when given, else Ogilvie's. */
    memcpy(mem->A_inf, radiation->has_A_inf ? radiation->A_inf : a_ogilvie, sizeof mem->A_inf);

    /* The report. */
    if (report != NULL) {
        memset(report, 0, sizeof *report);
        report->t_max = (mem->count - 1) * dt;
        report->w_max = radiation->w[radiation->count - 1];
        report->taper_start = TAPER_B_START * report->w_max;
        memcpy(report->ogilvie_a_inf, a_ogilvie, sizeof report->ogilvie_a_inf);
        report->negative_b = nd.negative;
        memcpy(report->negative_b_dof, nd.negative_dof, sizeof report->negative_b_dof);
        report->a_inf_from_table = radiation->has_A_inf != 0;
        memcpy(report->ogilvie_spread, spread, sizeof report->ogilvie_spread);
        rebuild_error(radiation, mem->A_inf, est, report->ogilvie_rebuild);
        report->ogilvie_error = -1.0;
        for (int d = 0; d < 6; d++) {
            report->ogilvie_dof_error[d] = -1.0;
        }
        if (radiation->has_A_inf) {
            double scale = 0.0;
            for (int d = 0; d < 6; d++) {
                scale = fmax(scale, fabs(radiation->A_inf[7 * d]));
            }
            report->ogilvie_error = 0.0;
            for (int d = 0; d < 6; d++) {
                double given = radiation->A_inf[7 * d];
                double diff = fabs(a_ogilvie[7 * d] - given);
                report->ogilvie_error =
                    fmax(report->ogilvie_error, scale > 0.0 ? diff / scale : 0.0);
                if (fabs(given) > 1e-9 * scale && scale > 0.0) {
                    report->ogilvie_dof_error[d] = diff / fabs(given);
                }
            }
        }
    }
    free(nd.w);
    free(nd.b);
    free(est);
    *out = mem;
    return FB_OK;
}

void fb_memory_destroy(fbMemory* memory) {
    if (memory == NULL) {
        return;
    }
    free(memory->K);
    free(memory);
}

void fb_memory_force(const fbMemory* memory, const double* history, int newest, int filled,
                     double out[6]) {
    assert(memory != NULL && history != NULL && out != NULL);
    assert(filled >= 1 && filled <= memory->count && newest >= 0 && newest < memory->count);
    for (int i = 0; i < 6; i++) {
        out[i] = 0.0;
    }
    if (filled < 2) {
        return;
    }

    /* Trapezoid over k = 0 .. filled - 1, walking the ring backwards from the newest row. */
    int row = newest;
    for (int k = 0; k < filled; k++) {
        double c = (k == 0 || k == filled - 1) ? 0.5 : 1.0;
        const double* K = memory->K + 36 * (size_t)k;
        const double* v = history + 6 * (size_t)row;
        for (int i = 0; i < 6; i++) {
            double s = 0.0;
            for (int j = 0; j < 6; j++) {
                s += K[6 * i + j] * v[j];
            }
            out[i] += c * s * memory->dt;
        }
        row = row == 0 ? memory->count - 1 : row - 1;
    }
}
