/* contact: Hertzian repulsion between overlapping cells (core/hertz.c).
 * One pass over the neighbour list's pairs. Each pair is computed with its
 * lower-id cell first, and every cell's force, torque and virial are summed
 * exactly, in 64-bit fixed point (2^-28 pN, 2^-28 pN um): integer sums do not
 * depend on the order of the pairs, so results depend neither on when the
 * list was rebuilt or patched nor on where cells sit in memory. A value too
 * large for it (over 1e9, a numerical blow-up) stops the run.
 * Each contact also adds its relaxation rate to both cells' entries of
 * cl_sim_contact_rates (core/contact_report.h): the rate at which this
 * pair's overlap would relax alone, linearised,
 *   rate_ij = k_h (m_i + m_j),  k_h = dF/dh = 3 F / (2 h),
 *   m = (1 + 12 |r x N|^2 / l^2) / (l zeta)  (translation plus rotation
 *   about the centre, r the lever arm). A cell's sum over its contacts
 * bounds (Gershgorin) how fast its neighbourhood relaxes; the guards and
 * the variable-step integrators compare the largest with dt. It is summed
 * in fixed point too, so the steps it sets do not depend on memory order.
 * The fixed-step schemes ask for it every 8th step only (it costs ~10% of
 * the kernel); an instability grows over many steps, so it is still seen.
 * Six kernels are compiled from one body, for open or periodic-in-y
 * geometry, with or without the per-cell virial, on the plane or the
 * sphere, each with and without the watch, and init picks one: neither the
 * pair loop nor the cell sums carry a flag for any, on one thread or many
 * (the threads call the kernel's own loops through pointers). On the
 * plane the sums skip the force's z component and the torque's x and y: the
 * plane's constraint zeroes them after the forces (and they are zero there
 * already, every backbone lying in the plane), so half of each pair's sums
 * would be thrown away. */
#include "effects.h"
#include "../core/fastmath.h"
#include "../core/hertz.h"
#include "../core/threads.h"
#include "../core/vec3.h"
#include <stdlib.h>
#include <string.h>

#define FX_SCALE 268435456.0 /* 2^28 */
#define FX_LIMIT 1e9

typedef struct {
    double stiffness, period;
    int sphere;
    int64_t *acc; /* per cell, the sums of acc_layout; on threads, followed by one spill
                     slice per thread for the cells it does not own (spill_index); all zero
                     between calls (each call zeroes what it used) */
    size_t cap;
    /* per thread (mark_stride bytes each), per block of TOUCH_CELLS cells: 1 when
     * its slice there is not zero (threaded calls only; zero between calls) */
    unsigned char *touched;
    size_t cap_touched;
    cl_contact_watch *watch; /* per thread */
    size_t nwatch;
    int wide; /* the pair blocks in eight lanes (block_closest8, block_forces8) */
    double *rec; /* per cell its record (CELL_REC), then one of zeros */
    size_t cap_rec; /* records */
} contact_ctx;

/* Where a cell's sums sit among its accumulators: the force's components
 * (x and y on the plane, where the z component is never summed), the
 * torque's (z only on the plane), the contact rate when watching, then the
 * virial's 9 when asked for. */
typedef struct {
    size_t torque, rate, virial, width;
} acc_layout;

static inline acc_layout layout_of(int planar, int watching, int virial)
{
    acc_layout L;
    L.torque = planar ? 2 : 3;
    L.rate = L.torque + (planar ? 1 : 3);
    L.virial = L.rate + (watching ? 1 : 0);
    L.width = L.virial + (virial ? 9 : 0);
    return L;
}

/* The slot of the torque's component d (on the plane only z is kept). */
static inline size_t torque_slot(acc_layout L, int planar, int d)
{
    return L.torque + (planar ? 0 : (size_t)d);
}

/* Threads mark the blocks of cells of their own slices that they wrote, so
 * that adding them up reads only those. */
#define TOUCH_SHIFT 6
#define TOUCH_CELLS ((size_t)1 << TOUCH_SHIFT)

/* Thread t of nt owns the cells of its share of the blocks of TOUCH_CELLS
 * cells: [*lo, *lo + *count). Shares are contiguous and in thread order. */
