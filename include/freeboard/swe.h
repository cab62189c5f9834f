/* The shallow-water deck-flow model (memo section 4; Greco & Lugni 2012): the 2-D shallow-water
 * equations for the water on the deck, in the deck-fixed moving frame, with inflow and outflow
 * over the deck edge as local dam-break (Riemann) problems. Same inputs and outputs as the cell
 * model of deck.h (fbDeckInput, fbDeckLoads), but with a state that evolves. See
 * docs/theory.md, "Shallow-water deck flow (memo section 4)".
 *
 * Frame: freeboard's body frame (frame.h): x across, y along the pontoon, z up, origin at the
 * plan centre in the still waterline; the deck lies at z = s0 (pontoon freeboard). Loads are
 * signed in that frame as in deck.h: Fz < 0 is downward, Mx about +x, My about +y.
 *
 * Model (fbSwe, immutable, shareable between threads and runs) and state (fbSweState: depth
 * and velocity per cell, the last input, the mass bookkeeping) are separate; fb_swe_advance
 * is a function from one state to another, so a host integrator may evaluate trial steps from
 * the same state as often as it likes. Nothing is allocated after creation.
 */
#ifndef FREEBOARD_SWE_H
#define FREEBOARD_SWE_H

#include <stddef.h>

#include <freeboard/deck.h>
#include <freeboard/export.h>
#include <freeboard/geometry.h>
#include <freeboard/status.h>
#include <freeboard/water.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Reconstruction of the cell states at the faces. */
typedef enum fbSweReconstruction {
    FB_SWE_FIRST_ORDER = 0, /**< piecewise constant (Godunov's first-order scheme) */
    FB_SWE_MUSCL_MINMOD = 1 /**< piecewise linear, minmod limiter (second order, the default) */
} fbSweReconstruction;

/** Time stepping of the sub-steps. */
typedef enum fbSweScheme {
    FB_SWE_HEUN = 0,   /**< Heun (SSP-RK2): two flux evaluations a sub-step */
    FB_SWE_HANCOCK = 1 /**< MUSCL-Hancock: the face values predicted half a sub-step ahead from
                            the cell's slopes, one flux evaluation a sub-step (the default) */
} fbSweScheme;

/** What the deck edge does. */
typedef enum fbSweEdge {
    FB_SWE_EDGE_OPEN = 0, /**< Greco's edge: inflow and outflow by local dam-break problems */
    FB_SWE_EDGE_WALL = 1  /**< a closed bulwark all round: no water crosses the edge */
} fbSweEdge;

/** Parameters of the shallow-water model. */
typedef struct fbSweDef {
    double dx;  /* target grid spacing [m], [0.01, 10]; default 0.5. The grid has
                   nx = ceil(B / dx) by ny = ceil(L / dx) cells of B / nx by L / ny. */
    double cfl; /* Courant number of the sub-steps [-], (0, 0.5]; default 0.45 (the
                   positivity bound of the second-order scheme is 0.5) */
    fbSweReconstruction reconstruction; /* default FB_SWE_MUSCL_MINMOD */
    fbSweScheme scheme;                 /* default FB_SWE_HANCOCK */
    fbSweEdge edge;                     /* default FB_SWE_EDGE_OPEN */
    double h_dry;     /* depth below which velocities are set to zero [m], [0, 0.1]; default
                         1e-6 */
    double h_film;    /* depth up to which a cell counts as dry [m], [h_dry, 0.1]; default 1e-3.
                         Films this thin are left in place (their water stays counted) until
                         deeper water comes within two cells: a drained deck costs nothing. */
    double phi_min;   /* cut cells: a cell with less than this fraction of its area as deck is
                         absorbed into its neighbour [-], [0, 0.9]; default 0.2 */
    double g_floor;   /* floor of the effective vertical gravity in the flow equations, as a
                         fraction of g [-], (0, 1]; default 0.05 (docs/theory.md) */
    int max_substeps; /* most sub-steps in one host step, >= 1; default 100000 */
} fbSweDef;

/** dx 0.5 m, CFL 0.45, MUSCL with minmod, open edges, h_dry 1e-6 m, h_film 1e-3 m, phi_min 0.2,
 * g_floor 0.05, at most 100000 sub-steps per host step. */
FB_API fbSweDef fb_swe_def_default(void);

/** Extra inputs the cell model does not need: the in-plane acceleration of the body origin,
 * in the body frame. fbDeckInput carries heave, roll and pitch and their accelerations. */
typedef struct fbSweInput {
    double acc_surge; /* eta1dd, acceleration of the body origin along body x [m/s^2] */
    double acc_sway;  /* eta2dd, along body y [m/s^2] */
} fbSweInput;

