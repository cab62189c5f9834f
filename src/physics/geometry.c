/* Plan shapes, column footprints and deck cells with exact areas (docs/theory.md, "Deck cells"). */
#include <freeboard/geometry.h>

#include "internal.h"
#include "range.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Tolerance for "inside the deck" and "overlapping" tests [m]. */
#define FB_GEOMETRY_TOL 1e-9

fbPontoonDef fb_pontoon_def_default(void) {
    fbPontoonDef p = {0};
    p.shape = FB_SHAPE_CIRCTANGLE;
    p.length = 53.0;
    p.beam = 14.9;
    p.draft = 5.0;
    p.freeboard = 3.5;
    p.bow_length = -1.0;
    p.column_count = 0;
    return p;
}

fbDeckDef fb_deck_def_default(void) {
    fbDeckDef d;
    d.grid = 0;
    d.nx = 1;
    d.ny = 10;
    d.area = FB_AREA_EXACT;
    return d;
}

double fb_plan_area(const fbPontoonDef* p) {
    if (p->shape == FB_SHAPE_CIRCTANGLE) {
        return (p->length - p->beam) * p->beam + FB_PI * p->beam * p->beam / 4.0;
    }
    return p->length * p->beam;
}

void fb_plan_moments(const fbPontoonDef* p, double* ixx, double* iyy) {
    double b = p->beam, l = p->length;
    if (p->shape == FB_SHAPE_RECTANGLE) {
        *ixx = b * l * l * l / 12.0;
        *iyy = l * b * b * b / 12.0;
        return;
    }
    /* Middle rectangle 2a by B, and two half discs of radius r centred at y = +-a: for one
     * half disc, integral (a + u)^2 dA = a^2 pi r^2 / 2 + 2 a (2 r^3 / 3) + pi r^4 / 8. */
    double r = 0.5 * b, a = 0.5 * l - r;
    *ixx = b * 8.0 * a * a * a / 12.0 +
           2.0 * (a * a * FB_PI * r * r / 2.0 + 4.0 * a * r * r * r / 3.0 +
                  FB_PI * r * r * r * r / 8.0);
    *iyy = 2.0 * a * b * b * b / 12.0 + FB_PI * r * r * r * r / 4.0;
}

double fb_column_area(const fbColumn* c) {
    if (c->shape == FB_COLUMN_CIRCLE) {
        return FB_PI * c->diameter * c->diameter / 4.0;
    }
    return c->width * c->length;
}

double fb_pontoon_bow_length(const fbPontoonDef* p) {
    return p->bow_length < 0.0 ? p->beam / 2.0 : p->bow_length;
}

/* Length of the overlap of [a0, a1] and [b0, b1] (0 when disjoint). */
static double overlap(double a0, double a1, double b0, double b1) {
    double lo = a0 > b0 ? a0 : b0;
    double hi = a1 < b1 ? a1 : b1;
    return hi > lo ? hi - lo : 0.0;
}

/* Antiderivative of sqrt(r^2 - x^2). */
static double half_chord_integral(double x, double r) {
    double u = x / r;
    if (u > 1.0) {
        u = 1.0;
    } else if (u < -1.0) {
        u = -1.0;
    }
    double s = r * sqrt(1.0 - u * u);
    return 0.5 * (r * u * s + r * r * asin(u));
}

static int compare_double(const void* a, const void* b) {
    double da = *(const double*)a, db = *(const double*)b;
    return (da > db) - (da < db);
}

/* A disc in the plane. */
typedef struct Disc {
    double cx, cy, r;
} Disc;

/* Most discs in one intersection: every column plus one end of the plan. */
#define FB_MAX_DISCS (FB_MAX_COLUMNS + 1)

/* Area of the intersection of n discs with the rectangle [x0, x1] x [y0, y1], exactly. At each
 * abscissa the intersection is the interval [max(y0, cy_k - s_k), min(y1, cy_k + s_k)],
 * s_k = sqrt(r_k^2 - (x - cx_k)^2). Which curve bounds it can change only where two curves
 * meet: at the discs' horizontal extremes, where a circle crosses y0 or y1, and where two
 * circles cross. Between those abscissae each bound is a line or one arc, integrated in closed
 * form with half_chord_integral. */
