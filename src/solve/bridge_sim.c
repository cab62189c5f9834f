/* The coupled bridge: the girder's beam model with the pontoons of the single-pontoon solver in
 * one banded generalised-alpha system (docs/theory.md, "The coupled bridge"). */
#include <freeboard/bridge_sim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "forcing.h"
#include "integrator.h"
#include "bridge_private.h"
#include "internal.h"

/* ---- Model and state -------------------------------------------------------------------- */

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

fbBridgeSimDef fb_bridge_sim_def_default(void) {
    fbBridgeSimDef d;
    memset(&d, 0, sizeof d);
    d.bridge = fb_bridge_def_default();
    d.nu_sea_direction = NAN;
    return d;
}

fbBridgeDeckModel fb_bridge_deck_model_default(void) {
    fbBridgeDeckModel d;
    memset(&d, 0, sizeof d);
    d.flow = FB_DECK_CELLS;
    d.swe = fb_deck_model_def_default().swe;
    return d;
}

fbStatus fb_bridge_deck_models_check(const fbBridgeSimDef* def, char* field, size_t field_size,
                                     char* msg, size_t msg_size) {
    const int np = def->bridge.pontoon_count;
    if (def->deck_model_count < 0 || def->deck_model_count > FB_BRIDGE_MAX_DECK_MODELS) {
        snprintf(field, field_size, "deck_models");
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "must list 0 to %d entries, got %d",
                       FB_BRIDGE_MAX_DECK_MODELS, def->deck_model_count);
    }
    /* Which entry names each pontoon, to find one named twice. */
    int named[FB_BRIDGE_MAX_PONTOONS];
    for (int p = 0; p < FB_BRIDGE_MAX_PONTOONS; ++p) {
        named[p] = -1;
    }
    for (int i = 0; i < def->deck_model_count; ++i) {
        const fbBridgeDeckModel* e = def->deck_models + i;
        if (e->flow != FB_DECK_CELLS && e->flow != FB_DECK_SWE) {
            snprintf(field, field_size, "deck_models[%d].deck", i);
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "must be cells or swe, got %d",
                           (int)e->flow);
        }
        snprintf(field, field_size, "deck_models[%d].pontoons", i);
        if (!e->all && (e->pontoon_count < 1 || e->pontoon_count > FB_BRIDGE_MAX_PONTOONS)) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "must be all or a list of 1 to %d pontoon numbers, got %d numbers",
                           FB_BRIDGE_MAX_PONTOONS, e->pontoon_count);
        }
        const int count = e->all ? np : e->pontoon_count;
        for (int k = 0; k < count; ++k) {
            const int p = e->all ? k : e->pontoons[k];
            if (p < 0 || p >= np || p >= FB_BRIDGE_MAX_PONTOONS) {
                return fb_fail(FB_ERR_INVALID, msg, msg_size,
                               "pontoon %d does not exist: the bridge has pontoons 1 to %d "
                               "(bridge.pontoons)",
                               p + 1, np);
            }
            if (named[p] == i) {
                return fb_fail(FB_ERR_INVALID, msg, msg_size, "pontoon %d is listed twice", p + 1);
            }
            if (named[p] >= 0) {
                return fb_fail(FB_ERR_INVALID, msg, msg_size,
                               "pontoon %d is named twice (here and in deck_models[%d]); a "
                               "pontoon has one deck model",
                               p + 1, named[p]);
            }
            named[p] = i;
        }
    }
    return FB_OK;
}

fbDeckModelDef fb_bridge_pontoon_deck_model(const fbBridgeSimDef* def, const fbDeckModelDef* model,
                                            int p) {
    fbDeckModelDef md = *model;
    for (int i = 0; i < def->deck_model_count; ++i) {
        const fbBridgeDeckModel* e = def->deck_models + i;
        int in = e->all;
        for (int k = 0; k < e->pontoon_count && !in; ++k) {
            in = e->pontoons[k] == p;
        }
        if (in) {
            md.flow = e->flow;
            md.swe = e->swe;
            break;
        }
    }
    return md;
}

/* Writes a sentence into msg and returns status. */
static fbStatus bs_fail(fbStatus status, char* msg, size_t msg_size, const char* text) {
    if (msg && msg_size) {
        snprintf(msg, msg_size, "%s", text);
    }
    return status;
}

/* Checks the moorings: each at a pontoon of the bridge, with a finite symmetric stiffness (to
 * the relative tolerance of fb_beam_add_spring). */
static fbStatus moorings_check(const fbBridgeSimDef* def, char* msg, size_t msg_size) {
    if (def->mooring_count < 0 || def->mooring_count > FB_BRIDGE_MAX_MOORINGS) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "bridge.moorings: must count 0 to %d, got %d",
                       FB_BRIDGE_MAX_MOORINGS, def->mooring_count);
    }
    for (int i = 0; i < def->mooring_count; ++i) {
        const fbBridgeMooring* mo = def->moorings + i;
        if (mo->pontoon < 0 || mo->pontoon >= def->bridge.pontoon_count) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "bridge.moorings[%d].pontoon: must be a pontoon index from 0 to %d, "
                           "got %d",
                           i, def->bridge.pontoon_count - 1, mo->pontoon);
        }
        double big = 0.0;
        int finite = 1;
        for (int k = 0; k < 36; ++k) {
            finite = finite && isfinite(mo->stiffness[k]);
            big = fmax(big, fabs(mo->stiffness[k]));
        }
        int symmetric = finite;
        for (int r = 0; r < 6 && symmetric; ++r) {
            for (int c = 0; c < r; ++c) {
                symmetric = symmetric &&
                            fabs(mo->stiffness[6 * r + c] - mo->stiffness[6 * c + r]) <= 1e-9 * big;
            }
        }
        if (!symmetric) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "bridge.moorings[%d].stiffness: must be a finite symmetric 6x6 matrix",
                           i);
        }
    }
    return FB_OK;
}

void fb_bridge_rotate_block(const double R[9], const double A[36], double G[36]) {
    double Q[36];
    memset(Q, 0, sizeof Q);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            Q[6 * i + j] = R[3 * i + j];
            Q[6 * (i + 3) + j + 3] = R[3 * i + j];
        }
    }
    double AQ[36];
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            double s = 0.0;
            for (int k = 0; k < 6; ++k) {
                s += A[6 * i + k] * Q[6 * k + j];
            }
            AQ[6 * i + j] = s;
        }
    }
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            double s = 0.0;
            for (int k = 0; k < 6; ++k) {
                s += Q[6 * k + i] * AQ[6 * k + j];
            }
            G[6 * i + j] = s;
        }
    }
}

/* out = Q u (global to body frame) and its inverse out = Q^T u (body to global). */
static void to_body(const double R[9], const double u[6], double out[6]) {
    for (int h = 0; h < 2; ++h) {
        for (int i = 0; i < 3; ++i) {
            out[3 * h + i] =
                R[3 * i] * u[3 * h] + R[3 * i + 1] * u[3 * h + 1] + R[3 * i + 2] * u[3 * h + 2];
        }
    }
}

static void to_global(const double R[9], const double u[6], double out[6]) {
    for (int h = 0; h < 2; ++h) {
        for (int i = 0; i < 3; ++i) {
            out[3 * h + i] = R[i] * u[3 * h] + R[3 + i] * u[3 * h + 1] + R[6 + i] * u[3 * h + 2];
        }
    }
}

/* Pontoon p's body-frame motion from a reduced vector u, and a global-frame load at its body node
 * added to a reduced load vector f: fb_beam_node_motion and to_body, fb_beam_add_load, with the
 * node's map held by the model (the same sums in the same order). */
