/* The radiation memory as a state-space model: vector fitting of K_ij(jw) per pair, the
 * passivity check of the fitted body, and the exact discretisation (radiation_ss.h;
 * docs/theory.md, "State-space radiation memory").
 *
 * Vector fitting (Gustavsen and Semlyen 1999, in the real form of Gustavsen 2006): with poles
 * a_m, solve the linear least-squares problem sigma(s) H(s) ~ sum c_m phi_m(s), sigma(s) = 1 +
 * sum c~_m phi_m(s), over the table's s = i w; the zeros of sigma, the eigenvalues of
 * A - b c~^T, are the next poles (unstable ones reflected). A few rounds move the poles to those
 * of H; the residues are then fitted with the poles fixed under the equality K^(0) = 0 (LAPACK
 * dgglse). The basis of a conjugate pair (a, conj a) is phi1 = 1/(s - a) + 1/(s - conj a),
 * phi2 = i/(s - a) - i/(s - conj a), its residue c' + i c'' at a.
 *
 * LAPACK is called through its Fortran interface with the hidden lengths of the character
 * arguments, as in beam.c.
 */
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <pthread.h>
#include <string.h>

#include <freeboard/radiation_ss.h>

#include "internal.h"
#include "lapack.h"
#include "range.h"

/* A pair whose ||K_ij|| is below DROP_RATIO sqrt(||K_ii|| ||K_jj||) is dropped. */
#define DROP_RATIO 1e-3

/* Pole relocation rounds of vector fitting per order. */
#define VF_ROUNDS 30

/* Most poles of a pair (fbStateSpaceDef.max_order's upper bound). */
#define MAX_ORDER FB_STATE_SPACE_MAX_ORDER

/* Log-spaced frequencies of the passivity check (besides the table's). */
#define PASSIVITY_GRID 4000

/* Smallest scaled eigenvalue of the Hermitian part accepted as >= 0 (round-off). */
#define PASSIVITY_TOL 1e-7

fbStateSpaceDef fb_state_space_def_default(void) {
    fbStateSpaceDef d;
    d.tolerance = 0.02;
    d.max_order = 10;
    d.length = 0.0;
    d.threads = 1;
    return d;
}

/* ---- Poles and the partial-fraction basis --------------------------------------------------- */

/* A set of poles: real ones (im 0) and conjugate pairs (im > 0), N = real + 2 pairs. */
typedef struct Poles {
    int modes;
    double re[MAX_ORDER], im[MAX_ORDER];
} Poles;

static int poles_order(const Poles* p) {
    int n = 0;
    for (int m = 0; m < p->modes; ++m) {
        n += p->im[m] > 0.0 ? 2 : 1;
    }
    return n;
}

/* 1 / (i w - a) for a = ar + i ai: (-ar - i (w - ai)) / (ar^2 + (w - ai)^2). */
static void inv_jw(double w, double ar, double ai, double* re, double* im) {
    double x = -ar, y = w - ai, d = x * x + y * y;
    *re = x / d;
    *im = -y / d;
}

/* The basis functions of mode m at s = i w, into (re, im) of one column (real pole) or two
 * (a pair: phi1, phi2). Returns the columns written. */
static int basis(const Poles* p, int m, double w, double* re, double* im) {
    double r1, i1;
    inv_jw(w, p->re[m], p->im[m], &r1, &i1);
    if (!(p->im[m] > 0.0)) {
        re[0] = r1;
        im[0] = i1;
        return 1;
    }
    double r2, i2;
    inv_jw(w, p->re[m], -p->im[m], &r2, &i2);
    re[0] = r1 + r2; /* phi1 = 1/(s - a) + 1/(s - conj a) */
    im[0] = i1 + i2;
    re[1] = -i1 + i2; /* phi2 = i/(s - a) - i/(s - conj a) */
    im[1] = r1 - r2;
    return 2;
}

/* The basis at s = 0 (real): -1/a for a real pole; -2 ar / |a|^2 and -2 ai / |a|^2 for a pair. */
static int basis_zero(const Poles* p, int m, double* out) {
    double ar = p->re[m], ai = p->im[m], d = ar * ar + ai * ai;
    if (!(ai > 0.0)) {
        out[0] = -1.0 / ar;
        return 1;
    }
    out[0] = -2.0 * ar / d;
    out[1] = -2.0 * ai / d;
    return 2;
}

/* Starting poles of order n on [w_lo, w_hi]: n / 2 pairs -b / 100 +- i b, b log-spaced, and for
 * odd n a real pole at -sqrt(w_lo w_hi). */
static void poles_start(int n, double w_lo, double w_hi, Poles* p) {
    int pairs = n / 2;
    p->modes = 0;
    for (int k = 0; k < pairs; ++k) {
        double f = pairs > 1 ? (double)k / (pairs - 1) : 0.5;
        double b = w_lo * pow(w_hi / w_lo, f);
        p->re[p->modes] = -b / 100.0;
        p->im[p->modes] = b;
        p->modes++;
    }
    if (n % 2) {
        p->re[p->modes] = -sqrt(w_lo * w_hi);
        p->im[p->modes] = 0.0;
        p->modes++;
    }
}

/* ---- One pair's fit --------------------------------------------------------------------- */

/* Work arrays of a pair's fit, sized for the table and MAX_ORDER. */
typedef struct Work {
    int nf;
    const double* w;
    double* hr; /* the target, re and im, nf each */
    double* hi;
    double* a;    /* 2 nf x 2 MAX_ORDER, column-major */
    double* b;    /* 2 nf */
    double* tau;  /* 2 MAX_ORDER: the QR's reflectors */
    double* work; /* lwork */
    int lwork;
    double* phr;        /* nf x MAX_ORDER: the basis, re */
    double* phi;        /* ... im */
    const double* grid; /* the passivity check's PASSIVITY_GRID + nf frequencies (shared) */
    int threads;        /* of the passivity check */
} Work;

/* Solves min ||a x - b|| (a: m x n column-major, overwritten; b: m, x in its first n). Columns
 * are scaled to unit norm first. Returns 0 on failure. */
static int least_squares(Work* wk, int m, int n) {
    if (m < n || n < 1) {
        return 0; /* fewer equations than unknowns (a table of few frequencies): no fit; LAPACK's
                     xerbla would end the process on dgels' LDB */
    }
    double scale[2 * MAX_ORDER];
    for (int c = 0; c < n; ++c) {
        double s = 0.0;
        for (int r = 0; r < m; ++r) {
            s += wk->a[(size_t)c * m + r] * wk->a[(size_t)c * m + r];
        }
        scale[c] = s > 0.0 ? 1.0 / sqrt(s) : 1.0;
        for (int r = 0; r < m; ++r) {
            wk->a[(size_t)c * m + r] *= scale[c];
        }
    }
    /* What dgels does for a full-rank m >= n problem without its range scaling (the columns
     * have unit norm): A = QR, then R x = Q^T b. Its two dlange passes over A and b (a function
     * call per element) were a fifth of the fit's time. */
    int one = 1, info = 0;
    dgeqrf_(&m, &n, wk->a, &m, wk->tau, wk->work, &wk->lwork, &info);
    if (info == 0) {
        dormqr_("L", "T", &m, &one, &n, wk->a, &m, wk->tau, wk->b, &m, wk->work, &wk->lwork, &info,
                1, 1);
    }
    if (info == 0) {
        dtrtrs_("U", "N", "N", &n, &one, wk->a, &m, wk->b, &m, &info, 1, 1, 1);
    }
    for (int c = 0; c < n; ++c) {
        wk->b[c] *= scale[c];
    }
    return info == 0;
}

