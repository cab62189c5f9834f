/* Small numerical tools shared by modules: finite-difference second derivatives. */
#include <assert.h>
#include <stddef.h>

#include <freeboard/numeric.h>

/* Second derivative at t[1] of the quadratic through (t[0], f[0]), (t[1], f[1]), (t[2], f[2]):
 * the three-point formula for unequal steps,
 * f'' = 2 [h1 f2 - (h1 + h2) f1 + h2 f0] / (h1 h2 (h1 + h2)), h1 = t1 - t0, h2 = t2 - t1.
 * The quadratic's second derivative is constant, so this is its value at all three points. */
static double quadratic_d2(const double* t, const double* f) {
    double h1 = t[1] - t[0];
    double h2 = t[2] - t[1];
    return 2.0 * (h1 * f[2] - (h1 + h2) * f[1] + h2 * f[0]) / (h1 * h2 * (h1 + h2));
}

/* Second derivative at `x` of the cubic Lagrange interpolant through the four points
 * (t[0..3], f[0..3]). Each basis polynomial is L_j(x) = prod_{m != j} (x - t_m) / (t_j - t_m),
 * a product of three linear factors, so L_j''(x) = 2 sum_{m != j} (x - t_m) / prod_{m != j}
 * (t_j - t_m). Exact for cubics, second order for smooth f, valid for unequal steps. */
static double cubic_d2(const double* t, const double* f, double x) {
    double sum = 0.0;
    for (int j = 0; j < 4; j++) {
        double numerator = 0.0;
        double denominator = 1.0;
        for (int m = 0; m < 4; m++) {
            if (m == j) {
                continue;
            }
            numerator += x - t[m];
            denominator *= t[j] - t[m];
        }
        sum += f[j] * 2.0 * numerator / denominator;
    }
    return sum;
}

fbStatus fb_second_derivative(int n, const double* t, const double* f, double* out) {
    /* Check the arguments: a sample count, and strictly increasing times (this also refuses NaN).
     */
    if (n < 0) {
        return FB_ERR_INVALID;
    }
    if (n == 0) {
        return FB_OK;
    }
    assert(t != NULL && f != NULL && out != NULL);
    assert(out != f);
    for (int i = 1; i < n; i++) {
        if (!(t[i] > t[i - 1])) {
            return FB_ERR_INVALID;
        }
    }

    /* Too few points for any curvature: zeros. */
    if (n < 3) {
        for (int i = 0; i < n; i++) {
            out[i] = 0.0;
        }
        return FB_OK;
    }

    /* Three points: the quadratic through them, whose second derivative is one constant. */
    if (n == 3) {
        double d2 = quadratic_d2(t, f);
        out[0] = d2;
        out[1] = d2;
        out[2] = d2;
        return FB_OK;
    }

    /* Interior points: three-point central differences for unequal steps. */
    for (int i = 1; i < n - 1; i++) {
        out[i] = quadratic_d2(t + i - 1, f + i - 1);
    }

    /* Ends: the cubic through the four end points, differentiated at the end point. */
    out[0] = cubic_d2(t, f, t[0]);
    out[n - 1] = cubic_d2(t + n - 4, f + n - 4, t[n - 1]);
    return FB_OK;
}