/** The shallow-water model: grid, masks, edge faces, probes, parameters. Immutable. */
typedef struct fbSwe fbSwe;

/** The evolving state: depth and velocity per cell, the last input, the bookkeeping. */
typedef struct fbSweState fbSweState;

/** Builds the model for a pontoon: a Cartesian grid over the plan, masked by the plan shape and
 * the columns (walls). `model` supplies alpha and nu (constant, or memo Tables 1-2 by the
 * region of each edge probe). All pointers must be non-NULL except msg. Returns FB_OK,
 * FB_ERR_INVALID with a sentence in msg for a bad definition, or FB_ERR_NOMEM. Free with
 * fb_swe_destroy. */
FB_API fbStatus fb_swe_create(const fbPontoonDef* pontoon, const fbSweDef* def,
                              const fbDeckModelDef* model, const fbWaterDef* water, fbSwe** out,
                              char* msg, size_t msg_size);

/** Frees a model. NULL is allowed. */
FB_API void fb_swe_destroy(fbSwe* swe);

/** The grid cells (owned by the model): centres, deck and bottom areas, in the numbering of
 * fbCells (row by row, x fastest). */
FB_API const fbCells* fb_swe_cells(const fbSwe* swe);

/** Number of probe points: the points at which the host supplies the incident elevation. */
FB_API int fb_swe_probe_count(const fbSwe* swe);

/** Writes the body-frame coordinates [m] of the probes into x and y (probe_count values each).
 * The probes are the midpoints of the grid faces on the deck edge (none with
 * FB_SWE_EDGE_WALL): zeta[k] of fbDeckInput is the incident (undisturbed) elevation [m] at
 * probe k. The model multiplies it by alpha nu of the probe's region (eq. 3). */
FB_API void fb_swe_probes(const fbSwe* swe, double* x, double* y);

/** Number of fluid cells (cells that carry water) and the total deck area they represent
 * [m^2] (absorbed cut cells included; equals the deck area of the plan less the columns). */
FB_API int fb_swe_fluid_cells(const fbSwe* swe);
FB_API double fb_swe_deck_area(const fbSwe* swe);

/** Sum of the edge-face apertures [m]: the length of deck edge through which water can cross
 * (compare with the plan's perimeter). */
FB_API double fb_swe_edge_length(const fbSwe* swe);

/** A dry deck at rest, at time 0, with no previous input. NULL if out of memory. */
FB_API fbSweState* fb_swe_state_create(const fbSwe* swe);

/** Copies a state made for the same model (cheap: a few arrays). */
FB_API void fb_swe_state_copy(fbSweState* dst, const fbSweState* src);

/** Frees a state. NULL is allowed. */
FB_API void fb_swe_state_destroy(fbSweState* state);

/** Sets the water on deck: depth h [m] and velocities u, v [m/s] per cell (fbCells numbering;
 * u, v may be NULL for rest; values on non-fluid cells are ignored). Resets the bookkeeping
 * (inflow, outflow) to zero and forgets the previous input. */
FB_API void fb_swe_state_set(const fbSwe* swe, fbSweState* state, const double* h, const double* u,
                             const double* v);

/** Reads the water on deck: depth [m] and velocities [m/s] per cell (any may be NULL). */
FB_API void fb_swe_state_get(const fbSwe* swe, const fbSweState* state, double* h, double* u,
                             double* v);

/** Mass bookkeeping [kg]: water on deck now, cumulative inflow and outflow over the edge since
 * the state was created or set. water(now) - water(start) = inflow - outflow to rounding.
 * Any pointer may be NULL. */
FB_API void fb_swe_state_mass(const fbSwe* swe, const fbSweState* state, double* water,
                              double* inflow, double* outflow);

/** Counters of a state: `substeps` taken since creation, `floored` sub-steps in which
 * g + zdd of the deck centre fell below g_floor g, `rejected` sub-steps redone with half the
 * step to keep depths positive. Any pointer may be NULL. Time [s] of the state in `t`. */
FB_API void fb_swe_state_counters(const fbSweState* state, double* t, long* substeps, long* floored,
                                  long* rejected);

