/* Time-domain simulation of a floating bridge: the girder's beam finite elements (beam.h) with N
 * pontoons, each the 6-DOF body of the single-pontoon solver (sim.h), in one banded system
 * (docs/theory.md, "The coupled bridge").
 *
 * Every pontoon keeps what the single-pontoon solver gives it (rigid-body mass, constant added
 * mass and damping or A_inf and the radiation memory, hydrostatics, springs, its own wave
 * channels at its global position and heading, drag, the water-on-deck load and restoring
 * correction resolved in the step); its 6x6
 * matrices and loads are rotated from its body frame to the global frame by its heading and act
 * at its body node. The girder has Rayleigh damping C = a M + b K of its own matrices. One wave
 * field for the whole bridge; hydrodynamic interaction between pontoons is neglected.
 *
 *   M u'' + C u' + K u = sum_p T_p^T Q_p^T F_p(Q_p T_p u, ...)
 *
 * integrated by generalised-alpha with Newton iterations on the global band (LAPACK dpbtrf /
 * dpbtrs): the iteration matrix is factored once for the model and refactored in a step only
 * when a deck's water mass or tangent changes it.
 *
 * A model (fbBridgeSim) is built once and used const; a state (fbBridgeSimState) steps.
 */
#ifndef FREEBOARD_BRIDGE_SIM_H
#define FREEBOARD_BRIDGE_SIM_H

#include <stddef.h>

#include <freeboard/beam.h>
#include <freeboard/bridge.h>
#include <freeboard/export.h>
#include <freeboard/sim.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Most moorings of a bridge definition. */
#define FB_BRIDGE_MAX_MOORINGS 32

/** A mooring at one pontoon: a linear 6x6 spring to the ground at the pontoon's body origin (plan
 * centre in the still waterline), in the pontoon's body frame (x across it, y along its long
 * axis, z up; rotated to the global frame by its heading). */
typedef struct fbBridgeMooring {
    int pontoon;          /* index of the pontoon, 0 .. pontoon_count - 1 (0 is channel p01) */
    double stiffness[36]; /* [N/m, N, N m/rad], row-major, symmetric, finite */
} fbBridgeMooring;

/** Most girder stations for section forces (bridge.force_stations). */
#define FB_BRIDGE_MAX_STATIONS 256

/** Most entries of bridge.deck_models. */
#define FB_BRIDGE_MAX_DECK_MODELS 8

/** A deck model for chosen pontoons (`bridge.deck_models`): the pontoons it names take its deck
 * model, the others keep `model.deck` (docs/theory.md, "Shallow-water decks in a bridge"). */
typedef struct fbBridgeDeckModel {
    int all;           /* 1: every pontoon (`pontoons: all`); default 0 */
    int pontoon_count; /* pontoons listed (0 with all), [1, FB_BRIDGE_MAX_PONTOONS] otherwise */
    int pontoons[FB_BRIDGE_MAX_PONTOONS]; /* their indices, 0 .. bridge.pontoon_count - 1 (0 is
                                             p01), each named once over all entries */
    fbDeckFlow flow;                      /* `deck`: FB_DECK_CELLS or FB_DECK_SWE */
    fbDeckFlowDef swe; /* `swe`: the shallow-water model's grid (flow swe); default those of
                          fb_deck_model_def_default (dx 0.5 m) */
} fbBridgeDeckModel;

