/* The time-domain solver against closed-form mechanics: free decay, the frequency-domain
 * steady state, second-order convergence, deck loads on a held pontoon, static equilibria with
 * water on deck (memo 3.3) and below still water (fig. 6), and the in-step deck coupling. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/freeboard.h>
#include <freeboard/run.h>
#include <freeboard/sim.h>
#include "run_private.h"

#define PI 3.14159265358979323846

/* A case: the default pontoon with chosen free dofs, excitation and waves. */
typedef struct Case {
    fbPontoonDef pontoon;
    fbDeckDef deck;
    fbDeckModelDef model;
    fbWaterDef water;
    fbBodyDef body;
    fbSimDef sim;
    fbWaveDef wave;
    int has_waves;
} Case;

static Case make_case(int free_dof) {
    Case c;
    c.pontoon = fb_pontoon_def_default();
    c.deck = fb_deck_def_default();
    c.model = fb_deck_model_def_default();
    c.water = fb_water_def_default();
    c.body = fb_body_def_default();
    c.body.viscous = FB_VISCOUS_NONE;
    c.sim = fb_sim_def_default();
    for (int i = 0; i < 6; ++i) {
        c.sim.dofs[i] = i + 1 == free_dof;
    }
    c.wave = fb_wave_def_default();
    c.has_waves = 0;
    return c;
}

/* A regular wave of height H [m] and period T [s] along the pontoon (+y). */
static void regular_wave(Case* c, double H, double T) {
    c->wave.sea.spectrum = FB_SPECTRUM_REGULAR;
    c->wave.sea.hs = H;
    c->wave.sea.tp = T;
    c->wave.sea.direction = 90.0;
    c->wave.ramp = c->sim.ramp;
    c->has_waves = 1;
}

/* Runs a case, calling `each` for every step's sample. */
typedef void (*SampleFn)(const fbSimSample* s, void* ctx);

static void run(Case* c, SampleFn each, void* ctx, fbSim** keep) {
    char msg[512] = "";
    fbWaves* waves = NULL;
    if (c->has_waves) {
        c->wave.ramp = c->sim.ramp;
        if (fb_waves_create(&c->wave, c->water.gravity, c->sim.duration, c->sim.ramp, &waves, msg,
                            sizeof msg) != FB_OK) {
            fail_msg("waves: %s", msg);
        }
    }
    fbSim* sim = NULL;
    if (fb_sim_create(&c->pontoon, &c->deck, &c->model, &c->water, &c->body, &c->sim, waves, &sim,
                      msg, sizeof msg) != FB_OK) {
        fail_msg("sim: %s", msg);
    }
    fbSimState* st = NULL;
    assert_int_equal(fb_sim_state_create(sim, &st), FB_OK);
    long n = fb_sim_step_count(sim);
    for (long k = 0; k < n; ++k) {
        if (fb_sim_step(sim, st, msg, sizeof msg) != FB_OK) {
            fail_msg("step: %s", msg);
        }
        fbSimSample s;
        fb_sim_sample(sim, st, &s);
        each(&s, ctx);
    }
    fb_sim_state_destroy(st);
    if (keep) {
        *keep = sim;
    } else {
        fb_sim_destroy(sim);
    }
    fb_waves_destroy(waves);
}

/* ---- Free decay -------------------------------------------------------------------------- */

typedef struct Decay {
    int dof;
    double prev, tprev;
    int crossings;
    double t_first, t_last;
    double peaks[64];
    int npeaks;
    double p1, p2; /* last two samples, for peaks */
} Decay;

static void decay_sample(const fbSimSample* s, void* ctx) {
    Decay* d = ctx;
    double x = s->eta[d->dof];
    /* Downward zero crossings, interpolated. */
    if (d->prev > 0.0 && x <= 0.0) {
        double tc = d->tprev + (s->t - d->tprev) * d->prev / (d->prev - x);
        if (d->crossings == 0) {
            d->t_first = tc;
        }
        d->t_last = tc;
        ++d->crossings;
    }
    /* Positive peaks (three-point maximum, parabolic refinement of the value). */
    if (d->p1 > d->p2 && d->p1 >= x && d->p1 > 0.0 && d->npeaks < 64) {
        double den = d->p2 - 2.0 * d->p1 + x;
        d->peaks[d->npeaks++] = d->p1 - 0.125 * (x - d->p2) * (x - d->p2) / den;
    }
    d->p2 = d->p1;
    d->p1 = x;
    d->prev = x;
    d->tprev = s->t;
}

/* Period 2 pi / (w_n sqrt(1 - z^2)) within 0.5 % and damping ratio within 2 % of
 * z = B / (2 sqrt(C (M + A))), for heave and roll. */
