/* A tree of YAML nodes built from libyaml's event stream (see yamltree.h). */
#include "yamltree.h"

#include "internal.h"

#include "textfile.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

/* Writes "name:line:column: sentence" into msg (which may be NULL). */
static void set_error(char* msg, size_t msg_size, const char* name, size_t line, size_t column,
                      const char* fmt, ...) {
    if (msg == NULL || msg_size == 0) {
        return;
    }
    int n = snprintf(msg, msg_size, "%s:%zu:%zu: ", name, line, column);
    if (n < 0 || (size_t)n >= msg_size) {
        return;
    }
    va_list args;
    va_start(args, fmt);
    vsnprintf(msg + n, msg_size - (size_t)n, fmt, args);
    va_end(args);
}

/* A new node of `kind` starting at libyaml's 0-based mark; NULL if out of memory. */
static fbYamlNode* node_new(fbYamlKind kind, yaml_mark_t mark) {
    fbYamlNode* node = calloc(1, sizeof *node);
    if (node == NULL) {
        return NULL;
    }
    node->kind = kind;
    node->line = mark.line < INT_MAX ? (int)mark.line + 1 : INT_MAX;
    node->column = mark.column < INT_MAX ? (int)mark.column + 1 : INT_MAX;
    return node;
}

/* Appends a child to a sequence or mapping; returns 0 if out of memory. */
static int node_append(fbYamlNode* parent, fbYamlNode* child) {
    /* Grow the array of children by doubling. */
    if (parent->filled == parent->capacity) {
        size_t capacity = parent->capacity ? 2 * parent->capacity : 8;
        fbYamlNode** children = realloc(parent->children, capacity * sizeof *children);
        if (children == NULL) {
            return 0;
        }
        parent->children = children;
        parent->capacity = capacity;
    }

    /* A mapping holds key, value, key, value...: a pair counts once its value arrives. */
    parent->children[parent->filled++] = child;
    parent->count = parent->kind == FB_YAML_MAPPING ? parent->filled / 2 : parent->filled;
    return 1;
}

void fb_yaml_free(fbYamlNode* node) {
    if (node == NULL) {
        return;
    }
    /* Children, including a key still waiting for its value. */
    for (size_t i = 0; i < node->filled; i++) {
        fb_yaml_free(node->children[i]);
    }
    free(node->children);
    free(node->text);
    free(node);
}

/* Line and column (1-based) of byte `offset` of text, for libyaml's reader errors. */
static void offset_to_mark(const char* text, size_t length, size_t offset, size_t* line,
                           size_t* column) {
    *line = 1;
    *column = 1;
    for (size_t i = 0; i < offset && i < length; i++) {
        if (text[i] == '\n') {
            ++*line;
            *column = 1;
        } else {
            ++*column;
        }
    }
}

/* Turns libyaml's error into a message; returns the status. */
static fbStatus parser_error(const yaml_parser_t* parser, const char* text, size_t length,
                             const char* name, char* msg, size_t msg_size) {
    const char* problem = parser->problem ? parser->problem : "unknown error";
    size_t line = parser->problem_mark.line + 1;
    size_t column = parser->problem_mark.column + 1;

    /* Out of memory. */
    if (parser->error == YAML_MEMORY_ERROR) {
        set_error(msg, msg_size, name, line, column, "out of memory while reading YAML");
        return FB_ERR_NOMEM;
    }

    /* The reader (bad UTF-8, control characters) gives a byte offset, not a mark. */
    if (parser->error == YAML_READER_ERROR) {
        offset_to_mark(text, length, parser->problem_offset, &line, &column);
        set_error(msg, msg_size, name, line, column, "not valid YAML text: %s", problem);
        return FB_ERR_PARSE;
    }

    /* Scanner and parser errors, with the construct being read when it went wrong, and what
     * to do about a tab (libyaml's words do not say). */
    size_t at = parser->problem_mark.index;
    const char* tab = (at < length && text[at] == '\t') || strstr(problem, "tab") != NULL
                          ? "; YAML indents with spaces, not tabs: replace the tab by spaces"
                          : "";
    if (parser->context != NULL) {
        set_error(msg, msg_size, name, line, column, "YAML syntax error: %s (%s at line %zu)%s",
                  problem, parser->context, (size_t)parser->context_mark.line + 1, tab);
    } else {
        set_error(msg, msg_size, name, line, column, "YAML syntax error: %s%s", problem, tab);
    }
    return FB_ERR_PARSE;
}

