/* The lane kernels against the scalar path, bit for bit: the contact
 * forces (cells read as records, closest points and forces CL_LANES pairs
 * at a time) against cl_hertz_pair pair by pair, summed in the same fixed
 * point, on random packings with degenerate pairs among them (parallel,
 * crossing, end to end, identical, touching at zero overlap, one cell
 * touching several), on the plane, in the periodic channel and on the
 * sphere, on one thread and two; the sphere's projections and the Euler
 * move against their one-cell forms, tails and degenerate cells included;
 * the lanes' 3-vector loads and stores. */
#include "core/cells.h"
#include "core/hertz.h"
#include "core/integrator.h"
#include "core/lanes.h"
#include "core/neighbour.h"
#include "core/sim.h"
#include "core/surface.h"
#include "core/threads.h"
#include "effects/effects.h"
#include "helpers.h"
#include <math.h>
#include <stdint.h>
#include <string.h>

#define FX 268435456.0 /* effects/contact.c's 2^28 */

static int64_t fx(double v) { return (int64_t)llrint(v * FX); }

/* Each pair (lower id first, the image of j nearest i) with cl_hertz_pair,
 * summed per cell in fixed point as the contact kernel sums. */
static void reference_forces(const cl_sim *s, double period, int sphere, double *F, double *T)
{
    const cl_cells *c = &s->c;
    const double z[3] = {0, 0, 1};
    int64_t *af = calloc(3 * c->n, sizeof *af), *at = calloc(3 * c->n, sizeof *at);
    for (size_t a = 0; a < c->n; a++)
        for (size_t b = a + 1; b < c->n; b++) {
            size_t i = c->id[a] < c->id[b] ? a : b, j = i == a ? b : a;
            double r[3], xj[3];
            cl_sub(c->x + 3 * i, c->x + 3 * j, r);
            if (period > 0) r[1] = cl_min_image(r[1], period);
            cl_sub(c->x + 3 * i, r, xj);
            cl_contact ct;
            if (!cl_hertz_pair(c->x + 3 * i, c->u + 3 * i, c->l[i], xj, c->u + 3 * j, c->l[j],
                               s->d0, s->scene->contact.stiffness, sphere ? NULL : z, &ct))
                continue;
            double ri[3], rj[3], ti[3], tj[3];
            cl_sub(ct.c, c->x + 3 * i, ri);
            cl_sub(ct.c, xj, rj);
            cl_cross(ri, ct.f, ti);
            cl_cross(rj, ct.f, tj);
            for (int d = 0; d < 3; d++) {
                af[3 * i + d] += fx(ct.f[d]);
                af[3 * j + d] -= fx(ct.f[d]);
                at[3 * i + d] += fx(ti[d]);
                at[3 * j + d] -= fx(tj[d]);
            }
        }
    for (size_t k = 0; k < 3 * c->n; k++) {
        F[k] = (double)af[k] / FX;
        T[k] = (double)at[k] / FX;
    }
    free(af);
    free(at);
}

/* The kernel's forces equal the reference's bit for bit (on the plane the
 * kernel sums only the force's x, y and the torque's z). */
static void compare(cl_sim *s, double period, int sphere, const char *what)
{
    size_t n = s->c.n;
    double *F = malloc(3 * n * sizeof *F), *T = malloc(3 * n * sizeof *T);
    reference_forces(s, period, sphere, F, T);
    for (int threads = 1; threads <= 2; threads++) {
        cl_threads_use(threads);
        cl_threads_min_cells = threads > 1 ? 1 : CL_THREADS_MIN_CELLS;
        run_force_stage(s);
        size_t differ = 0, touching = 0;
        for (size_t k = 0; k < 3 * n; k++) {
            int d = (int)(k % 3);
            double f = sphere || d < 2 ? F[k] : 0.0, t = sphere || d == 2 ? T[k] : 0.0;
            differ +=
                memcmp(&f, &s->c.f[k], sizeof f) != 0 || memcmp(&t, &s->c.t[k], sizeof t) != 0;
            touching += F[k] != 0.0;
        }
        CHECK(touching > n, "%s: dense enough (%zu nonzero components, %zu cells)", what, touching,
              n);
        CHECK(differ == 0, "%s, %d thread(s): %zu components differ from the scalar path", what,
              threads, differ);
    }
    cl_threads_use(1);
    cl_threads_min_cells = CL_THREADS_MIN_CELLS;
    free(F);
    free(T);
}

