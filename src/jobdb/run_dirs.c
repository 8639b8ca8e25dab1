/* run_dirs.c: the jobs' run directories as the database knows them (jobs.h):
 * stored relative to its folder, resolved and checked by base/runpath.h, and
 * runs/ claimed for this database by base/runs_owner.h. */
#include "jobs.h"
#include "../base/rundir.h"
#include "../base/runpath.h"
#include "../base/runs_owner.h"
#include "../base/strbuf.h"
#include <stdlib.h>

int cl_jobs_run_path(const cl_db *db, int64_t id, const char *key, const char *stored, int is_dir,
                     char **out, cl_error *err)
{
    *out = NULL;
    char *folder = cl_db_folder_dup(db->path),
         *row = cl_strdupf("%s: job %lld (%.16s)", db->path, (long long)id, key ? key : "?");
    int rc = folder && row ? cl_runpath_resolve(folder, stored ? stored : "", is_dir, row, out, err)
                           : cl_fail(err, CL_ENOMEM, "out of memory");
    free(folder);
    free(row);
    return rc;
}

int cl_jobs_run_dir_open(const cl_db *db, int64_t id, const char *key, const char *stored,
                         cl_rundir *d, cl_error *err)
{
    char *folder = cl_db_folder_dup(db->path),
         *row = cl_strdupf("%s: job %lld (%.16s)", db->path, (long long)id, key ? key : "?");
    int rc = folder && row ? cl_rundir_open(folder, stored ? stored : "", 1, row, d, err)
                           : cl_fail(err, CL_ENOMEM, "out of memory");
    free(folder);
    free(row);
    return rc;
}

int cl_jobs_claim_runs(cl_db *db, int make, int *absent, cl_error *err)
{
    char id[33];
    int rc = cl_db_id(db, id, err);
    if (rc) return rc;
    char *folder = cl_db_folder_dup(db->path);
    if (!folder) return cl_fail(err, CL_ENOMEM, "out of memory");
    rc = cl_runs_claim(folder, id, db->path, make, absent, err);
    free(folder);
    return rc;
}
