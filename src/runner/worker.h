/* worker.h: one worker process of `colony run`.
 * Claims jobs one at a time in a single statement (pending, interrupted, or
 * running with an expired lease; failed ones too with retry_failed), runs
 * each with periodic checkpoints, renews its lease while it runs, and
 * records the result, the summary and the per-slice statistics in one
 * transaction. A job resumes from its last good checkpoint: the newest file
 * whose SHA-256 matches one the database recorded (the previous one is
 * kept beside it), else from the start, with an event saying why. */
#ifndef CL_WORKER_H
#define CL_WORKER_H
#include "../core/error.h"
#include <signal.h>
#include <stddef.h>

typedef struct {
    const char *db_path;
    const char *sweep; /* only this sweep; NULL: any */
    int retry_failed;
    long limit; /* at most this many jobs (0: no limit) */
    double lease_s; /* lease length; renewed every lease_s / 4 */
    int quiet;
} cl_worker_opts;

typedef struct {
    size_t done, failed, interrupted;
} cl_worker_counts;

/* Runs jobs until none is left, the limit is reached, or *stop is set
 * (then the running job is checkpointed and marked interrupted). */
int cl_worker_run(const cl_worker_opts *o, volatile sig_atomic_t *stop, cl_worker_counts *counts,
                  cl_error *err);
#endif
