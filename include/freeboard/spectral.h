/* The linear frequency-domain response of the time domain's baseline model (no deck loads), one
 * pontoon or a bridge, to the components of its own wave field, and Rice's statistics of the
 * freeboard's relative elevation (docs/theory.md, "The frequency domain").
 *
 * For every wave component j (frequency w_j, direction beta_j, complex amplitude a_j e^{i e_j})
 * the response Y_j of every linear channel solves
 *   [-w^2 (M + A(w) - A_inf) + i w (B + B(w) + B_eq) + C] X = F_exc + F_drag
 * (A(w) - A_inf and B(w) only with the radiation memory: the frequency domain of Cummins'
 * equation), the drag linearised stochastically on the relative velocity at mid-draft (B_eq and
 * F_drag = B_eq u from its standard deviation, about the mean with a current; iterated to a fixed
 * point). A channel's variance is sum_j |Y_j|^2 / 2; its one-sided density on the frequency axis
 * is that sum over the components at one frequency divided by the frequency's bin width. Built on
 * the components of fb_waves_create_grid this is the spectrum S_x(w) = sum_d |H(w, d)|^2 S(w)
 * D_d; built on the time domain's own components it gives the variances that run's record has
 * over one repeat period.
 *
 * The model is the one `freeboard simulate` builds (fb_sim_create / fb_bridge_sim_create with
 * its wave field): its mass, added mass, damping, stiffness, excitation (WAMIT or built in), the
 * pontoons' positions, headings and phases. Deck loads are left out whatever the model says.
 */
#ifndef FREEBOARD_SPECTRAL_H
#define FREEBOARD_SPECTRAL_H

#include <stddef.h>

#include <freeboard/bridge_sim.h>
#include <freeboard/case.h>
#include <freeboard/export.h>
#include <freeboard/sim.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** How the response is found. */
typedef struct fbSpectralDef {
    double tolerance;          /* the drag linearisation stops when no standard deviation of a
                                  relative velocity changes by more than this fraction [-];
                                  (0, 0.1]; default 1e-4 */
    int max_iterations;        /* of the linearisation, >= 1; default 200 */
    const double* sigma_start; /* NULL, or FB_SPECTRAL_SIGMAS values per pontoon: the standard
                                  deviations to start from (a neighbouring sea state's
                                  fbSpectralResult.sigma) */
    const double* amplitude;   /* NULL, or one factor per wave component multiplying its
                                  amplitude (a sea state's weights on a fixed set of unit
                                  components) */
    int refine;                /* fb_spectral_case: 1 (default) refines the frequency grid
                                  adaptively (docs/theory.md, "The directional sea"): the band
                                  is cut into 20 blocks, every interval split in three, and a
                                  block's intervals split again while that split changed some
                                  channel's m0 over the block by more than
                                  FB_SPECTRAL_REFINE_TOLERANCE times m0 times the block's share
                                  of the band (at most 16 rounds, 40000 frequencies); the
                                  linearisation held at the first grid's fixed point while
                                  refining, then the final grid's own fixed point found by
                                  defect correction (the first grid scaled to the refined one
                                  predicts it, a pass of the refined grid checks it); 0 keeps
                                  the uniform grid of fb_waves_create_grid */
    int fixed;                 /* 0 (default); 1: one pass with the linearisation of sigma_start
                                  as given (not scaled, not iterated; sigma_start required) */
    const double* sigma_scale; /* NULL, or FB_SPECTRAL_SIGMAS factors per pontoon multiplying
                                  the response's standard deviations before the linearisation
                                  compares and iterates them (a coarse grid's corrected to a
                                  finer one's: fb_spectral_case, docs/theory.md) */
    int coherent;              /* 0 (default): the variances of the components add (the
                                  expectation over random phases: the spectrum); 1: the
                                  components at one frequency add as complex amplitudes first
                                  (the variance one realisation of a repeating component set has
                                  over its repeat period: the time domain's own record) */
} fbSpectralDef;

/** Standard deviations per pontoon the drag linearisation iterates: the relative velocity at
 * mid-draft across (x) and along (y) [m/s], then the velocity of each dof [m/s, rad/s] (for the
 * quadratic damping); then the fluid's velocity at mid-draft across and along [m/s], by which a
 * start taken from another sea state is scaled (each relative velocity by its fluid velocity's
 * ratio, the dof velocities by the larger ratio). */
