/* The wave field at points (fbWaveField): the incident elevation by time step or as records by
 * FFT, the kinematics with depth factors, and the direct sum off the grid. docs/theory.md,
 * section "Waves". */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#include <freeboard/deck.h>
#include <freeboard/extremes.h>
#include <freeboard/wave_field.h>
#include <freeboard/waves.h>

#include "internal.h"
#include "range.h"
#include "rng.h"
#include "vmath.h"
#include "waves_private.h"

/* ---------------------------------------------------------------------------------------------
 * The field at points
 * ------------------------------------------------------------------------------------------- */

fbStatus fb_wave_field_create(const fbWaves* waves, int n, const double* x, const double* y,
                              const double* nu, int flags, fbWaveField** out, char* msg,
                              size_t msg_size) {
    assert(waves != NULL && out != NULL && (n < 1 || (x != NULL && y != NULL)));
    *out = NULL;
    if (n < 1) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "a wave field needs at least one point, got %d", n);
    }
    size_t J = (size_t)waves->count;
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "point %d: x and y must be finite",
                           i + 1);
        }
    }
    if (nu != NULL) {
        for (size_t q = 0; q < (size_t)n * J; q++) {
            if (!isfinite(nu[q])) {
                return fb_fail(FB_ERR_INVALID, msg, msg_size,
                               "point %zu: the filter nu must be finite for every component",
                               q / (J ? J : 1) + 1);
            }
        }
    }

    /* Copies of the points (and of the filter when recording). */
    fbWaveField* f = calloc(1, sizeof *f);
    if (f == NULL) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave field's points");
    }
    f->waves = waves;
    f->n = n;
    f->x = malloc((size_t)n * sizeof *f->x);
    f->y = malloc((size_t)n * sizeof *f->y);
    f->cb = malloc((J > 0 ? J : 1) * sizeof *f->cb);
    f->sb = malloc((J > 0 ? J : 1) * sizeof *f->sb);
    f->m = malloc((J > 0 ? J : 1) * sizeof *f->m);
    int ok = f->x != NULL && f->y != NULL && f->cb != NULL && f->sb != NULL && f->m != NULL;
    for (size_t j = 0; ok && j < J; j++) {
        f->cb[j] = cos(waves->beta[j]);
        f->sb[j] = sin(waves->beta[j]);
        f->m[j] = fb_waves_grid_index(waves, (int)j);
    }
    if (ok && nu != NULL && J > 0) {
        f->nu = malloc((size_t)n * J * sizeof *f->nu);
        ok = f->nu != NULL;
        if (ok) {
            memcpy(f->nu, nu, (size_t)n * J * sizeof *f->nu);
        }
    }
    if (ok) {
        memcpy(f->x, x, (size_t)n * sizeof *f->x);
        memcpy(f->y, y, (size_t)n * sizeof *f->y);
    }

    /* For stepping: a_j nu_ij exp(i (e_j - k_j (x cos b_j + y sin b_j))) at every point. */
    if (ok && (flags & FB_WAVE_FIELD_STEP) && J > 0) {
        f->Ar = malloc((size_t)n * J * sizeof *f->Ar);
        f->Ai = malloc((size_t)n * J * sizeof *f->Ai);
        f->c = malloc(J * sizeof *f->c);
        f->s = malloc(J * sizeof *f->s);
        ok = f->Ar && f->Ai && f->c && f->s;
        for (int i = 0; ok && i < n; i++) {
            for (size_t j = 0; j < J; j++) {
                double phi = waves->e[j] - waves->k[j] * (x[i] * f->cb[j] + y[i] * f->sb[j]);
                double a = waves->a[j] * (f->nu ? f->nu[(size_t)i * J + j] : 1.0);
                f->Ar[(size_t)i * J + j] = a * cos(phi);
                f->Ai[(size_t)i * J + j] = a * sin(phi);
            }
        }
    }
    if (!ok) {
        fb_wave_field_destroy(f);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave field's points");
    }
    *out = f;
    return FB_OK;
}

