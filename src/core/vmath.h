/* Vector math for the hot loops (private): cosines and sines of many angles at once. */
#ifndef FREEBOARD_VMATH_H
#define FREEBOARD_VMATH_H

#include <stddef.h>

/* c[i] = cos(x[i]), s[i] = sin(x[i]) for i < n. With GCC on glibc the loops are vectorised
 * through glibc's vector math library (libmvec, within 4 ulp); elsewhere libm one by one. The
 * arrays do not overlap. */
void fb_cos_sin(const double* x, size_t n, double* c, double* s);

#endif
