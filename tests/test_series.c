/* The time-series writers and reader (series.h) and the 17-digit number text (numtext.h). */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>
#include <freeboard/series.h>

#include "numtext.h"

/* A fixed xorshift stream: the same doubles on every machine. */
static uint64_t rnd_state = 88172645463325252ULL;
static uint64_t rnd(void) {
    rnd_state ^= rnd_state << 13;
    rnd_state ^= rnd_state >> 7;
    rnd_state ^= rnd_state << 17;
    return rnd_state;
}

/* Doubles of every kind: random bit patterns (all exponents, subnormals, NaN and infinities),
 * ratios of integers, and uniform values over 40 decades. */
static double any_double(long i) {
    uint64_t u = rnd();
    double x;
    switch (i % 3) {
        case 0:
            memcpy(&x, &u, sizeof x);
            return x;
        case 1:
            return (double)(rnd() % 2000000) / (double)(1 + rnd() % 1000);
        default:
            return ((double)(u >> 11) / 9007199254740992.0 - 0.5) *
                   pow(10.0, (double)((int)(rnd() % 40) - 20));
    }
}

/* Every text reads back as the same double, and the layout is "%.17g"'s: the same text apart
 * from the 17th digit near a rounding tie (numtext.h), which happens for far fewer than 1 %
 * of the values. */
static void numtext_round_trips(void** state) {
    (void)state;
    char a[FB_NUMTEXT_MAX], b[64];
    long n = 2000000, differ = 0;
    for (long i = 0; i < n; ++i) {
        double x = any_double(i);
        int len = fb_numtext_g17(x, a);
        assert_int_equal(len, (int)strlen(a));
        assert_true(len < FB_NUMTEXT_MAX);
        double y = strtod(a, NULL);
        if (isnan(x)) {
            assert_true(isnan(y));
        } else {
            assert_memory_equal(&x, &y, sizeof x);
        }
        snprintf(b, sizeof b, "%.17g", x);
        if (strcmp(a, b) != 0) {
            ++differ;
            /* Then the two decimals differ by one unit of the 17th digit. */
            long double da = strtold(a, NULL), db = strtold(b, NULL);
            long double unit = powl(10.0L, floorl(log10l(fabsl(db))) - 16.0L);
            assert_true(fabsl(da - db) <= 1.01L * unit); /* strtold: 64-bit mantissas */
        }
    }
    assert_true(differ < n / 100);
}

static void numtext_special_values(void** state) {
    (void)state;
    char a[FB_NUMTEXT_MAX], b[64];
    const double xs[] = {0.0,
                         -0.0,
                         1.0,
                         0.1,
                         1e-5,
                         1e-4,
                         123456789.0,
                         1e16,
                         1e17,
                         -2.5,
                         5e-324,
                         DBL_MAX,
                         1e300,
                         3.4855e6,
                         INFINITY,
                         -INFINITY,
                         0.30000000000000004,
                         9.999999999999999e22};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; ++i) {
        fb_numtext_g17(xs[i], a);
        snprintf(b, sizeof b, "%.17g", xs[i]);
        assert_string_equal(a, b);
    }
}

/* A layout of two scalars and one quantity on three pontoons, and two stations. */
static fbSeriesLayout* small_layout(void) {
    fbSeriesLayout* l = NULL;
    assert_int_equal(fb_series_layout_create(&l), FB_OK);
    const fbSeriesChannel ch[] = {
        {"zeta", "zeta", "m", "elevation", FB_SERIES_SCALAR, 0},
        {"p01_eta3", "eta3", "m", "heave", FB_SERIES_PONTOON, 0},
        {"p02_eta3", "eta3", "m", "heave", FB_SERIES_PONTOON, 1},
        {"p03_eta3", "eta3", "m", "heave", FB_SERIES_PONTOON, 2},
        {"s01_My", "My", "N m", "moment", FB_SERIES_STATION, 0},
        {"s02_My", "My", "N m", "moment", FB_SERIES_STATION, 1},
    };
    for (size_t i = 0; i < sizeof ch / sizeof ch[0]; ++i) {
        assert_int_equal(fb_series_layout_add(l, &ch[i]), FB_OK);
    }
    const double ps[] = {100.0, 225.0, 350.0}, ss[] = {100.0, 225.0};
    assert_int_equal(fb_series_layout_coordinate(l, FB_SERIES_PONTOON, 3, ps), FB_OK);
    assert_int_equal(fb_series_layout_coordinate(l, FB_SERIES_STATION, 2, ss), FB_OK);
    return l;
}

static void layout_refuses_clashes(void** state) {
    (void)state;
    fbSeriesLayout* l = small_layout();
    fbSeriesChannel dup = {"zeta", "zeta2", "m", "", FB_SERIES_SCALAR, 0};
    assert_int_equal(fb_series_layout_add(l, &dup), FB_ERR_INVALID);
    fbSeriesChannel units = {"p04_eta3", "eta3", "rad", "", FB_SERIES_PONTOON, 3};
    assert_int_equal(fb_series_layout_add(l, &units), FB_ERR_INVALID);
    fbSeriesChannel dim = {"s03_eta3", "eta3", "m", "", FB_SERIES_STATION, 2};
    assert_int_equal(fb_series_layout_add(l, &dim), FB_ERR_INVALID);
    fb_series_layout_destroy(l);
}

