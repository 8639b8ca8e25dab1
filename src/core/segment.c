#include "segment.h"
#include "vec3.h"

static inline double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* |r + s ui - t uj|^2 written with the precomputed dot products. */
static inline double dist2(double rr, double d1, double d2, double c, double s, double t)
{
    double v = rr + s * s + t * t + 2.0 * s * d1 - 2.0 * t * d2 - 2.0 * s * t * c;
    return v > 0.0 ? v : 0.0;
}

static inline int closest_impl(const double xi[3], const double ui[3], double hi,
                               const double xj[3], const double uj[3], double hj, double rcut2, cl_closest *out)
{
    double r[3];
    cl_sub(xi, xj, r);
    double d1 = cl_dot(ui, r), d2 = cl_dot(uj, r), c = cl_dot(ui, uj), rr = cl_dot(r, r);
    double sin2 = 1.0 - c * c;
    if (sin2 < 0.0) sin2 = 0.0;

    double best_s = 0, best_t = 0, best = -1.0;
    /* interior stationary point */
    if (sin2 > 1e-300) {
        double s = (c * d2 - d1) / sin2, t = (d2 - c * d1) / sin2;
        if (s >= -hi && s <= hi && t >= -hj && t <= hj) {
            best = dist2(rr, d1, d2, c, s, t);
            best_s = s; best_t = t;
        }
    }
    /* edges s = +-hi with the best t, and t = +-hj with the best s */
    for (int k = 0; k < 4; k++) {
        double s, t;
        if (k < 2) {
            s = k == 0 ? -hi : hi;
            t = clampd(d2 + c * s, -hj, hj);
        } else {
            t = k == 2 ? -hj : hj;
            s = clampd(-d1 + c * t, -hi, hi);
        }
        double v = dist2(rr, d1, d2, c, s, t);
        if (best < 0.0 || v < best) { best = v; best_s = s; best_t = t; }
    }
    /* the quadratic form loses digits for large |r| (relative 1e-16 of |r|^2,
     * far inside the margin below), so it only decides the early exit; the
     * distance itself is recomputed from the points */
    if (best > rcut2) return 0;
    double pi[3], pj[3], dv[3];
    cl_axpy(xi, best_s, ui, pi);
    cl_axpy(xj, best_t, uj, pj);
    cl_sub(pi, pj, dv);
    out->r = cl_norm(dv);
    out->s = best_s;
    out->t = best_t;
    out->sc = best_s;
    out->tc = best_t;

    if (sin2 < CL_PARALLEL_BLEND) {
        /* the middle of the overlap, seen from each backbone in turn and
         * averaged, so that swapping i and j gives the same contact point */
        double a = -d1 - c * hj, b = -d1 + c * hj;
        double lo = a < b ? a : b, hi2 = a < b ? b : a;
        if (lo < -hi) lo = -hi;
        if (hi2 > hi) hi2 = hi;
        double a2 = d2 - c * hi, b2 = d2 + c * hi;
        double lo2 = a2 < b2 ? a2 : b2, hj2 = a2 < b2 ? b2 : a2;
        if (lo2 < -hj) lo2 = -hj;
        if (hj2 > hj) hj2 = hj;
        if (lo <= hi2 && lo2 <= hj2) {
            double sm_i = 0.5 * (lo + hi2), tm_j = 0.5 * (lo2 + hj2);
            double sm = 0.5 * (sm_i + clampd(-d1 + c * tm_j, -hi, hi));
            double tm = 0.5 * (tm_j + clampd(d2 + c * sm_i, -hj, hj));
            double beta = sin2 / CL_PARALLEL_BLEND;
            out->sc = beta * best_s + (1.0 - beta) * sm;
            out->tc = beta * best_t + (1.0 - beta) * tm;
        }
    }
    return 1;
}

void cl_segment_closest(const double xi[3], const double ui[3], double hi,
                        const double xj[3], const double uj[3], double hj, cl_closest *out)
{
    closest_impl(xi, ui, hi, xj, uj, hj, INFINITY, out);
}

int cl_segment_within(const double xi[3], const double ui[3], double hi,
                      const double xj[3], const double uj[3], double hj, double rcut, cl_closest *out)
{
    double margin = 1e-9 * (1.0 + rcut * rcut);
    if (!closest_impl(xi, ui, hi, xj, uj, hj, rcut * rcut + margin, out)) return 0;
    return out->r < rcut;
}
