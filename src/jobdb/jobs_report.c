/* jobs_report.c: the reads behind colony report (jobs_report.h). Nothing
 * here writes: the report runs on a read-only connection beside a sweep
 * that may be running. */
#include "jobs_report.h"
#include "jobs_sql.h"
#include <math.h>
#include <stdio.h>

/* the events of an attempt's life that are neither warnings nor its end */
#define ROUTINE_EVENTS \
    "'submitted', 'claimed', 'checkpoint', 'resumed', 'slurm-submitted', 'collected'"
#define END_EVENTS "'done', 'failed', 'interrupted'"

/* a column as a number, NaN when NULL */
static double col_num(sqlite3_stmt *st, int col)
{
    return sqlite3_column_type(st, col) == SQLITE_NULL ? NAN : sqlite3_column_double(st, col);
}

/* a row callback and its context, one kind per row type */
typedef struct {
    int (*fn)(void *ctx, const cl_report_sweep *s);
    void *ctx;
} sweep_walk;
typedef struct {
    int (*fn)(void *ctx, const cl_report_job *j);
    void *ctx;
} job_walk;
typedef struct {
    int (*fn)(void *ctx, const cl_report_event *e);
    void *ctx;
} event_walk;
typedef struct {
    int (*fn)(void *ctx, const cl_report_slice *s);
    void *ctx;
} slice_walk;

static int read_sweep(sqlite3_stmt *st, void *w)
{
    sweep_walk *k = w;
    cl_report_sweep s = {cl_sql_col_text(st, 0), cl_sql_col_text(st, 1), cl_sql_col_text(st, 2)};
    return k->fn(k->ctx, &s);
}

int cl_jobs_each_report_sweep(cl_db *db, const char *sweep,
                              int (*fn)(void *ctx, const cl_report_sweep *s), void *ctx,
                              cl_error *err)
{
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db,
                            "SELECT name, file, created FROM sweeps WHERE ?1 IS NULL OR name = ?1 "
                            "ORDER BY name",
                            &st, "read the sweeps", err);
    sweep_walk w = {fn, ctx};
    return rc ? rc : cl_sql_each_row(db, st, sweep, read_sweep, &w, "read the sweeps", err);
}

static int read_job(sqlite3_stmt *st, void *w)
{
    job_walk *k = w;
    cl_report_job j = {
        .id = sqlite3_column_int64(st, 0),
        .sweep = cl_sql_col_text(st, 1),
        .grp = cl_sql_col_text(st, 2),
        .seed = sqlite3_column_int64(st, 3),
        .status = cl_sql_col_text(st, 4),
        .attempts = sqlite3_column_int64(st, 5),
        .error = cl_sql_col_text(st, 6),
        .started = cl_sql_col_text(st, 7),
        .finished = cl_sql_col_text(st, 8),
        .result = cl_sql_col_text(st, 9),
        .scene = cl_sql_col_text(st, 10),
        .slurm_job = cl_sql_col_text(st, 11),
        .wall_s = col_num(st, 12),
        .cells = col_num(st, 13),
        .sim_time = col_num(st, 14),
        .k_g = col_num(st, 15),
        .rho_rate_bulk = col_num(st, 16),
        .rho_rate_paper = col_num(st, 17),
        .rho_rate_flux = col_num(st, 18),
        .gamma = col_num(st, 19),
        .cell_steps = col_num(st, 20),
        .attempt_s = col_num(st, 21),
        .peak_memory_mib = col_num(st, 22),
        .resumes = (long)sqlite3_column_int64(st, 23),
        .warnings = (long)sqlite3_column_int64(st, 24),
    };
    return k->fn(k->ctx, &j);
}

/* "s.col" when the database's table has the column, else "NULL": a read-only connection takes an
   older database as it is, and the report shows what it has */
static const char *column_or_null(cl_db *db, const char *table, const char *col, const char *expr)
{
    sqlite3_stmt *st;
    int have = 0;
    if (sqlite3_prepare_v2(db->h, "SELECT 1 FROM pragma_table_info(?1) WHERE name = ?2", -1, &st,
                           NULL) == SQLITE_OK) {
        sqlite3_bind_text(st, 1, table, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 2, col, -1, SQLITE_STATIC);
        have = sqlite3_step(st) == SQLITE_ROW;
    }
    sqlite3_finalize(st);
    return have ? expr : "NULL";
}

