/* The girder's and columns' mass each pontoon carries: the static vertical reactions of the
 * structure's own weight with the structure clamped at the pontoons (bridge_sim.h,
 * fb_bridge_girder_shares; docs/theory.md, "The pontoon mass in a bridge").
 *
 * The structure alone (the bridge's beam model without the pontoons) is loaded by its weight,
 * f = g M u_z with u_z the unit vertical translation of every node, and held in all six dofs at
 * each pontoon's body node by springs k_s much stiffer than the structure there (the column is
 * rigid, or a stiff beam, on a pontoon far stiffer than the girder's spans); the vertical spring's
 * force k_s w_p is pontoon p's reaction R_p, and R_p / g its share. Clamped, each span between two
 * pontoons carries its weight to them as a fixed-ended beam, half to each for a uniform span (the
 * pontoon's tributary half-spans), and the structure is held whatever its ends (free ends too);
 * the abutments take the rest.
 */
#include <freeboard/bridge_sim.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* The supports' stiffness against the largest diagonal of the structure's stiffness: the
 * reactions are those of rigid supports to about 1 / SUPPORT_RATIO (the girder's own stiffness
 * at the node against the spring's; the default bridge's shares change by 1e-9 between 1e3 and
 * 1e4). */
#define SUPPORT_RATIO 1e4

/* The largest diagonal entry of a band (not factored). */
static double band_max_diagonal(const fbBeamBand* A) {
    double top = 0.0;
    for (int j = 0; j < A->n; ++j) {
        top = fmax(top, fabs(A->ab[(size_t)(A->kd + 1) * (size_t)j]));
    }
    return top;
}

/* Loads the finished structure by g M u_z and solves it clamped at the pontoons by k_s; shares
 * into `share` [kg]. */
static fbStatus reactions(const fbBridge* br, double g, double* share, char* msg, size_t msg_size) {
    const fbBeam* beam = br->beam;
    int n = fb_beam_dof_count(beam);
    fbBeamBand* K = NULL;
    double* uz = calloc((size_t)n, sizeof *uz);
    double* f = calloc((size_t)n, sizeof *f);
    fbStatus st = uz && f && fb_beam_band_create(beam, &K) == FB_OK ? FB_OK : FB_ERR_NOMEM;
    if (st != FB_OK) {
        free(uz);
        free(f);
        fb_beam_band_destroy(K);
        return fb_fail(st, msg, msg_size, "out of memory for the girder's shares of mass");
    }
    for (int node = 0; node < fb_beam_node_count(beam); ++node) {
        int d = fb_beam_dof(beam, node, 2);
        if (d >= 0) {
            uz[d] = 1.0;
        }
    }
    fb_beam_band_multiply(fb_beam_mass(beam), uz, f);
    for (int i = 0; i < n; ++i) {
        f[i] *= g;
    }
    fb_beam_band_combine(K, 1.0, fb_beam_stiffness(beam), 0.0, NULL, 0.0, NULL);
    double ks = SUPPORT_RATIO * band_max_diagonal(K), block[36] = {0};
    for (int i = 0; i < 6; ++i) {
        block[7 * i] = ks;
    }
    for (int p = 0; p < br->pontoon_count; ++p) {
        fb_beam_band_add_block(beam, K, br->pontoons[p].body_node, block);
    }
    st = fb_beam_band_factor(K);
    if (st == FB_OK) {
        st = fb_beam_band_solve(K, f, 1);
    }
    for (int p = 0; st == FB_OK && p < br->pontoon_count; ++p) {
        double u[6];
        fb_beam_node_motion(beam, f, br->pontoons[p].body_node, u);
        share[p] = ks * u[2] / g;
    }
    free(uz);
    free(f);
    fb_beam_band_destroy(K);
    if (st != FB_OK) {
        return fb_fail(st, msg, msg_size,
                       "bridge: the girder clamped at its pontoons cannot be solved for the "
                       "pontoons' shares of its weight");
    }
    return FB_OK;
}

/* Builds and finishes the structure of `def`; the largest diagonal of its stiffness into *top
 * when top is not NULL. */
static fbStatus structure(const fbBridgeDef* def, fbBridge** out, double* top, char* msg,
                          size_t msg_size) {
    fbStatus st = fb_bridge_create(def, out, msg, msg_size);
    if (st == FB_OK) {
        st = fb_beam_finish((*out)->beam, msg, msg_size);
    }
    if (st == FB_OK && top) {
        *top = band_max_diagonal(fb_beam_stiffness((*out)->beam));
    }
    if (st != FB_OK) {
        fb_bridge_destroy(*out);
        *out = NULL;
    }
    return st;
}

fbStatus fb_bridge_girder_shares(const fbBridgeDef* def, double g, double* share, char* msg,
                                 size_t msg_size) {
    /* Held ends become springs as stiff as the pontoons' supports on the same dofs, so that the
     * weight of the elements at the abutments is whole in f = g M u_z (a held dof's column of M
     * is not in the model); the end spans' weight then goes partly to the abutments, as it
     * does through held dofs. */
    fbBridge* br = NULL;
    double top = 0.0;
    fbStatus st = structure(def, &br, &top, msg, msg_size);
    fb_bridge_destroy(br);
    br = NULL;
    fbBridgeDef sprung = *def;
    for (int e = 0; st == FB_OK && e < 2; ++e) {
        if (def->ends[e] == FB_BRIDGE_END_SPRING) {
            continue;
        }
        memset(sprung.end_springs[e], 0, sizeof sprung.end_springs[e]);
        for (int i = 0; i < (def->ends[e] == FB_BRIDGE_END_PINNED ? 3 : 6); ++i) {
            sprung.end_springs[e][7 * i] = SUPPORT_RATIO * top;
        }
        sprung.ends[e] = FB_BRIDGE_END_SPRING;
    }
    if (st == FB_OK) {
        st = structure(&sprung, &br, NULL, msg, msg_size);
    }
    if (st == FB_OK) {
        st = reactions(br, g, share, msg, msg_size);
    }
    fb_bridge_destroy(br);
    return st;
}
