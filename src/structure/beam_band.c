/* Symmetric band matrices (LAPACK's storage): assembly, products, the Cholesky factor and its
 * solves, the fast diagonal-block products and L1 D L1^T solves of a step, Rayleigh damping. */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/beam.h>

#include "beam_private.h"
#include "dense.h"
#include "lapack.h"
#include "internal.h"

/* ---------------------------------------------------------------------------------------------
 * Bands.
 */

/* Adds a dense symmetric block (size m, row-major, lower triangle used) whose rows map to reduced
 * dofs idx[] (-1: dropped) into a band. */
void fb_beam_band_scatter(fbBeamBand* band, const double* a, int m, const int* idx) {
    int ld = band->kd + 1;
    for (int p = 0; p < m; ++p) {
        int gi = idx[p];
        if (gi < 0) {
            continue;
        }
        for (int q = 0; q < m; ++q) {
            int gj = idx[q];
            if (gj < 0 || gj > gi) {
                continue;
            }
            /* (p, q) and (q, p) both land on the diagonal when gi == gj; elsewhere only the
             * pair with gi > gj is stored. Read the lower triangle of the block only. */
            double v = p >= q ? a[m * p + q] : a[m * q + p];
            assert(gi - gj <= band->kd);
            band->ab[(gi - gj) + (size_t)ld * gj] += v;
        }
    }
}

fbStatus fb_beam_band_create(const fbBeam* beam, fbBeamBand** out) {
    assert(beam != NULL && out != NULL && beam->finished);
    fbBeamBand* b = calloc(1, sizeof *b);
    if (b == NULL) {
        return FB_ERR_NOMEM;
    }
    b->n = beam->n;
    b->kd = beam->kd;
    b->ab = calloc((size_t)(b->kd + 1) * (size_t)b->n, sizeof(double));
    if (b->ab == NULL) {
        free(b);
        return FB_ERR_NOMEM;
    }
    *out = b;
    return FB_OK;
}

void fb_beam_band_destroy(fbBeamBand* band) {
    if (band == NULL) {
        return;
    }
    free(band->ab);
    free(band);
}

void fb_beam_band_combine(fbBeamBand* out, double a, const fbBeamBand* A, double b,
                          const fbBeamBand* B, double c, const fbBeamBand* C) {
    assert(out != NULL && A != NULL);
    assert(A->n == out->n && A->kd == out->kd && !A->factored);
    assert(B == NULL || (B->n == out->n && B->kd == out->kd && !B->factored));
    assert(C == NULL || (C->n == out->n && C->kd == out->kd && !C->factored));
    size_t count = (size_t)(out->kd + 1) * (size_t)out->n;
    for (size_t i = 0; i < count; ++i) {
        double v = a * A->ab[i];
        if (B != NULL) {
            v += b * B->ab[i];
        }
        if (C != NULL) {
            v += c * C->ab[i];
        }
        out->ab[i] = v;
    }
    out->factored = 0;
}

void fb_beam_band_add_block(const fbBeam* beam, fbBeamBand* band, int node,
                            const double block[36]) {
    assert(beam != NULL && band != NULL && block != NULL && beam->finished);
    assert(fb_beam_node_valid(beam, node) && !band->factored);
    assert(band->n == beam->n && band->kd == beam->kd);

    /* Carry the block to the root (S^T X S, X symmetric from its lower triangle). */
    double S[36], X[36], W[36], Y[36];
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            X[6 * i + j] = i >= j ? block[6 * i + j] : block[6 * j + i];
        }
    }
    fb_beam_root_map(beam, node, S);
    fb_dense_congruence(6, S, X, Y, W);
    fb_beam_band_scatter(band, Y, 6, beam->dof + 6 * beam->root[node]);
}

void fb_beam_band_multiply(const fbBeamBand* A, const double* x, double* y) {
    assert(A != NULL && x != NULL && y != NULL && x != y && !A->factored);
    int n = A->n, kd = A->kd, ld = kd + 1;
    memset(y, 0, (size_t)n * sizeof(double));

    /* Column j holds A(j..j+kd, j): the diagonal once, the rest for both triangles. */
    for (int j = 0; j < n; ++j) {
        const double* col = A->ab + (size_t)ld * j;
        double xj = x[j], acc = col[0] * xj;
        int last = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j + 1; i <= last; ++i) {
            double a = col[i - j];
            y[i] += a * xj;
            acc += a * x[i];
        }
        y[j] += acc;
    }
}

fbStatus fb_beam_band_factor(fbBeamBand* A) {
    assert(A != NULL && !A->factored);
    int ld = A->kd + 1, info = 0;
    dpbtrf_("L", &A->n, &A->kd, A->ab, &ld, &info, 1);
    if (info != 0) {
        return FB_ERR_NUMERIC;
    }
    A->factored = 1;
    return FB_OK;
}

