/* The memo's water-on-deck model (eqs. 3-8), its tangent, and the restoring correction
 * (eq. 12, fig. 6) against closed-form values. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/deck.h>

#define PI 3.14159265358979323846
#define NCELL_MAX 4096

typedef struct Fixture {
    fbPontoonDef pontoon;
    fbDeckDef deck_def;
    fbDeckModelDef model;
    fbWaterDef water;
    fbDeck* deck;
} Fixture;

static fbDeck* build(Fixture* f) {
    char msg[256] = "";
    fbStatus st =
        fb_deck_create(&f->pontoon, &f->deck_def, &f->model, &f->water, &f->deck, msg, sizeof msg);
    if (st != FB_OK) {
        fail_msg("fb_deck_create: %s", msg);
    }
    return f->deck;
}

static Fixture default_fixture(void) {
    Fixture f;
    f.pontoon = fb_pontoon_def_default();
    f.deck_def = fb_deck_def_default();
    f.model = fb_deck_model_def_default();
    f.water = fb_water_def_default();
    f.deck = NULL;
    return f;
}

static void fill(double* z, int n, double v) {
    for (int i = 0; i < n; ++i) {
        z[i] = v;
    }
}

static int close_rel(double a, double b, double rel) {
    double scale = fabs(b) > 1.0 ? fabs(b) : 1.0;
    return fabs(a - b) <= rel * scale;
}

/* Fixed pontoon, uniform constant elevation: H = alpha nu zeta - s0 everywhere and
 * Fz = -rho g H A_deck to 1e-12; below the threshold nothing. */
static void test_uniform_elevation_fixed(void** state) {
    (void)state;
    Fixture f = default_fixture();
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX], H[NCELL_MAX];
    fbDeckInput in = {zeta, {0, 0, 0}, {0, 0, 0}};
    fbDeckLoads out;

    fill(zeta, c->count, 2.0);
    fb_deck_loads(d, &in, &out, H, NULL);
    double Hx = 1.2 * 1.8 * 2.0 - 3.5;
    for (int i = 0; i < c->count; ++i) {
        assert_true(fabs(H[i] - Hx) <= 1e-12 * Hx);
    }
    double Fz = -1025.0 * 9.81 * Hx * c->deck_total;
    assert_true(fabs(out.Fz - Fz) <= 1e-12 * fabs(Fz));
    assert_true(fabs(out.Mx) <= 1e-12 * fabs(Fz) * 26.5); /* symmetric deck */
    assert_true(fabs(out.My) <= 1e-12 * fabs(Fz));
    assert_int_equal(out.wet_cells, c->count);
    assert_true(fabs(out.H_max - Hx) <= 1e-12);
    assert_true(fabs(out.chi_max - 1.2 * 1.8 * 2.0) <= 1e-12);
    assert_true(fabs(out.mass - 1025.0 * Hx * c->deck_total) <= 1e-12 * out.mass);
    assert_true(fabs(out.tangent[0][0] - 1025.0 * 9.81 * c->deck_total) <=
                1e-12 * out.tangent[0][0]);
    assert_true(fabs(out.clearance_min - 3.5) < 1e-15);

    /* Just below the threshold: alpha nu zeta = s0 - 1e-9. */
    fill(zeta, c->count, (3.5 - 1e-9) / (1.2 * 1.8));
    fb_deck_loads(d, &in, &out, H, NULL);
    assert_true(out.Fz == 0.0 && out.Mx == 0.0 && out.My == 0.0);
    assert_int_equal(out.wet_cells, 0);
    assert_true(out.H_max == 0.0 && out.mass == 0.0);
    fb_deck_destroy(d);
}

/* Regular elevation on a fixed pontoon: the wet fraction of a period is
 * arccos(s0 / (alpha nu a)) / pi and the peak Fz is -rho g (alpha nu a - s0) A_deck. */
