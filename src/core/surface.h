/* surface.h: local bases on the surfaces.
 * On the sphere the basis (theta-hat, phi-hat) is undefined at the poles;
 * there we use the limit along phi = 0 (theta-hat = +-x, phi-hat = y), so
 * nothing that needs a basis ever sees a NaN. */
#ifndef CL_SURFACE_H
#define CL_SURFACE_H

/* theta-hat and phi-hat at x on a sphere centred at the origin. */
void cl_sphere_basis(const double x[3], double th[3], double ph[3]);
/* Projects x onto the sphere of radius R and u onto its tangent plane there
 * (normalised). A u along the normal is replaced by theta-hat. */
void cl_sphere_project(double x[3], double u[3], double R);
#endif
