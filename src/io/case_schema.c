/* Case files: the schema, every key of a case file as a row of a table (case_schema.h), with the
 * rules of which keys apply; the special keys' functions are in case_special.c and
 * case_bridge.c.
 */
#include <freeboard/case.h>
#include <freeboard/swe.h>

#include <assert.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_private.h"

/* Enums are read and written through int pointers by the tables. */
_Static_assert(sizeof(fbShape) == sizeof(int), "fbShape must be int-sized");
_Static_assert(sizeof(fbColumnShape) == sizeof(int), "fbColumnShape must be int-sized");
_Static_assert(sizeof(fbAreaMode) == sizeof(int), "fbAreaMode must be int-sized");
_Static_assert(sizeof(fbNuMode) == sizeof(int), "fbNuMode must be int-sized");
_Static_assert(sizeof(fbSpectrum) == sizeof(int), "fbSpectrum must be int-sized");
_Static_assert(sizeof(fbSpreading) == sizeof(int), "fbSpreading must be int-sized");
_Static_assert(sizeof(fbDirectionRule) == sizeof(int), "fbDirectionRule must be int-sized");
_Static_assert(sizeof(fbAmplitudes) == sizeof(int), "fbAmplitudes must be int-sized");
_Static_assert(sizeof(fbStretching) == sizeof(int), "fbStretching must be int-sized");
_Static_assert(sizeof(fbAGamma) == sizeof(int), "fbAGamma must be int-sized");
_Static_assert(sizeof(fbBridgeEnd) == sizeof(int), "fbBridgeEnd must be int-sized");
/* The waves table reads sea-state keys through fbWaveDef: its sea state must come first. */
_Static_assert(offsetof(fbWaveDef, sea) == 0, "fbWaveDef.sea must be its first member");

/* pontoon: the cross-field rules of geometry.h. */
static fbStatus pontoon_cross(const void* base, char* msg, size_t msg_size, char* field,
                              size_t field_size) {
    return fb_pontoon_validate(base, msg, msg_size, field, field_size);
}

/* Which column keys apply to which shape. */
static int column_is_circle(const void* base) {
    return ((const fbColumn*)base)->shape == FB_COLUMN_CIRCLE;
}

static int column_is_rectangle(const void* base) {
    return ((const fbColumn*)base)->shape == FB_COLUMN_RECTANGLE;
}

/* Which sea-state keys apply to which spectrum (the struct is an fbSeaStateDef, or an fbWaveDef
 * whose first member is its sea state). */
static fbSpectrum sea_spectrum(const void* base) {
    return ((const fbSeaStateDef*)base)->spectrum;
}

static int sea_has_height(const void* base) {
    fbSpectrum s = sea_spectrum(base);
    return s != FB_SPECTRUM_NONE && s != FB_SPECTRUM_SUM && s != FB_SPECTRUM_TABLE;
}

static int sea_has_direction(const void* base) {
    fbSpectrum s = sea_spectrum(base);
    return s != FB_SPECTRUM_NONE && s != FB_SPECTRUM_SUM;
}

static int sea_is_jonswap(const void* base) {
    return sea_spectrum(base) == FB_SPECTRUM_JONSWAP;
}

static int sea_is_regular(const void* base) {
    return sea_spectrum(base) == FB_SPECTRUM_REGULAR;
}

static int sea_is_table(const void* base) {
    return sea_spectrum(base) == FB_SPECTRUM_TABLE;
}

static int sea_is_irregular(const void* base) {
    fbSpectrum s = sea_spectrum(base);
    return s == FB_SPECTRUM_JONSWAP || s == FB_SPECTRUM_PM || s == FB_SPECTRUM_TABLE;
}

static int sea_is_spread(const void* base) {
    return sea_is_irregular(base) && ((const fbSeaStateDef*)base)->spreading != FB_SPREADING_NONE;
}

static int waves_is_sum(const void* base) {
    return sea_spectrum(base) == FB_SPECTRUM_SUM;
}

static int waves_is_random(const void* base) {
    fbSpectrum s = sea_spectrum(base);
    return s != FB_SPECTRUM_NONE && s != FB_SPECTRUM_REGULAR;
}

/* A new item of waves.components starts from the default sea state. */
static void sea_item_init(void* item) {
    *(fbSeaStateDef*)item = fb_sea_state_def_default();
}

/* waves.components[i]: a sea state of a sum, not itself none or a sum. */
static fbStatus component_cross(const void* base, char* msg, size_t msg_size, char* field,
                                size_t field_size) {
    fbSpectrum s = sea_spectrum(base);
    if (s == FB_SPECTRUM_NONE || s == FB_SPECTRUM_SUM) {
        fb_case_set_field(field, field_size, "spectrum");
        snprintf(msg, msg_size,
                 "a sea state of a sum must be regular, jonswap, pierson-moskowitz or table");
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

/* waves: a sum needs its sea states. */
static fbStatus waves_cross(const void* base, char* msg, size_t msg_size, char* field,
                            size_t field_size) {
    const fbWaveDef* waves = base;
    if (waves->sea.spectrum == FB_SPECTRUM_SUM &&
        (waves->component_count < 1 || waves->component_count > FB_WAVE_MAX_SEA_STATES)) {
        fb_case_set_field(field, field_size, "components");
        snprintf(msg, msg_size, "spectrum: sum needs 1 to %d sea states in components, got %d",
                 FB_WAVE_MAX_SEA_STATES, waves->component_count);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

/* ---------------------------------------------------------------------------------------------
 * The schema
 * ------------------------------------------------------------------------------------------- */

static const char* const shape_names[] = {
    [FB_SHAPE_RECTANGLE] = "rectangle", [FB_SHAPE_CIRCTANGLE] = "circtangle"};
static const char* const column_shape_names[] = {
    [FB_COLUMN_CIRCLE] = "circle", [FB_COLUMN_RECTANGLE] = "rectangle"};
static const char* const area_names[] = {[FB_AREA_EXACT] = "exact", [FB_AREA_UNIFORM] = "uniform"};

/* pontoon.columns[i]: one column footprint. */
static const fbKeySpec column_keys[] = {
    {.name = "shape",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbColumn, shape),
     .required = 1,
     .help = "footprint",
     .choices = column_shape_names,
     .choice_count = 2},
    {.name = "x",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, x),
     .unit = "m",
     .unit_word = "metres",
     .help = "centre across the pontoon",
     .range = FB_RANGE_ANY},
    {.name = "y",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, y),
     .unit = "m",
     .unit_word = "metres",
     .help = "centre along the pontoon",
     .range = FB_RANGE_ANY},
    {.name = "diameter",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, diameter),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "circle diameter",
     .range = FB_RANGE_PONTOON_SIZE,
     .applies = column_is_circle,
     .applies_text = "a circle column"},
    {.name = "width",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, width),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "rectangle extent along x",
     .range = FB_RANGE_PONTOON_SIZE,
     .applies = column_is_rectangle,
     .applies_text = "a rectangle column"},
    {.name = "length",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, length),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "rectangle extent along y",
     .range = FB_RANGE_PONTOON_SIZE,
     .applies = column_is_rectangle,
     .applies_text = "a rectangle column"},
};
static const fbKeyTable column_table = {NULL, column_keys, 6, NULL, NULL};

