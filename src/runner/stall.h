/* stall.h: the bound on a run that makes no progress towards its stop.
 * Only a scene whose stops are all on cells or coverage can run for ever:
 * stop.time and stop.steps are met in a bounded number of steps (every
 * step advances t by dt, and a variable step never goes below dt_min).
 * Progress towards stop.cells is a new largest cell count; towards
 * stop.coverage, the coverage up by a thousandth (CL_STALL_COVERAGE_GAIN)
 * on its value at the last progress. A run none of whose stops has
 * progressed for guards.no_progress lifetimes of the slowest newborn
 * (cl_scene_slowest_lifetime) of simulated time fails, as does one that can
 * never progress again (no cells left; no growth and no cell longer than
 * l_d). Simulated time, not the wall clock, so that where a run stops does
 * not depend on the machine, and a resumed run stops where an
 * uninterrupted one does (the mark is part of the checkpoint). */
#ifndef CL_STALL_H
#define CL_STALL_H
#include "../core/error.h"
#include "../core/sim.h"
#include <stdint.h>

#define CL_STALL_COVERAGE_GAIN 1e-3

/* The last progress: when, the largest count and the coverage then. */
typedef struct {
    double t; /* h */
    uint64_t cells; /* 0: not marked yet */
    double coverage;
} cl_stall_mark;

/* The simulated time without progress after which a run fails, h
 * (INFINITY where the scene does not grow, or has a stop on time or steps). */
double cl_stall_window(const cl_scene *sc);
/* Marks the state now as the last progress. */
void cl_stall_mark_now(cl_stall_mark *m, const cl_sim *s, double cov);
/* Moves the mark when this state progressed towards a stop; 1 if it did. */
int cl_stall_progressed(cl_stall_mark *m, const cl_scene *sc, const cl_sim *s, double cov);
/* After a step that met no stop: moves the mark, and fails with CL_ESTALL
 * saying why when the run can no longer reach its stop. */
int cl_stall_check(cl_stall_mark *m, const cl_sim *s, double cov, cl_error *err);
#endif
