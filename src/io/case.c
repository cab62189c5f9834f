/* Case files: the schema tables, the loader and fb_case_validate (see case.h, case_schema.h).
 *
 * Loading parses the YAML into a tree (yamltree.h), copies the default case and reads every
 * mapping with its table: unknown and duplicate keys, mistyped values and values out of range
 * are reported at their key's line and column. The loaded case then goes through the same
 * checks as fb_case_validate (ranges and cross-field rules such as fb_pontoon_validate), whose
 * offending key is traced back to its place in the file.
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

#include "case_schema.h"
#include "textfile.h"
#include "yamltree.h"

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

/* ---------------------------------------------------------------------------------------------
 * Small helpers: fields, paths, messages
 * ------------------------------------------------------------------------------------------- */

/* Fields of a struct by offset. */
static double* field_double(void* base, size_t offset) {
    return (double*)((char*)base + offset);
}

static const double* cfield_double(const void* base, size_t offset) {
    return (const double*)((const char*)base + offset);
}

static int* field_int(void* base, size_t offset) {
    return (int*)((char*)base + offset);
}

static const int* cfield_int(const void* base, size_t offset) {
    return (const int*)((const char*)base + offset);
}

/* "path.key", or "key" at the top level. */
static void join_path(char* out, size_t size, const char* path, const char* key) {
    if (snprintf(out, size, "%s%s%s", path, path[0] ? "." : "", key) < 0) {
        out[0] = '\0';
    }
}

/* "path[i]" for item i of a sequence. */
static void index_path(char* out, size_t size, const char* path, const char* key, size_t i) {
    if (snprintf(out, size, "%s%s%s[%zu]", path, path[0] && key[0] ? "." : "", key, i) < 0) {
        out[0] = '\0';
    }
}

/* Writes "file:line:column: path: sentence" (path omitted when empty) and returns status. */
static fbStatus report(fbCaseReader* reader, fbStatus status, int line, int column,
                       const char* path, const char* fmt, ...) {
    if (reader->msg == NULL || reader->msg_size == 0) {
        return status;
    }
    int n;
    if (reader->file == NULL) {
        /* fb_case_set without a file: "path: sentence". */
        n = snprintf(reader->msg, reader->msg_size, "%s%s", path, path[0] ? ": " : "");
    } else if (path[0] != '\0') {
        n = snprintf(reader->msg, reader->msg_size, "%s:%d:%d: %s: ", reader->file, line, column,
                     path);
    } else {
        n = snprintf(reader->msg, reader->msg_size, "%s:%d:%d: ", reader->file, line, column);
    }
    if (n >= 0 && (size_t)n < reader->msg_size) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(reader->msg + n, reader->msg_size - (size_t)n, fmt, args);
        va_end(args);
    }
    return status;
}

/* The text after "got" for a value: the number itself if it reads as one, else a description. */
static const char* got_text(const fbYamlNode* node, char* buf, size_t size) {
    double v;
    if (fb_yaml_double(node, &v) == FB_OK) {
        snprintf(buf, size, "%s", node->text);
        return buf;
    }
    return fb_yaml_describe(node, buf, size);
}

/* 1 if v lies in the range. NaN never does. */
static int in_range(double v, fbRange r) {
    int above = r.min_open ? v > r.min : v >= r.min;
    int below = r.max_open ? v < r.max : v <= r.max;
    return above && below;
}

/* ---------------------------------------------------------------------------------------------
 * Numbers and ranges in words
 * ------------------------------------------------------------------------------------------- */

/* Shortest text of a finite number that strtod reads back exactly: fixed notation for
 * everyday magnitudes ("10", "14.9", "0.0001"), exponents outside them ("1e-300"). */
static const char* plain_number(double value, char* buf, size_t size) {
    double magnitude = fabs(value);
    if (value == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15)) {
        for (int decimals = 0; decimals <= 20; decimals++) {
            snprintf(buf, size, "%.*f", decimals, value);
            if (strtod(buf, NULL) == value) {
                return buf;
            }
        }
    }
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(buf, size, "%.*g", digits, value);
        if (strtod(buf, NULL) == value) {
            break;
        }
    }
    return buf;
}

const char* fb_case_format_number(double value, char* buf, size_t size) {
    plain_number(value, buf, size);
    /* Whole numbers get ".0" so that they read as real numbers: "53.0". */
    if (strpbrk(buf, ".eEni") == NULL && strlen(buf) + 2 < size) {
        strcat(buf, ".0");
    }
    return buf;
}

const char* fb_case_range_text(const fbKeySpec* spec, char* buf, size_t size) {
    fbRange r = spec->range;
    char lo[48], hi[48];

    /* Integers: "1 to 100000" or ">= 1". */
    if (spec->kind == FB_KEY_INT) {
        if (isfinite(r.max)) {
            snprintf(buf, size, "%.0f to %.0f", r.min, r.max);
        } else {
            snprintf(buf, size, ">= %.0f", r.min);
        }
        return buf;
    }

    /* Numbers: "> 0", "> 0 and <= 5", "any value". */
    plain_number(r.min, lo, sizeof lo);
    plain_number(r.max, hi, sizeof hi);
    if (!isfinite(r.min) && !isfinite(r.max)) {
        snprintf(buf, size, "any value");
    } else if (!isfinite(r.max)) {
        snprintf(buf, size, "%s %s", r.min_open ? ">" : ">=", lo);
    } else if (!isfinite(r.min)) {
        snprintf(buf, size, "%s %s", r.max_open ? "<" : "<=", hi);
    } else {
        snprintf(buf, size, "%s %s and %s %s", r.min_open ? ">" : ">=", lo,
                 r.max_open ? "<" : "<=", hi);
    }
    return buf;
}

/* snprintf for texts that may be cut short. */
static void put(char* buf, size_t size, const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    vsnprintf(buf, size, fmt, args);
    va_end(args);
}

/* What a key's value must be, as it follows "must be": "a positive number of metres",
 * "rectangle or circtangle", "a whole number from 1 to 100000". */
static const char* requirement(const fbKeySpec* spec, char* buf, size_t size) {
    fbRange r = spec->range;
    char lo[48], hi[48], unit[48] = "";

    if (spec->unit_word != NULL) {
        snprintf(unit, sizeof unit, " of %s", spec->unit_word);
    }
    plain_number(r.min, lo, sizeof lo);
    plain_number(r.max, hi, sizeof hi);

    switch (spec->kind) {
        case FB_KEY_NUMBER:
        case FB_KEY_SPECIAL:
            if (r.min == 0.0 && r.min_open && !isfinite(r.max)) {
                put(buf, size, "a positive number%s", unit);
            } else if (!isfinite(r.min) && !isfinite(r.max)) {
                put(buf, size, "a finite number%s", unit);
            } else if (!isfinite(r.max)) {
                put(buf, size, "a number%s %s %s", unit,
                    r.min_open ? "greater than" : "of at least", lo);
            } else if (!isfinite(r.min)) {
                put(buf, size, "a number%s %s %s", unit, r.max_open ? "less than" : "of at most",
                    hi);
            } else {
                put(buf, size, "a number%s %s %s and %s %s", unit,
                    r.min_open ? "greater than" : "of at least", lo,
                    r.max_open ? "less than" : "at most", hi);
            }
            break;
        case FB_KEY_INT:
            if (isfinite(r.max)) {
                put(buf, size, "a whole number from %.0f to %.0f", r.min, r.max);
            } else {
                put(buf, size, "a whole number of at least %.0f", r.min);
            }
            break;
        case FB_KEY_CHOICE: {
            /* "a, b or c" */
            size_t n = 0;
            buf[0] = '\0';
            for (int i = 0; i < spec->choice_count && n < size; i++) {
                const char* sep = i == 0 ? "" : i == spec->choice_count - 1 ? " or " : ", ";
                int k = snprintf(buf + n, size - n, "%s%s", sep, spec->choices[i]);
                n += k > 0 ? (size_t)k : 0;
            }
            break;
        }
        case FB_KEY_TEXT:
            put(buf, size, "a text of 1 to %zu characters", spec->text_size - 1);
            break;
        case FB_KEY_TABLE:
            put(buf, size, "a mapping of keys");
            break;
        case FB_KEY_LIST:
            put(buf, size, "a sequence of mappings");
            break;
    }
    return buf;
}

/* ---------------------------------------------------------------------------------------------
 * Suggestions for misspelt keys
 * ------------------------------------------------------------------------------------------- */

/* ---------------------------------------------------------------------------------------------
 * Keys that do not fit one field
 * ------------------------------------------------------------------------------------------- */

/* Reads a number for a special key into *v: PARSE if it is not one, INVALID if out of range
 * (`alternative` is appended to the requirement, e.g. ", or table"). */
static fbStatus read_number_in_range(fbCaseReader* reader, const fbKeySpec* spec,
                                     const fbYamlNode* key, const fbYamlNode* value,
                                     const char* path, const char* alternative, double* v) {
    char need[128], got[80];
    requirement(spec, need, sizeof need);
    if (fb_yaml_double(value, v) != FB_OK) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path, "must be %s%s, got %s",
                      need, alternative, got_text(value, got, sizeof got));
    }
    if (!in_range(*v, spec->range)) {
        return report(reader, FB_ERR_INVALID, key->line, key->column, path, "must be %s%s, got %s",
                      need, alternative, value->text);
    }
    return FB_OK;
}

/* Checks a number of a special key; writes the sentence. */
static fbStatus check_number_in_range(const fbKeySpec* spec, double v, const char* alternative,
                                      char* msg, size_t msg_size) {
    if (in_range(v, spec->range)) {
        return FB_OK;
    }
    char need[128], got[48];
    snprintf(msg, msg_size, "must be %s%s, got %s", requirement(spec, need, sizeof need),
             alternative, fb_case_format_number(v, got, sizeof got));
    return FB_ERR_INVALID;
}

/* Writes the field name of a special key's check. */
static void set_field(char* field, size_t field_size, const char* name) {
    if (field != NULL && field_size > 0) {
        snprintf(field, field_size, "%s", name);
    }
}

/* model.nu: a constant (nu_mode constant) or the word `table` (nu_mode table). */
static fbStatus nu_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                        const fbYamlNode* value, void* base, const char* path) {
    fbDeckModelDef* model = base;
    const char* word = fb_yaml_string(value);
    if (word != NULL && strcmp(word, "table") == 0) {
        model->nu_mode = FB_NU_TABLE;
        return FB_OK;
    }
    if (word != NULL && strcmp(word, "table-per-component") == 0) {
        model->nu_mode = FB_NU_PER_COMPONENT;
        return FB_OK;
    }
    double v;
    fbStatus status = read_number_in_range(reader, spec, key, value, path, ", or table", &v);
    if (status == FB_OK) {
        model->nu_mode = FB_NU_CONSTANT;
        model->nu = v;
    }
    return status;
}

static int nu_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbDeckModelDef* model = base;
    (void)spec;
    if (model->nu_mode == FB_NU_TABLE) {
        snprintf(buf, size, "table");
    } else if (model->nu_mode == FB_NU_PER_COMPONENT) {
        snprintf(buf, size, "table-per-component");
    } else {
        fb_case_format_number(model->nu, buf, size);
    }
    return 1;
}

static fbStatus nu_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                         char* field, size_t field_size) {
    const fbDeckModelDef* model = base;
    set_field(field, field_size, "nu");
    if (model->nu_mode != FB_NU_CONSTANT && model->nu_mode != FB_NU_TABLE &&
        model->nu_mode != FB_NU_PER_COMPONENT) {
        snprintf(msg, msg_size, "nu_mode must be FB_NU_CONSTANT or FB_NU_TABLE, got %d",
                 (int)model->nu_mode);
        return FB_ERR_INVALID;
    }
    /* The constant is only used, and only written, in constant mode. */
    if (model->nu_mode != FB_NU_CONSTANT) {
        return FB_OK;
    }
    return check_number_in_range(spec, model->nu, ", or table", msg, msg_size);
}

