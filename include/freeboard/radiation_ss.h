/* The radiation memory as a linear state-space model instead of a convolution: per pair of
 * degrees of freedom a low-order rational fit of the radiation transfer function
 *   K_ij(jw) = B_ij(w) + i w (A_ij(w) - A_inf,ij)
 * (the Fourier transform of the retardation function K_ij(t) of hydro.h), found by vector
 * fitting in the frequency domain (Gustavsen and Semlyen 1999; the identification of radiation
 * models of Perez and Fossen 2009), and its exact discretisation over a time step for
 * velocities linear in the step (docs/theory.md, "State-space radiation memory").
 *
 * A fitted pair is K^_ij(s) = sum_m r_m / (s - p_m) over its poles (conjugate pairs together):
 * strictly proper (relative degree >= 1), K^_ij(0) = 0 imposed, every pole in Re p < 0. Units
 * those of B [N s/m, N s, N m s]; s in rad/s; body frame, dofs surge .. yaw (0..5).
 */
#ifndef FREEBOARD_RADIATION_SS_H
#define FREEBOARD_RADIATION_SS_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/hydro.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** How the fits are made (case keys hydro.state_space.*). */
typedef struct fbStateSpaceDef {
    double tolerance; /* largest accepted error e_ij of a pair, (0, 1); default 0.02 */
    int max_order;    /* most poles of a pair, 2..30; default 10 */
    double length;    /* reference length L [m] comparing rotations with translations: a
                         diagonal pair is dropped (with its row and column) when
                         ||K_ii|| / L^(2 r_i) < 1e-3 max_k ||K_kk|| / L^(2 r_k), r = 0 for a
                         translation, 1 for a rotation; 0 (the default): never dropped */
    int threads;      /* threads the pairs are fitted in, 1..8 (default 1); the fit is the same
                         for any number */
} fbStateSpaceDef;

/** The defaults: tolerance 0.02, max_order 10, length 0. */
FB_API fbStateSpaceDef fb_state_space_def_default(void);

/** What became of a pair (i, j) of the memory. */
typedef enum fbRadiationPairKind {
    FB_SS_FITTED = 0,      /* a state-space model of its order */
    FB_SS_CONVOLUTION = 1, /* missed the tolerance (or made the body non-passive): convolution */
    FB_SS_DROPPED = 2      /* ||K_ij|| < 1e-3 sqrt(||K_ii|| ||K_jj||), or a diagonal small by
                              fbStateSpaceDef.length (and its row and column): left out of both */
} fbRadiationPairKind;

/** One pair's fit. Arrays owned by the fbRadiationFit. */
typedef struct fbRadiationPair {
    int i, j;         /* the force's dof and the velocity's dof, 0..5 */
    int kind;         /* fbRadiationPairKind */
    int order;        /* poles of the model (counting both of a conjugate pair), the damping's
                         included; for a pair that fell back, of the best fit tried; 0 when
                         dropped. The fit itself has at most fbStateSpaceDef.max_order */
    int damping;      /* of those, the real poles of the damping added for passivity */
    double error;     /* e_ij = ||K^_ij(jw) - K_ij(jw)||_2 / max(||K_ii||, ||K_jj||) over the
                         table's frequencies (-1 when dropped) */
    double norm;      /* ||K_ij(jw)||_2 over the table's frequencies [N s/m ...] */
    int mode_count;   /* real poles plus conjugate pairs */
    double* pole;     /* mode_count x (re, im) [rad/s]: im > 0 stands for p and its conjugate */
    double* residue;  /* mode_count x (re, im) [N/m ...]: the residue at p (its conjugate at
                         conj p) */
    char reason[160]; /* why it fell back or was dropped ("" when fitted) */
} fbRadiationPair;

/** The fits of one body's radiation memory. Free with fb_radiation_fit_destroy. */
typedef struct fbRadiationFit {
    int pair_count;         /* pairs whose table entries are not all zero (free dofs only) */
    fbRadiationPair* pairs; /* pair_count */
    double A_inf[36];       /* the A_inf of the fitted K(jw) [kg ...] (given by the caller) */
    double A_inf_fit[36];   /* the fit's own estimate of A_inf (fitted pairs, else A_inf):
                               the least-squares constant a minimising
                               sum_k |K^(jw_k) - B(w_k) - i w_k (A(w_k) - a)|^2 */
    int passive;            /* 1 when the fitted 6x6 system's Hermitian part was positive
                               semi-definite (>= -1e-7 scaled) at every frequency of the check */
    double passivity_min;   /* its smallest eigenvalue over the check's grid, scaled by
                               diag(1 / sqrt(max_w Re K^_ii)) on both sides (dimensionless) */
    double passivity_w;     /* where [rad/s] */
    int grid_count;         /* frequencies of the check: log-spaced from w_min / 10 to 10 w_max,
                               and the table's */
} fbRadiationFit;