/* Fills the basis of the poles at the table's frequencies; returns the order N. */
static int fill_basis(Work* wk, const Poles* p) {
    int n = poles_order(p);
    for (int k = 0; k < wk->nf; ++k) {
        int col = 0;
        for (int m = 0; m < p->modes; ++m) {
            col += basis(p, m, wk->w[k], wk->phr + (size_t)k * MAX_ORDER + col,
                         wk->phi + (size_t)k * MAX_ORDER + col);
        }
    }
    return n;
}

/* One relocation of the poles (vector fitting's sigma step). Returns 0 on failure. */
static int relocate(Work* wk, Poles* p) {
    int n = fill_basis(wk, p), nf = wk->nf, m = 2 * nf, cols = 2 * n;
    /* Rows k (re) and nf + k (im): sum c phi - H sum c~ phi = H. */
    for (int k = 0; k < nf; ++k) {
        const double* pr = wk->phr + (size_t)k * MAX_ORDER;
        const double* pi = wk->phi + (size_t)k * MAX_ORDER;
        double hr = wk->hr[k], hi = wk->hi[k];
        for (int c = 0; c < n; ++c) {
            wk->a[(size_t)c * m + k] = pr[c];
            wk->a[(size_t)c * m + nf + k] = pi[c];
            wk->a[(size_t)(n + c) * m + k] = -(hr * pr[c] - hi * pi[c]);
            wk->a[(size_t)(n + c) * m + nf + k] = -(hr * pi[c] + hi * pr[c]);
        }
        wk->b[k] = hr;
        wk->b[nf + k] = hi;
    }
    if (!least_squares(wk, m, cols)) {
        return 0;
    }
    const double* ct = wk->b + n; /* c~ */

    /* The zeros of sigma: eig(A - b c~^T) with A block-diagonal. */
    double H[MAX_ORDER * MAX_ORDER], wr[MAX_ORDER], wi[MAX_ORDER];
    memset(H, 0, sizeof H);
    int r = 0;
    for (int q = 0; q < p->modes; ++q) {
        if (p->im[q] > 0.0) {
            H[r + n * r] = p->re[q];
            H[r + n * (r + 1)] = p->im[q];
            H[r + 1 + n * r] = -p->im[q];
            H[r + 1 + n * (r + 1)] = p->re[q];
            for (int c = 0; c < n; ++c) {
                H[r + n * c] -= 2.0 * ct[c];
            }
            r += 2;
        } else {
            H[r + n * r] = p->re[q];
            for (int c = 0; c < n; ++c) {
                H[r + n * c] -= ct[c];
            }
            r += 1;
        }
    }
    int info = 0, one = 1;
    dgeev_("N", "N", &n, H, &n, wr, wi, NULL, &one, NULL, &one, wk->work, &wk->lwork, &info, 1, 1);
    if (info != 0) {
        return 0;
    }

    /* The new poles, reflected into Re < 0; conjugates once (im > 0). */
    Poles q = {0};
    for (int e = 0; e < n; ++e) {
        if (wi[e] < 0.0) {
            continue;
        }
        double re = -fabs(wr[e]);
        if (re == 0.0) {
            re = -1e-6 * (fabs(wi[e]) > 0.0 ? fabs(wi[e]) : 1.0);
        }
        q.re[q.modes] = re;
        q.im[q.modes] = wi[e];
        q.modes++;
    }
    if (poles_order(&q) != n) {
        return 0;
    }
    *p = q;
    return 1;
}

/* The residues with the poles fixed, under K^(0) = 0; into res (N reals: per mode c or c', c'').
 * Returns 0 on failure. */
static int residues(Work* wk, const Poles* p, double* res) {
    int n = fill_basis(wk, p), nf = wk->nf, m = 2 * nf, one = 1, info = 0;
    for (int k = 0; k < nf; ++k) {
        for (int c = 0; c < n; ++c) {
            wk->a[(size_t)c * m + k] = wk->phr[(size_t)k * MAX_ORDER + c];
            wk->a[(size_t)c * m + nf + k] = wk->phi[(size_t)k * MAX_ORDER + c];
        }
        wk->b[k] = wk->hr[k];
        wk->b[nf + k] = wk->hi[k];
    }
    /* The constraint row g^T x = 0, g the basis at s = 0, scaled like the columns. */
    double g[MAX_ORDER], d = 0.0, x[MAX_ORDER], scale[MAX_ORDER];
    int col = 0;
    for (int q = 0; q < p->modes; ++q) {
        col += basis_zero(p, q, g + col);
    }
    for (int c = 0; c < n; ++c) {
        double s = 0.0;
        for (int r = 0; r < m; ++r) {
            s += wk->a[(size_t)c * m + r] * wk->a[(size_t)c * m + r];
        }
        scale[c] = s > 0.0 ? 1.0 / sqrt(s) : 1.0;
        for (int r = 0; r < m; ++r) {
            wk->a[(size_t)c * m + r] *= scale[c];
        }
        g[c] *= scale[c];
    }
    dgglse_(&m, &n, &one, wk->a, &m, g, &one, wk->b, &d, x, wk->work, &wk->lwork, &info);
    if (info != 0) {
        return 0;
    }
    for (int c = 0; c < n; ++c) {
        res[c] = x[c] * scale[c];
    }
    return 1;
}

/* ||K^ - H||_2 over the table for poles p and residues res (per mode c, or c' and c''). */
static double misfit(const Work* wk, const Poles* p, const double* res) {
    double sum = 0.0;
    for (int k = 0; k < wk->nf; ++k) {
        double fr = 0.0, fi = 0.0, br[2], bi[2];
        int col = 0;
        for (int q = 0; q < p->modes; ++q) {
            int nc = basis(p, q, wk->w[k], br, bi);
            for (int c = 0; c < nc; ++c) {
                fr += res[col + c] * br[c];
                fi += res[col + c] * bi[c];
            }
            col += nc;
        }
        double dr = fr - wk->hr[k], di = fi - wk->hi[k];
        sum += dr * dr + di * di;
    }
    return sqrt(sum);
}

/* Fits order n; into p and res; returns the misfit (INFINITY on failure). */
static double fit_order(Work* wk, int n, Poles* p, double* res) {
    poles_start(n, wk->w[0], wk->w[wk->nf - 1], p);
    for (int round = 0; round < VF_ROUNDS; ++round) {
        if (!relocate(wk, p)) {
            return INFINITY;
        }
    }
    if (!residues(wk, p, res)) {
        return INFINITY;
    }
    double e = misfit(wk, p, res);
    return isfinite(e) ? e : INFINITY;
}