static void check_decay(int dof, double x0) {
    Case c = make_case(dof + 1);
    c.sim.duration = 120.0;
    c.sim.ramp = 0.0;
    c.sim.eta0[dof] = x0;
    c.body.excitation = FB_EXCITATION_NONE;
    Decay d;
    memset(&d, 0, sizeof d);
    d.dof = dof;
    d.prev = x0;
    d.p1 = d.p2 = x0;
    fbSim* sim = NULL;
    run(&c, decay_sample, &d, &sim);
    double M[36], B[36], C[36];
    fb_sim_matrices(sim, M, B, C);
    fb_sim_destroy(sim);
    int k = 7 * dof;
    double wn = sqrt(C[k] / M[k]), z = B[k] / (2.0 * sqrt(C[k] * M[k]));
    double Td = 2.0 * PI / (wn * sqrt(1.0 - z * z));
    assert_true(d.crossings >= 5);
    double T = (d.t_last - d.t_first) / (d.crossings - 1);
    print_message("dof %d: period %.5f s (expected %.5f), ", dof + 1, T, Td);
    assert_true(fabs(T - Td) <= 0.005 * Td);
    /* Logarithmic decrement over the first peaks. */
    assert_true(d.npeaks >= 4);
    double delta = log(d.peaks[0] / d.peaks[3]) / 3.0;
    double zm = delta / sqrt(4.0 * PI * PI + delta * delta);
    print_message("damping ratio %.5f (expected %.5f)\n", zm, z);
    assert_true(fabs(zm - z) <= 0.02 * z);
}

static void test_free_decay_heave(void** state) {
    (void)state;
    check_decay(2, 0.5);
}

static void test_free_decay_roll(void** state) {
    (void)state;
    check_decay(3, 0.01);
}

/* ---- Regular waves: the frequency-domain steady state -------------------------------------- */

/* Least-squares fit of x(t) = p cos(w t) + q sin(w t) over t >= t_fit. */
typedef struct Fit {
    int dof;
    double w, t_fit;
    double cc, ss, cs, xc, xs;
} Fit;

static void fit_sample(const fbSimSample* s, void* ctx) {
    Fit* f = ctx;
    if (s->t < f->t_fit) {
        return;
    }
    double c = cos(f->w * s->t), sn = sin(f->w * s->t), x = s->eta[f->dof];
    f->cc += c * c;
    f->ss += sn * sn;
    f->cs += c * sn;
    f->xc += x * c;
    f->xs += x * sn;
}

/* Complex amplitude X of x(t) = Re[X e^{i w t}] from a fit. */
static double complex fit_amplitude(const Fit* f) {
    double det = f->cc * f->ss - f->cs * f->cs;
    double p = (f->xc * f->ss - f->xs * f->cs) / det;
    double q = (f->xs * f->cc - f->xc * f->cs) / det;
    return p - I * q;
}

/* The built-in heave excitation per unit amplitude of a wave along +y, by hand:
 * X = rho g e^{-k D} sum_i A_b,i e^{-i k y_i} (Froude-Krylov on the cell bottoms). */
static double complex heave_excitation(const Case* c, double w) {
    fbCells* cells = NULL;
    char msg[128];
    assert_int_equal(fb_cells_create(&c->pontoon, &c->deck, &cells, msg, sizeof msg), FB_OK);
    double k = w * w / c->water.gravity;
    double complex X = 0.0;
    for (int i = 0; i < cells->count; ++i) {
        X += cells->bottom_area[i] * cexp(-I * k * cells->y[i]);
    }
    fb_cells_destroy(cells);
    return c->water.density * c->water.gravity * exp(-k * c->pontoon.draft) * X;
}

/* Steady heave in a regular wave (no exceedance) against X / (C - w^2 (M + A) + i w B). */
static double complex regular_heave(double dt, double T, double complex* expected) {
    Case c = make_case(3);
    c.sim.dt = dt;
    c.sim.output_interval = dt;
    c.sim.duration = 400.0;
    c.sim.ramp = 20.0;
    regular_wave(&c, 1.0, T);
    Fit f;
    memset(&f, 0, sizeof f);
    f.dof = 2;
    f.w = 2.0 * PI / T;
    f.t_fit = 400.0 - 10.0 * T;
    fbSim* sim = NULL;
    run(&c, fit_sample, &f, &sim);
    double M[36], B[36], C[36];
    fb_sim_matrices(sim, M, B, C);
    fb_sim_destroy(sim);
    double w = f.w;
    *expected = 0.5 * heave_excitation(&c, w) / (C[14] - w * w * M[14] + I * w * B[14]);
    return fit_amplitude(&f);
}

