/* What the coupled bridge's files share (private to src/solve): the model's and the state's
 * structs and the maps between a pontoon's body frame and the reduced dofs (bridge_sim.c builds
 * the model, bridge_step.c steps it). */
#ifndef FREEBOARD_BRIDGE_SIM_PRIVATE_H
#define FREEBOARD_BRIDGE_SIM_PRIVATE_H

#include <string.h>

#include <freeboard/beam.h>
#include <freeboard/bridge_sim.h>

#include "forcing.h"
#include "galpha.h"
#include "integrator.h"

struct fbBridgeSim {
    fbBridgeSimDef def;
    fbSimDef run;
    fbBridge* bridge; /* finished */
    int np;           /* pontoons */
    fbSim** body;     /* np single-pontoon models (their wave channels, deck, matrices) */
    double* R;        /* np x 9: rows of each body's axes in the global frame (u_b = R u_g) */
    int* zoff;        /* np + 1: offsets of each body's elevation rows (cells, origin, probes) */
    int* ncell;       /* np: deck cells of each body */
    int n;            /* free dofs */
    fbBeamBand* M;    /* global mass */
    fbBeamBand* C;    /* global damping (Rayleigh of the structure + the pontoons' linear) */
    fbBeamBand* K;    /* global stiffness */
    fbBeamBand* J0;   /* iteration matrix dm M + dv C + dx K (not factored) */
    fbBeamBand* J0f;  /* its factor */
    fbBeamBand* Mf;   /* the factor of M, or NULL when M is singular */
    /* The same for the step's fast products and solves (beam.h: fbBeamBandDiag, fbBeamBandLdl). */
    fbBeamBandDiag *Md, *Cd, *Kd, *J0d;
    fbBeamBandLdl* J0l; /* J0f as L1 D L1^T */
    /* The wet decks' blocks as a low-rank update of J0 (docs/theory.md, "The bridge's step,
     * fast"): J = J0 + U_W D_W U_W^T over the wet pontoons W, U_p (n x 3) the reduced loads of a
     * unit body-frame heave force, roll and pitch moment at pontoon p's body node (at most 6
     * nonzeros: u_dof, u_val), Z = J0^-1 U for every pontoon and V = U^T Z. */
    int* u_dof;       /* np x 6: reduced dofs of the body node's root (-1: held) */
    double* u_val;    /* np x 18: u_val[18 p + 3 j + k], row u_dof[6 p + j] of U_p's column k */
    double* Z;        /* 3 np columns of n values: Z[n (3 p + k) + i] */
    double* V;        /* 3 np x 3 np, row-major */
    int low_rank_max; /* the most wet pontoons updated so (more: the band is refactored) */
    /* Each body node's map from its root's dofs (fb_beam_node_map), for the load loop. */
    int* node_dof;    /* np x 6 */
    double* node_map; /* np x 36 */
    fbGalpha ga;      /* generalised-alpha constants (galpha.h, as the single pontoon's) */
    double g;
    long steps, first_output;
    int stride;
    /* The radiation memory per pontoon (docs/theory.md, "The coupled bridge"): its ring's rows
     * (0 without), the ring's offset in the state's rings, and the part of K0 = K(0) dt / 2 that
     * the symmetric damping band cannot hold (K0 - sym K0, body frame; applied as a load). */
    int* mem_rows;   /* np */
    size_t* mem_off; /* np + 1 */
    int* mem_body;   /* np: the first pontoon with the same kernel, whose model sums the history
                        (pontoons of one type share it, so one kernel stays in the cache) */
    double* K0_skew; /* np x 36 */
};