fbStatus fb_yaml_parse(const char* text, size_t length, const char* name, fbYamlNode** root,
                       char* msg, size_t msg_size) {
    yaml_parser_t parser;
    yaml_event_t event;
    fbYamlNode* stack[FB_YAML_MAX_DEPTH];
    int depth = 0;
    int documents = 0;
    int done = 0;
    fbStatus status = FB_OK;
    fbYamlNode* top = NULL;

    *root = NULL;
    if (name == NULL) {
        name = "(string)";
    }
    if (!yaml_parser_initialize(&parser)) {
        set_error(msg, msg_size, name, 1, 1, "out of memory while reading YAML");
        return FB_ERR_NOMEM;
    }
    yaml_parser_set_input_string(&parser, (const unsigned char*)(text ? text : ""),
                                 text ? length : 0);

    /* Build the tree event by event; `stack` holds the open sequences and mappings. */
    while (!done && status == FB_OK) {
        if (!yaml_parser_parse(&parser, &event)) {
            status = parser_error(&parser, text, length, name, msg, msg_size);
            break;
        }
        size_t line = event.start_mark.line + 1;
        size_t column = event.start_mark.column + 1;
        fbYamlNode* node = NULL;

        switch (event.type) {
            case YAML_STREAM_END_EVENT:
                done = 1;
                break;
            case YAML_DOCUMENT_START_EVENT:
                /* One document per file. */
                if (++documents > 1) {
                    set_error(msg, msg_size, name, line, column,
                              "a second YAML document ('---') starts here; a case file holds one");
                    status = FB_ERR_PARSE;
                }
                break;
            case YAML_ALIAS_EVENT:
                set_error(msg, msg_size, name, line, column,
                          "aliases (*%s) are not supported in case files; write the value out",
                          (const char*)event.data.alias.anchor);
                status = FB_ERR_PARSE;
                break;
            case YAML_SCALAR_EVENT:
            case YAML_SEQUENCE_START_EVENT:
            case YAML_MAPPING_START_EVENT:
                /* A new node, attached at once so that freeing the root frees it. */
                if (event.type == YAML_SCALAR_EVENT) {
                    node = node_new(FB_YAML_SCALAR, event.start_mark);
                    if (node != NULL) {
                        node->length = event.data.scalar.length;
                        /* A tag other than YAML's own int and float (!!str 1.5) makes the
                         * scalar a text, as quotes do. */
                        const char* tag = (const char*)event.data.scalar.tag;
                        node->plain = event.data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
                                      (tag == NULL || strcmp(tag, YAML_INT_TAG) == 0 ||
                                       strcmp(tag, YAML_FLOAT_TAG) == 0);
                        node->text = malloc(node->length + 1);
                        if (node->text != NULL) {
                            memcpy(node->text, event.data.scalar.value, node->length);
                            node->text[node->length] = '\0';
                        }
                    }
                } else {
                    node = node_new(event.type == YAML_SEQUENCE_START_EVENT ? FB_YAML_SEQUENCE
                                                                            : FB_YAML_MAPPING,
                                    event.start_mark);
                }
                if (node == NULL || (node->kind == FB_YAML_SCALAR && node->text == NULL) ||
                    (depth > 0 && !node_append(stack[depth - 1], node))) {
                    fb_yaml_free(node);
                    set_error(msg, msg_size, name, line, column,
                              "out of memory while reading YAML");
                    status = FB_ERR_NOMEM;
                    break;
                }
                if (depth == 0) {
                    top = node;
                }
                /* Sequences and mappings stay open until their end event. */
                if (node->kind != FB_YAML_SCALAR) {
                    if (depth == FB_YAML_MAX_DEPTH) {
                        set_error(msg, msg_size, name, line, column, "nested deeper than %d levels",
                                  FB_YAML_MAX_DEPTH);
                        status = FB_ERR_PARSE;
                        break;
                    }
                    stack[depth++] = node;
                }
                break;
            case YAML_SEQUENCE_END_EVENT:
            case YAML_MAPPING_END_EVENT:
                if (depth > 0) {
                    depth--;
                }
                break;
            default:
                break;
        }
        yaml_event_delete(&event);
    }
    yaml_parser_delete(&parser);

    if (status != FB_OK) {
        fb_yaml_free(top);
        return status;
    }
    *root = top;
    return FB_OK;
}

const fbYamlNode* fb_yaml_item(const fbYamlNode* sequence, size_t i) {
    return sequence->children[i];
}

const fbYamlNode* fb_yaml_key(const fbYamlNode* mapping, size_t i) {
    return mapping->children[2 * i];
}

const fbYamlNode* fb_yaml_value(const fbYamlNode* mapping, size_t i) {
    return mapping->children[2 * i + 1];
}

