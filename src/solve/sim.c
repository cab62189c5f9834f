/* The single-pontoon model (docs/theory.md, "Time-domain solver"): its definitions' defaults,
 * building it (mass, added mass, damping, stiffness, the CFD report's rule, the radiation
 * memory, the deck model, the wave channels) and its queries. The loads and the step are
 * sim_step.c, the deck model in the steps sim_deck.c, the radiation memory's sums
 * sim_memory.c. */
#include <freeboard/sim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/swe.h>

#include "forcing.h"
#include "integrator.h"
#include "internal.h"
#include "range.h"
#include "sim_private.h"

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

    /* The run's parameters, by field and value (range.h, the case schema's ranges too). */
    const struct {
        const char* field;
        double value;
        fbRange range;
        const char* unit;
    } fields[] = {{"duration", def->duration, FB_RANGE_SIM_DURATION, "s"},
                  {"dt", def->dt, FB_RANGE_SIM_DT, "s"},
                  {"ramp", def->ramp, FB_RANGE_SIM_RAMP, "s"},
                  {"rho_inf", def->rho_inf, FB_RANGE_SIM_RHO_INF, NULL},
                  {"tolerance", def->tolerance, FB_RANGE_SIM_TOLERANCE, NULL},
                  {"max_iterations", def->max_iterations, FB_RANGE_SIM_MAX_ITERATIONS, NULL},
                  {"current_speed", def->current_speed, FB_RANGE_SIM_CURRENT_SPEED, "m/s"}};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; ++i) {
        if (fb_range_check(fields[i].field, fields[i].value, fields[i].range, fields[i].unit, msg,
                           msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
    }
    if (!(def->dt <= def->duration)) {
        snprintf(text, sizeof text, "dt = %g: must be at most the duration (%g s)", def->dt,
                 def->duration);
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "%s", text);
    }
    double ratio = def->output_interval / def->dt;
    if (!(isfinite(ratio) && ratio >= 1.0 - 1e-9 && fabs(ratio - floor(ratio + 0.5)) < 1e-6)) {
        snprintf(text, sizeof text, "must be a whole multiple of dt (%g s), got %g s", def->dt,
                 def->output_interval);
        return sim_invalid(msg, msg_size, "simulation.output_interval", text);
    }
    /* The step count before it becomes a long (timeseries.csv: about 250 bytes a row). */
    fbStatus st =
        fb_count_check((def->ramp + def->duration) / def->dt, FB_COUNT_MAX_STEPS, 250.0 / ratio,
                       "simulation: the number of steps (ramp + duration) / dt",
                       "of timeseries.csv", msg, msg_size);
    if (st != FB_OK) {
        return st;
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
