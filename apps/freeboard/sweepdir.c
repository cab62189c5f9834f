/* The output folder of a sweep: lock, leftovers, case digests (sweepdir.h). */
#define _POSIX_C_SOURCE 200809L
#include "sweepdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "sha256.h"

/* ---- Lock ------------------------------------------------------------------------------ */

int sweepdir_lock(const char* dir, const char* sweep_path, char* msg, size_t msg_size) {
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, SWEEPDIR_LOCK);
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(msg, msg_size, "cannot lock the output directory: cannot open '%s': %s", path,
                 strerror(errno));
        return -1;
    }

    /* The whole file, not waiting: a sweep that holds it is running now. */
    struct flock lk;
    memset(&lk, 0, sizeof lk);
    lk.l_type = F_WRLCK;
    lk.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &lk) != 0) {
        int err = errno;
        char holder[512] = "";
        ssize_t n = err == EACCES || err == EAGAIN ? pread(fd, holder, sizeof holder - 1, 0) : 0;
        holder[n > 0 ? n : 0] = '\0';
        holder[strcspn(holder, "\n")] = '\0';
        if (err == ENOLCK || err == EOPNOTSUPP || err == EINVAL) {
            /* A file system without locks (some network mounts): run, and say so. */
            snprintf(msg, msg_size,
                     "cannot lock '%s' (%s): a second sweep into '%s' would not be stopped", path,
                     strerror(err), dir);
            close(fd);
            return SWEEPDIR_UNLOCKED;
        }
        if (err == EACCES || err == EAGAIN) {
            snprintf(msg, msg_size,
                     "'%s' is in use by another sweep (%s); wait for it to finish or give "
                     "another --out",
                     dir, holder[0] ? holder : "its process holds the lock on " SWEEPDIR_LOCK);
        } else {
            snprintf(msg, msg_size, "cannot lock '%s': %s", path, strerror(err));
        }
        close(fd);
        return -1;
    }

    /* Name the holder: pid, host, start time (UTC) and sweep file. */
    char host[256] = "?", date[32], line[2600];
    gethostname(host, sizeof host - 1);
    host[sizeof host - 1] = '\0';
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    int n = snprintf(line, sizeof line, "pid %ld on %s since %s: freeboard sweep %s\n",
                     (long)getpid(), host, date, sweep_path);
    if (ftruncate(fd, 0) != 0 ||
        pwrite(fd, line, (size_t)(n < (int)sizeof line ? n : (int)sizeof line - 1), 0) < 0) {
        /* Not fatal: the lock holds, only the holder's name is missing. */
    }
    return fd;
}

/* ---- Leftovers ------------------------------------------------------------------------- */

int sweepdir_is_leftover(const char* name) {
    /* The last ".tmp." and what follows it. */
    const char* tmp = NULL;
    for (const char* p = strstr(name, ".tmp."); p; p = strstr(p + 1, ".tmp.")) {
        tmp = p;
    }
    if (!tmp || tmp == name) {
        return 0;
    }
    const char* s = tmp + 5;
    size_t len = strlen(s), digits = strspn(s, "0123456789");
    size_t alnum = strspn(s, "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ");
    return len > 0 && (digits == len || (len == 6 && alnum == 6));
}

/* Removes the leftovers directly in `dir`; with `recurse`, those of its sub-folders too. */
static long clean_folder(const char* dir, int recurse) {
    DIR* d = opendir(dir);
    if (!d) {
        return 0;
    }
    long removed = 0;
    char path[4096];
    for (struct dirent* e; (e = readdir(d)) != NULL;) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(path, &st) != 0) {
            continue;
        }
        if (S_ISREG(st.st_mode) && sweepdir_is_leftover(e->d_name)) {
            removed += unlink(path) == 0;
        } else if (recurse && S_ISDIR(st.st_mode)) {
            removed += clean_folder(path, 0);
        }
    }
    closedir(d);
    return removed;
}

