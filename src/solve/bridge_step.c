/* The coupled bridge's state and step (docs/theory.md, "The coupled bridge", "The bridge's step,
 * fast"): every body's loads, the wet decks' blocks as a low-rank (Woodbury) update of J0's
 * factor or the band refactored, modified Newton through the integrator (integrator.h), the
 * radiation memory's rings, the decks' water, samples and energy. */
#include <freeboard/bridge_sim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_private.h"
#include "bridge_sim_private.h"
#include "forcing.h"
#include "integrator.h"
#include "internal.h"

/* x^T A x for a band that is not factored. */
static double band_quad(const fbBeamBand* A, const double* x) {
    double s = 0.0;
    const int ld = A->kd + 1;
    for (int j = 0; j < A->n; ++j) {
        const double* col = A->ab + (size_t)ld * (size_t)j;
        s += col[0] * x[j] * x[j];
        int last = j + A->kd < A->n - 1 ? j + A->kd : A->n - 1;
        for (int i = j + 1; i <= last; ++i) {
            s += 2.0 * col[i - j] * x[i] * x[j];
        }
    }
    return s;
}

void fb_bridge_sim_state_destroy(fbBridgeSimState* s) {
    if (!s) {
        return;
    }
    double* vecs[] = {s->vectors,    s->F,          s->tmp,      s->lin,
                      s->jw_blocks,  s->cur_blocks, s->zeta_now, s->zeta_prev,
                      s->zeta_alpha, s->ch_now,     s->ch_prev,  s->ch_alpha};
    for (size_t i = 0; i < sizeof vecs / sizeof vecs[0]; ++i) {
        free(vecs[i]);
    }
    if (s->cursor) {
        /* The cursors were made in order; the first NULL ends them. */
        for (int p = 0; s->cursor[p]; ++p) {
            fb_forcing_cursor_destroy(s->cursor[p]);
        }
    }
    free(s->cursor);
    free(s->loads);
    free(s->deck);
    for (int p = 0; s->ds && s->ds[p]; ++p) {
        fb_sim_deck_state_destroy(s->ds[p]);
    }
    free(s->ds);
    free(s->body_xa);
    free(s->ring);
    free(s->newest);
    free(s->filled);
    free(s->hist);
    free(s->hist_prev);
    free(s->mem_alpha);
    fb_beam_band_destroy(s->Jw);
    fb_beam_band_ldl_destroy(s->Jwl);
    free(s->wet);
    free(s->cap_R);
    free(s->cap_T);
    free(s->cap_w);
    free(s);
}

/* Every body's loads at global state (x, v, a) with the elevations `zeta` and channels `ch`,
 * summed into the reduced load vector F; each body's loads kept in s->loads, and with `blocks`
 * non-NULL the symmetric deck block of the iteration matrix (body frame, heave..pitch, dm and
 * dx the integrator's scales). `in_step`: (x, v, a) is a step's trial state at the alpha point,
 * whose deck loads each body's deck model gives (fb_sim_deck_step_loads); else a state as it
 * is (the cell model's loads, as the single pontoon's initial acceleration takes them). */
