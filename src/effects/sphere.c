/* sphere: cells attached by their centres to a sphere of radius R.
 * Forces are projected onto the tangent plane and torques onto the normal
 * before the move; afterwards centres go back to |x| = R and axes into the
 * tangent plane (which also places newborn daughters on the surface). */
#include "../core/threads.h"
#include "effects.h"
#include "../core/surface.h"
#include "../core/vec3.h"

static int sphere_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    (void)err;
    (void)stage;
    *ctx = (void *)&s->scene->surface.radius;
    return 0;
}

/* Cells in blocks of SPHERE_BLOCK, split between threads, each block in
 * lanes (core/surface.h). */
#define SPHERE_BLOCK 256

static void sphere_constrain(void *ctx, cl_sim *s)
{
    (void)ctx;
    cl_cells *c = &s->c;
    const size_t n = c->n, nblocks = (n + SPHERE_BLOCK - 1) / SPHERE_BLOCK;
    const int nt = cl_threads_for(n);
    CL_FOR_CELLS(bk, nblocks, {
        size_t lo = bk * SPHERE_BLOCK, m = n - lo < SPHERE_BLOCK ? n - lo : SPHERE_BLOCK;
        cl_sphere_tangent_cells(c->x + 3 * lo, c->f + 3 * lo, c->t + 3 * lo, m);
    });
}

static void sphere_project_all(void *ctx, cl_sim *s)
{
    double R = *(const double *)ctx;
    cl_cells *c = &s->c;
    const size_t n = c->n, nblocks = (n + SPHERE_BLOCK - 1) / SPHERE_BLOCK;
    const int nt = cl_threads_for(n);
    CL_FOR_CELLS(bk, nblocks, {
        size_t lo = bk * SPHERE_BLOCK, m = n - lo < SPHERE_BLOCK ? n - lo : SPHERE_BLOCK;
        cl_sphere_project_cells(c->x + 3 * lo, c->u + 3 * lo, m, R);
    });
}

const cl_effect_ops cl_effect_sphere = {
    .version = CL_EFFECT_API_VERSION,
    .name = "sphere",
    .init = sphere_init,
    .stage = {[CL_STAGE_CONSTRAIN] = sphere_constrain, [CL_STAGE_POST] = sphere_project_all},
};
