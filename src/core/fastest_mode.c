/* fastest_mode.c: the contacts' fastest relaxation mode by Lanczos
 * iteration (fastest_mode.h). */
#include "fastest_mode.h"
#include "contact_operator.h"
#include "rng.h"
#include "sim.h"
#include "vec3.h"
#include <math.h>
#include <stdlib.h>

size_t cl_mode_max_cells = CL_MODE_MAX_CELLS;

/* A start value in (-1, 1] for component q (0..5) of the cell with this id:
 * a draw keyed by the id, not by the seed or the step, so the estimate is a
 * function of the state alone. */
static double start_value(uint64_t id, int q)
{
    cl_rng4 r = cl_philox(0, id, (uint64_t)(q / 4), CL_RNG_MODE_START);
    return 2.0 * cl_u01(r.v[q % 4]) - 1.0;
}

/* A cell's distance (squared) from the subset's centre, and its id: the
 * order the subset is chosen in. */
typedef struct {
    double d2;
    uint64_t id;
    uint32_t i;
} by_distance;

static int nearer(const void *pa, const void *pb)
{
    const by_distance *a = pa, *b = pb;
    if (a->d2 != b->d2) return a->d2 < b->d2 ? -1 : 1;
    return (a->id > b->id) - (a->id < b->id);
}

/* The cell nearest the centre of the bounding box of the cells' centres
 * (of equals, the lowest id): min and max do not depend on memory order. */
static size_t central_cell(const cl_cells *c)
{
    double lo[3], hi[3], mid[3], r[3];
    for (int d = 0; d < 3; d++) lo[d] = hi[d] = c->x[d];
    for (size_t i = 1; i < c->n; i++)
        for (int d = 0; d < 3; d++) {
            lo[d] = fmin(lo[d], c->x[3 * i + d]);
            hi[d] = fmax(hi[d], c->x[3 * i + d]);
        }
    for (int d = 0; d < 3; d++) mid[d] = 0.5 * (lo[d] + hi[d]);
    size_t best = 0;
    double best_d2 = INFINITY;
    for (size_t i = 0; i < c->n; i++) {
        cl_sub(c->x + 3 * i, mid, r);
        double d2 = cl_norm2(r);
        if (d2 < best_d2 || (d2 == best_d2 && c->id[i] < c->id[best])) {
            best = i;
            best_d2 = d2;
        }
    }
    return best;
}

int cl_fastest_mode_prepare(cl_mode_scratch *ms, const cl_sim *s)
{
    const cl_cells *c = &s->c;
    free(ms->index); /* an earlier subset not yet freed */
    free(ms->cells);
    ms->index = ms->cells = NULL;
    ms->jac.n = 0;
    ms->jac.failed = 0;
    ms->jac.subset = NULL;
    ms->nsub = c->n;
    ms->partial = 0;
    if (c->n <= cl_mode_max_cells) return 0;
    const size_t n = c->n, m = cl_mode_max_cells;
    by_distance *t = malloc(n * sizeof *t);
    ms->index = malloc(n * sizeof *ms->index);
    ms->cells = malloc(m * sizeof *ms->cells);
    if (!t || !ms->index || !ms->cells) {
        free(t);
        cl_mode_scratch_free(ms);
        ms->jac.failed = 1;
        return -1;
    }
    const double *x0 = c->x + 3 * central_cell(c);
    for (size_t i = 0; i < n; i++) {
        double r[3];
        cl_sub(c->x + 3 * i, x0, r);
        t[i] = (by_distance){cl_norm2(r), c->id[i], (uint32_t)i};
        ms->index[i] = CL_JAC_OUTSIDE;
    }
    qsort(t, n, sizeof *t, nearer);
    for (size_t k = 0; k < m; k++) {
        ms->cells[k] = t[k].i;
        ms->index[t[k].i] = (uint32_t)k;
    }
    free(t);
    ms->nsub = m;
    ms->partial = 1;
    ms->jac.subset = ms->index;
    return 0;
}

