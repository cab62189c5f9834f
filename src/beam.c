/* Beam finite elements in band storage, their modes, and the floating-bridge builder (engine: no
 * files, no printing). docs/theory.md, "Bridge girder finite elements", gives the equations.
 *
 * Rigid links are master-slave constraints. A node s linked to an independent node m moves as
 * u_s = u_m + theta_m x d = u_m - [d]x theta_m, theta_s = theta_m, d = x_s - x_m, i.e.
 * q_s = S(d) q_m with S(d) = [[I, -[d]x], [0, I]]; everything given at s (element ends, springs,
 * masses, blocks, loads) reaches m through S(d) (matrices S^T X S, loads S^T f).
 *
 * LAPACK is called through its Fortran interface with the hidden lengths of the character
 * arguments passed explicitly (gfortran's convention: one size_t per character argument, at the
 * end), so that no LAPACKE is needed.
 */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/beam.h>

#include "internal.h"
#include "range.h"

/* LAPACK (Fortran) routines used here. */
extern void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab,
                    int* info, size_t uplo_len);
extern void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs,
                    const double* ab, const int* ldab, double* b, const int* ldb, int* info,
                    size_t uplo_len);
extern void dsbgvx_(const char* jobz, const char* range, const char* uplo, const int* n,
                    const int* ka, const int* kb, double* ab, const int* ldab, double* bb,
                    const int* ldbb, double* q, const int* ldq, const double* vl, const double* vu,
                    const int* il, const int* iu, const double* abstol, int* m, double* w,
                    double* z, const int* ldz, double* work, int* iwork, int* ifail, int* info,
                    size_t jobz_len, size_t range_len, size_t uplo_len);
extern double dlamch_(const char* cmach, size_t cmach_len);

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

/* ---------------------------------------------------------------------------------------------
 * Small vector helpers.
 */

static double dot3(const double a[3], const double b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3]) {
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, c, sizeof c);
}

static int finite3(const double a[3]) {
    return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

/* ---------------------------------------------------------------------------------------------
 * Sections.
 */

/* One flat plate of a thin-walled section: from (y0, z0) to (y1, z1) [m], thickness t [m] for
 * stiffness (stiffeners smeared in) and ts [m] for shear (the plate alone). */
typedef struct Plate {
    double y0, z0, y1, z1, t, ts;
} Plate;

/* Properties of a thin-walled closed section made of plates, z from an arbitrary datum:
 * area, centroid, second moments about the centroidal axes, the polar mass moment of the
 * plates (density rho) about the centroid and the shear areas along y and z. Thin-wall
 * approximation: each plate's own bending about its mid-line is neglected. */
static void thin_section(const Plate* p, int count, double rho, double* area, double* zc,
                         double* Iy, double* Iz, double* polar, double* Asy, double* Asz) {
    /* Area and centroid (the sections here are symmetric about y = 0). */
    double A = 0.0, Sz = 0.0;
    for (int i = 0; i < count; ++i) {
        double l = hypot(p[i].y1 - p[i].y0, p[i].z1 - p[i].z0);
        A += p[i].t * l;
        Sz += p[i].t * l * 0.5 * (p[i].z0 + p[i].z1);
    }
    double c = Sz / A;

    /* Second moments of a straight segment: integral of s^2 over it is l (a^2 + ab + b^2) / 3. */
    double iy = 0.0, iz = 0.0;
    for (int i = 0; i < count; ++i) {
        double l = hypot(p[i].y1 - p[i].y0, p[i].z1 - p[i].z0);
        double za = p[i].z0 - c, zb = p[i].z1 - c;
        double ya = p[i].y0, yb = p[i].y1;
        iy += p[i].t * l * (za * za + za * zb + zb * zb) / 3.0;
        iz += p[i].t * l * (ya * ya + ya * yb + yb * yb) / 3.0;
    }
    /* Shear areas: each plate carries shear along a direction by its projection on it,
     * A_s = sum ts l (d/l)^2 (webs for vertical shear, flanges for horizontal). */
    double asy = 0.0, asz = 0.0;
    for (int i = 0; i < count; ++i) {
        double dy = p[i].y1 - p[i].y0, dz = p[i].z1 - p[i].z0, l = hypot(dy, dz);
        asy += p[i].ts * dy * dy / l;
        asz += p[i].ts * dz * dz / l;
    }
    *Asy = asy;
    *Asz = asz;
    *area = A;
    *zc = c;
    *Iy = iy;
    *Iz = iz;
    *polar = rho * (iy + iz);
}

/* Bredt's torsion constant of a single closed cell: J = 4 A_m^2 / (sum l / ts), the cell being
 * the polygon of the plates' mid-lines (given in order round the cell). */
static double bredt(const Plate* p, int count) {
    double area2 = 0.0, path = 0.0;
    for (int i = 0; i < count; ++i) {
        area2 += p[i].y0 * p[i].z1 - p[i].y1 * p[i].z0;
        path += hypot(p[i].y1 - p[i].y0, p[i].z1 - p[i].z0) / p[i].ts;
    }
    double Am = 0.5 * fabs(area2);
    return 4.0 * Am * Am / path;
}

/* Steel: E [Pa], G [Pa], density [kg/m^3]. */
#define STEEL_E 210e9
#define STEEL_G 81e9
#define STEEL_RHO 7850.0

fbBeamSection fb_beam_section_girder(void) {
    /* The Bjornafjorden box girder (estimates, docs/theory.md "The default bridge"): deck 31.0 m
     * wide (four lanes, a footway and cycle path, barriers), bottom 25.0 m, depth 4.0 m between
     * plate mid-lines, so the inclined side webs run 3.0 m in and 4.0 m down (5.0 m long).
     * Deck plate 14 mm with trapezoidal troughs smeared in as 6 mm more (20 mm for axial and
     * bending stiffness, 14 mm for shear); bottom plate 12 mm + 4 mm; side webs 14 mm; two inner
     * longitudinal webs 12 mm at y = +-6 m (bending and mass only: Bredt's single cell
     * neglects the small shear flow they carry in pure torsion). */
    const double h = 4.0;
    const Plate cell[4] = {
        {-15.5, h, 15.5, h, 0.020, 0.014},     /* deck, from -y to +y */
        {15.5, h, 12.5, 0.0, 0.014, 0.014},    /* +y side web, downwards */
        {12.5, 0.0, -12.5, 0.0, 0.016, 0.012}, /* bottom, from +y to -y */
        {-12.5, 0.0, -15.5, h, 0.014, 0.014},  /* -y side web, upwards */
    };
    Plate all[6];
    memcpy(all, cell, sizeof cell);
    all[4] = (Plate){6.0, 0.0, 6.0, h, 0.012, 0.012};
    all[5] = (Plate){-6.0, 0.0, -6.0, h, 0.012, 0.012};
    double A, zc, Iy, Iz, Ip, Asy, Asz;
    thin_section(all, 6, STEEL_RHO, &A, &zc, &Iy, &Iz, &Ip, &Asy, &Asz);
    double J = bredt(cell, 4);

    /* Mass per metre: the plates, 15 % more for diaphragms (every 4 m), cross-frames, welds and
     * paint; asphalt surfacing 70 mm x 23.0 m at 2400 kg/m^3 on the deck; barriers, railings,
     * lighting and cables 2 x 400 kg/m at the deck edges (y = +-15 m). */
    const double extra = 1.15;
    const double surf = 0.070 * 23.0 * 2400.0, edge = 400.0, yedge = 15.0;
    const double zdeck = h - zc; /* deck height above the centroid */
    fbBeamSection s;
    s.EA = STEEL_E * A;
    s.EIy = STEEL_E * Iy;
    s.EIz = STEEL_E * Iz;
    s.GJ = STEEL_G * J;
    s.GAy = STEEL_G * Asy;
    s.GAz = STEEL_G * Asz;
    s.mass = extra * STEEL_RHO * A + surf + 2.0 * edge;
    s.polar = extra * Ip + surf * (23.0 * 23.0 / 12.0 + zdeck * zdeck) +
              2.0 * edge * (yedge * yedge + zdeck * zdeck);
    return s;
}

fbBeamSection fb_beam_section_column(void) {
    /* A steel box column 6.0 m x 6.0 m between wall mid-lines with 30 mm walls; 20 % more mass
     * for ring stiffeners, diaphragms and the connections (estimate, docs/theory.md). */
    const double b = 3.0;
    const Plate cell[4] = {
        {-b, b, b, b, 0.030, 0.030},
        {b, b, b, -b, 0.030, 0.030},
        {b, -b, -b, -b, 0.030, 0.030},
        {-b, -b, -b, b, 0.030, 0.030},
    };
    double A, zc, Iy, Iz, Ip, Asy, Asz;
    thin_section(cell, 4, STEEL_RHO, &A, &zc, &Iy, &Iz, &Ip, &Asy, &Asz);
    fbBeamSection s;
    s.EA = STEEL_E * A;
    s.EIy = STEEL_E * Iy;
    s.EIz = STEEL_E * Iz;
    s.GJ = STEEL_G * bredt(cell, 4);
    s.GAy = STEEL_G * Asy;
    s.GAz = STEEL_G * Asz;
    s.mass = 1.2 * STEEL_RHO * A;
    s.polar = 1.2 * Ip;
    return s;
}

/* Checks a section's fields against the range table; on failure writes
 * "prefix.EA = 0: must be in (0, inf) N" (prefix "zones[2]", "column"; msg may be NULL). */
static fbStatus section_check(const fbBeamSection* s, const char* prefix, char* msg,
                              size_t msg_size) {
    const fbRange stiffness = FB_RANGE_SECTION_STIFFNESS, shear = FB_RANGE_SECTION_SHEAR,
                  mass = FB_RANGE_SECTION_MASS;
    const struct {
        const char* name;
        double value;
        const fbRange* range;
        const char* unit;
    } fields[] = {{"EA", s->EA, &stiffness, "N"},       {"EIy", s->EIy, &stiffness, "N m^2"},
                  {"EIz", s->EIz, &stiffness, "N m^2"}, {"GJ", s->GJ, &stiffness, "N m^2"},
                  {"mass", s->mass, &mass, "kg/m"},     {"polar", s->polar, &mass, "kg m^2/m"},
                  {"GAy", s->GAy, &shear, "N"},         {"GAz", s->GAz, &shear, "N"}};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; ++i) {
        if (isfinite(fields[i].value) && fb_range_contains(fields[i].value, *fields[i].range)) {
            continue;
        }
        char name[64];
        snprintf(name, sizeof name, "%s%s%s", prefix, prefix[0] ? "." : "", fields[i].name);
        return fb_range_check(name, fields[i].value, *fields[i].range, fields[i].unit, msg,
                              msg_size);
    }
    return FB_OK;
}

