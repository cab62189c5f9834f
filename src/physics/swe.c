/* The shallow-water deck-flow model (memo section 4): finite volumes on a Cartesian grid masked
 * by the plan and the columns, HLL fluxes with hydrostatic reconstruction (Audusse et al. 2004),
 * MUSCL-minmod reconstruction, MUSCL-Hancock (or Heun, SSP-RK2) sub-steps from the CFL
 * condition, and the deck
 * edge as local exact dam-break (Riemann) problems (Greco & Lugni 2012). docs/theory.md,
 * "Shallow-water deck flow (memo section 4)". */
#include <freeboard/swe.h>
#include "internal.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Face types: no fluid either side, between two fluid cells, deck edge or wall with the fluid
 * cell on the low (-x or -y) or the high side. */
enum {
    FACE_NONE = 0,
    FACE_INNER = 1,
    FACE_EDGE_LO = 2,
    FACE_EDGE_HI = 3,
    FACE_WALL_LO = 4,
    FACE_WALL_HI = 5
};

/* Number of reconstructed values per cell: h, eta, normal and tangential velocity at the two
 * faces of each direction. */
#define REC 16

/* Zeroed doubles after the arrays the vector loops read four at a time, so that a row's last
 * block reads whole vectors (its lanes beyond the row are not used). */
#define PAD 4

struct fbSwe {
    fbSweDef def;
    fbCells* cells;       /* the grid (owned) */
    int nx, ny, n;        /* grid size */
    double dx, dy;        /* cell sizes [m] */
    unsigned char* fluid; /* 1 for a cell that carries water */
    unsigned char* inner; /* bits 1, 2, 4, 8: the W, E, S, N face joins another fluid cell */
    double* cap;          /* capacity: deck area of the cell plus absorbed cut cells [m^2] */
    double* inv_cap;      /* 1 / cap, 0 for non-fluid cells [1/m^2] */
    double* kappa;        /* cap / (dx dy) [-] */
    unsigned char* xtype; /* x-faces (nx + 1) per row: face ix lies left of cell ix */
    double* xap;          /* aperture: length open to mass flux [m] */
    int* xprobe;          /* probe of an edge face, -1 otherwise */
    unsigned char* ytype; /* y-faces nx per row, rows 0..ny: face row iy lies below row iy */
    double* yap;
    int* yprobe;
    int probe_count;
    double* px; /* probe positions [m] */
    double* py;
    double* pan; /* alpha nu of each probe [-], eq. 3 */
    double s0, draft, rho, g;
    double deck_area;   /* sum of capacities [m^2] */
    double lost_area;   /* deck area of cut cells with no fluid neighbour [m^2] */
    double edge_length; /* sum of edge apertures [m] */
    int fluid_count;
    /* Inner faces only partly open (ap < len), whose closed part is a wall: their wall terms
     * are added in a pass of their own, so that the face loops carry no branch on them. */
    int cut_count;
    int* cut_lo;            /* the cell on the face's low side */
    int* cut_hi;            /* ... and on its high side */
    int *cut_i, *cut_j;     /* the high cell's column and row */
    unsigned char* cut_dir; /* 0 x face, 1 y face */
    double* cut_closed;     /* len - ap [m] */
    /* The edge cell of each probe: its column and row (the cell that takes the inflow). */
    int *probe_ci, *probe_cj;
    /* Compact lists for the loads, in the cell numbering's order: the cells with bottom (their
     * centres and bottom areas), and among them the fluid cells (index, centre, capacity). */
    int geo_count, wet_count;
    double *geo_x, *geo_y, *geo_area;
    int* wet_idx;
    double *wet_x, *wet_y, *wet_cap;
    double *cx, *cy; /* the cells' centres (fbCells x, y), padded [m] */
    double* wet_r;   /* per fluid cell (x, y, -x, 1), (y, y, -x, -x), (1, 1, 1, x): lever arms */
};

/* What a face gives the rates of its two cells, per face (x faces numbered as fbSwe.xtype, y
 * faces as ytype): the low cell takes -m, -gl, -t and +r, the high cell +m, +gr, +t and +r (m
 * volume [m^3/s], gl and gr normal momentum, t tangential momentum [m^4/s^2], r the aperture
 * times the wave speed [m^2/s]). Only the faces a sub-step evaluates are written. */
typedef struct FaceFlux {
    double *m, *gl, *gr, *t, *r;
} FaceFlux;

struct fbSweState {
    int n, np, ny;
    double t;            /* time [s] */
    double *h, *hu, *hv; /* depth [m] and discharges [m^2/s] per cell */
    int has_prev;        /* 1 when prev_* hold the input of the last advance */
    double prev_eta[3], prev_acc[3], prev_ext[2];
    double* prev_zeta;      /* probe elevations of the last advance [m] */
    double inflow, outflow; /* cumulative volumes over the edge [m^3] */
    long substeps, floored, rejected;
    double rmax_last; /* the CFL rate of the last flux evaluation [1/s] (Hancock's step guess) */
    /* Scratch (not copied). */
    double *h1, *hu1, *hv1;  /* first Heun stage */
    double *rm0, *rx0, *ry0; /* volume and momentum rates of the first stage [m^3/s, m^4/s^2] */
    double *rm1, *rx1, *ry1; /* ... of the second stage */
    double* rate;            /* sum of aperture times wave speed per cell [m^2/s] */
    double *pu, *pv, *pe;    /* primitive velocities and surface of a stage */
    double* rec;             /* reconstructed face values: REC planes of n cells */
    double* rp[REC];         /* the planes: rp[q][k] is value q of cell k (see reconstruct) */
    FaceFlux xf, yf;         /* each face's contributions to its two cells (see face_fluxes) */
    int *wmin, *wmax;        /* per row: extent of wet cells (wmin > wmax: none) */
    int *emin, *emax;        /* per row: extent of edge cells that may take inflow this step */
    int *lo, *hi;            /* per row: active range of the current sub-step */
};

/* The forcing at one instant, in the deck frame. */
typedef struct Forcing {
    double g;            /* effective vertical gravity of the flow equations [m/s^2] */
    double bx, by;       /* virtual bed b = bx x + by y carrying the in-plane body force [-] */
    double w;            /* interpolation weight between the previous input (0) and `in` (1) */
    const double* zeta0; /* probe elevations at the start and end of the host step [m] */
    const double* zeta1;
    double eta[3]; /* heave, roll, pitch at this instant */
} Forcing;

fbSweDef fb_swe_def_default(void) {
    fbSweDef d;
    d.dx = 0.5;
    d.cfl = 0.45;
    d.reconstruction = FB_SWE_MUSCL_MINMOD;
    d.scheme = FB_SWE_HANCOCK;
    d.edge = FB_SWE_EDGE_OPEN;
    d.h_dry = 1e-6;
    d.h_film = 1e-3;
    d.phi_min = 0.2;
    d.g_floor = 0.05;
    d.max_substeps = 100000;
    return d;
}

/* ---- The exact Riemann problem (Toro, Shock-capturing methods for free-surface shallow
 * flows, ch. 5) ------------------------------------------------------------------------- */

/* f_K(h) of the depth function and its derivative: rarefaction for h <= hK, shock above. */
static double riemann_f(double h, double hk, double g, double* df) {
    if (h <= hk) {
        double c = sqrt(g * h);
        *df = c > 0.0 ? g / c : 1e300;
        return 2.0 * (c - sqrt(g * hk));
    }
    double G = sqrt(0.5 * g * (h + hk) / (h * hk));
    *df = G - (h - hk) * g / (4.0 * G * h * h);
    return (h - hk) * G;
}

/* Samples a rarefaction fan or a uniform side for a wave bounding a dry region. */
double fb_swe_riemann(double hl, double ul, double hr, double ur, double s, double g, double* u) {
    double uu = 0.0, hh = 0.0;
    hl = hl > 0.0 ? hl : 0.0;
    hr = hr > 0.0 ? hr : 0.0;
    double al = sqrt(g * hl), ar = sqrt(g * hr);

    /* Dry on one or both sides, or a vacuum opening between two wet states. */
    if (hl <= 0.0 && hr <= 0.0) {
        hh = 0.0;
        uu = 0.0;
    } else if (hl <= 0.0 || hr <= 0.0 || ur - ul >= 2.0 * (al + ar)) {
        double front_l = hl > 0.0 ? ul + 2.0 * al : -INFINITY; /* left water's dry front */
        double front_r = hr > 0.0 ? ur - 2.0 * ar : INFINITY;  /* right water's dry front */
        if (hl > 0.0 && s <= ul - al) {
            hh = hl;
            uu = ul;
        } else if (hl > 0.0 && s < front_l) {
            double a = (ul + 2.0 * al - s) / 3.0;
            hh = a * a / g;
            uu = (ul + 2.0 * al + 2.0 * s) / 3.0;
        } else if (hr > 0.0 && s >= ur + ar) {
            hh = hr;
            uu = ur;
        } else if (hr > 0.0 && s > front_r) {
            double a = (s - ur + 2.0 * ar) / 3.0;
            hh = a * a / g;
            uu = (ur - 2.0 * ar + 2.0 * s) / 3.0;
        } else {
            hh = 0.0;
            uu = 0.0;
        }
    } else {
        /* Wet: the star depth by Newton from the two-rarefaction guess. */
        double hs = (0.5 * (al + ar) - 0.25 * (ur - ul));
        hs = hs * hs / g;
        for (int it = 0; it < 60; ++it) {
            double dfl, dfr;
            double f = riemann_f(hs, hl, g, &dfl) + riemann_f(hs, hr, g, &dfr) + ur - ul;
            double step = f / (dfl + dfr);
            double next = hs - step;
            if (next <= 0.0) {
                next = 0.5 * hs;
            }
            int done = fabs(next - hs) <= 1e-15 * hs;
            hs = next;
            if (done) {
                break;
            }
        }
        double dfl, dfr;
        double us =
            0.5 * (ul + ur) + 0.5 * (riemann_f(hs, hr, g, &dfr) - riemann_f(hs, hl, g, &dfl));
        double as = sqrt(g * hs);
        if (s <= us) {
            /* Left of the contact: shock or rarefaction. */
            if (hs > hl) {
                double sl = ul - al * sqrt(0.5 * (hs + hl) * hs / (hl * hl));
                hh = s <= sl ? hl : hs;
                uu = s <= sl ? ul : us;
            } else if (s <= ul - al) {
                hh = hl;
                uu = ul;
            } else if (s >= us - as) {
                hh = hs;
                uu = us;
            } else {
                double a = (ul + 2.0 * al - s) / 3.0;
                hh = a * a / g;
                uu = (ul + 2.0 * al + 2.0 * s) / 3.0;
            }
        } else {
            if (hs > hr) {
                double sr = ur + ar * sqrt(0.5 * (hs + hr) * hs / (hr * hr));
                hh = s >= sr ? hr : hs;
                uu = s >= sr ? ur : us;
            } else if (s >= ur + ar) {
                hh = hr;
                uu = ur;
            } else if (s <= us + as) {
                hh = hs;
                uu = us;
            } else {
                double a = (s - ur + 2.0 * ar) / 3.0;
                hh = a * a / g;
                uu = (ur - 2.0 * ar + 2.0 * s) / 3.0;
            }
        }
    }
    if (u) {
        *u = uu;
    }
    return hh;
}

double fb_swe_ritter(double h0, double x, double t, double g, double* u) {
    double c0 = sqrt(g * h0), h, uu;
    if (t <= 0.0) {
        h = x < 0.0 ? h0 : 0.0;
        uu = 0.0;
    } else if (x <= -c0 * t) {
        h = h0;
        uu = 0.0;
    } else if (x < 2.0 * c0 * t) {
        double a = 2.0 * c0 - x / t;
        h = a * a / (9.0 * g);
        uu = 2.0 / 3.0 * (c0 + x / t);
    } else {
        h = 0.0;
        uu = 0.0;
    }
    if (u) {
        *u = uu;
    }
    return h;
}

double fb_swe_stoker(double h0, double h1, double x, double t, double g, double* u) {
    if (h1 <= 0.0) {
        return fb_swe_ritter(h0, x, t, g, u);
    }
    if (t <= 0.0) {
        if (u) {
            *u = 0.0;
        }
        return x < 0.0 ? h0 : h1;
    }
    return fb_swe_riemann(h0, 0.0, h1, 0.0, x / t, g, u);
}

/* ---- Numerical fluxes --------------------------------------------------------------- */

/* min and max without the NaN rules of fmin and fmax (which are library calls). */
static inline double dmin(double a, double b) {
    return a < b ? a : b;
}
static inline double dmax(double a, double b) {
    return a > b ? a : b;
}

/* The inner faces of a run of n consecutive faces f0 + t (t < n), each between the cells
 * a0 + t (low side) and b0 + t (high side), into F: hydrostatic reconstruction (Audusse et al.)
 * and HLL through the aperture ap[t] (the HLL flux in the face's normal frame, the tangential
 * momentum upwinded by the mass flux, and the largest wave speed), and the cells' own pressure
 * over the face's whole length len, scaled with the cells' capacities. P: the 8 planes of the
 * face's direction (see reconstruct). Every face of the run is taken as inner (the caller
 * writes the others over it). With GCC or Clang four faces at a time in vectors: the branches
 * of the scalar form are selections between values computed on every path, and each lane does
 * the scalar operations in the scalar order (the square roots lane by lane), so the values are
 * the scalar form's bit for bit; with GCC on Linux built for AVX2 too, the clone chosen when
 * the library loads (as in beam.c). Else the scalar form. */
#if defined(__GNUC__) && !defined(FB_SWE_SCALAR)
#define FB_SWE_VECTOR 1 /* -DFB_SWE_SCALAR builds the scalar forms (to compare them) */
#else
#define FB_SWE_VECTOR 0
#endif
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
#define FB_SWE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FB_SWE_CLONES
#endif
#if FB_SWE_VECTOR
typedef double fbSweV4 __attribute__((vector_size(32)));
typedef long long fbSweM4 __attribute__((vector_size(32)));

/* m ? a : b lane by lane (m: all ones or zeros). */
static inline fbSweV4 vsel(fbSweM4 m, fbSweV4 a, fbSweV4 b) {
    return (fbSweV4)(((fbSweM4)a & m) | ((fbSweM4)b & ~m));
}
static inline fbSweV4 vmax(fbSweV4 a, fbSweV4 b) {
    return vsel(a > b, a, b); /* dmax */
}
static inline fbSweV4 vmin(fbSweV4 a, fbSweV4 b) {
    return vsel(a < b, a, b); /* dmin */
}
static inline fbSweV4 vabs(fbSweV4 a) {
    const fbSweM4 nosign = {LLONG_MAX, LLONG_MAX, LLONG_MAX, LLONG_MAX};
    return (fbSweV4)((fbSweM4)a & nosign);
}
static inline fbSweV4 vsqrt(fbSweV4 a) {
    fbSweV4 r;
    for (int l = 0; l < 4; ++l) {
        r[l] = sqrt(a[l]);
    }
    return r;
}
/* The four values at p: a row's last block reads past the row, into the next cells or the
 * arrays' zeroed padding (PAD); its lanes beyond the row are not stored or kept. */
