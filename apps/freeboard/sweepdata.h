/* The results of a sweep in memory: per case (status, axis values, the statistics of
 * summary.json and baseline.json), the groups of seeds and their extreme statistics; read from
 * the case directories, written to and read from results.nc, cases.csv, statistics.csv. */
#ifndef FREEBOARD_SWEEPDATA_H
#define FREEBOARD_SWEEPDATA_H

#include <stdio.h>

#include <freeboard/freeboard.h>

/* Case status. */
#define SD_FINISHED 0
#define SD_FAILED 1
#define SD_MISSING 2

#define SD_MAX_COORDS 32
#define SD_TEXT 96

/* A coordinate: one key of one axis, per case. */
typedef struct SdCoord {
    char name[SD_TEXT];    /* variable name: the key with dots as underscores, "waves_seed" */
    char key[SD_TEXT];     /* case key, "waves.seed" */
    char axis[SD_TEXT];    /* the axis it belongs to, "waves.seed" or "sea_states" */
    int numeric;           /* 1: number, else text */
    int is_seed;           /* 1: the seed axis */
    double* number;        /* per case (numeric) */
    char (*text)[SD_TEXT]; /* per case */
} SdCoord;

/* Per-case variables: 22 channels x (min, max, mean, std) x (with, baseline), then events. */
#define SD_STATS 4
#define SD_CHANNEL_VARS (FB_RUN_CHANNELS * SD_STATS * 2)
enum {
    SD_EV_DURATION = SD_CHANNEL_VARS,
    SD_EV_EXCEEDANCE_COUNT,
    SD_EV_EXCEEDANCE_DURATION,
    SD_EV_H_MAX_T,
    SD_EV_FZ_MIN_T,
    SD_EV_SUBMERGED_COUNT,
    SD_EV_SUBMERGED_DURATION,
    SD_EV_CLEARANCE_MIN_T,
    SD_EV_UNCONVERGED,
    SD_EV_CUT_CELL,
    SD_EV_BASE_EXCEEDANCE_COUNT,
    SD_EV_BASE_EXCEEDANCE_DURATION,
    SD_EV_BASE_SUBMERGED_COUNT,
    SD_VARS
};

/* A variable's name, long name and CF units. */
typedef struct SdVarInfo {
    char name[64];
    char long_name[160];
    char units[32];
} SdVarInfo;
void sd_var_info(int var, SdVarInfo* info);
int sd_channel_var(int channel, int stat, int baseline); /* stat 0 min, 1 max, 2 mean, 3 std */

/* Extreme quantities fitted per group: the maximum of one channel in each case. */
#define SD_QUANTITIES 6
typedef struct SdQuantity {
    const char* name;      /* "H_max" */
    const char* long_name; /* "largest freeboard exceedance" */
    const char* units;     /* "m" */
    int channel;           /* fb_run_channel_name index */
    int mode;              /* 1: max, -1: -min, 0: max |x| */
} SdQuantity;

/* A bridge sweep's per-pontoon variables (pvar, cases x pontoons; then the same for the
 * baseline from SD_PV_BASE on) and per-station variables (svar, cases x stations). */
enum {
    SD_PV_EXCEEDANCE_COUNT,
    SD_PV_EXCEEDANCE_DURATION,
    SD_PV_H_MAX,
    SD_PV_H_MAX_T,
    SD_PV_FZ_MIN,
    SD_PV_FZ_MIN_T,
    SD_PV_ETA,                             /* eta1..eta6 x (min, max, mean, std): 24 */
    SD_PV_BASE = SD_PV_ETA + 6 * SD_STATS, /* the baseline's, in the same order */
    SD_PV_S = 2 * SD_PV_BASE,              /* the pontoon's arc length */
    SD_PVARS
};
enum { SD_SV_ABSMAX, SD_SV_BASE = 4, SD_SV_S = 8, SD_SVARS }; /* |N|, |T|, |My|, |Mz| max */
void sd_pvar_info(int var, SdVarInfo* info);
void sd_svar_info(int var, SdVarInfo* info);
typedef struct SweepData SweepData;
/* Quantity q of a sweep (a single pontoon's or a bridge's set) and its maximum in case c. */
const SdQuantity* sd_quantity(const SweepData* d, int q);
double sd_case_maximum(const SweepData* d, long c, int q, int baseline);

