#include "effects.h"
#include "../core/initial.h"

int cl_scene_compile(cl_sim *s, const cl_scene *sc, cl_error *err)
{
    int rc = cl_sim_init(s, sc, err);
    if (rc) return rc;
#define CL_EFFECT(name, ops, enabled) \
    if ((enabled) && (rc = cl_sim_add_effect(s, &ops, err)) != 0) goto fail;
#include "effects.def"
#undef CL_EFFECT
    if ((rc = cl_initial_place(s, err)) != 0) goto fail;
    if ((rc = cl_sim_ready(s, err)) != 0) goto fail;
    return 0;
fail:
    cl_sim_free(s);
    return rc;
}

const char *const *cl_effect_names(void)
{
    static const char *const names[] = {
#define CL_EFFECT(name, ops, enabled) #name,
#include "effects.def"
#undef CL_EFFECT
        NULL};
    return names;
}
