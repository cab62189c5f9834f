/* The beam element's matrices (Euler-Bernoulli, consistent mass) in its local frame and the maps
 * of its dofs to the global frame at the nodes' roots. docs/theory.md, "Bridge girder finite
 * elements". */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/beam.h>

#include "beam_private.h"
#include "internal.h"

/* ---------------------------------------------------------------------------------------------
 * Element matrices (local frame, dofs per node u, v, w, rx, ry, rz).
 */

/* Local stiffness of a 2-node beam (12 x 12, row-major): Euler-Bernoulli, with Timoshenko's
 * shear flexibility through phi = 12 EI / (GA L^2) when GA > 0 (Przemieniecki 1968). */
void fb_beam_element_stiffness(const fbBeamSection* s, double L, double k[144]) {
    memset(k, 0, 144 * sizeof(double));
#define K(i, j) k[12 * (i) + (j)]
    /* Axial and torsion: two-node bars. */
    double ka = s->EA / L, kt = s->GJ / L;
    K(0, 0) = K(6, 6) = ka;
    K(0, 6) = K(6, 0) = -ka;
    K(3, 3) = K(9, 9) = kt;
    K(3, 9) = K(9, 3) = -kt;

    /* Bending in the x'-y' plane (v, rz): dofs 1, 5, 7, 11, stiffness EIz. */
    {
        const int d[4] = {1, 5, 7, 11};
        const double f = s->GAy > 0 ? 12.0 * s->EIz / (s->GAy * L * L) : 0.0;
        const double c = s->EIz / ((1.0 + f) * L * L * L);
        const double m[4][4] = {{12, 6 * L, -12, 6 * L},
                                {6 * L, (4 + f) * L * L, -6 * L, (2 - f) * L * L},
                                {-12, -6 * L, 12, -6 * L},
                                {6 * L, (2 - f) * L * L, -6 * L, (4 + f) * L * L}};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                K(d[i], d[j]) = c * m[i][j];
            }
        }
    }

    /* Bending in the x'-z' plane (w, ry): dofs 2, 4, 8, 10, stiffness EIy; ry = -dw/dx flips
     * the signs of the translation-rotation terms. */
    {
        const int d[4] = {2, 4, 8, 10};
        const double f = s->GAz > 0 ? 12.0 * s->EIy / (s->GAz * L * L) : 0.0;
        const double c = s->EIy / ((1.0 + f) * L * L * L);
        const double m[4][4] = {{12, -6 * L, -12, -6 * L},
                                {-6 * L, (4 + f) * L * L, 6 * L, (2 - f) * L * L},
                                {-12, 6 * L, 12, 6 * L},
                                {-6 * L, (2 - f) * L * L, 6 * L, (4 + f) * L * L}};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                K(d[i], d[j]) = c * m[i][j];
            }
        }
    }
#undef K
}

/* Local consistent mass of the same element (12 x 12, row-major): linear shape functions for
 * axial motion and twist, cubic (Hermite) for bending; no rotary inertia of the bending
 * rotations. */
void fb_beam_element_mass(const fbBeamSection* s, double L, double mm[144]) {
    memset(mm, 0, 144 * sizeof(double));
#define MM(i, j) mm[12 * (i) + (j)]
    /* Axial (mass) and twist (polar mass): m L / 6 [[2, 1], [1, 2]]. */
    double ma = s->mass * L / 6.0, mt = s->polar * L / 6.0;
    MM(0, 0) = MM(6, 6) = 2 * ma;
    MM(0, 6) = MM(6, 0) = ma;
    MM(3, 3) = MM(9, 9) = 2 * mt;
    MM(3, 9) = MM(9, 3) = mt;

    /* Bending in the x'-y' plane: m L / 420 times the classical matrix. */
    const double c = s->mass * L / 420.0;
    {
        const int d[4] = {1, 5, 7, 11};
        const double m[4][4] = {{156, 22 * L, 54, -13 * L},
                                {22 * L, 4 * L * L, 13 * L, -3 * L * L},
                                {54, 13 * L, 156, -22 * L},
                                {-13 * L, -3 * L * L, -22 * L, 4 * L * L}};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                MM(d[i], d[j]) = c * m[i][j];
            }
        }
    }

    /* Bending in the x'-z' plane: the same with the translation-rotation signs flipped. */
    {
        const int d[4] = {2, 4, 8, 10};
        const double m[4][4] = {{156, -22 * L, 54, 13 * L},
                                {-22 * L, 4 * L * L, -13 * L, -3 * L * L},
                                {54, -13 * L, 156, 22 * L},
                                {13 * L, -3 * L * L, 22 * L, 4 * L * L}};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                MM(d[i], d[j]) = c * m[i][j];
            }
        }
    }
#undef MM
}

/* The map from the element's two roots' dofs (12, global) to its local end dofs (12):
 * G = blockdiag(R, R, R, R) blockdiag(S(d1), S(d2)), with d the offsets of the ends from their
 * roots (zero for independent nodes). */
void fb_beam_element_map(const fbBeam* beam, int e, double G[144]) {
    const double* R = beam->R + 9 * e;
    memset(G, 0, 144 * sizeof(double));
    for (int end = 0; end < 2; ++end) {
        int node = beam->en[2 * e + end];
        int r = beam->root[node];
        double d[3];
        for (int k = 0; k < 3; ++k) {
            d[k] = beam->x[3 * node + k] - beam->x[3 * r + k];
        }
        /* S(d) = [[I, -[d]x], [0, I]] with [d]x = [[0, -d2, d1], [d2, 0, -d0], [-d1, d0, 0]]. */
        double S[36] = {0};
        for (int k = 0; k < 6; ++k) {
            S[7 * k] = 1.0;
        }
        S[0 * 6 + 4] = d[2];
        S[0 * 6 + 5] = -d[1];
        S[1 * 6 + 3] = -d[2];
        S[1 * 6 + 5] = d[0];
        S[2 * 6 + 3] = d[1];
        S[2 * 6 + 4] = -d[0];
        /* Local rows of this end: (R S) for translations and rotations. */
        for (int blk = 0; blk < 2; ++blk) {
            for (int a = 0; a < 3; ++a) {
                for (int j = 0; j < 6; ++j) {
                    double v = 0.0;
                    for (int b = 0; b < 3; ++b) {
                        v += R[3 * a + b] * S[6 * (3 * blk + b) + j];
                    }
                    G[12 * (6 * end + 3 * blk + a) + 6 * end + j] = v;
                }
            }
        }
    }
}

/* The rigid map S(d) (6 x 6, row-major) of a node onto its root. */
void fb_beam_root_map(const fbBeam* beam, int node, double S[36]) {
    int r = beam->root[node];
    double d[3];
    for (int k = 0; k < 3; ++k) {
        d[k] = beam->x[3 * node + k] - beam->x[3 * r + k];
    }
    memset(S, 0, 36 * sizeof(double));
    for (int k = 0; k < 6; ++k) {
        S[7 * k] = 1.0;
    }
    S[0 * 6 + 4] = d[2];
    S[0 * 6 + 5] = -d[1];
    S[1 * 6 + 3] = -d[2];
    S[1 * 6 + 5] = d[0];
    S[2 * 6 + 3] = d[1];
    S[2 * 6 + 4] = -d[0];
}
