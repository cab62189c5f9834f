/* Bridge modes with the pontoons' added mass: constant, A_inf, A(w) at one frequency, or A(w)
 * iterated to each mode's own frequency (docs/theory.md, "Bridge modes and the added mass").
 *
 * The iteration needs the i-th eigenvalue of (K, M(w)) many times and its shape once: the
 * eigenvalue comes from LAPACK dsbgvx without vectors (band reduction and bisection by index,
 * O(n kd^2) work instead of the O(n^3) that forming the transformation for vectors costs), the
 * shape at the end from inverse iteration on K - lambda M(w) (general band LU, dgbtrf/dgbtrs).
 * LAPACK is called through its Fortran interface (lapack.h).
 */
#include <freeboard/bridge_modes.h>

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/sim.h>

#include "internal.h"
#include "lapack.h"

/* Inverse iterations for a shape, and the residual |K phi - lambda M phi| / |K phi| accepted:
 * 1e-8, or what the eigenvalue solve can deliver when that is more. A backward-stable solve
 * gives lambda to about eps (|K| + |lambda| |M|) |phi|^2 / (phi^T M phi) [LAPACK Users' Guide,
 * section 4.10], so the residual of its shape cannot fall below about
 * eps (|K| + |lambda| |M|) |phi| / |K phi|, which for a slow mode of a stiff model (columns as
 * beams) is above 1e-8; INVERSE_SAFETY allows for the constant of that bound (the Bjornafjorden
 * bridge with beam columns on the WAMIT hemisphere: mode 1 reaches 1.2e-7 against a bound of
 * 1.2e-7 with the constant 1). The iteration still aims at 1e-8. */
#define INVERSE_ITERATIONS 8
#define INVERSE_RESIDUAL 1e-8
#define INVERSE_SAFETY 10.0

const char* fb_bridge_modes_added_mass_name(fbModesAddedMass choice) {
    switch (choice) {
        case FB_MODES_CONSTANT:
            return "constant";
        case FB_MODES_INFINITE:
            return "infinite";
        case FB_MODES_FIXED:
            return "fixed";
        case FB_MODES_ITERATED:
            return "iterated";
    }
    return "unknown";
}

fbBridgeModesDef fb_bridge_modes_def_default(void) {
    fbBridgeModesDef d;
    memset(&d, 0, sizeof d);
    d.added_mass = FB_MODES_CONSTANT;
    d.tolerance = 1e-6;
    d.max_iterations = 50;
    return d;
}

/* G = Q^T S Q with Q = diag(R, R) (R's rows the body axes in the global frame) and S the
 * symmetric part of A: a body-frame 6x6 matrix in the global frame, as bridge_sim.c does. */
static void rotate_block(const double R[9], const double A[36], double G[36]) {
    double S[36];
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            S[6 * i + j] = 0.5 * (A[6 * i + j] + A[6 * j + i]);
        }
    }
    fb_bridge_rotate_block(R, S, G);
}

/* x^T y over n values. */
static double dot(const double* x, const double* y, int n) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
        s += x[i] * y[i];
    }
    return s;
}

/* The work of one solve: the problem, the mass band at the current frequency, LAPACK's arrays. */
typedef struct Work {
    const fbBeam* beam;
    const fbBeamBand* K;
    const fbBeamBand* M0;
    int nb;
    const fbModesBody* bodies;
    int n, kd;
    fbBeamBand* M;      /* M0 + the bodies' added mass at the current frequency */
    double *ab, *bb;    /* copies of K and M for dsbgvx (it overwrites them) */
    double *work, *lu;  /* 7 n; (3 kd + 1) n: the LU of K - sigma M in general band storage */
    int *iwork, *ifail; /* 5 n; n (ipiv of the LU too) */
    double *v, *y;      /* n each */
} Work;

static void work_free(Work* w) {
    fb_beam_band_destroy(w->M);
    free(w->ab);
    free(w->bb);
    free(w->work);
    free(w->lu);
    free(w->iwork);
    free(w->ifail);
    free(w->v);
    free(w->y);
}

