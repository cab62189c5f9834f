/* Tests of the state-space radiation memory (radiation_ss.h): a known rational transfer function
 * recovered by the fit (order, poles, K^(0) = 0, passivity), the exact discretisation against
 * the closed-form response to a ramp, the fits of the WAMIT hemisphere and of pontoon53 (every
 * pair fitted within the tolerance or dropped, poles stable, the body passive), and bad input. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <freeboard/hydro.h>
#include <freeboard/radiation_ss.h>
#include <freeboard/wamit.h>

#include "internal.h"

#define SPHERE FB_TEST_DATA_DIR "/wamit/sphere/sphere"
#define PONTOON53 FB_DATA_DIR "/hydro/pontoon53/pontoon53"

/* Asserts |a - b| <= tol with a readable message. */
static void near(double a, double b, double tol, const char* what) {
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%s: %.12g vs %.12g (difference %.3g, tolerance %.3g)", what, a, b, fabs(a - b),
                 tol);
    }
}

/* The analytic kernel: K(s) = r s / ((s + a1)(s + a2)) + c s / (s^2 + 2 z w0 s + w0^2), passive
 * (each term's real part at s = i w is >= 0), K(0) = 0, relative degree 1, four poles -a1, -a2,
 * -z w0 +- i w0 sqrt(1 - z^2). Values of a heave-like kernel [N s/m]. */
static const double R1 = 2.0e5, A1 = 0.3, A2 = 2.0, CC = 4.0e5, Z0 = 0.25, W0 = 1.2;

static void analytic(double w, double* re, double* im) {
    /* s = i w: r s / ((s + a1)(s + a2)) and c s / (s^2 + 2 z w0 s + w0^2), complex arithmetic by
     * hand. */
    double dr = A1 * A2 - w * w, di = w * (A1 + A2); /* (s + a1)(s + a2) */
    double nr = 0.0, ni = R1 * w;
    double d = dr * dr + di * di;
    double t1r = (nr * dr + ni * di) / d, t1i = (ni * dr - nr * di) / d;
    double er = W0 * W0 - w * w, ei = 2.0 * Z0 * W0 * w;
    double mr = 0.0, mi = CC * w, e = er * er + ei * ei;
    double t2r = (mr * er + mi * ei) / e, t2i = (mi * er - mr * ei) / e;
    *re = t1r + t2r;
    *im = t1i + t2i;
}

/* A radiation table of the analytic kernel in (1, 1): 200 frequencies 0.05..5 rad/s, A_inf 1e5
 * kg, B = Re K, A = A_inf + Im K / w. Free with fb_radiation_free. */
static void analytic_table(fbRadiation* rad, double A_inf[36]) {
    memset(rad, 0, sizeof *rad);
    memset(A_inf, 0, 36 * sizeof A_inf[0]);
    A_inf[0] = 1.0e5;
    rad->count = 200;
    rad->w = calloc(200, sizeof *rad->w);
    rad->A = calloc(200 * 36, sizeof *rad->A);
    rad->B = calloc(200 * 36, sizeof *rad->B);
    assert_non_null(rad->w);
    assert_non_null(rad->A);
    assert_non_null(rad->B);
    for (int k = 0; k < 200; ++k) {
        double w = 0.05 * pow(100.0, k / 199.0), re, im;
        analytic(w, &re, &im);
        rad->w[k] = w;
        rad->B[36 * k] = re;
        rad->A[36 * k] = A_inf[0] + im / w;
    }
}

/* The fit recovers the known rational function: order 4 at a tolerance of 1e-8, its poles to
 * 1e-6 relative (the data are exact, so vector fitting converges to the true poles; observed
 * 1e-12 or better), K^(0) = 0 to 1e-8 of the peak (the sum of the r / p, each up to 2 million
 * times larger, cancels: observed 8e-10), passive, K^ equal to K at frequencies off the table
 * (1e-6 of the peak). */
