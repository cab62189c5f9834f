/* WAMIT numeric output (v6/v7): the readers of `.1` (added mass, damping), `.3` (excitation),
 * `.hst` (hydrostatics), `.mmx` (mass), and of the run inputs `.pot` (XBODY, depth), `.frc` (VCG)
 * and `.cfg` (IPEROUT), for one body.
 *
 * WAMIT writes nondimensional values (L = ULEN, rho, g, wave amplitude A):
 *   A_ij = Abar rho L^k, B_ij = Bbar rho w L^k, k = 3 (i, j <= 3), 4 (mixed), 5 (i, j >= 4);
 *   X_i = Xbar rho g A L^m, m = 2 (forces), 3 (moments);
 *   C_ij = Cbar rho g L^k, k = 2 (i, j <= 3), 3 (mixed), 4 (i, j >= 4);
 *   M_ij = Mbar rho L^k as for A.
 * Files may start with one title line (NUMHDR = 1, as the shared samples); blank lines are
 * skipped. With IPEROUT = 1 (WAMIT's default, the only form with special rows) the first column
 * is the period [s]: PER < 0 is the zero frequency and PER = 0 the infinite frequency (A only).
 * IPEROUT = 2 (w [rad/s]) and 3 (KL = w^2 L / g) are converted; 4 (finite-depth wavenumber) is
 * refused. Missing (i, j) entries are zero (WAMIT omits negligible ones); an entry given twice
 * is an error. Errors are "name:line: sentence".
 *
 * The in-memory parsers give the data as WAMIT has it: about WAMIT's body origin, in WAMIT's
 * body axes, excitation phase relative to the incident wave at WAMIT's global origin.
 * fb_wamit_load also moves everything to freeboard's body reference point. WAMIT's axes are
 * taken to be parallel to freeboard's body axes (x across the pontoon, y along it, z up): a
 * model meshed with x along the long axis must be rotated first (not done here).
 */
#ifndef FREEBOARD_WAMIT_H
#define FREEBOARD_WAMIT_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/hydro.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** What a `.mmx` file says, dimensional (lengths times ULEN). */
typedef struct fbWamitMass {
    double g;         /* gravity WAMIT used [m/s^2] ("Gravity:") */
    double ulen;      /* WAMIT's length scale ULEN [m] ("Length scale:") */
    double volume[3]; /* VOLX, VOLY, VOLZ [m^3] */
    double cb[3];     /* centre of buoyancy about WAMIT's body origin [m] */
    double cg[3];     /* centre of gravity about WAMIT's body origin [m] */
    double M[36];     /* mass matrix about WAMIT's body origin [kg, kg m, kg m^2] */
} fbWamitMass;

/** Parses a `.1` file from memory (need not be zero-terminated) into `out` (dimensional, WAMIT's
 * origin and axes). iperout: 1, 2 or 3 (see above); rho [kg/m^3], g [m/s^2], ulen [m] > 0.
 * Needs at least one positive frequency. Returns FB_ERR_PARSE with "name:line: sentence",
 * FB_ERR_INVALID, FB_ERR_UNSUPPORTED (IPEROUT 4 and others) or FB_ERR_NOMEM; on error `out` is
 * left empty. Free with fb_radiation_free. */
FB_API fbStatus fb_wamit_parse_1(const char* text, size_t length, const char* name, int iperout,
                                 double rho, double g, double ulen, fbRadiation* out, char* msg,
                                 size_t msg_size);

/** Parses a `.3` file (PER BETA I |X| phase Re Im; BETA [deg] the direction the waves travel
 * towards, in WAMIT's axes) into `out`: X [N/m, N m/m] per unit amplitude, F = Re[X A e^{i w t}]
 * for the wave A cos(w t - k (x cos b + y sin b)) (phase at WAMIT's global origin), headings in
 * radians. Zero-frequency rows (PER < 0) are kept at w = 0, infinite-frequency rows (PER = 0)
 * skipped. |X| must agree with Re, Im (a check of the columns). Errors as fb_wamit_parse_1.
 * Free with fb_excitation_free. */
FB_API fbStatus fb_wamit_parse_3(const char* text, size_t length, const char* name, int iperout,
                                 double rho, double g, double ulen, fbExcitation* out, char* msg,
                                 size_t msg_size);

/** Parses a `.hst` file (I J Cbar) into C [N/m, N, N m] about WAMIT's body origin. Errors as
 * fb_wamit_parse_1. */
FB_API fbStatus fb_wamit_parse_hst(const char* text, size_t length, const char* name, double rho,
                                   double g, double ulen, double C[36], char* msg, size_t msg_size);

/** Parses a `.mmx` file (one body): gravity and length scale, volumes, centres and the
 * normalised mass matrix MASS(I,J)/RHO. ulen [m] scales the values; ulen <= 0 takes the file's.
 * Errors as fb_wamit_parse_1 (no mass matrix rows, NBODY > 1). */
FB_API fbStatus fb_wamit_parse_mmx(const char* text, size_t length, const char* name, double rho,
                                   double ulen, fbWamitMass* out, char* msg, size_t msg_size);

/** Reads prefix.1 and prefix.hst (required), and prefix.3, prefix.mmx, prefix.pot, prefix.frc,
 * prefix.cfg where present, and moves the data to freeboard's body reference point.
 * rho [kg/m^3] > 0. g [m/s^2] and ulen [m]: WAMIT's values (the nondimensional data were made
 * with them); <= 0 takes them from prefix.mmx, and a value that disagrees with the .mmx by more
 * than 1e-6 relative is refused. origin: the WAMIT body origin's position in freeboard's body
 * frame [m], or NULL to take XBODY(1-3) from prefix.pot (then WAMIT's global frame is
 * freeboard's body frame; refused without a .pot, or when XBODY(4) is not 0).
 * Moving: r = -origin; A, B, A_inf, A_zero and M by fb_matrix_move, X by fb_load_move and the
 * phase reference from WAMIT's global origin (origin - XBODY) to the body-frame origin by
 * X e^{-i k (p . d)} (k from the .pot's depth); C by fb_stiffness_move with f0 = 0 (the .hst is
 * for a freely floating body whose weight, at WAMIT's VCG, balances its buoyancy). The .hst
 * already holds the weight term for WAMIT's VCG: never add metacentric or weight terms again
 * (see fb_stiffness_weight to change the centre of gravity). Returns FB_ERR_IO for a missing
 * required file, FB_ERR_PARSE "file:line: sentence", FB_ERR_INVALID, FB_ERR_UNSUPPORTED,
 * FB_ERR_NOMEM; on error `out` is left empty. */
FB_API fbStatus fb_wamit_load(const char* prefix, double rho, double g, double ulen,
                              const double origin[3], fbWamitData* out, char* msg, size_t msg_size);

/** Frees the arrays of the data (the struct itself is the caller's). */
FB_API void fb_wamit_free(fbWamitData* data);

#ifdef __cplusplus
}
#endif

#endif