/* Stores poles p and residues res (real parameters) into a pair as modes (re, im). */
static int pair_store(fbRadiationPair* pair, const Poles* p, const double* res) {
    free(pair->pole);
    free(pair->residue);
    pair->pole = malloc(2 * (size_t)p->modes * sizeof *pair->pole);
    pair->residue = malloc(2 * (size_t)p->modes * sizeof *pair->residue);
    if (!pair->pole || !pair->residue) {
        return 0;
    }
    int col = 0;
    for (int m = 0; m < p->modes; ++m) {
        pair->pole[2 * m] = p->re[m];
        pair->pole[2 * m + 1] = p->im[m];
        pair->residue[2 * m] = res[col];
        pair->residue[2 * m + 1] = p->im[m] > 0.0 ? res[col + 1] : 0.0;
        col += p->im[m] > 0.0 ? 2 : 1;
    }
    pair->mode_count = p->modes;
    pair->order = poles_order(p);
    pair->damping = 0;
    return 1;
}

/* ---- Evaluation ------------------------------------------------------------------------- */

void fb_radiation_pair_eval(const fbRadiationPair* pair, double w, double* re, double* im) {
    double fr = 0.0, fi = 0.0;
    for (int m = 0; m < pair->mode_count; ++m) {
        double pr = pair->pole[2 * m], pi = pair->pole[2 * m + 1];
        double rr = pair->residue[2 * m], ri = pair->residue[2 * m + 1];
        double ar, ai;
        inv_jw(w, pr, pi, &ar, &ai);
        fr += rr * ar - ri * ai;
        fi += rr * ai + ri * ar;
        if (pi > 0.0) {
            inv_jw(w, pr, -pi, &ar, &ai);
            fr += rr * ar + ri * ai;
            fi += rr * ai - ri * ar;
        }
    }
    *re = fr;
    *im = fi;
}

double fb_radiation_pair_kernel(const fbRadiationPair* pair, double t) {
    double k = 0.0;
    for (int m = 0; m < pair->mode_count; ++m) {
        double pr = pair->pole[2 * m], pi = pair->pole[2 * m + 1];
        double rr = pair->residue[2 * m], ri = pair->residue[2 * m + 1];
        double e = exp(pr * t);
        if (pi > 0.0) {
            k += 2.0 * e * (rr * cos(pi * t) - ri * sin(pi * t));
        } else {
            k += e * rr;
        }
    }
    return k;
}

/* ---- The fits of a body ----------------------------------------------------------------- */

/* The target K_ij(jw) of pair (i, j) at the table's frequencies, and its 2-norm. */
static double target(const fbRadiation* rad, const double A_inf[36], int i, int j, double* hr,
                     double* hi) {
    double sum = 0.0;
    for (int k = 0; k < rad->count; ++k) {
        size_t at = 36 * (size_t)k + 6 * (size_t)i + (size_t)j;
        hr[k] = rad->B[at];
        hi[k] = rad->w[k] * (rad->A[at] - A_inf[6 * i + j]);
        sum += hr[k] * hr[k] + hi[k] * hi[k];
    }
    return sqrt(sum);
}

/* The smallest Re K^(jw) / max Re K^(jw) over w_lo..w_hi (log-spaced) of poles p, residues
 * res: below zero where a diagonal fit is not passive on its own. */
static double diagonal_min(const Poles* p, const double* res, double w_lo, double w_hi) {
    double lo = INFINITY, hi = 0.0;
    for (int k = 0; k < 400; ++k) {
        double w = w_lo * pow(w_hi / w_lo, k / 399.0), fr = 0.0, br[2], bi[2];
        int col = 0;
        for (int q = 0; q < p->modes; ++q) {
            int nc = basis(p, q, w, br, bi);
            for (int c = 0; c < nc; ++c) {
                fr += res[col + c] * br[c];
            }
            col += nc;
        }
        lo = fmin(lo, fr);
        hi = fmax(hi, fr);
    }
    return hi > 0.0 ? lo / hi : -INFINITY;
}

/* The order of a pair aims at AIM_FRACTION of the tolerance: the lowest order whose error is
 * within the tolerance can still be off by a percent of a resonant response (pontoon53's heave
 * RAO at 6 s: 1.2 % at order 4 with e = 0.009 < 0.02), and the passivity damping adds to the
 * error; a quarter brings the checks of issue 17 within theirs (docs/theory.md). */
#define AIM_FRACTION 0.25

/* Whether order n's fit (poles p, residues res, error e) is acceptable at tolerance tol: within
 * it and, for a diagonal pair, with Re K^ >= 0 on the check's range. */
static int fit_ok(const Work* wk, const fbRadiationPair* pair, const Poles* p, const double* res,
                  double e, double tol) {
    double w_lo = wk->w[0] / 10.0, w_hi = 10.0 * wk->w[wk->nf - 1];
    return e <= tol && (pair->i != pair->j || diagonal_min(p, res, w_lo, w_hi) >= -PASSIVITY_TOL);
}

/* A candidate fit of a pair: its poles, residues and error (INFINITY: none yet). */
typedef struct Candidate {
    Poles p;
    double res[MAX_ORDER];
    double e;
} Candidate;

static void candidate_keep(Candidate* c, const Poles* p, const double* res, double e) {
    c->p = *p;
    memcpy(c->res, res, sizeof c->res);
    c->e = e;
}

/* Fits one pair (its target in wk), taking the first of: the lowest order within AIM_FRACTION
 * of the tolerance that is passive on its own (Re K^ >= 0 on the check's range, for a diagonal
 * pair), the lowest within that aim (the block's passivity damping decides), the lowest within
 * the tolerance passive on its own, the lowest within the tolerance, the best. */
static fbStatus fit_pair(Work* wk, const fbStateSpaceDef* def, double scale,
                         fbRadiationPair* pair) {
    enum { AIM_PASSIVE, AIM, TOL_PASSIVE, TOL, BEST, KINDS };
    Candidate c[KINDS];
    for (int k = 0; k < KINDS; ++k) {
        c[k].e = INFINITY;
    }
    Poles p;
    double res[MAX_ORDER];
    double aim = AIM_FRACTION * def->tolerance;
    for (int n = 2; n <= def->max_order && !isfinite(c[AIM_PASSIVE].e); ++n) {
        double e = fit_order(wk, n, &p, res) / scale;
        if (e < c[BEST].e) {
            candidate_keep(c + BEST, &p, res, e);
        }
        const int within[KINDS] = {
            [AIM_PASSIVE] = fit_ok(wk, pair, &p, res, e, aim),
            [AIM] = e <= aim,
            [TOL_PASSIVE] = fit_ok(wk, pair, &p, res, e, def->tolerance),
            [TOL] = e <= def->tolerance,
        };
        for (int k = 0; k < BEST; ++k) {
            if (within[k] && !isfinite(c[k].e)) {
                candidate_keep(c + k, &p, res, e);
            }
        }
    }
    int pick = 0;
    while (pick < BEST && !isfinite(c[pick].e)) {
        pick++;
    }
    Poles best_p = c[pick].p;
    double best_res[MAX_ORDER], best = c[pick].e;
    memcpy(best_res, c[pick].res, sizeof best_res);
    if (!isfinite(best)) {
        pair->kind = FB_SS_CONVOLUTION;
        pair->error = -1.0;
        snprintf(pair->reason, sizeof pair->reason, "the fit failed (LAPACK) at every order");
        return FB_OK;
    }
    if (!pair_store(pair, &best_p, best_res)) {
        return FB_ERR_NOMEM;
    }
    pair->error = best;
    if (best <= def->tolerance) {
        pair->kind = FB_SS_FITTED;
    } else {
        pair->kind = FB_SS_CONVOLUTION;
        snprintf(pair->reason, sizeof pair->reason,
                 "error %.3g above the tolerance %g at every order up to %d (best at order %d)",
                 best, def->tolerance, def->max_order, pair->order);
    }
    return FB_OK;
}