static void test_analytic_recovered(void** state) {
    (void)state;
    fbRadiation rad;
    double A_inf[36];
    analytic_table(&rad, A_inf);
    fbStateSpaceDef def = fb_state_space_def_default();
    def.tolerance = 1e-8;
    fbRadiationFit* fit = NULL;
    char msg[256] = "";
    assert_int_equal(fb_radiation_fit_create(&rad, A_inf, NULL, &def, &fit, msg, sizeof msg),
                     FB_OK);
    assert_int_equal(fit->pair_count, 1);
    const fbRadiationPair* p = fit->pairs;
    assert_int_equal(p->kind, FB_SS_FITTED);
    assert_int_equal(p->order, 4);
    assert_int_equal(p->damping, 0);
    assert_true(p->error < 1e-8);
    assert_true(fit->passive);

    /* The poles: two real, one pair. */
    double want_re[3] = {-A1, -A2, -Z0 * W0}, want_im[3] = {0.0, 0.0, W0 * sqrt(1.0 - Z0 * Z0)};
    assert_int_equal(p->mode_count, 3);
    for (int k = 0; k < 3; ++k) {
        int found = 0;
        for (int m = 0; m < 3; ++m) {
            double dr = p->pole[2 * m] - want_re[k], di = p->pole[2 * m + 1] - want_im[k];
            found |= sqrt(dr * dr + di * di) < 1e-6 * hypot(want_re[k], want_im[k]);
        }
        if (!found) {
            fail_msg("pole %g + %gi not recovered", want_re[k], want_im[k]);
        }
    }
    double re, im, peak = 0.0;
    fb_radiation_pair_eval(p, 1e-9, &re, &im);
    for (int k = 0; k < 200; ++k) {
        peak = fmax(peak, rad.B[36 * k]);
    }
    near(hypot(re, im), 0.0, 1e-8 * peak, "K^(0)");
    double ws[3] = {0.01, 0.777, 20.0};
    for (int k = 0; k < 3; ++k) {
        double ar, ai;
        analytic(ws[k], &ar, &ai);
        fb_radiation_pair_eval(p, ws[k], &re, &im);
        near(re, ar, 1e-6 * peak, "Re K^ off the table");
        near(im, ai, 1e-6 * peak, "Im K^ off the table");
    }
    near(fit->A_inf_fit[0], 1.0e5, 1e-6 * 1.0e5, "the fit's own A_inf");
    fb_radiation_fit_destroy(fit);
    fb_radiation_free(&rad);
}

/* The exact discretisation: for v(t) = t (linear in every step, so the scheme is exact) the
 * memory term y(t_n) = integral_0^t K(t - tau) tau dtau = sum_m Re(c_m (e^{p t} - 1 - p t) /
 * p^2) at every step, to 1e-9 of its largest value over 300 steps of 0.1 s (round-off of the
 * recursion; observed about 1e-13). */
