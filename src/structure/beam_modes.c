/* The beam model's modes (LAPACK dsbgvx on the bands) and their energy shares by direction. */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/beam.h>

#include "beam_private.h"
#include "lapack.h"
#include "internal.h"

/* ---------------------------------------------------------------------------------------------
 * Modes.
 */

/* Shares of a mode's kinetic energy phi^T M phi by direction: each dof's part phi_i (M phi)_i,
 * translations split into horizontal and vertical, rotations projected on the node's axis t
 * (torsion), the horizontal normal z x t (vertical bending) and z (horizontal). */
fbBeamDirection fb_beam_mode_shares(const fbBeam* beam, const double* phi, const double* mphi,
                                    double share[3]) {
    assert(beam != NULL && beam->finished && phi != NULL && mphi != NULL && share != NULL);
    double e[3] = {0, 0, 0};
    for (int i = 0; i < beam->node_count; ++i) {
        if (beam->master[i] >= 0) {
            continue;
        }
        const int* d = beam->dof + 6 * i;
        double p[6], m[6];
        for (int k = 0; k < 6; ++k) {
            p[k] = d[k] >= 0 ? phi[d[k]] : 0.0;
            m[k] = d[k] >= 0 ? mphi[d[k]] : 0.0;
        }
        e[FB_BEAM_HORIZONTAL] += p[0] * m[0] + p[1] * m[1];
        e[FB_BEAM_VERTICAL] += p[2] * m[2];
        const double* t = beam->axis + 3 * i;
        const double nrm[3] = {-t[1], t[0], 0.0}, z[3] = {0, 0, 1};
        e[FB_BEAM_TORSION] += fb_beam_dot3(p + 3, t) * fb_beam_dot3(m + 3, t);
        e[FB_BEAM_VERTICAL] += fb_beam_dot3(p + 3, nrm) * fb_beam_dot3(m + 3, nrm);
        e[FB_BEAM_HORIZONTAL] += fb_beam_dot3(p + 3, z) * fb_beam_dot3(m + 3, z);
    }
    double total = e[0] + e[1] + e[2];
    int best = 0;
    for (int k = 0; k < 3; ++k) {
        share[k] = total != 0.0 ? e[k] / total : 0.0;
        best = share[k] > share[best] ? k : best;
    }
    return (fbBeamDirection)best;
}

fbStatus fb_beam_modes(const fbBeam* beam, const fbBeamBand* K, const fbBeamBand* M, int count,
                       fbBeamMode* modes, double* shapes) {
    assert(beam != NULL && beam->finished && K != NULL && M != NULL && modes != NULL);
    assert(K->n == beam->n && M->n == beam->n && !K->factored && !M->factored);
    int n = beam->n;
    if (count < 1 || count > n) {
        return FB_ERR_INVALID;
    }

    /* dsbgvx overwrites both bands; the pair may have different bandwidths. */
    int ka = K->kd, kb = M->kd, lda = ka + 1, ldb = kb + 1;
    size_t nn = (size_t)n;
    double* ab = malloc((size_t)lda * nn * sizeof(double));
    double* bb = malloc((size_t)ldb * nn * sizeof(double));
    double* q = malloc(nn * nn * sizeof(double));
    double* w = malloc(nn * sizeof(double));
    double* z = malloc(nn * (size_t)count * sizeof(double));
    double* work = malloc(7 * nn * sizeof(double));
    int* iwork = malloc(5 * nn * sizeof(int));
    int* ifail = malloc(nn * sizeof(int));
    fbStatus st = FB_OK;
    if (!ab || !bb || !q || !w || !z || !work || !iwork || !ifail) {
        st = FB_ERR_NOMEM;
        goto done;
    }
    memcpy(ab, K->ab, (size_t)lda * nn * sizeof(double));
    memcpy(bb, M->ab, (size_t)ldb * nn * sizeof(double));

    /* The lowest `count` eigenpairs, to the best accuracy LAPACK offers (abstol = 2 safe min). */
    {
        int il = 1, iu = count, m = 0, info = 0;
        double vl = 0.0, vu = 0.0, abstol = 2.0 * dlamch_("S", 1);
        dsbgvx_("V", "I", "L", &n, &ka, &kb, ab, &lda, bb, &ldb, q, &n, &vl, &vu, &il, &iu, &abstol,
                &m, w, z, &n, work, iwork, ifail, &info, 1, 1, 1);
        if (info != 0 || m != count) {
            st = FB_ERR_NUMERIC;
            goto done;
        }
    }

    /* Frequencies, periods, directions; shapes as returned (Z^T M Z = I). */
    for (int r = 0; r < count; ++r) {
        const double* phi = z + nn * (size_t)r;
        double lam = w[r] > 0 ? w[r] : 0.0;
        modes[r].omega = sqrt(lam);
        modes[r].period = lam > 0 ? 2.0 * FB_PI / modes[r].omega : INFINITY;
        fb_beam_band_multiply(M, phi, work);
        modes[r].direction = fb_beam_mode_shares(beam, phi, work, modes[r].share);
    }
    if (shapes != NULL) {
        memcpy(shapes, z, nn * (size_t)count * sizeof(double));
    }

done:
    free(ab);
    free(bb);
    free(q);
    free(w);
    free(z);
    free(work);
    free(iwork);
    free(ifail);
    return st;
}