static void select_by_patterns(void** state) {
    (void)state;
    fbSeriesLayout* l = small_layout();
    unsigned char sel[6];
    char msg[256];
    assert_int_equal(fb_series_select(l, "p0*_eta3,s02_*", sel, msg, sizeof msg), FB_OK);
    const unsigned char want[6] = {0, 1, 1, 1, 0, 1};
    assert_memory_equal(sel, want, sizeof want);
    assert_int_equal(fb_series_select(l, NULL, sel, msg, sizeof msg), FB_OK);
    for (int i = 0; i < 6; ++i) {
        assert_int_equal(sel[i], 1);
    }
    assert_int_equal(fb_series_select(l, "zeta,nothing*", sel, msg, sizeof msg), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "'nothing*'"));
    assert_int_equal(fb_series_select(l, "zeta,,eta", sel, msg, sizeof msg), FB_ERR_INVALID);
    fb_series_layout_destroy(l);
}

/* Writes `rows` rows of awkward values in a format and reads them back. */
static void write_rows(const fbSeriesLayout* l, const unsigned char* sel, fbSeriesFormat format,
                       const char* path, long rows, int chunk, int background) {
    fbSeriesWriterDef def = fb_series_writer_def_default();
    def.layout = l;
    def.background = background;
    def.selected = sel;
    def.chunk = chunk;
    def.title = "test";
    def.case_text = "name: test\n";
    fbSeriesWriter* w = NULL;
    char msg[256];
    assert_int_equal(fb_series_writer_create(&def, format, path, &w, msg, sizeof msg), FB_OK);
    double v[6];
    for (long r = 0; r < rows; ++r) {
        for (int c = 0; c < 6; ++c) {
            v[c] = sin(0.1 * (double)r + c) * pow(10.0, c - 3) + 1e-300 * (double)c;
        }
        assert_int_equal(fb_series_write(w, 0.1 * (double)r, v, msg, sizeof msg), FB_OK);
    }
    assert_int_equal(fb_series_writer_rows(w), rows);
    assert_int_equal(fb_series_writer_close(w, msg, sizeof msg), FB_OK);
}

static void check_rows(const fbSeriesTable* t, const char* name, int c, long rows) {
    int k = fb_series_table_find(t, name);
    assert_true(k >= 0);
    assert_int_equal(t->rows, rows);
    for (long r = 0; r < rows; ++r) {
        double want = sin(0.1 * (double)r + c) * pow(10.0, c - 3) + 1e-300 * (double)c;
        double tw = 0.1 * (double)r;
        assert_memory_equal(&t->values[(size_t)k * (size_t)rows + (size_t)r], &want, sizeof want);
        assert_memory_equal(&t->t[r], &tw, sizeof tw);
    }
}

/* Both formats read back bit for bit, under the CSV names; rows that do not fill a chunk are
 * flushed at the close. */
static void round_trip_both_formats(void** state) {
    (void)state;
    fbSeriesLayout* l = small_layout();
    char nc[64], csv[64], msg[256];
    snprintf(nc, sizeof nc, "series_%d.nc", (int)getpid());
    snprintf(csv, sizeof csv, "series_%d.csv", (int)getpid());
    char bg[64];
    snprintf(bg, sizeof bg, "series_bg_%d.nc", (int)getpid());
    long rows = 1000;
    write_rows(l, NULL, FB_SERIES_NETCDF, nc, rows, 64, 0);
    write_rows(l, NULL, FB_SERIES_CSV, csv, rows, 64, 0);
    write_rows(l, NULL, FB_SERIES_NETCDF, bg, rows, 64, 1); /* blocks written by a thread */
    const char* paths[3] = {nc, csv, bg};
    for (int f = 0; f < 3; ++f) {
        fbSeriesTable t;
        assert_int_equal(fb_series_read(paths[f], &t, msg, sizeof msg), FB_OK);
        assert_int_equal(t.columns, 6);
        for (int c = 0; c < 6; ++c) {
            check_rows(&t, fb_series_layout_channel(l, c)->name, c, rows);
        }
        fb_series_table_free(&t);
    }
    remove(nc);
    remove(csv);
    remove(bg);
    fb_series_layout_destroy(l);
}

/* A record of many blocks (the file closed and opened again every 64 of them, src/io/series.c)
 * reads back bit for bit, written in the caller's thread and by the background writer, and
 * nothing is printed on stderr (netCDF 4.9.0 lets HDF5 report its attribute probes in a
 * thread it was not initialised in). */
