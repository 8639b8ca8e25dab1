/* segment.h: closest points between two cell backbones.
 * A backbone is the segment x + s*u, s in [-h, h], with u a unit vector and
 * h = l/2 >= 0. The squared distance is a convex quadratic in (s, t) over a
 * box, so its minimum is either the interior stationary point or the minimum
 * along one of the four edges; evaluating all of them (no division except the
 * interior solve, whose point is only used if it is inside and better) gives
 * finite, continuous distances for parallel, antiparallel, collinear,
 * identical, zero-length and crossing backbones alike.
 *
 * The contact point used for torques is blended toward the midpoint of the
 * overlap of the two projections when the backbones are nearly parallel
 * (sin^2 of the angle below CL_PARALLEL_BLEND): exactly parallel rods then
 * touch at the middle of their overlap, with no spurious torque, and the
 * torque stays continuous as the angle goes to zero. */
#ifndef CL_SEGMENT_H
#define CL_SEGMENT_H

#define CL_PARALLEL_BLEND 1e-6

typedef struct {
    double r; /* shortest distance between the backbones */
    double s, t; /* parameters of the closest points */
    double sc, tc; /* parameters of the contact points (parallel-blended) */
} cl_closest;

void cl_segment_closest(const double xi[3], const double ui[3], double hi, const double xj[3],
                        const double uj[3], double hj, cl_closest *out);
/* As cl_segment_closest, but returns 0 without filling *out when the
 * backbones are certainly farther apart than rcut (the common case in a
 * contact loop, which then skips the square root and the contact point). */
int cl_segment_within(const double xi[3], const double ui[3], double hi, const double xj[3],
                      const double uj[3], double hj, double rcut, cl_closest *out);

/* The bodies, inline for the contact kernel's inner loop. */
#include "vec3.h"
static inline double cl_seg_clampd(double v, double lo, double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* |r + s ui - t uj|^2 written with the precomputed dot products. */
static inline double cl_seg_dist2(double rr, double d1, double d2, double c, double s, double t)
{
    double v = rr + s * s + t * t + 2.0 * s * d1 - 2.0 * t * d2 - 2.0 * s * t * c;
    return v > 0.0 ? v : 0.0;
}

static inline int cl_segment_closest_impl(const double xi[3], const double ui[3], double hi,
                                          const double xj[3], const double uj[3], double hj,
                                          double rcut2, cl_closest *out)
{
    double r[3];
    cl_sub(xi, xj, r);
    double d1 = cl_dot(ui, r), d2 = cl_dot(uj, r), c = cl_dot(ui, uj), rr = cl_dot(r, r);
    double sin2 = 1.0 - c * c;
    if (sin2 < 0.0) sin2 = 0.0;

    double best_s = 0, best_t = 0, best = -1.0;
    /* interior stationary point */
    if (sin2 > 1e-300) {
        double s = (c * d2 - d1) / sin2, t = (d2 - c * d1) / sin2;
        if (s >= -hi && s <= hi && t >= -hj && t <= hj) {
            best = cl_seg_dist2(rr, d1, d2, c, s, t);
            best_s = s;
            best_t = t;
        }
    }
    /* edges s = +-hi with the best t, and t = +-hj with the best s */
    for (int k = 0; k < 4; k++) {
        double s, t;
        if (k < 2) {
            s = k == 0 ? -hi : hi;
            t = cl_seg_clampd(d2 + c * s, -hj, hj);
        } else {
            t = k == 2 ? -hj : hj;
            s = cl_seg_clampd(-d1 + c * t, -hi, hi);
        }
        double v = cl_seg_dist2(rr, d1, d2, c, s, t);
        if (best < 0.0 || v < best) {
            best = v;
            best_s = s;
            best_t = t;
        }
    }
    /* the quadratic form loses digits for large |r| (relative 1e-16 of |r|^2,
     * far inside the margin below), so it only decides the early exit; the
     * distance itself is recomputed from the points */
    if (best > rcut2) return 0;
    double pi[3], pj[3], dv[3];
    cl_axpy(xi, best_s, ui, pi);
    cl_axpy(xj, best_t, uj, pj);
    cl_sub(pi, pj, dv);
    out->r = cl_norm(dv);
    out->s = best_s;
    out->t = best_t;
    out->sc = best_s;
    out->tc = best_t;

    if (sin2 < CL_PARALLEL_BLEND) {
        /* the middle of the overlap, seen from each backbone in turn and
         * averaged, so that swapping i and j gives the same contact point */
        double a = -d1 - c * hj, b = -d1 + c * hj;
        double lo = a < b ? a : b, hi2 = a < b ? b : a;
        if (lo < -hi) lo = -hi;
        if (hi2 > hi) hi2 = hi;
        double a2 = d2 - c * hi, b2 = d2 + c * hi;
        double lo2 = a2 < b2 ? a2 : b2, hj2 = a2 < b2 ? b2 : a2;
        if (lo2 < -hj) lo2 = -hj;
        if (hj2 > hj) hj2 = hj;
        if (lo <= hi2 && lo2 <= hj2) {
            double sm_i = 0.5 * (lo + hi2), tm_j = 0.5 * (lo2 + hj2);
            double sm = 0.5 * (sm_i + cl_seg_clampd(-d1 + c * tm_j, -hi, hi));
            double tm = 0.5 * (tm_j + cl_seg_clampd(d2 + c * sm_i, -hj, hj));
            double beta = sin2 / CL_PARALLEL_BLEND;
            out->sc = beta * best_s + (1.0 - beta) * sm;
            out->tc = beta * best_t + (1.0 - beta) * tm;
        }
    }
    return 1;
}

static inline int cl_segment_within_inline(const double xi[3], const double ui[3], double hi,
                                           const double xj[3], const double uj[3], double hj,
                                           double rcut, cl_closest *out)
{
    double margin = 1e-9 * (1.0 + rcut * rcut);
    if (!cl_segment_closest_impl(xi, ui, hi, xj, uj, hj, rcut * rcut + margin, out)) return 0;
    return out->r < rcut;
}
#endif
