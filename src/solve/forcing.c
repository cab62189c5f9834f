/* Wave channels of one body. When the components lie on the grid w = m 2 pi / T_rep and dt
 * divides T_rep, each channel's whole repeat period is synthesised once by an inverse FFT (FFTW,
 * planned with FFTW_ESTIMATE) and read back by index; otherwise the components are summed
 * directly, stepping each component's phasor e^{i w t} along the time grid (re-anchored exactly
 * every FB_FORCING_ANCHOR steps). A long period is paged from a temporary file and synthesised
 * into it by the four-step transform, whose buffers have a fixed size: a run's memory does not
 * grow with its duration (docs/theory.md, "Memory bounded in the duration"). */
#define _DEFAULT_SOURCE /* madvise, posix_memalign, pwritev */
#include "forcing.h"

#include <errno.h>
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/uio.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "internal.h"

/* Steps between exact recomputations of the phasors. */
#define FB_FORCING_ANCHOR 1024

/* What a table is a function of: the inputs of the complex amplitudes and the grid. Two models
 * whose keys are equal have the same table, the same numbers (a run's model and its baseline
 * without deck loads), so the second takes the first's. */
typedef struct TableKey {
    const fbWaves* waves;
    const fbWamitData* wamit; /* the WAMIT data of the excitation (excitation 2), else NULL */
    int excitation;           /* 0: none, 1: built in, 2: WAMIT */
    int nu_per_component;     /* the cells' and probes' nu per component */
    int cells, probes;
    double t0, dt;         /* the grid [s] */
    double heading;        /* [deg] */
    double position[2];    /* [m] */
    double draft;          /* [m] */
    double density;        /* [kg/m^3] */
    double gravity;        /* [m/s^2] */
    double* geometry;      /* the cells' x, y, bottom area, then the probes' x, y [m, m^2] */
    unsigned char* region; /* the cells', then the probes' regions */
} TableKey;

/* The synthesised repeat period, shared by the models whose keys are equal. A row whose
 * amplitudes are all zero (the WAMIT excitation rows with the built-in excitation, the
 * built-in ones, Froude-Krylov and acceleration, with WAMIT's; every load row without
 * excitation) is not stored: it reads as zero. */
typedef struct ForcingTable {
    int refs;
    int stored;      /* rows kept */
    int* row;        /* stored: the row of each kept column */
    double* values;  /* stored x M, time major (table_alloc); NULL when paged */
    int fd;          /* paged: an unlinked temporary file of blocks, else -1 */
    long nu_outside; /* the models' (cell, component) pairs with nu from outside the tables */
    TableKey key;
} ForcingTable;

/* A table larger than this is paged from a temporary file (an unlinked file in $TMPDIR, else
 * /tmp), so that a run's memory does not grow with its duration: the file holds blocks of
 * FB_FORCING_BLOCK samples, each block the stored rows one after the other (row k of block b
 * at (b stored + k) FB_FORCING_BLOCK doubles), and a cursor reads one block at a time. */
#define FB_FORCING_PAGE_BYTES ((size_t)16 << 20)
#define FB_FORCING_BLOCK 1024

/* Bytes of each of the buffers of a paged table's synthesis (the four-step transform's two, the
 * spectra's pass): a fixed size, whatever the period. */
#define FB_FORCING_FFT_BYTES ((size_t)1 << 20)

/* Bins of the spectra read at a time by the four-step transform's first stage. */
#define FB_FORCING_SPECTRA_RUN 2048

/* A table's values. A large one (tens of MB for hours of record) is aligned to and marked for
 * transparent huge pages on Linux: its first touch, while it is synthesised, costs a page
 * fault per 2 MiB rather than per 4 kiB, which was a third of a default case's preparation. */
static double* table_alloc(size_t count) {
    size_t bytes = count * sizeof(double);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const size_t huge = (size_t)2 << 20;
    if (bytes >= 4 * huge) {
        void* p = NULL;
        size_t rounded = (bytes + huge - 1) / huge * huge;
        if (posix_memalign(&p, huge, rounded) != 0) {
            return NULL;
        }
        (void)madvise(p, rounded, MADV_HUGEPAGE); /* advice only: ignored where unsupported */
        return p;
    }
#endif
    return malloc(bytes);
}

static void table_release(ForcingTable* t) {
    if (t && --t->refs == 0) {
        if (t->fd >= 0) {
            close(t->fd);
        }
        free(t->values);
        free(t->row);
        free(t->key.geometry);
        free(t->key.region);
        free(t);
    }
}

struct fbForcing {
    const fbWaves* waves; /* NULL: still water */
    int components;       /* J */
    int rows;             /* channels + cells + 1 */
    int cells;
    int probes;           /* extra elevation points after the origin */
    double t0, dt;        /* the grid */
    double* w;            /* direct sums: J frequencies (NULL on the FFT path) */
    double* cr;           /* direct sums: rows x J real parts of c_qj (NULL on the FFT path) */
    double* ci;           /* direct sums: rows x J imaginary parts */
    double inertia[2];    /* (rho V + A_kk) for the horizontal inertia force, k = x, y */
    double lever;         /* mid-draft depth D / 2 [m] */
    int excitation;       /* 0: none, 1: built in, 2: WAMIT */
    long period;          /* FFT path: samples per repeat period M (0: direct sums) */
    long nu_outside;      /* (cell, component) pairs whose nu came from outside the tables */
    ForcingTable* shared; /* FFT path: the synthesised period without the ramp (NULL: direct
                             sums) */
};

struct fbForcingCursor {
    long block;     /* paged table: the block in `page`, -1 before the first */
    double* page;   /* FB_FORCING_BLOCK x stored, time major */
    double* rowbuf; /* one row of a block as read */
    long n;         /* step of the phasors, -1 before the first call */
    double* zr;     /* direct sums: J phasors e^{i w_j t_n} (NULL on the FFT path) */
    double* zi;
    double* rr; /* direct sums: J rotations e^{i w_j dt} */
    double* ri;
};

/* Depth factors of linear theory at z <= 0: pressure cosh(k (z + h)) / cosh(k h), horizontal
 * velocity cosh(k (z + h)) / sinh(k h) (times a w); deep water e^{k z} for both. */
static double pressure_factor(double k, double z, double depth) {
    if (depth <= 0.0 || k * depth > 30.0) {
        return exp(k * z);
    }
    return cosh(k * (z + depth)) / cosh(k * depth);
}

static double velocity_factor(double k, double z, double depth) {
    if (depth <= 0.0 || k * depth > 30.0) {
        return exp(k * z);
    }
    return cosh(k * (z + depth)) / sinh(k * depth);
}

/* An unlinked temporary file in $TMPDIR (else /tmp) for a paged table, or -1 (errno set). */
static int page_file(void) {
    const char* dir = getenv("TMPDIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/freeboard-waves-XXXXXX", dir && dir[0] ? dir : "/tmp");
    int fd = mkstemp(path);
    if (fd >= 0) {
        unlink(path);
    }
    return fd;
}

