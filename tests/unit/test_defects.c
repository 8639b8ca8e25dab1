/* Topological defects of the director field (analysis/defects.h) on
 * synthetic fields with known answers: cells on a lattice, each along the
 * field's director there. On the plane single defects of charge +-1/2 and
 * +-1, a pair merged or not, a uniform field, noise, the three kinds of +1
 * and the +1/2 comet's direction; on the sphere the longitude field's two
 * +1 and the tennis ball's four +1/2, rotated too, and the charges that go
 * wrong without the transport angle or the spherical excess; the icosphere
 * itself; and the cells' order, which changes nothing. */
#include "analysis/defects.h"
#include "helpers.h"
#include "core/surface.h"
#include "core/vec3.h"
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define D0 1.0
#define LEN 3.0 /* backbone of the synthetic cells */
static const double AREA = LEN * D0 + M_PI * D0 * D0 / 4;

typedef struct {
    size_t n, cap;
    double *x, *u, *a;
} cells;

static void push(cells *c, const double x[3], const double u[3])
{
    if (c->n == c->cap) {
        c->cap = c->cap ? 2 * c->cap : 1024;
        c->x = realloc(c->x, 3 * c->cap * sizeof *c->x);
        c->u = realloc(c->u, 3 * c->cap * sizeof *c->u);
        c->a = realloc(c->a, c->cap * sizeof *c->a);
    }
    memcpy(c->x + 3 * c->n, x, 3 * sizeof *x);
    memcpy(c->u + 3 * c->n, u, 3 * sizeof *u);
    c->a[c->n++] = AREA;
}

static void cells_free(cells *c) { free(c->x), free(c->u), free(c->a); }