static void pontoon_motion(const fbBridgeSim* m, int p, const double* u, double out[6]) {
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

static void pontoon_load(const fbBridgeSim* m, int p, double* f, const double load[6]) {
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

/* x^T A x for a band that is not factored. */
static double band_quad(const fbBeamBand* A, const double* x) {
    double s = 0.0;
    const int ld = A->kd + 1;
    for (int j = 0; j < A->n; ++j) {
        const double* col = A->ab + (size_t)ld * (size_t)j;
        s += col[0] * x[j] * x[j];
        int last = j + A->kd < A->n - 1 ? j + A->kd : A->n - 1;
        for (int i = j + 1; i <= last; ++i) {
            s += 2.0 * col[i - j] * x[i] * x[j];
        }
    }
    return s;
}

void fb_bridge_sim_destroy(fbBridgeSim* m) {
    if (!m) {
        return;
    }
    for (int p = 0; m->body && p < m->np; ++p) {
        fb_sim_destroy(m->body[p]);
    }
    free(m->body);
    free(m->R);
    free(m->zoff);
    free(m->ncell);
    free(m->mem_rows);
    free(m->mem_off);
    free(m->mem_body);
    free(m->K0_skew);
    fb_beam_band_destroy(m->M);
    fb_beam_band_destroy(m->C);
    fb_beam_band_destroy(m->K);
    fb_beam_band_destroy(m->J0);
    fb_beam_band_destroy(m->J0f);
    fb_beam_band_destroy(m->Mf);
    fb_beam_band_diag_destroy(m->Md);
    fb_beam_band_diag_destroy(m->Cd);
    fb_beam_band_diag_destroy(m->Kd);
    fb_beam_band_diag_destroy(m->J0d);
    fb_beam_band_ldl_destroy(m->J0l);
    free(m->u_dof);
    free(m->u_val);
    free(m->Z);
    free(m->V);
    free(m->node_dof);
    free(m->node_map);
    fb_bridge_destroy(m->bridge);
    free(m);
}

/* The low-rank form of the decks' blocks: U_p's columns are the reduced loads of a unit
 * body-frame heave force, roll and pitch moment at the body node (fb_beam_add_load: at most the
 * root's 6 dofs), then Z = J0^-1 U and V = U^T Z (symmetrised). A pontoon whose columns had more
 * nonzeros (none: the map has 6) keeps u_dof[6 p] = -2 and is refactored instead. */
static fbStatus low_rank_create(fbBridgeSim* m) {
    const fbBeam* beam = m->bridge->beam;
    const size_t n = (size_t)m->n, np = (size_t)m->np, q = 3 * np;
    /* Beyond about kd wet pontoons the dense update and the longer solves cost more than a
     * refactorisation of the band (for the default bridge, kd = 11, the two cost about the
     * same at 11). */
    const int kd = fb_beam_bandwidth(beam);
    m->low_rank_max = m->np < kd ? m->np : kd > 1 ? kd : 1;
    m->node_dof = malloc(np * 6 * sizeof *m->node_dof);
    m->node_map = malloc(np * 36 * sizeof *m->node_map);
    if (!m->node_dof || !m->node_map) {
        return FB_ERR_NOMEM;
    }
    for (int p = 0; p < m->np; ++p) {
        fb_beam_node_map(beam, m->bridge->pontoons[p].body_node, m->node_dof + 6 * p,
                         m->node_map + 36 * p);
    }
    m->u_dof = malloc(np * 6 * sizeof *m->u_dof);
    m->u_val = calloc(np * 18, sizeof *m->u_val);
    m->Z = calloc(n * q, sizeof *m->Z);
    m->V = calloc(q * q, sizeof *m->V);
    if (!m->u_dof || !m->u_val || !m->Z || !m->V) {
        return FB_ERR_NOMEM;
    }
    for (int p = 0; p < m->np; ++p) {
        int* dof = m->u_dof + 6 * p;
        double* val = m->u_val + 18 * p;
        double* z = m->Z + n * (size_t)(3 * p);
        for (int j = 0; j < 6; ++j) {
            dof[j] = -1;
        }
        for (int k = 0; k < 3; ++k) {
            double e[6] = {0}, g[6];
            e[2 + k] = 1.0;
            to_global(m->R + 9 * p, e, g);
            fb_beam_add_load(beam, z + n * (size_t)k, m->bridge->pontoons[p].body_node, g);
        }
        /* The union of the three columns' nonzeros. */
        int count = 0;
        for (size_t i = 0; i < n && count <= 6; ++i) {
            if (z[i] != 0.0 || z[n + i] != 0.0 || z[2 * n + i] != 0.0) {
                if (count < 6) {
                    dof[count] = (int)i;
                    for (int k = 0; k < 3; ++k) {
                        val[3 * count + k] = z[n * (size_t)k + i];
                    }
                }
                ++count;
            }
        }
        if (count > 6) {
            dof[0] = -2;
        }
        for (int k = 0; k < 3; ++k) {
            fb_beam_band_ldl_solve(m->J0l, z + n * (size_t)k);
        }
    }
    for (size_t a = 0; a < q; ++a) {
        for (size_t b = 0; b < q; ++b) {
            const int* dof = m->u_dof + 6 * (a / 3);
            const double* val = m->u_val + 18 * (a / 3);
            double sum = 0.0;
            for (int j = 0; j < 6 && dof[j] >= 0; ++j) {
                sum += val[3 * j + a % 3] * m->Z[n * b + (size_t)dof[j]];
            }
            m->V[q * a + b] = sum;
        }
    }
    for (size_t a = 0; a < q; ++a) {
        for (size_t b = 0; b < a; ++b) {
            double v = 0.5 * (m->V[q * a + b] + m->V[q * b + a]);
            m->V[q * a + b] = m->V[q * b + a] = v;
        }
    }
    return FB_OK;
}

fbStatus fb_bridge_sim_create(const fbBridgeSimDef* def, const fbPontoonDef* pontoon,
                              const fbDeckDef* deck, const fbDeckModelDef* model,
                              const fbWaterDef* water, const fbBodyDef* body, const fbSimDef* sim,
                              const fbWaves* waves, fbBridgeSim** out, char* msg, size_t msg_size) {
    return fb_bridge_sim_create_like(def, pontoon, deck, model, water, body, sim, waves, NULL, out,
                                     msg, msg_size);
}

/* The bodies of the pontoons (np into out): `body` as given, except with body.mass 0 (and no
 * WAMIT .mmx mass) each has its displaced mass less its share of the structure's
 * (fb_bridge_girder_shares) and the share's weight as a downward load (body.load), so that its
 * static balance, buoyancy less both weights, is zero as before. */
static fbStatus pontoon_bodies(const fbBridgeSimDef* def, const fbPontoonDef* pontoon,
                               const fbWaterDef* water, const fbBodyDef* body, int np,
                               fbBodyDef* out, char* msg, size_t msg_size) {
    for (int p = 0; p < np; ++p) {
        out[p] = *body;
    }
    if (body->mass > 0.0 || (body->wamit && body->wamit->has_mass)) {
        return FB_OK;
    }
    double* share = malloc((size_t)np * sizeof *share);
    if (!share) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge model");
    }
    fbStatus st = fb_bridge_girder_shares(&def->bridge, water->gravity, share, msg, msg_size);
    double volume = body->wamit && body->wamit->volume > 0.0
                        ? body->wamit->volume
                        : fb_plan_area(pontoon) * pontoon->draft;
    double displaced = water->density * volume;
    for (int p = 0; st == FB_OK && p < np; ++p) {
        if (!(share[p] < displaced)) {
            st = fb_fail(FB_ERR_INVALID, msg, msg_size,
                         "body.mass: 0 (the displaced mass less the girder's share) leaves "
                         "pontoon %d nothing: its share of the girder's and columns' mass is "
                         "%.4g t, its displaced mass %.4g t (give body.mass, or a larger pontoon)",
                         p + 1, share[p] / 1e3, displaced / 1e3);
            break;
        }
        out[p].mass = displaced - share[p];
        out[p].load[2] -= share[p] * water->gravity;
    }
    free(share);
    return st;
}

fbStatus fb_bridge_sim_create_like(const fbBridgeSimDef* def, const fbPontoonDef* pontoon,
                                   const fbDeckDef* deck, const fbDeckModelDef* model,
                                   const fbWaterDef* water, const fbBodyDef* body,
                                   const fbSimDef* sim, const fbWaves* waves,
                                   const fbBridgeSim* like, fbBridgeSim** out, char* msg,
                                   size_t msg_size) {
    *out = NULL;
    char text[256];
    char field[64];
    if (fb_bridge_deck_models_check(def, field, sizeof field, text, sizeof text) != FB_OK) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "bridge.%s: %s", field, text);
    }
    if (sim->deck != FB_DECK_IMPLICIT && sim->deck != FB_DECK_LAGGED && sim->deck != FB_DECK_OFF) {
        return bs_fail(FB_ERR_INVALID, msg, msg_size, "simulation.deck: unknown coupling");
    }
    if (!(def->rayleigh[0] >= 0.0 && def->rayleigh[1] >= 0.0 && isfinite(def->rayleigh[0]) &&
          isfinite(def->rayleigh[1]))) {
        return bs_fail(FB_ERR_INVALID, msg, msg_size,
                       "bridge.rayleigh: the coefficients must be finite and >= 0");
    }
    fbStatus st = moorings_check(def, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbBridgeSim* m = calloc(1, sizeof *m);
    if (!m) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge model");
    }
    m->def = *def;
    m->run = *sim;
    m->g = water->gravity;

    /* The structure. */
    st = fb_bridge_create(&def->bridge, &m->bridge, msg, msg_size);
    if (st != FB_OK) {
        free(m);
        return st;
    }
    const fbBridge* br = m->bridge;
    m->np = br->pontoon_count;
    m->body = calloc((size_t)m->np, sizeof *m->body);
    m->R = calloc((size_t)m->np * 9, sizeof *m->R);
    m->zoff = calloc((size_t)m->np + 1, sizeof *m->zoff);
    m->ncell = calloc((size_t)m->np, sizeof *m->ncell);
    m->mem_rows = calloc((size_t)m->np, sizeof *m->mem_rows);
    m->mem_off = calloc((size_t)m->np + 1, sizeof *m->mem_off);
    m->mem_body = calloc((size_t)m->np, sizeof *m->mem_body);
    m->K0_skew = calloc((size_t)m->np * 36, sizeof *m->K0_skew);
    if (!m->body || !m->R || !m->zoff || !m->ncell || !m->mem_rows || !m->mem_off || !m->mem_body ||
        !m->K0_skew) {
        fb_bridge_sim_destroy(m);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge model");
    }

    /* Each pontoon's body: with body.mass 0 its displaced mass less its share of the girder's
     * and columns', whose weight the column brings as a constant load (bridge_mass.c). */
    fbBodyDef* bodies = malloc((size_t)m->np * sizeof *bodies);
    if (!bodies) {
        fb_bridge_sim_destroy(m);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge model");
    }
    st = pontoon_bodies(def, pontoon, water, body, m->np, bodies, msg, msg_size);
    if (st != FB_OK) {
        free(bodies);
        fb_bridge_sim_destroy(m);
        return st;
    }

    /* One single-pontoon model per pontoon, at its position and heading. */
    for (int p = 0; p < m->np; ++p) {
        const fbBridgePontoon* pt = br->pontoons + p;
        fbSimDef sd = *sim;
        sd.position[0] = pt->body[0];
        sd.position[1] = pt->body[1];
        sd.heading = pt->heading;
        for (int i = 0; i < 6; ++i) {
            sd.dofs[i] = 1;
            sd.eta0[i] = 0.0;
            sd.eta_dot0[i] = 0.0;
        }
        /* Its deck model (bridge.deck_models, else model.deck); nu: table's auto heading
         * relative to this pontoon's own long axis. */
        fbDeckModelDef md = fb_bridge_pontoon_deck_model(def, model, p);
        if (isnan(md.nu_heading) && !isnan(def->nu_sea_direction)) {
            md.nu_heading = def->nu_sea_direction - pt->heading;
        }
        /* The first pontoon's radiation memory is copied to the others (the same data); with
         * `like`, its pontoon p gives the radiation memory and, when its channels are the
         * same, its wave-channel table. */
        const fbSim* from = like && p < like->np ? like->body[p] : p > 0 ? m->body[0] : NULL;
        st = fb_sim_create_body(pontoon, deck, &md, water, bodies + p, &sd, waves, from,
                                m->body + p, msg, msg_size);
        if (st != FB_OK) {
            free(bodies);
            fb_bridge_sim_destroy(m);
            return st;
        }
        /* The radiation memory: a ring of count x 6 velocities per pontoon in the state, and
         * after it the states of its state-space pairs. */
        m->mem_rows[p] = fb_sim_memory_rows(m->body[p]);
        m->mem_off[p + 1] = m->mem_off[p] + fb_sim_memory_size(m->body[p]);
        m->mem_body[p] = p;
        const fbMemory* mp = fb_sim_memory(m->body[p], NULL);
        for (int q = 0; mp && q < p && m->mem_body[p] == p; ++q) {
            const fbMemory* mq = fb_sim_memory(m->body[q], NULL);
            if (mq && mq->count == mp->count && mq->dt == mp->dt &&
                memcmp(mq->K, mp->K, 36 * (size_t)mp->count * sizeof mp->K[0]) == 0) {
                m->mem_body[p] = q;
            }
        }
        double h = pt->heading * FB_PI / 180.0;
        double* R = m->R + 9 * p;
        R[0] = sin(h), R[1] = -cos(h), R[2] = 0.0;
        R[3] = cos(h), R[4] = sin(h), R[5] = 0.0;
        R[6] = 0.0, R[7] = 0.0, R[8] = 1.0;
        m->ncell[p] = fb_deck_cells(fb_sim_deck(m->body[p]))->count;
        m->zoff[p + 1] = m->zoff[p] + m->ncell[p] + 1 + fb_sim_probe_count(m->body[p]);
    }

    free(bodies);

    /* Finish the beam model, then the global bands: the structure's own, with Rayleigh damping,
     * plus each pontoon's mass, damping and stiffness rotated to the global frame. */
    fbBeam* beam = br->beam;
    st = fb_beam_finish(beam, msg, msg_size);
    if (st != FB_OK) {
        fb_bridge_sim_destroy(m);
        return st;
    }
    m->n = fb_beam_dof_count(beam);
    fbBeamBand** bands[6] = {&m->M, &m->C, &m->K, &m->J0, &m->J0f, &m->Mf};
    for (int i = 0; i < 6; ++i) {
        if (fb_beam_band_create(beam, bands[i]) != FB_OK) {
            fb_bridge_sim_destroy(m);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge model");
        }
    }
    fb_beam_band_combine(m->M, 1.0, fb_beam_mass(beam), 0.0, NULL, 0.0, NULL);
    fb_beam_band_combine(m->K, 1.0, fb_beam_stiffness(beam), 0.0, NULL, 0.0, NULL);
    fb_beam_band_combine(m->C, def->rayleigh[0], fb_beam_mass(beam), def->rayleigh[1],
                         fb_beam_stiffness(beam), 0.0, NULL);
    for (int p = 0; p < m->np; ++p) {
        double Mb[36], Bb[36], Cb[36], G[36], K0[36];
        fb_sim_matrices(m->body[p], Mb, Bb, Cb);
        /* The memory's instantaneous part K0 = K(0) dt / 2 is a damping: its symmetric part
         * goes into the band (and so into the iteration matrix), the rest into the loads. */
        fb_sim_memory_k0(m->body[p], K0);
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) {
                Bb[6 * i + j] += K0[6 * i + j];
                m->K0_skew[36 * p + 6 * i + j] = 0.5 * (K0[6 * i + j] - K0[6 * j + i]);
            }
        }
        /* Symmetric parts: the band stores the lower triangle. */
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < i; ++j) {
                double* mats[3] = {Mb, Bb, Cb};
                for (int k = 0; k < 3; ++k) {
                    double s = 0.5 * (mats[k][6 * i + j] + mats[k][6 * j + i]);
                    mats[k][6 * i + j] = mats[k][6 * j + i] = s;
                }
            }
        }
        const int node = br->pontoons[p].body_node;
        fb_bridge_rotate_block(m->R + 9 * p, Mb, G);
        fb_beam_band_add_block(beam, m->M, node, G);
        fb_bridge_rotate_block(m->R + 9 * p, Bb, G);
        fb_beam_band_add_block(beam, m->C, node, G);
        fb_bridge_rotate_block(m->R + 9 * p, Cb, G);
        fb_beam_band_add_block(beam, m->K, node, G);
    }

    /* The moorings: body-frame springs at their pontoons' body nodes. */
    for (int i = 0; i < def->mooring_count; ++i) {
        const fbBridgeMooring* mo = def->moorings + i;
        double G[36];
        fb_bridge_rotate_block(m->R + 9 * mo->pontoon, mo->stiffness, G);
        fb_beam_band_add_block(beam, m->K, br->pontoons[mo->pontoon].body_node, G);
    }

    /* Generalised-alpha constants (Chung and Hulbert 1993), as the single-pontoon solver. */
    m->ga = fb_galpha_make(sim->rho_inf, sim->dt);
    m->first_output = (long)floor(sim->ramp / sim->dt + 0.5);
    m->steps = m->first_output + (long)floor(sim->duration / sim->dt + 0.5);
    m->stride = (int)floor(sim->output_interval / sim->dt + 0.5);

    /* The iteration matrix of the linear part, factored once; the mass's factor when it has
     * one (for the initial acceleration). */
    double dm, dv, dx;
    fb_galpha_slopes(&m->ga, &dm, &dv, &dx);
    fb_beam_band_combine(m->J0, dm, m->M, dv, m->C, dx, m->K);
    fb_beam_band_combine(m->J0f, 1.0, m->J0, 0.0, NULL, 0.0, NULL);
    if (fb_beam_band_factor(m->J0f) != FB_OK) {
        fb_bridge_sim_destroy(m);
        snprintf(text, sizeof text,
                 "bridge: the iteration matrix is not positive definite (a mechanism: a "
                 "direction with neither mass nor stiffness, or an unsupported end)");
        return bs_fail(FB_ERR_INVALID, msg, msg_size, text);
    }
    fb_beam_band_combine(m->Mf, 1.0, m->M, 0.0, NULL, 0.0, NULL);
    if (fb_beam_band_factor(m->Mf) != FB_OK) {
        fb_beam_band_destroy(m->Mf);
        m->Mf = NULL;
    }
    if (fb_beam_band_diag_create(m->M, &m->Md) != FB_OK ||
        fb_beam_band_diag_create(m->C, &m->Cd) != FB_OK ||
        fb_beam_band_diag_create(m->K, &m->Kd) != FB_OK ||
        fb_beam_band_diag_create(m->J0, &m->J0d) != FB_OK ||
        fb_beam_band_ldl_create(m->J0f, &m->J0l) != FB_OK || low_rank_create(m) != FB_OK) {
        fb_bridge_sim_destroy(m);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size,
                       "out of memory for the bridge model's band products and factors");
    }
    *out = m;
    return FB_OK;
}

