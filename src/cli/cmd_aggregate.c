#include "commands.h"
#include "../io/db.h"
#include "../runner/aggregate.h"
#include <errno.h>
#include <stdio.h>
#include <string.h>

int cmd_aggregate(int argc, char **argv)
{
    const char *dbflag = NULL, *sweep = NULL, *csv = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony aggregate SWEEP [--csv FILE] [--db FILE]\n\n"
                   "Groups the sweep's jobs by their parameters less the seed and writes, per group, frame, slice and\n"
                   "observable, the number of seeds, mean, standard deviation and standard error over the done jobs to\n"
                   "the ensembles table (and to FILE as CSV). Works on a partly finished sweep, and says how many seeds\n"
                   "each group holds.\n\nexample:\n  colony aggregate demo --csv out/demo-ensembles.csv\n");
            return 0;
        } else if (!strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
        else if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[++i];
        else if (argv[i][0] == '-' || sweep) { fprintf(stderr, "colony aggregate: unexpected argument '%s'\n", argv[i]); return 2; }
        else sweep = argv[i];
    }
    if (!sweep) { fprintf(stderr, "colony aggregate: missing SWEEP (see colony aggregate --help)\n"); return 2; }
    cl_db db;
    cl_error err;
    cli_collect(cl_db_default_path(dbflag), 0); /* outcomes of jobs run on Slurm first (a failure is reported, and the command goes on) */
    if (cl_db_open(&db, cl_db_default_path(dbflag), 0, 0, &err)) { cli_report(&err); return 1; }
    char tmp[1100];
    FILE *out = NULL;
    if (csv) {
        snprintf(tmp, sizeof tmp, "%s.tmp", csv);
        if (!(out = fopen(tmp, "w"))) { fprintf(stderr, "colony: error: %s: cannot write: %s\n", tmp, strerror(errno)); cl_db_close(&db); return 1; }
    }
    cl_aggregate_counts n;
    int rc = cl_aggregate(&db, sweep, out, stdout, &n, &err);
    cl_db_close(&db);
    if (out && fclose(out) != 0 && !rc) rc = cl_fail_at(&err, CL_EIO, tmp, 0, 0, "cannot write");
    if (rc) { if (csv) remove(tmp); cli_report(&err); return 1; }
    if (csv && rename(tmp, csv) != 0) { fprintf(stderr, "colony: error: %s: cannot rename into place\n", csv); return 1; }
    printf("aggregated %s: %zu of %zu jobs done, %zu groups, %zu ensemble rows%s%s\n", sweep, n.jobs_done, n.jobs_total, n.groups, n.rows, csv ? ", CSV in " : "", csv ? csv : "");
    return 0;
}