/* model.nu_period: a period, or `auto` (stored as 0: from the sea state). */
static fbStatus nu_period_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                               const fbYamlNode* value, void* base, const char* path) {
    fbDeckModelDef* model = base;
    const char* word = fb_yaml_string(value);
    if (word != NULL && strcmp(word, "auto") == 0) {
        model->nu_period = 0.0;
        return FB_OK;
    }
    return read_number_in_range(reader, spec, key, value, path, ", or auto", &model->nu_period);
}

static int nu_period_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbDeckModelDef* model = base;
    (void)spec;
    if (model->nu_period <= 0.0) {
        snprintf(buf, size, "auto");
    } else {
        fb_case_format_number(model->nu_period, buf, size);
    }
    return 1;
}

static fbStatus nu_period_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                                char* field, size_t field_size) {
    const fbDeckModelDef* model = base;
    set_field(field, field_size, "nu_period");
    if (model->nu_period <= 0.0 && !isnan(model->nu_period)) {
        return FB_OK;
    }
    return check_number_in_range(spec, model->nu_period, ", or auto", msg, msg_size);
}

/* model.nu_heading: an angle, or `auto` (stored as NaN: from the sea state). */
static fbStatus nu_heading_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                                const fbYamlNode* value, void* base, const char* path) {
    fbDeckModelDef* model = base;
    const char* word = fb_yaml_string(value);
    if (word != NULL && strcmp(word, "auto") == 0) {
        model->nu_heading = NAN;
        return FB_OK;
    }
    return read_number_in_range(reader, spec, key, value, path, ", or auto", &model->nu_heading);
}

static int nu_heading_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbDeckModelDef* model = base;
    (void)spec;
    if (isnan(model->nu_heading)) {
        snprintf(buf, size, "auto");
    } else {
        fb_case_format_number(model->nu_heading, buf, size);
    }
    return 1;
}

static fbStatus nu_heading_check(const fbKeySpec* spec, const void* base, char* msg,
                                 size_t msg_size, char* field, size_t field_size) {
    const fbDeckModelDef* model = base;
    set_field(field, field_size, "nu_heading");
    if (isnan(model->nu_heading)) {
        return FB_OK;
    }
    return check_number_in_range(spec, model->nu_heading, ", or auto", msg, msg_size);
}

/* pontoon.bow_length: a length, or the word `auto` (stored as -1: half the beam). */
static fbStatus bow_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                         const fbYamlNode* value, void* base, const char* path) {
    fbPontoonDef* pontoon = base;
    const char* word = fb_yaml_string(value);
    if (word != NULL && strcmp(word, "auto") == 0) {
        pontoon->bow_length = -1.0;
        return FB_OK;
    }
    return read_number_in_range(reader, spec, key, value, path, ", or auto", &pontoon->bow_length);
}

static int bow_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbPontoonDef* pontoon = base;
    (void)spec;
    if (pontoon->bow_length < 0.0) {
        snprintf(buf, size, "auto");
    } else {
        fb_case_format_number(pontoon->bow_length, buf, size);
    }
    return 1;
}

static fbStatus bow_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                          char* field, size_t field_size) {
    const fbPontoonDef* pontoon = base;
    set_field(field, field_size, "bow_length");
    /* Any negative value means auto (geometry.h). */
    if (pontoon->bow_length < 0.0) {
        return FB_OK;
    }
    return check_number_in_range(spec, pontoon->bow_length, ", or auto", msg, msg_size);
}

/* deck.strips: N strips along y (grid 0, nx 1, ny N). */
static fbStatus strips_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                            const fbYamlNode* value, void* base, const char* path) {
    fbDeckDef* deck = base;
    char got[80];
    int n;
    if (fb_yaml_int(value, &n) != FB_OK) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be a whole number of strips from 1 to %d, got %s", MAX_STRIPS,
                      got_text(value, got, sizeof got));
    }
    if (!in_range(n, spec->range)) {
        return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                      "must be a whole number of strips from 1 to %d, got %s", MAX_STRIPS,
                      value->text);
    }
    deck->grid = 0;
    deck->nx = 1;
    deck->ny = n;
    return FB_OK;
}

static int strips_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbDeckDef* deck = base;
    (void)spec;
    if (deck->grid != 0) {
        return 0;
    }
    snprintf(buf, size, "%d", deck->ny);
    return 1;
}

static fbStatus strips_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                             char* field, size_t field_size) {
    const fbDeckDef* deck = base;
    set_field(field, field_size, "strips");
    if (deck->grid != 0) {
        return FB_OK;
    }
    if (deck->nx != 1) {
        snprintf(msg, msg_size, "strips are one cell across: nx must be 1, got %d", deck->nx);
        return FB_ERR_INVALID;
    }
    if (!in_range(deck->ny, spec->range)) {
        snprintf(msg, msg_size, "must be a whole number of strips from 1 to %d, got %d", MAX_STRIPS,
                 deck->ny);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

/* deck.grid: [nx, ny] cells (grid 1). */
static fbStatus grid_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                          const fbYamlNode* value, void* base, const char* path) {
    fbDeckDef* deck = base;
    char got[80];
    int n[2];
    (void)spec;

    /* A sequence of two whole numbers, each at least 1. */
    if (value->kind != FB_YAML_SEQUENCE || value->count != 2) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be [nx, ny], two whole numbers of cells across and along, got %s",
                      value->kind == FB_YAML_SEQUENCE ? "a sequence of another length"
                                                      : got_text(value, got, sizeof got));
    }
    for (size_t i = 0; i < 2; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        const char* which = i == 0 ? "nx" : "ny";
        if (fb_yaml_int(item, &n[i]) != FB_OK) {
            return report(reader, FB_ERR_PARSE, item->line, item->column, path,
                          "%s must be a whole number, got %s", which,
                          got_text(item, got, sizeof got));
        }
        if (n[i] < 1) {
            return report(reader, FB_ERR_INVALID, item->line, item->column, path,
                          "%s must be at least 1, got %d", which, n[i]);
        }
    }

    /* Not too many cells. */
    if ((long long)n[0] * n[1] > MAX_GRID_CELLS) {
        return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                      "nx * ny must be at most %ld cells, got %d * %d", MAX_GRID_CELLS, n[0], n[1]);
    }
    deck->grid = 1;
    deck->nx = n[0];
    deck->ny = n[1];
    return FB_OK;
}

static int grid_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbDeckDef* deck = base;
    (void)spec;
    if (deck->grid != 1) {
        return 0;
    }
    snprintf(buf, size, "[%d, %d]", deck->nx, deck->ny);
    return 1;
}

static fbStatus grid_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                           char* field, size_t field_size) {
    const fbDeckDef* deck = base;
    (void)spec;
    set_field(field, field_size, "grid");
    if (deck->grid != 0 && deck->grid != 1) {
        snprintf(msg, msg_size, "grid must be 0 (strips) or 1 (an nx by ny grid), got %d",
                 deck->grid);
        return FB_ERR_INVALID;
    }
    if (deck->grid == 0) {
        return FB_OK;
    }
    if (deck->nx < 1 || deck->ny < 1) {
        snprintf(msg, msg_size, "nx and ny must be at least 1, got [%d, %d]", deck->nx, deck->ny);
        return FB_ERR_INVALID;
    }
    if ((long long)deck->nx * deck->ny > MAX_GRID_CELLS) {
        snprintf(msg, msg_size, "nx * ny must be at most %ld cells, got %d * %d", MAX_GRID_CELLS,
                 deck->nx, deck->ny);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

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

/* waves.gamma: a number, or the word `dnv` (stored as FB_GAMMA_DNV: DNV's rule from Tp/sqrt(Hs)).
 */
static fbStatus gamma_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                           const fbYamlNode* value, void* base, const char* path) {
    fbSeaStateDef* sea = base;
    const char* word = fb_yaml_string(value);
    if (word != NULL && strcmp(word, "dnv") == 0) {
        sea->gamma = FB_GAMMA_DNV;
        return FB_OK;
    }
    return read_number_in_range(reader, spec, key, value, path, ", or dnv", &sea->gamma);
}

static int gamma_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbSeaStateDef* sea = base;
    (void)spec;
    if (sea->gamma == FB_GAMMA_DNV) {
        snprintf(buf, size, "dnv");
    } else {
        fb_case_format_number(sea->gamma, buf, size);
    }
    return 1;
}

static fbStatus gamma_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                            char* field, size_t field_size) {
    const fbSeaStateDef* sea = base;
    set_field(field, field_size, "gamma");
    if (sea->gamma == FB_GAMMA_DNV) {
        return FB_OK;
    }
    return check_number_in_range(spec, sea->gamma, ", or dnv", msg, msg_size);
}

/* waves.depth: a depth in metres, or the word `deep` (stored as FB_DEPTH_DEEP). */
static fbStatus depth_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                           const fbYamlNode* value, void* base, const char* path) {
    fbWaveDef* waves = base;
    const char* word = fb_yaml_string(value);
    if (word != NULL && strcmp(word, "deep") == 0) {
        waves->depth = FB_DEPTH_DEEP;
        return FB_OK;
    }
    return read_number_in_range(reader, spec, key, value, path, ", or deep", &waves->depth);
}

static int depth_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbWaveDef* waves = base;
    (void)spec;
    if (waves->depth == FB_DEPTH_DEEP) {
        snprintf(buf, size, "deep");
    } else {
        fb_case_format_number(waves->depth, buf, size);
    }
    return 1;
}

static fbStatus depth_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                            char* field, size_t field_size) {
    const fbWaveDef* waves = base;
    set_field(field, field_size, "depth");
    if (waves->depth == FB_DEPTH_DEEP) {
        return FB_OK;
    }
    return check_number_in_range(spec, waves->depth, ", or deep", msg, msg_size);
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
        set_field(field, field_size, "spectrum");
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
        set_field(field, field_size, "components");
        snprintf(msg, msg_size, "spectrum: sum needs 1 to %d sea states in components, got %d",
                 FB_WAVE_MAX_SEA_STATES, waves->component_count);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

/* A vector of spec->max_count numbers at spec->offset: a sequence of numbers, each in range. */
static fbStatus vector_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                            const fbYamlNode* value, void* base, const char* path) {
    double* v = (double*)((char*)base + spec->offset);
    int n = spec->max_count;
    char got[80], need[128];
    if (value->kind != FB_YAML_SEQUENCE || (int)value->count != n) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be a sequence of %d numbers, got %s", n,
                      value->kind == FB_YAML_SEQUENCE ? "a sequence of another length"
                                                      : got_text(value, got, sizeof got));
    }
    for (int i = 0; i < n; i++) {
        const fbYamlNode* item = fb_yaml_item(value, (size_t)i);
        double x;
        if (fb_yaml_double(item, &x) != FB_OK || !in_range(x, spec->range)) {
            return report(reader, fb_yaml_double(item, &x) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID,
                          item->line, item->column, path, "item %d must be %s, got %s", i + 1,
                          requirement(spec, need, sizeof need), got_text(item, got, sizeof got));
        }
        v[i] = x;
    }
    return FB_OK;
}

static int vector_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const double* v = (const double*)((const char*)base + spec->offset);
    size_t n = 0;
    char num[48];
    n += (size_t)snprintf(buf + n, size - n, "[");
    for (int i = 0; i < spec->max_count && n < size; i++) {
        n += (size_t)snprintf(buf + n, size - n, "%s%s", i ? ", " : "",
                              fb_case_format_number(v[i], num, sizeof num));
    }
    if (n < size) {
        snprintf(buf + n, size - n, "]");
    }
    return 1;
}

