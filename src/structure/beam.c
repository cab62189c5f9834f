/* The beam model (engine: no files, no printing): building it (nodes, elements, rigid links,
 * springs, masses, held dofs), finishing it (roots, numbering, assembly into bands) and its
 * queries. Sections, element matrices, bands, modes and the floating-bridge builder are files of
 * their own in src/structure/. docs/theory.md, "Bridge girder finite elements", gives the
 * equations.
 *
 * Rigid links are master-slave constraints. A node s linked to an independent node m moves as
 * u_s = u_m + theta_m x d = u_m - [d]x theta_m, theta_s = theta_m, d = x_s - x_m, i.e.
 * q_s = S(d) q_m with S(d) = [[I, -[d]x], [0, I]]; everything given at s (element ends, springs,
 * masses, blocks, loads) reaches m through S(d) (matrices S^T X S, loads S^T f).
 */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/beam.h>

#include "beam_private.h"
#include "dense.h"
#include "internal.h"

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
    if (beam->finished || !fb_beam_finite3(x)) {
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
    double L = sqrt(fb_beam_dot3(ex, ex));
    double rn = sqrt(fb_beam_dot3(ref, ref));
    if (!(L > 0) || !(rn > 0) || !isfinite(rn)) {
        return 0;
    }
    for (int k = 0; k < 3; ++k) {
        ex[k] /= L;
    }

    /* z' is the part of ref normal to x'; y' = z' x x' completes a right-handed frame. */
    double c = fb_beam_dot3(ref, ex) / rn;
    if (fabs(c) > 1.0 - 1e-9) {
        return 0;
    }
    double ez[3];
    for (int k = 0; k < 3; ++k) {
        ez[k] = ref[k] / rn - c * ex[k];
    }
    double zn = sqrt(fb_beam_dot3(ez, ez));
    for (int k = 0; k < 3; ++k) {
        ez[k] /= zn;
    }
    double ey[3];
    fb_beam_cross3(ez, ex, ey);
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
        n1 == n2 || !fb_beam_section_valid(section)) {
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

int fb_beam_node_valid(const fbBeam* beam, int node) {
    return node >= 0 && node < beam->node_count;
}

fbStatus fb_beam_add_rigid_link(fbBeam* beam, int master, int slave) {
    assert(beam != NULL);
    if (beam->finished || !fb_beam_node_valid(beam, master) || !fb_beam_node_valid(beam, slave) ||
        master == slave || beam->master[slave] >= 0) {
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
int fb_beam_sym36_valid(const double a[36]) {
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
    if (beam->finished || !fb_beam_node_valid(beam, node) || !fb_beam_sym36_valid(k)) {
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
    if (beam->finished || !fb_beam_node_valid(beam, node) || !fb_beam_sym36_valid(m)) {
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
    if (beam->finished || !fb_beam_node_valid(beam, node) || beam->master[node] >= 0) {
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
    if (beam->finished || !fb_beam_node_valid(beam, node) || !(h > 0) || !isfinite(h)) {
        return FB_ERR_INVALID;
    }
    beam->axis[3 * node] = axis[0] / h;
    beam->axis[3 * node + 1] = axis[1] / h;
    beam->axis[3 * node + 2] = 0.0;
    beam->has_axis[node] = 1;
    return FB_OK;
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
        fb_beam_element_stiffness(beam->sec + e, beam->len[e], kl);
        fb_beam_element_mass(beam->sec + e, beam->len[e], ml);
        fb_beam_element_map(beam, e, G);
        fb_dense_congruence(12, G, kl, out, work);
        fb_beam_band_scatter(&beam->K, out, 12, idx);
        fb_dense_congruence(12, G, ml, out, work);
        fb_beam_band_scatter(&beam->M, out, 12, idx);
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
    assert(fb_beam_node_valid(beam, node));
    memcpy(x, beam->x + 3 * node, 3 * sizeof(double));
}

int fb_beam_dof(const fbBeam* beam, int node, int k) {
    assert(beam->finished && fb_beam_node_valid(beam, node) && k >= 0 && k < 6);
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
    assert(beam != NULL && beam->finished && fb_beam_node_valid(beam, node));
    fb_beam_root_map(beam, node, S);
    memcpy(dof, beam->dof + 6 * beam->root[node], 6 * sizeof dof[0]);
}

void fb_beam_add_load(const fbBeam* beam, double* f, int node, const double load[6]) {
    assert(beam != NULL && beam->finished && f != NULL && load != NULL &&
           fb_beam_node_valid(beam, node));
    double S[36];
    fb_beam_root_map(beam, node, S);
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
    assert(beam != NULL && beam->finished && u != NULL && out != NULL &&
           fb_beam_node_valid(beam, node));
    double q[6], S[36];
    const int* d = beam->dof + 6 * beam->root[node];
    for (int k = 0; k < 6; ++k) {
        q[k] = d[k] >= 0 ? u[d[k]] : 0.0;
    }
    fb_beam_root_map(beam, node, S);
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
    fb_beam_element_map(beam, e, G);
    for (int i = 0; i < 12; ++i) {
        double v = 0.0;
        for (int k = 0; k < 12; ++k) {
            v += G[12 * i + k] * q[k];
        }
        ul[i] = v;
    }

    /* End forces on the element, f = k u; section forces: -f at node 1, +f at node 2. */
    fb_beam_element_stiffness(beam->sec + e, beam->len[e], kl);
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