/* pontoon: the hull. */
static const fbKeySpec pontoon_keys[] = {
    {.name = "shape",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbPontoonDef, shape),
     .required = 1,
     .help = "plan shape",
     .choices = shape_names,
     .choice_count = 2},
    {.name = "length",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbPontoonDef, length),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "L, along the pontoon's long axis (y)",
     .range = FB_RANGE_PONTOON_SIZE},
    {.name = "beam",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbPontoonDef, beam),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "B, across it (x); at most the length for a circtangle",
     .range = FB_RANGE_PONTOON_SIZE},
    {.name = "draft",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbPontoonDef, draft),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "still-water draft",
     .range = FB_RANGE_PONTOON_SIZE},
    {.name = "freeboard",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbPontoonDef, freeboard),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "s0, still water to deck, eq. 5",
     .range = FB_RANGE_PONTOON_SIZE},
    {.name = "bow_length",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbPontoonDef, bow_length),
     .unit = "m",
     .unit_word = "metres",
     .help =
         "bow region at each end for nu: table, at most length/2; auto = beam/2 (the rounded ends)",
     .range = FB_RANGE_POSITIVE,
     .special = &fb_case_bow_special},
    {.name = "columns",
     .kind = FB_KEY_LIST,
     .offset = offsetof(fbPontoonDef, columns),
     .help = "Columns rising from the deck, at most 16: their footprint is bottom area, not deck\n"
             "area. Centre x, y [m] (default 0), sizes [m]; one a line, for example:\n"
             "  - {shape: circle, x: 0.0, y: -15.0, diameter: 8.0}\n"
             "  - {shape: rectangle, x: 0.0, y: 15.0, width: 6.0, length: 10.0}",
     .table = &column_table,
     .count_offset = offsetof(fbPontoonDef, column_count),
     .stride = sizeof(fbColumn),
     .max_count = FB_MAX_COLUMNS},
};
static const fbKeyTable pontoon_table = {
    "The pontoon's hull, a vertical prism from the bottom (z = -draft) to the deck (z = "
    "freeboard).\n"
    "If this section is given, shape, length, beam, draft and freeboard must all be given.",
    pontoon_keys, 7, NULL, pontoon_cross};

/* deck: the division into cells. */
static const char* const deck_exclusive[] = {"strips", "grid", NULL};
static const fbKeySpec deck_keys[] = {
    {.name = "strips",
     .kind = FB_KEY_SPECIAL,
     .help = "strips along y (the memo's cells)",
     .range = {1, MAX_STRIPS, 0, 0},
     .special = &fb_case_strips_special},
    {.name = "grid",
     .kind = FB_KEY_SPECIAL,
     .help = "[nx, ny] cells across (x) and along (y), instead of strips",
     .special = &fb_case_grid_special},
    {.name = "area",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbDeckDef, area),
     .help = "cell areas; uniform = the memo's equal areas",
     .choices = area_names,
     .choice_count = 2},
};
static const fbKeyTable deck_table = {"Deck cells: `strips: N` or `grid: [nx, ny]`, not both.",
                                      deck_keys, 3, deck_exclusive, NULL};

/* model.swe: the shallow-water deck model's grid and sub-steps. */
static const char* const flow_names[] = {[FB_DECK_CELLS] = "cells", [FB_DECK_SWE] = "swe"};
static int model_is_swe(const void* base) {
    return ((const fbDeckModelDef*)base)->flow == FB_DECK_SWE;
}
static const char* const swe_scheme_names[] = {
    [FB_SWE_HEUN] = "heun", [FB_SWE_HANCOCK] = "hancock"};
static const fbKeySpec swe_keys[] = {
    {.name = "dx",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbDeckFlowDef, dx),
     .unit = "m",
     .unit_word = "metres",
     .help = "grid spacing of the shallow-water model",
     .range = {0.01, 10.0, 0, 0}},
    {.name = "cfl",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbDeckFlowDef, cfl),
     .help = "Courant number of its sub-steps",
     .range = {0.0, 0.5, 1, 0}},
    {.name = "h_film",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbDeckFlowDef, h_film),
     .unit = "m",
     .unit_word = "metres",
     .help = "films thinner than this stay in place (weight counted) until deeper water is near",
     .range = {1e-6, 0.1, 0, 0}},
    {.name = "scheme",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbDeckFlowDef, scheme),
     .help = "time stepping: hancock (one flux evaluation a sub-step) or heun (two)",
     .choices = swe_scheme_names,
     .choice_count = 2},
};
static const fbKeyTable swe_table = {"The shallow-water deck model (model.deck: swe).", swe_keys, 4,
                                     NULL, NULL};

/* model: the memo's cell model. */
static const fbKeySpec model_keys[] = {
    {.name = "alpha",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbDeckModelDef, alpha),
     .help = "wave asymmetry factor, eq. 3",
     .range = FB_RANGE_DECK_ALPHA},
    {.name = "nu",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbDeckModelDef, nu),
     .help = "diffraction amplification, eq. 3: a number, table (memo Tables 1-2 at one\n"
             "period and heading), or table-per-component (at each wave component's own)",
     .range = FB_RANGE_DECK_NU,
     .special = &fb_case_nu_special},
    {.name = "nu_period",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbDeckModelDef, nu_period),
     .unit = "s",
     .unit_word = "seconds",
     .help = "wave period for nu: table; auto = the sea state's peak period (5.2 s without one)",
     .range = FB_RANGE_DECK_NU_PERIOD,
     .special = &fb_case_nu_period_special},
    {.name = "nu_heading",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbDeckModelDef, nu_heading),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "relative heading for nu: table, 0 = waves along y, folded into [0, 90]; auto =\n"
             "the sea state's direction relative to the pontoon's long axis (0 without one)",
     .range = FB_RANGE_ANY,
     .special = &fb_case_nu_heading_special},
    {.name = "deck",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbDeckModelDef, flow),
     .help = "deck-load model: cells (the memo's, eqs. 3-8) or swe (shallow-water flow, section 4)",
     .choices = flow_names,
     .choice_count = 2},
    {.name = "swe",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbDeckModelDef, swe),
     .table = &swe_table,
     .applies = model_is_swe,
     .applies_text = "model.deck: swe"},
};
static const fbKeyTable model_table = {"The water-on-deck model (memo eqs. 3-8).", model_keys, 6,
                                       NULL, NULL};

/* water: sea water and gravity. */
static const fbKeySpec water_keys[] = {
    {.name = "density",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaterDef, density),
     .unit = "kg/m^3",
     .unit_word = "kg/m^3",
     .help = "sea water, rho",
     .range = FB_RANGE_WATER_DENSITY},
    {.name = "gravity",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaterDef, gravity),
     .unit = "m/s^2",
     .unit_word = "m/s^2",
     .help = "g",
     .range = FB_RANGE_WATER_GRAVITY},
};
static const fbKeyTable water_table = {"Sea water and gravity.", water_keys, 2, NULL, NULL};

