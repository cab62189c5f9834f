/* Coefficient files and case lists (YAML through the private tree of yamltree.h).
 *
 * Both readers walk the tree once, checking every key against a fixed list so that a misspelt
 * key is an error with its line and column rather than a silent default.
 */
#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/coefficients.h>
#include "internal.h"

#include "textfile.h"
#include "yamltree.h"

/* Where messages go and the file they name. */
typedef struct Ctx {
    const char* name;
    char* msg;
    size_t msg_size;
} Ctx;

/* Writes "name:line:column: key: sentence" for `node` and returns `status`. */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static fbStatus
fail(const Ctx* c, fbStatus status, const fbYamlNode* node, const char* key, const char* fmt, ...) {
    if (c->msg == NULL || c->msg_size == 0) {
        return status;
    }
    int used = node != NULL
                   ? snprintf(c->msg, c->msg_size, "%s:%d:%d: ", c->name, node->line, node->column)
                   : snprintf(c->msg, c->msg_size, "%s: ", c->name);
    if (used >= 0 && (size_t)used < c->msg_size && key != NULL) {
        int more = snprintf(c->msg + used, c->msg_size - (size_t)used, "%s: ", key);
        used = more >= 0 ? used + more : used;
    }
    if (used >= 0 && (size_t)used < c->msg_size) {
        va_list args;
        va_start(args, fmt);
        vsnprintf(c->msg + used, c->msg_size - (size_t)used, fmt, args);
        va_end(args);
    }
    return status;
}

/* Reads a whole file into a new zero-terminated buffer. */
static fbStatus read_file(const char* path, char** text, size_t* length, char* msg,
                          size_t msg_size) {
    return fb_text_read_file(path, text, length, NULL, msg, msg_size);
}

/* A number, or NAN for null when `nullable`. */
static fbStatus get_number(const Ctx* c, const fbYamlNode* node, const char* key, int nullable,
                           double* value) {
    if (nullable && fb_yaml_is_null(node)) {
        *value = NAN;
        return FB_OK;
    }
    if (fb_yaml_double(node, value) != FB_OK) {
        char got[64];
        return fail(c, FB_ERR_PARSE, node, key, "expected a number%s, got %s",
                    nullable ? " or null" : "", fb_yaml_describe(node, got, sizeof got));
    }
    return FB_OK;
}

/* A range: one number (min = max) or [min, max], min <= max; null for NAN when nullable. */
static fbStatus get_range(const Ctx* c, const fbYamlNode* node, const char* key, int nullable,
                          double* lo, double* hi) {
    if (node->kind != FB_YAML_SEQUENCE) {
        fbStatus st = get_number(c, node, key, nullable, lo);
        *hi = *lo;
        return st;
    }
    if (node->count != 2) {
        return fail(c, FB_ERR_PARSE, node, key, "expected [min, max], got %zu items", node->count);
    }
    fbStatus st = get_number(c, fb_yaml_item(node, 0), key, nullable, lo);
    if (st == FB_OK) {
        st = get_number(c, fb_yaml_item(node, 1), key, nullable, hi);
    }
    if (st == FB_OK && *hi < *lo) {
        return fail(c, FB_ERR_INVALID, node, key, "the range [%g, %g] runs backwards", *lo, *hi);
    }
    return st;
}

/* Finds `key` among `names`, or reports it as unknown. */
static fbStatus check_key(const Ctx* c, const fbYamlNode* key, const char* const* names,
                          size_t count, const char* where) {
    const char* k = fb_yaml_string(key);
    for (size_t i = 0; k != NULL && i < count; i++) {
        if (strcmp(k, names[i]) == 0) {
            return FB_OK;
        }
    }
    if (k == NULL) {
        char got[64];
        return fail(c, FB_ERR_PARSE, key, NULL, "a key must be text, got %s in %s",
                    fb_yaml_describe(key, got, sizeof got), where);
    }
    return fail(c, FB_ERR_PARSE, key, NULL, "unknown key '%.40s' in %s", k, where);
}

