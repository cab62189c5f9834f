/* The wave field: sea states, spectra, their discretisation into components, and the incident
 * (undisturbed) elevation and particle kinematics at any point, by time step or by whole
 * records (FFT). See docs/theory.md, section "Waves".
 *
 * Frame: the global frame, x and y horizontal, z up from the mean water level. Directions are
 * the directions the waves travel towards, from +x towards +y. Phase convention (pinned):
 *   zeta(x, y, t) = r(t) sum_j a_j cos(w_j t - k_j (x cos b_j + y sin b_j) + e_j)
 * with r(t) the ramp: 0 before -T_ramp, 0.5 (1 - cos(pi (t + T_ramp) / T_ramp)) on
 * [-T_ramp, 0], 1 after.
 *
 * The model (fbWaves) is immutable once made and may be shared by threads; a field
 * (fbWaveField, the points where the waves are wanted with their scratch) belongs to one caller.
 */
#ifndef FREEBOARD_WAVES_H
#define FREEBOARD_WAVES_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/status.h>
#include <freeboard/welch.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The spectrum of a sea state. */
typedef enum fbSpectrum {
    FB_SPECTRUM_NONE = 0,    /**< still water: no components */
    FB_SPECTRUM_REGULAR = 1, /**< one regular wave of height hs and period tp */
    FB_SPECTRUM_JONSWAP = 2, /**< JONSWAP (DNV-RP-C205 3.5.5) */
    FB_SPECTRUM_PM = 3,      /**< Pierson-Moskowitz (JONSWAP with gamma 1) */
    FB_SPECTRUM_TABLE = 4,   /**< a tabulated S(w), linear between its points, zero outside */
    FB_SPECTRUM_SUM = 5      /**< the sum of the sea states in `components` */
} fbSpectrum;

/** Directional spreading. */
typedef enum fbSpreading {
    FB_SPREADING_NONE = 0,  /**< long-crested */
    FB_SPREADING_COS2S = 1, /**< cos-2s: D ~ cos^(2s)((th - th_p) / 2) over +-180 deg */
    FB_SPREADING_COSN = 2   /**< cos^n: D ~ cos^n(th - th_p) over +-90 deg */
} fbSpreading;

/** How the spreading is cut into directions. */
typedef enum fbDirectionRule {
    FB_DIRECTIONS_EQUAL_ENERGY = 0, /**< each direction carries 1/N of the energy */
    FB_DIRECTIONS_EQUAL_ANGLE = 1   /**< equal sectors, each weighted by its share of D */
} fbDirectionRule;

/** Amplitudes of the components. */
typedef enum fbAmplitudes {
    FB_AMPLITUDES_DETERMINISTIC = 0, /**< a = sqrt(2 S dw), random phases (as OrcaFlex) */
    FB_AMPLITUDES_RAYLEIGH = 1       /**< a Rayleigh-distributed with E[a^2] = 2 S dw */
} fbAmplitudes;

/** Kinematics above the mean water level. */
typedef enum fbStretching {
    FB_STRETCHING_VERTICAL = 0, /**< the values at z = 0 up to the surface */
    FB_STRETCHING_WHEELER = 1   /**< Wheeler: evaluated at z' = h (z - zeta) / (h + zeta) */
} fbStretching;

/** How the JONSWAP normalisation A_gamma is chosen. */
typedef enum fbAGamma {
    FB_AGAMMA_DNV = 0,  /**< A_gamma = 1 - 0.287 ln(gamma) (approximate: -0.9 % in m0 at 7) */
    FB_AGAMMA_EXACT = 1 /**< A_gamma such that 4 sqrt(m0) = Hs exactly (m0 over [0, inf)) */
} fbAGamma;

/** A tabulated spectrum: count points (w_i, S_i), w increasing strictly, S >= 0. */
typedef struct fbSpectrumTable {
    int count; /* number of points, >= 2 */
    double* w; /* angular frequency [rad/s], > 0, strictly increasing */
    double* S; /* one-sided spectral density [m^2 s/rad], >= 0 */
} fbSpectrumTable;

/** Longest spectrum file name kept, terminating zero included. */
#define FB_WAVE_PATH_MAX 256

