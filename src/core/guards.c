/* guards.c: the checks that stop a run going unstable (guards.h). */
#include "guards.h"
#include "sim.h"
#include "vec3.h"
#include <math.h>
#include <stdio.h>

/* The deepest overlap the watch saw, in words. */
static void describe_deepest(const cl_sim *s, char *out, size_t size)
{
    const cl_contact_watch *w = &s->watch;
    if (w->wall_overlap > w->overlap)
        snprintf(out, size, "overlap %.3g d0 between cell %llu and the wall",
                 w->wall_overlap / s->d0, (unsigned long long)w->wall_i);
    else
        snprintf(out, size, "overlap %.3g d0 between cells %llu and %llu", w->overlap / s->d0,
                 (unsigned long long)w->overlap_i, (unsigned long long)w->overlap_j);
}

/* The fastest contact is past guards.stability at the step dt. */
static int fail_unstable(const cl_sim *s, double dt, double stab, const char *deep, cl_error *err)
{
    const cl_scene *sc = s->scene;
    const cl_contact_watch *w = &s->watch;
    const char *method = cl_integrators[sc->integrator.method].name;
    double tau_s = 3600.0 / w->pair_rate;
    char pair[96];
    if (w->pair_j == 0)
        snprintf(pair, sizeof pair, "the contact of cell %llu with the wall",
                 (unsigned long long)w->pair_i);
    else
        snprintf(pair, sizeof pair, "the contact between cells %llu and %llu",
                 (unsigned long long)w->pair_i, (unsigned long long)w->pair_j);
    if (cl_integrator_variable(sc->integrator.method))
        return cl_fail(err, CL_ENUMERIC,
                       "unstable at step %llu (t = %g h): %s (overlap %.3g d0) relaxes in %.3g s "
                       "(deepest now: %s), and the %s step "
                       "is at its floor dt_min = %.3g s, %.3g times that (limit guards.stability = "
                       "%g); lower integrator.dt_min",
                       (unsigned long long)s->step, s->t, pair, w->pair_overlap / s->d0, tau_s,
                       deep, method, dt * 3600.0, stab, sc->guards.stability);
    return cl_fail(err, CL_ENUMERIC,
                   "unstable at step %llu (t = %g h): %s (overlap %.3g d0) relaxes in %.3g s "
                   "(deepest now: %s); the fixed step %.3g s "
                   "(%s) is %.3g times that, over the limit guards.stability = %g: lower "
                   "integrator.dt or use the adaptive integrator",
                   (unsigned long long)s->step, s->t, pair, w->pair_overlap / s->d0, tau_s, deep,
                   dt * 3600.0, method, stab, sc->guards.stability);
}

/* The contacts' fastest mode (fastest_mode.h) is past guards.stability at
 * the fixed step dt. */
static int fail_unstable_mode(const cl_sim *s, double dt, double stab, double rate,
                              const char *deep, cl_error *err)
{
    const cl_scene *sc = s->scene;
    const cl_contact_watch *w = &s->watch;
    char over[128];
    if (s->mode.partial)
        snprintf(over, sizeof over,
                 "over the %zu contacts of the %zu cells nearest the colony's centre",
                 s->mode.jac.n, s->mode.nsub);
    else snprintf(over, sizeof over, "over all %zu contacts", s->mode.jac.n);
    return cl_fail(err, CL_ENUMERIC,
                   "unstable at step %llu (t = %g h): the contacts' fastest mode (cells pushing "
                   "against each other in opposition, %s) relaxes in %.3g s "
                   "(the fastest single contact alone: %.3g s; deepest now: %s); the fixed step "
                   "%.3g s (%s) is %.3g times that, over the limit guards.stability = %g: lower "
                   "integrator.dt or use euler_stable, adaptive or implicit",
                   (unsigned long long)s->step, s->t, over, 3600.0 / rate,
                   w->pair_rate > 0 ? 3600.0 / w->pair_rate : INFINITY, deep, dt * 3600.0,
                   cl_integrators[sc->integrator.method].name, stab, sc->guards.stability);
}

/* On the steps the step loop asked for it (s->mode_due), the fastest mode
 * of the contacts this step's first evaluation linearised (estimated by the
 * step loop after the move, s->mode_rate): a better lower bound on
 * dt lambda than the fastest pair's, kept in g->stability. */
