/* colony status: jobs by status per sweep, running jobs' progress, last errors
 * and time left, once or redrawn (--watch); read from the database after its
 * outcomes are collected. Every value from the database is printed in its
 * printable form (base/textsafe.h): a job's error cannot drive the terminal. */
#include "commands.h"
#include "../jobdb/db.h"
#include "../jobdb/jobs.h"
#include "../jobdb/sweep_progress.h"
#include "../runner/precision.h"
#include "../base/textsafe.h"
#include <time.h>
#include <unistd.h>
#include <stdio.h>
#include <string.h>

static int print_sweep(void *ctx, const cl_sweep_status *s)
{
    ++*(int *)ctx;
    char eta[32] = "-";
    int left = s->pending + s->running + s->interrupted;
    if (left == 0) snprintf(eta, sizeof eta, "finished");
    else if (s->done > 0 && s->mean_done_wall > 0)
        snprintf(eta, sizeof eta, "~%.0f s",
                 s->mean_done_wall * left / (s->running > 0 ? s->running : 1));
    cl_text_shown t = {0};
    printf("%-20s %6d %8d %8d %11d %6d %7d %12s\n", cl_text_show(&t, s->sweep), s->jobs, s->pending,
           s->running, s->interrupted, s->done, s->failed, eta);
    cl_text_shown_free(&t);
    return 0;
}

static int print_running(void *ctx, const cl_running_job *j)
{
    int *first = ctx;
    if (*first) printf("\nrunning:\n");
    *first = 0;
    cl_text_shown t = {0};
    printf("  %.16s %-12s step %-9lld t = %-8.3g h coverage %-6.3f cells %-6d %s%s\n",
           cl_text_show(&t, j->key), cl_text_show(&t, j->sweep), j->step, j->sim_time, j->coverage,
           j->cells, cl_text_show(&t, j->owner),
           j->lease_expired ? " (lease expired: will be resumed)" : "");
    cl_text_shown_free(&t);
    return 0;
}

static int print_error(void *ctx, const cl_job_error *e)
{
    int *first = ctx;
    if (*first) printf("\nlast errors:\n");
    *first = 0;
    cl_text_shown t = {0};
    printf("  %.16s %-12s %-11s %s\n", cl_text_show(&t, e->key), cl_text_show(&t, e->sweep),
           cl_text_show(&t, e->status), cl_text_show(&t, e->error));
    cl_text_shown_free(&t);
    return 0;
}

static int print_refusal(void *ctx, const cl_job_error *e)
{
    int *first = ctx;
    if (*first) printf("\nrefused outcome files (colony collect):\n");
    *first = 0;
    cl_text_shown t = {0};
    printf("  %.16s %-12s %s\n", cl_text_show(&t, e->key), cl_text_show(&t, e->sweep),
           cl_text_show(&t, e->error));
    cl_text_shown_free(&t);
    return 0;
}

/* the counts per sweep, the jobs on Slurm, the running jobs and the last errors */
static int status_tables(cl_db *db, const char *sweep, cl_error *err)
{
    int rows = 0, first = 1;
    printf("%-20s %6s %8s %8s %11s %6s %7s %12s\n", "sweep", "jobs", "pending", "running",
           "interrupted", "done", "failed", "ETA");
    int rc = cl_jobs_each_sweep_status(db, sweep, print_sweep, &rows, err);
    if (rc) return rc;
    if (rows == 0) {
        cl_text_shown t = {0};
        printf("(no jobs%s%s)\n", sweep ? " in sweep " : "", sweep ? cl_text_show(&t, sweep) : "");
        cl_text_shown_free(&t);
    }
    long on_slurm = 0;
    if ((rc = cl_jobs_count_on_slurm(db, sweep, &on_slurm, err)) != 0) return rc;
    if (on_slurm > 0)
        printf("\n%ld unfinished job%s handed to Slurm: colony slurm status shows their Slurm "
               "state and reason\n",
               on_slurm, on_slurm == 1 ? "" : "s");
    if ((rc = cl_precision_print_status(db, sweep, stdout, err)) != 0) return rc;
    if ((rc = cl_jobs_each_running(db, sweep, print_running, &first, err)) != 0) return rc;
    first = 1;
    if ((rc = cl_jobs_each_last_error(db, sweep, 10, print_error, &first, err)) != 0) return rc;
    first = 1;
    return cl_jobs_each_refused_outcome(db, sweep, 10, print_refusal, &first, err);
}

static int status_once(const char *dbflag, const char *sweep)
{
    cl_db db;
    cl_error err;
    if (cli_open_collected(&db, dbflag, 1)) return 1;
    int rc = status_tables(&db, sweep, &err);
    if (rc) cli_report(&err);
    cl_db_close(&db);
    return rc ? 1 : 0;
}

static const char STATUS_ABOUT[] =
    "Counts jobs by status per sweep, shows the progress of running jobs, the last error of\n"
    "failed or interrupted ones, and an estimate of the time left. --watch redraws it every\n"
    "SECONDS (default 2) with a line for the whole sweep (done / running / left, cell-steps/s,\n"
    "ETA) until no job is left.";

/* --watch [SECONDS]: the status again and again, with the sweep's progress
 * line, until no job is pending, running or interrupted. */
int cmd_status(int argc, char **argv)
{
    double every = 2;
    int watch = 0;
    const char *sweep = NULL, *dbflag = NULL;
    const cli_option opts[] = {
        {"sweep", 0, CLI_STRING, "NAME", "only this sweep", .str = &sweep},
        CLI_DB_OPTION(&dbflag),
        {"watch", 0, CLI_DOUBLE, "SECONDS",
         "redraw every SECONDS (0.1 to 86400, default 2) until no job is left", .real = &every,
         .flag = &watch, .optional = 1},
        {0},
    };
    const cli_spec spec = {"colony status", NULL, 0, 0, STATUS_ABOUT, "colony status --sweep demo",
                           .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    if (!watch) return status_once(dbflag, sweep);
    if (!(every >= 0.1 && every <= 86400)) { /* each redraw reads the whole database */
        fprintf(stderr, "colony status: --watch expects SECONDS from 0.1 to 86400, got '%g'\n",
                every);
        return 2;
    }
    cl_sweep_progress p;
    cl_sweep_progress_init(&p);
    int tty = isatty(STDOUT_FILENO), rc = 0;
    for (;;) {
        if (tty) printf("\033[H\033[2J");
        if ((rc = status_once(dbflag, sweep))) break;
        cl_db db;
        cl_error err;
        if (cl_db_open(&db, cl_db_default_path(dbflag), 1, 0, &err)) {
            cli_report(&err);
            rc = 1;
            break;
        }
        rc = cl_sweep_progress_sample(&p, &db, sweep, cl_db_unix_now(), &err);
        cl_db_close(&db);
        if (rc) {
            cli_report(&err);
            rc = 1;
            break;
        }
        char line[256];
        cl_sweep_progress_format(&p, 0, line, sizeof line);
        printf("\n%s\n", line);
        fflush(stdout);
        if (p.left + p.running == 0) break;
        struct timespec ts = {(time_t)every, (long)((every - (double)(time_t)every) * 1e9)};
        nanosleep(&ts, NULL);
    }
    cl_sweep_progress_free(&p);
    return rc;
}