/* ---- Coefficient files ---------------------------------------------------------------------- */

static const char* const TOP_KEYS[] = {"format", "source",     "density",
                                       "long",   "transverse", "vertical"};
static const char* const ENTRY_KEYS[] = {
    "period", "kc", "added_mass", "linear_damping", "quadratic_damping", "cd", "area", "cases"};

/* Reads one entry mapping. */
static fbStatus read_entry(const Ctx* c, const fbYamlNode* node, fbDirection dir,
                           fbCoefficientEntry* e) {
    if (node->kind != FB_YAML_MAPPING) {
        char got[64];
        return fail(c, FB_ERR_PARSE, node, fb_direction_name(dir),
                    "expected a mapping (period, added_mass, ...), got %s",
                    fb_yaml_describe(node, got, sizeof got));
    }
    memset(e, 0, sizeof *e);
    e->direction = dir;
    e->kc_min = e->kc_max = NAN;
    e->cd = e->area = NAN;
    int have_period = 0, have_a = 0, have_b = 0;
    fbStatus st = FB_OK;
    for (size_t i = 0; i < node->count && st == FB_OK; i++) {
        const fbYamlNode* k = fb_yaml_key(node, i);
        const fbYamlNode* v = fb_yaml_value(node, i);
        st = check_key(c, k, ENTRY_KEYS, sizeof ENTRY_KEYS / sizeof *ENTRY_KEYS, "an entry");
        const char* key = fb_yaml_string(k);
        if (st != FB_OK) {
            break;
        }
        if (strcmp(key, "period") == 0) {
            st = get_range(c, v, key, 0, &e->period_min, &e->period_max);
            if (st == FB_OK && !(e->period_min > 0.0)) {
                st = fail(c, FB_ERR_INVALID, v, key, "periods must be positive");
            }
            have_period = 1;
        } else if (strcmp(key, "kc") == 0) {
            st = get_range(c, v, key, 1, &e->kc_min, &e->kc_max);
        } else if (strcmp(key, "added_mass") == 0) {
            st = get_number(c, v, key, 0, &e->added_mass);
            have_a = 1;
        } else if (strcmp(key, "linear_damping") == 0) {
            st = get_number(c, v, key, 0, &e->linear_damping);
            have_b = 1;
        } else if (strcmp(key, "quadratic_damping") == 0) {
            st = get_number(c, v, key, 0, &e->quadratic_damping);
            if (st == FB_OK && e->quadratic_damping < 0.0) {
                st = fail(c, FB_ERR_INVALID, v, key, "must not be negative");
            }
        } else if (strcmp(key, "cd") == 0) {
            st = get_number(c, v, key, 1, &e->cd);
        } else if (strcmp(key, "area") == 0) {
            st = get_number(c, v, key, 1, &e->area);
        } else {
            st = fb_yaml_int(v, &e->cases) == FB_OK && e->cases >= 0
                     ? FB_OK
                     : fail(c, FB_ERR_PARSE, v, key, "expected a count");
        }
    }
    if (st == FB_OK && (!have_period || !have_a || !have_b)) {
        st = fail(c, FB_ERR_PARSE, node, fb_direction_name(dir),
                  "an entry needs period, added_mass and linear_damping");
    }
    return st;
}

