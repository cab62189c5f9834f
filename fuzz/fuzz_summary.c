/* libFuzzer target for the summary.json readers a sweep collects (one pontoon's and a
 * bridge's): the first byte picks the reader, the rest is the text; any input reads or fails
 * with a message. */
#include <stdint.h>
#include <stdlib.h>

#include <freeboard/bridge_run.h>
#include <freeboard/run.h>
#include "bridge_run_private.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) {
        return 0;
    }
    static fbRunSummary one;          /* large: not on the stack */
    static fbBridgeRunSummary bridge; /* large */
    char msg[512] = "";
    const char* text = (const char*)data + 1;
    fbStatus st;
    if (data[0] % 2 == 0) {
        st = fb_run_read_summary(text, size - 1, "summary.json", &one, msg, sizeof msg);
    } else {
        (void)fb_bridge_run_is_summary(text, size - 1);
        st = fb_bridge_run_read_summary(text, size - 1, "summary.json", &bridge, msg, sizeof msg);
        if (st == FB_OK &&
            (bridge.pontoon_count < 0 || bridge.pontoon_count > FB_BRIDGE_MAX_PONTOONS ||
             bridge.station_count < 0 || bridge.station_count > FB_BRIDGE_MAX_STATIONS)) {
            abort();
        }
    }
    if (st != FB_OK && msg[0] == '\0') {
        abort();
    }
    return 0;
}