static fbStatus work_init(Work* w, const fbBeam* beam, const fbBeamBand* K, const fbBeamBand* M0,
                          int nb, const fbModesBody* bodies) {
    memset(w, 0, sizeof *w);
    w->beam = beam;
    w->K = K;
    w->M0 = M0;
    w->nb = nb;
    w->bodies = bodies;
    w->n = K->n;
    w->kd = K->kd;
    size_t n = (size_t)w->n, ld = (size_t)w->kd + 1;
    if (fb_beam_band_create(beam, &w->M) != FB_OK) {
        return FB_ERR_NOMEM;
    }
    w->ab = malloc(ld * n * sizeof(double));
    w->bb = malloc(ld * n * sizeof(double));
    w->work = malloc(7 * n * sizeof(double));
    w->lu = malloc((3 * (size_t)w->kd + 1) * n * sizeof(double));
    w->iwork = malloc(5 * n * sizeof(int));
    w->ifail = malloc(n * sizeof(int));
    w->v = malloc(n * sizeof(double));
    w->y = malloc(n * sizeof(double));
    if (!w->ab || !w->bb || !w->work || !w->lu || !w->iwork || !w->ifail || !w->v || !w->y) {
        return FB_ERR_NOMEM;
    }
    return FB_OK;
}

/* The added mass a table gives: A_inf (infinite), else A(w) (fb_radiation_at: linear, held at
 * the ends). */
static void table_added_mass(const fbRadiation* r, int infinite, double omega, double A[36]) {
    if (infinite) {
        memcpy(A, r->A_inf, 36 * sizeof(double));
    } else {
        double B[36];
        fb_radiation_at(r, omega, A, B);
    }
}

/* w->M = M0 + sum_b Q_b^T A_b Q_b with every body's A at omega (or A_inf; or, with `top`, at
 * its table's highest frequency). */
static void mass_at(Work* w, int infinite, int top, double omega) {
    fb_beam_band_combine(w->M, 1.0, w->M0, 0.0, NULL, 0.0, NULL);
    for (int b = 0; b < w->nb; ++b) {
        const fbRadiation* r = w->bodies[b].radiation;
        double A[36], G[36];
        table_added_mass(r, infinite, top ? r->w[r->count - 1] : omega, A);
        rotate_block(w->bodies[b].axes, A, G);
        fb_beam_band_add_block(w->beam, w->M, w->bodies[b].node, G);
    }
}

/* The index-th eigenvalue (0 = lowest) of K phi = lambda M phi with the current M, without its
 * vector. */
static fbStatus eigenvalue(Work* w, int index, double* lambda) {
    int n = w->n, ka = w->kd, kb = w->M->kd, lda = ka + 1, ldb = kb + 1;
    memcpy(w->ab, w->K->ab, (size_t)lda * (size_t)n * sizeof(double));
    memcpy(w->bb, w->M->ab, (size_t)ldb * (size_t)n * sizeof(double));
    int il = index + 1, iu = index + 1, m = 0, info = 0, one = 1;
    double vl = 0.0, vu = 0.0, abstol = 2.0 * dlamch_("S", 1), q = 0.0, z = 0.0, ev[1];
    dsbgvx_("N", "I", "L", &n, &ka, &kb, w->ab, &lda, w->bb, &ldb, &q, &one, &vl, &vu, &il, &iu,
            &abstol, &m, ev, &z, &one, w->work, w->iwork, w->ifail, &info, 1, 1, 1);
    if (info != 0 || m != 1) {
        return FB_ERR_NUMERIC;
    }
    *lambda = ev[0];
    return FB_OK;
}

/* The shape of eigenvalue lambda of (K, current M) by inverse iteration on K - lambda M from
 * `start` (a guess, n values) plus a small fixed perturbation (so that it is never orthogonal to
 * the shape sought), normalised to phi^T M phi = 1 and signed so that phi^T M start >= 0. */
/* The infinity norm (the largest absolute row sum) of a symmetric band in lower storage. */
static double band_norm(const fbBeamBand* b, int n, int kd, double* rows) {
    const int ld = kd + 1;
    memset(rows, 0, (size_t)n * sizeof *rows);
    for (int j = 0; j < n; ++j) {
        int last = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j; i <= last; ++i) {
            double a = fabs(b->ab[(i - j) + (size_t)ld * j]);
            rows[i] += a;
            if (i != j) {
                rows[j] += a;
            }
        }
    }
    double norm = 0.0;
    for (int i = 0; i < n; ++i) {
        norm = fmax(norm, rows[i]);
    }
    return norm;
}

