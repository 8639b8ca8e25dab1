/* contact: Hertzian repulsion between overlapping cells (core/hertz.c),
 * over the Verlet half list. Four kernels are compiled from one body, for
 * open or periodic-in-y geometry and with or without the per-cell virial,
 * and init picks one: the inner loop carries no flag for either. */
#include "effects.h"
#include "../core/hertz.h"
#include "../core/vec3.h"
#include <stdlib.h>

typedef struct {
    double stiffness, period;
    int sphere;
} contact_ctx;

static inline void add_outer(double *W, const double r[3], const double f[3], double sign)
{
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) W[3 * a + b] += sign * r[a] * f[b];
}

static inline void contact_kernel(const contact_ctx *k, cl_sim *s, const int periodic, const int virial)
{
    cl_cells *c = &s->c;
    const cl_nlist *nl = &s->nl;
    const double d0 = s->d0, Y = k->stiffness;
    const double zhat[3] = {0.0, 0.0, 1.0};
    for (size_t i = 0; i < c->n; i++) {
        const double *xi = c->x + 3 * i, *ui = c->u + 3 * i;
        const double li = c->l[i];
        for (uint32_t m = nl->start[i]; m < nl->start[i + 1]; m++) {
            uint32_t j = nl->nbr[m];
            double r[3], xj[3];
            cl_sub(xi, c->x + 3 * j, r);
            if (periodic) r[1] = cl_min_image(r[1], k->period);
            double lim = 0.5 * (li + c->l[j]) + d0;
            if (cl_norm2(r) >= lim * lim) continue;
            cl_sub(xi, r, xj);
            cl_contact ct;
            if (!cl_hertz_pair(xi, ui, li, xj, c->u + 3 * j, c->l[j], d0, Y, k->sphere ? NULL : zhat, &ct)) continue;
            double ri[3], rj[3], tq[3];
            cl_sub(ct.c, xi, ri);
            cl_sub(ct.c, xj, rj);
            double *fi = c->f + 3 * i, *fj = c->f + 3 * j, *ti = c->t + 3 * i, *tj = c->t + 3 * j;
            for (int d = 0; d < 3; d++) { fi[d] += ct.f[d]; fj[d] -= ct.f[d]; }
            cl_cross(ri, ct.f, tq);
            for (int d = 0; d < 3; d++) ti[d] += tq[d];
            cl_cross(rj, ct.f, tq);
            for (int d = 0; d < 3; d++) tj[d] -= tq[d];
            if (virial) {
                add_outer(s->virial + 9 * i, ri, ct.f, 1.0);
                add_outer(s->virial + 9 * j, rj, ct.f, -1.0);
            }
        }
    }
}

static void contact_open(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 0, 0); }
static void contact_periodic(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 1, 0); }
static void contact_open_virial(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 0, 1); }
static void contact_periodic_virial(void *ctx, cl_sim *s) { contact_kernel(ctx, s, 1, 1); }

static void contact_fini(void *ctx) { free(ctx); }

static int contact_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    static const cl_stage_fn kernels[2][2] = {{contact_open, contact_open_virial}, {contact_periodic, contact_periodic_virial}};
    contact_ctx *k = malloc(sizeof *k);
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
