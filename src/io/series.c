/* Time series of a run's channels: layout, selection, the CSV and NetCDF-4 writers and the
 * reader (series.h). */
#define _POSIX_C_SOURCE 200809L
#include <freeboard/series.h>

#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <netcdf.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "numtext.h"
#include "textfile.h"

/* ---- Layout ------------------------------------------------------------------------------ */

enum { DIM_COUNT = 4 };

struct fbSeriesLayout {
    int count, capacity;
    fbSeriesChannel* ch; /* strings owned */
    int coord_count[DIM_COUNT];
    double* coord[DIM_COUNT]; /* cells: x then y */
};

fbStatus fb_series_layout_create(fbSeriesLayout** out) {
    *out = calloc(1, sizeof **out);
    return *out ? FB_OK : FB_ERR_NOMEM;
}

void fb_series_layout_destroy(fbSeriesLayout* l) {
    if (!l) {
        return;
    }
    for (int i = 0; i < l->count; ++i) {
        free((char*)l->ch[i].name);
        free((char*)l->ch[i].quantity);
        free((char*)l->ch[i].units);
        free((char*)l->ch[i].long_name);
    }
    for (int d = 0; d < DIM_COUNT; ++d) {
        free(l->coord[d]);
    }
    free(l->ch);
    free(l);
}

static char* dup_text(const char* s) {
    return strdup(s ? s : "");
}

fbStatus fb_series_layout_add(fbSeriesLayout* l, const fbSeriesChannel* c) {
    if (!c->name || !c->quantity || c->index < 0 || (unsigned)c->dim >= DIM_COUNT ||
        fb_series_layout_find(l, c->name) >= 0) {
        return FB_ERR_INVALID;
    }
    for (int i = 0; i < l->count; ++i) {
        const fbSeriesChannel* o = &l->ch[i];
        if (strcmp(o->quantity, c->quantity) == 0 &&
            (o->dim != c->dim || strcmp(o->units, c->units ? c->units : "") != 0)) {
            return FB_ERR_INVALID;
        }
    }
    if (l->count == l->capacity) {
        int cap = l->capacity ? 2 * l->capacity : 32;
        fbSeriesChannel* grown = realloc(l->ch, (size_t)cap * sizeof *grown);
        if (!grown) {
            return FB_ERR_NOMEM;
        }
        l->ch = grown;
        l->capacity = cap;
    }
    fbSeriesChannel n = {dup_text(c->name),
                         dup_text(c->quantity),
                         dup_text(c->units),
                         dup_text(c->long_name),
                         c->dim,
                         c->index};
    if (!n.name || !n.quantity || !n.units || !n.long_name) {
        free((char*)n.name);
        free((char*)n.quantity);
        free((char*)n.units);
        free((char*)n.long_name);
        return FB_ERR_NOMEM;
    }
    l->ch[l->count++] = n;
    return FB_OK;
}

fbStatus fb_series_layout_coordinate(fbSeriesLayout* l, fbSeriesDim dim, int count,
                                     const double* values) {
    if (dim == FB_SERIES_SCALAR || (unsigned)dim >= DIM_COUNT || count < 0) {
        return FB_ERR_INVALID;
    }
    size_t n = (size_t)count * (dim == FB_SERIES_CELL ? 2 : 1);
    double* copy = malloc((n ? n : 1) * sizeof *copy);
    if (!copy) {
        return FB_ERR_NOMEM;
    }
    memcpy(copy, values, n * sizeof *copy);
    free(l->coord[dim]);
    l->coord[dim] = copy;
    l->coord_count[dim] = count;
    return FB_OK;
}

int fb_series_layout_count(const fbSeriesLayout* l) {
    return l->count;
}

const fbSeriesChannel* fb_series_layout_channel(const fbSeriesLayout* l, int i) {
    return i >= 0 && i < l->count ? &l->ch[i] : NULL;
}