static fbStatus vector_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                             char* field, size_t field_size) {
    const double* v = (const double*)((const char*)base + spec->offset);
    set_field(field, field_size, spec->name);
    for (int i = 0; i < spec->max_count; i++) {
        if (check_number_in_range(spec, v[i], "", msg, msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* A 6x6 matrix at spec->offset: six numbers (its diagonal) or six rows of six numbers. */
static fbStatus matrix_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                            const fbYamlNode* value, void* base, const char* path) {
    double* m = (double*)((char*)base + spec->offset);
    double tmp[36] = {0};
    char got[80];
    if (value->kind != FB_YAML_SEQUENCE || value->count != 6) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be six numbers (the diagonal) or six rows of six numbers, got %s",
                      value->kind == FB_YAML_SEQUENCE ? "a sequence of another length"
                                                      : got_text(value, got, sizeof got));
    }
    int full = fb_yaml_item(value, 0)->kind == FB_YAML_SEQUENCE;
    for (int i = 0; i < 6; i++) {
        const fbYamlNode* row = fb_yaml_item(value, (size_t)i);
        if (!full) {
            if (fb_yaml_double(row, &tmp[7 * i]) != FB_OK) {
                return report(reader, FB_ERR_PARSE, row->line, row->column, path,
                              "diagonal item %d must be a number, got %s", i + 1,
                              got_text(row, got, sizeof got));
            }
            continue;
        }
        if (row->kind != FB_YAML_SEQUENCE || row->count != 6) {
            return report(reader, FB_ERR_PARSE, row->line, row->column, path,
                          "row %d must be a sequence of six numbers", i + 1);
        }
        for (int j = 0; j < 6; j++) {
            const fbYamlNode* item = fb_yaml_item(row, (size_t)j);
            if (fb_yaml_double(item, &tmp[6 * i + j]) != FB_OK) {
                return report(reader, FB_ERR_PARSE, item->line, item->column, path,
                              "row %d, column %d must be a number, got %s", i + 1, j + 1,
                              got_text(item, got, sizeof got));
            }
        }
    }
    memcpy(m, tmp, sizeof tmp);
    return FB_OK;
}

static int matrix_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const double* m = (const double*)((const char*)base + spec->offset);
    int diagonal = 1;
    for (int i = 0; i < 36; i++) {
        diagonal &= (i % 7 == 0) || m[i] == 0.0;
    }
    size_t n = 0;
    char num[48];
    n += (size_t)snprintf(buf + n, size - n, "[");
    for (int i = 0; i < 6 && n < size; i++) {
        if (diagonal) {
            n += (size_t)snprintf(buf + n, size - n, "%s%s", i ? ", " : "",
                                  fb_case_format_number(m[7 * i], num, sizeof num));
            continue;
        }
        n += (size_t)snprintf(buf + n, size - n, "%s[", i ? ", " : "");
        for (int j = 0; j < 6 && n < size; j++) {
            n += (size_t)snprintf(buf + n, size - n, "%s%s", j ? ", " : "",
                                  fb_case_format_number(m[6 * i + j], num, sizeof num));
        }
        if (n < size) {
            n += (size_t)snprintf(buf + n, size - n, "]");
        }
    }
    if (n < size) {
        snprintf(buf + n, size - n, "]");
    }
    return 1;
}

static fbStatus matrix_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                             char* field, size_t field_size) {
    const double* m = (const double*)((const char*)base + spec->offset);
    set_field(field, field_size, spec->name);
    for (int i = 0; i < 36; i++) {
        if (!isfinite(m[i])) {
            snprintf(msg, msg_size, "every entry must be a finite number");
            return FB_ERR_INVALID;
        }
    }
    for (int i = 0; i < 6; i++) {
        if (m[7 * i] < 0.0) {
            snprintf(msg, msg_size, "diagonal entry %d must be >= 0, got %g", i + 1, m[7 * i]);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* simulation.dofs: the free degrees of freedom as a list of numbers 1..6. */
static fbStatus dofs_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                          const fbYamlNode* value, void* base, const char* path) {
    int* dofs = (int*)((char*)base + spec->offset);
    int flags[6] = {0};
    char got[80];
    if (value->kind != FB_YAML_SEQUENCE || value->count > 6) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be a list of degrees of freedom 1..6 (surge, sway, heave, roll, pitch, "
                      "yaw), got %s",
                      got_text(value, got, sizeof got));
    }
    for (size_t i = 0; i < value->count; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        int d;
        if (fb_yaml_int(item, &d) != FB_OK || d < 1 || d > 6) {
            return report(reader, FB_ERR_INVALID, item->line, item->column, path,
                          "must list degrees of freedom 1..6, got %s",
                          got_text(item, got, sizeof got));
        }
        if (flags[d - 1]) {
            return report(reader, FB_ERR_INVALID, item->line, item->column, path,
                          "degree of freedom %d is listed twice", d);
        }
        flags[d - 1] = 1;
    }
    memcpy(dofs, flags, sizeof flags);
    return FB_OK;
}

static int dofs_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const int* dofs = (const int*)((const char*)base + spec->offset);
    size_t n = (size_t)snprintf(buf, size, "[");
    int first = 1;
    for (int i = 0; i < 6 && n < size; i++) {
        if (dofs[i]) {
            n += (size_t)snprintf(buf + n, size - n, "%s%d", first ? "" : ", ", i + 1);
            first = 0;
        }
    }
    if (n < size) {
        snprintf(buf + n, size - n, "]");
    }
    return 1;
}

static fbStatus dofs_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                           char* field, size_t field_size) {
    const int* dofs = (const int*)((const char*)base + spec->offset);
    set_field(field, field_size, spec->name);
    for (int i = 0; i < 6; i++) {
        if (dofs[i] != 0 && dofs[i] != 1) {
            snprintf(msg, msg_size, "dof flag %d must be 0 or 1", i + 1);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* ---------------------------------------------------------------------------------------------
 * The schema
 * ------------------------------------------------------------------------------------------- */

#define POSITIVE                                                                                   \
    { 0.0, INFINITY, 1, 0 }
#define ANY                                                                                        \
    { -INFINITY, INFINITY, 0, 0 }
#define NON_NEGATIVE                                                                               \
    { 0.0, INFINITY, 0, 0 }
#define UP_TO(hi)                                                                                  \
    { 0.0, (hi), 1, 0 }

static const char* const shape_names[] = {
    [FB_SHAPE_RECTANGLE] = "rectangle", [FB_SHAPE_CIRCTANGLE] = "circtangle"};
static const char* const column_shape_names[] = {
    [FB_COLUMN_CIRCLE] = "circle", [FB_COLUMN_RECTANGLE] = "rectangle"};
static const char* const area_names[] = {[FB_AREA_EXACT] = "exact", [FB_AREA_UNIFORM] = "uniform"};

static const fbKeySpecial nu_special = {nu_read, nu_format, nu_check,
                                        "> 0 and <= 10, table, or table-per-component"};
static const fbKeySpecial nu_period_special = {nu_period_read, nu_period_format, nu_period_check,
                                               "> 0 and <= 100, or auto"};
static const fbKeySpecial nu_heading_special = {nu_heading_read, nu_heading_format,
                                                nu_heading_check, "any value, or auto"};
static const fbKeySpecial vector_special = {vector_read, vector_format, vector_check, ""};
static const fbKeySpecial matrix_special = {matrix_read, matrix_format, matrix_check,
                                            "six numbers (the diagonal) or six rows of six"};
static const fbKeySpecial dofs_special = {dofs_read, dofs_format, dofs_check, "a list of 1..6"};
static const fbKeySpecial bow_special = {bow_read, bow_format, bow_check, "> 0, or auto"};
static const fbKeySpecial strips_special = {strips_read, strips_format, strips_check,
                                            "1 to 100000"};
static const fbKeySpecial grid_special = {grid_read, grid_format, grid_check,
                                          "nx, ny >= 1, nx * ny <= 1000000"};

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
     .range = ANY},
    {.name = "y",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, y),
     .unit = "m",
     .unit_word = "metres",
     .help = "centre along the pontoon",
     .range = ANY},
    {.name = "diameter",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, diameter),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "circle diameter",
     .range = POSITIVE,
     .applies = column_is_circle,
     .applies_text = "a circle column"},
    {.name = "width",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, width),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "rectangle extent along x",
     .range = POSITIVE,
     .applies = column_is_rectangle,
     .applies_text = "a rectangle column"},
    {.name = "length",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbColumn, length),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "rectangle extent along y",
     .range = POSITIVE,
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
     .range = POSITIVE},
    {.name = "beam",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbPontoonDef, beam),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "B, across it (x); at most the length for a circtangle",
     .range = POSITIVE},
    {.name = "draft",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbPontoonDef, draft),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "still-water draft",
     .range = POSITIVE},
    {.name = "freeboard",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbPontoonDef, freeboard),
     .required = 1,
     .unit = "m",
     .unit_word = "metres",
     .help = "s0, still water to deck, eq. 5",
     .range = POSITIVE},
    {.name = "bow_length",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbPontoonDef, bow_length),
     .unit = "m",
     .unit_word = "metres",
     .help =
         "bow region at each end for nu: table, at most length/2; auto = beam/2 (the rounded ends)",
     .range = POSITIVE,
     .special = &bow_special},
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
     .special = &strips_special},
    {.name = "grid",
     .kind = FB_KEY_SPECIAL,
     .help = "[nx, ny] cells across (x) and along (y), instead of strips",
     .special = &grid_special},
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
     .range = {0.0, 5.0, 1, 0}},
    {.name = "nu",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbDeckModelDef, nu),
     .help = "diffraction amplification, eq. 3: a number, table (memo Tables 1-2 at one\n"
             "period and heading), or table-per-component (at each wave component's own)",
     .range = {0.0, 10.0, 1, 0},
     .special = &nu_special},
    {.name = "nu_period",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbDeckModelDef, nu_period),
     .unit = "s",
     .unit_word = "seconds",
     .help = "wave period for nu: table; auto = the sea state's peak period (5.2 s without one)",
     .range = {0.0, 100.0, 1, 0},
     .special = &nu_period_special},
    {.name = "nu_heading",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbDeckModelDef, nu_heading),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "relative heading for nu: table, 0 = waves along y, folded into [0, 90]; auto =\n"
             "the sea state's direction relative to the pontoon's long axis (0 without one)",
     .range = ANY,
     .special = &nu_heading_special},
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
     .range = UP_TO(2000.0)},
    {.name = "gravity",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaterDef, gravity),
     .unit = "m/s^2",
     .unit_word = "m/s^2",
     .help = "g",
     .range = UP_TO(20.0)},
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

static const fbKeySpecial gamma_special = {gamma_read, gamma_format, gamma_check,
                                           ">= 1 and <= 20, or dnv"};
