/* fb_case_write: a case as YAML that fb_case_load reads back to the same definition.
 *
 * The writer walks the schema tables of case.c (case_schema.h): every key is written from its
 * row, and with comments each carries its unit, meaning, allowed values and default, taken from
 * the same row and from fb_case_def_default, so that `freeboard init` cannot drift from the
 * loader.
 */
#include <freeboard/case.h>

#include <assert.h>
#include <stdio.h>
#include <string.h>

#include "case_schema.h"

/** Column at which trailing comments start, and the longest line wanted. */
#define COMMENT_COLUMN 28
#define LINE_WIDTH 100

/** One output in progress. */
typedef struct caseWriter {
    FILE* stream;
    int comments;  /* 1: write the explanatory comments */
    int commented; /* 1: keys are written commented out ("# key: value"): with comments, the
                      keys that do not apply to the case, so that the file shows every key */
} caseWriter;

/* Writes each line of `text` as a comment at `indent`. */
static void write_comment_lines(caseWriter* w, int indent, const char* text) {
    while (text != NULL && *text != '\0') {
        size_t n = strcspn(text, "\n");
        fprintf(w->stream, "%*s# %.*s\n", indent, "", (int)n, text);
        text += n;
        if (*text == '\n') {
            text++;
        }
    }
}

/* Writes "key: value", then the comment aligned at COMMENT_COLUMN when there is one. */
static void write_line(caseWriter* w, int indent, const char* key, const char* value,
                       const char* comment) {
    int n = fprintf(w->stream, "%*s%s%s: %s", indent, "", w->commented ? "# " : "", key, value);
    if (w->comments && comment != NULL && comment[0] != '\0') {
        int pad = n >= 0 && n < COMMENT_COLUMN - 1 ? COMMENT_COLUMN - n : 2;
        fprintf(w->stream, "%*s# %s", pad, "", comment);
    }
    fputc('\n', w->stream);
}

/* A text as a double-quoted YAML scalar. */
static void quote_text(const char* text, char* buf, size_t size) {
    size_t n = 0;
    if (size < 3) {
        buf[0] = '\0';
        return;
    }
    buf[n++] = '"';
    for (const char* p = text; *p != '\0' && n + 5 < size; p++) {
        unsigned char c = (unsigned char)*p;
        if (c == '"' || c == '\\') {
            buf[n++] = '\\';
            buf[n++] = (char)c;
        } else if (c < 0x20 || c == 0x7f) {
            n += (size_t)snprintf(buf + n, size - n, "\\x%02x", c);
        } else {
            buf[n++] = (char)c;
        }
    }
    buf[n++] = '"';
    buf[n] = '\0';
}

/* The YAML text of a scalar key's value; returns 0 if the key is not to be written. */
static int format_value(const fbKeySpec* spec, const void* base, char* buf, size_t size) {
    const char* field = (const char*)base + spec->offset;
    int choice;
    switch (spec->kind) {
        case FB_KEY_NUMBER: {
            double v;
            memcpy(&v, field, sizeof v);
            fb_case_format_number(v, buf, size);
            return 1;
        }
        case FB_KEY_INT: {
            int v;
            memcpy(&v, field, sizeof v);
            snprintf(buf, size, "%d", v);
            return 1;
        }
        case FB_KEY_CHOICE:
            memcpy(&choice, field, sizeof choice);
            snprintf(buf, size, "%s", spec->choices[choice]);
            return 1;
        case FB_KEY_TEXT:
            quote_text(field, buf, size);
            return 1;
        case FB_KEY_SPECIAL:
            return spec->special->format(spec, base, buf, size);
        case FB_KEY_TABLE: {
            /* A table inside a list's item (bridge.deck_models[i].swe): a flow mapping of its
             * keys that apply. */
            char item[512];
            size_t n = (size_t)snprintf(buf, size, "{");
            int first = 1;
            for (int j = 0; j < spec->table->key_count && n < size; j++) {
                const fbKeySpec* s = &spec->table->keys[j];
                if ((s->applies != NULL && !s->applies(field)) ||
                    !format_value(s, field, item, sizeof item)) {
                    continue;
                }
                n += (size_t)snprintf(buf + n, size - n, "%s%s: %s", first ? "" : ", ", s->name,
                                      item);
                first = 0;
            }
            if (n < size) {
                snprintf(buf + n, size - n, "}");
            }
            return 1;
        }
        case FB_KEY_LIST:
            break;
    }
    return 0;
}

