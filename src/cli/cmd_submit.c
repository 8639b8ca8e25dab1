#include "commands.h"
#include "../io/db.h"
#include "../io/sweep.h"
#include "../runner/submit.h"
#include <stdio.h>
#include <string.h>

int cmd_submit(int argc, char **argv)
{
    const char *file = NULL, *dbflag = NULL;
    int dry = 0, verbose = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony submit SWEEP.yaml [--dry-run] [--list] [--db FILE]\n\n"
                   "Validates a sweep file, expands it into jobs and records them in the database (default ./colony.db,\n"
                   "or $COLONY_DB) in one transaction. A job's key is the SHA-256 of its canonical scene: submitting\n"
                   "the same sweep twice adds nothing, and a changed parameter adds exactly the new jobs. Prints what\n"
                   "was added and what already existed; --list shows every job; --dry-run writes nothing.\n\n"
                   "example:\n  colony submit jobs/demo.yaml && colony run -j 2\n");
            return 0;
        } else if (!strcmp(argv[i], "--dry-run")) dry = 1;
        else if (!strcmp(argv[i], "--list")) verbose = 1;
        else if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[++i];
        else if (argv[i][0] == '-' || file) { fprintf(stderr, "colony submit: unexpected argument '%s'\n", argv[i]); return 2; }
        else file = argv[i];
    }
    if (!file) { fprintf(stderr, "colony submit: missing SWEEP.yaml (see colony submit --help)\n"); return 2; }
    cl_error err;
    cl_error_clear(&err);
    cl_sweep sw;
    if (cl_sweep_load(&sw, file, &err)) { cli_report(&err); return 1; }
    const char *path = cl_db_default_path(dbflag);
    cl_db db;
    if (cl_db_open(&db, path, 0, !dry, &err)) {
        if (!dry || err.code != CL_EINPUT || !strstr(err.msg, "no such database")) { cli_report(&err); cl_sweep_free(&sw); return 1; }
        /* a dry run against no database: everything would be new */
        printf("sweep %s: %zu jobs; would add %zu (no database at %s yet)\n", sw.name, sw.njobs, sw.njobs, path);
        cl_sweep_free(&sw);
        return 0;
    }
    char runs[1200];
    cl_runs_dir(path, runs, sizeof runs);
    cl_submit_counts n;
    int rc = cl_submit(&db, &sw, runs, dry, verbose, &n, &err);
    cl_db_close(&db);
    if (rc) { cli_report(&err); cl_sweep_free(&sw); return 1; }
    printf("sweep %s: %zu jobs; %s %zu, %zu already existed (%s)\n", sw.name, sw.njobs, dry ? "would add" : "added", n.added, n.existing, path);
    cl_sweep_free(&sw);
    return 0;
}