/* Frees a field's record scratch (plan and buffers). */
static void record_scratch_free(fbWaveField* field) {
    if (field->rec_plan != NULL) {
        fftw_destroy_plan(field->rec_plan);
    }
    fftw_free(field->rec_X);
    fftw_free(field->rec_y);
    field->rec_plan = NULL;
    field->rec_X = NULL;
    field->rec_y = NULL;
    field->rec_M = 0;
}

void fb_wave_field_destroy(fbWaveField* field) {
    if (field == NULL) {
        return;
    }
    record_scratch_free(field);
    free(field->x);
    free(field->y);
    free(field->nu);
    free(field->Ar);
    free(field->Ai);
    free(field->c);
    free(field->s);
    free(field->cb);
    free(field->sb);
    free(field->m);
    free(field);
}

int fb_wave_field_count(const fbWaveField* field) {
    return field->n;
}

/* cos and sin of w_j t for every component into the field's scratch. */
static void step_phases(fbWaveField* f, double t) {
    const fbWaves* m = f->waves;
    for (int j = 0; j < m->count; j++) {
        double p = m->w[j] * t;
        f->c[j] = cos(p);
        f->s[j] = sin(p);
    }
}

void fb_wave_field_elevation(fbWaveField* field, double t, double* zeta) {
    const fbWaves* m = field->waves;
    size_t J = (size_t)m->count;
    assert(J == 0 || field->Ar != NULL);
    double r = fb_waves_ramp_factor(m, t);

    /* zeta_i = r sum_j Re[A_ij exp(i w_j t)]. */
    if (J > 0 && r > 0.0) {
        step_phases(field, t);
    }
    for (int i = 0; i < field->n; i++) {
        double z = 0.0;
        if (J > 0 && r > 0.0) {
            const double* Ar = field->Ar + (size_t)i * J;
            const double* Ai = field->Ai + (size_t)i * J;
            for (size_t j = 0; j < J; j++) {
                z += Ar[j] * field->c[j] - Ai[j] * field->s[j];
            }
        }
        zeta[i] = r * z;
    }
}

/* Depth factors cosh(k (z + h)) / sinh(k h) and sinh(k (z + h)) / sinh(k h) (deep: e^{k z}),
 * written with decaying exponentials only. */
static void depth_factors(double k, double z, double h, double* Fc, double* Fs) {
    double e = exp(k * z);
    if (!(h > 0.0) || k * h > 350.0) {
        *Fc = *Fs = e;
        return;
    }
    double b = exp(-k * (z + 2.0 * h));
    double d = 1.0 - exp(-2.0 * k * h);
    *Fc = (e + b) / d;
    *Fs = (e - b) / d;
}

void fb_wave_field_kinematics(fbWaveField* field, double t, const double* z, double* zeta,
                              double (*vel)[3], double (*acc)[3]) {
    const fbWaves* m = field->waves;
    size_t J = (size_t)m->count;
    assert(J == 0 || field->Ar != NULL);
    double r = fb_waves_ramp_factor(m, t), h = m->depth;
    if (J > 0 && r > 0.0) {
        step_phases(field, t);
    }
    for (int i = 0; i < field->n; i++) {
        const double* Ar = field->Ar + (size_t)i * J;
        const double* Ai = field->Ai + (size_t)i * J;

        /* The elevation first: stretching and the dry test need it. */
        double el = 0.0;
        if (r > 0.0) {
            for (size_t j = 0; j < J; j++) {
                el += Ar[j] * field->c[j] - Ai[j] * field->s[j];
            }
        }
        el *= r;
        if (zeta) {
            zeta[i] = el;
        }
        double u[3] = {0, 0, 0}, du[3] = {0, 0, 0};

        /* The evaluation depth: dry above the surface; vertical: z capped at 0; Wheeler:
         * z' = h (z - zeta) / (h + zeta), deep z' = z - zeta. */
        int wet = z[i] <= el && r > 0.0 && J > 0;
        double ze = z[i];
        if (m->stretching == FB_STRETCHING_WHEELER) {
            ze = h > 0.0 ? h * (z[i] - el) / (h + el) : z[i] - el;
        } else if (ze > 0.0) {
            ze = 0.0;
        }
        if (h > 0.0 && ze < -h) {
            ze = -h;
        }

        /* Sum of the components: u_h = a w Fc cos, w = a w Fs sin, and their derivatives. */
        for (size_t j = 0; wet && j < J; j++) {
            double C = Ar[j] * field->c[j] - Ai[j] * field->s[j]; /* a cos(theta) */
            double S = Ar[j] * field->s[j] + Ai[j] * field->c[j]; /* a sin(theta) */
            double w = m->w[j], Fc, Fs;
            depth_factors(m->k[j], ze, h, &Fc, &Fs);
            double cb = field->cb[j], sb = field->sb[j];
            double uh = w * Fc * C, ah = -w * w * Fc * S;
            u[0] += uh * cb;
            u[1] += uh * sb;
            u[2] += w * Fs * S;
            du[0] += ah * cb;
            du[1] += ah * sb;
            du[2] += w * w * Fs * C;
        }
        for (int c = 0; c < 3; c++) {
            if (vel) {
                vel[i][c] = r * u[c];
            }
            if (acc) {
                acc[i][c] = r * du[c];
            }
        }
    }
}