/* waves: the sea state and its discretisation (waves.h). */
static const char* const spectrum_names[] = {
    [FB_SPECTRUM_NONE] = "none",       [FB_SPECTRUM_REGULAR] = "regular",
    [FB_SPECTRUM_JONSWAP] = "jonswap", [FB_SPECTRUM_PM] = "pierson-moskowitz",
    [FB_SPECTRUM_TABLE] = "table",     [FB_SPECTRUM_SUM] = "sum"};
static const char* const spreading_names[] = {
    [FB_SPREADING_NONE] = "none", [FB_SPREADING_COS2S] = "cos2s", [FB_SPREADING_COSN] = "cosn"};
static const char* const direction_rule_names[] = {
    [FB_DIRECTIONS_EQUAL_ENERGY] = "equal-energy", [FB_DIRECTIONS_EQUAL_ANGLE] = "equal-angle"};
static const char* const amplitude_names[] = {
    [FB_AMPLITUDES_DETERMINISTIC] = "deterministic", [FB_AMPLITUDES_RAYLEIGH] = "rayleigh"};
static const char* const stretching_names[] = {
    [FB_STRETCHING_VERTICAL] = "vertical", [FB_STRETCHING_WHEELER] = "wheeler"};
static const char* const a_gamma_names[] = {[FB_AGAMMA_DNV] = "dnv", [FB_AGAMMA_EXACT] = "exact"};
static const char* const boolean_names[] = {"false", "true"};

/* The keys of one sea state; the same rows serve waves: (through its first member, the sea
 * state) and each item of waves.components. */
#define SEA_STATE_KEYS                                                                             \
    {.name = "spectrum",                                                                           \
     .kind = FB_KEY_CHOICE,                                                                        \
     .offset = offsetof(fbSeaStateDef, spectrum),                                                  \
     .help = "the sea state",                                                                      \
     .choices = spectrum_names,                                                                    \
     .choice_count = 6},                                                                           \
        {.name = "hs",                                                                             \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, hs),                                                    \
         .unit = "m",                                                                              \
         .unit_word = "metres",                                                                    \
         .help = "significant wave height (regular: the height H)",                                \
         .range = FB_RANGE_SEA_HS,                                                                 \
         .applies = sea_has_height,                                                                \
         .applies_text = "regular, jonswap and pierson-moskowitz"},                                \
        {.name = "tp",                                                                             \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, tp),                                                    \
         .unit = "s",                                                                              \
         .unit_word = "seconds",                                                                   \
         .help = "peak period (regular: the period)",                                              \
         .range = FB_RANGE_SEA_TP,                                                                 \
         .applies = sea_has_height,                                                                \
         .applies_text = "regular, jonswap and pierson-moskowitz"},                                \
        {.name = "gamma",                                                                          \
         .kind = FB_KEY_SPECIAL,                                                                   \
         .offset = offsetof(fbSeaStateDef, gamma),                                                 \
         .help = "JONSWAP peak enhancement, or dnv (DNV's rule from Tp/sqrt(Hs))",                 \
         .range = FB_RANGE_SEA_GAMMA,                                                              \
         .applies = sea_is_jonswap,                                                                \
         .applies_text = "jonswap",                                                                \
         .special = &fb_case_gamma_special},                                                       \
        {.name = "sigma_a",                                                                        \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, sigma_a),                                               \
         .help = "JONSWAP width below the peak",                                                   \
         .range = FB_RANGE_SEA_SIGMA,                                                              \
         .applies = sea_is_jonswap,                                                                \
         .applies_text = "jonswap"},                                                               \
        {.name = "sigma_b",                                                                        \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, sigma_b),                                               \
         .help = "JONSWAP width above the peak",                                                   \
         .range = FB_RANGE_SEA_SIGMA,                                                              \
         .applies = sea_is_jonswap,                                                                \
         .applies_text = "jonswap"},                                                               \
        {.name = "a_gamma",                                                                        \
         .kind = FB_KEY_CHOICE,                                                                    \
         .offset = offsetof(fbSeaStateDef, a_gamma),                                               \
         .help = "JONSWAP normalisation: dnv = 1 - 0.287 ln(gamma); exact = 4 sqrt(m0) is Hs",     \
         .choices = a_gamma_names,                                                                 \
         .choice_count = 2,                                                                        \
         .applies = sea_is_jonswap,                                                                \
         .applies_text = "jonswap"},                                                               \
        {.name = "direction",                                                                      \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, direction),                                             \
         .unit = "deg",                                                                            \
         .unit_word = "degrees",                                                                   \
         .help = "direction the waves travel towards, from +x towards +y",                         \
         .range = FB_RANGE_ANY,                                                                    \
         .applies = sea_has_direction,                                                             \
         .applies_text = "a sea state (not none or sum)"},                                         \
        {.name = "phase",                                                                          \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, phase),                                                 \
         .unit = "deg",                                                                            \
         .unit_word = "degrees",                                                                   \
         .help = "phase at the origin: zeta = H/2 cos(w t - k.x + phase)",                         \
         .range = FB_RANGE_ANY,                                                                    \
         .applies = sea_is_regular,                                                                \
         .applies_text = "regular"},                                                               \
        {.name = "spectrum_file",                                                                  \
         .kind = FB_KEY_TEXT,                                                                      \
         .offset = offsetof(fbSeaStateDef, spectrum_file),                                         \
         .required = 1,                                                                            \
         .help = "CSV with columns w [rad/s] and S [m^2 s/rad], relative to the case file",        \
         .text_size = FB_WAVE_PATH_MAX,                                                            \
         .applies = sea_is_table,                                                                  \
         .applies_text = "table"},                                                                 \
        {.name = "spreading",                                                                      \
         .kind = FB_KEY_CHOICE,                                                                    \
         .offset = offsetof(fbSeaStateDef, spreading),                                             \
         .help = "none = long-crested; cos2s or cosn with spreading_exponent",                     \
         .choices = spreading_names,                                                               \
         .choice_count = 3,                                                                        \
         .applies = sea_is_irregular,                                                              \
         .applies_text = "jonswap, pierson-moskowitz and table"},                                  \
    {                                                                                              \
        .name = "spreading_exponent", .kind = FB_KEY_NUMBER,                                       \
        .offset = offsetof(fbSeaStateDef, spreading_exponent), .help = "s of cos2s, n of cosn",    \
        .range = FB_RANGE_SEA_SPREADING_EXPONENT, .applies = sea_is_spread,                        \
        .applies_text = "a spread sea (spreading cos2s or cosn)"                                   \
    }

static const fbKeySpec sea_state_keys[] = {SEA_STATE_KEYS};
static const fbKeyTable sea_state_table = {NULL, sea_state_keys, 12, NULL, component_cross};

