/* Case files: the public functions (case.h): defaults, resolving, loading a file or a string.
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

#include "case_private.h"
#include "textfile.h"
#include "yamltree.h"

/* ---------------------------------------------------------------------------------------------
 * The public functions
 * ------------------------------------------------------------------------------------------- */

void fb_case_resolve_bridge(fbCaseDef* def) {
    fbBridgeDef* b = &def->bridge.bridge;
    if (b->pontoon_count <= 0) {
        return;
    }
    if (b->length <= 0.0) {
        b->length = fb_case_bridge_length(&def->bridge);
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
            status = fb_case_report(&reader, FB_ERR_PARSE, root->line, root->column, "",
                                    "a case file must be a mapping of sections (pontoon:, deck:, "
                                    "model:, water:), got %s",
                                    fb_yaml_describe(root, got, sizeof got));
        } else {
            status = fb_case_read_table(&reader, fb_case_schema(), root, root, &def, "");
        }
    }

    /* The same checks as fb_case_validate, traced back to the offending key. */
    if (status == FB_OK) {
        char sentence[256], where[PATH_MAX_LEN];
        sentence[0] = '\0';
        where[0] = '\0';
        status = fb_case_check_table(fb_case_schema(), &def, "", sentence, sizeof sentence, where,
                                     sizeof where);
        if (status != FB_OK) {
            int line, column;
            fb_case_mark_of_path(root, where, &line, &column);
            fb_case_report(&reader, status, line, column, where, "%s", sentence);
        }
    }

    fb_yaml_free(root);
    if (status == FB_OK) {
        *out = def;
    }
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
            fb_case_mark_of_path(root, dotted_key, line, column);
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
