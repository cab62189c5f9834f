/* gnuplot figures from generated scripts, and the sweep's self-contained report (plot.h). */
#define _GNU_SOURCE /* sched_setaffinity, CPU_COUNT */
#include "plot.h"
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sched.h>
#endif

extern char** environ;

/* The terminals of every script: the same figure as SVG and as PNG. Run by hand, a script
 * writes NAME.svg and NAME.png; freeboard runs it with fb_output_suffix set (figure_suffix), so
 * that gnuplot, which writes in place, fills temporary files that finish_figure renames once
 * they are complete: a full disk or a kill never leaves a cut figure under its name. */
static void script_begin(FILE* f, const char* name, int width, int height) {
    fprintf(f,
            "set datafile separator ','\n"
            "if (!exists(\"fb_output_suffix\")) fb_output_suffix = ''\n"
            "do for [fmt in \"svg png\"] {\n"
            "  if (fmt eq \"svg\") {\n"
            "    set terminal svg size %d,%d dynamic font 'sans,11' background '#ffffff'\n"
            "  } else {\n"
            "    set terminal pngcairo size %d,%d font 'sans,10' background '#ffffff'\n"
            "  }\n"
            "  set output '%s.'.fmt.fb_output_suffix\n",
            width, height, width, height, name);
}

/* The temporary names' suffix, ".tmp.PID" (a rerun removes such leftovers: sweepdir.h). */
static const char* figure_suffix(void) {
    static char suffix[32];
    snprintf(suffix, sizeof suffix, ".tmp.%ld", (long)getpid());
    return suffix;
}

/* 1 when the file at `path` is a whole figure of its kind: a PNG from its signature to its IEND
 * chunk, an SVG up to its closing tag (gnuplot exits 0 when its writes failed). */
static int figure_complete(const char* path, int png) {
    FILE* f = fopen(path, "rb");
    if (!f) {
        return 0;
    }
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    unsigned char head[8] = {0}, tail[64] = {0};
    size_t nh = fread(head, 1, sizeof head, f), nt = 0;
    if (fseek(f, -(long)sizeof tail, SEEK_END) != 0) {
        rewind(f);
    }
    nt = fread(tail, 1, sizeof tail, f);
    fclose(f);
    if (png) {
        return nh == 8 && memcmp(head, sig, 8) == 0 && nt >= 12 &&
               memcmp(tail + nt - 12, iend, 12) == 0;
    }
    while (nt > 0 && (tail[nt - 1] == '\n' || tail[nt - 1] == ' ' || tail[nt - 1] == '\r')) {
        nt--;
    }
    return nt >= 6 && memcmp(tail + nt - 6, "</svg>", 6) == 0;
}

/* Scripts, data files and figures that could not be written whole since plot_sweep_wait last
 * returned (a full disk): each such figure is not drawn, and the sweep ends with an error. */
static int write_failures = 0;

/* A figure's last step. Drawn (gnuplot succeeded): its temporary SVG and PNG renamed to
 * NAME.svg and NAME.png when both are whole; else (a write that failed although gnuplot did
 * not say so) both removed and a write failure counted. Not drawn (gnuplot failed on it, its
 * NAME.log kept): the temporary files and an older run's NAME.svg and NAME.png removed, so
 * that no figure of other data stands under its name. Returns 0 when renamed, else -1. */
static int finish_figure(const char* dir, const char* name, int drawn) {
    char tmp[2][2300], path[2][2300];
    int ok = drawn;
    for (int k = 0; k < 2; ++k) {
        snprintf(tmp[k], sizeof tmp[k], "%s/%s.%s%s", dir, name, k ? "png" : "svg",
                 figure_suffix());
        snprintf(path[k], sizeof path[k], "%s/%s.%s", dir, name, k ? "png" : "svg");
        ok = ok && figure_complete(tmp[k], k);
    }
    for (int k = 0; k < 2; ++k) {
        ok = ok && rename(tmp[k], path[k]) == 0;
    }
    if (drawn && !ok) {
        /* gnuplot does not say why (it exits 0 when its writes fail): the disk full now, or
         * full when gnuplot wrote (other files since removed). */
        struct statvfs fs;
        int full = statvfs(dir, &fs) == 0 && fs.f_bavail == 0;
        cli_error_here("cannot write '%s' and '%s' whole%s", path[0], path[1],
                       full ? ": No space left on device"
                            : ": gnuplot's output is cut (a write failed: was the disk full?)");
        write_failures++;
    }
    for (int k = 0; k < 2; ++k) {
        remove(tmp[k]);
        if (!drawn) {
            remove(path[k]);
        }
    }
    return ok ? 0 : -1;
}

/* 1 when gnuplot left dir/NAME.log: it failed on the figure (the log goes when it succeeds). */
static int failed_log(const char* dir, const char* name) {
    char path[2300];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s.log", dir, name);
    return stat(path, &st) == 0;
}

static void script_end(FILE* f) {
    fprintf(f, "  unset output\n}\n");
}

/* 1 when an executable `gnuplot` is in one of PATH's folders (what posix_spawnp will run). */
int plot_available(void) {
    const char* path = getenv("PATH");
    if (!path || !*path) {
        path = "/usr/bin:/bin";
    }
    while (*path) {
        size_t len = strcspn(path, ":");
        char file[4096];
        int n = snprintf(file, sizeof file, "%.*s/gnuplot", len ? (int)len : 1, len ? path : ".");
        if (n > 0 && (size_t)n < sizeof file && access(file, X_OK) == 0) {
            return 1;
        }
        path += len + (path[len] == ':');
    }
    return 0;
}

/* Starts gnuplot with the argument vector `argv` (argv[0] "gnuplot") in the folder `dir`, its
 * output and errors into dir/LOG, without a shell: nothing of a path is ever parsed as a
 * command. Returns the child's pid, or -1 when it could not be started. */
static pid_t spawn_gnuplot(const char* dir, char* const* argv, const char* log) {
    pid_t pid = -1;
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 29))
    /* posix_spawn (a vfork underneath: safe under MPI) with the folder set in the child. */
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa) != 0) {
        return -1;
    }
    int bad =
        posix_spawn_file_actions_addchdir_np(&fa, dir) != 0 ||
        posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_TRUNC, 0644) != 0 ||
        posix_spawn_file_actions_adddup2(&fa, 1, 2) != 0;
    if (bad || posix_spawnp(&pid, "gnuplot", &fa, NULL, argv, environ) != 0) {
        pid = -1;
    }
    posix_spawn_file_actions_destroy(&fa);
#else
    /* Elsewhere a fork: chdir, the log on stdout and stderr, then exec. */
    pid = fork();
    if (pid == 0) {
        int fd = chdir(dir) == 0 ? open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1;
        if (fd >= 0 && dup2(fd, 1) >= 0 && dup2(fd, 2) >= 0) {
            execvp("gnuplot", argv);
        }
        _exit(127);
    }
#endif
    return pid;
}

/* How long a gnuplot may take before it is stopped [s]: FREEBOARD_PLOT_TIMEOUT, default 120 (a
 * figure takes well under a second; gnuplot has been seen to hang, idle, in a futex wait while
 * writing a PNG, which must not hang the command with it). */
static double plot_timeout(void) {
    const char* text = getenv("FREEBOARD_PLOT_TIMEOUT");
    char* end = NULL;
    double t = text ? strtod(text, &end) : 0.0;
    return text && end != text && *end == '\0' && t > 0.0 ? t : 120.0;
}

