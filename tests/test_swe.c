/* The shallow-water deck model: exact solutions (Ritter, Stoker, a linear seiche), the lake at
 * rest on a tilted, accelerating deck, Greco's edge inflow, mass conservation, the loads against
 * the cell model, and the functional step. Each check states its tolerance; the figures quoted
 * in docs/theory.md are printed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/deck.h>
#include <freeboard/swe.h>

#define PI 3.14159265358979323846
#define G 9.81

/* Builds a model; fails the test with the library's message. */
static fbSwe* build(const fbPontoonDef* p, const fbSweDef* d) {
    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    fbSwe* s = NULL;
    char msg[256] = "";
    if (fb_swe_create(p, d, &m, &w, &s, msg, sizeof msg) != FB_OK) {
        fail_msg("fb_swe_create: %s", msg);
    }
    return s;
}

/* L1 error [m^2] of the 1-D dam break against the exact solution at time t. */
static double dambreak_l1(double h0, double h1, double length, double dx, double t,
                          fbSweReconstruction rec, fbSweScheme scheme, double* gate_h,
                          double* gate_u) {
    fbSweDef d = fb_swe_def_default();
    d.reconstruction = rec;
    d.scheme = scheme;
    int n = 0;
    double *x = NULL, *h = NULL, *u = NULL;
    char msg[256];
    assert_int_equal(fb_swe_dambreak(h0, h1, length, dx, t, G, &d, &n, &x, &h, &u, msg, sizeof msg),
                     FB_OK);
    double e = 0.0, cell = length / n;
    for (int i = 0; i < n; ++i) {
        e += fabs(h[i] - fb_swe_stoker(h0, h1, x[i], t, G, NULL)) * cell;
    }
    /* The gate x = 0 is the face between cells n/2 - 1 and n/2. */
    if (gate_h) {
        *gate_h = 0.5 * (h[n / 2 - 1] + h[n / 2]);
    }
    if (gate_u) {
        *gate_u = 0.5 * (u[n / 2 - 1] + u[n / 2]);
    }
    free(x);
    free(h);
    free(u);
    return e;
}

/* Ritter: the gate state 4/9 h0 and 2/3 c0, the front at 2 c0 t, the parabolic profile, and
 * L1 errors falling at the scheme's order for this solution (1: a kink at the rarefaction head
 * and a velocity jump at the dry front), the first-order scheme's slower. */
static void test_ritter(void** state) {
    (void)state;
    const double h0 = 1.0, L = 40.0, t = 2.0, c0 = sqrt(G * h0);
    double dxs[3] = {0.1, 0.05, 0.025}, e2[3], e1[3], eh[3], gh = 0.0, gu = 0.0;
    for (int k = 0; k < 3; ++k) {
        eh[k] = dambreak_l1(h0, 0.0, L, dxs[k], t, FB_SWE_MUSCL_MINMOD, FB_SWE_HEUN, NULL, NULL);
        e2[k] = dambreak_l1(h0, 0.0, L, dxs[k], t, FB_SWE_MUSCL_MINMOD, FB_SWE_HANCOCK, &gh, &gu);
        e1[k] = dambreak_l1(h0, 0.0, L, dxs[k], t, FB_SWE_FIRST_ORDER, FB_SWE_HANCOCK, NULL, NULL);
    }
    double p2 = log2(e2[1] / e2[2]), p1 = log2(e1[1] / e1[2]), ph = log2(eh[1] / eh[2]);
    printf("ritter: L1 %.3e %.3e %.3e m^2 (order %.2f); first order %.3e %.3e %.3e (order %.2f); "
           "Heun %.3e %.3e %.3e (order %.2f); gate h %.5f u %.4f at dx %.3f\n",
           e2[0], e2[1], e2[2], p2, e1[0], e1[1], e1[2], p1, eh[0], eh[1], eh[2], ph, gh, gu,
           dxs[2]);
    /* Gate: within 0.2 % of 4/9 h0 and 1 % of 2/3 c0 at dx = 0.025 m. */
    assert_true(fabs(gh - 4.0 / 9.0 * h0) < 2e-3 * h0);
    assert_true(fabs(gu - 2.0 / 3.0 * c0) < 1e-2 * c0);
    /* Order: at least 0.9 for the second-order scheme, above the first-order scheme's, whose
     * error is at least 4 times larger at 0.025 m. */
    assert_true(p2 > 0.9);
    assert_true(ph > 0.9);
    assert_true(p2 > p1);
    assert_true(e1[2] > 4.0 * e2[2]);
    assert_true(e2[2] < 1.5e-2); /* 0.03 % of the 40 m^2 of water */

    /* Front and profile: the last cell deeper than 1e-3 h0 against where Ritter's depth is
     * 1e-3 h0 (2 c0 t less sqrt(9 g 1e-3 h0) t): the lag falls with dx and is below 5 % at
     * dx = 0.025 m; the parabola is matched within 1 % of h0 over the inner fan |x| < 0.9 c0 t. */
    fbSweDef d = fb_swe_def_default();
    double front_exact = (2.0 * c0 - sqrt(9.0 * G * 1e-3 * h0)) * t, lag[3], fan_err = 0.0;
    int n;
    double *x, *h, *u;
    char msg[256];
    for (int k = 0; k < 3; ++k) {
        assert_int_equal(
            fb_swe_dambreak(h0, 0.0, L, dxs[k], t, G, &d, &n, &x, &h, &u, msg, sizeof msg), FB_OK);
        double front = -INFINITY;
        for (int i = 0; i < n; ++i) {
            if (h[i] > 1e-3 * h0) {
                front = x[i];
            }
            if (k == 2 && fabs(x[i]) < 0.9 * c0 * t) {
                double e = fabs(h[i] - fb_swe_ritter(h0, x[i], t, G, NULL));
                fan_err = e > fan_err ? e : fan_err;
            }
        }
        lag[k] = (front_exact - front) / front_exact;
        free(x);
        free(h);
        free(u);
    }
    printf("ritter: front lag (h > 1e-3 h0) %.2f %% %.2f %% %.2f %% of %.3f m (2 c0 t = %.3f m); "
           "fan max error %.2e m\n",
           100 * lag[0], 100 * lag[1], 100 * lag[2], front_exact, 2.0 * c0 * t, fan_err);
    assert_true(lag[2] < lag[1] && lag[1] < lag[0]);
    assert_true(fabs(lag[2]) < 0.05);
    assert_true(fan_err < 1e-2 * h0);
}