static const fbKeySpec waves_keys[] = {
    SEA_STATE_KEYS,
    {.name = "components",
     .kind = FB_KEY_LIST,
     .offset = offsetof(fbWaveDef, components),
     .required = 1,
     .help = "The sea states of a sum, at most 8, each with its own keys (those of a sea state\n"
             "above) and direction; for example wind sea plus swell:\n"
             "  - {spectrum: jonswap, hs: 2.1, tp: 5.2, direction: 90.0}\n"
             "  - {spectrum: jonswap, hs: 0.4, tp: 12.0, gamma: 5.0, direction: 60.0}",
     .table = &sea_state_table,
     .count_offset = offsetof(fbWaveDef, component_count),
     .stride = sizeof(fbSeaStateDef),
     .max_count = FB_WAVE_MAX_SEA_STATES,
     .applies = waves_is_sum,
     .applies_text = "spectrum: sum",
     .item_init = sea_item_init},
    {.name = "directions",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbWaveDef, directions),
     .help = "directions a spread sea is cut into",
     .range = FB_RANGE_WAVES_DIRECTIONS,
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "direction_rule",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbWaveDef, direction_rule),
     .help = "equal-energy or equal-angle directions",
     .choices = direction_rule_names,
     .choice_count = 2,
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "amplitudes",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbWaveDef, amplitudes),
     .help = "deterministic sqrt(2 S dw) or rayleigh; random phases either way",
     .choices = amplitude_names,
     .choice_count = 2,
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "depth",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbWaveDef, depth),
     .unit = "m",
     .unit_word = "metres",
     .help = "water depth, or deep",
     .range = FB_RANGE_WAVES_DEPTH,
     .special = &fb_case_depth_special},
    {.name = "seed",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbWaveDef, seed),
     .help = "of the random phases (xoshiro256**, the same on every machine)",
     .range = FB_RANGE_WAVES_SEED,
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "cutoff",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaveDef, cutoff),
     .help = "fraction of each sea state's m0 kept between the cut-off frequencies",
     .range = FB_RANGE_WAVES_CUTOFF,
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "repeat_period",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaveDef, repeat_period),
     .unit = "s",
     .unit_word = "seconds",
     .help = "frequency step 2 pi / T; 0 = automatic, >= duration + ramp",
     .range = FB_RANGE_WAVES_REPEAT_PERIOD,
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "scale_m0",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbWaveDef, scale_m0),
     .help = "scale the components so that their m0 is the target's exactly",
     .choices = boolean_names,
     .choice_count = 2},
    {.name = "stretching",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbWaveDef, stretching),
     .help = "kinematics above the mean level",
     .choices = stretching_names,
     .choice_count = 2},
    {.name = "ramp",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaveDef, ramp),
     .unit = "s",
     .unit_word = "seconds",
     .help = "build-up: the field is scaled by 0.5 (1 - cos) over [-ramp, 0]",
     .range = FB_RANGE_WAVES_RAMP},
};
static const fbKeyTable waves_table = {
    "The incident waves (docs/theory.md, Waves): zeta = sum a cos(w t - k.x + e) with\n"
    "k.x = k (x cos b + y sin b), b the direction travelled towards, from +x towards +y, in the\n"
    "global frame (the default pontoon's long axis y points along global +y: direction 90).",
    waves_keys, 23, NULL, waves_cross};

/* simulation: the run and the integrator (sim.h). */
static const char* const coupling_names[] = {
    [FB_DECK_IMPLICIT] = "implicit", [FB_DECK_LAGGED] = "lagged", [FB_DECK_OFF] = "off"};
static const fbKeySpec simulation_keys[] = {
    {.name = "duration",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, duration),
     .unit = "s",
     .unit_word = "seconds",
     .help = "recorded time, after the build-up",
     .range = FB_RANGE_SIM_DURATION},
    {.name = "dt",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, dt),
     .unit = "s",
     .unit_word = "seconds",
     .help = "time step",
     .range = FB_RANGE_SIM_DT},
    {.name = "output_interval",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, output_interval),
     .unit = "s",
     .unit_word = "seconds",
     .help = "a whole multiple of dt",
     .range = FB_RANGE_SIM_OUTPUT_INTERVAL},
    {.name = "ramp",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, ramp),
     .unit = "s",
     .unit_word = "seconds",
     .help = "build-up of the waves over [-ramp, 0]",
     .range = FB_RANGE_SIM_RAMP}, /* it becomes waves.ramp of the resolved case */
    {.name = "rho_inf",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, rho_inf),
     .help = "generalised-alpha spectral radius at infinite frequency",
     .range = FB_RANGE_SIM_RHO_INF},
    {.name = "dofs",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbSimDef, dofs),
     .help = "the free degrees of freedom; the others stay at their initial value",
     .special = &fb_case_dofs_special},
    {.name = "tolerance",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, tolerance),
     .help = "Newton tolerance on the acceleration update, relative to 9.81 m/s^2",
     .range = FB_RANGE_SIM_TOLERANCE},
    {.name = "max_iterations",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbSimDef, max_iterations),
     .help = "Newton iterations per step before a step is counted as unconverged",
     .range = FB_RANGE_SIM_MAX_ITERATIONS},
    {.name = "deck_coupling",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbSimDef, deck),
     .help = "implicit: the deck load resolved in the step; lagged: from the last step; off",
     .choices = coupling_names,
     .choice_count = 3},
    {.name = "position",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbSimDef, position),
     .unit = "m",
     .unit_word = "metres",
     .help = "the pontoon's centre in the global frame, [x, y]",
     .range = FB_RANGE_ANY,
     .max_count = 2,
     .special = &fb_case_vector_special},
    {.name = "heading",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, heading),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "direction of the pontoon's long axis (+y) in the global frame, from +x to +y",
     .range = FB_RANGE_ANY},
};
static const fbKeyTable simulation_table = {
    "The time-domain simulation (freeboard simulate; docs/theory.md section 7).", simulation_keys,
    11, NULL, NULL};

/* initial: the state at t = -ramp. */
static const fbKeySpec initial_keys[] = {
    {.name = "eta",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbSimDef, eta0),
     .help = "initial motion [m, m, m, rad, rad, rad]",
     .range = FB_RANGE_ANY,
     .max_count = 6,
     .special = &fb_case_vector_special},
    {.name = "eta_dot",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbSimDef, eta_dot0),
     .help = "initial velocity [m/s, rad/s]",
     .range = FB_RANGE_ANY,
     .max_count = 6,
     .special = &fb_case_vector_special},
};
static const fbKeyTable initial_table = {"The initial state.", initial_keys, 2, NULL, NULL};

/* current: a steady current. */
static const fbKeySpec current_keys[] = {
    {.name = "speed",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, current_speed),
     .unit = "m/s",
     .unit_word = "m/s",
     .help = "steady current",
     .range = FB_RANGE_SIM_CURRENT_SPEED},
    {.name = "direction",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, current_direction),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "towards, as for waves",
     .range = FB_RANGE_ANY},
};
static const fbKeyTable current_table = {"A steady current.", current_keys, 2, NULL, NULL};