static void body_loads(const fbBridgeSim* m, fbBridgeSimState* s, const double* zeta,
                       const double* ch, const double* x, const double* v, const double* a,
                       double* F, double* blocks, double dm, double dx, int in_step) {
    memset(F, 0, (size_t)m->n * sizeof F[0]);
    for (int p = 0; p < m->np; ++p) {
        const double* R = m->R + 9 * p;
        double xb[6], vb[6], ab[6];
        pontoon_motion(m, p, x, xb);
        pontoon_motion(m, p, v, vb);
        pontoon_motion(m, p, a, ab);
        fbBodyLoads* L = s->loads + p;
        /* In a step the body's deck model at the alpha point, from the step's start. */
        const double* xa = s->body_xa + 12 * p;
        const fbBodyStep step = {s->ds[p], s->zeta_now + m->zoff[p], xa, xa + 6, s->deck + p, dm};
        const double mass_scale = fb_sim_body_loads(m->body[p], zeta + m->zoff[p], ch + NCH * p, xb,
                                                    vb, ab, in_step ? &step : NULL, s->deck + p, L);
        if (m->run.deck != FB_DECK_OFF) {
            fb_body_loads_add_deck(L->F, &L->deck);
        }
        /* The radiation memory: the history force at the alpha point, and the part of K0 v_f
         * the symmetric damping band leaves out. */
        double fb[6], fg[6];
        memcpy(fb, L->F, sizeof fb);
        if (m->mem_rows[p] > 0) {
            const double* Ks = m->K0_skew + 36 * p;
            for (int i = 0; i < 6; ++i) {
                double sum = 0.0;
                for (int j = 0; j < 6; ++j) {
                    sum += Ks[6 * i + j] * vb[j];
                }
                fb[i] += s->mem_alpha[6 * p + i] - sum;
            }
        }
        to_global(R, fb, fg);
        pontoon_load(m, p, F, fg);
        if (blocks) {
            /* -dF/da and -dF/dx of the deck, symmetrised (the band is symmetric). */
            double* b = blocks + 9 * p;
            const fbDeckLoads* D = &L->deck;
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    double kij = D->tangent[i][j] + D->corr_tangent[i][j];
                    double kji = D->tangent[j][i] + D->corr_tangent[j][i];
                    b[3 * i + j] = mass_scale * 0.5 * (D->inertia[i][j] + D->inertia[j][i]) -
                                   dx * 0.5 * (kij + kji);
                }
            }
        }
    }
}

/* Each body's deck loads at the state's motion (what is written out): at the end of a step
 * (`step_end`: the decks' water moves on with it; FB_ERR_NUMERIC naming the pontoon when a
 * shallow-water deck fails), or of the state as it is. */
static fbStatus end_deck_loads(const fbBridgeSim* m, fbBridgeSimState* s, int step_end, char* msg,
                               size_t msg_size) {
    for (int p = 0; p < m->np; ++p) {
        double xb[6], ab[6];
        pontoon_motion(m, p, s->in.x, xb);
        pontoon_motion(m, p, s->in.a, ab);
        const double* zeta = s->zeta_now + m->zoff[p];
        if (!step_end) {
            fb_sim_deck_loads_now(m->body[p], s->ds[p], zeta, xb, ab, s->deck + p);
            continue;
        }
        char text[256];
        fbStatus st = fb_sim_deck_step_end(m->body[p], s->ds[p], zeta, xb, ab, s->t, s->deck + p,
                                           text, sizeof text);
        if (st != FB_OK) {
            return fb_fail(st, msg, msg_size, "pontoon %d (p%02d): %s", p + 1, p + 1, text);
        }
    }
    return FB_OK;
}

