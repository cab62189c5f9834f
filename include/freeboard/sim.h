/* Time-domain simulation of one pontoon with water on deck (memo sections 3.1-3.4, eqs. 10-12).
 *
 * Six degrees of freedom in freeboard's body frame (frame.h), about the body origin (the plan
 * centre in the still waterline):
 *   (M + A) x'' + B x' + [memory] + (C + C_ext) x = F_exc + F_visc + F_deck + F_corr
 * integrated by the implicit generalised-alpha method (Chung and Hulbert 1993) with Newton
 * iterations on the nonlinear loads in every step; the water-on-deck load's acceleration term is
 * resolved in the step (docs/theory.md, "Time-domain solver").
 *
 * A model (fbSim) is built once and used const; a state (fbSimState) steps. Several states may
 * share one model.
 */
#ifndef FREEBOARD_SIM_H
#define FREEBOARD_SIM_H

#include <stddef.h>

#include <freeboard/coefficient_table.h>
#include <freeboard/deck.h>
#include <freeboard/export.h>
#include <freeboard/geometry.h>
#include <freeboard/hydro.h>
#include <freeboard/radiation_ss.h>
#include <freeboard/status.h>
#include <freeboard/water.h>
#include <freeboard/waves.h>

#ifdef __cplusplus
extern "C" {
#endif

/** How the water-on-deck load enters each step. */
typedef enum fbDeckCoupling {
    FB_DECK_IMPLICIT = 0, /**< resolved in the step: the water's mass on the left-hand side and
                               the deck tangent in the Newton iterations (default) */
    FB_DECK_LAGGED = 1,   /**< taken from the previous step's motion and acceleration (for
                               comparison: what an explicit applied load does) */
    FB_DECK_OFF = 2       /**< no water-on-deck load and no restoring correction (baseline) */
} fbDeckCoupling;

/** Viscous model of the horizontal degrees of freedom. */
typedef enum fbViscous {
    FB_VISCOUS_NONE = 0,   /**< none */
    FB_VISCOUS_DRAG = 1,   /**< quadratic drag on the relative horizontal velocity */
    FB_VISCOUS_LINEAR = 2, /**< linear damping `viscous_linear` (e.g. the CFD report's B) */
    FB_VISCOUS_CFD = 3     /**< along the long axis (sway): the CFD report's added mass and
                                linear damping (Table 20, or a `coefficients` file) at the sea's
                                KC and period by the rule of docs/theory.md; drag across */
} fbViscous;

/** Wave excitation model. */
typedef enum fbExcitationModel {
    FB_EXCITATION_BUILTIN = 0, /**< Froude-Krylov on the cell bottoms + horizontal inertia */
    FB_EXCITATION_NONE = 1,    /**< none (free decay, still water, forced motions) */
    FB_EXCITATION_WAMIT = 2,   /**< the WAMIT `.3` transfer functions (needs `wamit`) */
    FB_EXCITATION_AUTO = 3     /**< WAMIT when its `.3` was loaded, else built in (default) */
} fbExcitationModel;

/** Longest WAMIT prefix kept, terminating zero included. */
#define FB_WAMIT_PATH_MAX 256

/** How the radiation memory is carried (fbBodyDef.radiation_memory, `hydro.radiation_memory`). */
typedef enum fbRadiationMemory {
    FB_MEMORY_OFF = 0,              /* `false`: constant A(w), B(w) at hydro.frequency */
    FB_MEMORY_STATE_SPACE = 1,      /* `true` (default): state-space, a pair whose fit fails
                                       falls back to the convolution (with the reason) */
    FB_MEMORY_STATE_SPACE_ONLY = 2, /* `state-space`: as 1, but a fallback stops the run */
    FB_MEMORY_CONVOLUTION = 3       /* `convolution`: Cummins' convolution of K(t) */
} fbRadiationMemory;

/** The body: mass, hydrodynamic coefficients, springs. Row-major 6x6 matrices, dofs surge..yaw. */
typedef struct fbBodyDef {
    double mass;           /* rigid-body mass [kg], > 0; 0 = the displaced mass (default) */
    double cog[3];         /* centre of gravity [m]; default (0, 0, -1.5) */
    double gyration[3];    /* radii of gyration about axes through the cog parallel to x, y, z
                              [m]; default (15.3, 4.9, 15.9): a solid box 53 x 14.9 x 8.5 m */
    double added_mass[36]; /* constant added mass [kg, kg m, kg m^2] (memo eq. 11) */
    double damping[36];    /* constant potential damping [N s/m, N s, N m s] */
    double springs[36];    /* external stiffness C_ext standing in for the bridge [N/m, N, N m] */
    fbViscous viscous;     /* viscous model of surge and sway; default drag */
    double drag_cd[2];     /* drag coefficients across (x, on length x draft) and along (y, on
                              beam x draft) [-]; default 0.98 and 0.41 (CFD report Table 5) */
    double viscous_linear[6];    /* linear viscous damping per dof [N s/m, N m s] (FB_VISCOUS_LINEAR
                                    for surge and sway; any dof otherwise) */
    double viscous_quadratic[6]; /* quadratic damping per dof, F = -q |v| v [N s^2/m^2 ...] */
    fbExcitationModel excitation;         /* default FB_EXCITATION_AUTO */
    double load[6];                       /* constant external load F_ext [N, N m]; default 0 */
    char wamit_prefix[FB_WAMIT_PATH_MAX]; /* `hydro.wamit`: prefix of the WAMIT files (relative
                                             to the case file); empty for none (default) */
    const fbWamitData* wamit;    /* the loaded WAMIT data (not owned; NULL unless the caller loaded
                                    `wamit_prefix`): replaces added_mass, damping and the
                                    hydrostatics; the mass comes from its .mmx when mass is 0 */
    int radiation_memory;        /* with wamit: the radiation memory (A_inf and K(t) from B(w)) as
                                    fbRadiationMemory: FB_MEMORY_STATE_SPACE (1, `true`, the
                                    default: pairs whose fit fails fall back to the convolution),
                                    FB_MEMORY_STATE_SPACE_ONLY (asked for by name: a fallback is an
                                    error), FB_MEMORY_CONVOLUTION, or FB_MEMORY_OFF (0: constant
                                    A(w), B(w) at `frequency`) */
    double frequency;            /* with wamit and no memory: the frequency of A, B [rad/s], > 0;
                                    default 0 = the peak frequency of the sea state */
    double memory_time;          /* truncation time of K(t) [s], > 0; default 40 */
    fbStateSpaceDef state_space; /* `hydro.state_space`: the fits (radiation_ss.h); defaults */
    char coefficients_path[FB_WAMIT_PATH_MAX]; /* `hydro.coefficients`: a file of `freeboard
                                                  harmonic` (relative to the case); empty: none */
    const fbCoefficients* coefficients; /* the loaded file (not owned; NULL unless loaded): with
                                           viscous cfd, its entries replace Table 20; its added
                                           mass replaces (never adds to) added_mass per
                                           direction */
} fbBodyDef;

/** What the CFD rule chose for the long axis (viscous cfd), for the report. */
typedef struct fbCfdChoice {
    int used;            /* 1 when viscous cfd or a coefficients file set the long axis */
    double kc;           /* the sea's KC along the long axis: 2 sigma_u Tp / B [-] */
    double period;       /* the sea's peak period [s] */
    double table_period; /* the period of the cases used [s] */
    double added_mass;   /* [kg] */
    double damping;      /* linear damping [N s/m] */
    int clamped;         /* 1 when KC lay outside the cases and was clamped */
    int from_file;       /* 1 when taken from the coefficients file */
} fbCfdChoice;

/** The run: time, integrator and initial state. */
typedef struct fbSimDef {
    double duration;          /* recorded time [s], > 0; default 10800 */
    double dt;                /* time step [s], > 0 and <= duration; default 0.05 */
    double output_interval;   /* [s], a whole multiple of dt; default 0.1 */
    double ramp;              /* build-up over [-ramp, 0] [s], [0, 1e5]; default 20 */
    double rho_inf;           /* generalised-alpha spectral radius at infinite frequency, [0, 1];
                                 default 0.9 */
    int dofs[6];              /* 1 = free, 0 = held at its initial value; default all free */
    double eta0[6];           /* initial motion [m, rad] */
    double eta_dot0[6];       /* initial velocity [m/s, rad/s] */
    double tolerance;         /* Newton tolerance on the acceleration update, relative to
                                 g = 9.81 m/s^2 [-]; default 1e-10 */
    int max_iterations;       /* Newton iterations per step, [1, 1000]; default 20 */
    fbDeckCoupling deck;      /* default FB_DECK_IMPLICIT */
    double current_speed;     /* steady current [m/s], [0, 10]; default 0 */
    double current_direction; /* direction the current flows towards [deg] (global frame) */
    double position[2];       /* body origin in the global frame [m]; default (0, 0) */
    double heading;           /* direction of the pontoon's long axis (+y) in the global frame [deg,
                                 from +x towards +y]; default 90 (body frame = global frame) */
} fbSimDef;

/** Defaults of the Bjornafjorden pontoon (docs/theory.md lists each estimate and its reason). */
FB_API fbBodyDef fb_body_def_default(void);

/** Defaults of a run: 3 hours at 0.05 s, output every 0.1 s, 20 s ramp, rho_inf 0.9. */
FB_API fbSimDef fb_sim_def_default(void);

/** A simulation model: body, deck model, wave field and integrator constants. */
typedef struct fbSim fbSim;

/** Builds a model. The waves (may be NULL: still water) must outlive the model; the other
 * definitions are copied. Returns FB_ERR_INVALID with a sentence naming the key for bad input
 * (including a free degree of freedom with no mass, added mass or stiffness). */
FB_API fbStatus fb_sim_create(const fbPontoonDef* pontoon, const fbDeckDef* deck,
                              const fbDeckModelDef* model, const fbWaterDef* water,
                              const fbBodyDef* body, const fbSimDef* sim, const fbWaves* waves,
                              fbSim** out, char* msg, size_t msg_size);

/** Frees a model. NULL is allowed. */
FB_API void fb_sim_destroy(fbSim* sim);

/** The deck model inside (owned by the simulation model). */
FB_API const fbDeck* fb_sim_deck(const fbSim* sim);

/** The matrices the model uses [SI]: total mass M + A, damping, stiffness C + C_ext. */
FB_API void fb_sim_matrices(const fbSim* sim, double mass[36], double damping[36],
                            double stiffness[36]);

/** The static balance at eta = 0: buoyancy minus weight plus `body.load` [N, N m] (what the
 * stiffness must carry), the rigid-body mass used and the displaced mass rho V [kg]. */
FB_API void fb_sim_static_balance(const fbSim* sim, double load[6], double* mass,
                                  double* displaced_mass);

/** The added mass inside fb_sim_matrices' mass [kg, kg m, kg m^2]: the case's constant
 * hydro.added_mass, or WAMIT's A_inf (radiation memory) or A(w) (constant coefficients), with the
 * CFD rule's or a coefficients file's values in their directions. */
FB_API void fb_sim_added_mass(const fbSim* sim, double added_mass[36]);

/** The time step [s]. */
FB_API double fb_sim_dt(const fbSim* sim);

/** Number of steps from -ramp to duration, and steps per output sample. */
FB_API long fb_sim_step_count(const fbSim* sim);
FB_API int fb_sim_output_stride(const fbSim* sim);

/** The evolving state of one run. */
typedef struct fbSimState fbSimState;

/** Makes a state at t = -ramp with the initial motion. Everything the run needs is allocated
 * here; stepping does not allocate. */
FB_API fbStatus fb_sim_state_create(const fbSim* sim, fbSimState** out);

/** Frees a state. NULL is allowed. */
FB_API void fb_sim_state_destroy(fbSimState* state);

/** One sample of the run's channels (SI, radians). */
typedef struct fbSimSample {
    double t;          /* time [s] */
    double zeta;       /* incident elevation at the body origin [m] */
    double eta[6];     /* motions [m, rad] */
    double eta_dot[6]; /* velocities */
    double eta_acc[6]; /* accelerations */
    fbDeckLoads deck;  /* water-on-deck loads and the restoring correction at this time */
    double exc[6];     /* wave excitation [N, N m] */
    double visc[6];    /* viscous loads [N, N m] */
    int iterations;    /* Newton iterations of the last step */
} fbSimSample;

/** Advances one step (dt). Returns FB_ERR_NUMERIC with a message naming the time when the state
 * becomes non-finite or runs away (|eta| beyond 1e3 m or 10 rad), FB_OK otherwise. */
FB_API fbStatus fb_sim_step(const fbSim* sim, fbSimState* state, char* msg, size_t msg_size);

/** The current sample of a state. */
FB_API void fb_sim_sample(const fbSim* sim, const fbSimState* state, fbSimSample* sample);

/** Elevations [m] at the deck cells of the current step (cells->count values; owned by the
 * state): the incident elevation, or with nu: table-per-component the elevation amplified
 * component by component (what the deck model is given). */
FB_API const double* fb_sim_cell_zeta(const fbSimState* state);

/** The water balance of the shallow-water deck model (model.deck: swe) [kg]: on deck now,
 * and the totals that flowed in and out. Returns 0 (and writes nothing) with the cell model. */
FB_API int fb_sim_deck_flow(const fbSim* sim, const fbSimState* state, double* water,
                            double* inflow, double* outflow);

/** The shallow-water model's grid cells (model.deck: swe), NULL with the cell model. */
FB_API const fbCells* fb_sim_flow_cells(const fbSim* sim);

/** The water depth on each of those cells [m] (fb_sim_flow_cells(sim)->count values). Returns 0
 * with the cell model. */
FB_API int fb_sim_flow_depth(const fbSim* sim, const fbSimState* state, double* h);

/** (cell, component) pairs whose per-component nu came from outside memo Tables 1-2. */
FB_API long fb_sim_nu_outside(const fbSim* sim);

/** What the CFD rule chose (viscous cfd / a coefficients file). */
FB_API fbCfdChoice fb_sim_cfd_choice(const fbSim* sim);

/** The radiation memory in use (NULL without WAMIT data or with radiation_memory off) and the
 * report of its construction (Ogilvie check). */
FB_API const fbMemory* fb_sim_memory(const fbSim* sim, fbMemoryReport* report);

/** The state-space fits of the radiation memory in use (hydro.radiation_memory true or
 * state-space), or NULL (owned by the model). */
FB_API const fbRadiationFit* fb_sim_radiation_fit(const fbSim* sim);

/** Counters of a run so far: steps whose Newton iterations hit the limit, cell-steps with
 * g + zdd < 0. */
FB_API long fb_sim_unconverged_steps(const fbSimState* state);
FB_API long fb_sim_cut_cell_steps(const fbSimState* state);

#ifdef __cplusplus
}
#endif

#endif
