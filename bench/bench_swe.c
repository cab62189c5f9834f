/* Shallow-water deck model: 3 hours of the 100-year sea on the default pontoon, one core.
 *
 * The default pontoon (circtangle 53.0 x 14.9 m, freeboard 3.5 m), fixed, at dx = 0.5 m (about
 * 3,000 cells), alpha 1.2, nu 1.8, host step 0.1 s, driven by an irregular elevation synthesised
 * here: 100 cosines from a JONSWAP spectrum (Hs 2.1 m, Tp 5.2 s, gamma 3.3) travelling along the
 * long axis with fixed pseudo-random phases and frequencies (one at random in each of 100 equal
 * bands, so that the record does not repeat). Prints the CPU time for 3 hours (target 60 s;
 * the wall time too), the cost per wet cell-step and the mass balance. Then the case
 * proper: the embedded default case with model.deck: swe at dx 0.5 m, the pontoon free in the
 * solver of freeboard simulate (its own waves, deck loads resolved in the step), no baseline.
 * Exits 2 when either is slower than the target. Usage: bench_swe [simulated seconds, default
 * 10800]. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <freeboard/freeboard.h>
#include <freeboard/run.h>
#include <freeboard/swe.h>
#include "run_private.h"

#include "bench_common.h"

#define NCOMP 100

/* CPU time of this process [s]: the figure judged, as other work on the machine inflates the
 * wall time. */
