/* Motion records: the CSV reader behind `freeboard loads --motions`.
 *
 * The text is read in one go into a private, zero-terminated buffer, then parsed in two linear
 * passes: the first finds the header and counts the data rows, so that every array is allocated
 * once at its final size; the second parses the rows into them. Fields are split at commas
 * (no quoting in data rows); spaces, tabs and a trailing CR around a field are ignored.
 */
#include <assert.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/frame.h>
#include <freeboard/motions.h>

#include "series_private.h"
#include "textfile.h"
#include <freeboard/numeric.h>

/* What a column of the file is used for. Values >= ROLE_CELL are per-cell elevations:
 * ROLE_CELL + k - 1 for column zeta_k. */
enum {
    ROLE_UNKNOWN = -3,  /* not a column of freeboard's: refused with a suggestion */
    ROLE_BAD_CELL = -2, /* zeta_ and a number with a leading zero: refused */
    ROLE_IGNORED = -1,
    ROLE_T = 0,
    ROLE_ETA3,
    ROLE_ETA4,
    ROLE_ETA5,
    ROLE_ACC3,
    ROLE_ACC4,
    ROLE_ACC5,
    ROLE_ZETA,
    ROLE_CELL
};

/* Names of the fixed columns, indexed by role. */
static const char* const ROLE_NAMES[ROLE_CELL] = {
    "t", "eta3", "eta4", "eta5", "eta3_acc", "eta4_acc", "eta5_acc", "zeta",
};

/* The other columns of freeboard's own timeseries.csv (and of `freeboard loads`' output): known,
 * not used, skipped without a word, so that a run's record can be read back. */
static const char* const OUTPUT_NAMES[] = {
    "eta1",          "eta2",    "eta6",       "chi_max", "H_max", "wet_cells",
    "clearance_min", "Fz_deck", "Mx_deck",    "My_deck", "dFz",   "dMx",
    "dMy",           "Fz_exc",  "iterations", "Fz",      "Mx",    "My",
};
#define OUTPUT_COUNT ((int)(sizeof OUTPUT_NAMES / sizeof OUTPUT_NAMES[0]))

/* One line of the text: [begin, end), without its newline. */
typedef struct Line {
    char* begin;
    char* end;
} Line;

/* The state of one parse: the text, where we are in it, and where messages go. */
typedef fbTextParser Parser;

/* Reads the next line that is neither blank nor a comment. Returns 0 at the end of the text. */
static int next_line(Parser* p, Line* line) {
    while (p->next < p->end) {
        /* Cut the line at its newline (CR is trimmed with the other blanks). */
        char* begin = p->next;
        char* newline = memchr(begin, '\n', (size_t)(p->end - begin));
        char* stop = newline != NULL ? newline : p->end;
        p->next = newline != NULL ? newline + 1 : p->end;
        p->line_no++;

        /* Skip blank lines and comments. */
        char* first = begin;
        while (first < stop && fb_text_is_blank(*first)) {
            first++;
        }
        if (first == stop || *first == '#') {
            continue;
        }
        line->begin = begin;
        line->end = stop;
        return 1;
    }
    return 0;
}

/* Number of fields of a line: its commas plus one. */
static size_t count_fields(const Line* line) {
    size_t fields = 1;
    for (const char* c = line->begin; c < line->end; c++) {
        fields += *c == ',';
    }
    return fields;
}

/* Role of the header name [begin, end): a fixed role, ROLE_CELL with k in `cell` for zeta_k (k
 * may be 0 or out of range: the caller checks), ROLE_BAD_CELL, ROLE_IGNORED (an output column
 * of freeboard's) or ROLE_UNKNOWN. */