const fbBridge* fb_bridge_sim_bridge(const fbBridgeSim* m) {
    return m->bridge;
}

const fbSim* fb_bridge_sim_pontoon(const fbBridgeSim* m, int p) {
    return m->body[p];
}

int fb_bridge_sim_pontoon_count(const fbBridgeSim* m) {
    return m->np;
}

const fbBeamBand* fb_bridge_sim_mass(const fbBridgeSim* m) {
    return m->M;
}

const fbBeamBand* fb_bridge_sim_damping(const fbBridgeSim* m) {
    return m->C;
}

const fbBeamBand* fb_bridge_sim_stiffness(const fbBridgeSim* m) {
    return m->K;
}

double fb_bridge_sim_dt(const fbBridgeSim* m) {
    return m->run.dt;
}

long fb_bridge_sim_step_count(const fbBridgeSim* m) {
    return m->steps;
}

int fb_bridge_sim_output_stride(const fbBridgeSim* m) {
    return m->stride;
}

fbStatus fb_bridge_sim_static(const fbBridgeSim* m, const double* loads, double* u) {
    const fbBeam* beam = m->bridge->beam;
    fbBeamBand* Kf = NULL;
    if (fb_beam_band_create(beam, &Kf) != FB_OK) {
        return FB_ERR_NOMEM;
    }
    fb_beam_band_combine(Kf, 1.0, m->K, 0.0, NULL, 0.0, NULL);
    fbStatus st = fb_beam_band_factor(Kf);
    if (st == FB_OK) {
        memset(u, 0, (size_t)m->n * sizeof u[0]);
        for (int p = 0; p < m->np; ++p) {
            fb_beam_add_load(beam, u, m->bridge->pontoons[p].body_node, loads + 6 * p);
        }
        st = fb_beam_band_solve(Kf, u, 1);
    }
    fb_beam_band_destroy(Kf);
    return st;
}

