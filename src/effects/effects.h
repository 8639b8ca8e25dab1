/* effects.h: the effect tables and the scene compiler.
 * cl_scene_compile turns a decoded scene into a ready simulation: it adds
 * the stage functions of exactly the effects the scene lists (effects.def),
 * places the initial cells and builds the neighbour list.
 * cl_effect_scenes lists the effects' parts of the scene file, which the
 * scene decoder reads (input/scene_schema.c). */
#ifndef CL_EFFECTS_H
#define CL_EFFECTS_H
#include "../core/scene_key.h"
#include "../core/sim.h"

#define CL_EFFECT(name, order, enabled) extern const cl_effect_ops cl_effect_##name;
#define CL_SCENE_EFFECT(name, order)             \
    extern const cl_effect_ops cl_effect_##name; \
    extern const cl_effect_scene cl_effect_##name##_scene;
#include "effects.def"
#undef CL_EFFECT
#undef CL_SCENE_EFFECT

/* An effect's part of the scene (in its own file): the map effects.<name>
 * with its help text, its keys (a cl_key table) and its check (or NULL). */
#define CL_EFFECT_SCENE(name, doc, keys, check)                                                \
    const cl_effect_scene cl_effect_##name##_scene = {#name, doc, keys, CL_SCENE_OFF(name.on), \
                                                      check}

/* The effects the scene file lists, in effects.def order, ending with NULL. */
extern const cl_effect_scene *const cl_effect_scenes[];

int cl_scene_compile(cl_sim *s, const cl_scene *sc, cl_error *err);
/* The contact kernel's pair lanes for the simulations initialised after it
 * is set (contact.c): 0, eight where the processor has AVX-512 and four
 * otherwise; 4, four; 8, eight where the processor has AVX-512. For the
 * tests that check each width against the scalar path. */
extern int cl_contact_lanes;
/* Splits cell i into two daughters (division.c). */
void cl_cell_divide(cl_sim *s, size_t i);
#endif
