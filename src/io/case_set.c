/* Case files: setting one key by its dotted path (fb_case_set, sweeps), with the same tables,
 * reading and checks as a file.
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
    const fbKeyTable* table = fb_case_schema();
    void* base = &copy;
    const char* p = dotted_key;
    path[0] = '\0';
    for (;;) {
        size_t n = strcspn(p, ".");
        if (n == 0 || n >= sizeof name) {
            return fb_case_report(
                &reader, FB_ERR_PARSE, at->line, at->column, dotted_key,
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
                return fb_case_report(&reader, FB_ERR_PARSE, at->line, at->column, sub,
                                      "unknown key; did you mean '%s%s%s'?", path,
                                      path[0] ? "." : "", near);
            }
            return fb_case_report(&reader, FB_ERR_PARSE, at->line, at->column, sub, "unknown key");
        }
        const fbKeySpec* spec = &table->keys[k];
        snprintf(path, sizeof path, "%s", sub);
        if (spec->applies != NULL && !spec->applies(base)) {
            return fb_case_report(&reader, FB_ERR_PARSE, at->line, at->column, path,
                                  "does not apply here: only for %s", spec->applies_text);
        }
        if (p[n] == '\0') {
            /* The key itself: read as the loader reads it. */
            fbStatus status = fb_case_read_value(&reader, spec, at, value, base, path);
            if (status != FB_OK) {
                return status;
            }
            break;
        }
        if (spec->kind != FB_KEY_TABLE) {
            return fb_case_report(&reader, FB_ERR_PARSE, at->line, at->column, path,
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
    fbStatus status = fb_case_check_table(fb_case_schema(), &copy, "", sentence, sizeof sentence,
                                          where, sizeof where);
    if (status != FB_OK) {
        return fb_case_report(&reader, status, at->line, at->column, where, "%s", sentence);
    }
    *def = copy;
    return FB_OK;
}

const char* fb_case_key_unit(const char* dotted_key) {
    const fbKeyTable* table = fb_case_schema();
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
