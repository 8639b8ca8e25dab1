/* Contact forces from the neighbour list against an O(N^2) reference on
 * dense random configurations (flat, periodic channel, sphere), also after
 * the colony has moved and the list has been rebuilt; momentum and angular
 * momentum balance of every pair. The reference sums in index order, the
 * list in partner-id order, so they agree to rounding, not bit for bit. */
#include "core/hertz.h"
#include "core/neighbour.h"
#include "core/surface.h"
#include "helpers.h"
#include <string.h>

/* The O(N^2) reference: every pair, minimum image in y when periodic. */
static void reference_forces(const cl_sim *s, double period, int sphere, double *F, double *T)
{
    const cl_cells *c = &s->c;
    const double z[3] = {0, 0, 1};
    memset(F, 0, 3 * c->n * sizeof *F);
    memset(T, 0, 3 * c->n * sizeof *T);
    for (size_t a = 0; a < c->n; a++)
        for (size_t b = a + 1; b < c->n; b++) {
            size_t i = c->id[a] < c->id[b] ? a : b,
                   j = i == a ? b : a; /* the list's convention: lower id first */
            double r[3], xj[3];
            cl_sub(c->x + 3 * i, c->x + 3 * j, r);
            if (period > 0) r[1] = cl_min_image(r[1], period);
            cl_sub(c->x + 3 * i, r, xj);
            cl_contact ct;
            if (!cl_hertz_pair(c->x + 3 * i, c->u + 3 * i, c->l[i], xj, c->u + 3 * j, c->l[j],
                               s->d0, s->scene->contact.stiffness, sphere ? NULL : z, &ct))
                continue;
            double ri[3], rj[3], tq[3];
            cl_sub(ct.c, c->x + 3 * i, ri);
            cl_sub(ct.c, xj, rj);
            for (int d = 0; d < 3; d++) {
                F[3 * i + d] += ct.f[d];
                F[3 * j + d] -= ct.f[d];
            }
            cl_cross(ri, ct.f, tq);
            for (int d = 0; d < 3; d++) T[3 * i + d] += tq[d];
            cl_cross(rj, ct.f, tq);
            for (int d = 0; d < 3; d++) T[3 * j + d] -= tq[d];
        }
}

static void compare(cl_sim *s, double period, int sphere, const char *what)
{
    size_t n = s->c.n;
    double *F = malloc(3 * n * sizeof *F), *T = malloc(3 * n * sizeof *T);
    reference_forces(s, period, sphere, F, T);
    run_force_stage(s);
    double fmax = 0, tmax = 0, df = 0, dtq = 0;
    int contacts = 0;
    for (size_t k = 0; k < 3 * n; k++) {
        fmax = fmax > fabs(F[k]) ? fmax : fabs(F[k]);
        tmax = tmax > fabs(T[k]) ? tmax : fabs(T[k]);
        df = df > fabs(F[k] - s->c.f[k]) ? df : fabs(F[k] - s->c.f[k]);
        dtq = dtq > fabs(T[k] - s->c.t[k]) ? dtq : fabs(T[k] - s->c.t[k]);
        contacts += F[k] != 0;
    }
    CHECK(contacts > (int)n, "%s: dense enough to test (%d nonzero force components, %zu cells)",
          what, contacts, n);
    CHECK(df <= 1e-12 * fmax, "%s: forces differ by %g of %g", what, df, fmax);
    CHECK(dtq <= 1e-12 * tmax, "%s: torques differ by %g of %g", what, dtq, tmax);
    /* total force and angular momentum balance (the colony is closed) */
    double sum[3] = {0, 0, 0}, L[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        double xf[3];
        cl_cross(s->c.x + 3 * i, s->c.f + 3 * i, xf);
        for (int d = 0; d < 3; d++) {
            sum[d] += s->c.f[3 * i + d];
            L[d] += xf[d] + s->c.t[3 * i + d];
        }
    }
    if (period == 0) {
        CHECK(cl_norm(sum) <= 1e-9 * fmax, "%s: net force %g", what, cl_norm(sum));
        CHECK(cl_norm(L) <= 1e-9 * fmax * 30, "%s: net angular momentum %g", what, cl_norm(L));
    }
    free(F);
    free(T);
}