int fb_series_layout_find(const fbSeriesLayout* l, const char* name) {
    for (int i = 0; i < l->count; ++i) {
        if (strcmp(l->ch[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

fbStatus fb_series_select(const fbSeriesLayout* l, const char* patterns, unsigned char* selected,
                          char* msg, size_t msg_size) {
    int all = !patterns || patterns[0] == '\0';
    memset(selected, all ? 1 : 0, (size_t)l->count);
    if (all) {
        return FB_OK;
    }
    const char* p = patterns;
    while (1) {
        const char* comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        char pat[256];
        if (len == 0) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "an empty channel pattern in '%s' (two commas, or one at an end)",
                           patterns);
        }
        if (len >= sizeof pat) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "a channel pattern is longer than %d characters", (int)sizeof pat - 1);
        }
        memcpy(pat, p, len);
        pat[len] = '\0';
        int matched = 0;
        for (int i = 0; i < l->count; ++i) {
            if (fnmatch(pat, l->ch[i].name, 0) == 0) {
                selected[i] = 1;
                matched = 1;
            }
        }
        if (!matched) {
            return fb_fail(FB_ERR_INVALID, msg, msg_size,
                           "the channel pattern '%s' matches no channel (the first are '%s', "
                           "'%s', ...)",
                           pat, l->count > 0 ? l->ch[0].name : "",
                           l->count > 1 ? l->ch[1].name : "");
        }
        if (!comma) {
            return FB_OK;
        }
        p = comma + 1;
    }
}

fbSeriesWriterDef fb_series_writer_def_default(void) {
    fbSeriesWriterDef d;
    memset(&d, 0, sizeof d);
    d.deflate = 1;
    d.chunk = 0;
    return d;
}

/* ---- Writers ----------------------------------------------------------------------------- */

/* A NetCDF variable of one quantity: the source channel of each of its elements along its
 * dimension (-1: none, written as NaN). */
typedef struct SeriesVar {
    int varid;
    int width;      /* elements per time (1 for a scalar) */
    int* source;    /* width channel indices */
    double* buf[2]; /* two blocks of chunk x width: one filled while the other is written */
} SeriesVar;

struct fbSeriesWriter {
    fbSeriesFormat format;
    const fbSeriesLayout* layout;
    char path[1024];
    long rows;
    /* CSV */
    FILE* csv;
    int* columns; /* selected channel indices */
    int column_count;
    char* text; /* row block being formed */
    size_t text_used, text_size;
    /* NetCDF */
    int nc, time_var, chunk, buffered;
    long blocks; /* written so far (NC_REOPEN_BLOCKS) */
    double* tbuf[2];
    int var_count;
    SeriesVar* vars;
    int fill; /* the block being filled */
    /* The background writer (def->background): the thread that writes a full block while
     * the next one fills. */
    int threaded, pending, quit;
    long job_start;
    int job_block, job_count;
    fbStatus job_status;
    char job_msg[512];
    pthread_t thread;
    pthread_mutex_t lock;
    pthread_cond_t cond;
};

static fbStatus io_fail(const fbSeriesWriter* w, char* msg, size_t msg_size, const char* what,
                        const char* reason) {
    return fb_fail(FB_ERR_IO, msg, msg_size, "cannot %s '%s': %s", what, w->path, reason);
}

/* CSV: the row block is written when it holds about 1 MB. */
enum { CSV_BLOCK = 1 << 20 };

static fbStatus csv_create(fbSeriesWriter* w, const unsigned char* sel, char* msg,
                           size_t msg_size) {
    const fbSeriesLayout* l = w->layout;
    w->columns = malloc((size_t)(l->count ? l->count : 1) * sizeof *w->columns);
    w->text_size = CSV_BLOCK + (size_t)(l->count + 1) * FB_NUMTEXT_MAX + 1;
    w->text = malloc(w->text_size);
    if (!w->columns || !w->text) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the CSV writer of '%s'",
                       w->path);
    }
    for (int i = 0; i < l->count; ++i) {
        if (!sel || sel[i]) {
            w->columns[w->column_count++] = i;
        }
    }
    w->csv = fopen(w->path, "w");
    if (!w->csv) {
        return io_fail(w, msg, msg_size, "create", strerror(errno));
    }
    fputs("t", w->csv);
    for (int k = 0; k < w->column_count; ++k) {
        fputc(',', w->csv);
        fputs(l->ch[w->columns[k]].name, w->csv);
    }
    fputc('\n', w->csv);
    return ferror(w->csv) ? io_fail(w, msg, msg_size, "write", strerror(errno)) : FB_OK;
}

static fbStatus csv_flush(fbSeriesWriter* w, char* msg, size_t msg_size) {
    if (w->text_used > 0) {
        errno = 0;
        if (fwrite(w->text, 1, w->text_used, w->csv) != w->text_used) {
            return io_fail(w, msg, msg_size, "write", errno ? strerror(errno) : "short write");
        }
        w->text_used = 0;
    }
    return FB_OK;
}