static int pwrite_full(int fd, const double* v, size_t count, off_t offset) {
    const char* p = (const char*)v;
    size_t left = count * sizeof *v;
    while (left > 0) {
        ssize_t put = pwrite(fd, p, left, offset);
        if (put < 0 && errno == EINTR) {
            continue;
        }
        if (put <= 0) {
            return -1;
        }
        p += put;
        left -= (size_t)put;
        offset += put;
    }
    return 0;
}

/* Rows q0 .. q0 + count - 1 of a paged table from their periods in y (row g at y + g stride):
 * a block's rows lie one after the other, so a full block takes one vectored write. */
static int page_write(const ForcingTable* tb, long M, size_t q0, size_t count, const double* y,
                      size_t stride) {
    const size_t B = FB_FORCING_BLOCK, rows = (size_t)tb->stored;
    struct iovec iov[8];
    for (size_t s0 = 0; s0 < (size_t)M; s0 += B) {
        size_t len = (size_t)M - s0 < B ? (size_t)M - s0 : B;
        off_t offset = (off_t)(((s0 / B) * rows + q0) * B * sizeof(double));
        size_t total = 0;
        for (size_t g = 0; g < count && len == B; ++g) {
            iov[g].iov_base = (void*)(y + g * stride + s0);
            iov[g].iov_len = B * sizeof(double);
            total += iov[g].iov_len;
        }
        if (len == B && pwritev(tb->fd, iov, (int)count, offset) == (ssize_t)total) {
            continue;
        }
        for (size_t g = 0; g < count; ++g) { /* the last block, or a short write */
            if (pwrite_full(tb->fd, y + g * stride + s0, len,
                            offset + (off_t)(g * B * sizeof(double))) != 0) {
                return -1;
            }
        }
    }
    return 0;
}

/* ---- The complex amplitudes ------------------------------------------------------------ */

/* What one component's amplitudes in every row are made of (fb_forcing_create's inputs). */
typedef struct Amplitudes {
    const fbCells* cells;
    int probes;
    const double *px, *py;
    const unsigned char* pregion;
    const fbWamitData* wamit; /* with the WAMIT excitation */
    fbWaveComponents wc;
    int nu_per_component; /* the memo's nu per component at the cells and probes */
    double heading;       /* [deg] */
    double theta;         /* body x axis in the global frame [rad] */
    double position[2];   /* [m] */
    double depth;         /* [m], 0: deep */
    double rg;            /* rho g [N/m^3] */
    double draft;         /* [m] */
    long nu_outside;      /* counted while the amplitudes are made */
} Amplitudes;

/* The memo's diffraction amplification of component j at a point of `region` (the numbers of
 * fb_waves_nu_per_component), counting a pair from outside the tables. */
static double nu_of(Amplitudes* am, unsigned char region, int j) {
    int out = 0;
    double heading = fb_heading_fold(am->wc.beta[j] / (FB_PI / 180.0) - am->heading);
    double nu = fb_nu_table((fbRegion)region, (2.0 * FB_PI) / am->wc.w[j], heading, &out);
    am->nu_outside += out;
    return nu;
}

/* Component j's complex amplitude c_qj in every row q (re, im: f->rows values each). */
static void component_column(const fbForcing* f, Amplitudes* am, int j, double* re, double* im) {
    const fbCells* cells = am->cells;
    const fbWaveComponents* wc = &am->wc;
    memset(re, 0, (size_t)f->rows * sizeof *re);
    memset(im, 0, (size_t)f->rows * sizeof *im);
    double a = wc->a[j], k = wc->k[j], w = wc->w[j];
    double bb = wc->beta[j] - am->theta; /* direction in the body frame */
    double kx = k * cos(bb), ky = k * sin(bb);
    double phase0 =
        wc->e[j] - k * (am->position[0] * cos(wc->beta[j]) + am->position[1] * sin(wc->beta[j]));
    /* Elevation at the cells and the origin. */
    double fz_r = 0, fz_i = 0, mx_r = 0, mx_i = 0, my_r = 0, my_i = 0;
    for (int i = 0; i < cells->count; ++i) {
        double ph = phase0 - kx * cells->x[i] - ky * cells->y[i];
        double zr = a * cos(ph), zi = a * sin(ph);
        double amp = am->nu_per_component ? nu_of(am, cells->region[i], j) : 1.0;
        re[FB_FORCING_MAX_CHANNELS + i] = amp * zr;
        im[FB_FORCING_MAX_CHANNELS + i] = amp * zi;
        double ab = cells->bottom_area[i];
        fz_r += ab * zr;
        fz_i += ab * zi;
        mx_r += cells->y[i] * ab * zr;
        mx_i += cells->y[i] * ab * zi;
        my_r -= cells->x[i] * ab * zr;
        my_i -= cells->x[i] * ab * zi;
    }
    re[FB_FORCING_MAX_CHANNELS + cells->count] = a * cos(phase0);
    im[FB_FORCING_MAX_CHANNELS + cells->count] = a * sin(phase0);
    for (int i = 0; i < am->probes; ++i) {
        double ph = phase0 - kx * am->px[i] - ky * am->py[i];
        double amp = am->nu_per_component ? nu_of(am, am->pregion[i], j) : 1.0;
        re[FB_FORCING_MAX_CHANNELS + cells->count + 1 + i] = amp * a * cos(ph);
        im[FB_FORCING_MAX_CHANNELS + cells->count + 1 + i] = amp * a * sin(ph);
    }
    if (f->excitation == 0) {
        return;
    }
    /* WAMIT: X(w, beta in the body frame) per unit amplitude, the wave's phase at the origin. */
    if (f->excitation == 2) {
        double xr[6], xi[6];
        fb_excitation_at(&am->wamit->excitation, w, bb, xr, xi);
        for (int d = 0; d < 6; ++d) {
            double ar = a * cos(phase0), ai = a * sin(phase0);
            re[FB_CH_EXC + d] = xr[d] * ar - xi[d] * ai;
            im[FB_CH_EXC + d] = xr[d] * ai + xi[d] * ar;
        }
    }
    /* Velocity at the origin at mid-draft, in phase with the elevation (the drag's, with either
     * excitation). */
    double u = w * velocity_factor(k, -f->lever, am->depth);
    double ur = a * cos(phase0) * u, ui = a * sin(phase0) * u;
    re[FB_CH_VEL_X] = ur * cos(bb);
    im[FB_CH_VEL_X] = ui * cos(bb);
    re[FB_CH_VEL_Y] = ur * sin(bb);
    im[FB_CH_VEL_Y] = ui * sin(bb);
    if (f->excitation == 2) {
        return; /* WAMIT's excitation replaces the built-in loads: their rows stay zero */
    }
    /* Froude-Krylov: the dynamic pressure rho g zeta Z(-D) on each bottom. */
    double pz = am->rg * pressure_factor(k, -am->draft, am->depth);
    re[FB_CH_FK_FZ] = pz * fz_r;
    im[FB_CH_FK_FZ] = pz * fz_i;
    re[FB_CH_FK_MX] = pz * mx_r;
    im[FB_CH_FK_MX] = pz * mx_i;
    re[FB_CH_FK_MY] = pz * my_r;
    im[FB_CH_FK_MY] = pz * my_i;
    /* The fluid acceleration at mid-draft, i w u, for the horizontal inertia force. */
    re[FB_CH_ACC_X] = -w * ui * cos(bb);
    im[FB_CH_ACC_X] = w * ur * cos(bb);
    re[FB_CH_ACC_Y] = -w * ui * sin(bb);
    im[FB_CH_ACC_Y] = w * ur * sin(bb);
}

