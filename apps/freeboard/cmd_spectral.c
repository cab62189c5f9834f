/* freeboard spectral: the linear frequency-domain response of a case's baseline (one pontoon or a
 * bridge), Rice's rate of freeboard exceedance per deck cell and pontoon, and with --scatter the
 * long-term rates over a scatter diagram (spectral.h; docs/theory.md, "The frequency domain"). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <netcdf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <freeboard/spectral.h>

#include "cli.h"
#include "ncout.h"
#include "plot.h"
#include "sweepdata.h"

static const CliOption options[] = {
    {"out", "DIR", "output directory (default results/<case name>/)"},
    {"frequencies", "N", "frequencies of the grid over the sea's cut-off band (default 200)"},
    {"scatter", "SCATTER.csv",
     "long-term rates over a scatter diagram (columns hs,tp,direction and probability or count)"},
    {"case", "FILE", "case file (instead of the first argument)"},
};

/* ---- Exceedance per cell and pontoon -------------------------------------------------------- */

/* Rice's statistics of one cell's relative elevation over the case's duration. */
typedef struct CellRate {
    double sigma, tz, rate; /* [m], [s], upcrossings of s0 per hour */
    double p_any, expected; /* over the duration */
} CellRate;

static CellRate cell_rate(const fbSpectralResult* r, int ch, double duration) {
    const fbSpectralChannel* c = &r->channels[ch];
    CellRate x;
    double nu = fb_rice_rate(c->m[0], c->m[2], c->mean, r->s0); /* [1/s] */
    x.sigma = sqrt(c->m[0]);
    x.tz = fb_spectral_tz(c->m[0], c->m[2]);
    x.rate = 3600.0 * nu;
    x.expected = nu * duration;
    x.p_any = -expm1(-x.expected); /* Poisson: 1 - e^{-nu T} */
    return x;
}

/* A pontoon's bounds on the rate of its union of cells: the largest cell's and the sum [1/h]. */
static void pontoon_rates(const fbSpectralResult* r, int p, double duration, double* max,
                          double* sum) {
    *max = 0.0;
    *sum = 0.0;
    for (int i = 0; i < r->cell_count[p]; ++i) {
        CellRate x = cell_rate(r, r->cell_channel[p] + i, duration);
        *max = fmax(*max, x.rate);
        *sum += x.rate;
    }
}

static void write_exceedance(FILE* f, const fbSpectralResult* r, double duration) {
    fprintf(f, "pontoon,cell,sigma_rel,T_z,rate_per_hour,p_any,expected_events\n");
    for (int p = 0; p < r->pontoon_count; ++p) {
        for (int i = 0; i < r->cell_count[p]; ++i) {
            CellRate x = cell_rate(r, r->cell_channel[p] + i, duration);
            fprintf(f, "%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g\n", p + 1, i + 1, x.sigma, x.tz, x.rate,
                    x.p_any, x.expected);
        }
    }
}

static void write_exceedance_pontoons(FILE* f, const fbSpectralResult* r, double duration) {
    fprintf(f, "pontoon,rate_max_cell,rate_sum\n");
    for (int p = 0; p < r->pontoon_count; ++p) {
        double max, sum;
        pontoon_rates(r, p, duration, &max, &sum);
        fprintf(f, "%d,%.10g,%.10g\n", p + 1, max, sum);
    }
}

/* ---- spectral.nc ---------------------------------------------------------------------------- */

/* The per-channel numbers of spectral.nc: moments, standard deviation, T_z, mean, expected
 * maximum over the duration. */
enum { Q_M0, Q_M2, Q_M4, Q_STD, Q_TZ, Q_MEAN, Q_MAX, Q_COUNT };

static double channel_quantity(const fbSpectralChannel* c, int q, double duration) {
    switch (q) {
        case Q_M0:
            return c->m[0];
        case Q_M2:
            return c->m[2];
        case Q_M4:
            return c->m[4];
        case Q_STD:
            return sqrt(c->m[0]);
        case Q_TZ:
            return fb_spectral_tz(c->m[0], c->m[2]);
        case Q_MEAN:
            return c->mean;
        default:
            return fb_spectral_expected_max(c->m[0], c->m[2], c->mean, duration);
    }
}

