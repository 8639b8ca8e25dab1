/* integrate_heun.c: the explicit trapezoid at a fixed dt: predictor
 * x* = x0 + dt v(x0) (lengths l0 + g dt), x1 = x0 + dt (v(x0) + v(x*)) / 2;
 * second order, two force evaluations per step. Both stages see the same
 * noise force (one draw key per step: the Stratonovich-Heun form for
 * additive noise). The adaptive step (integrate_adaptive.c) takes this
 * step too, with its embedded error estimate. */
#include "integrator.h"
#include "sim.h"
#include "vec3.h"
#include <stdlib.h>
#include <string.h>

/* The start of the step and the first stage's rates. */
typedef struct {
    double *x0, *u0, *l0, *v1, *w1, *k1, *k2, *vir1;
    size_t cap;
} heun_scratch;

static void heun_release(void *p)
{
    heun_scratch *h = p;
    free(h->x0);
    free(h->u0);
    free(h->l0);
    free(h->v1);
    free(h->w1);
    free(h->k1);
    free(h->k2);
    free(h->vir1);
    free(h);
}

static heun_scratch *scratch(cl_sim *s) { return s->integrator_scratch.p; }

int cl_heun_reserve(cl_sim *s)
{
    heun_scratch *h = cl_integrator_scratch_get(s, sizeof *h, heun_release);
    if (!h) return -1;
    size_t n = s->c.n;
    if (n <= h->cap && h->x0) return 0;
    size_t cap = n + n / 2 + 64;
    double **arr[] = {&h->x0, &h->u0, &h->v1, &h->w1, &h->k1, &h->k2};
    for (size_t k = 0; k < sizeof arr / sizeof arr[0]; k++) {
        double *p = realloc(*arr[k], 3 * cap * sizeof *p);
        if (!p) return -1;
        *arr[k] = p;
    }
    double *l0 = realloc(h->l0, cap * sizeof *l0);
    if (!l0) return -1;
    h->l0 = l0;
    if (s->want_virial) {
        double *vir = realloc(h->vir1, 9 * cap * sizeof *vir);
        if (!vir) return -1;
        h->vir1 = vir;
    }
    h->cap = cap;
    return 0;
}

static void watch_merge(cl_contact_watch *into, const cl_contact_watch *w)
{
    if (w->rate > into->rate) {
        into->rate = w->rate;
        into->rate_i = w->rate_i;
    }
    if (w->pair_rate > into->pair_rate) {
        into->pair_rate = w->pair_rate;
        into->pair_overlap = w->pair_overlap;
        into->pair_i = w->pair_i;
        into->pair_j = w->pair_j;
    }
    if (w->overlap > into->overlap) {
        into->overlap = w->overlap;
        into->overlap_i = w->overlap_i;
        into->overlap_j = w->overlap_j;
    }
    if (w->wall_overlap > into->wall_overlap) {
        into->wall_overlap = w->wall_overlap;
        into->wall_i = w->wall_i;
    }
}

/* Stage 1 at (x0, u0, l0), whose forces are evaluated: keeps the start and
 * its rates, and moves the cells to the Euler predictor. */
static void heun_predict(cl_sim *s, heun_scratch *h, double dt)
{
    cl_cells *c = &s->c;
    const size_t n = c->n;
    double *x0 = h->x0, *u0 = h->u0, *l0 = h->l0, *v1 = h->v1, *w1 = h->w1, *k1 = h->k1;
    memcpy(x0, c->x, 3 * n * sizeof *x0);
    memcpy(u0, c->u, 3 * n * sizeof *u0);
    memcpy(l0, c->l, n * sizeof *l0);
    cl_integrator_velocities(s);
    memcpy(v1, c->v, 3 * n * sizeof *v1);
    memcpy(w1, c->w, 3 * n * sizeof *w1);
    if (s->want_virial) memcpy(h->vir1, s->virial, 9 * n * sizeof *s->virial);
    for (size_t i = 0; i < n; i++) {
        double *x = c->x + 3 * i, *u = c->u + 3 * i, *k = k1 + 3 * i;
        cl_cross(w1 + 3 * i, u0 + 3 * i, k);
        for (int d = 0; d < 3; d++) x[d] = x0[3 * i + d] + dt * v1[3 * i + d];
        cl_axpy(u0 + 3 * i, dt, k, u);
        cl_scale(1.0 / cl_norm(u), u);
        c->l[i] = l0[i] + dt * c->g[i];
    }
}

/* Stage 2, with the forces at the predictor evaluated: the trapezoid from
 * the start, v and w at the mean of both stages; returns the error
 * estimate. */
static double heun_correct(cl_sim *s, heun_scratch *h, double dt)
{
    cl_cells *c = &s->c;
    const size_t n = c->n;
    const double *x0 = h->x0, *u0 = h->u0, *l0 = h->l0, *v1 = h->v1, *w1 = h->w1, *k1 = h->k1;
    double *k2 = h->k2;
    double err = 0.0;
    for (size_t i = 0; i < n; i++) {
        double *x = c->x + 3 * i, *u = c->u + 3 * i, *v = c->v + 3 * i, *w = c->w + 3 * i,
               *k = k2 + 3 * i;
        cl_cross(w, u, k);
        double dv[3], dk[3];
        cl_sub(v, v1 + 3 * i, dv);
        cl_sub(k, k1 + 3 * i, dk);
        double e = 0.5 * dt * (cl_norm(dv) + 0.5 * l0[i] * cl_norm(dk));
        if (e > err) err = e;
        for (int d = 0; d < 3; d++) {
            x[d] = x0[3 * i + d] + 0.5 * dt * (v1[3 * i + d] + v[d]);
            u[d] = u0[3 * i + d] + 0.5 * dt * (k1[3 * i + d] + k[d]);
            v[d] = 0.5 * (v1[3 * i + d] + v[d]);
            w[d] = 0.5 * (w1[3 * i + d] + w[d]);
        }
        cl_scale(1.0 / cl_norm(u), u);
        c->l[i] = l0[i];
    }
    if (s->want_virial)
        for (size_t q = 0; q < 9 * n; q++) s->virial[q] = 0.5 * (s->virial[q] + h->vir1[q]);
    return err;
}

/* The error estimate is the embedded Euler solution's distance: max over
 * cells of dt/2 |v(x*) - v(x0)| for the centre plus l/2 times the same
 * difference of du/dt for the tips (um). */
double cl_heun_move(cl_sim *s, double dt)
{
    heun_scratch *h = scratch(s);
    heun_predict(s, h, dt);
    cl_contact_watch first = s->watch;
    cl_sim_refresh_neighbours(s);
    cl_sim_evaluate_forces(s);
    cl_integrator_velocities(s);
    watch_merge(&s->watch, &first);
    return heun_correct(s, h, dt);
}

void cl_heun_restore(cl_sim *s)
{
    cl_cells *c = &s->c;
    const heun_scratch *h = scratch(s);
    memcpy(c->x, h->x0, 3 * c->n * sizeof *c->x);
    memcpy(c->u, h->u0, 3 * c->n * sizeof *c->u);
    memcpy(c->l, h->l0, c->n * sizeof *c->l);
    cl_sim_refresh_neighbours(s);
}

int cl_integrate_heun(cl_sim *s, cl_error *err)
{
    if (cl_heun_reserve(s) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for the integrator");
    cl_sim_evaluate_forces(s);
    (void)cl_heun_move(s, s->dt);
    s->draw++;
    s->dt_next = s->dt;
    return 0;
}
