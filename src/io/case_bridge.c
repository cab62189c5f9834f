/* Case files: the bridge's keys that do not fit one field (case_private.h): one number per
 * pontoon (bridge.stations, heights, headings), pontoon numbers (moorings, deck_models), the
 * force stations, and the rules across the bridge's keys.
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
        return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be a list of numbers, one per pontoon, got %s",
                              fb_case_got_text(value, got, sizeof got));
    }
    if ((int)value->count != P) {
        return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                              "must list one number per pontoon: %d for bridge.pontoons %d",
                              (int)value->count, P);
    }
    fb_case_requirement(spec, need, sizeof need);
    for (int i = 0; i < P; i++) {
        const fbYamlNode* item = fb_yaml_item(value, (size_t)i);
        if (fb_yaml_double(item, &tmp[i]) != FB_OK) {
            return fb_case_report(reader, FB_ERR_PARSE, item->line, item->column, path,
                                  "item %d must be %s, got %s", i + 1, need,
                                  fb_case_got_text(item, got, sizeof got));
        }
        if (!fb_range_contains(tmp[i], spec->range)) {
            return fb_case_report(reader, FB_ERR_INVALID, item->line, item->column, path,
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
    fbStatus status = fb_case_read_number_in_range(reader, spec, key, value, path,
                                                   " (all pontoons), or a list", &v);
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
    fb_case_set_field(field, field_size, spec->name);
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
    const double L = fb_case_bridge_length(b);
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
                     fb_range_number_text(L, l, sizeof l), fb_range_number_text(v[i], a, sizeof a),
                     fb_range_number_text(prev, c, sizeof c));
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
                     fb_range_number_text(low, l, sizeof l),
                     fb_range_number_text(v[i], a, sizeof a));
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
        if (fb_case_check_number_in_range(spec, v[i], "", msg, msg_size) != FB_OK) {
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
        return fb_case_report(
            reader, fb_yaml_int(value, &n) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID, key->line,
            key->column, path, "must be a pontoon number (1 for p01, 2 for p02, ...), got %s",
            fb_case_got_text(value, got, sizeof got));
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
    fb_case_set_field(field, field_size, spec->name);
    if (v < 0) {
        snprintf(msg, msg_size, "must be a pontoon number of at least 1, got %d", v + 1);
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

const fbKeySpecial fb_case_stations_special = {per_pontoon_read, per_pontoon_format, stations_check,
                                               "one per pontoon, increasing inside (0, length)"};
const fbKeySpecial fb_case_heights_special = {per_pontoon_read, per_pontoon_format, heights_check,
                                              "one per pontoon"};
const fbKeySpecial fb_case_headings_special = {per_pontoon_or_all_read, per_pontoon_or_all_format,
                                               headings_check, "one number, or one per pontoon"};
const fbKeySpecial fb_case_pontoon_number_special = {pontoon_number_read, pontoon_number_format,
                                                     pontoon_number_check, "1 to bridge.pontoons"};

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
        return fb_case_report(
            reader, FB_ERR_PARSE, key->line, key->column, path,
            "must be all or a list of 1 to %d pontoon numbers (1 for p01), got %s",
            FB_BRIDGE_MAX_PONTOONS, fb_case_got_text(value, got, sizeof got));
    }
    int list[FB_BRIDGE_MAX_PONTOONS];
    for (size_t i = 0; i < value->count; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        int n;
        if (fb_yaml_int(item, &n) != FB_OK || n < 1) {
            return fb_case_report(
                reader, fb_yaml_int(item, &n) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID, item->line,
                item->column, path,
                "item %zu must be a pontoon number (1 for p01, 2 for p02, ...), got %s", i + 1,
                fb_case_got_text(item, got, sizeof got));
        }
        for (size_t k = 0; k < i; k++) {
            if (list[k] == n - 1) {
                return fb_case_report(reader, FB_ERR_INVALID, item->line, item->column, path,
                                      "pontoon %d is listed twice (items %zu and %zu)", n, k + 1,
                                      i + 1);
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
    fb_case_set_field(field, field_size, spec->name);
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

const fbKeySpecial fb_case_deck_pontoons_special = {
    deck_pontoons_read, deck_pontoons_format, deck_pontoons_check,
    "all, or a list of pontoon numbers from 1 to bridge.pontoons"};

/* bridge: the rules across its keys. */
fbStatus fb_case_bridge_cross(const void* base, char* msg, size_t msg_size, char* field,
                              size_t field_size) {
    const fbBridgeSimDef* b = base;
    const fbBridgeDef* d = &b->bridge;
    const double L = fb_case_bridge_length(b);
    char a[48], c[48];
    if (d->pontoon_count <= 0) {
        return FB_OK;
    }

    /* Spring ends: symmetric stiffness. */
    for (int k = 0; k < 2; k++) {
        if (d->ends[k] == FB_BRIDGE_END_SPRING && !symmetric36(d->end_springs[k])) {
            fb_case_set_field(field, field_size, k == 0 ? "start_spring" : "end_spring");
            snprintf(msg, msg_size, "must be a symmetric 6x6 matrix");
            return FB_ERR_INVALID;
        }
    }

    /* Zones: increasing ends, the last at or beyond the girder's end. */
    if (!fb_case_bridge_one_girder(base)) {
        if (d->zone_count < 1) {
            fb_case_set_field(field, field_size, "zones");
            snprintf(msg, msg_size, "must list 1 to %d zones, got none", FB_BRIDGE_MAX_ZONES);
            return FB_ERR_INVALID;
        }
        for (int z = 0; z < d->zone_count; z++) {
            double prev = z == 0 ? 0.0 : d->zone_end[z - 1];
            if (!(d->zone_end[z] > prev)) {
                snprintf(field, field_size, "zones[%d].end", z);
                snprintf(msg, msg_size, "must increase along the girder: got %s m after %s m",
                         fb_range_number_text(d->zone_end[z], a, sizeof a),
                         fb_range_number_text(prev, c, sizeof c));
                return FB_ERR_INVALID;
            }
        }
        double last = d->zone_end[d->zone_count - 1];
        if (last < L) {
            snprintf(field, field_size, "zones[%d].end", d->zone_count - 1);
            snprintf(msg, msg_size,
                     "the zones must cover the girder: the last ends at %s m, before the girder's "
                     "end at %s m",
                     fb_range_number_text(last, a, sizeof a), fb_range_number_text(L, c, sizeof c));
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
        return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                              "must be pontoons or a list of 1 to %d arc lengths [m], got %s",
                              FB_BRIDGE_MAX_STATIONS, fb_case_got_text(value, got, sizeof got));
    }
    double s[FB_BRIDGE_MAX_STATIONS];
    for (size_t i = 0; i < value->count; i++) {
        const fbYamlNode* item = fb_yaml_item(value, i);
        if (fb_yaml_double(item, &s[i]) != FB_OK || !isfinite(s[i]) || s[i] < 0.0) {
            return fb_case_report(
                reader, fb_yaml_double(item, &s[i]) != FB_OK ? FB_ERR_PARSE : FB_ERR_INVALID,
                item->line, item->column, path, "item %zu must be an arc length >= 0 [m], got %s",
                i + 1, fb_case_got_text(item, got, sizeof got));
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
    fb_case_set_field(field, field_size, spec->name);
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

const fbKeySpecial fb_case_force_stations_special = {force_stations_read, force_stations_format,
                                                     force_stations_check,
                                                     "pontoons, or a list of arc lengths >= 0"};
