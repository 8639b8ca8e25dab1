#include "threads.h"
#include "neighbour.h"
#include "segment.h"
#include "vec3.h"
#include <stdlib.h>
#include <string.h>

void cl_nlist_init(cl_nlist *nl, double d0, double skin, int dim3, int periodic_y, double period_y)
{
    memset(nl, 0, sizeof *nl);
    nl->d0 = d0;
    nl->skin = skin;
    nl->dim3 = dim3;
    nl->periodic_y = periodic_y;
    nl->period_y = period_y;
}

void cl_nlist_free(cl_nlist *nl)
{
    free(nl->pair_i); free(nl->pair_j); free(nl->next_i); free(nl->next_j); free(nl->head); free(nl->tip0);
    free(nl->bin_of); free(nl->bin_order); free(nl->bin_start);
    memset(nl, 0, sizeof *nl);
}

static int reserve_cells(cl_nlist *nl, size_t n)
{
    if (n <= nl->cap_cells) return 0;
    size_t cap = n + n / 2 + 64;
    void *a = realloc(nl->head, (cap + 1) * sizeof *nl->head);
    if (!a) return -1;
    nl->head = a;
    if (!(a = realloc(nl->tip0, 6 * cap * sizeof *nl->tip0))) return -1;
    nl->tip0 = a;
    if (!(a = realloc(nl->bin_of, cap * sizeof *nl->bin_of))) return -1;
    nl->bin_of = a;
    if (!(a = realloc(nl->bin_order, cap * sizeof *nl->bin_order))) return -1;
    nl->bin_order = a;
    nl->cap_cells = cap;
    return 0;
}

static int push_pair(cl_nlist *nl, uint32_t i, uint32_t j)
{
    if (nl->npairs == nl->cap_pairs) {
        size_t cap = nl->cap_pairs ? 2 * nl->cap_pairs : 1024;
        void *a;
        if (!(a = realloc(nl->pair_i, cap * sizeof *nl->pair_i))) return -1;
        nl->pair_i = a;
        if (!(a = realloc(nl->pair_j, cap * sizeof *nl->pair_j))) return -1;
        nl->pair_j = a;
        if (!(a = realloc(nl->next_i, cap * sizeof *nl->next_i))) return -1;
        nl->next_i = a;
        if (!(a = realloc(nl->next_j, cap * sizeof *nl->next_j))) return -1;
        nl->next_j = a;
        nl->cap_pairs = cap;
    }
    size_t p = nl->npairs++;
    nl->pair_i[p] = i;
    nl->pair_j[p] = j;
    nl->next_i[p] = nl->head[i];
    nl->head[i] = (uint32_t)p;
    nl->next_j[p] = nl->head[j];
    nl->head[j] = (uint32_t)p;
    return 0;
}

/* The next pair after p in cell c's adjacency list. */
static inline uint32_t next_of(const cl_nlist *nl, uint32_t p, uint32_t c) { return (nl->pair_i[p] & ~CL_NL_DEAD) == c ? nl->next_i[p] : nl->next_j[p]; }

/* True when the backbones of cells a and b are within d0 + skin now. */
static int within_reach(const cl_nlist *nl, const cl_cells *c, uint32_t a, uint32_t b)
{
    const double cut = nl->d0 + nl->skin, *xa = c->x + 3 * a;
    double r[3], xb[3];
    cl_sub(xa, c->x + 3 * b, r);
    if (nl->periodic_y) r[1] = cl_min_image(r[1], nl->period_y);
    double lim = 0.5 * (c->l[a] + c->l[b]) + cut;
    if (cl_norm2(r) > lim * lim) return 0;
    cl_sub(xa, r, xb);
    cl_closest cp;
    return cl_segment_within(xa, c->u + 3 * a, 0.5 * c->l[a], xb, c->u + 3 * b, 0.5 * c->l[b], cut, &cp);
}

static inline long bin_coord(double v, double lo, double size, long nb)
{
    long k = (long)floor((v - lo) / size);
    if (k < 0) k = 0;
    if (k >= nb) k = nb - 1;
    return k;
}