/* Stoker (wet bed h1 = 0.1 h0): L1 errors fall (order >= 0.8, a bore), the middle state within
 * 1 % at dx = 0.025 m; the exact middle state satisfies the bore's jump conditions. */
static void test_stoker(void** state) {
    (void)state;
    const double h0 = 1.0, h1 = 0.1, L = 40.0, t = 2.0;
    double dxs[3] = {0.1, 0.05, 0.025}, e[3], eh[3];
    for (int k = 0; k < 3; ++k) {
        e[k] = dambreak_l1(h0, h1, L, dxs[k], t, FB_SWE_MUSCL_MINMOD, FB_SWE_HANCOCK, NULL, NULL);
        eh[k] = dambreak_l1(h0, h1, L, dxs[k], t, FB_SWE_MUSCL_MINMOD, FB_SWE_HEUN, NULL, NULL);
    }
    double p = log2(e[1] / e[2]), ph = log2(eh[1] / eh[2]);

    /* The exact middle state: Riemann invariant from the reservoir and Rankine-Hugoniot. */
    double um, hm = fb_swe_stoker(h0, h1, 0.5 * sqrt(G * h0) * t, t, G, &um);
    double S = hm * um / (hm - h1);
    double rh = hm * um * um + 0.5 * G * hm * hm - 0.5 * G * h1 * h1 - S * hm * um;
    double inv = um + 2.0 * sqrt(G * hm) - 2.0 * sqrt(G * h0);
    assert_true(fabs(rh) < 1e-12);
    assert_true(fabs(inv) < 1e-12);

    /* The numerical middle state. */
    fbSweDef d = fb_swe_def_default();
    int n;
    double *x, *h, *u;
    char msg[256];
    assert_int_equal(fb_swe_dambreak(h0, h1, L, 0.025, t, G, &d, &n, &x, &h, &u, msg, sizeof msg),
                     FB_OK);
    double xm = 0.5 * ((um - sqrt(G * hm)) * t + S * t); /* between fan tail and bore */
    int im = (int)((xm + 0.5 * L) / (L / n));
    printf("stoker: L1 %.3e %.3e %.3e m^2 (order %.2f; Heun %.3e %.3e %.3e, order %.2f); middle "
           "h %.5f (exact %.5f) u %.4f (%.4f), bore speed %.4f m/s\n",
           e[0], e[1], e[2], p, eh[0], eh[1], eh[2], ph, h[im], hm, u[im], um, S);
    assert_true(p > 0.8);
    assert_true(ph > 0.8);
    assert_true(fabs(h[im] - hm) < 1e-2 * hm);
    assert_true(fabs(u[im] - um) < 1e-2 * um);
    free(x);
    free(h);
    free(u);
}

/* A linear seiche in a closed channel (smooth flow): the scheme's second order, 1.9 or better,
 * with either time stepping (MUSCL-Hancock, the default, and Heun), and the first-order
 * scheme's first. */