struct fbBridgeSimState {
    fbIntegrator in; /* the reduced motion x, v, a at t_n, the steps (integrator.h) */
    double* vectors; /* what `in` points into */
    double t;
    double *F, *tmp; /* reduced loads and scratch (n values each) */
    double* lin;     /* the residual's linear part M a_m + C v_f + K x_f, updated by J0 da */
    /* The iteration matrix with the decks' water mass and tangents, and the blocks it holds. */
    fbBeamBand* Jw;
    fbBeamBandLdl* Jwl; /* Jw's factor as L1 D L1^T */
    int jw_valid;
    /* With jw_low_rank the valid matrix is J0 with the low-rank update of the nw wet pontoons
     * wet[] instead of Jw: cap_R holds Lv, the Cholesky factor of V_WW, cap_T Lt, that of
     * T = I + Lv^T D_W Lv (lower, row-major, leading dimension 3 low_rank_max); cap_w is
     * scratch of 6 low_rank_max. */
    int jw_low_rank, nw, low_rank_off;
    int* wet;
    double *cap_R, *cap_T, *cap_w;
    long low_rank_updates;
    double* jw_blocks;  /* np x 9: the symmetric deck block (body frame) factored into Jw */
    double* cur_blocks; /* np x 9: the blocks of the current iteration */
    /* Per pontoon: elevations and channels now, before, at the alpha point. */
    double *zeta_now, *zeta_prev, *zeta_alpha;
    double *ch_now, *ch_prev, *ch_alpha;
    fbForcingCursor** cursor;
    fbBodyLoads* loads; /* the last evaluation (alpha point) */
    /* The radiation memory per pontoon: a ring of its body-frame velocities (dof-major, rows of
     * the pontoon's model, at m->mem_off[p]), its newest row and rows in use, the part of the
     * memory integral from earlier velocities at t_{n+1} (hist) and at t_n (hist_prev), and the
     * history force at the alpha point, -((1 - af) hist + af hist_prev) (body frame). */
    double* ring;
    int *newest, *filled;
    double *hist, *hist_prev, *mem_alpha; /* np x 6 each [N, N m] */
    fbDeckLoads* deck;   /* deck loads at the end of the step (and lagged into the next) */
    fbSimDeckState** ds; /* np: each body's deck model state (the water on a swe deck) */
    double* body_xa;     /* np x 12: each body's motion and acceleration at t_n (body frame) */
    int hold;            /* 1: the structure held still (fb_bridge_sim_state_hold) */
    int jkind;           /* the iteration matrix of the step's last solve (JW_*) */
    long factorisations;
};

#define NCH FB_FORCING_MAX_CHANNELS

/* out = Q u (global to body frame) and its inverse out = Q^T u (body to global). */
static inline void to_body(const double R[9], const double u[6], double out[6]) {
    for (int h = 0; h < 2; ++h) {
        for (int i = 0; i < 3; ++i) {
            out[3 * h + i] =
                R[3 * i] * u[3 * h] + R[3 * i + 1] * u[3 * h + 1] + R[3 * i + 2] * u[3 * h + 2];
        }
    }
}

static inline void to_global(const double R[9], const double u[6], double out[6]) {
    for (int h = 0; h < 2; ++h) {
        for (int i = 0; i < 3; ++i) {
            out[3 * h + i] = R[i] * u[3 * h] + R[3 + i] * u[3 * h + 1] + R[6 + i] * u[3 * h + 2];
        }
    }
}

/* Pontoon p's body-frame motion from a reduced vector u, and a global-frame load at its body node
 * added to a reduced load vector f: fb_beam_node_motion and to_body, fb_beam_add_load, with the
 * node's map held by the model (the same sums in the same order). */
static inline void pontoon_motion(const fbBridgeSim* m, int p, const double* u, double out[6]) {
    const int* d = m->node_dof + 6 * p;
    const double* S = m->node_map + 36 * p;
    double q[6], ug[6];
    for (int k = 0; k < 6; ++k) {
        q[k] = d[k] >= 0 ? u[d[k]] : 0.0;
    }
    for (int i = 0; i < 6; ++i) {
        double v = 0.0;
        for (int k = 0; k < 6; ++k) {
            v += S[6 * i + k] * q[k];
        }
        ug[i] = v;
    }
    to_body(m->R + 9 * p, ug, out);
}

static inline void pontoon_load(const fbBridgeSim* m, int p, double* f, const double load[6]) {
    const int* d = m->node_dof + 6 * p;
    const double* S = m->node_map + 36 * p;
    for (int j = 0; j < 6; ++j) {
        if (d[j] < 0) {
            continue;
        }
        double v = 0.0;
        for (int i = 0; i < 6; ++i) {
            v += S[6 * i + j] * load[i];
        }
        f[d[j]] += v;
    }
}

#endif