/* body: mass properties. */
static const fbKeySpec body_keys[] = {
    {.name = "mass",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBodyDef, mass),
     .unit = "kg",
     .unit_word = "kg",
     .help = "rigid-body mass (pontoon and any share of column and girder); 0 = displaced mass",
     .range = {0.0, INFINITY, 0, 0}},
    {.name = "cog",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, cog),
     .unit = "m",
     .unit_word = "metres",
     .help = "centre of gravity [x, y, z] in the pontoon frame",
     .range = FB_RANGE_ANY,
     .max_count = 3,
     .special = &fb_case_vector_special},
    {.name = "gyration",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, gyration),
     .unit = "m",
     .unit_word = "metres",
     .help = "radii of gyration about x, y, z through the centre of gravity",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 3,
     .special = &fb_case_vector_special},
    {.name = "load",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, load),
     .help = "constant external load F_ext [N, N, N, N m, N m, N m]",
     .range = FB_RANGE_ANY,
     .max_count = 6,
     .special = &fb_case_vector_special},
};
static const fbKeyTable body_table = {"The body's mass properties (estimates: docs/theory.md).",
                                      body_keys, 4, NULL, NULL};

/* hydro: hydrodynamic coefficients and the viscous model. */
static const char* const viscous_names[] = {[FB_VISCOUS_NONE] = "none",
                                            [FB_VISCOUS_DRAG] = "drag",
                                            [FB_VISCOUS_LINEAR] = "linear",
                                            [FB_VISCOUS_CFD] = "cfd"};
static const char* const excitation_names[] = {[FB_EXCITATION_BUILTIN] = "builtin",
                                               [FB_EXCITATION_NONE] = "none",
                                               [FB_EXCITATION_WAMIT] = "wamit",
                                               [FB_EXCITATION_AUTO] = "auto"};
/* A path (hydro.wamit, hydro.coefficients): text of at most FB_WAMIT_PATH_MAX - 1 characters
 * at spec->offset, or absent (empty: none). */
static fbStatus path_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                          const fbYamlNode* value, void* base, const char* path) {
    char* field = (char*)base + spec->offset;
    const char* text = fb_yaml_string(value);
    char got[80];
    if (text == NULL || text[0] == '\0' || strlen(text) >= FB_WAMIT_PATH_MAX) {
        return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be a file path (1 to %d characters), got %s",
                              FB_WAMIT_PATH_MAX - 1, fb_case_got_text(value, got, sizeof got));
    }
    snprintf(field, FB_WAMIT_PATH_MAX, "%s", text);
    return FB_OK;
}

static int path_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const char* field = (const char*)base + spec->offset;
    if (field[0] == '\0') {
        return 0;
    }
    size_t n = (size_t)snprintf(buf, size, "\"");
    for (const char* c = field; *c && n + 3 < size; ++c) {
        if (*c == '"' || *c == '\\') {
            buf[n++] = '\\';
        }
        buf[n++] = *c;
    }
    snprintf(buf + n, size - n, "\"");
    return 1;
}

static fbStatus path_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                           char* field, size_t field_size) {
    const char* text = (const char*)base + spec->offset;
    fb_case_set_field(field, field_size, spec->name);
    if (memchr(text, '\0', FB_WAMIT_PATH_MAX) == NULL) {
        snprintf(msg, msg_size, "the path is not terminated");
        return FB_ERR_INVALID;
    }
    return FB_OK;
}
static const fbKeySpecial path_special = {path_read, path_format, path_check, "a file path"};

/* hydro.wamit: a path, "data:REL" in the data folder (the default's pontoon53), or `none` for
 * no WAMIT data (the constant hydro.added_mass and hydro.damping), written back as `none`. */
static fbStatus wamit_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                           const fbYamlNode* value, void* base, const char* path) {
    const char* text = fb_yaml_string(value);
    if (text != NULL && strcmp(text, "none") == 0) {
        ((char*)base + spec->offset)[0] = '\0';
        return FB_OK;
    }
    return path_read(reader, spec, key, value, base, path);
}

static int wamit_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    if (((const char*)base + spec->offset)[0] == '\0') {
        snprintf(buf, size, "none");
        return 1;
    }
    return path_format(spec, base, buf, size);
}
static const fbKeySpecial wamit_special = {wamit_read, wamit_format, path_check,
                                           "a file path, data:REL or none"};

static int body_has_wamit(const void* base) {
    return ((const fbBodyDef*)base)->wamit_prefix[0] != '\0';
}
static int body_wamit_constant(const void* base) {
    const fbBodyDef* b = base;
    return b->wamit_prefix[0] != '\0' && !b->radiation_memory;
}
static int body_wamit_memory(const void* base) {
    const fbBodyDef* b = base;
    return b->wamit_prefix[0] != '\0' && b->radiation_memory;
}
static const char* const memory_names[] = {[FB_MEMORY_OFF] = "false",
                                           [FB_MEMORY_STATE_SPACE] = "true",
                                           [FB_MEMORY_STATE_SPACE_ONLY] = "state-space",
                                           [FB_MEMORY_CONVOLUTION] = "convolution"};
static int body_wamit_state_space(const void* base) {
    const fbBodyDef* b = base;
    return b->wamit_prefix[0] != '\0' && (b->radiation_memory == FB_MEMORY_STATE_SPACE ||
                                          b->radiation_memory == FB_MEMORY_STATE_SPACE_ONLY);
}
static const fbKeySpec state_space_keys[] = {
    {.name = "tolerance",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbStateSpaceDef, tolerance),
     .help = "largest error e_ij of a pair's fit (relative to its diagonals' norms)",
     .range = FB_RANGE_STATE_SPACE_TOLERANCE},
    {.name = "max_order",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbStateSpaceDef, max_order),
     .help = "most poles of a pair's fit",
     .range = FB_RANGE_STATE_SPACE_MAX_ORDER},
};
static const fbKeyTable state_space_table = {
    "The state-space fits of the radiation memory (docs/theory.md).", state_space_keys, 2, NULL,
    NULL};