/** Most sea states in a sum. */
#define FB_WAVE_MAX_SEA_STATES 8

/** gamma value that means DNV's rule from Tp / sqrt(Hs). */
#define FB_GAMMA_DNV 0.0

/** depth value that means deep water. */
#define FB_DEPTH_DEEP 0.0

/** One sea state. */
typedef struct fbSeaStateDef {
    fbSpectrum spectrum;       /* default FB_SPECTRUM_JONSWAP; in a sum: not NONE or SUM */
    double hs;                 /* significant wave height [m], >= 0 (regular: the height H);
                                  default 2.1 (the memo's 100-year sea) */
    double tp;                 /* peak period [s], > 0 (regular: the period); default 5.2 */
    double gamma;              /* JONSWAP peak enhancement [-], [1, 20], or FB_GAMMA_DNV (0) for
                                  DNV's rule: 5 for Tp/sqrt(Hs) <= 3.6, exp(5.75 - 1.15 Tp/sqrt(Hs))
                                  up to 5, 1 above; default 3.3 */
    double sigma_a;            /* JONSWAP width below the peak [-], (0, 1); default 0.07 */
    double sigma_b;            /* JONSWAP width above the peak [-], (0, 1); default 0.09 */
    fbAGamma a_gamma;          /* JONSWAP normalisation; default FB_AGAMMA_DNV */
    double direction;          /* mean direction the waves travel towards [deg], from +x towards
                                  +y; default 90 (along the default pontoon's long axis, +y) */
    double phase;              /* regular wave: phase e [deg] at the origin; default 0 */
    fbSpreading spreading;     /* default FB_SPREADING_NONE (long-crested) */
    double spreading_exponent; /* s of cos-2s or n of cos^n [-], (0, 1e6]; default 2 */
    char spectrum_file[FB_WAVE_PATH_MAX]; /* table: the CSV file (columns w,S), relative to the
                                             case file; read by fb_wave_tables_load */
    const fbSpectrumTable* table;         /* table: the points (not owned; NULL until loaded) */
} fbSeaStateDef;

/** The wave field's definition (`waves:` in a case file). */
typedef struct fbWaveDef {
    fbSeaStateDef sea;   /* the sea state (or, for a sum, only its `spectrum`) */
    int component_count; /* sum: number of sea states in `components`, 1..8 */
    fbSeaStateDef components[FB_WAVE_MAX_SEA_STATES]; /* sum: the sea states added */
    int directions;                 /* directions a spread sea is cut into, 1..721; default 15 */
    fbDirectionRule direction_rule; /* default FB_DIRECTIONS_EQUAL_ENERGY */
    fbAmplitudes amplitudes;        /* default FB_AMPLITUDES_DETERMINISTIC */
    double depth;                   /* water depth [m], > 0, or FB_DEPTH_DEEP (0); default deep */
    int seed;                /* of the pseudo-random phases (and amplitudes), >= 0; default 1 */
    double cutoff;           /* fraction of each sea state's m0 kept between the cut-off
                                frequencies [-], [0.9, 1); default 0.999 */
    double repeat_period;    /* T_rep [s]: components at w = m 2 pi / T_rep; 0 (default) chooses
                                the smallest whole number of seconds >= duration + ramp whose
                                only prime factors are 2, 3 and 5; a given value must be
                                >= duration + ramp */
    int scale_m0;            /* 1: amplitudes scaled so that the components' m0 equals the
                                target's m0 over [0, inf) exactly; default 0 */
    fbStretching stretching; /* default FB_STRETCHING_VERTICAL */
    double ramp;             /* build-up time T_ramp [s], >= 0; default 20 */
} fbWaveDef;

/** A sea state's defaults: JONSWAP Hs 2.1 m, Tp 5.2 s, gamma 3.3, sigma 0.07/0.09, towards
 * 90 deg, long-crested. */
FB_API fbSeaStateDef fb_sea_state_def_default(void);

/** The memo's 100-year sea state, long-crested, deterministic amplitudes, deep water, seed 1,
 * cut-off 99.9 % of m0, automatic repeat period, vertical stretching, 20 s ramp. */
FB_API fbWaveDef fb_wave_def_default(void);