/* The smallest eigenvalue of the scaled Hermitian part of the fitted pairs in `mask` (NULL:
 * all) at w, over the dofs they touch (the others' rows are zero): the n x n complex
 * H = X + i Y is positive semi-definite iff the real 2n x 2n [[X, -Y], [Y, X]] is. Zero when no
 * pair is included. */
static double hermitian_min(const fbRadiationFit* fit, const int* mask, const double s[6], double w,
                            double* work, int lwork) {
    double Hr[36] = {0}, Hi[36] = {0}, a[144], ev[12];
    int used[6] = {0};
    for (int p = 0; p < fit->pair_count; ++p) {
        const fbRadiationPair* pr = fit->pairs + p;
        if (pr->kind == FB_SS_FITTED && (!mask || mask[p])) {
            fb_radiation_pair_eval(pr, w, Hr + 6 * pr->i + pr->j, Hi + 6 * pr->i + pr->j);
            used[pr->i] = used[pr->j] = 1;
        }
    }
    int idx[6], n = 0;
    for (int i = 0; i < 6; ++i) {
        if (used[i]) {
            idx[n++] = i;
        }
    }
    if (n == 0) {
        return 0.0;
    }
    int m = 2 * n, info = 0;
    for (int p = 0; p < n; ++p) {
        for (int q = 0; q < n; ++q) {
            int i = idx[p], j = idx[q];
            double x = 0.5 * (Hr[6 * i + j] + Hr[6 * j + i]) * s[i] * s[j];
            double y = 0.5 * (Hi[6 * i + j] - Hi[6 * j + i]) * s[i] * s[j];
            a[p + m * q] = x;
            a[p + n + m * (q + n)] = x;
            a[p + n + m * q] = y;
            a[p + m * (q + n)] = -y;
        }
    }
    dsyev_("N", "L", &m, a, &m, ev, work, &lwork, &info, 1, 1);
    return info == 0 ? ev[0] : -INFINITY;
}

/* The check's grid: PASSIVITY_GRID log-spaced frequencies from a tenth of the table's first to
 * ten times its last, then the table's; into grid (PASSIVITY_GRID + rad->count values). */
static void grid_make(const fbRadiation* rad, double* grid) {
    double w_lo = rad->w[0] / 10.0, w_hi = 10.0 * rad->w[rad->count - 1];
    for (int k = 0; k < PASSIVITY_GRID + rad->count; ++k) {
        grid[k] = k < PASSIVITY_GRID ? w_lo * pow(w_hi / w_lo, (double)k / (PASSIVITY_GRID - 1))
                                     : rad->w[k - PASSIVITY_GRID];
    }
}

/* The scale of the check: 1 / sqrt(max Re K^_ii) over the grid (1 where no diagonal is fitted). */
static void passivity_scale(const fbRadiationFit* fit, const Work* wk, double s[6]) {
    for (int i = 0; i < 6; ++i) {
        s[i] = 1.0;
        for (int p = 0; p < fit->pair_count; ++p) {
            const fbRadiationPair* pr = fit->pairs + p;
            if (pr->kind != FB_SS_FITTED || pr->i != i || pr->j != i) {
                continue;
            }
            double peak = 0.0;
            for (int k = 0; k < PASSIVITY_GRID; ++k) {
                double re, im;
                fb_radiation_pair_eval(pr, wk->grid[k], &re, &im);
                peak = fmax(peak, re);
            }
            s[i] = peak > 0.0 ? 1.0 / sqrt(peak) : 1.0;
        }
    }
}

/* Most threads of the fits and of the passivity check. */
#define MAX_THREADS 8

/* fbStateSpaceDef.threads within 1 .. MAX_THREADS. */
static int thread_count(int asked) {
    return asked < 1 ? 1 : asked > MAX_THREADS ? MAX_THREADS : asked;
}

/* Runs fn on the n jobs at `jobs` (`size` bytes each): job 0 in the caller's thread, the others
 * in threads of their own; a job whose thread cannot start runs in the caller's after. Each
 * job has its own part and work arrays, so the order of the parts does not matter. */
static void run_parts(void* jobs, size_t size, int n, void* (*fn)(void*)) {
    pthread_t id[MAX_THREADS];
    int started[MAX_THREADS] = {0};
    char* job = jobs;
    for (int t = 1; t < n; ++t) {
        started[t] = pthread_create(id + t, NULL, fn, job + (size_t)t * size) == 0;
    }
    fn(job);
    for (int t = 1; t < n; ++t) {
        if (started[t]) {
            pthread_join(id[t], NULL);
        } else {
            fn(job + (size_t)t * size);
        }
    }
}

/* A part of the passivity check: grid points k0, k0 + step, ... of its grid. */
typedef struct GridJob {
    const fbRadiationFit* fit;
    const int* mask;
    const double* s;
    const double* grid;
    int k0, step, count, lwork;
    double* work;
    double lo; /* the smallest eigenvalue in the part */
    int lo_k;  /* its first grid point, -1 when none */
} GridJob;

static void* grid_part(void* user) {
    GridJob* g = user;
    g->lo = INFINITY;
    g->lo_k = -1;
    for (int k = g->k0; k < g->count; k += g->step) {
        double e = hermitian_min(g->fit, g->mask, g->s, g->grid[k], g->work, g->lwork);
        if (e < g->lo) {
            g->lo = e;
            g->lo_k = k;
        }
    }
    return NULL;
}

/* The smallest eigenvalue of the fitted pairs in `mask` (NULL: all) together over the grid,
 * and where (its first grid point): in wk->threads threads, each taking every threads-th grid
 * point, so that the result is the same for any number. */
static double passivity(const fbRadiationFit* fit, const int* mask, const Work* wk,
                        const double s[6], double* where) {
    int count = PASSIVITY_GRID + wk->nf;
    GridJob job[MAX_THREADS];
    double* work[MAX_THREADS] = {wk->work};
    int threads = 1; /* as many as have work arrays (the result is the same for any number) */
    while (threads < thread_count(wk->threads) &&
           (work[threads] = malloc((size_t)wk->lwork * sizeof(double))) != NULL) {
        ++threads;
    }
    for (int t = 0; t < threads; ++t) {
        job[t] = (GridJob){fit, mask, s, wk->grid, t, threads, count, wk->lwork, work[t], 0.0, -1};
    }
    run_parts(job, sizeof job[0], threads, grid_part);
    double lo = INFINITY;
    int lo_k = -1;
    for (int t = 0; t < threads; ++t) {
        if (job[t].lo_k >= 0 && (job[t].lo < lo || (job[t].lo == lo && job[t].lo_k < lo_k))) {
            lo = job[t].lo;
            lo_k = job[t].lo_k;
        }
        if (t > 0) {
            free(work[t]);
        }
    }
    *where = lo_k >= 0 ? wk->grid[lo_k] : 0.0;
    return lo;
}