static inline fbSweV4 vload(const double* p) {
    fbSweV4 v;
    memcpy(&v, p, sizeof v);
    return v;
}
static inline void vstore(double* p, fbSweV4 v, int m) {
    if (m == 4) {
        memcpy(p, &v, sizeof v);
    } else {
        for (int l = 0; l < m; ++l) {
            p[l] = v[l];
        }
    }
}

/* base[idx .. idx + m - 1] in lanes 0 .. m - 1 (the others as vload), an index outside
 * base[0 .. n - 1] giving zero. */
static inline fbSweV4 vload_in(const double* base, int idx, int m, int n) {
    if (idx >= 0 && idx + m <= n) {
        return vload(base + idx);
    }
    double x[4];
    for (int l = 0; l < 4; ++l) {
        x[l] = l < m && idx + l >= 0 && idx + l < n ? base[idx + l] : 0.0;
    }
    fbSweV4 v;
    memcpy(&v, x, sizeof v);
    return v;
}

/* -1 in lane l < m where byte p[l] is not zero, else 0. */
static inline fbSweM4 vflag(const unsigned char* p, int m) {
    long long b[4];
    for (int l = 0; l < 4; ++l) {
        b[l] = l < m && p[l] ? -1 : 0;
    }
    const fbSweM4 v = {b[0], b[1], b[2], b[3]};
    return v;
}

/* x where m, else +0. */
static inline fbSweV4 vkeep(fbSweM4 m, fbSweV4 x) {
    return (fbSweV4)((fbSweM4)x & m);
}

/* minmod lane by lane, as minmod. */
static inline fbSweV4 vminmod(fbSweV4 a, fbSweV4 b) {
    const fbSweM4 sign = {LLONG_MIN, LLONG_MIN, LLONG_MIN, LLONG_MIN};
    const fbSweV4 half = {0.5, 0.5, 0.5, 0.5};
    fbSweV4 fa = vabs(a), fb = vabs(b);
    fbSweV4 sa = (fbSweV4)(((fbSweM4)a & sign) | (fbSweM4)half);
    fbSweV4 sb = (fbSweV4)(((fbSweM4)b & sign) | (fbSweM4)half);
    return (sa + sb) * vmin(fa, fb);
}

/* The faces t .. t + m - 1 of inner_fluxes' run. */
static inline __attribute__((always_inline)) void face_block(const double* const* P, int a, int b,
                                                             int fi, int m, const double* kappa,
                                                             const double* aperture, double len,
                                                             double g, const FaceFlux* F) {
    const fbSweV4 zero = {0.0, 0.0, 0.0, 0.0};
    {
        /* The depths at the face over the higher of the two beds. */
        fbSweV4 hl = vload(P[1] + a), hr = vload(P[0] + b);
        fbSweV4 bl = vload(P[3] + a) - hl, br = vload(P[2] + b) - hr;
        fbSweV4 ul = vload(P[5] + a), ur = vload(P[4] + b);
        fbSweV4 vl = vload(P[7] + a), vr = vload(P[6] + b);
        fbSweV4 ap = vload(aperture + fi);
        fbSweV4 bm = vmax(bl, br);
        fbSweV4 hls = vmax(zero, hl + bl - bm), hrs = vmax(zero, hr + br - bm);

        /* HLL between (hls, ul, vl) and (hrs, ur, vr): the wave speeds (a dry side takes the
         * other's dry front), the flux of the side a supersonic flow comes from or the
         * averaged one; zero when both sides are dry. */
        fbSweV4 cl = vsqrt(g * hls), cr = vsqrt(g * hrs);
        fbSweM4 ldry = hls <= 0.0, rdry = hrs <= 0.0;
        fbSweV4 sl = vsel(ldry, ur - 2.0 * cr, vsel(rdry, ul - cl, vmin(ul - cl, ur - cr)));
        fbSweV4 sr = vsel(ldry, ur + cr, vsel(rdry, ul + 2.0 * cl, vmax(ul + cl, ur + cr)));
        fbSweV4 ql = hls * ul, qr = hrs * ur;
        fbSweV4 pl = 0.5 * g * hls * hls, pr = 0.5 * g * hrs * hrs;
        fbSweV4 inv = 1.0 / (sr - sl);
        fbSweV4 mh = (sr * ql - sl * qr + sl * sr * (hrs - hls)) * inv;
        fbSweV4 nh = (sr * (ql * ul + pl) - sl * (qr * ur + pr) + sl * sr * (qr - ql)) * inv;
        fbSweM4 left = sl >= 0.0, right = sr <= 0.0, both = ldry & rdry;
        fbSweV4 fm = vsel(left, ql, vsel(right, qr, mh));
        fbSweV4 fn = vsel(left, ql * ul + pl, vsel(right, qr * ur + pr, nh));
        fbSweV4 ft = fm * vsel(fm >= 0.0, vl, vr);
        fbSweV4 sm = vmax(vabs(sl), vabs(sr));
        fm = vsel(both, zero, fm);
        fn = vsel(both, zero, fn);
        ft = vsel(both, zero, ft);
        sm = vsel(both, zero, sm);

        /* The normal momentum each side takes; nothing at all when both cells are dry. */
        fbSweV4 ka = vload(kappa + a), kb = vload(kappa + b);
        fbSweV4 gl = ka * len * 0.5 * g * hl * hl + ap * (fn - 0.5 * g * hls * hls);
        fbSweV4 gr = kb * len * 0.5 * g * hr * hr + ap * (fn - 0.5 * g * hrs * hrs);
        fbSweM4 dry = (hl <= 0.0) & (hr <= 0.0);
        vstore(F->m + fi, vsel(dry, zero, ap * fm), m);
        vstore(F->gl + fi, vsel(dry, zero, gl), m);
        vstore(F->gr + fi, vsel(dry, zero, gr), m);
        vstore(F->t + fi, vsel(dry, zero, ap * ft), m);
        vstore(F->r + fi, vsel(dry, zero, ap * sm), m);
    }
}

FB_SWE_CLONES static void inner_fluxes(int n, const double* const* P, int a0, int b0, int f0,
                                       const double* kappa, const double* aperture, double len,
                                       double g, const FaceFlux* F) {
    int t = 0;
    for (; t + 4 <= n; t += 4) {
        face_block(P, a0 + t, b0 + t, f0 + t, 4, kappa, aperture, len, g, F);
    }
    if (t < n) {
        face_block(P, a0 + t, b0 + t, f0 + t, n - t, kappa, aperture, len, g, F);
    }
}
#else
static void inner_fluxes(int n, const double* const* P, int a0, int b0, int f0, const double* kappa,
                         const double* aperture, double len, double g, const FaceFlux* F) {
    const double* restrict hA = P[1] + a0;
    const double* restrict eA = P[3] + a0;
    const double* restrict uA = P[5] + a0;
    const double* restrict vA = P[7] + a0;
    const double* restrict hB = P[0] + b0;
    const double* restrict eB = P[2] + b0;
    const double* restrict uB = P[4] + b0;
    const double* restrict vB = P[6] + b0;
    const double* restrict kA = kappa + a0;
    const double* restrict kB = kappa + b0;
    const double* restrict ap = aperture + f0;
    double* restrict om = F->m + f0;
    double* restrict ogl = F->gl + f0;
    double* restrict ogr = F->gr + f0;
    double* restrict ot = F->t + f0;
    double* restrict orate = F->r + f0;
    for (int t = 0; t < n; ++t) {
        /* The depths at the face over the higher of the two beds. */
        double hl = hA[t], hr = hB[t];
        double bl = eA[t] - hl, br = eB[t] - hr, ul = uA[t], ur = uB[t], vl = vA[t], vr = vB[t];
        double bm = dmax(bl, br);
        double hls = dmax(0.0, hl + bl - bm), hrs = dmax(0.0, hr + br - bm);

        /* HLL between (hls, ul, vl) and (hrs, ur, vr): the wave speeds (a dry side takes the
         * other's dry front), the flux of the side a supersonic flow comes from or the
         * averaged one; zero when both sides are dry. */
        double cl = sqrt(g * hls), cr = sqrt(g * hrs);
        int ldry = hls <= 0.0, rdry = hrs <= 0.0;
        double sl = ldry ? ur - 2.0 * cr : (rdry ? ul - cl : dmin(ul - cl, ur - cr));
        double sr = ldry ? ur + cr : (rdry ? ul + 2.0 * cl : dmax(ul + cl, ur + cr));
        double ql = hls * ul, qr = hrs * ur;
        double pl = 0.5 * g * hls * hls, pr = 0.5 * g * hrs * hrs;
        double inv = 1.0 / (sr - sl);
        double mh = (sr * ql - sl * qr + sl * sr * (hrs - hls)) * inv;
        double nh = (sr * (ql * ul + pl) - sl * (qr * ur + pr) + sl * sr * (qr - ql)) * inv;
        double fm = sl >= 0.0 ? ql : (sr <= 0.0 ? qr : mh);
        double fn = sl >= 0.0 ? ql * ul + pl : (sr <= 0.0 ? qr * ur + pr : nh);
        double ft = fm * (fm >= 0.0 ? vl : vr);
        double sm = dmax(fabs(sl), fabs(sr));
        int both = ldry & rdry;
        fm = both ? 0.0 : fm;
        fn = both ? 0.0 : fn;
        ft = both ? 0.0 : ft;
        sm = both ? 0.0 : sm;

        /* The normal momentum each side takes; nothing at all when both cells are dry. */
        double gl = kA[t] * len * 0.5 * g * hl * hl + ap[t] * (fn - 0.5 * g * hls * hls);
        double gr = kB[t] * len * 0.5 * g * hr * hr + ap[t] * (fn - 0.5 * g * hrs * hrs);
        int dry = (hl <= 0.0) & (hr <= 0.0);
        om[t] = dry ? 0.0 : ap[t] * fm;
        ogl[t] = dry ? 0.0 : gl;
        ogr[t] = dry ? 0.0 : gr;
        ot[t] = dry ? 0.0 : ap[t] * ft;
        orate[t] = dry ? 0.0 : ap[t] * sm;
    }
}
#endif

/* Momentum flux of a wall beyond its pressure: the HLL flux against the mirrored state less
 * g h^2 / 2; un is the velocity towards the wall [m/s]. */
static inline double wall_excess(double h, double un, double g, double* s) {
    double c = sqrt(g * h);
    *s = fabs(un) + c;
    return h * un * (un + *s);
}

/* ---- Model construction ---------------------------------------------------------------- */

static fbStatus fail(char* msg, size_t msg_size, fbStatus st, const char* text) {
    if (msg && msg_size) {
        snprintf(msg, msg_size, "%s", text);
    }
    return st;
}

void fb_swe_destroy(fbSwe* s) {
    if (!s) {
        return;
    }
    fb_cells_destroy(s->cells);
    free(s->fluid);
    free(s->inner);
    free(s->cap);
    free(s->inv_cap);
    free(s->kappa);
    free(s->xtype);
    free(s->xap);
    free(s->cut_lo);
    free(s->cut_hi);
    free(s->cut_dir);
    free(s->cut_closed);
    free(s->cut_i);
    free(s->cut_j);
    free(s->xprobe);
    free(s->ytype);
    free(s->yap);
    free(s->yprobe);
    free(s->px);
    free(s->py);
    free(s->pan);
    free(s->probe_ci);
    free(s->probe_cj);
    free(s->geo_x);
    free(s->geo_y);
    free(s->geo_area);
    free(s->wet_idx);
    free(s->wet_x);
    free(s->wet_y);
    free(s->wet_cap);
    free(s->wet_r);
    free(s->cx);
    free(s->cy);
    free(s);
}

/* Allocates the arrays of an nx by ny grid whose cells are already in s->cells. */
static fbStatus alloc_grid(fbSwe* s) {
    int nx = s->nx, ny = s->ny, n = nx * ny;
    size_t nxf = (size_t)(nx + 1) * ny, nyf = (size_t)nx * (ny + 1);
    s->n = n;
    s->fluid = calloc((size_t)n, 1);
    s->inner = calloc((size_t)n, 1);
    s->cap = calloc((size_t)n, sizeof *s->cap);
    s->inv_cap = calloc((size_t)n + PAD, sizeof *s->inv_cap);
    s->kappa = calloc((size_t)n + PAD, sizeof *s->kappa);
    s->xtype = calloc(nxf, 1);
    s->xap = calloc(nxf + PAD, sizeof *s->xap);
    s->xprobe = malloc(nxf * sizeof *s->xprobe);
    s->ytype = calloc(nyf, 1);
    s->yap = calloc(nyf + PAD, sizeof *s->yap);
    s->yprobe = malloc(nyf * sizeof *s->yprobe);
    /* At most one probe per face. */
    s->px = malloc((nxf + nyf) * sizeof *s->px);
    s->py = malloc((nxf + nyf) * sizeof *s->py);
    s->pan = malloc((nxf + nyf) * sizeof *s->pan);
    s->probe_ci = malloc((nxf + nyf) * sizeof *s->probe_ci);
    s->probe_cj = malloc((nxf + nyf) * sizeof *s->probe_cj);
    s->geo_x = malloc((size_t)n * sizeof *s->geo_x);
    s->geo_y = malloc((size_t)n * sizeof *s->geo_y);
    s->geo_area = malloc((size_t)n * sizeof *s->geo_area);
    s->wet_idx = malloc((size_t)n * sizeof *s->wet_idx);
    s->wet_x = malloc((size_t)n * sizeof *s->wet_x);
    s->wet_y = malloc((size_t)n * sizeof *s->wet_y);
    s->wet_cap = malloc((size_t)n * sizeof *s->wet_cap);
    s->wet_r = malloc((size_t)n * 12 * sizeof *s->wet_r);
    s->cx = calloc((size_t)n + PAD, sizeof *s->cx);
    s->cy = calloc((size_t)n + PAD, sizeof *s->cy);
    if (!s->fluid || !s->inner || !s->cap || !s->inv_cap || !s->kappa || !s->xtype || !s->xap ||
        !s->xprobe || !s->ytype || !s->yap || !s->yprobe || !s->px || !s->py || !s->pan ||
        !s->probe_ci || !s->probe_cj || !s->geo_x || !s->geo_y || !s->geo_area || !s->wet_idx ||
        !s->wet_x || !s->wet_y || !s->wet_cap || !s->wet_r || !s->cx || !s->cy) {
        return FB_ERR_NOMEM;
    }
    for (size_t f = 0; f < nxf; ++f) {
        s->xprobe[f] = -1;
    }
    for (size_t f = 0; f < nyf; ++f) {
        s->yprobe[f] = -1;
    }
    return FB_OK;
}

