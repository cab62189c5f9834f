/* The one time loop (src/run/timeloop.c) over a model of the test's own: the order of its calls per
 * step, the output grid and the recorded steps (a build-up before t = 0 on and off the grid),
 * the motion check before the statistics, a stop by the callback (the statistics left open,
 * *stopped 1), a solver's error and a failed check (the status and message handed back, the
 * statistics left open), and the adapter destroyed in every case. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <stdio.h>
#include <string.h>

#include "timeloop.h"

/* A model whose time starts at t0 and steps dt; it logs every call. */
typedef struct Fake {
    double t0, dt, t;
    long k;          /* steps taken */
    long fail_step;  /* the step whose solve fails (0: none) */
    long fail_check; /* the step whose check fails (0: none) */
    char log[4096];
    int finished, complete, destroyed;
    double row[1];
} Fake;

static void say(Fake* f, const char* what, long k) {
    size_t n = strlen(f->log);
    snprintf(f->log + n, sizeof f->log - n, "%s%ld ", what, k);
}

static fbStatus fake_step(void* self, char* msg, size_t msg_size) {
    Fake* f = self;
    f->k++;
    say(f, "S", f->k);
    if (f->fail_step > 0 && f->k == f->fail_step) {
        snprintf(msg, msg_size, "step %ld failed", f->k);
        return FB_ERR_NUMERIC;
    }
    return FB_OK;
}

static double fake_sample(void* self) {
    Fake* f = self;
    f->t = f->t0 + (double)f->k * f->dt;
    return f->t;
}

static fbStatus fake_check(void* self, int on_grid, char* msg, size_t msg_size) {
    Fake* f = self;
    say(f, on_grid ? "C" : "c", f->k);
    if (f->fail_check > 0 && f->k == f->fail_check) {
        snprintf(msg, msg_size, "check %ld failed", f->k);
        return FB_ERR_NUMERIC;
    }
    return FB_OK;
}

static void fake_record(void* self, long m, int recorded) {
    Fake* f = self;
    say(f, recorded ? "R" : "r", m);
}

static const double* fake_row(void* self) {
    Fake* f = self;
    f->row[0] = f->t;
    return f->row;
}

static const fbSimState* fake_state(void* self) {
    (void)self;
    return NULL;
}

static const fbBridgeSimState* fake_bridge_state(void* self) {
    (void)self;
    return NULL;
}

static void fake_finish(void* self, int complete) {
    Fake* f = self;
    f->finished++;
    f->complete = complete;
}

static void fake_destroy(void* self) {
    ((Fake*)self)->destroyed++;
}

static const fbTimeLoopOps fake_ops = {fake_step,         fake_sample, fake_check,
                                       fake_record,       fake_row,    fake_state,
                                       fake_bridge_state, fake_finish, fake_destroy};

/* 3 steps of build-up (t = -0.3 .. -0.1), then t = 0 .. 0.5; output every 2 steps. */
static fbTimeLoopModel fake_model(Fake* f) {
    memset(f, 0, sizeof *f);
    f->t0 = -0.3;
    f->dt = 0.1;
    fbTimeLoopModel m = {&fake_ops, f, 8, 2, 0.1};
    return m;
}

/* What the callback saw, and when it stops the run. */
typedef struct Seen {
    Fake* fake;
    long stop_at; /* the step at which it returns 1 (-1: never) */
    char log[1024];
} Seen;

static int on_step(void* user, const fbTimeLoopModel* model, const fbTimeLoopStep* s) {
    Seen* seen = user;
    size_t n = strlen(seen->log);
    assert_ptr_equal(model->self, seen->fake);
    assert_int_equal(s->steps, 8);
    if (s->recorded) {
        /* The row of a recorded step is the state's after the step. */
        assert_true(model->ops->row(model->self)[0] == s->t);
    }
    snprintf(seen->log + n, sizeof seen->log - n, "%s%ld ", s->recorded ? "W" : "w", s->step);
    say(seen->fake, "U", s->step);
    return s->step == seen->stop_at;
}

