/* The range table (private): the allowed values of each numeric field of the engine's
 * definitions, written once.
 *
 * The engine's checks read it (fb_range_check: "alpha = 7: must be in (0, 5]", by field and
 * value) and the case schema's rows take their `.range` from it (case_schema.c), so that
 * fb_case_validate, the loader's messages at a key's line ("case.yml:12:5: model.alpha: ..."),
 * `freeboard init`'s comments and the key table of docs/cli.md (case_write.c) show the same
 * interval. A range a case file gives another meaning (bridge.length 0: 125 m a span) stays in
 * its schema row; the engine checks the resolved value.
 */
#ifndef FREEBOARD_RANGE_H
#define FREEBOARD_RANGE_H

#include <math.h>
#include <stddef.h>

#include <freeboard/status.h>

/** An interval of allowed values; infinite ends for none. */
typedef struct fbRange {
    double min, max;
    int min_open, max_open; /* 1: the end itself is excluded */
} fbRange;

/* ---- Shapes of ranges ------------------------------------------------------------------------ */

#define FB_RANGE_POSITIVE                                                                          \
    { 0.0, INFINITY, 1, 0 } /* (0, inf) */
#define FB_RANGE_NON_NEGATIVE                                                                      \
    { 0.0, INFINITY, 0, 0 } /* [0, inf) */
#define FB_RANGE_ANY                                                                               \
    { -INFINITY, INFINITY, 0, 0 } /* any finite value */
#define FB_RANGE_UP_TO(hi)                                                                         \
    { 0.0, (hi), 1, 0 } /* (0, hi] */
#define FB_RANGE_CLOSED(lo, hi)                                                                    \
    { (lo), (hi), 0, 0 } /* [lo, hi] */

/* ---- fbPontoonDef and fbColumn (geometry.h) ------------------------------------------------- */

/* length, beam, draft, freeboard of the pontoon; diameter, width, length of a column [m] */
#define FB_RANGE_PONTOON_SIZE FB_RANGE_POSITIVE

/* ---- fbDeckModelDef (deck.h) ----------------------------------------------------------------- */

#define FB_RANGE_DECK_ALPHA FB_RANGE_UP_TO(5.0)       /* alpha [-], eq. 3 */
#define FB_RANGE_DECK_NU FB_RANGE_UP_TO(10.0)         /* nu [-], eq. 3, nu_mode constant */
#define FB_RANGE_DECK_NU_PERIOD FB_RANGE_UP_TO(100.0) /* nu_period [s] (<= 0: auto) */

/* ---- fbWaterDef (water.h) -------------------------------------------------------------------- */

#define FB_RANGE_WATER_DENSITY FB_RANGE_UP_TO(2000.0) /* density [kg/m^3] */
#define FB_RANGE_WATER_GRAVITY FB_RANGE_UP_TO(20.0)   /* gravity [m/s^2] */

/* ---- fbBeamSection (beam.h) ----------------------------------------------------------------- */

#define FB_RANGE_SECTION_STIFFNESS FB_RANGE_POSITIVE /* EA [N], EIy, EIz, GJ [N m^2] */
#define FB_RANGE_SECTION_SHEAR FB_RANGE_NON_NEGATIVE /* GAy, GAz [N] (0: no shear deformation) */
#define FB_RANGE_SECTION_MASS FB_RANGE_NON_NEGATIVE  /* mass [kg/m], polar [kg m^2/m] */

/* ---- fbBridgeDef (bridge.h) --------------------------------------------------------------------
 */

#define FB_RANGE_BRIDGE_LENGTH FB_RANGE_POSITIVE                   /* length [m], resolved */
#define FB_RANGE_BRIDGE_ELEMENTS_PER_SPAN FB_RANGE_CLOSED(4, 1000) /* elements_per_span */
#define FB_RANGE_BRIDGE_GIRDER_DEPTH FB_RANGE_POSITIVE             /* girder_depth [m] */
#define FB_RANGE_BRIDGE_DECK_HEIGHT FB_RANGE_NON_NEGATIVE          /* deck_height [m] */
#define FB_RANGE_BRIDGE_COLUMN_ELEMENTS FB_RANGE_CLOSED(1, 100)    /* column_elements */

/* ---- fbSeaStateDef and fbWaveDef (waves.h) ------------------------------------------------- */