/* Outward unit normal of the plan outline nearest to (x, y). */
static void outline_normal(const fbPontoonDef* p, double x, double y, double* nx, double* ny) {
    double hb = 0.5 * p->beam, hl = 0.5 * p->length;
    if (p->shape == FB_SHAPE_CIRCTANGLE && fabs(y) > hl - hb) {
        double cy = y > 0.0 ? hl - hb : -(hl - hb);
        double r = hypot(x, y - cy);
        *nx = r > 0.0 ? x / r : 0.0;
        *ny = r > 0.0 ? (y - cy) / r : (y > 0.0 ? 1.0 : -1.0);
        return;
    }
    /* A rectangle (or the straight sides): the nearer side. */
    if (hb - fabs(x) <= hl - fabs(y)) {
        *nx = x > 0.0 ? 1.0 : -1.0;
        *ny = 0.0;
    } else {
        *nx = 0.0;
        *ny = y > 0.0 ? 1.0 : -1.0;
    }
}

/* Classifies the face between fluid cell `a` and neighbour `b` (-1: outside the grid): an edge
 * when b is outside the grid or mostly outside the plan, a wall otherwise (a column). */
static int is_edge_neighbour(const fbSwe* s, int b) {
    if (b < 0) {
        return 1;
    }
    return s->cells->bottom_area[b] < 0.5 * s->dx * s->dy;
}

/* Sets the faces from the fluid mask: types, apertures and, for edge faces, probes. `p` may be
 * NULL (a channel: all boundaries are walls). */
static void build_faces(fbSwe* s, const fbPontoonDef* p, const fbDeckModelDef* model) {
    int nx = s->nx, ny = s->ny;
    double area = s->dx * s->dy;
    const fbCells* c = s->cells;
    double bow_start = p ? 0.5 * p->length - fb_pontoon_bow_length(p) : 0.0;
    s->probe_count = 0;
    s->edge_length = 0.0;

    /* The fraction of each fluid cell that is deck, at most 1. */
#define PHI(i) dmin(1.0, c->deck_area[i] / area)

    for (int dir = 0; dir < 2; ++dir) {
        int fnx = dir == 0 ? nx + 1 : nx, fny = dir == 0 ? ny : ny + 1;
        unsigned char* type = dir == 0 ? s->xtype : s->ytype;
        double* ap = dir == 0 ? s->xap : s->yap;
        int* probe = dir == 0 ? s->xprobe : s->yprobe;
        double len = dir == 0 ? s->dy : s->dx;
        for (int j = 0; j < fny; ++j) {
            for (int i = 0; i < fnx; ++i) {
                int f = i + fnx * j;
                /* The cells on the low and high side of the face (-1 outside the grid). */
                int lo, hi;
                if (dir == 0) {
                    lo = i > 0 ? (i - 1) + nx * j : -1;
                    hi = i < nx ? i + nx * j : -1;
                } else {
                    lo = j > 0 ? i + nx * (j - 1) : -1;
                    hi = j < ny ? i + nx * j : -1;
                }
                int flo = lo >= 0 && s->fluid[lo], fhi = hi >= 0 && s->fluid[hi];
                if (flo && fhi) {
                    type[f] = FACE_INNER;
                    s->inner[lo] |= (unsigned char)(dir == 0 ? 2u : 8u);
                    s->inner[hi] |= (unsigned char)(dir == 0 ? 1u : 4u);
                    ap[f] = len * dmin(PHI(lo), PHI(hi));
                    continue;
                }
                if (!flo && !fhi) {
                    type[f] = FACE_NONE;
                    continue;
                }
                int a = flo ? lo : hi, b = flo ? hi : lo;
                if (!p || s->def.edge == FB_SWE_EDGE_WALL || !is_edge_neighbour(s, b)) {
                    type[f] = flo ? FACE_WALL_LO : FACE_WALL_HI;
                    ap[f] = 0.0;
                    continue;
                }
                /* An edge face: its probe at the midpoint, its aperture weighted by the
                 * outline's normal so that the staircase has the outline's length. */
                double fx = dir == 0 ? c->x[a] + (flo ? 0.5 : -0.5) * s->dx : c->x[a];
                double fy = dir == 0 ? c->y[a] : c->y[a] + (flo ? 0.5 : -0.5) * s->dy;
                double onx, ony;
                outline_normal(p, fx, fy, &onx, &ony);
                double w = fabs(dir == 0 ? onx : ony);
                type[f] = flo ? FACE_EDGE_LO : FACE_EDGE_HI;
                ap[f] = len * w;
                int k = s->probe_count++;
                probe[f] = k;
                s->probe_ci[k] = a % nx;
                s->probe_cj[k] = a / nx;
                s->px[k] = fx;
                s->py[k] = fy;
                /* nu as the cell model takes it (deck.c): constant, the tables by the probe's
                 * region (auto period and heading not resolved: 5.2 s and 0 deg), or 1 when
                 * the wave field amplifies each component. */
                double nu = model->nu;
                if (model->nu_mode == FB_NU_TABLE) {
                    fbRegion region = fabs(fy) > bow_start ? FB_REGION_BOW : FB_REGION_SIDE;
                    double period = model->nu_period > 0.0 ? model->nu_period : 5.2;
                    double heading = isnan(model->nu_heading) ? 0.0 : model->nu_heading;
                    nu = fb_nu_table(region, period, heading, NULL);
                } else if (model->nu_mode == FB_NU_PER_COMPONENT) {
                    nu = 1.0;
                }
                s->pan[k] = model->alpha * nu;
                s->edge_length += ap[f];
            }
        }
    }
#undef PHI
}

/* The list of inner faces with a closed part (see fbSwe.cut_count). */
static fbStatus build_cut_faces(fbSwe* s) {
    int nx = s->nx, ny = s->ny;
    for (int pass = 0; pass < 2; ++pass) {
        int count = 0;
        for (int dir = 0; dir < 2; ++dir) {
            int fnx = dir == 0 ? nx + 1 : nx, fny = dir == 0 ? ny : ny + 1;
            const unsigned char* type = dir == 0 ? s->xtype : s->ytype;
            const double* ap = dir == 0 ? s->xap : s->yap;
            double len = dir == 0 ? s->dy : s->dx;
            for (int j = 0; j < fny; ++j) {
                for (int i = 0; i < fnx; ++i) {
                    int f = i + fnx * j;
                    if (type[f] != FACE_INNER || !(len - ap[f] > 1e-12 * len)) {
                        continue;
                    }
                    if (pass == 1) {
                        s->cut_lo[count] = dir == 0 ? (i - 1) + nx * j : i + nx * (j - 1);
                        s->cut_hi[count] = i + nx * j;
                        s->cut_i[count] = i;
                        s->cut_j[count] = j;
                        s->cut_dir[count] = (unsigned char)dir;
                        s->cut_closed[count] = len - ap[f];
                    }
                    ++count;
                }
            }
        }
        if (pass == 0) {
            size_t m = (size_t)(count > 0 ? count : 1);
            s->cut_count = count;
            s->cut_lo = malloc(m * sizeof *s->cut_lo);
            s->cut_hi = malloc(m * sizeof *s->cut_hi);
            s->cut_dir = malloc(m);
            s->cut_i = malloc(m * sizeof *s->cut_i);
            s->cut_j = malloc(m * sizeof *s->cut_j);
            s->cut_closed = malloc(m * sizeof *s->cut_closed);
            if (!s->cut_lo || !s->cut_hi || !s->cut_dir || !s->cut_closed || !s->cut_i ||
                !s->cut_j) {
                return FB_ERR_NOMEM;
            }
        }
    }
    return FB_OK;
}

/* Capacities: fluid cells keep their deck area; cut cells below phi_min give theirs to the
 * fluid neighbour with the most deck (4-neighbours first, then diagonal). */
static void build_capacities(fbSwe* s) {
    int nx = s->nx, ny = s->ny;
    double area = s->dx * s->dy;
    const fbCells* c = s->cells;
    for (int i = 0; i < s->n; ++i) {
        s->fluid[i] = c->deck_area[i] > 0.0 && c->deck_area[i] >= s->def.phi_min * area;
        s->cap[i] = s->fluid[i] ? c->deck_area[i] : 0.0;
    }
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            int k = i + nx * j;
            if (s->fluid[k] || c->deck_area[k] <= 0.0) {
                continue;
            }
            int best = -1;
            for (int pass = 0; pass < 2 && best < 0; ++pass) {
                for (int dj = -1; dj <= 1; ++dj) {
                    for (int di = -1; di <= 1; ++di) {
                        int diag = di != 0 && dj != 0;
                        if ((di == 0 && dj == 0) || diag != pass) {
                            continue;
                        }
                        int ii = i + di, jj = j + dj;
                        if (ii < 0 || ii >= nx || jj < 0 || jj >= ny) {
                            continue;
                        }
                        int m = ii + nx * jj;
                        if (s->fluid[m] && (best < 0 || c->deck_area[m] > c->deck_area[best])) {
                            best = m;
                        }
                    }
                }
            }
            if (best >= 0) {
                s->cap[best] += c->deck_area[k];
            } else {
                s->lost_area += c->deck_area[k];
            }
        }
    }
    s->deck_area = 0.0;
    s->fluid_count = 0;
    for (int i = 0; i < s->n; ++i) {
        s->inv_cap[i] = s->fluid[i] ? 1.0 / s->cap[i] : 0.0;
        s->kappa[i] = s->cap[i] / area;
        s->deck_area += s->cap[i];
        s->fluid_count += s->fluid[i];
    }
    memcpy(s->cx, c->x, (size_t)s->n * sizeof *s->cx);
    memcpy(s->cy, c->y, (size_t)s->n * sizeof *s->cy);
    s->geo_count = s->wet_count = 0;
    for (int i = 0; i < s->n; ++i) {
        if (c->bottom_area[i] <= 0.0) {
            continue;
        }
        int g = s->geo_count++;
        s->geo_x[g] = c->x[i];
        s->geo_y[g] = c->y[i];
        s->geo_area[g] = c->bottom_area[i];
        if (s->fluid[i]) {
            int w = s->wet_count++;
            s->wet_idx[w] = i;
            s->wet_x[w] = c->x[i];
            s->wet_y[w] = c->y[i];
            s->wet_cap[w] = s->cap[i];
            double x = c->x[i], y = c->y[i];
            const double r[12] = {x, y, -x, 1.0, y, y, -x, -x, 1.0, 1.0, 1.0, x};
            memcpy(s->wet_r + 12 * (size_t)w, r, sizeof r);
        }
    }
}

/* Checks the parameters; writes "model.swe.key: sentence" on failure. */
static fbStatus check_def(const fbSweDef* d, char* msg, size_t msg_size) {
    char text[200];
    if (!(isfinite(d->dx) && d->dx >= 0.01 && d->dx <= 10.0)) {
        snprintf(text, sizeof text, "model.swe.dx: must be in [0.01, 10] m, got %g", d->dx);
    } else if (!(isfinite(d->cfl) && d->cfl > 0.0 && d->cfl <= 0.5)) {
        snprintf(text, sizeof text, "model.swe.cfl: must be in (0, 0.5], got %g", d->cfl);
    } else if (d->reconstruction != FB_SWE_FIRST_ORDER &&
               d->reconstruction != FB_SWE_MUSCL_MINMOD) {
        snprintf(text, sizeof text, "model.swe.reconstruction: unknown value %d",
                 (int)d->reconstruction);
    } else if (d->scheme != FB_SWE_HEUN && d->scheme != FB_SWE_HANCOCK) {
        snprintf(text, sizeof text, "model.swe.scheme: unknown value %d", (int)d->scheme);
    } else if (d->edge != FB_SWE_EDGE_OPEN && d->edge != FB_SWE_EDGE_WALL) {
        snprintf(text, sizeof text, "model.swe.edge: unknown value %d", (int)d->edge);
    } else if (!(isfinite(d->h_dry) && d->h_dry >= 0.0 && d->h_dry <= 0.1)) {
        snprintf(text, sizeof text, "model.swe.h_dry: must be in [0, 0.1] m, got %g", d->h_dry);
    } else if (!(isfinite(d->h_film) && d->h_film >= d->h_dry && d->h_film <= 0.1)) {
        snprintf(text, sizeof text, "model.swe.h_film: must be in [h_dry, 0.1] m, got %g",
                 d->h_film);
    } else if (!(isfinite(d->phi_min) && d->phi_min >= 0.0 && d->phi_min <= 0.9)) {
        snprintf(text, sizeof text, "model.swe.phi_min: must be in [0, 0.9], got %g", d->phi_min);
    } else if (!(isfinite(d->g_floor) && d->g_floor > 0.0 && d->g_floor <= 1.0)) {
        snprintf(text, sizeof text, "model.swe.g_floor: must be in (0, 1], got %g", d->g_floor);
    } else if (d->max_substeps < 1) {
        snprintf(text, sizeof text, "model.swe.max_substeps: must be >= 1, got %d",
                 d->max_substeps);
    } else {
        return FB_OK;
    }
    return fail(msg, msg_size, FB_ERR_INVALID, text);
}

fbStatus fb_swe_create(const fbPontoonDef* pontoon, const fbSweDef* def,
                       const fbDeckModelDef* model, const fbWaterDef* water, fbSwe** out, char* msg,
                       size_t msg_size) {
    *out = NULL;
    fbStatus st = check_def(def, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }

    /* The deck model's parameters are checked by the cell model's own rules. */
    fbDeck* probe_deck = NULL;
    fbDeckDef one = {0, 1, 1, FB_AREA_EXACT};
    st = fb_deck_create(pontoon, &one, model, water, &probe_deck, msg, msg_size);
    fb_deck_destroy(probe_deck);
    if (st != FB_OK) {
        return st;
    }

    /* The grid: cells of about dx over the plan's bounding box, exact areas. */
    double nxd = ceil(pontoon->beam / def->dx - 1e-9), nyd = ceil(pontoon->length / def->dx - 1e-9);
    st = fb_count_check(nxd * nyd, 4e6, 14.0 * sizeof(double),
                        "model.swe.dx: the number of grid cells (beam / dx) x (length / dx)",
                        "of memory", msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbSwe* s = calloc(1, sizeof *s);
    if (!s) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size,
                       "out of memory for the shallow-water deck model");
    }
    s->def = *def;
    fbDeckDef grid = {1, (int)nxd, (int)nyd, FB_AREA_EXACT};
    st = fb_cells_create(pontoon, &grid, &s->cells, msg, msg_size);
    if (st != FB_OK) {
        free(s);
        return st;
    }
    s->nx = s->cells->nx;
    s->ny = s->cells->ny;
    s->dx = s->cells->cell_dx;
    s->dy = s->cells->cell_dy;
    s->s0 = pontoon->freeboard;
    s->draft = pontoon->draft;
    s->rho = water->density;
    s->g = water->gravity;
    st = alloc_grid(s);
    if (st != FB_OK) {
        fb_swe_destroy(s);
        return st;
    }

    /* Masks, capacities, faces. */
    build_capacities(s);
    build_faces(s, pontoon, model);
    if (build_cut_faces(s) != FB_OK) {
        fb_swe_destroy(s);
        return fail(msg, msg_size, FB_ERR_NOMEM, "out of memory");
    }
    if (s->fluid_count == 0) {
        fb_swe_destroy(s);
        return fail(msg, msg_size, FB_ERR_INVALID,
                    "model.swe.dx: no grid cell carries deck (the columns cover the deck)");
    }
    *out = s;
    return FB_OK;
}