static void test_seiche_order(void** state) {
    (void)state;
    const double H = 0.5, eps = 1e-5, Lc = 20.0, k = PI / Lc, om = k * sqrt(G * H);
    double e[3][3];
    for (int r = 0; r < 3; ++r) {
        for (int q = 0; q < 3; ++q) {
            double dx = 0.5 / (1 << q);
            fbPontoonDef p = fb_pontoon_def_default();
            p.shape = FB_SHAPE_RECTANGLE;
            p.length = Lc;
            p.beam = 2.0 * dx;
            fbSweDef d = fb_swe_def_default();
            d.dx = dx;
            d.edge = FB_SWE_EDGE_WALL;
            d.reconstruction = r == 1 ? FB_SWE_FIRST_ORDER : FB_SWE_MUSCL_MINMOD;
            d.scheme = r == 2 ? FB_SWE_HEUN : FB_SWE_HANCOCK;
            fbSwe* s = build(&p, &d);
            const fbCells* c = fb_swe_cells(s);
            double* h = malloc((size_t)c->count * sizeof *h);
            for (int i = 0; i < c->count; ++i) {
                h[i] = H + eps * sin(k * c->y[i]);
            }
            fbSweState* st = fb_swe_state_create(s);
            fb_swe_state_set(s, st, h, NULL, NULL);
            fbDeckInput in = {NULL, {0, 0, 0}, {0, 0, 0}};
            assert_int_equal(fb_swe_advance(s, st, 2.0 * PI / om, &in, NULL, st), FB_OK);
            fb_swe_state_get(s, st, h, NULL, NULL);
            double err = 0.0;
            for (int i = 0; i < c->count; ++i) {
                err += fabs(h[i] - (H + eps * sin(k * c->y[i]))) * c->deck_area[i];
            }
            e[r][q] = err / (eps * c->deck_total);
            free(h);
            fb_swe_state_destroy(st);
            fb_swe_destroy(s);
        }
    }
    double p2 = log2(e[0][1] / e[0][2]), p1 = log2(e[1][1] / e[1][2]);
    double ph = log2(e[2][1] / e[2][2]);
    printf("seiche: relative L1 after one period %.3e %.3e %.3e (order %.2f); first order %.3e "
           "%.3e %.3e (order %.2f); Heun %.3e %.3e %.3e (order %.2f)\n",
           e[0][0], e[0][1], e[0][2], p2, e[1][0], e[1][1], e[1][2], p1, e[2][0], e[2][1], e[2][2],
           ph);
    assert_true(p2 > 1.9);
    assert_true(ph > 1.9);
    assert_true(p1 > 0.8 && p1 < 1.3);
}

/* Lake at rest on a tilted (roll 0.02, pitch -0.01 rad), accelerating (heave 1.5, surge 0.3,
 * sway -0.2 m/s^2) deck with two columns, a shoreline and closed edges: after 20 s velocities
 * stay below 1e-12 m/s and depths within 1e-12 m of the equilibrium; mass exact to 1e-14. */
static void test_lake_at_rest(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    p.column_count = 2;
    p.columns[0].shape = FB_COLUMN_CIRCLE;
    p.columns[0].x = 0.3;
    p.columns[0].y = 5.1;
    p.columns[0].diameter = 8.0;
    p.columns[1].shape = FB_COLUMN_RECTANGLE;
    p.columns[1].x = -2.0;
    p.columns[1].y = -12.3;
    p.columns[1].width = 4.1;
    p.columns[1].length = 3.3;
    fbSweDef d = fb_swe_def_default();
    d.edge = FB_SWE_EDGE_WALL;
    fbSwe* s = build(&p, &d);
    const fbCells* c = fb_swe_cells(s);

    /* The equilibrium surface: h + b = C with the virtual bed b = -(f . r) / (g + zdd). */
    const double eta4 = 0.02, eta5 = -0.01, acc3 = 1.5, ax = 0.3, ay = -0.2, C = 0.25;
    double fx = G * eta5 - ax, fy = -G * eta4 - ay, gd = G + acc3;
    double *h = malloc((size_t)c->count * sizeof *h), *he = malloc((size_t)c->count * sizeof *he);
    double *u = malloc((size_t)c->count * sizeof *u), *v = malloc((size_t)c->count * sizeof *v);
    int dry = 0;
    for (int i = 0; i < c->count; ++i) {
        double b = (fx * c->x[i] + fy * c->y[i]) / -gd;
        he[i] = h[i] = C - b > 0.0 ? C - b : 0.0;
        dry += C - b <= 0.0;
    }
    assert_true(dry > 10); /* there is a shoreline */
    fbSweState* st = fb_swe_state_create(s);
    fb_swe_state_set(s, st, h, NULL, NULL);
    double W0, W;
    fb_swe_state_mass(s, st, &W0, NULL, NULL);
    fbDeckInput in = {NULL, {0.0, eta4, eta5}, {acc3, 0.0, 0.0}};
    fbSweInput ex = {ax, ay};
    for (int n = 0; n < 200; ++n) {
        assert_int_equal(fb_swe_advance_ex(s, st, 0.1, &in, &ex, NULL, st), FB_OK);
    }
    fb_swe_state_get(s, st, h, u, v);
    fb_swe_state_mass(s, st, &W, NULL, NULL);
    double umax = 0.0, dh = 0.0;
    for (int i = 0; i < c->count; ++i) {
        if (h[i] > 0.0 || he[i] > 0.0) {
            double sp = hypot(u[i], v[i]);
            umax = sp > umax ? sp : umax;
            double e = fabs(h[i] - he[i]);
            dh = e > dh && c->deck_area[i] >= d.phi_min * c->cell_dx * c->cell_dy ? e : dh;
        }
    }
    printf("lake at rest: max |u| %.2e m/s, max depth change %.2e m, mass change %.1e relative\n",
           umax, dh, (W - W0) / W0);
    assert_true(umax < 1e-12);
    assert_true(dh < 1e-12);
    assert_true(fabs(W - W0) <= 1e-14 * W0);
    free(h);
    free(he);
    free(u);
    free(v);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
}

