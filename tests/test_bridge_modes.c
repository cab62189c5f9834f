/* Bridge modes with the added mass (bridge_modes.h): a rigid body on springs with an A(w) made
 * here, whose fixed points w^2 = k / (m + A(w)) are found independently by bisection; the fixed
 * and infinite-frequency choices against the scalar formula; the errors; and a bridge whose
 * table is constant (iterated = constant) or frequency dependent (each iterated mode is the mode
 * of a fixed-frequency solve at its own frequency). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/freeboard.h>

#define PI 3.14159265358979323846
#define NW 60 /* table frequencies, 0.05 .. 3 rad/s */

/* ---- A rigid body on springs ------------------------------------------------------------- */

/* The body: unit masses and inertias in the global frame, springs isotropic in the horizontal
 * (k 1 in x and y, 0.64 in z; 25 about x and y, 49 about z), so that with a body-frame added
 * mass that is diagonal the modes are the body's own axes whatever its heading. */
static const double k_dof[6] = {1.0, 1.0, 0.64, 25.0, 25.0, 49.0};
static const double heading_deg = 30.0;

/* The body-frame added mass by dof at frequency w, as sampled into the table:
 * surge 0.5 + 1.5 / (1 + (w / 0.8)^2), smooth; sway 2 up to 0.4 rad/s falling linearly to 0 at
 * 1.4 rad/s (heavy at low frequency: with A_inf = 0 sway is the third mode, iterated it is the
 * first); heave 0; roll 0.2, pitch 0.5, yaw 0, constant. */
static double added(int dof, double w) {
    switch (dof) {
        case 0:
            return 0.5 + 1.5 / (1.0 + (w / 0.8) * (w / 0.8));
        case 1:
            return w <= 0.4 ? 2.0 : (w >= 1.4 ? 0.0 : 2.0 * (1.4 - w));
        case 3:
            return 0.2;
        case 4:
            return 0.5;
        default:
            return 0.0;
    }
}

/* The table: diagonal A(w) at NW frequencies, A_inf the surge limit 0.5 and the constants. */
static fbRadiation make_table(void) {
    fbRadiation r;
    memset(&r, 0, sizeof r);
    r.count = NW;
    r.w = calloc(NW, sizeof(double));
    r.A = calloc(36 * NW, sizeof(double));
    r.B = calloc(36 * NW, sizeof(double));
    assert_non_null(r.w);
    assert_non_null(r.A);
    assert_non_null(r.B);
    for (int f = 0; f < NW; ++f) {
        r.w[f] = 0.05 * (f + 1);
        for (int d = 0; d < 6; ++d) {
            r.A[36 * f + 7 * d] = added(d, r.w[f]);
        }
    }
    for (int d = 0; d < 6; ++d) {
        r.A_inf[7 * d] = d == 0 ? 0.5 : added(d, 100.0);
    }
    r.has_A_inf = 1;
    return r;
}

/* The table's A_dd at w, interpolated here (linear, held at the ends), independently of
 * fb_radiation_at. */
static double table_at(const fbRadiation* r, int d, double w) {
    if (w <= r->w[0]) {
        return r->A[7 * d];
    }
    if (w >= r->w[r->count - 1]) {
        return r->A[36 * (r->count - 1) + 7 * d];
    }
    int i = 0;
    while (r->w[i + 1] < w) {
        ++i;
    }
    double f = (w - r->w[i]) / (r->w[i + 1] - r->w[i]);
    return (1.0 - f) * r->A[36 * i + 7 * d] + f * r->A[36 * (i + 1) + 7 * d];
}

/* The fixed point of w^2 (1 + A_dd(w)) = k_d by bisection on [1e-3, 20] (unique for these
 * tables: the left side grows with w wherever it crosses k). */
