/* The coupled bridge's model (docs/theory.md, "The coupled bridge"): the girder's beam model with
 * one single-pontoon model per pontoon, their matrices rotated into the global bands, the
 * radiation memory per pontoon, the iteration matrix J0 and its factor, the low-rank update's
 * columns; its definitions' defaults and checks, and its queries. The state and the step are
 * bridge_step.c, the girder stations bridge_station.c. */
#include <freeboard/bridge_sim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_private.h"
#include "bridge_sim_private.h"
#include "dense.h"
#include "forcing.h"
#include "integrator.h"
#include "internal.h"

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
    fb_dense_congruence(6, Q, A, G, AQ);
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