static fbStatus inverse_iteration(Work* w, double lambda, const double* start, double* phi,
                                  double* reached) {
    const int n = w->n, kd = w->kd, ldab = 3 * kd + 1, ld = kd + 1;
    const double* Kb = w->K->ab;
    const double* Mb = w->M->ab;
    double sigma = lambda;
    int info = 1;
    for (int attempt = 0; attempt < 4 && info != 0; ++attempt) {
        /* K - sigma M in general band storage (kl = ku = kd): A(i, j) at lu[2 kd + i - j + ldab j].
         */
        memset(w->lu, 0, (size_t)ldab * (size_t)n * sizeof(double));
        for (int j = 0; j < n; ++j) {
            int last = j + kd < n - 1 ? j + kd : n - 1;
            for (int i = j; i <= last; ++i) {
                double a = Kb[(i - j) + (size_t)ld * j] - sigma * Mb[(i - j) + (size_t)ld * j];
                w->lu[2 * kd + i - j + (size_t)ldab * j] = a;
                w->lu[2 * kd + j - i + (size_t)ldab * i] = a;
            }
        }
        dgbtrf_(&n, &n, &kd, &kd, w->lu, &ldab, w->ifail, &info);
        if (info < 0) {
            return FB_ERR_NUMERIC;
        }
        /* An exactly singular pivot: move the shift off the eigenvalue a little. */
        sigma = lambda * (1.0 + 1e-12 * (attempt + 1)) + (lambda == 0.0 ? 1e-12 : 0.0);
    }
    if (info != 0) {
        return FB_ERR_NUMERIC;
    }
    double top = 0.0;
    for (int i = 0; i < n; ++i) {
        top = fmax(top, fabs(start[i]));
    }
    top = top > 0.0 ? top : 1.0;
    for (int i = 0; i < n; ++i) {
        phi[i] = start[i] + 1e-3 * top * sin(1.7 * i + 0.3);
    }
    /* The residual the eigenvalue solve allows (the norms of K and M; w->v as scratch). */
    double norm_K = band_norm(w->K, n, kd, w->v), norm_M = band_norm(w->M, n, kd, w->v);
    double allowed = INVERSE_RESIDUAL;
    double residual = INFINITY;
    for (int it = 0; it < INVERSE_ITERATIONS && !(residual <= INVERSE_RESIDUAL); ++it) {
        /* Solve (K - sigma M) v = M phi, then normalise. */
        fb_beam_band_multiply(w->M, phi, w->v);
        int one = 1;
        dgbtrs_("N", &n, &kd, &kd, &one, w->lu, &ldab, w->ifail, w->v, &n, &info, 1);
        if (info != 0) {
            return FB_ERR_NUMERIC;
        }
        fb_beam_band_multiply(w->M, w->v, w->y);
        double norm = sqrt(fabs(dot(w->v, w->y, n)));
        if (!(norm > 0.0) || !isfinite(norm)) {
            return FB_ERR_NUMERIC;
        }
        for (int i = 0; i < n; ++i) {
            phi[i] = w->v[i] / norm;
        }
        /* Residual |K phi - lambda M phi| / |K phi|. */
        fb_beam_band_multiply(w->K, phi, w->v);
        fb_beam_band_multiply(w->M, phi, w->y);
        double r2 = 0.0, k2 = 0.0, p2 = 0.0;
        for (int i = 0; i < n; ++i) {
            double r = w->v[i] - lambda * w->y[i];
            r2 += r * r;
            k2 += w->v[i] * w->v[i];
            p2 += phi[i] * phi[i];
        }
        residual = k2 > 0.0 ? sqrt(r2 / k2) : sqrt(r2);
        double floor_ = INVERSE_SAFETY * DBL_EPSILON * (norm_K + fabs(lambda) * norm_M) * sqrt(p2) /
                        (k2 > 0.0 ? sqrt(k2) : 1.0);
        allowed = fmax(INVERSE_RESIDUAL, floor_);
    }
    *reached = residual;
    if (!(residual <= allowed)) {
        return FB_ERR_NUMERIC;
    }
    fb_beam_band_multiply(w->M, start, w->y);
    if (dot(phi, w->y, n) < 0.0) {
        for (int i = 0; i < n; ++i) {
            phi[i] = -phi[i];
        }
    }
    return FB_OK;
}