static inline void owned_cells(size_t n, int t, int nt, size_t *lo, size_t *count)
{
    const size_t nblocks = (n + TOUCH_CELLS - 1) / TOUCH_CELLS;
    size_t b0 = nblocks * (size_t)t / (size_t)nt, b1 = nblocks * (size_t)(t + 1) / (size_t)nt;
    size_t hi = b1 * TOUCH_CELLS < n ? b1 * TOUCH_CELLS : n;
    *lo = b0 * TOUCH_CELLS;
    *count = hi - *lo;
}

/* A thread's marks take whole cache lines of their own: two threads marking
 * blocks in one line would pass it back and forth between their cores on
 * every mark. */
#define MARK_LINE ((size_t)64)
static inline size_t mark_stride(size_t nblocks)
{
    return (nblocks + MARK_LINE - 1) / MARK_LINE * MARK_LINE;
}

/* A thread's spill slice holds only the cells it does not own, in order:
 * cell i (outside [own_lo, own_lo + own_n)) is at this index. The slices
 * follow one another, thread u's starting after the n - own_n of each
 * thread before it, u n - own_lo(u) cells in all; nt threads' slices
 * together hold (nt - 1) n cells. */
static inline size_t spill_index(size_t i, size_t own_lo, size_t own_n)
{
    return i < own_lo ? i : i - own_n;
}

/* Thread u's spill slice in acc (sums of `width` per cell over n cells). */
static inline int64_t *spill_slice(int64_t *acc, size_t n, size_t width, int u, size_t own_lo)
{
    return acc + width * (n + (size_t)u * n - own_lo);
}

/* to fixed point; the caller has checked the magnitude */
static inline int64_t fx(double v) { return (int64_t)llrint(v * FX_SCALE); }

/* Pairs are taken in blocks of PAIR_BLOCK slots. First, in a plain loop,
 * the live pairs of the block; then, CL_LANES pairs at a time (core/lanes.h),
 * their cells' records (below) turned from rows into lanes, each pair put
 * lower id first, whether their centres are near enough to touch, their
 * closest points, normals and forces, computed for every pair whether it
 * touches or not: loops without a branch, which also let the processor
 * overlap one pair's square roots and divisions with the next one's. Last,
 * one by one, the sums of the pairs that touch. Each lane takes the steps a
 * single pair would, so the bits are those of a pair-by-pair loop. */
#define PAIR_BLOCK 64

/* A cell's record, written once per force evaluation so that a pair's two
 * cells are read as a few whole rows: centre, axis, half length and id (as
 * a double: exact below 2^53, and ordered as the ids are). */
#define CELL_REC 8
enum { REC_X = 0, REC_U = 3, REC_H = 6, REC_ID = 7 };

static inline void cell_record(const cl_cells *c, size_t i, double *rec)
{
    double *r = rec + CELL_REC * i;
    for (int k = 0; k < 3; k++) {
        r[REC_X + k] = c->x[3 * i + k];
        r[REC_U + k] = c->u[3 * i + k];
    }
    r[REC_H] = 0.5 * c->l[i];
    r[REC_ID] = (double)c->id[i];
}

/* The records of cells [lo, lo + m), CL_LANES at a time: the fields as
 * lanes, turned into rows. */
CL_VECTOR_CLONES static void cell_records(const cl_cells *restrict c, size_t lo, size_t m,
                                          double *restrict rec)
{
    size_t i = lo;
    for (; i + CL_LANES <= lo + m; i += CL_LANES) {
        cl_lane F[CELL_REC];
        cl_lane_load3(c->x + 3 * i, F + REC_X);
        cl_lane_load3(c->u + 3 * i, F + REC_U);
        F[REC_H] = 0.5 * cl_lane_load(c->l + i);
        double id[CL_LANES];
        for (int k = 0; k < CL_LANES; k++) id[k] = (double)c->id[i + k];
        F[REC_ID] = cl_lane_load(id);
        for (int h = 0; h < CELL_REC; h += CL_LANES) {
            cl_lane row[CL_LANES];
            for (int k = 0; k < CL_LANES; k++) row[k] = F[h + k];
            cl_lane_transpose(row);
            for (int k = 0; k < CL_LANES; k++)
                cl_lane_store(rec + CELL_REC * (i + (size_t)k) + h, row[k]);
        }
    }
    for (; i < lo + m; i++) cell_record(c, i, rec);
}
#define RECORD_BLOCK 256

