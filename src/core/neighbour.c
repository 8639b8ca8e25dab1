/* neighbour.c: the Verlet list of neighbour.h. A build or a compaction lists
 * pairs by their lower cell, and bins keep their cells in index order. A
 * refresh on threads (64 movers or more, at most CL_NL_FOUND_MAX threads,
 * each finding into its own buffer) lists the same pairs as one thread, in
 * another order. Out of memory a call returns -1, and the list is unusable
 * until cl_nlist_build succeeds. */
#include "threads.h"
#include "fastmath.h"
#include "lanes.h"
#include "neighbour.h"
#include "segment.h"
#include "vec3.h"
#include <stdlib.h>
#include <string.h>

/* Refreshing more than this share of the colony's cells at once (1/8) costs
 * more than building the whole list. */
#define LOCAL_SHARE 8
/* The list squeezes out its dead pairs once they pass 1/DEAD_SHARE of its slots. */
#define DEAD_SHARE 4
/* The bins allow references this much longer than the longest at a build,
 * so that growth does not force a build as soon as one cell outgrows it. */
#define LENGTH_HEADROOM 1.05
/* Each level of the skin is this much wider than the one below; there are
 * SKIN_LEVELS above the scene's (1.25^6 = 3.8 times it). */
#define SKIN_STEP 1.25
#define SKIN_LEVELS 6
/* Below this many cells the skin is not widened: a small colony's upkeep is
 * cheap in absolute terms, and its few pairs make the ratio jumpy (a build
 * of n cells makes n^2/2 tests while the list holds about n pairs). */
#define SKIN_WIDEN_MIN_CELLS 1024

void cl_nlist_init(cl_nlist *nl, double d0, double skin, int dim3, int periodic_y, double period_y)
{
    memset(nl, 0, sizeof *nl);
    nl->d0 = d0;
    nl->skin = nl->skin_min = skin;
    nl->skin_levels = SKIN_LEVELS;
    nl->dim3 = dim3;
    nl->periodic_y = periodic_y;
    nl->period_y = period_y;
    nl->local = 1;
}

void cl_nlist_free(cl_nlist *nl)
{
    free(nl->pair_i);
    free(nl->pair_j);
    free(nl->next_i);
    free(nl->next_j);
    free(nl->head);
    free(nl->chunk_live);
    free(nl->tip0);
    free(nl->xr);
    free(nl->ur);
    free(nl->hr);
    free(nl->bin_head);
    free(nl->bin_next);
    free(nl->bin_prev);
    free(nl->bin_of);
    free(nl->bin_order);
    free(nl->movers);
    free(nl->moved);
    for (int t = 0; t < CL_NL_FOUND_MAX; t++) free(nl->found[t].ij);
    memset(nl, 0, sizeof *nl);
}

/* p = realloc(p, count elements), or -1 leaving p as it was */
#define GROW(p, count) ((grown = realloc((p), (count) * sizeof *(p))) ? ((p) = grown, 0) : -1)

static int reserve_cells(cl_nlist *nl, size_t n)
{
    if (n <= nl->cap_cells) return 0;
    size_t cap = n + n / 2 + 64;
    void *grown;
    if (GROW(nl->head, cap + 1) || GROW(nl->tip0, 6 * cap) || GROW(nl->xr, 3 * cap) ||
        GROW(nl->ur, 3 * cap) || GROW(nl->hr, cap) || GROW(nl->bin_next, cap) ||
        GROW(nl->bin_prev, cap) || GROW(nl->bin_of, cap) || GROW(nl->bin_order, cap) ||
        GROW(nl->movers, cap) || GROW(nl->moved, cap))
        return -1;
    memset(nl->moved + nl->cap_cells, 0, cap - nl->cap_cells);
    nl->cap_cells = cap;
    return 0;
}

/* Puts live pair p at the head of both its cells' adjacency lists. */
static inline void link_pair(cl_nlist *nl, uint32_t p)
{
    uint32_t i = nl->pair_i[p], j = nl->pair_j[p];
    nl->next_i[p] = nl->head[i];
    nl->head[i] = p;
    nl->next_j[p] = nl->head[j];
    nl->head[j] = p;
}

