/* The three estimates of rho_dot/rho (analysis/density_rate.h) on synthetic
 * frames with known answers, the top-half packing fraction at coverage 0.2,
 * and the area-weighted slice means. */
#include "analysis/density_rate.h"
#include "analysis/frame.h"
#include "core/surface.h"
#include "helpers.h"
#include <string.h>

static cl_frame scalars(double target, int by_time, double t, double coverage, double rho)
{
    cl_frame f;
    memset(&f, 0, sizeof f);
    f.target = target;
    f.by_time = by_time;
    f.time = t;
    f.coverage = coverage;
    f.rho_bulk = rho;
    f.n = 1000;
    f.rho_rate_flux = NAN;
    return f;
}

/* A point of an even (Fibonacci) covering of the sphere of radius R. */
static void fibonacci(size_t i, size_t n, double R, double x[3])
{
    double z = 1.0 - (2.0 * (double)i + 1.0) / (double)n, r = sqrt(1.0 - z * z),
           phi = (double)i * M_PI * (3.0 - sqrt(5.0));
    x[0] = R * r * cos(phi);
    x[1] = R * r * sin(phi);
    x[2] = R * z;
}

static void loglinear_and_frames(void)
{
    /* an exponential rho(t): the fit is exact */
    double t[6], rho[6];
    for (int k = 0; k < 6; k++) {
        t[k] = 0.7 * k;
        rho[k] = 0.4 * exp(0.31 * t[k]);
    }
    int used;
    CHECK_NEAR(cl_rho_rate_loglinear(t, rho, 6, &used), 0.31, 1e-12,
               "log-linear slope of an exponential");
    CHECK(used == 6, "used %d of 6 points", used);
    CHECK_NEAR(cl_rho_rate_loglinear(t, rho, 1, &used), 0.0, 0, "one point: no rate");
    CHECK(used == 0, "one point: none used");

    /* a top half that fills (rate 0.9 /h up to coverage 0.6) then compresses (0.1 /h):
     * the bulk rate sees only the compression, the paper's every frame from 0.2 to 1.0 */
    double cov[5] = {0.2, 0.4, 0.6, 0.8, 1.0}, tt[5], rr[5];
    cl_frame fr[8];
    size_t n = 0;
    for (int k = 0; k < 5; k++) {
        tt[k] = 1.0 * k;
        rr[k] = k <= 2 ? 0.4 * exp(0.9 * tt[k]) : 0.4 * exp(0.9 * 2.0) * exp(0.1 * (tt[k] - 2.0));
        fr[n++] = scalars(cov[k], 0, tt[k], cov[k] + 1e-4, rr[k]);
    }
    fr[n++] = scalars(1.2, 0, 5.0, 1.2, 50.0); /* past the paper's frames */
    fr[n++] = scalars(4.5, 1, 4.5, 1.1, 1e-3); /* a frame on the time cadence */
    fr[n++] = scalars(1.3, 0, 4.0, 1.3, 99.0); /* same time as the last: counted once in bulk */
    int ub, up;
    double bulk = cl_rho_rate_bulk(fr, 5, 0.6, 0, &ub);
    CHECK_NEAR(bulk, 0.1, 1e-12, "bulk rate: the compression after the top half is covered");
    CHECK(ub == 3, "bulk used %d frames (0.6, 0.8, 1.0)", ub);
    double paper = cl_rho_rate_paper(fr, n, &up);
    CHECK_NEAR(paper, cl_rho_rate_loglinear(tt, rr, 5, NULL), 1e-12,
               "paper's rate: the fit over coverages 0.2 to 1.0 only");
    CHECK(up == 5, "paper used %d frames", up);
    CHECK(paper > 0.4 && paper < 0.9, "paper's rate (%g) lies between compression and filling",
          paper);
    /* free colony: frames with >= 50 cells */
    fr[0].n = 10;
    CHECK(fabs(cl_rho_rate_bulk(fr, 5, 0.0, 1, &ub) -
               cl_rho_rate_loglinear(tt + 1, rr + 1, 4, NULL)) < 1e-12 &&
              ub == 4,
          "free colony: frames with >= 50 cells");
    /* flux: the mean of the frames' top-half budgets over the bulk frames */
    for (size_t k = 0; k < n; k++) fr[k].rho_rate_flux = 0.05 * (double)k;
    int uf;
    CHECK_NEAR(cl_rho_rate_flux(fr, 5, 0.6, &uf), 0.05 * 3, 1e-12,
               "flux rate: mean over the bulk frames");
    CHECK(uf == 3, "flux used %d frames", uf);
}