/** Fits the pairs (i, j) of free dofs (dofs[i] and dofs[j] nonzero; dofs NULL: all six) whose
 * K_ij(jw) = B_ij(w) + i w (A_ij(w) - A_inf[ij]) is not zero at every table frequency. Per
 * pair the lowest order 2..def->max_order whose error is at most def->tolerance is taken
 * (FB_SS_CONVOLUTION with the reason when none is); a pair below 1e-3 sqrt(||K_ii|| ||K_jj||)
 * is dropped; when a diagonal pair falls back its row and column do. A diagonal pair takes
 * the lowest order whose Re K^_ii(jw) >= 0 as well, when one meets the tolerance. The
 * passivity of each block of coupled fitted pairs is then checked on the grid; while a block
 * fails at its smallest eigenvalue lambda (scaled, at w_v), each of its diagonal pairs takes a
 * damping eps s / ((s + w_v / 2)(s + 2 w_v)), passive on its own, that lifts every eigenvalue
 * at w_v by 1.05 |lambda| (8 rounds at most); when the block is still not passive or a pair's
 * error then exceeds the tolerance, its pairs are fitted again to a tolerance four times
 * tighter and damped again (3 times at most); a block that still fails falls back to the
 * convolution with the reason. fbRadiationFit.passive is the check of the pairs left. A_inf [kg
 * ...] as used with the memory (fbMemory.A_inf). Returns FB_ERR_INVALID with a message for a bad
 * definition or table, FB_ERR_NOMEM, FB_ERR_NUMERIC when LAPACK fails. */
FB_API fbStatus fb_radiation_fit_create(const fbRadiation* radiation, const double A_inf[36],
                                        const int* dofs, const fbStateSpaceDef* def,
                                        fbRadiationFit** out, char* msg, size_t msg_size);

/** A deep copy of a fit (free with fb_radiation_fit_destroy). Returns FB_ERR_NOMEM. */
FB_API fbStatus fb_radiation_fit_copy(const fbRadiationFit* fit, fbRadiationFit** out);

/** Frees a fit. NULL is allowed. */
FB_API void fb_radiation_fit_destroy(fbRadiationFit* fit);

/** The fitted transfer function K^_ij(jw) of a pair at w [rad/s]: re, im [N s/m ...]. Zero for
 * a dropped pair; for one that fell back, its best fit tried. */
FB_API void fb_radiation_pair_eval(const fbRadiationPair* pair, double w, double* re, double* im);

/** The fitted kernel K^_ij(t) at t >= 0 [s] (the impulse response, [N/m ...] per s). */
FB_API double fb_radiation_pair_kernel(const fbRadiationPair* pair, double t);

/** The fitted pairs discretised at a step dt: opaque, immutable, shared by threads. */
typedef struct fbRadiationStep fbRadiationStep;

/** Discretises the fitted pairs (kind FB_SS_FITTED) of `fit` exactly at step dt [s] for a
 * velocity linear over each step: the state z of a mode p obeys z' = p z + v_j, and
 *   z_{n+1} = e^{p dt} z_n + g0 v_j(t_n) + g1 v_j(t_{n+1}),
 *   g1 = (e^{p dt} - 1 - p dt) / (p^2 dt), g0 = (e^{p dt} - 1) / p - g1,
 * the pair's force being sum_m Re(c_m z_m) (c = r, 2 r for a conjugate pair). Returns
 * FB_ERR_INVALID for dt <= 0, FB_ERR_NOMEM. Free with fb_radiation_step_destroy. */
FB_API fbStatus fb_radiation_step_create(const fbRadiationFit* fit, double dt,
                                         fbRadiationStep** out);

/** Frees a discretisation. NULL is allowed. */
FB_API void fb_radiation_step_destroy(fbRadiationStep* step);

/** The number of doubles of state (2 per mode: complex z); 0 when no pair is fitted. */
FB_API int fb_radiation_step_states(const fbRadiationStep* step);

/** D [N s/m ...], the force at t_{n+1} per unit velocity at t_{n+1}: sum over modes of
 * Re(c g1) at (i, j) (the instantaneous part, zero at pairs not fitted). */
FB_API void fb_radiation_step_instant(const fbRadiationStep* step, double D[36]);

/** The memory force's part at t_{n+1} known at t_n: out_i = sum Re(c (e^{p dt} z_n + g0
 * v_j(t_n))) [N, N m]; the whole memory term at t_{n+1} is out + D v(t_{n+1}) (the force on
 * the body is its negative). z: fb_radiation_step_states doubles; v: the velocities at t_n. */
FB_API void fb_radiation_step_history(const fbRadiationStep* step, const double* z,
                                      const double v[6], double out[6]);

/** Advances the states from t_n to t_{n+1} with the velocities v0 at t_n and v1 at t_{n+1}. */
FB_API void fb_radiation_step_advance(const fbRadiationStep* step, double* z, const double v0[6],
                                      const double v1[6]);

#ifdef __cplusplus
}
#endif

#endif