/* ---- Formulas (pure functions) ---------------------------------------------------------- */

/** DNV's gamma from Tp [s] and Hs [m] (DNV-RP-C205 3.5.5.5). Hs = 0 gives 1. */
FB_API double fb_jonswap_gamma_dnv(double hs, double tp);

/** JONSWAP spectral density [m^2 s/rad] at w [rad/s] with A_gamma = a_gamma (pass
 * 1 - 0.287 ln(gamma) for DNV's). gamma = 1 and a_gamma = 1 is Pierson-Moskowitz. */
FB_API double fb_jonswap(double w, double hs, double tp, double gamma, double sigma_a,
                         double sigma_b, double a_gamma);

/** Wave number k [rad/m] of w [rad/s]: deep water (depth <= 0) k = w^2 / g, else the root of
 * w^2 = g k tanh(k h) by safeguarded Newton iteration to machine precision. */
FB_API double fb_wave_number(double w, double gravity, double depth);

/** Directional spreading density D(th) [1/rad] at th - th_p = dth [rad], normalised to
 * integrate to 1 over its support (cos-2s: +-pi, cos^n: +-pi/2). NONE gives 0. */
FB_API double fb_spreading_density(fbSpreading spreading, double exponent, double dth);

/** Cuts a spreading into `count` directions: offsets from the mean [rad] and weights summing to
 * 1. NONE (or count 1) gives one direction of weight 1. Returns FB_ERR_INVALID for a bad
 * exponent or count (1..721). */
FB_API fbStatus fb_spreading_directions(fbSpreading spreading, double exponent, int count,
                                        fbDirectionRule rule, double* offset, double* weight);

/* ---- The model ------------------------------------------------------------------------- */

/** The component set and the target spectrum: immutable once made. */
typedef struct fbWaves fbWaves;

/** The components: zeta = sum a_j cos(w_j t - k_j (x cos beta_j + y sin beta_j) + e_j).
 * Arrays owned by the model, count values each. */
typedef struct fbWaveComponents {
    int count;
    const double* a;    /* amplitude [m] */
    const double* w;    /* angular frequency [rad/s] */
    const double* k;    /* wave number [rad/m] */
    const double* beta; /* direction travelled towards [rad], from +x towards +y */
    const double* e;    /* phase [rad] */
} fbWaveComponents;

/** Builds the components of a definition for a simulation of [0, duration] [s] after a ramp
 * [s] (normally def->ramp), with gravity g [m/s^2]. Tabulated spectra must have been loaded
 * (fb_wave_tables_load). Returns FB_ERR_INVALID with a sentence in msg for bad input (negative
 * Hs or Tp, a regular wave steeper than H / lambda = 1/7, a given repeat period shorter than
 * duration + ramp, a table that is not loaded), FB_ERR_NOMEM. Free with fb_waves_destroy. */
FB_API fbStatus fb_waves_create(const fbWaveDef* def, double gravity, double duration, double ramp,
                                fbWaves** out, char* msg, size_t msg_size);

/** Frees a model. NULL is allowed. */
FB_API void fb_waves_destroy(fbWaves* waves);

/** The components (owned by the model). */
FB_API fbWaveComponents fb_waves_components(const fbWaves* waves);

/** Repeat period T_rep [s] of the component grid (components at w = m 2 pi / T_rep, regular
 * waves excepted), the ramp T_ramp [s] and the water depth [m] (0: deep). */
FB_API double fb_waves_repeat_period(const fbWaves* waves);
FB_API double fb_waves_ramp(const fbWaves* waves);
FB_API double fb_waves_depth(const fbWaves* waves);

/** The ramp factor r(t) [-] (see the top of this header). */
FB_API double fb_waves_ramp_factor(const fbWaves* waves, double t);

/** Cut-off band [rad/s] of the components: the union of each sea state's band that keeps
 * `cutoff` of its m0 (regular waves: their frequency). 0, 0 for still water. */
FB_API void fb_waves_band(const fbWaves* waves, double* w_lo, double* w_hi);

/** Largest time step [s] allowed: a quarter of the shortest component period (infinite for
 * still water). */
FB_API double fb_waves_max_dt(const fbWaves* waves);

