/* freeboard sweep: the cases of a sweep file, in one process or spread over MPI ranks with
 * dynamic load balancing (rank 0 computes cases too, serving the others between its steps),
 * each case's result written atomically into DIR/cases/<name>/, then collected from disk into
 * cases.csv, results.nc, statistics.csv, the plots and report.html.
 *
 * freeboard stats DIR: the group statistics recomputed from DIR/results.nc. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#ifdef FB_HAVE_MPI
#include <mpi.h>
#endif

#include "cli.h"
#include "plot.h"
#include "sweepdata.h"
#include "sweepdir.h"

static const CliOption sweep_options[] = {
    {"out", "DIR", "output directory (required)"},
    {"keep-timeseries", NULL, "also keep each case's timeseries.csv"},
};

/* Set by SIGINT / SIGTERM: the running case stops and writes nothing. */
static volatile sig_atomic_t interrupted = 0;

static void on_signal(int sig) {
    (void)sig;
    interrupted = 1;
}

#define TAG_REQUEST 1 /* worker -> 0: {case finished or -1, its result, what is wanted} */
#define TAG_WORK 2    /* 0 -> worker: case to run, -1: stop, -2: none queued, ask when idle */
/* What a worker wants with its request. A worker asks for its next case as it starts one (a
 * prefetch), so that it does not wait while rank 0 prepares a case of its own and cannot
 * answer; in the last round (fewer cases left than ranks) rank 0 refuses prefetches, so that no
 * case waits queued behind another while a rank is idle. */
#define WANT_NOW 0     /* idle: a case now, or stop */
#define WANT_QUEUED 1  /* a case to run after the current one, or -2 */
#define WANT_NOTHING 2 /* only the report of a finished case */

/* The sweep's run: what every rank knows, and rank 0's bookkeeping. */
typedef struct Sweep {
    const fbSweep* sweep;
    const char* dir;
    int keep_timeseries;
    int rank, size;
    /* rank 0: cases to run, the next one, counts for the progress display */
    long* todo;
    long todo_count, next;
    long total, done, failed, running, done_here;
    int stopped_workers;
    double start, last_print;
    int tty;
    int bridge; /* 1: case 0 is a bridge case (every case must be one), 0: single pontoons */
    SweepdirFiles* files; /* the digests of the files the cases read, each read once */
} Sweep;

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The progress line on rank 0's stderr: cases done, running, failed, time left. */
static void progress(Sweep* s, int force) {
    double t = now();
    if (!force && t - s->last_print < (s->tty ? 0.2 : 5.0)) {
        return;
    }
    s->last_print = t;
    double elapsed = t - s->start, left = NAN;
    long remaining = s->total - s->done;
    if (s->done_here > 0) {
        left = elapsed / s->done_here * remaining;
    }
    char eta[32] = "?";
    if (isfinite(left)) {
        snprintf(eta, sizeof eta, "%ld:%02ld", (long)left / 60, (long)left % 60);
    }
    fprintf(stderr, "%sfreeboard sweep: %ld/%ld done, %ld running, %ld failed, %s left%s",
            s->tty ? "\r" : "", s->done, s->total, s->running, s->failed, eta,
            s->tty ? "   " : "\n");
    fflush(stderr);
}

/* ---- One case -------------------------------------------------------------------------- */

/* Half-width of the time window kept around a case's largest event [s] (the figure's). */
#define WINDOW_HALF 30.0
/* Most samples kept for it. */
#define WINDOW_MAX 4096

/* The rows around the largest event of a run, gathered while it runs (so that the figure never
 * needs the case run again): a ring of the last WINDOW_HALF seconds and, from the largest event
 * so far, the rows up to WINDOW_HALF after it. A row is t and the run's channels. The score of
 * a row: 1e6 + the largest H_max of its pontoons when a deck is wet, else (dry decks) the
 * negative lowest clearance_min when the layout has that channel (a pontoon), or the largest
 * |eta3| (a bridge). */
typedef struct RowWindow {
    int width, capacity; /* values per row (1 + channels), rows of each buffer */
    double *ring, *kept;
    int ring_head, ring_count, kept_count;
    double best, best_t;
    int *wet_cols, wet_count; /* the H_max channels */
    int *dry_cols, dry_count; /* clearance_min (scored by -value) or eta3 (by |value|) */
    int dry_clearance;
} RowWindow;

/* The rows a window holds: 2 WINDOW_HALF at the output interval, at most WINDOW_MAX (a ring no
 * longer than that stays in the cache: a row is written to it every output step). */
static int window_capacity(double interval) {
    double rows = interval > 0.0 ? ceil(2.0 * WINDOW_HALF / interval) + 2.0 : WINDOW_MAX;
    return rows < WINDOW_MAX ? (int)rows : WINDOW_MAX;
}

/* The channels of a quantity in a layout (into cols). */
static int quantity_columns(const fbSeriesLayout* layout, const char* quantity, int* cols) {
    int n = 0;
    for (int c = 0; c < fb_series_layout_count(layout); ++c) {
        if (strcmp(fb_series_layout_channel(layout, c)->quantity, quantity) == 0) {
            cols[n++] = c;
        }
    }
    return n;
}

