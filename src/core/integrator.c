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
 * implicit linearly implicit (semi-implicit) Euler on the contacts: with q the
 *          cells' displacements and rotations over the step, mu their
 *          mobilities and K = sum over contacts of k B^T B the normal contact
 *          stiffness (k = dF/dh, B q the change of the pair's overlap),
 *            (I + dt mu K) q = dt mu F(x0),
 *          solved by conjugate gradients on the symmetric form
 *          (I + dt mu^1/2 K mu^1/2) y = dt mu^1/2 F, q = mu^1/2 y, within the
 *          confinement's tangent plane. First order, A-stable for the
 *          linearised contacts, so dt is set by accuracy, not by the stiffest
 *          contact; noise and everything but the contacts' normal stiffness
 *          stay explicit. Cost: one force evaluation and a few passes over
 *          the contacts per step.
 *
 * Both explicit schemes are stable for dt * rate < 2 on a single contact
 * (the real-axis stability interval of Euler and of Heun). Each stage's
 * axis is renormalised, so |u| = 1 holds to rounding in every scheme.
 * Random draws are keyed by s->draw, the attempt: both Heun stages see the
 * same noise force (the Stratonovich-Heun form for additive noise), and a
 * repeated adaptive step draws afresh. */
#include "threads.h"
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
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(i, c->n, {
        double l = c->l[i];
        double mob = inv_drag / l, rmob = 12.0 * inv_drag / (l * l * l);
        for (int d = 0; d < 3; d++) {
            c->v[3 * i + d] = mob * c->f[3 * i + d];
            c->w[3 * i + d] = rmob * c->t[3 * i + d];
        }
    });
}

