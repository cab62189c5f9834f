/* The memo's water-on-deck load model (eqs. 3-8), the deck-below-still-water check and the
 * restoring correction (section 3.4, eq. 12, fig. 6). See docs/theory.md.
 *
 * Frame: freeboard's body frame (frame.h). Loads are signed in that frame: Fz < 0 is downward
 * (the weight of the water on deck), Mx about +x, My about +y, both about the body origin.
 */
#ifndef FREEBOARD_DECK_H
#define FREEBOARD_DECK_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/geometry.h>
#include <freeboard/status.h>
#include <freeboard/water.h>

#ifdef __cplusplus
extern "C" {
#endif

/** How the diffraction amplification nu of eq. 3 is chosen. */
typedef enum fbNuMode {
    FB_NU_CONSTANT = 0, /**< one value for every cell (the memo's choice, 1.8) */
    FB_NU_TABLE = 1,    /**< memo Tables 1 (bow) and 2 (side) at one period and relative heading */
    FB_NU_PER_COMPONENT = 2 /**< Tables 1-2 applied to every wave component at its own period and
                                 relative heading before summation (the wave field does it): the
                                 elevation given to fb_deck_loads is then the amplified one, and
                                 the model applies alpha only */
} fbNuMode;

/** Which deck-load model a solver uses. */
typedef enum fbDeckFlow {
    FB_DECK_CELLS = 0, /**< the memo's cell model (eqs. 3-8; this header) */
    FB_DECK_SWE = 1    /**< shallow-water flow on the deck (memo section 4; swe.h) */
} fbDeckFlow;

/** The shallow-water model's main parameters (`model.swe:`; the rest at fb_swe_def_default). */
typedef struct fbDeckFlowDef {
    double dx;     /* grid spacing [m], [0.01, 10]; default 0.5 */
    double cfl;    /* Courant number of the sub-steps, (0, 0.5]; default 0.45 */
    double h_film; /* films thinner than this stay in place, their weight counted, until deeper
                      water comes within two cells [m], [1e-6, 0.1]; default 1e-3 */
    int scheme;    /* time stepping, an fbSweScheme (swe.h): 1 MUSCL-Hancock (default), 0 Heun */
} fbDeckFlowDef;

/** Parameters of the deck model. */
typedef struct fbDeckModelDef {
    double alpha;      /* wave asymmetry factor [-], eq. 3, (0, 5]; default 1.2 (memo rev 1) */
    fbNuMode nu_mode;  /* default FB_NU_CONSTANT */
    double nu;         /* constant diffraction amplification [-], (0, 10]; default 1.8 */
    double nu_period;  /* wave period for the table [s], > 0, or <= 0 for `auto`: the sea
                          state's peak period (fb_case_resolve_nu), 5.2 s without one; default
                          auto */
    double nu_heading; /* relative heading for the table [deg], any finite value, folded into
                          [0, 90], or NaN for `auto`: the sea state's direction relative to the
                          pontoon's long axis, 0 without one; default auto */
    fbDeckFlow flow;   /* `model.deck`: cells (default) or swe */
    fbDeckFlowDef swe; /* `model.swe`: dx and cfl of the shallow-water model */
} fbDeckModelDef;

/** The memo's parameters: alpha 1.2, nu 1.8 constant; table period and heading auto. */
FB_API fbDeckModelDef fb_deck_model_def_default(void);

/** Number of periods and headings in the memo's Tables 1 and 2. */
#define FB_NU_TABLE_PERIODS 4
#define FB_NU_TABLE_HEADINGS 3

/** Folds a relative heading [deg] into [0, 90]: waves along the long axis either way are 0,
 * across it 90. */
FB_API double fb_heading_fold(double heading_deg);

/** The memo's diffraction amplification for a region at a period [s] and relative heading
 * [deg, folded with fb_heading_fold]. Linear in period and heading inside the table; outside:
 * clamped below 4 s and above 30 deg, and towards 1 above 8 s as
 * 1 + (nu(8 s) - 1) (8 s / T)^2 (docs/theory.md). `outside` (may be NULL) is set to 1 when the
 * point lies outside the table, 0 otherwise. */
FB_API double fb_nu_table(fbRegion region, double period, double heading_deg, int* outside);

/** The cell model: immutable once made; any number of threads may call fb_deck_loads on it. */
typedef struct fbDeck fbDeck;

/** Builds the cell model for a pontoon. All pointers must be non-NULL except msg. Returns
 * FB_ERR_INVALID with a sentence in msg for a bad definition. Free with fb_deck_destroy. */
FB_API fbStatus fb_deck_create(const fbPontoonDef* pontoon, const fbDeckDef* deck,
                               const fbDeckModelDef* model, const fbWaterDef* water, fbDeck** out,
                               char* msg, size_t msg_size);

/** Frees a model made by fb_deck_create. NULL is allowed. */
FB_API void fb_deck_destroy(fbDeck* deck);

/** The deck cells of the model (owned by the model). */
FB_API const fbCells* fb_deck_cells(const fbDeck* deck);

/** The amplification nu used at cell i (0-based). */
FB_API double fb_deck_cell_nu(const fbDeck* deck, int i);

/** The factor alpha nu of eq. 3 at cell i (0-based): the upwell is alpha nu zeta_i - z_p. */
FB_API double fb_deck_cell_amplification(const fbDeck* deck, int i);

/** Number of cells whose tabulated nu came from outside the memo's table (0 for a constant). */
FB_API int fb_deck_nu_outside(const fbDeck* deck);

/** How the model's nu was chosen. With FB_NU_PER_COMPONENT the cells' nu is 1 here (the wave
 * field amplifies each component). */
FB_API fbNuMode fb_deck_nu_mode(const fbDeck* deck);

/** The inputs of one evaluation, in freeboard's body frame. */
typedef struct fbDeckInput {
    const double* zeta; /* incident (undisturbed) elevation at each cell [m], cells->count values */
    double eta[3];      /* heave [m], roll [rad], pitch [rad] (eta3, eta4, eta5) */
    double acc[3];      /* their accelerations [m/s^2, rad/s^2] */
} fbDeckInput;

/** The outputs of one evaluation. Index 0, 1, 2 of the 3-vectors and 3x3 matrices are heave,
 * roll, pitch (loads Fz, Mx, My). */
typedef struct fbDeckLoads {
    double Fz, Mx, My;    /* water-on-deck loads [N, N m], eqs. 6 and 8, right-handed */
    double dFz, dMx, dMy; /* restoring correction [N, N m], eq. 12: bottoms out of the water */
    double chi_max;       /* largest upwell over cells [m], eq. 3 */
    double H_max;         /* largest freeboard exceedance over cells with deck area [m], eq. 5
                             (the shallow-water model: the largest depth on deck) */
    double exceedance;    /* the water outside above the freeboard [m]: H_max; the shallow-water
                             model: max chi - s0 over the edge points (< 0: below the edge) */
    double clearance_min; /* smallest deck height above still water, s0 + z_p [m] */
    int wet_cells;        /* cells with deck area and H > 0 */
    int cut_cells;        /* wet cells with g + zdd_p < 0, whose load is set to zero */
    int submerged_cells;  /* cells whose deck is below still water (s0 + z_p < 0) */
    int emerged_cells;    /* cells whose bottom is above still water (z_p - draft > 0) */
    double mass;          /* mass of water on deck, sum rho H_i A_i [kg] */
    double mass_x;        /* its first moments sum rho H_i A_i x_i [kg m] */
    double mass_y;        /*   ... and y_i [kg m] */
    double mass_xx;       /* its second moments sum rho H_i A_i x_i^2 [kg m^2] */
    double mass_yy;       /*   ... y_i^2 [kg m^2] */
    double mass_xy;       /*   ... x_i y_i [kg m^2] */
    double inertia[3][3]; /* -d(Fz, Mx, My)/d(acc): the water's mass matrix over the cells that
                             carry load; F_deck = F_deck(acc = 0) - inertia acc */
    double tangent[3][3]; /* d(Fz, Mx, My)/d(eta3, eta4, eta5) at fixed acceleration; (0,0) is
                             +rho sum (g + zdd_i) A_i over loaded cells */
    double corr_tangent[3][3]; /* d(dFz, dMx, dMy)/d(eta3, eta4, eta5) */
} fbDeckLoads;

/** Evaluates the model once (memo eqs. 3-8 and the correction of eq. 12). `H` (may be NULL)
 * receives the exceedance of every cell [m]; `z_p` (may be NULL) the vertical motion of every
 * cell's waterline point [m], eq. 4. Never allocates. */
FB_API void fb_deck_loads(const fbDeck* deck, const fbDeckInput* in, fbDeckLoads* out, double* H,
                          double* z_p);

/** FB_OK when every number of `loads` that is written out (forces, moments, corrections,
 * upwell, exceedance, clearance, mass) is finite; else FB_ERR_NUMERIC with "the deck loads are
 * not finite: NAME = VALUE (the inputs are too large)" in msg (may be NULL). Finite but huge
 * inputs overflow (a record of 1e300 m elevations); callers add the row. */
FB_API fbStatus fb_deck_loads_check(const fbDeckLoads* loads, char* msg, size_t msg_size);

/** Draft [m] and freeboard [m] the model was built with. */
FB_API double fb_deck_draft(const fbDeck* deck);
FB_API double fb_deck_freeboard(const fbDeck* deck);

#ifdef __cplusplus
}
#endif

#endif