/* The comment of a scalar key: "unit, meaning; allowed values; default X", without the meaning
 * if `with_help` is 0. */
static void key_comment(const fbKeySpec* spec, const void* default_base, int with_help, char* buf,
                        size_t size) {
    char range[96] = "", def[96] = "";
    size_t n = 0;

    /* Unit and meaning (a multi-line help is written above the key instead). */
    buf[0] = '\0';
    if (spec->unit != NULL) {
        n += (size_t)snprintf(buf + n, size - n, "%s", spec->unit);
    }
    if (with_help && spec->help != NULL && strchr(spec->help, '\n') == NULL && n < size) {
        n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", spec->help);
    }

    /* Allowed values. */
    switch (spec->kind) {
        case FB_KEY_NUMBER:
        case FB_KEY_INT:
            fb_case_range_text(spec, range, sizeof range);
            break;
        case FB_KEY_CHOICE:
            for (int i = 0; i < spec->choice_count; i++) {
                size_t r = strlen(range);
                snprintf(range + r, sizeof range - r, "%s%s", i ? " | " : "", spec->choices[i]);
            }
            break;
        case FB_KEY_SPECIAL:
            snprintf(range, sizeof range, "%s", spec->special->range_text);
            break;
        case FB_KEY_TEXT:
        case FB_KEY_TABLE:
        case FB_KEY_LIST:
            break;
    }
    if (range[0] != '\0' && n < size) {
        n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? "; " : "", range);
    }

    /* The default, from the embedded default case (none for the name: it is the file's; none
     * for long vectors and matrices, whose default would not fit a comment line: the default
     * case written by freeboard init shows them as values). */
    if (default_base != NULL && spec->kind != FB_KEY_TEXT &&
        (spec->applies == NULL || spec->applies(default_base)) &&
        format_value(spec, default_base, def, sizeof def) && n < size &&
        (spec->kind != FB_KEY_SPECIAL || strlen(def) <= 24)) {
        snprintf(buf + n, size - n, "%sdefault %s", n ? "; " : "", def);
    }
}

/* Writes the keys of a table at `indent`. `default_base` is the same struct in the default
 * case, for the comments (NULL when there is none, as for list items). */