/* A straight channel of n cells of dx along x, one cell wide, walls all round: the 1-D dam
 * break. */
static fbStatus channel_create(int n, double dx, double gravity, const fbSweDef* def, fbSwe** out) {
    fbSwe* s = calloc(1, sizeof *s);
    fbCells* c = calloc(1, sizeof *c);
    if (!s || !c) {
        free(s);
        free(c);
        return FB_ERR_NOMEM;
    }
    s->def = *def;
    s->cells = c;
    c->count = n;
    c->nx = n;
    c->ny = 1;
    c->cell_dx = dx;
    c->cell_dy = dx;
    c->x = malloc((size_t)n * sizeof *c->x);
    c->y = calloc((size_t)n, sizeof *c->y);
    c->deck_area = malloc((size_t)n * sizeof *c->deck_area);
    c->bottom_area = malloc((size_t)n * sizeof *c->bottom_area);
    c->region = calloc((size_t)n, 1);
    s->nx = n;
    s->ny = 1;
    s->dx = dx;
    s->dy = dx;
    s->rho = 1000.0;
    s->g = gravity;
    if (!c->x || !c->y || !c->deck_area || !c->bottom_area || !c->region ||
        alloc_grid(s) != FB_OK) {
        fb_swe_destroy(s);
        return FB_ERR_NOMEM;
    }
    for (int i = 0; i < n; ++i) {
        c->x[i] = (i + 0.5 - 0.5 * n) * dx;
        c->deck_area[i] = c->bottom_area[i] = dx * dx;
    }
    c->deck_total = c->bottom_total = n * dx * dx;
    fbDeckModelDef m = fb_deck_model_def_default();
    build_capacities(s);
    build_faces(s, NULL, &m);
    if (build_cut_faces(s) != FB_OK) {
        fb_swe_destroy(s);
        return FB_ERR_NOMEM;
    }
    *out = s;
    return FB_OK;
}

const fbCells* fb_swe_cells(const fbSwe* s) {
    return s->cells;
}

int fb_swe_probe_count(const fbSwe* s) {
    return s->probe_count;
}

void fb_swe_probes(const fbSwe* s, double* x, double* y) {
    memcpy(x, s->px, (size_t)s->probe_count * sizeof *x);
    memcpy(y, s->py, (size_t)s->probe_count * sizeof *y);
}

int fb_swe_fluid_cells(const fbSwe* s) {
    return s->fluid_count;
}

double fb_swe_deck_area(const fbSwe* s) {
    return s->deck_area;
}

double fb_swe_edge_length(const fbSwe* s) {
    return s->edge_length;
}

/* ---- State ------------------------------------------------------------------------------ */

void fb_swe_state_destroy(fbSweState* st) {
    if (!st) {
        return;
    }
    double* arrays[] = {st->h,   st->hu,   st->hv,  st->prev_zeta, st->h1,  st->hu1,
                        st->hv1, st->rm0,  st->rx0, st->ry0,       st->rm1, st->rx1,
                        st->ry1, st->rate, st->rec, st->pu,        st->pv,  st->pe};
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; ++k) {
        free(arrays[k]);
    }
    double* faces[] = {st->xf.m, st->xf.gl, st->xf.gr, st->xf.t, st->xf.r,
                       st->yf.m, st->yf.gl, st->yf.gr, st->yf.t, st->yf.r};
    for (size_t k = 0; k < sizeof faces / sizeof faces[0]; ++k) {
        free(faces[k]);
    }
    free(st->wmin);
    free(st->wmax);
    free(st->emin);
    free(st->emax);
    free(st->lo);
    free(st->hi);
    free(st);
}

fbSweState* fb_swe_state_create(const fbSwe* s) {
    fbSweState* st = calloc(1, sizeof *st);
    if (!st) {
        return NULL;
    }
    size_t n = (size_t)s->n, ny = (size_t)s->ny;
    st->n = s->n;
    st->np = s->probe_count;
    st->ny = s->ny;
    double** arrays[] = {&st->h,    &st->hu,  &st->hv,  &st->h1,  &st->hu1, &st->hv1,
                         &st->rm0,  &st->rx0, &st->ry0, &st->rm1, &st->rx1, &st->ry1,
                         &st->rate, &st->pu,  &st->pv,  &st->pe};
    int ok = 1;
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; ++k) {
        *arrays[k] = calloc(n + PAD, sizeof(double));
        ok = ok && *arrays[k];
    }
    st->rec = calloc(n * REC + PAD, sizeof(double));
    if (st->rec) {
        for (int q = 0; q < REC; ++q) {
            st->rp[q] = st->rec + (size_t)q * n;
        }
    }
    size_t nxf = (size_t)(s->nx + 1) * ny, nyf = (size_t)s->nx * (ny + 1);
    FaceFlux* fx[] = {&st->xf, &st->yf};
    for (int d = 0; d < 2; ++d) {
        double** faces[] = {&fx[d]->m, &fx[d]->gl, &fx[d]->gr, &fx[d]->t, &fx[d]->r};
        for (size_t k = 0; k < sizeof faces / sizeof faces[0]; ++k) {
            *faces[k] = calloc((d == 0 ? nxf : nyf) + PAD, sizeof(double));
            ok = ok && *faces[k];
        }
    }
    st->prev_zeta = calloc((size_t)(st->np > 0 ? st->np : 1), sizeof(double));
    int** ints[] = {&st->wmin, &st->wmax, &st->emin, &st->emax, &st->lo, &st->hi};
    for (size_t k = 0; k < sizeof ints / sizeof ints[0]; ++k) {
        *ints[k] = calloc(ny, sizeof(int));
        ok = ok && *ints[k];
    }
    if (!ok || !st->rec || !st->prev_zeta) {
        fb_swe_state_destroy(st);
        return NULL;
    }
    for (int j = 0; j < s->ny; ++j) {
        st->wmin[j] = st->emin[j] = INT_MAX;
        st->wmax[j] = st->emax[j] = -1;
    }
    return st;
}

void fb_swe_state_copy(fbSweState* dst, const fbSweState* src) {
    if (dst == src) {
        return;
    }
    size_t n = (size_t)src->n;
    dst->t = src->t;
    memcpy(dst->h, src->h, n * sizeof *dst->h);
    memcpy(dst->hu, src->hu, n * sizeof *dst->hu);
    memcpy(dst->hv, src->hv, n * sizeof *dst->hv);
    dst->has_prev = src->has_prev;
    memcpy(dst->prev_eta, src->prev_eta, sizeof dst->prev_eta);
    memcpy(dst->prev_acc, src->prev_acc, sizeof dst->prev_acc);
    memcpy(dst->prev_ext, src->prev_ext, sizeof dst->prev_ext);
    if (src->np > 0) {
        memcpy(dst->prev_zeta, src->prev_zeta, (size_t)src->np * sizeof *dst->prev_zeta);
    }
    dst->inflow = src->inflow;
    dst->outflow = src->outflow;
    dst->substeps = src->substeps;
    dst->floored = src->floored;
    dst->rejected = src->rejected;
    dst->rmax_last = src->rmax_last;
}

void fb_swe_state_set(const fbSwe* s, fbSweState* st, const double* h, const double* u,
                      const double* v) {
    for (int i = 0; i < s->n; ++i) {
        double d = s->fluid[i] && h[i] > 0.0 ? h[i] : 0.0;
        st->h[i] = d;
        st->hu[i] = u && s->fluid[i] ? d * u[i] : 0.0;
        st->hv[i] = v && s->fluid[i] ? d * v[i] : 0.0;
    }
    st->has_prev = 0;
    st->inflow = st->outflow = 0.0;
}

void fb_swe_state_get(const fbSwe* s, const fbSweState* st, double* h, double* u, double* v) {
    for (int i = 0; i < s->n; ++i) {
        double d = st->h[i];
        int wet = d > s->def.h_dry && d > 0.0;
        if (h) {
            h[i] = d;
        }
        if (u) {
            u[i] = wet ? st->hu[i] / d : 0.0;
        }
        if (v) {
            v[i] = wet ? st->hv[i] / d : 0.0;
        }
    }
}

void fb_swe_state_mass(const fbSwe* s, const fbSweState* st, double* water, double* inflow,
                       double* outflow) {
    if (water) {
        double vol = 0.0;
        for (int i = 0; i < s->n; ++i) {
            vol += s->cap[i] * st->h[i];
        }
        *water = s->rho * vol;
    }
    if (inflow) {
        *inflow = s->rho * st->inflow;
    }
    if (outflow) {
        *outflow = s->rho * st->outflow;
    }
}

void fb_swe_state_counters(const fbSweState* st, double* t, long* substeps, long* floored,
                           long* rejected) {
    if (t) {
        *t = st->t;
    }
    if (substeps) {
        *substeps = st->substeps;
    }
    if (floored) {
        *floored = st->floored;
    }
    if (rejected) {
        *rejected = st->rejected;
    }
}

/* ---- The scheme ------------------------------------------------------------------------ */

#if !FB_SWE_VECTOR
/* Without branches (the signs of film slopes are unpredictable): s is 1 or -1 when a and b have
 * one sign, 0 when they differ or one is zero; the result equals the branching form exactly. */
static inline double minmod(double a, double b) {
    double fa = fabs(a), fb = fabs(b);
    double s = copysign(0.5, a) + copysign(0.5, b);
    return s * (fa < fb ? fa : fb);
}
#endif

/* Elevation of the water outside above the deck edge at probe k [m]: alpha nu zeta - z_p - s0
 * (eqs. 3-5 at the edge). */
static inline double outside_depth(const fbSwe* s, const Forcing* f, int k) {
    double z = f->zeta0[k] + f->w * (f->zeta1[k] - f->zeta0[k]);
    double zp = f->eta[0] + s->py[k] * f->eta[1] - s->px[k] * f->eta[2];
    return s->pan[k] * z - zp - s->s0;
}

/* 1 if cell (i, j) lies in the active range of the sub-step; cells outside are dry. */
static inline int active(const fbSweState* st, int i, int j) {
    return j >= 0 && j < st->ny && i >= st->lo[j] && i <= st->hi[j];
}

#if FB_SWE_VECTOR
/* predict's step of four cells' face values R (hk, uk, vk: depth and velocities; fl: the fluid
 * cells): every value is kept or moved where the scalar form keeps or moves it. */
static inline __attribute__((always_inline)) void vpredict(fbSweV4 R[REC], fbSweV4 hk, fbSweV4 uk,
                                                           fbSweV4 vk, fbSweM4 fl, double ix,
                                                           double iy, double g, double hfilm,
                                                           double half) {
    static const int dq[REC] = {0, 0, 0, 0, 1, 1, 2, 2, 0, 0, 0, 0, 2, 2, 1, 1}; /* dh du dv */
    fbSweV4 hx = (R[1] - R[0]) * ix, ex = (R[3] - R[2]) * ix;
    fbSweV4 ux = (R[5] - R[4]) * ix, vx = (R[7] - R[6]) * ix;
    fbSweV4 hy = (R[9] - R[8]) * iy, ey = (R[11] - R[10]) * iy;
    fbSweV4 vy = (R[13] - R[12]) * iy, uy = (R[15] - R[14]) * iy;
    fbSweV4 d[3];
    d[0] = -half * (uk * hx + hk * ux + vk * hy + hk * vy);
    d[1] = -half * (uk * ux + vk * uy + g * ex);
    d[2] = -half * (uk * vx + vk * vy + g * ey);
    fbSweM4 neg =
        (R[0] + d[0] < 0.0) | (R[1] + d[0] < 0.0) | (R[8] + d[0] < 0.0) | (R[9] + d[0] < 0.0);
    fbSweM4 ok = fl & (hk > hfilm) & ~neg;
    for (int q = 0; q < REC; ++q) {
        R[q] = vsel(ok, R[q] + d[dq[q]], R[q]);
    }
}
#endif

/* Reconstructs the face values of the active cells of a state: for each direction the depth,
 * surface eta = h + b, normal and tangential velocity at the low and high face. */
