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
 * Four kernels are compiled from one body, for open or periodic-in-y
 * geometry and with or without the per-cell virial, and init picks one:
 * the inner loop carries no flag for either. */
#include "effects.h"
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
    int64_t *acc; /* per thread, per cell: F (3), torque (3), the rate when watching, then W (9)
                     with the virial */
    size_t cap;
    cl_contact_watch *watch; /* per thread */
    size_t nwatch;
} contact_ctx;

/* to fixed point; the caller has checked the magnitude */
static inline int64_t fx(double v) { return (int64_t)llrint(v * FX_SCALE); }

/* The pairs m in [lo, hi) into one thread's accumulators. Returns 1 on a
 * force too large for the fixed-point sums. */
static inline int contact_pairs(const contact_ctx *k, cl_sim *s, size_t lo, size_t hi, int64_t *acc,
                                cl_contact_watch *wp, const int periodic, const int virial,
                                const int watching, const int linearise)
{
    const cl_cells *c = &s->c;
    const cl_nlist *nl = &s->nl;
    const double d0 = s->d0, Y = k->stiffness, drag = s->drag;
    const double zhat[3] = {0.0, 0.0, 1.0};
    const size_t vo = watching ? 7 : 6, width = vo + (virial ? 9 : 0);
    cl_contact_watch watch = *wp;
    int overflow = 0;
    for (size_t m = lo; m < hi; m++) {
        uint32_t i = nl->pair_i[m], j = nl->pair_j[m];
        if (i & CL_NL_DEAD) continue;
        if (c->id[i] > c->id[j]) {
            uint32_t t = i;
            i = j;
            j = t;
        }
        const double *xi = c->x + 3 * i;
        double r[3], xj[3];
        cl_sub(xi, c->x + 3 * j, r);
        if (periodic) r[1] = cl_min_image(r[1], k->period);
        double lim = 0.5 * (c->l[i] + c->l[j]) + d0;
        if (cl_norm2(r) >= lim * lim) continue;
        cl_sub(xi, r, xj);
        cl_contact ct;
        if (!cl_hertz_pair_inline(xi, c->u + 3 * i, c->l[i], xj, c->u + 3 * j, c->l[j], d0, Y,
                                  k->sphere ? NULL : zhat, &ct))
            continue;
        double ri[3], rj[3], ti[3], tj[3];
        cl_sub(ct.c, xi, ri);
        cl_sub(ct.c, xj, rj);
        /* every sum term is at most |F| (1 + the longer lever arm) = bound;
         * bound^2 <= 2 |F|^2 (1 + lever^2) decides without a square root
         * unless the force is near the limit */
        double lri = cl_norm2(ri), lrj = cl_norm2(rj), lev2 = lri > lrj ? lri : lrj,
               f2 = cl_norm2(ct.f);
        if (!(2.0 * f2 * (1.0 + lev2) < FX_LIMIT * FX_LIMIT) &&
            !(sqrt(f2) * (1.0 + sqrt(lev2)) < FX_LIMIT)) {
            overflow = 1;
            continue;
        }
        cl_cross(ri, ct.f, ti);
        cl_cross(rj, ct.f, tj);
        int64_t *ai = acc + width * i, *aj = acc + width * j;
        const double fm = watching || linearise ? cl_norm(ct.f) : 0.0;
        if (watching) {
            double li = c->l[i], lj = c->l[j], fm2 = fm * fm, li3 = li * li * li,
                   lj3 = lj * lj * lj;
            double num = 1.5 * fm *
                         ((li * li * fm2 + 12.0 * cl_norm2(ti)) * lj3 +
                          (lj * lj * fm2 + 12.0 * cl_norm2(tj)) * li3);
            double den = fm2 * ct.h * li3 * lj3 * drag;
            double rate = den > 0.0 && num < FX_LIMIT * den ? num / den : FX_LIMIT;
            ai[6] += fx(rate);
            aj[6] += fx(rate);
            if (rate > watch.pair_rate) {
                watch.pair_rate = rate;
                watch.pair_overlap = ct.h;
                watch.pair_i = c->id[i];
                watch.pair_j = c->id[j];
            }
            if (ct.h > watch.overlap) {
                watch.overlap = ct.h;
                watch.overlap_i = c->id[i];
                watch.overlap_j = c->id[j];
            }
        }
        if (linearise && fm > 0.0) {
            double N[3] = {ct.f[0] / fm, ct.f[1] / fm, ct.f[2] / fm};
            cl_sim_record_contact(s, i, j, 1.5 * fm / ct.h, N, ri, rj);
        }
        for (int d = 0; d < 3; d++) {
            int64_t f = fx(ct.f[d]);
            ai[d] += f;
            aj[d] -= f;
            ai[3 + d] += fx(ti[d]);
            aj[3 + d] -= fx(tj[d]);
        }
        if (virial)
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                    ai[vo + 3 * a + b] += fx(ri[a] * ct.f[b]);
                    aj[vo + 3 * a + b] -= fx(rj[a] * ct.f[b]);
                }
    }
    *wp = watch;
    return overflow;
}

/* Threads (core/threads.h) each take a contiguous share of the pairs into
 * their own accumulators, which are then added per cell: integer sums, so
 * the forces do not depend on the thread count. Each thread's watch keeps
 * its share's first maximum, and merging them in thread order keeps the
 * first maximum over all pairs, as one thread would. The implicit step's
 * linearisation is recorded on one thread. */