static const fbKeySpecial depth_special = {depth_read, depth_format, depth_check, "> 0, or deep"};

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
         .range = {0.0, 30.0, 0, 0},                                                               \
         .applies = sea_has_height,                                                                \
         .applies_text = "regular, jonswap and pierson-moskowitz"},                                \
        {.name = "tp",                                                                             \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, tp),                                                    \
         .unit = "s",                                                                              \
         .unit_word = "seconds",                                                                   \
         .help = "peak period (regular: the period)",                                              \
         .range = {0.0, 100.0, 1, 0},                                                              \
         .applies = sea_has_height,                                                                \
         .applies_text = "regular, jonswap and pierson-moskowitz"},                                \
        {.name = "gamma",                                                                          \
         .kind = FB_KEY_SPECIAL,                                                                   \
         .offset = offsetof(fbSeaStateDef, gamma),                                                 \
         .help = "JONSWAP peak enhancement, or dnv (DNV's rule from Tp/sqrt(Hs))",                 \
         .range = {1.0, 20.0, 0, 0},                                                               \
         .applies = sea_is_jonswap,                                                                \
         .applies_text = "jonswap",                                                                \
         .special = &gamma_special},                                                               \
        {.name = "sigma_a",                                                                        \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, sigma_a),                                               \
         .help = "JONSWAP width below the peak",                                                   \
         .range = {0.0, 1.0, 1, 1},                                                                \
         .applies = sea_is_jonswap,                                                                \
         .applies_text = "jonswap"},                                                               \
        {.name = "sigma_b",                                                                        \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, sigma_b),                                               \
         .help = "JONSWAP width above the peak",                                                   \
         .range = {0.0, 1.0, 1, 1},                                                                \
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
         .range = ANY,                                                                             \
         .applies = sea_has_direction,                                                             \
         .applies_text = "a sea state (not none or sum)"},                                         \
        {.name = "phase",                                                                          \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbSeaStateDef, phase),                                                 \
         .unit = "deg",                                                                            \
         .unit_word = "degrees",                                                                   \
         .help = "phase at the origin: zeta = H/2 cos(w t - k.x + phase)",                         \
         .range = ANY,                                                                             \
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
        .range = {0.0, 1e6, 1, 0}, .applies = sea_is_spread,                                       \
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
     .range = {1, 721, 0, 0},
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
     .range = POSITIVE,
     .special = &depth_special},
    {.name = "seed",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbWaveDef, seed),
     .help = "of the random phases (xoshiro256**, the same on every machine)",
     .range = {0, 2147483647.0, 0, 0},
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "cutoff",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaveDef, cutoff),
     .help = "fraction of each sea state's m0 kept between the cut-off frequencies",
     .range = {0.9, 1.0, 0, 1},
     .applies = waves_is_random,
     .applies_text = "an irregular sea"},
    {.name = "repeat_period",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbWaveDef, repeat_period),
     .unit = "s",
     .unit_word = "seconds",
     .help = "frequency step 2 pi / T; 0 = automatic, >= duration + ramp",
     .range = {0.0, 1e7, 0, 0},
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
     .range = {0.0, 1e5, 0, 0}},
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
     .range = POSITIVE},
    {.name = "dt",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, dt),
     .unit = "s",
     .unit_word = "seconds",
     .help = "time step",
     .range = POSITIVE},
    {.name = "output_interval",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, output_interval),
     .unit = "s",
     .unit_word = "seconds",
     .help = "a whole multiple of dt",
     .range = POSITIVE},
    {.name = "ramp",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, ramp),
     .unit = "s",
     .unit_word = "seconds",
     .help = "build-up of the waves over [-ramp, 0]",
     .range = {0.0, 1e5, 0, 0}}, /* it becomes waves.ramp of the resolved case: the same range */
    {.name = "rho_inf",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, rho_inf),
     .help = "generalised-alpha spectral radius at infinite frequency",
     .range = {0.0, 1.0, 0, 0}},
    {.name = "dofs",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbSimDef, dofs),
     .help = "the free degrees of freedom; the others stay at their initial value",
     .special = &dofs_special},
    {.name = "tolerance",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, tolerance),
     .help = "Newton tolerance on the acceleration update, relative to 9.81 m/s^2",
     .range = {0.0, 1.0, 1, 1}},
    {.name = "max_iterations",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbSimDef, max_iterations),
     .help = "Newton iterations per step before a step is counted as unconverged",
     .range = {1, 1000, 0, 0}},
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
     .range = ANY,
     .max_count = 2,
     .special = &vector_special},
    {.name = "heading",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, heading),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "direction of the pontoon's long axis (+y) in the global frame, from +x to +y",
     .range = ANY},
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
     .range = ANY,
     .max_count = 6,
     .special = &vector_special},
    {.name = "eta_dot",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbSimDef, eta_dot0),
     .help = "initial velocity [m/s, rad/s]",
     .range = ANY,
     .max_count = 6,
     .special = &vector_special},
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
     .range = {0.0, 10.0, 0, 0}},
    {.name = "direction",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbSimDef, current_direction),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "towards, as for waves",
     .range = ANY},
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
     .range = ANY,
     .max_count = 3,
     .special = &vector_special},
    {.name = "gyration",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, gyration),
     .unit = "m",
     .unit_word = "metres",
     .help = "radii of gyration about x, y, z through the centre of gravity",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 3,
     .special = &vector_special},
    {.name = "load",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, load),
     .help = "constant external load F_ext [N, N, N, N m, N m, N m]",
     .range = ANY,
     .max_count = 6,
     .special = &vector_special},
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
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be a file path (1 to %d characters), got %s", FB_WAMIT_PATH_MAX - 1,
                      got_text(value, got, sizeof got));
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
    set_field(field, field_size, spec->name);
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
     .range = {0.0, 1.0, 1, 1}},
    {.name = "max_order",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbStateSpaceDef, max_order),
     .help = "most poles of a pair's fit",
     .range = {2.0, 30.0, 0, 0}},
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
     .special = &matrix_special},
    {.name = "damping",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, damping),
     .help = "constant potential damping [N s/m, N m s]",
     .special = &matrix_special},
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
     .special = &vector_special},
    {.name = "linear_damping",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, viscous_linear),
     .help = "linear viscous damping per dof [N s/m, N m s] (e.g. the CFD report's B)",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 6,
     .special = &vector_special},
    {.name = "quadratic_damping",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBodyDef, viscous_quadratic),
     .help = "quadratic damping per dof, F = -q |v| v",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 6,
     .special = &vector_special},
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
     .special = &matrix_special},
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
static double bridge_length(const fbBridgeSimDef* b) {
    return b->bridge.length > 0.0 ? b->bridge.length : 125.0 * (b->bridge.pontoon_count + 1);
}

/* One section over the whole girder (`girder:`, no `zones:`): a single zone whose end is 0, set
 * to the length by fb_case_resolve_bridge. */
static int bridge_one_girder(const void* base) {
    const fbBridgeDef* d = &((const fbBridgeSimDef*)base)->bridge;
    return d->zone_count == 1 && d->zone_end[0] == 0.0;
}

static int bridge_girder_applies(const void* base) {
    return bridge_given(base) && bridge_one_girder(base);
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

/* 1 if a 6x6 matrix is symmetric to the relative tolerance of fb_beam_add_spring (1e-9 of its
 * largest entry). */
static int symmetric36(const double m[36]) {
    double big = 0.0;
    for (int i = 0; i < 36; i++) {
        big = fmax(big, fabs(m[i]));
    }
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < i; j++) {
            if (!(fabs(m[6 * i + j] - m[6 * j + i]) <= 1e-9 * big)) {
                return 0;
            }
        }
    }
    return 1;
}

/* Entries given of a per-pontoon array (stations, heights): up to its last non-zero one. */
static int given_count(const double* v) {
    int n = FB_BRIDGE_MAX_PONTOONS;
    while (n > 0 && v[n - 1] == 0.0) {
        n--;
    }
    return n;
}

/* bridge.stations, bridge.heights, bridge.headings: one number per pontoon into the
 * double[FB_BRIDGE_MAX_PONTOONS] at spec->offset of fbBridgeSimDef (the rest zero); the count
 * must be bridge.pontoons (read before: it comes first in the table). */
static fbStatus per_pontoon_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                                 const fbYamlNode* value, void* base, const char* path) {
    const int P = ((const fbBridgeSimDef*)base)->bridge.pontoon_count;
    double tmp[FB_BRIDGE_MAX_PONTOONS] = {0};
    char need[128], got[80];
    if (value->kind != FB_YAML_SEQUENCE) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be a list of numbers, one per pontoon, got %s",
                      got_text(value, got, sizeof got));
    }
    if ((int)value->count != P) {
        return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                      "must list one number per pontoon: %d for bridge.pontoons %d",
                      (int)value->count, P);
    }
    requirement(spec, need, sizeof need);
    for (int i = 0; i < P; i++) {
        const fbYamlNode* item = fb_yaml_item(value, (size_t)i);
        if (fb_yaml_double(item, &tmp[i]) != FB_OK) {
            return report(reader, FB_ERR_PARSE, item->line, item->column, path,
                          "item %d must be %s, got %s", i + 1, need,
                          got_text(item, got, sizeof got));
        }
        if (!in_range(tmp[i], spec->range)) {
            return report(reader, FB_ERR_INVALID, item->line, item->column, path,
                          "item %d must be %s, got %s", i + 1, need, item->text);
        }
    }
    memcpy(field_double(base, spec->offset), tmp, sizeof tmp);
    return FB_OK;
}

/* The same, or one number for every pontoon (bridge.headings). */
static fbStatus per_pontoon_or_all_read(fbCaseReader* reader, const fbKeySpec* spec,
                                        const fbYamlNode* key, const fbYamlNode* value, void* base,
                                        const char* path) {
    if (value->kind != FB_YAML_SCALAR) {
        return per_pontoon_read(reader, spec, key, value, base, path);
    }
    double v;
    fbStatus status =
        read_number_in_range(reader, spec, key, value, path, " (all pontoons), or a list", &v);
    if (status == FB_OK) {
        double* field = field_double(base, spec->offset);
        for (int i = 0; i < FB_BRIDGE_MAX_PONTOONS; i++) {
            field[i] = v;
        }
    }
    return status;
}

/* Writes the first `count` numbers as a flow sequence. */
static void format_numbers(const double* v, int count, char* buf, size_t size) {
    size_t n = (size_t)snprintf(buf, size, "[");
    char num[48];
    for (int i = 0; i < count && n < size; i++) {
        n += (size_t)snprintf(buf + n, size - n, "%s%s", i ? ", " : "",
                              fb_case_format_number(v[i], num, sizeof num));
    }
    if (n < size) {
        snprintf(buf + n, size - n, "]");
    }
}

/* Stations and heights: left out when all zero (the defaults: equal spacing, the profile). */
static int per_pontoon_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const double* v = cfield_double(base, spec->offset);
    if (given_count(v) == 0) {
        return 0;
    }
    format_numbers(v, ((const fbBridgeSimDef*)base)->bridge.pontoon_count, buf, size);
    return 1;
}

/* Headings: one number when they are all the same. */
static int per_pontoon_or_all_format(const fbKeySpec* spec, const void* base, char* buf,
                                     size_t size) {
    const double* v = cfield_double(base, spec->offset);
    const int P = ((const fbBridgeSimDef*)base)->bridge.pontoon_count;
    int same = 1;
    for (int i = 1; i < P; i++) {
        same = same && v[i] == v[0];
    }
    if (same) {
        fb_case_format_number(v[0], buf, size);
    } else {
        format_numbers(v, P, buf, size);
    }
    return 1;
}