static int push_pair(cl_nlist *nl, uint32_t i, uint32_t j)
{
    if (nl->npairs == nl->cap_pairs) {
        size_t cap = nl->cap_pairs ? 2 * nl->cap_pairs : CL_NL_CHUNK;
        void *grown;
        size_t had = nl->cap_pairs / CL_NL_CHUNK, chunks = cap / CL_NL_CHUNK;
        if (GROW(nl->pair_i, cap) || GROW(nl->pair_j, cap) || GROW(nl->next_i, cap) ||
            GROW(nl->next_j, cap) || GROW(nl->chunk_live, chunks))
            return -1;
        memset(nl->chunk_live + had, 0, (chunks - had) * sizeof *nl->chunk_live);
        nl->cap_pairs = cap;
    }
    size_t p = nl->npairs++;
    nl->chunk_live[p / CL_NL_CHUNK]++;
    nl->pair_i[p] = i;
    nl->pair_j[p] = j;
    link_pair(nl, (uint32_t)p);
    return 0;
}

/* The next pair after p in cell c's adjacency list. */
static inline uint32_t next_of(const cl_nlist *nl, uint32_t p, uint32_t c)
{
    return (nl->pair_i[p] & ~CL_NL_DEAD) == c ? nl->next_i[p] : nl->next_j[p];
}

static inline int is_dead(const cl_nlist *nl, uint32_t p)
{
    return (nl->pair_i[p] & CL_NL_DEAD) != 0;
}

static inline void kill_pair(cl_nlist *nl, uint32_t p)
{
    nl->pair_i[p] |= CL_NL_DEAD;
    nl->pair_j[p] |= CL_NL_DEAD;
    nl->ndead++;
    nl->chunk_live[p / CL_NL_CHUNK]--;
}

/* Cell i's reference becomes its current backbone. */
static void set_reference(cl_nlist *nl, const cl_cells *c, size_t i)
{
    const double *x = c->x + 3 * i, *u = c->u + 3 * i;
    double h = 0.5 * c->l[i], *tp = nl->tip0 + 6 * i;
    cl_axpy(x, h, u, tp);
    cl_axpy(x, -h, u, tp + 3);
    cl_copy(x, nl->xr + 3 * i);
    cl_copy(u, nl->ur + 3 * i);
    nl->hr[i] = h;
}

/* Cell i's reference backbone from its reference tips (a daughter's). */
static void reference_from_tips(cl_nlist *nl, size_t i)
{
    const double *tp = nl->tip0 + 6 * i;
    double d[3], *xr = nl->xr + 3 * i, *ur = nl->ur + 3 * i;
    cl_sub(tp, tp + 3, d);
    double len = cl_norm(d);
    for (int k = 0; k < 3; k++) {
        xr[k] = 0.5 * (tp[k] + tp[3 + k]);
        ur[k] = len > 0.0 ? d[k] / len : (k == 0);
    }
    nl->hr[i] = 0.5 * len;
}

/* True when the reference backbones of cells a and b are within d0 + skin. */
static int refs_within_reach(const cl_nlist *nl, size_t a, size_t b)
{
    const double cut = nl->d0 + nl->skin, *xa = nl->xr + 3 * a;
    double r[3], xb[3];
    cl_sub(xa, nl->xr + 3 * b, r);
    if (nl->periodic_y) r[1] = cl_min_image(r[1], nl->period_y);
    double lim = nl->hr[a] + nl->hr[b] + cut;
    if (cl_norm2(r) > lim * lim) return 0;
    cl_sub(xa, r, xb);
    cl_closest cp;
    return cl_segment_within(xa, nl->ur + 3 * a, nl->hr[a], xb, nl->ur + 3 * b, nl->hr[b], cut,
                             &cp);
}

/* ---- the grid ---- */

/* The bin coordinate of v along axis d: clamped to the grid (a cell beyond
 * it joins the edge bins, which stays correct), wrapped where periodic. */
static long bin_axis(const cl_nlist *nl, int d, double v)
{
    long nb = nl->nb[d];
    if (nb == 1) return 0;
    double q = floor((v - nl->lo[d]) / nl->bsize[d]);
    if (d == 1 && nl->periodic_y) q -= (double)nb * floor(q / (double)nb);
    if (!(q >= 0.0)) return 0; /* also NaN */
    return q >= (double)nb ? nb - 1 : (long)q;
}

