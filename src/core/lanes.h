/* lanes.h: CL_LANES doubles computed side by side, for loops that take the
 * same steps for many pairs or cells at once. With GCC's vector extensions
 * a cl_lane holds four doubles: on baseline x86-64 each operation is two SSE2
 * instructions, and a function marked CL_VECTOR_CLONES (fastmath.h) is also
 * compiled for AVX2, where it is one. Elsewhere (clang, whose vectors of four
 * doubles cannot pass between functions without AVX) a cl_lane is one double
 * and the same loops run one by one. Each lane gets the bits a plain double
 * would: the same IEEE operations, no fused multiply-add. */
#ifndef CL_LANES_H
#define CL_LANES_H
#include <math.h>

/* The lane helpers and the bodies written for lanes are always inlined:
 * an unoptimised or sanitizer build would otherwise pass the vectors through
 * memory to functions compiled without AVX, many times slower. */
#if defined(__GNUC__)
#define CL_LANE_INLINE static inline __attribute__((always_inline))
#else
#define CL_LANE_INLINE static inline
#endif

#if defined(__GNUC__) && !defined(__clang__)
#define CL_LANES 4
#pragma GCC diagnostic ignored "-Wpsabi" /* the vectors never cross a library boundary */
typedef double cl_lane __attribute__((vector_size(32)));
typedef long long cl_lane_mask __attribute__((vector_size(32))); /* a comparison's result */

