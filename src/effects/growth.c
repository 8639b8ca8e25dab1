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

static const cl_key growth_keys[] = {
    {"rate", CL_K_QTY, CL_DIM_SPEED, CL_NONNEG, NULL, NULL, CL_SCENE_OFF(growth.rate), 0, "3 um/h",
     0, "mean elongation rate g0"},
    {"spread", CL_K_NUMBER, 0, 0.0, 1.0, 0, 1, NULL, NULL, CL_SCENE_OFF(growth.spread), 0, "0.5", 0,
     "relative half-width w: each newborn's rate is uniform in [g0(1-w), g0(1+w)]"},
    {NULL}};

CL_EFFECT_SCENE(growth, "cells elongate: dl/dt = g", growth_keys, NULL);