/* Lake at rest through the open edge: the pontoon heaved down 3.8 m and rolled 0.005 rad in
 * still water, its deck flooded to the outside level (0.3 - 0.005 y m): after 20 s velocities
 * stay below 1e-12 m/s and the water crossing the edge below 1e-9 of the water on deck. */
static void test_flooded_at_rest(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    fbSwe* s = build(&p, &d);
    const fbCells* c = fb_swe_cells(s);
    const double eta3 = -3.8, eta4 = 0.005;
    double *h = malloc((size_t)c->count * sizeof *h), *u = malloc((size_t)c->count * sizeof *u);
    double* v = malloc((size_t)c->count * sizeof *v);
    for (int i = 0; i < c->count; ++i) {
        h[i] = -(eta3 + c->y[i] * eta4) - p.freeboard;
    }
    int np = fb_swe_probe_count(s);
    double* zeta = calloc((size_t)np, sizeof *zeta);
    fbSweState* st = fb_swe_state_create(s);
    fb_swe_state_set(s, st, h, NULL, NULL);
    double W0, W, I, O;
    fb_swe_state_mass(s, st, &W0, NULL, NULL);
    fbDeckInput in = {zeta, {eta3, eta4, 0.0}, {0.0, 0.0, 0.0}};
    for (int n = 0; n < 200; ++n) {
        assert_int_equal(fb_swe_advance(s, st, 0.1, &in, NULL, st), FB_OK);
    }
    fb_swe_state_get(s, st, h, u, v);
    fb_swe_state_mass(s, st, &W, &I, &O);
    double umax = 0.0;
    for (int i = 0; i < c->count; ++i) {
        double sp = hypot(u[i], v[i]);
        umax = sp > umax ? sp : umax;
    }
    printf("flooded deck at rest: max |u| %.2e m/s, inflow %.2e kg, outflow %.2e kg of %.4e kg\n",
           umax, I, O, W0);
    assert_true(umax < 1e-12);
    assert_true(I < 1e-9 * W0 && O < 1e-9 * W0);
    assert_true(fabs(W - W0) < 1e-12 * W0);
    free(h);
    free(u);
    free(v);
    free(zeta);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
}

/* Greco's edge: a dry rectangular deck under a uniform outside level H = 0.5 m above the edge
 * takes in Ritter's gate discharge 8/27 sqrt(g) H^1.5 per metre of edge (within 2 % over the
 * first 0.3 s); the edge apertures of a grid-aligned rectangle sum to its perimeter. */
static void test_edge_inflow(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    p.shape = FB_SHAPE_RECTANGLE;
    p.length = 20.0;
    p.beam = 10.0;
    fbSweDef d = fb_swe_def_default();
    d.dx = 0.1;
    fbSwe* s = build(&p, &d);
    assert_true(fabs(fb_swe_edge_length(s) - 60.0) < 1e-9);
    int np = fb_swe_probe_count(s);
    assert_int_equal(np, 600);
    const double H = 0.5, an = 1.2 * 1.8;
    double* zeta = malloc((size_t)np * sizeof *zeta);
    for (int k = 0; k < np; ++k) {
        zeta[k] = (p.freeboard + H) / an;
    }
    fbSweState* st = fb_swe_state_create(s);
    fbDeckInput in = {zeta, {0, 0, 0}, {0, 0, 0}};
    for (int n = 0; n < 3; ++n) {
        assert_int_equal(fb_swe_advance(s, st, 0.1, &in, NULL, st), FB_OK);
    }
    double W, I, O;
    fb_swe_state_mass(s, st, &W, &I, &O);
    double expect = 1025.0 * 8.0 / 27.0 * sqrt(G) * pow(H, 1.5) * 60.0 * 0.3;
    printf("edge inflow: %.1f kg in 0.3 s, Ritter's gate discharge %.1f kg (ratio %.4f)\n", I,
           expect, I / expect);
    assert_true(fabs(I / expect - 1.0) < 0.02);
    assert_true(O == 0.0);
    free(zeta);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
}

/* A regular wave a cos(w t - k y) along the long axis, or a single crest of it. */
static double wave(double a, double t, double y, int single) {
    const double om = 2.0 * PI / 5.2, k = om * om / G;
    double th = om * t - k * y;
    if (single && fabs(th) >= PI) {
        return -a;
    }
    return a * cos(th);
}

/* Mass over a long overtopping run on a moving pontoon (heave, roll and pitch with their
 * accelerations, surge and sway accelerations): on-deck change = inflow - outflow within
 * 1e-10 of the inflow, over 600 s at dx = 1 m. */
