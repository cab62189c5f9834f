/* The memo's cell model of water on deck (eqs. 3-8), the deck-below-still-water check and the
 * restoring correction of eq. 12 (docs/theory.md). */
#include <freeboard/deck.h>
#include "internal.h"
#include "range.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct fbDeck {
    fbCells* cells;
    double* an;     /* alpha nu per cell [-], eq. 3 */
    double* nu;     /* nu per cell [-] */
    int nu_outside; /* cells whose tabulated nu was taken outside the table */
    fbNuMode nu_mode;
    double s0;    /* freeboard in still water [m], eq. 5 */
    double draft; /* still-water draft [m] */
    double rho;   /* water density [kg/m^3] */
    double g;     /* gravity [m/s^2] */
};

fbDeckModelDef fb_deck_model_def_default(void) {
    fbDeckModelDef m;
    m.alpha = 1.2;
    m.nu_mode = FB_NU_CONSTANT;
    m.nu = 1.8;
    m.nu_period = 0.0;  /* auto */
    m.nu_heading = NAN; /* auto */
    m.flow = FB_DECK_CELLS;
    m.swe.dx = 0.5;
    m.swe.cfl = 0.45;
    m.swe.h_film = 1e-3;
    m.swe.scheme = 1; /* FB_SWE_HANCOCK */
    return m;
}

/* Memo Tables 1 (bow) and 2 (side): nu by period and relative heading. */
static const double nu_periods[FB_NU_TABLE_PERIODS] = {4.0, 5.0, 6.25, 8.0};
static const double nu_headings[FB_NU_TABLE_HEADINGS] = {0.0, 10.0, 30.0};
static const double nu_values[2][FB_NU_TABLE_PERIODS][FB_NU_TABLE_HEADINGS] = {
    /* side (Table 2) */
    {{1.2, 1.3, 2.0}, {1.1, 1.3, 1.8}, {1.1, 1.2, 1.5}, {1.0, 1.1, 1.2}},
    /* bow (Table 1) */
    {{1.8, 1.8, 1.8}, {1.6, 1.6, 1.6}, {1.4, 1.4, 1.4}, {1.2, 1.2, 1.2}},
};

double fb_heading_fold(double heading_deg) {
    double h = fmod(heading_deg, 180.0);
    if (h < 0.0) {
        h += 180.0;
    }
    return h > 90.0 ? 180.0 - h : h;
}

/* Linear interpolation in a table row: returns the value at heading h in [0, 30]. */
static double nu_at_heading(const double row[FB_NU_TABLE_HEADINGS], double h) {
    int j = 0;
    while (j < FB_NU_TABLE_HEADINGS - 2 && h > nu_headings[j + 1]) {
        ++j;
    }
    double w = (h - nu_headings[j]) / (nu_headings[j + 1] - nu_headings[j]);
    return (1.0 - w) * row[j] + w * row[j + 1];
}

double fb_nu_table(fbRegion region, double period, double heading_deg, int* outside) {
    const double(*table)[FB_NU_TABLE_HEADINGS] = nu_values[region == FB_REGION_BOW ? 1 : 0];
    int out = 0;

    /* Headings beyond 30 deg are clamped to the 30 deg column. */
    double h = fb_heading_fold(heading_deg);
    if (h > nu_headings[FB_NU_TABLE_HEADINGS - 1]) {
        h = nu_headings[FB_NU_TABLE_HEADINGS - 1];
        out = 1;
    }

    /* Periods below 4 s are clamped; above 8 s nu - 1 decays as (8 s / T)^2. */
    double value;
    const double t_last = nu_periods[FB_NU_TABLE_PERIODS - 1];
    if (period < nu_periods[0]) {
        out = 1;
        value = nu_at_heading(table[0], h);
    } else if (period > t_last) {
        out = 1;
        double v8 = nu_at_heading(table[FB_NU_TABLE_PERIODS - 1], h);
        value = 1.0 + (v8 - 1.0) * (t_last / period) * (t_last / period);
    } else {
        int i = 0;
        while (i < FB_NU_TABLE_PERIODS - 2 && period > nu_periods[i + 1]) {
            ++i;
        }
        double w = (period - nu_periods[i]) / (nu_periods[i + 1] - nu_periods[i]);
        value = (1.0 - w) * nu_at_heading(table[i], h) + w * nu_at_heading(table[i + 1], h);
    }
    if (outside) {
        *outside = out;
    }
    return value;
}

void fb_deck_destroy(fbDeck* deck) {
    if (!deck) {
        return;
    }
    fb_cells_destroy(deck->cells);
    free(deck->an);
    free(deck->nu);
    free(deck);
}

/* Checks the model's and the water's parameters against the range table (range.h); on failure
 * writes "field = value: must be in (0, 5]" (the field of fbDeckModelDef or fbWaterDef). */