static int role_of(const char* begin, const char* end, long* cell) {
    size_t len = (size_t)(end - begin);
    for (int r = 0; r < ROLE_CELL; r++) {
        if (strlen(ROLE_NAMES[r]) == len && memcmp(ROLE_NAMES[r], begin, len) == 0) {
            return r;
        }
    }
    for (int r = 0; r < OUTPUT_COUNT; r++) {
        if (strlen(OUTPUT_NAMES[r]) == len && memcmp(OUTPUT_NAMES[r], begin, len) == 0) {
            return ROLE_IGNORED;
        }
    }

    /* zeta_<digits>: a per-cell column, written without leading zeros. */
    static const char prefix[] = "zeta_";
    size_t plen = sizeof prefix - 1;
    if (len <= plen || memcmp(begin, prefix, plen) != 0) {
        return ROLE_UNKNOWN;
    }
    /* zeta_-1, zeta_+2: a cell number with a sign, refused as cell 0 is (never ignored). */
    const char* digits = begin + plen;
    int sign = *digits == '-' || *digits == '+';
    digits += sign;
    long k = 0;
    for (const char* c = digits; c < end; c++) {
        if (*c < '0' || *c > '9' || (sign && digits == end)) {
            return ROLE_UNKNOWN; /* zeta_max, zeta_rel, ...: not ours */
        }
        if (k > (LONG_MAX - 9) / 10) {
            k = LONG_MAX / 10; /* saturate: far beyond any cell count */
        } else {
            k = 10 * k + (*c - '0');
        }
    }
    if (sign && digits == end) {
        return ROLE_UNKNOWN;
    }
    if (begin[plen] == '0' && len > plen + 1) {
        return ROLE_BAD_CELL;
    }
    *cell = sign ? 0 : k;
    return ROLE_CELL;
}

/* The header: each column's role and which roles are present. */
typedef struct Header {
    size_t columns; /* number of fields in the header */
    int* role;      /* role of each column, `columns` values (owned) */
    int present[ROLE_CELL];
    int per_cell; /* 1 when zeta_1 .. zeta_N are present */
    long line_no;
} Header;

/* The error for an unknown column [b, e): the nearest name freeboard reads (a name that differs
 * only in case, underscores or by a letter or two), else the list. */
static fbStatus unknown_column(const Parser* p, long line_no, const char* b, const char* e) {
    char typed[64], squeezed[64];
    int len = fb_text_quote_length(b, e);
    snprintf(typed, sizeof typed, "%.*s", len < 63 ? len : 63, b);

    /* Without case and underscores first (eta_3, ETA4), then by edit distance. */
    size_t n = 0;
    for (const char* c = typed; *c != '\0' && n + 1 < sizeof squeezed; c++) {
        if (*c != '_' && *c != '-' && *c != ' ') {
            squeezed[n++] = (char)(*c >= 'A' && *c <= 'Z' ? *c - 'A' + 'a' : *c);
        }
    }
    squeezed[n] = '\0';
    const char* near = NULL;
    for (int r = 0; r < ROLE_CELL && near == NULL; r++) {
        char name[16];
        size_t m = 0;
        for (const char* c = ROLE_NAMES[r]; *c != '\0'; c++) {
            if (*c != '_') {
                name[m++] = *c;
            }
        }
        name[m] = '\0';
        near = strcmp(name, squeezed) == 0 ? ROLE_NAMES[r] : NULL;
    }
    if (near == NULL) {
        near = fb_text_suggest(typed, ROLE_NAMES, ROLE_CELL);
    }
    if (near != NULL) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, line_no,
                                   "column '%s%s' is not one freeboard reads; did you mean '%s'?",
                                   typed, fb_text_ellipsis(b, e), near);
    }
    return fb_text_parser_fail(p, FB_ERR_PARSE, line_no,
                               "column '%s%s' is not one freeboard reads: the columns are t, "
                               "eta3, eta4, eta5, eta3_acc, eta4_acc, eta5_acc and zeta or "
                               "zeta_1 .. zeta_N (and the other columns of freeboard's "
                               "timeseries.csv, skipped)",
                               typed, fb_text_ellipsis(b, e));
}