#define FB_SPECTRAL_SIGMAS 10

/** The adaptive grid's bound on the change of a channel's m0 over a block of the band when its
 * intervals are split in three, relative to the m0, per unit share of the band the block covers
 * [-]. The midpoint rule on a block's uniform intervals converges exponentially once the
 * block's structure is resolved, so the m0 are far closer than this (docs/theory.md). */
#define FB_SPECTRAL_REFINE_TOLERANCE 1e-2

/** The defaults: tolerance 1e-4, 200 iterations, no start, amplitudes as the model's, the grid
 * refined. */
FB_API fbSpectralDef fb_spectral_def_default(void);

/** Most characters of a channel name, terminating zero included. */
#define FB_SPECTRAL_NAME_MAX 32

/** One linear channel. */
typedef struct fbSpectralChannel {
    char name[FB_SPECTRAL_NAME_MAX]; /* as timeseries.csv names it ("eta3", "p03_eta3",
                                        "s02_My"); relative elevations "rel_007", "p03_rel_007" */
    double mean;                     /* the static response's value [SI] */
    double m[5];                     /* spectral moments m_n = sum_j w_j^n |Y_j|^2 / 2 [SI^2
                                        (rad/s)^n] */
} fbSpectralChannel;

/** The result. Arrays owned (fb_spectral_result_destroy). */
typedef struct fbSpectralResult {
    int frequency_count;         /* distinct frequencies of the components */
    double* w;                   /* those frequencies, increasing [rad/s] */
    double* dw;                  /* each one's bin width [rad/s]: half the distance to each
                                    neighbour (one frequency alone: 1) */
    int channel_count;           /* channels */
    fbSpectralChannel* channels; /* channel_count */
    double* S;                   /* densities, S[c * frequency_count + n] [SI^2 s/rad] */
    int pontoon_count;           /* 1 for one pontoon */
    int* cell_count;             /* per pontoon: deck cells */
    int* cell_channel;           /* per pontoon: the channel of its first cell's relative
                                    elevation alpha nu_c zeta_c - (eta3 + y_c eta4 - x_c eta5)
                                    (eq. 3 before the threshold); the others follow */
    double s0;                   /* the freeboard the elevations are compared with [m] */
    double* sigma;               /* FB_SPECTRAL_SIGMAS per pontoon: the linearisation's
                                    standard deviations at the fixed point */
    double* variance_w;          /* frequency_count x pontoon_count x FB_SPECTRAL_SIGMAS: each
                                    frequency's part of the variances of the last pass whose
                                    square roots are those standard deviations (before
                                    sigma_scale), the fluid's two included [SI^2] */
    double* pontoon_s;           /* fb_spectral_case on a bridge: each pontoon's arc length
                                    along the girder [m]; NULL otherwise */
    int iterations;              /* of the linearisation (1 without drag; fb_spectral_case: over
                                    all rounds of the grid's refinement) */
    double change;               /* its last relative change */
} fbSpectralResult;

/** The response of one pontoon's model, its alpha (model.alpha: the relative elevation is
 * alpha nu_c zeta_c - z_p, with the deck's nu per cell or per component). Channels: zeta, eta1..
 * eta6, eta3_acc, eta4_acc, eta5_acc, Fz_exc, then rel_001.. per cell (cell numbers from 1).
 * Held dofs stay zero. The shallow-water deck model is refused (FB_ERR_INVALID). Returns
 * FB_ERR_NUMERIC with a message when a frequency's system is singular or the linearisation does
 * not converge, FB_ERR_NOMEM. */
FB_API fbStatus fb_spectral_sim(const fbSim* sim, double alpha, const fbSpectralDef* def,
                                fbSpectralResult** out, char* msg, size_t msg_size);

/** The response of a bridge: one complex banded system per frequency (the bands of the beam model
 * with each pontoon's blocks: src/run/spectral_band.c). Channels: per pontoon pNN_zeta,
 * pNN_eta1..6; per girder station (stations, count; may be 0 and NULL) sNN_N, sNN_T, sNN_My,
 * sNN_Mz; then per pontoon its cells pNN_rel_CCC. Errors as fb_spectral_sim. */
