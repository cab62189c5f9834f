/* The complex band LU with partial pivoting and its many-right-hand-side solve (spectral_band.h).
 */
#include "spectral_band.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

fbStatus fb_cband_init(fbCBand* a, int n, int kl, int ku) {
    memset(a, 0, sizeof *a);
    a->n = n;
    a->kl = kl;
    a->ku = ku;
    a->ld = 2 * kl + ku + 1;
    size_t size = (size_t)a->ld * (size_t)(n > 0 ? n : 1);
    a->re = calloc(size, sizeof *a->re);
    a->im = calloc(size, sizeof *a->im);
    a->ipiv = malloc((size_t)(n > 0 ? n : 1) * sizeof *a->ipiv);
    return a->re && a->im && a->ipiv ? FB_OK : FB_ERR_NOMEM;
}

void fb_cband_free(fbCBand* a) {
    free(a->re);
    free(a->im);
    free(a->ipiv);
    memset(a, 0, sizeof *a);
}

void fb_cband_zero(fbCBand* a) {
    size_t size = (size_t)a->ld * (size_t)a->n;
    memset(a->re, 0, size * sizeof *a->re);
    memset(a->im, 0, size * sizeof *a->im);
}

/* Swaps rows p and q (p < q) over the columns from..to. */
static void swap_rows(fbCBand* a, int p, int q, int from, int to) {
    for (int k = from; k <= to; ++k) {
        int x = fb_cband_at(a, p, k), y = fb_cband_at(a, q, k);
        double t = a->re[x];
        a->re[x] = a->re[y];
        a->re[y] = t;
        t = a->im[x];
        a->im[x] = a->im[y];
        a->im[y] = t;
    }
}

int fb_cband_factor(fbCBand* a) {
    const int n = a->n, kl = a->kl, ku = a->ku;
    int ju = 0; /* the last column the fill-in has reached */
    for (int j = 0; j < n; ++j) {
        int km = kl < n - 1 - j ? kl : n - 1 - j;
        double* cr = a->re + fb_cband_at(a, j, j);
        double* ci = a->im + fb_cband_at(a, j, j);
        /* The pivot: the largest |re| + |im| in the column (LAPACK's izamax). */
        int jp = 0;
        double big = fabs(cr[0]) + fabs(ci[0]);
        for (int i = 1; i <= km; ++i) {
            double v = fabs(cr[i]) + fabs(ci[i]);
            if (v > big) {
                big = v;
                jp = i;
            }
        }
        a->ipiv[j] = j + jp;
        if (!(big > 0.0)) {
            return j + 1;
        }
        int last = j + ku + jp < n - 1 ? j + ku + jp : n - 1;
        ju = last > ju ? last : ju;
        if (jp != 0) {
            swap_rows(a, j, j + jp, j, ju);
        }
        /* The multipliers l_i = a_ij / a_jj. */
        double d = cr[0] * cr[0] + ci[0] * ci[0];
        double pr = cr[0] / d, pi = -ci[0] / d;
        for (int i = 1; i <= km; ++i) {
            double xr = cr[i], xi = ci[i];
            cr[i] = xr * pr - xi * pi;
            ci[i] = xr * pi + xi * pr;
        }
        /* The rank-one update of the columns j + 1 .. ju: a_ik -= l_i a_jk. */
        for (int k = j + 1; k <= ju; ++k) {
            double* kr = a->re + fb_cband_at(a, j, k);
            double* ki = a->im + fb_cband_at(a, j, k);
            double ur = kr[0], ui = ki[0];
            if (ur == 0.0 && ui == 0.0) {
                continue;
            }
            for (int i = 1; i <= km; ++i) {
                kr[i] -= cr[i] * ur - ci[i] * ui;
                ki[i] -= cr[i] * ui + ci[i] * ur;
            }
        }
    }
    return 0;
}

/* Row i of B minus (lr + i li) times row j (other rows: the arrays do not overlap). */
static void axpy_row(int nrhs, double lr, double li, const double* restrict jr,
                     const double* restrict ji, double* restrict ir, double* restrict ii) {
    for (int r = 0; r < nrhs; ++r) {
        ir[r] -= lr * jr[r] - li * ji[r];
        ii[r] -= lr * ji[r] + li * jr[r];
    }
}

/* The solve of one right-hand side: the same steps with the loops over the right-hand sides gone
 * (a loop of length one costs more than its work). */