static void test_regular_wave_steady_state(void** state) {
    (void)state;
    const double periods[3] = {5.2, 6.7, 9.0};
    for (int k = 0; k < 3; ++k) {
        double complex expected;
        double complex got = regular_heave(0.05, periods[k], &expected);
        double err = cabs(got - expected) / cabs(expected);
        print_message("T %.1f s: heave %.5f m at %.2f deg (expected %.5f m at %.2f deg), "
                      "error %.2e\n",
                      periods[k], cabs(got), carg(got) * 180 / PI, cabs(expected),
                      carg(expected) * 180 / PI, err);
        /* Amplitude and phase together within 1 % of the amplitude. */
        assert_true(err < 0.01);
    }
}

/* Halving dt divides the error by about 4 (second order). */
static void test_second_order(void** state) {
    (void)state;
    double complex expected, a, b;
    a = regular_heave(0.4, 8.0, &expected);
    b = regular_heave(0.2, 8.0, &expected);
    double ea = cabs(a - expected), eb = cabs(b - expected);
    print_message("dt 0.4: error %.3e, dt 0.2: error %.3e, ratio %.2f\n", ea, eb, ea / eb);
    assert_true(ea / eb > 3.3 && ea / eb < 4.7);
}

/* ---- Water on deck in the solver ----------------------------------------------------------- */

typedef struct Held {
    const Case* c;
    const fbCells* cells;
    double k, w, a;
    double worst; /* largest relative error of Fz */
    double Fz_min;
    int wet_steps;
} Held;

static void held_sample(const fbSimSample* s, void* ctx) {
    Held* h = ctx;
    double ramp = s->t >= 0.0 ? 1.0 : 0.5 * (1.0 - cos(PI * (s->t + 20.0) / 20.0));
    double Fz = 0.0, an = h->c->model.alpha * h->c->model.nu;
    for (int i = 0; i < h->cells->count; ++i) {
        double zeta = ramp * h->a * cos(h->w * s->t - h->k * h->cells->y[i]);
        double H = an * zeta - h->c->pontoon.freeboard;
        Fz -=
            H > 0.0 ? h->c->water.density * h->c->water.gravity * H * h->cells->deck_area[i] : 0.0;
    }
    double scale = h->c->water.density * h->c->water.gravity * h->cells->deck_total;
    double err = fabs(s->deck.Fz - Fz) / scale;
    h->worst = err > h->worst ? err : h->worst;
    h->Fz_min = s->deck.Fz < h->Fz_min ? s->deck.Fz : h->Fz_min;
    h->wet_steps += s->deck.wet_cells > 0;
}

/* A pontoon held fixed in a regular wave that overtops it: the deck loads are the analytic
 * -rho g (alpha nu zeta_i - s0)+ A_i summed, at every step (to 1e-10 of rho g A_deck x 1 m). */
static void test_held_pontoon_deck_loads(void** state) {
    (void)state;
    Case c = make_case(0);
    c.sim.duration = 60.0;
    regular_wave(&c, 4.0, 6.0);
    fbCells* cells = NULL;
    char msg[128];
    assert_int_equal(fb_cells_create(&c.pontoon, &c.deck, &cells, msg, sizeof msg), FB_OK);
    Held h = {&c, cells, 0.0, 2.0 * PI / 6.0, 2.0, 0.0, 0.0, 0};
    h.k = h.w * h.w / c.water.gravity;
    run(&c, held_sample, &h, NULL);
    fb_cells_destroy(cells);
    print_message("largest error %.2e of rho g A_deck, %d wet steps, Fz min %.4g N\n", h.worst,
                  h.wet_steps, h.Fz_min);
    assert_true(h.wet_steps > 100);
    assert_true(h.worst < 1e-10);
}

typedef struct Last {
    fbSimSample s;
} Last;

static void last_sample(const fbSimSample* s, void* ctx) {
    ((Last*)ctx)->s = *s;
}

/* Memo 3.3: a constant layer H of water on deck (its weight as a constant load) shifts the
 * heave equilibrium by rho g H A_deck / C33, and C33 is unchanged. */