static void test_regular_wave_fixed(void** state) {
    (void)state;
    Fixture f = default_fixture();
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX];
    fbDeckInput in = {zeta, {0, 0, 0}, {0, 0, 0}};
    fbDeckLoads out;
    const double a = 2.0, T = 5.2, w = 2.0 * PI / T, an = 1.2 * 1.8;
    const int samples = 200000;
    int wet = 0;
    double Fz_min = 0.0;
    for (int k = 0; k < samples; ++k) {
        double t = T * (k + 0.5) / samples;
        fill(zeta, c->count, a * cos(w * t));
        fb_deck_loads(d, &in, &out, NULL, NULL);
        wet += out.wet_cells == c->count;
        Fz_min = out.Fz < Fz_min ? out.Fz : Fz_min;
    }
    double expected = acos(3.5 / (an * a)) / PI;
    /* Sampling resolves the fraction to 1/samples at each of the two crossings. */
    assert_true(fabs((double)wet / samples - expected) <= 2.0 / samples);
    double peak = -1025.0 * 9.81 * (an * a - 3.5) * c->deck_total;
    /* The sample nearest the crest lies T/(2 samples) from it: relative error < 1e-8 here. */
    assert_true(fabs(Fz_min - peak) <= 1e-8 * fabs(peak));
    fb_deck_destroy(d);
}

/* A rigid roll raises the +y cells by y eta4; the water then lies on the -y side and its
 * moment about +x is positive (r x F with r_y < 0 and F_z < 0). */
static void test_roll_kinematics_and_sign(void** state) {
    (void)state;
    Fixture f = default_fixture();
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX], zp[NCELL_MAX], H[NCELL_MAX];
    const double eta4 = 0.02;
    fbDeckInput in = {zeta, {0.0, eta4, 0.0}, {0, 0, 0}};
    fbDeckLoads out;
    fill(zeta, c->count, 1.7); /* alpha nu zeta = 3.672 m: 0.172 m over the freeboard */
    fb_deck_loads(d, &in, &out, H, zp);
    for (int i = 0; i < c->count; ++i) {
        assert_true(fabs(zp[i] - c->y[i] * eta4) < 1e-15);
        double Hx = fmax(1.2 * 1.8 * 1.7 - c->y[i] * eta4 - 3.5, 0.0);
        assert_true(fabs(H[i] - Hx) < 1e-12);
    }
    assert_true(H[0] > 0.0 && H[c->count - 1] == 0.0);
    assert_true(out.Mx > 0.0);
    /* Mx = sum y_i Fz_i by hand. */
    double Mx = 0.0;
    for (int i = 0; i < c->count; ++i) {
        Mx += c->y[i] * (-1025.0 * 9.81 * H[i] * c->deck_area[i]);
    }
    assert_true(fabs(out.Mx - Mx) <= 1e-12 * fabs(Mx));
    fb_deck_destroy(d);
}

/* Pitch on a grid: positive eta5 lowers the +x side by x eta5 (Buchner's eq. 1 term), the water
 * gathers there and My = -sum x_i Fz_i > 0. */
static void test_pitch_on_grid(void** state) {
    (void)state;
    Fixture f = default_fixture();
    f.deck_def = (fbDeckDef){1, 4, 10, FB_AREA_EXACT};
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX], zp[NCELL_MAX];
    const double eta5 = 0.03;
    fbDeckInput in = {zeta, {0.0, 0.0, eta5}, {0, 0, 0}};
    fbDeckLoads out;
    fill(zeta, c->count, 1.65);
    fb_deck_loads(d, &in, &out, NULL, zp);
    double My = 0.0;
    for (int i = 0; i < c->count; ++i) {
        assert_true(fabs(zp[i] + c->x[i] * eta5) < 1e-15);
        double H = fmax(1.2 * 1.8 * 1.65 + c->x[i] * eta5 - 3.5, 0.0);
        My -= c->x[i] * (-1025.0 * 9.81 * H * c->deck_area[i]);
    }
    assert_true(out.My > 0.0);
    assert_true(fabs(out.My - My) <= 1e-12 * fabs(My));
    fb_deck_destroy(d);
}

