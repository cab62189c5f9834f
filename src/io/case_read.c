/* Case files: reading a YAML document into a definition with the schema's tables
 * (case_private.h): unknown and duplicate keys, mistyped values and values out of range are
 * reported at their key's line and column.
 */
#include <freeboard/case.h>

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
 * Reading a document with the tables
 * ------------------------------------------------------------------------------------------- */

/* The node a key path ("pontoon.columns[1].x") points at in the document: the line and column
 * of its key (or sequence item), or of the deepest part of the path that is in the file. */
void fb_case_mark_of_path(const fbYamlNode* root, const char* path, int* line, int* column) {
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

fbStatus fb_case_read_table(fbCaseReader* reader, const fbKeyTable* table, const fbYamlNode* at,
                            const fbYamlNode* mapping, void* base, const char* path);

/* Reads one given key's value into the struct at `base`. */
fbStatus fb_case_read_value(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                            const fbYamlNode* value, void* base, const char* path) {
    char need[128], got[80];
    fb_case_requirement(spec, need, sizeof need);

    switch (spec->kind) {
        case FB_KEY_NUMBER: {
            double v;
            if (fb_yaml_double(value, &v) != FB_OK) {
                return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                                      "must be %s, got %s", need,
                                      fb_case_got_text(value, got, sizeof got));
            }
            if (!fb_range_contains(v, spec->range)) {
                return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                                      "must be %s, got %s", need, value->text);
            }
            *field_double(base, spec->offset) = v;
            return FB_OK;
        }
        case FB_KEY_INT: {
            int v;
            if (fb_yaml_int(value, &v) != FB_OK) {
                return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                                      "must be %s, got %s", need,
                                      fb_case_got_text(value, got, sizeof got));
            }
            if (!fb_range_contains(v, spec->range)) {
                return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                                      "must be %s, got %s", need, value->text);
            }
            *field_int(base, spec->offset) = v;
            return FB_OK;
        }
        case FB_KEY_CHOICE: {
            /* One of the names; a near miss gets a suggestion. */
            const char* word = fb_yaml_string(value);
            if (word == NULL || fb_yaml_is_null(value)) {
                return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                                      "must be %s, got %s", need,
                                      fb_yaml_describe(value, got, sizeof got));
            }
            for (int i = 0; i < spec->choice_count; i++) {
                if (strcmp(word, spec->choices[i]) == 0) {
                    *field_int(base, spec->offset) = i;
                    return FB_OK;
                }
            }
            const char* near = fb_text_suggest(word, spec->choices, spec->choice_count);
            return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                                  "must be %s, got '%.40s'%s%s%s", need, word,
                                  near ? "; did you mean '" : "", near ? near : "",
                                  near ? "'?" : "");
        }
        case FB_KEY_TEXT: {
            /* Any scalar; the same rules as fb_case_validate. */
            const char* text = fb_yaml_string(value);
            char sentence[256];
            if (value->kind != FB_YAML_SCALAR || fb_yaml_is_null(value)) {
                return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                                      "must be %s, got %s", need,
                                      fb_yaml_describe(value, got, sizeof got));
            }
            if (text == NULL) {
                return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                                      "must not contain zero bytes");
            }
            if (strlen(text) >= spec->text_size) {
                return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path,
                                      "must be %s, got %zu characters", need, strlen(text));
            }
            if (fb_case_check_text(text, spec, sentence, sizeof sentence) != FB_OK) {
                return fb_case_report(reader, FB_ERR_INVALID, key->line, key->column, path, "%s",
                                      sentence);
            }
            memcpy((char*)base + spec->offset, text, strlen(text) + 1);
            return FB_OK;
        }
        case FB_KEY_TABLE:
            return fb_case_read_table(reader, spec->table, key, value, (char*)base + spec->offset,
                                      path);
        case FB_KEY_LIST: {
            /* A sequence of mappings (an empty value is no items); it replaces the list. */
            char sub[PATH_MAX_LEN];
            size_t count = fb_yaml_is_null(value) ? 0 : value->count;
            if (!fb_yaml_is_null(value) && value->kind != FB_YAML_SEQUENCE) {
                return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
                                      "must be %s, got %s", need,
                                      fb_yaml_describe(value, got, sizeof got));
            }
            if (count > (size_t)spec->max_count) {
                const fbYamlNode* extra = fb_yaml_item(value, (size_t)spec->max_count);
                return fb_case_report(reader, FB_ERR_INVALID, extra->line, extra->column, path,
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
                fbStatus status = fb_case_read_table(reader, spec->table, node, node, item, sub);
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
fbStatus fb_case_read_table(fbCaseReader* reader, const fbKeyTable* table, const fbYamlNode* at,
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
        return fb_case_report(reader, FB_ERR_PARSE, at->line, at->column, path,
                              "must be a mapping of keys (%s: ..., and so on), got %s", names[0],
                              fb_case_got_text(mapping, got, sizeof got));
    }

    /* Which keys are given: every key known, none twice. */
    size_t pairs = mapping != NULL ? mapping->count : 0;
    for (size_t i = 0; i < pairs; i++) {
        const fbYamlNode* key = fb_yaml_key(mapping, i);
        const char* word = fb_yaml_string(key);
        if (word == NULL || key->kind != FB_YAML_SCALAR) {
            return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, path,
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
                return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, sub,
                                      "unknown key; did you mean '%s'?", near);
            }
            return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, sub,
                                  "unknown key; the keys here are %s", list);
        }
        if (given_key[k] != NULL) {
            join_path(sub, sizeof sub, path, names[k]);
            return fb_case_report(reader, FB_ERR_PARSE, key->line, key->column, sub,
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
            return fb_case_report(reader, FB_ERR_PARSE, given_key[second]->line,
                                  given_key[second]->column, sub, "give either %s or %s, not both",
                                  names[first], names[second]);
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
            return fb_case_report(reader, FB_ERR_PARSE, given_key[k]->line, given_key[k]->column,
                                  sub, "does not apply here: only for %s", spec->applies_text);
        }
        fbStatus status = fb_case_read_value(reader, spec, given_key[k], given_value[k], base, sub);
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
        return fb_case_report(reader, FB_ERR_PARSE, at->line, at->column, path,
                              "missing required key '%s'", last);
    }
    if (missing_count > 1) {
        return fb_case_report(reader, FB_ERR_PARSE, at->line, at->column, path,
                              "missing required keys %s and '%s'", missing, last);
    }
    return FB_OK;
}