static void test_constant_layer_shift(void** state) {
    (void)state;
    Case c = make_case(3);
    c.body.excitation = FB_EXCITATION_NONE;
    c.sim.duration = 400.0;
    c.sim.ramp = 0.0;
    const double H = 0.3;
    double A_deck = fb_plan_area(&c.pontoon);
    double C33 = c.water.density * c.water.gravity * fb_plan_area(&c.pontoon);
    c.body.load[2] = -c.water.density * c.water.gravity * H * A_deck;
    Last l;
    memset(&l, 0, sizeof l);
    run(&c, last_sample, &l, NULL);
    double expected = -c.water.density * c.water.gravity * H * A_deck / C33;
    print_message("heave %.9f m, expected %.9f m\n", l.s.eta[2], expected);
    /* The 5 % damped transient has decayed to e^{-0.05 w 400} ~ 1e-8 of the 0.3 m start. */
    assert_true(fabs(l.s.eta[2] - expected) < 1e-6);
}

/* Fig. 6: pushed below still water by a load, the pontoon settles where the exact prism
 * hydrostatics balance it: the deck load (H = depth of the deck) makes the linear restoring
 * exact, and only the columns' waterplane resists below the deck. */
static void test_submerged_equilibrium(void** state) {
    (void)state;
    Case c = make_case(3);
    c.body.excitation = FB_EXCITATION_NONE;
    c.pontoon.column_count = 1;
    c.pontoon.columns[0] = (fbColumn){FB_COLUMN_CIRCLE, 0.0, 0.0, 8.0, 0.0, 0.0};
    c.sim.duration = 100.0;
    c.sim.ramp = 0.0;
    const double rg = c.water.density * c.water.gravity, target = -4.0;
    double Ab = fb_plan_area(&c.pontoon), Ac = PI * 16.0;
    double lift = rg * (Ab * c.pontoon.freeboard + Ac * (-target - c.pontoon.freeboard));
    c.body.load[2] = -lift;
    c.sim.eta0[2] = target; /* start at the exact equilibrium: it must stay there */
    Last l;
    memset(&l, 0, sizeof l);
    run(&c, last_sample, &l, NULL);
    print_message("heave %.12f m, deck 0.5 m under water, H_max %.6f m\n", l.s.eta[2],
                  l.s.deck.H_max);
    assert_true(fabs(l.s.eta[2] - target) < 1e-9);
    assert_true(fabs(l.s.deck.H_max - 0.5) < 1e-9);
    assert_true(l.s.deck.submerged_cells == c.deck.ny);
}

/* The deck's acceleration term resolved in the step against lagging it by a step, at
 * dt = 0.1 s, each against a reference at dt = 0.0125 s: a free-heaving pontoon overtopped. */
typedef struct Track {
    double t[40000];
    double x[40000];
    int n;
} Track;

static void track_sample(const fbSimSample* s, void* ctx) {
    Track* tr = ctx;
    if (tr->n < 40000) {
        tr->t[tr->n] = s->t;
        tr->x[tr->n] = s->deck.Fz;
        tr->n++;
    }
}

static Track tracks[3];

static void run_track(fbDeckCoupling coupling, double dt, Track* tr) {
    Case c = make_case(3);
    c.sim.dt = dt;
    c.sim.output_interval = dt;
    c.sim.duration = 60.0;
    c.sim.deck = coupling;
    regular_wave(&c, 4.4, 6.0);
    tr->n = 0;
    run(&c, track_sample, tr, NULL);
}

static void test_implicit_against_lagged(void** state) {
    (void)state;
    run_track(FB_DECK_IMPLICIT, 0.0125, &tracks[0]);
    run_track(FB_DECK_IMPLICIT, 0.1, &tracks[1]);
    run_track(FB_DECK_LAGGED, 0.1, &tracks[2]);
    /* Compare at the coarse times (every 8th reference sample) over the recorded part. */
    double err[2] = {0.0, 0.0}, peak = 0.0;
    for (int m = 1; m <= 2; ++m) {
        for (int i = 0; i < tracks[m].n; ++i) {
            int j = 8 * i + 7;
            if (j >= tracks[0].n || tracks[m].t[i] < 0.0) {
                continue;
            }
            assert_true(fabs(tracks[0].t[j] - tracks[m].t[i]) < 1e-9);
            err[m - 1] = fmax(err[m - 1], fabs(tracks[m].x[i] - tracks[0].x[j]));
            peak = fmax(peak, fabs(tracks[0].x[j]));
        }
    }
    print_message("largest Fz error at dt 0.1 s: implicit %.3g N, lagged %.3g N (peak %.3g N)\n",
                  err[0], err[1], peak);
    assert_true(peak > 1e5);
    assert_true(err[1] > 2.0 * err[0]);
}

/* The elevation the solver's forcing gives at the cells equals the wave module's own step path
 * at the cells' global positions (a body placed off the origin and turned), within 1e-9 Hs,
 * for an irregular sea whose components lie on the FFT grid. */