const fbYamlNode* fb_yaml_find(const fbYamlNode* mapping, const char* key,
                               const fbYamlNode** key_node) {
    if (mapping == NULL || mapping->kind != FB_YAML_MAPPING) {
        return NULL;
    }
    for (size_t i = 0; i < mapping->count; i++) {
        const char* text = fb_yaml_string(fb_yaml_key(mapping, i));
        if (text != NULL && strcmp(text, key) == 0) {
            if (key_node != NULL) {
                *key_node = fb_yaml_key(mapping, i);
            }
            return fb_yaml_value(mapping, i);
        }
    }
    return NULL;
}

/* A key of a mapping and its pair's index, for sorting the keys. */
typedef struct KeyAt {
    const fbYamlNode* key;
    size_t index;
} KeyAt;

/* 1 when two scalar keys have the same text. */
static int same_text(const fbYamlNode* x, const fbYamlNode* y) {
    return x->length == y->length && memcmp(x->text, y->text, x->length) == 0;
}

/* Orders keys by their text, then by position. */
static int compare_keys(const void* a, const void* b) {
    const KeyAt *x = a, *y = b;
    size_t n = x->key->length < y->key->length ? x->key->length : y->key->length;
    int c = memcmp(x->key->text, y->key->text, n);
    if (c == 0 && x->key->length != y->key->length) {
        c = x->key->length < y->key->length ? -1 : 1;
    }
    return c != 0 ? c : (x->index < y->index ? -1 : x->index > y->index);
}

/* The first repeated scalar key of a mapping in file order (sorted, so that a mapping of many
 * keys costs n log n): stores the pair indices of its first and second occurrence and returns
 * 1, or 0 when every key is given once; -1 without memory. */
static int first_repeat(const fbYamlNode* mapping, size_t* first, size_t* second) {
    size_t count = 0;
    KeyAt* order = malloc((mapping->count ? mapping->count : 1) * sizeof *order);
    if (order == NULL) {
        return -1;
    }
    for (size_t i = 0; i < mapping->count; i++) {
        const fbYamlNode* key = fb_yaml_key(mapping, i);
        if (key->kind == FB_YAML_SCALAR) {
            order[count].key = key;
            order[count++].index = i;
        }
    }
    qsort(order, count, sizeof *order, compare_keys);
    int found = 0;
    for (size_t k = 0; k + 1 < count; k++) {
        int starts_group = k == 0 || !same_text(order[k - 1].key, order[k].key);
        if (starts_group && same_text(order[k].key, order[k + 1].key) &&
            (!found || order[k + 1].index < *second)) {
            *first = order[k].index;
            *second = order[k + 1].index;
            found = 1;
        }
    }
    free(order);
    return found;
}

/* fb_yaml_unique_keys below `node`, whose keys so far are `path` (len bytes used). */
static fbStatus unique_below(const fbYamlNode* node, char* path, size_t len, size_t cap,
                             const char* file, char* msg, size_t msg_size) {
    if (node == NULL || node->kind == FB_YAML_SCALAR) {
        return FB_OK;
    }
    if (node->kind == FB_YAML_SEQUENCE) {
        for (size_t i = 0; i < node->count; i++) {
            fbStatus st = unique_below(fb_yaml_item(node, i), path, len, cap, file, msg, msg_size);
            if (st != FB_OK) {
                return st;
            }
        }
        return FB_OK;
    }

    /* This mapping's keys, then each value under its key's path. */
    size_t first = 0, second = 0;
    int repeat = first_repeat(node, &first, &second);
    if (repeat < 0) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "%s: out of memory checking for repeated keys",
                       file);
    }
    if (repeat) {
        const fbYamlNode *a = fb_yaml_key(node, first), *b = fb_yaml_key(node, second);
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "%s:%d:%d: %.*s%s%.80s: duplicate key (first given at line %d)",
                     file, b->line, b->column, (int)len, path, len ? "." : "", b->text, a->line);
        }
        return FB_ERR_PARSE;
    }
    for (size_t i = 0; i < node->count; i++) {
        const fbYamlNode* key = fb_yaml_key(node, i);
        size_t n = len;
        if (key->kind == FB_YAML_SCALAR) {
            int w = snprintf(path + len, cap - len, "%s%s", len ? "." : "", key->text);
            n = w > 0 && (size_t)w < cap - len ? len + (size_t)w : len;
        }
        fbStatus st = unique_below(fb_yaml_value(node, i), path, n, cap, file, msg, msg_size);
        path[len] = '\0';
        if (st != FB_OK) {
            return st;
        }
    }
    return FB_OK;
}

