/* Natural modes of a floating bridge with the pontoons' hydrodynamic added mass: constant, the
 * infinite-frequency A_inf, A(w) at one frequency, or A(w) iterated to each mode's own frequency
 * (docs/theory.md, "Bridge modes and the added mass").
 *
 * The undamped modes solve K phi = w^2 (M0 + sum_b Q_b^T A_b(w) Q_b) phi, with M0 the mass
 * without the frequency-dependent added mass (girder, columns, pontoon rigid-body mass), K the
 * stiffness (girder, hydrostatics, springs) and, for each body b, its added mass A_b(w) in its
 * body frame carried to the global frame at its node (Q_b = diag(R_b, R_b), R_b's rows the
 * body's axes). With A(w) iterated, mode i is the fixed point w_i^2 = lambda_i(w_i), lambda_i(w)
 * the i-th eigenvalue (by index, lowest first) of the linear problem with the added mass frozen
 * at w: solved per mode by a safeguarded secant iteration on g(w) = sqrt(lambda_i(w)) - w from
 * the start solution (A_inf where every table has it, else A at the table's highest
 * frequency), to a relative tolerance in period, with an iteration cap.
 *
 * The engine reads no file and prints nothing; the work memory is allocated inside each call.
 */
#ifndef FREEBOARD_BRIDGE_MODES_H
#define FREEBOARD_BRIDGE_MODES_H

#include <stddef.h>

#include <freeboard/beam.h>
#include <freeboard/bridge_sim.h>
#include <freeboard/export.h>
#include <freeboard/hydro.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Which added mass the bodies carry in the eigen-analysis. */
typedef enum fbModesAddedMass {
    FB_MODES_CONSTANT = 0, /**< none beyond the mass given (a constant added mass, such as the
                                case's hydro.added_mass, is already in it); no table is read */
    FB_MODES_INFINITE = 1, /**< each table's A_inf (needs has_A_inf) */
    FB_MODES_FIXED = 2,    /**< A(w) at one frequency, fbBridgeModesDef.frequency */
    FB_MODES_ITERATED = 3  /**< A(w_i) at each mode's own frequency w_i (fixed-point iteration) */
} fbModesAddedMass;

/** The name of a choice: "constant", "infinite", "fixed", "iterated". Static storage. */
FB_API const char* fb_bridge_modes_added_mass_name(fbModesAddedMass choice);

/** A body whose frequency-dependent added mass enters the modes. */
typedef struct fbModesBody {
    int node;                     /* the beam node the table refers to (its reference point) */
    double axes[9];               /* rows: the body's x, y, z axes in the global frame (unit,
                                     orthogonal); a body-frame matrix A becomes Q^T A Q */
    const fbRadiation* radiation; /* A(w) about the node in the body frame (not owned; B is not
                                     used: the modes are undamped) */
} fbModesBody;

/** How to solve. */
typedef struct fbBridgeModesDef {
    fbModesAddedMass added_mass; /* default FB_MODES_CONSTANT */
    double frequency;            /* with FB_MODES_FIXED: the frequency of A [rad/s], > 0 */
    double tolerance;            /* with FB_MODES_ITERATED: converged when the period at which
                                    A was evaluated, 2 pi / w_A, and the mode's period T with
                                    that A agree, |2 pi / w_A - T| / T <= tolerance [-];
                                    (0, 0.01]; default 1e-6 */
    int max_iterations;          /* with FB_MODES_ITERATED: eigenvalue solves per mode after the
                                    start solution, [1, 1000]; default 50 */
} fbBridgeModesDef;

/** The default: constant added mass, tolerance 1e-6, 50 iterations. */
FB_API fbBridgeModesDef fb_bridge_modes_def_default(void);

/** One mode and how it was found. */
typedef struct fbBridgeMode {
    fbBeamMode mode;    /* frequency, period, direction and energy shares, with the added mass
                           at omega_added */
    double omega_added; /* the frequency at which the added mass was evaluated [rad/s]: the
                           fixed point (within tolerance) when iterated, `frequency` when fixed,
                           INFINITY for A_inf, NaN for constant */
    double omega_start; /* with FB_MODES_ITERATED: this index's frequency in the start solution
                           [rad/s]; else equal to mode.omega */
    int iterations;     /* eigenvalue solves of the iteration (0 unless iterated) */
    int converged;      /* 1 when within tolerance (always 1 unless iterated) */
    double change;      /* the last |2 pi / omega_added - T| / T (0 unless iterated) */
    double mac_start;   /* modal assurance criterion (phi^T M phi_s)^2 / (phi^T M phi
                           phi_s^T M phi_s), with this mode's mass matrix M, between the shape and
                           the start solution's shape of the same index, [0, 1]: well below 1
                           the modes changed order in the iteration (1 unless iterated) */
    int outside_table;  /* 1 when omega_added lies outside the frequencies of a body's table
                           (A is then held at the nearest end, fb_radiation_at); 0 otherwise */
    double residual;    /* with FB_MODES_ITERATED: the shape's residual |K phi - lambda M phi| /
                           |K phi| reached by inverse iteration, accepted below 1e-8 or what the
                           eigenvalue solve can deliver (10 eps (|K| + lambda |M|) |phi| /
                           |K phi|) when that is more; 0 otherwise */
} fbBridgeMode;

/** The lowest `count` modes of the beam model with stiffness K and mass M0 (bands of the
 * finished model, not factored; M0 without the bodies' frequency-dependent added mass, M0 plus
 * every body's added mass positive definite) and `body_count` bodies (may be 0 with
 * FB_MODES_CONSTANT; bodies may be NULL then). modes (count entries) receives the modes, lowest
 * index first; shapes (may be NULL; n x count, mode r at shapes[n r]) the shapes as reduced
 * vectors, each normalised with its own mass matrix (phi^T M(omega_added) phi = 1). With
 * FB_MODES_ITERATED each mode is iterated by its index; a mode that does not converge within
 * max_iterations is returned with converged = 0 (not an error). Returns FB_ERR_INVALID with a
 * sentence in msg (may be NULL) for a bad definition, count outside [1, n], a body without a
 * table or with a bad node, A_inf missing with FB_MODES_INFINITE; FB_ERR_NUMERIC when LAPACK
 * fails (M not positive definite); FB_ERR_NOMEM. */
FB_API fbStatus fb_bridge_modes_solve(const fbBeam* beam, const fbBeamBand* K, const fbBeamBand* M0,
                                      int body_count, const fbModesBody* bodies,
                                      const fbBridgeModesDef* def, int count, fbBridgeMode* modes,
                                      double* shapes, char* msg, size_t msg_size);

/** fb_bridge_modes_solve on a bridge model: its stiffness, and its mass without the added mass
 * its pontoons were built with (fb_sim_added_mass of each pontoon, rotated to the global frame),
 * each pontoon a body at its body node with its heading's axes and the table `radiation` (one
 * pontoon type: every pontoon takes it; body frame, about the body origin; may be NULL with
 * FB_MODES_CONSTANT, which then uses the model's mass as it is). Shapes as fb_bridge_modes_solve
 * (fb_beam_dof_count values per mode). Errors as fb_bridge_modes_solve. */
FB_API fbStatus fb_bridge_modes(const fbBridgeSim* model, const fbRadiation* radiation,
                                const fbBridgeModesDef* def, int count, fbBridgeMode* modes,
                                double* shapes, char* msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif
