/* Reading a time series back (series.h): CSV with a header `t,...`, or NetCDF with a `time`
 * coordinate, into named columns. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <freeboard/series.h>
#include <netcdf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "numtext.h"
#include "series_private.h"
#include "textfile.h"

void fb_series_table_free(fbSeriesTable* t) {
    if (!t) {
        return;
    }
    for (int c = 0; t->names && c < t->columns; ++c) {
        free(t->names[c]);
    }
    free(t->names);
    free(t->t);
    free(t->values);
    memset(t, 0, sizeof *t);
}

int fb_series_table_find(const fbSeriesTable* t, const char* name) {
    for (int c = 0; c < t->columns; ++c) {
        if (strcmp(t->names[c], name) == 0) {
            return c;
        }
    }
    return -1;
}

/* ---- CSV --------------------------------------------------------------------------------- */

/* The header's names after `t` (a UTF-8 byte-order mark before it is skipped). */
static fbStatus csv_header(char* line, const char* path, fbSeriesTable* t, char* msg,
                           size_t msg_size) {
    if ((unsigned char)line[0] == 0xEF && (unsigned char)line[1] == 0xBB &&
        (unsigned char)line[2] == 0xBF) {
        line += 3;
    }
    int fields = 1;
    for (const char* p = line; *p; ++p) {
        fields += *p == ',';
    }
    char* comma = strchr(line, ',');
    char* first_end = comma ? comma : line + strlen(line);
    char* first = line;
    fb_text_trim(&first, &first_end);
    if (first_end - first != 1 || first[0] != 't') {
        return fb_text_fail(
            msg, msg_size, FB_ERR_PARSE, path, 1, "the header must start with the column 't'%s",
            strchr(line, ';') ? " (the separator is a comma, not a semicolon)" : "");
    }
    t->columns = fields - 1;
    t->names = calloc((size_t)(t->columns ? t->columns : 1), sizeof *t->names);
    if (!t->names) {
        return FB_ERR_NOMEM;
    }
    char* p = comma;
    for (int c = 0; c < t->columns; ++c) {
        char* b = p + 1;
        char* e = strchr(b, ',');
        if (!e) {
            e = b + strlen(b);
        }
        p = e;
        fb_text_trim(&b, &e);
        if (b == e) {
            return fb_text_fail(msg, msg_size, FB_ERR_PARSE, path, 1, "column %d has no name",
                                c + 2);
        }
        t->names[c] = strndup(b, (size_t)(e - b));
        if (!t->names[c]) {
            return FB_ERR_NOMEM;
        }
        if (fb_series_table_find(t, t->names[c]) != c) {
            return fb_text_fail(msg, msg_size, FB_ERR_PARSE, path, 1,
                                "the column '%s' appears twice", t->names[c]);
        }
    }
    return FB_OK;
}

