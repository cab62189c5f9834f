/* Time series for the library's other readers (private). */
#ifndef FREEBOARD_SERIES_PRIVATE_H
#define FREEBOARD_SERIES_PRIVATE_H

#include <stddef.h>

#include <freeboard/status.h>

/* When `path` is a NetCDF file (by its first bytes), reads it (fb_series_read) and writes it
 * as CSV text (t and its columns, 17 significant digits) into a new buffer (*text, *length; the
 * caller frees it) and sets *is_netcdf = 1; otherwise sets *is_netcdf = 0 and reads nothing.
 * The status and message of fb_series_read. */
fbStatus fb_series_csv_text(const char* path, char** text, size_t* length, int* is_netcdf,
                            char* msg, size_t msg_size);

#endif
