/* Reading text files for the line-oriented readers (private). */
#define _POSIX_C_SOURCE 200809L
#include "textfile.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

fbStatus fb_text_read_file(const char* path, char** out, size_t* out_length, int* absent, char* msg,
                           size_t msg_size) {
    *out = NULL;
    *out_length = 0;
    if (absent) {
        *absent = 0;
    }

    /* Open the file. */
    FILE* f = fopen(path, "rb");
    if (f == NULL) {
        int err = errno;
        if (absent) {
            *absent = err == ENOENT;
        }
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "cannot open '%s': %s", path, strerror(err));
        }
        return FB_ERR_IO;
    }

    /* Read it whole into a buffer that doubles as it fills (one spare byte for the NUL). */
    size_t capacity = 1 << 16;
    size_t length = 0;
    char* text = malloc(capacity);
    int err = 0;
    errno = 0;
    while (text != NULL) {
        length += fread(text + length, 1, capacity - 1 - length, f);
        if (ferror(f)) {
            err = errno != 0 ? errno : EIO;
            break;
        }
        if (length < capacity - 1) {
            break; /* end of file */
        }
        char* grown = capacity <= SIZE_MAX / 2 ? realloc(text, capacity * 2) : NULL;
        if (grown == NULL) {
            free(text);
            text = NULL;
            break;
        }
        text = grown;
        capacity *= 2;
    }
    fclose(f);
    if (text == NULL || err != 0) {
        free(text);
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "cannot read '%s': %s", path,
                     strerror(err != 0 ? err : ENOMEM));
        }
        return err != 0 ? FB_ERR_IO : FB_ERR_NOMEM;
    }
    /* A byte-order mark is not text. */
    size_t bom = fb_text_bom(text, length);
    memmove(text, text + bom, length - bom);
    length -= bom;
    text[length] = '\0';
    *out = text;
    *out_length = length;
    return FB_OK;
}

char* fb_text_copy(const char* text, size_t length, const char* name, char* msg, size_t msg_size) {
    char* copy = malloc(length + 1);
    if (copy == NULL) {
        if (msg != NULL && msg_size > 0) {
            snprintf(msg, msg_size, "%s: out of memory", name);
        }
        return NULL;
    }
    if (length > 0) {
        memcpy(copy, text, length);
    }
    copy[length] = '\0';
    return copy;
}

fbStatus fb_text_vfail(char* msg, size_t msg_size, fbStatus status, const char* name, long line,
                       const char* fmt, va_list args) {
    if (msg == NULL || msg_size == 0) {
        return status;
    }
    int used = line > 0 ? snprintf(msg, msg_size, "%s:%ld: ", name, line)
                        : snprintf(msg, msg_size, "%s: ", name);
    if (used >= 0 && (size_t)used < msg_size) {
        vsnprintf(msg + used, msg_size - (size_t)used, fmt, args);
    }
    return status;
}

fbStatus fb_text_fail(char* msg, size_t msg_size, fbStatus status, const char* name, long line,
                      const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    fb_text_vfail(msg, msg_size, status, name, line, fmt, args);
    va_end(args);
    return status;
}

int fb_text_is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r';
}

void fb_text_trim(char** begin, char** end) {
    while (*begin < *end && fb_text_is_blank(**begin)) {
        (*begin)++;
    }
    while (*end > *begin && fb_text_is_blank((*end)[-1])) {
        (*end)--;
    }
}

fbStatus fb_text_check_end(const char* text, size_t length, const char* name, char* msg,
                           size_t msg_size) {
    if (length == 0 || text[length - 1] == '\n') {
        return FB_OK;
    }
    long line = 1;
    for (size_t i = 0; i < length; ++i) {
        line += text[i] == '\n';
    }
    return fb_text_fail(msg, msg_size, FB_ERR_PARSE, name, line,
                        "the last line has no end of line: the file looks cut (add one if it is "
                        "complete)");
}

