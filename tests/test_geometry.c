/* Deck cells: exact areas, numbering, regions, columns and validation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include <freeboard/geometry.h>

#define PI 3.14159265358979323846

/* Area of the part of a disc of radius r beyond a chord at distance d from its centre. */
static double segment(double r, double d) {
    return r * r * acos(d / r) - d * sqrt(r * r - d * d);
}

static fbCells* make(const fbPontoonDef* p, int grid, int nx, int ny, fbAreaMode mode) {
    fbDeckDef d = {grid, nx, ny, mode};
    fbCells* c = NULL;
    char msg[256];
    assert_int_equal(fb_cells_create(p, &d, &c, msg, sizeof msg), FB_OK);
    return c;
}

/* Exact circtangle areas sum to (L - B) B + pi B^2 / 4 within 1e-12 and are symmetric. */
static void test_circtangle_areas_sum_and_symmetry(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    const double exact = (p.length - p.beam) * p.beam + PI * p.beam * p.beam / 4.0;
    assert_true(fabs(fb_plan_area(&p) - exact) <= 1e-12 * exact);
    const int layouts[][3] = {{0, 1, 10}, {0, 1, 7}, {0, 1, 1}, {0, 1, 53}, {1, 6, 20}, {1, 5, 9}};
    for (size_t k = 0; k < sizeof layouts / sizeof layouts[0]; ++k) {
        fbCells* c = make(&p, layouts[k][0], layouts[k][1], layouts[k][2], FB_AREA_EXACT);
        double sum = 0.0;
        for (int i = 0; i < c->count; ++i) {
            sum += c->bottom_area[i];
            /* Mirror cell through the origin: (ix, iy) -> (nx-1-ix, ny-1-iy). */
            int ix = i % c->nx, iy = i / c->nx;
            int j = (c->nx - 1 - ix) + c->nx * (c->ny - 1 - iy);
            int m = (c->nx - 1 - ix) + c->nx * iy; /* mirror across x = 0 */
            assert_true(fabs(c->bottom_area[i] - c->bottom_area[j]) <= 1e-12 * exact);
            assert_true(fabs(c->bottom_area[i] - c->bottom_area[m]) <= 1e-12 * exact);
            assert_true(c->bottom_area[i] >= 0.0);
        }
        assert_true(fabs(sum - exact) <= 1e-12 * exact);
        assert_true(fabs(c->bottom_total - exact) <= 1e-12 * exact);
        fb_cells_destroy(c);
    }
}

/* The default 10 strips against circle-segment areas worked by hand. */
static void test_default_strip_areas_by_hand(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbCells* c = make(&p, 0, 1, 10, FB_AREA_EXACT);
    const double r = p.beam / 2.0, a = p.length / 2.0 - r, dy = p.length / 10.0;
    /* Strip 1: wholly in the rounded end, beyond a chord 21.2 - 19.05 = 2.15 m from its centre. */
    double d1 = (p.length / 2.0 - dy) - a;
    double s1 = segment(r, d1);
    /* Strip 2: the rest of the half disc plus the rectangle from -19.05 to -15.9. */
    double s2 = PI * r * r / 2.0 - s1 + (a - (p.length / 2.0 - 2.0 * dy)) * p.beam;
    assert_true(fabs(c->bottom_area[0] - s1) <= 1e-12 * s1);
    assert_true(fabs(c->bottom_area[1] - s2) <= 1e-12 * s2);
    assert_true(fabs(c->bottom_area[4] - dy * p.beam) <= 1e-12 * dy * p.beam);
    /* Centres y_i = -L/2 + (i - 1/2) L/N, x_i = 0, numbered from -y to +y. */
    for (int i = 0; i < 10; ++i) {
        assert_true(fabs(c->y[i] - (-p.length / 2.0 + (i + 0.5) * dy)) < 1e-12);
        assert_true(c->x[i] == 0.0);
    }
    /* Regions: the rounded ends are the bow region. */
    assert_int_equal(c->region[0], FB_REGION_BOW);
    /* Strip 2 straddles the end of the rectangle; its centre (-18.55 m) is on the side. */
    assert_int_equal(c->region[1], FB_REGION_SIDE);
    assert_int_equal(c->region[9], FB_REGION_BOW);
    fb_cells_destroy(c);
}

/* Uniform areas: every cell gets the totals divided by the count. */
static void test_uniform_areas(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    p.column_count = 1;
    p.columns[0] = (fbColumn){FB_COLUMN_CIRCLE, 0.0, 0.0, 8.0, 0.0, 0.0};
    fbCells* c = make(&p, 0, 1, 10, FB_AREA_UNIFORM);
    double plan = fb_plan_area(&p), col = PI * 16.0;
    for (int i = 0; i < 10; ++i) {
        assert_true(fabs(c->bottom_area[i] - plan / 10.0) <= 1e-12 * plan);
        assert_true(fabs(c->deck_area[i] - (plan - col) / 10.0) <= 1e-12 * plan);
    }
    fb_cells_destroy(c);
}