/* Parses the header line: names, duplicates and the per-cell set. */
static fbStatus parse_header(const Parser* p, const Line* line, int cell_count, Header* h) {
    h->line_no = p->line_no;
    h->columns = count_fields(line);
    if (h->columns == 1 && fb_text_semicolons(line->begin, line->end)) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, h->line_no, "%s", FB_TEXT_SEMICOLON_HINT);
    }
    h->role = malloc(h->columns * sizeof *h->role);
    if (h->role == NULL) {
        return fb_text_parser_fail(p, FB_ERR_NOMEM, 0, "out of memory");
    }

    /* Which zeta_k columns we have seen: one flag per cell. */
    unsigned char* seen = calloc((size_t)cell_count, 1);
    if (seen == NULL) {
        return fb_text_parser_fail(p, FB_ERR_NOMEM, 0, "out of memory");
    }

    /* Give each column its role, refusing a used name twice. */
    fbStatus status = FB_OK;
    char* begin = line->begin;
    for (size_t j = 0; j < h->columns && status == FB_OK; j++) {
        char* comma = memchr(begin, ',', (size_t)(line->end - begin));
        char* stop = comma != NULL ? comma : line->end;
        char* b = begin;
        char* e = stop;
        fb_text_trim(&b, &e);
        if (e - b >= 2 && *b == '"' && e[-1] == '"') {
            b++;
            e--;
            fb_text_trim(&b, &e);
        }
        long k = 0;
        int role = role_of(b, e, &k);
        int len = fb_text_quote_length(b, e);
        if (role == ROLE_BAD_CELL) {
            status = fb_text_parser_fail(
                p, FB_ERR_PARSE, h->line_no,
                "column '%.*s': cell numbers are written without leading zeros", len, b);
        } else if (role == ROLE_CELL) {
            if (k < 1) {
                status = fb_text_parser_fail(p, FB_ERR_PARSE, h->line_no,
                                             "column '%.*s': cells are numbered from 1", len, b);
            } else if (k > cell_count) {
                status = fb_text_parser_fail(
                    p, FB_ERR_PARSE, h->line_no,
                    "column '%.*s' exceeds the case's %d cells (zeta_1 .. zeta_%d)", len, b,
                    cell_count, cell_count);
            } else if (seen[k - 1]) {
                status = fb_text_parser_fail(p, FB_ERR_PARSE, h->line_no,
                                             "column '%.*s' appears twice", len, b);
            } else {
                seen[k - 1] = 1;
                h->per_cell = 1;
                h->role[j] = ROLE_CELL + (int)(k - 1);
            }
        } else if (role == ROLE_UNKNOWN) {
            status = unknown_column(p, h->line_no, b, e);
        } else if (role >= 0) {
            if (h->present[role]) {
                status = fb_text_parser_fail(p, FB_ERR_PARSE, h->line_no,
                                             "column '%s' appears twice", ROLE_NAMES[role]);
            }
            h->present[role] = 1;
            h->role[j] = role;
        } else {
            h->role[j] = ROLE_IGNORED;
        }
        begin = stop + 1;
    }

    /* Time is required. */
    if (status == FB_OK && !h->present[ROLE_T]) {
        status = fb_text_parser_fail(p, FB_ERR_PARSE, h->line_no, "no column 't' in the header");
    }

    /* Per-cell elevations: all of zeta_1 .. zeta_N or none. */
    if (status == FB_OK && h->per_cell) {
        for (int k = 0; k < cell_count; k++) {
            if (!seen[k]) {
                status = fb_text_parser_fail(
                    p, FB_ERR_PARSE, h->line_no,
                    "no column 'zeta_%d' in the header (per-cell elevations need all "
                    "of zeta_1 .. zeta_%d)",
                    k + 1, cell_count);
                break;
            }
        }
    }

    /* With per-cell columns, a `zeta` column is not used (and not checked). */
    if (status == FB_OK && h->per_cell && h->present[ROLE_ZETA]) {
        for (size_t j = 0; j < h->columns; j++) {
            if (h->role[j] == ROLE_ZETA) {
                h->role[j] = ROLE_IGNORED;
            }
        }
        h->present[ROLE_ZETA] = 0;
    }
    free(seen);
    return status;
}

