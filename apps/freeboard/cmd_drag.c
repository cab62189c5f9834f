/* freeboard drag: drag coefficients from the mean force of a steady-current CFD run, per section
 * and in total (the CFD report's Tables 5-6). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_forces.h"

static const CliOption drag_options[] = {
    {"force", "FILE", "force signal (CSV or OpenFOAM); repeat for sections"},
    {"column", "NAME", "CSV: the force column (default: the second column)"},
    {"part", "P", "OpenFOAM: total (default), pressure or viscous"},
    {"component", "C", "OpenFOAM: x (default), y or z"},
    {"speed", "V", "current speed [m/s] (3 knots = 1.5432 m/s)"},
    {"area", "A", "area of Cd [m^2]: once for every section, or once per --force (0: no Cd)"},
    {"total-area", "A", "area of the total's Cd [m^2] (default: the sum of the areas)"},
    {"density", "RHO", "water density [kg/m^3] (default 1025)"},
    {"skip", "S", "average the force over t >= S [s] only (default: the whole file)"},
    {"json", NULL, "write the results as JSON to standard output"},
    {"table", "FILE", "a heading table (CSV: heading,force[,area]): Cd per heading and section"},
};

/* Reads the areas: one for all files, or one per file. */
static int get_areas(const CliArgs* args, int files, double* area) {
    const char* values[CLI_MAX_FORCES];
    int n = cli_values(args, "area", values, CLI_MAX_FORCES);
    if (n == 0) {
        cli_error(args, "--area A is required");
        return CLI_EXIT_USAGE;
    }
    if (n != 1 && n != files) {
        cli_error(args, "%d --area for %d --force files: give one for all, or one per file", n,
                  files);
        return CLI_EXIT_USAGE;
    }
    for (int i = 0; i < files; ++i) {
        const char* s = values[n == 1 ? 0 : i];
        char* end = NULL;
        area[i] = strtod(s, &end);
        if (end == s || *end != '\0' || !isfinite(area[i]) || area[i] < 0.0) {
            cli_error(args, "--area: '%s' is not an area >= 0", s);
            return CLI_EXIT_USAGE;
        }
    }
    return CLI_EXIT_OK;
}

/* The heading table mode: per heading, each section's mean force and Cd and their total (the
 * CFD report's Tables 1 and 5-6 side by side). */
