/* Closest points between backbones and the Hertz pair force, against
 * hand-computed cases, every degenerate case, brute-force sampling, and
 * continuity as the angle between backbones goes to zero. Core only. */
#include "core/hertz.h"
#include "core/segment.h"
#include "core/vec3.h"
#include "t.h"
#include <stdlib.h>

static cl_closest closest(double xi0, double xi1, double xi2, double ui0, double ui1, double ui2,
                          double hi, double xj0, double xj1, double xj2, double uj0, double uj1,
                          double uj2, double hj)
{
    double xi[3] = {xi0, xi1, xi2}, ui[3] = {ui0, ui1, ui2}, xj[3] = {xj0, xj1, xj2},
           uj[3] = {uj0, uj1, uj2};
    cl_scale(1.0 / cl_norm(ui), ui);
    cl_scale(1.0 / cl_norm(uj), uj);
    cl_closest c;
    cl_segment_closest(xi, ui, hi, xj, uj, hj, &c);
    return c;
}

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffffff) / (double)0x1000000;
}

/* torque on i about its centre and force, for a pair */
static void pair_ft(const double xi[3], const double ui[3], double li, const double xj[3],
                    const double uj[3], double lj, double F[3], double T[3])
{
    const double z[3] = {0, 0, 1};
    cl_contact ct;
    F[0] = F[1] = F[2] = T[0] = T[1] = T[2] = 0;
    if (!cl_hertz_pair(xi, ui, li, xj, uj, lj, 1.0, 4e6, z, &ct)) return;
    double r[3];
    cl_copy(ct.f, F);
    cl_sub(ct.c, xi, r);
    cl_cross(r, ct.f, T);
}