/** The bridge model's definition besides the pontoon type (which is given as for one pontoon). */
typedef struct fbBridgeSimDef {
    fbBridgeDef bridge; /* girder, pontoon stations and headings, columns, ends */
    int mooring_count;  /* moorings in use, [0, FB_BRIDGE_MAX_MOORINGS]; default 0 */
    /* Springs at chosen pontoons, added to the body springs that act at every pontoon
     * (body->springs); several at one pontoon add up. */
    fbBridgeMooring moorings[FB_BRIDGE_MAX_MOORINGS];
    double rayleigh[2];      /* structural damping C = rayleigh[0] M + rayleigh[1] K of the girder
                                and columns (not the pontoons) [1/s, s], each >= 0; default 0
                                (fb_beam_rayleigh gives them from two damping ratios) */
    double nu_sea_direction; /* the sea's direction [deg, towards]: with nu: table and an auto
                                heading (model nu_heading NaN) each pontoon takes it relative to
                                its own long axis; NaN (default): none */
    int force_station_count; /* girder stations for section forces, [0, FB_BRIDGE_MAX_STATIONS];
                                0 (default): one at each pontoon's girder node */
    double force_stations[FB_BRIDGE_MAX_STATIONS]; /* their arc lengths from the girder's start
                                                      [m], each in [0, length] */
    int deck_model_count; /* entries of deck_models in use, [0, FB_BRIDGE_MAX_DECK_MODELS];
                             default 0: every pontoon has `model.deck` */
    fbBridgeDeckModel deck_models[FB_BRIDGE_MAX_DECK_MODELS]; /* per pontoon deck models */
} fbBridgeSimDef;

/** The default: fb_bridge_def_default(), no structural damping. */
FB_API fbBridgeSimDef fb_bridge_sim_def_default(void);

/** The defaults of a deck_models entry: no pontoons, the cell model, the default grid. */
FB_API fbBridgeDeckModel fb_bridge_deck_model_default(void);

/** Checks def->deck_models against def->bridge.pontoon_count: a count in range, every entry
 * naming at least one pontoon (or all), every number in range, no pontoon named twice (an `all`
 * with another entry names them all twice), a known deck model. Returns FB_ERR_INVALID with the
 * entry's field ("deck_models[1].pontoons", relative to bridge) in `field` and a sentence in
 * msg. */
FB_API fbStatus fb_bridge_deck_models_check(const fbBridgeSimDef* def, char* field,
                                            size_t field_size, char* msg, size_t msg_size);

/** Pontoon p's deck model (0-based): `model` with the flow and grid of the deck_models entry
 * that names it, if any. */
FB_API fbDeckModelDef fb_bridge_pontoon_deck_model(const fbBridgeSimDef* def,
                                                   const fbDeckModelDef* model, int p);

/** A bridge simulation model. */
typedef struct fbBridgeSim fbBridgeSim;

/** Builds the model: the bridge of def (fb_bridge_create, then finished), one single-pontoon model
 * per pontoon (pontoon, deck, model, water, body as for fb_sim_create, each at its body node's
 * position and heading; body->springs act at every pontoon, def->moorings at their pontoons on
 * top of them), the global bands and the factored iteration matrix. sim gives the run (duration,
 * dt, output, ramp, rho_inf, tolerance, iterations, deck coupling, current); its position, heading,
 * dofs and initial motion are not used (the bridge starts at rest, or from
 * fb_bridge_sim_state_set). waves (may be NULL) must outlive the model. With WAMIT data and
 * body->radiation_memory each pontoon carries A_inf in its mass and Cummins' convolution over
 * its own body-frame velocities (a ring of memory_time / dt + 1 rows of 6 in the state, as for one
 * pontoon). Each pontoon has its own deck model (fb_bridge_pontoon_deck_model: model.deck, or a
 * def->deck_models entry's), its loads, water mass and tangent in the step as for one pontoon
 * (fb_bridge_deck_models_check's errors are FB_ERR_INVALID naming bridge.deck_models). A mooring
 * at a pontoon that does not exist, or with a non-finite or non-symmetric stiffness, is
 * FB_ERR_INVALID naming it. With body->mass 0 (and no WAMIT .mmx mass) each pontoon's mass is its
 * displaced mass less its share of the girder's and columns' (fb_bridge_girder_shares), and that
 * share's weight is a constant load on the pontoon (the column's static force), so the
 * structure's mass is counted once and the bridge is in static balance at rest; a share at
 * least the displaced mass is FB_ERR_INVALID. A body->mass given is every pontoon's own. */
FB_API fbStatus fb_bridge_sim_create(const fbBridgeSimDef* def, const fbPontoonDef* pontoon,
                                     const fbDeckDef* deck, const fbDeckModelDef* model,
                                     const fbWaterDef* water, const fbBodyDef* body,
                                     const fbSimDef* sim, const fbWaves* waves, fbBridgeSim** out,
                                     char* msg, size_t msg_size);

