/* jobs_ensembles.c: the reads and writes of colony aggregate: a sweep's size,
 * its done jobs' slice rows in order, its ensemble rows and its groups. A
 * sweep's jobs are its members (sweep_jobs), grouped by their group in it. */
#include "jobs_sql.h"
#include <math.h>
#include <stdlib.h>

int cl_jobs_sweep_size(cl_db *db, const char *sweep, size_t *total, size_t *done, cl_error *err)
{
    *total = *done = 0;
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db,
                            "SELECT count(*), sum(j.status = 'done') FROM sweep_jobs m JOIN jobs j "
                            "ON j.id = m.job WHERE m.sweep = ?",
                            &st, "aggregate", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    int r = sqlite3_step(st);
    if (r == SQLITE_ROW) {
        *total = (size_t)sqlite3_column_int64(st, 0);
        *done = (size_t)sqlite3_column_int64(st, 1);
    }
    sqlite3_finalize(st);
    return r == SQLITE_ROW ? 0 : cl_db_fail(db, r, "aggregate", err);
}

typedef struct {
    int (*fn)(void *ctx, const cl_slice_stat *r, cl_error *err);
    void *ctx;
    cl_error *err;
} slice_walk;
static int read_slice_stat(sqlite3_stmt *st, void *walk)
{
    slice_walk *w = walk;
    cl_slice_stat row = {
        .grp = cl_sql_col_text(st, 0),
        .observable = cl_sql_col_text(st, 3),
        .target = sqlite3_column_double(st, 1),
        .slice = (long)sqlite3_column_int64(st, 2),
        .coord = sqlite3_column_double(st, 4),
        .n = sqlite3_column_double(st, 5),
        .value = sqlite3_column_double(st, 6),
    };
    return w->fn(w->ctx, &row, w->err);
}

int cl_jobs_each_slice_stat(cl_db *db, const char *sweep,
                            int (*fn)(void *ctx, const cl_slice_stat *r, cl_error *err), void *ctx,
                            cl_error *err)
{
    const char *q = "SELECT m.grp, s.target, s.slice, s.observable, s.coord, s.n, s.value FROM "
                    "sweep_jobs m JOIN jobs j ON j.id = m.job JOIN slice_stats s ON s.job = j.id "
                    "WHERE m.sweep = ? AND j.status = 'done' ORDER BY m.grp, s.target, s.slice, "
                    "s.observable, j.id";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "aggregate", err);
    return rc ? rc
              : cl_sql_each_row(db, st, sweep, read_slice_stat, &(slice_walk){fn, ctx, err},
                                "read slice statistics", err);
}

struct cl_ensemble_writer {
    cl_db *db;
    const char *sweep;
    sqlite3_stmt *ins;
};

int cl_jobs_ensembles_replace(cl_db *db, const char *sweep, cl_ensemble_writer **out, cl_error *err)
{
    *out = NULL;
    sqlite3_stmt *del;
    int rc = cl_sql_prepare(db, "DELETE FROM ensembles WHERE sweep = ?", &del, "aggregate", err);
    if (rc) return rc;
    sqlite3_bind_text(del, 1, sweep, -1, SQLITE_STATIC);
    rc = cl_sql_step_done(db, del, "aggregate", err);
    sqlite3_finalize(del);
    if (rc) return rc;
    cl_ensemble_writer *w = calloc(1, sizeof *w);
    if (!w) return cl_fail(err, CL_ENOMEM, "out of memory aggregating");
    w->db = db;
    w->sweep = sweep;
    rc = cl_sql_prepare(db,
                        "INSERT INTO ensembles(sweep, grp, target, slice, coord, observable, "
                        "seeds, mean, std, sem) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                        &w->ins, "aggregate", err);
    if (rc) {
        free(w);
        return rc;
    }
    *out = w;
    return 0;
}

int cl_jobs_ensemble_put(cl_ensemble_writer *w, const cl_ensemble_row *r, cl_error *err)
{
    sqlite3_stmt *ins = w->ins;
    sqlite3_bind_text(ins, 1, w->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(ins, 2, r->grp, -1, SQLITE_STATIC);
    sqlite3_bind_double(ins, 3, r->target);
    sqlite3_bind_int64(ins, 4, r->slice);
    sqlite3_bind_double(ins, 5, r->coord);
    sqlite3_bind_text(ins, 6, r->observable, -1, SQLITE_STATIC);
    sqlite3_bind_int64(ins, 7, (sqlite3_int64)r->seeds);
    sqlite3_bind_double(ins, 8, r->mean);
    sqlite3_bind_double(ins, 9, r->std);
    sqlite3_bind_double(ins, 10, r->sem);
    return cl_sql_step_done(w->db, ins, "write ensembles", err);
}

void cl_jobs_ensembles_close(cl_ensemble_writer *w)
{
    if (!w) return;
    sqlite3_finalize(w->ins);
    free(w);
}

static double or_nan(sqlite3_stmt *st, int col)
{
    return sqlite3_column_type(st, col) == SQLITE_NULL ? NAN : sqlite3_column_double(st, col);
}

typedef struct {
    int (*fn)(void *ctx, const cl_group_summary *g);
    void *ctx;
} group_walk;
static int read_group(sqlite3_stmt *st, void *walk)
{
    group_walk *w = walk;
    cl_group_summary s = {
        .grp = cl_sql_col_text(st, 0),
        .jobs = sqlite3_column_int(st, 1),
        .done = sqlite3_column_int(st, 2),
        .has_summary = sqlite3_column_type(st, 3) != SQLITE_NULL,
        .k_g = sqlite3_column_double(st, 3),
        .rho_bulk = sqlite3_column_double(st, 4),
        .gamma = sqlite3_column_double(st, 5),
        .rho_paper = or_nan(st, 6),
        .rho_flux = or_nan(st, 7),
    };
    return w->fn(w->ctx, &s);
}

int cl_jobs_each_group(cl_db *db, const char *sweep,
                       int (*fn)(void *ctx, const cl_group_summary *g), void *ctx, cl_error *err)
{
    const char *q =
        "SELECT m.grp, count(*), sum(j.status = 'done'), avg(s.k_g), avg(s.rho_rate_bulk), "
        "avg(s.gamma), avg(s.rho_rate_paper), avg(s.rho_rate_flux) FROM sweep_jobs m JOIN jobs j "
        "ON j.id = m.job LEFT JOIN summaries s ON s.job = j.id AND j.status = 'done' WHERE m.sweep "
        "= ? GROUP BY m.grp ORDER BY m.grp";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "aggregate", err);
    return rc ? rc
              : cl_sql_each_row(db, st, sweep, read_group, &(group_walk){fn, ctx}, "aggregate",
                                err);
}
