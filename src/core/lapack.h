/* The LAPACK (Fortran) routines the library calls: the beam's band Cholesky factor and solves
 * (dpbtrf, dpbtrs) and generalised band eigenproblem (dsbgvx), the bridge's modes' band LU
 * (dgbtrf, dgbtrs), machine constants (dlamch), and the radiation state-space fit's QR, triangular
 * solve, eigenvalues and constrained least squares (dgeqrf, dormqr, dtrtrs, dgeev, dgglse,
 * dsyev). Called through the Fortran interface with the hidden lengths of the character
 * arguments passed explicitly (gfortran's convention: one size_t per character argument, at the
 * end), so that no LAPACKE is needed. Private; the one copy of these prototypes. */
#ifndef FREEBOARD_LAPACK_H
#define FREEBOARD_LAPACK_H

#include <stddef.h>

extern void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab,
                    int* info, size_t uplo_len);
extern void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs,
                    const double* ab, const int* ldab, double* b, const int* ldb, int* info,
                    size_t uplo_len);
extern void dsbgvx_(const char* jobz, const char* range, const char* uplo, const int* n,
                    const int* ka, const int* kb, double* ab, const int* ldab, double* bb,
                    const int* ldbb, double* q, const int* ldq, const double* vl, const double* vu,
                    const int* il, const int* iu, const double* abstol, int* m, double* w,
                    double* z, const int* ldz, double* work, int* iwork, int* ifail, int* info,
                    size_t jobz_len, size_t range_len, size_t uplo_len);
extern void dgbtrf_(const int* m, const int* n, const int* kl, const int* ku, double* ab,
                    const int* ldab, int* ipiv, int* info);
extern void dgbtrs_(const char* trans, const int* n, const int* kl, const int* ku, const int* nrhs,
                    const double* ab, const int* ldab, const int* ipiv, double* b, const int* ldb,
                    int* info, size_t trans_len);
extern double dlamch_(const char* cmach, size_t cmach_len);
extern void dgeqrf_(const int* m, const int* n, double* a, const int* lda, double* tau,
                    double* work, const int* lwork, int* info);
extern void dormqr_(const char* side, const char* trans, const int* m, const int* n, const int* k,
                    const double* a, const int* lda, const double* tau, double* c, const int* ldc,
                    double* work, const int* lwork, int* info, size_t side_len, size_t trans_len);
extern void dtrtrs_(const char* uplo, const char* trans, const char* diag, const int* n,
                    const int* nrhs, const double* a, const int* lda, double* b, const int* ldb,
                    int* info, size_t uplo_len, size_t trans_len, size_t diag_len);
extern void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
                   double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
                   double* work, const int* lwork, int* info, size_t jobvl_len, size_t jobvr_len);
extern void dgglse_(const int* m, const int* n, const int* p, double* a, const int* lda, double* b,
                    const int* ldb, double* c, double* d, double* x, double* work, const int* lwork,
                    int* info);
extern void dsyev_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda,
                   double* w, double* work, const int* lwork, int* info, size_t jobz_len,
                   size_t uplo_len);

#endif
