/* results.nc: the sweep's results as NetCDF-4 with CF conventions (written atomically under a
 * temporary name), and read back for `freeboard stats`. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <netcdf.h>
#include <netcdf_mem.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sweepdata.h"
#include "ncout.h"

/* The CF units of a case key (its schema's unit; none: "1"). */
static const char* key_units(const char* key) {
    const char* u = fb_case_key_unit(key);
    return !u ? "1" : strcmp(u, "deg") == 0 ? "degree" : u;
}

int sd_write_nc(const SweepData* d, const char* path, const char* history, char* msg,
                size_t msg_size) {
    char coords[2048] = "case_name", name[160], buf[512];
    int nc = -1, dim_case, dim_group, dim_loads, dims[2];
    int v_case, v_name, v_status, v_error, v_group, v_gnum, v_glabel, v_loads;
    int v_coord[SD_MAX_COORDS], v_gcoord[SD_MAX_COORDS], v_data[SD_VARS];
    int v_gstat[SD_QUANTITIES][SD_GSTATS];
    int dim_pontoon = -1, dim_station = -1, v_pnum = -1, v_snum = -1;
    int v_pvar[SD_PVARS], v_svar[SD_SVARS], v_bmax[2 * SD_QUANTITIES];
    /* Built in memory, then written by freeboard's atomic writer: HDF5 never writes the disk
     * itself (on a full disk its failed close left its state corrupt: a crash at exit). */

    /* Dimensions and global attributes. */
    NC(nc_create_mem(path, NC_NETCDF4, 1 << 20, &nc));
    NC(nc_def_dim(nc, "case", (size_t)d->cases, &dim_case));
    NC(nc_def_dim(nc, "group", (size_t)d->groups, &dim_group));
    NC(nc_def_dim(nc, "loads", 2, &dim_loads));
    NC(nc_out_text(nc, NC_GLOBAL, "Conventions", "CF-1.8"));
    NC(nc_out_text(nc, NC_GLOBAL, "title",
                   "freeboard sweep: results per case and per group of seeds"));
    snprintf(buf, sizeof buf, "freeboard %s", FB_VERSION_STRING);
    NC(nc_out_text(nc, NC_GLOBAL, "source", buf));
    NC(nc_out_text(nc, NC_GLOBAL, "history", history));
    NC(nc_out_text(nc, NC_GLOBAL, "references", "docs/theory.md, Sweeps and extreme statistics"));

    /* The case dimension's coordinate and the per-case identification. */
    NC(nc_def_var(nc, "case", NC_INT, 1, &dim_case, &v_case));
    NC(nc_out_text(nc, v_case, "long_name", "case number"));
    NC(nc_out_text(nc, v_case, "units", "1"));
    NC(nc_def_var(nc, "case_name", NC_STRING, 1, &dim_case, &v_name));
    NC(nc_out_text(nc, v_name, "long_name", "case name (its directory under cases/)"));
    NC(nc_def_var(nc, "status", NC_BYTE, 1, &dim_case, &v_status));
    NC(nc_out_text(nc, v_status, "long_name", "case status"));
    signed char flags[3] = {0, 1, 2};
    NC(nc_put_att_schar(nc, v_status, "flag_values", NC_BYTE, 3, flags));
    NC(nc_out_text(nc, v_status, "flag_meanings", "finished failed missing"));
    NC(nc_def_var(nc, "error", NC_STRING, 1, &dim_case, &v_error));
    NC(nc_out_text(nc, v_error, "long_name", "error of a failed case"));
    NC(nc_def_var(nc, "case_group", NC_INT, 1, &dim_case, &v_group));
    NC(nc_out_text(nc, v_group, "long_name", "group of seeds the case belongs to"));
    NC(nc_out_text(nc, v_group, "units", "1"));

    /* The sweep axes as auxiliary coordinates, per case and per group. */
    for (int i = 0; i < d->coord_count; ++i) {
        const SdCoord* co = &d->coord[i];
        NC(nc_def_var(nc, co->name, co->numeric ? NC_DOUBLE : NC_STRING, 1, &dim_case,
                      &v_coord[i]));
        snprintf(buf, sizeof buf, "case key %s (sweep axis %s)", co->key, co->axis);
        NC(nc_out_text(nc, v_coord[i], "long_name", buf));
        if (co->numeric) {
            NC(nc_out_text(nc, v_coord[i], "units", key_units(co->key)));
        }
        NC(nc_out_text(nc, v_coord[i], "case_key", co->key));
        NC(nc_out_text(nc, v_coord[i], "sweep_axis", co->axis));
        NC(nc_put_att_int(nc, v_coord[i], "seed_axis", NC_INT, 1, &co->is_seed));
        size_t n = strlen(coords);
        snprintf(coords + n, sizeof coords - n, " %s", co->name);
        v_gcoord[i] = -1;
        if (!co->is_seed) {
            snprintf(name, sizeof name, "group_%s", co->name);
            NC(nc_def_var(nc, name, co->numeric ? NC_DOUBLE : NC_STRING, 1, &dim_group,
                          &v_gcoord[i]));
            NC(nc_out_text(nc, v_gcoord[i], "long_name", buf));
            if (co->numeric) {
                NC(nc_out_text(nc, v_gcoord[i], "units", key_units(co->key)));
            }
        }
    }
    NC(nc_out_text(nc, NC_GLOBAL, "sweep_coordinates", coords + strlen("case_name")));

    /* Per-case statistics. */
    for (int v = 0; v < SD_VARS; ++v) {
        SdVarInfo info;
        v_data[v] = -1;
        if (!sd_var_applies(d, v)) {
            continue;
        }
        sd_var_info(v, &info);
        NC(nc_def_var(nc, info.name, NC_DOUBLE, 1, &dim_case, &v_data[v]));
        NC(nc_out_text(nc, v_data[v], "long_name", info.long_name));
        NC(nc_out_text(nc, v_data[v], "units", info.units));
        NC(nc_out_text(nc, v_data[v], "coordinates", coords));
    }

    /* A bridge: the bridge-wide maxima per case, and the pontoon and station dimensions with
     * their variables. */
    if (d->bridge) {
        NC(nc_out_text(nc, NC_GLOBAL, "freeboard_bridge",
                       "per-pontoon (pontoon) and per-girder-station (station) variables"));
        for (int b = 0; b < 2; ++b) {
            for (int q = 0; q < SD_QUANTITIES; ++q) {
                const SdQuantity* Q = sd_quantity(d, q);
                int* var = &v_bmax[b * SD_QUANTITIES + q];
                snprintf(name, sizeof name, "%s%s_max", b ? "baseline_" : "", Q->name);
                NC(nc_def_var(nc, name, NC_DOUBLE, 1, &dim_case, var));
                snprintf(buf, sizeof buf, "%s%s", Q->long_name,
                         b ? ", without water-on-deck loads" : "");
                NC(nc_out_text(nc, *var, "long_name", buf));
                NC(nc_out_text(nc, *var, "units", Q->units));
                NC(nc_out_text(nc, *var, "coordinates", coords));
            }
        }
        NC(nc_def_dim(nc, "pontoon", (size_t)d->pontoons, &dim_pontoon));
        NC(nc_def_dim(nc, "station", (size_t)d->stations, &dim_station));
        NC(nc_def_var(nc, "pontoon", NC_INT, 1, &dim_pontoon, &v_pnum));
        NC(nc_out_text(nc, v_pnum, "long_name", "pontoon number, from the girder's start"));
        NC(nc_out_text(nc, v_pnum, "units", "1"));
        NC(nc_def_var(nc, "station", NC_INT, 1, &dim_station, &v_snum));
        NC(nc_out_text(nc, v_snum, "long_name", "girder station number (bridge.force_stations)"));
        NC(nc_out_text(nc, v_snum, "units", "1"));
        for (int v = 0; v < SD_PVARS + SD_SVARS; ++v) {
            SdVarInfo info;
            int pv = v < SD_PVARS;
            int* var = pv ? &v_pvar[v] : &v_svar[v - SD_PVARS];
            if (pv) {
                sd_pvar_info(v, &info);
            } else {
                sd_svar_info(v - SD_PVARS, &info);
            }
            dims[0] = dim_case;
            dims[1] = pv ? dim_pontoon : dim_station;
            NC(nc_def_var(nc, info.name, NC_DOUBLE, 2, dims, var));
            NC(nc_out_text(nc, *var, "long_name", info.long_name));
            NC(nc_out_text(nc, *var, "units", info.units));
        }
    }

    /* Per-group statistics over (group, loads). */
    NC(nc_def_var(nc, "group", NC_INT, 1, &dim_group, &v_gnum));
    NC(nc_out_text(nc, v_gnum, "long_name",
                   "group of seeds (same sea state, heading and other axes)"));
    NC(nc_out_text(nc, v_gnum, "units", "1"));
    NC(nc_def_var(nc, "group_label", NC_STRING, 1, &dim_group, &v_glabel));
    NC(nc_out_text(nc, v_glabel, "long_name", "the group's axis values"));
    NC(nc_def_var(nc, "loads", NC_STRING, 1, &dim_loads, &v_loads));
    NC(nc_out_text(nc, v_loads, "long_name", "with or without the water-on-deck loads (baseline)"));
    dims[0] = dim_group;
    dims[1] = dim_loads;
    for (int q = 0; q < SD_QUANTITIES; ++q) {
        const SdQuantity* Q = sd_quantity(d, q);
        for (int k = 0; k < SD_GSTATS; ++k) {
            snprintf(name, sizeof name, "extreme_%s_%s", Q->name, sd_gstat_name(k));
            NC(nc_def_var(nc, name, NC_DOUBLE, 2, dims, &v_gstat[q][k]));
            snprintf(buf, sizeof buf, "%s: %s", Q->long_name, sd_gstat_long_name(k));
            NC(nc_out_text(nc, v_gstat[q][k], "long_name", buf));
            NC(nc_out_text(nc, v_gstat[q][k], "units",
                           sd_gstat_is_count(k)  ? "1"
                           : sd_gstat_is_rate(k) ? "h-1"
                                                 : Q->units));
            NC(nc_out_text(nc, v_gstat[q][k], "coordinates", "group_label loads"));
        }
    }
    NC(nc_enddef(nc));

    /* The values. */
    {
        long nc_cases = d->cases > 0 ? d->cases : 1;
        int* ints = malloc((size_t)nc_cases * sizeof *ints);
        signed char* bytes = malloc((size_t)nc_cases);
        const char** strs =
            malloc((size_t)(nc_cases > d->groups ? nc_cases : d->groups + 1) * sizeof *strs);
        double* g = malloc((size_t)(d->groups * 2 + 1) * sizeof *g);
        int ok = ints && bytes && strs && g, st = NC_NOERR;
        for (long c = 0; ok && c < d->cases; ++c) {
            ints[c] = (int)c;
            bytes[c] = (signed char)d->status[c];
            strs[c] = d->name[c];
        }
        if (ok && d->cases > 0) {
            st = st ? st : nc_put_var_int(nc, v_case, ints);
            st = st ? st : nc_put_var_schar(nc, v_status, bytes);
            st = st ? st : nc_put_var_string(nc, v_name, strs);
            for (long c = 0; c < d->cases; ++c) {
                strs[c] = d->error[c];
                ints[c] = (int)d->group[c];
            }
            st = st ? st : nc_put_var_string(nc, v_error, strs);
            st = st ? st : nc_put_var_int(nc, v_group, ints);
            for (int i = 0; i < d->coord_count; ++i) {
                if (d->coord[i].numeric) {
                    st = st ? st : nc_put_var_double(nc, v_coord[i], d->coord[i].number);
                } else {
                    for (long c = 0; c < d->cases; ++c) {
                        strs[c] = d->coord[i].text[c];
                    }
                    st = st ? st : nc_put_var_string(nc, v_coord[i], strs);
                }
            }
            for (int v = 0; v < SD_VARS; ++v) {
                if (v_data[v] >= 0) {
                    st = st ? st : nc_put_var_double(nc, v_data[v], d->var[v]);
                }
            }
        }
        if (ok && d->bridge) {
            /* The pontoon and station numbers, the maxima, the per-pontoon and per-station
             * values (case-major, as the dimensions). */
            int* num = malloc((size_t)(d->pontoons + d->stations + 1) * sizeof *num);
            for (int i = 0; num && i < d->pontoons + d->stations; ++i) {
                num[i] = i < d->pontoons ? i + 1 : i - d->pontoons + 1;
            }
            if (!num) {
                st = st ? st : NC_ENOMEM;
            } else {
                st = st || !d->pontoons ? st : nc_put_var_int(nc, v_pnum, num);
                st = st || !d->stations ? st : nc_put_var_int(nc, v_snum, num + d->pontoons);
            }
            free(num);
            for (int v = 0; d->cases > 0 && v < 2 * SD_QUANTITIES; ++v) {
                st = st ? st : nc_put_var_double(nc, v_bmax[v], d->bmax[v]);
            }
            for (int v = 0; d->cases > 0 && d->pontoons > 0 && v < SD_PVARS; ++v) {
                st = st ? st : nc_put_var_double(nc, v_pvar[v], d->pvar[v]);
            }
            for (int v = 0; d->cases > 0 && d->stations > 0 && v < SD_SVARS; ++v) {
                st = st ? st : nc_put_var_double(nc, v_svar[v], d->svar[v]);
            }
        }
        if (ok && d->groups > 0) {
            /* Groups: numbers, labels, coordinates from their first case, statistics. */
            for (long k = 0; k < d->groups; ++k) {
                g[k] = (double)k;
            }
            for (long k = 0; k < d->groups; ++k) {
                ints[k] = (int)k;
            }
            st = st ? st : nc_put_var_int(nc, v_gnum, ints);
            for (long k = 0; k < d->groups; ++k) {
                strs[k] = d->group_label[k];
            }
            st = st ? st : nc_put_var_string(nc, v_glabel, strs);
            for (int i = 0; i < d->coord_count; ++i) {
                if (v_gcoord[i] < 0) {
                    continue;
                }
                for (long k = 0; k < d->groups; ++k) {
                    long first = d->group_first[k] >= 0 ? d->group_first[k] : 0;
                    g[k] = d->coord[i].number[first];
                    strs[k] = d->coord[i].text[first];
                }
                st = st                    ? st
                     : d->coord[i].numeric ? nc_put_var_double(nc, v_gcoord[i], g)
                                           : nc_put_var_string(nc, v_gcoord[i], strs);
            }
            for (int q = 0; q < SD_QUANTITIES; ++q) {
                for (int k = 0; k < SD_GSTATS; ++k) {
                    for (long gr = 0; gr < d->groups; ++gr) {
                        g[2 * gr] = sd_gstats(d, gr, q, 0)->v[k];
                        g[2 * gr + 1] = sd_gstats(d, gr, q, 1)->v[k];
                    }
                    st = st ? st : nc_put_var_double(nc, v_gstat[q][k], g);
                }
            }
        }
        const char* loads[2] = {"with", "without"};
        st = st ? st : nc_put_var_string(nc, v_loads, loads);
        free(ints);
        free(bytes);
        free(strs);
        free(g);
        if (!ok) {
            snprintf(msg, msg_size, "%s: out of memory", path);
            goto fail;
        }
        NC(st);
    }
    /* The file's bytes from memory (closed once, whether or not the close succeeds), then on
     * disk under a temporary name, in place only when complete. */
    NC_memio mem = {0, NULL, 0};
    int closing = nc;
    nc = -1;
    NC(nc_close_memio(closing, &mem));
    fbAtomicFile file;
    int ok = fb_atomic_open(&file, path, msg, msg_size) == FB_OK;
    if (ok &&
        (fwrite(mem.memory, 1, mem.size, file.stream) != mem.size || fflush(file.stream) != 0)) {
        /* The system's reason (a full disk), which the stream's error flag does not keep. */
        int err = errno;
        fb_atomic_abort(&file);
        snprintf(msg, msg_size, "cannot write '%s': %s", path, strerror(err));
        ok = 0;
    } else if (ok) {
        ok = fb_atomic_commit(&file, msg, msg_size) == FB_OK;
    }
    free(mem.memory);
    return ok ? 0 : -1;

fail:
    if (nc >= 0) {
        NC_memio lost = {0, NULL, 0};
        if (nc_close_memio(nc, &lost) == NC_NOERR) {
            free(lost.memory);
        }
    }
    return -1;
}