long sweepdir_clean(const char* dir) {
    char path[2048];
    long removed = clean_folder(dir, 0);
    snprintf(path, sizeof path, "%s/plots", dir);
    removed += clean_folder(path, 0);
    snprintf(path, sizeof path, "%s/cases", dir);
    removed += clean_folder(path, 1);
    return removed;
}

/* ---- Digests --------------------------------------------------------------------------- */

const char* sweepdir_reason(SweepdirStale why) {
    static const char* const text[SWEEPDIR_REASONS] = {
        "finished",
        "not finished",
        "summary.json empty, cut or unreadable",
        "no digest.txt (run by an older freeboard)",
        "another freeboard version",
        "the case changed",
        "a file it reads changed",
    };
    return why >= 0 && why < SWEEPDIR_REASONS ? text[why] : "?";
}

/* A file's digest, kept by its path. */
typedef struct FileDigest {
    char* path;
    char hex[65];
} FileDigest;

struct SweepdirFiles {
    FileDigest* items;
    size_t count, capacity;
};

SweepdirFiles* sweepdir_files_create(void) {
    return calloc(1, sizeof(SweepdirFiles));
}

void sweepdir_files_destroy(SweepdirFiles* files) {
    if (!files) {
        return;
    }
    for (size_t i = 0; i < files->count; ++i) {
        free(files->items[i].path);
    }
    free(files->items);
    free(files);
}

/* The SHA-256 of file `path` into hex (from the cache when read before). Returns 0 or errno. */
static int file_digest(SweepdirFiles* files, const char* path, char hex[65]) {
    for (size_t i = 0; i < files->count; ++i) {
        if (strcmp(files->items[i].path, path) == 0) {
            memcpy(hex, files->items[i].hex, 65);
            return 0;
        }
    }
    FILE* f = fopen(path, "rb");
    if (!f) {
        return errno;
    }
    Sha256 c;
    sha256_init(&c);
    unsigned char buf[65536];
    for (size_t n; (n = fread(buf, 1, sizeof buf, f)) > 0;) {
        sha256_update(&c, buf, n);
    }
    int err = ferror(f) ? EIO : 0;
    fclose(f);
    if (err) {
        return err;
    }
    sha256_hex(&c, hex);
    if (files->count == files->capacity) {
        size_t cap = files->capacity ? 2 * files->capacity : 16;
        FileDigest* bigger = realloc(files->items, cap * sizeof *bigger);
        if (!bigger) {
            return 0; /* not cached: read again next time */
        }
        files->items = bigger;
        files->capacity = cap;
    }
    files->items[files->count].path = malloc(strlen(path) + 1);
    if (files->items[files->count].path) {
        strcpy(files->items[files->count].path, path);
        memcpy(files->items[files->count++].hex, hex, 65);
    }
    return 0;
}

/* The digest text being built. */
typedef struct DigestText {
    char* out; /* SWEEPDIR_DIGEST_MAX bytes */
    size_t n;
    int full; /* 1 when it did not fit */
} DigestText;

static void put_line(DigestText* t, const char* a, const char* b, const char* c) {
    int w = snprintf(t->out + t->n, SWEEPDIR_DIGEST_MAX - t->n, "%s %s%s%s\n", a, b,
                     c[0] ? " " : "", c);
    if (w < 0 || (size_t)w >= SWEEPDIR_DIGEST_MAX - t->n) {
        t->full = 1;
        return;
    }
    t->n += (size_t)w;
}

/* A "file" line for one file the case names (`given` as the case gives it). Returns 0 or -1. */
static int put_file(DigestText* t, SweepdirFiles* files, const char* case_path, const char* key,
                    const char* given, char* msg, size_t msg_size) {
    char path[2048], hex[65];
    if (fb_case_file_path(case_path, given, path, sizeof path, msg, msg_size) != FB_OK) {
        return -1;
    }
    int err = file_digest(files, path, hex);
    if (err) {
        snprintf(msg, msg_size, "%s: cannot read '%s': %s", key, path, strerror(err));
        return -1;
    }
    put_line(t, "file", hex, given);
    return 0;
}

