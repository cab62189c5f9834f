/* Hydrodynamic coefficient files and the case lists they are made from.
 *
 * A coefficient file (YAML, written by `freeboard harmonic --coefficients FILE`, referenced by a
 * case as `hydro.coefficients: FILE`) holds, for each direction of the pontoon (`long`,
 * `transverse`, `vertical`), a list of entries: added mass, linear and quadratic damping and the
 * equivalent drag coefficient, each with the range of periods and KC it holds for. The damping
 * force of an entry is F = -B1 u - Bq |u| u (u the velocity of the body relative to the water),
 * whose equivalent linear damping at velocity amplitude V is B1 + (8 / (3 pi)) Bq V.
 *
 * A case list (YAML, `freeboard harmonic --table FILE`) names the CFD cases: for each, its force
 * file(s) and its motion (docs/cli.md). Errors are "file:line:column: key: sentence".
 *
 * A heading table (CSV, `freeboard drag --table FILE`) names the steady-current CFD runs: a
 * header with the columns heading and force and optionally area (each once, nothing else), then
 * one row per section's force file. Errors are "file:line: sentence".
 */
#ifndef FREEBOARD_COEFFICIENTS_H
#define FREEBOARD_COEFFICIENTS_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/coefficient_table.h>
#include <freeboard/export.h>
#include <freeboard/forces.h>
#include <freeboard/harmonic.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Writes a coefficient file (YAML with a comment per key) that fb_coefficients_read reads back
 * to the same numbers (%.17g). FB_ERR_IO when the stream fails. */
FB_API fbStatus fb_coefficients_write(FILE* stream, const fbCoefficients* coefficients);

/** Reads a coefficient file. FB_ERR_IO, or FB_ERR_PARSE / FB_ERR_INVALID with
 * "path:line:column: key: sentence" in msg. *out is a new set (fb_coefficients_destroy). */
FB_API fbStatus fb_coefficients_read(const char* path, fbCoefficients** out, char* msg,
                                     size_t msg_size);

/** As fb_coefficients_read, from text in memory; `name` for messages. */
FB_API fbStatus fb_coefficients_parse(const char* text, size_t length, const char* name,
                                      fbCoefficients** out, char* msg, size_t msg_size);

/** One CFD case of a case list. */
typedef struct fbHarmonicCase {
    char name[64];        /* `name:` */
    int force_count;      /* files of `force:` (one, or a list whose signals are summed) */
    char** force;         /* their paths, relative ones taken from the list's directory */
    char* column;         /* `column:` (CSV), NULL for the second column */
    fbForceSelect select; /* `part:`, `component:`; select.column is `column` */
    fbHarmonicDef motion; /* `period:`, `velocity:` or `kc:`, `length:`, `displaced_mass:`,
                             `ramp:`, `time_shift:`, `harmonics:`, `oscillating:` */
    double current;       /* `current:` steady current [m/s], default 0 */
    int line;             /* line of the case in the list */
} fbHarmonicCase;

/** A case list. Cases owned. */
typedef struct fbHarmonicCases {
    int count;
    fbHarmonicCase* cases;
    double density;        /* `density:` [kg/m^3] for the Morison fit, default 1025 */
    double projected_area; /* `projected_area:` A_p [m^2] of the Morison Cd; NAN when absent */
    fbDirection direction; /* `direction:` of the coefficients, default long */
} fbHarmonicCases;

/** Reads a case list: top-level `density`, `projected_area`, `direction`, defaults for any case
 * key, and `cases:`, a list of mappings each with `name` and `force` at least. */
FB_API fbStatus fb_harmonic_cases_read(const char* path, fbHarmonicCases** out, char* msg,
                                       size_t msg_size);

/** As fb_harmonic_cases_read, from text; relative force paths are taken from `base_dir` (NULL or
 * "" for the current directory). */
FB_API fbStatus fb_harmonic_cases_parse(const char* text, size_t length, const char* name,
                                        const char* base_dir, fbHarmonicCases** out, char* msg,
                                        size_t msg_size);

/** Frees a case list. NULL is allowed. */
FB_API void fb_harmonic_cases_destroy(fbHarmonicCases* cases);

/** One row of a heading table: a section's force file at a heading. */
typedef struct fbDragRow {
    double heading; /* [deg], finite */
    char* force;    /* the force file, relative paths taken from the table's directory */
    double area;    /* [m^2] >= 0; NAN when the row gives none (no area column, or empty) */
    int line;       /* of the row in the table */
} fbDragRow;

/** A heading table: its rows in the file's order. Rows owned. */
typedef struct fbDragTable {
    int count; /* >= 1 */
    fbDragRow* rows;
} fbDragTable;

/** Reads a heading table (CSV: heading,force[,area]; `#` comments and blank lines skipped; a
 * UTF-8 byte-order mark accepted). Refused, with "path:line: sentence" in msg: a header that
 * lacks heading or force or has another or a repeated column, a row whose number of fields
 * differs from the header's, a heading or area that is not a finite decimal number (an area
 * must be >= 0), an empty force field, a ';'-separated file, a last line without its end of
 * line, a table without rows. *out (freed with fb_drag_table_destroy) is NULL on failure. */
FB_API fbStatus fb_drag_table_read(const char* path, fbDragTable** out, char* msg, size_t msg_size);

/** As fb_drag_table_read, from `length` bytes of text (need not be zero-terminated) named
 * `name` in messages (NULL: "heading table"); relative force paths are taken from `base_dir`
 * (NULL or "" for the current directory). */
FB_API fbStatus fb_drag_table_parse(const char* text, size_t length, const char* name,
                                    const char* base_dir, fbDragTable** out, char* msg,
                                    size_t msg_size);

/** Frees a heading table. NULL is allowed. */
FB_API void fb_drag_table_destroy(fbDragTable* table);

#ifdef __cplusplus
}
#endif

#endif