/* A per-pontoon array given for another number of pontoons. */
static fbStatus per_pontoon_count_check(const fbKeySpec* spec, const double* v, int P, char* msg,
                                        size_t msg_size, char* field, size_t field_size) {
    int n = given_count(v);
    set_field(field, field_size, spec->name);
    if (n != 0 && n != P) {
        snprintf(msg, msg_size, "must list one number per pontoon: %d for bridge.pontoons %d", n,
                 P);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

/* bridge.stations: increasing, strictly inside (0, length). */
static fbStatus stations_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                               char* field, size_t field_size) {
    const fbBridgeSimDef* b = base;
    const double* v = cfield_double(base, spec->offset);
    const int P = b->bridge.pontoon_count;
    const double L = bridge_length(b);
    char a[48], c[48], l[48];
    if (per_pontoon_count_check(spec, v, P, msg, msg_size, field, field_size) != FB_OK) {
        return FB_ERR_INVALID;
    }
    for (int i = 0; given_count(v) > 0 && i < P; i++) {
        double prev = i == 0 ? 0.0 : v[i - 1];
        if (!(v[i] > prev) || !(v[i] < L)) {
            snprintf(field, field_size, "%s[%d]", spec->name, i);
            snprintf(msg, msg_size,
                     "must increase strictly inside (0, %s m), the girder's length: got %s after "
                     "%s",
                     plain_number(L, l, sizeof l), plain_number(v[i], a, sizeof a),
                     plain_number(prev, c, sizeof c));
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* bridge.heights: above the column foot (the pontoon deck plus half the girder's depth). */
static fbStatus heights_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                              char* field, size_t field_size) {
    const fbBridgeDef* d = &((const fbBridgeSimDef*)base)->bridge;
    const double* v = cfield_double(base, spec->offset);
    const double low = d->deck_height + 0.5 * d->girder_depth;
    char a[48], l[48];
    if (per_pontoon_count_check(spec, v, d->pontoon_count, msg, msg_size, field, field_size) !=
        FB_OK) {
        return FB_ERR_INVALID;
    }
    for (int i = 0; given_count(v) > 0 && i < d->pontoon_count; i++) {
        if (!(v[i] > low) || !isfinite(v[i])) {
            snprintf(field, field_size, "%s[%d]", spec->name, i);
            snprintf(msg, msg_size,
                     "must be above the column's foot: more than the pontoon deck plus half the "
                     "girder's depth, %s m, got %s",
                     plain_number(low, l, sizeof l), plain_number(v[i], a, sizeof a));
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* bridge.headings: finite. */
static fbStatus headings_check(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                               char* field, size_t field_size) {
    const double* v = cfield_double(base, spec->offset);
    const int P = ((const fbBridgeSimDef*)base)->bridge.pontoon_count;
    for (int i = 0; i < P; i++) {
        if (check_number_in_range(spec, v[i], "", msg, msg_size) != FB_OK) {
            snprintf(field, field_size, "%s[%d]", spec->name, i);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* bridge.moorings[i].pontoon: a pontoon by its number 1, 2, ... (as the channels p01, p02),
 * stored as its index from 0. */
static fbStatus pontoon_number_read(fbCaseReader* reader, const fbKeySpec* spec,
                                    const fbYamlNode* key, const fbYamlNode* value, void* base,
                                    const char* path) {
    char got[80];
    int n;
    if (fb_yaml_int(value, &n) != FB_OK || n < 1) {
        return report(reader, fb_yaml_int(value, &n) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID,
                      key->line, key->column, path,
                      "must be a pontoon number (1 for p01, 2 for p02, ...), got %s",
                      got_text(value, got, sizeof got));
    }
    *field_int(base, spec->offset) = n - 1;
    return FB_OK;
}

static int pontoon_number_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    snprintf(buf, size, "%d", *cfield_int(base, spec->offset) + 1);
    return 1;
}

static fbStatus pontoon_number_check(const fbKeySpec* spec, const void* base, char* msg,
                                     size_t msg_size, char* field, size_t field_size) {
    int v = *cfield_int(base, spec->offset);
    set_field(field, field_size, spec->name);
    if (v < 0) {
        snprintf(msg, msg_size, "must be a pontoon number of at least 1, got %d", v + 1);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

static const fbKeySpecial stations_special = {per_pontoon_read, per_pontoon_format, stations_check,
                                              "one per pontoon, increasing inside (0, length)"};
static const fbKeySpecial heights_special = {per_pontoon_read, per_pontoon_format, heights_check,
                                             "one per pontoon"};
static const fbKeySpecial headings_special = {per_pontoon_or_all_read, per_pontoon_or_all_format,
                                              headings_check, "one number, or one per pontoon"};
static const fbKeySpecial pontoon_number_special = {pontoon_number_read, pontoon_number_format,
                                                    pontoon_number_check, "1 to bridge.pontoons"};

/* The keys of a beam section (fbBeamSection), for the girder, its zones and the columns. */
#define SECTION_KEYS                                                                               \
    {.name = "EA",                                                                                 \
     .kind = FB_KEY_NUMBER,                                                                        \
     .offset = offsetof(fbBeamSection, EA),                                                        \
     .unit = "N",                                                                                  \
     .unit_word = "N",                                                                             \
     .help = "axial stiffness",                                                                    \
     .range = POSITIVE},                                                                           \
        {.name = "EIy",                                                                            \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, EIy),                                                   \
         .unit = "N m^2",                                                                          \
         .unit_word = "N m^2",                                                                     \
         .help = "bending stiffness about y' (the girder's vertical bending)",                     \
         .range = POSITIVE},                                                                       \
        {.name = "EIz",                                                                            \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, EIz),                                                   \
         .unit = "N m^2",                                                                          \
         .unit_word = "N m^2",                                                                     \
         .help = "bending stiffness about z' (the girder's horizontal bending)",                   \
         .range = POSITIVE},                                                                       \
        {.name = "GJ",                                                                             \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, GJ),                                                    \
         .unit = "N m^2",                                                                          \
         .unit_word = "N m^2",                                                                     \
         .help = "torsional stiffness",                                                            \
         .range = POSITIVE},                                                                       \
        {.name = "mass",                                                                           \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, mass),                                                  \
         .unit = "kg/m",                                                                           \
         .unit_word = "kg/m",                                                                      \
         .help = "mass per metre",                                                                 \
         .range = NON_NEGATIVE},                                                                   \
        {.name = "polar",                                                                          \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, polar),                                                 \
         .unit = "kg m^2/m",                                                                       \
         .unit_word = "kg m^2/m",                                                                  \
         .help = "rotational mass per metre",                                                      \
         .range = NON_NEGATIVE},                                                                   \
        {.name = "GAy",                                                                            \
         .kind = FB_KEY_NUMBER,                                                                    \
         .offset = offsetof(fbBeamSection, GAy),                                                   \
         .unit = "N",                                                                              \
         .unit_word = "N",                                                                         \
         .help = "shear stiffness along y' (with EIz); 0 = none",                                  \
         .range = NON_NEGATIVE},                                                                   \
    {                                                                                              \
        .name = "GAz", .kind = FB_KEY_NUMBER, .offset = offsetof(fbBeamSection, GAz), .unit = "N", \
        .unit_word = "N", .help = "shear stiffness along z' (with EIy); 0 = none",                 \
        .range = NON_NEGATIVE                                                                      \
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
     .range = POSITIVE},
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
     .special = &pontoon_number_special},
    {.name = "stiffness",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeMooring, stiffness),
     .required = 1,
     .help = "[N/m, N m/rad] in the pontoon's body frame: six numbers or six rows of six",
     .special = &matrix_special},
};
static const fbKeyTable mooring_table = {NULL, mooring_keys, 2, NULL, NULL};

/* bridge.deck_models[i].pontoons: `all`, or a list of pontoon numbers 1, 2, ... (as the channels
 * p01, p02), stored as indices from 0; a number listed twice is refused here, one out of range
 * or named by two entries by the bridge's rules (fb_bridge_deck_models_check). */
static fbStatus deck_pontoons_read(fbCaseReader* reader, const fbKeySpec* spec,
                                   const fbYamlNode* key, const fbYamlNode* value, void* base,
                                   const char* path) {
    fbBridgeDeckModel* e = base;
    const char* word = fb_yaml_string(value);
    char got[80];
    (void)spec;
    if (word != NULL && strcmp(word, "all") == 0) {
        e->all = 1;
        e->pontoon_count = 0;
        return FB_OK;
    }
    if (value->kind != FB_YAML_SEQUENCE || value->count < 1 ||
        value->count > FB_BRIDGE_MAX_PONTOONS) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be all or a list of 1 to %d pontoon numbers (1 for p01), got %s",
                      FB_BRIDGE_MAX_PONTOONS, got_text(value, got, sizeof got));
    }
    int list[FB_BRIDGE_MAX_PONTOONS];
    for (size_t i = 0; i < value->count; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        int n;
        if (fb_yaml_int(item, &n) != FB_OK || n < 1) {
            return report(reader, fb_yaml_int(item, &n) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID,
                          item->line, item->column, path,
                          "item %zu must be a pontoon number (1 for p01, 2 for p02, ...), got %s",
                          i + 1, got_text(item, got, sizeof got));
        }
        for (size_t k = 0; k < i; k++) {
            if (list[k] == n - 1) {
                return report(reader, FB_ERR_INVALID, item->line, item->column, path,
                              "pontoon %d is listed twice (items %zu and %zu)", n, k + 1, i + 1);
            }
        }
        list[i] = n - 1;
    }
    e->all = 0;
    e->pontoon_count = (int)value->count;
    memcpy(e->pontoons, list, value->count * sizeof list[0]);
    return FB_OK;
}

static int deck_pontoons_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbBridgeDeckModel* e = base;
    (void)spec;
    if (e->all) {
        snprintf(buf, size, "all");
        return 1;
    }
    size_t n = (size_t)snprintf(buf, size, "[");
    for (int i = 0; i < e->pontoon_count && n < size; i++) {
        n += (size_t)snprintf(buf + n, size - n, "%s%d", i ? ", " : "", e->pontoons[i] + 1);
    }
    if (n < size) {
        snprintf(buf + n, size - n, "]");
    }
    return 1;
}

