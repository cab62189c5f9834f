/* The floating bridge's beam model from its definition (fbBridgeDef): alignment, girder heights,
 * pontoons, columns, abutments. docs/theory.md, "Bridge girder finite elements". */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/bridge.h>

#include "beam_private.h"
#include "internal.h"
#include "range.h"

/* ---------------------------------------------------------------------------------------------
 * The bridge builder.
 */

/* Default girder heights above still water: 14 m, rising over the first 1500 m to 36 m at the
 * start (the approach to the cable-stayed span; a 1.5 % grade). */
static double default_height(double s) {
    return s < 1500.0 ? 14.0 + 22.0 * (1.0 - s / 1500.0) : 14.0;
}

fbBridgeDef fb_bridge_def_default(void) {
    fbBridgeDef d;
    memset(&d, 0, sizeof d);
    d.length = 4875.0;
    d.radius = 5000.0;
    d.direction = 0.0;
    d.pontoon_count = 38;
    d.end_heights[0] = default_height(0.0);
    d.end_heights[1] = default_height(d.length);
    d.ends[0] = d.ends[1] = FB_BRIDGE_END_FIXED;
    d.elements_per_span = 4;
    d.zone_count = 1;
    d.zone_end[0] = d.length;
    d.zones[0] = fb_beam_section_girder();
    d.girder_depth = 4.0;
    d.deck_height = 3.5;
    d.rigid_columns = 1;
    d.column = fb_beam_section_column();
    d.column_elements = 2;
    return d;
}

/* Plan position (x, y) and tangent direction phi [rad] at arc length s. */
static void alignment(const fbBridgeDef* d, double s, double p[2], double* phi) {
    double phi0 = d->direction * FB_PI / 180.0;
    if (d->radius == 0.0) {
        p[0] = d->origin[0] + s * cos(phi0);
        p[1] = d->origin[1] + s * sin(phi0);
        *phi = phi0;
        return;
    }
    double R = d->radius, f = phi0 + s / R;
    p[0] = d->origin[0] + R * (sin(f) - sin(phi0));
    p[1] = d->origin[1] - R * (cos(f) - cos(phi0));
    *phi = f;
}

void fb_bridge_destroy(fbBridge* bridge) {
    if (bridge == NULL) {
        return;
    }
    fb_beam_destroy(bridge->beam);
    free(bridge->pontoons);
    free(bridge->girder_station);
    free(bridge);
}

/* Checks a bridge definition; fills the stations and heights used (equal spacing and the
 * default profile when given as zeros). */
