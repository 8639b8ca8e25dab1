/* colony aggregate SWEEP: the ensemble statistics over the seeds of each
 * parameter group, as a table or CSV; computed by the runner (runner/aggregate.h)
 * from the database, after its outcomes are collected. */
#include "commands.h"
#include "../jobdb/db.h"
#include "../base/strbuf.h"
#include "../runner/aggregate.h"
#include "../runner/precision.h"
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char ABOUT[] =
    "Groups the sweep's jobs by their parameters less the seed and writes, per group, frame,\n"
    "slice and observable, the number of seeds, mean, standard deviation and standard error over\n"
    "the done jobs to the ensembles table (and to FILE as CSV). Works on a partly finished sweep,\n"
    "and says how many seeds each group holds.";

/* the CSV goes to tmp (FILE.tmp), renamed into place once complete */
static int aggregate(const char *dbflag, const char *sweep, const char *csv, const char *tmp)
{
    cl_db db;
    cl_error err;
    if (cli_open_collected(&db, dbflag, 0)) return 1;
    FILE *out = NULL;
    if (csv) {
        if (!(out = fopen(tmp, "w"))) {
            fprintf(stderr, "colony: error: %s: cannot write: %s\n", tmp, strerror(errno));
            cl_db_close(&db);
            return 1;
        }
    }
    cl_aggregate_counts n;
    int rc = cl_aggregate(&db, sweep, out, stdout, &n, &err);
    if (out && fclose(out) != 0 && !rc) rc = cl_fail_at(&err, CL_EIO, tmp, 0, 0, "cannot write");
    if (rc) {
        cl_db_close(&db);
        if (csv) remove(tmp);
        cli_report(&err);
        return 1;
    }
    if (csv && rename(tmp, csv) != 0) {
        cl_db_close(&db);
        fprintf(stderr, "colony: error: %s: cannot rename into place\n", csv);
        return 1;
    }
    printf("aggregated %s: %zu of %zu jobs done, %zu groups, %zu ensemble rows%s%s\n", sweep,
           n.jobs_done, n.jobs_total, n.groups, n.rows, csv ? ", CSV in " : "", csv ? csv : "");
    /* the groups with a precision target: how far each is from it */
    rc = cl_precision_print_status(&db, sweep, stdout, &err);
    cl_db_close(&db);
    if (rc) cli_report(&err);
    return rc ? 1 : 0;
}

static const char AGGREGATE_EXAMPLE[] = "colony aggregate demo --csv out/demo-ensembles.csv";

int cmd_aggregate(int argc, char **argv)
{
    const char *dbflag = NULL, *csv = NULL, *sweep = NULL;
    const cli_option opts[] = {
        {"csv", 0, CLI_PATH, "FILE", "also write the ensemble rows to FILE as CSV", .str = &csv},
        CLI_DB_OPTION(&dbflag),
        {0},
    };
    const cli_spec spec = {"colony aggregate", "SWEEP",      1, 1, ABOUT, AGGREGATE_EXAMPLE,
                           .opts = opts,       .one = &sweep};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    char *tmp = csv ? cl_strdupf("%s.tmp", csv) : NULL;
    if (csv && !tmp) {
        fprintf(stderr, "colony aggregate: out of memory\n");
        return 1;
    }
    int rc = aggregate(dbflag, sweep, csv, tmp);
    free(tmp);
    return rc;
}