void fb_bridge_sim_state_destroy(fbBridgeSimState* s) {
    if (!s) {
        return;
    }
    double* vecs[] = {s->vectors,    s->F,          s->tmp,      s->lin,
                      s->jw_blocks,  s->cur_blocks, s->zeta_now, s->zeta_prev,
                      s->zeta_alpha, s->ch_now,     s->ch_prev,  s->ch_alpha};
    for (size_t i = 0; i < sizeof vecs / sizeof vecs[0]; ++i) {
        free(vecs[i]);
    }
    if (s->cursor) {
        /* The cursors were made in order; the first NULL ends them. */
        for (int p = 0; s->cursor[p]; ++p) {
            fb_forcing_cursor_destroy(s->cursor[p]);
        }
    }
    free(s->cursor);
    free(s->loads);
    free(s->deck);
    for (int p = 0; s->ds && s->ds[p]; ++p) {
        fb_sim_deck_state_destroy(s->ds[p]);
    }
    free(s->ds);
    free(s->body_xa);
    free(s->ring);
    free(s->newest);
    free(s->filled);
    free(s->hist);
    free(s->hist_prev);
    free(s->mem_alpha);
    fb_beam_band_destroy(s->Jw);
    fb_beam_band_ldl_destroy(s->Jwl);
    free(s->wet);
    free(s->cap_R);
    free(s->cap_T);
    free(s->cap_w);
    free(s);
}

/* Every body's loads at global state (x, v, a) with the elevations `zeta` and channels `ch`,
 * summed into the reduced load vector F; each body's loads kept in s->loads, and with `blocks`
 * non-NULL the symmetric deck block of the iteration matrix (body frame, heave..pitch, dm and
 * dx the integrator's scales). `in_step`: (x, v, a) is a step's trial state at the alpha point,
 * whose deck loads each body's deck model gives (fb_sim_deck_step_loads); else a state as it
 * is (the cell model's loads, as the single pontoon's initial acceleration takes them). */