int fb_text_decimal(const char* text, size_t length) {
    size_t i = 0, digits = 0;
    if (i < length && (text[i] == '+' || text[i] == '-')) {
        ++i;
    }
    for (; i < length && text[i] >= '0' && text[i] <= '9'; ++i) {
        ++digits;
    }
    if (i < length && text[i] == '.') {
        for (++i; i < length && text[i] >= '0' && text[i] <= '9'; ++i) {
            ++digits;
        }
    }
    if (digits == 0) {
        return 0;
    }
    if (i < length && (text[i] == 'e' || text[i] == 'E')) {
        size_t exp_digits = 0;
        ++i;
        if (i < length && (text[i] == '+' || text[i] == '-')) {
            ++i;
        }
        for (; i < length && text[i] >= '0' && text[i] <= '9'; ++i) {
            ++exp_digits;
        }
        if (exp_digits == 0) {
            return 0;
        }
    }
    return i == length;
}

int fb_text_number(const char* begin, const char* end, double* value) {
    if (begin == end || !fb_text_decimal(begin, (size_t)(end - begin))) {
        return 0;
    }
    /* strtod on a terminated copy, so that it cannot read past the field. */
    char buf[128];
    size_t len = (size_t)(end - begin);
    const char* text = begin;
    if (len < sizeof buf) {
        memcpy(buf, begin, len);
        buf[len] = '\0';
        text = buf;
    }
    char* stop = NULL;
    double v = strtod(text, &stop);
    if (stop != text + len || !isfinite(v)) {
        return 0;
    }
    *value = v;
    return 1;
}

int fb_text_quote_length(const char* begin, const char* end) {
    size_t len = (size_t)(end - begin);
    return len > FB_TEXT_QUOTE_MAX ? FB_TEXT_QUOTE_MAX : (int)len;
}

const char* fb_text_ellipsis(const char* begin, const char* end) {
    return end - begin > FB_TEXT_QUOTE_MAX ? "..." : "";
}

fbStatus fb_text_parser_fail(const fbTextParser* p, fbStatus status, long line_no, const char* fmt,
                             ...) {
    va_list args;
    va_start(args, fmt);
    fb_text_vfail(p->msg, p->msg_size, status, p->name, line_no, fmt, args);
    va_end(args);
    return status;
}

size_t fb_text_bom(const char* text, size_t length) {
    return length >= 3 && (unsigned char)text[0] == 0xef && (unsigned char)text[1] == 0xbb &&
                   (unsigned char)text[2] == 0xbf
               ? 3
               : 0;
}

int fb_text_semicolons(const char* begin, const char* end) {
    size_t n = (size_t)(end - begin);
    return memchr(begin, ';', n) != NULL && memchr(begin, ',', n) == NULL;
}

/* Lower-case ASCII. */
static int lower(int c) {
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

/* Edit distance (insertions, deletions, substitutions and swaps of neighbours), ignoring case;
 * texts longer than 63 bytes count as far from everything. */
static int edit_distance(const char* a, const char* b) {
    enum { N = 64 };
    size_t na = strlen(a), nb = strlen(b);
    if (na >= N || nb >= N) {
        return INT_MAX;
    }
    int d[N][N];
    for (size_t i = 0; i <= na; i++) {
        d[i][0] = (int)i;
    }
    for (size_t j = 0; j <= nb; j++) {
        d[0][j] = (int)j;
    }
    for (size_t i = 1; i <= na; i++) {
        for (size_t j = 1; j <= nb; j++) {
            int cost = lower(a[i - 1]) != lower(b[j - 1]);
            int best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) {
                best = d[i][j - 1] + 1;
            }
            if (d[i - 1][j - 1] + cost < best) {
                best = d[i - 1][j - 1] + cost;
            }
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1]) && d[i - 2][j - 2] + 1 < best) {
                best = d[i - 2][j - 2] + 1;
            }
            d[i][j] = best;
        }
    }
    return d[na][nb];
}

/* The candidate closest to `typed` if it is reasonably close (about one edit in three letters),
 * else NULL. */
const char* fb_text_suggest(const char* typed, const char* const* candidates, int count) {
    int limit = (int)((strlen(typed) + 2) / 3);
    if (limit < 1) {
        limit = 1;
    }
    if (limit > 3) {
        limit = 3;
    }
    const char* best = NULL;
    int best_distance = INT_MAX;
    for (int i = 0; i < count; i++) {
        int d = edit_distance(typed, candidates[i]);
        if (d <= limit && d < (int)strlen(candidates[i]) && d < best_distance) {
            best = candidates[i];
            best_distance = d;
        }
    }
    return best;
}