/** The target (omnidirectional) spectral density S(w) [m^2 s/rad], summed over sea states.
 * Regular waves are lines and contribute nothing here (their moments are in the moments). */
FB_API double fb_waves_spectrum(const fbWaves* waves, double w);

/** Spectral moments m_n = int_{w_lo}^{w_hi} w^n S(w) dw [m^2 (rad/s)^n], n = 0..4, of the
 * target by numerical quadrature (composite 5-point Gauss-Legendre on 2000 log-spaced panels per
 * sea state, analytic w^-5 tail above 200 wp; relative error below 1e-10). w_hi may be
 * INFINITY: then m4 of a JONSWAP/PM is infinite. Regular waves add a^2/2 w^n if inside. */
FB_API void fb_waves_target_moments(const fbWaves* waves, double w_lo, double w_hi, double m[5]);

/** Moments of the component set: sum over w_j in [w_lo, w_hi] of a_j^2 / 2 w_j^n. */
FB_API void fb_waves_component_moments(const fbWaves* waves, double w_lo, double w_hi, double m[5]);

/** m0 of the component set before any scale_m0 scaling [m^2], and the target's m0 over
 * [0, inf) [m^2]; their ratio is the realised fraction reported. */
FB_API double fb_waves_m0_unscaled(const fbWaves* waves);
FB_API double fb_waves_m0_target(const fbWaves* waves);

/** Warnings about the definition (a sea steeper than Sp = 2 pi Hs / (g Tp^2) = 1/15), one
 * sentence a line, into buf (may be NULL). Returns the number of warnings. */
FB_API int fb_waves_warnings(const fbWaves* waves, char* buf, size_t size);

/** Number of FFT points T_rep / dt used by fb_wave_field_record for dt, or 0 when dt does not
 * divide the repeat period (within 1e-9 relative). */
FB_API long fb_waves_fft_size(const fbWaves* waves, double dt);

/** The memo's diffraction amplification per component (memo Tables 1-2, fb_nu_table in
 * deck.h) for n points of the given regions (fbRegion values, 0 side, 1 bow), for a pontoon
 * whose long axis points to `axis_deg` [deg, from +x towards +y]: nu[i * count + j] =
 * fb_nu_table(region[i], 2 pi / w_j, beta_j - axis). Returns the number of (point, component)
 * pairs taken from outside the table. */
FB_API long fb_waves_nu_per_component(const fbWaves* waves, int n, const unsigned char* region,
                                      double axis_deg, double* nu);

/* ---- The frequency domain ---------------------------------------------------------------- */

/** Components of unit amplitude and phase 0 at count given frequencies w [rad/s] (> 0) and
 * directions beta [rad] (travelled towards), with `def`'s sea states, band and target (as
 * fb_waves_create gives them) and no repeat period: the transfer functions of the frequency
 * domain, which a sea state then weights (fbSpectralDef.amplitude). Returns FB_ERR_INVALID (a
 * frequency not positive, a direction not finite, what fb_waves_create refuses), FB_ERR_NOMEM. */
FB_API fbStatus fb_waves_create_unit(const fbWaveDef* def, double gravity, double ramp, int count,
                                     const double* w, const double* beta, fbWaves** out, char* msg,
                                     size_t msg_size);

/** A component set for the frequency domain (freeboard spectral): the sea states of `def` with
 * their cut-off band [w_lo, w_hi] (fb_waves_band) and target spectrum as fb_waves_create gives
 * them, but components at the midpoints w_q = w_lo + (q + 1/2) dw, dw = (w_hi - w_lo) /
 * frequencies, of every direction of the time domain (the same offsets and weights D_d), with
 * amplitudes a = sqrt(2 S_s(w_q) D_d dw) whatever def->amplitudes says and phase 0; a regular
 * wave is its own component. The set has no repeat period (fb_waves_repeat_period is 0: its
 * channels are never synthesised by FFT). Returns FB_ERR_INVALID (frequencies outside 2 to
 * 100000, or what fb_waves_create refuses), FB_ERR_NOMEM. Free with fb_waves_destroy. */
FB_API fbStatus fb_waves_create_grid(const fbWaveDef* def, double gravity, double ramp,
                                     int frequencies, fbWaves** out, char* msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif
