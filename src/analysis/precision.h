/* precision.h: how many seeds an ensemble needs for a standard error.
 *
 * A group's pilot seeds give, per slice of the target, the sample variance
 * s^2 of the seeds' slice means; the standard error over n seeds is s/sqrt(n),
 * so the target e is reached at n = ceil(s^2 / e^2) seeds. The group takes the
 * largest n over the target's slices, within [pilot, max]: a two-stage rule
 * whose job set depends only on the pilot's results. A relative target
 * e = r |mean| means something only where the mean is away from 0: a slice
 * whose mean lies within two standard errors of 0 is left out, named. A slice
 * the pilot cannot estimate (a seed without cells there, or fewer than 2
 * seeds) is left out, named. Pure functions. */
#ifndef CL_PRECISION_H
#define CL_PRECISION_H
#include <stddef.h>

/* One slice of the target over a group's seeds. */
typedef struct {
    long seeds; /* seeds with a value there */
    double mean, std; /* their mean and sample standard deviation */
} cl_precision_slice;

typedef struct {
    long seeds; /* what the group takes: within [pilot, max] */
    double wanted; /* what the rule asks before the bounds (INFINITY: nothing to estimate) */
    int unmet; /* wanted > max: the target is not reached within max seeds */
    long setter; /* the slice (index into the array) that sets wanted; -1: none */
    long sparse, near_zero; /* slices left out: too sparse, mean too near 0 (relative) */
    long first_sparse, first_near_zero; /* the first of each (-1: none) */
} cl_precision_decision;

/* The standard error slice sl's spread asks for: error, or error |mean| when relative. */
double cl_precision_goal(const cl_precision_slice *sl, double error, int relative);
/* Seeds for a standard error goal at sample standard deviation std: ceil(std^2 / goal^2)
 * (a ratio that rounding lifts a hair above a whole number stays that number). */
double cl_precision_seeds_needed(double std, double goal);
/* Whether a slice can be estimated from `needed` seeds: every one of them gave it a value and
 * there are at least 2. */
int cl_precision_estimable(const cl_precision_slice *sl, long needed);
/* Whether a relative target means something at slice sl: |mean| more than two standard
 * errors away from 0. */
int cl_precision_mean_away_from_zero(const cl_precision_slice *sl);
/* The decision over n slices, from a pilot of `pilot` seeds (each slice is estimable only
 * when all of them gave it a value), within [pilot, max]. */
void cl_precision_decide(const cl_precision_slice *sl, size_t n, long pilot, long max, double error,
                         int relative, cl_precision_decision *d);
/* The standard error reached at slice sl (its std / sqrt(seeds)), and over the
 * slices the largest ratio of reached to goal (how far from the target: <= 1 met). */
double cl_precision_reached(const cl_precision_slice *sl);
#endif
