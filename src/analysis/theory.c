/* theory.c: the strain-element theory's predictions at one point of each
 * geometry (velocity, net strain rate E, predicted order <S>, whether E
 * has no negative component), and the length a run gives each geometry's
 * profile (sphere or wall radius, channel outlet, a free colony's reach). */
#include "theory.h"
#include <math.h>

const char *cl_geometry_name(cl_geometry g)
{
    static const char *names[] = {"unconfined", "channel", "inward", "sphere"};
    return g >= 0 && g <= CL_GEOM_SPHERE ? names[g] : "?";
}

cl_theory_point cl_theory_at(cl_geometry g, double coord, double k_g, double rho_rate, double R)
{
    cl_theory_point p = {.coord = coord};
    double k = k_g - rho_rate;
    switch (g) {
        case CL_GEOM_UNCONFINED:
            p.velocity = 0.5 * k * coord;
            p.e11 = p.e22 = 0.5 * k;
            break;
        case CL_GEOM_CHANNEL:
            p.velocity = k * coord;
            p.e11 = k;
            p.e22 = 0.0;
            break;
        case CL_GEOM_INWARD: {
            double r = coord;
            if (r <= 0.0) { /* the centre, where the inward flow converges: E diverges */
                p.velocity = -INFINITY;
                p.e11 = INFINITY;
                p.e22 = -INFINITY;
                break;
            }
            p.velocity = -k * (R * R - r * r) / (2.0 * r);
            p.e11 = k * (r * r + R * R) / (2.0 * r * r);
            p.e22 = k * (r * r - R * R) / (2.0 * r * r);
            break;
        }
        case CL_GEOM_SPHERE: {
            double th = coord, c = cos(th);
            /* k tan(theta/2), written as k sin/(1 + cos) to stay finite at the north pole */
            p.velocity = c > -1.0 ? k * sin(th) / (1.0 + c) : INFINITY;
            p.e11 = c > -1.0 ? k / (1.0 + c) : INFINITY;
            p.e22 = c > -1.0 ? k * c / (1.0 + c) : -INFINITY;
            break;
        }
    }
    double gamma = k_g > 0 ? 0.5 * rho_rate / k_g : 0.0;
    p.s_pred = k_g > 0 ? 2.0 * (p.e11 / k_g + gamma) - 1.0 : NAN;
    p.valid = p.e11 >= 0.0 && p.e22 >= 0.0;
    return p;
}

double cl_theory_run_length(cl_geometry g, const cl_theory_run *r)
{
    if (g != r->geometry) return 0.0;
    switch (g) {
        case CL_GEOM_SPHERE: return r->sphere_radius;
        case CL_GEOM_INWARD: return r->wall_radius;
        case CL_GEOM_CHANNEL: return r->outlet;
        case CL_GEOM_UNCONFINED: return r->colony_radius;
    }
    return 0.0;
}

double cl_theory_colony_radius(const double *r, const double *cells, int n)
{
    const double half = n > 1 ? 0.5 * (r[1] - r[0]) : r[0];
    for (int k = n - 1; k >= 0; k--)
        if (cells[k] > 0) return r[k] + half;
    return 0.0;
}
