/* A table of hydrodynamic coefficients (added mass, linear and quadratic damping, equivalent drag
 * coefficient) per direction of the pontoon, each entry with the range of wave periods and KC it
 * holds for, and the lookup a model makes in it (fb_coefficients_find). The table is read from
 * and written to a coefficient file by coefficients.h; this header is what a model needs of it.
 */
#ifndef FREEBOARD_COEFFICIENT_TABLE_H
#define FREEBOARD_COEFFICIENT_TABLE_H

#include <freeboard/export.h>
#include <freeboard/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/** A direction of the pontoon's motion, in the pontoon's own axes. */
typedef enum fbDirection {
    FB_DIRECTION_LONG = 0,       /**< along the long axis (the CFD report's X, heading 0) */
    FB_DIRECTION_TRANSVERSE = 1, /**< across it */
    FB_DIRECTION_VERTICAL = 2    /**< heave */
} fbDirection;

/** One set of coefficients and where it holds. */
typedef struct fbCoefficientEntry {
    fbDirection direction;
    double period_min; /* range of periods it holds for [s], period_min <= period_max */
    double period_max;
    double kc_min; /* range of KC [-]; NAN when unknown */
    double kc_max;
    double added_mass;        /* A [kg] */
    double linear_damping;    /* B1 [N s/m] */
    double quadratic_damping; /* Bq [N s^2/m^2] >= 0; 0 when not fitted */
    double cd;                /* equivalent drag coefficient on `area` [-]; NAN when unknown */
    double area;              /* projected area A_p of cd [m^2]; NAN when unknown */
    int cases;                /* CFD cases behind the entry (0 when not stated) */
} fbCoefficientEntry;

/** A coefficient file. Entries owned. */
typedef struct fbCoefficients {
    int count;
    fbCoefficientEntry* entries; /* count entries, in the file's order within each direction */
    double density;              /* water density of cd [kg/m^3] */
    char source[256];            /* how it was made (free text), may be empty */
} fbCoefficients;

/** Name of a direction: "long", "transverse", "vertical". Static storage. */
FB_API const char* fb_direction_name(fbDirection direction);

/** Parses a direction name. FB_ERR_INVALID otherwise. */
FB_API fbStatus fb_direction_parse(const char* text, fbDirection* direction);

/** Frees a set. NULL is allowed. */
FB_API void fb_coefficients_destroy(fbCoefficients* coefficients);

/** The entry of `direction` for a period T [s] and KC [-] (NAN: any): among the entries whose
 * period range holds T, the one whose KC range holds KC or is nearest to it; without such an
 * entry, the one whose period range is nearest to T. NULL when the direction has no entry. */
FB_API const fbCoefficientEntry* fb_coefficients_find(const fbCoefficients* coefficients,
                                                      fbDirection direction, double period,
                                                      double kc);

#ifdef __cplusplus
}
#endif

#endif
