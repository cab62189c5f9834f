/* WAMIT numeric output: the readers of .1, .3, .hst, .mmx, .pot, .frc and .cfg, and
 * fb_wamit_load, which moves one body's data to freeboard's body reference point.
 *
 * Each parser works on a private zero-terminated copy of the text, line by line: a line is cut
 * into blank-separated tokens; the first line may be a title (its first token is not a number);
 * blank lines are skipped. The .1 and .3 rows are collected first, then their distinct
 * frequencies (and headings) sorted, so that the tables are allocated once at their final size
 * and WAMIT's order (decreasing period) does not matter.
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

#include <freeboard/hydro.h>
#include <freeboard/wamit.h>

#include "internal.h"
#include "textfile.h"

/* Most tokens of a line that are looked at. */
#define MAX_TOKENS 16

/* Longest piece of a token quoted in a message [characters]. */
#define QUOTE_MAX 40

/* Agreement asked of |X| with hypot(Re, Im) in a .3 row (relative; WAMIT prints 7 digits). */
#define MODULUS_TOLERANCE 1e-4

/* One parse: the text, where we are, and where messages go. */
typedef struct Parser {
    char* text;       /* zero-terminated private copy */
    char* end;        /* text + length */
    char* next;       /* start of the next unread line */
    long line_no;     /* 1-based number of the line last read */
    int data_lines;   /* non-blank lines read so far */
    const char* name; /* file name for messages */
    char* msg;
    size_t msg_size;
} Parser;

/* The tokens of one line. */
typedef struct Tokens {
    int count;               /* tokens found (at most MAX_TOKENS stored) */
    char* begin[MAX_TOKENS]; /* token starts */
    char* stop[MAX_TOKENS];  /* token ends */
    char* line;              /* the line [line, line_end) */
    char* line_end;
} Tokens;

/* Writes "name:line: sentence" (or "name: sentence" for line 0) and returns `status`. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static fbStatus
fail(const Parser* p, fbStatus status, long line_no, const char* fmt, ...) {
    if (p->msg == NULL || p->msg_size == 0) {
        return status;
    }
    int used = line_no > 0 ? snprintf(p->msg, p->msg_size, "%s:%ld: ", p->name, line_no)
                           : snprintf(p->msg, p->msg_size, "%s: ", p->name);
    if (used >= 0 && (size_t)used < p->msg_size) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(p->msg + used, p->msg_size - (size_t)used, fmt, args);
        va_end(args);
    }
    return status;
}

/* A message without a parser (file-level errors of fb_wamit_load). */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static fbStatus
fail_plain(fbStatus status, char* msg, size_t msg_size, const char* fmt, ...) {
    if (msg != NULL && msg_size > 0) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(msg, msg_size, fmt, args);
        va_end(args);
    }
    return status;
}

/* True for the characters that separate tokens. */
static int is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/* Cuts the next non-blank line into tokens. Returns 0 at the end of the text. */
static int next_line(Parser* p, Tokens* t) {
    while (p->next < p->end) {
        char* begin = p->next;
        char* newline = memchr(begin, '\n', (size_t)(p->end - begin));
        char* stop = newline != NULL ? newline : p->end;
        p->next = newline != NULL ? newline + 1 : p->end;
        p->line_no++;

        /* Split at blanks; a NUL in the text ends the line. */
        t->count = 0;
        t->line = begin;
        t->line_end = stop;
        char* c = begin;
        while (c < stop && *c != '\0') {
            while (c < stop && is_blank(*c)) {
                c++;
            }
            if (c >= stop || *c == '\0') {
                break;
            }
            char* b = c;
            while (c < stop && !is_blank(*c) && *c != '\0') {
                c++;
            }
            if (t->count < MAX_TOKENS) {
                t->begin[t->count] = b;
                t->stop[t->count] = c;
            }
            t->count++;
        }
        if (t->count == 0) {
            continue;
        }
        p->data_lines++;
        return 1;
    }
    return 0;
}

/* Length of a token quoted in a message. */
static int quote_len(const char* b, const char* e) {
    return e - b > QUOTE_MAX ? QUOTE_MAX : (int)(e - b);
}

/* Parses token k as one finite number. Returns 0 if it is not. */
static int token_number(const Tokens* t, int k, double* value) {
    if (k >= t->count || k >= MAX_TOKENS) {
        return 0;
    }
    char* b = t->begin[k];
    char* e = t->stop[k];
    if (!fb_text_decimal(b, (size_t)(e - b))) {
        return 0;
    }
    char saved = *e;
    *e = '\0';
    char* stop = NULL;
    errno = 0;
    double v = strtod(b, &stop);
    *e = saved;
    if (stop != e || !isfinite(v)) {
        return 0;
    }
    *value = v;
    return 1;
}

/* Parses token k as an integer. Returns 0 if it is not one. */
static int token_int(const Tokens* t, int k, long* value) {
    if (k >= t->count || k >= MAX_TOKENS) {
        return 0;
    }
    char* b = t->begin[k];
    char* e = t->stop[k];
    if (!fb_text_decimal(b, (size_t)(e - b))) {
        return 0;
    }
    char saved = *e;
    *e = '\0';
    char* stop = NULL;
    errno = 0;
    long v = strtol(b, &stop, 10);
    int ok = stop == e && errno == 0;
    *e = saved;
    if (ok) {
        *value = v;
    }
    return ok;
}

/* Reads the next data line: skips a title (the first non-blank line of the file when its first
 * token is not a number). Returns 0 at the end. */
static int next_data_line(Parser* p, Tokens* t) {
    while (next_line(p, t)) {
        double v;
        if (p->data_lines == 1 && !token_number(t, 0, &v)) {
            continue; /* the title line */
        }
        return 1;
    }
    return 0;
}

/* A number field, or an error naming it. */
static fbStatus field_number(const Parser* p, const Tokens* t, int k, const char* what,
                             double* value) {
    if (!token_number(t, k, value)) {
        return fail(p, FB_ERR_PARSE, p->line_no, "%s '%.*s' is not a number", what,
                    quote_len(t->begin[k], t->stop[k]), t->begin[k]);
    }
    return FB_OK;
}

/* A mode index 1..6, or an error naming it. */
static fbStatus field_index(const Parser* p, const Tokens* t, int k, const char* what, int* value) {
    long v = 0;
    if (!token_int(t, k, &v)) {
        return fail(p, FB_ERR_PARSE, p->line_no, "index %s '%.*s' is not an integer", what,
                    quote_len(t->begin[k], t->stop[k]), t->begin[k]);
    }
    if (v < 1 || v > 6) {
        return fail(p, FB_ERR_PARSE, p->line_no,
                    "index %s = %ld is outside 1..6 (one rigid body; multi-body and generalised "
                    "modes are not supported)",
                    what, v);
    }
    *value = (int)v;
    return FB_OK;
}