static void pack(cl_sim *s, int sphere, double R, double period, double half_x)
{
    /* overwrite the placed cells with a dense random pack */
    for (size_t i = 0; i < s->c.n; i++) {
        double *x = s->c.x + 3 * i, *u = s->c.u + 3 * i, a = 2 * M_PI * urand();
        if (sphere) {
            double ct = 2 * urand() - 1, st = sqrt(1 - ct * ct), ph = 2 * M_PI * urand();
            x[0] = R * st * cos(ph);
            x[1] = R * st * sin(ph);
            x[2] = R * ct;
            double th[3], phv[3];
            cl_sphere_basis(x, th, phv);
            for (int d = 0; d < 3; d++) u[d] = cos(a) * th[d] + sin(a) * phv[d];
        } else {
            x[0] = (2 * urand() - 1) * half_x;
            x[1] = period > 0 ? (urand() - 0.5) * period : (2 * urand() - 1) * half_x;
            x[2] = 0;
            u[0] = cos(a);
            u[1] = sin(a);
            u[2] = 0;
        }
        s->c.l[i] = 0.5 + 4 * urand();
        if (i % 17 == 0 && i > 0) { /* exact degenerate neighbours: identical and parallel copies */
            memcpy(x, s->c.x + 3 * (i - 1), 3 * sizeof *x);
            memcpy(u, s->c.u + 3 * (i - 1), 3 * sizeof *u);
            if (i % 34 == 0) x[0] += 0.3;
            s->c.l[i] = s->c.l[i - 1];
        }
    }
    cl_nlist_build(&s->nl, &s->c);
}

int main(void)
{
    const char *flat = "surface: {kind: plane}\neffects: {contact: {}}\n"
                       "initial: {kind: random, count: 400, radius: 200 um, length: 1 um}\nstop: "
                       "{steps: 1}\nseed: 3\n";
    const char *channel =
        "surface: {kind: plane}\neffects: {contact: {}, channel: {width: 24 um, outlet: 100 um}}\n"
        "initial: {kind: random, count: 300, radius: 60 um, length: 1 um}\nstop: {steps: 1}\n";
    const char *sphere =
        "surface: {kind: sphere, radius: 12 um}\neffects: {contact: {}}\n"
        "initial: {kind: random, count: 300, radius: 40 um, length: 1 um}\nstop: {steps: 1}\n";
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, flat) == 0) {
        pack(&s, 0, 0, 0, 14);
        compare(&s, 0, 0, "flat");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "flat scene");
    if (make_sim(&s, &sc, channel) == 0) {
        pack(&s, 0, 0, 24, 8);
        compare(&s, 24, 0, "channel");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "channel scene");
    if (make_sim(&s, &sc, sphere) == 0) {
        pack(&s, 1, 12, 0, 0);
        compare(&s, 0, 1, "sphere");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "sphere scene");

    /* after real dynamics with growth and division the list is still complete */
    const char *grown = "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, "
                        "channel: {width: 20 um, outlet: 30 um}}\n"
                        "integrator: {dt: 0.18 s}\ninitial: {kind: random, count: 30, radius: 8 "
                        "um}\nstop: {steps: 1}\nneighbours: {skin: 0.3 um}\n";
    if (make_sim(&s, &sc, grown) == 0) {
        run_steps(&s, 60000);
        CHECK(s.nl.builds + s.nl.compactions > 10 && s.nl.refreshes > 100,
              "list rebuilt, refreshed and squeezed during the run (%llu builds, %llu "
              "refreshes, %llu squeezes)",
              (unsigned long long)s.nl.builds, (unsigned long long)s.nl.refreshes,
              (unsigned long long)s.nl.compactions);
        CHECK(s.c.n > 100, "colony grew (%zu)", s.c.n);
        compare(&s, 20, 0, "grown channel");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "grown scene");
    return T_DONE();
}