/* 1 when omega lies outside some body's table. */
static int outside_tables(const Work* w, double omega) {
    for (int b = 0; b < w->nb; ++b) {
        const fbRadiation* r = w->bodies[b].radiation;
        if (omega < r->w[0] || omega > r->w[r->count - 1]) {
            return 1;
        }
    }
    return 0;
}

/* A mode's frequency, period and shares from its eigenvalue and shape (current M). */
static void describe(Work* w, double lambda, const double* phi, fbBeamMode* mode) {
    double lam = lambda > 0.0 ? lambda : 0.0;
    mode->omega = sqrt(lam);
    mode->period = lam > 0.0 ? 2.0 * FB_PI / mode->omega : INFINITY;
    fb_beam_band_multiply(w->M, phi, w->y);
    mode->direction = fb_beam_mode_shares(w->beam, phi, w->y, mode->share);
}

/* Mode `index` iterated to its own frequency from the start frequency omega0: the safeguarded
 * secant iteration on g(w) = sqrt(lambda_index(w)) - w (a fixed-point step where no secant is
 * possible, bisection of the bracket [g > 0, g < 0] where the secant leaves it). The evaluation
 * with the smallest |g| / w is kept: its frequency in *omega_added, its eigenvalue in *lambda. */
static fbStatus iterate_mode(Work* w, const fbBridgeModesDef* def, int index, double omega0,
                             double* omega_added, double* lambda, int* iterations, int* converged,
                             double* change) {
    double wk = omega0 > 0.0 ? omega0 : 1e-3;
    double w_prev = NAN, g_prev = NAN, lo = 0.0, hi = INFINITY;
    double best_change = INFINITY;
    *converged = 0;
    *iterations = 0;
    for (int it = 1; it <= def->max_iterations; ++it) {
        mass_at(w, 0, 0, wk);
        double lam;
        fbStatus st = eigenvalue(w, index, &lam);
        if (st != FB_OK) {
            return st;
        }
        *iterations = it;
        double F = sqrt(lam > 0.0 ? lam : 0.0), g = F - wk, c = fabs(g) / wk;
        if (c < best_change) {
            best_change = c;
            *omega_added = wk;
            *lambda = lam;
        }
        if (c <= def->tolerance) {
            *converged = 1;
            break;
        }
        if (!(F > 0.0)) {
            /* A mode without stiffness at this frequency: its fixed point is w = 0, where A is
             * the table's lowest frequency's (held below it). */
            mass_at(w, 0, 0, 0.0);
            st = eigenvalue(w, index, lambda);
            if (st != FB_OK) {
                return st;
            }
            *omega_added = 0.0;
            *converged = !(*lambda > 0.0);
            best_change = *converged ? 0.0 : INFINITY;
            break;
        }
        /* The bracket: g > 0 below the fixed point, g < 0 above it. */
        if (g > 0.0 && wk > lo) {
            lo = wk;
        }
        if (g < 0.0 && wk < hi) {
            hi = wk;
        }
        double next = F;
        if (isfinite(w_prev) && g != g_prev) {
            next = wk - g * (wk - w_prev) / (g - g_prev);
        }
        if (!(next > lo && next < hi) || !isfinite(next)) {
            next = isfinite(hi) && lo > 0.0 ? 0.5 * (lo + hi) : F;
        }
        w_prev = wk;
        g_prev = g;
        wk = next;
    }
    *change = best_change;
    return FB_OK;
}