/** The mass of the girder and columns each pontoon carries [kg] (pontoon_count values into
 * share): the static vertical reactions at the pontoons of the structure's own weight (its mass
 * matrix under gravity g [m/s^2]) with the structure clamped at every pontoon's body node (all
 * six dofs held) and at its ends as def gives them: a uniform span between two pontoons gives
 * half its weight to each; the abutments take the rest. Errors of fb_bridge_create,
 * FB_ERR_NOMEM. */
FB_API fbStatus fb_bridge_girder_shares(const fbBridgeDef* def, double g, double* share, char* msg,
                                        size_t msg_size);

/** Frees a model. NULL is allowed. */
FB_API void fb_bridge_sim_destroy(fbBridgeSim* model);

/** The bridge (finished beam model, pontoon nodes, girder stations; owned by the model). */
FB_API const fbBridge* fb_bridge_sim_bridge(const fbBridgeSim* model);

/** Pontoon p's single-pontoon model (its deck, matrices in its body frame; owned). */
FB_API const fbSim* fb_bridge_sim_pontoon(const fbBridgeSim* model, int p);

/** Number of pontoons. */
FB_API int fb_bridge_sim_pontoon_count(const fbBridgeSim* model);

/** The global bands [SI] (owned; not factored): mass M (girder + pontoon mass and added mass),
 * damping C (Rayleigh of the girder + pontoon damping + with the radiation memory the symmetric
 * part of its instantaneous term K(0) dt / 2), stiffness K (girder + hydrostatics and
 * springs, and the moorings). The damping's and stiffness's pontoon blocks are the linear ones
 * (no drag, no deck). */
FB_API const fbBeamBand* fb_bridge_sim_mass(const fbBridgeSim* model);
FB_API const fbBeamBand* fb_bridge_sim_damping(const fbBridgeSim* model);
FB_API const fbBeamBand* fb_bridge_sim_stiffness(const fbBridgeSim* model);

/** Time step [s], steps from -ramp to duration, steps per output sample. */
FB_API double fb_bridge_sim_dt(const fbBridgeSim* model);
FB_API long fb_bridge_sim_step_count(const fbBridgeSim* model);
FB_API int fb_bridge_sim_output_stride(const fbBridgeSim* model);

/** The static response K u = f to loads at the pontoons' body origins: loads holds 6 values per
 * pontoon [N, N m] in the global frame (pontoon_count x 6); u (fb_beam_dof_count values)
 * receives the reduced displacement. Allocates a band for the factor. Returns FB_ERR_NUMERIC for
 * a singular stiffness (a mechanism), FB_ERR_NOMEM. */
FB_API fbStatus fb_bridge_sim_static(const fbBridgeSim* model, const double* loads, double* u);

/** The evolving state of one run. */
typedef struct fbBridgeSimState fbBridgeSimState;

/** Makes a state at t = -ramp, at rest (everything allocated here; stepping does not allocate). */
FB_API fbStatus fb_bridge_sim_state_create(const fbBridgeSim* model, fbBridgeSimState** out);

/** Frees a state. NULL is allowed. */
FB_API void fb_bridge_sim_state_destroy(fbBridgeSimState* state);

/** Sets the displacement u and velocity v (reduced vectors; v may be NULL: at rest) of a state at
 * its current time, and its acceleration from M a = F - C v - K u (the deck's water inertia left
 * out; zero when M is singular, e.g. a massless girder). The radiation memory starts afresh:
 * velocities before this time count as zero. The water on shallow-water decks stays as it is. */
FB_API void fb_bridge_sim_state_set(const fbBridgeSim* model, fbBridgeSimState* state,
                                    const double* u, const double* v);

/** Advances one step. Returns FB_ERR_NUMERIC with the time in msg when a factorisation fails or a
 * motion becomes non-finite or runs away (|u| beyond 1e3 m or 10 rad). */
FB_API fbStatus fb_bridge_sim_step(const fbBridgeSim* model, fbBridgeSimState* state, char* msg,
                                   size_t msg_size);

