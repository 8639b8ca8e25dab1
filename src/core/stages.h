/* stages.h: running the effects' stage functions over a simulation.
 * It sits below both of its callers, the step loop (sim.c) and the
 * integrators (integrate_*.c), and calls neither: an integrator asks it
 * for the forces at the state it has moved the cells to, and for the
 * neighbour list to catch up with them. */
#ifndef CL_STAGES_H
#define CL_STAGES_H

typedef struct cl_sim cl_sim;
struct cl_jacobian;
typedef void (*cl_stage_fn)(void *ctx, cl_sim *sim);
typedef enum {
    CL_STAGE_FORCE,
    CL_STAGE_CONSTRAIN,
    CL_STAGE_GROW,
    CL_STAGE_TOPOLOGY,
    CL_STAGE_POST,
    CL_NSTAGES
} cl_stage;

/* Runs every stage function the scene's effects registered for st. */
void cl_stages_run(cl_sim *s, cl_stage st);
/* Zeroes forces, torques and virials and runs the FORCE and CONSTRAIN
 * stages at the current state (s->watch records the contacts when
 * s->watch_due). */
void cl_sim_evaluate_forces(cl_sim *s);
/* The same, with each contact's linearisation recorded into J (emptied
 * first; J->failed when out of memory). */
void cl_sim_evaluate_linearised(cl_sim *s, struct cl_jacobian *J);
/* Brings the neighbour list up to date (refreshes the cells that moved too far). */
void cl_sim_refresh_neighbours(cl_sim *s);
#endif
