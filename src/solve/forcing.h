/* The wave channels one body needs, sampled on the simulation's time grid (private to sim):
 * the incident elevation at every deck cell and at the body origin, the Froude-Krylov loads of
 * the bottom pressure, and the fluid velocity and acceleration at mid-draft, in the body frame.
 * Each channel is a linear function of the waves: value(t) = r(t) sum_j Re[c_qj e^{i w_j t}]. */
#ifndef FREEBOARD_FORCING_H
#define FREEBOARD_FORCING_H

#include <freeboard/sim.h>

/* Channels besides the elevations. */
enum {
    FB_CH_FK_FZ = 0, /* Froude-Krylov heave force on the bottoms [N] */
    FB_CH_FK_MX,     /* its roll moment [N m] */
    FB_CH_FK_MY,     /* its pitch moment [N m] */
    FB_CH_ACC_X,     /* fluid acceleration at mid-draft, body x [m/s^2] */
    FB_CH_ACC_Y,     /* ... body y */
    FB_CH_VEL_X,     /* fluid velocity at mid-draft, body x [m/s] */
    FB_CH_VEL_Y,     /* ... body y */
    FB_CH_EXC,       /* WAMIT excitation, 6 channels from here (surge .. yaw) [N, N m] */
    FB_FORCING_MAX_CHANNELS = FB_CH_EXC + 6
};

typedef struct fbForcing fbForcing;
typedef struct fbForcingCursor fbForcingCursor;

/* Builds the channels of one body on the grid t_n = -ramp + n dt. `waves` may be NULL. The
 * elevation rows are the deck cells, the origin, then `probes` extra body-frame points
 * (px, py; may be 0 and NULL) with their regions for nu per component (the shallow-water
 * model's edge points). `like` (may be NULL): channels made before; when they are a function of
 * the same inputs (the same wave field, grid, cells, probes, position, heading, water, draft and
 * excitation: a model and its baseline without deck loads), their synthesised table is shared
 * (counted references: create and destroy the models sharing one in one thread) instead of
 * computed again, the same numbers. A synthesised table keeps no per-component amplitudes (its
 * memory does not grow with the repeat period beyond the table, paged from a temporary file when
 * it is larger than 16 MB). */
fbStatus fb_forcing_create(const fbDeck* deck, const fbPontoonDef* pontoon, const fbWaterDef* water,
                           const fbBodyDef* body, const fbSimDef* def, const fbWaves* waves,
                           int probes, const double* px, const double* py,
                           const unsigned char* pregion, const fbForcing* like, fbForcing** out,
                           char* msg, size_t msg_size);
void fb_forcing_destroy(fbForcing* forcing);

/* (cell, component) pairs whose per-component nu came from outside memo Tables 1-2. */
long fb_forcing_nu_outside(const fbForcing* forcing);

/* Number of channels (FB_FORCING_MAX_CHANNELS). */
int fb_forcing_channel_count(const fbForcing* forcing);

/* A reader of the channels along the time grid (one per run). */
fbStatus fb_forcing_cursor_create(const fbForcing* forcing, fbForcingCursor** out);
void fb_forcing_cursor_destroy(fbForcingCursor* cursor);

/* The channels and the elevations (cells, the origin, then the probes) at step n. Cheapest when n
 * follows the previous call's n by one. */
void fb_forcing_at(const fbForcing* forcing, fbForcingCursor* cursor, long n, double* channels,
                   double* zeta);

/* The excitation 6-vector and the fluid velocity at mid-draft (body x, y) from channels. */
void fb_forcing_loads(const fbForcing* forcing, const double* channels, double exc[6], double u[2]);

/* ---- One pontoon of the single-body solver, for the bridge solver (bridge_sim.c) ---------- */

/* The loads on one body at one state, in its body frame. */
typedef struct fbBodyLoads {
    double F[6];      /* excitation + viscous + static (+ deck and correction) [N, N m] */
    double exc[6];    /* wave excitation [N, N m] */
    double visc[6];   /* viscous loads [N, N m] */
    double dvisc[36]; /* -d visc / d v: the drag's damping matrix [N s/m ...] */
    fbDeckLoads deck; /* water-on-deck loads, correction, inertia and tangents (zero without) */
} fbBodyLoads;

/* fb_sim_create; `like` (may be NULL) is a model made before (the same case's model with deck
 * loads, for its baseline) whose radiation memory (same WAMIT data, dt and memory time) and
 * wave-channel table (same amplitudes on the same grid) are taken rather than computed again:
 * the same numbers, half the memory and preparation. */
fbStatus fb_sim_create_like(const fbPontoonDef* pontoon, const fbDeckDef* deck_def,
                            const fbDeckModelDef* model, const fbWaterDef* water,
                            const fbBodyDef* body, const fbSimDef* def, const fbWaves* waves,
                            const fbSim* like, fbSim** out, char* msg, size_t msg_size);

