/* velocity_average: an observer, not a force. Keeps per-cell running
 * averages of the velocity and angular velocity over the window tau of
 * analysis.velocity_window (an exponential moving average updated every
 * step: va += (dt/tau)(v - va)), so that analysed velocities and rotation
 * rates are those of the coarse-grained flow rather than of one step's
 * jitter. Compiled in only when a scene's analysis asks for velocity or
 * strain with a window. */
#include "effects.h"

static int average_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    (void)stage;
    (void)err;
    *ctx = (void *)&s->scene->analysis.velocity_window;
    return 0;
}

static void average(void *ctx, cl_sim *s)
{
    double a = s->dt / *(const double *)ctx;
    if (a > 1.0) a = 1.0;
    cl_cells *c = &s->c;
    for (size_t k = 0; k < 3 * c->n; k++) {
        c->va[k] += a * (c->v[k] - c->va[k]);
        c->wa[k] += a * (c->w[k] - c->wa[k]);
    }
}

const cl_effect_ops cl_effect_velocity_average = {
    .version = CL_EFFECT_API_VERSION,
    .name = "velocity_average",
    .init = average_init,
    .stage = {[CL_STAGE_GROW] = average},
};