/* Grid numbering is row by row, x fastest, and a rectangle's cells are all equal. */
static void test_grid_numbering_rectangle(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    p.shape = FB_SHAPE_RECTANGLE;
    fbCells* c = make(&p, 1, 3, 4, FB_AREA_EXACT);
    assert_int_equal(c->count, 12);
    double dx = p.beam / 3.0, dy = p.length / 4.0;
    for (int i = 0; i < 12; ++i) {
        int ix = i % 3, iy = i / 3;
        assert_true(fabs(c->x[i] - (-p.beam / 2.0 + (ix + 0.5) * dx)) < 1e-12);
        assert_true(fabs(c->y[i] - (-p.length / 2.0 + (iy + 0.5) * dy)) < 1e-12);
        assert_true(fabs(c->bottom_area[i] - dx * dy) <= 1e-12 * dx * dy);
    }
    /* The rectangle's bow region is B/2 at each end by default. */
    assert_true(fabs(fb_pontoon_bow_length(&p) - p.beam / 2.0) < 1e-15);
    fb_cells_destroy(c);
}

/* Columns: their footprints leave the bottom area and leave the deck area, cell by cell. */
static void test_columns_in_cells(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    p.column_count = 2;
    p.columns[0] = (fbColumn){FB_COLUMN_CIRCLE, 0.0, 12.0, 8.0, 0.0, 0.0};
    p.columns[1] = (fbColumn){FB_COLUMN_RECTANGLE, 0.0, -12.0, 0.0, 6.0, 10.0};
    fbCells* c = make(&p, 1, 4, 12, FB_AREA_EXACT);
    double plan = fb_plan_area(&p), cols = PI * 16.0 + 60.0;
    assert_true(fabs(c->bottom_total - plan) <= 1e-12 * plan);
    assert_true(fabs(c->deck_total - (plan - cols)) <= 1e-12 * plan);
    for (int i = 0; i < c->count; ++i) {
        assert_true(c->deck_area[i] <= c->bottom_area[i] + 1e-12);
    }
    fb_cells_destroy(c);
}

/* Validation: each rule names its field. */
static void test_validation(void** state) {
    (void)state;
    char msg[256], field[32];
    fbPontoonDef p = fb_pontoon_def_default();
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_OK);

    p.beam = 60.0;
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_ERR_INVALID);
    assert_string_equal(field, "beam");
    assert_non_null(strstr(msg, "larger than the length"));

    p = fb_pontoon_def_default();
    p.draft = -5.0;
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_ERR_INVALID);
    assert_string_equal(field, "draft");
    assert_string_equal(msg, "draft = -5: must be in (0, inf) m");
    p = fb_pontoon_def_default();
    p.column_count = 1;
    p.columns[0] = (fbColumn){FB_COLUMN_RECTANGLE, 0.0, 0.0, 0.0, 4.0, NAN};
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_ERR_INVALID);
    assert_string_equal(field, "columns[0]");
    assert_string_equal(msg, "length = nan: must be finite and in (0, inf) m");

    /* A circle column whose edge passes the rounded end. */
    p = fb_pontoon_def_default();
    p.column_count = 1;
    p.columns[0] = (fbColumn){FB_COLUMN_CIRCLE, 0.0, 24.0, 8.0, 0.0, 0.0};
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_ERR_INVALID);
    assert_string_equal(field, "columns[0]");
    assert_non_null(strstr(msg, "outside the deck"));
    /* Touching the rounded end from inside is allowed: the centre 7.45 - 4 from the end circle's.
     */
    p.columns[0].y = p.length / 2.0 - p.beam / 2.0 + (p.beam / 2.0 - 4.0);
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_OK);

    /* A rectangle column whose corner leaves the rounded end. */
    p.columns[0] = (fbColumn){FB_COLUMN_RECTANGLE, 0.0, 22.0, 0.0, 14.0, 2.0};
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_ERR_INVALID);
    assert_string_equal(field, "columns[0]");
}

/* Area of the plan inside rectangles that cut the rounded ends in known ways. */
static void test_plan_area_in_rect(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    double r = p.beam / 2.0, a = p.length / 2.0 - r;
    /* A quarter of the +y end disc. */
    double q = fb_plan_area_in_rect(&p, 0.0, 100.0, a, 100.0);
    assert_true(fabs(q - PI * r * r / 4.0) <= 1e-12 * q);
    /* A thin slice x in [1, 2] across the end disc: integral of the chord by hand. */
    double s = fb_plan_area_in_rect(&p, 1.0, 2.0, a, 100.0);
    double f2 = 0.5 * (2.0 * sqrt(r * r - 4.0) + r * r * asin(2.0 / r));
    double f1 = 0.5 * (1.0 * sqrt(r * r - 1.0) + r * r * asin(1.0 / r));
    assert_true(fabs(s - (f2 - f1)) <= 1e-12 * s);
    /* A rectangle that misses the shape. */
    assert_true(fb_plan_area_in_rect(&p, 10.0, 11.0, 0.0, 1.0) == 0.0);
}