static fbStatus csv_row(fbSeriesWriter* w, double t, const double* v, char* msg, size_t msg_size) {
    char* p = w->text + w->text_used;
    p += fb_numtext_g17(t, p);
    for (int k = 0; k < w->column_count; ++k) {
        *p++ = ',';
        p += fb_numtext_g17(v[w->columns[k]], p);
    }
    *p++ = '\n';
    w->text_used = (size_t)(p - w->text);
    return w->text_used >= CSV_BLOCK ? csv_flush(w, msg, msg_size) : FB_OK;
}

/* netCDF's reason for a failure; the system's when it says more (HDF5 reports a full disk as
 * "NetCDF: HDF error", with errno telling ENOSPC). */
static const char* nc_reason(int status) {
    if (status == NC_EHDFERR && (errno == ENOSPC || errno == EDQUOT || errno == EIO)) {
        return strerror(errno);
    }
    return nc_strerror(status);
}

/* NetCDF calls: a failure becomes FB_ERR_IO naming the file and the reason. */
#define NCX(call)                                                                                  \
    do {                                                                                           \
        errno = 0;                                                                                 \
        int nc_status_ = (call);                                                                   \
        if (nc_status_ != NC_NOERR) {                                                              \
            return io_fail(w, msg, msg_size, "write", nc_reason(nc_status_));                      \
        }                                                                                          \
    } while (0)

static const char* const dim_names[DIM_COUNT] = {"", "pontoon", "station", "cell"};

/* The selected indices of each dimension (the union over quantities), sorted, and the
 * dimensions' ids. */
typedef struct DimPlan {
    int count[DIM_COUNT];
    int* index[DIM_COUNT];
    int dimid[DIM_COUNT];
} DimPlan;

static void dim_plan_free(DimPlan* p) {
    for (int d = 0; d < DIM_COUNT; ++d) {
        free(p->index[d]);
    }
}

static fbStatus dim_plan_make(const fbSeriesLayout* l, const unsigned char* sel, DimPlan* p) {
    memset(p, 0, sizeof *p);
    int top[DIM_COUNT] = {0};
    for (int i = 0; i < l->count; ++i) {
        if (l->ch[i].index + 1 > top[l->ch[i].dim]) {
            top[l->ch[i].dim] = l->ch[i].index + 1;
        }
    }
    for (int d = 1; d < DIM_COUNT; ++d) {
        unsigned char* used = calloc((size_t)top[d] + 1, 1);
        p->index[d] = malloc(((size_t)top[d] + 1) * sizeof(int));
        if (!used || !p->index[d]) {
            free(used);
            dim_plan_free(p);
            return FB_ERR_NOMEM;
        }
        for (int i = 0; i < l->count; ++i) {
            if (l->ch[i].dim == (fbSeriesDim)d && (!sel || sel[i])) {
                used[l->ch[i].index] = 1;
            }
        }
        for (int k = 0; k < top[d]; ++k) {
            if (used[k]) {
                p->index[d][p->count[d]++] = k;
            }
        }
        free(used);
    }
    return FB_OK;
}

/* The dimensions with their coordinate variables. */
static fbStatus nc_define_dims(fbSeriesWriter* w, DimPlan* p, char* msg, size_t msg_size) {
    const fbSeriesLayout* l = w->layout;
    static const char* const long_names[DIM_COUNT] = {"", "pontoon number (p01 is 1)",
                                                      "girder station number (s01 is 1)",
                                                      "deck cell number (zeta_1 is 1)"};
    for (int d = 1; d < DIM_COUNT; ++d) {
        if (p->count[d] == 0) {
            continue;
        }
        int var;
        NCX(nc_def_dim(w->nc, dim_names[d], (size_t)p->count[d], &p->dimid[d]));
        NCX(nc_def_var(w->nc, dim_names[d], NC_INT, 1, &p->dimid[d], &var));
        NCX(nc_put_att_text(w->nc, var, "long_name", strlen(long_names[d]), long_names[d]));
        if (l->coord[d] && l->coord_count[d] > 0) {
            int sub = d == FB_SERIES_CELL ? 2 : 1;
            for (int s = 0; s < sub; ++s) {
                char name[32];
                const char* ln = d == FB_SERIES_PONTOON   ? "arc length of the pontoon along "
                                                            "the girder from its start"
                                 : d == FB_SERIES_STATION ? "arc length of the station along "
                                                            "the girder from its start"
                                 : s == 0                 ? "cell centre x in the body frame"
                                                          : "cell centre y in the body frame";
                snprintf(name, sizeof name, "%s_%s", dim_names[d],
                         d == FB_SERIES_CELL ? (s == 0 ? "x" : "y") : "s");
                int cvar;
                NCX(nc_def_var(w->nc, name, NC_DOUBLE, 1, &p->dimid[d], &cvar));
                NCX(nc_put_att_text(w->nc, cvar, "units", 1, "m"));
                NCX(nc_put_att_text(w->nc, cvar, "long_name", strlen(ln), ln));
            }
        }
    }
    return FB_OK;
}

