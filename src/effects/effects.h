/* effects.h: the effect tables and the scene compiler.
 * cl_scene_compile turns a decoded scene into a ready simulation: it adds
 * the stage functions of exactly the effects the scene lists (effects.def),
 * places the initial cells and builds the neighbour list. */
#ifndef CL_EFFECTS_H
#define CL_EFFECTS_H
#include "../core/sim.h"

#define CL_EFFECT(name, ops, enabled) extern const cl_effect_ops ops;
#include "effects.def"
#undef CL_EFFECT

int cl_scene_compile(cl_sim *s, const cl_scene *sc, cl_error *err);
/* Splits cell i into two daughters (division.c). */
void cl_cell_divide(cl_sim *s, size_t i);
/* NULL-terminated list of effect names, in effects.def order. */
const char *const *cl_effect_names(void);
#endif
