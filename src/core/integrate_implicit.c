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
#include "contact_operator.h"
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
 * in fixed point), and neither may this one's: the operator and the dot
 * products (contact_operator.c) sum in fixed point. */

/* The solver's vectors over the cells (m = 6 n unknowns), then the
 * operator's arrays. */
typedef struct {
    double *b, *y, *r, *p, *Ap;
    cl_contact_op op;
} cg_vectors;

static int reserve_vectors(implicit_scratch *k, size_t n, cg_vectors *v)
{
    const size_t m = 6 * n;
    size_t need = 5 * m + cl_contact_op_size(n, k->jac.n);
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
    cl_contact_op_place(&v->op, n, k->jac.n, v->Ap + m);
    return 0;
}

/* The operator's mobilities and normals, and the right-hand side
 * dt mu^1/2 F. */
static void implicit_setup(const cl_sim *s, double dt, cg_vectors *v)
{
    const cl_cells *c = &s->c;
    cl_contact_op_setup(&v->op, s, NULL);
    const double *mt = v->op.mt, *mr = v->op.mr;
    double *b = v->b;
    for (size_t i = 0; i < c->n; i++)
        for (int d = 0; d < 3; d++) {
            b[6 * i + d] = dt * mt[i] * c->f[3 * i + d];
            b[6 * i + 3 + d] = dt * mr[i] * c->t[3 * i + d];
        }
}

/* Conjugate gradients for y from the explicit step y = b; counts the
 * iterations and a solve that stopped short into the guards. */
static void implicit_solve(cl_sim *s, const cl_jacobian *jac, double dt, cg_vectors *v)
{
    const size_t n = s->c.n, m = 6 * n;
    double *b = v->b, *y = v->y, *r = v->r, *p = v->p, *Ap = v->Ap;
    memcpy(y, b, m * sizeof *y);
    cl_contact_op_apply(&v->op, jac, 1, dt, y, Ap);
    for (size_t k = 0; k < m; k++) r[k] = b[k] - Ap[k];
    memcpy(p, r, m * sizeof *p);
    double rr = cl_contact_op_dot(r, r, m), bb = cl_contact_op_dot(b, b, m),
           limit = CG_TOLERANCE * CG_TOLERANCE * (bb > 0 ? bb : 1.0);
    int it = 0;
    while (rr > limit && it < CG_MAX_ITERATIONS) {
        cl_contact_op_apply(&v->op, jac, 1, dt, p, Ap);
        double pAp = cl_contact_op_dot(p, Ap, m);
        if (!(pAp > 0.0))
            break; /* converged to rounding (or a broken state: the guards will say) */
        double alpha = rr / pAp;
        for (size_t k = 0; k < m; k++) {
            y[k] += alpha * p[k];
            r[k] -= alpha * Ap[k];
        }
        double rr1 = cl_contact_op_dot(r, r, m);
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
    const double *y = v->y, *mt = v->op.mt, *mr = v->op.mr;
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