/* The coordinates' values, after nc_enddef. */
static fbStatus nc_put_coords(fbSeriesWriter* w, const DimPlan* p, char* msg, size_t msg_size) {
    const fbSeriesLayout* l = w->layout;
    for (int d = 1; d < DIM_COUNT; ++d) {
        int n = p->count[d], var;
        if (n == 0) {
            continue;
        }
        int* numbers = malloc((size_t)n * sizeof *numbers);
        double* s = malloc((size_t)n * sizeof *s);
        if (!numbers || !s) {
            free(numbers);
            free(s);
            return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the coordinates of '%s'",
                           w->path);
        }
        for (int k = 0; k < n; ++k) {
            numbers[k] = p->index[d][k] + 1;
        }
        int st = nc_inq_varid(w->nc, dim_names[d], &var);
        if (st == NC_NOERR) {
            st = nc_put_var_int(w->nc, var, numbers);
        }
        int sub = d == FB_SERIES_CELL ? 2 : 1;
        for (int c = 0; st == NC_NOERR && l->coord[d] && c < sub; ++c) {
            char name[32];
            snprintf(name, sizeof name, "%s_%s", dim_names[d],
                     d == FB_SERIES_CELL ? (c == 0 ? "x" : "y") : "s");
            for (int k = 0; k < n; ++k) {
                int i = p->index[d][k];
                s[k] = i < l->coord_count[d] ? l->coord[d][(size_t)c * l->coord_count[d] + i] : NAN;
            }
            st = nc_inq_varid(w->nc, name, &var);
            if (st == NC_NOERR) {
                st = nc_put_var_double(w->nc, var, s);
            }
        }
        free(numbers);
        free(s);
        NCX(st);
    }
    return FB_OK;
}

static fbStatus put_text_att(fbSeriesWriter* w, int var, const char* name, const char* text,
                             char* msg, size_t msg_size) {
    if (text && text[0] != '\0') {
        NCX(nc_put_att_text(w->nc, var, name, strlen(text), text));
    }
    return FB_OK;
}

/* The quantity of channel i as a variable: its elements' sources along the dimension's
 * selected indices, its CSV names (attribute freeboard_columns, so a reader names the
 * columns as the CSV does). */