static double discs_rect_area(const Disc* d, int n, double x0, double x1, double y0, double y1) {
    if (y1 <= y0 || x1 <= x0) {
        return 0.0;
    }
    if (n == 0) {
        return (x1 - x0) * (y1 - y0);
    }

    /* The abscissae where some disc reaches: the intersection of their extents with [x0, x1]. */
    double xa = x0, xb = x1;
    for (int k = 0; k < n; ++k) {
        xa = d[k].cx - d[k].r > xa ? d[k].cx - d[k].r : xa;
        xb = d[k].cx + d[k].r < xb ? d[k].cx + d[k].r : xb;
    }
    if (xb <= xa) {
        return 0.0;
    }

    /* Breakpoints inside (xa, xb). */
    double pts[2 + 4 * FB_MAX_DISCS + FB_MAX_DISCS * (FB_MAX_DISCS - 1)];
    int np = 0;
    pts[np++] = xa;
    for (int k = 0; k < n; ++k) {
        const double ys[2] = {y0, y1};
        for (int e = 0; e < 2; ++e) {
            double dy = ys[e] - d[k].cy;
            if (fabs(dy) < d[k].r) {
                double h = sqrt(d[k].r * d[k].r - dy * dy);
                double cand[2] = {d[k].cx - h, d[k].cx + h};
                for (int m = 0; m < 2; ++m) {
                    if (cand[m] > xa && cand[m] < xb) {
                        pts[np++] = cand[m];
                    }
                }
            }
        }
        for (int l = k + 1; l < n; ++l) {
            double ex = d[l].cx - d[k].cx, ey = d[l].cy - d[k].cy;
            double dist = hypot(ex, ey);
            if (dist <= 0.0 || dist >= d[k].r + d[l].r || dist <= fabs(d[k].r - d[l].r)) {
                continue; /* no crossing: apart, concentric or one inside the other */
            }
            double along = (d[k].r * d[k].r - d[l].r * d[l].r + dist * dist) / (2.0 * dist);
            double h2 = d[k].r * d[k].r - along * along;
            double h = h2 > 0.0 ? sqrt(h2) : 0.0;
            double mx = d[k].cx + along * ex / dist;
            double cand[2] = {mx - h * ey / dist, mx + h * ey / dist};
            for (int m = 0; m < 2; ++m) {
                if (cand[m] > xa && cand[m] < xb) {
                    pts[np++] = cand[m];
                }
            }
        }
    }
    pts[np++] = xb;
    qsort(pts, (size_t)np, sizeof pts[0], compare_double);

    /* Integrate each piece, identifying its bounds at the piece's midpoint. */
    double area = 0.0;
    for (int j = 0; j + 1 < np; ++j) {
        double p = pts[j], q = pts[j + 1];
        if (q <= p) {
            continue;
        }
        double m = 0.5 * (p + q);
        double upper = y1, lower = y0;
        int up = -1, lo = -1;
        for (int k = 0; k < n; ++k) {
            double u = m - d[k].cx;
            double s = sqrt(fmax(d[k].r * d[k].r - u * u, 0.0));
            if (d[k].cy + s < upper) {
                upper = d[k].cy + s;
                up = k;
            }
            if (d[k].cy - s > lower) {
                lower = d[k].cy - s;
                lo = k;
            }
        }
        if (upper <= lower) {
            continue;
        }
        double w = q - p;
        double top = up < 0 ? y1 * w
                            : d[up].cy * w + half_chord_integral(q - d[up].cx, d[up].r) -
                                  half_chord_integral(p - d[up].cx, d[up].r);
        double bottom = lo < 0 ? y0 * w
                               : d[lo].cy * w - (half_chord_integral(q - d[lo].cx, d[lo].r) -
                                                 half_chord_integral(p - d[lo].cx, d[lo].r));
        area += top - bottom;
    }
    return area;
}

/* Area of one disc inside a rectangle. */
static double disc_rect_area(double cx, double cy, double r, double x0, double x1, double y0,
                             double y1) {
    Disc d = {cx, cy, r};
    return discs_rect_area(&d, 1, x0, x1, y0, y1);
}