fbStatus fb_bridge_sim_state_create(const fbBridgeSim* m, fbBridgeSimState** out) {
    *out = NULL;
    fbBridgeSimState* s = calloc(1, sizeof *s);
    if (!s) {
        return FB_ERR_NOMEM;
    }
    const size_t n = (size_t)m->n, np = (size_t)m->np, nz = (size_t)m->zoff[m->np];
    double** vecs[] = {&s->F, &s->tmp, &s->lin};
    s->vectors = calloc(FB_INTEGRATOR_VECTORS * n, sizeof(double));
    int ok = s->vectors != NULL;
    for (size_t i = 0; i < sizeof vecs / sizeof vecs[0]; ++i) {
        *vecs[i] = calloc(n, sizeof(double));
        ok = ok && *vecs[i];
    }
    if (ok) {
        fb_integrator_bind(&s->in, m->n, &m->ga, m->run.max_iterations, m->run.tolerance * m->g,
                           s->vectors);
    }
    s->jw_blocks = calloc(np * 9, sizeof(double));
    s->cur_blocks = calloc(np * 9, sizeof(double));
    s->zeta_now = calloc(nz, sizeof(double));
    s->zeta_prev = calloc(nz, sizeof(double));
    s->zeta_alpha = calloc(nz, sizeof(double));
    s->ch_now = calloc(np * NCH, sizeof(double));
    s->ch_prev = calloc(np * NCH, sizeof(double));
    s->ch_alpha = calloc(np * NCH, sizeof(double));
    s->cursor = calloc(np + 1, sizeof *s->cursor);
    s->loads = calloc(np, sizeof *s->loads);
    s->deck = calloc(np, sizeof *s->deck);
    s->ds = calloc(np + 1, sizeof *s->ds);
    s->body_xa = calloc(np * 12, sizeof(double));
    s->ring = calloc(m->mem_off[m->np] > 0 ? m->mem_off[m->np] : 1, sizeof(double));
    s->newest = calloc(np, sizeof *s->newest);
    s->filled = calloc(np, sizeof *s->filled);
    s->hist = calloc(np * 6, sizeof(double));
    s->hist_prev = calloc(np * 6, sizeof(double));
    s->mem_alpha = calloc(np * 6, sizeof(double));
    s->wet = calloc(np, sizeof *s->wet);
    const size_t qc = 3 * (size_t)m->low_rank_max;
    s->cap_R = calloc(qc * qc, sizeof(double));
    s->cap_T = calloc(qc * qc, sizeof(double));
    s->cap_w = calloc(2 * qc, sizeof(double));
    ok = ok && s->wet && s->cap_R && s->cap_T && s->cap_w && s->ds && s->body_xa;
    ok = ok && s->ring && s->newest && s->filled && s->hist && s->hist_prev && s->mem_alpha;
    ok = ok && s->jw_blocks && s->cur_blocks && s->zeta_now && s->zeta_prev && s->zeta_alpha &&
         s->ch_now && s->ch_prev && s->ch_alpha && s->cursor && s->loads && s->deck &&
         fb_beam_band_create(m->bridge->beam, &s->Jw) == FB_OK &&
         fb_beam_band_ldl_create(m->J0f, &s->Jwl) == FB_OK;
    for (int p = 0; ok && p < m->np; ++p) {
        ok = fb_forcing_cursor_create(fb_sim_forcing(m->body[p]), s->cursor + p) == FB_OK &&
             fb_sim_deck_state_create(m->body[p], s->ds + p) == FB_OK;
    }
    if (!ok) {
        fb_bridge_sim_state_destroy(s);
        return FB_ERR_NOMEM;
    }

    /* At rest at t = -ramp with the waves of step 0. */
    s->t = -m->first_output * m->run.dt;
    for (int p = 0; p < m->np; ++p) {
        fb_forcing_at(fb_sim_forcing(m->body[p]), s->cursor[p], 0, s->ch_now + NCH * p,
                      s->zeta_now + m->zoff[p]);
    }
    fb_bridge_sim_state_set(m, s, NULL, NULL);
    *out = s;
    return FB_OK;
}

void fb_bridge_sim_state_set(const fbBridgeSim* m, fbBridgeSimState* s, const double* u,
                             const double* v) {
    const size_t bytes = (size_t)m->n * sizeof(double);
    if (u) {
        memcpy(s->in.x, u, bytes);
    } else {
        memset(s->in.x, 0, bytes);
    }
    if (v) {
        memcpy(s->in.v, v, bytes);
    } else {
        memset(s->in.v, 0, bytes);
    }
    memset(s->in.a, 0, bytes);

    /* The radiation memory starts afresh: earlier velocities count as zero (as at the start of
     * a run), the ring's first row holds each body's velocity now. */
    const fbBeam* beam = m->bridge->beam;
    memset(s->ring, 0, m->mem_off[m->np] * sizeof(double));
    memset(s->hist, 0, 6 * (size_t)m->np * sizeof(double));
    memset(s->hist_prev, 0, 6 * (size_t)m->np * sizeof(double));
    memset(s->mem_alpha, 0, 6 * (size_t)m->np * sizeof(double));
    for (int p = 0; p < m->np; ++p) {
        s->newest[p] = 0;
        s->filled[p] = 1;
        if (m->mem_rows[p] > 0) {
            double ug[6], vb[6];
            fb_beam_node_motion(beam, s->in.v, m->bridge->pontoons[p].body_node, ug);
            to_body(m->R + 9 * p, ug, vb);
            for (int j = 0; j < 6; ++j) {
                s->ring[m->mem_off[p] + (size_t)j * (size_t)m->mem_rows[p]] = vb[j];
            }
        }
    }

    /* M a = F(x, v, 0) - C v - K x; the deck's water inertia is left out. */
    if (m->Mf) {
        body_loads(m, s, s->zeta_now, s->ch_now, s->in.x, s->in.v, s->in.a, s->F, NULL, 0.0, 0.0,
                   0);
        fb_beam_band_multiply(m->C, s->in.v, s->tmp);
        for (int i = 0; i < m->n; ++i) {
            s->in.a[i] = s->F[i] - s->tmp[i];
        }
        fb_beam_band_multiply(m->K, s->in.x, s->tmp);
        for (int i = 0; i < m->n; ++i) {
            s->in.a[i] -= s->tmp[i];
        }
        fb_beam_band_solve(m->Mf, s->in.a, 1);
    }
    memcpy(s->in.a_prev, s->in.a, bytes);
    end_deck_loads(m, s, 0, NULL, 0);
}