int cl_nlist_build(cl_nlist *nl, const cl_cells *c)
{
    size_t n = c->n;
    if (reserve_cells(nl, n) != 0) return -1;
    nl->builds++;
    for (size_t i = 0; i < n; i++) nl->head[i] = CL_NL_END;
    nl->npairs = 0;
    if (n == 0) return 0;

    double lmax = 0.0, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < n; i++) {
        if (c->l[i] > lmax) lmax = c->l[i];
        for (int d = 0; d < 3; d++) {
            double v = c->x[3 * i + d];
            if (v < lo[d]) lo[d] = v;
            if (v > hi[d]) hi[d] = v;
        }
        const double *x = c->x + 3 * i, *u = c->u + 3 * i;
        double h = 0.5 * c->l[i];
        double *tp = nl->tip0 + 6 * i;
        cl_axpy(x, h, u, tp);
        cl_axpy(x, -h, u, tp + 3);
    }
    double reach = lmax + nl->d0 + nl->skin; /* centre distance beyond which no pair can be listed */
    double size = reach;
    int ndim = nl->dim3 ? 3 : 2;
    long nb[3] = {1, 1, 1};
    if (nl->periodic_y) { lo[1] = -0.5 * nl->period_y; hi[1] = 0.5 * nl->period_y; }
    /* keep the bin count O(n) even for a sparse colony */
    for (;;) {
        double total = 1.0;
        for (int d = 0; d < ndim; d++) {
            nb[d] = (long)floor((hi[d] - lo[d]) / size);
            if (nb[d] < 1) nb[d] = 1;
            total *= (double)nb[d];
        }
        if (total <= 4.0 * (double)n + 64.0) break;
        size *= 1.5;
    }
    double bsize[3];
    for (int d = 0; d < 3; d++) bsize[d] = nb[d] > 1 ? (hi[d] - lo[d]) / (double)nb[d] : INFINITY;
    if (nl->periodic_y) bsize[1] = nl->period_y / (double)nb[1];
    size_t nbins = (size_t)(nb[0] * nb[1] * nb[2]);
    if (nbins + 1 > nl->cap_bins) {
        void *a = realloc(nl->bin_start, (nbins + 1) * sizeof *nl->bin_start);
        if (!a) return -1;
        nl->bin_start = a;
        nl->cap_bins = nbins + 1;
    }
    memset(nl->bin_start, 0, (nbins + 1) * sizeof *nl->bin_start);
    for (size_t i = 0; i < n; i++) {
        long k[3] = {0, 0, 0};
        for (int d = 0; d < ndim; d++) k[d] = nb[d] > 1 ? bin_coord(c->x[3 * i + d], lo[d], bsize[d], nb[d]) : 0;
        uint32_t b = (uint32_t)((k[2] * nb[1] + k[1]) * nb[0] + k[0]);
        nl->bin_of[i] = b;
        nl->bin_start[b + 1]++;
    }
    for (size_t b = 0; b < nbins; b++) nl->bin_start[b + 1] += nl->bin_start[b];
    /* counting sort, stable in index order */
    {
        uint32_t *fill = malloc(nbins * sizeof *fill);
        if (!fill) return -1;
        memcpy(fill, nl->bin_start, nbins * sizeof *fill);
        for (size_t i = 0; i < n; i++) nl->bin_order[fill[nl->bin_of[i]]++] = (uint32_t)i;
        free(fill);
    }
    /* the distinct bin offsets to visit in each direction */
    long off[3][3];
    int noff[3];
    for (int d = 0; d < 3; d++) {
        if (nb[d] == 1) { off[d][0] = 0; noff[d] = 1; }
        else if (nb[d] == 2 && d == 1 && nl->periodic_y) { off[d][0] = 0; off[d][1] = 1; noff[d] = 2; }
        else { off[d][0] = -1; off[d][1] = 0; off[d][2] = 1; noff[d] = 3; }
    }
    double cut = nl->d0 + nl->skin;
    for (size_t i = 0; i < n; i++) {
        uint32_t b = nl->bin_of[i];
        long k0 = b % nb[0], k1 = (b / nb[0]) % nb[1], k2 = b / (nb[0] * nb[1]);
        const double *xi = c->x + 3 * i, *ui = c->u + 3 * i;
        for (int a2 = 0; a2 < noff[2]; a2++) {
            long q2 = k2 + off[2][a2];
            if (q2 < 0 || q2 >= nb[2]) continue;
            for (int a1 = 0; a1 < noff[1]; a1++) {
                long q1 = k1 + off[1][a1];
                if (nl->periodic_y) q1 = ((q1 % nb[1]) + nb[1]) % nb[1];
                else if (q1 < 0 || q1 >= nb[1]) continue;
                for (int a0 = 0; a0 < noff[0]; a0++) {
                    long q0 = k0 + off[0][a0];
                    if (q0 < 0 || q0 >= nb[0]) continue;
                    size_t q = (size_t)((q2 * nb[1] + q1) * nb[0] + q0);
                    for (uint32_t m = nl->bin_start[q]; m < nl->bin_start[q + 1]; m++) {
                        uint32_t j = nl->bin_order[m];
                        if (j <= i) continue;
                        double r[3], xj[3];
                        cl_sub(xi, c->x + 3 * j, r);
                        if (nl->periodic_y) r[1] = cl_min_image(r[1], nl->period_y);
                        double lim = 0.5 * (c->l[i] + c->l[j]) + cut;
                        if (cl_norm2(r) > lim * lim) continue;
                        cl_sub(xi, r, xj);
                        cl_closest cp;
                        if (cl_segment_within(xi, ui, 0.5 * c->l[i], xj, c->u + 3 * j, 0.5 * c->l[j], cut, &cp) && push_pair(nl, (uint32_t)i, j) != 0)
                            return -1;
                    }
                }
            }
        }
    }
    return 0;
}