/* Deck acceleration: Fz scales with g + zdd; g + zdd < 0 gives zero and is counted. */
static void test_vertical_acceleration(void** state) {
    (void)state;
    Fixture f = default_fixture();
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX];
    fbDeckInput in = {zeta, {0, 0, 0}, {0, 0, 0}};
    fbDeckLoads still, acc;
    fill(zeta, c->count, 2.0);
    fb_deck_loads(d, &in, &still, NULL, NULL);
    in.acc[0] = 2.5;
    fb_deck_loads(d, &in, &acc, NULL, NULL);
    assert_true(fabs(acc.Fz / still.Fz - (9.81 + 2.5) / 9.81) < 1e-14);
    in.acc[0] = -9.0;
    fb_deck_loads(d, &in, &acc, NULL, NULL);
    assert_true(fabs(acc.Fz / still.Fz - (9.81 - 9.0) / 9.81) < 1e-14);
    assert_int_equal(acc.cut_cells, 0);
    in.acc[0] = -10.0;
    fb_deck_loads(d, &in, &acc, NULL, NULL);
    assert_true(acc.Fz == 0.0);
    assert_int_equal(acc.cut_cells, c->count);
    assert_int_equal(acc.wet_cells, c->count); /* the water is still there */
    /* Roll acceleration makes g + zdd negative on one end only. */
    in.acc[0] = 0.0;
    in.acc[1] = 0.5; /* zdd = 0.5 y: below -g for y < -19.62 m, strips 1 and 2 */
    fb_deck_loads(d, &in, &acc, NULL, NULL);
    int expected = 0;
    for (int i = 0; i < c->count; ++i) {
        expected += 9.81 + 0.5 * c->y[i] < 0.0;
    }
    assert_int_equal(acc.cut_cells, expected);
    assert_true(expected > 0);
    fb_deck_destroy(d);
}

/* Loads at a state, as a 3-vector. */
static void loads3(const fbDeck* d, const double* zeta, const double eta[3], const double acc[3],
                   double F[3], fbDeckLoads* out) {
    fbDeckInput in = {zeta, {eta[0], eta[1], eta[2]}, {acc[0], acc[1], acc[2]}};
    fb_deck_loads(d, &in, out, NULL, NULL);
    F[0] = out->Fz;
    F[1] = out->Mx;
    F[2] = out->My;
}

/* The tangent stiffness and the water's mass matrix against finite differences. */
static void test_tangent_against_finite_difference(void** state) {
    (void)state;
    Fixture f = default_fixture();
    f.deck_def = (fbDeckDef){1, 3, 12, FB_AREA_EXACT};
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX];
    /* An uneven elevation so that only part of the deck is wet. */
    for (int i = 0; i < c->count; ++i) {
        zeta[i] = 1.75 + 0.01 * c->y[i] + 0.02 * c->x[i];
    }
    const double eta[3] = {0.05, 0.002, -0.003}, acc[3] = {0.4, 0.01, -0.02};
    double F0[3], Fp[3], Fm[3];
    fbDeckLoads out, tmp;
    loads3(d, zeta, eta, acc, F0, &out);
    assert_true(out.wet_cells > 0 && out.wet_cells < c->count);
    const double h[3] = {1e-6, 1e-8, 1e-8};
    for (int k = 0; k < 3; ++k) {
        double ep[3] = {eta[0], eta[1], eta[2]}, em[3] = {eta[0], eta[1], eta[2]};
        ep[k] += h[k];
        em[k] -= h[k];
        loads3(d, zeta, ep, acc, Fp, &tmp);
        loads3(d, zeta, em, acc, Fm, &tmp);
        for (int j = 0; j < 3; ++j) {
            double fd = (Fp[j] - Fm[j]) / (2.0 * h[k]);
            /* Piecewise linear and no wet/dry change within +-h: agreement to rounding of the
             * difference quotient, about 1e-16 |F| / h. */
            double tol = 1e-7 * (fabs(out.tangent[j][k]) + fabs(F0[j]) / 1.0) + 1e-6;
            assert_true(fabs(fd - out.tangent[j][k]) <= tol);
        }
        /* Linear in the acceleration: F(acc + e_k) - F(acc) = -inertia e_k. */
        double ap[3] = {acc[0], acc[1], acc[2]};
        ap[k] += 0.01;
        loads3(d, zeta, eta, ap, Fp, &tmp);
        for (int j = 0; j < 3; ++j) {
            assert_true(close_rel((Fp[j] - F0[j]) / 0.01, -out.inertia[j][k], 1e-8));
        }
    }
    /* The inertia's heave entry is the water's mass and its first moments are the mass's. */
    assert_true(close_rel(out.inertia[0][0], out.mass, 1e-12));
    assert_true(close_rel(out.inertia[0][1], out.mass_y, 1e-12));
    assert_true(close_rel(out.inertia[0][2], -out.mass_x, 1e-12));
    fb_deck_destroy(d);
}

