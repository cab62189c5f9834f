/* Sweep files: reading, the cases of the cartesian product, their names and groups (sweep.h). */
#include <freeboard/sweep.h>
#include "internal.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_schema.h"
#include "textfile.h"
#include "yamltree.h"

/** Longest key kept, and value text. */
#define KEY_MAX 96
#define TEXT_MAX 64

/** One value of one key of an axis: the node read by fb_case_set_node, where it stands. */
typedef struct SweepValue {
    const fbYamlNode* at;   /* node for messages */
    const fbYamlNode* node; /* the value */
    const char* file;       /* file for messages (the sweep file or a CSV) */
    char text[TEXT_MAX];    /* as text */
    double number;          /* as a number, NaN when not one */
} SweepValue;

typedef struct SweepAxis {
    char name[KEY_MAX];
    int key_count;
    char keys[FB_SWEEP_MAX_KEYS][KEY_MAX];
    int size;
    SweepValue* values; /* size x key_count, value-major */
} SweepAxis;

struct fbSweep {
    char* path; /* the sweep file */
    char* csv_path[FB_SWEEP_MAX_AXES];
    char* case_path;   /* base case file, or the sweep file */
    fbYamlNode* root;  /* the sweep file's tree (values point into it) */
    fbYamlNode** made; /* trees of values made from text (counts, CSV cells) */
    size_t made_count, made_capacity;
    fbCaseDef base;
    int axis_count;
    SweepAxis axes[FB_SWEEP_MAX_AXES];
    long cases;
    int seed_axis;
};

/* "file:line:column: sentence" into msg; returns status. */
static fbStatus fail(char* msg, size_t size, fbStatus status, const char* file, int line,
                     int column, const char* fmt, ...) {
    if (msg && size) {
        int n = snprintf(msg, size, "%s:%d:%d: ", file, line, column);
        if (n >= 0 && (size_t)n < size) {
            va_list ap;
            va_start(ap, fmt);
            vsnprintf(msg + n, size - (size_t)n, fmt, ap);
            va_end(ap);
        }
    }
    return status;
}

void fb_sweep_destroy(fbSweep* s) {
    if (!s) {
        return;
    }
    for (int a = 0; a < s->axis_count; ++a) {
        free(s->axes[a].values);
    }
    for (size_t i = 0; i < s->made_count; ++i) {
        fb_yaml_free(s->made[i]);
    }
    for (int a = 0; a < FB_SWEEP_MAX_AXES; ++a) {
        free(s->csv_path[a]);
    }
    free(s->made);
    fb_yaml_free(s->root);
    free(s->case_path);
    free(s->path);
    free(s);
}

static char* dup_text(const char* t) {
    size_t n = strlen(t) + 1;
    char* d = malloc(n);
    if (d) {
        memcpy(d, t, n);
    }
    return d;
}

/* A path relative to the sweep file's directory (absolute paths as given). */
static char* relative_to(const char* file, const char* rel) {
    const char* slash = strrchr(file, '/');
    if (rel[0] == '/' || !slash) {
        return dup_text(rel);
    }
    size_t n = (size_t)(slash - file) + 1 + strlen(rel) + 1;
    char* out = malloc(n);
    if (out) {
        snprintf(out, n, "%.*s/%s", (int)(slash - file), file, rel);
    }
    return out;
}

/* Reads a file into a new zero-terminated buffer. */
static fbStatus slurp(const char* path, char** text, size_t* length) {
    FILE* f = fopen(path, "rb");
    if (!f) {
        return FB_ERR_IO;
    }
    size_t cap = 4096, n = 0;
    char* buf = malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) {
            break;
        }
        if (cap - n - 1 == 0) {
            char* bigger = cap < (64u << 20) ? realloc(buf, cap * 2) : NULL;
            if (!bigger) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
            cap *= 2;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        return buf ? FB_ERR_IO : FB_ERR_NOMEM;
    }
    buf[n] = '\0';
    *text = buf;
    *length = n;
    return FB_OK;
}