/* An even colony of packing fraction rho0 whose area grows at k_g per unit
 * area and moves as theta_dot = k_eff tan(theta/2): every cap's packing
 * fraction changes at k_g - k_eff (the compression the density-adjusted
 * theory assumes). */
static void cap_budget(void)
{
    const size_t n = 200000;
    const double R = 14.0, rho0 = 0.9, kg = 0.56, keff = 0.35, band = 2 * R / 20;
    double *z = malloc(n * sizeof *z), *a = malloc(n * sizeof *a), *gr = malloc(n * sizeof *gr),
           *down = malloc(n * sizeof *down);
    for (size_t i = 0; i < n; i++) {
        double x[3];
        fibonacci(i, n, R, x);
        double th = acos(x[2] / R);
        z[i] = x[2];
        a[i] = rho0 * 4 * M_PI * R * R / (double)n;
        gr[i] = kg * a[i];
        down[i] = R * keff * tan(0.5 * th) * sin(th); /* -dz/dt = R sin(theta) theta_dot */
    }
    for (int k = 1; k < 19; k += 3) {
        double ze = R - k * band;
        CHECK_NEAR(cl_rho_rate_cap_budget(z, a, gr, down, n, ze, band), kg - keff, 2e-3,
                   "cap budget: k_g - k_eff");
    }
    CHECK_NEAR(cl_rho_rate_cap_budget(z, a, gr, down, n, 0.0, band), kg - keff, 2e-3,
               "top half's budget: k_g - k_eff");
    /* a cap that only fills: no cell crosses its edge, so its rate is its growth */
    for (size_t i = 0; i < n; i++) down[i] = 0;
    CHECK_NEAR(cl_rho_rate_cap_budget(z, a, gr, down, n, 0.0, band), kg, 1e-12,
               "closed cap: the growth rate");
    /* inflow of area at a known rate into a cap without growth: cells in the band move up at speed
     * c */
    for (size_t i = 0; i < n; i++) {
        gr[i] = 0;
        down[i] = -2.0;
    }
    double inside = 0, in_band = 0;
    for (size_t i = 0; i < n; i++) {
        if (z[i] > 0) inside += a[i];
        if (fabs(z[i]) < 0.5 * band) in_band += a[i];
    }
    CHECK_NEAR(cl_rho_rate_cap_budget(z, a, gr, down, n, 0.0, band), 2.0 * in_band / band / inside,
               1e-12, "inflow: flux over the band / area inside");
    CHECK_NEAR(2.0 * in_band / band / inside, 2.0 * 2 * M_PI * R * rho0 / (2 * M_PI * R * R * rho0),
               2e-3, "inflow: c 2 pi R rho / (2 pi R^2 rho)");
    CHECK_NEAR(cl_rho_rate_cap_budget(z, a, gr, down, 0, 0.0, band), 0.0, 0, "empty cap: 0");
    free(z);
    free(a);
    free(gr);
    free(down);
}

static const char *sphere_scene =
    "surface: {kind: sphere, radius: 10 um}\neffects: {}\ninitial: {kind: random, count: 100, "
    "radius: 100 um, length: 1 um}\n"
    "stop: {steps: 1}\nanalysis: {coverages: [0.2], slices: 20, velocity_window: 0 h}\nseed: 3\n";

/* Property: whatever the arrangement, when every cell lies in the upper half
 * at coverage 0.2 the top half's packing fraction is 0.4. */
static void top_half_at_coverage_02(void)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, sphere_scene) != 0) {
        CHECK(0, "scene");
        return;
    }
    const double R = 10.0, target = 0.2 * 4 * M_PI * R * R;
    for (int trial = 0; trial < 20; trial++) {
        double wsum = 0, w[100];
        for (size_t i = 0; i < s.c.n; i++) {
            double x[3];
            do {
                x[0] = 2 * urand() - 1;
                x[1] = 2 * urand() - 1;
                x[2] = urand();
            } while (cl_norm(x) > 1 || cl_norm(x) < 1e-3 || x[2] <= 1e-6);
            cl_scale(R / cl_norm(x), x);
            cl_copy(x, s.c.x + 3 * i);
            w[i] = 0.1 + urand();
            wsum += w[i];
        }
        double lsum = target - (double)s.c.n * M_PI / 4;
        for (size_t i = 0; i < s.c.n; i++) s.c.l[i] = w[i] * lsum / wsum;
        cl_frame f;
        cl_frame_compute(&f, &s, 0.2, 0);
        CHECK_NEAR(f.coverage, 0.2, 1e-9, "coverage 0.2");
        CHECK_NEAR(f.rho_bulk, 0.4, 1e-9,
                   "top half's packing fraction at coverage 0.2 with every cell in it");
        cl_frame_free(&f);
    }
    cl_sim_free(&s);
}

