/* The schema of case files (private): every key as a row of a table.
 *
 * One set of tables (case_schema.c) drives the loader (case_read.c), fb_case_validate
 * (case_check.c) and the writer (case_write.c), so the three cannot drift. A later section (waves,
 * simulation...) is a new table and one row in the top-level table; a new key is one row.
 */
#ifndef FREEBOARD_CASE_SCHEMA_H
#define FREEBOARD_CASE_SCHEMA_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/case.h>

#include "range.h"
#include "yamltree.h"

/** How a key's value is stored and read. */
typedef enum fbKeyKind {
    FB_KEY_NUMBER, /**< double at `offset`, finite, inside `range` (range.h) */
    FB_KEY_INT,    /**< int at `offset`, inside `range` */
    FB_KEY_CHOICE, /**< enum (int-sized) at `offset`: index into `choices` */
    FB_KEY_TEXT,   /**< zero-terminated char array of `text_size` bytes at `offset` */
    FB_KEY_TABLE,  /**< a mapping read with `table` into the struct at `offset` */
    FB_KEY_LIST,   /**< a sequence of mappings read with `table` into an array at `offset` */
    FB_KEY_SPECIAL /**< read, formatted and checked by `special`'s functions */
} fbKeyKind;

typedef struct fbKeySpec fbKeySpec;
typedef struct fbKeyTable fbKeyTable;

/** Where a loader is, for messages (defined in case_private.h). */
typedef struct fbCaseReader fbCaseReader;

/** Functions of a key whose value does not fit one field (`nu: 1.8 | table`, `grid: [nx, ny]`). */
typedef struct fbKeySpecial {
    /* Reads `value` (given at `key`) into the struct at `base`; on failure reports and returns
     * the status. */
    fbStatus (*read)(fbCaseReader* reader, const fbKeySpec* spec, const fbYamlNode* key,
                     const fbYamlNode* value, void* base, const char* path);
    /* Writes the value's YAML text into buf; returns 0 if the key is not to be written. */
    int (*format)(const fbKeySpec* spec, const void* base, char* buf, size_t size);
    /* Checks the stored value (fb_case_validate); on failure writes "sentence" and the offending
     * key (relative to the table, e.g. "grid") and returns FB_ERR_INVALID. */
    fbStatus (*check)(const fbKeySpec* spec, const void* base, char* msg, size_t msg_size,
                      char* field, size_t field_size);
    /* the allowed values, for comments: "1 to 100000"; starting with ',' (", or auto"): what
     * is allowed besides the key's range, written after it ("> 0 and <= 100, or auto",
     * fb_case_special_range_text) */
    const char* range_text;
} fbKeySpecial;

/** One key. */
struct fbKeySpec {
    const char* name;           /* the key as written in the file */
    fbKeyKind kind;             /* how it is stored */
    size_t offset;              /* of the field in the table's struct */
    int required;               /* 1: must be given when its mapping is given (and it applies) */
    const char* unit;           /* unit symbol for comments, "m"; NULL when none */
    const char* unit_word;      /* unit in a sentence, "metres"; NULL when none */
    const char* help;           /* what the key is, for comments */
    fbRange range;              /* NUMBER and INT */
    const char* const* choices; /* CHOICE: names by enum value */
    int choice_count;
    size_t text_size;        /* TEXT: size of the char array */
    int file_name;           /* TEXT: 1 when the text names a file or folder of its own (the
                                case name: results/<name>/): no '/', not "." or ".." */
    const fbKeyTable* table; /* TABLE and LIST: the keys of the mapping (or of each item) */
    size_t count_offset;     /* LIST: offset of the int item count in the struct */
    size_t stride;           /* LIST: size of one item */
    int max_count;           /* LIST: most items */
    int (*applies)(const void* base); /* NULL, or 0 when the key has no meaning with the other
                                         values of its struct (a circle's width) */
    const char* applies_text;         /* why, when it does not apply: "only for a rectangle" */
    const fbKeySpecial* special;      /* SPECIAL */
    void (*item_init)(void* item);    /* LIST: fills a new item with its defaults before it is
                                         read (NULL: zeros) */
    /* LIST whose items are not one array in the struct (the bridge's zones: zone_end[] and
     * zones[] side by side): item i is copied out of the struct at `base` into an item of
     * `stride` bytes (at most FB_CASE_MAX_ITEM) by item_get, read, checked and written there,
     * and copied back by item_put. NULL, NULL: the items are the array at `offset`. */
    void (*item_get)(const void* base, int i, void* item);
    void (*item_put)(void* base, int i, const void* item);
    /* NULL, or 1 when the key's value is implied by the others (bridge.zones holding the one
     * section of bridge.girder): the writer leaves it out and the checks pass it by (its
     * values are checked through the key that gives them). A list's counterpart of a special's
     * format returning 0. */
    int (*omit)(const void* base);
};

/** Largest item of a LIST read through item_get and item_put [bytes]. */
#define FB_CASE_MAX_ITEM 512

/** Storage for one such item. */
typedef union fbCaseItem {
    max_align_t align;
    unsigned char bytes[FB_CASE_MAX_ITEM];
} fbCaseItem;

/** The keys of one mapping. */
struct fbKeyTable {
    const char* help; /* comment lines above the mapping; NULL for none */
    const fbKeySpec* keys;
    int key_count;
    const char* const* exclusive; /* NULL-terminated keys of which at most one may be given */
    /* Cross-field check of the whole struct (NULL for none), as fb_pontoon_validate: writes a
     * sentence and the offending key relative to the table ("beam", "columns[1]"). */
    fbStatus (*cross)(const void* base, char* msg, size_t msg_size, char* field, size_t field_size);
};

/** The top-level table: keys of fbCaseDef. */
const fbKeyTable* fb_case_schema(void);

/** Shortest decimal text of a finite number that strtod reads back exactly, with ".0" added to
 * whole numbers ("53.0", "14.9", "1e-300"). Returns buf. */
const char* fb_case_format_number(double value, char* buf, size_t size);

/** The allowed values of a NUMBER or INT key in words for comments: "> 0", "> 0 and <= 5",
 * "1 to 100000", "any value". Returns buf. */
const char* fb_case_range_text(const fbKeySpec* spec, char* buf, size_t size);

/** The allowed values of a SPECIAL key for comments: its range_text, or when that starts with
 * ',' the key's range in words followed by it ("> 0 and <= 100, or auto"). Returns buf. */
const char* fb_case_special_range_text(const fbKeySpec* spec, char* buf, size_t size);

/** Writes the key table of docs/cli.md from the schema (tests/tools/keys_table.c): a markdown
 * table, one row per key ("pontoon.length", list items as "pontoon.columns[].x") with its unit,
 * allowed values, default (fb_case_def_default; a list item's: a new item's) and meaning.
 * FB_ERR_IO if the stream fails. */
fbStatus fb_case_write_key_table(FILE* stream);

/** Sets one key of a case by its dotted path ("waves.seed", "model.alpha") from a YAML value
 * node, with the loader's tables, reading and checks (fb_case_set, sweep files). Messages are
 * "file:line:column: key: sentence" at `at` (the node standing for the value in its file), or
 * "key: sentence" when `file` is NULL. FB_ERR_PARSE: unknown key, a key that does not apply, a
 * mistyped value; FB_ERR_INVALID: out of range, inconsistent values. *def is unchanged on
 * failure. */
fbStatus fb_case_set_node(fbCaseDef* def, const char* dotted_key, const fbYamlNode* at,
                          const fbYamlNode* value, const char* file, char* msg, size_t msg_size);

#endif