/* What wait_gnuplot reports: drawn, failed (its log kept), stopped after the timeout. */
enum { GNUPLOT_OK = 0, GNUPLOT_FAILED = -1, GNUPLOT_TIMED_OUT = -2 };

/* Waits for a gnuplot started by spawn_gnuplot, at most plot_timeout() seconds (then it is
 * killed and the log says so); on success removes dir/LOG. Returns GNUPLOT_OK when it exited
 * with status 0, GNUPLOT_TIMED_OUT, else GNUPLOT_FAILED (the log is kept). */
static int wait_gnuplot(pid_t pid, const char* dir, const char* log) {
    if (pid <= 0) {
        return GNUPLOT_FAILED;
    }
    const double limit = plot_timeout();
    struct timespec start, now, nap = {0, 5000000}; /* 5 ms between looks */
    clock_gettime(CLOCK_MONOTONIC, &start);
    int status = 0, timed_out = 0;
    pid_t got;
    for (;;) {
        got = waitpid(pid, &status, WNOHANG);
        if (got == pid || (got < 0 && errno != EINTR)) {
            break;
        }
        clock_gettime(CLOCK_MONOTONIC, &now);
        if ((double)(now.tv_sec - start.tv_sec) + 1e-9 * (double)(now.tv_nsec - start.tv_nsec) >
            limit) {
            kill(pid, SIGKILL);
            do {
                got = waitpid(pid, &status, 0);
            } while (got < 0 && errno == EINTR);
            timed_out = 1;
            break;
        }
        nanosleep(&nap, NULL);
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, log);
    if (timed_out) {
        FILE* f = fopen(path, "a");
        if (f) {
            fprintf(f,
                    "freeboard: gnuplot did not finish in %g s and was stopped "
                    "(FREEBOARD_PLOT_TIMEOUT)\n",
                    limit);
            fclose(f);
        }
        return GNUPLOT_TIMED_OUT;
    }
    if (got != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        return GNUPLOT_FAILED;
    }
    remove(path);
    return GNUPLOT_OK;
}

/* The caller's interruption flag (plot_stop_on), NULL: never stopped. */
static volatile sig_atomic_t* stop_flag = NULL;

void plot_stop_on(volatile sig_atomic_t* flag) {
    stop_flag = flag;
}

static int plot_stopped(void) {
    return stop_flag != NULL && *stop_flag;
}

/* Figures deferred to a batch (plot_batch_begin .. plot_batch_end): starting gnuplot and its
 * PNG terminal is most of a small figure's cost, so the batch's figures share a few gnuplot
 * processes, one for each core the process may use (at most BATCH_PROCS). */
#define BATCH_MAX 64
#define BATCH_PROCS 2
static struct {
    int on, count, procs;
    pid_t pid[BATCH_PROCS]; /* each process's gnuplot while it runs, else 0 (-1: not started) */
    int proc[BATCH_MAX];    /* the process that draws each figure */
    char dir[2048];
    char names[BATCH_MAX][64];
} batch;

/* `gnuplot NAME.gp` in dir, its messages kept in NAME.log when it fails. */
static int run_one(const char* dir, const char* name) {
    char script[80], log[80], suffix[64];
    if (snprintf(script, sizeof script, "%s.gp", name) >= (int)sizeof script) {
        return -1;
    }
    snprintf(log, sizeof log, "%s.log", name);
    snprintf(suffix, sizeof suffix, "fb_output_suffix='%s'", figure_suffix());
    char* argv[] = {"gnuplot", "-e", suffix, script, NULL};
    /* A gnuplot that hung is stopped and the figure drawn once more (the hang is not the
     * figure's: the same script draws the next time). */
    int rc = GNUPLOT_TIMED_OUT;
    for (int attempt = 0; attempt < 2 && rc == GNUPLOT_TIMED_OUT && !plot_stopped(); ++attempt) {
        pid_t pid = spawn_gnuplot(dir, argv, log);
        rc = pid > 0 ? wait_gnuplot(pid, dir, log) : GNUPLOT_FAILED;
    }
    return rc == GNUPLOT_OK ? 0 : -1;
}

int plot_run(const char* dir, const char* name) {
    if (batch.on && batch.count < BATCH_MAX && strcmp(dir, batch.dir) == 0 &&
        strlen(name) < sizeof batch.names[0]) {
        snprintf(batch.names[batch.count++], sizeof batch.names[0], "%s", name);
        char log[2300];
        snprintf(log, sizeof log, "%s/%s.log", dir, name);
        remove(log); /* an earlier run's: a log left after the batch is this run's failure */
        return 0;
    }
    int rc = run_one(dir, name);
    return finish_figure(dir, name, rc == 0) != 0 ? -1 : 0;
}

void plot_batch_begin(const char* dir) {
    batch.on = 1;
    batch.count = 0;
    snprintf(batch.dir, sizeof batch.dir, "%s", dir);
}

/* A figure's cost in units of a small figure's, for sharing the figures among the processes:
 * one, plus one for each 50 kB of its data (NAME.csv), which is what the time window's
 * thousands of samples cost gnuplot beside a Gumbel plot's forty points. */
static double figure_cost(const char* name) {
    char path[2200];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s.csv", batch.dir, name);
    return 1.0 + (stat(path, &st) == 0 ? (double)st.st_size / 50e3 : 0.0);
}

/* Widens this process's cores to all it may use, saving the old set in `own`. Under mpirun a
 * rank is bound to one core, and its children with it: the figures, drawn once the cases are
 * done and the other ranks wait, would then share rank 0's core with the writing of results.nc.
 * Returns the number of cores now usable (1 where that is not known). */
#ifdef __linux__
static int widen_cores(cpu_set_t* own, int* saved) {
    cpu_set_t all;
    *saved = sched_getaffinity(0, sizeof *own, own) == 0;
    CPU_ZERO(&all);
    for (int c = 0; c < CPU_SETSIZE; ++c) {
        CPU_SET(c, &all); /* the kernel keeps those the cpuset (cgroup) allows */
    }
    if (!*saved || sched_setaffinity(0, sizeof all, &all) != 0) {
        *saved = 0;
        return 1;
    }
    int n = sched_getaffinity(0, sizeof all, &all) == 0 ? CPU_COUNT(&all) : 1;
    return n > 1 ? n : 1;
}
#endif

/* The argument vector of process p: the figures' temporary suffix, then its figures in one
 * gnuplot, each after a reset (as if run alone; `reset` keeps variables), the script names in
 * `scripts`. */
static void batch_argv(int p, char* argv[3 * BATCH_MAX + 4], char scripts[BATCH_MAX][80]) {
    static char suffix[64];
    snprintf(suffix, sizeof suffix, "fb_output_suffix='%s'", figure_suffix());
    int n = 0;
    argv[n++] = "gnuplot";
    argv[n++] = "-e";
    argv[n++] = suffix;
    for (int i = 0; i < batch.count; ++i) {
        if (batch.proc[i] == p) {
            snprintf(scripts[i], sizeof scripts[i], "%s.gp", batch.names[i]);
            argv[n++] = "-e";
            argv[n++] = "reset";
            argv[n++] = scripts[i];
        }
    }
    argv[n] = NULL;
}

