/* Spectrum tables from files (the io layer of waves.h): CSV with columns w [rad/s] and
 * S [m^2 s/rad], and the loading of every table a wave definition names.
 */
#include <freeboard/waves.h>
#include <freeboard/waves_io.h>

#include "textfile.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "textfile.h"

/** Largest table file read [bytes] and most points. */
#define MAX_TABLE_FILE (16u << 20)
#define MAX_TABLE_POINTS 1000000

struct fbWaveTables {
    int count;
    fbSpectrumTable* tables[FB_WAVE_MAX_SEA_STATES + 1];
};

/* Trims blanks at both ends of [*b, *e). */
static void trim(const char** b, const char** e) {
    while (*b < *e && (**b == ' ' || **b == '\t' || **b == '\r')) {
        (*b)++;
    }
    while (*e > *b && ((*e)[-1] == ' ' || (*e)[-1] == '\t' || (*e)[-1] == '\r')) {
        (*e)--;
    }
}

void fb_spectrum_table_destroy(fbSpectrumTable* table) {
    if (table == NULL) {
        return;
    }
    free(table->w);
    free(table->S);
    free(table);
}

fbStatus fb_spectrum_table_parse(const char* text, size_t length, const char* name,
                                 fbSpectrumTable** out, char* msg, size_t msg_size) {
    assert(out != NULL && (text != NULL || length == 0));
    *out = NULL;
    name = name != NULL ? name : "(string)";
    fbStatus end_st = fb_text_check_end(text, length, name, msg, msg_size);
    if (end_st != FB_OK) {
        return end_st;
    }
    fbSpectrumTable* t = calloc(1, sizeof *t);
    if (t == NULL) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the spectrum table");
    }
    int capacity = 0, col_w = -1, col_S = -1, columns = 0, header = 0, line = 0;
    const char* p = text + fb_text_bom(text, length);
    const char* end = text + length;
    fbStatus st = FB_OK;

    /* Line by line: skip blanks and comments, the header names the columns. */
    while (st == FB_OK && p < end) {
        const char* eol = memchr(p, '\n', (size_t)(end - p));
        const char* le = eol != NULL ? eol : end;
        const char* lb = p;
        p = eol != NULL ? eol + 1 : end;
        line++;
        trim(&lb, &le);
        if (lb == le || *lb == '#') {
            continue;
        }
        if (!header && fb_text_semicolons(lb, le)) {
            st = fb_fail(FB_ERR_PARSE, msg, msg_size, "%s:%d: %s", name, line,
                         FB_TEXT_SEMICOLON_HINT);
            break;
        }
        int field = 0;
        double w = NAN, S = NAN;
        for (const char* f = lb; f <= le && st == FB_OK; field++) {
            const char* fe = memchr(f, ',', (size_t)(le - f));
            if (fe == NULL) {
                fe = le;
            }
            const char* fb = f;
            const char* fend = fe;
            trim(&fb, &fend);
            size_t n = (size_t)(fend - fb);
            if (!header) {
                if (n == 1 && fb[0] == 'w') {
                    col_w = field;
                } else if (n == 1 && fb[0] == 'S') {
                    col_S = field;
                }
            } else if (field == col_w || field == col_S) {
                char buf[64];
                char* stop = NULL;
                if (n == 0 || n >= sizeof buf) {
                    st = fb_fail(FB_ERR_PARSE, msg, msg_size, "%s:%d: column %d: not a number",
                                 name, line, field + 1);
                    break;
                }
                memcpy(buf, fb, n);
                buf[n] = '\0';
                double v = strtod(buf, &stop);
                if (!fb_text_decimal(buf, n) || stop == buf || *stop != '\0' || !isfinite(v)) {
                    st = fb_fail(FB_ERR_PARSE, msg, msg_size,
                                 "%s:%d: column %d: '%s' is not a number", name, line, field + 1,
                                 buf);
                    break;
                }
                if (field == col_w) {
                    w = v;
                } else {
                    S = v;
                }
            }
            f = fe + 1;
        }
        if (st != FB_OK) {
            break;
        }
        if (!header) {
            header = 1;
            columns = field;
            if (col_w < 0 || col_S < 0) {
                st = fb_fail(FB_ERR_PARSE, msg, msg_size,
                             "%s:%d: the header must name the columns w [rad/s] and S [m^2 s/rad]",
                             name, line);
            }
            continue;
        }
        if (field != columns) {
            st = fb_fail(FB_ERR_PARSE, msg, msg_size, "%s:%d: %d fields, the header has %d", name,
                         line, field, columns);
            break;
        }

        /* One point: w positive and increasing, S >= 0. */
        if (!(w > 0.0) || (t->count > 0 && !(w > t->w[t->count - 1]))) {
            st = fb_fail(FB_ERR_INVALID, msg, msg_size,
                         "%s:%d: w must be positive and increase strictly, got %g", name, line, w);
            break;
        }
        if (!(S >= 0.0)) {
            st = fb_fail(FB_ERR_INVALID, msg, msg_size, "%s:%d: S must be >= 0, got %g", name, line,
                         S);
            break;
        }
        if (t->count == capacity) {
            int cap = capacity ? 2 * capacity : 64;
            double* nw = cap <= MAX_TABLE_POINTS ? realloc(t->w, (size_t)cap * sizeof *nw) : NULL;
            if (nw != NULL) {
                t->w = nw;
            }
            double* nS = nw != NULL ? realloc(t->S, (size_t)cap * sizeof *nS) : NULL;
            if (nS == NULL) {
                st = cap > MAX_TABLE_POINTS
                         ? fb_fail(FB_ERR_INVALID, msg, msg_size, "%s: more than %d points", name,
                                   MAX_TABLE_POINTS)
                         : fb_fail(FB_ERR_NOMEM, msg, msg_size, "%s: out of memory", name);
                break;
            }
            t->S = nS;
            capacity = cap;
        }
        t->w[t->count] = w;
        t->S[t->count] = S;
        t->count++;
    }

    /* At least two points. */
    if (st == FB_OK && t->count < 2) {
        st = fb_fail(FB_ERR_PARSE, msg, msg_size,
                     "%s: a spectrum table needs at least 2 points, got %d", name, t->count);
    }
    if (st != FB_OK) {
        fb_spectrum_table_destroy(t);
        return st;
    }
    *out = t;
    return FB_OK;
}