/** Advances `from` over the host step dt [s] (> 0) to `to` (may be the same object as from)
 * and writes the loads at the end of the step into `out` (may be NULL).
 *
 * `in` is the input at the end of the step: probe elevations (zeta, probe_count values),
 * heave/roll/pitch and their accelerations. Over the step the model interpolates linearly
 * between the input of the previous advance (stored in `from`) and `in`; after create or
 * state_set it holds `in` constant. Sub-steps follow the CFL condition.
 *
 * Loads (same meaning and signs as fb_deck_loads): Fz = -sum rho (g + zdd_p,i) h_i A_i over
 * wet fluid cells with g + zdd_p,i >= 0 (others counted in cut_cells), Mx = sum y_i Fz_i,
 * My = -sum x_i Fz_i; H_max the largest depth; wet_cells the fluid cells with h > h_film;
 * chi_max the largest upwell alpha nu zeta - z_p over the probes (eq. 3); mass and moments
 * from the cell centres; inertia = sum rho h_i A_i r_i r_i^T as in deck.h; tangent: the
 * quasi-static free-surface stiffness at fixed water volume (docs/theory.md): row and column
 * of Fz zero, K_jk = rho sum (g + zdd_i) A_i (r_ij - rbar_j)(r_ik - rbar_k) over wet cells.
 * The restoring correction dFz, dMx, dMy and corr_tangent, clearance_min, submerged_cells and
 * emerged_cells are geometry only and computed over the grid cells exactly as fb_deck_loads
 * does (the host should apply them, or its own, exactly once). Never allocates; `from` is not
 * modified (unless it is `to`), so trial steps from one state give identical results.
 * Returns FB_OK; FB_ERR_INVALID for dt <= 0 or not finite; FB_ERR_NUMERIC when the sub-step
 * limit is exceeded or a value turns non-finite (`to` then holds a partial step: discard it). */
FB_API fbStatus fb_swe_advance(const fbSwe* swe, const fbSweState* from, double dt,
                               const fbDeckInput* in, fbDeckLoads* out, fbSweState* to);

/** fb_swe_advance with the in-plane accelerations of `extra` (may be NULL: zero). */
FB_API fbStatus fb_swe_advance_ex(const fbSwe* swe, const fbSweState* from, double dt,
                                  const fbDeckInput* in, const fbSweInput* extra, fbDeckLoads* out,
                                  fbSweState* to);

/** The loads of a state for an input, without advancing (as at the end of fb_swe_advance). */
FB_API void fb_swe_loads(const fbSwe* swe, const fbSweState* state, const fbDeckInput* in,
                         fbDeckLoads* out);

/* ---- 1-D dam break: verification problems ---------------------------------------------- */

/** Runs the deck solver (same fluxes, reconstruction, wet/dry treatment and sub-steps) on the
 * 1-D dam break: a flat channel x in [-length/2, length/2] with walls at both ends, depth h0
 * [m] (> 0) for x < 0 and h1 [m] (>= 0, 0 = dry bed) for x > 0, at rest at t = 0, on a grid of
 * n = round(length / dx) cells, to time t [s] (>= 0) under gravity [m/s^2] (> 0). The result
 * equals the infinite problem while t < length / (4 sqrt(gravity h0)). `def` may be NULL
 * (defaults; its dx is ignored). Writes the cell count to *n and allocates *x, *h, *u
 * (cell centres [m], depth [m], velocity [m/s]; the caller frees them with free()). Returns
 * FB_ERR_INVALID with a message for bad arguments, FB_ERR_NOMEM, FB_ERR_NUMERIC. */
FB_API fbStatus fb_swe_dambreak(double h0, double h1, double length, double dx, double t,
                                double gravity, const fbSweDef* def, int* n, double** x, double** h,
                                double** u, char* msg, size_t msg_size);

/** Ritter's dry-bed dam break (reservoir h0 [m] on x < 0 at t = 0): depth [m] and velocity
 * [m/s] at x [m] and t [s] > 0. h = h0 for x < -c0 t; h = (2 c0 - x/t)^2 / (9 g) and
 * u = 2/3 (c0 + x/t) for -c0 t <= x <= 2 c0 t; dry beyond, c0 = sqrt(g h0). u may be NULL. */
FB_API double fb_swe_ritter(double h0, double x, double t, double gravity, double* u);

/** Stoker's wet-bed dam break (h0 > h1 > 0, both at rest): depth [m] and velocity [m/s] at x
 * [m] and t [s] > 0: rarefaction, constant middle state, bore. The middle state is solved to
 * rounding by Newton iteration. With h1 = 0 it returns Ritter's solution. u may be NULL. */
FB_API double fb_swe_stoker(double h0, double h1, double x, double t, double gravity, double* u);

/** The exact solution of the shallow-water Riemann problem (flat bed, dry states allowed):
 * left (hl, ul), right (hr, ur), sampled at s = x / t [m/s]. Returns the depth [m]; the
 * velocity [m/s] in *u (may be NULL). */
FB_API double fb_swe_riemann(double hl, double ul, double hr, double ur, double s, double gravity,
                             double* u);

#ifdef __cplusplus
}
#endif

#endif
