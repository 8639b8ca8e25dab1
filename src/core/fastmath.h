/* fastmath.h: sine and cosine of a random turn, without libm.
 * Noise draws one direction per cell per step; libm's sincos was a sixth of
 * a sphere run. For an angle 2 pi u (u in [0, 1)) this reduces to an octant
 * and sums the Taylor series to degree 13/14 (error below 3e-14), with
 * plain arithmetic only, so it gives the same bits on every machine.
 * Also the attributes the kernels are compiled with (CL_FLAGS_INLINE,
 * CL_VECTOR_CLONES). */
#ifndef CL_FASTMATH_H
#define CL_FASTMATH_H
#include <math.h>

/* u in [0, 1): the nearest quarter turn k (4u + 1/2 > 0, so truncation is
 * floor), then the rest as selections, not branches, so that a loop over
 * many cells can be vectorised. */
static inline void cl_sincos_turn(double u, double *s, double *c)
{
    int k = (int)(4.0 * u + 0.5), q = k & 3;
    double x = 2.0 * M_PI * (u - 0.25 * k), x2 = x * x;
    double sx =
        x *
        (1.0 -
         x2 / 6.0 *
             (1.0 -
              x2 / 20.0 *
                  (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0 * (1.0 - x2 / 110.0 * (1.0 - x2 / 156.0))))));
    double cx =
        1.0 -
        x2 / 2.0 *
            (1.0 - x2 / 12.0 *
                       (1.0 - x2 / 30.0 *
                                  (1.0 - x2 / 56.0 *
                                             (1.0 - x2 / 90.0 *
                                                        (1.0 - x2 / 132.0 * (1.0 - x2 / 182.0))))));
    *s = q == 0 ? sx : q == 1 ? cx : q == 2 ? -sx : -cx;
    *c = q == 0 ? cx : q == 1 ? -sx : q == 2 ? -cx : sx;
}

/* CL_FLAGS_INLINE: a body written once for several values of constant
 * flags, inlined into each caller that fixes them, so every copy is
 * compiled without the flags' tests. */
#if defined(__GNUC__)
#define CL_FLAGS_INLINE static inline __attribute__((always_inline))
#else
#define CL_FLAGS_INLINE static inline
#endif

/* CL_VECTOR_CLONES: a loop free of branches compiled three times, for the
 * baseline x86-64 (SSE2, two doubles per instruction), for AVX2 (four) and
 * for x86-64-v4 (AVX-512: loops the compiler vectorises itself take eight,
 * and four-double lanes get 32 registers and mask registers for their
 * comparisons), the one that runs picked when the program starts by what
 * the processor has. The bits are the same: the same IEEE operations lane
 * by lane, and no fused multiply-add (the build turns contraction off, so
 * the FMA that x86-64-v4 brings is never used). Elsewhere (another
 * compiler or processor), or built with -DCL_NO_VECTOR_CLONES (to check
 * that all give the same digests), it is an ordinary function. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(CL_NO_VECTOR_CLONES)
#define CL_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define CL_VECTOR_CLONES
#endif
#endif
