/* collect.c: outcome files imported before a database command reads the
 * database (status, query, aggregate, slurm submit and status), so a job run
 * on Slurm is seen as soon as its outcome is in the inbox. A database this
 * process cannot write (a read-only folder, another user's file) is read
 * without that collection: a note says so when an inbox is there. */
#include "collect.h"
#include "collect_checks.h"
#include "submit.h"
#include "../base/strbuf.h"
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* The folder of markers that Slurm tasks leave for the submit host (caller frees; NULL when out
 * of memory). */
static char *inbox_of(const char *db_path)
{
    char *runs = cl_runs_dir_dup(db_path),
         *inbox = runs ? cl_strdupf("%s/slurm/inbox", runs) : NULL;
    free(runs);
    return inbox;
}

int cl_collect_outcomes(const char *db_path, int all, FILE *log, cl_collect_counts *n,
                        cl_error *err)
{
    memset(n, 0, sizeof *n);
    struct stat st;
    if (stat(db_path, &st) != 0) return 0; /* no database: the command itself says so */
    char *inbox = all ? NULL : inbox_of(db_path); /* all: every job on Slurm, no inbox */
    if (!all && !inbox) return cl_fail(err, CL_ENOMEM, "out of memory");
    cl_db db;
    int rc = cl_db_open(&db, db_path, 0, 0, err), absent = 0;
    if (!rc) {
        /* runs/ is this database's (no runs/: nothing was ever run, nothing to collect) */
        rc = cl_jobs_claim_runs(&db, 0, &absent, err);
        if (!rc && !absent) rc = cl_jobs_collect(&db, inbox, &cl_collect_all_checks, log, n, err);
        cl_db_close(&db);
    }
    free(inbox);
    return rc;
}

int cl_collect_inbox(const char *db_path, FILE *log, cl_error *err)
{
    struct stat st;
    if (stat(db_path, &st) == 0 && !cl_db_can_write(db_path)) {
        char *inbox = inbox_of(db_path);
        if (inbox && stat(inbox, &st) == 0)
            fprintf(log,
                    "note: %s cannot be written here, so the outcomes in %s were not collected "
                    "first (colony collect where it can be written)\n",
                    db_path, inbox);
        free(inbox);
        return 0;
    }
    cl_collect_counts n;
    int rc = cl_collect_outcomes(db_path, 0, log, &n, err);
    if (!rc && (n.imported || n.refused))
        fprintf(log, "collected %zu outcome%s%s\n", n.imported, n.imported == 1 ? "" : "s",
                n.refused ? " (some refused: see above; colony collect retries)" : "");
    return rc;
}

int cl_open_collected(cl_db *db, const char *db_path, int readonly, FILE *log,
                      void (*report)(const cl_error *), cl_error *err)
{
    cl_error cerr;
    cl_error_clear(&cerr);
    if (cl_collect_inbox(db_path, log, &cerr)) report(&cerr);
    return cl_db_open(db, db_path, readonly, 0, err);
}
