/* The coefficient table and its lookup (coefficient_table.h). */
#include <freeboard/coefficient_table.h>

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Names of the directions, indexed by fbDirection. */
static const char* const DIRECTION_NAMES[3] = {"long", "transverse", "vertical"};

const char* fb_direction_name(fbDirection direction) {
    return (int)direction >= 0 && (int)direction < 3 ? DIRECTION_NAMES[direction] : "unknown";
}

fbStatus fb_direction_parse(const char* text, fbDirection* direction) {
    for (int i = 0; i < 3; i++) {
        if (text != NULL && strcmp(text, DIRECTION_NAMES[i]) == 0) {
            *direction = (fbDirection)i;
            return FB_OK;
        }
    }
    return FB_ERR_INVALID;
}

void fb_coefficients_destroy(fbCoefficients* coefficients) {
    if (coefficients != NULL) {
        free(coefficients->entries);
        free(coefficients);
    }
}

/* Distance of x from [lo, hi] (0 inside; infinite for an unknown range). */
static double range_distance(double x, double lo, double hi) {
    if (isnan(lo) || isnan(hi)) {
        return INFINITY;
    }
    return x < lo ? lo - x : x > hi ? x - hi : 0.0;
}

const fbCoefficientEntry* fb_coefficients_find(const fbCoefficients* set, fbDirection direction,
                                               double period, double kc) {
    assert(set != NULL);
    const fbCoefficientEntry* best = NULL;
    double best_dt = INFINITY, best_dk = INFINITY;
    for (int i = 0; i < set->count; i++) {
        const fbCoefficientEntry* e = &set->entries[i];
        if (e->direction != direction) {
            continue;
        }
        /* Period first, then KC (unknown KC matches any). */
        double dt = range_distance(period, e->period_min, e->period_max);
        double dk = isnan(kc) ? 0.0 : range_distance(kc, e->kc_min, e->kc_max);
        if (best == NULL || dt < best_dt || (dt == best_dt && dk < best_dk)) {
            best = e;
            best_dt = dt;
            best_dk = dk;
        }
    }
    return best;
}