static void euler_move(cl_sim *s, double dt)
{
    cl_cells *c = &s->c;
    velocities(s);
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(i, c->n, {
        double *x = c->x + 3 * i, *u = c->u + 3 * i;
        const double *v = c->v + 3 * i, *w = c->w + 3 * i;
        for (int d = 0; d < 3; d++) x[d] += dt * v[d];
        double du[3];
        cl_cross(w, u, du);
        cl_axpy(u, dt, du, u);
        cl_scale(1.0 / cl_norm(u), u);
    });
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

/* Order-independent sums for the implicit step. The neighbour list's pair
 * order and the cells' memory order change with rebuilds, spatial sorts and
 * resumes; the other schemes' results do not depend on them (contact.c sums
 * in fixed point), and neither may this one's. So every sum here is taken in
 * 64-bit fixed point at a scale fitted to its largest term: each term is
 * rounded once, the integer sum is exact, and the result is the same in any
 * order (relative resolution ~ n 2^-62 of the largest term). */
static double fx_scale(double maxabs, size_t terms)
{
    if (!(maxabs > 0.0) || !isfinite(maxabs)) return 0.0;
    int e;
    frexp(maxabs * (double)(terms + 1), &e);
    return ldexp(1.0, 61 - e);
}

static double dot_n(const double *a, const double *b, size_t m)
{
    double mx = 0.0;
    for (size_t k = 0; k < m; k++) { double t = fabs(a[k] * b[k]); if (t > mx) mx = t; }
    double sc = fx_scale(mx, m);
    if (sc == 0.0) return mx == 0.0 ? 0.0 : NAN;
    int64_t acc = 0;
    for (size_t k = 0; k < m; k++) acc += (int64_t)llrint(a[k] * b[k] * sc);
    return (double)acc / sc;
}

/* y = A p for the implicit step: p + dt D P K D p, D = mu^1/2 per cell
 * (translation mt, rotation mr), P the confinement's projection. The
 * contacts' contributions are computed per entry (g), then summed per cell
 * in fixed point. */
static void implicit_apply(const cl_sim *s, double dt, const double *mt, const double *mr, const double *nrm, const double *p, double *out, double *w,
                           double *g, int64_t *acc)
{
    const size_t n = s->c.n;
    for (size_t i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) { w[6 * i + d] = mt[i] * p[6 * i + d]; w[6 * i + 3 + d] = mr[i] * p[6 * i + 3 + d]; }
    double mx = 0.0;
    for (size_t e = 0; e < s->njac; e++) {
        const cl_jac_entry *J = &s->jac[e];
        const double *wi = w + 6 * (size_t)J->i;
        double ci[3], rel[3];
        cl_cross(wi + 3, J->ri, ci);
        for (int d = 0; d < 3; d++) rel[d] = wi[d] + ci[d];
        if (J->j != CL_JAC_WALL) {
            const double *wj = w + 6 * (size_t)J->j;
            double cj[3];
            cl_cross(wj + 3, J->rj, cj);
            for (int d = 0; d < 3; d++) rel[d] -= wj[d] + cj[d];
        }
        g[e] = J->k * cl_dot(J->N, rel);
        /* |force| = |g|, |torque| <= |g| |r| */
        double lever = 1.0 + fmax(cl_norm(J->ri), cl_norm(J->rj));
        if (fabs(g[e]) * lever > mx) mx = fabs(g[e]) * lever;
    }
    double sc = fx_scale(mx, 64); /* a cell has far fewer than 64 contacts */
    memset(acc, 0, 6 * n * sizeof *acc);
    for (size_t e = 0; e < s->njac && sc > 0.0; e++) {
        const cl_jac_entry *J = &s->jac[e];
        double f[3] = {g[e] * J->N[0], g[e] * J->N[1], g[e] * J->N[2]}, t[3];
        int64_t *ai = acc + 6 * (size_t)J->i;
        cl_cross(J->ri, f, t);
        for (int d = 0; d < 3; d++) { ai[d] += (int64_t)llrint(f[d] * sc); ai[3 + d] += (int64_t)llrint(t[d] * sc); }
        if (J->j != CL_JAC_WALL) {
            int64_t *aj = acc + 6 * (size_t)J->j;
            cl_cross(J->rj, f, t);
            for (int d = 0; d < 3; d++) { aj[d] -= (int64_t)llrint(f[d] * sc); aj[3 + d] -= (int64_t)llrint(t[d] * sc); }
        }
    }
    for (size_t i = 0; i < n; i++) {
        double *o = out + 6 * i;
        for (int q = 0; q < 6; q++) o[q] = sc > 0.0 ? (double)acc[6 * i + q] / sc : 0.0;
        const double *nv = nrm + 3 * i;
        double fn = cl_dot(o, nv), tn = cl_dot(o + 3, nv);
        for (int d = 0; d < 3; d++) {
            o[d] = p[6 * i + d] + dt * mt[i] * (o[d] - fn * nv[d]);
            o[3 + d] = p[6 * i + 3 + d] + dt * mr[i] * tn * nv[d];
        }
    }
}

#define CG_TOLERANCE 1e-8
#define CG_MAX_ITERATIONS 200

static int implicit_move(cl_sim *s, double dt, cl_error *err)
{
    cl_cells *c = &s->c;
    const size_t n = c->n, m = 6 * n;
    s->njac = 0;
    s->jac_failed = 0;
    s->jac_on = 1;
    cl_sim_evaluate_forces(s);
    s->jac_on = 0;
    if (s->jac_failed) return cl_fail(err, CL_ENOMEM, "out of memory for the implicit step");
    size_t need = 6 * m + 5 * n + s->njac + m; /* ..., g per contact, acc (int64, same size as double) */
    if (need > s->cg_cap) {
        double *p = realloc(s->cg, (need + need / 2) * sizeof *p);
        if (!p) return cl_fail(err, CL_ENOMEM, "out of memory for the implicit step");
        s->cg = p;
        s->cg_cap = need + need / 2;
    }
    double *b = s->cg, *y = b + m, *r = y + m, *p = r + m, *Ap = p + m, *W = Ap + m, *mt = W + m, *mr = mt + n, *nrm = mr + n, *g = nrm + 3 * n;
    int64_t *acc = (int64_t *)(g + s->njac);
    const int sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    const double inv_drag = 1.0 / s->drag;
    for (size_t i = 0; i < n; i++) {
        double l = c->l[i];
        mt[i] = sqrt(inv_drag / l);
        mr[i] = sqrt(12.0 * inv_drag / (l * l * l));
        double *nv = nrm + 3 * i;
        if (sphere) {
            cl_copy(c->x + 3 * i, nv);
            cl_scale(1.0 / cl_norm(nv), nv);
        } else {
            nv[0] = 0.0; nv[1] = 0.0; nv[2] = 1.0;
        }
        for (int d = 0; d < 3; d++) { b[6 * i + d] = dt * mt[i] * c->f[3 * i + d]; b[6 * i + 3 + d] = dt * mr[i] * c->t[3 * i + d]; }
    }
    /* conjugate gradients from the explicit step */
    memcpy(y, b, m * sizeof *y);
    implicit_apply(s, dt, mt, mr, nrm, y, Ap, W, g, acc);
    for (size_t k = 0; k < m; k++) r[k] = b[k] - Ap[k];
    memcpy(p, r, m * sizeof *p);
    double rr = dot_n(r, r, m), bb = dot_n(b, b, m), limit = CG_TOLERANCE * CG_TOLERANCE * (bb > 0 ? bb : 1.0);
    int it = 0;
    while (rr > limit && it < CG_MAX_ITERATIONS) {
        implicit_apply(s, dt, mt, mr, nrm, p, Ap, W, g, acc);
        double pAp = dot_n(p, Ap, m);
        if (!(pAp > 0.0)) break; /* converged to rounding (or a broken state: the guards will say) */
        double alpha = rr / pAp;
        for (size_t k = 0; k < m; k++) { y[k] += alpha * p[k]; r[k] -= alpha * Ap[k]; }
        double rr1 = dot_n(r, r, m);
        for (size_t k = 0; k < m; k++) p[k] = r[k] + (rr1 / rr) * p[k];
        rr = rr1;
        it++;
    }
    s->guard.iterations += (uint64_t)it;
    if (rr > limit) s->guard.floored++;
    for (size_t i = 0; i < n; i++) {
        double *x = c->x + 3 * i, *u = c->u + 3 * i, *v = c->v + 3 * i, *wv = c->w + 3 * i;
        for (int d = 0; d < 3; d++) {
            double dx = mt[i] * y[6 * i + d], dth = mr[i] * y[6 * i + 3 + d];
            v[d] = dx / dt;
            wv[d] = dth / dt;
            x[d] += dx;
        }
        double du[3];
        cl_cross(wv, u, du);
        cl_axpy(u, dt, du, u);
        cl_scale(1.0 / cl_norm(u), u);
    }
    return 0;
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
    if (method == CL_INTEGRATOR_IMPLICIT) {
        int rc = implicit_move(s, s->dt, err);
        s->draw++;
        s->dt_next = s->dt;
        return rc;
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
