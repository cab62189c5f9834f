/* Doubles as text with 17 significant digits (numtext.h).
 *
 * x = N 10^(E - 16) with N the 17-digit integer nearest to x 10^(16 - E): the product is formed
 * in long double (a 64-bit mantissa on x86), from a power of ten that is itself within 2^-63 of
 * the exact one, so N's error is below 2^56.6 (2^-64 + 2^-63 + 2^-64) < 1/32 of a unit. That
 * is far inside the margin for reading back: a double's half spacing is at least 0.61 units of
 * its 17th digit (the worst case is just above a power of two near a power of ten), so any
 * N within 0.5 + 1/32 units of x names x alone. */
#include "numtext.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#if LDBL_MANT_DIG >= 64

/* 10^k = hi[k / 28] lo[k % 28] (floor division): lo exact (5^27 < 2^64), hi correctly rounded
 * by the compiler, one rounding in the product. */
static const long double lo[28] = {1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,
                                   1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
                                   1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L,
                                   1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};
enum { HI_MIN = -11, HI_COUNT = 25 }; /* hi[i] = 10^(28 (i + HI_MIN)), k in [-308, 391] */
static const long double hi[HI_COUNT] = {
    1e-308L, 1e-280L, 1e-252L, 1e-224L, 1e-196L, 1e-168L, 1e-140L, 1e-112L, 1e-84L,
    1e-56L,  1e-28L,  1e0L,    1e28L,   1e56L,   1e84L,   1e112L,  1e140L,  1e168L,
    1e196L,  1e224L,  1e252L,  1e280L,  1e308L,  1e336L,  1e364L};

static long double pow10_ld(int k) {
    int q = k >= 0 ? k / 28 : -((-k + 27) / 28);
    return hi[q - HI_MIN] * lo[k - 28 * q];
}

/* The 17-digit N nearest x 10^(16 - E) for x > 0 finite, with E adjusted so that N has 17
 * digits. */
static uint64_t digits17(double x, int* E) {
    const uint64_t top = 100000000000000000ULL, bottom = 10000000000000000ULL;
    /* From the binary exponent: 2^(b-1) <= x < 2^b gives E = e or e + 1 (0.30103 below
     * log10(2), so that e never overshoots). */
    int b;
    (void)frexp(x, &b);
    int e = (int)floor((b - 1) * 0.30102999566398114);
    for (int tries = 0; tries < 3; ++tries) {
        uint64_t n = (uint64_t)llrintl((long double)x * pow10_ld(16 - e));
        if (n >= top) {
            ++e;
        } else if (n < bottom) {
            --e;
        } else {
            *E = e;
            return n;
        }
    }
    /* Only reached when x lies at a decade's edge where rounding crosses it both ways: the
     * power of ten itself. */
    *E = e;
    return bottom;
}

int fb_numtext_g17(double x, char* out) {
    char* p = out;
    if (signbit(x)) {
        *p++ = '-';
        x = -x;
    }
    if (isnan(x)) {
        memcpy(p, "nan", 4);
        return (int)(p - out) + 3;
    }
    if (isinf(x)) {
        memcpy(p, "inf", 4);
        return (int)(p - out) + 3;
    }
    if (x == 0.0) {
        memcpy(p, "0", 2);
        return (int)(p - out) + 1;
    }

    /* The 17 digits, and how many are left after dropping trailing zeros. */
    int E;
    uint64_t n = digits17(x, &E);
    char d[17];
    uint32_t upper = (uint32_t)(n / 100000000u), lower = (uint32_t)(n % 100000000u);
    for (int i = 16; i >= 9; --i) {
        d[i] = (char)('0' + lower % 10u);
        lower /= 10u;
    }
    for (int i = 8; i >= 0; --i) {
        d[i] = (char)('0' + upper % 10u);
        upper /= 10u;
    }
    int len = 17;
    while (len > 1 && d[len - 1] == '0') {
        --len;
    }

    /* "%.17g": fixed notation for -4 <= E < 17, else an exponent of at least two digits. */
    if (E < -4 || E >= 17) {
        *p++ = d[0];
        if (len > 1) {
            *p++ = '.';
            memcpy(p, d + 1, (size_t)(len - 1));
            p += len - 1;
        }
        *p++ = 'e';
        *p++ = E < 0 ? '-' : '+';
        int a = E < 0 ? -E : E;
        if (a >= 100) {
            *p++ = (char)('0' + a / 100);
        }
        *p++ = (char)('0' + a / 10 % 10);
        *p++ = (char)('0' + a % 10);
    } else if (E >= 0) {
        memcpy(p, d, (size_t)E + 1);
        p += E + 1;
        if (len > E + 1) {
            *p++ = '.';
            memcpy(p, d + E + 1, (size_t)(len - E - 1));
            p += len - E - 1;
        }
    } else {
        *p++ = '0';
        *p++ = '.';
        for (int i = 0; i < -E - 1; ++i) {
            *p++ = '0';
        }
        memcpy(p, d, (size_t)len);
        p += len;
    }
    *p = '\0';
    return (int)(p - out);
}

#else

int fb_numtext_g17(double x, char* out) {
    return snprintf(out, FB_NUMTEXT_MAX, "%.17g", x);
}

#endif
