/* Force signals: the CSV and OpenFOAM readers behind `freeboard harmonic` and `freeboard drag`.
 *
 * The text is copied (or read) into a private, zero-terminated buffer and parsed in two linear
 * passes: the first finds the format and the header and counts the data lines, so that the
 * arrays are allocated once; the second parses the lines into them. Fields are cut in place.
 */
#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/forces.h>

#include "textfile.h"

/* Most columns of an openfoam.com header, most vectors in an openfoam.org group. */
#define COM_MAX_COLUMNS 64
#define ORG_MAX_VECTORS 8

/* Names of the parts and components, indexed by fbForcePart and component. */
static const char* const PART_NAMES[3] = {"total", "pressure", "viscous"};
static const char* const COMPONENT_NAMES[3] = {"x", "y", "z"};

/* One line of the text: [begin, end), without its newline. */
typedef struct Line {
    char* begin;
    char* end;
} Line;

/* The state of one parse. */
typedef fbTextParser Parser;

/* Reads the next line that is not blank. Sets *comment when it starts with '#'. Returns 0 at
 * the end of the text. */
static int next_line(Parser* p, Line* line, int* comment) {
    while (p->next < p->end) {
        char* begin = p->next;
        char* newline = memchr(begin, '\n', (size_t)(p->end - begin));
        char* stop = newline != NULL ? newline : p->end;
        p->next = newline != NULL ? newline + 1 : p->end;
        p->line_no++;
        char* first = begin;
        while (first < stop && fb_text_is_blank(*first)) {
            first++;
        }
        if (first == stop) {
            continue;
        }
        line->begin = begin;
        line->end = stop;
        *comment = *first == '#';
        return 1;
    }
    return 0;
}

/* Reads the next line that is neither blank nor a comment. */
static int next_data_line(Parser* p, Line* line) {
    int comment = 0;
    while (next_line(p, line, &comment)) {
        if (!comment) {
            return 1;
        }
    }
    return 0;
}

/* Case-insensitive comparison of [begin, end) with a zero-terminated word. */
static int same_word(const char* begin, const char* end, const char* word) {
    size_t len = (size_t)(end - begin);
    if (strlen(word) != len) {
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        if (tolower((unsigned char)begin[i]) != tolower((unsigned char)word[i])) {
            return 0;
        }
    }
    return 1;
}

/* How the data lines of a file are read, as found by the header pass. */
typedef struct Layout {
    fbForceFormat format;
    long header_line; /* line of the header (CSV) or the column comment (com); 0 if none */
    size_t columns;   /* CSV, com: fields per line */
    size_t t_col;     /* CSV: column of time (0) */
    size_t f_col;     /* CSV, com: column of the force */
    int groups;       /* org: parenthesised groups per line (forces, moments) */
    int vectors;      /* org: vectors per group (pressure, viscous [, porous]) */
} Layout;

/* Splits [begin, end) at whitespace into at most `max` words. Returns the number of words
 * (which may exceed max: only the first max are stored). */
static size_t split_words(char* begin, char* end, char** wb, char** we, size_t max) {
    size_t count = 0;
    char* c = begin;
    while (c < end) {
        while (c < end && (fb_text_is_blank(*c))) {
            c++;
        }
        if (c == end) {
            break;
        }
        char* s = c;
        while (c < end && !fb_text_is_blank(*c)) {
            c++;
        }
        if (count < max) {
            wb[count] = s;
            we[count] = c;
        }
        count++;
    }
    return count;
}