double fb_plan_area_in_rect(const fbPontoonDef* p, double x0, double x1, double y0, double y1) {
    double hb = 0.5 * p->beam, hl = 0.5 * p->length;
    if (p->shape == FB_SHAPE_RECTANGLE) {
        return overlap(x0, x1, -hb, hb) * overlap(y0, y1, -hl, hl);
    }
    /* Circtangle: the middle rectangle plus a half-disc at each end. */
    double a = hl - hb;
    double area = overlap(x0, x1, -hb, hb) * overlap(y0, y1, -a, a);
    if (y1 > a) {
        area += disc_rect_area(0.0, a, hb, x0, x1, y0 > a ? y0 : a, y1);
    }
    if (y0 < -a) {
        area += disc_rect_area(0.0, -a, hb, x0, x1, y0, y1 < -a ? y1 : -a);
    }
    return area;
}

/* Inclusion-exclusion over the columns from `next` on, added to the intersection so far (the
 * rectangle [x0, x1] x [y0, y1] and `nd` discs). Returns the signed sum over every non-empty
 * subset that extends the current one; supersets of an empty intersection are skipped. */
static double union_terms(const fbPontoonDef* p, int next, Disc* discs, int nd, double x0,
                          double x1, double y0, double y1, int depth) {
    double sum = 0.0;
    for (int k = next; k < p->column_count; ++k) {
        const fbColumn* c = &p->columns[k];
        double ax0 = x0, ax1 = x1, ay0 = y0, ay1 = y1;
        int and_ = nd;
        if (c->shape == FB_COLUMN_CIRCLE) {
            discs[and_++] = (Disc){c->x, c->y, 0.5 * c->diameter};
        } else {
            ax0 = fmax(ax0, c->x - 0.5 * c->width);
            ax1 = fmin(ax1, c->x + 0.5 * c->width);
            ay0 = fmax(ay0, c->y - 0.5 * c->length);
            ay1 = fmin(ay1, c->y + 0.5 * c->length);
        }
        double area = discs_rect_area(discs, and_, ax0, ax1, ay0, ay1);
        if (area <= 0.0) {
            continue;
        }
        /* Odd subsets add, even subsets subtract. */
        sum += (depth % 2 == 0 ? area : -area);
        sum += union_terms(p, k + 1, discs, and_, ax0, ax1, ay0, ay1, depth + 1);
    }
    return sum;
}

/* Area of the union of the column footprints inside [x0, x1] x [y0, y1]: columns may overlap
 * (a circular shaft on a rectangular base, say); the overlap is deck area once lost. */
static double columns_area_in_rect(const fbPontoonDef* p, double x0, double x1, double y0,
                                   double y1) {
    Disc discs[FB_MAX_DISCS];
    return union_terms(p, 0, discs, 0, x0, x1, y0, y1, 0);
}

double fb_columns_area(const fbPontoonDef* p) {
    double hb = 0.5 * p->beam, hl = 0.5 * p->length;
    return columns_area_in_rect(p, -hb, hb, -hl, hl);
}

/* Distance by which the point (x, y) lies inside the plan shape (negative outside). */
static double inside_margin(const fbPontoonDef* p, double x, double y) {
    double hb = 0.5 * p->beam, hl = 0.5 * p->length;
    if (p->shape == FB_SHAPE_RECTANGLE) {
        double mx = hb - fabs(x), my = hl - fabs(y);
        return mx < my ? mx : my;
    }
    /* A circtangle is the set of points within B/2 of the segment x = 0, |y| <= L/2 - B/2. */
    double a = hl - hb;
    double dy = fabs(y) > a ? fabs(y) - a : 0.0;
    return hb - sqrt(x * x + dy * dy);
}

/* Writes a message and a field name; returns FB_ERR_INVALID. */
static fbStatus invalid(char* msg, size_t msg_size, char* field, size_t field_size,
                        const char* field_name, const char* text) {
    if (msg && msg_size) {
        snprintf(msg, msg_size, "%s", text);
    }
    if (field && field_size) {
        snprintf(field, field_size, "%s", field_name);
    }
    return FB_ERR_INVALID;
}

/* Checks a size against the range table; writes "field = value: must be in (0, inf) m". */
static fbStatus check_size(const char* name, double v, char* msg, size_t msg_size, char* field,
                           size_t field_size, const char* field_name) {
    char text[160];
    if (fb_range_check(name, v, (fbRange)FB_RANGE_PONTOON_SIZE, "m", text, sizeof text) == FB_OK) {
        return FB_OK;
    }
    return invalid(msg, msg_size, field, field_size, field_name, text);
}