fbStatus fb_yaml_unique_keys(const fbYamlNode* node, const char* file, char* msg, size_t msg_size) {
    char path[512] = "";
    return unique_below(node, path, 0, sizeof path, file, msg, msg_size);
}

fbStatus fb_yaml_parse_unique(const char* text, size_t length, const char* name, fbYamlNode** root,
                              char* msg, size_t msg_size) {
    fbStatus st = fb_yaml_parse(text, length, name, root, msg, msg_size);
    if (st == FB_OK) {
        st = fb_yaml_unique_keys(*root, name, msg, msg_size);
    }
    if (st != FB_OK) {
        fb_yaml_free(*root);
        *root = NULL;
    }
    return st;
}

int fb_yaml_is_null(const fbYamlNode* node) {
    if (node == NULL || node->kind != FB_YAML_SCALAR || !node->plain) {
        return 0;
    }
    return node->length == 0 || strcmp(node->text, "~") == 0 || strcmp(node->text, "null") == 0 ||
           strcmp(node->text, "Null") == 0 || strcmp(node->text, "NULL") == 0;
}

/* 1 if the node is a plain scalar whose text is non-empty, has no zero bytes and starts with a
 * character that can begin a number (strtod and strtol would skip leading spaces). */
static int number_like(const fbYamlNode* node) {
    if (node == NULL || node->kind != FB_YAML_SCALAR || !node->plain || node->length == 0 ||
        strlen(node->text) != node->length) {
        return 0;
    }
    char c = node->text[0];
    return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.';
}

fbStatus fb_yaml_double(const fbYamlNode* node, double* value) {
    if (!number_like(node)) {
        return FB_ERR_PARSE;
    }
    if (!fb_text_decimal(node->text, node->length)) {
        return FB_ERR_PARSE; /* not 0x1, inf or nan */
    }
    char* end = NULL;
    errno = 0;
    double v = strtod(node->text, &end);
    if (end != node->text + node->length || !isfinite(v) || (errno == ERANGE && v != 0.0)) {
        return FB_ERR_PARSE;
    }
    *value = v;
    return FB_OK;
}

fbStatus fb_yaml_int(const fbYamlNode* node, int* value) {
    if (!number_like(node)) {
        return FB_ERR_PARSE;
    }
    char* end = NULL;
    errno = 0;
    long v = strtol(node->text, &end, 10);
    if (end != node->text + node->length || errno == ERANGE || v < INT_MIN || v > INT_MAX) {
        return FB_ERR_PARSE;
    }
    *value = (int)v;
    return FB_OK;
}

const char* fb_yaml_string(const fbYamlNode* node) {
    if (node == NULL || node->kind != FB_YAML_SCALAR || strlen(node->text) != node->length) {
        return NULL;
    }
    return node->text;
}

const char* fb_yaml_describe(const fbYamlNode* node, char* buf, size_t size) {
    if (size == 0) {
        return buf;
    }
    if (node == NULL || fb_yaml_is_null(node)) {
        snprintf(buf, size, "nothing");
    } else if (node->kind == FB_YAML_MAPPING) {
        snprintf(buf, size, "a mapping");
    } else if (node->kind == FB_YAML_SEQUENCE) {
        snprintf(buf, size, "a sequence");
    } else {
        /* Text, shortened to 40 bytes, stopping at a line break or zero byte. */
        size_t n = strcspn(node->text, "\r\n");
        const char* more = n > 40 || n < node->length ? "..." : "";
        snprintf(buf, size, "the %stext '%.*s%s'", node->plain ? "" : "quoted ",
                 (int)(n > 40 ? 40 : n), node->text, more);
    }
    return buf;
}

fbStatus fb_yaml_number(const fbYamlNode* map, const char* key, double* v) {
    const fbYamlNode* node = map ? fb_yaml_find(map, key, NULL) : NULL;
    if (!node) {
        return FB_ERR_PARSE;
    }
    if (fb_yaml_is_null(node)) {
        *v = NAN;
        return FB_OK;
    }
    return fb_yaml_double(node, v);
}

void fb_json_number(FILE* f, double v) {
    if (isfinite(v)) {
        fprintf(f, "%.17g", v);
    } else {
        fputs("null", f);
    }
}

void fb_json_string(FILE* f, const char* s) {
    fputc('"', f);
    for (; *s; ++s) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\') {
            fprintf(f, "\\%c", ch);
        } else if (ch < 0x20 || ch == 0x7f) { /* not printable for YAML, which reads it back */
            fprintf(f, "\\u%04x", ch);
        } else {
            fputc(ch, f);
        }
    }
    fputc('"', f);
}