/* The CSV header: time first, the force column by name or the second. */
static fbStatus csv_header(const Parser* p, const Line* line, const fbForceSelect* sel, Layout* lay,
                           char* column, size_t column_size) {
    lay->header_line = p->line_no;
    lay->columns = 1;
    for (const char* c = line->begin; c < line->end; c++) {
        lay->columns += *c == ',';
    }
    if (lay->columns < 2 && fb_text_semicolons(line->begin, line->end)) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "%s", FB_TEXT_SEMICOLON_HINT);
    }
    if (lay->columns < 2) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                   "the header has one column; time and a force "
                                   "are needed");
    }

    /* Each name: trimmed and unquoted; the first must be time, the chosen one the force. */
    int found = sel->column == NULL;
    lay->t_col = 0;
    lay->f_col = 1;
    char* field = line->begin;
    for (size_t j = 0; j < lay->columns; j++) {
        char* comma = memchr(field, ',', (size_t)(line->end - field));
        char* b = field;
        char* e = comma != NULL ? comma : line->end;
        field = e + 1;
        fb_text_trim(&b, &e);
        if (e - b >= 2 && *b == '"' && e[-1] == '"') {
            b++;
            e--;
            fb_text_trim(&b, &e);
        }
        if (j == 0 && !same_word(b, e, "t") && !same_word(b, e, "time")) {
            return fb_text_parser_fail(
                p, FB_ERR_PARSE, p->line_no,
                "the first column is '%.*s%s'; it must be time, named 't' or 'time'",
                fb_text_quote_length(b, e), b, fb_text_ellipsis(b, e));
        }
        int wanted = sel->column != NULL ? (size_t)(e - b) == strlen(sel->column) &&
                                               memcmp(b, sel->column, (size_t)(e - b)) == 0
                                         : j == 1;
        if (wanted && j > 0) {
            if (sel->column != NULL && found) {
                return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "column '%s' appears twice",
                                           sel->column);
            }
            found = 1;
            lay->f_col = j;
            snprintf(column, column_size, "%.*s", (int)(e - b), b);
        }
    }
    if (!found) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "no column '%s' in the header",
                                   sel->column);
    }
    return FB_OK;
}

/* The openfoam.com column comment "# Time total_x ...", or the standard order without one. */
static fbStatus com_header(const Parser* p, const Line* comment, long comment_line,
                           const Line* first_data, const fbForceSelect* sel, Layout* lay,
                           char* column, size_t column_size) {
    char wanted[32];
    snprintf(wanted, sizeof wanted, "%s_%s", PART_NAMES[sel->part],
             COMPONENT_NAMES[sel->component]);
    snprintf(column, column_size, "%s", wanted);
    char* wb[COM_MAX_COLUMNS];
    char* we[COM_MAX_COLUMNS];

    /* With the comment: its words name the columns. */
    if (comment != NULL) {
        char* b = comment->begin;
        while (b < comment->end && (fb_text_is_blank(*b) || *b == '#')) {
            b++;
        }
        size_t n = split_words(b, comment->end, wb, we, COM_MAX_COLUMNS);
        if (n > COM_MAX_COLUMNS) {
            return fb_text_parser_fail(p, FB_ERR_PARSE, comment_line,
                                       "more than %d columns in the header", COM_MAX_COLUMNS);
        }
        lay->header_line = comment_line;
        lay->columns = n;
        for (size_t j = 1; j < n; j++) {
            if (same_word(wb[j], we[j], wanted)) {
                lay->f_col = j;
                return FB_OK;
            }
        }
        return fb_text_parser_fail(p, FB_ERR_PARSE, comment_line, "no column '%s' in the header",
                                   wanted);
    }

    /* Without: Time, then total, pressure and viscous x y z, as openfoam.com writes them. */
    size_t n = split_words(first_data->begin, first_data->end, wb, we, COM_MAX_COLUMNS);
    lay->header_line = 0;
    lay->columns = n;
    lay->f_col = 1 + 3 * (size_t)sel->part + (size_t)sel->component;
    if (lay->f_col >= n) {
        return fb_text_parser_fail(
            p, FB_ERR_PARSE, p->line_no,
            "no column comment ('# Time total_x ...') and %zu fields: '%s' would be "
            "field %zu",
            n, wanted, lay->f_col + 1);
    }
    return FB_OK;
}

/* Reads an openfoam.org line's structure "t (( ) ( )..) (( )..)" into *groups, *vectors and,
 * when `f` is not NULL, the force's value. Returns FB_OK or FB_ERR_PARSE with a message. */
