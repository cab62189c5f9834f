/* The linear frequency-domain response of the baseline model, one pontoon or a bridge, and
 * Rice's statistics (spectral.h; docs/theory.md, "The frequency domain"). */
#include <freeboard/spectral.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "forcing.h"
#include "internal.h"
#include "spectral_band.h"
#include "spectral_plan.h"

typedef double complex cplx;

#define NCH FB_FORCING_MAX_CHANNELS
#define LINEARISED 8 /* the standard deviations iterated; then the fluid's two */
#define SQRT2 1.41421356237309504880
#define EULER_E 2.71828182845904523536

fbSpectralDef fb_spectral_def_default(void) {
    fbSpectralDef d;
    memset(&d, 0, sizeof d);
    d.tolerance = 1e-4;
    d.max_iterations = 200;
    d.refine = 1;
    return d;
}

/* ---- Statistics ----------------------------------------------------------------------------- */

double fb_rice_rate(double m0, double m2, double mu, double level) {
    if (!(m0 > 0.0) || !(m2 > 0.0)) {
        return 0.0;
    }
    double d = level - mu;
    return sqrt(m2 / m0) / (2.0 * FB_PI) * exp(-d * d / (2.0 * m0));
}

double fb_spectral_tz(double m0, double m2) {
    return m2 > 0.0 ? 2.0 * FB_PI * sqrt(m0 / m2) : NAN;
}

double fb_spectral_expected_max(double m0, double m2, double mu, double duration) {
    double sigma = sqrt(fmax(m0, 0.0));
    double n = m0 > 0.0 && m2 > 0.0 ? sqrt(m2 / m0) / (2.0 * FB_PI) * duration : 0.0;
    if (!(n > EULER_E)) {
        return mu + sigma;
    }
    double r = sqrt(2.0 * log(n));
    return mu + sigma * (r + 0.5772156649015329 / r);
}

/* ---- The stochastic linearisation of drag --------------------------------------------------- */

/* E|U + r| for r normal with standard deviation s. */
static double mean_abs(double U, double s) {
    double a = fabs(U);
    if (!(s > 0.0)) {
        return a;
    }
    return s * sqrt(2.0 / FB_PI) * exp(-0.5 * a * a / (s * s)) + a * erf(a / (s * SQRT2));
}

/* E[|U + r| (U + r)] for r normal with standard deviation s. */
static double mean_quadratic(double U, double s) {
    double a = fabs(U), sign = U < 0.0 ? -1.0 : 1.0;
    if (!(s > 0.0)) {
        return U * a;
    }
    return sign * ((a * a + s * s) * erf(a / (s * SQRT2)) +
                   a * s * sqrt(2.0 / FB_PI) * exp(-0.5 * a * a / (s * s)));
}

/* ---- The model's pieces --------------------------------------------------------------------- */

/* One pontoon: its linear model, unit loads per component, the linearisation, the responses. */
typedef struct Body {
    const fbSim* sim;
    fbSimLinear lin;
    const fbDeck* deck;
    int cells;
    double an0;       /* alpha; the cells' nu from the deck */
    double R[9];      /* rows: the body axes in the global frame (bridge) */
    double Gu[8][36]; /* bridge: the equivalent damping's blocks in the global frame per unit
                         drag across, along, then per unit quadratic damping of each dof */
    int node;         /* body node (bridge) */
    cplx* exc;        /* J x 6 wave excitation (body frame) per unit amplitude factor [N, N m] */
    cplx* u;          /* J x 2 fluid velocity at mid-draft, the same */
    cplx* rows; /* J x (cells + 1): each component's cell and origin elevations per unit factor,
                   or NULL (read from the forcing) */
    cplx* X;    /* J x 6 motion (body frame) of the last pass */
    double sigma[FB_SPECTRAL_SIGMAS];
    double sum[FB_SPECTRAL_SIGMAS]; /* variances gathered in a pass */
    double ceq[2], qeq[6];          /* equivalent drag and quadratic damping */
} Body;

typedef struct Ctx {
    int np;
    Body* b;
    int J;      /* components */
    double* w;  /* J frequencies */
    int F;      /* distinct frequencies */
    int* order; /* J component indices by frequency */
    int* start; /* F + 1: each frequency's first place in order */
    int max_group;
    const double* scale; /* per component amplitude factor, or NULL */
    double* var;         /* F x np x FB_SPECTRAL_SIGMAS: each frequency's part of the variances
                            the last pass gathered (fbSpectralResult.variance_w) */
    int nw;              /* distinct frequencies of all components */
    double* wall;        /* nw, increasing [rad/s] */
    double* rre;         /* scratch rows (forcing rows) */
    double* rim;
} Ctx;

static void ctx_free(Ctx* c) {
    for (int p = 0; c->b && p < c->np; ++p) {
        free(c->b[p].exc);
        free(c->b[p].u);
        free(c->b[p].rows);
        free(c->b[p].X);
    }
    free(c->b);
    free(c->w);
    free(c->var);
    free(c->wall);
    free(c->order);
    free(c->start);
    free(c->rre);
    free(c->rim);
}

/* The frequency groups: the components sorted by frequency, equal frequencies together. */
typedef struct Pair {
    double w;
    int j;
} Pair;

static int pair_cmp(const void* a, const void* b) {
    const Pair* x = a;
    const Pair* y = b;
    return x->w < y->w ? -1 : x->w > y->w ? 1 : (x->j > y->j) - (x->j < y->j);
}

static fbStatus ctx_groups(Ctx* c) {
    size_t J = (size_t)(c->J > 0 ? c->J : 1);
    Pair* pairs = malloc(J * sizeof *pairs);
    if (!c->order) {
        c->order = malloc(J * sizeof *c->order);
        c->start = malloc((J + 1) * sizeof *c->start);
    }
    if (!pairs || !c->order || !c->start) {
        free(pairs);
        return FB_ERR_NOMEM;
    }
    /* Components whose amplitude factor is zero are left out. */
    int active = 0;
    for (int j = 0; j < c->J; ++j) {
        if (!c->scale || c->scale[j] != 0.0) {
            pairs[active++] = (Pair){c->w[j], j};
        }
    }
    qsort(pairs, (size_t)active, sizeof *pairs, pair_cmp);
    c->F = 0;
    c->max_group = 1;
    for (int i = 0; i < active; ++i) {
        c->order[i] = pairs[i].j;
        if (i == 0 || pairs[i].w != pairs[i - 1].w) {
            c->start[c->F++] = i;
        }
    }
    c->start[c->F] = active;
    for (int f = 0; f < c->F; ++f) {
        int g = c->start[f + 1] - c->start[f];
        c->max_group = g > c->max_group ? g : c->max_group;
    }
    free(pairs);
    return FB_OK;
}

/* The most memory the bridge's cached impedances without the drag may take [bytes]. */
#define Z0_CACHE_MAX (64u << 20)

/* The most memory the cached elevation rows of all pontoons may take [bytes]. */
#define ROWS_CACHE_MAX (64u << 20)

/* A pontoon's unit loads: the excitation and fluid velocity of every component per unit
 * amplitude factor, and its elevation rows when `cache_rows`. */
static fbStatus body_setup(Ctx* c, Body* b, const fbSim* sim, double alpha, int cache_rows) {
    b->sim = sim;
    fb_sim_linear(sim, &b->lin);
    b->deck = fb_sim_deck(sim);
    b->cells = fb_deck_cells(b->deck)->count;
    b->an0 = alpha;
    const fbForcing* f = fb_sim_forcing(sim);
    size_t J = (size_t)(c->J > 0 ? c->J : 1), nr = (size_t)b->cells + 1;
    b->exc = malloc(J * 6 * sizeof *b->exc);
    b->u = malloc(J * 2 * sizeof *b->u);
    b->rows = cache_rows ? malloc(J * nr * sizeof *b->rows) : NULL;
    b->X = calloc(J * 6, sizeof *b->X);
    if (!b->exc || !b->u || (cache_rows && !b->rows) || !b->X) {
        return FB_ERR_NOMEM;
    }
    for (int j = 0; j < c->J; ++j) {
        double er[6], ei[6], ur[2], ui[2];
        double w = fb_forcing_component(f, j, c->rre, c->rim);
        if (c->w[j] != w) {
            return FB_ERR_INVALID; /* not the same wave field */
        }
        fb_forcing_loads(f, c->rre, er, ur);
        fb_forcing_loads(f, c->rim, ei, ui);
        for (int d = 0; d < 6; ++d) {
            b->exc[6 * j + d] = er[d] + I * ei[d];
        }
        b->u[2 * j] = ur[0] + I * ui[0];
        b->u[2 * j + 1] = ur[1] + I * ui[1];
        for (size_t q = 0; b->rows && q < nr; ++q) {
            b->rows[(size_t)j * nr + q] = c->rre[NCH + q] + I * c->rim[NCH + q];
        }
    }
    return FB_OK;
}

/* Component j's amplitude factor in a solve. */
static double ctx_scale(const Ctx* c, int j) {
    return c->scale ? c->scale[j] : 1.0;
}

/* The standard deviations to start from: the fluid's velocity (the body at rest), or a
 * neighbouring sea state's fixed point scaled by the fluid velocities' ratios. */
