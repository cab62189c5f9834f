/* Command-line parsing and helpers shared by the commands. */
#include "cli.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int cli_same_file(const char* a, const char* b) {
    struct stat sa, sb;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

/* The options that name a file a command writes, in every command ('-': standard output):
 * --out (a folder for simulate, modes and sweep: never the same file as an input file),
 * harmonic's --csv, --markdown and --coefficients, stats' --csv, waves' --spectrum. */
static int is_output(const CliOption* o) {
    static const char* const outputs[] = {"out", "csv", "markdown", "coefficients", "spectrum"};
    for (size_t k = 0; o->metavar && k < sizeof outputs / sizeof outputs[0]; ++k) {
        if (strcmp(o->name, outputs[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

/* An output file that is one of the command's files on the command line (a positional, an
 * option's FILE or another output), by identity whatever its spelling, is refused before
 * anything is read or written: `harmonic --table T.yml --csv T.yml` overwrote its own input. */
static int check_outputs(const CliArgs* args) {
    const CliOption* opts = args->command->options;
    for (int i = 0; i < args->all_count; ++i) {
        const CliOption* o = &opts[args->all_options[i]];
        const char* out = args->all_values[i];
        if (!is_output(o) || strcmp(out, "-") == 0) {
            continue;
        }
        for (int p = 0; p < args->positional_count; ++p) {
            if (cli_same_file(out, args->positional[p])) {
                cli_error(args,
                          "--%s %s is the input file %s: an output must not overwrite an "
                          "input; choose another name",
                          o->name, out, args->positional[p]);
                return CLI_EXIT_USAGE;
            }
        }
        for (int j = 0; j < args->all_count; ++j) {
            const CliOption* q = &opts[args->all_options[j]];
            int a_file = is_output(q) || (q->metavar && strcmp(q->metavar, "FILE") == 0);
            if (j != i && a_file && cli_same_file(out, args->all_values[j])) {
                cli_error(args, "--%s %s is the same file as --%s %s: %s; choose another name",
                          o->name, out, q->name, args->all_values[j],
                          is_output(q) ? "two outputs would overwrite each other"
                                       : "an output must not overwrite an input");
                return CLI_EXIT_USAGE;
            }
        }
    }
    return CLI_EXIT_OK;
}

/* Levenshtein distance of two short strings (for "did you mean"). */
static int edit_distance(const char* a, const char* b) {
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 63 || lb > 63) {
        return 99;
    }
    int row[64];
    for (int j = 0; j <= lb; ++j) {
        row[j] = j;
    }
    for (int i = 1; i <= la; ++i) {
        int diag = row[0];
        row[0] = i;
        for (int j = 1; j <= lb; ++j) {
            int up = row[j];
            int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            int best = diag + cost;
            best = up + 1 < best ? up + 1 : best;
            best = row[j - 1] + 1 < best ? row[j - 1] + 1 : best;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

void cli_print_help(const CliCommand* cmd, FILE* stream) {
    fprintf(stream, "freeboard %s: %s\n\nUsage: %s\n", cmd->name, cmd->purpose, cmd->usage);
    if (cmd->option_count > 0) {
        fprintf(stream, "\nOptions:\n");
    }
    for (int i = 0; i < cmd->option_count; ++i) {
        const CliOption* o = &cmd->options[i];
        char left[64];
        snprintf(left, sizeof left, "--%s%s%s", o->name, o->metavar ? " " : "",
                 o->metavar ? o->metavar : "");
        fprintf(stream, "  %-24s %s\n", left, o->help);
    }
    fprintf(stream, "  %-24s %s\n", "--help", "show this help and exit");
    if (cmd->details) {
        fprintf(stream, "\n%s\n", cmd->details);
    }
}

/* The command cli_parse last parsed, for cli_error_here. */
static const CliCommand* current_command = NULL;

void cli_error_here(const char* fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "freeboard %s: error: ", current_command ? current_command->name : "");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

void cli_error(const CliArgs* args, const char* fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "freeboard %s: error: ", args && args->command ? args->command->name : "");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

/* How many arguments a command takes besides its options, read from its usage line: the words
 * after "freeboard NAME" before the first option ("[CASE.yml]", "SWEEP.yml", "DIR", "[FILE]"). */
static int usage_positionals(const CliCommand* cmd) {
    const char* p = cmd->usage;
    int words = 0, count = 0;
    while (*p != '\0') {
        while (*p == ' ') {
            p++;
        }
        if (*p == '\0') {
            break;
        }
        const char* w = p;
        p += strcspn(p, " ");
        if (++words <= 2) {
            continue; /* "freeboard" and the command */
        }
        const char* c = *w == '[' ? w + 1 : w;
        if (!(*c >= 'A' && *c <= 'Z')) {
            break; /* the first option (or "(or mpirun ...)") */
        }
        count++;
    }
    return count;
}

int cli_parse(const CliCommand* cmd, int argc, char** argv, CliArgs* args) {
    memset(args, 0, sizeof *args);
    args->command = cmd;
    current_command = cmd;
    int options_done = 0;
    for (int i = 0; i < argc; ++i) {
        const char* a = argv[i];
        /* Positional arguments ("-" alone is a positional: standard input or output). */
        if (options_done || a[0] != '-' || a[1] == '\0') {
            if (args->positional_count >= CLI_MAX_POSITIONAL) {
                cli_error(args, "too many arguments ('%s'); see 'freeboard %s --help'", a,
                          cmd->name);
                return CLI_EXIT_USAGE;
            }
            args->positional[args->positional_count++] = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            options_done = 1;
            continue;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            cli_print_help(cmd, stdout);
            return -1;
        }
        if (a[1] != '-') {
            cli_error(args, "unknown option '%s'; options are spelt --name", a);
            return CLI_EXIT_USAGE;
        }

        /* --name or --name=value. */
        char name[64];
        const char* eq = strchr(a + 2, '=');
        size_t len = eq ? (size_t)(eq - (a + 2)) : strlen(a + 2);
        if (len >= sizeof name) {
            len = sizeof name - 1;
        }
        memcpy(name, a + 2, len);
        name[len] = '\0';
        int k = -1;
        for (int j = 0; j < cmd->option_count; ++j) {
            if (strcmp(cmd->options[j].name, name) == 0) {
                k = j;
            }
        }
        if (k < 0) {
            const char* best = NULL;
            int best_d = 3;
            for (int j = 0; j < cmd->option_count; ++j) {
                int d = edit_distance(name, cmd->options[j].name);
                if (d < best_d) {
                    best_d = d;
                    best = cmd->options[j].name;
                }
            }
            if (best) {
                cli_error(args, "unknown option '--%s'; did you mean '--%s'?", name, best);
            } else {
                cli_error(args, "unknown option '--%s'; see 'freeboard %s --help'", name,
                          cmd->name);
            }
            return CLI_EXIT_USAGE;
        }
        const CliOption* o = &cmd->options[k];
        if (o->metavar) {
            const char* v = eq ? eq + 1 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v) {
                cli_error(args, "option '--%s' needs a value (%s)", name, o->metavar);
                return CLI_EXIT_USAGE;
            }
            args->values[k] = v;
            if (args->all_count >= CLI_MAX_VALUES) {
                cli_error(args, "more than %d option values", CLI_MAX_VALUES);
                return CLI_EXIT_USAGE;
            }
            args->all_values[args->all_count] = v;
            args->all_options[args->all_count++] = k;
        } else if (eq) {
            cli_error(args, "option '--%s' takes no value", name);
            return CLI_EXIT_USAGE;
        }
        args->present[k] = 1;
    }

    /* Arguments the command does not take are refused, not ignored. */
    int allowed = usage_positionals(cmd);
    if (args->positional_count > allowed) {
        const char* extra = args->positional[allowed];
        if (allowed == 0) {
            cli_error(args,
                      "unexpected argument '%s': this command takes options only; see "
                      "'freeboard %s --help'",
                      extra, cmd->name);
        } else {
            cli_error(args,
                      "unexpected argument '%s': this command takes %d before its options; "
                      "see 'freeboard %s --help'",
                      extra, allowed, cmd->name);
        }
        return CLI_EXIT_USAGE;
    }
    return check_outputs(args);
}

static int option_index(const CliArgs* args, const char* name) {
    for (int j = 0; j < args->command->option_count; ++j) {
        if (strcmp(args->command->options[j].name, name) == 0) {
            return j;
        }
    }
    return -1;
}

const char* cli_value(const CliArgs* args, const char* name) {
    int k = option_index(args, name);
    return k >= 0 ? args->values[k] : NULL;
}

int cli_values(const CliArgs* args, const char* name, const char** out, int max) {
    int k = option_index(args, name), n = 0;
    for (int i = 0; k >= 0 && i < args->all_count; ++i) {
        if (args->all_options[i] == k) {
            if (n < max) {
                out[n] = args->all_values[i];
            }
            n++;
        }
    }
    return n;
}

int cli_flag(const CliArgs* args, const char* name) {
    int k = option_index(args, name);
    return k >= 0 ? args->present[k] : 0;
}

int cli_number(const CliArgs* args, const char* name, double* value) {
    const char* s = cli_value(args, name);
    char* end = NULL;
    double v = s ? strtod(s, &end) : NAN;
    if (!s || end == s || *end != '\0' || !isfinite(v)) {
        cli_error(args, "option '--%s': '%s' is not a number", name, s ? s : "");
        return CLI_EXIT_USAGE;
    }
    *value = v;
    return CLI_EXIT_OK;
}

int cli_positive(const CliArgs* args, const char* name, double* value) {
    double v;
    if (cli_number(args, name, &v) != CLI_EXIT_OK) {
        return CLI_EXIT_USAGE;
    }
    if (!(v > 0.0)) {
        cli_error(args, "option '--%s': must be a positive number, got %s", name,
                  cli_value(args, name));
        return CLI_EXIT_USAGE;
    }
    *value = v;
    return CLI_EXIT_OK;
}

/* Where a simulation key's value comes from: "--OPTION", "FILE:LINE:COLUMN" or "the default". */
static void value_origin(const CliArgs* args, const char* option, const char* key,
                         const char* case_path, char* buf, size_t size) {
    int line = 0, column = 0;
    if (option && cli_value(args, option)) {
        snprintf(buf, size, "--%s", option);
    } else if (case_path && fb_case_key_mark(case_path, key, &line, &column)) {
        snprintf(buf, size, "%s:%d:%d", case_path, line, column);
    } else {
        snprintf(buf, size, "the default");
    }
}

int cli_check_output_interval(const CliArgs* args, const fbCaseDef* def, const char* case_path) {
    double dt = def->sim.dt, oi = def->sim.output_interval, ratio = oi / dt;
    if (!(dt > 0.0) || !(oi > 0.0) ||
        (ratio >= 1.0 - 1e-9 && fabs(ratio - floor(ratio + 0.5)) < 1e-6)) {
        return CLI_EXIT_OK; /* whole (or not this check's to report) */
    }

    /* The multiples of dt either side of the interval, and time steps that divide it. */
    char from_oi[1100], from_dt[1100];
    value_origin(args, "output-interval", "simulation.output_interval", case_path, from_oi,
                 sizeof from_oi);
    value_origin(args, "dt", "simulation.dt", case_path, from_dt, sizeof from_dt);
    double below = floor(ratio) * dt, above = ceil(ratio) * dt, k = ceil(oi / dt);
    char b[32] = "", a[32];
    if (below > 0.0) {
        snprintf(b, sizeof b, "%.6g or ", below);
    }
    snprintf(a, sizeof a, "%.6g", above);
    cli_error(args,
              "simulation.output_interval %g s (%s) is not a whole multiple of simulation.dt "
              "%g s (%s): give --output-interval %s%s (simulation.output_interval in the case), "
              "or a time step that divides %g s, such as %.6g or %.6g",
              oi, from_oi, dt, from_dt, b, a, oi, oi / k, oi / (k + 1.0));
    return cli_value(args, "dt") || cli_value(args, "output-interval") ? CLI_EXIT_USAGE
                                                                       : CLI_EXIT_ERROR;
}

const char* cli_nearest(const char* typed, const char* const* names, int count) {
    const char* best = NULL;
    int best_d = 3;
    for (int j = 0; j < count; ++j) {
        int d = edit_distance(typed, names[j]);
        if (d < best_d) {
            best_d = d;
            best = names[j];
        }
    }
    return best;
}

int cli_load_case(const CliArgs* args, fbCaseDef* def, const char** path) {
    const char* pos = args->positional_count > 0 ? args->positional[0] : NULL;
    const char* opt = cli_value(args, "case");
    *path = NULL;
    if (pos && opt) {
        cli_error(args, "the case is given twice ('%s' and --case '%s'); give one", pos, opt);
        return CLI_EXIT_USAGE;
    }
    const char* file = pos ? pos : opt;
    if (!file) {
        *def = fb_case_def_default();
        return CLI_EXIT_OK;
    }
    char msg[1024];
    fbStatus st = fb_case_load(file, def, msg, sizeof msg);
    if (st != FB_OK) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }
    *path = file;
    return CLI_EXIT_OK;
}