static fbStatus nc_define_var(fbSeriesWriter* w, const DimPlan* p, int i, SeriesVar* v, char* msg,
                              size_t msg_size) {
    const fbSeriesLayout* l = w->layout;
    const fbSeriesChannel* c = &l->ch[i];
    int d = c->dim;
    v->width = d == FB_SERIES_SCALAR ? 1 : p->count[d];
    v->source = malloc((size_t)v->width * sizeof *v->source);
    for (int b = 0; b < 2; ++b) {
        v->buf[b] = malloc((size_t)w->chunk * (size_t)v->width * sizeof(double));
    }
    size_t names_size = 1;
    for (int k = 0; k < l->count; ++k) {
        names_size += strlen(l->ch[k].name) + 1;
    }
    char* names = malloc(names_size);
    if (!v->source || !v->buf[0] || !v->buf[1] || !names) {
        free(names);
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the variables of '%s'",
                       w->path);
    }
    names[0] = '\0';
    size_t used = 0;
    for (int e = 0; e < v->width; ++e) {
        v->source[e] = -1;
        int want = d == FB_SERIES_SCALAR ? 0 : p->index[d][e];
        for (int k = 0; k < l->count; ++k) {
            if (l->ch[k].dim == c->dim && l->ch[k].index == want &&
                strcmp(l->ch[k].quantity, c->quantity) == 0) {
                v->source[e] = k;
                used += (size_t)snprintf(names + used, names_size - used, "%s%s", e ? "," : "",
                                         l->ch[k].name);
                break;
            }
        }
    }
    int dims[2] = {0, d == FB_SERIES_SCALAR ? 0 : p->dimid[d]};
    size_t chunks[2] = {(size_t)w->chunk, (size_t)v->width};
    int st = nc_inq_dimid(w->nc, "time", &dims[0]);
    if (st == NC_NOERR) {
        st = nc_def_var(w->nc, c->quantity, NC_DOUBLE, d == FB_SERIES_SCALAR ? 1 : 2, dims,
                        &v->varid);
    }
    if (st == NC_NOERR) {
        st = nc_def_var_chunking(w->nc, v->varid, NC_CHUNKED, chunks);
    }
    if (st == NC_NOERR) {
        st = nc_def_var_fill(w->nc, v->varid, 1, NULL);
    }
    fbStatus fs = FB_OK;
    if (st == NC_NOERR) {
        fs = put_text_att(w, v->varid, "units", c->units, msg, msg_size);
    }
    if (st == NC_NOERR && fs == FB_OK) {
        fs = put_text_att(w, v->varid, "long_name", c->long_name, msg, msg_size);
    }
    if (st == NC_NOERR && fs == FB_OK) {
        fs = put_text_att(w, v->varid, "freeboard_columns", names, msg, msg_size);
    }
    if (st == NC_NOERR && fs == FB_OK && d != FB_SERIES_SCALAR && l->coord[d] &&
        d != FB_SERIES_CELL) {
        char coords[32];
        snprintf(coords, sizeof coords, "%s_s", dim_names[d]);
        fs = put_text_att(w, v->varid, "coordinates", coords, msg, msg_size);
    }
    free(names);
    NCX(st);
    return fs;
}

/* Sets the cache of two chunks of every variable (per open: nc_open forgets it). */
static int nc_set_caches(const fbSeriesWriter* w) {
    int st =
        nc_set_var_chunk_cache(w->nc, w->time_var, 2 * (size_t)w->chunk * sizeof(double), 7, 1.0f);
    for (int k = 0; st == NC_NOERR && k < w->var_count; ++k) {
        /* A cache of two chunks, the written ones evicted first: every chunk is written whole
         * once, so a larger cache only grows with the record (HDF5 keeps what fits). */
        size_t bytes = 2 * (size_t)w->chunk * (size_t)w->vars[k].width * sizeof(double);
        st = nc_set_var_chunk_cache(w->nc, w->vars[k].varid, bytes, 7, 1.0f);
    }
    return st;
}