static void body_sigma_start(const Ctx* c, Body* b, const double* start) {
    double s[2] = {0.0, 0.0};
    for (int j = 0; j < c->J; ++j) {
        for (int k = 0; k < 2; ++k) {
            double a = cabs(ctx_scale(c, j) * b->u[2 * j + k]);
            s[k] += 0.5 * a * a;
        }
    }
    memset(b->sigma, 0, sizeof b->sigma);
    b->sigma[LINEARISED] = sqrt(s[0]);
    b->sigma[LINEARISED + 1] = sqrt(s[1]);
    if (!start) {
        b->sigma[0] = sqrt(s[0]);
        b->sigma[1] = sqrt(s[1]);
        return;
    }
    double ratio[2], big = 0.0;
    for (int k = 0; k < 2; ++k) {
        double ref = start[LINEARISED + k];
        ratio[k] = ref > 0.0 ? b->sigma[LINEARISED + k] / ref : 1.0;
        big = fmax(big, ratio[k]);
    }
    for (int i = 0; i < LINEARISED; ++i) {
        b->sigma[i] = start[i] * (i < 2 ? ratio[i] : big);
    }
}

/* The equivalent damping of the drag and of the quadratic damping from the standard deviations:
 * d(|x| x)/dx averaged over a normal x of mean U: 2 E|U + r|. */
static void body_linearise(Body* b) {
    for (int k = 0; k < 2; ++k) {
        b->ceq[k] = b->lin.drag[k] * 2.0 * mean_abs(b->lin.current[k], b->sigma[k]);
    }
    for (int i = 0; i < 6; ++i) {
        b->qeq[i] = b->lin.quad[i] * 2.0 * mean_abs(0.0, b->sigma[2 + i]);
    }
}

/* The equivalent damping matrix (body frame): the drag acts at mid-draft (lever h), with the
 * relative velocity of the point there, so the matrix is symmetric (as the time domain's
 * -dF/dv). */
static void body_beq(const Body* b, double D[36]) {
    const double h = b->lin.lever;
    memset(D, 0, 36 * sizeof D[0]);
    double c0 = b->ceq[0], c1 = b->ceq[1];
    D[0] += c0, D[4] += -h * c0, D[24] += -h * c0, D[28] += h * h * c0;
    D[7] += c1, D[9] += h * c1, D[19] += h * c1, D[21] += h * h * c1;
    for (int i = 0; i < 6; ++i) {
        D[7 * i] += b->qeq[i];
    }
}

/* The equivalent damping's blocks per unit coefficient in the global frame (Body.Gu). */
static void body_unit_blocks(Body* b) {
    double ceq[2] = {b->ceq[0], b->ceq[1]}, qeq[6];
    memcpy(qeq, b->qeq, sizeof qeq);
    for (int u = 0; u < 8; ++u) {
        double D[36];
        memset(b->ceq, 0, sizeof b->ceq);
        memset(b->qeq, 0, sizeof b->qeq);
        if (u < 2) {
            b->ceq[u] = 1.0;
        } else {
            b->qeq[u - 2] = 1.0;
        }
        body_beq(b, D);
        fb_bridge_rotate_block(b->R, D, b->Gu[u]);
    }
    memcpy(b->ceq, ceq, sizeof ceq);
    memcpy(b->qeq, qeq, sizeof qeq);
}

/* The load of component j (amplitude factor s) on a pontoon: its excitation plus the drag's,
 * B_eq u. */
static void body_load(const Body* b, int j, double s, cplx F[6]) {
    const double h = b->lin.lever;
    for (int d = 0; d < 6; ++d) {
        F[d] = s * b->exc[6 * j + d];
    }
    cplx u0 = s * b->u[2 * j], u1 = s * b->u[2 * j + 1];
    cplx f0 = b->ceq[0] * u0, f1 = b->ceq[1] * u1;
    F[0] += f0;
    F[1] += f1;
    F[3] += h * f1;
    F[4] += -h * f0;
}

/* The radiation's part of a pontoon's impedance at w (with the memory: -w^2 (A(w) - A_inf) +
 * i w B(w); zero without); `k0` subtracts the memory's K(0) dt / 2 the bridge's damping band
 * holds. */
static void body_radiation(const Body* b, double w, int k0, cplx Z[36]) {
    if (!b->lin.radiation) {
        for (int i = 0; i < 36; ++i) {
            Z[i] = 0.0;
        }
        return;
    }
    double A[36], B[36];
    fb_radiation_at(b->lin.radiation, w, A, B);
    for (int i = 0; i < 36; ++i) {
        double bk = k0 ? 0.5 * (b->lin.K0[i] + b->lin.K0[6 * (i % 6) + i / 6]) : 0.0;
        Z[i] = -w * w * (A[i] - b->lin.A_inf[i]) + I * w * (B[i] - bk);
    }
}

/* Whether two pontoons have the same radiation part (the same data and memory). */
static int same_radiation(const Body* a, const Body* b) {
    return a->lin.radiation == b->lin.radiation &&
           (!a->lin.radiation || (memcmp(a->lin.A_inf, b->lin.A_inf, sizeof a->lin.A_inf) == 0 &&
                                  memcmp(a->lin.K0, b->lin.K0, sizeof a->lin.K0) == 0));
}

/* The frequency-dependent part of the pontoon's impedance beyond M, B, C: its radiation part R
 * (body_radiation) plus i w B_eq. */
static void body_extra(const Body* b, double w, const cplx R[36], cplx Z[36]) {
    double D[36];
    body_beq(b, D);
    for (int i = 0; i < 36; ++i) {
        Z[i] = I * w * D[i] + R[i];
    }
}

/* Gathers a pontoon's variances of its relative velocities and dof velocities from the motion of
 * component j (amplitude factor sj), and the same with the fluid's velocities into v (its
 * frequency's part). */
static void body_gather(Body* b, int j, double sj, double w, double v[FB_SPECTRAL_SIGMAS]) {
    const double h = b->lin.lever;
    const cplx* X = b->X + 6 * j;
    cplx u0 = sj * b->u[2 * j], u1 = sj * b->u[2 * j + 1];
    cplx rel0 = u0 - I * w * (X[0] - h * X[4]);
    cplx rel1 = u1 - I * w * (X[1] + h * X[3]);
    double s[FB_SPECTRAL_SIGMAS];
    s[0] = 0.5 * (creal(rel0) * creal(rel0) + cimag(rel0) * cimag(rel0));
    s[1] = 0.5 * (creal(rel1) * creal(rel1) + cimag(rel1) * cimag(rel1));
    for (int i = 0; i < 6; ++i) {
        s[2 + i] = 0.5 * w * w * (creal(X[i]) * creal(X[i]) + cimag(X[i]) * cimag(X[i]));
    }
    for (int k = 0; k < 2; ++k) {
        cplx u = k == 0 ? u0 : u1;
        s[LINEARISED + k] = 0.5 * (creal(u) * creal(u) + cimag(u) * cimag(u));
    }
    for (int i = 0; i < LINEARISED; ++i) {
        b->sum[i] += s[i];
    }
    for (int i = 0; i < FB_SPECTRAL_SIGMAS; ++i) {
        v[i] += s[i];
    }
}

/* Frequency f's part of the variances of pontoon p, zeroed. */
static double* ctx_var(const Ctx* c, int f, int p) {
    double* v = c->var + ((size_t)f * (size_t)c->np + (size_t)p) * FB_SPECTRAL_SIGMAS;
    memset(v, 0, FB_SPECTRAL_SIGMAS * sizeof *v);
    return v;
}

/* ---- The single pontoon --------------------------------------------------------------------- */

/* Solves the n x n complex system A x = r in place (partial pivoting). Returns 0 if singular. */
static int csolve(int n, cplx* A, cplx* r) {
    for (int k = 0; k < n; ++k) {
        int p = k;
        for (int i = k + 1; i < n; ++i) {
            if (cabs(A[n * i + k]) > cabs(A[n * p + k])) {
                p = i;
            }
        }
        if (!(cabs(A[n * p + k]) > 0.0)) {
            return 0;
        }
        if (p != k) {
            for (int j = 0; j < n; ++j) {
                cplx t = A[n * k + j];
                A[n * k + j] = A[n * p + j];
                A[n * p + j] = t;
            }
            cplx t = r[k];
            r[k] = r[p];
            r[p] = t;
        }
        for (int i = k + 1; i < n; ++i) {
            cplx m = A[n * i + k] / A[n * k + k];
            for (int j = k; j < n; ++j) {
                A[n * i + j] -= m * A[n * k + j];
            }
            r[i] -= m * r[k];
        }
    }
    for (int k = n - 1; k >= 0; --k) {
        cplx s = r[k];
        for (int j = k + 1; j < n; ++j) {
            s -= A[n * k + j] * r[j];
        }
        r[k] = s / A[n * k + k];
    }
    return 1;
}

/* One pass over the frequencies: every component's motion with the current linearisation. */
static fbStatus sim_pass(Ctx* c, char* msg, size_t msg_size) {
    Body* b = c->b;
    int free_dof[6], nf = 0;
    for (int i = 0; i < 6; ++i) {
        if (b->lin.dofs[i]) {
            free_dof[nf++] = i;
        }
    }
    memset(b->sum, 0, sizeof b->sum);
    for (int f = 0; f < c->F; ++f) {
        double w = c->w[c->order[c->start[f]]];
        cplx Z[36], E[36], R[36];
        body_radiation(b, w, 0, R);
        body_extra(b, w, R, E);
        for (int i = 0; i < 36; ++i) {
            Z[i] = -w * w * b->lin.M[i] + I * w * b->lin.B[i] + b->lin.C[i] + E[i];
        }
        double* v = ctx_var(c, f, 0);
        for (int g = c->start[f]; g < c->start[f + 1]; ++g) {
            int j = c->order[g];
            cplx A[36], F[6], r[6];
            body_load(b, j, ctx_scale(c, j), F);
            for (int a = 0; a < nf; ++a) {
                r[a] = F[free_dof[a]];
                for (int q = 0; q < nf; ++q) {
                    A[nf * a + q] = Z[6 * free_dof[a] + free_dof[q]];
                }
            }
            if (!csolve(nf, A, r)) {
                return fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                               "spectral: the system is singular at %g rad/s", w);
            }
            cplx* X = b->X + 6 * j;
            memset(X, 0, 6 * sizeof *X);
            for (int a = 0; a < nf; ++a) {
                X[free_dof[a]] = r[a];
            }
            body_gather(b, j, ctx_scale(c, j), w, v);
        }
    }
    return FB_OK;
}

