#include "commands.h"
#include "../io/db.h"
#include "../io/jobs.h"
#include "../io/sweep_progress.h"
#include <time.h>
#include <unistd.h>
#include <stdio.h>
#include <string.h>

static int status_once(const char *dbflag, const char *sweep)
{
    cl_db db;
    cl_error err;
    cli_collect(cl_db_default_path(dbflag), 0); /* outcomes of jobs run on Slurm first (a failure is reported, and the command goes on) */
    if (cl_db_open(&db, cl_db_default_path(dbflag), 1, 0, &err)) { cli_report(&err); return 1; }
    sqlite3_stmt *st;
    const char *q = "SELECT sweep, count(*), sum(status = 'pending'), sum(status = 'running'), sum(status = 'interrupted'), "
                    "sum(status = 'done'), sum(status = 'failed'), avg(CASE WHEN status = 'done' THEN wall_s END) "
                    "FROM jobs WHERE (?1 IS NULL OR sweep = ?1) GROUP BY sweep ORDER BY sweep";
    if (sqlite3_prepare_v2(db.h, q, -1, &st, NULL) != SQLITE_OK) { cl_db_fail(&db, sqlite3_errcode(db.h), "read the jobs", &err); cli_report(&err); cl_db_close(&db); return 1; }
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 1);
    printf("%-20s %6s %8s %8s %11s %6s %7s %12s\n", "sweep", "jobs", "pending", "running", "interrupted", "done", "failed", "ETA");
    int rows = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        rows++;
        int jobs = sqlite3_column_int(st, 1), pend = sqlite3_column_int(st, 2), run = sqlite3_column_int(st, 3), intr = sqlite3_column_int(st, 4);
        int done = sqlite3_column_int(st, 5), fail = sqlite3_column_int(st, 6);
        double mean = sqlite3_column_double(st, 7);
        char eta[32] = "-";
        int left = pend + run + intr;
        if (left == 0) snprintf(eta, sizeof eta, "finished");
        else if (done > 0 && mean > 0) snprintf(eta, sizeof eta, "~%.0f s", mean * left / (run > 0 ? run : 1));
        printf("%-20s %6d %8d %8d %11d %6d %7d %12s\n", sqlite3_column_text(st, 0), jobs, pend, run, intr, done, fail, eta);
    }
    sqlite3_finalize(st);
    if (rows == 0) printf("(no jobs%s%s)\n", sweep ? " in sweep " : "", sweep ? sweep : "");
    long on_slurm = 0;
    if (cl_jobs_count_on_slurm(&db, sweep, &on_slurm, &err) == 0 && on_slurm > 0)
        printf("\n%ld unfinished job%s handed to Slurm: colony slurm status shows their Slurm state and reason\n", on_slurm, on_slurm == 1 ? "" : "s");
    q = "SELECT key, sweep, step, sim_time, coverage, cells, lease_owner, lease_expires < (julianday('now') - 2440587.5) * 86400.0 FROM jobs "
        "WHERE status = 'running' AND (?1 IS NULL OR sweep = ?1) ORDER BY id";
    if (sqlite3_prepare_v2(db.h, q, -1, &st, NULL) == SQLITE_OK) {
        if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 1);
        int first = 1;
        while (sqlite3_step(st) == SQLITE_ROW) {
            if (first) printf("\nrunning:\n");
            first = 0;
            printf("  %.16s %-12s step %-9lld t = %-8.3g h coverage %-6.3f cells %-6d %s%s\n", sqlite3_column_text(st, 0), sqlite3_column_text(st, 1),
                   sqlite3_column_int64(st, 2), sqlite3_column_double(st, 3), sqlite3_column_double(st, 4), sqlite3_column_int(st, 5),
                   sqlite3_column_text(st, 6) ? (const char *)sqlite3_column_text(st, 6) : "", sqlite3_column_int(st, 7) ? " (lease expired: will be resumed)" : "");
        }
        sqlite3_finalize(st);
    }
    q = "SELECT key, sweep, status, error FROM jobs WHERE status IN ('failed', 'interrupted') AND error IS NOT NULL AND (?1 IS NULL OR sweep = ?1) ORDER BY updated DESC LIMIT 10";
    if (sqlite3_prepare_v2(db.h, q, -1, &st, NULL) == SQLITE_OK) {
        if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 1);
        int first = 1;
        while (sqlite3_step(st) == SQLITE_ROW) {
            if (first) printf("\nlast errors:\n");
            first = 0;
            printf("  %.16s %-12s %-11s %s\n", sqlite3_column_text(st, 0), sqlite3_column_text(st, 1), sqlite3_column_text(st, 2), sqlite3_column_text(st, 3));
        }
        sqlite3_finalize(st);
    }
    cl_db_close(&db);
    return 0;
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
        {"watch", 0, CLI_DOUBLE, "SECONDS", "redraw every SECONDS (default 2) until no job is left",
         .real = &every, .flag = &watch, .optional = 1},
        {0},
    };
    const cli_spec spec = {"colony status", NULL, 0, 0, STATUS_ABOUT, "colony status --sweep demo",
                           .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    if (!watch) return status_once(dbflag, sweep);
    if (!(every > 0)) {
        fprintf(stderr, "colony status: --watch expects a positive number, got '%g'\n", every);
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