static fbStatus check_model(const fbDeckModelDef* m, const fbWaterDef* w, char* msg,
                            size_t msg_size) {
    fbStatus st =
        fb_range_check("alpha", m->alpha, (fbRange)FB_RANGE_DECK_ALPHA, NULL, msg, msg_size);
    if (st == FB_OK && m->nu_mode == FB_NU_CONSTANT) {
        st = fb_range_check("nu", m->nu, (fbRange)FB_RANGE_DECK_NU, NULL, msg, msg_size);
    }
    if (st == FB_OK && m->nu_mode != FB_NU_CONSTANT && m->nu_mode != FB_NU_TABLE &&
        m->nu_mode != FB_NU_PER_COMPONENT) {
        st = fb_fail(FB_ERR_INVALID, msg, msg_size,
                     "nu_mode = %d: must be FB_NU_CONSTANT, FB_NU_TABLE or FB_NU_PER_COMPONENT",
                     (int)m->nu_mode);
    }
    /* nu_period <= 0 stands for auto. */
    if (st == FB_OK && !(m->nu_period <= 0.0 && isfinite(m->nu_period))) {
        st = fb_range_check("nu_period", m->nu_period, (fbRange)FB_RANGE_DECK_NU_PERIOD,
                            "s (or <= 0 for auto)", msg, msg_size);
    }
    if (st == FB_OK && isinf(m->nu_heading)) {
        st = fb_fail(FB_ERR_INVALID, msg, msg_size,
                     "nu_heading = %g: must be a finite number of degrees (or NaN for auto)",
                     m->nu_heading);
    }
    if (st == FB_OK) {
        st = fb_range_check("density", w->density, (fbRange)FB_RANGE_WATER_DENSITY, "kg/m^3", msg,
                            msg_size);
    }
    if (st == FB_OK) {
        st = fb_range_check("gravity", w->gravity, (fbRange)FB_RANGE_WATER_GRAVITY, "m/s^2", msg,
                            msg_size);
    }
    return st;
}

fbStatus fb_deck_create(const fbPontoonDef* pontoon, const fbDeckDef* deck_def,
                        const fbDeckModelDef* model, const fbWaterDef* water, fbDeck** out,
                        char* msg, size_t msg_size) {
    *out = NULL;
    fbStatus st = check_model(model, water, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbDeck* d = calloc(1, sizeof *d);
    if (!d) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the deck model");
    }
    st = fb_cells_create(pontoon, deck_def, &d->cells, msg, msg_size);
    if (st != FB_OK) {
        free(d);
        return st;
    }

    /* Per-cell amplification: constant, or the memo's tables by the cell's region. */
    int n = d->cells->count;
    d->an = malloc((size_t)n * sizeof *d->an);
    d->nu = malloc((size_t)n * sizeof *d->nu);
    if (!d->an || !d->nu) {
        fb_deck_destroy(d);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the deck model");
    }
    /* auto period and heading not resolved from a sea state: the memo's 5.2 s and 0 deg. */
    double period = model->nu_period > 0.0 ? model->nu_period : 5.2;
    double heading = isnan(model->nu_heading) ? 0.0 : model->nu_heading;
    d->nu_mode = model->nu_mode;
    for (int i = 0; i < n; ++i) {
        double nu = model->nu;
        if (model->nu_mode == FB_NU_TABLE) {
            int outside = 0;
            nu = fb_nu_table((fbRegion)d->cells->region[i], period, heading, &outside);
            d->nu_outside += outside;
        } else if (model->nu_mode == FB_NU_PER_COMPONENT) {
            nu = 1.0; /* applied by the wave field, component by component */
        }
        d->nu[i] = nu;
        d->an[i] = model->alpha * nu;
    }
    d->s0 = pontoon->freeboard;
    d->draft = pontoon->draft;
    d->rho = water->density;
    d->g = water->gravity;
    *out = d;
    return FB_OK;
}

const fbCells* fb_deck_cells(const fbDeck* deck) {
    return deck->cells;
}

double fb_deck_cell_nu(const fbDeck* deck, int i) {
    return deck->nu[i];
}

double fb_deck_cell_amplification(const fbDeck* deck, int i) {
    return deck->an[i];
}

int fb_deck_nu_outside(const fbDeck* deck) {
    return deck->nu_outside;
}

fbNuMode fb_deck_nu_mode(const fbDeck* deck) {
    return deck->nu_mode;
}

double fb_deck_draft(const fbDeck* deck) {
    return deck->draft;
}

double fb_deck_freeboard(const fbDeck* deck) {
    return deck->s0;
}

/* Adds w r r^T to a symmetric 3x3 sum, r = (1, y, -x) the lever of a vertical force. */
static void add_outer(double m[3][3], double w, double y, double mx) {
    m[0][0] += w;
    m[0][1] += w * y;
    m[0][2] += w * mx;
    m[1][1] += w * y * y;
    m[1][2] += w * y * mx;
    m[2][2] += w * mx * mx;
}

