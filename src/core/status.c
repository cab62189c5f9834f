/* Status codes and their messages, in one table so they cannot drift. */
#include <freeboard/status.h>

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include "internal.h"

typedef struct StatusEntry {
    fbStatus status;
    const char* message;
} StatusEntry;

static const StatusEntry status_table[] = {
    {FB_OK, "success"},
    {FB_ERR_INVALID, "a value is out of its valid range"},
    {FB_ERR_PARSE, "the input could not be parsed"},
    {FB_ERR_IO, "a file could not be read or written"},
    {FB_ERR_NOMEM, "out of memory"},
    {FB_ERR_UNSUPPORTED, "not supported by this build"},
    {FB_ERR_NUMERIC, "the computation produced a non-finite or diverging value"},
};

const char* fb_status_str(fbStatus status) {
    for (size_t i = 0; i < sizeof status_table / sizeof status_table[0]; ++i) {
        if (status_table[i].status == status) {
            return status_table[i].message;
        }
    }
    return "unknown status";
}

fbStatus fb_fail(fbStatus status, char* msg, size_t msg_size, const char* fmt, ...) {
    if (msg != NULL && msg_size > 0) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(msg, msg_size, fmt, args);
        va_end(args);
    }
    return status;
}

/* A size in bytes as "12.3 GB", "4.1e+290 TB". */
static void bytes_text(double bytes, char* buf, size_t size) {
    static const char* const units[] = {"bytes", "kB", "MB", "GB", "TB"};
    int u = 0;
    while (u < 4 && bytes >= 1000.0) {
        bytes /= 1000.0;
        ++u;
    }
    snprintf(buf, size, "%.3g %s", bytes, units[u]);
}

fbStatus fb_count_check(double count, double limit, double bytes_each, const char* what,
                        const char* memory, char* msg, size_t msg_size) {
    if (count >= 0.0 && count <= limit) {
        return FB_OK;
    }
    if (!(count >= 0.0) || !(count < INFINITY)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "%s is %g, not a count (at most %.4g)", what,
                       count, limit);
    }
    if (memory == NULL) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "%s is %.4g, more than the limit of %.4g",
                       what, count, limit);
    }
    char size[48];
    bytes_text(count * bytes_each, size, sizeof size);
    return fb_fail(FB_ERR_INVALID, msg, msg_size,
                   "%s is %.4g, more than the limit of %.4g (it would take %s %s)", what, count,
                   limit, size, memory);
}