/* Cholesky factor of a symmetric positive definite m x m matrix (row-major, leading dimension
 * ld; the lower triangle is read and overwritten). Returns 0, or 1 when it is not positive
 * definite. */
static int dense_cholesky(int m, double* A, int ld) {
    for (int j = 0; j < m; ++j) {
        double d = A[ld * j + j];
        for (int k = 0; k < j; ++k) {
            d -= A[ld * j + k] * A[ld * j + k];
        }
        if (!(d > 0.0)) {
            return 1;
        }
        d = sqrt(d);
        A[ld * j + j] = d;
        for (int i = j + 1; i < m; ++i) {
            double v = A[ld * i + j];
            for (int k = 0; k < j; ++k) {
                v -= A[ld * i + k] * A[ld * j + k];
            }
            A[ld * i + j] = v / d;
        }
    }
    return 0;
}

/* x = L^-1 x and x = L^-T x with a lower factor of dense_cholesky. */
static void dense_lower_solve(int m, const double* L, int ld, double* x) {
    for (int i = 0; i < m; ++i) {
        double v = x[i];
        for (int k = 0; k < i; ++k) {
            v -= L[ld * i + k] * x[k];
        }
        x[i] = v / L[ld * i + i];
    }
}

static void dense_upper_solve(int m, const double* L, int ld, double* x) {
    for (int i = m - 1; i >= 0; --i) {
        double v = x[i];
        for (int k = i + 1; k < m; ++k) {
            v -= L[ld * k + i] * x[k];
        }
        x[i] = v / L[ld * i + i];
    }
}

/* Prepares the low-rank form of J = J0 + U_W D_W U_W^T for the current blocks: the wet pontoons,
 * V_WW = Lv Lv^T and T = I + Lv^T D_W Lv = Lt Lt^T (J is positive definite exactly when T is).
 * Returns 0, or 1 when it does not apply (then the band is refactored). */