/* Allocates a window for a layout's rows. Returns 0, or -1 out of memory. */
static int row_window_init(RowWindow* w, const fbSeriesLayout* layout, double interval) {
    int channels = fb_series_layout_count(layout);
    memset(w, 0, sizeof *w);
    w->width = 1 + channels;
    w->capacity = window_capacity(interval);
    w->ring = malloc((size_t)w->capacity * w->width * sizeof(double));
    w->kept = malloc((size_t)w->capacity * w->width * sizeof(double));
    w->wet_cols = malloc((size_t)channels * sizeof *w->wet_cols);
    w->dry_cols = malloc((size_t)channels * sizeof *w->dry_cols);
    if (!w->ring || !w->kept || !w->wet_cols || !w->dry_cols) {
        return -1;
    }
    w->wet_count = quantity_columns(layout, "H_max", w->wet_cols);
    w->dry_count = quantity_columns(layout, "clearance_min", w->dry_cols);
    w->dry_clearance = w->dry_count > 0;
    if (!w->dry_clearance) {
        w->dry_count = quantity_columns(layout, "eta3", w->dry_cols);
    }
    return 0;
}

static void row_window_free(RowWindow* w) {
    free(w->ring);
    free(w->kept);
    free(w->wet_cols);
    free(w->dry_cols);
}

static void row_window_add(RowWindow* w, double t, const double* v) {
    double score = -INFINITY, h = 0.0;
    for (int i = 0; i < w->wet_count; ++i) {
        h = v[w->wet_cols[i]] > h ? v[w->wet_cols[i]] : h;
    }
    for (int i = 0; i < w->dry_count; ++i) {
        double x = w->dry_clearance ? -v[w->dry_cols[i]] : fabs(v[w->dry_cols[i]]);
        score = x > score ? x : score;
    }
    score = h > 0.0 ? 1e6 + h : score;
    double* slot = w->ring + (size_t)w->ring_head * w->width;
    slot[0] = t;
    memcpy(slot + 1, v, (size_t)(w->width - 1) * sizeof *v);
    w->ring_head = (w->ring_head + 1) % w->capacity;
    w->ring_count = w->ring_count < w->capacity ? w->ring_count + 1 : w->capacity;
    if (w->kept_count == 0 || score > w->best) {
        /* A new largest event: its window starts from the ring's last WINDOW_HALF seconds. */
        w->best = score;
        w->best_t = t;
        w->kept_count = 0;
        for (int k = w->ring_count - 1; k >= 0; --k) {
            const double* r =
                w->ring +
                (size_t)((w->ring_head - 1 - k + 2 * w->capacity) % w->capacity) * w->width;
            if (r[0] >= t - WINDOW_HALF && w->kept_count < w->capacity) {
                memcpy(w->kept + (size_t)w->kept_count++ * w->width, r,
                       (size_t)w->width * sizeof *r);
            }
        }
    } else if (t <= w->best_t + WINDOW_HALF && w->kept_count < w->capacity) {
        memcpy(w->kept + (size_t)w->kept_count++ * w->width, slot, (size_t)w->width * sizeof *slot);
    }
}

/* timeseries.csv and window.csv of a case: the layout's names, rows of 15 significant digits. */
static void write_header(FILE* f, const fbSeriesLayout* layout) {
    fprintf(f, "t");
    for (int c = 0; c < fb_series_layout_count(layout); ++c) {
        fprintf(f, ",%s", fb_series_layout_channel(layout, c)->name);
    }
    fputc('\n', f);
}

static void write_row(FILE* f, double t, const double* v, int count) {
    fprintf(f, "%.15g", t);
    for (int c = 0; c < count; ++c) {
        fprintf(f, ",%.15g", v[c]);
    }
    fputc('\n', f);
}

#ifdef FB_HAVE_MPI
static void serve(Sweep* s);
#endif

/* What a case's time loop calls with each step: the interruption check, the time series (with
 * --keep-timeseries), the event window, rank 0's answers to the workers. */
typedef struct CaseLoop {
    Sweep* s;
    FILE* csv;
    RowWindow* window; /* NULL for the baseline */
    int width;         /* values of a row */
} CaseLoop;

static int case_row(void* user, const fbRunnerRow* row) {
    CaseLoop* cl = user;
    if (interrupted) {
        return 1;
    }
    if (row->values && cl->csv) {
        write_row(cl->csv, row->t, row->values, cl->width);
    }
    if (row->values && cl->window) {
        row_window_add(cl->window, row->t, row->values);
    }
#ifdef FB_HAVE_MPI
    /* Rank 0 answers the workers every 64 steps. */
    if (cl->s->rank == 0 && cl->s->size > 1 && row->step % 64 == 0) {
        serve(cl->s);
    }
#endif
    return 0;
}

/* Writes DIR/cases/<name>/error.txt atomically. */
static void write_error(const char* cdir, const char* text) {
    char path[2048], msg[512];
    fbAtomicFile f;
    snprintf(path, sizeof path, "%s/error.txt", cdir);
    if (fb_atomic_open(&f, path, msg, sizeof msg) == FB_OK) {
        fprintf(f.stream, "%s\n", text);
        fb_atomic_commit(&f, msg, sizeof msg);
    }
}

/* Writes DIR/cases/<name>/digest.txt atomically: the digest of the case's inputs. Returns 0,
 * or -1 with msg set. */
