/* hertz.h: the Hertzian contact force between two spherocylinders.
 * Overlap h = d0 - r (r the backbone distance); when h > 0 the force on i is
 * Y sqrt(d0) h^(3/2) N, N the unit vector from j's closest point to i's, and
 * j feels the opposite force; both act at the contact point c, the midpoint
 * of the two (parallel-blended) contact points. Where the backbones touch or
 * cross (r = 0) N falls back to a direction in the surface's tangent plane,
 * still antisymmetric in i and j (hertz.c). */
#ifndef CL_HERTZ_H
#define CL_HERTZ_H

typedef struct {
    double f[3]; /* force on i */
    double c[3]; /* contact point */
    double h; /* overlap, > 0 */
} cl_contact;

/* n_surf: the surface normal near the pair, used only when r = 0; NULL
 * means a sphere centred at the origin (the normal there, along x_i + x_j).
 * Returns 1 when the cells overlap (and fills *out), 0 otherwise. */
int cl_hertz_pair(const double xi[3], const double ui[3], double li, const double xj[3],
                  const double uj[3], double lj, double d0, double stiffness,
                  const double n_surf[3], cl_contact *out);

#include <math.h>

/* Magnitude of the Hertz force at overlap h (0 for h <= 0). */
static inline double cl_hertz_magnitude(double h, double d0, double stiffness)
{
    return h > 0.0 ? stiffness * sqrt(d0) * h * sqrt(h) : 0.0;
}

/* The normal for touching or crossing backbones (hertz.c). */
void cl_hertz_fallback_normal(const double xi[3], const double ui[3], const double xj[3],
                              const double uj[3], const double n_surf[3], double N[3]);

#include "lanes.h"
#include "segment.h"
#include "vec3.h"
#define HZ_NAME cl_hertz_force
#define HZ_T double
#define HZ_SEL(m, a, b) ((m) ? (a) : (b))
#define HZ_K(x) (x)
#define HZ_SQRT(x) sqrt(x)
#include "hertz_force.inc"
/* the same for CL_LANES contacts at once */
#define HZ_NAME cl_hertz_force_lanes
#define HZ_T cl_lane
#define HZ_SEL(m, a, b) cl_lane_sel((m), (a), (b))
#define HZ_K(x) cl_lane_of(x)
#define HZ_SQRT(x) cl_lane_sqrt(x)
#include "hertz_force.inc"

#ifdef CL_LANES8
/* and for CL_LANES8, in CL_WIDE_TARGET code */
CL_WIDE_BEGIN
#define HZ_NAME cl_hertz_force_lanes8
#define HZ_T cl_lane8
#define HZ_SEL(m, a, b) cl_lane8_sel((m), (a), (b))
#define HZ_K(x) cl_lane8_of(x)
#define HZ_SQRT(x) cl_lane8_sqrt(x)
#include "hertz_force.inc"
CL_WIDE_END
#endif

/* The unit normal of a contact whose closest points are *cp. */
static inline void cl_hertz_normal(const double xi[3], const double ui[3], const double xj[3],
                                   const double uj[3], double d0, const double n_surf[3],
                                   const cl_closest *cp, double N[3])
{
    if (cp->r > 1e-12 * d0) {
        cl_copy(cp->d, N);
        cl_scale(1.0 / cp->r, N);
    } else {
        cl_hertz_fallback_normal(xi, ui, xj, uj, n_surf, N);
    }
}

/* cl_hertz_pair's body, inline. */
static inline int cl_hertz_pair_inline(const double xi[3], const double ui[3], double li,
                                       const double xj[3], const double uj[3], double lj, double d0,
                                       double stiffness, const double n_surf[3], cl_contact *out)
{
    cl_closest cp;
    if (!cl_segment_within_inline(xi, ui, 0.5 * li, xj, uj, 0.5 * lj, d0, &cp)) return 0;
    double h = d0 - cp.r;
    if (!(h > 0.0)) return 0;
    double N[3];
    cl_hertz_normal(xi, ui, xj, uj, d0, n_surf, &cp, N);
    cl_hertz_force(xi, ui, xj, uj, N, h, cp.sc, cp.tc, stiffness * sqrt(d0), out->f, out->c);
    out->h = h;
    return 1;
}
#endif
