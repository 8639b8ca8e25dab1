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
    double f[3];   /* force on i */
    double c[3];   /* contact point */
    double h;      /* overlap, > 0 */
} cl_contact;

/* n_surf: the surface normal near the pair, used only when r = 0; NULL
 * means a sphere centred at the origin (the normal there, along x_i + x_j).
 * Returns 1 when the cells overlap (and fills *out), 0 otherwise. */
int cl_hertz_pair(const double xi[3], const double ui[3], double li,
                  const double xj[3], const double uj[3], double lj,
                  double d0, double stiffness, const double n_surf[3], cl_contact *out);

/* Magnitude of the Hertz force at overlap h (0 for h <= 0). */
double cl_hertz_magnitude(double h, double d0, double stiffness);
#endif
