/* xoshiro256** seeded by splitmix64 (see rng.h for the references). */
#include "rng.h"

/* Rotation left by k bits (0 < k < 64). */
static uint64_t rotl(uint64_t x, int k) {
    return (x << k) | (x >> (64 - k));
}

uint64_t fb_splitmix64(uint64_t* x) {
    /* Weyl sequence step, then the variant-13 mixer of MurmurHash3's finaliser. */
    uint64_t z = (*x += UINT64_C(0x9e3779b97f4a7c15));
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

void fb_rng_seed(fbRng* rng, uint64_t seed) {
    /* splitmix64 never yields four zeros in a row, so the state is valid for any seed. */
    uint64_t x = seed;
    for (int i = 0; i < 4; i++) {
        rng->s[i] = fb_splitmix64(&x);
    }
}

uint64_t fb_rng_next(fbRng* rng) {
    uint64_t* s = rng->s;
    /* Output: the scrambler ** on the second word. */
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    /* State transition of xoshiro256. */
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double fb_rng_uniform(fbRng* rng) {
    /* 53 bits: every value k 2^-53 with k < 2^53 exactly representable. */
    return (double)(fb_rng_next(rng) >> 11) * (1.0 / 9007199254740992.0);
}
