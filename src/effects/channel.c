/* channel: a flat channel, periodic in y with period L_y (contacts use the
 * minimum image, see contact.c), open at outlets x = +-x_o: a cell whose
 * centre passes an outlet is removed and counted in sim->removed. */
#include "effects.h"
#include "../core/neighbour.h"
#include <math.h>

static void remove_past_outlets(void *ctx, cl_sim *s)
{
    (void)ctx;
    const double xo = s->scene->channel.outlet;
    cl_cells *c = &s->c;
    for (size_t k = c->n; k-- > 0;) {
        if (fabs(c->x[3 * k]) > xo) cl_sim_remove_cell(s, k);
    }
}

static void wrap_y(void *ctx, cl_sim *s)
{
    (void)ctx;
    double L = s->scene->channel.period;
    cl_cells *c = &s->c;
    for (size_t i = 0; i < c->n; i++) {
        double y = c->x[3 * i + 1];
        if (y < -0.5 * L || y >= 0.5 * L) c->x[3 * i + 1] = y - L * floor(y / L + 0.5);
    }
}

const cl_effect_ops cl_effect_channel = {
    .version = CL_EFFECT_API_VERSION,
    .name = "channel",
    .stage = {[CL_STAGE_TOPOLOGY] = remove_past_outlets, [CL_STAGE_POST] = wrap_y},
};