static uint32_t bin_index(const cl_nlist *nl, const double x[3])
{
    long k0 = bin_axis(nl, 0, x[0]), k1 = bin_axis(nl, 1, x[1]), k2 = bin_axis(nl, 2, x[2]);
    return (uint32_t)((k2 * nl->nb[1] + k1) * nl->nb[0] + k0);
}

static void bin_insert(cl_nlist *nl, uint32_t i, uint32_t b)
{
    uint32_t first = nl->bin_head[b];
    nl->bin_of[i] = b;
    nl->bin_prev[i] = CL_NL_END;
    nl->bin_next[i] = first;
    if (first != CL_NL_END) nl->bin_prev[first] = i;
    nl->bin_head[b] = i;
}

static void bin_unlink(cl_nlist *nl, uint32_t i)
{
    uint32_t p = nl->bin_prev[i], q = nl->bin_next[i];
    if (p != CL_NL_END) nl->bin_next[p] = q;
    else nl->bin_head[nl->bin_of[i]] = q;
    if (q != CL_NL_END) nl->bin_prev[q] = p;
}

/* Moves cell i to the bin of its reference centre. */
static void bin_follow(cl_nlist *nl, uint32_t i)
{
    uint32_t b = bin_index(nl, nl->xr + 3 * i);
    if (b == nl->bin_of[i]) return;
    bin_unlink(nl, i);
    bin_insert(nl, i, b);
}

/* Lays the grid over the cells: bins no smaller than the reach of the
 * longest backbone (with headroom), O(n) of them even for a sparse colony,
 * and a margin around an open colony so that it can grow between builds. */
static int grid_setup(cl_nlist *nl, const cl_cells *c)
{
    const size_t n = c->n;
    const int ndim = nl->dim3 ? 3 : 2;
    double lmax = 0.0, lo[3] = {INFINITY, INFINITY, INFINITY},
           hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < n; i++) {
        if (c->l[i] > lmax) lmax = c->l[i];
        for (int d = 0; d < 3; d++) {
            double v = c->x[3 * i + d];
            if (v < lo[d]) lo[d] = v;
            if (v > hi[d]) hi[d] = v;
        }
    }
    double size = LENGTH_HEADROOM * lmax + nl->d0 + nl->skin;
    for (int d = 0; d < ndim && !nl->dim3; d++) {
        double margin = size + 0.1 * (hi[d] - lo[d]);
        lo[d] -= margin;
        hi[d] += margin;
    }
    if (nl->periodic_y) {
        lo[1] = -0.5 * nl->period_y;
        hi[1] = 0.5 * nl->period_y;
    }
    for (;;) {
        double total = 1.0;
        for (int d = 0; d < 3; d++) {
            nl->nb[d] = d < ndim ? (long)floor((hi[d] - lo[d]) / size) : 1;
            if (!(nl->nb[d] >= 1)) nl->nb[d] = 1;
            total *= (double)nl->nb[d];
        }
        if (total <= 4.0 * (double)n + 64.0) break;
        size *= 1.5;
    }
    nl->lbin = INFINITY;
    for (int d = 0; d < 3; d++) {
        nl->lo[d] = lo[d];
        nl->bsize[d] = nl->nb[d] > 1 ? (hi[d] - lo[d]) / (double)nl->nb[d] : INFINITY;
        if (d == 1 && nl->periodic_y) nl->bsize[1] = nl->period_y / (double)nl->nb[1];
        if (nl->nb[d] > 1 && nl->bsize[d] - nl->d0 - nl->skin < nl->lbin)
            nl->lbin = nl->bsize[d] - nl->d0 - nl->skin;
    }
    size_t nbins = (size_t)(nl->nb[0] * nl->nb[1] * nl->nb[2]);
    if (nbins > nl->cap_bins) {
        void *grown;
        if (GROW(nl->bin_head, nbins)) return -1;
        nl->cap_bins = nbins;
    }
    for (size_t b = 0; b < nbins; b++) nl->bin_head[b] = CL_NL_END;
    return 0;
}

