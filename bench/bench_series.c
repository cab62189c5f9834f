/* The NetCDF writer's memory over a long record (issue 15, item 4): a bridge-shaped layout (20
 * quantities over 38 pontoons, chunks of 256 samples, deflate 1 and the background writer, as
 * `freeboard simulate` writes a bridge) written for BLOCKS blocks, the resident set printed
 * after each quarter. The writer closes and opens its file every 64 blocks (src/io/series.c), so
 * the resident set should stay flat; before that it grew by about 330 bytes a chunk.
 * Usage: bench_series [BLOCKS] [FILE]   (default 1688 blocks, about 12 h of the default bridge
 * at 0.1 s; FILE default bench_series.nc, removed at the end) */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include <freeboard/series.h>

enum { QUANTITIES = 20, PONTOONS = 38, CHUNK = 256 };

/* The process's resident set [kB] from /proc/self/status (0 where there is none). */
static long resident_kb(void) {
    FILE* f = fopen("/proc/self/status", "r");
    char line[256];
    long kb = 0;
    while (f && fgets(line, sizeof line, f)) {
        if (strncmp(line, "VmRSS:", 6) == 0) {
            kb = atol(line + 6);
        }
    }
    if (f) {
        fclose(f);
    }
    return kb;
}

int main(int argc, char** argv) {
    long blocks = argc > 1 ? atol(argv[1]) : 1688;
    const char* path = argc > 2 ? argv[2] : "bench_series.nc";
    if (blocks < 4) {
        fprintf(stderr, "bench_series: BLOCKS must be at least 4\n");
        return 2;
    }
    fbSeriesLayout* l = NULL;
    char msg[512] = "";
    if (fb_series_layout_create(&l) != FB_OK) {
        return 1;
    }
    for (int q = 0; q < QUANTITIES; ++q) {
        for (int p = 0; p < PONTOONS; ++p) {
            char name[32], quantity[16];
            snprintf(name, sizeof name, "p%02d_q%02d", p + 1, q);
            snprintf(quantity, sizeof quantity, "q%02d", q);
            fbSeriesChannel c = {name, quantity, "m", "a quantity", FB_SERIES_PONTOON, p};
            if (fb_series_layout_add(l, &c) != FB_OK) {
                fprintf(stderr, "bench_series: layout\n");
                return 1;
            }
        }
    }
    fbSeriesWriterDef def = fb_series_writer_def_default();
    def.layout = l;
    def.chunk = CHUNK;
    def.background = 1;
    def.title = "bench_series";
    fbSeriesWriter* w = NULL;
    if (fb_series_writer_create(&def, FB_SERIES_NETCDF, path, &w, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_series: %s\n", msg);
        return 1;
    }
    double row[QUANTITIES * PONTOONS];
    long rows = blocks * CHUNK, first_kb = 0;
    double t0 = now();
    printf("bench_series: %d quantities x %d pontoons, chunks of %d samples, %ld blocks\n",
           QUANTITIES, PONTOONS, CHUNK, blocks);
    for (long r = 0; r < rows; ++r) {
        for (int k = 0; k < QUANTITIES * PONTOONS; ++k) {
            row[k] = 1e-3 * (double)((r * 7 + k * 13) % 1000);
        }
        if (fb_series_write(w, 0.1 * (double)r, row, msg, sizeof msg) != FB_OK) {
            fprintf(stderr, "bench_series: %s\n", msg);
            return 1;
        }
        if ((r + 1) % (rows / 4) == 0) {
            long kb = resident_kb();
            first_kb = first_kb ? first_kb : kb;
            printf("  %5.1f %% of the record: resident %.1f MB, %.2f s\n",
                   100.0 * (double)(r + 1) / (double)rows, kb / 1024.0, now() - t0);
        }
    }
    if (fb_series_writer_close(w, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "bench_series: %s\n", msg);
        return 1;
    }
    long last_kb = resident_kb();
    printf("  closed after %.2f s; resident at the end / at a quarter: %.3f (flat: 1)\n",
           now() - t0, first_kb > 0 ? (double)last_kb / (double)first_kb : 0.0);
    remove(path);
    fb_series_layout_destroy(l);
    return 0;
}
