/* slurm_submit.h: handing a sweep's jobs to Slurm as job arrays, their
 * Slurm state, and cancelling them, from the submit host (slurm.h says how
 * the work is split between the submit host and the array tasks). */
#ifndef CL_SLURM_SUBMIT_H
#define CL_SLURM_SUBMIT_H
#include "slurm.h"
#include <stdio.h>

typedef struct {
    const char *db_path;
    const char *const *targets; /* sweep files (submitted first) or sweep names; none: all */
    size_t ntargets;
    cl_sweep_slurm flags; /* the command line's, over the sweep files' slurm: sections */
    int dry; /* print the batch scripts; submit and write nothing */
    int failed; /* resubmit the jobs that ended on Slurm without finishing */
    FILE *out; /* what was added and submitted, one line each */
} cl_slurm_submission;

int cl_slurm_submit(const cl_slurm_submission *s, cl_error *err);

/* The jobs given to Slurm, of one sweep or all (sweep NULL), with outcomes
 * collected first when collect. */
int cl_slurm_jobs_given(const char *db_path, const char *sweep, int collect, cl_job_list *l,
                        cl_error *err);
/* The distinct array ids of l's tasks (of its unfinished jobs only with
 * not_done_only); *ids is the caller's to free. */
size_t cl_slurm_arrays(const cl_job_list *l, int not_done_only, char (**ids)[64]);
/* Slurm's state of l's unfinished jobs' arrays. */
int cl_slurm_query_jobs(const cl_job_list *l, cl_slurm_states *st, cl_error *err);
/* What a job given to Slurm is now: pending, running, completed, failed,
 * timed out, cancelled, interrupted or lost; *reason: Slurm's or the job's. */
const char *cl_slurm_job_state(const cl_job_row *j, const cl_slurm_states *st, const char **reason);
/* scancel (SIGTERM to the batch shell, then the pending tasks) of the
 * arrays holding unfinished jobs of sweep (or of all); *ids, *n: those
 * arrays (caller frees *ids). */
int cl_slurm_cancel(const char *db_path, const char *sweep, char (**ids)[64], size_t *n,
                    cl_error *err);
#endif
