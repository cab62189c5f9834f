/* Generalised-alpha (Chung and Hulbert 1993), the one copy of the integrator's arithmetic that
 * the single pontoon (sim.c) and the bridge (bridge_sim.c) step with: the constants from
 * rho_inf, the values at the alpha point, the predictor, the trial state of a Newton iteration
 * and the accepted step (docs/theory.md, "Time integration"). Private; inline, so that a
 * 6-dof step costs what it did when each solver had its own loops, and the same expressions in
 * the same order, so that both stay bit for bit. The vectors a function takes never overlap
 * (restrict). */
#ifndef FREEBOARD_GALPHA_H
#define FREEBOARD_GALPHA_H

/* The constants of a step. */
typedef struct fbGalpha {
    double dt;    /* time step [s] */
    double am;    /* alpha_m, (2 rho_inf - 1) / (rho_inf + 1) */
    double af;    /* alpha_f, rho_inf / (rho_inf + 1) */
    double gamma; /* 1/2 - alpha_m + alpha_f */
    double beta;  /* (1 - alpha_m + alpha_f)^2 / 4 */
} fbGalpha;

/* The constants for a spectral radius at infinite frequency rho_inf in [0, 1] and a step dt. */
static inline fbGalpha fb_galpha_make(double rho_inf, double dt) {
    fbGalpha g;
    const double r = rho_inf;
    g.dt = dt;
    g.am = (2.0 * r - 1.0) / (r + 1.0);
    g.af = r / (r + 1.0);
    g.gamma = 0.5 - g.am + g.af;
    g.beta = 0.25 * (1.0 - g.am + g.af) * (1.0 - g.am + g.af);
    return g;
}

/* out = (1 - af) now + af prev: a value at the alpha point t_{n+1-af} (the waves). */
static inline void fb_galpha_at_alpha(double af, int n, const double* restrict now,
                                      const double* restrict prev, double* restrict out) {
    for (int i = 0; i < n; ++i) {
        out[i] = (1.0 - af) * now[i] + af * prev[i];
    }
}

/* The first guess of a_{n+1}: extrapolated from the last two (a_n at the first step). */
static inline void fb_galpha_predict(int n, long step, const double* restrict a,
                                     const double* restrict a_prev, double* restrict a1) {
    for (int i = 0; i < n; ++i) {
        a1[i] = step > 0 ? 2.0 * a[i] - a_prev[i] : a[i];
    }
}

/* The trial state of an iteration on a1 = a_{n+1}: x_f, v_f at t_{n+1-af} and a_m at
 * t_{n+1-am} (Newmark's x_{n+1}, v_{n+1} from a1). */
static inline void fb_galpha_trial(const fbGalpha* g, int n, const double* restrict x,
                                   const double* restrict v, const double* restrict a,
                                   const double* restrict a1, double* restrict xf,
                                   double* restrict vf, double* restrict amid) {
    const double dt = g->dt, am = g->am, af = g->af, beta = g->beta, gamma = g->gamma;
    for (int i = 0; i < n; ++i) {
        const double x1 = x[i] + dt * v[i] + dt * dt * ((0.5 - beta) * a[i] + beta * a1[i]);
        const double v1 = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a1[i]);
        xf[i] = (1.0 - af) * x1 + af * x[i];
        vf[i] = (1.0 - af) * v1 + af * v[i];
        amid[i] = (1.0 - am) * a1[i] + am * a[i];
    }
}

/* The slopes of a_m, v_f and x_f in a_{n+1}: the iteration matrix is dm M + dv C + dx K. */
static inline void fb_galpha_slopes(const fbGalpha* g, double* dm, double* dv, double* dx) {
    *dm = 1.0 - g->am;
    *dv = (1.0 - g->af) * g->gamma * g->dt;
    *dx = (1.0 - g->af) * g->beta * g->dt * g->dt;
}

/* The accepted step: x_{n+1}, v_{n+1} from a_{n+1} (Newmark). */
static inline void fb_galpha_accept(const fbGalpha* g, int n, const double* restrict x,
                                    const double* restrict v, const double* restrict a,
                                    const double* restrict a1, double* restrict x1,
                                    double* restrict v1) {
    const double dt = g->dt, beta = g->beta, gamma = g->gamma;
    for (int i = 0; i < n; ++i) {
        x1[i] = x[i] + dt * v[i] + dt * dt * ((0.5 - beta) * a[i] + beta * a1[i]);
        v1[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a1[i]);
    }
}

#endif