/* 1 when most, not all, finished cases of group g have a zero maximum of quantity q (variant 0
 * with deck loads, 1 without): a Gumbel fit of them rests on the few that are not (the printed
 * table's '*', statistics.csv's mostly_zero, the report's mark). */
int sd_mostly_zero(const SweepData* d, long g, int q, int variant);

/* Statistics of one group, quantity and variant (with / without deck loads). */
#define SD_GSTATS 15
typedef struct SdGroupStats {
    double v[SD_GSTATS]; /* in the order of sd_gstat_name */
} SdGroupStats;
const char* sd_gstat_name(int k);
const char* sd_gstat_long_name(int k);
int sd_gstat_is_count(int k); /* n: a count, not in the quantity's units */
int sd_gstat_is_rate(int k);  /* events per hour */

struct SweepData {
    long cases, groups;
    char (*name)[32];
    int* status;
    char (*error)[512];
    long* group;
    int coord_count;
    SdCoord coord[SD_MAX_COORDS];
    double* var[SD_VARS];
    /* Group statistics [group][quantity][variant], computed by sd_compute_stats. */
    SdGroupStats* gstats;
    char (*group_label)[256];
    long* group_first; /* first case of each group, for its coordinates */
    /* A bridge sweep (bridge = 1): the per-case scalars of var[] that apply (duration, events
     * summed over the pontoons, their times, the solver's counters), the per-pontoon and
     * per-station variables (NaN where a case has fewer), and the bridge-wide maxima of the
     * quantities, [variant * SD_QUANTITIES + q][case]. */
    int bridge;
    int pontoons, stations; /* the largest counts of the cases: the dimensions' sizes */
    double* pvar[SD_PVARS]; /* [v][case * pontoons + p] */
    double* svar[SD_SVARS]; /* [v][case * stations + i] */
    double* bmax[2 * SD_QUANTITIES];
};

/* 1 when variable v of var[] is written for this sweep (a bridge has no single-pontoon
 * channels). */
int sd_var_applies(const SweepData* d, int v);

/* A bridge sweep: sets bridge, pontoons, stations and allocates pvar, svar, bmax (NaN). Returns
 * 0 on success. */
int sd_alloc_bridge(SweepData* d, int pontoons, int stations);

/* Decides from the sweep's cases whether it is a bridge sweep (case 0 decides) and, for one,
 * the dimensions (the most pontoons and stations of any case), and allocates. Returns 0. */
int sd_setup_kind(SweepData* d, const fbSweep* sweep);

/* The bridge-wide maxima of case c from its per-pontoon and per-station values. */
void sd_bridge_derive(SweepData* d, long c);

/* Allocates for `cases` cases and `groups` groups (every value NaN, status missing). Returns 0
 * on success. */
int sd_alloc(SweepData* d, long cases, long groups);
void sd_free(SweepData* d);

/* Fills the coordinates, names and groups from a sweep. Returns 0 on success. */
int sd_from_sweep(SweepData* d, const fbSweep* sweep);

/* Reads case c's results from DIR/cases/<name>/ (summary.json, baseline.json or error.txt). */
void sd_read_case(SweepData* d, long c, const char* dir);

/* The group labels ("waves_direction=30 sea_states=2.1/5.2") and the statistics. */
void sd_compute_stats(SweepData* d);
SdGroupStats* sd_gstats(const SweepData* d, long g, int q, int variant);

/* Writes cases.csv (case, axis values, status, main statistics) and statistics.csv, each
 * atomically. Return 0 on success (message printed). */
int sd_write_cases_csv(const SweepData* d, const char* path);
int sd_write_statistics_csv(const SweepData* d, const char* path);

/* Prints the statistics table (the 90 % fractiles with and without deck loads). */
void sd_print_table(const SweepData* d, FILE* stream);

/* results.nc (results_nc.c): writes atomically / reads. `history` is the history attribute.
 * Return 0 on success, else an error message in msg. */
int sd_write_nc(const SweepData* d, const char* path, const char* history, char* msg,
                size_t msg_size);
int sd_read_nc(SweepData* d, const char* path, char* msg, size_t msg_size);

/* mkdir -p. Returns 0 on success. */
int sd_make_dirs(const char* path);

#endif