static const fbKeySpec hydro_keys[] = {
    {.name = "wamit",
     .kind = FB_KEY_SPECIAL,
     .special = &wamit_special,
     .offset = offsetof(fbBodyDef, wamit_prefix),
     .help = "prefix of WAMIT output (prefix.1, .3, .hst, .mmx, .pot), relative to the case file,\n"
             "or data:REL in freeboard's data folder (the default: pontoon53); replaces\n"
             "added_mass, damping and the hydrostatics; none: the constant added_mass and damping"},
    {.name = "radiation_memory",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbBodyDef, radiation_memory),
     .help = "with wamit: A_inf and K(t) from B(w) as a state-space model (true: pairs whose\n"
             "fit fails fall back to the convolution; state-space: a fallback is an error), as\n"
             "Cummins' convolution, or false: constant A and B at hydro.frequency",
     .choices = memory_names,
     .choice_count = 4,
     .applies = body_has_wamit,
     .applies_text = "hydro.wamit"},
    {.name = "state_space",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbBodyDef, state_space),
     .table = &state_space_table,
     .applies = body_wamit_state_space,
     .applies_text = "hydro.wamit with radiation_memory: true or state-space"},
    {.name = "frequency",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBodyDef, frequency),
     .unit = "rad/s",
     .unit_word = "rad/s",
     .help = "with wamit and no memory: A and B at this frequency; 0 = the sea's band centre",
     .range = {0.0, 100.0, 0, 0},
     .applies = body_wamit_constant,
     .applies_text = "hydro.wamit with radiation_memory: false"},
    {.name = "memory_time",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBodyDef, memory_time),
     .unit = "s",
     .unit_word = "seconds",
     .help = "truncation time of the retardation function K(t)",
     .range = {0.0, 1000.0, 1, 0},
     .applies = body_wamit_memory,
     .applies_text = "hydro.wamit with a radiation memory"},
    {.name = "added_mass",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, added_mass),
     .help = "constant added mass [kg, kg m^2] (memo eq. 11)",
     .special = &fb_case_matrix_special},
    {.name = "damping",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, damping),
     .help = "constant potential damping [N s/m, N m s]",
     .special = &fb_case_matrix_special},
    {.name = "viscous",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbBodyDef, viscous),
     .help = "viscous model of surge and sway (one per degree of freedom); cfd: the CFD\n"
             "report's added mass and damping along the long axis (docs/theory.md), drag across",
     .choices = viscous_names,
     .choice_count = 4},
    {.name = "coefficients",
     .kind = FB_KEY_SPECIAL,
     .special = &path_special,
     .offset = offsetof(fbBodyDef, coefficients_path),
     .help = "a coefficient file of `freeboard harmonic` (relative to the case): its entries\n"
             "replace Table 20 for viscous cfd and the added mass per direction; absent: none"},
    {.name = "drag_cd",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, drag_cd),
     .help = "drag coefficients [across (x, on L x D), along (y, on B x D)]",
     .range = {0.0, 10.0, 0, 0},
     .max_count = 2,
     .special = &fb_case_vector_special},
    {.name = "linear_damping",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, viscous_linear),
     .help = "linear viscous damping per dof [N s/m, N m s] (e.g. the CFD report's B)",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 6,
     .special = &fb_case_vector_special},
    {.name = "quadratic_damping",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, viscous_quadratic),
     .help = "quadratic damping per dof, F = -q |v| v",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 6,
     .special = &fb_case_vector_special},
    {.name = "excitation",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbBodyDef, excitation),
     .help = "wave excitation: builtin (Froude-Krylov on the bottoms + horizontal inertia),\n"
             "wamit (the .3 file), none, or auto (wamit when hydro.wamit has a .3, else builtin)",
     .choices = excitation_names,
     .choice_count = 4},
};
static const fbKeyTable hydro_table = {
    "Hydrodynamic coefficients of the body (estimates for the default: docs/theory.md).",
    hydro_keys, 13, NULL, NULL};

/* springs: the bridge and moorings as linear springs. */
static const fbKeySpec springs_keys[] = {
    {.name = "stiffness",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, springs),
     .help = "C_ext [N/m, N m/rad]: six numbers (the diagonal) or six rows of six",
     .special = &fb_case_matrix_special},
};
static const fbKeyTable springs_table = {"External springs standing in for the bridge.",
                                         springs_keys, 1, NULL, NULL};

/* bridge: pontoons of the case's type on a girder (beam.h, bridge_sim.h). */
static const char* const end_names[] = {[FB_BRIDGE_END_FIXED] = "fixed",
                                        [FB_BRIDGE_END_PINNED] = "pinned",
                                        [FB_BRIDGE_END_SPRING] = "spring"};
/* bridge.columns: the value of fbBridgeDef.rigid_columns (0 beam elements, 1 rigid links). */
static const char* const column_kind_names[] = {"beam", "rigid"};

static int bridge_given(const void* base) {
    return ((const fbBridgeSimDef*)base)->bridge.pontoon_count > 0;
}

/* The girder's length in use: bridge.length, or 125 m per span when it is 0 (as
 * fb_case_resolve_bridge resolves it). */
double fb_case_bridge_length(const fbBridgeSimDef* b) {
    return b->bridge.length > 0.0 ? b->bridge.length : 125.0 * (b->bridge.pontoon_count + 1);
}

/* One section over the whole girder (`girder:`, no `zones:`): a single zone whose end is 0, set
 * to the length by fb_case_resolve_bridge. */
int fb_case_bridge_one_girder(const void* base) {
    const fbBridgeDef* d = &((const fbBridgeSimDef*)base)->bridge;
    return d->zone_count == 1 && d->zone_end[0] == 0.0;
}

static int bridge_girder_applies(const void* base) {
    return bridge_given(base) && fb_case_bridge_one_girder(base);
}

static int bridge_start_is_spring(const void* base) {
    const fbBridgeSimDef* b = base;
    return bridge_given(base) && b->bridge.ends[0] == FB_BRIDGE_END_SPRING;
}

static int bridge_end_is_spring(const void* base) {
    const fbBridgeSimDef* b = base;
    return bridge_given(base) && b->bridge.ends[1] == FB_BRIDGE_END_SPRING;
}

static int bridge_columns_are_beams(const void* base) {
    return bridge_given(base) && !((const fbBridgeSimDef*)base)->bridge.rigid_columns;
}

/* The keys of a beam section (fbBeamSection), for the girder, its zones and the columns. */
#define SECTION_KEYS                                                                               \
    {.name = "EA",                                                                                 \
     .kind = FB_KEY_NUMBER,                                                                        \
     .offset = offsetof(fbBeamSection, EA),                                                        \
     .unit = "N",                                                                                  \
     .unit_word = "N",                                                                             \
     .help = "axial stiffness",                                                                    \
     .range = FB_RANGE_SECTION_STIFFNESS},                                                         \
        {.name = "EIy",                                                                            \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, EIy),                                                   \
         .unit = "N m^2",                                                                          \
         .unit_word = "N m^2",                                                                     \
         .help = "bending stiffness about y' (the girder's vertical bending)",                     \
         .range = FB_RANGE_SECTION_STIFFNESS},                                                     \
        {.name = "EIz",                                                                            \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, EIz),                                                   \
         .unit = "N m^2",                                                                          \
         .unit_word = "N m^2",                                                                     \
         .help = "bending stiffness about z' (the girder's horizontal bending)",                   \
         .range = FB_RANGE_SECTION_STIFFNESS},                                                     \
        {.name = "GJ",                                                                             \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, GJ),                                                    \
         .unit = "N m^2",                                                                          \
         .unit_word = "N m^2",                                                                     \
         .help = "torsional stiffness",                                                            \
         .range = FB_RANGE_SECTION_STIFFNESS},                                                     \
        {.name = "mass",                                                                           \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, mass),                                                  \
         .unit = "kg/m",                                                                           \
         .unit_word = "kg/m",                                                                      \
         .help = "mass per metre",                                                                 \
         .range = FB_RANGE_SECTION_MASS},                                                          \
        {.name = "polar",                                                                          \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, polar),                                                 \
         .unit = "kg m^2/m",                                                                       \
         .unit_word = "kg m^2/m",                                                                  \
         .help = "rotational mass per metre",                                                      \
         .range = FB_RANGE_SECTION_MASS},                                                          \
        {.name = "GAy",                                                                            \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, GAy),                                                   \
         .unit = "N",                                                                              \
         .unit_word = "N",                                                                         \
         .help = "shear stiffness along y' (with EIz); 0 = none",                                  \
         .range = FB_RANGE_SECTION_SHEAR},                                                         \
    {                                                                                              \
        .name = "GAz", .kind = FB_KEY_NUMBER, .offset = offsetof(fbBeamSection, GAz), .unit = "N", \
        .unit_word = "N", .help = "shear stiffness along z' (with EIy); 0 = none",                 \
        .range = FB_RANGE_SECTION_SHEAR                                                            \
    }

