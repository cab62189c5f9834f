/* The range table's functions (range.h). */
#include "range.h"

#include <stdio.h>
#include <stdlib.h>

#include "internal.h"

int fb_range_contains(double v, fbRange r) {
    int above = r.min_open ? v > r.min : v >= r.min;
    int below = r.max_open ? v < r.max : v <= r.max;
    return above && below;
}

const char* fb_range_number_text(double value, char* buf, size_t size) {
    double magnitude = fabs(value);
    if (value == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15)) {
        for (int decimals = 0; decimals <= 20; decimals++) {
            snprintf(buf, size, "%.*f", decimals, value);
            if (strtod(buf, NULL) == value) {
                return buf;
            }
        }
    }
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(buf, size, "%.*g", digits, value);
        if (strtod(buf, NULL) == value) {
            break;
        }
    }
    return buf;
}

const char* fb_range_text(fbRange r, char* buf, size_t size) {
    char lo[48], hi[48];
    fb_range_number_text(r.min, lo, sizeof lo);
    fb_range_number_text(r.max, hi, sizeof hi);
    if (!isfinite(r.min) && !isfinite(r.max)) {
        snprintf(buf, size, "any finite value");
    } else if (!isfinite(r.max)) {
        snprintf(buf, size, "%s%s, inf)", r.min_open ? "(" : "[", lo);
    } else if (!isfinite(r.min)) {
        snprintf(buf, size, "(-inf, %s%s", hi, r.max_open ? ")" : "]");
    } else {
        snprintf(buf, size, "%s%s, %s%s", r.min_open ? "(" : "[", lo, hi, r.max_open ? ")" : "]");
    }
    return buf;
}

fbStatus fb_range_check(const char* field, double v, fbRange r, const char* unit, char* msg,
                        size_t msg_size) {
    if (isfinite(v) && fb_range_contains(v, r)) {
        return FB_OK;
    }
    char interval[128], value[48];
    return fb_fail(FB_ERR_INVALID, msg, msg_size, "%s = %s: must be %sin %s%s%s", field,
                   fb_range_number_text(v, value, sizeof value), isfinite(v) ? "" : "finite and ",
                   fb_range_text(r, interval, sizeof interval), unit ? " " : "", unit ? unit : "");
}
