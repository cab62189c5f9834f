/* freeboard modes: natural periods and mode shapes of a floating bridge with its pontoons. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

static const CliOption modes_options[] = {
    {"case", "FILE", "the case file (alias of the first argument)"},
    {"out", "DIR", "output directory for modes.csv and shapes.csv (default results/<case>/)"},
    {"count", "N", "number of modes, lowest first (default 20)"},
};

static int run_modes(const CliArgs* args) {
    char msg[1024];
    fbCaseDef def;
    const char* case_path;
    int rc = cli_load_case(args, &def, &case_path);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    double count_value = 20.0;
    if (cli_value(args, "count") &&
        (cli_number(args, "count", &count_value) != CLI_EXIT_OK || count_value < 1.0 ||
         count_value != floor(count_value) || count_value > 10000.0)) {
        cli_error(args, "--count must be a whole number >= 1");
        return CLI_EXIT_USAGE;
    }
    int count = (int)count_value;
    if (def.bridge.bridge.pontoon_count <= 0) {
        cli_error(args, "the case has no bridge (give bridge.pontoons > 0; "
                        "examples/bjornafjorden-bridge.yml is the default bridge)");
        return CLI_EXIT_ERROR;
    }
    fb_case_resolve_bridge(&def);
    /* nu: table's period from the sea state; its heading per pontoon (bridge_sim). */
    int heading_auto = isnan(def.model.nu_heading);
    fb_case_resolve_nu(&def);
    if (heading_auto) {
        def.bridge.nu_sea_direction = def.model.nu_heading + def.sim.heading;
        def.model.nu_heading = NAN;
    }

    /* The bridge with its pontoons: their mass, constant added mass and hydrostatics at the
     * body nodes (no waves are needed for the modes). */
    fbBridgeSim* model = NULL;
    if (fb_bridge_sim_create(&def.bridge, &def.pontoon, &def.deck, &def.model, &def.water,
                             &def.body, &def.sim, NULL, &model, msg, sizeof msg) != FB_OK) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }
    const fbBridge* bridge = fb_bridge_sim_bridge(model);
    const fbBeamBand* K = fb_bridge_sim_stiffness(model);
    const fbBeamBand* M = fb_bridge_sim_mass(model);
    int n = K->n;
    if (count > n) {
        count = n;
    }
    fbBeamMode* modes = calloc((size_t)count, sizeof *modes);
    double* shapes = calloc((size_t)n * (size_t)count, sizeof *shapes);
    if (!modes || !shapes) {
        cli_error(args, "out of memory");
        rc = CLI_EXIT_ERROR;
        goto done;
    }
    fbStatus st = fb_beam_modes(bridge->beam, K, M, count, modes, shapes);
    if (st != FB_OK) {
        cli_error(args, "the eigen-analysis failed: %s", fb_status_str(st));
        rc = CLI_EXIT_ERROR;
        goto done;
    }

    /* The files, each written atomically. */
    char dir[1024], path[1200];
    const char* out = cli_value(args, "out");
    snprintf(dir, sizeof dir, "%s", out ? out : "");
    if (!out) {
        snprintf(dir, sizeof dir, "results/%s", def.name);
    }
    char* mk = strdup(dir);
    for (char* c = mk + 1; mk && *c; ++c) {
        if (*c == '/') {
            *c = '\0';
            mkdir(mk, 0777);
            *c = '/';
        }
    }
    if (mk) {
        mkdir(mk, 0777);
    }
    free(mk);
    fbAtomicFile mf, sf;
    snprintf(path, sizeof path, "%s/modes.csv", dir);
    if (fb_atomic_open(&mf, path, msg, sizeof msg) != FB_OK) {
        cli_error(args, "%s", msg);
        rc = CLI_EXIT_ERROR;
        goto done;
    }
    fprintf(mf.stream, "mode,period,frequency,direction,vertical,horizontal,torsion\n");
    for (int r = 0; r < count; ++r) {
        fprintf(mf.stream, "%d,%.15g,%.15g,%s,%.6f,%.6f,%.6f\n", r + 1, modes[r].period,
                modes[r].omega / (2.0 * 3.14159265358979323846),
                fb_beam_direction_str(modes[r].direction), modes[r].share[0], modes[r].share[1],
                modes[r].share[2]);
    }
    snprintf(path, sizeof path, "%s/shapes.csv", dir);
    if (fb_atomic_open(&sf, path, msg, sizeof msg) != FB_OK) {
        fb_atomic_abort(&mf);
        cli_error(args, "%s", msg);
        rc = CLI_EXIT_ERROR;
        goto done;
    }
    fprintf(sf.stream, "mode,node,x,y,z,ux,uy,uz,rx,ry,rz\n");
    for (int r = 0; r < count; ++r) {
        for (int node = 0; node < bridge->girder_node_count; ++node) {
            double x[3], u[6];
            fb_beam_node_position(bridge->beam, node, x);
            fb_beam_node_motion(bridge->beam, shapes + (size_t)n * (size_t)r, node, u);
            fprintf(sf.stream, "%d,%d,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g\n", r + 1,
                    node, x[0], x[1], x[2], u[0], u[1], u[2], u[3], u[4], u[5]);
        }
    }
    if (fb_atomic_commit(&mf, msg, sizeof msg) != FB_OK ||
        fb_atomic_commit(&sf, msg, sizeof msg) != FB_OK) {
        cli_error(args, "%s", msg);
        rc = CLI_EXIT_ERROR;
        goto done;
    }

    /* A table on stdout. */
    printf("freeboard modes: case '%s', %d pontoons, %d dofs; added mass: the case's constant "
           "hydro.added_mass\n\n",
           def.name, bridge->pontoon_count, n);
    printf("  %4s %12s %12s  %-10s %8s %8s %8s\n", "mode", "period [s]", "freq [Hz]", "direction",
           "vert", "horiz", "torsion");
    for (int r = 0; r < count; ++r) {
        printf("  %4d %12.4f %12.5f  %-10s %8.3f %8.3f %8.3f\n", r + 1, modes[r].period,
               modes[r].omega / (2.0 * 3.14159265358979323846),
               fb_beam_direction_str(modes[r].direction), modes[r].share[0], modes[r].share[1],
               modes[r].share[2]);
    }
    printf("\n  wrote %s/{modes.csv,shapes.csv} (shapes at the girder nodes, mass-normalised)\n",
           dir);

done:
    free(modes);
    free(shapes);
    fb_bridge_sim_destroy(model);
    return rc;
}

const CliCommand cli_cmd_modes = {
    "modes",
    "natural periods and mode shapes of a floating bridge with its pontoons",
    "freeboard modes CASE.yml [--out DIR] [--count N]",
    "The case needs a bridge (bridge.pontoons > 0). The pontoons enter with their rigid-body\n"
    "mass, their constant added mass (hydro.added_mass: neither A_inf nor A(w) iterated to each\n"
    "mode's frequency) and their hydrostatic stiffness and springs (springs.stiffness at every\n"
    "pontoon, bridge.moorings at theirs), at their body nodes. Writes modes.csv\n"
    "(mode,period,frequency,direction,vertical,horizontal,torsion: the direction with the\n"
    "largest share of the modal kinetic energy, and the shares) and shapes.csv\n"
    "(mode,node,x,y,z,ux,uy,uz,rx,ry,rz at the girder nodes, mass-normalised).",
    modes_options,
    (int)(sizeof modes_options / sizeof modes_options[0]),
    run_modes,
};