/* Allocates a record of `rows` rows with `cells` elevations per row, all zero. */
static fbMotionRecord* record_create(size_t rows, int cells) {
    fbMotionRecord* r = calloc(1, sizeof *r);
    if (r == NULL) {
        return NULL;
    }
    r->rows = (int)rows;
    r->cells = cells;
    size_t n = rows > 0 ? rows : 1;
    r->t = calloc(n, sizeof *r->t);
    int ok = r->t != NULL;
    for (int k = 0; k < 3; k++) {
        r->eta[k] = calloc(n, sizeof *r->eta[k]);
        r->acc[k] = calloc(n, sizeof *r->acc[k]);
        ok = ok && r->eta[k] != NULL && r->acc[k] != NULL;
    }
    r->zeta = calloc(n * (size_t)cells, sizeof *r->zeta);
    if (!ok || r->zeta == NULL) {
        fb_motions_destroy(r);
        return NULL;
    }
    return r;
}

/* Where the previous row's time was written, for the message when time does not increase. */
typedef struct TimeText {
    const char* begin;
    const char* end;
} TimeText;

/* Name of the column with role `role` into buf. */
static void column_name(int role, char* buf, size_t size) {
    if (role < ROLE_CELL) {
        snprintf(buf, size, "%s", ROLE_NAMES[role]);
    } else {
        snprintf(buf, size, "zeta_%d", role - ROLE_CELL + 1);
    }
}

/* Parses one data row into row `r` of the record. */
static fbStatus parse_row(const Parser* p, const Header* h, const Line* line, int cell_count,
                          fbMotionRecord* rec, size_t r, TimeText* previous) {
    /* Field count first: it decides how the rest of the row is read. */
    size_t fields = count_fields(line);
    if (fields != h->columns) {
        return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no, "%zu field%s, the header has %zu",
                                   fields, fields == 1 ? "" : "s", h->columns);
    }

    /* Each used field: one finite number, stored where its role says. Ignored fields are
     * skipped unread. */
    char* field = line->begin;
    for (size_t j = 0; j < h->columns; j++) {
        char* comma = memchr(field, ',', (size_t)(line->end - field));
        char* b = field;
        char* e = comma != NULL ? comma : line->end;
        int role = h->role[j];
        field = e + 1;
        if (role == ROLE_IGNORED) {
            continue;
        }

        /* The number: the field is cut with a NUL for strtod, then restored. */
        fb_text_trim(&b, &e);
        char saved = *e;
        *e = '\0';
        double v = 0.0;
        int ok = fb_text_number(b, e, &v);
        *e = saved;
        if (!ok) {
            char name[32];
            column_name(role, name, sizeof name);
            return fb_text_parser_fail(p, FB_ERR_PARSE, p->line_no,
                                       "column '%s': '%.*s%s' is not a number", name,
                                       fb_text_quote_length(b, e), b, fb_text_ellipsis(b, e));
        }

        /* Store it where its role says; time must increase strictly. */
        double* zeta_row = rec->zeta + r * (size_t)rec->cells;
        if (role == ROLE_T) {
            if (r > 0 && !(v > rec->t[r - 1])) {
                return fb_text_parser_fail(
                    p, FB_ERR_PARSE, p->line_no, "time %.*s%s is not after the previous %.*s%s",
                    fb_text_quote_length(b, e), b, fb_text_ellipsis(b, e),
                    fb_text_quote_length(previous->begin, previous->end), previous->begin,
                    fb_text_ellipsis(previous->begin, previous->end));
            }
            rec->t[r] = v;
            previous->begin = b;
            previous->end = e;
        } else if (role <= ROLE_ETA5) {
            rec->eta[role - ROLE_ETA3][r] = v;
        } else if (role <= ROLE_ACC5) {
            rec->acc[role - ROLE_ACC3][r] = v;
        } else if (role == ROLE_ZETA) {
            for (int i = 0; i < cell_count; i++) {
                zeta_row[i] = v;
            }
        } else {
            zeta_row[role - ROLE_CELL] = v;
        }
    }
    return FB_OK;
}