static void test_discretisation_exact(void** state) {
    (void)state;
    fbRadiation rad;
    double A_inf[36];
    analytic_table(&rad, A_inf);
    fbStateSpaceDef def = fb_state_space_def_default();
    def.tolerance = 1e-8;
    fbRadiationFit* fit = NULL;
    char msg[256] = "";
    assert_int_equal(fb_radiation_fit_create(&rad, A_inf, NULL, &def, &fit, msg, sizeof msg),
                     FB_OK);
    const double dt = 0.1;
    fbRadiationStep* step = NULL;
    assert_int_equal(fb_radiation_step_create(fit, dt, &step), FB_OK);
    int nz = fb_radiation_step_states(step);
    assert_int_equal(nz, 6);
    double z[6] = {0}, D[36], v0[6] = {0}, v1[6] = {0}, hist[6];
    fb_radiation_step_instant(step, D);
    const fbRadiationPair* p = fit->pairs;
    double worst = 0.0, top = 0.0;
    for (int n = 0; n < 300; ++n) {
        v0[0] = n * dt;
        v1[0] = (n + 1) * dt;
        fb_radiation_step_history(step, z, v0, hist);
        double y = hist[0] + D[0] * v1[0];
        fb_radiation_step_advance(step, z, v0, v1);
        /* The closed form at t = (n + 1) dt. */
        double t = (n + 1) * dt, exact = 0.0;
        for (int m = 0; m < p->mode_count; ++m) {
            double pr = p->pole[2 * m], pi = p->pole[2 * m + 1];
            double k = pi > 0.0 ? 2.0 : 1.0, cr = k * p->residue[2 * m],
                   ci = k * p->residue[2 * m + 1];
            double er = exp(pr * t) * cos(pi * t) - 1.0 - pr * t,
                   ei = exp(pr * t) * sin(pi * t) - pi * t;
            double p2r = pr * pr - pi * pi, p2i = 2.0 * pr * pi, d = p2r * p2r + p2i * p2i;
            double qr = (er * p2r + ei * p2i) / d, qi = (ei * p2r - er * p2i) / d;
            exact += cr * qr - ci * qi;
        }
        worst = fmax(worst, fabs(y - exact));
        top = fmax(top, fabs(exact));
    }
    assert_true(top > 0.0);
    if (!(worst <= 1e-9 * top)) {
        fail_msg("discretisation: %.3g off on a largest value %.3g", worst, top);
    }
    fb_radiation_step_destroy(step);
    fb_radiation_fit_destroy(fit);
    fb_radiation_free(&rad);
}

/* Fits a WAMIT body with the memory's A_inf and the defaults (length L [m]); checks every pair
 * is fitted within the tolerance or dropped, the poles in Re < 0, K^(0) = 0, and the passivity
 * over the grid; returns the fit. */
static fbRadiationFit* fit_wamit(const char* prefix, double L, int threads, int* fitted,
                                 int* dropped) {
    fbWamitData wd;
    char msg[512] = "";
    if (fb_wamit_load(prefix, 1025.0, 9.81, 1.0, NULL, &wd, msg, sizeof msg) != FB_OK) {
        fail_msg("%s: %s", prefix, msg);
    }
    fbMemory* mem = NULL;
    assert_int_equal(fb_memory_create(&wd.radiation, 0.1, 40.0, &mem, NULL, msg, sizeof msg),
                     FB_OK);
    fbStateSpaceDef def = fb_state_space_def_default();
    def.length = L;
    def.threads = threads;
    fbRadiationFit* fit = NULL;
    assert_int_equal(
        fb_radiation_fit_create(&wd.radiation, mem->A_inf, NULL, &def, &fit, msg, sizeof msg),
        FB_OK);
    *fitted = *dropped = 0;
    for (int p = 0; p < fit->pair_count; ++p) {
        const fbRadiationPair* pr = fit->pairs + p;
        if (pr->kind == FB_SS_DROPPED) {
            ++*dropped;
            continue;
        }
        if (pr->kind != FB_SS_FITTED) {
            fail_msg("%s (%d, %d) fell back: %s", prefix, pr->i + 1, pr->j + 1, pr->reason);
        }
        ++*fitted;
        assert_true(pr->error >= 0.0 && pr->error <= def.tolerance);
        assert_true(pr->order - pr->damping <= def.max_order);
        for (int m = 0; m < pr->mode_count; ++m) {
            assert_true(pr->pole[2 * m] < 0.0);
        }
        double re, im;
        fb_radiation_pair_eval(pr, 1e-9, &re, &im);
        near(hypot(re, im), 0.0, 1e-9 * pr->norm, "K^(0)");
    }
    assert_true(fit->passive);
    assert_true(fit->passivity_min >= -1e-7);
    fb_memory_destroy(mem);
    fb_wamit_free(&wd);
    return fit;
}