/* The direct sums: every component's amplitudes kept (rows x J), with the frequencies. */
static fbStatus amplitudes_keep(fbForcing* f, Amplitudes* am) {
    const size_t J = (size_t)(f->components > 0 ? f->components : 1);
    f->w = calloc(J, sizeof *f->w);
    f->cr = calloc(J * (size_t)f->rows, sizeof *f->cr);
    f->ci = calloc(J * (size_t)f->rows, sizeof *f->ci);
    double* col = malloc(2 * (size_t)f->rows * sizeof *col);
    if (!f->w || !f->cr || !f->ci || !col) {
        free(col);
        return FB_ERR_NOMEM;
    }
    for (int j = 0; j < f->components; ++j) {
        f->w[j] = am->wc.w[j];
        component_column(f, am, j, col, col + f->rows);
        for (int q = 0; q < f->rows; ++q) {
            f->cr[(size_t)q * J + (size_t)j] = col[q];
            f->ci[(size_t)q * J + (size_t)j] = col[f->rows + q];
        }
    }
    free(col);
    return FB_OK;
}

/* ---- The table's key ------------------------------------------------------------------- */

static fbStatus key_make(const fbForcing* f, const Amplitudes* am, const fbSimDef* def,
                         const fbWaterDef* water, TableKey* key) {
    memset(key, 0, sizeof *key);
    key->waves = f->waves;
    key->wamit = f->excitation == 2 ? am->wamit : NULL;
    key->excitation = f->excitation;
    key->nu_per_component = am->nu_per_component;
    key->cells = f->cells;
    key->probes = f->probes;
    key->t0 = f->t0;
    key->dt = f->dt;
    key->heading = def->heading;
    key->position[0] = def->position[0];
    key->position[1] = def->position[1];
    key->draft = am->draft;
    key->density = water->density;
    key->gravity = water->gravity;
    size_t n = 3 * (size_t)f->cells + 2 * (size_t)f->probes;
    key->geometry = malloc((n > 0 ? n : 1) * sizeof *key->geometry);
    key->region = malloc((size_t)(f->cells + f->probes > 0 ? f->cells + f->probes : 1));
    if (!key->geometry || !key->region) {
        free(key->geometry);
        free(key->region);
        return FB_ERR_NOMEM;
    }
    const fbCells* c = am->cells;
    size_t cn = (size_t)f->cells, pn = (size_t)f->probes;
    memcpy(key->geometry, c->x, cn * sizeof(double));
    memcpy(key->geometry + cn, c->y, cn * sizeof(double));
    memcpy(key->geometry + 2 * cn, c->bottom_area, cn * sizeof(double));
    if (pn > 0) {
        memcpy(key->geometry + 3 * cn, am->px, pn * sizeof(double));
        memcpy(key->geometry + 3 * cn + pn, am->py, pn * sizeof(double));
    }
    memcpy(key->region, c->region, cn);
    if (pn > 0 && am->pregion) {
        memcpy(key->region + cn, am->pregion, pn);
    } else if (pn > 0) {
        memset(key->region + cn, 0, pn);
    }
    return FB_OK;
}

static int key_equal(const TableKey* a, const TableKey* b) {
    size_t n = 3 * (size_t)a->cells + 2 * (size_t)a->probes;
    return a->waves == b->waves && a->wamit == b->wamit && a->excitation == b->excitation &&
           a->nu_per_component == b->nu_per_component && a->cells == b->cells &&
           a->probes == b->probes && a->t0 == b->t0 && a->dt == b->dt && a->heading == b->heading &&
           a->position[0] == b->position[0] && a->position[1] == b->position[1] &&
           a->draft == b->draft && a->density == b->density && a->gravity == b->gravity &&
           memcmp(a->geometry, b->geometry, n * sizeof *a->geometry) == 0 &&
           memcmp(a->region, b->region, (size_t)(a->cells + a->probes)) == 0;
}

/* The amplitudes' inputs again from a table's key (cells: scratch for the key's cells). */
static void amplitudes_of_key(const TableKey* key, fbCells* cells, Amplitudes* am) {
    size_t cn = (size_t)key->cells, pn = (size_t)key->probes;
    memset(cells, 0, sizeof *cells);
    cells->count = key->cells;
    cells->x = key->geometry;
    cells->y = key->geometry + cn;
    cells->bottom_area = key->geometry + 2 * cn;
    cells->region = key->region;
    memset(am, 0, sizeof *am);
    am->cells = cells;
    am->probes = key->probes;
    am->px = key->geometry + 3 * cn;
    am->py = key->geometry + 3 * cn + pn;
    am->pregion = key->region + cn;
    am->wamit = key->wamit;
    am->wc = fb_waves_components(key->waves);
    am->nu_per_component = key->nu_per_component;
    am->heading = key->heading;
    am->theta = (key->heading - 90.0) * FB_PI / 180.0;
    am->position[0] = key->position[0];
    am->position[1] = key->position[1];
    am->depth = fb_waves_depth(key->waves);
    am->rg = key->density * key->gravity;
    am->draft = key->draft;
}

/* ---- The FFT path -------------------------------------------------------------------------- */

/* Whether the components lie on the grid w = m 2 pi / T_rep of M samples a period (dt dividing
 * T_rep): then their bins span m_lo .. m_hi, inside (0, M / 2). */
static int on_grid(const fbForcing* f, const fbWaves* waves, long* M, long* m_lo, long* m_hi) {
    *M = fb_waves_fft_size(waves, f->dt);
    double T = fb_waves_repeat_period(waves);
    if (*M < 4 || !(T > 0.0)) {
        return 0;
    }
    fbWaveComponents wc = fb_waves_components(waves);
    *m_lo = *M;
    *m_hi = 0;
    for (int j = 0; j < wc.count; ++j) {
        double m = wc.w[j] * T / (2.0 * FB_PI);
        long bin = lround(m);
        if (fabs(m - bin) > 1e-6 || bin <= 0 || bin >= *M / 2) {
            return 0; /* not on the grid: direct sums */
        }
        *m_lo = bin < *m_lo ? bin : *m_lo;
        *m_hi = bin > *m_hi ? bin : *m_hi;
    }
    return wc.count > 0;
}