static int section_ok(const fbBeamSection* s) {
    return section_check(s, "", NULL, 0) == FB_OK;
}

const char* fb_beam_direction_str(fbBeamDirection direction) {
    switch (direction) {
        case FB_BEAM_VERTICAL:
            return "vertical";
        case FB_BEAM_HORIZONTAL:
            return "horizontal";
        case FB_BEAM_TORSION:
            return "torsion";
    }
    return "unknown";
}

/* ---------------------------------------------------------------------------------------------
 * Building.
 */

fbStatus fb_beam_create(fbBeam** out) {
    assert(out != NULL);
    *out = calloc(1, sizeof **out);
    return *out != NULL ? FB_OK : FB_ERR_NOMEM;
}

void fb_beam_destroy(fbBeam* beam) {
    if (beam == NULL) {
        return;
    }
    free(beam->x);
    free(beam->master);
    free(beam->held);
    free(beam->axis);
    free(beam->has_axis);
    free(beam->spring);
    free(beam->mass);
    free(beam->has_extra);
    free(beam->en);
    free(beam->sec);
    free(beam->R);
    free(beam->len);
    free(beam->root);
    free(beam->dof);
    free(beam->K.ab);
    free(beam->M.ab);
    free(beam);
}

/* Grows an array to `count` items of `size` bytes; the new part is zeroed. */
static int grow(void** p, size_t old_count, size_t count, size_t size) {
    void* q = realloc(*p, count * size);
    if (q == NULL) {
        return 0;
    }
    memset((char*)q + old_count * size, 0, (count - old_count) * size);
    *p = q;
    return 1;
}

int fb_beam_add_node(fbBeam* beam, const double x[3]) {
    assert(beam != NULL && x != NULL);
    if (beam->finished || !finite3(x)) {
        return FB_ERR_INVALID;
    }

    /* Grow every per-node array together. */
    if (beam->node_count == beam->node_cap) {
        size_t o = (size_t)beam->node_cap, c = o ? 2 * o : 64;
        if (!grow((void**)&beam->x, 3 * o, 3 * c, sizeof(double)) ||
            !grow((void**)&beam->master, o, c, sizeof(int)) ||
            !grow((void**)&beam->held, 6 * o, 6 * c, 1) ||
            !grow((void**)&beam->axis, 3 * o, 3 * c, sizeof(double)) ||
            !grow((void**)&beam->has_axis, o, c, 1) ||
            !grow((void**)&beam->spring, 36 * o, 36 * c, sizeof(double)) ||
            !grow((void**)&beam->mass, 36 * o, 36 * c, sizeof(double)) ||
            !grow((void**)&beam->has_extra, o, c, 1)) {
            return FB_ERR_NOMEM;
        }
        beam->node_cap = (int)c;
    }
    int i = beam->node_count++;
    memcpy(beam->x + 3 * i, x, 3 * sizeof(double));
    beam->master[i] = -1;
    return i;
}

/* The local axes of an element from its end positions and a reference direction: rows x', y',
 * z' of R. Returns 0 when ref is (nearly) parallel to the axis or the ends coincide. */
static int element_axes(const double a[3], const double b[3], const double ref[3], double R[9],
                        double* length) {
    double ex[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double L = sqrt(dot3(ex, ex));
    double rn = sqrt(dot3(ref, ref));
    if (!(L > 0) || !(rn > 0) || !isfinite(rn)) {
        return 0;
    }
    for (int k = 0; k < 3; ++k) {
        ex[k] /= L;
    }

    /* z' is the part of ref normal to x'; y' = z' x x' completes a right-handed frame. */
    double c = dot3(ref, ex) / rn;
    if (fabs(c) > 1.0 - 1e-9) {
        return 0;
    }
    double ez[3];
    for (int k = 0; k < 3; ++k) {
        ez[k] = ref[k] / rn - c * ex[k];
    }
    double zn = sqrt(dot3(ez, ez));
    for (int k = 0; k < 3; ++k) {
        ez[k] /= zn;
    }
    double ey[3];
    cross3(ez, ex, ey);
    memcpy(R, ex, sizeof ex);
    memcpy(R + 3, ey, sizeof ey);
    memcpy(R + 6, ez, sizeof ez);
    *length = L;
    return 1;
}

int fb_beam_add_element(fbBeam* beam, int n1, int n2, const fbBeamSection* section,
                        const double ref[3]) {
    assert(beam != NULL && section != NULL && ref != NULL);
    if (beam->finished || n1 < 0 || n2 < 0 || n1 >= beam->node_count || n2 >= beam->node_count ||
        n1 == n2 || !section_ok(section)) {
        return FB_ERR_INVALID;
    }
    double R[9], L;
    if (!element_axes(beam->x + 3 * n1, beam->x + 3 * n2, ref, R, &L)) {
        return FB_ERR_INVALID;
    }

    /* Grow the per-element arrays together. */
    if (beam->elem_count == beam->elem_cap) {
        size_t o = (size_t)beam->elem_cap, c = o ? 2 * o : 64;
        if (!grow((void**)&beam->en, 2 * o, 2 * c, sizeof(int)) ||
            !grow((void**)&beam->sec, o, c, sizeof(fbBeamSection)) ||
            !grow((void**)&beam->R, 9 * o, 9 * c, sizeof(double)) ||
            !grow((void**)&beam->len, o, c, sizeof(double))) {
            return FB_ERR_NOMEM;
        }
        beam->elem_cap = (int)c;
    }
    int e = beam->elem_count++;
    beam->en[2 * e] = n1;
    beam->en[2 * e + 1] = n2;
    beam->sec[e] = *section;
    memcpy(beam->R + 9 * e, R, sizeof R);
    beam->len[e] = L;
    return e;
}

static int node_ok(const fbBeam* beam, int node) {
    return node >= 0 && node < beam->node_count;
}

fbStatus fb_beam_add_rigid_link(fbBeam* beam, int master, int slave) {
    assert(beam != NULL);
    if (beam->finished || !node_ok(beam, master) || !node_ok(beam, slave) || master == slave ||
        beam->master[slave] >= 0) {
        return FB_ERR_INVALID;
    }
    for (int k = 0; k < 6; ++k) {
        if (beam->held[6 * slave + k]) {
            return FB_ERR_INVALID;
        }
    }

    /* Refuse a cycle: following the masters from `master` must not reach `slave`. */
    for (int m = master, steps = 0; m >= 0; m = beam->master[m], ++steps) {
        if (m == slave || steps > beam->node_count) {
            return FB_ERR_INVALID;
        }
    }
    beam->master[slave] = master;
    return FB_OK;
}

/* Checks a 6x6 matrix for finite, symmetric entries. */
static int sym36_ok(const double a[36]) {
    double big = 0.0;
    for (int i = 0; i < 36; ++i) {
        if (!isfinite(a[i])) {
            return 0;
        }
        big = fmax(big, fabs(a[i]));
    }
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < i; ++j) {
            if (fabs(a[6 * i + j] - a[6 * j + i]) > SYMMETRY_TOL * big) {
                return 0;
            }
        }
    }
    return 1;
}

