/* A complex general band matrix, its LU factorisation with partial pivoting and solves with many
 * right-hand sides at once (private to spectral). The real and imaginary parts are held apart so
 * that the inner loops are plain real arithmetic over the right-hand sides (the frequency
 * domain's components of one frequency), which the compiler vectorises. The algorithm is
 * LAPACK's zgbtf2 / zgbtrs (Golub and Van Loan, "Matrix Computations", 4.3.5): the same pivots
 * and fill-in. */
#ifndef FREEBOARD_SPECTRAL_BAND_H
#define FREEBOARD_SPECTRAL_BAND_H

#include <freeboard/status.h>

typedef struct fbCBand {
    int n;      /* order */
    int kl, ku; /* sub- and super-diagonals */
    int ld;     /* 2 kl + ku + 1: rows of the storage (kl rows for the fill-in) */
    double* re; /* ld x n, column-major: element (i, j) at (kl + ku + i - j) + ld j */
    double* im; /* the same of the imaginary parts */
    int* ipiv;  /* n: the row swapped with row j at step j */
} fbCBand;

/* Allocates a zero band of order n; FB_ERR_NOMEM. Free with fb_cband_free. */
fbStatus fb_cband_init(fbCBand* a, int n, int kl, int ku);
void fb_cband_free(fbCBand* a);

/* Sets every stored value (the fill-in rows too) to zero. */
void fb_cband_zero(fbCBand* a);

/* Element (i, j), |i - j| within the band. */
static inline int fb_cband_at(const fbCBand* a, int i, int j) {
    return (a->kl + a->ku + i - j) + a->ld * j;
}

/* Factors in place: P A = L U. Returns the 1-based index of the first zero pivot (the matrix is
 * singular), else 0. */
int fb_cband_factor(fbCBand* a);

/* Solves A X = B after fb_cband_factor for `nrhs` right-hand sides held row by row: B(i, r) at
 * br[i * nrhs + r], bi the same of the imaginary parts; X replaces B. */
void fb_cband_solve(const fbCBand* a, int nrhs, double* br, double* bi);

/* A complex symmetric band (the lower triangle: element (i, j), i >= j, at (i - j) + (kd + 1) j,
 * as fbBeamBand holds it) factored as L D L^T without pivoting (Golub and Van Loan 4.1.2, complex
 * symmetric: no conjugates), over its envelope only: km[j] (0 .. min(kd, n - 1 - j)) the rows
 * below the diagonal of column j that may be non-zero, j + km[j] nondecreasing
 * (fb_csband_envelope). The entries outside stay zero through the factorisation (their updates
 * are all zero), so that it gives the numbers of the whole band's in a fraction of its work: a
 * beam's band of 6 x 6 node blocks coupled to their neighbours only (kd = 11) has km = 11, 10, ..,
 * 6 in each node: 36 % less on the default bridge. The matrix is read from (are, aim) and its
 * factor written to (re, im), the same storage; each column is copied in when the elimination
 * reaches it, over its envelope (the storage beyond it is neither written nor read): are == re
 * factors in place. (fr, fi), unless NULL, is one right-hand side that takes the forward
 * substitution L y = b as the columns are done (fb_csband_solve's steps in its order), which
 * fb_csband_back then finishes. Returns the 1-based index of a zero pivot, else 0. Without
 * pivoting it may be inaccurate where the pivoted LU is not: check a residual. */
int fb_csband_factor(int n, int kd, const int* km, const double* are, const double* aim, double* re,
                     double* im, double* fr, double* fi);

/* The rest of one right-hand side's solve after fb_csband_factor took its forward substitution:
 * D z = y, then L^T x = z, in place. */
void fb_csband_back(int n, int kd, const int* km, const double* re, const double* im, double* br,
                    double* bi);

/* The envelope of a symmetric band's L D L^T from the matrix's own: km[j] on entry the rows below
 * the diagonal of column j of the matrix that may be non-zero, on return those of the factor
 * (the largest j + km[j] of the columns up to j, less j). */
void fb_csband_envelope(int n, int* km);

/* Solves after fb_csband_factor (its envelope km), the right-hand sides held as fb_cband_solve
 * holds them. */
void fb_csband_solve(int n, int kd, const int* km, const double* re, const double* im, int nrhs,
                     double* br, double* bi);

#endif
