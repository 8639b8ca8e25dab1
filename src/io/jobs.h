/* jobs.h: the job-database operations of running sweeps away from the
 * database (Slurm array tasks): choosing the jobs to hand to Slurm,
 * recording their array tasks, and importing the outcome files the tasks
 * leave (colony collect). Every statement's result is checked; callers hold
 * no SQL. */
#ifndef CL_JOBS_H
#define CL_JOBS_H
#include "db.h"
#include "outcome.h"
#include <stdio.h>

typedef struct {
    int64_t id;
    char key[65], sweep[128], status[16], slurm_job[65];
    char *dir, *scene, *error;
    long ckpt_steps;
    double ckpt_seconds;
} cl_job_row;

typedef struct { cl_job_row *v; size_t n, cap; } cl_job_list;

void cl_job_list_free(cl_job_list *l);

/* Jobs of the given sweeps (all when nsweeps = 0) that are not done.
 * with_scene: also load each job's scene. */
int cl_jobs_unfinished(cl_db *db, const char *const *sweeps, int nsweeps, int with_scene, cl_job_list *out, cl_error *err);
/* Jobs given to Slurm (slurm_job set), of one sweep or all, any status. */
int cl_jobs_on_slurm(cl_db *db, const char *sweep, cl_job_list *out, cl_error *err);
/* Unfinished jobs given to Slurm, of one sweep or all. */
int cl_jobs_count_on_slurm(cl_db *db, const char *sweep, long *n, cl_error *err);
/* Records the Slurm array task of each job, in one transaction. */
int cl_jobs_set_slurm(cl_db *db, const int64_t *ids, const char *const *slurm_jobs, size_t n, cl_error *err);

typedef struct { size_t imported, unchanged, refused, pending; } cl_collect_counts;

/* Imports every new outcome file of the jobs handed to Slurm, one
 * transaction per outcome; a file already imported (same checksum) or one
 * of a job already done is left alone. A malformed or foreign file is
 * refused with a message on `report` naming it, and changes nothing. */
/* inbox: a directory where tasks drop an empty file named after the run
 * directory once its outcome is written; with it, only those jobs are looked
 * at (what status, query and aggregate do: no stat per job), and each marker
 * is removed once its outcome is imported or known. inbox NULL: every
 * unfinished job on Slurm is looked at (colony collect). */
int cl_jobs_collect(cl_db *db, const char *inbox, FILE *report, cl_collect_counts *counts, cl_error *err);
/* Imports one outcome into job `id` (whose key must match), in one transaction. */
int cl_jobs_import_outcome(cl_db *db, int64_t id, const cl_outcome *o, cl_error *err);
#endif