fbStatus fb_beam_add_spring(fbBeam* beam, int node, const double k[36]) {
    assert(beam != NULL && k != NULL);
    if (beam->finished || !node_ok(beam, node) || !sym36_ok(k)) {
        return FB_ERR_INVALID;
    }
    for (int i = 0; i < 36; ++i) {
        beam->spring[36 * node + i] += k[i];
    }
    beam->has_extra[node] = 1;
    return FB_OK;
}

fbStatus fb_beam_add_mass(fbBeam* beam, int node, const double m[36]) {
    assert(beam != NULL && m != NULL);
    if (beam->finished || !node_ok(beam, node) || !sym36_ok(m)) {
        return FB_ERR_INVALID;
    }
    for (int i = 0; i < 36; ++i) {
        beam->mass[36 * node + i] += m[i];
    }
    beam->has_extra[node] = 1;
    return FB_OK;
}

fbStatus fb_beam_hold(fbBeam* beam, int node, const int held[6]) {
    assert(beam != NULL && held != NULL);
    if (beam->finished || !node_ok(beam, node) || beam->master[node] >= 0) {
        return FB_ERR_INVALID;
    }
    for (int k = 0; k < 6; ++k) {
        if (held[k]) {
            beam->held[6 * node + k] = 1;
        }
    }
    return FB_OK;
}

fbStatus fb_beam_set_axis(fbBeam* beam, int node, const double axis[3]) {
    assert(beam != NULL && axis != NULL);
    double h = hypot(axis[0], axis[1]);
    if (beam->finished || !node_ok(beam, node) || !(h > 0) || !isfinite(h)) {
        return FB_ERR_INVALID;
    }
    beam->axis[3 * node] = axis[0] / h;
    beam->axis[3 * node + 1] = axis[1] / h;
    beam->axis[3 * node + 2] = 0.0;
    beam->has_axis[node] = 1;
    return FB_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Element matrices (local frame, dofs per node u, v, w, rx, ry, rz).
 */

/* Local stiffness of a 2-node beam (12 x 12, row-major): Euler-Bernoulli, with Timoshenko's
 * shear flexibility through phi = 12 EI / (GA L^2) when GA > 0 (Przemieniecki 1968). */
static void element_stiffness(const fbBeamSection* s, double L, double k[144]) {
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
static void element_mass(const fbBeamSection* s, double L, double mm[144]) {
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
static void element_map(const fbBeam* beam, int e, double G[144]) {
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

/* out = G^T A G for 12 x 12 matrices (work: 144 doubles). */
static void congruence12(const double G[144], const double A[144], double out[144],
                         double work[144]) {
    for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 12; ++j) {
            double v = 0.0;
            for (int k = 0; k < 12; ++k) {
                v += A[12 * i + k] * G[12 * k + j];
            }
            work[12 * i + j] = v;
        }
    }
    for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 12; ++j) {
            double v = 0.0;
            for (int k = 0; k < 12; ++k) {
                v += G[12 * k + i] * work[12 * k + j];
            }
            out[12 * i + j] = v;
        }
    }
}

/* The rigid map S(d) (6 x 6, row-major) of a node onto its root. */
static void node_map(const fbBeam* beam, int node, double S[36]) {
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

/* ---------------------------------------------------------------------------------------------
 * Bands.
 */

/* Adds a dense symmetric block (size m, row-major, lower triangle used) whose rows map to reduced
 * dofs idx[] (-1: dropped) into a band. */
static void band_scatter(fbBeamBand* band, const double* a, int m, const int* idx) {
    int ld = band->kd + 1;
    for (int p = 0; p < m; ++p) {
        int gi = idx[p];
        if (gi < 0) {
            continue;
        }
        for (int q = 0; q < m; ++q) {
            int gj = idx[q];
            if (gj < 0 || gj > gi) {
                continue;
            }
            /* (p, q) and (q, p) both land on the diagonal when gi == gj; elsewhere only the
             * pair with gi > gj is stored. Read the lower triangle of the block only. */
            double v = p >= q ? a[m * p + q] : a[m * q + p];
            assert(gi - gj <= band->kd);
            band->ab[(gi - gj) + (size_t)ld * gj] += v;
        }
    }
}

fbStatus fb_beam_band_create(const fbBeam* beam, fbBeamBand** out) {
    assert(beam != NULL && out != NULL && beam->finished);
    fbBeamBand* b = calloc(1, sizeof *b);
    if (b == NULL) {
        return FB_ERR_NOMEM;
    }
    b->n = beam->n;
    b->kd = beam->kd;
    b->ab = calloc((size_t)(b->kd + 1) * (size_t)b->n, sizeof(double));
    if (b->ab == NULL) {
        free(b);
        return FB_ERR_NOMEM;
    }
    *out = b;
    return FB_OK;
}

void fb_beam_band_destroy(fbBeamBand* band) {
    if (band == NULL) {
        return;
    }
    free(band->ab);
    free(band);
}

void fb_beam_band_combine(fbBeamBand* out, double a, const fbBeamBand* A, double b,
                          const fbBeamBand* B, double c, const fbBeamBand* C) {
    assert(out != NULL && A != NULL);
    assert(A->n == out->n && A->kd == out->kd && !A->factored);
    assert(B == NULL || (B->n == out->n && B->kd == out->kd && !B->factored));
    assert(C == NULL || (C->n == out->n && C->kd == out->kd && !C->factored));
    size_t count = (size_t)(out->kd + 1) * (size_t)out->n;
    for (size_t i = 0; i < count; ++i) {
        double v = a * A->ab[i];
        if (B != NULL) {
            v += b * B->ab[i];
        }
        if (C != NULL) {
            v += c * C->ab[i];
        }
        out->ab[i] = v;
    }
    out->factored = 0;
}

void fb_beam_band_add_block(const fbBeam* beam, fbBeamBand* band, int node,
                            const double block[36]) {
    assert(beam != NULL && band != NULL && block != NULL && beam->finished);
    assert(node_ok(beam, node) && !band->factored);
    assert(band->n == beam->n && band->kd == beam->kd);

    /* Carry the block to the root (S^T X S, X symmetric from its lower triangle). */
    double S[36], X[36], W[36], Y[36];
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            X[6 * i + j] = i >= j ? block[6 * i + j] : block[6 * j + i];
        }
    }
    node_map(beam, node, S);
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            double v = 0.0;
            for (int k = 0; k < 6; ++k) {
                v += X[6 * i + k] * S[6 * k + j];
            }
            W[6 * i + j] = v;
        }
    }
    for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
            double v = 0.0;
            for (int k = 0; k < 6; ++k) {
                v += S[6 * k + i] * W[6 * k + j];
            }
            Y[6 * i + j] = v;
        }
    }
    band_scatter(band, Y, 6, beam->dof + 6 * beam->root[node]);
}