/* Exact hydrostatics of the cell prisms in still water: buoyancy of the hull part from the bottom
 * up to the water (at most the hull height) plus the columns' part below the water. */
static void exact_prisms(const fbCells* c, const double* zp, double draft, double s0, double rho,
                         double g, double F[3]) {
    F[0] = F[1] = F[2] = 0.0;
    for (int i = 0; i < c->count; ++i) {
        double zb = zp[i] - draft, zd = zp[i] + s0;
        double hull = fmin(fmax(-zb, 0.0), draft + s0);
        double cols = fmax(-zd, 0.0);
        double f =
            rho * g * (c->bottom_area[i] * hull + (c->bottom_area[i] - c->deck_area[i]) * cols);
        F[0] += f;
        F[1] += c->y[i] * f;
        F[2] -= c->x[i] * f;
    }
}

/* The linear restoring of the prisms about still water: rho g A_b (draft - z_p) per cell. */
static void linear_prisms(const fbCells* c, const double* zp, double draft, double rho, double g,
                          double F[3]) {
    F[0] = F[1] = F[2] = 0.0;
    for (int i = 0; i < c->count; ++i) {
        double f = rho * g * c->bottom_area[i] * (draft - zp[i]);
        F[0] += f;
        F[1] += c->y[i] * f;
        F[2] -= c->x[i] * f;
    }
}

/* Fig. 6: linear restoring + deck load + correction = exact prism hydrostatics, for heave, roll
 * and pitch that submerge the deck, lift the bottom out, or both at once. */
static void test_restoring_identity(void** state) {
    (void)state;
    Fixture f = default_fixture();
    f.deck_def = (fbDeckDef){1, 5, 16, FB_AREA_EXACT};
    f.pontoon.column_count = 2;
    f.pontoon.columns[0] = (fbColumn){FB_COLUMN_CIRCLE, 0.0, 10.0, 6.0, 0, 0};
    f.pontoon.columns[1] = (fbColumn){FB_COLUMN_RECTANGLE, 1.0, -10.0, 0, 5.0, 7.0};
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX], zp[NCELL_MAX];
    fill(zeta, c->count, 0.0);
    const double motions[][3] = {
        {-4.0, 0.0, 0.0},  /* deck 0.5 m under water everywhere */
        {-6.0, 0.01, 0.0}, /* deeper, rolled */
        {6.0, 0.0, 0.0},   /* bottom 1 m out of the water everywhere */
        {0.0, 0.35, 0.0},  /* one end submerged, the other out of the water */
        {-1.0, -0.2, 0.3}, /* roll and pitch together */
        {0.3, 0.05, -0.1}, /* small motions: nothing to correct */
    };
    for (size_t k = 0; k < sizeof motions / sizeof motions[0]; ++k) {
        fbDeckInput in = {zeta, {motions[k][0], motions[k][1], motions[k][2]}, {0, 0, 0}};
        fbDeckLoads out;
        fb_deck_loads(d, &in, &out, NULL, zp);
        double Fe[3], Fl[3];
        exact_prisms(c, zp, 5.0, 3.5, 1025.0, 9.81, Fe);
        linear_prisms(c, zp, 5.0, 1025.0, 9.81, Fl);
        double sum[3] = {Fl[0] + out.Fz + out.dFz, Fl[1] + out.Mx + out.dMx,
                         Fl[2] + out.My + out.dMy};
        double scale = 1025.0 * 9.81 * c->bottom_total * 8.5;
        for (int j = 0; j < 3; ++j) {
            double lever = j == 0 ? 1.0 : 26.5;
            assert_true(fabs(sum[j] - Fe[j]) <= 1e-12 * scale * lever);
        }
        if (k == 5) {
            assert_true(out.dFz == 0.0 && out.dMx == 0.0 && out.dMy == 0.0);
        }
    }
    fb_deck_destroy(d);
}

