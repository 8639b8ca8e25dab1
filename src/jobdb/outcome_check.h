/* outcome_check.h: what an outcome file says, checked before it is imported,
 * beyond its syntax and checksum (outcome.c): a file with a valid checksum
 * can still be made by anyone who can write in runs/. */
#ifndef CL_OUTCOME_CHECK_H
#define CL_OUTCOME_CHECK_H
#include "outcome.h"

/* The largest magnitude a figure of an outcome may have (a summary value, a
 * slice row's target, coordinate or value): far beyond any measured value,
 * far below where sums over an ensemble overflow. */
#define CL_OUTCOME_MAX_MAGNITUDE 1e12
/* Slice rows an analysed frame may have (slices times observables). */
#define CL_OUTCOME_MAX_ROWS_PER_FRAME 100000

/* 0 when o's figures are in range (finite where required, counts whole and
 * >= 0, no Inf anywhere, NaN only where "not measured" is allowed) and its
 * slice rows are possible (frames below the outcome's analysed frames, at
 * most CL_OUTCOME_MAX_ROWS_PER_FRAME per frame, observables named by plain
 * words, no two rows for one frame, target, slice and observable); else
 * CL_EINPUT naming file and the first row or figure refused. */
int cl_outcome_check(const cl_outcome *o, const char *file, cl_error *err);
#endif
