/* integrator_kit.c: what the step functions (integrate_*.c) share
 * (integrator.h): their scratch, the rods' velocities, the Euler move and
 * the variable steps' bounds. It calls nothing above it. */
#include "integrator.h"
#include "fastmath.h"
#include "lanes.h"
#include "sim.h"
#include "threads.h"
#include "vec3.h"
#include <math.h>
#include <stdlib.h>

void *cl_integrator_scratch_get(cl_sim *s, size_t size, void (*release)(void *p))
{
    cl_integrator_scratch *k = &s->integrator_scratch;
    if (!k->p) {
        k->p = calloc(1, size);
        k->release = release;
    }
    return k->p;
}

void cl_integrator_scratch_free(cl_integrator_scratch *k)
{
    if (k->p && k->release) k->release(k->p);
    k->p = NULL;
    k->release = NULL;
}

/* The velocity and angular velocity of a rod of backbone length l under
 * force f and torque tq. */
static inline void rod_velocities(double inv_drag, double l, const double *f, const double *tq,
                                  double *v, double *w)
{
    double mob = inv_drag / l, rmob = 12.0 * inv_drag / (l * l * l);
    for (int d = 0; d < 3; d++) {
        v[d] = mob * f[d];
        w[d] = rmob * tq[d];
    }
}

void cl_integrator_velocities(cl_sim *s)
{
    cl_cells *c = &s->c;
    const double inv_drag = 1.0 / s->drag;
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(
        i, c->n,
        rod_velocities(inv_drag, c->l[i], c->f + 3 * i, c->t + 3 * i, c->v + 3 * i, c->w + 3 * i););
}

/* The move of cells [0, n) (arrays from their first cell) in one pass:
 * each cell's velocities, then its move (a second pass over the cells would
 * read back what the first just wrote), CL_LANES cells at a time
 * (core/lanes.h) with rod_velocities' and the scalar tail's operations. */
CL_VECTOR_CLONES static void euler_move_cells(double inv_drag, double dt, size_t n,
                                              const double *restrict f, const double *restrict t,
                                              const double *restrict l, double *restrict v,
                                              double *restrict w, double *restrict x,
                                              double *restrict u)
{
    size_t i = 0;
    for (; i + CL_LANES <= n; i += CL_LANES) {
        cl_lane F[3], T[3], X[3], U[3], V[3], W[3], du[3];
        cl_lane_load3(f + 3 * i, F);
        cl_lane_load3(t + 3 * i, T);
        cl_lane_load3(x + 3 * i, X);
        cl_lane_load3(u + 3 * i, U);
        const cl_lane L = cl_lane_load(l + i);
        const cl_lane mob = inv_drag / L, rmob = 12.0 * inv_drag / (L * L * L);
        for (int d = 0; d < 3; d++) {
            V[d] = mob * F[d];
            W[d] = rmob * T[d];
            X[d] = X[d] + dt * V[d];
        }
        du[0] = W[1] * U[2] - W[2] * U[1];
        du[1] = W[2] * U[0] - W[0] * U[2];
        du[2] = W[0] * U[1] - W[1] * U[0];
        for (int d = 0; d < 3; d++) U[d] = U[d] + dt * du[d];
        const cl_lane s = 1.0 / cl_lane_sqrt(U[0] * U[0] + U[1] * U[1] + U[2] * U[2]);
        for (int d = 0; d < 3; d++) U[d] = U[d] * s;
        cl_lane_store3(v + 3 * i, V);
        cl_lane_store3(w + 3 * i, W);
        cl_lane_store3(x + 3 * i, X);
        cl_lane_store3(u + 3 * i, U);
    }
    for (; i < n; i++) {
        double vi[3], wi[3], ui[3], du[3];
        rod_velocities(inv_drag, l[i], f + 3 * i, t + 3 * i, vi, wi);
        for (int d = 0; d < 3; d++) {
            ui[d] = u[3 * i + d];
            v[3 * i + d] = vi[d];
            w[3 * i + d] = wi[d];
            x[3 * i + d] += dt * vi[d];
        }
        cl_cross(wi, ui, du);
        cl_axpy(ui, dt, du, ui);
        cl_scale(1.0 / cl_norm(ui), ui);
        for (int d = 0; d < 3; d++) u[3 * i + d] = ui[d];
    }
}

/* Cells in blocks of MOVE_BLOCK, split between threads. */
#define MOVE_BLOCK 256

void cl_integrator_euler_move(cl_sim *s, double dt)
{
    cl_cells *c = &s->c;
    const double inv_drag = 1.0 / s->drag;
    const size_t n = c->n, nblocks = (n + MOVE_BLOCK - 1) / MOVE_BLOCK;
    const int nt = cl_threads_for(n);
    CL_FOR_CELLS(bk, nblocks, {
        const size_t lo = bk * MOVE_BLOCK, m = n - lo < MOVE_BLOCK ? n - lo : MOVE_BLOCK;
        euler_move_cells(inv_drag, dt, m, c->f + 3 * lo, c->t + 3 * lo, c->l + lo, c->v + 3 * lo,
                         c->w + 3 * lo, c->x + 3 * lo, c->u + 3 * lo);
    });
}

double cl_integrator_bounded_dt(const cl_sim *s, double dt, double lo, double hi)
{
    dt = cl_clamp(dt, lo, hi);
    if (s->t_end > 0 && s->t + dt > s->t_end) dt = s->t_end - s->t;
    return dt;
}
