#include "commands.h"
#include "../io/db.h"
#include "../io/jobs.h"
#include "../io/sweep_progress.h"
#include <stdlib.h>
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
    else if (s->done > 0 && s->mean_done_wall > 0) snprintf(eta, sizeof eta, "~%.0f s", s->mean_done_wall * left / (s->running > 0 ? s->running : 1));
    printf("%-20s %6d %8d %8d %11d %6d %7d %12s\n", s->sweep, s->jobs, s->pending, s->running, s->interrupted, s->done, s->failed, eta);
    return 0;
}

static int print_running(void *ctx, const cl_running_job *j)
{
    int *first = ctx;
    if (*first) printf("\nrunning:\n");
    *first = 0;
    printf("  %.16s %-12s step %-9lld t = %-8.3g h coverage %-6.3f cells %-6d %s%s\n", j->key, j->sweep, j->step, j->sim_time, j->coverage,
           j->cells, j->owner, j->lease_expired ? " (lease expired: will be resumed)" : "");
    return 0;
}

static int print_error(void *ctx, const cl_job_error *e)
{
    int *first = ctx;
    if (*first) printf("\nlast errors:\n");
    *first = 0;
    printf("  %.16s %-12s %-11s %s\n", e->key, e->sweep, e->status, e->error);
    return 0;
}

/* the counts per sweep, the jobs on Slurm, the running jobs and the last errors */
static int status_tables(cl_db *db, const char *sweep, cl_error *err)
{
    int rows = 0, first = 1;
    printf("%-20s %6s %8s %8s %11s %6s %7s %12s\n", "sweep", "jobs", "pending", "running", "interrupted", "done", "failed", "ETA");
    int rc = cl_jobs_each_sweep_status(db, sweep, print_sweep, &rows, err);
    if (rc) return rc;
    if (rows == 0) printf("(no jobs%s%s)\n", sweep ? " in sweep " : "", sweep ? sweep : "");
    long on_slurm = 0;
    if ((rc = cl_jobs_count_on_slurm(db, sweep, &on_slurm, err)) != 0) return rc;
    if (on_slurm > 0)
        printf("\n%ld unfinished job%s handed to Slurm: colony slurm status shows their Slurm state and reason\n", on_slurm,
               on_slurm == 1 ? "" : "s");
    if ((rc = cl_jobs_each_running(db, sweep, print_running, &first, err)) != 0) return rc;
    first = 1;
    return cl_jobs_each_last_error(db, sweep, 10, print_error, &first, err);
}

static int status_once(int argc, char **argv)
{
    const char *dbflag = NULL, *sweep = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony status [--sweep NAME] [--db FILE] [--watch [SECONDS]]\n\n"
                   "Counts jobs by status per sweep, shows the progress of running jobs, the last error of failed or\n"
                   "interrupted ones, and an estimate of the time left. --watch redraws it every SECONDS (default 2)\n"
                   "with a line for the whole sweep (done / running / left, cell-steps/s, ETA) until no job is left.\n\nexample:\n  colony status --sweep demo\n");
            return 0;
        } else if (!strcmp(argv[i], "--sweep") && i + 1 < argc) sweep = argv[++i];
        else if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[++i];
        else { fprintf(stderr, "colony status: unexpected argument '%s'\n", argv[i]); return 2; }
    }
    cl_db db;
    cl_error err;
    cli_collect(cl_db_default_path(dbflag), 0); /* outcomes of jobs run on Slurm first (a failure is reported, and the command goes on) */
    if (cl_db_open(&db, cl_db_default_path(dbflag), 1, 0, &err)) { cli_report(&err); return 1; }
    int rc = status_tables(&db, sweep, &err);
    if (rc) cli_report(&err);
    cl_db_close(&db);
    return rc ? 1 : 0;
}

/* --watch [SECONDS]: the status again and again, with the sweep's progress
 * line, until no job is pending, running or interrupted. */
int cmd_status(int argc, char **argv)
{
    double every = 0;
    const char *sweep = NULL, *dbflag = NULL;
    char *args[64];
    int n = 0;
    for (int i = 0; i < argc && n < 63; i++) {
        if (!strcmp(argv[i], "--watch")) {
            every = 2;
            if (i + 1 < argc && atof(argv[i + 1]) > 0) every = atof(argv[++i]);
            continue;
        }
        if (!strcmp(argv[i], "--sweep") && i + 1 < argc) sweep = argv[i + 1];
        if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[i + 1];
        args[n++] = argv[i];
    }
    args[n] = NULL;
    if (every <= 0) return status_once(argc, argv);
    cl_sweep_progress p;
    cl_sweep_progress_init(&p);
    int tty = isatty(STDOUT_FILENO), rc = 0;
    for (;;) {
        if (tty) printf("\033[H\033[2J");
        if ((rc = status_once(n, args))) break;
        cl_db db;
        cl_error err;
        if (cl_db_open(&db, cl_db_default_path(dbflag), 1, 0, &err)) { cli_report(&err); rc = 1; break; }
        rc = cl_sweep_progress_sample(&p, &db, sweep, cl_db_unix_now(), &err);
        cl_db_close(&db);
        if (rc) { cli_report(&err); rc = 1; break; }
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