/* Checks the field count of a row. */
static fbStatus field_count(const Parser* p, const Tokens* t, int lo, int hi, const char* form) {
    if (t->count < lo || t->count > hi) {
        return fail(p, FB_ERR_PARSE, p->line_no, "%d field%s, expected %s", t->count,
                    t->count == 1 ? "" : "s", form);
    }
    return FB_OK;
}

/* What the first column of a .1 or .3 row means. */
enum { KIND_REGULAR = 0, KIND_ZERO = 1, KIND_INFINITE = 2 };

/* Converts the first column to a frequency per IPEROUT. */
static fbStatus first_column(const Parser* p, double first, int iperout, double g, double ulen,
                             int* kind, double* w) {
    *kind = KIND_REGULAR;
    if (iperout == 1) {
        if (first < 0.0) {
            *kind = KIND_ZERO;
            *w = 0.0;
        } else if (first == 0.0) {
            *kind = KIND_INFINITE;
            *w = INFINITY;
        } else {
            *w = 2.0 * FB_PI / first;
        }
        return FB_OK;
    }
    if (!(first > 0.0)) {
        return fail(p, FB_ERR_PARSE, p->line_no,
                    "first column %g: zero- and infinite-frequency rows are only understood "
                    "with IPEROUT = 1 (periods), this file has IPEROUT = %d",
                    first, iperout);
    }
    *w = iperout == 2 ? first : sqrt(first * g / ulen);
    return FB_OK;
}

/* Makes the private, zero-terminated copy and the parser. */
static fbStatus parser_open(Parser* p, const char* text, size_t length, const char* name, char* msg,
                            size_t msg_size) {
    memset(p, 0, sizeof *p);
    p->name = name != NULL ? name : "wamit";
    p->msg = msg;
    p->msg_size = msg_size;
    p->text = malloc(length + 1);
    if (p->text == NULL) {
        return fail(p, FB_ERR_NOMEM, 0, "out of memory");
    }
    if (length > 0) {
        memcpy(p->text, text, length);
    }
    p->text[length] = '\0';
    p->end = p->text + length;
    p->next = p->text;
    return FB_OK;
}

/* Checks the common scalar arguments. */
static fbStatus check_scales(const Parser* p, int iperout, double rho, double g, double ulen) {
    if (!(rho > 0.0) || !(g > 0.0) || !(ulen > 0.0) || !isfinite(rho) || !isfinite(g) ||
        !isfinite(ulen)) {
        return fail(p, FB_ERR_INVALID, 0, "rho %g, g %g and ULEN %g must be positive", rho, g,
                    ulen);
    }
    if (iperout < 1 || iperout > 3) {
        return fail(p, FB_ERR_UNSUPPORTED, 0,
                    "IPEROUT = %d is not supported (1: period, 2: frequency, 3: infinite-depth "
                    "wavenumber KL; 4, finite-depth wavenumber, needs the depth: rerun WAMIT "
                    "with IPEROUT = 1)",
                    iperout);
    }
    return FB_OK;
}

/* Sorts doubles ascending. */
static int compare_double(const void* a, const void* b) {
    double x = *(const double*)a;
    double y = *(const double*)b;
    return (x > y) - (x < y);
}

/* Sorts `n` values and drops repeats; returns the distinct count. */
static int sort_unique(double* v, int n) {
    if (n == 0) {
        return 0;
    }
    qsort(v, (size_t)n, sizeof *v, compare_double);
    int m = 1;
    for (int k = 1; k < n; k++) {
        if (v[k] != v[m - 1]) {
            v[m++] = v[k];
        }
    }
    return m;
}

/* Index of v in the sorted distinct values (present by construction). */
static int find_value(const double* v, int n, double x) {
    int lo = 0;
    int hi = n - 1;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (v[mid] < x) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return lo;
}

/* Power of the length scale of entry (i, j), 1-based modes: base + (i >= 4) + (j >= 4). */
static double length_power(double ulen, int base, int i, int j) {
    int k = base + (i >= 4) + (j >= 4);
    return pow(ulen, (double)k);
}

/* One row of a .1 file. */
typedef struct Row1 {
    double w;
    int kind, i, j;
    double a, b;
    long line;
} Row1;

/* Appends to a growing array of rows; returns 0 when out of memory. */
static int grow(void** rows, size_t* capacity, size_t count, size_t size) {
    if (count < *capacity) {
        return 1;
    }
    size_t next = *capacity == 0 ? 256 : *capacity * 2;
    if (next > SIZE_MAX / size) {
        return 0;
    }
    void* bigger = realloc(*rows, next * size);
    if (bigger == NULL) {
        return 0;
    }
    *rows = bigger;
    *capacity = next;
    return 1;
}

/* Reads the rows of a .1 file. */
static fbStatus read_rows_1(Parser* p, int iperout, double g, double ulen, Row1** out,
                            size_t* out_count) {
    Row1* rows = NULL;
    size_t count = 0, capacity = 0;
    Tokens t;
    fbStatus status = FB_OK;
    while (status == FB_OK && next_data_line(p, &t)) {
        Row1 r = {0.0, 0, 0, 0, 0.0, 0.0, 0};
        double first = 0.0;
        status = field_count(p, &t, 4, 5, "PER I J A [B]");
        if (status == FB_OK) {
            status = field_number(p, &t, 0, "PER", &first);
        }
        if (status == FB_OK) {
            status = field_index(p, &t, 1, "I", &r.i);
        }
        if (status == FB_OK) {
            status = field_index(p, &t, 2, "J", &r.j);
        }
        if (status == FB_OK) {
            status = field_number(p, &t, 3, "added mass", &r.a);
        }
        r.b = 0.0;
        if (status == FB_OK && t.count == 5) {
            status = field_number(p, &t, 4, "damping", &r.b);
        }
        if (status == FB_OK) {
            status = first_column(p, first, iperout, g, ulen, &r.kind, &r.w);
        }
        if (status == FB_OK && r.kind == KIND_REGULAR && t.count != 5) {
            status = fail(p, FB_ERR_PARSE, p->line_no,
                          "4 fields, expected PER I J A B (only zero- and infinite-frequency "
                          "rows, PER < 0 and PER = 0, may omit B)");
        }
        if (status == FB_OK && r.kind == KIND_REGULAR && !isfinite(r.w)) {
            status = fail(p, FB_ERR_PARSE, p->line_no, "frequency from %g is not finite", first);
        }
        if (status != FB_OK) {
            break;
        }
        r.line = p->line_no;
        if (!grow((void**)&rows, &capacity, count, sizeof *rows)) {
            status = fail(p, FB_ERR_NOMEM, 0, "out of memory");
            break;
        }
        rows[count++] = r;
    }
    if (status != FB_OK) {
        free(rows);
        return status;
    }
    *out = rows;
    *out_count = count;
    return FB_OK;
}