int main(void)
{
    cl_closest c;
    /* crossing at the centres */
    c = closest(0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 0, 1, 0, 2);
    CHECK_NEAR(c.r, 0, 1e-15, "crossing r");
    CHECK_NEAR(c.s, 0, 1e-15, "crossing s");
    /* skew in 3D, one above the other */
    c = closest(0, 0, 0, 1, 0, 0, 2, 0.5, 0.3, 1, 0, 1, 0, 2);
    CHECK_NEAR(c.r, 1, 1e-15, "skew r");
    CHECK_NEAR(c.s, 0.5, 1e-15, "skew s");
    CHECK_NEAR(c.t, -0.3, 1e-15, "skew t");
    /* T shape: j's end above i's middle */
    c = closest(0, 0, 0, 1, 0, 0, 2, 0, 1.5, 0, 0, 1, 0, 1);
    CHECK_NEAR(c.r, 0.5, 1e-15, "T r");
    CHECK_NEAR(c.t, -1, 1e-15, "T t");
    /* parallel, overlapping projections [-1, 2]: contact at the overlap's middle */
    c = closest(0, 0, 0, 1, 0, 0, 2, 1, 0.8, 0, 1, 0, 0, 2);
    CHECK_NEAR(c.r, 0.8, 1e-15, "parallel r");
    CHECK_NEAR(c.sc, 0.5, 1e-15, "parallel contact s");
    CHECK_NEAR(c.tc, -0.5, 1e-15, "parallel contact t");
    /* antiparallel: same contact point */
    c = closest(0, 0, 0, 1, 0, 0, 2, 1, 0.8, 0, -1, 0, 0, 2);
    CHECK_NEAR(c.r, 0.8, 1e-15, "antiparallel r");
    CHECK_NEAR(c.sc, 0.5, 1e-15, "antiparallel contact s");
    CHECK_NEAR(c.tc, 0.5, 1e-15, "antiparallel contact t");
    /* collinear, end to end with a gap of 0.5 */
    c = closest(0, 0, 0, 1, 0, 0, 2, 4.5, 0, 0, 1, 0, 0, 2);
    CHECK_NEAR(c.r, 0.5, 1e-15, "collinear r");
    CHECK_NEAR(c.sc, 2, 1e-15, "collinear contact s");
    CHECK_NEAR(c.tc, -2, 1e-15, "collinear contact t");
    /* collinear and overlapping */
    c = closest(0, 0, 0, 1, 0, 0, 2, 1, 0, 0, 1, 0, 0, 2);
    CHECK_NEAR(c.r, 0, 1e-15, "collinear overlap r");
    CHECK_NEAR(c.sc, 0.5, 1e-15, "collinear overlap contact");
    /* identical */
    c = closest(1, 2, 0, 0.6, 0.8, 0, 2, 1, 2, 0, 0.6, 0.8, 0, 2);
    CHECK_NEAR(c.r, 0, 1e-15, "identical r");
    CHECK_NEAR(c.sc, 0, 1e-15, "identical contact s");
    /* zero-length backbones: spheres */
    c = closest(0, 0, 0, 1, 0, 0, 0, 0.3, 0.4, 0, 0, 1, 0, 0);
    CHECK_NEAR(c.r, 0.5, 1e-15, "two points");
    c = closest(0, 0, 0, 1, 0, 0, 0, 3, 0.4, 0, 1, 0, 0, 2);
    CHECK_NEAR(c.r, sqrt(1 + 0.16), 1e-15, "point to segment end");
    c = closest(0, 0, 0, 1, 0, 0, 0, 1.5, 0.4, 0, 1, 0, 0, 2);
    CHECK_NEAR(c.r, 0.4, 1e-15, "point over segment");

    /* random pairs against brute-force sampling: the routine's distance is a
     * true distance (no sample beats it) and within the sampling error of the minimum */
    unsigned seed = 12345;
    for (int trial = 0; trial < 300; trial++) {
        double xi[3], ui[3], xj[3], uj[3];
        for (int d = 0; d < 3; d++) {
            xi[d] = 2 * frand(&seed) - 1;
            xj[d] = 2 * frand(&seed) - 1;
            ui[d] = frand(&seed) - 0.5;
            uj[d] = frand(&seed) - 0.5;
        }
        if (trial % 3 == 0) { xi[2] = xj[2] = ui[2] = uj[2] = 0; }
        if (trial % 5 == 0) cl_copy(ui, uj); /* parallel */
        cl_scale(1 / cl_norm(ui), ui);
        cl_scale(1 / cl_norm(uj), uj);
        double hi = 2 * frand(&seed), hj = 2 * frand(&seed);
        cl_segment_closest(xi, ui, hi, xj, uj, hj, &c);
        double best = 1e300;
        int M = 400;
        for (int a = 0; a <= M; a++)
            for (int b = 0; b <= M; b++) {
                double p[3], q[3], dv[3];
                cl_axpy(xi, -hi + 2 * hi * a / M, ui, p);
                cl_axpy(xj, -hj + 2 * hj * b / M, uj, q);
                cl_sub(p, q, dv);
                double dd = cl_norm(dv);
                if (dd < best) best = dd;
            }
        CHECK(c.r <= best + 1e-12, "trial %d: r %.15g above a sampled distance %.15g", trial, c.r,
              best);
        CHECK(c.r >= best - 2 * (hi + hj) / M, "trial %d: r %.15g far below sampled minimum %.15g",
              trial, c.r, best);
        CHECK(c.s >= -hi && c.s <= hi && c.t >= -hj && c.t <= hj,
              "trial %d: parameters outside the segments", trial);
    }

    /* swapping the cells of a pair flips the force and keeps the contact
     * point, parallel, nearly parallel and generic alike */
    for (int trial = 0; trial < 200; trial++) {
        double xi[3] = {0, 0, 0}, xj[3] = {2 * frand(&seed) - 1, 0.5 + 0.4 * frand(&seed), 0},
               z[3] = {0, 0, 1};
        double th = trial % 4 == 0 ? 0 : pow(10.0, -12 * frand(&seed)),
               a0 = 2 * M_PI * frand(&seed);
        double ui[3] = {cos(a0), sin(a0), 0}, uj[3] = {cos(a0 + th), sin(a0 + th), 0};
        double li = 1 + 4 * frand(&seed), lj = 1 + 4 * frand(&seed);
        cl_contact p, q;
        int hp = cl_hertz_pair(xi, ui, li, xj, uj, lj, 1.0, 4e6, z, &p),
            hq = cl_hertz_pair(xj, uj, lj, xi, ui, li, 1.0, 4e6, z, &q);
        CHECK(hp == hq, "trial %d: contact seen from both sides", trial);
        if (!hp) continue;
        double fs = cl_norm(p.f);
        /* angular momentum about the origin: x_i x F + (c - x_i) x F + x_j x (-F) + (c - x_j) x
         * (-F) = 0 */
        {
            double ri[3], rj[3], a[3], b[3], e[3], g[3], L[3];
            cl_sub(p.c, xi, ri);
            cl_sub(p.c, xj, rj);
            cl_cross(xi, p.f, a);
            cl_cross(ri, p.f, b);
            cl_cross(xj, p.f, e);
            cl_cross(rj, p.f, g);
            for (int d = 0; d < 3; d++) L[d] = a[d] + b[d] - e[d] - g[d];
            CHECK(cl_norm(L) <= 1e-9 * fs * (1 + cl_norm(xj)),
                  "trial %d: pair conserves angular momentum (%g)", trial, cl_norm(L));
        }
        for (int d = 0; d < 3; d++) {
            CHECK(fabs(p.f[d] + q.f[d]) <= 1e-12 * fs,
                  "trial %d: force antisymmetric: %g %g (h %g, angle %g)", trial, p.f[d], q.f[d],
                  p.h, th);
            CHECK(fabs(p.c[d] - q.c[d]) <= 1e-12, "trial %d: contact point symmetric (%g)", trial,
                  p.c[d] - q.c[d]);
        }
    }

    /* the Hertz force by hand: parallel rods 0.9 apart, h = 0.1 */
    {
        double xi[3] = {0, 0.9, 0}, xj[3] = {0.5, 0, 0}, u[3] = {1, 0, 0}, z[3] = {0, 0, 1};
        cl_contact ct;
        CHECK(cl_hertz_pair(xi, u, 4, xj, u, 4, 1.0, 4e6, z, &ct) == 1, "overlap detected");
        CHECK_NEAR(ct.f[1], 4e6 * pow(0.1, 1.5), 1e-7, "Hertz magnitude");
        CHECK_NEAR(ct.f[0], 0, 1e-12, "force normal to the rods");
        CHECK_NEAR(ct.c[0], 0.25, 1e-12, "contact at the overlap's middle");
        CHECK_NEAR(ct.c[1], 0.45, 1e-12, "contact between the backbones");
        CHECK(cl_hertz_pair(xi, u, 4, (double[]){0, -0.2, 0}, u, 4, 1.0, 4e6, z, &ct) == 0,
              "no force beyond d0");
    }
    /* crossing and identical backbones: a finite force in the plane */
    {
        double z[3] = {0, 0, 1};
        cl_contact ct;
        double a[3] = {0, 0, 0}, b[3] = {0.2, 0, 0}, ux[3] = {1, 0, 0}, uy[3] = {0, 1, 0};
        CHECK(cl_hertz_pair(b, ux, 3, a, uy, 3, 1.0, 4e6, z, &ct) == 1, "crossing overlaps");
        CHECK(isfinite(ct.f[0]) && fabs(ct.f[2]) == 0 && fabs(ct.f[0]) > 0,
              "crossing force finite, in plane, pushing apart: %g %g %g", ct.f[0], ct.f[1],
              ct.f[2]);
        CHECK(ct.f[0] > 0, "crossing force pushes i toward its side");
        CHECK(cl_hertz_pair(a, ux, 3, a, ux, 3, 1.0, 4e6, z, &ct) == 1, "identical overlaps");
        CHECK(isfinite(ct.f[0] + ct.f[1] + ct.f[2]) && ct.f[2] == 0 && cl_norm(ct.f) > 0,
              "identical force finite, in plane");
        CHECK(cl_hertz_pair(a, ux, 0, a, ux, 0, 1.0, 4e6, z, &ct) == 1 && isfinite(cl_norm(ct.f)),
              "coincident spheres finite");
    }
    /* continuity as the angle goes to zero: nearly parallel rods 0.8 apart,
     * j offset along the axis so the true closest point is an end of the overlap */
    {
        double xi[3] = {0, 0, 0}, ui[3] = {1, 0, 0}, F0[3], T0[3];
        double xj[3] = {1.0, 0.8, 0}, uj0[3] = {1, 0, 0};
        pair_ft(xi, ui, 4, xj, uj0, 4, F0, T0);
        CHECK(cl_norm(F0) > 0, "parallel pair in contact");
        double prevdF = 1e300;
        for (int e = 2; e <= 12; e++) {
            double th = pow(10.0, -e), F[3], T[3], dF[3], dT[3];
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                double uj[3] = {cos(th), sgn * sin(th), 0};
                pair_ft(xi, ui, 4, xj, uj, 4, F, T);
                cl_sub(F, F0, dF);
                cl_sub(T, T0, dT);
                double rel = cl_norm(dF) / cl_norm(F0), relT = cl_norm(dT) / (cl_norm(F0) * 2.0);
                CHECK(isfinite(rel) && isfinite(relT), "finite at angle 1e-%d", e);
                CHECK(rel < 50 * th + 1e-13, "force continuous at angle 1e-%d: rel change %g", e,
                      rel);
                CHECK(relT < 2e6 * th + 1e-12, "torque continuous at angle 1e-%d: rel change %g", e,
                      relT);
                if (e > 6)
                    CHECK(relT < 1e-6 * 10, "torque near the parallel value at 1e-%d: %g", e, relT);
                if (sgn == 1) {
                    CHECK(rel <= prevdF + 1e-15, "force change shrinks with the angle");
                    prevdF = rel;
                }
            }
        }
    }
    return T_DONE();
}
