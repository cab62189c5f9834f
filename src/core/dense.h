/* Small dense matrices (row-major): the congruence Q^T A Q that carries a matrix from one set of
 * dofs to another (a rigid link's map, an element's rotation, a pontoon's axes). Private; inline,
 * the one copy of the loops the beam's assembly and the bridge's blocks use. */
#ifndef FREEBOARD_DENSE_H
#define FREEBOARD_DENSE_H

/* out = Q^T A Q for n x n matrices; work holds n x n values (A Q). Each entry's sum runs over k
 * in order, so the result is the same wherever it is called. out may not be A, Q or work. */
static inline void fb_dense_congruence(int n, const double* Q, const double* A, double* out,
                                       double* work) {
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            double v = 0.0;
            for (int k = 0; k < n; ++k) {
                v += A[n * i + k] * Q[n * k + j];
            }
            work[n * i + j] = v;
        }
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            double v = 0.0;
            for (int k = 0; k < n; ++k) {
                v += Q[n * k + i] * work[n * k + j];
            }
            out[n * i + j] = v;
        }
    }
}

#endif