/* The distinct bin offsets to visit along axis d: fewer than three where
 * the grid has one bin, or two that wrap onto each other. */
static int bin_offsets(const cl_nlist *nl, int d, long off[3])
{
    long nb = nl->nb[d];
    if (nb == 1) {
        off[0] = 0;
        return 1;
    }
    if (nb == 2 && d == 1 && nl->periodic_y) {
        off[0] = 0;
        off[1] = 1;
        return 2;
    }
    off[0] = -1;
    off[1] = 0;
    off[2] = 1;
    return 3;
}

static int found_add(cl_nl_found *f, uint32_t i, uint32_t j)
{
    if (f->n + 2 > f->cap) {
        size_t cap = f->cap ? 2 * f->cap : 256;
        uint32_t *grown = realloc(f->ij, cap * sizeof *grown);
        if (!grown) return -1;
        f->ij = grown;
        f->cap = cap;
    }
    f->ij[f->n++] = i;
    f->ij[f->n++] = j;
    return 0;
}

/* Which partners of i to list: every one (a refresh), those after i (a
 * build), or those that are not movers before i (a parallel refresh, where
 * the earlier of two movers lists their pair). */
enum { PARTNERS_ALL, PARTNERS_LATER, PARTNERS_BUT_EARLIER_MOVERS };

/* Adds to *f every cell j that `which` allows whose reference is within
 * reach of cell i's, from the bins around i's. Reads the list only. */
static int find_partners(const cl_nlist *nl, uint32_t i, int which, cl_nl_found *f)
{
    const long *nb = nl->nb;
    long off[3][3];
    int noff[3];
    for (int d = 0; d < 3; d++) noff[d] = bin_offsets(nl, d, off[d]);
    uint32_t b = nl->bin_of[i];
    long k0 = b % nb[0], k1 = (b / nb[0]) % nb[1], k2 = b / (nb[0] * nb[1]);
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
                uint32_t q = (uint32_t)((q2 * nb[1] + q1) * nb[0] + q0);
                for (uint32_t j = nl->bin_head[q]; j != CL_NL_END; j = nl->bin_next[j]) {
                    if (j == i ||
                        (j < i && (which == PARTNERS_LATER ||
                                   (which == PARTNERS_BUT_EARLIER_MOVERS && nl->moved[j]))))
                        continue;
                    f->tests++;
                    if (refs_within_reach(nl, i, j) && found_add(f, i, j) != 0) return -1;
                }
            }
        }
    }
    return 0;
}

/* Lists the pairs *f holds, in order, and empties it. */
static int push_found(cl_nlist *nl, cl_nl_found *f)
{
    for (size_t k = 0; k < f->n; k += 2)
        if (push_pair(nl, f->ij[k], f->ij[k + 1]) != 0) return -1;
    f->n = 0;
    return 0;
}

/* find_partners, then the pairs into the list. */
static int list_partners(cl_nlist *nl, uint32_t i, int which)
{
    cl_nl_found *f = &nl->found[0];
    if (find_partners(nl, i, which, f) != 0) return -1;
    return push_found(nl, f);
}

int cl_nlist_build(cl_nlist *nl, const cl_cells *c)
{
    const size_t n = c->n;
    if (reserve_cells(nl, n) != 0) return -1;
    nl->builds++;
    for (size_t i = 0; i < n; i++) nl->head[i] = CL_NL_END;
    if (nl->npairs)
        memset(nl->chunk_live, 0,
               ((nl->npairs + CL_NL_CHUNK - 1) / CL_NL_CHUNK) * sizeof *nl->chunk_live);
    nl->npairs = nl->ndead = 0;
    if (n == 0) return 0;
    if (grid_setup(nl, c) != 0) return -1;
    for (size_t i = 0; i < n; i++) set_reference(nl, c, i);
    /* inserted last to first, so that each bin lists its cells in index order */
    for (size_t i = n; i-- > 0;) bin_insert(nl, (uint32_t)i, bin_index(nl, nl->xr + 3 * i));
    size_t nbins = (size_t)(nl->nb[0] * nl->nb[1] * nl->nb[2]), k = 0;
    for (size_t b = 0; b < nbins; b++)
        for (uint32_t j = nl->bin_head[b]; j != CL_NL_END; j = nl->bin_next[j])
            nl->bin_order[k++] = j;
    for (size_t i = 0; i < n; i++)
        if (list_partners(nl, (uint32_t)i, PARTNERS_LATER) != 0) return -1;
    return 0;
}

