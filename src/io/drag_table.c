/* Heading tables of `freeboard drag --table` (CSV: heading,force[,area]).
 *
 * The reader works on a private zero-terminated copy, line by line: a header naming each of
 * heading, force and (optionally) area once and nothing else, then one row per section file with
 * exactly the header's number of fields. Numbers are decimal (fb_text_decimal) and finite.
 */
#include <assert.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/coefficients.h>
#include "internal.h"

#include "textfile.h"

/* Most fields a line is split into before the count is checked (the header has at most 3). */
#define MAX_FIELDS 8

/* The columns of the header, -1 when absent. */
typedef struct Columns {
    int heading, force, area, count; /* count 0: no header read yet */
} Columns;

/* One line split on commas (no quoting): every field counted, at most MAX_FIELDS kept, each
 * trimmed of blanks. */
typedef struct Fields {
    int count;
    char* begin[MAX_FIELDS];
    char* end[MAX_FIELDS];
} Fields;

static void split_fields(char* line, char* line_end, Fields* f) {
    f->count = 0;
    for (char* tok = line;; ++f->count) {
        char* comma = memchr(tok, ',', (size_t)(line_end - tok));
        char* stop = comma != NULL ? comma : line_end;
        if (f->count < MAX_FIELDS) {
            f->begin[f->count] = tok;
            f->end[f->count] = stop;
            fb_text_trim(&f->begin[f->count], &f->end[f->count]);
            *f->end[f->count] = '\0'; /* the comma, a blank or the line's end */
        }
        if (comma == NULL) {
            ++f->count;
            break;
        }
        tok = comma + 1;
    }
}

/* Reads the header line into `cols`. */
static fbStatus read_header(const Fields* f, const char* name, long line, Columns* cols, char* msg,
                            size_t msg_size) {
    for (int i = 0; i < f->count && i < MAX_FIELDS; ++i) {
        const char* field = f->begin[i];
        int* col = strcmp(field, "heading") == 0 ? &cols->heading
                   : strcmp(field, "force") == 0 ? &cols->force
                   : strcmp(field, "area") == 0  ? &cols->area
                                                 : NULL;
        if (col == NULL || *col >= 0) {
            return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                                "column %d '%.*s%s': %s; the columns are heading, force and "
                                "optionally area",
                                i + 1, fb_text_quote_length(field, f->end[i]), field,
                                fb_text_ellipsis(field, f->end[i]),
                                col != NULL ? "given twice" : "unknown");
        }
        *col = i;
    }
    if (cols->heading < 0 || cols->force < 0 || f->count > 3) {
        return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                            "the header must name the columns heading and force");
    }
    cols->count = f->count;
    return FB_OK;
}

/* Reads a data line into `row` (its force path joined to base_dir unless absolute). */
static fbStatus read_row(const Fields* f, const Columns* cols, const char* name, long line,
                         const char* base_dir, fbDragRow* row, char* msg, size_t msg_size) {
    if (f->count != cols->count) {
        return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                            "%d fields, the header has %d columns", f->count, cols->count);
    }
    const char* h = f->begin[cols->heading];
    const char* h_end = f->end[cols->heading];
    if (!fb_text_number(h, h_end, &row->heading)) {
        return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                            "heading '%.*s%s' is not a number", fb_text_quote_length(h, h_end), h,
                            fb_text_ellipsis(h, h_end));
    }
    row->area = NAN;
    if (cols->area >= 0 && f->begin[cols->area] != f->end[cols->area]) {
        const char* a = f->begin[cols->area];
        const char* a_end = f->end[cols->area];
        if (!fb_text_number(a, a_end, &row->area) || !(row->area >= 0.0)) {
            return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                                "area '%.*s%s' is not an area >= 0", fb_text_quote_length(a, a_end),
                                a, fb_text_ellipsis(a, a_end));
        }
    }
    const char* force = f->begin[cols->force];
    size_t force_len = (size_t)(f->end[cols->force] - force);
    if (force_len == 0) {
        return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                            "force: the field is empty (the section's force file)");
    }
    size_t dir_len = base_dir != NULL && force[0] != '/' ? strlen(base_dir) : 0;
    row->force = malloc(dir_len + 1 + force_len + 1);
    if (row->force == NULL) {
        return fb_text_fail(msg, msg_size, FB_ERR_NOMEM, name, line,
                            "out of memory for the table's rows");
    }
    char* p = row->force;
    if (dir_len > 0) {
        memcpy(p, base_dir, dir_len);
        p += dir_len;
        if (p[-1] != '/') {
            *p++ = '/';
        }
    }
    memcpy(p, force, force_len);
    p[force_len] = '\0';
    row->line = (int)line;
    return FB_OK;
}