static double cpu(void) {
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* JONSWAP spectral density [m^2 s] (DNV-RP-C205 3.5.5). */
static double jonswap(double w, double hs, double tp, double gamma) {
    double wp = 2.0 * 3.14159265358979323846 / tp;
    double sigma = w <= wp ? 0.07 : 0.09;
    double ag = 1.0 - 0.287 * log(gamma);
    double r = exp(-(w - wp) * (w - wp) / (2.0 * sigma * sigma * wp * wp));
    return ag * 5.0 / 16.0 * hs * hs * pow(wp, 4) * pow(w, -5) * exp(-1.25 * pow(w / wp, -4)) *
           pow(gamma, r);
}

/* Wet cells summed over the recorded steps of a coupled run. */
typedef struct Coupled {
    double wet_cell_steps;
    long steps, wet_steps;
} Coupled;

static int on_sample(void* user, const fbSimSample* sample, const fbSimState* state, int recorded,
                     long step, long steps) {
    Coupled* c = user;
    (void)state;
    (void)recorded;
    (void)step;
    (void)steps;
    c->steps++;
    c->wet_steps += sample->deck.wet_cells > 0;
    c->wet_cell_steps += sample->deck.wet_cells;
    return 0;
}

/* The benchmark proper: the embedded default case with model.deck: swe at dx 0.5 m,
 * the pontoon free in its six degrees of freedom (the solver of freeboard simulate, deck loads
 * resolved in the step), without the baseline run. Returns 0 when within the target. */
static int coupled(double duration, double target) {
    fbCaseDef def = fb_case_def_default();
    char msg[512], value[64];
    snprintf(value, sizeof value, "%.17g", duration);
    if (fb_case_set(&def, "model.deck", "swe", msg, sizeof msg) != FB_OK ||
        fb_case_set(&def, "model.swe.dx", "0.5", msg, sizeof msg) != FB_OK ||
        fb_case_set(&def, "simulation.duration", value, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_swe: %s\n", msg);
        return 1;
    }
    double t0 = now(), c0 = cpu();
    fbRun* run = NULL;
    if (fb_run_create(&def, NULL, 0, &run, msg, sizeof msg, NULL, 0) != FB_OK) {
        fprintf(stderr, "bench_swe: %s\n", msg);
        return 1;
    }
    double c_prep = cpu() - c0;
    static fbRunStats stats;
    fb_run_stats_init(&stats);
    Coupled c = {0.0, 0, 0};
    if (fb_run_model(fb_run_sim(run), &stats, on_sample, &c, NULL, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_swe: %s\n", msg);
        fb_run_destroy(run);
        return 1;
    }
    double used = cpu() - c0, wall = now() - t0, per3h = used * 10800.0 / duration;
    printf("bench_swe: the default case, model.deck: swe, dx 0.50 m, free pontoon (freeboard "
           "simulate's solver, no baseline), %.0f s simulated\n",
           duration);
    printf("  %.2f s CPU (%.2f s of it preparing: waves, models; %.2f s wall): 3 h take %.1f s CPU "
           "(target %.0f s) -> %s\n",
           used, c_prep, wall, per3h, target, per3h <= target ? "OK" : "SLOW");
    printf("  deck wet in %.1f %% of the steps, %.0f wet cells on average when wet; cost %.1f ns "
           "per wet cell-step (the whole run's CPU over the wet cells summed over the steps)\n",
           100.0 * c.wet_steps / (c.steps ? c.steps : 1),
           c.wet_steps ? c.wet_cell_steps / c.wet_steps : 0.0,
           c.wet_cell_steps > 0 ? 1e9 * used / c.wet_cell_steps : 0.0);
    printf("  %d exceedance events, largest Fz %.1f kN at t = %.1f s, water balance %.2e kg of "
           "%.6g kg inflow\n",
           stats.deck.exceedance.count, stats.deck.Fz_min / 1e3, stats.deck.Fz_min_t,
           stats.flow_water - stats.flow_in + stats.flow_out, stats.flow_in);
    fb_run_destroy(run);
    return per3h <= target ? 0 : 2;
}

int main(int argc, char** argv) {
    double duration = argc > 1 ? atof(argv[1]) : 10800.0;
    const double dt = 0.1, hs = 2.1, tp = 5.2, g = 9.81, target = 60.0;

    /* The model. */
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    fbSwe* swe = NULL;
    char msg[256];
    if (fb_swe_create(&p, &d, &m, &w, &swe, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_swe: %s\n", msg);
        return 1;
    }
    int np = fb_swe_probe_count(swe);
    double* px = malloc((size_t)np * sizeof *px);
    double* py = malloc((size_t)np * sizeof *py);
    double* zeta = malloc((size_t)np * sizeof *zeta);
    double* cre = malloc((size_t)np * NCOMP * sizeof *cre); /* a_j cos(k_j y + e_j) */
    double* cim = malloc((size_t)np * NCOMP * sizeof *cim); /* a_j sin(k_j y + e_j) */
    fbSweState* st = fb_swe_state_create(swe);
    if (!px || !py || !zeta || !cre || !cim || !st) {
        fprintf(stderr, "bench_swe: out of memory\n");
        return 1;
    }
    fb_swe_probes(swe, px, py);

    /* The sea: equal frequency bands over 0.5 .. 3 wp, a frequency at random in each band,
     * phases from a fixed LCG. */
    double wp = 2.0 * 3.14159265358979323846 / tp, w0 = 0.5 * wp, w1 = 3.0 * wp;
    double dw = (w1 - w0) / NCOMP, om[NCOMP];
    unsigned long long seed = 20190101ULL;
    double m0 = 0.0;
    for (int j = 0; j < NCOMP; ++j) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        om[j] = w0 + (j + (double)(seed >> 11) / 9007199254740992.0) * dw;
        double a = sqrt(2.0 * jonswap(om[j], hs, tp, 3.3) * dw), k = om[j] * om[j] / g;
        m0 += 0.5 * a * a;
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        double e = 2.0 * 3.14159265358979323846 * (double)(seed >> 11) / 9007199254740992.0;
        for (int q = 0; q < np; ++q) {
            /* zeta = sum a cos(w t - k y + e) = sum Re[a e^{i(e - k y)} e^{i w t}] */
            cre[q * NCOMP + j] = a * cos(e - k * py[q]);
            cim[q * NCOMP + j] = a * sin(e - k * py[q]);
        }
    }
    printf("bench_swe: default pontoon, %d fluid cells (dx %.2f m), %d edge probes, fixed;\n"
           "  %d-component JONSWAP sea, Hs %.2f m (4 sqrt(m0) = %.2f m), Tp %.1f s, alpha nu "
           "%.2f; host step %.2f s\n",
           fb_swe_fluid_cells(swe), d.dx, np, NCOMP, hs, 4.0 * sqrt(m0), tp, m.alpha * m.nu, dt);

    /* The run: elevations by rotating e^{i w t} each step, then one advance. */
    double cw[NCOMP], sw[NCOMP], cd[NCOMP], sd[NCOMP];
    for (int j = 0; j < NCOMP; ++j) {
        cw[j] = 1.0;
        sw[j] = 0.0;
        cd[j] = cos(om[j] * dt);
        sd[j] = sin(om[j] * dt);
    }
    long steps = (long)(duration / dt + 0.5), wet_steps = 0;
    double wet_cell_steps = 0.0, Fz_min = 0.0, t_min = 0.0, t_swe = 0.0, H_max = 0.0;
    double chi_max = -INFINITY;
    double t0 = now(), c0 = cpu();
    for (long n = 1; n <= steps; ++n) {
        for (int j = 0; j < NCOMP; ++j) {
            double c = cw[j] * cd[j] - sw[j] * sd[j], s = sw[j] * cd[j] + cw[j] * sd[j];
            cw[j] = c;
            sw[j] = s;
        }
        for (int q = 0; q < np; ++q) {
            double z = 0.0;
            for (int j = 0; j < NCOMP; ++j) {
                z += cre[q * NCOMP + j] * cw[j] - cim[q * NCOMP + j] * sw[j];
            }
            zeta[q] = z;
        }
        fbDeckInput in = {zeta, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        fbDeckLoads L;
        double ta = now();
        fbStatus rc = fb_swe_advance(swe, st, dt, &in, &L, st);
        t_swe += now() - ta;
        if (rc != FB_OK) {
            fprintf(stderr, "bench_swe: advance failed at t = %.1f s: %s\n", n * dt,
                    fb_status_str(rc));
            return 1;
        }
        wet_steps += L.wet_cells > 0;
        wet_cell_steps += L.wet_cells;
        if (L.Fz < Fz_min) {
            Fz_min = L.Fz;
            t_min = n * dt;
        }
        H_max = L.H_max > H_max ? L.H_max : H_max;
        chi_max = L.chi_max > chi_max ? L.chi_max : chi_max;
    }
    double wall = now() - t0, used = cpu() - c0;

    /* Report. */
    long substeps = 0, floored = 0, rejected = 0;
    fb_swe_state_counters(st, NULL, &substeps, &floored, &rejected);
    double water, inflow, outflow;
    fb_swe_state_mass(swe, st, &water, &inflow, &outflow);
    double per3h = used * 10800.0 / duration;
    printf("  simulated %.0f s in %.2f s CPU (%.2f s wall, %.2f s wall in fb_swe_advance): 3 h "
           "take %.1f s CPU (target %.0f s) -> %s\n",
           duration, used, wall, t_swe, per3h, target, per3h <= target ? "OK" : "SLOW");
    printf("  deck wet in %.1f %% of the host steps; mean %.0f wet cells when wet; %ld sub-steps "
           "(%ld rejected)\n",
           100.0 * wet_steps / steps, wet_steps ? wet_cell_steps / wet_steps : 0.0, substeps,
           rejected);
    printf("  cost %.1f ns per wet cell-host-step, %.1f ns per wet cell-sub-step (estimate: "
           "wet cells x sub-steps / host steps)\n",
           wet_cell_steps > 0 ? 1e9 * t_swe / wet_cell_steps : 0.0,
           wet_cell_steps > 0 && substeps > 0
               ? 1e9 * t_swe / (wet_cell_steps * ((double)substeps / (double)wet_steps))
               : 0.0);
    printf("  largest Fz %.1f kN at t = %.1f s, largest depth %.3f m, largest upwell at the edge "
           "%.3f m (freeboard %.2f m)\n",
           Fz_min / 1e3, t_min, H_max, chi_max, p.freeboard);
    printf("  mass: on deck %.6g kg, inflow %.6g kg, outflow %.6g kg, balance %.2e relative\n",
           water, inflow, outflow, inflow > 0.0 ? (water - inflow + outflow) / inflow : 0.0);
    free(px);
    free(py);
    free(zeta);
    free(cre);
    free(cim);
    fb_swe_state_destroy(st);
    fb_swe_destroy(swe);
    int rc_coupled = coupled(duration, target);
    return rc_coupled == 1 ? 1 : (per3h <= target && rc_coupled == 0 ? 0 : 2);
}