static fbStatus org_line(const Parser* p, const Line* line, const fbForceSelect* sel, double* t,
                         double* f, int* groups, int* vectors) {
    char* c = line->begin;
    char* end = line->end;
    fb_text_trim(&c, &end);

    /* Time: the text up to the first blank or '('. */
    char* tb = c;
    while (c < end && !fb_text_is_blank(*c) && *c != '(') {
        c++;
    }
    if (!fb_text_number(tb, c, t)) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "time '%.*s%s' is not a number",
                                   fb_text_quote_length(tb, c), tb, fb_text_ellipsis(tb, c));
    }

    /* Groups of vectors: ( (a b c) (a b c) ... ). */
    int g = 0, vec_first = -1;
    double sum[3] = {0.0, 0.0, 0.0}, part[ORG_MAX_VECTORS][3];
    for (;;) {
        while (c < end && fb_text_is_blank(*c)) {
            c++;
        }
        if (c == end) {
            break;
        }
        if (*c != '(') {
            return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "expected '(' at '%.*s%s'",
                                       fb_text_quote_length(c, end), c, fb_text_ellipsis(c, end));
        }
        c++;
        int v = 0;
        for (;;) {
            while (c < end && fb_text_is_blank(*c)) {
                c++;
            }
            if (c == end) {
                return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                           "the line ends inside group %d (truncated line?)",
                                           g + 1);
            }
            if (*c == ')') {
                c++;
                break;
            }
            if (*c != '(') {
                return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "expected '(' at '%.*s%s'",
                                           fb_text_quote_length(c, end), c,
                                           fb_text_ellipsis(c, end));
            }
            c++;
            if (v >= ORG_MAX_VECTORS) {
                return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                           "more than %d vectors in group %d", ORG_MAX_VECTORS,
                                           g + 1);
            }

            /* A vector: three numbers and ')'. */
            for (int k = 0; k < 3; k++) {
                while (c < end && fb_text_is_blank(*c)) {
                    c++;
                }
                char* nb = c;
                while (c < end && !fb_text_is_blank(*c) && *c != ')' && *c != '(') {
                    c++;
                }
                if (nb == c && c == end) {
                    return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                               "the line ends inside a vector (truncated line?)");
                }
                if (nb == c) {
                    return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                               "a vector of group %d has %d number%s; 3 are needed",
                                               g + 1, k, k == 1 ? "" : "s");
                }
                double x = 0.0;
                if (!fb_text_number(nb, c, &x)) {
                    return fb_text_parser_fail(
                        p, FB_ERR_PARSE, p->line_no, "'%.*s%s' is not a number",
                        fb_text_quote_length(nb, c), nb, fb_text_ellipsis(nb, c));
                }
                if (g == 0) {
                    part[v][k] = x;
                    sum[k] += x;
                }
            }
            while (c < end && fb_text_is_blank(*c)) {
                c++;
            }
            if (c == end) {
                return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                           "the line ends inside a vector (truncated line?)");
            }
            if (*c != ')') {
                return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                           "a vector of group %d has more than 3 numbers", g + 1);
            }
            c++;
            v++;
        }
        if (v < 2) {
            return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                       "group %d has %d vector%s; pressure and viscous are needed",
                                       g + 1, v, v == 1 ? "" : "s");
        }
        if (vec_first < 0) {
            vec_first = v;
        } else if (v != vec_first) {
            return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                       "group %d has %d vectors, group 1 has %d", g + 1, v,
                                       vec_first);
        }
        g++;
    }
    if (g == 0) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "no force group after the time");
    }

    /* The chosen part of the forces (group 1). */
    *groups = g;
    *vectors = vec_first;
    if (f != NULL) {
        int k = sel->component;
        *f = sel->part == FB_FORCE_TOTAL ? sum[k] : part[sel->part == FB_FORCE_PRESSURE ? 0 : 1][k];
    }
    return FB_OK;
}

