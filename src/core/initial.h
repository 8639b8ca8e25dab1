/* initial.h: initial conditions (one cell, a list, a ring, random cells).
 * Placement is drawn from (seed, cell id) like every other random number, so
 * the same scene and seed always start from the same cells. */
#ifndef CL_INITIAL_H
#define CL_INITIAL_H
#include "sim.h"

int cl_initial_place(cl_sim *s, cl_error *err);
/* The backbone length of a newborn cell: (l_d - d0)/2 with division on,
 * else 2 d0 (the scene's default initial.length). */
double cl_newborn_length(const cl_scene *sc);
#endif