/* ---- The bridge ----------------------------------------------------------------------------- */

/* Body frame to global (out = Q^T u) and back (out = Q u), Q = diag(R, R). */
static void to_global(const double R[9], const double u[6], double out[6]) {
    for (int h = 0; h < 2; ++h) {
        for (int i = 0; i < 3; ++i) {
            out[3 * h + i] = R[i] * u[3 * h] + R[3 + i] * u[3 * h + 1] + R[6 + i] * u[3 * h + 2];
        }
    }
}

static void to_body(const double R[9], const double u[6], double out[6]) {
    for (int h = 0; h < 2; ++h) {
        for (int i = 0; i < 3; ++i) {
            out[3 * h + i] =
                R[3 * i] * u[3 * h] + R[3 * i + 1] * u[3 * h + 1] + R[3 * i + 2] * u[3 * h + 2];
        }
    }
}

/* The bridge's scratch: two real bands for the real and imaginary parts of the impedance, the
 * complex general band it is factored in, the right-hand sides (row by row: the components of
 * one frequency side by side) and real vectors. */
typedef struct BridgeWork {
    const fbBridgeSim* model;
    const fbBridge* bridge;
    int n, kd;
    fbBeamBand *Zr, *Zi;
    fbCBand Z;
    double *lr, *li;   /* (kd + 1) x n: the L D L^T factor of the symmetric band */
    int* km;           /* n: the rows below the diagonal of each column of the band's envelope
                          (the matrices' and the pontoons' blocks; fb_csband_factor) */
    double *br, *bi;   /* n x max_group */
    double *b0r, *b0i; /* n: the first right-hand side, for the residual */
    double *vr, *vi;
    double *yr, *yi;        /* n: the residual */
    double *z0r, *z0i;      /* nw x (kd + 1) n: the impedance without the drag at each frequency of
                               the components, made when first needed; NULL when the plan is not
                               for many solves or it would take more than Z0_CACHE_MAX */
    unsigned char* z0_have; /* nw */
    int pivoted;            /* frequencies the residual sent to the pivoted LU */
} BridgeWork;

static void work_free(BridgeWork* k) {
    fb_beam_band_destroy(k->Zr);
    fb_beam_band_destroy(k->Zi);
    fb_cband_free(&k->Z);
    free(k->lr);
    free(k->li);
    free(k->km);
    free(k->b0r);
    free(k->b0i);
    free(k->br);
    free(k->bi);
    free(k->vr);
    free(k->vi);
    free(k->yr);
    free(k->yi);
    free(k->z0r);
    free(k->z0i);
    free(k->z0_have);
}

/* The envelope of the impedance's band (BridgeWork.km): the rows of each column where the
 * stiffness, mass or damping band has a value or a pontoon's block lands, then its factor's. */
static void work_envelope(const Ctx* c, BridgeWork* k) {
    const int n = k->n, kd = k->kd, ld = kd + 1;
    const fbBeamBand* bands[3] = {fb_bridge_sim_stiffness(k->model), fb_bridge_sim_mass(k->model),
                                  fb_bridge_sim_damping(k->model)};
    for (int j = 0; j < n; ++j) {
        k->km[j] = 0;
        for (int b = 0; b < 3; ++b) {
            const double* col = bands[b]->ab + (size_t)ld * (size_t)j;
            for (int t = k->km[j] + 1; t <= kd && j + t < n; ++t) {
                k->km[j] = col[t] != 0.0 ? t : k->km[j];
            }
        }
    }
    for (int p = 0; p < c->np; ++p) {
        int dof[6];
        double S[36];
        fb_beam_node_map(k->bridge->beam, c->b[p].node, dof, S);
        for (int a = 0; a < 6; ++a) {
            for (int b = 0; b < 6; ++b) {
                if (dof[a] >= 0 && dof[b] > dof[a] && dof[b] - dof[a] > k->km[dof[a]]) {
                    k->km[dof[a]] = dof[b] - dof[a];
                }
            }
        }
    }
    fb_csband_envelope(n, k->km);
}

static fbStatus work_create(const Ctx* c, const fbBridgeSim* model, int many, BridgeWork* k) {
    memset(k, 0, sizeof *k);
    k->model = model;
    k->bridge = fb_bridge_sim_bridge(model);
    const fbBeam* beam = k->bridge->beam;
    k->n = fb_beam_dof_count(beam);
    k->kd = fb_bridge_sim_mass(model)->kd;
    size_t n = (size_t)k->n;
    if (fb_beam_band_create(beam, &k->Zr) != FB_OK || fb_beam_band_create(beam, &k->Zi) != FB_OK ||
        fb_cband_init(&k->Z, k->n, k->kd, k->kd) != FB_OK) {
        return FB_ERR_NOMEM;
    }
    k->br = malloc(n * (size_t)c->max_group * sizeof *k->br);
    k->bi = malloc(n * (size_t)c->max_group * sizeof *k->bi);
    k->vr = malloc(n * sizeof *k->vr);
    k->vi = malloc(n * sizeof *k->vi);
    k->yr = malloc(n * sizeof *k->yr);
    k->yi = malloc(n * sizeof *k->yi);
    size_t band = (size_t)(k->kd + 1) * n, nw = (size_t)(c->nw > 0 ? c->nw : 1);
    if (many && 2 * nw * band * sizeof(double) <= Z0_CACHE_MAX) {
        k->z0r = malloc(nw * band * sizeof *k->z0r);
        k->z0i = malloc(nw * band * sizeof *k->z0i);
        k->z0_have = calloc(nw, 1);
        if (!k->z0r || !k->z0i || !k->z0_have) {
            return FB_ERR_NOMEM;
        }
    }
    k->lr = malloc((size_t)(k->kd + 1) * n * sizeof *k->lr);
    k->li = malloc((size_t)(k->kd + 1) * n * sizeof *k->li);
    k->km = malloc(n * sizeof *k->km);
    k->b0r = malloc(n * sizeof *k->b0r);
    k->b0i = malloc(n * sizeof *k->b0i);
    if (!k->br || !k->bi || !k->vr || !k->vi || !k->yr || !k->yi || !k->lr || !k->li || !k->km ||
        !k->b0r || !k->b0i) {
        return FB_ERR_NOMEM;
    }
    work_envelope(c, k);
    return FB_OK;
}

/* The impedance at w without the drag in the complex band: Z = K - w^2 M + i w C of the bridge's
 * bands plus each pontoon's frequency-dependent blocks (symmetric: the bands hold lower
 * triangles). */
static void bridge_impedance_static(const Ctx* c, BridgeWork* k, double w) {
    const fbBeam* beam = k->bridge->beam;
    fb_beam_band_combine(k->Zr, 1.0, fb_bridge_sim_stiffness(k->model), -w * w,
                         fb_bridge_sim_mass(k->model), 0.0, NULL);
    fb_beam_band_combine(k->Zi, w, fb_bridge_sim_damping(k->model), 0.0, NULL, 0.0, NULL);
    cplx R[36];
    for (int p = 0; p < c->np; ++p) {
        if (!c->b[p].lin.radiation) {
            continue;
        }
        double re[36], im[36], G[36];
        /* The radiation part once for the pontoons that share it (the same numbers). */
        if (p == 0 || !same_radiation(c->b + p, c->b + p - 1)) {
            body_radiation(c->b + p, w, 1, R);
        }
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j < 6; ++j) {
                cplx s = 0.5 * (R[6 * i + j] + R[6 * j + i]);
                re[6 * i + j] = creal(s);
                im[6 * i + j] = cimag(s);
            }
        }
        fb_bridge_rotate_block(c->b[p].R, re, G);
        fb_beam_band_add_block(beam, k->Zr, c->b[p].node, G);
        fb_bridge_rotate_block(c->b[p].R, im, G);
        fb_beam_band_add_block(beam, k->Zi, c->b[p].node, G);
    }
}

/* The impedance at w: the static part (from the cache when it has it), then each pontoon's
 * linearised drag, i w B_eq (symmetric, the sum of its unit blocks), in the imaginary band. */