/* Reads the tree of a coefficient file. */
static fbStatus read_coefficients(const Ctx* c, const fbYamlNode* root, fbCoefficients* set) {
    if (root == NULL || root->kind != FB_YAML_MAPPING) {
        return fail(c, FB_ERR_PARSE, root, NULL,
                    "a coefficient file is a mapping (format, "
                    "density, long, transverse, vertical)");
    }

    /* Count the entries first, to allocate once. */
    size_t total = 0;
    for (size_t i = 0; i < root->count; i++) {
        const fbYamlNode* v = fb_yaml_value(root, i);
        fbDirection d;
        if (fb_direction_parse(fb_yaml_string(fb_yaml_key(root, i)), &d) == FB_OK &&
            v->kind == FB_YAML_SEQUENCE) {
            total += v->count;
        }
    }
    set->entries = calloc(total > 0 ? total : 1, sizeof *set->entries);
    if (set->entries == NULL) {
        return fail(c, FB_ERR_NOMEM, NULL, NULL, "out of memory");
    }

    /* Keys. */
    int have_format = 0;
    set->density = 1025.0;
    for (size_t i = 0; i < root->count; i++) {
        const fbYamlNode* k = fb_yaml_key(root, i);
        const fbYamlNode* v = fb_yaml_value(root, i);
        fbStatus st =
            check_key(c, k, TOP_KEYS, sizeof TOP_KEYS / sizeof *TOP_KEYS, "a coefficient file");
        if (st != FB_OK) {
            return st;
        }
        const char* key = fb_yaml_string(k);
        fbDirection d;
        if (strcmp(key, "format") == 0) {
            const char* s = fb_yaml_string(v);
            if (s == NULL || strcmp(s, "freeboard-coefficients 1") != 0) {
                return fail(c, FB_ERR_PARSE, v, key, "expected 'freeboard-coefficients 1'");
            }
            have_format = 1;
        } else if (strcmp(key, "source") == 0) {
            const char* s = fb_yaml_string(v);
            snprintf(set->source, sizeof set->source, "%s", s != NULL ? s : "");
        } else if (strcmp(key, "density") == 0) {
            st = get_number(c, v, key, 0, &set->density);
            if (st == FB_OK && !(set->density > 0.0)) {
                st = fail(c, FB_ERR_INVALID, v, key, "must be positive");
            }
        } else if (fb_direction_parse(key, &d) == FB_OK) {
            if (v->kind != FB_YAML_SEQUENCE) {
                if (fb_yaml_is_null(v)) {
                    continue;
                }
                char got[64];
                return fail(c, FB_ERR_PARSE, v, key, "expected a list of entries, got %s",
                            fb_yaml_describe(v, got, sizeof got));
            }
            for (size_t j = 0; j < v->count && st == FB_OK; j++) {
                st = read_entry(c, fb_yaml_item(v, j), d, &set->entries[set->count]);
                set->count += st == FB_OK;
            }
        }
        if (st != FB_OK) {
            return st;
        }
    }
    if (!have_format) {
        return fail(c, FB_ERR_PARSE, root, NULL,
                    "no 'format: freeboard-coefficients 1' (is this a coefficient file?)");
    }
    return FB_OK;
}