fbStatus fb_pontoon_validate(const fbPontoonDef* p, char* msg, size_t msg_size, char* field,
                             size_t field_size) {
    char text[256], name[32];

    /* Sizes. */
    if (p->shape != FB_SHAPE_RECTANGLE && p->shape != FB_SHAPE_CIRCTANGLE) {
        return invalid(msg, msg_size, field, field_size, "shape",
                       "the shape must be rectangle or circtangle");
    }
    const struct {
        const char* key;
        double value;
    } sizes[] = {
        {"length", p->length}, {"beam", p->beam}, {"draft", p->draft}, {"freeboard", p->freeboard}};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; ++i) {
        if (check_size(sizes[i].key, sizes[i].value, msg, msg_size, field, field_size,
                       sizes[i].key) != FB_OK) {
            return FB_ERR_INVALID;
        }
    }
    if (p->shape == FB_SHAPE_CIRCTANGLE && p->beam > p->length) {
        snprintf(text, sizeof text,
                 "the beam (%g m) is larger than the length (%g m): a circtangle's beam cannot "
                 "exceed its length",
                 p->beam, p->length);
        return invalid(msg, msg_size, field, field_size, "beam", text);
    }
    if (p->bow_length >= 0.0 && !(p->bow_length <= 0.5 * p->length)) {
        snprintf(text, sizeof text, "the bow length (%g m) exceeds half the length (%g m)",
                 p->bow_length, 0.5 * p->length);
        return invalid(msg, msg_size, field, field_size, "bow_length", text);
    }
    if (!isfinite(p->bow_length)) {
        return invalid(msg, msg_size, field, field_size, "bow_length",
                       "the bow length must be a finite number of metres");
    }

    /* Columns: sizes and inside the deck (they may overlap each other). */
    if (p->column_count < 0 || p->column_count > FB_MAX_COLUMNS) {
        snprintf(text, sizeof text, "at most %d columns are allowed, got %d", FB_MAX_COLUMNS,
                 p->column_count);
        return invalid(msg, msg_size, field, field_size, "columns", text);
    }
    for (int i = 0; i < p->column_count; ++i) {
        const fbColumn* c = &p->columns[i];
        snprintf(name, sizeof name, "columns[%d]", i);
        if (!isfinite(c->x) || !isfinite(c->y)) {
            return invalid(msg, msg_size, field, field_size, name,
                           "the column centre must be finite");
        }
        double margin;
        if (c->shape == FB_COLUMN_CIRCLE) {
            if (check_size("diameter", c->diameter, msg, msg_size, field, field_size, name) !=
                FB_OK) {
                return FB_ERR_INVALID;
            }
            margin = inside_margin(p, c->x, c->y) - 0.5 * c->diameter;
        } else if (c->shape == FB_COLUMN_RECTANGLE) {
            if (check_size("width", c->width, msg, msg_size, field, field_size, name) != FB_OK ||
                check_size("length", c->length, msg, msg_size, field, field_size, name) != FB_OK) {
                return FB_ERR_INVALID;
            }
            /* The plan shape is convex: the rectangle is inside if its corners are. */
            margin = INFINITY;
            for (int k = 0; k < 4; ++k) {
                double cx = c->x + ((k & 1) ? 0.5 : -0.5) * c->width;
                double cy = c->y + ((k & 2) ? 0.5 : -0.5) * c->length;
                double m = inside_margin(p, cx, cy);
                margin = m < margin ? m : margin;
            }
        } else {
            return invalid(msg, msg_size, field, field_size, name,
                           "the column shape must be circle or rectangle");
        }
        if (margin < -FB_GEOMETRY_TOL) {
            snprintf(text, sizeof text,
                     "the column centred at (%g, %g) reaches %.3g m outside the deck", c->x, c->y,
                     -margin);
            return invalid(msg, msg_size, field, field_size, name, text);
        }
    }
    return FB_OK;
}

