/* rng.h: counter-based random numbers (Philox4x32-10, Salmon et al. 2011).
 * A draw is a pure function of (seed, cell id, step, purpose): no generator
 * state exists, so a run resumed from a checkpoint, or one whose cells sit in
 * another memory order, draws exactly the same numbers. */
#ifndef CL_RNG_H
#define CL_RNG_H
#include <stdint.h>

typedef enum {
    CL_RNG_GROWTH_RATE = 1, /* a newborn cell's growth rate: keyed by its id, step 0 */
    CL_RNG_NOISE = 2, /* per-step noise force */
    CL_RNG_INITIAL = 3, /* initial conditions */
    CL_RNG_TILT = 4, /* a daughter's tilt at division: keyed by her id, step 0 */
    CL_RNG_MODE_START = 5, /* the fastest-mode estimate's start vector: keyed by id, steps 0 and 1 */
} cl_rng_purpose;

typedef struct {
    uint32_t v[4];
} cl_rng4;

#define CL_PHILOX_M0 0xD2511F53u
#define CL_PHILOX_M1 0xCD9E8D57u
#define CL_PHILOX_W0 0x9E3779B9u
#define CL_PHILOX_W1 0xBB67AE85u

/* The bare Philox4x32-10 bijection. Inline and free of branches, so that a
 * loop drawing for many cells can be vectorised by the compiler. */
static inline cl_rng4 cl_philox_bijection(uint32_t c0, uint32_t c1, uint32_t c2, uint32_t c3,
                                          uint32_t k0, uint32_t k1)
{
    for (int r = 0; r < 10; r++) {
        uint64_t p0 = (uint64_t)CL_PHILOX_M0 * c0, p1 = (uint64_t)CL_PHILOX_M1 * c2;
        uint32_t n0 = (uint32_t)(p1 >> 32) ^ c1 ^ k0, n2 = (uint32_t)(p0 >> 32) ^ c3 ^ k1;
        c1 = (uint32_t)p1;
        c3 = (uint32_t)p0;
        c0 = n0;
        c2 = n2;
        k0 += CL_PHILOX_W0;
        k1 += CL_PHILOX_W1;
    }
    cl_rng4 out = {{c0, c1, c2, c3}};
    return out;
}

/* The draw of (seed, id, step, purpose). */
static inline cl_rng4 cl_philox_inline(uint64_t seed, uint64_t id, uint64_t step, uint32_t purpose)
{
    return cl_philox_bijection((uint32_t)step, (uint32_t)(step >> 32), (uint32_t)id,
                               ((uint32_t)(id >> 32) & 0x00FFFFFFu) | (purpose << 24),
                               (uint32_t)seed, (uint32_t)(seed >> 32));
}

cl_rng4 cl_philox(uint64_t seed, uint64_t id, uint64_t step, uint32_t purpose);
/* The bare Philox4x32-10 bijection, for known-answer tests. */
cl_rng4 cl_philox_raw(const uint32_t ctr[4], const uint32_t key[2]);
/* Maps 32 random bits to (0, 1], never 0, so log() is safe. */
static inline double cl_u01(uint32_t r) { return ((double)r + 1.0) * (1.0 / 4294967296.0); }
/* 53-bit uniform in [0, 1) from two words. */
static inline double cl_u01_53(uint32_t a, uint32_t b)
{
    return (double)(((uint64_t)a << 21) ^ (uint64_t)(b >> 11)) * (1.0 / 9007199254740992.0);
}
#endif
