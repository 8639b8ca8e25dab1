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
 * Colonies of more than cl_mode_max_cells cells are estimated on that many
 * of them: the cells nearest the one nearest the centre of the colony's
 * bounding box (where a free colony is squeezed hardest), the others held
 * still. That operator is a principal submatrix of the whole colony's, so
 * its largest eigenvalue is never above the whole one's (Cauchy's
 * interlacing): still a lower bound, at a cost and memory bounded by the
 * subset.
 * The start vector is drawn from the cells' ids, every sum is in fixed
 * point and the subset is chosen by distance and then id, so the estimate
 * depends neither on memory order nor on threads. */
#ifndef CL_FASTEST_MODE_H
#define CL_FASTEST_MODE_H
#include "contact_report.h"
#include <stddef.h>
#include <stdint.h>

typedef struct cl_sim cl_sim;

#define CL_MODE_LANCZOS_STEPS 40
/* The most cells the estimate takes (its scratch, some 600 bytes per cell
 * while it runs, stays under 10 MB). */
#define CL_MODE_MAX_CELLS 16384
extern size_t cl_mode_max_cells; /* CL_MODE_MAX_CELLS; tests lower it */

typedef struct {
    cl_jacobian jac; /* the contacts' linearisation at the step's start */
    size_t nsub; /* the cells it takes (all of them, or the subset) */
    int partial; /* they are a subset */
    uint32_t *index; /* with a subset: per cell, its index in it, or CL_JAC_OUTSIDE */
    uint32_t *cells; /* with a subset: its cells, in the order of their index */
    double *mem;
    size_t cap;
} cl_mode_scratch;

/* Makes ms->jac ready to record s's contacts now: of every cell, or of the
 * subset above in a larger colony. 0, or -1 out of memory (jac.failed set). */
int cl_fastest_mode_prepare(cl_mode_scratch *ms, const cl_sim *s);

/* lambda_max (1/h) of the contact operator of the cells ms took for the
 * linearisation jac recorded since cl_fastest_mode_prepare; -1 when out of
 * memory. */
double cl_fastest_mode_rate(cl_mode_scratch *ms, const cl_sim *s, const cl_jacobian *jac);
/* The largest eigenvalue of the symmetric tridiagonal matrix with diagonal
 * a[0..k) and off-diagonal b[0..k-1), by bisection on Sturm counts. */
double cl_tridiagonal_max(const double *a, const double *b, int k);
/* Frees the linearisation's entries, the subset and the vectors (jac.n, nsub
 * and partial are kept: the guard's message counts them). */
void cl_mode_scratch_free(cl_mode_scratch *ms);
#endif