/* Eigenvalues of the tridiagonal matrix below x (the Sturm count). */
static int below(const double *a, const double *b, int k, double x)
{
    int count = 0;
    double q = 1.0;
    for (int i = 0; i < k; i++) {
        double off = i > 0 ? b[i - 1] * b[i - 1] / q : 0.0;
        q = a[i] - x - off;
        if (q == 0.0) q = -1e-300; /* x is an eigenvalue of the leading block: count it */
        if (q < 0.0) count++;
    }
    return count;
}

double cl_tridiagonal_max(const double *a, const double *b, int k)
{
    if (k <= 0) return 0.0;
    double lo = INFINITY, hi = -INFINITY; /* Gershgorin's interval */
    for (int i = 0; i < k; i++) {
        double r = (i > 0 ? fabs(b[i - 1]) : 0.0) + (i + 1 < k ? fabs(b[i]) : 0.0);
        if (a[i] - r < lo) lo = a[i] - r;
        if (a[i] + r > hi) hi = a[i] + r;
    }
    for (int it = 0; it < 200 && hi - lo > 1e-13 * fmax(fabs(lo), fabs(hi)); it++) {
        double mid = 0.5 * (lo + hi);
        if (below(a, b, k, mid) == k) hi = mid; /* every eigenvalue below mid */
        else lo = mid;
    }
    return hi;
}

double cl_fastest_mode_rate(cl_mode_scratch *ms, const cl_sim *s, const cl_jacobian *jac)
{
    const size_t n = ms->nsub, m = 6 * n;
    const uint32_t *cells = jac->subset ? ms->cells : NULL;
    if (n == 0 || jac->n == 0) return 0.0;
    size_t need = 3 * m + cl_contact_op_size(n, jac->n);
    if (need > ms->cap) {
        double *p = realloc(ms->mem, need * sizeof *p);
        if (!p) return -1.0;
        ms->mem = p;
        ms->cap = need;
    }
    double *prev = ms->mem, *v = prev + m, *w = v + m;
    cl_contact_op op;
    cl_contact_op_place(&op, n, jac->n, w + m);
    cl_contact_op_setup(&op, s, cells);
    for (size_t i = 0; i < n; i++)
        for (int q = 0; q < 6; q++) {
            v[6 * i + q] = start_value(s->c.id[cells ? cells[i] : i], q);
            prev[6 * i + q] = 0.0;
        }
    cl_contact_op_project(&op, v);
    double norm = sqrt(cl_contact_op_dot(v, v, m));
    if (!(norm > 0.0)) return 0.0;
    for (size_t k = 0; k < m; k++) v[k] /= norm;
    double alpha[CL_MODE_LANCZOS_STEPS], beta[CL_MODE_LANCZOS_STEPS];
    double beta_prev = 0.0;
    int steps = 0;
    while (steps < CL_MODE_LANCZOS_STEPS) {
        cl_contact_op_apply(&op, jac, 0, 1.0, v, w); /* w = A v */
        double a = cl_contact_op_dot(w, v, m);
        if (!isfinite(a)) return INFINITY;
        alpha[steps++] = a;
        for (size_t k = 0; k < m; k++) w[k] -= a * v[k] + beta_prev * prev[k];
        double b = sqrt(cl_contact_op_dot(w, w, m));
        if (!(b > 1e-12 * fabs(a))) break; /* an invariant subspace: its values are exact */
        beta[steps - 1] = b;
        for (size_t k = 0; k < m; k++) {
            prev[k] = v[k];
            v[k] = w[k] / b;
        }
        beta_prev = b;
    }
    return cl_tridiagonal_max(alpha, beta, steps);
}

void cl_mode_scratch_free(cl_mode_scratch *ms)
{
    free(ms->jac.e);
    free(ms->mem);
    free(ms->index);
    free(ms->cells);
    ms->index = ms->cells = NULL;
    ms->jac.subset = NULL;
    ms->jac.e = NULL;
    ms->jac.cap = 0; /* jac.n stays: the guard's message counts the contacts */
    ms->mem = NULL;
    ms->cap = 0;
}