static void body_loads(const fbBridgeSim* m, fbBridgeSimState* s, const double* zeta,
                       const double* ch, const double* x, const double* v, const double* a,
                       double* F, double* blocks, double dm, double dx, int in_step) {
    memset(F, 0, (size_t)m->n * sizeof F[0]);
    for (int p = 0; p < m->np; ++p) {
        const double* R = m->R + 9 * p;
        double xb[6], vb[6], ab[6];
        pontoon_motion(m, p, x, xb);
        pontoon_motion(m, p, v, vb);
        pontoon_motion(m, p, a, ab);
        fbBodyLoads* L = s->loads + p;
        /* In a step the body's deck model at the alpha point, from the step's start. */
        const double* xa = s->body_xa + 12 * p;
        const fbBodyStep step = {s->ds[p], s->zeta_now + m->zoff[p], xa, xa + 6, s->deck + p, dm};
        const double mass_scale = fb_sim_body_loads(m->body[p], zeta + m->zoff[p], ch + NCH * p, xb,
                                                    vb, ab, in_step ? &step : NULL, s->deck + p, L);
        if (m->run.deck != FB_DECK_OFF) {
            fb_body_loads_add_deck(L->F, &L->deck);
        }
        /* The radiation memory: the history force at the alpha point, and the part of K0 v_f
         * the symmetric damping band leaves out. */
        double fb[6], fg[6];
        memcpy(fb, L->F, sizeof fb);
        if (m->mem_rows[p] > 0) {
            const double* Ks = m->K0_skew + 36 * p;
            for (int i = 0; i < 6; ++i) {
                double sum = 0.0;
                for (int j = 0; j < 6; ++j) {
                    sum += Ks[6 * i + j] * vb[j];
                }
                fb[i] += s->mem_alpha[6 * p + i] - sum;
            }
        }
        to_global(R, fb, fg);
        pontoon_load(m, p, F, fg);
        if (blocks) {
            /* -dF/da and -dF/dx of the deck, symmetrised (the band is symmetric). */
            double* b = blocks + 9 * p;
            const fbDeckLoads* D = &L->deck;
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    double kij = D->tangent[i][j] + D->corr_tangent[i][j];
                    double kji = D->tangent[j][i] + D->corr_tangent[j][i];
                    b[3 * i + j] = mass_scale * 0.5 * (D->inertia[i][j] + D->inertia[j][i]) -
                                   dx * 0.5 * (kij + kji);
                }
            }
        }
    }
}

/* Each body's deck loads at the state's motion (what is written out): at the end of a step
 * (`step_end`: the decks' water moves on with it; FB_ERR_NUMERIC naming the pontoon when a
 * shallow-water deck fails), or of the state as it is. */
static fbStatus end_deck_loads(const fbBridgeSim* m, fbBridgeSimState* s, int step_end, char* msg,
                               size_t msg_size) {
    for (int p = 0; p < m->np; ++p) {
        double xb[6], ab[6];
        pontoon_motion(m, p, s->in.x, xb);
        pontoon_motion(m, p, s->in.a, ab);
        const double* zeta = s->zeta_now + m->zoff[p];
        if (!step_end) {
            fb_sim_deck_loads_now(m->body[p], s->ds[p], zeta, xb, ab, s->deck + p);
            continue;
        }
        char text[256];
        fbStatus st = fb_sim_deck_step_end(m->body[p], s->ds[p], zeta, xb, ab, s->t, s->deck + p,
                                           text, sizeof text);
        if (st != FB_OK) {
            return fb_fail(st, msg, msg_size, "pontoon %d (p%02d): %s", p + 1, p + 1, text);
        }
    }
    return FB_OK;
}

fbStatus fb_bridge_sim_state_create(const fbBridgeSim* m, fbBridgeSimState** out) {
    *out = NULL;
    fbBridgeSimState* s = calloc(1, sizeof *s);
    if (!s) {
        return FB_ERR_NOMEM;
    }
    const size_t n = (size_t)m->n, np = (size_t)m->np, nz = (size_t)m->zoff[m->np];
    double** vecs[] = {&s->F, &s->tmp, &s->lin};
    s->vectors = calloc(FB_INTEGRATOR_VECTORS * n, sizeof(double));
    int ok = s->vectors != NULL;
    for (size_t i = 0; i < sizeof vecs / sizeof vecs[0]; ++i) {
        *vecs[i] = calloc(n, sizeof(double));
        ok = ok && *vecs[i];
    }
    if (ok) {
        fb_integrator_bind(&s->in, m->n, &m->ga, m->run.max_iterations, m->run.tolerance * m->g,
                           s->vectors);
    }
    s->jw_blocks = calloc(np * 9, sizeof(double));
    s->cur_blocks = calloc(np * 9, sizeof(double));
    s->zeta_now = calloc(nz, sizeof(double));
    s->zeta_prev = calloc(nz, sizeof(double));
    s->zeta_alpha = calloc(nz, sizeof(double));
    s->ch_now = calloc(np * NCH, sizeof(double));
    s->ch_prev = calloc(np * NCH, sizeof(double));
    s->ch_alpha = calloc(np * NCH, sizeof(double));
    s->cursor = calloc(np + 1, sizeof *s->cursor);
    s->loads = calloc(np, sizeof *s->loads);
    s->deck = calloc(np, sizeof *s->deck);
    s->ds = calloc(np + 1, sizeof *s->ds);
    s->body_xa = calloc(np * 12, sizeof(double));
    s->ring = calloc(m->mem_off[m->np] > 0 ? m->mem_off[m->np] : 1, sizeof(double));
    s->newest = calloc(np, sizeof *s->newest);
    s->filled = calloc(np, sizeof *s->filled);
    s->hist = calloc(np * 6, sizeof(double));
    s->hist_prev = calloc(np * 6, sizeof(double));
    s->mem_alpha = calloc(np * 6, sizeof(double));
    s->wet = calloc(np, sizeof *s->wet);
    const size_t qc = 3 * (size_t)m->low_rank_max;
    s->cap_R = calloc(qc * qc, sizeof(double));
    s->cap_T = calloc(qc * qc, sizeof(double));
    s->cap_w = calloc(2 * qc, sizeof(double));
    ok = ok && s->wet && s->cap_R && s->cap_T && s->cap_w && s->ds && s->body_xa;
    ok = ok && s->ring && s->newest && s->filled && s->hist && s->hist_prev && s->mem_alpha;
    ok = ok && s->jw_blocks && s->cur_blocks && s->zeta_now && s->zeta_prev && s->zeta_alpha &&
         s->ch_now && s->ch_prev && s->ch_alpha && s->cursor && s->loads && s->deck &&
         fb_beam_band_create(m->bridge->beam, &s->Jw) == FB_OK &&
         fb_beam_band_ldl_create(m->J0f, &s->Jwl) == FB_OK;
    for (int p = 0; ok && p < m->np; ++p) {
        ok = fb_forcing_cursor_create(fb_sim_forcing(m->body[p]), s->cursor + p) == FB_OK &&
             fb_sim_deck_state_create(m->body[p], s->ds + p) == FB_OK;
    }
    if (!ok) {
        fb_bridge_sim_state_destroy(s);
        return FB_ERR_NOMEM;
    }

    /* At rest at t = -ramp with the waves of step 0. */
    s->t = -m->first_output * m->run.dt;
    for (int p = 0; p < m->np; ++p) {
        fb_forcing_at(fb_sim_forcing(m->body[p]), s->cursor[p], 0, s->ch_now + NCH * p,
                      s->zeta_now + m->zoff[p]);
    }
    fb_bridge_sim_state_set(m, s, NULL, NULL);
    *out = s;
    return FB_OK;
}

