/* jobs_sql.h: what the job database's operations (jobs*.c) share: reading
 * columns, binding optional values and stepping a statement with its result
 * checked. Private to src/jobdb/. */
#ifndef CL_JOBS_SQL_H
#define CL_JOBS_SQL_H
#include "jobs.h"
#include <sqlite3.h>

/* A job is in every sweep that submitted it (sweep_jobs). A statement that takes a sweep
 * parameter P (NULL: every sweep) selects the jobs "(P IS NULL OR id IN (SELECT job FROM
 * sweep_jobs WHERE sweep = P))", and names as a row's sweep "coalesce(P, sweep)": the sweep
 * asked for, else the job's first (jobs.sweep), so that each job comes once. */

/* Prepares sql; on failure fills err ("cannot <what>: ...") and *st = NULL. */
int cl_sql_prepare(cl_db *db, const char *sql, sqlite3_stmt **st, const char *what, cl_error *err);
/* Steps a bound statement to completion, then resets it for its next use. */
int cl_sql_step_done(cl_db *db, sqlite3_stmt *st, const char *what, cl_error *err);
/* A text column, "" for NULL (valid until the statement steps again). */
const char *cl_sql_col_text(sqlite3_stmt *st, int col);
/* Steps st (its ?1 bound to sweep, NULL for none) through its rows, calling
 * read for each until one returns non-zero, then finalizes it; a failed step
 * fills err ("cannot <what>: ..."). */
int cl_sql_each_row(cl_db *db, sqlite3_stmt *st, const char *sweep,
                    int (*read)(sqlite3_stmt *st, void *walk), void *walk, const char *what,
                    cl_error *err);
/* A text column into a fixed buffer, or a heap copy ("" for NULL; NULL when out of memory). */
void cl_sql_text(sqlite3_stmt *st, int col, char *out, size_t size);
char *cl_sql_dup(sqlite3_stmt *st, int col);
/* Appends a zeroed row to l. */
int cl_job_list_push(cl_job_list *l, cl_error *err);
/* Text or NULL when s is NULL or empty; a sweep name or NULL (every sweep). */
void cl_sql_bind_text_or_null(sqlite3_stmt *st, int k, const char *s);
/* A number, or NULL when not valid. */
void cl_sql_bind_num(sqlite3_stmt *st, int k, double v, int valid);

/* The rows a finished job leaves beside its own (jobs_results.c), written by
 * a worker (jobs_lease.c) and by an imported outcome (jobs_collect.c), inside
 * the caller's transaction. */
/* Binds job and s to the prepared CL_SQL_SUMMARY_INSERT. */
void cl_sql_bind_summary(sqlite3_stmt *st, int64_t job, const cl_job_summary *s);
#define CL_SQL_SUMMARY_INSERT                                                                     \
    "INSERT OR REPLACE INTO summaries(job, k_g, rho_rate, gamma, density_strain, k_g_paper, "     \
    "k_g_euler_lotka, cells, sim_time, steps, wall_s, stability, max_overlap, dt_min, dt_max, "   \
    "rejected, rho_rate_bulk, rho_rate_paper, rho_rate_flux, cell_steps, attempt_s, "             \
    "peak_memory_mib, defect_check_failed) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, " \
    "?, ?, ?, ?, ?, ?, ?)"
#define CL_SQL_SLICE_DELETE "DELETE FROM slice_stats WHERE job = ?"
#define CL_SQL_SLICE_INSERT                                                                       \
    "INSERT INTO slice_stats(job, frame, target, slice, coord, observable, n, value) VALUES (?, " \
    "?, ?, ?, ?, ?, ?, ?)"
/* Binds one slice row of job to the prepared CL_SQL_SLICE_INSERT and steps it. */
int cl_sql_insert_slice(cl_db *db, sqlite3_stmt *st, int64_t job, int frame, double target,
                        long slice, double coord, const char *observable, double n, double value,
                        cl_error *err);
#endif
