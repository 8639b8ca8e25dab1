/* surface.c: the sphere's local basis and projection (surface.h). Neither
 * returns a NaN: at x = 0 the basis is the north pole's and the projection
 * leaves x where it is, and an axis along the normal becomes theta-hat. */
#include "surface.h"
#include "vec3.h"

void cl_sphere_basis(const double x[3], double th[3], double ph[3])
{
    double rho = sqrt(x[0] * x[0] + x[1] * x[1]);
    double r = cl_norm(x);
    if (r == 0.0) r = 1.0;
    double ct = x[2] / r, st = rho / r;
    double cp = 1.0, sp = 0.0;
    if (rho > 1e-300) {
        cp = x[0] / rho;
        sp = x[1] / rho;
    }
    th[0] = ct * cp;
    th[1] = ct * sp;
    th[2] = -st;
    ph[0] = -sp;
    ph[1] = cp;
    ph[2] = 0.0;
    if (rho <= 1e-300) {
        th[0] = x[2] >= 0 ? 1.0 : -1.0;
        th[1] = 0.0;
        th[2] = 0.0;
    }
}

void cl_sphere_project(double x[3], double u[3], double R)
{
    double r = cl_norm(x);
    if (r > 0.0) cl_scale(R / r, x);
    double n[3] = {x[0] / R, x[1] / R, x[2] / R};
    cl_axpy(u, -cl_dot(u, n), n, u);
    double un = cl_norm(u);
    if (un > 1e-12) {
        cl_scale(1.0 / un, u);
    } else {
        double ph[3];
        cl_sphere_basis(x, u, ph);
    }
}