static int write_digest(Sweep* s, const fbCaseDef* def, const char* cdir, char* msg,
                        size_t msg_size) {
    static char digest[SWEEPDIR_DIGEST_MAX];
    char path[2048];
    fbAtomicFile f;
    if (sweepdir_digest(def, fb_sweep_case_path(s->sweep), s->files, digest, msg, msg_size) != 0) {
        return -1;
    }
    snprintf(path, sizeof path, "%s/%s", cdir, SWEEPDIR_DIGEST);
    if (fb_atomic_open(&f, path, msg, msg_size) != FB_OK) {
        return -1;
    }
    fputs(digest, f.stream);
    return fb_atomic_commit(&f, msg, msg_size) == FB_OK ? 0 : -1;
}

/* The files of a case's directory, each under a temporary name until complete; baseline.json
 * (the baseline's own summary) for single pontoons only (a bridge's summary.json holds its
 * baseline, as sweepdata.c reads it). */
enum { F_CASE, F_SERIES, F_WINDOW, F_BASE, F_SUMMARY, F_COUNT };
static const char* const case_files[F_COUNT] = {"case.resolved.yml", "timeseries.csv", "window.csv",
                                                "baseline.json", "summary.json"};

/* Runs a case (a pontoon or a bridge, by the one runner) into cdir: case.resolved.yml,
 * timeseries.csv (kept on request), window.csv (the rows around its largest event),
 * baseline.json, then summary.json last, each atomically; so that summary.json's presence
 * means the case is complete. Returns 0 finished, 1 failed (msg set), 130 interrupted. */
static int run_runner(Sweep* s, const fbCaseDef* def, const char* cdir, double times[3], char* msg,
                      size_t msg_size) {
    char path[2048];
    fbRunnerDef rd = fb_runner_def_default();
    rd.def = def;
    rd.case_path = fb_sweep_case_path(s->sweep);
    fbRunner* r = NULL;
    if (fb_runner_create(&rd, &r, msg, msg_size, NULL, 0) != FB_OK) {
        return 1;
    }
    fbAtomicFile files[F_COUNT];
    memset(files, 0, sizeof files);
    fbRunnerStats *with = NULL, *without = NULL;
    fbSeriesLayout* layout = NULL;
    RowWindow window;
    memset(&window, 0, sizeof window);
    int rc = fb_runner_stats_create(r, &with) != FB_OK ||
             fb_runner_stats_create(r, &without) != FB_OK || fb_runner_layout(r, &layout) != FB_OK;
    if (rc) {
        snprintf(msg, msg_size, "out of memory");
    }
    for (int i = 0; i < F_COUNT && rc == 0; ++i) {
        if ((i == F_SERIES && !s->keep_timeseries) || (i == F_BASE && s->bridge)) {
            continue;
        }
        snprintf(path, sizeof path, "%s/%s", cdir, case_files[i]);
        rc = fb_atomic_open(&files[i], path, msg, msg_size) != FB_OK;
    }
    if (rc == 0) {
        fb_case_write(files[F_CASE].stream, fb_runner_case(r), 0);
        if (files[F_SERIES].stream) {
            write_header(files[F_SERIES].stream, layout);
        }
    }
    int ok_window =
        rc == 0 && row_window_init(&window, layout, fb_runner_case(r)->sim.output_interval) == 0;

    /* The run with deck loads, then the baseline. */
    CaseLoop cl = {s, files[F_SERIES].stream, ok_window ? &window : NULL, fb_runner_width(r)};
    int stopped = 0;
    times[0] = now();
    if (rc == 0) {
        fbStatus st = fb_runner_model(r, 0, with, case_row, &cl, &stopped, msg, msg_size);
        rc = st != FB_OK ? 1 : stopped ? 130 : 0;
    }
    if (rc == 0 && files[F_WINDOW].stream) {
        /* The window around the largest event, for the sweep's figure. */
        write_header(files[F_WINDOW].stream, layout);
        for (int k = 0; cl.window && k < window.kept_count; ++k) {
            const double* row = window.kept + (size_t)k * window.width;
            write_row(files[F_WINDOW].stream, row[0], row + 1, cl.width);
        }
    }
    if (rc == 0) {
        cl.csv = NULL;
        cl.window = NULL;
        fbStatus st = fb_runner_model(r, 1, without, case_row, &cl, &stopped, msg, msg_size);
        if (st != FB_OK) {
            size_t n = strlen(msg);
            snprintf(msg + n, msg_size - n, " (baseline)");
        }
        rc = st != FB_OK ? 1 : stopped ? 130 : 0;
    }

    /* The summaries, then every file into place, summary.json last. */
    times[1] = now();
    if (rc == 0) {
        if (files[F_BASE].stream) {
            fb_runner_summary_write(files[F_BASE].stream, r, without, NULL);
        }
        fb_runner_summary_write(files[F_SUMMARY].stream, r, with, without);
        for (int i = 0; i < F_COUNT && rc == 0; ++i) {
            if (files[i].stream && fb_atomic_commit(&files[i], msg, msg_size) != FB_OK) {
                rc = 1;
            }
        }
    }
    for (int i = 0; i < F_COUNT; ++i) {
        if (files[i].stream) {
            fb_atomic_abort(&files[i]);
        }
    }
    row_window_free(&window);
    fb_series_layout_destroy(layout);
    fb_runner_stats_destroy(with);
    fb_runner_stats_destroy(without);
    fb_runner_destroy(r);
    times[2] = now();
    return rc;
}