/* Reads a string variable into fixed-size texts. */
static int get_strings(int nc, const char* var_name, long n, char* out, size_t width) {
    int var;
    if (nc_inq_varid(nc, var_name, &var) != NC_NOERR) {
        return -1;
    }
    char** s = calloc((size_t)(n > 0 ? n : 1), sizeof *s);
    if (!s) {
        return -1;
    }
    int st = n > 0 ? nc_get_var_string(nc, var, s) : NC_NOERR;
    for (long i = 0; st == NC_NOERR && i < n; ++i) {
        snprintf(out + (size_t)i * width, width, "%s", s[i] ? s[i] : "");
    }
    if (st == NC_NOERR && n > 0) {
        nc_free_string((size_t)n, s);
    }
    free(s);
    return st == NC_NOERR ? 0 : -1;
}

int sd_read_nc(SweepData* d, const char* path, char* msg, size_t msg_size) {
    int nc = -1, dim, var;
    size_t cases = 0, groups = 0, len;
    char coords[2048] = "", name[160];
    memset(d, 0, sizeof *d);

    /* Dimensions, then allocation. */
    NC(nc_open(path, NC_NOWRITE, &nc));
    NC(nc_inq_dimid(nc, "case", &dim));
    NC(nc_inq_dimlen(nc, dim, &cases));
    NC(nc_inq_dimid(nc, "group", &dim));
    NC(nc_inq_dimlen(nc, dim, &groups));
    if (sd_alloc(d, (long)cases, (long)groups) != 0) {
        snprintf(msg, msg_size, "%s: out of memory", path);
        goto fail;
    }

    /* Identification of the cases. */
    if (get_strings(nc, "case_name", d->cases, d->name[0], sizeof d->name[0]) != 0 ||
        get_strings(nc, "error", d->cases, d->error[0], sizeof d->error[0]) != 0) {
        snprintf(msg, msg_size, "%s: not a freeboard results file (case_name, error)", path);
        goto fail;
    }
    {
        signed char* bytes = malloc(cases + 1);
        int* ints = malloc((cases + 1) * sizeof *ints);
        int st = bytes && ints ? NC_NOERR : NC_ENOMEM;
        st = st ? st : nc_inq_varid(nc, "status", &var);
        st = st || !cases ? st : nc_get_var_schar(nc, var, bytes);
        st = st ? st : nc_inq_varid(nc, "case_group", &var);
        st = st || !cases ? st : nc_get_var_int(nc, var, ints);
        size_t bad = cases;
        for (size_t c = 0; st == NC_NOERR && c < cases; ++c) {
            d->status[c] = bytes[c] >= 0 && bytes[c] <= 2 ? bytes[c] : SD_MISSING;
            d->group[c] = ints[c];
            bad = bad == cases && (ints[c] < 0 || (size_t)ints[c] >= groups) ? c : bad;
        }
        free(bytes);
        free(ints);
        NC(st);
        /* Every case in a group: a case outside them would drop out of the statistics. */
        if (bad < cases) {
            snprintf(msg, msg_size,
                     "%s: case_group of case %zu (%s) is %ld, outside the %zu groups (0 to %ld)",
                     path, bad, d->name[bad], d->group[bad], groups, (long)groups - 1);
            goto fail;
        }
    }

    /* The coordinates named by the global attribute, with their keys. */
    if (nc_inq_attlen(nc, NC_GLOBAL, "sweep_coordinates", &len) == NC_NOERR &&
        len < sizeof coords) {
        NC(nc_get_att_text(nc, NC_GLOBAL, "sweep_coordinates", coords));
        coords[len] = '\0';
    }
    for (char* p = coords; *p && d->coord_count < SD_MAX_COORDS;) {
        while (*p == ' ') {
            p++;
        }
        size_t w = strcspn(p, " ");
        if (w == 0) {
            break;
        }
        SdCoord* co = &d->coord[d->coord_count++];
        snprintf(co->name, sizeof co->name, "%.*s", (int)w, p);
        p += w;
        NC(nc_inq_varid(nc, co->name, &var));
        char key[SD_TEXT] = "", axis[SD_TEXT] = "";
        if (nc_inq_attlen(nc, var, "case_key", &len) == NC_NOERR && len < sizeof key) {
            NC(nc_get_att_text(nc, var, "case_key", key));
            key[len] = '\0';
        }
        if (nc_inq_attlen(nc, var, "sweep_axis", &len) == NC_NOERR && len < sizeof axis) {
            NC(nc_get_att_text(nc, var, "sweep_axis", axis));
            axis[len] = '\0';
        }
        snprintf(co->key, sizeof co->key, "%s", key);
        snprintf(co->axis, sizeof co->axis, "%s", axis);
        NC(nc_get_att_int(nc, var, "seed_axis", &co->is_seed));
        nc_type type;
        NC(nc_inq_vartype(nc, var, &type));
        co->numeric = type == NC_DOUBLE;
        co->number = calloc(cases + 1, sizeof *co->number);
        co->text = calloc(cases + 1, sizeof *co->text);
        if (!co->number || !co->text) {
            snprintf(msg, msg_size, "%s: out of memory", path);
            goto fail;
        }
        if (co->numeric) {
            if (cases) {
                NC(nc_get_var_double(nc, var, co->number));
            }
            for (size_t c = 0; c < cases; ++c) {
                snprintf(co->text[c], SD_TEXT, "%.15g", co->number[c]);
            }
        } else if (get_strings(nc, co->name, d->cases, co->text[0], SD_TEXT) != 0) {
            snprintf(msg, msg_size, "%s: cannot read %s", path, co->name);
            goto fail;
        }
    }

    /* A bridge sweep: its dimensions and per-pontoon and per-station variables. */
    if (nc_inq_dimid(nc, "pontoon", &dim) == NC_NOERR) {
        size_t np = 0, ns = 0;
        NC(nc_inq_dimlen(nc, dim, &np));
        NC(nc_inq_dimid(nc, "station", &dim));
        NC(nc_inq_dimlen(nc, dim, &ns));
        if (sd_alloc_bridge(d, (int)np, (int)ns) != 0) {
            snprintf(msg, msg_size, "%s: out of memory", path);
            goto fail;
        }
        for (int v = 0; v < SD_PVARS + SD_SVARS && cases; ++v) {
            SdVarInfo info;
            int pv = v < SD_PVARS;
            if ((pv && !np) || (!pv && !ns)) {
                continue;
            }
            if (pv) {
                sd_pvar_info(v, &info);
            } else {
                sd_svar_info(v - SD_PVARS, &info);
            }
            NC(nc_inq_varid(nc, info.name, &var));
            NC(nc_get_var_double(nc, var, pv ? d->pvar[v] : d->svar[v - SD_PVARS]));
        }
    }

    /* Per-case statistics. */
    for (int v = 0; v < SD_VARS && cases; ++v) {
        SdVarInfo info;
        if (!sd_var_applies(d, v)) {
            continue;
        }
        sd_var_info(v, &info);
        snprintf(name, sizeof name, "%s", info.name);
        NC(nc_inq_varid(nc, name, &var));
        NC(nc_get_var_double(nc, var, d->var[v]));
    }
    for (long c = 0; d->bridge && c < d->cases; ++c) {
        sd_bridge_derive(d, c);
    }
    NC(nc_close(nc));
    return 0;

fail:
    if (nc >= 0) {
        nc_close(nc);
    }
    sd_free(d);
    return -1;
}