fbStatus fb_spectrum_table_read(const char* path, fbSpectrumTable** out, char* msg,
                                size_t msg_size) {
    assert(path != NULL && out != NULL);
    *out = NULL;
    FILE* f = fopen(path, "rb");
    if (f == NULL) {
        return fb_fail(FB_ERR_IO, msg, msg_size, "cannot open spectrum file '%s': %s", path,
                       strerror(errno));
    }

    /* The whole file, in growing chunks. */
    size_t size = 0, capacity = 0;
    char* buf = NULL;
    fbStatus st = FB_OK;
    for (;;) {
        if (size == capacity) {
            size_t grown = capacity ? 2 * capacity : 4096;
            char* bigger = grown <= MAX_TABLE_FILE ? realloc(buf, grown) : NULL;
            if (bigger == NULL) {
                st = fb_fail(FB_ERR_IO, msg, msg_size, "cannot read spectrum file '%s': %s", path,
                             grown > MAX_TABLE_FILE ? "larger than 16 MiB" : "out of memory");
                break;
            }
            buf = bigger;
            capacity = grown;
        }
        size_t got = fread(buf + size, 1, capacity - size, f);
        size += got;
        if (got == 0) {
            if (ferror(f)) {
                st = fb_fail(FB_ERR_IO, msg, msg_size, "cannot read spectrum file '%s': %s", path,
                             strerror(errno));
            }
            break;
        }
    }
    fclose(f);
    if (st == FB_OK) {
        st = fb_spectrum_table_parse(buf, size, path, out, msg, msg_size);
    }
    free(buf);
    return st;
}

void fb_wave_tables_destroy(fbWaveTables* tables) {
    if (tables == NULL) {
        return;
    }
    for (int i = 0; i < tables->count; i++) {
        fb_spectrum_table_destroy(tables->tables[i]);
    }
    free(tables);
}

/* Reads one sea state's table into the set and points the sea state at it. */
static fbStatus load_one(fbSeaStateDef* sea, const char* case_path, fbWaveTables* set, char* msg,
                         size_t msg_size) {
    char path[2 * FB_WAVE_PATH_MAX];
    const char* file = sea->spectrum_file;

    /* Relative to the case file's directory, unless absolute. */
    size_t dir = 0;
    if (case_path != NULL && file[0] != '/') {
        const char* slash = strrchr(case_path, '/');
        dir = slash != NULL ? (size_t)(slash - case_path) + 1 : 0;
    }
    if (dir + strlen(file) + 1 > sizeof path) {
        return fb_fail(FB_ERR_IO, msg, msg_size, "spectrum file name too long: '%s'", file);
    }
    memcpy(path, case_path != NULL ? case_path : "", dir);
    memcpy(path + dir, file, strlen(file) + 1);
    fbSpectrumTable* t = NULL;
    fbStatus st = fb_spectrum_table_read(path, &t, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    set->tables[set->count++] = t;
    sea->table = t;
    return FB_OK;
}

fbStatus fb_wave_tables_load(fbWaveDef* def, const char* case_path, fbWaveTables** out, char* msg,
                             size_t msg_size) {
    assert(def != NULL && out != NULL);
    *out = NULL;
    fbWaveTables* set = calloc(1, sizeof *set);
    if (set == NULL) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the spectrum tables");
    }
    fbStatus st = FB_OK;

    /* The sea state itself, or each table of a sum. */
    if (def->sea.spectrum == FB_SPECTRUM_TABLE) {
        st = load_one(&def->sea, case_path, set, msg, msg_size);
    } else if (def->sea.spectrum == FB_SPECTRUM_SUM) {
        for (int i = 0; st == FB_OK && i < def->component_count && i < FB_WAVE_MAX_SEA_STATES;
             i++) {
            if (def->components[i].spectrum == FB_SPECTRUM_TABLE) {
                st = load_one(&def->components[i], case_path, set, msg, msg_size);
            }
        }
    }
    if (st != FB_OK || set->count == 0) {
        fb_wave_tables_destroy(set);
        return st;
    }
    *out = set;
    return FB_OK;
}