FB_SWE_CLONES static void reconstruct(const fbSwe* s, fbSweState* st, const double* h,
                                      const double* hu, const double* hv, const Forcing* f,
                                      double half) {
    const int nx = s->nx, ny = s->ny, second = s->def.reconstruction == FB_SWE_MUSCL_MINMOD;
    const double hdry = s->def.h_dry, bx = f->bx, by = f->by;
    const double* cx = s->cx;
    const double* cy = s->cy;
    double* restrict pu = st->pu;
    double* restrict pv = st->pv;
    double* restrict pe = st->pe;
    double* const* r = st->rp;

    /* Primitive values of the active cells: velocities and surface eta = h + b (with GCC or
     * Clang four cells at a time, the quotients of dry cells computed and not kept). */
    for (int j = 0; j < ny; ++j) {
#if FB_SWE_VECTOR
        const int hi = st->hi[j];
        const fbSweV4 zero = {0.0, 0.0, 0.0, 0.0};
        for (int i = st->lo[j]; i <= hi; i += 4) {
            const int m = hi + 1 - i < 4 ? hi + 1 - i : 4, k = i + nx * j;
            fbSweV4 hk = vload(h + k);
            fbSweM4 wet = hk > hdry;
            vstore(pu + k, vsel(wet, vload(hu + k) / hk, zero), m);
            vstore(pv + k, vsel(wet, vload(hv + k) / hk, zero), m);
            vstore(pe + k, hk + bx * vload(cx + k) + by * vload(cy + k), m);
        }
#else
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + nx * j;
            double hk = h[k];
            int wet = hk > hdry;
            pu[k] = wet ? hu[k] / hk : 0.0;
            pv[k] = wet ? hv[k] / hk : 0.0;
            pe[k] = hk + bx * cx[k] + by * cy[k];
        }
#endif
    }

    /* Limited slopes from the neighbours joined by open faces and active in this sub-step. */
    for (int j = 0; j < ny; ++j) {
        const int lo = st->lo[j], hi = st->hi[j];
        const int slo = j > 0 ? st->lo[j - 1] : 1, shi = j > 0 ? st->hi[j - 1] : 0;
        const int nlo = j < ny - 1 ? st->lo[j + 1] : 1, nhi = j < ny - 1 ? st->hi[j + 1] : 0;
#if FB_SWE_VECTOR
        /* Four cells at a time: a closed or inactive side takes the cell itself (a zero
         * difference), chosen lane by lane among the loaded neighbours; every active cell is
         * written (a cell without deck is never read: its faces are not inner). */
        const int n = s->n;
        const double ix = 1.0 / s->dx, iy = 1.0 / s->dy;
        for (int i = lo; i <= hi; i += 4) {
            const int m = hi + 1 - i < 4 ? hi + 1 - i : 4, k = i + nx * j;
            long long ib[4];
            for (int l = 0; l < 4; ++l) {
                ib[l] = second && l < m ? s->inner[k + l] : 0;
            }
            const fbSweM4 bits = {ib[0], ib[1], ib[2], ib[3]};
            const fbSweM4 iv = {i, i + 1, i + 2, i + 3};
            fbSweM4 w = ((bits & 1) != 0) & (iv > lo), e = ((bits & 2) != 0) & (iv < hi);
            fbSweM4 so = ((bits & 4) != 0) & (iv >= slo) & (iv <= shi);
            fbSweM4 no = ((bits & 8) != 0) & (iv >= nlo) & (iv <= nhi);
            const double* prim[4] = {h, pe, pu, pv};
            fbSweV4 c[4], sx[4], sy[4];
            for (int v = 0; v < 4; ++v) {
                c[v] = vload(prim[v] + k);
                fbSweV4 vw = vsel(w, vload_in(prim[v], k - 1, m, n), c[v]);
                fbSweV4 ve = vsel(e, vload_in(prim[v], k + 1, m, n), c[v]);
                fbSweV4 vs = vsel(so, vload_in(prim[v], k - nx, m, n), c[v]);
                fbSweV4 vn = vsel(no, vload_in(prim[v], k + nx, m, n), c[v]);
                sx[v] = vminmod(c[v] - vw, ve - c[v]);
                sy[v] = vminmod(c[v] - vs, vn - c[v]);
            }
            /* x faces: r[0..7] = h, eta, u (normal), v (tangential) at west, east; y faces:
             * r[8..15] at south, north with v normal and u tangential. */
            const int xo[4] = {0, 2, 4, 6}, yo[4] = {8, 10, 14, 12};
            fbSweV4 R[REC];
            for (int v = 0; v < 4; ++v) {
                R[xo[v]] = c[v] - 0.5 * sx[v];
                R[xo[v] + 1] = c[v] + 0.5 * sx[v];
                R[yo[v]] = c[v] - 0.5 * sy[v];
                R[yo[v] + 1] = c[v] + 0.5 * sy[v];
            }
            /* MUSCL-Hancock's predictor on the values in hand (predict's step). */
            if (half > 0.0) {
                vpredict(R, c[0], c[2], c[3], vflag(s->fluid + k, m), ix, iy, f->g, s->def.h_film,
                         half);
            }
            for (int q = 0; q < REC; ++q) {
                vstore(r[q] + k, R[q], m);
            }
        }
#else
        (void)half; /* predict runs after reconstruct */
        for (int i = lo; i <= hi; ++i) {
            int k = i + nx * j;
            unsigned m = s->inner[k];
            if (!s->fluid[k]) {
                continue;
            }
            double hk = h[k], ek = pe[k], uk = pu[k], vk = pv[k];
            double shx = 0, sex = 0, sux = 0, svx = 0, shy = 0, sey = 0, suy = 0, svy = 0;
            if (second) {
                /* 0 or 1 without short-circuits (bitwise and of comparisons). */
                int w = (int)(m & 1u) & (i > lo), e = (int)((m >> 1) & 1u) & (i < hi);
                int so = (int)((m >> 2) & 1u) & (i >= slo) & (i <= shi);
                int no = (int)((m >> 3) & 1u) & (i >= nlo) & (i <= nhi);
                /* A closed or inactive side takes the cell itself (a zero difference): index
                 * arithmetic and no loads under conditions, so the loop has no branches. */
                int kw = k - w, ke = k + e, ks = k - so * nx, kn = k + no * nx;
                shx = minmod(hk - h[kw], h[ke] - hk);
                sex = minmod(ek - pe[kw], pe[ke] - ek);
                sux = minmod(uk - pu[kw], pu[ke] - uk);
                svx = minmod(vk - pv[kw], pv[ke] - vk);
                shy = minmod(hk - h[ks], h[kn] - hk);
                sey = minmod(ek - pe[ks], pe[kn] - ek);
                suy = minmod(uk - pu[ks], pu[kn] - uk);
                svy = minmod(vk - pv[ks], pv[kn] - vk);
            }
            /* x faces: r[0..7] = h, eta, u (normal), v (tangential) at west, east; y faces:
             * r[8..15] at south, north with v normal and u tangential. */
            r[0][k] = hk - 0.5 * shx;
            r[1][k] = hk + 0.5 * shx;
            r[2][k] = ek - 0.5 * sex;
            r[3][k] = ek + 0.5 * sex;
            r[4][k] = uk - 0.5 * sux;
            r[5][k] = uk + 0.5 * sux;
            r[6][k] = vk - 0.5 * svx;
            r[7][k] = vk + 0.5 * svx;
            r[8][k] = hk - 0.5 * shy;
            r[9][k] = hk + 0.5 * shy;
            r[10][k] = ek - 0.5 * sey;
            r[11][k] = ek + 0.5 * sey;
            r[12][k] = vk - 0.5 * svy;
            r[13][k] = vk + 0.5 * svy;
            r[14][k] = uk - 0.5 * suy;
            r[15][k] = uk + 0.5 * suy;
        }
#endif
    }
}

/* MUSCL-Hancock's predictor: the face values of the active cells deeper than h_film moved half a
 * sub-step (`half` [s]) ahead by the primitive, quasi-linear shallow-water equations with the
 * cell's limited slopes (the surface slope carries the bed's tilt, so the in-plane body force
 * is in it):
 *   h_t = -(u h_x + h u_x + v h_y + h v_y),  u_t = -(u u_x + v u_y + g eta_x),
 *   v_t = -(u v_x + v v_y + g eta_y).
 * The bed is held over the half step (eta moves with h). A cell whose predicted face depths
 * would turn negative keeps its unpredicted values (positivity), as do thinner cells. At rest
 * (u = v = 0, eta flat) nothing moves: the scheme stays well balanced. With GCC or Clang
 * reconstruct does this step on the values it has computed (vpredict). */
#if !FB_SWE_VECTOR
FB_SWE_CLONES static void predict(const fbSwe* s, fbSweState* st, const double* h, const Forcing* f,
                                  double half) {
    const int nx = s->nx, ny = s->ny;
    const double ix = 1.0 / s->dx, iy = 1.0 / s->dy, g = f->g, hfilm = s->def.h_film;
    double* const* r = st->rp;
    for (int j = 0; j < ny; ++j) {
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + nx * j;
            double hk = h[k];
            if (!s->fluid[k] || !(hk > hfilm)) {
                continue;
            }
            double uk = st->pu[k], vk = st->pv[k];
            double hx = (r[1][k] - r[0][k]) * ix, ex = (r[3][k] - r[2][k]) * ix;
            double ux = (r[5][k] - r[4][k]) * ix, vx = (r[7][k] - r[6][k]) * ix;
            double hy = (r[9][k] - r[8][k]) * iy, ey = (r[11][k] - r[10][k]) * iy;
            double vy = (r[13][k] - r[12][k]) * iy, uy = (r[15][k] - r[14][k]) * iy;
            double dh = -half * (uk * hx + hk * ux + vk * hy + hk * vy);
            double du = -half * (uk * ux + vk * uy + g * ex);
            double dv = -half * (uk * vx + vk * vy + g * ey);
            if (r[0][k] + dh < 0.0 || r[1][k] + dh < 0.0 || r[8][k] + dh < 0.0 ||
                r[9][k] + dh < 0.0) {
                continue;
            }
            r[0][k] += dh;
            r[1][k] += dh;
            r[2][k] += dh;
            r[3][k] += dh;
            r[4][k] += du;
            r[5][k] += du;
            r[6][k] += dv;
            r[7][k] += dv;
            r[8][k] += dh;
            r[9][k] += dh;
            r[10][k] += dh;
            r[11][k] += dh;
            r[12][k] += dv;
            r[13][k] += dv;
            r[14][k] += du;
            r[15][k] += du;
        }
    }
}
#endif

/* Accumulated edge volume rates of one stage [m^3/s]. */
typedef struct EdgeRates {
    double in, out;
} EdgeRates;

/* The wall over the closed part of the partly open inner faces whose two cells are active
 * (those the face loops took): the reaction beyond the cells' own pressure, as at a wall. */
static void cut_walls(const fbSwe* s, fbSweState* st, const Forcing* f) {
    const double g = f->g;
    for (int c = 0; c < s->cut_count; ++c) {
        int a = s->cut_lo[c], b = s->cut_hi[c], dir = s->cut_dir[c];
        int i = s->cut_i[c], j = s->cut_j[c]; /* the high cell's column and row */
        int ja = dir == 0 ? j : j - 1, ia = dir == 0 ? i - 1 : i;
        if (!active(st, ia, ja) || !active(st, i, j)) {
            continue;
        }
        double* const* P = st->rp + 8 * dir;
        double hl = P[1][a], hr = P[0][b], closed = s->cut_closed[c];
        double* n = dir == 0 ? st->rx1 : st->ry1;
        if (hl > 0.0) {
            double sw, ka = s->kappa[a];
            n[a] -= ka * closed * wall_excess(hl, P[5][a], g, &sw);
            st->rate[a] += ka * closed * sw;
        }
        if (hr > 0.0) {
            double sw, kb = s->kappa[b];
            n[b] += kb * closed * wall_excess(hr, -P[4][b], g, &sw);
            st->rate[b] += kb * closed * sw;
        }
    }
}

/* A wall or edge face fidx of fluid cell c, on the cell's high side (lowside = 1: the face's
 * normal points out of the cell) or low side, into F (see FaceFlux). P: the planes of the
 * face's direction. */
static void boundary_face(const fbSwe* s, const FaceFlux* F, int fidx, int type, double ap,
                          double len, int c, int lowside, double* const* P, int probe,
                          const Forcing* f, EdgeRates* er) {
    const double g = f->g;
    double hc = lowside ? P[1][c] : P[0][c];
    double uc = lowside ? P[5][c] : -P[4][c], vc = lowside ? P[7][c] : P[6][c];
    double hout = 0.0;
    int edge = type == FACE_EDGE_LO || type == FACE_EDGE_HI;
    if (edge) {
        hout = outside_depth(s, f, probe);
        hout = hout > 0.0 ? hout : 0.0;
    }
    if (hc <= 0.0 && hout <= 0.0) {
        F->m[fidx] = F->gl[fidx] = F->gr[fidx] = F->t[fidx] = F->r[fidx] = 0.0;
        return;
    }
    double kc = s->kappa[c];
    double pc = 0.5 * g * hc * hc;
    double sw = 0.0, wc = hc > 0.0 ? wall_excess(hc, uc, g, &sw) : 0.0;
    /* Normal momentum flux out of the cell along its outward normal, and mass out. */
    double gout = kc * (len * pc + (len - ap) * wc), mout = 0.0, tout = 0.0, sm = 0.0;
    if (edge) {
        /* Greco's edge: the local dam break between the deck water and the water standing
         * outside above the edge, at rest; sampled at the face. Hydrostatic reconstruction
         * between the cell's bed at the face and the virtual bed at the edge keeps a deck
         * flooded to the outside level at rest, tilted or not. */
        double bc = (lowside ? P[3][c] : P[2][c]) - hc;
        double bf = f->bx * s->px[probe] + f->by * s->py[probe];
        double bm = dmax(bc, bf);
        double hin = dmax(0.0, hc + bc - bm), hos = dmax(0.0, hout + bf - bm);
        double us;
        double hs = fb_swe_riemann(hin, uc, hos, 0.0, 0.0, g, &us);
        mout = hs * us;
        double fn = hs * us * us + 0.5 * g * hs * hs;
        gout += ap * (fn - 0.5 * g * hin * hin);
        tout = mout > 0.0 ? mout * vc : 0.0;
        sm = dmax(fabs(uc) + sqrt(g * hc), 2.0 * sqrt(g * hout));
        sm = dmax(sm, fabs(us) + sqrt(g * hs));
        if (mout > 0.0) {
            er->out += ap * mout;
        } else {
            er->in -= ap * mout;
        }
    }
    /* The cell loses ap mout, ap tout and gout along its outward normal whichever side it is
     * on: -x and x + (-y) are x - y exactly. */
    F->m[fidx] = lowside ? ap * mout : -(ap * mout);
    F->t[fidx] = lowside ? ap * tout : -(ap * tout);
    F->gl[fidx] = F->gr[fidx] = gout;
    F->r[fidx] = ap * sm + kc * (len - ap) * sw;
}

/* The faces fidx = f0 .. f1 - 1 of a run whose face f lies between cells cell0 + (f - f0) -
 * stride (low side) and cell0 + (f - f0) (high side), t0 .. t1 - 1 of them inner-capable (both
 * cells in the grid): the inner fluxes over those, then the others by type (dir 0: x faces,
 * 1: y faces). */
static void face_run(const fbSwe* s, fbSweState* st, int dir, int f0, int f1, int cell0, int t0,
                     int t1, const Forcing* f, EdgeRates* er) {
    const int stride = dir == 0 ? 1 : s->nx;
    const unsigned char* type = dir == 0 ? s->xtype : s->ytype;
    const double* ap = dir == 0 ? s->xap : s->yap;
    const int* probe = dir == 0 ? s->xprobe : s->yprobe;
    const double len = dir == 0 ? s->dy : s->dx;
    double* const* P = st->rp + 8 * dir;
    const FaceFlux* F = dir == 0 ? &st->xf : &st->yf;
    if (t0 < t1) {
        inner_fluxes(t1 - t0, (const double* const*)P, cell0 + (t0 - f0) - stride,
                     cell0 + (t0 - f0), t0, s->kappa, ap, len, f->g, F);
    }
    for (int fidx = f0; fidx < f1; ++fidx) {
        int ty = type[fidx];
        if (ty == FACE_INNER) {
            continue;
        }
        int b = cell0 + (fidx - f0), a = b - stride;
        if (ty == FACE_NONE) {
            F->m[fidx] = F->gl[fidx] = F->gr[fidx] = F->t[fidx] = F->r[fidx] = 0.0;
        } else if (ty == FACE_EDGE_LO || ty == FACE_WALL_LO) {
            boundary_face(s, F, fidx, ty, ap[fidx], len, a, 1, P, probe[fidx], f, er);
        } else {
            boundary_face(s, F, fidx, ty, ap[fidx], len, b, 0, P, probe[fidx], f, er);
        }
    }
}

/* The overlap of the active ranges of rows j - 1 and j: the y faces of face row j evaluated
 * (at the grid's ends the one row's range). */
static void yface_range(const fbSweState* st, int j, int* lo, int* hi) {
    if (j == 0) {
        *lo = st->lo[0];
        *hi = st->hi[0];
    } else if (j == st->ny) {
        *lo = st->lo[j - 1];
        *hi = st->hi[j - 1];
    } else {
        *lo = st->lo[j - 1] > st->lo[j] ? st->lo[j - 1] : st->lo[j];
        *hi = st->hi[j - 1] < st->hi[j] ? st->hi[j - 1] : st->hi[j];
    }
}

/* The rates of the active cells from their four faces, in the order of the scalar face loops
 * (west, east, south, north: each cell's sums take the same terms in the same order); a face
 * the loops do not evaluate gives nothing (x + 0 is x: the sums start at +0 and never turn -0),
 * and a cell that is not fluid has rates 0. With GCC or Clang four cells at a time. */
