/* One body's hydrodynamic data: frequency-dependent added mass and damping, the radiation memory
 * (retardation function) computed from them, wave-excitation transfer functions, and moving
 * 6x6 data between reference points.
 *
 * Frame: freeboard's body frame (frame.h). 6x6 matrices are row-major, m[6 * i + j], degrees of
 * freedom in the order surge, sway, heave, roll, pitch, yaw; units N/m, N, N m per unit motion
 * (translations in m, rotations in rad). All values dimensional (SI).
 */
#ifndef FREEBOARD_HYDRO_H
#define FREEBOARD_HYDRO_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Added mass and damping by frequency. Arrays owned by the struct (fb_radiation_free). */
typedef struct fbRadiation {
    int count;         /* number of frequencies */
    double* w;         /* frequencies [rad/s], strictly increasing, > 0 */
    double* A;         /* added mass, count x 36 [kg, kg m, kg m^2] */
    double* B;         /* radiation damping, count x 36 [N s/m, N s, N m s] */
    double A_inf[36];  /* infinite-frequency added mass (valid when has_A_inf) */
    double A_zero[36]; /* zero-frequency added mass (valid when has_A_zero) */
    int has_A_inf, has_A_zero;
} fbRadiation;

/** Wave-excitation force per unit incident wave amplitude, by frequency and heading:
 * F(t) = Re[X(w, beta) a e^{i (w t + e)}] for a wave a cos(w t - k (x cos b + y sin b) + e)
 * (the phase convention of docs/conventions.md; the wave's phase at the body origin). Arrays
 * owned by the struct (fb_excitation_free). */
typedef struct fbExcitation {
    int freq_count;    /* frequencies */
    int heading_count; /* headings */
    double* w;         /* frequencies [rad/s], strictly increasing */
    double* beta;      /* headings [rad] in the body frame, the direction the waves travel
                          towards, from +x towards +y; strictly increasing */
    double* re;        /* real parts, [f][h][6]: index (f * heading_count + h) * 6 + dof */
    double* im;        /* imaginary parts, same layout [N/m, N m/m] */
} fbExcitation;

/** The radiation memory (retardation function) K(t) sampled at t = k dt, k = 0..count-1:
 * K(t) = (2 / pi) integral_0^inf B(w) cos(w t) dw, with B tapered to zero by a cosine over the
 * top 20 % of the table's frequencies (zero above w_max) and K tapered to zero over the last
 * 20 % of [0, t_max] (docs/theory.md, "Frequency-domain data and radiation memory"). Cummins'
 * equation uses it as (M + A_inf) x'' + integral_0^t K(t - tau) x'(tau) dtau + C x = F. */
typedef struct fbMemory {
    int count;        /* samples, t = 0 .. (count - 1) dt; K[count - 1] = 0 */
    double dt;        /* sample step [s] */
    double* K;        /* count x 36, row-major per sample: K[36 k + 6 i + j] [N/m, N/rad,
                         N m/m, N m/rad] (force per unit velocity per unit time): the memory
                         term is integral K v dtau ~ sum_k w_k K_k v(t - k dt) dt */
    double A_inf[36]; /* infinite-frequency added mass used with K [kg, kg m, kg m^2] */
} fbMemory;

/** What fb_memory_create did, for a report. */
typedef struct fbMemoryReport {
    double t_max;                /* truncation time [s] */
    double w_max;                /* highest frequency of the data [rad/s] */
    double taper_start;          /* frequency where the taper of B begins [rad/s]: the cosine
                                    taper runs from 0.8 w_max (factor 1) to w_max (factor 0) */
    double ogilvie_error;        /* largest |A_inf(Ogilvie) - A_inf(given)| / max|A_inf| over the
                                    diagonal, when A_inf is given (else -1) */
    double ogilvie_a_inf[36];    /* A_inf from the Ogilvie relation, averaged over frequencies */
    int negative_b;              /* diagonal B(w) samples below zero that were set to zero */
    int negative_b_dof[6];       /* the same per degree of freedom (noise around zero, e.g. the
                                    roll of a hemisphere about its centre, counts here too) */
    int a_inf_from_table;        /* 1 when fbMemory.A_inf is the table's, 0 when it is Ogilvie's */
    double ogilvie_dof_error[6]; /* per degree of freedom |A_inf,ii(Ogilvie) - A_inf,ii(given)|
                                    / |A_inf,ii(given)|; -1 where no A_inf is given or where
                                    |A_inf,ii| < 1e-9 max|A_inf| (e.g. a sphere's yaw) */
    double ogilvie_spread[6];    /* per degree of freedom, the standard deviation over the
                                    frequencies of the Ogilvie estimate of A_inf,ii divided by
                                    |its mean| (-1 where the mean is ~0): how well A(w) and B(w)
                                    agree with each other (causality) */
    double ogilvie_rebuild[6];   /* per degree of freedom, the error of A_ii(w) rebuilt from the
                                    A_inf used and K(t), A_inf - (1/w) int K sin(w t) dt: its
                                    RMS difference from the table's A_ii over the frequencies
                                    divided by the table's RMS A_ii (-1 where that is ~0) */
} fbMemoryReport;