/* fb_sim_create without the check that every free dof has stiffness of its own (a pontoon of a
 * bridge is held by the girder). `like` (may be NULL): a model made before, whose radiation
 * memory (same WAMIT data, dt and memory time) and wave-channel table (same amplitudes on the
 * same grid) are taken rather than computed again (the same numbers). */
fbStatus fb_sim_create_body(const fbPontoonDef* pontoon, const fbDeckDef* deck,
                            const fbDeckModelDef* model, const fbWaterDef* water,
                            const fbBodyDef* body, const fbSimDef* def, const fbWaves* waves,
                            const fbSim* like, fbSim** out, char* msg, size_t msg_size);

/* The wave channels of a model and its number of shallow-water edge points. */
const fbForcing* fb_sim_forcing(const fbSim* sim);
int fb_sim_probe_count(const fbSim* sim);

/* ---- A body's deck model in the steps of a solver (the pontoon's, sim.c; the bridge's) ----
 * Every body has one, whichever its deck model (model.deck: the cell model has no state of its
 * own, the shallow-water model the water on deck), so a solver steps every body the same way:
 * begin a step, take the loads at the alpha point in each Newton iteration (with the scale of
 * their water mass in the iteration matrix), end the step with the loads of the accepted
 * motion. */
typedef struct fbSimDeckState fbSimDeckState;

/* A deck state for a model at the start of a run (a dry deck). FB_ERR_NOMEM. */
fbStatus fb_sim_deck_state_create(const fbSim* sim, fbSimDeckState** out);

/* Frees a deck state. NULL is allowed. */
void fb_sim_deck_state_destroy(fbSimDeckState* state);

/* A new step begins: a flowing deck has not been advanced over it yet. */
void fb_sim_deck_step_begin(fbSimDeckState* state);

/* The deck loads and restoring correction at the alpha point of a step of implicit coupling
 * (simulation.deck: implicit), for the trial motion x, a (body frame, at the alpha point) with
 * the body's elevation rows `zeta_alpha` (at the alpha point) and `zeta_end` (at t_{n+1}), the
 * step's start x_n, a_n and its deck loads end_n. `out` also gets the matrices whose block
 * scale * inertia - dx * (tangent + corr_tangent) is -dF/da_{n+1} of the heave, roll and pitch
 * loads (dx the integrator's slope of x_f); returns that scale: dm (the slope of a_m) for the
 * cell model, 1 - alpha_f for the shallow-water model (its loads are those at t_{n+1} weighted
 * at the alpha point; the flow is advanced over the step once, in the first call, and later
 * calls correct its loads linearly). Never allocates. */
double fb_sim_deck_step_loads(const fbSim* sim, fbSimDeckState* state, const double* zeta_alpha,
                              const double* zeta_end, const double x_n[6], const double a_n[6],
                              const fbDeckLoads* end_n, const double x[6], const double a[6],
                              double dm, fbDeckLoads* out);

/* Ends a step at time t [s] with the accepted motion x, a (body frame, at t_{n+1}) and the
 * elevation rows `zeta_end`: the deck loads there into `out` (the shallow-water model's water
 * moves on to the step's end; with lagged coupling it is advanced here). FB_ERR_NUMERIC with
 * the time in msg when the shallow-water model failed. */
fbStatus fb_sim_deck_step_end(const fbSim* sim, fbSimDeckState* state, const double* zeta_end,
                              const double x[6], const double a[6], double t, fbDeckLoads* out,
                              char* msg, size_t msg_size);

/* The deck loads of the state as it is (the water now on a flowing deck) at motion x, a. */
void fb_sim_deck_loads_now(const fbSim* sim, const fbSimDeckState* state, const double* zeta,
                           const double x[6], const double a[6], fbDeckLoads* out);

/* What a body's deck model needs of a step (fb_sim_body_loads in a Newton iteration): its state,
 * the elevations at t_{n+1}, the body's motion and acceleration and the deck loads at t_n, and
 * the integrator's slope of a_m in a_{n+1} (fb_galpha_slopes). */
typedef struct fbBodyStep {
    fbSimDeckState* ds;
    const double* zeta_end;
    const double* x_n;
    const double* a_n;
    const fbDeckLoads* deck_n;
    double dm;
} fbBodyStep;

/* The one model of a body's loads, for the single pontoon's step (sim.c) and every pontoon of a
 * bridge: at body-frame motion x, velocity v, acceleration a with the elevations `zeta` and the
 * forcing channels `ch` (fb_forcing_at), the excitation, the viscous loads with their tangent
 * and the static force (out->F, without the radiation memory, which is the solver's), and the
 * deck's loads by the model's coupling (out->deck; not in out->F, so that a solver adds them in
 * the order of its sums): implicit within a step (`step` non-NULL) the deck model's at the alpha
 * point (fb_sim_deck_step_loads), implicit outside a step the cell model's at the state, lagged
 * the loads `lagged` (the last step's), off none. Returns the scale of the deck's water mass in
 * the iteration matrix (fb_sim_deck_step_loads; 1 outside a step). Never allocates. */