void fb_beam_band_multiply(const fbBeamBand* A, const double* x, double* y) {
    assert(A != NULL && x != NULL && y != NULL && x != y && !A->factored);
    int n = A->n, kd = A->kd, ld = kd + 1;
    memset(y, 0, (size_t)n * sizeof(double));

    /* Column j holds A(j..j+kd, j): the diagonal once, the rest for both triangles. */
    for (int j = 0; j < n; ++j) {
        const double* col = A->ab + (size_t)ld * j;
        double xj = x[j], acc = col[0] * xj;
        int last = j + kd < n - 1 ? j + kd : n - 1;
        for (int i = j + 1; i <= last; ++i) {
            double a = col[i - j];
            y[i] += a * xj;
            acc += a * x[i];
        }
        y[j] += acc;
    }
}

fbStatus fb_beam_band_factor(fbBeamBand* A) {
    assert(A != NULL && !A->factored);
    int ld = A->kd + 1, info = 0;
    dpbtrf_("L", &A->n, &A->kd, A->ab, &ld, &info, 1);
    if (info != 0) {
        return FB_ERR_NUMERIC;
    }
    A->factored = 1;
    return FB_OK;
}

fbStatus fb_beam_band_solve(const fbBeamBand* A, double* b, int nrhs) {
    assert(A != NULL && b != NULL && nrhs >= 0);
    if (!A->factored) {
        return FB_ERR_INVALID;
    }
    int ld = A->kd + 1, info = 0;
    dpbtrs_("L", &A->n, &A->kd, &nrhs, A->ab, &ld, b, &A->n, &info, 1);
    return info == 0 ? FB_OK : FB_ERR_NUMERIC;
}

/* ---- Bands for fast products and solves ---------------------------------------------------- */

struct fbBeamBandDiag {
    int n, kd;
    double* dg; /* (kd + 1) x n: dg[d n + j] = A(j + d, j), zero past the end */
};

fbStatus fb_beam_band_diag_create(const fbBeamBand* A, fbBeamBandDiag** out) {
    assert(A != NULL && out != NULL && !A->factored);
    *out = NULL;
    fbBeamBandDiag* D = calloc(1, sizeof *D);
    if (D == NULL) {
        return FB_ERR_NOMEM;
    }
    D->n = A->n;
    D->kd = A->kd;
    D->dg = calloc((size_t)(A->kd + 1) * (size_t)A->n, sizeof(double));
    if (D->dg == NULL) {
        free(D);
        return FB_ERR_NOMEM;
    }
    const int ld = A->kd + 1;
    for (int j = 0; j < A->n; ++j) {
        for (int d = 0; d <= A->kd && j + d < A->n; ++d) {
            D->dg[(size_t)d * (size_t)A->n + (size_t)j] = A->ab[d + (size_t)ld * (size_t)j];
        }
    }
    *out = D;
    return FB_OK;
}

void fb_beam_band_diag_destroy(fbBeamBandDiag* D) {
    if (D == NULL) {
        return;
    }
    free(D->dg);
    free(D);
}

/* Row i of D x in fb_beam_band_multiply's order: the terms left of the diagonal from the
 * farthest in (summed from zero), then the diagonal and the terms right of it, then the two. */
static double diag_row(const fbBeamBandDiag* D, const double* x, int i) {
    const int n = D->n, kd = D->kd;
    double left = 0.0;
    for (int d = i < kd ? i : kd; d >= 1; --d) {
        left += D->dg[(size_t)d * (size_t)n + (size_t)(i - d)] * x[i - d];
    }
    double right = D->dg[i] * x[i];
    for (int d = 1; d <= kd && i + d < n; ++d) {
        right += D->dg[(size_t)d * (size_t)n + (size_t)i] * x[i + d];
    }
    return left + right;
}

/* Rows i0..i0+7 of D x (all of whose terms exist), each in diag_row's order, the block's eight
 * sums of each side held in registers: with GCC or Clang in two 4-wide vectors (element-wise
 * multiplies and adds, the same operations as scalar code; built for AVX2 too where the
 * compiler and the C library choose between clones at load time), else scalar. */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
#define FB_DIAG_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FB_DIAG_CLONES
#endif
#if defined(__GNUC__)
typedef double fbV4 __attribute__((vector_size(32)));
FB_DIAG_CLONES static void diag_block(const fbBeamBandDiag* D, const double* x, double* y, int i0) {
    const int n = D->n, kd = D->kd;
    fbV4 l[2] = {{0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}}, r[2], a, b;
    for (int h = 0; h < 2; ++h) {
        memcpy(&a, D->dg + i0 + 4 * h, sizeof a);
        memcpy(&b, x + i0 + 4 * h, sizeof b);
        r[h] = a * b;
    }
    for (int d = kd; d >= 1; --d) {
        const double* dd = D->dg + (size_t)d * (size_t)n + (size_t)(i0 - d);
        for (int h = 0; h < 2; ++h) {
            memcpy(&a, dd + 4 * h, sizeof a);
            memcpy(&b, x + i0 - d + 4 * h, sizeof b);
            l[h] += a * b;
        }
    }
    for (int d = 1; d <= kd; ++d) {
        const double* dd = D->dg + (size_t)d * (size_t)n + (size_t)i0;
        for (int h = 0; h < 2; ++h) {
            memcpy(&a, dd + 4 * h, sizeof a);
            memcpy(&b, x + i0 + d + 4 * h, sizeof b);
            r[h] += a * b;
        }
    }
    for (int h = 0; h < 2; ++h) {
        l[h] += r[h];
        memcpy(y + i0 + 4 * h, &l[h], sizeof l[h]);
    }
}
#else
static void diag_block(const fbBeamBandDiag* D, const double* x, double* y, int i0) {
    for (int i = i0; i < i0 + 8; ++i) {
        y[i] = diag_row(D, x, i);
    }
}
#endif

void fb_beam_band_diag_multiply(const fbBeamBandDiag* D, const double* x, double* y) {
    assert(D != NULL && x != NULL && y != NULL && x != y);
    const int n = D->n, kd = D->kd;
    const int lo = kd < n ? kd : n, hi = n - kd > lo ? n - kd : lo;
    const int full = lo + (hi - lo) / 8 * 8;

    /* The rows near the ends, where a diagonal runs out, and those past the last full block,
     * one at a time; the rows between eight at a time. */
    for (int i = 0; i < lo; ++i) {
        y[i] = diag_row(D, x, i);
    }
    for (int i = lo; i < full; i += 8) {
        diag_block(D, x, y, i);
    }
    for (int i = full; i < n; ++i) {
        y[i] = diag_row(D, x, i);
    }
}

struct fbBeamBandLdl {
    int n, kd;
    double* col;  /* kd x n: col[kd j + d - 1] = L1(j + d, j), zero past the end */
    double* row;  /* kd x n: row[kd i + d - 1] = L1(i, i - d), zero before the start */
    double* dinv; /* n: 1 / D */
};

fbStatus fb_beam_band_ldl_create(const fbBeamBand* L, fbBeamBandLdl** out) {
    assert(L != NULL && out != NULL);
    *out = NULL;
    if (!L->factored) {
        return FB_ERR_INVALID;
    }
    fbBeamBandLdl* F = calloc(1, sizeof *F);
    if (F == NULL) {
        return FB_ERR_NOMEM;
    }
    F->n = L->n;
    F->kd = L->kd;
    const size_t count = (size_t)(L->kd > 0 ? L->kd : 1) * (size_t)L->n;
    F->col = calloc(count, sizeof(double));
    F->row = calloc(count, sizeof(double));
    F->dinv = calloc((size_t)L->n, sizeof(double));
    if (F->col == NULL || F->row == NULL || F->dinv == NULL) {
        fb_beam_band_ldl_destroy(F);
        return FB_ERR_NOMEM;
    }
    fb_beam_band_ldl_set(F, L);
    *out = F;
    return FB_OK;
}