void plot_batch_start(void) {
    batch.on = 0;
    batch.procs = 0;
    for (int p = 0; p < BATCH_PROCS; ++p) {
        batch.pid[p] = 0;
    }
    if (batch.count == 0) {
        return;
    }
    int cores = 1;
#ifdef __linux__
    cpu_set_t own;
    int saved = 0;
    cores = widen_cores(&own, &saved);
#endif
    batch.procs = cores < BATCH_PROCS ? cores : BATCH_PROCS;
    if (batch.procs > batch.count) {
        batch.procs = batch.count;
    }
    /* The figures shared out, the costliest first, each to the least loaded process. */
    double cost[BATCH_MAX], load[BATCH_PROCS] = {0};
    int order[BATCH_MAX];
    for (int i = 0; i < batch.count; ++i) {
        cost[i] = figure_cost(batch.names[i]);
        order[i] = i;
    }
    for (int i = 1; i < batch.count; ++i) { /* by cost, costliest first; ties in order */
        int k = order[i], j = i;
        for (; j > 0 && cost[order[j - 1]] < cost[k]; --j) {
            order[j] = order[j - 1];
        }
        order[j] = k;
    }
    for (int i = 0; i < batch.count; ++i) {
        int best = 0;
        for (int p = 1; p < batch.procs; ++p) {
            best = load[p] < load[best] ? p : best;
        }
        batch.proc[order[i]] = best;
        load[best] += cost[order[i]];
    }
    static char scripts[BATCH_MAX][80];
    for (int p = 0; p < batch.procs; ++p) {
        char* argv[3 * BATCH_MAX + 4];
        char log[32];
        batch_argv(p, argv, scripts);
        snprintf(log, sizeof log, "plots%d.log", p);
        batch.pid[p] = spawn_gnuplot(batch.dir, argv, log); /* -1: one figure at a time later */
    }
#ifdef __linux__
    if (saved) {
        sched_setaffinity(0, sizeof own, &own); /* the figures keep the wider set */
    }
#endif
}

int plot_batch_wait(void) {
    if (batch.count == 0) {
        return 0;
    }
    int rc = 0;
    for (int p = 0; p < batch.procs; ++p) {
        char plog[32];
        snprintf(plog, sizeof plog, "plots%d.log", p);
        if (batch.pid[p] > 0 && wait_gnuplot(batch.pid[p], batch.dir, plog) == GNUPLOT_OK) {
            continue;
        }
        /* This process failed: each of its figures on its own, so that a failing one keeps
         * its NAME.log and the others are drawn. */
        for (int i = 0; i < batch.count; ++i) {
            if (batch.proc[i] == p && !plot_stopped()) {
                rc |= run_one(batch.dir, batch.names[i]);
            }
        }
        char log[2100];
        snprintf(log, sizeof log, "%s/plots%d.log", batch.dir, p);
        remove(log);
    }
    /* Each figure under its name once both files are whole. */
    for (int i = 0; i < batch.count; ++i) {
        int drawn = !plot_stopped() && !failed_log(batch.dir, batch.names[i]);
        rc |= finish_figure(batch.dir, batch.names[i], drawn);
    }
    for (int p = 0; p < BATCH_PROCS; ++p) {
        batch.pid[p] = 0;
    }
    batch.count = 0;
    return rc;
}

int plot_batch_end(void) {
    plot_batch_start();
    return plot_batch_wait();
}

/* `text` as the inside of a gnuplot double-quoted string, in `out`: backslash and double quote
 * escaped, a backquote as \140 (gnuplot runs `...` as a shell command even inside double
 * quotes), control characters as spaces. A case name or a sweep value is text, never script.
 * Returns out. */
static const char* gp_string(const char* text, char* out, size_t size) {
    size_t n = 0;
    for (const unsigned char* c = (const unsigned char*)text; *c && n + 5 < size; ++c) {
        if (*c == '\\' || *c == '"') {
            out[n++] = '\\';
            out[n++] = (char)*c;
        } else if (*c == '`') {
            memcpy(out + n, "\\140", 4);
            n += 4;
        } else {
            out[n++] = *c < 0x20 || *c == 0x7f ? ' ' : (char)*c;
        }
    }
    out[n] = '\0';
    return out;
}

/* Opens dir/NAME.EXT for writing. */
static FILE* open_in(const char* dir, const char* name, const char* ext) {
    char path[2048];
    int n = snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext);
    return n > 0 && (size_t)n < sizeof path ? fopen(path, "w") : NULL;
}

/* Opens DIR/NAME.gp with its header (the title, how to rerun it, what its data are) and the
 * script's beginning; NULL when it cannot be created. */
static FILE* script_open(const char* dir, const char* name, const char* title, const char* data,
                         int width, int height) {
    FILE* f = open_in(dir, name, "gp");
    if (!f) {
        return NULL;
    }
    fprintf(f,
            "# freeboard: %s\n"
            "# Generated; edit to restyle and run `gnuplot %s.gp` (writes %s.svg and %s.png).\n"
            "# Data: %s.\n",
            title, name, name, name, data);
    script_begin(f, name, width, height);
    return f;
}

/* Closes dir/NAME.EXT opened by open_in. Returns 0 when all of it was written; else removes
 * it, counts a failure and returns -1. */
static int close_written(FILE* f, const char* dir, const char* name, const char* ext) {
    int bad = fflush(f) != 0 || ferror(f);
    bad |= fclose(f) != 0;
    if (bad) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext);
        cli_error_here("cannot write '%s': %s", path, strerror(errno));
        remove(path);
        write_failures++;
    }
    return bad ? -1 : 0;
}

/* The freeboard line of a time window's elevations, with the comma that joins it to the plot
 * before it (nothing when s0 is not finite). */
static void freeboard_line(FILE* f, double s0) {
    if (isfinite(s0)) {
        fprintf(f, ", \\\n       %.6g with lines dt 2 lc rgb '#606060' title 'freeboard s0'", s0);
    }
}

int plot_time_window(const char* dir, const char* name, const char* csv, double t, double half,
                     const char* title, double s0) {
    char quoted[1024];
    title = gp_string(title, quoted, sizeof quoted);
    /* Columns of timeseries.csv: t, then channel c at column c + 2. */
    char data[1100];
    snprintf(data, sizeof data, "%s (timeseries.csv's columns)", csv);
    FILE* f = script_open(dir, name, title, data, 900, 860);
    if (!f) {
        return -1;
    }
    fprintf(f,
            "  set multiplot layout 4,1 title \"%s\" noenhanced\n"
            "  set grid\n  set key left top horizontal noenhanced\n  unset xlabel\n"
            "  set xrange [%.6g:%.6g]\n  set lmargin 12\n"
            "  set ylabel 'elevation [m]'\n"
            "  plot '%s' using 1:2 with lines lw 1.5 title 'incident wave zeta', \\\n"
            "       '' using 1:12 with lines title 'relative elevation chi_max (upwell)', \\\n"
            "       '' using 1:13 with lines lw 2 title 'exceedance H'",
            title, t - half, t + half, csv);
    freeboard_line(f, s0);
    fprintf(f,
            "\n  set ylabel 'deck force [kN]'\n"
            "  plot '%s' using 1:($16/1000) with lines lw 1.5 title 'Fz deck'\n"
            "  set ylabel 'heave [m]'\n"
            "  plot '%s' using 1:5 with lines lw 1.5 title 'heave eta3'\n"
            "  set ylabel 'roll [deg]'\n  set xlabel 't [s]'\n"
            "  plot '%s' using 1:($6*180/pi) with lines lw 1.5 title 'roll eta4'\n"
            "  unset multiplot\n",
            csv, csv, csv);
    script_end(f);
    return close_written(f, dir, name, "gp") != 0 ? -1 : plot_run(dir, name);
}