void fb_cells_destroy(fbCells* cells) {
    if (!cells) {
        return;
    }
    free(cells->x);
    free(cells->y);
    free(cells->deck_area);
    free(cells->bottom_area);
    free(cells->region);
    free(cells);
}

fbStatus fb_cells_create(const fbPontoonDef* p, const fbDeckDef* d, fbCells** out, char* msg,
                         size_t msg_size) {
    *out = NULL;
    fbStatus st = fb_pontoon_validate(p, msg, msg_size, NULL, 0);
    if (st != FB_OK) {
        return st;
    }
    int nx = d->grid ? d->nx : 1;
    if (nx < 1 || d->ny < 1) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "the deck needs at least one cell in each direction, got %d x %d", nx,
                       d->ny);
    }
    st = fb_count_check((double)nx * d->ny, FB_COUNT_MAX_CELLS, 4.0 * sizeof(double) + 1.0,
                        "deck: the number of cells nx x ny", "of memory", msg, msg_size);
    if (st != FB_OK) {
        return st;
    }

    /* Allocate. */
    fbCells* c = calloc(1, sizeof *c);
    if (!c) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the deck cells");
    }
    int n = nx * d->ny;
    c->count = n;
    c->nx = nx;
    c->ny = d->ny;
    c->x = malloc((size_t)n * sizeof *c->x);
    c->y = malloc((size_t)n * sizeof *c->y);
    c->deck_area = malloc((size_t)n * sizeof *c->deck_area);
    c->bottom_area = malloc((size_t)n * sizeof *c->bottom_area);
    c->region = malloc((size_t)n);
    if (!c->x || !c->y || !c->deck_area || !c->bottom_area || !c->region) {
        fb_cells_destroy(c);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the deck cells");
    }

    /* Centres, areas and regions, row by row with x fastest. */
    double hb = 0.5 * p->beam, hl = 0.5 * p->length;
    c->cell_dx = p->beam / nx;
    c->cell_dy = p->length / d->ny;
    double bow_start = hl - fb_pontoon_bow_length(p);
    double column_total = fb_columns_area(p);
    double plan = fb_plan_area(p);
    for (int iy = 0; iy < d->ny; ++iy) {
        double y0 = -hl + iy * c->cell_dy, y1 = -hl + (iy + 1) * c->cell_dy;
        for (int ix = 0; ix < nx; ++ix) {
            int i = ix + nx * iy;
            double x0 = -hb + ix * c->cell_dx, x1 = -hb + (ix + 1) * c->cell_dx;
            c->x[i] = -hb + (ix + 0.5) * c->cell_dx;
            c->y[i] = -hl + (iy + 0.5) * c->cell_dy;
            if (d->area == FB_AREA_UNIFORM) {
                c->bottom_area[i] = plan / n;
                c->deck_area[i] = (plan - column_total) / n;
            } else {
                double bottom = fb_plan_area_in_rect(p, x0, x1, y0, y1);
                double deck = bottom - columns_area_in_rect(p, x0, x1, y0, y1);
                c->bottom_area[i] = bottom;
                c->deck_area[i] = deck > 0.0 ? deck : 0.0;
            }
            c->region[i] = fabs(c->y[i]) > bow_start ? FB_REGION_BOW : FB_REGION_SIDE;
        }
    }

    /* Totals; every number finite (finite but huge dimensions overflow in the areas). */
    for (int i = 0; i < n; ++i) {
        c->deck_total += c->deck_area[i];
        c->bottom_total += c->bottom_area[i];
        if (!isfinite(c->x[i]) || !isfinite(c->y[i]) || !isfinite(c->deck_area[i]) ||
            !isfinite(c->bottom_area[i])) {
            fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                    "deck cell %d: its centre or area is not finite (x %g m, y %g m, deck area "
                    "%g m^2): the pontoon's dimensions are too large",
                    i + 1, c->x[i], c->y[i], c->deck_area[i]);
            fb_cells_destroy(c);
            return FB_ERR_NUMERIC;
        }
    }
    if (!isfinite(c->deck_total) || !isfinite(c->bottom_total)) {
        fb_cells_destroy(c);
        return fb_fail(FB_ERR_NUMERIC, msg, msg_size,
                       "the deck's total area is not finite: the pontoon's dimensions are too "
                       "large");
    }
    *out = c;
    return FB_OK;
}
