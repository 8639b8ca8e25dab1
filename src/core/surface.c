/* surface.c: the sphere's local basis and projection (surface.h). Neither
 * returns a NaN: at x = 0 the basis is the north pole's and the projection
 * leaves x where it is, and an axis along the normal becomes theta-hat. */
#include "surface.h"
#include "fastmath.h"
#include "lanes.h"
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

/* The lanes' projection, with cl_sphere_project's operations; a lane whose
 * axis ends along the normal is finished by cl_sphere_basis, as there. */
CL_LANE_INLINE void project_lanes(double *x, double *u, double R)
{
    cl_lane X[3], U[3], N[3];
    cl_lane_load3(x, X);
    cl_lane_load3(u, U);
    const cl_lane r = cl_lane_sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]), s = R / r;
    const cl_lane_mask on = r > 0.0;
    for (int d = 0; d < 3; d++) {
        X[d] = cl_lane_sel(on, X[d] * s, X[d]);
        N[d] = X[d] / R;
    }
    const cl_lane m = -(U[0] * N[0] + U[1] * N[1] + U[2] * N[2]);
    for (int d = 0; d < 3; d++) U[d] = U[d] + m * N[d];
    const cl_lane un = cl_lane_sqrt(U[0] * U[0] + U[1] * U[1] + U[2] * U[2]), inv = 1.0 / un;
    const cl_lane_mask ok = un > 1e-12;
    for (int d = 0; d < 3; d++) U[d] = cl_lane_sel(ok, U[d] * inv, U[d]);
    cl_lane_store3(x, X);
    cl_lane_store3(u, U);
    double okd[CL_LANES];
    cl_lane_store(okd, cl_lane_sel(ok, cl_lane_of(1.0), cl_lane_of(0.0)));
    for (int k = 0; k < CL_LANES; k++)
        if (okd[k] == 0.0) {
            double ph[3];
            cl_sphere_basis(x + 3 * k, u + 3 * k, ph);
        }
}

CL_VECTOR_CLONES void cl_sphere_project_cells(double *restrict x, double *restrict u, size_t n,
                                              double R)
{
    size_t i = 0;
    for (; i + CL_LANES <= n; i += CL_LANES) project_lanes(x + 3 * i, u + 3 * i, R);
    for (; i < n; i++) cl_sphere_project(x + 3 * i, u + 3 * i, R);
}

/* One cell's: n = x / |x|, f -= (f.n) n, t = (t.n) n. */
static inline void tangent_cell(const double x[3], double f[3], double t[3])
{
    double n[3] = {x[0], x[1], x[2]};
    cl_scale(1.0 / cl_norm(n), n);
    cl_axpy(f, -cl_dot(f, n), n, f);
    double tn = cl_dot(t, n);
    t[0] = tn * n[0];
    t[1] = tn * n[1];
    t[2] = tn * n[2];
}

CL_VECTOR_CLONES void cl_sphere_tangent_cells(const double *restrict x, double *restrict f,
                                              double *restrict t, size_t n)
{
    size_t i = 0;
    for (; i + CL_LANES <= n; i += CL_LANES) {
        cl_lane X[3], F[3], T[3];
        cl_lane_load3(x + 3 * i, X);
        cl_lane_load3(f + 3 * i, F);
        cl_lane_load3(t + 3 * i, T);
        const cl_lane s = 1.0 / cl_lane_sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
        for (int d = 0; d < 3; d++) X[d] = X[d] * s;
        const cl_lane m = -(F[0] * X[0] + F[1] * X[1] + F[2] * X[2]);
        for (int d = 0; d < 3; d++) F[d] = F[d] + m * X[d];
        const cl_lane tn = T[0] * X[0] + T[1] * X[1] + T[2] * X[2];
        for (int d = 0; d < 3; d++) T[d] = tn * X[d];
        cl_lane_store3(f + 3 * i, F);
        cl_lane_store3(t + 3 * i, T);
    }
    for (; i < n; i++) tangent_cell(x + 3 * i, f + 3 * i, t + 3 * i);
}