typedef struct {
    size_t n; /* live pairs in the block */
    uint32_t i[PAIR_BLOCK], j[PAIR_BLOCK]; /* lower id first */
    double near[PAIR_BLOCK]; /* 1: centres within the bounding distance, else 0 */
    /* i's centre, axis and half length, then those of the image of j nearest i */
    double xi[3][PAIR_BLOCK], ui[3][PAIR_BLOCK], hi[PAIR_BLOCK];
    double xj[3][PAIR_BLOCK], uj[3][PAIR_BLOCK], hj[PAIR_BLOCK];
    /* the closest points (cl_closest's fields) */
    double q[PAIR_BLOCK], r[PAIR_BLOCK], sc[PAIR_BLOCK], tc[PAIR_BLOCK], d[3][PAIR_BLOCK];
    /* the normal, the force on i, the lever arms from i and from j, the
     * torques about them, |F|^2 and the longer lever arm squared */
    double N[3][PAIR_BLOCK], f[3][PAIR_BLOCK], ri[3][PAIR_BLOCK], rj[3][PAIR_BLOCK],
        ti[3][PAIR_BLOCK], tj[3][PAIR_BLOCK], f2[PAIR_BLOCK], lev2[PAIR_BLOCK];
} pair_block;

/* The live pairs of slots [lo, hi) into the block, the lanes past the last
 * pair (up to a multiple of width) reading the record of zeros (pad), on
 * which every later step computes harmlessly. */
static inline void block_collect(const cl_nlist *nl, uint32_t pad, size_t lo, size_t hi,
                                 size_t width, pair_block *restrict b)
{
    size_t n = 0;
    for (size_t m = lo; m < hi; m++) {
        uint32_t i = nl->pair_i[m], j = nl->pair_j[m];
        b->i[n] = i;
        b->j[n] = j;
        n += !(i & CL_NL_DEAD);
    }
    b->n = n;
    for (size_t q = n; q % width; q++) b->i[q] = b->j[q] = pad;
}

#define BK_W CL_LANES
#define BK_T cl_lane
#define BK_M cl_lane_mask
#define BK_L(name) cl_lane_##name
#define BK_S(name) name
#define BK_ATTR CL_VECTOR_CLONES
#include "contact_block.inc"
#ifdef CL_LANES8
#define BK_W CL_LANES8
#define BK_T cl_lane8
#define BK_M cl_lane8_mask
#define BK_L(name) cl_lane8_##name
#define BK_S(name) name##8
#define BK_ATTR /* CL_WIDE_BEGIN's target */
CL_WIDE_BEGIN
#include "contact_block.inc"
CL_WIDE_END
#endif

/* Touching: centres near, the form within d0 (and a margin), the distance
 * below d0 (cl_segment_within_inline and cl_hertz_pair_inline's tests). */
static inline int block_touches(const pair_block *b, size_t q, double d0, double rcut2)
{
    return (b->near[q] != 0.0) & !(b->q[q] > rcut2) & (b->r[q] < d0) & (d0 - b->r[q] > 0.0);
}

/* The slots of the block's touching pairs, in order, into t; returns their
 * count. Without a branch: about a third of the listed pairs do not touch,
 * in no order a processor can predict. */
static inline size_t block_touching(const pair_block *b, double d0, double rcut2,
                                    unsigned char t[PAIR_BLOCK])
{
    size_t m = 0;
    for (size_t q = 0; q < b->n; q++) {
        t[m] = (unsigned char)q;
        m += (size_t)block_touches(b, q, d0, rcut2);
    }
    return m;
}

static inline void block_pair3(const double a[3][PAIR_BLOCK], size_t q, double v[3])
{
    for (int k = 0; k < 3; k++) v[k] = a[k][q];
}

