/* The bridge's check before a run (fb_bridge_run_check_balance): the static balance of the whole
 * bridge, the pontoons' buoyancy minus weight plus body.load carried by the girder, the
 * hydrostatics, body.springs and the moorings together (fb_bridge_sim_static), must leave every
 * pontoon near its waterline, as fb_run_check_balance asks of one pontoon. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/bridge_run.h>
#include <freeboard/run.h>
#include "bridge_run_private.h"
#include "internal.h"

/* Pontoon p's static load (fb_sim_static_balance, body frame) in the global frame: Q^T F with
 * Q = diag(R, R), R's rows the body axes (sin h, -cos h, 0), (cos h, sin h, 0), (0, 0, 1). */
static void static_load_global(const fbSim* sim, double heading_deg, double out[6]) {
    double load[6], mass, displaced;
    fb_sim_static_balance(sim, load, &mass, &displaced);
    double h = heading_deg * (3.14159265358979323846 / 180.0);
    double R[9] = {sin(h), -cos(h), 0.0, cos(h), sin(h), 0.0, 0.0, 0.0, 1.0};
    for (int b = 0; b < 2; ++b) {
        for (int i = 0; i < 3; ++i) {
            out[3 * b + i] =
                R[i] * load[3 * b] + R[3 + i] * load[3 * b + 1] + R[6 + i] * load[3 * b + 2];
        }
    }
}

/* The heave of pontoon p's body origin [m] (z is the same axis in both frames) from u. */
static double pontoon_heave(const fbBridge* bridge, const double* u, int p) {
    double g[6];
    fb_beam_node_motion(bridge->beam, u, bridge->pontoons[p].body_node, g);
    return g[2];
}

/* The sentence for pontoon p settling `offset` [m] (up > 0) beyond its limit. */
static fbStatus balance_fail(const fbBridgeSim* model, int p, double offset, double limit,
                             double net, char* msg, size_t msg_size) {
    double load[6], mass, displaced;
    fb_sim_static_balance(fb_bridge_sim_pontoon(model, p), load, &mass, &displaced);
    return fb_fail(FB_ERR_INVALID, msg, msg_size,
                   "body.mass: %.4g kg is %.3g %% of a pontoon's displaced mass %.4g kg (rho x the "
                   "volume below the waterline): the pontoons' buoyancy minus weight plus "
                   "body.load is %.4g N over the bridge, and carried by the girder, the "
                   "hydrostatics, body.springs and the moorings together the bridge would settle "
                   "%.3g m %s at pontoon %d (p%02d), beyond half its %s (%.3g m), outside the "
                   "model's range: give a body.mass that the buoyancy carries (0: freeboard's own "
                   "balance; a mass in tonnes?), or the body.load or body.springs that carry the "
                   "difference",
                   mass, 100.0 * mass / displaced, displaced, net, fabs(offset),
                   offset > 0.0 ? "upwards" : "downwards", p + 1, p + 1,
                   offset > 0.0 ? "draft" : "freeboard", limit);
}

fbStatus fb_bridge_run_check_balance(const fbBridgeSim* model, double draft, double freeboard,
                                     const double* extra, char* msg, size_t msg_size) {
    const fbBridge* bridge = fb_bridge_sim_bridge(model);
    int np = fb_bridge_sim_pontoon_count(model);
    int n = fb_beam_dof_count(bridge->beam);

    /* The static loads at the body origins (global frame) and their vertical sum. */
    double* loads = calloc((size_t)np * 6, sizeof *loads);
    double* u = malloc((size_t)(n > 0 ? n : 1) * sizeof *u);
    if (loads == NULL || u == NULL) {
        free(loads);
        free(u);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge's balance");
    }
    double net = 0.0, largest = 0.0;
    for (int p = 0; p < np; ++p) {
        static_load_global(fb_bridge_sim_pontoon(model, p), bridge->pontoons[p].heading,
                           loads + 6 * p);
        for (int k = 0; k < 6 && extra != NULL; ++k) {
            loads[6 * p + k] += extra[6 * p + k];
        }
        net += loads[6 * p + 2];
        for (int k = 0; k < 6; ++k) {
            largest = fmax(largest, fabs(loads[6 * p + k]));
        }
    }

    /* The bridge's static response; a stiffness without a static solution (a mechanism: free
     * ends and no moorings) leaves each pontoon on its own waterplane, as for one pontoon. */
    fbStatus st = FB_OK;
    if (largest > 0.0) {
        st = fb_bridge_sim_static(model, loads, u);
    }
    if (largest > 0.0 && st == FB_ERR_NUMERIC) {
        st = FB_OK;
        for (int p = 0; p < np && st == FB_OK; ++p) {
            st = fb_run_check_balance(fb_bridge_sim_pontoon(model, p), draft, freeboard, msg,
                                      msg_size);
        }
        largest = 0.0;
    } else if (st == FB_ERR_NOMEM) {
        fb_fail(st, msg, msg_size, "out of memory for the bridge's static response");
    }

    /* The pontoon that settles furthest beyond half its draft (up) or freeboard (down). */
    int worst = -1;
    double worst_ratio = 1.0, worst_offset = 0.0;
    for (int p = 0; st == FB_OK && largest > 0.0 && p < np; ++p) {
        double offset = pontoon_heave(bridge, u, p);
        double limit = offset > 0.0 ? 0.5 * draft : 0.5 * freeboard;
        double ratio = fabs(offset) / limit;
        if (!(ratio <= worst_ratio)) {
            worst = p;
            worst_ratio = ratio;
            worst_offset = offset;
        }
    }
    if (st == FB_OK && worst >= 0) {
        st = balance_fail(model, worst, worst_offset,
                          worst_offset > 0.0 ? 0.5 * draft : 0.5 * freeboard, net, msg, msg_size);
    }
    free(loads);
    free(u);
    return st;
}