static int low_rank_prepare(const fbBridgeSim* m, fbBridgeSimState* s) {
    const int q = 3 * m->np, qc = 3 * m->low_rank_max;
    s->nw = 0;
    for (int p = 0; p < m->np; ++p) {
        const double* b = s->cur_blocks + 9 * p;
        int wet = 0;
        for (int i = 0; i < 9; ++i) {
            wet = wet || b[i] != 0.0;
        }
        if (wet) {
            if (m->u_dof[6 * p] == -2 || s->nw == m->low_rank_max) {
                return 1;
            }
            s->wet[s->nw++] = p;
        }
    }
    const int w = 3 * s->nw;
    double *Lv = s->cap_R, *T = s->cap_T;
    for (int a = 0; a < w; ++a) {
        for (int c = 0; c <= a; ++c) {
            Lv[qc * a + c] = m->V[(size_t)q * (size_t)(3 * s->wet[a / 3] + a % 3) +
                                  (size_t)(3 * s->wet[c / 3] + c % 3)];
        }
    }
    if (dense_cholesky(w, Lv, qc) != 0) {
        return 1;
    }
    /* T = I + Lv^T (D Lv), D block-diagonal (3 x 3 per wet pontoon). */
    for (int i = 0; i < w; ++i) {
        for (int j = 0; j <= i; ++j) {
            double sum = i == j ? 1.0 : 0.0;
            for (int r = i; r < w; ++r) {
                const double* b = s->cur_blocks + 9 * s->wet[r / 3];
                const int r0 = r - r % 3;
                double dl = 0.0; /* (D Lv)[r][j] */
                for (int t = r0; t < r0 + 3; ++t) {
                    dl += t >= j ? b[3 * (r % 3) + t - r0] * Lv[qc * t + j] : 0.0;
                }
                sum += Lv[qc * r + i] * dl;
            }
            T[qc * i + j] = sum;
        }
    }
    return dense_cholesky(w, T, qc);
}

/* r = J^-1 r with J = J0 + U_W D_W U_W^T: y = J0^-1 r, then
 * J^-1 r = y - Z_W Lv^-T (I - T^-1) Lv^-1 U_W^T y (Woodbury). */
static void low_rank_solve(const fbBridgeSim* m, fbBridgeSimState* s, double* r) {
    const int qc = 3 * m->low_rank_max, w = 3 * s->nw;
    const size_t n = (size_t)m->n;
    double *c = s->cap_w, *u = s->cap_w + qc;
    fb_beam_band_ldl_solve(m->J0l, r);
    for (int a = 0; a < w; ++a) {
        const int p = s->wet[a / 3], k = a % 3;
        const int* dof = m->u_dof + 6 * p;
        const double* val = m->u_val + 18 * p;
        double sum = 0.0;
        for (int j = 0; j < 6 && dof[j] >= 0; ++j) {
            sum += val[3 * j + k] * r[dof[j]];
        }
        c[a] = sum;
    }
    dense_lower_solve(w, s->cap_R, qc, c);
    memcpy(u, c, (size_t)w * sizeof *u);
    dense_lower_solve(w, s->cap_T, qc, u);
    dense_upper_solve(w, s->cap_T, qc, u);
    for (int a = 0; a < w; ++a) {
        c[a] -= u[a];
    }
    dense_upper_solve(w, s->cap_R, qc, c);
    for (int a = 0; a < w; ++a) {
        const double* z = m->Z + n * (size_t)(3 * s->wet[a / 3] + a % 3);
        const double sa = c[a];
        for (size_t i = 0; i < n; ++i) {
            r[i] -= sa * z[i];
        }
    }
}

/* The iteration matrix's kinds: J0's factor (no deck adds to it), J0's with the low-rank update
 * of the wet decks, the state's band refactored with them. */
enum { JW_LINEAR, JW_LOW_RANK, JW_BAND };

/* Chooses the iteration matrix: the model's when no deck adds to it, the state's when it holds
 * these blocks, else the low-rank update of J0 with the current blocks, or (when that does not
 * apply) the state's band refactored with them. */