void fb_beam_band_ldl_set(fbBeamBandLdl* F, const fbBeamBand* L) {
    assert(F != NULL && L != NULL && L->factored && L->n == F->n && L->kd == F->kd);
    const int n = F->n, kd = F->kd, ld = kd + 1;
    for (int j = 0; j < n; ++j) {
        const double* c = L->ab + (size_t)ld * (size_t)j;
        const double r = 1.0 / c[0];
        F->dinv[j] = r * r;
        for (int d = 1; d <= kd && j + d < n; ++d) {
            double l1 = c[d] * r;
            F->col[(size_t)kd * (size_t)j + (size_t)(d - 1)] = l1;
            F->row[(size_t)kd * (size_t)(j + d) + (size_t)(d - 1)] = l1;
        }
    }
}

void fb_beam_band_ldl_destroy(fbBeamBandLdl* F) {
    if (F == NULL) {
        return;
    }
    free(F->col);
    free(F->row);
    free(F->dinv);
    free(F);
}

/* The far part of row i of a sweep, sum_{d = 3..m} a[d - 1] x[-d s] (s = 1 forward, -1
 * backward), from the farthest in, in two partial sums. */
static double ldl_far(const double* a, const double* x, int m, int s) {
    double s0 = 0.0, s1 = 0.0;
    int d = m;
    for (; d >= 4; d -= 2) {
        s0 += a[d - 1] * x[-d * s];
        s1 += a[d - 2] * x[-(d - 1) * s];
    }
    if (d == 3) {
        s0 += a[2] * x[-3 * s];
    }
    return s0 + s1;
}

void fb_beam_band_ldl_solve(const fbBeamBandLdl* F, double* b) {
    assert(F != NULL && b != NULL);
    const int n = F->n, kd = F->kd;

    /* L1 z = b by rows, each from the finished ones above it, the nearest two terms last and
     * taken from registers: the chain from one row to the next is one multiply and one
     * subtract (no load waiting on the store just made). */
    double z1 = 0.0, z2 = 0.0; /* the last two rows' results */
    for (int i = 0; i < n; ++i) {
        const double* r = F->row + (size_t)kd * (size_t)i;
        const int m = kd < i ? kd : i;
        double t = b[i] - ldl_far(r, b + i, m, 1);
        t = m >= 2 ? t - r[1] * z2 : t;
        t = m >= 1 ? t - r[0] * z1 : t;
        b[i] = t;
        z2 = z1;
        z1 = t;
    }

    /* L1^T x = D^-1 z by the columns of L1, from the last row up, the same way. */
    z1 = z2 = 0.0;
    for (int j = n - 1; j >= 0; --j) {
        const double* c = F->col + (size_t)kd * (size_t)j;
        const int m = kd < n - 1 - j ? kd : n - 1 - j;
        double t = b[j] * F->dinv[j] - ldl_far(c, b + j, m, -1);
        t = m >= 2 ? t - c[1] * z2 : t;
        t = m >= 1 ? t - c[0] * z1 : t;
        b[j] = t;
        z2 = z1;
        z1 = t;
    }
}

void fb_beam_rayleigh(double w1, double z1, double w2, double z2, double* a, double* b) {
    assert(a != NULL && b != NULL && w1 > 0 && w2 > w1);
    /* zeta(w) = a / (2 w) + b w / 2 at two frequencies: a 2x2 linear system. */
    double d = w2 * w2 - w1 * w1;
    *a = 2.0 * w1 * w2 * (z1 * w2 - z2 * w1) / d;
    *b = 2.0 * (z2 * w2 - z1 * w1) / d;
}

/* ---------------------------------------------------------------------------------------------
 * Finishing: roots, numbering (reverse Cuthill-McKee), assembly.
 */

/* Reverse Cuthill-McKee order of the n graph vertices with adjacency (off, adj); vertices with
 * keep[v] = 0 are left out. Writes the order into `order` and returns its length. Work: queue
 * and level (n ints each), seen (n bytes). */
static int rcm(int n, const int* off, const int* adj, const unsigned char* keep, int* order,
               int* queue, int* level, unsigned char* seen) {
    int count = 0;
    memset(seen, 0, (size_t)n);
    for (;;) {
        /* Start each component at a vertex of least degree ... */
        int start = -1;
        for (int v = 0; v < n; ++v) {
            if (keep[v] && !seen[v] &&
                (start < 0 || off[v + 1] - off[v] < off[start + 1] - off[start])) {
                start = v;
            }
        }
        if (start < 0) {
            break;
        }

        /* ... moved to a pseudo-peripheral vertex: the last one of a breadth-first search,
         * repeated while the eccentricity grows (George and Liu). */
        for (int pass = 0, ecc = -1; pass < 8; ++pass) {
            for (int v = 0; v < n; ++v) {
                level[v] = -1;
            }
            int head = 0, tail = 0, far = start;
            queue[tail++] = start;
            level[start] = 0;
            while (head < tail) {
                int v = queue[head++];
                if (level[v] > level[far] ||
                    (level[v] == level[far] && off[v + 1] - off[v] < off[far + 1] - off[far])) {
                    far = v;
                }
                for (int k = off[v]; k < off[v + 1]; ++k) {
                    int w = adj[k];
                    if (keep[w] && level[w] < 0) {
                        level[w] = level[v] + 1;
                        queue[tail++] = w;
                    }
                }
            }
            if (level[far] <= ecc) {
                break;
            }
            ecc = level[far];
            start = far;
        }

        /* Cuthill-McKee: breadth first, neighbours by increasing degree. */
        int head = count, tail = count;
        order[tail++] = start;
        seen[start] = 1;
        while (head < tail) {
            int v = order[head++];
            int first = tail;
            for (int k = off[v]; k < off[v + 1]; ++k) {
                int w = adj[k];
                if (keep[w] && !seen[w]) {
                    seen[w] = 1;
                    order[tail++] = w;
                }
            }
            /* Insertion sort of the new vertices by degree (few of them). */
            for (int i = first + 1; i < tail; ++i) {
                int w = order[i], dw = off[w + 1] - off[w], j = i - 1;
                while (j >= first && off[order[j] + 1] - off[order[j]] > dw) {
                    order[j + 1] = order[j];
                    --j;
                }
                order[j + 1] = w;
            }
        }
        count = tail;
    }

    /* Reverse. */
    for (int i = 0, j = count - 1; i < j; ++i, --j) {
        int t = order[i];
        order[i] = order[j];
        order[j] = t;
    }
    return count;
}

/* Resolves every node's root (its independent node). Returns 0 on a cycle. */
static int resolve_roots(fbBeam* beam) {
    for (int i = 0; i < beam->node_count; ++i) {
        int r = i, steps = 0;
        while (beam->master[r] >= 0) {
            r = beam->master[r];
            if (++steps > beam->node_count) {
                return 0;
            }
        }
        beam->root[i] = r;
    }
    return 1;
}

/* The axes used to name modes: set ones, else the horizontal projection of the joined elements,
 * else the root's, else +x. */
static void default_axes(fbBeam* beam) {
    for (int e = 0; e < beam->elem_count; ++e) {
        const double* ex = beam->R + 9 * e;
        for (int end = 0; end < 2; ++end) {
            int node = beam->en[2 * e + end];
            if (beam->has_axis[node]) {
                continue;
            }
            double* a = beam->axis + 3 * node;
            double s = a[0] * ex[0] + a[1] * ex[1] >= 0 ? 1.0 : -1.0;
            a[0] += s * ex[0];
            a[1] += s * ex[1];
        }
    }
    for (int pass = 0; pass < 2; ++pass) {
        for (int i = 0; i < beam->node_count; ++i) {
            if (beam->has_axis[i]) {
                continue;
            }
            double* a = beam->axis + 3 * i;
            double h = hypot(a[0], a[1]);
            if (h > 1e-9) {
                a[0] /= h;
                a[1] /= h;
                a[2] = 0.0;
                beam->has_axis[i] = 1;
            } else if (pass == 1) {
                const double* ra = beam->axis + 3 * beam->root[i];
                if (beam->has_axis[beam->root[i]]) {
                    memcpy(a, ra, 3 * sizeof(double));
                } else {
                    a[0] = 1.0;
                    a[1] = a[2] = 0.0;
                }
                beam->has_axis[i] = 1;
            }
        }
    }
}