/* Bottom out of the water: the correction restores the exact buoyancy cell by cell, so that
 * linear + correction of every cell is its exact buoyancy. */
static void test_correction_cell_by_cell(void** state) {
    (void)state;
    Fixture f = default_fixture();
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX], zp[NCELL_MAX];
    fill(zeta, c->count, 0.0);
    /* Roll 0.3 rad lifts the +y end by up to 7.95 m: strips 9 and 10 have bottoms out. */
    fbDeckInput in = {zeta, {0.0, 0.3, 0.0}, {0, 0, 0}};
    fbDeckLoads out;
    fb_deck_loads(d, &in, &out, NULL, zp);
    double dFz = 0.0;
    int emerged = 0;
    for (int i = 0; i < c->count; ++i) {
        double lin = 1025.0 * 9.81 * c->bottom_area[i] * (5.0 - zp[i]);
        double exact = 1025.0 * 9.81 * c->bottom_area[i] * fmax(5.0 - zp[i], 0.0);
        if (zp[i] > 5.0) {
            ++emerged;
            dFz += exact - lin;
        }
    }
    assert_int_equal(out.emerged_cells, emerged);
    assert_true(emerged >= 1);
    assert_true(fabs(out.dFz - dFz) <= 1e-12 * fabs(dFz));
    /* The correction tangent: d dFz / d eta3 = rho g sum A_b over emerged cells. */
    double ab = 0.0;
    for (int i = 0; i < c->count; ++i) {
        ab += zp[i] > 5.0 ? c->bottom_area[i] : 0.0;
    }
    assert_true(fabs(out.corr_tangent[0][0] - 1025.0 * 9.81 * ab) <= 1e-12 * 1025.0 * 9.81 * ab);
    fb_deck_destroy(d);
}

/* Uniform water layer (figs. 3-4): heave with water on deck and bottoms wet leaves the
 * correction at zero. */
static void test_water_layer_no_correction(void** state) {
    (void)state;
    Fixture f = default_fixture();
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    double zeta[NCELL_MAX];
    fill(zeta, c->count, 2.2);
    for (double eta3 = -1.0; eta3 <= 1.0; eta3 += 0.25) {
        fbDeckInput in = {zeta, {eta3, 0, 0}, {0, 0, 0}};
        fbDeckLoads out;
        fb_deck_loads(d, &in, &out, NULL, NULL);
        assert_true(out.dFz == 0.0 && out.dMx == 0.0 && out.dMy == 0.0);
        assert_int_equal(out.emerged_cells, 0);
    }
    fb_deck_destroy(d);
}

/* The memo's Tables 1-2: values at the nodes, an interpolated point by hand, and outside. */
static void test_nu_table(void** state) {
    (void)state;
    const double T[4] = {4.0, 5.0, 6.25, 8.0}, h[3] = {0.0, 10.0, 30.0};
    const double bow[4][3] = {{1.8, 1.8, 1.8}, {1.6, 1.6, 1.6}, {1.4, 1.4, 1.4}, {1.2, 1.2, 1.2}};
    const double side[4][3] = {{1.2, 1.3, 2.0}, {1.1, 1.3, 1.8}, {1.1, 1.2, 1.5}, {1.0, 1.1, 1.2}};
    int out = -1;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 3; ++j) {
            assert_true(fabs(fb_nu_table(FB_REGION_BOW, T[i], h[j], &out) - bow[i][j]) < 1e-15);
            assert_int_equal(out, 0);
            assert_true(fabs(fb_nu_table(FB_REGION_SIDE, T[i], h[j], &out) - side[i][j]) < 1e-15);
            assert_int_equal(out, 0);
        }
    }
    /* Side, T 4.5 s, 20 deg: at 4 s (1.3 + 2.0)/2 = 1.65, at 5 s (1.3 + 1.8)/2 = 1.55, mean 1.60.
     */
    assert_true(fabs(fb_nu_table(FB_REGION_SIDE, 4.5, 20.0, &out) - 1.60) < 1e-14);
    /* Bow, 5.625 s: halfway between 1.6 and 1.4. */
    assert_true(fabs(fb_nu_table(FB_REGION_BOW, 5.625, 5.0, &out) - 1.5) < 1e-14);
    /* Outside: clamped below 4 s and above 30 deg, (8/T)^2 decay towards 1 above 8 s. */
    assert_true(fabs(fb_nu_table(FB_REGION_SIDE, 3.0, 45.0, &out) - 2.0) < 1e-15);
    assert_int_equal(out, 1);
    assert_true(fabs(fb_nu_table(FB_REGION_BOW, 16.0, 0.0, &out) - 1.05) < 1e-14);
    assert_int_equal(out, 1);
    /* Folding: waves along the axis either way are 0 deg, across are 90 deg. */
    assert_true(fabs(fb_heading_fold(180.0)) < 1e-12);
    assert_true(fabs(fb_heading_fold(100.0) - 80.0) < 1e-12);
    assert_true(fabs(fb_heading_fold(-10.0) - 10.0) < 1e-12);
    assert_true(fabs(fb_heading_fold(350.0) - 10.0) < 1e-12);
    assert_true(fabs(fb_heading_fold(270.0) - 90.0) < 1e-12);
}