/** Frees the arrays of a radiation table (the struct itself is the caller's). */
FB_API void fb_radiation_free(fbRadiation* radiation);

/** Frees the arrays of an excitation table (the struct itself is the caller's). */
FB_API void fb_excitation_free(fbExcitation* excitation);

/** Builds the radiation memory from B(w), sampled at dt [s] up to t_max [s] (count =
 * floor(t_max / dt) + 1 samples). B is integrated exactly as the piecewise-linear interpolant
 * of its samples (B(0) = 0, linear from 0 to the first frequency), multiplied by the cosine
 * taper 0.5 (1 + cos(pi (w - 0.8 w_max) / (0.2 w_max))) above 0.8 w_max and zero above w_max;
 * diagonal samples below zero are set to zero first (counted in the report); K is multiplied by
 * a cosine taper from 1 at 0.8 t_max to 0 at t_max. A_inf is
 * taken from the table when given (has_A_inf), else from the Ogilvie relation
 * A_inf = A(w) + (1 / w) integral_0^t_max K(t) sin(w t) dt averaged over the table's
 * frequencies; both are always in the report. `report` may be NULL. Returns FB_ERR_INVALID with
 * a message for an unusable table or step (fewer than 2 frequencies, w not increasing and
 * positive, a value not finite, dt <= 0, t_max < 2 dt, more than 10^7 samples), FB_ERR_NOMEM.
 * Free with fb_memory_destroy. */
FB_API fbStatus fb_memory_create(const fbRadiation* radiation, double dt, double t_max,
                                 fbMemory** out, fbMemoryReport* report, char* msg,
                                 size_t msg_size);

/** Frees a memory made by fb_memory_create. NULL is allowed. */
FB_API void fb_memory_destroy(fbMemory* memory);

/** Added mass and damping at frequency w [rad/s], interpolated linearly (held at the ends). */
FB_API void fb_radiation_at(const fbRadiation* radiation, double w, double A[36], double B[36]);

/** Excitation per unit amplitude at (w [rad/s], beta [rad]): linear in w (zero outside the
 * table's frequencies) and in heading (periodic over 2 pi when the table spans it, held
 * otherwise). */
FB_API void fb_excitation_at(const fbExcitation* excitation, double w, double beta, double re[6],
                             double im[6]);

/** Moves a 6x6 matrix of inertia type (mass, added mass, damping) from a reference point to one
 * displaced by r = (rx, ry, rz) [m] from it: with the rigid-body map T(r) of small motions,
 * out = T^T m T where eta_old = T eta_new. `out` may be `m`. */
FB_API void fb_matrix_move(const double m[36], const double r[3], double out[36]);

/** Moves a 6-vector of forces and moments [N, N m] to a point displaced by r = (rx, ry, rz) [m]
 * from its reference point: the force is unchanged, the moment becomes M - r x F (out = T^T f).
 * `out` may be `f`. */
FB_API void fb_load_move(const double f[6], const double r[3], double out[6]);