static uint64_t rng_state = 1;
static double uniform(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return ((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}
static double gauss(void) { return sqrt(-2 * log(1 - uniform())) * cos(2 * M_PI * uniform()); }

/* ---- the plane ---- */

typedef double (*field2)(double x, double y, const double *par);

/* Cells on a square lattice at coverage 1 over [-L, L]^2, along theta(x, y). */
static cells plane_cells(double L, field2 f, const double *par, double sigma)
{
    cells c = {0};
    double b = sqrt(AREA);
    int m = (int)floor(L / b);
    for (int j = -m; j <= m; j++)
        for (int i = -m; i <= m; i++) {
            double x[3] = {i * b, j * b, 0}, th = f(x[0], x[1], par) + sigma * gauss();
            double u[3] = {cos(th), sin(th), 0};
            push(&c, x, u);
        }
    return c;
}

/* charge par[0] about (par[1], par[2]), plus par[3] */
static double point_defect(double x, double y, const double *par)
{
    return par[0] * atan2(y - par[2], x - par[1]) + par[3];
}
/* +1/2 at (par[0], par[1]) and -1/2 at (par[2], par[3]) */
static double pair(double x, double y, const double *par)
{
    return 0.5 * atan2(y - par[1], x - par[0]) - 0.5 * atan2(y - par[3], x - par[2]);
}

static double dist2(double x, double y, double x0, double y0) { return hypot(x - x0, y - y0); }

static void single_defects(void)
{
    cl_defect_params p = cl_defect_params_default(D0, 0);
    double charges[4] = {0.5, -0.5, 1.0, -1.0};
    for (int k = 0; k < 4; k++) {
        double par[4] = {charges[k], 1.3, -0.7, 0.4};
        cells c = plane_cells(24, point_defect, par, 0);
        cl_defects d;
        CHECK(cl_defects_find(&d, &p, c.n, c.x, c.u, c.a) == 0, "find");
        CHECK(d.ok && d.noff == 0, "q %g: checks pass (noff %zu, max_dev %g)", charges[k], d.noff,
              d.max_dev);
        CHECK(d.merged.n == 1, "q %g: one defect, not %zu", charges[k], d.merged.n);
        if (d.merged.n == 1) {
            CHECK(d.merged.q[0] == charges[k], "charge %g, not %g", d.merged.q[0], charges[k]);
            double e = dist2(d.merged.x[0], d.merged.y[0], par[1], par[2]);
            CHECK(e <= p.h, "q %g found %g um off (spacing %g)", charges[k], e, p.h);
        }
        CHECK_NEAR(d.total, charges[k], 1e-9, "the total charge");
        CHECK_NEAR(d.boundary, charges[k], 1e-9, "the winding around the defined region");
        CHECK(!d.complete, "the square's corners are undefined");
        cl_defects_free(&d);
        cells_free(&c);
    }
}

static void pair_and_uniform(void)
{
    cl_defect_params p = cl_defect_params_default(D0, 0);
    double par[4] = {-4.1, 0.3, 3.9, 0.2};
    cells c = plane_cells(24, pair, par, 0);
    cl_defects d;
    CHECK(cl_defects_find(&d, &p, c.n, c.x, c.u, c.a) == 0, "find");
    CHECK(d.ok, "pair: checks pass");
    CHECK(d.merged.n == 2 && d.nannihilated == 0, "pair 8 um apart: two defects (%zu)", d.merged.n);
    for (size_t i = 0; i < d.merged.n; i++) {
        int plus = d.merged.q[i] > 0;
        double e = dist2(d.merged.x[i], d.merged.y[i], par[plus ? 0 : 2], par[plus ? 1 : 3]);
        CHECK(fabs(d.merged.q[i]) == 0.5 && e <= p.h, "pair: q %g at %g um", d.merged.q[i], e);
    }
    CHECK_NEAR(d.total, 0, 1e-9, "pair: no net charge");
    cl_defects_free(&d);
    p.d_merge = 10;
    CHECK(cl_defects_find(&d, &p, c.n, c.x, c.u, c.a) == 0, "find");
    CHECK(d.local.n >= 2, "merged within 10 um: the local defects are still there");
    CHECK(d.merged.n == 0 && d.nannihilated == 1, "merged within 10 um: annihilated (%zu left)",
          d.merged.n);
    cl_defects_free(&d);
    cells_free(&c);

    double upar[4] = {0, 0, 0, 0.4};
    c = plane_cells(24, point_defect, upar, 0);
    p = cl_defect_params_default(D0, 0);
    CHECK(cl_defects_find(&d, &p, c.n, c.x, c.u, c.a) == 0, "find");
    CHECK(d.ok && d.local.n == 0 && d.merged.n == 0, "uniform: no defects (%zu)", d.local.n);
    CHECK(d.ncharged > 500, "uniform: most faces charged (%zu)", d.ncharged);
    cl_defects_free(&d);
    cells_free(&c);
}

/* Noise of order S about a uniform field: wrapped Gaussian angles,
 * <cos 2 delta> = exp(-2 sigma^2). Spurious defects per 10^4 um^2 against S
 * (printed); none at and above S_NOISE, the threshold docs/model.md states. */
#define S_NOISE 0.85
static void noise(void)
{
    cl_defect_params p = cl_defect_params_default(D0, 0);
    double upar[4] = {0, 0, 0, 0.4}, Ss[] = {0.1, 0.3, 0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9};
    printf("noise: S, local defects per 1e4 um^2, merged (24 fields of 80x80 um)\n");
    for (size_t k = 0; k < sizeof Ss / sizeof *Ss; k++) {
        double sigma = sqrt(-log(Ss[k]) / 2), nl = 0, nm = 0, area = 0;
        for (int seed = 0; seed < 24; seed++) {
            rng_state = 1000 + (uint64_t)seed;
            cells c = plane_cells(40, point_defect, upar, sigma);
            cl_defects d;
            CHECK(cl_defects_find(&d, &p, c.n, c.x, c.u, c.a) == 0, "find");
            CHECK(d.noff == 0, "noise: every charge a multiple of 1/2");
            nl += (double)d.local.n;
            nm += (double)d.merged.n;
            area += 80.0 * 80.0;
            if (Ss[k] >= S_NOISE)
                CHECK(d.local.n == 0, "S = %g: %zu spurious defects", Ss[k], d.local.n);
            cl_defects_free(&d);
            cells_free(&c);
        }
        printf("  %.2f %8.1f %8.1f\n", Ss[k], 1e4 * nl / area, 1e4 * nm / area);
    }
}

/* +1 of each kind; the +1/2 comet's direction. */
static void shapes(void)
{
    cl_defect_params p = cl_defect_params_default(D0, 0);
    struct {
        double c;
        int kind;
    } k1[] = {{0, CL_DEFECT_ASTER},
              {M_PI / 2, CL_DEFECT_VORTEX},
              {M_PI / 4, CL_DEFECT_SPIRAL},
              {-M_PI / 4, CL_DEFECT_SPIRAL}};
    for (int k = 0; k < 4; k++) {
        double par[4] = {1.0, -0.6, 0.9, k1[k].c};
        cells c = plane_cells(24, point_defect, par, 0);
        cl_defects d;
        CHECK(cl_defects_find(&d, &p, c.n, c.x, c.u, c.a) == 0, "find");
        CHECK(d.merged.n == 1 && d.merged.q[0] == 1.0, "+1 with c = %g: one +1", k1[k].c);
        if (d.merged.n == 1) {
            CHECK(d.merged.kind[0] == k1[k].kind, "c = %g: kind %d, not %d", k1[k].c,
                  (int)d.merged.kind[0], k1[k].kind);
            double e = cl_nematic_wrap(d.merged.spiral[0] - k1[k].c);
            CHECK(fabs(e) < 5 * M_PI / 180, "c = %g: spiral angle %g", k1[k].c, d.merged.spiral[0]);
        }
        cl_defects_free(&d);
        cells_free(&c);
    }
    /* theta = phi/2 + theta0: Q's divergence, and the comet's tail, at azimuth 2 theta0 */
    double th0[] = {0.0, 0.3, 1.0, 2.0, -1.2};
    for (int k = 0; k < 5; k++) {
        double par[4] = {0.5, 0.7, -1.1, th0[k]};
        cells c = plane_cells(24, point_defect, par, 0);
        cl_defects d;
        CHECK(cl_defects_find(&d, &p, c.n, c.x, c.u, c.a) == 0, "find");
        CHECK(d.merged.n == 1 && d.merged.q[0] == 0.5, "comet %g: one +1/2", th0[k]);
        if (d.merged.n == 1) {
            double e = remainder(d.merged.psi[0] - 2 * th0[k], 2 * M_PI);
            CHECK(fabs(e) < 4 * M_PI / 180, "comet theta0 %g: psi %g, not %g (%.1f deg off)",
                  th0[k], d.merged.psi[0], 2 * th0[k], e * 180 / M_PI);
            CHECK_NEAR(d.merged.px[0], cos(d.merged.psi[0]), 1e-12, "p along psi");
        }
        cl_defects_free(&d);
        cells_free(&c);
    }
}

/* ---- the sphere ---- */

#define RS 14.0

static void rotate(const double M[9], const double a[3], double b[3])
{
    for (int i = 0; i < 3; i++) b[i] = M[3 * i] * a[0] + M[3 * i + 1] * a[1] + M[3 * i + 2] * a[2];
}

typedef void (*field3)(const double x[3], double u[3]);

static void longitude(const double x[3], double u[3])
{
    double ph[3];
    cl_sphere_basis(x, u, ph);
}

/* The major eigenvector of diag(1, 0, -1) projected onto the tangent plane:
 * +1/2 at (+-1, 0, +-1)/sqrt 2. */
static void tennis(const double x[3], double u[3])
{
    double e1[3], e2[3];
    cl_sphere_basis(x, e1, e2);
    double m11 = e1[0] * e1[0] - e1[2] * e1[2], m22 = e2[0] * e2[0] - e2[2] * e2[2],
           m12 = e1[0] * e2[0] - e1[2] * e2[2], a = 0.5 * atan2(2 * m12, m11 - m22);
    for (int c = 0; c < 3; c++) u[c] = cos(a) * e1[c] + sin(a) * e2[c];
}

/* Cells at coverage 1 on a Fibonacci lattice along the field, the whole
 * configuration turned by M (NULL: not turned). */
static cells sphere_cells(field3 f, const double *M, double sigma)
{
    cells c = {0};
    size_t n = (size_t)ceil(4 * M_PI * RS * RS / AREA);
    for (size_t i = 0; i < n; i++) {
        double z = 1 - (2.0 * i + 1) / n, r = sqrt(1 - z * z), phi = i * M_PI * (3 - sqrt(5.0));
        double x[3] = {RS * r * cos(phi), RS * r * sin(phi), RS * z}, u[3], e1[3], e2[3];
        f(x, u);
        if (sigma > 0) {
            cl_sphere_basis(x, e1, e2);
            double a = atan2(cl_dot(u, e2), cl_dot(u, e1)) + sigma * gauss();
            for (int k = 0; k < 3; k++) u[k] = cos(a) * e1[k] + sin(a) * e2[k];
        }
        if (M) {
            double xr[3], ur[3];
            rotate(M, x, xr);
            rotate(M, u, ur);
            push(&c, xr, ur);
        } else {
            push(&c, x, u);
        }
    }
    return c;
}

/* Each expected point (turned by M) matched by one defect of charge q within tol. */
static void expect_points(const cl_defects *d, const double (*pts)[3], int np, double q,
                          const double *M, double tol, const char *what)
{
    CHECK(d->merged.n == (size_t)np, "%s: %d defects, not %zu", what, np, d->merged.n);
    double sum = 0;
    for (size_t i = 0; i < d->merged.n; i++) sum += d->merged.q[i];
    CHECK_NEAR(sum, 2.0, 0, "the defects' charges sum to 2");
    for (int k = 0; k < np; k++) {
        double e[3] = {pts[k][0], pts[k][1], pts[k][2]}, best = INFINITY;
        if (M) rotate(M, pts[k], e);
        size_t bi = 0;
        for (size_t i = 0; i < d->merged.n; i++) {
            double dx =
                hypot(hypot(d->merged.x[i] - e[0], d->merged.y[i] - e[1]), d->merged.z[i] - e[2]);
            if (dx < best) best = dx, bi = i;
        }
        CHECK(best <= tol && d->merged.q[bi] == q, "%s: point %d found %g um off, charge %g", what,
              k, best, d->merged.n ? d->merged.q[bi] : NAN);
    }
}

static void sphere_fields(void)
{
    cl_defect_params p = cl_defect_params_default(D0, RS);
    double c = 1 / sqrt(2.0);
    const double poles[2][3] = {{0, 0, RS}, {0, 0, -RS}}, balls[4][3] = {{RS * c, 0, RS * c},
                                                                         {-RS * c, 0, RS * c},
                                                                         {RS * c, 0, -RS * c},
                                                                         {-RS * c, 0, -RS * c}};
    /* a turn by 1.1 rad about (1, 2, 3)/sqrt 14 */
    double ax[3] = {1 / sqrt(14.0), 2 / sqrt(14.0), 3 / sqrt(14.0)}, t = 1.1, M[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double cross = 0;
            if (i != j) {
                int k = 3 - i - j, sgn = ((j - i + 3) % 3 == 1) ? -1 : 1;
                cross = sgn * ax[k] * sin(t);
            }
            M[3 * i + j] = (i == j ? cos(t) : 0) + (1 - cos(t)) * ax[i] * ax[j] + cross;
        }
    for (int turned = 0; turned < 2; turned++) {
        const double *Mt = turned ? M : NULL;
        cells lc = sphere_cells(longitude, Mt, 0), tc = sphere_cells(tennis, Mt, 0);
        cl_defects d;
        CHECK(cl_defects_find(&d, &p, lc.n, lc.x, lc.u, lc.a) == 0, "find");
        CHECK(d.complete && d.ok, "longitude: all defined, checks pass");
        CHECK_NEAR(d.total, 2.0, 1e-9, "longitude: charges sum to 2");
        CHECK(d.max_dev < 1e-9, "longitude: charges multiples of 1/2 (%g)", d.max_dev);
        expect_points(&d, poles, 2, 1.0, Mt, p.h, turned ? "longitude, turned" : "longitude");
        for (size_t i = 0; i < d.merged.n; i++)
            CHECK(d.merged.kind[i] == CL_DEFECT_ASTER, "longitude: asters (%d, spiral %g)",
                  (int)d.merged.kind[i], d.merged.spiral[i]);
        cl_defects_free(&d);
        CHECK(cl_defects_find(&d, &p, tc.n, tc.x, tc.u, tc.a) == 0, "find");
        CHECK(d.complete && d.ok, "tennis ball: all defined, checks pass");
        CHECK_NEAR(d.total, 2.0, 1e-9, "tennis ball: charges sum to 2");
        expect_points(&d, balls, 4, 0.5, Mt, p.h, turned ? "tennis ball, turned" : "tennis ball");
        cl_defects_free(&d);
        cells_free(&lc);
        cells_free(&tc);
    }
}

/* Cells on the northern cap only: the pole's +1 inside, the rest
 * undefined; the total and the winding around the defined region agree. */
static void sphere_cap(void)
{
    cl_defect_params p = cl_defect_params_default(D0, RS);
    cells all = sphere_cells(longitude, NULL, 0), cap = {0};
    for (size_t i = 0; i < all.n; i++)
        if (all.x[3 * i + 2] > 0.3 * RS) push(&cap, all.x + 3 * i, all.u + 3 * i);
    cl_defects d;
    CHECK(cl_defects_find(&d, &p, cap.n, cap.x, cap.u, cap.a) == 0, "find");
    CHECK(!d.complete && d.ok && d.ndefined < d.mesh.nnodes / 2,
          "cap: partly defined, checks pass");
    CHECK_NEAR(d.total, 1.0, 1e-9, "cap: the pole's +1");
    CHECK_NEAR(d.boundary, 1.0, 1e-9, "cap: winding around its edge");
    CHECK(d.merged.n == 1 && d.merged.q[0] == 1.0 && d.merged.z[0] > RS - p.h,
          "cap: +1 at the pole");
    cl_defects_free(&d);
    cells_free(&all);
    cells_free(&cap);
}

/* A simulation's cells, through cl_defects_of_sim. */
static void from_sim(void)
{
    cl_sim s;
    cl_scene sc;
    if (make_sim(&s, &sc,
                 "surface: {kind: sphere, radius: 10 um}\neffects: {}\ninitial: {kind: random, "
                 "count: 300, radius: 100 um, length: 1 um}\nstop: {steps: 1}\nseed: 4\n") != 0) {
        CHECK(0, "sphere scene");
        return;
    }
    cl_defect_params p = cl_defect_params_of_sim(&s);
    CHECK(p.R == 10.0 && p.r_c == 3.0 * s.d0, "parameters of the scene: R %g, r_c %g", p.R, p.r_c);
    cl_defects d;
    CHECK(cl_defects_of_sim(&d, &p, &s) == 0, "defects of a simulation");
    CHECK(d.noff == 0 && fabs(d.total - d.boundary) < 1e-6, "simulation: checks pass");
    printf("random sphere colony: %zu cells, %zu of %zu nodes defined, %zu local, %zu merged, "
           "total %g\n",
           s.c.n, d.ndefined, d.mesh.nnodes, d.local.n, d.merged.n, d.total);
    cl_defects_free(&d);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

static double local_sum(const cl_defects *d)
{
    double s = 0;
    for (size_t i = 0; i < d->local.n; i++) s += d->local.q[i];
    return s;
}

/* Without rho_ij the frame's own winding (+1 at each of its poles) is
 * subtracted: the defects' charges sum to 0. Without Omega the raw charges
 * sum to 0 and, on a coarse mesh, are no longer multiples of 1/2. */
static void sphere_terms_matter(void)
{
    cl_defect_params p = cl_defect_params_default(D0, RS);
    cells tc = sphere_cells(tennis, NULL, 0), lc = sphere_cells(longitude, NULL, 0);
    cl_defects d;
    CHECK(cl_defects_find(&d, &p, tc.n, tc.x, tc.u, tc.a) == 0, "find");
    CHECK_NEAR(local_sum(&d), 2.0, 0, "with both terms the defects sum to 2");
    cl_defects_free(&d);
    p.drop = CL_DEFECT_DROP_TRANSPORT;
    const cells *both[2] = {&tc, &lc};
    for (int k = 0; k < 2; k++) {
        CHECK(cl_defects_find(&d, &p, both[k]->n, both[k]->x, both[k]->u, both[k]->a) == 0, "find");
        CHECK(fabs(local_sum(&d) - 2.0) >= 1.0, "no transport: defects sum to %g", local_sum(&d));
        cl_defects_free(&d);
    }
    p.drop = CL_DEFECT_DROP_EXCESS;
    CHECK(cl_defects_find(&d, &p, tc.n, tc.x, tc.u, tc.a) == 0, "find");
    CHECK(fabs(d.total - 2.0) > 1.0 && !d.ok, "no excess: total %g, flagged", d.total);
    cl_defects_free(&d);
    p.h = 8.0; /* f = 2: a triangle's excess is pi/20, its charge 0.025 off */
    p.r_c = 8.0;
    CHECK(cl_defects_find(&d, &p, tc.n, tc.x, tc.u, tc.a) == 0, "find");
    CHECK(d.noff > 0 && d.max_dev > 0.02, "no excess, coarse mesh: %zu off by up to %g", d.noff,
          d.max_dev);
    cl_defects_free(&d);
    p.drop = 0;
    CHECK(cl_defects_find(&d, &p, tc.n, tc.x, tc.u, tc.a) == 0, "find");
    CHECK(d.ok && d.noff == 0 && d.max_dev < 1e-9, "coarse mesh with both terms: all pass (%g)",
          d.max_dev);
    cl_defects_free(&d);
    cells_free(&tc);
    cells_free(&lc);
}

static void icosphere(void)
{
    for (int f = 1; f <= 6; f++) {
        cl_defect_mesh m;
        CHECK(cl_defect_mesh_icosphere(&m, 2.0, f) == 0, "icosphere %d", f);
        CHECK(m.nnodes == 10 * (size_t)f * f + 2 && m.nfaces == 20 * (size_t)f * f, "f %d: counts",
              f);
        double om = 0;
        int ccw = 1;
        for (size_t k = 0; k < m.nfaces; k++) {
            double a[3], b[3], c[3];
            for (int j = 0; j < 3; j++) {
                a[j] = m.x[3 * m.face[3 * k] + j] / 2;
                b[j] = m.x[3 * m.face[3 * k + 1] + j] / 2;
                c[j] = m.x[3 * m.face[3 * k + 2] + j] / 2;
            }
            double e = cl_spherical_excess(a, b, c);
            ccw &= e > 0;
            om += e;
        }
        CHECK(ccw, "f %d: every face counterclockwise", f);
        CHECK_NEAR(om, 4 * M_PI, 1e-9, "the faces' excess covers the sphere");
        cl_defect_mesh_free(&m);
    }
    CHECK(cl_icosphere_frequency(14, 1.5) == 10, "R 14, h 1.5: f %d",
          cl_icosphere_frequency(14, 1.5));
    CHECK_NEAR(cl_nematic_wrap(M_PI / 2), M_PI / 2, 1e-15, "wrap keeps pi/2");
    CHECK_NEAR(cl_nematic_wrap(-M_PI / 2), M_PI / 2, 1e-15, "wrap sends -pi/2 to pi/2");
    CHECK_NEAR(cl_nematic_wrap(3.0), 3.0 - M_PI, 1e-15, "wrap");
}

static int same_list(const cl_defect_list *a, const cl_defect_list *b)
{
    if (a->n != b->n) return 0;
    size_t s = a->n * sizeof(double);
    return !memcmp(a->x, b->x, s) && !memcmp(a->y, b->y, s) && !memcmp(a->z, b->z, s) &&
           !memcmp(a->q, b->q, s) && !memcmp(a->S, b->S, s) && !memcmp(a->psi, b->psi, s) &&
           !memcmp(a->spiral, b->spiral, s) && !memcmp(a->kind, b->kind, a->n * sizeof(int64_t)) &&
           !memcmp(a->members, b->members, a->n * sizeof(int64_t));
}

/* A shuffled copy gives the same bits. */
static void permutation(void)
{
    for (int sphere = 0; sphere < 2; sphere++) {
        rng_state = 77;
        double par[4] = {0.5, 1.3, -0.7, 0.4};
        cells c =
            sphere ? sphere_cells(tennis, NULL, 0.4) : plane_cells(24, point_defect, par, 0.4);
        cells s = {0};
        size_t *perm = malloc(c.n * sizeof *perm);
        for (size_t i = 0; i < c.n; i++) perm[i] = i;
        for (size_t i = c.n - 1; i > 0; i--) {
            size_t j = (size_t)(uniform() * (double)(i + 1)), t = perm[i];
            perm[i] = perm[j];
            perm[j] = t;
        }
        for (size_t i = 0; i < c.n; i++) push(&s, c.x + 3 * perm[i], c.u + 3 * perm[i]);
        cl_defect_params p = cl_defect_params_default(D0, sphere ? RS : 0);
        cl_defects a, b;
        CHECK(cl_defects_find(&a, &p, c.n, c.x, c.u, c.a) == 0, "find");
        CHECK(cl_defects_find(&b, &p, s.n, s.x, s.u, s.a) == 0, "find");
        size_t nn = a.mesh.nnodes * sizeof(double), nf = a.mesh.nfaces * sizeof(double);
        CHECK(a.mesh.nnodes == b.mesh.nnodes && !memcmp(a.theta, b.theta, nn) &&
                  !memcmp(a.S, b.S, nn) && !memcmp(a.q, b.q, nf),
              "%s: the same field and charges bit for bit", sphere ? "sphere" : "plane");
        CHECK(same_list(&a.local, &b.local) && same_list(&a.merged, &b.merged),
              "%s: the same defects bit for bit (%zu local)", sphere ? "sphere" : "plane",
              a.local.n);
        cl_table lt, mt;
        cl_defects_tables(&a, &p, &lt, &mt);
        CHECK(lt.nrows == a.local.n && mt.nrows == a.merged.n && mt.ncols == 12,
              "tables: rows and columns");
        cl_defects_free(&a);
        cl_defects_free(&b);
        free(perm);
        cells_free(&c);
        cells_free(&s);
    }
}

int main(void)
{
    icosphere();
    single_defects();
    pair_and_uniform();
    shapes();
    noise();
    sphere_fields();
    sphere_terms_matter();
    sphere_cap();
    from_sim();
    permutation();
    return T_DONE();
}