static int compare_names(const void* a, const void* b) {
    return strcmp(*(char* const*)a, *(char* const*)b);
}

/* "file" lines for every file of a WAMIT prefix (PREFIX.*), in name order. Returns 0 or -1. */
static int put_prefix(DigestText* t, SweepdirFiles* files, const char* case_path,
                      const char* prefix, char* msg, size_t msg_size) {
    char full[2048], folder[2048];
    if (fb_case_file_path(case_path, prefix, full, sizeof full, msg, msg_size) != FB_OK) {
        return -1;
    }
    const char* slash = strrchr(full, '/');
    const char* base = slash ? slash + 1 : full;
    snprintf(folder, sizeof folder, "%.*s", slash ? (int)(slash - full) : 1, slash ? full : ".");
    DIR* d = opendir(folder[0] ? folder : "/");
    if (!d) {
        snprintf(msg, msg_size, "hydro.wamit: cannot read the folder '%s': %s", folder,
                 strerror(errno));
        return -1;
    }
    char** names = NULL;
    size_t count = 0, len = strlen(base);
    int rc = 0;
    for (struct dirent* e; rc == 0 && (e = readdir(d)) != NULL;) {
        if (strncmp(e->d_name, base, len) != 0 || e->d_name[len] != '.' ||
            sweepdir_is_leftover(e->d_name)) {
            continue;
        }
        char** bigger = realloc(names, (count + 1) * sizeof *names);
        names = bigger ? bigger : names;
        char* name = bigger ? malloc(strlen(e->d_name) + 1) : NULL;
        if (!name) {
            snprintf(msg, msg_size, "out of memory");
            rc = -1;
            break;
        }
        strcpy(name, e->d_name);
        names[count++] = name;
    }
    closedir(d);
    if (names) {
        qsort(names, count, sizeof *names, compare_names);
    }
    for (size_t i = 0; i < count; ++i) {
        char given[2048];
        snprintf(given, sizeof given, "%s%s", prefix, names[i] + len);
        rc = rc == 0 ? put_file(t, files, case_path, "hydro.wamit", given, msg, msg_size) : rc;
        free(names[i]);
    }
    free(names);
    return rc;
}

int sweepdir_digest(const fbCaseDef* def, const char* case_path, SweepdirFiles* files, char* out,
                    char* msg, size_t msg_size) {
    DigestText t = {out, 0, 0};
    out[0] = '\0';

    /* freeboard's version. */
    put_line(&t, "freeboard", FB_VERSION_STRING, "");

    /* The case, every key written out. */
    char* text = NULL;
    size_t length = 0;
    FILE* f = open_memstream(&text, &length);
    if (!f) {
        snprintf(msg, msg_size, "out of memory");
        return -1;
    }
    fb_case_write(f, def, 0);
    if (fclose(f) != 0 || !text) {
        free(text);
        snprintf(msg, msg_size, "out of memory");
        return -1;
    }
    Sha256 c;
    char hex[65];
    sha256_init(&c);
    sha256_update(&c, text, length);
    sha256_hex(&c, hex);
    free(text);
    put_line(&t, "case", hex, "");

    /* The files it reads. */
    int rc = 0;
    if (def->body.coefficients_path[0]) {
        rc = put_file(&t, files, case_path, "hydro.coefficients", def->body.coefficients_path, msg,
                      msg_size);
    }
    if (rc == 0 && def->body.wamit_prefix[0]) {
        rc = put_prefix(&t, files, case_path, def->body.wamit_prefix, msg, msg_size);
    }
    const fbWaveDef* w = &def->waves;
    int seas = w->sea.spectrum == FB_SPECTRUM_SUM ? w->component_count : 0;
    for (int k = -1; rc == 0 && k < seas; ++k) {
        const fbSeaStateDef* sea = k < 0 ? &w->sea : &w->components[k];
        if (sea->spectrum == FB_SPECTRUM_TABLE && sea->spectrum_file[0]) {
            rc = put_file(&t, files, case_path, "waves.spectrum_file", sea->spectrum_file, msg,
                          msg_size);
        }
    }
    if (rc != 0) {
        return -1;
    }

    /* The digest of all the lines above. */
    sha256_init(&c);
    sha256_update(&c, out, t.n);
    sha256_hex(&c, hex);
    put_line(&t, "digest", hex, "");
    if (t.full) {
        snprintf(msg, msg_size, "the digest of the case's inputs is longer than %d bytes",
                 SWEEPDIR_DIGEST_MAX);
        return -1;
    }
    return 0;
}