/* The normals of touching pairs whose backbones meet or cross. */
static void block_fallback_normals(pair_block *b, double d0, double rcut2, const double *n_surf)
{
    for (size_t q = 0; q < b->n; q++) {
        if (b->r[q] > 1e-12 * d0 || !block_touches(b, q, d0, rcut2)) continue;
        double xi[3], ui[3], xj[3], uj[3], N[3];
        block_pair3(b->xi, q, xi);
        block_pair3(b->ui, q, ui);
        block_pair3(b->xj, q, xj);
        block_pair3(b->uj, q, uj);
        cl_hertz_fallback_normal(xi, ui, xj, uj, n_surf, N);
        for (int k = 0; k < 3; k++) b->N[k][q] = N[k];
    }
}

/* The watch's figures of one contact: the rate at which its overlap would
 * relax alone (see the top of this file) into both cells' sums, and the
 * first largest rate and overlap. */
static inline void watch_contact(const cl_cells *c, const pair_block *b, size_t q, double fm,
                                 double h, double drag, int64_t *ri_acc, int64_t *rj_acc,
                                 cl_contact_watch *watch)
{
    const uint32_t i = b->i[q], j = b->j[q];
    double ti[3], tj[3];
    block_pair3(b->ti, q, ti);
    block_pair3(b->tj, q, tj);
    double li = c->l[i], lj = c->l[j], fm2 = fm * fm, li3 = li * li * li, lj3 = lj * lj * lj;
    double num =
        1.5 * fm *
        ((li * li * fm2 + 12.0 * cl_norm2(ti)) * lj3 + (lj * lj * fm2 + 12.0 * cl_norm2(tj)) * li3);
    double den = fm2 * h * li3 * lj3 * drag;
    double rate = den > 0.0 && num < FX_LIMIT * den ? num / den : FX_LIMIT;
    *ri_acc += fx(rate);
    *rj_acc += fx(rate);
    if (rate > watch->pair_rate) {
        watch->pair_rate = rate;
        watch->pair_overlap = h;
        watch->pair_i = c->id[i];
        watch->pair_j = c->id[j];
    }
    if (h > watch->overlap) {
        watch->overlap = h;
        watch->overlap_i = c->id[i];
        watch->overlap_j = c->id[j];
    }
}

/* The pairs m in [lo, hi) into one thread's accumulators: those of the
 * cells in [own_lo, own_lo + own_n) into acc, the others into spill, whose
 * blocks are marked in touched (one thread: every cell owned). Returns 1
 * on a force too large for the fixed-point sums. */
