/* fastest_mode.h: the fastest relaxation rate of the linearised contacts,
 * lambda_max of the contact operator (contact_operator.h), estimated by
 * Lanczos iteration over the whole colony. The estimate is a Ritz value, so
 * never above lambda_max (a lower bound, like the fastest single contact's
 * rate, and never below that one's Rayleigh quotient by more than the
 * iteration's shortfall), and close to lambda_max after a few dozen steps.
 * It matters because a cell squeezed between neighbours relaxes faster
 * than any one of its contacts: in a chain of cells pressed end to end the
 * fastest mode (neighbours moving in opposition) is up to twice the
 * fastest pair's rate, so an explicit step can be unstable while
 * dt lambda_pair is still well under 2.
 * The start vector is drawn from the cells' ids and every sum is in fixed
 * point, so the estimate depends neither on memory order nor on threads. */
#ifndef CL_FASTEST_MODE_H
#define CL_FASTEST_MODE_H
#include "contact_report.h"
#include <stddef.h>

typedef struct cl_sim cl_sim;

#define CL_MODE_LANCZOS_STEPS 40

typedef struct {
    cl_jacobian jac; /* the contacts' linearisation at the step's start */
    double *mem;
    size_t cap;
} cl_mode_scratch;

/* lambda_max (1/h) of the contact operator of s's cells for the
 * linearisation jac; -1 when out of memory. */
double cl_fastest_mode_rate(cl_mode_scratch *ms, const cl_sim *s, const cl_jacobian *jac);
/* The largest eigenvalue of the symmetric tridiagonal matrix with diagonal
 * a[0..k) and off-diagonal b[0..k-1), by bisection on Sturm counts. */
double cl_tridiagonal_max(const double *a, const double *b, int k);
/* Frees the linearisation's entries and the vectors (jac.n is kept). */
void cl_mode_scratch_free(cl_mode_scratch *ms);
#endif
