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
    double q; /* the squared distance as the quadratic form gives it (for early exits) */
    double d[3]; /* the closest point on i less the closest point on j */
} cl_closest;

void cl_segment_closest(const double xi[3], const double ui[3], double hi, const double xj[3],
                        const double uj[3], double hj, cl_closest *out);
/* As cl_segment_closest, but returns 0 when the backbones are certainly
 * farther apart than rcut (by the quadratic form, with a margin). */
int cl_segment_within(const double xi[3], const double ui[3], double hi, const double xj[3],
                      const double uj[3], double hj, double rcut, cl_closest *out);

/* The bodies, inline for the contact kernel's inner loop. */
#include "lanes.h"
#include "vec3.h"
/* cl_segment_closest_all: every field of *out, with out->q the quadratic
 * form's minimum and out->d the vector between the closest points. */
#define SEG_NAME cl_segment_closest_all
#define SEG_FN(name) cl_seg_##name
#define SEG_T double
#define SEG_M int
#define SEG_OUT cl_closest
#define SEG_SEL(m, a, b) ((m) ? (a) : (b))
#define SEG_K(x) (x)
#define SEG_SQRT(x) sqrt(x)
#include "segment_closest.inc"

/* cl_segment_closest_all for CL_LANES pairs at once, lane by lane the same bits */
typedef struct {
    cl_lane r, s, t, sc, tc, q, d[3];
} cl_closest_lanes;
#define SEG_NAME cl_segment_closest_lanes
#define SEG_FN(name) cl_segl_##name
#define SEG_T cl_lane
#define SEG_M cl_lane_mask
#define SEG_OUT cl_closest_lanes
#define SEG_SEL(m, a, b) cl_lane_sel((m), (a), (b))
#define SEG_K(x) cl_lane_of(x)
#define SEG_SQRT(x) cl_lane_sqrt(x)
#include "segment_closest.inc"

#ifdef CL_LANES8
/* the same for CL_LANES8 pairs, in CL_WIDE_TARGET code */
CL_WIDE_BEGIN
typedef struct {
    cl_lane8 r, s, t, sc, tc, q, d[3];
} cl_closest_lanes8;
#define SEG_NAME cl_segment_closest_lanes8
#define SEG_FN(name) cl_seg8_##name
#define SEG_T cl_lane8
#define SEG_M cl_lane8_mask
#define SEG_OUT cl_closest_lanes8
#define SEG_SEL(m, a, b) cl_lane8_sel((m), (a), (b))
#define SEG_K(x) cl_lane8_of(x)
#define SEG_SQRT(x) cl_lane8_sqrt(x)
#include "segment_closest.inc"
CL_WIDE_END
#endif

/* The closest points when the form's minimum is within rcut2 (else 0). */
static inline int cl_segment_closest_impl(const double xi[3], const double ui[3], double hi,
                                          const double xj[3], const double uj[3], double hj,
                                          double rcut2, cl_closest *out)
{
    cl_segment_closest_all(xi, ui, hi, xj, uj, hj, out);
    return !(out->q > rcut2);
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