/** Moves a 6x6 stiffness matrix [N/m, N, N m] (hydrostatics, gravity, springs) from a reference
 * point to one displaced by r [m] from it. A stiffness is not moved like an inertia matrix: the
 * static forces it accompanies (weight, buoyancy) have moment arms that turn with the body, so
 * out = T^T c T + G with the rotation-rotation block G = -(f0 . r) I + r f0^T (rows and columns
 * 4..6), f0 [N] being the static (zero-order) total force of the loads that `c` describes, in
 * the body frame: (0, 0, rho g V - m g) for buoyancy and weight together (zero for a freely
 * floating body, as in a WAMIT .hst), (0, 0, rho g V) for buoyancy alone, (0, 0, -m g) for a
 * weight alone. f0 = NULL means zero, and then out = T^T c T. `out` may be `c`. */
FB_API void fb_stiffness_move(const double c[36], const double r[3], const double f0[3],
                              double out[36]);

/** The gravity stiffness of a mass m [kg] whose centre is at cg [m] from the reference point,
 * with g [m/s^2]: out has C44 = C55 = -m g zg, C46 = m g xg, C56 = m g yg and zeros elsewhere
 * (moments about the displaced reference point). A WAMIT .hst already holds this term for its
 * own mass and VCG: to use another centre of gravity cg' or mass m', add
 * fb_stiffness_weight(m', g, cg') and subtract fb_stiffness_weight(m, g, cg), never add the
 * metacentric terms again. */
FB_API void fb_stiffness_weight(double m, double g, const double cg[3], double out[36]);

/** The memory term of Cummins' equation, integral_0^t K(t - tau) v(tau) dtau [N, N m], by the
 * trapezoid rule over the samples of K: out = sum_{k=0}^{filled-1} c_k K_k v(t - k dt) dt with
 * c_k = 1/2 at k = 0 and k = filled - 1 (the start of the record, or the end of K), 1
 * otherwise; zero when filled = 1. `history` is a ring of memory->count rows of 6
 * velocities [m/s, rad/s] in the same frame and at the same step dt: row `newest` holds v(t),
 * row (newest - k) mod count holds v(t - k dt); only the first `filled` rows back from `newest`
 * are used (earlier velocities count as zero; 1 <= filled <= count). The force on the body is
 * -out. Allocates nothing. */
FB_API void fb_memory_force(const fbMemory* memory, const double* history, int newest, int filled,
                            double out[6]);

/** One body's frequency-domain data from WAMIT (read by fb_wamit_load, wamit.h), dimensional
 * (SI) and moved to freeboard's body reference point (the body-frame origin: plan centre in the
 * still waterline). Free with fb_wamit_free. */
typedef struct fbWamitData {
    fbRadiation radiation;   /* A(w), B(w), A_inf (PER = 0 rows), A_zero (PER < 0 rows) */
    fbExcitation excitation; /* X(w, beta) per unit amplitude, phase relative to the wave at the
                                body-frame origin (fbExcitation's convention); empty (counts 0)
                                when prefix.3 is absent */
    int has_excitation;      /* 1 when prefix.3 was read */
    double C[36];            /* hydrostatic and gravity stiffness from the .hst [N/m, N, N m/rad]:
                                holds WAMIT's weight term -m g z_G for `mass` at `cg` */
    double M[36];            /* mass matrix from the .mmx (valid when has_mass) */
    int has_mass;            /* 1 when prefix.mmx was read */
    double mass;             /* body mass [kg]: M11 of the .mmx, else rho V unknown (0) */
    double volume;           /* displaced volume VOLZ [m^3] from the .mmx, else 0 */
    double cb[3];            /* centre of buoyancy in the body frame [m] (with has_mass) */
    double cg[3];            /* centre of gravity in the body frame [m]: from the .mmx, else
                                (origin x, origin y, origin z + VCG) from the .frc */
    int has_cg;              /* 1 when cg is known (.mmx or .frc) */
    double origin[3];        /* WAMIT's body origin in the body frame [m] (as used) */
    double xbody[4];         /* XBODY(1-4) from the .pot [m, m, m, deg] (zero without it) */
    int has_pot;             /* 1 when prefix.pot was read */
    double depth;            /* water depth HBOT [m] from the .pot; INFINITY for deep water or
                                when unknown */
    int iperout;             /* the first column's form: from prefix.cfg, else 1 */
    double rho;              /* density used [kg/m^3] */
    double g;                /* gravity used [m/s^2] */
    double ulen;             /* length scale used [m] */
} fbWamitData;

#ifdef __cplusplus
}
#endif

#endif