static fbStatus read_csv(const char* path, char* text, size_t length, fbSeriesTable* t, char* msg,
                         size_t msg_size) {
    /* Lines: the header, then one row each. */
    long lines = 0;
    for (size_t i = 0; i < length; ++i) {
        lines += text[i] == '\n';
    }
    if (length > 0 && text[length - 1] != '\n') {
        ++lines;
    }
    char* next = text;
    char* nl = strchr(next, '\n');
    if (nl) {
        *nl = '\0';
    }
    fbStatus st = csv_header(next, path, t, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    long capacity = lines > 1 ? lines - 1 : 1;
    t->t = malloc((size_t)capacity * sizeof *t->t);
    t->values = malloc((size_t)capacity * (size_t)(t->columns ? t->columns : 1) * sizeof(double));
    double* row = malloc((size_t)(t->columns + 1) * sizeof *row);
    if (!t->t || !t->values || !row) {
        free(row);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory reading '%s'", path);
    }
    long line_no = 1;
    while (nl && nl + 1 < text + length) {
        next = nl + 1;
        ++line_no;
        nl = strchr(next, '\n');
        if (nl) {
            *nl = '\0';
        } else {
            free(row);
            return fb_text_fail(msg, msg_size, FB_ERR_PARSE, path, line_no,
                                "the last line has no end of line (the file may be cut)");
        }
        char* b = next;
        char* e = next + strlen(next);
        fb_text_trim(&b, &e);
        if (b == e) {
            continue;
        }
        char* p = next;
        for (int c = 0; c <= t->columns; ++c) {
            char* fe = strchr(p, ',');
            if (!fe) {
                fe = p + strlen(p);
            }
            if ((c < t->columns && *fe != ',') || (c == t->columns && *fe == ',')) {
                free(row);
                return fb_text_fail(msg, msg_size, FB_ERR_PARSE, path, line_no,
                                    "%s fields where the header has %d",
                                    c < t->columns ? "fewer" : "more", t->columns + 1);
            }
            char* fb = p;
            char* fend = fe;
            fb_text_trim(&fb, &fend);
            char saved = *fend;
            *fend = '\0';
            char* stop;
            errno = 0;
            row[c] = strtod(fb, &stop);
            *fend = saved;
            if (fb == fend || stop != fend) {
                free(row);
                return fb_text_fail(msg, msg_size, FB_ERR_PARSE, path, line_no,
                                    "%s: '%.*s' is not a number", c ? t->names[c - 1] : "t",
                                    fb_text_quote_length(fb, fend), fb);
            }
            p = fe + 1;
        }
        t->t[t->rows] = row[0];
        for (int c = 0; c < t->columns; ++c) {
            t->values[(size_t)c * (size_t)capacity + (size_t)t->rows] = row[c + 1];
        }
        ++t->rows;
    }
    free(row);
    /* Close up the columns to rows each. */
    for (int c = 1; c < t->columns && t->rows < capacity; ++c) {
        memmove(t->values + (size_t)c * (size_t)t->rows, t->values + (size_t)c * (size_t)capacity,
                (size_t)t->rows * sizeof(double));
    }
    return FB_OK;
}

/* ---- NetCDF ------------------------------------------------------------------------------ */

#define NCR(call, what)                                                                            \
    do {                                                                                           \
        int s_ = (call);                                                                           \
        if (s_ != NC_NOERR) {                                                                      \
            return fb_fail(FB_ERR_PARSE, msg, msg_size, "%s: %s: %s", path, what,                  \
                           nc_strerror(s_));                                                       \
        }                                                                                          \
    } while (0)

/* The CSV names of a variable over (time, dim): its freeboard_columns attribute, else
 * "<var>_<k>" for k from 1. */
static fbStatus var_names(int nc, int var, const char* vname, size_t width, char** names,
                          const char* path, char* msg, size_t msg_size) {
    size_t len = 0;
    char* list = NULL;
    if (nc_inq_attlen(nc, var, "freeboard_columns", &len) == NC_NOERR) {
        list = malloc(len + 1);
        if (!list) {
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory reading '%s'", path);
        }
        nc_get_att_text(nc, var, "freeboard_columns", list);
        list[len] = '\0';
    }
    char* p = list;
    for (size_t k = 0; k < width; ++k) {
        char buf[NC_MAX_NAME + 32];
        char* comma = p ? strchr(p, ',') : NULL;
        if (p && *p) {
            size_t n = comma ? (size_t)(comma - p) : strlen(p);
            names[k] = strndup(p, n);
            p = comma ? comma + 1 : p + n;
        } else {
            snprintf(buf, sizeof buf, width == 1 && !list ? "%s" : "%s_%zu", vname, k + 1);
            names[k] = strdup(buf);
        }
        if (!names[k]) {
            free(list);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory reading '%s'", path);
        }
    }
    if (p && *p) {
        free(list);
        return fb_fail(FB_ERR_PARSE, msg, msg_size,
                       "%s: %s: freeboard_columns names more columns than the variable has", path,
                       vname);
    }
    free(list);
    return FB_OK;
}

static fbStatus read_nc_vars(int nc, const char* path, int tdim, fbSeriesTable* t, char* msg,
                             size_t msg_size) {
    int nvars;
    NCR(nc_inq_nvars(nc, &nvars), "variables");
    /* Columns: every double variable over (time) or (time, d), but time itself. */
    int capacity = 0;
    for (int pass = 0; pass < 2; ++pass) {
        int col = 0;
        for (int v = 0; v < nvars; ++v) {
            char name[NC_MAX_NAME + 1];
            int ndims, dims[NC_MAX_VAR_DIMS];
            nc_type type;
            NCR(nc_inq_var(nc, v, name, &type, &ndims, dims, NULL), "a variable");
            if (ndims < 1 || ndims > 2 || dims[0] != tdim || strcmp(name, "time") == 0) {
                continue;
            }
            size_t width = 1;
            if (ndims == 2) {
                NCR(nc_inq_dimlen(nc, dims[1], &width), name);
            }
            if (pass == 0) {
                capacity += (int)width;
                continue;
            }
            fbStatus st = var_names(nc, v, name, width, t->names + col, path, msg, msg_size);
            if (st != FB_OK) {
                return st;
            }
            double* buf = malloc((size_t)t->rows * width * sizeof *buf + 1);
            if (!buf) {
                return FB_ERR_NOMEM;
            }
            int s_ = nc_get_var_double(nc, v, buf);
            if (s_ != NC_NOERR) {
                free(buf);
                return fb_fail(FB_ERR_PARSE, msg, msg_size, "%s: %s: %s", path, name,
                               nc_strerror(s_));
            }
            for (size_t k = 0; k < width; ++k) {
                double* out = t->values + (size_t)(col + (int)k) * (size_t)t->rows;
                for (long r = 0; r < t->rows; ++r) {
                    out[r] = buf[(size_t)r * width + k];
                }
            }
            free(buf);
            col += (int)width;
            t->columns = col;
        }
        if (pass == 0) {
            t->names = calloc((size_t)(capacity ? capacity : 1), sizeof *t->names);
            t->values =
                malloc((size_t)t->rows * (size_t)(capacity ? capacity : 1) * sizeof(double) + 1);
            if (!t->names || !t->values) {
                return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory reading '%s'", path);
            }
        }
    }
    for (int c = 0; c < t->columns; ++c) {
        if (fb_series_table_find(t, t->names[c]) != c) {
            return fb_fail(FB_ERR_PARSE, msg, msg_size, "%s: the column '%s' appears twice", path,
                           t->names[c]);
        }
    }
    return FB_OK;
}

static fbStatus read_nc(const char* path, fbSeriesTable* t, char* msg, size_t msg_size) {
    int nc, tdim, tvar;
    int s_ = nc_open(path, NC_NOWRITE, &nc);
    if (s_ != NC_NOERR) {
        return fb_fail(FB_ERR_IO, msg, msg_size, "cannot open '%s': %s", path,
                       s_ > 0 ? strerror(s_) : nc_strerror(s_));
    }
    fbStatus st = FB_OK;
    size_t rows = 0;
    if (nc_inq_dimid(nc, "time", &tdim) != NC_NOERR ||
        nc_inq_varid(nc, "time", &tvar) != NC_NOERR || nc_inq_dimlen(nc, tdim, &rows) != NC_NOERR) {
        st = fb_fail(FB_ERR_PARSE, msg, msg_size, "%s: no 'time' dimension and coordinate", path);
    }
    if (st == FB_OK) {
        t->rows = (long)rows;
        t->t = malloc(rows * sizeof *t->t + 1);
        if (!t->t) {
            st = FB_ERR_NOMEM;
        } else if ((s_ = nc_get_var_double(nc, tvar, t->t)) != NC_NOERR) {
            st = fb_fail(FB_ERR_PARSE, msg, msg_size, "%s: time: %s", path, nc_strerror(s_));
        }
    }
    if (st == FB_OK) {
        st = read_nc_vars(nc, path, tdim, t, msg, msg_size);
    }
    nc_close(nc);
    return st;
}

/* 1 when the file starts as NetCDF-4 (HDF5) or classic NetCDF does, 0 when not, -1 when it
 * cannot be opened. */
static int netcdf_magic(const char* path) {
    FILE* f = fopen(path, "rb");
    if (!f) {
        return -1;
    }
    unsigned char m[4] = {0};
    size_t got = fread(m, 1, 4, f);
    fclose(f);
    return got == 4 && ((m[0] == 0x89 && m[1] == 'H' && m[2] == 'D' && m[3] == 'F') ||
                        (m[0] == 'C' && m[1] == 'D' && m[2] == 'F'));
}

fbStatus fb_series_csv_text(const char* path, char** text, size_t* length, int* is_netcdf,
                            char* msg, size_t msg_size) {
    *text = NULL;
    *length = 0;
    *is_netcdf = netcdf_magic(path) == 1;
    if (!*is_netcdf) {
        return FB_OK;
    }
    fbSeriesTable t;
    fbStatus st = fb_series_read(path, &t, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    size_t size = 2;
    for (int c = 0; c < t.columns; ++c) {
        size += strlen(t.names[c]) + 1;
    }
    size += (size_t)t.rows * (size_t)(t.columns + 1) * FB_NUMTEXT_MAX;
    char* p = malloc(size);
    if (!p) {
        fb_series_table_free(&t);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory reading '%s'", path);
    }
    char* q = p;
    *q++ = 't';
    for (int c = 0; c < t.columns; ++c) {
        q += sprintf(q, ",%s", t.names[c]);
    }
    *q++ = '\n';
    for (long r = 0; r < t.rows; ++r) {
        q += fb_numtext_g17(t.t[r], q);
        for (int c = 0; c < t.columns; ++c) {
            *q++ = ',';
            q += fb_numtext_g17(t.values[(size_t)c * (size_t)t.rows + (size_t)r], q);
        }
        *q++ = '\n';
    }
    *q = '\0';
    fb_series_table_free(&t);
    *text = p;
    *length = (size_t)(q - p);
    return FB_OK;
}

fbStatus fb_series_read(const char* path, fbSeriesTable* out, char* msg, size_t msg_size) {
    memset(out, 0, sizeof *out);
    int magic = netcdf_magic(path);
    if (magic < 0) {
        return fb_fail(FB_ERR_IO, msg, msg_size, "cannot open '%s': %s", path, strerror(errno));
    }
    fbStatus st;
    if (magic == 1) {
        st = read_nc(path, out, msg, msg_size);
    } else {
        char* text = NULL;
        size_t length = 0;
        st = fb_text_read_file(path, &text, &length, NULL, msg, msg_size);
        if (st == FB_OK) {
            st = read_csv(path, text, length, out, msg, msg_size);
        }
        free(text);
    }
    if (st == FB_ERR_NOMEM) {
        fb_fail(st, msg, msg_size, "out of memory reading '%s'", path);
    }
    if (st != FB_OK) {
        fb_series_table_free(out);
    }
    return st;
}