void fb_bridge_sim_state_set(const fbBridgeSim* m, fbBridgeSimState* s, const double* u,
                             const double* v) {
    const size_t bytes = (size_t)m->n * sizeof(double);
    if (u) {
        memcpy(s->in.x, u, bytes);
    } else {
        memset(s->in.x, 0, bytes);
    }
    if (v) {
        memcpy(s->in.v, v, bytes);
    } else {
        memset(s->in.v, 0, bytes);
    }
    memset(s->in.a, 0, bytes);

    /* The radiation memory starts afresh: earlier velocities count as zero (as at the start of
     * a run), the ring's first row holds each body's velocity now. */
    const fbBeam* beam = m->bridge->beam;
    memset(s->ring, 0, m->mem_off[m->np] * sizeof(double));
    memset(s->hist, 0, 6 * (size_t)m->np * sizeof(double));
    memset(s->hist_prev, 0, 6 * (size_t)m->np * sizeof(double));
    memset(s->mem_alpha, 0, 6 * (size_t)m->np * sizeof(double));
    for (int p = 0; p < m->np; ++p) {
        s->newest[p] = 0;
        s->filled[p] = 1;
        if (m->mem_rows[p] > 0) {
            double ug[6], vb[6];
            fb_beam_node_motion(beam, s->in.v, m->bridge->pontoons[p].body_node, ug);
            to_body(m->R + 9 * p, ug, vb);
            for (int j = 0; j < 6; ++j) {
                s->ring[m->mem_off[p] + (size_t)j * (size_t)m->mem_rows[p]] = vb[j];
            }
        }
    }

    /* M a = F(x, v, 0) - C v - K x; the deck's water inertia is left out. */
    if (m->Mf) {
        body_loads(m, s, s->zeta_now, s->ch_now, s->in.x, s->in.v, s->in.a, s->F, NULL, 0.0, 0.0,
                   0);
        fb_beam_band_multiply(m->C, s->in.v, s->tmp);
        for (int i = 0; i < m->n; ++i) {
            s->in.a[i] = s->F[i] - s->tmp[i];
        }
        fb_beam_band_multiply(m->K, s->in.x, s->tmp);
        for (int i = 0; i < m->n; ++i) {
            s->in.a[i] -= s->tmp[i];
        }
        fb_beam_band_solve(m->Mf, s->in.a, 1);
    }
    memcpy(s->in.a_prev, s->in.a, bytes);
    end_deck_loads(m, s, 0, NULL, 0);
}

/* Cholesky factor of a symmetric positive definite m x m matrix (row-major, leading dimension
 * ld; the lower triangle is read and overwritten). Returns 0, or 1 when it is not positive
 * definite. */
static int dense_cholesky(int m, double* A, int ld) {
    for (int j = 0; j < m; ++j) {
        double d = A[ld * j + j];
        for (int k = 0; k < j; ++k) {
            d -= A[ld * j + k] * A[ld * j + k];
        }
        if (!(d > 0.0)) {
            return 1;
        }
        d = sqrt(d);
        A[ld * j + j] = d;
        for (int i = j + 1; i < m; ++i) {
            double v = A[ld * i + j];
            for (int k = 0; k < j; ++k) {
                v -= A[ld * i + k] * A[ld * j + k];
            }
            A[ld * i + j] = v / d;
        }
    }
    return 0;
}

/* x = L^-1 x and x = L^-T x with a lower factor of dense_cholesky. */
static void dense_lower_solve(int m, const double* L, int ld, double* x) {
    for (int i = 0; i < m; ++i) {
        double v = x[i];
        for (int k = 0; k < i; ++k) {
            v -= L[ld * i + k] * x[k];
        }
        x[i] = v / L[ld * i + i];
    }
}

static void dense_upper_solve(int m, const double* L, int ld, double* x) {
    for (int i = m - 1; i >= 0; --i) {
        double v = x[i];
        for (int k = i + 1; k < m; ++k) {
            v -= L[ld * k + i] * x[k];
        }
        x[i] = v / L[ld * i + i];
    }
}

/* Prepares the low-rank form of J = J0 + U_W D_W U_W^T for the current blocks: the wet pontoons,
 * V_WW = Lv Lv^T and T = I + Lv^T D_W Lv = Lt Lt^T (J is positive definite exactly when T is).
 * Returns 0, or 1 when it does not apply (then the band is refactored). */
static int low_rank_prepare(const fbBridgeSim* m, fbBridgeSimState* s) {
    const int q = 3 * m->np, qc = 3 * m->low_rank_max;
    s->nw = 0;
    for (int p = 0; p < m->np; ++p) {
        const double* b = s->cur_blocks + 9 * p;
        int wet = 0;
        for (int i = 0; i < 9; ++i) {
            wet = wet || b[i] != 0.0;
        }
        if (wet) {
            if (m->u_dof[6 * p] == -2 || s->nw == m->low_rank_max) {
                return 1;
            }
            s->wet[s->nw++] = p;
        }
    }
    const int w = 3 * s->nw;
    double *Lv = s->cap_R, *T = s->cap_T;
    for (int a = 0; a < w; ++a) {
        for (int c = 0; c <= a; ++c) {
            Lv[qc * a + c] = m->V[(size_t)q * (size_t)(3 * s->wet[a / 3] + a % 3) +
                                  (size_t)(3 * s->wet[c / 3] + c % 3)];
        }
    }
    if (dense_cholesky(w, Lv, qc) != 0) {
        return 1;
    }
    /* T = I + Lv^T (D Lv), D block-diagonal (3 x 3 per wet pontoon). */
    for (int i = 0; i < w; ++i) {
        for (int j = 0; j <= i; ++j) {
            double sum = i == j ? 1.0 : 0.0;
            for (int r = i; r < w; ++r) {
                const double* b = s->cur_blocks + 9 * s->wet[r / 3];
                const int r0 = r - r % 3;
                double dl = 0.0; /* (D Lv)[r][j] */
                for (int t = r0; t < r0 + 3; ++t) {
                    dl += t >= j ? b[3 * (r % 3) + t - r0] * Lv[qc * t + j] : 0.0;
                }
                sum += Lv[qc * r + i] * dl;
            }
            T[qc * i + j] = sum;
        }
    }
    return dense_cholesky(w, T, qc);
}

/* r = J^-1 r with J = J0 + U_W D_W U_W^T: y = J0^-1 r, then
 * J^-1 r = y - Z_W Lv^-T (I - T^-1) Lv^-1 U_W^T y (Woodbury). */
static void low_rank_solve(const fbBridgeSim* m, fbBridgeSimState* s, double* r) {
    const int qc = 3 * m->low_rank_max, w = 3 * s->nw;
    const size_t n = (size_t)m->n;
    double *c = s->cap_w, *u = s->cap_w + qc;
    fb_beam_band_ldl_solve(m->J0l, r);
    for (int a = 0; a < w; ++a) {
        const int p = s->wet[a / 3], k = a % 3;
        const int* dof = m->u_dof + 6 * p;
        const double* val = m->u_val + 18 * p;
        double sum = 0.0;
        for (int j = 0; j < 6 && dof[j] >= 0; ++j) {
            sum += val[3 * j + k] * r[dof[j]];
        }
        c[a] = sum;
    }
    dense_lower_solve(w, s->cap_R, qc, c);
    memcpy(u, c, (size_t)w * sizeof *u);
    dense_lower_solve(w, s->cap_T, qc, u);
    dense_upper_solve(w, s->cap_T, qc, u);
    for (int a = 0; a < w; ++a) {
        c[a] -= u[a];
    }
    dense_upper_solve(w, s->cap_R, qc, c);
    for (int a = 0; a < w; ++a) {
        const double* z = m->Z + n * (size_t)(3 * s->wet[a / 3] + a % 3);
        const double sa = c[a];
        for (size_t i = 0; i < n; ++i) {
            r[i] -= sa * z[i];
        }
    }
}