static fbStatus deck_pontoons_check(const fbKeySpec* spec, const void* base, char* msg,
                                    size_t msg_size, char* field, size_t field_size) {
    const fbBridgeDeckModel* e = base;
    set_field(field, field_size, spec->name);
    if (!e->all && (e->pontoon_count < 1 || e->pontoon_count > FB_BRIDGE_MAX_PONTOONS)) {
        snprintf(msg, msg_size, "must be all or a list of 1 to %d pontoon numbers, got %d numbers",
                 FB_BRIDGE_MAX_PONTOONS, e->pontoon_count);
        return FB_ERR_INVALID;
    }
    for (int i = 0; !e->all && i < e->pontoon_count; i++) {
        if (e->pontoons[i] < 0) {
            snprintf(msg, msg_size, "item %d must be a pontoon number of at least 1, got %d", i + 1,
                     e->pontoons[i] + 1);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

static const fbKeySpecial deck_pontoons_special = {
    deck_pontoons_read, deck_pontoons_format, deck_pontoons_check,
    "all, or a list of pontoon numbers from 1 to bridge.pontoons"};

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
     .special = &deck_pontoons_special},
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

/* bridge: the rules across its keys. */
static fbStatus bridge_cross(const void* base, char* msg, size_t msg_size, char* field,
                             size_t field_size) {
    const fbBridgeSimDef* b = base;
    const fbBridgeDef* d = &b->bridge;
    const double L = bridge_length(b);
    char a[48], c[48];
    if (d->pontoon_count <= 0) {
        return FB_OK;
    }

    /* Spring ends: symmetric stiffness. */
    for (int k = 0; k < 2; k++) {
        if (d->ends[k] == FB_BRIDGE_END_SPRING && !symmetric36(d->end_springs[k])) {
            set_field(field, field_size, k == 0 ? "start_spring" : "end_spring");
            snprintf(msg, msg_size, "must be a symmetric 6x6 matrix");
            return FB_ERR_INVALID;
        }
    }

    /* Zones: increasing ends, the last at or beyond the girder's end. */
    if (!bridge_one_girder(base)) {
        if (d->zone_count < 1) {
            set_field(field, field_size, "zones");
            snprintf(msg, msg_size, "must list 1 to %d zones, got none", FB_BRIDGE_MAX_ZONES);
            return FB_ERR_INVALID;
        }
        for (int z = 0; z < d->zone_count; z++) {
            double prev = z == 0 ? 0.0 : d->zone_end[z - 1];
            if (!(d->zone_end[z] > prev)) {
                snprintf(field, field_size, "zones[%d].end", z);
                snprintf(msg, msg_size, "must increase along the girder: got %s m after %s m",
                         plain_number(d->zone_end[z], a, sizeof a),
                         plain_number(prev, c, sizeof c));
                return FB_ERR_INVALID;
            }
        }
        double last = d->zone_end[d->zone_count - 1];
        if (last < L) {
            snprintf(field, field_size, "zones[%d].end", d->zone_count - 1);
            snprintf(msg, msg_size,
                     "the zones must cover the girder: the last ends at %s m, before the girder's "
                     "end at %s m",
                     plain_number(last, a, sizeof a), plain_number(L, c, sizeof c));
            return FB_ERR_INVALID;
        }
    }

    /* Moorings: at pontoons of the bridge, symmetric. */
    for (int i = 0; i < b->mooring_count; i++) {
        const fbBridgeMooring* m = &b->moorings[i];
        if (m->pontoon >= d->pontoon_count) {
            snprintf(field, field_size, "moorings[%d].pontoon", i);
            snprintf(msg, msg_size,
                     "must be a pontoon number from 1 to %d (bridge.pontoons), got %d",
                     d->pontoon_count, m->pontoon + 1);
            return FB_ERR_INVALID;
        }
        if (!symmetric36(m->stiffness)) {
            snprintf(field, field_size, "moorings[%d].stiffness", i);
            snprintf(msg, msg_size, "must be a symmetric 6x6 matrix");
            return FB_ERR_INVALID;
        }
    }

    /* Deck models: pontoons of the bridge, each named once. */
    return fb_bridge_deck_models_check(b, field, field_size, msg, msg_size);
}

#define BRIDGE_KEY .applies = bridge_given, .applies_text = "bridge.pontoons > 0"
/* bridge.force_stations: `pontoons` (none listed: a station at each pontoon) or a list of arc
 * lengths [m] from the girder's start, each >= 0 (beyond the girder: refused when the run is
 * prepared, where the length is known). */
static fbStatus force_stations_read(fbCaseReader* reader, const fbKeySpec* spec,
                                    const fbYamlNode* key, const fbYamlNode* value, void* base,
                                    const char* path) {
    fbBridgeSimDef* b = base;
    const char* word = fb_yaml_string(value);
    char got[80];
    (void)spec;
    if (word != NULL && strcmp(word, "pontoons") == 0) {
        b->force_station_count = 0;
        return FB_OK;
    }
    if (value->kind != FB_YAML_SEQUENCE || value->count < 1 ||
        value->count > FB_BRIDGE_MAX_STATIONS) {
        return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                      "must be pontoons or a list of 1 to %d arc lengths [m], got %s",
                      FB_BRIDGE_MAX_STATIONS, got_text(value, got, sizeof got));
    }
    double s[FB_BRIDGE_MAX_STATIONS];
    for (size_t i = 0; i < value->count; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        if (fb_yaml_double(item, &s[i]) != FB_OK || !isfinite(s[i]) || s[i] < 0.0) {
            return report(
                reader, fb_yaml_double(item, &s[i]) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID,
                item->line, item->column, path, "item %zu must be an arc length >= 0 [m], got %s",
                i + 1, got_text(item, got, sizeof got));
        }
    }
    b->force_station_count = (int)value->count;
    memcpy(b->force_stations, s, value->count * sizeof s[0]);
    return FB_OK;
}

static int force_stations_format(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const fbBridgeSimDef* b = base;
    char num[48];
    (void)spec;
    if (b->force_station_count == 0) {
        snprintf(buf, size, "pontoons");
        return 1;
    }
    size_t n = (size_t)snprintf(buf, size, "[");
    for (int i = 0; i < b->force_station_count && n < size; i++) {
        n += (size_t)snprintf(buf + n, size - n, "%s%s", i ? ", " : "",
                              fb_case_format_number(b->force_stations[i], num, sizeof num));
    }
    if (n < size) {
        snprintf(buf + n, size - n, "]");
    }
    return 1;
}

static fbStatus force_stations_check(const fbKeySpec* spec, const void* base, char* msg,
                                     size_t msg_size, char* field, size_t field_size) {
    const fbBridgeSimDef* b = base;
    set_field(field, field_size, spec->name);
    if (b->force_station_count < 0 || b->force_station_count > FB_BRIDGE_MAX_STATIONS) {
        snprintf(msg, msg_size, "at most %d stations, got %d", FB_BRIDGE_MAX_STATIONS,
                 b->force_station_count);
        return FB_ERR_INVALID;
    }
    for (int i = 0; i < b->force_station_count; i++) {
        if (!isfinite(b->force_stations[i]) || b->force_stations[i] < 0.0) {
            snprintf(msg, msg_size, "item %d must be an arc length >= 0 [m], got %g", i + 1,
                     b->force_stations[i]);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

static const fbKeySpecial force_stations_special = {force_stations_read, force_stations_format,
                                                    force_stations_check,
                                                    "pontoons, or a list of arc lengths >= 0"};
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
     .range = ANY,
     BRIDGE_KEY},
    {.name = "direction",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBridgeSimDef, bridge.direction),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "direction of the girder at its start, from +x towards +y",
     .range = ANY,
     BRIDGE_KEY},
    {.name = "stations",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.stations),
     .unit = "m",
     .unit_word = "metres",
     .help = "arc length of each pontoon from the start; absent = equally spaced",
     .range = POSITIVE,
     .special = &stations_special,
     BRIDGE_KEY},
    {.name = "headings",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.heading_offset),
     .unit = "deg",
     .unit_word = "degrees",
     .help = "each pontoon's long axis from the girder's horizontal normal (0: across it)",
     .range = ANY,
     .special = &headings_special,
     BRIDGE_KEY},
    {.name = "heights",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.heights),
     .unit = "m",
     .unit_word = "metres",
     .help = "height of the girder's axis above still water at each pontoon; absent = the\n"
             "default profile, 14 + 22 (1 - s / 1500 m) for s < 1500 m, else 14",
     .range = POSITIVE,
     .special = &heights_special,
     BRIDGE_KEY},
    {.name = "end_heights",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, bridge.end_heights),
     .unit = "m",
     .unit_word = "metres",
     .help = "height of the girder's axis at the abutments, [start, end]",
     .range = ANY,
     .max_count = 2,
     .special = &vector_special,
     BRIDGE_KEY},
    {.name = "elements_per_span",
     .kind = FB_KEY_INT,
     .offset = offsetof(fbBridgeSimDef, bridge.elements_per_span),
     .help = "girder elements between pontoons",
     .range = {4, 1000, 0, 0},
     BRIDGE_KEY},
    {.name = "girder_depth",
     .kind = FB_KEY_NUMBER,
     .offset = offsetof(fbBridgeSimDef, bridge.girder_depth),
     .unit = "m",
     .unit_word = "metres",
     .help = "depth of the box girder",
     .range = POSITIVE,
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
     .special = &matrix_special,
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
     .special = &matrix_special,
     .applies = bridge_end_is_spring,
     .applies_text = "bridge.end: spring"},
    {.name = "rayleigh",
     .kind = FB_KEY_SPECIAL,
     .offset = offsetof(fbBridgeSimDef, rayleigh),
     .help = "structural damping C = a M + b K of girder and columns, [a 1/s, b s]",
     .range = {0.0, INFINITY, 0, 0},
     .max_count = 2,
     .special = &vector_special,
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
     .omit = bridge_one_girder,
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
     .range = {1, 100, 0, 0},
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
     .special = &force_stations_special,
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
    bridge_keys, (int)(sizeof bridge_keys / sizeof bridge_keys[0]), bridge_exclusive, bridge_cross};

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

/* ---------------------------------------------------------------------------------------------
 * Checking a definition: the same rules for fb_case_validate and for a loaded file
 * ------------------------------------------------------------------------------------------- */

/* Checks a text field: zero-terminated in its array, not empty, no control characters. */
static fbStatus check_text(const char* text, const fbKeySpec* spec, char* msg, size_t msg_size) {
    size_t size = spec->text_size, n = 0;
    while (n < size && text[n] != '\0') {
        n++;
    }
    if (n == size) {
        snprintf(msg, msg_size, "must be a text of 1 to %zu characters, got a longer one",
                 size - 1);
        return FB_ERR_INVALID;
    }
    if (n == 0) {
        snprintf(msg, msg_size, "must be a text of 1 to %zu characters, got an empty one",
                 size - 1);
        return FB_ERR_INVALID;
    }
    for (size_t i = 0; i < n; i++) {
        if ((unsigned char)text[i] < 0x20 || text[i] == 0x7f) {
            snprintf(msg, msg_size, "must be one line of printable text");
            return FB_ERR_INVALID;
        }
    }
    /* A name that becomes a folder stays one folder, inside the one it is put in. */
    if (spec->file_name &&
        (strchr(text, '/') || strcmp(text, ".") == 0 || strcmp(text, "..") == 0)) {
        snprintf(msg, msg_size,
                 "must be a plain file name (it names the output folder): no '/', not '.' or "
                 "'..', got '%.60s'",
                 text);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

/* Checks every key of a table on the struct at `base`. On failure writes the sentence into msg
 * and the full key path ("pontoon.columns[1]") into `where`. */
static fbStatus check_table(const fbKeyTable* table, const void* base, const char* path, char* msg,
                            size_t msg_size, char* where, size_t where_size) {
    char need[128], got[48], sub[PATH_MAX_LEN], field[64];

    for (int k = 0; k < table->key_count; k++) {
        const fbKeySpec* spec = &table->keys[k];
        fbStatus status = FB_OK;
        join_path(where, where_size, path, spec->name);
        if ((spec->applies != NULL && !spec->applies(base)) ||
            (spec->omit != NULL && spec->omit(base))) {
            continue;
        }
        switch (spec->kind) {
            case FB_KEY_NUMBER: {
                double v = *cfield_double(base, spec->offset);
                if (!in_range(v, spec->range)) {
                    snprintf(msg, msg_size, "must be %s, got %s",
                             requirement(spec, need, sizeof need),
                             fb_case_format_number(v, got, sizeof got));
                    status = FB_ERR_INVALID;
                }
                break;
            }
            case FB_KEY_INT: {
                int v = *cfield_int(base, spec->offset);
                if (!in_range(v, spec->range)) {
                    snprintf(msg, msg_size, "must be %s, got %d",
                             requirement(spec, need, sizeof need), v);
                    status = FB_ERR_INVALID;
                }
                break;
            }
            case FB_KEY_CHOICE: {
                int v = *cfield_int(base, spec->offset);
                if (v < 0 || v >= spec->choice_count) {
                    snprintf(msg, msg_size, "must be %s, got the value %d",
                             requirement(spec, need, sizeof need), v);
                    status = FB_ERR_INVALID;
                }
                break;
            }
            case FB_KEY_TEXT:
                status = check_text((const char*)base + spec->offset, spec, msg, msg_size);
                break;
            case FB_KEY_TABLE:
                join_path(sub, sizeof sub, path, spec->name);
                status = check_table(spec->table, (const char*)base + spec->offset, sub, msg,
                                     msg_size, where, where_size);
                break;
            case FB_KEY_LIST: {
                /* The count, then each item. */
                int count = *cfield_int(base, spec->count_offset);
                if (count < 0 || count > spec->max_count) {
                    snprintf(msg, msg_size, "must have 0 to %d items, got %d", spec->max_count,
                             count);
                    status = FB_ERR_INVALID;
                }
                for (int i = 0; status == FB_OK && i < count; i++) {
                    fbCaseItem staging;
                    const void* item = (const char*)base + spec->offset + (size_t)i * spec->stride;
                    if (spec->item_get != NULL) {
                        spec->item_get(base, i, staging.bytes);
                        item = staging.bytes;
                    }
                    index_path(sub, sizeof sub, path, spec->name, (size_t)i);
                    status = check_table(spec->table, item, sub, msg, msg_size, where, where_size);
                }
                break;
            }
            case FB_KEY_SPECIAL:
                field[0] = '\0';
                status = spec->special->check(spec, base, msg, msg_size, field, sizeof field);
                if (status != FB_OK && field[0] != '\0') {
                    join_path(where, where_size, path, field);
                }
                break;
        }
        if (status != FB_OK) {
            return status;
        }
    }

    /* Rules across the keys of the table. */
    if (table->cross != NULL) {
        field[0] = '\0';
        fbStatus status = table->cross(base, msg, msg_size, field, sizeof field);
        if (status != FB_OK) {
            if (field[0] != '\0') {
                join_path(where, where_size, path, field);
            } else {
                snprintf(where, where_size, "%s", path);
            }
            return status;
        }
    }
    return FB_OK;
}

fbStatus fb_case_validate(const fbCaseDef* def, char* msg, size_t msg_size) {
    char sentence[256], where[PATH_MAX_LEN];
    assert(def != NULL);
    sentence[0] = '\0';
    fbStatus status =
        check_table(&case_table, def, "", sentence, sizeof sentence, where, sizeof where);
    if (status != FB_OK && msg != NULL && msg_size > 0) {
        snprintf(msg, msg_size, "%s: %s", where, sentence);
    }
    return status;
}

/* ---------------------------------------------------------------------------------------------
 * Reading a document with the tables
 * ------------------------------------------------------------------------------------------- */

/* The node a key path ("pontoon.columns[1].x") points at in the document: the line and column
 * of its key (or sequence item), or of the deepest part of the path that is in the file. */
static void mark_of_path(const fbYamlNode* root, const char* path, int* line, int* column) {
    const fbYamlNode* node = root;
    *line = root != NULL ? root->line : 1;
    *column = root != NULL ? root->column : 1;

    while (node != NULL && *path != '\0') {
        if (*path == '.') {
            path++;
        } else if (*path == '[') {
            /* A sequence item. */
            char* end = NULL;
            long i = strtol(path + 1, &end, 10);
            if (end == NULL || *end != ']' || node->kind != FB_YAML_SEQUENCE || i < 0 ||
                (size_t)i >= node->count) {
                return;
            }
            node = fb_yaml_item(node, (size_t)i);
            *line = node->line;
            *column = node->column;
            path = end + 1;
        } else {
            /* A key of a mapping. */
            char name[64];
            size_t n = strcspn(path, ".[");
            const fbYamlNode* key = NULL;
            snprintf(name, sizeof name, "%.*s", (int)(n < sizeof name ? n : sizeof name - 1), path);
            node = fb_yaml_find(node, name, &key);
            if (node == NULL) {
                return;
            }
            *line = key->line;
            *column = key->column;
            path += n;
        }
    }
}

static fbStatus read_table(fbCaseReader* reader, const fbKeyTable* table, const fbYamlNode* at,
                           const fbYamlNode* mapping, void* base, const char* path);

/* Reads one given key's value into the struct at `base`. */
static fbStatus read_value(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                           const fbYamlNode* value, void* base, const char* path) {
    char need[128], got[80];
    requirement(spec, need, sizeof need);

    switch (spec->kind) {
        case FB_KEY_NUMBER: {
            double v;
            if (fb_yaml_double(value, &v) != FB_OK) {
                return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be %s, got %s", need, got_text(value, got, sizeof got));
            }
            if (!in_range(v, spec->range)) {
                return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                              "must be %s, got %s", need, value->text);
            }
            *field_double(base, spec->offset) = v;
            return FB_OK;
        }
        case FB_KEY_INT: {
            int v;
            if (fb_yaml_int(value, &v) != FB_OK) {
                return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be %s, got %s", need, got_text(value, got, sizeof got));
            }
            if (!in_range(v, spec->range)) {
                return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                              "must be %s, got %s", need, value->text);
            }
            *field_int(base, spec->offset) = v;
            return FB_OK;
        }
        case FB_KEY_CHOICE: {
            /* One of the names; a near miss gets a suggestion. */
            const char* word = fb_yaml_string(value);
            if (word == NULL || fb_yaml_is_null(value)) {
                return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be %s, got %s", need, fb_yaml_describe(value, got, sizeof got));
            }
            for (int i = 0; i < spec->choice_count; i++) {
                if (strcmp(word, spec->choices[i]) == 0) {
                    *field_int(base, spec->offset) = i;
                    return FB_OK;
                }
            }
            const char* near = fb_text_suggest(word, spec->choices, spec->choice_count);
            return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                          "must be %s, got '%.40s'%s%s%s", need, word,
                          near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "");
        }
        case FB_KEY_TEXT: {
            /* Any scalar; the same rules as fb_case_validate. */
            const char* text = fb_yaml_string(value);
            char sentence[256];
            if (value->kind != FB_YAML_SCALAR || fb_yaml_is_null(value)) {
                return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be %s, got %s", need, fb_yaml_describe(value, got, sizeof got));
            }
            if (text == NULL) {
                return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                              "must not contain zero bytes");
            }
            if (strlen(text) >= spec->text_size) {
                return report(reader, FB_ERR_INVALID, key->line, key->column, path,
                              "must be %s, got %zu characters", need, strlen(text));
            }
            if (check_text(text, spec, sentence, sizeof sentence) != FB_OK) {
                return report(reader, FB_ERR_INVALID, key->line, key->column, path, "%s", sentence);
            }
            memcpy((char*)base + spec->offset, text, strlen(text) + 1);
            return FB_OK;
        }
        case FB_KEY_TABLE:
            return read_table(reader, spec->table, key, value, (char*)base + spec->offset, path);
        case FB_KEY_LIST: {
            /* A sequence of mappings (an empty value is no items); it replaces the list. */
            char sub[PATH_MAX_LEN];
            size_t count = fb_yaml_is_null(value) ? 0 : value->count;
            if (!fb_yaml_is_null(value) && value->kind != FB_YAML_SEQUENCE) {
                return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be %s, got %s", need, fb_yaml_describe(value, got, sizeof got));
            }
            if (count > (size_t)spec->max_count) {
                const fbYamlNode* extra = fb_yaml_item(value, (size_t)spec->max_count);
                return report(reader, FB_ERR_INVALID, extra->line, extra->column, path,
                              "at most %d items, got %zu", spec->max_count, count);
            }
            /* Items are read in place, or into a private item copied back by item_put. */
            char* items = spec->item_put == NULL ? (char*)base + spec->offset : NULL;
            fbCaseItem staging;
            assert(items != NULL || spec->stride <= sizeof staging);
            if (items != NULL) {
                memset(items, 0, (size_t)spec->max_count * spec->stride);
            }
            *field_int(base, spec->count_offset) = (int)count;
            for (size_t i = 0; i < count; i++) {
                const fbYamlNode* node = fb_yaml_item(value, i);
                void* item =
                    items != NULL ? (void*)(items + i * spec->stride) : (void*)staging.bytes;
                if (items == NULL) {
                    memset(item, 0, spec->stride);
                }
                if (spec->item_init != NULL) {
                    spec->item_init(item);
                }
                index_path(sub, sizeof sub, path, "", i);
                fbStatus status = read_table(reader, spec->table, node, node, item, sub);
                if (status != FB_OK) {
                    return status;
                }
                if (items == NULL) {
                    spec->item_put(base, (int)i, item);
                }
            }
            return FB_OK;
        }
        case FB_KEY_SPECIAL:
            return spec->special->read(reader, spec, key, value, base, path);
    }
    return FB_ERR_PARSE;
}