static void test_mass_long_run(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    p.column_count = 1;
    p.columns[0].shape = FB_COLUMN_CIRCLE;
    p.columns[0].diameter = 6.0;
    fbSweDef d = fb_swe_def_default();
    d.dx = 1.0;
    fbSwe* s = build(&p, &d);
    int np = fb_swe_probe_count(s);
    double *px = malloc((size_t)np * sizeof *px), *py = malloc((size_t)np * sizeof *py);
    double* zeta = malloc((size_t)np * sizeof *zeta);
    fb_swe_probes(s, px, py);
    fbSweState* st = fb_swe_state_create(s);
    const double dt = 0.1, wm = 2.0 * PI / 7.0;
    for (int n = 1; n <= 6000; ++n) {
        double t = n * dt;
        for (int k = 0; k < np; ++k) {
            zeta[k] = wave(1.9 + 0.3 * sin(0.05 * t), t, py[k], 0);
        }
        double c = cos(wm * t), sn = sin(wm * t);
        fbDeckInput in = {zeta, {0.3 * c, 0.01 * sn, 0.005 * c}, {0, 0, 0}};
        in.acc[0] = -wm * wm * in.eta[0];
        in.acc[1] = -wm * wm * in.eta[1];
        in.acc[2] = -wm * wm * in.eta[2];
        fbSweInput ex = {0.2 * sn, -0.1 * c};
        assert_int_equal(fb_swe_advance_ex(s, st, dt, &in, &ex, NULL, st), FB_OK);
    }
    double W, I, O;
    fb_swe_state_mass(s, st, &W, &I, &O);
    double bal = (W - (I - O)) / I;
    printf("mass: 600 s, inflow %.6e kg, outflow %.6e kg, on deck %.6e kg, balance %.2e relative\n",
           I, O, W, bal);
    assert_true(I > 1e5 && O > 1e5);
    assert_true(fabs(bal) < 1e-10);
    free(px);
    free(py);
    free(zeta);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
}

/* Largest downward Fz [N] and its time over a run of the shallow-water model and the cell model
 * (memo strips and the same grid) on the same elevations. */
typedef struct Peaks {
    double swe, swe_t, strips, strips_t, grid, grid_t;
} Peaks;

static Peaks compare_run(double a, int single, double t0, double t1, double from) {
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    fbSwe* s = build(&p, &d);
    const fbCells* c = fb_swe_cells(s);
    fbDeckDef strips = fb_deck_def_default(), grid = {1, c->nx, c->ny, FB_AREA_EXACT};
    fbDeck *ds = NULL, *dg = NULL;
    char msg[256];
    assert_int_equal(fb_deck_create(&p, &strips, &m, &w, &ds, msg, sizeof msg), FB_OK);
    assert_int_equal(fb_deck_create(&p, &grid, &m, &w, &dg, msg, sizeof msg), FB_OK);
    const fbCells* cs = fb_deck_cells(ds);
    const fbCells* cg = fb_deck_cells(dg);
    int np = fb_swe_probe_count(s);
    double *px = malloc((size_t)np * sizeof *px), *py = malloc((size_t)np * sizeof *py);
    double* zp = malloc((size_t)np * sizeof *zp);
    double* zs = malloc((size_t)cs->count * sizeof *zs);
    double* zg = malloc((size_t)cg->count * sizeof *zg);
    fb_swe_probes(s, px, py);
    fbSweState* st = fb_swe_state_create(s);
    Peaks pk = {0, 0, 0, 0, 0, 0};
    const double dt = 0.05;
    for (int n = 1; t0 + n * dt <= t1 + 1e-9; ++n) {
        double t = t0 + n * dt;
        for (int i = 0; i < np; ++i) {
            zp[i] = wave(a, t, py[i], single);
        }
        for (int i = 0; i < cs->count; ++i) {
            zs[i] = wave(a, t, cs->y[i], single);
        }
        for (int i = 0; i < cg->count; ++i) {
            zg[i] = wave(a, t, cg->y[i], single);
        }
        fbDeckInput in = {zp, {0, 0, 0}, {0, 0, 0}};
        fbDeckLoads L, Ls, Lg;
        assert_int_equal(fb_swe_advance(s, st, dt, &in, &L, st), FB_OK);
        in.zeta = zs;
        fb_deck_loads(ds, &in, &Ls, NULL, NULL);
        in.zeta = zg;
        fb_deck_loads(dg, &in, &Lg, NULL, NULL);
        if (t < from) {
            continue;
        }
        if (-L.Fz > pk.swe) {
            pk.swe = -L.Fz;
            pk.swe_t = t;
        }
        if (-Ls.Fz > pk.strips) {
            pk.strips = -Ls.Fz;
            pk.strips_t = t;
        }
        if (-Lg.Fz > pk.grid) {
            pk.grid = -Lg.Fz;
            pk.grid_t = t;
        }
    }
    free(px);
    free(py);
    free(zp);
    free(zs);
    free(zg);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
    fb_deck_destroy(ds);
    fb_deck_destroy(dg);
    return pk;
}

