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

/* How far in x the initial cells reach: a ring's or a region's radius, else
 * each cell's |x|. Returns the first at or beyond the outlets, or -1. */
static double first_past_outlet(const cl_scene *sc)
{
    const int list = sc->initial.kind == CL_INIT_LIST;
    const int own = list || sc->initial.kind == CL_INIT_SINGLE;
    int n = list ? sc->initial.ncells : 1;
    for (int i = 0; i < n; i++) {
        const double *x = list ? sc->initial.cells[i].x : sc->initial.position;
        double xr = own ? fabs(x[0]) : sc->initial.radius;
        if (xr >= sc->channel.outlet) return xr;
    }
    return -1.0;
}

static int channel_check(cl_scene *sc, const cl_scene_check *c)
{
    if (sc->surface.kind == CL_SURFACE_SPHERE)
        return cl_check_fail(c, "effects.channel",
                             "a channel (with outlets) needs surface.kind: plane, not sphere");
    double xr = first_past_outlet(sc);
    if (xr >= 0.0)
        return cl_check_fail(c, "effects.channel.outlet",
                             "initial cells reach x = %g um, beyond the outlets at +-%g um", xr,
                             sc->channel.outlet);
    /* a cell must not meet its own periodic image */
    double tip_to_tip = cl_scene_longest_cell(sc) + sc->cells.diameter;
    if (sc->channel.period <= 2.0 * tip_to_tip)
        return cl_check_fail(c, "effects.channel.width",
                             "channel width %g um must exceed twice the longest cell's tip-to-tip "
                             "length (%g um)",
                             sc->channel.period, 2.0 * tip_to_tip);
    return 0;
}

static const cl_key channel_keys[] = {
    {"width", CL_K_QTY, CL_DIM_LENGTH, CL_POS, NULL, NULL, CL_SCENE_OFF(channel.period), 0, NULL, 1,
     "period L_y of the channel in y"},
    {"outlet", CL_K_QTY, CL_DIM_LENGTH, CL_POS, NULL, NULL, CL_SCENE_OFF(channel.outlet), 0, NULL,
     1, "outlets at x = +-x_o remove cells"},
    {NULL}};

CL_EFFECT_SCENE(channel, "flat channel: periodic in y, outlets at +-x_o", channel_keys,
                channel_check);
