/* Time-domain solver of one pontoon: equations of motion (memo eqs. 10-12), the built-in wave
 * excitation, viscous loads, water on deck resolved in the step, generalised-alpha integration
 * (docs/theory.md, "Time-domain solver"). */
#include <freeboard/sim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/swe.h>

#include "forcing.h"
#include "integrator.h"
#include "internal.h"

/* ---- Definitions ------------------------------------------------------------------------ */

fbBodyDef fb_body_def_default(void) {
    fbBodyDef b;
    memset(&b, 0, sizeof b);
    b.mass = 0.0; /* the displaced mass */
    b.cog[2] = -1.5;
    b.gyration[0] = 15.3;
    b.gyration[1] = 4.9;
    b.gyration[2] = 15.9;
    /* Constant added mass (estimates, docs/theory.md): across, along (CFD report KC 0.5), heave,
     * roll, pitch, yaw. */
    const double added[6] = {3.0e6, 5.644e5, 4.7e6, 8.8e8, 6.6e7, 7.0e8};
    /* Potential damping: about 5 % of critical in heave, roll and pitch. */
    const double damping[6] = {0.0, 0.0, 8.0e5, 1.6e8, 1.2e7, 0.0};
    /* The bridge as springs: about 40 s horizontal periods; nothing vertical. */
    const double springs[6] = {1.7e5, 1.1e5, 0.0, 0.0, 0.0, 4.1e7};
    for (int i = 0; i < 6; ++i) {
        b.added_mass[7 * i] = added[i];
        b.damping[7 * i] = damping[i];
        b.springs[7 * i] = springs[i];
    }
    b.viscous = FB_VISCOUS_DRAG;
    b.drag_cd[0] = 0.98;
    b.drag_cd[1] = 0.41;
    b.excitation = FB_EXCITATION_AUTO;
    b.radiation_memory = FB_MEMORY_STATE_SPACE;
    b.memory_time = 40.0;
    b.state_space = fb_state_space_def_default();
    return b;
}

fbSimDef fb_sim_def_default(void) {
    fbSimDef s;
    memset(&s, 0, sizeof s);
    s.duration = 10800.0;
    s.dt = 0.05;
    s.output_interval = 0.1;
    s.ramp = 20.0;
    s.rho_inf = 0.9;
    for (int i = 0; i < 6; ++i) {
        s.dofs[i] = 1;
    }
    s.tolerance = 1e-10;
    s.max_iterations = 20;
    s.deck = FB_DECK_IMPLICIT;
    s.heading = 90.0;
    return s;
}

/* ---- The model -------------------------------------------------------------------------- */

struct fbSim {
    fbDeck* deck;
    fbSimDef def;
    fbBodyDef body;
    double rho, g;
    double draft, length, beam;
    double M[36];        /* rigid-body mass + constant added mass */
    double A[36];        /* the added mass in M (WAMIT's, the case's, or the CFD rule's) */
    double B[36];        /* potential damping + linear viscous damping */
    double C[36];        /* hydrostatic + external stiffness */
    double F_static[6];  /* buoyancy minus weight at eta = 0 */
    double rho_volume;   /* the displaced mass rho V [kg] */
    double drag_area[2]; /* projected areas for drag across (x) and along (y) [m^2] */
    double quad[6];      /* quadratic damping */
    int free_count;
    int free_dof[6];
    /* Generalised-alpha constants. */
    fbGalpha ga; /* generalised-alpha constants (galpha.h) */
    long steps;
    int stride;
    long first_output;  /* step index of t = 0 */
    fbForcing* forcing; /* wave channels at the body */
    double current[2];  /* current velocity in the body frame [m/s] */
    fbMemory* memory;   /* radiation memory, or NULL */
    fbMemoryReport memory_report;
    fbCfdChoice cfd;
    double K0[36]; /* K(0) dt / 2: the memory's instantaneous damping */
    /* The convolution over the pairs (i, j) of free dofs whose K_ij is not identically zero:
     * pair p's samples K_ij(k dt) dt. */
    int pair_count;
    int pair_i[36], pair_j[36];
    double* pair_K; /* pair_count x memory->count */
    /* The state-space memory (hydro.radiation_memory true or state-space): the fits, their
     * discretisation at dt, and its states after the ring's 6 x count velocities (NULL, 0
     * with the convolution alone). */
    fbRadiationFit* fit;
    fbRadiationStep* ss;
    int ss_states;
    fbSwe* swe; /* the shallow-water deck model (model.deck: swe), or NULL */
    int probes; /* its edge points, elevation rows after the origin */
};

/* The evolving state of one run. */
struct fbSimState {
    fbIntegrator in; /* the motion x, v, a at t_n (6 values each), the steps (integrator.h) */
    double vectors[FB_INTEGRATOR_VECTORS * 6]; /* what `in` points into */
    double J[36];                              /* the last iteration's Jacobian */
    double t;
    fbDeckLoads deck; /* deck loads at (t, x, a) */
    double exc[6], visc[6];
    long cut_steps;
    double* zeta_now;      /* cells + 1 (origin): elevation at t */
    double* zeta_prev;     /* at the previous step */
    double* zeta_alpha;    /* at the alpha point */
    double* channels_now;  /* forcing channels at t */
    double* channels_prev; /* at the previous step */
    fbForcingCursor* cursor;
    fbDeckLoads lagged; /* previous step's deck loads, for FB_DECK_LAGGED */
    double* history;    /* radiation memory: ring of velocities, memory->count rows of 6 */
    int newest, filled;
    double mem_prev[6]; /* memory force at t_n [N, N m] */
    fbSimDeckState* ds; /* the deck model's own state (the water on a swe deck) */
    double mem_hist[6]; /* the part of the force at t_{n+1} from earlier velocities */
};
typedef struct fbSimState SimState;

/* The deck model's state in the steps of a run (forcing.h): nothing for the cell model; the
 * water on deck for the shallow-water model (model.deck: swe). */
struct fbSimDeckState {
    fbSweState* now;         /* the water on deck at t_n */
    fbSweState* trial;       /* scratch: the trial step's end */
    int failed;              /* the last trial advance failed */
    int have_trial;          /* the flow has been advanced in this step */
    fbDeckLoads pred;        /* its loads with the first iteration's motion */
    double x1[6], a1[6];     /* that motion */
    fbDeckLoads trial_loads; /* the deck loads at the trial step's end */
};

/* Writes "key: sentence" into msg and returns FB_ERR_INVALID. */
static fbStatus sim_invalid(char* msg, size_t msg_size, const char* key, const char* text) {
    if (msg && msg_size) {
        snprintf(msg, msg_size, "%s: %s", key, text);
    }
    return FB_ERR_INVALID;
}

/* Skew matrix S(r) with S(r) v = r x v, into a 3x3 block of a 6x6 matrix at (row, col), scaled. */
static void add_skew(double m[36], int row, int col, const double r[3], double scale) {
    m[6 * (row + 0) + col + 1] += -scale * r[2];
    m[6 * (row + 0) + col + 2] += scale * r[1];
    m[6 * (row + 1) + col + 0] += scale * r[2];
    m[6 * (row + 1) + col + 2] += -scale * r[0];
    m[6 * (row + 2) + col + 0] += -scale * r[1];
    m[6 * (row + 2) + col + 1] += scale * r[0];
}

/* Rigid-body mass matrix about the origin of a body of mass m with its centre of gravity at r
 * and radii of gyration k about axes through r. */
static void rigid_mass(double m, const double r[3], const double k[3], double M[36]) {
    memset(M, 0, 36 * sizeof M[0]);
    for (int i = 0; i < 3; ++i) {
        M[7 * i] = m;
    }
    add_skew(M, 0, 3, r, -m); /* F = -m r x alpha */
    add_skew(M, 3, 0, r, m);  /* M = m r x a */
    /* Inertia about the origin: I_cog + m (|r|^2 I - r r^T). */
    double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double v = (i == j ? m * k[i] * k[i] + m * rr : 0.0) - m * r[i] * r[j];
            M[6 * (3 + i) + 3 + j] = v;
        }
    }
}

/* The CFD report's Table 20 (oscillation along the long axis, no current): period [s], velocity
 * amplitude [m/s], added mass [t], damping [kN s/m]. KC = V T / 14.9 m. */
static const double cfd_table20[][4] = {
    {15.0, 0.500, 564.0, 62.0}, {15.0, 0.990, 544.0, 64.0},  {15.0, 1.990, 561.0, 81.0},
    {15.0, 2.980, 574.0, 99.0}, {15.0, 3.970, 591.0, 123.0}, {8.0, 1.870, 592.0, 185.0},
    {8.0, 3.725, 602.0, 216.0}, {25.0, 0.595, 527.0, 31.0},  {30.0, 9.935, 606.0, 194.0},
};
#define CFD_LENGTH 14.9 /* the report's characteristic length [m] */

/* The sea's peak period and KC along the long axis at mid-draft: KC = u_a Tp / B with u_a the
 * velocity amplitude along y at z = -D/2: a regular wave's own, an irregular sea's significant
 * amplitude 2 sigma_u (as Hs / 2 = 2 sqrt(m0)). */