static int run_drag_table(const CliArgs* args, const fbForceSelect* sel, double speed, double rho,
                          double skip) {
    char msg[1024];
    fbDragTable* table = NULL;
    if (fb_drag_table_read(cli_value(args, "table"), &table, msg, sizeof msg) != FB_OK) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }
    const fbDragRow* rows = table->rows;
    int n = table->count;
    double default_area = NAN;
    if (cli_value(args, "area") && cli_number(args, "area", &default_area)) {
        fb_drag_table_destroy(table);
        return CLI_EXIT_USAGE;
    }
    int json = cli_flag(args, "json"), rc = CLI_EXIT_OK;
    if (json) {
        printf("{\n  \"speed\": ");
        cli_json_number(stdout, speed);
        printf(",\n  \"density\": ");
        cli_json_number(stdout, rho);
        printf(",\n  \"headings\": [");
    } else {
        printf("freeboard drag: Cd = |F| / (1/2 rho A V^2), V %.6g m/s, rho %.6g kg/m^3\n\n", speed,
               rho);
        printf("%-10s %-40s %14s %10s %8s\n", "heading", "section", "mean F [kN]", "A [m^2]", "Cd");
    }
    int first_heading = 1;
    for (int i = 0; i < n && rc == CLI_EXIT_OK;) {
        /* The rows of one heading (consecutive rows with the same heading). */
        int j = i;
        double total = 0.0, area_sum = 0.0;
        if (json) {
            printf("%s\n    {\"heading\": ", first_heading ? "" : ",");
            cli_json_number(stdout, rows[i].heading);
            printf(", \"sections\": [");
        }
        first_heading = 0;
        for (; j < n && rows[j].heading == rows[i].heading; ++j) {
            fbForceSignal* sig = NULL;
            double mean = 0.0;
            double area = isnan(rows[j].area) ? default_area : rows[j].area;
            if (fb_forces_read(rows[j].force, sel, &sig, msg, sizeof msg) != FB_OK) {
                cli_error(args, "%s", msg);
                rc = CLI_EXIT_ERROR;
                break;
            }
            if (fb_harmonic_mean(sig->t, sig->f, sig->count, skip, &mean) != FB_OK) {
                cli_error(args, "%s: no samples at t >= %g s", rows[j].force, skip);
                fb_forces_destroy(sig);
                rc = CLI_EXIT_ERROR;
                break;
            }
            fb_forces_destroy(sig);
            if (isnan(area)) {
                cli_error(args, "%s:%d: no area (give an area column or --area)",
                          cli_value(args, "table"), rows[j].line);
                rc = CLI_EXIT_USAGE;
                break;
            }
            double cd = fb_harmonic_drag_cd(mean, rho, area, speed);
            total += mean;
            area_sum += area;
            if (json) {
                printf("%s{\"force\": ", j > i ? ", " : "");
                cli_json_string(stdout, rows[j].force);
                printf(", \"mean_force\": ");
                cli_json_number(stdout, mean);
                printf(", \"area\": ");
                cli_json_number(stdout, area);
                printf(", \"cd\": ");
                cli_json_number(stdout, cd);
                printf("}");
            } else {
                printf("%-10g %-40s %14.4f %10.4g %8.3f\n", rows[j].heading, rows[j].force,
                       mean / 1e3, area, cd);
            }
        }
        if (rc != CLI_EXIT_OK) {
            break;
        }
        double total_cd = fb_harmonic_drag_cd(total, rho, area_sum, speed);
        if (json) {
            printf("], \"total\": {\"mean_force\": ");
            cli_json_number(stdout, total);
            printf(", \"area\": ");
            cli_json_number(stdout, area_sum);
            printf(", \"cd\": ");
            cli_json_number(stdout, total_cd);
            printf("}}");
        } else {
            printf("%-10g %-40s %14.4f %10.4g %8.3f\n\n", rows[i].heading, "total", total / 1e3,
                   area_sum, total_cd);
        }
        i = j;
    }
    if (json && rc == CLI_EXIT_OK) {
        printf("\n  ]\n}\n");
    }
    fb_drag_table_destroy(table);
    return rc;
}