static void bridge_impedance(const Ctx* c, BridgeWork* k, double w) {
    const size_t band = (size_t)(k->kd + 1) * (size_t)k->n;
    if (k->z0r) {
        /* The frequency's place among all components' (its solve may hold fewer). */
        int lo = 0, hi = c->nw - 1;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (c->wall[mid] < w) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        double *zr = k->z0r + (size_t)lo * band, *zi = k->z0i + (size_t)lo * band;
        if (!k->z0_have[lo]) {
            bridge_impedance_static(c, k, w);
            memcpy(zr, k->Zr->ab, band * sizeof *zr);
            memcpy(zi, k->Zi->ab, band * sizeof *zi);
            k->z0_have[lo] = 1;
        } else {
            memcpy(k->Zr->ab, zr, band * sizeof *zr);
            memcpy(k->Zi->ab, zi, band * sizeof *zi);
        }
    } else {
        bridge_impedance_static(c, k, w);
    }
    for (int p = 0; p < c->np; ++p) {
        const Body* b = c->b + p;
        double a[8] = {b->ceq[0], b->ceq[1], b->qeq[0], b->qeq[1],
                       b->qeq[2], b->qeq[3], b->qeq[4], b->qeq[5]};
        double G[36] = {0.0};
        for (int u = 0; u < 8; ++u) {
            double s = w * a[u];
            for (int i = 0; s != 0.0 && i < 36; ++i) {
                G[i] += s * b->Gu[u][i];
            }
        }
        fb_beam_band_add_block(k->bridge->beam, k->Zi, b->node, G);
    }
}

/* The impedance's lower symmetric band (ab[(i - j) + (kd + 1) j]) to the general band, both
 * triangles. */
static void bridge_general_band(BridgeWork* k) {
    const int n = k->n, kd = k->kd, ld = kd + 1;
    fb_cband_zero(&k->Z);
    for (int j = 0; j < n; ++j) {
        int last = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j; i <= last; ++i) {
            double zr = k->Zr->ab[(i - j) + ld * j], zi = k->Zi->ab[(i - j) + ld * j];
            int a = fb_cband_at(&k->Z, i, j), b = fb_cband_at(&k->Z, j, i);
            k->Z.re[a] = zr;
            k->Z.im[a] = zi;
            k->Z.re[b] = zr;
            k->Z.im[b] = zi;
        }
    }
}

/* The global load vector of component j into column g of the right-hand sides (m of them). */
static void bridge_load(const Ctx* c, BridgeWork* k, int j, int g, int m) {
    const fbBeam* beam = k->bridge->beam;
    memset(k->vr, 0, (size_t)k->n * sizeof *k->vr);
    memset(k->vi, 0, (size_t)k->n * sizeof *k->vi);
    for (int p = 0; p < c->np; ++p) {
        cplx F[6];
        double fr[6], fi[6], gr[6], gi[6];
        body_load(c->b + p, j, ctx_scale(c, j), F);
        for (int d = 0; d < 6; ++d) {
            fr[d] = creal(F[d]);
            fi[d] = cimag(F[d]);
        }
        to_global(c->b[p].R, fr, gr);
        to_global(c->b[p].R, fi, gi);
        fb_beam_add_load(beam, k->vr, c->b[p].node, gr);
        fb_beam_add_load(beam, k->vi, c->b[p].node, gi);
    }
    for (int i = 0; i < k->n; ++i) {
        k->br[(size_t)i * (size_t)m + (size_t)g] = k->vr[i];
        k->bi[(size_t)i * (size_t)m + (size_t)g] = k->vi[i];
    }
}

/* Each pontoon's body-frame motion of component j from column g of the m solutions (its real and
 * imaginary parts in vr, vi on return). */
static void bridge_motions(Ctx* c, BridgeWork* k, int j, int g, int m) {
    const fbBeam* beam = k->bridge->beam;
    for (int i = 0; i < k->n; ++i) {
        k->vr[i] = k->br[(size_t)i * (size_t)m + (size_t)g];
        k->vi[i] = k->bi[(size_t)i * (size_t)m + (size_t)g];
    }
    for (int p = 0; p < c->np; ++p) {
        double gr[6], gi[6], br[6], bi[6];
        fb_beam_node_motion(beam, k->vr, c->b[p].node, gr);
        fb_beam_node_motion(beam, k->vi, c->b[p].node, gi);
        to_body(c->b[p].R, gr, br);
        to_body(c->b[p].R, gi, bi);
        for (int d = 0; d < 6; ++d) {
            c->b[p].X[6 * j + d] = br[d] + I * bi[d];
        }
    }
}

/* |Z x - b| / |b| of the first right-hand side (Z the lower symmetric band, x its solution). */
static double bridge_residual(BridgeWork* k, int m) {
    const int n = k->n, kd = k->kd, ld = kd + 1;
    const double *zr = k->Zr->ab, *zi = k->Zi->ab;
    double *xr = k->vr, *xi = k->vi, *yr = k->yr, *yi = k->yi;
    for (int i = 0; i < n; ++i) {
        xr[i] = k->br[(size_t)i * (size_t)m];
        xi[i] = k->bi[(size_t)i * (size_t)m];
        yr[i] = -k->b0r[i];
        yi[i] = -k->b0i[i];
    }
    /* y = Z x - b column by column: the column below the diagonal (and the diagonal) times x_j,
     * and its transpose (the symmetric upper part) dotted with x. */
    for (int j = 0; j < n; ++j) {
        const double* cr = zr + (size_t)ld * (size_t)j;
        const double* ci = zi + (size_t)ld * (size_t)j;
        int km = k->km[j]; /* the entries beyond the envelope are zero */
        double ar = xr[j], ai = xi[j], sr = 0.0, si = 0.0;
        for (int t = 0; t <= km; ++t) {
            yr[j + t] += cr[t] * ar - ci[t] * ai;
            yi[j + t] += cr[t] * ai + ci[t] * ar;
        }
        for (int t = 1; t <= km; ++t) {
            sr += cr[t] * xr[j + t] - ci[t] * xi[j + t];
            si += cr[t] * xi[j + t] + ci[t] * xr[j + t];
        }
        yr[j] += sr;
        yi[j] += si;
    }
    double rr = 0.0, bb = 0.0;
    for (int i = 0; i < n; ++i) {
        rr += yr[i] * yr[i] + yi[i] * yi[i];
        bb += k->b0r[i] * k->b0r[i] + k->b0i[i] * k->b0i[i];
    }
    return bb > 0.0 ? sqrt(rr / bb) : sqrt(rr);
}

/* Solves one frequency's components (g0 .. g0 + ng in the order) into br, bi: the symmetric
 * band's L D L^T (a quarter of the pivoted LU's work), kept when the first component's residual
 * is below 1e-10 of its load, else the pivoted LU. Returns non-zero when singular. */
static int bridge_solve(const Ctx* c, BridgeWork* k, int g0, int ng) {
    for (int g = 0; g < ng; ++g) {
        bridge_load(c, k, c->order[g0 + g], g, ng);
    }
    for (int i = 0; i < k->n; ++i) {
        k->b0r[i] = k->br[(size_t)i * (size_t)ng];
        k->b0i[i] = k->bi[(size_t)i * (size_t)ng];
    }
    /* One component (a long-crested sea): its forward substitution goes along with the factor. */
    double *fr = ng == 1 ? k->br : NULL, *fi = ng == 1 ? k->bi : NULL;
    if (fb_csband_factor(k->n, k->kd, k->km, k->Zr->ab, k->Zi->ab, k->lr, k->li, fr, fi) == 0) {
        if (fr) {
            fb_csband_back(k->n, k->kd, k->km, k->lr, k->li, fr, fi);
        } else {
            fb_csband_solve(k->n, k->kd, k->km, k->lr, k->li, ng, k->br, k->bi);
        }
        if (bridge_residual(k, ng) <= 1e-10) {
            return 0;
        }
    }
    /* The pivoted LU from the loads again. */
    k->pivoted++;
    for (int g = 0; g < ng; ++g) {
        bridge_load(c, k, c->order[g0 + g], g, ng);
    }
    bridge_general_band(k);
    if (fb_cband_factor(&k->Z) != 0) {
        return 1;
    }
    fb_cband_solve(&k->Z, ng, k->br, k->bi);
    return 0;
}

/* Called with each solved component in the last pass (stations' forces from the reduced vector in
 * vr, vi). */
typedef void (*BridgeVisit)(void* user, int j, const BridgeWork* k);

/* One pass over the frequencies: one factorisation and solve per frequency for all of its
 * components. */
static fbStatus bridge_pass(Ctx* c, BridgeWork* k, BridgeVisit visit, void* user, char* msg,
                            size_t msg_size) {
    for (int p = 0; p < c->np; ++p) {
        memset(c->b[p].sum, 0, sizeof c->b[p].sum);
    }
    for (int f = 0; f < c->F; ++f) {
        int g0 = c->start[f], ng = c->start[f + 1] - g0;
        double w = c->w[c->order[g0]];
        bridge_impedance(c, k, w);
        if (bridge_solve(c, k, g0, ng) != 0) {
            return fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                           "spectral: the bridge's system is singular at %g rad/s", w);
        }
        for (int p = 0; p < c->np; ++p) {
            ctx_var(c, f, p);
        }
        for (int g = 0; g < ng; ++g) {
            int j = c->order[g0 + g];
            bridge_motions(c, k, j, g, ng);
            if (visit) {
                visit(user, j, k);
            }
            for (int p = 0; p < c->np; ++p) {
                body_gather(c->b + p, j, ctx_scale(c, j), w,
                            c->var + ((size_t)f * (size_t)c->np + (size_t)p) * FB_SPECTRAL_SIGMAS);
            }
        }
    }
    return FB_OK;
}

/* ---- The fixed point of the linearisation ---------------------------------------------------- */

/* Whether a standard deviation of a pontoon takes part in the linearisation. */
static int sigma_used(const Body* b, int s) {
    return s < 2 ? b->lin.drag[s] > 0.0 : b->lin.quad[s - 2] != 0.0;
}

