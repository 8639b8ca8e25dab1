/* integrate_implicit.c: linearly implicit (semi-implicit) Euler on the
 * contacts at a fixed dt: with q the cells' displacements and rotations
 * over the step, mu their mobilities and K = sum over contacts of k B^T B
 * the normal contact stiffness (k = dF/dh, B q the change of the pair's
 * overlap),
 *   (I + dt mu K) q = dt mu F(x0),
 * solved by conjugate gradients on the symmetric form
 * (I + dt mu^1/2 K mu^1/2) y = dt mu^1/2 F, q = mu^1/2 y, within the
 * confinement's tangent plane. First order, A-stable for the linearised
 * contacts, so dt is set by accuracy, not by the stiffest contact; noise
 * and everything but the contacts' normal stiffness stay explicit. Cost:
 * one force evaluation, which also records each contact's linearisation
 * (contact_report.h), and a few passes over the contacts per step. */
#include "integrator.h"
#include "sim.h"
#include "vec3.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CG_TOLERANCE 1e-8
#define CG_MAX_ITERATIONS 200

/* The contacts' linearisation and the solver's vectors. */
typedef struct {
    cl_jacobian jac;
    double *cg;
    size_t cg_cap;
} implicit_scratch;

static void implicit_release(void *p)
{
    implicit_scratch *k = p;
    free(k->jac.e);
    free(k->cg);
    free(k);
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
    for (size_t k = 0; k < m; k++) {
        double t = fabs(a[k] * b[k]);
        if (t > mx) mx = t;
    }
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
static void implicit_apply(const cl_jacobian *jac, size_t n, double dt, const double *mt,
                           const double *mr, const double *nrm, const double *p, double *out,
                           double *w, double *g, int64_t *acc)
{
    for (size_t i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) {
            w[6 * i + d] = mt[i] * p[6 * i + d];
            w[6 * i + 3 + d] = mr[i] * p[6 * i + 3 + d];
        }
    double mx = 0.0;
    for (size_t e = 0; e < jac->n; e++) {
        const cl_jac_entry *J = &jac->e[e];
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
    for (size_t e = 0; e < jac->n && sc > 0.0; e++) {
        const cl_jac_entry *J = &jac->e[e];
        double f[3] = {g[e] * J->N[0], g[e] * J->N[1], g[e] * J->N[2]}, t[3];
        int64_t *ai = acc + 6 * (size_t)J->i;
        cl_cross(J->ri, f, t);
        for (int d = 0; d < 3; d++) {
            ai[d] += (int64_t)llrint(f[d] * sc);
            ai[3 + d] += (int64_t)llrint(t[d] * sc);
        }
        if (J->j != CL_JAC_WALL) {
            int64_t *aj = acc + 6 * (size_t)J->j;
            cl_cross(J->rj, f, t);
            for (int d = 0; d < 3; d++) {
                aj[d] -= (int64_t)llrint(f[d] * sc);
                aj[3 + d] -= (int64_t)llrint(t[d] * sc);
            }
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

/* The solver's vectors over the cells (m = 6 n unknowns) and contacts. */
typedef struct {
    double *b, *y, *r, *p, *Ap, *W, *mt, *mr, *nrm, *g;
    int64_t *acc;
} cg_vectors;

static int reserve_vectors(implicit_scratch *k, size_t n, cg_vectors *v)
{
    const size_t m = 6 * n;
    /* the vectors above, then g per contact and acc (int64, the size of a double) */
    size_t need = 6 * m + 5 * n + k->jac.n + m;
    if (need > k->cg_cap) {
        double *p = realloc(k->cg, (need + need / 2) * sizeof *p);
        if (!p) return -1;
        k->cg = p;
        k->cg_cap = need + need / 2;
    }
    v->b = k->cg;
    v->y = v->b + m;
    v->r = v->y + m;
    v->p = v->r + m;
    v->Ap = v->p + m;
    v->W = v->Ap + m;
    v->mt = v->W + m;
    v->mr = v->mt + n;
    v->nrm = v->mr + n;
    v->g = v->nrm + 3 * n;
    v->acc = (int64_t *)(v->g + k->jac.n);
    return 0;
}

/* Per cell: the square roots of the mobilities, the confinement's normal,
 * and the right-hand side dt mu^1/2 F. */
static void implicit_setup(const cl_sim *s, double dt, cg_vectors *v)
{
    const cl_cells *c = &s->c;
    const int sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    const double inv_drag = 1.0 / s->drag;
    double *b = v->b, *mt = v->mt, *mr = v->mr;
    for (size_t i = 0; i < c->n; i++) {
        double l = c->l[i];
        mt[i] = sqrt(inv_drag / l);
        mr[i] = sqrt(12.0 * inv_drag / (l * l * l));
        double *nv = v->nrm + 3 * i;
        if (sphere) {
            cl_copy(c->x + 3 * i, nv);
            cl_scale(1.0 / cl_norm(nv), nv);
        } else {
            nv[0] = 0.0;
            nv[1] = 0.0;
            nv[2] = 1.0;
        }
        for (int d = 0; d < 3; d++) {
            b[6 * i + d] = dt * mt[i] * c->f[3 * i + d];
            b[6 * i + 3 + d] = dt * mr[i] * c->t[3 * i + d];
        }
    }
}

/* Conjugate gradients for y from the explicit step y = b; counts the
 * iterations and a solve that stopped short into the guards. */
static void implicit_solve(cl_sim *s, const cl_jacobian *jac, double dt, cg_vectors *v)
{
    const size_t n = s->c.n, m = 6 * n;
    double *b = v->b, *y = v->y, *r = v->r, *p = v->p, *Ap = v->Ap;
    memcpy(y, b, m * sizeof *y);
    implicit_apply(jac, n, dt, v->mt, v->mr, v->nrm, y, Ap, v->W, v->g, v->acc);
    for (size_t k = 0; k < m; k++) r[k] = b[k] - Ap[k];
    memcpy(p, r, m * sizeof *p);
    double rr = dot_n(r, r, m), bb = dot_n(b, b, m),
           limit = CG_TOLERANCE * CG_TOLERANCE * (bb > 0 ? bb : 1.0);
    int it = 0;
    while (rr > limit && it < CG_MAX_ITERATIONS) {
        implicit_apply(jac, n, dt, v->mt, v->mr, v->nrm, p, Ap, v->W, v->g, v->acc);
        double pAp = dot_n(p, Ap, m);
        if (!(pAp > 0.0))
            break; /* converged to rounding (or a broken state: the guards will say) */
        double alpha = rr / pAp;
        for (size_t k = 0; k < m; k++) {
            y[k] += alpha * p[k];
            r[k] -= alpha * Ap[k];
        }
        double rr1 = dot_n(r, r, m);
        for (size_t k = 0; k < m; k++) p[k] = r[k] + (rr1 / rr) * p[k];
        rr = rr1;
        it++;
    }
    s->guard.iterations += (uint64_t)it;
    if (rr > limit) s->guard.floored++;
}

/* The move q = mu^1/2 y, with v and w its mean velocities over dt. */
static void implicit_move(cl_sim *s, double dt, const cg_vectors *v)
{
    cl_cells *c = &s->c;
    const double *y = v->y, *mt = v->mt, *mr = v->mr;
    for (size_t i = 0; i < c->n; i++) {
        double *x = c->x + 3 * i, *u = c->u + 3 * i, *vel = c->v + 3 * i, *wv = c->w + 3 * i;
        for (int d = 0; d < 3; d++) {
            double dx = mt[i] * y[6 * i + d], dth = mr[i] * y[6 * i + 3 + d];
            vel[d] = dx / dt;
            wv[d] = dth / dt;
            x[d] += dx;
        }
        double du[3];
        cl_cross(wv, u, du);
        cl_axpy(u, dt, du, u);
        cl_scale(1.0 / cl_norm(u), u);
    }
}

static int implicit_step(cl_sim *s, double dt, cl_error *err)
{
    implicit_scratch *k = cl_integrator_scratch_get(s, sizeof *k, implicit_release);
    if (!k) return cl_fail(err, CL_ENOMEM, "out of memory for the integrator");
    cl_sim_evaluate_linearised(s, &k->jac);
    if (k->jac.failed) return cl_fail(err, CL_ENOMEM, "out of memory for the implicit step");
    cg_vectors v;
    if (reserve_vectors(k, s->c.n, &v) != 0)
        return cl_fail(err, CL_ENOMEM, "out of memory for the implicit step");
    implicit_setup(s, dt, &v);
    implicit_solve(s, &k->jac, dt, &v);
    implicit_move(s, dt, &v);
    return 0;
}

int cl_integrate_implicit(cl_sim *s, cl_error *err)
{
    int rc = implicit_step(s, s->dt, err);
    s->draw++;
    s->dt_next = s->dt;
    return rc;
}
