/* rng.h: counter-based random numbers (Philox4x32-10, Salmon et al. 2011).
 * A draw is a pure function of (seed, cell id, step, purpose): no generator
 * state exists, so a run resumed from a checkpoint, or one whose cells sit in
 * another memory order, draws exactly the same numbers. */
#ifndef CL_RNG_H
#define CL_RNG_H
#include <stdint.h>

typedef enum {
    CL_RNG_GROWTH_RATE = 1, /* a newborn cell's growth rate: keyed by its id, step 0 */
    CL_RNG_NOISE = 2,       /* per-step noise force */
    CL_RNG_INITIAL = 3,     /* initial conditions */
    CL_RNG_TILT = 4,        /* a daughter's tilt at division: keyed by her id, step 0 */
} cl_rng_purpose;

typedef struct { uint32_t v[4]; } cl_rng4;

cl_rng4 cl_philox(uint64_t seed, uint64_t id, uint64_t step, uint32_t purpose);
/* The bare Philox4x32-10 bijection, for known-answer tests. */
cl_rng4 cl_philox_raw(const uint32_t ctr[4], const uint32_t key[2]);
/* Maps 32 random bits to (0, 1], never 0, so log() is safe. */
static inline double cl_u01(uint32_t r) { return ((double)r + 1.0) * (1.0 / 4294967296.0); }
/* 53-bit uniform in [0, 1) from two words. */
static inline double cl_u01_53(uint32_t a, uint32_t b) { return (double)(((uint64_t)a << 21) ^ (uint64_t)(b >> 11)) * (1.0 / 9007199254740992.0); }
#endif