/* The fit's own A_inf per fitted pair: a = sum w^2 (A - Im K^ / w) / sum w^2. */
static void own_a_inf(fbRadiationFit* fit, const fbRadiation* rad) {
    memcpy(fit->A_inf_fit, fit->A_inf, sizeof fit->A_inf_fit);
    for (int p = 0; p < fit->pair_count; ++p) {
        const fbRadiationPair* pr = fit->pairs + p;
        if (pr->kind != FB_SS_FITTED) {
            continue;
        }
        double num = 0.0, den = 0.0;
        for (int k = 0; k < rad->count; ++k) {
            double w = rad->w[k], re, im;
            fb_radiation_pair_eval(pr, w, &re, &im);
            num += w * w * (rad->A[36 * (size_t)k + 6 * (size_t)pr->i + (size_t)pr->j] - im / w);
            den += w * w;
        }
        fit->A_inf_fit[6 * pr->i + pr->j] = num / den;
    }
}

/* Checks the table and the definition. */
static fbStatus fit_check(const fbRadiation* rad, const fbStateSpaceDef* def, char* msg,
                          size_t msg_size) {
    if (fb_range_check("tolerance", def->tolerance, (fbRange)FB_RANGE_STATE_SPACE_TOLERANCE, NULL,
                       msg, msg_size) != FB_OK ||
        fb_range_check("max_order", def->max_order, (fbRange)FB_RANGE_STATE_SPACE_MAX_ORDER, NULL,
                       msg, msg_size) != FB_OK) {
        return FB_ERR_INVALID;
    }
    if (rad->count < 4) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "the radiation table has %d frequencies; a state-space fit needs 4",
                       rad->count);
    }
    for (int k = 0; k < rad->count; ++k) {
        if (!(rad->w[k] > 0.0 && (k == 0 || rad->w[k] > rad->w[k - 1]))) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "the radiation table's frequencies must be positive and increasing");
        }
    }
    return FB_OK;
}

/* The pairs with a kernel: free dofs, table entries not all zero; their targets' norms. */
static fbStatus fit_pairs(fbRadiationFit* fit, const fbRadiation* rad, const int* dofs, double* hr,
                          double* hi, double norm[36]) {
    fit->pairs = calloc(36, sizeof *fit->pairs);
    if (!fit->pairs) {
        return FB_ERR_NOMEM;
    }
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            norm[6 * i + j] = 0.0;
            if (dofs && (!dofs[i] || !dofs[j])) {
                continue;
            }
            norm[6 * i + j] = target(rad, fit->A_inf, i, j, hr, hi);
            if (norm[6 * i + j] > 0.0) {
                fbRadiationPair* pr = fit->pairs + fit->pair_count++;
                pr->i = i;
                pr->j = j;
                pr->norm = norm[6 * i + j];
            }
        }
    }
    return FB_OK;
}

/* Tightenings of a block's tolerance (by 4 each) when damping alone does not make it passive. */
#define TIGHTEN_ROUNDS 3

/* Rounds of added damping at most when a block is not passive. */
#define DAMPING_ROUNDS 8

/* The added damping's poles at w_v / DAMPING_SPAN and w_v DAMPING_SPAN. */
#define DAMPING_SPAN 1.25

static double pair_misfit(const fbRadiationPair* pr, const struct Work* wk);

/* The rotation power r of a dof: 0 for a translation, 1 for a rotation. */
static int rotation(int i) {
    return i >= 3 ? 1 : 0;
}

/* Drops a pair (with the reason) when it is small: an off-diagonal one against its diagonals,
 * a diagonal one against the largest diagonal by the reference length, or one whose diagonal
 * was dropped. Returns 1 when dropped. */
static int drop_pair(const fbRadiationFit* fit, const fbStateSpaceDef* def, const double* norm,
                     fbRadiationPair* pr) {
    int i = pr->i, j = pr->j;
    double top = 0.0, L = def->length;
    for (int k = 0; k < 6; ++k) {
        if (L > 0.0) {
            top = fmax(top, norm[7 * k] / pow(L, 2 * rotation(k)));
        }
    }
    int small_i = L > 0.0 && norm[7 * i] / pow(L, 2 * rotation(i)) < DROP_RATIO * top;
    int small_j = L > 0.0 && norm[7 * j] / pow(L, 2 * rotation(j)) < DROP_RATIO * top;
    (void)fit;
    if (small_i || small_j) {
        snprintf(pr->reason, sizeof pr->reason,
                 "||K_%d%d|| / L^%d is below %g of the largest diagonal's (L = %g m)",
                 small_i ? i + 1 : j + 1, small_i ? i + 1 : j + 1, 2 * rotation(small_i ? i : j),
                 DROP_RATIO, L);
    } else if (i != j && pr->norm < DROP_RATIO * sqrt(norm[7 * i] * norm[7 * j])) {
        snprintf(pr->reason, sizeof pr->reason,
                 "||K_%d%d|| is %.3g of sqrt(||K_%d%d|| ||K_%d%d||), below %g", i + 1, j + 1,
                 pr->norm / sqrt(norm[7 * i] * norm[7 * j]), i + 1, i + 1, j + 1, j + 1,
                 DROP_RATIO);
    } else {
        return 0;
    }
    pr->kind = FB_SS_DROPPED;
    pr->error = -1.0;
    pr->order = 0;
    return 1;
}

/* Every fitted pair in the row or column of dof i falls back, with the reason. */
static void fall_back_dof(fbRadiationFit* fit, int i, const char* why) {
    for (int q = 0; q < fit->pair_count; ++q) {
        fbRadiationPair* o = fit->pairs + q;
        if (o->kind == FB_SS_FITTED && (o->i == i || o->j == i)) {
            o->kind = FB_SS_CONVOLUTION;
            snprintf(o->reason, sizeof o->reason, "%s (%d, %d)", why, i + 1, i + 1);
        }
    }
}

/* The blocks of coupled fitted pairs (connected through shared dofs): block[p] per pair (-1
 * when not fitted); returns the number of blocks. */
static int fit_blocks(const fbRadiationFit* fit, int* block) {
    int dof_block[6], blocks = 0;
    for (int i = 0; i < 6; ++i) {
        dof_block[i] = i;
    }
    /* Union of the two dofs of every fitted pair (labels propagated to a fixed point). */
    for (int changed = 1; changed;) {
        changed = 0;
        for (int p = 0; p < fit->pair_count; ++p) {
            const fbRadiationPair* pr = fit->pairs + p;
            int a = dof_block[pr->i], b = dof_block[pr->j];
            if (pr->kind == FB_SS_FITTED && a != b) {
                int lo = a < b ? a : b;
                for (int i = 0; i < 6; ++i) {
                    if (dof_block[i] == a || dof_block[i] == b) {
                        dof_block[i] = lo;
                    }
                }
                changed = 1;
            }
        }
    }
    int label[6];
    for (int i = 0; i < 6; ++i) {
        label[i] = -1;
    }
    for (int p = 0; p < fit->pair_count; ++p) {
        block[p] = -1;
        if (fit->pairs[p].kind != FB_SS_FITTED) {
            continue;
        }
        int root = dof_block[fit->pairs[p].i];
        if (label[root] < 0) {
            label[root] = blocks++;
        }
        block[p] = label[root];
    }
    return blocks;
}

