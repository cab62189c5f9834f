/* The bridge's check before a run (fb_bridge_run_check_balance, src/run/bridge_balance.c): the
 * balanced default runs; a pontoon mass far from the displaced mass (1e5 kg of 3803 t: the
 * bridge rises; 3803 kg, tonnes meant, likewise; 1.3 x: it sinks) is refused before the run with
 * the mass, the displaced mass, the pontoon and its offset, the offset being the heave of the
 * whole bridge's static response (fb_bridge_sim_static) at that pontoon; a static load the
 * model applies besides the pontoons' (`extra`) is carried the same way. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/freeboard.h>
#include "bridge_run_private.h"

/* A straight bridge of 5 pontoons, 125 m apart, fixed ends (the default girder and pontoon). */
static fbCaseDef straight_case(double mass) {
    fbCaseDef def = fb_case_def_default();
    def.bridge.bridge.pontoon_count = 5;
    def.bridge.bridge.radius = 0.0;
    def.sim.duration = 1.0;
    def.body.mass = mass;
    return def;
}

static void test_balanced_default_runs(void** state) {
    (void)state;
    fbCaseDef def = straight_case(0.0);
    char msg[1024] = "";
    fbBridgeRun* run = NULL;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &run, msg, sizeof msg, NULL, 0), FB_OK);
    /* No static load at all: nothing to settle, FB_OK (with or without an extra of zeros). */
    double zeros[5 * 6] = {0};
    const fbBridgeSim* model = fb_bridge_run_sim(run);
    assert_int_equal(fb_bridge_run_check_balance(model, 5.0, 3.5, zeros, msg, sizeof msg), FB_OK);
    fb_bridge_run_destroy(run);
}

/* Refused with FB_ERR_INVALID and a message holding each of `expect` (NULL-terminated). */
static void refused(double mass, const char* const* expect) {
    fbCaseDef def = straight_case(mass);
    char msg[1024] = "";
    fbBridgeRun* run = NULL;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &run, msg, sizeof msg, NULL, 0),
                     FB_ERR_INVALID);
    assert_null(run);
    for (int i = 0; expect[i] != NULL; ++i) {
        if (strstr(msg, expect[i]) == NULL) {
            fail_msg("mass %g: '%s' not in '%s'", mass, expect[i], msg);
        }
    }
}

static void test_far_masses_refused(void** state) {
    (void)state;
    /* 1e5 kg of the 3803 t displaced: about 3.6e7 N up per pontoon on c33 = rho g Awp. */
    const char* const light[] = {"body.mass: 1e+05 kg is 2.63 % of a pontoon's displaced mass "
                                 "3.803e+06 kg",
                                 "upwards", "beyond half its draft (2.5 m)", NULL};
    refused(1e5, light);
    const char* const tonnes[] = {"body.mass: 3803 kg", "a mass in tonnes?", NULL};
    refused(3803.0, tonnes);
    const char* const heavy[] = {"150 % of a pontoon's displaced mass", "downwards",
                                 "beyond half its freeboard (1.75 m)", NULL};
    refused(1.5 * 3.803e6, heavy);
}

/* The offset in the message is the static response's heave at the pontoon it names. */
static void test_extra_load_and_offset(void** state) {
    (void)state;
    fbCaseDef def = straight_case(0.0);
    char msg[1024] = "";
    fbBridgeRun* run = NULL;
    assert_int_equal(fb_bridge_run_create(&def, NULL, &run, msg, sizeof msg, NULL, 0), FB_OK);
    const fbBridgeSim* model = fb_bridge_run_sim(run);
    const fbBridge* bridge = fb_bridge_sim_bridge(model);
    int np = fb_bridge_sim_pontoon_count(model);
    assert_int_equal(np, 5);

    /* A girder's weight of 2000 t per pontoon, downwards: the bridge sinks well beyond 1.75 m
     * (about 2e7 N on c33 of about 7e6 N/m). */
    double extra[5 * 6] = {0};
    for (int p = 0; p < np; ++p) {
        extra[6 * p + 2] = -2.0e6 * 9.81;
    }
    assert_int_equal(fb_bridge_run_check_balance(model, 5.0, 3.5, extra, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_non_null(strstr(msg, "downwards"));
    int named = 0;
    double offset = 0.0;
    const char* at = strstr(msg, "would settle ");
    assert_non_null(at);
    assert_int_equal(sscanf(at, "would settle %lf m downwards at pontoon %d", &offset, &named), 2);
    double* u = malloc((size_t)fb_beam_dof_count(bridge->beam) * sizeof *u);
    assert_non_null(u);
    assert_int_equal(fb_bridge_sim_static(model, extra, u), FB_OK);
    double g[6];
    fb_beam_node_motion(bridge->beam, u, bridge->pontoons[named - 1].body_node, g);
    /* %.3g in the message: within half a unit of its third digit. */
    assert_true(fabs(-g[2] - offset) <= 0.005 * offset + 1e-12);
    /* It is the largest sinking of all the pontoons. */
    for (int p = 0; p < np; ++p) {
        double gp[6];
        fb_beam_node_motion(bridge->beam, u, bridge->pontoons[p].body_node, gp);
        assert_true(-gp[2] <= -g[2] + 1e-12);
    }

    /* A tenth of it settles the bridge about 0.3 m: accepted. */
    for (int p = 0; p < np; ++p) {
        extra[6 * p + 2] *= 0.1;
    }
    assert_int_equal(fb_bridge_run_check_balance(model, 5.0, 3.5, extra, msg, sizeof msg), FB_OK);
    free(u);
    fb_bridge_run_destroy(run);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_balanced_default_runs),
        cmocka_unit_test(test_far_masses_refused),
        cmocka_unit_test(test_extra_load_and_offset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
