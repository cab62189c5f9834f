/* Case files: numbers, ranges and messages in words (case_private.h): "must be a number of
 * metres greater than 0", "> 0 and <= 5", "file:line:column: key: sentence".
 */
#include <freeboard/case.h>

#include <assert.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_private.h"

/* Writes "file:line:column: path: sentence" (path omitted when empty) and returns status. */
fbStatus fb_case_report(fbCaseReader* reader, fbStatus status, int line, int column,
                        const char* path, const char* fmt, ...) {
    if (reader->msg == NULL || reader->msg_size == 0) {
        return status;
    }
    int n;
    if (reader->file == NULL) {
        /* fb_case_set without a file: "path: sentence". */
        n = snprintf(reader->msg, reader->msg_size, "%s%s", path, path[0] ? ": " : "");
    } else if (path[0] != '\0') {
        n = snprintf(reader->msg, reader->msg_size, "%s:%d:%d: %s: ", reader->file, line, column,
                     path);
    } else {
        n = snprintf(reader->msg, reader->msg_size, "%s:%d:%d: ", reader->file, line, column);
    }
    if (n >= 0 && (size_t)n < reader->msg_size) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(reader->msg + n, reader->msg_size - (size_t)n, fmt, args);
        va_end(args);
    }
    return status;
}

/* The text after "got" for a value: the number itself if it reads as one, else a description. */
const char* fb_case_got_text(const fbYamlNode* node, char* buf, size_t size) {
    double v;
    if (fb_yaml_double(node, &v) == FB_OK) {
        snprintf(buf, size, "%s", node->text);
        return buf;
    }
    return fb_yaml_describe(node, buf, size);
}

/* ---------------------------------------------------------------------------------------------
 * Numbers and ranges in words
 * ------------------------------------------------------------------------------------------- */

const char* fb_case_format_number(double value, char* buf, size_t size) {
    fb_range_number_text(value, buf, size);
    /* Whole numbers get ".0" so that they read as real numbers: "53.0". */
    if (strpbrk(buf, ".eEni") == NULL && strlen(buf) + 2 < size) {
        strcat(buf, ".0");
    }
    return buf;
}

const char* fb_case_range_text(const fbKeySpec* spec, char* buf, size_t size) {
    fbRange r = spec->range;
    char lo[48], hi[48];

    /* Integers: "1 to 100000" or ">= 1". */
    if (spec->kind == FB_KEY_INT) {
        if (isfinite(r.max)) {
            snprintf(buf, size, "%.0f to %.0f", r.min, r.max);
        } else {
            snprintf(buf, size, ">= %.0f", r.min);
        }
        return buf;
    }

    /* Numbers: "> 0", "> 0 and <= 5", "any value". */
    fb_range_number_text(r.min, lo, sizeof lo);
    fb_range_number_text(r.max, hi, sizeof hi);
    if (!isfinite(r.min) && !isfinite(r.max)) {
        snprintf(buf, size, "any value");
    } else if (!isfinite(r.max)) {
        snprintf(buf, size, "%s %s", r.min_open ? ">" : ">=", lo);
    } else if (!isfinite(r.min)) {
        snprintf(buf, size, "%s %s", r.max_open ? "<" : "<=", hi);
    } else {
        snprintf(buf, size, "%s %s and %s %s", r.min_open ? ">" : ">=", lo,
                 r.max_open ? "<" : "<=", hi);
    }
    return buf;
}

const char* fb_case_special_range_text(const fbKeySpec* spec, char* buf, size_t size) {
    const char* text = spec->special->range_text;
    if (text[0] != ',') {
        snprintf(buf, size, "%s", text);
        return buf;
    }
    char range[160];
    snprintf(buf, size, "%s%s", fb_case_range_text(spec, range, sizeof range), text);
    return buf;
}

/* snprintf for texts that may be cut short. */
void fb_case_put(char* buf, size_t size, const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    vsnprintf(buf, size, fmt, args);
    va_end(args);
}

/* What a key's value must be, as it follows "must be": "a positive number of metres",
 * "rectangle or circtangle", "a whole number from 1 to 100000". */
const char* fb_case_requirement(const fbKeySpec* spec, char* buf, size_t size) {
    fbRange r = spec->range;
    char lo[48], hi[48], unit[48] = "";

    if (spec->unit_word != NULL) {
        snprintf(unit, sizeof unit, " of %s", spec->unit_word);
    }
    fb_range_number_text(r.min, lo, sizeof lo);
    fb_range_number_text(r.max, hi, sizeof hi);

    switch (spec->kind) {
        case FB_KEY_NUMBER:
        case FB_KEY_SPECIAL:
            if (r.min == 0.0 && r.min_open && !isfinite(r.max)) {
                fb_case_put(buf, size, "a positive number%s", unit);
            } else if (!isfinite(r.min) && !isfinite(r.max)) {
                fb_case_put(buf, size, "a finite number%s", unit);
            } else if (!isfinite(r.max)) {
                fb_case_put(buf, size, "a number%s %s %s", unit,
                            r.min_open ? "greater than" : "of at least", lo);
            } else if (!isfinite(r.min)) {
                fb_case_put(buf, size, "a number%s %s %s", unit,
                            r.max_open ? "less than" : "of at most", hi);
            } else {
                fb_case_put(buf, size, "a number%s %s %s and %s %s", unit,
                            r.min_open ? "greater than" : "of at least", lo,
                            r.max_open ? "less than" : "at most", hi);
            }
            break;
        case FB_KEY_INT:
            if (isfinite(r.max)) {
                fb_case_put(buf, size, "a whole number from %.0f to %.0f", r.min, r.max);
            } else {
                fb_case_put(buf, size, "a whole number of at least %.0f", r.min);
            }
            break;
        case FB_KEY_CHOICE: {
            /* "a, b or c" */
            size_t n = 0;
            buf[0] = '\0';
            for (int i = 0; i < spec->choice_count && n < size; i++) {
                const char* sep = i == 0 ? "" : i == spec->choice_count - 1 ? " or " : ", ";
                int k = snprintf(buf + n, size - n, "%s%s", sep, spec->choices[i]);
                n += k > 0 ? (size_t)k : 0;
            }
            break;
        }
        case FB_KEY_TEXT:
            fb_case_put(buf, size, "a text of 1 to %zu characters", spec->text_size - 1);
            break;
        case FB_KEY_TABLE:
            fb_case_put(buf, size, "a mapping of keys");
            break;
        case FB_KEY_LIST:
            fb_case_put(buf, size, "a sequence of mappings");
            break;
    }
    return buf;
}
