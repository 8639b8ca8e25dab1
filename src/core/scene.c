#include "scene.h"
#include <math.h>
#include <stdlib.h>

void cl_scene_free(cl_scene *s)
{
    free(s->initial.cells);
    s->initial.cells = NULL;
    s->initial.ncells = 0;
}

double cl_scene_reference_area(const cl_scene *s)
{
    if (s->surface.kind == CL_SURFACE_SPHERE) return 4.0 * M_PI * s->surface.radius * s->surface.radius;
    if (s->wall.on) return M_PI * s->wall.radius * s->wall.radius;
    if (s->channel.on) return 2.0 * s->channel.outlet * s->channel.period;
    return 0.0;
}
