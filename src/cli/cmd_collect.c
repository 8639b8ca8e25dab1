#include "commands.h"
#include "../jobdb/db.h"
#include "../jobdb/jobs.h"
#include "../base/strbuf.h"
#include "../runner/submit.h"
#include <limits.h>
#include <stdlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int cli_open_collected(cl_db *db, const char *dbflag, int readonly)
{
    cl_error err;
    cli_collect(cl_db_default_path(dbflag), 0); /* a failure is reported, and the command goes on */
    if (cl_db_open(db, cl_db_default_path(dbflag), readonly, 0, &err) == 0) return 0;
    cli_report(&err);
    return 1;
}

int cli_collect(const char *db_path, int verbose)
{
    /* colony collect (verbose) looks at every job on Slurm; the implicit collections, only at the
     * inbox */
    struct stat st;
    if (stat(db_path, &st) != 0) return 0; /* no database: the command itself says so */
    char *runs = cl_runs_dir_dup(db_path),
         *inbox = runs ? cl_strdupf("%s/slurm/inbox", runs) : NULL;
    free(runs);
    if (!inbox) {
        fprintf(stderr, "colony: error: out of memory\n");
        return -1;
    }
    cl_db db;
    cl_error err;
    cl_error_clear(&err);
    if (cl_db_open(&db, db_path, 0, 0, &err)) {
        cli_report(&err);
        free(inbox);
        return -1;
    }
    cl_collect_counts n;
    int rc = cl_jobs_collect(&db, verbose ? NULL : inbox, stderr, &n, &err);
    cl_db_close(&db);
    free(inbox);
    if (rc) {
        cli_report(&err);
        return -1;
    }
    if (verbose)
        printf("collected %zu outcome%s (%zu already imported, %zu refused, %zu jobs on Slurm "
               "without one yet)\n",
               n.imported, n.imported == 1 ? "" : "s", n.unchanged, n.refused, n.pending);
    else if (n.imported || n.refused)
        fprintf(stderr, "collected %zu outcome%s%s\n", n.imported, n.imported == 1 ? "" : "s",
                n.refused ? " (some refused: see above; colony collect retries)" : "");
    return n.refused > 0 ? 1 : 0;
}

static const char COLLECT_ABOUT[] =
    "Imports the outcome files that Slurm array tasks (colony slurm submit) left in their jobs'\n"
    "run directories: status, digest, summary and slice rows, one transaction per outcome. An\n"
    "outcome is imported once (its checksum is recorded); a done job is never changed; a\n"
    "malformed or foreign file is refused with a message naming it, and the rest are imported.\n"
    "status, query and aggregate run this first. Exits 1 when a file was refused.";

int cmd_collect(int argc, char **argv)
{
    const char *dbflag = NULL;
    const cli_option opts[] = {CLI_DB_OPTION(&dbflag), {0}};
    const cli_spec spec = {
        "colony collect", NULL, 0, 0, COLLECT_ABOUT, "colony collect --db colony.db", .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    const char *path = cl_db_default_path(dbflag);
    struct stat st;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "colony: error: %s: no such database\n", path);
        return 1;
    }
    int rc = cli_collect(path, 1);
    return rc < 0 ? 1 : rc;
}