static void sea_kc(const fbWaves* waves, double draft, double beam, double heading, double* kc,
                   double* tp) {
    *kc = 0.0;
    *tp = 0.0;
    if (!waves) {
        return;
    }
    fbWaveComponents c = fb_waves_components(waves);
    double var = 0.0, amax = 0.0, depth = fb_waves_depth(waves);
    double theta = (heading - 90.0) * FB_PI / 180.0;
    for (int j = 0; j < c.count; ++j) {
        double z = -0.5 * draft, k = c.k[j];
        double zu = (depth <= 0.0 || k * depth > 30.0) ? exp(k * z)
                                                       : cosh(k * (z + depth)) / sinh(k * depth);
        double u = c.a[j] * c.w[j] * zu * sin(c.beta[j] - theta);
        var += 0.5 * u * u;
        if (c.a[j] > amax) {
            amax = c.a[j];
            *tp = 2.0 * FB_PI / c.w[j];
        }
    }
    double ua = c.count == 1 ? sqrt(2.0 * var) : 2.0 * sqrt(var);
    *kc = ua * *tp / beam;
}

/* The rule of docs/theory.md: the cases at the period nearest Tp, linear in KC between them
 * (clamped outside, and flagged). */
static void cfd_rule(double kc, double tp, fbCfdChoice* out) {
    const int n = (int)(sizeof cfd_table20 / sizeof cfd_table20[0]);
    double best = INFINITY, tcase = 0.0;
    for (int i = 0; i < n; ++i) {
        if (fabs(cfd_table20[i][0] - tp) < best) {
            best = fabs(cfd_table20[i][0] - tp);
            tcase = cfd_table20[i][0];
        }
    }
    double lo_kc = -INFINITY, hi_kc = INFINITY, lo[2] = {0, 0}, hi[2] = {0, 0};
    double min_kc = INFINITY, max_kc = -INFINITY, at_min[2] = {0, 0}, at_max[2] = {0, 0};
    for (int i = 0; i < n; ++i) {
        if (cfd_table20[i][0] != tcase) {
            continue;
        }
        double k = cfd_table20[i][1] * tcase / CFD_LENGTH;
        double v[2] = {cfd_table20[i][2] * 1e3, cfd_table20[i][3] * 1e3};
        if (k <= kc && k > lo_kc) {
            lo_kc = k, lo[0] = v[0], lo[1] = v[1];
        }
        if (k >= kc && k < hi_kc) {
            hi_kc = k, hi[0] = v[0], hi[1] = v[1];
        }
        if (k < min_kc) {
            min_kc = k, at_min[0] = v[0], at_min[1] = v[1];
        }
        if (k > max_kc) {
            max_kc = k, at_max[0] = v[0], at_max[1] = v[1];
        }
    }
    out->used = 1;
    out->kc = kc;
    out->period = tp;
    out->table_period = tcase;
    if (!isfinite(lo_kc) || !isfinite(hi_kc)) {
        const double* v = !isfinite(lo_kc) ? at_min : at_max;
        out->added_mass = v[0];
        out->damping = v[1];
        out->clamped = 1;
    } else {
        double w = hi_kc > lo_kc ? (kc - lo_kc) / (hi_kc - lo_kc) : 0.0;
        out->added_mass = (1.0 - w) * lo[0] + w * hi[0];
        out->damping = (1.0 - w) * lo[1] + w * hi[1];
    }
}

/* 1 when pair (i, j) of the memory is the state-space model's (fitted) or was dropped by it. */
static int ss_handles(const fbSim* s, int i, int j) {
    for (int p = 0; s->fit && p < s->fit->pair_count; ++p) {
        const fbRadiationPair* pr = s->fit->pairs + p;
        if (pr->i == i && pr->j == j) {
            return pr->kind == FB_SS_FITTED || pr->kind == FB_SS_DROPPED;
        }
    }
    return 0;
}

/* The state-space memory of a model whose convolution memory is made: the fits (copied from
 * `like` when it was made from the same data, dt, memory time, fits' definition and dofs),
 * their discretisation, and the refusal of a fallback when state-space was asked for by name. */
static fbStatus build_state_space(fbSim* s, const fbSim* like, const fbPontoonDef* pontoon,
                                  char* msg, size_t msg_size) {
    int mode = s->body.radiation_memory;
    if (mode != FB_MEMORY_STATE_SPACE && mode != FB_MEMORY_STATE_SPACE_ONLY) {
        return FB_OK;
    }
    fbStatus st;
    if (like && like->fit && like->memory && like->body.wamit == s->body.wamit &&
        like->def.dt == s->def.dt && like->body.memory_time == s->body.memory_time &&
        like->body.state_space.tolerance == s->body.state_space.tolerance &&
        like->body.state_space.max_order == s->body.state_space.max_order &&
        memcmp(like->def.dofs, s->def.dofs, sizeof s->def.dofs) == 0) {
        st = fb_radiation_fit_copy(like->fit, &s->fit);
    } else {
        /* Rotations compared with translations over the square root of the plan area. */
        fbStateSpaceDef d = s->body.state_space;
        d.length = sqrt(fb_plan_area(pontoon));
        st = fb_radiation_fit_create(&s->body.wamit->radiation, s->memory->A_inf, s->def.dofs, &d,
                                     &s->fit, msg, msg_size);
    }
    if (st != FB_OK) {
        return st;
    }
    for (int p = 0; mode == FB_MEMORY_STATE_SPACE_ONLY && p < s->fit->pair_count; ++p) {
        const fbRadiationPair* pr = s->fit->pairs + p;
        if (pr->kind == FB_SS_CONVOLUTION) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "hydro.radiation_memory: state-space: the pair (%d, %d) would fall "
                           "back to the convolution: %s (true allows that)",
                           pr->i + 1, pr->j + 1, pr->reason);
        }
    }
    st = fb_radiation_step_create(s->fit, s->def.dt, &s->ss);
    if (st != FB_OK) {
        return fb_fail(st, msg, msg_size, "%s for the state-space radiation memory",
                       st == FB_ERR_NOMEM ? "out of memory" : "simulation.dt is not valid");
    }
    s->ss_states = fb_radiation_step_states(s->ss);
    return FB_OK;
}

/* The pairs of free dofs the memory couples, with their kernels laid out for the convolution. */
static fbStatus build_memory_pairs(fbSim* s) {
    const fbMemory* m = s->memory;
    s->pair_count = 0;
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            if (!s->def.dofs[i] || !s->def.dofs[j] || ss_handles(s, i, j)) {
                continue;
            }
            int nonzero = 0;
            for (int k = 0; k < m->count && !nonzero; ++k) {
                nonzero = m->K[36 * (size_t)k + 6 * (size_t)i + (size_t)j] != 0.0;
            }
            if (nonzero) {
                s->pair_i[s->pair_count] = i;
                s->pair_j[s->pair_count] = j;
                s->pair_count++;
            }
        }
    }
    s->pair_K = malloc((size_t)(s->pair_count > 0 ? s->pair_count : 1) * (size_t)m->count *
                       sizeof *s->pair_K);
    if (!s->pair_K) {
        return FB_ERR_NOMEM;
    }
    for (int p = 0; p < s->pair_count; ++p) {
        for (int k = 0; k < m->count; ++k) {
            s->pair_K[(size_t)p * (size_t)m->count + (size_t)k] =
                m->K[36 * (size_t)k + 6 * (size_t)s->pair_i[p] + (size_t)s->pair_j[p]] * m->dt;
        }
    }
    return FB_OK;
}

/* sum_{q < n} K[q] v[-q], in four interleaved partial sums s_l over q = l mod 4 (independent
 * chains of additions; the order is fixed, so the result does not depend on the compiler or the
 * machine). With GCC the four sums are the lanes of one vector (the same products and sums,
 * lane by lane), and memory_history, its caller, is compiled for AVX2 as well as for plain
 * x86-64, chosen when the library loads: the radiation memory is most of a step of a bridge
 * on WAMIT data. */
#if defined(__GNUC__) && !defined(__clang__)
typedef double fbVec4 __attribute__((vector_size(32)));
typedef long long fbVec4i __attribute__((vector_size(32)));
static inline __attribute__((always_inline)) double dot_reversed(const double* K, const double* v,
                                                                 int n) {
    fbVec4 acc = {0.0, 0.0, 0.0, 0.0};
    const fbVec4i reverse = {3, 2, 1, 0};
    int q = 0;
    for (; q + 3 < n; q += 4) {
        fbVec4 k, x;
        memcpy(&k, K + q, sizeof k);     /* K[q], ..., K[q + 3] */
        memcpy(&x, v - q - 3, sizeof x); /* v[-q - 3], ..., v[-q] */
        acc += k * __builtin_shuffle(x, reverse);
    }
    double s0 = acc[0], s1 = acc[1], s2 = acc[2], s3 = acc[3];
    for (; q < n; ++q) {
        s0 += K[q] * v[-q];
    }
    return (s0 + s1) + (s2 + s3);
}
#else
static double dot_reversed(const double* K, const double* v, int n) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int q = 0;
    for (; q + 3 < n; q += 4) {
        s0 += K[q] * v[-q];
        s1 += K[q + 1] * v[-q - 1];
        s2 += K[q + 2] * v[-q - 2];
        s3 += K[q + 3] * v[-q - 3];
    }
    for (; q < n; ++q) {
        s0 += K[q] * v[-q];
    }
    return (s0 + s1) + (s2 + s3);
}
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define FB_MEMORY_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FB_MEMORY_CLONES
#endif