/* A value node made from text, standing at (line, column) of `file`; kept by the sweep. */
static fbStatus made_value(fbSweep* s, const char* text, int line, int column, SweepValue* v,
                           const char* file, char* msg, size_t msg_size) {
    fbYamlNode* node = NULL;
    fbStatus st = fb_yaml_parse_unique(text, strlen(text), file, &node, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    if (!node) {
        return fail(msg, msg_size, FB_ERR_PARSE, file, line, column, "an empty value");
    }
    if (s->made_count == s->made_capacity) {
        size_t cap = s->made_capacity ? 2 * s->made_capacity : 16;
        fbYamlNode** bigger = realloc(s->made, cap * sizeof *bigger);
        if (!bigger) {
            fb_yaml_free(node);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep values");
        }
        s->made = bigger;
        s->made_capacity = cap;
    }
    s->made[s->made_count++] = node;
    node->line = line;
    node->column = column;
    v->at = v->node = node;
    v->file = file;
    return FB_OK;
}

/* The text and number of a value for names, CSV and coordinates. */
static void describe_value(SweepValue* v) {
    const fbYamlNode* n = v->node;
    double x;
    v->number = NAN;
    if (n->kind == FB_YAML_SCALAR) {
        snprintf(v->text, sizeof v->text, "%s", n->text ? n->text : "");
        if (fb_yaml_double(n, &x) == FB_OK) {
            v->number = x;
        }
        return;
    }
    if (n->kind == FB_YAML_SEQUENCE) {
        size_t len = 0;
        v->text[0] = '\0';
        for (size_t i = 0; i < n->count && len + 2 < sizeof v->text; ++i) {
            const fbYamlNode* item = fb_yaml_item(n, i);
            int w = snprintf(v->text + len, sizeof v->text - len, "%s%s", i ? " " : "",
                             item->kind == FB_YAML_SCALAR ? item->text : "...");
            len += w > 0 ? (size_t)w : 0;
        }
        return;
    }
    snprintf(v->text, sizeof v->text, "(mapping)");
}

/* Checks that setting the values of axis value `i` on the base reads: a key or type error is
 * the sweep file's (FB_ERR_PARSE); a value out of range fails its cases later. */
static fbStatus try_value(const fbSweep* s, const SweepAxis* ax, int i, char* msg,
                          size_t msg_size) {
    fbCaseDef def = s->base;
    for (int k = 0; k < ax->key_count; ++k) {
        const SweepValue* v = &ax->values[i * ax->key_count + k];
        fbStatus st = fb_case_set_node(&def, ax->keys[k], v->at, v->node, v->file, msg, msg_size);
        if (st == FB_ERR_PARSE || st == FB_ERR_NOMEM) {
            return st;
        }
    }
    return FB_OK;
}

/* Reads a paired axis from a CSV: a header of case keys, one row per value. */
static fbStatus read_csv_axis(fbSweep* s, SweepAxis* ax, const char* csv, char* msg,
                              size_t msg_size) {
    char *text = NULL, line_buf[4096];
    size_t length;
    if (slurp(csv, &text, &length) != FB_OK) {
        return fail(msg, msg_size, FB_ERR_IO, s->path, 1, 1, "cannot read '%s': %s", csv,
                    strerror(errno));
    }
    fbStatus st = FB_OK;
    int line = 0, rows = 0;
    char* p = text + fb_text_bom(text, length);
    ax->key_count = 0;
    while (*p && st == FB_OK) {
        /* One line, without its end and a carriage return. */
        size_t n = strcspn(p, "\n");
        line++;
        snprintf(line_buf, sizeof line_buf, "%.*s", (int)(n < sizeof line_buf ? n : 0), p);
        p += n + (p[n] == '\n');
        size_t len = strlen(line_buf);
        if (len && line_buf[len - 1] == '\r') {
            line_buf[--len] = '\0';
        }
        if (len == 0 || line_buf[0] == '#') {
            continue;
        }

        /* The header names the keys. */
        if (ax->key_count == 0 && fb_text_semicolons(line_buf, line_buf + len)) {
            st = fail(msg, msg_size, FB_ERR_PARSE, csv, line, 1, "%s", FB_TEXT_SEMICOLON_HINT);
            break;
        }
        if (ax->key_count == 0) {
            for (char* tok = line_buf;;) {
                size_t w = strcspn(tok, ",");
                while (*tok == ' ' && w > 0) {
                    tok++;
                    w--;
                }
                if (ax->key_count == FB_SWEEP_MAX_KEYS) {
                    st = fail(msg, msg_size, FB_ERR_PARSE, csv, line, 1, "at most %d columns",
                              FB_SWEEP_MAX_KEYS);
                    break;
                }
                snprintf(ax->keys[ax->key_count], KEY_MAX, "%.*s", (int)w, tok);
                for (int k = 0; k < ax->key_count && st == FB_OK; ++k) {
                    if (strcmp(ax->keys[k], ax->keys[ax->key_count]) == 0) {
                        st = fail(msg, msg_size, FB_ERR_PARSE, csv, line, (int)(tok - line_buf) + 1,
                                  "%s: duplicate column (first given as column %d)", ax->keys[k],
                                  k + 1);
                    }
                }
                if (st != FB_OK) {
                    break;
                }
                ax->key_count++;
                if (tok[w] == '\0') {
                    break;
                }
                tok += w + 1;
            }
            continue;
        }

        /* A row: one value per key. */
        SweepValue* grown =
            realloc(ax->values, (size_t)(rows + 1) * (size_t)ax->key_count * sizeof *grown);
        if (!grown) {
            st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the axis's CSV");
            break;
        }
        ax->values = grown;
        int k = 0, column = 1;
        char* cell = line_buf;
        for (;;) {
            size_t w = strcspn(cell, ",");
            char saved = cell[w];
            cell[w] = '\0';
            if (k >= ax->key_count) {
                st = fail(msg, msg_size, FB_ERR_PARSE, csv, line, column,
                          "more values than the header's %d columns", ax->key_count);
                break;
            }
            SweepValue* v = &ax->values[rows * ax->key_count + k];
            st = made_value(s, cell, line, column, v, csv, msg, msg_size);
            if (st != FB_OK) {
                break;
            }
            describe_value(v);
            k++;
            if (saved == '\0') {
                break;
            }
            column += (int)w + 1;
            cell += w + 1;
        }
        if (st == FB_OK && k < ax->key_count) {
            st = fail(msg, msg_size, FB_ERR_PARSE, csv, line, 1, "%d values, the header has %d", k,
                      ax->key_count);
        }
        rows++;
        ax->size = rows;
    }
    free(text);
    if (st == FB_OK && rows == 0) {
        st = fail(msg, msg_size, FB_ERR_PARSE, csv, 1, 1, "no rows of values");
    }
    return st;
}

/* Reads one axis: `name: [values]`, `name: [{key: v, ...}, ...]` (paired), `{count: N}`, or
 * `{file: contour.csv}`. */
static fbStatus read_axis(fbSweep* s, const fbYamlNode* key, const fbYamlNode* value, char* msg,
                          size_t msg_size) {
    char got[80];
    const char* f = s->path;
    if (s->axis_count == FB_SWEEP_MAX_AXES) {
        return fail(msg, msg_size, FB_ERR_PARSE, f, key->line, key->column, "at most %d axes",
                    FB_SWEEP_MAX_AXES);
    }
    SweepAxis* ax = &s->axes[s->axis_count];
    memset(ax, 0, sizeof *ax);
    snprintf(ax->name, sizeof ax->name, "%s", key->text);
    for (int a = 0; a < s->axis_count; ++a) {
        if (strcmp(s->axes[a].name, ax->name) == 0) {
            return fail(msg, msg_size, FB_ERR_PARSE, f, key->line, key->column,
                        "%s: the axis is given twice", ax->name);
        }
    }
    s->axis_count++;

    /* {count: N} and {file: CSV}. */
    if (value->kind == FB_YAML_MAPPING) {
        const fbYamlNode* count = fb_yaml_find(value, "count", NULL);
        const fbYamlNode* file = fb_yaml_find(value, "file", NULL);
        int n;
        if (value->count == 1 && count) {
            if (fb_yaml_int(count, &n) != FB_OK || n < 1 || n > 100000) {
                return fail(msg, msg_size, FB_ERR_PARSE, f, count->line, count->column,
                            "%s: count must be a whole number from 1 to 100000, got %s", ax->name,
                            fb_yaml_describe(count, got, sizeof got));
            }
            ax->key_count = 1;
            memcpy(ax->keys[0], ax->name, KEY_MAX);
            ax->size = n;
            ax->values = calloc((size_t)n, sizeof *ax->values);
            if (!ax->values) {
                return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep axis");
            }
            for (int i = 0; i < n; ++i) {
                char text[32];
                snprintf(text, sizeof text, "%d", i + 1);
                fbStatus st =
                    made_value(s, text, key->line, key->column, &ax->values[i], f, msg, msg_size);
                if (st != FB_OK) {
                    return st;
                }
                describe_value(&ax->values[i]);
            }
        } else if (value->count == 1 && file && fb_yaml_string(file)) {
            char* csv = relative_to(s->path, fb_yaml_string(file));
            if (!csv) {
                return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep axis");
            }
            s->csv_path[s->axis_count - 1] = csv;
            fbStatus st = read_csv_axis(s, ax, csv, msg, msg_size);
            if (st != FB_OK) {
                return st;
            }
        } else {
            return fail(msg, msg_size, FB_ERR_PARSE, f, value->line, value->column,
                        "%s: an axis is a list of values, {count: N} or {file: FILE.csv}",
                        ax->name);
        }
    } else if (value->kind == FB_YAML_SEQUENCE && value->count > 0) {
        /* A list: of values, or of mappings (paired keys, the first item names them). */
        const fbYamlNode* first = fb_yaml_item(value, 0);
        int paired = first->kind == FB_YAML_MAPPING;
        ax->key_count = paired ? (int)first->count : 1;
        if (ax->key_count < 1 || ax->key_count > FB_SWEEP_MAX_KEYS) {
            return fail(msg, msg_size, FB_ERR_PARSE, f, first->line, first->column,
                        "%s: 1 to %d keys per item", ax->name, FB_SWEEP_MAX_KEYS);
        }
        for (int k = 0; k < ax->key_count; ++k) {
            if (paired) {
                snprintf(ax->keys[k], KEY_MAX, "%s", fb_yaml_key(first, (size_t)k)->text);
            } else {
                memcpy(ax->keys[k], ax->name, KEY_MAX);
            }
        }
        ax->size = (int)value->count;
        ax->values = calloc((size_t)ax->size * (size_t)ax->key_count, sizeof *ax->values);
        if (!ax->values) {
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep axis");
        }
        for (int i = 0; i < ax->size; ++i) {
            const fbYamlNode* item = fb_yaml_item(value, (size_t)i);
            if (paired && (item->kind != FB_YAML_MAPPING || (int)item->count != ax->key_count)) {
                return fail(msg, msg_size, FB_ERR_PARSE, f, item->line, item->column,
                            "%s: every item must give the same %d keys as the first", ax->name,
                            ax->key_count);
            }
            for (int k = 0; k < ax->key_count; ++k) {
                SweepValue* v = &ax->values[i * ax->key_count + k];
                if (paired) {
                    const fbYamlNode* at = NULL;
                    v->node = fb_yaml_find(item, ax->keys[k], &at);
                    if (!v->node) {
                        return fail(msg, msg_size, FB_ERR_PARSE, f, item->line, item->column,
                                    "%s: every item must give the same keys as the first "
                                    "(missing '%s')",
                                    ax->name, ax->keys[k]);
                    }
                    v->at = at;
                } else {
                    v->at = v->node = item;
                }
                v->file = f;
                describe_value(v);
            }
        }
    } else {
        return fail(msg, msg_size, FB_ERR_PARSE, f, key->line, key->column,
                    "%s: an axis is a non-empty list of values, {count: N} or {file: FILE.csv}, "
                    "got %s",
                    ax->name, fb_yaml_describe(value, got, sizeof got));
    }

    /* Every value must read as its key's. */
    for (int i = 0; i < ax->size; ++i) {
        fbStatus st = try_value(s, ax, i, msg, msg_size);
        if (st != FB_OK) {
            return st;
        }
    }
    if (ax->key_count == 1 && strcmp(ax->keys[0], "waves.seed") == 0) {
        s->seed_axis = s->axis_count - 1;
    }
    return FB_OK;
}

fbStatus fb_sweep_load(const char* path, fbSweep** out, char* msg, size_t msg_size) {
    assert(path && out);
    *out = NULL;
    char* text = NULL;
    size_t length = 0;
    if (slurp(path, &text, &length) != FB_OK) {
        snprintf(msg, msg_size, "cannot read sweep file '%s': %s", path, strerror(errno));
        return FB_ERR_IO;
    }
    fbStatus st = fb_sweep_load_string(text, length, path, out, msg, msg_size);
    free(text);
    return st;
}

fbStatus fb_sweep_load_string(const char* text, size_t length, const char* path, fbSweep** out,
                              char* msg, size_t msg_size) {
    char got[80];
    assert(text && path && out);
    *out = NULL;
    if (msg && msg_size) {
        msg[0] = '\0';
    }
    fbSweep* s = calloc(1, sizeof *s);
    if (!s) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep");
    }
    s->seed_axis = -1;
    s->path = dup_text(path);
    fbStatus st =
        s->path ? FB_OK : fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep");
    if (st == FB_OK) {
        st = fb_yaml_parse(text, length, path, &s->root, msg, msg_size);
    }
    if (st == FB_OK) {
        /* A key given twice anywhere (a second axes:, a key repeated in set: or in a paired
         * axis' item) is refused, never resolved to one of them. */
        st = fb_yaml_unique_keys(s->root, path, msg, msg_size);
    }
    const fbYamlNode* root = s->root;
    if (st == FB_OK && (!root || root->kind != FB_YAML_MAPPING)) {
        st = fail(msg, msg_size, FB_ERR_PARSE, path, root ? root->line : 1, root ? root->column : 1,
                  "a sweep file is a mapping of base:, set: and axes:, got %s",
                  root ? fb_yaml_describe(root, got, sizeof got) : "nothing");
    }

    /* Only the known keys. */
    static const char* const known[] = {"base", "set", "axes", "sea_states"};
    for (size_t i = 0; st == FB_OK && i < root->count; ++i) {
        const fbYamlNode* k = fb_yaml_key(root, i);
        int ok = 0;
        for (size_t j = 0; j < 4; ++j) {
            ok |= k->text && strcmp(k->text, known[j]) == 0;
        }
        if (!ok) {
            st = fail(msg, msg_size, FB_ERR_PARSE, path, k->line, k->column,
                      "%s: unknown key; the keys of a sweep file are base, set, axes and "
                      "sea_states",
                      k->text ? k->text : "?");
        }
    }

    /* The base case, relative to the sweep file. */
    const fbYamlNode *bkey = NULL, *base = st == FB_OK ? fb_yaml_find(root, "base", &bkey) : NULL;
    if (st == FB_OK && base && !fb_yaml_is_null(base)) {
        if (!fb_yaml_string(base)) {
            st = fail(msg, msg_size, FB_ERR_PARSE, path, bkey->line, bkey->column,
                      "base: must be a case file name, got %s",
                      fb_yaml_describe(base, got, sizeof got));
        } else {
            s->case_path = relative_to(path, fb_yaml_string(base));
            st = s->case_path ? fb_case_load(s->case_path, &s->base, msg, msg_size)
                              : fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep");
        }
    } else if (st == FB_OK) {
        s->base = fb_case_def_default();
        s->case_path = dup_text(path);
        st = s->case_path ? FB_OK
                          : fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the sweep");
    }

    /* Keys set for every case: errors of any kind are the file's. */
    const fbYamlNode *skey = NULL, *set = st == FB_OK ? fb_yaml_find(root, "set", &skey) : NULL;
    if (st == FB_OK && set && !fb_yaml_is_null(set)) {
        if (set->kind != FB_YAML_MAPPING) {
            st = fail(msg, msg_size, FB_ERR_PARSE, path, skey->line, skey->column,
                      "set: must be a mapping of case keys (simulation.duration: 600, ...), got %s",
                      fb_yaml_describe(set, got, sizeof got));
        }
        for (size_t i = 0; st == FB_OK && i < set->count; ++i) {
            const fbYamlNode* k = fb_yaml_key(set, i);
            st = fb_case_set_node(&s->base, k->text ? k->text : "", k, fb_yaml_value(set, i), path,
                                  msg, msg_size);
        }
    }

    /* The axes: a top-level sea_states first, then those of axes: in order. */
    const fbYamlNode *key = NULL, *value = NULL;
    if (st == FB_OK && (value = fb_yaml_find(root, "sea_states", &key)) != NULL) {
        st = read_axis(s, key, value, msg, msg_size);
    }
    const fbYamlNode *akey = NULL, *axes = st == FB_OK ? fb_yaml_find(root, "axes", &akey) : NULL;
    if (st == FB_OK && axes && !fb_yaml_is_null(axes)) {
        if (axes->kind != FB_YAML_MAPPING) {
            st = fail(msg, msg_size, FB_ERR_PARSE, path, akey->line, akey->column,
                      "axes: must be a mapping of case keys to lists of values, got %s",
                      fb_yaml_describe(axes, got, sizeof got));
        }
        for (size_t i = 0; st == FB_OK && i < axes->count; ++i) {
            st = read_axis(s, fb_yaml_key(axes, i), fb_yaml_value(axes, i), msg, msg_size);
        }
    }

    /* The number of cases. */
    s->cases = 1;
    for (int a = 0; st == FB_OK && a < s->axis_count; ++a) {
        s->cases *= s->axes[a].size;
        if (s->cases > FB_SWEEP_MAX_CASES) {
            st = fail(msg, msg_size, FB_ERR_INVALID, path, akey ? akey->line : 1,
                      akey ? akey->column : 1, "more than %ld cases", FB_SWEEP_MAX_CASES);
        }
    }
    if (st != FB_OK) {
        fb_sweep_destroy(s);
        return st;
    }
    *out = s;
    return FB_OK;
}

