/* Case files: checking a definition with the schema, the same rules for fb_case_validate and for
 * a loaded file (case_private.h).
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
 * Checking a definition: the same rules for fb_case_validate and for a loaded file
 * ------------------------------------------------------------------------------------------- */

/* Checks a text field: zero-terminated in its array, not empty, no control characters. */
fbStatus fb_case_check_text(const char* text, const fbKeySpec* spec, char* msg, size_t msg_size) {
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
fbStatus fb_case_check_table(const fbKeyTable* table, const void* base, const char* path, char* msg,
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
                if (!fb_range_contains(v, spec->range)) {
                    snprintf(msg, msg_size, "must be %s, got %s",
                             fb_case_requirement(spec, need, sizeof need),
                             fb_case_format_number(v, got, sizeof got));
                    status = FB_ERR_INVALID;
                }
                break;
            }
            case FB_KEY_INT: {
                int v = *cfield_int(base, spec->offset);
                if (!fb_range_contains(v, spec->range)) {
                    snprintf(msg, msg_size, "must be %s, got %d",
                             fb_case_requirement(spec, need, sizeof need), v);
                    status = FB_ERR_INVALID;
                }
                break;
            }
            case FB_KEY_CHOICE: {
                int v = *cfield_int(base, spec->offset);
                if (v < 0 || v >= spec->choice_count) {
                    snprintf(msg, msg_size, "must be %s, got the value %d",
                             fb_case_requirement(spec, need, sizeof need), v);
                    status = FB_ERR_INVALID;
                }
                break;
            }
            case FB_KEY_TEXT:
                status = fb_case_check_text((const char*)base + spec->offset, spec, msg, msg_size);
                break;
            case FB_KEY_TABLE:
                join_path(sub, sizeof sub, path, spec->name);
                status = fb_case_check_table(spec->table, (const char*)base + spec->offset, sub,
                                             msg, msg_size, where, where_size);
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
                    status = fb_case_check_table(spec->table, item, sub, msg, msg_size, where,
                                                 where_size);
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
    fbStatus status = fb_case_check_table(fb_case_schema(), def, "", sentence, sizeof sentence,
                                          where, sizeof where);
    if (status != FB_OK && msg != NULL && msg_size > 0) {
        snprintf(msg, msg_size, "%s: %s", where, sentence);
    }
    return status;
}