static void test_forcing_matches_wave_field(void** state) {
    (void)state;
    Case c = make_case(0);
    c.sim.duration = 200.0;
    c.sim.ramp = 10.0;
    c.sim.position[0] = 120.0;
    c.sim.position[1] = -35.0;
    c.sim.heading = 60.0;
    c.wave.sea.direction = 30.0;
    char msg[256];
    fbWaves* waves = NULL;
    c.wave.ramp = c.sim.ramp;
    assert_int_equal(
        fb_waves_create(&c.wave, 9.81, c.sim.duration, c.sim.ramp, &waves, msg, sizeof msg), FB_OK);
    fbSim* sim = NULL;
    assert_int_equal(fb_sim_create(&c.pontoon, &c.deck, &c.model, &c.water, &c.body, &c.sim, waves,
                                   &sim, msg, sizeof msg),
                     FB_OK);
    const fbCells* cells = fb_deck_cells(fb_sim_deck(sim));
    double x[64], y[64], th = (60.0 - 90.0) * PI / 180.0;
    for (int i = 0; i < cells->count; ++i) {
        x[i] = 120.0 + cells->x[i] * cos(th) - cells->y[i] * sin(th);
        y[i] = -35.0 + cells->x[i] * sin(th) + cells->y[i] * cos(th);
    }
    fbWaveField* field = NULL;
    assert_int_equal(fb_wave_field_create(waves, cells->count, x, y, NULL, FB_WAVE_FIELD_STEP,
                                          &field, msg, sizeof msg),
                     FB_OK);
    fbSimState* st = NULL;
    assert_int_equal(fb_sim_state_create(sim, &st), FB_OK);
    double worst = 0.0, ref[64];
    for (long k = 0; k < 2000; ++k) {
        assert_int_equal(fb_sim_step(sim, st, msg, sizeof msg), FB_OK);
        fbSimSample s;
        fb_sim_sample(sim, st, &s);
        fb_wave_field_elevation(field, s.t, ref);
        const double* z = fb_sim_cell_zeta(st);
        for (int i = 0; i < cells->count; ++i) {
            worst = fmax(worst, fabs(z[i] - ref[i]));
        }
    }
    print_message("largest difference %.3e m (Hs %.2f m)\n", worst, c.wave.sea.hs);
    assert_true(worst < 1e-9 * c.wave.sea.hs);
    fb_sim_state_destroy(st);
    fb_wave_field_destroy(field);
    fb_sim_destroy(sim);
    fb_waves_destroy(waves);
}

/* The WAMIT hemisphere (radius 5 m, 50 m of water) heaving in regular waves with the radiation
 * memory, as the convolution and as the state-space model: steady amplitude and phase against
 * X / (C - w^2 (M + A(w)) + i w B(w)) from the same WAMIT data, within 2 % at three
 * frequencies. */
static void test_wamit_sphere_regular(void** state) {
    (void)state;
    const char* prefix = FB_TEST_DATA_DIR "/wamit/sphere/sphere";
    char msg[512];
    fbWamitData wd;
    if (fb_wamit_load(prefix, 1025.0, 9.81, 1.0, NULL, &wd, msg, sizeof msg) != FB_OK) {
        fail_msg("wamit: %s", msg);
    }
    const double periods[3] = {3.5, 4.5, 6.5};
    const int modes[2] = {FB_MEMORY_CONVOLUTION, FB_MEMORY_STATE_SPACE};
    for (int k = 0; k < 6; ++k) {
        Case c = make_case(3);
        c.pontoon.freeboard = 100.0; /* the deck model stays dry */
        c.body.wamit = &wd;
        c.body.excitation = FB_EXCITATION_WAMIT;
        c.body.radiation_memory = modes[k / 3];
        c.sim.duration = 240.0;
        regular_wave(&c, 0.5, periods[k % 3]);
        c.wave.depth = 50.0;
        Fit f;
        memset(&f, 0, sizeof f);
        f.dof = 2;
        f.w = 2.0 * PI / periods[k % 3];
        f.t_fit = 240.0 - 12.0 * periods[k % 3];
        fbSim* sim = NULL;
        run(&c, fit_sample, &f, &sim);
        double M[36], B[36], C[36], A[36], Bw[36], xr[6], xi[6];
        fb_sim_matrices(sim, M, B, C);
        fbMemoryReport rep;
        assert_non_null(fb_sim_memory(sim, &rep));
        fb_sim_destroy(sim);
        double w = f.w;
        fb_radiation_at(&wd.radiation, w, A, Bw);
        fb_excitation_at(&wd.excitation, w, PI / 2.0, xr, xi);
        double mass = wd.mass;
        double complex X = xr[2] + I * xi[2];
        double complex expected = 0.25 * X / (C[14] - w * w * (mass + A[14]) + I * w * Bw[14]);
        double complex got = fit_amplitude(&f);
        double err = cabs(got - expected) / cabs(expected);
        print_message("sphere T %.1f s, %s: heave %.5f m at %.2f deg (frequency domain %.5f m "
                      "at %.2f deg), error %.2e\n",
                      periods[k % 3], k < 3 ? "convolution" : "state-space", cabs(got),
                      carg(got) * 180 / PI, cabs(expected), carg(expected) * 180 / PI, err);
        assert_true(err < 0.02);
    }
    fb_wamit_free(&wd);
}