/* The fixed default pontoon (alpha nu 2.16, freeboard 3.5 m) in 5.2 s waves of amplitude 2 m
 * along the long axis. One crest passing: the shallow-water peak is at most 0.7 of the cell
 * model's (grid and strips) and comes at least 2 s later. Regular waves (12 to 20 periods):
 * the deck keeps water between crests, so the shallow-water peak exceeds the cell model's
 * (recorded within 10 % of 1.63 MN; the cell model's peaks 1.33 MN strips, 1.27 MN grid). */
static void test_against_cell_model(void** state) {
    (void)state;
    const double om = 2.0 * PI / 5.2, k = om * om / G, T = 5.2;
    double t0 = (-3.2 - k * 27.0) / om, t1 = (3.2 + k * 27.0) / om + 15.0;
    Peaks one = compare_run(2.0, 1, t0, t1, t0);
    printf("single crest a = 2 m: SWE %.1f kN at %.2f s; cells: strips %.1f kN at %.2f s, grid "
           "%.1f kN at %.2f s\n",
           one.swe / 1e3, one.swe_t, one.strips / 1e3, one.strips_t, one.grid / 1e3, one.grid_t);
    assert_true(one.swe < 0.7 * one.grid && one.swe < 0.7 * one.strips);
    assert_true(one.swe_t > one.grid_t + 2.0 && one.swe_t > one.strips_t + 2.0);

    Peaks reg = compare_run(2.0, 0, -0.5 * T, 20.0 * T, 12.0 * T);
    printf("regular a = 2 m, periods 12-20: SWE %.1f kN (phase %.2f s); cells: strips %.1f kN "
           "(phase %.2f s), grid %.1f kN (phase %.2f s)\n",
           reg.swe / 1e3, fmod(reg.swe_t, T), reg.strips / 1e3, fmod(reg.strips_t, T),
           reg.grid / 1e3, fmod(reg.grid_t, T));
    assert_true(fabs(reg.swe / 1.63e6 - 1.0) < 0.1);
    assert_true(reg.swe > reg.grid);
}

/* A uniform layer at rest on a closed deck: Fz = -rho (g + zdd) h A, the cell model's load for
 * the same exceedance (1e-12), inertia = the water's mass, the heave tangent zero and the roll
 * tangent the free-surface stiffness rho g sum A (y - ybar)^2 > 0. */
static void test_uniform_layer(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    d.edge = FB_SWE_EDGE_WALL;
    fbSwe* s = build(&p, &d);
    const fbCells* c = fb_swe_cells(s);
    const double H = 0.3, acc3 = 0.7;
    double* h = malloc((size_t)c->count * sizeof *h);
    for (int i = 0; i < c->count; ++i) {
        h[i] = H;
    }
    fbSweState* st = fb_swe_state_create(s);
    fb_swe_state_set(s, st, h, NULL, NULL);
    fbDeckInput in = {NULL, {0, 0, 0}, {acc3, 0, 0}};
    fbDeckLoads L;
    assert_int_equal(fb_swe_advance(s, st, 1.0, &in, &L, st), FB_OK);

    /* The cell model on the same grid with alpha nu zeta - s0 = H. */
    fbDeckDef grid = {1, c->nx, c->ny, FB_AREA_EXACT};
    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    fbDeck* deck = NULL;
    char msg[256];
    assert_int_equal(fb_deck_create(&p, &grid, &m, &w, &deck, msg, sizeof msg), FB_OK);
    double* zeta = malloc((size_t)c->count * sizeof *zeta);
    for (int i = 0; i < c->count; ++i) {
        zeta[i] = (p.freeboard + H) / (m.alpha * m.nu);
    }
    fbDeckInput ic = {zeta, {0, 0, 0}, {acc3, 0, 0}};
    fbDeckLoads Lc;
    fb_deck_loads(deck, &ic, &Lc, NULL, NULL);
    double A = fb_swe_deck_area(s);
    printf("uniform layer: Fz %.6e N (cell model %.6e N), deck area %.4f m^2 (cells %.4f), K44 "
           "%.4e N m\n",
           L.Fz, Lc.Fz, A, c->deck_total, L.tangent[1][1]);
    assert_true(fabs(A - c->deck_total) < 1e-9 * A);
    assert_true(fabs(L.Fz + 1025.0 * (G + acc3) * H * A) < 1e-10 * fabs(L.Fz));
    assert_true(fabs(L.Fz - Lc.Fz) < 1e-10 * fabs(L.Fz));
    assert_true(fabs(L.inertia[0][0] - L.mass) < 1e-12 * L.mass);
    assert_true(fabs(L.mass - 1025.0 * H * A) < 1e-10 * L.mass);
    assert_true(L.tangent[0][0] == 0.0 && L.tangent[0][1] == 0.0);
    assert_true(L.tangent[1][1] > 0.0 && L.tangent[2][2] > 0.0);
    assert_true(fabs(L.H_max - H) < 1e-12);
    assert_int_equal(L.wet_cells, fb_swe_fluid_cells(s));
    free(h);
    free(zeta);
    fb_deck_destroy(deck);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
}

/* The geometry-only outputs (restoring correction of eq. 12, its tangent, deck clearance and the
 * counts) equal the cell model's on the same grid, exactly, for a motion that lifts part of the
 * bottom out of the water and puts part of the deck under it. */