const fbCaseDef* fb_sweep_base(const fbSweep* s) {
    return &s->base;
}

const char* fb_sweep_case_path(const fbSweep* s) {
    return s->case_path;
}

long fb_sweep_case_count(const fbSweep* s) {
    return s->cases;
}

int fb_sweep_axis_count(const fbSweep* s) {
    return s->axis_count;
}

const char* fb_sweep_axis_name(const fbSweep* s, int a) {
    return s->axes[a].name;
}

int fb_sweep_axis_size(const fbSweep* s, int a) {
    return s->axes[a].size;
}

int fb_sweep_axis_key_count(const fbSweep* s, int a) {
    return s->axes[a].key_count;
}

const char* fb_sweep_axis_key(const fbSweep* s, int a, int k) {
    return s->axes[a].keys[k];
}

const char* fb_sweep_value_text(const fbSweep* s, int a, int i, int k) {
    return s->axes[a].values[i * s->axes[a].key_count + k].text;
}

double fb_sweep_value_number(const fbSweep* s, int a, int i, int k) {
    return s->axes[a].values[i * s->axes[a].key_count + k].number;
}

int fb_sweep_seed_axis(const fbSweep* s) {
    return s->seed_axis;
}

void fb_sweep_case_values(const fbSweep* s, long index, int values[FB_SWEEP_MAX_AXES]) {
    /* Mixed radix, the last axis the fastest digit. */
    for (int a = s->axis_count - 1; a >= 0; --a) {
        values[a] = (int)(index % s->axes[a].size);
        index /= s->axes[a].size;
    }
}

