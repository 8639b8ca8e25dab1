/* contact_operator.c: the contacts' linearisation as an operator on the
 * cells' moves (contact_operator.h). */
#include "contact_operator.h"
#include "sim.h"
#include "vec3.h"
#include <math.h>
#include <string.h>

size_t cl_contact_op_size(size_t n, size_t m) { return 5 * n + 6 * n + m + 6 * n; }

void cl_contact_op_place(cl_contact_op *op, size_t n, size_t m, double *mem)
{
    op->n = n;
    op->mt = mem;
    op->mr = op->mt + n;
    op->nrm = op->mr + n;
    op->W = op->nrm + 3 * n;
    op->g = op->W + 6 * n;
    op->acc = (int64_t *)(op->g + m);
}

void cl_contact_op_setup(cl_contact_op *op, const cl_sim *s, const uint32_t *cells)
{
    const cl_cells *c = &s->c;
    const int sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    const double inv_drag = 1.0 / s->drag;
    for (size_t k = 0; k < op->n; k++) {
        size_t i = cells ? cells[k] : k;
        double l = c->l[i];
        op->mt[k] = sqrt(inv_drag / l);
        op->mr[k] = sqrt(12.0 * inv_drag / (l * l * l));
        double *nv = op->nrm + 3 * k;
        if (sphere) {
            cl_copy(c->x + 3 * i, nv);
            cl_scale(1.0 / cl_norm(nv), nv);
        } else {
            nv[0] = 0.0;
            nv[1] = 0.0;
            nv[2] = 1.0;
        }
    }
}

/* The scale 2^k at which terms up to maxabs, `terms` of them, sum in a
 * 64-bit integer: each term is rounded once, the integer sum is exact, and
 * the result is the same in any order (relative resolution ~ n 2^-62 of
 * the largest term); 0 when there is nothing to sum. */
static double fx_scale(double maxabs, size_t terms)
{
    if (!(maxabs > 0.0) || !isfinite(maxabs)) return 0.0;
    int e;
    frexp(maxabs * (double)(terms + 1), &e);
    return ldexp(1.0, 61 - e);
}

double cl_contact_op_dot(const double *a, const double *b, size_t m)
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

void cl_contact_op_project(const cl_contact_op *op, double *p)
{
    for (size_t i = 0; i < op->n; i++) {
        const double *nv = op->nrm + 3 * i;
        double *t = p + 6 * i, *r = p + 6 * i + 3;
        double tn = cl_dot(t, nv), rn = cl_dot(r, nv);
        for (int d = 0; d < 3; d++) {
            t[d] -= tn * nv[d];
            r[d] = rn * nv[d];
        }
    }
}

/* The contacts' contributions are computed per entry (g), then summed per
 * cell in fixed point. */
void cl_contact_op_apply(const cl_contact_op *op, const cl_jacobian *jac, int plus_identity,
                         double dt, const double *p, double *out)
{
    const size_t n = op->n;
    const double *mt = op->mt, *mr = op->mr, *nrm = op->nrm;
    double *w = op->W, *g = op->g;
    int64_t *acc = op->acc;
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
        if (plus_identity)
            for (int d = 0; d < 3; d++) {
                o[d] = p[6 * i + d] + dt * mt[i] * (o[d] - fn * nv[d]);
                o[3 + d] = p[6 * i + 3 + d] + dt * mr[i] * tn * nv[d];
            }
        else
            for (int d = 0; d < 3; d++) {
                o[d] = dt * mt[i] * (o[d] - fn * nv[d]);
                o[3 + d] = dt * mr[i] * tn * nv[d];
            }
    }
}