FB_SWE_CLONES static void gather(const fbSwe* s, fbSweState* st) {
    const int nx = s->nx;
    const FaceFlux X = st->xf, Y = st->yf;
    double* restrict rm = st->rm1;
    double* restrict rx = st->rx1;
    double* restrict ry = st->ry1;
    double* restrict rate = st->rate;
    for (int j = 0; j < s->ny; ++j) {
        const int lo = st->lo[j], hi = st->hi[j];
        int slo, shi, nlo, nhi;
        yface_range(st, j, &slo, &shi);
        yface_range(st, j + 1, &nlo, &nhi);
#if FB_SWE_VECTOR
        const fbSweM4 lo0 = {-(lo == 0), -(lo == 0), -(lo == 0), -(lo == 0)};
        const fbSweM4 hin = {-(hi == nx - 1), -(hi == nx - 1), -(hi == nx - 1), -(hi == nx - 1)};
        const fbSweV4 zero = {0.0, 0.0, 0.0, 0.0};
        for (int i = lo; i <= hi; i += 4) {
            const int m = hi + 1 - i < 4 ? hi + 1 - i : 4;
            const int k = i + nx * j, xw = i + (nx + 1) * j, xe = xw + 1, ys = k, yn = k + nx;
            const fbSweM4 iv = {i, i + 1, i + 2, i + 3};
            fbSweM4 uw = (iv > lo) | lo0, ue = (iv < hi) | hin;
            fbSweM4 us = (iv >= slo) & (iv <= shi), un = (iv >= nlo) & (iv <= nhi);
            fbSweM4 fl = vflag(s->fluid + k, m);
            fbSweV4 vm = zero + vkeep(uw, vload(X.m + xw));
            vm = vm - vkeep(ue, vload(X.m + xe));
            vm = vm + vkeep(us, vload(Y.m + ys));
            vm = vm - vkeep(un, vload(Y.m + yn));
            fbSweV4 vx = zero + vkeep(uw, vload(X.gr + xw));
            vx = vx - vkeep(ue, vload(X.gl + xe));
            vx = vx + vkeep(us, vload(Y.t + ys));
            vx = vx - vkeep(un, vload(Y.t + yn));
            fbSweV4 vy = zero + vkeep(uw, vload(X.t + xw));
            vy = vy - vkeep(ue, vload(X.t + xe));
            vy = vy + vkeep(us, vload(Y.gr + ys));
            vy = vy - vkeep(un, vload(Y.gl + yn));
            fbSweV4 vr = zero + vkeep(uw, vload(X.r + xw));
            vr = vr + vkeep(ue, vload(X.r + xe));
            vr = vr + vkeep(us, vload(Y.r + ys));
            vr = vr + vkeep(un, vload(Y.r + yn));
            vstore(rm + k, vkeep(fl, vm), m);
            vstore(rx + k, vkeep(fl, vx), m);
            vstore(ry + k, vkeep(fl, vy), m);
            vstore(rate + k, vkeep(fl, vr), m);
        }
#else
        for (int i = lo; i <= hi; ++i) {
            int k = i + nx * j, xw = i + (nx + 1) * j, xe = xw + 1, ys = k, yn = k + nx;
            int uw = (i > lo) | (lo == 0), ue = (i < hi) | (hi == nx - 1);
            int us = (i >= slo) & (i <= shi), un = (i >= nlo) & (i <= nhi);
            int fl = s->fluid[k] != 0;
            double m = 0.0 + (uw ? X.m[xw] : 0.0);
            m = m - (ue ? X.m[xe] : 0.0);
            m = m + (us ? Y.m[ys] : 0.0);
            m = m - (un ? Y.m[yn] : 0.0);
            double nx1 = 0.0 + (uw ? X.gr[xw] : 0.0);
            nx1 = nx1 - (ue ? X.gl[xe] : 0.0);
            nx1 = nx1 + (us ? Y.t[ys] : 0.0);
            nx1 = nx1 - (un ? Y.t[yn] : 0.0);
            double ny1 = 0.0 + (uw ? X.t[xw] : 0.0);
            ny1 = ny1 - (ue ? X.t[xe] : 0.0);
            ny1 = ny1 + (us ? Y.gr[ys] : 0.0);
            ny1 = ny1 - (un ? Y.gl[yn] : 0.0);
            double r = 0.0 + (uw ? X.r[xw] : 0.0);
            r = r + (ue ? X.r[xe] : 0.0);
            r = r + (us ? Y.r[ys] : 0.0);
            r = r + (un ? Y.r[yn] : 0.0);
            rm[k] = fl ? m : 0.0;
            rx[k] = fl ? nx1 : 0.0;
            ry[k] = fl ? ny1 : 0.0;
            rate[k] = fl ? r : 0.0;
        }
#endif
    }
}

/* The centred source of the second-order hydrostatic reconstruction: the in-plane body force
 * -g h grad b over the whole cell, scaled with the cell's capacity, added to the rates of the
 * active fluid cells (with GCC or Clang four cells at a time, +0 to the others). */
FB_SWE_CLONES static void centred_source(const fbSwe* s, fbSweState* st, double g) {
    const int nx = s->nx;
    double* const* r = st->rp;
    for (int j = 0; j < s->ny; ++j) {
        const int hi = st->hi[j];
#if FB_SWE_VECTOR
        for (int i = st->lo[j]; i <= hi; i += 4) {
            const int m = hi + 1 - i < 4 ? hi + 1 - i : 4, k = i + nx * j;
            fbSweV4 r0 = vload(r[0] + k), r1 = vload(r[1] + k);
            fbSweV4 r8 = vload(r[8] + k), r9 = vload(r[9] + k);
            fbSweV4 bw = vload(r[2] + k) - r0, be = vload(r[3] + k) - r1;
            fbSweV4 bs = vload(r[10] + k) - r8, bn = vload(r[11] + k) - r9;
            fbSweV4 kk = vload(s->kappa + k);
            fbSweM4 fl = vflag(s->fluid + k, m);
            fbSweV4 sx = kk * s->dy * g * 0.5 * (r0 + r1) * (bw - be);
            fbSweV4 sy = kk * s->dx * g * 0.5 * (r8 + r9) * (bs - bn);
            vstore(st->rx1 + k, vload(st->rx1 + k) + vkeep(fl, sx), m);
            vstore(st->ry1 + k, vload(st->ry1 + k) + vkeep(fl, sy), m);
        }
#else
        for (int i = st->lo[j]; i <= hi; ++i) {
            int k = i + nx * j;
            if (!s->fluid[k]) {
                continue;
            }
            double bw = r[2][k] - r[0][k], be = r[3][k] - r[1][k];
            double bs = r[10][k] - r[8][k], bn = r[11][k] - r[9][k];
            double kk = s->kappa[k];
            st->rx1[k] += kk * s->dy * g * 0.5 * (r[0][k] + r[1][k]) * (bw - be);
            st->ry1[k] += kk * s->dx * g * 0.5 * (r[8][k] + r[9][k]) * (bs - bn);
        }
#endif
    }
}

/* The rates of a state (volume and momentum per cell, into rm1/rx1/ry1 and rate) with the
 * centred source of the second-order hydrostatic reconstruction. */
static void rates(const fbSwe* s, fbSweState* st, const double* h, const double* hu,
                  const double* hv, const Forcing* f, double half, EdgeRates* er) {
    const int nx = s->nx, ny = s->ny;
    const double g = f->g;
    er->in = er->out = 0.0;

    /* Reconstruct (and predict). */
    reconstruct(s, st, h, hu, hv, f, half);
#if !FB_SWE_VECTOR
    if (half > 0.0) {
        predict(s, st, h, f, half);
    }
#endif

    /* x faces of each row between the active cells and at the grid's ends (the inner ones
     * between columns 1 and nx - 1). */
    for (int j = 0; j < ny; ++j) {
        int lo = st->lo[j], hi = st->hi[j];
        if (lo > hi) {
            continue;
        }
        int first = lo == 0 ? 0 : lo + 1, last = hi == nx - 1 ? nx : hi;
        int f0 = first + (nx + 1) * j;
        int t0 = first > 1 ? first : 1, t1 = last < nx - 1 ? last : nx - 1;
        face_run(s, st, 0, f0, last + 1 + (nx + 1) * j, first + nx * j, t0 + (nx + 1) * j,
                 t1 + 1 + (nx + 1) * j, f, er);
    }

    /* y faces between rows j - 1 and j over the overlap of their active ranges, and at the
     * grid's ends. */
    for (int j = 0; j <= ny; ++j) {
        int lo, hi;
        yface_range(st, j, &lo, &hi);
        if (lo > hi) {
            continue;
        }
        int inner = j > 0 && j < ny;
        face_run(s, st, 1, lo + nx * j, hi + 1 + nx * j, lo + nx * j, lo + nx * j,
                 inner ? hi + 1 + nx * j : lo + nx * j, f, er);
    }

    /* Each active cell's sums from its faces, then the walls of cut faces. */
    gather(s, st);
    cut_walls(s, st, f);

    centred_source(s, st, g);
}

/* Swaps the rate arrays of the two stages (the rates routine writes into the second set). */
static void keep_stage_rates(fbSweState* st) {
    double* t;
    t = st->rm0;
    st->rm0 = st->rm1;
    st->rm1 = t;
    t = st->rx0;
    st->rx0 = st->rx1;
    st->rx1 = t;
    t = st->ry0;
    st->ry0 = st->ry1;
    st->ry1 = t;
}

/* The forcing at weight w of the host step: gravity, virtual bed, motion. */
static void forcing_at(const fbSwe* s, const fbSweState* st, const fbDeckInput* in,
                       const fbSweInput* ex, double w, Forcing* f, int* floored) {
    double eta[3], acc[3], ext[2];
    double ex1[2] = {ex ? ex->acc_surge : 0.0, ex ? ex->acc_sway : 0.0};
    for (int k = 0; k < 3; ++k) {
        double e0 = st->has_prev ? st->prev_eta[k] : in->eta[k];
        double a0 = st->has_prev ? st->prev_acc[k] : in->acc[k];
        eta[k] = e0 + w * (in->eta[k] - e0);
        acc[k] = a0 + w * (in->acc[k] - a0);
    }
    for (int k = 0; k < 2; ++k) {
        double e0 = st->has_prev ? st->prev_ext[k] : ex1[k];
        ext[k] = e0 + w * (ex1[k] - e0);
    }
    /* Effective vertical gravity at the deck centre, floored; in-plane body force per unit
     * mass from the tilt of gravity and the deck's acceleration at z = s0. */
    double g = s->g, geff = g + acc[0], gmin = s->def.g_floor * g;
    *floored = geff < gmin;
    f->g = geff < gmin ? gmin : geff;
    double fx = g * eta[2] - (ext[0] + acc[2] * s->s0);
    double fy = -g * eta[1] - (ext[1] - acc[1] * s->s0);
    f->bx = -fx / f->g;
    f->by = -fy / f->g;
    f->w = w;
    f->zeta0 = st->has_prev ? st->prev_zeta : in->zeta;
    f->zeta1 = in->zeta;
    memcpy(f->eta, eta, sizeof eta);
}

/* Active ranges of the sub-step: wet cells and edge cells that may take inflow, widened by two
 * cells and two rows (the reach of a Heun step). */
static int set_ranges(const fbSwe* s, fbSweState* st) {
    int nx = s->nx, ny = s->ny, any = 0;
    for (int j = 0; j < ny; ++j) {
        int lo = INT_MAX, hi = -1;
        for (int jj = j - 2; jj <= j + 2; ++jj) {
            if (jj < 0 || jj >= ny) {
                continue;
            }
            int a = st->wmin[jj] < st->emin[jj] ? st->wmin[jj] : st->emin[jj];
            int b = st->wmax[jj] > st->emax[jj] ? st->wmax[jj] : st->emax[jj];
            lo = a < lo ? a : lo;
            hi = b > hi ? b : hi;
        }
        if (lo > hi) {
            st->lo[j] = 0;
            st->hi[j] = -1;
            continue;
        }
        any = 1;
        st->lo[j] = lo - 2 > 0 ? lo - 2 : 0;
        st->hi[j] = hi + 2 < nx - 1 ? hi + 2 : nx - 1;
    }
    return any;
}

/* Wet extents of every row: cells deeper than h_film (thinner films are left in place until
 * wetter cells come within reach; their water stays counted). The first from the left, the last
 * from the right. */
static void scan_wet(const fbSwe* s, fbSweState* st) {
    const int nx = s->nx;
    const double hfilm = s->def.h_film;
    for (int j = 0; j < s->ny; ++j) {
        const double* row = st->h + (size_t)nx * j;
        int first = 0;
        while (first < nx && !(row[first] > hfilm)) {
            ++first;
        }
        if (first == nx) {
            st->wmin[j] = INT_MAX;
            st->wmax[j] = -1;
            continue;
        }
        int last = nx - 1;
        while (!(row[last] > hfilm)) {
            --last;
        }
        st->wmin[j] = first;
        st->wmax[j] = last;
    }
}

/* Edge cells whose outside water stands above the edge at the start or the end of the host
 * step (the outside depth is linear in time over the step, so these are all). */
static void scan_edges(const fbSwe* s, fbSweState* st, const fbDeckInput* in,
                       const fbSweInput* ex) {
    for (int j = 0; j < s->ny; ++j) {
        st->emin[j] = INT_MAX;
        st->emax[j] = -1;
    }
    if (s->probe_count == 0) {
        return;
    }
    Forcing f0, f1;
    int fl;
    forcing_at(s, st, in, ex, 0.0, &f0, &fl);
    forcing_at(s, st, in, ex, 1.0, &f1, &fl);
    for (int k = 0; k < s->probe_count; ++k) {
        if (outside_depth(s, &f0, k) <= 0.0 && outside_depth(s, &f1, k) <= 0.0) {
            continue;
        }
        int ci = s->probe_ci[k], cj = s->probe_cj[k];
        st->emin[cj] = ci < st->emin[cj] ? ci : st->emin[cj];
        st->emax[cj] = ci > st->emax[cj] ? ci : st->emax[cj];
    }
}

/* Stage update u1 = u0 + dt r / cap over the active cells; returns 0 if a depth would turn
 * negative beyond rounding. */
static int stage_update(const fbSwe* s, const fbSweState* st, const double* h0, const double* hu0,
                        const double* hv0, const double* rm, const double* rx, const double* ry,
                        double dt, double* h1, double* hu1, double* hv1) {
    for (int j = 0; j < s->ny; ++j) {
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + s->nx * j;
            if (!s->fluid[k]) {
                continue;
            }
            double ic = s->inv_cap[k] * dt;
            double hn = h0[k] + ic * rm[k];
            if (hn < 0.0) {
                if (hn < -1e-12 * (1.0 + h0[k])) {
                    return 0;
                }
            }
            h1[k] = hn;
            hu1[k] = hu0[k] + ic * rx[k];
            hv1[k] = hv0[k] + ic * ry[k];
        }
    }
    return 1;
}

/* The update u = u + dt r / cap of a single-stage sub-step over the active cells, in place: the
 * depths into h1 first (0 if one would turn negative beyond rounding; the state is then
 * untouched), then the state. The same arithmetic as stage_update followed by commit. */
