/* segment.c: out-of-line entry points to the closest-points code segment.h
 * inlines (segment_closest.inc), for callers outside the contact kernel: the
 * same operations, so the same bits. */
#include "segment.h"
#include "vec3.h"

void cl_segment_closest(const double xi[3], const double ui[3], double hi, const double xj[3],
                        const double uj[3], double hj, cl_closest *out)
{
    cl_segment_closest_impl(xi, ui, hi, xj, uj, hj, INFINITY, out);
}

int cl_segment_within(const double xi[3], const double ui[3], double hi, const double xj[3],
                      const double uj[3], double hj, double rcut, cl_closest *out)
{
    return cl_segment_within_inline(xi, ui, hi, xj, uj, hj, rcut, out);
}