static void write_table(caseWriter* w, const fbKeyTable* table, const void* base,
                        const void* default_base, int indent) {
    char value[8192], comment[512];  /* a value: up to 256 force stations */
    const char* last_applies = NULL; /* the condition of the keys just written commented out */

    for (int k = 0; k < table->key_count; k++) {
        const fbKeySpec* spec = &table->keys[k];
        const char* field = (const char*)base + spec->offset;
        const char* default_field =
            default_base != NULL ? (const char*)default_base + spec->offset : NULL;
        if (spec->omit != NULL && spec->omit(base)) {
            continue;
        }
        /* A key that does not apply: left out, or with comments written commented out with
         * what it applies to. */
        int was_commented = w->commented;
        if (spec->applies != NULL && !spec->applies(base)) {
            if (!w->comments) {
                continue;
            }
            if (!w->commented && spec->applies_text != NULL &&
                (last_applies == NULL || strcmp(last_applies, spec->applies_text) != 0)) {
                fprintf(w->stream, "%*s# (with %s:)\n", indent, "", spec->applies_text);
            }
            last_applies = w->commented ? last_applies : spec->applies_text;
            w->commented = 1;
        } else {
            last_applies = NULL;
        }
        switch (spec->kind) {
            case FB_KEY_TABLE:
                /* A section: a blank line, its description, the key and its keys. */
                if (w->comments) {
                    fputc('\n', w->stream);
                    write_comment_lines(w, indent, spec->table->help);
                }
                fprintf(w->stream, "%*s%s%s:\n", indent, "", w->commented ? "# " : "", spec->name);
                write_table(w, spec->table, field, default_field, indent + 2);
                break;
            case FB_KEY_LIST: {
                /* A block sequence of flow mappings, one item a line. */
                int count;
                memcpy(&count, (const char*)base + spec->count_offset, sizeof count);
                if (w->comments) {
                    write_comment_lines(w, indent, spec->help);
                }
                fprintf(w->stream, "%*s%s%s:%s\n", indent, "", w->commented ? "# " : "", spec->name,
                        count ? "" : " []");
                for (int i = 0; i < count; i++) {
                    fbCaseItem staging;
                    const void* item = field + (size_t)i * spec->stride;
                    const fbKeyTable* sub = spec->table;
                    if (spec->item_get != NULL) {
                        spec->item_get(base, i, staging.bytes);
                        item = staging.bytes;
                    }
                    fprintf(w->stream, "%*s%s- {", indent + 2, "", w->commented ? "# " : "");
                    int first = 1;
                    for (int j = 0; j < sub->key_count; j++) {
                        const fbKeySpec* s = &sub->keys[j];
                        if ((s->applies != NULL && !s->applies(item)) ||
                            !format_value(s, item, value, sizeof value)) {
                            continue;
                        }
                        fprintf(w->stream, "%s%s: %s", first ? "" : ", ", s->name, value);
                        first = 0;
                    }
                    fprintf(w->stream, "}\n");
                }
                break;
            }
            default:
                /* A scalar key with its comment (an absent value, commented out, as what it
                 * takes: "# wamit: <a file path>"). */
                if (!format_value(spec, base, value, sizeof value)) {
                    if (!w->comments || spec->kind != FB_KEY_SPECIAL) {
                        break;
                    }
                    snprintf(value, sizeof value, "%s",
                             strcmp(spec->special->range_text, "a file path") == 0 ? "<a file path>"
                                                                                   : "[...]");
                    w->commented = 1;
                }
                /* The meaning goes above the key when the line would be too long, and the rest
                 * of the comment too when even that does not fit beside the value. */
                key_comment(spec, default_base, 1, comment, sizeof comment);
                size_t start = (size_t)indent + (w->commented ? 2 : 0) + strlen(spec->name) + 2 +
                               strlen(value) + 2;
                if (start < COMMENT_COLUMN) {
                    start = COMMENT_COLUMN;
                }
                if (w->comments && spec->help != NULL &&
                    (strchr(spec->help, '\n') != NULL ||
                     start + 2 + strlen(comment) > LINE_WIDTH)) {
                    write_comment_lines(w, indent, spec->help);
                    key_comment(spec, default_base, 0, comment, sizeof comment);
                }
                if (w->comments && comment[0] != '\0' && start + 2 + strlen(comment) > LINE_WIDTH) {
                    write_comment_lines(w, indent, comment);
                    comment[0] = '\0';
                }
                /* Allowed values too long for the line (waves.spectrum): above it as well. */
                if (w->comments && COMMENT_COLUMN + 2 + strlen(comment) > LINE_WIDTH) {
                    write_comment_lines(w, indent, comment);
                    comment[0] = '\0';
                }
                /* In a commented file a text still at its default (the case name) is left
                 * commented out, so that it defaults to the name of the file it is saved as. */
                if (w->comments && !w->commented && spec->kind == FB_KEY_TEXT &&
                    default_field != NULL && strcmp(field, default_field) == 0) {
                    char key[80];
                    snprintf(key, sizeof key, "# %s", spec->name);
                    write_line(w, indent, key, value, comment);
                    break;
                }
                write_line(w, indent, spec->name, value, comment);
                break;
        }
        w->commented = was_commented;
    }
}

fbStatus fb_case_write(FILE* stream, const fbCaseDef* def, int comments) {
    caseWriter w = {stream, comments != 0, 0};
    fbCaseDef defaults = fb_case_def_default();
    assert(stream != NULL && def != NULL);

    /* Nothing is written for a case the loader would refuse. */
    if (fb_case_validate(def, NULL, 0) != FB_OK) {
        return FB_ERR_INVALID;
    }

    /* What the file is. */
    if (w.comments) {
        write_comment_lines(&w, 0,
                            "freeboard case file: one study of water on the deck of a pontoon.\n"
                            "Every key may be left out and then takes the default shown. Units are "
                            "SI; headings in degrees.\n"
                            "Frame: x across the pontoon (beam), y along it (length), z up, "
                            "origin at the plan centre.");
        fputc('\n', stream);
    }
    write_table(&w, fb_case_schema(), def, &defaults, 0);

    if (fflush(stream) != 0 || ferror(stream)) {
        return FB_ERR_IO;
    }
    return FB_OK;
}