/* Adds eps s / ((s + b1)(s + b2)) to a diagonal pair's fit: two real poles, K^(0) = 0 kept,
 * its real part eps w^2 (b1 + b2) / ((b1^2 + w^2)(b2^2 + w^2)) >= 0 at every w (a damping
 * that is passive on its own, largest near sqrt(b1 b2)). Returns 0 when out of memory. */
static int add_damping(fbRadiationPair* pr, double eps, double b1, double b2) {
    int n = pr->mode_count + 2;
    double* pole = realloc(pr->pole, 2 * (size_t)n * sizeof *pole);
    if (pole) {
        pr->pole = pole;
    }
    double* res = pole ? realloc(pr->residue, 2 * (size_t)n * sizeof *res) : NULL;
    if (!res) {
        return 0;
    }
    pr->residue = res;
    double r[2] = {-eps * b1 / (b2 - b1), eps * b2 / (b2 - b1)}, p[2] = {-b1, -b2};
    for (int k = 0; k < 2; ++k) {
        int m = pr->mode_count++;
        pr->pole[2 * m] = p[k];
        pr->pole[2 * m + 1] = 0.0;
        pr->residue[2 * m] = r[k];
        pr->residue[2 * m + 1] = 0.0;
    }
    pr->order += 2;
    pr->damping += 2;
    return 1;
}

/* Damps the fitted pairs in `mask`: while the smallest eigenvalue lambda of its scaled Hermitian
 * part is below zero (at w_v), every diagonal pair i of the block takes add_damping with b1 = w_v /
 * 2, b2 = 2 w_v and eps giving 1.05 |lambda| / s_i^2 at w_v, which lifts every eigenvalue there by
 * at least 1.05 |lambda| (Weyl); at most DAMPING_ROUNDS times. The errors are then computed
 * again; `why` is left empty when the block is passive and within the tolerance, else says why
 * not. */
static fbStatus block_damp(fbRadiationFit* fit, const fbRadiation* rad, const double A_inf[36],
                           const fbStateSpaceDef* def, const double* norm, const int* mask,
                           Work* wk, char* why, size_t why_size) {
    double lo = -INFINITY, where = 0.0, s[6];
    for (int round = 0; round <= DAMPING_ROUNDS; ++round) {
        passivity_scale(fit, wk, s);
        lo = passivity(fit, mask, wk, s, &where);
        if (lo >= -PASSIVITY_TOL || round == DAMPING_ROUNDS) {
            break;
        }
        double b1 = where / DAMPING_SPAN, b2 = where * DAMPING_SPAN, w2 = where * where;
        double unit = w2 * (b1 + b2) / ((b1 * b1 + w2) * (b2 * b2 + w2));
        for (int p = 0; p < fit->pair_count; ++p) {
            fbRadiationPair* pr = fit->pairs + p;
            if (mask[p] && pr->i == pr->j &&
                !add_damping(pr, 1.05 * -lo / (s[pr->i] * s[pr->i]) / unit, b1, b2)) {
                return FB_ERR_NOMEM;
            }
        }
    }
    why[0] = '\0';
    if (lo < -PASSIVITY_TOL) {
        snprintf(why, why_size,
                 "its block is not passive: the Hermitian part's smallest eigenvalue is %.3g at "
                 "%.4g rad/s",
                 lo, where);
    }
    for (int p = 0; p < fit->pair_count; ++p) {
        fbRadiationPair* pr = fit->pairs + p;
        if (!mask[p]) {
            continue;
        }
        target(rad, A_inf, pr->i, pr->j, wk->hr, wk->hi);
        pr->error = pair_misfit(pr, wk) / fmax(norm[7 * pr->i], norm[7 * pr->j]);
        if (!why[0] && pr->error > def->tolerance) {
            snprintf(why, why_size,
                     "the damping added for passivity raised the error of (%d, %d) to %.3g, "
                     "above %g",
                     pr->i + 1, pr->j + 1, pr->error, def->tolerance);
        }
    }
    return FB_OK;
}

/* The largest error of the pairs in `mask`. */
static double block_error(const fbRadiationFit* fit, const int* mask) {
    double e = 0.0;
    for (int p = 0; p < fit->pair_count; ++p) {
        if (mask[p]) {
            e = fmax(e, fit->pairs[p].error);
        }
    }
    return e;
}

/* The pairs in `mask` of `fit` replaced by those of `kept` (a copy of the same fit; the two
 * swap their poles and residues). */
static void block_restore(fbRadiationFit* fit, fbRadiationFit* kept, const int* mask) {
    for (int p = 0; p < fit->pair_count; ++p) {
        if (mask[p]) {
            fbRadiationPair t = fit->pairs[p];
            fit->pairs[p] = kept->pairs[p];
            kept->pairs[p] = t;
        }
    }
}

/* Makes block b passive by block_damp; when that fails, its pairs are fitted again to a
 * tolerance four times tighter and damped again (TIGHTEN_ROUNDS at most, up to max_order),
 * as it is when the damping left it within the tolerance but not within AIM_FRACTION of it (the
 * passive result within the tolerance is kept for when no tighter one is passive within the
 * aim); a block that still fails falls back to the convolution with the reason. */
static fbStatus block_passive(fbRadiationFit* fit, const fbRadiation* rad, const double A_inf[36],
                              const fbStateSpaceDef* def, const double* norm, const int* block,
                              int b, Work* wk) {
    int mask[36];
    for (int p = 0; p < fit->pair_count; ++p) {
        mask[p] = block[p] == b;
    }
    char why[160] = "";
    fbStateSpaceDef tight = *def;
    fbRadiationFit* kept = NULL; /* a passive block within the tolerance, not the aim */
    for (int round = 0; round <= TIGHTEN_ROUNDS; ++round) {
        if (round > 0) {
            tight.tolerance *= 0.25;
            for (int p = 0; p < fit->pair_count; ++p) {
                fbRadiationPair* pr = fit->pairs + p;
                if (mask[p]) {
                    target(rad, A_inf, pr->i, pr->j, wk->hr, wk->hi);
                    fbStatus st = fit_pair(wk, &tight, fmax(norm[7 * pr->i], norm[7 * pr->j]), pr);
                    if (st != FB_OK) {
                        fb_radiation_fit_destroy(kept);
                        return st;
                    }
                    pr->kind = FB_SS_FITTED;
                    pr->reason[0] = '\0';
                }
            }
        }
        fbStatus st = block_damp(fit, rad, A_inf, def, norm, mask, wk, why, sizeof why);
        if (st != FB_OK) {
            fb_radiation_fit_destroy(kept);
            return st;
        }
        if (!why[0]) {
            /* Passive and within the tolerance: done when within the aim too (or no tighter
             * round is left); else kept while a tighter fit is tried. */
            if (block_error(fit, mask) <= AIM_FRACTION * def->tolerance ||
                round == TIGHTEN_ROUNDS) {
                fb_radiation_fit_destroy(kept);
                return FB_OK;
            }
            fb_radiation_fit_destroy(kept);
            kept = NULL;
            if (fb_radiation_fit_copy(fit, &kept) != FB_OK) {
                return FB_ERR_NOMEM;
            }
        }
    }
    if (kept) {
        /* No tighter fit was passive within the aim: the one kept. */
        block_restore(fit, kept, mask);
        fb_radiation_fit_destroy(kept);
        return FB_OK;
    }
    for (int p = 0; p < fit->pair_count; ++p) {
        if (mask[p]) {
            fit->pairs[p].kind = FB_SS_CONVOLUTION;
            snprintf(fit->pairs[p].reason, sizeof fit->pairs[p].reason, "%s", why);
        }
    }
    return FB_OK;
}

