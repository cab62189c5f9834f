/* Reading the spectrum tables a wave definition names (CSV w,S) and loading every one of them
 * into the definition (io: reads files; the wave model itself reads none). */
#ifndef FREEBOARD_WAVES_IO_H
#define FREEBOARD_WAVES_IO_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/status.h>
#include <freeboard/waves.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Reads a spectrum table: CSV with a header line naming columns `w` [rad/s] and `S`
 * [m^2 s/rad] (other columns ignored; '#' lines and blank lines skipped). Returns FB_ERR_IO, or
 * FB_ERR_PARSE / FB_ERR_INVALID with "path:line: sentence" in msg. Free with
 * fb_spectrum_table_destroy. */
FB_API fbStatus fb_spectrum_table_read(const char* path, fbSpectrumTable** out, char* msg,
                                       size_t msg_size);

/** As fb_spectrum_table_read, from text in memory (need not be zero-terminated). */
FB_API fbStatus fb_spectrum_table_parse(const char* text, size_t length, const char* name,
                                        fbSpectrumTable** out, char* msg, size_t msg_size);

/** Frees a table. NULL is allowed. */
FB_API void fb_spectrum_table_destroy(fbSpectrumTable* table);

/** The tables a definition needs. */
typedef struct fbWaveTables fbWaveTables;

/** Reads every spectrum_file of a definition (relative paths relative to the directory of
 * `case_path`, which may be NULL) and points the definition's `table` fields at them. The
 * tables must outlive fb_waves_create (not the model: it copies them). Free with
 * fb_wave_tables_destroy. *out is NULL when no table is needed. */
FB_API fbStatus fb_wave_tables_load(fbWaveDef* def, const char* case_path, fbWaveTables** out,
                                    char* msg, size_t msg_size);

/** Frees tables. NULL is allowed. */
FB_API void fb_wave_tables_destroy(fbWaveTables* tables);

#ifdef __cplusplus
}
#endif

#endif
