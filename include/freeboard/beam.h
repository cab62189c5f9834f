/* Beam finite elements for the bridge girder and its columns (the floating-bridge builder that
 * makes one is bridge.h).
 *
 * Global frame: x, y horizontal, z up (conventions.md, "The global frame"). Every node has six
 * degrees of freedom, dofs ux, uy, uz [m] and rx, ry, rz [rad] about +x, +y, +z (the order of
 * freeboard's surge .. yaw); 6x6 matrices are row-major, m[6 * i + j].
 *
 * Elements are 2-node beams (12 dofs: axial, torsion, bending in two planes): Euler-Bernoulli,
 * with Timoshenko's shear flexibility in the stiffness when a shear stiffness GA is given (the
 * shear parameter phi = 12 EI / (GA L^2)), and the consistent mass of the Euler-Bernoulli shape
 * functions (no rotary inertia of the bending rotations). Rigid links
 * are master-slave constraints: a slave node's motion is the rigid-body motion of its master,
 * u_s = u_m + theta_m x (x_s - x_m), theta_s = theta_m; the slave has no dofs of its own, so a
 * link is exact and costs no conditioning (docs/theory.md, "Bridge girder finite elements").
 *
 * A model (fbBeam) is built (nodes, elements, links, springs, masses, supports), then finished:
 * fb_beam_finish numbers the free dofs by reverse Cuthill-McKee on the node graph so that the
 * band stays narrow (its half-bandwidth does not grow with the number of spans), and assembles
 * the stiffness K and mass M in LAPACK's symmetric band storage. After that the model is used
 * const. Vectors of the finished model ("reduced" vectors) hold the free dofs only, in that
 * numbering; fb_beam_dof maps a node's dof to its index.
 *
 * Bands (fbBeamBand) are allocated once (fb_beam_band_create) and then combined, multiplied,
 * factored and solved without allocating: fit for a time loop. The engine reads no file and
 * prints nothing.
 */
#ifndef FREEBOARD_BEAM_H
#define FREEBOARD_BEAM_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Section properties of a beam element, uniform along it. */
typedef struct fbBeamSection {
    double EA;    /* axial stiffness [N], > 0 */
    double EIy;   /* bending stiffness about the local y axis [N m^2], > 0 (bending in the local
                     x-z plane: for a girder with z' up, vertical bending) */
    double EIz;   /* bending stiffness about the local z axis [N m^2], > 0 (bending in the local
                     x-y plane: for a girder, horizontal bending) */
    double GJ;    /* St Venant torsional stiffness [N m^2], > 0 */
    double mass;  /* mass per metre [kg/m], >= 0 */
    double polar; /* rotational (polar) mass per metre about the element axis [kg m^2/m], >= 0 */
    double GAy;   /* shear stiffness for shear along y' (with EIz) [N], >= 0; 0 = no shear
                     deformation (Euler-Bernoulli) */
    double GAz;   /* shear stiffness for shear along z' (with EIy) [N], >= 0; 0 = none */
} fbBeamSection;

/** The default Bjornafjorden girder: a steel box 31 m wide at the deck, 25 m at the bottom and
 * 4.0 m deep, with the plate thicknesses of docs/theory.md ("The default bridge"), plus
 * diaphragms, surfacing and equipment in the mass: EA 2.64e11 N, EIy 8.91e11 N m^2,
 * EIz 2.13e13 N m^2, GJ 8.11e11 N m^2, 16.0 t/m and 1.32e6 kg m^2/m. */
FB_API fbBeamSection fb_beam_section_girder(void);

/** The default column (when columns are beam elements): a steel box 6 m x 6 m with 30 mm walls
 * and 20 % for stiffeners and diaphragms in the mass (docs/theory.md). */
FB_API fbBeamSection fb_beam_section_column(void);

/** Which motion dominates a mode, by its share of the modal kinetic energy. */
typedef enum fbBeamDirection {
    FB_BEAM_VERTICAL = 0,   /**< vertical translation and rotation about the horizontal normal
                                 of the girder (vertical bending) */
    FB_BEAM_HORIZONTAL = 1, /**< horizontal translation and rotation about z (horizontal
                                 bending, axial motion of a horizontal member) */
    FB_BEAM_TORSION = 2     /**< rotation about the girder's axis */
} fbBeamDirection;

/** The name of a direction: "vertical", "horizontal" or "torsion". Static storage. */
FB_API const char* fb_beam_direction_name(fbBeamDirection direction);

/** A finite-element model: built, then finished, then used const. */
typedef struct fbBeam fbBeam;

