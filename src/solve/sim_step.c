/* The single pontoon's loads and step (docs/theory.md, "Time-domain solver", "Time
 * integration"): the viscous loads, the body's loads (fb_sim_body_loads, also every bridge
 * pontoon's), the right-hand side with the radiation memory and the deck by coupling and its
 * Jacobian, the state, and the step through the integrator (integrator.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/sim.h>
#include <freeboard/swe.h>

#include "forcing.h"
#include "integrator.h"
#include "internal.h"
#include "sim_private.h"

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
    fb_sim_memory_step(s, st->history, st->newest);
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
        fb_sim_memory_sum(s, st->history, st->newest, st->filled, st->mem_hist);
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