static void solve_one(const fbCBand* a, double* br, double* bi) {
    const int n = a->n, kl = a->kl, kv = a->kl + a->ku;
    for (int j = 0; j < n - 1; ++j) {
        int km = kl < n - 1 - j ? kl : n - 1 - j;
        int p = a->ipiv[j];
        double xr = br[p], xi = bi[p];
        br[p] = br[j];
        bi[p] = bi[j];
        br[j] = xr;
        bi[j] = xi;
        const double* lr = a->re + fb_cband_at(a, j, j);
        const double* li = a->im + fb_cband_at(a, j, j);
        for (int i = 1; i <= km; ++i) {
            br[j + i] -= lr[i] * xr - li[i] * xi;
            bi[j + i] -= lr[i] * xi + li[i] * xr;
        }
    }
    for (int j = n - 1; j >= 0; --j) {
        const double* ur = a->re + fb_cband_at(a, j, j);
        const double* ui = a->im + fb_cband_at(a, j, j);
        double d = ur[0] * ur[0] + ui[0] * ui[0];
        double pr = ur[0] / d, pi = -ui[0] / d;
        double xr = br[j] * pr - bi[j] * pi, xi = br[j] * pi + bi[j] * pr;
        br[j] = xr;
        bi[j] = xi;
        int top = j - kv > 0 ? j - kv : 0;
        for (int i = top; i < j; ++i) {
            br[i] -= ur[i - j] * xr - ui[i - j] * xi;
            bi[i] -= ur[i - j] * xi + ui[i - j] * xr;
        }
    }
}

void fb_cband_solve(const fbCBand* a, int nrhs, double* br, double* bi) {
    if (nrhs == 1) {
        solve_one(a, br, bi);
        return;
    }
    const int n = a->n, kl = a->kl, kv = a->kl + a->ku;
    const size_t m = (size_t)nrhs;
    /* L: the row swaps and the multipliers, in their order. */
    for (int j = 0; j < n - 1; ++j) {
        int km = kl < n - 1 - j ? kl : n - 1 - j;
        int p = a->ipiv[j];
        if (p != j) {
            for (size_t r = 0; r < m; ++r) {
                double t = br[(size_t)j * m + r];
                br[(size_t)j * m + r] = br[(size_t)p * m + r];
                br[(size_t)p * m + r] = t;
                t = bi[(size_t)j * m + r];
                bi[(size_t)j * m + r] = bi[(size_t)p * m + r];
                bi[(size_t)p * m + r] = t;
            }
        }
        const double* lr = a->re + fb_cband_at(a, j, j);
        const double* li = a->im + fb_cband_at(a, j, j);
        for (int i = 1; i <= km; ++i) {
            size_t row = (size_t)(j + i) * m;
            axpy_row(nrhs, lr[i], li[i], br + (size_t)j * m, bi + (size_t)j * m, br + row,
                     bi + row);
        }
    }
    /* U, from the last row up: x_j = b_j / u_jj, then b_i -= u_ij x_j above it. */
    for (int j = n - 1; j >= 0; --j) {
        const double* ur = a->re + fb_cband_at(a, j, j);
        const double* ui = a->im + fb_cband_at(a, j, j);
        double d = ur[0] * ur[0] + ui[0] * ui[0];
        double pr = ur[0] / d, pi = -ui[0] / d;
        double* xr = br + (size_t)j * m;
        double* xi = bi + (size_t)j * m;
        for (size_t r = 0; r < m; ++r) {
            double vr = xr[r], vi = xi[r];
            xr[r] = vr * pr - vi * pi;
            xi[r] = vr * pi + vi * pr;
        }
        int top = j - kv > 0 ? j - kv : 0;
        for (int i = top; i < j; ++i) {
            /* u_ij is stored at offset i - j from the diagonal of column j. */
            axpy_row(nrhs, ur[i - j], ui[i - j], xr, xi, br + (size_t)i * m, bi + (size_t)i * m);
        }
    }
}

/* The rank-one update of one column of the trailing triangle: x -= l y over len entries (real
 * and imaginary parts apart; the arrays do not overlap). */
static void column_update(int len, double lr, double li, const double* restrict yr,
                          const double* restrict yi, double* restrict xr, double* restrict xi) {
    for (int t = 0; t < len; ++t) {
        xr[t] -= lr * yr[t] - li * yi[t];
        xi[t] -= lr * yi[t] + li * yr[t];
    }
}

