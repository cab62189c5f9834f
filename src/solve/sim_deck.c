/* The deck model in the steps (forcing.h): one code for the pontoon and the bridge; the cell
 * model has no state of its own, the shallow-water model the water on deck. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/sim.h>
#include <freeboard/swe.h>

#include "forcing.h"
#include "integrator.h"
#include "internal.h"
#include "sim_private.h"

/* ---- The deck model in the steps (forcing.h): one code for the pontoon and the bridge ---- */

fbStatus fb_sim_deck_state_create(const fbSim* s, fbSimDeckState** out) {
    *out = NULL;
    fbSimDeckState* d = calloc(1, sizeof *d);
    if (!d) {
        return FB_ERR_NOMEM;
    }
    if (s->swe) {
        d->now = fb_swe_state_create(s->swe);
        d->trial = fb_swe_state_create(s->swe);
        if (!d->now || !d->trial) {
            fb_sim_deck_state_destroy(d);
            return FB_ERR_NOMEM;
        }
    }
    *out = d;
    return FB_OK;
}

void fb_sim_deck_state_destroy(fbSimDeckState* d) {
    if (!d) {
        return;
    }
    fb_swe_state_destroy(d->now);
    fb_swe_state_destroy(d->trial);
    free(d);
}

void fb_sim_deck_step_begin(fbSimDeckState* d) {
    d->have_trial = 0;
}

/* The shallow-water deck in a step: the flow is advanced over the step to the trial end state
 * (x_{n+1}, a_{n+1}, zeta_{n+1}) once, with the first iteration's motion; later iterations
 * correct its loads linearly (the water's inertia and the tangent), which is what resolves the
 * acceleration term in the step. Its loads are taken at the alpha point between t_n (L0) and
 * t_{n+1}; `deck` gets the end loads' matrices. */
static void flow_step_loads(const fbSim* s, fbSimDeckState* d, const double* zeta_end,
                            const double x_n[6], const double a_n[6], const fbDeckLoads* L0,
                            const double x[6], const double a[6], fbDeckLoads* deck) {
    const int nc = fb_deck_cells(s->deck)->count;
    double x1[6], a1[6];
    for (int i = 0; i < 6; ++i) {
        x1[i] = s->ga.af < 1.0 ? (x[i] - s->ga.af * x_n[i]) / (1.0 - s->ga.af) : x[i];
        a1[i] = s->ga.am < 1.0 ? (a[i] - s->ga.am * a_n[i]) / (1.0 - s->ga.am) : a[i];
    }
    fbDeckLoads* L1 = &d->trial_loads;
    if (!d->have_trial) {
        fbDeckInput in = {zeta_end + nc + 1, {x1[2], x1[3], x1[4]}, {a1[2], a1[3], a1[4]}};
        fbSweInput extra = {a1[0], a1[1]};
        if (fb_swe_advance_ex(s->swe, d->now, s->def.dt, &in, &extra, &d->pred, d->trial) !=
            FB_OK) {
            d->failed = 1;
        }
        memcpy(d->x1, x1, sizeof x1);
        memcpy(d->a1, a1, sizeof a1);
        d->have_trial = 1;
    }
    *L1 = d->pred;
    double dxv[3], dav[3];
    for (int k = 0; k < 3; ++k) {
        dxv[k] = x1[2 + k] - d->x1[2 + k];
        dav[k] = a1[2 + k] - d->a1[2 + k];
    }
    double corr[3];
    for (int i = 0; i < 3; ++i) {
        corr[i] = 0.0;
        for (int k = 0; k < 3; ++k) {
            corr[i] += -d->pred.inertia[i][k] * dav[k] + d->pred.tangent[i][k] * dxv[k];
        }
    }
    L1->Fz += corr[0];
    L1->Mx += corr[1];
    L1->My += corr[2];
    const double w1 = 1.0 - s->ga.af, w0 = s->ga.af;
    deck->Fz = w1 * L1->Fz + w0 * L0->Fz;
    deck->Mx = w1 * L1->Mx + w0 * L0->Mx;
    deck->My = w1 * L1->My + w0 * L0->My;
    deck->dFz = w1 * L1->dFz + w0 * L0->dFz;
    deck->dMx = w1 * L1->dMx + w0 * L0->dMx;
    deck->dMy = w1 * L1->dMy + w0 * L0->dMy;
    memcpy(deck->inertia, L1->inertia, sizeof deck->inertia);
    memcpy(deck->tangent, L1->tangent, sizeof deck->tangent);
    memcpy(deck->corr_tangent, L1->corr_tangent, sizeof deck->corr_tangent);
}

