/* What the program's NetCDF writers share (results.nc, spectral.nc): the macro that stops at the
 * first netCDF error with "path: netCDF: message" in msg (jumping to the caller's `fail` label),
 * and a text attribute. The library's own series writer (src/io/series.c) has its own. */
#ifndef FREEBOARD_APP_NCOUT_H
#define FREEBOARD_APP_NCOUT_H

#include <netcdf.h>
#include <stdio.h>
#include <string.h>

/* Needs `path`, `msg`, `msg_size` and a label `fail` in the calling function. */
#define NC(call)                                                                                   \
    do {                                                                                           \
        int nc_status_ = (call);                                                                   \
        if (nc_status_ != NC_NOERR) {                                                              \
            snprintf(msg, msg_size, "%s: netCDF: %s", path, nc_strerror(nc_status_));              \
            goto fail;                                                                             \
        }                                                                                          \
    } while (0)

/* A text attribute `name` of variable `var` (NC_GLOBAL for the file). */
static inline int nc_out_text(int nc, int var, const char* name, const char* text) {
    return nc_put_att_text(nc, var, name, strlen(text), text);
}

#endif
