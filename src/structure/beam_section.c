/* Beam sections: the girder's and the columns' (thin-walled plates, Bredt's torsion constant)
 * and their check. docs/theory.md, "Bridge girder finite elements". */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <freeboard/beam.h>

#include "beam_private.h"
#include "internal.h"
#include "range.h"

/* ---------------------------------------------------------------------------------------------
 * Sections.
 */

/* One flat plate of a thin-walled section: from (y0, z0) to (y1, z1) [m], thickness t [m] for
 * stiffness (stiffeners smeared in) and ts [m] for shear (the plate alone). */
typedef struct Plate {
    double y0, z0, y1, z1, t, ts;
} Plate;

/* Properties of a thin-walled closed section made of plates, z from an arbitrary datum:
 * area, centroid, second moments about the centroidal axes, the polar mass moment of the
 * plates (density rho) about the centroid and the shear areas along y and z. Thin-wall
 * approximation: each plate's own bending about its mid-line is neglected. */
static void thin_section(const Plate* p, int count, double rho, double* area, double* zc,
                         double* Iy, double* Iz, double* polar, double* Asy, double* Asz) {
    /* Area and centroid (the sections here are symmetric about y = 0). */
    double A = 0.0, Sz = 0.0;
    for (int i = 0; i < count; ++i) {
        double l = hypot(p[i].y1 - p[i].y0, p[i].z1 - p[i].z0);
        A += p[i].t * l;
        Sz += p[i].t * l * 0.5 * (p[i].z0 + p[i].z1);
    }
    double c = Sz / A;

    /* Second moments of a straight segment: integral of s^2 over it is l (a^2 + ab + b^2) / 3. */
    double iy = 0.0, iz = 0.0;
    for (int i = 0; i < count; ++i) {
        double l = hypot(p[i].y1 - p[i].y0, p[i].z1 - p[i].z0);
        double za = p[i].z0 - c, zb = p[i].z1 - c;
        double ya = p[i].y0, yb = p[i].y1;
        iy += p[i].t * l * (za * za + za * zb + zb * zb) / 3.0;
        iz += p[i].t * l * (ya * ya + ya * yb + yb * yb) / 3.0;
    }
    /* Shear areas: each plate carries shear along a direction by its projection on it,
     * A_s = sum ts l (d/l)^2 (webs for vertical shear, flanges for horizontal). */
    double asy = 0.0, asz = 0.0;
    for (int i = 0; i < count; ++i) {
        double dy = p[i].y1 - p[i].y0, dz = p[i].z1 - p[i].z0, l = hypot(dy, dz);
        asy += p[i].ts * dy * dy / l;
        asz += p[i].ts * dz * dz / l;
    }
    *Asy = asy;
    *Asz = asz;
    *area = A;
    *zc = c;
    *Iy = iy;
    *Iz = iz;
    *polar = rho * (iy + iz);
}

/* Bredt's torsion constant of a single closed cell: J = 4 A_m^2 / (sum l / ts), the cell being
 * the polygon of the plates' mid-lines (given in order round the cell). */
static double bredt(const Plate* p, int count) {
    double area2 = 0.0, path = 0.0;
    for (int i = 0; i < count; ++i) {
        area2 += p[i].y0 * p[i].z1 - p[i].y1 * p[i].z0;
        path += hypot(p[i].y1 - p[i].y0, p[i].z1 - p[i].z0) / p[i].ts;
    }
    double Am = 0.5 * fabs(area2);
    return 4.0 * Am * Am / path;
}

/* Steel: E [Pa], G [Pa], density [kg/m^3]. */
#define STEEL_E 210e9
#define STEEL_G 81e9
#define STEEL_RHO 7850.0