fbStatus fb_coefficients_parse(const char* text, size_t length, const char* name,
                               fbCoefficients** out, char* msg, size_t msg_size) {
    assert(out != NULL);
    *out = NULL;
    Ctx c = {name != NULL ? name : "coefficients", msg, msg_size};
    fbYamlNode* root = NULL;
    fbStatus st = fb_yaml_parse_unique(text, length, c.name, &root, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbCoefficients* set = calloc(1, sizeof *set);
    if (set == NULL) {
        fb_yaml_free(root);
        return fail(&c, FB_ERR_NOMEM, NULL, NULL, "out of memory");
    }
    st = read_coefficients(&c, root, set);
    fb_yaml_free(root);
    if (st != FB_OK) {
        fb_coefficients_destroy(set);
        return st;
    }
    *out = set;
    return FB_OK;
}

fbStatus fb_coefficients_read(const char* path, fbCoefficients** out, char* msg, size_t msg_size) {
    assert(path != NULL && out != NULL);
    *out = NULL;
    char* text = NULL;
    size_t length = 0;
    fbStatus st = read_file(path, &text, &length, msg, msg_size);
    if (st == FB_OK) {
        st = fb_coefficients_parse(text, length, path, out, msg, msg_size);
    }
    free(text);
    return st;
}

/* Writes a number that reads back exactly, or null for NAN. */
static void put_number(FILE* s, double v) {
    if (isnan(v)) {
        fputs("null", s);
    } else {
        fprintf(s, "%.17g", v);
    }
}

/* Writes a [min, max] range. */
static void put_range(FILE* s, double lo, double hi) {
    fputc('[', s);
    put_number(s, lo);
    fputs(", ", s);
    put_number(s, hi);
    fputc(']', s);
}

fbStatus fb_coefficients_write(FILE* stream, const fbCoefficients* set) {
    assert(stream != NULL && set != NULL);

    /* What the file is. */
    fputs("# freeboard hydrodynamic coefficients (SI units). A case uses them with\n"
          "#   hydro:\n#     coefficients: THIS_FILE\n"
          "# Damping force of an entry: F = -B1 u - Bq |u| u (u the body's velocity relative to\n"
          "# the water); at velocity amplitude V its equivalent linear damping is\n"
          "# B1 + 8 / (3 pi) Bq V. Each entry holds for its range of periods and KC.\n",
          stream);
    fputs("format: freeboard-coefficients 1\n", stream);
    fputs("source: ", stream);
    fb_json_string(stream, set->source); /* escaped: it reads back as it was */
    fputs("\ndensity: ", stream);
    put_number(stream, set->density);
    fputs("  # kg/m^3, of cd\n", stream);

    /* Entries by direction. */
    for (int d = 0; d < 3; d++) {
        int any = 0;
        for (int i = 0; i < set->count; i++) {
            any += (int)set->entries[i].direction == d;
        }
        fprintf(stream, "%s:%s\n", fb_direction_name((fbDirection)d), any ? "" : " []");
        for (int i = 0; i < set->count; i++) {
            const fbCoefficientEntry* e = &set->entries[i];
            if ((int)e->direction != d) {
                continue;
            }
            fputs("  - period: ", stream);
            put_range(stream, e->period_min, e->period_max);
            fputs("  # s, periods it holds for\n    kc: ", stream);
            put_range(stream, e->kc_min, e->kc_max);
            fputs("  # -, KC range\n    added_mass: ", stream);
            put_number(stream, e->added_mass);
            fputs("  # kg\n    linear_damping: ", stream);
            put_number(stream, e->linear_damping);
            fputs("  # N s/m, B1\n    quadratic_damping: ", stream);
            put_number(stream, e->quadratic_damping);
            fputs("  # N s^2/m^2, Bq = 1/2 rho cd area\n    cd: ", stream);
            put_number(stream, e->cd);
            fputs("  # -, equivalent drag coefficient\n    area: ", stream);
            put_number(stream, e->area);
            fprintf(stream, "  # m^2, projected area of cd\n    cases: %d\n", e->cases);
        }
    }
    return ferror(stream) ? FB_ERR_IO : FB_OK;
}

/* ---- Case lists ----------------------------------------------------------------------------- */

/* Keys a case may have; all but name and force may also be given at the top as defaults. */
static const char* const CASE_KEYS[] = {"name",      "force",          "column",   "part",
                                        "component", "period",         "velocity", "kc",
                                        "length",    "displaced_mass", "ramp",     "time_shift",
                                        "harmonics", "oscillating",    "current"};
static const char* const LIST_KEYS[] = {
    "density",   "projected_area", "direction", "cases",       "column", "part",
    "component", "period",         "velocity",  "kc",          "length", "displaced_mass",
    "ramp",      "time_shift",     "harmonics", "oscillating", "current"};

/* Frees what one case owns. */
static void case_free(fbHarmonicCase* hc) {
    for (int i = 0; i < hc->force_count; i++) {
        free(hc->force[i]);
    }
    free(hc->force);
    free(hc->column);
    hc->force = NULL;
    hc->column = NULL;
    hc->force_count = 0;
}

/* base_dir/path, or path when absolute or without a base. */
static char* join_path(const char* base_dir, const char* path) {
    size_t lb = base_dir != NULL ? strlen(base_dir) : 0;
    int absolute = path[0] == '/';
    size_t n = (absolute || lb == 0 ? 0 : lb + 1) + strlen(path) + 1;
    char* out = malloc(n);
    if (out != NULL) {
        if (absolute || lb == 0) {
            snprintf(out, n, "%s", path);
        } else {
            snprintf(out, n, "%s/%s", base_dir, path);
        }
    }
    return out;
}

/* Applies one key of a case (or a top-level default) to `hc`. */
static fbStatus case_key(const Ctx* c, const char* key, const fbYamlNode* v, const char* base_dir,
                         fbHarmonicCase* hc) {
    char got[64];
    fbHarmonicDef* m = &hc->motion;
    if (strcmp(key, "name") == 0) {
        const char* s = fb_yaml_string(v);
        if (s == NULL || *s == '\0' || strlen(s) >= sizeof hc->name) {
            return fail(c, FB_ERR_PARSE, v, key, "expected a name of 1 to %zu characters",
                        sizeof hc->name - 1);
        }
        snprintf(hc->name, sizeof hc->name, "%s", s);
        return FB_OK;
    }
    if (strcmp(key, "force") == 0) {
        size_t n = v->kind == FB_YAML_SEQUENCE ? v->count : 1;
        if (n == 0 || n > 64) {
            return fail(c, FB_ERR_PARSE, v, key, "expected a file or a list of 1 to 64 files");
        }
        case_free(hc);
        hc->force = calloc(n, sizeof *hc->force);
        if (hc->force == NULL) {
            return fail(c, FB_ERR_NOMEM, v, key, "out of memory");
        }
        for (size_t i = 0; i < n; i++) {
            const fbYamlNode* item = v->kind == FB_YAML_SEQUENCE ? fb_yaml_item(v, i) : v;
            const char* s = fb_yaml_string(item);
            if (s == NULL || *s == '\0') {
                return fail(c, FB_ERR_PARSE, item, key, "expected a file name, got %s",
                            fb_yaml_describe(item, got, sizeof got));
            }
            hc->force[i] = join_path(base_dir, s);
            if (hc->force[i] == NULL) {
                return fail(c, FB_ERR_NOMEM, v, key, "out of memory");
            }
            hc->force_count++;
        }
        return FB_OK;
    }
    if (strcmp(key, "column") == 0) {
        const char* s = fb_yaml_string(v);
        if (s == NULL || *s == '\0') {
            return fail(c, FB_ERR_PARSE, v, key, "expected a column name");
        }
        free(hc->column);
        hc->column = malloc(strlen(s) + 1);
        if (hc->column == NULL) {
            return fail(c, FB_ERR_NOMEM, v, key, "out of memory");
        }
        memcpy(hc->column, s, strlen(s) + 1);
        return FB_OK;
    }
    if (strcmp(key, "part") == 0) {
        return fb_forces_part_parse(fb_yaml_string(v), &hc->select.part) == FB_OK
                   ? FB_OK
                   : fail(c, FB_ERR_PARSE, v, key, "expected total, pressure or viscous, got %s",
                          fb_yaml_describe(v, got, sizeof got));
    }
    if (strcmp(key, "component") == 0) {
        return fb_forces_component_parse(fb_yaml_string(v), &hc->select.component) == FB_OK
                   ? FB_OK
                   : fail(c, FB_ERR_PARSE, v, key, "expected x, y or z, got %s",
                          fb_yaml_describe(v, got, sizeof got));
    }
    if (strcmp(key, "oscillating") == 0) {
        const char* s = fb_yaml_string(v);
        if (s != NULL && strcmp(s, "fluid") == 0) {
            m->oscillating = FB_OSCILLATING_FLUID;
        } else if (s != NULL && strcmp(s, "body") == 0) {
            m->oscillating = FB_OSCILLATING_BODY;
        } else {
            return fail(c, FB_ERR_PARSE, v, key, "expected fluid or body, got %s",
                        fb_yaml_describe(v, got, sizeof got));
        }
        return FB_OK;
    }
    if (strcmp(key, "harmonics") == 0) {
        if (fb_yaml_int(v, &m->harmonics) != FB_OK || m->harmonics < 1 ||
            m->harmonics > FB_HARMONIC_MAX) {
            return fail(c, FB_ERR_PARSE, v, key, "expected an integer 1 .. %d", FB_HARMONIC_MAX);
        }
        return FB_OK;
    }

    /* The numbers. */
    double* target = strcmp(key, "period") == 0           ? &m->period
                     : strcmp(key, "velocity") == 0       ? &m->velocity
                     : strcmp(key, "kc") == 0             ? &m->kc
                     : strcmp(key, "length") == 0         ? &m->length
                     : strcmp(key, "displaced_mass") == 0 ? &m->displaced_mass
                     : strcmp(key, "ramp") == 0           ? &m->ramp
                     : strcmp(key, "time_shift") == 0     ? &m->time_shift
                                                          : &hc->current;
    int nullable = target == &m->velocity || target == &m->kc || target == &m->length;
    return get_number(c, v, key, nullable, target);
}

/* Reads the tree of a case list. */
static fbStatus read_cases(const Ctx* c, const fbYamlNode* root, const char* base_dir,
                           fbHarmonicCases* list) {
    if (root == NULL || root->kind != FB_YAML_MAPPING) {
        return fail(c, FB_ERR_PARSE, root, NULL, "a case list is a mapping with 'cases:'");
    }

    /* Top-level keys: settings, and defaults for every case. */
    fbHarmonicCase defaults;
    memset(&defaults, 0, sizeof defaults);
    defaults.motion = fb_harmonic_def_default();
    defaults.select = fb_forces_select_default();
    list->density = 1025.0;
    list->projected_area = NAN;
    list->direction = FB_DIRECTION_LONG;
    const fbYamlNode* cases = NULL;
    fbStatus st = FB_OK;
    for (size_t i = 0; i < root->count && st == FB_OK; i++) {
        const fbYamlNode* k = fb_yaml_key(root, i);
        const fbYamlNode* v = fb_yaml_value(root, i);
        st = check_key(c, k, LIST_KEYS, sizeof LIST_KEYS / sizeof *LIST_KEYS, "a case list");
        if (st != FB_OK) {
            break;
        }
        const char* key = fb_yaml_string(k);
        if (strcmp(key, "cases") == 0) {
            cases = v;
        } else if (strcmp(key, "density") == 0) {
            st = get_number(c, v, key, 0, &list->density);
            if (st == FB_OK && !(list->density > 0.0)) {
                st = fail(c, FB_ERR_INVALID, v, key, "must be positive");
            }
        } else if (strcmp(key, "projected_area") == 0) {
            st = get_number(c, v, key, 1, &list->projected_area);
            if (st == FB_OK && !(list->projected_area > 0.0) && !isnan(list->projected_area)) {
                st = fail(c, FB_ERR_INVALID, v, key, "must be positive");
            }
        } else if (strcmp(key, "direction") == 0) {
            if (fb_direction_parse(fb_yaml_string(v), &list->direction) != FB_OK) {
                st = fail(c, FB_ERR_PARSE, v, key, "expected long, transverse or vertical");
            }
        } else {
            st = case_key(c, key, v, base_dir, &defaults);
        }
    }
    if (st == FB_OK && (cases == NULL || cases->kind != FB_YAML_SEQUENCE || cases->count == 0)) {
        st = fail(c, FB_ERR_PARSE, cases != NULL ? cases : root, "cases",
                  "expected a list of cases (each with name, force and its motion)");
    }
    if (st != FB_OK) {
        case_free(&defaults);
        return st;
    }

    /* The cases: the defaults, then their own keys. */
    list->cases = calloc(cases->count, sizeof *list->cases);
    if (list->cases == NULL) {
        case_free(&defaults);
        return fail(c, FB_ERR_NOMEM, NULL, NULL, "out of memory");
    }
    for (size_t j = 0; j < cases->count && st == FB_OK; j++) {
        const fbYamlNode* node = fb_yaml_item(cases, j);
        fbHarmonicCase* hc = &list->cases[j];
        *hc = defaults;
        hc->force = NULL;
        hc->force_count = 0;
        hc->column = NULL;
        hc->line = node->line;
        list->count++;
        if (defaults.column != NULL) {
            hc->column = malloc(strlen(defaults.column) + 1);
            if (hc->column == NULL) {
                st = fail(c, FB_ERR_NOMEM, NULL, NULL, "out of memory");
                break;
            }
            memcpy(hc->column, defaults.column, strlen(defaults.column) + 1);
        }
        if (node->kind != FB_YAML_MAPPING) {
            char got[64];
            st = fail(c, FB_ERR_PARSE, node, "cases", "expected a mapping, got %s",
                      fb_yaml_describe(node, got, sizeof got));
            break;
        }
        for (size_t i = 0; i < node->count && st == FB_OK; i++) {
            const fbYamlNode* k = fb_yaml_key(node, i);
            st = check_key(c, k, CASE_KEYS, sizeof CASE_KEYS / sizeof *CASE_KEYS, "a case");
            if (st == FB_OK) {
                st = case_key(c, fb_yaml_string(k), fb_yaml_value(node, i), base_dir, hc);
            }
        }
        hc->select.column = hc->column;

        /* Each case must be complete and its motion valid. */
        if (st == FB_OK && (hc->name[0] == '\0' || hc->force_count == 0)) {
            st = fail(c, FB_ERR_PARSE, node, "cases", "a case needs a name and a force file");
        }
        char why[256];
        double v = 0.0;
        if (st == FB_OK && fb_harmonic_motion(&hc->motion, &v, NULL, why, sizeof why) != FB_OK) {
            st = fail(c, FB_ERR_INVALID, node, hc->name, "%s", why);
        }
    }
    case_free(&defaults);
    return st;
}

fbStatus fb_harmonic_cases_parse(const char* text, size_t length, const char* name,
                                 const char* base_dir, fbHarmonicCases** out, char* msg,
                                 size_t msg_size) {
    assert(out != NULL);
    *out = NULL;
    Ctx c = {name != NULL ? name : "cases", msg, msg_size};
    fbYamlNode* root = NULL;
    fbStatus st = fb_yaml_parse_unique(text, length, c.name, &root, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }
    fbHarmonicCases* list = calloc(1, sizeof *list);
    if (list == NULL) {
        fb_yaml_free(root);
        return fail(&c, FB_ERR_NOMEM, NULL, NULL, "out of memory");
    }
    st = read_cases(&c, root, base_dir, list);
    fb_yaml_free(root);
    if (st != FB_OK) {
        fb_harmonic_cases_destroy(list);
        return st;
    }
    *out = list;
    return FB_OK;
}

fbStatus fb_harmonic_cases_read(const char* path, fbHarmonicCases** out, char* msg,
                                size_t msg_size) {
    assert(path != NULL && out != NULL);
    *out = NULL;
    char* text = NULL;
    size_t length = 0;
    fbStatus st = read_file(path, &text, &length, msg, msg_size);
    if (st != FB_OK) {
        return st;
    }

    /* Relative force files are found beside the list. */
    const char* slash = strrchr(path, '/');
    char* dir = NULL;
    if (slash != NULL) {
        size_t n = (size_t)(slash - path);
        dir = malloc(n + 2);
        if (dir == NULL) {
            free(text);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the case list");
        }
        memcpy(dir, path, n);
        dir[n] = '\0';
        if (n == 0) {
            dir[0] = '/';
            dir[1] = '\0';
        }
    }
    st = fb_harmonic_cases_parse(text, length, path, dir, out, msg, msg_size);
    free(dir);
    free(text);
    return st;
}

void fb_harmonic_cases_destroy(fbHarmonicCases* list) {
    if (list == NULL) {
        return;
    }
    for (int i = 0; i < list->count; i++) {
        case_free(&list->cases[i]);
    }
    free(list->cases);
    free(list);
}