static void test_geometry_terms(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    fbSwe* s = build(&p, &d);
    const fbCells* c = fb_swe_cells(s);
    fbDeckDef grid = {1, c->nx, c->ny, FB_AREA_EXACT};
    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    fbDeck* deck = NULL;
    char msg[256];
    assert_int_equal(fb_deck_create(&p, &grid, &m, &w, &deck, msg, sizeof msg), FB_OK);
    int np = fb_swe_probe_count(s);
    double* zp = calloc((size_t)np, sizeof *zp);
    double* zc = calloc((size_t)c->count, sizeof *zc);
    fbSweState* st = fb_swe_state_create(s);
    fbDeckInput in = {zp, {1.0, 0.25, -0.02}, {0.1, 0.01, 0.0}};
    fbDeckLoads L, Lc;
    fb_swe_loads(s, st, &in, &L);
    in.zeta = zc;
    fb_deck_loads(deck, &in, &Lc, NULL, NULL);
    assert_true(L.emerged_cells > 0 && L.submerged_cells > 0);
    assert_true(L.dFz == Lc.dFz && L.dMx == Lc.dMx && L.dMy == Lc.dMy);
    assert_true(L.clearance_min == Lc.clearance_min);
    assert_int_equal(L.emerged_cells, Lc.emerged_cells);
    assert_int_equal(L.submerged_cells, Lc.submerged_cells);
    assert_memory_equal(L.corr_tangent, Lc.corr_tangent, sizeof L.corr_tangent);
    free(zp);
    free(zc);
    fb_deck_destroy(deck);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
}

/* The deck falling faster than gravity: wet cells carry no load and are counted, the flow
 * equations run on the floored gravity, values stay finite, mass is kept. */
static void test_free_fall(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    d.edge = FB_SWE_EDGE_WALL;
    fbSwe* s = build(&p, &d);
    const fbCells* c = fb_swe_cells(s);
    double* h = malloc((size_t)c->count * sizeof *h);
    for (int i = 0; i < c->count; ++i) {
        h[i] = 0.2 + 0.01 * c->y[i];
    }
    fbSweState* st = fb_swe_state_create(s);
    fb_swe_state_set(s, st, h, NULL, NULL);
    double W0, W;
    fb_swe_state_mass(s, st, &W0, NULL, NULL);
    fbDeckInput in = {NULL, {0, 0.01, 0}, {-12.0, 0, 0}};
    fbDeckLoads L;
    for (int n = 0; n < 10; ++n) {
        assert_int_equal(fb_swe_advance(s, st, 0.05, &in, &L, st), FB_OK);
    }
    long floored = 0;
    fb_swe_state_counters(st, NULL, NULL, &floored, NULL);
    fb_swe_state_mass(s, st, &W, NULL, NULL);
    assert_true(L.Fz == 0.0);
    assert_int_equal(L.cut_cells, L.wet_cells);
    assert_true(L.wet_cells > 0 && floored > 0);
    assert_true(fabs(W - W0) < 1e-12 * W0);
    free(h);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
}

/* The step is a function: advancing the same state twice gives the same numbers, `from` is
 * untouched, and advancing in place equals advancing into another state. */
