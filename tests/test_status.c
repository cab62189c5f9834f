/* Status helpers: the count check every count derived from a user's numbers passes through
 * (issue 19, item 8); and every error return carrying a message, driven by failing each
 * allocation of the library's entry points in turn (item 12). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include <freeboard/freeboard.h>
#include "bridge_run_private.h"

static void test_count_check_limits(void** state) {
    (void)state;
    char msg[256] = "";
    /* Inside the limit, and exactly at it. */
    assert_int_equal(fb_count_check(0.0, 10.0, 8.0, "x", "of memory", msg, sizeof msg), FB_OK);
    assert_int_equal(fb_count_check(10.0, 10.0, 8.0, "x", "of memory", msg, sizeof msg), FB_OK);
    /* Over it: the limit and the memory (3e9 values of 8 bytes: 24 GB) in the sentence. */
    assert_int_equal(fb_count_check(3e9, 2e8, 8.0, "the rows", "of memory", msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_string_equal(msg, "the rows is 3e+09, more than the limit of 2e+08 (it would take "
                             "24 GB of memory)");
    /* Counts that would overflow a long, and ones that are not counts. */
    assert_int_equal(fb_count_check(1e300, 1e9, 0.0, "steps", NULL, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_string_equal(msg, "steps is 1e+300, more than the limit of 1e+09");
    assert_int_equal(fb_count_check(INFINITY, 1e9, 1.0, "steps", NULL, msg, sizeof msg),
                     FB_ERR_INVALID);
    assert_non_null(strstr(msg, "not a count"));
    assert_int_equal(fb_count_check(NAN, 1e9, 1.0, "steps", NULL, msg, sizeof msg), FB_ERR_INVALID);
    assert_int_equal(fb_count_check(-1.0, 1e9, 1.0, "steps", NULL, NULL, 0), FB_ERR_INVALID);
}

/* A deck of too many cells is refused before anything is allocated, with the memory named. */
static void test_cells_over_the_limit(void** state) {
    (void)state;
    fbPontoonDef p = fb_pontoon_def_default();
    fbDeckDef d = fb_deck_def_default();
    d.grid = 1;
    d.nx = 100000;
    d.ny = 100000;
    fbCells* cells = NULL;
    char msg[256] = "";
    assert_int_equal(fb_cells_create(&p, &d, &cells, msg, sizeof msg), FB_ERR_INVALID);
    assert_null(cells);
    assert_non_null(strstr(msg, "deck: the number of cells nx x ny is 1e+10, more than the "
                                "limit of 1e+08 (it would take 330 GB of memory)"));
}

/* ---- Out of memory: the k-th allocation fails, for k = 1, 2, ... ---------------------------
 * malloc, calloc and realloc of this program (and so of the library and libyaml in it) are
 * replaced by glibc's own behind a countdown; not under AddressSanitizer, which replaces them
 * itself. */
#if defined(__SANITIZE_ADDRESS__)
#define FB_FAIL_ALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FB_FAIL_ALLOC 0
#endif
#endif
#if !defined(FB_FAIL_ALLOC) && defined(__GLIBC__)
#define FB_FAIL_ALLOC 1
#endif

#if FB_FAIL_ALLOC
#include <execinfo.h>

extern void* __libc_malloc(size_t size);
extern void* __libc_calloc(size_t count, size_t size);
extern void* __libc_realloc(void* p, size_t size);

static long alloc_calls, alloc_fail_at; /* the failing call (0: none) */
static void* alloc_where[12];           /* its call stack, for the report */
static int alloc_depth;

static int alloc_fails(void) {
    if (alloc_fail_at > 0 && ++alloc_calls == alloc_fail_at) {
        alloc_depth = backtrace(alloc_where, 12);
        return 1;
    }
    return 0;
}
void* malloc(size_t size) {
    return alloc_fails() ? NULL : __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
    return alloc_fails() ? NULL : __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) {
    return alloc_fails() ? NULL : __libc_realloc(p, size);
}

/* One entry point under test: runs it, frees what it made, returns its status. */
typedef fbStatus (*Operation)(char* msg, size_t msg_size);

/* Fails the operation's allocations one at a time: every failure must return an error with a
 * message (not "error: " and nothing) and no crash; the operation must succeed when nothing
 * fails. Returns the number of allocations tried. */
static long fail_each_allocation(const char* name, Operation op) {
    char msg[512];
    long k = 1;
    for (;; ++k) {
        msg[0] = '\0';
        alloc_calls = 0;
        alloc_fail_at = k;
        fbStatus st = op(msg, sizeof msg);
        long calls = alloc_calls;
        alloc_fail_at = 0;
        if (st != FB_OK && msg[0] == '\0') {
            backtrace_symbols_fd(alloc_where, alloc_depth, 2); /* addr2line -e test_status */
            fail_msg("%s: allocation %ld failed: status %d (%s) with no message", name, k, st,
                     fb_status_str(st));
        }
        if (calls < k) { /* nothing failed: it must succeed */
            if (st != FB_OK) {
                fail_msg("%s: fails without a failed allocation: %s", name, msg);
            }
            break;
        }
    }
    return k - 1;
}

static fbCaseDef oom_case; /* large: static */

static fbStatus op_case(char* msg, size_t msg_size) {
    static const char text[] = "name: oom\ndeck:\n  grid: [4, 20]\nwaves:\n  hs: 2.0\n";
    return fb_case_load_string(text, sizeof text - 1, "oom.yml", &oom_case, msg, msg_size);
}

/* The default case pinned to the constant coefficients (hydro.wamit: none): on pontoon53 with
 * the state-space fit, each of its hundreds of allocations failed in turn is a run with a fit,
 * minutes in all (op_run_wamit fails those of the WAMIT files and the convolution). */
static fbStatus op_run(char* msg, size_t msg_size) {
    fbCaseDef def = fb_case_def_default();
    def.body.wamit_prefix[0] = '\0';
    def.sim.duration = 20.0;
    fbRun* run = NULL;
    char warnings[256];
    fbStatus st = fb_run_create(&def, NULL, 1, &run, msg, msg_size, warnings, sizeof warnings);
    if (st == FB_OK) {
        fbRunStats stats;
        fb_run_stats_init(&stats);
        st = fb_run_model(fb_run_sim(run), &stats, NULL, NULL, NULL, msg, msg_size);
    }
    fb_run_destroy(run);
    return st;
}

/* The default case on pontoon53: its files, the radiation memory by convolution (5 s of K) and
 * the WAMIT excitation; the state-space fit's allocations are left out (see op_run). */
static fbStatus op_run_wamit(char* msg, size_t msg_size) {
    fbCaseDef def = fb_case_def_default();
    def.body.radiation_memory = FB_MEMORY_CONVOLUTION;
    def.body.memory_time = 5.0;
    def.sim.duration = 5.0;
    fbRun* run = NULL;
    fbStatus st = fb_run_create(&def, NULL, 0, &run, msg, msg_size, NULL, 0);
    if (st == FB_OK) {
        fbRunStats stats;
        fb_run_stats_init(&stats);
        st = fb_run_model(fb_run_sim(run), &stats, NULL, NULL, NULL, msg, msg_size);
    }
    fb_run_destroy(run);
    return st;
}

/* The default case with a bridge of three pontoons, pinned to the constant coefficients as
 * op_run. */
static fbStatus op_bridge(char* msg, size_t msg_size) {
    fbCaseDef def = fb_case_def_default();
    def.body.wamit_prefix[0] = '\0';
    def.sim.duration = 5.0;
    def.bridge.bridge.pontoon_count = 3;
    fbBridgeRun* run = NULL;
    char warnings[256];
    fbStatus st = fb_bridge_run_create(&def, NULL, &run, msg, msg_size, warnings, sizeof warnings);
    fbBridgeRunStats* stats = NULL;
    if (st == FB_OK && fb_bridge_run_stats_create(run, &stats) != FB_OK) {
        snprintf(msg, msg_size, "%s", fb_status_str(FB_ERR_NOMEM)); /* no message buffer */
        st = FB_ERR_NOMEM;
    }
    if (st == FB_OK) {
        st = fb_bridge_run_model(run, 0, stats, NULL, NULL, NULL, msg, msg_size);
    }
    fb_bridge_run_stats_destroy(stats);
    fb_bridge_run_destroy(run);
    return st;
}

static fbStatus op_readers(char* msg, size_t msg_size) {
    static const char force[] = "t,Fx\n0,1\n0.5,2\n1,3\n1.5,2\n2,1\n";
    static const char coef[] = "format: freeboard-coefficients 1\ndensity: 1025\nlong:\n"
                               "  - {period: [5, 15], kc: [0.5, 4], added_mass: 5e5, "
                               "linear_damping: 4e4, quadratic_damping: 1e4, cd: 0.5, area: 70, "
                               "cases: 2}\n";
    static const char spectrum[] = "w,S\n0.2,0\n0.5,1\n1.0,0.5\n2.0,0\n";
    static const char cases[] = "cases:\n  - {name: A, force: f.csv, period: 2, velocity: 1}\n";
    fbForceSignal* f = NULL;
    fbForceSelect sel = {0};
    fbStatus st = fb_forces_parse(force, sizeof force - 1, "f.csv", &sel, &f, msg, msg_size);
    fb_forces_destroy(f);
    fbSpectrumTable* t = NULL;
    if (st == FB_OK) {
        st = fb_spectrum_table_parse(spectrum, sizeof spectrum - 1, "s.csv", &t, msg, msg_size);
    }
    fb_spectrum_table_destroy(t);
    fbHarmonicCases* hc = NULL;
    if (st == FB_OK) {
        st = fb_harmonic_cases_parse(cases, sizeof cases - 1, "T.yml", "", &hc, msg, msg_size);
    }
    fb_harmonic_cases_destroy(hc);
    fbCoefficients* c = NULL;
    if (st == FB_OK) {
        st = fb_coefficients_parse(coef, sizeof coef - 1, "c.yml", &c, msg, msg_size);
    }
    fb_coefficients_destroy(c);
    return st;
}

static fbStatus op_dambreak(char* msg, size_t msg_size) {
    int n = 0;
    double *x = NULL, *h = NULL, *u = NULL;
    fbStatus st =
        fb_swe_dambreak(1.0, 0.0, 10.0, 0.5, 0.5, 9.81, NULL, &n, &x, &h, &u, msg, msg_size);
    free(x);
    free(h);
    free(u);
    return st;
}

static void test_out_of_memory_has_a_message(void** state) {
    (void)state;
    static const struct {
        const char* name;
        Operation op;
    } ops[] = {{"case", op_case}, {"readers", op_readers},     {"dambreak", op_dambreak},
               {"run", op_run},   {"run_wamit", op_run_wamit}, {"bridge", op_bridge}};
    for (size_t i = 0; i < sizeof ops / sizeof ops[0]; ++i) {
        long n = fail_each_allocation(ops[i].name, ops[i].op);
        print_message("%s: %ld allocations, each failed once: every error had a message\n",
                      ops[i].name, n);
        assert_true(n > 0);
    }
}
#endif

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_count_check_limits),
        cmocka_unit_test(test_cells_over_the_limit),
#if FB_FAIL_ALLOC
        cmocka_unit_test(test_out_of_memory_has_a_message),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