fbBeamSection fb_beam_section_girder(void) {
    /* The Bjornafjorden box girder (estimates, docs/theory.md "The default bridge"): deck 31.0 m
     * wide (four lanes, a footway and cycle path, barriers), bottom 25.0 m, depth 4.0 m between
     * plate mid-lines, so the inclined side webs run 3.0 m in and 4.0 m down (5.0 m long).
     * Deck plate 14 mm with trapezoidal troughs smeared in as 6 mm more (20 mm for axial and
     * bending stiffness, 14 mm for shear); bottom plate 12 mm + 4 mm; side webs 14 mm; two inner
     * longitudinal webs 12 mm at y = +-6 m (bending and mass only: Bredt's single cell
     * neglects the small shear flow they carry in pure torsion). */
    const double h = 4.0;
    const Plate cell[4] = {
        {-15.5, h, 15.5, h, 0.020, 0.014},     /* deck, from -y to +y */
        {15.5, h, 12.5, 0.0, 0.014, 0.014},    /* +y side web, downwards */
        {12.5, 0.0, -12.5, 0.0, 0.016, 0.012}, /* bottom, from +y to -y */
        {-12.5, 0.0, -15.5, h, 0.014, 0.014},  /* -y side web, upwards */
    };
    Plate all[6];
    memcpy(all, cell, sizeof cell);
    all[4] = (Plate){6.0, 0.0, 6.0, h, 0.012, 0.012};
    all[5] = (Plate){-6.0, 0.0, -6.0, h, 0.012, 0.012};
    double A, zc, Iy, Iz, Ip, Asy, Asz;
    thin_section(all, 6, STEEL_RHO, &A, &zc, &Iy, &Iz, &Ip, &Asy, &Asz);
    double J = bredt(cell, 4);

    /* Mass per metre: the plates, 15 % more for diaphragms (every 4 m), cross-frames, welds and
     * paint; asphalt surfacing 70 mm x 23.0 m at 2400 kg/m^3 on the deck; barriers, railings,
     * lighting and cables 2 x 400 kg/m at the deck edges (y = +-15 m). */
    const double extra = 1.15;
    const double surf = 0.070 * 23.0 * 2400.0, edge = 400.0, yedge = 15.0;
    const double zdeck = h - zc; /* deck height above the centroid */
    fbBeamSection s;
    s.EA = STEEL_E * A;
    s.EIy = STEEL_E * Iy;
    s.EIz = STEEL_E * Iz;
    s.GJ = STEEL_G * J;
    s.GAy = STEEL_G * Asy;
    s.GAz = STEEL_G * Asz;
    s.mass = extra * STEEL_RHO * A + surf + 2.0 * edge;
    s.polar = extra * Ip + surf * (23.0 * 23.0 / 12.0 + zdeck * zdeck) +
              2.0 * edge * (yedge * yedge + zdeck * zdeck);
    return s;
}

fbBeamSection fb_beam_section_column(void) {
    /* A steel box column 6.0 m x 6.0 m between wall mid-lines with 30 mm walls; 20 % more mass
     * for ring stiffeners, diaphragms and the connections (estimate, docs/theory.md). */
    const double b = 3.0;
    const Plate cell[4] = {
        {-b, b, b, b, 0.030, 0.030},
        {b, b, b, -b, 0.030, 0.030},
        {b, -b, -b, -b, 0.030, 0.030},
        {-b, -b, -b, b, 0.030, 0.030},
    };
    double A, zc, Iy, Iz, Ip, Asy, Asz;
    thin_section(cell, 4, STEEL_RHO, &A, &zc, &Iy, &Iz, &Ip, &Asy, &Asz);
    fbBeamSection s;
    s.EA = STEEL_E * A;
    s.EIy = STEEL_E * Iy;
    s.EIz = STEEL_E * Iz;
    s.GJ = STEEL_G * bredt(cell, 4);
    s.GAy = STEEL_G * Asy;
    s.GAz = STEEL_G * Asz;
    s.mass = 1.2 * STEEL_RHO * A;
    s.polar = 1.2 * Ip;
    return s;
}

/* Checks a section's fields against the range table; on failure writes
 * "prefix.EA = 0: must be in (0, inf) N" (prefix "zones[2]", "column"; msg may be NULL). */
fbStatus fb_beam_section_check(const fbBeamSection* s, const char* prefix, char* msg,
                               size_t msg_size) {
    const fbRange stiffness = FB_RANGE_SECTION_STIFFNESS, shear = FB_RANGE_SECTION_SHEAR,
                  mass = FB_RANGE_SECTION_MASS;
    const struct {
        const char* name;
        double value;
        const fbRange* range;
        const char* unit;
    } fields[] = {{"EA", s->EA, &stiffness, "N"},       {"EIy", s->EIy, &stiffness, "N m^2"},
                  {"EIz", s->EIz, &stiffness, "N m^2"}, {"GJ", s->GJ, &stiffness, "N m^2"},
                  {"mass", s->mass, &mass, "kg/m"},     {"polar", s->polar, &mass, "kg m^2/m"},
                  {"GAy", s->GAy, &shear, "N"},         {"GAz", s->GAz, &shear, "N"}};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; ++i) {
        if (isfinite(fields[i].value) && fb_range_contains(fields[i].value, *fields[i].range)) {
            continue;
        }
        char name[64];
        snprintf(name, sizeof name, "%s%s%s", prefix, prefix[0] ? "." : "", fields[i].name);
        return fb_range_check(name, fields[i].value, *fields[i].range, fields[i].unit, msg,
                              msg_size);
    }
    return FB_OK;
}

int fb_beam_section_valid(const fbBeamSection* s) {
    return fb_beam_section_check(s, "", NULL, 0) == FB_OK;
}

const char* fb_beam_direction_name(fbBeamDirection direction) {
    switch (direction) {
        case FB_BEAM_VERTICAL:
            return "vertical";
        case FB_BEAM_HORIZONTAL:
            return "horizontal";
        case FB_BEAM_TORSION:
            return "torsion";
    }
    return "unknown";
}
