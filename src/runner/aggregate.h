/* aggregate.h: ensemble statistics over the seeds of each parameter group.
 * Jobs of a sweep are grouped by their swept parameters less the seed
 * (jobs.grp); for every group, frame target, slice and observable, the
 * done jobs' slice means are combined with Welford's method into n, mean,
 * standard deviation and standard error (table ensembles, replaced for the
 * sweep in one transaction). A slice where a job had no cells adds nothing,
 * except to rho_local, whose value 0 there is a measurement. Works on a
 * partly finished sweep: each group says how many seeds it holds. */
#ifndef CL_AGGREGATE_H
#define CL_AGGREGATE_H
#include "../jobdb/jobs.h"
#include <stdio.h>

typedef struct {
    size_t groups, jobs_done, jobs_total, rows;
} cl_aggregate_counts;

/* Whether a job's slice value counts in its ensemble: a slice where the job had
 * no cells (n = 0) adds nothing, except to rho_local, whose value 0 there is a
 * measurement. */
int cl_ensemble_takes(const char *observable, double n);
/* The ensembles of sweep, computed from its done jobs' slice rows (nothing
 * written), handed to fn by group, target, slice and observable. */
int cl_each_ensemble(cl_db *db, const char *sweep,
                     int (*fn)(void *ctx, const cl_ensemble_row *r, cl_error *err), void *ctx,
                     cl_error *err);
/* csv: when not NULL, the ensemble rows are also written there. */
int cl_aggregate(cl_db *db, const char *sweep, FILE *csv, FILE *report, cl_aggregate_counts *counts,
                 cl_error *err);
#endif
