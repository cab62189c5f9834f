/* A portable pseudo-random generator (private): xoshiro256** seeded by splitmix64.
 *
 * Both are implemented here from their published descriptions (Blackman and Vigna, "Scrambled
 * linear pseudorandom number generators", ACM TOMS 47(4), 2021; Steele, Lea and Flood, "Fast
 * splittable pseudorandom number generators", OOPSLA 2014). They use only 64-bit unsigned
 * integer arithmetic, so a seed gives the same sequence on every machine and compiler; uniform
 * doubles take the top 53 bits times 2^-53, which is exact in IEEE 754 double.
 */
#ifndef FREEBOARD_RNG_H
#define FREEBOARD_RNG_H

#include <stdint.h>

/** The generator's state (256 bits, never all zero). */
typedef struct fbRng {
    uint64_t s[4];
} fbRng;

/** One step of splitmix64 on *x: advances *x by the golden-ratio increment and returns the
 * mixed value. */
uint64_t fb_splitmix64(uint64_t* x);

/** Seeds the state with four successive splitmix64 outputs from `seed`. */
void fb_rng_seed(fbRng* rng, uint64_t seed);

/** The next 64-bit output of xoshiro256**. */
uint64_t fb_rng_next(fbRng* rng);

/** A uniform double in [0, 1): (next >> 11) * 2^-53. */
double fb_rng_uniform(fbRng* rng);

#endif