static const fbKeySpec section_keys[] = {SECTION_KEYS};
static const fbKeyTable girder_table = {
    "The girder's section along the whole bridge (or bridge.zones for sections that vary).",
    section_keys, 8, NULL, NULL};
static const fbKeyTable column_section_table = {
    "The columns' section (bridge.columns: beam); local x' down the column, z' along the girder.",
    section_keys, 8, NULL, NULL};

/* bridge.zones[i]: a section and the arc length where its zone ends, gathered from the
 * side-by-side arrays fbBridgeDef.zones and .zone_end (the section first, so that the section
 * keys' offsets serve it). */
typedef struct bridgeZone {
    fbBeamSection section;
    double end; /* [m] */
} bridgeZone;
_Static_assert(offsetof(bridgeZone, section) == 0, "bridgeZone.section must come first");
_Static_assert(sizeof(bridgeZone) <= FB_CASE_MAX_ITEM, "bridgeZone must fit an fbCaseItem");

static void zone_get(const void* base, int i, void* item) {
    const fbBridgeDef* d = &((const fbBridgeSimDef*)base)->bridge;
    bridgeZone* z = item;
    z->section = d->zones[i];
    z->end = d->zone_end[i];
}

static void zone_put(void* base, int i, const void* item) {
    fbBridgeDef* d = &((fbBridgeSimDef*)base)->bridge;
    const bridgeZone* z = item;
    d->zones[i] = z->section;
    d->zone_end[i] = z->end;
}

/* A new zone starts from the default girder's section. */
static void zone_init(void* item) {
    bridgeZone* z = item;
    z->section = fb_beam_section_girder();
    z->end = 0.0;
}

static const fbKeySpec zone_keys[] = {
    {.name = "end",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(bridgeZone, end),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "arc length from the start where the zone ends",
     .range = FB_RANGE_POSITIVE},
    SECTION_KEYS,
};
static const fbKeyTable zone_table = {NULL, zone_keys, 9, NULL, NULL};

/* bridge.moorings[i]: a spring at one pontoon. */
static const fbKeySpec mooring_keys[] = {
    {.name = "pontoon",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeMooring, pontoon),
     .required = 1,
     .help = "the pontoon's number, 1 for p01",
     .special = &fb_case_pontoon_number_special},
    {.name = "stiffness",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeMooring, stiffness),
     .required = 1,
     .help = "[N/m, N m/rad] in the pontoon's body frame: six numbers or six rows of six",
     .special = &fb_case_matrix_special},
};
static const fbKeyTable mooring_table = {NULL, mooring_keys, 2, NULL, NULL};

static int deck_model_is_swe(const void* base) {
    return ((const fbBridgeDeckModel*)base)->flow == FB_DECK_SWE;
}

/* A new entry: no pontoons, the cell model, the default grid. */
static void deck_model_init(void* item) {
    *(fbBridgeDeckModel*)item = fb_bridge_deck_model_default();
}

/* bridge.deck_models[i]: a deck model for chosen pontoons. */
static const fbKeySpec deck_model_keys[] = {
    {.name = "pontoons",
     .kind = FB_KEY_SPECIAL,
     .required = 1,
     .help = "the pontoons' numbers (1 for p01), or all",
     .special = &fb_case_deck_pontoons_special},
    {.name = "deck",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbBridgeDeckModel, flow),
     .required = 1,
     .help = "their deck-load model: cells or swe (as model.deck)",
     .choices = flow_names,
     .choice_count = 2},
    {.name = "swe",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbBridgeDeckModel, swe),
     .table = &swe_table,
     .applies = deck_model_is_swe,
     .applies_text = "deck: swe"},
};
static const fbKeyTable deck_model_table = {NULL, deck_model_keys, 3, NULL, NULL};