void plot_bridge_window_columns(int pontoons, int pontoon, int at_pontoons,
                                int columns[PLOT_BRIDGE_COLUMNS]) {
    /* t is column 1, pontoon p's channel c is 2 + P p + c, station i's 2 + P n + S i + c. */
    int base = 2 + FB_BRIDGE_PONTOON_CHANNELS * pontoon;
    columns[0] = base + FB_BRIDGE_P_ZETA;
    columns[1] = base + FB_BRIDGE_P_H_MAX;
    columns[2] = base + FB_BRIDGE_P_FZ_DECK;
    columns[3] = base + FB_BRIDGE_P_ETA1 + 2;
    columns[4] = base + FB_BRIDGE_P_ETA1 + 3;
    columns[5] = at_pontoons ? 2 + FB_BRIDGE_PONTOON_CHANNELS * pontoons +
                                   FB_BRIDGE_STATION_CHANNELS * pontoon + FB_BRIDGE_S_MY
                             : 0;
    columns[6] = base + FB_BRIDGE_P_CHI_MAX;
}

int plot_bridge_window(const char* dir, const char* name, const char* csv, double t, double half,
                       const char* title, int pontoon, const int columns[PLOT_BRIDGE_COLUMNS],
                       double s0) {
    char quoted[1024];
    title = gp_string(title, quoted, sizeof quoted);
    /* Columns of the bridge's timeseries.csv (plot_bridge_window_columns). */
    char data[1100];
    snprintf(data, sizeof data, "%s (the bridge's timeseries.csv: pontoon %d's columns p%02d_*)",
             csv, pontoon, pontoon);
    FILE* f = script_open(dir, name, title, data, 900, columns[5] ? 1000 : 860);
    if (!f) {
        return -1;
    }
    fprintf(f,
            "  set multiplot layout %d,1 title \"%s\" noenhanced\n"
            "  set grid\n  set key left top horizontal noenhanced\n  unset xlabel\n"
            "  set xrange [%.6g:%.6g]\n  set lmargin 12\n"
            "  set ylabel 'elevation [m]'\n"
            "  plot '%s' using 1:%d with lines lw 1.5 title 'incident wave zeta (p%02d)', \\\n"
            "       '' using 1:%d with lines title 'relative elevation chi_max (upwell)', \\\n"
            "       '' using 1:%d with lines lw 2 title 'exceedance H'",
            columns[5] ? 5 : 4, title, t - half, t + half, csv, columns[0], pontoon, columns[6],
            columns[1]);
    freeboard_line(f, s0);
    fprintf(f,
            "\n  set ylabel 'deck force [kN]'\n"
            "  plot '%s' using 1:($%d/1000) with lines lw 1.5 title 'Fz deck'\n"
            "  set ylabel 'heave [m]'\n"
            "  plot '%s' using 1:%d with lines lw 1.5 title 'heave eta3'\n"
            "  set ylabel 'roll [deg]'\n%s"
            "  plot '%s' using 1:($%d*180/pi) with lines lw 1.5 title 'roll eta4'\n",
            csv, columns[2], csv, columns[3], columns[5] ? "" : "  set xlabel 't [s]'\n", csv,
            columns[4]);
    if (columns[5]) {
        fprintf(f,
                "  set ylabel 'girder My [MN m]'\n  set xlabel 't [s]'\n"
                "  plot '%s' using 1:($%d/1e6) with lines lw 1.5 title 'My at the pontoon'\n",
                csv, columns[5]);
    }
    fprintf(f, "  unset multiplot\n");
    script_end(f);
    return close_written(f, dir, name, "gp") != 0 ? -1 : plot_run(dir, name);
}

int plot_deck_depth(const char* dir, const char* name, const char* csv, const char* title) {
    char quoted[1024];
    title = gp_string(title, quoted, sizeof quoted);
    char data[1100];
    snprintf(data, sizeof data, "%s (t,x,y,h: the depth on each cell of the shallow-water grid)",
             csv);
    FILE* f = script_open(dir, name, title, data, 520, 900);
    if (!f) {
        return -1;
    }
    fprintf(f,
            "  set title \"%s\" noenhanced\n"
            "  set size ratio -1\n  set xlabel 'x [m] (across)'\n  set ylabel 'y [m] (along)'\n"
            "  set cblabel 'depth h [m]'\n  set palette defined (0 '#ffffff', 1 '#6baed6', "
            "2 '#08306b')\n"
            "  plot '%s' every ::1 using 2:3:4 with points pt 5 ps 0.9 palette notitle\n",
            title, csv);
    script_end(f);
    return close_written(f, dir, name, "gp") != 0 ? -1 : plot_run(dir, name);
}

/* The freeboard s0 [m] of case `name` of the sweep in `dir`, from its case.resolved.yml (s0
 * may be a sweep axis); NaN when it cannot be read. */
static double case_freeboard(const char* dir, const char* name) {
    char path[2300], msg[256];
    snprintf(path, sizeof path, "%s/cases/%s/case.resolved.yml", dir, name);
    static fbCaseDef def; /* large; one figure at a time */
    return fb_case_load(path, &def, msg, sizeof msg) == FB_OK ? def.pontoon.freeboard : NAN;
}

/* A group's label for a figure's key or tics: without the "waves." of the case keys. */
static void short_label(const char* label, char* out, size_t size) {
    size_t n = 0;
    for (const char* c = label; *c && n + 1 < size; ++c) {
        if (strncmp(c, "waves.", 6) == 0 && (c == label || c[-1] == ' ')) {
            c += 5;
        } else {
            out[n++] = *c;
        }
    }
    out[n] = '\0';
}

int plot_bars(const char* dir, const char* name, const char* title, const char* ylabel, int n,
              const char* const* labels, const double* with, const double* without) {
    char quoted[1024];
    title = gp_string(title, quoted, sizeof quoted);
    FILE* data = open_in(dir, name, "csv");
    FILE* f = data ? open_in(dir, name, "gp") : NULL;
    if (!f) {
        if (data) {
            fclose(data);
        }
        return -1;
    }
    fprintf(data, "label,with,without\n");
    for (int i = 0; i < n; ++i) {
        char label[512];
        short_label(labels[i], label, sizeof label);
        fprintf(data, "\"%s\",%.10g,%.10g\n", label, with[i], without[i]);
    }
    int data_bad = close_written(data, dir, name, "csv");
    fprintf(f, "# freeboard: %s\n# Generated; edit to restyle and run `gnuplot %s.gp`.\n", title,
            name);
    script_begin(f, name, 900, 500);
    fprintf(f,
            "  set title \"%s\" noenhanced\n  set ylabel \"%s\" noenhanced\n"
            "  set style data histograms\n  set style histogram clustered gap 1\n"
            "  set style fill solid 0.8 border -1\n  set boxwidth 0.9\n"
            "  set grid ytics\n  set key top left noenhanced\n  set yrange [0:*]\n"
            "  set xtics %s noenhanced\n"
            "  plot '%s.csv' every ::1 using 2:xtic(1) title 'with water-on-deck loads', \\\n"
            "       '' every ::1 using 3 title 'without (baseline)'\n",
            title, ylabel, n > 8 ? "rotate by 90 right font ',8'" : "rotate by -30", name);
    script_end(f);
    int script_bad = close_written(f, dir, name, "gp");
    return data_bad || script_bad ? -1 : plot_run(dir, name);
}