/* The .1 table against its own pattern (the entries given at any positive frequency): every
 * entry at every frequency (a file cut at a row boundary, a frequency short of rows), the
 * diagonal and the transpose of every entry given (a .1 without (3,3)), damping on the
 * diagonal not negative and A, B symmetric within a tolerance (WAMIT's own are symmetric to
 * far better than 1 %). `seen` holds the line of each entry, frequency-major. */
static fbStatus check_radiation(const Parser* p, const fbRadiation* r, const long* seen, double rho,
                                double ulen, int pattern[36]) {
    const int nw = r->count;
    for (int e = 0; e < 36; e++) {
        pattern[e] = 0;
        for (int f = 0; f < nw && !pattern[e]; f++) {
            pattern[e] = seen[(size_t)f * 36 + (size_t)e] != 0;
        }
    }
    /* Every entry of the pattern at every frequency. */
    for (int f = 0; f < nw; f++) {
        for (int e = 0; e < 36; e++) {
            if (pattern[e] && seen[(size_t)f * 36 + (size_t)e] == 0) {
                return fail(p, FB_ERR_PARSE, 0,
                            "entry (%d,%d) is missing at w = %.6g rad/s (period %.6g s), given "
                            "at other frequencies: the file is incomplete (cut?)",
                            e / 6 + 1, e % 6 + 1, r->w[f], 2.0 * FB_PI / r->w[f]);
            }
        }
    }
    /* The diagonal and the transpose of every entry given. */
    static const char* const modes[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
    for (int e = 0; e < 36; e++) {
        int i = e / 6, j = e % 6;
        int need[3] = {7 * i, 7 * j, 6 * j + i};
        for (int k = 0; pattern[e] && k < 3; k++) {
            if (!pattern[need[k]]) {
                return fail(p, FB_ERR_PARSE, 0, "entry (%d,%d) is given but (%d,%d) never is: %s",
                            i + 1, j + 1, need[k] / 6 + 1, need[k] % 6 + 1,
                            k < 2 ? "the diagonal of a mode with couplings is missing"
                                  : "A and B must be given as whole symmetric matrices");
            }
        }
    }
    /* Physical sense: B_ii >= 0, A and B symmetric. */
    for (int f = 0; f < nw; f++) {
        const double* A = r->A + (size_t)f * 36;
        const double* B = r->B + (size_t)f * 36;
        for (int i = 0; i < 6; i++) {
            /* (as WAMIT wrote it: B / (rho L^k w)) */
            double bmax = 0.0;
            for (int g = 0; g < nw; g++) {
                bmax = fmax(bmax, fabs(r->B[(size_t)g * 36 + (size_t)(7 * i)]) / r->w[g]);
            }
            /* Negative beyond 1 % of the mode's largest: energy fed in. WAMIT's own data dip
             * below zero near irregular frequencies by less (the sphere's heave: 0.26 %). */
            if (pattern[7 * i] && B[7 * i] / r->w[f] < -1e-2 * bmax) {
                return fail(p, FB_ERR_INVALID, seen[(size_t)f * 36 + (size_t)(7 * i)],
                            "damping B(%d,%d) = %g < 0 at w = %.6g rad/s: a %s radiation damping "
                            "below zero feeds energy into the body",
                            i + 1, i + 1, B[7 * i], r->w[f], modes[i]);
            }
            for (int j = i + 1; j < 6; j++) {
                if (!pattern[6 * i + j]) {
                    continue;
                }
                /* Compared as WAMIT wrote them (nondimensional, of one size for every entry):
                 * within 2 % of the pair or 2 % of the file's largest diagonal (a sphere's
                 * heave-yaw coupling is numerical noise of 0.1 % of it). */
                const double* M[2] = {A, B};
                for (int m = 0; m < 2; m++) {
                    double unit = rho * length_power(ulen, 3, i + 1, j + 1) * (m ? r->w[f] : 1.0);
                    double a = M[m][6 * i + j], b = M[m][6 * j + i];
                    double diag = 0.0;
                    for (int g = 0; g < nw; g++) {
                        for (int k = 0; k < 6; k++) {
                            double u =
                                rho * length_power(ulen, 3, k + 1, k + 1) * (m ? r->w[g] : 1.0);
                            diag =
                                fmax(diag, fabs(r->A[(size_t)g * 36 + (size_t)(7 * k)] * (m == 0) +
                                                r->B[(size_t)g * 36 + (size_t)(7 * k)] * (m == 1)) /
                                               u);
                        }
                    }
                    if (fabs(a - b) / unit > 0.02 * fmax(fabs(a), fabs(b)) / unit + 0.02 * diag) {
                        return fail(p, FB_ERR_INVALID, seen[(size_t)f * 36 + (size_t)(6 * j + i)],
                                    "%s (%d,%d) = %g and (%d,%d) = %g at w = %.6g rad/s differ "
                                    "by more than 1 %% of sqrt(|(%d,%d) (%d,%d)|): not "
                                    "symmetric",
                                    m ? "damping" : "added mass", i + 1, j + 1, a, j + 1, i + 1, b,
                                    r->w[f], i + 1, i + 1, j + 1, j + 1);
                    }
                }
            }
        }
    }
    return FB_OK;
}

/* fb_wamit_parse_1, with the entries the file gives (pattern[6 (i - 1) + j - 1]). */
static fbStatus parse_1(const char* text, size_t length, const char* name, int iperout, double rho,
                        double g, double ulen, fbRadiation* out, int pattern[36], char* msg,
                        size_t msg_size) {
    assert(out != NULL && (text != NULL || length == 0));
    memset(out, 0, sizeof *out);
    Parser p;
    fbStatus status = parser_open(&p, text, length, name, msg, msg_size);
    if (status == FB_OK) {
        status = check_scales(&p, iperout, rho, g, ulen);
    }
    Row1* rows = NULL;
    size_t n = 0;
    if (status == FB_OK) {
        status = read_rows_1(&p, iperout, g, ulen, &rows, &n);
    }

    /* The distinct positive frequencies. */
    double* w = NULL;
    int nw = 0;
    if (status == FB_OK) {
        w = malloc((n > 0 ? n : 1) * sizeof *w);
        if (w == NULL) {
            status = fail(&p, FB_ERR_NOMEM, 0, "out of memory");
        }
    }
    if (status == FB_OK) {
        for (size_t k = 0; k < n; k++) {
            if (rows[k].kind == KIND_REGULAR) {
                w[nw++] = rows[k].w;
            }
        }
        nw = sort_unique(w, nw);
        if (nw == 0 || nw > INT_MAX / 36) {
            status = fail(&p, FB_ERR_PARSE, 0, "no rows with a positive frequency");
        }
    }

    /* The table, and the line of each entry (to refuse an entry given twice). */
    long* seen = NULL;
    if (status == FB_OK) {
        out->count = nw;
        out->w = w;
        w = NULL;
        out->A = calloc((size_t)nw * 36, sizeof *out->A);
        out->B = calloc((size_t)nw * 36, sizeof *out->B);
        seen = calloc((size_t)(nw + 2) * 36, sizeof *seen);
        if (out->A == NULL || out->B == NULL || seen == NULL) {
            status = fail(&p, FB_ERR_NOMEM, 0, "out of memory");
        }
    }
    for (size_t k = 0; status == FB_OK && k < n; k++) {
        const Row1* r = &rows[k];
        int e = 6 * (r->i - 1) + (r->j - 1);
        double scale = rho * length_power(ulen, 3, r->i, r->j);
        size_t slot;
        if (r->kind == KIND_REGULAR) {
            int f = find_value(out->w, nw, r->w);
            slot = (size_t)f * 36 + (size_t)e;
            out->A[slot] = r->a * scale;
            out->B[slot] = r->b * scale * r->w;
        } else if (r->kind == KIND_ZERO) {
            slot = (size_t)nw * 36 + (size_t)e;
            out->A_zero[e] = r->a * scale;
            out->has_A_zero = 1;
        } else {
            slot = (size_t)(nw + 1) * 36 + (size_t)e;
            out->A_inf[e] = r->a * scale;
            out->has_A_inf = 1;
        }
        if (seen[slot] != 0) {
            status = fail(&p, FB_ERR_PARSE, r->line,
                          "entry (%d,%d) at this frequency was already given on line %ld", r->i,
                          r->j, seen[slot]);
        }
        seen[slot] = r->line;
    }
    if (status == FB_OK) {
        status = check_radiation(&p, out, seen, rho, ulen, pattern);
    }
    free(seen);
    free(w);
    free(rows);
    free(p.text);
    if (status != FB_OK) {
        fb_radiation_free(out);
        memset(out, 0, sizeof *out);
    }
    return status;
}

fbStatus fb_wamit_parse_1(const char* text, size_t length, const char* name, int iperout,
                          double rho, double g, double ulen, fbRadiation* out, char* msg,
                          size_t msg_size) {
    int pattern[36];
    return parse_1(text, length, name, iperout, rho, g, ulen, out, pattern, msg, msg_size);
}

/* One row of a .3 file. */
typedef struct Row3 {
    double w, beta;
    int i;
    double re, im;
    long line;
} Row3;

/* Reads the rows of a .3 file (infinite-frequency rows dropped). */
static fbStatus read_rows_3(Parser* p, int iperout, double g, double ulen, Row3** out,
                            size_t* out_count) {
    Row3* rows = NULL;
    size_t count = 0, capacity = 0;
    Tokens t;
    fbStatus status = FB_OK;
    while (status == FB_OK && next_data_line(p, &t)) {
        Row3 r = {0.0, 0.0, 0, 0.0, 0.0, 0};
        double first = 0.0, modulus = 0.0, phase = 0.0;
        int kind = KIND_REGULAR;
        status = field_count(p, &t, 7, 7, "PER BETA I |X| phase Re Im");
        if (status == FB_OK) {
            status = field_number(p, &t, 0, "PER", &first);
        }
        if (status == FB_OK) {
            status = field_number(p, &t, 1, "BETA", &r.beta);
        }
        if (status == FB_OK) {
            status = field_index(p, &t, 2, "I", &r.i);
        }
        if (status == FB_OK) {
            status = field_number(p, &t, 3, "|X|", &modulus);
        }
        if (status == FB_OK) {
            status = field_number(p, &t, 4, "phase", &phase);
        }
        if (status == FB_OK) {
            status = field_number(p, &t, 5, "Re X", &r.re);
        }
        if (status == FB_OK) {
            status = field_number(p, &t, 6, "Im X", &r.im);
        }
        if (status == FB_OK) {
            status = first_column(p, first, iperout, g, ulen, &kind, &r.w);
        }
        if (status == FB_OK && kind == KIND_REGULAR && !isfinite(r.w)) {
            status = fail(p, FB_ERR_PARSE, p->line_no, "frequency from %g is not finite", first);
        }

        /* The columns must agree: |X| = hypot(Re, Im). */
        double h = hypot(r.re, r.im);
        if (status == FB_OK && fabs(modulus - h) > MODULUS_TOLERANCE * fmax(fabs(modulus), h)) {
            status = fail(p, FB_ERR_PARSE, p->line_no,
                          "|X| = %g disagrees with Re, Im (%g, %g): not a .3 row "
                          "(PER BETA I |X| phase Re Im)?",
                          modulus, r.re, r.im);
        }
        if (status != FB_OK) {
            break;
        }
        if (kind == KIND_INFINITE) {
            continue; /* no excitation at infinite frequency */
        }
        r.line = p->line_no;
        if (!grow((void**)&rows, &capacity, count, sizeof *rows)) {
            status = fail(p, FB_ERR_NOMEM, 0, "out of memory");
            break;
        }
        rows[count++] = r;
    }
    if (status != FB_OK) {
        free(rows);
        return status;
    }
    *out = rows;
    *out_count = count;
    return FB_OK;
}

/* fb_wamit_parse_3, with the modes the file gives. */
static fbStatus parse_3(const char* text, size_t length, const char* name, int iperout, double rho,
                        double g, double ulen, fbExcitation* out, int modes[6], char* msg,
                        size_t msg_size) {
    assert(out != NULL && (text != NULL || length == 0));
    memset(out, 0, sizeof *out);
    Parser p;
    fbStatus status = parser_open(&p, text, length, name, msg, msg_size);
    if (status == FB_OK) {
        status = check_scales(&p, iperout, rho, g, ulen);
    }
    Row3* rows = NULL;
    size_t n = 0;
    if (status == FB_OK) {
        status = read_rows_3(&p, iperout, g, ulen, &rows, &n);
    }

    /* Distinct frequencies and headings (degrees, as written). */
    double* w = NULL;
    double* beta = NULL;
    int nw = 0, nb = 0;
    if (status == FB_OK) {
        w = malloc((n > 0 ? n : 1) * sizeof *w);
        beta = malloc((n > 0 ? n : 1) * sizeof *beta);
        if (w == NULL || beta == NULL) {
            status = fail(&p, FB_ERR_NOMEM, 0, "out of memory");
        }
    }
    if (status == FB_OK) {
        for (size_t k = 0; k < n; k++) {
            w[k] = rows[k].w;
            beta[k] = rows[k].beta;
        }
        nw = sort_unique(w, (int)n);
        nb = sort_unique(beta, (int)n);
        if (n == 0) {
            status = fail(&p, FB_ERR_PARSE, 0, "no excitation rows");
        } else if ((double)nw * nb * 6.0 > (double)INT_MAX) {
            status = fail(&p, FB_ERR_PARSE, 0, "%d frequencies x %d headings is too many", nw, nb);
        }
    }

    /* The table, and the line of each entry. */
    long* seen = NULL;
    size_t cells = (size_t)nw * (size_t)nb * 6;
    if (status == FB_OK) {
        out->freq_count = nw;
        out->heading_count = nb;
        out->w = w;
        out->beta = beta;
        w = NULL;
        beta = NULL;
        out->re = calloc(cells, sizeof *out->re);
        out->im = calloc(cells, sizeof *out->im);
        seen = calloc(cells, sizeof *seen);
        if (out->re == NULL || out->im == NULL || seen == NULL) {
            status = fail(&p, FB_ERR_NOMEM, 0, "out of memory");
        }
    }
    for (size_t k = 0; status == FB_OK && k < n; k++) {
        const Row3* r = &rows[k];
        int f = find_value(out->w, nw, r->w);
        int h = find_value(out->beta, nb, r->beta);
        size_t slot = ((size_t)f * (size_t)nb + (size_t)h) * 6 + (size_t)(r->i - 1);
        double scale = rho * g * pow(ulen, r->i >= 4 ? 3.0 : 2.0);
        out->re[slot] = r->re * scale;
        out->im[slot] = r->im * scale;
        if (seen[slot] != 0) {
            status = fail(&p, FB_ERR_PARSE, r->line,
                          "mode %d at this period and heading was already given on line %ld", r->i,
                          seen[slot]);
        }
        seen[slot] = r->line;
    }

    /* Complete: every mode the file gives, at every period and heading it gives (a .3 without
     * some heave rows read their excitation as zero). */
    for (int i = 0; i < 6; i++) {
        modes[i] = 0;
    }
    for (size_t k = 0; status == FB_OK && k < cells; k++) {
        modes[k % 6] |= seen[k] != 0;
    }
    for (size_t k = 0; status == FB_OK && k < cells; k++) {
        if (modes[k % 6] && seen[k] == 0) {
            size_t f = k / 6 / (size_t)nb, h = k / 6 % (size_t)nb;
            status = fail(&p, FB_ERR_PARSE, 0,
                          "mode %d is missing at w = %.6g rad/s (period %.6g s), heading %g deg, "
                          "given at other periods or headings: the file is incomplete (cut?)",
                          (int)(k % 6) + 1, out->w[f], 2.0 * FB_PI / out->w[f], out->beta[h]);
        }
    }

    /* Headings to radians. */
    if (status == FB_OK) {
        for (int h = 0; h < nb; h++) {
            out->beta[h] *= FB_PI / 180.0;
        }
    }
    free(seen);
    free(w);
    free(beta);
    free(rows);
    free(p.text);
    if (status != FB_OK) {
        fb_excitation_free(out);
        memset(out, 0, sizeof *out);
    }
    return status;
}

fbStatus fb_wamit_parse_3(const char* text, size_t length, const char* name, int iperout,
                          double rho, double g, double ulen, fbExcitation* out, char* msg,
                          size_t msg_size) {
    int modes[6];
    return parse_3(text, length, name, iperout, rho, g, ulen, out, modes, msg, msg_size);
}

fbStatus fb_wamit_parse_hst(const char* text, size_t length, const char* name, double rho, double g,
                            double ulen, double C[36], char* msg, size_t msg_size) {
    assert(C != NULL && (text != NULL || length == 0));
    memset(C, 0, 36 * sizeof *C);
    Parser p;
    fbStatus status = parser_open(&p, text, length, name, msg, msg_size);
    if (status == FB_OK) {
        status = check_scales(&p, 1, rho, g, ulen);
    }

    /* Rows I J Cbar. */
    long seen[36] = {0};
    Tokens t;
    int rows = 0;
    while (status == FB_OK && next_data_line(&p, &t)) {
        int i = 0, j = 0;
        double c = 0.0;
        status = field_count(&p, &t, 3, 3, "I J C");
        if (status == FB_OK) {
            status = field_index(&p, &t, 0, "I", &i);
        }
        if (status == FB_OK) {
            status = field_index(&p, &t, 1, "J", &j);
        }
        if (status == FB_OK) {
            status = field_number(&p, &t, 2, "stiffness", &c);
        }
        if (status != FB_OK) {
            break;
        }
        int e = 6 * (i - 1) + (j - 1);
        if (seen[e] != 0) {
            status = fail(&p, FB_ERR_PARSE, p.line_no,
                          "entry (%d,%d) was already given on line %ld", i, j, seen[e]);
            break;
        }
        seen[e] = p.line_no;
        C[e] = c * rho * g * length_power(ulen, 2, i, j);
        rows++;
    }
    if (status == FB_OK && rows == 0) {
        status = fail(&p, FB_ERR_PARSE, 0, "no stiffness rows");
    }
    free(p.text);
    if (status != FB_OK) {
        memset(C, 0, 36 * sizeof *C);
    }
    return status;
}

/* Case-insensitive search for `needle` in [begin, end). */
static const char* find_ci(const char* begin, const char* end, const char* needle) {
    size_t n = strlen(needle);
    for (const char* c = begin; c + n <= end; c++) {
        size_t k = 0;
        while (k < n && tolower((unsigned char)c[k]) == tolower((unsigned char)needle[k])) {
            k++;
        }
        if (k == n) {
            return c;
        }
    }
    return NULL;
}

/* Index of the first token after the one containing `label` (case-insensitive), or -1. */
static int token_after(const Tokens* t, const char* label) {
    int stored = t->count < MAX_TOKENS ? t->count : MAX_TOKENS;
    for (int k = 0; k + 1 < stored; k++) {
        if (find_ci(t->begin[k], t->stop[k], label) != NULL) {
            return k + 1;
        }
    }
    return -1;
}

/* The last three tokens of a line as numbers. */
static fbStatus last_three(const Parser* p, const Tokens* t, const char* what, double v[3]) {
    int stored = t->count < MAX_TOKENS ? t->count : MAX_TOKENS;
    if (stored < 4 || !token_number(t, stored - 3, &v[0]) || !token_number(t, stored - 2, &v[1]) ||
        !token_number(t, stored - 1, &v[2])) {
        return fail(p, FB_ERR_PARSE, p->line_no, "%s: expected three numbers at the end", what);
    }
    return FB_OK;
}

fbStatus fb_wamit_parse_mmx(const char* text, size_t length, const char* name, double rho,
                            double ulen, fbWamitMass* out, char* msg, size_t msg_size) {
    assert(out != NULL && (text != NULL || length == 0));
    memset(out, 0, sizeof *out);
    Parser p;
    fbStatus status = parser_open(&p, text, length, name, msg, msg_size);
    if (status == FB_OK && (!(rho > 0.0) || !isfinite(rho) || !isfinite(ulen))) {
        status = fail(&p, FB_ERR_INVALID, 0, "rho %g must be positive", rho);
    }

    /* Labelled lines, then the rows I J MASS/RHO of the mass-matrix section. */
    double Mbar[36] = {0.0};
    long seen[36] = {0};
    int have_scale = 0, in_mass = 0, mass_rows = 0;
    Tokens t;
    while (status == FB_OK && next_line(&p, &t)) {
        double v[3] = {0.0, 0.0, 0.0};
        long ival = 0;
        int k;
        if (find_ci(t.line, t.line_end, "Center of Buoyancy") != NULL) {
            status = last_three(&p, &t, "centre of buoyancy", out->cb);
        } else if (find_ci(t.line, t.line_end, "Center of Gravity") != NULL) {
            status = last_three(&p, &t, "centre of gravity", out->cg);
        } else if ((k = token_after(&t, "Gravity:")) >= 0) {
            status = field_number(&p, &t, k, "gravity", &out->g);
            int s = token_after(&t, "scale:");
            if (status == FB_OK && s >= 0) {
                status = field_number(&p, &t, s, "length scale", &out->ulen);
                have_scale = 1;
            }
        } else if (find_ci(t.line, t.line_end, "NBODY") != NULL) {
            k = token_after(&t, "=");
            if (k >= 0 && token_int(&t, k, &ival) && ival != 1) {
                status = fail(&p, FB_ERR_UNSUPPORTED, p.line_no,
                              "NBODY = %ld: only one body is supported", ival);
            }
        } else if (find_ci(t.line, t.line_end, "Volumes") != NULL) {
            status = last_three(&p, &t, "volumes", out->volume);
        } else if (find_ci(t.line, t.line_end, "mass matrix") != NULL) {
            in_mass = 1;
        } else if (in_mass && t.count == 3 && token_number(&t, 0, v)) {
            int i = 0, j = 0;
            status = field_index(&p, &t, 0, "I", &i);
            if (status == FB_OK) {
                status = field_index(&p, &t, 1, "J", &j);
            }
            if (status == FB_OK) {
                status = field_number(&p, &t, 2, "mass", &v[2]);
            }
            if (status == FB_OK && seen[6 * (i - 1) + j - 1] != 0) {
                status =
                    fail(&p, FB_ERR_PARSE, p.line_no, "entry (%d,%d) was already given on line %ld",
                         i, j, seen[6 * (i - 1) + j - 1]);
            }
            if (status == FB_OK) {
                seen[6 * (i - 1) + j - 1] = p.line_no;
                Mbar[6 * (i - 1) + j - 1] = v[2];
                mass_rows++;
            }
        } else if (mass_rows > 0) {
            in_mass = 0; /* the section ended (another matrix may follow) */
        }
    }
    if (status == FB_OK && mass_rows == 0) {
        status = fail(&p, FB_ERR_PARSE, 0, "no mass matrix rows (I J MASS(I,J)/RHO)");
    }

    /* Dimensional values with the length scale asked for, else the file's. */
    double L = ulen > 0.0 ? ulen : out->ulen;
    if (status == FB_OK && !(L > 0.0)) {
        status = fail(&p, FB_ERR_PARSE, 0,
                      have_scale ? "length scale %g is not positive"
                                 : "no 'Length scale:' line and no ULEN given (%g)",
                      L);
    }
    if (status == FB_OK) {
        for (int i = 1; i <= 6; i++) {
            for (int j = 1; j <= 6; j++) {
                int e = 6 * (i - 1) + (j - 1);
                out->M[e] = Mbar[e] * rho * length_power(L, 3, i, j);
            }
        }
        for (int k = 0; k < 3; k++) {
            out->volume[k] *= L * L * L;
            out->cb[k] *= L;
            out->cg[k] *= L;
        }
    }
    free(p.text);
    if (status != FB_OK) {
        memset(out, 0, sizeof *out);
    }
    return status;
}

/* What a .pot says: HBOT and XBODY. */
typedef struct PotInfo {
    double hbot;
    double xbody[4];
} PotInfo;

/* The numbers at the start of a line (up to the first token that is not one). */
static int leading_numbers(const Tokens* t, double* v, int max) {
    int n = 0;
    while (n < max && n < t->count && token_number(t, n, &v[n])) {
        n++;
    }
    return n;
}

/* Parses a .pot for HBOT and XBODY: from the lines labelled HBOT and XBODY (the labels WAMIT's
 * examples and the shared samples carry), else from the layout of IALTPOT = 2 files (HBOT on
 * the second line, XBODY on the line after the first body's GDF file name). */
static fbStatus parse_pot(const char* text, size_t length, const char* name, PotInfo* out,
                          char* msg, size_t msg_size) {
    Parser p;
    fbStatus status = parser_open(&p, text, length, name, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    int have_hbot = 0, have_xbody = 0, after_gdf = 0, line_index = 0;
    Tokens t;
    while (next_line(&p, &t)) {
        double v[8] = {0};
        int n = leading_numbers(&t, v, 8);
        line_index++;
        if (line_index == 1) {
            continue; /* title */
        }
        int labelled_h = find_ci(t.line, t.line_end, "HBOT") != NULL;
        int labelled_x = find_ci(t.line, t.line_end, "XBODY") != NULL;
        if (!have_hbot && n >= 1 && (labelled_h || line_index == 2)) {
            out->hbot = v[0];
            have_hbot = 1;
        }
        if (!have_xbody && (labelled_x || (after_gdf && n >= 1))) {
            /* Exactly XBODY(1-4), then at most a label: a line of other numbers or with a bad
             * fourth number was read as some other XBODY. */
            const char* next = n < t.count && n < MAX_TOKENS ? t.begin[n] : NULL;
            int label =
                next == NULL || (*next >= 'A' && *next <= 'Z') || (*next >= 'a' && *next <= 'z');
            if (n != 4 || !label) {
                int len = next ? (int)(t.stop[n] - next) : 0;
                status = fail(&p, FB_ERR_PARSE, p.line_no,
                              "XBODY needs four numbers, x, y, z [m] and the heading [deg], then "
                              "at most a label; got %d number%s%s%.*s%s",
                              n, n == 1 ? "" : "s", next ? " then '" : "", next ? len : 0,
                              next ? next : "", next ? "'" : "");
                break;
            }
            for (int k = 0; k < 4; k++) {
                out->xbody[k] = v[k];
            }
            have_xbody = 1;
        }
        after_gdf = n == 0 && !have_xbody;
    }
    if (status == FB_OK && (!have_hbot || !have_xbody)) {
        status = fail(&p, FB_ERR_PARSE, 0,
                      "no %s found (label its line '%s', or give the body origin explicitly)",
                      have_hbot ? "XBODY" : "HBOT", have_hbot ? "XBODY" : "HBOT");
    }
    free(p.text);
    return status;
}

/* The VCG of a .frc (IALTFRC = 1 form, the line labelled VCG). Returns 1 when found. */
static int parse_frc_vcg(const char* text, size_t length, double* vcg) {
    Parser p;
    if (parser_open(&p, text, length, "frc", NULL, 0) != FB_OK) {
        return 0;
    }
    int found = 0;
    Tokens t;
    while (!found && next_line(&p, &t)) {
        double v;
        if (find_ci(t.line, t.line_end, "VCG") != NULL && token_number(&t, 0, &v)) {
            *vcg = v;
            found = 1;
        }
    }
    free(p.text);
    return found;
}

/* IPEROUT from a .cfg ("IPEROUT=2", any case, spaces allowed); 1 when absent. */
static fbStatus parse_cfg(const char* text, size_t length, const char* name, int* iperout,
                          char* msg, size_t msg_size) {
    Parser p;
    fbStatus status = parser_open(&p, text, length, name, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    *iperout = 1;
    Tokens t;
    while (status == FB_OK && next_line(&p, &t)) {
        const char* key = find_ci(t.line, t.line_end, "IPEROUT");
        if (key == NULL) {
            continue;
        }
        const char* c = key + 7;
        while (c < t.line_end && (is_blank(*c) || *c == '=')) {
            c++;
        }
        char buf[16] = {0};
        size_t n = 0;
        while (c < t.line_end && n + 1 < sizeof buf && (isdigit((unsigned char)*c) || *c == '-')) {
            buf[n++] = *c++;
        }
        char* stop = NULL;
        long v = strtol(buf, &stop, 10);
        if (n == 0 || *stop != '\0' || v < INT_MIN || v > INT_MAX) {
            status = fail(&p, FB_ERR_PARSE, p.line_no, "IPEROUT has no integer value");
        } else {
            *iperout = (int)v;
        }
    }
    free(p.text);
    return status;
}

/* Reads a whole file. `absent` (may be NULL) is set when it does not exist. */
static fbStatus read_file(const char* path, char** text, size_t* length, int* absent, char* msg,
                          size_t msg_size) {
    return fb_text_read_file(path, text, length, absent, msg, msg_size);
}

/* prefix + extension in a fresh string (NULL when out of memory). */
static char* path_with(const char* prefix, const char* ext) {
    size_t n = strlen(prefix) + strlen(ext) + 1;
    char* path = malloc(n);
    if (path != NULL) {
        snprintf(path, n, "%s%s", prefix, ext);
    }
    return path;
}

/* Wavenumber [1/m] for w [rad/s] in depth h [m] (INFINITY: deep water): w^2 = g k tanh(k h)
 * by Newton's method from the deep-water value. */
static double wavenumber(double w, double g, double h) {
    double k = w * w / g;
    if (!(k > 0.0) || !isfinite(h)) {
        return k;
    }
    if (k * h < 1.0) {
        k = w / sqrt(g * h); /* shallow-water start, above the root's neighbourhood */
    }
    for (int it = 0; it < 100; it++) {
        double th = tanh(k * h);
        double f = g * k * th - w * w;
        double df = g * th + g * k * h * (1.0 - th * th);
        double step = f / df;
        k -= step;
        if (fabs(step) <= 1e-15 * k) {
            break;
        }
    }
    return k;
}

/* Reads an optional file: FB_OK with text == NULL when absent. */
static fbStatus read_optional(const char* prefix, const char* ext, char** path, char** text,
                              size_t* length, char* msg, size_t msg_size) {
    *path = path_with(prefix, ext);
    *text = NULL;
    if (*path == NULL) {
        return fail_plain(FB_ERR_NOMEM, msg, msg_size, "out of memory");
    }
    int absent = 0;
    fbStatus status = read_file(*path, text, length, &absent, msg, msg_size);
    if (status != FB_OK && absent) {
        if (msg != NULL && msg_size > 0) {
            msg[0] = '\0';
        }
        return FB_OK;
    }
    return status;
}

/* The relative difference of two positive scales. */
static int scales_differ(double a, double b) {
    return fabs(a - b) > 1e-6 * fmax(fabs(a), fabs(b));
}

/* Moves the loaded data from WAMIT's body origin to the body-frame origin (r = -origin) and the
 * excitation phase reference from WAMIT's global origin p = origin - XBODY to it. */
static void move_data(fbWamitData* d) {
    double r[3] = {-d->origin[0], -d->origin[1], -d->origin[2]};
    fbRadiation* rad = &d->radiation;
    for (int f = 0; f < rad->count; f++) {
        fb_matrix_move(rad->A + 36 * (size_t)f, r, rad->A + 36 * (size_t)f);
        fb_matrix_move(rad->B + 36 * (size_t)f, r, rad->B + 36 * (size_t)f);
    }
    if (rad->has_A_inf) {
        fb_matrix_move(rad->A_inf, r, rad->A_inf);
    }
    if (rad->has_A_zero) {
        fb_matrix_move(rad->A_zero, r, rad->A_zero);
    }
    if (d->has_mass) {
        fb_matrix_move(d->M, r, d->M);
    }
    fb_stiffness_move(d->C, r, NULL, d->C);

    /* Excitation: moments about the new point, then the phase reference. */
    fbExcitation* x = &d->excitation;
    double px = d->origin[0] - d->xbody[0];
    double py = d->origin[1] - d->xbody[1];
    for (int f = 0; f < x->freq_count; f++) {
        double k = wavenumber(x->w[f], d->g, d->depth);
        for (int h = 0; h < x->heading_count; h++) {
            size_t at = ((size_t)f * (size_t)x->heading_count + (size_t)h) * 6;
            fb_load_move(x->re + at, r, x->re + at);
            fb_load_move(x->im + at, r, x->im + at);
            double phase = k * (px * cos(x->beta[h]) + py * sin(x->beta[h]));
            double c = cos(phase);
            double s = sin(phase);
            for (int dof = 0; dof < 6; dof++) {
                double re = x->re[at + dof];
                double im = x->im[at + dof];
                x->re[at + dof] = re * c + im * s; /* (re + i im) e^{-i phase} */
                x->im[at + dof] = im * c - re * s;
            }
        }
    }

    /* Centres in the body frame. */
    for (int k = 0; k < 3; k++) {
        d->cg[k] += d->origin[k];
        d->cb[k] += d->origin[k];
    }
}

fbStatus fb_wamit_load(const char* prefix, double rho, double g, double ulen,
                       const double origin[3], fbWamitData* out, char* msg, size_t msg_size) {
    assert(prefix != NULL && out != NULL);
    memset(out, 0, sizeof *out);
    out->depth = INFINITY;
    out->iperout = 1;
    if (!(rho > 0.0) || !isfinite(rho) || !isfinite(g) || !isfinite(ulen)) {
        return fail_plain(FB_ERR_INVALID, msg, msg_size, "%s: rho %g must be positive", prefix,
                          rho);
    }
    fbStatus status = FB_OK;
    int pattern[36] = {0}; /* the entries prefix.1 gives */
    char* path = NULL;
    char* text = NULL;
    size_t length = 0;

    /* prefix.cfg: IPEROUT. */
    status = read_optional(prefix, ".cfg", &path, &text, &length, msg, msg_size);
    if (status == FB_OK && text != NULL) {
        status = parse_cfg(text, length, path, &out->iperout, msg, msg_size);
    }
    free(path);
    free(text);

    /* prefix.mmx: mass, centres, and WAMIT's g and ULEN (checked against the arguments). */
    fbWamitMass mass;
    memset(&mass, 0, sizeof mass);
    if (status == FB_OK) {
        status = read_optional(prefix, ".mmx", &path, &text, &length, msg, msg_size);
        if (status == FB_OK && text != NULL) {
            status = fb_wamit_parse_mmx(text, length, path, rho, ulen, &mass, msg, msg_size);
            out->has_mass = status == FB_OK;
            if (status == FB_OK && g > 0.0 && mass.g > 0.0 && scales_differ(g, mass.g)) {
                status = fail_plain(FB_ERR_INVALID, msg, msg_size,
                                    "%s: WAMIT's gravity %g m/s^2 differs from g = %g given (the "
                                    "data are nondimensional with WAMIT's g: give %g, or 0)",
                                    path, mass.g, g, mass.g);
            }
            if (status == FB_OK && ulen > 0.0 && mass.ulen > 0.0 &&
                scales_differ(ulen, mass.ulen)) {
                status = fail_plain(FB_ERR_INVALID, msg, msg_size,
                                    "%s: WAMIT's length scale %g m differs from ULEN = %g given "
                                    "(give %g, or 0)",
                                    path, mass.ulen, ulen, mass.ulen);
            }
        }
        free(path);
        free(text);
    }
    if (status == FB_OK) {
        out->g = g > 0.0 ? g : mass.g;
        out->ulen = ulen > 0.0 ? ulen : mass.ulen;
        out->rho = rho;
        if (!(out->g > 0.0) || !(out->ulen > 0.0)) {
            status = fail_plain(FB_ERR_INVALID, msg, msg_size,
                                "%s: g and ULEN must be given (positive) when there is no "
                                "%s.mmx to take them from",
                                prefix, prefix);
        }
    }
    if (status == FB_OK && out->has_mass) {
        memcpy(out->M, mass.M, sizeof out->M);
        out->mass = mass.M[0];
        out->volume = mass.volume[2];
        memcpy(out->cb, mass.cb, sizeof out->cb);
        memcpy(out->cg, mass.cg, sizeof out->cg);
        out->has_cg = 1;
    }

    /* prefix.pot: depth and XBODY. */
    if (status == FB_OK) {
        status = read_optional(prefix, ".pot", &path, &text, &length, msg, msg_size);
        if (status == FB_OK && text != NULL) {
            PotInfo pot = {0.0, {0.0, 0.0, 0.0, 0.0}};
            status = parse_pot(text, length, path, &pot, msg, msg_size);
            if (status == FB_OK) {
                out->has_pot = 1;
                out->depth = pot.hbot > 0.0 ? pot.hbot : INFINITY;
                memcpy(out->xbody, pot.xbody, sizeof out->xbody);
                if (pot.xbody[3] != 0.0) {
                    status = fail_plain(FB_ERR_UNSUPPORTED, msg, msg_size,
                                        "%s: XBODY(4) = %g deg: a body rotated about z in "
                                        "WAMIT's global frame is not supported",
                                        path, pot.xbody[3]);
                }
            }
        }
        free(path);
        free(text);
    }

    /* prefix.frc: VCG, when the .mmx did not give the centre of gravity. */
    if (status == FB_OK && !out->has_cg) {
        status = read_optional(prefix, ".frc", &path, &text, &length, msg, msg_size);
        double vcg = 0.0;
        if (status == FB_OK && text != NULL && parse_frc_vcg(text, length, &vcg)) {
            out->cg[2] = vcg;
            out->has_cg = 1;
        }
        free(path);
        free(text);
    }

    /* The body origin. */
    if (status == FB_OK) {
        if (origin != NULL) {
            memcpy(out->origin, origin, sizeof out->origin);
        } else if (out->has_pot) {
            memcpy(out->origin, out->xbody, sizeof out->origin);
        } else {
            status = fail_plain(FB_ERR_INVALID, msg, msg_size,
                                "%s.pot not found: give the WAMIT body origin's position in the "
                                "body frame explicitly",
                                prefix);
        }
    }
    if (status == FB_OK && !out->has_pot && (out->origin[0] != 0.0 || out->origin[1] != 0.0)) {
        status = fail_plain(FB_ERR_INVALID, msg, msg_size,
                            "%s.pot not found: moving the excitation's phase reference "
                            "horizontally needs its water depth and XBODY",
                            prefix);
    }

    /* prefix.1 (required). */
    if (status == FB_OK) {
        path = path_with(prefix, ".1");
        status = path == NULL ? fail_plain(FB_ERR_NOMEM, msg, msg_size, "out of memory")
                              : read_file(path, &text, &length, NULL, msg, msg_size);
        if (status == FB_OK) {
            status = parse_1(text, length, path, out->iperout, rho, out->g, out->ulen,
                             &out->radiation, pattern, msg, msg_size);
        }
        free(path);
        free(text);
        text = NULL;
    }

    /* prefix.hst (required). */
    if (status == FB_OK) {
        path = path_with(prefix, ".hst");
        status = path == NULL ? fail_plain(FB_ERR_NOMEM, msg, msg_size, "out of memory")
                              : read_file(path, &text, &length, NULL, msg, msg_size);
        if (status == FB_OK) {
            status = fb_wamit_parse_hst(text, length, path, rho, out->g, out->ulen, out->C, msg,
                                        msg_size);
        }
        free(path);
        free(text);
        text = NULL;
    }

    /* prefix.3 (optional). */
    if (status == FB_OK) {
        status = read_optional(prefix, ".3", &path, &text, &length, msg, msg_size);
        if (status == FB_OK && text != NULL) {
            int modes[6];
            status = parse_3(text, length, path, out->iperout, rho, out->g, out->ulen,
                             &out->excitation, modes, msg, msg_size);
            out->has_excitation = status == FB_OK;
            /* Every mode with added mass and damping has its excitation (a .3 without its
             * heave rows gave a heave 25 times too small). */
            for (int i = 0; status == FB_OK && i < 6; i++) {
                if (pattern[7 * i] && !modes[i]) {
                    status = fail_plain(FB_ERR_PARSE, msg, msg_size,
                                        "%s: no rows of mode %d, which %s.1 gives added mass and "
                                        "damping for: the excitation file is incomplete",
                                        path, i + 1, prefix);
                } else if (modes[i] && !pattern[7 * i]) {
                    status = fail_plain(FB_ERR_PARSE, msg, msg_size,
                                        "%s.1: no entry (%d,%d), though %s gives mode %d's "
                                        "excitation: the added mass and damping file is "
                                        "incomplete",
                                        prefix, i + 1, i + 1, path, i + 1);
                }
            }
        }
        free(path);
        free(text);
    }

    /* Everything to the body-frame origin. */
    if (status == FB_OK) {
        move_data(out);
    } else {
        fb_wamit_free(out);
    }
    return status;
}

void fb_wamit_free(fbWamitData* data) {
    if (data == NULL) {
        return;
    }
    fb_radiation_free(&data->radiation);
    fb_excitation_free(&data->excitation);
    data->has_excitation = 0;
}