static int check_fastest_mode(cl_sim *s, double dt, const char *deep, cl_error *err)
{
    cl_guard_record *g = &s->guard;
    double rate = s->mode_rate;
    if (rate < 0) return cl_fail(err, CL_ENOMEM, "out of memory for the stability check");
    double stab = dt * rate;
    if (stab > g->stability) {
        g->stability = stab;
        g->stability_step = s->step;
    }
    if (stab > s->scene->guards.stability) return fail_unstable_mode(s, dt, stab, rate, deep, err);
    return 0;
}

int cl_guards_check_step(cl_sim *s, double dt, cl_error *err)
{
    const cl_scene *sc = s->scene;
    cl_guard_record *g = &s->guard;
    const cl_contact_watch *w = &s->watch;
    if (g->dt_lo == 0 || dt < g->dt_lo) g->dt_lo = dt;
    if (dt > g->dt_hi) g->dt_hi = dt;
    if (!s->watch_due) return 0;
    double stab = dt * w->pair_rate;
    if (stab > g->stability) {
        g->stability = stab;
        g->stability_step = s->step;
    }
    if (dt * w->rate > g->stability_bound) g->stability_bound = dt * w->rate;
    double deepest = w->overlap > w->wall_overlap ? w->overlap : w->wall_overlap;
    if (deepest > g->overlap) {
        g->overlap = deepest;
        g->overlap_step = s->step;
    }
    const unsigned flags = cl_integrators[sc->integrator.method].flags;
    const int unstable = stab > sc->guards.stability && !(flags & CL_INTEGRATOR_A_STABLE),
              too_deep = sc->guards.max_overlap > 0 && deepest > sc->guards.max_overlap;
    if (!unstable && !too_deep && !s->mode_due) return 0; /* the usual step: nothing to say */
    char deep[96];
    describe_deepest(s, deep, sizeof deep);
    if (unstable) return fail_unstable(s, dt, stab, deep, err);
    int rc;
    if (s->mode_due && (rc = check_fastest_mode(s, dt, deep, err)) != 0) return rc;
    if (too_deep)
        return cl_fail(err, CL_ENUMERIC,
                       "unstable at step %llu (t = %g h): %s exceeds guards.max_overlap = %.3g d0; "
                       "the step %.3g s (%s) may exceed the contact time scale here: lower "
                       "integrator.dt or use the adaptive integrator",
                       (unsigned long long)s->step, s->t, deep, sc->guards.max_overlap / s->d0,
                       dt * 3600.0, cl_integrators[sc->integrator.method].name);
    return 0;
}

int cl_sim_check_invariants(cl_sim *s, cl_error *err)
{
    const cl_cells *c = &s->c;
    const int sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    const double R = s->scene->surface.radius;
    double worst_x = 0.0, worst_u = 0.0;
    size_t at_x = 0, at_u = 0;
    for (size_t i = 0; i < c->n; i++) {
        const double *x = c->x + 3 * i, *u = c->u + 3 * i;
        double acc = c->l[i] + c->g[i] + x[0] + x[1] + x[2] + u[0] + u[1] + u[2];
        if (!isfinite(acc))
            return cl_fail(err, CL_ENUMERIC,
                           "numerical failure at step %llu (t = %g h): cell %llu has a non-finite "
                           "position, axis or length",
                           (unsigned long long)s->step, s->t, (unsigned long long)c->id[i]);
        double ex = sphere ? fabs(cl_norm(x) - R) : fabs(x[2]);
        double eu = fabs(cl_norm(u) - 1.0);
        if (ex > worst_x) {
            worst_x = ex;
            at_x = i;
        }
        if (eu > worst_u) {
            worst_u = eu;
            at_u = i;
        }
    }
    if (worst_x > s->guard.radius_error) s->guard.radius_error = worst_x;
    if (worst_u > s->guard.axis_error) s->guard.axis_error = worst_u;
    if (worst_x > 1e-9 * (sphere ? R : 1.0))
        return cl_fail(err, CL_ENUMERIC,
                       "invariant broken at step %llu (t = %g h): cell %llu is %.3g um off the %s",
                       (unsigned long long)s->step, s->t, (unsigned long long)c->id[at_x], worst_x,
                       sphere ? "sphere" : "plane");
    if (worst_u > 1e-9)
        return cl_fail(err, CL_ENUMERIC,
                       "invariant broken at step %llu (t = %g h): cell %llu has |u| - 1 = %.3g",
                       (unsigned long long)s->step, s->t, (unsigned long long)c->id[at_u], worst_u);
    return 0;
}