/* Parses one CSV or openfoam.com data line: time and force. */
static fbStatus columns_line(const Parser* p, const Layout* lay, const Line* line, double* t,
                             double* f) {
    char* wb[COM_MAX_COLUMNS];
    char* we[COM_MAX_COLUMNS];
    size_t n = 0;
    char* tb = NULL;
    char* te = NULL;
    char* fb = NULL;
    char* fe = NULL;

    /* Fields: commas (CSV) or whitespace (com). */
    if (lay->format == FB_FORCES_CSV) {
        char* field = line->begin;
        n = 1;
        for (const char* c = line->begin; c < line->end; c++) {
            n += *c == ',';
        }
        if (n == lay->columns) {
            for (size_t j = 0; j < n; j++) {
                char* comma = memchr(field, ',', (size_t)(line->end - field));
                char* b = field;
                char* e = comma != NULL ? comma : line->end;
                field = e + 1;
                fb_text_trim(&b, &e);
                if (j == lay->t_col) {
                    tb = b;
                    te = e;
                } else if (j == lay->f_col) {
                    fb = b;
                    fe = e;
                }
            }
        }
    } else {
        n = split_words(line->begin, line->end, wb, we, COM_MAX_COLUMNS);
        if (n == lay->columns) {
            tb = wb[0];
            te = we[0];
            fb = wb[lay->f_col];
            fe = we[lay->f_col];
        }
    }
    if (n != lay->columns) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "%zu field%s, the header has %zu%s",
                                   n, n == 1 ? "" : "s", lay->columns,
                                   n < lay->columns ? " (truncated line?)" : "");
    }

    /* The two numbers. */
    if (!fb_text_number(tb, te, t)) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "time '%.*s%s' is not a number",
                                   fb_text_quote_length(tb, te), tb, fb_text_ellipsis(tb, te));
    }
    if (!fb_text_number(fb, fe, f)) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                   "column %zu: '%.*s%s' is not a number", lay->f_col + 1,
                                   fb_text_quote_length(fb, fe), fb, fb_text_ellipsis(fb, fe));
    }
    return FB_OK;
}

/* Allocates a signal of `rows` samples. */
static fbForceSignal* signal_create(size_t rows) {
    fbForceSignal* s = calloc(1, sizeof *s);
    if (s == NULL) {
        return NULL;
    }
    size_t n = rows > 0 ? rows : 1;
    s->t = malloc(n * sizeof *s->t);
    s->f = malloc(n * sizeof *s->f);
    if (s->t == NULL || s->f == NULL) {
        fb_forces_destroy(s);
        return NULL;
    }
    s->count = (long)rows;
    return s;
}

/* Finds the format and the header; leaves p->next at the first data line. */
static fbStatus find_layout(Parser* p, const fbForceSelect* sel, Layout* lay, char* column,
                            size_t column_size) {
    Line line = {NULL, NULL}, comment = {NULL, NULL};
    long comment_line = 0;
    int is_comment = 0, have_comment = 0;

    /* The first line that is not a comment; remember the last comment naming Time. */
    for (;;) {
        char* before = p->next;
        long before_no = p->line_no;
        if (!next_line(p, &line, &is_comment)) {
            return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no > 0 ? p->line_no : 1,
                                       "no data lines");
        }
        if (is_comment) {
            char* b = line.begin;
            while (b < line.end && (fb_text_is_blank(*b) || *b == '#')) {
                b++;
            }
            char* e = b;
            while (e < line.end && !fb_text_is_blank(*e)) {
                e++;
            }
            if (same_word(b, e, "time")) {
                comment = line;
                comment_line = p->line_no;
                have_comment = 1;
            }
            continue;
        }
        /* Rewind to this line: the data pass reads it again. */
        p->next = before;
        p->line_no = before_no;
        break;
    }

    /* Which format: a comma, a parenthesis, or whitespace-separated numbers; semicolons are
     * a CSV with another separator. */
    if (fb_text_semicolons(line.begin, line.end)) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no + 1, "%s", FB_TEXT_SEMICOLON_HINT);
    }
    fbForceFormat format = FB_FORCES_OPENFOAM_COM;
    if (memchr(line.begin, ',', (size_t)(line.end - line.begin)) != NULL) {
        format = FB_FORCES_CSV;
    } else if (memchr(line.begin, '(', (size_t)(line.end - line.begin)) != NULL) {
        format = FB_FORCES_OPENFOAM_ORG;
    }
    if (sel->format != FB_FORCES_AUTO && sel->format != format) {
        return fb_text_parser_fail(
            p, FB_ERR_PARSE, p->line_no + 1, "this is not a %s file (it reads as %s)",
            fb_forces_format_name(sel->format), fb_forces_format_name(format));
    }
    lay->format = format;
    if (format != FB_FORCES_CSV && sel->column != NULL) {
        return fb_text_parser_fail(
            p, FB_ERR_PARSE, 0,
            "a column name is for CSV files; this %s file is read by part and component",
            fb_forces_format_name(format));
    }

    /* The header of each format. */
    if (format == FB_FORCES_CSV) {
        int got = next_data_line(p, &line);
        assert(got);
        (void)got;
        return csv_header(p, &line, sel, lay, column, column_size);
    }
    if (format == FB_FORCES_OPENFOAM_COM) {
        char* save = p->next;
        long no = p->line_no;
        next_data_line(p, &line);
        fbStatus st = com_header(p, have_comment ? &comment : NULL, comment_line, &line, sel, lay,
                                 column, column_size);
        p->next = save;
        p->line_no = no;
        return st;
    }
    snprintf(column, column_size, "%s_%s", PART_NAMES[sel->part], COMPONENT_NAMES[sel->component]);
    lay->header_line = comment_line;
    return FB_OK;
}