/* Anderson's acceleration of the fixed point x = G(x) (Walker and Ni, "Anderson acceleration for
 * fixed-point iterations", SIAM J. Numer. Anal. 49, 2011) on x = ln sigma of the standard
 * deviations that take part: with the residuals f = G(x) - x of the last passes, gamma minimises
 * |f_k - dF gamma| over the differences dF of consecutive residuals, and the next iterate is
 * G(x_k) - dG gamma (dG: the differences of G). The plain iteration contracts by about a factor
 * 4 a pass on the default bridge. A pass whose residual grew starts the history afresh. */
#define ANDERSON_DEPTH 4

typedef struct Anderson {
    int n, have;            /* unknowns; differences held (at most ANDERSON_DEPTH) */
    double *g, *f, *fk, *q; /* the last G and residual; this residual; scratch */
    double *dF, *dG;        /* ANDERSON_DEPTH x n, the newest last */
    double last_norm;       /* |f| of the last pass, -1 before the first */
} Anderson;

static fbStatus anderson_init(Anderson* a, int n) {
    memset(a, 0, sizeof *a);
    a->n = n;
    a->last_norm = -1.0;
    size_t N = (size_t)(n > 0 ? n : 1), M = ANDERSON_DEPTH * N;
    a->g = malloc(N * sizeof *a->g);
    a->f = malloc(N * sizeof *a->f);
    a->fk = malloc(N * sizeof *a->fk);
    a->q = malloc(M * sizeof *a->q);
    a->dF = malloc(M * sizeof *a->dF);
    a->dG = malloc(M * sizeof *a->dG);
    return a->g && a->f && a->fk && a->q && a->dF && a->dG ? FB_OK : FB_ERR_NOMEM;
}

static void anderson_free(Anderson* a) {
    free(a->g);
    free(a->f);
    free(a->fk);
    free(a->q);
    free(a->dF);
    free(a->dG);
}

static double dot(int n, const double* u, const double* v) {
    double s = 0.0;
    for (int t = 0; t < n; ++t) {
        s += u[t] * v[t];
    }
    return s;
}

/* gamma minimising |fk - sum_i gamma_i dF_i|: modified Gram-Schmidt on the held differences (a
 * difference that adds no new direction gets gamma_i = 0). */
static void anderson_gamma(Anderson* a, double gamma[ANDERSON_DEPTH]) {
    const int n = a->n, m = a->have;
    double r[ANDERSON_DEPTH][ANDERSON_DEPTH], rhs[ANDERSON_DEPTH];
    int keep[ANDERSON_DEPTH];
    memset(r, 0, sizeof r);
    for (int i = 0; i < m; ++i) {
        double* v = a->q + (size_t)i * (size_t)n;
        memcpy(v, a->dF + (size_t)i * (size_t)n, (size_t)n * sizeof *v);
        double norm0 = dot(n, v, v);
        for (int k = 0; k < i; ++k) {
            const double* u = a->q + (size_t)k * (size_t)n;
            r[k][i] = keep[k] ? dot(n, u, v) : 0.0;
            for (int t = 0; t < n; ++t) {
                v[t] -= r[k][i] * u[t];
            }
        }
        double norm = dot(n, v, v);
        keep[i] = norm > 1e-20 * norm0 && norm > 0.0;
        r[i][i] = keep[i] ? sqrt(norm) : 1.0;
        for (int t = 0; t < n; ++t) {
            v[t] = keep[i] ? v[t] / r[i][i] : 0.0;
        }
        rhs[i] = dot(n, v, a->fk);
    }
    for (int i = m - 1; i >= 0; --i) {
        double s = rhs[i];
        for (int k = i + 1; k < m; ++k) {
            s -= r[i][k] * gamma[k];
        }
        gamma[i] = keep[i] ? s / r[i][i] : 0.0;
    }
}

/* One step: x the iterate the pass was made with, g = G(x); x receives the next iterate. */
static void anderson_step(Anderson* a, double* x, const double* g) {
    const int n = a->n;
    for (int t = 0; t < n; ++t) {
        a->fk[t] = g[t] - x[t];
    }
    double norm = sqrt(dot(n, a->fk, a->fk));
    if (a->last_norm >= 0.0 && norm > a->last_norm) {
        a->have = 0; /* the residual grew */
    } else if (a->last_norm >= 0.0) {
        /* The newest differences of the residual and of G. */
        if (a->have == ANDERSON_DEPTH) {
            size_t keep = (size_t)(ANDERSON_DEPTH - 1) * (size_t)n;
            memmove(a->dF, a->dF + n, keep * sizeof *a->dF);
            memmove(a->dG, a->dG + n, keep * sizeof *a->dG);
            a->have--;
        }
        double* dF = a->dF + (size_t)a->have * (size_t)n;
        double* dG = a->dG + (size_t)a->have * (size_t)n;
        for (int t = 0; t < n; ++t) {
            dF[t] = a->fk[t] - a->f[t];
            dG[t] = g[t] - a->g[t];
        }
        a->have++;
    }
    double gamma[ANDERSON_DEPTH];
    anderson_gamma(a, gamma);
    for (int t = 0; t < n; ++t) {
        a->f[t] = a->fk[t];
        a->g[t] = g[t];
        x[t] = g[t];
        for (int i = 0; i < a->have; ++i) {
            x[t] -= gamma[i] * a->dG[(size_t)i * (size_t)n + (size_t)t];
        }
    }
    a->last_norm = norm;
}

/* Passes until the standard deviations the drag is linearised with are those of the response
 * (each pass also calls the visitor, so that the girder stations hold the last pass's). */
static fbStatus iterate(Ctx* c, BridgeWork* k, const fbSpectralDef* def, BridgeVisit visit,
                        void* user, int* iterations, double* change, char* msg, size_t msg_size) {
    int used = 0;
    for (int p = 0; p < c->np; ++p) {
        const double* start = def->sigma_start ? def->sigma_start + FB_SPECTRAL_SIGMAS * p : NULL;
        body_sigma_start(c, c->b + p, start);
        if (def->fixed && start) {
            memcpy(c->b[p].sigma, start, LINEARISED * sizeof *start);
        }
        for (int s = 0; s < LINEARISED; ++s) {
            used += sigma_used(c->b + p, s);
        }
    }
    if (!c->var) { /* taken by the last result */
        size_t nw = (size_t)(c->nw > 0 ? c->nw : 1);
        c->var = calloc(nw * (size_t)c->np * FB_SPECTRAL_SIGMAS, sizeof *c->var);
    }
    Anderson acc;
    memset(&acc, 0, sizeof acc);
    double* x = malloc((size_t)(used > 0 ? used : 1) * 2 * sizeof *x);
    if (!c->var || !x || anderson_init(&acc, used) != FB_OK) {
        free(x);
        anderson_free(&acc);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the linearisation");
    }
    double* g = x + used;
    fbStatus st = FB_OK;
    int converged = 0;
    *change = 0.0;
    for (int it = 1; it <= def->max_iterations; ++it) {
        for (int p = 0; p < c->np; ++p) {
            body_linearise(c->b + p);
        }
        st = k ? bridge_pass(c, k, visit, user, msg, msg_size) : sim_pass(c, msg, msg_size);
        if (st != FB_OK) {
            break;
        }
        /* The response's standard deviations and their largest relative change. */
        double worst = 0.0;
        int n = 0, positive = 1;
        for (int p = 0; p < c->np; ++p) {
            Body* b = c->b + p;
            for (int s = 0; s < LINEARISED; ++s) {
                double next = sqrt(b->sum[s]);
                if (def->sigma_scale) {
                    next *= def->sigma_scale[FB_SPECTRAL_SIGMAS * p + s];
                }
                if (sigma_used(b, s)) {
                    double d = fabs(next - b->sigma[s]) / fmax(next, 1e-300);
                    worst = next > 0.0 ? fmax(worst, d) : worst;
                    positive = positive && next > 0.0 && b->sigma[s] > 0.0;
                    x[n] = b->sigma[s] > 0.0 ? log(b->sigma[s]) : 0.0;
                    g[n++] = next > 0.0 ? log(next) : 0.0;
                }
                b->sigma[s] = next;
            }
        }
        *iterations = it;
        *change = worst;
        converged = used == 0 || worst <= def->tolerance || def->fixed;
        if (converged) {
            break;
        }
        if (!positive) {
            continue; /* the plain step: a standard deviation is zero */
        }
        /* The accelerated next standard deviations. */
        anderson_step(&acc, x, g);
        n = 0;
        for (int p = 0; p < c->np; ++p) {
            for (int s = 0; s < LINEARISED; ++s) {
                if (sigma_used(c->b + p, s)) {
                    c->b[p].sigma[s] = exp(x[n++]);
                }
            }
        }
    }
    free(x);
    anderson_free(&acc);
    if (st == FB_OK && !converged) {
        return fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                       "spectral: the drag linearisation did not converge in %d iterations (last "
                       "relative change %.3g)",
                       def->max_iterations, *change);
    }
    return st;
}

/* The mean drag force on a pontoon (body frame, at the body origin) at its standard deviations. */
static void body_mean_drag(const Body* b, double F[6]) {
    memset(F, 0, 6 * sizeof F[0]);
    for (int k = 0; k < 2; ++k) {
        F[k] = b->lin.drag[k] * mean_quadratic(b->lin.current[k], b->sigma[k]);
    }
    F[3] = b->lin.lever * F[1];
    F[4] = -b->lin.lever * F[0];
}

/* ---- The result ------------------------------------------------------------------------------ */