/* Runs case `index` and writes its directory: case.resolved.yml, timeseries.csv (kept on
 * request), baseline.json, then summary.json, each atomically; summary.json last, so that its
 * presence means the case is complete. A failure writes error.txt. Returns 0 finished, 1
 * failed, 130 interrupted. */
static int run_case(Sweep* s, long index) {
    char name[64], cdir[1536], path[2048], msg[1024];
    fbCaseDef def;
    fb_sweep_case_name(s->sweep, index, name, sizeof name);
    snprintf(cdir, sizeof cdir, "%s/cases/%s", s->dir, name);
    if (sd_make_dirs(cdir) != 0) {
        fprintf(stderr, "freeboard sweep: error: cannot create '%s': %s\n", cdir, strerror(errno));
        return 1;
    }
    /* What an earlier run left: its results no longer stand (summary.json first, so that it
     * is never seen beside a newer digest). */
    static const char* const stale[] = {"summary.json", "error.txt", "baseline.json",
                                        SWEEPDIR_DIGEST};
    for (size_t i = 0; i < sizeof stale / sizeof stale[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", cdir, stale[i]);
        remove(path);
    }

    /* The case, the digest of its inputs (before anything else of the run is written), then
     * its run by the one runner, a pontoon or a bridge. */
    double t_start = now();
    fbStatus st = fb_sweep_case(s->sweep, index, &def, msg, sizeof msg);
    if (st == FB_OK && (def.bridge.bridge.pontoon_count > 0) != s->bridge) {
        snprintf(msg, sizeof msg,
                 "bridge.pontoons: the cases of a sweep are all bridges or all single pontoons, "
                 "as its first case (%s)",
                 s->bridge ? "a bridge" : "one pontoon");
        st = FB_ERR_INVALID;
    }
    if (st == FB_OK && write_digest(s, &def, cdir, msg, sizeof msg) != 0) {
        st = FB_ERR_IO;
    }
    double times[3] = {t_start, t_start, t_start};
    int rc = st == FB_OK ? run_runner(s, &def, cdir, times, msg, sizeof msg) : 1;
    if (rc == 1) {
        write_error(cdir, msg);
    }

    /* Wall times to log.txt (never into the tables, so that two runs give identical files). */
    snprintf(path, sizeof path, "%s/log.txt", cdir);
    FILE* log = rc == 0 ? fopen(path, "w") : NULL;
    if (log) {
        fprintf(log, "rank %d: prepare %.6f s, run %.6f s, write %.6f s\n", s->rank,
                times[0] - t_start, times[1] - times[0], times[2] - times[1]);
        fclose(log);
    }
    return rc;
}

/* ---- Distribution of the cases --------------------------------------------------------- */

/* Rank 0: the next case to run, or -1. */
static long next_case(Sweep* s) {
    return s->next < s->todo_count ? s->todo[s->next++] : -1;
}

/* Rank 0: what a finished case changes in the counts (shown at the next progress line, so
 * that rank 0's own next case is counted as running). */
static void record(Sweep* s, int result) {
    s->done++;
    s->done_here++;
    s->running--;
    s->failed += result == 1;
}

#ifdef FB_HAVE_MPI
/* Rank 0: books a request's report and answers what it wants (see WANT_NOW). */
static void answer(Sweep* s, const int req[3], int source) {
    if (req[0] >= 0) {
        record(s, req[1]);
    }
    if (req[2] == WANT_NOTHING) {
        progress(s, 0);
        return;
    }
    int work;
    if (req[2] == WANT_QUEUED && (interrupted || s->todo_count - s->next < s->size)) {
        work = -2;
    } else {
        work = interrupted ? -1 : (int)next_case(s);
    }
    if (work >= 0) {
        s->running++;
    } else if (work == -1) {
        s->stopped_workers++;
    }
    MPI_Send(&work, 1, MPI_INT, source, TAG_WORK, MPI_COMM_WORLD);
    progress(s, 0);
}

/* Rank 0: answers every pending request (non-blocking). */
static void serve(Sweep* s) {
    int flag = 1;
    while (flag) {
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_REQUEST, MPI_COMM_WORLD, &flag, &status);
        if (!flag) {
            break;
        }
        int req[3];
        MPI_Recv(req, 3, MPI_INT, status.MPI_SOURCE, TAG_REQUEST, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        answer(s, req, status.MPI_SOURCE);
    }
}
#endif

/* Runs the cases: rank 0 takes cases for itself and serves the others between its steps; a
 * worker asks rank 0 for a case, runs it, reports and asks again. Returns 130 when interrupted. */
static int distribute(Sweep* s) {
    int rc = 0;
#ifdef FB_HAVE_MPI
    if (s->rank > 0) {
        int req[3] = {-1, 0, WANT_NOW}, work;
        MPI_Send(req, 3, MPI_INT, 0, TAG_REQUEST, MPI_COMM_WORLD);
        MPI_Recv(&work, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        while (work >= 0) {
            /* Ask for the next case now; the answer waits while this one runs. */
            int pre[3] = {-1, 0, WANT_QUEUED}, next = -2;
            MPI_Request pending;
            MPI_Send(pre, 3, MPI_INT, 0, TAG_REQUEST, MPI_COMM_WORLD);
            MPI_Irecv(&next, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, &pending);
            int r = run_case(s, work);
            rc = r == 130 ? 130 : rc;
            MPI_Wait(&pending, MPI_STATUS_IGNORE);
            int report[3] = {work, r, next == -2 ? WANT_NOW : WANT_NOTHING};
            MPI_Send(report, 3, MPI_INT, 0, TAG_REQUEST, MPI_COMM_WORLD);
            if (next == -2) {
                MPI_Recv(&work, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            } else {
                work = next;
            }
        }
        return interrupted ? 130 : rc;
    }
    /* Every worker's first request answered before rank 0 starts a case of its own: it would
     * otherwise wait for rank 0's first preparation, the slowest of the run. */
    if (s->size > 1) {
        char* answered = calloc((size_t)s->size, 1);
        int left = s->size - 1;
        while (answered && left > 0) {
            MPI_Status status;
            int req[3];
            MPI_Recv(req, 3, MPI_INT, MPI_ANY_SOURCE, TAG_REQUEST, MPI_COMM_WORLD, &status);
            answer(s, req, status.MPI_SOURCE);
            if (!answered[status.MPI_SOURCE]) {
                answered[status.MPI_SOURCE] = 1;
                --left;
            }
        }
        free(answered);
    }
#endif
    for (;;) {
#ifdef FB_HAVE_MPI
        if (s->size > 1) {
            serve(s);
        }
#endif
        long c = interrupted ? -1 : next_case(s);
        if (c < 0) {
            break;
        }
        s->running++;
        progress(s, 0);
        int r = run_case(s, c);
        if (r == 130) {
            rc = 130;
            s->running--;
            break;
        }
        record(s, r);
    }
    /* Stopped between two cases (or while a case failed): an interruption all the same. */
    rc = interrupted ? 130 : rc;
#ifdef FB_HAVE_MPI
    /* No more cases: every worker's last request answered with a stop, every case reported. */
    while (s->stopped_workers < s->size - 1 || s->running > 0) {
        MPI_Status status;
        int req[3];
        MPI_Recv(req, 3, MPI_INT, MPI_ANY_SOURCE, TAG_REQUEST, MPI_COMM_WORLD, &status);
        answer(s, req, status.MPI_SOURCE);
    }
#endif
    return rc;
}

#ifdef FB_HAVE_MPI
/* Waits for `req`; a rank other than 0, which has nothing else to do, tests it every
 * millisecond and sleeps in between instead of polling in MPI_Wait (Open MPI's blocking calls
 * poll), so that its core is free for rank 0's work on the same machine. */
static void wait_idle(MPI_Request* req, int rank) {
    if (rank == 0) {
        MPI_Wait(req, MPI_STATUS_IGNORE);
        return;
    }
    const struct timespec pause = {0, 1000000};
    for (;;) {
        int done = 0;
        MPI_Test(req, &done, MPI_STATUS_IGNORE);
        if (done) {
            return;
        }
        nanosleep(&pause, NULL);
    }
}
#endif

/* ---- Collection ------------------------------------------------------------------------ */

/* The date and time now, UTC, ISO 8601. */
static void utc_now(char date[32]) {
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(date, 32, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* The history attribute: the command and the date (the only place in results a date goes). */
static void history_text(const char* sweep_path, char* buf, size_t size) {
    char date[32];
    utc_now(date);
    snprintf(buf, size, "%s: freeboard sweep %s", date, sweep_path);
}

/* Appends this run's line to DIR/log.txt (a log: wall times and the date, never in the tables):
 * the ranks, the cases run here, the wall time since the sweep started, and the collection's
 * steps [s] (t: the times after each step of `collect`, from its start). A line that cannot be
 * written whole is taken back (the file cut to its old length, or removed when it is new).
 * Returns 0, or -1 after printing the error. */
static int sweep_log(const Sweep* s, const char* sweep_path, const double t[6]) {
    char path[2048], date[32], line[4096];
    snprintf(path, sizeof path, "%s/log.txt", s->dir);
    utc_now(date);
    snprintf(line, sizeof line,
             "%s freeboard sweep %s: %d rank%s, %ld of %ld cases run (%ld failed), %.3f s; "
             "collection %.3f s: index %.3f, scripts and tables %.3f, results.nc %.3f, "
             "figures waited for %.3f, report %.3f\n",
             date, sweep_path, s->size, s->size == 1 ? "" : "s", s->done_here, s->total, s->failed,
             now() - s->start, t[5] - t[0], t[1] - t[0], t[2] - t[1], t[3] - t[2], t[4] - t[3],
             t[5] - t[4]);
    struct stat sb;
    int existed = stat(path, &sb) == 0;
    off_t old = existed ? sb.st_size : 0;
    FILE* f = fopen(path, "a");
    int err = f ? 0 : errno;
    if (f) {
        errno = 0;
        if (fputs(line, f) == EOF || fflush(f) != 0 || fsync(fileno(f)) != 0) {
            err = errno ? errno : EIO;
        }
        if (fclose(f) != 0 && !err) {
            err = errno ? errno : EIO;
        }
    }
    if (!err) {
        return 0;
    }
    if (existed) {
        (void)truncate(path, old);
    } else {
        remove(path);
    }
    fprintf(stderr, "freeboard sweep: error: cannot write '%s': %s\n", path, strerror(err));
    return -1;
}

/* Builds the index from the case directories and writes the tables, results.nc, the plots and
 * report.html, and logs the run. Returns the exit status. */
static int collect(const Sweep* s, const char* sweep_path) {
    const fbSweep* sweep = s->sweep;
    const char* dir = s->dir;
    double t[6];
    t[0] = now();
    SweepData d;
    char path[2048], msg[1024], history[1024];
    if (sd_alloc(&d, fb_sweep_case_count(sweep), fb_sweep_group_count(sweep)) != 0 ||
        sd_from_sweep(&d, sweep) != 0 || sd_setup_kind(&d, sweep) != 0) {
        fprintf(stderr, "freeboard sweep: error: out of memory\n");
        sd_free(&d);
        return CLI_EXIT_ERROR;
    }
    for (long c = 0; c < d.cases && !interrupted; ++c) {
        sd_read_case(&d, c, dir);
    }
    if (interrupted) {
        sd_free(&d);
        return 130;
    }
    sd_compute_stats(&d);
    t[1] = now();

    /* The figures drawn in the background while the tables and results.nc are written. */
    plot_sweep(&d, sweep, dir);

    /* The tables and results.nc; which of the outputs were written whole. */
    enum { O_CASES, O_NC, O_STATISTICS, O_REPORT, O_COUNT };
    static const char* const outputs[O_COUNT] = {"cases.csv", "results.nc", "statistics.csv",
                                                 "report.html"};
    int written[O_COUNT] = {0};
    snprintf(path, sizeof path, "%s/cases.csv", dir);
    written[O_CASES] = sd_write_cases_csv(&d, path) == 0;
    snprintf(path, sizeof path, "%s/statistics.csv", dir);
    written[O_STATISTICS] = sd_write_statistics_csv(&d, path) == 0;
    t[2] = now();
    snprintf(path, sizeof path, "%s/results.nc", dir);
    history_text(sweep_path, history, sizeof history);
    if (interrupted) {
        /* The figures already started are waited for (their files complete or absent). */
        plot_sweep_wait();
        sd_free(&d);
        return 130;
    }
    written[O_NC] = sd_write_nc(&d, path, history, msg, sizeof msg) == 0;
    if (!written[O_NC]) {
        fprintf(stderr, "freeboard sweep: error: %s\n", msg);
    }
    t[3] = now();

    /* The report, with the figures once drawn. */
    int figures = plot_sweep_wait();
    t[4] = now();
    if (interrupted) {
        sd_free(&d);
        return 130;
    }
    written[O_REPORT] = report_write(&d, sweep, sweep_path, dir) == 0;
    t[5] = now();
    int logged = sweep_log(s, sweep_path, t) == 0;

    /* The table, and the failed cases by name. */
    printf("freeboard sweep: %s\n\n", sweep_path);
    sd_print_table(&d, stdout);
    long bad = 0;
    for (long c = 0; c < d.cases; ++c) {
        if (d.status[c] != SD_FINISHED) {
            if (bad++ < 20) {
                fprintf(stderr, "freeboard sweep: case %s %s: %s\n", d.name[c],
                        d.status[c] == SD_FAILED ? "failed" : "missing", d.error[c]);
            }
        }
    }
    /* What was written, and every write that failed: an error at the end. */
    char list[256] = "";
    int count = 0, rc = CLI_EXIT_OK;
    for (int k = 0; k < O_COUNT; ++k) {
        if (written[k]) {
            size_t n = strlen(list);
            snprintf(list + n, sizeof list - n, "%s%s", count++ ? "," : "", outputs[k]);
        }
    }
    if (count > 0) {
        printf("\n  wrote %s/%s%s%s\n", dir, count > 1 ? "{" : "", list, count > 1 ? "}" : "");
    }
    if (count < O_COUNT || !logged) {
        fprintf(stderr, "freeboard sweep: error: %d of %d outputs could not be written%s\n",
                O_COUNT - count, O_COUNT, logged ? "" : ", nor log.txt's line");
        rc = CLI_EXIT_ERROR;
    }
    if (figures != 0) {
        fprintf(stderr,
                "freeboard sweep: error: not every figure could be written whole into "
                "%s/plots\n",
                dir);
        rc = CLI_EXIT_ERROR;
    }
    if (bad) {
        fprintf(stderr, "freeboard sweep: %ld of %ld cases did not finish\n", bad, d.cases);
        rc = CLI_EXIT_ERROR;
    }
    sd_free(&d);
    return rc;
}

/* Rank 0: the cases to run (s->todo, s->todo_count) and those whose results stand (s->done): a
 * case stands when its summary.json (and baseline.json) is complete and its digest.txt equals
 * the digest of its inputs now. Says how many stand and why the others are run again. */
static void todo_cases(Sweep* s) {
    static char digest[SWEEPDIR_DIGEST_MAX];
    long why[SWEEPDIR_REASONS] = {0};
    char msg[1024];
    for (long c = 0; s->todo && c < s->total; ++c) {
        static fbCaseDef def;
        char name[64], cdir[2048];
        fb_sweep_case_name(s->sweep, c, name, sizeof name);
        snprintf(cdir, sizeof cdir, "%s/cases/%s", s->dir, name);
        SweepdirStale w = SWEEPDIR_NEW;
        if (fb_sweep_case(s->sweep, c, &def, msg, sizeof msg) == FB_OK &&
            sweepdir_digest(&def, fb_sweep_case_path(s->sweep), s->files, digest, msg,
                            sizeof msg) == 0) {
            w = sweepdir_check(cdir, s->bridge, digest);
        }
        why[w]++;
        if (w == SWEEPDIR_OK) {
            s->done++;
        } else {
            s->todo[s->todo_count++] = c;
        }
    }
    if (s->done > 0) {
        fprintf(stderr, "freeboard sweep: %ld of %ld cases already finished in %s\n", s->done,
                s->total, s->dir);
    }
    long rerun = 0;
    char reasons[1024] = "";
    size_t n = 0;
    for (int w = SWEEPDIR_BROKEN; w < SWEEPDIR_REASONS; ++w) {
        if (why[w] > 0 && n < sizeof reasons) {
            int k = snprintf(reasons + n, sizeof reasons - n, "%s%ld: %s", rerun ? "; " : "",
                             why[w], sweepdir_reason((SweepdirStale)w));
            n += k > 0 ? (size_t)k : 0;
            rerun += why[w];
        }
    }
    if (rerun > 0) {
        fprintf(stderr, "freeboard sweep: %ld case%s run again (%s)\n", rerun,
                rerun == 1 ? "" : "s", reasons);
    }
}

static int run_sweep(const CliArgs* args) {
#ifdef __GLIBC__
    /* A sweep runs case after case of the same size: keep the memory a case frees for the next
     * (every block from the heap, the heap not trimmed) instead of returning it to the
     * system and faulting it in again, which cost a fifth of a default case and more when two
     * ranks share the machine (bench/bench_sweep.sh). */
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
    int rank = 0, size = 1, rc = CLI_EXIT_OK;
#ifdef FB_HAVE_MPI
    /* MPI only under a launcher (mpirun sets these); alone, the sweep runs in this process. */
    int use_mpi = getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
    if (use_mpi) {
        /* The sweep's messages are a few integers a case: Open MPI's ob1 messaging (over
         * shared memory or TCP, any number of machines) serves them, and starting it skips the
         * probing of UCX and the fabric components, 0.2-0.4 s of every run on a workstation.
         * A value the user set (OMPI_MCA_pml, mpirun --mca pml) is kept. */
        setenv("OMPI_MCA_pml", "ob1", 0);
        MPI_Init(NULL, NULL);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
#endif
    char msg[1024];
    const char* dir = cli_value(args, "out");
    fbSweep* sweep = NULL;
    int lock = -1; /* rank 0: the output directory's lock, held until the process ends */

    /* The sweep file (every rank reads it) and the output directory. */
    if (args->positional_count != 1 || !dir) {
        if (rank == 0) {
            cli_error(args,
                      "give the sweep file and --out DIR: freeboard sweep SWEEP.yml --out DIR");
        }
        rc = CLI_EXIT_USAGE;
    } else if (fb_sweep_load(args->positional[0], &sweep, msg, sizeof msg) != FB_OK) {
        if (rank == 0) {
            cli_error(args, "%s", msg);
        }
        rc = CLI_EXIT_ERROR;
    } else if (rank == 0 && sd_make_dirs(dir) != 0) {
        cli_error(args, "cannot create the output directory '%s': %s", dir, strerror(errno));
        rc = CLI_EXIT_ERROR;
    } else if (rank == 0 && (lock = sweepdir_lock(dir, args->positional[0], msg, sizeof msg)) < 0) {
        if (lock == SWEEPDIR_UNLOCKED) {
            fprintf(stderr, "freeboard sweep: warning: %s\n", msg);
        } else {
            cli_error(args, "%s", msg);
            rc = CLI_EXIT_ERROR;
        }
    }
#ifdef FB_HAVE_MPI
    if (use_mpi) {
        MPI_Allreduce(MPI_IN_PLACE, &rc, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    }
#endif
    if (rc != CLI_EXIT_OK) {
        fb_sweep_destroy(sweep);
        if (lock >= 0) {
            close(lock);
        }
#ifdef FB_HAVE_MPI
        if (use_mpi) {
            MPI_Finalize();
        }
#endif
        return rc;
    }

    /* Rank 0: the cases still to run. */
    Sweep s;
    memset(&s, 0, sizeof s);
    s.sweep = sweep;
    s.dir = dir;
    s.keep_timeseries = cli_flag(args, "keep-timeseries");
    s.rank = rank;
    s.size = size;
    s.total = fb_sweep_case_count(sweep);
    s.start = now();
    s.last_print = -1e9;
    s.tty = isatty(STDERR_FILENO);
    s.files = sweepdir_files_create();
    {
        /* The first case decides: a sweep of bridges or of single pontoons. */
        static fbCaseDef first;
        s.bridge = s.total > 0 && fb_sweep_case(sweep, 0, &first, msg, sizeof msg) == FB_OK &&
                   first.bridge.bridge.pontoon_count > 0;
    }
    if (rank == 0) {
        long removed = sweepdir_clean(dir);
        if (removed > 0) {
            fprintf(stderr,
                    "freeboard sweep: removed %ld temporary file%s an interrupted run left in %s\n",
                    removed, removed == 1 ? "" : "s", dir);
        }
        s.todo = malloc((size_t)s.total * sizeof *s.todo);
        todo_cases(&s);
    }

    /* The cases, then the collection on rank 0. */
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    plot_stop_on(&interrupted);
    rc = distribute(&s);
    if (rank == 0) {
        progress(&s, 1);
        if (s.tty) {
            fputc('\n', stderr);
        }
    }
#ifdef FB_HAVE_MPI
    if (use_mpi) {
        MPI_Request req;
        MPI_Iallreduce(MPI_IN_PLACE, &rc, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &req);
        wait_idle(&req, rank);
    }
#endif
    if (rc != 130 && rank == 0) {
        rc = collect(&s, args->positional[0]);
    }
    if (rc == 130 && rank == 0) {
        cli_error(args, "interrupted; finished cases are kept, run the command again to go on");
    }
#ifdef FB_HAVE_MPI
    if (use_mpi) {
        /* The other ranks wait for the collection's exit status asleep, not polling: the
         * collection and its gnuplot have the cores to themselves. */
        MPI_Request req;
        MPI_Ibcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD, &req);
        wait_idle(&req, rank);
        MPI_Finalize();
    }
#endif
    free(s.todo);
    sweepdir_files_destroy(s.files);
    fb_sweep_destroy(sweep);
    if (lock >= 0) {
        close(lock);
    }
    return rc;
}

const CliCommand cli_cmd_sweep = {
    "sweep",
    "many cases (sea states, seeds, headings, any case key): extreme statistics, report",
    "freeboard sweep SWEEP.yml --out DIR [--keep-timeseries]   (or mpirun -n K freeboard sweep "
    "...)",
    "Runs the cartesian product of the sweep file's axes (docs/cli.md, Sweep files), each case\n"
    "with and without the water-on-deck loads, into DIR/cases/<name>/ (case.resolved.yml,\n"
    "baseline.json, summary.json, digest.txt; timeseries.csv with --keep-timeseries), each file\n"
    "atomically. Started again, it skips the cases whose results still stand (their digest.txt:\n"
    "the case, the files it reads, freeboard's version) and says why it runs the others; one\n"
    "sweep at a time writes into DIR (DIR/.lock). Then DIR/cases.csv, DIR/results.nc (NetCDF-4,\n"
    "CF), DIR/statistics.csv (per group of seeds: Gumbel fits, 90 % fractile and its band,\n"
    "event rates), DIR/plots/ (gnuplot scripts, SVG, PNG) and DIR/report.html. Under mpirun\n"
    "the cases are spread over the ranks (DIR on a file system they share). Exit status 1 when\n"
    "a case failed (its error is in cases/<name>/error.txt; the others go on) or an output\n"
    "could not be written, 130 when interrupted (SIGINT, SIGTERM). A base case with\n"
    "bridge.pontoons > 0 makes a sweep of bridges: per-pontoon and per-station results (the\n"
    "pontoon and station dimensions of results.nc) and the bars along the bridge.",
    sweep_options,
    (int)(sizeof sweep_options / sizeof sweep_options[0]),
    run_sweep,
};

/* ---- freeboard stats DIR --------------------------------------------------------------- */

static const CliOption stats_options[] = {
    {"csv", "FILE", "also write the statistics table (statistics.csv's columns) to FILE"},
};

static int run_stats(const CliArgs* args) {
    char path[2048], msg[1024];
    if (args->positional_count != 1) {
        cli_error(args, "give the sweep's output directory: freeboard stats DIR");
        return CLI_EXIT_USAGE;
    }
    SweepData d;
    snprintf(path, sizeof path, "%s/results.nc", args->positional[0]);
    if (sd_read_nc(&d, path, msg, sizeof msg) != 0) {
        cli_error(args, "%s", msg);
        return CLI_EXIT_ERROR;
    }
    sd_compute_stats(&d);
    int rc = CLI_EXIT_OK;
    const char* csv = cli_value(args, "csv");
    if (csv && sd_write_statistics_csv(&d, csv) != 0) {
        rc = CLI_EXIT_ERROR;
    }
    printf("freeboard stats: %s\n\n", path);
    sd_print_table(&d, stdout);
    sd_free(&d);
    return rc;
}

const CliCommand cli_cmd_stats = {
    "stats",
    "the extreme statistics of a sweep, recomputed from DIR/results.nc",
    "freeboard stats DIR [--csv FILE]",
    "Reads DIR/results.nc written by freeboard sweep and recomputes, per group of seeds, the\n"
    "mean and spread of the maxima, the Gumbel fits (moments, maximum likelihood), the 90 %\n"
    "fractile with its 90 % confidence band and the exceedance-event rates, with and without\n"
    "the water-on-deck loads; prints the table (and writes it as CSV with --csv).",
    stats_options,
    (int)(sizeof stats_options / sizeof stats_options[0]),
    run_stats,
};
