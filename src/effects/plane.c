/* plane: confinement to the x-y plane. Forces lose their z component and
 * torques keep only theirs, so positions and axes stay in the plane exactly
 * under the Euler step; nothing needs re-projecting. */
#include "effects.h"
#include "../core/threads.h"

static void plane_constrain(void *ctx, cl_sim *s)
{
    (void)ctx;
    cl_cells *c = &s->c;
    const int nt = cl_threads_for(c->n);
    CL_FOR_CELLS(i, c->n, {
        c->f[3 * i + 2] = 0.0;
        c->t[3 * i] = 0.0;
        c->t[3 * i + 1] = 0.0;
    });
}

const cl_effect_ops cl_effect_plane = {
    .version = CL_EFFECT_API_VERSION,
    .name = "plane",
    .stage = {[CL_STAGE_CONSTRAIN] = plane_constrain},
};