/* The band spectra of the rows: bin m - m_lo of row q is the sum over the components in bin m
 * of c_qj e^{i w_j t0} / 2 (summed in the components' order), nf = m_hi - m_lo + 1 bins a
 * row. Kept in memory (rows x nf complex) when small, else in an unlinked temporary file, row q
 * at (q nf) complex values, so that their memory does not grow with the period. */
typedef struct Spectra {
    long nf;
    double* mem; /* rows x nf complex, or NULL */
    int fd;      /* the file, or -1 */
} Spectra;

/* Spectra larger than this are kept in a file. */
#define FB_FORCING_SPECTRA_BYTES ((size_t)4 << 20)

/* Bins b0 .. b0 + n - 1 (from m_lo) of row q into out (n complex). 0, or -1 with errno. */
static int spectra_get(const Spectra* sp, int q, long b0, long n, double* out) {
    size_t at = ((size_t)q * (size_t)sp->nf + (size_t)b0) * 2;
    if (sp->mem) {
        memcpy(out, sp->mem + at, 2 * (size_t)n * sizeof *out);
        return 0;
    }
    size_t want = 2 * (size_t)n * sizeof *out, got = 0;
    while (got < want) {
        ssize_t r =
            pread(sp->fd, (char*)out + got, want - got, (off_t)(at * sizeof *out) + (off_t)got);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            if (r == 0) {
                errno = EIO;
            }
            return -1;
        }
        got += (size_t)r;
    }
    return 0;
}

static void spectra_free(Spectra* sp) {
    free(sp->mem);
    if (sp->fd >= 0) {
        close(sp->fd);
    }
}

/* The spectra of every row, and nonzero[q] = 1 when a c_qj of row q is not zero; counts the nu
 * pairs from outside. In a file, the bins are made in passes of FB_FORCING_FFT_BYTES, each
 * component's amplitudes once, in its pass. */
static fbStatus spectra_make(fbForcing* f, Amplitudes* am, long m_lo, long nf, double T,
                             Spectra* sp, unsigned char* nonzero) {
    const size_t rows = (size_t)f->rows;
    sp->nf = nf;
    sp->mem = NULL;
    sp->fd = -1;
    long pass = nf;
    if (rows * (size_t)nf * 2 * sizeof(double) > FB_FORCING_SPECTRA_BYTES) {
        pass = (long)(FB_FORCING_FFT_BYTES / (rows * 2 * sizeof(double)));
        pass = pass < 1 ? 1 : pass;
        if ((sp->fd = page_file()) < 0) {
            return FB_ERR_IO;
        }
    }
    double* buf = calloc(rows * (size_t)pass * 2, sizeof *buf);
    double* col = malloc(2 * rows * sizeof *col);
    if (!buf || !col) {
        free(buf);
        free(col);
        return FB_ERR_NOMEM;
    }
    fbStatus st = FB_OK;
    for (long b0 = 0; b0 < nf && st == FB_OK; b0 += pass) {
        long n = nf - b0 < pass ? nf - b0 : pass;
        if (b0 > 0) {
            memset(buf, 0, rows * (size_t)pass * 2 * sizeof *buf);
        }
        for (int j = 0; j < f->components; ++j) {
            double w = am->wc.w[j];
            long b = lround(w * T / (2.0 * FB_PI)) - m_lo - b0;
            if (b < 0 || b >= n) {
                continue;
            }
            double ph = w * f->t0;
            double c = cos(ph), s = sin(ph);
            component_column(f, am, j, col, col + rows);
            for (size_t q = 0; q < rows; ++q) {
                double cr = col[q], ci = col[rows + q];
                if (cr != 0.0 || ci != 0.0) {
                    nonzero[q] = 1;
                }
                double* x = buf + (q * (size_t)pass + (size_t)b) * 2;
                x[0] += 0.5 * (cr * c - ci * s);
                x[1] += 0.5 * (cr * s + ci * c);
            }
        }
        for (size_t q = 0; sp->fd >= 0 && q < rows && st == FB_OK; ++q) {
            off_t at = (off_t)((q * (size_t)nf + (size_t)b0) * 2 * sizeof(double));
            if (pwrite_full(sp->fd, buf + q * (size_t)pass * 2, 2 * (size_t)n, at) != 0) {
                st = FB_ERR_IO;
            }
        }
    }
    free(col);
    if (sp->fd < 0) {
        sp->mem = buf;
    } else {
        free(buf);
    }
    return st;
}

/* Samples s0 .. s0 + n - 1 of stored row k of a paged table from v. */
static int page_put(const ForcingTable* tb, size_t k, size_t s0, size_t n, const double* v) {
    const size_t B = FB_FORCING_BLOCK, rows = (size_t)tb->stored;
    while (n > 0) {
        size_t off = s0 % B, len = B - off < n ? B - off : n;
        off_t at = (off_t)((((s0 / B) * rows + k) * B + off) * sizeof(double));
        if (pwrite_full(tb->fd, v, len, at) != 0) {
            return -1;
        }
        s0 += len;
        v += len;
        n -= len;
    }
    return 0;
}

/* The length L of the four-step transform's first stage, M = K L: the largest divisor of M
 * whose R >= 8 rows fit in one buffer (L <= 8192), so that K is small and the second stage
 * writes runs of C = FB_FORCING_FFT_BYTES / (16 K) samples (hundreds) into the table; 0 when it
 * is below 16 (a period with a large prime factor, for which the four-step transform would be
 * slow: one buffer of the period is used instead). */
static long split_period(long M) {
    long L = (long)(FB_FORCING_FFT_BYTES / (8 * sizeof(fftw_complex)));
    L = L < M ? L : M;
    while (L > 1 && M % L != 0) {
        --L;
    }
    return L >= 16 && L < M ? L : 0;
}

/* The four-step transform's plans, buffers and twiddle factors for one period M = K L. */
typedef struct FourStep {
    long M, K, L;
    long R, C;              /* rows r of stage 1, columns l of stage 2 per pass */
    fftw_complex* a;        /* stage 1: R x L */
    fftw_complex* b;        /* stage 2: K x C */
    fftw_plan p1[2], p2[2]; /* full passes and the last, shorter one (NULL when none) */
    long S;                 /* twiddle tables: e^{2 pi i u / M}, u = hi S + lo */
    double *lo, *hi;        /* S and ceil(M / S) complex values */
    double* line;           /* 2 C doubles: one output run, real and imaginary */
    double *xa, *xb; /* FB_FORCING_SPECTRA_RUN complex each: a run of the two rows' spectra */
    int fd;          /* the intermediate K x L values: an unlinked temporary file */
} FourStep;

static void four_step_free(FourStep* fs) {
    for (int i = 0; i < 2; ++i) {
        if (fs->p1[i]) {
            fftw_destroy_plan(fs->p1[i]);
        }
        if (fs->p2[i]) {
            fftw_destroy_plan(fs->p2[i]);
        }
    }
    fftw_free(fs->a);
    fftw_free(fs->b);
    free(fs->lo);
    free(fs->hi);
    free(fs->line);
    free(fs->xa);
    free(fs->xb);
    if (fs->fd >= 0) {
        close(fs->fd);
    }
}

