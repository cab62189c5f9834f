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
#include <stdlib.h>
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
            fb_case_special_range_text(spec, range, sizeof range);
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

/* ---------------------------------------------------------------------------------------------
 * The key table of docs/cli.md
 */

/* Writes `text` as one table cell: lines joined by spaces, an indented line (an example, "  -
 * {x: 1}") as code, '|' escaped. */
static void write_cell(FILE* stream, const char* text) {
    const char* c = text;
    while (c != NULL && *c != '\0') {
        const char* end = strchr(c, '\n');
        size_t n = end != NULL ? (size_t)(end - c) : strlen(c);
        int code = n > 2 && c[0] == ' ' && c[1] == ' ';
        if (c != text) {
            fputc(' ', stream);
        }
        if (code) {
            c += 2;
            n -= 2;
            fputc('`', stream);
        }
        for (size_t i = 0; i < n; i++) {
            if (c[i] == '|') {
                fputs("\\|", stream);
            } else {
                fputc(c[i], stream);
            }
        }
        if (code) {
            fputc('`', stream);
        }
        c += n;
        if (*c == '\n') {
            c++;
        }
    }
}

/* The default of a number for the table: its text as the writer gives it, or, when that takes
 * more than 8 digits (a product of the estimates, 21312059999999.996), six significant digits
 * marked as rounded. */
static void default_number(double v, char* buf, size_t size) {
    char exact[64];
    fb_case_format_number(v, exact, sizeof exact);
    int digits = 0;
    for (const char* c = exact; *c != '\0' && *c != 'e'; c++) {
        digits += *c >= '0' && *c <= '9';
    }
    if (digits > 8) {
        snprintf(buf, size, "~%.6g", v);
    } else {
        snprintf(buf, size, "%s", exact);
    }
}

/* Writes the allowed values of a key into buf (empty when the schema states none). */
static void key_range_cell(const fbKeySpec* spec, char* buf, size_t size) {
    size_t n = 0;
    buf[0] = '\0';
    switch (spec->kind) {
        case FB_KEY_NUMBER:
        case FB_KEY_INT:
            fb_case_range_text(spec, buf, size);
            break;
        case FB_KEY_CHOICE:
            for (int i = 0; i < spec->choice_count && n < size; i++) {
                int k = snprintf(buf + n, size - n, "%s`%s`", i ? ", " : "", spec->choices[i]);
                n += k > 0 ? (size_t)k : 0;
            }
            break;
        case FB_KEY_SPECIAL:
            /* A vector (the one special without a text): its length and its items' range. */
            if (spec->special->range_text[0] == '\0' && spec->max_count > 0) {
                char each[96];
                fb_case_range_text(spec, each, sizeof each);
                snprintf(buf, size, "%d numbers%s%s", spec->max_count,
                         strcmp(each, "any value") == 0 ? "" : ", each ",
                         strcmp(each, "any value") == 0 ? "" : each);
            } else {
                fb_case_special_range_text(spec, buf, size);
            }
            break;
        case FB_KEY_TEXT:
            snprintf(buf, size, "text of 1 to %zu characters", spec->text_size - 1);
            break;
        case FB_KEY_LIST:
            snprintf(buf, size, "up to %d items", spec->max_count);
            break;
        case FB_KEY_TABLE:
            break;
    }
}

/* Writes one row per key of `table` (the struct at `defaults` holding its defaults, NULL for
 * none), keys named `prefix` + name; a table's keys follow as rows of their own. */
static void write_key_rows(FILE* stream, const fbKeyTable* table, const void* defaults,
                           const char* prefix, int in_item) {
    char path[160], range[512], def[8192];
    for (int k = 0; k < table->key_count; k++) {
        const fbKeySpec* spec = &table->keys[k];
        const void* field = defaults != NULL ? (const char*)defaults + spec->offset : NULL;
        snprintf(path, sizeof path, "%s%s", prefix, spec->name);
        if (spec->kind == FB_KEY_TABLE) {
            char sub[176];
            snprintf(sub, sizeof sub, "%s.", path);
            write_key_rows(stream, spec->table, field, sub, in_item);
            continue;
        }
        key_range_cell(spec, range, sizeof range);
        def[0] = '\0';
        if (in_item && spec->required) {
            snprintf(def, sizeof def, "required");
        } else if (spec->kind == FB_KEY_LIST) {
            snprintf(def, sizeof def, "[]");
        } else if (spec->kind == FB_KEY_NUMBER && defaults != NULL) {
            double v;
            memcpy(&v, field, sizeof v);
            default_number(v, def, sizeof def);
        } else if (defaults != NULL && !format_value(spec, defaults, def, sizeof def)) {
            snprintf(def, sizeof def, "absent");
        }
        fprintf(stream, "| `%s` | ", path);
        write_cell(stream, spec->unit);
        fputs(" | ", stream);
        write_cell(stream, range);
        fputs(" | ", stream);
        if (strcmp(def, "required") == 0 || strcmp(def, "absent") == 0) {
            fputs(def, stream);
        } else if (def[0] != '\0') {
            fputc('`', stream);
            write_cell(stream, def);
            fputc('`', stream);
        }
        fputs(" | ", stream);
        write_cell(stream, spec->help);
        if (spec->required && !in_item && spec->applies_text != NULL) {
            fputs(" (required with ", stream);
            write_cell(stream, spec->applies_text);
            fputc(')', stream);
        } else if (spec->required && !in_item) {
            fprintf(stream, " (required when `%.*s` is given)", (int)strlen(prefix) - 1, prefix);
        } else if (spec->applies_text != NULL) {
            fputs(" (only with ", stream);
            write_cell(stream, spec->applies_text);
            fputc(')', stream);
        }
        fputs(" |\n", stream);
        /* A list's items: their keys as rows "list[].key", defaults those of a new item. */
        if (spec->kind == FB_KEY_LIST) {
            void* item = calloc(1, spec->stride);
            if (item != NULL && spec->item_init != NULL) {
                spec->item_init(item);
            }
            char sub[176];
            snprintf(sub, sizeof sub, "%s[].", path);
            write_key_rows(stream, spec->table, item, sub, 1);
            free(item);
        }
    }
}

fbStatus fb_case_write_key_table(FILE* stream) {
    fbCaseDef defaults = fb_case_def_default();
    assert(stream != NULL);
    fputs("| key | unit | range | default | meaning |\n|---|---|---|---|---|\n", stream);
    write_key_rows(stream, fb_case_schema(), &defaults, "", 0);
    if (fflush(stream) != 0 || ferror(stream)) {
        return FB_ERR_IO;
    }
    return FB_OK;
}
