/* freeboard hydro: the radiation memory of a case's WAMIT data and its state-space fits, written
 * out so that a user can see the fit before trusting it. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "plot.h"
#include "runout.h"

static const CliOption hydro_options[] = {
    {"case", "FILE", "the case file (alias of the first argument)"},
    {"out", "DIR", "output directory (default results/<case>/hydro)"},
};

/* Log-spaced frequencies of transfer_fit.csv. */
#define FINE_COUNT 400

static const char* const kind_names[] = {[FB_SS_FITTED] = "state-space",
                                         [FB_SS_CONVOLUTION] = "convolution",
                                         [FB_SS_DROPPED] = "dropped"};

/* Makes dir and its parents. */
static void make_dirs(const char* dir) {
    char* mk = strdup(dir);
    for (char* c = mk ? mk + 1 : NULL; c && *c; ++c) {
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
}

/* pairs.csv: one row per pair of the memory. */
static void write_pairs(FILE* f, const fbRadiationFit* fit) {
    fprintf(f, "i,j,model,order,damping_poles,error,norm,reason\n");
    for (int p = 0; p < fit->pair_count; ++p) {
        const fbRadiationPair* pr = fit->pairs + p;
        fprintf(f, "%d,%d,%s,%d,%d,%.6g,%.6g,\"%s\"\n", pr->i + 1, pr->j + 1, kind_names[pr->kind],
                pr->order, pr->damping, pr->error, pr->norm, pr->reason);
    }
}

/* kernel.csv: t, then per pair K_ij(t) of the convolution and K^_ij(t) of the fit. */
static void write_kernel(FILE* f, const fbMemory* mem, const fbRadiationFit* fit) {
    fprintf(f, "t");
    for (int p = 0; p < fit->pair_count; ++p) {
        fprintf(f, ",K%d%d,K%d%d_fit", fit->pairs[p].i + 1, fit->pairs[p].j + 1,
                fit->pairs[p].i + 1, fit->pairs[p].j + 1);
    }
    fprintf(f, "\n");
    for (int k = 0; k < mem->count; ++k) {
        double t = k * mem->dt;
        fprintf(f, "%.6g", t);
        for (int p = 0; p < fit->pair_count; ++p) {
            const fbRadiationPair* pr = fit->pairs + p;
            fprintf(f, ",%.8g,%.8g", mem->K[36 * (size_t)k + 6 * (size_t)pr->i + (size_t)pr->j],
                    pr->kind == FB_SS_DROPPED ? 0.0 : fb_radiation_pair_kernel(pr, t));
        }
        fprintf(f, "\n");
    }
}

/* transfer.csv: at the table's frequencies, per pair the data K_ij(jw) = B + i w (A - A_inf)
 * and the fit; transfer_fit.csv: the fit alone on a fine grid from w_min / 10 to 10 w_max. */
static void write_transfer(FILE* f, FILE* g, const fbRadiation* rad, const fbRadiationFit* fit) {
    fprintf(f, "w");
    fprintf(g, "w");
    for (int p = 0; p < fit->pair_count; ++p) {
        int i = fit->pairs[p].i + 1, j = fit->pairs[p].j + 1;
        fprintf(f, ",K%d%d_re,K%d%d_im,K%d%d_fit_re,K%d%d_fit_im", i, j, i, j, i, j, i, j);
        fprintf(g, ",K%d%d_fit_re,K%d%d_fit_im", i, j, i, j);
    }
    fprintf(f, "\n");
    fprintf(g, "\n");
    for (int k = 0; k < rad->count; ++k) {
        double w = rad->w[k];
        fprintf(f, "%.8g", w);
        for (int p = 0; p < fit->pair_count; ++p) {
            const fbRadiationPair* pr = fit->pairs + p;
            size_t at = 36 * (size_t)k + 6 * (size_t)pr->i + (size_t)pr->j;
            double re = 0.0, im = 0.0;
            fb_radiation_pair_eval(pr, w, &re, &im);
            fprintf(f, ",%.8g,%.8g,%.8g,%.8g", rad->B[at],
                    w * (rad->A[at] - fit->A_inf[6 * pr->i + pr->j]), re, im);
        }
        fprintf(f, "\n");
    }
    double lo = rad->w[0] / 10.0, hi = 10.0 * rad->w[rad->count - 1];
    for (int k = 0; k < FINE_COUNT; ++k) {
        double w = lo * pow(hi / lo, (double)k / (FINE_COUNT - 1));
        fprintf(g, "%.8g", w);
        for (int p = 0; p < fit->pair_count; ++p) {
            double re = 0.0, im = 0.0;
            fb_radiation_pair_eval(fit->pairs + p, w, &re, &im);
            fprintf(g, ",%.8g,%.8g", re, im);
        }
        fprintf(g, "\n");
    }
}

/* hydro.gp: per pair not dropped (at most 12) a panel of the transfer function (data points,
 * the fit's line) and one of K(t) (convolution, fit). Returns 0 when written. */
static int write_script(FILE* f, const fbRadiationFit* fit) {
    int shown[12], n = 0;
    for (int p = 0; p < fit->pair_count && n < 12; ++p) {
        if (fit->pairs[p].kind != FB_SS_DROPPED) {
            shown[n++] = p;
        }
    }
    if (n == 0) {
        return -1;
    }
    fprintf(f, "# freeboard hydro: the radiation transfer functions and kernels with their "
               "state-space fits\n# Generated; edit to restyle and run `gnuplot hydro.gp`.\n");
    fprintf(f,
            "set datafile separator ','\n"
            "if (!exists(\"fb_output_suffix\")) fb_output_suffix = ''\n"
            "do for [fmt in \"svg png\"] {\n"
            "  if (fmt eq \"svg\") {\n"
            "    set terminal svg size 1200,%d dynamic font 'sans,10' background '#ffffff'\n"
            "  } else {\n"
            "    set terminal pngcairo size 1200,%d font 'sans,9' background '#ffffff'\n"
            "  }\n"
            "  set output 'hydro.'.fmt.fb_output_suffix\n"
            "  set multiplot layout %d,2\n  set grid\n  set key top right noenhanced\n",
            260 * n, 260 * n, n);
    for (int s = 0; s < n; ++s) {
        const fbRadiationPair* pr = fit->pairs + shown[s];
        int col = 2 + 4 * shown[s], fcol = 2 + 2 * shown[s], kcol = 2 + 2 * shown[s];
        fprintf(
            f,
            "  set logscale x\n  set xlabel 'w [rad/s]'\n"
            "  set title 'K%d%d(jw): %s, order %d, error %.3g' noenhanced\n"
            "  plot 'transfer.csv' every ::1 using 1:%d with points pt 7 ps 0.4 title 'B (data)', "
            "\\\n       '' every ::1 using 1:%d with points pt 6 ps 0.4 title 'w (A - A_inf) "
            "(data)', \\\n       'transfer_fit.csv' every ::1 using 1:%d with lines lw 1.5 title "
            "'Re fit', \\\n       '' every ::1 using 1:%d with lines lw 1.5 title 'Im fit'\n"
            "  unset logscale x\n  set xlabel 't [s]'\n  set title 'K%d%d(t)' noenhanced\n"
            "  plot 'kernel.csv' every ::1 using 1:%d with lines lw 1.5 title 'convolution', \\\n"
            "       '' every ::1 using 1:%d with lines dt 2 lw 1.5 title 'state-space fit'\n",
            pr->i + 1, pr->j + 1, kind_names[pr->kind], pr->order, pr->error, col, col + 1, fcol,
            fcol + 1, pr->i + 1, pr->j + 1, kcol, kcol + 1);
    }
    fprintf(f, "  unset multiplot\n  unset output\n}\n");
    return 0;
}

/* The files, each written atomically. Returns 0 when all were written. */
static int write_files(const CliArgs* args, const char* dir, const fbRadiation* rad,
                       const fbMemory* mem, const fbRadiationFit* fit) {
    static const char* const names[] = {"pairs.csv", "kernel.csv", "transfer.csv",
                                        "transfer_fit.csv", "hydro.gp"};
    enum { N = 5 };
    fbAtomicFile files[N];
    char path[2048], msg[1024];
    int opened = 0;
    for (; opened < N; ++opened) {
        snprintf(path, sizeof path, "%s/%s", dir, names[opened]);
        if (fb_atomic_open(&files[opened], path, msg, sizeof msg) != FB_OK) {
            break;
        }
    }
    int ok = opened == N;
    if (ok) {
        write_pairs(files[0].stream, fit);
        write_kernel(files[1].stream, mem, fit);
        write_transfer(files[2].stream, files[3].stream, rad, fit);
        write_script(files[4].stream, fit);
    }
    for (int i = 0; i < opened; ++i) {
        if (!ok) {
            fb_atomic_abort(&files[i]);
        } else if (fb_atomic_commit(&files[i], msg, sizeof msg) != FB_OK) {
            ok = 0;
        }
    }
    if (!ok) {
        cli_error(args, "%s", msg);
    }
    return ok ? 0 : -1;
}

/* Prints the pairs and the passivity check. */
static void print_fit(const fbCaseDef* def, const fbMemoryReport* rep, const fbRadiationFit* fit) {
    printf("freeboard hydro: case '%s', hydro.wamit '%s'\n", def->name, def->body.wamit_prefix);
    printf("  K(t) to %.4g s at dt %.4g s; A_inf from %s\n", rep->t_max, def->sim.dt,
           rep->a_inf_from_table ? "the table" : "the Ogilvie relation");
    printf("  Ogilvie's A_inf spread over the frequencies (std / mean):");
    for (int i = 0; i < 6; ++i) {
        printf(rep->ogilvie_spread[i] >= 0.0 ? " %.2g" : " -", rep->ogilvie_spread[i]);
    }
    printf("\n  A(w) rebuilt from that A_inf and K(t), RMS error / RMS A_ii:");
    for (int i = 0; i < 6; ++i) {
        printf(rep->ogilvie_rebuild[i] >= 0.0 ? " %.2g" : " -", rep->ogilvie_rebuild[i]);
    }
    printf("\n  the state-space fits' own A_inf,ii / the A_inf used - 1:");
    for (int i = 0; i < 6; ++i) {
        double a = fit->A_inf[7 * i];
        printf(a != 0.0 ? " %.2g" : " -", a != 0.0 ? fit->A_inf_fit[7 * i] / a - 1.0 : 0.0);
    }
    printf("\n  state-space fits (tolerance %g, max_order %d):\n", def->body.state_space.tolerance,
           def->body.state_space.max_order);
    printf("  %4s %4s  %-12s %5s %7s %9s  %s\n", "i", "j", "model", "order", "damping", "error",
           "reason");
    for (int p = 0; p < fit->pair_count; ++p) {
        const fbRadiationPair* pr = fit->pairs + p;
        printf("  %4d %4d  %-12s %5d %7d %9.3g  %s\n", pr->i + 1, pr->j + 1, kind_names[pr->kind],
               pr->order, pr->damping, pr->error, pr->reason);
    }
    printf("  passivity: the Hermitian part's smallest eigenvalue %.3g (scaled) at %.4g rad/s "
           "over %d frequencies: %s\n",
           fit->passivity_min, fit->passivity_w, fit->grid_count,
           fit->passive ? "passive" : "NOT passive");
}

static int run_hydro(const CliArgs* args) {
    char msg[1024];
    fbCaseDef def;
    const char* case_path;
    int rc = cli_load_case(args, &def, &case_path);
    if (rc != CLI_EXIT_OK) {
        return rc;
    }
    if (def.body.wamit_prefix[0] == '\0') {
        cli_error(args, "the case has no hydro.wamit: freeboard hydro shows the radiation memory "
                        "of WAMIT data");
        return CLI_EXIT_ERROR;
    }
    fbRunFiles files;
    if (fb_run_load_files(&def, case_path, &files, msg, sizeof msg) != FB_OK) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }

    /* The convolution's K(t) and A_inf, then the fits as simulate makes them. */
    fbMemory* mem = NULL;
    fbMemoryReport rep;
    fbRadiationFit* fit = NULL;
    const fbRadiation* rad = &files.wamit.radiation;
    fbStateSpaceDef ssd = def.body.state_space;
    ssd.length = sqrt(fb_plan_area(&def.pontoon));
    ssd.threads = runout_cpus() < 8 ? runout_cpus() : 8;
    if (fb_memory_create(rad, def.sim.dt, def.body.memory_time, &mem, &rep, msg, sizeof msg) !=
            FB_OK ||
        fb_radiation_fit_create(rad, mem->A_inf, def.sim.dofs, &ssd, &fit, msg, sizeof msg) !=
            FB_OK) {
        cli_error(args, "hydro.wamit: %s", msg);
        rc = CLI_EXIT_ERROR;
        goto done;
    }

    char dir[1024];
    const char* out = cli_value(args, "out");
    if (out) {
        snprintf(dir, sizeof dir, "%s", out);
    } else {
        snprintf(dir, sizeof dir, "results/%s/hydro", def.name);
    }
    make_dirs(dir);
    if (write_files(args, dir, rad, mem, fit) != 0) {
        rc = CLI_EXIT_ERROR;
        goto done;
    }
    print_fit(&def, &rep, fit);
    printf("\n  wrote %s/{pairs.csv,kernel.csv,transfer.csv,transfer_fit.csv,hydro.gp}\n", dir);
    if (plot_available() && plot_run(dir, "hydro") == 0) {
        printf("  plot: %s/hydro.svg, hydro.png\n", dir);
    }

done:
    fb_radiation_fit_destroy(fit);
    fb_memory_destroy(mem);
    fb_run_files_free(&files);
    return rc;
}

