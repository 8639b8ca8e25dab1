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
    double r;        /* shortest distance between the backbones */
    double s, t;     /* parameters of the closest points */
    double sc, tc;   /* parameters of the contact points (parallel-blended) */
} cl_closest;

void cl_segment_closest(const double xi[3], const double ui[3], double hi,
                        const double xj[3], const double uj[3], double hj, cl_closest *out);
/* As cl_segment_closest, but returns 0 without filling *out when the
 * backbones are certainly farther apart than rcut (the common case in a
 * contact loop, which then skips the square root and the contact point). */
int cl_segment_within(const double xi[3], const double ui[3], double hi,
                      const double xj[3], const double uj[3], double hj, double rcut, cl_closest *out);
#endif