/* a where m holds, else b */
CL_LANE_INLINE cl_lane cl_lane_sel(cl_lane_mask m, cl_lane a, cl_lane b)
{
    return (cl_lane)(((cl_lane_mask)a & m) | ((cl_lane_mask)b & ~m));
}
CL_LANE_INLINE cl_lane cl_lane_of(double x) { return (cl_lane){x, x, x, x}; }
CL_LANE_INLINE cl_lane cl_lane_sqrt(cl_lane x)
{
    cl_lane r;
    for (int k = 0; k < CL_LANES; k++) r[k] = sqrt(x[k]);
    return r;
}
CL_LANE_INLINE cl_lane cl_lane_load(const double *p)
{
    cl_lane v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
CL_LANE_INLINE void cl_lane_store(double *p, cl_lane v) { __builtin_memcpy(p, &v, sizeof v); }
CL_LANE_INLINE cl_lane cl_lane_nearbyint(cl_lane x)
{
    cl_lane r;
    for (int k = 0; k < CL_LANES; k++) r[k] = nearbyint(x[k]);
    return r;
}
/* Rows to columns: r[a][b] becomes r[b][a] (four unpacks and four lane
 * moves on AVX2). */
CL_LANE_INLINE void cl_lane_transpose(cl_lane r[CL_LANES])
{
    typedef long long idx __attribute__((vector_size(32)));
    cl_lane t0 = __builtin_shuffle(r[0], r[1], (idx){0, 4, 2, 6}),
            t1 = __builtin_shuffle(r[0], r[1], (idx){1, 5, 3, 7}),
            t2 = __builtin_shuffle(r[2], r[3], (idx){0, 4, 2, 6}),
            t3 = __builtin_shuffle(r[2], r[3], (idx){1, 5, 3, 7});
    r[0] = __builtin_shuffle(t0, t2, (idx){0, 1, 4, 5});
    r[1] = __builtin_shuffle(t1, t3, (idx){0, 1, 4, 5});
    r[2] = __builtin_shuffle(t0, t2, (idx){2, 3, 6, 7});
    r[3] = __builtin_shuffle(t1, t3, (idx){2, 3, 6, 7});
}
/* CL_LANES 3-vectors stored one after another (x0 y0 z0 x1 ...) as the
 * lanes of their components, v[d][k] = a[3 k + d], and back. */
CL_LANE_INLINE void cl_lane_load3(const double *a, cl_lane v[3])
{
    typedef long long idx __attribute__((vector_size(32)));
    cl_lane A = cl_lane_load(a), B = cl_lane_load(a + 4), C = cl_lane_load(a + 8);
    v[0] = __builtin_shuffle(__builtin_shuffle(A, B, (idx){0, 3, 6, 7}), C, (idx){0, 1, 2, 5});
    v[1] = __builtin_shuffle(__builtin_shuffle(A, B, (idx){1, 4, 7, 7}), C, (idx){0, 1, 2, 6});
    v[2] = __builtin_shuffle(__builtin_shuffle(A, B, (idx){2, 5, 5, 5}), C, (idx){0, 1, 4, 7});
}
CL_LANE_INLINE void cl_lane_store3(double *a, const cl_lane v[3])
{
    typedef long long idx __attribute__((vector_size(32)));
    const cl_lane X = v[0], Y = v[1], Z = v[2];
    cl_lane_store(
        a, __builtin_shuffle(__builtin_shuffle(X, Y, (idx){0, 4, 1, 5}), Z, (idx){0, 1, 4, 2}));
    cl_lane_store(
        a + 4, __builtin_shuffle(__builtin_shuffle(Y, Z, (idx){1, 5, 2, 6}), X, (idx){0, 1, 6, 2}));
    cl_lane_store(
        a + 8, __builtin_shuffle(__builtin_shuffle(Z, X, (idx){2, 7, 3, 7}), Y, (idx){0, 1, 7, 2}));
}
#else
#define CL_LANES 1
typedef double cl_lane;
typedef int cl_lane_mask;
CL_LANE_INLINE cl_lane cl_lane_sel(cl_lane_mask m, cl_lane a, cl_lane b) { return m ? a : b; }
CL_LANE_INLINE cl_lane cl_lane_of(double x) { return x; }
CL_LANE_INLINE cl_lane cl_lane_sqrt(cl_lane x) { return sqrt(x); }
CL_LANE_INLINE cl_lane cl_lane_load(const double *p) { return *p; }
CL_LANE_INLINE void cl_lane_store(double *p, cl_lane v) { *p = v; }
CL_LANE_INLINE cl_lane cl_lane_nearbyint(cl_lane x) { return nearbyint(x); }
CL_LANE_INLINE void cl_lane_transpose(cl_lane r[CL_LANES]) { (void)r; }
CL_LANE_INLINE void cl_lane_load3(const double *a, cl_lane v[3])
{
    for (int d = 0; d < 3; d++) v[d] = a[d];
}
CL_LANE_INLINE void cl_lane_store3(double *a, const cl_lane v[3])
{
    for (int d = 0; d < 3; d++) a[d] = v[d];
}
#endif

/* CL_LANES8: eight doubles side by side, for the pair loops' AVX-512 copies
 * (functions marked CL_WIDE_TARGET, which run only where the processor has
 * x86-64-v4: cl_lanes8_usable). The same operations lane by lane as
 * cl_lane's. */
#if CL_LANES == 4 && defined(__x86_64__) && defined(__linux__) && !defined(CL_NO_VECTOR_CLONES)
#define CL_LANES8 8
#define CL_WIDE_TARGET __attribute__((target("arch=x86-64-v4")))
/* CL_WIDE_BEGIN ... CL_WIDE_END: everything between compiled for x86-64-v4
 * (the eight-lane helpers and the bodies instantiated for them) */
#define CL_WIDE_BEGIN _Pragma("GCC push_options") _Pragma("GCC target(\"arch=x86-64-v4\")")
#define CL_WIDE_END _Pragma("GCC pop_options")
#include <immintrin.h>
CL_WIDE_BEGIN
typedef double cl_lane8 __attribute__((vector_size(64)));
typedef long long cl_lane8_mask __attribute__((vector_size(64)));
typedef long long cl_lane8_idx __attribute__((vector_size(64)));

/* a where m holds, else b: a blend on the mask's sign bits (with the
 * bitwise form, gcc 12 expands comparisons combined with & or | lane by
 * lane) */
CL_LANE_INLINE cl_lane8 cl_lane8_sel(cl_lane8_mask m, cl_lane8 a, cl_lane8 b)
{
    return _mm512_mask_blend_pd(_mm512_movepi64_mask((__m512i)m), b, a);
}
CL_LANE_INLINE cl_lane8 cl_lane8_of(double x) { return (cl_lane8){x, x, x, x, x, x, x, x}; }
CL_LANE_INLINE cl_lane8 cl_lane8_sqrt(cl_lane8 x)
{
    cl_lane8 r;
    for (int k = 0; k < 8; k++) r[k] = sqrt(x[k]);
    return r;
}
CL_LANE_INLINE cl_lane8 cl_lane8_load(const double *p)
{
    cl_lane8 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
CL_LANE_INLINE void cl_lane8_store(double *p, cl_lane8 v) { __builtin_memcpy(p, &v, sizeof v); }
CL_LANE_INLINE cl_lane8 cl_lane8_nearbyint(cl_lane8 x)
{
    cl_lane8 r;
    for (int k = 0; k < 8; k++) r[k] = nearbyint(x[k]);
    return r;
}
/* Rows to columns, r[a][b] becomes r[b][a]: pairs, then quarters, then
 * halves interleaved. */
CL_LANE_INLINE void cl_lane8_transpose(cl_lane8 r[8])
{
    const cl_lane8_idx lo1 = {0, 8, 2, 10, 4, 12, 6, 14}, hi1 = {1, 9, 3, 11, 5, 13, 7, 15},
                       lo2 = {0, 1, 8, 9, 4, 5, 12, 13}, hi2 = {2, 3, 10, 11, 6, 7, 14, 15},
                       lo4 = {0, 1, 2, 3, 8, 9, 10, 11}, hi4 = {4, 5, 6, 7, 12, 13, 14, 15};
    cl_lane8 t[8], u[8];
    for (int a = 0; a < 8; a += 2) {
        t[a] = __builtin_shuffle(r[a], r[a + 1], lo1);
        t[a + 1] = __builtin_shuffle(r[a], r[a + 1], hi1);
    }
    for (int a = 0; a < 8; a += 4) {
        u[a] = __builtin_shuffle(t[a], t[a + 2], lo2); /* columns 0 and 4 */
        u[a + 1] = __builtin_shuffle(t[a + 1], t[a + 3], lo2); /* 1 and 5 */
        u[a + 2] = __builtin_shuffle(t[a], t[a + 2], hi2); /* 2 and 6 */
        u[a + 3] = __builtin_shuffle(t[a + 1], t[a + 3], hi2); /* 3 and 7 */
    }
    for (int b = 0; b < 4; b++) {
        r[b] = __builtin_shuffle(u[b], u[b + 4], lo4);
        r[b + 4] = __builtin_shuffle(u[b], u[b + 4], hi4);
    }
}
/* Whether this processor runs CL_WIDE_TARGET code. */
static inline int cl_lanes8_usable(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512cd");
}
CL_WIDE_END
#endif

#endif