/* Appends a row slot to the table, growing it as needed. */
static fbDragRow* add_row(fbDragTable* table, int* capacity) {
    if (table->count == *capacity) {
        if (*capacity > INT_MAX / 2) {
            return NULL;
        }
        int grown_cap = *capacity > 0 ? 2 * *capacity : 16;
        fbDragRow* grown = realloc(table->rows, (size_t)grown_cap * sizeof *grown);
        if (grown == NULL) {
            return NULL;
        }
        table->rows = grown;
        *capacity = grown_cap;
    }
    fbDragRow* row = &table->rows[table->count];
    memset(row, 0, sizeof *row);
    return row;
}

/* Reads the lines of `text` (zero-terminated, writable) into `table`. */
static fbStatus parse_lines(char* text, size_t length, const char* name, const char* base_dir,
                            fbDragTable* table, char* msg, size_t msg_size) {
    Columns cols = {-1, -1, -1, 0};
    int capacity = 0;
    long line = 0;
    char* end = text + length;
    for (char* next = text + fb_text_bom(text, length); next < end;) {
        /* The next line, without its end of line. */
        char* begin = next;
        char* nl = memchr(begin, '\n', (size_t)(end - begin));
        char* line_end = nl != NULL ? nl : end;
        next = nl != NULL ? nl + 1 : end;
        ++line;
        char* b = begin;
        char* e = line_end;
        fb_text_trim(&b, &e);
        if (b == e || *b == '#') {
            continue;
        }
        *e = '\0';

        /* The header, then rows. */
        if (cols.count == 0 && fb_text_semicolons(b, e)) {
            return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line, "%s",
                                FB_TEXT_SEMICOLON_HINT);
        }
        Fields f;
        split_fields(b, e, &f);
        fbStatus st = FB_OK;
        if (cols.count == 0) {
            st = read_header(&f, name, line, &cols, msg, msg_size);
        } else {
            fbDragRow* row = add_row(table, &capacity);
            if (row == NULL) {
                return fb_text_fail(msg, msg_size, FB_ERR_NOMEM, name, line,
                                    "out of memory for the table's rows");
            }
            st = read_row(&f, &cols, name, line, base_dir, row, msg, msg_size);
            table->count += st == FB_OK;
        }
        if (st != FB_OK) {
            return st;
        }
    }
    if (table->count == 0) {
        return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, 0, "%s",
                            cols.count == 0
                                ? "no header (heading,force[,area]) and no rows: the file is empty"
                                : "a header but no rows");
    }
    return FB_OK;
}

fbStatus fb_drag_table_parse(const char* text, size_t length, const char* name,
                             const char* base_dir, fbDragTable** out, char* msg, size_t msg_size) {
    assert(text != NULL || length == 0);
    assert(out != NULL);
    *out = NULL;
    if (name == NULL) {
        name = "heading table";
    }

    /* Text it can read: no NUL inside, the last line whole. */
    const char* nul = length > 0 ? memchr(text, '\0', length) : NULL;
    if (nul != NULL) {
        long line = 1;
        for (const char* c = text; c < nul; ++c) {
            line += *c == '\n';
        }
        return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                            "a NUL character: this is not a text table");
    }
    fbStatus st = fb_text_check_end(text, length, name, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }

    /* A private copy to split in place. */
    char* copy = fb_text_copy(text, length, name, msg, msg_size);
    fbDragTable* table = calloc(1, sizeof *table);
    if (copy == NULL || table == NULL) {
        free(copy);
        free(table);
        return fb_text_fail(msg, msg_size, FB_ERR_NOMEM, name, 0,
                            "out of memory for the heading table");
    }
    st = parse_lines(copy, length, name, base_dir, table, msg, msg_size);
    free(copy);
    if (st != FB_OK) {
        fb_drag_table_destroy(table);
        return st;
    }
    *out = table;
    return FB_OK;
}

fbStatus fb_drag_table_read(const char* path, fbDragTable** out, char* msg, size_t msg_size) {
    assert(path != NULL && out != NULL);
    *out = NULL;
    char* text = NULL;
    size_t length = 0;
    char why[1024] = "";
    fbStatus st = fb_text_read_file(path, &text, &length, NULL, why, sizeof why);
    if (st != FB_OK) {
        return fb_fail(st, msg, msg_size, "the heading table: %s", why);
    }

    /* Relative force files are found beside the table. */
    const char* slash = strrchr(path, '/');
    char* dir = NULL;
    if (slash != NULL) {
        size_t n = slash == path ? 1 : (size_t)(slash - path);
        dir = malloc(n + 1);
        if (dir == NULL) {
            free(text);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the heading table");
        }
        memcpy(dir, path, n);
        dir[n] = '\0';
    }
    st = fb_drag_table_parse(text, length, path, dir, out, msg, msg_size);
    free(dir);
    free(text);
    return st;
}

void fb_drag_table_destroy(fbDragTable* table) {
    if (table == NULL) {
        return;
    }
    for (int i = 0; i < table->count; ++i) {
        free(table->rows[i].force);
    }
    free(table->rows);
    free(table);
}