/* Whether a cell (centre x, axis u, length l) has a tip further than
 * sqrt(lim2) from its reference tips tp (plus, then minus). */
static inline int tips_past(const double *x, const double *u, double l, const double *tp,
                            double lim2)
{
    double h = 0.5 * l, a[3], b[3];
    for (int d = 0; d < 3; d++) {
        a[d] = x[d] + h * u[d] - tp[d];
        b[d] = x[d] - h * u[d] - tp[3 + d];
    }
    return cl_norm2(a) > lim2 || cl_norm2(b) > lim2;
}

static inline int tip_moved(const cl_nlist *nl, const cl_cells *c, size_t i, double lim2)
{
    return tips_past(c->x + 3 * i, c->u + 3 * i, c->l[i], nl->tip0 + 6 * i, lim2);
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

#if CL_LANES == 4
/* The reference tips of cells i .. i + 3 as lanes: plus[d][k], minus[d][k]
 * of cell i + k (tip0 holds each cell's plus then minus tip, six doubles). */
CL_LANE_INLINE void tips_lanes(const double *tp, cl_lane plus[3], cl_lane minus[3])
{
    typedef long long idx __attribute__((vector_size(32)));
    cl_lane A[3], B[3]; /* the tips in the order they are stored: +0 -0 +1 -1, +2 -2 +3 -3 */
    cl_lane_load3(tp, A);
    cl_lane_load3(tp + 12, B);
    for (int d = 0; d < 3; d++) {
        plus[d] = __builtin_shuffle(A[d], B[d], (idx){0, 2, 4, 6});
        minus[d] = __builtin_shuffle(A[d], B[d], (idx){1, 3, 5, 7});
    }
}
#endif

/* The cells of [lo, hi) whose tip moved more than sqrt(lim2) from its
 * reference, in index order, into mv; returns their count. CL_LANES cells
 * at a time, with tips_past's operations, so it finds the same cells. */
CL_VECTOR_CLONES static size_t movers_in(const double *restrict x, const double *restrict u,
                                         const double *restrict l, const double *restrict tip0,
                                         size_t lo, size_t hi, double lim2, uint32_t *restrict mv)
{
    size_t i = lo, k = 0;
#if CL_LANES == 4
    for (; i + CL_LANES <= hi; i += CL_LANES) {
        cl_lane X[3], U[3], P[3], M[3], a[3], b[3];
        cl_lane_load3(x + 3 * i, X);
        cl_lane_load3(u + 3 * i, U);
        tips_lanes(tip0 + 6 * i, P, M);
        const cl_lane h = 0.5 * cl_lane_load(l + i);
        for (int d = 0; d < 3; d++) {
            a[d] = X[d] + h * U[d] - P[d];
            b[d] = X[d] - h * U[d] - M[d];
        }
        const cl_lane_mask far = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2] > lim2) |
                                 (b[0] * b[0] + b[1] * b[1] + b[2] * b[2] > lim2);
        if (far[0] | far[1] | far[2] | far[3])
            for (int q = 0; q < CL_LANES; q++)
                if (far[q]) mv[k++] = (uint32_t)(i + (size_t)q);
    }
#endif
    for (; i < hi; i++)
        if (tips_past(x + 3 * i, u + 3 * i, l[i], tip0 + 6 * i, lim2)) mv[k++] = (uint32_t)i;
    return k;
}

/* Fills nl->movers with the cells whose tip moved more than skin/2 from its
 * reference, in index order; returns their count. */
