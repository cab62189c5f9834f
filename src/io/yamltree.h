/* A small tree of YAML nodes read with libyaml (private to the library).
 *
 * The tree keeps what a loader needs to give precise messages: the kind of each node, its text
 * and where it starts in the file (1-based line and column). Anchors and aliases, and more than
 * one document, are refused: case files have no use for them and an alias can make a tree
 * exponentially large.
 */
#ifndef FREEBOARD_YAMLTREE_H
#define FREEBOARD_YAMLTREE_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/status.h>

/** Deepest nesting of sequences and mappings accepted. */
#define FB_YAML_MAX_DEPTH 64

/** Kind of a node. */
typedef enum fbYamlKind {
    FB_YAML_SCALAR = 0,   /**< a piece of text: `5.0`, `circtangle`, `"quoted"` */
    FB_YAML_SEQUENCE = 1, /**< `[a, b]` or a block of `- a` lines */
    FB_YAML_MAPPING = 2   /**< `{k: v}` or a block of `k: v` lines */
} fbYamlKind;

/** One node of the tree. */
typedef struct fbYamlNode {
    fbYamlKind kind;
    int line;      /* 1-based line of the node's first character */
    int column;    /* 1-based column of the node's first character */
    char* text;    /* scalar: its text, zero-terminated (may hold zeros: use `length`); else NULL */
    size_t length; /* scalar: bytes in `text` */
    int plain;     /* scalar: 1 if written without quotes (and not a `|` or `>` block) */
    size_t count;  /* sequence: items; mapping: key-value pairs; scalar: 0 */
    struct fbYamlNode** children; /* sequence: count items; mapping: key 0, value 0, key 1, ... */
    size_t filled;                /* entries of `children` in use */
    size_t capacity;              /* entries of `children` allocated */
} fbYamlNode;

/** Parses one YAML document from `text` (`length` bytes, need not be zero-terminated). On
 * success *root is the document's top node, or NULL when the text holds no document (empty or
 * only comments); the caller frees it with fb_yaml_free. On failure returns FB_ERR_PARSE (or
 * FB_ERR_NOMEM) with "name:line:column: sentence" in msg and sets *root to NULL. */
fbStatus fb_yaml_parse(const char* text, size_t length, const char* name, fbYamlNode** root,
                       char* msg, size_t msg_size);

/** Frees a tree made by fb_yaml_parse. NULL is allowed. */
void fb_yaml_free(fbYamlNode* node);

/** Item i of a sequence. */
const fbYamlNode* fb_yaml_item(const fbYamlNode* sequence, size_t i);

/** Key and value of pair i of a mapping. */
const fbYamlNode* fb_yaml_key(const fbYamlNode* mapping, size_t i);
const fbYamlNode* fb_yaml_value(const fbYamlNode* mapping, size_t i);

/** The first pair of a mapping whose key is the scalar `key`: returns its value and stores the
 * key node in *key_node (may be NULL); NULL if there is no such key or `mapping` is not one. */
const fbYamlNode* fb_yaml_find(const fbYamlNode* mapping, const char* key,
                               const fbYamlNode** key_node);

/** Refuses a key given twice in any mapping of the tree under `node` (NULL allowed), as the case
 * loader does: FB_ERR_PARSE with "file:line:column: PATH: duplicate key (first given at line
 * N)" in msg, at the second one, PATH the keys down to it joined by dots. The first pair of
 * keys repeated in file order is reported. FB_ERR_NOMEM without memory for the check. */
fbStatus fb_yaml_unique_keys(const fbYamlNode* node, const char* file, char* msg, size_t msg_size);

/** fb_yaml_parse, then fb_yaml_unique_keys on the document: *root NULL (and nothing to free)
 * on either's failure. */
fbStatus fb_yaml_parse_unique(const char* text, size_t length, const char* name, fbYamlNode** root,
                              char* msg, size_t msg_size);

/** 1 if the node is YAML's null: an empty plain scalar, `~` or `null`. */
int fb_yaml_is_null(const fbYamlNode* node);

/** Reads a plain scalar as a finite number: the whole text must be read by strtod. Returns
 * FB_ERR_PARSE otherwise (*value unchanged). */
fbStatus fb_yaml_double(const fbYamlNode* node, double* value);

/** Reads a plain scalar as a decimal integer that fits an int. Returns FB_ERR_PARSE otherwise
 * (*value unchanged). */
fbStatus fb_yaml_int(const fbYamlNode* node, int* value);

/** The text of a scalar (quoted or not) without embedded zero bytes; NULL otherwise. */
const char* fb_yaml_string(const fbYamlNode* node);

/** Describes a node for a message, as it would follow "got": "a mapping", "a sequence",
 * "nothing", "the text '5.0m'", "the quoted text '5'" (long text is shortened). Returns buf. */
const char* fb_yaml_describe(const fbYamlNode* node, char* buf, size_t size);

/* A number of a mapping by key, JSON's null as NaN; FB_ERR_PARSE when absent or not a number
 * (the summaries' reader). */
fbStatus fb_yaml_number(const fbYamlNode* map, const char* key, double* v);

/* JSON output: a number with 17 significant digits (not finite: null), a string with its quotes
 * and escapes (the summaries' writers). */
void fb_json_number(FILE* f, double v);
void fb_json_string(FILE* f, const char* s);

#endif
