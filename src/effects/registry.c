/* registry.c: the scene compiler and the table of the effects' scene parts
 * (effects.h). The effects effects.def turns on for a scene are sorted by
 * their order number (stably: equal numbers keep the file's order) and added;
 * then the cells are placed and the simulation made ready. On any failure the
 * half-built simulation is freed: the caller has nothing to clean up. */
#include "effects.h"
#include "../core/initial.h"

const cl_effect_scene *const cl_effect_scenes[] = {
#define CL_EFFECT(name, order, enabled)
#define CL_SCENE_EFFECT(name, order) &cl_effect_##name##_scene,
#include "effects.def"
#undef CL_EFFECT
#undef CL_SCENE_EFFECT
    NULL};

typedef struct {
    int order;
    const cl_effect_ops *ops;
} staged;

enum {
#define CL_EFFECT(name, order, enabled) CL_EFFECT_INDEX_##name,
#define CL_SCENE_EFFECT(name, order) CL_EFFECT_INDEX_##name,
#include "effects.def"
#undef CL_EFFECT
#undef CL_SCENE_EFFECT
    CL_NEFFECTS
};

/* The effects the scene turns on, in the order their stages run. */
static int effects_on(const cl_scene *sc, staged out[CL_NEFFECTS])
{
    int n = 0;
#define CL_EFFECT(name, order, enabled) \
    if (enabled) out[n++] = (staged){order, &cl_effect_##name};
#define CL_SCENE_EFFECT(name, order) CL_EFFECT(name, order, sc->name.on)
#include "effects.def"
#undef CL_EFFECT
#undef CL_SCENE_EFFECT
    for (int a = 1; a < n; a++) {
        staged v = out[a];
        int q = a;
        for (; q > 0 && out[q - 1].order > v.order; q--) out[q] = out[q - 1];
        out[q] = v;
    }
    return n;
}

int cl_scene_compile(cl_sim *s, const cl_scene *sc, cl_error *err)
{
    int rc = cl_sim_init(s, sc, err);
    if (rc) return rc;
    staged on[CL_NEFFECTS];
    int n = effects_on(sc, on);
    for (int i = 0; i < n; i++)
        if ((rc = cl_sim_add_effect(s, on[i].ops, err)) != 0) goto fail;
    if ((rc = cl_initial_place(s, err)) != 0) goto fail;
    if ((rc = cl_sim_ready(s, err)) != 0) goto fail;
    return 0;
fail:
    cl_sim_free(s);
    return rc;
}