int plot_bridge_bars(const char* dir, const char* name, const char* title, const char* item, int n,
                     const double* s, int panels, const char* const* ylabels,
                     const double* const* with, const double* const* without) {
    char quoted[1024];
    title = gp_string(title, quoted, sizeof quoted);
    FILE* data = open_in(dir, name, "csv");
    FILE* f = data ? open_in(dir, name, "gp") : NULL;
    if (!f) {
        if (data) {
            fclose(data);
        }
        return -1;
    }
    /* The data: item number, its arc length, then per panel the values with and without. */
    fprintf(data, "%s,s", item);
    for (int k = 0; k < panels; ++k) {
        fprintf(data, ",with_%d,without_%d", k + 1, k + 1);
    }
    fputc('\n', data);
    for (int i = 0; i < n; ++i) {
        fprintf(data, "%d,%.10g", i + 1, s ? s[i] : NAN);
        for (int k = 0; k < panels; ++k) {
            fprintf(data, ",%.10g,%.10g", with[k][i], without ? without[k][i] : NAN);
        }
        fputc('\n', data);
    }
    int data_bad = close_written(data, dir, name, "csv");

    /* The script: one panel of clustered bars per quantity, the items along the bridge. */
    fprintf(f,
            "# freeboard: %s\n# Generated; edit to restyle and run `gnuplot %s.gp` (writes "
            "%s.svg and %s.png).\n# Data: %s.csv (%s number, arc length s [m], then each "
            "panel's values with and without the water-on-deck loads).\n",
            title, name, name, name, name, item);
    script_begin(f, name, 900, 260 * panels + 60);
    fprintf(f,
            "  set multiplot layout %d,1 title \"%s\" noenhanced\n"
            "  set style data histograms\n  set style histogram clustered gap 1\n"
            "  set style fill solid 0.8 border -1\n  set boxwidth 0.9\n"
            "  set grid ytics\n  set key above horizontal noenhanced\n  set yrange [0:*]\n"
            "  set lmargin 12\n  set rmargin 4\n  unset xlabel\n%s",
            panels, title, n > 8 ? "  set xtics rotate by -45 font ',8'\n" : "");
    for (int k = 0; k < panels; ++k) {
        if (k == 1) {
            fprintf(f, "  unset key\n");
        }
        if (k + 1 == panels) {
            fprintf(f, "  set xlabel \"%s: arc length s from the girder's start\" noenhanced\n",
                    item);
        }
        fprintf(f, "  set ylabel \"%s\" noenhanced\n", ylabels[k]);
        fprintf(f,
                "  plot '%s.csv' every ::1 using %d:xtic(sprintf('%%d: %%.0f m', $1, $2)) title "
                "'with water-on-deck loads'",
                name, 3 + 2 * k);
        if (without) {
            fprintf(f, ", \\\n       '' every ::1 using %d title 'without (baseline)'", 4 + 2 * k);
        }
        fputc('\n', f);
    }
    fprintf(f, "  unset multiplot\n");
    script_end(f);
    int script_bad = close_written(f, dir, name, "gp");
    return data_bad || script_bad ? -1 : plot_run(dir, name);
}

/* A Gumbel probability plot of one quantity: each group's maxima against the reduced variate of
 * their plotting positions, with and without deck loads, and the fitted lines. */
/* Most groups in a Gumbel probability plot (each with its points, line and key entries). */
#define GUMBEL_GROUPS_MAX 8

static int plot_gumbel(const SweepData* d, const char* dir, int q) {
    char name[64];
    const SdQuantity* Q = sd_quantity(d, q);
    snprintf(name, sizeof name, "gumbel_%s", Q->name);
    FILE* data = open_in(dir, name, "csv");
    FILE* f = data ? open_in(dir, name, "gp") : NULL;
    if (!f) {
        if (data) {
            fclose(data);
        }
        return -1;
    }
    double* x = malloc((size_t)(d->cases + 1) * sizeof *x);
    double* y = malloc((size_t)(d->cases + 1) * sizeof *y);
    long groups = d->groups < GUMBEL_GROUPS_MAX ? d->groups : GUMBEL_GROUPS_MAX;
    double lo[GUMBEL_GROUPS_MAX][2], hi[GUMBEL_GROUPS_MAX][2]; /* each one's smallest, largest */

    /* The data: group, variant, maximum, reduced variate; sorted per block. */
    fprintf(data, "group,variant,maximum,reduced\n");
    for (long g = 0; x && y && g < groups; ++g) {
        for (int v = 0; v < 2; ++v) {
            int n = 0;
            for (long c = 0; c < d->cases; ++c) {
                if (d->group[c] == g && d->status[c] == SD_FINISHED) {
                    double m = sd_case_maximum(d, c, q, v);
                    if (isfinite(m)) {
                        x[n++] = m;
                    }
                }
            }
            for (int i = 1; i < n; ++i) {
                for (int j = i; j > 0 && x[j] < x[j - 1]; --j) {
                    double t = x[j];
                    x[j] = x[j - 1];
                    x[j - 1] = t;
                }
            }
            fb_gumbel_plotting_positions(n, y);
            lo[g][v] = n > 0 ? x[0] : NAN;
            hi[g][v] = n > 0 ? x[n - 1] : NAN;
            for (int i = 0; i < n; ++i) {
                fprintf(data, "%ld,%d,%.10g,%.10g\n", g, v, x[i], y[i]);
            }
        }
    }
    int data_bad = close_written(data, dir, name, "csv");
    free(x);
    free(y);

    /* The script: points per group and variant, the ML lines y = (x - mu) / beta. */
    fprintf(f,
            "# freeboard: Gumbel probability plot of the %s per case\n"
            "# Generated; edit to restyle and run `gnuplot %s.gp`. y = -ln(-ln(i/(n+1))).\n",
            Q->long_name, name);
    script_begin(f, name, groups > 1 ? 1000 : 800, 560);
    char more[96] = "";
    if (groups < d->groups) {
        snprintf(more, sizeof more, " (the first %ld of %ld groups)", groups, d->groups);
    }
    fprintf(f,
            "  set title \"Gumbel probability plot: %s%s\" noenhanced\n"
            "  set xlabel \"maximum [%s]\" noenhanced\n"
            "  set ylabel 'reduced variate -ln(-ln F)'\n"
            "  set y2tics ('0.1' -log(-log(0.1)), '0.5' -log(-log(0.5)), '0.9' -log(-log(0.9)), "
            "'0.99' -log(-log(0.99)))\n"
            "  set link y2\n  set y2label 'F'\n"
            "  set grid\n  set key %s noenhanced font ',9'\n  plot \\\n",
            Q->long_name, more, Q->units,
            groups > 1 ? "outside right top Left reverse" : "bottom right");
    int first = 1;
    for (long g = 0; g < groups; ++g) {
        for (int v = 0; v < 2; ++v) {
            const SdGroupStats* gs = sd_gstats(d, g, q, v);
            char label[512];
            char plain[512];
            short_label(d->group_label[g], plain, sizeof plain);
            gp_string(plain, label, sizeof label);
            fprintf(f,
                    "%s    '%s.csv' every ::1 using ($1==%ld && $2==%d ? $3 : NaN):4 with points "
                    "pt %d lc %ld title \"%s%s\"",
                    first ? "" : ", \\\n", name, g, v, v ? 6 : 7, g + 1, label,
                    v ? " (without)" : "");
            first = 0;
            /* The fit's line over its points' range and a twentieth of it either side. */
            double pad = 0.05 * (hi[g][v] - lo[g][v]);
            if (isfinite(gs->v[5]) && isfinite(gs->v[7]) && gs->v[7] > 0 && pad > 0) {
                fprintf(f,
                        ", \\\n    [%.10g:%.10g] (x - %.10g) / %.10g with lines lc %ld dt %d "
                        "notitle",
                        lo[g][v] - pad, hi[g][v] + pad, gs->v[5], gs->v[7], g + 1, v ? 2 : 1);
            }
        }
    }
    fprintf(f, "\n");
    script_end(f);
    int script_bad = close_written(f, dir, name, "gp");
    return data_bad || script_bad ? -1 : plot_run(dir, name);
}

