/* What the single-pontoon solver's files share (private to src/solve): the model's and the
 * state's structs and the radiation memory's sums (sim_memory.c). */
#ifndef FREEBOARD_SIM_PRIVATE_H
#define FREEBOARD_SIM_PRIVATE_H

#include <freeboard/sim.h>
#include <freeboard/swe.h>

#include "forcing.h"
#include "integrator.h"

struct fbSim {
    fbDeck* deck;
    fbSimDef def;
    fbBodyDef body;
    double rho, g;
    double draft, length, beam;
    double M[36];        /* rigid-body mass + constant added mass */
    double A[36];        /* the added mass in M (WAMIT's, the case's, or the CFD rule's) */
    double B[36];        /* potential damping + linear viscous damping */
    double C[36];        /* hydrostatic + external stiffness */
    double F_static[6];  /* buoyancy minus weight at eta = 0 */
    double rho_volume;   /* the displaced mass rho V [kg] */
    double drag_area[2]; /* projected areas for drag across (x) and along (y) [m^2] */
    double quad[6];      /* quadratic damping */
    int free_count;
    int free_dof[6];
    /* Generalised-alpha constants. */
    fbGalpha ga; /* generalised-alpha constants (galpha.h) */
    long steps;
    int stride;
    long first_output;  /* step index of t = 0 */
    fbForcing* forcing; /* wave channels at the body */
    double current[2];  /* current velocity in the body frame [m/s] */
    fbMemory* memory;   /* radiation memory, or NULL */
    fbMemoryReport memory_report;
    fbCfdChoice cfd;
    double K0[36]; /* K(0) dt / 2: the memory's instantaneous damping */
    /* The convolution over the pairs (i, j) of free dofs whose K_ij is not identically zero:
     * pair p's samples K_ij(k dt) dt. */
    int pair_count;
    int pair_i[36], pair_j[36];
    double* pair_K; /* pair_count x memory->count */
    /* The state-space memory (hydro.radiation_memory true or state-space): the fits, their
     * discretisation at dt, and its states after the ring's 6 x count velocities (NULL, 0
     * with the convolution alone). */
    fbRadiationFit* fit;
    fbRadiationStep* ss;
    int ss_states;
    fbSwe* swe; /* the shallow-water deck model (model.deck: swe), or NULL */
    int probes; /* its edge points, elevation rows after the origin */
};

/* The evolving state of one run. */
struct fbSimState {
    fbIntegrator in; /* the motion x, v, a at t_n (6 values each), the steps (integrator.h) */
    double vectors[FB_INTEGRATOR_VECTORS * 6]; /* what `in` points into */
    double J[36];                              /* the last iteration's Jacobian */
    double t;
    fbDeckLoads deck; /* deck loads at (t, x, a) */
    double exc[6], visc[6];
    long cut_steps;
    double* zeta_now;      /* cells + 1 (origin): elevation at t */
    double* zeta_prev;     /* at the previous step */
    double* zeta_alpha;    /* at the alpha point */
    double* channels_now;  /* forcing channels at t */
    double* channels_prev; /* at the previous step */
    fbForcingCursor* cursor;
    fbDeckLoads lagged; /* previous step's deck loads, for FB_DECK_LAGGED */
    double* history;    /* radiation memory: ring of velocities, memory->count rows of 6 */
    int newest, filled;
    double mem_prev[6]; /* memory force at t_n [N, N m] */
    fbSimDeckState* ds; /* the deck model's own state (the water on a swe deck) */
    double mem_hist[6]; /* the part of the force at t_{n+1} from earlier velocities */
};
typedef struct fbSimState SimState;

/* The deck model's state in the steps of a run (forcing.h): nothing for the cell model; the
 * water on deck for the shallow-water model (model.deck: swe). */
struct fbSimDeckState {
    fbSweState* now;         /* the water on deck at t_n */
    fbSweState* trial;       /* scratch: the trial step's end */
    int failed;              /* the last trial advance failed */
    int have_trial;          /* the flow has been advanced in this step */
    fbDeckLoads pred;        /* its loads with the first iteration's motion */
    double x1[6], a1[6];     /* that motion */
    fbDeckLoads trial_loads; /* the deck loads at the trial step's end */
};

/* The memory integral of the velocities before the newest ring row (sim_memory.c). */
void fb_sim_memory_sum(const fbSim* s, const double* ring, int newest, int filled, double out[6]);

/* Advances the state-space states over the step to the ring's row `newest` (sim_memory.c). */
void fb_sim_memory_step(const fbSim* s, double* ring, int newest);

#endif
