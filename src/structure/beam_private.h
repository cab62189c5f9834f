/* What the beam model's files share (private to src/structure): the model's struct, small
 * vector helpers, the checks of a section, a node and a 6x6 matrix, the element matrices and
 * maps, and the scatter of a dense block into a band. docs/theory.md, "Bridge girder finite
 * elements". */
#ifndef FREEBOARD_BEAM_PRIVATE_H
#define FREEBOARD_BEAM_PRIVATE_H

#include <math.h>
#include <string.h>

#include <freeboard/beam.h>

/* Relative asymmetry accepted in a 6x6 spring or mass. */
#define SYMMETRY_TOL 1e-9

struct fbBeam {
    int finished;

    /* Nodes (capacity node_cap). */
    int node_count, node_cap;
    double* x;           /* 3 per node [m] */
    int* master;         /* -1: independent; else the master given (resolved at finish) */
    unsigned char* held; /* 6 per node */
    double* axis;        /* 3 per node: horizontal axis for naming modes */
    unsigned char* has_axis;
    double* spring;           /* 36 per node */
    double* mass;             /* 36 per node */
    unsigned char* has_extra; /* 1 when the node has a spring or a mass */

    /* Elements (capacity elem_cap). */
    int elem_count, elem_cap;
    int* en; /* 2 per element */
    fbBeamSection* sec;
    double* R;   /* 9 per element: rows x', y', z' */
    double* len; /* [m] */

    /* Finished model. */
    int* root; /* independent node each node moves with */
    int* dof;  /* 6 per node: reduced index or -1 (slaves: -1) */
    int n, kd;
    fbBeamBand K, M;
};

/* a . b, a x b and whether all three are finite. */
static inline double fb_beam_dot3(const double a[3], const double b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void fb_beam_cross3(const double a[3], const double b[3], double out[3]) {
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, c, sizeof c);
}

static inline int fb_beam_finite3(const double a[3]) {
    return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* A section within the range table (beam_section.c). */
int fb_beam_section_valid(const fbBeamSection* s);

/* Checks a section's fields against the range table; on failure writes
 * "prefix.EA = 0: must be in (0, inf) N" (prefix "zones[2]", "column"; msg may be NULL)
 * (beam_section.c). */
fbStatus fb_beam_section_check(const fbBeamSection* s, const char* prefix, char* msg,
                               size_t msg_size);

/* A node index of the model; a symmetric 6x6 matrix (to SYMMETRY_TOL relative) (beam.c). */
int fb_beam_node_valid(const fbBeam* beam, int node);
int fb_beam_sym36_valid(const double a[36]);

/* The element matrices in the local frame, the map of element e's 12 dofs to the global frame at
 * its nodes' roots, and the map S of a node's 6 dofs from its root's (beam_element.c). */
void fb_beam_element_stiffness(const fbBeamSection* s, double L, double k[144]);
void fb_beam_element_mass(const fbBeamSection* s, double L, double mm[144]);
void fb_beam_element_map(const fbBeam* beam, int e, double G[144]);
void fb_beam_root_map(const fbBeam* beam, int node, double S[36]);

/* Adds the m x m block a (row-major) at the reduced dofs idx (-1: held) of a band (beam_band.c). */
void fb_beam_band_scatter(fbBeamBand* band, const double* a, int m, const int* idx);

#endif
