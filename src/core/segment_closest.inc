/* segment_closest.inc: the body of cl_segment_closest_all (segment.h),
 * written once for plain doubles and once more for lanes of doubles
 * (core/lanes.h). The includer defines
 *   SEG_NAME        the function's name
 *   SEG_T           the number type
 *   SEG_M           the type of a comparison's result
 *   SEG_FN(name)    a helper's name
 *   SEG_OUT         the result type (cl_closest's fields, each a SEG_T)
 *   SEG_SEL(m,a,b)  a where the comparison m holds, else b
 *   SEG_K(x)        the constant x as a SEG_T
 *   SEG_SQRT(x)     the square root
 * Both versions take the same IEEE operations in the same order, so each
 * lane gives the bits the scalar version gives for that pair. The file
 * undefines them at its end, ready for the next instance.
 *
 * Every candidate is computed and the best one selected without a branch:
 * the interior point first when it lies inside the box, then the four edges
 * in turn, the earliest of equal minima kept. */
CL_LANE_INLINE SEG_T SEG_FN(clamp)(SEG_T v, SEG_T lo, SEG_T hi)
{
    return SEG_SEL(v < lo, lo, SEG_SEL(v > hi, hi, v));
}

/* |r + s ui - t uj|^2 written with the dot products. */
CL_LANE_INLINE SEG_T SEG_FN(dist2)(SEG_T rr, SEG_T d1, SEG_T d2, SEG_T c, SEG_T s, SEG_T t)
{
    SEG_T v = rr + s * s + t * t + 2.0 * s * d1 - 2.0 * t * d2 - 2.0 * s * t * c;
    return SEG_SEL(v > 0.0, v, SEG_K(0.0));
}

CL_LANE_INLINE void SEG_NAME(const SEG_T xi[3], const SEG_T ui[3], SEG_T hi, const SEG_T xj[3],
                            const SEG_T uj[3], SEG_T hj, SEG_OUT *out)
{
    SEG_T r[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
    SEG_T d1 = ui[0] * r[0] + ui[1] * r[1] + ui[2] * r[2],
          d2 = uj[0] * r[0] + uj[1] * r[1] + uj[2] * r[2],
          c = ui[0] * uj[0] + ui[1] * uj[1] + ui[2] * uj[2],
          rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    SEG_T sin2 = 1.0 - c * c;
    sin2 = SEG_SEL(sin2 < 0.0, SEG_K(0.0), sin2);

    /* interior stationary point (meaningless, and unused, when sin2 is 0) */
    SEG_T s0 = (c * d2 - d1) / sin2, t0 = (d2 - c * d1) / sin2;
    SEG_T v0 = SEG_FN(dist2)(rr, d1, d2, c, s0, t0);
    SEG_T none = SEG_K(-1.0), zero = SEG_K(0.0);
    SEG_M inside = (sin2 > 1e-300) & (s0 >= -hi) & (s0 <= hi) & (t0 >= -hj) & (t0 <= hj);
    SEG_T best = SEG_SEL(inside, v0, none), bs = SEG_SEL(inside, s0, zero),
          bt = SEG_SEL(inside, t0, zero);
    /* edges s = +-hi with the best t, and t = +-hj with the best s */
    SEG_T es[4], et[4];
    es[0] = -hi;
    es[1] = hi;
    et[0] = SEG_FN(clamp)(d2 + c * es[0], -hj, hj);
    et[1] = SEG_FN(clamp)(d2 + c * es[1], -hj, hj);
    et[2] = -hj;
    et[3] = hj;
    es[2] = SEG_FN(clamp)(-d1 + c * et[2], -hi, hi);
    es[3] = SEG_FN(clamp)(-d1 + c * et[3], -hi, hi);
    for (int k = 0; k < 4; k++) {
        SEG_T v = SEG_FN(dist2)(rr, d1, d2, c, es[k], et[k]);
        SEG_M take = (best < 0.0) | (v < best);
        best = SEG_SEL(take, v, best);
        bs = SEG_SEL(take, es[k], bs);
        bt = SEG_SEL(take, et[k], bt);
    }
    /* the quadratic form loses digits for large |r| (relative 1e-16 of |r|^2,
     * far inside the callers' margins), so it only decides early exits; the
     * distance itself is computed from the points */
    out->q = best;
    for (int k = 0; k < 3; k++) out->d[k] = (xi[k] + bs * ui[k]) - (xj[k] + bt * uj[k]);
    out->r = SEG_SQRT(out->d[0] * out->d[0] + out->d[1] * out->d[1] + out->d[2] * out->d[2]);
    out->s = bs;
    out->t = bt;

    /* near-parallel: the middle of the overlap, seen from each backbone in
     * turn and averaged, so that swapping i and j gives the same point */
    SEG_T a = -d1 - c * hj, b = -d1 + c * hj;
    SEG_T lo = SEG_SEL(a < b, a, b), up = SEG_SEL(a < b, b, a);
    lo = SEG_SEL(lo < -hi, -hi, lo);
    up = SEG_SEL(up > hi, hi, up);
    SEG_T a2 = d2 - c * hi, b2 = d2 + c * hi;
    SEG_T lo2 = SEG_SEL(a2 < b2, a2, b2), up2 = SEG_SEL(a2 < b2, b2, a2);
    lo2 = SEG_SEL(lo2 < -hj, -hj, lo2);
    up2 = SEG_SEL(up2 > hj, hj, up2);
    SEG_T sm_i = 0.5 * (lo + up), tm_j = 0.5 * (lo2 + up2);
    SEG_T sm = 0.5 * (sm_i + SEG_FN(clamp)(-d1 + c * tm_j, -hi, hi));
    SEG_T tm = 0.5 * (tm_j + SEG_FN(clamp)(d2 + c * sm_i, -hj, hj));
    SEG_T beta = sin2 / CL_PARALLEL_BLEND;
    SEG_M blend = (sin2 < CL_PARALLEL_BLEND) & (lo <= up) & (lo2 <= up2);
    out->sc = SEG_SEL(blend, beta * bs + (1.0 - beta) * sm, bs);
    out->tc = SEG_SEL(blend, beta * bt + (1.0 - beta) * tm, bt);
}
#undef SEG_NAME
#undef SEG_FN
#undef SEG_T
#undef SEG_M
#undef SEG_OUT
#undef SEG_SEL
#undef SEG_K
#undef SEG_SQRT