#define FB_RANGE_SEA_HS FB_RANGE_CLOSED(0.0, 30.0)    /* hs [m] */
#define FB_RANGE_SEA_TP FB_RANGE_UP_TO(100.0)         /* tp [s] */
#define FB_RANGE_SEA_GAMMA FB_RANGE_CLOSED(1.0, 20.0) /* gamma [-] (or FB_GAMMA_DNV) */
#define FB_RANGE_SEA_SIGMA                                                                         \
    { 0.0, 1.0, 1, 1 }                                      /* sigma_a, sigma_b [-] */
#define FB_RANGE_SEA_SPREADING_EXPONENT FB_RANGE_UP_TO(1e6) /* spreading_exponent [-] */
#define FB_WAVES_MAX_DIRECTIONS 721 /* the most directions of a spread sea (an array size) */
#define FB_RANGE_WAVES_DIRECTIONS FB_RANGE_CLOSED(1, FB_WAVES_MAX_DIRECTIONS) /* directions */
#define FB_RANGE_WAVES_DEPTH FB_RANGE_POSITIVE               /* depth [m] (or FB_DEPTH_DEEP) */
#define FB_RANGE_WAVES_SEED FB_RANGE_CLOSED(0, 2147483647.0) /* seed */
#define FB_RANGE_WAVES_CUTOFF                                                                      \
    { 0.9, 1.0, 0, 1 }                                         /* cutoff [-] */
#define FB_RANGE_WAVES_REPEAT_PERIOD FB_RANGE_CLOSED(0.0, 1e7) /* repeat_period [s] (0: auto) */
#define FB_RANGE_WAVES_RAMP FB_RANGE_CLOSED(0.0, 1e5)          /* ramp [s] */

/* ---- fbSimDef (sim.h) ------------------------------------------------------------------- */

#define FB_RANGE_SIM_DURATION FB_RANGE_POSITIVE /* duration [s] */
#define FB_RANGE_SIM_DT FB_RANGE_POSITIVE       /* dt [s] (and at most the duration) */
#define FB_RANGE_SIM_OUTPUT_INTERVAL                                                               \
    FB_RANGE_POSITIVE                                  /* output_interval [s] (a multiple of dt)   \
                                                        */
#define FB_RANGE_SIM_RAMP FB_RANGE_WAVES_RAMP          /* ramp [s] */
#define FB_RANGE_SIM_RHO_INF FB_RANGE_CLOSED(0.0, 1.0) /* rho_inf [-] */
#define FB_RANGE_SIM_TOLERANCE                                                                     \
    { 0.0, 1.0, 1, 1 }                                        /* tolerance [-], (0, 1): of g */
#define FB_RANGE_SIM_MAX_ITERATIONS FB_RANGE_CLOSED(1, 1000)  /* max_iterations */
#define FB_RANGE_SIM_CURRENT_SPEED FB_RANGE_CLOSED(0.0, 10.0) /* current_speed [m/s] */

/* ---- fbStateSpaceDef (radiation_ss.h) ------------------------------------------------------ */

#define FB_STATE_SPACE_MAX_ORDER 30 /* the highest order of a fit (array sizes) */
#define FB_RANGE_STATE_SPACE_TOLERANCE                                                             \
    { 0.0, 1.0, 1, 1 } /* tolerance [-] */
#define FB_RANGE_STATE_SPACE_MAX_ORDER                                                             \
    FB_RANGE_CLOSED(2, FB_STATE_SPACE_MAX_ORDER) /* max_order                                      \
                                                  */

/* ---- Using them ------------------------------------------------------------------------------ */

/** 1 if v lies in the range. NaN never does. */
int fb_range_contains(double v, fbRange r);

/** Shortest text of a number that strtod reads back exactly: fixed notation for everyday
 * magnitudes ("10", "14.9", "0.0001"), exponents outside them ("1e-300"); "inf", "nan".
 * Returns buf. */
const char* fb_range_number_text(double value, char* buf, size_t size);

/** The range in interval notation: "(0, 5]", "[4, 1000]", "(0, inf)", "any finite value".
 * Returns buf. */
const char* fb_range_text(fbRange r, char* buf, size_t size);

/** FB_OK if v is finite and lies in the range; else FB_ERR_INVALID with "field = v: must be in
 * (0, 5]" ("must be finite and in" for inf and NaN; " unit" after the interval when unit is not
 * NULL) in msg (may be NULL). */
fbStatus fb_range_check(const char* field, double v, fbRange r, const char* unit, char* msg,
                        size_t msg_size);

#endif
