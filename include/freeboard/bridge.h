/* The floating bridge's structure from a definition (fbBridgeDef): the alignment (straight or an
 * arc), the girder's heights and section zones, the pontoons with their columns, the end
 * conditions, built into a finished beam model (beam.h) with each pontoon's body node
 * (docs/theory.md, "Bridge girder finite elements"). The engine reads no file and prints nothing.
 */
#ifndef FREEBOARD_BRIDGE_H
#define FREEBOARD_BRIDGE_H

#include <stddef.h>

#include <freeboard/beam.h>
#include <freeboard/export.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Most pontoons and section zones of a bridge definition. */
#define FB_BRIDGE_MAX_PONTOONS 128
#define FB_BRIDGE_MAX_ZONES 8

/** End condition at an abutment. */
typedef enum fbBridgeEnd {
    FB_BRIDGE_END_FIXED = 0,  /**< all six dofs held (default) */
    FB_BRIDGE_END_PINNED = 1, /**< the three translations held, rotations free */
    FB_BRIDGE_END_SPRING = 2  /**< a 6x6 spring to the ground (end_springs) */
} fbBridgeEnd;

/** A floating bridge: girder alignment, profile, sections, pontoons, columns, abutments. Each
 * field's comment stands above it. */
typedef struct fbBridgeDef {
    /* Girder length along its axis between the abutments [m], > 0; default 4875 (39 spans of
     * 125 m). */
    double length;
    /* Plan radius of the girder [m]: 0 = straight, > 0 curved towards +y seen from the start
     * (turning left), < 0 turning right; |radius| >= length / pi; default 5000. */
    double radius;
    /* Position of the girder's start (abutment 0) [m]; z is ignored (the heights give it);
     * default (0, 0, 0). */
    double origin[3];
    /* Direction of the girder's tangent at the start [deg, from +x towards +y]; default 0. */
    double direction;
    /* Number of pontoons, [1, FB_BRIDGE_MAX_PONTOONS]; default 38. */
    int pontoon_count;
    /* Arc length of each pontoon from the start [m], increasing, strictly inside (0, length);
     * all zero (the default) = equally spaced, length / (pontoon_count + 1) apart. */
    double stations[FB_BRIDGE_MAX_PONTOONS];
    /* Angle of each pontoon's long axis from the girder's horizontal normal at its station
     * [deg]; default 0: the long axis across the girder, as in the memo's frame. */
    double heading_offset[FB_BRIDGE_MAX_PONTOONS];
    /* Height of the girder's axis (section centroid) above still water at each pontoon [m],
     * each > deck_height + girder_depth / 2; all zero (the default) = the default profile at
     * the stations: 14 + 22 (1 - s / 1500 m) for s < 1500 m, else 14 (the approach to the
     * cable-stayed span at the start). */
    double heights[FB_BRIDGE_MAX_PONTOONS];
    /* Heights of the girder's axis at the two abutments [m]; default 36, 14. */
    double end_heights[2];
    /* End conditions at the two abutments; default both FB_BRIDGE_END_FIXED. */
    fbBridgeEnd ends[2];
    /* With FB_BRIDGE_END_SPRING: the 6x6 springs [N/m, N, N m], row-major, symmetric. */
    double end_springs[2][36];
    /* Girder elements per span (between pontoons, and between an abutment and its pontoon),
     * [4, 1000]; default 4. */
    int elements_per_span;
    /* Section zones along the girder, [1, FB_BRIDGE_MAX_ZONES]; default 1. */
    int zone_count;
    /* Arc length where each zone ends [m], increasing, the last >= length; an element takes the
     * zone of its midpoint; default length. */
    double zone_end[FB_BRIDGE_MAX_ZONES];
    /* Section of each zone; default fb_beam_section_girder(). */
    fbBeamSection zones[FB_BRIDGE_MAX_ZONES];
    /* Depth of the box [m], > 0: the column top is girder_depth / 2 below the axis; default
     * 4.0. */
    double girder_depth;
    /* Height of the pontoon deck (the column foot) above still water [m], >= 0: the pontoon's
     * freeboard; default 3.5. */
    double deck_height;
    /* 1 = columns as rigid links (default), 0 = beam elements with `column`. */
    int rigid_columns;
    /* Column section when not rigid; default fb_beam_section_column(). */
    fbBeamSection column;
    /* Elements per column when not rigid, [1, 100]; default 2. */
    int column_elements;
} fbBridgeDef;

/** The default Bjornafjorden bridge (every value an estimate; docs/theory.md gives the reasons):
 * 38 pontoons at 125 m on a 4875 m girder curved in plan with R = 5000 m, fixed ends, rigid
 * columns, 4 elements per span. */
FB_API fbBridgeDef fb_bridge_def_default(void);

/** Where a pontoon attaches. */
typedef struct fbBridgePontoon {
    double station;    /* arc length along the girder [m] */
    int girder_node;   /* the girder node above it */
    int foot_node;     /* the node at the column foot, on the pontoon deck (deck_height) */
    int body_node;     /* a node at the pontoon's body origin (plan centre in the still waterline,
                          z = 0), rigidly linked to foot_node: add the body's 6x6 blocks and loads
                          here, in the global frame: a body-frame matrix A becomes Q^T A Q with
                          Q = diag(R, R), R's rows the body axes x = (sin h, -cos h, 0),
                          y = (cos h, sin h, 0), z = (0, 0, 1), h = heading */
    double foot[3];    /* position of the column foot [m] */
    double body[3];    /* position of the body origin [m] */
    double heading;    /* direction of the pontoon's long axis (+y of its body frame) in the global
                          frame [deg, from +x towards +y], as fbSimDef.heading */
    double tangent[3]; /* the girder's unit tangent at the station */
} fbBridgePontoon;

/** A built bridge: the (unfinished) model and the pontoons. */
typedef struct fbBridge {
    fbBeam* beam; /* owned; not finished, so blocks and masses may still be added
                     before fb_beam_finish */
    int pontoon_count;
    fbBridgePontoon* pontoons; /* pontoon_count entries (owned) */
    int girder_node_count;     /* girder nodes are 0 .. girder_node_count - 1, start to end */
    int girder_elements;       /* girder elements are 0 .. girder_elements - 1, start to end */
    double* girder_station;    /* arc length of each girder node [m] (owned) */
} fbBridge;

/** Builds the model of a bridge definition. The model is returned unfinished (the caller adds
 * pontoon masses or springs, then calls fb_beam_finish). Returns FB_ERR_INVALID with a sentence
 * naming the field for a bad definition, FB_ERR_NOMEM. Free with fb_bridge_destroy. */
FB_API fbStatus fb_bridge_create(const fbBridgeDef* def, fbBridge** out, char* msg,
                                 size_t msg_size);

/** Frees a bridge and its model. NULL is allowed. */
FB_API void fb_bridge_destroy(fbBridge* bridge);

#ifdef __cplusplus
}
#endif

#endif