/* Reads a mapping with a table into the struct at `base`. `at` is the node whose mark stands
 * for the mapping in messages (its key, or the sequence item); `path` its key path. An empty
 * value counts as an empty mapping. */
static fbStatus read_table(fbCaseReader* reader, const fbKeyTable* table, const fbYamlNode* at,
                           const fbYamlNode* mapping, void* base, const char* path) {
    const fbYamlNode* given_key[MAX_TABLE_KEYS] = {0};
    const fbYamlNode* given_value[MAX_TABLE_KEYS] = {0};
    size_t given_pair[MAX_TABLE_KEYS] = {0};
    const char* names[MAX_TABLE_KEYS];
    char sub[PATH_MAX_LEN], got[80];
    assert(table->key_count <= MAX_TABLE_KEYS);

    for (int k = 0; k < table->key_count; k++) {
        names[k] = table->keys[k].name;
    }

    /* A mapping, or nothing. */
    if (fb_yaml_is_null(mapping)) {
        mapping = NULL;
    } else if (mapping->kind != FB_YAML_MAPPING) {
        return report(reader, FB_ERR_PARSE, at->line, at->column, path,
                      "must be a mapping of keys (%s: ..., and so on), got %s", names[0],
                      got_text(mapping, got, sizeof got));
    }

    /* Which keys are given: every key known, none twice. */
    size_t pairs = mapping != NULL ? mapping->count : 0;
    for (size_t i = 0; i < pairs; i++) {
        const fbYamlNode* key = fb_yaml_key(mapping, i);
        const char* word = fb_yaml_string(key);
        if (word == NULL || key->kind != FB_YAML_SCALAR) {
            return report(reader, FB_ERR_PARSE, key->line, key->column, path,
                          "keys must be plain words, got %s",
                          fb_yaml_describe(key, got, sizeof got));
        }
        int k = 0;
        while (k < table->key_count && strcmp(word, names[k]) != 0) {
            k++;
        }
        if (k == table->key_count) {
            /* Unknown: suggest the nearest valid key, or list them. */
            const char* near = fb_text_suggest(word, names, table->key_count);
            char list[256] = "";
            size_t n = 0;
            for (int j = 0; j < table->key_count && n < sizeof list; j++) {
                int w = snprintf(list + n, sizeof list - n, "%s%s", j ? ", " : "", names[j]);
                n += w > 0 ? (size_t)w : 0;
            }
            snprintf(sub, sizeof sub, "%s%s%.64s", path, path[0] ? "." : "", word);
            if (near != NULL) {
                return report(reader, FB_ERR_PARSE, key->line, key->column, sub,
                              "unknown key; did you mean '%s'?", near);
            }
            return report(reader, FB_ERR_PARSE, key->line, key->column, sub,
                          "unknown key; the keys here are %s", list);
        }
        if (given_key[k] != NULL) {
            join_path(sub, sizeof sub, path, names[k]);
            return report(reader, FB_ERR_PARSE, key->line, key->column, sub,
                          "duplicate key (first given at line %d)", given_key[k]->line);
        }
        given_key[k] = key;
        given_value[k] = fb_yaml_value(mapping, i);
        given_pair[k] = i;
    }

    /* At most one key of an exclusive group (deck: strips or grid). */
    if (table->exclusive != NULL) {
        int first = -1, second = -1;
        for (int e = 0; table->exclusive[e] != NULL; e++) {
            for (int k = 0; k < table->key_count; k++) {
                if (given_key[k] == NULL || strcmp(names[k], table->exclusive[e]) != 0) {
                    continue;
                }
                if (first < 0 || given_pair[k] < given_pair[first]) {
                    second = first;
                    first = k;
                } else if (second < 0 || given_pair[k] < given_pair[second]) {
                    second = k;
                }
            }
        }
        if (second >= 0) {
            join_path(sub, sizeof sub, path, names[second]);
            return report(reader, FB_ERR_PARSE, given_key[second]->line, given_key[second]->column,
                          sub, "give either %s or %s, not both", names[first], names[second]);
        }
    }

    /* The values, in table order, so that a key that others depend on (shape) comes first. */
    for (int k = 0; k < table->key_count; k++) {
        const fbKeySpec* spec = &table->keys[k];
        if (given_key[k] == NULL) {
            continue;
        }
        join_path(sub, sizeof sub, path, spec->name);
        if (spec->applies != NULL && !spec->applies(base)) {
            return report(reader, FB_ERR_PARSE, given_key[k]->line, given_key[k]->column, sub,
                          "does not apply here: only for %s", spec->applies_text);
        }
        fbStatus status = read_value(reader, spec, given_key[k], given_value[k], base, sub);
        if (status != FB_OK) {
            return status;
        }
    }

    /* Required keys that apply and were not given. */
    char missing[256] = "";
    int missing_count = 0;
    const char* last = NULL;
    for (int k = 0; k < table->key_count; k++) {
        const fbKeySpec* spec = &table->keys[k];
        if (!spec->required || given_key[k] != NULL ||
            (spec->applies != NULL && !spec->applies(base))) {
            continue;
        }
        if (last != NULL) {
            size_t n = strlen(missing);
            snprintf(missing + n, sizeof missing - n, "%s'%s'", missing_count > 1 ? ", " : "",
                     last);
        }
        last = spec->name;
        missing_count++;
    }
    if (missing_count == 1) {
        return report(reader, FB_ERR_PARSE, at->line, at->column, path, "missing required key '%s'",
                      last);
    }
    if (missing_count > 1) {
        return report(reader, FB_ERR_PARSE, at->line, at->column, path,
                      "missing required keys %s and '%s'", missing, last);
    }
    return FB_OK;
}

/* ---------------------------------------------------------------------------------------------
 * The public functions
 * ------------------------------------------------------------------------------------------- */

void fb_case_resolve_bridge(fbCaseDef* def) {
    fbBridgeDef* b = &def->bridge.bridge;
    if (b->pontoon_count <= 0) {
        return;
    }
    if (b->length <= 0.0) {
        b->length = bridge_length(&def->bridge);
    }
    /* The columns stand on the pontoon deck (docs/theory.md): their foot at the freeboard. */
    b->deck_height = def->pontoon.freeboard;
    /* One section (girder:, no zones:) over the whole girder. */
    if (b->zone_count == 1 && b->zone_end[0] == 0.0) {
        b->zone_end[0] = b->length;
    }
    /* In a bridge the girder is the bridge: the single pontoon's default springs (which stand in
     * for it) are not moorings, so left at their default they are dropped. */
    fbBodyDef defaults = fb_body_def_default();
    if (memcmp(def->body.springs, defaults.springs, sizeof defaults.springs) == 0) {
        memset(def->body.springs, 0, sizeof def->body.springs);
    }
}

