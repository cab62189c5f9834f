/* Case files: one study in YAML (docs/cli.md lists every key with its default, unit and range).
 *
 * Loading starts from the embedded default case (fb_case_def_default) and overrides what the
 * file gives. Errors are written as "file:line:column: key: sentence" into the caller's buffer.
 */
#ifndef FREEBOARD_CASE_H
#define FREEBOARD_CASE_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/bridge_sim.h>
#include <freeboard/deck.h>
#include <freeboard/export.h>
#include <freeboard/geometry.h>
#include <freeboard/status.h>
#include <freeboard/water.h>
#include <freeboard/sim.h>
#include <freeboard/waves.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The default case's `hydro.wamit`: pontoon53 (A(w), B(w), excitation, hydrostatics of the
 * default pontoon) in the data folder installed with the library (fb_data_dir). */
#define FB_DEFAULT_WAMIT "data:hydro/pontoon53/pontoon53"

/** Longest case name kept, terminating zero included. */
#define FB_CASE_NAME_MAX 128

/** One study. */
typedef struct fbCaseDef {
    char name[FB_CASE_NAME_MAX]; /* `name:`; default: the file name without its extension, or
                                    "bjornafjorden" for the embedded default */
    fbPontoonDef pontoon;        /* `pontoon:` */
    fbDeckDef deck;              /* `deck:` */
    fbDeckModelDef model;        /* `model:` */
    fbWaterDef water;            /* `water:` */
    fbWaveDef waves;             /* `waves:` (the sea state; default the 100-year JONSWAP) */
    fbSimDef sim;                /* `simulation:`, `initial:` and `current:` */
    fbBodyDef body;              /* `body:`, `hydro:` and `springs:` */
    fbBridgeSimDef bridge;       /* `bridge:`: a bridge of pontoons of the type above when
                                    bridge.bridge.pontoon_count > 0 (the default 0: one
                                    pontoon); the rest defaults to the Bjornafjorden bridge */
} fbCaseDef;

/** The embedded default case: the Bjornafjorden pontoon in the 100-year sea state with the
 * memo's parameters (alpha 1.2, nu 1.8, 10 strips). */
FB_API fbCaseDef fb_case_def_default(void);

/** Loads a case file. On failure returns FB_ERR_IO (cannot read), FB_ERR_PARSE (not YAML, or
 * unknown or mistyped key) or FB_ERR_INVALID (value out of range, inconsistent values) with
 * "path:line:column: key: sentence" in msg; *out is then left unchanged. */
FB_API fbStatus fb_case_load(const char* path, fbCaseDef* out, char* msg, size_t msg_size);

/** As fb_case_load, from text in memory; `name` is used in messages and for the default case
 * name. `text` need not be zero-terminated. */
FB_API fbStatus fb_case_load_string(const char* text, size_t length, const char* name,
                                    fbCaseDef* out, char* msg, size_t msg_size);

/** Checks the cross-field rules of a case (those fb_pontoon_validate checks and the value
 * ranges of every key). Returns FB_ERR_INVALID with "key: sentence" in msg. */
FB_API fbStatus fb_case_validate(const fbCaseDef* def, char* msg, size_t msg_size);

/** Resolves `model.nu_period: auto` and `model.nu_heading: auto` from the case's sea state:
 * the peak period (a regular wave's period; for a sum, that of the sea state with the largest
 * height) and its direction minus the pontoon's long-axis direction (`simulation.heading`);
 * without waves (`spectrum: none`) 5.2 s and 0 deg. Values given in the file are kept. */
FB_API void fb_case_resolve_nu(fbCaseDef* def);

/** Sets one key by its dotted path, as a case file would give it: `dotted_key` sections and
 * key joined by dots ("waves.seed", "simulation.duration", "model.alpha"), `yaml_value` the
 * value's YAML text ("3", "[4, 8]", "table"). The same tables, reading and checks as
 * fb_case_load: FB_ERR_PARSE for an unknown key (with the nearest one suggested), a key that
 * does not apply or a mistyped value; FB_ERR_INVALID for a value out of range or inconsistent
 * with the others. Messages are "key: sentence"; *def is unchanged on failure. */
FB_API fbStatus fb_case_set(fbCaseDef* def, const char* dotted_key, const char* yaml_value,
                            char* msg, size_t msg_size);

/** Where the case file `path` gives `dotted_key` ("simulation.output_interval"): 1 with its
 * line and column (1-based), or 0 when the file does not give it (or cannot be read). */
FB_API int fb_case_key_mark(const char* path, const char* dotted_key, int* line, int* column);

/** The unit symbol of a case key by its dotted path ("m" for "waves.hs", "deg" for
 * "waves.direction"); NULL for an unknown key or one without a unit. Static storage. */
FB_API const char* fb_case_key_unit(const char* dotted_key);

/** Resolves the bridge's automatic values: a length of 0 becomes 125 m x (pontoons + 1), the one
 * section of `bridge.girder` (a single zone ending at 0) reaches that length, and
 * `springs.stiffness` left at the single pontoon's default (which stands in for the bridge) is
 * dropped: in a bridge, springs are moorings at every pontoon (`bridge.moorings` adds springs at
 * chosen pontoons on top of them). The columns' foot (`fbBridgeDef.deck_height`) is set to the
 * pontoon deck, `pontoon.freeboard`. Call it before building the bridge (fb_bridge_sim_create). */
FB_API void fb_case_resolve_bridge(fbCaseDef* def);

/** Writes a case as YAML that fb_case_load reads back to the same definition. With `comments`
 * non-zero every key carries its unit, range and default as a comment (freeboard init). */
FB_API fbStatus fb_case_write(FILE* stream, const fbCaseDef* def, int comments);

/** The folder of the data installed with the library (DATADIR/freeboard: hydro/pontoon53/...)
 * into `out`: $FREEBOARD_DATA_DIR when set, else the folder beside the library as installed,
 * else the source tree's data/ (an uninstalled build), else the install prefix's; the first
 * holding hydro/. FB_ERR_IO with the places tried when none does. */
FB_API fbStatus fb_data_dir(char* out, size_t size, char* msg, size_t msg_size);

/** Whether a path a case gives (`hydro.wamit`) names a file of the data folder: "data:REL". */
FB_API int fb_case_path_is_data(const char* given);

/** The path to open for a file a case gives: "data:REL" is REL in fb_data_dir (the default
 * `hydro.wamit: data:hydro/pontoon53/pontoon53`), an absolute path or one without a case file
 * is as given, another is relative to the case file's folder. FB_ERR_IO when the data folder is
 * not found, FB_ERR_INVALID when the result does not fit in `size`. */
FB_API fbStatus fb_case_file_path(const char* case_path, const char* given, char* out, size_t size,
                                  char* msg, size_t msg_size);

/** FB_ERR_INVALID, saying what to give, when a case keeps the default `hydro.wamit`
 * (FB_DEFAULT_WAMIT, the default pontoon's data) with another pontoon (shape, length, beam or
 * draft changed); FB_OK otherwise. The runs check it before they read the data. */
FB_API fbStatus fb_case_wamit_check(const fbCaseDef* def, char* msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif
