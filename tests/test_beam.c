/* Tests of the beam finite elements and the bridge builder against closed-form values:
 * cantilever and simply supported frequencies (bending in both planes, axial, torsion) and their
 * convergence with the element count; static deflections and section forces; a beam on a
 * spring and a two-pontoon bridge solved by hand; a rigid link against rigid-body statics; a
 * lumped mass and spring; Rayleigh damping ratios; the band solve against a dense Cholesky; the
 * bandwidth against the number of spans; undamped free vibration by the Newmark
 * average-acceleration rule conserving energy; the default bridge's geometry. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <freeboard/beam.h>
#include <freeboard/bridge.h>
#include <freeboard/hydro.h>

#define PI 3.14159265358979323846

/* Asserts |a - b| <= tol with a readable message. */
static void near(double a, double b, double tol, const char* what) {
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%s: %.12g vs %.12g (difference %.3g, tolerance %.3g)", what, a, b, fabs(a - b),
                 tol);
    }
}

/* Asserts |a / b - 1| <= tol. */
static void rel(double a, double b, double tol, const char* what) {
    if (!(fabs(a / b - 1.0) <= tol)) {
        fail_msg("%s: %.12g vs %.12g (relative %.3g, tolerance %.3g)", what, a, b,
                 fabs(a / b - 1.0), tol);
    }
}

/* A test section with well separated frequencies [SI]. */
static fbBeamSection test_section(void) {
    fbBeamSection s = {1e9, 2e6, 5e6, 1e6, 100.0, 2.0, 0.0, 0.0};
    return s;
}

static const double UP[3] = {0.0, 0.0, 1.0};
static const int ALL[6] = {1, 1, 1, 1, 1, 1};

/* A straight member along +x from 0 to L with `ne` elements, z' up. Nodes 0..ne. */
static fbBeam* line(int ne, double L, const fbBeamSection* s) {
    fbBeam* b = NULL;
    assert_int_equal(fb_beam_create(&b), FB_OK);
    for (int i = 0; i <= ne; ++i) {
        double x[3] = {L * i / ne, 0.0, 0.0};
        assert_int_equal(fb_beam_add_node(b, x), i);
    }
    for (int i = 0; i < ne; ++i) {
        assert_int_equal(fb_beam_add_element(b, i, i + 1, s, UP), i);
    }
    return b;
}

static void finish(fbBeam* b) {
    char msg[256] = "";
    fbStatus st = fb_beam_finish(b, msg, sizeof msg);
    if (st != FB_OK) {
        fail_msg("fb_beam_finish: %s", msg);
    }
}

/* Which local dof (0..5: ux, uy, uz, rx, ry, rz) holds the largest part of a mode's kinetic
 * energy phi_i (M phi)_i, summed over the nodes. */
static int family(const fbBeam* b, const double* phi) {
    int n = fb_beam_dof_count(b);
    double* mphi = malloc((size_t)n * sizeof *mphi);
    fb_beam_band_multiply(fb_beam_mass(b), phi, mphi);
    double e[6] = {0};
    for (int node = 0; node < fb_beam_node_count(b); ++node) {
        for (int k = 0; k < 6; ++k) {
            int d = fb_beam_dof(b, node, k);
            if (d >= 0) {
                e[k] += phi[d] * mphi[d];
            }
        }
    }
    free(mphi);
    int best = 0;
    for (int k = 1; k < 6; ++k) {
        best = e[k] > e[best] ? k : best;
    }
    return best;
}

/* The frequency of the r-th (0-based) mode of a family among the lowest `count` modes, or NaN. */
static double family_omega(const fbBeam* b, int count, int fam, int r, fbBeamDirection* dir) {
    int n = fb_beam_dof_count(b);
    count = count < n ? count : n;
    fbBeamMode* modes = malloc((size_t)count * sizeof *modes);
    double* shapes = malloc((size_t)n * count * sizeof *shapes);
    assert_int_equal(fb_beam_modes(b, fb_beam_stiffness(b), fb_beam_mass(b), count, modes, shapes),
                     FB_OK);
    double w = NAN;
    for (int i = 0, seen = 0; i < count; ++i) {
        if (family(b, shapes + (size_t)n * i) == fam && seen++ == r) {
            w = modes[i].omega;
            if (dir != NULL) {
                *dir = modes[i].direction;
            }
            break;
        }
    }
    free(modes);
    free(shapes);
    return w;
}

/* Cantilever (fixed at x = 0) frequencies against the closed forms, and their convergence:
 * bending (beta_n L = 1.8751, 4.6941, 7.8548) in both planes, axial and torsion
 * ((2n - 1) pi / (2L) sqrt(EA/m), sqrt(GJ/polar)); within 0.5 % with 16 elements; the error
 * falls as the element count doubles. */
static void test_cantilever_frequencies(void** state) {
    (void)state;
    const double L = 10.0, bl[3] = {1.8751040687119611, 4.6940911329741746, 7.8547574382376126};
    fbBeamSection s = test_section();
    double prev_err[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    for (int ne = 2; ne <= 16; ne *= 2) {
        fbBeam* b = line(ne, L, &s);
        assert_int_equal(fb_beam_hold(b, 0, ALL), FB_OK);
        finish(b);
        double worst[4] = {0, 0, 0, 0};
        for (int r = 0; r < 3; ++r) {
            fbBeamDirection dv = FB_BEAM_TORSION, dh = FB_BEAM_TORSION;
            double wv = family_omega(b, 60, 2, r, &dv); /* uz: x'-z' plane, EIy */
            double wh = family_omega(b, 60, 1, r, &dh); /* uy: x'-y' plane, EIz */
            double ev = fabs(wv / (bl[r] * bl[r] / (L * L) * sqrt(s.EIy / s.mass)) - 1.0);
            double eh = fabs(wh / (bl[r] * bl[r] / (L * L) * sqrt(s.EIz / s.mass)) - 1.0);
            worst[r == 0 ? 0 : 1] = fmax(worst[r == 0 ? 0 : 1], fmax(ev, eh));
            if (ne == 16) {
                assert_true(ev <= 5e-3 && eh <= 5e-3);
                assert_int_equal(dv, FB_BEAM_VERTICAL);
                assert_int_equal(dh, FB_BEAM_HORIZONTAL);
            }
        }
        for (int r = 0; r < 2; ++r) {
            fbBeamDirection dt = FB_BEAM_VERTICAL;
            double c = (2 * r + 1) * PI / (2 * L);
            double wa = family_omega(b, 6 * ne, 0, r, NULL);
            double wt = family_omega(b, 6 * ne, 3, r, &dt);
            double ea = fabs(wa / (c * sqrt(s.EA / s.mass)) - 1.0);
            double et = fabs(wt / (c * sqrt(s.GJ / s.polar)) - 1.0);
            worst[2] = fmax(worst[2], ea);
            worst[3] = fmax(worst[3], et);
            if (ne == 16) {
                assert_true(ea <= 5e-3 && et <= 5e-3);
                assert_int_equal(dt, FB_BEAM_TORSION);
            }
        }
        print_message("cantilever, %2d elements: bending mode 1 %.3g, modes 2-3 %.3g, axial %.3g, "
                      "torsion %.3g\n",
                      ne, worst[0], worst[1], worst[2], worst[3]);
        /* Convergence: every family's worst error falls as the mesh is refined. */
        for (int k = 0; k < 4; ++k) {
            if (!(worst[k] < prev_err[k])) {
                fail_msg("cantilever family %d: error %.3g with %d elements, %.3g before", k,
                         worst[k], ne, prev_err[k]);
            }
            prev_err[k] = worst[k];
        }
        fb_beam_destroy(b);
    }
}

/* Simply supported (translations and twist held at both ends): bending (n pi / L)^2 sqrt(EI/m)
 * in both planes (modes 1-3), axial and torsion n pi / L sqrt(.) (modes 1-2); within 0.5 % with
 * 32 elements (the bars' linear shape functions converge as h^2: 0.64 % for mode 2 with 16),
 * each family's error falling as the mesh is refined. */
static void test_simply_supported_frequencies(void** state) {
    (void)state;
    const double L = 10.0;
    const int ss[6] = {1, 1, 1, 1, 0, 0};
    fbBeamSection s = test_section();
    double prev[2] = {INFINITY, INFINITY};
    for (int ne = 4; ne <= 32; ne *= 2) {
        fbBeam* b = line(ne, L, &s);
        assert_int_equal(fb_beam_hold(b, 0, ss), FB_OK);
        assert_int_equal(fb_beam_hold(b, ne, ss), FB_OK);
        finish(b);
        double worst[2] = {0.0, 0.0};
        for (int r = 0; r < 3; ++r) {
            double k = (r + 1) * PI / L;
            double wv = family_omega(b, 60, 2, r, NULL);
            double wh = family_omega(b, 60, 1, r, NULL);
            worst[0] = fmax(worst[0], fabs(wv / (k * k * sqrt(s.EIy / s.mass)) - 1.0));
            worst[0] = fmax(worst[0], fabs(wh / (k * k * sqrt(s.EIz / s.mass)) - 1.0));
        }
        for (int r = 0; r < 2; ++r) {
            double k = (r + 1) * PI / L;
            double wa = family_omega(b, 6 * ne, 0, r, NULL);
            double wt = family_omega(b, 6 * ne, 3, r, NULL);
            worst[1] = fmax(worst[1], fabs(wa / (k * sqrt(s.EA / s.mass)) - 1.0));
            worst[1] = fmax(worst[1], fabs(wt / (k * sqrt(s.GJ / s.polar)) - 1.0));
        }
        print_message("simply supported, %2d elements: bending %.3g, axial and torsion %.3g\n", ne,
                      worst[0], worst[1]);
        for (int k = 0; k < 2; ++k) {
            assert_true(worst[k] < prev[k]);
            prev[k] = worst[k];
            if (ne == 32) {
                assert_true(worst[k] <= 5e-3);
            }
        }
        fb_beam_destroy(b);
    }
}

/* Solves K u = f on a finished model (f overwritten by u). */
static void static_solve(const fbBeam* b, double* f) {
    fbBeamBand* K = NULL;
    assert_int_equal(fb_beam_band_create(b, &K), FB_OK);
    fb_beam_band_combine(K, 1.0, fb_beam_stiffness(b), 0.0, NULL, 0.0, NULL);
    assert_int_equal(fb_beam_band_factor(K), FB_OK);
    assert_int_equal(fb_beam_band_solve(K, f, 1), FB_OK);
    fb_beam_band_destroy(K);
}

/* Static deflections: a cantilever's tip under Fz, Fy, Fx and a twisting moment (PL^3/3EI,
 * PL^2/2EI, PL/EA, TL/GJ) and a simply supported beam under a midspan load (PL^3/48EI), within
 * 1e-9 (Euler-Bernoulli elements are exact at the nodes for nodal loads; 0.5 % asked); the
 * section forces at the root: shear P, moment PL (My > 0 hogging with z' up), torsion T,
 * axial F. */
static void test_static_deflections(void** state) {
    (void)state;
    const double L = 10.0, P = 1000.0, T = 500.0, F = 2e5;
    fbBeamSection s = test_section();
    fbBeam* b = line(8, L, &s);
    assert_int_equal(fb_beam_hold(b, 0, ALL), FB_OK);
    finish(b);
    int n = fb_beam_dof_count(b);
    double* u = calloc((size_t)n, sizeof *u);
    const double load[6] = {F, P, -P, T, 0.0, 0.0};
    fb_beam_add_load(b, u, 8, load);
    static_solve(b, u);
    double tip[6];
    fb_beam_node_motion(b, u, 8, tip);
    rel(tip[0], F * L / s.EA, 1e-9, "axial tip");
    rel(tip[1], P * L * L * L / (3 * s.EIz), 1e-9, "horizontal tip deflection");
    rel(tip[2], -P * L * L * L / (3 * s.EIy), 1e-9, "vertical tip deflection");
    rel(tip[3], T * L / s.GJ, 1e-9, "tip twist");
    rel(tip[4], P * L * L / (2 * s.EIy), 1e-9, "tip slope ry");
    rel(tip[5], P * L * L / (2 * s.EIz), 1e-9, "tip slope rz");

    /* Section forces at the root and halfway. */
    fbBeamForces f;
    fb_beam_element_forces(b, u, 0, &f);
    rel(f.N[0], F, 1e-9, "N at the root");
    rel(f.Vz[0], -P, 1e-9, "Vz at the root");
    rel(f.Vy[0], P, 1e-9, "Vy at the root");
    rel(f.T[0], T, 1e-9, "T at the root");
    rel(f.My[0], P * L, 1e-9, "My at the root (hogging)");
    rel(f.Mz[0], P * L, 1e-9, "Mz at the root");
    fb_beam_element_forces(b, u, 4, &f);
    rel(f.My[0], P * L / 2, 1e-9, "My halfway");
    rel(f.My[1], P * L * 3 / 8, 1e-9, "My at 5/8");
    free(u);
    fb_beam_destroy(b);

    /* Simply supported, midspan load: PL^3 / (48 EI) and the sagging moment -PL/4. */
    const int ss[6] = {1, 1, 1, 1, 0, 0};
    b = line(8, L, &s);
    assert_int_equal(fb_beam_hold(b, 0, ss), FB_OK);
    assert_int_equal(fb_beam_hold(b, 8, ss), FB_OK);
    finish(b);
    n = fb_beam_dof_count(b);
    u = calloc((size_t)n, sizeof *u);
    const double down[6] = {0.0, 0.0, -P, 0.0, 0.0, 0.0};
    fb_beam_add_load(b, u, 4, down);
    static_solve(b, u);
    double mid[6];
    fb_beam_node_motion(b, u, 4, mid);
    rel(mid[2], -P * L * L * L / (48 * s.EIy), 1e-9, "simply supported midspan deflection");
    fb_beam_element_forces(b, u, 3, &f);
    rel(f.My[1], -P * L / 4, 1e-9, "simply supported midspan moment");
    free(u);
    fb_beam_destroy(b);
}

/* Shear flexibility (Timoshenko stiffness): a cantilever's tip under P deflects by
 * PL^3 / (3 EI) + PL / GA in both planes (exact at the nodes, 1e-9); the root moment is still
 * PL. */
static void test_shear_deflection(void** state) {
    (void)state;
    const double L = 10.0, P = 1000.0;
    fbBeamSection s = test_section();
    s.GAy = 3e7;
    s.GAz = 1e7;
    fbBeam* b = line(5, L, &s);
    assert_int_equal(fb_beam_hold(b, 0, ALL), FB_OK);
    finish(b);
    int n = fb_beam_dof_count(b);
    double* u = calloc((size_t)n, sizeof *u);
    const double load[6] = {0.0, P, -P, 0.0, 0.0, 0.0};
    fb_beam_add_load(b, u, 5, load);
    static_solve(b, u);
    double tip[6];
    fb_beam_node_motion(b, u, 5, tip);
    rel(tip[1], P * L * L * L / (3 * s.EIz) + P * L / s.GAy, 1e-9, "horizontal, with shear");
    rel(tip[2], -P * L * L * L / (3 * s.EIy) - P * L / s.GAz, 1e-9, "vertical, with shear");
    rel(tip[4], P * L * L / (2 * s.EIy), 1e-9, "slope, with shear");
    fbBeamForces f;
    fb_beam_element_forces(b, u, 0, &f);
    rel(f.My[0], P * L, 1e-9, "root moment, with shear");
    rel(f.Vz[0], -P, 1e-9, "root shear, with shear");
    free(u);
    fb_beam_destroy(b);
}

/* A beam of two spans 2L, simply supported at its ends, on a spring k at the middle, loaded
 * there by P: by hand, delta = P / (48 EI / (2L)^3 + k) = P / (6 EI / L^3 + k). */
static void test_beam_on_spring(void** state) {
    (void)state;
    const double L = 10.0, P = 1e4, k = 5e4;
    const int ss[6] = {1, 1, 1, 1, 0, 0};
    fbBeamSection s = test_section();
    fbBeam* b = line(8, 2 * L, &s);
    double K6[36] = {0};
    K6[6 * 2 + 2] = k;
    assert_int_equal(fb_beam_add_spring(b, 4, K6), FB_OK);
    assert_int_equal(fb_beam_hold(b, 0, ss), FB_OK);
    assert_int_equal(fb_beam_hold(b, 8, ss), FB_OK);
    finish(b);
    int n = fb_beam_dof_count(b);
    double* u = calloc((size_t)n, sizeof *u);
    const double down[6] = {0.0, 0.0, -P, 0.0, 0.0, 0.0};
    fb_beam_add_load(b, u, 4, down);
    static_solve(b, u);
    double mid[6];
    fb_beam_node_motion(b, u, 4, mid);
    rel(mid[2], -P / (6 * s.EIy / (L * L * L) + k), 1e-9, "deflection on the spring");
    free(u);
    fb_beam_destroy(b);
}

/* Two pontoons on a straight level girder of three spans a with fixed ends, each pontoon a
 * heave spring k (rho g A_wp of the default pontoon) at its body node, P down at pontoon 1.
 * By hand (fixed-fixed beam of length 3a): flexibilities f11 = f22 = 8 a^3 / (81 EI),
 * f12 = 11 a^3 / (162 EI); (I + k F) w = F p gives w2 = -P f12 / D and
 * w1 = -P (f11 (1 + k f11) - k f12^2) / D, D = (1 + k f11)^2 - (k f12)^2. */
static void test_two_pontoons(void** state) {
    (void)state;
    const double a = 125.0, P = 1e6, k = 1025.0 * 9.81 * 742.0;
    fbBridgeDef d = fb_bridge_def_default();
    d.length = 3 * a;
    d.radius = 0.0;
    d.pontoon_count = 2;
    d.heights[0] = d.heights[1] = 14.0;
    d.end_heights[0] = d.end_heights[1] = 14.0;
    d.zone_end[0] = d.length;
    d.zones[0].GAy = d.zones[0].GAz = 0.0; /* Euler-Bernoulli, as the hand formulas (the default
                                              girder's shear flexibility adds 1.3 % here) */
    fbBridge* br = NULL;
    char msg[256] = "";
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_OK);
    double K6[36] = {0};
    K6[6 * 2 + 2] = k;
    for (int i = 0; i < 2; ++i) {
        assert_int_equal(fb_beam_add_spring(br->beam, br->pontoons[i].body_node, K6), FB_OK);
    }
    finish(br->beam);
    int n = fb_beam_dof_count(br->beam);
    double* u = calloc((size_t)n, sizeof *u);
    const double down[6] = {0.0, 0.0, -P, 0.0, 0.0, 0.0};
    fb_beam_add_load(br->beam, u, br->pontoons[0].body_node, down);
    static_solve(br->beam, u);

    double EI = d.zones[0].EIy;
    double f11 = 8 * a * a * a / (81 * EI), f12 = 11 * a * a * a / (162 * EI);
    double D = (1 + k * f11) * (1 + k * f11) - (k * f12) * (k * f12);
    double w1 = -P * (f11 * (1 + k * f11) - k * f12 * f12) / D, w2 = -P * f12 / D;
    double m1[6], m2[6];
    fb_beam_node_motion(br->beam, u, br->pontoons[0].body_node, m1);
    fb_beam_node_motion(br->beam, u, br->pontoons[1].body_node, m2);
    rel(m1[2], w1, 1e-9, "pontoon 1 heave");
    rel(m2[2], w2, 1e-9, "pontoon 2 heave");
    free(u);
    fb_bridge_destroy(br);
}

/* A rigid link: a load P down at a point offset r = (0, 2, -5) m from a cantilever's tip acts as
 * P and the moment r x F = (-2P, 0, 0) at the tip, and the offset point moves as the rigid body
 * u_tip + theta x r. A mass given at the offset point equals fb_matrix_move's at the tip. */
static void test_rigid_link(void** state) {
    (void)state;
    const double L = 10.0, P = 1000.0, r[3] = {0.0, 2.0, -5.0};
    fbBeamSection s = test_section();
    fbBeam* b = line(4, L, &s);
    const double xs[3] = {L + r[0], r[1], r[2]};
    int slave = fb_beam_add_node(b, xs);
    assert_int_equal(fb_beam_add_rigid_link(b, 4, slave), FB_OK);
    assert_int_equal(fb_beam_hold(b, 0, ALL), FB_OK);
    assert_int_equal(fb_beam_hold(b, slave, ALL), FB_ERR_INVALID); /* a slave has no supports */
    finish(b);
    for (int k = 0; k < 6; ++k) {
        assert_int_equal(fb_beam_dof(b, slave, k), -1);
    }
    int n = fb_beam_dof_count(b);
    double* u = calloc((size_t)n, sizeof *u);
    const double down[6] = {0.0, 0.0, -P, 0.0, 0.0, 0.0};
    fb_beam_add_load(b, u, slave, down);
    static_solve(b, u);
    double tip[6], off[6];
    fb_beam_node_motion(b, u, 4, tip);
    fb_beam_node_motion(b, u, slave, off);
    rel(tip[2], -P * L * L * L / (3 * s.EIy), 1e-9, "tip deflection");
    rel(tip[3], -2 * P * L / s.GJ, 1e-9, "tip twist from r x F");
    rel(tip[4], P * L * L / (2 * s.EIy), 1e-9, "tip slope");
    /* Rigid-body motion of the offset point: theta x r. */
    near(off[0], tip[0] + tip[4] * r[2] - tip[5] * r[1], 1e-15, "offset ux");
    near(off[1], tip[1] + tip[5] * r[0] - tip[3] * r[2], 1e-15, "offset uy");
    near(off[2], tip[2] + tip[3] * r[1] - tip[4] * r[0], 1e-15, "offset uz");
    for (int k = 3; k < 6; ++k) {
        near(off[k], tip[k], 0.0, "offset rotation");
    }
    free(u);
    fb_beam_destroy(b);

    /* A 6x6 mass at the offset point against the same mass moved to the tip by fb_matrix_move. */
    double m6[36] = {0}, moved[36];
    m6[0] = m6[7] = m6[14] = 5e3;
    m6[21] = 1e4;
    m6[28] = 2e4;
    m6[35] = 3e4;
    m6[6 * 3 + 5] = m6[6 * 5 + 3] = 1e3;
    const double back[3] = {-r[0], -r[1], -r[2]};
    fb_matrix_move(m6, back, moved);
    fbBeam* b1 = line(4, L, &s);
    fbBeam* b2 = line(4, L, &s);
    int s1 = fb_beam_add_node(b1, xs);
    assert_int_equal(fb_beam_add_rigid_link(b1, 4, s1), FB_OK);
    assert_int_equal(fb_beam_add_mass(b1, s1, m6), FB_OK);
    assert_int_equal(fb_beam_add_mass(b2, 4, moved), FB_OK);
    assert_int_equal(fb_beam_hold(b1, 0, ALL), FB_OK);
    assert_int_equal(fb_beam_hold(b2, 0, ALL), FB_OK);
    finish(b1);
    finish(b2);
    const fbBeamBand* M1 = fb_beam_mass(b1);
    const fbBeamBand* M2 = fb_beam_mass(b2);
    assert_int_equal(M1->n, M2->n);
    assert_int_equal(M1->kd, M2->kd);
    for (int i = 0; i < (M1->kd + 1) * M1->n; ++i) {
        near(M1->ab[i], M2->ab[i], 1e-9 * 1e5, "mass at the slave vs moved");
    }
    fb_beam_destroy(b1);
    fb_beam_destroy(b2);
}

/* A lone node with a spring and a lumped mass: each dof's frequency sqrt(k / m) exactly. */
static void test_lumped_mass_spring(void** state) {
    (void)state;
    fbBeam* b = NULL;
    assert_int_equal(fb_beam_create(&b), FB_OK);
    const double x[3] = {1.0, 2.0, 3.0};
    int node = fb_beam_add_node(b, x);
    double k6[36] = {0}, m6[36] = {0};
    const double k[6] = {1e5, 2e5, 4e5, 1e7, 3e7, 9e7}, m[6] = {1e3, 1e3, 1e3, 2e4, 2e4, 2e4};
    for (int i = 0; i < 6; ++i) {
        k6[7 * i] = k[i];
        m6[7 * i] = m[i];
    }
    assert_int_equal(fb_beam_add_spring(b, node, k6), FB_OK);
    assert_int_equal(fb_beam_add_mass(b, node, m6), FB_OK);
    finish(b);
    fbBeamMode modes[6];
    assert_int_equal(fb_beam_modes(b, fb_beam_stiffness(b), fb_beam_mass(b), 6, modes, NULL),
                     FB_OK);
    double w[6];
    for (int i = 0; i < 6; ++i) {
        w[i] = sqrt(k[i] / m[i]);
    }
    /* sorted: 10, 14.1, 20, 22.4, 38.7, 67.1 rad/s */
    const int order[6] = {0, 1, 2, 3, 4, 5};
    double sorted[6];
    for (int i = 0; i < 6; ++i) {
        sorted[i] = w[order[i]];
    }
    for (int i = 1; i < 6; ++i) {
        for (int j = i; j > 0 && sorted[j] < sorted[j - 1]; --j) {
            double t = sorted[j];
            sorted[j] = sorted[j - 1];
            sorted[j - 1] = t;
        }
    }
    for (int i = 0; i < 6; ++i) {
        rel(modes[i].omega, sorted[i], 1e-12, "sqrt(k/m)");
        rel(modes[i].period, 2 * PI / sorted[i], 1e-12, "period");
    }
    fb_beam_destroy(b);
}

/* Rayleigh damping: with a, b from two targets (2 % at mode 1, 5 % at mode 3 of a cantilever),
 * phi^T C phi / (2 w) equals the targets at those modes (1e-9) and a / (2w) + b w / 2 at the
 * others. */
static void test_rayleigh(void** state) {
    (void)state;
    fbBeamSection s = test_section();
    fbBeam* b = line(10, 10.0, &s);
    assert_int_equal(fb_beam_hold(b, 0, ALL), FB_OK);
    finish(b);
    int n = fb_beam_dof_count(b), count = 6;
    fbBeamMode modes[6];
    double* shapes = malloc((size_t)n * count * sizeof *shapes);
    double* cphi = malloc((size_t)n * sizeof *cphi);
    assert_int_equal(fb_beam_modes(b, fb_beam_stiffness(b), fb_beam_mass(b), count, modes, shapes),
                     FB_OK);
    double a = 0, c = 0;
    fb_beam_rayleigh(modes[0].omega, 0.02, modes[3].omega, 0.05, &a, &c);
    fbBeamBand* C = NULL;
    assert_int_equal(fb_beam_band_create(b, &C), FB_OK);
    fb_beam_band_combine(C, a, fb_beam_mass(b), c, fb_beam_stiffness(b), 0.0, NULL);
    for (int r = 0; r < count; ++r) {
        const double* phi = shapes + (size_t)n * r;
        fb_beam_band_multiply(C, phi, cphi);
        double q = 0.0;
        for (int i = 0; i < n; ++i) {
            q += phi[i] * cphi[i];
        }
        double zeta = q / (2 * modes[r].omega);
        double expect = a / (2 * modes[r].omega) + c * modes[r].omega / 2;
        rel(zeta, expect, 1e-9, "modal damping ratio");
        if (r == 0) {
            rel(zeta, 0.02, 1e-9, "zeta at w1");
        }
        if (r == 3) {
            rel(zeta, 0.05, 1e-9, "zeta at w2");
        }
    }
    fb_beam_band_destroy(C);
    free(shapes);
    free(cphi);
    fb_beam_destroy(b);
}

/* A curved bridge of `pontoons` pontoons with the default girder, heave springs and masses at
 * the pontoons; finished. */
static fbBridge* small_bridge(int pontoons, int add_pontoons) {
    fbBridgeDef d = fb_bridge_def_default();
    d.pontoon_count = pontoons;
    d.length = 125.0 * (pontoons + 1);
    d.zone_end[0] = d.length;
    d.radius = d.length > 5000.0 * PI ? 0.0 : 5000.0;
    fbBridge* br = NULL;
    char msg[256] = "";
    if (fb_bridge_create(&d, &br, msg, sizeof msg) != FB_OK) {
        fail_msg("fb_bridge_create: %s", msg);
    }
    if (add_pontoons) {
        double k6[36] = {0}, m6[36] = {0};
        k6[14] = 7.46e6;
        k6[21] = 2.0e9;
        k6[28] = 1.0e8;
        m6[0] = m6[7] = m6[14] = 3.8e6;
        m6[21] = 9e8;
        m6[28] = 9e7;
        m6[35] = 9e8;
        for (int i = 0; i < pontoons; ++i) {
            assert_int_equal(fb_beam_add_spring(br->beam, br->pontoons[i].body_node, k6), FB_OK);
            assert_int_equal(fb_beam_add_mass(br->beam, br->pontoons[i].body_node, m6), FB_OK);
        }
    }
    finish(br->beam);
    return br;
}

/* The band's matrix written out dense (n x n, row-major). */
static double* dense(const fbBeamBand* A) {
    int n = A->n, ld = A->kd + 1;
    double* d = calloc((size_t)n * n, sizeof *d);
    for (int j = 0; j < n; ++j) {
        for (int i = j; i <= j + A->kd && i < n; ++i) {
            d[(size_t)n * i + j] = d[(size_t)n * j + i] = A->ab[(i - j) + (size_t)ld * j];
        }
    }
    return d;
}

/* Dense Cholesky solve in place (a overwritten by its factor). */
static void dense_solve(double* a, int n, double* x) {
    for (int j = 0; j < n; ++j) {
        double s = a[(size_t)n * j + j];
        for (int k = 0; k < j; ++k) {
            s -= a[(size_t)n * j + k] * a[(size_t)n * j + k];
        }
        assert_true(s > 0);
        a[(size_t)n * j + j] = sqrt(s);
        for (int i = j + 1; i < n; ++i) {
            double t = a[(size_t)n * i + j];
            for (int k = 0; k < j; ++k) {
                t -= a[(size_t)n * i + k] * a[(size_t)n * j + k];
            }
            a[(size_t)n * i + j] = t / a[(size_t)n * j + j];
        }
    }
    for (int i = 0; i < n; ++i) {
        double t = x[i];
        for (int k = 0; k < i; ++k) {
            t -= a[(size_t)n * i + k] * x[k];
        }
        x[i] = t / a[(size_t)n * i + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        double t = x[i];
        for (int k = i + 1; k < n; ++k) {
            t -= a[(size_t)n * k + i] * x[k];
        }
        x[i] = t / a[(size_t)n * i + i];
    }
}

/* The band solve of an effective matrix a M + b C + c K (the Newmark one: 4/dt^2 M + 2/dt C + K,
 * C Rayleigh) and the band product against dense ones on a 6-pontoon bridge: 1e-10 relative. */
static void test_band_vs_dense(void** state) {
    (void)state;
    fbBridge* br = small_bridge(6, 1);
    const fbBeam* b = br->beam;
    int n = fb_beam_dof_count(b);
    fbBeamBand *C = NULL, *E = NULL;
    assert_int_equal(fb_beam_band_create(b, &C), FB_OK);
    assert_int_equal(fb_beam_band_create(b, &E), FB_OK);
    double ra, rb, dt = 0.1;
    fb_beam_rayleigh(0.1, 0.005, 1.0, 0.005, &ra, &rb);
    fb_beam_band_combine(C, ra, fb_beam_mass(b), rb, fb_beam_stiffness(b), 0.0, NULL);
    fb_beam_band_combine(E, 4 / (dt * dt), fb_beam_mass(b), 2 / dt, C, 1.0, fb_beam_stiffness(b));
    double* a = dense(E);
    double* x = malloc((size_t)n * sizeof *x);
    double* y = malloc((size_t)n * sizeof *y);
    double* z = malloc((size_t)n * sizeof *z);
    for (int i = 0; i < n; ++i) {
        x[i] = sin(0.37 * i) + 0.1 * cos(1.3 * i);
    }

    /* Product: band against dense. */
    fb_beam_band_multiply(E, x, y);
    double ymax = 0.0, err = 0.0;
    for (int i = 0; i < n; ++i) {
        double t = 0.0;
        for (int j = 0; j < n; ++j) {
            t += a[(size_t)n * i + j] * x[j];
        }
        err = fmax(err, fabs(t - y[i]));
        ymax = fmax(ymax, fabs(t));
    }
    assert_true(err <= 1e-12 * ymax);

    /* Solve: band (dpbtrf/dpbtrs) against dense Cholesky; and it recovers x. */
    memcpy(z, y, (size_t)n * sizeof *z);
    assert_int_equal(fb_beam_band_factor(E), FB_OK);
    assert_int_equal(fb_beam_band_solve(E, y, 1), FB_OK);
    dense_solve(a, n, z);
    double xmax = 0.0;
    err = 0.0;
    double err_x = 0.0;
    for (int i = 0; i < n; ++i) {
        err = fmax(err, fabs(y[i] - z[i]));
        err_x = fmax(err_x, fabs(y[i] - x[i]));
        xmax = fmax(xmax, fabs(x[i]));
    }
    assert_true(err <= 1e-10 * xmax);
    assert_true(err_x <= 1e-8 * xmax);
    assert_int_equal(fb_beam_band_solve(C, y, 1), FB_ERR_INVALID); /* not factored */
    free(a);
    free(x);
    free(y);
    free(z);
    fb_beam_band_destroy(C);
    fb_beam_band_destroy(E);
    fb_bridge_destroy(br);
}

/* The bands for fast products and solves (fbBeamBandDiag, fbBeamBandLdl) on the Newmark matrix
 * of 6-pontoon and 1-pontoon bridges (n from 2 kd and up, so the rows near both ends are taken
 * one at a time): the product equals fb_beam_band_multiply bit for bit (the same sums in the
 * same order); the solve equals dpbtrs's to 1e-12 relative (another order of the same sums:
 * rounding of a matrix whose condition is about 1e4) and recovers x to 1e-8 as dpbtrs does. */
static void test_band_fast(void** state) {
    (void)state;
    for (int pontoons = 1; pontoons <= 6; pontoons += 5) {
        fbBridge* br = small_bridge(pontoons, 1);
        const fbBeam* b = br->beam;
        int n = fb_beam_dof_count(b);
        assert_true(n >= 2 * fb_beam_bandwidth(b));
        fbBeamBand* E = NULL;
        assert_int_equal(fb_beam_band_create(b, &E), FB_OK);
        double dt = 0.1;
        fb_beam_band_combine(E, 4 / (dt * dt), fb_beam_mass(b), 0.0, NULL, 1.0,
                             fb_beam_stiffness(b));
        double* x = malloc((size_t)n * sizeof *x);
        double* y = malloc((size_t)n * sizeof *y);
        double* y2 = malloc((size_t)n * sizeof *y2);
        for (int i = 0; i < n; ++i) {
            x[i] = sin(0.37 * i) + 0.1 * cos(1.3 * i);
        }
        fbBeamBandDiag* D = NULL;
        assert_int_equal(fb_beam_band_diag_create(E, &D), FB_OK);
        fb_beam_band_multiply(E, x, y);
        fb_beam_band_diag_multiply(D, x, y2);
        assert_memory_equal(y, y2, (size_t)n * sizeof *y);

        fbBeamBandLdl* F = NULL;
        assert_int_equal(fb_beam_band_ldl_create(E, &F), FB_ERR_INVALID); /* not factored */
        assert_int_equal(fb_beam_band_factor(E), FB_OK);
        assert_int_equal(fb_beam_band_ldl_create(E, &F), FB_OK);
        memcpy(y2, y, (size_t)n * sizeof *y);
        assert_int_equal(fb_beam_band_solve(E, y, 1), FB_OK);
        fb_beam_band_ldl_solve(F, y2);
        double err = 0.0, err_x = 0.0, xmax = 0.0;
        for (int i = 0; i < n; ++i) {
            err = fmax(err, fabs(y2[i] - y[i]));
            err_x = fmax(err_x, fabs(y2[i] - x[i]));
            xmax = fmax(xmax, fabs(x[i]));
        }
        assert_true(err <= 1e-12 * xmax);
        assert_true(err_x <= 1e-8 * xmax);
        fb_beam_band_ldl_set(F, E); /* a refill gives the same */
        memcpy(y, y2, (size_t)n * sizeof *y);
        fb_beam_band_multiply(fb_beam_mass(b), x, y2); /* some other right-hand side */
        memcpy(y, y2, (size_t)n * sizeof *y);
        fb_beam_band_ldl_solve(F, y);
        fb_beam_band_solve(E, y2, 1);
        err = 0.0;
        double ymax = 0.0;
        for (int i = 0; i < n; ++i) {
            err = fmax(err, fabs(y2[i] - y[i]));
            ymax = fmax(ymax, fabs(y2[i]));
        }
        assert_true(err <= 1e-12 * ymax);
        fb_beam_band_ldl_destroy(F);
        fb_beam_band_diag_destroy(D);
        free(x);
        free(y);
        free(y2);
        fb_beam_band_destroy(E);
        fb_bridge_destroy(br);
    }
}

/* The bandwidth does not grow with the number of spans (10, 20, 40 pontoons: the same kd, n
 * linear in the pontoon count), and reverse Cuthill-McKee finds it when nodes come scrambled. */
static void test_bandwidth_linear(void** state) {
    (void)state;
    int kd[3], n[3];
    const int counts[3] = {10, 20, 40};
    for (int i = 0; i < 3; ++i) {
        fbBridge* br = small_bridge(counts[i], 0);
        kd[i] = fb_beam_bandwidth(br->beam);
        n[i] = fb_beam_dof_count(br->beam);
        fb_bridge_destroy(br);
    }
    assert_int_equal(kd[0], 11);
    assert_int_equal(kd[1], kd[0]);
    assert_int_equal(kd[2], kd[0]);
    assert_int_equal(n[2] - n[1], 2 * (n[1] - n[0]));
    assert_int_equal(n[0], 6 * ((10 + 1) * 4 - 1));

    /* A straight member of 60 nodes added in a scrambled order (i -> 17 i mod 61 is a
     * permutation): still kd = 11. */
    fbBeamSection s = test_section();
    fbBeam* b = NULL;
    assert_int_equal(fb_beam_create(&b), FB_OK);
    int id[61];
    for (int i = 0; i < 61; ++i) {
        int pos = (17 * i) % 61;
        double x[3] = {pos * 1.0, 0.0, 0.0};
        id[pos] = fb_beam_add_node(b, x);
    }
    for (int i = 0; i < 60; ++i) {
        assert_true(fb_beam_add_element(b, id[i], id[i + 1], &s, UP) >= 0);
    }
    assert_int_equal(fb_beam_hold(b, id[0], ALL), FB_OK);
    finish(b);
    assert_int_equal(fb_beam_bandwidth(b), 11);
    fb_beam_destroy(b);
}

/* Undamped free vibration by the Newmark average-acceleration rule (factor 4/dt^2 M + K once,
 * one band solve per step): the energy 1/2 v^T M v + 1/2 u^T K u stays constant to 1e-9 over
 * 100 periods of the first mode (the rule conserves it exactly for a linear system; what is
 * left is rounding). The coupled solver's energy test (issue 6) is the lead's. */
static void test_newmark_energy(void** state) {
    (void)state;
    fbBeamSection s = test_section();
    fbBeam* b = line(10, 10.0, &s);
    assert_int_equal(fb_beam_hold(b, 0, ALL), FB_OK);
    finish(b);
    int n = fb_beam_dof_count(b);
    fbBeamMode mode;
    assert_int_equal(fb_beam_modes(b, fb_beam_stiffness(b), fb_beam_mass(b), 1, &mode, NULL),
                     FB_OK);
    double dt = mode.period / 40.0;
    const fbBeamBand* K = fb_beam_stiffness(b);
    const fbBeamBand* M = fb_beam_mass(b);
    fbBeamBand *E = NULL, *Mf = NULL;
    assert_int_equal(fb_beam_band_create(b, &E), FB_OK);
    assert_int_equal(fb_beam_band_create(b, &Mf), FB_OK);
    fb_beam_band_combine(E, 4 / (dt * dt), M, 1.0, K, 0.0, NULL);
    fb_beam_band_combine(Mf, 1.0, M, 0.0, NULL, 0.0, NULL);
    assert_int_equal(fb_beam_band_factor(E), FB_OK);
    assert_int_equal(fb_beam_band_factor(Mf), FB_OK);

    /* Start from the static shape of a tip load in both planes and a twist, at rest. */
    double* u = calloc((size_t)n, sizeof *u);
    double* v = calloc((size_t)n, sizeof *v);
    double* acc = calloc((size_t)n, sizeof *acc);
    double* r = calloc((size_t)n, sizeof *r);
    double* w = calloc((size_t)n, sizeof *w);
    const double load[6] = {1e4, 1e3, -1e3, 200.0, 0.0, 0.0};
    fb_beam_add_load(b, u, 10, load);
    static_solve(b, u);
    fb_beam_band_multiply(K, u, acc);
    for (int i = 0; i < n; ++i) {
        acc[i] = -acc[i];
    }
    assert_int_equal(fb_beam_band_solve(Mf, acc, 1), FB_OK);

    double e0 = 0.0, worst = 0.0;
    long steps = 100 * 40;
    for (long step = 0; step <= steps; ++step) {
        /* Energy now. */
        double e = 0.0;
        fb_beam_band_multiply(K, u, w);
        for (int i = 0; i < n; ++i) {
            e += 0.5 * u[i] * w[i];
        }
        fb_beam_band_multiply(M, v, w);
        for (int i = 0; i < n; ++i) {
            e += 0.5 * v[i] * w[i];
        }
        if (step == 0) {
            e0 = e;
        }
        worst = fmax(worst, fabs(e / e0 - 1.0));
        if (step == steps) {
            break;
        }

        /* One step: (4/dt^2 M + K) u1 = M (4/dt^2 u + 4/dt v + a). */
        for (int i = 0; i < n; ++i) {
            w[i] = 4 / (dt * dt) * u[i] + 4 / dt * v[i] + acc[i];
        }
        fb_beam_band_multiply(M, w, r);
        assert_int_equal(fb_beam_band_solve(E, r, 1), FB_OK);
        for (int i = 0; i < n; ++i) {
            double a1 = 4 / (dt * dt) * (r[i] - u[i]) - 4 / dt * v[i] - acc[i];
            v[i] += 0.5 * dt * (acc[i] + a1);
            acc[i] = a1;
            u[i] = r[i];
        }
    }
    if (!(worst <= 1e-9)) {
        fail_msg("energy drift %.3g over 100 periods", worst);
    }
    free(u);
    free(v);
    free(acc);
    free(r);
    free(w);
    fb_beam_band_destroy(E);
    fb_beam_band_destroy(Mf);
    fb_beam_destroy(b);
}

/* The default bridge: 38 pontoons 125 m apart on a 5000 m arc (feet on the circle about
 * (0, R)), headings across the girder, the column feet at the deck and the body nodes at the
 * waterline moving rigidly with the girder, the profile at the pontoons; 20 modes named. */
static void test_default_bridge(void** state) {
    (void)state;
    fbBridgeDef d = fb_bridge_def_default();
    assert_int_equal(d.pontoon_count, 38);
    fbBridge* br = NULL;
    char msg[256] = "";
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_OK);
    assert_int_equal(br->pontoon_count, 38);
    assert_int_equal(br->girder_node_count, 39 * 4 + 1);
    const double R = d.radius;
    for (int i = 0; i < 38; ++i) {
        const fbBridgePontoon* p = br->pontoons + i;
        near(p->station, 125.0 * (i + 1), 1e-9, "station");
        near(hypot(p->foot[0], p->foot[1] - R), R, 1e-6, "foot on the arc");
        near(p->foot[2], 3.5, 0.0, "foot at the deck");
        near(p->body[2], 0.0, 0.0, "body origin at the waterline");
        double phi = p->station / R * 180.0 / PI;
        near(p->heading, phi + 90.0, 1e-9, "heading across the girder");
        double g[3];
        fb_beam_node_position(br->beam, p->girder_node, g);
        near(g[0], p->foot[0], 1e-9, "girder over the pontoon (x)");
        double h = p->station < 1500.0 ? 14.0 + 22.0 * (1.0 - p->station / 1500.0) : 14.0;
        near(g[2], h, 1e-9, "girder height");
    }
    finish(br->beam);

    /* A rigid rotation of a girder node about its tangent moves the body node sideways. */
    int n = fb_beam_dof_count(br->beam);
    double* u = calloc((size_t)n, sizeof *u);
    const fbBridgePontoon* p = br->pontoons + 10;
    for (int k = 3; k < 6; ++k) {
        u[fb_beam_dof(br->beam, p->girder_node, k)] = 1e-3 * p->tangent[k - 3];
    }
    double m[6], g[3];
    fb_beam_node_motion(br->beam, u, p->body_node, m);
    fb_beam_node_position(br->beam, p->girder_node, g);
    /* The body node moves by theta x r, r = (0, 0, -h) from the girder node. */
    double th[3] = {1e-3 * p->tangent[0], 1e-3 * p->tangent[1], 0.0};
    double rr[3] = {0.0, 0.0, -g[2]};
    near(m[0], th[1] * rr[2] - th[2] * rr[1], 1e-15, "body ux");
    near(m[1], th[2] * rr[0] - th[0] * rr[2], 1e-15, "body uy");
    near(m[2], 0.0, 1e-15, "body uz");
    free(u);

    /* 20 modes: positive, increasing, shares summing to 1; the first vertical. */
    fbBeamMode modes[20];
    assert_int_equal(fb_beam_modes(br->beam, fb_beam_stiffness(br->beam), fb_beam_mass(br->beam),
                                   20, modes, NULL),
                     FB_OK);
    for (int i = 0; i < 20; ++i) {
        assert_true(modes[i].omega > 0);
        if (i > 0) {
            assert_true(modes[i].omega >= modes[i - 1].omega);
        }
        near(modes[i].share[0] + modes[i].share[1] + modes[i].share[2], 1.0, 1e-12, "shares");
    }
    assert_int_equal(modes[0].direction, FB_BEAM_VERTICAL);
    assert_string_equal(fb_beam_direction_name(FB_BEAM_TORSION), "torsion");
    fb_bridge_destroy(br);

    /* Columns as beam elements: the column foot is its own node with dofs. */
    d.rigid_columns = 0;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_OK);
    finish(br->beam);
    assert_true(fb_beam_dof(br->beam, br->pontoons[0].foot_node, 2) >= 0);
    assert_int_equal(fb_beam_dof(br->beam, br->pontoons[0].body_node, 2), -1);
    assert_true(fb_beam_bandwidth(br->beam) < 30);
    fb_bridge_destroy(br);
}

/* A torsion mode of a straight bridge with pontoons is named torsion; shares of a pure mode. */
static void test_mode_names(void** state) {
    (void)state;
    fbBeamSection s = test_section();
    fbBeam* b = line(16, 10.0, &s);
    assert_int_equal(fb_beam_hold(b, 0, ALL), FB_OK);
    finish(b);
    fbBeamMode modes[40];
    int n = fb_beam_dof_count(b);
    double* shapes = malloc((size_t)n * 40 * sizeof *shapes);
    assert_int_equal(fb_beam_modes(b, fb_beam_stiffness(b), fb_beam_mass(b), 40, modes, shapes),
                     FB_OK);
    int seen[3] = {0, 0, 0};
    for (int i = 0; i < 40; ++i) {
        int f = family(b, shapes + (size_t)n * i);
        fbBeamDirection expect = f == 2   ? FB_BEAM_VERTICAL
                                 : f == 3 ? FB_BEAM_TORSION
                                          : FB_BEAM_HORIZONTAL;
        assert_int_equal(modes[i].direction, expect);
        assert_true(modes[i].share[expect] > 0.999);
        seen[expect]++;
    }
    assert_true(seen[0] > 0 && seen[1] > 0 && seen[2] > 0);
    free(shapes);
    fb_beam_destroy(b);
}

/* Bad input is a status with a sentence naming the field. */
static void test_invalid(void** state) {
    (void)state;
    fbBridgeDef d = fb_bridge_def_default();
    fbBridge* br = NULL;
    char msg[256] = "";
    /* By field and value, with the range of range.h (the case schema's too). */
    d.elements_per_span = 3;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_ERR_INVALID);
    assert_string_equal(msg, "elements_per_span = 3: must be in [4, 1000]");
    d = fb_bridge_def_default();
    d.girder_depth = -1.0;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_ERR_INVALID);
    assert_string_equal(msg, "girder_depth = -1: must be in (0, inf) m");
    d = fb_bridge_def_default();
    d.rigid_columns = 0;
    d.column_elements = 101;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_ERR_INVALID);
    assert_string_equal(msg, "column_elements = 101: must be in [1, 100]");
    d = fb_bridge_def_default();
    d.zones[0].GAz = -1.0;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_ERR_INVALID);
    assert_string_equal(msg, "zones[0].GAz = -1: must be in [0, inf) N");
    d = fb_bridge_def_default();
    d.radius = 1000.0;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "radius"));
    d = fb_bridge_def_default();
    d.stations[0] = 500.0;
    d.stations[1] = 400.0;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "stations"));
    d = fb_bridge_def_default();
    d.heights[0] = 2.0;
    assert_int_equal(fb_bridge_create(&d, &br, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "heights"));
    assert_null(br);

    /* The model's own checks. */
    fbBeamSection s = test_section();
    fbBeam* b = line(2, 1.0, &s);
    const double along[3] = {2.0, 0.0, 0.0};
    assert_int_equal(fb_beam_add_element(b, 0, 1, &s, along), FB_ERR_INVALID);
    assert_int_equal(fb_beam_add_element(b, 0, 0, &s, UP), FB_ERR_INVALID);
    fbBeamSection bad = s;
    bad.GJ = 0.0;
    assert_int_equal(fb_beam_add_element(b, 0, 1, &bad, UP), FB_ERR_INVALID);
    assert_int_equal(fb_beam_add_rigid_link(b, 0, 1), FB_OK);
    assert_int_equal(fb_beam_add_rigid_link(b, 1, 0), FB_ERR_INVALID); /* a cycle */
    double k6[36] = {0};
    k6[1] = 1.0; /* not symmetric */
    assert_int_equal(fb_beam_add_spring(b, 2, k6), FB_ERR_INVALID);
    finish(b);
    assert_int_equal(fb_beam_finish(b, msg, sizeof msg), FB_ERR_INVALID);
    const double x[3] = {0, 0, 0};
    assert_int_equal(fb_beam_add_node(b, x), FB_ERR_INVALID);
    fbBeamMode mode;
    assert_int_equal(fb_beam_modes(b, fb_beam_stiffness(b), fb_beam_mass(b), 0, &mode, NULL),
                     FB_ERR_INVALID);
    fb_beam_destroy(b);

    /* A mechanism (nothing held) is not positive definite. */
    b = line(2, 1.0, &s);
    finish(b);
    fbBeamBand* K = NULL;
    assert_int_equal(fb_beam_band_create(b, &K), FB_OK);
    fb_beam_band_combine(K, 1.0, fb_beam_stiffness(b), 0.0, NULL, 0.0, NULL);
    assert_int_equal(fb_beam_band_factor(K), FB_ERR_NUMERIC);
    fb_beam_band_destroy(K);
    fb_beam_destroy(b);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cantilever_frequencies),
        cmocka_unit_test(test_simply_supported_frequencies),
        cmocka_unit_test(test_static_deflections),
        cmocka_unit_test(test_shear_deflection),
        cmocka_unit_test(test_beam_on_spring),
        cmocka_unit_test(test_two_pontoons),
        cmocka_unit_test(test_rigid_link),
        cmocka_unit_test(test_lumped_mass_spring),
        cmocka_unit_test(test_rayleigh),
        cmocka_unit_test(test_band_vs_dense),
        cmocka_unit_test(test_band_fast),
        cmocka_unit_test(test_bandwidth_linear),
        cmocka_unit_test(test_newmark_energy),
        cmocka_unit_test(test_default_bridge),
        cmocka_unit_test(test_mode_names),
        cmocka_unit_test(test_invalid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