/* Overlapping columns: their union is counted once, cell by cell. The example, a circle
 * of 8 m inside a 6 x 10 m rectangle at the centre, loses pi 16 + 60 - (pi 16 - 2 seg(4, 3)); two
 * equal circles lose 2 pi r^2 less their lens. */
static void test_overlapping_columns(void** state) {
    (void)state;
    char msg[256], field[32];
    fbPontoonDef p = fb_pontoon_def_default();
    p.column_count = 2;
    p.columns[0] = (fbColumn){FB_COLUMN_CIRCLE, 0.0, 0.0, 8.0, 0.0, 0.0};
    p.columns[1] = (fbColumn){FB_COLUMN_RECTANGLE, 0.0, 0.0, 0.0, 6.0, 10.0};
    assert_int_equal(fb_pontoon_validate(&p, msg, sizeof msg, field, sizeof field), FB_OK);
    double union1 = PI * 16.0 + 60.0 - (PI * 16.0 - 2.0 * segment(4.0, 3.0));
    assert_true(fabs(fb_columns_area(&p) - union1) <= 1e-12 * union1);
    const int grids[][2] = {{1, 10}, {5, 16}, {7, 23}};
    for (size_t k = 0; k < 3; ++k) {
        fbCells* c = make(&p, 1, grids[k][0], grids[k][1], FB_AREA_EXACT);
        double lost = c->bottom_total - c->deck_total;
        assert_true(fabs(lost - union1) <= 1e-12 * fb_plan_area(&p));
        fb_cells_destroy(c);
    }

    /* Two circles of radius 3 whose centres are 4 m apart, and a third far away. */
    const double r = 3.0, d = 4.0;
    double lens = 2.0 * r * r * acos(d / (2.0 * r)) - 0.5 * d * sqrt(4.0 * r * r - d * d);
    p.column_count = 3;
    p.columns[0] = (fbColumn){FB_COLUMN_CIRCLE, -1.0, 5.0, 2.0 * r, 0.0, 0.0};
    p.columns[1] = (fbColumn){FB_COLUMN_CIRCLE, 1.0, 5.0 + sqrt(12.0), 2.0 * r, 0.0, 0.0};
    p.columns[2] = (fbColumn){FB_COLUMN_CIRCLE, 0.0, -15.0, 2.0, 0.0, 0.0};
    double union2 = 2.0 * PI * r * r - lens + PI;
    assert_true(fabs(fb_columns_area(&p) - union2) <= 1e-12 * union2);
    fbCells* c = make(&p, 1, 6, 20, FB_AREA_EXACT);
    assert_true(fabs((c->bottom_total - c->deck_total) - union2) <= 1e-12 * fb_plan_area(&p));
    fb_cells_destroy(c);
}

/* Plan second moments against fine strips of the exact areas (integral of y^2 over each strip
 * approximated by its centre: error ~ dy^2 / 12 of the area, below 1e-7 relative at 20000 strips).
 */
static void test_plan_moments(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    for (int shape = 0; shape < 2; ++shape) {
        p.shape = shape ? FB_SHAPE_CIRCTANGLE : FB_SHAPE_RECTANGLE;
        double ixx, iyy;
        fb_plan_moments(&p, &ixx, &iyy);
        const int n = 20000;
        double sy = 0.0, sx = 0.0;
        for (int i = 0; i < n; ++i) {
            double y0 = -p.length / 2 + i * p.length / n, y1 = y0 + p.length / n;
            double ym = 0.5 * (y0 + y1);
            sy += ym * ym * fb_plan_area_in_rect(&p, -p.beam, p.beam, y0, y1);
            double x0 = -p.beam / 2 + i * p.beam / n, x1 = x0 + p.beam / n;
            double xm = 0.5 * (x0 + x1);
            sx += xm * xm * fb_plan_area_in_rect(&p, x0, x1, -p.length, p.length);
        }
        assert_true(fabs(sy - ixx) <= 1e-7 * ixx);
        assert_true(fabs(sx - iyy) <= 1e-7 * iyy);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_circtangle_areas_sum_and_symmetry),
        cmocka_unit_test(test_default_strip_areas_by_hand),
        cmocka_unit_test(test_uniform_areas),
        cmocka_unit_test(test_grid_numbering_rectangle),
        cmocka_unit_test(test_columns_in_cells),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_plan_area_in_rect),
        cmocka_unit_test(test_overlapping_columns),
        cmocka_unit_test(test_plan_moments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