FB_SWE_CLONES static int update_in_place(const fbSwe* s, fbSweState* st, double dt) {
    const int nx = s->nx;
    const double* restrict rm = st->rm1;
    const double* restrict rx = st->rx1;
    const double* restrict ry = st->ry1;
    const double* restrict icap = s->inv_cap;
    double* restrict h = st->h;
    double* restrict hu = st->hu;
    double* restrict hv = st->hv;
    double* restrict h1 = st->h1;
#if FB_SWE_VECTOR
    /* Four cells at a time; a cell without deck keeps its values. */
    for (int j = 0; j < s->ny; ++j) {
        const int hi = st->hi[j];
        for (int i = st->lo[j]; i <= hi; i += 4) {
            const int m = hi + 1 - i < 4 ? hi + 1 - i : 4, k = i + nx * j;
            fbSweM4 fl = vflag(s->fluid + k, m);
            fbSweV4 h0 = vload(h + k);
            fbSweV4 hn = h0 + vload(icap + k) * dt * vload(rm + k);
            fbSweM4 bad = fl & (hn < 0.0) & (hn < -1e-12 * (1.0 + h0));
            if (bad[0] | bad[1] | bad[2] | bad[3]) {
                return 0;
            }
            vstore(h1 + k, vsel(fl, hn, vload(h1 + k)), m);
        }
    }
    for (int j = 0; j < s->ny; ++j) {
        const int hi = st->hi[j];
        for (int i = st->lo[j]; i <= hi; i += 4) {
            const int m = hi + 1 - i < 4 ? hi + 1 - i : 4, k = i + nx * j;
            fbSweM4 fl = vflag(s->fluid + k, m);
            fbSweV4 ic = vload(icap + k) * dt;
            fbSweV4 u0 = vload(hu + k), v0 = vload(hv + k);
            vstore(h + k, vsel(fl, vload(h1 + k), vload(h + k)), m);
            vstore(hu + k, vsel(fl, u0 + ic * vload(rx + k), u0), m);
            vstore(hv + k, vsel(fl, v0 + ic * vload(ry + k), v0), m);
        }
    }
#else
    for (int j = 0; j < s->ny; ++j) {
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + nx * j;
            if (!s->fluid[k]) {
                continue;
            }
            double hn = h[k] + icap[k] * dt * rm[k];
            if (hn < 0.0 && hn < -1e-12 * (1.0 + h[k])) {
                return 0;
            }
            h1[k] = hn;
        }
    }
    for (int j = 0; j < s->ny; ++j) {
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + nx * j;
            if (!s->fluid[k]) {
                continue;
            }
            double ic = icap[k] * dt;
            h[k] = h1[k];
            hu[k] += ic * rx[k];
            hv[k] += ic * ry[k];
        }
    }
#endif
    return 1;
}

/* Clips rounding-level negative depths (their volume is booked as inflow), stops thin films,
 * and records the wet extent of every row. Returns 0 if a value is not finite. */
static int finish_substep(const fbSwe* s, fbSweState* st) {
    int ok = 1;
    for (int j = 0; j < s->ny; ++j) {
        int wmin = INT_MAX, wmax = -1;
        double nonfinite = 0.0;
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + s->nx * j;
            double hk = st->h[k];
            if (hk < 0.0) {
                st->inflow -= hk * s->cap[k];
                st->h[k] = hk = 0.0;
            }
            if (hk <= s->def.h_dry) {
                st->hu[k] = st->hv[k] = 0.0;
            }
            if (hk > s->def.h_film) {
                wmin = i < wmin ? i : wmin;
                wmax = i;
            }
            /* x - x is 0 for a finite x and NaN otherwise: one test for the row at its end. */
            nonfinite += (hk - hk) + (st->hu[k] - st->hu[k]) + (st->hv[k] - st->hv[k]);
        }
        ok = ok && nonfinite == 0.0;
        if (st->lo[j] <= st->hi[j]) {
            st->wmin[j] = wmin;
            st->wmax[j] = wmax;
        }
    }
    return ok;
}

/* The stage arrays become the state over the active fluid cells. */
static void commit(const fbSwe* s, fbSweState* st) {
    for (int j = 0; j < s->ny; ++j) {
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + s->nx * j;
            if (s->fluid[k]) {
                st->h[k] = st->h1[k];
                st->hu[k] = st->hu1[k];
                st->hv[k] = st->hv1[k];
            }
        }
    }
}

/* Books a committed sub-step of h [s] with mean edge rates e: the volumes over the edge, the
 * counters; then finish_substep. Returns 0 if a value is not finite. */
static int substep_done(const fbSwe* s, fbSweState* st, double h, const EdgeRates* e, int floored) {
    st->inflow += h * e->in;
    st->outflow += h * e->out;
    st->floored += floored;
    ++st->substeps;
    return finish_substep(s, st);
}

/* The largest CFL rate of the active cells from the last rates evaluation [1/s]. */
FB_SWE_CLONES static double rate_max(const fbSwe* s, const fbSweState* st) {
    double rmax = 0.0;
    for (int j = 0; j < s->ny; ++j) {
#if FB_SWE_VECTOR
        /* Four cells at a time, each lane its own maximum (a maximum of rates >= +0 does not
         * depend on the order), then the lanes. */
        const int hi = st->hi[j];
        fbSweV4 vmx = {0.0, 0.0, 0.0, 0.0};
        for (int i = st->lo[j]; i <= hi; i += 4) {
            const int m = hi + 1 - i < 4 ? hi + 1 - i : 4, k = i + s->nx * j;
            const fbSweM4 lane = {0, 1, 2, 3};
            fbSweV4 r = vkeep(lane < m, 0.5 * vload(st->rate + k) * vload(s->inv_cap + k));
            vmx = vsel(r > vmx, r, vmx);
        }
        for (int l = 0; l < 4; ++l) {
            rmax = vmx[l] > rmax ? vmx[l] : rmax;
        }
#else
        for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
            int k = i + s->nx * j;
            double r = 0.5 * st->rate[k] * s->inv_cap[k];
            rmax = r > rmax ? r : rmax;
        }
#endif
    }
    return rmax;
}

/* One MUSCL-Hancock sub-step from `done` into the host step dt, committed into st: the step
 * from the last evaluation's CFL rate (accepted when this evaluation's rate allows it within
 * 10 %, which keeps the Courant number below 0.5 at cfl 0.45, else redone with the rate found),
 * the fluxes of the face values predicted to the sub-step's middle with the forcing there, one
 * update; halved when a depth would turn negative. */
static fbStatus hancock_substep(const fbSwe* s, fbSweState* st, double dt, double done,
                                const fbDeckInput* in, const fbSweInput* ex, double* taken,
                                int* floored, EdgeRates* e) {
    double rest = dt - done, h = rest;
    if (st->rmax_last > 0.0 && s->def.cfl / st->rmax_last < h) {
        h = s->def.cfl / st->rmax_last;
        if (rest - h < 0.25 * h) {
            h = 0.5 * rest; /* no sliver of a last sub-step */
        }
    }
    for (int tries = 0; tries < 60; ++tries) {
        Forcing f;
        forcing_at(s, st, in, ex, (done + 0.5 * h) / dt, &f, floored);
        rates(s, st, st->h, st->hu, st->hv, &f, 0.5 * h, e);
        double rmax = rate_max(s, st);
        st->rmax_last = rmax;
        if (rmax > 0.0 && h * rmax > 1.1 * s->def.cfl) {
            h = s->def.cfl / rmax;
            ++st->rejected;
            continue;
        }
        if (!update_in_place(s, st, h)) {
            h *= 0.5;
            ++st->rejected;
            continue;
        }
        *taken = h;
        return FB_OK;
    }
    return FB_ERR_NUMERIC;
}

/* Advances st over dt in place. */
static fbStatus advance(const fbSwe* s, fbSweState* st, double dt, const fbDeckInput* in,
                        const fbSweInput* ex) {
    scan_wet(s, st);
    scan_edges(s, st, in, ex);
    double done = 0.0;
    long substeps = 0;
    while (done < dt) {
        /* Nothing wet and nothing coming in: the rest of the step costs nothing. */
        if (!set_ranges(s, st)) {
            break;
        }
        if (++substeps > s->def.max_substeps) {
            return FB_ERR_NUMERIC;
        }

        if (s->def.scheme == FB_SWE_HANCOCK) {
            double h = 0.0;
            int floored = 0;
            EdgeRates e;
            fbStatus hs = hancock_substep(s, st, dt, done, in, ex, &h, &floored, &e);
            if (hs != FB_OK) {
                return hs;
            }
            if (!substep_done(s, st, h, &e, floored)) {
                return FB_ERR_NUMERIC;
            }
            done += h;
            if (dt - done <= 1e-12 * dt) {
                break;
            }
            continue;
        }

        /* Heun. First stage rates at the start of the sub-step; the sub-step from the CFL
         * bound. */
        Forcing f0, f1;
        int floored = 0, fl1 = 0;
        forcing_at(s, st, in, ex, done / dt, &f0, &floored);
        EdgeRates e0, e1;
        rates(s, st, st->h, st->hu, st->hv, &f0, 0.0, &e0);
        keep_stage_rates(st);
        double rmax = rate_max(s, st);
        double h = dt - done;
        if (rmax > 0.0 && s->def.cfl / rmax < h) {
            h = s->def.cfl / rmax;
            /* Avoid a sliver of a last sub-step. */
            if (dt - done - h < 0.25 * h) {
                h = 0.5 * (dt - done);
            }
        }

        /* Heun: stage one, stage two, average; halve the sub-step if a depth turns negative. */
        int accepted = 0;
        for (int tries = 0; tries < 40 && !accepted; ++tries) {
            if (tries > 0) {
                h *= 0.5;
                ++st->rejected;
            }
            if (!stage_update(s, st, st->h, st->hu, st->hv, st->rm0, st->rx0, st->ry0, h, st->h1,
                              st->hu1, st->hv1)) {
                continue;
            }
            /* Clip rounding negatives of the stage (not booked: the final update decides). */
            for (int j = 0; j < s->ny; ++j) {
                for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
                    int k = i + s->nx * j;
                    if (st->h1[k] < 0.0) {
                        st->h1[k] = 0.0;
                    }
                    if (st->h1[k] <= s->def.h_dry) {
                        st->hu1[k] = st->hv1[k] = 0.0;
                    }
                }
            }
            forcing_at(s, st, in, ex, (done + h) / dt, &f1, &fl1);
            rates(s, st, st->h1, st->hu1, st->hv1, &f1, 0.0, &e1);
            /* Final: u + h/2 (r0 + r1), written as a stage update with the summed rates. */
            for (int j = 0; j < s->ny; ++j) {
                for (int i = st->lo[j]; i <= st->hi[j]; ++i) {
                    int k = i + s->nx * j;
                    st->rm1[k] += st->rm0[k];
                    st->rx1[k] += st->rx0[k];
                    st->ry1[k] += st->ry0[k];
                }
            }
            if (stage_update(s, st, st->h, st->hu, st->hv, st->rm1, st->rx1, st->ry1, 0.5 * h,
                             st->h1, st->hu1, st->hv1)) {
                accepted = 1;
            }
        }
        if (!accepted) {
            return FB_ERR_NUMERIC;
        }

        commit(s, st);
        EdgeRates e = {0.5 * (e0.in + e1.in), 0.5 * (e0.out + e1.out)};
        if (!substep_done(s, st, h, &e, floored)) {
            return FB_ERR_NUMERIC;
        }
        done += h;
        if (dt - done <= 1e-12 * dt) {
            break;
        }
    }
    st->t += dt;
    return FB_OK;
}

/* Adds w r r^T to a symmetric 3x3 sum, r = (1, y, -x) (as deck.c). */
static void add_outer(double m[3][3], double w, double r1, double r2) {
    m[0][0] += w;
    m[0][1] += w * r1;
    m[0][2] += w * r2;
    m[1][1] += w * r1 * r1;
    m[1][2] += w * r1 * r2;
    m[2][2] += w * r2 * r2;
}

static void symmetrise(double m[3][3]) {
    m[1][0] = m[0][1];
    m[2][0] = m[0][2];
    m[2][1] = m[1][2];
}

/* The clearances of the cells with bottom (see fb_swe_loads): their least, the highest bottom
 * point's rise zp_max, and the number below the water. A minimum, a maximum and a count do not
 * depend on the order they are taken in (the clearance s0 + zp is never -0), so with GCC or
 * Clang four cells at a time, each lane its own, then the lanes; the values are the scalar
 * loop's. */
FB_SWE_CLONES static int clearances(const fbSwe* s, double eta3, double eta4, double eta5,
                                    double* clearance_min, double* zp_max) {
    const double* restrict gx = s->geo_x;
    const double* restrict gy = s->geo_y;
    const double s0 = s->s0;
    const int n = s->geo_count;
    double cmin = INFINITY, zmax = -INFINITY;
    int submerged = 0, k = 0;
#if FB_SWE_VECTOR
    fbSweV4 vcmin = {INFINITY, INFINITY, INFINITY, INFINITY}, vzmax = -vcmin;
    fbSweM4 vsub = {0, 0, 0, 0};
    for (; k + 4 <= n; k += 4) {
        fbSweV4 zp = eta3 + vload(gy + k) * eta4 - vload(gx + k) * eta5;
        fbSweV4 clearance = s0 + zp;
        vcmin = vsel(clearance < vcmin, clearance, vcmin);
        vsub -= clearance < 0.0; /* -1 where true */
        vzmax = vsel(zp > vzmax, zp, vzmax);
    }
    for (int l = 0; l < 4; ++l) {
        cmin = vcmin[l] < cmin ? vcmin[l] : cmin;
        zmax = vzmax[l] > zmax ? vzmax[l] : zmax;
        submerged += (int)vsub[l];
    }
#endif
    for (; k < n; ++k) {
        double zp = eta3 + gy[k] * eta4 - gx[k] * eta5;
        double clearance = s0 + zp;
        cmin = clearance < cmin ? clearance : cmin;
        submerged += clearance < 0.0;
        zmax = zp > zmax ? zp : zmax;
    }
    *clearance_min = cmin;
    *zp_max = zmax;
    return submerged;
}

/* The water's sums over the fluid cells that hold water (see fb_swe_loads). */
typedef struct WaterSums {
    int wet, cut;
    double hmax, mass, mx, my, mxx, myy, mxy, fzs, mxs, mys;
    double I[3][3], K[3][3]; /* upper triangles */
    double kw, kwy, kwx;
} WaterSums;

/* With GCC the sums that share a cell's factor are the lanes of a vector (the same products
 * and sums, lane by lane, in the cells' order: the values are the scalar loop's bit for bit; the
 * lever arms of each cell are stored as vectors, fbSwe.wet_r), built for AVX2 too; else the
 * scalar loop. A lane that takes no term adds +0, which leaves a sum that starts at +0 as it
 * is. */