/* Writes spectral.nc under a temporary name in `tmp` (the caller renames it). */
static int write_nc(const char* path, const char* tmp, const fbSpectralResult* r,
                    const fbCaseDef* def, char* msg, size_t msg_size) {
    static const char* const qname[Q_COUNT] = {"m0",  "m2",   "m4",          "std",
                                               "T_z", "mean", "expected_max"};
    static const char* const qlong[Q_COUNT] = {
        "zeroth spectral moment (variance)",
        "second spectral moment",
        "fourth spectral moment",
        "standard deviation",
        "zero-upcrossing period",
        "mean (static response)",
        "expected maximum over the duration (Rayleigh/Davenport peak factor)"};
    int nc = -1, dim_f, dim_c, dims[2], v_w, v_dw, v_name, v_S, v_q[Q_COUNT];
    const size_t F = (size_t)r->frequency_count, C = (size_t)r->channel_count;
    double* buf = malloc((C > F ? C : F) * sizeof *buf);
    const char** names = malloc(C * sizeof *names);
    if (!buf || !names) {
        free(buf);
        free(names);
        snprintf(msg, msg_size, "%s: out of memory", path);
        return -1;
    }
    NC(nc_create(tmp, NC_NETCDF4 | NC_CLOBBER, &nc));
    NC(nc_def_dim(nc, "frequency", F, &dim_f));
    NC(nc_def_dim(nc, "channel", C, &dim_c));
    NC(nc_out_text(nc, NC_GLOBAL, "Conventions", "CF-1.8"));
    NC(nc_out_text(nc, NC_GLOBAL, "title", "freeboard spectral: linear response of the baseline"));
    NC(nc_out_text(nc, NC_GLOBAL, "case_name", def->name));
    NC(nc_put_att_double(nc, NC_GLOBAL, "duration", NC_DOUBLE, 1, &def->sim.duration));
    NC(nc_put_att_double(nc, NC_GLOBAL, "freeboard", NC_DOUBLE, 1, &r->s0));
    NC(nc_put_att_int(nc, NC_GLOBAL, "linearisation_iterations", NC_INT, 1, &r->iterations));
    NC(nc_def_var(nc, "frequency", NC_DOUBLE, 1, &dim_f, &v_w));
    NC(nc_out_text(nc, v_w, "units", "rad s-1"));
    NC(nc_out_text(nc, v_w, "long_name", "angular frequency"));
    NC(nc_def_var(nc, "frequency_width", NC_DOUBLE, 1, &dim_f, &v_dw));
    NC(nc_out_text(nc, v_dw, "units", "rad s-1"));
    NC(nc_def_var(nc, "channel", NC_STRING, 1, &dim_c, &v_name));
    NC(nc_out_text(nc, v_name, "long_name",
                   "channel name as in timeseries.csv (rel_CCC: the "
                   "relative elevation of deck cell CCC, eq. 3)"));
    dims[0] = dim_c;
    dims[1] = dim_f;
    NC(nc_def_var(nc, "S", NC_DOUBLE, 2, dims, &v_S));
    NC(nc_out_text(nc, v_S, "long_name", "one-sided response spectral density"));
    NC(nc_out_text(nc, v_S, "units", "(channel unit)2 s rad-1"));
    for (int q = 0; q < Q_COUNT; ++q) {
        NC(nc_def_var(nc, qname[q], NC_DOUBLE, 1, &dim_c, &v_q[q]));
        NC(nc_out_text(nc, v_q[q], "long_name", qlong[q]));
    }
    NC(nc_enddef(nc));
    NC(nc_put_var_double(nc, v_w, r->w));
    NC(nc_put_var_double(nc, v_dw, r->dw));
    for (size_t c = 0; c < C; ++c) {
        names[c] = r->channels[c].name;
    }
    NC(nc_put_var_string(nc, v_name, names));
    NC(nc_put_var_double(nc, v_S, r->S));
    for (int q = 0; q < Q_COUNT; ++q) {
        for (size_t c = 0; c < C; ++c) {
            buf[c] = channel_quantity(&r->channels[c], q, def->sim.duration);
        }
        NC(nc_put_var_double(nc, v_q[q], buf));
    }
    NC(nc_close(nc));
    free(buf);
    free(names);
    return 0;
fail:
    if (nc >= 0) {
        nc_close(nc);
    }
    remove(tmp);
    free(buf);
    free(names);
    return -1;
}

/* ---- The table ------------------------------------------------------------------------------ */

