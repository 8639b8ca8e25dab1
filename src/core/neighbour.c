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
    free(nl->nbr); free(nl->tip0); free(nl->pair_i); free(nl->inc_start); free(nl->inc);
    free(nl->bin_of); free(nl->bin_order); free(nl->bin_start);
    memset(nl, 0, sizeof *nl);
}

static int reserve_cells(cl_nlist *nl, size_t n)
{
    if (n <= nl->cap_cells) return 0;
    size_t cap = n + n / 2 + 64;
    void *a = realloc(nl->inc_start, (cap + 1) * sizeof *nl->inc_start);
    if (!a) return -1;
    nl->inc_start = a;
    if (!(a = realloc(nl->tip0, 6 * cap * sizeof *nl->tip0))) return -1;
    nl->tip0 = a;
    if (!(a = realloc(nl->bin_of, cap * sizeof *nl->bin_of))) return -1;
    nl->bin_of = a;
    if (!(a = realloc(nl->bin_order, cap * sizeof *nl->bin_order))) return -1;
    nl->bin_order = a;
    nl->cap_cells = cap;
    return 0;
}

/* Pairs are stored lower id first, so a pair's force is computed the same
 * way whatever the cells' places in memory. */
static int push_pair(cl_nlist *nl, const cl_cells *c, uint32_t i, uint32_t j)
{
    if (c->id[i] > c->id[j]) { uint32_t t = i; i = j; j = t; }
    if (nl->nnbr == nl->cap_nbr) {
        size_t cap = nl->cap_nbr ? 2 * nl->cap_nbr : 1024;
        void *a = realloc(nl->nbr, cap * sizeof *nl->nbr);
        if (!a) return -1;
        nl->nbr = a;
        if (!(a = realloc(nl->pair_i, cap * sizeof *nl->pair_i))) return -1;
        nl->pair_i = a;
        nl->cap_nbr = cap;
    }
    nl->pair_i[nl->nnbr] = i;
    nl->nbr[nl->nnbr++] = j;
    return 0;
}

static inline uint64_t partner_id(const cl_nlist *nl, const cl_cells *c, uint32_t e)
{
    uint32_t p = e >> 1;
    return c->id[(e & 1) ? nl->pair_i[p] : nl->nbr[p]];
}

/* Every cell's incident pairs, sorted by partner id (insertion sort: the
 * lists are short). */
static int build_incidence(cl_nlist *nl, const cl_cells *c)
{
    size_t n = c->n;
    if (2 * nl->nnbr > nl->cap_inc) {
        size_t cap = 2 * nl->nnbr + 1024;
        void *a = realloc(nl->inc, cap * sizeof *nl->inc);
        if (!a) return -1;
        nl->inc = a;
        nl->cap_inc = cap;
    }
    uint32_t *st = nl->inc_start;
    memset(st, 0, (n + 1) * sizeof *st);
    for (size_t p = 0; p < nl->nnbr; p++) { st[nl->pair_i[p] + 1]++; st[nl->nbr[p] + 1]++; }
    for (size_t i = 0; i < n; i++) st[i + 1] += st[i];
    uint32_t *fill = malloc((n ? n : 1) * sizeof *fill);
    if (!fill) return -1;
    memcpy(fill, st, n * sizeof *fill);
    for (size_t p = 0; p < nl->nnbr; p++) {
        nl->inc[fill[nl->pair_i[p]]++] = (uint32_t)(p << 1);
        nl->inc[fill[nl->nbr[p]]++] = (uint32_t)(p << 1) | 1u;
    }
    free(fill);
    for (size_t i = 0; i < n; i++) {
        uint32_t *a = nl->inc + st[i];
        size_t m = st[i + 1] - st[i];
        for (size_t k = 1; k < m; k++) {
            uint32_t v = a[k];
            uint64_t key = partner_id(nl, c, v);
            size_t q = k;
            while (q > 0 && partner_id(nl, c, a[q - 1]) > key) { a[q] = a[q - 1]; q--; }
            a[q] = v;
        }
    }
    return 0;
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
    nl->nnbr = 0;
    nl->builds++;
    if (n == 0) { nl->inc_start[0] = 0; return 0; }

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
                        if (cl_segment_within(xi, ui, 0.5 * c->l[i], xj, c->u + 3 * j, 0.5 * c->l[j], cut, &cp) && push_pair(nl, c, (uint32_t)i, j) != 0)
                            return -1;
                    }
                }
            }
        }
    }
    return build_incidence(nl, c);
}

int cl_nlist_stale(const cl_nlist *nl, const cl_cells *c)
{
    double lim2 = 0.25 * nl->skin * nl->skin;
    for (size_t i = 0; i < c->n; i++) {
        const double *x = c->x + 3 * i, *u = c->u + 3 * i, *tp = nl->tip0 + 6 * i;
        double h = 0.5 * c->l[i], a[3], b[3];
        for (int d = 0; d < 3; d++) {
            a[d] = x[d] + h * u[d] - tp[d];
            b[d] = x[d] - h * u[d] - tp[3 + d];
        }
        if (cl_norm2(a) > lim2 || cl_norm2(b) > lim2) return 1;
    }
    return 0;
}