void fb_spectral_result_destroy(fbSpectralResult* r) {
    if (!r) {
        return;
    }
    free(r->w);
    free(r->dw);
    free(r->channels);
    free(r->S);
    free(r->cell_count);
    free(r->cell_channel);
    free(r->sigma);
    free(r->variance_w);
    free(r->pontoon_s);
    free(r);
}

int fb_spectral_channel(const fbSpectralResult* r, const char* name) {
    for (int c = 0; c < r->channel_count; ++c) {
        if (strcmp(r->channels[c].name, name) == 0) {
            return c;
        }
    }
    return -1;
}

/* A result with its frequency axis, channels and cells allocated; it takes the last pass's
 * variances per frequency (Ctx.var, made again by the next pass): FB_ERR_INVALID when another
 * result has taken them. */
static fbStatus result_create(Ctx* c, int channels, fbSpectralResult** out) {
    if (!c->var) {
        return FB_ERR_INVALID;
    }
    fbSpectralResult* r = calloc(1, sizeof *r);
    if (!r) {
        return FB_ERR_NOMEM;
    }
    size_t F = (size_t)(c->F > 0 ? c->F : 1);
    r->frequency_count = c->F;
    r->channel_count = channels;
    r->pontoon_count = c->np;
    r->w = malloc(F * sizeof *r->w);
    r->dw = malloc(F * sizeof *r->dw);
    r->channels = calloc((size_t)channels, sizeof *r->channels);
    r->S = calloc((size_t)channels * F, sizeof *r->S);
    r->cell_count = calloc((size_t)c->np, sizeof *r->cell_count);
    r->cell_channel = calloc((size_t)c->np, sizeof *r->cell_channel);
    r->sigma = calloc((size_t)c->np * FB_SPECTRAL_SIGMAS, sizeof *r->sigma);
    if (!r->w || !r->dw || !r->channels || !r->S || !r->cell_count || !r->cell_channel ||
        !r->sigma) {
        fb_spectral_result_destroy(r);
        return FB_ERR_NOMEM;
    }
    for (int f = 0; f < c->F; ++f) {
        r->w[f] = c->w[c->order[c->start[f]]];
    }
    for (int f = 0; f < c->F; ++f) {
        double lo = f > 0 ? r->w[f] - r->w[f - 1] : -1.0;
        double hi = f + 1 < c->F ? r->w[f + 1] - r->w[f] : -1.0;
        r->dw[f] = lo > 0.0 && hi > 0.0 ? 0.5 * (lo + hi) : lo > 0.0 ? lo : hi > 0.0 ? hi : 1.0;
    }
    r->variance_w = c->var; /* not copied: the refined grid's result is 10 MB of it */
    c->var = NULL;
    for (int p = 0; p < c->np; ++p) {
        memcpy(r->sigma + FB_SPECTRAL_SIGMAS * p, c->b[p].sigma, sizeof c->b[p].sigma);
        r->cell_count[p] = c->b[p].cells;
    }
    r->s0 = fb_deck_freeboard(c->b[0].deck);
    *out = r;
    return FB_OK;
}

/* What the components give the result: their variances, or (coherent) the sum of their complex
 * values at one frequency, flushed frequency by frequency. */
typedef struct Acc {
    fbSpectralResult* r;
    int coherent;
    cplx* sum; /* coherent: channel_count values of the current frequency */
} Acc;

static void acc_variance(fbSpectralResult* r, int ch, int f, double v) {
    double w = r->w[f];
    r->S[(size_t)ch * (size_t)r->frequency_count + (size_t)f] += v / r->dw[f];
    for (int n = 0; n < 5; ++n) {
        r->channels[ch].m[n] += v;
        v *= w;
    }
}

/* Adds a component's complex value y at frequency index f to channel ch. */
static void result_add(Acc* a, int ch, int f, cplx y) {
    if (a->coherent) {
        a->sum[ch] += y;
    } else {
        acc_variance(a->r, ch, f, 0.5 * creal(y * conj(y)));
    }
}

/* The end of frequency f's components in channels from .. to - 1. */
static void acc_flush_range(Acc* a, int f, int from, int to) {
    for (int ch = from; a->coherent && ch < to; ++ch) {
        acc_variance(a->r, ch, f, 0.5 * creal(a->sum[ch] * conj(a->sum[ch])));
        a->sum[ch] = 0.0;
    }
}

/* The end of frequency f's components. */
static void acc_flush(Acc* a, int f) {
    acc_flush_range(a, f, 0, a->r->channel_count);
}

static fbStatus acc_create(Acc* a, fbSpectralResult* r, int coherent) {
    a->r = r;
    a->coherent = coherent;
    a->sum = coherent ? calloc((size_t)r->channel_count, sizeof *a->sum) : NULL;
    return coherent && !a->sum ? FB_ERR_NOMEM : FB_OK;
}

/* A pontoon's rows of component j (elevations after the channels), the amplitude factor applied. */
static void body_rows(const Ctx* c, const Body* b, int j, cplx* rows) {
    double s = c->scale ? c->scale[j] : 1.0;
    if (b->rows) {
        const size_t nr = (size_t)b->cells + 1;
        for (size_t q = 0; q < nr; ++q) {
            rows[NCH + q] = s * b->rows[(size_t)j * nr + q];
        }
        return;
    }
    const fbForcing* f = fb_sim_forcing(b->sim);
    int n = fb_forcing_row_count(f);
    fb_forcing_component(f, j, c->rre, c->rim);
    for (int q = 0; q < n; ++q) {
        rows[q] = s * (c->rre[q] + I * c->rim[q]);
    }
}

/* Component j's relative elevation at every cell of a pontoon into channels from ch. */
static void body_add_cells(Acc* r, const Body* b, const cplx* rows, int j, int f, int ch) {
    const fbCells* cells = fb_deck_cells(b->deck);
    const cplx* X = b->X + 6 * j;
    for (int i = 0; i < b->cells; ++i) {
        double an = b->an0 * fb_deck_cell_nu(b->deck, i);
        cplx zp = X[2] + cells->y[i] * X[3] - cells->x[i] * X[4];
        result_add(r, ch + i, f, an * rows[NCH + i] - zp);
    }
}

/* The cells' mean relative elevation from a pontoon's mean motion (body frame). */
static void body_cell_means(fbSpectralResult* r, const Body* b, const double x[6], int ch) {
    const fbCells* cells = fb_deck_cells(b->deck);
    for (int i = 0; i < b->cells; ++i) {
        r->channels[ch + i].mean = -(x[2] + cells->y[i] * x[3] - cells->x[i] * x[4]);
    }
}

/* Shared set-up: the components of a model's wave field, the scratch rows, the frequency groups
 * with every component (the most any solve has). */
static fbStatus ctx_create(Ctx* c, const fbSim* first, int np) {
    memset(c, 0, sizeof *c);
    const fbForcing* f = fb_sim_forcing(first);
    c->np = np;
    c->J = fb_forcing_component_count(f);
    int rows = fb_forcing_row_count(f);
    size_t J = (size_t)(c->J > 0 ? c->J : 1);
    c->b = calloc((size_t)np, sizeof *c->b);
    c->w = malloc(J * sizeof *c->w);
    c->rre = malloc((size_t)rows * sizeof *c->rre);
    c->rim = malloc((size_t)rows * sizeof *c->rim);
    if (!c->b || !c->w || !c->rre || !c->rim) {
        return FB_ERR_NOMEM;
    }
    for (int j = 0; j < c->J; ++j) {
        c->w[j] = fb_forcing_component(f, j, c->rre, c->rim);
    }
    fbStatus st = ctx_groups(c);
    if (st == FB_OK) {
        size_t F = (size_t)(c->F > 0 ? c->F : 1);
        c->var = calloc(F * (size_t)np * FB_SPECTRAL_SIGMAS, sizeof *c->var);
        c->wall = malloc(F * sizeof *c->wall);
        st = c->var && c->wall ? FB_OK : FB_ERR_NOMEM;
    }
    for (int q = 0; st == FB_OK && q < c->F; ++q) {
        c->wall[q] = c->w[c->order[c->start[q]]];
    }
    c->nw = c->F;
    return st;
}

/* A solve's components: those of a non-zero amplitude factor, grouped. */
static fbStatus ctx_select(Ctx* c, const double* scale) {
    c->scale = scale;
    return ctx_groups(c);
}

/* Whether the pontoons' elevation rows fit the cache. */
static int rows_cached(const Ctx* c, const fbSim* first) {
    size_t cells = (size_t)fb_deck_cells(fb_sim_deck(first))->count + 1;
    return (size_t)c->J * cells * (size_t)c->np * sizeof(cplx) <= ROWS_CACHE_MAX;
}

/* ---- One pontoon ----------------------------------------------------------------------------- */

enum { SIM_ZETA, SIM_ETA1, SIM_ACC3 = SIM_ETA1 + 6, SIM_FZ_EXC = SIM_ACC3 + 3, SIM_CELLS };

/* The mean motion of one pontoon: C x = F_static + the mean drag over the free dofs that have
 * stiffness (the others stay at zero). */
static void sim_mean(const Body* b, double x[6]) {
    double F[6], Fd[6];
    body_mean_drag(b, Fd);
    int dof[6], n = 0;
    for (int i = 0; i < 6; ++i) {
        F[i] = b->lin.F_static[i] + Fd[i];
        if (b->lin.dofs[i] && b->lin.C[7 * i] != 0.0) {
            dof[n++] = i;
        }
    }
    cplx A[36], r[6];
    for (int a = 0; a < n; ++a) {
        r[a] = F[dof[a]];
        for (int q = 0; q < n; ++q) {
            A[n * a + q] = b->lin.C[6 * dof[a] + dof[q]];
        }
    }
    memset(x, 0, 6 * sizeof x[0]);
    if (n > 0 && csolve(n, A, r)) {
        for (int a = 0; a < n; ++a) {
            x[dof[a]] = creal(r[a]);
        }
    }
}