/* Defines time, the dimensions, one variable per selected quantity and the attributes. */
static fbStatus nc_create_file(fbSeriesWriter* w, const fbSeriesWriterDef* def, char* msg,
                               size_t msg_size) {
    const fbSeriesLayout* l = w->layout;
    int st = nc_create(w->path, NC_NETCDF4 | NC_CLOBBER, &w->nc);
    if (st != NC_NOERR) {
        w->nc = -1;
        return io_fail(w, msg, msg_size, "create", st > 0 ? strerror(st) : nc_reason(st));
    }
    DimPlan plan;
    if (dim_plan_make(l, def->selected, &plan) != FB_OK) {
        return FB_ERR_NOMEM;
    }
    int tdim;
    size_t tchunk = (size_t)w->chunk;
    fbStatus fs = FB_OK;
#define PLAN_NCX(call)                                                                             \
    do {                                                                                           \
        int s_ = (call);                                                                           \
        if (s_ != NC_NOERR) {                                                                      \
            dim_plan_free(&plan);                                                                  \
            return io_fail(w, msg, msg_size, "write", nc_reason(s_));                              \
        }                                                                                          \
    } while (0)
    PLAN_NCX(nc_def_dim(w->nc, "time", NC_UNLIMITED, &tdim));
    PLAN_NCX(nc_def_var(w->nc, "time", NC_DOUBLE, 1, &tdim, &w->time_var));
    PLAN_NCX(nc_def_var_chunking(w->nc, w->time_var, NC_CHUNKED, &tchunk));
    static const char* const time_atts[][2] = {
        {"units", "s"},
        {"standard_name", "time"},
        {"long_name", "time from the start of the record (after the ramp)"},
        {"axis", "T"}};
    for (size_t a = 0; a < sizeof time_atts / sizeof time_atts[0]; ++a) {
        PLAN_NCX(nc_put_att_text(w->nc, w->time_var, time_atts[a][0], strlen(time_atts[a][1]),
                                 time_atts[a][1]));
    }
    fs = nc_define_dims(w, &plan, msg, msg_size);

    /* One variable per selected quantity, in the order of first appearance. */
    w->vars = calloc((size_t)(l->count ? l->count : 1), sizeof *w->vars);
    if (fs == FB_OK && !w->vars) {
        fs = FB_ERR_NOMEM;
    }
    for (int i = 0; fs == FB_OK && i < l->count; ++i) {
        if (def->selected && !def->selected[i]) {
            continue;
        }
        int seen = 0;
        for (int k = 0; k < w->var_count && !seen; ++k) {
            int src = -1;
            for (int e = 0; e < w->vars[k].width && src < 0; ++e) {
                src = w->vars[k].source[e];
            }
            seen = src >= 0 && strcmp(l->ch[src].quantity, l->ch[i].quantity) == 0;
        }
        if (!seen) {
            fs = nc_define_var(w, &plan, i, &w->vars[w->var_count++], msg, msg_size);
            SeriesVar* v = &w->vars[w->var_count - 1];
            if (fs == FB_OK && def->deflate > 0) {
                int s_ = nc_def_var_deflate(w->nc, v->varid, 1, 1, def->deflate);
                fs = s_ == NC_NOERR ? FB_OK : io_fail(w, msg, msg_size, "write", nc_reason(s_));
            }
        }
    }

    /* Global attributes, then the coordinates' values. */
    const char* conventions = "CF-1.8";
    const char* atts[][2] = {{"Conventions", conventions},
                             {"title", def->title},
                             {"history", def->history},
                             {"source", def->source},
                             {"case", def->case_text}};
    for (size_t a = 0; fs == FB_OK && a < sizeof atts / sizeof atts[0]; ++a) {
        fs = put_text_att(w, NC_GLOBAL, atts[a][0], atts[a][1], msg, msg_size);
    }
    if (fs == FB_OK) {
        int s_ = nc_set_caches(w);
        fs = s_ == NC_NOERR ? FB_OK : io_fail(w, msg, msg_size, "write", nc_reason(s_));
    }
    if (fs == FB_OK) {
        int s_ = nc_enddef(w->nc);
        fs = s_ == NC_NOERR ? FB_OK : io_fail(w, msg, msg_size, "write", nc_reason(s_));
    }
    if (fs == FB_OK) {
        fs = nc_put_coords(w, &plan, msg, msg_size);
    }
#undef PLAN_NCX
    dim_plan_free(&plan);
    w->tbuf[0] = malloc((size_t)w->chunk * sizeof(double));
    w->tbuf[1] = malloc((size_t)w->chunk * sizeof(double));
    return fs == FB_OK && (!w->tbuf[0] || !w->tbuf[1]) ? FB_ERR_NOMEM : fs;
}

/* The file is closed and opened again after this many blocks: HDF5 keeps the index nodes of
 * every chunk written in its metadata cache while the file is open (about 330 bytes a chunk
 * here, measured with a test program writing 20 variables of 256 x 38 values), so a 12-hour
 * bridge record grew by 11 MB and took longer the more it held; a reopened file starts with
 * an empty cache and appends from the index on disk. */
#define NC_REOPEN_BLOCKS 64

/* Writes block b's `count` rows from row `start` of every variable. */
static fbStatus nc_put_block(fbSeriesWriter* w, int b, long start_row, int count, char* msg,
                             size_t msg_size) {
    size_t start[2] = {(size_t)start_row, 0};
    size_t counts[2] = {(size_t)count, 0};
    NCX(nc_put_vara_double(w->nc, w->time_var, start, counts, w->tbuf[b]));
    for (int k = 0; k < w->var_count; ++k) {
        counts[1] = (size_t)w->vars[k].width;
        NCX(nc_put_vara_double(w->nc, w->vars[k].varid, start, counts, w->vars[k].buf[b]));
    }
    return FB_OK;
}

/* Closes the file and opens it again (NC_REOPEN_BLOCKS), in the caller's thread, where the
 * library silenced HDF5's error reports when it was initialised. */
