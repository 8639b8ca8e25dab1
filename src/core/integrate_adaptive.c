/* integrate_adaptive.c: Heun (integrate_heun.c) with the Euler predictor
 * as its embedded lower-order solution, whose distance is the error
 * estimate. A step is kept when err <= tolerance and dt * (fastest contact
 * rate) stays within guards.stability; otherwise it is repeated from the
 * same state at a smaller dt, with fresh random draws. Next step:
 * dt * clamp(0.9 sqrt(tol/err), 0.2, 2), at most `safety` times the
 * stability bound, within [dt_min, dt_max]. */
#include "integrator.h"
#include "sim.h"
#include <math.h>

/* The next step after one of dt with error estimate e. */
static double next_dt(const cl_scene *sc, double dt, double e, double rate)
{
    const double limit = sc->guards.stability, safety = sc->integrator.safety;
    double grow = e > 0 ? cl_clamp(0.9 * sqrt(sc->integrator.tolerance / e), 0.2, 2.0) : 2.0;
    double next = dt * grow;
    if (rate > 0 && next > safety * limit / rate) next = safety * limit / rate;
    return cl_clamp(next, sc->integrator.dt_min, sc->integrator.dt_max);
}

int cl_integrate_adaptive(cl_sim *s, cl_error *err)
{
    const cl_scene *sc = s->scene;
    if (cl_heun_reserve(s) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for the integrator");
    const double lo = sc->integrator.dt_min, hi = sc->integrator.dt_max,
                 limit = sc->guards.stability;
    const double tol = sc->integrator.tolerance;
    for (;;) {
        double dt = cl_integrator_bounded_dt(s, s->dt, lo, hi);
        s->dt = dt;
        cl_sim_evaluate_forces(s);
        double e = cl_heun_move(s, dt);
        s->draw++;
        double rate = s->watch.rate;
        double next = next_dt(sc, dt, e, rate);
        int floor = dt <= lo * (1.0 + 1e-12);
        if ((e <= tol && dt * rate <= limit) || floor || !isfinite(e)) {
            if (e > tol) s->guard.floored++;
            s->dt_next = next;
            return 0;
        }
        cl_heun_restore(s);
        s->guard.rejected++;
        s->dt = next < dt ? next : 0.5 * dt;
    }
}
