/* report_private.h: what the parts of colony report share (report.c writes
 * the files, report_run.c the run's tables, report_science.c the groups'
 * profiles, summaries and pictures). Private to src/runner/. */
#ifndef CL_REPORT_PRIVATE_H
#define CL_REPORT_PRIVATE_H
#include "report.h"
#include "../base/strbuf.h"
#include "../jobdb/jobs_report.h"
#include <stdint.h>

#define CL_REPORT_SUMMARIES 5 /* k_g, the three rho_dot/rho, gamma */

/* a growable array of numbers */
typedef struct {
    double *v;
    size_t n, cap;
} cl_report_values;
int cl_report_values_push(cl_report_values *a, double x);

/* one parameter group of one sweep: the jobs that differ only in their seed */
typedef struct {
    char *sweep, *grp, *scene; /* scene: the first job's canonical JSON */
    int jobs, done;
    int64_t render_job; /* the done job whose picture is shown (0: none) */
    char *render_result;
    char *render_file; /* its picture, relative to the report's folder (NULL: none) */
    cl_report_values summary[CL_REPORT_SUMMARIES];
} cl_report_group;

/* one attempt at a job: from its claim (or Slurm submission) to its end; a job shared by two
   sweeps has its attempts once for each (sweep tells them apart) */
typedef struct {
    int64_t job;
    size_t sweep, order; /* the index of its sweep; the order its events came in */
    char *worker;
    double start, end; /* unix s; end NaN while it runs or when its end is unknown */
    char outcome[16]; /* done, failed, interrupted, running, lost */
} cl_report_attempt;

typedef struct {
    char *name, *file, *created;
    long counts[5]; /* pending, running, interrupted, done, failed */
    double started, finished; /* unix s of the first claim and the last end; NaN: none */
    double cpu_s, done_attempt_s;
    long done_timed, workers;
} cl_report_sweep_stats;

/* a done job and its group in one sweep, for the slice rows that name only the job (a job
   shared by two sweeps is a done job of each, in a group of each) */
typedef struct {
    int64_t job;
    size_t sweep, group;
} cl_report_done_job;

typedef struct {
    const cl_report_opts *o;
    cl_db *db;
    double now;
    cl_report_sweep_stats *sweeps;
    size_t nsweeps;
    cl_report_group *groups;
    size_t ngroups, capgroups;
    cl_report_attempt *attempts;
    size_t nattempts, capattempts;
    size_t reading; /* the sweep whose events are being read */
    cl_report_done_job *done; /* by job id, then sweep */
    size_t ndone, capdone;
    cl_strbuf jobs; /* the jobs table's rows, as JSON arrays */
    size_t njobs, nprofiles, nrenders;
    cl_error *err;
    int rc; /* the first failure inside a callback */
} cl_report;

/* report_run.c */
int cl_report_read_run(cl_report *r);
void cl_report_write_run(cl_report *r, cl_strbuf *b);
/* report_science.c */
int cl_report_write_science(cl_report *r, cl_strbuf *b);
/* the groups' pictures into dir/render/ (made by the caller) */
int cl_report_render(cl_report *r, const char *dir);
void cl_report_free_groups(cl_report *r);

/* an ISO 8601 UTC time ("2026-12-22T06:59:48Z") as unix s; NaN when it is not one */
double cl_report_unix_time(const char *iso);
#endif