/* One pontoon's channels: names, every component's contribution, the means. */
static fbStatus sim_collect(const Ctx* c, fbSpectralResult* r, int coherent) {
    static const char* const names[SIM_CELLS] = {"zeta",     "eta1",     "eta2",  "eta3",
                                                 "eta4",     "eta5",     "eta6",  "eta3_acc",
                                                 "eta4_acc", "eta5_acc", "Fz_exc"};
    const Body* b = c->b;
    for (int ch = 0; ch < SIM_CELLS; ++ch) {
        snprintf(r->channels[ch].name, FB_SPECTRAL_NAME_MAX, "%s", names[ch]);
    }
    for (int i = 0; i < b->cells; ++i) {
        snprintf(r->channels[SIM_CELLS + i].name, FB_SPECTRAL_NAME_MAX, "rel_%03d", i + 1);
    }
    r->cell_channel[0] = SIM_CELLS;
    cplx* rows = malloc((size_t)fb_forcing_row_count(fb_sim_forcing(b->sim)) * sizeof *rows);
    Acc acc;
    if (!rows || acc_create(&acc, r, coherent) != FB_OK) {
        free(rows);
        return FB_ERR_NOMEM;
    }
    for (int f = 0; f < c->F; ++f) {
        double w = r->w[f];
        for (int g = c->start[f]; g < c->start[f + 1]; ++g) {
            int j = c->order[g];
            const cplx* X = b->X + 6 * j;
            body_rows(c, b, j, rows);
            result_add(&acc, SIM_ZETA, f, rows[NCH + b->cells]);
            for (int d = 0; d < 6; ++d) {
                result_add(&acc, SIM_ETA1 + d, f, X[d]);
            }
            for (int d = 0; d < 3; ++d) {
                result_add(&acc, SIM_ACC3 + d, f, -w * w * X[2 + d]);
            }
            result_add(&acc, SIM_FZ_EXC, f, ctx_scale(c, j) * b->exc[6 * j + 2]);
            body_add_cells(&acc, b, rows, j, f, SIM_CELLS);
        }
        acc_flush(&acc, f);
    }
    free(acc.sum);
    free(rows);
    double x[6];
    sim_mean(b, x);
    for (int d = 0; d < 6; ++d) {
        r->channels[SIM_ETA1 + d].mean = x[d];
    }
    body_cell_means(r, b, x, SIM_CELLS);
    return FB_OK;
}

/* ---- The bridge ------------------------------------------------------------------------------ */

/* The girder stations' section forces of every component (complex, 4 per station), kept by the
 * final pass's visitor. A station's forces are linear in the reduced displacement and depend only
 * on its element's dofs, which lie within the half-bandwidth of each other: each station's map
 * over that window is probed once (fb_bridge_station_forces of unit vectors). */
typedef struct Stations {
    const fbBridgeStation* at;
    int count;
    int width;   /* 2 kd + 1 */
    int* lo;     /* count: the window's first dof */
    double* map; /* count x 4 x width */
    cplx* Y;     /* J x count x 4 */
} Stations;

static fbStatus stations_map(Stations* s, const fbBridge* br, int n, int kd) {
    const fbBeam* beam = br->beam;
    s->width = 2 * kd + 1 < n ? 2 * kd + 1 : n;
    s->lo = malloc((size_t)(s->count > 0 ? s->count : 1) * sizeof *s->lo);
    s->map = calloc((size_t)(s->count > 0 ? s->count : 1) * 4 * (size_t)s->width, sizeof *s->map);
    double* u = calloc((size_t)n, sizeof *u);
    if (!s->lo || !s->map || !u) {
        free(u);
        return FB_ERR_NOMEM;
    }
    for (int i = 0; i < s->count; ++i) {
        /* A dof of the element (its nodes' own; none: the whole vector is probed). */
        int nodes[2], d0 = -1;
        double length;
        fb_beam_element_info(beam, s->at[i].element, nodes, &length, NULL);
        for (int q = 0; q < 12 && d0 < 0; ++q) {
            d0 = fb_beam_dof(beam, nodes[q / 6], q % 6);
        }
        int lo = d0 < 0 ? 0 : d0 - kd < 0 ? 0 : d0 - kd;
        if (d0 < 0 || lo + s->width > n) {
            lo = n - s->width;
        }
        s->lo[i] = lo;
        for (int k = 0; k < s->width; ++k) {
            double f[4];
            u[lo + k] = 1.0;
            fb_bridge_station_forces(br, s->at + i, u, f);
            u[lo + k] = 0.0;
            for (int q = 0; q < 4; ++q) {
                s->map[((size_t)i * 4 + (size_t)q) * (size_t)s->width + (size_t)k] = f[q];
            }
        }
    }
    free(u);
    return FB_OK;
}

static void stations_visit(void* user, int j, const BridgeWork* k) {
    Stations* s = user;
    for (int i = 0; i < s->count; ++i) {
        const double* ur = k->vr + s->lo[i];
        const double* ui = k->vi + s->lo[i];
        for (int q = 0; q < 4; ++q) {
            const double* m = s->map + ((size_t)i * 4 + (size_t)q) * (size_t)s->width;
            double fr = 0.0, fi = 0.0;
            for (int d = 0; d < s->width; ++d) {
                fr += m[d] * ur[d];
                fi += m[d] * ui[d];
            }
            s->Y[((size_t)j * (size_t)s->count + (size_t)i) * 4 + (size_t)q] = fr + I * fi;
        }
    }
}

/* Channel numbering of a bridge: per pontoon 7 (zeta, eta1..6), per station 4, then the cells. */
static int bridge_channel_names(fbSpectralResult* r, const Ctx* c, int stations) {
    static const char* const st_names[4] = {"N", "T", "My", "Mz"};
    int ch = 0;
    for (int p = 0; p < c->np; ++p) {
        snprintf(r->channels[ch++].name, FB_SPECTRAL_NAME_MAX, "p%02d_zeta", p + 1);
        for (int d = 0; d < 6; ++d) {
            snprintf(r->channels[ch++].name, FB_SPECTRAL_NAME_MAX, "p%02d_eta%d", p + 1, d + 1);
        }
    }
    for (int i = 0; i < stations; ++i) {
        for (int q = 0; q < 4; ++q) {
            snprintf(r->channels[ch++].name, FB_SPECTRAL_NAME_MAX, "s%02d_%s", i + 1, st_names[q]);
        }
    }
    for (int p = 0; p < c->np; ++p) {
        r->cell_channel[p] = ch;
        for (int i = 0; i < c->b[p].cells; ++i) {
            snprintf(r->channels[ch++].name, FB_SPECTRAL_NAME_MAX, "p%02d_rel_%03d", p + 1, i + 1);
        }
    }
    return ch;
}

/* The bridge's mean: its static response to each pontoon's static load and mean drag. */
static fbStatus bridge_mean(const Ctx* c, const fbBridgeSim* model, const Stations* s,
                            fbSpectralResult* r) {
    const fbBridge* br = fb_bridge_sim_bridge(model);
    int n = fb_beam_dof_count(br->beam);
    double* loads = malloc((size_t)c->np * 6 * sizeof *loads);
    double* u = malloc((size_t)n * sizeof *u);
    fbStatus st = loads && u ? FB_OK : FB_ERR_NOMEM;
    for (int p = 0; st == FB_OK && p < c->np; ++p) {
        double F[6];
        body_mean_drag(c->b + p, F);
        for (int d = 0; d < 6; ++d) {
            F[d] += c->b[p].lin.F_static[d];
        }
        to_global(c->b[p].R, F, loads + 6 * p);
    }
    if (st == FB_OK) {
        st = fb_bridge_sim_static(model, loads, u);
    }
    for (int p = 0; st == FB_OK && p < c->np; ++p) {
        double g[6], x[6];
        fb_beam_node_motion(br->beam, u, c->b[p].node, g);
        to_body(c->b[p].R, g, x);
        for (int d = 0; d < 6; ++d) {
            r->channels[7 * p + 1 + d].mean = x[d];
        }
        body_cell_means(r, c->b + p, x, r->cell_channel[p]);
    }
    for (int i = 0; st == FB_OK && i < s->count; ++i) {
        double f[4];
        fb_bridge_station_forces(br, s->at + i, u, f);
        for (int q = 0; q < 4; ++q) {
            r->channels[7 * c->np + 4 * i + q].mean = f[q];
        }
    }
    free(loads);
    free(u);
    return st;
}

