/* integrator.c: the move of one step, for overdamped rods
 *   dx/dt = F / (l zeta),  omega = 12 tau / (l^3 zeta),  du/dt = omega x u,
 *   dl/dt = g (growth is exact in every scheme: it is linear in t).
 *
 * euler    x1 = x0 + dt v(x0); the paper's scheme, first order; one force
 *          evaluation per step.
 * heun     explicit trapezoid: predictor x* = x0 + dt v(x0) (lengths l0 + g dt),
 *          x1 = x0 + dt (v(x0) + v(x*)) / 2; second order, two evaluations.
 * adaptive heun with the Euler predictor as its embedded lower-order
 *          solution: err = max over cells of dt/2 |v(x*) - v(x0)| for the centre
 *          plus l/2 times the same difference of du/dt for the tips. A step
 *          is kept when err <= tolerance and dt * (fastest contact rate)
 *          stays within guards.stability; otherwise it is repeated from the
 *          same state at a smaller dt. Next step: dt * clamp(0.9 sqrt(tol/err),
 *          0.2, 2), at most `safety` times the stability bound, within
 *          [dt_min, dt_max].
 *
 * euler_stable  explicit Euler whose dt is chosen after the step's force
 *          evaluation: dt = safety * guards.stability / (fastest contact rate),
 *          within [dt_min, dt_max]; one evaluation per step, no repeats. First
 *          order; it spends small steps only where a stiff contact needs them.
 *
 * Both explicit schemes are stable for dt * rate < 2 on a single contact
 * (the real-axis stability interval of Euler and of Heun). Each stage's
 * axis is renormalised, so |u| = 1 holds to rounding in every scheme.
 * Random draws are keyed by s->draw, the attempt: both Heun stages see the
 * same noise force (the Stratonovich-Heun form for additive noise), and a
 * repeated adaptive step draws afresh. */
#include "sim.h"
#include "vec3.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* v = F/(l zeta), w = 12 tau/(l^3 zeta), from the forces just evaluated */
static void velocities(cl_sim *s)
{
    cl_cells *c = &s->c;
    const double inv_drag = 1.0 / s->drag;
    for (size_t i = 0; i < c->n; i++) {
        double l = c->l[i];
        double mob = inv_drag / l, rmob = 12.0 * inv_drag / (l * l * l);
        for (int d = 0; d < 3; d++) {
            c->v[3 * i + d] = mob * c->f[3 * i + d];
            c->w[3 * i + d] = rmob * c->t[3 * i + d];
        }
    }
}

/* velocities() and the move in one pass */
static void euler_move(cl_sim *s, double dt)
{
    cl_cells *c = &s->c;
    const double inv_drag = 1.0 / s->drag;
    for (size_t i = 0; i < c->n; i++) {
        double l = c->l[i];
        double mob = inv_drag / l, rmob = 12.0 * inv_drag / (l * l * l);
        double *x = c->x + 3 * i, *u = c->u + 3 * i, *v = c->v + 3 * i, *w = c->w + 3 * i;
        const double *f = c->f + 3 * i, *t = c->t + 3 * i;
        for (int d = 0; d < 3; d++) { v[d] = mob * f[d]; w[d] = rmob * t[d]; x[d] += dt * v[d]; }
        double du[3];
        cl_cross(w, u, du);
        cl_axpy(u, dt, du, u);
        cl_scale(1.0 / cl_norm(u), u);
    }
}

static int reserve_scratch(cl_sim *s)
{
    size_t n = s->c.n;
    if (n <= s->scratch.cap && s->scratch.x0) return 0;
    size_t cap = n + n / 2 + 64;
    double **arr[] = {&s->scratch.x0, &s->scratch.u0, &s->scratch.v1, &s->scratch.w1, &s->scratch.k1, &s->scratch.k2};
    for (size_t k = 0; k < sizeof arr / sizeof arr[0]; k++) {
        double *p = realloc(*arr[k], 3 * cap * sizeof *p);
        if (!p) return -1;
        *arr[k] = p;
    }
    double *l0 = realloc(s->scratch.l0, cap * sizeof *l0);
    if (!l0) return -1;
    s->scratch.l0 = l0;
    if (s->want_virial) {
        double *vir = realloc(s->scratch.vir1, 9 * cap * sizeof *vir);
        if (!vir) return -1;
        s->scratch.vir1 = vir;
    }
    s->scratch.cap = cap;
    return 0;
}

static void watch_merge(cl_contact_watch *into, const cl_contact_watch *w)
{
    if (w->rate > into->rate) { into->rate = w->rate; into->rate_i = w->rate_i; }
    if (w->pair_rate > into->pair_rate) { into->pair_rate = w->pair_rate; into->pair_overlap = w->pair_overlap; into->pair_i = w->pair_i; into->pair_j = w->pair_j; }
    if (w->overlap > into->overlap) { into->overlap = w->overlap; into->overlap_i = w->overlap_i; into->overlap_j = w->overlap_j; }
    if (w->wall_overlap > into->wall_overlap) { into->wall_overlap = w->wall_overlap; into->wall_i = w->wall_i; }
}

/* One Heun step of size dt from the current state; returns the embedded
 * error estimate (um). Leaves v, w at the step's mean velocities. */
