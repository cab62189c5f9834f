/* Tests of the run module's checks (src/run/run.c): the range of validity of a pontoon's motion
 * (fb_run_check_motion, the one check of both time loops) and the static balance refused
 * before a run (fb_run_check_balance through fb_run_create). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include <freeboard/bridge_run.h>
#include <freeboard/run.h>
#include "bridge_run_private.h"

/* A sample at t = 12.5 s with one motion set. */
static fbSimSample sample_with(int dof, double value) {
    fbSimSample s;
    memset(&s, 0, sizeof s);
    s.t = 12.5;
    s.eta[dof] = value;
    return s;
}

/* Rotations up to 0.5 rad and heave up to 3 (draft + freeboard) pass; beyond, the message names
 * the time, the channel with its prefix and the limit. */
static void test_check_motion(void** state) {
    (void)state;
    char msg[1024] = "";
    const double draft = 5.0, freeboard = 3.5; /* heave limit 3 x 8.5 = 25.5 m */
    fbSimSample s = sample_with(3, 0.49);
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "", msg, sizeof msg), FB_OK);
    s = sample_with(2, -25.0);
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "", msg, sizeof msg), FB_OK);
    s = sample_with(0, 500.0); /* surge drifts freely: not a range of the deck model */
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "", msg, sizeof msg), FB_OK);

    s = sample_with(3, -0.51);
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "", msg, sizeof msg),
                     FB_ERR_NUMERIC);
    assert_non_null(strstr(msg, "t = 12.5 s: eta4 (roll) = -0.51 rad, beyond 0.5 rad"));
    assert_non_null(strstr(msg, "Likely cause"));
    s = sample_with(4, 0.6);
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "p03_", msg, sizeof msg),
                     FB_ERR_NUMERIC);
    assert_non_null(strstr(msg, "p03_eta5 (pitch) = 0.6 rad"));
    s = sample_with(5, 0.7);
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "", msg, sizeof msg),
                     FB_ERR_NUMERIC);
    assert_non_null(strstr(msg, "eta6 (yaw)"));
    s = sample_with(2, 26.0);
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "", msg, sizeof msg),
                     FB_ERR_NUMERIC);
    assert_non_null(strstr(msg, "eta3 (heave) = 26 m, beyond 3 x (draft + freeboard) = 25.5 m"));
    assert_non_null(strstr(msg, "body.mass"));
    s = sample_with(2, NAN);
    assert_int_equal(fb_run_check_motion(&s, draft, freeboard, "", msg, sizeof msg),
                     FB_ERR_NUMERIC);
}

/* A body far from its displaced mass is refused before it runs, with the displaced mass named;
 * the same mass carried by body.load runs. The default pontoon: circtangle 53 x 14.9 m, draft
 * 5 m, displaced mass rho A D = 3.803e6 kg (the figure the program prints). */
static void test_check_balance(void** state) {
    (void)state;
    char msg[1024] = "";
    fbCaseDef def = fb_case_def_default();
    def.sim.duration = 1.0;
    def.body.mass = 1e5; /* 2.6 % of the displaced mass: it would rise 4.9 m */
    fbRun* run = NULL;
    assert_int_equal(fb_run_create(&def, NULL, 0, &run, msg, sizeof msg, NULL, 0), FB_ERR_INVALID);
    assert_null(run);
    assert_non_null(
        strstr(msg, "body.mass: 1e+05 kg is 2.63 % of the displaced mass 3.803e+06 kg"));
    assert_non_null(strstr(msg, "upwards, beyond half its draft (2.5 m)"));

    /* Too heavy: it would sink more than half the freeboard. */
    def.body.mass = 6e6;
    assert_int_equal(fb_run_create(&def, NULL, 0, &run, msg, sizeof msg, NULL, 0), FB_ERR_INVALID);
    assert_non_null(strstr(msg, "downwards, beyond half its freeboard (1.75 m)"));

    /* The weight not carried by buoyancy carried by a load instead: in balance, it runs. */
    double displaced = 3.803e6;
    def.body.mass = 1e5;
    def.body.load[2] = -(displaced - def.body.mass) * def.water.gravity;
    assert_int_equal(fb_run_create(&def, NULL, 0, &run, msg, sizeof msg, NULL, 0), FB_OK);
    fb_run_destroy(run);

    /* 10 % off the displaced mass (0.5 m of heave) stays a case of its own. */
    def = fb_case_def_default();
    def.sim.duration = 1.0;
    def.body.mass = 0.9 * displaced;
    assert_int_equal(fb_run_create(&def, NULL, 0, &run, msg, sizeof msg, NULL, 0), FB_OK);
    fb_run_destroy(run);
}

/* A summary.json with a key given twice is refused with both lines, not read as the last one
 * (issue 19, item 10), for one pontoon and for a bridge. */
static void test_summary_duplicate_keys(void** state) {
    (void)state;
    static const char one[] = "{\n  \"case\": \"a\",\n  \"duration\": 10,\n  \"duration\": 20\n}\n";
    static fbRunSummary s;
    static fbBridgeRunSummary b;
    char msg[512] = "";
    assert_int_equal(fb_run_read_summary(one, sizeof one - 1, "s.json", &s, msg, sizeof msg),
                     FB_ERR_PARSE);
    assert_non_null(strstr(msg, "duplicate key"));
    msg[0] = '\0';
    assert_int_equal(fb_bridge_run_read_summary(one, sizeof one - 1, "b.json", &b, msg, sizeof msg),
                     FB_ERR_PARSE);
    assert_non_null(strstr(msg, "duplicate key"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_check_motion),
        cmocka_unit_test(test_check_balance),
        cmocka_unit_test(test_summary_duplicate_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