/* viscous cfd: a 15 s regular wave whose velocity amplitude at mid-draft gives KC = 1.5 takes
 * the CFD report's added mass and damping interpolated between its KC 1 and KC 2 cases at 15 s
 * (544 t, 64 kN s/m at KC 0.990 x 15 / 14.9 and 561 t, 81 kN s/m at 1.990 x 15 / 14.9). */
static void test_cfd_rule(void** state) {
    (void)state;
    Case c = make_case(2);
    c.body.viscous = FB_VISCOUS_CFD;
    c.sim.duration = 30.0;
    const double T = 15.0, w = 2.0 * PI / T, k = w * w / 9.81;
    double a = 1.5 * 14.9 / T / (w * exp(-k * 2.5));
    regular_wave(&c, 2.0 * a, T);
    char msg[256];
    fbWaves* waves = NULL;
    c.wave.ramp = c.sim.ramp;
    assert_int_equal(
        fb_waves_create(&c.wave, 9.81, c.sim.duration, c.sim.ramp, &waves, msg, sizeof msg), FB_OK);
    fbSim* sim = NULL;
    assert_int_equal(fb_sim_create(&c.pontoon, &c.deck, &c.model, &c.water, &c.body, &c.sim, waves,
                                   &sim, msg, sizeof msg),
                     FB_OK);
    fbCfdChoice ch = fb_sim_cfd_choice(sim);
    double k1 = 0.990 * 15.0 / 14.9, k2 = 1.990 * 15.0 / 14.9, f = (1.5 - k1) / (k2 - k1);
    print_message("KC %.6f, A %.6g kg, B %.6g N s/m (by hand %.6g, %.6g)\n", ch.kc, ch.added_mass,
                  ch.damping, 544e3 + f * 17e3, 64e3 + f * 17e3);
    assert_true(fabs(ch.kc - 1.5) < 1e-9);
    assert_true(fabs(ch.added_mass - (544e3 + f * 17e3)) < 1e-6);
    assert_true(fabs(ch.damping - (64e3 + f * 17e3)) < 1e-6);
    assert_true(ch.table_period == 15.0 && !ch.clamped);
    /* It replaces the sway added mass: M22 = mass + A_cfd. */
    double M[36], B[36], C[36];
    fb_sim_matrices(sim, M, B, C);
    assert_true(fabs(M[7] - (1025.0 * fb_plan_area(&c.pontoon) * 5.0 + ch.added_mass)) < 1e-3);
    assert_true(fabs(B[7] - ch.damping) < 1e-6);
    fb_sim_destroy(sim);
    fb_waves_destroy(waves);
}

/* nu: table-per-component: the elevation at the cells is the wave field filtered by memo
 * Tables 1-2 at each component's period and relative heading (the wave module's own filter on
 * its step path), and the deck model applies alpha only. */