double fb_sim_body_loads(const fbSim* sim, const double* zeta, const double* ch, const double x[6],
                         const double v[6], const double a[6], const fbBodyStep* step,
                         const fbDeckLoads* lagged, fbBodyLoads* out);

/* F[2..4] += the deck's loads and restoring correction (heave, roll, pitch). */
static inline void fb_body_loads_add_deck(double F[6], const fbDeckLoads* deck) {
    F[2] += deck->Fz + deck->dFz;
    F[3] += deck->Mx + deck->dMx;
    F[4] += deck->My + deck->dMy;
}

/* A flowing deck's water balance (fb_sim_deck_flow) and depth per flow cell (fb_sim_flow_depth);
 * 0 with the cell model. */
int fb_sim_deck_state_flow(const fbSim* sim, const fbSimDeckState* state, double* water,
                           double* inflow, double* outflow);
int fb_sim_deck_state_depth(const fbSim* sim, const fbSimDeckState* state, double* h);

/* The radiation memory of a model (docs/theory.md section 8), for a solver that keeps the ring
 * of body-frame velocities itself (the bridge: one ring per pontoon). The ring's rows (0 without
 * the memory; the ring is dof-major, ring[j * count + row], as fbSimState's). */
int fb_sim_memory_rows(const fbSim* sim);

/* The part of the memory integral at t_{n+1} from the velocities before it: the ring's row
 * `newest` (v_{n+1}, not yet known) is skipped, `filled` rows back from it are used (the
 * trapezoid's half weight at the far end), over the pairs of free dofs whose K is not
 * identically zero and that the state-space model does not carry; plus that model's part
 * from its states at t_n (after the ring) and v(t_n). The force on the body is
 * -(out + K0 v_{n+1}). Allocates nothing. */
void fb_sim_memory_history(const fbSim* sim, const double* ring, int newest, int filled,
                           double out[6]);

/* The doubles of a body's memory buffer: the ring (6 x fb_sim_memory_rows, dof-major) and
 * after it the state-space model's states (0 without the memory). A solver keeping the ring
 * itself allocates this many, zeroed. */
size_t fb_sim_memory_size(const fbSim* sim);

/* After the ring's row `newest` took v(t_{n+1}): advances the state-space states (after the
 * ring) over the step, exactly for a velocity linear in it (radiation_ss.h). Call once per
 * accepted step; nothing without state-space pairs. */
void fb_sim_memory_advance(const fbSim* sim, double* ring, int newest);

/* K0 [N s/m ...]: the instantaneous part of the memory at t_{n+1} per unit v(t_{n+1}): K(0)
 * dt / 2 at the convolution's pairs, the state-space model's D at its own (zero without). */
void fb_sim_memory_k0(const fbSim* sim, double K0[36]);

/* ---- For the frequency domain (spectral.c) ------------------------------------------------ */

/* Rows of the channels (FB_FORCING_MAX_CHANNELS, then the elevations: cells, the origin, the
 * probes) and the number of wave components. */
int fb_forcing_row_count(const fbForcing* forcing);
int fb_forcing_component_count(const fbForcing* forcing);

/* Component j's complex amplitude c_qj in every row q (fb_forcing_row_count values each): row q
 * is r(t) sum_j Re[c_qj e^{i w_j t}]. fb_forcing_loads is linear in the channels, so applied
 * to re and to im it gives the component's complex excitation and fluid velocity. Returns the
 * component's frequency w_j [rad/s]. A synthesised forcing keeps no amplitudes: it makes them
 * again from its inputs (the same numbers). */
double fb_forcing_component(const fbForcing* forcing, int j, double* re, double* im);

/* The linear parts of one pontoon's model, in its body frame. */
typedef struct fbSimLinear {
    double M[36];                 /* rigid-body mass + the added mass of the time domain [kg ...] */
    double B[36];                 /* potential + linear viscous damping (no memory) [N s/m ...] */
    double C[36];                 /* hydrostatic + external stiffness [N/m ...] */
    double F_static[6];           /* buoyancy minus weight plus body.load at eta = 0 [N, N m] */
    double drag[2];               /* 0.5 rho Cd A of the drag across (x) and along (y), 0 where none
                                     acts [kg/m] (F = drag |u_rel| u_rel at mid-draft) */
    double lever;                 /* mid-draft depth D / 2 [m]: the drag's lever */
    double current[2];            /* current in the body frame [m/s] */
    double quad[6];               /* quadratic damping per dof, F = -q |v| v */
    int dofs[6];                  /* 1 = free */
    const fbRadiation* radiation; /* with the radiation memory: WAMIT's A(w), B(w) (M holds
                                     A_inf, the memory the rest); NULL otherwise */
    double A_inf[36];             /* with the memory: the A_inf inside M */
    double K0[36];                /* with the memory: K(0) dt / 2 (in the bridge's damping) */
} fbSimLinear;

/* The linear parts of a model (src/solve/sim.c). */
void fb_sim_linear(const fbSim* sim, fbSimLinear* out);

#endif