CL_FLAGS_INLINE int contact_pairs(const contact_ctx *k, cl_sim *s, size_t lo, size_t hi,
                                  int64_t *acc, size_t own_lo, size_t own_n, int64_t *spill,
                                  unsigned char *touched, cl_contact_watch *wp, const int periodic,
                                  const int virial, const int planar, const int watching,
                                  const int linearise)
{
    const cl_cells *c = &s->c;
    const double d0 = s->d0, kY = k->stiffness * sqrt(d0), drag = s->drag;
    const double rcut2 = d0 * d0 + 1e-9 * (1.0 + d0 * d0); /* cl_segment_within_inline's */
    const double zhat[3] = {0.0, 0.0, 1.0};
    const acc_layout L = layout_of(planar, watching, virial);
    const size_t width = L.width;
    cl_contact_watch watch = *wp;
    int overflow = 0;
    pair_block b;
    for (size_t m0 = lo; m0 < hi; m0 += PAIR_BLOCK) {
        const size_t m1 = hi - m0 < PAIR_BLOCK ? hi : m0 + PAIR_BLOCK;
#ifdef CL_LANES8
        if (k->wide) {
            block_collect(&s->nl, (uint32_t)c->n, m0, m1, CL_LANES8, &b);
            block_closest8(k->rec, d0, k->period, periodic, &b);
        } else
#endif
        {
            block_collect(&s->nl, (uint32_t)c->n, m0, m1, CL_LANES, &b);
            block_closest(k->rec, d0, k->period, periodic, &b);
        }
        block_fallback_normals(&b, d0, rcut2, k->sphere ? NULL : zhat);
#ifdef CL_LANES8
        if (k->wide) block_forces8(&b, d0, kY);
        else
#endif
            block_forces(&b, d0, kY);
        unsigned char touching[PAIR_BLOCK];
        const size_t nt = block_touching(&b, d0, rcut2, touching);
        for (size_t w = 0; w < nt; w++) {
            const size_t q = touching[w];
            /* every sum term is at most |F| (1 + the longer lever arm) = bound;
             * bound^2 <= 2 |F|^2 (1 + lever^2) decides without a square root
             * unless the force is near the limit */
            const double f2 = b.f2[q], lev2 = b.lev2[q];
            if (!(2.0 * f2 * (1.0 + lev2) < FX_LIMIT * FX_LIMIT) &&
                !(sqrt(f2) * (1.0 + sqrt(lev2)) < FX_LIMIT)) {
                overflow = 1;
                continue;
            }
            const uint32_t i = b.i[q], j = b.j[q];
            int64_t *ai = acc + width * i, *aj = acc + width * j;
            if ((size_t)(i - own_lo) >= own_n) {
                ai = spill + width * spill_index(i, own_lo, own_n);
                touched[i >> TOUCH_SHIFT] = 1;
            }
            if ((size_t)(j - own_lo) >= own_n) {
                aj = spill + width * spill_index(j, own_lo, own_n);
                touched[j >> TOUCH_SHIFT] = 1;
            }
            const double fm = watching || linearise ? sqrt(f2) : 0.0, h = d0 - b.r[q];
            double f[3], ri[3], rj[3];
            block_pair3(b.f, q, f);
            block_pair3(b.ri, q, ri);
            block_pair3(b.rj, q, rj);
            if (watching) watch_contact(c, &b, q, fm, h, drag, ai + L.rate, aj + L.rate, &watch);
            if (linearise && fm > 0.0) {
                double N[3] = {f[0] / fm, f[1] / fm, f[2] / fm};
                cl_sim_record_contact(s, i, j, 1.5 * fm / h, N, ri, rj);
            }
            for (int d = 0; d < 3; d++) {
                if (!planar || d < 2) {
                    int64_t fd = fx(f[d]);
                    ai[d] += fd;
                    aj[d] -= fd;
                }
                if (!planar || d == 2) {
                    const size_t o = torque_slot(L, planar, d);
                    ai[o] += fx(b.ti[d][q]);
                    aj[o] -= fx(b.tj[d][q]);
                }
            }
            if (virial)
                for (int a = 0; a < 3; a++)
                    for (int e = 0; e < 3; e++) {
                        ai[L.virial + 3 * a + e] += fx(ri[a] * f[e]);
                        aj[L.virial + 3 * a + e] -= fx(rj[a] * f[e]);
                    }
        }
    }
    *wp = watch;
    return overflow;
}

/* The sums of cells [c0, c1) (acc, their accumulators) into their forces,
 * torques, virials and rates, and the accumulators zeroed for the next call. */
CL_FLAGS_INLINE void cell_sums(cl_sim *s, int64_t *acc, size_t c0, size_t c1, double *rate,
                               const int virial, const int planar, const int watching)
{
    cl_cells *c = &s->c;
    const acc_layout L = layout_of(planar, watching, virial);
    const size_t width = L.width;
    for (size_t i = c0; i < c1; i++) {
        int64_t *a = acc + width * i;
        for (int d = 0; d < 3; d++) {
            if (!planar || d < 2) c->f[3 * i + d] += (double)a[d] / FX_SCALE;
            if (!planar || d == 2)
                c->t[3 * i + d] += (double)a[torque_slot(L, planar, d)] / FX_SCALE;
        }
        if (virial)
            for (int q = 0; q < 9; q++) s->virial[9 * i + q] += (double)a[L.virial + q] / FX_SCALE;
        if (watching) rate[i] += (double)a[L.rate] / FX_SCALE;
        memset(a, 0, width * sizeof *a); /* while in cache */
    }
}

/* Adds the threads' spill slices of block bk, cells [c0, c1) (those that
 * marked it, each thread's marks stride bytes apart; the block's owner has
 * none there) to the shared accumulators, zeroes them and clears the marks. */