static fbStatus nc_reopen(fbSeriesWriter* w, char* msg, size_t msg_size) {
    int st = nc_close(w->nc);
    w->nc = -1;
    NCX(st);
    NCX(nc_open(w->path, NC_WRITE, &w->nc));
    NCX(nc_set_caches(w));
    /* The variables' metadata read here, not lazily at the first write in the writer's
     * thread (netCDF 4.9.0 probes the quantize attributes with HDF5's error reports on in
     * any thread but the one that initialised it: Unidata/netcdf-c#2674). */
    int nvars = 0;
    NCX(nc_inq_nvars(w->nc, &nvars));
    for (int k = 0; k < nvars; ++k) {
        int shuffle, deflate, level;
        NCX(nc_inq_var_deflate(w->nc, k, &shuffle, &deflate, &level));
    }
    return FB_OK;
}

/* The background writer: writes each block handed over until told to quit. */
static void* writer_thread(void* user) {
    fbSeriesWriter* w = user;
    pthread_mutex_lock(&w->lock);
    while (1) {
        while (!w->pending && !w->quit) {
            pthread_cond_wait(&w->cond, &w->lock);
        }
        if (!w->pending) {
            break;
        }
        pthread_mutex_unlock(&w->lock);
        char m[512];
        fbStatus st = nc_put_block(w, w->job_block, w->job_start, w->job_count, m, sizeof m);
        pthread_mutex_lock(&w->lock);
        if (st != FB_OK && w->job_status == FB_OK) {
            w->job_status = st;
            snprintf(w->job_msg, sizeof w->job_msg, "%s", m);
        }
        w->pending = 0;
        pthread_cond_broadcast(&w->cond);
    }
    pthread_mutex_unlock(&w->lock);
    return NULL;
}

/* Waits until the background writer has written what it was given; its first error. */
static fbStatus nc_wait(fbSeriesWriter* w, char* msg, size_t msg_size) {
    if (!w->threaded) {
        return FB_OK;
    }
    pthread_mutex_lock(&w->lock);
    while (w->pending) {
        pthread_cond_wait(&w->cond, &w->lock);
    }
    fbStatus st = w->job_status;
    if (st != FB_OK) {
        fb_fail(st, msg, msg_size, "%s", w->job_msg);
    }
    pthread_mutex_unlock(&w->lock);
    return st;
}

/* Writes the buffered rows: hands the block to the background writer (after it finished the
 * previous one) and goes on filling the other, or writes it here. */
static fbStatus nc_flush(fbSeriesWriter* w, char* msg, size_t msg_size) {
    if (w->buffered == 0) {
        return FB_OK;
    }
    long start = w->rows - w->buffered;
    fbStatus st = FB_OK;
    if (w->blocks > 0 && w->blocks % NC_REOPEN_BLOCKS == 0) {
        st = nc_wait(w, msg, msg_size); /* the background writer idle */
        st = st == FB_OK ? nc_reopen(w, msg, msg_size) : st;
    }
    ++w->blocks;
    if (st == FB_OK && !w->threaded) {
        st = nc_put_block(w, w->fill, start, w->buffered, msg, msg_size);
    } else if (st == FB_OK && (st = nc_wait(w, msg, msg_size)) == FB_OK) {
        pthread_mutex_lock(&w->lock);
        w->job_block = w->fill;
        w->job_start = start;
        w->job_count = w->buffered;
        w->pending = 1;
        pthread_cond_broadcast(&w->cond);
        pthread_mutex_unlock(&w->lock);
        w->fill ^= 1;
    }
    w->buffered = 0;
    return st;
}

static fbStatus nc_row(fbSeriesWriter* w, double t, const double* v, char* msg, size_t msg_size) {
    int r = w->buffered;
    w->tbuf[w->fill][r] = t;
    for (int k = 0; k < w->var_count; ++k) {
        const SeriesVar* sv = &w->vars[k];
        double* row = sv->buf[w->fill] + (size_t)r * (size_t)sv->width;
        for (int e = 0; e < sv->width; ++e) {
            row[e] = sv->source[e] >= 0 ? v[sv->source[e]] : NAN;
        }
    }
    ++w->buffered;
    ++w->rows;
    return w->buffered == w->chunk ? nc_flush(w, msg, msg_size) : FB_OK;
}

/* Stops the background writer (after what it was given). */
static void nc_stop(fbSeriesWriter* w) {
    if (!w->threaded) {
        return;
    }
    pthread_mutex_lock(&w->lock);
    w->quit = 1;
    pthread_cond_broadcast(&w->cond);
    pthread_mutex_unlock(&w->lock);
    pthread_join(w->thread, NULL);
    pthread_mutex_destroy(&w->lock);
    pthread_cond_destroy(&w->cond);
    w->threaded = 0;
}