static void symmetrise(double m[3][3]) {
    m[1][0] = m[0][1];
    m[2][0] = m[0][2];
    m[2][1] = m[1][2];
}

void fb_deck_loads(const fbDeck* deck, const fbDeckInput* in, fbDeckLoads* out, double* H_out,
                   double* zp_out) {
    const fbCells* c = deck->cells;
    const double* restrict x = c->x;
    const double* restrict y = c->y;
    const double* restrict a_deck = c->deck_area;
    const double* restrict a_bottom = c->bottom_area;
    const double* restrict an = deck->an;
    const double* restrict zeta = in->zeta;
    const double eta3 = in->eta[0], eta4 = in->eta[1], eta5 = in->eta[2];
    const double acc3 = in->acc[0], acc4 = in->acc[1], acc5 = in->acc[2];
    const double s0 = deck->s0, draft = deck->draft, rho = deck->rho, g = deck->g;

    memset(out, 0, sizeof *out);
    double chi_max = -INFINITY, H_max = 0.0, clearance_min = INFINITY;
    double Fz = 0.0, Mx = 0.0, My = 0.0, dFz = 0.0, dMx = 0.0, dMy = 0.0;
    int wet = 0, cut = 0, submerged = 0, emerged = 0;

    for (int i = 0; i < c->count; ++i) {
        /* Kinematics of the cell's waterline point, eqs. 4 and 7 (right-handed, with pitch). */
        double zp = eta3 + y[i] * eta4 - x[i] * eta5;
        double zpdd = acc3 + y[i] * acc4 - x[i] * acc5;
        /* Upwell and exceedance, eqs. 3 and 5. */
        double chi = an[i] * zeta[i] - zp;
        double H = chi - s0;
        H = H > 0.0 ? H : 0.0;
        if (H_out) {
            H_out[i] = H;
        }
        if (zp_out) {
            zp_out[i] = zp;
        }
        if (a_bottom[i] <= 0.0) {
            continue; /* the cell lies outside the plan shape */
        }
        chi_max = chi > chi_max ? chi : chi_max;
        double clearance = s0 + zp;
        clearance_min = clearance < clearance_min ? clearance : clearance_min;
        submerged += clearance < 0.0;

        /* Weight of the water column corrected by the deck's acceleration, eq. 6. */
        if (H > 0.0 && a_deck[i] > 0.0) {
            double mass = rho * H * a_deck[i];
            double geff = g + zpdd;
            ++wet;
            H_max = H > H_max ? H : H_max;
            out->mass += mass;
            out->mass_x += mass * x[i];
            out->mass_y += mass * y[i];
            out->mass_xx += mass * x[i] * x[i];
            out->mass_yy += mass * y[i] * y[i];
            out->mass_xy += mass * x[i] * y[i];
            if (geff >= 0.0) {
                double f = -mass * geff;
                Fz += f;
                Mx += y[i] * f;
                My -= x[i] * f;
                add_outer(out->inertia, mass, y[i], -x[i]);
                add_outer(out->tangent, rho * geff * a_deck[i], y[i], -x[i]);
            } else {
                ++cut; /* the deck falls faster than gravity: the column carries no load */
            }
        }

        /* Restoring correction: the buoyancy the linear restoring counts below a bottom that
         * has come out of still water, eq. 12 and fig. 6 (docs/theory.md). */
        double rise = zp - draft;
        if (rise > 0.0) {
            double f = rho * g * a_bottom[i] * rise;
            ++emerged;
            dFz += f;
            dMx += y[i] * f;
            dMy -= x[i] * f;
            add_outer(out->corr_tangent, rho * g * a_bottom[i], y[i], -x[i]);
        }
    }

    symmetrise(out->inertia);
    symmetrise(out->tangent);
    symmetrise(out->corr_tangent);
    out->Fz = Fz;
    out->Mx = Mx;
    out->My = My;
    out->dFz = dFz;
    out->dMx = dMx;
    out->dMy = dMy;
    out->chi_max = chi_max;
    out->H_max = H_max;
    out->exceedance = H_max;
    out->clearance_min = clearance_min;
    out->wet_cells = wet;
    out->cut_cells = cut;
    out->submerged_cells = submerged;
    out->emerged_cells = emerged;
}

fbStatus fb_deck_loads_check(const fbDeckLoads* loads, char* msg, size_t msg_size) {
    const struct {
        const char* name;
        double value;
    } v[] = {{"Fz", loads->Fz},
             {"Mx", loads->Mx},
             {"My", loads->My},
             {"dFz", loads->dFz},
             {"dMx", loads->dMx},
             {"dMy", loads->dMy},
             {"chi_max", loads->chi_max},
             {"H_max", loads->H_max},
             {"clearance_min", loads->clearance_min},
             {"mass", loads->mass}};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        if (!isfinite(v[i].value)) {
            return fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                           "the deck loads are not finite: %s = %g (the inputs are too large)",
                           v[i].name, v[i].value);
        }
    }
    return FB_OK;
}