/* Plans and buffers; returns FB_ERR_NOMEM or FB_ERR_IO (errno set) on failure. */
static fbStatus four_step_init(FourStep* fs, long M, long L) {
    memset(fs, 0, sizeof *fs);
    fs->fd = -1;
    fs->M = M;
    fs->L = L;
    fs->K = M / L;
    long K = fs->K;
    fs->R = (long)(FB_FORCING_FFT_BYTES / (sizeof(fftw_complex) * (size_t)L));
    fs->R = fs->R < 1 ? 1 : fs->R > K ? K : fs->R;
    fs->C = (long)(FB_FORCING_FFT_BYTES / (sizeof(fftw_complex) * (size_t)K));
    fs->C = fs->C < 1 ? 1 : fs->C > L ? L : fs->C;
    fs->a = fftw_malloc((size_t)(fs->R * L) * sizeof *fs->a);
    fs->b = fftw_malloc((size_t)(K * fs->C) * sizeof *fs->b);
    fs->S = (long)ceil(sqrt((double)M));
    long nh = (M + fs->S - 1) / fs->S;
    fs->lo = malloc(2 * (size_t)fs->S * sizeof *fs->lo);
    fs->hi = malloc(2 * (size_t)nh * sizeof *fs->hi);
    fs->line = malloc(2 * (size_t)fs->C * sizeof *fs->line);
    fs->xa = malloc(2 * (size_t)FB_FORCING_SPECTRA_RUN * sizeof *fs->xa);
    fs->xb = malloc(2 * (size_t)FB_FORCING_SPECTRA_RUN * sizeof *fs->xb);
    if (!fs->a || !fs->b || !fs->lo || !fs->hi || !fs->line || !fs->xa || !fs->xb) {
        return FB_ERR_NOMEM;
    }
    for (long u = 0; u < fs->S; ++u) {
        double ph = 2.0 * FB_PI * (double)u / (double)M;
        fs->lo[2 * u] = cos(ph);
        fs->lo[2 * u + 1] = sin(ph);
    }
    for (long u = 0; u < nh; ++u) {
        double ph = 2.0 * FB_PI * (double)(u * fs->S) / (double)M;
        fs->hi[2 * u] = cos(ph);
        fs->hi[2 * u + 1] = sin(ph);
    }
    /* Stage 1: R transforms of length L, one after the other; stage 2: C transforms of length
     * K, interleaved (column l' of the K x C buffer at stride C). */
    int n1 = (int)L, n2 = (int)K;
    long r_last = K % fs->R, c_last = L % fs->C;
    fs->p1[0] = fftw_plan_many_dft(1, &n1, (int)fs->R, fs->a, NULL, 1, n1, fs->a, NULL, 1, n1,
                                   FFTW_BACKWARD, FFTW_ESTIMATE);
    fs->p1[1] = r_last ? fftw_plan_many_dft(1, &n1, (int)r_last, fs->a, NULL, 1, n1, fs->a, NULL, 1,
                                            n1, FFTW_BACKWARD, FFTW_ESTIMATE)
                       : NULL;
    fs->p2[0] = fftw_plan_many_dft(1, &n2, (int)fs->C, fs->b, NULL, (int)fs->C, 1, fs->b, NULL,
                                   (int)fs->C, 1, FFTW_BACKWARD, FFTW_ESTIMATE);
    fs->p2[1] = c_last ? fftw_plan_many_dft(1, &n2, (int)c_last, fs->b, NULL, (int)c_last, 1, fs->b,
                                            NULL, (int)c_last, 1, FFTW_BACKWARD, FFTW_ESTIMATE)
                       : NULL;
    if (!fs->p1[0] || (r_last && !fs->p1[1]) || !fs->p2[0] || (c_last && !fs->p2[1])) {
        return FB_ERR_NOMEM;
    }
    fs->fd = page_file();
    return fs->fd >= 0 ? FB_OK : FB_ERR_IO;
}

/* Stage 1 for one pass of rows r0 .. r0 + n - 1: A_r[l] = sum_p H[r + K p] e^{2 pi i p l / L}
 * times e^{2 pi i r l / M}, H = Xa + i Xb on the positive band and its Hermitian mirror
 * conj(Xa) + i conj(Xb) at M - m (rows qa and qb of the spectra; qb < 0: Xb = 0). The band is
 * read in runs of FB_FORCING_SPECTRA_RUN bins, each bin m going to A_{m mod K}[m / K] and its
 * mirror to A_{(M - m) mod K}[(M - m) / K] when they are rows of the pass. Written to the
 * intermediate file, whose columns are kept in passes of C: column pass c holds its K rows one
 * after the other. 0, or -1 with errno set. */
static int four_step_rows(FourStep* fs, long r0, long n, const Spectra* sp, int qa, int qb,
                          long m_lo) {
    const long K = fs->K, L = fs->L, M = fs->M;
    double *xa = fs->xa, *xb = fs->xb;
    memset(fs->a, 0, (size_t)(n * L) * sizeof *fs->a);
    for (long b0 = 0; b0 < sp->nf; b0 += FB_FORCING_SPECTRA_RUN) {
        long cnt = sp->nf - b0 < FB_FORCING_SPECTRA_RUN ? sp->nf - b0 : FB_FORCING_SPECTRA_RUN;
        if (spectra_get(sp, qa, b0, cnt, xa) != 0 ||
            (qb >= 0 && spectra_get(sp, qb, b0, cnt, xb) != 0)) {
            return -1;
        }
        for (long t = 0; t < cnt; ++t) {
            long m = m_lo + b0 + t, mirror = M - m;
            double ar = xa[2 * t], ai = xa[2 * t + 1];
            double br = qb >= 0 ? xb[2 * t] : 0.0, bi = qb >= 0 ? xb[2 * t + 1] : 0.0;
            long i = m % K - r0;
            if (i >= 0 && i < n) { /* the positive band */
                fftw_complex* A = fs->a + i * L + m / K;
                (*A)[0] = ar - bi;
                (*A)[1] = ai + br;
            }
            i = mirror % K - r0;
            if (i >= 0 && i < n) { /* its mirror */
                fftw_complex* A = fs->a + i * L + mirror / K;
                (*A)[0] = ar + bi;
                (*A)[1] = br - ai;
            }
        }
    }
    fftw_execute(n == fs->R ? fs->p1[0] : fs->p1[1]);
    for (long i = 0; i < n; ++i) {
        long r = r0 + i;
        fftw_complex* A = fs->a + i * L;
        for (long l = 1; l < L; ++l) {
            long u = (r * l) % M;
            const double* h = fs->hi + 2 * (u / fs->S);
            const double* g = fs->lo + 2 * (u % fs->S);
            double tr = h[0] * g[0] - h[1] * g[1], ti = h[0] * g[1] + h[1] * g[0];
            double ar = A[l][0], ai = A[l][1];
            A[l][0] = ar * tr - ai * ti;
            A[l][1] = ar * ti + ai * tr;
        }
    }
    struct iovec iov[64];
    for (long c0 = 0; c0 < L; c0 += fs->C) {
        long cc = L - c0 < fs->C ? L - c0 : fs->C;
        off_t at = (off_t)((size_t)(K * c0 + r0 * cc) * sizeof(fftw_complex));
        for (long i0 = 0; i0 < n; i0 += 64) {
            long ni = n - i0 < 64 ? n - i0 : 64;
            size_t total = 0;
            for (long i = 0; i < ni; ++i) {
                iov[i].iov_base = fs->a + (i0 + i) * L + c0;
                iov[i].iov_len = (size_t)cc * sizeof(fftw_complex);
                total += iov[i].iov_len;
            }
            off_t at_i = at + (off_t)((size_t)(i0 * cc) * sizeof(fftw_complex));
            if (pwritev(fs->fd, iov, (int)ni, at_i) != (ssize_t)total) {
                for (long i = 0; i < ni; ++i) { /* a short write: each row on its own */
                    if (pwrite_full(fs->fd, (const double*)(fs->a + (i0 + i) * L + c0),
                                    2 * (size_t)cc,
                                    at_i + (off_t)((size_t)(i * cc) * sizeof(fftw_complex))) != 0) {
                        return -1;
                    }
                }
            }
        }
    }
    return 0;
}