void fb_csband_envelope(int n, int* km) {
    /* The fill-in of column j reaches row j + km[j] of every column it updates. */
    int last = 0;
    for (int j = 0; j < n; ++j) {
        last = j + km[j] > last ? j + km[j] : last;
        km[j] = last - j;
    }
}

/* Two columns' rank-one updates of one column at once: x -= a y, then x -= b z, entry by entry
 * (the operations of column_update with a, then with b, in that order: the same numbers, with x
 * loaded and stored once). */
static void column_update2(int len, double ar, double ai, const double* restrict yr,
                           const double* restrict yi, double br, double bi,
                           const double* restrict zr, const double* restrict zi,
                           double* restrict xr, double* restrict xi) {
    for (int t = 0; t < len; ++t) {
        double vr = xr[t] - (ar * yr[t] - ai * yi[t]);
        double vi = xi[t] - (ar * yi[t] + ai * yr[t]);
        xr[t] = vr - (br * zr[t] - bi * zi[t]);
        xi[t] = vi - (br * zi[t] + bi * zr[t]);
    }
}

/* The reciprocal of column j's pivot into (pr, pi); 0 when it is zero. */
static int pivot_inverse(const double* cr, const double* ci, double* pr, double* pi) {
    double d = cr[0] * cr[0] + ci[0] * ci[0];
    if (!(d > 0.0)) {
        return 0;
    }
    *pr = cr[0] / d;
    *pi = -ci[0] / d;
    return 1;
}

/* Column j's multipliers l_ij = a_ij / d_j in place (rows j + 1 .. j + m). */
static void column_scale(int m, double pr, double pi, double* cr, double* ci) {
    for (int i = 1; i <= m; ++i) {
        double xr = cr[i], xi = ci[i];
        cr[i] = xr * pr - xi * pi;
        ci[i] = xr * pi + xi * pr;
    }
}

/* The forward step of column j (multipliers l final) on one right-hand side: b_{j+i} -= l_i b_j
 * (b_j final). */
static void forward_column(int j, int m, const double* restrict lr, const double* restrict li,
                           double* restrict br, double* restrict bi) {
    double xr = br[j], xi = bi[j];
    for (int i = 1; i <= m; ++i) {
        br[j + i] -= lr[i] * xr - li[i] * xi;
        bi[j + i] -= lr[i] * xi + li[i] * xr;
    }
}

int fb_csband_factor(int n, int kd, const int* km, const double* are, const double* aim, double* re,
                     double* im, double* fr, double* fi) {
    const size_t ld = (size_t)kd + 1;
    int ready = are == re ? n : 0; /* the columns of A in the factor's storage */
    int j = 0;
    while (j < n) {
        /* A's columns j .. j + 1 + km[j + 1] (the ones this step reads or writes) copied in as
         * the elimination reaches them, over their envelope. */
        int need = j + 1 < n ? j + 2 + km[j + 1] : n;
        for (; ready < need; ++ready) {
            size_t at = ld * (size_t)ready;
            for (int t = 0; t <= km[ready]; ++t) {
                re[at + (size_t)t] = are[at + (size_t)t];
                im[at + (size_t)t] = aim[at + (size_t)t];
            }
        }
        double* cr = re + ld * (size_t)j;
        double* ci = im + ld * (size_t)j;
        double pr, pi;
        if (!pivot_inverse(cr, ci, &pr, &pi)) {
            return j + 1;
        }
        const int m = km[j];
        if (m == 0) {
            ++j; /* nothing below the pivot: no update, no forward step */
            continue;
        }
        /* Column j + 1 loses l_{j+1,j} t_1 first (t_k = a_{j+k,j} = l_{j+k,j} d_j), so that its
         * own pivot and multipliers are known; then columns j + 2 .. lose column j's update and
         * column j + 1's together, each entry in that order: the steps of the column-by-column
         * elimination, with each column of the trailing triangle read and written once per two
         * columns eliminated. */
        double* dr = cr + ld;
        double* di = ci + ld;
        double ar = cr[1] * pr - ci[1] * pi, ai = cr[1] * pi + ci[1] * pr;
        column_update(m, ar, ai, cr + 1, ci + 1, dr, di);
        double qr, qi;
        if (!pivot_inverse(dr, di, &qr, &qi)) {
            return j + 2;
        }
        const int m1 = j + 1 < n ? km[j + 1] : 0; /* j + 1 + m1 >= j + m */
        for (int k = 2; k <= m1 + 1; ++k) {
            double* xr = re + ld * (size_t)(j + k);
            double* xi = im + ld * (size_t)(j + k);
            double br = dr[k - 1] * qr - di[k - 1] * qi, bi = dr[k - 1] * qi + di[k - 1] * qr;
            int both = k <= m ? m - k + 1 : 0; /* the rows column j reaches */
            if (both > 0) {
                ar = cr[k] * pr - ci[k] * pi;
                ai = cr[k] * pi + ci[k] * pr;
                column_update2(both, ar, ai, cr + k, ci + k, br, bi, dr + k - 1, di + k - 1, xr,
                               xi);
            }
            column_update(m1 - k + 2 - both, br, bi, dr + k - 1 + both, di + k - 1 + both,
                          xr + both, xi + both);
        }
        column_scale(m, pr, pi, cr, ci);
        column_scale(m1, qr, qi, dr, di);
        if (fr) {
            forward_column(j, m, cr, ci, fr, fi);
            forward_column(j + 1, m1, dr, di, fr, fi);
        }
        j += 2;
    }
    return 0;
}