#if FB_SWE_VECTOR && !defined(__clang__)
FB_SWE_CLONES static void water_sums(const fbSwe* s, const double* hh, double acc3, double acc4,
                                     double acc5, WaterSums* ws) {
    const double rho = s->rho, g = s->g, hdry = s->def.h_dry, hfilm = s->def.h_film;
    const fbSweM4 low2 = {-1, -1, 0, 0};
    const fbSweM4 s1020 = {1, 0, 1, 2}, s3010 = {3, 0, 1, 0}, s3124 = {3, 1, 2, 4};
    const fbSweM4 s3123 = {3, 1, 2, 3}, s1246 = {1, 2, 4, 6};
    const fbSweM4 lane3 = {0, 0, 0, -1};
    fbSweV4 A1 = {0.0, 0.0, 0.0, 0.0}, A2 = A1, A3 = A1, A4 = A1, A5 = A1, A6 = A1;
    int wet = 0, cut = 0;
    double hmax = 0.0;
    for (int k = 0; k < s->wet_count; ++k) {
        double h = hh[s->wet_idx[k]];
        if (h <= 0.0) {
            continue;
        }
        double x = s->wet_x[k], y = s->wet_y[k];
        double a = s->wet_cap[k], m = rho * h * a, geff = g + acc3 + y * acc4 - x * acc5;
        fbSweV4 C1, C2;
        memcpy(&C1, s->wet_r + 12 * (size_t)k, sizeof C1);     /* x, y, -x, 1 */
        memcpy(&C2, s->wet_r + 12 * (size_t)k + 4, sizeof C2); /* y, y, -x, -x */
        wet += h > hfilm;
        hmax = h > hmax ? h : hmax;
        /* P = m (x, y, -x, 1); Q = (m y y, m x y, m y (-x), m (-x) (-x)). */
        fbSweV4 P = m * C1;
        fbSweV4 Q = __builtin_shuffle(P, s1020) * C2;
        /* mass, mx, my, mxx: (m, m x, m y, m x x), the ones exact. */
        fbSweV4 C3;
        memcpy(&C3, s->wet_r + 12 * (size_t)k + 8, sizeof C3); /* 1, 1, 1, x */
        A1 += __builtin_shuffle(P, s3010) * C3;
        if (geff >= 0.0) {
            double fz = -m * geff;
            A2 += Q;                              /* myy, mxy, I12, I22 */
            A3 += __builtin_shuffle(P, Q, s3124); /* I00, I01, I02, I11 */
            /* fzs, mxs, mys (x - y as x + (-y)); lane 3 takes fz 0 (+-0: K22 stays as it is). */
            A4 += fz * (fbSweV4)((fbSweM4)__builtin_shuffle(C1, s3123) & ~lane3);
            if (h > hdry) {
                double w = rho * geff * a;
                fbSweV4 W = w * C1;
                fbSweV4 WQ = __builtin_shuffle(W, s1020) * C2;
                A5 += __builtin_shuffle(W, s3123);     /* kw, kwy, kwx, K00 */
                A6 += __builtin_shuffle(W, WQ, s1246); /* K01, K02, K11, K12 */
                A4 += (fbSweV4)((fbSweM4)WQ & lane3);  /* K22 */
            }
        } else {
            A2 += (fbSweV4)((fbSweM4)Q & low2); /* myy, mxy only */
            cut += h > hfilm;
        }
    }
    ws->wet = wet;
    ws->cut = cut;
    ws->hmax = hmax;
    ws->mass = A1[0];
    ws->mx = A1[1];
    ws->my = A1[2];
    ws->mxx = A1[3];
    ws->myy = A2[0];
    ws->mxy = A2[1];
    ws->fzs = A4[0];
    ws->mxs = A4[1];
    ws->mys = A4[2];
    memset(ws->I, 0, sizeof ws->I);
    memset(ws->K, 0, sizeof ws->K);
    ws->I[0][0] = A3[0];
    ws->I[0][1] = A3[1];
    ws->I[0][2] = A3[2];
    ws->I[1][1] = A3[3];
    ws->I[1][2] = A2[2];
    ws->I[2][2] = A2[3];
    ws->kw = A5[0];
    ws->kwy = A5[1];
    ws->kwx = A5[2];
    ws->K[0][0] = A5[3];
    ws->K[0][1] = A6[0];
    ws->K[0][2] = A6[1];
    ws->K[1][1] = A6[2];
    ws->K[1][2] = A6[3];
    ws->K[2][2] = A4[3];
}
#else
static void water_sums(const fbSwe* s, const double* hh, double acc3, double acc4, double acc5,
                       WaterSums* ws) {
    const double rho = s->rho, g = s->g, hdry = s->def.h_dry, hfilm = s->def.h_film;
    const int* restrict widx = s->wet_idx;
    const double* restrict wx = s->wet_x;
    const double* restrict wy = s->wet_y;
    const double* restrict wcap = s->wet_cap;
    int wet = 0, cut = 0;
    double hmax = 0.0, mass = 0.0, mx = 0.0, my = 0.0, mxx = 0.0, myy = 0.0, mxy = 0.0;
    double fzs = 0.0, mxs = 0.0, mys = 0.0, I[3][3] = {{0}}, K[3][3] = {{0}};
    double kw = 0.0, kwy = 0.0, kwx = 0.0;
    for (int k = 0; k < s->wet_count; ++k) {
        double h = hh[widx[k]];
        if (h <= 0.0) {
            continue;
        }
        double x = wx[k], y = wy[k];
        double a = wcap[k], m = rho * h * a, geff = g + acc3 + y * acc4 - x * acc5;
        wet += h > hfilm;
        hmax = h > hmax ? h : hmax;
        mass += m;
        mx += m * x;
        my += m * y;
        mxx += m * x * x;
        myy += m * y * y;
        mxy += m * x * y;
        if (geff >= 0.0) {
            double fz = -m * geff;
            fzs += fz;
            mxs += y * fz;
            mys -= x * fz;
            add_outer(I, m, y, -x);
            if (h > hdry) {
                double w = rho * geff * a;
                kw += w;
                kwy += w * y;
                kwx -= w * x;
                add_outer(K, w, y, -x);
            }
        } else {
            cut += h > hfilm;
        }
    }
    ws->wet = wet;
    ws->cut = cut;
    ws->hmax = hmax;
    ws->mass = mass;
    ws->mx = mx;
    ws->my = my;
    ws->mxx = mxx;
    ws->myy = myy;
    ws->mxy = mxy;
    ws->fzs = fzs;
    ws->mxs = mxs;
    ws->mys = mys;
    memcpy(ws->I, I, sizeof I);
    memcpy(ws->K, K, sizeof K);
    ws->kw = kw;
    ws->kwy = kwy;
    ws->kwx = kwx;
}
#endif

void fb_swe_loads(const fbSwe* s, const fbSweState* st, const fbDeckInput* in, fbDeckLoads* out) {
    const double eta3 = in->eta[0], eta4 = in->eta[1], eta5 = in->eta[2];
    const double acc3 = in->acc[0], acc4 = in->acc[1], acc5 = in->acc[2];
    const double rho = s->rho, g = s->g;
    memset(out, 0, sizeof *out);
    double chi_max = -INFINITY, clearance_min = INFINITY;

    /* Geometry over the cells with bottom: deck clearance, bottom out of the water (eq. 12),
     * as fb_deck_loads. The clearances first (no branch); the emerged cells, which a pontoon
     * afloat rarely has, in a second pass only when the highest bottom point is out. */
    const double* restrict gx = s->geo_x;
    const double* restrict gy = s->geo_y;
    double zp_max;
    out->submerged_cells = clearances(s, eta3, eta4, eta5, &clearance_min, &zp_max);
    if (zp_max - s->draft > 0.0) {
        for (int k = 0; k < s->geo_count; ++k) {
            double x = gx[k], y = gy[k];
            double rise = eta3 + y * eta4 - x * eta5 - s->draft;
            if (rise > 0.0) {
                double fr = rho * g * s->geo_area[k] * rise;
                ++out->emerged_cells;
                out->dFz += fr;
                out->dMx += y * fr;
                out->dMy -= x * fr;
                add_outer(out->corr_tangent, rho * g * s->geo_area[k], y, -x);
            }
        }
    }

    /* The water: pressure rho (g + zdd_p) h over the cell's capacity, eq. 6, over the fluid
     * cells that hold water. */
    WaterSums ws;
    water_sums(s, st->h, acc3, acc4, acc5, &ws);
    out->wet_cells = ws.wet;
    out->cut_cells = ws.cut;
    out->H_max = ws.hmax;
    out->mass = ws.mass;
    out->mass_x = ws.mx;
    out->mass_y = ws.my;
    out->mass_xx = ws.mxx;
    out->mass_yy = ws.myy;
    out->mass_xy = ws.mxy;
    out->Fz = ws.fzs;
    out->Mx = ws.mxs;
    out->My = ws.mys;
    memcpy(out->inertia, ws.I, sizeof ws.I);
    const double kw = ws.kw, kwy = ws.kwy, kwx = ws.kwx;
    double K[3][3];
    memcpy(K, ws.K, sizeof K);

    /* Upwell at the edge probes, eq. 3. */
    for (int k = 0; k < s->probe_count; ++k) {
        double zp = eta3 + s->py[k] * eta4 - s->px[k] * eta5;
        double chi = s->pan[k] * in->zeta[k] - zp;
        chi_max = chi > chi_max ? chi : chi_max;
    }

    /* Free-surface stiffness at fixed volume: second moments about the weighted centroid. */
    if (kw > 0.0) {
        double ry = kwy / kw, rx = kwx / kw;
        out->tangent[1][1] = K[1][1] - kw * ry * ry;
        out->tangent[1][2] = K[1][2] - kw * ry * rx;
        out->tangent[2][2] = K[2][2] - kw * rx * rx;
    }
    symmetrise(out->inertia);
    symmetrise(out->tangent);
    symmetrise(out->corr_tangent);
    out->chi_max = chi_max;
    out->exceedance = chi_max - s->s0;
    out->clearance_min = clearance_min;
}

fbStatus fb_swe_advance_ex(const fbSwe* s, const fbSweState* from, double dt, const fbDeckInput* in,
                           const fbSweInput* extra, fbDeckLoads* out, fbSweState* to) {
    if (!(isfinite(dt) && dt > 0.0)) {
        return FB_ERR_INVALID;
    }
    fb_swe_state_copy(to, from);
    fbStatus st = advance(s, to, dt, in, extra);

    /* Remember the input for the interpolation of the next step. */
    to->has_prev = 1;
    memcpy(to->prev_eta, in->eta, sizeof to->prev_eta);
    memcpy(to->prev_acc, in->acc, sizeof to->prev_acc);
    to->prev_ext[0] = extra ? extra->acc_surge : 0.0;
    to->prev_ext[1] = extra ? extra->acc_sway : 0.0;
    if (s->probe_count > 0) {
        memcpy(to->prev_zeta, in->zeta, (size_t)s->probe_count * sizeof *to->prev_zeta);
    }
    if (out) {
        fb_swe_loads(s, to, in, out);
    }
    return st;
}

fbStatus fb_swe_advance(const fbSwe* s, const fbSweState* from, double dt, const fbDeckInput* in,
                        fbDeckLoads* out, fbSweState* to) {
    return fb_swe_advance_ex(s, from, dt, in, NULL, out, to);
}

/* ---- 1-D dam break ----------------------------------------------------------------------- */

fbStatus fb_swe_dambreak(double h0, double h1, double length, double dx, double t, double gravity,
                         const fbSweDef* def, int* n_out, double** x_out, double** h_out,
                         double** u_out, char* msg, size_t msg_size) {
    *n_out = 0;
    *x_out = *h_out = *u_out = NULL;
    char text[200];
    if (!(isfinite(h0) && h0 > 0.0) || !(isfinite(h1) && h1 >= 0.0)) {
        snprintf(text, sizeof text, "depths must be h0 > 0 and h1 >= 0, got %g and %g", h0, h1);
        return fail(msg, msg_size, FB_ERR_INVALID, text);
    }
    if (!(isfinite(length) && length > 0.0) || !(isfinite(dx) && dx > 0.0) || length / dx < 2.0) {
        snprintf(text, sizeof text,
                 "length and dx must be positive with 2 cells or more, got %g and %g", length, dx);
        return fail(msg, msg_size, FB_ERR_INVALID, text);
    }
    if (!(isfinite(t) && t >= 0.0) || !(isfinite(gravity) && gravity > 0.0)) {
        snprintf(text, sizeof text, "time must be >= 0 and gravity > 0, got %g and %g", t, gravity);
        return fail(msg, msg_size, FB_ERR_INVALID, text);
    }
    fbSweDef d = def ? *def : fb_swe_def_default();
    d.max_substeps = INT_MAX;
    d.phi_min = 0.0;
    d.dx = 0.5; /* the channel's spacing is the argument */
    if (check_def(&d, msg, msg_size) != FB_OK) {
        return FB_ERR_INVALID;
    }
    /* The cells (about a dozen numbers each: the channel, its state and the profile), and the time
     * steps at the still water's wave speed (the first steps' CFL limit), before they are
     * integers or a loop. */
    fbStatus cs =
        fb_count_check(length / dx, 1e7, 11.0 * sizeof(double),
                       "dambreak: the number of cells length / dx", "of memory", msg, msg_size);
    if (cs == FB_OK) {
        cs = fb_count_check(t * sqrt(gravity * fmax(h0, h1)) / (d.cfl * dx), FB_COUNT_MAX_STEPS,
                            0.0, "dambreak: the number of time steps, t sqrt(g h0) / (cfl dx)",
                            NULL, msg, msg_size);
    }
    if (cs != FB_OK) {
        return cs;
    }

    /* Even number of cells so that the gate x = 0 is a face. */
    int n = (int)lround(length / dx);
    n += n % 2;
    double ddx = length / n;
    fbSwe* s = NULL;
    if (channel_create(n, ddx, gravity, &d, &s) != FB_OK) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the dam-break channel");
    }
    fbSweState* st = fb_swe_state_create(s);
    double* hx = malloc((size_t)n * sizeof *hx);
    double* ux = malloc((size_t)n * sizeof *ux);
    double* xx = malloc((size_t)n * sizeof *xx);
    if (!st || !hx || !ux || !xx) {
        fb_swe_state_destroy(st);
        fb_swe_destroy(s);
        free(hx);
        free(ux);
        free(xx);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the dam-break channel");
    }
    for (int i = 0; i < n; ++i) {
        xx[i] = s->cells->x[i];
        hx[i] = xx[i] < 0.0 ? h0 : h1;
    }
    fb_swe_state_set(s, st, hx, NULL, NULL);

    /* One host step over the whole time, still water outside the channel. */
    fbStatus rc = FB_OK;
    if (t > 0.0) {
        fbDeckInput in = {NULL, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        double zero = 0.0;
        in.zeta = &zero;
        rc = fb_swe_advance(s, st, t, &in, NULL, st);
    }
    fb_swe_state_get(s, st, hx, ux, NULL);
    fb_swe_state_destroy(st);
    fb_swe_destroy(s);
    if (rc != FB_OK) {
        free(hx);
        free(ux);
        free(xx);
        return fail(msg, msg_size, rc, "the solver failed (non-finite values or too many steps)");
    }
    *n_out = n;
    *x_out = xx;
    *h_out = hx;
    *u_out = ux;
    return FB_OK;
}