double fb_sim_deck_step_loads(const fbSim* s, fbSimDeckState* d, const double* zeta_alpha,
                              const double* zeta_end, const double x_n[6], const double a_n[6],
                              const fbDeckLoads* end_n, const double x[6], const double a[6],
                              double dm, fbDeckLoads* out) {
    if (s->swe) {
        flow_step_loads(s, d, zeta_end, x_n, a_n, end_n, x, a, out);
        return 1.0 - s->ga.af;
    }
    fbDeckInput in = {zeta_alpha, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
    fb_deck_loads(s->deck, &in, out, NULL, NULL);
    return dm;
}

fbStatus fb_sim_deck_step_end(const fbSim* s, fbSimDeckState* d, const double* zeta_end,
                              const double x[6], const double a[6], double t, fbDeckLoads* out,
                              char* msg, size_t msg_size) {
    if (!s->swe || s->def.deck == FB_DECK_OFF) {
        fbDeckInput in = {zeta_end, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
        fb_deck_loads(s->deck, &in, out, NULL, NULL);
        return FB_OK;
    }
    if (s->def.deck == FB_DECK_LAGGED) {
        /* The flow advanced with the accepted motion, for the next step. */
        const int nc = fb_deck_cells(s->deck)->count;
        fbDeckInput in = {zeta_end + nc + 1, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
        fbSweInput extra = {a[0], a[1]};
        d->failed = fb_swe_advance_ex(s->swe, d->now, s->def.dt, &in, &extra, &d->trial_loads,
                                      d->trial) != FB_OK;
    }
    if (d->failed) {
        if (msg && msg_size) {
            snprintf(msg, msg_size,
                     "t = %.6g s: the shallow-water deck model failed (too many sub-steps or "
                     "a non-finite value); try a larger model.swe.dx or a smaller dt",
                     t);
        }
        return FB_ERR_NUMERIC;
    }
    fbSweState* tmp = d->now;
    d->now = d->trial;
    d->trial = tmp;
    *out = d->trial_loads;
    return FB_OK;
}

void fb_sim_deck_loads_now(const fbSim* s, const fbSimDeckState* d, const double* zeta,
                           const double x[6], const double a[6], fbDeckLoads* out) {
    const int nc = fb_deck_cells(s->deck)->count;
    fbDeckInput in = {zeta, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
    fb_deck_loads(s->deck, &in, out, NULL, NULL);
    if (s->swe && s->def.deck != FB_DECK_OFF) {
        /* The flow model's loads of the water on deck now. */
        in.zeta = zeta + nc + 1;
        fb_swe_loads(s->swe, d->now, &in, out);
    }
}

int fb_sim_deck_state_flow(const fbSim* s, const fbSimDeckState* d, double* water, double* inflow,
                           double* outflow) {
    if (!s->swe || !d || !d->now) {
        return 0;
    }
    fb_swe_state_mass(s->swe, d->now, water, inflow, outflow);
    return 1;
}

int fb_sim_deck_state_depth(const fbSim* s, const fbSimDeckState* d, double* h) {
    if (!s->swe || !d || !d->now) {
        return 0;
    }
    fb_swe_state_get(s->swe, d->now, h, NULL, NULL);
    return 1;
}