static double heun_move(cl_sim *s, double dt)
{
    cl_cells *c = &s->c;
    const size_t n = c->n;
    double *x0 = s->scratch.x0, *u0 = s->scratch.u0, *l0 = s->scratch.l0;
    double *v1 = s->scratch.v1, *w1 = s->scratch.w1, *k1 = s->scratch.k1, *k2 = s->scratch.k2;
    memcpy(x0, c->x, 3 * n * sizeof *x0);
    memcpy(u0, c->u, 3 * n * sizeof *u0);
    memcpy(l0, c->l, n * sizeof *l0);
    /* stage 1 at (x0, u0, l0): forces are already evaluated */
    velocities(s);
    memcpy(v1, c->v, 3 * n * sizeof *v1);
    memcpy(w1, c->w, 3 * n * sizeof *w1);
    if (s->want_virial) memcpy(s->scratch.vir1, s->virial, 9 * n * sizeof *s->virial);
    cl_contact_watch first = s->watch;
    for (size_t i = 0; i < n; i++) {
        double *x = c->x + 3 * i, *u = c->u + 3 * i, *k = k1 + 3 * i;
        cl_cross(w1 + 3 * i, u0 + 3 * i, k);
        for (int d = 0; d < 3; d++) x[d] = x0[3 * i + d] + dt * v1[3 * i + d];
        cl_axpy(u0 + 3 * i, dt, k, u);
        cl_scale(1.0 / cl_norm(u), u);
        c->l[i] = l0[i] + dt * c->g[i];
    }
    /* stage 2 at the predictor */
    cl_sim_refresh_neighbours(s);
    cl_sim_evaluate_forces(s);
    velocities(s);
    watch_merge(&s->watch, &first);
    double err = 0.0;
    for (size_t i = 0; i < n; i++) {
        double *x = c->x + 3 * i, *u = c->u + 3 * i, *v = c->v + 3 * i, *w = c->w + 3 * i, *k = k2 + 3 * i;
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
        for (size_t q = 0; q < 9 * n; q++) s->virial[q] = 0.5 * (s->virial[q] + s->scratch.vir1[q]);
    return err;
}

static void restore_start(cl_sim *s)
{
    cl_cells *c = &s->c;
    memcpy(c->x, s->scratch.x0, 3 * c->n * sizeof *c->x);
    memcpy(c->u, s->scratch.u0, 3 * c->n * sizeof *c->u);
    memcpy(c->l, s->scratch.l0, c->n * sizeof *c->l);
    cl_sim_refresh_neighbours(s);
}

static double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

int cl_integrate(cl_sim *s, cl_error *err)
{
    const cl_scene *sc = s->scene;
    const int method = sc->integrator.method;
    s->watch_due = cl_integrator_variable(method) || (s->step & 7) == 0;
    if (method != CL_INTEGRATOR_EULER && reserve_scratch(s) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for the integrator");
    const double lo = sc->integrator.dt_min, hi = sc->integrator.dt_max, limit = sc->guards.stability, safety = sc->integrator.safety;
    if (method == CL_INTEGRATOR_EULER_STABLE) {
        /* dt comes from the last step's fastest contact, before the forces
         * (white noise's variance depends on it); a contact that became
         * stiffer since makes the evaluation repeat at its own bound */
        for (;;) {
            double dt = clamp(s->dt, lo, hi);
            if (s->t_end > 0 && s->t + dt > s->t_end) dt = s->t_end - s->t;
            s->dt = dt;
            cl_sim_evaluate_forces(s);
            double rate = s->watch.rate, bound = rate > 0 ? safety * limit / rate : hi;
            if (dt * rate <= limit || dt <= lo * (1.0 + 1e-12)) {
                euler_move(s, dt);
                s->draw++;
                s->dt_next = clamp(bound < 2.0 * dt ? bound : 2.0 * dt, lo, hi);
                return 0;
            }
            s->draw++;
            s->guard.rejected++;
            s->dt = bound;
        }
    }
    if (method != CL_INTEGRATOR_ADAPTIVE) {
        cl_sim_evaluate_forces(s);
        if (method == CL_INTEGRATOR_EULER) euler_move(s, s->dt);
        else (void)heun_move(s, s->dt);
        s->draw++;
        s->dt_next = s->dt;
        return 0;
    }
    const double tol = sc->integrator.tolerance;
    for (;;) {
        double dt = clamp(s->dt, lo, hi);
        if (s->t_end > 0 && s->t + dt > s->t_end) dt = s->t_end - s->t;
        s->dt = dt;
        cl_sim_evaluate_forces(s);
        double e = heun_move(s, dt);
        s->draw++;
        double rate = s->watch.rate;
        double grow = e > 0 ? clamp(0.9 * sqrt(tol / e), 0.2, 2.0) : 2.0;
        double next = dt * grow;
        if (rate > 0 && next > safety * limit / rate) next = safety * limit / rate;
        next = clamp(next, lo, hi);
        int floor = dt <= lo * (1.0 + 1e-12);
        if ((e <= tol && dt * rate <= limit) || floor || !isfinite(e)) {
            if (e > tol) s->guard.floored++;
            s->dt_next = next;
            return 0;
        }
        restore_start(s);
        s->guard.rejected++;
        s->dt = next < dt ? next : 0.5 * dt;
    }
}