/* Fills missing accelerations by finite differences, then maps motions and accelerations from
 * the file's frame to freeboard's body frame. */
static fbStatus finish_record(const Parser* p, const Header* h, fbFrame frame,
                              fbMotionRecord* rec) {
    /* Missing accelerations: second derivative of the motion, in the file's frame (the map is
     * linear, so differentiating before or after it is the same). */
    for (int k = 0; k < 3; k++) {
        rec->given_eta[k] = h->present[ROLE_ETA3 + k];
        rec->given_acc[k] = h->present[ROLE_ACC3 + k];
        if (rec->given_acc[k] || !rec->given_eta[k]) {
            continue; /* given, or a missing motion: zero, and so is its acceleration */
        }
        if (fb_second_derivative(rec->rows, rec->t, rec->eta[k], rec->acc[k]) != FB_OK) {
            return fb_text_parser_fail(p, FB_ERR_INVALID, 0, "time does not increase");
        }
        for (int r = 0; r < rec->rows; r++) {
            if (!isfinite(rec->acc[k][r])) {
                return fb_text_parser_fail(
                    p, FB_ERR_NUMERIC, 0,
                    "the acceleration computed from column '%s' is not finite at time "
                    "%.17g s (time steps too small?); give column '%s'",
                    ROLE_NAMES[ROLE_ETA3 + k], rec->t[r], ROLE_NAMES[ROLE_ACC3 + k]);
            }
        }
    }

    /* Map each row's (0, 0, eta3, eta4, eta5, 0) and its accelerations to the body frame. */
    for (int r = 0; r < rec->rows; r++) {
        double m[6] = {0.0, 0.0, rec->eta[0][r], rec->eta[1][r], rec->eta[2][r], 0.0};
        double a[6] = {0.0, 0.0, rec->acc[0][r], rec->acc[1][r], rec->acc[2][r], 0.0};
        fb_frame_motion_to_body(frame, m, m);
        fb_frame_motion_to_body(frame, a, a);
        for (int k = 0; k < 3; k++) {
            rec->eta[k][r] = m[2 + k];
            rec->acc[k][r] = a[2 + k];
        }
    }
    rec->has_zeta = h->per_cell || h->present[ROLE_ZETA];
    rec->per_cell = h->per_cell;
    return FB_OK;
}

/* Parses `length` bytes of zero-terminated, writable text. Owns nothing. */
static fbStatus parse_buffer(char* text, size_t length, const char* name, int cell_count,
                             fbFrame frame, fbMotionRecord** out, char* msg, size_t msg_size) {
    Parser p = {text, text + length, text + fb_text_bom(text, length), 0, name, msg, msg_size};
    fbStatus end_st = fb_text_check_end(text, length, name, msg, msg_size);
    if (end_st != FB_OK) {
        return end_st;
    }
    Header h;
    memset(&h, 0, sizeof h);
    Line line;

    /* Header: the first line that is not blank or a comment. */
    if (!next_line(&p, &line)) {
        return fb_text_parser_fail(&p, FB_ERR_PARSE, p.line_no > 0 ? p.line_no : 1,
                                   "no header line (the file is empty)");
    }
    fbStatus status = parse_header(&p, &line, cell_count, &h);
    if (status != FB_OK) {
        free(h.role);
        return status;
    }

    /* First pass: count the data rows, so that the record is allocated once. */
    char* data_start = p.next;
    long data_line_no = p.line_no;
    size_t rows = 0;
    while (next_line(&p, &line)) {
        rows++;
    }
    if (rows == 0) {
        free(h.role);
        return fb_text_parser_fail(&p, FB_ERR_PARSE, h.line_no, "no data rows");
    }
    if (rows > INT_MAX || rows > SIZE_MAX / sizeof(double) / (size_t)cell_count) {
        free(h.role);
        return fb_text_parser_fail(&p, FB_ERR_PARSE, h.line_no, "too many data rows (%zu)", rows);
    }
    fbMotionRecord* rec = record_create(rows, cell_count);
    if (rec == NULL) {
        free(h.role);
        return fb_text_parser_fail(&p, FB_ERR_NOMEM, 0, "out of memory for %zu rows", rows);
    }

    /* Second pass: parse each row. */
    p.next = data_start;
    p.line_no = data_line_no;
    TimeText previous = {p.text, p.text};
    for (size_t r = 0; r < rows && status == FB_OK; r++) {
        int got = next_line(&p, &line);
        assert(got);
        (void)got;
        status = parse_row(&p, &h, &line, cell_count, rec, r, &previous);
    }

    /* Accelerations and frame. */
    if (status == FB_OK) {
        status = finish_record(&p, &h, frame, rec);
    }
    free(h.role);
    if (status != FB_OK) {
        fb_motions_destroy(rec);
        return status;
    }
    *out = rec;
    return FB_OK;
}