/* The memory integral of the velocities before the newest ring row (which holds v_{n+1}, not
 * yet known, and is skipped): sum_{k=1}^{filled-1} c_k K_k v(t_{n+1} - k dt) dt, c = 1/2 at the
 * far end; the same sum as fb_memory_force with a zero newest row, over the coupled pairs. */
FB_MEMORY_CLONES static void memory_history(const fbSim* s, const double* ring, int newest,
                                            int filled, double out[6]) {
    const int count = s->memory->count;
    memset(out, 0, 6 * sizeof out[0]);
    if (filled < 2) {
        return;
    }
    /* The state-space pairs: their states after the ring, v(t_n) in the row before newest. */
    if (s->ss) {
        int prev = newest > 0 ? newest - 1 : count - 1;
        double v[6];
        for (int j = 0; j < 6; ++j) {
            v[j] = ring[(size_t)j * (size_t)count + (size_t)prev];
        }
        fb_radiation_step_history(s->ss, ring + 6 * (size_t)count, v, out);
    }
    for (int p = 0; p < s->pair_count; ++p) {
        const double* K = s->pair_K + (size_t)p * (size_t)count;
        const double* v = ring + (size_t)s->pair_j[p] * (size_t)count;
        double sum = 0.0;
        /* Rows newest-1 down to newest-(filled-1), in at most two contiguous runs. */
        int k = 1, row = newest - 1;
        while (k < filled) {
            if (row < 0) {
                row += count;
            }
            int run = row + 1 < filled - k ? row + 1 : filled - k;
            sum += dot_reversed(K + k, v + row, run);
            k += run;
            row -= run;
        }
        /* The trapezoid's half weight at the far end. */
        int far_row = (newest - (filled - 1)) % count;
        if (far_row < 0) {
            far_row += count;
        }
        sum -= 0.5 * K[filled - 1] * v[far_row];
        out[s->pair_i[p]] += sum;
    }
}

/* Advances the state-space states over the step to the ring's row `newest` (which holds
 * v(t_{n+1}); the row before it v(t_n)). */
static void memory_advance(const fbSim* s, double* ring, int newest) {
    if (!s->ss) {
        return;
    }
    const int count = s->memory->count;
    int prev = newest > 0 ? newest - 1 : count - 1;
    double v0[6], v1[6];
    for (int j = 0; j < 6; ++j) {
        v0[j] = ring[(size_t)j * (size_t)count + (size_t)prev];
        v1[j] = ring[(size_t)j * (size_t)count + (size_t)newest];
    }
    fb_radiation_step_advance(s->ss, ring + 6 * (size_t)count, v0, v1);
}

/* A copy of a radiation memory (freed by fb_memory_destroy). */
static fbStatus memory_copy(const fbMemory* src, fbMemory** out) {
    *out = NULL;
    fbMemory* m = malloc(sizeof *m);
    if (!m) {
        return FB_ERR_NOMEM;
    }
    *m = *src;
    m->K = malloc(36 * (size_t)src->count * sizeof *m->K);
    if (!m->K) {
        free(m);
        return FB_ERR_NOMEM;
    }
    memcpy(m->K, src->K, 36 * (size_t)src->count * sizeof *m->K);
    *out = m;
    return FB_OK;
}

/* fb_sim_create; with check_dofs 0 a free dof may lack stiffness (a body of the bridge, held
 * by the girder); `like` (may be NULL) is a model whose radiation memory is copied when it was
 * made from the same WAMIT data, dt and memory time, and whose wave-channel table is shared
 * when the channels are the same (fb_forcing_create). */
