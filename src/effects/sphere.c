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

static void sphere_constrain(void *ctx, cl_sim *s)
{
    (void)ctx;
    cl_cells *c = &s->c;
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(i, c->n, {
        double *x = c->x + 3 * i, *f = c->f + 3 * i, *t = c->t + 3 * i;
        double n[3] = {x[0], x[1], x[2]};
        cl_scale(1.0 / cl_norm(n), n);
        cl_axpy(f, -cl_dot(f, n), n, f);
        double tn = cl_dot(t, n);
        t[0] = tn * n[0];
        t[1] = tn * n[1];
        t[2] = tn * n[2];
    });
}

static void sphere_project_all(void *ctx, cl_sim *s)
{
    double R = *(const double *)ctx;
    cl_cells *c = &s->c;
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(i, c->n, cl_sphere_project(c->x + 3 * i, c->u + 3 * i, R););
}

const cl_effect_ops cl_effect_sphere = {
    .version = CL_EFFECT_API_VERSION,
    .name = "sphere",
    .init = sphere_init,
    .stage = {[CL_STAGE_CONSTRAIN] = sphere_constrain, [CL_STAGE_POST] = sphere_project_all},
};