fbStatus fb_beam_finish(fbBeam* beam, char* msg, size_t msg_size) {
    assert(beam != NULL);
    if (beam->finished) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "the beam model is already finished");
    }
    int nn = beam->node_count, ne = beam->elem_count;
    if (nn == 0) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "the beam model has no node");
    }
    beam->root = malloc((size_t)nn * sizeof(int));
    beam->dof = malloc((size_t)6 * nn * sizeof(int));
    int* off = calloc((size_t)nn + 1, sizeof(int));
    int* adj = malloc((size_t)(4 * ne + 1) * sizeof(int));
    int* order = malloc((size_t)nn * sizeof(int));
    int* queue = malloc((size_t)nn * sizeof(int));
    int* level = malloc((size_t)nn * sizeof(int));
    unsigned char* keep = calloc((size_t)nn, 1);
    unsigned char* seen = malloc((size_t)nn);
    fbStatus st = FB_OK;
    if (!beam->root || !beam->dof || !off || !adj || !order || !queue || !level || !keep || !seen) {
        st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory finishing the beam model");
        goto done;
    }
    if (!resolve_roots(beam)) {
        st = fb_fail(FB_ERR_INVALID, msg, msg_size, "the rigid links form a cycle");
        goto done;
    }

    /* The graph of independent nodes: an element joins its two ends' roots. */
    for (int e = 0; e < ne; ++e) {
        int a = beam->root[beam->en[2 * e]], b = beam->root[beam->en[2 * e + 1]];
        if (a != b) {
            off[a + 1]++;
            off[b + 1]++;
        }
    }
    for (int i = 0; i < nn; ++i) {
        off[i + 1] += off[i];
    }
    {
        int* fill = queue; /* as a cursor per node */
        memcpy(fill, off, (size_t)nn * sizeof(int));
        for (int e = 0; e < ne; ++e) {
            int a = beam->root[beam->en[2 * e]], b = beam->root[beam->en[2 * e + 1]];
            if (a != b) {
                adj[fill[a]++] = b;
                adj[fill[b]++] = a;
            }
        }
    }
    for (int i = 0; i < nn; ++i) {
        keep[i] = beam->master[i] < 0;
    }

    /* Number the free dofs node by node in reverse Cuthill-McKee order. */
    int count = rcm(nn, off, adj, keep, order, queue, level, seen);
    for (int i = 0; i < 6 * nn; ++i) {
        beam->dof[i] = -1;
    }
    int n = 0;
    for (int i = 0; i < count; ++i) {
        int v = order[i];
        for (int k = 0; k < 6; ++k) {
            if (!beam->held[6 * v + k]) {
                beam->dof[6 * v + k] = n++;
            }
        }
    }
    if (n == 0) {
        st = fb_fail(FB_ERR_INVALID, msg, msg_size, "the beam model has no free degree of freedom");
        goto done;
    }

    /* Half-bandwidth: the widest spread of dofs an element or a node touches. */
    int kd = 0;
    for (int e = 0; e < ne; ++e) {
        int lo = n, hi = -1;
        for (int end = 0; end < 2; ++end) {
            const int* d = beam->dof + 6 * beam->root[beam->en[2 * e + end]];
            for (int k = 0; k < 6; ++k) {
                if (d[k] >= 0) {
                    lo = d[k] < lo ? d[k] : lo;
                    hi = d[k] > hi ? d[k] : hi;
                }
            }
        }
        if (hi - lo > kd) {
            kd = hi - lo;
        }
    }
    for (int i = 0; i < nn; ++i) {
        int lo = n, hi = -1;
        for (int k = 0; k < 6; ++k) {
            int d = beam->dof[6 * beam->root[i] + k];
            if (d >= 0) {
                lo = d < lo ? d : lo;
                hi = d > hi ? d : hi;
            }
        }
        if (hi - lo > kd) {
            kd = hi - lo;
        }
    }
    beam->n = n;
    beam->kd = kd;
    beam->finished = 1;
    default_axes(beam);

    /* Allocate and assemble K and M. */
    size_t band_size = (size_t)(kd + 1) * (size_t)n;
    beam->K = (fbBeamBand){n, kd, calloc(band_size, sizeof(double)), 0};
    beam->M = (fbBeamBand){n, kd, calloc(band_size, sizeof(double)), 0};
    if (beam->K.ab == NULL || beam->M.ab == NULL) {
        st = fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the band matrices");
        goto done;
    }
    double kl[144], ml[144], G[144], out[144], work[144];
    for (int e = 0; e < ne; ++e) {
        /* Element matrices in the local frame, carried to the roots' global dofs. */
        int idx[12];
        for (int end = 0; end < 2; ++end) {
            const int* d = beam->dof + 6 * beam->root[beam->en[2 * e + end]];
            memcpy(idx + 6 * end, d, 6 * sizeof(int));
        }
        element_stiffness(beam->sec + e, beam->len[e], kl);
        element_mass(beam->sec + e, beam->len[e], ml);
        element_map(beam, e, G);
        congruence12(G, kl, out, work);
        band_scatter(&beam->K, out, 12, idx);
        congruence12(G, ml, out, work);
        band_scatter(&beam->M, out, 12, idx);
    }
    for (int i = 0; i < nn; ++i) {
        /* Nodal springs and masses. */
        if (beam->has_extra[i]) {
            fb_beam_band_add_block(beam, &beam->K, i, beam->spring + 36 * i);
            fb_beam_band_add_block(beam, &beam->M, i, beam->mass + 36 * i);
        }
    }

done:
    free(off);
    free(adj);
    free(order);
    free(queue);
    free(level);
    free(keep);
    free(seen);
    if (st != FB_OK) {
        beam->finished = 0;
        free(beam->K.ab);
        free(beam->M.ab);
        beam->K.ab = beam->M.ab = NULL;
        free(beam->root);
        free(beam->dof);
        beam->root = beam->dof = NULL;
    }
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Queries on a finished model.
 */

int fb_beam_node_count(const fbBeam* beam) {
    return beam->node_count;
}

int fb_beam_element_count(const fbBeam* beam) {
    return beam->elem_count;
}

int fb_beam_dof_count(const fbBeam* beam) {
    assert(beam->finished);
    return beam->n;
}

int fb_beam_bandwidth(const fbBeam* beam) {
    assert(beam->finished);
    return beam->kd;
}

void fb_beam_node_position(const fbBeam* beam, int node, double x[3]) {
    assert(node_ok(beam, node));
    memcpy(x, beam->x + 3 * node, 3 * sizeof(double));
}

int fb_beam_dof(const fbBeam* beam, int node, int k) {
    assert(beam->finished && node_ok(beam, node) && k >= 0 && k < 6);
    return beam->dof[6 * node + k];
}

const fbBeamBand* fb_beam_stiffness(const fbBeam* beam) {
    assert(beam->finished);
    return &beam->K;
}

const fbBeamBand* fb_beam_mass(const fbBeam* beam) {
    assert(beam->finished);
    return &beam->M;
}

void fb_beam_node_map(const fbBeam* beam, int node, int dof[6], double S[36]) {
    assert(beam != NULL && beam->finished && node_ok(beam, node));
    node_map(beam, node, S);
    memcpy(dof, beam->dof + 6 * beam->root[node], 6 * sizeof dof[0]);
}

void fb_beam_add_load(const fbBeam* beam, double* f, int node, const double load[6]) {
    assert(beam != NULL && beam->finished && f != NULL && load != NULL && node_ok(beam, node));
    double S[36];
    node_map(beam, node, S);
    const int* d = beam->dof + 6 * beam->root[node];
    for (int j = 0; j < 6; ++j) {
        if (d[j] < 0) {
            continue;
        }
        double v = 0.0;
        for (int i = 0; i < 6; ++i) {
            v += S[6 * i + j] * load[i];
        }
        f[d[j]] += v;
    }
}

void fb_beam_node_motion(const fbBeam* beam, const double* u, int node, double out[6]) {
    assert(beam != NULL && beam->finished && u != NULL && out != NULL && node_ok(beam, node));
    double q[6], S[36];
    const int* d = beam->dof + 6 * beam->root[node];
    for (int k = 0; k < 6; ++k) {
        q[k] = d[k] >= 0 ? u[d[k]] : 0.0;
    }
    node_map(beam, node, S);
    for (int i = 0; i < 6; ++i) {
        double v = 0.0;
        for (int k = 0; k < 6; ++k) {
            v += S[6 * i + k] * q[k];
        }
        out[i] = v;
    }
}

