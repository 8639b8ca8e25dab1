/* submit.h: recording a sweep's jobs in the database, in one transaction. */
#ifndef CL_SUBMIT_H
#define CL_SUBMIT_H
#include "../jobdb/db.h"
#include "../input/sweep.h"

typedef struct {
    size_t added, existing;
    size_t joined; /* of the existing: those another sweep had, now this one's too */
    size_t held; /* precision targets' seeds beyond their pilot, held back until it decides */
    size_t dropped; /* seeds beyond what a decided precision target takes */
} cl_submit_counts;

/* Jobs whose key is already in the database are left as they are, and
 * become the sweep's jobs too when another sweep submitted them. With
 * dry_run nothing is written. A job's directory is recorded as runs/<key, 16
 * digits>, relative to the database's folder (base/runpath.h). */
int cl_submit(cl_db *db, const cl_sweep *sw, int dry_run, int verbose, cl_submit_counts *counts,
              cl_error *err);
/* 0 when every precision target of sw can mean something for its groups' scenes
 * (runner/precision.h); else CL_EINPUT at the sweep file's line and column. cl_submit
 * checks it too: call it first where nothing, not even a new database, may be made. */
int cl_submit_check(const cl_sweep *sw, cl_error *err);
/* The directory for job directories next to a database: <db dir>/runs
 * (a heap string, NULL when out of memory). */
char *cl_runs_dir_dup(const char *db_path);
#endif
