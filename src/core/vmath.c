/* Vector math (vmath.h). CMake compiles this file alone with -O3 -ffast-math -fopenmp-simd when
 * GCC targets glibc: glibc's <math.h> then declares the vector variants of cos and sin
 * (libmvec), which the simd loops below call two or four angles at a time. Nothing else is
 * compiled so, and the library is not linked with -ffast-math (no flush-to-zero for the
 * process). */
#include "vmath.h"

#include <math.h>

/* The loops' simd pragma only where the build asks for it (elsewhere it would be an unknown
 * pragma). */
#ifdef FB_VMATH_SIMD
#define SIMD_LOOP _Pragma("omp simd")
#else
#define SIMD_LOOP
#endif

void fb_cos_sin(const double* restrict x, size_t n, double* restrict c, double* restrict s) {
    /* Two loops: one over both would become scalar sincos calls. */
    SIMD_LOOP
    for (size_t i = 0; i < n; ++i) {
        c[i] = cos(x[i]);
    }
    SIMD_LOOP
    for (size_t i = 0; i < n; ++i) {
        s[i] = sin(x[i]);
    }
}