static void set_cell(cl_cells *c, size_t i, double x0, double x1, double a, double l)
{
    c->x[3 * i] = x0;
    c->x[3 * i + 1] = x1;
    c->x[3 * i + 2] = 0.0;
    c->u[3 * i] = cos(a);
    c->u[3 * i + 1] = sin(a);
    c->u[3 * i + 2] = 0.0;
    c->l[i] = l;
}

/* A random packing on the plane (or the sphere of radius R), then, far from
 * it, degenerate groups written over its first cells. */
static void pack(cl_sim *s, int sphere, double R, double period, double half_x)
{
    cl_cells *c = &s->c;
    for (size_t i = 0; i < c->n; i++) {
        double *x = c->x + 3 * i, *u = c->u + 3 * i, a = 2 * M_PI * urand();
        if (sphere) {
            double ct = 2 * urand() - 1, st = sqrt(1 - ct * ct), ph = 2 * M_PI * urand();
            x[0] = R * st * cos(ph);
            x[1] = R * st * sin(ph);
            x[2] = R * ct;
            double th[3], phv[3];
            cl_sphere_basis(x, th, phv);
            for (int d = 0; d < 3; d++) u[d] = cos(a) * th[d] + sin(a) * phv[d];
            c->l[i] = 0.5 + 4 * urand();
            continue;
        }
        set_cell(c, i, (2 * urand() - 1) * half_x,
                 period > 0 ? (urand() - 0.5) * period : (2 * urand() - 1) * half_x, a,
                 0.5 + 4 * urand());
    }
    if (!sphere) {
        const double X = 3 * half_x, d0 = s->d0;
        size_t k = 0;
        set_cell(c, k++, X, 0.0, 0.0, 3.0); /* parallel, side by side */
        set_cell(c, k++, X + 1.0, 0.7, 0.0, 3.0);
        set_cell(c, k++, X + 10, 0.0, 0.0, 3.0); /* crossing at the centres */
        set_cell(c, k++, X + 10, 0.0, M_PI / 2, 3.0);
        set_cell(c, k++, X + 20, 0.0, 0.0, 3.0); /* end to end, overlapping */
        set_cell(c, k++, X + 20 + 3.0 + 0.8 * d0, 0.0, 0.0, 3.0);
        set_cell(c, k++, X + 30, 0.0, 0.3, 2.0); /* identical */
        set_cell(c, k++, X + 30, 0.0, 0.3, 2.0);
        set_cell(c, k++, X + 40, 0.0, 0.0, 2.0); /* exactly d0 apart: zero overlap */
        set_cell(c, k++, X + 40, d0, 0.0, 2.0);
        set_cell(c, k++, X + 50, 0.0, 0.0, 5.0); /* one cell touching five */
        for (int m = 0; m < 5; m++) set_cell(c, k++, X + 48 + m, 0.4 * (m % 2 ? 1 : -1), 1.2, 2.0);
    }
    cl_nlist_build(&s->nl, &s->c);
}

static void check_contacts_at(const char *width)
{
    const char *flat = "surface: {kind: plane}\neffects: {contact: {}}\n"
                       "initial: {kind: random, count: 401, radius: 200 um, length: 1 um}\nstop: "
                       "{steps: 1}\nseed: 5\n";
    const char *channel =
        "surface: {kind: plane}\neffects: {contact: {}, channel: {width: 24 um, outlet: 100 um}}\n"
        "initial: {kind: random, count: 303, radius: 60 um, length: 1 um}\nstop: {steps: 1}\n";
    const char *sphere =
        "surface: {kind: sphere, radius: 12 um}\neffects: {contact: {}}\n"
        "initial: {kind: random, count: 302, radius: 40 um, length: 1 um}\nstop: {steps: 1}\n";
    /* each scene, packed (pack's arguments) and compared against the scalar path */
    const struct {
        const char *name, *yaml;
        int sphere;
        double R, period, half_x;
    } scenes[] = {{"flat", flat, 0, 0, 0, 14},
                  {"channel", channel, 0, 0, 24, 8},
                  {"sphere", sphere, 1, 12, 0, 0}};
    for (size_t k = 0; k < sizeof scenes / sizeof *scenes; k++) {
        cl_scene sc;
        cl_sim s;
        if (make_sim(&s, &sc, scenes[k].yaml) != 0) {
            CHECK(0, "%s scene", scenes[k].name);
            continue;
        }
        pack(&s, scenes[k].sphere, scenes[k].R, scenes[k].period, scenes[k].half_x);
        char what[64];
        snprintf(what, sizeof what, "%s (%s)", scenes[k].name, width);
        compare(&s, scenes[k].period, scenes[k].sphere, what);
        cl_sim_free(&s);
        cl_scene_free(&sc);
    }
}