/** A symmetric banded matrix in LAPACK's lower band storage ('L'): A(i, j) for
 * j <= i <= min(n - 1, j + kd) at ab[(i - j) + (kd + 1) j] (column-major, ldab = kd + 1). */
typedef struct fbBeamBand {
    int n;        /* order: the model's free dofs */
    int kd;       /* number of sub-diagonals (half-bandwidth) */
    double* ab;   /* (kd + 1) x n values (owned) */
    int factored; /* 1 after fb_beam_band_factor: ab holds the Cholesky factor L */
} fbBeamBand;

/** One mode of fb_beam_modes. */
typedef struct fbBeamMode {
    double omega;              /* circular frequency [rad/s] */
    double period;             /* 2 pi / omega [s] (infinity for a zero frequency) */
    fbBeamDirection direction; /* the largest of share[] */
    double share[3];           /* shares of the modal kinetic energy, by fbBeamDirection [-];
                                  they sum to 1 */
} fbBeamMode;

/** Section forces of an element at its two ends, in the element's local frame (x' from node 1 to
 * node 2): the force and moment the part of the member beyond the cut (towards +x') exerts on
 * the part before it (vectors on the face whose outward normal is +x'). N > 0 is tension; My, Mz
 * are bending moments about y' and z', so that the axial stress is
 * sigma = N / A + My z' / Iy - Mz y' / Iz: with z' up, My > 0 is hogging (tension on top). */
typedef struct fbBeamForces {
    double N[2];  /* axial force at node 1, node 2 [N] */
    double Vy[2]; /* shear along y' [N] */
    double Vz[2]; /* shear along z' [N] */
    double T[2];  /* torsion [N m] */
    double My[2]; /* bending moment about y' [N m] (vertical bending for a girder) */
    double Mz[2]; /* bending moment about z' [N m] (horizontal bending for a girder) */
} fbBeamForces;

/** Makes an empty model. Returns FB_ERR_NOMEM when memory runs out. Free with fb_beam_destroy. */
FB_API fbStatus fb_beam_create(fbBeam** out);

/** Frees a model. NULL is allowed. */
FB_API void fb_beam_destroy(fbBeam* beam);

/** Adds a node at x [m] (global frame). Returns its index (0, 1, ...) or a negative fbStatus
 * (FB_ERR_INVALID after fb_beam_finish or for a non-finite position, FB_ERR_NOMEM). */
FB_API int fb_beam_add_node(fbBeam* beam, const double x[3]);

/** Adds an element from node n1 to node n2 with a section (copied). The local frame: x' from n1
 * to n2; z' the part of `ref` (a direction, any length) normal to x'; y' = z' x x'. For a girder,
 * ref = (0, 0, 1) puts z' up, so EIy is vertical and EIz horizontal bending; for a vertical
 * column, ref is a horizontal direction (e.g. the girder's tangent). Returns the element's index
 * or FB_ERR_INVALID (unknown or equal nodes, ref parallel to the axis, bad section, finished
 * model) or FB_ERR_NOMEM. */
FB_API int fb_beam_add_element(fbBeam* beam, int n1, int n2, const fbBeamSection* section,
                               const double ref[3]);

/** Makes `slave` move rigidly with `master` (a rigid link, master-slave). The master may itself be
 * a slave: the chain is resolved to its independent node. A slave may not have supports of its
 * own and may not be made a slave twice. Springs, masses, loads and blocks given at a slave are
 * carried to its master as T^T X T (T the rigid-body map). Returns FB_ERR_INVALID otherwise. */
FB_API fbStatus fb_beam_add_rigid_link(fbBeam* beam, int master, int slave);

/** Adds a 6x6 spring [N/m, N, N m/m...: row-major, symmetric] between a node and the ground (an
 * abutment, a mooring line, hydrostatics). Springs add up. Returns FB_ERR_INVALID for a bad node,
 * a non-symmetric or non-finite matrix, or a finished model. */
FB_API fbStatus fb_beam_add_spring(fbBeam* beam, int node, const double k[36]);

/** Adds a 6x6 lumped mass and inertia [kg, kg m, kg m^2: row-major, symmetric] at a node (about
 * the node; use fb_matrix_move of hydro.h to bring a body's mass there). Returns FB_ERR_INVALID
 * as fb_beam_add_spring. */
FB_API fbStatus fb_beam_add_mass(fbBeam* beam, int node, const double m[36]);

/** Holds dofs of a node at zero: held[k] = 1 holds dof k (0..5: ux, uy, uz, rx, ry, rz). Holds
 * add up. Fixed: all six; pinned: the three translations. Returns FB_ERR_INVALID for a slave or
 * a bad node or a finished model. */
FB_API fbStatus fb_beam_hold(fbBeam* beam, int node, const int held[6]);

