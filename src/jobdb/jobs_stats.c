/* jobs_stats.c: what colony status shows: the jobs of each sweep by status
 * (a job shared by two sweeps counts in both), the running jobs' progress
 * and the last errors (each job once). */
#include "jobs_sql.h"

typedef struct {
    int (*fn)(void *ctx, const cl_sweep_status *);
    void *ctx;
} status_walk;
static int read_status(sqlite3_stmt *st, void *walk)
{
    status_walk *w = walk;
    cl_sweep_status s = {
        .sweep = cl_sql_col_text(st, 0),
        .jobs = sqlite3_column_int(st, 1),
        .pending = sqlite3_column_int(st, 2),
        .running = sqlite3_column_int(st, 3),
        .interrupted = sqlite3_column_int(st, 4),
        .done = sqlite3_column_int(st, 5),
        .failed = sqlite3_column_int(st, 6),
        .mean_done_wall = sqlite3_column_double(st, 7),
    };
    return w->fn(w->ctx, &s);
}

int cl_jobs_each_sweep_status(cl_db *db, const char *sweep,
                              int (*fn)(void *ctx, const cl_sweep_status *s), void *ctx,
                              cl_error *err)
{
    const char *q =
        "SELECT m.sweep, count(*), sum(j.status = 'pending'), sum(j.status = 'running'), "
        "sum(j.status = 'interrupted'), sum(j.status = 'done'), sum(j.status = 'failed'), "
        "avg(CASE WHEN j.status = 'done' THEN j.wall_s END) FROM sweep_jobs m JOIN jobs j ON j.id "
        "= m.job WHERE (?1 IS NULL OR m.sweep = ?1) GROUP BY m.sweep ORDER BY m.sweep";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "read the jobs", err);
    return rc ? rc
              : cl_sql_each_row(db, st, sweep, read_status, &(status_walk){fn, ctx},
                                "read the jobs", err);
}

typedef struct {
    int (*fn)(void *ctx, const cl_running_job *);
    void *ctx;
} running_walk;
static int read_running(sqlite3_stmt *st, void *walk)
{
    running_walk *w = walk;
    cl_running_job j = {
        .key = cl_sql_col_text(st, 0),
        .sweep = cl_sql_col_text(st, 1),
        .step = sqlite3_column_int64(st, 2),
        .sim_time = sqlite3_column_double(st, 3),
        .coverage = sqlite3_column_double(st, 4),
        .cells = sqlite3_column_int(st, 5),
        .owner = cl_sql_col_text(st, 6),
        .lease_expired = sqlite3_column_int(st, 7),
    };
    return w->fn(w->ctx, &j);
}

int cl_jobs_each_running(cl_db *db, const char *sweep,
                         int (*fn)(void *ctx, const cl_running_job *j), void *ctx, cl_error *err)
{
    const char *q = "SELECT key, coalesce(?1, sweep), step, sim_time, coverage, cells, "
                    "lease_owner, lease_expires < (julianday('now') - 2440587.5) * 86400.0 FROM "
                    "jobs WHERE status = 'running' AND (?1 IS NULL OR id IN (SELECT job FROM "
                    "sweep_jobs WHERE sweep = ?1)) ORDER BY id";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "read the running jobs", err);
    return rc ? rc
              : cl_sql_each_row(db, st, sweep, read_running, &(running_walk){fn, ctx},
                                "read the running jobs", err);
}

typedef struct {
    int (*fn)(void *ctx, const cl_job_error *);
    void *ctx;
} error_walk;
static int read_error(sqlite3_stmt *st, void *walk)
{
    error_walk *w = walk;
    cl_job_error e = {.key = cl_sql_col_text(st, 0),
                      .sweep = cl_sql_col_text(st, 1),
                      .status = cl_sql_col_text(st, 2),
                      .error = cl_sql_col_text(st, 3)};
    return w->fn(w->ctx, &e);
}

/* The rows of q (?1: the sweep or NULL, ?2: limit) as cl_job_errors to fn; what names the read. */
static int each_error_row(cl_db *db, const char *q, const char *what, const char *sweep, int limit,
                          int (*fn)(void *ctx, const cl_job_error *e), void *ctx, cl_error *err)
{
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, what, err);
    if (rc) return rc;
    sqlite3_bind_int(st, 2, limit);
    return cl_sql_each_row(db, st, sweep, read_error, &(error_walk){fn, ctx}, what, err);
}

int cl_jobs_each_last_error(cl_db *db, const char *sweep, int limit,
                            int (*fn)(void *ctx, const cl_job_error *e), void *ctx, cl_error *err)
{
    return each_error_row(
        db,
        "SELECT key, coalesce(?1, sweep), status, error FROM jobs WHERE status IN ('failed', "
        "'interrupted') AND error IS NOT NULL AND (?1 IS NULL OR id IN (SELECT job FROM "
        "sweep_jobs WHERE sweep = ?1)) ORDER BY updated DESC LIMIT ?2",
        "read the last errors", sweep, limit, fn, ctx, err);
}

int cl_jobs_each_refused_outcome(cl_db *db, const char *sweep, int limit,
                                 int (*fn)(void *ctx, const cl_job_error *e), void *ctx,
                                 cl_error *err)
{
    return each_error_row(
        db,
        "SELECT j.key, coalesce(?1, j.sweep), 'refused', e.message FROM events e JOIN jobs j ON "
        "j.id = e.job WHERE e.kind = 'refused' AND (?1 IS NULL OR j.id IN (SELECT job FROM "
        "sweep_jobs WHERE sweep = ?1)) ORDER BY e.id DESC LIMIT ?2",
        "read the refused outcomes", sweep, limit, fn, ctx, err);
}