static fbStatus sim_create(const fbPontoonDef* pontoon, const fbDeckDef* deck_def,
                           const fbDeckModelDef* model, const fbWaterDef* water,
                           const fbBodyDef* body, const fbSimDef* def, const fbWaves* waves,
                           int check_dofs, const fbSim* like, fbSim** out, char* msg,
                           size_t msg_size) {
    *out = NULL;
    char text[256];

    /* The run's parameters. */
    if (!(isfinite(def->duration) && def->duration > 0.0)) {
        return sim_invalid(msg, msg_size, "simulation.duration", "must be a positive time in s");
    }
    if (!(isfinite(def->dt) && def->dt > 0.0 && def->dt <= def->duration)) {
        return sim_invalid(msg, msg_size, "simulation.dt",
                           "must be a positive time step in s, at most the duration");
    }
    double ratio = def->output_interval / def->dt;
    if (!(isfinite(ratio) && ratio >= 1.0 - 1e-9 && fabs(ratio - floor(ratio + 0.5)) < 1e-6)) {
        snprintf(text, sizeof text, "must be a whole multiple of dt (%g s), got %g s", def->dt,
                 def->output_interval);
        return sim_invalid(msg, msg_size, "simulation.output_interval", text);
    }
    if (!(isfinite(def->ramp) && def->ramp >= 0.0)) {
        return sim_invalid(msg, msg_size, "simulation.ramp", "must be a time >= 0 s");
    }
    /* The step count before it becomes a long (timeseries.csv: about 250 bytes a row). */
    fbStatus st =
        fb_count_check((def->ramp + def->duration) / def->dt, FB_COUNT_MAX_STEPS, 250.0 / ratio,
                       "simulation: the number of steps (ramp + duration) / dt",
                       "of timeseries.csv", msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    if (!(def->rho_inf >= 0.0 && def->rho_inf <= 1.0)) {
        return sim_invalid(msg, msg_size, "simulation.rho_inf", "must be in [0, 1]");
    }
    if (!(def->tolerance > 0.0 && def->tolerance < 1.0) || def->max_iterations < 1) {
        return sim_invalid(msg, msg_size, "simulation.tolerance",
                           "must be in (0, 1) with at least one iteration");
    }
    if (!(isfinite(def->current_speed) && def->current_speed >= 0.0)) {
        return sim_invalid(msg, msg_size, "current.speed", "must be a speed >= 0 m/s");
    }
    if (waves && def->dt > fb_waves_max_dt(waves) * (1.0 + 1e-12)) {
        snprintf(text, sizeof text,
                 "%g s is larger than a quarter of the shortest wave period (%g s allowed)",
                 def->dt, fb_waves_max_dt(waves));
        return sim_invalid(msg, msg_size, "simulation.dt", text);
    }

    fbSim* s = calloc(1, sizeof *s);
    if (!s) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the pontoon model");
    }
    st = fb_deck_create(pontoon, deck_def, model, water, &s->deck, msg, msg_size);
    if (st != FB_OK) {
        free(s);
        return st;
    }
    s->def = *def;
    s->body = *body;
    if (s->body.excitation == FB_EXCITATION_AUTO) {
        s->body.excitation = body->wamit && body->wamit->has_excitation ? FB_EXCITATION_WAMIT
                                                                        : FB_EXCITATION_BUILTIN;
    }
    body = &s->body;
    s->rho = water->density;
    s->g = water->gravity;
    s->draft = pontoon->draft;
    s->length = pontoon->length;
    s->beam = pontoon->beam;

    /* Mass: rigid body (from the .mmx when WAMIT gives it and no mass is set) plus added mass. */
    const fbWamitData* wd = body->wamit;
    double area = fb_plan_area(pontoon), volume = area * pontoon->draft;
    if (wd && wd->volume > 0.0) {
        volume = wd->volume;
    }
    double mass = body->mass > 0.0 ? body->mass : (wd && wd->has_mass ? wd->mass : s->rho * volume);
    if (!(isfinite(mass) && mass > 0.0)) {
        fb_sim_destroy(s);
        return sim_invalid(msg, msg_size, "body.mass", "must be a positive mass in kg");
    }
    s->body.mass = mass;
    if (wd && wd->has_mass && body->mass <= 0.0) {
        memcpy(s->M, wd->M, sizeof s->M);
    } else {
        rigid_mass(mass, body->cog, body->gyration, s->M);
    }
    double weight[36], added[36];
    fb_stiffness_weight(mass, s->g, body->cog, weight);
    if (wd) {
        /* WAMIT: A_inf with the memory, or A and B at one frequency; its .hst hydrostatics,
         * whose weight term (WAMIT's mass at its centre of gravity) is replaced by the case's. */
        double A[36], B[36];
        if (body->radiation_memory) {
            if (like && like->memory && like->body.wamit == wd && like->def.dt == def->dt &&
                like->body.memory_time == body->memory_time) {
                st = memory_copy(like->memory, &s->memory);
                s->memory_report = like->memory_report;
            } else {
                st = fb_memory_create(&wd->radiation, def->dt, body->memory_time, &s->memory,
                                      &s->memory_report, msg, msg_size);
            }
            if (st != FB_OK) {
                fb_sim_destroy(s);
                return st;
            }
            memcpy(A, s->memory->A_inf, sizeof A);
            memset(B, 0, sizeof B);
            st = build_state_space(s, like, pontoon, msg, msg_size);
            if (st == FB_OK && build_memory_pairs(s) != FB_OK) {
                st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the radiation memory");
            }
            if (st != FB_OK) {
                fb_sim_destroy(s);
                return st;
            }
            /* The instantaneous part: K(0) dt / 2 of the convolution's pairs, the state-space
             * model's D at its own. */
            double D[36] = {0};
            if (s->ss) {
                fb_radiation_step_instant(s->ss, D);
            }
            for (int i = 0; i < 36; ++i) {
                s->K0[i] = ss_handles(s, i / 6, i % 6) ? D[i] : 0.5 * def->dt * s->memory->K[i];
            }
        } else {
            double w0 = body->frequency;
            if (!(w0 > 0.0) && waves) {
                double lo, hi;
                fb_waves_band(waves, &lo, &hi);
                w0 =
                    2.0 * FB_PI /
                    fmax(1e-9, 0.5 * (2.0 * FB_PI / fmax(lo, 1e-9) + 2.0 * FB_PI / fmax(hi, 1e-9)));
            }
            if (!(w0 > 0.0)) {
                fb_sim_destroy(s);
                return sim_invalid(msg, msg_size, "hydro.frequency",
                                   "is needed for constant WAMIT coefficients without waves");
            }
            fb_radiation_at(&wd->radiation, w0, A, B);
        }
        double wamit_weight[36];
        fb_stiffness_weight(wd->has_mass ? wd->mass : mass, s->g, wd->cg, wamit_weight);
        for (int i = 0; i < 36; ++i) {
            added[i] = A[i];
            s->B[i] = B[i];
            s->C[i] = wd->C[i] - (wd->has_cg ? wamit_weight[i] : 0.0) + weight[i];
        }
    } else {
        for (int i = 0; i < 36; ++i) {
            added[i] = body->added_mass[i];
            s->B[i] = body->damping[i];
        }
        /* Hydrostatics of the prism (waterplane = plan, buoyancy at z_B = -D/2) and the weight,
         * about the origin. */
        double ixx, iyy;
        fb_plan_moments(pontoon, &ixx, &iyy);
        double rg = s->rho * s->g, zb = -0.5 * pontoon->draft;
        s->C[7 * 2] = rg * area;
        s->C[7 * 3] = rg * ixx + rg * volume * zb;
        s->C[7 * 4] = rg * iyy + rg * volume * zb;
        for (int i = 0; i < 36; ++i) {
            s->C[i] += weight[i];
        }
    }
    for (int i = 0; i < 36; ++i) {
        s->C[i] += body->springs[i];
    }
    s->F_static[2] = s->rho * s->g * volume - mass * s->g;
    s->rho_volume = s->rho * volume;
    for (int i = 0; i < 6; ++i) {
        s->F_static[i] += body->load[i];
    }
    if (body->excitation == FB_EXCITATION_WAMIT && !(wd && wd->has_excitation)) {
        fb_sim_destroy(s);
        return sim_invalid(msg, msg_size, "hydro.excitation",
                           "wamit needs the WAMIT .3 file (hydro.wamit with prefix.3)");
    }

    /* The CFD report's rigid-lid added mass and damping along the long axis (viscous cfd), or a
     * coefficients file: they replace, never add to, the added mass in that direction. */
    if (body->viscous == FB_VISCOUS_CFD || body->coefficients) {
        double kc, tp;
        sea_kc(waves, pontoon->draft, pontoon->beam, def->heading, &kc, &tp);
        const fbCoefficientEntry* e =
            body->coefficients ? fb_coefficients_find(body->coefficients, FB_DIRECTION_LONG, tp, kc)
                               : NULL;
        if (e) {
            s->cfd = (fbCfdChoice){
                1, kc, tp, 0.5 * (e->period_min + e->period_max), e->added_mass, e->linear_damping,
                0, 1};
            s->quad[1] = e->quadratic_damping;
        } else if (body->viscous == FB_VISCOUS_CFD) {
            cfd_rule(kc, tp, &s->cfd);
        }
        if (s->cfd.used) {
            added[7] = s->cfd.added_mass;
            s->body.added_mass[7] = s->cfd.added_mass; /* for the horizontal inertia force */
            s->B[7] += s->cfd.damping;
        }
        /* Other directions of a coefficients file: their added mass. */
        const int dof_of[3] = {1, 0, 2};
        for (int d = 1; body->coefficients && d < 3; ++d) {
            const fbCoefficientEntry* o =
                fb_coefficients_find(body->coefficients, (fbDirection)d, tp, kc);
            if (o) {
                added[7 * dof_of[d]] = o->added_mass;
                s->body.added_mass[7 * dof_of[d]] = o->added_mass;
            }
        }
    }
    for (int i = 0; i < 36; ++i) {
        s->M[i] += added[i];
    }
    memcpy(s->A, added, sizeof s->A);

    /* Viscous loads. */
    s->drag_area[0] = pontoon->length * pontoon->draft;
    s->drag_area[1] = pontoon->beam * pontoon->draft;
    for (int i = 0; i < 6; ++i) {
        s->quad[i] = body->viscous_quadratic[i];
        int horizontal = i < 2;
        if (body->viscous_linear[i] != 0.0 && horizontal && body->viscous == FB_VISCOUS_DRAG) {
            fb_sim_destroy(s);
            snprintf(text, sizeof text,
                     "dof %d has drag and a linear viscous damping: choose one model per degree "
                     "of freedom",
                     i + 1);
            return sim_invalid(msg, msg_size, "hydro.viscous", text);
        }
        if (body->viscous_quadratic[i] != 0.0 &&
            ((horizontal && body->viscous == FB_VISCOUS_DRAG) || body->viscous_linear[i] != 0.0)) {
            fb_sim_destroy(s);
            snprintf(text, sizeof text,
                     "dof %d has two viscous models: choose one per degree of freedom", i + 1);
            return sim_invalid(msg, msg_size, "hydro.viscous", text);
        }
        s->B[7 * i] += body->viscous_linear[i];
    }

    /* Free degrees of freedom: each needs mass and stiffness (or damping, for a drifting dof). */
    static const char* const dof_names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
    for (int i = 0; i < 6; ++i) {
        if (!def->dofs[i]) {
            continue;
        }
        if (check_dofs && (!(s->M[7 * i] > 0.0) || !(s->C[7 * i] > 0.0))) {
            snprintf(text, sizeof text,
                     "degree of freedom %d (%s) is free but has no %s: hold it with "
                     "simulation.dofs or give it %s",
                     i + 1, dof_names[i], s->M[7 * i] > 0.0 ? "stiffness" : "mass",
                     s->M[7 * i] > 0.0 ? "springs" : "mass or added mass");
            fb_sim_destroy(s);
            return sim_invalid(msg, msg_size, "simulation.dofs", text);
        }
        s->free_dof[s->free_count++] = i;
    }

    /* Generalised-alpha constants (Chung and Hulbert 1993). */
    s->ga = fb_galpha_make(def->rho_inf, def->dt);

    /* Steps: from -ramp to duration. */
    s->first_output = (long)floor(def->ramp / def->dt + 0.5);
    s->steps = s->first_output + (long)floor(def->duration / def->dt + 0.5);
    s->stride = (int)floor(ratio + 0.5);

    /* Current in the body frame (global direction minus the body's x axis direction). */
    double theta = (def->heading - 90.0) * FB_PI / 180.0;
    double cdir = def->current_direction * FB_PI / 180.0 - theta;
    s->current[0] = def->current_speed * cos(cdir);
    s->current[1] = def->current_speed * sin(cdir);

    /* The wave channels at the body. */
    /* The shallow-water deck model and its edge points, where the waves are needed too. */
    double* px = NULL;
    double* py = NULL;
    unsigned char* pregion = NULL;
    if (model->flow == FB_DECK_SWE) {
        fbSweDef sd = fb_swe_def_default();
        sd.dx = model->swe.dx;
        sd.cfl = model->swe.cfl;
        sd.h_film = model->swe.h_film;
        sd.scheme = (fbSweScheme)model->swe.scheme;
        st = fb_swe_create(pontoon, &sd, model, water, &s->swe, msg, msg_size);
        if (st != FB_OK) {
            fb_sim_destroy(s);
            return st;
        }
        s->probes = fb_swe_probe_count(s->swe);
        size_t np = (size_t)(s->probes > 0 ? s->probes : 1);
        px = malloc(np * sizeof *px);
        py = malloc(np * sizeof *py);
        pregion = malloc(np);
        if (!px || !py || !pregion) {
            free(px);
            free(py);
            free(pregion);
            fb_sim_destroy(s);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the pontoon model");
        }
        fb_swe_probes(s->swe, px, py);
        double bow_start = 0.5 * pontoon->length - fb_pontoon_bow_length(pontoon);
        for (int i = 0; i < s->probes; ++i) {
            pregion[i] = fabs(py[i]) > bow_start ? FB_REGION_BOW : FB_REGION_SIDE;
        }
    }
    st = fb_forcing_create(s->deck, pontoon, water, body, def, waves, s->probes, px, py, pregion,
                           like ? like->forcing : NULL, &s->forcing, msg, msg_size);
    free(px);
    free(py);
    free(pregion);
    if (st != FB_OK) {
        fb_sim_destroy(s);
        return st;
    }
    *out = s;
    return FB_OK;
}