void fb_beam_element_forces(const fbBeam* beam, const double* u, int e, fbBeamForces* out) {
    assert(beam != NULL && beam->finished && u != NULL && out != NULL);
    assert(e >= 0 && e < beam->elem_count);

    /* Local end displacements: G times the roots' dofs. */
    double G[144], kl[144], q[12], ul[12], f[12];
    for (int end = 0; end < 2; ++end) {
        const int* d = beam->dof + 6 * beam->root[beam->en[2 * e + end]];
        for (int k = 0; k < 6; ++k) {
            q[6 * end + k] = d[k] >= 0 ? u[d[k]] : 0.0;
        }
    }
    element_map(beam, e, G);
    for (int i = 0; i < 12; ++i) {
        double v = 0.0;
        for (int k = 0; k < 12; ++k) {
            v += G[12 * i + k] * q[k];
        }
        ul[i] = v;
    }

    /* End forces on the element, f = k u; section forces: -f at node 1, +f at node 2. */
    element_stiffness(beam->sec + e, beam->len[e], kl);
    for (int i = 0; i < 12; ++i) {
        double v = 0.0;
        for (int k = 0; k < 12; ++k) {
            v += kl[12 * i + k] * ul[k];
        }
        f[i] = v;
    }
    for (int end = 0; end < 2; ++end) {
        double s = end == 0 ? -1.0 : 1.0;
        const double* g = f + 6 * end;
        out->N[end] = s * g[0];
        out->Vy[end] = s * g[1];
        out->Vz[end] = s * g[2];
        out->T[end] = s * g[3];
        out->My[end] = s * g[4];
        out->Mz[end] = s * g[5];
    }
}

void fb_beam_element_info(const fbBeam* beam, int e, int nodes[2], double* length, double axes[9]) {
    assert(beam != NULL && e >= 0 && e < beam->elem_count);
    if (nodes != NULL) {
        nodes[0] = beam->en[2 * e];
        nodes[1] = beam->en[2 * e + 1];
    }
    if (length != NULL) {
        *length = beam->len[e];
    }
    if (axes != NULL) {
        memcpy(axes, beam->R + 9 * e, 9 * sizeof(double));
    }
}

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
        e[FB_BEAM_TORSION] += dot3(p + 3, t) * dot3(m + 3, t);
        e[FB_BEAM_VERTICAL] += dot3(p + 3, nrm) * dot3(m + 3, nrm);
        e[FB_BEAM_HORIZONTAL] += dot3(p + 3, z) * dot3(m + 3, z);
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

/* ---------------------------------------------------------------------------------------------
 * The bridge builder.
 */

/* Default girder heights above still water: 14 m, rising over the first 1500 m to 36 m at the
 * start (the approach to the cable-stayed span; a 1.5 % grade). */
static double default_height(double s) {
    return s < 1500.0 ? 14.0 + 22.0 * (1.0 - s / 1500.0) : 14.0;
}

fbBridgeDef fb_bridge_def_default(void) {
    fbBridgeDef d;
    memset(&d, 0, sizeof d);
    d.length = 4875.0;
    d.radius = 5000.0;
    d.direction = 0.0;
    d.pontoon_count = 38;
    d.end_heights[0] = default_height(0.0);
    d.end_heights[1] = default_height(d.length);
    d.ends[0] = d.ends[1] = FB_BRIDGE_END_FIXED;
    d.elements_per_span = 4;
    d.zone_count = 1;
    d.zone_end[0] = d.length;
    d.zones[0] = fb_beam_section_girder();
    d.girder_depth = 4.0;
    d.deck_height = 3.5;
    d.rigid_columns = 1;
    d.column = fb_beam_section_column();
    d.column_elements = 2;
    return d;
}

/* Plan position (x, y) and tangent direction phi [rad] at arc length s. */
static void alignment(const fbBridgeDef* d, double s, double p[2], double* phi) {
    double phi0 = d->direction * FB_PI / 180.0;
    if (d->radius == 0.0) {
        p[0] = d->origin[0] + s * cos(phi0);
        p[1] = d->origin[1] + s * sin(phi0);
        *phi = phi0;
        return;
    }
    double R = d->radius, f = phi0 + s / R;
    p[0] = d->origin[0] + R * (sin(f) - sin(phi0));
    p[1] = d->origin[1] - R * (cos(f) - cos(phi0));
    *phi = f;
}

void fb_bridge_destroy(fbBridge* bridge) {
    if (bridge == NULL) {
        return;
    }
    fb_beam_destroy(bridge->beam);
    free(bridge->pontoons);
    free(bridge->girder_station);
    free(bridge);
}

/* Checks a bridge definition; fills the stations and heights used (equal spacing and the
 * default profile when given as zeros). */
