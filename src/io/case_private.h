/* Case files, private: what the parts of the loader share (case_words.c, case_special.c,
 * case_bridge.c, case_schema.c, case_check.c, case_read.c, case_set.c, case.c).
 */
#ifndef FREEBOARD_CASE_PRIVATE_H
#define FREEBOARD_CASE_PRIVATE_H

#include <stdio.h>

#include "case_schema.h"
#include "textfile.h"
#include "yamltree.h"

/** Most keys in one table. */
#define MAX_TABLE_KEYS 32

/** Longest key path kept in messages, "pontoon.columns[15].diameter". */
#define PATH_MAX_LEN 160

/** Largest case file read [bytes]. */
#define MAX_FILE_SIZE (64u << 20)

/** Most cells along y as strips, and in a grid. */
#define MAX_STRIPS 100000
#define MAX_GRID_CELLS 1000000L

/** Where a loader is, for messages. */
struct fbCaseReader {
    const char* file;       /* file name in messages */
    const fbYamlNode* root; /* the document, to trace cross-field errors to a key */
    char* msg;              /* caller's buffer (may be NULL) */
    size_t msg_size;
};

/* Fields of a struct by offset. */
/* Fields of a struct by offset. */
static inline double* field_double(void* base, size_t offset) {
    return (double*)((char*)base + offset);
}

static inline const double* cfield_double(const void* base, size_t offset) {
    return (const double*)((const char*)base + offset);
}

static inline int* field_int(void* base, size_t offset) {
    return (int*)((char*)base + offset);
}

static inline const int* cfield_int(const void* base, size_t offset) {
    return (const int*)((const char*)base + offset);
}

/* "path.key", or "key" at the top level. */
static inline void join_path(char* out, size_t size, const char* path, const char* key) {
    if (snprintf(out, size, "%s%s%s", path, path[0] ? "." : "", key) < 0) {
        out[0] = '\0';
    }
}

/* "path[i]" for item i of a sequence. */
static inline void index_path(char* out, size_t size, const char* path, const char* key, size_t i) {
    if (snprintf(out, size, "%s%s%s[%zu]", path, path[0] && key[0] ? "." : "", key, i) < 0) {
        out[0] = '\0';
    }
}

/* ---- Numbers, ranges and messages in words (case_words.c) ---------------------------------- */

/** Writes "file:line:column: path: sentence" (path omitted when empty) and returns status. */
fbStatus fb_case_report(fbCaseReader* reader, fbStatus status, int line, int column,
                        const char* path, const char* fmt, ...);

/** The text after "got" for a value: the number itself if it reads as one, else a description. */
const char* fb_case_got_text(const fbYamlNode* node, char* buf, size_t size);

/** snprintf for texts that may be cut short. */
void fb_case_put(char* buf, size_t size, const char* fmt, ...);

/** What a key's value must be, as it follows "must be": "a positive number of metres". */
const char* fb_case_requirement(const fbKeySpec* spec, char* buf, size_t size);

/* ---- Keys that do not fit one field (case_special.c) --------------------------------------- */

/** Reads a number for a special key into *v: PARSE if it is not one, INVALID if out of range
 * (`alternative` is appended to the requirement, e.g. ", or table"). */
fbStatus fb_case_read_number_in_range(fbCaseReader* reader, const fbKeySpec* spec,
                                      const fbYamlNode* key, const fbYamlNode* value,
                                      const char* path, const char* alternative, double* v);

/** Checks a number of a special key; writes the sentence. */
fbStatus fb_case_check_number_in_range(const fbKeySpec* spec, double v, const char* alternative,
                                       char* msg, size_t msg_size);

/** Writes the field name of a special key's check. */
void fb_case_set_field(char* field, size_t field_size, const char* name);

extern const fbKeySpecial fb_case_nu_special;
extern const fbKeySpecial fb_case_nu_period_special;
extern const fbKeySpecial fb_case_nu_heading_special;
extern const fbKeySpecial fb_case_vector_special;
extern const fbKeySpecial fb_case_matrix_special;
extern const fbKeySpecial fb_case_dofs_special;
extern const fbKeySpecial fb_case_bow_special;
extern const fbKeySpecial fb_case_strips_special;
extern const fbKeySpecial fb_case_grid_special;
extern const fbKeySpecial fb_case_gamma_special;
extern const fbKeySpecial fb_case_depth_special;

/* ---- The bridge's special keys (case_bridge.c) -------------------------------------------- */

extern const fbKeySpecial fb_case_stations_special;
extern const fbKeySpecial fb_case_heights_special;
extern const fbKeySpecial fb_case_headings_special;
extern const fbKeySpecial fb_case_pontoon_number_special;
extern const fbKeySpecial fb_case_deck_pontoons_special;
extern const fbKeySpecial fb_case_force_stations_special;

/** bridge: the rules across its keys (a table's cross check). */
fbStatus fb_case_bridge_cross(const void* base, char* msg, size_t msg_size, char* field,
                              size_t field_size);

/* ---- The schema (case_schema.c) ------------------------------------------------------------ */

/** The girder's length of a bridge: 125 m a span unless bridge.length is given [m]. */
double fb_case_bridge_length(const fbBridgeSimDef* b);

/** 1 if the bridge has one section over the whole girder (`girder:`, no `zones:`). */
int fb_case_bridge_one_girder(const void* base);

/* ---- Checking (case_check.c) --------------------------------------------------------------- */

/** Checks every key of a table on the struct at `base`. On failure writes the sentence into msg
 * and the full key path ("pontoon.columns[1]") into `where`. */
fbStatus fb_case_check_table(const fbKeyTable* table, const void* base, const char* path, char* msg,
                             size_t msg_size, char* where, size_t where_size);

/** Checks a text field: zero-terminated in its array, not empty, no control characters. */
fbStatus fb_case_check_text(const char* text, const fbKeySpec* spec, char* msg, size_t msg_size);

/* ---- Reading (case_read.c) ----------------------------------------------------------------- */

/** The line and column of a key path ("pontoon.columns[1].x") in the document, or of the
 * deepest part of the path that is in the file. */
void fb_case_mark_of_path(const fbYamlNode* root, const char* path, int* line, int* column);

/** Reads one given key's value into the struct at `base`. */
fbStatus fb_case_read_value(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                            const fbYamlNode* value, void* base, const char* path);

/** Reads a mapping with its table into the struct at `base` (`at`: where the mapping stands,
 * for messages when it is missing). */
fbStatus fb_case_read_table(fbCaseReader* reader, const fbKeyTable* table, const fbYamlNode* at,
                            const fbYamlNode* mapping, void* base, const char* path);

#endif
