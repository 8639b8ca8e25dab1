/* division: a cell whose backbone exceeds l_d splits into two daughters on
 * its axis, conserving tip-to-tip length: each daughter has l' = (l - d0)/2,
 * centred at x +- ((l' + d0)/2) u, with a fresh growth rate. The first
 * daughter takes the parent's slot, the second is appended.
 * With a tilt, each daughter's axis is then turned about the surface normal
 * at her centre by an angle drawn uniformly from [-tilt, tilt], keyed by her
 * id. Without noise nothing else breaks the mirror symmetry of a line of
 * cells: from one cell, a colony without tilt stays a line (a ring on a
 * sphere) for ever. */
#include "effects.h"
#include "../core/rng.h"
#include "../core/threads.h"
#include "../core/vec3.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The scene's division length; the scene check below has made sure it
 * exceeds d0. */
static int division_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    (void)stage;
    (void)err;
    *ctx = (void *)&s->scene->division.length;
    return 0;
}

/* Turns cell i's axis about the surface normal at its centre by its tilt. */
static void tilt_axis(cl_sim *s, size_t i)
{
    const cl_scene *sc = s->scene;
    cl_cells *c = &s->c;
    cl_rng4 r = cl_philox(sc->seed, c->id[i], 0, CL_RNG_TILT);
    double angle = sc->division.tilt * (2.0 * cl_u01_53(r.v[0], r.v[1]) - 1.0);
    double n[3] = {0.0, 0.0, 1.0}, p[3], *u = c->u + 3 * i;
    if (sc->surface.kind == CL_SURFACE_SPHERE) {
        cl_copy(c->x + 3 * i, n);
        cl_scale(1.0 / cl_norm(n), n);
    }
    cl_cross(n, u, p);
    double cs = cos(angle), sn = sin(angle);
    for (int d = 0; d < 3; d++) u[d] = cs * u[d] + sn * p[d];
    cl_scale(1.0 / cl_norm(u), u);
}

void cl_cell_divide(cl_sim *s, size_t i)
{
    cl_cells *c = &s->c;
    double l = c->l[i], lp = 0.5 * (l - s->d0), off = 0.5 * (lp + s->d0);
    double x[3], u[3], xa[3], xb[3];
    cl_copy(c->x + 3 * i, x);
    cl_copy(c->u + 3 * i, u);
    cl_axpy(x, off, u, xa);
    cl_axpy(x, -off, u, xb);
    if (c->n == c->cap && cl_cells_reserve(c, 2 * c->cap) != 0)
        return; /* out of memory: retried next step */
    uint64_t parent = c->id[i], ia = cl_sim_new_id(s), ib = cl_sim_new_id(s);
    double birth = cl_sim_time_after_step(s);
    size_t j = cl_cells_push(c, ib, parent, xb, u, lp, cl_sim_growth_rate(s, ib), birth);
    /* daughters inherit the parent's averaged motion */
    memcpy(c->va + 3 * j, c->va + 3 * i, 3 * sizeof *c->va);
    memcpy(c->wa + 3 * j, c->wa + 3 * i, 3 * sizeof *c->wa);
    c->id[i] = ia;
    c->parent[i] = parent;
    cl_copy(xa, c->x + 3 * i);
    c->l[i] = lp;
    c->g[i] = cl_sim_growth_rate(s, ia);
    c->birth[i] = birth;
    s->divisions++;
    cl_sim_cell_divided(s, i, j, 0.5 * l);
    if (s->scene->division.tilt > 0.0) {
        tilt_axis(s, i);
        tilt_axis(s, j);
    }
}

/* Whether any cell is longer than ld, on the threads (most steps have none,
 * and a scan on one thread would be the step's only serial pass over the
 * cells). */
static int any_longer(const cl_cells *c, double ld, int nt)
{
    const size_t n = c->n;
    const double *l = c->l;
    int any = 0;
#pragma omp parallel for num_threads(nt) schedule(static) reduction(| : any)
    for (size_t i = 0; i < n; i++) any |= l[i] > ld;
    return any;
}

/* Cells that divide in the same step do so in ascending id, so the new ids
 * do not depend on where the cells sit in memory. */
static void divide_long_cells(void *ctx, cl_sim *s)
{
    double ld = *(const double *)ctx;
    size_t n0 = s->c.n, m = 0;
    const int nt = cl_threads_for(n0);
    if (nt > 1 && !any_longer(&s->c, ld, nt)) return;
    size_t buf[64], *due = buf;
    for (size_t i = 0; i < n0; i++) {
        if (!(s->c.l[i] > ld)) continue;
        if (m == 64 && due == buf) {
            due = malloc(n0 * sizeof *due);
            if (!due) {
                s->failed_alloc = 1;
                return;
            }
            memcpy(due, buf, sizeof buf);
        }
        due[m++] = i;
    }
    for (size_t a = 1; a < m; a++) {
        size_t v = due[a], q = a;
        while (q > 0 && s->c.id[due[q - 1]] > s->c.id[v]) {
            due[q] = due[q - 1];
            q--;
        }
        due[q] = v;
    }
    for (size_t a = 0; a < m; a++) cl_cell_divide(s, due[a]);
    if (due != buf) free(due);
}

const cl_effect_ops cl_effect_division = {
    .version = CL_EFFECT_API_VERSION,
    .name = "division",
    .init = division_init,
    .stage = {[CL_STAGE_TOPOLOGY] = divide_long_cells},
};

/* Daughters are born with l' = (l_d - d0)/2, which must be positive. */
static int division_check(cl_scene *sc, const cl_scene_check *c)
{
    if (sc->division.length > sc->cells.diameter) return 0;
    const char *at = cl_check_given(c, "effects.division.length") ? "effects.division.length"
                                                                  : "effects.division";
    return cl_check_fail(c, at,
                         "division length %g um must exceed the cell diameter %g um "
                         "(daughters would be born with l' = (l_d - d0)/2 <= 0)",
                         sc->division.length, sc->cells.diameter);
}

static const cl_key division_keys[] = {
    {"length", CL_K_QTY, CL_DIM_LENGTH, CL_POS, NULL, NULL, CL_SCENE_OFF(division.length), 0,
     "6 um", 0, "division length l_d: a backbone longer than this splits in two"},
    {"tilt", CL_K_QTY, CL_DIM_ANGLE, 0.0, M_PI / 4, 0, 0, NULL, NULL, CL_SCENE_OFF(division.tilt),
     0, NULL, 0,
     "largest turn of a daughter's axis at birth, drawn uniformly in [-tilt, tilt] (default 0: "
     "none; without noise, a small tilt lets a line of cells buckle)"},
    {NULL}};

CL_EFFECT_SCENE(division, "cells divide at l_d, conserving tip-to-tip length", division_keys,
                division_check);