static void test_complete(void** state) {
    (void)state;
    Fake f;
    fbTimeLoopModel m = fake_model(&f);
    Seen seen = {&f, -1, ""};
    char msg[64] = "";
    int stopped = -1;
    assert_int_equal(fb_timeloop_run(&m, on_step, &seen, &stopped, msg, sizeof msg), FB_OK);
    assert_int_equal(stopped, 0);
    /* Step 0 is the initial state (no solve); the grid is m = round(t/dt) = -3..5 with m % 2 ==
     * 0 (m = -2 in the build-up is on it, not recorded); the check comes before the statistics,
     * the callback after them. */
    assert_string_equal(f.log, "c0 r-3 U0 "
                               "S1 C1 r-2 U1 "
                               "S2 c2 r-1 U2 "
                               "S3 C3 R0 U3 "
                               "S4 c4 r1 U4 "
                               "S5 C5 R2 U5 "
                               "S6 c6 r3 U6 "
                               "S7 C7 R4 U7 "
                               "S8 c8 r5 U8 ");
    assert_string_equal(seen.log, "w0 w1 w2 W3 w4 W5 w6 W7 w8 ");
    assert_int_equal(f.finished, 1);
    assert_int_equal(f.complete, 1);
    assert_int_equal(f.destroyed, 1);
    assert_null(m.self);
}

static void test_without_callback(void** state) {
    (void)state;
    Fake f;
    fbTimeLoopModel m = fake_model(&f);
    char msg[64] = "";
    assert_int_equal(fb_timeloop_run(&m, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    assert_null(strstr(f.log, "U"));
    assert_non_null(strstr(f.log, "S8 c8 r5 "));
    assert_int_equal(f.complete, 1);
    assert_int_equal(f.destroyed, 1);
}

static void test_stopped(void** state) {
    (void)state;
    Fake f;
    fbTimeLoopModel m = fake_model(&f);
    Seen seen = {&f, 5, ""};
    char msg[64] = "";
    int stopped = 0;
    assert_int_equal(fb_timeloop_run(&m, on_step, &seen, &stopped, msg, sizeof msg), FB_OK);
    assert_int_equal(stopped, 1);
    /* No step after the one the callback stopped at; the statistics stay open. */
    assert_string_equal(seen.log, "w0 w1 w2 W3 w4 W5 ");
    assert_null(strstr(f.log, "S6"));
    assert_int_equal(f.finished, 1);
    assert_int_equal(f.complete, 0);
    assert_int_equal(f.destroyed, 1);
}

static void test_solver_error(void** state) {
    (void)state;
    Fake f;
    fbTimeLoopModel m = fake_model(&f);
    f.fail_step = 4;
    Seen seen = {&f, -1, ""};
    char msg[64] = "";
    int stopped = -1;
    assert_int_equal(fb_timeloop_run(&m, on_step, &seen, &stopped, msg, sizeof msg),
                     FB_ERR_NUMERIC);
    assert_string_equal(msg, "step 4 failed");
    assert_int_equal(stopped, 0);
    /* The failed step is neither checked, recorded nor handed on. */
    assert_string_equal(seen.log, "w0 w1 w2 W3 ");
    assert_non_null(strstr(f.log, "U3 S4 "));
    assert_null(strstr(f.log, "c4"));
    assert_int_equal(f.complete, 0);
    assert_int_equal(f.destroyed, 1);
}

static void test_check_error(void** state) {
    (void)state;
    Fake f;
    fbTimeLoopModel m = fake_model(&f);
    f.fail_check = 5;
    Seen seen = {&f, -1, ""};
    char msg[64] = "";
    assert_int_equal(fb_timeloop_run(&m, on_step, &seen, NULL, msg, sizeof msg), FB_ERR_NUMERIC);
    assert_string_equal(msg, "check 5 failed");
    /* A step whose motion is out of range is not added to the statistics. */
    assert_non_null(strstr(f.log, "S5 C5 "));
    assert_null(strstr(f.log, "R2"));
    assert_string_equal(seen.log, "w0 w1 w2 W3 w4 ");
    assert_int_equal(f.complete, 0);
    assert_int_equal(f.destroyed, 1);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_complete),    cmocka_unit_test(test_without_callback),
        cmocka_unit_test(test_stopped),     cmocka_unit_test(test_solver_error),
        cmocka_unit_test(test_check_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