/* nu: table gives each cell its region's value and counts cells outside the table. */
static void test_deck_with_nu_table(void** state) {
    (void)state;
    Fixture f = default_fixture();
    f.model.nu_mode = FB_NU_TABLE;
    f.model.nu_period = 5.0;
    f.model.nu_heading = 10.0;
    fbDeck* d = build(&f);
    const fbCells* c = fb_deck_cells(d);
    for (int i = 0; i < c->count; ++i) {
        double expect = c->region[i] == FB_REGION_BOW ? 1.6 : 1.3;
        assert_true(fabs(fb_deck_cell_nu(d, i) - expect) < 1e-15);
    }
    assert_int_equal(fb_deck_nu_outside(d), 0);
    fb_deck_destroy(d);
    f.model.nu_heading = 60.0;
    d = build(&f);
    assert_int_equal(fb_deck_nu_outside(d), fb_deck_cells(d)->count);
    fb_deck_destroy(d);
}

/* Bad model parameters are refused by field and value, with the range of range.h. */
static void test_bad_model(void** state) {
    (void)state;
    Fixture f = default_fixture();
    char msg[256];
    f.model.alpha = 0.0;
    assert_int_equal(
        fb_deck_create(&f.pontoon, &f.deck_def, &f.model, &f.water, &f.deck, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_string_equal(msg, "alpha = 0: must be in (0, 5]");
    assert_null(f.deck);
    f.model = fb_deck_model_def_default();
    f.water.density = -1.0;
    assert_int_equal(
        fb_deck_create(&f.pontoon, &f.deck_def, &f.model, &f.water, &f.deck, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_string_equal(msg, "density = -1: must be in (0, 2000] kg/m^3");
    /* nu_period: <= 0 is auto, inf is not. */
    f.water = fb_water_def_default();
    f.model.nu_mode = FB_NU_TABLE;
    f.model.nu_heading = 0.0;
    f.model.nu_period = -INFINITY;
    assert_int_equal(
        fb_deck_create(&f.pontoon, &f.deck_def, &f.model, &f.water, &f.deck, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_string_equal(msg,
                        "nu_period = -inf: must be finite and in (0, 100] s (or <= 0 for auto)");
    f.model.nu_period = 0.0;
    assert_int_equal(
        fb_deck_create(&f.pontoon, &f.deck_def, &f.model, &f.water, &f.deck, msg, sizeof msg),
        FB_OK);
    fb_deck_destroy(f.deck);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_uniform_elevation_fixed),
        cmocka_unit_test(test_regular_wave_fixed),
        cmocka_unit_test(test_roll_kinematics_and_sign),
        cmocka_unit_test(test_pitch_on_grid),
        cmocka_unit_test(test_vertical_acceleration),
        cmocka_unit_test(test_tangent_against_finite_difference),
        cmocka_unit_test(test_restoring_identity),
        cmocka_unit_test(test_correction_cell_by_cell),
        cmocka_unit_test(test_water_layer_no_correction),
        cmocka_unit_test(test_nu_table),
        cmocka_unit_test(test_deck_with_nu_table),
        cmocka_unit_test(test_bad_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