static void test_nu_per_component(void** state) {
    (void)state;
    Case c = make_case(0);
    c.sim.duration = 100.0;
    c.sim.ramp = 10.0;
    c.sim.heading = 75.0;
    c.model.nu_mode = FB_NU_PER_COMPONENT;
    char msg[256];
    fbWaves* waves = NULL;
    c.wave.ramp = c.sim.ramp;
    assert_int_equal(
        fb_waves_create(&c.wave, 9.81, c.sim.duration, c.sim.ramp, &waves, msg, sizeof msg), FB_OK);
    fbSim* sim = NULL;
    assert_int_equal(fb_sim_create(&c.pontoon, &c.deck, &c.model, &c.water, &c.body, &c.sim, waves,
                                   &sim, msg, sizeof msg),
                     FB_OK);
    const fbCells* cells = fb_deck_cells(fb_sim_deck(sim));
    assert_true(fb_deck_cell_nu(fb_sim_deck(sim), 0) == 1.0);
    int J = fb_waves_components(waves).count;
    double* nu = malloc((size_t)cells->count * (size_t)J * sizeof *nu);
    fb_waves_nu_per_component(waves, cells->count, cells->region, 75.0, nu);
    double x[64], y[64], th = (75.0 - 90.0) * PI / 180.0;
    for (int i = 0; i < cells->count; ++i) {
        x[i] = cells->x[i] * cos(th) - cells->y[i] * sin(th);
        y[i] = cells->x[i] * sin(th) + cells->y[i] * cos(th);
    }
    fbWaveField* field = NULL;
    assert_int_equal(fb_wave_field_create(waves, cells->count, x, y, nu, FB_WAVE_FIELD_STEP, &field,
                                          msg, sizeof msg),
                     FB_OK);
    fbSimState* st = NULL;
    assert_int_equal(fb_sim_state_create(sim, &st), FB_OK);
    double worst = 0.0, ref[64];
    for (long k = 0; k < 1000; ++k) {
        assert_int_equal(fb_sim_step(sim, st, msg, sizeof msg), FB_OK);
        fbSimSample smp;
        fb_sim_sample(sim, st, &smp);
        fb_wave_field_elevation(field, smp.t, ref);
        const double* z = fb_sim_cell_zeta(st);
        for (int i = 0; i < cells->count; ++i) {
            worst = fmax(worst, fabs(z[i] - ref[i]));
        }
    }
    print_message("largest difference %.3e m\n", worst);
    assert_true(worst < 1e-9 * c.wave.sea.hs);
    fb_sim_state_destroy(st);
    fb_wave_field_destroy(field);
    free(nu);
    fb_sim_destroy(sim);
    fb_waves_destroy(waves);
}

/* model.deck: swe in the solver: the baseline (no deck loads) is bit-identical to the cell
 * model's, the water on deck balances inflow minus outflow, and water does get on deck. */
/* Steps two models side by side from rest to the end; returns the number of steps whose samples
 * differ in any motion, the incident elevation, H_max or the exceedance (0: equal bit for bit),
 * and the largest |zeta| of the first in *zeta_max. */
static long lockstep_differences(const fbSim* a, const fbSim* b, double* zeta_max) {
    fbSimState* st[2];
    const fbSim* sim[2] = {a, b};
    char msg[512];
    for (int m = 0; m < 2; ++m) {
        assert_int_equal(fb_sim_state_create(sim[m], &st[m]), FB_OK);
    }
    long n = fb_sim_step_count(a), differ = 0;
    assert_int_equal(n, fb_sim_step_count(b));
    *zeta_max = 0.0;
    for (long k = 0; k < n; ++k) {
        fbSimSample x, y;
        for (int m = 0; m < 2; ++m) {
            assert_int_equal(fb_sim_step(sim[m], st[m], msg, sizeof msg), FB_OK);
        }
        fb_sim_sample(a, st[0], &x);
        fb_sim_sample(b, st[1], &y);
        differ += !(memcmp(x.eta, y.eta, sizeof x.eta) == 0 && x.zeta == y.zeta &&
                    x.deck.H_max == y.deck.H_max && x.deck.exceedance == y.deck.exceedance);
        *zeta_max = fmax(*zeta_max, fabs(x.zeta));
    }
    for (int m = 0; m < 2; ++m) {
        fb_sim_state_destroy(st[m]);
    }
    return differ;
}

/* A run's baseline takes the wave-channel table of the model with deck loads (the same
 * amplitudes on the same grid) instead of synthesising its own: it must equal, bit for bit, a
 * model without deck loads made on its own. */
static void test_baseline_shares_channels(void** state) {
    (void)state;
    fbCaseDef def = fb_case_def_default();
    def.sim.duration = 600.0;
    fbCaseDef alone_def = def;
    alone_def.sim.deck = FB_DECK_OFF;
    fbRun *run = NULL, *alone = NULL;
    char msg[512];
    assert_int_equal(fb_run_create(&def, NULL, 1, &run, msg, sizeof msg, NULL, 0), FB_OK);
    assert_int_equal(fb_run_create(&alone_def, NULL, 0, &alone, msg, sizeof msg, NULL, 0), FB_OK);
    double zeta_max;
    long differ = lockstep_differences(fb_run_baseline(run), fb_run_sim(alone), &zeta_max);
    assert_true(zeta_max > 0.1); /* a real sea, not still water */
    assert_int_equal(differ, 0);
    fb_run_destroy(run);
    fb_run_destroy(alone);
}