/* A bridge sweep's value per pontoon (per station with `station`) over its finished cases:
 * the mean (mean = 1) or the largest of variable v (negated with neg = 1); NaN values are
 * passed over. out has d->pontoons (d->stations) values. */
static void along_cases(const SweepData* d, int station, int v, int mean, int neg, double* out) {
    int n = station ? d->stations : d->pontoons;
    for (int i = 0; i < n; ++i) {
        double acc = mean ? 0.0 : NAN;
        int count = 0;
        for (long c = 0; c < d->cases; ++c) {
            double x = station ? d->svar[v][(size_t)c * n + i] : d->pvar[v][(size_t)c * n + i];
            x = neg ? -x : x;
            if (d->status[c] != SD_FINISHED || !isfinite(x)) {
                continue;
            }
            count++;
            acc = mean ? acc + x : !(x <= acc) ? x : acc;
        }
        out[i] = mean ? (count ? acc / count : NAN) : acc;
    }
}

/* The first finished case's arc lengths of the pontoons or stations. */
static void along_s(const SweepData* d, int station, double* out) {
    int n = station ? d->stations : d->pontoons;
    for (int i = 0; i < n; ++i) {
        out[i] = NAN;
        for (long c = 0; c < d->cases && !isfinite(out[i]); ++c) {
            out[i] =
                station ? d->svar[SD_SV_S][(size_t)c * n + i] : d->pvar[SD_PV_S][(size_t)c * n + i];
        }
    }
}

/* Copies the window a sweep's case kept around its largest event (DIR/cases/NAME/window.csv)
 * into PDIR/window.csv, written whole (close_written). 0, or -1 when it could not. */
static int copy_case_window(const char* dir, const char* name, const char* pdir) {
    char src[2300], path[2100];
    snprintf(src, sizeof src, "%s/cases/%s/window.csv", dir, name);
    snprintf(path, sizeof path, "%s/window.csv", pdir);
    FILE* in = fopen(src, "rb");
    FILE* out = in ? fopen(path, "wb") : NULL;
    if (in && out) {
        char buf[8192];
        size_t got;
        while ((got = fread(buf, 1, sizeof buf, in)) > 0) {
            fwrite(buf, 1, got, out);
        }
    }
    if (in) {
        fclose(in);
    }
    if (!out) {
        return -1;
    }
    return close_written(out, pdir, "window", "csv") == 0 ? 0 : -1;
}

/* A bridge sweep's time window: the case with the largest H of any pontoon, at that pontoon,
 * from the window.csv the case kept as it ran. */
static void plot_sweep_bridge_window(const SweepData* d, const char* dir, const char* pdir) {
    long best = -1;
    double hmax = -INFINITY;
    for (long c = 0; c < d->cases; ++c) {
        if (d->status[c] == SD_FINISHED && isfinite(d->bmax[0][c]) && d->bmax[0][c] > hmax) {
            hmax = d->bmax[0][c];
            best = c;
        }
    }
    if (best < 0 || !(hmax > 0.0)) {
        return;
    }
    /* Its pontoon, its pontoons and stations (finite arc lengths), the stations at the pontoons. */
    int np = 0, ns = 0, pontoon = 0, at_pontoons = 1;
    for (int p = 0; p < d->pontoons; ++p) {
        size_t i = (size_t)best * d->pontoons + p;
        np += isfinite(d->pvar[SD_PV_S][i]) != 0;
        if (d->pvar[SD_PV_H_MAX][i] == hmax) {
            pontoon = p;
        }
    }
    for (int k = 0; k < d->stations; ++k) {
        ns += isfinite(d->svar[SD_SV_S][(size_t)best * d->stations + k]) != 0;
    }
    at_pontoons = ns == np;
    for (int k = 0; at_pontoons && k < np; ++k) {
        at_pontoons = d->svar[SD_SV_S][(size_t)best * d->stations + k] ==
                      d->pvar[SD_PV_S][(size_t)best * d->pontoons + k];
    }
    double t = d->pvar[SD_PV_H_MAX_T][(size_t)best * d->pontoons + pontoon];
    char title[512];
    if (copy_case_window(dir, d->name[best], pdir) != 0) {
        return;
    }
    int cols[PLOT_BRIDGE_COLUMNS];
    plot_bridge_window_columns(np, pontoon, at_pontoons, cols);
    snprintf(title, sizeof title,
             "case %s, pontoon %d: the largest freeboard exceedance, H = %.3f m at t = %.2f s",
             d->name[best], pontoon + 1, hmax, t);
    double duration = d->var[SD_EV_DURATION][best];
    double t0 = fmax(0.0, t - 30.0), t1 = isfinite(duration) ? fmin(duration, t + 30.0) : t + 30.0;
    plot_bridge_window(pdir, "window", "window.csv", 0.5 * (t0 + t1), 0.5 * (t1 - t0), title,
                       pontoon + 1, cols, case_freeboard(dir, d->name[best]));
}

/* A bridge sweep's figures along the bridge: per pontoon the mean events per case, the largest
 * H and downward deck force of all cases; per girder station the largest |My| and |Mz|. */
static void plot_sweep_bridge(const SweepData* d, const char* pdir) {
    int np = d->pontoons, ns = d->stations;
    double* buf = malloc((size_t)(7 * np + 5 * ns + 2) * sizeof *buf);
    if (!buf) {
        return;
    }
    double *sp = buf, *w[3] = {buf + np, buf + 2 * np, buf + 3 * np};
    double* o[3] = {buf + 4 * np, buf + 5 * np, buf + 6 * np};
    along_s(d, 0, sp);
    along_cases(d, 0, SD_PV_EXCEEDANCE_COUNT, 1, 0, w[0]);
    along_cases(d, 0, SD_PV_BASE + SD_PV_EXCEEDANCE_COUNT, 1, 0, o[0]);
    along_cases(d, 0, SD_PV_H_MAX, 0, 0, w[1]);
    along_cases(d, 0, SD_PV_BASE + SD_PV_H_MAX, 0, 0, o[1]);
    along_cases(d, 0, SD_PV_FZ_MIN, 0, 1, w[2]);
    along_cases(d, 0, SD_PV_BASE + SD_PV_FZ_MIN, 0, 1, o[2]);
    for (int i = 0; i < np; ++i) {
        w[2][i] /= 1e3;
        o[2][i] /= 1e3;
    }
    static const char* const pl[3] = {"exceedance events per case", "largest H [m]",
                                      "largest -Fz deck [kN]"};
    plot_bridge_bars(pdir, "bridge_pontoons",
                     "Along the bridge: freeboard exceedance per pontoon (over all cases)",
                     "pontoon", np, sp, 3, pl, (const double* const*)w, (const double* const*)o);
    double *ss = buf + 7 * np, *gw[2] = {ss + ns, ss + 2 * ns}, *go[2] = {ss + 3 * ns, ss + 4 * ns};
    along_s(d, 1, ss);
    along_cases(d, 1, SD_SV_ABSMAX + 2, 0, 0, gw[0]);
    along_cases(d, 1, SD_SV_BASE + 2, 0, 0, go[0]);
    along_cases(d, 1, SD_SV_ABSMAX + 3, 0, 0, gw[1]);
    along_cases(d, 1, SD_SV_BASE + 3, 0, 0, go[1]);
    for (int i = 0; i < ns; ++i) {
        gw[0][i] /= 1e6;
        go[0][i] /= 1e6;
        gw[1][i] /= 1e6;
        go[1][i] /= 1e6;
    }
    static const char* const gl[2] = {"largest |My| [MN m]", "largest |Mz| [MN m]"};
    plot_bridge_bars(pdir, "bridge_girder",
                     "Along the bridge: girder moments per station (over all cases)", "station", ns,
                     ss, 2, gl, (const double* const*)gw, (const double* const*)go);
    free(buf);
}