const CliCommand cli_cmd_hydro = {
    "hydro",
    "the radiation memory of WAMIT data and its state-space fits (CSV and a figure)",
    "freeboard hydro CASE.yml [--out DIR]",
    "Reads the case's hydro.wamit and builds the radiation memory as simulate does: K(t) from\n"
    "B(w) for the convolution (to hydro.memory_time at simulation.dt) with its A_inf, and the\n"
    "state-space fit of each pair of free dofs (hydro.state_space.tolerance and max_order;\n"
    "docs/theory.md). Writes pairs.csv (i,j,model,order,damping_poles,error,norm,reason: model\n"
    "state-space, convolution (a fallback) or dropped), kernel.csv (t, then per pair Kij and\n"
    "Kij_fit [N/m ...]), transfer.csv (w at the table's frequencies, then per pair Kij_re, Kij_im\n"
    "= B and w (A - A_inf), Kij_fit_re, Kij_fit_im [N s/m ...]), transfer_fit.csv (the fit on\n"
    "400 frequencies from w_min / 10 to 10 w_max) and hydro.gp with hydro.svg and hydro.png\n"
    "(with gnuplot): per pair the transfer function and the kernel, data against fit.",
    hydro_options,
    (int)(sizeof hydro_options / sizeof hydro_options[0]),
    run_hydro,
};
