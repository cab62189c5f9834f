/* What the wave model's files share (private to src/physics): one sea state as the model keeps
 * it, the model's and a field's structs, constants, and the sea state's spectrum and quadrature
 * (waves_spectrum.c) that building the model (waves.c) uses. */
#ifndef FREEBOARD_WAVES_PRIVATE_H
#define FREEBOARD_WAVES_PRIVATE_H

#include <fftw3.h>

#include <freeboard/wave_field.h>
#include <freeboard/waves.h>

#define PI 3.14159265358979323846
#define TWO_PI (2.0 * PI)
#define DEG (PI / 180.0)

/** Most directions a spread sea is cut into. */
#define MAX_DIRECTIONS FB_WAVES_MAX_DIRECTIONS

/** Panels of the spectral quadrature per sea state, and its range in units of wp. */
#define QUAD_PANELS 2000
#define QUAD_LO 0.1
#define QUAD_HI 200.0

/** Shortest automatic repeat period [s]. */
#define MIN_REPEAT 600.0

/** Five-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double gl_x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                               0.9061798459386640};
static const double gl_w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                               0.2369268850561891, 0.2369268850561891};

/** One sea state as the model keeps it: parameters resolved, table copied, quadrature panels. */

typedef struct SeaState {
    fbSpectrum spectrum;     /* REGULAR, JONSWAP, PM or TABLE */
    double hs, tp, wp;       /* [m], [s], 2 pi / tp [rad/s] */
    double gamma;            /* resolved (DNV's rule applied) */
    double sigma_a, sigma_b; /* JONSWAP widths */
    double A;                /* A_gamma used */
    double dir;              /* mean direction [rad] */
    double phase;            /* regular: phase [rad] */
    fbSpreading spreading;
    double exponent;
    int table_count;
    double* tw; /* table frequencies [rad/s] (owned) */
    double* tS; /* table densities [m^2 s/rad] (owned) */
    int panels; /* quadrature panels: edges[0..panels] */
    double* edges;
    double* cum;       /* m0 from edges[0] to edges[p] [m^2] */
    double tail_c;     /* JONSWAP/PM: S ~ tail_c w^-5 above edges[panels] */
    double m0;         /* over [0, inf) [m^2] */
    double w_lo, w_hi; /* cut-off band [rad/s] */
    double steepness;  /* Sp = 2 pi Hs / (g Tp^2) [-] */
} SeaState;

struct fbWaves {
    int count;
    double *a, *w, *k, *beta, *e; /* components */
    double g, depth, ramp, T_rep, dw;
    fbStretching stretching;
    int sea_count;
    SeaState seas[FB_WAVE_MAX_SEA_STATES];
    double w_lo, w_hi, w_max;
    double m0_unscaled, m0_target;
    double sp_max; /* largest irregular steepness */
    long m_max;    /* largest grid index */
};

struct fbWaveField {
    const fbWaves* waves;
    int n;
    double *x, *y;
    double* nu;      /* n * count, or NULL */
    double *Ar, *Ai; /* STEP: complex amplitude at each point, n * count */
    double *c, *s;   /* STEP: cos, sin of w_j t, count each */
    double *cb, *sb; /* cos and sin of beta_j, once (here, not in the model: only a field uses
                        them, and a long record has hundreds of thousands of components) */
    long* m;         /* grid index of each component, or -1 off the grid (grid_index) */
    /* Records: the transform of rec_M points, its input and output scratch, kept from call to
     * call so that a long record made block by block plans and allocates once. */
    long rec_M;
    fftw_plan rec_plan;
    fftw_complex* rec_X;
    double* rec_y;
};

/* One sea state's spectral density S(w) [m^2 s/rad], its quadrature panels (FB_ERR_NOMEM), its
 * n-th moment over [a, b], the frequency below which a fraction `target` of m0 lies, and what it
 * owns freed (waves_spectrum.c). */
double fb_waves_sea_density(const SeaState* s, double w);
fbStatus fb_waves_sea_quadrature(SeaState* s);
double fb_waves_sea_moment(const SeaState* s, int n, double a, double b);
double fb_waves_sea_quantile(const SeaState* s, double target);
void fb_waves_sea_free(SeaState* s);

/* Component j's index on the repeat period's frequency grid, or -1 off it (waves.c). */
long fb_waves_grid_index(const fbWaves* m, int j);

#endif
