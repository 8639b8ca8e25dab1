/* integrate_euler.c: explicit Euler at a fixed dt, x1 = x0 + dt v(x0); the
 * paper's scheme, first order; one force evaluation per step. */
#include "integrator.h"
#include "sim.h"

int cl_integrate_euler(cl_sim *s, cl_error *err)
{
    (void)err;
    cl_sim_evaluate_forces(s);
    cl_integrator_euler_move(s, s->dt);
    s->draw++;
    s->dt_next = s->dt;
    return 0;
}