/* Reads a whole small file (at most `cap` - 1 bytes) into buf; returns its length, -1 if absent
 * or longer. */
static long read_small(const char* path, char* buf, size_t cap) {
    FILE* f = fopen(path, "rb");
    if (!f) {
        return -1;
    }
    size_t n = fread(buf, 1, cap - 1, f);
    int more = fgetc(f) != EOF, bad = ferror(f);
    fclose(f);
    if (more || bad) {
        return -1;
    }
    buf[n] = '\0';
    return (long)n;
}

/* The line of `text` that starts with `word` and a space (up to its end), or "". */
static void line_of(const char* text, const char* word, char* out, size_t size) {
    size_t w = strlen(word);
    for (const char* p = text; p && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL) {
        if (strncmp(p, word, w) == 0 && p[w] == ' ') {
            snprintf(out, size, "%.*s", (int)strcspn(p, "\n"), p);
            return;
        }
    }
    out[0] = '\0';
}

/* 1 when `path` holds a complete summary (a bridge's when `bridge`). */
static int summary_complete(const char* path, int bridge) {
    FILE* f = fopen(path, "rb");
    if (!f) {
        return 0;
    }
    char* text = NULL;
    size_t len = 0, cap = 0;
    int ok = 1;
    for (;;) {
        if (len + 65536 + 1 > cap) {
            char* bigger = realloc(text, cap = 2 * cap + 65536 + 1);
            if (!bigger) {
                ok = 0;
                break;
            }
            text = bigger;
        }
        size_t got = fread(text + len, 1, cap - len - 1, f);
        len += got;
        if (got == 0) {
            break;
        }
    }
    ok = ok && !ferror(f) && len > 0;
    fclose(f);
    char msg[256];
    if (ok) {
        /* The one reader, and the kind the sweep's cases are. */
        fbRunnerSummary* s = NULL;
        ok = fb_runner_summary_read(text, len, path, &s, msg, sizeof msg) == FB_OK &&
             (s->pontoon == NULL) == (bridge != 0);
        fb_runner_summary_destroy(s);
    }
    free(text);
    return ok;
}

SweepdirStale sweepdir_check(const char* cdir, int bridge, const char* digest) {
    char path[2048];
    struct stat st;
    snprintf(path, sizeof path, "%s/summary.json", cdir);
    if (stat(path, &st) != 0) {
        return SWEEPDIR_NEW;
    }
    if (!summary_complete(path, bridge)) {
        return SWEEPDIR_BROKEN;
    }
    snprintf(path, sizeof path, "%s/baseline.json", cdir);
    if (!bridge && !summary_complete(path, 0)) {
        return SWEEPDIR_BROKEN;
    }

    /* The digest recorded against this run's. */
    static char recorded[SWEEPDIR_DIGEST_MAX];
    snprintf(path, sizeof path, "%s/%s", cdir, SWEEPDIR_DIGEST);
    if (read_small(path, recorded, sizeof recorded) < 0) {
        return SWEEPDIR_NO_DIGEST;
    }
    if (strcmp(recorded, digest) == 0) {
        return SWEEPDIR_OK;
    }
    char a[512], b[512];
    line_of(recorded, "freeboard", a, sizeof a);
    line_of(digest, "freeboard", b, sizeof b);
    if (strcmp(a, b) != 0) {
        return SWEEPDIR_VERSION;
    }
    line_of(recorded, "case", a, sizeof a);
    line_of(digest, "case", b, sizeof b);
    return strcmp(a, b) != 0 ? SWEEPDIR_CASE : SWEEPDIR_FILES;
}