static void reopened_file_reads_back(void** state) {
    (void)state;
    fbSeriesLayout* l = small_layout();
    char nc[64], bg[64], err[64], msg[256];
    snprintf(nc, sizeof nc, "reopen_%d.nc", (int)getpid());
    snprintf(bg, sizeof bg, "reopen_bg_%d.nc", (int)getpid());
    snprintf(err, sizeof err, "reopen_%d.err", (int)getpid());
    long rows = 4 * 64 * 3 + 3; /* 193 blocks of 4 rows: three reopens and a part block */
    fflush(stderr);
    int saved = dup(STDERR_FILENO);
    FILE* e = fopen(err, "w");
    assert_non_null(e);
    assert_true(saved >= 0 && dup2(fileno(e), STDERR_FILENO) >= 0);
    write_rows(l, NULL, FB_SERIES_NETCDF, nc, rows, 4, 0);
    write_rows(l, NULL, FB_SERIES_NETCDF, bg, rows, 4, 1);
    fflush(stderr);
    assert_true(dup2(saved, STDERR_FILENO) >= 0);
    close(saved);
    assert_int_equal(fseek(e, 0, SEEK_END), 0);
    long printed = ftell(e);
    fclose(e);
    assert_int_equal(printed, 0);
    const char* paths[2] = {nc, bg};
    for (int f = 0; f < 2; ++f) {
        fbSeriesTable t;
        assert_int_equal(fb_series_read(paths[f], &t, msg, sizeof msg), FB_OK);
        for (int c = 0; c < 6; ++c) {
            check_rows(&t, fb_series_layout_channel(l, c)->name, c, rows);
        }
        fb_series_table_free(&t);
    }
    remove(nc);
    remove(bg);
    remove(err);
    fb_series_layout_destroy(l);
}

/* A selection writes the union of the selected pontoons for every selected quantity. */
static void selection_in_netcdf(void** state) {
    (void)state;
    fbSeriesLayout* l = small_layout();
    unsigned char sel[6];
    char nc[64], msg[256];
    snprintf(nc, sizeof nc, "select_%d.nc", (int)getpid());
    assert_int_equal(fb_series_select(l, "p02_eta3,p03_*", sel, msg, sizeof msg), FB_OK);
    write_rows(l, sel, FB_SERIES_NETCDF, nc, 10, 4, 1);
    fbSeriesTable t;
    assert_int_equal(fb_series_read(nc, &t, msg, sizeof msg), FB_OK);
    assert_int_equal(t.columns, 2);
    check_rows(&t, "p02_eta3", 2, 10);
    check_rows(&t, "p03_eta3", 3, 10);
    assert_int_equal(fb_series_table_find(&t, "zeta"), -1);
    fb_series_table_free(&t);
    remove(nc);
    fb_series_layout_destroy(l);
}

/* A CSV cut mid-line, a field that is not a number, a header without t: errors with the line. */
static void csv_errors_name_the_line(void** state) {
    (void)state;
    const char* cases[][2] = {
        {"t,a\n0,1\n0.1,2", ":3:"},
        {"t,a\n0,1\n0.1,x2\n", ":3: a: 'x2'"},
        {"time,a\n0,1\n", ":1:"},
        {"t;a\n0;1\n", "semicolon"},
        {"t,a\n0,1,2\n", ":2: more fields"},
    };
    char path[64], msg[256];
    snprintf(path, sizeof path, "bad_%d.csv", (int)getpid());
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        FILE* f = fopen(path, "w");
        assert_non_null(f);
        fputs(cases[i][0], f);
        fclose(f);
        fbSeriesTable t;
        assert_int_equal(fb_series_read(path, &t, msg, sizeof msg), FB_ERR_PARSE);
        assert_non_null(strstr(msg, cases[i][1]));
    }
    remove(path);
}

/* A full disk is reported as the system says it. */
static void full_disk_is_an_error(void** state) {
    (void)state;
    if (access("/dev/full", W_OK) != 0) {
        fail_msg("/dev/full is needed for this test");
    }
    fbSeriesLayout* l = small_layout();
    fbSeriesWriterDef def = fb_series_writer_def_default();
    def.layout = l;
    fbSeriesWriter* w = NULL;
    char msg[256];
    assert_int_equal(fb_series_writer_create(&def, FB_SERIES_CSV, "/dev/full", &w, msg, sizeof msg),
                     FB_OK);
    double v[6] = {1, 2, 3, 4, 5, 6};
    fbStatus st = FB_OK;
    for (long r = 0; r < 200000 && st == FB_OK; ++r) {
        st = fb_series_write(w, (double)r, v, msg, sizeof msg);
    }
    if (st == FB_OK) {
        st = fb_series_writer_close(w, msg, sizeof msg);
    } else {
        fb_series_writer_close(w, NULL, 0);
    }
    assert_int_equal(st, FB_ERR_IO);
    assert_non_null(strstr(msg, "No space left on device"));
    fb_series_layout_destroy(l);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(numtext_round_trips),     cmocka_unit_test(numtext_special_values),
        cmocka_unit_test(layout_refuses_clashes),  cmocka_unit_test(select_by_patterns),
        cmocka_unit_test(round_trip_both_formats), cmocka_unit_test(reopened_file_reads_back),
        cmocka_unit_test(selection_in_netcdf),     cmocka_unit_test(csv_errors_name_the_line),
        cmocka_unit_test(full_disk_is_an_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