/* The iteration matrix's kinds: J0's factor (no deck adds to it), J0's with the low-rank update
 * of the wet decks, the state's band refactored with them. */
enum { JW_LINEAR, JW_LOW_RANK, JW_BAND };

/* Chooses the iteration matrix: the model's when no deck adds to it, the state's when it holds
 * these blocks, else the low-rank update of J0 with the current blocks, or (when that does not
 * apply) the state's band refactored with them. */
static int iteration_matrix(const fbBridgeSim* m, fbBridgeSimState* s) {
    const size_t nb = 9 * (size_t)m->np;
    int any = 0;
    for (size_t i = 0; i < nb && !any; ++i) {
        any = s->cur_blocks[i] != 0.0;
    }
    if (!any) {
        return JW_LINEAR;
    }
    if (s->jw_valid && memcmp(s->jw_blocks, s->cur_blocks, nb * sizeof(double)) == 0) {
        return s->jw_low_rank ? JW_LOW_RANK : JW_BAND;
    }
    if (!s->low_rank_off && low_rank_prepare(m, s) == 0) {
        s->low_rank_updates++;
        memcpy(s->jw_blocks, s->cur_blocks, nb * sizeof(double));
        s->jw_valid = 1;
        s->jw_low_rank = 1;
        return JW_LOW_RANK;
    }

    /* J0 plus each wet deck's block rotated to the global frame at its body node. */
    fb_beam_band_combine(s->Jw, 1.0, m->J0, 0.0, NULL, 0.0, NULL);
    for (int p = 0; p < m->np; ++p) {
        const double* b = s->cur_blocks + 9 * p;
        double B[36], G[36];
        int wet = 0;
        memset(B, 0, sizeof B);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                B[6 * (2 + i) + 2 + j] = b[3 * i + j];
                wet = wet || b[3 * i + j] != 0.0;
            }
        }
        if (wet) {
            fb_bridge_rotate_block(m->R + 9 * p, B, G);
            fb_beam_band_add_block(m->bridge->beam, s->Jw, m->bridge->pontoons[p].body_node, G);
        }
    }
    s->factorisations++;
    s->jw_low_rank = 0;
    if (fb_beam_band_factor(s->Jw) != FB_OK) {
        s->jw_valid = 0;
        return JW_LINEAR; /* modified Newton on the linear part */
    }
    fb_beam_band_ldl_set(s->Jwl, s->Jw);
    memcpy(s->jw_blocks, s->cur_blocks, nb * sizeof(double));
    s->jw_valid = 1;
    return JW_BAND;
}

/* r = J^-1 r with the iteration matrix of that kind. */
static void iteration_solve(const fbBridgeSim* m, fbBridgeSimState* s, int kind, double* r) {
    if (kind == JW_LOW_RANK) {
        low_rank_solve(m, s, r);
    } else {
        fb_beam_band_ldl_solve(kind == JW_BAND ? s->Jwl : m->J0l, r);
    }
}

/* lin += dlin, r = F - lin (distinct vectors of n values). */
static void residual(int n, const double* restrict F, const double* restrict dlin,
                     double* restrict lin, double* restrict r) {
    for (int i = 0; i < n; ++i) {
        lin[i] += dlin[i];
        r[i] = F[i] - lin[i];
    }
}

/* A step's context for the integrator's functions (integrator.h). */
typedef struct BridgeStep {
    const fbBridgeSim* m;
    fbBridgeSimState* s;
} BridgeStep;

/* The residual's right-hand side -R = F(x_f, v_f, a_m) - (M a_m + C v_f + K x_f), with the wet
 * decks' blocks of the iteration matrix. The linear part is formed in the first iteration; x_f,
 * v_f and a_m are linear in a_{n+1} with the slopes of J0, so later iterations add J0 da (the
 * last correction, in->r), one product for three (docs/theory.md, "The bridge's step, fast").
 * Held: the structure held still, the loads evaluated (the decks' water advanced) at rest. */
static int bridge_residual(void* ctx, fbIntegrator* in, int it) {
    const BridgeStep* c = ctx;
    const fbBridgeSim* m = c->m;
    fbBridgeSimState* s = c->s;
    const int n = in->n;
    double dm, dv, dx;
    fb_galpha_slopes(&m->ga, &dm, &dv, &dx);
    (void)dv; /* the damping's slope is in J0 */
    const int implicit = m->run.deck == FB_DECK_IMPLICIT;
    body_loads(m, s, s->zeta_alpha, s->ch_alpha, in->xf, in->vf, in->amid, s->F,
               implicit ? s->cur_blocks : NULL, dm, dx, 1);
    if (s->hold) {
        return FB_RESIDUAL_HELD;
    }
    if (it == 1) {
        fb_beam_band_diag_multiply(m->Md, in->amid, s->lin);
        fb_beam_band_diag_multiply(m->Cd, in->vf, s->tmp);
        for (int i = 0; i < n; ++i) {
            s->lin[i] += s->tmp[i];
        }
        fb_beam_band_diag_multiply(m->Kd, in->xf, s->tmp);
    } else {
        fb_beam_band_diag_multiply(m->J0d, in->r, s->tmp);
    }
    residual(n, s->F, s->tmp, s->lin, in->r);
    return FB_RESIDUAL_SOLVE;
}

/* r = J^-1 r with the iteration matrix: chosen in the first iteration, and again when the
 * iterations stop contracting (the decks' tangents have moved on). */
static fbStatus bridge_solve(void* ctx, fbIntegrator* in, int it, char* msg, size_t msg_size) {
    (void)msg;
    (void)msg_size;
    const BridgeStep* c = ctx;
    if (c->m->run.deck == FB_DECK_IMPLICIT && (it == 1 || it % 4 == 0)) {
        c->s->jkind = iteration_matrix(c->m, c->s);
    }
    iteration_solve(c->m, c->s, c->s->jkind, in->r);
    return FB_OK;
}

/* The memory rings take each body's new velocity (body frame). */
static void bridge_accepted(void* ctx, const fbIntegrator* in) {
    const BridgeStep* c = ctx;
    const fbBridgeSim* m = c->m;
    fbBridgeSimState* s = c->s;
    for (int p = 0; p < m->np; ++p) {
        const int rows = m->mem_rows[p];
        if (rows == 0) {
            continue;
        }
        double ug[6], vb[6];
        fb_beam_node_motion(m->bridge->beam, in->v1, m->bridge->pontoons[p].body_node, ug);
        to_body(m->R + 9 * p, ug, vb);
        double* ring = s->ring + m->mem_off[p];
        for (int j = 0; j < 6; ++j) {
            ring[(size_t)j * (size_t)rows + (size_t)s->newest[p]] = vb[j];
        }
        fb_sim_memory_advance(m->body[p], ring, s->newest[p]);
        memcpy(s->hist_prev + 6 * p, s->hist + 6 * p, 6 * sizeof(double));
    }
}

static const fbIntegratorOps bridge_ops = {bridge_residual, bridge_solve, bridge_accepted};

