/* integrator_kit.c: what the step functions (integrate_*.c) share
 * (integrator.h): their scratch, the rods' velocities, the Euler move and
 * the variable steps' bounds. It calls nothing above it. */
#include "integrator.h"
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

/* One pass: each cell's velocities, then its move (a second pass over the
 * cells would read back what the first just wrote). restrict lets the
 * compiler take several cells at a time. */
void cl_integrator_euler_move(cl_sim *s, double dt)
{
    cl_cells *c = &s->c;
    const double inv_drag = 1.0 / s->drag;
    const double *restrict f = c->f, *restrict t = c->t, *restrict l = c->l;
    double *restrict v = c->v, *restrict w = c->w, *restrict x = c->x, *restrict u = c->u;
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(i, c->n, {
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
    });
}

double cl_integrator_bounded_dt(const cl_sim *s, double dt, double lo, double hi)
{
    dt = cl_clamp(dt, lo, hi);
    if (s->t_end > 0 && s->t + dt > s->t_end) dt = s->t_end - s->t;
    return dt;
}
