/* The one time step of every model: generalised-alpha (galpha.h) with Newton iterations on the
 * new acceleration, for a single pontoon on springs (sim.c) and for a bridge of pontoons on the
 * beam model (bridge_sim.c) alike (docs/theory.md, "Time integration"). The integrator owns the
 * state vectors and the iteration: the prediction, the trial state of each iteration, the
 * correction and its convergence test, the accepted Newmark step and the step count. What a
 * model is made of enters through three functions of its structure (fbIntegratorOps): the
 * residual at a trial state (its bodies' loads less its linear forces), the solve with its
 * iteration matrix (a dense 6 x 6 with the body's full tangent, or the bridge's factored band
 * with the wet decks' low-rank update), and what the accepted step passes on (the radiation
 * memory's rings, the decks' water). Private; inline, so that a model's functions are known
 * where the step is compiled and a 6-dof step costs what it did with a loop of its own. */
#ifndef FREEBOARD_INTEGRATOR_H
#define FREEBOARD_INTEGRATOR_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include <freeboard/status.h>

#include "galpha.h"

/* The integrator's state of a model with n dofs: vectors of n values that do not overlap. */
typedef struct fbIntegrator {
    fbGalpha ga;            /* the constants of a step */
    int n;                  /* dofs */
    int max_iterations;     /* Newton iterations at most in a step */
    double tolerance;       /* converged when the largest correction |da_i| is at most this */
    double *x, *v, *a;      /* the state at t_n */
    double* a_prev;         /* the acceleration at t_{n-1}, for the predictor */
    double *a1, *x1, *v1;   /* the new step's a_{n+1} and Newmark's x_{n+1}, v_{n+1} */
    double *xf, *vf, *amid; /* the trial state: x_f, v_f at t_{n+1-af}, a_m at t_{n+1-am} */
    double* r;              /* the residual's right-hand side -R, then the correction da */
    long step;              /* steps taken */
    int iterations;         /* iterations of the last step */
    long unconverged;       /* steps that ended without converging */
} fbIntegrator;

/* The vectors an integrator of n dofs points into (FB_INTEGRATOR_VECTORS x n values). */
enum { FB_INTEGRATOR_VECTORS = 11 };

/* What a residual reports: go on with the solve, or the structure is held still this step
 * (a_{n+1} = 0 is accepted as converged, the loads having been evaluated at rest). */
enum { FB_RESIDUAL_SOLVE = 0, FB_RESIDUAL_HELD = 1 };

/* A model's structure, called by fb_integrator_step with the model's own `ctx`:
 * - residual: -R = F(x_f, v_f, a_m) - (M a_m + C v_f + K x_f) at the integrator's trial state
 *   into in->r, in iteration `it` (1 the first; in->r holds the last correction when it > 1);
 *   returns FB_RESIDUAL_SOLVE or FB_RESIDUAL_HELD.
 * - solve: in->r = J^-1 in->r with the model's iteration matrix (the slopes of fb_galpha_slopes
 *   with its tangents), zero at the dofs it holds; FB_ERR_NUMERIC with msg when J is singular.
 * - accepted: the step is accepted (in->x1, in->v1, in->a1 hold the new state, in->x, in->v,
 *   in->a still the old one): what the model keeps from it (NULL: nothing). */
typedef struct fbIntegratorOps {
    int (*residual)(void* ctx, fbIntegrator* in, int it);
    fbStatus (*solve)(void* ctx, fbIntegrator* in, int it, char* msg, size_t msg_size);
    void (*accepted)(void* ctx, const fbIntegrator* in);
} fbIntegratorOps;

/* Points an integrator of n dofs at `store` (FB_INTEGRATOR_VECTORS x n values, zeroed by the
 * caller), at step 0. */
static inline void fb_integrator_bind(fbIntegrator* in, int n, const fbGalpha* ga,
                                      int max_iterations, double tolerance, double* store) {
    memset(in, 0, sizeof *in);
    in->ga = *ga;
    in->n = n;
    in->max_iterations = max_iterations;
    in->tolerance = tolerance;
    double** vecs[FB_INTEGRATOR_VECTORS] = {&in->x,  &in->v,    &in->a,  &in->a_prev,
                                            &in->a1, &in->x1,   &in->v1, &in->xf,
                                            &in->vf, &in->amid, &in->r};
    for (int i = 0; i < FB_INTEGRATOR_VECTORS; ++i) {
        *vecs[i] = store + (size_t)i * (size_t)n;
    }
}

/* a1 += da and the largest |da_i| (as fmax: a NaN in da is passed over), the maximum taken in
 * four independent runs (the same value in any order). */
static inline double fb_integrator_correct(int n, const double* restrict da, double* restrict a1) {
    double c[4] = {0.0, 0.0, 0.0, 0.0};
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        for (int k = 0; k < 4; ++k) {
            a1[i + k] += da[i + k];
            const double d = fabs(da[i + k]);
            c[k] = d > c[k] ? d : c[k];
        }
    }
    for (; i < n; ++i) {
        a1[i] += da[i];
        const double d = fabs(da[i]);
        c[0] = d > c[0] ? d : c[0];
    }
    for (int k = 1; k < 4; ++k) {
        c[0] = c[k] > c[0] ? c[k] : c[0];
    }
    return c[0];
}

/* One step from t_n to t_{n+1}: the waves at the new time and anything the model's residual
 * reads from the step's start are the model's to set before. Newton iterations on a_{n+1},
 * predicted from the last two, until the largest correction is at most the tolerance or
 * max_iterations are done (then the step counts as unconverged and is accepted as it is); the
 * accepted Newmark step passed to ops->accepted, then made the state. FB_ERR_NUMERIC (msg) when
 * the iteration matrix is singular. */
static inline fbStatus fb_integrator_step(fbIntegrator* in, const fbIntegratorOps* ops, void* ctx,
                                          char* msg, size_t msg_size) {
    const int n = in->n;
    fb_galpha_predict(n, in->step, in->a, in->a_prev, in->a1);
    int it = 0, converged = 0;
    for (it = 1; it <= in->max_iterations; ++it) {
        fb_galpha_trial(&in->ga, n, in->x, in->v, in->a, in->a1, in->xf, in->vf, in->amid);
        if (ops->residual(ctx, in, it) == FB_RESIDUAL_HELD) {
            memset(in->a1, 0, (size_t)n * sizeof in->a1[0]);
            converged = 1;
            break;
        }
        fbStatus status = ops->solve(ctx, in, it, msg, msg_size);
        if (status != FB_OK) {
            return status;
        }
        const double change = fb_integrator_correct(n, in->r, in->a1);
        if (!(change == change)) {
            break;
        }
        if (change <= in->tolerance) {
            converged = 1;
            break;
        }
    }
    if (!converged) {
        ++in->unconverged;
    }

    /* Accept the step. */
    fb_galpha_accept(&in->ga, n, in->x, in->v, in->a, in->a1, in->x1, in->v1);
    if (ops->accepted) {
        ops->accepted(ctx, in);
    }
    const size_t bytes = (size_t)n * sizeof(double);
    memcpy(in->a_prev, in->a, bytes);
    memcpy(in->x, in->x1, bytes);
    memcpy(in->v, in->v1, bytes);
    memcpy(in->a, in->a1, bytes);
    in->iterations = it > in->max_iterations ? in->max_iterations : it;
    in->step += 1;
    return FB_OK;
}

#endif
