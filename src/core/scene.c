/* scene.c: what is computed from a decoded scene (scene.h), and the two calls
 * through which an effect's scene check reaches the decoder (scene_key.h; a
 * message is cut at 700 bytes). No decoding happens here. cl_scene_free
 * frees only the initial cell list, the one thing a scene holds on the heap. */
#include "scene.h"
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void cl_scene_free(cl_scene *s)
{
    free(s->initial.cells);
    s->initial.cells = NULL;
    s->initial.ncells = 0;
}

double cl_scene_reference_area(const cl_scene *s)
{
    if (s->surface.kind == CL_SURFACE_SPHERE)
        return 4.0 * M_PI * s->surface.radius * s->surface.radius;
    if (s->wall.on) return M_PI * s->wall.radius * s->wall.radius;
    if (s->channel.on) return 2.0 * s->channel.outlet * s->channel.period;
    return 0.0;
}

int cl_check_given(const cl_scene_check *c, const char *path) { return c->given(c->decoder, path); }

int cl_check_fail(const cl_scene_check *c, const char *path, const char *fmt, ...)
{
    char msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return c->fail(c->decoder, path, msg);
}

double cl_scene_longest_cell(const cl_scene *sc)
{
    double l = 0.0;
    if (sc->division.on) l = sc->division.length;
    if (sc->initial.kind == CL_INIT_LIST) {
        for (int i = 0; i < sc->initial.ncells; i++)
            if (sc->initial.cells[i].length > l) l = sc->initial.cells[i].length;
    } else if (sc->initial.length > l) {
        l = sc->initial.length;
    }
    return l;
}
