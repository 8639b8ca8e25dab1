/* hertz_force.inc: the force on i and the contact point of one contact, from
 * its unit normal N (pointing from j to i), its overlap h, the parameters sc
 * and tc of the contact points on each backbone, and kY = Y sqrt(d0);
 * written once for doubles and once for lanes (core/lanes.h), with the same
 * operations in the same order. The includer defines HZ_NAME, HZ_T,
 * HZ_SEL(m, a, b), HZ_K(x) and HZ_SQRT(x) as segment_closest.inc's SEG_*,
 * and the file undefines them at its end. */
CL_LANE_INLINE void HZ_NAME(const HZ_T xi[3], const HZ_T ui[3], const HZ_T xj[3], const HZ_T uj[3],
                           const HZ_T N[3], HZ_T h, HZ_T sc, HZ_T tc, double kY, HZ_T f[3],
                           HZ_T c[3])
{
    HZ_T mag = HZ_SEL(h > 0.0, kY * h * HZ_SQRT(h), HZ_K(0.0));
    for (int k = 0; k < 3; k++) {
        f[k] = mag * N[k];
        c[k] = 0.5 * ((xi[k] + sc * ui[k]) + (xj[k] + tc * uj[k]));
    }
}
#undef HZ_NAME
#undef HZ_T
#undef HZ_SEL
#undef HZ_K
#undef HZ_SQRT
