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
    {"added-mass", "CHOICE",
     "the pontoons' added mass: constant (hydro.added_mass), infinite (WAMIT's A_inf), fixed "
     "(WAMIT's A(w) at --added-mass-frequency), iterated (WAMIT's A(w) at each mode's own "
     "frequency); default iterated with hydro.wamit, else constant"},
    {"added-mass-frequency", "W",
     "with fixed: the frequency of A(w) [rad/s] (default hydro.frequency; given alone it "
     "implies fixed)"},
    {"tolerance", "TOL",
     "with iterated: relative period difference between the mode and the frequency of its "
     "A(w) (default 1e-6)"},
    {"max-iterations", "N", "with iterated: eigenvalue solves per mode (default 50)"},
};

/* A table without infinite-frequency rows takes the A_inf its radiation memory uses (Ogilvie's,
 * averaged over the frequencies, from K(t) at simulation.dt to hydro.memory_time: the one of
 * simulate's convolution and state-space model). */
static fbStatus ogilvie_a_inf(fbRadiation* rad, const fbCaseDef* def, char* msg, size_t size) {
    fbMemory* mem = NULL;
    fbStatus st = fb_memory_create(rad, def->sim.dt, def->body.memory_time, &mem, NULL, msg, size);
    if (st == FB_OK) {
        memcpy(rad->A_inf, mem->A_inf, sizeof rad->A_inf);
        rad->has_A_inf = 1;
        fb_memory_destroy(mem);
    }
    return st;
}

/* The added-mass choice and the iteration's settings from the command line; `wamit` says whether
 * the case has frequency-dependent data. Prints the error and returns non-zero when refused. */
static int modes_choice(const CliArgs* args, const fbCaseDef* def, int wamit,
                        fbBridgeModesDef* md) {
    *md = fb_bridge_modes_def_default();
    const char* choice = cli_value(args, "added-mass");
    int have_w = cli_value(args, "added-mass-frequency") != NULL;
    if (!choice) {
        md->added_mass = have_w ? FB_MODES_FIXED : (wamit ? FB_MODES_ITERATED : FB_MODES_CONSTANT);
    } else if (strcmp(choice, "constant") == 0) {
        md->added_mass = FB_MODES_CONSTANT;
    } else if (strcmp(choice, "infinite") == 0) {
        md->added_mass = FB_MODES_INFINITE;
    } else if (strcmp(choice, "fixed") == 0) {
        md->added_mass = FB_MODES_FIXED;
    } else if (strcmp(choice, "iterated") == 0) {
        md->added_mass = FB_MODES_ITERATED;
    } else {
        cli_error(args, "--added-mass must be constant, infinite, fixed or iterated (not '%s')",
                  choice);
        return CLI_EXIT_USAGE;
    }
    if (have_w && md->added_mass != FB_MODES_FIXED) {
        cli_error(args, "--added-mass-frequency goes with --added-mass fixed");
        return CLI_EXIT_USAGE;
    }
    if (md->added_mass == FB_MODES_FIXED) {
        md->frequency = def->body.frequency;
        if (have_w && cli_number(args, "added-mass-frequency", &md->frequency) != CLI_EXIT_OK) {
            return CLI_EXIT_USAGE;
        }
        if (!(md->frequency > 0.0)) {
            cli_error(args, "--added-mass fixed needs a frequency > 0 rad/s "
                            "(--added-mass-frequency W, or hydro.frequency in the case)");
            return CLI_EXIT_USAGE;
        }
    }
    if (cli_value(args, "tolerance") &&
        (cli_number(args, "tolerance", &md->tolerance) != CLI_EXIT_OK ||
         !(md->tolerance > 0.0 && md->tolerance <= 0.01))) {
        cli_error(args, "--tolerance must be in (0, 0.01]");
        return CLI_EXIT_USAGE;
    }
    double iterations = md->max_iterations;
    if (cli_value(args, "max-iterations") &&
        (cli_number(args, "max-iterations", &iterations) != CLI_EXIT_OK || iterations < 1.0 ||
         iterations > 1000.0 || iterations != floor(iterations))) {
        cli_error(args, "--max-iterations must be a whole number in [1, 1000]");
        return CLI_EXIT_USAGE;
    }
    md->max_iterations = (int)iterations;

    /* Which data each choice needs: the frequency-dependent ones WAMIT's A(w); constant the
     * case's hydro.added_mass, which WAMIT data replace (as in simulate). */
    if (md->added_mass != FB_MODES_CONSTANT && !wamit) {
        cli_error(args,
                  "--added-mass %s needs frequency-dependent added mass A(w), and the case has "
                  "none: give hydro.wamit (WAMIT .1 file), or use --added-mass constant (the "
                  "case's hydro.added_mass)",
                  fb_bridge_modes_added_mass_name(md->added_mass));
        return CLI_EXIT_ERROR;
    }
    if (md->added_mass == FB_MODES_CONSTANT && wamit) {
        cli_error(args, "--added-mass constant: the case's hydro.wamit replaces hydro.added_mass "
                        "(as in simulate); use infinite, fixed or iterated");
        return CLI_EXIT_ERROR;
    }
    return CLI_EXIT_OK;
}

