/* Analysis against configurations with known answers, the theory against
 * its closed forms and limits, and Welford statistics against direct sums. */
#include "analysis/derived.h"
#include "analysis/frame.h"
#include "analysis/theory.h"
#include "analysis/welford.h"
#include "core/surface.h"
#include "helpers.h"
#include <string.h>

static const char *sphere_scene =
    "surface: {kind: sphere, radius: 10 um}\neffects: {}\ninitial: {kind: random, count: 300, "
    "radius: 100 um, length: 1 um}\n"
    "stop: {steps: 1}\nanalysis: {coverages: [0.5], slices: 20, velocity_window: 0 h}\nseed: 4\n";

static int frame_ok(const cl_frame *f)
{
    for (size_t i = 0; i < f->n; i++)
        for (int q = 0; q < CL_NQ; q++)
            if (f->q[q] && !isfinite(f->q[q][i])) return 0;
    for (int k = 0; k < f->nslices; k++) {
        if (!isfinite(f->coord[k]) || !isfinite(f->rho_local[k]) || !isfinite(f->count[k]))
            return 0;
        for (int q = 0; q < CL_NQ; q++)
            if (f->mean[q] && !isfinite(f->mean[q][k])) return 0;
    }
    return isfinite(f->rho_bulk) && isfinite(f->coverage);
}

/* Sets every axis to cos(a) e1 + sin(a) e2 of its local sphere basis. */
static void orient(cl_sim *s, double angle, int random)
{
    for (size_t i = 0; i < s->c.n; i++) {
        double th[3], ph[3], a = random ? 2 * M_PI * urand() : angle;
        cl_sphere_basis(s->c.x + 3 * i, th, ph);
        for (int d = 0; d < 3; d++) s->c.u[3 * i + d] = cos(a) * th[d] + sin(a) * ph[d];
    }
}