static const char *dense_scene =
    "surface: {kind: sphere, radius: 14 um}\neffects: {}\ninitial: {kind: random, count: 100, "
    "radius: 100 um, length: 1 um}\n"
    "stop: {steps: 1}\nanalysis: {coverages: [1.0], slices: 20, velocity_window: 0 h, observables: "
    "[order, velocity, density, strain]}\nseed: 5\n";

/* (No pressure: the virial buffer is sized for the cells the scene placed.)
 * The frame's budgets and area-weighted means on an even covering that moves
 * as theta_dot = k tan(theta/2) and does not grow: every cap empties at k. */
static void frame_budgets_and_area_weights(void)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, dense_scene) != 0) {
        CHECK(0, "scene");
        return;
    }
    const double R = 14.0, k = 0.3;
    const size_t n = 6000; /* more than the random placement fits: set by hand */
    if (cl_cells_reserve(&s.c, n) != 0) {
        CHECK(0, "reserve");
        return;
    }
    s.c.n = n;
    for (size_t i = 0; i < n; i++) {
        s.c.id[i] = i;
        s.c.g[i] = 0;
        double x[3], th[3], ph[3];
        fibonacci(i, n, R, x);
        cl_copy(x, s.c.x + 3 * i);
        cl_sphere_basis(x, th, ph);
        double theta = acos(x[2] / R), speed = R * k * tan(0.5 * fmin(theta, 3.0));
        for (int d = 0; d < 3; d++) {
            s.c.v[3 * i + d] = speed * th[d];
            s.c.u[3 * i + d] = ph[d];
            s.c.w[3 * i + d] = 0;
        }
        s.c.l[i] = (i % 2) ? 1.0 : 3.0;
    }
    cl_frame f;
    cl_frame_compute(&f, &s, 1.0, 0);
    CHECK_NEAR(f.rho_rate_flux, -k, 0.02 * k, "top half empties at k");
    for (int q = 2; q < 17; q += 4)
        CHECK_NEAR(f.rho_rate_cap[q], -k, 0.04 * k, "cap above a slice's edge empties at k");
    CHECK_NEAR(f.rho_rate_cap[19], 0.0, 1e-12, "the whole sphere: nothing crosses");
    /* area weights, slice 5 by hand */
    double sa = 0, sav = 0, sv = 0, cnt = 0;
    for (size_t i = 0; i < n; i++) {
        if (f.slice[i] != 5) continue;
        double a = cl_cell_area(s.c.l[i], 1.0), v = f.q[CL_Q_VEL1][i];
        sa += a;
        sav += a * v;
        sv += v;
        cnt += 1;
    }
    CHECK(cnt > 100, "slice 5 holds %g cells", cnt);
    CHECK_NEAR(f.mean[CL_Q_VEL1][5], sv / cnt, 1e-12, "per-cell mean of theta_dot");
    CHECK_NEAR(f.mean_aw[CL_Q_VEL1][5], sav / sa, 1e-12, "area-weighted mean of theta_dot");
    CHECK_NEAR(f.mean_aw[CL_Q_S][5], -1.0, 1e-12, "area-weighted S of cells along phi-hat");
    CHECK(f.mean_aw[CL_Q_VEL2] == NULL && f.mean_aw[CL_Q_PRESSURE] == NULL,
          "only the named quantities are area-weighted");
    cl_table cells, slices;
    cl_frame_tables(&f, &cells, &slices);
    int have_aw = 0, have_cap = 0;
    for (int c = 0; c < slices.ncols; c++) {
        have_aw |= !strcmp(slices.col[c].name, "theta_dot_aw");
        have_cap |= !strcmp(slices.col[c].name, "rho_rate_cap");
    }
    CHECK(have_aw && have_cap, "the slice table names theta_dot_aw and rho_rate_cap");
    cl_frame_free(&f);
    cl_sim_free(&s);
}

int main(void)
{
    loglinear_and_frames();
    cap_budget();
    top_half_at_coverage_02();
    frame_budgets_and_area_weights();
    return T_DONE();
}