long fb_waves_fft_size(const fbWaves* waves, double dt) {
    if (!(dt > 0.0)) {
        return 0;
    }
    double M = waves->T_rep / dt;
    double r = nearbyint(M);
    if (r < 4.0 || r > 1e9 || fabs(M - r) > 1e-9 * M) {
        return 0;
    }
    long n = (long)r;
    return n % 2 == 0 ? n : 0; /* even, so that the half-spectrum layout is simple */
}

/* Sum of the components of point i directly at t (off-grid ones only, or all). */
static double direct_sum(const fbWaveField* f, int i, double t, int off_grid_only) {
    const fbWaves* m = f->waves;
    size_t J = (size_t)m->count;
    double z = 0.0;
    for (size_t j = 0; j < J; j++) {
        if (off_grid_only && f->m[j] >= 0) {
            continue;
        }
        double a = m->a[j] * (f->nu ? f->nu[(size_t)i * J + j] : 1.0);
        z += a * cos(m->w[j] * t - m->k[j] * (f->x[i] * f->cb[j] + f->y[i] * f->sb[j]) + m->e[j]);
    }
    return z;
}

fbStatus fb_wave_field_record(fbWaveField* field, double t0, double dt, int samples, double* out,
                              char* msg, size_t msg_size) {
    const fbWaves* m = field->waves;
    size_t J = (size_t)m->count;
    int n = field->n;
    if (samples < 1 || !(dt > 0.0) || !isfinite(t0)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "a record needs samples >= 1 and dt > 0, got %d and %g", samples, dt);
    }
    if (dt > fb_waves_max_dt(m)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "dt %g s is larger than a quarter of the shortest component period (%g s)",
                       dt, fb_waves_max_dt(m));
    }

    /* Still water. */
    if (J == 0) {
        memset(out, 0, (size_t)samples * (size_t)n * sizeof *out);
        return FB_OK;
    }

    /* Without an FFT grid for this dt, or for a block so short that summing costs less than
     * one transform per point (J cosines a sample against about 5 M log2 M flops): direct
     * summation. */
    long M = fb_waves_fft_size(m, dt);
    if (M == 0 || m->m_max >= M / 2 || (double)samples * (double)J < 0.5 * (double)M) {
        for (int s = 0; s < samples; s++) {
            double t = t0 + s * dt, r = fb_waves_ramp_factor(m, t);
            for (int i = 0; i < n; i++) {
                out[(size_t)s * (size_t)n + (size_t)i] =
                    r > 0.0 ? r * direct_sum(field, i, t, 0) : 0.0;
            }
        }
        return FB_OK;
    }

    /* One c2r transform of M points: y[q] = sum_m X[m] e^{2 pi i m q / M} with the Hermitian
     * half implied, so X[m] = A / 2 gives y = Re sum A e^{i w t}. Points go in groups of
     * GROUP so that the time-major block is written a row of GROUP values at a time. */
    enum { GROUP = 16 };
    size_t half = (size_t)M / 2 + 1;
    size_t stride = ((size_t)M + 7) / 8 * 8; /* 64-byte aligned outputs, as the plan's */
    if (field->rec_M != M) {
        record_scratch_free(field);
        field->rec_X = fftw_malloc(half * sizeof *field->rec_X);
        field->rec_y = fftw_malloc((size_t)GROUP * stride * sizeof *field->rec_y);
        if (field->rec_X == NULL || field->rec_y == NULL) {
            record_scratch_free(field);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave record");
        }
        field->rec_plan = fftw_plan_dft_c2r_1d((int)M, field->rec_X, field->rec_y, FFTW_ESTIMATE);
        if (field->rec_plan == NULL) {
            record_scratch_free(field);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "FFTW could not plan %ld points", M);
        }
        field->rec_M = M;
    }
    fftw_complex* X = field->rec_X;
    double* y = field->rec_y;
    fftw_plan plan = field->rec_plan;
    double* ramp = malloc((size_t)samples * sizeof *ramp);
    size_t* grid = malloc(J * sizeof *grid); /* the components on the grid */
    double* phi = malloc(3 * J * sizeof *phi);
    if (ramp == NULL || grid == NULL || phi == NULL) {
        free(ramp);
        free(grid);
        free(phi);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the wave record");
    }
    double *cphi = phi + J, *sphi = phi + 2 * J;
    size_t n_grid = 0;
    for (size_t j = 0; j < J; j++) {
        if (field->m[j] >= 0) {
            grid[n_grid++] = j;
        }
    }
    int has_off_grid = n_grid < J;
    for (int s = 0; s < samples; s++) {
        ramp[s] = fb_waves_ramp_factor(m, t0 + s * dt);
    }

    for (int i0 = 0; i0 < n; i0 += GROUP) {
        int g_count = n - i0 < GROUP ? n - i0 : GROUP;

        /* Each point of the group: the half spectrum at t0, then the transform (the new-array
         * execute needs the plan's alignment: outputs `stride` doubles apart). The phases of
         * the grid components first, their cosines and sines in one vector call. */
        for (int g = 0; g < g_count; g++) {
            int i = i0 + g;
            memset(X, 0, half * sizeof *X);
            for (size_t q = 0; q < n_grid; q++) {
                size_t j = grid[q];
                phi[q] = m->e[j] + m->w[j] * t0 -
                         m->k[j] * (field->x[i] * field->cb[j] + field->y[i] * field->sb[j]);
            }
            fb_cos_sin(phi, n_grid, cphi, sphi);
            for (size_t q = 0; q < n_grid; q++) {
                size_t j = grid[q];
                double a = 0.5 * m->a[j] * (field->nu ? field->nu[(size_t)i * J + j] : 1.0);
                X[field->m[j]][0] += a * cphi[q];
                X[field->m[j]][1] += a * sphi[q];
            }
            fftw_execute_dft_c2r(plan, X, y + (size_t)g * stride);
        }

        /* The block, row by row; off-grid components (regular waves) summed directly. */
        long q = 0; /* s modulo M */
        for (int s = 0; s < samples; s++, q = q + 1 == M ? 0 : q + 1) {
            double* row = out + (size_t)s * (size_t)n + (size_t)i0;
            for (int g = 0; g < g_count; g++) {
                double v = y[(size_t)g * stride + (size_t)q];
                if (has_off_grid && ramp[s] > 0.0) {
                    v += direct_sum(field, i0 + g, t0 + s * dt, 1);
                }
                row[g] = ramp[s] * v;
            }
        }
    }
    free(ramp);
    free(grid);
    free(phi);
    return FB_OK;
}

long fb_waves_nu_per_component(const fbWaves* waves, int n, const unsigned char* region,
                               double axis_deg, double* nu) {
    long outside = 0;
    size_t J = (size_t)waves->count;
    for (int i = 0; i < n; i++) {
        for (size_t j = 0; j < J; j++) {
            int out = 0;
            double heading = fb_heading_fold(waves->beta[j] / DEG - axis_deg);
            nu[(size_t)i * J + j] =
                fb_nu_table((fbRegion)region[i], TWO_PI / waves->w[j], heading, &out);
            outside += out;
        }
    }
    return outside;
}