fbStatus fb_beam_band_solve(const fbBeamBand* A, double* b, int nrhs) {
    assert(A != NULL && b != NULL && nrhs >= 0);
    if (!A->factored) {
        return FB_ERR_INVALID;
    }
    int ld = A->kd + 1, info = 0;
    dpbtrs_("L", &A->n, &A->kd, &nrhs, A->ab, &ld, b, &A->n, &info, 1);
    return info == 0 ? FB_OK : FB_ERR_NUMERIC;
}

/* ---- Bands for fast products and solves ---------------------------------------------------- */

struct fbBeamBandDiag {
    int n, kd;
    double* dg; /* (kd + 1) x n: dg[d n + j] = A(j + d, j), zero past the end */
};

fbStatus fb_beam_band_diag_create(const fbBeamBand* A, fbBeamBandDiag** out) {
    assert(A != NULL && out != NULL && !A->factored);
    *out = NULL;
    fbBeamBandDiag* D = calloc(1, sizeof *D);
    if (D == NULL) {
        return FB_ERR_NOMEM;
    }
    D->n = A->n;
    D->kd = A->kd;
    D->dg = calloc((size_t)(A->kd + 1) * (size_t)A->n, sizeof(double));
    if (D->dg == NULL) {
        free(D);
        return FB_ERR_NOMEM;
    }
    const int ld = A->kd + 1;
    for (int j = 0; j < A->n; ++j) {
        for (int d = 0; d <= A->kd && j + d < A->n; ++d) {
            D->dg[(size_t)d * (size_t)A->n + (size_t)j] = A->ab[d + (size_t)ld * (size_t)j];
        }
    }
    *out = D;
    return FB_OK;
}

void fb_beam_band_diag_destroy(fbBeamBandDiag* D) {
    if (D == NULL) {
        return;
    }
    free(D->dg);
    free(D);
}

/* Row i of D x in fb_beam_band_multiply's order: the terms left of the diagonal from the
 * farthest in (summed from zero), then the diagonal and the terms right of it, then the two. */
static double diag_row(const fbBeamBandDiag* D, const double* x, int i) {
    const int n = D->n, kd = D->kd;
    double left = 0.0;
    for (int d = i < kd ? i : kd; d >= 1; --d) {
        left += D->dg[(size_t)d * (size_t)n + (size_t)(i - d)] * x[i - d];
    }
    double right = D->dg[i] * x[i];
    for (int d = 1; d <= kd && i + d < n; ++d) {
        right += D->dg[(size_t)d * (size_t)n + (size_t)i] * x[i + d];
    }
    return left + right;
}

/* Rows i0..i0+7 of D x (all of whose terms exist), each in diag_row's order, the block's eight
 * sums of each side held in registers: with GCC or Clang in two 4-wide vectors (element-wise
 * multiplies and adds, the same operations as scalar code; built for AVX2 too where the
 * compiler and the C library choose between clones at load time), else scalar. */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
#define FB_DIAG_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FB_DIAG_CLONES
#endif
#if defined(__GNUC__)
typedef double fbV4 __attribute__((vector_size(32)));
FB_DIAG_CLONES static void diag_block(const fbBeamBandDiag* D, const double* x, double* y, int i0) {
    const int n = D->n, kd = D->kd;
    fbV4 l[2] = {{0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}}, r[2], a, b;
    for (int h = 0; h < 2; ++h) {
        memcpy(&a, D->dg + i0 + 4 * h, sizeof a);
        memcpy(&b, x + i0 + 4 * h, sizeof b);
        r[h] = a * b;
    }
    for (int d = kd; d >= 1; --d) {
        const double* dd = D->dg + (size_t)d * (size_t)n + (size_t)(i0 - d);
        for (int h = 0; h < 2; ++h) {
            memcpy(&a, dd + 4 * h, sizeof a);
            memcpy(&b, x + i0 - d + 4 * h, sizeof b);
            l[h] += a * b;
        }
    }
    for (int d = 1; d <= kd; ++d) {
        const double* dd = D->dg + (size_t)d * (size_t)n + (size_t)i0;
        for (int h = 0; h < 2; ++h) {
            memcpy(&a, dd + 4 * h, sizeof a);
            memcpy(&b, x + i0 + d + 4 * h, sizeof b);
            r[h] += a * b;
        }
    }
    for (int h = 0; h < 2; ++h) {
        l[h] += r[h];
        memcpy(y + i0 + 4 * h, &l[h], sizeof l[h]);
    }
}
#else
static void diag_block(const fbBeamBandDiag* D, const double* x, double* y, int i0) {
    for (int i = i0; i < i0 + 8; ++i) {
        y[i] = diag_row(D, x, i);
    }
}
#endif

void fb_beam_band_diag_multiply(const fbBeamBandDiag* D, const double* x, double* y) {
    assert(D != NULL && x != NULL && y != NULL && x != y);
    const int n = D->n, kd = D->kd;
    const int lo = kd < n ? kd : n, hi = n - kd > lo ? n - kd : lo;
    const int full = lo + (hi - lo) / 8 * 8;

    /* The rows near the ends, where a diagonal runs out, and those past the last full block,
     * one at a time; the rows between eight at a time. */
    for (int i = 0; i < lo; ++i) {
        y[i] = diag_row(D, x, i);
    }
    for (int i = lo; i < full; i += 8) {
        diag_block(D, x, y, i);
    }
    for (int i = full; i < n; ++i) {
        y[i] = diag_row(D, x, i);
    }
}