static void test_swe_in_solver(void** state) {
    (void)state;
    fbCaseDef def[2];
    fbRun* run[2];
    char msg[512];
    for (int m = 0; m < 2; ++m) {
        def[m] = fb_case_def_default();
        def[m].sim.duration = 120.0;
        def[m].model.flow = m ? FB_DECK_SWE : FB_DECK_CELLS;
        def[m].model.swe.dx = 1.0;
        if (fb_run_create(&def[m], NULL, 1, &run[m], msg, sizeof msg, NULL, 0) != FB_OK) {
            fail_msg("run: %s", msg);
        }
    }
    /* The baselines, step by step. */
    double zeta_max;
    assert_int_equal(
        lockstep_differences(fb_run_baseline(run[0]), fb_run_baseline(run[1]), &zeta_max), 0);
    long n = fb_sim_step_count(fb_run_baseline(run[0]));
    /* The shallow-water run: water on deck, and its balance. */
    const fbSim* sim = fb_run_sim(run[1]);
    fbSimState* s = NULL;
    assert_int_equal(fb_sim_state_create(sim, &s), FB_OK);
    double wet = 0.0;
    for (long k = 0; k < n; ++k) {
        assert_int_equal(fb_sim_step(sim, s, msg, sizeof msg), FB_OK);
        fbSimSample smp;
        fb_sim_sample(sim, s, &smp);
        wet = fmax(wet, smp.deck.mass);
    }
    double water, in, out;
    assert_int_equal(fb_sim_deck_flow(sim, s, &water, &in, &out), 1);
    print_message(
        "largest water on deck %.4g kg; inflow %.6g kg, outflow %.6g kg, on deck %.6g kg, "
        "balance %.2e\n",
        wet, in, out, water, (in - out - water) / in);
    assert_true(wet > 0.0 && in > 0.0);
    assert_true(fabs(in - out - water) <= 1e-10 * in);
    fb_sim_state_destroy(s);
    fb_run_destroy(run[0]);
    fb_run_destroy(run[1]);
}

/* The run's parameters are checked by field and value, with the case schema's ranges (range.h):
 * each bad value is refused naming the field, the value and the interval. */
static void test_parameters_by_field(void** state) {
    (void)state;
    const struct {
        const char* field;
        double value;
        const char* expect;
    } bad[] = {{"duration", -1.0, "duration = -1: must be in (0, inf) s"},
               {"rho_inf", 2.0, "rho_inf = 2: must be in [0, 1]"},
               {"tolerance", 1.0, "tolerance = 1: must be in (0, 1)"},
               {"max_iterations", 1001.0, "max_iterations = 1001: must be in [1, 1000]"},
               {"current_speed", 11.0, "current_speed = 11: must be in [0, 10] m/s"},
               {"dt", 2000.0, "dt = 2000: must be at most the duration (1000 s)"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        Case c = make_case(3);
        c.sim.duration = 1000.0;
        if (strcmp(bad[i].field, "duration") == 0) {
            c.sim.duration = bad[i].value;
        } else if (strcmp(bad[i].field, "rho_inf") == 0) {
            c.sim.rho_inf = bad[i].value;
        } else if (strcmp(bad[i].field, "tolerance") == 0) {
            c.sim.tolerance = bad[i].value;
        } else if (strcmp(bad[i].field, "max_iterations") == 0) {
            c.sim.max_iterations = (int)bad[i].value;
        } else if (strcmp(bad[i].field, "current_speed") == 0) {
            c.sim.current_speed = bad[i].value;
        } else {
            c.sim.dt = bad[i].value;
        }
        char msg[256] = "";
        fbSim* sim = NULL;
        assert_int_equal(fb_sim_create(&c.pontoon, &c.deck, &c.model, &c.water, &c.body, &c.sim,
                                       NULL, &sim, msg, sizeof msg),
                         FB_ERR_INVALID);
        assert_null(sim);
        assert_string_equal(msg, bad[i].expect);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parameters_by_field),
        cmocka_unit_test(test_free_decay_heave),
        cmocka_unit_test(test_free_decay_roll),
        cmocka_unit_test(test_regular_wave_steady_state),
        cmocka_unit_test(test_second_order),
        cmocka_unit_test(test_held_pontoon_deck_loads),
        cmocka_unit_test(test_constant_layer_shift),
        cmocka_unit_test(test_submerged_equilibrium),
        cmocka_unit_test(test_implicit_against_lagged),
        cmocka_unit_test(test_forcing_matches_wave_field),
        cmocka_unit_test(test_wamit_sphere_regular),
        cmocka_unit_test(test_cfd_rule),
        cmocka_unit_test(test_nu_per_component),
        cmocka_unit_test(test_baseline_shares_channels),
        cmocka_unit_test(test_swe_in_solver),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