/* The contact kernel in four lanes, then in eight where the processor has
 * AVX-512 (cl_contact_lanes). */
static void check_contacts(void)
{
    cl_contact_lanes = 4;
    check_contacts_at("four lanes");
#ifdef CL_LANES8
    if (cl_lanes8_usable()) {
        cl_contact_lanes = 8;
        check_contacts_at("eight lanes");
    } else {
        printf("test_lanes: eight-lane contact kernel skipped (no AVX-512 here)\n");
    }
#else
    printf("test_lanes: eight-lane contact kernel skipped (not built)\n");
#endif
    cl_contact_lanes = 0;
}

/* Random centres and axes for n cells, with degenerate ones: the centre at
 * the origin, the axis along the normal, a zero axis. */
static void random_cells(size_t n, double *x, double *u)
{
    for (size_t i = 0; i < 3 * n; i++) {
        x[i] = 30 * (urand() - 0.5);
        u[i] = urand() - 0.5;
    }
    for (int d = 0; d < 3; d++) {
        x[d] = 0.0; /* cell 0 at the origin */
        u[3 + d] = 2.5 * x[3 + d]; /* cell 1's axis along its normal */
        u[6 + d] = 0.0; /* cell 2 without an axis */
    }
}

/* a and b hold the same doubles, any NaN matching any NaN (the tangent
 * projection of a centre at the origin) */
static int same(const double *a, const double *b, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (memcmp(a + k, b + k, sizeof *a) != 0 && !(isnan(a[k]) && isnan(b[k]))) return 0;
    return 1;
}

static void check_cells(void)
{
    for (size_t n = 1; n <= 3 * CL_LANES + 3; n += 1) {
        double x[3 * 16], u[3 * 16], x1[3 * 16], u1[3 * 16], f[3 * 16], t[3 * 16], f1[3 * 16],
            t1[3 * 16];
        random_cells(n, x, u);
        memcpy(x1, x, sizeof x);
        memcpy(u1, u, sizeof u);
        cl_sphere_project_cells(x, u, n, 14.0);
        for (size_t i = 0; i < n; i++) cl_sphere_project(x1 + 3 * i, u1 + 3 * i, 14.0);
        CHECK(memcmp(x, x1, 3 * n * sizeof *x) == 0 && memcmp(u, u1, 3 * n * sizeof *u) == 0,
              "sphere projection of %zu cells in lanes as one by one", n);
        for (size_t i = 0; i < 3 * n; i++) {
            f1[i] = f[i] = 100 * (urand() - 0.5);
            t1[i] = t[i] = 100 * (urand() - 0.5);
        }
        cl_sphere_tangent_cells(x, f, t, n);
        for (size_t i = 0; i < n; i++) {
            double nv[3] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]}, *fi = f1 + 3 * i,
                   *ti = t1 + 3 * i;
            cl_scale(1.0 / cl_norm(nv), nv);
            cl_axpy(fi, -cl_dot(fi, nv), nv, fi);
            double tn = cl_dot(ti, nv);
            for (int d = 0; d < 3; d++) ti[d] = tn * nv[d];
        }
        CHECK(same(f, f1, 3 * n) && same(t, t1, 3 * n),
              "tangent projection of %zu cells in lanes as one by one", n);
    }
    /* the lanes' 3-vector loads and stores */
    double a[3 * CL_LANES], b[3 * CL_LANES];
    for (int k = 0; k < 3 * CL_LANES; k++) a[k] = k + 0.5;
    cl_lane v[3];
    cl_lane_load3(a, v);
    double lane[CL_LANES];
    cl_lane_store(lane, v[1]);
    CHECK(lane[CL_LANES - 1] == a[3 * (CL_LANES - 1) + 1], "load3: component 1 of the last vector");
    cl_lane_store3(b, v);
    CHECK(memcmp(a, b, sizeof a) == 0, "store3 undoes load3");
}