fbStatus fb_sim_create(const fbPontoonDef* pontoon, const fbDeckDef* deck_def,
                       const fbDeckModelDef* model, const fbWaterDef* water, const fbBodyDef* body,
                       const fbSimDef* def, const fbWaves* waves, fbSim** out, char* msg,
                       size_t msg_size) {
    return sim_create(pontoon, deck_def, model, water, body, def, waves, 1, NULL, out, msg,
                      msg_size);
}

fbStatus fb_sim_create_like(const fbPontoonDef* pontoon, const fbDeckDef* deck_def,
                            const fbDeckModelDef* model, const fbWaterDef* water,
                            const fbBodyDef* body, const fbSimDef* def, const fbWaves* waves,
                            const fbSim* like, fbSim** out, char* msg, size_t msg_size) {
    return sim_create(pontoon, deck_def, model, water, body, def, waves, 1, like, out, msg,
                      msg_size);
}

fbStatus fb_sim_create_body(const fbPontoonDef* pontoon, const fbDeckDef* deck_def,
                            const fbDeckModelDef* model, const fbWaterDef* water,
                            const fbBodyDef* body, const fbSimDef* def, const fbWaves* waves,
                            const fbSim* like, fbSim** out, char* msg, size_t msg_size) {
    return sim_create(pontoon, deck_def, model, water, body, def, waves, 0, like, out, msg,
                      msg_size);
}

void fb_sim_destroy(fbSim* sim) {
    if (!sim) {
        return;
    }
    fb_forcing_destroy(sim->forcing);
    fb_swe_destroy(sim->swe);
    fb_memory_destroy(sim->memory);
    fb_radiation_step_destroy(sim->ss);
    fb_radiation_fit_destroy(sim->fit);
    free(sim->pair_K);
    fb_deck_destroy(sim->deck);
    free(sim);
}

const fbDeck* fb_sim_deck(const fbSim* sim) {
    return sim->deck;
}

void fb_sim_matrices(const fbSim* sim, double mass[36], double damping[36], double stiffness[36]) {
    memcpy(mass, sim->M, sizeof sim->M);
    memcpy(damping, sim->B, sizeof sim->B);
    memcpy(stiffness, sim->C, sizeof sim->C);
}

void fb_sim_added_mass(const fbSim* sim, double added_mass[36]) {
    memcpy(added_mass, sim->A, sizeof sim->A);
}

double fb_sim_dt(const fbSim* sim) {
    return sim->def.dt;
}

int fb_sim_deck_flow(const fbSim* sim, const fbSimState* state, double* water, double* inflow,
                     double* outflow) {
    if (!fb_sim_deck_state_flow(sim, state->ds, water, inflow, outflow)) {
        return 0;
    }
    return 1;
}

const fbCells* fb_sim_flow_cells(const fbSim* sim) {
    return sim->swe ? fb_swe_cells(sim->swe) : NULL;
}

int fb_sim_flow_depth(const fbSim* sim, const fbSimState* state, double* h) {
    if (!fb_sim_deck_state_depth(sim, state->ds, h)) {
        return 0;
    }
    return 1;
}

void fb_sim_static_balance(const fbSim* sim, double load[6], double* mass, double* displaced_mass) {
    memcpy(load, sim->F_static, sizeof sim->F_static);
    *mass = sim->body.mass;
    *displaced_mass = sim->rho_volume;
}

long fb_sim_nu_outside(const fbSim* sim) {
    return fb_forcing_nu_outside(sim->forcing);
}

fbCfdChoice fb_sim_cfd_choice(const fbSim* sim) {
    return sim->cfd;
}

const fbMemory* fb_sim_memory(const fbSim* sim, fbMemoryReport* report) {
    if (report && sim->memory) {
        *report = sim->memory_report;
    }
    return sim->memory;
}

long fb_sim_step_count(const fbSim* sim) {
    return sim->steps;
}

int fb_sim_output_stride(const fbSim* sim) {
    return sim->stride;
}

/* ---- Loads ------------------------------------------------------------------------------ */

/* Viscous loads at body velocity v with fluid velocity u (x, y, at mid-draft, body frame);
 * `dfdv` (may be NULL) receives -d F / d v (a damping matrix). */
static void viscous_loads(const fbSim* s, const double v[6], const double u[2], double F[6],
                          double dfdv[36]) {
    memset(F, 0, 6 * sizeof F[0]);
    if (dfdv) {
        memset(dfdv, 0, 36 * sizeof dfdv[0]);
    }
    const double h = 0.5 * s->draft; /* lever of a force at mid-draft */
    if (s->body.viscous == FB_VISCOUS_DRAG || s->body.viscous == FB_VISCOUS_CFD) {
        /* Relative velocity at mid-draft: fluid + current - (v + omega x r), r = (0, 0, -D/2). */
        double rel[2] = {u[0] + s->current[0] - (v[0] - h * v[4]),
                         u[1] + s->current[1] - (v[1] + h * v[3])};
        for (int k = 0; k < 2; ++k) {
            if (!s->def.dofs[k] || (k == 1 && s->body.viscous == FB_VISCOUS_CFD)) {
                continue; /* with cfd the long axis has the CFD report's linear damping */
            }
            double c = 0.5 * s->rho * s->body.drag_cd[k] * s->drag_area[k];
            double f = c * fabs(rel[k]) * rel[k];
            F[k] += f;
            if (dfdv) {
                /* d f / d rel = 2 c |rel|; rel falls with v[k] and with the rotation term. */
                double d = 2.0 * c * fabs(rel[k]);
                dfdv[6 * k + k] += d;
                dfdv[6 * k + (k == 0 ? 4 : 3)] += (k == 0 ? -h : h) * d;
            }
        }
        /* Moments of the forces at mid-draft: Mx = (D/2) Fy, My = -(D/2) Fx. */
        F[3] += h * F[1];
        F[4] += -h * F[0];
        if (dfdv) {
            for (int j = 0; j < 6; ++j) {
                dfdv[6 * 3 + j] += h * dfdv[6 * 1 + j];
                dfdv[6 * 4 + j] += -h * dfdv[6 * 0 + j];
            }
        }
    }
    /* Quadratic damping per dof. */
    for (int i = 0; i < 6; ++i) {
        if (s->quad[i] != 0.0) {
            F[i] += -s->quad[i] * fabs(v[i]) * v[i];
            if (dfdv) {
                dfdv[7 * i] += 2.0 * s->quad[i] * fabs(v[i]);
            }
        }
    }
}

/* Solves the n x n system J x = r in place (Gaussian elimination with partial pivoting);
 * returns 0 when singular. */
static inline __attribute__((always_inline)) int solve_dense_n(int n, double* J, double* r) {
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int i = c + 1; i < n; ++i) {
            if (fabs(J[i * n + c]) > fabs(J[p * n + c])) {
                p = i;
            }
        }
        if (J[p * n + c] == 0.0) {
            return 0;
        }
        if (p != c) {
            for (int j = 0; j < n; ++j) {
                double tmp = J[c * n + j];
                J[c * n + j] = J[p * n + j];
                J[p * n + j] = tmp;
            }
            double tmp = r[c];
            r[c] = r[p];
            r[p] = tmp;
        }
        for (int i = c + 1; i < n; ++i) {
            double f = J[i * n + c] / J[c * n + c];
            for (int j = c; j < n; ++j) {
                J[i * n + j] -= f * J[c * n + j];
            }
            r[i] -= f * r[c];
        }
    }
    for (int c = n - 1; c >= 0; --c) {
        double sum = r[c];
        for (int j = c + 1; j < n; ++j) {
            sum -= J[c * n + j] * r[j];
        }
        r[c] = sum / J[c * n + c];
    }
    return 1;
}

/* The common case, six free dofs, with n known to the compiler (its loops unrolled: the same
 * operations in the same order). */
static int solve_dense(int n, double* J, double* r) {
    return n == 6 ? solve_dense_n(6, J, r) : solve_dense_n(n, J, r);
}

/* J[heave..pitch][heave..pitch] += scale inertia - dx (tangent + correction's tangent): the
 * deck's part of -dF/da_{n+1}. */
static void deck_jacobian(const fbDeckLoads* deck, double scale, double dx, double J[36]) {
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            J[6 * (2 + i) + 2 + j] +=
                scale * deck->inertia[i][j] - dx * (deck->tangent[i][j] + deck->corr_tangent[i][j]);
        }
    }
}