static int iteration_matrix(const fbBridgeSim* m, fbBridgeSimState* s) {
    const size_t nb = 9 * (size_t)m->np;
    int any = 0;
    for (size_t i = 0; i < nb && !any; ++i) {
        any = s->cur_blocks[i] != 0.0;
    }
    if (!any) {
        return JW_LINEAR;
    }
    if (s->jw_valid && memcmp(s->jw_blocks, s->cur_blocks, nb * sizeof(double)) == 0) {
        return s->jw_low_rank ? JW_LOW_RANK : JW_BAND;
    }
    if (!s->low_rank_off && low_rank_prepare(m, s) == 0) {
        s->low_rank_updates++;
        memcpy(s->jw_blocks, s->cur_blocks, nb * sizeof(double));
        s->jw_valid = 1;
        s->jw_low_rank = 1;
        return JW_LOW_RANK;
    }

    /* J0 plus each wet deck's block rotated to the global frame at its body node. */
    fb_beam_band_combine(s->Jw, 1.0, m->J0, 0.0, NULL, 0.0, NULL);
    for (int p = 0; p < m->np; ++p) {
        const double* b = s->cur_blocks + 9 * p;
        double B[36], G[36];
        int wet = 0;
        memset(B, 0, sizeof B);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                B[6 * (2 + i) + 2 + j] = b[3 * i + j];
                wet = wet || b[3 * i + j] != 0.0;
            }
        }
        if (wet) {
            fb_bridge_rotate_block(m->R + 9 * p, B, G);
            fb_beam_band_add_block(m->bridge->beam, s->Jw, m->bridge->pontoons[p].body_node, G);
        }
    }
    s->factorisations++;
    s->jw_low_rank = 0;
    if (fb_beam_band_factor(s->Jw) != FB_OK) {
        s->jw_valid = 0;
        return JW_LINEAR; /* modified Newton on the linear part */
    }
    fb_beam_band_ldl_set(s->Jwl, s->Jw);
    memcpy(s->jw_blocks, s->cur_blocks, nb * sizeof(double));
    s->jw_valid = 1;
    return JW_BAND;
}

/* r = J^-1 r with the iteration matrix of that kind. */
static void iteration_solve(const fbBridgeSim* m, fbBridgeSimState* s, int kind, double* r) {
    if (kind == JW_LOW_RANK) {
        low_rank_solve(m, s, r);
    } else {
        fb_beam_band_ldl_solve(kind == JW_BAND ? s->Jwl : m->J0l, r);
    }
}

/* lin += dlin, r = F - lin (distinct vectors of n values). */
static void residual(int n, const double* restrict F, const double* restrict dlin,
                     double* restrict lin, double* restrict r) {
    for (int i = 0; i < n; ++i) {
        lin[i] += dlin[i];
        r[i] = F[i] - lin[i];
    }
}

/* A step's context for the integrator's functions (integrator.h). */
typedef struct BridgeStep {
    const fbBridgeSim* m;
    fbBridgeSimState* s;
} BridgeStep;

/* The residual's right-hand side -R = F(x_f, v_f, a_m) - (M a_m + C v_f + K x_f), with the wet
 * decks' blocks of the iteration matrix. The linear part is formed in the first iteration; x_f,
 * v_f and a_m are linear in a_{n+1} with the slopes of J0, so later iterations add J0 da (the
 * last correction, in->r), one product for three (docs/theory.md, "The bridge's step, fast").
 * Held: the structure held still, the loads evaluated (the decks' water advanced) at rest. */
static int bridge_residual(void* ctx, fbIntegrator* in, int it) {
    const BridgeStep* c = ctx;
    const fbBridgeSim* m = c->m;
    fbBridgeSimState* s = c->s;
    const int n = in->n;
    double dm, dv, dx;
    fb_galpha_slopes(&m->ga, &dm, &dv, &dx);
    (void)dv; /* the damping's slope is in J0 */
    const int implicit = m->run.deck == FB_DECK_IMPLICIT;
    body_loads(m, s, s->zeta_alpha, s->ch_alpha, in->xf, in->vf, in->amid, s->F,
               implicit ? s->cur_blocks : NULL, dm, dx, 1);
    if (s->hold) {
        return FB_RESIDUAL_HELD;
    }
    if (it == 1) {
        fb_beam_band_diag_multiply(m->Md, in->amid, s->lin);
        fb_beam_band_diag_multiply(m->Cd, in->vf, s->tmp);
        for (int i = 0; i < n; ++i) {
            s->lin[i] += s->tmp[i];
        }
        fb_beam_band_diag_multiply(m->Kd, in->xf, s->tmp);
    } else {
        fb_beam_band_diag_multiply(m->J0d, in->r, s->tmp);
    }
    residual(n, s->F, s->tmp, s->lin, in->r);
    return FB_RESIDUAL_SOLVE;
}

/* r = J^-1 r with the iteration matrix: chosen in the first iteration, and again when the
 * iterations stop contracting (the decks' tangents have moved on). */