static int run_drag(const CliArgs* args) {
    /* Options. */
    fbForceSelect sel;
    int rc = cli_force_select(args, &sel);
    if (rc) {
        return rc;
    }
    double speed = 0.0, rho = 1025.0, skip = -INFINITY, total_area = NAN;
    if (!cli_value(args, "speed")) {
        cli_error(args, "--speed V is required");
        return CLI_EXIT_USAGE;
    }
    if (cli_number(args, "speed", &speed) ||
        (cli_value(args, "density") && cli_number(args, "density", &rho)) ||
        (cli_value(args, "skip") && cli_number(args, "skip", &skip)) ||
        (cli_value(args, "total-area") && cli_number(args, "total-area", &total_area))) {
        return CLI_EXIT_USAGE;
    }
    if (!(speed > 0.0) || !(rho > 0.0)) {
        cli_error(args, "--speed and --density must be positive");
        return CLI_EXIT_USAGE;
    }
    if (cli_value(args, "table")) {
        return run_drag_table(args, &sel, speed, rho, skip);
    }
    const char* paths[CLI_MAX_FORCES];
    int files = cli_values(args, "force", paths, CLI_MAX_FORCES);
    if (files == 0) {
        cli_error(args, "--force FILE is required");
        return CLI_EXIT_USAGE;
    }
    if (files > CLI_MAX_FORCES) {
        cli_error(args, "more than %d --force files", CLI_MAX_FORCES);
        return CLI_EXIT_USAGE;
    }
    double area[CLI_MAX_FORCES];
    if ((rc = get_areas(args, files, area)) != CLI_EXIT_OK) {
        return rc;
    }

    /* Each section's mean force after the skip, and the total. */
    fbForceSignal* signals[CLI_MAX_FORCES];
    int count = 0;
    if ((rc = cli_read_forces(args, &sel, signals, &count, paths)) != CLI_EXIT_OK) {
        return rc;
    }
    double mean[CLI_MAX_FORCES], cd[CLI_MAX_FORCES];
    long used[CLI_MAX_FORCES];
    double total = 0.0, area_sum = 0.0;
    for (int i = 0; i < count; ++i) {
        const fbForceSignal* s = signals[i];
        if (fb_harmonic_mean(s->t, s->f, s->count, skip, &mean[i]) != FB_OK) {
            cli_error(args, "%s: no samples at t >= %g s (the file ends at %g s)", paths[i], skip,
                      s->t[s->count - 1]);
            rc = CLI_EXIT_ERROR;
            break;
        }
        used[i] = 0;
        for (long k = 0; k < s->count; ++k) {
            used[i] += s->t[k] >= skip;
        }
        cd[i] = fb_harmonic_drag_cd(mean[i], rho, area[i], speed);
        total += mean[i];
        area_sum += area[i];
    }
    if (rc != CLI_EXIT_OK) {
        goto done;
    }
    if (isnan(total_area)) {
        total_area = area_sum;
    }
    double total_cd = fb_harmonic_drag_cd(total, rho, total_area, speed);

    /* Output. */
    if (cli_flag(args, "json")) {
        printf("{\n  \"speed\": ");
        cli_json_number(stdout, speed);
        printf(",\n  \"density\": ");
        cli_json_number(stdout, rho);
        printf(",\n  \"skip\": ");
        cli_json_number(stdout, skip);
        printf(",\n  \"sections\": [\n");
        for (int i = 0; i < count; ++i) {
            printf("    {\"force\": ");
            cli_json_string(stdout, paths[i]);
            printf(", \"samples\": %ld, \"mean_force\": ", used[i]);
            cli_json_number(stdout, mean[i]);
            printf(", \"area\": ");
            cli_json_number(stdout, area[i]);
            printf(", \"cd\": ");
            cli_json_number(stdout, cd[i]);
            printf("}%s\n", i + 1 < count ? "," : "");
        }
        printf("  ],\n  \"total\": {\"mean_force\": ");
        cli_json_number(stdout, total);
        printf(", \"area\": ");
        cli_json_number(stdout, total_area);
        printf(", \"cd\": ");
        cli_json_number(stdout, total_cd);
        printf("}\n}\n");
    } else {
        printf("freeboard drag: Cd = |F| / (1/2 rho A V^2), V %.6g m/s, rho %.6g kg/m^3", speed,
               rho);
        if (isfinite(skip)) {
            printf(", mean over t >= %g s", skip);
        }
        printf("\n\n%-40s %9s %14s %10s %8s\n", "section", "samples", "mean F [kN]", "A [m^2]",
               "Cd");
        for (int i = 0; i < count; ++i) {
            char c[16] = "-";
            if (isfinite(cd[i])) {
                snprintf(c, sizeof c, "%.3f", cd[i]);
            }
            printf("%-40s %9ld %14.4f %10.4g %8s\n", paths[i], used[i], mean[i] / 1e3, area[i], c);
        }
        if (count > 1) {
            char c[16] = "-";
            if (isfinite(total_cd)) {
                snprintf(c, sizeof c, "%.3f", total_cd);
            }
            printf("%-40s %9s %14.4f %10.4g %8s\n", "total", "", total / 1e3, total_area, c);
        }
    }

done:
    for (int i = 0; i < count; ++i) {
        fb_forces_destroy(signals[i]);
    }
    return rc;
}

const CliCommand cli_cmd_drag = {
    "drag",
    "drag coefficients from the mean force of a steady-current CFD run",
    "freeboard drag --force FILE [--force FILE ...] [--column NAME | --part P --component C] "
    "--speed V --area A [--total-area A] [--density RHO] [--skip S] [--json]",
    "Cd = |F| / (1/2 rho A V^2) with F the mean force over the file (after --skip), per --force\n"
    "file (a hull section) and for their total, as the CFD report's Tables 5-6. --area once\n"
    "applies to every file; once per file gives each its own (0 for a part without frontal\n"
    "area, e.g. the bottom plate: no Cd). The total's area is their sum unless --total-area.\n"
    "--table HEADINGS.csv (columns heading, force and optionally area; relative paths from the\n"
    "table's directory): the same per heading, section by section with the total, as the\n"
    "report's table of headings 0, 15, 30, 90 deg.",
    drag_options,
    (int)(sizeof drag_options / sizeof drag_options[0]),
    run_drag,
};