/* Most groups in a bar chart of the fractiles (more make the labels unreadable). */
#define BARS_MAX 40

void plot_sweep(const SweepData* d, const fbSweep* sweep, const char* dir) {
    char pdir[2048], title[512];
    (void)sweep; /* the figures come from what the cases wrote */
    snprintf(pdir, sizeof pdir, "%s/plots", dir);
    if (!plot_available()) {
        printf("  note: gnuplot was not found; no figures (install gnuplot-nox)\n");
        return;
    }
    if (sd_make_dirs(pdir) != 0) {
        return;
    }
    plot_batch_begin(pdir);

    /* The case with the largest exceedance: its window, kept by the case as it ran. */
    long best = -1;
    double hmax = -INFINITY;
    int h = sd_channel_var(11, 1, 0);
    for (long c = 0; c < d->cases && !d->bridge; ++c) {
        if (d->status[c] == SD_FINISHED && d->var[h][c] > hmax) {
            hmax = d->var[h][c];
            best = c;
        }
    }
    if (best >= 0) {
        double t = d->var[SD_EV_H_MAX_T][best];
        if (!isfinite(t)) {
            t = d->var[SD_EV_CLEARANCE_MIN_T][best];
        }
        /* The window each case kept around its largest event while it ran. */
        if (copy_case_window(dir, d->name[best], pdir) == 0) {
            snprintf(title, sizeof title,
                     "case %s: the largest freeboard exceedance, H = %.3f m at "
                     "t = %.2f s",
                     d->name[best], hmax, t);
            plot_time_window(pdir, "window", "window.csv", t, 30.0, title,
                             case_freeboard(dir, d->name[best]));
        }
    }

    /* Gumbel probability plots, and bars of the fractiles per group. */
    static const int gq[] = {0, 1, 3, 4};
    for (size_t i = 0; i < sizeof gq / sizeof gq[0]; ++i) {
        plot_gumbel(d, pdir, gq[i]);
    }
    if (d->bridge) {
        plot_gumbel(d, pdir, 2); /* the girder's |My| */
        plot_sweep_bridge(d, pdir);
        plot_sweep_bridge_window(d, dir, pdir);
    }
    long n = d->groups < BARS_MAX ? d->groups : BARS_MAX;
    const char** labels = malloc((size_t)(n + 1) * sizeof *labels);
    double* with = malloc((size_t)(n + 1) * sizeof *with);
    double* without = malloc((size_t)(n + 1) * sizeof *without);
    for (int q = 0; labels && with && without && q < 2; ++q) {
        const SdQuantity* Q = sd_quantity(d, q == 0 ? 0 : 4);
        for (long g = 0; g < n; ++g) {
            labels[g] = d->group_label[g];
            with[g] = sd_gstats(d, g, q == 0 ? 0 : 4, 0)->v[9];
            without[g] = sd_gstats(d, g, q == 0 ? 0 : 4, 1)->v[9];
        }
        char name[64], ylabel[128];
        snprintf(name, sizeof name, "p90_%s", Q->name);
        if (n < d->groups) {
            snprintf(title, sizeof title,
                     "90 %% fractile of the %s per group (the first %ld of %ld; all in "
                     "statistics.csv)",
                     Q->long_name, n, d->groups);
        } else {
            snprintf(title, sizeof title, "90 %% fractile of the %s per group", Q->long_name);
        }
        snprintf(ylabel, sizeof ylabel, "[%s]", Q->units);
        plot_bars(pdir, name, title, ylabel, (int)n, labels, with, without);
    }
    free(labels);
    free(with);
    free(without);
    plot_batch_start(); /* plot_sweep_wait waits for it */
}

int plot_sweep_wait(void) {
    (void)plot_batch_wait(); /* a figure gnuplot failed on has its log, as before */
    int rc = write_failures > 0 ? -1 : 0;
    write_failures = 0;
    return rc;
}

/* ---- report.html ----------------------------------------------------------------------- */

static void html_text(FILE* f, const char* s) {
    for (; *s; ++s) {
        switch (*s) {
            case '<':
                fputs("&lt;", f);
                break;
            case '>':
                fputs("&gt;", f);
                break;
            case '&':
                fputs("&amp;", f);
                break;
            case '"':
                fputs("&quot;", f);
                break;
            default:
                fputc(*s, f);
        }
    }
}

static void html_number(FILE* f, double v) {
    if (isfinite(v)) {
        fprintf(f, "<td>%.5g</td>", v);
    } else {
        fputs("<td>&ndash;</td>", f);
    }
}

/* An SVG file inline, without its XML prolog. */
static void html_svg(FILE* f, const char* pdir, const char* name, const char* caption) {
    char path[2100];
    snprintf(path, sizeof path, "%s/%s.svg", pdir, name);
    FILE* in = fopen(path, "r");
    if (!in) {
        return;
    }
    fprintf(f, "<figure id=\"fig-%s\">\n", name);
    char line[8192];
    int started = 0;
    while (fgets(line, sizeof line, in)) {
        if (!started) {
            char* p = strstr(line, "<svg");
            if (!p) {
                continue;
            }
            started = 1;
            fputs(p, f);
        } else {
            fputs(line, f);
        }
    }
    fclose(in);
    fprintf(f, "<figcaption>");
    html_text(f, caption);
    fprintf(f, " (script: plots/%s.gp)</figcaption></figure>\n", name);
}

/* A bridge sweep's section along the bridge: the per-pontoon bars and table, the girder's. */
static void report_bridge(FILE* f, const SweepData* d, const char* pdir) {
    int np = d->pontoons;
    double* v = malloc((size_t)(7 * np + 1) * sizeof *v);
    if (!v) {
        return;
    }
    fprintf(f, "<h2>Along the bridge</h2>\n");
    html_svg(f, pdir, "bridge_pontoons",
             "Per pontoon: mean exceedance events per case, largest H and largest downward deck "
             "force over all cases, with and without the water-on-deck loads");
    html_svg(f, pdir, "bridge_girder",
             "Per girder station: largest |My| and |Mz| over all cases, with and without the "
             "water-on-deck loads");
    along_s(d, 0, v);
    along_cases(d, 0, SD_PV_EXCEEDANCE_COUNT, 1, 0, v + np);
    along_cases(d, 0, SD_PV_BASE + SD_PV_EXCEEDANCE_COUNT, 1, 0, v + 2 * np);
    along_cases(d, 0, SD_PV_H_MAX, 0, 0, v + 3 * np);
    along_cases(d, 0, SD_PV_BASE + SD_PV_H_MAX, 0, 0, v + 4 * np);
    along_cases(d, 0, SD_PV_FZ_MIN, 0, 1, v + 5 * np);
    along_cases(d, 0, SD_PV_BASE + SD_PV_FZ_MIN, 0, 1, v + 6 * np);
    fprintf(f, "<table id=\"pontoons\">\n<tr><th>pontoon</th><th>s [m]</th><th>events per "
               "case</th><th>without</th><th>largest H [m]</th><th>without</th><th>largest "
               "-Fz [N]</th><th>without</th></tr>\n");
    for (int p = 0; p < np; ++p) {
        fprintf(f, "<tr><td>%d</td>", p + 1);
        for (int k = 0; k < 7; ++k) {
            html_number(f, v[k * np + p]);
        }
        fprintf(f, "</tr>\n");
    }
    fprintf(f, "</table>\n");
    free(v);
}

