/* surface.h: local bases on the surfaces.
 * On the sphere the basis (theta-hat, phi-hat) is undefined at the poles;
 * there we use the limit along phi = 0 (theta-hat = +-x, phi-hat = y), so
 * nothing that needs a basis ever sees a NaN. */
#ifndef CL_SURFACE_H
#define CL_SURFACE_H
#include <stddef.h>

/* theta-hat and phi-hat at x on a sphere centred at the origin. */
void cl_sphere_basis(const double x[3], double th[3], double ph[3]);
/* Projects x onto the sphere of radius R and u onto its tangent plane there
 * (normalised). A u along the normal is replaced by theta-hat. */
void cl_sphere_project(double x[3], double u[3], double R);
/* cl_sphere_project of n cells (x and u, 3 per cell), CL_LANES cells at a
 * time (core/lanes.h), each with the bits cl_sphere_project gives it. */
void cl_sphere_project_cells(double *x, double *u, size_t n, double R);
/* Removes from each of n cells' forces f its normal part and from its
 * torque t the tangential part (x: the centres, 3 per cell), in lanes. */
void cl_sphere_tangent_cells(const double *x, double *f, double *t, size_t n);
#endif