static inline void add_spills(int64_t *acc, size_t n, size_t width, unsigned char *touched,
                              size_t stride, int nt, size_t bk, size_t c0, size_t c1)
{
    int64_t *restrict a = acc + width * c0;
    const size_t len = width * (c1 - c0);
    for (int u = 0; u < nt; u++) {
        if (!touched[(size_t)u * stride + bk]) continue;
        size_t lo, own;
        owned_cells(n, u, nt, &lo, &own);
        int64_t *restrict b = spill_slice(acc, n, width, u, lo) + width * spill_index(c0, lo, own);
        for (size_t q = 0; q < len; q++) a[q] += b[q];
        memset(b, 0, len * sizeof *b);
        touched[(size_t)u * stride + bk] = 0;
    }
}

/* The first largest pair rate and overlap over the threads' watches, in
 * thread order: that of one thread going through all pairs. */
static cl_contact_watch merged_watch(const cl_contact_watch *w, int nt)
{
    cl_contact_watch watch = w[0];
    for (int t = 1; t < nt; t++) {
        if (w[t].pair_rate > watch.pair_rate) {
            watch.pair_rate = w[t].pair_rate;
            watch.pair_overlap = w[t].pair_overlap;
            watch.pair_i = w[t].pair_i;
            watch.pair_j = w[t].pair_j;
        }
        if (w[t].overlap > watch.overlap) {
            watch.overlap = w[t].overlap;
            watch.overlap_i = w[t].overlap_i;
            watch.overlap_j = w[t].overlap_j;
        }
    }
    return watch;
}

/* Grows the per-thread arrays for nt threads of `width` sums over n cells;
 * 0, or -1 out of memory. */
static int reserve_threads(contact_ctx *k, int nt, size_t n, size_t width)
{
    if ((size_t)nt > k->nwatch) {
        cl_contact_watch *w = realloc(k->watch, (size_t)nt * sizeof *w);
        if (!w) return -1;
        k->watch = w;
        k->nwatch = (size_t)nt;
    }
    /* the shared sums and nt - 1 cells' worth of spills, with room for an
     * eighth more cells before the next allocation */
    const size_t slice = n * width, slices = (size_t)nt;
    if (slices * slice > k->cap) {
        size_t cap = slices * (slice + slice / 8 + 64);
        free(k->acc);
        k->acc = calloc(cap, sizeof *k->acc); /* kept zero between calls */
        if (!k->acc) {
            k->cap = 0;
            return -1;
        }
        k->cap = cap;
    }
    if (n + 1 > k->cap_rec) {
        size_t cap = n + 1 + n / 8 + 64;
        free(k->rec);
        k->rec = aligned_alloc(64, cap * CELL_REC * sizeof *k->rec);
        if (!k->rec) {
            k->cap_rec = 0;
            return -1;
        }
        k->cap_rec = cap;
    }
    const size_t nmark = (size_t)nt * mark_stride((n + TOUCH_CELLS - 1) / TOUCH_CELLS);
    if (nt > 1 && nmark > k->cap_touched) {
        size_t cap = mark_stride(nmark + nmark / 2 + 64);
        free(k->touched);
        k->touched = aligned_alloc(MARK_LINE, cap); /* kept zero between calls */
        if (k->touched) memset(k->touched, 0, cap);
        if (!k->touched) {
            k->cap_touched = 0;
            return -1;
        }
        k->cap_touched = cap;
    }
    return 0;
}

/* One kernel: its pair loop and its cell sums, each compiled for the
 * kernel's flags (CONTACT_KERNEL below), so neither carries a flag. */
typedef struct {
    int (*pairs)(const contact_ctx *k, cl_sim *s, size_t lo, size_t hi, int64_t *acc, size_t own_lo,
                 size_t own_n, int64_t *spill, unsigned char *touched, cl_contact_watch *wp);
    void (*sums)(cl_sim *s, int64_t *acc, size_t c0, size_t c1, double *rate);
    int periodic, virial, planar, watching;
} contact_variant;

