/* sweep_progress.h: one line for a whole sweep (colony run -j N on a
 * terminal, colony status --watch): jobs done / running / left, the
 * cell-step rate seen since the first sample, and an estimate of the time
 * left. Read from the job database on a read-only connection. */
#ifndef CL_SWEEP_PROGRESS_H
#define CL_SWEEP_PROGRESS_H
#include "db.h"
#include "jobs.h"
#include <stddef.h>

/* Fewer done jobs than this: the ETA is the cost model's prediction of the jobs left
 * (jobs.h, cl_jobs_cost_choose); from this many on, the done jobs' mean wall time. */
#define CL_PROGRESS_FEW_DONE 3

typedef struct {
    int jobs, done, running, left, failed; /* left: pending or interrupted */
    double mean_done_wall; /* s, over done jobs (0: none yet) */
    double running_wall; /* s, the running jobs' wall time so far */
    /* the rate: cell-steps summed between samples over every job's progress */
    double t0, t_last, cell_steps;
    size_t nseen;
    long long *seen_id, *seen_step;
    int *seen_cells;
    double *seen_pred; /* s, the job's predicted wall time (NaN: none) */
    int cost_chosen; /* cost: the model the predictions come from */
    cl_cost_choice cost;
    double predicted_left; /* s, the jobs left and the running ones' rest; NaN: unknown */
} cl_sweep_progress;

void cl_sweep_progress_init(cl_sweep_progress *p);
void cl_sweep_progress_free(cl_sweep_progress *p);
/* Takes a sample of sweep (NULL: every sweep) at unix time now. */
int cl_sweep_progress_sample(cl_sweep_progress *p, cl_db *db, const char *sweep, double now,
                             cl_error *err);
/* Seconds left with `workers` running in parallel; negative when unknown. With fewer than
 * CL_PROGRESS_FEW_DONE jobs done, the prediction of the jobs left and running. */
double cl_sweep_progress_eta(const cl_sweep_progress *p, int workers);
/* "12/48 done, 2 running, 34 left, 0 failed | 5.1e+06 cell-steps/s | ETA 3 min 20 s"
 * ("ETA 3 min 20 s predicted" while it comes from the cost model) */
void cl_sweep_progress_format(const cl_sweep_progress *p, int workers, char *buf, size_t size);
#endif
