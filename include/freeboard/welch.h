/* Signal tools: the Welch estimate of a record's one-sided spectral density, its equivalent
 * degrees of freedom and the chi-square quantile of its confidence band. */
#ifndef FREEBOARD_WELCH_H
#define FREEBOARD_WELCH_H

#include <freeboard/export.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Welch estimate of the one-sided spectral density of a record x of n samples at step dt
 * [s]: Hann-windowed segments of `segment` samples (even, >= 8, <= n) overlapping by half,
 * mean removed per segment. Writes segment/2 + 1 frequencies w [rad/s] (k 2 pi / (segment dt))
 * and densities S [m^2 s/rad] (integrating S dw gives the variance). Returns the number of
 * segments averaged, or a negative fbStatus. */
FB_API int fb_welch(const double* x, long n, double dt, int segment, double* w, double* S);

/** Equivalent degrees of freedom of a Welch estimate with Hann windows at half overlap over
 * `segments` segments (Welch 1967: 2 K / (1 + 2 c^2), c = 0.1667 for K > 1). */
FB_API double fb_welch_dof(int segments);

/** Quantile of the chi-square distribution with `dof` degrees of freedom at probability p in
 * (0, 1) (Wilson-Hilferty; relative error below 1 % for dof >= 10). */
FB_API double fb_chi2_quantile(double dof, double p);

#ifdef __cplusplus
}
#endif

#endif
