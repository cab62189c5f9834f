/* Case files: the keys that do not fit one field (case_private.h): `nu: 1.8 | table`,
 * `grid: [nx, ny]`, `strips: N`, vectors, matrices, degrees of freedom, `gamma: dnv`,
 * `depth: deep`: how each is read, written and checked.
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

/* ---------------------------------------------------------------------------------------------
 * Keys that do not fit one field
 * ------------------------------------------------------------------------------------------- */

/* Reads a number for a special key into *v: PARSE if it is not one, INVALID if out of range
 * (`alternative` is appended to the requirement, e.g. ", or table"). */
fbStatus fb_case_read_number_in_range(fbCaseReader* reader, const fbKeySpec* spec,
                                      const fbYamlNode* key, const fbYamlNode* value,
                                      const char* path, const char* alternative, double* v) {
    char need[128], got[80];
    fb_case_requirement(spec, need, sizeof need);
    if (fb_yaml_double(value, v) != FB_OK) {
        return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be %s%s, got %s", need, alternative,
                              fb_case_got_text(value, got, sizeof got));
    }
    if (!fb_range_contains(*v, spec->range)) {
        return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                              "must be %s%s, got %s", need, alternative, value->text);
    }
    return FB_OK;
}

/* Checks a number of a special key; writes the sentence. */
fbStatus fb_case_check_number_in_range(const fbKeySpec* spec, double v, const char* alternative,
                                       char* msg, size_t msg_size) {
    if (fb_range_contains(v, spec->range)) {
        return FB_OK;
    }
    char need[128], got[48];
    snprintf(msg, msg_size, "must be %s%s, got %s", fb_case_requirement(spec, need, sizeof need),
             alternative, fb_case_format_number(v, got, sizeof got));
    return FB_ERR_INVALID;
}

/* Writes the field name of a special key's check. */
void fb_case_set_field(char* field, size_t field_size, const char* name) {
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
    fbStatus status =
        fb_case_read_number_in_range(reader, spec, key, value, path, ", or table", &v);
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
    fb_case_set_field(field, field_size, "nu");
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
    return fb_case_check_number_in_range(spec, model->nu, ", or table", msg, msg_size);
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
    return fb_case_read_number_in_range(reader, spec, key, value, path, spec->special->range_text,
                                        &model->nu_period);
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
    fb_case_set_field(field, field_size, "nu_period");
    if (model->nu_period <= 0.0 && !isnan(model->nu_period)) {
        return FB_OK;
    }
    return fb_case_check_number_in_range(spec, model->nu_period, spec->special->range_text, msg,
                                         msg_size);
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
    return fb_case_read_number_in_range(reader, spec, key, value, path, spec->special->range_text,
                                        &model->nu_heading);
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
    fb_case_set_field(field, field_size, "nu_heading");
    if (isnan(model->nu_heading)) {
        return FB_OK;
    }
    return fb_case_check_number_in_range(spec, model->nu_heading, spec->special->range_text, msg,
                                         msg_size);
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
    return fb_case_read_number_in_range(reader, spec, key, value, path, spec->special->range_text,
                                        &pontoon->bow_length);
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
    fb_case_set_field(field, field_size, "bow_length");
    /* Any negative value means auto (geometry.h). */
    if (pontoon->bow_length < 0.0) {
        return FB_OK;
    }
    return fb_case_check_number_in_range(spec, pontoon->bow_length, spec->special->range_text, msg,
                                         msg_size);
}