/* The Euler move of a colony (lanes and a tail) against its one-cell form. */
static void check_move(void)
{
    const char *flat = "surface: {kind: plane}\neffects: {contact: {}}\n"
                       "initial: {kind: random, count: 23, radius: 20 um, length: 2 um}\nstop: "
                       "{steps: 1}\n";
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, flat) != 0) {
        CHECK(0, "move scene");
        return;
    }
    cl_cells *c = &s.c;
    const size_t n = c->n;
    double *x = malloc(3 * n * sizeof *x), *u = malloc(3 * n * sizeof *u);
    for (size_t i = 0; i < 3 * n; i++) {
        c->f[i] = 1000 * (urand() - 0.5);
        c->t[i] = 1000 * (urand() - 0.5);
    }
    memcpy(x, c->x, 3 * n * sizeof *x);
    memcpy(u, c->u, 3 * n * sizeof *u);
    const double dt = 0.072 / 3600, inv_drag = 1.0 / s.drag;
    cl_integrator_euler_move(&s, dt);
    size_t differ = 0;
    for (size_t i = 0; i < n; i++) {
        double l = c->l[i], mob = inv_drag / l, rmob = 12.0 * inv_drag / (l * l * l);
        double v[3], w[3], du[3], *xi = x + 3 * i, *ui = u + 3 * i;
        for (int d = 0; d < 3; d++) {
            v[d] = mob * c->f[3 * i + d];
            w[d] = rmob * c->t[3 * i + d];
            xi[d] += dt * v[d];
        }
        cl_cross(w, ui, du);
        cl_axpy(ui, dt, du, ui);
        cl_scale(1.0 / cl_norm(ui), ui);
        differ += memcmp(v, c->v + 3 * i, sizeof v) != 0 || memcmp(w, c->w + 3 * i, sizeof w) != 0;
    }
    differ += memcmp(x, c->x, 3 * n * sizeof *x) != 0 || memcmp(u, c->u, 3 * n * sizeof *u) != 0;
    CHECK(differ == 0, "Euler move in lanes as one cell at a time (%zu differ)", differ);
    free(x);
    free(u);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

/* The exact length sum behind coverage (cl_sim_total_area), vectorised, is
 * llrint's to the bit: lengths on the 2^-32 um grid's half points (ties,
 * both parities), random ones, zero, and, in a second colony, one length
 * past 2^19 um, where the vectorised form gives way to llrint itself; on
 * one thread and on two. */
static void check_length_sum(void)
{
    const char *yaml = "seed: 3\nsurface: {kind: plane}\neffects: {contact: {}}\n"
                       "initial: {kind: random, count: 203, radius: 40 um, length: 2.5 um}\n"
                       "stop: {steps: 1}\n";
    for (int big = 0; big <= 1; big++) {
        cl_scene sc;
        cl_sim s;
        if (make_sim(&s, &sc, yaml) != 0) {
            CHECK(0, "length sum: scene");
            return;
        }
        uint64_t r = 12345;
        for (size_t i = 0; i < s.c.n; i++) {
            r = r * 6364136223846793005ULL + 1442695040888963407ULL;
            double frac = (double)(r >> 40) / 16777216.0;
            if (i % 3 == 0) s.c.l[i] = ((double)(r >> 44) + 0.5) / 4294967296.0 + 2.0; /* a tie */
            else if (i % 3 == 1) s.c.l[i] = 1.0 + 3.0 * frac;
            else s.c.l[i] = i % 2 ? 0.0 : frac * 1e-9;
        }
        if (big) s.c.l[100] = 600000.0; /* 0.6 m: l * 2^32 past 2^51 */
        int64_t sum = 0;
        for (size_t i = 0; i < s.c.n; i++) sum += (int64_t)llrint(s.c.l[i] * 4294967296.0);
        const double want =
            (double)s.c.n * cl_cell_area(0.0, s.d0) + s.d0 * ((double)sum / 4294967296.0);
        size_t min_cells = cl_threads_min_cells;
        for (int t = 1; t <= 2; t++) {
            cl_threads_min_cells = t > 1 ? 1 : CL_THREADS_MIN_CELLS;
            cl_threads_use(t);
            const double got = cl_sim_total_area(&s);
            CHECK(memcmp(&got, &want, sizeof got) == 0,
                  "length sum%s on %d threads: %.17g, llrint's %.17g", big ? " past 2^51" : "", t,
                  got, want);
        }
        cl_threads_use(1);
        cl_threads_min_cells = min_cells;
        cl_sim_free(&s);
        cl_scene_free(&sc);
    }
}

int main(void)
{
    check_contacts();
    check_cells();
    check_move();
    check_length_sum();
    return T_DONE();
}
