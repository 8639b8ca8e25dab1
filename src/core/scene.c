/* scene.c: what is computed from a decoded scene (scene.h), and the two calls
 * through which an effect's scene check reaches the decoder (scene_key.h; a
 * message is cut at 700 bytes). No decoding happens here. cl_scene_free
 * frees only the initial cell list, the one thing a scene holds on the heap. */
#include "scene.h"
#include "cells.h"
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

long cl_scene_initial_count(const cl_scene *sc)
{
    switch (sc->initial.kind) {
        case CL_INIT_SINGLE: return 1;
        case CL_INIT_LIST: return sc->initial.ncells;
        default: return sc->initial.count;
    }
}

/* The initial length of cell i (i < cl_scene_initial_count). */
static double initial_length(const cl_scene *sc, long i)
{
    return sc->initial.kind == CL_INIT_LIST ? sc->initial.cells[i].length : sc->initial.length;
}

double cl_scene_initial_coverage(const cl_scene *sc)
{
    const double ref = cl_scene_reference_area(sc);
    if (!(ref > 0.0)) return 0.0;
    double area = 0.0;
    for (long i = 0, n = cl_scene_initial_count(sc); i < n; i++)
        area += cl_cell_area(initial_length(sc, i), sc->cells.diameter);
    return area / ref;
}

int cl_scene_grows(const cl_scene *sc) { return sc->growth.on && sc->growth.rate > 0.0; }

/* The cells a backbone of length l ends as, dividing while longer than ld. */
static double pieces_of(double l, double ld, double d0)
{
    double n = 1.0;
    while (l > ld) {
        l = 0.5 * (l - d0);
        n *= 2.0;
    }
    return n;
}

double cl_scene_most_cells_without_growth(const cl_scene *sc)
{
    const long n = cl_scene_initial_count(sc);
    if (!sc->division.on) return (double)n;
    double most = 0.0;
    for (long i = 0; i < n; i++)
        most += pieces_of(initial_length(sc, i), sc->division.length, sc->cells.diameter);
    return most;
}

double cl_scene_slowest_lifetime(const cl_scene *sc)
{
    if (!cl_scene_grows(sc)) return INFINITY;
    return (sc->division.length + sc->cells.diameter) /
           (2.0 * sc->growth.rate * (1.0 - sc->growth.spread));
}

int cl_scene_stops_on_growth_only(const cl_scene *sc)
{
    return sc->stop.time == 0 && sc->stop.steps == 0;
}