FB_API fbStatus fb_spectral_bridge(const fbBridgeSim* model, double alpha,
                                   const fbBridgeStation* stations, int station_count,
                                   const fbSpectralDef* def, fbSpectralResult** out, char* msg,
                                   size_t msg_size);

/** Frees a result. NULL is allowed. */
FB_API void fb_spectral_result_destroy(fbSpectralResult* result);

/** The index of a channel by name, or -1. */
FB_API int fb_spectral_channel(const fbSpectralResult* result, const char* name);

/* ---- Cases (io: reads the case's files) ---------------------------------------------------- */

/** The frequency domain of a case: resolves it as `freeboard simulate` does (nu's period and
 * heading; a bridge's automatic values, each pontoon's heading for nu; the mass), reads its
 * spectrum tables and hydrodynamic files (relative to `case_path`'s directory; NULL: the current
 * one), builds the components of fb_waves_create_grid on `frequencies` frequencies and the
 * baseline model on them (fb_sim_create, or fb_bridge_sim_create with the girder stations of
 * bridge.force_stations, none: one at each pontoon), and solves it (fb_spectral_sim /
 * fb_spectral_bridge; `def` may be NULL: the defaults). `resolved` (may be NULL) receives the
 * resolved case. Returns the status with "key: sentence" in msg. */
FB_API fbStatus fb_spectral_case(const fbCaseDef* def, const char* case_path, int frequencies,
                                 const fbSpectralDef* sdef, fbSpectralResult** out,
                                 fbCaseDef* resolved, char* msg, size_t msg_size);

/** Called by fb_spectral_sea_states with case `index`'s result (valid during the call only).
 * Return non-zero to stop. */
typedef int (*fbSpectralCaseFn)(void* user, int index, const fbSpectralResult* result);

/** The frequency domain of `count` cases that differ in their waves only (the sea states of a
 * scatter diagram on one case), each result handed to `fn`. When the linear model does not depend
 * on the sea state (nu constant or per component, no CFD rule or coefficients file, WAMIT with
 * the radiation memory or at a given frequency, JONSWAP or Pierson-Moskowitz seas) it is built
 * once, on unit components (fb_waves_create_unit): `frequencies` midpoints of the union of the
 * cases' cut-off bands times the union of their directions, which each case weights by
 * a = sqrt(2 sum_s S_s(w) D_sd dw) (components of zero weight are skipped, and the weakest ones
 * that together carry at most 1 - waves.cutoff of its m0); otherwise each case
 * is built and solved as by fb_spectral_case. Each case's linearisation starts from the previous
 * one's fixed point. `reused` (may be NULL) receives 1 when the model was shared. */
FB_API fbStatus fb_spectral_sea_states(const fbCaseDef* cases, int count, const char* case_path,
                                       int frequencies, fbSpectralCaseFn fn, void* user,
                                       int* reused, char* msg, size_t msg_size);

/* ---- Statistics of a Gaussian process from its moments (pure functions) ------------------- */

/** Rice's expected rate of upcrossings of `level` by a stationary Gaussian process of mean mu
 * and moments m0, m2: nu+ = (1 / 2 pi) sqrt(m2 / m0) exp(-(level - mu)^2 / (2 m0)) [1/s]; 0 when
 * m0 = 0. */
FB_API double fb_rice_rate(double m0, double m2, double mu, double level);

/** Zero-upcrossing period T_z = 2 pi sqrt(m0 / m2) [s] (NaN when m2 = 0). */
FB_API double fb_spectral_tz(double m0, double m2);

/** The expected largest value over a duration T [s] by Davenport's peak factor:
 * mu + sqrt(m0) (sqrt(2 ln(nu0 T)) + 0.5772 / sqrt(2 ln(nu0 T))), nu0 = sqrt(m2 / m0) / 2 pi;
 * mu + sqrt(m0) sqrt(2 ln(nu0 T)) is not used below nu0 T = e (returns mu + sqrt(m0) then). */
FB_API double fb_spectral_expected_max(double m0, double m2, double mu, double duration);

#ifdef __cplusplus
}
#endif

#endif
