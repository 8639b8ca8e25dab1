/* rng.c: out-of-line copies of the inline Philox draws (rng.h), for callers
 * outside hot loops and for the known-answer tests; they give the same bits
 * as the inline versions. */
#include "rng.h"

cl_rng4 cl_philox(uint64_t seed, uint64_t id, uint64_t step, uint32_t purpose)
{
    return cl_philox_inline(seed, id, step, purpose);
}

cl_rng4 cl_philox_raw(const uint32_t ctr[4], const uint32_t key[2])
{
    return cl_philox_bijection(ctr[0], ctr[1], ctr[2], ctr[3], key[0], key[1]);
}