static fbStatus bridge_solve(void* ctx, fbIntegrator* in, int it, char* msg, size_t msg_size) {
    (void)msg;
    (void)msg_size;
    const BridgeStep* c = ctx;
    if (c->m->run.deck == FB_DECK_IMPLICIT && (it == 1 || it % 4 == 0)) {
        c->s->jkind = iteration_matrix(c->m, c->s);
    }
    iteration_solve(c->m, c->s, c->s->jkind, in->r);
    return FB_OK;
}

/* The memory rings take each body's new velocity (body frame). */
static void bridge_accepted(void* ctx, const fbIntegrator* in) {
    const BridgeStep* c = ctx;
    const fbBridgeSim* m = c->m;
    fbBridgeSimState* s = c->s;
    for (int p = 0; p < m->np; ++p) {
        const int rows = m->mem_rows[p];
        if (rows == 0) {
            continue;
        }
        double ug[6], vb[6];
        fb_beam_node_motion(m->bridge->beam, in->v1, m->bridge->pontoons[p].body_node, ug);
        to_body(m->R + 9 * p, ug, vb);
        double* ring = s->ring + m->mem_off[p];
        for (int j = 0; j < 6; ++j) {
            ring[(size_t)j * (size_t)rows + (size_t)s->newest[p]] = vb[j];
        }
        fb_sim_memory_advance(m->body[p], ring, s->newest[p]);
        memcpy(s->hist_prev + 6 * p, s->hist + 6 * p, 6 * sizeof(double));
    }
}

static const fbIntegratorOps bridge_ops = {bridge_residual, bridge_solve, bridge_accepted};