/* Stage 2 for the columns c0 .. c0 + n - 1: z[l + L b] = sum_r A_r[l] e^{2 pi i r b / K}, its
 * real part sample l + L b of stored row ka, its imaginary part of row kb (kb < 0: none). */
static int four_step_columns(FourStep* fs, const ForcingTable* tb, long c0, long n, int ka,
                             int kb) {
    const long K = fs->K, L = fs->L;
    size_t want = (size_t)(K * n) * sizeof(fftw_complex), got = 0;
    off_t at = (off_t)((size_t)(K * c0) * sizeof(fftw_complex));
    while (got < want) {
        ssize_t r = pread(fs->fd, (char*)fs->b + got, want - got, at + (off_t)got);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            if (r == 0) {
                errno = EIO;
            }
            return -1;
        }
        got += (size_t)r;
    }
    fftw_execute(n == fs->C ? fs->p2[0] : fs->p2[1]);
    double *re = fs->line, *im = fs->line + fs->C;
    for (long b = 0; b < K; ++b) {
        fftw_complex* z = fs->b + b * n;
        for (long i = 0; i < n; ++i) {
            re[i] = z[i][0];
            im[i] = z[i][1];
        }
        size_t s0 = (size_t)(c0 + L * b);
        if (page_put(tb, (size_t)ka, s0, (size_t)n, re) != 0 ||
            (kb >= 0 && page_put(tb, (size_t)kb, s0, (size_t)n, im) != 0)) {
            return -1;
        }
    }
    return 0;
}

/* A paged table by the four-step transform of pairs of rows (a + i b: both real, so one
 * complex transform gives two), with buffers of FB_FORCING_FFT_BYTES whatever the period.
 * Returns 0, or -1 with errno (or ENOMEM) set. */
static int synthesise_four_step(const ForcingTable* tb, long M, long L, const Spectra* sp,
                                long m_lo) {
    FourStep fs;
    fbStatus st = four_step_init(&fs, M, L);
    if (st != FB_OK) {
        if (st == FB_ERR_NOMEM) {
            errno = ENOMEM;
        }
        four_step_free(&fs);
        return -1;
    }
    int rc = 0;
    for (int k = 0; k < tb->stored && rc == 0; k += 2) {
        int kb = k + 1 < tb->stored ? k + 1 : -1;
        int qa = tb->row[k], qb = kb >= 0 ? tb->row[kb] : -1;
        for (long r0 = 0; r0 < fs.K && rc == 0; r0 += fs.R) {
            rc = four_step_rows(&fs, r0, fs.K - r0 < fs.R ? fs.K - r0 : fs.R, sp, qa, qb, m_lo);
        }
        for (long c0 = 0; c0 < fs.L && rc == 0; c0 += fs.C) {
            rc = four_step_columns(&fs, tb, c0, fs.L - c0 < fs.C ? fs.L - c0 : fs.C, k, kb);
        }
    }
    int e = errno;
    four_step_free(&fs);
    errno = e;
    return rc;
}

/* A table by whole-period transforms of the stored rows' spectra: rows in groups of 8 into a
 * table in memory, one at a time into a paged one (its buffer then one period). Returns 0, or
 * -1 with errno set (a failed write or read). */
static int synthesise_whole(const ForcingTable* tb, long M, const Spectra* sp, long m_lo,
                            int* nomem) {
    const int paged = tb->fd >= 0;
    const size_t GROUP = paged ? 1 : 8;
    size_t half = (size_t)M / 2 + 1, stride = ((size_t)M + 7) / 8 * 8;
    fftw_complex* X = fftw_malloc(half * sizeof *X);
    double* y = fftw_malloc(GROUP * stride * sizeof *y);
    fftw_plan plan = X && y ? fftw_plan_dft_c2r_1d((int)M, X, y, FFTW_ESTIMATE) : NULL;
    if (!plan) {
        fftw_free(X);
        fftw_free(y);
        *nomem = 1;
        return -1;
    }
    /* Row q: y[s] = sum_j Re[c_qj e^{i w_j (t0 + s dt)}]; with X[m] = c e^{i w t0} / 2 the
     * Hermitian c2r transform gives exactly that. The table is time major (kept column k of
     * sample s at values[s stored + k]), so that a step reads its rows from one stretch of
     * memory. */
    const size_t rows = (size_t)tb->stored;
    int rc = 0;
    for (size_t q0 = 0; q0 < rows && rc == 0; q0 += GROUP) {
        size_t count = rows - q0 < GROUP ? rows - q0 : GROUP;
        for (size_t g = 0; g < count; ++g) {
            memset(X, 0, half * sizeof *X);
            if (spectra_get(sp, tb->row[q0 + g], 0, sp->nf, (double*)(X + m_lo)) != 0) {
                rc = -1;
                break;
            }
            fftw_execute_dft_c2r(plan, X, y + g * stride);
        }
        if (rc != 0) {
            break;
        }
        if (paged) {
            rc = page_write(tb, M, q0, count, y, stride);
            continue;
        }
        for (size_t s = 0; s < (size_t)M; ++s) {
            double* row = tb->values + s * rows + q0;
            for (size_t g = 0; g < count; ++g) {
                row[g] = y[g * stride + s];
            }
        }
    }
    int e = errno;
    fftw_destroy_plan(plan);
    fftw_free(X);
    fftw_free(y);
    errno = e;
    return rc;
}

/* The FFT path: the band spectra of the rows, the rows that are not zero kept, each one's
 * repeat period synthesised into the table (key: the table's, taken over). */
