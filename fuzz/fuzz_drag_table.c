/* libFuzzer target for the heading tables of `freeboard drag --table`: any input reads or fails
 * with a message; every row of a table that reads is touched and checked against the reader's
 * promises (finite headings, areas >= 0 or NAN, a force path). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/coefficients.h>

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fbDragTable* table = NULL;
    char msg[512] = "";
    if (fb_drag_table_parse((const char*)data, size, "fuzz.csv", "dir", &table, msg, sizeof msg) !=
        FB_OK) {
        if (msg[0] == '\0' || table != NULL) {
            abort();
        }
        return 0;
    }
    if (table->count < 1) {
        abort();
    }
    volatile size_t sum = 0;
    for (int i = 0; i < table->count; i++) {
        const fbDragRow* r = &table->rows[i];
        if (!isfinite(r->heading) || !(isnan(r->area) || r->area >= 0.0) || r->force[0] == '\0') {
            abort();
        }
        sum += strlen(r->force);
    }
    (void)sum;
    fb_drag_table_destroy(table);
    return 0;
}
