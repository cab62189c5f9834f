/* libFuzzer target for the contour CSV of a sweep axis (`sea_states: {file: contour.csv}`): the
 * input is written to a file in a private temporary folder and read through a fixed sweep file;
 * any input loads or fails with a message, and of a sweep that loads every value is touched. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/sweep.h>

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

/* The folder of the contour file and of the sweep file that names it (made once, in memory
 * where there is /dev/shm: the file is written for every input). */
static char dir[64];
static char csv[96], sweep_path[96];

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (csv[0] == '\0') {
        FILE* shm = fopen("/dev/shm/.fb_fuzz_probe", "w");
        snprintf(dir, sizeof dir, "%s/fb_fuzz_contour_XXXXXX", shm != NULL ? "/dev/shm" : "/tmp");
        if (shm != NULL) {
            fclose(shm);
            remove("/dev/shm/.fb_fuzz_probe");
        }
        if (mkdtemp(dir) == NULL) {
            abort();
        }
        snprintf(csv, sizeof csv, "%s/contour.csv", dir);
        snprintf(sweep_path, sizeof sweep_path, "%s/sweep.yml", dir);
    }
    FILE* f = fopen(csv, "wb");
    if (f == NULL || fwrite(data, 1, size, f) != size || fclose(f) != 0) {
        abort();
    }
    static const char text[] = "axes:\n  sea_states: {file: contour.csv}\n  waves.seed: [1, 2]\n";
    fbSweep* s = NULL;
    char msg[512] = "";
    fbStatus st = fb_sweep_load_string(text, sizeof text - 1, sweep_path, &s, msg, sizeof msg);
    if (st != FB_OK) {
        if (st != FB_ERR_NOMEM && msg[0] == '\0') {
            abort(); /* every refusal but out of memory says why */
        }
        return 0;
    }
    for (int a = 0; a < fb_sweep_axis_count(s); a++) {
        for (int i = 0; i < fb_sweep_axis_size(s, a) && i < 64; i++) {
            for (int k = 0; k < fb_sweep_axis_key_count(s, a); k++) {
                volatile double v = fb_sweep_value_number(s, a, i, k);
                volatile size_t n = strlen(fb_sweep_value_text(s, a, i, k));
                (void)v;
                (void)n;
            }
        }
    }
    static fbCaseDef def; /* large */
    (void)fb_sweep_case(s, fb_sweep_case_count(s) - 1, &def, msg, sizeof msg);
    fb_sweep_destroy(s);
    return 0;
}