static fbStatus synthesise(fbForcing* f, Amplitudes* am, long M, long m_lo, long m_hi,
                           TableKey* key, char* msg, size_t msg_size) {
    Spectra sp = {0, NULL, -1};
    unsigned char* nonzero = calloc((size_t)f->rows, 1);
    ForcingTable* tb = calloc(1, sizeof *tb);
    fbStatus st = tb && nonzero ? FB_OK : FB_ERR_NOMEM;
    const char* action = "write";
    if (tb) {
        tb->refs = 1;
        tb->fd = -1;
        tb->key = *key;
        memset(key, 0, sizeof *key);
        tb->row = malloc((size_t)f->rows * sizeof *tb->row);
        st = tb->row ? st : FB_ERR_NOMEM;
    }
    if (st == FB_OK) {
        st = spectra_make(f, am, m_lo, m_hi - m_lo + 1, fb_waves_repeat_period(f->waves), &sp,
                          nonzero);
        tb->nu_outside = am->nu_outside;
    }
    for (int q = 0; st == FB_OK && q < f->rows; ++q) {
        if (nonzero[q]) {
            tb->row[tb->stored++] = q;
        }
    }
    free(nonzero);
    int paged = 0;
    if (st == FB_OK) {
        size_t n = (size_t)(tb->stored > 0 ? tb->stored : 1);
        paged = n * (size_t)M * sizeof(double) > FB_FORCING_PAGE_BYTES;
        if (!paged) {
            tb->values = table_alloc(n * (size_t)M);
            st = tb->values ? FB_OK : FB_ERR_NOMEM;
        } else if ((tb->fd = page_file()) < 0) {
            st = FB_ERR_IO; /* its message below */
            action = "create";
        }
    }
    if (st == FB_OK) {
        long L = paged ? split_period(M) : 0;
        int nomem = 0;
        int rc = L > 0 ? synthesise_four_step(tb, M, L, &sp, m_lo)
                       : synthesise_whole(tb, M, &sp, m_lo, &nomem);
        st = rc == 0 ? FB_OK : nomem || errno == ENOMEM ? FB_ERR_NOMEM : FB_ERR_IO;
    }
    int e = errno;
    spectra_free(&sp);
    if (st != FB_OK) {
        table_release(tb);
        if (st == FB_ERR_IO) {
            return fb_fail(FB_ERR_IO, msg, msg_size,
                           "cannot %s the wave channels' temporary file in %s: %s", action,
                           getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", strerror(e));
        }
        return st;
    }
    f->shared = tb;
    f->period = M;
    f->nu_outside = tb->nu_outside;
    return FB_OK;
}

fbStatus fb_forcing_create(const fbDeck* deck, const fbPontoonDef* pontoon, const fbWaterDef* water,
                           const fbBodyDef* body, const fbSimDef* def, const fbWaves* waves,
                           int probes, const double* px, const double* py,
                           const unsigned char* pregion, const fbForcing* like, fbForcing** out,
                           char* msg, size_t msg_size) {
    *out = NULL;
    const fbCells* cells = fb_deck_cells(deck);
    fbForcing* f = calloc(1, sizeof *f);
    if (!f) {
        return fb_fail(FB_ERR_NOMEM, msg, msg_size,
                       "out of memory for the wave channels of the body");
    }
    f->waves = waves;
    f->cells = cells->count;
    f->probes = probes;
    f->rows = FB_FORCING_MAX_CHANNELS + cells->count + 1 + probes;
    f->dt = def->dt;
    f->t0 = -floor(def->ramp / def->dt + 0.5) * def->dt;
    f->lever = 0.5 * pontoon->draft;
    double volume = fb_plan_area(pontoon) * pontoon->draft;
    f->inertia[0] = water->density * volume + body->added_mass[0];
    f->inertia[1] = water->density * volume + body->added_mass[7];
    f->excitation = body->excitation == FB_EXCITATION_BUILTIN ? 1
                    : body->excitation == FB_EXCITATION_WAMIT ? 2
                                                              : 0;
    if (f->excitation == 2 && !(body->wamit && body->wamit->has_excitation)) {
        free(f);
        return fb_fail(FB_ERR_INVALID, msg, msg_size,
                       "hydro.excitation: wamit needs the excitation file (.3) of hydro.wamit");
    }
    Amplitudes am;
    memset(&am, 0, sizeof am);
    am.cells = cells;
    am.probes = probes;
    am.px = px;
    am.py = py;
    am.pregion = pregion;
    am.wamit = body->wamit;
    if (waves) {
        am.wc = fb_waves_components(waves);
    }
    f->components = am.wc.count;
    am.nu_per_component = fb_deck_nu_mode(deck) == FB_NU_PER_COMPONENT && am.wc.count > 0;
    am.heading = def->heading;
    am.theta = (def->heading - 90.0) * FB_PI / 180.0;
    am.position[0] = def->position[0];
    am.position[1] = def->position[1];
    am.depth = waves ? fb_waves_depth(waves) : 0.0;
    am.rg = water->density * water->gravity;
    am.draft = pontoon->draft;

    long M = 0, m_lo = 0, m_hi = 0;
    fbStatus st = FB_OK;
    if (waves && am.wc.count > 0 && on_grid(f, waves, &M, &m_lo, &m_hi)) {
        /* The FFT path: the table of `like` when it is a function of the same inputs (the same
         * numbers), else synthesised; the amplitudes are not kept. */
        TableKey key;
        st = key_make(f, &am, def, water, &key);
        if (st == FB_OK && like && like->shared && key_equal(&key, &like->shared->key)) {
            f->shared = like->shared;
            f->shared->refs++;
            f->period = like->period;
            f->nu_outside = like->shared->nu_outside;
            free(key.geometry);
            free(key.region);
        } else if (st == FB_OK) {
            st = synthesise(f, &am, M, m_lo, m_hi, &key, msg, msg_size);
            free(key.geometry);
            free(key.region);
        }
    } else {
        st = amplitudes_keep(f, &am);
        f->nu_outside = am.nu_outside;
    }
    if (st != FB_OK) {
        fb_forcing_destroy(f);
        return st == FB_ERR_NOMEM
                   ? fb_fail(st, msg, msg_size, "out of memory for the wave channels of the body")
                   : st;
    }
    *out = f;
    return FB_OK;
}

void fb_forcing_destroy(fbForcing* f) {
    if (!f) {
        return;
    }
    table_release(f->shared);
    free(f->w);
    free(f->cr);
    free(f->ci);
    free(f);
}

long fb_forcing_nu_outside(const fbForcing* f) {
    return f->nu_outside;
}

int fb_forcing_channel_count(const fbForcing* f) {
    (void)f;
    return FB_FORCING_MAX_CHANNELS;
}

fbStatus fb_forcing_cursor_create(const fbForcing* f, fbForcingCursor** out) {
    fbForcingCursor* c = calloc(1, sizeof *c);
    if (!c) {
        return FB_ERR_NOMEM;
    }
    c->n = -1;
    c->block = -1;
    if (f->shared && f->shared->fd >= 0) {
        c->page = malloc((size_t)FB_FORCING_BLOCK * (size_t)f->shared->stored * sizeof *c->page);
        if (!c->page) {
            free(c);
            return FB_ERR_NOMEM;
        }
    }
    if (f->period == 0) { /* the direct sums' phasors */
        size_t J = (size_t)(f->components > 0 ? f->components : 1);
        c->zr = calloc(J, sizeof *c->zr);
        c->zi = calloc(J, sizeof *c->zi);
        c->rr = calloc(J, sizeof *c->rr);
        c->ri = calloc(J, sizeof *c->ri);
        if (!c->zr || !c->zi || !c->rr || !c->ri) {
            fb_forcing_cursor_destroy(c);
            return FB_ERR_NOMEM;
        }
        for (int j = 0; j < f->components; ++j) {
            c->rr[j] = cos(f->w[j] * f->dt);
            c->ri[j] = sin(f->w[j] * f->dt);
        }
    }
    *out = c;
    return FB_OK;
}

void fb_forcing_cursor_destroy(fbForcingCursor* c) {
    if (!c) {
        return;
    }
    free(c->page);
    free(c->zr);
    free(c->zi);
    free(c->rr);
    free(c->ri);
    free(c);
}

/* Reads block b of a paged table into the cursor (one read; a failed read, which only a broken
 * disk gives for a file just written, leaves NaN, which the solver reports as a non-finite
 * state). */
static void page_read(const fbForcing* f, fbForcingCursor* c, long b) {
    const ForcingTable* tb = f->shared;
    const size_t B = FB_FORCING_BLOCK, rows = (size_t)tb->stored;
    size_t s0 = (size_t)b * B, len = (size_t)f->period - s0 < B ? (size_t)f->period - s0 : B;
    size_t want = ((rows - 1) * B + len) * sizeof(double), got = 0;
    off_t offset = (off_t)((size_t)b * rows * B * sizeof(double));
    while (got < want) {
        ssize_t r = pread(tb->fd, (char*)c->page + got, want - got, offset + (off_t)got);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            for (size_t i = 0; i < rows * B; ++i) {
                c->page[i] = NAN;
            }
            break;
        }
        got += (size_t)r;
    }
    c->block = b;
}