fbStatus fb_bridge_modes_solve(const fbBeam* beam, const fbBeamBand* K, const fbBeamBand* M0,
                               int body_count, const fbModesBody* bodies,
                               const fbBridgeModesDef* def, int count, fbBridgeMode* modes,
                               double* shapes, char* msg, size_t msg_size) {
    assert(beam != NULL && K != NULL && M0 != NULL && def != NULL && modes != NULL);
    assert(body_count == 0 || bodies != NULL);
    const int n = K->n;
    const fbModesAddedMass choice = def->added_mass;

    /* The definition and the tables. */
    if (count < 1 || count > n) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "modes: the count %d is outside [1, %d]",
                       count, n);
    }
    if (M0->n != n || M0->kd != K->kd || K->factored || M0->factored) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "modes: K and M must be bands of the model, not factored");
    }
    if (choice != FB_MODES_CONSTANT && choice != FB_MODES_INFINITE && choice != FB_MODES_FIXED &&
        choice != FB_MODES_ITERATED) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "modes: unknown added-mass choice %d",
                       (int)choice);
    }
    if (choice == FB_MODES_FIXED && !(def->frequency > 0.0 && isfinite(def->frequency))) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "modes: a fixed added-mass frequency must be > 0 rad/s (got %g)",
                       def->frequency);
    }
    if (choice == FB_MODES_ITERATED && (!(def->tolerance > 0.0 && def->tolerance <= 0.01) ||
                                        def->max_iterations < 1 || def->max_iterations > 1000)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "modes: the iteration needs a tolerance in (0, 0.01] (got %g) and "
                       "1..1000 iterations (got %d)",
                       def->tolerance, def->max_iterations);
    }
    int all_inf = 1;
    for (int b = 0; choice != FB_MODES_CONSTANT && b < body_count; ++b) {
        const fbRadiation* r = bodies[b].radiation;
        if (!r || r->count < 1) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "modes: body %d has no table of A(w) (the %s added mass needs one)",
                           b + 1, fb_bridge_modes_added_mass_name(choice));
        }
        if (bodies[b].node < 0 || bodies[b].node >= fb_beam_node_count(beam)) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "modes: body %d has no node %d", b + 1,
                           bodies[b].node);
        }
        all_inf = all_inf && r->has_A_inf;
    }
    if (choice != FB_MODES_CONSTANT && body_count < 1) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "modes: the %s added mass needs bodies with tables of A(w)",
                       fb_bridge_modes_added_mass_name(choice));
    }
    if (choice == FB_MODES_INFINITE && !all_inf) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "modes: the infinite-frequency added mass needs A_inf in every table "
                       "(WAMIT's PER = 0 rows)");
    }

    Work w;
    fbStatus st = work_init(&w, beam, K, M0, choice == FB_MODES_CONSTANT ? 0 : body_count, bodies);
    fbBeamMode* start = calloc((size_t)count, sizeof *start);
    double* start_shapes = malloc((size_t)n * (size_t)count * sizeof(double));
    double* phi = malloc((size_t)n * sizeof(double));
    if (st != FB_OK || !start || !start_shapes || !phi) {
        st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge modes");
        goto done;
    }

    /* The start solution (the answer itself unless iterated): the added mass of the choice, or,
     * for the iteration, A_inf where every table has it, else A at each table's top. */
    double omega_fixed = choice == FB_MODES_FIXED      ? def->frequency
                         : choice == FB_MODES_INFINITE ? INFINITY
                                                       : NAN;
    mass_at(&w, choice == FB_MODES_INFINITE || (choice == FB_MODES_ITERATED && all_inf),
            choice == FB_MODES_ITERATED && !all_inf, def->frequency);
    st = fb_beam_modes(beam, K, w.M, count, start, start_shapes);
    if (st != FB_OK) {
        fb_fail(st, msg, msg_size,
                "modes: the eigen-analysis failed (%s): the mass must be positive definite",
                fb_status_str(st));
        goto done;
    }
    for (int r = 0; r < count; ++r) {
        fbBridgeMode* m = modes + r;
        memset(m, 0, sizeof *m);
        m->mode = start[r];
        m->omega_added = omega_fixed;
        m->omega_start = start[r].omega;
        m->converged = 1;
        m->mac_start = 1.0;
        m->outside_table = choice == FB_MODES_FIXED && outside_tables(&w, def->frequency);
    }
    if (choice != FB_MODES_ITERATED) {
        if (shapes) {
            memcpy(shapes, start_shapes, (size_t)n * (size_t)count * sizeof(double));
        }
        goto done;
    }

    /* Each mode by its index, then its shape at the frequency found. */
    for (int r = 0; r < count; ++r) {
        fbBridgeMode* m = modes + r;
        double lam = 0.0;
        st = iterate_mode(&w, def, r, start[r].omega, &m->omega_added, &lam, &m->iterations,
                          &m->converged, &m->change);
        if (st == FB_OK) {
            mass_at(&w, 0, 0, m->omega_added);
            st =
                inverse_iteration(&w, lam, start_shapes + (size_t)n * (size_t)r, phi, &m->residual);
        }
        if (st != FB_OK) {
            fb_fail(st, msg, msg_size, "modes: mode %d: the eigen-analysis failed (%s)", r + 1,
                    fb_status_str(st));
            goto done;
        }
        describe(&w, lam, phi, &m->mode);
        m->outside_table = outside_tables(&w, m->omega_added);
        /* MAC against the start shape of the same index (w.y holds M phi). */
        const double* s = start_shapes + (size_t)n * (size_t)r;
        double ps = dot(s, w.y, n), pp = dot(phi, w.y, n);
        fb_beam_band_multiply(w.M, s, w.v);
        double ss = dot(s, w.v, n);
        m->mac_start = pp > 0.0 && ss > 0.0 ? ps * ps / (pp * ss) : 0.0;
        if (shapes) {
            memcpy(shapes + (size_t)n * (size_t)r, phi, (size_t)n * sizeof(double));
        }
    }