void fb_csband_back(int n, int kd, const int* km, const double* restrict re,
                    const double* restrict im, double* restrict br, double* restrict bi) {
    const int ld = kd + 1;
    for (int j = n - 1; j >= 0; --j) {
        const double* lr = re + (size_t)ld * (size_t)j;
        const double* li = im + (size_t)ld * (size_t)j;
        const int m = km[j];
        double d = lr[0] * lr[0] + li[0] * li[0];
        double sr = br[j] * lr[0] + bi[j] * li[0], si = bi[j] * lr[0] - br[j] * li[0];
        sr /= d;
        si /= d;
        for (int i = 1; i <= m; ++i) {
            sr -= lr[i] * br[j + i] - li[i] * bi[j + i];
            si -= lr[i] * bi[j + i] + li[i] * br[j + i];
        }
        br[j] = sr;
        bi[j] = si;
    }
}

/* fb_csband_solve of one right-hand side (solve_one's reason). */
static void csband_solve_one(int n, int kd, const int* km, const double* re, const double* im,
                             double* br, double* bi) {
    const int ld = kd + 1;
    for (int j = 0; j < n; ++j) {
        forward_column(j, km[j], re + (size_t)ld * (size_t)j, im + (size_t)ld * (size_t)j, br, bi);
    }
    fb_csband_back(n, kd, km, re, im, br, bi);
}

void fb_csband_solve(int n, int kd, const int* km, const double* re, const double* im, int nrhs,
                     double* br, double* bi) {
    if (nrhs == 1) {
        csband_solve_one(n, kd, km, re, im, br, bi);
        return;
    }
    const int ld = kd + 1;
    const size_t m = (size_t)nrhs;
    /* L y = b, then D z = y, then L^T x = z. */
    for (int j = 0; j < n; ++j) {
        const double* lr = re + (size_t)ld * (size_t)j;
        const double* li = im + (size_t)ld * (size_t)j;
        for (int i = 1; i <= km[j]; ++i) {
            axpy_row(nrhs, lr[i], li[i], br + (size_t)j * m, bi + (size_t)j * m,
                     br + (size_t)(j + i) * m, bi + (size_t)(j + i) * m);
        }
    }
    for (int j = 0; j < n; ++j) {
        const double* dr = re + (size_t)ld * (size_t)j;
        const double* di = im + (size_t)ld * (size_t)j;
        double d = dr[0] * dr[0] + di[0] * di[0];
        double pr = dr[0] / d, pi = -di[0] / d;
        double* xr = br + (size_t)j * m;
        double* xi = bi + (size_t)j * m;
        for (size_t r = 0; r < m; ++r) {
            double vr = xr[r], vi = xi[r];
            xr[r] = vr * pr - vi * pi;
            xi[r] = vr * pi + vi * pr;
        }
    }
    for (int j = n - 1; j >= 0; --j) {
        const double* lr = re + (size_t)ld * (size_t)j;
        const double* li = im + (size_t)ld * (size_t)j;
        for (int i = 1; i <= km[j]; ++i) {
            axpy_row(nrhs, lr[i], li[i], br + (size_t)(j + i) * m, bi + (size_t)(j + i) * m,
                     br + (size_t)j * m, bi + (size_t)j * m);
        }
    }
}