/* Parses `length` bytes of zero-terminated, writable text. */
static fbStatus parse_buffer(char* text, size_t length, const char* name, const fbForceSelect* sel,
                             fbForceSignal** out, char* msg, size_t msg_size) {
    Parser p = {text, text + length, text + fb_text_bom(text, length), 0, name, msg, msg_size};
    fbStatus end_st = fb_text_check_end(text, length, name, msg, msg_size);
    if (end_st != FB_OK) {
        return end_st;
    }
    Layout lay;
    memset(&lay, 0, sizeof lay);
    char column[64] = "";

    /* Format and header. */
    fbStatus status = find_layout(&p, sel, &lay, column, sizeof column);
    if (status != FB_OK) {
        return status;
    }

    /* First pass: count the data lines. */
    char* data_start = p.next;
    long data_line_no = p.line_no;
    size_t rows = 0;
    Line line = {NULL, NULL};
    while (next_data_line(&p, &line)) {
        rows++;
    }
    if (rows == 0) {
        return fb_text_parser_fail(
            &p, FB_ERR_PARSE, lay.header_line > 0 ? lay.header_line : p.line_no, "no data lines");
    }
    if (rows > LONG_MAX / 2 || rows > SIZE_MAX / sizeof(double)) {
        return fb_text_parser_fail(&p, FB_ERR_PARSE, 0, "too many data lines (%zu)", rows);
    }
    fbForceSignal* sig = signal_create(rows);
    if (sig == NULL) {
        return fb_text_parser_fail(&p, FB_ERR_NOMEM, 0, "out of memory for %zu samples", rows);
    }
    sig->format = lay.format;
    snprintf(sig->column, sizeof sig->column, "%s", column);

    /* Second pass: each line's time and force; time must increase. */
    p.next = data_start;
    p.line_no = data_line_no;
    int groups = 0, vectors = 0;
    for (size_t r = 0; r < rows && status == FB_OK; r++) {
        int got = next_data_line(&p, &line);
        assert(got);
        (void)got;
        double t = 0.0, f = 0.0;
        if (lay.format == FB_FORCES_OPENFOAM_ORG) {
            status = org_line(&p, &line, sel, &t, &f, &groups, &vectors);
            if (status == FB_OK && r == 0) {
                lay.groups = groups;
                lay.vectors = vectors;
            } else if (status == FB_OK && (groups != lay.groups || vectors != lay.vectors)) {
                status = fb_text_parser_fail(
                    &p, FB_ERR_PARSE, p.line_no,
                    "%d group%s of %d vectors, the first line has %d of %d%s", groups,
                    groups == 1 ? "" : "s", vectors, lay.groups, lay.vectors,
                    groups < lay.groups ? " (truncated line?)" : "");
            }
        } else {
            status = columns_line(&p, &lay, &line, &t, &f);
        }
        if (status == FB_OK && r > 0 && !(t > sig->t[r - 1])) {
            status =
                fb_text_parser_fail(&p, FB_ERR_PARSE, p.line_no,
                                    "time %.17g is not after the previous %.17g", t, sig->t[r - 1]);
        }
        sig->t[r] = t;
        sig->f[r] = f;
    }
    if (status != FB_OK) {
        fb_forces_destroy(sig);
        return status;
    }
    *out = sig;
    return FB_OK;
}

