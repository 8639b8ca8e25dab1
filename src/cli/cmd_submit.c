/* colony submit SWEEP.yaml: a sweep file checked, expanded into jobs and
 * recorded in one transaction by the runner (runner/submit.h); prints what was
 * added and what existed. */
#include "commands.h"
#include "../jobdb/db.h"
#include "../input/sweep.h"
#include "../runner/submit.h"
#include "../runner/cost.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char SUBMIT_ABOUT[] =
    "Validates a sweep file, expands it into jobs and records them in the database (default\n"
    "./colony.db, or $COLONY_DB) in one transaction. A job's key is the SHA-256 of its canonical\n"
    "scene: submitting the same sweep twice adds nothing, and a changed parameter adds exactly\n"
    "the new jobs. A job another sweep submitted already becomes this sweep's too: it runs once\n"
    "and counts in both. Prints what was added and what already existed; --list shows every job;\n"
    "--dry-run writes nothing, and predicts each job's steps, peak cells, cell-steps and wall\n"
    "time (with --list) and the sweep's totals (jobs, cell-steps, CPU-hours, the longest job)\n"
    "from this machine's cost model (colony calibrate; docs/cost.md). A sweep may ask for a\n"
    "standard error instead of a seed range (precision:): its pilot seeds are recorded now,\n"
    "the rest held back until the pilot decides how many each group takes (docs/sweeps.md).";

int cmd_submit(int argc, char **argv)
{
    const char *file = NULL, *dbflag = NULL;
    int dry = 0, verbose = 0;
    const cli_option opts[] = {
        {"dry-run", 0, CLI_FLAG, NULL, "say what would be added; write nothing", .flag = &dry},
        {"list", 0, CLI_FLAG, NULL, "show every job", .flag = &verbose},
        CLI_DB_OPTION(&dbflag),
        {0},
    };
    const cli_spec spec = {"colony submit",
                           "SWEEP.yaml",
                           1,
                           1,
                           SUBMIT_ABOUT,
                           "colony submit jobs/demo.yaml && colony run -j 2",
                           .opts = opts,
                           .one = &file};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_error err;
    cl_error_clear(&err);
    cl_sweep sw;
    if (cl_sweep_load(&sw, file, &err)) {
        cli_report(&err);
        return 1;
    }
    if (cl_submit_check(&sw, &err)) { /* before a database is made */
        cli_report(&err);
        cl_sweep_free(&sw);
        return 1;
    }
    const char *path = cl_db_default_path(dbflag);
    cl_db db;
    if (cl_db_open(&db, path, 0, !dry, &err)) {
        if (!dry || err.code != CL_EINPUT || !strstr(err.msg, "no such database")) {
            cli_report(&err);
            cl_sweep_free(&sw);
            return 1;
        }
        /* a dry run against no database: everything would be new, but the held seeds */
        size_t held = 0;
        for (size_t k = 0; k < sw.njobs; k++) held += sw.jobs[k].held != 0;
        printf("sweep %s: %zu jobs; would add %zu", sw.name, sw.njobs, sw.njobs - held);
        if (held)
            printf("; %zu seed%s held back until the pilot of %s precision target decides", held,
                   held == 1 ? "" : "s", held == 1 ? "its" : "their");
        printf(" (no database at %s yet)\n", path);
        int bad = cl_cost_sweep_report(NULL, &sw, verbose, stdout, &err);
        if (bad) cli_report(&err);
        cl_sweep_free(&sw);
        return bad ? 1 : 0;
    }
    cl_submit_counts n;
    int rc = cl_submit(&db, &sw, dry, verbose, &n, &err);
    if (rc) {
        cl_db_close(&db);
        cli_report(&err);
        cl_sweep_free(&sw);
        return 1;
    }
    printf("sweep %s: %zu jobs; %s %zu, %zu already existed", sw.name, sw.njobs,
           dry ? "would add" : "added", n.added, n.existing);
    if (n.joined)
        printf("; %zu of those %s another sweep's and %s this one's too", n.joined,
               dry ? "are" : "were", dry ? "would be" : "are now");
    if (n.held)
        printf("; %zu seed%s held back until the pilot of %s precision target decides", n.held,
               n.held == 1 ? "" : "s", n.held == 1 ? "its" : "their");
    printf(" (%s)\n", path);
    /* a dry run: what the sweep's jobs will cost, priced by this machine's model */
    if (dry && (rc = cl_cost_sweep_report(&db, &sw, verbose, stdout, &err)) != 0) cli_report(&err);
    cl_db_close(&db);
    cl_sweep_free(&sw);
    return rc ? 1 : 0;
}