void fb_case_resolve_nu(fbCaseDef* def) {
    const fbSeaStateDef* sea = &def->waves.sea;
    if (def->waves.sea.spectrum == FB_SPECTRUM_SUM) {
        sea = NULL;
        for (int i = 0; i < def->waves.component_count; ++i) {
            if (!sea || def->waves.components[i].hs > sea->hs) {
                sea = &def->waves.components[i];
            }
        }
    }
    int waves = sea != NULL && sea->spectrum != FB_SPECTRUM_NONE;
    if (def->model.nu_period <= 0.0) {
        def->model.nu_period = waves && sea->tp > 0.0 ? sea->tp : 5.2;
    }
    if (isnan(def->model.nu_heading)) {
        def->model.nu_heading = waves ? sea->direction - def->sim.heading : 0.0;
    }
}

fbCaseDef fb_case_def_default(void) {
    fbCaseDef def;
    memset(&def, 0, sizeof def);
    snprintf(def.name, sizeof def.name, "bjornafjorden");
    def.pontoon = fb_pontoon_def_default();
    def.deck = fb_deck_def_default();
    def.model = fb_deck_model_def_default();
    def.water = fb_water_def_default();
    def.waves = fb_wave_def_default();
    def.sim = fb_sim_def_default();
    def.body = fb_body_def_default();
    def.bridge = fb_bridge_sim_def_default();
    def.bridge.bridge.pontoon_count = 0; /* one pontoon unless a bridge is asked for */
    def.bridge.bridge.length = 0.0;      /* 125 m x (pontoons + 1) */
    def.bridge.bridge.zone_end[0] = 0.0; /* the girder: section over the whole length */
    /* The pontoon's own frequency-domain data, installed with the library (data/hydro). */
    snprintf(def.body.wamit_prefix, sizeof def.body.wamit_prefix, "%s", FB_DEFAULT_WAMIT);
    return def;
}

/* The case name a file gives by default: its base name without the extension, cut to fit at a
 * character boundary, control characters replaced; unchanged if that leaves nothing. */
static void name_from_path(const char* path, char* name, size_t size) {
    const char* base = path;
    for (const char* p = path; *p != '\0'; p++) {
        if (*p == '/' || *p == '\\') {
            base = p + 1;
        }
    }
    size_t n = strlen(base);
    const char* dot = strrchr(base, '.');
    if (dot != NULL && dot != base) {
        n = (size_t)(dot - base);
    }
    if (n == 0) {
        return;
    }
    if (n > size - 1) {
        n = size - 1;
        while (n > 0 && ((unsigned char)base[n] & 0xC0) == 0x80) {
            n--; /* do not cut a UTF-8 character */
        }
    }
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)base[i];
        name[i] = c < 0x20 || c == 0x7f ? '_' : (char)c;
    }
    name[n] = '\0';
}

fbStatus fb_case_load_string(const char* text, size_t length, const char* name, fbCaseDef* out,
                             char* msg, size_t msg_size) {
    fbCaseReader reader = {name != NULL ? name : "(string)", NULL, msg, msg_size};
    fbYamlNode* root = NULL;
    assert(out != NULL);
    if (msg != NULL && msg_size > 0) {
        msg[0] = '\0';
    }

    /* The YAML itself. */
    fbStatus status = fb_yaml_parse(text, length, reader.file, &root, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    reader.root = root;

    /* Start from the default case, named after the file. */
    fbCaseDef def = fb_case_def_default();
    if (name != NULL) {
        name_from_path(name, def.name, sizeof def.name);
    }

    /* The document: nothing (all defaults) or a mapping of sections. */
    if (root != NULL && !fb_yaml_is_null(root)) {
        if (root->kind != FB_YAML_MAPPING) {
            char got[80];
            status = report(&reader, FB_ERR_PARSE, root->line, root->column, "",
                            "a case file must be a mapping of sections (pontoon:, deck:, "
                            "model:, water:), got %s",
                            fb_yaml_describe(root, got, sizeof got));
        } else {
            status = read_table(&reader, &case_table, root, root, &def, "");
        }
    }

    /* The same checks as fb_case_validate, traced back to the offending key. */
    if (status == FB_OK) {
        char sentence[256], where[PATH_MAX_LEN];
        sentence[0] = '\0';
        where[0] = '\0';
        status = check_table(&case_table, &def, "", sentence, sizeof sentence, where, sizeof where);
        if (status != FB_OK) {
            int line, column;
            mark_of_path(root, where, &line, &column);
            report(&reader, status, line, column, where, "%s", sentence);
        }
    }

    fb_yaml_free(root);
    if (status == FB_OK) {
        *out = def;
    }
    return status;
}

/* ---------------------------------------------------------------------------------------------
 * Setting one key by its dotted path (sweeps): the same tables, reading and checks as a file
 * ------------------------------------------------------------------------------------------- */

fbStatus fb_case_set_node(fbCaseDef* def, const char* dotted_key, const fbYamlNode* at,
                          const fbYamlNode* value, const char* file, char* msg, size_t msg_size) {
    fbCaseReader reader = {file, NULL, msg, msg_size};
    char path[PATH_MAX_LEN], name[64];
    const char* names[MAX_TABLE_KEYS];
    assert(def != NULL && dotted_key != NULL && at != NULL);
    if (msg != NULL && msg_size > 0) {
        msg[0] = '\0';
    }

    /* Walk the tables along the path, on a copy of the case. */
    fbCaseDef copy = *def;
    const fbKeyTable* table = &case_table;
    void* base = &copy;
    const char* p = dotted_key;
    path[0] = '\0';
    for (;;) {
        size_t n = strcspn(p, ".");
        if (n == 0 || n >= sizeof name) {
            return report(&reader, FB_ERR_PARSE, at->line, at->column, dotted_key,
                          "not a key path (sections and keys joined by dots, as waves.seed)");
        }
        memcpy(name, p, n);
        name[n] = '\0';
        int k = 0;
        while (k < table->key_count && strcmp(table->keys[k].name, name) != 0) {
            k++;
        }
        char sub[PATH_MAX_LEN];
        join_path(sub, sizeof sub, path, name);
        if (k == table->key_count) {
            /* Unknown: the nearest key of this table. */
            for (int j = 0; j < table->key_count; j++) {
                names[j] = table->keys[j].name;
            }
            const char* near = fb_text_suggest(name, names, table->key_count);
            if (near != NULL) {
                return report(&reader, FB_ERR_PARSE, at->line, at->column, sub,
                              "unknown key; did you mean '%s%s%s'?", path, path[0] ? "." : "",
                              near);
            }
            return report(&reader, FB_ERR_PARSE, at->line, at->column, sub, "unknown key");
        }
        const fbKeySpec* spec = &table->keys[k];
        snprintf(path, sizeof path, "%s", sub);
        if (spec->applies != NULL && !spec->applies(base)) {
            return report(&reader, FB_ERR_PARSE, at->line, at->column, path,
                          "does not apply here: only for %s", spec->applies_text);
        }
        if (p[n] == '\0') {
            /* The key itself: read as the loader reads it. */
            fbStatus status = read_value(&reader, spec, at, value, base, path);
            if (status != FB_OK) {
                return status;
            }
            break;
        }
        if (spec->kind != FB_KEY_TABLE) {
            return report(&reader, FB_ERR_PARSE, at->line, at->column, path,
                          "is a value, not a section: it has no keys below it");
        }
        base = (char*)base + spec->offset;
        table = spec->table;
        p += n + 1;
    }

    /* The checks of a loaded case. */
    char sentence[256], where[PATH_MAX_LEN];
    sentence[0] = '\0';
    where[0] = '\0';
    fbStatus status =
        check_table(&case_table, &copy, "", sentence, sizeof sentence, where, sizeof where);
    if (status != FB_OK) {
        return report(&reader, status, at->line, at->column, where, "%s", sentence);
    }
    *def = copy;
    return FB_OK;
}

const char* fb_case_key_unit(const char* dotted_key) {
    const fbKeyTable* table = &case_table;
    const char* p = dotted_key;
    for (;;) {
        size_t n = strcspn(p, ".");
        int k = 0;
        while (k < table->key_count &&
               (strncmp(table->keys[k].name, p, n) != 0 || table->keys[k].name[n] != '\0')) {
            k++;
        }
        if (k == table->key_count) {
            return NULL;
        }
        if (p[n] == '\0') {
            return table->keys[k].unit;
        }
        if (table->keys[k].kind != FB_KEY_TABLE) {
            return NULL;
        }
        table = table->keys[k].table;
        p += n + 1;
    }
}

fbStatus fb_case_set(fbCaseDef* def, const char* dotted_key, const char* yaml_value, char* msg,
                     size_t msg_size) {
    fbYamlNode* root = NULL;
    assert(def != NULL && dotted_key != NULL && yaml_value != NULL);
    fbStatus status =
        fb_yaml_parse(yaml_value, strlen(yaml_value), dotted_key, &root, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    if (root == NULL) {
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "%s: needs a value", dotted_key);
        }
        return FB_ERR_PARSE;
    }
    status = fb_case_set_node(def, dotted_key, root, root, NULL, msg, msg_size);
    fb_yaml_free(root);
    return status;
}

/* Reads a whole file into a new buffer (freed by the caller). */
static fbStatus read_file(const char* path, char** text, size_t* length, char* msg,
                          size_t msg_size) {
    FILE* file = fopen(path, "rb");
    if (file == NULL) {
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "cannot open case file '%s': %s", path, strerror(errno));
        }
        return FB_ERR_IO;
    }

    /* Read in growing chunks: works for pipes too. */
    size_t size = 0, capacity = 0;
    char* buf = NULL;
    fbStatus status = FB_OK;
    for (;;) {
        if (size == capacity) {
            size_t grown = capacity ? 2 * capacity : 4096;
            char* bigger = grown <= MAX_FILE_SIZE ? realloc(buf, grown) : NULL;
            if (bigger == NULL) {
                if (msg != NULL && msg_size > 0) {
                    snprintf(msg, msg_size, "cannot read case file '%s': %s", path,
                             grown > MAX_FILE_SIZE ? "larger than 64 MiB" : "out of memory");
                }
                status = grown > MAX_FILE_SIZE ? FB_ERR_IO : FB_ERR_NOMEM;
                break;
            }
            buf = bigger;
            capacity = grown;
        }
        size_t got = fread(buf + size, 1, capacity - size, file);
        size += got;
        if (got == 0) {
            if (ferror(file)) {
                if (msg != NULL && msg_size > 0) {
                    snprintf(msg, msg_size, "cannot read case file '%s': %s", path,
                             strerror(errno));
                }
                status = FB_ERR_IO;
            }
            break;
        }
    }
    fclose(file);
    if (status != FB_OK) {
        free(buf);
        return status;
    }
    *text = buf;
    *length = size;
    return FB_OK;
}

int fb_case_key_mark(const char* path, const char* dotted_key, int* line, int* column) {
    char* text = NULL;
    size_t length = 0;
    fbYamlNode* root = NULL;
    int found = 0;
    if (read_file(path, &text, &length, NULL, 0) == FB_OK &&
        fb_yaml_parse(text, length, path, &root, NULL, 0) == FB_OK && root != NULL) {
        /* mark_of_path stops at the deepest key present: found only if that is the key. */
        const fbYamlNode* node = root;
        found = 1;
        for (const char* p = dotted_key; found && *p != '\0';) {
            char name[64];
            size_t n = strcspn(p, ".");
            snprintf(name, sizeof name, "%.*s", (int)(n < sizeof name ? n : sizeof name - 1), p);
            node = node->kind == FB_YAML_MAPPING ? fb_yaml_find(node, name, NULL) : NULL;
            found = node != NULL;
            p += n + (p[n] == '.');
        }
        if (found) {
            mark_of_path(root, dotted_key, line, column);
        }
    }
    fb_yaml_free(root);
    free(text);
    return found;
}

fbStatus fb_case_load(const char* path, fbCaseDef* out, char* msg, size_t msg_size) {
    char* text = NULL;
    size_t length = 0;
    assert(path != NULL && out != NULL);
    fbStatus status = read_file(path, &text, &length, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    status = fb_case_load_string(text, length, path, out, msg, msg_size);
    free(text);
    return status;
}