int report_write(const SweepData* d, const fbSweep* sweep, const char* sweep_path,
                 const char* dir) {
    char path[2048], pdir[2048], msg[512];
    fbAtomicFile file;
    snprintf(path, sizeof path, "%s/report.html", dir);
    snprintf(pdir, sizeof pdir, "%s/plots", dir);
    if (fb_atomic_open(&file, path, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "freeboard sweep: error: %s\n", msg);
        return -1;
    }
    FILE* f = file.stream;
    long finished = 0, failed = 0;
    for (long c = 0; c < d->cases; ++c) {
        finished += d->status[c] == SD_FINISHED;
        failed += d->status[c] == SD_FAILED;
    }

    /* Head and the summary of the sweep. */
    fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
               "<title>freeboard sweep: ");
    html_text(f, sweep_path);
    fprintf(f, "</title>\n<style>\nbody{font-family:sans-serif;margin:2em;max-width:80em}\n"
               "table{border-collapse:collapse;margin:1em 0;font-size:90%%}\n"
               "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}\n"
               "th{background:#eee}td.l,th.l{text-align:left}\n"
               "figure{margin:1em 0}svg{max-width:100%%;height:auto}\n"
               "pre{background:#f6f6f6;padding:1em;overflow:auto;max-height:30em}\n"
               "</style>\n</head>\n<body>\n<h1>freeboard sweep: ");
    html_text(f, sweep_path);
    fprintf(f,
            "</h1>\n<table id=\"summary\">\n<tr><th class=\"l\">cases</th><td>%ld</td></tr>\n"
            "<tr><th class=\"l\">finished</th><td>%ld</td></tr>\n"
            "<tr><th class=\"l\">failed</th><td>%ld</td></tr>\n"
            "<tr><th class=\"l\">groups of seeds</th><td>%ld</td></tr>\n</table>\n",
            d->cases, finished, failed, d->groups);

    /* The statistics per group. */
    fprintf(f, "<h2>Extreme statistics per group of seeds</h2>\n<p>Maxima of each case over its "
               "recorded time; Gumbel fits by maximum likelihood; the 90 %% fractile with its 90 "
               "%% confidence band (delta method); with and without the water-on-deck loads "
               "(docs/theory.md, Sweeps and extreme statistics).</p>\n"
               "<table id=\"statistics\">\n<tr><th class=\"l\">group</th><th class=\"l\">"
               "quantity</th><th>unit</th><th>n</th><th>mean</th><th>std</th><th>&mu;</th>"
               "<th>&beta;</th><th>p90</th><th>p90 lower</th><th>p90 upper</th>"
               "<th>p90 without</th><th>events/h</th></tr>\n");
    int zeros = 0;
    for (long g = 0; g < d->groups; ++g) {
        for (int q = 0; q < SD_QUANTITIES; ++q) {
            const SdGroupStats* w = sd_gstats(d, g, q, 0);
            const SdGroupStats* o = sd_gstats(d, g, q, 1);
            fprintf(f, "<tr><td class=\"l\">");
            html_text(f, d->group_label[g]);
            int z = sd_mostly_zero(d, g, q, 0);
            zeros |= z;
            fprintf(f, "</td><td class=\"l\">%s%s</td><td>%s</td>", sd_quantity(d, q)->name,
                    z ? " *" : "", sd_quantity(d, q)->units);
            fprintf(f, "<td>%.0f</td>", w->v[0]);
            html_number(f, w->v[1]);
            html_number(f, w->v[2]);
            html_number(f, w->v[5]);
            html_number(f, w->v[7]);
            html_number(f, w->v[9]);
            html_number(f, w->v[10]);
            html_number(f, w->v[11]);
            html_number(f, o->v[9]);
            html_number(f, w->v[13]);
            fprintf(f, "</tr>\n");
        }
    }
    fprintf(f, "</table>\n");
    if (zeros) {
        fprintf(f, "<p id=\"mostly-zero\">*: most of the group's maxima are zero (no exceedance in "
                   "most seeds): its Gumbel fit rests on the few that are not; read it with "
                   "caution (longer runs or more seeds). statistics.csv: zero_maxima, "
                   "mostly_zero.</p>\n");
    }

    /* Figures. */
    fprintf(f, "<h2>Figures</h2>\n");
    html_svg(f, pdir, "window", "The time window around the largest freeboard exceedance");
    html_svg(f, pdir, "gumbel_H_max", "Gumbel probability plot of the largest exceedance H");
    html_svg(f, pdir, "gumbel_Fz_deck", "Gumbel probability plot of the largest deck force");
    html_svg(f, pdir, "gumbel_eta3", "Gumbel probability plot of the largest heave");
    html_svg(f, pdir, "gumbel_eta4", "Gumbel probability plot of the largest roll");
    html_svg(f, pdir, "p90_H_max", "90 % fractiles of H per group");
    html_svg(f, pdir, "p90_eta4", "90 % fractiles of the roll per group");
    if (d->bridge) {
        html_svg(f, pdir, "gumbel_My", "Gumbel probability plot of the largest girder |My|");
        report_bridge(f, d, pdir);
    }

    /* The cases. */
    fprintf(f, "<h2>Cases</h2>\n<table id=\"cases\">\n<tr><th class=\"l\">case</th>");
    for (int i = 0; i < d->coord_count; ++i) {
        fprintf(f, "<th>");
        html_text(f, d->coord[i].key);
        fprintf(f, "</th>");
    }
    fprintf(f, "<th class=\"l\">status</th><th>H max [m]</th><th>Fz max [N]</th>"
               "<th>events</th><th class=\"l\">error</th></tr>\n");
    static const char* const status_names[] = {"finished", "failed", "missing"};
    for (long c = 0; c < d->cases && c < 2000; ++c) {
        fprintf(f, "<tr><td class=\"l\">%s</td>", d->name[c]);
        for (int i = 0; i < d->coord_count; ++i) {
            fprintf(f, "<td>");
            html_text(f, d->coord[i].text[c]);
            fprintf(f, "</td>");
        }
        fprintf(f, "<td class=\"l\">%s</td>", status_names[d->status[c]]);
        html_number(f, sd_case_maximum(d, c, 0, 0));
        html_number(f, sd_case_maximum(d, c, 1, 0));
        html_number(f, d->var[SD_EV_EXCEEDANCE_COUNT][c]);
        fprintf(f, "<td class=\"l\">");
        html_text(f, d->error[c]);
        fprintf(f, "</td></tr>\n");
    }
    fprintf(f, "</table>\n");

    /* The base case as the cases start from it. */
    fprintf(f, "<h2>The base case</h2>\n<p>Every case is this case with its axis values set "
               "(cases.csv).</p>\n<pre id=\"case\">");
    char* text = NULL;
    size_t len = 0;
    FILE* mem = open_memstream(&text, &len);
    if (mem) {
        fb_case_write(mem, fb_sweep_base(sweep), 0);
        fclose(mem);
        html_text(f, text);
        free(text);
    }
    fprintf(f, "</pre>\n</body>\n</html>\n");
    if (fb_atomic_commit(&file, msg, sizeof msg) != FB_OK) {
        fprintf(stderr, "freeboard sweep: error: %s\n", msg);
        return -1;
    }
    return 0;
}