struct fbBeamBandLdl {
    int n, kd;
    double* col;  /* kd x n: col[kd j + d - 1] = L1(j + d, j), zero past the end */
    double* row;  /* kd x n: row[kd i + d - 1] = L1(i, i - d), zero before the start */
    double* dinv; /* n: 1 / D */
};

fbStatus fb_beam_band_ldl_create(const fbBeamBand* L, fbBeamBandLdl** out) {
    assert(L != NULL && out != NULL);
    *out = NULL;
    if (!L->factored) {
        return FB_ERR_INVALID;
    }
    fbBeamBandLdl* F = calloc(1, sizeof *F);
    if (F == NULL) {
        return FB_ERR_NOMEM;
    }
    F->n = L->n;
    F->kd = L->kd;
    const size_t count = (size_t)(L->kd > 0 ? L->kd : 1) * (size_t)L->n;
    F->col = calloc(count, sizeof(double));
    F->row = calloc(count, sizeof(double));
    F->dinv = calloc((size_t)L->n, sizeof(double));
    if (F->col == NULL || F->row == NULL || F->dinv == NULL) {
        fb_beam_band_ldl_destroy(F);
        return FB_ERR_NOMEM;
    }
    fb_beam_band_ldl_set(F, L);
    *out = F;
    return FB_OK;
}

void fb_beam_band_ldl_set(fbBeamBandLdl* F, const fbBeamBand* L) {
    assert(F != NULL && L != NULL && L->factored && L->n == F->n && L->kd == F->kd);
    const int n = F->n, kd = F->kd, ld = kd + 1;
    for (int j = 0; j < n; ++j) {
        const double* c = L->ab + (size_t)ld * (size_t)j;
        const double r = 1.0 / c[0];
        F->dinv[j] = r * r;
        for (int d = 1; d <= kd && j + d < n; ++d) {
            double l1 = c[d] * r;
            F->col[(size_t)kd * (size_t)j + (size_t)(d - 1)] = l1;
            F->row[(size_t)kd * (size_t)(j + d) + (size_t)(d - 1)] = l1;
        }
    }
}

void fb_beam_band_ldl_destroy(fbBeamBandLdl* F) {
    if (F == NULL) {
        return;
    }
    free(F->col);
    free(F->row);
    free(F->dinv);
    free(F);
}

/* The far part of row i of a sweep, sum_{d = 3..m} a[d - 1] x[-d s] (s = 1 forward, -1
 * backward), from the farthest in, in two partial sums. */
static double ldl_far(const double* a, const double* x, int m, int s) {
    double s0 = 0.0, s1 = 0.0;
    int d = m;
    for (; d >= 4; d -= 2) {
        s0 += a[d - 1] * x[-d * s];
        s1 += a[d - 2] * x[-(d - 1) * s];
    }
    if (d == 3) {
        s0 += a[2] * x[-3 * s];
    }
    return s0 + s1;
}

void fb_beam_band_ldl_solve(const fbBeamBandLdl* F, double* b) {
    assert(F != NULL && b != NULL);
    const int n = F->n, kd = F->kd;

    /* L1 z = b by rows, each from the finished ones above it, the nearest two terms last and
     * taken from registers: the chain from one row to the next is one multiply and one
     * subtract (no load waiting on the store just made). */
    double z1 = 0.0, z2 = 0.0; /* the last two rows' results */
    for (int i = 0; i < n; ++i) {
        const double* r = F->row + (size_t)kd * (size_t)i;
        const int m = kd < i ? kd : i;
        double t = b[i] - ldl_far(r, b + i, m, 1);
        t = m >= 2 ? t - r[1] * z2 : t;
        t = m >= 1 ? t - r[0] * z1 : t;
        b[i] = t;
        z2 = z1;
        z1 = t;
    }

    /* L1^T x = D^-1 z by the columns of L1, from the last row up, the same way. */
    z1 = z2 = 0.0;
    for (int j = n - 1; j >= 0; --j) {
        const double* c = F->col + (size_t)kd * (size_t)j;
        const int m = kd < n - 1 - j ? kd : n - 1 - j;
        double t = b[j] * F->dinv[j] - ldl_far(c, b + j, m, -1);
        t = m >= 2 ? t - c[1] * z2 : t;
        t = m >= 1 ? t - c[0] * z1 : t;
        b[j] = t;
        z2 = z1;
        z1 = t;
    }
}

void fb_beam_rayleigh(double w1, double z1, double w2, double z2, double* a, double* b) {
    assert(a != NULL && b != NULL && w1 > 0 && w2 > w1);
    /* zeta(w) = a / (2 w) + b w / 2 at two frequencies: a 2x2 linear system. */
    double d = w2 * w2 - w1 * w1;
    *a = 2.0 * w1 * w2 * (z1 * w2 - z2 * w1) / d;
    *b = 2.0 * (z2 * w2 - z1 * w1) / d;
}