/* The implicit step's linearisation (rare): one thread, the flags at run time. */
static __attribute__((noinline)) int linearised_pairs(const contact_ctx *k, cl_sim *s,
                                                      const contact_variant *v, size_t npairs,
                                                      int64_t *acc, cl_contact_watch *wp)
{
    return contact_pairs(k, s, 0, npairs, acc, 0, s->c.n, NULL, NULL, wp, v->periodic, v->virial,
                         v->planar, v->watching, 1);
}

/* Threads (core/threads.h) each take a contiguous share of the live pairs into
 * the accumulators: those of the cells it owns (a share of the blocks of
 * cells) directly, the others' into its own slice, marking the blocks it
 * writes there; then each thread adds the marked slices of its blocks to
 * them and turns its cells' sums into forces:
 * integer sums, so the forces do not depend on the thread count. Each
 * thread's watch keeps its share's first maximum, and merging them in
 * thread order keeps the first maximum over all pairs, as one thread
 * would. The implicit step's linearisation is recorded on one thread. */
static void contact_kernel(contact_ctx *k, cl_sim *s, const contact_variant *v)
{
    cl_cells *c = &s->c;
    const size_t n = c->n, npairs = s->nl.npairs;
    const size_t width = layout_of(v->planar, v->watching, v->virial).width;
    /* room for the watched steps' sums from the start (the others use less) */
    const size_t widest = layout_of(v->planar, 1, v->virial).width;
    double *rate = cl_sim_contact_rates(s);
    const int linearise = cl_sim_linearising(s);
    int nt = linearise ? 1 : cl_threads_for(n);
    if ((v->watching && !rate) || reserve_threads(k, nt, n, widest) != 0) {
        s->failed_alloc = 1;
        return;
    }
    int64_t *acc = k->acc;
    const size_t stride = mark_stride((n + TOUCH_CELLS - 1) / TOUCH_CELLS);
    int overflow = 0;
    double *rec = k->rec;
    for (int q = 0; q < CELL_REC; q++) rec[CELL_REC * n + q] = 0.0; /* the pad lanes' */
    if (nt == 1) {
        cell_records(c, 0, n, rec);
        k->watch[0] = s->watch;
        overflow = linearise ? linearised_pairs(k, s, v, npairs, acc, &k->watch[0])
                             : v->pairs(k, s, 0, npairs, acc, 0, n, NULL, NULL, &k->watch[0]);
        v->sums(s, acc, 0, n, rate);
    } else {
        unsigned char *touched = k->touched;
#pragma omp parallel num_threads(nt) reduction(| : overflow)
        {
            int t = cl_thread_id(), nthr = cl_thread_count();
#pragma omp for schedule(static)
            for (size_t bk = 0; bk < (n + RECORD_BLOCK - 1) / RECORD_BLOCK; bk++) {
                const size_t lo = bk * RECORD_BLOCK;
                cell_records(c, lo, n - lo < RECORD_BLOCK ? n - lo : RECORD_BLOCK, rec);
            }
            k->watch[t] = s->watch;
            /* equal numbers of live pairs: refreshes leave dropped pairs
             * bunched where the jittering cells' pairs were appended */
            size_t lo = cl_nlist_share_start(&s->nl, t, nthr),
                   hi = cl_nlist_share_start(&s->nl, t + 1, nthr);
            /* the thread owns the cells of its share of the blocks (pairs are
             * listed roughly in cell order, so its pairs are mostly theirs) */
            size_t own_lo, own_n;
            owned_cells(n, t, nthr, &own_lo, &own_n);
            overflow |=
                v->pairs(k, s, lo, hi, acc, own_lo, own_n, spill_slice(acc, n, width, t, own_lo),
                         touched + (size_t)t * stride, &k->watch[t]);
#pragma omp barrier
            for (size_t bk = own_lo / TOUCH_CELLS; bk * TOUCH_CELLS < own_lo + own_n; bk++) {
                size_t c0 = bk * TOUCH_CELLS, c1 = c0 + TOUCH_CELLS < n ? c0 + TOUCH_CELLS : n;
                add_spills(acc, n, width, touched, stride, nthr, bk, c0, c1);
                v->sums(s, acc, c0, c1, rate);
            }
#pragma omp single nowait
            nt = nthr;
        }
    }
    if (overflow) s->overflow = 1;
    s->watch = merged_watch(k->watch, nt);
}