static void writer_free(fbSeriesWriter* w) {
    for (int k = 0; w->vars && k < w->var_count; ++k) {
        free(w->vars[k].source);
        free(w->vars[k].buf[0]);
        free(w->vars[k].buf[1]);
    }
    free(w->vars);
    free(w->tbuf[0]);
    free(w->tbuf[1]);
    free(w->columns);
    free(w->text);
    free(w);
}

/* The automatic chunk: about 512 kB of a row's selected values, 256 to 4096 samples. */
static int series_chunk(const fbSeriesWriterDef* def) {
    long width = 1;
    for (int i = 0; i < def->layout->count; ++i) {
        width += !def->selected || def->selected[i];
    }
    long rows = (512L << 10) / (8 * width);
    return (int)(rows < 256 ? 256 : rows > 4096 ? 4096 : rows);
}

fbStatus fb_series_writer_create(const fbSeriesWriterDef* def, fbSeriesFormat format,
                                 const char* path, fbSeriesWriter** out, char* msg,
                                 size_t msg_size) {
    *out = NULL;
    if (!def->layout || def->deflate < 0 || def->deflate > 9 || def->chunk < 0) {
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "a series writer needs a layout, deflate 0..9 and chunk >= 0 (got %d, %d)",
                       def->deflate, def->chunk);
    }
    fbSeriesWriter* w = calloc(1, sizeof *w);
    if (!w) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size, "out of memory for the writer of '%s'", path);
    }
    w->format = format;
    w->layout = def->layout;
    w->chunk = def->chunk > 0 ? def->chunk : series_chunk(def);
    w->nc = -1;
    snprintf(w->path, sizeof w->path, "%s", path);
    fbStatus st = format == FB_SERIES_CSV ? csv_create(w, def->selected, msg, msg_size)
                                          : nc_create_file(w, def, msg, msg_size);
    if (st == FB_ERR_NOMEM) {
        fb_fail(st, msg, msg_size, "out of memory for the writer of '%s'", path);
    }
    if (st != FB_OK) {
        fb_series_writer_close(w, NULL, 0);
        return st;
    }
    /* The background writer; without a thread the blocks are written in the caller's. */
    if (format == FB_SERIES_NETCDF && def->background && pthread_mutex_init(&w->lock, NULL) == 0) {
        if (pthread_cond_init(&w->cond, NULL) != 0) {
            pthread_mutex_destroy(&w->lock);
        } else if (pthread_create(&w->thread, NULL, writer_thread, w) == 0) {
            w->threaded = 1;
        } else {
            pthread_cond_destroy(&w->cond);
            pthread_mutex_destroy(&w->lock);
        }
    }
    *out = w;
    return FB_OK;
}

fbStatus fb_series_write(fbSeriesWriter* w, double t, const double* values, char* msg,
                         size_t msg_size) {
    if (w->format == FB_SERIES_CSV) {
        ++w->rows;
        return csv_row(w, t, values, msg, msg_size);
    }
    return nc_row(w, t, values, msg, msg_size);
}

fbStatus fb_series_writer_close(fbSeriesWriter* w, char* msg, size_t msg_size) {
    if (!w) {
        return FB_OK;
    }
    fbStatus st = FB_OK;
    if (w->csv) {
        st = csv_flush(w, msg, msg_size);
        errno = 0;
        if (fclose(w->csv) != 0 && st == FB_OK) {
            st = io_fail(w, msg, msg_size, "write", errno ? strerror(errno) : "close failed");
        }
    }
    if (w->nc >= 0) {
        if (w->vars) {
            st = nc_flush(w, msg, msg_size);
            fbStatus waited = nc_wait(w, msg, msg_size);
            st = st == FB_OK ? waited : st;
        }
    }
    nc_stop(w); /* also after a failed reopen (no file open) */
    if (w->nc >= 0) {
        int s_ = nc_close(w->nc);
        if (s_ != NC_NOERR && st == FB_OK) {
            st = io_fail(w, msg, msg_size, "write", nc_reason(s_));
        }
    }
    writer_free(w);
    return st;
}

long fb_series_writer_rows(const fbSeriesWriter* w) {
    return w->rows;
}