static size_t collect_movers(cl_nlist *nl, const cl_cells *c)
{
    const size_t n = c->n;
    const double lim2 = 0.25 * nl->skin * nl->skin;
    uint32_t *mv = nl->movers;
    size_t k = 0;
    const int nt = cl_threads_for(n);
    if (nt == 1) return movers_in(c->x, c->u, c->l, nl->tip0, 0, n, lim2, mv);
    /* each thread lists the movers of its share in place, at the share's
     * start; the shares' lists are then moved together, in order */
    size_t count[CL_NL_FOUND_MAX];
    const int nshare = nt < CL_NL_FOUND_MAX ? nt : CL_NL_FOUND_MAX;
#pragma omp parallel num_threads(nshare)
    {
        int t = cl_thread_id(), nthr = cl_thread_count();
        size_t lo = n * (size_t)t / (size_t)nthr, hi = n * (size_t)(t + 1) / (size_t)nthr;
        count[t] = movers_in(c->x, c->u, c->l, nl->tip0, lo, hi, lim2, mv + lo);
#pragma omp barrier
#pragma omp single
        for (int u = 0; u < nthr; u++) {
            size_t from = n * (size_t)u / (size_t)nthr;
            memmove(mv + k, mv + from, count[u] * sizeof *mv);
            k += count[u];
        }
    }
    return k;
}

/* Drops cell i's pairs and makes its current backbone its reference.
 * Returns 1 when that reference outgrew the bins (the list must be built). */
static int drop_cell(cl_nlist *nl, const cl_cells *c, uint32_t i)
{
    for (uint32_t p = nl->head[i]; p != CL_NL_END; p = next_of(nl, p, i))
        if (!is_dead(nl, p)) kill_pair(nl, p);
    nl->head[i] = CL_NL_END;
    set_reference(nl, c, i);
    if (2.0 * nl->hr[i] > nl->lbin) return 1;
    bin_follow(nl, i);
    nl->refreshes++;
    return 0;
}

/* Refreshes the nm movers one after the other. Returns as drop_cell, or -1
 * out of memory. */
static int refresh_in_turn(cl_nlist *nl, const cl_cells *c, size_t nm)
{
    for (size_t k = 0; k < nm; k++) {
        uint32_t i = nl->movers[k];
        int rc = drop_cell(nl, c, i);
        if (rc == 0) rc = list_partners(nl, i, PARTNERS_ALL);
        if (rc != 0) return rc;
    }
    return 0;
}

/* The same on nt threads: every mover drops its pairs and takes its new
 * reference first, then each thread finds the partners of a contiguous share
 * of the movers against the final references (the earlier of two movers
 * lists their pair), and the pairs are listed in the movers' order. The list
 * then holds the same pairs as after refresh_in_turn, in another order. */
static int refresh_together(cl_nlist *nl, const cl_cells *c, size_t nm, int nt)
{
    for (size_t k = 0; k < nm; k++) {
        int rc = drop_cell(nl, c, nl->movers[k]);
        if (rc != 0) return rc;
    }
    for (size_t k = 0; k < nm; k++) nl->moved[nl->movers[k]] = 1;
    nl->together++;
    int failed = 0;
#pragma omp parallel num_threads(nt) reduction(| : failed)
    {
        int t = cl_thread_id(), nthr = cl_thread_count();
        size_t lo = nm * (size_t)t / (size_t)nthr, hi = nm * (size_t)(t + 1) / (size_t)nthr;
        for (size_t k = lo; k < hi && !failed; k++)
            failed |=
                find_partners(nl, nl->movers[k], PARTNERS_BUT_EARLIER_MOVERS, &nl->found[t]) != 0;
    }
    for (size_t k = 0; k < nm; k++) nl->moved[nl->movers[k]] = 0;
    for (int t = 0; t < nt; t++)
        if (push_found(nl, &nl->found[t]) != 0) failed = 1;
    for (int t = 0; t < nt; t++) nl->found[t].n = 0;
    return failed ? -1 : 0;
}

/* Refreshing fewer movers than this goes one after the other. */
#define TOGETHER_MIN_MOVERS 64

/* The lower of live pair p's two cells. */
static inline uint32_t pair_first(const cl_nlist *nl, size_t p)
{
    uint32_t i = nl->pair_i[p], j = nl->pair_j[p];
    return i < j ? i : j;
}

/* Drops the dead pairs' slots and puts the live ones in the order of their
 * lower cell, as a build lists them (a stable counting sort: pairs of one
 * cell keep their order), so that the contact loop reads the cells in
 * order again and each thread's share of the pairs is mostly its own
 * cells'. The sorted pairs go into the adjacency arrays, which are threaded
 * again anyway, and the arrays then trade places; the counts use the heads.
 * The list holds the same pairs, and the same references, with none dead. */