/* ||K^_ij - K_ij||_2 of a stored pair over the table (its target in wk). */
static double pair_misfit(const fbRadiationPair* pr, const Work* wk) {
    double sum = 0.0;
    for (int k = 0; k < wk->nf; ++k) {
        double re, im;
        fb_radiation_pair_eval(pr, wk->w[k], &re, &im);
        sum += (re - wk->hr[k]) * (re - wk->hr[k]) + (im - wk->hi[k]) * (im - wk->hi[k]);
    }
    return sqrt(sum);
}

/* Allocates a pair's work arrays for a table of nf frequencies; 0 when out of memory. */
static int work_create(Work* wk, const fbRadiation* rad) {
    int nf = rad->count;
    memset(wk, 0, sizeof *wk);
    wk->nf = nf;
    wk->w = rad->w;
    wk->lwork = 64 * (2 * nf + 4 * MAX_ORDER + 144);
    wk->hr = malloc((size_t)nf * sizeof *wk->hr);
    wk->hi = malloc((size_t)nf * sizeof *wk->hi);
    wk->a = malloc((size_t)(2 * nf) * 2 * MAX_ORDER * sizeof *wk->a);
    wk->b = malloc((size_t)(2 * nf) * sizeof *wk->b);
    wk->tau = malloc(2 * MAX_ORDER * sizeof *wk->tau);
    wk->work = malloc((size_t)wk->lwork * sizeof *wk->work);
    wk->phr = malloc((size_t)nf * MAX_ORDER * sizeof *wk->phr);
    wk->phi = malloc((size_t)nf * MAX_ORDER * sizeof *wk->phi);
    return wk->hr && wk->hi && wk->a && wk->b && wk->tau && wk->work && wk->phr && wk->phi;
}

static void work_free(Work* wk) {
    free(wk->hr);
    free(wk->hi);
    free(wk->a);
    free(wk->b);
    free(wk->tau);
    free(wk->work);
    free(wk->phr);
    free(wk->phi);
    memset(wk, 0, sizeof *wk);
}

/* The pairs' fits share nothing but the read-only table: a thread fits every pair p with
 * p % threads == its index, each with its own work arrays, so the fits are the same for any
 * number of threads. */
typedef struct PairJob {
    fbRadiationFit* fit;
    const fbRadiation* rad;
    const fbStateSpaceDef* def;
    const double* norm;
    int index, threads;
    Work wk;
    fbStatus st;
} PairJob;

static void* fit_pairs_part(void* user) {
    PairJob* job = user;
    fbRadiationFit* fit = job->fit;
    for (int p = job->index; job->st == FB_OK && p < fit->pair_count; p += job->threads) {
        fbRadiationPair* pr = fit->pairs + p;
        if (drop_pair(fit, job->def, job->norm, pr)) {
            continue;
        }
        target(job->rad, fit->A_inf, pr->i, pr->j, job->wk.hr, job->wk.hi);
        job->st =
            fit_pair(&job->wk, job->def, fmax(job->norm[7 * pr->i], job->norm[7 * pr->j]), pr);
    }
    return NULL;
}

/* Each pair: dropped when small against its diagonals, else fitted; in def->threads threads
 * (job[0] is the caller's, its work arrays kept for the passivity step). */
static fbStatus fit_all_pairs(fbRadiationFit* fit, const fbRadiation* rad,
                              const fbStateSpaceDef* def, const double* norm, Work* wk) {
    int most = thread_count(def->threads);
    most = most < fit->pair_count ? most : (fit->pair_count > 0 ? fit->pair_count : 1);
    PairJob job[MAX_THREADS];
    job[0].wk = *wk;
    int threads = 1; /* as many as have work arrays (the fits are the same for any number) */
    while (threads < most && work_create(&job[threads].wk, rad)) {
        ++threads;
    }
    if (threads < most) {
        work_free(&job[threads].wk); /* the arrays of the one that failed */
    }
    for (int t = 0; t < threads; ++t) {
        Work w = job[t].wk;
        job[t] = (PairJob){fit, rad, def, norm, t, threads, w, FB_OK};
    }
    run_parts(job, sizeof job[0], threads, fit_pairs_part);
    fbStatus st = FB_OK;
    for (int t = 0; t < threads; ++t) {
        st = st == FB_OK ? job[t].st : st;
        if (t > 0) {
            work_free(&job[t].wk);
        }
    }
    return st;
}