/** Time [s] of a state. */
FB_API double fb_bridge_sim_time(const fbBridgeSimState* state);

/** Displacement, velocity and acceleration of a state (reduced vectors; owned by the state). */
FB_API const double* fb_bridge_sim_displacement(const fbBridgeSimState* state);
FB_API const double* fb_bridge_sim_velocity(const fbBridgeSimState* state);
FB_API const double* fb_bridge_sim_acceleration(const fbBridgeSimState* state);

/** Pontoon p's channels at the state's time, in its body frame (as fb_sim_sample: motion,
 * velocity, acceleration of the body origin, incident elevation there, deck loads, excitation,
 * viscous loads; iterations are the bridge's Newton iterations of the last step). */
FB_API void fb_bridge_sim_sample(const fbBridgeSim* model, const fbBridgeSimState* state, int p,
                                 fbSimSample* sample);

/** Pontoon p's shallow-water deck (model.deck or its deck_models entry: swe): the water on it
 * now and the totals that flowed in and out since the start [kg], and the depth on each of its
 * grid cells (fb_sim_flow_cells(fb_bridge_sim_pontoon(model, p))->count values) [m]. Both return
 * 0 (and write nothing) for a pontoon with the cell model. Any pointer of the balance may be
 * NULL. */
FB_API int fb_bridge_sim_deck_flow(const fbBridgeSim* model, const fbBridgeSimState* state, int p,
                                   double* water, double* inflow, double* outflow);
FB_API int fb_bridge_sim_flow_depth(const fbBridgeSim* model, const fbBridgeSimState* state, int p,
                                    double* h);

/** Counters of a run: steps whose Newton iterations hit the limit, factorisations of the
 * iteration matrix in the steps (not counting the model's one). */
FB_API long fb_bridge_sim_unconverged_steps(const fbBridgeSimState* state);
FB_API long fb_bridge_sim_factorisations(const fbBridgeSimState* state);

/** Changes of the iteration matrix in the steps made as a low-rank update of the model's factor
 * (the wet decks' blocks by the Woodbury identity, docs/theory.md "The bridge's step, fast")
 * instead of a factorisation. */
FB_API long fb_bridge_sim_low_rank_updates(const fbBridgeSimState* state);

/** Kinetic plus strain energy of a state, (v^T M v + u^T K u) / 2 [J], with the global bands. */
FB_API double fb_bridge_sim_energy(const fbBridgeSim* model, const fbBridgeSimState* state);

/* ---------------------------------------------------------------------------------------------
 * Girder stations: where section forces are taken.
 */

/** A station along the girder and the girder element that gives its section forces. */
typedef struct fbBridgeStation {
    double s;    /* arc length from the girder's start [m] */
    int element; /* the girder element containing it, 0 .. girder_elements - 1 */
    double xi;   /* its place in the element by arc length: 0 at the element's first node, 1 at
                    its second; a station on a girder node takes the element ending there
                    (xi = 1; the start takes element 0, xi = 0) */
} fbBridgeStation;

/** The station at arc length s [m] of a bridge: the element containing it (a station within
 * 1e-9 of the girder's length of a node is put on the node exactly). Returns FB_ERR_INVALID for
 * s outside [0, length] or not finite. */
FB_API fbStatus fb_bridge_station_locate(const fbBridge* bridge, double s, fbBridgeStation* out);

/** The station at pontoon p's girder node (the element ending there, xi = 1; s its station). */
FB_API fbBridgeStation fb_bridge_station_at_pontoon(const fbBridge* bridge, int p);

/** The girder's section forces at a station from a reduced displacement u (fb_beam_dof_count
 * values): out = {N [N], T [N m], My [N m], Mz [N m]} in the element's frame (fbBeamForces'
 * signs), interpolated linearly in xi between the element's end values (docs/theory.md, "Girder
 * section forces at stations"). The bridge's beam model must be finished. */
FB_API void fb_bridge_station_forces(const fbBridge* bridge, const fbBridgeStation* station,
                                     const double* u, double out[4]);

#ifdef __cplusplus
}
#endif

#endif