void fb_forcing_at(const fbForcing* f, fbForcingCursor* c, long n, double* channels, double* zeta) {
    memset(channels, 0, FB_FORCING_MAX_CHANNELS * sizeof channels[0]);
    memset(zeta, 0, (size_t)(f->cells + 1 + f->probes) * sizeof zeta[0]);
    if (f->components == 0) {
        return;
    }

    double t = f->t0 + n * f->dt;
    double ramp = fb_waves_ramp_factor(f->waves, t);

    /* The FFT path: read the synthesised period. */
    if (f->period > 0) {
        const ForcingTable* tb = f->shared;
        long s = n % f->period;
        const double* row;
        size_t step = 1; /* between a sample's rows: 1 in memory, a block on a page */
        if (tb->values) {
            row = tb->values + (size_t)s * (size_t)tb->stored;
        } else {
            if (c->block != s / FB_FORCING_BLOCK) {
                page_read(f, c, s / FB_FORCING_BLOCK);
            }
            row = c->page + s % FB_FORCING_BLOCK;
            step = FB_FORCING_BLOCK;
        }
        for (int k = 0; k < tb->stored; ++k) {
            int q = tb->row[k];
            double v = ramp * row[(size_t)k * step];
            if (q < FB_FORCING_MAX_CHANNELS) {
                channels[q] = v;
            } else {
                zeta[q - FB_FORCING_MAX_CHANNELS] = v;
            }
        }
        return;
    }

    /* The phasors at t_n: rotated from the previous step, or recomputed exactly. */
    const int J = f->components;
    if (c->n >= 0 && n == c->n + 1 && n % FB_FORCING_ANCHOR != 0) {
        for (int j = 0; j < J; ++j) {
            double zr = c->zr[j] * c->rr[j] - c->zi[j] * c->ri[j];
            double zi = c->zr[j] * c->ri[j] + c->zi[j] * c->rr[j];
            c->zr[j] = zr;
            c->zi[j] = zi;
        }
    } else {
        for (int j = 0; j < J; ++j) {
            c->zr[j] = cos(f->w[j] * t);
            c->zi[j] = sin(f->w[j] * t);
        }
    }
    c->n = n;

    /* Each row: r(t) sum_j Re[c_qj z_j]. */
    for (int q = 0; q < f->rows; ++q) {
        const double* cr = f->cr + (size_t)q * (size_t)J;
        const double* ci = f->ci + (size_t)q * (size_t)J;
        double sum = 0.0;
        for (int j = 0; j < J; ++j) {
            sum += cr[j] * c->zr[j] - ci[j] * c->zi[j];
        }
        if (q < FB_FORCING_MAX_CHANNELS) {
            channels[q] = ramp * sum;
        } else {
            zeta[q - FB_FORCING_MAX_CHANNELS] = ramp * sum;
        }
    }
}

void fb_forcing_loads(const fbForcing* f, const double* ch, double exc[6], double u[2]) {
    u[0] = ch[FB_CH_VEL_X];
    u[1] = ch[FB_CH_VEL_Y];
    if (f->excitation == 2) {
        for (int d = 0; d < 6; ++d) {
            exc[d] = ch[FB_CH_EXC + d];
        }
        return;
    }
    /* Horizontal inertia (Froude-Krylov plus added mass) at mid-draft, and its moments. */
    double fx = f->inertia[0] * ch[FB_CH_ACC_X];
    double fy = f->inertia[1] * ch[FB_CH_ACC_Y];
    exc[0] = fx;
    exc[1] = fy;
    exc[2] = ch[FB_CH_FK_FZ];
    exc[3] = ch[FB_CH_FK_MX] + f->lever * fy;
    exc[4] = ch[FB_CH_FK_MY] - f->lever * fx;
    exc[5] = 0.0;
    u[0] = ch[FB_CH_VEL_X];
    u[1] = ch[FB_CH_VEL_Y];
}

int fb_forcing_row_count(const fbForcing* f) {
    return f->rows;
}

int fb_forcing_component_count(const fbForcing* f) {
    return f->components;
}

double fb_forcing_component(const fbForcing* f, int j, double* re, double* im) {
    if (!f->cr) { /* synthesised: the amplitudes made again from the table's inputs */
        fbCells cells;
        Amplitudes am;
        amplitudes_of_key(&f->shared->key, &cells, &am);
        component_column(f, &am, j, re, im);
        return am.wc.w[j];
    }
    const size_t J = (size_t)f->components;
    for (int q = 0; q < f->rows; ++q) {
        re[q] = f->cr[(size_t)q * J + (size_t)j];
        im[q] = f->ci[(size_t)q * J + (size_t)j];
    }
    return f->w[j];
}