/** Sets the horizontal axis of a node used to name modes (rotation about it is torsion). By
 * default a node takes the horizontal projection of the elements joined to it, else its master's
 * axis, else +x. Returns FB_ERR_INVALID for a bad node or a vertical axis. */
FB_API fbStatus fb_beam_set_axis(fbBeam* beam, int node, const double axis[3]);

/** Finishes the model: numbers the free dofs (reverse Cuthill-McKee), assembles K and M (element
 * matrices, springs, masses) in band storage. Returns FB_ERR_INVALID with a sentence in msg (may
 * be NULL) for a model with no free dof, FB_ERR_NOMEM. Calling it twice is an error. */
FB_API fbStatus fb_beam_finish(fbBeam* beam, char* msg, size_t msg_size);

/** Counts: nodes, elements, free dofs (the order n of the bands), half-bandwidth kd. */
FB_API int fb_beam_node_count(const fbBeam* beam);
FB_API int fb_beam_element_count(const fbBeam* beam);
FB_API int fb_beam_dof_count(const fbBeam* beam);
FB_API int fb_beam_bandwidth(const fbBeam* beam);

/** Position of a node [m]. */
FB_API void fb_beam_node_position(const fbBeam* beam, int node, double x[3]);

/** Index of dof k (0..5) of a node in reduced vectors, or -1 when it has none (held, or the node is
 * a slave: its motion then comes from fb_beam_node_motion). */
FB_API int fb_beam_dof(const fbBeam* beam, int node, int k);

/** The model's stiffness K and mass M (owned by the model; finished models only). */
FB_API const fbBeamBand* fb_beam_stiffness(const fbBeam* beam);
FB_API const fbBeamBand* fb_beam_mass(const fbBeam* beam);

/** Allocates a zero band of the model's order and bandwidth. Free with fb_beam_band_destroy. */
FB_API fbStatus fb_beam_band_create(const fbBeam* beam, fbBeamBand** out);

/** Frees a band. NULL is allowed. */
FB_API void fb_beam_band_destroy(fbBeamBand* band);

/** out = a A + b B + c C, any of B, C may be NULL (their term is dropped); out may be one of the
 * inputs. All must have out's order and bandwidth and none may be factored; out is left not
 * factored. */
FB_API void fb_beam_band_combine(fbBeamBand* out, double a, const fbBeamBand* A, double b,
                                 const fbBeamBand* B, double c, const fbBeamBand* C);

/** Adds a 6x6 block X (row-major; units of the band: stiffness, damping or mass) acting at a node
 * to a band: at a slave node it is carried to the master as T^T X T; rows and columns of held
 * dofs are dropped. The block must be symmetric (only its lower triangle is read). For the
 * pontoons' added mass, damping and hydrostatics at their column feet. */
FB_API void fb_beam_band_add_block(const fbBeam* beam, fbBeamBand* band, int node,
                                   const double block[36]);

/** y = A x for a band that is not factored (x, y: n values each, distinct). */
FB_API void fb_beam_band_multiply(const fbBeamBand* A, const double* x, double* y);

/** Factors a symmetric positive definite band in place (LAPACK dpbtrf, Cholesky). Returns
 * FB_ERR_NUMERIC when it is not positive definite (a mechanism, a missing support). */
FB_API fbStatus fb_beam_band_factor(fbBeamBand* A);

/** Solves A X = B in place for nrhs right-hand sides (columns of n values, b[n * r + i]) with a
 * factored band (LAPACK dpbtrs). Returns FB_ERR_INVALID if the band is not factored. */
FB_API fbStatus fb_beam_band_solve(const fbBeamBand* A, double* b, int nrhs);

/** A band held by its diagonals for fast products (fb_beam_band_diag_multiply): a copy made
 * once from a band that then stays constant (the bridge's M, C, K and iteration matrix). */
typedef struct fbBeamBandDiag fbBeamBandDiag;

/** Copies a band that is not factored into diagonal storage. FB_ERR_NOMEM when out of memory. */
FB_API fbStatus fb_beam_band_diag_create(const fbBeamBand* A, fbBeamBandDiag** out);

/** Frees it. NULL is allowed. */
FB_API void fb_beam_band_diag_destroy(fbBeamBandDiag* D);

/** y = A x (x, y: n values each, distinct), equal bit for bit to fb_beam_band_multiply on the band
 * it was made from (every y_i is summed in the same order), computed for many rows at once. */
FB_API void fb_beam_band_diag_multiply(const fbBeamBandDiag* D, const double* x, double* y);