/* deck.strips: N strips along y (grid 0, nx 1, ny N). */
static fbStatus strips_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                            const fbYamlNode* value, void* base, const char* path) {
    fbDeckDef* deck = base;
    char got[80];
    int n;
    if (fb_yaml_int(value, &n) != FB_OK) {
        return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be a whole number of strips from 1 to %d, got %s", MAX_STRIPS,
                              fb_case_got_text(value, got, sizeof got));
    }
    if (!fb_range_contains(n, spec->range)) {
        return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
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
    fb_case_set_field(field, field_size, "strips");
    if (deck->grid != 0) {
        return FB_OK;
    }
    if (deck->nx != 1) {
        snprintf(msg, msg_size, "strips are one cell across: nx must be 1, got %d", deck->nx);
        return FB_ERR_INVALID;
    }
    if (!fb_range_contains(deck->ny, spec->range)) {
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
        return fb_case_report(
            reader, FB_ERR_PARSE, key->line, key->column, path,
            "must be [nx, ny], two whole numbers of cells across and along, got %s",
            value->kind == FB_YAML_SEQUENCE ? "a sequence of another length"
                                            : fb_case_got_text(value, got, sizeof got));
    }
    for (size_t i = 0; i < 2; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        const char* which = i == 0 ? "nx" : "ny";
        if (fb_yaml_int(item, &n[i]) != FB_OK) {
            return fb_case_report(reader, FB_ERR_PARSE, item->line, item->column, path,
                                  "%s must be a whole number, got %s", which,
                                  fb_case_got_text(item, got, sizeof got));
        }
        if (n[i] < 1) {
            return fb_case_report(reader, FB_ERR_INVALID, item->line, item->column, path,
                                  "%s must be at least 1, got %d", which, n[i]);
        }
    }

    /* Not too many cells. */
    if ((long long)n[0] * n[1] > MAX_GRID_CELLS) {
        return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                              "nx * ny must be at most %ld cells, got %d * %d", MAX_GRID_CELLS,
                              n[0], n[1]);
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
    fb_case_set_field(field, field_size, "grid");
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
    return fb_case_read_number_in_range(reader, spec, key, value, path, spec->special->range_text,
                                        &sea->gamma);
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
    fb_case_set_field(field, field_size, "gamma");
    if (sea->gamma == FB_GAMMA_DNV) {
        return FB_OK;
    }
    return fb_case_check_number_in_range(spec, sea->gamma, spec->special->range_text, msg,
                                         msg_size);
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
    return fb_case_read_number_in_range(reader, spec, key, value, path, spec->special->range_text,
                                        &waves->depth);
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
    fb_case_set_field(field, field_size, "depth");
    if (waves->depth == FB_DEPTH_DEEP) {
        return FB_OK;
    }
    return fb_case_check_number_in_range(spec, waves->depth, spec->special->range_text, msg,
                                         msg_size);
}