static void compact_pairs(cl_nlist *nl, size_t ncells)
{
    uint32_t *start = nl->head; /* ncells + 1 entries */
    memset(start, 0, (ncells + 1) * sizeof *start);
    size_t q = 0;
    for (size_t p = 0; p < nl->npairs; p++) {
        if (is_dead(nl, p)) continue;
        start[pair_first(nl, p) + 1]++;
        q++;
    }
    for (size_t i = 0; i < ncells; i++) start[i + 1] += start[i];
    for (size_t p = 0; p < nl->npairs; p++) {
        if (is_dead(nl, p)) continue;
        uint32_t to = start[pair_first(nl, p)]++;
        nl->next_i[to] = nl->pair_i[p];
        nl->next_j[to] = nl->pair_j[p];
    }
    uint32_t *t = nl->pair_i;
    nl->pair_i = nl->next_i;
    nl->next_i = t;
    t = nl->pair_j;
    nl->pair_j = nl->next_j;
    nl->next_j = t;
    for (size_t i = 0; i < ncells; i++) nl->head[i] = CL_NL_END;
    for (size_t p = 0; p < q; p++) link_pair(nl, (uint32_t)p);
    const size_t chunks = (nl->npairs + CL_NL_CHUNK - 1) / CL_NL_CHUNK;
    for (size_t k = 0; k < chunks; k++) {
        size_t lo = k * CL_NL_CHUNK;
        nl->chunk_live[k] = (uint32_t)(q > lo ? (q - lo < CL_NL_CHUNK ? q - lo : CL_NL_CHUNK) : 0);
    }
    nl->npairs = q;
    nl->ndead = 0;
    nl->compactions++;
}

/* Refreshes the movers, or builds the whole list when that is cheaper. */
static int update_locally(cl_nlist *nl, const cl_cells *c)
{
    const size_t n = c->n;
    if (reserve_cells(nl, n) != 0) return -1;
    size_t nm = collect_movers(nl, c);
    if (nm == 0) return 0;
    if (nm > n / LOCAL_SHARE) return cl_nlist_build(nl, c);
    int nt = cl_threads_for(n);
    if (nt > CL_NL_FOUND_MAX) nt = CL_NL_FOUND_MAX;
    int rc = nt > 1 && nm >= TOGETHER_MIN_MOVERS ? refresh_together(nl, c, nm, nt)
                                                 : refresh_in_turn(nl, c, nm);
    if (rc < 0) return -1;
    if (rc > 0) return cl_nlist_build(nl, c);
    /* dropped pairs are skipped by every loop, and their slots are memory
     * the list keeps: squeeze them out before they pass a quarter */
    if (DEAD_SHARE * nl->ndead > nl->npairs) compact_pairs(nl, n);
    return 0;
}

/* Reach tests made so far, on every thread. */
static uint64_t tests_made(const cl_nlist *nl)
{
    uint64_t t = 0;
    for (int k = 0; k < CL_NL_FOUND_MAX; k++) t += nl->found[k].tests;
    return t;
}

/* The skin's level for the next window, from this one's upkeep: `tests`
 * reach tests (refreshes and the builds they forced) against `pairs`, the
 * listed pairs the contact loop went through. A tip jitters or drifts; a
 * skin that it crosses every few steps makes the upkeep grow past the
 * contact loop itself (each refresh tests some hundred references), and one
 * level wider makes crossings rarer at a cost of a few more listed pairs.
 * So: one level wider when the upkeep passed a quarter of the pairs, one
 * narrower when it stayed under 1/64 of them (the factor of 16 between the
 * two keeps a level from flickering). Small colonies stay as they are. */
static int skin_level_for(int level, int levels, size_t cells, uint64_t tests, uint64_t pairs)
{
    if (4 * tests > pairs && level < levels && cells >= SKIN_WIDEN_MIN_CELLS) return level + 1;
    if (64 * tests < pairs && level > 0) return level - 1;
    return level;
}