static inline void contact_kernel(contact_ctx *k, cl_sim *s, const int periodic, const int virial,
                                  const int watching)
{
    cl_cells *c = &s->c;
    const size_t n = c->n, npairs = s->nl.npairs;
    const size_t vo = watching ? 7 : 6, width = vo + (virial ? 9 : 0);
    double *rate = cl_sim_contact_rates(s);
    if (watching && !rate) {
        s->failed_alloc = 1;
        return;
    }
    const int linearise = cl_sim_linearising(s);
    int nt = linearise ? 1 : cl_threads_for(n);
    if ((size_t)nt > k->nwatch) {
        cl_contact_watch *w = realloc(k->watch, (size_t)nt * sizeof *w);
        if (!w) {
            s->failed_alloc = 1;
            return;
        }
        k->watch = w;
        k->nwatch = (size_t)nt;
    }
    const size_t slice = n * width;
    if ((size_t)nt * slice > k->cap) {
        size_t cap = (size_t)nt * (slice + slice / 2 + 64);
        free(k->acc);
        k->acc = malloc(cap * sizeof *k->acc);
        if (!k->acc) {
            k->cap = 0;
            s->failed_alloc = 1;
            return;
        }
        k->cap = cap;
    }
    int64_t *acc = k->acc;
    int overflow = 0;
    if (nt == 1) {
        memset(acc, 0, slice * sizeof *acc);
        k->watch[0] = s->watch;
        overflow = contact_pairs(k, s, 0, npairs, acc, &k->watch[0], periodic, virial, watching,
                                 linearise);
    } else {
#pragma omp parallel num_threads(nt) reduction(| : overflow)
        {
            int t = cl_thread_id(), nthr = cl_thread_count();
            int64_t *mine = acc + (size_t)t * slice;
            memset(mine, 0, slice * sizeof *mine);
            k->watch[t] = s->watch;
#pragma omp barrier
            size_t lo = npairs * (size_t)t / (size_t)nthr,
                   hi = npairs * (size_t)(t + 1) / (size_t)nthr;
            overflow |=
                contact_pairs(k, s, lo, hi, mine, &k->watch[t], periodic, virial, watching, 0);
#pragma omp barrier
#pragma omp for schedule(static)
            for (size_t i = 0; i < n; i++) {
                int64_t *a = acc + width * i;
                for (int u = 1; u < nthr; u++) {
                    const int64_t *b = acc + (size_t)u * slice + width * i;
                    for (size_t q = 0; q < width; q++) a[q] += b[q];
                }
            }
#pragma omp single
            nt = nthr;
        }
    }
    cl_contact_watch watch = k->watch[0];
    for (int t = 1; t < nt; t++) {
        const cl_contact_watch *w = &k->watch[t];
        if (w->pair_rate > watch.pair_rate) {
            watch.pair_rate = w->pair_rate;
            watch.pair_overlap = w->pair_overlap;
            watch.pair_i = w->pair_i;
            watch.pair_j = w->pair_j;
        }
        if (w->overlap > watch.overlap) {
            watch.overlap = w->overlap;
            watch.overlap_i = w->overlap_i;
            watch.overlap_j = w->overlap_j;
        }
    }
    int nc = cl_threads_for(n);
#pragma omp parallel for num_threads(nc) schedule(static) if (nc > 1)
    for (size_t i = 0; i < n; i++) {
        const int64_t *a = acc + width * i;
        for (int d = 0; d < 3; d++) {
            c->f[3 * i + d] += (double)a[d] / FX_SCALE;
            c->t[3 * i + d] += (double)a[3 + d] / FX_SCALE;
        }
        if (virial)
            for (int q = 0; q < 9; q++) s->virial[9 * i + q] += (double)a[vo + q] / FX_SCALE;
        if (watching) rate[i] += (double)a[6] / FX_SCALE;
    }
    if (overflow) s->overflow = 1;
    s->watch = watch;
}

/* the watch is computed on the steps that ask for it (sim.h: watch_due) */
#define WATCHED(name, periodic, virial)                                \
    static void name(void *ctx, cl_sim *s)                             \
    {                                                                  \
        if (s->watch_due) contact_kernel(ctx, s, periodic, virial, 1); \
        else contact_kernel(ctx, s, periodic, virial, 0);              \
    }
WATCHED(contact_open, 0, 0)
WATCHED(contact_periodic, 1, 0)
WATCHED(contact_open_virial, 0, 1)
WATCHED(contact_periodic_virial, 1, 1)

static void contact_fini(void *ctx)
{
    contact_ctx *k = ctx;
    free(k->acc);
    free(k->watch);
    free(k);
}

static int contact_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    static const cl_stage_fn kernels[2][2] = {{contact_open, contact_open_virial},
                                              {contact_periodic, contact_periodic_virial}};
    contact_ctx *k = calloc(1, sizeof *k);
    if (!k) return cl_fail(err, CL_ENOMEM, "out of memory");
    k->stiffness = s->scene->contact.stiffness;
    k->period = s->scene->channel.on ? s->scene->channel.period : 0.0;
    k->sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    stage[CL_STAGE_FORCE] = kernels[s->scene->channel.on != 0][s->want_virial != 0];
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
