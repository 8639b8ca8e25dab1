/* contact: Hertzian repulsion between overlapping cells (core/hertz.c).
 * Two passes: every listed pair is computed once into a pair buffer, then
 * every cell gathers its pairs in ascending partner id (core/neighbour.h),
 * so its force, torque and virial do not depend on memory order or on the
 * list's rebuild times. Four kernels are compiled from one body, for open or
 * periodic-in-y geometry and with or without the per-cell virial, and init
 * picks one: the inner loops carry no flag for either. */
#include "effects.h"
#include "../core/hertz.h"
#include "../core/vec3.h"
#include <stdlib.h>

typedef struct {
    double f[3];   /* force on the pair's i */
    double ri[3];  /* contact point less x_i */
    double rj[3];  /* contact point less x_j (its image nearest i) */
    int on;
} pair_force;

typedef struct {
    double stiffness, period;
    int sphere;
    pair_force *pf;
    size_t cap;
} contact_ctx;

static inline void add_outer(double *W, const double r[3], const double f[3], double sign)
{
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) W[3 * a + b] += sign * r[a] * f[b];
}

static inline void contact_kernel(contact_ctx *k, cl_sim *s, const int periodic, const int virial)
{
    cl_cells *c = &s->c;
    const cl_nlist *nl = &s->nl;
    const double d0 = s->d0, Y = k->stiffness;
    const double zhat[3] = {0.0, 0.0, 1.0};
    if (nl->nnbr > k->cap) {
        size_t cap = nl->nnbr + nl->nnbr / 2 + 256;
        pair_force *pf = realloc(k->pf, cap * sizeof *pf);
        if (!pf) { s->failed_alloc = 1; return; }
        k->pf = pf;
        k->cap = cap;
    }
    for (size_t m = 0; m < nl->nnbr; m++) {
        uint32_t i = nl->pair_i[m], j = nl->nbr[m];
        const double *xi = c->x + 3 * i;
        pair_force *p = &k->pf[m];
        p->on = 0;
        double r[3], xj[3];
        cl_sub(xi, c->x + 3 * j, r);
        if (periodic) r[1] = cl_min_image(r[1], k->period);
        double lim = 0.5 * (c->l[i] + c->l[j]) + d0;
        if (cl_norm2(r) >= lim * lim) continue;
        cl_sub(xi, r, xj);
        cl_contact ct;
        if (!cl_hertz_pair(xi, c->u + 3 * i, c->l[i], xj, c->u + 3 * j, c->l[j], d0, Y, k->sphere ? NULL : zhat, &ct)) continue;
        p->on = 1;
        cl_copy(ct.f, p->f);
        cl_sub(ct.c, xi, p->ri);
        cl_sub(ct.c, xj, p->rj);
    }
    for (size_t i = 0; i < c->n; i++) {
        double *fi = c->f + 3 * i, *ti = c->t + 3 * i;
        for (uint32_t e = nl->inc_start[i]; e < nl->inc_start[i + 1]; e++) {
            uint32_t code = nl->inc[e];
            const pair_force *p = &k->pf[code >> 1];
            if (!p->on) continue;
            double sign = (code & 1) ? -1.0 : 1.0, tq[3];
            const double *arm = (code & 1) ? p->rj : p->ri;
            for (int d = 0; d < 3; d++) fi[d] += sign * p->f[d];
            cl_cross(arm, p->f, tq);
            for (int d = 0; d < 3; d++) ti[d] += sign * tq[d];
            if (virial) add_outer(s->virial + 9 * i, arm, p->f, sign);
        }
    }
}

static void contact_open(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 0, 0); }
static void contact_periodic(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 1, 0); }
static void contact_open_virial(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 0, 1); }
static void contact_periodic_virial(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 1, 1); }

static void contact_fini(void *ctx)
{
    contact_ctx *k = ctx;
    free(k->pf);
    free(k);
}

static int contact_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    static const cl_stage_fn kernels[2][2] = {{contact_open, contact_open_virial}, {contact_periodic, contact_periodic_virial}};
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