/* The water-on-deck loads and correction as 6-vectors, with their matrices. */
static void deck_loads6(const fbSim* s, const double* zeta, const double x[6], const double a[6],
                        fbDeckLoads* L) {
    fbDeckInput in = {zeta, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
    fb_deck_loads(s->deck, &in, L, NULL, NULL);
}

/* ---- The deck model in the steps (forcing.h): one code for the pontoon and the bridge ---- */

fbStatus fb_sim_deck_state_create(const fbSim* s, fbSimDeckState** out) {
    *out = NULL;
    fbSimDeckState* d = calloc(1, sizeof *d);
    if (!d) {
        return FB_ERR_NOMEM;
    }
    if (s->swe) {
        d->now = fb_swe_state_create(s->swe);
        d->trial = fb_swe_state_create(s->swe);
        if (!d->now || !d->trial) {
            fb_sim_deck_state_destroy(d);
            return FB_ERR_NOMEM;
        }
    }
    *out = d;
    return FB_OK;
}

void fb_sim_deck_state_destroy(fbSimDeckState* d) {
    if (!d) {
        return;
    }
    fb_swe_state_destroy(d->now);
    fb_swe_state_destroy(d->trial);
    free(d);
}

void fb_sim_deck_step_begin(fbSimDeckState* d) {
    d->have_trial = 0;
}

/* The shallow-water deck in a step: the flow is advanced over the step to the trial end state
 * (x_{n+1}, a_{n+1}, zeta_{n+1}) once, with the first iteration's motion; later iterations
 * correct its loads linearly (the water's inertia and the tangent), which is what resolves the
 * acceleration term in the step. Its loads are taken at the alpha point between t_n (L0) and
 * t_{n+1}; `deck` gets the end loads' matrices. */
static void flow_step_loads(const fbSim* s, fbSimDeckState* d, const double* zeta_end,
                            const double x_n[6], const double a_n[6], const fbDeckLoads* L0,
                            const double x[6], const double a[6], fbDeckLoads* deck) {
    const int nc = fb_deck_cells(s->deck)->count;
    double x1[6], a1[6];
    for (int i = 0; i < 6; ++i) {
        x1[i] = s->ga.af < 1.0 ? (x[i] - s->ga.af * x_n[i]) / (1.0 - s->ga.af) : x[i];
        a1[i] = s->ga.am < 1.0 ? (a[i] - s->ga.am * a_n[i]) / (1.0 - s->ga.am) : a[i];
    }
    fbDeckLoads* L1 = &d->trial_loads;
    if (!d->have_trial) {
        fbDeckInput in = {zeta_end + nc + 1, {x1[2], x1[3], x1[4]}, {a1[2], a1[3], a1[4]}};
        fbSweInput extra = {a1[0], a1[1]};
        if (fb_swe_advance_ex(s->swe, d->now, s->def.dt, &in, &extra, &d->pred, d->trial) !=
            FB_OK) {
            d->failed = 1;
        }
        memcpy(d->x1, x1, sizeof x1);
        memcpy(d->a1, a1, sizeof a1);
        d->have_trial = 1;
    }
    *L1 = d->pred;
    double dxv[3], dav[3];
    for (int k = 0; k < 3; ++k) {
        dxv[k] = x1[2 + k] - d->x1[2 + k];
        dav[k] = a1[2 + k] - d->a1[2 + k];
    }
    double corr[3];
    for (int i = 0; i < 3; ++i) {
        corr[i] = 0.0;
        for (int k = 0; k < 3; ++k) {
            corr[i] += -d->pred.inertia[i][k] * dav[k] + d->pred.tangent[i][k] * dxv[k];
        }
    }
    L1->Fz += corr[0];
    L1->Mx += corr[1];
    L1->My += corr[2];
    const double w1 = 1.0 - s->ga.af, w0 = s->ga.af;
    deck->Fz = w1 * L1->Fz + w0 * L0->Fz;
    deck->Mx = w1 * L1->Mx + w0 * L0->Mx;
    deck->My = w1 * L1->My + w0 * L0->My;
    deck->dFz = w1 * L1->dFz + w0 * L0->dFz;
    deck->dMx = w1 * L1->dMx + w0 * L0->dMx;
    deck->dMy = w1 * L1->dMy + w0 * L0->dMy;
    memcpy(deck->inertia, L1->inertia, sizeof deck->inertia);
    memcpy(deck->tangent, L1->tangent, sizeof deck->tangent);
    memcpy(deck->corr_tangent, L1->corr_tangent, sizeof deck->corr_tangent);
}

double fb_sim_deck_step_loads(const fbSim* s, fbSimDeckState* d, const double* zeta_alpha,
                              const double* zeta_end, const double x_n[6], const double a_n[6],
                              const fbDeckLoads* end_n, const double x[6], const double a[6],
                              double dm, fbDeckLoads* out) {
    if (s->swe) {
        flow_step_loads(s, d, zeta_end, x_n, a_n, end_n, x, a, out);
        return 1.0 - s->ga.af;
    }
    fbDeckInput in = {zeta_alpha, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
    fb_deck_loads(s->deck, &in, out, NULL, NULL);
    return dm;
}

fbStatus fb_sim_deck_step_end(const fbSim* s, fbSimDeckState* d, const double* zeta_end,
                              const double x[6], const double a[6], double t, fbDeckLoads* out,
                              char* msg, size_t msg_size) {
    if (!s->swe || s->def.deck == FB_DECK_OFF) {
        fbDeckInput in = {zeta_end, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
        fb_deck_loads(s->deck, &in, out, NULL, NULL);
        return FB_OK;
    }
    if (s->def.deck == FB_DECK_LAGGED) {
        /* The flow advanced with the accepted motion, for the next step. */
        const int nc = fb_deck_cells(s->deck)->count;
        fbDeckInput in = {zeta_end + nc + 1, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
        fbSweInput extra = {a[0], a[1]};
        d->failed = fb_swe_advance_ex(s->swe, d->now, s->def.dt, &in, &extra, &d->trial_loads,
                                      d->trial) != FB_OK;
    }
    if (d->failed) {
        if (msg && msg_size) {
            snprintf(msg, msg_size,
                     "t = %.6g s: the shallow-water deck model failed (too many sub-steps or "
                     "a non-finite value); try a larger model.swe.dx or a smaller dt",
                     t);
        }
        return FB_ERR_NUMERIC;
    }
    fbSweState* tmp = d->now;
    d->now = d->trial;
    d->trial = tmp;
    *out = d->trial_loads;
    return FB_OK;
}

void fb_sim_deck_loads_now(const fbSim* s, const fbSimDeckState* d, const double* zeta,
                           const double x[6], const double a[6], fbDeckLoads* out) {
    const int nc = fb_deck_cells(s->deck)->count;
    fbDeckInput in = {zeta, {x[2], x[3], x[4]}, {a[2], a[3], a[4]}};
    fb_deck_loads(s->deck, &in, out, NULL, NULL);
    if (s->swe && s->def.deck != FB_DECK_OFF) {
        /* The flow model's loads of the water on deck now. */
        in.zeta = zeta + nc + 1;
        fb_swe_loads(s->swe, d->now, &in, out);
    }
}

int fb_sim_deck_state_flow(const fbSim* s, const fbSimDeckState* d, double* water, double* inflow,
                           double* outflow) {
    if (!s->swe || !d || !d->now) {
        return 0;
    }
    fb_swe_state_mass(s->swe, d->now, water, inflow, outflow);
    return 1;
}

int fb_sim_deck_state_depth(const fbSim* s, const fbSimDeckState* d, double* h) {
    if (!s->swe || !d || !d->now) {
        return 0;
    }
    fb_swe_state_get(s->swe, d->now, h, NULL, NULL);
    return 1;
}

/* All loads on the right-hand side except the linear terms, at state (x, v, a) with elevations
 * `zeta` and channels `ch`. Writes the total into F and the parts into the state. With `J`
 * non-NULL adds to it the derivatives of -F: dv_da, dx_da scale v and x by the integrator. */
static void rhs_loads(const fbSim* s, SimState* st, const double* zeta, const double* ch,
                      const double x[6], const double v[6], const double a[6], double F[6],
                      fbDeckLoads* deck, double* J, double da_mass, double da_damp,
                      double da_stiff) {
    /* The body's loads (in a step, J non-NULL, with its deck model's at the alpha point). */
    fbBodyLoads B;
    const fbBodyStep step = {st->ds, st->zeta_now, st->in.x, st->in.a, &st->deck, da_mass};
    const double scale = fb_sim_body_loads(s, zeta, ch, x, v, a, J ? &step : NULL, &st->lagged, &B);
    memcpy(F, B.F, sizeof B.F);
    memcpy(st->exc, B.exc, sizeof B.exc);

    /* Radiation memory at the alpha point: (1 - af) F(t_{n+1}) + af F(t_n), where F(t_{n+1}) =
     * -(earlier velocities' part + K(0) dt/2 v_{n+1}); v_{n+1} from the alpha-point velocity. */
    if (s->memory && st->history) {
        double af = s->ga.af;
        double v1[6];
        for (int i = 0; i < 6; ++i) {
            v1[i] = af < 1.0 ? (v[i] - af * st->in.v[i]) / (1.0 - af) : v[i];
        }
        for (int i = 0; i < 6; ++i) {
            double inst = 0.0;
            for (int j = 0; j < 6; ++j) {
                inst += s->K0[6 * i + j] * v1[j];
            }
            F[i] += (1.0 - af) * -(st->mem_hist[i] + inst) + af * st->mem_prev[i];
        }
        if (J) {
            /* d v_{n+1} / d a_{n+1} = gamma dt = da_damp / (1 - af). */
            for (int i = 0; i < 36; ++i) {
                J[i] += da_damp * s->K0[i];
            }
        }
    }
    memcpy(st->visc, B.visc, sizeof B.visc);

    /* Water on deck and the restoring correction; -dF/da_{n+1} of the deck: its inertia with
     * the deck model's scale, its stiffness through x_{n+1}. A flowing deck's water mass and
     * tangent enter the iteration matrix before the drag's, a cell deck's after (the order of
     * the sums). */
    *deck = B.deck;
    const int implicit = s->def.deck == FB_DECK_IMPLICIT && J;
    const int flow = implicit && s->swe;
    if (flow) {
        deck_jacobian(deck, scale, da_stiff, J);
    }
    if (s->def.deck != FB_DECK_OFF) {
        fb_body_loads_add_deck(F, deck);
    }
    if (J) {
        for (int i = 0; i < 36; ++i) {
            J[i] += da_damp * B.dvisc[i];
        }
        if (implicit && !flow) {
            deck_jacobian(deck, scale, da_stiff, J);
        }
    }
}

/* ---- The state -------------------------------------------------------------------------- */

fbStatus fb_sim_state_create(const fbSim* sim, fbSimState** out) {
    *out = NULL;
    SimState* st = calloc(1, sizeof *st);
    if (!st) {
        return FB_ERR_NOMEM;
    }
    fb_integrator_bind(&st->in, 6, &sim->ga, sim->def.max_iterations, sim->def.tolerance * sim->g,
                       st->vectors);
    int n = fb_deck_cells(sim->deck)->count + 1 + sim->probes;
    int nch = fb_forcing_channel_count(sim->forcing);
    st->zeta_now = calloc((size_t)n, sizeof *st->zeta_now);
    st->zeta_prev = calloc((size_t)n, sizeof *st->zeta_prev);
    st->zeta_alpha = calloc((size_t)n, sizeof *st->zeta_alpha);
    st->channels_now = calloc((size_t)nch, sizeof *st->channels_now);
    st->channels_prev = calloc((size_t)nch, sizeof *st->channels_prev);
    fbStatus status = fb_forcing_cursor_create(sim->forcing, &st->cursor);
    if (status == FB_OK) {
        status = fb_sim_deck_state_create(sim, &st->ds);
    }
    if (sim->memory) {
        /* dof-major ring: history[j * count + row] */
        st->history =
            calloc((size_t)sim->memory->count * 6 + (size_t)sim->ss_states, sizeof *st->history);
        if (!st->history) {
            status = FB_ERR_NOMEM;
        }
    }
    if (!st->zeta_now || !st->zeta_prev || !st->zeta_alpha || !st->channels_now ||
        !st->channels_prev || status != FB_OK) {
        fb_sim_state_destroy(st);
        return FB_ERR_NOMEM;
    }

    /* Initial state at t = -ramp: held dofs stay at their initial value. */
    st->t = -sim->first_output * sim->def.dt;
    for (int i = 0; i < 6; ++i) {
        st->in.x[i] = sim->def.eta0[i];
        st->in.v[i] = sim->def.dofs[i] ? sim->def.eta_dot0[i] : 0.0;
    }
    fb_forcing_at(sim->forcing, st->cursor, 0, st->channels_now, st->zeta_now);
    if (st->history) {
        for (int j = 0; j < 6; ++j) {
            st->history[(size_t)j * (size_t)sim->memory->count] = st->in.v[j];
        }
        st->newest = 0;
        st->filled = 1;
    }

    /* Initial acceleration: M a = F(x, v, a) - B v - C x, iterated for the deck's inertia. */
    for (int it = 0; it < sim->def.max_iterations; ++it) {
        double F[6], r[6], J[36];
        fbDeckLoads L;
        rhs_loads(sim, st, st->zeta_now, st->channels_now, st->in.x, st->in.v, st->in.a, F, &L,
                  NULL, 0, 0, 0);
        int n_free = sim->free_count;
        double Jr[36], rr[6];
        memcpy(J, sim->M, sizeof J);
        if (sim->def.deck == FB_DECK_IMPLICIT) {
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    J[6 * (2 + i) + 2 + j] += L.inertia[i][j];
                }
            }
        }
        for (int i = 0; i < 6; ++i) {
            double sum = F[i];
            for (int j = 0; j < 6; ++j) {
                sum -= sim->B[6 * i + j] * st->in.v[j] + sim->C[6 * i + j] * st->in.x[j] +
                       sim->M[6 * i + j] * st->in.a[j];
            }
            r[i] = sum; /* residual of M a = F: correction solves (M + I) da = r */
        }
        for (int p = 0; p < n_free; ++p) {
            rr[p] = r[sim->free_dof[p]];
            for (int q = 0; q < n_free; ++q) {
                Jr[p * n_free + q] = J[6 * sim->free_dof[p] + sim->free_dof[q]];
            }
        }
        if (n_free == 0 || !solve_dense(n_free, Jr, rr)) {
            break;
        }
        double change = 0.0;
        for (int p = 0; p < n_free; ++p) {
            st->in.a[sim->free_dof[p]] += rr[p];
            change = fmax(change, fabs(rr[p]));
        }
        st->deck = L;
        if (change <= sim->def.tolerance * sim->g) {
            break;
        }
    }
    /* The deck's loads at the start (a flowing deck is dry: the correction only). */
    fb_sim_deck_loads_now(sim, st->ds, st->zeta_now, st->in.x, st->in.a, &st->deck);
    st->lagged = st->deck;
    *out = st;
    return FB_OK;
}

void fb_sim_state_destroy(fbSimState* state) {
    SimState* st = state;
    if (!st) {
        return;
    }
    fb_forcing_cursor_destroy(st->cursor);
    fb_sim_deck_state_destroy(st->ds);
    free(st->history);
    free(st->zeta_now);
    free(st->zeta_prev);
    free(st->zeta_alpha);
    free(st->channels_now);
    free(st->channels_prev);
    free(st);
}

const double* fb_sim_cell_zeta(const fbSimState* state) {
    return (state)->zeta_now;
}

long fb_sim_unconverged_steps(const fbSimState* state) {
    return state->in.unconverged;
}

long fb_sim_cut_cell_steps(const fbSimState* state) {
    return (state)->cut_steps;
}

/* A step's context for the integrator's functions (integrator.h). */
typedef struct SimStep {
    const fbSim* s;
    SimState* st;
    const double* ch_alpha; /* the channels at the alpha point */
} SimStep;

/* -R = F(x_f, v_f, a_m) - (M a_m + B v_f + C x_f) and its Jacobian J (st->J), the full tangent
 * of every load; held when no dof is free. */
static int sim_residual(void* ctx, fbIntegrator* in, int it) {
    (void)it;
    const SimStep* c = ctx;
    const fbSim* s = c->s;
    SimState* st = c->st;
    double dm, dv, dx;
    fb_galpha_slopes(&s->ga, &dm, &dv, &dx);
    double F[6], *J = st->J;
    fbDeckLoads L;
    for (int i = 0; i < 36; ++i) {
        J[i] = dm * s->M[i] + dv * s->B[i] + dx * s->C[i];
    }
    const double *xf = in->xf, *vf = in->vf, *amid = in->amid;
    rhs_loads(s, st, st->zeta_alpha, c->ch_alpha, xf, vf, amid, F, &L, J, dm, dv, dx);
    for (int i = 0; i < 6; ++i) {
        double sum = -F[i];
        for (int j = 0; j < 6; ++j) {
            sum += s->M[6 * i + j] * amid[j] + s->B[6 * i + j] * vf[j] + s->C[6 * i + j] * xf[j];
        }
        in->r[i] = -sum;
    }
    return s->free_count == 0 ? FB_RESIDUAL_HELD : FB_RESIDUAL_SOLVE;
}

/* r = J^-1 r over the free dofs (Gaussian elimination), zero at the held ones. */
static fbStatus sim_solve(void* ctx, fbIntegrator* in, int it, char* msg, size_t msg_size) {
    (void)it;
    const SimStep* c = ctx;
    const fbSim* s = c->s;
    const int n = s->free_count;
    double Jr[36], rr[6];
    for (int p = 0; p < n; ++p) {
        rr[p] = in->r[s->free_dof[p]];
        for (int q = 0; q < n; ++q) {
            Jr[p * n + q] = c->st->J[6 * s->free_dof[p] + s->free_dof[q]];
        }
    }
    if (!solve_dense(n, Jr, rr)) {
        return fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                       "t = %.6g s: the iteration matrix is singular", c->st->t + s->def.dt);
    }
    memset(in->r, 0, 6 * sizeof in->r[0]);
    for (int p = 0; p < n; ++p) {
        in->r[s->free_dof[p]] = rr[p];
    }
    return FB_OK;
}

/* The accepted step's velocity into the radiation memory's ring, and the memory force at the
 * new time (the next step's force at t_n). */
static void sim_accepted(void* ctx, const fbIntegrator* in) {
    const SimStep* c = ctx;
    const fbSim* s = c->s;
    SimState* st = c->st;
    if (!st->history) {
        return;
    }
    const double* v1 = in->v1;
    for (int j = 0; j < 6; ++j) {
        st->history[(size_t)j * (size_t)s->memory->count + (size_t)st->newest] = v1[j];
    }
    memory_advance(s, st->history, st->newest);
    for (int i = 0; i < 6; ++i) {
        double inst = 0.0;
        for (int j = 0; j < 6; ++j) {
            inst += s->K0[6 * i + j] * v1[j];
        }
        st->mem_prev[i] = -(st->mem_hist[i] + inst);
    }
}

static const fbIntegratorOps sim_ops = {sim_residual, sim_solve, sim_accepted};

fbStatus fb_sim_step(const fbSim* s, fbSimState* state, char* msg, size_t msg_size) {
    SimState* st = state;
    const double dt = s->def.dt, af = s->ga.af;
    const int ncell = fb_deck_cells(s->deck)->count;
    const int nch = fb_forcing_channel_count(s->forcing);

    /* The waves at the new time, and at the alpha point (linear in time between the two). */
    double* swap = st->zeta_prev;
    st->zeta_prev = st->zeta_now;
    st->zeta_now = swap;
    swap = st->channels_prev;
    st->channels_prev = st->channels_now;
    st->channels_now = swap;
    fb_forcing_at(s->forcing, st->cursor, st->in.step + 1, st->channels_now, st->zeta_now);
    double ch_alpha[FB_FORCING_MAX_CHANNELS];
    fb_galpha_at_alpha(af, nch, st->channels_now, st->channels_prev, ch_alpha);
    fb_galpha_at_alpha(af, ncell + 1, st->zeta_now, st->zeta_prev, st->zeta_alpha);

    fb_sim_deck_step_begin(st->ds);

    /* Radiation memory: the part of the force at t_{n+1} from the velocities before it. */
    if (st->history) {
        int count = s->memory->count;
        st->newest = (st->newest + 1) % count;
        st->filled = st->filled < count ? st->filled + 1 : count;
        memory_history(s, st->history, st->newest, st->filled, st->mem_hist);
    }

    /* The lagged deck load uses the last step's state (what an explicit applied load does). */
    if (s->def.deck == FB_DECK_LAGGED) {
        st->lagged = st->deck;
    }

    /* The step: Newton iterations on the new acceleration (integrator.h). */
    SimStep c = {s, st, ch_alpha};
    fbStatus status = fb_integrator_step(&st->in, &sim_ops, &c, msg, msg_size);
    if (status != FB_OK) {
        return status;
    }
    st->t = (st->in.step - s->first_output) * dt;

    /* The deck at the end of the step: what is written out (and lagged into the next step). */
    fbStatus ds = fb_sim_deck_step_end(s, st->ds, st->zeta_now, st->in.x, st->in.a, st->t,
                                       &st->deck, msg, msg_size);
    if (ds != FB_OK) {
        return ds;
    }
    st->cut_steps += st->deck.cut_cells;

    /* Non-finite or runaway states end the run with the time named. */
    for (int i = 0; i < 6; ++i) {
        double lim = i < 3 ? 1e3 : 10.0;
        if (!isfinite(st->in.x[i]) || !isfinite(st->in.v[i]) || fabs(st->in.x[i]) > lim) {
            if (msg && msg_size) {
                snprintf(msg, msg_size,
                         "t = %.6g s: the motion of dof %d became %s (%g); the run is unstable "
                         "(reduce simulation.dt or check the case)",
                         st->t, i + 1, isfinite(st->in.x[i]) ? "too large" : "non-finite",
                         st->in.x[i]);
            }
            return FB_ERR_NUMERIC;
        }
    }
    return FB_OK;
}

void fb_sim_sample(const fbSim* s, const fbSimState* state, fbSimSample* out) {
    const SimState* st = state;
    const int ncell = fb_deck_cells(s->deck)->count;
    out->t = st->t;
    out->zeta = st->zeta_now[ncell];
    memcpy(out->eta, st->in.x, sizeof out->eta);
    memcpy(out->eta_dot, st->in.v, sizeof out->eta_dot);
    memcpy(out->eta_acc, st->in.a, sizeof out->eta_acc);
    out->deck = st->deck; /* computed on the motion; not applied when the deck is off */
    memcpy(out->exc, st->exc, sizeof out->exc);
    memcpy(out->visc, st->visc, sizeof out->visc);
    out->iterations = st->in.iterations;
}

/* ---- One body's loads for the bridge solver (forcing.h) -------------------------------- */

const fbForcing* fb_sim_forcing(const fbSim* sim) {
    return sim->forcing;
}

int fb_sim_probe_count(const fbSim* sim) {
    return sim->probes;
}

double fb_sim_body_loads(const fbSim* s, const double* zeta, const double* ch, const double x[6],
                         const double v[6], const double a[6], const fbBodyStep* step,
                         const fbDeckLoads* lagged, fbBodyLoads* out) {
    double u[2];
    fb_forcing_loads(s->forcing, ch, out->exc, u);
    viscous_loads(s, v, u, out->visc, out->dvisc);
    for (int i = 0; i < 6; ++i) {
        out->F[i] = out->exc[i] + out->visc[i] + s->F_static[i];
    }

    /* The water on deck and the restoring correction with their matrices, by coupling. */
    memset(&out->deck, 0, sizeof out->deck);
    double scale = 1.0;
    if (s->def.deck == FB_DECK_IMPLICIT && step) {
        scale = fb_sim_deck_step_loads(s, step->ds, zeta, step->zeta_end, step->x_n, step->a_n,
                                       step->deck_n, x, a, step->dm, &out->deck);
    } else if (s->def.deck == FB_DECK_IMPLICIT) {
        deck_loads6(s, zeta, x, a, &out->deck);
    } else if (s->def.deck == FB_DECK_LAGGED) {
        out->deck = *lagged;
    }
    return scale;
}

int fb_sim_memory_rows(const fbSim* sim) {
    return sim->memory ? sim->memory->count : 0;
}

size_t fb_sim_memory_size(const fbSim* sim) {
    return sim->memory ? 6 * (size_t)sim->memory->count + (size_t)sim->ss_states : 0;
}

void fb_sim_memory_advance(const fbSim* sim, double* ring, int newest) {
    if (sim->memory) {
        memory_advance(sim, ring, newest);
    }
}

const fbRadiationFit* fb_sim_radiation_fit(const fbSim* sim) {
    return sim->fit;
}

void fb_sim_memory_history(const fbSim* sim, const double* ring, int newest, int filled,
                           double out[6]) {
    if (!sim->memory) {
        memset(out, 0, 6 * sizeof out[0]);
        return;
    }
    memory_history(sim, ring, newest, filled, out);
}

void fb_sim_memory_k0(const fbSim* sim, double K0[36]) {
    memcpy(K0, sim->K0, sizeof sim->K0);
}

/* ---- The linear model, for the frequency domain (spectral.c) ----------------------------- */

void fb_sim_linear(const fbSim* s, fbSimLinear* out) {
    memset(out, 0, sizeof *out);
    memcpy(out->M, s->M, sizeof out->M);
    memcpy(out->B, s->B, sizeof out->B);
    memcpy(out->C, s->C, sizeof out->C);
    memcpy(out->F_static, s->F_static, sizeof out->F_static);
    memcpy(out->quad, s->quad, sizeof out->quad);
    memcpy(out->dofs, s->def.dofs, sizeof out->dofs);
    out->lever = 0.5 * s->draft;
    out->current[0] = s->current[0];
    out->current[1] = s->current[1];
    if (s->body.viscous == FB_VISCOUS_DRAG || s->body.viscous == FB_VISCOUS_CFD) {
        for (int k = 0; k < 2; ++k) {
            int off = !s->def.dofs[k] || (k == 1 && s->body.viscous == FB_VISCOUS_CFD);
            out->drag[k] = off ? 0.0 : 0.5 * s->rho * s->body.drag_cd[k] * s->drag_area[k];
        }
    }
    if (s->memory) {
        out->radiation = &s->body.wamit->radiation;
        memcpy(out->A_inf, s->memory->A_inf, sizeof out->A_inf);
        for (int i = 0; i < 36; ++i) {
            out->K0[i] = s->K0[i];
        }
    }
}
