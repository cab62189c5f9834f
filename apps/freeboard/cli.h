/* Shared pieces of the freeboard command-line program. */
#ifndef FREEBOARD_CLI_H
#define FREEBOARD_CLI_H

#include <stdio.h>

#include <freeboard/freeboard.h>

/* Exit statuses. */
#define CLI_EXIT_OK 0
#define CLI_EXIT_ERROR 1 /* bad input, failed computation */
#define CLI_EXIT_USAGE 2 /* bad command line */

/* Most options one command may have. */
#define CLI_MAX_OPTIONS 24
#define CLI_MAX_POSITIONAL 4
/* Most option values on one command line (options may repeat, e.g. --force A --force B). */
#define CLI_MAX_VALUES 64

/* An option of a command: `--name VALUE` (metavar set) or a flag `--name`. */
typedef struct CliOption {
    const char* name;    /* without the leading dashes */
    const char* metavar; /* NULL for a flag */
    const char* help;
} CliOption;

/* A command: its name, a one-line purpose, its usage line, its options and handler. */
typedef struct CliArgs CliArgs;
typedef struct CliCommand {
    const char* name;
    const char* purpose;
    const char* usage;
    const char* details; /* paragraph printed by --help after the options, may be NULL */
    const CliOption* options;
    int option_count;
    int (*run)(const CliArgs* args);
} CliCommand;

/* Parsed command line. */
struct CliArgs {
    const CliCommand* command;
    const char* positional[CLI_MAX_POSITIONAL];
    int positional_count;
    const char* values[CLI_MAX_OPTIONS]; /* value of each option, NULL when absent */
    int present[CLI_MAX_OPTIONS];        /* 1 when the option was given */
    /* Every value in command-line order with its option's index; `values` keeps the last. */
    const char* all_values[CLI_MAX_VALUES];
    int all_options[CLI_MAX_VALUES];
    int all_count;
};

/* Parses argv (after the command name). Prints the error and returns CLI_EXIT_USAGE on failure;
 * returns -1 when --help was printed (the caller exits 0), CLI_EXIT_OK otherwise. */
int cli_parse(const CliCommand* cmd, int argc, char** argv, CliArgs* args);

/* 1 when paths a and b name one existing file (device and inode: a link or another spelling
 * of the same file counts). */
int cli_same_file(const char* a, const char* b);

/* Prints a command's --help text. */
void cli_print_help(const CliCommand* cmd, FILE* stream);

/* Value of an option by name, or NULL. */
const char* cli_value(const CliArgs* args, const char* name);

/* Every value of a repeatable option, in order: stores at most `max` in out and returns how
 * many were given. */
int cli_values(const CliArgs* args, const char* name, const char** out, int max);

/* 1 if the option was given. */
int cli_flag(const CliArgs* args, const char* name);

/* Prints "freeboard COMMAND: error: ..." to stderr. */
void cli_error(const CliArgs* args, const char* fmt, ...);

/* As cli_error for code that has no CliArgs (the figures, the sweep's tables): the command is
 * the one cli_parse last parsed. */
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
void cli_error_here(const char* fmt, ...);

/* Loads the case named by the first positional argument or --case (an error if both), or the
 * embedded default. Prints the error and returns non-zero on failure. `path` receives the
 * file name or NULL. */
int cli_load_case(const CliArgs* args, fbCaseDef* def, const char** path);

/* Parses a finite number; prints an error naming the option on failure. */
int cli_number(const CliArgs* args, const char* name, double* value);

/* Parses a finite number > 0; prints an error naming the option on failure (CLI_EXIT_USAGE). */
int cli_positive(const CliArgs* args, const char* name, double* value);

/* Checks that simulation.output_interval is a whole multiple of simulation.dt, as the case and
 * the options (--dt, --output-interval) leave them; else prints what to set, where each value
 * comes from (the option, `case_path`:line:column, or the default) and returns CLI_EXIT_USAGE
 * when an option is involved, CLI_EXIT_ERROR otherwise. */
int cli_check_output_interval(const CliArgs* args, const fbCaseDef* def, const char* case_path);

/* The name nearest to `typed` (at most two edits), or NULL: the "did you mean" of the
 * program. */
const char* cli_nearest(const char* typed, const char* const* names, int count);

/* Writes the built-in demo motion record for `cells` as CSV text into a new buffer (the caller
 * frees it); *length receives its size. Returns NULL when out of memory. */
char* cli_demo_motions(const fbCells* cells, size_t* length);

/* The options of freeboard simulate that both kinds of case take (cmd_simulate.c). */
typedef struct SimulateOptions {
    int formats;          /* SERIES_OUT_NC | SERIES_OUT_CSV (runout.h) */
    const char* channels; /* --channels patterns or NULL */
    int deflate;          /* 0..9 */
    int threads;          /* >= 1 */
    int progress;         /* a progress bar on stderr */
    int baseline;         /* run the baseline too */
} SimulateOptions;

/* Reads them from the command line (prints the error, returns CLI_EXIT_USAGE). */
int cli_simulate_options(const CliArgs* args, SimulateOptions* options);

/* The NetCDF attributes of a run's time series (title, history, source, the case text). */
void cli_simulate_attributes(const CliArgs* args, const fbCaseDef* def, const char* case_path,
                             char* case_text, fbSeriesWriterDef* attrs, char* title,
                             size_t title_size, char* history, size_t history_size);

/* The resolved case as YAML text (malloc'd), or NULL. */
char* cli_case_text(const fbCaseDef* def);

/* freeboard spectral --scatter (cmd_spectral_scatter.c): long-term rates into `dir`. */
int cli_spectral_scatter(const CliArgs* args, const fbCaseDef* def, const char* case_path,
                         const char* scatter, int frequencies, const char* dir);

/* Commands. */
extern const CliCommand cli_cmd_init;
extern const CliCommand cli_cmd_cells;
extern const CliCommand cli_cmd_loads;
extern const CliCommand cli_cmd_waves;
extern const CliCommand cli_cmd_simulate;
extern const CliCommand cli_cmd_modes;
extern const CliCommand cli_cmd_hydro;
extern const CliCommand cli_cmd_harmonic;
extern const CliCommand cli_cmd_drag;
extern const CliCommand cli_cmd_dambreak;
extern const CliCommand cli_cmd_sweep;
extern const CliCommand cli_cmd_stats;
extern const CliCommand cli_cmd_spectral;

#endif
