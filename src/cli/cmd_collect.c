#include "commands.h"
#include "../io/db.h"
#include "../io/jobs.h"
#include "../io/strbuf.h"
#include "../runner/submit.h"
#include <limits.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

int cli_collect(const char *db_path, int verbose)
{
    /* colony collect (verbose) looks at every job on Slurm; the implicit collections, only at the inbox */
    struct stat st;
    if (stat(db_path, &st) != 0) return 0; /* no database: the command itself says so */
    cl_error err;
    cl_error_clear(&err);
    char *runs = cl_runs_dir_dup(db_path);
    cl_strbuf ib = {0};
    if (runs) cl_strbuf_addf(&ib, "%s/slurm/inbox", runs);
    char *inbox = runs ? cl_strbuf_take(&ib) : NULL;
    free(runs);
    if (!inbox) { cl_fail(&err, CL_ENOMEM, "out of memory collecting outcomes"); cli_report(&err); return -1; }
    cl_db db;
    if (cl_db_open(&db, db_path, 0, 0, &err)) { cli_report(&err); free(inbox); return -1; }
    cl_collect_counts n;
    int rc = cl_jobs_collect(&db, verbose ? NULL : inbox, stderr, &n, &err);
    cl_db_close(&db);
    free(inbox);
    if (rc) { cli_report(&err); return -1; }
    if (verbose)
        printf("collected %zu outcome%s (%zu already imported, %zu refused, %zu jobs on Slurm without one yet)\n", n.imported, n.imported == 1 ? "" : "s", n.unchanged,
               n.refused, n.pending);
    else if (n.imported || n.refused)
        fprintf(stderr, "collected %zu outcome%s%s\n", n.imported, n.imported == 1 ? "" : "s", n.refused ? " (some refused: see above; colony collect retries)" : "");
    return n.refused > 0 ? 1 : 0;
}

int cmd_collect(int argc, char **argv)
{
    const char *dbflag = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony collect [--db FILE]\n\n"
                   "Imports the outcome files that Slurm array tasks (colony slurm submit) left in their jobs' run\n"
                   "directories: status, digest, summary and slice rows, one transaction per outcome. An outcome is\n"
                   "imported once (its checksum is recorded); a done job is never changed; a malformed or foreign file\n"
                   "is refused with a message naming it, and the rest are imported. status, query and aggregate run\n"
                   "this first. Exits 1 when a file was refused.\n\nexample:\n  colony collect --db colony.db\n");
            return 0;
        } else if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[++i];
        else { fprintf(stderr, "colony collect: unexpected argument '%s'\n", argv[i]); return 2; }
    }
    const char *path = cl_db_default_path(dbflag);
    struct stat st;
    if (stat(path, &st) != 0) { fprintf(stderr, "colony: error: %s: no such database\n", path); return 1; }
    int rc = cli_collect(path, 1);
    return rc < 0 ? 1 : rc;
}
