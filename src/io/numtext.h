/* Numbers as text for the time-series writers (private): doubles with 17 significant digits, in
 * the layout of printf's "%.17g", at a fraction of printf's cost. */
#ifndef FREEBOARD_NUMTEXT_H
#define FREEBOARD_NUMTEXT_H

#include <stddef.h>

/* Longest text fb_numtext_g17 writes, with its terminating zero ("-1.2345678901234567e-308"). */
#define FB_NUMTEXT_MAX 32

/* Writes x with 17 significant digits as "%.17g" lays them out (fixed notation for decimal
 * exponents -5 .. 16, else d.ddde+XX; trailing zeros and a trailing point removed; "nan",
 * "inf", "-inf", "-0") into out (at least FB_NUMTEXT_MAX bytes) and returns the length.
 * strtod of the text gives back x exactly. The digits are those of "%.17g" except within 1/64
 * of a unit of the 17th digit from a rounding tie, where the last digit may differ by one (the
 * product x 10^k is formed in 64-bit-mantissa arithmetic; docs/conventions.md). Without such
 * arithmetic (long double no wider than double) it calls snprintf. */
int fb_numtext_g17(double x, char* out);

#endif