/* One kernel's pair loop and cell sums for the given flags. */
#define CONTACT_VARIANT(name, periodic, virial, planar, watching)                                \
    static int name##_pairs(const contact_ctx *k, cl_sim *s, size_t lo, size_t hi, int64_t *acc, \
                            size_t own_lo, size_t own_n, int64_t *spill, unsigned char *touched, \
                            cl_contact_watch *wp)                                                \
    {                                                                                            \
        return contact_pairs(k, s, lo, hi, acc, own_lo, own_n, spill, touched, wp, periodic,     \
                             virial, planar, watching, 0);                                       \
    }                                                                                            \
    static void name##_sums(cl_sim *s, int64_t *acc, size_t c0, size_t c1, double *rate)         \
    {                                                                                            \
        cell_sums(s, acc, c0, c1, rate, virial, planar, watching);                               \
    }                                                                                            \
    static const contact_variant name = {name##_pairs, name##_sums, periodic,                    \
                                         virial,       planar,      watching};

/* A stage: the kernel with the watch on the steps that ask for it (sim.h: watch_due). */
#define CONTACT_KERNEL(name, periodic, virial, planar)                          \
    CONTACT_VARIANT(name##_quiet, periodic, virial, planar, 0)                  \
    CONTACT_VARIANT(name##_watched, periodic, virial, planar, 1)                \
    static void name(void *ctx, cl_sim *s)                                      \
    {                                                                           \
        contact_kernel(ctx, s, s->watch_due ? &name##_watched : &name##_quiet); \
    }
CONTACT_KERNEL(contact_open, 0, 0, 1)
CONTACT_KERNEL(contact_periodic, 1, 0, 1)
CONTACT_KERNEL(contact_open_virial, 0, 1, 1)
CONTACT_KERNEL(contact_periodic_virial, 1, 1, 1)
CONTACT_KERNEL(contact_sphere, 0, 0, 0)
CONTACT_KERNEL(contact_sphere_virial, 0, 1, 0)

static void contact_fini(void *ctx)
{
    contact_ctx *k = ctx;
    free(k->acc);
    free(k->touched);
    free(k->watch);
    free(k->rec);
    free(k);
}

int cl_contact_lanes = 0;

/* Whether the pair blocks run in eight lanes: where the processor has
 * AVX-512, unless cl_contact_lanes asks for four. */
static int contact_wide(void)
{
#ifdef CL_LANES8
    return cl_contact_lanes != 4 && cl_lanes8_usable();
#else
    return 0;
#endif
}

static int contact_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    static const cl_stage_fn kernels[3][2] = {{contact_open, contact_open_virial},
                                              {contact_periodic, contact_periodic_virial},
                                              {contact_sphere, contact_sphere_virial}};
    contact_ctx *k = calloc(1, sizeof *k);
    if (!k) return cl_fail(err, CL_ENOMEM, "out of memory");
    k->stiffness = s->scene->contact.stiffness;
    k->period = s->scene->channel.on ? s->scene->channel.period : 0.0;
    k->sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    k->wide = contact_wide();
    stage[CL_STAGE_FORCE] = kernels[k->sphere ? 2 : s->scene->channel.on != 0][s->want_virial != 0];
    *ctx = k;
    return 0;
}

const cl_effect_ops cl_effect_contact = {
    .version = CL_EFFECT_API_VERSION,
    .name = "contact",
    .needs = CL_NEEDS_NEIGHBOURS,
    .init = contact_init,
    .stage = {[CL_STAGE_FORCE] = contact_open},
    .fini = contact_fini,
};

static const cl_key contact_keys[] = {{"stiffness", CL_K_QTY, CL_DIM_PRESSURE, CL_POS, NULL, NULL,
                                       CL_SCENE_OFF(contact.stiffness), 0, "4 MPa", 0,
                                       "Hertz modulus Y"},
                                      {NULL}};

CL_EFFECT_SCENE(contact, "Hertzian repulsion between cells", contact_keys, NULL);