static fbStatus bridge_check(const fbBridgeDef* d, double* station, double* height, char* msg,
                             size_t msg_size) {
    int P = d->pontoon_count;
    if (fb_range_check("length", d->length, (fbRange)FB_RANGE_BRIDGE_LENGTH, "m", msg, msg_size) !=
        FB_OK) {
        return FB_ERR_INVALID;
    }
    if (!isfinite(d->radius) || (d->radius != 0.0 && fabs(d->radius) < d->length / FB_PI)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "radius = %g: must be 0 (straight) or of magnitude at least length / pi = "
                       "%g m",
                       d->radius, d->length / FB_PI);
    }
    if (!fb_beam_finite3(d->origin) || !isfinite(d->direction)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "origin, direction: must be finite");
    }
    if (P < 1 || P > FB_BRIDGE_MAX_PONTOONS) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "pontoon_count = %d: must be in [1, %d]", P,
                       FB_BRIDGE_MAX_PONTOONS);
    }
    if (fb_range_check("elements_per_span", d->elements_per_span,
                       (fbRange)FB_RANGE_BRIDGE_ELEMENTS_PER_SPAN, NULL, msg, msg_size) != FB_OK) {
        return FB_ERR_INVALID;
    }

    /* Stations: all zero means equal spacing. */
    int any = 0;
    for (int i = 0; i < P; ++i) {
        any |= d->stations[i] != 0.0;
    }
    for (int i = 0; i < P; ++i) {
        station[i] = any ? d->stations[i] : d->length * (i + 1) / (P + 1);
        double prev = i == 0 ? 0.0 : station[i - 1];
        if (!(station[i] > prev) || !(station[i] < d->length)) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "stations[%d] = %g: must increase strictly inside (0, length = %g m)", i,
                           station[i], d->length);
        }
    }

    /* Heights: all zero means the default profile. */
    any = 0;
    for (int i = 0; i < P; ++i) {
        any |= d->heights[i] != 0.0;
    }
    double low = d->deck_height + 0.5 * d->girder_depth;
    for (int i = 0; i < P; ++i) {
        height[i] = any ? d->heights[i] : default_height(station[i]);
        if (!isfinite(height[i]) || !(height[i] > low)) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "heights[%d] = %g: must exceed deck_height + girder_depth / 2 = %g m", i,
                           height[i], low);
        }
        if (!isfinite(d->heading_offset[i])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "heading_offset[%d] = %g: must be finite",
                           i, d->heading_offset[i]);
        }
    }
    if (!isfinite(d->end_heights[0]) || !isfinite(d->end_heights[1])) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "end_heights: must be finite");
    }
    if (fb_range_check("girder_depth", d->girder_depth, (fbRange)FB_RANGE_BRIDGE_GIRDER_DEPTH, "m",
                       msg, msg_size) != FB_OK ||
        fb_range_check("deck_height", d->deck_height, (fbRange)FB_RANGE_BRIDGE_DECK_HEIGHT, "m",
                       msg, msg_size) != FB_OK) {
        return FB_ERR_INVALID;
    }

    /* Ends, zones, columns. */
    for (int k = 0; k < 2; ++k) {
        if (d->ends[k] < FB_BRIDGE_END_FIXED || d->ends[k] > FB_BRIDGE_END_SPRING) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "ends[%d] = %d: must be FB_BRIDGE_END_FIXED, _PINNED or _SPRING", k,
                           (int)d->ends[k]);
        }
        if (d->ends[k] == FB_BRIDGE_END_SPRING && !fb_beam_sym36_valid(d->end_springs[k])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "end_springs[%d]: must be a finite symmetric 6x6 matrix", k);
        }
    }
    if (d->zone_count < 1 || d->zone_count > FB_BRIDGE_MAX_ZONES) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "zone_count = %d: must be in [1, %d]",
                       d->zone_count, FB_BRIDGE_MAX_ZONES);
    }
    for (int z = 0; z < d->zone_count; ++z) {
        char zone[32];
        snprintf(zone, sizeof zone, "zones[%d]", z);
        if (fb_beam_section_check(&d->zones[z], zone, msg, msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
        double prev = z == 0 ? 0.0 : d->zone_end[z - 1];
        if (!(d->zone_end[z] > prev) || !isfinite(d->zone_end[z])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "zone_end[%d] = %g: must increase", z,
                           d->zone_end[z]);
        }
    }
    if (d->zone_end[d->zone_count - 1] < d->length) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "zone_end[%d] = %g: the last zone must reach length = %g m",
                       d->zone_count - 1, d->zone_end[d->zone_count - 1], d->length);
    }
    if (!d->rigid_columns) {
        if (fb_beam_section_check(&d->column, "column", msg, msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
        if (fb_range_check("column_elements", d->column_elements,
                           (fbRange)FB_RANGE_BRIDGE_COLUMN_ELEMENTS, NULL, msg,
                           msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* Height of the girder axis at arc length s: linear between the abutments and the pontoons. */
static double profile(const fbBridgeDef* d, const double* station, const double* height, double s) {
    int P = d->pontoon_count;
    double s0 = 0.0, h0 = d->end_heights[0];
    for (int i = 0; i <= P; ++i) {
        double s1 = i < P ? station[i] : d->length;
        double h1 = i < P ? height[i] : d->end_heights[1];
        if (s <= s1 || i == P) {
            double f = s1 > s0 ? (s - s0) / (s1 - s0) : 0.0;
            return h0 + f * (h1 - h0);
        }
        s0 = s1;
        h0 = h1;
    }
    return h0;
}

fbStatus fb_bridge_create(const fbBridgeDef* def, fbBridge** out, char* msg, size_t msg_size) {
    assert(def != NULL && out != NULL);
    *out = NULL;
    double station[FB_BRIDGE_MAX_PONTOONS], height[FB_BRIDGE_MAX_PONTOONS];
    fbStatus st = bridge_check(def, station, height, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    int P = def->pontoon_count, eps = def->elements_per_span;
    int G = (P + 1) * eps + 1;
    fbBridge* b = calloc(1, sizeof *b);
    if (b == NULL || fb_beam_create(&b->beam) != FB_OK) {
        free(b);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory building the bridge");
    }
    b->pontoons = calloc((size_t)P, sizeof *b->pontoons);
    b->girder_station = malloc((size_t)G * sizeof(double));
    if (b->pontoons == NULL || b->girder_station == NULL) {
        fb_bridge_destroy(b);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory building the bridge");
    }
    b->pontoon_count = P;
    b->girder_node_count = G;
    fbBeam* beam = b->beam;
    const double up[3] = {0.0, 0.0, 1.0};

    /* Girder nodes: eps equal arcs per span, on the arc in plan, on the profile in height. */
    for (int span = 0, g = 0; span <= P; ++span) {
        double s0 = span == 0 ? 0.0 : station[span - 1];
        double s1 = span == P ? def->length : station[span];
        for (int k = span == 0 ? 0 : 1; k <= eps; ++k, ++g) {
            double s = s0 + (s1 - s0) * k / eps, p[2], phi;
            alignment(def, s, p, &phi);
            double x[3] = {p[0], p[1], profile(def, station, height, s)};
            int node = fb_beam_add_node(beam, x);
            const double t[3] = {cos(phi), sin(phi), 0.0};
            if (node < 0 || fb_beam_set_axis(beam, node, t) != FB_OK) {
                fb_bridge_destroy(b);
                return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory building the bridge");
            }
            b->girder_station[g] = s;
        }
    }

    /* Girder elements along the chords, z' up; the zone of each element's midpoint. */
    for (int g = 0; g + 1 < G; ++g) {
        double mid = 0.5 * (b->girder_station[g] + b->girder_station[g + 1]);
        int z = 0;
        while (z + 1 < def->zone_count && mid > def->zone_end[z]) {
            ++z;
        }
        if (fb_beam_add_element(beam, g, g + 1, &def->zones[z], up) < 0) {
            fb_bridge_destroy(b);
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "bridge: girder element %d could not be made (coincident nodes?)", g);
        }
    }
    b->girder_elements = G - 1;

    /* Abutments. */
    for (int k = 0; k < 2; ++k) {
        int node = k == 0 ? 0 : G - 1;
        const int all[6] = {1, 1, 1, 1, 1, 1}, pin[6] = {1, 1, 1, 0, 0, 0};
        fbStatus s2 = def->ends[k] == FB_BRIDGE_END_FIXED ? fb_beam_hold(beam, node, all)
                      : def->ends[k] == FB_BRIDGE_END_PINNED
                          ? fb_beam_hold(beam, node, pin)
                          : fb_beam_add_spring(beam, node, def->end_springs[k]);
        assert(s2 == FB_OK);
        (void)s2;
    }

    /* Pontoons: a column from the girder's underside to the pontoon deck (rigid link or beam
     * elements), and a body node at the waterline rigidly linked to the column foot. */
    for (int i = 0; i < P; ++i) {
        fbBridgePontoon* pt = b->pontoons + i;
        double p[2], phi;
        alignment(def, station[i], p, &phi);
        pt->station = station[i];
        pt->girder_node = (i + 1) * eps;
        pt->tangent[0] = cos(phi);
        pt->tangent[1] = sin(phi);
        pt->tangent[2] = 0.0;
        double hd = phi * 180.0 / FB_PI + 90.0 + def->heading_offset[i];
        pt->heading = fmod(fmod(hd, 360.0) + 360.0, 360.0);
        double foot[3] = {p[0], p[1], def->deck_height};
        double body[3] = {p[0], p[1], 0.0};
        double top[3] = {p[0], p[1], height[i] - 0.5 * def->girder_depth};
        memcpy(pt->foot, foot, sizeof foot);
        memcpy(pt->body, body, sizeof body);
        int ok = 1;
        if (def->rigid_columns) {
            pt->foot_node = fb_beam_add_node(beam, foot);
            ok = pt->foot_node >= 0 &&
                 fb_beam_add_rigid_link(beam, pt->girder_node, pt->foot_node) == FB_OK;
        } else {
            /* The column top hangs rigidly under the girder axis; the column's z' runs along
             * the girder's tangent. */
            int prev = fb_beam_add_node(beam, top);
            ok = prev >= 0 && fb_beam_add_rigid_link(beam, pt->girder_node, prev) == FB_OK;
            for (int k = 1; ok && k <= def->column_elements; ++k) {
                double f = (double)k / def->column_elements;
                double x[3] = {p[0], p[1], top[2] + f * (foot[2] - top[2])};
                int node = fb_beam_add_node(beam, x);
                ok = node >= 0 &&
                     fb_beam_add_element(beam, prev, node, &def->column, pt->tangent) >= 0;
                ok = ok && fb_beam_set_axis(beam, node, pt->tangent) == FB_OK;
                prev = node;
            }
            pt->foot_node = prev;
        }
        pt->body_node = ok ? fb_beam_add_node(beam, body) : -1;
        ok = ok && pt->body_node >= 0 &&
             fb_beam_add_rigid_link(beam, pt->foot_node, pt->body_node) == FB_OK;
        ok = ok && fb_beam_set_axis(beam, pt->foot_node, pt->tangent) == FB_OK &&
             fb_beam_set_axis(beam, pt->body_node, pt->tangent) == FB_OK;
        if (!ok) {
            fb_bridge_destroy(b);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "bridge: pontoon %d could not be attached",
                           i);
        }
    }
    *out = b;
    return FB_OK;
}
