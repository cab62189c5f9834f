/* libFuzzer target for the spectrum tables (`waves.spectrum_file`, CSV w,S): any input reads or
 * fails with a message; a table that reads keeps the reader's promise (at least two points, w
 * positive and strictly increasing, S finite and not negative). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include <freeboard/waves_io.h>
#include <freeboard/waves.h>

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fbSpectrumTable* t = NULL;
    char msg[512] = "";
    if (fb_spectrum_table_parse((const char*)data, size, "fuzz.csv", &t, msg, sizeof msg) !=
        FB_OK) {
        if (msg[0] == '\0') {
            abort();
        }
        return 0;
    }
    if (t->count < 2) {
        abort();
    }
    for (int i = 0; i < t->count; i++) {
        if (!(t->w[i] > 0.0) || !isfinite(t->w[i]) || (i > 0 && !(t->w[i] > t->w[i - 1])) ||
            !(t->S[i] >= 0.0) || !isfinite(t->S[i])) {
            abort();
        }
    }
    fb_spectrum_table_destroy(t);
    return 0;
}