/* Checks the arguments shared by read and parse. */
static fbStatus check_arguments(const char* name, int cell_count, fbFrame frame, char* msg,
                                size_t msg_size) {
    if (cell_count < 1) {
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "%s: cell count %d is not positive", name, cell_count);
        }
        return FB_ERR_INVALID;
    }
    if (frame != FB_FRAME_FREEBOARD && frame != FB_FRAME_MEMO && frame != FB_FRAME_LONG_X) {
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "%s: unknown frame %d", name, (int)frame);
        }
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

fbStatus fb_motions_parse(const char* text, size_t length, const char* name, int cell_count,
                          fbFrame frame, fbMotionRecord** out, char* msg, size_t msg_size) {
    assert(out != NULL && (text != NULL || length == 0));
    *out = NULL;
    if (name == NULL) {
        name = "motions";
    }
    fbStatus status = check_arguments(name, cell_count, frame, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }

    /* Parse a private, zero-terminated copy (fields are cut in place). */
    char* copy = fb_text_copy(text, length, name, msg, msg_size);
    if (copy == NULL) {
        return FB_ERR_NOMEM;
    }
    status = parse_buffer(copy, length, name, cell_count, frame, out, msg, msg_size);
    free(copy);
    return status;
}

fbStatus fb_motions_read(const char* path, int cell_count, fbFrame frame, fbMotionRecord** out,
                         char* msg, size_t msg_size) {
    assert(path != NULL && out != NULL);
    *out = NULL;
    fbStatus status = check_arguments(path, cell_count, frame, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }

    /* The file, whole; a NetCDF time series (timeseries.nc) as the CSV of its columns. */
    char* text = NULL;
    size_t length = 0;
#ifndef FB_CORE_ONLY
    int netcdf = 0;
    status = fb_series_csv_text(path, &text, &length, &netcdf, msg, msg_size);
    if (status != FB_OK || netcdf) {
        if (status == FB_OK) {
            status = fb_motions_parse(text, length, path, cell_count, frame, out, msg, msg_size);
        }
        free(text);
        return status;
    }
#endif
    status = fb_text_read_file(path, &text, &length, NULL, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }

    /* Parse it in place. */
    status = parse_buffer(text, length, path, cell_count, frame, out, msg, msg_size);
    free(text);
    return status;
}

void fb_motions_destroy(fbMotionRecord* record) {
    if (record == NULL) {
        return;
    }
    free(record->t);
    for (int k = 0; k < 3; k++) {
        free(record->eta[k]);
        free(record->acc[k]);
    }
    free(record->zeta);
    free(record);
}

const double* fb_motions_zeta_row(const fbMotionRecord* record, int row) {
    assert(record != NULL && row >= 0 && row < record->rows);
    return record->zeta + (size_t)row * (size_t)record->cells;
}