void cl_nlist_set_skin_level(cl_nlist *nl, int level)
{
    nl->skin_level = level < 0 ? 0 : level > nl->skin_levels ? nl->skin_levels : level;
    nl->skin = nl->skin_min * pow(SKIN_STEP, nl->skin_level);
}

int cl_nlist_update(cl_nlist *nl, const cl_cells *c)
{
    if (!nl->local) return cl_nlist_stale(nl, c) ? cl_nlist_build(nl, c) : 0;
    uint64_t before = tests_made(nl);
    if (update_locally(nl, c) != 0) return -1;
    nl->window_tests += tests_made(nl) - before;
    nl->window_pairs += nl->npairs - nl->ndead;
    if (++nl->window_updates < CL_NL_WINDOW) return 0;
    int level =
        skin_level_for(nl->skin_level, nl->skin_levels, c->n, nl->window_tests, nl->window_pairs);
    nl->window_updates = nl->window_pairs = nl->window_tests = 0;
    if (level == nl->skin_level) return 0;
    if (level > nl->skin_level) nl->widened++;
    else nl->narrowed++;
    cl_nlist_set_skin_level(nl, level);
    /* every reference is taken again with the new reach; the build's tests
     * count toward the next window */
    before = tests_made(nl);
    if (cl_nlist_build(nl, c) != 0) return -1;
    nl->window_tests = tests_made(nl) - before;
    return 0;
}

size_t cl_nlist_share_start(const cl_nlist *nl, int t, int nt)
{
    if (t <= 0) return 0;
    if (t >= nt) return nl->npairs;
    /* the share starts at the slot of live pair number `want` (from 0) */
    uint64_t want = (uint64_t)(nl->npairs - nl->ndead) * (uint64_t)t / (uint64_t)nt;
    const size_t chunks = (nl->npairs + CL_NL_CHUNK - 1) / CL_NL_CHUNK;
    for (size_t k = 0; k < chunks; k++) {
        if (want < nl->chunk_live[k]) {
            for (size_t p = k * CL_NL_CHUNK;; p++)
                if (!(nl->pair_i[p] & CL_NL_DEAD) && want-- == 0) return p;
        }
        want -= nl->chunk_live[k];
    }
    return nl->npairs;
}

int cl_nlist_divided(cl_nlist *nl, const cl_cells *c, size_t i, size_t m, double h)
{
    if (reserve_cells(nl, c->n) != 0) return -1;
    double *ti = nl->tip0 + 6 * i, *tm = nl->tip0 + 6 * m;
    double plus[3], minus[3];
    for (int d = 0; d < 3; d++) {
        plus[d] = ti[d];
        minus[d] = ti[3 + d];
    }
    /* points of the mother's reference backbone at the daughters' inner ends */
    double fa = h > 0 ? (h - 0.5 * nl->d0) / (2.0 * h) : 0.5,
           fb = h > 0 ? (h + 0.5 * nl->d0) / (2.0 * h) : 0.5;
    for (int d = 0; d < 3; d++) {
        ti[3 + d] = plus[d] + fa * (minus[d] - plus[d]);
        tm[d] = plus[d] + fb * (minus[d] - plus[d]);
        tm[3 + d] = minus[d];
    }
    reference_from_tips(nl, i);
    reference_from_tips(nl, m);
    uint32_t ci = (uint32_t)i, cm = (uint32_t)m;
    bin_follow(nl, ci);
    bin_insert(nl, cm, bin_index(nl, nl->xr + 3 * m));
    nl->head[m] = CL_NL_END;
    /* each daughter keeps those of her mother's partners whose references
     * are within reach of her own: the first keeps the mother's pairs (the
     * others die), the second gets copies. */
    for (uint32_t p = nl->head[ci]; p != CL_NL_END; p = next_of(nl, p, ci)) {
        if (is_dead(nl, p)) continue;
        uint32_t j = nl->pair_i[p] == ci ? nl->pair_j[p] : nl->pair_i[p];
        if (refs_within_reach(nl, m, j) && push_pair(nl, cm, j) != 0) return -1;
        if (!refs_within_reach(nl, i, j)) kill_pair(nl, p);
    }
    if (push_pair(nl, ci, cm) != 0) return -1;
    nl->patches++;
    return 0;
}