static void test_functional_step(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    d.dx = 1.0;
    fbSwe* s = build(&p, &d);
    int np = fb_swe_probe_count(s);
    double *px = malloc((size_t)np * sizeof *px), *py = malloc((size_t)np * sizeof *py);
    double* zeta = malloc((size_t)np * sizeof *zeta);
    fb_swe_probes(s, px, py);
    fbSweState *a = fb_swe_state_create(s), *b = fb_swe_state_create(s),
               *c = fb_swe_state_create(s);
    for (int n = 1; n <= 30; ++n) {
        for (int k = 0; k < np; ++k) {
            zeta[k] = wave(2.0, n * 0.1, py[k], 0);
        }
        fbDeckInput in = {zeta, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        assert_int_equal(fb_swe_advance(s, a, 0.1, &in, NULL, a), FB_OK);
    }
    fbDeckInput in = {zeta, {0.05, 0.002, 0.0}, {0.3, 0.0, 0.0}};
    fbDeckLoads L1, L2;
    double W0, W1, W2;
    fb_swe_state_mass(s, a, &W0, NULL, NULL);
    assert_int_equal(fb_swe_advance(s, a, 0.1, &in, &L1, b), FB_OK);
    fb_swe_state_mass(s, a, &W1, NULL, NULL);
    assert_int_equal(fb_swe_advance(s, a, 0.1, &in, &L2, c), FB_OK);
    fb_swe_state_mass(s, c, &W2, NULL, NULL);
    assert_true(W0 == W1); /* from untouched */
    assert_true(L1.Fz == L2.Fz && L1.Mx == L2.Mx && L1.My == L2.My);
    fb_swe_state_copy(c, a);
    fbDeckLoads L3;
    assert_int_equal(fb_swe_advance(s, c, 0.1, &in, &L3, c), FB_OK);
    assert_true(L3.Fz == L1.Fz && L3.H_max == L1.H_max);
    assert_true(L1.Fz < 0.0);
    free(px);
    free(py);
    free(zeta);
    fb_swe_state_destroy(a);
    fb_swe_state_destroy(b);
    fb_swe_state_destroy(c);
    fb_swe_destroy(s);
}

/* The probes lie on the deck edge (within one cell of the circtangle's outline); the edge
 * apertures add up to the outline's length within 2 %; the grid's deck area is the plan's
 * (1e-9); bad parameters are refused with the key in the message. */
static void test_grid_and_probes(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    fbSwe* s = build(&p, &d);
    int np = fb_swe_probe_count(s);
    double *px = malloc((size_t)np * sizeof *px), *py = malloc((size_t)np * sizeof *py);
    fb_swe_probes(s, px, py);
    double worst = 0.0, hb = 0.5 * p.beam, hl = 0.5 * p.length;
    for (int k = 0; k < np; ++k) {
        double dist;
        if (fabs(py[k]) <= hl - hb) {
            dist = fabs(fabs(px[k]) - hb);
        } else {
            dist = fabs(hypot(px[k], fabs(py[k]) - (hl - hb)) - hb);
        }
        worst = dist > worst ? dist : worst;
    }
    double perimeter = 2.0 * (p.length - p.beam) + PI * p.beam;
    printf("grid: %d fluid cells, deck %.4f m^2, %d probes (farthest %.3f m off the outline), edge "
           "%.2f m of %.2f m perimeter\n",
           fb_swe_fluid_cells(s), fb_swe_deck_area(s), np, worst, fb_swe_edge_length(s), perimeter);
    assert_true(worst <= 0.5 * sqrt(2.0) * d.dx);
    assert_true(fabs(fb_swe_edge_length(s) / perimeter - 1.0) < 0.02);
    assert_true(fabs(fb_swe_deck_area(s) - fb_plan_area(&p)) < 1e-9 * fb_plan_area(&p));
    free(px);
    free(py);
    fb_swe_destroy(s);

    fbDeckModelDef m = fb_deck_model_def_default();
    fbWaterDef w = fb_water_def_default();
    char msg[256] = "";
    fbSwe* bad = NULL;
    d.dx = 0.0;
    assert_int_equal(fb_swe_create(&p, &d, &m, &w, &bad, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "model.swe.dx"));
    d = fb_swe_def_default();
    d.cfl = 0.9;
    assert_int_equal(fb_swe_create(&p, &d, &m, &w, &bad, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "model.swe.cfl"));
    assert_null(bad);
}

/* nu at the probes as the cell model takes it: memo Tables 1-2 by the probe's region (the bow
 * value 1.568 at 5.2 s and 0 deg is the largest, so chi_max = alpha 1.568 zeta for a uniform
 * zeta), and 1 when the wave field amplifies each component (chi_max = alpha zeta); 1e-12. */
static void test_nu_modes(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbSweDef d = fb_swe_def_default();
    fbWaterDef w = fb_water_def_default();
    const fbNuMode modes[2] = {FB_NU_TABLE, FB_NU_PER_COMPONENT};
    const double expect[2] = {1.2 * fb_nu_table(FB_REGION_BOW, 5.2, 0.0, NULL), 1.2};
    for (int k = 0; k < 2; ++k) {
        fbDeckModelDef m = fb_deck_model_def_default();
        m.nu_mode = modes[k];
        m.nu_period = 5.2;
        m.nu_heading = 0.0;
        fbSwe* s = NULL;
        char msg[256];
        assert_int_equal(fb_swe_create(&p, &d, &m, &w, &s, msg, sizeof msg), FB_OK);
        int np = fb_swe_probe_count(s);
        double* zeta = malloc((size_t)np * sizeof *zeta);
        for (int q = 0; q < np; ++q) {
            zeta[q] = 1.0;
        }
        fbSweState* st = fb_swe_state_create(s);
        fbDeckInput in = {zeta, {0, 0, 0}, {0, 0, 0}};
        fbDeckLoads L;
        fb_swe_loads(s, st, &in, &L);
        assert_true(fabs(L.chi_max - expect[k]) < 1e-12);
        free(zeta);
        fb_swe_state_destroy(st);
        fb_swe_destroy(s);
    }
    assert_true(fabs(expect[0] / 1.2 - 1.568) < 1e-12);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ritter),          cmocka_unit_test(test_stoker),
        cmocka_unit_test(test_seiche_order),    cmocka_unit_test(test_lake_at_rest),
        cmocka_unit_test(test_flooded_at_rest), cmocka_unit_test(test_edge_inflow),
        cmocka_unit_test(test_mass_long_run),   cmocka_unit_test(test_against_cell_model),
        cmocka_unit_test(test_uniform_layer),   cmocka_unit_test(test_geometry_terms),
        cmocka_unit_test(test_free_fall),       cmocka_unit_test(test_functional_step),
        cmocka_unit_test(test_grid_and_probes), cmocka_unit_test(test_nu_modes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