static inline int tip_moved(const cl_nlist *nl, const cl_cells *c, size_t i, double lim2)
{
    const double *x = c->x + 3 * i, *u = c->u + 3 * i, *tp = nl->tip0 + 6 * i;
    double h = 0.5 * c->l[i], a[3], b[3];
    for (int d = 0; d < 3; d++) {
        a[d] = x[d] + h * u[d] - tp[d];
        b[d] = x[d] - h * u[d] - tp[3 + d];
    }
    return cl_norm2(a) > lim2 || cl_norm2(b) > lim2;
}

int cl_nlist_stale(const cl_nlist *nl, const cl_cells *c)
{
    double lim2 = 0.25 * nl->skin * nl->skin;
    const int nt = cl_threads_for(c->n);
    if (nt == 1) {
        for (size_t i = 0; i < c->n; i++)
            if (tip_moved(nl, c, i, lim2)) return 1;
        return 0;
    }
    int stale = 0;
#pragma omp parallel for num_threads(nt) schedule(static) reduction(| : stale)
    for (size_t i = 0; i < c->n; i++) stale |= tip_moved(nl, c, i, lim2);
    return stale;
}

int cl_nlist_divided(cl_nlist *nl, const cl_cells *c, size_t i, size_t m, double h)
{
    if (reserve_cells(nl, c->n) != 0) return -1;
    double *ti = nl->tip0 + 6 * i, *tm = nl->tip0 + 6 * m;
    double plus[3], minus[3];
    for (int d = 0; d < 3; d++) { plus[d] = ti[d]; minus[d] = ti[3 + d]; }
    /* points of the mother's reference backbone at the daughters' inner ends */
    double fa = h > 0 ? (h - 0.5 * nl->d0) / (2.0 * h) : 0.5, fb = h > 0 ? (h + 0.5 * nl->d0) / (2.0 * h) : 0.5;
    for (int d = 0; d < 3; d++) {
        ti[3 + d] = plus[d] + fa * (minus[d] - plus[d]);
        tm[d] = plus[d] + fb * (minus[d] - plus[d]);
        tm[3 + d] = minus[d];
    }
    nl->head[m] = CL_NL_END;
    uint32_t ci = (uint32_t)i, cm = (uint32_t)m;
    /* each daughter keeps those of her mother's partners that are within
     * d0 + skin of her now: as at a build, no other can reach her before the
     * list goes stale. The first keeps the mother's pairs (the others die),
     * the second gets copies. */
    for (uint32_t p = nl->head[ci]; p != CL_NL_END; p = next_of(nl, p, ci)) {
        if (nl->pair_i[p] & CL_NL_DEAD) continue;
        uint32_t j = nl->pair_i[p] == ci ? nl->pair_j[p] : nl->pair_i[p];
        if (within_reach(nl, c, cm, j) && push_pair(nl, cm, j) != 0) return -1;
        if (!within_reach(nl, c, ci, j)) { nl->pair_i[p] |= CL_NL_DEAD; nl->pair_j[p] |= CL_NL_DEAD; }
    }
    if (push_pair(nl, ci, cm) != 0) return -1;
    nl->patches++;
    return 0;
}
