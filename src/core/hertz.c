/* hertz.c: the out-of-line parts of the Hertz contact (hertz.h): the
 * fallback normal for backbones that touch or cross, and cl_hertz_pair for
 * callers outside the contact kernel, which inlines the same body
 * (cl_hertz_pair_inline), so both give the same bits. */
#include "hertz.h"
#include "segment.h"
#include "vec3.h"

/* A unit normal for touching or crossing backbones, in the tangent plane
 * and antisymmetric under swapping the cells: along x_i - x_j; failing that
 * (centres together), along n x (u_i - u_j); failing that (identical
 * cells), n x u_i. */
void cl_hertz_fallback_normal(const double xi[3], const double ui[3], const double xj[3],
                              const double uj[3], const double n_in[3], double N[3])
{
    double d[3], p[3], n[3], du[3];
    if (n_in) {
        cl_copy(n_in, n);
    } else { /* on a sphere centred at the origin: the normal at the pair */
        cl_add(xi, xj, n);
        if (cl_norm(n) == 0.0) cl_copy(xi, n);
        cl_scale(1.0 / cl_norm(n), n);
    }
    cl_sub(xi, xj, d);
    cl_axpy(d, -cl_dot(d, n), n, d);
    double dn = cl_norm(d);
    if (dn > 1e-12) {
        cl_scale(1.0 / dn, d);
        cl_copy(d, N);
        return;
    }
    cl_sub(ui, uj, du);
    cl_cross(n, du, p);
    double pn = cl_norm(p);
    if (pn <= 1e-12) {
        cl_cross(n, ui, p);
        pn = cl_norm(p);
    }
    if (pn > 1e-12) {
        cl_scale(1.0 / pn, p);
        cl_copy(p, N);
        return;
    }
    N[0] = 1.0;
    N[1] = 0.0;
    N[2] = 0.0;
}

int cl_hertz_pair(const double xi[3], const double ui[3], double li, const double xj[3],
                  const double uj[3], double lj, double d0, double stiffness,
                  const double n_surf[3], cl_contact *out)
{
    return cl_hertz_pair_inline(xi, ui, li, xj, uj, lj, d0, stiffness, n_surf, out);
}