/* A vector of spec->max_count numbers at spec->offset: a sequence of numbers, each in range. */
static fbStatus vector_read(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                            const fbYamlNode* value, void* base, const char* path) {
    double* v = (double*)((char*)base + spec->offset);
    int n = spec->max_count;
    char got[80], need[128];
    if (value->kind != FB_YAML_SEQUENCE || (int)value->count != n) {
        return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be a sequence of %d numbers, got %s", n,
                              value->kind == FB_YAML_SEQUENCE
                                  ? "a sequence of another length"
                                  : fb_case_got_text(value, got, sizeof got));
    }
    for (int i = 0; i < n; i++) {
        const fbYamlNode* item = fb_yaml_item(value, (size_t)i);
        double x;
        if (fb_yaml_double(item, &x) != FB_OK || !fb_range_contains(x, spec->range)) {
            return fb_case_report(reader,
                                  fb_yaml_double(item, &x) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID,
                                  item->line, item->column, path, "item %d must be %s, got %s",
                                  i + 1, fb_case_requirement(spec, need, sizeof need),
                                  fb_case_got_text(item, got, sizeof got));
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
    fb_case_set_field(field, field_size, spec->name);
    for (int i = 0; i < spec->max_count; i++) {
        if (fb_case_check_number_in_range(spec, v[i], "", msg, msg_size) != FB_OK) {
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
        return fb_case_report(
            reader, FB_ERR_PARSE, key->line, key->column, path,
            "must be six numbers (the diagonal) or six rows of six numbers, got %s",
            value->kind == FB_YAML_SEQUENCE ? "a sequence of another length"
                                            : fb_case_got_text(value, got, sizeof got));
    }
    int full = fb_yaml_item(value, 0)->kind == FB_YAML_SEQUENCE;
    for (int i = 0; i < 6; i++) {
        const fbYamlNode* row = fb_yaml_item(value, (size_t)i);
        if (!full) {
            if (fb_yaml_double(row, &tmp[7 * i]) != FB_OK) {
                return fb_case_report(reader, FB_ERR_PARSE, row->line, row->column, path,
                                      "diagonal item %d must be a number, got %s", i + 1,
                                      fb_case_got_text(row, got, sizeof got));
            }
            continue;
        }
        if (row->kind != FB_YAML_SEQUENCE || row->count != 6) {
            return fb_case_report(reader, FB_ERR_PARSE, row->line, row->column, path,
                                  "row %d must be a sequence of six numbers", i + 1);
        }
        for (int j = 0; j < 6; j++) {
            const fbYamlNode* item = fb_yaml_item(row, (size_t)j);
            if (fb_yaml_double(item, &tmp[6 * i + j]) != FB_OK) {
                return fb_case_report(reader, FB_ERR_PARSE, item->line, item->column, path,
                                      "row %d, column %d must be a number, got %s", i + 1, j + 1,
                                      fb_case_got_text(item, got, sizeof got));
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
    fb_case_set_field(field, field_size, spec->name);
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
        return fb_case_report(
            reader, FB_ERR_PARSE, key->line, key->column, path,
            "must be a list of degrees of freedom 1..6 (surge, sway, heave, roll, pitch, "
            "yaw), got %s",
            fb_case_got_text(value, got, sizeof got));
    }
    for (size_t i = 0; i < value->count; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        int d;
        if (fb_yaml_int(item, &d) != FB_OK || d < 1 || d > 6) {
            return fb_case_report(reader, FB_ERR_INVALID, item->line, item->column, path,
                                  "must list degrees of freedom 1..6, got %s",
                                  fb_case_got_text(item, got, sizeof got));
        }
        if (flags[d - 1]) {
            return fb_case_report(reader, FB_ERR_INVALID, item->line, item->column, path,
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
    fb_case_set_field(field, field_size, spec->name);
    for (int i = 0; i < 6; i++) {
        if (dofs[i] != 0 && dofs[i] != 1) {
            snprintf(msg, msg_size, "dof flag %d must be 0 or 1", i + 1);
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

const fbKeySpecial fb_case_nu_special = {nu_read, nu_format, nu_check,
                                         ", table, or table-per-component"};
const fbKeySpecial fb_case_nu_period_special = {nu_period_read, nu_period_format, nu_period_check,
                                                ", or auto"};
const fbKeySpecial fb_case_nu_heading_special = {nu_heading_read, nu_heading_format,
                                                 nu_heading_check, ", or auto"};
const fbKeySpecial fb_case_vector_special = {vector_read, vector_format, vector_check, ""};
const fbKeySpecial fb_case_matrix_special = {matrix_read, matrix_format, matrix_check,
                                             "six numbers (the diagonal) or six rows of six"};
const fbKeySpecial fb_case_dofs_special = {dofs_read, dofs_format, dofs_check, "a list of 1..6"};
const fbKeySpecial fb_case_bow_special = {bow_read, bow_format, bow_check, ", or auto"};
const fbKeySpecial fb_case_strips_special = {strips_read, strips_format, strips_check,
                                             "1 to 100000"};
const fbKeySpecial fb_case_grid_special = {grid_read, grid_format, grid_check,
                                           "nx, ny >= 1, nx * ny <= 1000000"};
const fbKeySpecial fb_case_gamma_special = {gamma_read, gamma_format, gamma_check, ", or dnv"};
const fbKeySpecial fb_case_depth_special = {depth_read, depth_format, depth_check, ", or deep"};
