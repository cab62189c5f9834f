/* The upcrossings of the freeboard s0 per deck cell that the time loop counts into summary.json
 * (run.h, fb_run_stats_upcrossings): written and read back exactly for the run and its baseline,
 * and over 20 seeds of Rayleigh amplitudes the baseline's mean count per cell against Rice's
 * expected number from the frequency domain (spectral.h). */
#define _POSIX_C_SOURCE 200809L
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
#include <freeboard/runner.h>
#include <freeboard/spectral.h>
#include "run_private.h"

/* summary.json of a runner's statistics, as text (free it). */
static char* summary_text(const fbRunner* r, const fbRunnerStats* with,
                          const fbRunnerStats* without, size_t* length) {
    char* text = NULL;
    FILE* f = open_memstream(&text, length);
    assert_non_null(f);
    assert_int_equal(fb_runner_summary_write(f, r, with, without), FB_OK);
    fclose(f);
    return text;
}

static void test_summary_round_trip(void** state) {
    (void)state;
    /* A short run of the default pontoon in a raised sea, with deck loads and without: the
     * counts come back exactly, the baseline's inside "baseline"; s0 is the freeboard. */
    fbCaseDef def = fb_case_def_default();
    def.sim.duration = 200.0;
    def.waves.sea.hs = 5.0;
    fbRunnerDef rd = fb_runner_def_default();
    rd.def = &def;
    char msg[512];
    fbRunner* r = NULL;
    assert_int_equal(fb_runner_create(&rd, &r, msg, sizeof msg, NULL, 0), FB_OK);
    fbRunnerStats *with = NULL, *without = NULL;
    assert_int_equal(fb_runner_stats_create(r, &with), FB_OK);
    assert_int_equal(fb_runner_stats_create(r, &without), FB_OK);
    assert_int_equal(fb_runner_model(r, 0, with, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    assert_int_equal(fb_runner_model(r, 1, without, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
    const fbRunStats *a = fb_runner_stats_pontoon(with), *b = fb_runner_stats_pontoon(without);
    size_t length = 0;
    char* text = summary_text(r, with, without, &length);
    assert_non_null(strstr(text, "\"upcrossings\": {\"s0\": "));
    fbRunnerSummary* s = NULL;
    assert_int_equal(fb_runner_summary_read(text, length, "summary.json", &s, msg, sizeof msg),
                     FB_OK);
    const fbRunSummary* p = s->pontoon;
    int cells = fb_deck_cells(fb_sim_deck(fb_run_sim(fb_runner_pontoon_run(r))))->count;
    assert_int_equal(p->upcross_cells, cells);
    assert_int_equal(p->baseline_upcross_cells, cells);
    assert_true(p->upcross_s0 == fb_runner_case(r)->pontoon.freeboard);
    assert_true(p->baseline_upcross_s0 == p->upcross_s0);
    long total = 0;
    for (int i = 0; i < cells; ++i) {
        assert_int_equal(p->upcross_count[i], a->upcross_count[i]);
        assert_int_equal(p->baseline_upcross_count[i], b->upcross_count[i]);
        total += b->upcross_count[i];
    }
    assert_true(total > 0); /* Hs 5 m over 200 s: the freeboard is crossed somewhere */
    fb_runner_summary_destroy(s);

    /* A count that is not a number is refused, naming the key. */
    size_t at = 0;
    while (at + 10 < length && strncmp(text + at, "\"count\": [", 10) != 0) {
        ++at;
    }
    assert_true(at + 10 < length);
    text[at + 10] = 'x';
    assert_int_equal(fb_runner_summary_read(text, length, "summary.json", &s, msg, sizeof msg),
                     FB_ERR_PARSE);
    assert_non_null(strstr(msg, "'upcrossings'"));
    free(text);
    fb_runner_stats_destroy(with);
    fb_runner_stats_destroy(without);
    fb_runner_destroy(r);
}

static void test_rice_over_seeds(void** state) {
    (void)state;
    /* The default pontoon's baseline in the 100-year sea from 60 deg with Rayleigh amplitudes,
     * drag on (linearised in the frequency domain, quadratic in the time domain): over 20 seeds
     * of 3 hours, per deck cell the mean of summary.json's upcrossing count (over every solver
     * step) lies within 3 standard errors (of the mean over the seeds) of Rice's expected number
     * on a grid of 400 frequencies, for the cells where Rice expects at least 20 (the issue's
     * criterion; the standard error is the seeds' own spread / sqrt(20)). */
    enum { SEEDS = 20, CELLS = 256 };
    fbCaseDef def = fb_case_def_default();
    def.waves.sea.direction = 60.0;
    def.waves.amplitudes = FB_AMPLITUDES_RAYLEIGH;
    char msg[512];
    fbSpectralResult* spec = NULL;
    assert_int_equal(fb_spectral_case(&def, NULL, 400, NULL, &spec, NULL, msg, sizeof msg), FB_OK);
    int cells = spec->cell_count[0];
    assert_true(cells > 0 && cells <= CELLS);
    static double sum[CELLS], sum2[CELLS];
    for (int seed = 1; seed <= SEEDS; ++seed) {
        def.waves.seed = seed;
        fbRunnerDef rd = fb_runner_def_default();
        rd.def = &def;
        fbRunner* r = NULL;
        assert_int_equal(fb_runner_create(&rd, &r, msg, sizeof msg, NULL, 0), FB_OK);
        fbRunnerStats* base = NULL;
        assert_int_equal(fb_runner_stats_create(r, &base), FB_OK);
        assert_int_equal(fb_runner_model(r, 1, base, NULL, NULL, NULL, msg, sizeof msg), FB_OK);
        /* Through summary.json (the baseline's own file, as a sweep writes baseline.json). */
        size_t length = 0;
        char* text = summary_text(r, base, NULL, &length);
        fbRunnerSummary* s = NULL;
        assert_int_equal(fb_runner_summary_read(text, length, "baseline.json", &s, msg, sizeof msg),
                         FB_OK);
        assert_int_equal(s->pontoon->upcross_cells, cells);
        assert_true(s->pontoon->upcross_s0 == spec->s0);
        for (int i = 0; i < cells; ++i) {
            double n = (double)s->pontoon->upcross_count[i];
            sum[i] += n;
            sum2[i] += n * n;
        }
        fb_runner_summary_destroy(s);
        free(text);
        fb_runner_stats_destroy(base);
        fb_runner_destroy(r);
    }
    int compared = 0;
    for (int i = 0; i < cells; ++i) {
        const fbSpectralChannel* ch = &spec->channels[spec->cell_channel[0] + i];
        double rice = fb_rice_rate(ch->m[0], ch->m[2], ch->mean, spec->s0) * def.sim.duration;
        double mean = sum[i] / SEEDS;
        double se = sqrt((sum2[i] / SEEDS - mean * mean) * SEEDS / (SEEDS - 1) / SEEDS);
        if (getenv("FB_UPCROSS_PRINT")) {
            printf("cell %3d rice %8.2f mean %8.2f se %6.2f z %+6.2f\n", i + 1, rice, mean, se,
                   se > 0.0 ? (mean - rice) / se : 0.0);
        }
        if (rice < 20.0) {
            continue;
        }
        assert_true(fabs(mean - rice) <= 3.0 * se);
        compared++;
    }
    assert_true(compared >= 3);
    fb_spectral_result_destroy(spec);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_summary_round_trip),
        cmocka_unit_test(test_rice_over_seeds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