void fb_sweep_case_name(const fbSweep* s, long index, char* buf, size_t size) {
    (void)s;
    snprintf(buf, size, "c%04ld", index);
}

fbStatus fb_sweep_case(const fbSweep* s, long index, fbCaseDef* out, char* msg, size_t msg_size) {
    int values[FB_SWEEP_MAX_AXES];
    fbCaseDef def = s->base;
    assert(index >= 0 && index < s->cases);
    fb_sweep_case_values(s, index, values);
    for (int a = 0; a < s->axis_count; ++a) {
        const SweepAxis* ax = &s->axes[a];
        for (int k = 0; k < ax->key_count; ++k) {
            const SweepValue* v = &ax->values[values[a] * ax->key_count + k];
            fbStatus st =
                fb_case_set_node(&def, ax->keys[k], v->at, v->node, v->file, msg, msg_size);
            if (st != FB_OK) {
                return st;
            }
        }
    }
    fb_sweep_case_name(s, index, def.name, sizeof def.name);
    *out = def;
    return FB_OK;
}

long fb_sweep_group_count(const fbSweep* s) {
    return s->seed_axis >= 0 ? s->cases / s->axes[s->seed_axis].size : s->cases;
}

long fb_sweep_group_of(const fbSweep* s, long index) {
    /* The case's digits without the seed's, in the same order. */
    int values[FB_SWEEP_MAX_AXES];
    fb_sweep_case_values(s, index, values);
    long g = 0;
    for (int a = 0; a < s->axis_count; ++a) {
        if (a != s->seed_axis) {
            g = g * s->axes[a].size + values[a];
        }
    }
    return g;
}