static void print_table(const fbSpectralResult* r, const fbCaseDef* def, int frequencies,
                        double seconds) {
    const double T = def->sim.duration;
    printf("\nfreeboard spectral: '%s', %d frequencies x the sea's directions, drag linearised "
           "in %d iteration%s (%.2f s)\n\n",
           def->name, frequencies, r->iterations, r->iterations == 1 ? "" : "s", seconds);
    if (r->pontoon_count == 1 && !r->pontoon_s) {
        printf("  %-10s %12s %10s %12s %14s\n", "channel", "std", "T_z [s]", "mean",
               "expected max");
        for (int c = 0; c < r->cell_channel[0]; ++c) {
            const fbSpectralChannel* ch = &r->channels[c];
            printf("  %-10s %12.4g %10.3f %12.4g %14.4g\n", ch->name, sqrt(ch->m[0]),
                   fb_spectral_tz(ch->m[0], ch->m[2]), ch->mean,
                   fb_spectral_expected_max(ch->m[0], ch->m[2], ch->mean, T));
        }
        printf("\n");
    }
    printf("  freeboard s0 = %.3f m over %.0f s: upcrossings of s0 by the relative elevation "
           "(Rice)\n",
           r->s0, T);
    printf("  %7s %10s %10s %14s %14s %10s\n", "pontoon", "eta3 std", "rel std", "rate max cell",
           "rate sum [/h]", "p_any max");
    for (int p = 0; p < r->pontoon_count; ++p) {
        double max, sum, sig = 0.0, pmax = 0.0;
        pontoon_rates(r, p, T, &max, &sum);
        for (int i = 0; i < r->cell_count[p]; ++i) {
            CellRate x = cell_rate(r, r->cell_channel[p] + i, T);
            sig = fmax(sig, x.sigma);
            pmax = fmax(pmax, x.p_any);
        }
        char name[32];
        if (r->pontoon_s) {
            snprintf(name, sizeof name, "p%02d_eta3", p + 1);
        } else {
            snprintf(name, sizeof name, "eta3");
        }
        int e3 = fb_spectral_channel(r, name);
        printf("  %7d %10.4f %10.4f %14.4g %14.4g %10.4g\n", p + 1,
               e3 >= 0 ? sqrt(r->channels[e3].m[0]) : NAN, sig, max, sum, pmax);
    }
}

/* ---- Files ---------------------------------------------------------------------------------- */

/* The command's output files, each under a temporary name until all are written. */
typedef struct Outputs {
    fbAtomicFile csv[2]; /* exceedance.csv, exceedance_pontoons.csv */
    char nc_path[1200], nc_tmp[1300];
} Outputs;

static void outputs_abort(Outputs* o) {
    for (int i = 0; i < 2; ++i) {
        if (o->csv[i].stream) {
            fb_atomic_abort(&o->csv[i]);
        }
    }
    if (o->nc_tmp[0]) {
        remove(o->nc_tmp);
    }
}

static int outputs_write(const CliArgs* args, Outputs* o, const char* dir,
                         const fbSpectralResult* r, const fbCaseDef* def) {
    static const char* const names[2] = {"exceedance.csv", "exceedance_pontoons.csv"};
    char msg[2048], path[1200];
    for (int i = 0; i < 2; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (fb_atomic_open(&o->csv[i], path, msg, sizeof msg) != FB_OK) {
            cli_error(args, "%s", msg);
            return -1;
        }
    }
    write_exceedance(o->csv[0].stream, r, def->sim.duration);
    write_exceedance_pontoons(o->csv[1].stream, r, def->sim.duration);
    snprintf(o->nc_path, sizeof o->nc_path, "%s/spectral.nc", dir);
    snprintf(o->nc_tmp, sizeof o->nc_tmp, "%s.tmp.%ld", o->nc_path, (long)getpid());
    if (write_nc(o->nc_path, o->nc_tmp, r, def, msg, sizeof msg) != 0) {
        o->nc_tmp[0] = '\0';
        cli_error(args, "%s", msg);
        return -1;
    }
    return 0;
}

static int outputs_commit(const CliArgs* args, Outputs* o) {
    char msg[1024];
    for (int i = 0; i < 2; ++i) {
        if (fb_atomic_commit(&o->csv[i], msg, sizeof msg) != FB_OK) {
            cli_error(args, "%s", msg);
            return -1;
        }
    }
    if (rename(o->nc_tmp, o->nc_path) != 0) {
        cli_error(args, "%s: cannot rename the temporary file into place", o->nc_path);
        return -1;
    }
    o->nc_tmp[0] = '\0';
    return 0;
}

