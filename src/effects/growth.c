/* growth: dl/dt = g, each cell at its own rate (drawn at birth). */
#include "../core/threads.h"
#include "effects.h"

static void grow(void *ctx, cl_sim *s)
{
    (void)ctx;
    cl_cells *c = &s->c;
    double dt = s->dt;
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(i, c->n, c->l[i] += dt * c->g[i];);
}

const cl_effect_ops cl_effect_growth = {
    .version = CL_EFFECT_API_VERSION,
    .name = "growth",
    .stage = {[CL_STAGE_GROW] = grow},
};