static fbStatus bridge_check(const fbBridgeDef* d, double* station, double* height, char* msg,
                             size_t msg_size) {
    int P = d->pontoon_count;
    if (fb_range_check("length", d->length, (fbRange)FB_RANGE_BRIDGE_LENGTH, "m", msg, msg_size) !=
        FB_OK) {
        return FB_ERR_INVALID;
    }
    if (!isfinite(d->radius) || (d->radius != 0.0 && fabs(d->radius) < d->length / FB_PI)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "radius = %g: must be 0 (straight) or of magnitude at least length / pi = "
                       "%g m",
                       d->radius, d->length / FB_PI);
    }
    if (!finite3(d->origin) || !isfinite(d->direction)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "origin, direction: must be finite");
    }
    if (P < 1 || P > FB_BRIDGE_MAX_PONTOONS) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "pontoon_count = %d: must be in [1, %d]", P,
                       FB_BRIDGE_MAX_PONTOONS);
    }
    if (fb_range_check("elements_per_span", d->elements_per_span,
                       (fbRange)FB_RANGE_BRIDGE_ELEMENTS_PER_SPAN, NULL, msg, msg_size) != FB_OK) {
        return FB_ERR_INVALID;
    }

    /* Stations: all zero means equal spacing. */
    int any = 0;
    for (int i = 0; i < P; ++i) {
        any |= d->stations[i] != 0.0;
    }
    for (int i = 0; i < P; ++i) {
        station[i] = any ? d->stations[i] : d->length * (i + 1) / (P + 1);
        double prev = i == 0 ? 0.0 : station[i - 1];
        if (!(station[i] > prev) || !(station[i] < d->length)) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "stations[%d] = %g: must increase strictly inside (0, length = %g m)", i,
                           station[i], d->length);
        }
    }

    /* Heights: all zero means the default profile. */
    any = 0;
    for (int i = 0; i < P; ++i) {
        any |= d->heights[i] != 0.0;
    }
    double low = d->deck_height + 0.5 * d->girder_depth;
    for (int i = 0; i < P; ++i) {
        height[i] = any ? d->heights[i] : default_height(station[i]);
        if (!isfinite(height[i]) || !(height[i] > low)) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "heights[%d] = %g: must exceed deck_height + girder_depth / 2 = %g m", i,
                           height[i], low);
        }
        if (!isfinite(d->heading_offset[i])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "heading_offset[%d] = %g: must be finite",
                           i, d->heading_offset[i]);
        }
    }
    if (!isfinite(d->end_heights[0]) || !isfinite(d->end_heights[1])) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "end_heights: must be finite");
    }
    if (fb_range_check("girder_depth", d->girder_depth, (fbRange)FB_RANGE_BRIDGE_GIRDER_DEPTH, "m",
                       msg, msg_size) != FB_OK ||
        fb_range_check("deck_height", d->deck_height, (fbRange)FB_RANGE_BRIDGE_DECK_HEIGHT, "m",
                       msg, msg_size) != FB_OK) {
        return FB_ERR_INVALID;
    }

    /* Ends, zones, columns. */
    for (int k = 0; k < 2; ++k) {
        if (d->ends[k] < FB_BRIDGE_END_FIXED || d->ends[k] > FB_BRIDGE_END_SPRING) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "ends[%d] = %d: must be FB_BRIDGE_END_FIXED, _PINNED or _SPRING", k,
                           (int)d->ends[k]);
        }
        if (d->ends[k] == FB_BRIDGE_END_SPRING && !sym36_ok(d->end_springs[k])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "end_springs[%d]: must be a finite symmetric 6x6 matrix", k);
        }
    }
    if (d->zone_count < 1 || d->zone_count > FB_BRIDGE_MAX_ZONES) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "zone_count = %d: must be in [1, %d]",
                       d->zone_count, FB_BRIDGE_MAX_ZONES);
    }
    for (int z = 0; z < d->zone_count; ++z) {
        char zone[32];
        snprintf(zone, sizeof zone, "zones[%d]", z);
        if (section_check(&d->zones[z], zone, msg, msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
        double prev = z == 0 ? 0.0 : d->zone_end[z - 1];
        if (!(d->zone_end[z] > prev) || !isfinite(d->zone_end[z])) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size, "zone_end[%d] = %g: must increase", z,
                           d->zone_end[z]);
        }
    }
    if (d->zone_end[d->zone_count - 1] < d->length) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "zone_end[%d] = %g: the last zone must reach length = %g m",
                       d->zone_count - 1, d->zone_end[d->zone_count - 1], d->length);
    }
    if (!d->rigid_columns) {
        if (section_check(&d->column, "column", msg, msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
        if (fb_range_check("column_elements", d->column_elements,
                           (fbRange)FB_RANGE_BRIDGE_COLUMN_ELEMENTS, NULL, msg,
                           msg_size) != FB_OK) {
            return FB_ERR_INVALID;
        }
    }
    return FB_OK;
}

/* Height of the girder axis at arc length s: linear between the abutments and the pontoons. */
static double profile(const fbBridgeDef* d, const double* station, const double* height, double s) {
    int P = d->pontoon_count;
    double s0 = 0.0, h0 = d->end_heights[0];
    for (int i = 0; i <= P; ++i) {
        double s1 = i < P ? station[i] : d->length;
        double h1 = i < P ? height[i] : d->end_heights[1];
        if (s <= s1 || i == P) {
            double f = s1 > s0 ? (s - s0) / (s1 - s0) : 0.0;
            return h0 + f * (h1 - h0);
        }
        s0 = s1;
        h0 = h1;
    }
    return h0;
}

fbStatus fb_bridge_create(const fbBridgeDef* def, fbBridge** out, char* msg, size_t msg_size) {
    assert(def != NULL && out != NULL);
    *out = NULL;
    double station[FB_BRIDGE_MAX_PONTOONS], height[FB_BRIDGE_MAX_PONTOONS];
    fbStatus st = bridge_check(def, station, height, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    int P = def->pontoon_count, eps = def->elements_per_span;
    int G = (P + 1) * eps + 1;
    fbBridge* b = calloc(1, sizeof *b);
    if (b == NULL || fb_beam_create(&b->beam) != FB_OK) {
        free(b);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory building the bridge");
    }
    b->pontoons = calloc((size_t)P, sizeof *b->pontoons);
    b->girder_station = malloc((size_t)G * sizeof(double));
    if (b->pontoons == NULL || b->girder_station == NULL) {
        fb_bridge_destroy(b);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory building the bridge");
    }
    b->pontoon_count = P;
    b->girder_node_count = G;
    fbBeam* beam = b->beam;
    const double up[3] = {0.0, 0.0, 1.0};

    /* Girder nodes: eps equal arcs per span, on the arc in plan, on the profile in height. */
    for (int span = 0, g = 0; span <= P; ++span) {
        double s0 = span == 0 ? 0.0 : station[span - 1];
        double s1 = span == P ? def->length : station[span];
        for (int k = span == 0 ? 0 : 1; k <= eps; ++k, ++g) {
            double s = s0 + (s1 - s0) * k / eps, p[2], phi;
            alignment(def, s, p, &phi);
            double x[3] = {p[0], p[1], profile(def, station, height, s)};
            int node = fb_beam_add_node(beam, x);
            const double t[3] = {cos(phi), sin(phi), 0.0};
            if (node < 0 || fb_beam_set_axis(beam, node, t) != FB_OK) {
                fb_bridge_destroy(b);
                return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory building the bridge");
            }
            b->girder_station[g] = s;
        }
    }

    /* Girder elements along the chords, z' up; the zone of each element's midpoint. */
    for (int g = 0; g + 1 < G; ++g) {
        double mid = 0.5 * (b->girder_station[g] + b->girder_station[g + 1]);
        int z = 0;
        while (z + 1 < def->zone_count && mid > def->zone_end[z]) {
            ++z;
        }
        if (fb_beam_add_element(beam, g, g + 1, &def->zones[z], up) < 0) {
            fb_bridge_destroy(b);
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "bridge: girder element %d could not be made (coincident nodes?)", g);
        }
    }
    b->girder_elements = G - 1;

    /* Abutments. */
    for (int k = 0; k < 2; ++k) {
        int node = k == 0 ? 0 : G - 1;
        const int all[6] = {1, 1, 1, 1, 1, 1}, pin[6] = {1, 1, 1, 0, 0, 0};
        fbStatus s2 = def->ends[k] == FB_BRIDGE_END_FIXED ? fb_beam_hold(beam, node, all)
                      : def->ends[k] == FB_BRIDGE_END_PINNED
                          ? fb_beam_hold(beam, node, pin)
                          : fb_beam_add_spring(beam, node, def->end_springs[k]);
        assert(s2 == FB_OK);
        (void)s2;
    }

    /* Pontoons: a column from the girder's underside to the pontoon deck (rigid link or beam
     * elements), and a body node at the waterline rigidly linked to the column foot. */
    for (int i = 0; i < P; ++i) {
        fbBridgePontoon* pt = b->pontoons + i;
        double p[2], phi;
        alignment(def, station[i], p, &phi);
        pt->station = station[i];
        pt->girder_node = (i + 1) * eps;
        pt->tangent[0] = cos(phi);
        pt->tangent[1] = sin(phi);
        pt->tangent[2] = 0.0;
        double hd = phi * 180.0 / FB_PI + 90.0 + def->heading_offset[i];
        pt->heading = fmod(fmod(hd, 360.0) + 360.0, 360.0);
        double foot[3] = {p[0], p[1], def->deck_height};
        double body[3] = {p[0], p[1], 0.0};
        double top[3] = {p[0], p[1], height[i] - 0.5 * def->girder_depth};
        memcpy(pt->foot, foot, sizeof foot);
        memcpy(pt->body, body, sizeof body);
        int ok = 1;
        if (def->rigid_columns) {
            pt->foot_node = fb_beam_add_node(beam, foot);
            ok = pt->foot_node >= 0 &&
                 fb_beam_add_rigid_link(beam, pt->girder_node, pt->foot_node) == FB_OK;
        } else {
            /* The column top hangs rigidly under the girder axis; the column's z' runs along
             * the girder's tangent. */
            int prev = fb_beam_add_node(beam, top);
            ok = prev >= 0 && fb_beam_add_rigid_link(beam, pt->girder_node, prev) == FB_OK;
            for (int k = 1; ok && k <= def->column_elements; ++k) {
                double f = (double)k / def->column_elements;
                double x[3] = {p[0], p[1], top[2] + f * (foot[2] - top[2])};
                int node = fb_beam_add_node(beam, x);
                ok = node >= 0 &&
                     fb_beam_add_element(beam, prev, node, &def->column, pt->tangent) >= 0;
                ok = ok && fb_beam_set_axis(beam, node, pt->tangent) == FB_OK;
                prev = node;
            }
            pt->foot_node = prev;
        }
        pt->body_node = ok ? fb_beam_add_node(beam, body) : -1;
        ok = ok && pt->body_node >= 0 &&
             fb_beam_add_rigid_link(beam, pt->foot_node, pt->body_node) == FB_OK;
        ok = ok && fb_beam_set_axis(beam, pt->foot_node, pt->tangent) == FB_OK &&
             fb_beam_set_axis(beam, pt->body_node, pt->tangent) == FB_OK;
        if (!ok) {
            fb_bridge_destroy(b);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "bridge: pontoon %d could not be attached",
                           i);
        }
    }
    *out = b;
    return FB_OK;
}