fbStatus fb_bridge_sim_step(const fbBridgeSim* m, fbBridgeSimState* s, char* msg, size_t msg_size) {
    const double dt = m->run.dt, af = m->ga.af;
    const int n = m->n;
    const int nz = m->zoff[m->np];

    /* The waves at the new time and at the alpha point, for every body. */
    double* swap = s->zeta_prev;
    s->zeta_prev = s->zeta_now;
    s->zeta_now = swap;
    swap = s->ch_prev;
    s->ch_prev = s->ch_now;
    s->ch_now = swap;
    for (int p = 0; p < m->np; ++p) {
        fb_forcing_at(fb_sim_forcing(m->body[p]), s->cursor[p], s->in.step + 1, s->ch_now + NCH * p,
                      s->zeta_now + m->zoff[p]);
    }
    fb_galpha_at_alpha(af, NCH * m->np, s->ch_now, s->ch_prev, s->ch_alpha);
    fb_galpha_at_alpha(af, nz, s->zeta_now, s->zeta_prev, s->zeta_alpha);

    /* Radiation memory: each body's part of the force at t_{n+1} from the velocities before it
     * (the ring's new row, for v_{n+1}, is skipped), taken at the alpha point with t_n's. */
    for (int p = 0; p < m->np; ++p) {
        const int rows = m->mem_rows[p];
        if (rows == 0) {
            continue;
        }
        s->newest[p] = (s->newest[p] + 1) % rows;
        s->filled[p] = s->filled[p] < rows ? s->filled[p] + 1 : rows;
        double* h = s->hist + 6 * p;
        fb_sim_memory_history(m->body[m->mem_body[p]], s->ring + m->mem_off[p], s->newest[p],
                              s->filled[p], h);
        for (int i = 0; i < 6; ++i) {
            s->mem_alpha[6 * p + i] = -((1.0 - af) * h[i] + af * s->hist_prev[6 * p + i]);
        }
    }

    /* Each body's deck model starts the step from its motion at t_n. */
    for (int p = 0; p < m->np; ++p) {
        pontoon_motion(m, p, s->in.x, s->body_xa + 12 * p);
        pontoon_motion(m, p, s->in.a, s->body_xa + 12 * p + 6);
        fb_sim_deck_step_begin(s->ds[p]);
    }

    /* The step: Newton iterations on the new acceleration (integrator.h), modified Newton on
     * the band. */
    s->jkind = JW_LINEAR;
    BridgeStep c = {m, s};
    fbStatus st = fb_integrator_step(&s->in, &bridge_ops, &c, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    s->t = (s->in.step - m->first_output) * dt;
    st = end_deck_loads(m, s, 1, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }

    /* Non-finite or runaway states end the run with the time named. */
    for (int i = 0; i < n; ++i) {
        if (!isfinite(s->in.x[i]) || !isfinite(s->in.v[i]) || fabs(s->in.x[i]) > 1e3) {
            if (msg && msg_size) {
                snprintf(msg, msg_size,
                         "t = %.6g s: the bridge's motion became %s (%g at reduced dof %d); the "
                         "run is unstable (reduce simulation.dt or check the case)",
                         s->t, isfinite(s->in.x[i]) ? "too large" : "non-finite", s->in.x[i], i);
            }
            return FB_ERR_NUMERIC;
        }
    }
    return FB_OK;
}

double fb_bridge_sim_time(const fbBridgeSimState* s) {
    return s->t;
}

const double* fb_bridge_sim_displacement(const fbBridgeSimState* s) {
    return s->in.x;
}

const double* fb_bridge_sim_velocity(const fbBridgeSimState* s) {
    return s->in.v;
}

const double* fb_bridge_sim_acceleration(const fbBridgeSimState* s) {
    return s->in.a;
}

void fb_bridge_sim_sample(const fbBridgeSim* m, const fbBridgeSimState* s, int p,
                          fbSimSample* out) {
    const fbBeam* beam = m->bridge->beam;
    const int node = m->bridge->pontoons[p].body_node;
    const double* R = m->R + 9 * p;
    double ug[6];
    memset(out, 0, sizeof *out);
    out->t = s->t;
    out->zeta = s->zeta_now[m->zoff[p] + m->ncell[p]];
    fb_beam_node_motion(beam, s->in.x, node, ug);
    to_body(R, ug, out->eta);
    fb_beam_node_motion(beam, s->in.v, node, ug);
    to_body(R, ug, out->eta_dot);
    fb_beam_node_motion(beam, s->in.a, node, ug);
    to_body(R, ug, out->eta_acc);
    out->deck = s->deck[p];
    memcpy(out->exc, s->loads[p].exc, sizeof out->exc);
    memcpy(out->visc, s->loads[p].visc, sizeof out->visc);
    out->iterations = s->in.iterations;
}

long fb_bridge_sim_unconverged_steps(const fbBridgeSimState* s) {
    return s->in.unconverged;
}

long fb_bridge_sim_factorisations(const fbBridgeSimState* s) {
    return s->factorisations;
}

long fb_bridge_sim_low_rank_updates(const fbBridgeSimState* s) {
    return s->low_rank_updates;
}

void fb_bridge_sim_state_low_rank(fbBridgeSimState* s, int on) {
    s->low_rank_off = !on;
    s->jw_valid = 0;
}

void fb_bridge_sim_state_hold(const fbBridgeSim* m, fbBridgeSimState* s, int on) {
    s->hold = on;
    if (on) {
        const size_t bytes = (size_t)m->n * sizeof(double);
        memset(s->in.x, 0, bytes);
        memset(s->in.v, 0, bytes);
        memset(s->in.a, 0, bytes);
        memset(s->in.a_prev, 0, bytes);
        end_deck_loads(m, s, 0, NULL, 0);
    }
}

int fb_bridge_sim_deck_flow(const fbBridgeSim* m, const fbBridgeSimState* s, int p, double* water,
                            double* inflow, double* outflow) {
    return fb_sim_deck_state_flow(m->body[p], s->ds[p], water, inflow, outflow);
}

int fb_bridge_sim_flow_depth(const fbBridgeSim* m, const fbBridgeSimState* s, int p, double* h) {
    return fb_sim_deck_state_depth(m->body[p], s->ds[p], h);
}

double fb_bridge_sim_energy(const fbBridgeSim* m, const fbBridgeSimState* s) {
    return 0.5 * (band_quad(m->M, s->in.v) + band_quad(m->K, s->in.x));
}

/* ---- Girder stations ---------------------------------------------------------------------- */

fbStatus fb_bridge_station_locate(const fbBridge* b, double s, fbBridgeStation* out) {
    const double* st = b->girder_station;
    int G = b->girder_node_count;
    double length = st[G - 1], tol = 1e-9 * length;
    if (!isfinite(s) || s < -tol || s > length + tol) {
        return FB_ERR_INVALID;
    }
    /* The first element whose end lies at or beyond s; on a node (within tol) exactly there. */
    int e = 0;
    while (e + 1 < b->girder_elements && st[e + 1] < s - tol) {
        ++e;
    }
    out->s = s;
    out->element = e;
    if (fabs(s - st[e + 1]) <= tol) {
        out->xi = 1.0;
    } else if (fabs(s - st[e]) <= tol) {
        out->xi = 0.0;
    } else {
        out->xi = (s - st[e]) / (st[e + 1] - st[e]);
    }
    return FB_OK;
}

fbBridgeStation fb_bridge_station_at_pontoon(const fbBridge* b, int p) {
    fbBridgeStation st = {b->pontoons[p].station, b->pontoons[p].girder_node - 1, 1.0};
    return st;
}

void fb_bridge_station_forces(const fbBridge* b, const fbBridgeStation* st, const double* u,
                              double out[4]) {
    fbBeamForces f;
    fb_beam_element_forces(b->beam, u, st->element, &f);
    /* Linear between the ends: exact for the element's own equilibrium (end loads only). */
    if (st->xi == 1.0) {
        out[0] = f.N[1];
        out[1] = f.T[1];
        out[2] = f.My[1];
        out[3] = f.Mz[1];
        return;
    }
    double a = 1.0 - st->xi, c = st->xi;
    out[0] = a * f.N[0] + c * f.N[1];
    out[1] = a * f.T[0] + c * f.T[1];
    out[2] = a * f.My[0] + c * f.My[1];
    out[3] = a * f.Mz[0] + c * f.Mz[1];
}