/* ---- The command ---------------------------------------------------------------------------- */

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* --frequencies: a whole number from 2 to 100000. */
static int frequencies_option(const CliArgs* args, int* n) {
    *n = 200;
    const char* v = cli_value(args, "frequencies");
    if (!v) {
        return 0;
    }
    char* end = NULL;
    long x = strtol(v, &end, 10);
    if (end == v || *end != '\0' || x < 2 || x > 100000) {
        cli_error(args, "--frequencies: must be a whole number from 2 to 100000, got '%s'", v);
        return -1;
    }
    *n = (int)x;
    return 0;
}

static int run(const CliArgs* args) {
#ifdef __GLIBC__
    /* The refined grid's rounds and a scatter diagram's sea states allocate and free blocks of
     * the same sizes over and over: keep the memory freed for the next (every block from the
     * heap, the heap not trimmed) instead of returning it to the system and faulting it in
     * again, which cost a tenth of the default bridge (bench/bench_spectral.sh), as
     * `freeboard sweep` does. */
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
    fbCaseDef def;
    const char* case_path = NULL;
    if (cli_load_case(args, &def, &case_path) != 0) {
        return CLI_EXIT_ERROR;
    }
    int frequencies;
    if (frequencies_option(args, &frequencies) != 0) {
        return CLI_EXIT_USAGE;
    }
    char dir[1024];
    const char* out = cli_value(args, "out");
    snprintf(dir, sizeof dir, "%s", out ? out : "");
    if (!out) {
        snprintf(dir, sizeof dir, "results/%s", def.name);
    }
    const char* scatter = cli_value(args, "scatter");
    if (scatter) {
        if (sd_make_dirs(dir) != 0) {
            cli_error(args, "%s: cannot create the output directory", dir);
            return CLI_EXIT_ERROR;
        }
        return cli_spectral_scatter(args, &def, case_path, scatter, frequencies, dir);
    }

    /* The response, then the files (none when anything fails), then the table. */
    char msg[1024];
    fbSpectralResult* r = NULL;
    fbCaseDef* resolved = malloc(sizeof *resolved);
    if (!resolved) {
        cli_error(args, "out of memory");
        return CLI_EXIT_ERROR;
    }
    double t0 = now();
    if (fb_spectral_case(&def, case_path, frequencies, NULL, &r, resolved, msg, sizeof msg) !=
        FB_OK) {
        cli_error(args, "%s", msg);
        free(resolved);
        return CLI_EXIT_ERROR;
    }
    double seconds = now() - t0;
    int rc = CLI_EXIT_ERROR;
    Outputs o;
    memset(&o, 0, sizeof o);
    if (sd_make_dirs(dir) != 0) {
        cli_error(args, "%s: cannot create the output directory", dir);
    } else if (outputs_write(args, &o, dir, r, resolved) == 0 && outputs_commit(args, &o) == 0) {
        print_table(r, resolved, frequencies, seconds);
        printf("\n  wrote %s/{spectral.nc,exceedance.csv,exceedance_pontoons.csv}\n", dir);
        rc = CLI_EXIT_OK;
    }
    outputs_abort(&o);
    fb_spectral_result_destroy(r);
    free(resolved);
    return rc;
}

const CliCommand cli_cmd_spectral = {
    "spectral",
    "linear frequency-domain response, Rice's exceedance rates, long-term rates",
    "freeboard spectral [CASE.yml] [--out DIR] [--frequencies N] [--scatter SCATTER.csv]",
    "The baseline (no deck loads) of the case's model, linear, in the frequency domain: every\n"
    "pontoon's mass, added mass, damping, hydrostatics, springs and excitation (WAMIT or built\n"
    "in), the bridge's beam model, the sea's spectrum and directions, the drag linearised\n"
    "stochastically. Writes into DIR (default results/<case name>/), each file atomically:\n"
    "spectral.nc (response spectra and moments of every linear channel), exceedance.csv (per deck\n"
    "cell: Rice's upcrossing rate of the freeboard by the relative elevation of eq. 3) and\n"
    "exceedance_pontoons.csv (per pontoon: the largest cell's rate and the sum). With --scatter:\n"
    "longterm.csv (annual rates and return periods per pontoon, the top 10 sea states),\n"
    "top_sea_states.csv (for a sweep's sea_states: {file: ...}) and longterm.svg/png.",
    options,
    (int)(sizeof options / sizeof options[0]),
    run};
