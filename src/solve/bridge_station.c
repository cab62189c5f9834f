/* The girder's stations: the element holding an arc length and the section forces there. */
#include <freeboard/bridge_sim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_private.h"
#include "bridge_sim_private.h"
#include "forcing.h"
#include "integrator.h"
#include "internal.h"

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