/* The added mass on the terminal's header line. */
static void print_added_mass(const fbBridgeModesDef* md, const char* wamit, int a_inf) {
    switch (md->added_mass) {
        case FB_MODES_CONSTANT:
            printf("the case's constant hydro.added_mass");
            break;
        case FB_MODES_INFINITE:
            printf("infinite-frequency A_inf of hydro.wamit '%s'%s", wamit,
                   a_inf ? "" : " (Ogilvie's, as the radiation memory's)");
            break;
        case FB_MODES_FIXED:
            printf("A(w) of hydro.wamit '%s' at w = %.6g rad/s (T = %.6g s)", wamit, md->frequency,
                   2.0 * 3.14159265358979323846 / md->frequency);
            break;
        case FB_MODES_ITERATED:
            printf("A(w) of hydro.wamit '%s' iterated to each mode's own frequency (to %.3g in "
                   "period, at most %d solves a mode; start: %s)",
                   wamit, md->tolerance, md->max_iterations,
                   a_inf ? "A_inf" : "A at the table's highest frequency");
            break;
    }
}

/* A period from a frequency [rad/s] for modes.csv: nan for none (constant), 0 for infinite. */
static double period_of(double omega) {
    if (isnan(omega)) {
        return NAN;
    }
    return isinf(omega) ? 0.0 : 2.0 * 3.14159265358979323846 / omega;
}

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
    int wamit = def.body.wamit_prefix[0] != '\0';
    fbBridgeModesDef md;
    rc = modes_choice(args, &def, wamit, &md);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    fb_case_resolve_bridge(&def);
    /* nu: table's period from the sea state; its heading per pontoon (bridge_sim). */
    int heading_auto = isnan(def.model.nu_heading);
    fb_case_resolve_nu(&def);
    if (heading_auto) {
        def.bridge.nu_sea_direction = def.model.nu_heading + def.sim.heading;
        def.model.nu_heading = NAN;
    }

    /* WAMIT data (as simulate reads them): their mass, hydrostatics and A(w). The pontoon models
     * are built with constant coefficients at some frequency (no radiation memory: the modes are
     * undamped); fb_bridge_modes takes that added mass out again and puts in the choice's. */
    fbWamitData wd;
    memset(&wd, 0, sizeof wd);
    char wamit_path[2048] = "";
    int wamit_a_inf = 0; /* the table's own A_inf rows */
    if (wamit) {
        if (fb_case_wamit_check(&def, msg, sizeof msg) != FB_OK ||
            fb_case_file_path(case_path, def.body.wamit_prefix, wamit_path, sizeof wamit_path, msg,
                              sizeof msg) != FB_OK ||
            fb_wamit_load(wamit_path, def.water.density, def.water.gravity, 1.0, NULL, &wd, msg,
                          sizeof msg) != FB_OK) {
            cli_error(args, "hydro.wamit: %s", msg);
            return CLI_EXIT_ERROR;
        }
        wamit_a_inf = wd.radiation.has_A_inf;
        def.body.wamit = &wd;
        def.body.radiation_memory = 0;
        if (!(def.body.frequency > 0.0)) {
            def.body.frequency = md.added_mass == FB_MODES_FIXED ? md.frequency : 1.0;
        }
        if (md.added_mass == FB_MODES_INFINITE && !wd.radiation.has_A_inf &&
            ogilvie_a_inf(&wd.radiation, &def, msg, sizeof msg) != FB_OK) {
            cli_error(args, "--added-mass infinite: %s.1 has no infinite-frequency rows: %s",
                      wamit_path, msg);
            fb_wamit_free(&wd);
            return CLI_EXIT_ERROR;
        }
    }

    /* The bridge with its pontoons: their mass, added mass and hydrostatics at the body nodes
     * (no waves are needed for the modes). */
    fbBridgeSim* model = NULL;
    fbBridgeMode* modes = NULL;
    double* shapes = NULL;
    if (fb_bridge_sim_create(&def.bridge, &def.pontoon, &def.deck, &def.model, &def.water,
                             &def.body, &def.sim, NULL, &model, msg, sizeof msg) != FB_OK) {
        cli_error(args, "%s", msg);
        rc = CLI_EXIT_ERROR;
        goto done;
    }
    const fbBridge* bridge = fb_bridge_sim_bridge(model);
    int n = fb_bridge_sim_stiffness(model)->n;
    if (count > n) {
        fprintf(stderr,
                "freeboard modes: warning: --count %d is more than the model's %d degrees of "
                "freedom: %d modes computed\n",
                count, n, n);
        count = n;
    }
    modes = calloc((size_t)count, sizeof *modes);
    shapes = calloc((size_t)n * (size_t)count, sizeof *shapes);
    if (!modes || !shapes) {
        cli_error(args, "out of memory");
        rc = CLI_EXIT_ERROR;
        goto done;
    }
    if (fb_bridge_modes(model, wamit ? &wd.radiation : NULL, &md, count, modes, shapes, msg,
                        sizeof msg) != FB_OK) {
        cli_error(args, "%s", msg);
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
    fprintf(mf.stream, "mode,period,frequency,direction,vertical,horizontal,torsion,added_mass,"
                       "added_mass_period,iterations,converged,period_change,start_period,"
                       "mac_start,outside_table,residual\n");
    for (int r = 0; r < count; ++r) {
        const fbBridgeMode* m = modes + r;
        fprintf(mf.stream,
                "%d,%.15g,%.15g,%s,%.6f,%.6f,%.6f,%s,%.15g,%d,%d,%.3e,%.15g,%.6f,%d,%.3e\n", r + 1,
                m->mode.period, m->mode.omega / (2.0 * 3.14159265358979323846),
                fb_beam_direction_name(m->mode.direction), m->mode.share[0], m->mode.share[1],
                m->mode.share[2], fb_bridge_modes_added_mass_name(md.added_mass),
                period_of(m->omega_added), m->iterations, m->converged, m->change,
                period_of(m->omega_start), m->mac_start, m->outside_table, m->residual);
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
    printf("freeboard modes: case '%s', %d pontoons, %d dofs; added mass: ", def.name,
           bridge->pontoon_count, n);
    print_added_mass(&md, def.body.wamit_prefix, wamit && wamit_a_inf);
    printf("\n");
    if (md.added_mass != FB_MODES_CONSTANT && def.body.viscous == FB_VISCOUS_CFD) {
        printf("  note: hydro.viscous cfd's long-axis added mass is not used here: WAMIT's A(w) "
               "holds in every direction\n");
    }
    printf("\n");
    int iterated = md.added_mass == FB_MODES_ITERATED;
    printf("  %4s %12s %12s  %-10s %8s %8s %8s", "mode", "period [s]", "freq [Hz]", "direction",
           "vert", "horiz", "torsion");
    if (iterated) {
        printf(" %10s %5s %9s %10s %6s %9s", "A at T [s]", "iter", "converged", "start T", "MAC",
               "residual");
    }
    printf("\n");
    int unconverged = 0, swapped = 0, outside = 0;
    for (int r = 0; r < count; ++r) {
        const fbBridgeMode* m = modes + r;
        printf("  %4d %12.4f %12.5f  %-10s %8.3f %8.3f %8.3f", r + 1, m->mode.period,
               m->mode.omega / (2.0 * 3.14159265358979323846),
               fb_beam_direction_name(m->mode.direction), m->mode.share[0], m->mode.share[1],
               m->mode.share[2]);
        if (iterated) {
            printf(" %10.4f %5d %9s %10.4f %6.3f %9.1e", period_of(m->omega_added), m->iterations,
                   m->converged ? "yes" : "NO", period_of(m->omega_start), m->mac_start,
                   m->residual);
        }
        printf("\n");
        unconverged += !m->converged;
        swapped += m->mac_start < 0.9;
        outside += m->outside_table;
    }
    if (iterated) {
        printf("\n  %d of %d modes converged", count - unconverged, count);
        if (unconverged) {
            printf(" (the others: converged 0 in modes.csv; raise --max-iterations)");
        }
        printf("; %d changed shape from the start solution (MAC < 0.9: modes swapped order)\n",
               swapped);
    }
    if (outside) {
        printf("  %d modes lie outside the WAMIT frequencies (A held at the nearest end; "
               "outside_table 1 in modes.csv)\n",
               outside);
    }
    printf("\n  wrote %s/{modes.csv,shapes.csv} (shapes at the girder nodes, mass-normalised)\n",
           dir);

done:
    free(modes);
    free(shapes);
    fb_bridge_sim_destroy(model);
    if (wamit) {
        fb_wamit_free(&wd);
    }
    return rc;
}

const CliCommand cli_cmd_modes = {
    "modes",
    "natural periods and mode shapes of a floating bridge with its pontoons",
    "freeboard modes CASE.yml [--out DIR] [--count N] [--added-mass CHOICE]",
    "The case needs a bridge (bridge.pontoons > 0). The pontoons enter with their rigid-body\n"
    "mass, their added mass, their hydrostatic stiffness and their springs (springs.stiffness at\n"
    "every pontoon, bridge.moorings at theirs), at their body nodes.\n"
    "The added mass (--added-mass): constant = the case's hydro.added_mass (the default without\n"
    "hydro.wamit); with hydro.wamit (its mass, .hst hydrostatics and .1 added mass) infinite =\n"
    "A_inf, fixed = A(w) at one frequency, iterated = A(w) at each mode's own frequency (the\n"
    "default with hydro.wamit): mode i is the fixed point w_i^2 = lambda_i(w_i), found from the\n"
    "A_inf solution by a secant iteration to --tolerance in period. The frequency-dependent\n"
    "choices without hydro.wamit, and constant with it, are refused. Writes modes.csv\n"
    "(mode,period,frequency,direction,vertical,horizontal,torsion: the direction with the\n"
    "largest share of the modal kinetic energy, and the shares; then added_mass,\n"
    "added_mass_period (the period A was taken at: nan constant, 0 infinite), iterations,\n"
    "converged, period_change, start_period, mac_start (against the start solution's shape of\n"
    "the same index), outside_table, residual (the shape's |K phi - lambda M phi| / |K phi|\n"
    "reached by inverse iteration, iterated only: below 1e-8 or what the eigenvalue solve can\n"
    "deliver for a slow mode of a stiff model, 0 otherwise) and shapes.csv "
    "(mode,node,x,y,z,ux,uy,uz,rx,ry,rz at the\n"
    "girder nodes, mass-normalised).",
    modes_options,
    (int)(sizeof modes_options / sizeof modes_options[0]),
    run_modes,
};
