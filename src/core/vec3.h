/* vec3.h: small inline 3-vector helpers on double[3].
 * Every geometric routine in the core uses these, so positions, axes, forces
 * and torques are plain arrays that HDF5 and SHA-256 can read directly. */
#ifndef CL_VEC3_H
#define CL_VEC3_H
#include <math.h>

static inline double cl_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void cl_cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2],
           z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}
static inline void cl_sub(const double a[3], const double b[3], double out[3])
{
    out[0] = a[0] - b[0];
    out[1] = a[1] - b[1];
    out[2] = a[2] - b[2];
}
static inline void cl_add(const double a[3], const double b[3], double out[3])
{
    out[0] = a[0] + b[0];
    out[1] = a[1] + b[1];
    out[2] = a[2] + b[2];
}
/* out = a + s*b */
static inline void cl_axpy(const double a[3], double s, const double b[3], double out[3])
{
    out[0] = a[0] + s * b[0];
    out[1] = a[1] + s * b[1];
    out[2] = a[2] + s * b[2];
}
static inline void cl_scale(double s, double a[3])
{
    a[0] *= s;
    a[1] *= s;
    a[2] *= s;
}
static inline double cl_norm2(const double a[3]) { return cl_dot(a, a); }
static inline double cl_norm(const double a[3]) { return sqrt(cl_dot(a, a)); }
static inline void cl_copy(const double a[3], double out[3])
{
    out[0] = a[0];
    out[1] = a[1];
    out[2] = a[2];
}
#endif