int cl_jobs_each_report_job(cl_db *db, const char *sweep,
                            int (*fn)(void *ctx, const cl_report_job *j), void *ctx, cl_error *err)
{
    char q[2048];
    snprintf(q, sizeof q,
             "WITH ev AS (SELECT job, sum(kind = 'resumed') AS resumes, "
             "sum(kind NOT IN (" ROUTINE_EVENTS ", " END_EVENTS
             ")) AS warnings FROM events GROUP BY job) SELECT j.id, coalesce(?1, j.sweep), "
             "coalesce(m.grp, j.grp), j.seed, j.status, j.attempts, j.error, j.started, "
             "j.finished, j.result, j.scene, %s, j.wall_s, j.cells, j.sim_time, CASE WHEN j.status "
             "= 'done' THEN s.k_g END, CASE WHEN j.status = 'done' THEN coalesce(%s, s.rho_rate) "
             "END, CASE WHEN j.status = 'done' THEN %s END, CASE WHEN j.status = 'done' THEN %s "
             "END, CASE WHEN j.status = 'done' THEN s.gamma END, %s, %s, %s, coalesce(ev.resumes, "
             "0), coalesce(ev.warnings, 0) FROM jobs j LEFT JOIN sweep_jobs m ON m.job = j.id AND "
             "m.sweep = coalesce(?1, j.sweep) LEFT JOIN summaries s ON s.job = j.id LEFT JOIN ev "
             "ON ev.job = j.id WHERE (?1 IS NULL OR j.id IN (SELECT job FROM sweep_jobs WHERE "
             "sweep = ?1)) ORDER BY 2, 3, j.seed, j.id",
             column_or_null(db, "jobs", "slurm_job", "j.slurm_job"),
             column_or_null(db, "summaries", "rho_rate_bulk", "s.rho_rate_bulk"),
             column_or_null(db, "summaries", "rho_rate_paper", "s.rho_rate_paper"),
             column_or_null(db, "summaries", "rho_rate_flux", "s.rho_rate_flux"),
             column_or_null(db, "summaries", "cell_steps", "s.cell_steps"),
             column_or_null(db, "summaries", "attempt_s", "s.attempt_s"),
             column_or_null(db, "summaries", "peak_memory_mib", "s.peak_memory_mib"));
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "read the jobs", err);
    job_walk w = {fn, ctx};
    return rc ? rc : cl_sql_each_row(db, st, sweep, read_job, &w, "read the jobs", err);
}

static int read_event(sqlite3_stmt *st, void *w)
{
    event_walk *k = w;
    cl_report_event e = {sqlite3_column_int64(st, 0), cl_sql_col_text(st, 1),
                         cl_sql_col_text(st, 2), cl_sql_col_text(st, 3)};
    return k->fn(k->ctx, &e);
}

int cl_jobs_each_attempt_event(cl_db *db, const char *sweep,
                               int (*fn)(void *ctx, const cl_report_event *e), void *ctx,
                               cl_error *err)
{
    const char *q =
        "SELECT e.job, e.time, e.kind, e.message FROM events e JOIN jobs j ON j.id = e.job WHERE "
        "(?1 IS NULL OR j.id IN (SELECT job FROM sweep_jobs WHERE sweep = ?1)) AND e.kind IN "
        "('claimed', 'slurm-submitted', 'collected', " END_EVENTS ") ORDER BY e.job, e.id";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "read the events", err);
    event_walk w = {fn, ctx};
    return rc ? rc : cl_sql_each_row(db, st, sweep, read_event, &w, "read the events", err);
}

static int read_slice(sqlite3_stmt *st, void *w)
{
    slice_walk *k = w;
    cl_report_slice s = {.job = sqlite3_column_int64(st, 0),
                         .target = sqlite3_column_double(st, 1),
                         .slice = (long)sqlite3_column_int64(st, 2),
                         .observable = cl_sql_col_text(st, 3),
                         .coord = sqlite3_column_double(st, 4),
                         .n = sqlite3_column_double(st, 5),
                         .value = sqlite3_column_double(st, 6)};
    return k->fn(k->ctx, &s);
}

int cl_jobs_each_done_slice(cl_db *db, const char *sweep,
                            int (*fn)(void *ctx, const cl_report_slice *s), void *ctx,
                            cl_error *err)
{
    const char *q = "SELECT s.job, s.target, s.slice, s.observable, s.coord, s.n, s.value FROM "
                    "jobs j JOIN slice_stats s ON s.job = j.id WHERE j.status = 'done' AND j.id IN "
                    "(SELECT job FROM sweep_jobs WHERE sweep = ?1)";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "read the slice rows", err);
    slice_walk w = {fn, ctx};
    return rc ? rc : cl_sql_each_row(db, st, sweep, read_slice, &w, "read the slice rows", err);
}