static double root(const fbRadiation* r, int d) {
    double lo = 1e-3, hi = 20.0;
    for (int it = 0; it < 200; ++it) {
        double mid = 0.5 * (lo + hi);
        if (mid * mid * (1.0 + table_at(r, d, mid)) < k_dof[d]) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static int compare(const void* a, const void* b) {
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

/* The body as a finished one-node beam model, and its body description. */
static fbBeam* make_body(fbModesBody* body, const fbRadiation* table) {
    fbBeam* beam = NULL;
    assert_int_equal(fb_beam_create(&beam), FB_OK);
    const double x[3] = {0, 0, 0};
    assert_int_equal(fb_beam_add_node(beam, x), 0);
    double k[36], m[36];
    memset(k, 0, sizeof k);
    memset(m, 0, sizeof m);
    for (int d = 0; d < 6; ++d) {
        k[7 * d] = k_dof[d];
        m[7 * d] = 1.0;
    }
    assert_int_equal(fb_beam_add_spring(beam, 0, k), FB_OK);
    assert_int_equal(fb_beam_add_mass(beam, 0, m), FB_OK);
    assert_int_equal(fb_beam_finish(beam, NULL, 0), FB_OK);
    double h = heading_deg * PI / 180.0;
    const double R[9] = {sin(h), -cos(h), 0.0, cos(h), sin(h), 0.0, 0.0, 0.0, 1.0};
    memset(body, 0, sizeof *body);
    body->node = 0;
    memcpy(body->axes, R, sizeof R);
    body->radiation = table;
    return beam;
}

/* |phi . axis| / |phi| for the body-frame dof d's global direction (phi: 6 values). */
static double along(const fbModesBody* body, const double* phi, int d) {
    const double* a = body->axes + 3 * (d % 3);
    int off = d < 3 ? 0 : 3;
    double p = phi[off] * a[0] + phi[off + 1] * a[1] + phi[off + 2] * a[2], n2 = 0.0;
    for (int i = 0; i < 6; ++i) {
        n2 += phi[i] * phi[i];
    }
    return fabs(p) / sqrt(n2);
}

/* The iterated modes are the six fixed points found by bisection (sorted), to 1e-8 with a
 * tolerance of 1e-10; each shape is its body axis; sway, third with A_inf, becomes the first
 * mode and its MAC against the start shape of index 1 (heave) is zero; the constant dofs need one
 * solve. */
static void test_rigid_body_iterated(void** state) {
    (void)state;
    fbRadiation table = make_table();
    fbModesBody body;
    fbBeam* beam = make_body(&body, &table);
    fbBridgeModesDef def = fb_bridge_modes_def_default();
    def.added_mass = FB_MODES_ITERATED;
    def.tolerance = 1e-10;
    fbBridgeMode modes[6];
    double shapes[36];
    char msg[256] = "";
    fbStatus st = fb_bridge_modes_solve(beam, fb_beam_stiffness(beam), fb_beam_mass(beam), 1, &body,
                                        &def, 6, modes, shapes, msg, sizeof msg);
    if (st != FB_OK) {
        fail_msg("fb_bridge_modes_solve: %s", msg);
    }

    /* The exact answer: each dof's own fixed point, sorted. */
    double exact[6], dof_of[6];
    for (int d = 0; d < 6; ++d) {
        exact[d] = root(&table, d);
    }
    double sorted[6];
    memcpy(sorted, exact, sizeof sorted);
    qsort(sorted, 6, sizeof sorted[0], compare);
    for (int r = 0; r < 6; ++r) {
        dof_of[r] = -1;
        for (int d = 0; d < 6; ++d) {
            if (exact[d] == sorted[r]) {
                dof_of[r] = d;
            }
        }
    }
    /* Sway 0.62, surge 0.64, heave 0.8 (exactly sqrt(0.64)); then pitch, roll, yaw. */
    assert_int_equal((int)dof_of[0], 1);
    assert_int_equal((int)dof_of[1], 0);
    assert_int_equal((int)dof_of[2], 2);
    assert_true(fabs(exact[2] - 0.8) < 1e-12);
    for (int r = 0; r < 6; ++r) {
        const fbBridgeMode* m = modes + r;
        print_message("mode %d: w %.12f (exact %.12f, dof %d), w_A %.12f, %d iterations, "
                      "change %.2e, start w %.6f, MAC %.3f\n",
                      r + 1, m->mode.omega, sorted[r], (int)dof_of[r], m->omega_added,
                      m->iterations, m->change, m->omega_start, m->mac_start);
        assert_int_equal(m->converged, 1);
        assert_true(fabs(m->mode.omega - sorted[r]) <= 1e-8 * sorted[r]);
        assert_true(fabs(m->omega_added - sorted[r]) <= 1e-8 * sorted[r]);
        assert_true(fabs(m->mode.period - 2.0 * PI / sorted[r]) <= 1e-8 * m->mode.period);
        assert_true(m->change <= 1e-10);
        assert_true(along(&body, shapes + 6 * r, (int)dof_of[r]) > 1.0 - 1e-9);
        /* The rotations' frequencies lie above the table's 3 rad/s (A held there). */
        assert_int_equal(m->outside_table, sorted[r] > 3.0);
    }
    /* The start (A_inf) order was heave 0.8, surge 0.816, sway 1.0: the first two indices swap
     * shapes in the iteration, which the MAC shows; the rotations converge in one solve. */
    assert_true(fabs(modes[0].omega_start - 0.8) < 1e-12);
    assert_true(fabs(modes[2].omega_start - 1.0) < 1e-12);
    assert_true(modes[0].mac_start < 1e-6);
    assert_true(modes[2].mac_start < 1e-6);
    for (int r = 3; r < 6; ++r) {
        assert_int_equal(modes[r].iterations, 1);
        assert_true(modes[r].mac_start > 1.0 - 1e-9);
    }
    assert_true(modes[0].iterations >= 2 && modes[0].iterations <= 12);

    /* A cap of one iteration leaves the frequency-dependent modes unconverged (not an error). */
    def.max_iterations = 1;
    assert_int_equal(fb_bridge_modes_solve(beam, fb_beam_stiffness(beam), fb_beam_mass(beam), 1,
                                           &body, &def, 6, modes, NULL, msg, sizeof msg),
                     FB_OK);
    assert_int_equal(modes[0].converged, 0);
    assert_int_equal(modes[0].iterations, 1);
    assert_true(modes[0].change > 1e-3);
    assert_int_equal(modes[5].converged, 1);
    fb_beam_destroy(beam);
    fb_radiation_free(&table);
}

/* Fixed and infinite-frequency added mass: sqrt(k / (1 + A_dd)) sorted, to 1e-12; constant: the
 * mass as given (no added mass); the choices' names. */
static void test_rigid_body_fixed(void** state) {
    (void)state;
    fbRadiation table = make_table();
    fbModesBody body;
    fbBeam* beam = make_body(&body, &table);
    char msg[256] = "";
    const fbModesAddedMass choices[3] = {FB_MODES_FIXED, FB_MODES_INFINITE, FB_MODES_CONSTANT};
    for (int c = 0; c < 3; ++c) {
        fbBridgeModesDef def = fb_bridge_modes_def_default();
        def.added_mass = choices[c];
        def.frequency = 0.5;
        fbBridgeMode modes[6];
        assert_int_equal(fb_bridge_modes_solve(beam, fb_beam_stiffness(beam), fb_beam_mass(beam), 1,
                                               &body, &def, 6, modes, NULL, msg, sizeof msg),
                         FB_OK);
        double w[6];
        for (int d = 0; d < 6; ++d) {
            double a = c == 0 ? table_at(&table, d, 0.5) : (c == 1 ? table.A_inf[7 * d] : 0.0);
            w[d] = sqrt(k_dof[d] / (1.0 + a));
        }
        qsort(w, 6, sizeof w[0], compare);
        for (int r = 0; r < 6; ++r) {
            assert_true(fabs(modes[r].mode.omega - w[r]) <= 1e-12 * w[r]);
            assert_int_equal(modes[r].iterations, 0);
            assert_int_equal(modes[r].converged, 1);
        }
        if (c == 0) {
            assert_true(modes[0].omega_added == 0.5);
        } else if (c == 1) {
            assert_true(isinf(modes[0].omega_added));
        } else {
            assert_true(isnan(modes[0].omega_added));
        }
    }
    assert_string_equal(fb_bridge_modes_added_mass_name(FB_MODES_ITERATED), "iterated");
    assert_string_equal(fb_bridge_modes_added_mass_name(FB_MODES_INFINITE), "infinite");
    fb_beam_destroy(beam);
    fb_radiation_free(&table);
}

/* What is refused, with a sentence: iterated without a table, infinite without A_inf, a fixed
 * frequency <= 0, a bad tolerance, a count beyond the dofs. */
static void test_errors(void** state) {
    (void)state;
    fbRadiation table = make_table();
    fbModesBody body;
    fbBeam* beam = make_body(&body, &table);
    const fbBeamBand* K = fb_beam_stiffness(beam);
    const fbBeamBand* M = fb_beam_mass(beam);
    fbBridgeMode modes[7];
    char msg[256] = "";
    fbBridgeModesDef def = fb_bridge_modes_def_default();
    def.added_mass = FB_MODES_ITERATED;
    assert_int_equal(
        fb_bridge_modes_solve(beam, K, M, 0, NULL, &def, 6, modes, NULL, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_non_null(strstr(msg, "A(w)"));
    fbModesBody none = body;
    none.radiation = NULL;
    assert_int_equal(
        fb_bridge_modes_solve(beam, K, M, 1, &none, &def, 6, modes, NULL, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_non_null(strstr(msg, "no table"));
    def.tolerance = 0.5;
    assert_int_equal(
        fb_bridge_modes_solve(beam, K, M, 1, &body, &def, 6, modes, NULL, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_non_null(strstr(msg, "tolerance"));
    def = fb_bridge_modes_def_default();
    def.added_mass = FB_MODES_FIXED;
    assert_int_equal(
        fb_bridge_modes_solve(beam, K, M, 1, &body, &def, 6, modes, NULL, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_non_null(strstr(msg, "frequency"));
    def.added_mass = FB_MODES_INFINITE;
    table.has_A_inf = 0;
    assert_int_equal(
        fb_bridge_modes_solve(beam, K, M, 1, &body, &def, 6, modes, NULL, msg, sizeof msg),
        FB_ERR_INVALID);
    assert_non_null(strstr(msg, "A_inf"));
    /* Without A_inf the iteration starts from A at the table's top and still converges. */
    def.added_mass = FB_MODES_ITERATED;
    assert_int_equal(
        fb_bridge_modes_solve(beam, K, M, 1, &body, &def, 6, modes, NULL, msg, sizeof msg), FB_OK);
    assert_int_equal(modes[0].converged, 1);
    assert_true(fabs(modes[0].mode.omega - root(&table, 1)) < 1e-5);
    assert_int_equal(
        fb_bridge_modes_solve(beam, K, M, 1, &body, &def, 7, modes, NULL, msg, sizeof msg),
        FB_ERR_INVALID);
    fb_beam_destroy(beam);
    fb_radiation_free(&table);
}

/* ---- A bridge ------------------------------------------------------------------------------ */

/* A curved three-pontoon bridge (headings differ from pontoon to pontoon) with the default
 * pontoon; the table: frequency dependent (scale 1 + 0.3 / (1 + w^2) of the constant added
 * mass, all six dofs) or constant (scale 1). */
static fbRadiation bridge_table(const double A0[36], int constant) {
    fbRadiation r;
    memset(&r, 0, sizeof r);
    r.count = NW;
    r.w = calloc(NW, sizeof(double));
    r.A = calloc(36 * NW, sizeof(double));
    r.B = calloc(36 * NW, sizeof(double));
    assert_non_null(r.w);
    assert_non_null(r.A);
    assert_non_null(r.B);
    for (int f = 0; f < NW; ++f) {
        r.w[f] = 0.05 * (f + 1);
        double s = constant ? 1.0 : 1.0 + 0.3 / (1.0 + r.w[f] * r.w[f]);
        for (int i = 0; i < 36; ++i) {
            r.A[36 * f + i] = s * A0[i];
        }
    }
    memcpy(r.A_inf, A0, 36 * sizeof(double));
    r.has_A_inf = 1;
    return r;
}

static fbBridgeSim* make_bridge(void) {
    fbBridgeSimDef bd = fb_bridge_sim_def_default();
    bd.bridge.pontoon_count = 3;
    bd.bridge.length = 500.0;
    bd.bridge.radius = 800.0;
    for (int i = 0; i < 3; ++i) {
        bd.bridge.heights[i] = 14.0;
    }
    bd.bridge.end_heights[0] = bd.bridge.end_heights[1] = 14.0;
    fbPontoonDef pontoon = fb_pontoon_def_default();
    fbDeckDef deck = fb_deck_def_default();
    fbDeckModelDef model = fb_deck_model_def_default();
    fbWaterDef water = fb_water_def_default();
    fbBodyDef body = fb_body_def_default();
    memset(body.springs, 0, sizeof body.springs);
    fbSimDef sim = fb_sim_def_default();
    fbBridgeSim* m = NULL;
    char msg[512] = "";
    if (fb_bridge_sim_create(&bd, &pontoon, &deck, &model, &water, &body, &sim, NULL, &m, msg,
                             sizeof msg) != FB_OK) {
        fail_msg("fb_bridge_sim_create: %s", msg);
    }
    return m;
}

/* A constant table equal to the case's added mass: iterated = constant (1e-10 in period, one
 * solve per mode, MAC 1). A frequency-dependent one: every iterated mode converges, and a
 * fixed-frequency solve at its omega_added gives it back (1e-9), with its shape (MAC 1). */
static void test_bridge(void** state) {
    (void)state;
    fbBridgeSim* model = make_bridge();
    double A0[36];
    fb_sim_added_mass(fb_bridge_sim_pontoon(model, 0), A0);
    assert_true(A0[7 * 2] > 0.0);
    enum { COUNT = 12 };
    const int n = fb_beam_dof_count(fb_bridge_sim_bridge(model)->beam);
    fbBridgeMode cst[COUNT], it[COUNT], fx[COUNT];
    double* s_it = calloc((size_t)n * COUNT, sizeof(double));
    double* s_fx = calloc((size_t)n * COUNT, sizeof(double));
    assert_non_null(s_it);
    assert_non_null(s_fx);
    char msg[256] = "";
    fbBridgeModesDef def = fb_bridge_modes_def_default();
    assert_int_equal(fb_bridge_modes(model, NULL, &def, COUNT, cst, NULL, msg, sizeof msg), FB_OK);

    fbRadiation flat = bridge_table(A0, 1);
    def.added_mass = FB_MODES_ITERATED;
    assert_int_equal(fb_bridge_modes(model, NULL, &def, COUNT, it, NULL, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_non_null(strstr(msg, "hydro.wamit"));
    assert_int_equal(fb_bridge_modes(model, &flat, &def, COUNT, it, NULL, msg, sizeof msg), FB_OK);
    for (int r = 0; r < COUNT; ++r) {
        assert_true(fabs(it[r].mode.period - cst[r].mode.period) <= 1e-10 * cst[r].mode.period);
        assert_int_equal(it[r].iterations, 1);
        assert_true(it[r].mac_start > 1.0 - 1e-9);
    }

    fbRadiation table = bridge_table(A0, 0);
    if (fb_bridge_modes(model, &table, &def, COUNT, it, s_it, msg, sizeof msg) != FB_OK) {
        fail_msg("fb_bridge_modes: %s", msg);
    }
    for (int r = 0; r < COUNT; ++r) {
        assert_int_equal(it[r].converged, 1);
        fbBridgeModesDef fd = fb_bridge_modes_def_default();
        fd.added_mass = FB_MODES_FIXED;
        fd.frequency = it[r].omega_added;
        assert_int_equal(fb_bridge_modes(model, &table, &fd, COUNT, fx, s_fx, msg, sizeof msg),
                         FB_OK);
        print_message("mode %2d: T %.6f s (constant %.6f, fixed at w_A %.6f), %d iterations, "
                      "MAC %.4f, %s\n",
                      r + 1, it[r].mode.period, cst[r].mode.period, fx[r].mode.period,
                      it[r].iterations, it[r].mac_start,
                      fb_beam_direction_name(it[r].mode.direction));
        assert_true(fabs(fx[r].mode.period - it[r].mode.period) <= 1e-9 * it[r].mode.period);
        /* The added mass is larger than A_inf at every frequency: longer periods. */
        assert_true(it[r].mode.period >= cst[r].mode.period * (1.0 - 1e-12));
        /* Same shape (up to sign: both are mass-normalised with the same M). */
        const double* a = s_it + (size_t)n * r;
        const double* b = s_fx + (size_t)n * r;
        double ab = 0.0, aa = 0.0, bb = 0.0;
        for (int i = 0; i < n; ++i) {
            ab += a[i] * b[i];
            aa += a[i] * a[i];
            bb += b[i] * b[i];
        }
        assert_true(ab * ab / (aa * bb) > 1.0 - 1e-6);
    }
    free(s_it);
    free(s_fx);
    fb_radiation_free(&flat);
    fb_radiation_free(&table);
    fb_bridge_sim_destroy(model);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rigid_body_iterated),
        cmocka_unit_test(test_rigid_body_fixed),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_bridge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