/** A factored band L L^T rearranged as L1 D L1^T (L1 = L diag(L)^-1 unit lower, D = diag(L)^2),
 * held by columns and by rows, for fast repeated solves (fb_beam_band_ldl_solve): both
 * triangular sweeps are vector updates whose only serial chain is one multiply and one subtract
 * per dof, with no division on it. */
typedef struct fbBeamBandLdl fbBeamBandLdl;

/** Makes one from a factored band (fb_beam_band_factor). FB_ERR_INVALID if it is not factored,
 * FB_ERR_NOMEM when out of memory. */
FB_API fbStatus fb_beam_band_ldl_create(const fbBeamBand* L, fbBeamBandLdl** out);

/** Refills it from another factored band of the same order and bandwidth (no allocation). */
FB_API void fb_beam_band_ldl_set(fbBeamBandLdl* F, const fbBeamBand* L);

/** Frees it. NULL is allowed. */
FB_API void fb_beam_band_ldl_destroy(fbBeamBandLdl* F);

/** Solves A x = b in place (n values). Equal to fb_beam_band_solve's to rounding, not bit for
 * bit (the sums run in another order; docs/theory.md, "The bridge's step, fast"). */
FB_API void fb_beam_band_ldl_solve(const fbBeamBandLdl* F, double* b);

/** Rayleigh damping coefficients a [1/s], b [s] so that C = a M + b K has damping ratio z1 at
 * w1 and z2 at w2 [rad/s], 0 < w1 < w2: zeta(w) = a / (2 w) + b w / 2. */
FB_API void fb_beam_rayleigh(double w1, double z1, double w2, double z2, double* a, double* b);

/** Adds a 6-vector load [N, N m] acting at a node (at a slave: T^T f at its master; held dofs
 * dropped) to a reduced load vector f (n values). */
FB_API void fb_beam_add_load(const fbBeam* beam, double* f, int node, const double load[6]);

/** A node's map from its root's dofs, for a caller that moves between the same node and reduced
 * vectors many times: dof[k] the reduced dof of the root's component k (-1: held) and S (6 x 6,
 * row-major) the rigid-body map from the root's motion to the node's. fb_beam_node_motion is
 * out_i = sum_k S[6 i + k] q_k with q_k = u[dof[k]] (0 where held), summed over k = 0..5 in
 * turn, and fb_beam_add_load adds sum_i S[6 i + j] load_i (i = 0..5 in turn) at dof[j]. */
FB_API void fb_beam_node_map(const fbBeam* beam, int node, int dof[6], double S[36]);

/** The motion of a node [m, rad] (6 values) from a reduced vector u: held dofs are zero, a
 * slave's motion is its master's rigid-body motion. */
FB_API void fb_beam_node_motion(const fbBeam* beam, const double* u, int node, double out[6]);

/** The section forces of element e from a reduced displacement vector u [m, rad]. */
FB_API void fb_beam_element_forces(const fbBeam* beam, const double* u, int e, fbBeamForces* out);

/** The element's nodes, length [m] and local axes (rows x', y', z' of `axes`, may be NULL). */
FB_API void fb_beam_element_info(const fbBeam* beam, int e, int nodes[2], double* length,
                                 double axes[9]);

/** The lowest `count` modes of K phi = w^2 M phi (LAPACK dsbgvx on the band pair; M must be
 * positive definite: every free dof needs mass or rotational mass). K and M are the bands to use
 * (the model's own, or ones with pontoon blocks added). modes (count entries) receives
 * frequencies, periods and directions; shapes (may be NULL; n x count, mode r at shapes[n r])
 * receives mass-normalised shapes (phi^T M phi = 1) as reduced vectors. The work memory (n^2
 * doubles for the reduction) is allocated and freed inside. Returns FB_ERR_INVALID for count
 * outside [1, n], FB_ERR_NUMERIC when LAPACK fails, FB_ERR_NOMEM. */
FB_API fbStatus fb_beam_modes(const fbBeam* beam, const fbBeamBand* K, const fbBeamBand* M,
                              int count, fbBeamMode* modes, double* shapes);

/** The shares of a shape's kinetic energy by direction, as fb_beam_modes names its modes: each
 * dof's part phi_i (M phi)_i, translations split into horizontal and vertical, rotations
 * projected on the node's axis (torsion), its horizontal normal (vertical) and z (horizontal).
 * phi is a reduced vector, mphi = M phi with the mass band in use; share receives three values
 * (by fbBeamDirection) summing to 1, or zeros for a zero shape. Returns the direction of the
 * largest share. Finished models only. */
FB_API fbBeamDirection fb_beam_mode_shares(const fbBeam* beam, const double* phi,
                                           const double* mphi, double share[3]);

#ifdef __cplusplus
}
#endif

#endif