done:
    free(start);
    free(start_shapes);
    free(phi);
    work_free(&w);
    return st;
}

fbStatus fb_bridge_modes(const fbBridgeSim* model, const fbRadiation* radiation,
                         const fbBridgeModesDef* def, int count, fbBridgeMode* modes,
                         double* shapes, char* msg, size_t msg_size) {
    assert(model != NULL && def != NULL && modes != NULL);
    const fbBridge* bridge = fb_bridge_sim_bridge(model);
    const fbBeam* beam = bridge->beam;
    const fbBeamBand* K = fb_bridge_sim_stiffness(model);
    const fbBeamBand* M = fb_bridge_sim_mass(model);
    if (def->added_mass == FB_MODES_CONSTANT) {
        return fb_bridge_modes_solve(beam, K, M, 0, NULL, def, count, modes, shapes, msg, msg_size);
    }
    if (!radiation) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "modes: the %s added mass needs frequency-dependent A(w) (hydro.wamit)",
                       fb_bridge_modes_added_mass_name(def->added_mass));
    }

    /* M0: the model's mass without the added mass each pontoon was built with; each pontoon a
     * body at its body node, its axes from its heading (beam.h, fbBridgePontoon.body_node). */
    const int np = bridge->pontoon_count;
    fbBeamBand* M0 = NULL;
    fbModesBody* bodies = calloc((size_t)np, sizeof *bodies);
    if (!bodies || fb_beam_band_create(beam, &M0) != FB_OK) {
        free(bodies);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the bridge modes");
    }
    fb_beam_band_combine(M0, 1.0, M, 0.0, NULL, 0.0, NULL);
    for (int p = 0; p < np; ++p) {
        const fbBridgePontoon* pt = bridge->pontoons + p;
        fbModesBody* b = bodies + p;
        double h = pt->heading * FB_PI / 180.0;
        const double R[9] = {sin(h), -cos(h), 0.0, cos(h), sin(h), 0.0, 0.0, 0.0, 1.0};
        memcpy(b->axes, R, sizeof R);
        b->node = pt->body_node;
        b->radiation = radiation;
        double A[36], G[36];
        fb_sim_added_mass(fb_bridge_sim_pontoon(model, p), A);
        rotate_block(R, A, G);
        for (int i = 0; i < 36; ++i) {
            G[i] = -G[i];
        }
        fb_beam_band_add_block(beam, M0, b->node, G);
    }
    fbStatus st =
        fb_bridge_modes_solve(beam, K, M0, np, bodies, def, count, modes, shapes, msg, msg_size);
    fb_beam_band_destroy(M0);
    free(bodies);
    return st;
}