fbStatus fb_radiation_fit_create(const fbRadiation* radiation, const double A_inf[36],
                                 const int* dofs, const fbStateSpaceDef* def, fbRadiationFit** out,
                                 char* msg, size_t msg_size) {
    assert(radiation && A_inf && def && out);
    *out = NULL;
    fbStatus st = fit_check(radiation, def, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbRadiationFit* fit = calloc(1, sizeof *fit);
    Work wk;
    double norm[36];
    double* grid = malloc((size_t)(PASSIVITY_GRID + radiation->count) * sizeof *grid);
    st = work_create(&wk, radiation) && fit && grid ? FB_OK : FB_ERR_NOMEM;
    if (grid) {
        grid_make(radiation, grid);
    }
    wk.grid = grid;
    wk.threads = def->threads;
    if (st == FB_OK) {
        memcpy(fit->A_inf, A_inf, sizeof fit->A_inf);
        st = fit_pairs(fit, radiation, dofs, wk.hr, wk.hi, norm);
    }
    if (st == FB_OK) {
        st = fit_all_pairs(fit, radiation, def, norm, &wk);
    }

    /* A diagonal that fell back takes its row and column with it. */
    for (int p = 0; st == FB_OK && p < fit->pair_count; ++p) {
        fbRadiationPair* d = fit->pairs + p;
        if (d->i == d->j && d->kind == FB_SS_CONVOLUTION) {
            fall_back_dof(fit, d->i, "its diagonal pair fell back");
        }
    }

    /* The passivity of each block of coupled fitted pairs, refitted tighter while it fails. */
    int block[36];
    int blocks = st == FB_OK ? fit_blocks(fit, block) : 0;
    for (int b = 0; st == FB_OK && b < blocks; ++b) {
        st = block_passive(fit, radiation, A_inf, def, norm, block, b, &wk);
    }
    if (st == FB_OK) {
        double s[6];
        passivity_scale(fit, &wk, s);
        fit->passivity_min = passivity(fit, NULL, &wk, s, &fit->passivity_w);
        fit->passive = fit->passivity_min >= -PASSIVITY_TOL;
        fit->grid_count = PASSIVITY_GRID + radiation->count;
        own_a_inf(fit, radiation);
    }
    work_free(&wk);
    free(grid);
    if (st != FB_OK) {
        fb_radiation_fit_destroy(fit);
        return st == FB_ERR_NOMEM ? fb_fail(st, msg, msg_size, "out of memory for the fits") : st;
    }
    *out = fit;
    return FB_OK;
}

void fb_radiation_fit_destroy(fbRadiationFit* fit) {
    if (!fit) {
        return;
    }
    for (int p = 0; fit->pairs && p < fit->pair_count; ++p) {
        free(fit->pairs[p].pole);
        free(fit->pairs[p].residue);
    }
    free(fit->pairs);
    free(fit);
}

/* ---- The exact discretisation ------------------------------------------------------------ */

/* One mode of the discretised system: z' = p z + v_in, force_out += Re(c z). */
typedef struct Mode {
    int in, out;
    double phr, phi; /* e^{p dt} */
    double g0r, g0i; /* weight of v(t_n) */
    double g1r, g1i; /* weight of v(t_{n+1}) */
    double cpr, cpi; /* c e^{p dt} */
    double cg0;      /* Re(c g0) */
    double cr, ci;   /* c */
} Mode;

struct fbRadiationStep {
    int count;
    Mode* modes;
    double D[36];
};

/* Complex product (ar + i ai)(br + i bi). */
static void cmul(double ar, double ai, double br, double bi, double* re, double* im) {
    *re = ar * br - ai * bi;
    *im = ar * bi + ai * br;
}

/* Complex quotient (ar + i ai) / (br + i bi). */
static void cdiv(double ar, double ai, double br, double bi, double* re, double* im) {
    double d = br * br + bi * bi;
    *re = (ar * br + ai * bi) / d;
    *im = (ai * br - ar * bi) / d;
}

/* g1 = (e^x - 1 - x) / (p^2 dt) and e^x - 1 with x = p dt, by the series for small |x|. */
static void weights(double pr, double pi, double dt, Mode* m) {
    double xr = pr * dt, xi = pi * dt;
    double er = exp(xr) * cos(xi), ei = exp(xr) * sin(xi);
    m->phr = er;
    m->phi = ei;
    double e1r, e1i, e2r, e2i; /* e^x - 1, e^x - 1 - x */
    if (xr * xr + xi * xi < 1e-4) {
        /* e^x - 1 - x = sum_{k >= 2} x^k / k!, to 12 terms (|x| < 1e-2). */
        double tr = xr, ti = xi;
        e2r = 0.0;
        e2i = 0.0;
        for (int k = 2; k < 14; ++k) {
            double nr, ni;
            cmul(tr, ti, xr / k, xi / k, &nr, &ni);
            tr = nr;
            ti = ni;
            e2r += tr;
            e2i += ti;
        }
        e1r = e2r + xr;
        e1i = e2i + xi;
    } else {
        e1r = er - 1.0;
        e1i = ei;
        e2r = e1r - xr;
        e2i = e1i - xi;
    }
    /* g1 = e2 / (x p), g0 = e1 / p - g1. */
    double xpr, xpi;
    cmul(xr, xi, pr, pi, &xpr, &xpi);
    cdiv(e2r, e2i, xpr, xpi, &m->g1r, &m->g1i);
    double ar, ai;
    cdiv(e1r, e1i, pr, pi, &ar, &ai);
    m->g0r = ar - m->g1r;
    m->g0i = ai - m->g1i;
}

fbStatus fb_radiation_step_create(const fbRadiationFit* fit, double dt, fbRadiationStep** out) {
    assert(fit && out);
    *out = NULL;
    if (!(dt > 0.0 && isfinite(dt))) {
        return FB_ERR_INVALID;
    }
    int count = 0;
    for (int p = 0; p < fit->pair_count; ++p) {
        count += fit->pairs[p].kind == FB_SS_FITTED ? fit->pairs[p].mode_count : 0;
    }
    fbRadiationStep* s = calloc(1, sizeof *s);
    Mode* modes = calloc(count > 0 ? (size_t)count : 1, sizeof *modes);
    if (!s || !modes) {
        free(s);
        free(modes);
        return FB_ERR_NOMEM;
    }
    s->modes = modes;
    for (int p = 0; p < fit->pair_count; ++p) {
        const fbRadiationPair* pr = fit->pairs + p;
        if (pr->kind != FB_SS_FITTED) {
            continue;
        }
        for (int q = 0; q < pr->mode_count; ++q) {
            Mode* m = s->modes + s->count++;
            double k = pr->pole[2 * q + 1] > 0.0 ? 2.0 : 1.0;
            m->in = pr->j;
            m->out = pr->i;
            m->cr = k * pr->residue[2 * q];
            m->ci = k * pr->residue[2 * q + 1];
            weights(pr->pole[2 * q], pr->pole[2 * q + 1], dt, m);
            cmul(m->cr, m->ci, m->phr, m->phi, &m->cpr, &m->cpi);
            m->cg0 = m->cr * m->g0r - m->ci * m->g0i;
            s->D[6 * m->out + m->in] += m->cr * m->g1r - m->ci * m->g1i;
        }
    }
    *out = s;
    return FB_OK;
}

void fb_radiation_step_destroy(fbRadiationStep* step) {
    if (step) {
        free(step->modes);
        free(step);
    }
}

int fb_radiation_step_states(const fbRadiationStep* step) {
    return step ? 2 * step->count : 0;
}

void fb_radiation_step_instant(const fbRadiationStep* step, double D[36]) {
    memcpy(D, step->D, sizeof step->D);
}

void fb_radiation_step_history(const fbRadiationStep* step, const double* z, const double v[6],
                               double out[6]) {
    memset(out, 0, 6 * sizeof out[0]);
    for (int k = 0; k < step->count; ++k) {
        const Mode* m = step->modes + k;
        out[m->out] += m->cpr * z[2 * k] - m->cpi * z[2 * k + 1] + m->cg0 * v[m->in];
    }
}

void fb_radiation_step_advance(const fbRadiationStep* step, double* z, const double v0[6],
                               const double v1[6]) {
    for (int k = 0; k < step->count; ++k) {
        const Mode* m = step->modes + k;
        double zr = z[2 * k], zi = z[2 * k + 1], u0 = v0[m->in], u1 = v1[m->in];
        z[2 * k] = m->phr * zr - m->phi * zi + m->g0r * u0 + m->g1r * u1;
        z[2 * k + 1] = m->phr * zi + m->phi * zr + m->g0i * u0 + m->g1i * u1;
    }
}

fbStatus fb_radiation_fit_copy(const fbRadiationFit* src, fbRadiationFit** out) {
    *out = NULL;
    fbRadiationFit* f = malloc(sizeof *f);
    if (!f) {
        return FB_ERR_NOMEM;
    }
    *f = *src;
    f->pairs = calloc(src->pair_count > 0 ? (size_t)src->pair_count : 1, sizeof *f->pairs);
    int ok = f->pairs != NULL;
    for (int p = 0; ok && p < src->pair_count; ++p) {
        const fbRadiationPair* s = src->pairs + p;
        fbRadiationPair* d = f->pairs + p;
        *d = *s;
        d->pole = NULL;
        d->residue = NULL;
        if (s->mode_count > 0) {
            size_t bytes = 2 * (size_t)s->mode_count * sizeof *d->pole;
            d->pole = malloc(bytes);
            d->residue = malloc(bytes);
            ok = d->pole && d->residue;
            if (ok) {
                memcpy(d->pole, s->pole, bytes);
                memcpy(d->residue, s->residue, bytes);
            }
        }
    }
    if (!ok) {
        f->pair_count = src->pair_count;
        fb_radiation_fit_destroy(f);
        return FB_ERR_NOMEM;
    }
    *out = f;
    return FB_OK;
}