fbStatus fb_bridge_sim_step(const fbBridgeSim* m, fbBridgeSimState* s, char* msg, size_t msg_size) {
    const double dt = m->run.dt, af = m->ga.af;
    const int n = m->n;
    const int nz = m->zoff[m->np];

    /* The waves at the new time and at the alpha point, for every body. */
    double* swap = s->zeta_prev;
    s->zeta_prev = s->zeta_now;
    s->zeta_now = swap;
    swap = s->ch_prev;
    s->ch_prev = s->ch_now;
    s->ch_now = swap;
    for (int p = 0; p < m->np; ++p) {
        fb_forcing_at(fb_sim_forcing(m->body[p]), s->cursor[p], s->in.step + 1, s->ch_now + NCH * p,
                      s->zeta_now + m->zoff[p]);
    }
    fb_galpha_at_alpha(af, NCH * m->np, s->ch_now, s->ch_prev, s->ch_alpha);
    fb_galpha_at_alpha(af, nz, s->zeta_now, s->zeta_prev, s->zeta_alpha);

    /* Radiation memory: each body's part of the force at t_{n+1} from the velocities before it
     * (the ring's new row, for v_{n+1}, is skipped), taken at the alpha point with t_n's. */
    for (int p = 0; p < m->np; ++p) {
        const int rows = m->mem_rows[p];
        if (rows == 0) {
            continue;
        }
        s->newest[p] = (s->newest[p] + 1) % rows;
        s->filled[p] = s->filled[p] < rows ? s->filled[p] + 1 : rows;
        double* h = s->hist + 6 * p;
        fb_sim_memory_history(m->body[m->mem_body[p]], s->ring + m->mem_off[p], s->newest[p],
                              s->filled[p], h);
        for (int i = 0; i < 6; ++i) {
            s->mem_alpha[6 * p + i] = -((1.0 - af) * h[i] + af * s->hist_prev[6 * p + i]);
        }
    }

    /* Each body's deck model starts the step from its motion at t_n. */
    for (int p = 0; p < m->np; ++p) {
        pontoon_motion(m, p, s->in.x, s->body_xa + 12 * p);
        pontoon_motion(m, p, s->in.a, s->body_xa + 12 * p + 6);
        fb_sim_deck_step_begin(s->ds[p]);
    }

    /* The step: Newton iterations on the new acceleration (integrator.h), modified Newton on
     * the band. */
    s->jkind = JW_LINEAR;
    BridgeStep c = {m, s};
    fbStatus st = fb_integrator_step(&s->in, &bridge_ops, &c, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    s->t = (s->in.step - m->first_output) * dt;
    st = end_deck_loads(m, s, 1, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }

    /* Non-finite or runaway states end the run with the time named. */
    for (int i = 0; i < n; ++i) {
        if (!isfinite(s->in.x[i]) || !isfinite(s->in.v[i]) || fabs(s->in.x[i]) > 1e3) {
            if (msg && msg_size) {
                snprintf(msg, msg_size,
                         "t = %.6g s: the bridge's motion became %s (%g at reduced dof %d); the "
                         "run is unstable (reduce simulation.dt or check the case)",
                         s->t, isfinite(s->in.x[i]) ? "too large" : "non-finite", s->in.x[i], i);
            }
            return FB_ERR_NUMERIC;
        }
    }
    return FB_OK;
}

double fb_bridge_sim_time(const fbBridgeSimState* s) {
    return s->t;
}

const double* fb_bridge_sim_displacement(const fbBridgeSimState* s) {
    return s->in.x;
}

const double* fb_bridge_sim_velocity(const fbBridgeSimState* s) {
    return s->in.v;
}

const double* fb_bridge_sim_acceleration(const fbBridgeSimState* s) {
    return s->in.a;
}

void fb_bridge_sim_sample(const fbBridgeSim* m, const fbBridgeSimState* s, int p,
                          fbSimSample* out) {
    const fbBeam* beam = m->bridge->beam;
    const int node = m->bridge->pontoons[p].body_node;
    const double* R = m->R + 9 * p;
    double ug[6];
    memset(out, 0, sizeof *out);
    out->t = s->t;
    out->zeta = s->zeta_now[m->zoff[p] + m->ncell[p]];
    fb_beam_node_motion(beam, s->in.x, node, ug);
    to_body(R, ug, out->eta);
    fb_beam_node_motion(beam, s->in.v, node, ug);
    to_body(R, ug, out->eta_dot);
    fb_beam_node_motion(beam, s->in.a, node, ug);
    to_body(R, ug, out->eta_acc);
    out->deck = s->deck[p];
    memcpy(out->exc, s->loads[p].exc, sizeof out->exc);
    memcpy(out->visc, s->loads[p].visc, sizeof out->visc);
    out->iterations = s->in.iterations;
}

long fb_bridge_sim_unconverged_steps(const fbBridgeSimState* s) {
    return s->in.unconverged;
}

long fb_bridge_sim_factorisations(const fbBridgeSimState* s) {
    return s->factorisations;
}

long fb_bridge_sim_low_rank_updates(const fbBridgeSimState* s) {
    return s->low_rank_updates;
}

void fb_bridge_sim_state_low_rank(fbBridgeSimState* s, int on) {
    s->low_rank_off = !on;
    s->jw_valid = 0;
}

void fb_bridge_sim_state_hold(const fbBridgeSim* m, fbBridgeSimState* s, int on) {
    s->hold = on;
    if (on) {
        const size_t bytes = (size_t)m->n * sizeof(double);
        memset(s->in.x, 0, bytes);
        memset(s->in.v, 0, bytes);
        memset(s->in.a, 0, bytes);
        memset(s->in.a_prev, 0, bytes);
        end_deck_loads(m, s, 0, NULL, 0);
    }
}

int fb_bridge_sim_deck_flow(const fbBridgeSim* m, const fbBridgeSimState* s, int p, double* water,
                            double* inflow, double* outflow) {
    return fb_sim_deck_state_flow(m->body[p], s->ds[p], water, inflow, outflow);
}

int fb_bridge_sim_flow_depth(const fbBridgeSim* m, const fbBridgeSimState* s, int p, double* h) {
    return fb_sim_deck_state_depth(m->body[p], s->ds[p], h);
}

double fb_bridge_sim_energy(const fbBridgeSim* m, const fbBridgeSimState* s) {
    return 0.5 * (band_quad(m->M, s->in.v) + band_quad(m->K, s->in.x));
}
