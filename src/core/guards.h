/* guards.h: what the force evaluations saw of the contacts, and the checks
 * on it that stop a run going unstable (guards.c).
 * The record (cl_guard_record) stays a field of cl_sim, s->guard: it is
 * part of the run's state, which checkpoints save and restore and results
 * report; the integrators add their counts to it. */
#ifndef CL_GUARDS_H
#define CL_GUARDS_H
#include "error.h"
#include <stdint.h>

typedef struct cl_sim cl_sim;

/* What one force evaluation saw. Contact relaxation rates (1/h) bracket
 * the fastest mode of the linearised contact dynamics, lambda: the fastest
 * single contact (the rate at which that pair's overlap would relax alone)
 * is a lower bound, and the largest cell sum over its contacts (rate,
 * Gershgorin; contact_report.h) an upper bound. An explicit step is
 * unstable past dt * lambda = 2, so dt * pair_rate > 2 is surely unstable
 * (the guard) and dt * rate < 2 surely stable (what the variable steps keep
 * to). The fixed explicit steps also estimate lambda itself now and then,
 * once dt * rate has passed the limit (fastest_mode.h): a far better lower
 * bound than the fastest pair where cells press on each other from several
 * sides. Also the largest overlaps between cells and with the wall, with
 * their cells. */
typedef struct {
    double pair_rate, pair_overlap;
    uint64_t pair_i, pair_j;
    double rate;
    uint64_t rate_i;
    double overlap;
    uint64_t overlap_i, overlap_j;
    double wall_overlap;
    uint64_t wall_i;
} cl_contact_watch;

/* The guards' figures over the run so far (written into the results). */
typedef struct {
    double stability; /* largest lower bound on dt * lambda: dt * pair_rate or dt * the fastest
                         mode's rate */
    uint64_t stability_step;
    double stability_bound; /* largest dt * rate (an upper bound) */
    double overlap; /* largest overlap, um */
    uint64_t overlap_step;
    double radius_error; /* worst | |x| - R | (sphere) or |z| (plane), um */
    double axis_error; /* worst | |u| - 1 | */
    double dt_lo, dt_hi; /* smallest and largest step taken, h */
    uint64_t rejected; /* adaptive: steps repeated at a smaller dt; euler_stable: re-evaluated at a
                          stiffer bound */
    uint64_t floored; /* adaptive: steps kept at dt_min with an error above the tolerance;
                            implicit: steps whose linear solve stopped short of its tolerance */
    uint64_t iterations; /* implicit: conjugate-gradient iterations, all steps */
} cl_guard_record;

/* The per-step guards on what the step of size dt just taken saw
 * (s->watch): records into s->guard, and fails with CL_ENUMERIC when the
 * step was unstable or an overlap exceeds guards.max_overlap. */
int cl_guards_check_step(cl_sim *s, double dt, cl_error *err);
/* The invariants checked now and then (cheap, O(N)): any non-finite field,
 * | |x| - R | on a sphere or |z| on the plane, | |u| - 1 |. Updates
 * s->guard and fails with CL_ENUMERIC naming the cell when one is broken. */
int cl_sim_check_invariants(cl_sim *s, cl_error *err);
#endif
