/* The folder of the data shipped with the library (data/hydro, installed to
 * DATADIR/freeboard) and the paths a case names (case.h: fb_data_dir, fb_case_file_path).
 *
 * The folder is, in this order: $FREEBOARD_DATA_DIR; beside the library (or the program linked
 * with it statically) as installed, LIBDIR/<FB_LIB_TO_DATA> or ../share/freeboard; the source
 * tree's data/ (an uninstalled build); the install prefix's DATADIR/freeboard. The first that
 * holds hydro/ is taken, so an installed library, the command-line tool and Python over the
 * library all read one copy.
 */
#define _GNU_SOURCE /* dladdr */
#include <freeboard/case.h>
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#if defined(__unix__) || defined(__APPLE__)
#include <dlfcn.h>
#define FB_HAVE_DLADDR 1
#endif

#ifndef FB_SOURCE_DATA_DIR
#define FB_SOURCE_DATA_DIR ""
#endif
#ifndef FB_INSTALL_DATA_DIR
#define FB_INSTALL_DATA_DIR ""
#endif
#ifndef FB_LIB_TO_DATA
#define FB_LIB_TO_DATA "../share/freeboard"
#endif

/* The prefix of a case path that names a file in the data folder. */
#define DATA_SCHEME "data:"

/* Whether `dir` holds a folder hydro/. */
static int holds_hydro(const char* dir) {
    char path[4096];
    struct stat st;
    int n = snprintf(path, sizeof path, "%s/hydro", dir);
    return dir[0] != '\0' && n > 0 && (size_t)n < sizeof path && stat(path, &st) == 0 &&
           S_ISDIR(st.st_mode);
}

/* Copies `dir` into out when it holds hydro/; returns 1 then. */
static int take(const char* dir, char* out, size_t size) {
    if (!holds_hydro(dir) || strlen(dir) >= size) {
        return 0;
    }
    snprintf(out, size, "%s", dir);
    return 1;
}

/* An object of the library's, whose address names the file the library was loaded from. */
static const char library_anchor = 0;

/* The data folder beside the file of the library's own code, tried with `rel` from its folder. */
static int beside_library(const char* rel, char* out, size_t size) {
#ifdef FB_HAVE_DLADDR
    Dl_info info;
    if (dladdr(&library_anchor, &info) == 0 || info.dli_fname == NULL) {
        return 0;
    }
    const char* slash = strrchr(info.dli_fname, '/');
    char dir[4096];
    int n = slash ? snprintf(dir, sizeof dir, "%.*s/%s", (int)(slash - info.dli_fname),
                             info.dli_fname, rel)
                  : snprintf(dir, sizeof dir, "%s", rel);
    return n > 0 && (size_t)n < sizeof dir && take(dir, out, size);
#else
    (void)rel;
    (void)out;
    (void)size;
    return 0;
#endif
}

fbStatus fb_data_dir(char* out, size_t size, char* msg, size_t msg_size) {
    const char* env = getenv("FREEBOARD_DATA_DIR");
    if (env != NULL && env[0] != '\0') {
        if (take(env, out, size)) {
            return FB_OK;
        }
        return fb_fail(FB_ERR_IO, msg, msg_size,
                       "FREEBOARD_DATA_DIR '%s' holds no folder hydro/ (the data installed with "
                       "freeboard, DATADIR/freeboard)",
                       env);
    }
    if (beside_library(FB_LIB_TO_DATA, out, size) ||
        beside_library("../share/freeboard", out, size) || take(FB_SOURCE_DATA_DIR, out, size) ||
        take(FB_INSTALL_DATA_DIR, out, size)) {
        return FB_OK;
    }
    return fb_fail(FB_ERR_IO, msg, msg_size,
                   "cannot find freeboard's data folder (hydro/ beside the library, in '%s' or "
                   "in '%s'): install freeboard or set FREEBOARD_DATA_DIR",
                   FB_INSTALL_DATA_DIR, FB_SOURCE_DATA_DIR);
}

int fb_case_path_is_data(const char* given) {
    return given != NULL && strncmp(given, DATA_SCHEME, strlen(DATA_SCHEME)) == 0;
}

fbStatus fb_case_file_path(const char* case_path, const char* given, char* out, size_t size,
                           char* msg, size_t msg_size) {
    int n;
    if (fb_case_path_is_data(given)) {
        char dir[4096];
        fbStatus st = fb_data_dir(dir, sizeof dir, msg, msg_size);
        if (st != FB_OK) {
            return st;
        }
        n = snprintf(out, size, "%s/%s", dir, given + strlen(DATA_SCHEME));
    } else {
        const char* slash = case_path ? strrchr(case_path, '/') : NULL;
        n = given[0] == '/' || !slash
                ? snprintf(out, size, "%s", given)
                : snprintf(out, size, "%.*s/%s", (int)(slash - case_path), case_path, given);
    }
    if (n < 0 || (size_t)n >= size) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size, "the path of '%s' is longer than %zu bytes",
                       given, size - 1);
    }
    return FB_OK;
}

fbStatus fb_case_wamit_check(const fbCaseDef* def, char* msg, size_t msg_size) {
    fbPontoonDef p0 = fb_pontoon_def_default();
    const fbPontoonDef* p = &def->pontoon;
    if (strcmp(def->body.wamit_prefix, FB_DEFAULT_WAMIT) == 0 &&
        (p->shape != p0.shape || p->length != p0.length || p->beam != p0.beam ||
         p->draft != p0.draft)) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "hydro.wamit: the default, %s, holds the hydrodynamics of the default "
                       "pontoon (circtangle %.1f x %.1f m, draft %.1f m), not of this one: give "
                       "hydro.wamit for this pontoon, or hydro.wamit: none for the constant "
                       "hydro.added_mass and hydro.damping",
                       FB_DEFAULT_WAMIT, p0.length, p0.beam, p0.draft);
    }
    return FB_OK;
}
