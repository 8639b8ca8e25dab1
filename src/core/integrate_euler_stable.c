/* integrate_euler_stable.c: explicit Euler whose dt is chosen after the
 * step's force evaluation: dt = safety * guards.stability / (fastest
 * contact rate), within [dt_min, dt_max]; one evaluation per step, no
 * repeats. First order; it spends small steps only where a stiff contact
 * needs them. */
#include "integrator.h"
#include "sim.h"

/* dt comes from the last step's fastest contact, before the forces (white
 * noise's variance depends on it); a contact that became stiffer since
 * makes the evaluation repeat at its own bound */
int cl_integrate_euler_stable(cl_sim *s, cl_error *err)
{
    (void)err;
    const cl_scene *sc = s->scene;
    const double lo = sc->integrator.dt_min, hi = sc->integrator.dt_max,
                 limit = sc->guards.stability, safety = sc->integrator.safety;
    for (;;) {
        double dt = cl_integrator_bounded_dt(s, s->dt, lo, hi);
        s->dt = dt;
        cl_sim_evaluate_forces(s);
        double rate = s->watch.rate, bound = rate > 0 ? safety * limit / rate : hi;
        if (dt * rate <= limit || dt <= lo * (1.0 + 1e-12)) {
            cl_integrator_euler_move(s, dt);
            s->draw++;
            s->dt_next = cl_clamp(bound < 2.0 * dt ? bound : 2.0 * dt, lo, hi);
            return 0;
        }
        s->draw++;
        s->guard.rejected++;
        s->dt = bound;
    }
}
