/* Growth, division, confinement and determinism. */
#include "analysis/growth_rate.h"
#include "helpers.h"
#include <string.h>

static void run_digest(const char *yaml, long steps, char hex[65])
{
    cl_scene sc;
    cl_sim s;
    hex[0] = 0;
    if (make_sim(&s, &sc, yaml) != 0) {
        CHECK(0, "scene");
        return;
    }
    run_steps(&s, steps);
    sim_digest_hex(&s, hex);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

int main(void)
{
    cl_scene sc;
    cl_sim s;
    /* division conserves tip-to-tip length and places daughters on the axis */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {growth: {}, division: {length: 6 um}}\n"
                 "initial: {kind: single, position: [1 um, 2 um], angle: 30 deg, length: 6.2 "
                 "um}\nstop: {steps: 1}\n") == 0) {
        double x[3], u[3], l = s.c.l[0];
        memcpy(x, s.c.x, sizeof x);
        memcpy(u, s.c.u, sizeof u);
        cl_cell_divide(&s, 0);
        CHECK(s.c.n == 2, "two daughters");
        double tips_parent = l + s.d0, tips = (s.c.l[0] + s.d0) + (s.c.l[1] + s.d0);
        CHECK_NEAR(tips, tips_parent, 1e-12, "tip-to-tip length conserved");
        CHECK_NEAR(s.c.l[0], (l - s.d0) / 2, 1e-15, "daughter length");
        for (int k = 0; k < 2; k++) {
            double d[3], cr[3];
            cl_sub(s.c.x + 3 * k, x, d);
            cl_cross(d, u, cr);
            CHECK(cl_norm(cr) < 1e-12, "daughter %d on the parent's axis", k);
            CHECK_NEAR(fabs(cl_dot(d, u)), (s.c.l[k] + s.d0) / 2, 1e-12, "daughter offset");
            CHECK(cl_dot(s.c.u + 3 * k, u) == 1.0, "daughter axis");
            CHECK(s.c.parent[k] == 1 && s.c.id[k] != 1, "lineage");
        }
        /* outer tips coincide with the parent's */
        double a = cl_dot(s.c.x, u) - cl_dot(x, u) + (s.c.l[0] + s.d0) / 2,
               b = cl_dot(s.c.x + 3, u) - cl_dot(x, u) - (s.c.l[1] + s.d0) / 2;
        CHECK_NEAR(a, (l + s.d0) / 2, 1e-12, "front tip kept");
        CHECK_NEAR(b, -(l + s.d0) / 2, 1e-12, "back tip kept");
        CHECK(s.c.g[0] != s.c.g[1] && s.c.g[0] >= 1.5 && s.c.g[0] <= 4.5,
              "fresh growth rates in [g0/2, 3g0/2]");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "division scene");

    /* a single cell grows linearly and divides when l first exceeds l_d */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {growth: {}, division: {length: 6 um}}\n"
                 "initial: {kind: single}\nstop: {steps: 1}\nintegrator: {dt: 0.072 s}\n") == 0) {
        double l0 = s.c.l[0], g = s.c.g[0];
        CHECK_NEAR(l0, 2.5, 1e-15, "newborn length (l_d - d0)/2");
        long k = 0;
        while (s.c.n == 1 && k < 10000000) {
            cl_sim_step(&s, &(cl_error){0});
            k++;
            if (s.c.n == 1 && k % 1000 == 0)
                CHECK_NEAR(s.c.l[0], l0 + g * s.t, 1e-9, "linear growth");
        }
        double t_div = (6.0 - l0) / g;
        CHECK(s.c.n == 2, "divided");
        CHECK(s.t >= t_div - 1e-9 && s.t <= t_div + s.dt + 1e-9,
              "divided at l_d: t = %g, expected %g", s.t, t_div);
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "growth scene");

    /* 100,000 steps on a sphere: |x| = R and u.n = 0 for every cell */
    if (make_sim(&s, &sc,
                 "surface: {kind: sphere, radius: 8 um}\neffects: {growth: {}, division: {length: "
                 "4 um}, contact: {}, noise: {}}\n"
                 "initial: {kind: random, count: 30, radius: 30 um}\nstop: {steps: 1}\n") == 0) {
        run_steps(&s, 100000);
        double worst_r = 0, worst_u = 0, worst_n = 0;
        for (size_t i = 0; i < s.c.n; i++) {
            double r = cl_norm(s.c.x + 3 * i);
            worst_r = fmax(worst_r, fabs(r - 8.0));
            worst_u = fmax(worst_u, fabs(cl_dot(s.c.u + 3 * i, s.c.x + 3 * i) / r));
            worst_n = fmax(worst_n, fabs(cl_norm(s.c.u + 3 * i) - 1));
        }
        CHECK(s.step == 100000 && s.c.n > 60, "ran 100000 steps and grew (%zu cells)", s.c.n);
        CHECK(worst_r <= 1e-12, "| |x| - R | = %g", worst_r);
        CHECK(worst_u <= 1e-12, "|u.n| = %g", worst_u);
        CHECK(worst_n <= 1e-12, "| |u| - 1 | = %g", worst_n);
        CHECK(cl_sim_check_invariants(&s, &(cl_error){0}) == 0, "finite, on the sphere, unit axes");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "sphere scene");

    /* the north pole: a cell placed exactly there moves and stays finite */
    if (make_sim(&s, &sc,
                 "surface: {kind: sphere, radius: 14 um}\neffects: {growth: {}, division: {}, "
                 "contact: {}, noise: {}}\n"
                 "initial: {kind: single}\nstop: {steps: 1}\n") == 0) {
        CHECK(s.c.x[2] == 14.0 && s.c.x[0] == 0 && s.c.x[1] == 0, "starts at the north pole");
        CHECK_NEAR(s.c.u[0], 1, 0, "axis along x-hat (theta-hat's limit at the pole)");
        run_steps(&s, 20000);
        CHECK(cl_sim_check_invariants(&s, &(cl_error){0}) == 0, "finite after leaving the pole");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "pole scene");

    /* determinism: same seed twice, another seed, and another skin (so
     * other neighbour-list rebuild times) */
    const char *base =
        "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
        "initial: {kind: single}\nstop: {steps: 1}\nintegrator: {dt: 0.18 s}\n";
    char yaml[1024], d1[65], d2[65], d3[65], d4[65];
    snprintf(yaml, sizeof yaml, "%sseed: 5\nneighbours: {skin: 0.5 um}\n", base);
    run_digest(yaml, 60000, d1);
    run_digest(yaml, 60000, d2);
    snprintf(yaml, sizeof yaml, "%sseed: 6\nneighbours: {skin: 0.5 um}\n", base);
    run_digest(yaml, 60000, d3);
    snprintf(yaml, sizeof yaml, "%sseed: 5\nneighbours: {skin: 0.2 um}\n", base);
    run_digest(yaml, 60000, d4);
    CHECK(strlen(d1) == 64 && strcmp(d1, d2) == 0, "same seed, same digest: %s %s", d1, d2);
    CHECK(strcmp(d1, d3) != 0, "another seed, another digest");
    CHECK(strcmp(d1, d4) == 0, "digest independent of neighbour-list rebuilds: %s %s", d1, d4);

    /* memory order: a colony big enough to be sorted in space (>= 1024 cells),
     * run with two skins (so other rebuild and sort times), and once with its
     * cells shuffled in memory half-way, ends in the same state */
    {
        const char *big =
            "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
            "initial: {kind: random, count: 1500, radius: 90 um, length: 5.9 um}\nstop: {steps: "
            "1}\nintegrator: {dt: 0.18 s}\nseed: 9\n";
        char ya[65], yb[65], yc[65];
        snprintf(yaml, sizeof yaml, "%sneighbours: {skin: 0.5 um}\n", big);
        run_digest(yaml, 4000, ya);
        snprintf(yaml, sizeof yaml, "%sneighbours: {skin: 0.25 um}\n", big);
        run_digest(yaml, 4000, yb);
        snprintf(yaml, sizeof yaml, "%sneighbours: {skin: 0.5 um}\n", big);
        if (make_sim(&s, &sc, yaml) == 0) {
            run_steps(&s, 2000);
            CHECK(s.sorted_at > 0, "cells were sorted in space during the run");
            uint32_t *order = malloc(s.c.n * sizeof *order);
            for (size_t i = 0; i < s.c.n; i++) order[i] = (uint32_t)i;
            for (size_t i = s.c.n - 1; i > 0; i--) {
                size_t j = (size_t)(urand() * (double)(i + 1));
                uint32_t t = order[i];
                order[i] = order[j];
                order[j] = t;
            }
            cl_cells_permute(&s.c, order);
            cl_nlist_build(&s.nl, &s.c);
            free(order);
            run_steps(&s, 2000);
            sim_digest_hex(&s, yc);
            cl_sim_free(&s);
            cl_scene_free(&sc);
        } else CHECK(0, "big scene");
        CHECK(strcmp(ya, yb) == 0, "digest independent of skin with sorting: %s %s", ya, yb);
        CHECK(strcmp(ya, yc) == 0, "digest independent of memory order: %s %s", ya, yc);
    }

    /* the channel removes and counts cells past its outlets */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, "
                 "channel: {width: 16 um, outlet: 10 um}}\n"
                 "integrator: {dt: 0.18 s}\ninitial: {kind: random, count: 6, radius: 4 um}\nstop: "
                 "{steps: 1}\n") == 0) {
        run_steps(&s, 150000);
        CHECK(s.removed > 0, "cells left through the outlets (%llu)",
              (unsigned long long)s.removed);
        for (size_t i = 0; i < s.c.n; i++) {
            CHECK(fabs(s.c.x[3 * i]) <= 10.0, "cell inside the outlets");
            CHECK(s.c.x[3 * i + 1] >= -8.0 && s.c.x[3 * i + 1] < 8.0, "y wrapped into the period");
        }
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "channel scene");

    /* the wall keeps cells inside */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, wall: "
                 "{radius: 10 um}}\n"
                 "integrator: {dt: 0.18 s}\ninitial: {kind: ring, count: 8, radius: 8.5 um}\nstop: "
                 "{steps: 1}\n") == 0) {
        run_steps(&s, 80000);
        double worst = 0;
        for (size_t i = 0; i < s.c.n; i++)
            for (int e = -1; e <= 1; e += 2) {
                double p[3];
                cl_axpy(s.c.x + 3 * i, e * 0.5 * s.c.l[i], s.c.u + 3 * i, p);
                worst = fmax(worst, hypot(p[0], p[1]) + 0.5 - 10.0);
            }
        CHECK(s.c.n > 40, "inward colony grew (%zu)", s.c.n);
        CHECK(worst < 0.2, "caps overlap the wall by at most %g um", worst);
        cl_sim_free(&s);
        cl_scene_free(&sc);
    } else CHECK(0, "wall scene");
    return T_DONE();
}