/* The hemisphere (about its waterline centre, L = 5 m, its radius): surge, sway and heave
 * fitted, every other pair dropped (a sphere's pressure passes through its centre, so its roll,
 * pitch and yaw radiate nothing: noise in the data, 1e-5 and below). */
static void test_sphere(void** state) {
    (void)state;
    int fitted, dropped;
    fbRadiationFit* fit = fit_wamit(SPHERE, 5.0, 1, &fitted, &dropped);
    assert_int_equal(fitted, 3);
    for (int p = 0; p < fit->pair_count; ++p) {
        const fbRadiationPair* pr = fit->pairs + p;
        int diag_translation = pr->i == pr->j && pr->i < 3;
        assert_int_equal(pr->kind == FB_SS_FITTED, diag_translation);
    }
    fb_radiation_fit_destroy(fit);
}

/* pontoon53 (L = 27.24 m, the square root of its waterplane area): its ten pairs fitted (surge
 * and pitch, sway and roll coupled), none dropped. */
static void test_pontoon53(void** state) {
    (void)state;
    int fitted, dropped;
    fbRadiationFit* fit = fit_wamit(PONTOON53, 27.24, 1, &fitted, &dropped);
    assert_int_equal(fit->pair_count, 10);
    assert_int_equal(fitted, 10);
    assert_int_equal(dropped, 0);

    /* The pairs fitted and the passivity checked in 2 and in 3 threads: the same fits and the
     * same check, bit for bit. */
    for (int threads = 2; threads <= 3; ++threads) {
        fbRadiationFit* par = fit_wamit(PONTOON53, 27.24, threads, &fitted, &dropped);
        assert_int_equal(par->pair_count, fit->pair_count);
        for (int p = 0; p < fit->pair_count; ++p) {
            const fbRadiationPair *a = fit->pairs + p, *b = par->pairs + p;
            assert_int_equal(a->kind, b->kind);
            assert_int_equal(a->order, b->order);
            assert_int_equal(a->mode_count, b->mode_count);
            assert_true(a->error == b->error);
            assert_memory_equal(a->pole, b->pole, 2 * (size_t)a->mode_count * sizeof *a->pole);
            assert_memory_equal(a->residue, b->residue,
                                2 * (size_t)a->mode_count * sizeof *a->residue);
        }
        assert_true(par->passivity_min == fit->passivity_min);
        assert_true(par->passivity_w == fit->passivity_w);
        fb_radiation_fit_destroy(par);
    }
    fb_radiation_fit_destroy(fit);
}

/* Bad definitions and tables are refused with the key named. */
static void test_bad_input(void** state) {
    (void)state;
    fbRadiation rad;
    double A_inf[36];
    analytic_table(&rad, A_inf);
    fbStateSpaceDef def = fb_state_space_def_default();
    fbRadiationFit* fit = NULL;
    char msg[256] = "";
    def.tolerance = 0.0;
    assert_int_equal(fb_radiation_fit_create(&rad, A_inf, NULL, &def, &fit, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_string_equal(msg, "tolerance = 0: must be in (0, 1)");
    def = fb_state_space_def_default();
    def.max_order = 1;
    assert_int_equal(fb_radiation_fit_create(&rad, A_inf, NULL, &def, &fit, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_string_equal(msg, "max_order = 1: must be in [2, 30]");
    def = fb_state_space_def_default();
    rad.w[5] = rad.w[4];
    assert_int_equal(fb_radiation_fit_create(&rad, A_inf, NULL, &def, &fit, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_null(fit);
    fb_radiation_free(&rad);
    fbRadiationFit empty = {0};
    fbRadiationStep* step = NULL;
    assert_int_equal(fb_radiation_step_create(&empty, 0.0, &step), FB_ERR_INVALID);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_analytic_recovered),
        cmocka_unit_test(test_discretisation_exact),
        cmocka_unit_test(test_sphere),
        cmocka_unit_test(test_pontoon53),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