/* Checks the selection; writes "name: sentence" on failure. */
static fbStatus check_select(const char* name, const fbForceSelect* sel, char* msg,
                             size_t msg_size) {
    if (sel->component < 0 || sel->component > 2 || (int)sel->part < 0 || (int)sel->part > 2 ||
        (int)sel->format < 0 || (int)sel->format > 3) {
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "%s: invalid component, part or format", name);
        }
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

fbForceSelect fb_forces_select_default(void) {
    fbForceSelect s = {FB_FORCES_AUTO, NULL, 0, FB_FORCE_TOTAL};
    return s;
}

fbStatus fb_forces_parse(const char* text, size_t length, const char* name,
                         const fbForceSelect* select, fbForceSignal** out, char* msg,
                         size_t msg_size) {
    assert(out != NULL && (text != NULL || length == 0));
    *out = NULL;
    fbForceSelect def = fb_forces_select_default();
    const fbForceSelect* sel = select != NULL ? select : &def;
    name = name != NULL ? name : "forces";
    fbStatus status = check_select(name, sel, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }

    /* Parse a private, zero-terminated copy. */
    char* copy = fb_text_copy(text, length, name, msg, msg_size);
    if (copy == NULL) {
        return FB_ERR_NOMEM;
    }
    status = parse_buffer(copy, length, name, sel, out, msg, msg_size);
    free(copy);
    return status;
}

fbStatus fb_forces_read(const char* path, const fbForceSelect* select, fbForceSignal** out,
                        char* msg, size_t msg_size) {
    assert(path != NULL && out != NULL);
    *out = NULL;
    fbForceSelect def = fb_forces_select_default();
    const fbForceSelect* sel = select != NULL ? select : &def;
    fbStatus status = check_select(path, sel, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }

    /* The file, whole. */
    char* text = NULL;
    size_t length = 0;
    status = fb_text_read_file(path, &text, &length, NULL, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }

    /* Parse it in place. */
    status = parse_buffer(text, length, path, sel, out, msg, msg_size);
    free(text);
    return status;
}

void fb_forces_destroy(fbForceSignal* signal) {
    if (signal == NULL) {
        return;
    }
    free(signal->t);
    free(signal->f);
    free(signal);
}

const char* fb_forces_format_name(fbForceFormat format) {
    switch (format) {
        case FB_FORCES_CSV:
            return "csv";
        case FB_FORCES_OPENFOAM_COM:
            return "openfoam.com";
        case FB_FORCES_OPENFOAM_ORG:
            return "openfoam.org";
        default:
            return "auto";
    }
}

fbStatus fb_forces_part_parse(const char* text, fbForcePart* part) {
    for (int i = 0; i < 3; i++) {
        if (text != NULL && strcmp(text, PART_NAMES[i]) == 0) {
            *part = (fbForcePart)i;
            return FB_OK;
        }
    }
    return FB_ERR_INVALID;
}

fbStatus fb_forces_component_parse(const char* text, int* component) {
    for (int i = 0; i < 3; i++) {
        if (text != NULL && strcmp(text, COMPONENT_NAMES[i]) == 0) {
            *component = i;
            return FB_OK;
        }
    }
    return FB_ERR_INVALID;
}