/* Every component's channels of a bridge into the result. */
static fbStatus bridge_collect(const Ctx* c, const Stations* s, fbSpectralResult* res,
                               int coherent) {
    int rows_n = fb_forcing_row_count(fb_sim_forcing(c->b[0].sim));
    cplx* rows = malloc((size_t)rows_n * sizeof *rows);
    Acc acc, *r = &acc;
    if (!rows || acc_create(&acc, res, coherent) != FB_OK) {
        free(rows);
        return FB_ERR_NOMEM;
    }
    /* Pontoon by pontoon (its forcing's rows read component after component, the pages they lie
     * on kept at hand), then the stations: each channel takes its components in the order of the
     * frequencies, as before. */
    for (int p = 0; p < c->np; ++p) {
        const Body* b = c->b + p;
        const int cell0 = res->cell_channel[p];
        for (int f = 0; f < c->F; ++f) {
            for (int g = c->start[f]; g < c->start[f + 1]; ++g) {
                int j = c->order[g];
                body_rows(c, b, j, rows);
                result_add(r, 7 * p, f, rows[NCH + b->cells]);
                for (int d = 0; d < 6; ++d) {
                    result_add(r, 7 * p + 1 + d, f, b->X[6 * j + d]);
                }
                body_add_cells(r, b, rows, j, f, cell0);
            }
            acc_flush_range(&acc, f, 7 * p, 7 * p + 7);
            acc_flush_range(&acc, f, cell0, cell0 + b->cells);
        }
    }
    const int st0 = 7 * c->np;
    for (int f = 0; f < c->F; ++f) {
        for (int g = c->start[f]; g < c->start[f + 1]; ++g) {
            int j = c->order[g];
            for (int i = 0; i < s->count; ++i) {
                for (int q = 0; q < 4; ++q) {
                    result_add(r, st0 + 4 * i + q, f,
                               s->Y[((size_t)j * (size_t)s->count + (size_t)i) * 4 + (size_t)q]);
                }
            }
        }
        acc_flush_range(&acc, f, st0, st0 + 4 * s->count);
    }
    free(acc.sum);
    free(rows);
    return FB_OK;
}

/* ---- Plans: a model's unit loads kept for many solves -----------------------------------------
 */

struct fbSpectralPlan {
    Ctx c;
    const fbBridgeSim* model; /* NULL: one pontoon */
    BridgeWork k;
    Stations s;
    int iterations; /* of the last fb_spectral_plan_iterate */
    double change;
};

void fb_spectral_plan_destroy(fbSpectralPlan* plan) {
    if (!plan) {
        return;
    }
    free(plan->s.Y);
    free(plan->s.lo);
    free(plan->s.map);
    work_free(&plan->k);
    ctx_free(&plan->c);
    free(plan);
}

fbStatus fb_spectral_plan_sim(const fbSim* sim, double alpha, fbSpectralPlan** out, char* msg,
                              size_t msg_size) {
    *out = NULL;
    if (fb_sim_flow_cells(sim)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "model.deck: the frequency domain has the cell model only (not swe)");
    }
    fbSpectralPlan* plan = calloc(1, sizeof *plan);
    if (!plan) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the frequency domain");
    }
    fbStatus st = ctx_create(&plan->c, sim, 1);
    if (st == FB_OK) {
        st = body_setup(&plan->c, plan->c.b, sim, alpha, rows_cached(&plan->c, sim));
    }
    if (st != FB_OK) {
        fb_spectral_plan_destroy(plan);
        return st == FB_ERR_NOMEM
                   ? fb_fail(st, msg, msg_size, "out of memory for the frequency domain")
                   : st;
    }
    *out = plan;
    return FB_OK;
}

fbStatus fb_spectral_plan_bridge(const fbBridgeSim* model, double alpha,
                                 const fbBridgeStation* stations, int station_count, int many,
                                 fbSpectralPlan** out, char* msg, size_t msg_size) {
    *out = NULL;
    const fbBridge* br = fb_bridge_sim_bridge(model);
    const int np = fb_bridge_sim_pontoon_count(model);
    for (int p = 0; p < np; ++p) {
        if (fb_sim_flow_cells(fb_bridge_sim_pontoon(model, p))) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "model.deck, bridge.deck_models: the frequency domain has the cell "
                           "model only (pontoon %d has swe)",
                           p + 1);
        }
    }
    fbSpectralPlan* plan = calloc(1, sizeof *plan);
    if (!plan) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the frequency domain");
    }
    plan->model = model;
    plan->s = (Stations){stations, station_count, 0, NULL, NULL, NULL};
    Ctx* c = &plan->c;
    fbStatus st = ctx_create(c, fb_bridge_sim_pontoon(model, 0), np);
    /* The elevation rows are read once per result: kept for a plan of many solves only (else
     * each result reads them from the forcing again, which holds them unless it synthesises). */
    int cache = st == FB_OK && many && rows_cached(c, fb_bridge_sim_pontoon(model, 0));
    for (int p = 0; st == FB_OK && p < np; ++p) {
        Body* b = c->b + p;
        st = body_setup(c, b, fb_bridge_sim_pontoon(model, p), alpha, cache);
        double h = br->pontoons[p].heading * FB_PI / 180.0;
        double R[9] = {sin(h), -cos(h), 0.0, cos(h), sin(h), 0.0, 0.0, 0.0, 1.0};
        memcpy(b->R, R, sizeof R);
        b->node = br->pontoons[p].body_node;
        body_unit_blocks(b);
    }
    if (st == FB_OK) {
        st = work_create(c, model, many, &plan->k);
    }
    if (st == FB_OK) {
        st = stations_map(&plan->s, br, plan->k.n, plan->k.kd);
    }
    if (st == FB_OK && station_count > 0) {
        plan->s.Y =
            malloc((size_t)(c->J > 0 ? c->J : 1) * (size_t)station_count * 4 * sizeof *plan->s.Y);
        st = plan->s.Y ? FB_OK : FB_ERR_NOMEM;
    }
    if (st != FB_OK) {
        fb_spectral_plan_destroy(plan);
        return st == FB_ERR_NOMEM
                   ? fb_fail(st, msg, msg_size, "out of memory for the frequency domain")
                   : st;
    }
    *out = plan;
    return FB_OK;
}

fbStatus fb_spectral_plan_iterate(fbSpectralPlan* plan, const fbSpectralDef* def, double* sigma,
                                  double* change, char* msg, size_t msg_size) {
    Ctx* c = &plan->c;
    Stations* s = &plan->s;
    /* The components of the solve, the fixed point. */
    fbStatus st = ctx_select(c, def->amplitude);
    plan->iterations = 0;
    plan->change = 0.0;
    if (st == FB_OK) {
        st = plan->model ? iterate(c, &plan->k, def, s->count > 0 ? stations_visit : NULL, s,
                                   &plan->iterations, &plan->change, msg, msg_size)
                         : iterate(c, NULL, def, NULL, NULL, &plan->iterations, &plan->change, msg,
                                   msg_size);
    }
    for (int p = 0; sigma && p < c->np; ++p) {
        memcpy(sigma + FB_SPECTRAL_SIGMAS * p, c->b[p].sigma, sizeof c->b[p].sigma);
    }
    if (change) {
        *change = plan->change;
    }
    return st;
}

fbStatus fb_spectral_plan_result(fbSpectralPlan* plan, const fbSpectralDef* def,
                                 fbSpectralResult** out, char* msg, size_t msg_size) {
    *out = NULL;
    Ctx* c = &plan->c;
    Stations* s = &plan->s;
    int cells = 0;
    for (int p = 0; p < c->np; ++p) {
        cells += c->b[p].cells;
    }
    fbSpectralResult* r = NULL;
    fbStatus st =
        result_create(c, plan->model ? 7 * c->np + 4 * s->count + cells : SIM_CELLS + cells, &r);
    if (st == FB_OK && plan->model) {
        bridge_channel_names(r, c, s->count);
        st = bridge_collect(c, s, r, def->coherent);
        if (st == FB_OK) {
            st = bridge_mean(c, plan->model, s, r);
        }
    } else if (st == FB_OK) {
        st = sim_collect(c, r, def->coherent);
    }
    if (st != FB_OK) {
        fb_spectral_result_destroy(r);
        return st == FB_ERR_NOMEM
                   ? fb_fail(st, msg, msg_size, "out of memory for the frequency domain's result")
               : st == FB_ERR_INVALID
                   ? fb_fail(st, msg, msg_size,
                             "spectral: one result per solve (the last one took its variances)")
                   : st;
    }
    r->iterations = plan->iterations;
    r->change = plan->change;
    *out = r;
    return FB_OK;
}

fbStatus fb_spectral_plan_solve(fbSpectralPlan* plan, const fbSpectralDef* def,
                                fbSpectralResult** out, char* msg, size_t msg_size) {
    *out = NULL;
    fbStatus st = fb_spectral_plan_iterate(plan, def, NULL, NULL, msg, msg_size);
    return st == FB_OK ? fb_spectral_plan_result(plan, def, out, msg, msg_size) : st;
}

fbStatus fb_spectral_sim(const fbSim* sim, double alpha, const fbSpectralDef* def,
                         fbSpectralResult** out, char* msg, size_t msg_size) {
    fbSpectralPlan* plan = NULL;
    fbStatus st = fb_spectral_plan_sim(sim, alpha, &plan, msg, msg_size);
    if (st == FB_OK) {
        st = fb_spectral_plan_solve(plan, def, out, msg, msg_size);
    }
    fb_spectral_plan_destroy(plan);
    return st;
}

fbStatus fb_spectral_bridge(const fbBridgeSim* model, double alpha, const fbBridgeStation* stations,
                            int station_count, const fbSpectralDef* def, fbSpectralResult** out,
                            char* msg, size_t msg_size) {
    *out = NULL;
    fbSpectralPlan* plan = NULL;
    fbStatus st =
        fb_spectral_plan_bridge(model, alpha, stations, station_count, 0, &plan, msg, msg_size);
    if (st == FB_OK) {
        st = fb_spectral_plan_solve(plan, def, out, msg, msg_size);
    }
    fb_spectral_plan_destroy(plan);
    return st;
}
