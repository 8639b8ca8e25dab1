/* colony report [SWEEP ...] --out DIR: a page in the browser that shows how
 * the sweeps ran and what they found; the options here, the page's making
 * the runner's (runner/report.h). */
#include "commands.h"
#include "../jobdb/db.h"
#include "../runner/report.h"
#include <stdio.h>

static const char REPORT_ABOUT[] =
    "Writes DIR/index.html and its files: a page that opens from disk in a browser, with no\n"
    "server and no network (docs/report.md). It shows, per sweep, the jobs by status, each job's\n"
    "wall time, cell-steps/s, peak memory, attempts, resumes, warnings and errors, a timeline of\n"
    "the workers and what is left; and per parameter group the ensemble profile of every analysed\n"
    "frame and observable with its standard error (the strain-element theory beside S and the\n"
    "velocity), the per-job summaries (k_g, the three rho_dot/rho, gamma) and a picture of one\n"
    "job. The database is only read (nothing is collected: run colony collect or status first\n"
    "for Slurm outcomes); the page says how old its data is. Without SWEEP: every sweep.";

static const char REPORT_EXAMPLE[] = "colony report --out out/report\n"
                                     "colony report demo --out out/demo-report --renders 2";

int cmd_report(int argc, char **argv)
{
    const char *dbflag = NULL, *out = NULL;
    long renders = 12;
    cli_list sweeps = {0};
    const cli_option opts[] = {
        {"out", 0, CLI_PATH, "DIR", "the report's folder (required; made if missing)", .str = &out},
        {"renders", 0, CLI_INT, "N", "pictures of at most N groups (default 12; 0: none)",
         .num = &renders, .min = 0, .max = 10000},
        CLI_DB_OPTION(&dbflag),
        {0},
    };
    const cli_spec spec = {"colony report", "[SWEEP ...]",  0,           -1,
                           REPORT_ABOUT,    REPORT_EXAMPLE, .opts = opts};
    int done = cli_parse(&spec, argc, argv, &sweeps, NULL);
    if (done != CLI_GO) return done;
    if (!out) {
        fprintf(stderr, "colony report: missing --out DIR (where to write the page)\n");
        cli_list_free(&sweeps);
        return 2;
    }
    cl_report_opts o = {.db_path = cl_db_default_path(dbflag),
                        .out_dir = out,
                        .sweeps = (const char *const *)sweeps.v,
                        .nsweeps = sweeps.n,
                        .renders = (int)renders,
                        .version = "colony " CL_VERSION,
                        .log = stderr};
    cl_report_counts n;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_report_write(&o, &n, &err);
    cli_list_free(&sweeps);
    if (rc) {
        cli_report(&err);
        return 1;
    }
    printf("report of %zu sweep%s (%zu jobs, %zu groups, %zu profiles, %zu pictures; data %.1f "
           "kB): open %s/index.html\n",
           n.sweeps, n.sweeps == 1 ? "" : "s", n.jobs, n.groups, n.profiles, n.renders,
           (double)n.data_bytes / 1024.0, out);
    return 0;
}
