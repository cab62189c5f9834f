/* Tests of the heading-table reader of `freeboard drag --table` (src/io/drag_table.c): a table with
 * areas, comments, a byte-order mark and an absolute path reads as written; every refusal names
 * the file, the line and the field, and the fields that strtod would take but the reader must not
 * (hexadecimal, inf, nan) are refused. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <freeboard/coefficients.h>

/* Parses `text` as "t.csv" from the folder "cfd". */
static fbStatus parse(const char* text, fbDragTable** table, char* msg, size_t msg_size) {
    return fb_drag_table_parse(text, strlen(text), "t.csv", "cfd", table, msg, msg_size);
}

static void test_reads_rows(void** state) {
    (void)state;
    fbDragTable* t = NULL;
    char msg[256] = "";
    const char* text = "\xef\xbb\xbf# runs at 3 knots\n"
                       "heading, force ,area\r\n"
                       "0,hull1.csv,14.9\n"
                       "\n"
                       "15,/abs/hull2.csv,\n"
                       "90,beam.csv,5.3e1\n";
    assert_int_equal(parse(text, &t, msg, sizeof msg), FB_OK);
    assert_non_null(t);
    assert_int_equal(t->count, 3);
    assert_true(t->rows[0].heading == 0.0 && t->rows[0].area == 14.9);
    assert_string_equal(t->rows[0].force, "cfd/hull1.csv");
    assert_int_equal(t->rows[0].line, 3);
    /* An absolute path is kept; an empty area is NAN (--area then applies). */
    assert_string_equal(t->rows[1].force, "/abs/hull2.csv");
    assert_true(isnan(t->rows[1].area));
    assert_int_equal(t->rows[1].line, 5);
    assert_true(t->rows[2].heading == 90.0 && t->rows[2].area == 53.0);
    fb_drag_table_destroy(t);

    /* Columns in any order, no area column, no base folder. */
    t = NULL;
    const char* two = "force,heading\nrun.dat,-30.5\n";
    assert_int_equal(fb_drag_table_parse(two, strlen(two), NULL, NULL, &t, msg, sizeof msg), FB_OK);
    assert_int_equal(t->count, 1);
    assert_string_equal(t->rows[0].force, "run.dat");
    assert_true(t->rows[0].heading == -30.5 && isnan(t->rows[0].area));
    fb_drag_table_destroy(t);
}

/* Each bad table is refused with a message holding `expect`, and no table. */
static void refused(const char* text, size_t length, const char* expect) {
    fbDragTable* t = (fbDragTable*)&t; /* not NULL: the reader must reset it */
    char msg[256] = "";
    fbStatus st = fb_drag_table_parse(text, length, "t.csv", "cfd", &t, msg, sizeof msg);
    if (st == FB_OK || t != NULL || strstr(msg, expect) == NULL) {
        fail_msg("table '%s': status %d, message '%s', expected '%s'", text, st, msg, expect);
    }
}

static void test_refusals(void** state) {
    (void)state;
    const char* cases[][2] = {
        {"heading,force,force\n0,a,b\n", "t.csv:1: column 3 'force': given twice"},
        {"heading,force,speed\n0,a,1\n", "t.csv:1: column 3 'speed': unknown"},
        {"heading,area\n0,14.9\n", "t.csv:1: the header must name the columns heading and force"},
        {"heading;force\n0;a\n", "t.csv:1: semicolons"},
        {"heading,force\n0,a,extra\n", "t.csv:2: 3 fields, the header has 2 columns"},
        {"heading,force,area\n0,a\n", "t.csv:2: 2 fields, the header has 3 columns"},
        {"heading,force\nzero,a\n", "t.csv:2: heading 'zero' is not a number"},
        {"heading,force\n0x1,a\n", "t.csv:2: heading '0x1' is not a number"},
        {"heading,force\ninf,a\n", "t.csv:2: heading 'inf' is not a number"},
        {"heading,force\n1e999,a\n", "t.csv:2: heading '1e999' is not a number"},
        {"heading,force,area\n0,a,nan\n", "t.csv:2: area 'nan' is not an area >= 0"},
        {"heading,force,area\n0,a,-1\n", "t.csv:2: area '-1' is not an area >= 0"},
        {"heading,force,area\n0,a,0x10\n", "t.csv:2: area '0x10' is not an area >= 0"},
        {"heading,force\n0, \n", "t.csv:2: force: the field is empty"},
        {"heading,force\n0,a", "t.csv:2: the last line has no end of line"},
        {"heading,force\n", "t.csv: a header but no rows"},
        {"", "t.csv: no header (heading,force[,area]) and no rows: the file is empty"},
        {"# only a comment\n\n", "the file is empty"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        refused(cases[i][0], strlen(cases[i][0]), cases[i][1]);
    }
    /* A NUL byte inside the text (the length counts past it). */
    refused("heading,force\n0,a\0b\n", 20, "t.csv:2: a NUL character");
}

static void test_read_file(void** state) {
    (void)state;
    char msg[512] = "";
    fbDragTable* t = NULL;
    assert_int_equal(fb_drag_table_read("/nonexistent/table.csv", &t, msg, sizeof msg), FB_ERR_IO);
    assert_null(t);
    assert_non_null(strstr(msg, "the heading table: cannot open '/nonexistent/table.csv'"));

    /* Relative force files are found beside the table. */
    char path[] = "/tmp/fb_drag_table_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE* f = fdopen(fd, "w");
    assert_non_null(f);
    fputs("heading,force\n0,hull.csv\n", f);
    fclose(f);
    assert_int_equal(fb_drag_table_read(path, &t, msg, sizeof msg), FB_OK);
    assert_string_equal(t->rows[0].force, "/tmp/hull.csv");
    fb_drag_table_destroy(t);
    remove(path);
    fb_drag_table_destroy(NULL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reads_rows),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_read_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