#define BRIDGE_KEY .applies = bridge_given, .applies_text = "bridge.pontoons > 0"
static const fbKeySpec bridge_keys[] = {
    {.name = "pontoons",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbBridgeSimDef, bridge.pontoon_count),
     .required = 1,
     .help = "number of pontoons (at bridge.stations, or equally spaced); 0 = one pontoon, no "
             "bridge",
     .range = {0, FB_BRIDGE_MAX_PONTOONS, 0, 0}},
    {.name = "length",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBridgeSimDef, bridge.length),
     .unit = "m",
     .unit_word = "metres",
     .help = "girder length between the abutments; 0 = 125 m x (pontoons + 1)",
     .range = {0.0, INFINITY, 0, 0},
     BRIDGE_KEY},
    {.name = "radius",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBridgeSimDef, bridge.radius),
     .unit = "m",
     .unit_word = "metres",
     .help = "plan radius of the girder: 0 straight, > 0 turning left, < 0 right",
     .range = FB_RANGE_ANY,
     BRIDGE_KEY},
    {.name = "direction",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBridgeSimDef, bridge.direction),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "direction of the girder at its start, from +x towards +y",
     .range = FB_RANGE_ANY,
     BRIDGE_KEY},
    {.name = "stations",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.stations),
     .unit = "m",
     .unit_word = "metres",
     .help = "arc length of each pontoon from the start; absent = equally spaced",
     .range = FB_RANGE_POSITIVE,
     .special = &fb_case_stations_special,
     BRIDGE_KEY},
    {.name = "headings",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.heading_offset),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "each pontoon's long axis from the girder's horizontal normal (0: across it)",
     .range = FB_RANGE_ANY,
     .special = &fb_case_headings_special,
     BRIDGE_KEY},
    {.name = "heights",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.heights),
     .unit = "m",
     .unit_word = "metres",
     .help = "height of the girder's axis above still water at each pontoon; absent = the\n"
             "default profile, 14 + 22 (1 - s / 1500 m) for s < 1500 m, else 14",
     .range = FB_RANGE_POSITIVE,
     .special = &fb_case_heights_special,
     BRIDGE_KEY},
    {.name = "end_heights",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.end_heights),
     .unit = "m",
     .unit_word = "metres",
     .help = "height of the girder's axis at the abutments, [start, end]",
     .range = FB_RANGE_ANY,
     .max_count = 2,
     .special = &fb_case_vector_special,
     BRIDGE_KEY},
    {.name = "elements_per_span",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbBridgeSimDef, bridge.elements_per_span),
     .help = "girder elements between pontoons",
     .range = FB_RANGE_BRIDGE_ELEMENTS_PER_SPAN,
     BRIDGE_KEY},
    {.name = "girder_depth",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBridgeSimDef, bridge.girder_depth),
     .unit = "m",
     .unit_word = "metres",
     .help = "depth of the box girder",
     .range = FB_RANGE_BRIDGE_GIRDER_DEPTH,
     BRIDGE_KEY},
    {.name = "start",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbBridgeSimDef, bridge.ends[0]),
     .help = "end condition at the first abutment (spring: bridge.start_spring)",
     .choices = end_names,
     .choice_count = 3,
     BRIDGE_KEY},
    {.name = "start_spring",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.end_springs[0]),
     .required = 1,
     .help = "the first abutment's springs [N/m, N m/rad], global frame",
     .special = &fb_case_matrix_special,
     .applies = bridge_start_is_spring,
     .applies_text = "bridge.start: spring"},
    {.name = "end",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbBridgeSimDef, bridge.ends[1]),
     .help = "end condition at the second abutment (spring: bridge.end_spring)",
     .choices = end_names,
     .choice_count = 3,
     BRIDGE_KEY},
    {.name = "end_spring",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.end_springs[1]),
     .required = 1,
     .help = "the second abutment's springs [N/m, N m/rad], global frame",
     .special = &fb_case_matrix_special,
     .applies = bridge_end_is_spring,
     .applies_text = "bridge.end: spring"},
    {.name = "rayleigh",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, rayleigh),
     .help = "structural damping C = a M + b K of girder and columns, [a 1/s, b s]",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 2,
     .special = &fb_case_vector_special,
     BRIDGE_KEY},
    {.name = "girder",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbBridgeSimDef, bridge.zones[0]),
     .table = &girder_table,
     .applies = bridge_girder_applies,
     .applies_text = "bridge.pontoons > 0 without bridge.zones"},
    {.name = "zones",
     .kind = FB_KEY_LIST,
     .help = "Instead of girder: sections that vary along the bridge, at most 8, each to the arc\n"
             "length `end` [m] (increasing, the last >= length; an element takes the zone of its\n"
             "midpoint), the girder's keys as in girder: (default the girder's estimates):\n"
             "  - {end: 1500.0, EIy: 1.2e12, mass: 18000.0}\n"
             "  - {end: 4875.0}",
     .table = &zone_table,
     .count_offset = offsetof(fbBridgeSimDef, bridge.zone_count),
     .stride = sizeof(bridgeZone),
     .max_count = FB_BRIDGE_MAX_ZONES,
     .item_init = zone_init,
     .item_get = zone_get,
     .item_put = zone_put,
     .omit = fb_case_bridge_one_girder,
     BRIDGE_KEY},
    {.name = "columns",
     .kind = FB_KEY_CHOICE,
     .offset = offsetof(fbBridgeSimDef, bridge.rigid_columns),
     .help = "columns from girder to pontoon deck: rigid links, or beam elements (bridge.column)",
     .choices = column_kind_names,
     .choice_count = 2,
     BRIDGE_KEY},
    {.name = "column",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbBridgeSimDef, bridge.column),
     .table = &column_section_table,
     .applies = bridge_columns_are_beams,
     .applies_text = "bridge.columns: beam"},
    {.name = "column_elements",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbBridgeSimDef, bridge.column_elements),
     .help = "beam elements per column",
     .range = FB_RANGE_BRIDGE_COLUMN_ELEMENTS,
     .applies = bridge_columns_are_beams,
     .applies_text = "bridge.columns: beam"},
    {.name = "moorings",
     .kind = FB_KEY_LIST,
     .offset = offsetof(fbBridgeSimDef, moorings),
     .help = "Moorings as linear springs at chosen pontoons, at most 32: the pontoon's number (1\n"
             "for p01) and its 6x6 stiffness at the body origin in the body frame (x across the\n"
             "pontoon, y along it), added to springs.stiffness (which acts at every pontoon):\n"
             "  - {pontoon: 10, stiffness: [2.0e5, 4.0e5, 0.0, 0.0, 0.0, 0.0]}",
     .table = &mooring_table,
     .count_offset = offsetof(fbBridgeSimDef, mooring_count),
     .stride = sizeof(fbBridgeMooring),
     .max_count = FB_BRIDGE_MAX_MOORINGS,
     BRIDGE_KEY},
    {.name = "force_stations",
     .kind = FB_KEY_SPECIAL,
     .offset = 0,
     .unit = "m",
     .unit_word = "metres",
     .help = "girder stations for section forces (channels sNN_N, sNN_T, sNN_My, sNN_Mz):\n"
             "arc lengths from the start, or pontoons (one at each pontoon)",
     .special = &fb_case_force_stations_special,
     BRIDGE_KEY},
    {.name = "deck_models",
     .kind = FB_KEY_LIST,
     .offset = offsetof(fbBridgeSimDef, deck_models),
     .help = "Deck-load models for chosen pontoons, at most 8 entries (the others keep\n"
             "model.deck; a pontoon in one entry only): the pontoons' numbers (1 for p01) or all,\n"
             "the model (cells or swe) and with swe its grid (the keys of model.swe, their\n"
             "defaults as there):\n"
             "  - {pontoons: [10, 11, 12], deck: swe, swe: {dx: 0.5}}",
     .table = &deck_model_table,
     .count_offset = offsetof(fbBridgeSimDef, deck_model_count),
     .stride = sizeof(fbBridgeDeckModel),
     .max_count = FB_BRIDGE_MAX_DECK_MODELS,
     .item_init = deck_model_init,
     BRIDGE_KEY},
};
#undef BRIDGE_KEY
static const char* const bridge_exclusive[] = {"girder", "zones", NULL};
static const fbKeyTable bridge_table = {
    "A floating bridge of pontoons of the type above on a girder (absent or pontoons 0: one\n"
    "pontoon on springs). Defaults: the Bjornafjorden estimates of docs/theory.md.",
    bridge_keys, (int)(sizeof bridge_keys / sizeof bridge_keys[0]), bridge_exclusive,
    fb_case_bridge_cross};

/* The top level. */
static const fbKeySpec case_keys[] = {
    {.name = "name",
     .kind = FB_KEY_TEXT,
     .offset = offsetof(fbCaseDef, name),
     .help = "case name for outputs; default: the file name without its extension",
     .text_size = FB_CASE_NAME_MAX,
     .file_name = 1},
    {.name = "pontoon",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, pontoon),
     .table = &pontoon_table},
    {.name = "deck",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, deck),
     .table = &deck_table},
    {.name = "model",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, model),
     .table = &model_table},
    {.name = "water",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, water),
     .table = &water_table},
    {.name = "waves",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, waves),
     .table = &waves_table},
    {.name = "simulation",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, sim),
     .table = &simulation_table},
    {.name = "initial",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, sim),
     .table = &initial_table},
    {.name = "current",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, sim),
     .table = &current_table},
    {.name = "body",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, body),
     .table = &body_table},
    {.name = "hydro",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, body),
     .table = &hydro_table},
    {.name = "springs",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, body),
     .table = &springs_table},
    {.name = "bridge",
     .kind = FB_KEY_TABLE,
     .offset = offsetof(fbCaseDef, bridge),
     .table = &bridge_table},
};
static const fbKeyTable case_table = {NULL, case_keys, 13, NULL, NULL};

const fbKeyTable* fb_case_schema(void) {
    return &case_table;
}