int main(void)
{
    cl_scene sc;
    cl_sim s;
    cl_frame f;
    if (make_sim(&s, &sc, sphere_scene) != 0) {
        CHECK(0, "scene");
        return T_DONE();
    }
    CHECK(s.c.n == 300, "placed 300 cells");

    /* slices: equal areas that sum to the sphere's */
    cl_frame_compute(&f, &s, 0.5, 0);
    double total = 0;
    for (int k = 0; k < f.nslices; k++) {
        total += f.area[k];
        CHECK_NEAR(f.area[k], f.area[0], 1e-12, "equal-area slices");
    }
    CHECK_NEAR(total, 4 * M_PI * 100, 1e-9, "slice areas sum to 4 pi R^2");
    CHECK_NEAR(f.coord[0], acos(1 - 1.0 / 20), 1e-15, "first slice centre");
    CHECK_NEAR(f.coord[19], M_PI - acos(1 - 1.0 / 20), 1e-12, "last slice centre");
    /* the packing fraction of the arrangement, by hand: the cells' areas in each slice */
    for (int k = 0; k < f.nslices; k += 7) {
        double a = 0;
        for (size_t i = 0; i < s.c.n; i++) {
            double z = s.c.x[3 * i + 2];
            if (z < 10 - k * 1.0 && z >= 10 - (k + 1) * 1.0) a += s.c.l[i] + M_PI / 4;
        }
        CHECK_NEAR(f.rho_local[k], a / (4 * M_PI * 100 / 20), 1e-12,
                   "local packing fraction by hand");
    }
    cl_frame_free(&f);

    /* order: along theta-hat S = 1, along phi-hat S = -1, random axes S ~ 0 */
    orient(&s, 0, 0);
    cl_frame_compute(&f, &s, 0.5, 0);
    for (size_t i = 0; i < f.n; i++)
        CHECK(fabs(f.q[CL_Q_S][i] - 1) < 1e-12, "S = 1 along theta-hat (cell %zu: %g)", i,
              f.q[CL_Q_S][i]);
    cl_frame_free(&f);
    orient(&s, M_PI / 2, 0);
    cl_frame_compute(&f, &s, 0.5, 0);
    for (size_t i = 0; i < f.n; i++)
        CHECK(fabs(f.q[CL_Q_S][i] + 1) < 1e-12, "S = -1 along phi-hat");
    cl_frame_free(&f);
    orient(&s, 0, 1);
    cl_frame_compute(&f, &s, 0.5, 0);
    {
        cl_welford w = {0};
        for (size_t i = 0; i < f.n; i++) cl_welford_add(&w, f.q[CL_Q_S][i]);
        CHECK(fabs(w.mean) < 3 * cl_welford_sem(&w), "isotropic axes: S = %g within 3 SE (%g) of 0",
              w.mean, cl_welford_sem(&w));
        /* G's trace is g/(l + d0), A's is 0 */
        for (size_t i = 0; i < f.n; i++) {
            CHECK_NEAR(f.q[CL_Q_G11][i] + f.q[CL_Q_G22][i], s.c.g[i] / (s.c.l[i] + 1.0), 1e-14,
                       "trace G");
            CHECK_NEAR(f.q[CL_Q_A11][i] + f.q[CL_Q_A22][i], 0, 0, "trace A");
        }
    }
    cl_frame_free(&f);

    /* a prescribed velocity field dtheta/dt = k tan(theta/2) is recovered
     * slice by slice; a rigid rotation about z gives theta_dot = 0 */
    const double k = 0.6, R = 10;
    for (size_t i = 0; i < s.c.n; i++) {
        double th[3], ph[3], *x = s.c.x + 3 * i, theta = acos(x[2] / R);
        cl_sphere_basis(x, th, ph);
        for (int d = 0; d < 3; d++) s.c.v[3 * i + d] = R * k * tan(theta / 2) * th[d];
    }
    cl_frame_compute(&f, &s, 0.5, 0);
    for (int q = 1; q < 19; q++) {
        /* the slice mean of tan(theta/2) against its value at the slice centre: equal within the
         * slice's curvature */
        double want = k * tan(f.coord[q] / 2);
        CHECK(fabs(f.mean[CL_Q_VEL1][q] - want) < 0.03 * want + 0.01,
              "slice %d: theta_dot %g, field %g", q, f.mean[CL_Q_VEL1][q], want);
    }
    cl_frame_free(&f);
    for (size_t i = 0; i < s.c.n; i++) {
        double z[3] = {0, 0, 2.5};
        cl_cross(z, s.c.x + 3 * i, s.c.v + 3 * i);
    }
    cl_frame_compute(&f, &s, 0.5, 0);
    for (size_t i = 0; i < f.n; i++)
        CHECK(fabs(f.q[CL_Q_VEL1][i]) < 1e-12, "rigid rotation: theta_dot = 0 (%g)",
              f.q[CL_Q_VEL1][i]);
    cl_frame_free(&f);

    /* cells exactly at both poles: finite everywhere, empty slices read n = 0 */
    s.c.n = 2;
    double north[3] = {0, 0, 10}, south[3] = {0, 0, -10};
    memcpy(s.c.x, north, sizeof north);
    memcpy(s.c.x + 3, south, sizeof south);
    s.c.u[0] = 1;
    s.c.u[1] = 0;
    s.c.u[2] = 0;
    s.c.u[3] = 0;
    s.c.u[4] = 1;
    s.c.u[5] = 0;
    for (int d = 0; d < 6; d++) {
        s.c.v[d] = 0.3;
        s.c.w[d] = 0.7;
    }
    cl_frame_compute(&f, &s, 0.5, 0);
    CHECK(frame_ok(&f), "two cells at the poles: no NaN");
    CHECK(f.count[0] == 1 && f.count[19] == 1 && f.count[7] == 0,
          "pole cells in the end slices, middle slices empty");
    CHECK(f.mean[CL_Q_S][7] == 0 && f.rho_local[7] == 0, "empty slice reads zeros");
    CHECK_NEAR(f.q[CL_Q_S][0], 1, 1e-15, "north pole: theta-hat is +x");
    CHECK_NEAR(f.q[CL_Q_S][1], -1, 1e-15, "south pole: y is phi-hat");
    cl_frame_free(&f);
    cl_sim_free(&s);
    cl_scene_free(&sc);

    /* the pressure of one overlapping pair, by hand: two parallel rods a
     * distance 0.8 apart; each has sigma_nn = F (0.8/2) / a along the normal */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {contact: {}}\noutput: {stress: true}\n"
                 "initial: {kind: list, cells: [{position: [0 um, 0 um], length: 4 um}, {position: "
                 "[0 um, 0.8 um], length: 4 um}]}\n"
                 "stop: {steps: 1}\nanalysis: {coverages: [], every: 1 h, bin_width: 5 um}\n") ==
        0) {
        run_steps(&s, 1);
        memcpy(s.c.x, (double[]){0, 0, 0}, 3 * sizeof(double));
        memcpy(s.c.x + 3, (double[]){0, 0.8, 0}, 3 * sizeof(double));
        memset(s.virial, 0, 18 * sizeof *s.virial);
        for (int k2 = 0; k2 < s.nstage[CL_STAGE_FORCE]; k2++)
            s.stage[CL_STAGE_FORCE][k2].fn(s.stage[CL_STAGE_FORCE][k2].ctx, &s);
        cl_frame_compute(&f, &s, 0, 1);
        double F = 4e6 * pow(0.2, 1.5), a = 4 + M_PI / 4, want = F * 0.4 / a;
        /* the centroid is (0, 0.4): each cell's radial direction is along y, the normal */
        CHECK_NEAR(f.q[CL_Q_SIG11][0], want, 1e-9 * want, "sigma along the normal");
        CHECK_NEAR(f.q[CL_Q_SIG22][0], 0, 1e-9 * want, "no stress along the rods");
        CHECK_NEAR(f.q[CL_Q_PRESSURE][0], want / 2, 1e-9 * want, "pressure = (s11 + s22)/2");
        CHECK_NEAR(f.q[CL_Q_PRESSURE][1], want / 2, 1e-9 * want, "same pressure on the partner");
        CHECK(f.q[CL_Q_PRESSURE][0] > 0, "compression is positive");
        CHECK(frame_ok(&f), "pair frame finite");
        cl_frame_free(&f);
        /* a colony of one cell */
        s.c.n = 1;
        cl_frame_compute(&f, &s, 0, 1);
        CHECK(frame_ok(&f) && f.nslices >= 1 && f.count[0] == 1,
              "one-cell colony analysed, finite");
        cl_frame_free(&f);
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "pair scene");

    /* theory: closed forms and limits */
    for (double th = 0; th < M_PI - 1e-3; th += 0.05) {
        cl_theory_point p = cl_theory_at(CL_GEOM_SPHERE, th, 0.6, 0.2, 0);
        CHECK_NEAR(p.e11 + p.e22, 0.4, 1e-12, "sphere: E_tt + E_pp = k_eff");
        CHECK_NEAR(p.velocity, 0.4 * tan(th / 2), 1e-12, "sphere: theta_dot = k_eff tan(theta/2)");
        CHECK(p.valid == (th <= M_PI / 2 + 1e-12), "sphere: valid exactly up to pi/2 (theta %g)",
              th);
        if (th < M_PI / 2 - 1e-9) CHECK(p.e22 > 0, "E_pp > 0 before the equator");
        if (th > M_PI / 2 + 1e-9) CHECK(p.e22 < 0, "E_pp < 0 past the equator");
    }
    {
        cl_theory_point p = cl_theory_at(CL_GEOM_SPHERE, 0, 0.6, 0.2, 0);
        CHECK_NEAR(p.e11, 0.2, 1e-15, "pole: E_tt = k/2");
        CHECK_NEAR(p.e22, 0.2, 1e-15, "pole: E_pp = k/2");
        CHECK_NEAR(p.s_pred, 0, 1e-15, "pole: predicted S = 0 (with +gamma)");
        CHECK_NEAR(p.velocity, 0, 0, "pole: no velocity");
        p = cl_theory_at(CL_GEOM_UNCONFINED, 7, 0.6, 0.2, 0);
        CHECK_NEAR(p.velocity, 0.2 * 7, 1e-15, "unconfined: v_r = k r/2");
        CHECK_NEAR(p.s_pred, 0, 1e-15, "unconfined: S = 0");
        p = cl_theory_at(CL_GEOM_CHANNEL, 3, 0.6, 0, 0);
        CHECK_NEAR(p.velocity, 1.8, 1e-15, "channel: v_x = k x");
        CHECK(p.e11 == 0.6 && p.e22 == 0 && p.valid, "channel: E = diag(k, 0)");
        CHECK_NEAR(p.s_pred, 1, 1e-15, "channel: S = 1");
        p = cl_theory_at(CL_GEOM_INWARD, 5, 0.6, 0, 20);
        CHECK_NEAR(p.velocity, -0.6 * (400 - 25) / 10, 1e-12, "inward: v_r = -k (R^2 - r^2)/2r");
        CHECK_NEAR(p.e11 + p.e22, 0.6, 1e-12, "inward: trace k");
        CHECK(p.e11 > 0 && p.e22 < 0 && !p.valid, "inward: E_tt < 0 inside, prediction invalid");
        p = cl_theory_at(CL_GEOM_INWARD, 20, 0.6, 0, 20);
        CHECK_NEAR(p.velocity, 0, 1e-15, "inward: at rest at the wall");
    }

    /* Welford: one pass and merged chunks against the two-pass formulas */
    {
        double x[1000], sum = 0, ss = 0;
        for (int i = 0; i < 1000; i++) {
            x[i] = 1e6 + urand() * 3;
            sum += x[i];
        }
        double mean = sum / 1000;
        for (int i = 0; i < 1000; i++) ss += (x[i] - mean) * (x[i] - mean);
        cl_welford all = {0}, a = {0}, b = {0}, c = {0};
        for (int i = 0; i < 1000; i++) {
            cl_welford_add(&all, x[i]);
            cl_welford_add(i < 100 ? &a : (i < 700 ? &b : &c), x[i]);
        }
        cl_welford m = {0};
        cl_welford_merge(&m, &c);
        cl_welford_merge(&m, &a);
        cl_welford_merge(&m, &b);
        CHECK_NEAR(all.mean, mean, 1e-9, "Welford mean");
        CHECK_NEAR(cl_welford_std(&all), sqrt(ss / 999), 1e-9, "Welford std");
        CHECK_NEAR(cl_welford_sem(&all), sqrt(ss / 999) / sqrt(1000), 1e-10, "Welford sem");
        CHECK_NEAR(m.mean, all.mean, 1e-9, "merged mean");
        CHECK_NEAR(cl_welford_std(&m), cl_welford_std(&all), 1e-9, "merged std");
        CHECK(m.n == 1000, "merged count");
        cl_welford one = {0};
        cl_welford_add(&one, 5);
        CHECK(cl_welford_std(&one) == 0 && cl_welford_sem(&one) == 0,
              "one value: no spread, not NaN");
    }
    return T_DONE();
}
